//! Seeding the first population: strategies given ([`Optimizer::seed`]) and the DP
//! bound's policies projected onto the genome's sections ([`Optimizer::seed_from_bound`];
//! [`BoundSeeds`] when one bound seeds several searches), each scaled onto the lap-time
//! limit.

use super::{Individual, Optimizer};
use crate::optimize::bound;
use crate::optimize::Evaluator;
use crate::sim::LapResult;
use serde::{Deserialize, Serialize};

/// The most runs of motoring the seeds' passes of the limited DP allow
/// ([`Optimizer::seed_from_bound`]).
const SEED_RUNS_MAX: usize = 8;

/// Whether more current could cure the lap: it is late, or stops short, and breaks
/// nothing else that more current would make worse.
fn too_little(r: &LapResult) -> bool {
    r.violations.iter().all(|v| {
        matches!(
            v,
            crate::sim::Violation::LapTime { .. }
                | crate::sim::Violation::Stall { .. }
                | crate::sim::Violation::CannotStart { .. }
        )
    })
}

/// What the DP bound gives a search to start from, before the seeds are put on the
/// lap-time limit: the bound's price of time and its policies projected onto the genome's
/// sections ([`Optimizer::seed_from_bound`] says which). It depends on the design, the
/// track and the genome's shape only, not on the random seed, so a study computes it
/// once per point and every search of that point starts from it; it crosses to a pool
/// worker as JSON, exactly (`serde_json` reads floats back bit for bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoundSeeds {
    /// The bound's price of time, J of hydrogen per s (None unless finite and positive):
    /// the polish first descends hydrogen + this × lap time.
    pub lambda_j_per_s: Option<f64>,
    /// The strategies to seed, in order (each with the genome's number of sections).
    pub strategies: Vec<crate::Strategy>,
}

impl BoundSeeds {
    /// The seeds of the bound `b` for the genome of `eval` (`ramps`: whether its sections
    /// ramp their current), the limited DP's passes reading the step physics the bound
    /// cached when given ([`bound::solve_keeping_physics`]).
    pub fn of(
        eval: &Evaluator,
        ramps: bool,
        b: &bound::Bound,
        physics: Option<&mut bound::StepCache>,
    ) -> BoundSeeds {
        let lambda_j_per_s =
            (b.lambda_j_per_s.is_finite() && b.lambda_j_per_s > 0.0).then_some(b.lambda_j_per_s);
        let m = eval.genome().layout().motoring_sections();
        let sim = eval.simulator();
        let step_m = sim.track().step_m;
        let mut seeds = Vec::new();
        if m > 0 && b.lambda_j_per_s.is_finite() {
            let objective = bound::Objective::of(sim, b.store_price.unwrap_or(0.0));
            // As many runs as sections, and one fewer: a policy that uses every run
            // leaves no section to split its steep first run with. Past eight runs the
            // table would take more than about 95 MB (2(runs + 1) values per grid
            // state), and so many runs rarely bind. One table serves both budgets.
            let budgets: Vec<usize> = [m, m - 1]
                .into_iter()
                .filter(|r| (1..=SEED_RUNS_MAX).contains(r))
                .collect();
            if let Some(&top) = budgets.first() {
                let s = bound::BoundSettings {
                    max_runs: Some(top),
                    ..b.settings
                };
                let sols = bound::solve_run_budgets(
                    sim,
                    &s,
                    b.lambda_j_per_s,
                    &objective,
                    physics,
                    &budgets,
                );
                for sol in sols.iter().filter(|x| x.complete) {
                    if let Some(p) = bound::project(&sol.controls, step_m, m, ramps) {
                        seeds.push(p);
                    }
                }
            }
        }
        if let Some(s) = bound::project(&b.controls, step_m, m, ramps) {
            let mut stronger = s.clone();
            for sec in &mut stronger.sections {
                if let crate::Section::Motor {
                    current_a,
                    current_end_a,
                    ..
                } = sec
                {
                    *current_a *= 1.03;
                    if let Some(e) = current_end_a {
                        *e *= 1.03;
                    }
                }
            }
            seeds.push(s);
            seeds.push(stronger);
        }
        if let Some(s) = bound::project_with(&b.controls, step_m, m, ramps, false) {
            seeds.push(s);
        }
        BoundSeeds {
            lambda_j_per_s,
            strategies: seeds,
        }
    }
}

impl Optimizer {
    /// Put `strategies` (each with the settings' number of sections, e.g. the DP bound's
    /// policy projected onto them with `bound::project`) into the population in
    /// place of its worst individuals, before the first generation. A strategy of another
    /// shape is skipped. Returns how many were seeded. Deterministic.
    pub fn seed(&mut self, strategies: &[crate::Strategy]) -> usize {
        let genes: Vec<Vec<f64>> = strategies
            .iter()
            .filter_map(|s| self.genome.encode_strategy(s))
            .collect();
        self.seed_genes(&genes)
    }

    /// Put strategy genes in place of the population's worst individuals (the rest of
    /// each individual's genes kept), before the first generation.
    fn seed_genes(&mut self, strategies: &[Vec<f64>]) -> usize {
        if self.generation > 0 {
            return 0;
        }
        let mut seeded = 0;
        for genes in strategies {
            let Some(slot) = self.pop.len().checked_sub(1 + seeded) else {
                break;
            };
            let mut g = self.pop[slot].genes.clone();
            g[..genes.len()].copy_from_slice(genes);
            self.pop[slot] = Individual::unevaluated(g);
            self.evaluate_at(slot);
            seeded += 1;
        }
        self.sort_and_track();
        seeded
    }

    /// `g` with every motoring current scaled by the least factor in `range` (found in
    /// `halvings` halvings) whose repaired lap is feasible — its final brake started
    /// earlier where the tyres' grip asks, with `mind_grip` — with its hydrogen. Each
    /// halving goes up from a lap that more current could cure ([`too_little`]) and down
    /// from one over any other limit.
    pub(super) fn least_feasible_scale(
        &mut self,
        g: &[f64],
        range: (f64, f64),
        halvings: usize,
        mind_grip: bool,
    ) -> Option<(Vec<f64>, f64)> {
        let layout = *self.genome.layout();
        let (mut lo, mut hi) = range;
        let mut found = None;
        for _ in 0..halvings {
            let mid = 0.5 * (lo + hi);
            let mut x = g.to_vec();
            for j in 0..layout.motoring_sections() {
                x[layout.current(j)] *= mid;
                if let Some(k) = layout.current_end(j) {
                    x[k] *= mid;
                }
            }
            self.genome.repair(&mut x);
            let r = if mind_grip {
                self.brake_within_grip(&mut x)
            } else {
                self.simulate_genes(&x, false)
            };
            if r.feasible {
                hi = mid;
                found = Some((x, r.scored_energy_j));
            } else if too_little(&r) {
                lo = mid;
            } else {
                // Over a limit (current, speed, traction, the fuel cell's power): less.
                hi = mid;
            }
        }
        found
    }

    /// Seed the population from the DP bound's policy on this design and track: the
    /// policies of one more pass of the DP at the bound's multipliers, followed with the
    /// motor engaged at most as many times as this genome has motoring sections and with
    /// one fewer ([`BoundSettings::max_runs`](bound::BoundSettings::max_runs),
    /// `bound::solve_run_budgets`; up to eight runs), projected onto them; and the bound's own policy projected — the mean current
    /// of each merged run, the same 3 % stronger, and the current of its pulses. Each
    /// seed's currents are scaled to put its lap on the time limit (its brake started
    /// earlier where the tyres' grip asks). Returns how many were seeded.
    pub fn seed_from_bound(&mut self, b: &bound::Bound) -> usize {
        self.seed_from_bound_with(b, None)
    }

    /// [`Optimizer::seed_from_bound`], its passes of the limited DP reading the step physics
    /// the bound's own passes cached ([`bound::solve_keeping_physics`]): the same
    /// seeds bit for bit, without computing them again.
    pub fn seed_from_bound_with(
        &mut self,
        b: &bound::Bound,
        physics: Option<&mut bound::StepCache>,
    ) -> usize {
        let seeds = BoundSeeds::of(&self.eval, self.settings.ramps, b, physics);
        self.seed_from_bound_seeds(&seeds)
    }

    /// Seed the population from what [`BoundSeeds::of`] made of the DP bound (computed
    /// once for a design, and shared by searches from several random seeds): the same
    /// population, bit for bit, as [`Optimizer::seed_from_bound_with`] with that bound.
    /// Returns how many were seeded.
    pub fn seed_from_bound_seeds(&mut self, seeds: &BoundSeeds) -> usize {
        if let Some(l) = seeds.lambda_j_per_s {
            self.lambda_j_per_s = Some(l);
        }
        let n = self.seed_on_limit(&seeds.strategies);
        self.seeded_from_bound = n > 0;
        n
    }

    /// Seed the search of one lap of the attempt ([`Optimizer::for_attempt_lap`]) from the
    /// DP's estimate over the attempt: `strategies` (its lap of that kind projected onto the
    /// sections, the repeated lap), each with its currents scaled to put the attempt on its target, and time priced
    /// at the attempt's multiplier `lambda` (J/s) in the polish, as a search seeded from a
    /// lap's bound is. Returns how many were seeded.
    pub fn seed_from_attempt_bound(
        &mut self,
        strategies: &[crate::Strategy],
        lambda: f64,
    ) -> usize {
        if lambda.is_finite() && lambda > 0.0 {
            self.lambda_j_per_s = Some(lambda);
        }
        let n = self.seed_on_limit(strategies);
        self.seeded_from_bound = n > 0;
        n
    }

    /// [`Optimizer::seed`], each strategy's currents first scaled by the factor (within
    /// 0.8–1.25, twelve halvings) that puts its lap on the time limit: the least that
    /// meets it, or the same strategy if none in the range does.
    fn seed_on_limit(&mut self, strategies: &[crate::Strategy]) -> usize {
        if self.generation > 0 {
            return 0;
        }
        let mut genes = Vec::with_capacity(strategies.len());
        for s in strategies {
            let Some(head) = self.genome.encode_strategy(s) else {
                continue;
            };
            // The genes it will have in place of the individual it replaces (that
            // individual's own past the strategy: gear ratio, motor).
            let Some(slot) = self.pop.len().checked_sub(1 + genes.len()) else {
                break;
            };
            let mut g = self.pop[slot].genes.clone();
            g[..head.len()].copy_from_slice(&head);
            let found = self
                .least_feasible_scale(&g, (0.8, 1.25), 12, true)
                .map(|(x, _)| x);
            genes.push(found.unwrap_or(g));
        }
        self.seed_genes(&genes)
    }

    /// Simulate repaired genes `x`; while the final brake asks more of the tyres than
    /// they give (a seed's faster lap arriving faster), start it earlier by the distance
    /// the force ratio says (braking force ∝ v²/d), up to three times. Returns the last
    /// lap; `x` keeps the brake it had there.
    fn brake_within_grip(&mut self, x: &mut [f64]) -> LapResult {
        let bs = self.genome.layout().brake_start();
        let lap_m = self.eval.simulator().track().length_m;
        let mut r = self.simulate_genes(x, false);
        for _ in 0..3 {
            let Some(ratio) = r.violations.iter().find_map(|v| match *v {
                crate::sim::Violation::Braking {
                    to_m,
                    braking_n,
                    available_n,
                    ..
                } if to_m >= x[bs] && available_n > 0.0 => Some(braking_n / available_n),
                _ => None,
            }) else {
                break;
            };
            let d = (lap_m - x[bs]).max(1.0);
            x[bs] = lap_m - (d * ratio * 1.02 + 0.5);
            self.genome.repair(x);
            r = self.simulate_genes(x, false);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::too_little;
    use crate::{Design, Section, Simulator, Strategy, Track};

    fn lap(current_a: f64) -> crate::LapResult {
        let d = Design::default_design();
        let t = Track::builtin(crate::track::DEFAULT_TRACK).expect("built in");
        let mut sim = Simulator::new(&d, &t).expect("sim");
        let l = t.length_m;
        sim.simulate(
            &Strategy {
                sections: vec![
                    Section::motor(0.0, l - 40.0, current_a),
                    Section::Brake { start_m: l - 40.0 },
                ],
            },
            false,
        )
    }

    /// The seeds' scale search goes up for a lap that more current could cure (late, or
    /// stopping short) and down for one over a limit (here the speed limit, with the
    /// current held at what the motor's voltage allows).
    #[test]
    fn more_current_cures_a_late_lap_not_one_over_a_limit() {
        let slow = lap(2.0);
        assert!(!slow.feasible);
        assert!(too_little(&slow), "{:?}", slow.violations);
        let fast = lap(60.0);
        assert!(!fast.current_held.is_empty());
        assert!(!too_little(&fast), "{:?}", fast.violations);
    }
}
