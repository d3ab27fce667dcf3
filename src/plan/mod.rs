//! The driver plan (docs/model.md#the-driver-plan): a strategy turned into what a driver does
//! and where — *motor on at 34 A*, *ramp to 22 A*, *coast*, *brake for the stop* — each at
//! its distance from the lap line, beside the nearest landmark the track knows (the lap
//! line, a stop, a corner with its number and direction, else the 100 m board), with the
//! speed and the elapsed time the simulated lap has there, so that the driver can check
//! the plan against the dashboard. A design whose laps are flying gets two plans: the first
//! lap from rest on the grid (its first-lap strategy, else its strategy) and the repeated
//! flying lap; a design whose every lap starts at rest gets one.

pub mod debrief;
mod html;
mod lap_at;
pub mod recover;

pub use debrief::{debrief, Debrief};
pub use html::{map_svg, plan_html, plan_html_linked, PLAN_STYLE};
pub use recover::{Checkpoint, Recovery};

use crate::design::Design;
use crate::error::Error;
use crate::sim::{LapResult, LapStart, Simulator};
use crate::strategy::{Section, Strategy};
use crate::track::{Corner, Track};
use lap_at::LapAt;
use serde::Serialize;

/// One thing the driver does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Action {
    /// Where, m from the lap line.
    pub position_m: f64,
    /// What: `motor on`, `coast` or `brake`.
    pub kind: &'static str,
    /// The current to set, A (motor on; at the section's start when it ramps).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current_a: Option<f64>,
    /// The current to ramp to by the section's end, A (a ramping section).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub current_end_a: Option<f64>,
    /// The nearest landmark, in words (`12 m before corner 2 (left)`).
    pub landmark: String,
    /// The simulated lap's speed there, km/h.
    pub expected_speed_kmh: f64,
    /// The simulated lap's time there, s from the lap line.
    pub expected_time_s: f64,
    /// The action in words, as printed.
    pub text: String,
}

/// The plan for one lap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapPlan {
    /// Which lap: `every lap`, `lap 1 (from the grid)`, `laps 2 to N (flying)` or, with a
    /// last-lap strategy, `lap N, the last (to the finish)`.
    pub lap: String,
    /// The actions in lap order.
    pub actions: Vec<Action>,
    /// The simulated lap's time, s.
    pub lap_time_s: f64,
    /// Its speed at the lap line at the start, km/h.
    pub start_kmh: f64,
    /// Whether the simulated lap is valid (a flying design's laps: every rule but the
    /// per-lap time limit, which the attempt's total replaces).
    pub feasible: bool,
}

/// The driver plan of a design on a track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriverPlan {
    /// The design, by its description's first clause.
    pub design: String,
    /// The track's name.
    pub track: String,
    /// One plan per kind of lap.
    pub laps: Vec<LapPlan>,
    /// Ahead or behind: the repeated lap re-planned from its checkpoints for a car some
    /// seconds off the plan there ([`with_checkpoints`]; empty until asked for).
    pub checkpoints: Vec<Checkpoint>,
    /// What following the drivable version of the strategy costs against the free
    /// optimum, % of its energy (when the plan is of the drivable version).
    pub drivability_cost_pct: Option<f64>,
    /// What the driver did: a logged attempt read against the plan ([`debrief()`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub debrief: Option<Debrief>,
    /// Why a loaded log could not be read against the plan, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub debrief_error: Option<String>,
    /// The track's outline for the sheet's map (not in the JSON).
    #[serde(skip)]
    pub outline: Outline,
}

/// The track's outline for a map: east and north at even steps along the lap.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outline {
    /// (east, north), m, every `step_m` from the lap line, the last at the lap's end.
    pub points: Vec<[f64; 2]>,
    /// The distance between points, m.
    pub step_m: f64,
    /// Whether north is up (a track with map coordinates; else only the shape is known).
    pub oriented: bool,
}

impl Outline {
    /// The outline of `track` in at most about 400 points.
    pub fn of(track: &Track) -> Outline {
        let n = track.steps();
        let every = n.div_ceil(400).max(1);
        let mut points: Vec<[f64; 2]> = (0..=n)
            .step_by(every)
            .map(|i| [track.east_m[i], track.north_m[i]])
            .collect();
        if n % every != 0 {
            points.push([track.east_m[n], track.north_m[n]]);
        }
        Outline {
            points,
            step_m: every as f64 * track.step_m,
            oriented: track.plan_oriented,
        }
    }

    /// The place `p` m from the lap line on the outline.
    pub fn at(&self, p: f64) -> [f64; 2] {
        let k = self.points.len();
        if k == 0 || self.step_m <= 0.0 {
            return [0.0, 0.0];
        }
        let f = (p / self.step_m).max(0.0);
        let i = (f.floor() as usize).min(k - 1);
        let j = (i + 1).min(k - 1);
        let t = (f - i as f64).clamp(0.0, 1.0);
        let (a, b) = (self.points[i], self.points[j]);
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    }
}

/// `p` with the ahead-or-behind table of the design's repeated lap: a re-plan of the rest
/// of the lap from each checkpoint at `positions` (m) for each offset in `offsets_s` (s
/// behind; negative: ahead), see [`recover`].
pub fn with_checkpoints(
    mut p: DriverPlan,
    design: &Design,
    track: &Track,
    positions: &[f64],
    offsets_s: &[f64],
) -> Result<DriverPlan, Error> {
    let mut sim = Simulator::new(design, track)?;
    let s = &design.strategy;
    sim.check_strategy(s)?;
    let start = if sim.flying_laps() {
        LapStart {
            speed_mps: sim.flying_start(s),
            pack: None,
        }
    } else {
        LapStart::default()
    };
    let result = sim.simulate_from(s, true, start);
    let lap = recover::PlannedLap {
        strategy: s,
        start,
        result: &result,
    };
    p.checkpoints = recover::checkpoints(design, track, &lap, positions, offsets_s)?;
    Ok(p)
}

/// The driver plan of `design` on `track` with the design's strategies.
pub fn plan(design: &Design, track: &Track) -> Result<DriverPlan, Error> {
    let mut sim = Simulator::new(design, track)?;
    let corners = track.summary().corners;
    let stops = design.event.stops_m.clone();
    // A flying design's laps are judged as the attempt judges them: against its total
    // time, not the per-lap limit.
    let attempt_lap = sim.flying_laps();
    let lap = |s: &Strategy, label: String, r: LapResult| {
        lap_plan(s, &r, &corners, &stops, track.length_m, label, attempt_lap)
    };
    let repeated = &design.strategy;
    sim.check_strategy(repeated)?;
    let mut laps = Vec::new();
    if sim.flying_laps() {
        let first = design.first_lap_strategy.as_ref().unwrap_or(repeated);
        sim.check_strategy(first)?;
        let r1 = sim.simulate_from(first, true, LapStart::default());
        laps.push(lap(first, "lap 1 (from rest on the grid)".into(), r1)?);
        let n = design.event.laps.max(2);
        let r = sim.simulate(repeated, true);
        match &design.last_lap_strategy {
            // The last lap as the attempt drives it: from the speed and the pack the laps
            // before it leave.
            Some(last) => {
                sim.check_strategy(last)?;
                if n > 2 {
                    let between = format!("laps 2 to {} (flying)", n - 1);
                    laps.push(lap(repeated, between, r)?);
                }
                let rl = sim
                    .attempt_laps(first, repeated, Some(last), Some(n))
                    .pop()
                    .filter(|l| l.trace.is_some())
                    .ok_or_else(|| {
                        Error::Design(crate::error::DesignError::Field {
                            field: "last_lap_strategy".into(),
                            message: "the attempt does not reach its last lap: an earlier lap does not finish".into(),
                        })
                    })?;
                laps.push(lap(last, format!("lap {n}, the last (to the finish)"), rl)?);
            }
            None => laps.push(lap(repeated, format!("laps 2 to {n} (flying)"), r)?),
        }
    } else {
        let r = sim.simulate(repeated, true);
        laps.push(lap(repeated, "every lap (from rest)".into(), r)?);
    }
    // The description's first clause names the design.
    let name = design
        .description
        .split([':', '.'])
        .next()
        .unwrap_or_default()
        .trim()
        .to_string();
    Ok(DriverPlan {
        design: name,
        track: track.name.clone(),
        laps,
        checkpoints: Vec::new(),
        drivability_cost_pct: None,
        debrief: None,
        debrief_error: None,
        outline: Outline::of(track),
    })
}

/// The actions of one lap from its strategy and its simulated lap (with its trace).
fn lap_plan(
    s: &Strategy,
    r: &LapResult,
    corners: &[Corner],
    stops: &[f64],
    length_m: f64,
    lap: String,
    attempt_lap: bool,
) -> Result<LapPlan, Error> {
    let lap_at = LapAt::of(r)?;
    let mut sections: Vec<&Section> = s.sections.iter().collect();
    sections.sort_by(|a, b| a.start_m().total_cmp(&b.start_m()));
    let mut actions = Vec::new();
    let mut push = |p: f64, kind: &'static str, a: Option<f64>, b: Option<f64>| {
        let (time, speed) = lap_at.at(p);
        let landmark = landmark(p, corners, stops, length_m);
        let what = match (kind, a, b) {
            ("motor on", Some(a), Some(b)) => format!("motor on at {a:.1} A, ramp to {b:.1} A"),
            ("motor on", Some(a), None) => format!("motor on at {a:.1} A"),
            ("brake", ..) => "brake for the stop".to_string(),
            _ => "coast (motor off)".to_string(),
        };
        actions.push(Action {
            position_m: p,
            kind,
            current_a: a,
            current_end_a: b,
            text: format!(
                "{p:>6.0} m  {what:<34} {landmark}; expect {speed:.1} km/h at {time:.1} s"
            ),
            landmark,
            expected_speed_kmh: speed,
            expected_time_s: time,
        });
    };
    for (k, sec) in sections.iter().enumerate() {
        match sec {
            Section::Motor {
                start_m,
                length_m: len,
                current_a,
                current_end_a,
            } => {
                push(*start_m, "motor on", Some(*current_a), *current_end_a);
                let end = start_m + len;
                // Coast from the section's end unless the next section starts there.
                let next = sections.get(k + 1).map(|n| n.start_m());
                if end < length_m - 5.0 && next.is_none_or(|n| n > end + 0.5) {
                    push(end, "coast", None, None);
                }
            }
            Section::Brake { start_m } => push(*start_m, "brake", None, None),
        }
    }
    Ok(LapPlan {
        lap,
        actions,
        lap_time_s: r.lap_time_s,
        start_kmh: r.lap_start_kmh,
        feasible: if attempt_lap {
            r.completed
                && r.violations
                    .iter()
                    .all(|v| matches!(v, crate::sim::Violation::LapTime { .. }))
        } else {
            r.feasible
        },
    })
}

/// The nearest landmark to `p` in words: the lap line or a stop within 30 m, a corner
/// (before it, in it or after it within 60 m), else the 100 m board before it.
pub(crate) fn landmark(p: f64, corners: &[Corner], stops: &[f64], length_m: f64) -> String {
    let near_line = p.min(length_m - p);
    if near_line <= 30.0 {
        return if near_line < 2.0 {
            "at the lap line".to_string()
        } else if p < length_m / 2.0 {
            format!("{near_line:.0} m after the lap line")
        } else {
            format!("{near_line:.0} m before the lap line")
        };
    }
    if let Some(s) = stops
        .iter()
        .filter(|s| **s > 0.0)
        .find(|s| (p - **s).abs() <= 30.0)
    {
        let d = p - s;
        return if d.abs() < 2.0 {
            "at the stop".to_string()
        } else if d < 0.0 {
            format!("{:.0} m before the stop", -d)
        } else {
            format!("{d:.0} m after the stop")
        };
    }
    let name =
        |k: usize, c: &Corner| format!("corner {} ({}, R {:.0} m)", k + 1, c.hand, c.min_radius_m);
    for (k, c) in corners.iter().enumerate() {
        if p >= c.start_m && p <= c.end_m {
            return format!("in {}", name(k, c));
        }
    }
    let before = corners
        .iter()
        .enumerate()
        .filter(|(_, c)| c.start_m > p && c.start_m - p <= 60.0)
        .min_by(|a, b| a.1.start_m.total_cmp(&b.1.start_m));
    if let Some((k, c)) = before {
        return format!("{:.0} m before {}", c.start_m - p, name(k, c));
    }
    let after = corners
        .iter()
        .enumerate()
        .filter(|(_, c)| c.end_m < p && p - c.end_m <= 60.0)
        .max_by(|a, b| a.1.end_m.total_cmp(&b.1.end_m));
    if let Some((k, c)) = after {
        return format!("{:.0} m after {}", p - c.end_m, name(k, c));
    }
    let board = (p / 100.0).floor() * 100.0;
    format!("{:.0} m past the {board:.0} m board", p - board)
}

/// The plan as printed: a block per lap, an action per line.
pub fn plan_text(p: &DriverPlan) -> String {
    let mut s = format!("driver plan: {} on {}\n", p.design, p.track);
    for l in &p.laps {
        s.push_str(&format!(
            "\n{} — {:.1} s, from {:.1} km/h at the lap line{}\n",
            l.lap,
            l.lap_time_s,
            l.start_kmh,
            if l.feasible {
                ""
            } else {
                " (this lap is not valid as simulated: check it in the studio)"
            }
        ));
        for (k, a) in l.actions.iter().enumerate() {
            s.push_str(&format!("{:>3}. {}\n", k + 1, a.text));
        }
    }
    if let Some(c) = p.drivability_cost_pct {
        s.push_str(&format!(
            "\nthis is the drivable version of the strategy: {}\n",
            crate::optimize::drivable::cost_words(c)
        ));
    }
    if !p.checkpoints.is_empty() {
        s.push_str("\nahead or behind at a checkpoint (the rest of the lap re-planned to finish when the plan does):\n");
        for c in &p.checkpoints {
            s.push_str(&format!(
                "\n{:.0} m, {}: the plan passes at {:.1} s and {:.1} km/h\n",
                c.position_m, c.landmark, c.expected_time_s, c.expected_speed_kmh
            ));
            for r in &c.cases {
                s.push_str(&format!("  {}: {}", offset_words(r.behind_s), r.change));
                if r.possible {
                    s.push_str(&format!(" (energy {:+.1} %)", r.energy_change_pct));
                }
                s.push('\n');
                for d in &r.details {
                    s.push_str(&format!("      {d}\n"));
                }
            }
        }
    }
    s
}

/// The debrief as printed: a line per lap in words, then its figures.
pub fn debrief_text(d: &Debrief) -> String {
    let mut s = format!(
        "\nwhat the driver did ({}, the motor counted on above {:.2} A):\n",
        d.log, d.on_threshold_a
    );
    for l in &d.laps {
        s.push_str(&format!(
            "\n{} (against {}; the log places a switch to within {:.0} m)\n",
            l.words,
            l.plan_lap,
            l.resolution_m.max(5.0)
        ));
        for w in &l.switches {
            let got = match (w.logged_m, w.late_m) {
                (Some(x), Some(d)) => format!("at {x:.0} m ({d:+.0} m)"),
                _ => "not found within 100 m".to_string(),
            };
            s.push_str(&format!(
                "  {:<9} plan {:>5.0} m, {}: {got}\n",
                w.kind, w.plan_m, w.landmark
            ));
        }
        for h in &l.held {
            let got = h
                .logged_current_a
                .map_or("no current logged".to_string(), |c| {
                    format!("{c:.1} A held")
                });
            s.push_str(&format!(
                "  {:>5.0}–{:.0} m: plan {:.1} A, {got}\n",
                h.start_m, h.end_m, h.plan_current_a
            ));
        }
        for g in &l.gaps {
            let got = match (g.logged_time_s, g.behind_s, g.logged_speed_kmh) {
                (Some(t), Some(b), Some(v)) => format!("{t:.1} s ({b:+.1} s), {v:.1} km/h"),
                _ => "not covered by the log".to_string(),
            };
            s.push_str(&format!(
                "  at {:.0} m: plan {:.1} s, {:.1} km/h; logged {got}\n",
                g.position_m, g.plan_time_s, g.plan_speed_kmh
            ));
        }
        if let Some(e) = l.logged_energy_j {
            s.push_str(&format!(
                "  motor energy logged: {:.0} J ({:.3} Wh)\n",
                e,
                e / 3600.0
            ));
        }
    }
    s
}

/// "5 s behind", "5 s ahead".
pub fn offset_words(behind_s: f64) -> String {
    if behind_s >= 0.0 {
        format!("{behind_s:.0} s behind")
    } else {
        format!("{:.0} s ahead", -behind_s)
    }
}
