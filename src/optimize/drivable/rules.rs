//! The rules of a plan a person can follow (docs/model.md#a-plan-a-person-can-follow): what
//! a driver can follow (`Drivability`, its settings refused in words), the landmarks a
//! driver sees, and a strategy's shape made to follow them — switch points snapped, short
//! sections left out, ramps made constant, the currents on a few levels.

use crate::error::{DesignError, Error};
use crate::strategy::{Section, Strategy};
use crate::Track;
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

/// Landmarks a driver sees, by position on the lap, m, with their names.
pub(super) fn landmarks(track: &Track, stops: &[f64]) -> Vec<(f64, String)> {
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
pub(super) fn snap(x: f64, marks: &[(f64, String)], snap_m: f64) -> (f64, Option<&str>) {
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

/// `free`'s shape made drivable under `d`: switch points snapped, sections shorter than the
/// least left out, ramps made constant at their mean, the currents put on `d.levels`
/// levels (not yet scaled to the time), with every move in words.
pub(super) fn shape(
    free: &Strategy,
    marks: &[(f64, String)],
    d: &Drivability,
    l: f64,
) -> (Strategy, Vec<String>) {
    let mut snapped = Vec::new();
    // A switch point on its landmark (unless `keep`), with the move in words.
    let moved = |x: f64, keep: bool| -> (f64, Option<String>) {
        if keep {
            return (x, None);
        }
        match snap(x, marks, d.snap_m) {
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
            // strategy's (moved earlier by `fit` if the tyres cannot stop the car from it).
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
    (Strategy { sections }, snapped)
}

/// Refuse settings a driver cannot use, in words.
pub(super) fn check(d: &Drivability) -> Result<(), Error> {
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
    Ok(())
}
