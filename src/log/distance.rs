//! A log without position placed on the lap by its distance ([`place`]): a distance column
//! as logged (0 at the lap line; a drop of more than half a lap starts a new lap), or the
//! distance travelled that the importer worked out from wheel ticks or from speed and time.
//! The latter's laps come from the log's own lap markers (a lap column or `#` lap lines):
//! each marker is a crossing of the lap line, and each lap between two markers is scaled
//! to the track's length when it is within 10 % of it (a speed or a circumference a little
//! off), as is the stretch before the first marker when it is within 10 % of a lap (a log
//! started at the line); without markers the log is taken to start at the lap line and a
//! lap is cut every track length.

use super::{DistanceSource, Log, LogError};

/// Largest relative difference between a lap's worked-out distance and the track's length
/// for the lap to be scaled onto it.
const MAX_LAP_SCALE_OFF: f64 = 0.10;

/// The samples placed by distance.
pub(super) struct Placed {
    /// `(index, cumulative position m, its own unheld position m, offset)` of each placed
    /// sample, in log order.
    pub placed: Vec<(usize, f64, f64, Option<f64>)>,
    /// Samples not placed, by index: their distance went back by more than the tolerance.
    pub backwards: Vec<usize>,
    /// `logged_distance`, `lap_markers` or `track_length`: what cut the laps.
    pub laps_from: &'static str,
    /// The placement in words.
    pub notes: Vec<String>,
}

/// Lap boundaries from the samples' lap numbers: `(sample position in the list, distance
/// m)`, the distance half-way between the last sample of one lap and the first of the next.
fn boundaries(log: &Log, list: &[(usize, f64)]) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    for j in 1..list.len() {
        let (a, b) = (log.samples[list[j - 1].0].lap, log.samples[list[j].0].lap);
        if let (Some(a), Some(b)) = (a, b) {
            if a != b {
                out.push((j, 0.5 * (list[j - 1].1 + list[j].1)));
            }
        }
    }
    out
}

/// Cumulative positions of a worked-out distance with lap boundaries: the first boundary is
/// the end of lap 0; each lap between two boundaries scaled to `length` when close to it.
fn by_markers(
    list: &[(usize, f64)],
    bounds: &[(usize, f64)],
    length: f64,
    notes: &mut Vec<String>,
) -> Vec<f64> {
    let mut scales: Vec<f64> = Vec::new();
    let mut off: Vec<String> = Vec::new();
    let lap_scale: Vec<Option<f64>> = bounds
        .windows(2)
        .enumerate()
        .map(|(g, w)| {
            let l = w[1].1 - w[0].1;
            let ratio = l / length;
            if l > 0.0 && (ratio - 1.0).abs() <= MAX_LAP_SCALE_OFF {
                scales.push(length / l);
                Some(length / l)
            } else {
                off.push(format!("lap {} {:+.0} %", g + 1, 100.0 * (ratio - 1.0)));
                None
            }
        })
        .collect();
    let mut sorted = scales.clone();
    sorted.sort_by(f64::total_cmp);
    let typical = sorted.get(sorted.len() / 2).copied().unwrap_or(1.0);
    if !scales.is_empty() {
        let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
        notes.push(format!(
            "laps cut at the log's {} lap marker(s); each complete lap's distance scaled onto the track's length (by {lo:.3}–{hi:.3})",
            bounds.len()
        ));
    } else {
        notes.push(format!(
            "laps cut at the log's {} lap marker(s)",
            bounds.len()
        ));
    }
    if !off.is_empty() {
        notes.push(format!(
            "not scaled, more than {:.0} % off the track's length: {} (a lap cut short, the pits, or a wrong speed unit or wheel circumference?)",
            100.0 * MAX_LAP_SCALE_OFF,
            off.join(", ")
        ));
    }
    // A first stretch within 10 % of a lap is a whole lap from the lap line: scaled onto it.
    let first_len = bounds[0].1 - list[0].1;
    let first = if first_len > 0.0 && (first_len / length - 1.0).abs() <= MAX_LAP_SCALE_OFF {
        length / first_len
    } else {
        typical
    };
    let mut out = Vec::with_capacity(list.len());
    let mut g = 0usize;
    for (j, &(_, d)) in list.iter().enumerate() {
        while g < bounds.len() && bounds[g].0 <= j {
            g += 1;
        }
        let s = if g == 0 {
            length - (bounds[0].1 - d) * first
        } else {
            let scale = lap_scale.get(g - 1).copied().flatten().unwrap_or(typical);
            g as f64 * length + (d - bounds[g - 1].1) * scale
        };
        out.push(s);
    }
    out
}

/// Place a log without positions by its distance (see the module doc); a sample whose
/// distance goes back by more than `backward_tolerance_m` is left out.
pub(super) fn place(log: &Log, length: f64, backward_tolerance_m: f64) -> Result<Placed, LogError> {
    let list: Vec<(usize, f64)> = log
        .samples
        .iter()
        .enumerate()
        .filter_map(|(k, s)| s.distance_m.map(|d| (k, d)))
        .collect();
    if list.is_empty() {
        return Err(LogError::NoPlace {
            found: "no sample with a distance".into(),
        });
    }
    let mut notes = Vec::new();
    let worked_out = matches!(
        log.distance_source,
        Some(DistanceSource::SpeedAndTime | DistanceSource::WheelTicks)
    );
    let (cumulative, laps_from): (Vec<f64>, &'static str) = if worked_out {
        let bounds = boundaries(log, &list);
        if bounds.is_empty() {
            notes.push(format!(
                "laps cut every {length:.1} m (the track's length) from the first sample, taken to be at the lap line: the log has no lap markers"
            ));
            (list.iter().map(|&(_, d)| d).collect(), "track_length")
        } else {
            (
                by_markers(&list, &bounds, length, &mut notes),
                "lap_markers",
            )
        }
    } else {
        // As logged: a per-lap distance that restarts at the lap line drops by more than
        // half a lap there.
        let mut base = 0.0;
        let mut prev: Option<f64> = None;
        let out = list
            .iter()
            .map(|&(_, d)| {
                if let Some(p) = prev {
                    if d < p - 0.5 * length {
                        base += length * ((p - d) / length).round().max(1.0);
                    }
                }
                prev = Some(d);
                base + d
            })
            .collect();
        (out, "logged_distance")
    };
    let mut placed = Vec::with_capacity(list.len());
    let mut backwards = Vec::new();
    let mut s_prev = f64::NEG_INFINITY;
    for (&(k, _), &s) in list.iter().zip(&cumulative) {
        if s < s_prev - backward_tolerance_m {
            backwards.push(k);
            continue;
        }
        let held = s.max(s_prev);
        placed.push((k, held, s, None));
        s_prev = held;
    }
    Ok(Placed {
        placed,
        backwards,
        laps_from,
        notes,
    })
}
