//! The graded penalties: what repair cannot fix (lap time, speed, traction, braking grip,
//! stall, missed stop, fuel-cell power, supercapacitor end charge) costs joules of
//! hydrogen-equivalent in proportion to how far it is from being met, so the search can
//! walk from infeasible to feasible.

use crate::sim::{LapResult, Violation};

/// Fitness penalty for a lap, J of hydrogen-equivalent (0 for a feasible lap).
/// Graded: each violation costs in proportion to how far it is from being met.
pub fn penalty_j(r: &LapResult) -> f64 {
    let mut p = 0.0;
    for v in &r.violations {
        p += match *v {
            Violation::LapTime { time_s, limit_s } => 2.0e3 + 2.0e3 * (time_s - limit_s),
            Violation::SpeedLimit {
                from_m,
                to_m,
                max_kmh,
                limit_kmh,
            } => 2.0e3 + 500.0 * (max_kmh - limit_kmh) * (1.0 + (to_m - from_m) / 10.0),
            Violation::Traction {
                from_m,
                to_m,
                tractive_n,
                available_n,
            } => 2.0e3 + 50.0 * (tractive_n - available_n) * (1.0 + to_m - from_m),
            Violation::Braking {
                from_m,
                to_m,
                braking_n,
                available_n,
            } => 2.0e3 + 50.0 * (braking_n - available_n) * (1.0 + to_m - from_m),
            Violation::Stall { .. } | Violation::CannotStart { .. } => {
                1.0e5 + 200.0 * (r.lap_length_m - r.distance_m)
            }
            Violation::MissedStop { speed_kmh, .. } => 2.0e4 + 2.0e3 * speed_kmh,
            Violation::Overlap { .. } => 1.0e4,
            Violation::FuelCellPower {
                required_w,
                rated_w,
            } => 2.0e3 + 50.0 * (required_w - rated_w),
            Violation::SupercapEndCharge { end_j } => 2.0e3 - 10.0 * end_j,
            Violation::BatteryCurrent {
                from_m,
                to_m,
                cell_current_a,
                max_a,
            } => 2.0e3 + 200.0 * (cell_current_a - max_a) * (1.0 + (to_m - from_m) / 10.0),
            Violation::BatteryVoltage {
                from_m,
                to_m,
                cell_voltage_v,
                min_v,
            } => 2.0e3 + 2.0e3 * (min_v - cell_voltage_v) * (1.0 + (to_m - from_m) / 10.0),
            // The pack's own size: no strategy changes it, so a fixed price keeps the search
            // on what it can change.
            Violation::BatteryMaxVoltage { .. } | Violation::BatteryEnergy { .. } => 1.0e4,
        };
    }
    p
}
