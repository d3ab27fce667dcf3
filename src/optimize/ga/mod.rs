//! The GA loop: [`Optimizer`] owns a simulator, the population and the random stream;
//! [`Optimizer::step`] breeds generations (tournament selection, BLX-α crossover,
//! Gaussian mutation, elitism; genes → [`Genome::repair`] → simulate → fitness =
//! hydrogen + [`penalty_j`]) and polishes the best feasible individual when the planned
//! generations are done.
//!
//! This file holds the optimiser, its construction and the stepped loop (`step`, `ask`
//! and `tell`, breeding, the best so far); `seed` puts strategies into the first
//! population (the DP bound's among them), `polish` runs the final pattern searches.
//!
//! [`penalty_j`]: super::penalty_j

mod polish;
mod seed;

pub use seed::BoundSeeds;

use super::evaluate::{AttemptLapKind, Evaluate, Evaluator, Outcome};
use super::genome::Genome;
use super::result::{Best, Progress};
use super::rng::Rng;
use super::settings::GaSettings;
use crate::error::Error;
use crate::sim::LapResult;
use crate::strategy::Strategy;

#[derive(Debug, Clone)]
struct Individual {
    genes: Vec<f64>,
    fitness: f64,
    feasible: bool,
    hydrogen_j: f64,
}

impl Individual {
    /// An individual not simulated yet (infinitely unfit).
    fn unevaluated(genes: Vec<f64>) -> Individual {
        Individual {
            genes,
            fitness: f64::INFINITY,
            feasible: false,
            hydrogen_j: f64::INFINITY,
        }
    }

    fn take(&mut self, o: Outcome) {
        self.fitness = o.fitness_j;
        self.feasible = o.feasible;
        self.hydrogen_j = o.hydrogen_j;
    }

    fn outcome(&self) -> Outcome {
        Outcome {
            hydrogen_j: self.hydrogen_j,
            fitness_j: self.fitness,
            feasible: self.feasible,
        }
    }
}

/// A bred generation waiting for its laps: the children (repaired), and for each child
/// from the elitism on, where its outcome comes from.
#[derive(Debug, Clone)]
struct Pending {
    next: Vec<Individual>,
    /// Per child after the elites: `Known(outcome)` (its genes equal an individual's of
    /// the last generation) or `Batch(k)` (the k-th of the batch).
    sources: Vec<Source>,
    batch: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, Copy)]
enum Source {
    Known(Outcome),
    Batch(usize),
}

/// The GA, stepped.
#[derive(Debug, Clone)]
pub struct Optimizer {
    eval: Evaluator,
    settings: GaSettings,
    genome: Genome,
    rng: Rng,
    pop: Vec<Individual>,
    generation: usize,
    evaluations: u64,
    best_feasible: Option<Individual>,
    lap_m: f64,
    seed_strategy: Strategy,
    pending: Option<Pending>,
    /// The DP bound's price of time (J of hydrogen per s), once seeded from it: the polish
    /// then first descends hydrogen + λ · lap time, which has no boundary to stall on.
    lambda_j_per_s: Option<f64>,
    /// The best feasible hydrogen at its last real gain, J, and that generation.
    gain: (f64, usize),
    /// The generation at which the search converged, if it stopped early.
    converged_at: Option<usize>,
    /// Whether the population holds the DP bound's policy ([`Optimizer::seed_from_bound`]).
    seeded_from_bound: bool,
}

/// A fall of the best feasible hydrogen smaller than this fraction is no gain for
/// [`GaSettings::stall_generations`].
const GAIN: f64 = 1e-5;

impl Optimizer {
    /// A new optimiser for a design on a track, seeded. The design's own strategy seeds
    /// one individual when it has `settings.sections` sections.
    pub fn new(
        design: &crate::Design,
        track: &crate::Track,
        settings: GaSettings,
    ) -> Result<Optimizer, Error> {
        let eval = Evaluator::for_design(design, track, &settings)?;
        Ok(Optimizer::with_evaluator(design, settings, eval))
    }

    /// An optimiser of one lap of the attempt (docs/model.md#planning-the-attempt): each
    /// individual is that lap (the first, from rest, or the last), judged on the whole
    /// attempt with the other laps' strategies fixed — `first` on lap 1, `repeated` on the
    /// laps between, `last` on the last (none: `repeated`) — under the attempt's target
    /// ([`Evaluator::for_attempt_lap`]). The strategy the design keeps for that lap
    /// (`first_lap_strategy`, `last_lap_strategy`, else `strategy`) seeds one individual.
    pub fn for_attempt_lap(
        design: &crate::Design,
        track: &crate::Track,
        settings: GaSettings,
        lap: AttemptLapKind,
        first: crate::Strategy,
        repeated: crate::Strategy,
        last: Option<crate::Strategy>,
    ) -> Result<Optimizer, Error> {
        let eval = Evaluator::for_design(design, track, &settings)?
            .for_attempt_lap(lap, first, repeated, last);
        let mut d = design.clone();
        let own = match lap {
            AttemptLapKind::First => &design.first_lap_strategy,
            AttemptLapKind::Last => &design.last_lap_strategy,
        };
        if let Some(s) = own {
            d.strategy = s.clone();
        }
        let laps = f64::from(eval.simulator().attempt_lap_count());
        let mut o = Optimizer::with_evaluator(&d, settings, eval);
        o.lap_m *= laps;
        Ok(o)
    }

    /// The optimiser on an evaluator, its population seeded and evaluated.
    fn with_evaluator(design: &crate::Design, settings: GaSettings, eval: Evaluator) -> Optimizer {
        let lap_m = eval.simulator().track().length_m;
        let genome = eval.genome().clone();
        let rng = Rng::new(settings.seed);
        let mut o = Optimizer {
            eval,
            settings,
            genome,
            rng,
            pop: Vec::new(),
            generation: 0,
            evaluations: 0,
            best_feasible: None,
            lap_m,
            seed_strategy: design.strategy.clone(),
            pending: None,
            lambda_j_per_s: None,
            gain: (f64::INFINITY, 0),
            converged_at: None,
            seeded_from_bound: false,
        };
        o.init_population();
        o
    }

    /// Seed the population ([`Genome::random`]), plus one individual from the design's
    /// own strategy when it has the same number of sections.
    fn init_population(&mut self) {
        let n = self.settings.population;
        let mut pop = Vec::with_capacity(n);
        for k in 0..n {
            let mut g = self.genome.random(&mut self.rng, k);
            if k == 0 {
                if let Some(seeded) = self.genome.encode_strategy(&self.seed_strategy) {
                    g[..seeded.len()].copy_from_slice(&seeded);
                }
            }
            pop.push(Individual::unevaluated(g));
        }
        self.pop = pop;
        for i in 0..self.pop.len() {
            self.evaluate_at(i);
        }
        self.sort_and_track();
    }

    fn simulate_genes(&mut self, g: &[f64], trace: bool) -> LapResult {
        self.evaluations += 1;
        self.eval.simulate(g, trace)
    }

    /// Repair individual `i`'s genes, then simulate it.
    fn evaluate_at(&mut self, i: usize) {
        let mut g = std::mem::take(&mut self.pop[i].genes);
        self.genome.repair(&mut g);
        self.evaluations += 1;
        let o = self.eval.outcome(&g);
        let ind = &mut self.pop[i];
        ind.genes = g;
        ind.take(o);
    }

    fn sort_and_track(&mut self) {
        self.pop.sort_by(|a, b| a.fitness.total_cmp(&b.fitness));
        if let Some(best) = self
            .pop
            .iter()
            .filter(|x| x.feasible)
            .min_by(|a, b| a.hydrogen_j.total_cmp(&b.hydrogen_j))
        {
            let better = self
                .best_feasible
                .as_ref()
                .is_none_or(|b| best.hydrogen_j < b.hydrogen_j);
            if better {
                self.best_feasible = Some(best.clone());
            }
        }
    }

    fn tournament(&mut self) -> usize {
        let mut best = self.rng.index(self.pop.len());
        for _ in 1..self.settings.tournament {
            let c = self.rng.index(self.pop.len());
            if self.pop[c].fitness < self.pop[best].fitness {
                best = c;
            }
        }
        best
    }

    /// Run `generations` more generations (stopping at the planned total) and report.
    /// The laps run on this thread.
    pub fn step(&mut self, generations: usize) -> Progress {
        for _ in 0..generations {
            if self.ask().is_none() {
                break;
            }
            let outcomes = match &self.pending {
                Some(p) => self.eval.evaluate(&p.batch),
                None => break,
            };
            if self.tell(&outcomes).is_err() {
                self.pending = None;
                break;
            }
        }
        self.progress()
    }

    /// As [`Optimizer::step`], with each generation's laps simulated by `eval` (threads,
    /// workers): the result is the same bit for bit whoever simulates them. The polish at
    /// the end runs on this thread.
    pub fn step_with(&mut self, generations: usize, eval: &mut dyn Evaluate) -> Progress {
        for _ in 0..generations {
            let Some(batch) = self.ask() else {
                break;
            };
            let outcomes = eval.evaluate(batch);
            // An evaluator that returns the wrong count is a bug in it; the generation is
            // then bred again rather than completed with made-up outcomes.
            if self.tell(&outcomes).is_err() {
                self.pending = None;
                break;
            }
        }
        self.progress()
    }

    /// The next generation's individuals that need a lap (repaired genes, duplicates of
    /// the last generation and of each other left out), or `None` once the planned
    /// generations are done. Breeds the generation on the first call; asking again before
    /// [`Optimizer::tell`] returns the same batch.
    pub fn ask(&mut self) -> Option<&[Vec<f64>]> {
        if self.done() {
            return None;
        }
        if self.pending.is_none() {
            self.pending = Some(self.breed());
        }
        self.pending.as_ref().map(|p| p.batch.as_slice())
    }

    /// Complete the generation [`Optimizer::ask`] gave with its outcomes (one per
    /// individual of the batch, in order); after the last generation, polish. Returns the
    /// progress, or an error (and keeps the batch pending) if the count is wrong.
    pub fn tell(&mut self, outcomes: &[Outcome]) -> Result<Progress, Error> {
        let Some(p) = self.pending.take() else {
            return Err(crate::error::DesignError::OutOfRange {
                field: "GA outcomes".into(),
                value: outcomes.len() as f64,
                valid: "none: no generation is waiting (ask first)".into(),
            }
            .into());
        };
        if outcomes.len() != p.batch.len() {
            let n = p.batch.len();
            self.pending = Some(p);
            return Err(crate::error::DesignError::OutOfRange {
                field: "GA outcomes".into(),
                value: outcomes.len() as f64,
                valid: format!("exactly {n}, one per individual asked for"),
            }
            .into());
        }
        self.evaluations += outcomes.len() as u64;
        let Pending {
            mut next, sources, ..
        } = p;
        for (ind, src) in next[self.settings.elitism..].iter_mut().zip(sources) {
            ind.take(match src {
                Source::Known(o) => o,
                Source::Batch(k) => outcomes[k],
            });
        }
        self.pop = next;
        self.sort_and_track();
        self.generation += 1;
        if let Some(h) = self.best_feasible.as_ref().map(|b| b.hydrogen_j) {
            if h < self.gain.0 * (1.0 - GAIN) {
                self.gain = (h, self.generation);
            }
        }
        // Only a search seeded from the bound stops early: it starts at the optimum's
        // shape and the polish finishes it. An unseeded one keeps to its plan, since its
        // mutation step anneals over the planned generations and it still gains late.
        let stall = self.settings.stall_generations;
        if stall > 0
            && self.seeded_from_bound
            && self.generation < self.settings.generations
            && self.gain.0.is_finite()
            && self.generation - self.gain.1 >= stall
        {
            self.converged_at = Some(self.generation);
        }
        if self.done() {
            self.polish();
        }
        Ok(self.progress())
    }

    /// Whether breeding is over: the planned generations are done, or the search
    /// converged ([`GaSettings::stall_generations`]).
    fn done(&self) -> bool {
        self.generation >= self.settings.generations || self.converged_at.is_some()
    }

    /// The generation at which the search converged and stopped breeding, if it did
    /// ([`GaSettings::stall_generations`]).
    pub fn converged_at(&self) -> Option<usize> {
        self.converged_at
    }

    /// Breed the next generation: elites, then children by tournament, crossover and
    /// mutation, repaired; each child whose genes equal an individual's of this or the
    /// last generation reuses that one's outcome instead of a second, identical lap (the
    /// simulation is deterministic, so nothing changes but the time).
    fn breed(&mut self) -> Pending {
        let n = self.settings.population;
        let frac = self.generation as f64 / self.settings.generations.max(1) as f64;
        let scale = self.settings.mutation_scale_start
            + (self.settings.mutation_scale_end - self.settings.mutation_scale_start) * frac;
        let mut next: Vec<Individual> = self
            .pop
            .iter()
            .take(self.settings.elitism)
            .cloned()
            .collect();
        while next.len() < n {
            let a = self.tournament();
            let b = self.tournament();
            let mut child = self.pop[a].genes.clone();
            if self.rng.uniform() < self.settings.crossover_rate {
                let alpha = self.settings.blend_alpha;
                for (k, gene) in child.iter_mut().enumerate() {
                    let (x, y) = (self.pop[a].genes[k], self.pop[b].genes[k]);
                    let u = -alpha + (1.0 + 2.0 * alpha) * self.rng.uniform();
                    *gene = x + u * (y - x);
                }
            }
            for (k, gene) in child.iter_mut().enumerate() {
                if self.rng.uniform() < self.settings.mutation_rate {
                    let bounds = self.genome.bounds()[k];
                    let range = bounds.hi - bounds.lo;
                    let step = self.rng.gaussian() * scale * range;
                    // Integer genes move at least one step when they mutate.
                    let min_step = bounds.step;
                    *gene += if step.abs() < min_step && min_step >= 1.0 {
                        min_step * step.signum()
                    } else {
                        step
                    };
                }
            }
            next.push(Individual::unevaluated(child));
        }
        let key = |g: &[f64]| g.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        let known: std::collections::HashMap<Vec<u64>, Outcome> = self
            .pop
            .iter()
            .map(|x| (key(&x.genes), x.outcome()))
            .collect();
        let mut in_batch: std::collections::HashMap<Vec<u64>, usize> =
            std::collections::HashMap::new();
        let mut batch = Vec::new();
        let mut sources = Vec::with_capacity(n.saturating_sub(self.settings.elitism));
        for ind in next.iter_mut().skip(self.settings.elitism) {
            self.genome.repair(&mut ind.genes);
            let k = key(&ind.genes);
            sources.push(if let Some(&o) = known.get(&k) {
                Source::Known(o)
            } else if let Some(&j) = in_batch.get(&k) {
                Source::Batch(j)
            } else {
                in_batch.insert(k, batch.len());
                batch.push(ind.genes.clone());
                Source::Batch(batch.len() - 1)
            });
        }
        Pending {
            next,
            sources,
            batch,
        }
    }

    /// Progress now.
    pub fn progress(&mut self) -> Progress {
        let n = self.pop.len() as f64;
        let mean = self.pop.iter().map(|x| x.fitness.min(1.0e9)).sum::<f64>() / n;
        let feasible = self.pop.iter().filter(|x| x.feasible).count() as f64 / n;
        let best = self.best_feasible.clone();
        let (strategy, ratio, motor) = match &best {
            Some(b) => {
                let d = self.genome.decode(&b.genes);
                (
                    Some(d.strategy),
                    d.gear_ratio,
                    d.motor
                        .and_then(|i| self.eval.motors().get(i))
                        .map(|s| s.id.clone()),
                )
            }
            None => (None, None, None),
        };
        let scored = best
            .as_ref()
            .map(|b| self.eval.simulator().score(self.lap_m, b.hydrogen_j));
        let score_unit = self.eval.simulator().score(self.lap_m, 1.0).1;
        let km_per_m3 = scored.filter(|(_, u)| *u == "km/m³").map(|(s, _)| s);
        Progress {
            generation: self.generation,
            generations_planned: self.settings.generations,
            evaluations: self.evaluations,
            best_fitness_j: self.pop[0].fitness,
            best_feasible_hydrogen_j: best.as_ref().map(|b| b.hydrogen_j),
            best_km_per_m3: km_per_m3,
            best_score: scored.map(|(s, _)| s),
            score_unit,
            mean_fitness_j: mean,
            feasible_share: feasible,
            best_strategy: strategy,
            best_gear_ratio: ratio,
            best_motor: motor,
            finished: self.done(),
            converged_at: self.converged_at,
        }
    }

    /// The best feasible individual, re-simulated without penalties (with trace), or
    /// `None` if no feasible strategy has been found.
    pub fn best(&mut self) -> Option<Best> {
        let b = self.best_feasible.clone()?;
        self.evaluations += 1;
        Some(self.eval.best(&b.genes))
    }

    /// The best feasible individual's genes (repaired), or `None`: with
    /// [`Evaluator::best`] on another evaluator of the same design, the same [`Best`].
    pub fn best_genes(&self) -> Option<&[f64]> {
        self.best_feasible.as_ref().map(|b| b.genes.as_slice())
    }

    /// Generations run so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The settings.
    pub fn settings(&self) -> &GaSettings {
        &self.settings
    }

    /// The genome: where each gene lives and its bounds.
    pub fn genome(&self) -> &Genome {
        &self.genome
    }

    /// The evaluator this optimiser simulates with: clone it for threads or workers that
    /// share out [`Optimizer::ask`]'s batches.
    pub fn evaluator(&self) -> &Evaluator {
        &self.eval
    }
}
