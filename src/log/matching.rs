//! Map-matching a log onto a track, and resampling it for an overlay.
//!
//! Each sample's latitude/longitude goes through a [`GeoFrame`] into the track's plan
//! (east/north metres), and is projected onto the track's polyline (its nodes, Δx apart):
//! the projection gives the distance along the lap and the signed lateral offset (positive
//! to the left of the direction of travel, like curvature). The search is monotone: each
//! sample is looked for in a window from a little behind the previous match to a little
//! further ahead than the car can have gone (three times the straight-line distance
//! between the two samples, plus 20 m), so a track that passes near itself is not
//! confused. Positions are carried cumulatively (`distance_m`), so the lap line is found
//! where the log crosses it and a log may hold several laps.
//!
//! A sample further than [`MatchOptions::max_offset_m`] from the track is unmatched
//! ("too far"); one whose nearest point lies behind the previous match by more than
//! [`MatchOptions::backward_tolerance_m`] is unmatched ("going backwards"). A log with no
//! position is placed by its distance (`distance`): logged (modulo the lap length; a drop
//! by more than half a lap starts a new lap), or worked out from wheel ticks or speed and
//! time, its laps then cut at its lap markers or every track length.
//!
//! Where the log has no time, time is rebuilt from distance and speed by the trapezoid
//! on 1/v: `t_k = t_{k−1} + (s_k − s_{k−1}) · ½ (1/max(v_{k−1}, v_min) + 1/max(v_k, v_min))`.

pub use super::geo::GeoFrame;
use super::{DistanceSource, Log, LogError, LogFormat, LogSample};
use crate::track::Track;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Options of [`match_log`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MatchOptions {
    /// Largest distance from the track's line for a sample to count as on it, m. It has to
    /// cover GPS error (2–5 m) plus half the track's width (the car's line is not the
    /// surveyed one). Default 20 m.
    pub max_offset_m: f64,
    /// How far behind the previous match a sample may land and still count (GPS jitter,
    /// a car at rest), m; it is then held at the previous position. Default 10 m.
    pub backward_tolerance_m: f64,
    /// Smallest look-ahead window from the previous match, m. Default 60 m.
    pub search_ahead_min_m: f64,
    /// After this many unmatched samples in a row, search the whole lap again. Default 5.
    pub reacquire_after: usize,
    /// Speed floor in the 1/v of the time reconstruction, m/s (a car at rest would take
    /// forever). Default 0.5 m/s.
    pub min_speed_mps: f64,
}

impl Default for MatchOptions {
    fn default() -> Self {
        Self {
            max_offset_m: 20.0,
            backward_tolerance_m: 10.0,
            search_ahead_min_m: 60.0,
            reacquire_after: 5,
            min_speed_mps: 0.5,
        }
    }
}

impl MatchOptions {
    fn validate(&self) -> Result<(), LogError> {
        for (field, value, lo, hi) in [
            ("max_offset_m", self.max_offset_m, 0.1, 1.0e4),
            (
                "backward_tolerance_m",
                self.backward_tolerance_m,
                0.0,
                1.0e4,
            ),
            ("search_ahead_min_m", self.search_ahead_min_m, 1.0, 1.0e5),
            ("min_speed_mps", self.min_speed_mps, 0.01, 100.0),
        ] {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(LogError::BadOption {
                    field: field.into(),
                    value,
                    valid: format!("[{lo}, {hi}]"),
                });
            }
        }
        Ok(())
    }
}

/// Why a sample was left out of the match.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnmatchReason {
    /// Further than `max_offset_m` from the track (the pits, a GPS glitch, another road).
    TooFar,
    /// Its nearest point on the track is behind the previous match (driving backwards, or
    /// a GPS jump back).
    GoingBackwards,
    /// A distance-only sample whose distance went back by less than half a lap.
    DistanceBackwards,
}

/// One unmatched sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Unmatched {
    /// Index in the log's samples.
    pub index: usize,
    /// Its line in the file.
    pub line: usize,
    /// Why.
    pub reason: UnmatchReason,
    /// Distance to the track's line, m (when it has a position).
    pub distance_to_track_m: Option<f64>,
}

/// One matched sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MatchedSample {
    /// Index in the log's samples.
    pub index: usize,
    /// Its line in the file.
    pub line: usize,
    /// Lap number: 0 for the lap the log starts in, +1 at each crossing of the lap line.
    pub lap: usize,
    /// Distance along the lap from the lap line, m, in `[0, lap length)`.
    pub position_m: f64,
    /// Distance along the track since the lap line before the first sample, m
    /// (`lap · length + position`, never decreasing).
    pub distance_m: f64,
    /// Where the sample's own projection lies, m, on the same scale as `distance_m`
    /// but without the monotone hold: it may step back by up to
    /// [`MatchOptions::backward_tolerance_m`]. Unbiased by GPS jitter, which the hold is
    /// not (it pushes slow samples forward); the coast-down fit uses it.
    pub projected_m: f64,
    /// Signed lateral offset from the track's line, m (positive left); `None` for a
    /// distance-only log.
    pub offset_m: Option<f64>,
    /// Time since the first matched sample, s (logged, or rebuilt from distance and speed).
    pub time_s: f64,
    /// Logged speed, m/s.
    pub speed_mps: f64,
    /// Logged current, A.
    pub current_a: Option<f64>,
    /// Logged power, W.
    pub power_w: Option<f64>,
    /// Logged consumption (file's unit).
    pub consumption: Option<f64>,
}

/// One lap of the log as matched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapMatch {
    /// Lap number (0: the lap the log starts in).
    pub lap: usize,
    /// Matched samples in the lap.
    pub samples: usize,
    /// Position of its first matched sample, m.
    pub start_m: f64,
    /// Position of its last matched sample, m.
    pub end_m: f64,
    /// `end_m − start_m`, m.
    pub covered_m: f64,
    /// Whether it covers at least 95 % of the lap.
    pub complete: bool,
    /// Time from its first to its last sample, s.
    pub duration_s: f64,
}

/// What the match did, for the user (JSON keys final).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MatchReport {
    /// The log's name.
    pub log: String,
    /// Its format.
    pub format: LogFormat,
    /// The track's name.
    pub track: String,
    /// Lap length, m.
    pub lap_length_m: f64,
    /// Samples in the log.
    pub samples: usize,
    /// Samples matched.
    pub matched: usize,
    /// The laps found (partial ones too).
    pub laps: Vec<LapMatch>,
    /// Laps covering at least 95 % of the length.
    pub complete_laps: usize,
    /// Median absolute lateral offset of the matched samples, m (`null` without positions).
    pub median_offset_m: Option<f64>,
    /// 95th percentile of the absolute lateral offset, m.
    pub p95_offset_m: Option<f64>,
    /// Largest absolute lateral offset, m.
    pub max_offset_m: Option<f64>,
    /// Unmatched samples: how many for each reason.
    pub unmatched_by_reason: BTreeMap<String, usize>,
    /// The unmatched samples, in order.
    pub unmatched: Vec<Unmatched>,
    /// `logged` or `reconstructed` (from distance and speed).
    pub time: String,
    /// What placed the samples: `lat_lon`, `distance` (a distance column), `speed_and_time`
    /// or `wheel_ticks` (worked out for a log without position).
    pub placed_by: String,
    /// What cut the laps: `line_crossings` (positions), `logged_distance`, `lap_markers`
    /// or `track_length`.
    pub laps_from: String,
    /// How the log was placed, in words (one sentence each).
    pub placement: Vec<String>,
    /// The geographic frame used (`null` for a distance-only log).
    pub frame: Option<GeoFrame>,
}

/// The farthest a matched sample may be from where the log starts, m (10 000 km).
pub const MAX_LOG_DISTANCE_M: f64 = 1.0e7;

/// A log placed on a track.
#[derive(Debug, Clone, PartialEq)]
pub struct MatchedLog {
    /// The matched samples, in log order, with non-decreasing `distance_m`.
    pub samples: Vec<MatchedSample>,
    /// The report.
    pub report: MatchReport,
}

/// Options of [`MatchedLog::overlay`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OverlayOptions {
    /// Two neighbouring matched samples further apart than this along the track leave the
    /// stretch between them uncovered (NaN), m. Default 40 m.
    pub max_gap_m: f64,
}

impl Default for OverlayOptions {
    fn default() -> Self {
        Self { max_gap_m: 40.0 }
    }
}

/// A logged lap resampled onto given positions (a simulated trace's `position_m`), for an
/// overlay. Positions the log does not cover are NaN (`null` in JSON). Columns the log
/// does not have are `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Overlay {
    /// The lap overlaid.
    pub lap: usize,
    /// The positions asked for, m.
    pub position_m: Vec<f64>,
    /// Logged speed, km/h.
    pub speed_kmh: Vec<f64>,
    /// Time since the lap line (or since the lap's first sample if the log starts later in
    /// the lap), s.
    pub time_s: Vec<f64>,
    /// Logged current, A.
    pub current_a: Option<Vec<f64>>,
    /// Logged power, W.
    pub power_w: Option<Vec<f64>>,
    /// Logged consumption (file's unit).
    pub consumption: Option<Vec<f64>>,
    /// How many positions have a value.
    pub covered: usize,
}

/// The track's polyline, for projections.
struct Line<'a> {
    e: &'a [f64],
    n: &'a [f64],
    steps: usize,
    ds: f64,
    length: f64,
}

/// A projection onto the polyline.
#[derive(Debug, Clone, Copy)]
struct Proj {
    /// Cumulative position (may exceed a lap or be negative in a window), m.
    s: f64,
    dist: f64,
    offset: f64,
}

impl Line<'_> {
    /// Projection of `q` onto segment `k` (cumulative index; wraps), returns cumulative s.
    fn project_segment(&self, k: i64, q: [f64; 2]) -> Proj {
        let i = k.rem_euclid(self.steps as i64) as usize;
        let (px, py) = (self.e[i], self.n[i]);
        let (dx, dy) = (self.e[i + 1] - px, self.n[i + 1] - py);
        let l2 = dx * dx + dy * dy;
        let (qx, qy) = (q[0] - px, q[1] - py);
        let t = if l2 > 0.0 {
            ((qx * dx + qy * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (rx, ry) = (qx - t * dx, qy - t * dy);
        let dist = (rx * rx + ry * ry).sqrt();
        let l = l2.sqrt();
        let cross = if l > 0.0 {
            (dx * qy - dy * qx) / l
        } else {
            0.0
        };
        Proj {
            s: (k as f64 + t) * self.ds,
            dist,
            offset: cross,
        }
    }

    /// Nearest point over segments `k0..=k1` (cumulative).
    fn nearest(&self, k0: i64, k1: i64, q: [f64; 2]) -> Proj {
        let mut best = Proj {
            s: k0 as f64 * self.ds,
            dist: f64::INFINITY,
            offset: 0.0,
        };
        for k in k0..=k1 {
            let p = self.project_segment(k, q);
            if p.dist < best.dist {
                best = p;
            }
        }
        best
    }

    /// Nearest over the whole lap, preferring segments heading the way the car moves
    /// (`dir`, when known), so a sample between two close stretches picks the right one.
    fn nearest_global(&self, q: [f64; 2], dir: Option<[f64; 2]>) -> Proj {
        let all = self.nearest(0, self.steps as i64 - 1, q);
        let Some(d) = dir else { return all };
        let mut best: Option<Proj> = None;
        for k in 0..self.steps as i64 {
            let i = k as usize;
            let (dx, dy) = (self.e[i + 1] - self.e[i], self.n[i + 1] - self.n[i]);
            if dx * d[0] + dy * d[1] <= 0.0 {
                continue;
            }
            let p = self.project_segment(k, q);
            if best.is_none_or(|b| p.dist < b.dist) {
                best = Some(p);
            }
        }
        match best {
            Some(b) if b.dist <= all.dist + 15.0 => b,
            _ => all,
        }
    }

    /// `s` wrapped to a lap position in [0, L).
    fn wrap(&self, s: f64) -> f64 {
        s.rem_euclid(self.length)
    }
}

/// Percentile (0–100) of sorted values, by linear interpolation.
pub(crate) fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let r = (p / 100.0) * (n - 1) as f64;
    let lo = r.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    Some(sorted[lo] + (r - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// Place a log on a track: every sample's lap, position and offset, the laps found and
/// what did not match (see the module doc). `frame` maps latitude/longitude onto the
/// track's plan ([`GeoFrame::for_track`] or [`GeoFrame::from_track_file`]); it is unused
/// for a distance-only log. Refuses a log none of whose samples is on the track.
pub fn match_log(
    log: &Log,
    track: &Track,
    frame: &GeoFrame,
    opts: &MatchOptions,
) -> Result<MatchedLog, LogError> {
    opts.validate()?;
    let line = Line {
        e: &track.east_m,
        n: &track.north_m,
        steps: track.steps(),
        ds: track.step_m,
        length: track.length_m,
    };
    let by_position = log.has_position();
    // (index, cumulative s, its own projection, offset) of each matched sample.
    let mut placed: Vec<(usize, f64, f64, Option<f64>)> = Vec::new();
    let mut unmatched: Vec<Unmatched> = Vec::new();
    let mut laps_from = "line_crossings";
    let mut placement_notes: Vec<String> = Vec::new();
    let mut nearest_overall = f64::INFINITY;
    if by_position {
        let plan: Vec<Option<[f64; 2]>> = log
            .samples
            .iter()
            .map(|s| s.lat_lon().map(|(lat, lon)| frame.to_plan(lon, lat)))
            .collect();
        let mut prev: Option<(f64, [f64; 2])> = None; // (s, plan point) of the last match
        let mut misses = 0usize;
        for (k, q) in plan.iter().enumerate() {
            let Some(q) = *q else { continue };
            // Direction of travel from this sample to the next one that moved.
            let dir = plan[k + 1..].iter().flatten().find_map(|p| {
                let d = [p[0] - q[0], p[1] - q[1]];
                (d[0].hypot(d[1]) > 3.0).then_some(d)
            });
            let global = |dir| line.nearest_global(q, dir);
            let result: Result<(Proj, f64), (UnmatchReason, f64)> = match prev {
                Some((s_prev, q_prev)) if misses < opts.reacquire_after => {
                    let jump = (q[0] - q_prev[0]).hypot(q[1] - q_prev[1]);
                    let ahead = opts.search_ahead_min_m.max(3.0 * jump + 20.0);
                    let k0 = ((s_prev - opts.backward_tolerance_m) / line.ds).floor() as i64;
                    let k1 = ((s_prev + ahead) / line.ds).ceil() as i64;
                    let p = line.nearest(k0, k1, q);
                    if p.dist <= opts.max_offset_m {
                        Ok((
                            Proj {
                                s: p.s.max(s_prev),
                                ..p
                            },
                            p.s,
                        ))
                    } else {
                        let g = global(None);
                        // Signed lap difference of the global nearest from the previous match.
                        let d = (g.s - s_prev + 0.5 * line.length).rem_euclid(line.length)
                            - 0.5 * line.length;
                        if g.dist <= opts.max_offset_m && d < -opts.backward_tolerance_m {
                            Err((UnmatchReason::GoingBackwards, g.dist))
                        } else {
                            Err((UnmatchReason::TooFar, p.dist.min(g.dist)))
                        }
                    }
                }
                Some((s_prev, _)) => {
                    // Lost for a while: look over the whole lap, placed after the last match.
                    let g = global(dir);
                    if g.dist <= opts.max_offset_m {
                        let x_prev = line.wrap(s_prev);
                        let ahead = (g.s - x_prev).rem_euclid(line.length);
                        let s = s_prev + ahead;
                        Ok((Proj { s, ..g }, s))
                    } else {
                        Err((UnmatchReason::TooFar, g.dist))
                    }
                }
                None => {
                    let g = global(dir);
                    if g.dist <= opts.max_offset_m {
                        let s = line.wrap(g.s);
                        Ok((Proj { s, ..g }, s))
                    } else {
                        Err((UnmatchReason::TooFar, g.dist))
                    }
                }
            };
            match result {
                Ok((p, raw)) => {
                    nearest_overall = nearest_overall.min(p.dist);
                    placed.push((k, p.s, raw, Some(p.offset)));
                    prev = Some((p.s, q));
                    misses = 0;
                }
                Err((reason, dist)) => {
                    nearest_overall = nearest_overall.min(dist);
                    unmatched.push(Unmatched {
                        index: k,
                        line: log.samples[k].line,
                        reason,
                        distance_to_track_m: Some(dist),
                    });
                    misses += 1;
                }
            }
        }
        if placed.is_empty() {
            return Err(LogError::NothingMatches {
                track: track.name.clone(),
                nearest_m: nearest_overall,
                max_offset_m: opts.max_offset_m,
            });
        }
    } else {
        let p = super::distance::place(log, line.length, opts.backward_tolerance_m)?;
        placed = p.placed;
        unmatched = p
            .backwards
            .iter()
            .map(|&k| Unmatched {
                index: k,
                line: log.samples[k].line,
                reason: UnmatchReason::DistanceBackwards,
                distance_to_track_m: None,
            })
            .collect();
        laps_from = p.laps_from;
        placement_notes = p.notes;
    }
    // Shift so the lap the log starts in is lap 0.
    let lap0 = (placed[0].1 / line.length).floor();
    for p in &mut placed {
        p.1 -= lap0 * line.length;
        p.2 -= lap0 * line.length;
    }
    // No log goes farther than this from where it starts (an attempt is about 16 km, a
    // long test day a few hundred): beyond, a distance or time column has a glitch, and
    // the lap numbers would not fit.
    if let Some(&(k, s, ..)) = placed
        .iter()
        .find(|p| p.1.is_nan() || p.1 > MAX_LOG_DISTANCE_M)
    {
        return Err(LogError::OutOfRange {
            line: log.samples[k].line,
            column: "distance along the lap".into(),
            value: s,
            valid: format!(
                "at most {:.0} km from where the log starts: check that line's distance, time or wheel ticks",
                MAX_LOG_DISTANCE_M / 1000.0
            ),
        });
    }
    // Time: logged, or rebuilt by the trapezoid on 1/v.
    let logged_time = placed
        .iter()
        .all(|(k, ..)| log.samples[*k].time_s.is_some());
    let mut samples: Vec<MatchedSample> = Vec::with_capacity(placed.len());
    let t_first = if logged_time {
        log.samples[placed[0].0].time_s.unwrap_or(0.0)
    } else {
        0.0
    };
    let vmin = opts.min_speed_mps;
    for (j, &(k, s, raw, offset)) in placed.iter().enumerate() {
        let smp: &LogSample = &log.samples[k];
        let time_s = if logged_time {
            smp.time_s.unwrap_or(0.0) - t_first
        } else if j == 0 {
            0.0
        } else {
            let prev = &samples[j - 1];
            let ds = s - prev.distance_m;
            prev.time_s
                + ds * 0.5 * (1.0 / prev.speed_mps.max(vmin) + 1.0 / smp.speed_mps.max(vmin))
        };
        let lap = (s / line.length).floor().max(0.0) as usize;
        samples.push(MatchedSample {
            index: k,
            line: smp.line,
            lap,
            position_m: line.wrap(s).min(line.length),
            distance_m: s,
            projected_m: raw,
            offset_m: offset,
            time_s,
            speed_mps: smp.speed_mps,
            current_a: smp.current_a,
            power_w: smp.power_w,
            consumption: smp.consumption,
        });
    }
    // Laps.
    let mut laps: Vec<LapMatch> = Vec::new();
    for s in &samples {
        match laps.last_mut() {
            Some(l) if l.lap == s.lap => {
                l.samples += 1;
                l.end_m = s.position_m;
            }
            _ => laps.push(LapMatch {
                lap: s.lap,
                samples: 1,
                start_m: s.position_m,
                end_m: s.position_m,
                covered_m: 0.0,
                complete: false,
                duration_s: 0.0,
            }),
        }
    }
    for l in &mut laps {
        l.covered_m = l.end_m - l.start_m;
        l.complete = l.covered_m >= 0.95 * line.length;
        let ts: Vec<f64> = samples
            .iter()
            .filter(|s| s.lap == l.lap)
            .map(|s| s.time_s)
            .collect();
        l.duration_s = ts.last().copied().unwrap_or(0.0) - ts.first().copied().unwrap_or(0.0);
    }
    let mut offs: Vec<f64> = samples
        .iter()
        .filter_map(|s| s.offset_m.map(f64::abs))
        .collect();
    offs.sort_by(f64::total_cmp);
    let mut by_reason: BTreeMap<String, usize> = BTreeMap::new();
    for u in &unmatched {
        let key = serde_json::to_value(u.reason)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        *by_reason.entry(key).or_default() += 1;
    }
    let placement = placement_words(log, by_position, &laps, placement_notes);
    let report = MatchReport {
        log: log.name.clone(),
        format: log.format,
        track: track.name.clone(),
        lap_length_m: track.length_m,
        samples: log.samples.len(),
        matched: samples.len(),
        complete_laps: laps.iter().filter(|l| l.complete).count(),
        laps,
        median_offset_m: percentile(&offs, 50.0),
        p95_offset_m: percentile(&offs, 95.0),
        max_offset_m: offs.last().copied(),
        unmatched_by_reason: by_reason,
        unmatched,
        time: if logged_time {
            "logged"
        } else {
            "reconstructed"
        }
        .into(),
        placed_by: if by_position {
            "lat_lon"
        } else {
            match log.distance_source {
                Some(DistanceSource::SpeedAndTime) => "speed_and_time",
                Some(DistanceSource::WheelTicks) => "wheel_ticks",
                _ => "distance",
            }
        }
        .into(),
        laps_from: laps_from.into(),
        placement,
        frame: by_position.then(|| frame.clone()),
    };
    Ok(MatchedLog { samples, report })
}

impl MatchedLog {
    /// The lap to overlay by default: the first complete lap, else the one covering most.
    pub fn best_lap(&self) -> Option<usize> {
        let laps = &self.report.laps;
        laps.iter()
            .find(|l| l.complete)
            .or_else(|| {
                laps.iter()
                    .max_by(|a, b| a.covered_m.total_cmp(&b.covered_m))
            })
            .map(|l| l.lap)
    }

    /// The logged speed (and any logged current, power and consumption, and the time since
    /// the lap line) of one lap resampled onto `positions_m` (metres from the lap line, e.g.
    /// a simulated trace's `position_m`), by linear interpolation between the matched
    /// samples around each position. The neighbouring laps' samples next to the lap line
    /// are used so the lap line itself is covered. NaN where the log has no coverage: before
    /// the lap's first sample, after its last, or across a gap wider than
    /// [`OverlayOptions::max_gap_m`].
    pub fn overlay(&self, lap: usize, positions_m: &[f64], opts: &OverlayOptions) -> Overlay {
        let length = self.report.lap_length_m;
        // The lap's samples, plus the last of the previous lap and the first of the next,
        // at their positions relative to this lap's line.
        let base = lap as f64 * length;
        let pts: Vec<&MatchedSample> = {
            let first = self.samples.iter().position(|s| s.lap == lap);
            let last = self.samples.iter().rposition(|s| s.lap == lap);
            match (first, last) {
                (Some(a), Some(b)) => {
                    let a = a.saturating_sub(1);
                    let b = (b + 1).min(self.samples.len() - 1);
                    self.samples[a..=b].iter().collect()
                }
                _ => Vec::new(),
            }
        };
        let xs: Vec<f64> = pts.iter().map(|s| s.distance_m - base).collect();
        let interp = |x: f64, f: &dyn Fn(&MatchedSample) -> Option<f64>| -> f64 {
            if xs.is_empty() || x < xs[0] || x > xs[xs.len() - 1] {
                return f64::NAN;
            }
            let j = xs
                .partition_point(|&v| v <= x)
                .clamp(1, xs.len().max(2) - 1);
            if xs.len() == 1 {
                return f(pts[0]).unwrap_or(f64::NAN);
            }
            let (x0, x1) = (xs[j - 1], xs[j]);
            if x1 - x0 > opts.max_gap_m {
                return f64::NAN;
            }
            let (Some(y0), Some(y1)) = (f(pts[j - 1]), f(pts[j])) else {
                return f64::NAN;
            };
            if x1 > x0 {
                y0 + (x - x0) / (x1 - x0) * (y1 - y0)
            } else {
                y1
            }
        };
        let t_line = {
            let t = interp(0.0, &|s| Some(s.time_s));
            if t.is_nan() {
                pts.iter().find(|s| s.lap == lap).map_or(0.0, |s| s.time_s)
            } else {
                t
            }
        };
        let column = |f: &dyn Fn(&MatchedSample) -> Option<f64>| -> Vec<f64> {
            positions_m.iter().map(|&x| interp(x, f)).collect()
        };
        let has = |f: &dyn Fn(&MatchedSample) -> Option<f64>| pts.iter().any(|s| f(s).is_some());
        let speed_kmh = column(&|s| Some(s.speed_mps * 3.6));
        let covered = speed_kmh.iter().filter(|v| !v.is_nan()).count();
        Overlay {
            lap,
            position_m: positions_m.to_vec(),
            time_s: column(&|s| Some(s.time_s - t_line)),
            speed_kmh,
            current_a: has(&|s| s.current_a).then(|| column(&|s| s.current_a)),
            power_w: has(&|s| s.power_w).then(|| column(&|s| s.power_w)),
            consumption: has(&|s| s.consumption).then(|| column(&|s| s.consumption)),
            covered,
        }
    }
}

/// How the log was placed, in words: what placed it, what cut its laps, and for a log
/// with positions how the logger's own lap numbers compare with the crossings found.
fn placement_words(
    log: &Log,
    by_position: bool,
    laps: &[LapMatch],
    mut notes: Vec<String>,
) -> Vec<String> {
    let mut out = Vec::new();
    if by_position {
        out.push(
            "placed by latitude and longitude; laps from its crossings of the lap line".into(),
        );
        let logged: std::collections::BTreeSet<u32> =
            log.samples.iter().filter_map(|s| s.lap).collect();
        if logged.len() > 1 {
            out.push(format!(
                "the logger numbered {} laps; the crossings give {}",
                logged.len(),
                laps.len()
            ));
        }
    } else if let Some(d) = log.distance_source {
        out.push(format!("placed by {}", d.words()));
    }
    out.append(&mut notes);
    out
}
