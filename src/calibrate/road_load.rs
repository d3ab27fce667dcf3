//! The road load the fit implies, `F(v) = M g C_rr + ½ ρ C_D·A v²` on the flat and
//! straight, with its 95 % band from the covariance of the two coefficients
//! ([`road_load`]), and the verdict in words on whether the coasts split it between rolling
//! resistance and drag ([`Split`]): a narrow speed range leaves the two strongly
//! correlated and each poorly known while their sum over the coasted speeds, which is what
//! the lap mostly needs, stays well determined.

use super::Fixed;
use serde::Serialize;

/// Speeds across the coasted range at which the road load is given.
pub const ROAD_LOAD_POINTS: usize = 5;

/// Above this |correlation|, or above [`MAX_DETERMINED_HALF_WIDTH`] of relative interval
/// half-width on either coefficient, the split is called uncertain.
pub const MAX_DETERMINED_CORRELATION: f64 = 0.95;

/// Largest relative half-width of a coefficient's 95 % interval for the split to count as
/// determined (0.2: ±20 %).
pub const MAX_DETERMINED_HALF_WIDTH: f64 = 0.2;

/// The road load at one speed, with its 95 % interval (JSON keys final).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoadLoad {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// `M g C_rr + ½ ρ C_D·A v²`, N.
    pub force_n: f64,
    /// Its 95 % interval `[low, high]`, N (Student t on the covariance of C_rr and C_D·A).
    pub ci95_n: [f64; 2],
}

/// Whether the coasts split the road load between rolling resistance and drag.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Split {
    /// Whether both coefficients are determined (|correlation| ≤ 0.95 and each within
    /// ±20 %), or one was held.
    pub determined: bool,
    /// The verdict in words, with what would determine the split when it is not.
    pub words: String,
}

/// What the road load and the verdict are made from.
pub(super) struct Inputs {
    /// The car's weight M g, N.
    pub weight_n: f64,
    /// ½ ρ, kg/m³.
    pub half_rho: f64,
    /// Fitted (or held) C_rr.
    pub crr: f64,
    /// Fitted (or held) C_D·A, m².
    pub cda_m2: f64,
    /// Covariance of (C_rr, C_D·A) in their own units (zeros for a held one).
    pub cov: [[f64; 2]; 2],
    /// Student's t quantile of the intervals.
    pub t: f64,
    /// Slowest and fastest coasted speed, m/s.
    pub speeds_mps: [f64; 2],
    /// The coefficient held, if any.
    pub fixed: Option<Fixed>,
    /// The correlation of the two estimates (none when one is held).
    pub correlation: Option<f64>,
}

impl Inputs {
    /// The road load at `v` m/s and its standard deviation, N.
    fn at(&self, v: f64) -> (f64, f64) {
        let (gr, ga) = (self.weight_n, self.half_rho * v * v);
        let f = gr * self.crr + ga * self.cda_m2;
        let var =
            gr * gr * self.cov[0][0] + 2.0 * gr * ga * self.cov[0][1] + ga * ga * self.cov[1][1];
        (f, var.max(0.0).sqrt())
    }
}

/// The road load at [`ROAD_LOAD_POINTS`] speeds evenly across the coasted range.
pub(super) fn road_load(i: &Inputs) -> Vec<RoadLoad> {
    let [lo, hi] = i.speeds_mps;
    (0..ROAD_LOAD_POINTS)
        .map(|k| {
            let v = lo + (hi - lo) * k as f64 / (ROAD_LOAD_POINTS - 1) as f64;
            let (f, sd) = i.at(v);
            RoadLoad {
                speed_kmh: v * 3.6,
                force_n: f,
                ci95_n: [f - i.t * sd, f + i.t * sd],
            }
        })
        .collect()
}

/// Relative half-width of a 95 % interval, from a value and its variance.
fn half_width(value: f64, var: f64, t: f64) -> f64 {
    if value.abs() > 0.0 {
        t * var.max(0.0).sqrt() / value.abs()
    } else {
        f64::INFINITY
    }
}

/// Whether the split is determined, and the verdict in words.
pub(super) fn split(i: &Inputs) -> Split {
    let [lo, hi] = i.speeds_mps;
    let mid = 0.5 * (lo + hi);
    let (f, sd) = i.at(mid);
    let band = if f > 0.0 { i.t * sd / f } else { f64::INFINITY };
    let load = format!("{f:.2} N ±{:.1} % at {:.0} km/h", 100.0 * band, mid * 3.6);
    let road = format!("the road load is {load}");
    let range = format!("{:.0}–{:.0} km/h", lo * 3.6, hi * 3.6);
    if let Some(fx) = i.fixed {
        let (held, fitted) = match fx {
            Fixed::Crr => (format!("C_rr held at the design's {:.5}", i.crr), "C_D·A"),
            Fixed::Cda => (
                format!("C_D·A held at the design's {:.4} m²", i.cda_m2),
                "C_rr",
            ),
        };
        return Split {
            determined: true,
            words: format!(
                "{held}; only {fitted} fitted, and its interval holds only if the held value is right; {road} over the coasted {range}"
            ),
        };
    }
    let hw_crr = half_width(i.crr, i.cov[0][0], i.t);
    let hw_cda = half_width(i.cda_m2, i.cov[1][1], i.t);
    let rho = i.correlation.unwrap_or(0.0);
    let determined = rho.abs() <= MAX_DETERMINED_CORRELATION
        && hw_crr <= MAX_DETERMINED_HALF_WIDTH
        && hw_cda <= MAX_DETERMINED_HALF_WIDTH;
    let spread = format!(
        "C_rr ±{:.0} %, C_D·A ±{:.0} %, correlation {rho:.3}",
        100.0 * hw_crr,
        100.0 * hw_cda
    );
    if determined {
        return Split {
            determined,
            words: format!(
                "the coasts split the road load between rolling resistance and drag ({spread}); {road}"
            ),
        };
    }
    let mut fixes = Vec::new();
    if lo * 3.6 > 12.0 || hi * 3.6 < 38.0 {
        fixes.push(format!(
            "coast over a wider speed range (from {:.0} km/h down to {:.0} km/h, say, where this log covers {range})",
            (hi * 3.6).max(40.0),
            (lo * 3.6).min(10.0)
        ));
    }
    fixes.push(
        "coast longer, and more often (each coast adds the information the split needs)".into(),
    );
    fixes.push("or hold one at a known value, a drag area from a wind tunnel or CFD or the tyre maker's rolling resistance (--fix cda or --fix crr on the command line, Hold in the page)".into());
    Split {
        determined,
        words: format!(
            "the split between rolling resistance and drag is uncertain ({spread}): over the coasted {range} the two slow the car in nearly the same way, so more of one and less of the other fit the coasts about as well. Their sum, the road load, is well determined ({load}), and it is what the lap mostly needs. To split them: {}",
            fixes.join("; ")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(cov: [[f64; 2]; 2], correlation: Option<f64>) -> Inputs {
        Inputs {
            weight_n: 170.0 * 9.81,
            half_rho: 0.6,
            crr: 0.0028,
            cda_m2: 0.189,
            cov,
            t: 2.0,
            speeds_mps: [20.0 / 3.6, 36.0 / 3.6],
            fixed: None,
            correlation,
        }
    }

    #[test]
    fn a_strong_negative_correlation_narrows_the_road_load_band() {
        let (s1, s2) = (0.0006_f64, 0.05_f64);
        let corr = |r: f64| [[s1 * s1, r * s1 * s2], [r * s1 * s2, s2 * s2]];
        let free = road_load(&inputs(corr(0.0), Some(0.0)));
        let tied = road_load(&inputs(corr(-0.99), Some(-0.99)));
        assert_eq!(free.len(), ROAD_LOAD_POINTS);
        assert!((free[0].speed_kmh - 20.0).abs() < 1e-9);
        assert!((free[4].speed_kmh - 36.0).abs() < 1e-9);
        let w = |r: &RoadLoad| r.ci95_n[1] - r.ci95_n[0];
        assert!(w(&tied[2]) < 0.5 * w(&free[2]), "{tied:?} {free:?}");
        // F = M g C_rr + ½ ρ C_D·A v².
        let v: f64 = 28.0 / 3.6;
        assert!((free[2].force_n - (170.0 * 9.81 * 0.0028 + 0.6 * 0.189 * v * v)).abs() < 1e-9);
        let s = split(&inputs(corr(-0.99), Some(-0.99)));
        assert!(!s.determined);
        assert!(s.words.contains("wider speed range"), "{}", s.words);
        let (a, b) = (0.0002_f64, 0.01_f64);
        let small = [[a * a, -0.3 * a * b], [-0.3 * a * b, b * b]];
        assert!(split(&inputs(small, Some(-0.3))).determined);
    }
}
