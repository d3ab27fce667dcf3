//! Planning the whole attempt (docs/model.md#planning-the-attempt): the repeated lap and the
//! first lap as two strategies under the attempt's one time limit.
//!
//! 1. The DP's estimate over the attempt ([`bound::solve_attempt`]) splits the time: where
//!    one multiplier on time meets the target, its repeated lap takes `T_r` (without the
//!    bound: the attempt's mean lap time).
//! 2. The repeated lap is searched as a lap of its own under `T_r` (a flying lap, or a lap
//!    from a stop), seeded from its bound like any search.
//! 3. Flying laps: the first lap is searched on the whole attempt it starts
//!    ([`Optimizer::for_attempt_lap`]): lap 1 from rest and every repeated lap after it,
//!    their energy together under the attempt's target. The first lap takes whatever time
//!    the repeated laps leave, and the speed it hands to lap 2 is priced by the laps that
//!    follow. Then the last lap likewise, with that first lap: its speed over the finish
//!    is worth nothing. Laps from a stop: every lap is the repeated one.
//!
//! The attempt is then run as the rules run it and judged at its limit.

use super::bound::{self, AttemptBound, BoundSettings, Gap};
use super::{AttemptLapKind, GaSettings, Optimizer};
use crate::error::{DesignError, Error};
use crate::sim::{AttemptResult, Simulator};
use crate::strategy::Strategy;
use serde::Serialize;

/// Rounds of the first and last laps' searches at most.
const ROUNDS: usize = 3;

/// Another round follows only if the last one lowered the attempt's energy by more than
/// this fraction.
const ROUND_GAIN: f64 = 1e-3;

/// A plan for the attempt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptPlan {
    /// Lap 1's strategy, from rest on the grid.
    pub first_lap_strategy: Strategy,
    /// The strategy of the laps between the first and the last.
    pub strategy: Strategy,
    /// The last lap's strategy (flying laps of an attempt of two laps or more): its speed
    /// over the finish is worth nothing.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_lap_strategy: Option<Strategy>,
    /// The attempt those two drive, judged at its limit.
    pub attempt: AttemptResult,
    /// What the search aimed at: the attempt's limit less the margin on every lap, s.
    pub target_s: f64,
    /// The repeated lap's own time limit in its search (its share of the target), s.
    pub repeated_lap_target_s: f64,
    /// The DP's estimate over the attempt, when it was solved.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bound: Option<AttemptBound>,
    /// The attempt's energy against that estimate.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap: Option<Gap>,
    /// Laps simulated by both searches (each first-lap individual runs the whole attempt).
    pub laps_simulated: u64,
    /// Generations of the repeated lap's search, the first lap's and the last lap's.
    pub generations: (usize, usize, usize),
}

/// Plan the attempt of `design` on `track` with the GA `settings` (its gear and motor genes
/// are left out: both laps keep the design's powertrain) and, unless `bound` is none, the
/// DP's estimate on that grid. `run` drives a search to its end (the command line shares
/// each generation among threads; [`run_here`] runs it on this thread).
pub fn plan_attempt(
    design: &crate::Design,
    track: &crate::Track,
    settings: &GaSettings,
    bound: Option<&BoundSettings>,
    run: &mut dyn FnMut(&mut Optimizer),
) -> Result<AttemptPlan, Error> {
    let settings = GaSettings {
        gear_ratio: None,
        motors: Vec::new(),
        ..settings.clone()
    };
    let mut sim = Simulator::new(design, track)?;
    let n = sim.attempt_lap_count();
    let target = sim.attempt_target_s();
    let ab = bound.map(|s| bound::solve_attempt(&sim, s)).transpose()?;
    let repeated_target = match &ab {
        Some(b) => b.repeated_lap_time_s,
        None => target / f64::from(n),
    };
    // The repeated lap, under its share of the time.
    let mut rd = design.clone();
    rd.event.lap_time_limit_s = repeated_target + design.event.lap_time_margin_s;
    let mut o2 = Optimizer::new(&rd, track, settings.clone())?;
    if let Some(s) = bound {
        let mut rsim = Simulator::new(&rd, track)?;
        let (b, mut physics) = bound::solve_keeping_physics(&mut rsim, s)?;
        o2.seed_from_bound_with(&b, Some(&mut physics));
    }
    run(&mut o2);
    let repeated = o2
        .best()
        .ok_or_else(|| no_plan("no repeated lap within the rules", &o2))?
        .strategy;
    let mut laps = o2.progress().evaluations;
    let mut generations = (o2.generation(), 0, 0);
    let (first, last) = if sim.flying_laps() && n > 1 {
        // Lap 1 from rest and the last lap in turn, each judged on the whole attempt with
        // the other's latest strategy (the repeated laps' fixed), until a round gains less
        // than `ROUND_GAIN` of the attempt's energy.
        let step_m = sim.track().step_m;
        let mut wd = design.clone();
        let (mut first, mut last) = (repeated.clone(), None::<Strategy>);
        let mut energy = f64::INFINITY;
        for _ in 0..ROUNDS {
            for kind in [AttemptLapKind::First, AttemptLapKind::Last] {
                let mut o = Optimizer::for_attempt_lap(
                    &wd,
                    track,
                    settings.clone(),
                    kind,
                    first.clone(),
                    repeated.clone(),
                    last.clone(),
                )?;
                let dp = ab.as_ref().map(|b| match kind {
                    AttemptLapKind::First => (&b.first_controls, b.lambda_j_per_s),
                    AttemptLapKind::Last => (&b.last_controls, b.lambda_j_per_s),
                });
                // Seeded from the DP's lap and the repeated one; a later round also from
                // the last round's (the design's strategy for that lap).
                seed(&mut o, &repeated, dp, step_m);
                run(&mut o);
                laps += o.progress().evaluations;
                let best = o.best().ok_or_else(|| {
                    no_plan(
                        match kind {
                            AttemptLapKind::First => {
                                "no first lap whose attempt is within the rules"
                            }
                            AttemptLapKind::Last => "no last lap whose attempt is within the rules",
                        },
                        &o,
                    )
                })?;
                match kind {
                    AttemptLapKind::First => {
                        generations.1 += o.generation();
                        first = best.strategy;
                        wd.first_lap_strategy = Some(first.clone());
                    }
                    AttemptLapKind::Last => {
                        generations.2 += o.generation();
                        last = Some(best.strategy);
                        wd.last_lap_strategy = last.clone();
                    }
                }
            }
            let e = sim.attempt(&first, &repeated, last.as_ref()).energy_j;
            let gained = energy - e;
            energy = energy.min(e);
            if gained < ROUND_GAIN * e {
                break;
            }
        }
        (first, last)
    } else {
        (repeated.clone(), None)
    };
    let attempt = sim.attempt(&first, &repeated, last.as_ref());
    let gap = ab
        .as_ref()
        .map(|b| bound::gap(attempt.energy_j, b.energy_j, !b.exact));
    Ok(AttemptPlan {
        first_lap_strategy: first,
        strategy: repeated,
        last_lap_strategy: last,
        attempt,
        target_s: target,
        repeated_lap_target_s: repeated_target,
        bound: ab,
        gap,
        laps_simulated: laps,
        generations,
    })
}

/// Run a search to its end on this thread.
pub fn run_here(o: &mut Optimizer) {
    while !o.step(1).finished {}
}

/// Seed a lap's search from the repeated strategy and, with the estimate, from the DP's own
/// lap (`controls`) projected onto the sections, time priced at its multiplier.
fn seed(
    o: &mut Optimizer,
    repeated: &Strategy,
    dp: Option<(&Vec<bound::Control>, f64)>,
    step_m: f64,
) {
    let mut seeds = vec![repeated.clone()];
    match dp {
        Some((controls, lambda)) => {
            let (sections, ramps) = (o.settings().sections, o.settings().ramps);
            seeds.extend(bound::project(controls, step_m, sections, ramps));
            o.seed_from_attempt_bound(&seeds, lambda);
        }
        None => {
            o.seed(&seeds);
        }
    }
}

fn no_plan(what: &str, o: &Optimizer) -> Error {
    DesignError::Invalid {
        field: "strategy".into(),
        message: format!(
            "{what} was found in {} generations; try more generations or sections",
            o.generation()
        ),
    }
    .into()
}

impl AttemptPlan {
    /// The plan in words for the page: the attempt it drives against its limit, its score,
    /// and its energy against the DP's estimate (said to be an estimate).
    pub fn summary(&self, h2: &crate::hydrogen::HydrogenSettings) -> String {
        let a = &self.attempt;
        let mut s = format!(
            "Planned: {} laps in {:.1} s of the attempt's {:.1} s (aimed at {:.1} s, the margin kept on every lap), {:.1} {} over the attempt{}.",
            a.laps.len(),
            a.total_time_s,
            a.time_limit_s,
            self.target_s,
            a.score,
            a.score_unit,
            if a.feasible { "" } else { "; not valid" }
        );
        if let (Some(b), Some(g)) = (&self.bound, &self.gap) {
            let amount = bound::energy_words(b.energy_j, b.score_unit == "km/kWh", h2);
            s.push_str(&format!(
                " The DP estimates the least any attempt can use at about {amount} ({:.1} {} at best); the plan uses {}. The estimate is the optimum on the DP's grid, not a proven bound.",
                b.score, b.score_unit, g.text
            ));
        }
        if self.last_lap_strategy.is_some() {
            s.push_str(" The plan has its own first and last laps.");
        }
        s
    }

    /// Write the plan into a design: its `strategy`, `first_lap_strategy` and
    /// `last_lap_strategy`.
    pub fn apply_to(&self, design: &mut crate::Design) {
        design.strategy = self.strategy.clone();
        design.first_lap_strategy = Some(self.first_lap_strategy.clone());
        design.last_lap_strategy = self.last_lap_strategy.clone();
    }
}
