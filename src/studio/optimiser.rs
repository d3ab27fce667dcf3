//! The optimiser and the studies (`www/optimiser.js`, `www/studies.js`): an optimiser's
//! result as the page applies it, the DP bound's report, progress in words, and the
//! result applied to the design.

use super::results::LIVE_COLUMNS;
use super::Studio;
use crate::design::{Component, Design};
use crate::error::{DesignError, Error};
use crate::optimize::bound::{self, BoundSettings, Gap};
use crate::optimize::Best;
use crate::sim::Simulator;
use crate::strategy::Strategy;
use crate::track::Track;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// An optimiser's result as the page applies it: the strategy, the overall gear ratio
/// and the motor (a catalogue id). Other fields (its lap) are ignored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptimiserResult {
    /// The strategy.
    pub strategy: Strategy,
    /// Overall gear ratio.
    pub gear_ratio: f64,
    /// Motor id.
    pub motor: String,
}

impl From<&Best> for OptimiserResult {
    fn from(b: &Best) -> Self {
        OptimiserResult {
            strategy: b.strategy.clone(),
            gear_ratio: b.gear_ratio,
            motor: b.motor.clone(),
        }
    }
}

/// The DP bound for a design, and how far an optimiser's best is from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundReport {
    /// The least hydrogen any strategy could use on the model, J.
    pub hydrogen_j: f64,
    /// The bound's score, km/m³.
    pub km_per_m3: f64,
    /// Whether it is the hybrid's approximate bound.
    pub approximate: bool,
    /// Lap time of the bound's strategy, s.
    pub lap_time_s: f64,
    /// The gap of the optimiser's best to the bound, when there is one.
    pub gap: Option<Gap>,
    /// One line for the page: the bound and the gap in words.
    pub text: String,
    /// The proven floor beside the estimate: the least any valid lap can use.
    pub floor: bound::Floor,
    /// When the optimiser's best used less than the DP's first estimate and the DP was
    /// solved again on a finer grid: the first grid's figure, J (this report is the finer
    /// grid's).
    pub refined_from_j: Option<f64>,
}

/// A design with an optimiser's result applied: its strategy, and its motor and overall
/// gear ratio where they differ from the design's (the optimiser searched them). The
/// result is validated; on error the design is not changed.
pub fn apply_result(design: &Design, r: &OptimiserResult) -> Result<Design, Error> {
    let mut d = design.clone();
    d.strategy = r.strategy.clone();
    if d.motor_spec()?.id != r.motor {
        if crate::motor::catalogue().iter().all(|m| m.id != r.motor) {
            return Err(DesignError::Invalid {
                field: "motor".into(),
                message: format!(
                    "the optimiser's motor `{}` is not in the catalogue",
                    r.motor
                ),
            }
            .into());
        }
        d.motor = Component::Catalogue(r.motor.clone());
    }
    let (ratio, eta) = d.transmission.ratio_and_efficiency()?;
    if (r.gear_ratio - ratio).abs() > 1e-9 * ratio.abs().max(1.0) {
        d.transmission = crate::transmission::TransmissionSpec::single(
            r.gear_ratio,
            eta,
            d.transmission.inertia_kgm2,
        );
    }
    d.validate()?;
    Ok(d)
}

/// The DP bound for a design on a track on the default grid; with an optimiser's `best`,
/// for its motor and gear ratio, and the gap of its hydrogen (`best_hydrogen_j`, J) to it.
pub fn bound_report(
    design: &Design,
    track: &Track,
    best: Option<&OptimiserResult>,
    best_hydrogen_j: Option<f64>,
) -> Result<BoundReport, Error> {
    let d = match best {
        Some(b) => apply_result(design, b)?,
        None => design.clone(),
    };
    let mut sim = Simulator::new(&d, track)?;
    let b = bound::solve(&mut sim, &BoundSettings::default())?;
    let b = match best_hydrogen_j {
        Some(h) => bound::refine_if_beaten(&mut sim, b, h),
        None => b,
    };
    Ok(bound_report_of(&d, &b, best_hydrogen_j))
}

/// The bound report of a bound already solved for `design` (the design the optimiser
/// searched, or with its best applied), and the gap of `best_hydrogen_j` to it.
pub fn bound_report_of(
    design: &Design,
    b: &bound::Bound,
    best_hydrogen_j: Option<f64>,
) -> BoundReport {
    let d = design;
    let gap = best_hydrogen_j.map(|h| bound::gap(h, b.energy_j, b.approximate));
    // "The DP estimates the least … at about X per lap; this one uses Y % more."
    let amount = bound::energy_words(
        b.energy_j,
        b.score_unit == "km/kWh",
        &d.environment.hydrogen,
    );
    let mut text = bound::bound_text(&amount, b.score, b.score_unit, b.exact, None);
    text.push_str(&bound::refined_text(b, &d.environment.hydrogen));
    if let Some(g) = &gap {
        text.push_str(&format!(" The optimiser's best uses {}.", g.text));
    }
    text.push(' ');
    text.push_str(&bound::floor_text(&b.floor, &d.environment.hydrogen));
    BoundReport {
        hydrogen_j: b.hydrogen_j,
        km_per_m3: b.km_per_m3,
        approximate: b.approximate,
        lap_time_s: b.result.lap_time_s,
        gap,
        text,
        floor: b.floor.clone(),
        refined_from_j: b.refined_from_j,
    }
}

/// The live columns of an optimiser's best lap (empty if it has no trace): what the page
/// draws dashed over the current lap while the optimiser runs.
pub fn live_traces(best: &Best) -> BTreeMap<String, Vec<f64>> {
    let Some(t) = best.result.trace.as_ref() else {
        return BTreeMap::new();
    };
    LIVE_COLUMNS
        .iter()
        .map(|c| (c.to_string(), t.column(c).unwrap_or(&[]).to_vec()))
        .collect()
}

/// One line of optimiser progress for the page (see [`progress_text_of`], which also
/// says how many strategies a generation has and the margin they keep).
pub fn progress_text(p: &crate::optimize::Progress) -> String {
    progress_text_of(p, None, 0.0)
}

/// One line of optimiser progress: the generation, the best so far, and what share of
/// the generation's `population` strategies finish within the rules (and keep the
/// lap-time margin, `margin_s`, the optimiser aims at): `generation 5 of 250: best
/// 300.3 km/m³; 61 of this generation's 100 strategies (61 %) finish within the rules,
/// keeping the 5.0 s lap-time margin`.
pub fn progress_text_of(
    p: &crate::optimize::Progress,
    population: Option<usize>,
    margin_s: f64,
) -> String {
    let best = match p.best_km_per_m3 {
        Some(k) => format!("best {k:.1} km/m³"),
        None => "no strategy within the rules yet".into(),
    };
    let pct = p.feasible_share * 100.0;
    let share = match population {
        Some(n) => format!(
            "{} of this generation's {n} strategies ({pct:.0} %)",
            (p.feasible_share * n as f64).round()
        ),
        None => format!("{pct:.0} % of this generation's strategies"),
    };
    let rules = if margin_s > 0.0 {
        format!("finish within the rules, keeping the {margin_s:.1} s lap-time margin")
    } else {
        "finish within the rules".to_string()
    };
    match p.converged_at {
        Some(g) => format!(
            "converged at generation {g} of {} (the best stopped improving): {best}; {share} {rules}",
            p.generations_planned
        ),
        None => format!(
            "generation {} of {}: {best}; {share} {rules}",
            p.generation, p.generations_planned
        ),
    }
}

/// One line for the page about a study's table: the study, its points and its method.
pub fn study_summary(t: &crate::study::Table) -> String {
    format!("{}: {} points ({})", t.study, t.rows.len(), t.method)
}

impl Studio {
    /// Apply an optimiser's result (see [`apply_result`]); on error nothing changes.
    /// A result found for another design than the current one (see [`Studio::stale_text`])
    /// is refused with that message.
    pub fn apply_result(&mut self, r: &OptimiserResult) -> Result<(), Error> {
        if let Some(t) = self.stale_text() {
            return Err(DesignError::Invalid {
                field: "optimiser result".into(),
                message: t,
            }
            .into());
        }
        let before = self.snapshot();
        let d = apply_result(&self.doc.design, r)?;
        self.set_design(d)?;
        if let Err(e) = self.derived.sim.check_strategy(&self.doc.design.strategy) {
            // Back to where it was (the previous state loaded before, so this holds).
            let _ = self.go_to(before);
            return Err(e.into());
        }
        self.record(before, "apply optimiser result");
        // The run's design is now this one (its motor and gear ratio as applied).
        if let Some((d, _)) = self.session.run_origin.as_mut() {
            *d = self.doc.design.clone();
        }
        Ok(())
    }
}
