//! [`CalibrationError`]: what cannot be fitted, and why, in words.

use thiserror::Error;

/// What cannot be fitted, and why.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CalibrationError {
    /// The design (or its simulator) is not valid.
    #[error("design: {0}")]
    Design(String),
    /// No channel tells when the motor is off, and no ranges were given.
    #[error("the log has no motor current, power or consumption column to find the coast-downs by, and no coasting ranges were given: log the motor current, or give the ranges (metres along the lap) where the car coasted")]
    NoCoastChannel,
    /// An explicit coasting range that is not on the lap.
    #[error("coasting range {index}: [{start_m}, {end_m}] m is not on the lap (0 to {lap_length_m:.1} m)")]
    BadRange {
        /// 1-based range number.
        index: usize,
        /// Start, m.
        start_m: f64,
        /// End, m.
        end_m: f64,
        /// Lap length, m.
        lap_length_m: f64,
    },
    /// An option out of range.
    #[error("calibration option `{field}` = {value}: valid range is {valid}")]
    BadOption {
        /// The option.
        field: String,
        /// The value.
        value: f64,
        /// The valid range.
        valid: String,
    },
    /// A name for `fix` that is neither coefficient.
    #[error("`{text}` is not a coefficient to hold: choose crr (the rolling resistance) or cda (the drag area C_D·A)")]
    BadFix {
        /// The text given.
        text: String,
    },
    /// No log was given.
    #[error("no logs to fit: give at least one logged lap")]
    NoLogs,
    /// No coast segment long enough.
    #[error("no usable coast-down: {candidates} coasting stretches found, none at least {min_segment_m} m long with {min_samples_per_segment} samples above {min_speed_kmh} km/h; coast longer (a few hundred metres from 30–35 km/h is ideal)")]
    NoSegments {
        /// Coasting stretches found before the length test.
        candidates: usize,
        /// The shortest segment used, m.
        min_segment_m: f64,
        /// Samples a segment needs.
        min_samples_per_segment: usize,
        /// Slowest speed used, km/h.
        min_speed_kmh: f64,
    },
    /// Too few coasting samples for the parameters.
    #[error("only {samples} coasting samples in {segments} segments: the fit needs at least {needed}; log more coast-downs, or at a higher rate")]
    TooFewSamples {
        /// Samples found.
        samples: usize,
        /// Segments they are in.
        segments: usize,
        /// Samples needed.
        needed: usize,
    },
    /// The data cannot tell C_rr from C_D·A.
    #[error("rolling resistance and C_D·A cannot be told apart from these coast-downs: their estimates are correlated at {correlation:.3} (at most {max_correlation} allowed) over speeds {speed_min_kmh:.1}–{speed_max_kmh:.1} km/h; coast over a wider speed range (e.g. from 35 km/h down to 15 km/h), or on longer stretches")]
    CannotSeparate {
        /// Correlation of the two estimates.
        correlation: f64,
        /// The limit.
        max_correlation: f64,
        /// Slowest coasting speed used, km/h.
        speed_min_kmh: f64,
        /// Fastest, km/h.
        speed_max_kmh: f64,
    },
    /// JᵀJ is singular or nearly so.
    #[error("the fit is singular (condition number of the scaled JᵀJ {condition:.2e}): the coast-downs carry no information on {what}")]
    Singular {
        /// Condition number.
        condition: f64,
        /// What cannot be determined.
        what: String,
    },
    /// The optimiser did not converge.
    #[error("the fit did not converge after {iterations} iterations ({why}); check the coast-downs are really coasting (no braking, no motor)")]
    NotConverged {
        /// Iterations made.
        iterations: usize,
        /// What the optimiser said.
        why: String,
    },
    /// A fitted value at its physical bound (zero or negative would be nonsense).
    #[error("the fitted `{parameter}` runs to its bound {value} (with {others}): the coast-downs' deceleration against speed is not the shape rolling resistance plus drag gives; check the segments for braking (into corners, before stops) or motoring, and the car's mass and the track's grade{hint}")]
    AtBound {
        /// The parameter.
        parameter: String,
        /// Its value.
        value: f64,
        /// The other fitted values, for the user to judge (`rolling_resistance = 0.0102`).
        others: String,
        /// More to say when the two were strongly correlated (hold one), or empty.
        hint: String,
    },
}
