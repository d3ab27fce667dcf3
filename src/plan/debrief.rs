//! What the driver did (docs/model.md#what-the-driver-did): a logged attempt read against
//! the plan, lap by lap — where the motor went on and off against the plan's switch points
//! (metres early or late), the current held against the plan's, the time and speed against
//! the plan's at its checkpoints, and the energy per lap where the log has the motor's
//! power — in words first ("lap 3: motor on 30 m late 25 m after corner 7, 4.1 s behind at
//! 1654 m, 6.0 A more than planned"), then as figures.
//!
//! The log is read on a 1 m grid ([`MatchedLog::overlay`]); the motor counts as on where the
//! logged current is above a threshold (a third of the plan's weakest current, at least
//! 0.05 A), with gaps under 10 m closed and stretches under 5 m dropped as noise.

use super::landmark;
use super::lap_at::LapAt;
use super::recover::default_positions;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::log::matching::{MatchedLog, OverlayOptions};
use crate::sim::{LapStart, Simulator};
use crate::strategy::{Section, Strategy};
use crate::track::Track;
use serde::Serialize;

/// A switch closer than this to the plan (or than the log's spacing, if coarser) is on the
/// plan, m.
pub const SWITCH_WITHIN_M: f64 = 5.0;
/// A current closer than this to the plan's is as planned, A.
pub const CURRENT_WITHIN_A: f64 = 0.5;

/// Motor-on gaps shorter than this are closed, m.
pub const GAP_M: usize = 10;
/// Motor-on stretches shorter than this are noise, m.
pub const SHORTEST_M: usize = 5;

/// One switch of the plan against the log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Switch {
    /// `motor on` or `coast`.
    pub kind: &'static str,
    /// The plan's place, m.
    pub plan_m: f64,
    /// Where the log switched, m (None: no switch found within 100 m).
    pub logged_m: Option<f64>,
    /// Logged − planned, m (positive: late).
    pub late_m: Option<f64>,
    /// The landmark at the plan's place.
    pub landmark: String,
}

/// One motoring section of the plan against the log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Held {
    /// The section's start and end, m.
    pub start_m: f64,
    /// See [`Held::start_m`].
    pub end_m: f64,
    /// The plan's mean current over it, A.
    pub plan_current_a: f64,
    /// The logged mean current where the motor was on in it, A.
    pub logged_current_a: Option<f64>,
}

/// Time and speed at a checkpoint against the plan's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gap {
    /// Where, m.
    pub position_m: f64,
    /// The landmark there.
    pub landmark: String,
    /// The plan's time there, s from the lap line.
    pub plan_time_s: f64,
    /// The log's, s.
    pub logged_time_s: Option<f64>,
    /// Logged − planned, s (positive: behind).
    pub behind_s: Option<f64>,
    /// The plan's speed there, km/h.
    pub plan_speed_kmh: f64,
    /// The log's, km/h.
    pub logged_speed_kmh: Option<f64>,
}

/// One logged lap against the plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapDebrief {
    /// The lap, counted from 1 as the log's laps are shown.
    pub lap: usize,
    /// Which of the plan's laps it is read against.
    pub plan_lap: String,
    /// The switches.
    pub switches: Vec<Switch>,
    /// The sections' currents.
    pub held: Vec<Held>,
    /// The checkpoints.
    pub gaps: Vec<Gap>,
    /// The log's median distance between samples while moving, m: a switch is placed no
    /// closer than this, so a switch off by less is not called early or late.
    pub resolution_m: f64,
    /// The lap's motor energy from the log's power channel (or its voltage × current), J
    /// (None without either).
    pub logged_energy_j: Option<f64>,
    /// The lap in words.
    pub words: String,
}

/// The logged attempt against the plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Debrief {
    /// The log's name.
    pub log: String,
    /// The complete laps, read against the plan.
    pub laps: Vec<LapDebrief>,
    /// The current above which the motor counts as on, A.
    pub on_threshold_a: f64,
}

/// The plan's lap for a logged lap: the strategy, how its lap starts, and its label.
struct PlanLap {
    strategy: Strategy,
    start: LapStart,
    label: &'static str,
}

/// The logged attempt `log` (matched onto `track`) against `design`'s plan. Needs a logged
/// current; laps that are not complete are left out.
pub fn debrief(design: &Design, track: &Track, log: &MatchedLog) -> Result<Debrief, Error> {
    let mut sim = Simulator::new(design, track)?;
    let l = track.length_m;
    let n = l.floor() as usize;
    let grid: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
    let corners = track.summary().corners;
    let stops = &design.event.stops_m;
    let place = |p: f64| landmark(p, &corners, stops, l);
    let repeated = design.strategy.clone();
    sim.check_strategy(&repeated)?;
    let flying = sim.flying_laps();
    let first = design
        .first_lap_strategy
        .clone()
        .unwrap_or_else(|| repeated.clone());
    sim.check_strategy(&first)?;
    let weakest = repeated
        .sections
        .iter()
        .chain(&first.sections)
        .filter_map(|s| match *s {
            Section::Motor {
                current_a,
                current_end_a,
                ..
            } => Some(current_a.min(current_end_a.unwrap_or(current_a))),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    let threshold = if weakest.is_finite() {
        (weakest / 3.0).max(0.05)
    } else {
        0.05
    };
    let mut laps = Vec::new();
    let opts = OverlayOptions::default();
    for lm in log.report.laps.iter().filter(|m| m.complete) {
        let o = log.overlay(lm.lap, &grid, &opts);
        let Some(current) = o.current_a.as_ref() else {
            return Err(DesignError::invalid(
                "log",
                "the log has no motor current, so where the driver switched cannot be read from it: log the motor current (a column named Current or Amps)",
            ));
        };
        // The plan's lap: a flying design's lap from rest (the log's first lap, passing the
        // line slowly) is its first lap; every other lap is the repeated one.
        let at_line = o.speed_kmh.iter().copied().find(|v| v.is_finite());
        let pl = if flying && at_line.is_some_and(|v| v >= 5.0) {
            PlanLap {
                start: LapStart {
                    speed_mps: sim.flying_start(&repeated),
                    pack: None,
                },
                strategy: repeated.clone(),
                label: "the repeated (flying) lap",
            }
        } else if flying {
            PlanLap {
                strategy: first.clone(),
                start: LapStart::default(),
                label: "lap 1 (from rest)",
            }
        } else {
            PlanLap {
                strategy: repeated.clone(),
                start: LapStart::default(),
                label: "every lap (from rest)",
            }
        };
        let planned = sim.simulate_from(&pl.strategy, true, pl.start);
        let lap_at = LapAt::of(&planned)?;
        let plan_at = |p: f64| lap_at.at(p);
        let runs = on_runs(current, threshold);
        let stints = stints(&pl.strategy);
        let mut switches = Vec::new();
        for &(a, b) in &stints {
            let nearest = |x: f64, pick: fn(&(usize, usize)) -> usize| {
                runs.iter()
                    .map(|r| pick(r) as f64)
                    .filter(|y| (y - x).abs() <= 100.0)
                    .min_by(|p, q| (p - x).abs().total_cmp(&(q - x).abs()))
            };
            let on = nearest(a, |r| r.0);
            switches.push(Switch {
                kind: "motor on",
                plan_m: a,
                logged_m: on,
                late_m: on.map(|y| y - a),
                landmark: place(a),
            });
            if b < l - 5.0 {
                let off = nearest(b, |r| r.1);
                switches.push(Switch {
                    kind: "coast",
                    plan_m: b,
                    logged_m: off,
                    late_m: off.map(|y| y - b),
                    landmark: place(b),
                });
            }
        }
        let held = pl
            .strategy
            .sections
            .iter()
            .filter_map(|s| match *s {
                Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } => {
                    let (a, b) = (start_m, start_m + length_m);
                    let vals: Vec<f64> = (a.floor() as usize..(b.ceil() as usize).min(n))
                        .map(|i| current[i])
                        .filter(|c| c.is_finite() && *c > threshold)
                        .collect();
                    Some(Held {
                        start_m: a,
                        end_m: b,
                        plan_current_a: 0.5 * (current_a + current_end_a.unwrap_or(current_a)),
                        logged_current_a: (!vals.is_empty())
                            .then(|| vals.iter().sum::<f64>() / vals.len() as f64),
                    })
                }
                _ => None,
            })
            .collect::<Vec<_>>();
        let gaps: Vec<Gap> = default_positions(l)
            .into_iter()
            .map(|p| {
                let (t, v) = plan_at(p);
                let i = (p.floor() as usize).min(n.saturating_sub(1));
                let lt = o.time_s.get(i).copied().filter(|x| x.is_finite());
                let lv = o.speed_kmh.get(i).copied().filter(|x| x.is_finite());
                Gap {
                    position_m: p,
                    landmark: place(p),
                    plan_time_s: t,
                    logged_time_s: lt,
                    behind_s: lt.map(|x| x - t),
                    plan_speed_kmh: v,
                    logged_speed_kmh: lv,
                }
            })
            .collect();
        let energy = lap_energy(log, lm.lap);
        let resolution = spacing(log, lm.lap);
        let words = lap_words(
            lm.lap + 1,
            &switches,
            &held,
            &gaps,
            resolution.max(SWITCH_WITHIN_M),
        );
        laps.push(LapDebrief {
            lap: lm.lap + 1,
            plan_lap: pl.label.to_string(),
            switches,
            held,
            gaps,
            resolution_m: resolution,
            logged_energy_j: energy,
            words,
        });
    }
    if laps.is_empty() {
        return Err(DesignError::invalid(
            "log",
            "the log has no complete lap to read against the plan (a lap must cover 95 % of the track)",
        ));
    }
    Ok(Debrief {
        log: log.report.log.clone(),
        laps,
        on_threshold_a: threshold,
    })
}

/// The stretches where the motor is on, as (start, end) node indices (end exclusive):
/// current above `threshold`, gaps under [`GAP_M`] closed, stretches under [`SHORTEST_M`]
/// dropped. A stretch's start is the first metre on; its end the first metre off.
fn on_runs(current: &[f64], threshold: f64) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = None;
    for (i, c) in current.iter().enumerate() {
        let on = c.is_finite() && *c > threshold;
        match (on, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                runs.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        runs.push((s, current.len()));
    }
    let mut merged: Vec<(usize, usize)> = Vec::new();
    for r in runs {
        match merged.last_mut() {
            Some(last) if r.0 - last.1 < GAP_M => last.1 = r.1,
            _ => merged.push(r),
        }
    }
    merged.retain(|r| r.1 - r.0 >= SHORTEST_M);
    merged
}

/// The plan's motor-on stretches: touching motor sections joined, (start, end) m.
fn stints(s: &Strategy) -> Vec<(f64, f64)> {
    let mut m: Vec<(f64, f64)> = s
        .sections
        .iter()
        .filter_map(|s| match *s {
            Section::Motor {
                start_m, length_m, ..
            } => Some((start_m, start_m + length_m)),
            _ => None,
        })
        .collect();
    m.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for r in m {
        match out.last_mut() {
            Some(last) if r.0 <= last.1 + 0.5 => last.1 = last.1.max(r.1),
            _ => out.push(r),
        }
    }
    out
}

/// The median distance between the lap's samples while moving (above 1 m/s), m.
fn spacing(log: &MatchedLog, lap: usize) -> f64 {
    let s: Vec<&crate::log::matching::MatchedSample> =
        log.samples.iter().filter(|m| m.lap == lap).collect();
    let mut d: Vec<f64> = s
        .windows(2)
        .filter(|w| w[0].speed_mps > 1.0 && w[1].speed_mps > 1.0)
        .map(|w| w[1].distance_m - w[0].distance_m)
        .collect();
    d.sort_by(f64::total_cmp);
    crate::log::matching::percentile(&d, 50.0).unwrap_or(0.0)
}

/// The lap's motor energy from the log's power channel, J: the trapezoid rule over its
/// samples in time.
fn lap_energy(log: &MatchedLog, lap: usize) -> Option<f64> {
    let s: Vec<(f64, f64)> = log
        .samples
        .iter()
        .filter(|m| m.lap == lap)
        .map(|m| Some((m.time_s, m.power_w?)))
        .collect::<Option<Vec<_>>>()?;
    if s.len() < 2 {
        return None;
    }
    Some(
        s.windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
            .sum(),
    )
}

/// One thing the driver did differently, at its place on the lap (for the map).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mark {
    /// Where it happened, m from the lap line (a switch: where the log switched).
    pub position_m: f64,
    /// Where the plan has it, m (a switch's; none for a current, which has no one place).
    pub plan_m: Option<f64>,
    /// In words: "motor on 29 m late", "3.0 A more".
    pub label: String,
}

impl LapDebrief {
    /// What the lap's words name, each at its place: every switch more than 5 m (or the
    /// log's spacing) off the plan, every section's current more than 0.5 A off.
    pub fn marks(&self) -> Vec<Mark> {
        let within = self.resolution_m.max(SWITCH_WITHIN_M);
        let mut out: Vec<Mark> = self
            .switches
            .iter()
            .filter_map(|s| match (s.logged_m, s.late_m) {
                (Some(at), Some(d)) if d.abs() > within => Some(Mark {
                    position_m: at,
                    plan_m: Some(s.plan_m),
                    label: format!(
                        "{} {:.0} m {}",
                        s.kind,
                        d.abs(),
                        if d > 0.0 { "late" } else { "early" }
                    ),
                }),
                _ => None,
            })
            .collect();
        out.extend(self.held.iter().filter_map(|h| {
            let d = h.logged_current_a? - h.plan_current_a;
            (d.abs() > CURRENT_WITHIN_A).then(|| Mark {
                position_m: 0.5 * (h.start_m + h.end_m),
                plan_m: None,
                label: format!("{:.1} A {}", d.abs(), if d > 0.0 { "more" } else { "less" }),
            })
        }));
        out.sort_by(|a, b| a.position_m.total_cmp(&b.position_m));
        out
    }
}

/// A lap in words: the switches more than `within_m` off (5 m, or the log's spacing if
/// coarser), the currents more than 0.5 A off, the time at the last checkpoint.
fn lap_words(
    lap: usize,
    switches: &[Switch],
    held: &[Held],
    gaps: &[Gap],
    within_m: f64,
) -> String {
    let mut parts = Vec::new();
    for s in switches {
        match s.late_m {
            Some(d) if d.abs() > within_m => parts.push(format!(
                "{} {:.0} m {} {}",
                s.kind,
                d.abs(),
                if d > 0.0 { "late" } else { "early" },
                s.landmark
            )),
            None => parts.push(format!(
                "no {} found near {:.0} m ({})",
                s.kind, s.plan_m, s.landmark
            )),
            _ => {}
        }
    }
    for h in held {
        if let Some(c) = h.logged_current_a {
            let d = c - h.plan_current_a;
            if d.abs() > CURRENT_WITHIN_A {
                parts.push(format!(
                    "{:.1} A {} than planned from {:.0} m",
                    d.abs(),
                    if d > 0.0 { "more" } else { "less" },
                    h.start_m
                ));
            }
        }
    }
    if let Some(g) = gaps.iter().rev().find(|g| g.behind_s.is_some()) {
        let b = g.behind_s.unwrap_or(0.0);
        parts.push(if b.abs() < 0.5 {
            format!("on the plan's time at {:.0} m", g.position_m)
        } else {
            format!(
                "{:.1} s {} at {:.0} m",
                b.abs(),
                if b > 0.0 { "behind" } else { "ahead" },
                g.position_m
            )
        });
    }
    if parts.len() == 1 {
        format!("lap {lap}: driven as planned, {}", parts[0])
    } else {
        format!("lap {lap}: {}", parts.join(", "))
    }
}
