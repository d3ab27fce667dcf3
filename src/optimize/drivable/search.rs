//! The drivable search (docs/model.md#a-plan-a-person-can-follow): a lap's drivable plan
//! put on time by scaling every current together, the brake point moved when the tyres
//! cannot stop the car, then moves that keep it drivable (switch points between landmarks,
//! currents between levels) kept while they lower the energy on time.

use super::rules::{shape, snap, Drivability};
use crate::error::{DesignError, Error};
use crate::sim::{LapResult, LapStart, Simulator, Violation};
use crate::strategy::{next_stop, Section, Strategy};

/// How one lap of a drivable plan is run and judged.
#[derive(Debug, Clone, Copy)]
pub(super) struct LapRule {
    /// Where it starts (none: as the design's laps do, a flying lap at its own periodic
    /// speed).
    pub(super) start: Option<LapStart>,
    /// Its time may not be longer, s.
    pub(super) budget_s: f64,
    /// Whether the per-lap time limit is a rule of this lap (not of an attempt's lap,
    /// which the attempt's total judges).
    pub(super) time_rule: bool,
    /// The least speed at its end, km/h: lap 1 of flying laps hands its speed to lap 2,
    /// so it may not end slower than the free plan's (0: any).
    pub(super) end_kmh: f64,
}

impl LapRule {
    pub(super) fn run(&self, sim: &mut Simulator, s: &Strategy, trace: bool) -> LapResult {
        match self.start {
            Some(st) => sim.simulate_from(s, trace, st),
            None => sim.simulate(s, trace),
        }
    }

    pub(super) fn on_time(&self, r: &LapResult) -> bool {
        r.completed && r.lap_time_s <= self.budget_s && r.lap_end_kmh >= self.end_kmh
    }

    /// The rules the lap breaks, in words.
    pub(super) fn breaches(&self, r: &LapResult) -> Vec<String> {
        r.violations
            .iter()
            .filter(|v| self.time_rule || !matches!(v, Violation::LapTime { .. }))
            .map(|v| v.to_string())
            .collect()
    }
}

/// Every motoring section's current times `f`.
pub(super) fn scaled(base: &Strategy, f: f64) -> Strategy {
    Strategy {
        sections: Section::scaled(&base.sections, f),
    }
}

/// The least factor in `lo..hi` whose lap of `base` scaled by it is on time (a stronger
/// drive is faster), to `tol`, or none when even `hi` is late.
fn least_on_time(
    sim: &mut Simulator,
    rule: &LapRule,
    base: &Strategy,
    (mut lo, mut hi): (f64, f64),
    tol: f64,
) -> Option<f64> {
    if !rule.on_time(&rule.run(sim, &scaled(base, hi), false)) {
        return None;
    }
    // The least factor may lie below the bracket: widen it downwards while its low end is
    // on time.
    for _ in 0..8 {
        if !rule.on_time(&rule.run(sim, &scaled(base, lo), false)) {
            break;
        }
        hi = lo;
        lo *= 0.8;
    }
    while hi - lo > tol * hi {
        let m = 0.5 * (lo + hi);
        if rule.on_time(&rule.run(sim, &scaled(base, m), false)) {
            hi = m;
        } else {
            lo = m;
        }
    }
    Some(hi)
}

/// The factor that puts `base` on time, found again after moving the brake point earlier
/// while the tyres cannot stop the car from it (braking force goes as v²/d).
fn fit(
    sim: &mut Simulator,
    rule: &LapRule,
    base: &mut Strategy,
    stops: &[f64],
    l: f64,
) -> Result<f64, Error> {
    let mut f = 1.0;
    for _ in 0..4 {
        f = least_on_time(sim, rule, base, (0.5, 2.0), 5e-5).ok_or_else(|| {
            DesignError::invalid(
                "drivability",
                format!(
                    "no drivable version of the strategy finishes within the lap's {:.1} s, even with every current twice as strong: allow more levels or a shorter least section",
                    rule.budget_s
                ),
            )
        })?;
        let r = rule.run(sim, &scaled(base, f), false);
        let grip = r.violations.iter().find_map(|v| match *v {
            Violation::Braking {
                braking_n,
                available_n,
                ..
            } if available_n > 0.0 => Some(braking_n / available_n),
            _ => None,
        });
        let Some(ratio) = grip else { break };
        let Some(Section::Brake { start_m }) = base.sections.last_mut() else {
            break;
        };
        let stop = next_stop(*start_m, l, stops);
        let dist = (stop - *start_m) * ratio * 1.05 + 1.0;
        *start_m = (stop - dist).max(0.0).round();
    }
    Ok(f)
}

/// Laps the drivable search may run on one lap plan.
const SEARCH_LAPS: usize = 2000;

/// The drivable search (docs/model.md#a-plan-a-person-can-follow): from the snapped plan
/// `base` on time at factor `f`, moves that keep it drivable — a switch point to the next
/// or the previous landmark (5 m when it is on none), a level 4 % up or down, a section to
/// another level — each put on time again by scaling every current together, kept when
/// the lap uses less energy and breaks no rule, until a whole round finds nothing or
/// [`SEARCH_LAPS`] laps are spent. Returns the plan, its factor and the switch points it
/// moved, in words.
fn refine(
    sim: &mut Simulator,
    rule: &LapRule,
    (mut base, mut f): (Strategy, f64),
    marks: &[(f64, String)],
    stops: &[f64],
    d: &Drivability,
    l: f64,
) -> (Strategy, f64, Vec<String>) {
    let mut said = Vec::new();
    let mut spots: Vec<f64> = marks.iter().map(|m| m.0).collect();
    spots.sort_by(f64::total_cmp);
    spots.dedup_by(|a, b| (*a - *b).abs() < 0.5);
    let energy = |sim: &mut Simulator, s: &Strategy, f: f64| -> Option<f64> {
        let r = rule.run(sim, &scaled(s, f), false);
        (rule.on_time(&r) && rule.breaches(&r).is_empty()).then_some(r.scored_energy_j)
    };
    let Some(mut best) = energy(sim, &base, f) else {
        return (base, f, said);
    };
    // A switch point's move in words: "then 420 m → 400 m, the 400 m board".
    let words = |from: f64, to: f64| -> String {
        match marks.iter().find(|m| (m.0 - to).abs() < 0.5) {
            Some((_, name)) => format!("then {from:.0} m → {to:.0} m, {name}"),
            None => format!("then {from:.0} m → {to:.0} m"),
        }
    };
    let mut spent = 0usize;
    // The next spot after (`up`) or before `x`, or 5 m on when `x` is on none.
    let step = |x: f64, up: bool| -> f64 {
        let on = spots.iter().any(|p| (p - x).abs() < 0.5);
        if !on {
            // Off every landmark: 5 m on, onto a landmark if that brings one within reach.
            return snap(if up { x + 5.0 } else { x - 5.0 }, marks, d.snap_m).0;
        }
        if up {
            spots.iter().copied().find(|p| *p > x + 0.5).unwrap_or(l)
        } else {
            spots
                .iter()
                .rev()
                .copied()
                .find(|p| *p < x - 0.5)
                .unwrap_or(0.0)
        }
    };
    loop {
        let mut improved = false;
        let n = base.sections.len();
        // Each move with its words when it moves a switch point.
        let mut moves: Vec<(Strategy, Option<String>)> = Vec::new();
        let levels: Vec<f64> = {
            let mut v: Vec<f64> = base
                .sections
                .iter()
                .filter_map(|s| match s {
                    Section::Motor { current_a, .. } => Some(*current_a),
                    Section::Brake { .. } => None,
                })
                .collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        };
        for k in 0..n {
            let Section::Motor {
                start_m,
                length_m,
                current_a,
                ..
            } = base.sections[k]
            else {
                continue;
            };
            let end = start_m + length_m;
            let before = match k.checked_sub(1).map(|j| base.sections[j]) {
                Some(Section::Motor {
                    start_m, length_m, ..
                }) => start_m + length_m,
                // A brake section ends at the stop it brakes for.
                Some(Section::Brake { start_m }) => next_stop(start_m, l, stops),
                None => 0.0,
            };
            let after = base.sections.get(k + 1).map_or(l, |s| s.start_m());
            let least = d.min_section_m.max(1.0);
            let mut with = |a: f64, b: f64, i: f64| {
                if a >= before && b <= after && b - a >= least {
                    let mut s = base.clone();
                    s.sections[k] = Section::motor(a, b - a, i);
                    let why = if a != start_m {
                        Some(words(start_m, a))
                    } else if b != end {
                        Some(words(end, b))
                    } else {
                        None
                    };
                    moves.push((s, why));
                }
            };
            let at_line = k == 0 && start_m == 0.0;
            for up in [true, false] {
                if !at_line {
                    with(step(start_m, up), end, current_a);
                }
                if end < l {
                    with(start_m, step(end, up).min(l), current_a);
                }
            }
            for &i in levels.iter().filter(|i| **i != current_a) {
                with(start_m, end, i);
            }
        }
        if levels.len() > 1 {
            for &lv in &levels {
                for g in [1.04, 1.0 / 1.04] {
                    let mut s = base.clone();
                    for sec in &mut s.sections {
                        if let Section::Motor { current_a, .. } = sec {
                            if *current_a == lv {
                                *current_a = lv * g;
                            }
                        }
                    }
                    moves.push((s, None));
                }
            }
        }
        // First improvement: a move kept starts the round again from the plan it made, so
        // the moves after it build on it.
        for (m, why) in moves {
            if spent >= SEARCH_LAPS {
                return (base, f, said);
            }
            // About 15 laps: the ends of the bracket, the bisection and the energy.
            spent += 15;
            let Some(fm) = least_on_time(sim, rule, &m, (0.8 * f, 1.25 * f), 2e-4) else {
                continue;
            };
            if let Some(e) = energy(sim, &m, fm) {
                if e < best * (1.0 - 1e-6) {
                    (base, f, best) = (m, fm, e);
                    said.extend(why);
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            return (base, f, said);
        }
    }
}

/// One lap's plan made drivable: shaped, fitted to its time, searched, its breaches
/// refused in words. Returns the strategy, its factor and the moves in words.
pub(super) fn drivable_lap(
    sim: &mut Simulator,
    rule: &LapRule,
    free: &Strategy,
    d: &Drivability,
    marks: &[(f64, String)],
    stops: &[f64],
) -> Result<(Strategy, f64, Vec<String>), Error> {
    let l = sim.track().length_m;
    let (mut base, mut snapped) = shape(free, marks, d, l);
    let f = fit(sim, rule, &mut base, stops, l)?;
    let (base, f, searched) = refine(sim, rule, (base, f), marks, stops, d, l);
    snapped.extend(searched);
    let strategy = scaled(&base, f);
    let r = rule.run(sim, &strategy, false);
    let why = rule.breaches(&r);
    if !why.is_empty() {
        return Err(DesignError::invalid(
            "drivability",
            format!(
                "the drivable version that meets the time breaks a rule ({}): allow more levels, a shorter least section or a smaller snap distance",
                why.join("; ")
            ),
        ));
    }
    Ok((strategy, f, snapped))
}

#[cfg(test)]
mod tests {
    use super::super::rules::landmarks;
    use super::*;
    use crate::Track;

    /// The drivable search only keeps moves that pay: its plan uses no more energy than
    /// the snapped plan it starts from, on time, and it stays on the landmarks and levels.
    #[test]
    fn the_drivable_search_never_loses_energy_and_keeps_the_plan_drivable() {
        for id in ["seed_urban_concept", "battery_urban_concept"] {
            let design = crate::designs::builtin_design(id).unwrap();
            let track = Track::builtin(&design.track).unwrap();
            let d = Drivability::default();
            let mut sim = Simulator::new(&design, &track).unwrap();
            sim.judge_at_target(true);
            let rule = LapRule {
                start: None,
                budget_s: sim.target_time_s(),
                time_rule: true,
                end_kmh: 0.0,
            };
            let marks = landmarks(&track, &design.event.stops_m);
            let l = track.length_m;
            let (mut base, _) = shape(&design.strategy, &marks, &d, l);
            let f = fit(&mut sim, &rule, &mut base, &design.event.stops_m, l).unwrap();
            let start = rule.run(&mut sim, &scaled(&base, f), false);
            let (found, g, _) = refine(
                &mut sim,
                &rule,
                (base.clone(), f),
                &marks,
                &design.event.stops_m,
                &d,
                l,
            );
            let end = rule.run(&mut sim, &scaled(&found, g), false);
            assert!(rule.on_time(&end) && rule.breaches(&end).is_empty(), "{id}");
            assert!(
                end.scored_energy_j < start.scored_energy_j,
                "{id}: {} J from {} J",
                end.scored_energy_j,
                start.scored_energy_j
            );
            let spots: Vec<f64> = marks.iter().map(|m| m.0).collect();
            let mut levels = Vec::new();
            for s in &found.sections {
                if let Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } = *s
                {
                    assert!(
                        current_end_a.is_none() && length_m >= d.min_section_m,
                        "{id}"
                    );
                    if !levels.contains(&current_a) {
                        levels.push(current_a);
                    }
                    for x in [start_m, start_m + length_m] {
                        let near = spots.iter().map(|p| (p - x).abs()).fold(f64::MAX, f64::min);
                        assert!(near < 0.5 || near > d.snap_m, "{id}: {x} m");
                    }
                }
            }
            assert!(levels.len() <= d.levels, "{id}: {levels:?}");
        }
    }
}
