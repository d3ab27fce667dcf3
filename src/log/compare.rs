//! A logged lap against the simulated one: the overall difference of speed and the
//! stretch where they differ most (the page's comparison and `mileage simulate --log`).

use serde::Serialize;

/// Window over which the simulated and logged speeds are compared to find where they
/// differ most, m.
pub const DIFFERENCE_WINDOW_M: f64 = 50.0;

/// A logged speed at the line above this, km/h, against a simulated lap from rest, is a
/// flying start (the log passes the line at speed).
pub const FLYING_START_KMH: f64 = 5.0;

/// How a logged lap compares with the simulated one on the simulated lap's nodes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedDifference {
    /// The logged lap compared (0: the lap the log starts in; shown counting from 1).
    pub lap: usize,
    /// Nodes where both speeds are known.
    pub covered: usize,
    /// Nodes of the simulated lap.
    pub nodes: usize,
    /// Root-mean-square of logged − simulated speed over the covered nodes, km/h.
    pub rms_kmh: f64,
    /// Mean of logged − simulated speed over the covered nodes, km/h (positive: the car
    /// was faster than the model).
    pub mean_kmh: f64,
    /// The logged speed at the line (the first covered node within 10 m of it), km/h.
    pub logged_start_kmh: Option<f64>,
    /// Whether the log passes the line at speed ([`FLYING_START_KMH`]) while the
    /// simulated lap starts from rest: the two then differ by design until the simulated
    /// car has caught up, and the stretch where they differ most is looked for after it.
    pub flying_start: bool,
    /// Where the simulated lap first reaches the logged speed after a flying start, m
    /// (0 without one).
    pub start_up_end_m: f64,
    /// The logged speed at the end of the lap (the last covered node within 10 m of it),
    /// km/h.
    pub logged_end_kmh: Option<f64>,
    /// Whether the log passes the line at speed at the end too while the simulated lap
    /// stops there: the two differ by design over the simulated lap's final braking, and
    /// the stretch where they differ most is looked for before it.
    pub flying_finish: bool,
    /// Where the simulated lap's final braking falls below the logged speed for good after
    /// a flying finish, m (the lap's end without one).
    pub braking_start_m: f64,
    /// The stretch of [`DIFFERENCE_WINDOW_M`] where the mean |logged − simulated| is
    /// largest (after the start-up of a flying start): its start, m.
    pub worst_start_m: f64,
    /// Its end, m.
    pub worst_end_m: f64,
    /// Its first node.
    pub worst_start_node: usize,
    /// Its last node.
    pub worst_end_node: usize,
    /// Mean logged − simulated over that stretch, km/h.
    pub worst_mean_kmh: f64,
    /// The stretch in words for the map (`logged +3.2 km/h over 410–460 m`).
    pub label: String,
}

/// Compare a logged speed with a simulated one on the same positions (NaN where the log
/// has no value): the overall RMS and mean difference, and the window of
/// [`DIFFERENCE_WINDOW_M`] where the mean |difference| is largest (a window counts only
/// when at least 80 % of its nodes are covered). After a flying start (the log passes
/// the line at speed, the simulated lap starts from rest) that window is looked for past
/// where the simulated car first reaches the logged speed. `None` when nothing is
/// covered.
pub fn speed_difference(
    lap: usize,
    positions_m: &[f64],
    simulated_kmh: &[f64],
    logged_kmh: &[f64],
) -> Option<SpeedDifference> {
    let n = positions_m
        .len()
        .min(simulated_kmh.len())
        .min(logged_kmh.len());
    let d: Vec<f64> = (0..n).map(|i| logged_kmh[i] - simulated_kmh[i]).collect();
    let nodes = n;
    let ok = |v: &f64| v.is_finite();
    let covered = d.iter().filter(|v| ok(v)).count();
    if covered == 0 {
        return None;
    }
    let sum: f64 = d.iter().filter(|v| ok(v)).sum();
    let ss: f64 = d.iter().filter(|v| ok(v)).map(|v| v * v).sum();
    // The start: the logged speed at the line, and whether the simulated car is at rest.
    let first = (0..n)
        .take_while(|&i| positions_m[i] - positions_m[0] <= 10.0)
        .find(|&i| d[i].is_finite());
    let logged_start_kmh = first.map(|i| logged_kmh[i]);
    let flying_start =
        first.is_some_and(|i| logged_kmh[i] > FLYING_START_KMH && simulated_kmh[0].abs() < 1.0);
    // The end: the logged speed there, and whether the simulated car stops at the line.
    let last = (0..n)
        .rev()
        .take_while(|&i| positions_m[n - 1] - positions_m[i] <= 10.0)
        .find(|&i| d[i].is_finite());
    let logged_end_kmh = last.map(|i| logged_kmh[i]);
    let flying_finish =
        last.is_some_and(|i| logged_kmh[i] > FLYING_START_KMH && simulated_kmh[n - 1].abs() < 1.0);
    // After a flying start: from where the simulated speed first reaches the logged one;
    // before a flying finish: up to where it last is at or above it.
    let from = if flying_start {
        (0..n)
            .find(|&i| d[i].is_finite() && d[i] <= 0.0)
            .unwrap_or(0)
    } else {
        0
    };
    let to = if flying_finish {
        (from..n)
            .rev()
            .find(|&i| d[i].is_finite() && d[i] <= 0.0)
            .map_or(n, |i| i + 1)
    } else {
        n
    };
    let (positions_m, n) = (&positions_m[..to.max(from + 1)], to.max(from + 1));
    // Sliding window [a, b] over positions: prefix sums of |d|, d and coverage.
    let mut abs_prefix = vec![0.0; n + 1];
    let mut d_prefix = vec![0.0; n + 1];
    let mut count_prefix = vec![0usize; n + 1];
    for i in 0..n {
        let (a, v, c) = if d[i].is_finite() {
            (d[i].abs(), d[i], 1)
        } else {
            (0.0, 0.0, 0)
        };
        abs_prefix[i + 1] = abs_prefix[i] + a;
        d_prefix[i + 1] = d_prefix[i] + v;
        count_prefix[i + 1] = count_prefix[i] + c;
    }
    let mut best: Option<(f64, usize, usize)> = None;
    let mut b = from;
    // Only whole windows (the last ones would be cut short by the end of the lap), unless
    // the lap is shorter than one.
    let full = positions_m[n - 1] - positions_m[from] >= DIFFERENCE_WINDOW_M;
    for a in from..n {
        if full && positions_m[a] + DIFFERENCE_WINDOW_M > positions_m[n - 1] {
            break;
        }
        if b < a {
            b = a;
        }
        while b + 1 < n && positions_m[b + 1] - positions_m[a] <= DIFFERENCE_WINDOW_M {
            b += 1;
        }
        let nodes = b - a + 1;
        let c = count_prefix[b + 1] - count_prefix[a];
        if c == 0 || (c as f64) < 0.8 * nodes as f64 {
            continue;
        }
        let mean_abs = (abs_prefix[b + 1] - abs_prefix[a]) / c as f64;
        if best.is_none_or(|(m, _, _)| mean_abs > m) {
            best = Some((mean_abs, a, b));
        }
    }
    let (_, a, b) = best.unwrap_or((0.0, from, n - 1));
    let c = (count_prefix[b + 1] - count_prefix[a]).max(1);
    let worst_mean_kmh = (d_prefix[b + 1] - d_prefix[a]) / c as f64;
    Some(SpeedDifference {
        label: format!(
            "logged {worst_mean_kmh:+.1} km/h over {:.0}–{:.0} m",
            positions_m[a], positions_m[b]
        ),
        lap,
        covered,
        nodes,
        rms_kmh: (ss / covered as f64).sqrt(),
        mean_kmh: sum / covered as f64,
        logged_start_kmh,
        flying_start,
        start_up_end_m: positions_m[from] - positions_m[0],
        logged_end_kmh,
        flying_finish,
        braking_start_m: positions_m[n - 1],
        worst_start_m: positions_m[a],
        worst_end_m: positions_m[b],
        worst_start_node: a,
        worst_end_node: b,
        worst_mean_kmh,
    })
}

/// The comparison in words, as the page (under the traces) and `mileage simulate --log`
/// say it: which logged lap, how much it covers, the mean and rms difference, a flying
/// start against the simulated standing one when there is one, and where they differ
/// most.
pub fn difference_text(d: &SpeedDifference) -> String {
    let kmh = |v: Option<f64>| v.map_or("speed".into(), |v| format!("{v:.1} km/h"));
    let start = match (d.flying_start, d.flying_finish) {
        (true, true) => format!(
            "; the log passes the line at speed ({} at the start, {} at the end) while the simulated lap starts from rest and stops at the line (a flying lap against a standing one), so they differ by design over the first {:.0} m and from {:.0} m on; in between",
            kmh(d.logged_start_kmh),
            kmh(d.logged_end_kmh),
            d.start_up_end_m,
            d.braking_start_m
        ),
        (true, false) => format!(
            "; the log passes the line at {} while the simulated lap starts from rest (a flying start against a standing one), so they differ by design until the simulated car reaches the logged speed at {:.0} m; after that",
            kmh(d.logged_start_kmh),
            d.start_up_end_m
        ),
        (false, true) => format!(
            "; the log passes the line at {} at the end while the simulated lap stops there, so they differ by design from {:.0} m on; before that",
            kmh(d.logged_end_kmh),
            d.braking_start_m
        ),
        (false, false) => ";".to_string(),
    };
    format!(
        "logged lap {} against the simulated lap: the log covers {:.0} % of the lap; logged − simulated speed: mean {:+.1} km/h, rms {:.1} km/h{start} they differ most over {:.0}–{:.0} m ({:+.1} km/h on average)",
        d.lap + 1,
        100.0 * d.covered as f64 / d.nodes.max(1) as f64,
        d.mean_kmh,
        d.rms_kmh,
        d.worst_start_m,
        d.worst_end_m,
        d.worst_mean_kmh
    )
}
