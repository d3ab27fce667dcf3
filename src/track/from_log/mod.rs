//! A track made from a logged lap, for a circuit with no track file: one lap of the log's
//! positions (by its lap numbers, or between crossings of the start/finish where the path
//! closes on itself; the one asked for, else the most evenly covered whole lap), closed
//! (the gap between its ends taken out linearly along it), smoothed without shrinking
//! its corners (see `smooth`: a twiced local-linear Gaussian, zero phase and periodic),
//! resampled at 1 m by arc length, its curvature from the smoothed line, its elevation
//! from the log's altitude when that is good enough (see `profile`) and flat otherwise,
//! written as the native CSV with the log's name and the geographic origin of its first
//! node, so the same log matches it again.
//!
//! This module takes plain points (`LapPoint`), not a `Log`, so the track module does not
//! depend on the log module; the callers (the command line and the page) make the points
//! from a `Log`'s samples, and pass the log's text for what its reader does not keep
//! (altitude, lap numbers: `by_line`). `laps` finds and chooses the laps.

mod by_line;
mod laps;
mod profile;
mod smooth;

pub use by_line::{by_line, LineValues};
pub use laps::{LapFound, CLOSE_M, MIN_LAP_M};
pub use profile::ElevationReport;

use super::native::{NOTE_COMMENT, ORIGIN_COMMENT};
use super::{Track, TrackOptions};
use crate::error::TrackError;
use serde::{Deserialize, Serialize};
use std::fmt::Write;

/// Mean Earth radius of the local projection, m (as the track readers').
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// One logged sample with a position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LapPoint {
    /// Its line in the log's file (a GPX point's number), to join what [`by_line`] reads.
    pub line: usize,
    /// Latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// Time, s, when logged.
    pub time_s: Option<f64>,
    /// Speed, m/s, when logged (a gate is placed where the car first moves; with time,
    /// the distance travelled from speed places the samples along the lap, so a car at
    /// rest adds no length however its GPS position wanders).
    pub speed_mps: Option<f64>,
}

/// How a track is made from a log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FromLogOptions {
    /// The lap to use (the log's lap number, or 1, 2, … for laps between gate crossings);
    /// `None`: the most evenly covered whole lap.
    pub lap: Option<i64>,
    /// Scale σ of the path's Gaussian smoothing, m; `None` (the default): chosen from the
    /// log's own scatter (see [`smoothing_for`]). Larger removes more GPS scatter from the
    /// curvature but rounds corners shorter than about 2.5σ; twicing keeps longer ones.
    pub smoothing_m: Option<f64>,
    /// Half width of the start/finish gate, m: a crossing further to the side is not a
    /// lap. Default 25 m.
    pub gate_half_width_m: f64,
    /// Step of the track written, m. Default 1 m.
    pub step_m: f64,
    /// Largest altitude scatter (rms about its smoothed profile) used for elevation, m.
    /// Default 2 m.
    pub max_altitude_noise_m: f64,
    /// Largest altitude drift over the lap used for elevation, m. Default 2 m.
    pub max_altitude_drift_m: f64,
    /// Scale of the altitude's smoothing, m. Default 15 m.
    pub elevation_smoothing_m: f64,
}

impl Default for FromLogOptions {
    fn default() -> Self {
        Self {
            lap: None,
            smoothing_m: None,
            gate_half_width_m: 25.0,
            step_m: 1.0,
            max_altitude_noise_m: 2.0,
            max_altitude_drift_m: 2.0,
            elevation_smoothing_m: 15.0,
        }
    }
}

impl FromLogOptions {
    fn validate(&self) -> Result<(), TrackError> {
        for (field, v, lo, hi) in [
            ("smoothing_m", self.smoothing_m.unwrap_or(10.0), 0.5, 50.0),
            ("gate_half_width_m", self.gate_half_width_m, 1.0, 500.0),
            ("step_m", self.step_m, 0.1, 10.0),
            (
                "max_altitude_noise_m",
                self.max_altitude_noise_m,
                0.0,
                1.0e3,
            ),
            (
                "max_altitude_drift_m",
                self.max_altitude_drift_m,
                0.0,
                1.0e3,
            ),
            (
                "elevation_smoothing_m",
                self.elevation_smoothing_m,
                1.0,
                200.0,
            ),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(TrackError::BadOption {
                    field: field.into(),
                    value: v,
                    valid: format!("[{lo}, {hi}]"),
                });
            }
        }
        Ok(())
    }
}

/// What was made and how, for the user (JSON keys final).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FromLogReport {
    /// The log's (and the track's) name.
    pub log: String,
    /// The lap used.
    pub lap: i64,
    /// How the laps were found: `lap numbers` (the log's) or `gate crossings`.
    pub laps_from: String,
    /// Every lap found.
    pub laps: Vec<LapFound>,
    /// Samples of the lap used.
    pub samples: usize,
    /// The track's length, m.
    pub length_m: f64,
    /// How far apart the lap's two ends were before it was closed, m.
    pub closing_gap_m: f64,
    /// The smoothing scale used, m.
    pub smoothing_m: f64,
    /// The samples' scatter about the smoothed line, m (rms): about the GPS noise.
    pub scatter_m: f64,
    /// The elevation: from the altitude or flat, and why.
    pub elevation: ElevationReport,
    /// The columns of the log's file read for altitude and lap numbers.
    pub columns: Vec<String>,
}

/// A track made from a log: the native CSV text (what is saved and written), the track it
/// reads as, and the report.
#[derive(Debug, Clone, PartialEq)]
pub struct FromLog {
    /// The native CSV.
    pub text: String,
    /// The track.
    pub track: Track,
    /// What was done.
    pub report: FromLogReport,
}

/// The smoothing scale for 1 m of scatter per axis every 1.4 m, m. Tuned on the
/// simulated laps of `tests/track_from_log.rs` (2 Hz with 2.5 m of scatter, 5 and 10 Hz
/// with 0.2 to 1 m): 12 m let the curvature of a 90° corner of R 20 m read up to 15 % high
/// at 10 Hz; 18 m cut the 2 Hz lap's length by more than 1 %; 16 m keeps every case
/// within 1 % of length and 10 % of that corner's curvature.
pub const SIGMA_REF_M: f64 = 16.0;

fn fail(why: String) -> TrackError {
    TrackError::FromLog(why)
}

/// The smoothing scale the log's own scatter calls for, m: the curvature's noise from the
/// smoothing goes as `√(s²·Δ) / σ^2.5` (scatter `s` per axis, m; sample step `Δ`, m), so
/// σ is scaled as `(s²Δ)^(1/5)` from the case it was tuned on (1 m of scatter every
/// 1.4 m: σ = [`SIGMA_REF_M`]), within [max(4 m, 1.5 Δ), 25 m].
pub fn smoothing_for(scatter_per_axis_m: f64, step_m: f64) -> f64 {
    let d = scatter_per_axis_m * scatter_per_axis_m * step_m;
    let sigma = SIGMA_REF_M * (d / 1.4).powf(0.2);
    let lo = (1.5 * step_m).max(4.0);
    if sigma.is_finite() {
        sigma.clamp(lo, 25.0_f64.max(lo))
    } else {
        lo
    }
}

/// Periodic linear interpolation of `v` (at uniform steps over `period`) at `x`.
fn at_uniform(v: &[f64], period: f64, x: f64) -> f64 {
    let n = v.len();
    let t = x.rem_euclid(period) / period * n as f64;
    let i = (t.floor() as usize).min(n - 1);
    let f = t - i as f64;
    v[i] * (1.0 - f) + v[(i + 1) % n] * f
}

/// Make a track from a log's points (in file order); `log_text` gives the altitude and
/// lap numbers (see [`by_line`]). `name` is the log's: the track's name and the note's.
pub fn track_from_log(
    name: &str,
    points: &[LapPoint],
    log_text: Option<&str>,
    opts: &FromLogOptions,
) -> Result<FromLog, TrackError> {
    opts.validate()?;
    let pts: Vec<&LapPoint> = points
        .iter()
        .filter(|p| {
            p.lat_deg.is_finite()
                && p.lon_deg.is_finite()
                && p.lat_deg.abs() <= 90.0
                && p.lon_deg.abs() <= 180.0
        })
        .collect();
    if pts.len() < 20 {
        return Err(fail(format!(
            "the log has {} samples with a position: a track needs a lap of at least 20",
            pts.len()
        )));
    }
    let (lon0, lat0) = (pts[0].lon_deg, pts[0].lat_deg);
    let coslat = crate::math::cos(lat0.to_radians());
    let plan: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| {
            [
                (p.lon_deg - lon0).to_radians() * coslat * EARTH_RADIUS_M,
                (p.lat_deg - lat0).to_radians() * EARTH_RADIUS_M,
            ]
        })
        .collect();
    let (values, columns) = log_text.map(by_line).unwrap_or_default();
    let value = |p: &LapPoint| values.get(&p.line).copied().unwrap_or_default();
    let lap_numbers: Vec<Option<i64>> = pts.iter().map(|p| value(p).lap).collect();
    let (spans, laps_from) = match laps::by_numbers(&lap_numbers) {
        Some(s) => (s, "lap numbers"),
        None => {
            let moving = pts
                .iter()
                .position(|p| p.speed_mps.is_some_and(|v| v > 1.0))
                .unwrap_or(0);
            (
                laps::by_gate(&plan, moving, opts.gate_half_width_m),
                "gate crossings",
            )
        }
    };
    let found = laps::describe(&plan, &spans);

    let chosen = laps::choose(&found, opts.lap).map_err(fail)?;
    let span = &spans[chosen];
    // The lap's points, its ends included (a gate crossing between two samples has no
    // altitude of its own).
    let chord = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    // With each point, the distance travelled from the one before by the logged speed
    // and time (`None` where either is missing, and at the gate's interpolated ends).
    let mut q: Vec<[f64; 2]> = Vec::new();
    let mut z: Vec<Option<f64>> = Vec::new();
    let mut by_speed: Vec<Option<f64>> = Vec::new();
    if let Some((a, _)) = span.ends {
        if chord(&a, &plan[span.first]) > 1e-9 {
            q.push(a);
            z.push(None);
            by_speed.push(None);
        }
    }
    let speed_step =
        |h: &LapPoint, i: &LapPoint| match (h.time_s, i.time_s, h.speed_mps, i.speed_mps) {
            (Some(t0), Some(t1), Some(v0), Some(v1)) if t1 >= t0 => {
                Some(0.5 * (v0 + v1) * (t1 - t0))
            }
            _ => None,
        };
    for i in span.first..=span.last {
        by_speed.push(if q.is_empty() {
            Some(0.0)
        } else if i == span.first {
            None
        } else {
            speed_step(pts[i - 1], pts[i])
        });
        q.push(plan[i]);
        z.push(value(pts[i]).altitude_m);
    }
    if let Some((_, b)) = span.ends {
        if chord(&b, &plan[span.last]) > 1e-9 {
            q.push(b);
            z.push(None);
            by_speed.push(None);
        }
    }

    // Close: take the gap between the ends out linearly along the lap, then drop the end.
    // Along the lap: by the logged speed where there is one, else by the chord.
    let mut u: Vec<f64> = vec![0.0];
    for (k, w) in q.windows(2).enumerate() {
        let step = by_speed[k + 1].unwrap_or_else(|| chord(&w[0], &w[1]));
        u.push(u.last().copied().unwrap_or(0.0) + step);
    }
    let total0 = u.last().copied().unwrap_or(0.0);
    if total0.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return Err(fail(format!("lap {} does not move", found[chosen].lap)));
    }
    let (first, last) = (q[0], q[q.len() - 1]);
    let closing_gap_m = chord(&first, &last);
    for (p, x) in q.iter_mut().zip(&u) {
        p[0] -= (last[0] - first[0]) * x / total0;
        p[1] -= (last[1] - first[1]) * x / total0;
    }
    q.pop();
    z.pop();
    u.pop();
    // The samples' spacing along the lap (the median of the moving ones). Samples closer
    // together than half of it (a car slowing to a stop, at rest, starting) are averaged
    // into one: a cluster of GPS scatter at one place would otherwise outweigh the
    // samples around it and bend the fit.
    let mut steps: Vec<f64> = u
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.05)
        .collect();
    steps.sort_by(f64::total_cmp);
    let median_step = steps.get(steps.len() / 2).copied().unwrap_or(1.0);
    let (mut q2, mut z2, mut u2): (Vec<[f64; 2]>, Vec<Option<f64>>, Vec<f64>) =
        (vec![], vec![], vec![]);
    let mut k = 0;
    while k < q.len() {
        let mut j = k + 1;
        while j < q.len() && u[j] - u[k] < 0.5 * median_step {
            j += 1;
        }
        let w = (j - k) as f64;
        q2.push(
            q[k..j]
                .iter()
                .fold([0.0, 0.0], |a, p| [a[0] + p[0] / w, a[1] + p[1] / w]),
        );
        u2.push(u[k..j].iter().sum::<f64>() / w);
        let zs: Vec<f64> = z[k..j].iter().flatten().copied().collect();
        z2.push((!zs.is_empty()).then(|| zs.iter().sum::<f64>() / zs.len() as f64));
        k = j;
    }
    let (q, z) = (q2, z2);
    if q.len() < 20 {
        return Err(fail(format!(
            "lap {} has only {} distinct positions",
            found[chosen].lap,
            q.len()
        )));
    }

    // Along the lap: the distance travelled (by speed, or chord) first, then, three
    // times, the distance along the smoothed line.
    let m = q.len();
    let param = |c: &[[f64; 2]]| {
        let mut u = Vec::with_capacity(c.len());
        let mut s = 0.0;
        for k in 0..c.len() {
            u.push(s);
            s += chord(&c[k], &c[(k + 1) % c.len()]);
        }
        (u, s)
    };
    let (mut u, mut period) = (u2, total0);
    if period > super::MAX_LAP_LENGTH_M {
        return Err(TrackError::TooLong {
            length_m: period,
            max_m: super::MAX_LAP_LENGTH_M,
        });
    }
    if period < 200.0 || period < laps::MIN_LAP_M {
        return Err(fail(format!(
            "lap {} is {period:.0} m long: too short for a track",
            found[chosen].lap
        )));
    }
    let (qe, qn): (Vec<f64>, Vec<f64>) = q.iter().map(|p| (p[0], p[1])).unzip();
    let scatter = |at: &(Vec<f64>, Vec<f64>)| {
        (q.iter()
            .zip(at.0.iter().zip(&at.1))
            .map(|(p, (e, n))| (p[0] - e).powi(2) + (p[1] - n).powi(2))
            .sum::<f64>()
            / m as f64)
            .sqrt()
    };
    let pass = |u: &[f64], period: f64, sigma: f64| {
        (
            smooth::twiced(u, &qe, period, sigma, u),
            smooth::twiced(u, &qn, period, sigma, u),
        )
    };
    // A pilot pass at 6 m measures the scatter, which sets the scale (unless given).
    let pilot = pass(&u, period, 6.0_f64.max(1.5 * median_step));
    let sigma = match opts.smoothing_m {
        Some(s) => s,
        None => smoothing_for(scatter(&pilot) / std::f64::consts::SQRT_2, median_step),
    };
    let mut at_samples = pilot;
    for _ in 0..3 {
        at_samples = pass(&u, period, sigma);
        let c: Vec<[f64; 2]> = at_samples
            .0
            .iter()
            .zip(&at_samples.1)
            .map(|(e, n)| [*e, *n])
            .collect();
        (u, period) = param(&c);
    }
    if period > super::MAX_LAP_LENGTH_M {
        return Err(TrackError::TooLong {
            length_m: period,
            max_m: super::MAX_LAP_LENGTH_M,
        });
    }
    if period < 8.0 * sigma {
        return Err(fail(format!(
            "lap {} is {period:.0} m long: too short for a smoothing of {sigma:.1} m",
            found[chosen].lap
        )));
    }
    let scatter_m = scatter(&at_samples);

    // The smoothed line on a fine uniform grid of the parameter, its curvature and length.
    let grid_n = (period / 0.5).ceil() as usize;
    let grid: Vec<f64> = (0..grid_n)
        .map(|j| j as f64 * period / grid_n as f64)
        .collect();
    let ge = smooth::twiced(&u, &qe, period, sigma, &grid);
    let gn = smooth::twiced(&u, &qn, period, sigma, &grid);
    let gk = smooth::curvature(&ge, &gn);
    let (gs, length_m) = smooth::arc_length(&ge, &gn);
    let steps_out = ((length_m / opts.step_m).round() as usize).max(4);
    let ds = length_m / steps_out as f64;
    // Each node's parameter: where the grid's arc length reaches it.
    let node_u: Vec<f64> = (0..steps_out)
        .map(|i| {
            let s = i as f64 * ds;
            let j = gs.partition_point(|&x| x <= s).clamp(1, grid_n) - 1;
            let (s0, s1) = (gs[j], if j + 1 < grid_n { gs[j + 1] } else { length_m });
            let f = if s1 > s0 { (s - s0) / (s1 - s0) } else { 0.0 };
            grid[j] + f * period / grid_n as f64
        })
        .collect();
    let node =
        |v: &[f64]| -> Vec<f64> { node_u.iter().map(|&x| at_uniform(v, period, x)).collect() };
    let (e, n, k) = (node(&ge), node(&gn), node(&gk));
    let (elevation, elevation_report) = profile::elevation(&u, &z, period, &node_u, opts);

    // The geographic origin at the first node, and the plan about it.
    let to_lon_lat = |x: f64, y: f64| {
        [
            lon0 + (x / (EARTH_RADIUS_M * coslat)).to_degrees(),
            lat0 + (y / EARTH_RADIUS_M).to_degrees(),
        ]
    };
    let [olon, olat] = to_lon_lat(e[0], n[0]);
    let ocos = crate::math::cos(olat.to_radians());
    let local = |x: f64, y: f64| {
        let [lon, lat] = to_lon_lat(x, y);
        [
            (lon - olon).to_radians() * ocos * EARTH_RADIUS_M,
            (lat - olat).to_radians() * EARTH_RADIUS_M,
        ]
    };
    let report = FromLogReport {
        log: name.into(),
        lap: found[chosen].lap,
        laps_from: laps_from.into(),
        laps: found.clone(),
        samples: m,
        length_m,
        closing_gap_m,
        smoothing_m: sigma,
        scatter_m,
        elevation: elevation_report,
        columns,
    };
    let mut text = String::new();
    for line in report_text(&report).lines() {
        let _ = writeln!(text, "{NOTE_COMMENT} {line}");
    }
    let _ = writeln!(text, "{ORIGIN_COMMENT} {olon}, {olat}");
    text.push_str("distance_m,elevation_m,curvature_per_m,east_m,north_m\n");
    for i in 0..=steps_out {
        let j = i % steps_out;
        let [x, y] = if j == 0 {
            [0.0, 0.0]
        } else {
            local(e[j], n[j])
        };
        let _ = writeln!(text, "{},{},{},{x},{y}", i as f64 * ds, elevation[j], k[j]);
    }
    let track = Track::from_text(name, &text, &TrackOptions::default())?;
    Ok(FromLog {
        text,
        track,
        report,
    })
}

/// The report in words (also the notes at the head of the file written).
pub fn report_text(r: &FromLogReport) -> String {
    let mut s = format!(
        "made by Mileage Studio from the log {}, lap {} of {} found by its {} ({} samples): {:.1} m",
        r.log,
        r.lap,
        r.laps.len(),
        r.laps_from,
        r.samples,
        r.length_m
    );
    let _ = write!(
        s,
        "\nclosed: its ends were {:.1} m apart, the gap taken out linearly along the lap",
        r.closing_gap_m
    );
    let _ = write!(
        s,
        "\nsmoothed: twiced local-linear Gaussian of scale {:.1} m along the path (twicing puts back the curvature one pass takes off a corner; corners much shorter than {:.0} m are still rounded, their peak curvature lowered); the samples scatter {:.2} m (rms) about the line",
        r.smoothing_m, r.smoothing_m, r.scatter_m
    );
    let _ = write!(s, "\nelevation {}", r.elevation.words);
    if !r.columns.is_empty() {
        let _ = write!(s, "\nread from the log's file: {}", r.columns.join("; "));
    }
    s
}
