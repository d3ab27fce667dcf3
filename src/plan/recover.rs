//! Ahead or behind (docs/model.md#ahead-or-behind): what the driver does for the rest of
//! the lap when the car passes a checkpoint some seconds off the plan's time. The part of
//! the lap already driven stays as planned; the rest is re-planned to finish the lap when
//! the plan does — sooner by the seconds lost, or later by the seconds gained — using as
//! little energy as it can: first the rest's currents scaled together to the least factor
//! that is on time, then a pattern search over the rest's switch points and currents (the
//! GA's polish, limited to the sections after the checkpoint), every lap simulated in full.
//! A flying lap also keeps its speed at the lap line, so the next lap does not pay for it.

use super::landmark;
use super::lap_at::LapAt;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::sim::{LapResult, LapStart, Simulator, Violation};
use crate::strategy::{Section, Strategy};
use crate::track::Track;
use serde::Serialize;

/// The offsets a plan's table gives, s behind the plan (negative: ahead): 5 s ahead, 5
/// and 10 s behind.
pub const DEFAULT_OFFSETS_S: [f64; 3] = [-5.0, 5.0, 10.0];

/// Laps each re-plan may simulate in its pattern search.
pub const SEARCH_LAPS: usize = 1000;

/// A checkpoint of the plan and the re-plans from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Checkpoint {
    /// Where, m from the lap line.
    pub position_m: f64,
    /// The landmark there, in words.
    pub landmark: String,
    /// The plan's time there, s from the lap line.
    pub expected_time_s: f64,
    /// The plan's speed there, km/h.
    pub expected_speed_kmh: f64,
    /// The re-plans, one per offset.
    pub cases: Vec<Recovery>,
}

/// The rest of the lap re-planned for a car some seconds off the plan at a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recovery {
    /// Seconds behind the plan at the checkpoint (negative: ahead).
    pub behind_s: f64,
    /// Whether the rest of the lap can finish when the plan does.
    pub possible: bool,
    /// The lap's strategy with the rest re-planned (the plan's own before the checkpoint;
    /// the plan's whole when it is not possible).
    pub strategy: Strategy,
    /// The lap's energy against the plan's, % (scored energy: hydrogen or joulemeter).
    pub energy_change_pct: f64,
    /// When it is not possible: how late the closest lap tried still ends, s (infinite
    /// when none finishes; 0 when what stops it is a rule, not the time).
    pub late_s: f64,
    /// What changes, in words ("push 3.2 A more from the checkpoint").
    pub change: String,
    /// The re-planned rest, a section per line, in words.
    pub details: Vec<String>,
}

/// The plan's lap whose checkpoints are computed: its strategy, its start and its
/// simulated lap (with trace).
pub struct PlannedLap<'a> {
    /// The strategy.
    pub strategy: &'a Strategy,
    /// How the lap starts.
    pub start: LapStart,
    /// Its simulated lap, with the trace.
    pub result: &'a LapResult,
}

/// The default checkpoints of a lap of `length_m`: a quarter, half and three quarters of
/// the way round.
pub fn default_positions(length_m: f64) -> Vec<f64> {
    [0.25, 0.5, 0.75]
        .iter()
        .map(|f| (f * length_m).round())
        .collect()
}

/// The checkpoints at `positions` (m) with a re-plan for each offset in `offsets_s`.
pub fn checkpoints(
    design: &Design,
    track: &Track,
    lap: &PlannedLap,
    positions: &[f64],
    offsets_s: &[f64],
) -> Result<Vec<Checkpoint>, Error> {
    let mut sim = Simulator::new(design, track)?;
    sim.check_strategy(lap.strategy)?;
    let l = track.length_m;
    let last_brake = lap
        .strategy
        .sections
        .iter()
        .filter_map(|s| match s {
            Section::Brake { start_m } => Some(*start_m),
            _ => None,
        })
        .fold(l, f64::min);
    for &p in positions {
        if !(p.is_finite() && p > 0.0 && p < last_brake.min(l)) {
            return Err(DesignError::invalid(
                "checkpoint",
                format!(
                    "{p} m: a checkpoint lies on the lap after the lap line and before the braking for the stop, between 1 and {:.0} m",
                    (last_brake.min(l) - 1.0).max(1.0)
                ),
            ));
        }
    }
    for &o in offsets_s {
        if !(o.is_finite() && o.abs() <= 60.0 && o != 0.0) {
            return Err(DesignError::invalid(
                "seconds ahead or behind",
                format!("{o} s: give seconds from -60 (ahead) to 60 (behind), not 0"),
            ));
        }
    }
    let lap_at = LapAt::of(lap.result)?;
    let corners = track.summary().corners;
    let stops = &design.event.stops_m;
    let mut out = Vec::new();
    for &p in positions {
        let (expected_time_s, expected_speed_kmh) = lap_at.at(p);
        let cases = offsets_s
            .iter()
            .map(|&o| recover(&mut sim, lap, p, o, &corners, stops, l))
            .collect();
        out.push(Checkpoint {
            position_m: p,
            landmark: landmark(p, &corners, stops, l),
            expected_time_s,
            expected_speed_kmh,
            cases,
        });
    }
    Ok(out)
}

/// The plan's strategy split at `c`: the sections already driven (a motor section across
/// `c` cut there) and the rest (that section's remainder first, ramping on from its
/// current at `c`).
fn split(s: &Strategy, c: f64) -> (Vec<Section>, Vec<Section>) {
    let mut sections = s.sections.clone();
    sections.sort_by(|a, b| a.start_m().total_cmp(&b.start_m()));
    let (mut done, mut rest) = (Vec::new(), Vec::new());
    for sec in sections {
        match sec {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } if start_m < c && start_m + length_m > c => {
                let at_c = current_end_a.map_or(current_a, |j| {
                    current_a + (j - current_a) * (c - start_m) / length_m
                });
                done.push(Section::Motor {
                    start_m,
                    length_m: c - start_m,
                    current_a,
                    current_end_a: current_end_a.map(|_| at_c),
                });
                rest.push(Section::Motor {
                    start_m: c,
                    length_m: start_m + length_m - c,
                    current_a: at_c,
                    current_end_a,
                });
            }
            s if s.start_m() < c => done.push(s),
            s => rest.push(s),
        }
    }
    (done, rest)
}

/// The lap as one strategy: the driven part, then the rest.
fn join(done: &[Section], rest: &[Section]) -> Strategy {
    Strategy {
        sections: done.iter().chain(rest).copied().collect(),
    }
}

/// What a re-plan's lap must do: finish (nothing broken but the time, which is judged
/// here) by `target_s` and, flying, keep its speed at the lap line.
struct Goal {
    target_s: f64,
    end_kmh: Option<f64>,
}

impl Goal {
    fn on_time(&self, r: &LapResult) -> bool {
        r.completed
            && r.violations
                .iter()
                .all(|v| matches!(v, Violation::LapTime { .. }))
            && r.lap_time_s <= self.target_s + 1e-9
            && self.end_kmh.is_none_or(|e| r.lap_end_kmh >= e - 0.1)
    }
}

/// The factors tried for the rest's currents, weakest first, before the bisection.
const LADDER: [f64; 12] = [0.2, 0.4, 0.6, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0];

/// The least factor by which the rest's currents make the lap on time: the first of
/// `ladder` (ascending) that is, then `halvings` bisections between it and the one below
/// (a stronger drive is faster). Err: the lap at the strongest factor, not on time.
#[allow(clippy::too_many_arguments)]
fn least_scale(
    sim: &mut Simulator,
    done: &[Section],
    rest: &[Section],
    start: LapStart,
    goal: &Goal,
    ladder: &[f64],
    halvings: usize,
) -> Result<(f64, LapResult), Box<LapResult>> {
    let mut run = |f: f64| sim.simulate_from(&join(done, &Section::scaled(rest, f)), false, start);
    let mut last = None;
    for (k, &f) in ladder.iter().enumerate() {
        let r = run(f);
        if !goal.on_time(&r) {
            last = Some(r);
            continue;
        }
        let (mut lo, mut hi, mut best) = (if k == 0 { f } else { ladder[k - 1] }, f, r);
        if k > 0 {
            for _ in 0..halvings {
                let m = 0.5 * (lo + hi);
                let r = run(m);
                if goal.on_time(&r) {
                    hi = m;
                    best = r;
                } else {
                    lo = m;
                }
            }
        }
        return Ok((hi, best));
    }
    Err(Box::new(last.unwrap_or_else(|| run(1.0))))
}

/// Why a lap is not on time, in words (`to`: where the fastest rest ends its motoring).
fn why_not(r: &LapResult, goal: &Goal, to: &str) -> String {
    let broken: Vec<String> = r
        .violations
        .iter()
        .filter(|v| !matches!(v, Violation::LapTime { .. }))
        .map(|v| v.to_string())
        .collect();
    if !broken.is_empty() {
        format!("driving harder breaks a rule ({})", broken.join("; "))
    } else if !r.completed {
        "the lap does not finish".to_string()
    } else if r.lap_time_s > goal.target_s {
        format!(
            "with the motor at its limit from here to {to} the lap still ends {:.1} s late",
            r.lap_time_s - goal.target_s
        )
    } else {
        "the lap would end slower at the lap line than the plan's, which the next lap would pay for"
            .to_string()
    }
}

#[allow(clippy::too_many_arguments)]
fn recover(
    sim: &mut Simulator,
    lap: &PlannedLap,
    c: f64,
    behind_s: f64,
    corners: &[crate::track::Corner],
    stops: &[f64],
    l: f64,
) -> Recovery {
    let (done, rest) = split(lap.strategy, c);
    let goal = Goal {
        target_s: lap.result.lap_time_s - behind_s,
        end_kmh: sim.flying_laps().then_some(lap.result.lap_end_kmh),
    };
    let planned_j = lap.result.scored_energy_j;
    let i_max = sim.motor().i_peak;
    let energy_pct = |r: &LapResult| 100.0 * (r.scored_energy_j - planned_j) / planned_j;
    let place = |p: f64| landmark(p, corners, stops, l);
    // Scale first: the rest's shape kept, its currents together.
    let (mut best_rest, mut best) =
        match least_scale(sim, &done, &rest, lap.start, &goal, &LADDER, 24) {
            Ok((f, r)) => (Section::scaled(&rest, f), r),
            Err(scaled_lap) => {
                // Not by scaling: the motor on at its limit from the checkpoint to the
                // brake point is the fastest the rest can be.
                let brake = rest
                    .iter()
                    .find(|s| matches!(s, Section::Brake { .. }))
                    .copied();
                let end = brake.map_or(l, |b| b.start_m());
                let mut fast = vec![Section::motor(c, end - c, i_max)];
                fast.extend(brake);
                let r = sim.simulate_from(&join(&done, &fast), false, lap.start);
                if !goal.on_time(&r) {
                    // Say why with the lap that came closest: the fastest if it only ends
                    // late, else the strongest scaling.
                    let shown = if r.completed
                        && r.violations
                            .iter()
                            .all(|v| matches!(v, Violation::LapTime { .. }))
                    {
                        r
                    } else {
                        *scaled_lap
                    };
                    let late = if shown.completed {
                        (shown.lap_time_s - goal.target_s).max(0.0)
                    } else {
                        f64::INFINITY
                    };
                    return Recovery {
                        behind_s,
                        possible: false,
                        strategy: lap.strategy.clone(),
                        energy_change_pct: 0.0,
                        late_s: late,
                        change: format!(
                            "cannot be made up in this lap: {}",
                            why_not(
                                &shown,
                                &goal,
                                if brake.is_some() {
                                    "the brake point"
                                } else {
                                    "the lap line"
                                }
                            )
                        ),
                        details: Vec::new(),
                    };
                }
                (fast, r)
            }
        };
    // Then the pattern search over the rest's switch points and currents.
    let mut steps = [16.0, 2.0];
    let mut laps = 0;
    while laps < SEARCH_LAPS && steps[0] >= 1.0 {
        let mut improved = false;
        'genes: for k in 0..best_rest.len() {
            for gene in 0..4 {
                for sign in [1.0, -1.0] {
                    if laps >= SEARCH_LAPS {
                        break 'genes;
                    }
                    let Some(cand) = moved(&best_rest, k, gene, sign, steps, c, l, i_max) else {
                        continue;
                    };
                    laps += 1;
                    let r = sim.simulate_from(&join(&done, &cand), false, lap.start);
                    let (cand, r) = if goal.on_time(&r) {
                        (cand, r)
                    } else if r.completed && r.lap_time_s > goal.target_s {
                        // Only late: the least push (up to 10 %) that brings it on time.
                        laps += 6;
                        match least_scale(sim, &done, &cand, lap.start, &goal, &[1.0, 1.1], 5) {
                            Ok((f, r)) => (Section::scaled(&cand, f), r),
                            Err(_) => continue,
                        }
                    } else {
                        continue;
                    };
                    if r.scored_energy_j < best.scored_energy_j {
                        best_rest = cand;
                        best = r;
                        improved = true;
                    }
                }
            }
        }
        if !improved {
            steps = [steps[0] / 2.0, steps[1] / 2.0];
        }
    }
    let energy_change_pct = energy_pct(&best);
    let (change, details) = words(&rest, &best_rest, energy_change_pct, &place);
    Recovery {
        behind_s,
        possible: true,
        strategy: join(&done, &best_rest),
        energy_change_pct,
        late_s: 0.0,
        change,
        details,
    }
}

/// The rest with one gene of section `k` moved by a step: 0 its start, 1 its end, 2 its
/// current, 3 its end current (a ramp's); a brake's start only. None when the move leaves
/// the rest out of order, outside `[c, l]` or without a current.
#[allow(clippy::too_many_arguments)]
fn moved(
    rest: &[Section],
    k: usize,
    gene: usize,
    sign: f64,
    [dx, di]: [f64; 2],
    c: f64,
    l: f64,
    i_max: f64,
) -> Option<Vec<Section>> {
    let mut out = rest.to_vec();
    let lo = if k == 0 { c } else { end_of(&out[k - 1]) };
    let hi = out.get(k + 1).map_or(l, |s| s.start_m());
    match &mut out[k] {
        Section::Motor {
            start_m,
            length_m,
            current_a,
            current_end_a,
        } => {
            let (mut a, mut b) = (*start_m, *start_m + *length_m);
            match gene {
                0 => a += sign * dx,
                1 => b += sign * dx,
                2 => *current_a += sign * di,
                _ => *current_end_a = Some(current_end_a.as_ref()? + sign * di),
            }
            let (a, b) = (a.round(), b.round());
            if a < lo || b > hi || b - a < 1.0 {
                return None;
            }
            if *current_a <= 0.0 || *current_a > i_max {
                return None;
            }
            if current_end_a.is_some_and(|j| j <= 0.0 || j > i_max) {
                return None;
            }
            *start_m = a;
            *length_m = b - a;
        }
        Section::Brake { start_m } => {
            if gene != 0 {
                return None;
            }
            let a = (*start_m + sign * dx).round();
            if a < lo || a >= hi.min(l) {
                return None;
            }
            *start_m = a;
        }
    }
    Some(out)
}

fn end_of(s: &Section) -> f64 {
    match *s {
        Section::Motor {
            start_m, length_m, ..
        } => start_m + length_m,
        Section::Brake { start_m } => start_m,
    }
}

/// The rest's motoring: current × metres (A·m) and metres.
fn drive(rest: &[Section]) -> (f64, f64) {
    rest.iter().fold((0.0, 0.0), |(q, m), s| match *s {
        Section::Motor {
            length_m,
            current_a,
            current_end_a,
            ..
        } => (
            q + length_m * 0.5 * (current_a + current_end_a.unwrap_or(current_a)),
            m + length_m,
        ),
        _ => (q, m),
    })
}

/// The change from the plan's rest to the re-planned one, in words: a headline (push when
/// it costs energy, ease off when it saves some; the metres of motor and the mean current
/// against the plan's) and a line per section.
fn words(
    plan: &[Section],
    new: &[Section],
    energy_change_pct: f64,
    place: &dyn Fn(f64) -> String,
) -> (String, Vec<String>) {
    let ((q0, m0), (q1, m1)) = (drive(plan), drive(new));
    let (i0, i1) = (q0 / m0.max(1.0), q1 / m1.max(1.0));
    let (dm, di) = (m1 - m0, i1 - i0);
    let mut parts = Vec::new();
    if dm.abs() >= 5.0 {
        parts.push(format!(
            "the motor on {:.0} m {}",
            dm.abs(),
            if dm > 0.0 { "longer" } else { "less" }
        ));
    }
    if di.abs() >= 0.05 {
        parts.push(format!(
            "at {:.1} A {} on average",
            di.abs(),
            if di > 0.0 { "more" } else { "less" }
        ));
    }
    // Harder or easier by what it costs.
    let head = if parts.is_empty() && energy_change_pct.abs() < 0.1 {
        "keep to the plan".to_string()
    } else if parts.is_empty() {
        format!(
            "{} slightly from here, as the sections below say",
            if energy_change_pct >= 0.0 {
                "push"
            } else {
                "ease off"
            }
        )
    } else if energy_change_pct >= 0.0 {
        format!("push from here: {}", parts.join(", "))
    } else {
        format!("ease off from here: {}", parts.join(", "))
    };
    let mut details = Vec::new();
    for s in new {
        match *s {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } => {
                let cur = match current_end_a {
                    Some(j) => format!("{current_a:.1} A ramping to {j:.1} A"),
                    None => format!("{current_a:.1} A"),
                };
                details.push(format!(
                    "motor on at {start_m:.0} m ({}) at {cur}, to {:.0} m",
                    place(start_m),
                    start_m + length_m
                ));
            }
            Section::Brake { start_m } => {
                details.push(format!("brake at {start_m:.0} m ({})", place(start_m)))
            }
        }
    }
    (head, details)
}
