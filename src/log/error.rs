//! [`LogError`]: what is wrong with a log file, or with matching it onto a track.

use thiserror::Error;

/// What is wrong with a log file, or with matching it onto a track. Each says which line,
/// which column and what would be valid.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LogError {
    /// Nothing in the file (or only blank lines and comments).
    #[error("the log is empty: expected a header and at least {min_samples} samples")]
    Empty {
        /// Samples a log needs at least.
        min_samples: usize,
    },
    /// The bytes are not UTF-8 text.
    #[error(
        "the log is not UTF-8 text (invalid byte at offset {offset}); export it as CSV or GPX text"
    )]
    NotText {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// The content matches no supported log format.
    #[error("unrecognised log file: first line `{first_line}`; expected a CSV with a header naming its columns (e.g. `time_s,lat,lon,speed_kmh`), GPX (`<?xml …><gpx …>`) or a RaceChrono CSV v3 export (`This file is created using RaceChrono …`)")]
    UnknownFormat {
        /// The first non-blank line (cut to 120 characters).
        first_line: String,
    },
    /// No speed column (or no speed in a GPX file).
    #[error("no speed in the log (columns found: {found}); name a column `speed_kmh`, `speed_mps`, `speed (km/h)` or `speed (m/s)`")]
    NoSpeed {
        /// The columns (or the GPX fields) that were found.
        found: String,
    },
    /// Neither latitude/longitude, nor a distance, nor a time (or wheel ticks) to integrate.
    #[error("the log has no place: no latitude and longitude, no distance column, and no time or wheel ticks to work the distance out from (columns found: {found}); name them `lat`,`lon` (or `latitude`,`longitude`, `lng`), `distance_m`, or `time_s` beside the speed")]
    NoPlace {
        /// The columns found.
        found: String,
    },
    /// A speed column whose header names no unit, and no unit chosen for it.
    #[error("line {line}, column {column_number} (`{column}`): the speed's header names no unit, and a unit is never guessed; choose km/h, m/s or mph (on the command line `--speed-unit km/h`, in the page the speed unit choice), or name the column `{column} (km/h)`{hint}")]
    SpeedUnitMissing {
        /// 1-based line of the header.
        line: usize,
        /// 1-based column number.
        column_number: usize,
        /// The column as written in the header.
        column: String,
        /// What the log's positions or wheel ticks suggest (`; its positions and times
        /// suggest km/h …`), or empty.
        hint: String,
    },
    /// Wheel ticks but neither a circumference to turn them into distance nor a time to
    /// integrate the speed over.
    #[error("column `{column}` counts wheel ticks, but the log has no position, no distance and no time: give the wheel circumference (`--wheel-circumference-m 1.73` on the command line, the wheel circumference field in the page) to place it by its ticks")]
    TicksNeedCircumference {
        /// The tick column.
        column: String,
    },
    /// A speed unit that is none of the choices.
    #[error("speed unit `{text}` is not known; choose km/h, m/s or mph")]
    BadSpeedUnit {
        /// The text given.
        text: String,
    },
    /// A lap number that is not a whole number ≥ 0.
    #[error(
        "line {line}, column `{column}`: lap number `{text}` is not a whole number of 0 or more"
    )]
    BadLap {
        /// 1-based line number.
        line: usize,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// A latitude without a longitude or the other way round.
    #[error("column `{present}` has no partner: a log with `{present}` needs `{missing}` too (columns found: {found})")]
    HalfPosition {
        /// The column that is there.
        present: String,
        /// The one that is missing.
        missing: String,
        /// The columns found.
        found: String,
    },
    /// A unit this reader does not know.
    #[error("column `{column}`: unit `{unit}` is not known; valid units: {valid}")]
    UnknownUnit {
        /// The column as written in the header.
        column: String,
        /// The unit read from it.
        unit: String,
        /// The units that column may have.
        valid: String,
    },
    /// A row that the CSV reader cannot split (ragged, bad quoting).
    #[error("line {line}: {message}")]
    BadRow {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A cell that is not a number.
    #[error("line {line}, column `{column}`: `{text}` is not a number")]
    BadNumber {
        /// 1-based line number.
        line: usize,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// A time that is neither seconds nor ISO-8601.
    #[error("line {line}, column `{column}`: `{text}` is not a time; give seconds (`12.5`) or ISO-8601 (`2025-05-24T10:15:30.5Z`)")]
    BadTime {
        /// 1-based line number.
        line: usize,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// A NaN or infinite value.
    #[error("line {line}, column `{column}`: {value} is not a finite number")]
    NonFinite {
        /// 1-based line number.
        line: usize,
        /// The column.
        column: String,
        /// The value read.
        value: f64,
    },
    /// A value outside what the quantity can be.
    #[error("line {line}, column `{column}`: {value} is out of range; valid: {valid}")]
    OutOfRange {
        /// 1-based line number.
        line: usize,
        /// The column.
        column: String,
        /// The value (in the file's unit).
        value: f64,
        /// What would be valid.
        valid: String,
    },
    /// Timestamps that go backwards.
    #[error("line {line}: time {time_s} s is before the previous sample's {previous_s} s; timestamps must not go backwards (a log joined from two files, or a clock reset?)")]
    TimeBackwards {
        /// 1-based line number.
        line: usize,
        /// Time on this line, s since the first sample.
        time_s: f64,
        /// The previous sample's time, s since the first sample.
        previous_s: f64,
    },
    /// Too few usable samples.
    #[error("only {samples} samples with a speed and a place: a log needs at least {min_samples}")]
    TooFewSamples {
        /// Samples found.
        samples: usize,
        /// Samples needed.
        min_samples: usize,
    },
    /// The car never moved in the log.
    #[error("every one of the {samples} speeds is zero (the fastest is {max_kmh:.2} km/h): the car never moved in this log, or the speed column is something else")]
    AllSpeedsZero {
        /// Samples.
        samples: usize,
        /// The fastest speed in the log, km/h.
        max_kmh: f64,
    },
    /// A GPX file that cannot be read as a log.
    #[error("GPX: {0}")]
    Gpx(String),
    /// A RaceChrono export that cannot be read.
    #[error("RaceChrono export, line {line}: {message}")]
    RaceChrono {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// No sample lies on the track.
    #[error("no sample of the log lies on track `{track}`: the nearest is {nearest_m:.0} m from it (at most {max_offset_m} m allowed); is the log from another place, or for another track?")]
    NothingMatches {
        /// The track's name.
        track: String,
        /// Distance from the nearest sample to the track, m.
        nearest_m: f64,
        /// The largest offset a match may have, m.
        max_offset_m: f64,
    },
    /// An option out of range.
    #[error("option `{field}` = {value}: valid range is {valid}")]
    BadOption {
        /// The option.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range.
        valid: String,
    },
    /// An option typed as text that is not what it should be.
    #[error("{field}: `{text}` is not valid; give {valid}")]
    BadOptionText {
        /// The option.
        field: String,
        /// The text given.
        text: String,
        /// What would be valid.
        valid: String,
    },
    /// A geographic frame that cannot be built (too few or degenerate reference points).
    #[error("geographic frame: {0}")]
    Frame(String),
}
