//! The proven energy floor (docs/model.md#the-proven-floor): a closed-form lower bound on
//! the scored energy of every lap the simulator accepts, derived from the lap's own step
//! equations — unlike the DP's grid optimum, which is an estimate.
//!
//! What every valid lap must pay, in the order the derivation goes:
//! 1. **At the wheel**, summed over steps: the rolling and grade resistance of each step
//!    (a coasting or braking step's kinetic energy pays its resistance; a motoring step's
//!    tractive work pays it through the slightly larger driving mass, hence `1 − ε`), and
//!    the aerodynamic drag at least `½ρC_DA·L³/T²`: with the scheme's step time
//!    `Δt = 2Δs/(v_i + v_{i+1})` the lap's mean of `v²` is at least the square of its
//!    harmonic-mean speed `L/T` (power means). The step into a stop at rest is given only
//!    its downhill credit, and cornering drag and mechanical braking are left out (both
//!    only add).
//! 2. **In the motor**: electrical energy `½(P₀ + P₁)Δt ≥ k·I·(N_t/r)·Δs + R·I²·Δt` and
//!    tractive work `(k·I − Bω)(N_t/r)η_t Δs`, so the motor takes at least the wheel work
//!    over `η_t`, plus the copper loss of carrying it: by Cauchy–Schwarz at least
//!    `R·Q²/(v_max·L)` where `Q = Σ I·Δs` is fixed by the wheel work (`v_max`, the speed
//!    limit, caps `Σ v Δs`). Regeneration returns at most `η_t` of the braking work it takes,
//!    which the wheel work already pays, so it cannot lower the floor.
//! 3. **At the source**: hydrogen at least the motor's net energy over `η_DCDC · η_FC,max`
//!    (the hybrid's store ends at or above its start, so its converters and losses only
//!    add); a battery's joulemeter at least the motor's net energy over the controller's
//!    (and DC-DC's) efficiency.
//!
//! The floor is loose where the lap is not like this ideal (a motor below its best point,
//! the fuel cell away from its best efficiency, cornering, braking into a stop); how loose
//! is reported beside the DP's estimate.

use crate::powertrain::Configuration;
use crate::sim::Simulator;
use serde::Serialize;

/// Floating-point slack the floor gives away, relative (the step time's near-zero
/// acceleration branch, rounding over a few thousand steps).
const RELATIVE_SLACK: f64 = 1e-6;
/// The same, absolute, J (the hybrid's end-charge tolerance of 10⁻⁶ J, a flying lap's
/// start found to 10⁻⁶ m/s).
const ABSOLUTE_SLACK_J: f64 = 0.1;

/// What a lap is judged at for the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorBasis {
    /// The lap's time, or the limit it must meet, s.
    pub time_s: f64,
    /// The highest speed the lap may reach, m/s (the speed limit), or infinity.
    pub max_speed_mps: f64,
    /// `½(v_end² − v_start²)` of the lap, m²/s² (0 for a lap from rest to rest, and for a
    /// flying lap that ends as fast as it starts).
    pub kinetic_change_m2_s2: f64,
}

/// The proven floor of one lap's scored energy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Floor {
    /// The least scored energy any valid lap can use, J: hydrogen (LHV) or the joulemeter's.
    pub energy_j: f64,
    /// The best score any valid lap can reach ([`Floor::score_unit`]).
    pub score: f64,
    /// km/m³ or km/kWh.
    pub score_unit: &'static str,
    /// The time it is judged at, s.
    pub time_s: f64,
    /// Rolling and grade work at the wheel, J.
    pub rolling_grade_j: f64,
    /// Aerodynamic work at the wheel, J.
    pub aero_j: f64,
    /// Wheel work (their sum), J.
    pub wheel_j: f64,
    /// The motor's least copper loss, J.
    pub copper_j: f64,
    /// The motor's least net electrical energy, J.
    pub motor_j: f64,
    /// The best efficiency from the scored source to the motor's terminals.
    pub source_efficiency: f64,
}

/// The floor at the limit the optimiser and the bound judge a lap at (the target time,
/// the speed limit), for a lap that ends as fast as it starts.
pub fn floor(sim: &Simulator) -> Floor {
    floor_at(
        sim,
        FloorBasis {
            time_s: sim.target_time_s(),
            max_speed_mps: sim.speed_limit_mps(),
            kinetic_change_m2_s2: 0.0,
        },
    )
}

/// The floor for laps judged at `basis`: every lap that completes in at most
/// `basis.time_s`, never faster than `basis.max_speed_mps`, makes its stops, ends with the
/// kinetic change given and (a hybrid) leaves its store at or above its starting charge
/// uses at least [`Floor::energy_j`].
pub fn floor_at(sim: &Simulator, basis: FloorBasis) -> Floor {
    let track = sim.track();
    let n = track.steps();
    let ds = track.step_m;
    let m_c = sim.coast_mass_kg();
    let m_d = sim.drive_mass_kg().max(m_c);
    let eps = (m_d - m_c) / m_d;
    let c_a = sim.aero_n(1.0);
    // Steps that end at rest at a stop: the mid-lap stops, and the lap line unless flying.
    let mut arrival = vec![false; n];
    for s in sim.mid_lap_stop_nodes() {
        if (1..=n).contains(&s) {
            arrival[s - 1] = true;
        }
    }
    if !sim.flying_laps() && n > 0 {
        arrival[n - 1] = true;
    }
    let mut rolling_grade = 0.0;
    for (i, &arr) in arrival.iter().enumerate() {
        let s = sim.static_resistance_n(i);
        let credit = if arr {
            s.min(0.0)
        } else if s >= 0.0 {
            (1.0 - eps) * s
        } else {
            s
        };
        rolling_grade += credit * ds;
    }
    // The arrival credit keeps the aerodynamic term only if the coasting mass outweighs
    // one step's drag coefficient (½ m_c v² ≥ c_a v² Δs); it does by orders of magnitude.
    let moving = arrival.iter().filter(|a| !**a).count() as f64 * ds;
    let t = basis.time_s.max(1e-9);
    let aero = if sim.windy() {
        // In wind, each step's drag `c_a (v − w)|v − w|` is at least its value at rest,
        // `−c_a w|w|` (a push in a tail wind): credited like the static resistances.
        arrival
            .iter()
            .enumerate()
            .map(|(i, &arr)| {
                let w = sim.wind_along_mps(i);
                let least = -c_a * w * w.abs();
                let credit = if arr {
                    least.min(0.0)
                } else if least >= 0.0 {
                    (1.0 - eps) * least
                } else {
                    least
                };
                credit * ds
            })
            .sum::<f64>()
    } else if 0.5 * m_c >= c_a * ds {
        ((1.0 - eps)
            * c_a
            * ds
            * (moving * moving * moving / (t * t) / ds - basis.kinetic_change_m2_s2))
            .max(0.0)
    } else {
        0.0
    };
    let kinetic = m_c * basis.kinetic_change_m2_s2;
    let wheel = (rolling_grade + aero + kinetic).max(0.0);
    let motor = sim.motor();
    let eta_t = sim.transmission_efficiency();
    let x = wheel / eta_t;
    let k_n_r = motor.k * sim.motor_rad_per_m();
    let copper = if basis.max_speed_mps.is_finite() && basis.max_speed_mps > 0.0 && k_n_r > 0.0 {
        let q = x / k_n_r;
        motor.r * q * q / (basis.max_speed_mps * track.length_m.max(ds))
    } else {
        0.0
    };
    let motor_j = x + copper;
    let pt = sim.powertrain();
    let source_efficiency = match pt.configuration {
        Configuration::BatteryElectric => {
            pt.controller_efficiency
                * sim
                    .battery()
                    .and_then(|b| b.dcdc.as_ref())
                    .map_or(1.0, |d| d.efficiency)
        }
        Configuration::FuelCellActive | Configuration::ParallelHybrid => {
            let best = sim
                .fuel_cell()
                .spec
                .curve
                .iter()
                .map(|p| p.efficiency)
                .fold(0.0, f64::max);
            pt.dcdc_efficiency * best
        }
    };
    let energy_j =
        (motor_j / source_efficiency * (1.0 - RELATIVE_SLACK) - ABSOLUTE_SLACK_J).max(0.0);
    let (score, score_unit) = sim.score(track.length_m, energy_j);
    Floor {
        energy_j,
        score,
        score_unit,
        time_s: basis.time_s,
        rolling_grade_j: rolling_grade,
        aero_j: aero,
        wheel_j: wheel,
        copper_j: copper,
        motor_j,
        source_efficiency,
    }
}
