//! A CSV log whose header names its columns: at least a speed, and a place: latitude and
//! longitude, or a distance, or a time (or wheel ticks) to work the distance out from when
//! the log has no position (`odometry`); optionally current, power, voltage (with a current
//! and no power, the power is their product), a consumption channel, a lap number and wheel
//! ticks.
//! Recognised names (case and spacing do not matter): `lat`/`latitude`,
//! `lng`/`lon`/`long`/`longitude`, `speed` with a unit (`speed_kmh`, `speed (km/h)`,
//! `speed_mps`, `speed (m/s)`, `mph`, `kn`; a bare `speed` is refused unless the user
//! chooses its unit, [`ReadOptions::speed_unit`]), `time`/`time_s`/`timestamp` (seconds,
//! `ms`, or ISO-8601 text), `distance_m`/`distance`, `current_a`/`current`/`amps`,
//! `power_w`/`power`/`watts`, `voltage_v`/`voltage`/`volts`/`battery_voltage`,
//! `lap`/`lap_number`, `ticks`/`wheel_ticks`, and any column
//! starting with `consumption` or `energy` (kept as logged). Other columns are ignored.
//! Comma, semicolon or tab separated (from the header line).
//!
//! A row with a blank speed or a blank place is skipped (counted in
//! [`Log::skipped_rows`](super::Log::skipped_rows)); a blank optional cell is `None`.
//! Lines starting with `#` are comments: before the header, the file's preamble (a
//! `# RaceRender Data: TrackAddict …` first line makes it a TrackAddict log); inside the
//! data, markers (`markers`: lap boundaries, pit lane). A `GPS_Update` column (TrackAddict,
//! RaceRender) keeps only the rows with a new GPS fix.

use super::columns::{ColumnMap, Recognised};
use super::markers;
use super::rows::{cell_value, finish, placing_channel, sample, slot, Clock, Parts, Values};
use super::rows::{LineIndex, CHANNELS};
use super::{Channel, Log, LogError, LogFormat, ReadOptions};

/// Read a CSV log, nothing assumed beyond the file.
pub fn read(name: &str, text: &str) -> Result<Log, LogError> {
    read_with(name, text, &ReadOptions::default())
}

/// The delimiter of the header line (the first that is not blank or a comment): the most
/// frequent of comma, semicolon and tab outside quotes (comma on a tie).
fn delimiter(text: &str) -> u8 {
    let header = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let mut counts = [0usize; 3];
    let mut quoted = false;
    for c in header.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => counts[0] += 1,
            ';' if !quoted => counts[1] += 1,
            '\t' if !quoted => counts[2] += 1,
            _ => {}
        }
    }
    let best = (0..3).max_by_key(|&i| (counts[i], 3 - i)).unwrap_or(0);
    [b',', b';', b'\t'][best]
}

/// The reader's error in words, without its own (blank-line-blind) line count.
pub(crate) fn csv_message(e: &::csv::Error) -> String {
    match e.kind() {
        ::csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} values where the header has {expected_len} columns"),
        _ => e.to_string(),
    }
}

/// Whether a line is a `#` comment.
fn is_comment(line: &str) -> bool {
    line.trim_start().starts_with('#')
}

/// Read a CSV log with what the file does not say ([`ReadOptions`]).
pub fn read_with(name: &str, text: &str, opts: &ReadOptions) -> Result<Log, LogError> {
    let mut notes = Vec::new();
    let app = markers::preamble_app(text);
    let format = match &app {
        Some(a) if a.to_ascii_lowercase().contains("trackaddict") => LogFormat::Trackaddict,
        _ => LogFormat::Csv,
    };
    if let Some(a) = &app {
        notes.push(format!("written by {a} (RaceRender's data format)"));
    }
    let delim = delimiter(text);
    // Comment lines become blank lines, which the reader skips while counting them (its
    // own comment handling does not count those between records, so every line number
    // after a marker would be off).
    let body: std::borrow::Cow<str> = if text.lines().any(is_comment) {
        text.lines()
            .map(|l| if is_comment(l) { "" } else { l })
            .collect::<Vec<_>>()
            .join("\n")
            .into()
    } else {
        text.into()
    };
    let mut rdr = ::csv::ReaderBuilder::new()
        .delimiter(delim)
        .trim(::csv::Trim::All)
        .flexible(false)
        .from_reader(body.as_bytes());
    let lines = LineIndex::new(&body);
    let header_record = rdr
        .headers()
        .map_err(|e| LogError::BadRow {
            line: lines.line(e.position(), 1),
            message: e.to_string(),
        })?
        .clone();
    let header_line = lines.line(header_record.position(), 1);
    let header: Vec<String> = header_record.iter().map(str::to_string).collect();
    let map = ColumnMap::from_header(
        header
            .iter()
            .enumerate()
            .map(|(i, h)| (i, h.as_str(), None, None)),
        &header.join(","),
        opts.speed_unit,
        &mut notes,
    )?;
    let placing = placing_channel(&map, opts);
    if placing == Channel::Time && map.get(Channel::Time).is_none() {
        return Err(match map.get(Channel::Ticks) {
            Some(t) => LogError::TicksNeedCircumference {
                column: t.use_.column.clone(),
            },
            None => LogError::NoPlace {
                found: header.join(","),
            },
        });
    }
    let gps_update = header
        .iter()
        .position(|h| h.trim().eq_ignore_ascii_case("gps_update"));
    let marker_list = markers::scan(text, header_line);
    let mut samples = Vec::new();
    let (mut skipped, mut between_fixes) = (0usize, 0usize);
    let mut clock = Clock::default();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| LogError::BadRow {
            line: lines.line(e.position(), 0),
            message: format!(
                "{} (a truncated or ragged row: every row needs one value per header column)",
                csv_message(&e)
            ),
        })?;
        let line = lines.line(rec.position(), 0);
        if rec.iter().all(str::is_empty) {
            continue;
        }
        if let Some(g) = gps_update.and_then(|i| rec.get(i)) {
            if g.trim() == "0" {
                between_fixes += 1;
                continue;
            }
        }
        let cell = |ch: Channel| -> Option<(&str, &Recognised)> {
            map.get(ch)
                .and_then(|r| rec.get(r.index).filter(|c| !c.is_empty()).map(|c| (c, r)))
        };
        let mut value = |ch: Channel| -> Result<Option<f64>, LogError> {
            match cell(ch) {
                None => Ok(None),
                Some((c, r)) => cell_value(r, c, line, &mut clock).map(Some),
            }
        };
        let mut row: Values = [None; CHANNELS];
        for ch in [
            Channel::Speed,
            Channel::Latitude,
            Channel::Longitude,
            Channel::Distance,
            Channel::Ticks,
        ] {
            row[slot(ch)] = value(ch)?;
        }
        let has_place = match placing {
            Channel::Latitude => {
                row[slot(Channel::Latitude)].is_some() && row[slot(Channel::Longitude)].is_some()
            }
            Channel::Time => cell(Channel::Time).is_some(),
            other => row[slot(other)].is_some(),
        };
        let Some(speed) = row[slot(Channel::Speed)].filter(|_| has_place) else {
            skipped += 1;
            continue;
        };
        // The time only on rows kept: the first kept row's time is the log's start.
        for ch in [
            Channel::Time,
            Channel::Current,
            Channel::Power,
            Channel::Voltage,
            Channel::Consumption,
            Channel::Lap,
        ] {
            row[slot(ch)] = value(ch)?;
        }
        samples.push(sample(line, speed, &row));
    }
    if samples.is_empty() && skipped == 0 && between_fixes == 0 {
        return Err(LogError::Empty {
            min_samples: super::MIN_SAMPLES,
        });
    }
    if between_fixes > 0 {
        notes.push(format!(
            "{between_fixes} rows between GPS fixes (`GPS_Update` 0) skipped: one sample per fix"
        ));
    }
    if skipped > 0 {
        notes.push(format!(
            "{skipped} rows skipped: no speed, or no place (position, distance or time), on them"
        ));
    }
    finish(
        samples,
        Parts {
            name,
            format,
            map: &map,
            clock: &clock,
            skipped_rows: skipped,
            notes,
            markers: marker_list,
            header_line,
            opts,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_numbers_count_comments_and_blank_lines_anywhere() {
        let text = "# preamble\ntime_s,distance_m,speed_kmh\n0,0,20\n\n# Lap 1\n1,5,20\n";
        let blanked = text
            .lines()
            .map(|l| if is_comment(l) { "" } else { l })
            .collect::<Vec<_>>()
            .join("\n");
        let mut rdr = ::csv::ReaderBuilder::new().from_reader(blanked.as_bytes());
        let index = LineIndex::new(&blanked);
        let lines: Vec<usize> = rdr
            .records()
            .map(|r| index.line(r.unwrap().position(), 0))
            .collect();
        assert_eq!(lines, [3, 6]);
    }

    #[test]
    fn the_delimiter_comes_from_the_header() {
        assert_eq!(delimiter("# c\ntime;speed_kmh;lat\n"), b';');
        assert_eq!(delimiter("time\tspeed_kmh\tlat\n"), b'\t');
        assert_eq!(delimiter("\"a;b\",speed\n"), b',');
    }
}
