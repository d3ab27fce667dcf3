//! Traction limit of the driven rear wheel(s), docs/model.md#traction with the corrected formula:
//! rear axle load `W_r = W cos θ · b/L + (D_A + W sin θ + M a) · h/L` and available
//! traction `F_x,max = μ · W_r · N_w / 2` (each rear wheel carries half the axle load).
//! The seed's printed `0.5 · N_w` denominator does not reproduce its own 426 N / 266 N.

/// Dynamic rear axle load W_r, N (2.3).
pub fn rear_axle_load_n(
    weight_n: f64,
    grade_rad: f64,
    cg_to_front_m: f64,
    wheelbase_m: f64,
    cg_height_m: f64,
    aero_n: f64,
    mass_kg: f64,
    accel_mps2: f64,
) -> f64 {
    weight_n * crate::math::cos(grade_rad) * cg_to_front_m / wheelbase_m
        + (aero_n + weight_n * crate::math::sin(grade_rad) + mass_kg * accel_mps2) * cg_height_m
            / wheelbase_m
}

/// Available traction F_x,max = μ W_r N_w / 2, N (corrected 2.4).
pub fn available_traction_n(friction: f64, rear_axle_load_n: f64, driven_wheels: u32) -> f64 {
    friction * rear_axle_load_n.max(0.0) * driven_wheels as f64 / 2.0
}

/// [`available_traction_n`] for a rear axle of `rear_wheels` wheels sharing its load, of
/// which `driven_wheels` are driven (a three-wheeler's one rear wheel carries it all), N.
pub fn traction_limit_n(
    friction: f64,
    rear_axle_load_n: f64,
    driven_wheels: u32,
    rear_wheels: u32,
) -> f64 {
    if rear_wheels == 2 {
        available_traction_n(friction, rear_axle_load_n, driven_wheels)
    } else {
        friction * rear_axle_load_n.max(0.0) * driven_wheels as f64 / rear_wheels.max(1) as f64
    }
}
