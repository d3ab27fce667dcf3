//! A plan a person can follow (docs/model.md#a-plan-a-person-can-follow): the optimiser's
//! strategy made drivable — every switch point on a landmark the driver can see (the lap
//! line, a stop, a corner's entry, apex or exit, a 100 m board) when one is within reach,
//! constant currents on a few levels, no section shorter than the driver can hold — with
//! its currents scaled together to meet the time again, and what that costs against the
//! free optimum.

use crate::error::{DesignError, Error};
use crate::sim::{LapResult, Simulator};
use crate::strategy::{Section, Strategy};
use crate::{Design, Track};
use serde::{Deserialize, Serialize};

/// What a driver can follow.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Drivability {
    /// At most this many different currents over the lap (each section constant).
    pub levels: usize,
    /// A switch point moves to a landmark within this many metres (0: where it is).
    pub snap_m: f64,
    /// No motoring section shorter than this, m (shorter ones are left out).
    pub min_section_m: f64,
}

impl Default for Drivability {
    fn default() -> Self {
        Drivability {
            levels: 2,
            snap_m: 25.0,
            min_section_m: 30.0,
        }
    }
}

/// The drivable version of a strategy and what it costs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrivablePlan {
    /// The drivable strategy.
    pub strategy: Strategy,
    /// Its lap (judged at the lap-time limit).
    pub result: LapResult,
    /// The factor every current was scaled by to meet the target again.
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

/// Landmarks a driver sees, by position on the lap, m, with their names.
fn landmarks(track: &Track, stops: &[f64]) -> Vec<(f64, String)> {
    let l = track.length_m;
    let mut out = vec![
        (0.0, "the lap line".to_string()),
        (l, "the lap line".to_string()),
    ];
    out.extend(
        stops
            .iter()
            .filter(|s| **s > 0.0 && **s < l)
            .map(|s| (*s, "the stop".to_string())),
    );
    for (k, c) in track.summary().corners.iter().enumerate() {
        out.push((c.start_m, format!("the entry of corner {}", k + 1)));
        out.push((c.apex_m, format!("the apex of corner {}", k + 1)));
        out.push((c.end_m, format!("the exit of corner {}", k + 1)));
    }
    let mut b = 100.0;
    while b < l {
        out.push((b, format!("the {b:.0} m board")));
        b += 100.0;
    }
    out
}

/// `x` on the nearest landmark within `snap_m`, with the landmark's name.
fn snap(x: f64, marks: &[(f64, String)], snap_m: f64) -> (f64, Option<&str>) {
    marks
        .iter()
        .filter(|(p, _)| (p - x).abs() <= snap_m)
        .min_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs()))
        .map_or((x, None), |(p, n)| (*p, Some(n.as_str())))
}

/// The `k` levels (at most) that best represent `currents` weighted by `weights` (least
/// weighted squared error, over contiguous groups of the sorted currents), and each
/// current's level.
fn levels_of(currents: &[f64], weights: &[f64], k: usize) -> Vec<f64> {
    let n = currents.len();
    if n == 0 {
        return Vec::new();
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| currents[a].total_cmp(&currents[b]));
    let k = k.clamp(1, n);
    // cost[i][j]: the weighted error of sorted i..j as one group, and its mean.
    let group = |i: usize, j: usize| {
        let w: f64 = order[i..j].iter().map(|&o| weights[o]).sum();
        let m = order[i..j]
            .iter()
            .map(|&o| weights[o] * currents[o])
            .sum::<f64>()
            / w.max(1e-12);
        let e = order[i..j]
            .iter()
            .map(|&o| weights[o] * (currents[o] - m).powi(2))
            .sum::<f64>();
        (e, m)
    };
    // best[g][j]: least error of the first j sorted currents in g groups, and the cut.
    let mut best = vec![vec![(f64::INFINITY, 0usize); n + 1]; k + 1];
    best[0][0] = (0.0, 0);
    for g in 1..=k {
        for j in g..=n {
            for i in g - 1..j {
                let e = best[g - 1][i].0 + group(i, j).0;
                if e < best[g][j].0 {
                    best[g][j] = (e, i);
                }
            }
        }
    }
    let mut level = vec![0.0; n];
    let (mut j, mut g) = (n, k);
    while g > 0 && j > 0 {
        let i = best[g][j].1;
        let m = group(i, j).1;
        for &o in &order[i..j] {
            level[o] = m;
        }
        j = i;
        g -= 1;
    }
    level
}

/// The drivable version of `free` (a strategy of `design` on `track`) under `d`: switch
/// points snapped, sections shorter than the least left out, ramps made constant at their
/// mean, the currents put on `d.levels` levels, then all scaled together by the least
/// factor (0.7–1.6) whose lap meets the design's target (its limit less its margin).
pub fn make_drivable(
    design: &Design,
    track: &Track,
    free: &Strategy,
    d: &Drivability,
) -> Result<DrivablePlan, Error> {
    if d.levels == 0 || d.levels > 10 {
        return Err(DesignError::invalid(
            "the number of current levels",
            format!("{}: give a whole number from 1 to 10", d.levels),
        ));
    }
    for (what, v) in [
        ("the snap distance", d.snap_m),
        ("the shortest section", d.min_section_m),
    ] {
        if !(v.is_finite() && (0.0..=500.0).contains(&v)) {
            return Err(DesignError::invalid(
                what,
                format!("{v} m: give a distance from 0 to 500 m"),
            ));
        }
    }
    let mut sim = Simulator::new(design, track)?;
    sim.check_strategy(free)?;
    sim.judge_at_target(true);
    let free_lap = sim.simulate(free, false);
    let marks = landmarks(track, &design.event.stops_m);
    let l = track.length_m;
    let mut snapped = Vec::new();
    // A switch point on its landmark (unless `keep`), with the move in words.
    let moved = |x: f64, keep: bool| -> (f64, Option<String>) {
        if keep {
            return (x, None);
        }
        match snap(x, &marks, d.snap_m) {
            (p, Some(name)) if (p - x).abs() >= 0.5 => {
                (p, Some(format!("{x:.0} m → {p:.0} m, {name}")))
            }
            (p, Some(_)) => (p, None),
            (p, None) => (p.round(), None),
        }
    };
    let mut sections = Vec::new();
    let (mut currents, mut weights) = (Vec::new(), Vec::new());
    let mut prev_end = 0.0f64;
    for (k, s) in free.sections.iter().enumerate() {
        match *s {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } => {
                let at_line = k == 0 && start_m == 0.0;
                let (a, why_a) = moved(start_m, at_line);
                let (b, why_b) = moved(start_m + length_m, start_m + length_m >= l);
                let (a, b) = (a.max(prev_end), b.min(l));
                if b - a < d.min_section_m.max(1.0) {
                    continue;
                }
                for why in why_a.into_iter().chain(why_b) {
                    if snapped.last() != Some(&why) {
                        snapped.push(why);
                    }
                }
                let i = 0.5 * (current_a + current_end_a.unwrap_or(current_a));
                currents.push(i);
                weights.push(b - a);
                sections.push(Section::motor(a, b - a, i));
                prev_end = b;
            }
            // The driver brakes for the stop by sight: the brake point stays the free
            // strategy's (moved earlier below if the tyres cannot stop the car from it).
            Section::Brake { start_m } => {
                let b = start_m.max(prev_end).min(l - 1.0);
                sections.push(Section::Brake { start_m: b });
                prev_end = b;
            }
        }
    }
    let level = levels_of(&currents, &weights, d.levels);
    let mut k = 0;
    for s in &mut sections {
        if let Section::Motor { current_a, .. } = s {
            *current_a = level[k];
            k += 1;
        }
    }
    let mut base = Strategy { sections };
    let scaled = |base: &Strategy, f: f64| Strategy {
        sections: Section::scaled(&base.sections, f),
    };
    // The least factor whose lap finishes within the target: bisection between a late and
    // an in-time end (a stronger drive is faster); then, if the tyres cannot stop the car
    // from the brake point, the brake starts earlier (braking force goes as v²/d) and the
    // factor is found again.
    let on_time = |sim: &mut Simulator, s: &Strategy| {
        let r = sim.simulate(s, false);
        r.completed && r.lap_time_s <= sim.target_time_s()
    };
    let mut f = 1.0;
    for _ in 0..4 {
        let (mut lo, mut hi) = (0.5, 2.0);
        if !on_time(&mut sim, &scaled(&base, hi)) {
            return Err(DesignError::invalid(
                "drivability",
                format!(
                    "no drivable version of the strategy finishes within the lap's target of {:.1} s, even with every current twice as strong: allow more levels or a shorter least section",
                    sim.target_time_s()
                ),
            ));
        }
        for _ in 0..30 {
            if hi - lo < 1e-4 {
                break;
            }
            let m = 0.5 * (lo + hi);
            if on_time(&mut sim, &scaled(&base, m)) {
                hi = m;
            } else {
                lo = m;
            }
        }
        f = hi;
        let r = sim.simulate(&scaled(&base, f), false);
        let grip = r.violations.iter().find_map(|v| match *v {
            crate::sim::Violation::Braking {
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
        let stop = design
            .event
            .stops_m
            .iter()
            .copied()
            .filter(|x| *x > *start_m)
            .fold(l, f64::min);
        let dist = (stop - *start_m) * ratio * 1.05 + 1.0;
        *start_m = (stop - dist).max(0.0).round();
    }
    let r = sim.simulate(&scaled(&base, f), false);
    if !r.feasible {
        let why: Vec<String> = r.violations.iter().map(|v| v.to_string()).collect();
        return Err(DesignError::invalid(
            "drivability",
            format!(
                "the drivable version that meets the time breaks a rule ({}): allow more levels, a shorter least section or a smaller snap distance",
                why.join("; ")
            ),
        ));
    }
    let hi = f;
    let strategy = scaled(&base, hi);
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
