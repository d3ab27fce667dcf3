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

use crate::error::{DesignError, Error};
use crate::powertrain::optimal::StorePrice;
use crate::powertrain::Configuration;
use crate::sim::{LapResult, MotorSteps, Resistances, Simulator, Step, StepControl, StepEnd};
use crate::strategy::{Section, Strategy};
use serde::{Deserialize, Serialize};

/// Grid and search settings of the bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BoundSettings {
    /// Speed grid step, m/s.
    pub speed_step_mps: f64,
    /// Motor current step, A (levels from one step up to the peak current).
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
}

impl Default for BoundSettings {
    fn default() -> Self {
        Self {
            speed_step_mps: 0.1,
            current_step_a: 5.0,
            bisection_iterations: 24,
            max_runs: None,
        }
    }
}

/// One step's control in the DP solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Control {
    /// Freewheel.
    Coast,
    /// Motor at this current, A.
    Motor(f64),
    /// Brake to rest at the lap line from here.
    Brake,
}

/// The DP solution for one multiplier.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DpSolution {
    /// Time multiplier λ, J/s.
    pub lambda_j_per_s: f64,
    /// The objective of the optimal policy (H, without λT), J, as the DP evaluates it.
    pub objective_j: f64,
    /// Its lap time, s, as the DP evaluates it.
    pub lap_time_s: f64,
    /// Control per step, followed forward from the standing start.
    pub controls: Vec<Control>,
    /// Whether the forward pass reached the stop at the end of the lap.
    pub complete: bool,
    /// The DP's cost-to-go from the standing start, H + λT, J (infinite if no policy
    /// on the grid reaches the stop).
    pub value_j: f64,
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
    /// The optimal control of every step (for [`project`]).
    #[serde(skip)]
    pub controls: Vec<Control>,
    /// That strategy re-simulated by the simulator (continuous speed).
    pub result: LapResult,
    /// The bound on hydrogen per lap, J: the largest dual value found, `V(λ, μ) − λ·T_limit`.
    pub hydrogen_j: f64,
    /// The bound as a score: no strategy scores above it, km/m³.
    pub km_per_m3: f64,
    /// The grid used.
    pub settings: BoundSettings,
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

/// The gap of a strategy's hydrogen (J) to a bound, in words a student can act on.
/// Below an exact bound only the discretisation can put a strategy; a bound that is not
/// exact (regeneration or mid-lap stops, which the DP's controls leave out) says so.
pub fn gap(hydrogen_j: f64, bound_hydrogen_j: f64, approximate: bool) -> Gap {
    let gap_pct = 100.0 * (hydrogen_j - bound_hydrogen_j) / bound_hydrogen_j;
    let text = if gap_pct >= 0.0 {
        format!("{gap_pct:.2} % more hydrogen than the least any strategy could use")
    } else if approximate {
        format!(
            "{:.2} % less hydrogen than the bound, which leaves out regeneration or mid-lap stops on this design and so is not a true bound here",
            -gap_pct
        )
    } else {
        format!(
            "{:.2} % less hydrogen than the bound, within its discretisation",
            -gap_pct
        )
    };
    Gap {
        gap_pct,
        approximate,
        text,
    }
}

/// The bound in words for a student: "No strategy on this track can use less than X g
/// of hydrogen per lap (Y km/m³)".
pub fn bound_text(hydrogen_g: f64, km_per_m3: f64, exact: bool, error_pct: Option<f64>) -> String {
    let within = error_pct
        .map(|e| format!(", within {e:.2} % (the DP's grid)"))
        .unwrap_or_default();
    if exact {
        format!(
            "No strategy on this track can use less than {hydrogen_g:.3} g of hydrogen per lap ({km_per_m3:.1} km/m³ at best){within}."
        )
    } else {
        format!(
            "No strategy within the DP's controls can use less than {hydrogen_g:.3} g of hydrogen per lap ({km_per_m3:.1} km/m³); regeneration and mid-lap stops are outside them, so this is not a true bound for this design{within}."
        )
    }
}

/// The bound, and the same on a grid twice as fine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedBound {
    /// Whether the bound holds for every strategy the simulator accepts (up to the
    /// discretisation error).
    pub exact: bool,
    /// The bound on hydrogen per lap, J: the lower of the two grids' values.
    pub hydrogen_j: f64,
    /// The bound as a score, km/m³ (no strategy scores above it).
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
            valid: "1..=200".into(),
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

/// The most runs of motoring a bound may be limited to (each one adds two states per grid
/// speed).
pub const MAX_RUNS: usize = 16;

/// What the DP minimises per step besides `λ·Δt`.
#[derive(Debug, Clone)]
pub enum Objective {
    /// Fuel cell active: the step's hydrogen (4.6), exact — the fuel cell follows the
    /// demand through its converter.
    Hydrogen {
        /// DC-DC efficiency.
        eta_d: f64,
        /// The fuel cell.
        fc: crate::fuel_cell::FuelCell,
    },
    /// Parallel hybrid: the step's hydrogen less the price of the charge it leaves in the
    /// store, minimised over fuel-cell powers (docs/model.md#bounds-that-hold). For any
    /// price ≥ 0 the lap's sum is a lower bound on the hydrogen of any schedule that
    /// ends at or above the starting charge.
    Priced(StorePrice),
}

impl Objective {
    /// The objective of the simulator's configuration; the hybrid's at price `mu`.
    pub fn of(sim: &Simulator, mu: f64) -> Objective {
        let pt = sim.powertrain();
        match pt.configuration {
            Configuration::FuelCellActive => Objective::Hydrogen {
                eta_d: pt.dcdc_efficiency,
                fc: sim.fuel_cell().clone(),
            },
            Configuration::ParallelHybrid => Objective::Priced(StorePrice::new(
                sim.fuel_cell(),
                pt.dcdc_efficiency,
                pt.supercap_efficiency,
                mu,
            )),
        }
    }

    /// The step's cost for motor energy `e_m` (J) over `dt` (s), J.
    #[inline(always)]
    fn step_j(&self, e_m: f64, dt: f64) -> f64 {
        match self {
            Objective::Hydrogen { eta_d, fc } => {
                if e_m <= 0.0 {
                    return 0.0;
                }
                let e_fc = e_m / eta_d;
                e_fc / fc.efficiency(e_fc / dt)
            }
            Objective::Priced(p) => p.step_cost_j(e_m, dt),
        }
    }

    /// What a cache keeps of a step (`e_m` J over `dt` s, both already single precision)
    /// so that [`Objective::cost_of_kept`] gives its cost: fuel cell active the cost
    /// itself (no price in it), the hybrid its demand (the price changes between passes).
    #[inline(always)]
    fn kept(&self, e_m: f64, dt: f64) -> f64 {
        let x = match self {
            Objective::Hydrogen { .. } => self.step_j(e_m, dt),
            Objective::Priced(p) if dt > 0.0 => p.demand_w(e_m, dt),
            Objective::Priced(_) => 0.0,
        };
        x as f32 as f64
    }

    /// The cost of a step kept as `x` ([`Objective::kept`]) over `dt` s, J.
    #[inline(always)]
    fn cost_of_kept(&self, x: f64, dt: f64) -> f64 {
        match self {
            Objective::Hydrogen { .. } => x,
            Objective::Priced(p) if dt > 0.0 => p.cost_at_demand_j(x, dt),
            Objective::Priced(_) => 0.0,
        }
    }
}

/// The price at which the hybrid's fuel cell starts to serve demand (1/η at its best
/// efficiency): where the bound's search for the store price starts.
fn initial_price(sim: &Simulator) -> f64 {
    sim.fuel_cell().hydrogen_hull().min_ratio()
}

/// Solve the DP for one multiplier λ (J/s), the hybrid's steps priced at the price where
/// its fuel cell starts to serve demand.
pub fn solve_fixed(sim: &Simulator, s: &BoundSettings, lambda: f64) -> DpSolution {
    solve_priced(sim, s, lambda, &Objective::of(sim, initial_price(sim)))
}

/// Solve the DP for one multiplier λ (J/s) and one step objective.
pub fn solve_priced(
    sim: &Simulator,
    s: &BoundSettings,
    lambda: f64,
    objective: &Objective,
) -> DpSolution {
    solve_many(sim, s, &[lambda], objective)
        .pop()
        .expect("one solution per multiplier")
}

/// Solve the DP for several multipliers λ (J/s) in one backward pass: each state's
/// transitions (the step physics and the step objective, which do not depend on λ) are
/// computed once and priced for every λ. Each solution is the one [`solve_priced`] would
/// give for its λ alone, bit for bit.
pub fn solve_many(
    sim: &Simulator,
    s: &BoundSettings,
    lambdas: &[f64],
    objective: &Objective,
) -> Vec<DpSolution> {
    solve_many_cached(sim, s, lambdas, objective, None)
}

/// [`solve_many`], reading each state's step physics from `cache` once it holds them for
/// this grid (and filling it on the first pass that finds it empty, if it fits in
/// [`StepCache::MAX_BYTES`] and the memory is there): the same solutions bit for bit,
/// whatever the objective's price. A cache belongs to one simulator and one set of
/// settings: only the grid's shape is checked, so pass a new one for any other.
pub fn solve_many_cached(
    sim: &Simulator,
    s: &BoundSettings,
    lambdas: &[f64],
    objective: &Objective,
    mut cache: Option<&mut StepCache>,
) -> Vec<DpSolution> {
    const L: usize = LAMBDAS_PER_PASS;
    if s.max_runs.is_some() {
        // A limit on runs multiplies the states by 2(runs + 1): one multiplier a pass
        // keeps the table within about what an unlimited pass of eight takes (1.5 times
        // it at five runs).
        return lambdas
            .iter()
            .flat_map(|&l| {
                solve_lanes::<1, true>(sim, s, [l], objective, cache.as_deref_mut(), &[])
            })
            .collect();
    }
    if lambdas.len() == 1 {
        return solve_lanes::<1, false>(sim, s, [lambdas[0]], objective, cache, &[]);
    }
    let mut out = Vec::with_capacity(lambdas.len());
    for chunk in lambdas.chunks(L) {
        // A short chunk repeats its last multiplier in the spare lanes.
        let lanes: [f64; L] = std::array::from_fn(|l| chunk[l.min(chunk.len() - 1)]);
        let sols = solve_lanes::<L, false>(sim, s, lanes, objective, cache.as_deref_mut(), &[]);
        out.extend(sols.into_iter().take(chunk.len()));
    }
    out
}

/// The DP limited to `s.max_runs` runs of motoring (at least one) for one multiplier λ
/// (J/s), solved once and followed from the start with each run budget of `budgets`
/// (each at most the limit): one solution per budget, in order, each the one
/// [`solve_many_cached`] gives with that budget as its limit, bit for bit (a budget's
/// optimum reads only the table's states of that many runs or fewer).
pub fn solve_run_budgets(
    sim: &Simulator,
    s: &BoundSettings,
    lambda: f64,
    objective: &Objective,
    cache: Option<&mut StepCache>,
    budgets: &[usize],
) -> Vec<DpSolution> {
    let s = BoundSettings {
        max_runs: Some(s.max_runs.unwrap_or(1).max(1)),
        ..*s
    };
    if budgets.is_empty() {
        return Vec::new();
    }
    solve_lanes::<1, true>(sim, &s, [lambda], objective, cache, budgets)
}

/// The step physics of every grid state's transitions, kept between the backward passes
/// of a bound's λ searches: they do not depend on λ or on the store price, and were most
/// of a pass. Per state, one slot per control (coast, then each current): the next speed
/// (NaN: no such transition), the step time and what the step's cost is computed from
/// (fuel cell active: the hydrogen itself; the hybrid: the demand, priced anew each pass);
/// and the time to brake to the stop (NaN: not allowed). Single precision, which the
/// backward pass uses whether or not it caches (a relative 6·10⁻⁸, far under the grid's
/// own error), so a cached pass is the uncached one bit for bit.
#[derive(Debug, Default)]
pub struct StepCache {
    moves: Vec<[f32; 3]>,
    brake: Vec<f32>,
    /// (steps, grid speeds, controls) of the grid it was filled on.
    shape: (usize, usize, usize),
}

impl StepCache {
    /// The most memory a cache may take, bytes: the default grid on a 2.2 km lap takes
    /// about 70 MB; a finer grid is solved without one.
    pub const MAX_BYTES: usize = 96 << 20;

    /// An empty cache (filled by the first pass that uses it).
    pub fn new() -> StepCache {
        StepCache::default()
    }

    fn filled_for(&self, shape: (usize, usize, usize)) -> bool {
        self.shape == shape && !self.brake.is_empty()
    }

    /// Whether a pass has filled it.
    pub fn is_filled(&self) -> bool {
        !self.brake.is_empty()
    }
}

/// [`solve_many`] for `NL` multipliers, one per lane: the cost-to-go of one state for
/// every lane sits in one array, so a transition is priced for all of them in one
/// branch-free loop where the two grid speeds it falls between are reachable in every
/// lane (everywhere but the last few metres before the stop).
///
/// With a limit on runs, the table's sub-states of `r` runs still allowed depend only on
/// those of `r` or fewer, so the one table holds the optimum for every smaller budget:
/// the forward pass is run from the start with each budget in `budgets` (clamped to the
/// limit; none given, the limit itself), lane after lane within each budget.
fn solve_lanes<const NL: usize, const LIMITED: bool>(
    sim: &Simulator,
    s: &BoundSettings,
    lambdas: [f64; NL],
    objective: &Objective,
    cache: Option<&mut StepCache>,
    budgets: &[usize],
) -> Vec<DpSolution> {
    let track = sim.track();
    let n = track.steps();
    let ds = track.step_m;
    let v_max = sim.speed_limit_mps().min(30.0);
    let dv = s.speed_step_mps;
    let nv = (v_max / dv).floor() as usize + 1;
    let i_peak = sim.motor().i_peak;
    let mut currents = Vec::new();
    let mut c = s.current_step_a;
    while c <= i_peak + 1e-9 {
        currents.push(c);
        c += s.current_step_a;
    }
    let m_coast = sim.coast_mass_kg();
    let lap = track.length_m;
    const INF: f64 = f64::INFINITY;
    // Sub-states of a grid state. Without a limit on runs, one. With one of `r_max` runs,
    // the runs still allowed (0..=r_max) and whether the last step was engaged:
    // sub-state `2r + on`. A coasting step leads to (r, off); a motoring one to (r, on)
    // from on, or to (r − 1, on) from off (a new run).
    // (`LIMITED` says at compile time whether there is a limit, so that the unlimited
    // pass keeps its one sub-state's loops free of the limit's bookkeeping.)
    let nr = if LIMITED {
        s.max_runs.map_or(1, |r| r.min(MAX_RUNS) + 1)
    } else {
        1
    };
    let ns = if LIMITED { 2 * nr } else { 1 };
    // Laid out off states first, then on states, each by runs allowed: a transition
    // reaches the same `nr` sub-states side by side, for every budget at once.
    let off_sub = |r: usize| if LIMITED { r } else { 0 };
    let on_sub = |r: usize| if LIMITED { nr + r } else { 0 };
    let start_sub = if LIMITED { off_sub(nr - 1) } else { 0 };
    // The sub-state a control leads to from sub-state `sub`, if allowed.
    let next_sub = |sub: usize, motor: bool| -> Option<usize> {
        if !LIMITED {
            return Some(0);
        }
        let (r, on) = (sub % nr, sub >= nr);
        match (motor, on) {
            (false, _) => Some(off_sub(r)),
            (true, true) => Some(on_sub(r)),
            (true, false) => (r > 0).then(|| on_sub(r - 1)),
        }
    };
    // Cost-to-go at every node for every λ: row i (nv states of ns sub-states, each with
    // its lanes) is node i's; row n is "at rest at the lap line".
    let row = nv * ns;
    let mut table = vec![[INF; NL]; (n + 1) * row];
    for sub in 0..ns {
        table[n * row + sub] = [0.0; NL];
    }
    // Whether every state of a row's sub-state is reachable in every lane (the fast
    // path's test).
    let mut finite_row = vec![false; (n + 1) * ns];
    // Where speed `v` falls on the grid: (cell, weight of the next cell), or `None` past
    // the top (exactly on the last grid speed: that cell, weight 0).
    let per_dv = 1.0 / dv;
    let locate = |v: f64| -> Option<(usize, f64)> {
        let f = v * per_dv;
        let j = f as usize;
        if j + 1 >= nv {
            return (j < nv && (f - j as f64) < 1e-9).then_some((j, 0.0));
        }
        Some((j, f - j as f64))
    };
    // The interpolated cost-to-go of lane `l`, sub-state `sub`, in row `vals`.
    let interp_at = |vals: &[[f64; NL]], cell: Option<(usize, f64)>, sub: usize, l: usize| -> f64 {
        let Some((j, t)) = cell else {
            return INF;
        };
        let a = vals[j * ns + sub][l];
        let b = if j + 1 < nv {
            vals[(j + 1) * ns + sub][l]
        } else {
            a
        };
        interp_pair(a, b, t)
    };
    // Suffix maxima over the rest of the lap of the speed-independent resistance and of
    // |curvature|: braking to the stop from (x, v) keeps a constant deceleration
    // v²/(2d) — and takes exactly 2d/v — only if that deceleration beats every
    // resistance still ahead; rolling + grade ahead, plus aero and cornering at today's
    // (the highest) speed, bound them from above, so the test is sufficient.
    let mut static_ahead = vec![f64::NEG_INFINITY; n + 1];
    let mut kappa_ahead = vec![0.0f64; n + 1];
    for i in (0..n).rev() {
        static_ahead[i] = static_ahead[i + 1].max(sim.static_resistance_n(i));
        kappa_ahead[i] = kappa_ahead[i + 1].max(track.curvature_per_m[i].abs());
    }
    let cmap = sim.cornering_map();
    // Braking to the stop from node `i` at `v`, if allowed: (its time, its objective).
    // The lap's first braking step needs `M·v²/(2d)` less the resistances there from the
    // brakes; more than the tyres give (`μ·W·cos θ`) and the lap is not valid, so the DP
    // leaves it out (the later steps are not checked: a bound may only be optimistic).
    let brake_at = |i: usize, v: f64| -> Option<(f64, f64)> {
        if v <= 0.0 {
            return None;
        }
        let remaining = lap - i as f64 * ds;
        let decel_force = m_coast * v * v / (2.0 * remaining);
        let here = sim.resistances(i, v, v * v).total_n();
        if decel_force - here > sim.braking_grip_n(i) {
            return None;
        }
        let worst_ahead = static_ahead[i] + sim.aero_n(v) + cmap.drag_n(v, kappa_ahead[i]);
        (decel_force - worst_ahead >= 0.0).then(|| {
            // Braking draws no motor energy; the hybrid may still charge meanwhile.
            let t_brake = 2.0 * remaining / v;
            (t_brake, objective.step_j(0.0, t_brake))
        })
    };
    // Every transition out of node `i` at `v` that stays on the grid: (the control's slot,
    // control, next speed, step time, motor energy), rounded to single precision as the
    // backward pass keeps them when `round`.
    let single = |x: f64| x as f32 as f64;
    let transitions = |i: usize,
                       v: f64,
                       round: bool,
                       batch: &mut MotorSteps,
                       out: &mut Vec<(usize, Control, f64, f64, f64)>| {
        out.clear();
        let vv = v * v;
        let res = sim.resistances(i, v, vv);
        let mut keep = |k: usize, ctl: Control, v1: f64, dt: f64, e_m: f64| {
            let (v1, dt, e_m) = if round {
                (single(v1), single(dt), single(e_m))
            } else {
                (v1, dt, e_m)
            };
            if v1 <= v_max {
                out.push((k, ctl, v1, dt, e_m));
            }
        };
        if let Some((ctl, st)) = evaluate(sim, i, v, vv, &res, None) {
            keep(0, ctl, st.v_next_mps, st.dt_s, st.motor_energy_j);
        }
        // Currents clearly over what the motor takes at this speed would be held to
        // it, which `evaluate` refuses: not stepped at all (the levels rise, so
        // every one past the first such is too). The margin leaves any level at
        // the limit itself to the step's own test. The rest are stepped together
        // ([`Simulator::motor_steps`], `evaluate`'s physics bit for bit).
        let over = sim.current_limit_at_a(v) + 1e-6;
        let levels = &currents[..currents.partition_point(|&c| c <= over)];
        sim.motor_steps(v, vv, &res, levels, batch);
        for (k, &a) in levels.iter().enumerate() {
            if batch.ok[k] {
                let (v1, dt, e_m) = (batch.v_next_mps[k], batch.dt_s[k], batch.motor_energy_j[k]);
                keep(k + 1, Control::Motor(a), v1, dt, e_m);
            }
        }
    };
    let step_cost = |e_m: f64, dt: f64| objective.step_j(e_m, dt);
    let mut raw = Vec::with_capacity(currents.len() + 1);
    let mut batch = MotorSteps::default();
    let mut moves = Vec::with_capacity(currents.len() + 1);
    let nk = currents.len() + 1;
    let shape = (n, nv, nk);
    // The cache to read (already filled for this grid) or to fill on this pass.
    let (mut reading, mut filling) = (None, None);
    if let Some(c) = cache {
        if c.filled_for(shape) {
            reading = Some(&*c);
        } else if (n * nv * (nk * 12 + 4)) <= StepCache::MAX_BYTES {
            // Memory refused (a browser tab near its limit) leaves the cache empty and the
            // passes computing their physics, rather than aborting the module.
            let (mut moves, mut brake) = (Vec::new(), Vec::new());
            if moves.try_reserve_exact(n * nv * nk).is_ok()
                && brake.try_reserve_exact(n * nv).is_ok()
            {
                moves.resize(n * nv * nk, [f32::NAN; 3]);
                brake.resize(n * nv, f32::NAN);
                (c.moves, c.brake, c.shape) = (moves, brake, shape);
                filling = Some(c);
            }
        }
    }
    // Per target run budget, the best coasting and motoring continuations of a state.
    // (Without a limit everything goes into `coast_into[0]`, which starts at the brake.)
    let mut coast_into = [[INF; NL]; MAX_RUNS + 1];
    let mut motor_into = [[INF; NL]; MAX_RUNS + 1];
    // The next row's differences between neighbouring grid speeds, per sub-state whose
    // row is finite: what the interpolation adds a fraction of (zero at the top speed,
    // where it reads one cell), taken once a row instead of once a transition.
    let mut step_up = vec![[0.0; NL]; row];
    for i in (0..n).rev() {
        let (done, rest) = table.split_at_mut((i + 1) * row);
        let ahead = &rest[..row];
        let cur = &mut done[i * row..];
        let fast_row = &finite_row[(i + 1) * ns..(i + 2) * ns];
        // Whether every budget's off (then on) sub-state of the next row is finite.
        let fast_runs = [
            (0..nr).all(|r| fast_row[off_sub(r)]),
            (0..nr).all(|r| fast_row[on_sub(r)]),
        ];
        for sub in (0..ns).filter(|&sub| fast_row[sub]) {
            for j in 0..nv {
                let a = &ahead[j * ns + sub];
                let b = if j + 1 < nv {
                    &ahead[(j + 1) * ns + sub]
                } else {
                    a
                };
                let d = &mut step_up[j * ns + sub];
                for l in 0..NL {
                    d[l] = b[l] - a[l];
                }
            }
        }
        for j in 0..nv {
            let v = j as f64 * dv;
            let state = i * nv + j;
            // The state's brake time and transitions (next speed, step time, motor
            // energy), in single precision, from the cache or the physics.
            let t_brake = match &reading {
                Some(c) => c.brake[state] as f64,
                None => brake_at(i, v).map_or(f64::NAN, |(t, _)| single(t)),
            };
            let brake = if t_brake.is_nan() {
                [INF; NL]
            } else {
                let h = objective.step_j(0.0, t_brake);
                lambdas.map(|l| h + l * t_brake)
            };
            moves.clear();
            match &reading {
                Some(c) => {
                    for (k, m) in c.moves[state * nk..(state + 1) * nk].iter().enumerate() {
                        if !m[0].is_nan() {
                            let dt = m[1] as f64;
                            let h = objective.cost_of_kept(m[2] as f64, dt);
                            moves.push((m[0] as f64, dt, h, k > 0));
                        }
                    }
                }
                None => {
                    transitions(i, v, true, &mut batch, &mut raw);
                    for &(k, _, v1, dt, e_m) in &raw {
                        let x = objective.kept(e_m, dt);
                        let h = objective.cost_of_kept(x, dt);
                        if let Some(c) = filling.as_deref_mut() {
                            c.moves[state * nk + k] = [v1 as f32, dt as f32, x as f32];
                        }
                        moves.push((v1, dt, h, k > 0));
                    }
                    if let Some(c) = filling.as_deref_mut() {
                        c.brake[state] = t_brake as f32;
                    }
                }
            }
            for r in 0..nr {
                coast_into[r] = brake;
                motor_into[r] = [INF; NL];
            }
            for &(v1, dt, h, motor) in &moves {
                // Past the grid's top the cost-to-go is infinite: never better.
                let Some((j1, t)) = locate(v1) else {
                    continue;
                };
                let base = if motor { on_sub(0) } else { off_sub(0) };
                if LIMITED && NL == 1 && fast_runs[usize::from(motor)] {
                    // One multiplier, every budget's grid values finite: the budgets side
                    // by side, in one loop (the arithmetic of the loop below, lane 0).
                    let at = j1 * ns + base;
                    let (a, d) = (&ahead[at..at + nr], &step_up[at..at + nr]);
                    let best = if motor {
                        &mut motor_into[..nr]
                    } else {
                        &mut coast_into[..nr]
                    };
                    let base_cost = h + lambdas[0] * dt;
                    for r in 0..nr {
                        let cost = base_cost + (a[r][0] + t * d[r][0]);
                        best[r][0] = if cost < best[r][0] { cost } else { best[r][0] };
                    }
                    continue;
                }
                for r in 0..nr {
                    let sub = base + r;
                    let a = &ahead[j1 * ns + sub];
                    let b = if j1 + 1 < nv {
                        &ahead[(j1 + 1) * ns + sub]
                    } else {
                        a
                    };
                    let best = if LIMITED && motor {
                        &mut motor_into[r]
                    } else {
                        &mut coast_into[r]
                    };
                    if fast_row[sub] {
                        // Both grid values finite in every lane: plain interpolation (the
                        // same arithmetic as `interp_pair`'s first line).
                        let d = &step_up[j1 * ns + sub];
                        for l in 0..NL {
                            let cost = h + lambdas[l] * dt + (a[l] + t * d[l]);
                            best[l] = if cost < best[l] { cost } else { best[l] };
                        }
                    } else {
                        for l in 0..NL {
                            let cost = h + lambdas[l] * dt + interp_pair(a[l], b[l], t);
                            if cost < best[l] {
                                best[l] = cost;
                            }
                        }
                    }
                }
            }
            if !LIMITED {
                cur[j] = coast_into[0];
                continue;
            }
            for sub in 0..ns {
                let r = sub % nr;
                let slot = &mut cur[j * ns + sub];
                *slot = coast_into[r];
                if let Some(t) = next_sub(sub, true) {
                    for l in 0..NL {
                        slot[l] = slot[l].min(motor_into[t % nr][l]);
                    }
                }
            }
        }
        for sub in 0..ns {
            finite_row[i * ns + sub] =
                (0..nv).all(|j| cur[j * ns + sub].iter().all(|x| x.is_finite()));
        }
    }
    // Forward from rest at the actual (continuous) speed: at each node take the control
    // that minimises step cost + interpolated cost-to-go of the next node.
    let starts: Vec<usize> = if LIMITED && !budgets.is_empty() {
        budgets.iter().map(|&b| off_sub(b.min(nr - 1))).collect()
    } else {
        vec![start_sub]
    };
    let mut out = Vec::with_capacity(starts.len() * NL);
    for (start_sub, l) in starts.iter().flat_map(|&st| (0..NL).map(move |l| (st, l))) {
        let lambda = lambdas[l];
        let mut controls = Vec::with_capacity(n);
        let value_j = table[start_sub][l];
        let (mut v, mut objective, mut time) = (0.0f64, 0.0f64, 0.0f64);
        let mut sub = start_sub;
        let mut complete = false;
        for i in 0..n {
            let ahead = &table[(i + 1) * row..(i + 2) * row];
            let mut best = INF;
            let mut choice = None;
            if let Some((t, h)) = brake_at(i, v) {
                best = h + lambda * t;
                choice = Some((Control::Brake, 0.0, t, h, sub));
            }
            transitions(i, v, false, &mut batch, &mut raw);
            for &(k, ctl, v1, dt, e_m) in &raw {
                let Some(to) = next_sub(sub, k > 0) else {
                    continue;
                };
                let h = step_cost(e_m, dt);
                let cost = h + lambda * dt + interp_at(ahead, locate(v1), to, l);
                if cost < best {
                    best = cost;
                    choice = Some((ctl, v1, dt, h, to));
                }
            }
            let Some((ctl, v1, dt, h, to)) = choice else {
                break;
            };
            objective += h;
            time += dt;
            if ctl == Control::Brake {
                controls.extend(std::iter::repeat_n(Control::Brake, n - i));
                complete = true;
                break;
            }
            controls.push(ctl);
            v = v1;
            sub = to;
        }
        out.push(DpSolution {
            lambda_j_per_s: lambda,
            objective_j: objective,
            lap_time_s: if complete { time } else { INF },
            controls,
            complete,
            value_j,
        });
    }
    out
}

/// The cost-to-go a fraction `t` of the way from grid value `a` to grid value `b`. Next
/// to an unreachable grid speed (infinite) it takes the reachable neighbour: optimistic,
/// as a lower bound should be (strict rules erode the reachable set a cell a step).
#[inline(always)]
fn interp_pair(a: f64, b: f64, t: f64) -> f64 {
    let v = a + t * (b - a);
    if v.is_finite() {
        return v;
    }
    match (a.is_finite(), b.is_finite()) {
        (true, _) => a,
        (false, true) => b,
        (false, false) => f64::INFINITY,
    }
}

/// The controls as sections: one motoring section per run of equal current, and the
/// braking section.
pub fn controls_to_strategy(controls: &[Control], step_m: f64) -> Strategy {
    let mut sections = Vec::new();
    let mut k = 0;
    while k < controls.len() {
        match controls[k] {
            Control::Coast => k += 1,
            Control::Brake => {
                sections.push(Section::Brake {
                    start_m: k as f64 * step_m,
                });
                break;
            }
            Control::Motor(a) => {
                let start = k;
                while k < controls.len() && controls[k] == Control::Motor(a) {
                    k += 1;
                }
                sections.push(Section::motor(
                    start as f64 * step_m,
                    (k - start) as f64 * step_m,
                    a,
                ));
            }
        }
    }
    Strategy { sections }
}

/// The DP's controls projected onto a strategy of `sections` motoring sections (plus the
/// final brake), to seed the GA: the DP's runs of motoring are merged across their
/// shortest coasting gaps (or the longest split) until there are `sections` of them, and
/// each becomes a section whose current ramps linearly (the least-squares line through
/// the DP's currents over its steps, coasting steps as 0 A) or, with `ramps` false,
/// holds their mean. `None` if
/// the DP never motors.
pub fn project(
    controls: &[Control],
    step_m: f64,
    sections: usize,
    ramps: bool,
) -> Option<Strategy> {
    project_with(controls, step_m, sections, ramps, true)
}

/// [`project`], with the coasting steps inside a merged run counted as 0 A
/// (`coast_as_zero`, the mean current) or left out (the current of its pulses).
pub fn project_with(
    controls: &[Control],
    step_m: f64,
    sections: usize,
    ramps: bool,
    coast_as_zero: bool,
) -> Option<Strategy> {
    // Runs of motoring steps: [first, last] inclusive.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut brake_at = None;
    for (k, c) in controls.iter().enumerate() {
        match c {
            Control::Motor(_) => match runs.last_mut() {
                Some((_, last)) if *last + 1 == k => *last = k,
                _ => runs.push((k, k)),
            },
            Control::Brake => {
                brake_at = Some(k);
                break;
            }
            Control::Coast => {}
        }
    }
    if runs.is_empty() || sections == 0 {
        return None;
    }
    while runs.len() > sections {
        // Merge across the shortest coasting gap.
        let j = (0..runs.len() - 1)
            .min_by_key(|&j| runs[j + 1].0 - runs[j].1)
            .expect("at least two runs");
        runs[j].1 = runs[j + 1].1;
        runs.remove(j + 1);
    }
    // The current of step `k` as the fits see it (coasting steps as 0 A or left out).
    let current_at = |k: usize| match controls[k] {
        Control::Motor(i) => Some(i),
        _ => coast_as_zero.then_some(0.0),
    };
    while runs.len() < sections {
        // Split a run in two where that most lowers the squared error of the fits (a
        // line each with ramps, a level without): the DP's current falls steeply at the
        // start and flattens, which one line does not follow.
        let Some((j, at)) = best_split(&runs, &current_at, ramps) else {
            break;
        };
        let (a, b) = runs[j];
        runs[j] = (a, at);
        runs.insert(j + 1, (at + 1, b));
    }
    let mut out = Vec::with_capacity(runs.len() + 1);
    for &(a, b) in &runs {
        // Least squares of current against step over every step of the run, coasting
        // steps counting as 0 A: where the DP pulses (short bursts between coasts, its
        // way to a current between its grid's levels) the section takes the mean.
        let pts: Vec<(f64, f64)> = (a..=b)
            .filter_map(|k| match controls[k] {
                Control::Motor(i) => Some((k as f64, i)),
                _ => coast_as_zero.then_some((k as f64, 0.0)),
            })
            .collect();
        let n = pts.len() as f64;
        let (mx, my) = pts
            .iter()
            .fold((0.0, 0.0), |(x, y), p| (x + p.0 / n, y + p.1 / n));
        let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
        let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
        let slope = if ramps && sxx > 0.0 { sxy / sxx } else { 0.0 };
        let at = |k: f64| (my + slope * (k - mx)).max(0.0);
        let (start, len) = (a as f64 * step_m, (b - a + 1) as f64 * step_m);
        out.push(if ramps {
            Section::Motor {
                start_m: start,
                length_m: len,
                current_a: at(a as f64),
                current_end_a: Some(at(b as f64)),
            }
        } else {
            Section::motor(start, len, my)
        });
    }
    if let Some(k) = brake_at {
        out.push(Section::Brake {
            start_m: k as f64 * step_m,
        });
    }
    Some(Strategy { sections: out })
}

/// Running sums of a least-squares fit of current against step.
#[derive(Debug, Clone, Copy, Default)]
struct Sums {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
}

impl Sums {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
        self.yy += y * y;
    }

    fn minus(&self, o: &Sums) -> Sums {
        Sums {
            n: self.n - o.n,
            x: self.x - o.x,
            y: self.y - o.y,
            xx: self.xx - o.xx,
            xy: self.xy - o.xy,
            yy: self.yy - o.yy,
        }
    }

    /// The squared error left by the best line (`ramps`) or level through the points.
    fn error(&self, ramps: bool) -> f64 {
        if self.n < 1.0 {
            return 0.0;
        }
        let syy = self.yy - self.y * self.y / self.n;
        let sxx = self.xx - self.x * self.x / self.n;
        let sxy = self.xy - self.x * self.y / self.n;
        let e = if ramps && sxx > 1e-12 {
            syy - sxy * sxy / sxx
        } else {
            syy
        };
        e.max(0.0)
    }
}

/// The run and the step after which to split it that most lowers the fits' squared error
/// (each piece keeping at least two steps), or `None` if no run can be split.
fn best_split(
    runs: &[(usize, usize)],
    current_at: &dyn Fn(usize) -> Option<f64>,
    ramps: bool,
) -> Option<(usize, usize)> {
    let mut best: Option<(f64, usize, usize)> = None;
    for (j, &(a, b)) in runs.iter().enumerate() {
        if b < a + 3 {
            continue;
        }
        // Prefix sums over the run's steps (x relative to its start, for precision).
        let mut prefix = Vec::with_capacity(b - a + 2);
        let mut acc = Sums::default();
        prefix.push(acc);
        for k in a..=b {
            if let Some(y) = current_at(k) {
                acc.add((k - a) as f64, y);
            }
            prefix.push(acc);
        }
        let whole = acc.error(ramps);
        // Split after step `a + m` (pieces a..=a+m and a+m+1..=b).
        for m in 1..(b - a - 1) {
            let left = prefix[m + 1];
            let right = acc.minus(&left);
            let gain = whole - left.error(ramps) - right.error(ramps);
            if best.is_none_or(|(g, _, _)| gain > g) {
                best = Some((gain, j, a + m));
            }
        }
    }
    best.map(|(_, j, at)| (j, at))
}

/// Multipliers priced together in one backward pass of the λ search ([`solve_many`]).
pub const LAMBDAS_PER_PASS: usize = 8;

/// The λ search stops once its bracket is narrower than this fraction of λ. Between the
/// bracket's ends the dual value `V(λ) − λ·T_limit` (concave, slope `T(λ) − T_limit`)
/// changes by at most the width times the lap-time gap at its ends (a few seconds): about
/// 10 J on the default lap's 76 kJ, and every multiplier tried counts towards the bound.
const LAMBDA_TOLERANCE: f64 = 1e-2;

/// A pass of the λ search aims its multipliers within this fraction of where the limit
/// falls between the bracket's ends if the lap time goes as a power of λ there.
const AIM: f64 = 0.02;

/// Another λ search follows a hybrid's first only if the optimal manager's price on its
/// final lap moved by more than this fraction from the price that lap was solved at.
const RESEARCH_PRICE: f64 = 1e-2;

/// A warm λ search (at another store price) spreads its first pass over `λ/WARM … λ·WARM`.
const WARM: f64 = 1.02;

/// One λ search, its steps priced at the store price `mu0` and then at whatever `reprice`
/// returns after each pass (the hybrid's price following the best lap; fuel cell active
/// ignores the price): the DP solution for the smallest multiplier found whose optimum
/// meets the limit, the best dual value `V(λ, μ) − λ·limit` over every pair tried (each
/// one a lower bound, weak duality), and the price that solution was solved at.
///
/// Each pass solves [`LAMBDAS_PER_PASS`] multipliers at once: the first λ = 0 (a generous
/// limit may already be met) and, cold, 50 J/s doubling upwards, or, warm (`around`), a
/// spread over `λ/1.02 … 1.02λ` (stepping down 3 % a lane if all of it meets the limit).
/// Until one meets the limit the next pass doubles on (to 50·2²² J/s at most, then an
/// error); then each pass (`bisection_iterations` at most) spreads its
/// multipliers inside the bracket (largest failing, smallest meeting) — within [`AIM`] of
/// where a power law `T ∝ λ^p` through its ends meets the limit when both ends and the
/// pass share one store price, else evenly, cutting it ninefold — until it is narrower
/// than the wider of `2^-bisection_iterations` of where it started and
/// [`LAMBDA_TOLERANCE`] of λ, or the optimum is within 0.05 s of the limit.
fn search_lambda(
    sim: &Simulator,
    s: &BoundSettings,
    mu0: f64,
    limit: f64,
    around: Option<f64>,
    reprice: &mut dyn FnMut(&DpSolution, f64) -> Option<f64>,
    cache: &mut StepCache,
) -> Result<(DpSolution, f64, f64), Error> {
    const L: usize = LAMBDAS_PER_PASS;
    let mut dual = f64::NEG_INFINITY;
    let mut fastest = f64::INFINITY;
    // The store price the next pass is solved at (the search's passes re-price it).
    let mu = std::cell::Cell::new(mu0);
    let mut objective = Objective::of(sim, mu0);
    // The largest λ that misses the limit (with its lap time and the store price it was
    // solved at) and the smallest that meets it, with its solution and price.
    const NONE_BELOW: (f64, f64, f64) = (0.0, f64::INFINITY, f64::NAN);
    let mut lo = NONE_BELOW;
    let mut best: Option<(DpSolution, f64)> = None;
    let mut run =
        |lambdas: &[f64], lo: &mut (f64, f64, f64), best: &mut Option<(DpSolution, f64)>| {
            let mu_now = mu.get();
            for sol in solve_many_cached(sim, s, lambdas, &objective, Some(&mut *cache)) {
                if sol.value_j.is_finite() {
                    dual = dual.max(sol.value_j - sol.lambda_j_per_s * limit);
                }
                fastest = fastest.min(sol.lap_time_s);
                let meets = sol.complete && sol.lap_time_s <= limit;
                let hi = best.as_ref().map_or(f64::INFINITY, |b| b.0.lambda_j_per_s);
                if meets && sol.lambda_j_per_s < hi {
                    *best = Some((sol, mu_now));
                } else if !meets && sol.lambda_j_per_s < hi && sol.lambda_j_per_s > lo.0 {
                    *lo = (sol.lambda_j_per_s, sol.lap_time_s, mu_now);
                }
            }
            // A multiplier above the smallest meeting one that missed (the forward pass is
            // not exactly monotone) does not narrow the bracket.
            if let Some(b) = best.as_ref() {
                if lo.0 >= b.0.lambda_j_per_s {
                    *lo = NONE_BELOW;
                }
                // The hybrid's store price follows the best lap found so far: every later
                // pass is priced at it (any price gives a valid bound; this one makes it
                // tight without a search of its own).
                if let Some(m) = reprice(&b.0, mu_now) {
                    mu.set(m);
                    objective = Objective::of(sim, m);
                }
            }
        };
    let first: Vec<f64> = match around {
        Some(l) if l > 0.0 => std::iter::once(0.0)
            .chain((0..L - 1).map(|k| l / WARM + (l * WARM - l / WARM) * k as f64 / (L - 2) as f64))
            .collect(),
        _ => std::iter::once(0.0)
            .chain((0..L - 1).map(|k| 50.0 * 2f64.powi(k as i32)))
            .collect(),
    };
    run(&first, &mut lo, &mut best);
    let mut top = first[L - 1];
    while best.is_none() && top < 50.0 * 2f64.powi(16) {
        let next: Vec<f64> = (1..=L).map(|k| top * 2f64.powi(k as i32)).collect();
        top = next[L - 1];
        run(&next, &mut lo, &mut best);
    }
    // A warm start whose every multiplier met the limit: step down from the lowest
    // (a few percent a lane) rather than spread over all of (0, λ).
    let mut down = 0;
    while around.is_some() && lo.0 == 0.0 && down < 4 {
        let Some(hi) = best
            .as_ref()
            .map(|b| b.0.lambda_j_per_s)
            .filter(|l| *l > 0.0)
        else {
            break;
        };
        let lower: Vec<f64> = (1..=L).map(|k| hi * (1.0 - 0.03 * k as f64)).collect();
        run(&lower, &mut lo, &mut best);
        down += 1;
    }
    let Some((mut sol, mut sol_mu)) = best else {
        return Err(DesignError::Invalid {
            field: "event.lap_time_limit_s".into(),
            message: format!(
                "no strategy on the bound's grid meets {limit} s (fastest found {fastest:.1} s)"
            ),
        }
        .into());
    };
    if sol.lambda_j_per_s > 0.0 {
        let width0 = sol.lambda_j_per_s - lo.0;
        let tol = (width0 * 0.5f64.powi(s.bisection_iterations as i32))
            .max(LAMBDA_TOLERANCE * sol.lambda_j_per_s);
        // Each pass places its multipliers inside the bracket: around where the limit
        // falls if the lap time goes as a power of λ between the bracket's ends (within
        // `AIM` of it), or, when the last such aim missed, evenly over the bracket
        // (cutting it ninefold). A lane below an earlier failing one that meets the limit
        // (the forward pass is not exactly monotone) reopens the bracket: a cap on the
        // passes keeps that from going on.
        let mut aim = true;
        for _ in 0..s.bisection_iterations {
            let (hi, hi_t) = (sol.lambda_j_per_s, sol.lap_time_s);
            let (lo_l, lo_t, lo_mu) = lo;
            if hi - lo_l <= tol || limit - hi_t < 0.05 {
                break;
            }
            // Both ends and the next pass at one store price: one curve T(λ) to aim on.
            let one_price = lo_mu == sol_mu && sol_mu == mu.get();
            let estimate =
                (aim && one_price && lo_l > 0.0 && lo_t.is_finite() && lo_t > limit && hi_t > 0.0)
                    .then(|| lo_l * (hi / lo_l).powf((lo_t / limit).ln() / (lo_t / hi_t).ln()))
                    .filter(|e| e.is_finite() && *e > lo_l && *e < hi);
            let (a, b) = match estimate {
                Some(e) => ((e * (1.0 - AIM)).max(lo_l), (e * (1.0 + AIM)).min(hi)),
                None => (lo_l, hi),
            };
            let inner: Vec<f64> = (1..=L)
                .map(|k| a + (b - a) * k as f64 / (L + 1) as f64)
                .collect();
            let mut found = Some((sol, sol_mu));
            run(&inner, &mut lo, &mut found);
            (sol, sol_mu) = found.expect("the bracket's top stays");
            // The aim missed if the answer was not among its lanes: bisect evenly next.
            aim = estimate.is_none() || (lo.0 >= inner[0] && sol.lambda_j_per_s <= inner[L - 1]);
        }
    }
    Ok((sol, dual, sol_mu))
}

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
    let limit = sim.lap_time_limit_s();
    if let Some(f) = sim.cannot_meet_time_limit() {
        return Err(no_lap_meets(limit, &f).into());
    }
    let pt = sim.powertrain().clone();
    let fc_active = pt.configuration == Configuration::FuelCellActive;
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
    // The step physics (`cache`) are computed on the first pass and read by every later one.
    // One search re-prices the store as it goes; another follows only if the price
    // still moves by more than `RESEARCH_PRICE` on its best lap (a few at most).
    for _ in 0..3 {
        let (sol, d, sol_mu) = search_lambda(sim, s, mu, limit, around, &mut reprice, cache)?;
        let next = reprice(&sol, sol_mu).filter(|m| (m - sol_mu).abs() > RESEARCH_PRICE * sol_mu);
        if d > dual || best.is_none() {
            dual = dual.max(d);
            best_mu = sol_mu;
            around = Some(sol.lambda_j_per_s).filter(|l| *l > 0.0);
            best = Some(sol);
        }
        match next {
            Some(m) => mu = m,
            None => break,
        }
    }
    let best = best.expect("the search ran");
    let strategy = controls_to_strategy(&best.controls, sim.track().step_m);
    let result = sim.simulate(&strategy, true);
    // A true lower bound needs every strategy the simulator accepts inside the DP's
    // controls: regeneration and mid-lap stops are not (yet) among them.
    let exact = !pt.regeneration && sim.stops_m().len() <= 1;
    let hydrogen_j = dual.max(0.0);
    let km_per_m3 = sim
        .hydrogen_settings()
        .scores(sim.track().length_m, hydrogen_j)
        .km_per_m3;
    Ok(Bound {
        objective: if fc_active {
            "hydrogen"
        } else {
            "hydrogen_with_priced_store"
        },
        exact,
        approximate: !exact,
        dp_objective_j: best.objective_j,
        dp_lap_time_s: best.lap_time_s,
        lambda_j_per_s: best.lambda_j_per_s,
        store_price: (!fc_active).then_some(best_mu),
        hydrogen_j,
        km_per_m3,
        strategy,
        controls: best.controls,
        result,
        settings: *s,
    })
}

/// The error for a design whose [fastest lap there can be](Simulator::fastest_lap) is
/// slower than the lap-time limit: no strategy meets it, and no search need look.
pub fn no_lap_meets(limit_s: f64, f: &crate::sim::FastestLap) -> DesignError {
    let message = match f.stalls_at_m {
        Some(x) => format!(
            "no strategy can finish the lap: no lap can get past {x:.0} m, even at the motor's current limit; a higher gear ratio, a stronger motor or a lighter car would make the climb"
        ),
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
        speed_step_mps: s.speed_step_mps / 2.0,
        current_step_a: s.current_step_a / 2.0,
        ..*s
    };
    let fine = solve_from(sim, &fine_s, Some(&coarse))?;
    let err = 100.0 * (coarse.hydrogen_j - fine.hydrogen_j).abs() / fine.hydrogen_j.max(1e-9);
    let lower = if coarse.hydrogen_j <= fine.hydrogen_j {
        &coarse
    } else {
        &fine
    };
    let (hydrogen_j, km_per_m3, exact) = (lower.hydrogen_j, lower.km_per_m3, coarse.exact);
    let grams = sim.hydrogen_settings().mass_kg(hydrogen_j) * 1e3;
    Ok(RefinedBound {
        exact,
        hydrogen_j,
        km_per_m3,
        discretisation_error_pct: err,
        text: bound_text(grams, km_per_m3, exact, Some(err)),
        coarse,
        fine,
    })
}

/// The DP's evaluation of one control at node `i`, speed `v` (`vv` = v², which the DP
/// takes as `v * v`), with the resistances `res` at that state: the one-step physics of
/// [`Simulator::step_with`], the lap loop's own. A motor current counts only if the
/// motor delivers it as asked (within its current and voltage limits, with positive
/// torque); coasting always counts; a step that stalls or cannot start does not.
/// Returns the control as the DP records it and the step.
#[inline]
pub fn evaluate(
    sim: &Simulator,
    i: usize,
    v: f64,
    vv: f64,
    res: &Resistances,
    current: Option<f64>,
) -> Option<(Control, Step)> {
    let (control, step_control) = match current {
        None => (Control::Coast, StepControl::Coast),
        Some(a) => (Control::Motor(a), StepControl::Motor(a)),
    };
    let st = sim.step_with(i, v, vv, res, step_control);
    if st.end != StepEnd::Reached {
        return None;
    }
    if current.is_some() && (!st.engaged || st.limited_to_a.is_some()) {
        return None;
    }
    Some((control, st))
}

/// One step of the DP's physics at node `i`, speed `v` and a motor current (`None`:
/// coast): (acceleration, engaged, current), or `None` if out of reach. Public for tests
/// and tools that check the DP against other solvers.
pub fn probe_step(
    sim: &Simulator,
    i: usize,
    v: f64,
    current: Option<f64>,
) -> Option<(f64, bool, f64)> {
    let vv = v * v;
    let res = sim.resistances(i, v, vv);
    evaluate(sim, i, v, vv, &res, current).map(|(_, st)| (st.accel_mps2, st.engaged, st.current_a))
}
