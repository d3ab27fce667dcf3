//! Vehicle and tyre parameters (the seed's Table 4.1 by default) and the resistances of
//! docs/model.md#resistances that do not depend on the powertrain: rolling, grade and aerodynamic drag.

use serde::{Deserialize, Serialize};

/// Mass, geometry and aerodynamics of the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// Car without driver, kg (seed: 100).
    pub vehicle_mass_kg: f64,
    /// Driver (with ballast), kg (seed: 70).
    pub driver_mass_kg: f64,
    /// Wheelbase L, m (seed: 1.57).
    pub wheelbase_m: f64,
    /// Front track, m (seed: 1.00).
    pub front_track_m: f64,
    /// Rear track t_r, m (seed: 0.80). Sets the one-driven-wheel compensation drag.
    pub rear_track_m: f64,
    /// Height of the centre of gravity h, m (seed: 0.343).
    pub cg_height_m: f64,
    /// Distance from the rear axle to the CG, c, m (seed: 0.587). The CG to front axle is
    /// b = L − c.
    pub cg_to_rear_axle_m: f64,
    /// Aerodynamic drag coefficient C_D (seed: 0.18).
    pub drag_coefficient: f64,
    /// Frontal area A_F, m² (seed: 0.9).
    pub frontal_area_m2: f64,
    /// Rotational inertia of all wheels and axles J_w, kg·m² (not in the seed: estimated).
    pub wheel_inertia_kgm2: f64,
    /// Number of driven rear wheels N_w, 1 or 2 (seed: 1).
    pub driven_wheels: u32,
    /// Number of rear wheels, 1 or 2 (the seed's Urban Concept: 2; a three-wheeled
    /// Prototype with two front wheels: 1, on the centreline). The rear axle's cornering
    /// stiffness, the traction of its driven wheels and the one-driven-wheel compensation
    /// drag follow it.
    #[serde(default = "two", skip_serializing_if = "is_two")]
    pub rear_wheels: u32,
}

fn two() -> u32 {
    2
}

fn is_two(n: &u32) -> bool {
    *n == 2
}

impl VehicleSpec {
    /// Total mass M (car + driver), kg.
    pub fn mass_kg(&self) -> f64 {
        self.vehicle_mass_kg + self.driver_mass_kg
    }
    /// Distance from the CG to the front axle b, m.
    pub fn cg_to_front_axle_m(&self) -> f64 {
        self.wheelbase_m - self.cg_to_rear_axle_m
    }
}

/// Tyres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreSpec {
    /// Rolling radius r, m (seed: 0.275).
    pub radius_m: f64,
    /// Rolling resistance coefficient f_r (seed: 0.002).
    pub rolling_resistance: f64,
    /// Cornering stiffness of one tyre C_α, N/rad. Not in the seed; the default is
    /// calibrated from its statement that a 50 m radius at 35 km/h doubles tyre drag for
    /// the 170 kg car (see [`crate::cornering::calibrate_cornering_stiffness`]).
    pub cornering_stiffness_n_per_rad: f64,
    /// Tyre–road friction coefficient, dry (seed: 0.8).
    pub friction_dry: f64,
    /// Tyre–road friction coefficient, wet (seed: 0.5).
    pub friction_wet: f64,
}

/// Aerodynamic drag D_A = ½ ρ v² C_D A_F, N (2.6; no wind).
pub fn aero_drag_n(air_density_kg_m3: f64, cd_a_m2: f64, speed_mps: f64) -> f64 {
    0.5 * air_density_kg_m3 * cd_a_m2 * speed_mps * speed_mps
}

/// Rolling resistance R_x = f_r M g cos θ, N (2.7).
pub fn rolling_n(f_r: f64, weight_n: f64, grade_rad: f64) -> f64 {
    f_r * weight_n * crate::math::cos(grade_rad)
}

/// Grade force W_θx = M g sin θ, N (2.5; positive uphill).
pub fn grade_n(weight_n: f64, grade_rad: f64) -> f64 {
    weight_n * crate::math::sin(grade_rad)
}
