//! The optimiser: a mixed-integer genetic algorithm over the Adaptive Sections strategy
//! (MODEL.md §10–§11, the seed's 4.8) and, optionally, the powertrain choices (overall
//! gear ratio, motor from the catalogue); and in [`bound`] a dynamic-programming solver
//! that gives the least hydrogen any strategy could reach on its discretisation.
//!
//! ## The genetic algorithm
//!
//! An individual with `N` active sections (`N − 1` motoring, the last braking to the
//! stop) carries the genes `[x_2…x_{N−1}, x_N, d_1…d_{N−1}, I_1…I_{N−1}, J_1…J_{N−1}]`
//! (section 1 starts at the standing start; `J` are the end currents of sections that ramp
//! linearly from `I` to `J`, left out with `ramps: false` for the seed's constant
//! currents), plus a gear-ratio gene and a motor-index gene when those are searched.
//! Ramps are the default because the DP optimum ramps: it starts hard and eases off, and
//! builds the current up the climb; constant sections cannot follow it and stayed 2.4–3.4 %
//! from the bound on the default design, ramps come within about 1 %. Positions and lengths are whole metres, currents are stepped finely
//! (`current_step_a`), the motor index is an integer; the ratio is stepped too.
//!
//! - **Repair** keeps every individual inside the lap and the sections in order without
//!   overlap (sort by start, push starts past the previous end, shrink what no longer
//!   fits), and writes the repaired genes back (Lamarckian repair).
//! - **Penalties** for what repair cannot fix — lap time, speed, traction, current limit,
//!   stall, missed stop, fuel-cell power — are graded in joules of hydrogen, so the search
//!   can walk from infeasible to feasible. Only feasible individuals can become the
//!   reported best, which is re-simulated without penalties; if none is found, the
//!   optimiser says so.
//! - **Operators**: tournament selection, blend (BLX-α) crossover, Gaussian mutation with
//!   a step that shrinks over the run, elitism, and a final pattern-search polish of the
//!   best feasible individual (a memetic step). All are settings with defaults.
//! - **Reproducible**: one seeded xoshiro256++ stream, no clock, no threads, and portable
//!   maths, so the same seed gives the same result bit for bit natively and in wasm.
//! - **Stepped**: [`Optimizer::step`] runs some generations and returns [`Progress`]; the
//!   search can stop between steps and resume. The page's worker and the command line
//!   both drive this one API.

pub mod bound;

use crate::error::{DesignError, Error};
use crate::motor::MotorSpec;
use crate::sim::{LapResult, Simulator, Violation};
use crate::strategy::{Section, Strategy};
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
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
    /// Laps the final local polish may spend on the best feasible individual (a pattern
    /// search over each gene at shrinking steps; 0 to skip).
    pub polish_evaluations: usize,
    /// Current resolution, A (0 for continuous).
    pub current_step_a: f64,
    /// Let each motoring section ramp its current linearly from start to end (one more
    /// gene per section); `false` keeps the seed's constant current per section.
    pub ramps: bool,
    /// Shortest motoring section, m.
    pub min_section_m: f64,
    /// Shortest braking section, m.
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
            polish_evaluations: 3000,
            current_step_a: 0.1,
            ramps: true,
            min_section_m: 5.0,
            min_brake_m: 5.0,
            gear_ratio: None,
            motors: Vec::new(),
        }
    }
}

impl GaSettings {
    fn validate(&self) -> Result<(), DesignError> {
        let bad = |field: &str, value: f64, valid: &str| {
            Err(DesignError::OutOfRange {
                field: format!("ga.{field}"),
                value,
                valid: valid.into(),
            })
        };
        if !(2..=20).contains(&self.sections) {
            return bad(
                "sections",
                self.sections as f64,
                "2..=20 (one of them the braking section)",
            );
        }
        if !(4..=10_000).contains(&self.population) {
            return bad("population", self.population as f64, "4..=10000");
        }
        if self.generations == 0 || self.generations > 100_000 {
            return bad("generations", self.generations as f64, "1..=100000");
        }
        if !(1..=self.population).contains(&self.tournament) {
            return bad("tournament", self.tournament as f64, "1..=population");
        }
        if self.elitism >= self.population {
            return bad("elitism", self.elitism as f64, "0..population");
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

/// What a step reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Progress {
    /// Generations run so far.
    pub generation: usize,
    /// Laps simulated so far.
    pub evaluations: u64,
    /// Best fitness (hydrogen + penalties), J.
    pub best_fitness_j: f64,
    /// Hydrogen of the best feasible individual, J (None if none yet).
    pub best_feasible_hydrogen_j: Option<f64>,
    /// Score of the best feasible individual, km/m³.
    pub best_km_per_m3: Option<f64>,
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
    /// Whether the planned generations are done.
    pub finished: bool,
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
}

#[derive(Debug, Clone)]
struct Individual {
    genes: Vec<f64>,
    fitness: f64,
    feasible: bool,
    hydrogen_j: f64,
}

/// Gene bounds and kinds.
#[derive(Debug, Clone, Copy)]
struct Gene {
    lo: f64,
    hi: f64,
    step: f64,
}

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
            Violation::CurrentLimit {
                from_m,
                to_m,
                requested_a,
                available_a,
            } => 1.0e3 + 20.0 * (requested_a - available_a) * (1.0 + (to_m - from_m) / 10.0),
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
        };
    }
    p
}

/// The GA, stepped.
#[derive(Debug, Clone)]
pub struct Optimizer {
    sim: Simulator,
    settings: GaSettings,
    genes: Vec<Gene>,
    motors: Vec<MotorSpec>,
    base_ratio: f64,
    base_motor: String,
    rng: Xoshiro256PlusPlus,
    pop: Vec<Individual>,
    generation: usize,
    evaluations: u64,
    best_feasible: Option<Individual>,
    lap_m: f64,
    stop_m: f64,
    seed_strategy: Strategy,
    /// The (motor index, ratio) the simulator is set to, so it is reconfigured only when
    /// an individual's powertrain genes differ from the last one's.
    configured: (Option<usize>, f64),
    h2: crate::hydrogen::HydrogenSettings,
}

impl Optimizer {
    /// A new optimiser for a design on a track, seeded. The design's own strategy seeds
    /// one individual when it has `settings.sections` sections.
    pub fn new(
        design: &crate::Design,
        track: &crate::Track,
        settings: GaSettings,
    ) -> Result<Optimizer, Error> {
        settings.validate()?;
        let sim = Simulator::new(design, track)?;
        let lap_m = sim.track().length_m;
        let stop_m = lap_m; // the lap line: sections run to the end of the lap
        let m = settings.sections - 1;
        let motors: Vec<MotorSpec> = settings
            .motors
            .iter()
            .map(|id| crate::motor::find(id))
            .collect::<Result<_, _>>()?;
        let i_max = motors
            .iter()
            .map(|s| s.peak_current_a)
            .fold(sim.motor().i_peak, f64::max);
        let mut genes = Vec::new();
        // Starts of sections 2..N-1 and of the brake.
        for _ in 1..m {
            genes.push(Gene {
                lo: 0.0,
                hi: lap_m,
                step: 1.0,
            });
        }
        genes.push(Gene {
            lo: lap_m * 0.5,
            hi: lap_m - settings.min_brake_m,
            step: 1.0,
        });
        for _ in 0..m {
            genes.push(Gene {
                lo: settings.min_section_m,
                hi: lap_m * 0.5,
                step: 1.0,
            });
        }
        // Currents at the starts of the sections, then (with ramps) at their ends.
        let current_genes = if settings.ramps { 2 * m } else { m };
        for _ in 0..current_genes {
            genes.push(Gene {
                lo: 1.0,
                hi: i_max,
                step: settings.current_step_a,
            });
        }
        if let Some(g) = settings.gear_ratio {
            genes.push(Gene {
                lo: g.min,
                hi: g.max,
                step: g.step,
            });
        }
        if !motors.is_empty() {
            genes.push(Gene {
                lo: 0.0,
                hi: (motors.len() - 1) as f64,
                step: 1.0,
            });
        }
        let base_ratio = sim.gear_ratio();
        let base_motor = sim.motor().spec.id.clone();
        let rng = Xoshiro256PlusPlus::seed_from_u64(settings.seed);
        let mut o = Optimizer {
            sim,
            settings,
            genes,
            motors,
            base_ratio,
            base_motor,
            rng,
            pop: Vec::new(),
            generation: 0,
            evaluations: 0,
            best_feasible: None,
            lap_m,
            stop_m,
            seed_strategy: design.strategy.clone(),
            configured: (None, base_ratio),
            h2: design.environment.hydrogen,
        };
        o.init_population();
        Ok(o)
    }

    fn uniform(&mut self) -> f64 {
        // 53 random bits → [0, 1).
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn index(&mut self, n: usize) -> usize {
        (((self.rng.next_u64() >> 32) * n as u64) >> 32) as usize
    }

    fn gaussian(&mut self) -> f64 {
        // Box–Muller with portable maths.
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * crate::math::ln(u1)).sqrt() * crate::math::cos(2.0 * std::f64::consts::PI * u2)
    }

    fn m(&self) -> usize {
        self.settings.sections - 1
    }

    /// Number of strategy genes: starts, lengths, currents and (with ramps) end currents;
    /// the powertrain genes follow.
    fn strategy_genes(&self) -> usize {
        if self.settings.ramps {
            4 * self.m()
        } else {
            3 * self.m()
        }
    }

    /// Seed the population: sections spread over the lap with random lengths and
    /// currents (the first at the standing start), plus one individual from the design's
    /// own strategy when it has the same number of sections.
    fn init_population(&mut self) {
        let m = self.m();
        let n = self.settings.population;
        let lap = self.lap_m;
        let mut pop = Vec::with_capacity(n);
        for k in 0..n {
            let mut g = vec![0.0; self.genes.len()];
            // Starts spread evenly with jitter.
            for j in 1..m {
                let base = lap * j as f64 / m as f64 * 0.9;
                g[j - 1] = base + (self.uniform() - 0.5) * lap / m as f64 * 0.5;
            }
            g[m - 1] = lap * (0.85 + 0.13 * self.uniform());
            for j in 0..m {
                g[m + j] = 20.0 + self.uniform() * lap / (2.0 * m as f64);
                g[2 * m + j] = 5.0 + self.uniform() * 40.0;
                if self.settings.ramps {
                    // Half the population starts constant, half ramping either way.
                    g[3 * m + j] = if k % 2 == 0 {
                        g[2 * m + j]
                    } else {
                        g[2 * m + j] * (0.4 + 1.2 * self.uniform())
                    };
                }
            }
            let mut extra = self.strategy_genes();
            if let Some(gr) = self.settings.gear_ratio {
                g[extra] = gr.min + self.uniform() * (gr.max - gr.min);
                extra += 1;
            }
            if !self.motors.is_empty() {
                g[extra] = self.index(self.motors.len()) as f64;
            }
            if k == 0 {
                if let Some(seeded) = self.genes_from(&self.seed_strategy) {
                    g[..seeded.len()].copy_from_slice(&seeded);
                }
            }
            pop.push(Individual {
                genes: g,
                fitness: f64::INFINITY,
                feasible: false,
                hydrogen_j: f64::INFINITY,
            });
        }
        self.pop = pop;
        for i in 0..self.pop.len() {
            self.evaluate_at(i);
        }
        self.sort_and_track();
    }

    /// Strategy genes from a strategy with the right number of sections (a ramping
    /// section seeds constant-current genes with its start current).
    fn genes_from(&self, s: &Strategy) -> Option<Vec<f64>> {
        let m = self.m();
        let motors: Vec<(f64, f64, f64, f64)> = s
            .sections
            .iter()
            .filter_map(|x| match *x {
                Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } => Some((
                    start_m,
                    length_m,
                    current_a,
                    current_end_a.unwrap_or(current_a),
                )),
                Section::Brake { .. } => None,
            })
            .collect();
        let brake = s.sections.iter().find_map(|x| match *x {
            Section::Brake { start_m } => Some(start_m),
            Section::Motor { .. } => None,
        })?;
        if motors.len() != m {
            return None;
        }
        let mut g = vec![0.0; self.strategy_genes()];
        for j in 1..m {
            g[j - 1] = motors[j].0;
        }
        g[m - 1] = brake;
        for j in 0..m {
            g[m + j] = motors[j].1;
            g[2 * m + j] = motors[j].2;
            if self.settings.ramps {
                g[3 * m + j] = motors[j].3;
            }
        }
        Some(g)
    }

    /// Round to steps, clip to bounds, and repair the layout (sorted, no overlap, inside
    /// the lap, brake after the last section). Writes the repaired genes back.
    fn repair(&self, g: &mut [f64]) {
        for (x, b) in g.iter_mut().zip(&self.genes) {
            if !x.is_finite() {
                *x = b.lo;
            }
            if b.step >= 1.0 {
                *x = (*x / b.step).round() * b.step;
            } else if b.step > 0.0 {
                // Divide by the whole number of steps per unit so 22.4 stays 22.4.
                let per_unit = (1.0 / b.step).round();
                *x = (*x * per_unit).round() / per_unit;
            }
            *x = x.clamp(b.lo, b.hi);
        }
        let m = self.m();
        let min_len = self.settings.min_section_m;
        let ramps = self.settings.ramps;
        // Sections as (start, length, current, end current), sorted by start (section 1
        // stays first).
        let mut secs: Vec<(f64, f64, f64, f64)> = (0..m)
            .map(|j| {
                (
                    if j == 0 { 0.0 } else { g[j - 1] },
                    g[m + j],
                    g[2 * m + j],
                    if ramps { g[3 * m + j] } else { 0.0 },
                )
            })
            .collect();
        secs[1..].sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut brake = g[m - 1];
        let brake_latest = self.stop_m - self.settings.min_brake_m;
        // Sweep forward: each section starts at or after the previous end.
        let mut end = 0.0f64;
        for s in secs.iter_mut() {
            s.0 = s.0.max(end);
            end = s.0 + s.1;
        }
        // Fit everything before the brake, which must leave room to stop: shrink the
        // sections from the last backwards if needed.
        let room = brake.min(brake_latest);
        if end > room {
            let mut limit = room;
            for s in secs.iter_mut().rev() {
                if s.0 + s.1 > limit {
                    s.1 = (limit - s.0).max(min_len);
                    if s.0 + s.1 > limit {
                        s.0 = (limit - s.1).max(0.0);
                    }
                }
                limit = s.0;
            }
            secs[0].0 = 0.0;
            end = secs.iter().map(|s| s.0 + s.1).fold(0.0, f64::max);
        }
        brake = brake.max(end).min(brake_latest);
        for (j, s) in secs.iter().enumerate() {
            if j > 0 {
                g[j - 1] = s.0.round();
            }
            g[m + j] = s.1.round().max(1.0);
            g[2 * m + j] = s.2;
            if ramps {
                g[3 * m + j] = s.3;
            }
        }
        g[m - 1] = brake.round();
    }

    /// Decode genes into (strategy, ratio, motor index).
    fn decode(&self, g: &[f64]) -> (Strategy, Option<f64>, Option<usize>) {
        let m = self.m();
        let mut sections = Vec::with_capacity(m + 1);
        for j in 0..m {
            let start_m = if j == 0 { 0.0 } else { g[j - 1] };
            let current_a = g[2 * m + j];
            let current_end_a = self
                .settings
                .ramps
                .then(|| g[3 * m + j])
                .filter(|&e| e != current_a);
            sections.push(Section::Motor {
                start_m,
                length_m: g[m + j],
                current_a,
                current_end_a,
            });
        }
        sections.push(Section::Brake { start_m: g[m - 1] });
        let mut k = self.strategy_genes();
        let ratio = self.settings.gear_ratio.map(|_| {
            k += 1;
            g[k - 1]
        });
        let motor = (!self.motors.is_empty()).then(|| g[k].round() as usize);
        (Strategy { sections }, ratio, motor)
    }

    fn simulate_genes(&mut self, g: &[f64], trace: bool) -> LapResult {
        let (s, ratio, motor) = self.decode(g);
        let wanted = (motor, ratio.unwrap_or(self.base_ratio));
        if wanted != self.configured {
            let spec = motor.and_then(|i| self.motors.get(i));
            // Both are validated ranges; a failure would only keep the previous setting.
            let _ = self.sim.set_powertrain(spec, Some(wanted.1));
            self.configured = wanted;
        }
        self.evaluations += 1;
        self.sim.simulate(&s, trace)
    }

    /// Repair individual `i`'s genes, then simulate it.
    fn evaluate_at(&mut self, i: usize) {
        let mut g = std::mem::take(&mut self.pop[i].genes);
        self.repair(&mut g);
        self.pop[i].genes = g;
        self.evaluate_repaired(i);
    }

    /// Simulate individual `i`, whose genes are already repaired.
    fn evaluate_repaired(&mut self, i: usize) {
        let g = std::mem::take(&mut self.pop[i].genes);
        let r = self.simulate_genes(&g, false);
        let pen = penalty_j(&r);
        let ind = &mut self.pop[i];
        ind.genes = g;
        ind.feasible = r.feasible;
        ind.hydrogen_j = r.energy_j.hydrogen;
        ind.fitness = r.energy_j.hydrogen + pen;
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
        let mut best = self.index(self.pop.len());
        for _ in 1..self.settings.tournament {
            let c = self.index(self.pop.len());
            if self.pop[c].fitness < self.pop[best].fitness {
                best = c;
            }
        }
        best
    }

    /// Run `generations` more generations (stopping at the planned total) and report.
    pub fn step(&mut self, generations: usize) -> Progress {
        for _ in 0..generations {
            if self.generation >= self.settings.generations {
                break;
            }
            self.next_generation();
            if self.generation == self.settings.generations {
                self.polish();
            }
        }
        self.progress()
    }

    fn next_generation(&mut self) {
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
            if self.uniform() < self.settings.crossover_rate {
                let alpha = self.settings.blend_alpha;
                for (k, gene) in child.iter_mut().enumerate() {
                    let (x, y) = (self.pop[a].genes[k], self.pop[b].genes[k]);
                    let u = -alpha + (1.0 + 2.0 * alpha) * self.uniform();
                    *gene = x + u * (y - x);
                }
            }
            for (k, gene) in child.iter_mut().enumerate() {
                if self.uniform() < self.settings.mutation_rate {
                    let range = self.genes[k].hi - self.genes[k].lo;
                    let step = self.gaussian() * scale * range;
                    // Integer genes move at least one step when they mutate.
                    let min_step = self.genes[k].step;
                    *gene += if step.abs() < min_step && min_step >= 1.0 {
                        min_step * step.signum()
                    } else {
                        step
                    };
                }
            }
            next.push(Individual {
                genes: child,
                fitness: f64::INFINITY,
                feasible: false,
                hydrogen_j: f64::INFINITY,
            });
        }
        // A child whose repaired genes equal an individual's of this or the last
        // generation gets that individual's result instead of a second, identical lap
        // (the simulation is deterministic, so nothing changes but the time).
        let key = |g: &[f64]| g.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        let mut known: std::collections::HashMap<Vec<u64>, (f64, bool, f64)> = self
            .pop
            .iter()
            .map(|x| (key(&x.genes), (x.fitness, x.feasible, x.hydrogen_j)))
            .collect();
        self.pop = next;
        for i in self.settings.elitism..self.pop.len() {
            let mut g = std::mem::take(&mut self.pop[i].genes);
            self.repair(&mut g);
            let k = key(&g);
            self.pop[i].genes = g;
            match known.get(&k) {
                Some(&(fitness, feasible, hydrogen_j)) => {
                    let ind = &mut self.pop[i];
                    (ind.fitness, ind.feasible, ind.hydrogen_j) = (fitness, feasible, hydrogen_j);
                }
                None => {
                    self.evaluate_repaired(i);
                    let x = &self.pop[i];
                    known.insert(k, (x.fitness, x.feasible, x.hydrogen_j));
                }
            }
        }
        self.sort_and_track();
        self.generation += 1;
    }

    /// Pattern search on the best feasible individual: for each gene, try moving it up
    /// and down by a step, keep any feasible improvement, and halve the steps when a sweep
    /// finds none. Deterministic; bounded by `polish_evaluations`.
    fn polish(&mut self) {
        let Some(mut best) = self.best_feasible.clone() else {
            return;
        };
        let budget = self.settings.polish_evaluations as u64;
        let start = self.evaluations;
        // Initial steps: 16 m for positions and lengths, 2 A for currents, 0.4 for the ratio.
        let mut steps: Vec<f64> = self
            .genes
            .iter()
            .map(|g| {
                if g.step >= 1.0 && g.hi - g.lo > 50.0 {
                    16.0
                } else if g.step >= 1.0 {
                    1.0
                } else {
                    2.0
                }
            })
            .collect();
        while self.evaluations - start < budget {
            let mut improved = false;
            for k in 0..self.genes.len() {
                for dir in [1.0, -1.0] {
                    if self.evaluations - start >= budget {
                        break;
                    }
                    let mut g = best.genes.clone();
                    g[k] += dir * steps[k];
                    self.repair(&mut g);
                    if g == best.genes {
                        continue;
                    }
                    let r = self.simulate_genes(&g, false);
                    if r.feasible && r.energy_j.hydrogen < best.hydrogen_j {
                        best = Individual {
                            genes: g,
                            fitness: r.energy_j.hydrogen,
                            feasible: true,
                            hydrogen_j: r.energy_j.hydrogen,
                        };
                        improved = true;
                    }
                }
            }
            if !improved {
                let mut any = false;
                for (st, g) in steps.iter_mut().zip(&self.genes) {
                    let floor = if g.step > 0.0 { g.step } else { 0.01 };
                    if *st > floor {
                        *st = (*st / 2.0).max(floor);
                        any = true;
                    }
                }
                if !any {
                    break;
                }
            }
        }
        self.pop[0] = best.clone();
        self.best_feasible = Some(best);
    }

    /// Progress now.
    pub fn progress(&mut self) -> Progress {
        let n = self.pop.len() as f64;
        let mean = self.pop.iter().map(|x| x.fitness.min(1.0e9)).sum::<f64>() / n;
        let feasible = self.pop.iter().filter(|x| x.feasible).count() as f64 / n;
        let best = self.best_feasible.clone();
        let (strategy, ratio, motor) = match &best {
            Some(b) => {
                let (s, r, m) = self.decode(&b.genes);
                (
                    Some(s),
                    r,
                    m.and_then(|i| self.motors.get(i)).map(|s| s.id.clone()),
                )
            }
            None => (None, None, None),
        };
        let km_per_m3 = best
            .as_ref()
            .map(|b| self.h2.scores(self.lap_m, b.hydrogen_j).km_per_m3);
        Progress {
            generation: self.generation,
            evaluations: self.evaluations,
            best_fitness_j: self.pop[0].fitness,
            best_feasible_hydrogen_j: best.as_ref().map(|b| b.hydrogen_j),
            best_km_per_m3: km_per_m3,
            mean_fitness_j: mean,
            feasible_share: feasible,
            best_strategy: strategy,
            best_gear_ratio: ratio,
            best_motor: motor,
            finished: self.generation >= self.settings.generations,
        }
    }

    /// The best feasible individual, re-simulated without penalties (with trace), or
    /// `None` if no feasible strategy has been found.
    pub fn best(&mut self) -> Option<Best> {
        let b = self.best_feasible.clone()?;
        let r = self.simulate_genes(&b.genes, true);
        let (strategy, ratio, motor) = self.decode(&b.genes);
        Some(Best {
            strategy,
            gear_ratio: ratio.unwrap_or(self.base_ratio),
            motor: motor
                .and_then(|i| self.motors.get(i))
                .map_or(self.base_motor.clone(), |s| s.id.clone()),
            result: r,
        })
    }

    /// Generations run so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The settings.
    pub fn settings(&self) -> &GaSettings {
        &self.settings
    }
}
