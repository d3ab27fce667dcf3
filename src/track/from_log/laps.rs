//! The laps of a logged path: runs of the log's own lap numbers when it has them, else the
//! laps between crossings of a start/finish gate (a line across the path where the car
//! first moves, crossed again in the same direction after a lap), and the choice of one.
//! Each lap is its points from one crossing (or the first sample of its lap number) to
//! the next, both ends included, so the lap closes on itself.

use serde::Serialize;

/// A lap found in the log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapFound {
    /// Its number: the log's own lap number, or 1, 2, … for laps between gate crossings.
    pub lap: i64,
    /// Samples in it.
    pub samples: usize,
    /// Length of its path through the samples, m.
    pub length_m: f64,
    /// How far its end is from its start, m (a whole lap comes back).
    pub closure_m: f64,
    /// The longest step between two of its samples, m (a dropout leaves a long one).
    pub longest_step_m: f64,
    /// Whether it is a whole lap: it closes within [`CLOSE_M`] or 3 % of its length and is
    /// at least half as long as the longest lap.
    pub complete: bool,
}

/// How close a whole lap's end comes to its start, m (or 3 % of its length if more).
pub const CLOSE_M: f64 = 25.0;

/// The shortest lap between two gate crossings, m: a GPS wobble across the gate is none.
pub const MIN_LAP_M: f64 = 100.0;

/// One lap: the indices of its points (into the path) and how its ends are placed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LapSpan {
    /// Its number.
    pub lap: i64,
    /// First and last point index (inclusive).
    pub first: usize,
    /// Last point index (inclusive).
    pub last: usize,
    /// Where it starts and ends when that is between two points (a gate crossing):
    /// (start point, end point) in the plan, m.
    pub ends: Option<([f64; 2], [f64; 2])>,
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Laps from the log's lap numbers: runs of one number, each ending at the next run's
/// first point (so it closes). `None` when fewer than 90 % of the points have a number or
/// there is only one number.
pub(crate) fn by_numbers(laps: &[Option<i64>]) -> Option<Vec<LapSpan>> {
    let with = laps.iter().filter(|l| l.is_some()).count();
    if laps.is_empty() || (with as f64) < 0.9 * laps.len() as f64 {
        return None;
    }
    let mut spans: Vec<LapSpan> = Vec::new();
    let mut current: Option<i64> = None;
    for (i, l) in laps.iter().enumerate() {
        let Some(l) = *l else { continue };
        if current != Some(l) {
            if let Some(s) = spans.last_mut() {
                s.last = i;
            }
            spans.push(LapSpan {
                lap: l,
                first: i,
                last: i,
                ends: None,
            });
            current = Some(l);
        } else if let Some(s) = spans.last_mut() {
            s.last = i;
        }
    }
    (spans.len() > 1).then_some(spans)
}

/// The point of the path nearest `r` over its segments `from..to` (indices of their
/// first points): (segment, the point).
fn nearest_on(p: &[[f64; 2]], from: usize, to: usize, r: [f64; 2]) -> (usize, [f64; 2]) {
    let mut best = (from, p[from], f64::INFINITY);
    for j in from..to.min(p.len() - 1) {
        let (a, b) = (p[j], p[j + 1]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((r[0] - a[0]) * d[0] + (r[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        let e = dist(q, r);
        if e < best.2 {
            best = (j, q, e);
        }
    }
    (best.0, best.1)
}

/// Laps between passes of the start/finish: the place the car starts from (the mean of
/// the samples before it first moves, `moving_from`, when it starts at rest; else its
/// first moving sample), with a gate across the path there (a line square to the
/// direction from it to the path 20 m on, `half_width_m` to each side). Each time the
/// path crosses the gate again in the same direction, at least [`MIN_LAP_M`] further on,
/// a lap ends at the point of the path nearest the start (so its two ends differ only by
/// how far to the side the car passed); the part after the last pass is a partial lap. A
/// path that never crosses again is one lap (whole if it comes back).
pub(crate) fn by_gate(p: &[[f64; 2]], moving_from: usize, half_width_m: f64) -> Vec<LapSpan> {
    let n = p.len();
    let r = moving_from.min(n.saturating_sub(1));
    let (first, start) = if (1..=50).contains(&r) {
        let k = r as f64;
        let sum = p[..r]
            .iter()
            .fold([0.0, 0.0], |a, q| [a[0] + q[0], a[1] + q[1]]);
        (0, [sum[0] / k, sum[1] / k])
    } else {
        (r, p[r])
    };
    let Some(dir) = p[r..].iter().find(|q| dist(**q, start) >= 20.0).map(|q| {
        let d = [q[0] - start[0], q[1] - start[1]];
        let l = d[0].hypot(d[1]);
        [d[0] / l, d[1] / l]
    }) else {
        return Vec::new();
    };
    let along = |q: [f64; 2]| (q[0] - start[0]) * dir[0] + (q[1] - start[1]) * dir[1];
    let across = |q: [f64; 2]| -(q[0] - start[0]) * dir[1] + (q[1] - start[1]) * dir[0];
    let mut spans = Vec::new();
    let mut from = (first, start);
    let mut travelled = 0.0;
    let mut lap = 1;
    let mut k = r;
    while k + 1 < n {
        travelled += dist(p[k], p[k + 1]);
        let (a0, a1) = (along(p[k]), along(p[k + 1]));
        if travelled >= MIN_LAP_M && a0 < 0.0 && a1 >= 0.0 {
            let t = a0 / (a0 - a1);
            let x = [
                p[k][0] + t * (p[k + 1][0] - p[k][0]),
                p[k][1] + t * (p[k + 1][1] - p[k][1]),
            ];
            if across(x).abs() <= half_width_m {
                // The end: the path's nearest point to the start, about this pass.
                let (j, y) = nearest_on(p, k.saturating_sub(20).max(from.0), k + 20, start);
                spans.push(LapSpan {
                    lap,
                    first: from.0,
                    last: j,
                    ends: Some((from.1, y)),
                });
                lap += 1;
                from = (j + 1, y);
                travelled = 0.0;
                k = (j + 1).max(k + 1);
                continue;
            }
        }
        k += 1;
    }
    if spans.is_empty() {
        spans.push(LapSpan {
            lap: 1,
            first,
            last: n - 1,
            ends: Some((start, p[n - 1])),
        });
    } else if from.0 < n - 1 {
        spans.push(LapSpan {
            lap,
            first: from.0,
            last: n - 1,
            ends: Some((from.1, p[n - 1])),
        });
    }
    spans
}

/// The points of a lap, its ends included.
pub(crate) fn lap_points(p: &[[f64; 2]], s: &LapSpan) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(s.last - s.first + 3);
    if let Some((a, _)) = s.ends {
        if dist(a, p[s.first]) > 1e-9 {
            out.push(a);
        }
    }
    out.extend_from_slice(&p[s.first..=s.last]);
    if let Some((_, b)) = s.ends {
        if dist(b, p[s.last]) > 1e-9 {
            out.push(b);
        }
    }
    out
}

/// What each lap is like, for the choice and the report.
pub(crate) fn describe(p: &[[f64; 2]], spans: &[LapSpan]) -> Vec<LapFound> {
    let mut found: Vec<LapFound> = spans
        .iter()
        .map(|s| {
            let q = lap_points(p, s);
            let steps: Vec<f64> = q.windows(2).map(|w| dist(w[0], w[1])).collect();
            let length_m: f64 = steps.iter().sum();
            let closure_m = dist(q[0], q[q.len() - 1]);
            LapFound {
                lap: s.lap,
                samples: s.last + 1 - s.first,
                length_m,
                closure_m,
                longest_step_m: steps.iter().copied().fold(0.0, f64::max),
                complete: closure_m <= CLOSE_M.max(0.03 * length_m),
            }
        })
        .collect();
    let longest = found.iter().map(|l| l.length_m).fold(0.0, f64::max);
    for l in &mut found {
        l.complete &= l.length_m >= 0.5 * longest && l.length_m >= MIN_LAP_M;
    }
    found
}

/// The lap to use: `wanted` when given (it must be there and whole), else the whole lap
/// with the shortest longest step (the most evenly covered), then the most samples.
pub(crate) fn choose(found: &[LapFound], wanted: Option<i64>) -> Result<usize, String> {
    let list = || {
        found
            .iter()
            .map(|l| {
                format!(
                    "{} ({:.0} m, {})",
                    l.lap,
                    l.length_m,
                    if l.complete { "whole" } else { "partial" }
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(w) = wanted {
        let Some(i) = found.iter().position(|l| l.lap == w) else {
            return Err(format!(
                "there is no lap {w} in the log; its laps: {}",
                list()
            ));
        };
        if !found[i].complete {
            return Err(format!(
                "lap {w} is not a whole lap (it ends {:.0} m from its start, over {:.0} m); its laps: {}",
                found[i].closure_m,
                found[i].length_m,
                list()
            ));
        }
        return Ok(i);
    }
    found
        .iter()
        .enumerate()
        .filter(|(_, l)| l.complete)
        .min_by(|(_, a), (_, b)| {
            a.longest_step_m
                .total_cmp(&b.longest_step_m)
                .then(b.samples.cmp(&a.samples))
        })
        .map(|(i, _)| i)
        .ok_or_else(|| {
            format!(
                "no whole lap in the log: a lap must come back within {CLOSE_M} m (or 3 % of its length) of where it starts; its laps: {}",
                list()
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(laps: f64, per_lap: usize, r: f64) -> Vec<[f64; 2]> {
        let n = (laps * per_lap as f64) as usize;
        (0..=n)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / per_lap as f64;
                [r * a.sin(), r - r * a.cos()]
            })
            .collect()
    }

    #[test]
    fn a_gate_finds_two_and_a_half_laps() {
        let p = circle(2.5, 200, 50.0);
        let spans = by_gate(&p, 0, 20.0);
        let found = describe(&p, &spans);
        assert_eq!(found.len(), 3, "{found:?}");
        assert!(
            found[0].complete && found[1].complete && !found[2].complete,
            "{found:?}"
        );
        assert!((found[0].length_m - 2.0 * std::f64::consts::PI * 50.0).abs() < 1.0);
        assert!(found[0].closure_m < 1e-6, "{found:?}");
        assert_eq!(choose(&found, None), Ok(0));
        assert!(choose(&found, Some(3))
            .unwrap_err()
            .contains("not a whole lap"));
        assert!(choose(&found, Some(7)).unwrap_err().contains("no lap 7"));
    }

    #[test]
    fn lap_numbers_make_runs_that_end_at_the_next_lap() {
        let laps = [Some(0), Some(0), Some(1), Some(1), Some(1), Some(2)];
        let s = by_numbers(&laps).unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!((s[1].first, s[1].last), (2, 5));
        assert!(by_numbers(&[Some(1), None, None]).is_none());
    }
}
