//! A log with no position and no distance column placed by distance travelled: from its
//! wheel ticks and the circumference the user gives, else from its speed integrated over
//! its time (trapezoid). What was used, and how the two compare when both are there, goes
//! in the import's notes. Also what a log's positions (or wheel ticks) say about the unit
//! of a speed column whose header names none ([`suggest_speed_unit`]): offered in the
//! refusal, never applied.

use super::{Log, LogError, LogSample, ReadOptions, SpeedUnit};
use serde::Serialize;

/// Mean Earth radius for path lengths from positions, m.
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// Where a log's distance came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DistanceSource {
    /// A distance column of the file.
    Logged,
    /// The speed integrated over the logged time (no position, no distance column).
    SpeedAndTime,
    /// Wheel ticks times the circumference per tick the user gave.
    WheelTicks,
}

impl DistanceSource {
    /// In words, for the match report.
    pub fn words(self) -> &'static str {
        match self {
            DistanceSource::Logged => "the log's distance column",
            DistanceSource::SpeedAndTime => {
                "distance from speed and time (the log has no position)"
            }
            DistanceSource::WheelTicks => {
                "distance from wheel ticks and the wheel circumference (the log has no position)"
            }
        }
    }
}

/// Tick increments per sample (the first 0): from a running count (it never goes down but
/// for counter resets, each counted from zero) or from counts per sample interval (it goes
/// up and down with the speed). Returns the increments and whether it was a running count.
fn tick_increments(ticks: &[Option<f64>]) -> (Vec<f64>, bool) {
    let values: Vec<f64> = ticks.iter().flatten().copied().collect();
    let steps: Vec<f64> = values.windows(2).map(|w| w[1] - w[0]).collect();
    let downs = steps.iter().filter(|d| **d < 0.0).count();
    let mut abs: Vec<f64> = steps.iter().map(|d| d.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median = abs.get(abs.len() / 2).copied().unwrap_or(0.0);
    let rise: f64 = steps.iter().filter(|d| **d > 0.0).sum();
    let running = !steps.is_empty()
        && downs <= (steps.len() / 100).max(1)
        && rise > 10.0 * median.max(f64::MIN_POSITIVE);
    let mut out = Vec::with_capacity(ticks.len());
    let mut last: Option<f64> = None;
    for t in ticks {
        // Counts per interval: the first sample's count is from before the log.
        let inc = match (*t, last) {
            (Some(v), Some(p)) if running => {
                if v >= p {
                    v - p
                } else {
                    v
                }
            }
            (Some(v), Some(_)) => v,
            _ => 0.0,
        };
        if t.is_some() {
            last = *t;
        }
        out.push(inc);
    }
    (out, running)
}

/// The fastest any car rolls between two samples, m/s (360 km/h): a tick count that
/// rises faster is a glitch in the file, not a distance.
const MAX_ROLL_MPS: f64 = 100.0;
/// The farthest a sample may be rolled from the one before when the log has no time, m.
const MAX_ROLL_PER_SAMPLE_M: f64 = 1000.0;

/// Refuse a tick increment that would roll the car faster than [`MAX_ROLL_MPS`] over its
/// sample interval (or farther than [`MAX_ROLL_PER_SAMPLE_M`] where the log has no time),
/// naming the line and the column.
fn check_tick_jumps(log: &Log, inc: &[f64], m: f64, column: &str) -> Result<(), LogError> {
    for (k, (s, &i)) in log.samples.iter().zip(inc).enumerate().skip(1) {
        let dt = match (s.time_s, log.samples[k - 1].time_s) {
            (Some(t), Some(p)) => Some((t - p).max(0.0)),
            _ => None,
        };
        let most_m = dt.map_or(MAX_ROLL_PER_SAMPLE_M, |dt| {
            (MAX_ROLL_MPS * dt).max(m) // one tick always passes
        });
        if (i * m).is_nan() || i * m > most_m {
            let ticks = s.ticks.unwrap_or(i);
            return Err(LogError::OutOfRange {
                line: s.line,
                column: column.into(),
                value: ticks,
                valid: format!(
                    "a count that rises by at most {:.0} tick(s) from the line before ({:.0} m{}); this one rolls {:.3e} m: a glitch in the file, fix or delete the line",
                    (most_m / m).floor(),
                    most_m,
                    match dt {
                        Some(dt) => format!(" in its {dt} s at 360 km/h"),
                        None => " in one sample".into(),
                    },
                    i * m
                ),
            });
        }
    }
    Ok(())
}

/// The speed integrated over time (trapezoid), m, from the first sample; `None` when a
/// sample has no time.
fn distance_from_speed(samples: &[LogSample]) -> Option<Vec<f64>> {
    let mut d = Vec::with_capacity(samples.len());
    let mut acc = 0.0;
    for (k, s) in samples.iter().enumerate() {
        let t = s.time_s?;
        if k > 0 {
            let p = &samples[k - 1];
            let dt = t - p.time_s?;
            acc += 0.5 * (s.speed_mps + p.speed_mps) * dt.max(0.0);
        }
        d.push(acc);
    }
    Some(d)
}

/// Place a log that has neither position nor distance: fill each sample's `distance_m`
/// (travelled since the first sample) from wheel ticks when a circumference is given and
/// the log has a tick column, else from speed and time; say which in `log.notes` and set
/// `log.distance_source`. `ticks_column` names the tick column, if any.
pub(crate) fn place(
    log: &mut Log,
    opts: &ReadOptions,
    ticks_column: Option<&str>,
) -> Result<(), LogError> {
    if log.has_position() || log.has_distance() {
        if ticks_column.is_some() || opts.wheel_circumference_m.is_some() {
            log.notes.push(
                "wheel ticks not used: the log has positions or a distance column, which place it"
                    .into(),
            );
        }
        return Ok(());
    }
    let from_speed = distance_from_speed(&log.samples);
    let ticks: Vec<Option<f64>> = log.samples.iter().map(|s| s.ticks).collect();
    let has_ticks = ticks.iter().any(Option::is_some);
    let by_ticks = match (opts.metres_per_tick(), has_ticks) {
        (Some(m), true) => {
            let (inc, running) = tick_increments(&ticks);
            check_tick_jumps(log, &inc, m, ticks_column.unwrap_or("ticks"))?;
            let mut acc = 0.0;
            let d: Vec<f64> = inc
                .iter()
                .map(|i| {
                    acc += i * m;
                    acc
                })
                .collect();
            log.notes.push(format!(
                "placed by wheel ticks: column `{}` read as {}, {:.4} m per tick ({:.4} m circumference, {} tick(s) per turn)",
                ticks_column.unwrap_or("ticks"),
                if running {
                    "a running count (it never goes down)"
                } else {
                    "ticks per sample interval (it goes up and down)"
                },
                m,
                opts.wheel_circumference_m.unwrap_or(0.0),
                opts.ticks_per_revolution
            ));
            Some(d)
        }
        (None, true) => {
            log.notes.push(format!(
                "column `{}` (wheel ticks) not used: give the wheel circumference (`--wheel-circumference-m`, or the page's field) to place the log by it",
                ticks_column.unwrap_or("ticks")
            ));
            None
        }
        (Some(_), false) => {
            log.notes
                .push("wheel circumference given, but the log has no wheel-tick column".into());
            None
        }
        (None, false) => None,
    };
    let (d, source) = match (by_ticks, &from_speed) {
        (Some(t), Some(v)) => {
            let (dt, dv) = (
                t.last().copied().unwrap_or(0.0),
                v.last().copied().unwrap_or(0.0),
            );
            if dv > 0.0 {
                // Rounded to a tenth of a per cent without a sign on zero.
                let pct = (1000.0 * (dt / dv - 1.0)).round() / 10.0 + 0.0;
                log.notes.push(format!(
                    "wheel ticks give {dt:.0} m where speed × time gives {dv:.0} m ({pct:+.1} %): a check on the circumference and the speed's unit"
                ));
            }
            (t, DistanceSource::WheelTicks)
        }
        (Some(t), None) => (t, DistanceSource::WheelTicks),
        (None, Some(v)) => (v.clone(), DistanceSource::SpeedAndTime),
        (None, None) => {
            let found: Vec<&str> = log.columns.iter().map(|c| c.column.as_str()).collect();
            return Err(LogError::NoPlace {
                found: found.join(","),
            });
        }
    };
    for (s, d) in log.samples.iter_mut().zip(d) {
        s.distance_m = Some(d);
    }
    log.distance_source = Some(source);
    Ok(())
}

/// Path length between two positions, m (local equirectangular).
fn step_m(a: (f64, f64), b: (f64, f64)) -> f64 {
    let coslat = crate::math::cos((0.5 * (a.0 + b.0)).to_radians());
    let e = (b.1 - a.1).to_radians() * coslat * EARTH_RADIUS_M;
    let n = (b.0 - a.0).to_radians() * EARTH_RADIUS_M;
    (e * e + n * n).sqrt()
}

/// What the log says about the unit of its speed column (read with factor 1): the distance
/// its positions (or its wheel ticks, with `metres_per_tick`) cover against the speed
/// integrated over time. A clause for the refusal (`; its positions and times suggest
/// km/h …`), or empty when nothing can be said.
pub(crate) fn suggest_speed_unit(samples: &[LogSample], metres_per_tick: Option<f64>) -> String {
    let (mut path, mut integral) = (0.0, 0.0);
    let mut what = "positions";
    for w in samples.windows(2) {
        let (Some(t0), Some(t1)) = (w[0].time_s, w[1].time_s) else {
            continue;
        };
        let step = match (w[0].lat_lon(), w[1].lat_lon()) {
            (Some(a), Some(b)) => step_m(a, b),
            _ => match (metres_per_tick, w[0].ticks, w[1].ticks) {
                (Some(m), Some(a), Some(b)) if b >= a => {
                    what = "wheel ticks";
                    (b - a) * m
                }
                _ => continue,
            },
        };
        path += step;
        integral += 0.5 * (w[0].speed_mps + w[1].speed_mps) * (t1 - t0).max(0.0);
    }
    if path < 50.0 || integral <= 0.0 {
        return String::new();
    }
    let ratio = integral / path;
    let best = SpeedUnit::ALL.iter().copied().min_by(|a, b| {
        let da = (ratio * a.mps_per_unit()).ln().abs();
        let db = (ratio * b.mps_per_unit()).ln().abs();
        da.total_cmp(&db)
    });
    match best {
        Some(u) if (ratio * u.mps_per_unit()).ln().abs() < 0.2 => format!(
            "; its {what} and times suggest {} (the column's values are {ratio:.2} times the speed in m/s that the {what} give)",
            u.name()
        ),
        _ => format!(
            "; its {what} and times match none of these (the column's values are {ratio:.2} times the speed in m/s that the {what} give)"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_a_running_count_or_counts_per_interval() {
        let running: Vec<Option<f64>> = (0..50).map(|k| Some(100.0 + 3.0 * k as f64)).collect();
        let (inc, r) = tick_increments(&running);
        assert!(r);
        assert_eq!(inc.iter().sum::<f64>(), 147.0);
        // A counter reset (back to 0) counts from zero.
        let mut reset = running.clone();
        for (k, v) in reset.iter_mut().enumerate().skip(25) {
            *v = Some(3.0 * (k - 25) as f64 + 1.0);
        }
        let (inc, r) = tick_increments(&reset);
        assert!(r);
        assert_eq!(inc[25], 1.0);
        let per: Vec<Option<f64>> = (0..50).map(|k| Some(3.0 + (k % 3) as f64)).collect();
        let (inc, r) = tick_increments(&per);
        assert!(!r);
        assert_eq!(inc[0], 0.0);
        assert_eq!(inc[1], 4.0);
    }
}
