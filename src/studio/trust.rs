//! What makes a result trustworthy on the page, in words: whether a lap's score counts
//! (and if not, what is wrong with it), what changed in a design since an optimiser run
//! started from it, the rules each built-in track is run under, and how the current lap
//! compares with a pinned baseline. Pure functions over the core's types; the studio
//! ([`super::Studio`]) holds the state they are applied to.

use super::optimiser::{apply_result, OptimiserResult};
use super::{no_lap, Baseline, ResultRow, Studio};
use crate::design::{Design, EventRules};
use crate::error::Error;
use crate::fields;
use crate::sim::{LapResult, Violation};
use crate::sim::{Simulator, Trace};
use serde::Serialize;

/// Whether a lap's score counts and what the page shows where the score is.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapVerdict {
    /// The lap finished within every rule: its score counts.
    pub valid: bool,
    /// The score (`312.4 km/m³`) for a valid lap, else what is wrong in words
    /// (`No valid lap: the car stops at 865 m — add a motoring section before it`).
    pub text: String,
}

/// The verdict on a lap: its score when it finished with no violation, else the most
/// telling problem in words (a stop before the end first, then the lap time, then a
/// missed stop, then any other rule broken), with how many more there are.
pub fn lap_verdict(r: &LapResult) -> LapVerdict {
    if r.feasible && r.completed {
        return LapVerdict {
            valid: true,
            text: format!("{:.1} {}", r.score, r.score_unit),
        };
    }
    LapVerdict {
        valid: false,
        text: format!("No valid lap: {}", problem_text(r)),
    }
}

/// The most telling problem of an invalid lap, in words (no "No valid lap" prefix).
pub fn problem_text(r: &LapResult) -> String {
    let v = &r.violations;
    let stop = v.iter().find_map(|x| match *x {
        Violation::Stall { at_m } => Some((at_m, false)),
        Violation::CannotStart { at_m } => Some((at_m, true)),
        _ => None,
    });
    let main = if let Some((at_m, at_rest)) = stop {
        if at_rest {
            format!(
                "the car is at rest at {at_m:.0} m with nothing to drive it on — start a motoring section there"
            )
        } else {
            format!("the car stops at {at_m:.0} m — add a motoring section before it")
        }
    } else if !r.completed {
        format!(
            "the car stops at {:.0} m — add a motoring section before it",
            r.distance_m
        )
    } else if let Some((t, limit)) = v.iter().find_map(|x| match *x {
        Violation::LapTime { time_s, limit_s } => Some((time_s, limit_s)),
        _ => None,
    }) {
        format!(
            "lap {t:.0} s, {:.0} s over the {limit:.1} s limit — motor more, or earlier",
            t - limit
        )
    } else if let Some((at_m, kmh)) = v.iter().find_map(|x| match *x {
        Violation::MissedStop { at_m, speed_kmh } => Some((at_m, speed_kmh)),
        _ => None,
    }) {
        format!("the stop at {at_m:.0} m is passed at {kmh:.1} km/h — end a braking section there")
    } else if let Some(first) = v.first() {
        first.to_string()
    } else {
        "the lap breaks a rule".to_string()
    };
    let more = v.len().saturating_sub(1);
    match more {
        0 => main,
        1 => format!("{main} (and 1 more problem, listed below)"),
        n => format!("{main} (and {n} more problems, listed below)"),
    }
}

/// What differs between the design an optimiser run started from and the design now,
/// in words, one line each (`drag coefficient 0.3 → 0.35`, `track silesia-ring-2025 →
/// synthetic-london-2016`). The strategy is left out: it is what the optimiser searches.
pub fn design_changes(
    started: &Design,
    started_track: &str,
    now: &Design,
    now_track: &str,
) -> Vec<String> {
    let mut out = Vec::new();
    if started_track != now_track {
        out.push(format!("track {started_track} → {now_track}"));
    }
    let (mut a, b) = (started.clone(), now.clone());
    a.strategy = b.strategy.clone();
    if a == b {
        return out;
    }
    let before = fields::field_views(&a);
    let after = fields::field_views(&b);
    for f in &after {
        match before.iter().find(|g| g.key == f.key) {
            Some(g) if g.value.to_bits() != f.value.to_bits() => {
                let unit = if f.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", f.unit)
                };
                out.push(format!("{} {} → {}{unit}", f.label, g.value, f.value));
            }
            _ => {}
        }
    }
    if a.motor != b.motor {
        out.push("motor".into());
    }
    if a.fuel_cell != b.fuel_cell {
        out.push("fuel cell".into());
    }
    a.provenance = b.provenance.clone();
    if out.is_empty() && a != b {
        out.push("design file".into());
    }
    out
}

/// The message when an optimiser's result was found for another design than the one now
/// on the page: what changed, and what to do.
pub fn stale_text(changes: &[String]) -> String {
    format!(
        "The design changed since this optimiser run started ({}): its strategy was found for the old design. Re-run the optimiser for the current design.",
        changes.join(", ")
    )
}

/// The rules in force in words, with where they come from.
pub fn rules_text(rules: &EventRules, source: &str) -> String {
    let stops: Vec<String> = rules.stops_m.iter().map(|s| format!("{s:.0} m")).collect();
    let margin = if rules.lap_time_margin_s > 0.0 {
        format!(
            " The optimiser and the bound aim at {:.1} s, keeping a {:.1} s margin below the limit for the driver.",
            rules.target_time_s(),
            rules.lap_time_margin_s
        )
    } else {
        " The optimiser aims at the limit itself (no margin kept).".to_string()
    };
    format!(
        "Rules on this track: lap-time limit {:.1} s, {} laps, stops at {}; source: {source}.{margin} Edit them under Event rules.",
        rules.lap_time_limit_s,
        rules.laps,
        stops.join(", ")
    )
}

/// The current lap against a pinned baseline, as result rows: Δ score, Δ lap time and Δ
/// hydrogen (current − baseline). A difference of scores needs both laps valid; the rows
/// say so otherwise.
pub fn baseline_rows(base: &LapResult, now: &LapResult) -> Vec<ResultRow> {
    let row = |key, text: String| ResultRow {
        key,
        text,
        big: false,
        invalid: false,
    };
    let (bv, nv) = (lap_verdict(base).valid, lap_verdict(now).valid);
    let score = match (bv, nv) {
        (true, true) => {
            let d = now.km_per_m3 - base.km_per_m3;
            format!(
                "{d:+.1} km/m³ ({:+.1} %) against {:.1} km/m³",
                100.0 * d / base.km_per_m3,
                base.km_per_m3
            )
        }
        (false, true) => "none: the baseline's lap is not valid".into(),
        (_, false) => "none: this lap is not valid".into(),
    };
    let mut rows = vec![
        row("Δ score", score),
        row(
            "Δ lap time",
            format!(
                "{:+.1} s against {:.1} s",
                now.lap_time_s - base.lap_time_s,
                base.lap_time_s
            ),
        ),
        row(
            "Δ hydrogen",
            format!(
                "{:+.3} g/lap against {:.3} g/lap",
                (now.hydrogen_kg - base.hydrogen_kg) * 1e3,
                base.hydrogen_kg * 1e3
            ),
        ),
    ];
    if !(base.completed && now.completed) {
        rows[1]
            .text
            .push_str(" (a lap that stops short has no full lap time)");
    }
    rows
}

/// The verdict on one study point: its optimum's score, or why it has none (no valid lap
/// found, or what is wrong with the one found). For the study tables and plots.
pub fn point_verdict(p: &crate::study::PointResult) -> LapVerdict {
    match &p.best {
        Some(b) => lap_verdict(&b.result),
        None => LapVerdict {
            valid: false,
            text: match &p.out_of_reach {
                Some(why) => format!("No valid lap at {}: {why}", p.label),
                None => format!(
                    "No valid lap at {}: the optimiser found no strategy that finishes within the rules",
                    p.label
                ),
            },
        },
    }
}

/// A starting strategy for a track the design's strategy does not fit, that finishes the
/// lap where it can: [`crate::strategy::Strategy::starter`], then, while the car stops short, a motoring
/// section at the starter's 30 A over the 120 m before where it stops (at most 16 times).
/// Not optimised: the page offers the optimiser for that. Returns the strategy and
/// whether its lap finishes.
pub fn finishing_starter(sim: &mut crate::sim::Simulator) -> (crate::strategy::Strategy, bool) {
    let lap = sim.track().length_m;
    let mut s = crate::strategy::Strategy::starter(lap);
    let mut last_at_m = f64::NEG_INFINITY;
    for _ in 0..16 {
        let r = sim.simulate(&s, false);
        let stop = r
            .violations
            .iter()
            .find_map(|v| match *v {
                Violation::Stall { at_m } | Violation::CannotStart { at_m } => Some(at_m),
                _ => None,
            })
            .or((!r.completed).then_some(r.distance_m));
        let Some(at_m) = stop else {
            return (s, true);
        };
        // A section that did not move the stop on does not help: stop trying.
        if at_m <= last_at_m + 1.0 {
            break;
        }
        last_at_m = at_m;
        let start = (at_m - 120.0).max(0.0).round();
        let mut next = s.clone();
        let stops = sim.stops_m().to_vec();
        let added = next.add_motor_section(
            start,
            (at_m - start).round().max(super::MIN_SECTION_M),
            30.0,
            lap,
            &stops,
            super::MIN_SECTION_M,
        );
        if !added || next == s || sim.check_strategy(&next).is_err() {
            break;
        }
        s = next;
    }
    let done = sim.simulate(&s, false).completed;
    (s, done)
}

impl Studio {
    /// Note that an optimiser run starts now from the current design and track (the page
    /// sends them to the worker): a result applied later is checked against them.
    pub fn begin_run(&mut self) {
        self.session.run_origin = Some((self.doc.design.clone(), self.doc.source.clone()));
    }

    /// What changed since the last optimiser run started, in words (empty: nothing, or no
    /// run), the strategy aside (it is what the optimiser searches).
    pub fn run_changes(&self) -> Vec<String> {
        match &self.session.run_origin {
            None => Vec::new(),
            Some((d, src)) => design_changes(d, &src.key(), &self.doc.design, &self.track_key()),
        }
    }

    /// When the design or the track changed since the last optimiser run started: the
    /// message the page shows instead of applying its result. None when it is current.
    pub fn stale_text(&self) -> Option<String> {
        let c = self.run_changes();
        (!c.is_empty()).then(|| stale_text(&c))
    }

    /// The verdict on an optimiser's result applied to the current design on this track
    /// (simulated on a copy; the studio does not change): its score, or what is wrong.
    pub fn result_verdict(&self, r: &OptimiserResult) -> Result<LapVerdict, Error> {
        let d = apply_result(&self.doc.design, r)?;
        let mut sim = Simulator::new(&d, &self.derived.track)?;
        sim.check_strategy(&d.strategy)?;
        Ok(lap_verdict(&sim.simulate(&d.strategy, false)))
    }

    /// Pin the last lap (with the design, strategy and track it came from) as the
    /// baseline later laps are compared with.
    pub fn pin_baseline(&mut self) -> Result<(), Error> {
        let r = self.derived.last.clone().ok_or_else(no_lap)?;
        self.session.baseline = Some(Baseline {
            design: self.doc.design.clone(),
            source: self.doc.source.clone(),
            result: r,
        });
        Ok(())
    }

    /// Forget the baseline.
    pub fn clear_baseline(&mut self) {
        self.session.baseline = None;
    }

    /// The pinned baseline.
    pub fn baseline(&self) -> Option<&Baseline> {
        self.session.baseline.as_ref()
    }

    /// The baseline's trace when it can be drawn with the last lap (same track).
    pub fn baseline_trace(&self) -> Option<&Trace> {
        self.session
            .baseline
            .as_ref()
            .filter(|b| b.source.key() == self.track_key())
            .and_then(|b| b.result.trace.as_ref())
    }

    /// The last lap against the baseline: Δ score, Δ lap time, Δ hydrogen (see
    /// [`baseline_rows`]); one row saying why not when the baseline is on another
    /// track; empty without a baseline or a lap.
    pub fn baseline_rows(&self) -> Vec<ResultRow> {
        let (Some(b), Some(r)) = (self.session.baseline.as_ref(), self.derived.last.as_ref())
        else {
            return Vec::new();
        };
        if b.source.key() != self.track_key() {
            return vec![ResultRow {
                key: "baseline",
                text: format!(
                    "pinned on another track ({}): no comparison here",
                    b.source.name
                ),
                big: false,
                invalid: false,
            }];
        }
        baseline_rows(&b.result, r)
    }
}
