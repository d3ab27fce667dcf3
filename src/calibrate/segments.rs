//! The coast segments of a matched log: where the motor is off (or in the ranges given),
//! fast enough, away from the stops, long enough ([`segments`]), and the per-segment
//! report ([`CoastSegment`]).

use super::{CalibrationError, CalibrationOptions};
use crate::log::matching::MatchedLog;
use crate::log::MatchedSample;
use serde::Serialize;

/// One coast segment used in the fit (JSON keys final).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoastSegment {
    /// The log it is from (its name).
    pub log: String,
    /// Lap of its first sample.
    pub lap: usize,
    /// Where it starts, m along the lap.
    pub start_m: f64,
    /// Where it ends, m along the lap.
    pub end_m: f64,
    /// Its length, m.
    pub length_m: f64,
    /// Samples in it.
    pub samples: usize,
    /// First logged speed, km/h.
    pub logged_start_kmh: f64,
    /// Start speed used by the fitted model (fitted, or the logged one), km/h.
    pub model_start_kmh: f64,
    /// Last logged speed, km/h.
    pub logged_end_kmh: f64,
    /// Root-mean-square speed residual over the segment, km/h.
    pub rms_kmh: f64,
    /// The segment's samples as fitted, for a chart: `[position m along the lap (0 at the
    /// lap line), logged speed km/h, the fitted model's speed km/h]`. Not serialised.
    #[serde(skip)]
    pub points: Vec<[f64; 3]>,
}

/// A segment's data for the fit.
pub(super) struct SegData {
    /// Which of the fitted logs it is from.
    pub(super) log: usize,
    /// Lap of its first sample.
    pub(super) lap: usize,
    /// Its first sample's position, m along the lap.
    pub(super) start_pos_m: f64,
    /// Its last sample's position, m along the lap.
    pub(super) end_pos_m: f64,
    /// The samples' positions along the track, m, on the matched log's `distance_m` scale
    /// (laps after the first go on past the lap length).
    pub(super) s: Vec<f64>,
    /// The logged speeds, m/s.
    pub(super) v: Vec<f64>,
}

/// Whether a sample is coasting by the log's motor channel (`None`: no channel on it).
fn motor_off(s: &MatchedSample, o: &CalibrationOptions) -> Option<bool> {
    if let Some(i) = s.current_a {
        Some(i.abs() <= o.zero_current_a)
    } else if let Some(p) = s.power_w {
        Some(p.abs() <= o.zero_power_w)
    } else {
        s.consumption.map(|c| c.abs() <= o.zero_consumption)
    }
}

fn in_range(x: f64, r: &[f64; 2]) -> bool {
    if r[0] <= r[1] {
        x >= r[0] && x <= r[1]
    } else {
        x >= r[0] || x <= r[1]
    }
}

/// Find the coast segments of a matched log. Returns the segments and how many coasting
/// stretches there were before the length test.
pub(super) fn segments(
    m: &MatchedLog,
    stops_m: &[f64],
    lap_length_m: f64,
    o: &CalibrationOptions,
) -> Result<(Vec<SegData>, usize), CalibrationError> {
    let explicit = !o.ranges_m.is_empty();
    let logged_time = m.report.time == "logged";
    if !explicit && m.samples.iter().all(|s| motor_off(s, o).is_none()) {
        return Err(CalibrationError::NoCoastChannel);
    }
    let vmin = o.min_speed_kmh / 3.6;
    let near_stop = |x: f64| {
        stops_m.iter().any(|&st| {
            let before = (st - x).rem_euclid(lap_length_m);
            before <= o.exclude_before_stops_m
        })
    };
    let usable = |s: &MatchedSample| -> bool {
        if s.speed_mps < vmin {
            return false;
        }
        if explicit {
            o.ranges_m.iter().any(|r| in_range(s.position_m, r))
        } else {
            motor_off(s, o) == Some(true) && !near_stop(s.position_m)
        }
    };
    let mut runs: Vec<Vec<&MatchedSample>> = Vec::new();
    let mut current: Vec<&MatchedSample> = Vec::new();
    for s in &m.samples {
        let gap = current
            .last()
            .is_some_and(|p| s.distance_m - p.distance_m > o.max_gap_m);
        if !usable(s) || gap {
            if !current.is_empty() {
                runs.push(std::mem::take(&mut current));
            }
            if !usable(s) {
                continue;
            }
        }
        // For explicit ranges a run ends where the range ends: a jump from one range to
        // the next shows as a gap or an unusable sample in between.
        current.push(s);
    }
    if !current.is_empty() {
        runs.push(current);
    }
    let candidates = runs.len();
    let trim = if explicit { 0.0 } else { o.trim_m };
    let mut out = Vec::new();
    for run in runs {
        let (Some(first), Some(last)) = (run.first(), run.last()) else {
            continue;
        };
        let (a, b) = (first.distance_m + trim, last.distance_m - trim);
        let kept: Vec<&&MatchedSample> = run
            .iter()
            .filter(|s| s.distance_m >= a && s.distance_m <= b)
            .collect();
        let (Some(f), Some(l)) = (kept.first(), kept.last()) else {
            continue;
        };
        if l.distance_m - f.distance_m < o.min_segment_m || kept.len() < MIN_SEGMENT_SAMPLES {
            continue;
        }
        // Each sample's own projection, not the monotone-held position (which GPS jitter
        // pushes forward at low speed, a bias the grade turns into a wrong C_rr).
        let mut pos: Vec<f64> = kept.iter().map(|s| s.projected_m).collect();
        if logged_time && o.positions_from_speed {
            // Along-track positions from the logged speed integrated over the logged time
            // (trapezoid), placed by a least-squares offset onto the matched positions: the
            // GPS error (metres per sample) averages out over the segment, the speed's
            // error only accumulates as a random walk (decimetres).
            let mut integral = vec![0.0; kept.len()];
            for k in 1..kept.len() {
                let dt = kept[k].time_s - kept[k - 1].time_s;
                integral[k] =
                    integral[k - 1] + 0.5 * (kept[k].speed_mps + kept[k - 1].speed_mps) * dt;
            }
            let offset =
                pos.iter().zip(&integral).map(|(p, i)| p - i).sum::<f64>() / kept.len() as f64;
            pos = integral.iter().map(|i| offset + i).collect();
        }
        out.push(SegData {
            log: 0,
            lap: f.lap,
            start_pos_m: f.position_m,
            end_pos_m: l.position_m,
            s: pos,
            v: kept.iter().map(|s| s.speed_mps).collect(),
        });
    }
    Ok((out, candidates))
}

/// Fewest samples in a segment.
pub(super) const MIN_SEGMENT_SAMPLES: usize = 4;
