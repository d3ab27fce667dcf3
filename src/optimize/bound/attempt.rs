//! The DP's estimate for the whole attempt (docs/model.md#a-bound-on-the-attempt): lap 1
//! from rest and the repeated laps under one total time, priced by one multiplier on time.
//!
//! For any multiplier λ ≥ 0 and kinetic credit `c`, the value of lap 1 (from rest, ending at
//! the lap line at any speed, credited `c·K(v_end)`), plus `n − 2` times the flying lap's
//! (started at any speed, charged `c·K(v_start)`, credited `c·K(v_end)`), plus the last
//! lap's (charged at its start, its end worth nothing), less `λ·T_target`, is below the
//! energy of every attempt on the DP's grid that meets the target: along an attempt the
//! charges and credits cancel, and each lap's value is below that lap's `H + λ·T` plus its
//! charge and credit. Laps that each start from rest at a stop are
//! `n` copies of one problem: `n` times the lap's estimate at the mean lap time.

use super::cache::StepCache;
use super::dp::{solve_many_cached, solve_many_ending, Control, DpSolution};
use super::lambda::LAMBDAS_PER_PASS;
use super::objective::{initial_price, Objective};
use super::{controls_to_strategy, solve, BoundSettings};
use crate::error::{DesignError, Error};
use crate::sim::Simulator;
use crate::strategy::Strategy;
use serde::Serialize;

/// The DP's estimate of the least energy over the attempt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptBound {
    /// Laps in the attempt.
    pub laps: u32,
    /// Whether the laps after the first are flying laps.
    pub flying: bool,
    /// The attempt's time limit, s.
    pub time_limit_s: f64,
    /// What it was solved for: the limit less the design's margin on every lap, s.
    pub target_s: f64,
    /// The estimate of the least scored energy over the attempt, J (hydrogen's lower heating
    /// value, or the joulemeter's energy): the largest dual value found.
    pub energy_j: f64,
    /// The estimate as the attempt's score.
    pub score: f64,
    /// Its unit (km/m³ or km/kWh).
    pub score_unit: &'static str,
    /// The multiplier on time at the DP's attempt, J/s.
    pub lambda_j_per_s: f64,
    /// The credit on a joule of kinetic energy at the lap line (flying laps), J per J.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kinetic_credit_j_per_j: Option<f64>,
    /// The DP's first lap at that multiplier: its time, s, and its energy, J.
    pub first_lap_time_s: f64,
    /// See [`AttemptBound::first_lap_time_s`].
    pub first_lap_energy_j: f64,
    /// The DP's repeated lap at that multiplier: its time, s, and its energy, J.
    pub repeated_lap_time_s: f64,
    /// See [`AttemptBound::repeated_lap_time_s`].
    pub repeated_lap_energy_j: f64,
    /// The DP's first lap as sections.
    pub first_lap_strategy: Strategy,
    /// The DP's repeated lap as sections.
    pub repeated_lap_strategy: Strategy,
    /// The lap's bound is exact in the DP's sense (no regeneration, no mid-lap stops).
    pub exact: bool,
    /// The DP's last lap at that multiplier (its end not credited): its time, s, and its
    /// energy, J.
    pub last_lap_time_s: f64,
    /// See [`AttemptBound::last_lap_time_s`].
    pub last_lap_energy_j: f64,
    /// The DP's first lap, step by step (to seed a search).
    #[serde(skip)]
    pub(crate) first_controls: Vec<Control>,
    /// The DP's last lap, step by step.
    #[serde(skip)]
    pub(crate) last_controls: Vec<Control>,
}

/// Passes of the attempt's λ search at most (each prices [`LAMBDAS_PER_PASS`] multipliers).
const PASSES: usize = 8;

/// The DP's estimate for the attempt of the simulator's design and track (docs/model.md#a-bound-on-the-attempt):
/// the per-lap bound at the attempt's mean lap time first (its kinetic credit and store
/// price are kept), then, for flying laps, a search on one multiplier for the whole attempt
/// until lap 1 and the repeated laps together meet the target.
pub fn solve_attempt(sim: &Simulator, s: &BoundSettings) -> Result<AttemptBound, Error> {
    let n = sim.attempt_lap_count();
    let target = sim.attempt_target_s();
    if target <= 0.0 {
        return Err(DesignError::Invalid {
            field: "event.attempt_time_limit_s".into(),
            message: format!(
                "the attempt's limit of {:.1} s leaves no time once the margin of {:.1} s on each of its {n} laps is kept",
                sim.attempt_limit_s(),
                sim.lap_time_margin_s()
            ),
        }
        .into());
    }
    let mean = target / f64::from(n);
    let mut lap_sim = sim.clone();
    lap_sim.set_lap_time_limit_s(mean + sim.lap_time_margin_s());
    let lap = solve(&mut lap_sim, s)?;
    let score_of = |e: f64| sim.score(f64::from(n) * sim.track().length_m, e);
    let unit = score_of(1.0).1;
    let base = AttemptBound {
        laps: n,
        flying: sim.flying_laps(),
        time_limit_s: sim.attempt_limit_s(),
        target_s: target,
        energy_j: f64::from(n) * lap.energy_j,
        score: score_of(f64::from(n) * lap.energy_j).0,
        score_unit: unit,
        lambda_j_per_s: lap.lambda_j_per_s,
        kinetic_credit_j_per_j: lap.settings.kinetic_credit_j_per_j,
        first_lap_time_s: lap.dp_lap_time_s,
        first_lap_energy_j: lap.dp_objective_j,
        repeated_lap_time_s: lap.dp_lap_time_s,
        repeated_lap_energy_j: lap.dp_objective_j,
        first_lap_strategy: lap.strategy.clone(),
        repeated_lap_strategy: lap.strategy.clone(),
        exact: lap.exact,
        last_lap_time_s: lap.dp_lap_time_s,
        last_lap_energy_j: lap.dp_objective_j,
        first_controls: lap.controls.clone(),
        last_controls: lap.controls.clone(),
    };
    if !sim.flying_laps() || n == 1 {
        return Ok(base);
    }
    let sc = BoundSettings {
        kinetic_credit_j_per_j: lap.settings.kinetic_credit_j_per_j,
        max_runs: None,
        ..*s
    };
    let objective = Objective::of(sim, lap.store_price.unwrap_or_else(|| initial_price(sim)));
    let mut cache = StepCache::new();
    // Laps 2 to n − 1 are flying laps charged and credited alike; the last one's speed
    // over the line is worth nothing, so its end is not credited (its own pass).
    let k = f64::from(n - 2);
    // (λ, attempt time, the flying lap's solution with lap 1's inside, the last lap's) of
    // every multiplier tried.
    let mut tried: Vec<(f64, f64, DpSolution, DpSolution)> = Vec::new();
    let mut dual = f64::NEG_INFINITY;
    let mut run = |lambdas: &[f64], tried: &mut Vec<(f64, f64, DpSolution, DpSolution)>| {
        let laps = solve_many_cached(sim, &sc, lambdas, &objective, Some(&mut cache));
        let last = solve_many_ending(sim, &sc, lambdas, &objective, Some(&mut cache), Some(0.0));
        for (sol, end) in laps.into_iter().zip(last) {
            let Some(first) = sol.from_rest.as_deref() else {
                continue;
            };
            let value = first.value_j + k * sol.value_j + end.value_j;
            if value.is_finite() {
                dual = dual.max(value - sol.lambda_j_per_s * target);
            }
            let time = if first.complete && sol.complete && end.complete {
                first.lap_time_s + k * sol.lap_time_s + end.lap_time_s
            } else {
                f64::INFINITY
            };
            tried.push((sol.lambda_j_per_s, time, sol, end));
        }
    };
    let l0 = lap.lambda_j_per_s.max(1.0);
    let first: Vec<f64> = (0..LAMBDAS_PER_PASS)
        .map(|i| l0 * 0.6 * (2.5f64).powf(i as f64 / (LAMBDAS_PER_PASS - 1) as f64))
        .collect();
    run(&first, &mut tried);
    for _ in 1..PASSES {
        let lo = tried
            .iter()
            .filter(|t| t.1 > target)
            .map(|t| t.0)
            .fold(0.0f64, f64::max);
        let hi = tried
            .iter()
            .filter(|t| t.1 <= target)
            .map(|t| t.0)
            .fold(f64::INFINITY, f64::min);
        let lambdas: Vec<f64> = if hi.is_infinite() {
            (1..=LAMBDAS_PER_PASS)
                .map(|i| lo * 2f64.powi(i as i32))
                .collect()
        } else if lo == 0.0 {
            (1..=LAMBDAS_PER_PASS)
                .map(|i| hi * 0.5f64.powi(i as i32))
                .collect()
        } else if hi - lo <= 1e-2 * hi {
            break;
        } else {
            (1..=LAMBDAS_PER_PASS)
                .map(|i| lo + (hi - lo) * i as f64 / (LAMBDAS_PER_PASS + 1) as f64)
                .collect()
        };
        run(&lambdas, &mut tried);
    }
    // The smallest multiplier whose attempt meets the target: the DP's attempt.
    let Some((lambda, _, sol, end)) = tried
        .into_iter()
        .filter(|t| t.1 <= target)
        .min_by(|a, b| a.0.total_cmp(&b.0))
    else {
        return Err(DesignError::Invalid {
            field: "event.attempt_time_limit_s".into(),
            message: format!(
                "no attempt on the bound's grid meets {target:.1} s (the attempt's limit less the margin on every lap)"
            ),
        }
        .into());
    };
    let first = sol
        .from_rest
        .as_deref()
        .expect("a flying lap's pass solves from rest");
    let step_m = sim.track().step_m;
    let energy = dual.max(0.0);
    Ok(AttemptBound {
        energy_j: energy,
        score: score_of(energy).0,
        lambda_j_per_s: lambda,
        first_lap_time_s: first.lap_time_s,
        first_lap_energy_j: first.objective_j,
        repeated_lap_time_s: sol.lap_time_s,
        repeated_lap_energy_j: sol.objective_j,
        first_lap_strategy: controls_to_strategy(&first.controls, step_m),
        repeated_lap_strategy: controls_to_strategy(&sol.controls, step_m),
        last_lap_time_s: end.lap_time_s,
        last_lap_energy_j: end.objective_j,
        first_controls: first.controls.clone(),
        last_controls: end.controls,
        ..base
    })
}
