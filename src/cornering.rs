//! Cornering tyre drag from the steady-state single-track (bicycle) model (docs/model.md#cornering-drag),
//! its pre-computed (speed, curvature) map, and the one-driven-wheel compensation drag
//! (4.13).
//!
//! In a corner of curvature κ at speed v the axles carry `F_yf = M a_y c / L` and
//! `F_yr = M a_y b / L` (a_y = v² κ; moment balance about the CG), solved here as the 2×2
//! linear system `[1 1; b −c] [F_yf F_yr]ᵀ = [M a_y 0]ᵀ` with nalgebra so that a richer
//! tyre model can replace it. Each axle's two tyres run at slip angle `α = F_y / (2 C_α)`,
//! and the lateral force's component against the direction of travel is a drag
//! `F_c = F_yf α_f + F_yr α_r` (small angles) on top of rolling resistance.
//!
//! The map's second axis is the square of curvature, κ² = 1/R², rather than radius: a
//! straight (κ = 0) is a grid point, and tyre drag, which grows as the square of the
//! lateral force, is linear along it (exactly so for the linear tyre), so interpolation
//! stays accurate on open corners. Lookups interpolate bilinearly in (v, κ²) and fall
//! back to the direct solution outside the grid.

use nalgebra::{Matrix2, Vector2};

/// Geometry and tyre constants the bicycle model needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BicycleParams {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// CG to front axle b, m.
    pub cg_to_front_m: f64,
    /// CG to rear axle c, m.
    pub cg_to_rear_m: f64,
    /// Cornering stiffness of one tyre, N/rad.
    pub cornering_stiffness_n_per_rad: f64,
    /// Tyres on the rear axle, 1 or 2 (the front axle has two).
    pub rear_tyres: u32,
}

/// Axle lateral forces (front, rear), N, for a lateral acceleration `a_y` (m/s²).
pub fn axle_forces(p: &BicycleParams, a_y: f64) -> (f64, f64) {
    let (b, c) = (p.cg_to_front_m, p.cg_to_rear_m);
    let m = Matrix2::new(1.0, 1.0, b, -c);
    let rhs = Vector2::new(p.mass_kg * a_y, 0.0);
    match m.lu().solve(&rhs) {
        Some(f) => (f[0], f[1]),
        // b + c > 0 is validated, so the system is regular; keep a closed form anyway.
        None => {
            let l = b + c;
            (p.mass_kg * a_y * c / l, p.mass_kg * a_y * b / l)
        }
    }
}

/// Cornering drag, N, solved directly, at speed `v` (m/s) and curvature `kappa` (1/m).
pub fn cornering_drag_direct(p: &BicycleParams, v: f64, kappa: f64) -> f64 {
    let a_y = v * v * kappa.abs();
    let (fyf, fyr) = axle_forces(p, a_y);
    let c_axle = 2.0 * p.cornering_stiffness_n_per_rad;
    // Drag = F_yf α_f + F_yr α_r with α = F_y / C_axle.
    if p.rear_tyres == 2 {
        (fyf * fyf + fyr * fyr) / c_axle
    } else {
        // One rear tyre (a three-wheeler): the rear axle's stiffness is one tyre's.
        fyf * fyf / c_axle
            + fyr * fyr / (p.rear_tyres.max(1) as f64 * p.cornering_stiffness_n_per_rad)
    }
}

/// Lateral force on each front tyre that balances the yaw moment of one off-centre
/// driven rear wheel (4.13): `F_t = t_r F_x / (4 b)`, N.
pub fn compensation_force_per_tyre_n(
    rear_track_m: f64,
    cg_to_front_m: f64,
    tractive_n: f64,
) -> f64 {
    rear_track_m * tractive_n / (4.0 * cg_to_front_m)
}

/// Drag of the compensation steer, N: two front tyres each at `α = F_t / C_α`, so
/// `2 F_t² / C_α`. (The cross term with cornering forces cancels between left and right
/// turns and is neglected.)
pub fn compensation_drag_n(p: &BicycleParams, rear_track_m: f64, tractive_n: f64) -> f64 {
    let ft = compensation_force_per_tyre_n(rear_track_m, p.cg_to_front_m, tractive_n.max(0.0));
    2.0 * ft * ft / p.cornering_stiffness_n_per_rad
}

/// Cornering stiffness per tyre (N/rad) such that the cornering drag at `speed_mps` on a
/// `radius_m` corner equals `factor − 1` times the straight-line rolling resistance
/// `f_r M g` (the seed: 35 km/h, 50 m, factor 2 → about 8.2 kN/rad for its car). The drag
/// is inversely proportional to C_α, so this is closed-form.
pub fn calibrate_cornering_stiffness(
    geometry: &BicycleParams,
    rolling_resistance: f64,
    gravity_m_s2: f64,
    speed_mps: f64,
    radius_m: f64,
    factor: f64,
) -> f64 {
    let unit = BicycleParams {
        cornering_stiffness_n_per_rad: 1.0,
        ..*geometry
    };
    let drag_at_unit = cornering_drag_direct(&unit, speed_mps, 1.0 / radius_m);
    let target = (factor - 1.0) * rolling_resistance * geometry.mass_kg * gravity_m_s2;
    drag_at_unit / target
}

/// The pre-computed cornering-drag map over (speed, |curvature|).
#[derive(Debug, Clone, PartialEq)]
pub struct CorneringMap {
    params: BicycleParams,
    dv: f64,
    dk: f64,
    inv_dv: f64,
    inv_dk: f64,
    nv: usize,
    nk: usize,
    /// Row-major: index `iv * nk + ik`, `ik` along κ² in steps of `dk` (1/m²).
    drag_n: Vec<f64>,
}

impl CorneringMap {
    /// Speed step of the map, m/s.
    pub const SPEED_STEP_MPS: f64 = 0.1;
    /// Highest speed in the map, m/s (higher speeds use the direct solution).
    pub const SPEED_MAX_MPS: f64 = 25.0;
    /// Highest |curvature| in the map, 1/m (a 10 m radius).
    pub const CURVATURE_MAX_PER_M: f64 = 0.1;
    /// Number of intervals along the κ² axis.
    pub const CURVATURE_SQ_INTERVALS: usize = 400;

    /// Build the map for one vehicle (about 50 000 solutions of the 2×2 system).
    pub fn new(params: BicycleParams) -> Self {
        let dv = Self::SPEED_STEP_MPS;
        let dk = Self::CURVATURE_MAX_PER_M * Self::CURVATURE_MAX_PER_M
            / Self::CURVATURE_SQ_INTERVALS as f64;
        let nv = (Self::SPEED_MAX_MPS / dv).round() as usize + 1;
        let nk = Self::CURVATURE_SQ_INTERVALS + 1;
        let mut drag_n = Vec::with_capacity(nv * nk);
        for iv in 0..nv {
            for ik in 0..nk {
                drag_n.push(cornering_drag_direct(
                    &params,
                    iv as f64 * dv,
                    (ik as f64 * dk).sqrt(),
                ));
            }
        }
        Self {
            params,
            dv,
            dk,
            inv_dv: 1.0 / dv,
            inv_dk: 1.0 / dk,
            nv,
            nk,
            drag_n,
        }
    }

    /// The model parameters the map was built for.
    pub fn params(&self) -> &BicycleParams {
        &self.params
    }

    /// The least cornering drag at curvature `kappa` over the speeds `[lo, hi]`, N
    /// (`0 ≤ lo ≤ hi`): within the map the interpolated drag is piecewise linear in speed,
    /// so its least is at `lo`, `hi` or a grid speed between; beyond the map, 0 (the drag
    /// is a sum of squares, never negative).
    pub fn least_drag_n(&self, lo: f64, hi: f64, kappa: f64) -> f64 {
        if kappa == 0.0 {
            return 0.0;
        }
        let (flo, fhi) = (lo * self.inv_dv, hi * self.inv_dv);
        let fk = kappa * kappa * self.inv_dk;
        if !(flo >= 0.0 && fhi < (self.nv - 1) as f64 && fk < (self.nk - 1) as f64) {
            return 0.0;
        }
        let mut least = self.drag_n(lo, kappa).min(self.drag_n(hi, kappa));
        for iv in (flo.floor() as usize + 1)..=(fhi.ceil() as usize).min(self.nv - 1) {
            let v = iv as f64 * self.dv;
            if v < hi {
                least = least.min(self.drag_n(v, kappa));
            }
        }
        least.max(0.0)
    }

    /// Cornering drag, N, by bilinear interpolation (direct solution outside the grid).
    #[inline]
    pub fn drag_n(&self, v: f64, kappa: f64) -> f64 {
        if kappa == 0.0 {
            return 0.0;
        }
        // Reciprocals, not divisions: this sits on the lap loop's critical path.
        let fv = v * self.inv_dv;
        let fk = kappa * kappa * self.inv_dk;
        if !(fv >= 0.0 && fv < (self.nv - 1) as f64 && fk < (self.nk - 1) as f64) {
            return cornering_drag_direct(&self.params, v, kappa);
        }
        let iv = fv as usize;
        let ik = fk as usize;
        let tv = fv - iv as f64;
        let tk = fk - ik as f64;
        let row0 = iv * self.nk + ik;
        let row1 = row0 + self.nk;
        let d = &self.drag_n;
        let a = d[row0] + tk * (d[row0 + 1] - d[row0]);
        let b = d[row1] + tk * (d[row1 + 1] - d[row1]);
        a + tv * (b - a)
    }
}
