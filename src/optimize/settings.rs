//! The settings of a GA run ([`GaSettings`]) and the range of the gear-ratio gene
//! ([`GearGene`]): every field with its default and the range it is validated against.

use crate::error::DesignError;
use serde::{Deserialize, Serialize};

/// Settings of a GA run; every field has a sound default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaSettings {
    /// Active sections N, including the final braking one (the seed: 4).
    pub sections: usize,
    /// Individuals per generation.
    pub population: usize,
    /// Generations a full run takes (also sets how the mutation step shrinks).
    pub generations: usize,
    /// Seed of the random stream.
    pub seed: u64,
    /// Tournament size for selection (larger: greedier).
    pub tournament: usize,
    /// Probability that two parents are crossed (otherwise the first is copied).
    pub crossover_rate: f64,
    /// BLX-α: how far outside the parents' interval a child gene may land.
    pub blend_alpha: f64,
    /// Probability that each gene mutates.
    pub mutation_rate: f64,
    /// Mutation step at the start, as a fraction of each gene's range.
    pub mutation_scale_start: f64,
    /// Mutation step at the end, as a fraction of each gene's range.
    pub mutation_scale_end: f64,
    /// Best individuals copied unchanged into the next generation.
    pub elitism: usize,
    /// When seeded from the DP bound, stop breeding once the best feasible hydrogen has
    /// not fallen by more than a hundred-thousandth for this many generations in a row
    /// (the search has converged; the polish then runs as after the last planned
    /// generation); 0 runs every planned generation. An unseeded search always runs
    /// every planned generation.
    pub stall_generations: usize,
    /// Laps the final local polish may spend on the best feasible individual (a pattern
    /// search over each gene at shrinking steps; 0 to skip). Seeded from the DP bound,
    /// four fifths of them go to the priced polish first.
    pub polish_evaluations: usize,
    /// Current resolution, A (0 for continuous).
    pub current_step_a: f64,
    /// Let each motoring section ramp its current linearly from start to end (one more
    /// gene per section); `false` keeps the seed's constant current per section.
    pub ramps: bool,
    /// Shortest motoring section, m.
    pub min_section_m: f64,
    /// Shortest braking section, m (1 m by default: how late the car can start braking
    /// is the tyres' grip to say, which the lap checks).
    pub min_brake_m: f64,
    /// Search the overall gear ratio in `[min, max]` with this step.
    pub gear_ratio: Option<GearGene>,
    /// Search the motor among these catalogue ids.
    pub motors: Vec<String>,
}

/// Range of the gear-ratio gene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearGene {
    /// Lowest overall ratio.
    pub min: f64,
    /// Highest overall ratio.
    pub max: f64,
    /// Step (0 for continuous).
    pub step: f64,
}

impl Default for GaSettings {
    fn default() -> Self {
        Self {
            sections: 4,
            population: 100,
            generations: 250,
            seed: 1,
            tournament: 3,
            crossover_rate: 0.9,
            blend_alpha: 0.3,
            mutation_rate: 0.15,
            mutation_scale_start: 0.15,
            mutation_scale_end: 0.01,
            elitism: 2,
            stall_generations: 8,
            polish_evaluations: 1200,
            current_step_a: 0.1,
            ramps: true,
            min_section_m: 5.0,
            min_brake_m: 1.0,
            gear_ratio: None,
            motors: Vec::new(),
        }
    }
}

impl GaSettings {
    /// Check every field against its valid range; the error names the field (`ga.…`),
    /// the value and the range.
    pub(crate) fn validate(&self) -> Result<(), DesignError> {
        let bad = |field: &str, value: f64, valid: &str| {
            Err(DesignError::OutOfRange {
                field: format!("ga.{field}"),
                value,
                valid: valid.into(),
            })
        };
        if !(2..=20).contains(&self.sections) {
            return bad("sections", self.sections as f64, "[2, 20]");
        }
        if !(4..=10_000).contains(&self.population) {
            return bad("population", self.population as f64, "[4, 10000]");
        }
        if self.generations == 0 || self.generations > 100_000 {
            return bad("generations", self.generations as f64, "[1, 100000]");
        }
        if !(1..=self.population).contains(&self.tournament) {
            return bad(
                "tournament",
                self.tournament as f64,
                &format!("[1, {}] (the population)", self.population),
            );
        }
        if self.elitism >= self.population {
            return bad(
                "elitism",
                self.elitism as f64,
                &format!("[0, {}) (the population)", self.population),
            );
        }
        for (f, v) in [
            ("crossover_rate", self.crossover_rate),
            ("mutation_rate", self.mutation_rate),
        ] {
            if !(0.0..=1.0).contains(&v) {
                return bad(f, v, "[0, 1]");
            }
        }
        for (f, v) in [
            ("blend_alpha", self.blend_alpha),
            ("mutation_scale_start", self.mutation_scale_start),
            ("mutation_scale_end", self.mutation_scale_end),
            ("current_step_a", self.current_step_a),
        ] {
            if !(v.is_finite() && (0.0..=10.0).contains(&v)) {
                return bad(f, v, "[0, 10]");
            }
        }
        if !(self.min_section_m.is_finite() && self.min_section_m >= 1.0) {
            return bad("min_section_m", self.min_section_m, "[1, lap length) m");
        }
        if !(self.min_brake_m.is_finite() && self.min_brake_m >= 1.0) {
            return bad("min_brake_m", self.min_brake_m, "[1, lap length) m");
        }
        if let Some(g) = self.gear_ratio {
            if !(g.min.is_finite()
                && g.max.is_finite()
                && g.min >= 0.2
                && g.max <= 200.0
                && g.min <= g.max
                && g.step >= 0.0)
            {
                return bad("gear_ratio.min", g.min, "0.2 ≤ min ≤ max ≤ 200, step ≥ 0");
            }
        }
        Ok(())
    }
}
