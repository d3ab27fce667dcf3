//! Coast-down calibration: the rolling-resistance coefficient C_rr and the drag area
//! C_D·A (optionally the coasting effective mass) fitted to the coasting parts of a
//! logged lap (docs/model.md#the-coast-down-fit).
//!
//! The fit compares the logged speeds with the **model's own** speed-against-distance
//! solution through the track's grade and corners: from each coast segment's start the
//! coasting equation
//!
//! `m_coast · v dv/dx = −(½ ρ C_D A v² + C_rr M g cos θ + M g sin θ + F_corner(v, κ))`
//!
//! is integrated along the track with the simulator's scheme (`v²_{i+1} = v²_i + 2 a_i Δx`,
//! resistances held over each step at their value at node `i`, the same cornering map), so
//! a calibrated design reproduces the log in the simulator. No speed is differentiated.
//! The parameters are found by nonlinear least squares on the speed residuals
//! (Levenberg–Marquardt, `rmpfit`, a MINPACK port); each segment's start speed is fitted
//! too by default, so one noisy first sample does not bias a whole segment.
//!
//! Coasting is where the logged motor current (else power, else consumption) is zero, or
//! in ranges given in metres along the lap. The 95 % intervals come from the Jacobian at
//! the optimum, `cov = σ² (JᵀJ)⁻¹` with `σ² = RSS/(n − p)`, and Student's t quantile with
//! `n − p` degrees of freedom; they assume independent speed errors, so for a logger that
//! filters its speed they are optimistic.
//!
//! Coasts over a narrow speed range cannot split the road load between rolling resistance
//! (constant) and drag (growing as v²): the two estimates are then strongly correlated and
//! their intervals wide. That is answered, not refused: both values with their honest
//! intervals, the correlation, and the **road load** `F(v) = M g C_rr + ½ ρ C_D·A v²` with
//! its 95 % band from the covariance ([`RoadLoad`]), well determined over the coasted
//! speeds even when the split is not, and what the lap mostly needs; in words, whether the
//! split is determined and what would determine it. One of the two can be held at the
//! design's value ([`CalibrationOptions::fix`]), and several logs of one car fitted at once
//! ([`calibrate_logs`]).
//!
//! What cannot be fitted is refused in words ([`CalibrationError`]): too few coasting
//! samples, no segment long enough, a singular fit, a value at its bound (braking or
//! motoring in the coasts), a fit that does not converge, and, only when asked for with
//! [`CalibrationOptions::max_correlation`] below 1, estimates correlated beyond it.
//! [`calibrated_design`] returns the design with the fitted values and their provenance.
//!
//! Files: the error in `error.rs`, the model in `model.rs`, the coast segments in
//! `segments.rs`, the least-squares fit and [`calibrate`] in `fit.rs`, the road load and
//! the verdict on the split in `road_load.rs`, the result and [`calibrated_design`] in
//! `report.rs`, the fit in words in `text.rs`; the options here.

mod error;
mod fit;
mod model;
mod report;
mod road_load;
mod segments;
mod text;

pub use error::CalibrationError;
pub use fit::{calibrate, calibrate_logs, student_t_975};
pub use model::{CoastModel, CoastParams};
pub use report::{calibrated_design, Calibration, Ci95};
pub use road_load::{RoadLoad, Split};
pub use segments::CoastSegment;
pub use text::{calibration_text, parse_coast_ranges};

use serde::{Deserialize, Serialize};

/// One of the two coefficients held at the design's value while the other is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fixed {
    /// The rolling-resistance coefficient C_rr held (a tyre maker's figure, say).
    Crr,
    /// The drag area C_D·A held (from a wind tunnel or CFD, say).
    Cda,
}

impl Fixed {
    /// From its name as the command line and the page spell it: `crr` or `cda` (any case,
    /// `C_D·A` and `rolling_resistance` too); blank or `none` holds neither (`Ok(None)`).
    pub fn parse(text: &str) -> Result<Option<Fixed>, CalibrationError> {
        let t: String = text
            .trim()
            .to_ascii_lowercase()
            .chars()
            .filter(|c| c.is_ascii_alphanumeric())
            .collect();
        match t.as_str() {
            "" | "none" => Ok(None),
            "crr" | "rollingresistance" => Ok(Some(Fixed::Crr)),
            "cda" | "cdda" | "draga" | "dragarea" => Ok(Some(Fixed::Cda)),
            _ => Err(CalibrationError::BadFix {
                text: text.trim().into(),
            }),
        }
    }

    /// The name as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            Fixed::Crr => "crr",
            Fixed::Cda => "cda",
        }
    }
}

/// Options of [`calibrate`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CalibrationOptions {
    /// Coasting ranges, metres along the lap `[start, end]` (a start after the end wraps
    /// over the lap line), applied in every lap. Empty (the default): found from the log's
    /// motor current (else power, else consumption) being zero.
    pub ranges_m: Vec<[f64; 2]>,
    /// |current| at or below this counts as motor off, A. Default 0.05 A.
    pub zero_current_a: f64,
    /// |power| at or below this counts as motor off, W. Default 1 W.
    pub zero_power_w: f64,
    /// |consumption| at or below this counts as motor off (file's unit). Default 1e-6.
    pub zero_consumption: f64,
    /// Metres dropped at each end of a coasting stretch found from the log (the motor
    /// winding down, the logger's lag). Default 5 m.
    pub trim_m: f64,
    /// Metres before each mandatory stop (the lap line included) left out of stretches
    /// found from the log: the car brakes there with the motor off. Default 150 m.
    pub exclude_before_stops_m: f64,
    /// Shortest coast segment used, m. Default 50 m.
    pub min_segment_m: f64,
    /// Slowest speed used, km/h (GPS speed is poor at walking pace, and a car about to
    /// stop is braking). Default 8 km/h.
    pub min_speed_kmh: f64,
    /// Two samples further apart than this along the track break a segment, m. Default 30 m.
    pub max_gap_m: f64,
    /// Fewest coasting samples in all. Default 30.
    pub min_samples: usize,
    /// Fit the coasting effective mass too (identifiable only on a track with real
    /// grades: on the flat, mass scales both resistances alike). Default false.
    pub fit_coast_mass: bool,
    /// Fit each segment's start speed (default true) rather than take its first logged
    /// speed as exact.
    pub fit_start_speeds: bool,
    /// Largest |correlation| between the C_rr and C_D·A estimates accepted. Default 1: a
    /// strong correlation is answered with wide intervals and the road load, not refused;
    /// set it below 1 (0.99, say) to refuse such coasts instead.
    pub max_correlation: f64,
    /// Hold C_rr or C_D·A at the design's value and fit only the other. Default: neither.
    pub fix: Option<Fixed>,
    /// When the log has time: place each segment's samples along the track by the logged
    /// speed integrated over time, offset onto the matched positions by least squares
    /// (default true). GPS position noise of a few metres otherwise biases the fit (a
    /// model evaluated at noisy positions: C_rr high by about 15 % at 5 m of noise).
    pub positions_from_speed: bool,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            ranges_m: Vec::new(),
            zero_current_a: 0.05,
            zero_power_w: 1.0,
            zero_consumption: 1.0e-6,
            trim_m: 5.0,
            exclude_before_stops_m: 150.0,
            min_segment_m: 50.0,
            min_speed_kmh: 8.0,
            max_gap_m: 30.0,
            min_samples: 30,
            fit_coast_mass: false,
            fit_start_speeds: true,
            max_correlation: 1.0,
            fix: None,
            positions_from_speed: true,
        }
    }
}

impl CalibrationOptions {
    fn validate(&self, lap_length_m: f64) -> Result<(), CalibrationError> {
        for (field, value, lo, hi) in [
            ("zero_current_a", self.zero_current_a, 0.0, 100.0),
            ("zero_power_w", self.zero_power_w, 0.0, 1.0e4),
            ("zero_consumption", self.zero_consumption, 0.0, 1.0e9),
            ("trim_m", self.trim_m, 0.0, 1.0e3),
            (
                "exclude_before_stops_m",
                self.exclude_before_stops_m,
                0.0,
                1.0e4,
            ),
            ("min_segment_m", self.min_segment_m, 1.0, 1.0e5),
            ("min_speed_kmh", self.min_speed_kmh, 0.0, 200.0),
            ("max_gap_m", self.max_gap_m, 1.0, 1.0e4),
            ("max_correlation", self.max_correlation, 0.0, 1.0),
        ] {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(CalibrationError::BadOption {
                    field: field.into(),
                    value,
                    valid: format!("[{lo}, {hi}]"),
                });
            }
        }
        for (k, r) in self.ranges_m.iter().enumerate() {
            let ok = |x: f64| x.is_finite() && (0.0..=lap_length_m).contains(&x);
            if !(ok(r[0]) && ok(r[1])) || r[0] == r[1] {
                return Err(CalibrationError::BadRange {
                    index: k + 1,
                    start_m: r[0],
                    end_m: r[1],
                    lap_length_m,
                });
            }
        }
        Ok(())
    }
}
