//! The reference for the hybrid's energy management (docs/model.md#optimal-energy-manager):
//! a dynamic programme over (step, supercapacitor charge) that tries every fuel-cell
//! power on a grid at every step. It makes no use of the structure the fast manager
//! relies on (convexity, one price), so it checks it; it is far too slow for the lap loop
//! (steps × charge cells × powers) and is meant for tests and studies of the manager.

use super::optimal::Scratch;
use super::{hybrid_optimal, hybrid_step};
use crate::fuel_cell::FuelCell;

/// The reference's grids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSettings {
    /// Charge cells over the range the charge may take.
    pub charge_cells: usize,
    /// Fuel-cell power step between the minimum and the rated power, W (the demand itself
    /// and the rated power are tried too).
    pub power_step_w: f64,
    /// How far beyond the fast manager's own charge swing the grid reaches, as a
    /// multiple of that swing (at least 500 J each way).
    pub range_margin: f64,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        Self {
            charge_cells: 400,
            power_step_w: 5.0,
            range_margin: 1.0,
        }
    }
}

/// The least hydrogen, J, the reference finds for the demand `e_m` (J per step) over
/// `dt` (s per step) with the supercapacitor ending at or above its start, or infinity if
/// no schedule on its grids keeps the charge. The charge grid spans the fast manager's
/// swing widened by `range_margin`; the value is linearly interpolated between cells,
/// which for a cost-to-go that falls ever less steeply with charge errs high.
pub fn hybrid_reference(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    eta_sc: f64,
    fc: &FuelCell,
    s: &ReferenceSettings,
) -> f64 {
    let n = e_m.len();
    let (fast, _) = hybrid_optimal(
        e_m,
        dt,
        eta_d,
        eta_sc,
        fc,
        0.0,
        &mut Scratch::default(),
        None,
    );
    let swing = (fast.supercap_max_j - fast.supercap_min_j).max(500.0);
    let q_lo = fast.supercap_min_j - s.range_margin * swing - 500.0;
    let q_hi = fast.supercap_max_j + s.range_margin * swing + 500.0;
    let cells = s.charge_cells.max(2);
    let dq = (q_hi - q_lo) / cells as f64;
    // A grid with a node exactly at 0 (the starting and the required end charge).
    let k0 = (-q_lo / dq).ceil() as usize;
    let q_lo = -(k0 as f64) * dq;
    let nq = cells + 1;
    let q = |k: usize| q_lo + k as f64 * dq;
    let (p_min, p_max) = (fc.spec.min_power_w, fc.rated_power_w());
    let mut powers = vec![0.0];
    let mut p = p_min;
    while p < p_max {
        powers.push(p);
        p += s.power_step_w.max(0.1);
    }
    powers.push(p_max);
    let hydrogen: Vec<f64> = powers
        .iter()
        .map(|&p| if p > 0.0 { fc.hydrogen_power_w(p) } else { 0.0 })
        .collect();
    const INF: f64 = f64::INFINITY;
    let mut next: Vec<f64> = (0..nq).map(|k| if k >= k0 { 0.0 } else { INF }).collect();
    let mut cur = vec![INF; nq];
    let interp = |v: &[f64], x: f64| -> f64 {
        let f = (x - q_lo) / dq;
        if f < 0.0 {
            return INF;
        }
        if f >= (nq - 1) as f64 {
            return v[nq - 1];
        }
        let j = f as usize;
        let t = f - j as f64;
        let (a, b) = (v[j], v[j + 1]);
        if t == 0.0 {
            a
        } else if a.is_finite() && b.is_finite() {
            a + t * (b - a)
        } else {
            INF
        }
    };
    for i in (0..n).rev() {
        let step = dt[i];
        // This step's candidate powers: the grid, and the demand itself when it can be
        // followed.
        let d = if step > 0.0 {
            e_m[i] / (eta_d * step)
        } else {
            0.0
        };
        let follow = (d >= p_min && d <= p_max).then(|| (d, fc.hydrogen_power_w(d)));
        let deltas: Vec<(f64, f64)> = powers
            .iter()
            .zip(&hydrogen)
            .map(|(&p, &h)| (hybrid_step(p * step, e_m[i], eta_d, eta_sc).0, h * step))
            .chain(follow.map(|(p, h)| (hybrid_step(p * step, e_m[i], eta_d, eta_sc).0, h * step)))
            .collect();
        for (k, slot) in cur.iter_mut().enumerate() {
            let qk = q(k);
            let mut best = INF;
            for &(dq_i, cost) in &deltas {
                let v = cost + interp(&next, qk + dq_i);
                if v < best {
                    best = v;
                }
            }
            *slot = best;
        }
        std::mem::swap(&mut cur, &mut next);
    }
    next[k0]
}
