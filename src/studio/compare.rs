//! Comparisons at the optimum (`www/trust.js`'s "Compare at the optimum"): a design and a
//! pinned baseline each re-optimised on the same track, the Δ of their optima beside the
//! Δ of the laps as driven, and one sentence on the difference. A fixed strategy
//! misleads a comparison: a lower drag makes the same strategy's lap faster, not more
//! economical, and only a strategy fitted to each design turns the slack into score.
//!
//! [`compare_at_optimum`] runs both optimisations itself (natively, for tests and any
//! caller that can wait); the page runs them in its worker as two optimiser jobs and hands
//! the two results to [`Studio::optimum_comparison`], which composes the same comparison.

use super::optimiser::{apply_result, OptimiserResult};
use super::results::ResultRow;
use super::trust::{design_changes, lap_verdict};
use super::Studio;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::bound::{self, BoundSettings};
use crate::optimize::{GaSettings, Optimizer};
use crate::sim::{LapResult, Simulator};
use crate::track::Track;
use serde::Serialize;

/// Below this many percentage points the Δ at the optimum and the Δ as driven are "about
/// the same" in the sentence.
pub const SAME_WITHIN_PCT: f64 = 0.5;

/// One design's side of a comparison: its lap as driven and its optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparedSide {
    /// Its lap with its own strategy.
    pub driven: LapResult,
    /// Its optimum's lap (None when the optimiser found no valid lap for it).
    pub optimum: Option<LapResult>,
}

/// A design against a baseline, as driven and each at its optimum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimumComparison {
    /// The baseline's side.
    pub baseline: ComparedSide,
    /// The current design's side.
    pub current: ComparedSide,
    /// Whether both laps as driven use the same strategy.
    pub same_strategy: bool,
    /// What differs between the designs, in words (`drag coefficient 0.18 → 0.12`).
    pub changes: Vec<String>,
    /// Δ score as driven (current − baseline), km/m³, when both laps are valid.
    pub driven_delta_km_per_m3: Option<f64>,
    /// The same in % of the baseline's.
    pub driven_delta_pct: Option<f64>,
    /// Δ lap time as driven, s.
    pub driven_delta_lap_s: f64,
    /// Δ of the optima's scores, km/m³, when both have one.
    pub optimum_delta_km_per_m3: Option<f64>,
    /// The same in % of the baseline's optimum.
    pub optimum_delta_pct: Option<f64>,
    /// The comparison as rows for the page, beside the baseline's Δ rows.
    pub rows: Vec<ResultRow>,
    /// One sentence on the difference between the two Δs.
    pub sentence: String,
}

/// The optimum of a design on a track as `mileage optimize` finds it (its DP bound first,
/// its policy seeding the GA, which stops once converged), or None when no strategy
/// keeps the rules: the best's lap, judged at the lap-time limit.
pub fn optimum(
    design: &Design,
    track: &Track,
    settings: &GaSettings,
) -> Result<Option<LapResult>, Error> {
    let mut o = Optimizer::new(design, track, settings.clone())?;
    let mut sim = Simulator::new(design, track)?;
    if sim.cannot_meet_time_limit().is_some() {
        return Ok(None);
    }
    if let Ok((b, mut physics)) = bound::solve_keeping_physics(&mut sim, &BoundSettings::default())
    {
        o.seed_from_bound_with(&b, Some(&mut physics));
    }
    o.step(settings.generations);
    Ok(o.best().map(|b| b.result))
}

/// Re-optimise `baseline` and `current` on `track` (with `settings`, each as
/// [`optimum`]) and compare their optima with their laps as driven (each with its own
/// strategy).
pub fn compare_at_optimum(
    baseline: &Design,
    current: &Design,
    track: &Track,
    settings: &GaSettings,
) -> Result<OptimumComparison, Error> {
    let drive = |d: &Design| -> Result<LapResult, Error> {
        let mut sim = Simulator::new(d, track)?;
        sim.check_strategy(&d.strategy)?;
        Ok(sim.simulate(&d.strategy, false))
    };
    let base = ComparedSide {
        driven: drive(baseline)?,
        optimum: optimum(baseline, track, settings)?,
    };
    let now = ComparedSide {
        driven: drive(current)?,
        optimum: optimum(current, track, settings)?,
    };
    Ok(comparison(baseline, base, current, now))
}

/// `+17.9 km/m³ (+6.1 %)`.
fn delta_text(km: f64, pct: f64) -> String {
    format!("{km:+.1} km/m³ ({pct:+.1} %)")
}

/// A score's Δ between two laps, km/m³ and %, when both are valid.
fn score_delta(base: &LapResult, now: &LapResult) -> Option<(f64, f64)> {
    (lap_verdict(base).valid && lap_verdict(now).valid).then(|| {
        let d = now.km_per_m3 - base.km_per_m3;
        (d, 100.0 * d / base.km_per_m3)
    })
}

/// The comparison of two sides already simulated and optimised.
pub fn comparison(
    baseline: &Design,
    base: ComparedSide,
    current: &Design,
    now: ComparedSide,
) -> OptimumComparison {
    let same_strategy = baseline.strategy == current.strategy;
    let changes = design_changes(baseline, "", current, "");
    let driven = score_delta(&base.driven, &now.driven);
    let driven_lap = now.driven.lap_time_s - base.driven.lap_time_s;
    let at_optimum = match (&base.optimum, &now.optimum) {
        (Some(b), Some(n)) => score_delta(b, n),
        _ => None,
    };
    let how = if same_strategy {
        "at the same strategy"
    } else {
        "as driven (the strategies differ)"
    };
    let row = |key, text: String| ResultRow {
        key,
        text,
        big: false,
        invalid: false,
    };
    let mut rows = vec![row(
        "Δ as driven",
        match driven {
            Some((km, pct)) => format!("{}, lap {driven_lap:+.1} s ({how})", delta_text(km, pct)),
            None => format!(
                "none: {} lap as driven is not valid",
                if lap_verdict(&base.driven).valid {
                    "this design's"
                } else {
                    "the baseline's"
                }
            ),
        },
    )];
    let optimum_text = |side: &ComparedSide, d: &Design| match &side.optimum {
        Some(r) => format!(
            "{:.1} km/m³, lap {}",
            r.km_per_m3,
            d.event.lap_time_text(r.lap_time_s)
        ),
        None => "none: the optimiser found no strategy within the rules".to_string(),
    };
    rows.push(row(
        "Δ at the optimum",
        match at_optimum {
            Some((km, pct)) => delta_text(km, pct),
            None => "none: one of the designs has no valid optimum".to_string(),
        },
    ));
    rows.push(row("baseline's optimum", optimum_text(&base, baseline)));
    rows.push(row("this design's optimum", optimum_text(&now, current)));
    let sentence = sentence(&changes, how, driven, driven_lap, at_optimum, &base, &now);
    OptimumComparison {
        same_strategy,
        changes,
        driven_delta_km_per_m3: driven.map(|d| d.0),
        driven_delta_pct: driven.map(|d| d.1),
        driven_delta_lap_s: driven_lap,
        optimum_delta_km_per_m3: at_optimum.map(|d| d.0),
        optimum_delta_pct: at_optimum.map(|d| d.1),
        rows,
        sentence,
        baseline: base,
        current: now,
    }
}

/// The sentence on the difference between the Δ as driven and the Δ at the optimum.
fn sentence(
    changes: &[String],
    how: &str,
    driven: Option<(f64, f64)>,
    driven_lap_s: f64,
    at_optimum: Option<(f64, f64)>,
    base: &ComparedSide,
    now: &ComparedSide,
) -> String {
    let what = match changes {
        [] => "the change".to_string(),
        [one] => format!("the change ({one})"),
        many => format!("the changes ({})", many.join(", ")),
    };
    let Some((_, opt)) = at_optimum else {
        let who = match (&base.optimum, &now.optimum) {
            (None, None) => "for neither design",
            (None, _) => "for the baseline",
            _ => "for this design",
        };
        return format!(
            "The optimiser found no strategy within the rules {who}, so there is no Δ at the optimum to set beside the Δ {how}."
        );
    };
    let Some((_, drv)) = driven else {
        return format!(
            "{} there is no Δ (a lap is not valid); re-optimised, {what} is worth {opt:+.1} %.",
            capitalised(how)
        );
    };
    let head = format!("{} {what} shows {drv:+.1} %", capitalised(how));
    if (opt - drv).abs() < SAME_WITHIN_PCT {
        return format!(
            "{head}, and re-optimised it is worth about the same ({opt:+.1} %): the strategy need not change for it."
        );
    }
    if opt > drv {
        if driven_lap_s < -0.5 {
            format!(
                "{head}, because the lap got {:.1} s faster instead of more economical; re-optimised, it is worth {opt:+.1} %: the optimiser turns the slack into score.",
                -driven_lap_s
            )
        } else if driven_lap_s > 0.5 {
            format!(
                "{head} with the lap {driven_lap_s:.1} s slower; re-optimised, it is worth {opt:+.1} %: a strategy fitted to the changed design does better."
            )
        } else {
            format!(
                "{head}; re-optimised, it is worth {opt:+.1} %: a strategy fitted to the changed design does better."
            )
        }
    } else {
        format!(
            "{head}, but re-optimised it is worth only {opt:+.1} %: the baseline's strategy left more to gain than this design's, so the laps as driven overstate the change."
        )
    }
}

/// The text with a capital first letter.
fn capitalised(t: &str) -> String {
    let mut c = t.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

impl Studio {
    /// Whether "Compare at the optimum" can run, and if not why, in words: it needs a
    /// baseline pinned on this track and a lap.
    pub fn compare_refusal(&self) -> Option<String> {
        match self.baseline() {
            None => {
                Some("pin a baseline first: the comparison re-optimises it and this design".into())
            }
            Some(b) if b.source.key() != self.track_key() => Some(format!(
                "the baseline was pinned on another track ({}): pin one on this track",
                b.source.name
            )),
            _ => None,
        }
    }

    /// The baseline's design as a design file (JSON), for the page to optimise in its
    /// worker; None without a baseline.
    pub fn baseline_design_json(&self) -> Option<String> {
        self.baseline().map(|b| b.design.to_json())
    }

    /// Note that a comparison starts now from the current design (the page sends the
    /// baseline and it to the worker): [`Studio::optimum_comparison`] refuses results for
    /// a design that changed since.
    pub fn begin_compare(&mut self) {
        self.session.compare_origin = Some(self.doc.design.clone());
    }

    /// What the page says while a comparison's runs go: `step` 0 for the baseline's, 1
    /// for this design's, with the optimiser's own progress line.
    pub fn compare_progress_text(step: usize, progress: &str) -> String {
        let whose = if step == 0 {
            "the baseline"
        } else {
            "this design"
        };
        format!(
            "Re-optimising {whose} ({} of 2): {progress}",
            step.min(1) + 1
        )
    }

    /// The comparison of the pinned baseline and the current design on this track, from
    /// the optimiser's best for each (the page's two worker runs; None where it found no
    /// valid lap): each applied to its design and simulated here. Refused in words without
    /// a baseline on this track, or when the design changed since [`Studio::begin_compare`].
    pub fn optimum_comparison(
        &self,
        baseline_best: Option<&OptimiserResult>,
        current_best: Option<&OptimiserResult>,
    ) -> Result<OptimumComparison, Error> {
        let refuse = |message: String| -> Error {
            DesignError::Invalid {
                field: "comparison".into(),
                message,
            }
            .into()
        };
        if let Some(why) = self.compare_refusal() {
            return Err(refuse(why));
        }
        let b = self
            .baseline()
            .ok_or_else(|| refuse("no baseline".into()))?;
        if let Some(started) = &self.session.compare_origin {
            let changes = design_changes(started, "", &self.doc.design, "");
            if !changes.is_empty() || started.strategy != self.doc.design.strategy {
                return Err(refuse(format!(
                    "the design changed since the comparison started{}: compare again",
                    if changes.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", changes.join(", "))
                    }
                )));
            }
        }
        let track = &self.derived.track;
        let optimum_of =
            |d: &Design, best: Option<&OptimiserResult>| -> Result<Option<LapResult>, Error> {
                let Some(r) = best else {
                    return Ok(None);
                };
                let applied = apply_result(d, r)?;
                let mut sim = Simulator::new(&applied, track)?;
                sim.check_strategy(&applied.strategy)?;
                Ok(Some(sim.simulate(&applied.strategy, false)))
            };
        let mut sim = Simulator::new(&self.doc.design, track)?;
        sim.check_strategy(&self.doc.design.strategy)?;
        let now = ComparedSide {
            driven: sim.simulate(&self.doc.design.strategy, false),
            optimum: optimum_of(&self.doc.design, current_best)?,
        };
        let mut driven = b.result.clone();
        driven.trace = None;
        let base = ComparedSide {
            driven,
            optimum: optimum_of(&b.design, baseline_best)?,
        };
        Ok(comparison(&b.design, base, &self.doc.design, now))
    }
}
