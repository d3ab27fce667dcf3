//! Evaluating individuals: [`Evaluator`] turns repaired genes into an [`Outcome`] (one
//! lap on its own simulator), and [`Evaluate`] is how the GA hands a whole generation to
//! whoever simulates it — this thread, the command line's threads, or the page's pool of
//! workers. Each outcome depends only on its genes, so any split of a batch gives the same
//! outcomes bit for bit.

use super::genome::{Decoded, Genome};
use super::penalty::penalty_j;
use super::result::Best;
use super::settings::GaSettings;
use crate::error::Error;
use crate::motor::MotorSpec;
use crate::sim::{LapResult, Simulator};
use serde::{Deserialize, Serialize};

/// What the GA keeps of one simulated individual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Hydrogen used over the lap, J (also for an infeasible lap).
    pub hydrogen_j: f64,
    /// Hydrogen plus the graded penalties, J: what the GA minimises.
    pub fitness_j: f64,
    /// Whether the lap breaks no rule.
    pub feasible: bool,
}

impl Outcome {
    /// The outcome of a simulated lap.
    pub fn of(r: &LapResult) -> Outcome {
        Outcome {
            hydrogen_j: r.scored_energy_j,
            fitness_j: r.scored_energy_j + penalty_j(r),
            feasible: r.feasible,
        }
    }

    /// The outcome as three numbers (hydrogen J, fitness J, feasible 1/0), for a typed
    /// array across a worker boundary.
    pub fn to_array(self) -> [f64; 3] {
        [
            self.hydrogen_j,
            self.fitness_j,
            if self.feasible { 1.0 } else { 0.0 },
        ]
    }

    /// The inverse of [`Outcome::to_array`].
    pub fn from_array(a: [f64; 3]) -> Outcome {
        Outcome {
            hydrogen_j: a[0],
            fitness_j: a[1],
            feasible: a[2] != 0.0,
        }
    }
}

/// Simulates individuals of one genome: a simulator, the searched motors and the design's
/// own gear ratio. Clone it to evaluate on another thread.
#[derive(Debug, Clone)]
pub struct Evaluator {
    sim: Simulator,
    genome: Genome,
    motors: Vec<MotorSpec>,
    base_ratio: f64,
    base_motor: String,
    /// The (motor index, ratio) the simulator is set to, so it is reconfigured only when
    /// an individual's powertrain genes differ from the last one's.
    configured: (Option<usize>, f64),
    /// Planning one lap of the attempt ([`Evaluator::for_attempt_lap`]).
    attempt: Option<AttemptRole>,
}

/// Which lap of the attempt a search plans (docs/model.md#planning-the-attempt).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttemptLapKind {
    /// Lap 1, from rest on the grid.
    First,
    /// The last lap, whose speed over the finish is worth nothing.
    Last,
}

/// A search planning one lap of the attempt: which one, the strategies of the others, and
/// the attempt's target, s.
#[derive(Debug, Clone)]
struct AttemptRole {
    lap: AttemptLapKind,
    first: crate::Strategy,
    repeated: crate::Strategy,
    last: Option<crate::Strategy>,
    target_s: f64,
}

impl Evaluator {
    /// The evaluator of a design on a track for these settings (their genome and
    /// searched motors), as [`super::Optimizer::new`] builds it.
    pub fn for_design(
        design: &crate::Design,
        track: &crate::Track,
        settings: &GaSettings,
    ) -> Result<Evaluator, Error> {
        settings.validate()?;
        let mut sim = Simulator::new(design, track)?;
        // The GA's laps are judged at the target (the limit less the margin the design
        // keeps): feasibility, penalties and polish aim there. Its best is reported
        // judged at the limit (`best`).
        sim.judge_at_target(true);
        let motors: Vec<MotorSpec> = settings
            .motors
            .iter()
            .map(|id| crate::motor::find(id))
            .collect::<Result<_, _>>()?;
        let i_max = motors
            .iter()
            .map(|s| s.peak_current_a)
            .fold(sim.motor().i_peak, f64::max);
        let mut genome = Genome::new(settings, sim.track().length_m, i_max);
        if sim.flying_laps() {
            genome = genome.for_flying_laps();
        }
        let base_ratio = sim.gear_ratio();
        let base_motor = sim.motor().spec.id.clone();
        Ok(Evaluator {
            sim,
            genome,
            motors,
            base_ratio,
            base_motor,
            configured: (None, base_ratio),
            attempt: None,
        })
    }

    /// This evaluator planning one lap of the attempt (docs/model.md#planning-the-attempt):
    /// an individual is that lap (`lap`: the first, from rest, or the last) and is judged
    /// on the whole attempt — `first` on lap 1 (unless the individual drives it), `last`
    /// on the last lap (unless it drives it; none: `repeated`), `repeated` on the others —
    /// against the attempt's target (its limit less the margin on every lap): the outcome's
    /// energy is the attempt's, its violations every lap's, and the per-lap time limit
    /// gives way to the attempt's total ([`Simulator::attempt_as_lap`]).
    pub fn for_attempt_lap(
        mut self,
        lap: AttemptLapKind,
        first: crate::Strategy,
        repeated: crate::Strategy,
        last: Option<crate::Strategy>,
    ) -> Evaluator {
        let target_s = self.sim.attempt_target_s();
        self.attempt = Some(AttemptRole {
            lap,
            first,
            repeated,
            last,
            target_s,
        });
        self
    }

    /// Repaired genes as the GA reports its best: the strategy, gear ratio and motor they
    /// decode to, and their lap with the trace, judged at the lap-time limit (the GA's
    /// laps are judged at the target below it).
    pub fn best(&mut self, g: &[f64]) -> Best {
        self.sim.judge_at_target(false);
        // An attempt's lap is reported against the attempt's limit.
        let limit = self.sim.attempt_limit_s();
        let target = self
            .attempt
            .as_mut()
            .map(|a| std::mem::replace(&mut a.target_s, limit));
        let result = self.simulate(g, true);
        if let (Some(a), Some(t)) = (self.attempt.as_mut(), target) {
            a.target_s = t;
        }
        self.sim.judge_at_target(true);
        let d = self.genome.decode(g);
        Best {
            strategy: d.strategy,
            gear_ratio: d.gear_ratio.unwrap_or(self.base_ratio),
            motor: d
                .motor
                .and_then(|i| self.motors.get(i))
                .map_or(self.base_motor.clone(), |s| s.id.clone()),
            result,
            searched_gear_ratio: d.gear_ratio.is_some(),
            searched_motor: d.motor.is_some(),
        }
    }

    /// Simulate repaired genes (with the trace when `trace`).
    pub fn simulate(&mut self, g: &[f64], trace: bool) -> LapResult {
        let Decoded {
            strategy: s,
            gear_ratio: ratio,
            motor,
        } = self.genome.decode(g);
        let wanted = (motor, ratio.unwrap_or(self.base_ratio));
        if wanted != self.configured {
            let spec = motor.and_then(|i| self.motors.get(i));
            // Both are validated ranges; a failure would only keep the previous setting.
            let _ = self.sim.set_powertrain(spec, Some(wanted.1));
            self.configured = wanted;
        }
        match &self.attempt {
            Some(a) => {
                let (strategies, shown) = match a.lap {
                    AttemptLapKind::First => ((&s, &a.repeated, a.last.as_ref()), 1),
                    AttemptLapKind::Last => (
                        (&a.first, &a.repeated, Some(&s)),
                        self.sim.attempt_lap_count(),
                    ),
                };
                self.sim
                    .attempt_as_lap(strategies, a.target_s, shown, trace)
            }
            None => self.sim.simulate(&s, trace),
        }
    }

    /// The outcome of repaired genes.
    pub fn outcome(&mut self, g: &[f64]) -> Outcome {
        Outcome::of(&self.simulate(g, false))
    }

    /// The simulator (set to the last individual's powertrain).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The genome.
    pub fn genome(&self) -> &Genome {
        &self.genome
    }

    /// The design's own gear ratio.
    pub fn base_ratio(&self) -> f64 {
        self.base_ratio
    }

    /// The searched motors, by the motor gene's index.
    pub fn motors(&self) -> &[MotorSpec] {
        &self.motors
    }

    /// Outcomes of a flat batch: `genes` holds individuals of `genome().len()` genes each,
    /// one after another (as they cross to a worker). Appends one [`Outcome::to_array`] per
    /// individual to `out`.
    pub fn evaluate_flat(&mut self, genes: &[f64], out: &mut Vec<f64>) {
        let n = self.genome.len().max(1);
        for g in genes.chunks_exact(n) {
            out.extend_from_slice(&self.outcome(g).to_array());
        }
    }
}

/// Whoever simulates a generation: given repaired gene vectors, their outcomes in order.
pub trait Evaluate {
    /// The outcome of each individual, in the order given.
    fn evaluate(&mut self, batch: &[Vec<f64>]) -> Vec<Outcome>;
}

impl Evaluate for Evaluator {
    fn evaluate(&mut self, batch: &[Vec<f64>]) -> Vec<Outcome> {
        batch.iter().map(|g| self.outcome(g)).collect()
    }
}
