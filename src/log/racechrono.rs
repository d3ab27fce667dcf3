//! RaceChrono's CSV export (v3, and older versions read by their header). The file opens
//! with a preamble of `key,value` lines as the app writes them — `This file is created
//! using RaceChrono v8…`, `Format,3`, `Session title,…`, `Session type,Lap timing` (or
//! `Data logging`, a session without laps), `Track name,…` (absent, or blank, when the
//! session has no track), `Driver name,…`, `Created,…`, `Note,…` — with blank lines
//! anywhere in it, then three header rows: channel names (`timestamp,fragment_id,
//! lap_number,elapsed_time,distance_traveled,…,latitude,longitude,…,speed,…`), their units
//! (`unix time,,,s,m,…,deg,deg,…,m/s,…`) and their sources (`…,100: gps,…,calc,…,200: obd`).
//! The names row is found by what it names (two channels or more), not by its place; the
//! units and sources rows are the rows after it that are not data (a data row starts with
//! its time stamp). Each data row is one update of some channel; a blank cell means that
//! channel did not update.
//!
//! A sample is taken on each row where the position updates (latitude and longitude, or
//! the distance when there is no position, or the speed when there is neither); the speed,
//! current, power, consumption and lap number are the last values logged at or before that
//! row. When a channel name appears more than once (RaceChrono exports a GPS speed and, say,
//! a calculated and an OBD one), the column whose source is the GPS is used, then one
//! without a source, then a calculated one, then the others; the rest are noted.

use super::columns::{recognise, ColumnMap};
use super::rows::{cell_value, finish, placing_channel, sample, slot, Clock, Parts, Values};
use super::rows::{LineIndex, CHANNELS};
use super::{Channel, Log, LogError, LogFormat, ReadOptions};

/// How many non-blank lines the names row is looked for in.
const PREAMBLE_LINES: usize = 60;

/// Whether the text looks like a RaceChrono export (its first line, or a `Format,N` line in
/// the preamble).
pub fn looks_like(text: &str) -> bool {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let Some(first) = lines.next() else {
        return false;
    };
    let first = first.to_ascii_lowercase();
    first.starts_with("this file is created using racechrono")
        || text
            .lines()
            .take(20)
            .any(|l| l.trim().to_ascii_lowercase().starts_with("format,"))
            && first.contains("racechrono")
}

/// Read a RaceChrono export, nothing assumed beyond the file.
pub fn read(name: &str, text: &str) -> Result<Log, LogError> {
    read_with(name, text, &ReadOptions::default())
}

/// One line split as CSV (quotes honoured), cells trimmed.
fn split(line: &str, number: usize) -> Result<Vec<String>, LogError> {
    let mut rdr = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(::csv::Trim::All)
        .from_reader(line.as_bytes());
    match rdr.records().next() {
        Some(Ok(r)) => Ok(r.iter().map(str::to_string).collect()),
        Some(Err(e)) => Err(LogError::RaceChrono {
            line: number,
            message: e.to_string(),
        }),
        None => Ok(vec![]),
    }
}

/// How many distinct channels a row's cells name (as a names row would).
fn channels_named(cells: &[String]) -> usize {
    let mut notes = Vec::new();
    let mut seen: Vec<Channel> = cells
        .iter()
        .enumerate()
        .filter_map(|(i, c)| recognise(i, c, None, None, &mut notes).ok().flatten())
        .map(|r| r.channel)
        .collect();
    seen.sort_by_key(|c| *c as usize);
    seen.dedup();
    seen.len()
}

/// Whether a row after the names is a data row: its first cell is a number or a time.
fn is_data(cells: &[String]) -> bool {
    cells.first().is_some_and(|c| {
        let c = c.trim();
        !c.is_empty() && (c.parse::<f64>().is_ok() || super::cells::parse_iso8601(c).is_some())
    })
}

/// Whether a row names sources (`100: gps`, `calc`, `200: obd`) rather than units.
fn is_sources(cells: &[String]) -> bool {
    cells.iter().any(|c| {
        let c = c.trim().to_ascii_lowercase();
        c == "calc"
            || c.split_once(':')
                .is_some_and(|(n, k)| n.trim().parse::<u32>().is_ok() && !k.trim().is_empty())
    })
}

/// The rank of a column's source when a channel is logged more than once (lower first).
fn source_rank(source: Option<&String>) -> u8 {
    match source.map(|s| s.to_ascii_lowercase()) {
        Some(s) if s.contains("gps") => 0,
        None => 1,
        Some(s) if s.trim().is_empty() => 1,
        Some(s) if s.contains("calc") => 2,
        Some(_) => 3,
    }
}

/// The preamble read: where the names row is, and what the `key,value` lines said.
struct Preamble {
    /// 0-based index of the names row in the lines.
    names: usize,
    /// `Format`'s value and its 1-based line.
    version: Option<(usize, String)>,
    /// `Session type`'s value.
    session_type: Option<String>,
    /// Whether a `Track name` line with a name is there.
    track_name: bool,
}

fn preamble(lines: &[&str]) -> Result<Preamble, LogError> {
    let mut p = Preamble {
        names: 0,
        version: None,
        session_type: None,
        track_name: false,
    };
    let mut seen = 0;
    for (k, l) in lines.iter().enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        seen += 1;
        if seen > PREAMBLE_LINES {
            break;
        }
        let cells = split(l, k + 1)?;
        let key = cells
            .first()
            .map(|c| c.to_ascii_lowercase())
            .unwrap_or_default();
        let value = || {
            cells
                .get(1)
                .map(|v| v.trim().to_string())
                .unwrap_or_default()
        };
        match key.as_str() {
            "format" => p.version = Some((k + 1, value())),
            "session type" => p.session_type = Some(value()),
            "track name" => p.track_name = !value().is_empty(),
            _ if k > 0 && channels_named(&cells) >= 2 => {
                p.names = k;
                return Ok(p);
            }
            _ => {}
        }
    }
    Err(LogError::RaceChrono {
        line: 1,
        message: format!("no row of channel names (such as `timestamp,…,latitude,longitude,…,speed`) in the first {PREAMBLE_LINES} lines: export the session again as CSV v3"),
    })
}

/// Read a RaceChrono export with what the file does not say ([`ReadOptions`]).
pub fn read_with(name: &str, text: &str, opts: &ReadOptions) -> Result<Log, LogError> {
    let lines: Vec<&str> = text.lines().collect();
    let pre = preamble(&lines)?;
    let mut notes = Vec::new();
    match &pre.version {
        Some((_, v)) if v == "3" => {}
        Some((line, v)) => notes.push(format!(
            "line {line}: `Format,{v}`: read by its header rows (this reader is written for CSV v3; check the columns)"
        )),
        None => notes.push(
            "no `Format` line in the preamble: read by its header rows (this reader is written for CSV v3; check the columns)"
                .into(),
        ),
    }
    if let Some(t) = pre.session_type.as_deref().filter(|t| !t.is_empty()) {
        if t.eq_ignore_ascii_case("data logging") {
            notes.push(
                "session type `Data logging`: the app timed no laps; they are found on the track"
                    .into(),
            );
        }
    }
    if !pre.track_name {
        notes.push("no track named in the preamble".into());
    }
    let k = pre.names;
    let names = split(lines[k], k + 1)?;
    // The rows after the names that are not data: units, then sources.
    let mut next = k + 1;
    let mut header_rows: Vec<Vec<String>> = Vec::new();
    while header_rows.len() < 2 && next < lines.len() {
        if lines[next].trim().is_empty() {
            next += 1;
            continue;
        }
        let cells = split(lines[next], next + 1)?;
        if is_data(&cells) {
            break;
        }
        header_rows.push(cells);
        next += 1;
    }
    let (unit_row, sources) = match header_rows.len() {
        0 => (Vec::new(), Vec::new()),
        1 if is_sources(&header_rows[0]) => (Vec::new(), header_rows.remove(0)),
        1 => (header_rows.remove(0), Vec::new()),
        _ => {
            let s = header_rows.remove(1);
            (header_rows.remove(0), s)
        }
    };
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by_key(|&i| (source_rank(sources.get(i)), i));
    let map = ColumnMap::from_header(
        order.into_iter().map(|i| {
            (
                i,
                names[i].as_str(),
                unit_row.get(i).map(String::as_str),
                sources.get(i).map(String::as_str),
            )
        }),
        &names.join(","),
        opts.speed_unit,
        &mut notes,
    )?;
    let data_start = next;
    let body = lines.get(data_start..).unwrap_or(&[]).join("\n");
    let mut rdr = ::csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(::csv::Trim::All)
        .from_reader(body.as_bytes());
    let position_channels: &[Channel] = match placing_channel(&map, opts) {
        Channel::Latitude => &[Channel::Latitude, Channel::Longitude],
        Channel::Distance => &[Channel::Distance],
        Channel::Ticks => &[Channel::Ticks],
        _ => &[Channel::Speed],
    };
    if position_channels == [Channel::Speed] && map.get(Channel::Time).is_none() {
        return Err(match map.get(Channel::Ticks) {
            Some(t) => LogError::TicksNeedCircumference {
                column: t.use_.column.clone(),
            },
            None => LogError::NoPlace {
                found: names.join(","),
            },
        });
    }
    let mut held: Values = [None; CHANNELS];
    let mut samples = Vec::new();
    let mut skipped = 0usize;
    let mut clock = Clock::default();
    let index = LineIndex::new(&body);
    for rec in rdr.records() {
        let rec = rec.map_err(|e| LogError::BadRow {
            line: data_start + index.line(e.position(), 1),
            message: super::csv::csv_message(&e),
        })?;
        let line = data_start + index.line(rec.position(), 1);
        if rec.iter().all(str::is_empty) {
            continue;
        }
        let mut updated = [false; CHANNELS];
        for r in &map.cols {
            let Some(c) = rec.get(r.index).filter(|c| !c.is_empty()) else {
                continue;
            };
            held[slot(r.channel)] = Some(cell_value(r, c, line, &mut clock)?);
            updated[slot(r.channel)] = true;
        }
        if !position_channels.iter().all(|c| updated[slot(*c)]) {
            continue;
        }
        let Some(speed) = held[slot(Channel::Speed)] else {
            skipped += 1;
            continue;
        };
        if position_channels == [Channel::Speed] && held[slot(Channel::Time)].is_none() {
            skipped += 1;
            continue;
        }
        samples.push(sample(line, speed, &held));
    }
    if skipped > 0 {
        notes.push(format!(
            "{skipped} position updates skipped: no speed (or time) had been logged yet"
        ));
    }
    finish(
        samples,
        Parts {
            name,
            format: LogFormat::Racechrono,
            map: &map,
            clock: &clock,
            skipped_rows: skipped,
            notes,
            markers: Vec::new(),
            header_line: k + 1,
            opts,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_rows_are_told_from_data_and_from_each_other() {
        let cells = |s: &str| split(s, 1).unwrap();
        assert!(is_data(&cells("1748081730.000,0,1,0.000")));
        assert!(!is_data(&cells("unix time,,,s")));
        assert!(!is_data(&cells(",,,,,100: gps,calc")));
        assert!(is_sources(&cells(",,,,,100: gps,calc")));
        assert!(!is_sources(&cells("unix time,,,s,m,deg")));
        assert_eq!(channels_named(&cells("Driver name,")), 0);
        assert!(channels_named(&cells("Session title,\"Speed test\"")) < 2);
        assert!(channels_named(&cells("timestamp,latitude,longitude,speed")) >= 3);
    }
}
