//! Fuel-cell system efficiency η_FC(P): a table of (net electrical power, efficiency on
//! hydrogen's lower heating value), interpolated linearly — which is monotone between
//! points, so it never invents a bump the data does not have. The catalogue
//! (`assets/fuel_cells.json`) ships representative curves, labelled so; a user may give
//! their own curve inline in the design.

use crate::catalogue::CatalogueEntry;
use crate::error::DesignError;
use serde::{Deserialize, Serialize};

/// One point of a curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvePoint {
    /// Net electrical output, W.
    pub power_w: f64,
    /// System efficiency on LHV, 0–1.
    pub efficiency: f64,
}

/// A fuel-cell entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelCellSpec {
    /// Catalogue id.
    pub id: String,
    /// Human-readable name.
    pub name: String,
    /// Where the curve comes from.
    pub provenance: String,
    /// Rated (maximum) net power, W.
    pub rated_power_w: f64,
    /// Lowest net power it runs at, W.
    pub min_power_w: f64,
    /// Efficiency curve, power strictly increasing.
    pub curve: Vec<CurvePoint>,
}

/// The fuel-cell catalogue shipped in `assets/fuel_cells.json`.
pub fn catalogue() -> Vec<FuelCellSpec> {
    crate::catalogue::parse(
        include_str!("../assets/fuel_cells.json"),
        "assets/fuel_cells.json",
    )
}

/// A catalogue entry by id.
pub fn find(id: &str) -> Result<FuelCellSpec, DesignError> {
    crate::catalogue::find(&catalogue(), id).cloned()
}

impl CatalogueEntry for FuelCellSpec {
    fn id(&self) -> &str {
        &self.id
    }

    fn unknown(id: &str, known: String) -> DesignError {
        DesignError::UnknownFuelCell {
            id: id.into(),
            known,
        }
    }
}

/// A validated curve with a dense lookup table (1 W resolution or finer).
#[derive(Debug, Clone, PartialEq)]
pub struct FuelCell {
    /// The entry.
    pub spec: FuelCellSpec,
    table: Vec<f64>,
    dp: f64,
    /// Power of best efficiency, W.
    pub best_power_w: f64,
    /// Best efficiency.
    pub best_efficiency: f64,
    hull: HydrogenHull,
}

/// The lower convex hull of the hydrogen power `h(p) = p/η_FC(p)` over the fuel cell's
/// running range `[min_power_w, rated_power_w]`, sampled at the efficiency table's
/// resolution. The optimal energy manager places its two thresholds on it: for a price
/// `c` of electrical energy (J of hydrogen per J), the running power that minimises
/// `h(p) − c·p` is the hull vertex where the hull's slope crosses `c`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HydrogenHull {
    /// Vertices: net electrical power, W, increasing.
    pub power_w: Vec<f64>,
    /// Vertices: hydrogen power, W.
    pub hydrogen_w: Vec<f64>,
    /// Slope of segment `k` (vertex `k` to `k + 1`), W/W, increasing.
    pub slope: Vec<f64>,
    /// Largest gap between the curve and its hull over the samples, as a fraction of the
    /// curve: 0 for a convex curve (the catalogue's h1000xp-class: 2.8 %, at 14 W, where
    /// `p/η(p)` bends the wrong way between the curve's sparse low-power points).
    pub max_gap: f64,
    /// The hull on the efficiency table's uniform grid (`k·dp`, W), for a lookup
    /// without search.
    table: Vec<f64>,
    dp: f64,
}

impl HydrogenHull {
    fn of(fc: &FuelCell) -> HydrogenHull {
        let (lo, hi) = (fc.spec.min_power_w, fc.spec.rated_power_w);
        let mut ps = vec![lo];
        let first = (lo / fc.dp).floor() as usize + 1;
        let mut k = first;
        while (k as f64) * fc.dp < hi - 1e-9 {
            ps.push(k as f64 * fc.dp);
            k += 1;
        }
        ps.push(hi);
        let hs: Vec<f64> = ps.iter().map(|&p| fc.hydrogen_power_w(p)).collect();
        // Andrew's monotone chain, lower half.
        let mut v: Vec<usize> = Vec::with_capacity(ps.len());
        for j in 0..ps.len() {
            while v.len() >= 2 {
                let (a, b) = (v[v.len() - 2], v[v.len() - 1]);
                let cross = (ps[b] - ps[a]) * (hs[j] - hs[a]) - (hs[b] - hs[a]) * (ps[j] - ps[a]);
                if cross <= 0.0 {
                    v.pop();
                } else {
                    break;
                }
            }
            v.push(j);
        }
        let power_w: Vec<f64> = v.iter().map(|&j| ps[j]).collect();
        let hydrogen_w: Vec<f64> = v.iter().map(|&j| hs[j]).collect();
        let slope: Vec<f64> = power_w
            .windows(2)
            .zip(hydrogen_w.windows(2))
            .map(|(p, h)| (h[1] - h[0]) / (p[1] - p[0]))
            .collect();
        let mut hull = HydrogenHull {
            power_w,
            hydrogen_w,
            slope,
            max_gap: 0.0,
            table: Vec::new(),
            dp: fc.dp,
        };
        hull.table = (0..fc.table.len())
            .map(|k| hull.interpolate(k as f64 * fc.dp))
            .collect();
        hull.max_gap = ps
            .iter()
            .zip(&hs)
            .map(|(&p, &h)| (h - hull.interpolate(p)) / h)
            .fold(0.0, f64::max);
        hull
    }

    /// The hull at `p` by search over its vertices (clamped to the running range), W.
    fn interpolate(&self, p: f64) -> f64 {
        let k = self.power_w.partition_point(|x| *x <= p);
        if k == 0 {
            return self.hydrogen_w[0];
        }
        if k >= self.power_w.len() {
            return self.hydrogen_w[self.hydrogen_w.len() - 1];
        }
        let t = (p - self.power_w[k - 1]) / (self.power_w[k] - self.power_w[k - 1]);
        self.hydrogen_w[k - 1] + t * (self.hydrogen_w[k] - self.hydrogen_w[k - 1])
    }

    /// The most efficient running point's hydrogen per electrical energy, W/W
    /// (`min h(p)/p` over the hull's vertices, i.e. 1/η at the best efficiency).
    pub fn min_ratio(&self) -> f64 {
        self.power_w
            .iter()
            .zip(&self.hydrogen_w)
            .map(|(p, h)| h / p)
            .fold(f64::INFINITY, f64::min)
    }

    /// The vertex minimising `h(p) − c·p`: (power W, hydrogen power W).
    #[inline]
    pub fn argmin_linear(&self, c: f64) -> (f64, f64) {
        let k = self.slope.partition_point(|s| *s < c);
        (self.power_w[k], self.hydrogen_w[k])
    }

    /// The hull's value at `p` within the running range (linear between the table's
    /// grid points, which for `p` between two vertices is the hull itself), W.
    #[inline]
    pub fn at(&self, p: f64) -> f64 {
        uniform_lookup(&self.table, self.dp, p)
    }

    /// The hull's slopes on either side of `p` (W/W): (left, right), the same inside a
    /// segment and those of the two segments that meet at a vertex. Powers at or beyond
    /// the range's ends take the end segment's slope on both sides.
    pub fn slopes_at(&self, p: f64) -> (f64, f64) {
        let n = self.slope.len();
        if n == 0 {
            return (0.0, 0.0);
        }
        // Segment j holds power_w[j] ≤ p < power_w[j + 1].
        let j = self.power_w.partition_point(|x| *x <= p).clamp(1, n) - 1;
        let right = self.slope[j];
        let left = if j > 0 && p == self.power_w[j] {
            self.slope[j - 1]
        } else {
            right
        };
        (left, right)
    }

    /// The largest slope, W/W.
    pub fn max_slope(&self) -> f64 {
        self.slope.last().copied().unwrap_or(0.0)
    }
}

impl FuelCell {
    /// Validate a curve and build its lookup table.
    pub fn new(spec: FuelCellSpec) -> Result<Self, DesignError> {
        let f = |s: &str| format!("fuel_cell.{s}");
        if !(spec.rated_power_w.is_finite()
            && spec.rated_power_w > 0.0
            && spec.rated_power_w <= 1.0e6)
        {
            return Err(DesignError::OutOfRange {
                field: f("rated_power_w"),
                value: spec.rated_power_w,
                valid: "(0, 1000000] W".into(),
            });
        }
        if !(spec.min_power_w.is_finite()
            && spec.min_power_w >= 0.0
            && spec.min_power_w < spec.rated_power_w)
        {
            return Err(DesignError::OutOfRange {
                field: f("min_power_w"),
                value: spec.min_power_w,
                valid: format!("[0, {}) W", spec.rated_power_w),
            });
        }
        if spec.curve.len() < 2 {
            return Err(DesignError::Invalid {
                field: f("curve"),
                message: format!("{} points: a curve needs at least 2", spec.curve.len()),
            });
        }
        for (i, p) in spec.curve.iter().enumerate() {
            if !(p.power_w.is_finite() && p.power_w >= 0.0) {
                return Err(DesignError::OutOfRange {
                    field: f(&format!("curve[{i}].power_w")),
                    value: p.power_w,
                    valid: "[0, rated_power_w] W".into(),
                });
            }
            if !(p.efficiency.is_finite() && p.efficiency > 0.0 && p.efficiency < 1.0) {
                return Err(DesignError::OutOfRange {
                    field: f(&format!("curve[{i}].efficiency")),
                    value: p.efficiency,
                    valid: "(0, 1)".into(),
                });
            }
            if i > 0 && p.power_w <= spec.curve[i - 1].power_w {
                return Err(DesignError::Invalid {
                    field: f(&format!("curve[{i}].power_w")),
                    message: format!(
                        "{} W is not above the previous point's {} W: powers must increase strictly",
                        p.power_w,
                        spec.curve[i - 1].power_w
                    ),
                });
            }
        }
        let n = (spec.rated_power_w.ceil() as usize).clamp(200, 20_000);
        let dp = spec.rated_power_w / n as f64;
        let xs: Vec<f64> = spec.curve.iter().map(|p| p.power_w).collect();
        let ys: Vec<f64> = spec.curve.iter().map(|p| p.efficiency).collect();
        let table: Vec<f64> = (0..=n)
            .map(|i| crate::track::interp(&xs, &ys, i as f64 * dp))
            .collect();
        let (mut best_power_w, mut best_efficiency) = (0.0, 0.0);
        for (i, &e) in table.iter().enumerate() {
            let p = i as f64 * dp;
            if p >= spec.min_power_w && e > best_efficiency {
                best_efficiency = e;
                best_power_w = p;
            }
        }
        let mut fc = Self {
            spec,
            table,
            dp,
            best_power_w,
            best_efficiency,
            hull: HydrogenHull::default(),
        };
        fc.hull = HydrogenHull::of(&fc);
        Ok(fc)
    }

    /// Hydrogen power (LHV) drawn at net electrical power `p`, W: `p / η_FC(p)`.
    #[inline]
    pub fn hydrogen_power_w(&self, p: f64) -> f64 {
        p / self.efficiency(p)
    }

    /// The lower convex hull of the hydrogen power over the running range
    /// `[min_power_w, rated_power_w]` (docs/model.md#optimal-energy-manager).
    pub fn hydrogen_hull(&self) -> &HydrogenHull {
        &self.hull
    }

    /// Efficiency at net power `p` (W), clamped to the curve's ends.
    #[inline]
    pub fn efficiency(&self, p: f64) -> f64 {
        uniform_lookup(&self.table, self.dp, p)
    }

    /// Rated power, W.
    pub fn rated_power_w(&self) -> f64 {
        self.spec.rated_power_w
    }
}

/// Linear interpolation in a table sampled every `dp` from 0, clamped to its ends: the
/// efficiency curve and the hydrogen hull share it.
#[inline]
fn uniform_lookup(table: &[f64], dp: f64, p: f64) -> f64 {
    let f = (p / dp).max(0.0);
    let i = f as usize;
    if i + 1 >= table.len() {
        return table[table.len() - 1];
    }
    let t = f - i as f64;
    table[i] + t * (table[i + 1] - table[i])
}
