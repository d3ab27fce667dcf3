//! The robust plan (docs/model.md#a-robust-plan): the attempt planned with the least time
//! margin on every lap for which the time limit holds in a chosen share of the attempts a
//! person drives — a chance constraint over the Monte Carlo's scenarios. The scenarios are
//! the same draws for every candidate (one seed, and the searches keep each lap's number of
//! sections, so each attempt drawn moves the same switch points by the same metres and the
//! same currents by the same amperes), so the same seed gives the same plan.
//!
//! The candidates are the attempt planner's plans ([`plan_attempt`]) at a margin per lap:
//! the design's own margin first; if the limit does not hold often enough, a margin twice as
//! large (at least 2 s more) until it does, then halving the interval between the last
//! margin that fails and the first that holds, down to [`RESOLUTION_S`]. Only a margin whose
//! plan was drawn and met the share is ever chosen. What the margin costs is the chosen
//! plan's energy as planned against the plan at the design's margin.

use super::{robustness, Robustness, RobustnessSettings};
use crate::error::{DesignError, Error};
use crate::optimize::attempt::{plan_attempt, AttemptPlan};
use crate::optimize::bound::BoundSettings;
use crate::optimize::{GaSettings, Optimizer};
use crate::{Design, Track};
use serde::Serialize;

/// The bisection stops when the margins that fail and hold are this close, s per lap.
pub const RESOLUTION_S: f64 = 0.5;

/// Candidates planned at most (each is one attempt planned and drawn).
const MAX_CANDIDATES: usize = 12;

/// One margin tried.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// The margin kept on every lap, s.
    pub margin_s: f64,
    /// Its plan's attempt as planned: time, s; energy, J; score.
    pub time_s: f64,
    /// See [`Candidate::time_s`].
    pub energy_j: f64,
    /// See [`Candidate::time_s`].
    pub score: f64,
    /// The share of the attempts drawn that ran out of time or did not finish at all (a
    /// stall counts against the limit as much as a late finish).
    pub p_time_limit_missed: f64,
    /// Its 95 % interval.
    pub p_time_limit_missed_ci95: (f64, f64),
    /// The planner found no plan that meets its target at this margin (the car cannot go
    /// faster), so it was not drawn.
    pub unplannable: bool,
}

/// The robust plan and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustPlan {
    /// The share of attempts in which the limit must hold.
    pub hold: f64,
    /// Whether a margin was found whose plan meets it.
    pub met: bool,
    /// The margin per lap of the chosen plan (the design's own when none meets it), s.
    pub margin_s: f64,
    /// The chosen plan.
    pub plan: AttemptPlan,
    /// Its Monte Carlo.
    pub robustness: Robustness,
    /// The plan at the design's own margin: its energy as planned, J, score and share of
    /// attempts out of time.
    pub base_margin_s: f64,
    /// See [`RobustPlan::base_margin_s`].
    pub base_energy_j: f64,
    /// See [`RobustPlan::base_margin_s`].
    pub base_score: f64,
    /// See [`RobustPlan::base_margin_s`].
    pub base_p_time_limit_missed: f64,
    /// What holding the limit costs: (chosen − base) / base energy, %.
    pub margin_cost_pct: f64,
    /// Every margin tried, in the order tried.
    pub candidates: Vec<Candidate>,
    /// The finding in words.
    pub finding: String,
}

/// The share of `r`'s attempts that ran out of time or did not finish, and its 95 % Wilson
/// interval.
fn missed(r: &Robustness) -> (f64, (f64, f64)) {
    let k = r
        .samples
        .iter()
        .filter(|s| s.time_limit_missed || !s.finished)
        .count();
    let n = r.samples.len();
    (k as f64 / n.max(1) as f64, super::wilson(k, n))
}

/// The share of attempts on time as typed: a number from 0.5 to 0.999, or a percentage
/// from 50 to 99.9 (with or without `%`); anything else refused in words.
pub fn parse_hold(text: &str) -> Result<f64, Error> {
    let t = text.trim();
    let number = t.trim_end_matches('%').trim().parse::<f64>().ok();
    // A percentage to a share, rounded to 10⁻⁹ (99.9 / 100 is 0.9990000000000001).
    let share = number.map(|v| if v > 1.0 { (v * 1e7).round() / 1e9 } else { v });
    share
        .filter(|v| v.is_finite() && (0.5..=0.999).contains(v))
        .ok_or_else(|| {
            DesignError::invalid(
                "the share of attempts on time",
                format!("“{t}” is not a share to plan for: give one from 0.5 to 0.999, or 50 % to 99.9 % (0.95: 19 attempts in 20 on time)"),
            )
        })
}

impl RobustPlan {
    /// Each margin tried as (margin, as planned, out of time) in words, in the order tried.
    pub fn rows(&self) -> Vec<[String; 3]> {
        self.candidates
            .iter()
            .map(|c| {
                let m = format!(
                    "{:.1} s a lap{}",
                    c.margin_s,
                    if c.margin_s == self.margin_s && self.met {
                        " (chosen)"
                    } else if c.margin_s == self.base_margin_s {
                        " (the design's)"
                    } else {
                        ""
                    }
                );
                if c.unplannable {
                    return [
                        m,
                        "cannot be planned: the car cannot lap faster".into(),
                        String::new(),
                    ];
                }
                [
                    m,
                    format!(
                        "{:.1} s, {:.1} {}",
                        c.time_s, c.score, self.robustness.score_unit
                    ),
                    format!(
                        "{:.1} % (95 % confidence {:.1}–{:.1} %)",
                        100.0 * c.p_time_limit_missed,
                        100.0 * c.p_time_limit_missed_ci95.0,
                        100.0 * c.p_time_limit_missed_ci95.1
                    ),
                ]
            })
            .collect()
    }
}

/// Plan the attempt of `design` on `track` so that its time limit holds in at least `hold`
/// of the attempts drawn with `settings` (see the module doc). `ga` and `run` are the attempt
/// planner's ([`plan_attempt`]).
pub fn robust_plan(
    design: &Design,
    track: &Track,
    ga: &GaSettings,
    settings: &RobustnessSettings,
    hold: f64,
    run: &mut dyn FnMut(&mut Optimizer),
) -> Result<RobustPlan, Error> {
    if !(hold.is_finite() && (0.5..=0.999).contains(&hold)) {
        return Err(DesignError::invalid(
            "the share of attempts on time",
            format!("{hold} is not a share to plan for: give one from 0.5 to 0.999 (0.95: 19 attempts in 20 on time)"),
        ));
    }
    let allowed = 1.0 - hold;
    let bound = BoundSettings::default();
    let laps = design.event.laps.max(1) as f64;
    let limit = design.event.lap_time_limit_s;
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut best: Option<(f64, AttemptPlan, Robustness)> = None;
    let mut try_margin = |m: f64,
                          candidates: &mut Vec<Candidate>|
     -> Result<Option<(AttemptPlan, Robustness)>, Error> {
        let mut d = design.clone();
        d.event.lap_time_margin_s = m;
        let planned = plan_attempt(&d, track, ga, Some(&bound), run);
        // Past the first candidate, a plan that misses its target, or a planner that finds
        // none, means the car cannot lap fast enough for the margin; any other error is
        // passed on.
        let cannot = match &planned {
            Ok(p) => !p.attempt.feasible,
            Err(Error::Design(DesignError::Invalid { field, .. })) => {
                field == "strategy" || field == "event.lap_time_limit_s"
            }
            Err(_) => false,
        };
        let plan = match planned {
            Ok(p) if p.attempt.feasible => p,
            _ if cannot && !candidates.is_empty() => {
                candidates.push(Candidate {
                    margin_s: m,
                    time_s: f64::NAN,
                    energy_j: f64::NAN,
                    score: f64::NAN,
                    p_time_limit_missed: f64::NAN,
                    p_time_limit_missed_ci95: (f64::NAN, f64::NAN),
                    unplannable: true,
                });
                return Ok(None);
            }
            Ok(p) => {
                return Err(DesignError::invalid(
                    "strategy",
                    format!(
                        "the attempt cannot be planned at the design's own margin: {}",
                        p.attempt.reasons.join("; ")
                    ),
                ))
            }
            Err(e) => return Err(e),
        };
        plan.apply_to(&mut d);
        let r = robustness(&d, track, settings)?;
        candidates.push(Candidate {
            margin_s: m,
            time_s: plan.attempt.total_time_s,
            energy_j: plan.attempt.energy_j,
            score: plan.attempt.score,
            p_time_limit_missed: missed(&r).0,
            p_time_limit_missed_ci95: missed(&r).1,
            unplannable: false,
        });
        Ok(Some((plan, r)))
    };
    let m0 = design.event.lap_time_margin_s;
    let (base_plan, base_r) = try_margin(m0, &mut candidates)?.ok_or_else(|| {
        DesignError::invalid(
            "strategy",
            "the attempt cannot be planned at the design's own margin",
        )
    })?;
    let holds = |r: &Robustness| missed(r).0 <= allowed + 1e-12;
    if holds(&base_r) {
        best = Some((m0, base_plan.clone(), base_r.clone()));
    }
    // Grow the margin until a plan holds, or until one cannot be planned (`ceiling`); then
    // halve the interval between the widest that failed and the narrowest that held (or
    // could not be planned).
    let mut lo = m0;
    let mut hi: Option<f64> = None;
    let mut ceiling: Option<f64> = None;
    let cap = limit - 1.0;
    if best.is_none() && cap > m0 {
        let mut m = m0;
        while candidates.len() < MAX_CANDIDATES && m < cap {
            m = (2.0 * m).max(m + 2.0).min(cap);
            match try_margin(m, &mut candidates)? {
                Some((p, r)) if holds(&r) => {
                    hi = Some(m);
                    best = Some((m, p, r));
                    break;
                }
                Some(_) => lo = m,
                None => {
                    ceiling = Some(m);
                    break;
                }
            }
        }
    }
    // Below a margin that cannot be planned, one that can may still hold.
    while let (None, Some(c)) = (hi, ceiling) {
        if c - lo <= RESOLUTION_S || candidates.len() >= MAX_CANDIDATES {
            break;
        }
        let m = 0.5 * (lo + c);
        match try_margin(m, &mut candidates)? {
            Some((p, r)) if holds(&r) => {
                hi = Some(m);
                best = Some((m, p, r));
            }
            Some(_) => lo = m,
            None => ceiling = Some(m),
        }
    }
    if let Some(mut h) = hi {
        while h - lo > RESOLUTION_S && candidates.len() < MAX_CANDIDATES {
            let m = 0.5 * (lo + h);
            match try_margin(m, &mut candidates)? {
                Some((p, r)) if holds(&r) => {
                    h = m;
                    best = Some((m, p, r));
                }
                _ => lo = m,
            }
        }
    }
    let met = best.is_some();
    let (margin_s, plan, r) = best.unwrap_or((m0, base_plan.clone(), base_r.clone()));
    let base_energy = base_plan.attempt.energy_j;
    let cost = if base_energy > 0.0 {
        100.0 * (plan.attempt.energy_j - base_energy) / base_energy
    } else {
        0.0
    };
    let unit = r.score_unit;
    let (p_missed, ci) = missed(&r);
    let pct = |p: f64| format!("{:.1} %", 100.0 * p);
    let finding = if !met {
        let last = candidates.iter().rev().find(|c| !c.unplannable);
        format!(
            "No margin makes the time limit hold in {} of the attempts drawn: the widest planned, {:.1} s a lap, still runs out of time (or does not finish) in {}{}. Loosen the driver's tolerances, or make the car faster.",
            pct(hold),
            last.map_or(m0, |c| c.margin_s),
            last.map_or("—".into(), |c| pct(c.p_time_limit_missed)),
            if candidates.iter().any(|c| c.unplannable) {
                " (a wider margin cannot be planned: the car cannot lap faster)"
            } else {
                ""
            }
        )
    } else if margin_s == m0 {
        format!(
            "The plan at the design's own margin of {m0:.1} s a lap already holds the time limit in {} of the attempts drawn (out of time or not finished in {}): no more margin is needed.",
            pct(hold),
            pct(p_missed)
        )
    } else {
        format!(
            "To hold the time limit in {} of the attempts drawn, plan with {margin_s:.1} s a lap instead of {m0:.1} s ({:.0} s over the attempt): out of time or not finished in {} (95 % confidence {:.1}–{:.1} %) instead of {}, at {:.1} {unit} instead of {:.1} ({cost:+.2} % energy).",
            pct(hold),
            margin_s * laps,
            pct(p_missed),
            100.0 * ci.0,
            100.0 * ci.1,
            pct(missed(&base_r).0),
            plan.attempt.score,
            base_plan.attempt.score
        )
    };
    Ok(RobustPlan {
        hold,
        met,
        margin_s,
        plan,
        robustness: r,
        base_margin_s: m0,
        base_energy_j: base_energy,
        base_score: base_plan.attempt.score,
        base_p_time_limit_missed: missed(&base_r).0,
        margin_cost_pct: cost,
        candidates,
        finding,
    })
}
