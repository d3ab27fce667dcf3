//! Rows into samples and a [`Log`]: what the CSV and RaceChrono readers share once the
//! header is recognised. A cell's value in SI ([`cell_value`], times counted from the log's
//! first time stamp by a [`Clock`]), a sample from the values of its row by channel
//! ([`sample`]), and the [`Log`] they make, checked and placed ([`finish`]: a speed without
//! a unit refused, lap numbers from markers, distance from wheel ticks or speed and time
//! when there is no position).

use super::cells::{number, time_cell};
use super::columns::{ColumnMap, Recognised, Scale};
use super::markers::{self, LogMarker};
use super::odometry;
use super::{Channel, Log, LogError, LogFormat, LogSample, ReadOptions};

/// The 1-based line of a record from its byte offset in the text the reader read: the
/// reader's own line count skips the blank lines between records, and its byte offset is
/// where it started reading, before the blank lines it skipped, so the record's line is the
/// first line there that is not blank.
pub(crate) struct LineIndex {
    starts: Vec<usize>,
    blank: Vec<bool>,
}

impl LineIndex {
    /// The line starts of `text`, and which lines are blank.
    pub(crate) fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let blank = text.split('\n').map(|l| l.trim().is_empty()).collect();
        LineIndex { starts, blank }
    }

    /// The line of a record or error position (`fallback` without one).
    pub(crate) fn line(&self, pos: Option<&::csv::Position>, fallback: usize) -> usize {
        let Some(p) = pos else { return fallback };
        let mut l = self.starts.partition_point(|&s| s as u64 <= p.byte());
        while self.blank.get(l - 1).copied().unwrap_or(false) {
            l += 1;
        }
        l
    }
}

/// How many channels there are (the length of [`Values`]).
pub(crate) const CHANNELS: usize = 11;
const _: () = assert!(Channel::Voltage as usize + 1 == CHANNELS);

/// One value per channel, indexed by [`slot`] (`None`: no value).
pub(crate) type Values = [Option<f64>; CHANNELS];

/// A channel's index in [`Values`].
pub(crate) fn slot(channel: Channel) -> usize {
    channel as usize
}

/// The log's time base: the first time read, and whether it was absolute (ISO-8601 or
/// Unix time).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Clock {
    t0: Option<f64>,
    absolute: bool,
}

impl Clock {
    /// `t` (s) as seconds since the first time read; the first one sets the base and
    /// whether the log's times are absolute.
    pub(crate) fn since_start(&mut self, t: f64, absolute: bool) -> f64 {
        let base = *self.t0.get_or_insert_with(|| {
            self.absolute = absolute;
            t
        });
        t - base
    }

    /// The first time read, s since 1970 UTC, when it was absolute.
    pub(crate) fn start_unix_s(&self) -> Option<f64> {
        if self.absolute {
            self.t0
        } else {
            None
        }
    }
}

/// A non-blank cell of a recognised column in SI: a time as seconds since the log's first
/// time stamp (through `clock`), a number times the column's factor, or a number kept as
/// logged.
pub(crate) fn cell_value(
    r: &Recognised,
    text: &str,
    line: usize,
    clock: &mut Clock,
) -> Result<f64, LogError> {
    if r.channel == Channel::Lap {
        let v = number(text, line, &r.use_.column).ok();
        return match v {
            Some(v) if v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 => Ok(v),
            _ => Err(LogError::BadLap {
                line,
                column: r.use_.column.clone(),
                text: text.trim().into(),
            }),
        };
    }
    Ok(match r.scale {
        Scale::Time(f) => {
            let (t, abs) = time_cell(text, f, line, &r.use_.column)?;
            clock.since_start(t, abs)
        }
        Scale::Factor(f) => number(text, line, &r.use_.column)? * f,
        Scale::Raw => number(text, line, &r.use_.column)?,
    })
}

/// The sample of line `line` with speed `speed_mps` (m/s) and the other channels' values.
pub(crate) fn sample(line: usize, speed_mps: f64, values: &Values) -> LogSample {
    let mut s = LogSample::new(line, speed_mps);
    s.time_s = values[slot(Channel::Time)];
    s.lat_deg = values[slot(Channel::Latitude)];
    s.lon_deg = values[slot(Channel::Longitude)];
    s.distance_m = values[slot(Channel::Distance)];
    s.current_a = values[slot(Channel::Current)];
    s.voltage_v = values[slot(Channel::Voltage)];
    // A log with a voltage and a current but no power: their product, the electrical power
    // where both are measured (a joulemeter's `U·I`).
    s.power_w = values[slot(Channel::Power)].or(match (s.current_a, s.voltage_v) {
        (Some(i), Some(u)) => Some(u * i),
        _ => None,
    });
    s.consumption = values[slot(Channel::Consumption)];
    s.lap = values[slot(Channel::Lap)].map(|v| v as u32);
    s.ticks = values[slot(Channel::Ticks)];
    s
}

/// Which channel places a row of a log with these columns: latitude (with longitude), else
/// the distance, else the wheel ticks (with a circumference given), else the time. A row
/// without it is skipped.
pub(crate) fn placing_channel(map: &ColumnMap, opts: &ReadOptions) -> Channel {
    if map.get(Channel::Latitude).is_some() {
        Channel::Latitude
    } else if map.get(Channel::Distance).is_some() {
        Channel::Distance
    } else if map.get(Channel::Ticks).is_some() && opts.wheel_circumference_m.is_some() {
        Channel::Ticks
    } else {
        Channel::Time
    }
}

/// What a reader hands [`finish`] besides its samples.
pub(crate) struct Parts<'a> {
    /// The log's name.
    pub name: &'a str,
    /// The importer.
    pub format: LogFormat,
    /// The recognised columns.
    pub map: &'a ColumnMap,
    /// The times counted.
    pub clock: &'a Clock,
    /// Rows skipped for lacking a speed or a place.
    pub skipped_rows: usize,
    /// What the reader noted.
    pub notes: Vec<String>,
    /// The `#` markers inside the data (their `before_sample` set here).
    pub markers: Vec<LogMarker>,
    /// 1-based line of the header row (the channel names).
    pub header_line: usize,
    /// What the user told the importer.
    pub opts: &'a ReadOptions,
}

/// The log the samples make, with the columns `map` read and the times `clock` counted:
/// a speed column without a unit refused (saying what the log suggests), then
/// [`Log::checked`], lap numbers from the lap markers when there is no lap column, and a
/// log without position or distance placed by wheel ticks or by speed and time.
pub(crate) fn finish(mut samples: Vec<LogSample>, p: Parts<'_>) -> Result<Log, LogError> {
    if let Some(r) = p.map.get(Channel::Speed).filter(|r| r.unit_missing) {
        return Err(LogError::SpeedUnitMissing {
            line: p.header_line,
            column_number: r.index + 1,
            column: r.use_.column.clone(),
            hint: odometry::suggest_speed_unit(&samples, p.opts.metres_per_tick()),
        });
    }
    let mut notes = p.notes;
    if p.map.get(Channel::Power).is_none() {
        if let (Some(u), Some(i)) = (p.map.get(Channel::Voltage), p.map.get(Channel::Current)) {
            notes.push(format!(
                "power taken as {} × {} (the log has no power column)",
                u.use_.column, i.use_.column
            ));
        }
    }
    let mut markers = p.markers;
    markers::place_markers(&mut markers, &samples);
    let has_lap_column = p.map.get(Channel::Lap).is_some();
    let laps_from_markers = !has_lap_column && markers::lap_numbers(&markers, &mut samples);
    notes.extend(markers::note(&markers, samples.len(), laps_from_markers));
    let mut log = Log {
        name: p.name.into(),
        format: p.format,
        samples,
        columns: p.map.uses(),
        consumption_column: p
            .map
            .get(Channel::Consumption)
            .map(|r| r.use_.column.clone()),
        start_unix_s: p.clock.start_unix_s(),
        skipped_rows: p.skipped_rows,
        notes,
        markers,
        distance_source: p
            .map
            .get(Channel::Distance)
            .map(|_| super::DistanceSource::Logged),
    }
    .checked()?;
    let ticks = p.map.get(Channel::Ticks).map(|r| r.use_.column.clone());
    odometry::place(&mut log, p.opts, ticks.as_deref())?;
    Ok(log)
}
