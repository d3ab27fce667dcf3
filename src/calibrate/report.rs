//! The result of a coast-down fit ([`Calibration`], its intervals [`Ci95`]) and the design
//! it calibrates ([`calibrated_design`]).

use super::{CalibrationError, CoastSegment, Fixed, RoadLoad, Split};
use crate::design::Design;
use serde::Serialize;

/// 95 % intervals of the fitted values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ci95 {
    /// `[low, high]` of C_rr.
    pub rolling_resistance: [f64; 2],
    /// `[low, high]` of C_D·A, m².
    pub cda_m2: [f64; 2],
    /// `[low, high]` of the coasting effective mass, kg (when fitted).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coast_mass_kg: Option<[f64; 2]>,
}

/// The result of a coast-down fit (JSON keys final).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// Fitted rolling-resistance coefficient C_rr.
    pub rolling_resistance: f64,
    /// Fitted drag area C_D·A, m².
    pub cda_m2: f64,
    /// 95 % intervals (Student t, `degrees_of_freedom`); a held coefficient's is its value
    /// twice.
    pub ci95: Ci95,
    /// Root-mean-square speed residual of the fit, km/h.
    pub residual_rms_kmh: f64,
    /// Coasting samples fitted.
    pub samples: usize,
    /// The segments used.
    pub segments: Vec<CoastSegment>,
    /// C_D = C_D·A / the design's frontal area.
    pub drag_coefficient: f64,
    /// The design's frontal area used for `drag_coefficient`, m².
    pub frontal_area_m2: f64,
    /// Coasting effective mass, kg (fitted, or the design's).
    pub coast_mass_kg: f64,
    /// Whether the mass was fitted.
    pub coast_mass_fitted: bool,
    /// Whether each segment's start speed was fitted.
    pub start_speeds_fitted: bool,
    /// Standard errors `[C_rr, C_D·A m²]` (0 for a held one).
    pub standard_error: [f64; 2],
    /// Correlation of the C_rr and C_D·A estimates (`null` when one is held).
    pub correlation: Option<f64>,
    /// The coefficient held at the design's value (`crr`, `cda`), or `null`.
    pub fixed: Option<Fixed>,
    /// The road load `M g C_rr + ½ ρ C_D·A v²` with its 95 % interval at speeds across the
    /// coasted range.
    pub road_load_n: Vec<RoadLoad>,
    /// Whether the coasts split the road load between rolling and drag, in words.
    pub split: Split,
    /// Slowest and fastest coasting speed fitted, km/h.
    pub speed_range_kmh: [f64; 2],
    /// Residual degrees of freedom, n − p.
    pub degrees_of_freedom: usize,
    /// How the intervals were made.
    pub interval: String,
    /// Optimiser iterations.
    pub iterations: usize,
    /// The design's values before the fit: `[C_rr, C_D·A m²]`.
    pub design_values: [f64; 2],
    /// The logs' names, comma-separated (one log: its name).
    pub log: String,
    /// The logs fitted, by name.
    pub logs: Vec<String>,
    /// The track's name.
    pub track: String,
}

/// The design with the calibrated values: `tyres.rolling_resistance`,
/// `vehicle.drag_coefficient` (C_D·A over the design's frontal area) and, when the mass
/// was fitted, `vehicle.wheel_inertia_kgm2` (from `m_coast = M + J_w/r²`), each with the
/// provenance `calibrated from <source> on <date>`. `date` comes from the caller (the
/// core has no clock). Refuses values the design would not accept.
pub fn calibrated_design(
    design: &Design,
    cal: &Calibration,
    source: &str,
    date: &str,
) -> Result<Design, CalibrationError> {
    let mut d = design.clone();
    let note = format!("calibrated from {source} on {date}");
    // A held coefficient is the design's own: its value and provenance stay.
    if cal.fixed != Some(Fixed::Crr) {
        d.tyres.rolling_resistance = cal.rolling_resistance;
        d.provenance
            .insert("tyres.rolling_resistance".into(), note.clone());
    }
    if cal.fixed != Some(Fixed::Cda) {
        d.vehicle.drag_coefficient = cal.cda_m2 / d.vehicle.frontal_area_m2;
        d.provenance
            .insert("vehicle.drag_coefficient".into(), note.clone());
    }
    if cal.coast_mass_fitted {
        let r = d.tyres.radius_m;
        let j = (cal.coast_mass_kg - d.vehicle.mass_kg()) * r * r;
        if j < 0.0 {
            return Err(CalibrationError::AtBound {
                parameter: "vehicle.wheel_inertia_kgm2".into(),
                value: j,
                others: format!(
                    "coast_mass_kg = {:.1} below the car's mass {:.1} kg",
                    cal.coast_mass_kg,
                    d.vehicle.mass_kg()
                ),
                hint: String::new(),
            });
        }
        d.vehicle.wheel_inertia_kgm2 = j;
        d.provenance
            .insert("vehicle.wheel_inertia_kgm2".into(), note);
    }
    d.validate()
        .map_err(|e| CalibrationError::Design(e.to_string()))?;
    Ok(d)
}
