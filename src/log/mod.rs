//! Logged laps: a team's own GPS/telemetry log, read from its text, map-matched onto a
//! [`Track`](crate::track::Track), resampled onto the simulator's positions for an overlay,
//! and handed to [`crate::calibrate`] for the coast-down fit.
//!
//! Formats, recognised from the content ([`Log::from_text`]), one importer each:
//! - [`csv`]: a CSV whose header names its columns (`lat,lng,speed_kmh`, `time_s,distance_m,
//!   speed (m/s),current_a`, `Time,State,Ticks,Speed,…,Amps`, …); units come from the header
//!   (a speed without one is refused unless [`ReadOptions::speed_unit`] says it); TrackAddict
//!   and other phone loggers' files (RaceRender's data format) with their `#` comment lines
//!   inside the data read as markers (`markers`: lap boundaries, pit lane);
//! - [`gpx`]: GPX track points with `<time>` and, optionally, a speed (GPX 1.0 `<speed>` or a
//!   `…:speed` extension such as Garmin's `gpxtpx:speed`);
//! - [`racechrono`]: RaceChrono's CSV export (any preamble, with or without `Track name`,
//!   lap timing or data logging; then rows of channel names, units and sources; a blank cell
//!   means "no update"; a channel logged from several sources read from the GPS).
//!
//! A log with neither position nor distance is placed by the distance travelled: from wheel
//! ticks and the circumference given ([`ReadOptions`]), else from its speed and time
//! (`odometry`); the laps then come from its lap markers or the track's length.
//!
//! [`matching`] places each sample on the lap (distance along it, lateral offset, lap
//! number), reconstructs time where the log has none, and resamples the log onto given
//! positions ([`matching::MatchedLog::overlay`]); [`geo`] holds the [`GeoFrame`] that takes
//! latitude/longitude into the track's plan.
//!
//! Shared by the importers: header recognition (which channel and unit a column is) in
//! `columns`, cell parsing (numbers, seconds, ISO-8601) in `cells`, rows into samples and a checked
//! [`Log`] in `rows`; [`LogError`] in `error`.
//! This file holds the log itself ([`Log`], [`LogSample`], [`LogSummary`]), what its
//! columns were read as, and [`Log::from_text`], which picks the importer.
//!
//! Units inside: seconds, metres, m/s, A, W, degrees for latitude/longitude. Times are
//! seconds since the log's first time stamp. Nothing here reads files or a clock: the
//! caller passes the text.

mod cells;
mod columns;
pub mod compare;
pub mod csv;
mod distance;
mod error;
pub mod geo;
pub mod gpx;
mod markers;
pub mod matching;
mod odometry;
mod onto;
mod options;
pub mod racechrono;
mod report;
mod rows;

pub use compare::{
    difference_text, speed_difference, SpeedDifference, DIFFERENCE_WINDOW_M, FLYING_START_KMH,
};
pub use onto::{geo_frame, match_onto};
pub use report::match_report_text;

pub use error::LogError;
pub use geo::GeoFrame;
pub use markers::{LogMarker, MarkerKind};
pub use matching::{
    match_log, LapMatch, MatchOptions, MatchReport, MatchedLog, MatchedSample, Overlay,
    OverlayOptions, UnmatchReason, Unmatched,
};
pub use odometry::DistanceSource;
pub use options::{ReadOptions, SpeedUnit, SPEED_UNIT_CHOICES};

use serde::Serialize;

/// Fewest samples a log needs (with a speed and a place) to be of any use.
pub const MIN_SAMPLES: usize = 10;

/// Below this speed everywhere, m/s, a log counts as "all zero speeds" (a logger that never
/// saw the car move, or a speed column that is really something else).
pub const MOVING_SPEED_MPS: f64 = 0.5;

/// Which importer read a log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LogFormat {
    /// A CSV with a header naming its columns ([`csv`]).
    Csv,
    /// GPX track points ([`gpx`]).
    Gpx,
    /// RaceChrono CSV v3 ([`racechrono`]).
    Racechrono,
    /// TrackAddict's CSV (RaceRender's data format: a `# RaceRender Data` preamble, `#`
    /// markers inside the data), read by [`csv`].
    Trackaddict,
}

impl LogFormat {
    /// The format's name as a person writes it (`RaceChrono`, `TrackAddict`, …).
    pub fn name(self) -> &'static str {
        match self {
            LogFormat::Csv => "CSV",
            LogFormat::Gpx => "GPX",
            LogFormat::Racechrono => "RaceChrono",
            LogFormat::Trackaddict => "TrackAddict",
        }
    }
}

/// What a column of the file was read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Channel {
    /// Latitude, degrees north.
    Latitude,
    /// Longitude, degrees east.
    Longitude,
    /// Speed (stored in m/s).
    Speed,
    /// Time (stored in s since the first sample).
    Time,
    /// Distance along the lap or travelled (stored in m).
    Distance,
    /// Motor (or battery) current (stored in A).
    Current,
    /// Motor (or electrical) power (stored in W).
    Power,
    /// A consumption or energy channel, kept as logged (unit as in the file).
    Consumption,
    /// The lap number as the logger counted it (RaceChrono's `lap_number`, TrackAddict's
    /// `Lap`).
    Lap,
    /// Wheel ticks (a running count, or counts per sample), turned into distance with the
    /// wheel circumference given in [`ReadOptions`].
    Ticks,
    /// Voltage where the current is measured (battery, bus or joulemeter; stored in V):
    /// with a current and no power column, the power is their product.
    Voltage,
}

/// One column of the file and how it was read.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnUse {
    /// The column as named in the file.
    pub column: String,
    /// What it was read as.
    pub channel: Channel,
    /// The unit it was read in (`km/h`, `m/s`, `s`, `ISO-8601`, `deg`, …).
    pub unit: String,
    /// The source the file names for it (RaceChrono's `100: gps`, `calc`, `200: obd`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
}

/// One logged sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogSample {
    /// 1-based line of the file (the track point's number for GPX).
    pub line: usize,
    /// Time since the log's first time stamp, s (`None` when the log has no time).
    pub time_s: Option<f64>,
    /// Latitude, degrees (with `lon_deg`, or neither).
    pub lat_deg: Option<f64>,
    /// Longitude, degrees.
    pub lon_deg: Option<f64>,
    /// Distance column as logged, m (along the lap, or travelled since the start).
    pub distance_m: Option<f64>,
    /// Speed, m/s (≥ 0).
    pub speed_mps: f64,
    /// Motor current, A.
    pub current_a: Option<f64>,
    /// Motor power, W: the power column's, or else the product of the voltage and current
    /// columns.
    pub power_w: Option<f64>,
    /// Voltage, V.
    pub voltage_v: Option<f64>,
    /// Consumption channel, in the file's unit.
    pub consumption: Option<f64>,
    /// Lap number as the logger counted it (a lap column, or the log's lap markers).
    pub lap: Option<u32>,
    /// Wheel ticks as logged.
    pub ticks: Option<f64>,
}

impl LogSample {
    /// A sample with only a speed (the other fields `None`).
    pub fn new(line: usize, speed_mps: f64) -> LogSample {
        LogSample {
            line,
            time_s: None,
            lat_deg: None,
            lon_deg: None,
            distance_m: None,
            speed_mps,
            current_a: None,
            power_w: None,
            voltage_v: None,
            consumption: None,
            lap: None,
            ticks: None,
        }
    }

    /// Latitude and longitude together, when the sample has them.
    pub fn lat_lon(&self) -> Option<(f64, f64)> {
        self.lat_deg.zip(self.lon_deg)
    }
}

/// A parsed log: samples in file order, with what each column was read as.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// Name shown to the user (the file name, say).
    pub name: String,
    /// The importer that read it.
    pub format: LogFormat,
    /// The samples, in file order, each with a speed and a place (position or distance).
    pub samples: Vec<LogSample>,
    /// The columns used and how.
    pub columns: Vec<ColumnUse>,
    /// The consumption column's name, when there is one (its values are kept as logged).
    pub consumption_column: Option<String>,
    /// Absolute time of the first sample, s since 1970-01-01 UTC, when the log's times are
    /// absolute (ISO-8601 or Unix time).
    pub start_unix_s: Option<f64>,
    /// Data rows skipped for lacking a speed or a place (blank cells: "no update").
    pub skipped_rows: usize,
    /// Assumptions the reader made (a unit it was told, a duplicate column it ignored…).
    pub notes: Vec<String>,
    /// The `#` comment lines inside the data (lap markers, pit lane, …).
    pub markers: Vec<LogMarker>,
    /// Where the samples' distance came from (`None`: they carry positions, no distance).
    pub distance_source: Option<DistanceSource>,
}

/// What an import produced, for the user to check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogSummary {
    /// Name.
    pub name: String,
    /// Importer.
    pub format: LogFormat,
    /// Samples read.
    pub samples: usize,
    /// Data rows skipped (no speed or no place on them).
    pub skipped_rows: usize,
    /// Columns used and how.
    pub columns: Vec<ColumnUse>,
    /// Whether samples carry latitude/longitude.
    pub has_position: bool,
    /// Whether samples carry a distance.
    pub has_distance: bool,
    /// Whether samples carry time.
    pub has_time: bool,
    /// Time from the first to the last sample, s (when logged).
    pub duration_s: Option<f64>,
    /// Mean sampling rate, Hz (when time is logged).
    pub rate_hz: Option<f64>,
    /// Slowest and fastest speed, km/h.
    pub speed_range_kmh: [f64; 2],
    /// Whether a current, power or consumption channel is there (coasting can be found).
    pub has_motor_channel: bool,
    /// Absolute start, s since 1970 UTC (when logged).
    pub start_unix_s: Option<f64>,
    /// Assumptions the reader made.
    pub notes: Vec<String>,
    /// Where the distance came from (`null`: positions place the log).
    pub distance_source: Option<DistanceSource>,
    /// `#` markers inside the data.
    pub markers: Vec<LogMarker>,
    /// Laps numbered by the logger (a lap column or lap markers), when there are any.
    pub logged_laps: Option<usize>,
}

impl Log {
    /// The samples with a position, as the points a track is made from
    /// ([`crate::track::from_log::track_from_log`]).
    pub fn lap_points(&self) -> Vec<crate::track::from_log::LapPoint> {
        self.samples
            .iter()
            .filter_map(|s| {
                Some(crate::track::from_log::LapPoint {
                    line: s.line,
                    lat_deg: s.lat_deg?,
                    lon_deg: s.lon_deg?,
                    time_s: s.time_s,
                    speed_mps: Some(s.speed_mps),
                })
            })
            .collect()
    }

    /// Read a log from its text, recognising the format from the content: a RaceChrono
    /// export by its preamble (`This file is created using RaceChrono` or `Format,3`),
    /// GPX by its XML prolog or `<gpx` element, anything else as a CSV with a header
    /// (TrackAddict's by its `# RaceRender Data` first line). Nothing is assumed beyond the
    /// file: see [`Log::from_text_with`] for a speed unit or a wheel circumference.
    pub fn from_text(name: &str, text: &str) -> Result<Log, LogError> {
        Log::from_text_with(name, text, &ReadOptions::default())
    }

    /// [`Log::from_bytes`] with what the file does not say ([`ReadOptions`]).
    pub fn from_bytes_with(name: &str, bytes: &[u8], opts: &ReadOptions) -> Result<Log, LogError> {
        let text = std::str::from_utf8(bytes).map_err(|e| LogError::NotText {
            offset: e.valid_up_to(),
        })?;
        Log::from_text_with(name, text, opts)
    }

    /// [`Log::from_text`] with what the file does not say: the unit of a speed column
    /// whose header names none, the wheel's circumference for wheel ticks.
    pub fn from_text_with(name: &str, text: &str, opts: &ReadOptions) -> Result<Log, LogError> {
        opts.validate()?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let first = text
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty())
            .unwrap_or("");
        if first.is_empty() {
            return Err(LogError::Empty {
                min_samples: MIN_SAMPLES,
            });
        }
        if first.starts_with("<?xml") || first.starts_with("<gpx") {
            gpx::read(name, text)
        } else if racechrono::looks_like(text) {
            racechrono::read_with(name, text, opts)
        } else {
            csv::read_with(name, text, opts)
        }
    }

    /// [`Log::from_text`] from bytes (a dropped file), refusing what is not UTF-8.
    pub fn from_bytes(name: &str, bytes: &[u8]) -> Result<Log, LogError> {
        Log::from_bytes_with(name, bytes, &ReadOptions::default())
    }

    /// Whether the samples carry latitude/longitude.
    pub fn has_position(&self) -> bool {
        self.samples.iter().any(|s| s.lat_lon().is_some())
    }

    /// Whether the samples carry a distance.
    pub fn has_distance(&self) -> bool {
        self.samples.iter().any(|s| s.distance_m.is_some())
    }

    /// Whether the samples carry time.
    pub fn has_time(&self) -> bool {
        self.samples.iter().any(|s| s.time_s.is_some())
    }

    /// Whether a current, power or consumption channel is there.
    pub fn has_motor_channel(&self) -> bool {
        self.samples
            .iter()
            .any(|s| s.current_a.is_some() || s.power_w.is_some() || s.consumption.is_some())
    }

    /// The summary of what the import produced.
    pub fn summary(&self) -> LogSummary {
        let times: Vec<f64> = self.samples.iter().filter_map(|s| s.time_s).collect();
        let duration_s = match (times.first(), times.last()) {
            (Some(a), Some(b)) if times.len() > 1 => Some(b - a),
            _ => None,
        };
        let rate_hz = duration_s
            .filter(|d| *d > 0.0)
            .map(|d| (times.len() - 1) as f64 / d);
        let (lo, hi) = self
            .samples
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
                (lo.min(s.speed_mps), hi.max(s.speed_mps))
            });
        LogSummary {
            name: self.name.clone(),
            format: self.format,
            samples: self.samples.len(),
            skipped_rows: self.skipped_rows,
            columns: self.columns.clone(),
            has_position: self.has_position(),
            has_distance: self.has_distance(),
            has_time: self.has_time(),
            duration_s,
            rate_hz,
            speed_range_kmh: [if lo.is_finite() { lo * 3.6 } else { 0.0 }, hi * 3.6],
            has_motor_channel: self.has_motor_channel(),
            start_unix_s: self.start_unix_s,
            notes: self.notes.clone(),
            distance_source: self.distance_source,
            markers: self.markers.clone(),
            logged_laps: {
                let laps: std::collections::BTreeSet<u32> =
                    self.samples.iter().filter_map(|s| s.lap).collect();
                (!laps.is_empty()).then_some(laps.len())
            },
        }
    }

    /// The checks every importer's output goes through: enough samples, finite values,
    /// speeds ≥ 0 and not all zero, latitude/longitude in range, time never backwards.
    pub(crate) fn checked(self) -> Result<Log, LogError> {
        if self.samples.len() < MIN_SAMPLES {
            return Err(LogError::TooFewSamples {
                samples: self.samples.len(),
                min_samples: MIN_SAMPLES,
            });
        }
        let mut previous: Option<f64> = None;
        let mut max_v = 0.0f64;
        for s in &self.samples {
            let fields: [(&str, Option<f64>); 10] = [
                ("speed", Some(s.speed_mps)),
                ("time", s.time_s),
                ("latitude", s.lat_deg),
                ("longitude", s.lon_deg),
                ("distance", s.distance_m),
                ("current", s.current_a),
                ("power", s.power_w),
                ("voltage", s.voltage_v),
                ("consumption", s.consumption),
                ("wheel ticks", s.ticks),
            ];
            for (column, v) in fields {
                if let Some(v) = v {
                    if !v.is_finite() {
                        return Err(LogError::NonFinite {
                            line: s.line,
                            column: column.into(),
                            value: v,
                        });
                    }
                }
            }
            if s.speed_mps < 0.0 {
                return Err(LogError::OutOfRange {
                    line: s.line,
                    column: "speed".into(),
                    value: s.speed_mps,
                    valid: "≥ 0 m/s (a speed is a magnitude)".into(),
                });
            }
            if let Some(t) = s.ticks.filter(|v| *v < 0.0) {
                return Err(LogError::OutOfRange {
                    line: s.line,
                    column: "wheel ticks".into(),
                    value: t,
                    valid: "≥ 0 (a count of wheel ticks)".into(),
                });
            }
            if let Some(lat) = s.lat_deg.filter(|v| v.abs() > 90.0) {
                return Err(LogError::OutOfRange {
                    line: s.line,
                    column: "latitude".into(),
                    value: lat,
                    valid: "[-90, 90] degrees".into(),
                });
            }
            if let Some(lon) = s.lon_deg.filter(|v| v.abs() > 180.0) {
                return Err(LogError::OutOfRange {
                    line: s.line,
                    column: "longitude".into(),
                    value: lon,
                    valid: "[-180, 180] degrees".into(),
                });
            }
            if let Some(t) = s.time_s {
                if let Some(p) = previous {
                    if t < p {
                        return Err(LogError::TimeBackwards {
                            line: s.line,
                            time_s: t,
                            previous_s: p,
                        });
                    }
                }
                previous = Some(t);
            }
            max_v = max_v.max(s.speed_mps);
        }
        if max_v < MOVING_SPEED_MPS {
            return Err(LogError::AllSpeedsZero {
                samples: self.samples.len(),
                max_kmh: max_v * 3.6,
            });
        }
        Ok(self)
    }
}
