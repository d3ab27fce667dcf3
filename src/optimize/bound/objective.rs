//! What the DP minimises per step besides `λ·Δt` ([`Objective`]: the hydrogen, or the
//! hybrid's hydrogen less its priced store charge), and the price a hybrid's search starts at.

use crate::powertrain::optimal::StorePrice;
use crate::powertrain::Configuration;
use crate::sim::Simulator;

/// What the DP minimises per step besides `λ·Δt`.
#[derive(Debug, Clone)]
pub(crate) enum Objective {
    /// Fuel cell active: the step's hydrogen (4.6), exact — the fuel cell follows the
    /// demand through its converter.
    Hydrogen {
        /// DC-DC efficiency.
        eta_d: f64,
        /// The fuel cell.
        fc: crate::fuel_cell::FuelCell,
    },
    /// Parallel hybrid: the step's hydrogen less the price of the charge it leaves in the
    /// store, minimised over fuel-cell powers (docs/model.md#bounds-that-hold). For any
    /// price ≥ 0 the lap's sum is a lower bound on the hydrogen of any schedule that
    /// ends at or above the starting charge.
    Priced(StorePrice),
    /// Battery electric: the step's energy through the joulemeter, `E_M / η` with `η` the
    /// controller's efficiency (and a battery DC-DC's), exact — the pack gives what the
    /// controller asks for; its own loss is not scored.
    Joulemeter {
        /// The efficiency from the joulemeter to the motor.
        eta: f64,
    },
}

impl Objective {
    /// The objective of the simulator's configuration; the hybrid's at price `mu`.
    pub(crate) fn of(sim: &Simulator, mu: f64) -> Objective {
        let pt = sim.powertrain();
        match pt.configuration {
            Configuration::FuelCellActive => Objective::Hydrogen {
                eta_d: pt.dcdc_efficiency,
                fc: sim.fuel_cell().clone(),
            },
            Configuration::ParallelHybrid => Objective::Priced(StorePrice::new(
                sim.fuel_cell(),
                pt.dcdc_efficiency,
                pt.supercap_efficiency,
                mu,
            )),
            Configuration::BatteryElectric => Objective::Joulemeter {
                eta: pt.controller_efficiency
                    * sim
                        .battery()
                        .and_then(|b| b.dcdc)
                        .map_or(1.0, |d| d.efficiency),
            },
        }
    }

    /// The step's cost for motor energy `e_m` (J) over `dt` (s), J.
    #[inline(always)]
    pub(super) fn step_j(&self, e_m: f64, dt: f64) -> f64 {
        match self {
            Objective::Hydrogen { eta_d, fc } => {
                if e_m <= 0.0 {
                    return 0.0;
                }
                let e_fc = e_m / eta_d;
                e_fc / fc.efficiency(e_fc / dt)
            }
            Objective::Priced(p) => p.step_cost_j(e_m, dt),
            Objective::Joulemeter { eta } => {
                if e_m <= 0.0 {
                    0.0
                } else {
                    e_m / eta
                }
            }
        }
    }

    /// What a cache keeps of a step (`e_m` J over `dt` s, both already single precision)
    /// so that [`Objective::cost_of_kept`] gives its cost: fuel cell active the cost
    /// itself (no price in it), the hybrid its demand (the price changes between passes).
    #[inline(always)]
    pub(super) fn kept(&self, e_m: f64, dt: f64) -> f64 {
        let x = match self {
            Objective::Hydrogen { .. } | Objective::Joulemeter { .. } => self.step_j(e_m, dt),
            Objective::Priced(p) if dt > 0.0 => p.demand_w(e_m, dt),
            Objective::Priced(_) => 0.0,
        };
        x as f32 as f64
    }

    /// The cost of a step kept as `x` ([`Objective::kept`]) over `dt` s, J.
    #[inline(always)]
    pub(super) fn cost_of_kept(&self, x: f64, dt: f64) -> f64 {
        match self {
            Objective::Hydrogen { .. } | Objective::Joulemeter { .. } => x,
            Objective::Priced(p) if dt > 0.0 => p.cost_at_demand_j(x, dt),
            Objective::Priced(_) => 0.0,
        }
    }
}

impl Objective {
    /// What a joule of the car's kinetic energy costs at least, J of the objective per J:
    /// the objective's cost of a joule of motor energy at its most efficient (the fuel
    /// cell's best efficiency, the controller's), through a motor of at most 90 % and the
    /// transmission. Any credit gives a valid bound for flying laps; this one makes it
    /// near tight (docs/model.md#a-bound-for-flying-laps).
    pub(super) fn per_wheel_joule(&self, sim: &Simulator) -> f64 {
        let per_motor_j = match self {
            Objective::Hydrogen { eta_d, fc } => fc.hydrogen_hull().min_ratio() / eta_d,
            Objective::Priced(_) => {
                sim.fuel_cell().hydrogen_hull().min_ratio() / sim.powertrain().dcdc_efficiency
            }
            Objective::Joulemeter { eta } => 1.0 / eta,
        };
        per_motor_j / (0.9 * sim.transmission_efficiency())
    }
}

/// The price at which the hybrid's fuel cell starts to serve demand (1/η at its best
/// efficiency): where the bound's search for the store price starts.
pub(super) fn initial_price(sim: &Simulator) -> f64 {
    sim.fuel_cell().hydrogen_hull().min_ratio()
}
