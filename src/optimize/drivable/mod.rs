//! A plan a person can follow (docs/model.md#a-plan-a-person-can-follow): the optimiser's
//! strategy made drivable — every switch point on a landmark the driver can see (the lap
//! line, a stop, a corner's entry, apex or exit, a 100 m board) when one is within reach,
//! constant currents on a few levels, no section shorter than the driver can hold — with
//! its currents scaled together to meet the time again, then searched within those rules
//! (`search.rs`; the rules and the shape in `rules.rs`), for one lap or every lap plan of
//! the attempt, and what that costs against the strategy it was made from.

mod rules;
mod search;

pub use rules::Drivability;
use rules::{check, landmarks};
use search::{drivable_lap, scaled, LapRule};

use crate::error::{DesignError, Error};
use crate::sim::{LapResult, LapStart, Simulator};
use crate::strategy::Strategy;
use crate::{Design, Track};
use serde::Serialize;

/// The drivable version of a strategy and what it costs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrivablePlan {
    /// The drivable strategy.
    pub strategy: Strategy,
    /// Its lap (judged at the lap-time limit).
    pub result: LapResult,
    /// The factor every current of the search's last plan was scaled by to meet the target
    /// (its levels as the snapping set them, or as the search moved them).
    pub current_scale: f64,
    /// The free strategy's scored energy, J, and the drivable one's.
    pub free_energy_j: f64,
    /// See [`DrivablePlan::free_energy_j`].
    pub energy_j: f64,
    /// (drivable − free) / free, %: what following it costs.
    pub drivability_cost_pct: f64,
    /// Where each switch point went, in words ("420 m → 400 m board").
    pub snapped: Vec<String>,
}

/// The drivable version of `free` (a strategy of `design` on `track`) under `d`: switch
/// points snapped, sections shorter than the least left out, ramps made constant at their
/// mean, the currents put on `d.levels` levels and all scaled together by the least
/// factor whose lap meets the design's target (its limit less its margin); then the
/// drivable search moves switch points between landmarks and currents between levels
/// while that lowers the energy on time.
pub fn make_drivable(
    design: &Design,
    track: &Track,
    free: &Strategy,
    d: &Drivability,
) -> Result<DrivablePlan, Error> {
    check(d)?;
    let mut sim = Simulator::new(design, track)?;
    sim.check_strategy(free)?;
    sim.judge_at_target(true);
    let rule = LapRule {
        start: None,
        budget_s: sim.target_time_s(),
        time_rule: true,
        end_kmh: 0.0,
    };
    let free_lap = sim.simulate(free, false);
    let marks = landmarks(track, &design.event.stops_m);
    let (strategy, hi, snapped) =
        drivable_lap(&mut sim, &rule, free, d, &marks, &design.event.stops_m)?;
    sim.judge_at_target(false);
    let result = sim.simulate(&strategy, true);
    let energy = result.scored_energy_j;
    let free_e = free_lap.scored_energy_j;
    Ok(DrivablePlan {
        strategy,
        current_scale: hi,
        free_energy_j: free_e,
        energy_j: energy,
        drivability_cost_pct: 100.0 * (energy - free_e) / free_e,
        snapped,
        result,
    })
}

/// The design's attempt made drivable ([`make_attempt_drivable`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrivableAttempt {
    /// Lap 1's drivable strategy, when the design has a first lap of its own (a flying
    /// design, or one with a first-lap strategy).
    pub first_lap_strategy: Option<Strategy>,
    /// The repeated laps' drivable strategy.
    pub strategy: Strategy,
    /// The last lap's, when the design has one of its own.
    pub last_lap_strategy: Option<Strategy>,
    /// The attempt with the free strategies: its scored energy, J.
    pub free_energy_j: f64,
    /// The attempt with the drivable ones: its scored energy, J.
    pub energy_j: f64,
    /// (drivable − free) / free over the attempt, %.
    pub drivability_cost_pct: f64,
    /// The attempt's score with the free strategies and with the drivable ones.
    pub free_score: f64,
    /// See [`DrivableAttempt::free_score`].
    pub score: f64,
    /// Their unit, `km/kWh` or `km/m³`.
    pub score_unit: &'static str,
    /// The drivable attempt's total time and its target, s.
    pub time_s: f64,
    /// See [`DrivableAttempt::time_s`].
    pub target_s: f64,
    /// Every switch point moved, in words, each with its lap ("lap 1: 420 m → 400 m board").
    pub snapped: Vec<String>,
}

/// Every lap plan of `design` made drivable under `d` (docs/model.md#a-plan-a-person-can-follow).
/// A design whose laps all start from rest with one strategy: that strategy, as
/// [`make_drivable`]. Otherwise lap 1 from rest, the repeated (flying) lap and the last
/// lap (if it has its own), each made drivable within its own time in the free attempt,
/// then all scaled together if the attempt would still end past its target; the cost is
/// over the whole attempt.
pub fn make_attempt_drivable(
    design: &Design,
    track: &Track,
    d: &Drivability,
) -> Result<DrivableAttempt, Error> {
    check(d)?;
    let mut sim = Simulator::new(design, track)?;
    let repeated = &design.strategy;
    let own_first = sim.flying_laps() || design.first_lap_strategy.is_some();
    if !own_first && design.last_lap_strategy.is_none() {
        let p = make_drivable(design, track, repeated, d)?;
        let n = f64::from(sim.attempt_lap_count());
        return Ok(DrivableAttempt {
            first_lap_strategy: None,
            strategy: p.strategy,
            last_lap_strategy: None,
            free_energy_j: n * p.free_energy_j,
            energy_j: n * p.energy_j,
            drivability_cost_pct: p.drivability_cost_pct,
            free_score: p.result.score * p.free_energy_j.recip() * p.energy_j,
            score: p.result.score,
            score_unit: p.result.score_unit,
            time_s: n * p.result.lap_time_s,
            target_s: n * sim.target_time_s(),
            snapped: p.snapped,
        });
    }
    let first = design.first_lap_strategy.as_ref().unwrap_or(repeated);
    let last = design.last_lap_strategy.as_ref();
    for s in [Some(first), Some(repeated), last].into_iter().flatten() {
        sim.check_strategy(s)?;
    }
    let free = sim.attempt(first, repeated, last);
    let laps = sim.attempt_laps(first, repeated, last, None);
    let n = laps.len();
    if n < sim.attempt_lap_count() as usize || !laps.iter().all(|l| l.completed) {
        return Err(DesignError::invalid(
            "drivability",
            "the design's own attempt does not finish: plan the attempt first".to_string(),
        ));
    }
    let marks = landmarks(track, &design.event.stops_m);
    let stops = &design.event.stops_m;
    let mut snapped = Vec::new();
    let mut lap = |sim: &mut Simulator, s: &Strategy, rule: LapRule, name: &str| {
        let (s, _, moves) = drivable_lap(sim, &rule, s, d, &marks, stops)?;
        snapped.extend(moves.into_iter().map(|m| format!("{name}: {m}")));
        Ok::<Strategy, Error>(s)
    };
    let flying = sim.flying_laps();
    // Lap 1 has a plan of its own only when the design gives it one or laps are flying.
    let first_d = if own_first {
        Some(lap(
            &mut sim,
            first,
            LapRule {
                start: Some(LapStart::default()),
                budget_s: laps[0].lap_time_s,
                time_rule: false,
                end_kmh: if flying { laps[0].lap_end_kmh } else { 0.0 },
            },
            "lap 1",
        )?)
    } else {
        None
    };
    // The repeated lap's own time in the free plan: a flying lap's periodic one (the laps
    // after lap 1 settle on it), else lap 2's.
    let budget_s = if flying {
        sim.simulate(repeated, false).lap_time_s
    } else {
        laps.get(1)
            .filter(|_| n > 2 || last.is_none())
            .map_or(sim.target_time_s(), |l| l.lap_time_s)
    };
    let repeated_d = lap(
        &mut sim,
        repeated,
        LapRule {
            start: if flying {
                None
            } else {
                Some(LapStart::default())
            },
            budget_s,
            time_rule: !flying,
            end_kmh: 0.0,
        },
        "the repeated laps",
    )?;
    let last_d = match last {
        Some(s) if n >= 2 => {
            let before = &laps[n - 2];
            let start = LapStart {
                speed_mps: if flying {
                    before.lap_end_kmh / 3.6
                } else {
                    0.0
                },
                pack: before.battery.map(|b| b.pack_end),
            };
            Some(lap(
                &mut sim,
                s,
                LapRule {
                    start: Some(start),
                    budget_s: laps[n - 1].lap_time_s,
                    time_rule: false,
                    end_kmh: 0.0,
                },
                "the last lap",
            )?)
        }
        _ => None,
    };
    // The drivable attempt may take as long as the free one, up to the attempt's limit (the
    // cost is then at the same time), and always as long as its target.
    let target = sim
        .attempt_target_s()
        .max(free.total_time_s.min(free.time_limit_s));
    let run = |sim: &mut Simulator, g: f64| {
        let (a, b, c) = (
            first_d.as_ref().map(|s| scaled(s, g)),
            scaled(&repeated_d, g),
            last_d.as_ref().map(|s| scaled(s, g)),
        );
        let r = sim.attempt(a.as_ref().unwrap_or(&b), &b, c.as_ref());
        (r, a, b, c)
    };
    let holds = |r: &crate::sim::AttemptResult| r.feasible && r.total_time_s <= target;
    // Each lap is on its own time from its free start; the laps' starts move with the laps
    // before them, so when the attempt still ends late every current is raised together
    // by the least factor up to 1.3 that makes it hold (bisection). A breach more current
    // cannot mend is reported as the plan at its own currents has it.
    let at_one = run(&mut sim, 1.0);
    let (r, a, b, c) = if holds(&at_one.0) {
        at_one
    } else if holds(&run(&mut sim, 1.3).0) {
        let (mut lo, mut hi) = (1.0, 1.3);
        while hi - lo > 1e-4 {
            let m = 0.5 * (lo + hi);
            if holds(&run(&mut sim, m).0) {
                hi = m;
            } else {
                lo = m;
            }
        }
        run(&mut sim, hi)
    } else {
        let r = &at_one.0;
        let why = if r.feasible || r.reasons.is_empty() {
            format!(
                "it takes {:.1} s against the attempt's target of {target:.1} s",
                r.total_time_s
            )
        } else {
            r.reasons.join("; ")
        };
        return Err(DesignError::invalid(
            "drivability",
            format!(
                "the drivable attempt does not hold ({why}): allow more levels, a shorter least section or a smaller snap distance"
            ),
        ));
    };
    Ok(DrivableAttempt {
        first_lap_strategy: a,
        strategy: b,
        last_lap_strategy: c,
        free_energy_j: free.energy_j,
        energy_j: r.energy_j,
        drivability_cost_pct: 100.0 * (r.energy_j - free.energy_j) / free.energy_j,
        free_score: free.score,
        score: r.score,
        score_unit: r.score_unit,
        time_s: r.total_time_s,
        target_s: target,
        snapped,
    })
}

/// What following a drivable plan costs, in words: `cost_pct` more energy than the
/// strategy it was made from, or less (that strategy was not the least energy for the time
/// the plan may take: it left time unused, or the search found better).
pub fn cost_words(cost_pct: f64) -> String {
    if cost_pct >= 0.0 {
        format!("following it costs {cost_pct:.2} % more energy than the strategy it was made from")
    } else {
        format!(
            "it uses {:.2} % less energy than the strategy it was made from, which was not the least for the time it may take",
            -cost_pct
        )
    }
}
