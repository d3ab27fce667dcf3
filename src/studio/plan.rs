//! The driver plan in the page (docs/model.md#the-driver-plan): the design's plan as the
//! sheet `mileage plan --out` writes, its style linked from the page's `plan.css`, for the
//! page to show and print; and the plan made drivable (docs/model.md#a-plan-a-person-can-follow),
//! shown, then used as one edit.

use super::Studio;
use crate::error::{DesignError, Error};
use crate::optimize::drivable::{cost_words, make_attempt_drivable, Drivability};
use crate::strategy::{next_stop, Section};

impl Studio {
    /// The driver plan of the design on its track as a page (one A4 landscape sheet per
    /// lap plan when printed, cards on a phone) styled by the page's `plan.css`, or why
    /// there is none (a strategy that does not fit the track, a lap that does not finish),
    /// in words. With `ahead_behind`, the sheet of re-plans from three checkpoints for a car
    /// ahead or behind (about a second of computing); with a log loaded, what the driver
    /// did against the plan (or why the log cannot say).
    pub fn driver_plan_html(&self, ahead_behind: bool) -> Result<String, Error> {
        let (d, t) = (&self.doc.design, &self.derived.track);
        let mut p = crate::plan::plan(d, t)?;
        if ahead_behind {
            p = crate::plan::with_checkpoints(
                p,
                d,
                t,
                &crate::plan::recover::default_positions(t.length_m),
                &crate::plan::recover::DEFAULT_OFFSETS_S,
            )?;
        }
        match self.matched_log() {
            Some(Ok(m)) => match crate::plan::debrief(d, t, m) {
                Ok(db) => p.debrief = Some(db),
                Err(e) => {
                    p.debrief_error = Some(format!(
                        "The loaded log cannot be read against the plan: {e}"
                    ))
                }
            },
            Some(Err(e)) => {
                p.debrief_error = Some(format!("The loaded log does not fit this track: {e}"))
            }
            None => {}
        }
        Ok(crate::plan::plan_html_linked(&p, "plan.css"))
    }
}

/// The drivable plan's settings as the page's fields give them (text, as typed).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrivableForm {
    /// At most this many different currents.
    pub levels: String,
    /// A switch point moves to a landmark within this many metres.
    pub snap_m: String,
    /// No motoring section shorter than this, m.
    pub min_section_m: String,
}

impl DrivableForm {
    /// The form filled with the defaults.
    pub fn defaults() -> DrivableForm {
        let d = Drivability::default();
        DrivableForm {
            levels: d.levels.to_string(),
            snap_m: d.snap_m.to_string(),
            min_section_m: d.min_section_m.to_string(),
        }
    }

    /// The settings it asks for; a field that is not a number is refused in words, naming
    /// it (the ranges are checked when the plan is made).
    pub fn drivability(&self) -> Result<Drivability, Error> {
        let number = |field: &str, text: &str| -> Result<f64, Error> {
            let t = text.trim();
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    DesignError::invalid(field, format!("“{t}” is not a number: give metres"))
                })
        };
        let t = self.levels.trim();
        let levels = t.parse::<usize>().map_err(|_| {
            DesignError::invalid(
                "the number of current levels",
                format!("“{t}” is not a whole number: give 1 to 10"),
            )
        })?;
        Ok(Drivability {
            levels,
            snap_m: number("the snap distance", &self.snap_m)?,
            min_section_m: number("the shortest section", &self.min_section_m)?,
        })
    }
}

/// The drivable plan as the page shows it before it is used.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DrivableView {
    /// What it is and what it costs, in words.
    pub finding: String,
    /// Every switch point moved, in words.
    pub moves: Vec<String>,
    /// Its sections: lap, from, to, what the driver does.
    pub rows: Vec<[String; 4]>,
    /// Its strategies as JSON, for [`Studio::apply_drivable_plan`].
    pub strategies: String,
}

/// The strategies of a drivable plan, as the page hands them back to use.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct DrivableStrategies {
    first_lap_strategy: Option<crate::Strategy>,
    strategy: crate::Strategy,
    last_lap_strategy: Option<crate::Strategy>,
}

impl Studio {
    /// The design's plan made drivable under the form's settings
    /// (`optimize::drivable::make_attempt_drivable`), not yet used: its cost in words, the
    /// moves and its sections, or why not in words.
    pub fn drivable_plan(&self, form: &DrivableForm) -> Result<DrivableView, Error> {
        let dr = form.drivability()?;
        let (d, t) = (&self.doc.design, &self.derived.track);
        let p = make_attempt_drivable(d, t, &dr)?;
        let moved = match p.snapped.len() {
            0 => "no switch point had to move".to_string(),
            1 => "1 move of a switch point".to_string(),
            n => format!("{n} moves of switch points"),
        };
        let finding = format!(
            "At most {} current{}, switch points on a landmark within {:.0} m, no section under {:.0} m: {moved}. The attempt takes {:.1} s (its target {:.1} s) and scores {:.1} against {:.1} {}: {}.",
            dr.levels,
            if dr.levels == 1 { "" } else { "s" },
            dr.snap_m,
            dr.min_section_m,
            p.time_s,
            p.target_s,
            p.score,
            p.free_score,
            p.score_unit,
            cost_words(p.drivability_cost_pct)
        );
        let mut rows = Vec::new();
        let laps = [
            (
                if p.first_lap_strategy.is_some() {
                    "lap 1"
                } else {
                    ""
                },
                p.first_lap_strategy.as_ref(),
            ),
            (
                if p.first_lap_strategy.is_some() {
                    "the repeated laps"
                } else {
                    "every lap"
                },
                Some(&p.strategy),
            ),
            ("the last lap", p.last_lap_strategy.as_ref()),
        ];
        for (name, s) in laps {
            let Some(s) = s else { continue };
            for sec in &s.sections {
                let (from, to, what) = match *sec {
                    Section::Motor {
                        start_m,
                        length_m,
                        current_a,
                        ..
                    } => (
                        start_m,
                        start_m + length_m,
                        format!("motor on at {current_a:.1} A"),
                    ),
                    Section::Brake { start_m } => (
                        start_m,
                        next_stop(start_m, t.length_m, &d.event.stops_m),
                        "brake for the stop".to_string(),
                    ),
                };
                rows.push([
                    name.to_string(),
                    format!("{from:.0} m"),
                    format!("{to:.0} m"),
                    what,
                ]);
            }
        }
        let strategies = serde_json::to_string(&DrivableStrategies {
            first_lap_strategy: p.first_lap_strategy,
            strategy: p.strategy,
            last_lap_strategy: p.last_lap_strategy,
        })
        .map_err(|e| DesignError::invalid("drivable plan", e.to_string()))?;
        Ok(DrivableView {
            finding,
            moves: p.snapped,
            rows,
            strategies,
        })
    }

    /// Use a drivable plan's strategies in the design (one edit, "make the plan drivable",
    /// undone by Undo); on error (a plan that no longer fits the track) nothing changes.
    pub fn apply_drivable_plan(&mut self, strategies_json: &str) -> Result<(), Error> {
        let p: DrivableStrategies = serde_json::from_str(strategies_json).map_err(|_| {
            DesignError::invalid(
                "drivable plan",
                "the plan cannot be read: make the plan drivable again".to_string(),
            )
        })?;
        let strategies = [
            p.first_lap_strategy.as_ref(),
            Some(&p.strategy),
            p.last_lap_strategy.as_ref(),
        ];
        self.use_strategies(strategies, "make the plan drivable", |d| {
            d.strategy = p.strategy.clone();
            if let Some(s) = &p.first_lap_strategy {
                d.first_lap_strategy = Some(s.clone());
            }
            if let Some(s) = &p.last_lap_strategy {
                d.last_lap_strategy = Some(s.clone());
            }
        })
    }
}
