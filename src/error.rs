//! Typed errors. Each says which field or row, which value, and what would be valid, so a
//! user can fix the input without reading the code. Nothing in the core panics on input.
//!
//! [`enum@Error`] is the one error at the top: every module's own error (a track, a design, a
//! strategy, a chart, a log, a calibration, a share link) converts into it with `From`,
//! so a caller matches one enum and `?` works across modules.

use crate::calibrate::CalibrationError;
use crate::log::LogError;
use crate::plot::PlotError;
use crate::share::ShareLinkError;
use thiserror::Error;

/// A result with the crate's [`enum@Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Every error the core returns.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A track file that cannot be read as a lap.
    #[error("track: {0}")]
    Track(#[from] TrackError),
    /// A design file or design value that is not valid.
    #[error("design: {0}")]
    Design(#[from] DesignError),
    /// A strategy that cannot be simulated as written.
    #[error("strategy: {0}")]
    Strategy(#[from] StrategyError),
    /// A chart that could not be drawn (see [`PlotError`]).
    #[error("chart: {0}")]
    Plot(#[from] PlotError),
    /// A logged lap that cannot be read or placed on the track.
    #[error("log: {0}")]
    Log(#[from] LogError),
    /// A coast-down that cannot be fitted.
    #[error("calibration: {0}")]
    Calibration(#[from] CalibrationError),
    /// A share link that cannot be opened.
    #[error("share link: {0}")]
    Share(#[from] ShareLinkError),
    /// Something that needs a lap was asked for before one was simulated.
    #[error("no lap simulated yet: simulate the lap first")]
    NoLap,
}

impl Error {
    /// The message for a person at the page: a refused field edit's plain words alone
    /// (they sit next to the field), any other error in full.
    pub fn user_message(&self) -> String {
        match self {
            Error::Design(DesignError::Field { message, .. }) => message.clone(),
            other => other.to_string(),
        }
    }
}

impl DesignError {
    /// A combination of values that is not valid, as the core's error: `field` (its
    /// dotted path) and what is wrong and what would be valid, in words.
    pub fn invalid(field: &str, message: impl Into<String>) -> Error {
        DesignError::Invalid {
            field: field.into(),
            message: message.into(),
        }
        .into()
    }
}

/// What is wrong with a track file or track data.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TrackError {
    /// The file has no data rows (or nothing at all).
    #[error("the file is empty: expected a header and at least {min_rows} data rows")]
    Empty {
        /// Rows a lap needs at least.
        min_rows: usize,
    },
    /// Too few rows to make a lap.
    #[error("only {rows} data rows: a lap needs at least {min_rows}")]
    TooFewRows {
        /// Rows found.
        rows: usize,
        /// Rows needed.
        min_rows: usize,
    },
    /// The header does not name a column the format needs.
    #[error("missing column `{column}` (found: {found}); {format} needs: {expected}")]
    MissingColumn {
        /// The column that is missing.
        column: String,
        /// The columns the header has.
        found: String,
        /// The format being read.
        format: String,
        /// All the columns the format needs.
        expected: String,
    },
    /// The header matches no known track format.
    #[error("unrecognised track file: header `{header}`; expected a table whose header names a position (latitude and longitude, such as `lat,lon,altitude (m)`, or east and north, such as `UTMX,UTMY`), the organisers' track file (`Distance from Lap Line (m),Elevation (m),UTMX,UTMY,…`), the native CSV (`distance_m,elevation_m,curvature_per_m[,east_m,north_m]`), a segment table (`type,length_m,radius_m,elevation_m`), OpenLAP's segment table (`Type,Section Length,Corner Radius`) or workbook (.xlsx), or GPX")]
    UnknownFormat {
        /// The first line of the file.
        header: String,
    },
    /// A row with a different number of fields from the header (a truncated file, say).
    #[error("row {row}: {message}")]
    BadRow {
        /// 1-based line number in the file.
        row: usize,
        /// What the CSV reader said.
        message: String,
    },
    /// A column whose meaning or unit cannot be settled: a unit the header does not give
    /// and the positions cannot decide, a unit the studio does not read, values that
    /// disagree with the positions.
    #[error("column `{column}`: {message}")]
    Column {
        /// The column as named in the file.
        column: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A cell with no value in a column every row needs.
    #[error("row {row}, column `{column}`: the cell is empty; every row needs a value here")]
    EmptyCell {
        /// 1-based line number (or sheet row).
        row: usize,
        /// Column name.
        column: String,
    },
    /// A spreadsheet workbook that cannot be read, or a sheet of it that is not valid.
    #[error("workbook: {0}")]
    Workbook(String),
    /// A logged lap from which no track can be made.
    #[error("track from a log: {0}")]
    FromLog(String),
    /// A cell that is not a number.
    #[error("row {row}, column `{column}`: `{text}` is not a number")]
    BadNumber {
        /// 1-based line number.
        row: usize,
        /// Column name.
        column: String,
        /// The text found.
        text: String,
    },
    /// A NaN or infinite value.
    #[error("row {row}, column `{column}`: {value} is not a finite number")]
    NonFinite {
        /// 1-based line number.
        row: usize,
        /// Column name.
        column: String,
        /// The value read.
        value: f64,
    },
    /// A finite sample value far outside anything a lap has (it would overflow the
    /// resampling and smoothing into NaN or infinity).
    #[error("row {row}, {column}: {value} is out of range; valid range is {valid}")]
    SampleOutOfRange {
        /// 1-based line number (or point number for GPX).
        row: usize,
        /// Which quantity: `elevation`, `plan coordinate` or `curvature`.
        column: String,
        /// The value read (after any projection to metres).
        value: f64,
        /// The valid range.
        valid: String,
    },
    /// A lap longer than the studio simulates (each metre is a step in memory).
    #[error("the lap is {length_m} m long: at most {max_m} m is supported (check the distances' units and the last row)")]
    TooLong {
        /// The lap length read, m.
        length_m: f64,
        /// The longest lap accepted, m.
        max_m: f64,
    },
    /// Distances that do not increase.
    #[error("row {row}: distance {distance_m} m is not greater than the previous row's {previous_m} m; distances must increase strictly")]
    DistanceNotIncreasing {
        /// 1-based line number.
        row: usize,
        /// The distance on this row, m.
        distance_m: f64,
        /// The previous row's distance, m.
        previous_m: f64,
    },
    /// The lap does not come back to its start.
    #[error("the lap does not close: the end is {gap_m:.2} m from the start (at most {tolerance_m} m allowed)")]
    NotClosed {
        /// Plan distance from the last point to the first, m.
        gap_m: f64,
        /// The tolerance, m.
        tolerance_m: f64,
    },
    /// The lap does not come back to its start elevation.
    #[error("the lap does not close in height: it ends {gap_m:.2} m from its start elevation (at most {tolerance_m} m allowed)")]
    NotClosedInHeight {
        /// Elevation difference end − start, m.
        gap_m: f64,
        /// The tolerance, m.
        tolerance_m: f64,
    },
    /// An elevation sample far from its neighbours (a GPS or survey glitch).
    #[error("elevation spike at {distance_m:.1} m (row {row}): {elevation_m} m is {deviation_m:.2} m from the median of the points within ±{window_m} m (at most {threshold_m} m allowed)")]
    ElevationSpike {
        /// 1-based line number (or point number for GPX).
        row: usize,
        /// Position, m.
        distance_m: f64,
        /// The elevation read, m.
        elevation_m: f64,
        /// Distance from the local median, m.
        deviation_m: f64,
        /// Half-window, m.
        window_m: f64,
        /// Threshold, m.
        threshold_m: f64,
    },
    /// A segment-table row that is not valid.
    #[error("row {row}: {message}")]
    BadSegment {
        /// 1-based line number.
        row: usize,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A GPX file that cannot be used.
    #[error("GPX: {0}")]
    Gpx(String),
    /// A smoothing window or resampling step out of range.
    #[error("track option `{field}` = {value}: valid range is {valid}")]
    BadOption {
        /// Option name.
        field: String,
        /// Value given.
        value: f64,
        /// Valid range.
        valid: String,
    },
    /// An unknown built-in track name.
    #[error("no built-in track `{name}`; built-in tracks: {known}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names there are.
        known: String,
    },
}

/// What is wrong with a design.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DesignError {
    /// The file is not valid JSON for the schema (unknown field, wrong type, …).
    #[error("{0}")]
    Parse(String),
    /// A schema version this build does not read.
    #[error("this design file is of schema {found}: {why}")]
    Schema {
        /// The version in the file.
        found: u64,
        /// Why it cannot be read, and what to do.
        why: String,
    },
    /// A value outside its valid range (said in words and the editor's units: which
    /// field, the value, what would be valid).
    #[error("{}", crate::labels::out_of_range_words(.field, *.value, .valid))]
    OutOfRange {
        /// Dotted path of the field, e.g. `vehicle.vehicle_mass_kg`.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range, e.g. `(0, 1000] kg`.
        valid: String,
    },
    /// A combination of values that is not valid.
    #[error("{}: {message}", crate::labels::key_label(.field))]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// What is wrong and what would be valid.
        message: String,
    },
    /// A field edit the design refused, in plain words for the person at the field
    /// (`Vehicle mass must be more than 0 and at most 2000 kg`), in the units it shows.
    #[error("{message}")]
    Field {
        /// Dotted path of the field edited.
        field: String,
        /// What is wrong and what would be valid, in the field's own units.
        message: String,
    },
    /// A motor id that is not in the catalogue.
    #[error("no motor “{id}” in the catalogue; it has: {known}")]
    UnknownMotor {
        /// The id asked for.
        id: String,
        /// The ids there are.
        known: String,
    },
    /// A fuel-cell id that is not in the catalogue.
    #[error("no fuel cell “{id}” in the catalogue; it has: {known}")]
    UnknownFuelCell {
        /// The id asked for.
        id: String,
        /// The ids there are.
        known: String,
    },
}

/// What is wrong with a strategy's shape (its physics is reported as violations instead).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StrategyError {
    /// The strategy is not valid JSON for a list of sections.
    #[error("{0}")]
    Parse(String),
    /// No sections at all.
    #[error("the strategy has no sections: it needs at least one motoring section from the start and a braking section to the stop")]
    Empty,
    /// A section value out of range (said in words: `section 3: start 1485 m is out of
    /// range: it must be at least 0 and less than 1319.6 m (the lap's length)`).
    #[error("section {index}: {}", crate::labels::section_range_words(.field, *.value, .valid))]
    OutOfRange {
        /// 1-based section number.
        index: usize,
        /// Field name.
        field: String,
        /// Value given.
        value: f64,
        /// Valid range.
        valid: String,
    },
    /// An edit of the strategy that cannot be made (a section added past the lap's end,
    /// where there is no room, …): what and why, in words.
    #[error("{0}")]
    Refused(String),
    /// Two sections that overlap.
    #[error("sections {first} and {second} overlap: section {first} ends at {first_end_m} m but section {second} starts at {second_start_m} m; a section must start after the previous one ends")]
    Overlap {
        /// 1-based number of the earlier section.
        first: usize,
        /// 1-based number of the later section.
        second: usize,
        /// End of the earlier one, m.
        first_end_m: f64,
        /// Start of the later one, m.
        second_start_m: f64,
    },
}
