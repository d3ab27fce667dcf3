//! The DP bound's settings, results and entry points ([`solve`], [`solve_with_refinement`],
//! [`gap`] …); the kernel, the multiplier search and the projection are its children.
//!
//! A global-optimum bound (docs/model.md#dynamic-programming-bound): dynamic programming
//! over (position, speed) at the lap's resolution, with a finite set of controls — coast,
//! motor currents in steps, and "brake to the stop" — stepped by the simulator's own
//! one-step physics (`Simulator::step_with`).
//!
//! The lap-time limit is priced by a multiplier λ on time: the DP minimises `H + λ T`
//! by backward induction, and for every λ ≥ 0 the value `V(λ) − λ·T_limit` is a lower
//! bound on the least `H` of any strategy that meets the limit (weak duality); λ is
//! bisected for the smallest multiplier whose optimum meets the limit, where that value
//! is largest. For **fuel cell active** `H` is each step's hydrogen (4.6). For the
//! **parallel hybrid** the fuel-cell power of a step depends on the whole lap through the
//! store's end-charge rule, so the store's charge is priced too (μ, J of hydrogen per J):
//! each step costs its hydrogen less μ times the charge it leaves, minimised over
//! fuel-cell powers; for any μ ≥ 0 that is again a lower bound, and μ is set to the
//! optimal energy manager's price on the DP's own strategy, which makes it tight.
//!
//! Discretisation: speeds on a grid of `speed_step_mps` with linear interpolation of the
//! cost-to-go, currents in steps of `current_step_a`. [`solve_with_refinement`] solves
//! again on a grid twice as fine in both and reports the change — the stated
//! discretisation error. The DP's controls change every step, a superset of what the
//! Adaptive Sections strategy can do, so (up to that error) no strategy of sections can
//! use less hydrogen on this model — unless the design regenerates or has mid-lap stops,
//! which the DP's controls leave out: such a bound says it is not exact.
//!
//! ## Where things are
//!
//! - this file: [`BoundSettings`] (and their validation), [`Bound`], [`RefinedBound`],
//!   [`Gap`], the entry points ([`solve`], [`solve_keeping_physics`], [`solve_from`],
//!   [`solve_with_refinement`], [`no_lap_meets`]) and the texts ([`gap`], [`bound_text`]).
//! - `objective`: what the DP minimises per step (`Objective`), and the hybrid's first
//!   store price.
//! - `dp`: the kernel — the backward pass over (position, speed) for one or several
//!   multipliers, limited to runs of motoring or not, and its forward pass (`solve_many`
//!   and its wrappers).
//! - `attempt`: the estimate over the whole attempt ([`solve_attempt`], [`AttemptBound`]):
//!   lap 1 from rest and the repeated laps under one total time.
//! - `cache`: [`StepCache`], the step physics kept between the kernel's passes.
//! - `step`: the kernel's one step (`evaluate`), the lap's own physics.
//! - `floor`: the proven floor ([`floor()`], [`floor_at`]), a closed-form lower bound on
//!   every valid lap's energy, reported beside the DP's estimate.
//! - `lambda`: the search on the time multiplier λ.
//! - `project`: the DP's controls as a strategy of sections, and projected onto a given
//!   number of them (the GA's seeds).

mod attempt;
mod cache;
mod dp;
#[cfg(test)]
mod dp_tests;
#[cfg(test)]
mod fixtures;
mod floor;
mod lambda;
mod objective;
mod project;
mod step;

pub use attempt::{solve_attempt, AttemptBound};
pub use cache::StepCache;
pub(crate) use dp::{solve_fixed, solve_run_budgets, Control, DpSolution};
pub use floor::{floor, floor_at, Floor, FloorBasis};
pub(crate) use objective::Objective;
pub(crate) use project::{controls_to_strategy, project, project_with};

use crate::error::{DesignError, Error};
use crate::powertrain::Configuration;
use crate::sim::{LapResult, Simulator};
use crate::strategy::Strategy;
use lambda::{search_lambda, RESEARCH_PRICE};
use objective::initial_price;
use serde::{Deserialize, Serialize};

/// Grid and search settings of the bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoundSettings {
    /// Speed grid step, m/s.
    pub speed_step_mps: f64,
    /// Motor current step, A (levels from one step up to the peak current; a motor whose
    /// peak current is under ten steps gets ten levels instead).
    pub current_step_a: f64,
    /// Precision of the search on the time multiplier, in halvings: it stops once its
    /// bracket is narrower than `2^-n` of its first width or 1 % of λ, whichever is
    /// wider.
    pub bisection_iterations: usize,
    /// At most this many runs of engaged motoring over the lap (each run a stretch of
    /// consecutive steps with the motor engaged, at any currents), or no limit: the bound
    /// on laps that engage the motor at most this many times, which is what a strategy of
    /// that many motoring sections does unless a section's current falls so low that
    /// the freehub lets go inside it (docs/model.md#a-bound-per-number-of-sections).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_runs: Option<usize>,
    /// Flying laps: the credit on a joule of kinetic energy at the lap line, J of the
    /// objective per J, that relaxes "the lap ends as fast as it starts"; none: the bound
    /// searches for the one that gives the largest value
    /// (docs/model.md#a-bound-for-flying-laps). Unused for laps from rest.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinetic_credit_j_per_j: Option<f64>,
    /// Use `current_step_a` as given even where it leaves the motor fewer than ten levels
    /// (a check against a brute force on the same levels does).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fixed_current_step: bool,
}

impl Default for BoundSettings {
    fn default() -> Self {
        Self {
            speed_step_mps: 0.1,
            current_step_a: 5.0,
            bisection_iterations: 24,
            max_runs: None,
            kinetic_credit_j_per_j: None,
            fixed_current_step: false,
        }
    }
}

/// The bound on a design and track.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bound {
    /// What the DP minimised per step: `hydrogen` (fuel cell active) or
    /// `hydrogen_with_priced_store` (hybrid: hydrogen less the priced store charge).
    pub objective: &'static str,
    /// Whether the figure is a true lower bound on every strategy the simulator accepts
    /// (up to the discretisation error): false with regeneration or mid-lap stops, which
    /// the DP's controls do not include.
    pub exact: bool,
    /// `!exact` (kept for readers of older reports).
    pub approximate: bool,
    /// The DP's own value of the objective at the optimum, J.
    pub dp_objective_j: f64,
    /// The DP's lap time, s.
    pub dp_lap_time_s: f64,
    /// The multiplier found, J/s.
    pub lambda_j_per_s: f64,
    /// The hybrid's store price at the bound, J of hydrogen per J of charge.
    pub store_price: Option<f64>,
    /// The optimal controls as a strategy of sections (one per run of equal current).
    pub strategy: Strategy,
    /// The optimal control of every step (for [`project()`]).
    #[serde(skip)]
    pub(crate) controls: Vec<Control>,
    /// That strategy re-simulated by the simulator (continuous speed).
    pub result: LapResult,
    /// The bound on the scored energy per lap, J: the largest dual value found,
    /// `V(λ, μ) − λ·T_limit` — hydrogen (LHV) for a hydrogen car, the joulemeter's energy
    /// for a battery car.
    pub hydrogen_j: f64,
    /// The same, J, under the name every powertrain reads (`bound --json`: `energy_j`).
    pub energy_j: f64,
    /// The bound as a hydrogen car's score, km/m³ (0 for a battery car).
    pub km_per_m3: f64,
    /// The bound as this car's score ([`Bound::score_unit`]).
    pub score: f64,
    /// The score's unit: km/m³ or km/kWh.
    pub score_unit: &'static str,
    /// The grid used.
    pub settings: BoundSettings,
    /// The proven floor beside the estimate ([`floor()`]): what no valid lap can go below.
    pub floor: Floor,
    /// When the estimate was solved again on a grid twice as fine because a strategy
    /// used less than it ([`refine_if_beaten`]): the first grid's figure, J.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refined_from_j: Option<f64>,
}

/// How far a strategy's hydrogen is from a bound.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gap {
    /// (strategy − bound) / bound, % (negative: the strategy uses less than the bound).
    pub gap_pct: f64,
    /// Whether the bound is the hybrid's approximate one.
    pub approximate: bool,
    /// One sentence for a report.
    pub text: String,
}

/// The gap of a strategy's scored energy (J) to the DP's estimate, in words a student can
/// act on. The DP's value is the optimum of the lap on its grid: an estimate of the least
/// any strategy can use, not a proven bound (docs/model.md#the-dp-bound-is-an-estimate), so
/// a strategy between its grid points can come out below it; a bound that leaves out
/// regeneration or mid-lap stops says so too.
pub fn gap(energy_j: f64, bound_energy_j: f64, approximate: bool) -> Gap {
    let gap_pct = 100.0 * (energy_j - bound_energy_j) / bound_energy_j;
    let text = if gap_pct >= 0.0 {
        format!(
            "{gap_pct:.2} % more energy than the DP's estimate of the least any strategy could use"
        )
    } else if approximate {
        format!(
            "{:.2} % less energy than the DP's estimate, which leaves out regeneration or mid-lap stops on this design",
            -gap_pct
        )
    } else {
        format!(
            "{:.2} % less energy than the DP's estimate: the estimate is the optimum on its grid, not a proven bound, and a strategy between its grid points can do this well",
            -gap_pct
        )
    };
    Gap {
        gap_pct,
        approximate,
        text,
    }
}

/// A lap's scored energy in a student's units: "0.629 g of hydrogen" for a hydrogen car,
/// "2.24 Wh at the joulemeter" for a battery car.
pub fn energy_words(
    energy_j: f64,
    battery: bool,
    h2: &crate::hydrogen::HydrogenSettings,
) -> String {
    if battery {
        format!("{:.2} Wh at the joulemeter", energy_j / 3600.0)
    } else {
        format!("{:.3} g of hydrogen", h2.mass_kg(energy_j) * 1e3)
    }
}

/// The DP's estimate in words for a student: "The DP estimates the least … at about X per
/// lap (Y at best)", said to be an estimate (the optimum on its grid), with the change on
/// a finer grid when known.
pub fn bound_text(
    amount: &str,
    score: f64,
    unit: &str,
    exact: bool,
    error_pct: Option<f64>,
) -> String {
    let within = error_pct
        .map(|e| format!(" It changes by {e:.2} % on a grid twice as fine."))
        .unwrap_or_default();
    let caveat = "This is the optimum of the lap on the DP's grid, an estimate rather than a proven bound: a strategy between its grid points can score slightly above it.";
    if exact {
        format!(
            "The DP estimates the least any strategy on this track can use at about {amount} per lap ({score:.1} {unit} at best). {caveat}{within}"
        )
    } else {
        format!(
            "The DP estimates the least a strategy within its controls can use at about {amount} per lap ({score:.1} {unit}); regeneration and mid-lap stops are outside them, so this design can do better still. {caveat}{within}"
        )
    }
}

/// The proven floor in words, to follow the DP's estimate: "No valid lap can use less than
/// X (Y at most): a proven floor …".
pub fn floor_text(f: &Floor, h2: &crate::hydrogen::HydrogenSettings) -> String {
    let amount = energy_words(f.energy_j, f.score_unit == "km/kWh", h2);
    format!(
        "No valid lap can use less than {amount} ({:.1} {} at most): a proven floor, the lap's resistances at the best efficiency of every part, which always holds but is loose.",
        f.score, f.score_unit
    )
}

/// The bound, and the same on a grid twice as fine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedBound {
    /// Whether the bound holds for every strategy the simulator accepts (up to the
    /// discretisation error).
    pub exact: bool,
    /// The bound on hydrogen per lap, J: the lower of the two grids' values.
    pub hydrogen_j: f64,
    /// The bound as a score, km/m³ (the DP's estimate of the best any strategy scores).
    pub km_per_m3: f64,
    /// Change of the hydrogen bound from coarse to fine, % of coarse: the stated
    /// discretisation error.
    pub discretisation_error_pct: f64,
    /// The bound in words.
    pub text: String,
    /// On the requested grid.
    pub coarse: Bound,
    /// On a grid with half the speed and current steps.
    pub fine: Bound,
}

fn validate(s: &BoundSettings) -> Result<(), Error> {
    if !(s.speed_step_mps.is_finite() && (0.005..=1.0).contains(&s.speed_step_mps)) {
        return Err(DesignError::OutOfRange {
            field: "bound.speed_step_mps".into(),
            value: s.speed_step_mps,
            valid: "[0.005, 1] m/s".into(),
        }
        .into());
    }
    if !(s.current_step_a.is_finite() && (0.1..=100.0).contains(&s.current_step_a)) {
        return Err(DesignError::OutOfRange {
            field: "bound.current_step_a".into(),
            value: s.current_step_a,
            valid: "[0.1, 100] A".into(),
        }
        .into());
    }
    if !(1..=200).contains(&s.bisection_iterations) {
        return Err(DesignError::OutOfRange {
            field: "bound.bisection_iterations".into(),
            value: s.bisection_iterations as f64,
            valid: "[1, 200]".into(),
        }
        .into());
    }
    if let Some(r) = s.max_runs {
        if !(1..=MAX_RUNS).contains(&r) {
            return Err(DesignError::OutOfRange {
                field: "bound.max_runs".into(),
                value: r as f64,
                valid: format!("1..={MAX_RUNS} runs, or none for no limit"),
            }
            .into());
        }
    }
    Ok(())
}

/// Most credits a flying-lap bound tries (docs/model.md#a-bound-for-flying-laps).
const CREDIT_SEARCH: usize = 8;

/// The most runs of motoring a bound may be limited to (each one adds two states per grid
/// speed).
pub const MAX_RUNS: usize = 16;

/// The bound (docs/model.md#bounds-that-hold): the largest dual value found over the
/// time multiplier λ and, for the hybrid, the store price μ; then the DP's strategy
/// re-simulated.
///
/// For fuel cell active the step objective is the step's hydrogen. For the hybrid each
/// step's hydrogen is priced against the charge it leaves in the store and minimised
/// over fuel-cell powers; the price starts where the fuel cell starts to serve demand and
/// then follows the λ search, set after each pass to the optimal energy manager's price on
/// the demand of the best DP lap so far (any price gives a valid bound; these make it
/// tight).
pub fn solve(sim: &mut Simulator, s: &BoundSettings) -> Result<Bound, Error> {
    solve_from(sim, s, None)
}

/// [`solve`], handing back the step physics it cached (empty if the grid was too large
/// or the memory refused), for a later pass on the same simulator and grid — the GA's
/// seed from the DP limited to its sections ([`crate::optimize::Optimizer::seed_from_bound_with`]).
pub fn solve_keeping_physics(
    sim: &mut Simulator,
    s: &BoundSettings,
) -> Result<(Bound, StepCache), Error> {
    let mut cache = StepCache::new();
    let b = solve_in(sim, s, None, &mut cache)?;
    Ok((b, cache))
}

/// [`solve`], its searches started from another grid's bound (`warm`) of the same design
/// and track: λ near that bound's, and for the hybrid its store price. Any start gives a
/// valid bound; a near one saves passes.
pub fn solve_from(
    sim: &mut Simulator,
    s: &BoundSettings,
    warm: Option<&Bound>,
) -> Result<Bound, Error> {
    solve_in(sim, s, warm, &mut StepCache::new())
}

/// [`solve_from`] with its step physics kept in `cache` (filled on its first pass).
fn solve_in(
    sim: &mut Simulator,
    s: &BoundSettings,
    warm: Option<&Bound>,
    cache: &mut StepCache,
) -> Result<Bound, Error> {
    validate(s)?;
    let limit = sim.target_time_s();
    if let Some(f) = sim.cannot_meet_time_limit() {
        return Err(no_lap_meets(limit, &f).into());
    }
    let pt = sim.powertrain().clone();
    // No store to price: fuel cell active, and a battery car (its pack gives what is asked).
    let fc_active = pt.configuration != Configuration::ParallelHybrid;
    let mut mu = warm
        .and_then(|b| b.store_price)
        .unwrap_or_else(|| initial_price(sim));
    let mut around = warm.map(|b| b.lambda_j_per_s).filter(|l| *l > 0.0);
    // The hybrid's store price: the optimal energy manager's on the demand of a DP lap
    // (none for fuel cell active), if it moved by more than 0.1 % from `mu`.
    let mut scratch = crate::powertrain::optimal::Scratch::default();
    // A copy to simulate DP laps on while the search reads the original.
    let mut resim = (!fc_active).then(|| sim.clone());
    let mut reprice = |sol: &DpSolution, mu: f64| -> Option<f64> {
        let resim = resim.as_mut()?;
        if !sol.complete {
            return None;
        }
        let strategy = controls_to_strategy(&sol.controls, resim.track().step_m);
        let (_, steps) = resim.simulate_recorded(&strategy);
        let e_m: Vec<f64> = steps.iter().map(|r| r.step.motor_energy_j).collect();
        let dt: Vec<f64> = steps.iter().map(|r| r.step.dt_s).collect();
        let (_, report) = crate::powertrain::hybrid_optimal(
            &e_m,
            &dt,
            pt.dcdc_efficiency,
            pt.supercap_efficiency,
            resim.fuel_cell(),
            0.0,
            &mut scratch,
            None,
        );
        ((report.price - mu).abs() > 1e-3 * mu).then_some(report.price)
    };
    let (mut best, mut dual, mut best_mu) = (None, f64::NEG_INFINITY, mu);
    // Flying laps: the credit on the kinetic energy at the lap line that relaxes "the lap
    // ends as fast as it starts" (docs/model.md#a-bound-for-flying-laps). Every credit
    // gives a valid bound; the largest is where the DP's own lap ends as fast as it
    // starts, so the credit is bisected on that (a lap that ends slower than it starts
    // had kinetic energy too cheap). One credit, the settings', without flying laps.
    let flying = sim.flying_laps();
    let mut credit = s
        .kinetic_credit_j_per_j
        .unwrap_or_else(|| Objective::of(sim, mu).per_wheel_joule(sim));
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    let mut best_credit = credit;
    let credits = if flying && s.kinetic_credit_j_per_j.is_none() {
        CREDIT_SEARCH
    } else {
        1
    };
    for _ in 0..credits {
        let sc = BoundSettings {
            kinetic_credit_j_per_j: flying.then_some(credit),
            ..*s
        };
        let mut at_credit: Option<(DpSolution, f64)> = None;
        // The step physics (`cache`) are computed on the first pass and read by every later
        // one. One search re-prices the store as it goes; another follows only if the price
        // still moves by more than `RESEARCH_PRICE` on its best lap (a few at most).
        for _ in 0..3 {
            let (sol, d, sol_mu) = search_lambda(sim, &sc, mu, limit, around, &mut reprice, cache)?;
            let next =
                reprice(&sol, sol_mu).filter(|m| (m - sol_mu).abs() > RESEARCH_PRICE * sol_mu);
            if at_credit.as_ref().is_none_or(|(_, best_d)| d > *best_d) {
                at_credit = Some((sol.clone(), d));
            }
            if d > dual || best.is_none() {
                dual = dual.max(d);
                best_mu = sol_mu;
                best_credit = credit;
                around = Some(sol.lambda_j_per_s).filter(|l| *l > 0.0);
                best = Some(sol);
            }
            match next {
                Some(m) => mu = m,
                None => break,
            }
        }
        let Some((sol, _)) = at_credit else { break };
        // Ends slower than it starts: kinetic energy was too cheap; faster: too dear.
        let (v0, v1) = (sol.start_mps, sol.end_mps);
        if (v0 - v1).abs() < 0.05 || hi / lo.max(1e-12) < 1.01 {
            break;
        }
        if v1 < v0 {
            lo = credit;
            credit = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * credit
            };
        } else {
            hi = credit;
            credit = 0.5 * (lo + hi);
        }
    }
    let best = best.expect("the search ran");
    let strategy = controls_to_strategy(&best.controls, sim.track().step_m);
    let result = sim.simulate(&strategy, true);
    // A true lower bound needs every strategy the simulator accepts inside the DP's
    // controls: regeneration and mid-lap stops are not (yet) among them.
    let exact = !pt.regeneration && sim.stops_m().len() <= 1;
    let hydrogen_j = dual.max(0.0);
    let (score, score_unit) = sim.score(sim.track().length_m, hydrogen_j);
    let km_per_m3 = if sim.scored_at_joulemeter() {
        0.0
    } else {
        score
    };
    Ok(Bound {
        objective: match pt.configuration {
            Configuration::FuelCellActive => "hydrogen",
            Configuration::ParallelHybrid => "hydrogen_with_priced_store",
            Configuration::BatteryElectric => "joulemeter",
        },
        exact,
        approximate: !exact,
        dp_objective_j: best.objective_j,
        dp_lap_time_s: best.lap_time_s,
        lambda_j_per_s: best.lambda_j_per_s,
        store_price: (!fc_active).then_some(best_mu),
        hydrogen_j,
        energy_j: hydrogen_j,
        km_per_m3,
        score,
        score_unit,
        strategy,
        controls: best.controls,
        result,
        settings: BoundSettings {
            kinetic_credit_j_per_j: flying.then_some(best_credit),
            ..*s
        },
        floor: floor(sim),
        refined_from_j: None,
    })
}

/// The current step the DP uses with settings `s` for this simulator's motor, A: the
/// settings' step, or a tenth of the motor's peak current where that would leave it fewer
/// than ten levels (unless the step is held as given).
pub fn current_step_used(sim: &Simulator, s: &BoundSettings) -> f64 {
    if s.fixed_current_step {
        s.current_step_a
    } else {
        dp::current_step_for(s.current_step_a, sim.motor().i_peak)
    }
}

/// The grid twice as fine as `s` for this simulator's motor: half the speed step and half
/// the current step the DP actually uses (a small motor's is a tenth of its peak current,
/// not the settings' step), held as given; the credit of a flying lap searched again.
pub fn finer_settings(sim: &Simulator, s: &BoundSettings) -> BoundSettings {
    let used = current_step_used(sim, s);
    BoundSettings {
        speed_step_mps: s.speed_step_mps / 2.0,
        current_step_a: used / 2.0,
        fixed_current_step: true,
        kinetic_credit_j_per_j: None,
        ..*s
    }
}

/// The estimate a strategy that used `energy_j` (J, scored) is judged against: `b` itself,
/// unless the strategy used less than it on an exact bound. Then the grid was too coarse
/// for this car and lap (the estimate is the optimum on its grid,
/// docs/model.md#the-dp-bound-is-an-estimate), and the DP is solved again on the grid
/// twice as fine ([`finer_settings`] of the default grid); the lower of the two is kept,
/// with the first grid's figure in [`Bound::refined_from_j`]. Refining can only lower the
/// figure, never raise it to flatter a search; if the finer grid cannot be solved, `b`
/// stands.
pub fn refine_if_beaten(sim: &mut Simulator, b: Bound, energy_j: f64) -> Bound {
    if !b.exact || energy_j >= b.energy_j {
        return b;
    }
    let fine_s = finer_settings(sim, &BoundSettings::default());
    match solve(sim, &fine_s) {
        Ok(mut fine) if fine.energy_j < b.energy_j => {
            fine.refined_from_j = Some(b.energy_j);
            fine
        }
        _ => b,
    }
}

/// The sentence a refined estimate's text goes on with, or nothing: "The optimiser's best
/// used less than the DP's first estimate of X, so …".
pub fn refined_text(b: &Bound, h2: &crate::hydrogen::HydrogenSettings) -> String {
    match b.refined_from_j {
        Some(first) => format!(
            " The best strategy found used less than the DP's first estimate of {}, so the DP was solved again with half its speed and current steps: the figure above is from that finer grid, {:.2} % lower.",
            energy_words(first, b.score_unit == "km/kWh", h2),
            100.0 * (first - b.energy_j) / first
        ),
        None => String::new(),
    }
}

/// The error for a design whose [fastest lap there can be](Simulator::fastest_lap) is
/// slower than the lap-time limit: no strategy meets it, and no search need look.
pub fn no_lap_meets(limit_s: f64, f: &crate::sim::FastestLap) -> DesignError {
    let message = match f.stalls_at_m {
        Some(x) => {
            // What holds the car there, from the track's own grade and the forces at rest:
            // a climb only where the road climbs (2 % or more; a walk-through found "would
            // make the climb" on a lap of gentle grades); elsewhere the grade in words.
            let place = if x < 0.5 {
                "no lap can leave the line".to_string()
            } else {
                format!("no lap can get past {x:.0} m")
            };
            let forces = |s: &crate::sim::Stall| {
                format!(
                    "from rest the motor at its current limit gives {:.1} N at the wheel against {:.1} N holding the car back there (rolling resistance, grade and cornering)",
                    s.drive_n, s.resistance_n
                )
            };
            match f.stall {
                Some(s) if s.grade_pct >= 2.0 => format!(
                    "no strategy can finish the lap: {place}, where the road climbs: a {:.1} % climb, even at the motor's current limit; {}; it needs more force at the wheel (a higher gear ratio, a stronger motor) or less holding it back (a lighter car)",
                    s.grade_pct,
                    forces(&s)
                ),
                Some(s) => {
                    let g = s.grade_pct;
                    let road = if g.abs() < 0.05 {
                        "on level road".to_string()
                    } else if g >= 0.5 {
                        format!("where the road climbs {g:.1} %")
                    } else if g <= -0.5 {
                        format!("where the road falls {:.1} %", -g)
                    } else {
                        format!("where the road is nearly level, {g:+.1} %")
                    };
                    format!(
                        "no strategy can finish the lap: {place} ({road}), even at the motor's current limit: the motor's force at the wheel there is less than the resistance; {}; a higher gear ratio, a stronger motor or a lighter car would let it through",
                        forces(&s)
                    )
                }
                None => {
                    format!("no strategy can finish the lap: {place}, even at the motor's current limit")
                }
            }
        }
        None => format!(
            "no strategy can meet {limit_s} s: the fastest lap this design can drive takes at least {:.1} s, at the motor's current limit and the speed limit throughout; raise the limit or make the car faster (motor, gear ratio, mass, drag)",
            f.lap_time_s
        ),
    };
    DesignError::Invalid {
        field: "event.lap_time_limit_s".into(),
        message,
    }
}

/// The bound on the requested grid and on one twice as fine, with the change between.
pub fn solve_with_refinement(
    sim: &mut Simulator,
    s: &BoundSettings,
) -> Result<RefinedBound, Error> {
    let coarse = solve(sim, s)?;
    let fine_s = BoundSettings {
        kinetic_credit_j_per_j: s.kinetic_credit_j_per_j,
        ..finer_settings(sim, s)
    };
    let fine = solve_from(sim, &fine_s, Some(&coarse))?;
    let err = 100.0 * (coarse.hydrogen_j - fine.hydrogen_j).abs() / fine.hydrogen_j.max(1e-9);
    let lower = if coarse.hydrogen_j <= fine.hydrogen_j {
        &coarse
    } else {
        &fine
    };
    let (hydrogen_j, km_per_m3, exact) = (lower.hydrogen_j, lower.km_per_m3, coarse.exact);
    let amount = energy_words(
        lower.energy_j,
        sim.scored_at_joulemeter(),
        sim.hydrogen_settings(),
    );
    Ok(RefinedBound {
        exact,
        hydrogen_j,
        km_per_m3,
        discretisation_error_pct: err,
        text: format!(
            "{} {}",
            bound_text(&amount, lower.score, lower.score_unit, exact, Some(err)),
            floor_text(&coarse.floor, sim.hydrogen_settings())
        ),
        coarse,
        fine,
    })
}
