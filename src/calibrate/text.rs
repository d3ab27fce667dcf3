//! A calibration in words and coasting ranges from text, as the page and `mileage
//! calibrate` show and read them.

use super::{Calibration, CalibrationError, Fixed};

/// The fit in words: each value with its 95 % interval (or held), the correlation, the
/// road load with its band over the coasted speeds, whether the split is determined and
/// what would determine it, the residual and the samples.
pub fn calibration_text(c: &Calibration) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    if c.fixed == Some(Fixed::Crr) {
        let _ = writeln!(
            s,
            "rolling resistance C_rr {:.5} (held at the design's value)",
            c.rolling_resistance
        );
    } else {
        let _ = writeln!(
            s,
            "rolling resistance C_rr {:.5} [{:.5}, {:.5}] (design {:.5})",
            c.rolling_resistance,
            c.ci95.rolling_resistance[0],
            c.ci95.rolling_resistance[1],
            c.design_values[0]
        );
    }
    if c.fixed == Some(Fixed::Cda) {
        let _ = writeln!(
            s,
            "drag area C_D·A {:.4} m² (held at the design's value; C_D {:.4} on {:.3} m²)",
            c.cda_m2, c.drag_coefficient, c.frontal_area_m2
        );
    } else {
        let _ = writeln!(
            s,
            "drag area C_D·A {:.4} [{:.4}, {:.4}] m² (design {:.4}; C_D {:.4} on {:.3} m²)",
            c.cda_m2,
            c.ci95.cda_m2[0],
            c.ci95.cda_m2[1],
            c.design_values[1],
            c.drag_coefficient,
            c.frontal_area_m2
        );
    }
    if let Some([lo, hi]) = c.ci95.coast_mass_kg {
        let _ = writeln!(
            s,
            "coasting effective mass {:.1} [{lo:.1}, {hi:.1}] kg",
            c.coast_mass_kg
        );
    }
    let _ = writeln!(
        s,
        "road load M g C_rr + ½ ρ C_D·A v² over the coasted {:.0}–{:.0} km/h (95 % band):",
        c.speed_range_kmh[0], c.speed_range_kmh[1]
    );
    for r in &c.road_load_n {
        let _ = writeln!(
            s,
            "  {:>5.1} km/h: {:>6.2} N [{:.2}, {:.2}]",
            r.speed_kmh, r.force_n, r.ci95_n[0], r.ci95_n[1]
        );
    }
    let _ = writeln!(s, "{}", c.split.words);
    let correlation = c
        .correlation
        .map_or("none (one held)".to_string(), |r| format!("{r:.3}"));
    let _ = writeln!(
        s,
        "residual rms {:.2} km/h over {} coasting samples in {} segment(s) of {} log(s); correlation {correlation}",
        c.residual_rms_kmh,
        c.samples,
        c.segments.len(),
        c.logs.len().max(1)
    );
    let _ = write!(s, "intervals: 95 %, {}", c.interval);
    s
}

/// Coasting ranges from text: `FROM-TO` pairs in metres along the lap, separated by
/// commas, semicolons or new lines (`250-560, 900-1100`); blank text is no ranges.
pub fn parse_coast_ranges(text: &str) -> Result<Vec<[f64; 2]>, CalibrationError> {
    text.split([',', ';', '\n'])
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .enumerate()
        .map(|(k, p)| {
            let bad = || {
                CalibrationError::Design(format!(
                    "coasting range {}: `{p}` is not FROM-TO in metres along the lap (e.g. 250-560)",
                    k + 1
                ))
            };
            let (a, b) = p.split_once('-').ok_or_else(bad)?;
            let a: f64 = a.trim().parse().map_err(|_| bad())?;
            let b: f64 = b.trim().parse().map_err(|_| bad())?;
            if a.is_finite() && b.is_finite() {
                Ok([a, b])
            } else {
                Err(bad())
            }
        })
        .collect()
}
