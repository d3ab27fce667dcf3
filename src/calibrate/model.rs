//! The coasting model: [`CoastParams`] (C_rr, C_D·A, m_coast) and [`CoastModel`], the
//! simulator's resistances on one track with those as free parameters, integrated along
//! the track as the simulator steps.

use super::CalibrationError;
use crate::cornering::CorneringMap;
use crate::design::Design;
use crate::sim::Simulator;
use crate::track::Track;
use serde::{Deserialize, Serialize};

/// The parameters of the coasting model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CoastParams {
    /// Rolling-resistance coefficient C_rr.
    pub rolling_resistance: f64,
    /// Drag area C_D·A, m².
    pub cda_m2: f64,
    /// Effective mass while coasting, m_coast = M + J_w/r², kg.
    pub coast_mass_kg: f64,
}

/// The coasting model of one design on one track: the simulator's resistances with C_rr,
/// C_D·A and m_coast as free parameters.
#[derive(Debug, Clone)]
pub struct CoastModel {
    weight_n: f64,
    half_rho: f64,
    cos_t: Vec<f64>,
    sin_t: Vec<f64>,
    kappa: Vec<f64>,
    cmap: CorneringMap,
    step_m: f64,
    steps: usize,
    design_params: CoastParams,
    pub(super) frontal_area_m2: f64,
}

impl CoastModel {
    /// The model of `design` on `track` (validates the design through [`Simulator::new`],
    /// whose cornering map it shares).
    pub fn new(design: &Design, track: &Track) -> Result<CoastModel, CalibrationError> {
        let sim =
            Simulator::new(design, track).map_err(|e| CalibrationError::Design(e.to_string()))?;
        let v = &design.vehicle;
        let mass = v.mass_kg();
        let r = design.tyres.radius_m;
        Ok(CoastModel {
            weight_n: mass * design.environment.gravity_m_s2,
            half_rho: 0.5 * design.environment.air_density_kg_m3,
            cos_t: track
                .grade_rad
                .iter()
                .map(|g| crate::math::cos(*g))
                .collect(),
            sin_t: track
                .grade_rad
                .iter()
                .map(|g| crate::math::sin(*g))
                .collect(),
            kappa: track.curvature_per_m.clone(),
            cmap: sim.cornering_map().clone(),
            step_m: track.step_m,
            steps: track.steps(),
            design_params: CoastParams {
                rolling_resistance: design.tyres.rolling_resistance,
                cda_m2: v.drag_coefficient * v.frontal_area_m2,
                coast_mass_kg: mass + v.wheel_inertia_kgm2 / (r * r),
            },
            frontal_area_m2: v.frontal_area_m2,
        })
    }

    /// The design's own values.
    pub fn design_params(&self) -> CoastParams {
        self.design_params
    }

    /// The car's weight M g, N.
    pub fn weight_n(&self) -> f64 {
        self.weight_n
    }

    /// Half the air density, ½ ρ, kg/m³.
    pub fn half_rho(&self) -> f64 {
        self.half_rho
    }

    #[inline]
    fn accel(&self, p: &CoastParams, node: i64, vv: f64) -> f64 {
        let i = node.rem_euclid(self.steps as i64) as usize;
        let v = vv.max(0.0).sqrt();
        let res = self.half_rho * p.cda_m2 * vv
            + p.rolling_resistance * self.weight_n * self.cos_t[i]
            + self.weight_n * self.sin_t[i]
            + self.cmap.drag_n(v, self.kappa[i]);
        -res / p.coast_mass_kg
    }

    /// Coasting speeds, m/s, at positions `at_m` (non-decreasing, ≥ `start_m`; metres
    /// along the track counted from a lap line, so laps beyond the first wrap), starting
    /// at `start_m` with `start_speed_mps`. Steps as the simulator does: resistances held
    /// over each Δx step at the node's value, `v²` advancing by `2 a Δx`; between nodes
    /// `v² = v²_i + 2 a_i (x − x_i)`. A car that comes to rest stays at 0.
    pub fn speeds(
        &self,
        p: &CoastParams,
        start_m: f64,
        start_speed_mps: f64,
        at_m: &[f64],
    ) -> Vec<f64> {
        let mut out = vec![0.0; at_m.len()];
        self.speeds_into(p, start_m, start_speed_mps, at_m, &mut out);
        out
    }

    pub(super) fn speeds_into(
        &self,
        p: &CoastParams,
        start_m: f64,
        v0: f64,
        at_m: &[f64],
        out: &mut [f64],
    ) {
        let ds = self.step_m;
        let mut x = start_m;
        let mut vv = v0 * v0;
        let mut node = (start_m / ds).floor() as i64;
        let mut a = self.accel(p, node, vv);
        for (o, &target) in out.iter_mut().zip(at_m) {
            loop {
                let next = (node + 1) as f64 * ds;
                if target < next || vv <= 0.0 {
                    break;
                }
                vv = (vv + 2.0 * a * (next - x)).max(0.0);
                x = next;
                node += 1;
                a = self.accel(p, node, vv);
            }
            let v2 = vv + 2.0 * a * (target - x).max(0.0);
            *o = if vv > 0.0 { v2.max(0.0).sqrt() } else { 0.0 };
        }
    }
}
