//! The final polish of [`Optimizer`]: pattern searches on the best feasible individual,
//! first on hydrogen + λ · lap time when seeded from the bound (the priced polish), then
//! on hydrogen, each move brought back on time when it is only late.

use super::{Individual, Optimizer};
use crate::sim::LapResult;

/// Whether the lap's only fault is being over the time limit.
fn only_late(r: &LapResult) -> bool {
    r.completed
        && !r.violations.is_empty()
        && r.violations
            .iter()
            .all(|v| matches!(v, crate::sim::Violation::LapTime { .. }))
}

impl Optimizer {
    /// Evaluate a polish move `g` (repaired) and take it as `best` if it uses less
    /// hydrogen and is feasible — or only late, and brought back on time: the optimum
    /// sits on the lap-time limit, where a move that saves hydrogen usually slows the
    /// lap, so the search moves along the limit.
    fn try_move(&mut self, g: Vec<f64>, best: &mut Individual) -> bool {
        let r = self.simulate_genes(&g, false);
        let candidate = if r.feasible {
            Some((g, r.scored_energy_j))
        } else if only_late(&r) {
            self.back_on_time(&g, best.hydrogen_j)
        } else {
            None
        };
        match candidate {
            Some((genes, h)) if h < best.hydrogen_j => {
                *best = Individual {
                    genes,
                    fitness: h,
                    feasible: true,
                    hydrogen_j: h,
                };
                true
            }
            _ => false,
        }
    }

    /// `g` with every section current scaled up by the least factor (up to 1.1, found in
    /// five halvings) that brings the lap back within the time limit, with its hydrogen,
    /// if that uses less than `than_j`.
    fn back_on_time(&mut self, g: &[f64], than_j: f64) -> Option<(Vec<f64>, f64)> {
        self.least_feasible_scale(g, (1.0, 1.1), 5, false)
            .filter(|(_, h)| *h < than_j)
    }

    /// Pattern search on the best feasible individual: for each gene, try moving it up
    /// and down by a step, keep any feasible improvement, and halve the steps when a sweep
    /// finds none. Deterministic; bounded by `polish_evaluations`.
    pub(super) fn polish(&mut self) {
        // Seeded from the bound, four fifths of the budget go to the priced polish: the
        // plain one after it rarely finds more (default lap, 5 seeds: giving the priced
        // one 1,920 of 2,400 laps instead of 1,500 of 3,000 ended 0.91 % from the bound
        // instead of 0.95 % with 5 sections, and no worse anywhere else).
        let total = self.settings.polish_evaluations as u64;
        let priced = if self.lambda_j_per_s.is_some() {
            total * 4 / 5
        } else {
            0
        };
        if let Some(lambda) = self.lambda_j_per_s {
            self.polish_priced(lambda, priced);
        }
        let Some(mut best) = self.best_feasible.clone() else {
            return;
        };
        let budget = total - priced;
        let start = self.evaluations;
        let mut steps = self.polish_steps();
        while self.evaluations - start < budget {
            let mut improved = false;
            for k in 0..self.genome.len() {
                for dir in [1.0, -1.0] {
                    if self.evaluations - start >= budget {
                        break;
                    }
                    let mut g = best.genes.clone();
                    g[k] += dir * steps[k];
                    self.genome.repair(&mut g);
                    if g == best.genes {
                        continue;
                    }
                    improved |= self.try_move(g, &mut best);
                }
            }
            if !improved {
                // Trade current between two sections: one up, the other down, by the
                // same step (the lap time barely moves, the energy may).
                let layout = *self.genome.layout();
                let currents: Vec<usize> = (0..layout.motoring_sections())
                    .flat_map(|j| std::iter::once(layout.current(j)).chain(layout.current_end(j)))
                    .collect();
                'pairs: for &a in &currents {
                    for &b in &currents {
                        if a == b {
                            continue;
                        }
                        if self.evaluations - start >= budget {
                            break 'pairs;
                        }
                        let mut g = best.genes.clone();
                        g[a] += steps[a];
                        g[b] -= steps[b];
                        self.genome.repair(&mut g);
                        if g == best.genes {
                            continue;
                        }
                        improved |= self.try_move(g, &mut best);
                    }
                }
            }
            if !improved && !self.halve_steps(&mut steps) {
                break;
            }
        }
        self.pop[0] = best.clone();
        self.best_feasible = Some(best);
    }

    /// Initial polish steps: 16 m for positions and lengths, 2 A for currents, 0.4 for
    /// the ratio.
    fn polish_steps(&self) -> Vec<f64> {
        self.genome
            .bounds()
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
            .collect()
    }

    /// Halve every polish step down to its gene's own step (0.01 for a continuous gene);
    /// false when all are there already (the search has converged).
    fn halve_steps(&self, steps: &mut [f64]) -> bool {
        let mut any = false;
        for (st, g) in steps.iter_mut().zip(self.genome.bounds()) {
            let floor = if g.step > 0.0 { g.step } else { 0.01 };
            if *st > floor {
                *st = (*st / 2.0).max(floor);
                any = true;
            }
        }
        any
    }

    /// The priced polish's moves, each a set of (gene, sign) moved together by their
    /// steps (and the opposite way): every gene alone; a section's start with its end
    /// kept (start and length opposite); a ramp tilted about its middle; current traded
    /// between two sections.
    fn polish_moves(&self) -> Vec<Vec<(usize, f64)>> {
        let layout = *self.genome.layout();
        let mut moves: Vec<Vec<(usize, f64)>> =
            (0..self.genome.len()).map(|k| vec![(k, 1.0)]).collect();
        let m = layout.motoring_sections();
        for j in 0..m {
            if let Some(s) = layout.start(j) {
                moves.push(vec![(s, 1.0), (layout.length(j), -1.0)]);
            }
            if let Some(e) = layout.current_end(j) {
                moves.push(vec![(layout.current(j), 1.0), (e, -1.0)]);
            }
        }
        for a in 0..m {
            for b in a + 1..m {
                let mut mv = vec![(layout.current(a), 1.0), (layout.current(b), -1.0)];
                mv.extend(layout.current_end(a).map(|k| (k, 1.0)));
                mv.extend(layout.current_end(b).map(|k| (k, -1.0)));
                moves.push(mv);
            }
        }
        moves
    }

    /// Pattern search from the best feasible individual on hydrogen + λ · lap time (λ the
    /// DP bound's price of time), over laps that finish with no fault but lateness; every
    /// feasible lap met that uses less hydrogen becomes the best, and the priced optimum,
    /// brought back on time, is the last candidate. At the constrained optimum the priced
    /// objective is stationary, so this walks along the time limit instead of stalling
    /// on it. A move that pays is tried again at twice its stride, while it pays (a line
    /// search along it), so a long way is walked in a few laps. Deterministic; at most
    /// `budget` laps and the five of the last correction.
    fn polish_priced(&mut self, lambda: f64, budget: u64) {
        let Some(mut best) = self.best_feasible.clone() else {
            return;
        };
        let start = self.evaluations;
        let priced = |r: &LapResult| r.scored_energy_j + lambda * r.lap_time_s;
        let mut cur = best.genes.clone();
        let mut cur_l = {
            let r = self.simulate_genes(&cur, false);
            priced(&r)
        };
        let mut cur_late = false;
        let mut steps = self.polish_steps();
        let moves = self.polish_moves();
        while self.evaluations - start < budget {
            let mut improved = false;
            for mv in &moves {
                for dir in [1.0, -1.0] {
                    // A move that pays is tried again at twice the stride, while it pays.
                    let mut stride = 1.0;
                    loop {
                        if self.evaluations - start >= budget {
                            break;
                        }
                        let mut g = cur.clone();
                        for &(k, sign) in mv {
                            g[k] += dir * sign * stride * steps[k];
                        }
                        self.genome.repair(&mut g);
                        if g == cur {
                            break;
                        }
                        let r = self.simulate_genes(&g, false);
                        if !(r.feasible || only_late(&r)) {
                            break;
                        }
                        let h = r.scored_energy_j;
                        if r.feasible && h < best.hydrogen_j {
                            best = Individual {
                                genes: g.clone(),
                                fitness: h,
                                feasible: true,
                                hydrogen_j: h,
                            };
                        }
                        let l = priced(&r);
                        if l >= cur_l {
                            break;
                        }
                        (cur, cur_l, cur_late) = (g, l, !r.feasible);
                        improved = true;
                        stride *= 2.0;
                    }
                }
            }
            if !improved && !self.halve_steps(&mut steps) {
                break;
            }
        }
        if cur_late {
            if let Some((genes, h)) = self.back_on_time(&cur, best.hydrogen_j) {
                best = Individual {
                    genes,
                    fitness: h,
                    feasible: true,
                    hydrogen_j: h,
                };
            }
        }
        self.pop[0] = best.clone();
        self.best_feasible = Some(best);
    }
}
