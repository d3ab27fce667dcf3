//! What the GA reports: [`Progress`] after each step, and [`Best`], the best feasible
//! design point, with how to write it into a design ([`Best::apply_to`]).

use crate::design::{Component, Design};
use crate::error::Error;
use crate::sim::{LapResult, Simulator};
use crate::strategy::Strategy;
use crate::track::Track;
use crate::transmission::TransmissionSpec;
use serde::Serialize;

/// What a step reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Progress {
    /// Generations run so far.
    pub generation: usize,
    /// Generations planned (the settings').
    pub generations_planned: usize,
    /// Laps simulated so far.
    pub evaluations: u64,
    /// Best fitness (hydrogen + penalties), J.
    pub best_fitness_j: f64,
    /// Hydrogen of the best feasible individual, J (None if none yet).
    pub best_feasible_hydrogen_j: Option<f64>,
    /// Score of the best feasible individual, km/m³ (a hydrogen car; none for a battery car).
    pub best_km_per_m3: Option<f64>,
    /// Score of the best feasible individual in this car's unit ([`Progress::score_unit`]).
    pub best_score: Option<f64>,
    /// The score's unit: km/m³ or km/kWh.
    pub score_unit: &'static str,
    /// Mean fitness of the population, J.
    pub mean_fitness_j: f64,
    /// Share of the population that is feasible, 0–1.
    pub feasible_share: f64,
    /// The best feasible strategy so far.
    pub best_strategy: Option<Strategy>,
    /// Its gear ratio, when searched.
    pub best_gear_ratio: Option<f64>,
    /// Its motor id, when searched.
    pub best_motor: Option<String>,
    /// Whether the search is done: every planned generation, or converged early.
    pub finished: bool,
    /// The generation at which the best stopped improving and breeding stopped, if the
    /// search converged before its planned generations.
    pub converged_at: Option<usize>,
}

/// The best feasible design point found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Best {
    /// The strategy.
    pub strategy: Strategy,
    /// Overall gear ratio used.
    pub gear_ratio: f64,
    /// Motor id used.
    pub motor: String,
    /// Its lap, re-simulated without penalties (with trace).
    pub result: LapResult,
    /// Whether the gear ratio was a gene (then [`Best::apply_to`] writes it).
    #[serde(skip)]
    pub(crate) searched_gear_ratio: bool,
    /// Whether the motor was a gene (then [`Best::apply_to`] writes it).
    #[serde(skip)]
    pub(crate) searched_motor: bool,
}

impl Best {
    /// Write this result into `design`: the strategy always; the motor (as a catalogue
    /// entry) when the motor was searched; the gear ratio (as a single stage with the
    /// design's overall transmission efficiency and inertia) when the ratio was searched.
    /// What was not searched is left as the design had it, stages and all. The command
    /// line's `optimize --out` and the page's Apply write this design.
    pub fn apply_to(&self, design: &mut Design) {
        design.strategy = self.strategy.clone();
        if self.searched_motor {
            design.motor = Component::Catalogue(self.motor.clone());
        }
        if self.searched_gear_ratio {
            // A design that passed validation has a valid transmission; the fallback is
            // the seed's overall efficiency (Table 4.1).
            let eta = design
                .transmission
                .ratio_and_efficiency()
                .map(|x| x.1)
                .unwrap_or(0.873);
            design.transmission =
                TransmissionSpec::single(self.gear_ratio, eta, design.transmission.inertia_kgm2);
        }
    }

    /// A simulator of `design` on `track` set to this result's motor and overall gear
    /// ratio (what the result was simulated with; the DP bound to compare it with runs on
    /// it). `design` is the one the optimiser ran on, before [`Best::apply_to`].
    pub fn simulator(&self, design: &Design, track: &Track) -> Result<Simulator, Error> {
        let mut d = design.clone();
        if self.searched_motor {
            d.motor = Component::Catalogue(self.motor.clone());
        }
        let mut sim = Simulator::new(&d, track)?;
        sim.set_powertrain(None, Some(self.gear_ratio))?;
        Ok(sim)
    }
}
