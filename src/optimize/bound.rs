//! A global-optimum bound: dynamic programming over (position, speed) at the lap's
//! resolution, with a finite set of controls — coast, motor currents in steps, and
//! "brake to the stop" — using the simulator's own force model.
//!
//! The lap-time limit is handled by a multiplier λ on time: minimise `H + λ T` (H the
//! objective, T the lap time) by backward induction, then bisect λ for the smallest
//! value whose optimum meets the limit. For the **fuel-cell-active** configuration H is
//! the hydrogen of each step (4.6), which separates per step, so the DP is exact on its
//! grid. For the **parallel hybrid** the fuel-cell power depends on the whole lap, so the
//! DP minimises motor input energy instead and the resulting strategy is passed through
//! the energy manager: that bound is approximate, and says so.
//!
//! Discretisation: speeds on a grid of `speed_step_mps` with linear interpolation of the
//! cost-to-go, currents in steps of `current_step_a`. [`solve_with_refinement`] solves
//! again on a grid twice as fine in both and reports the change — the stated
//! discretisation error. The DP's controls change every step, a superset of what the
//! Adaptive Sections strategy can do, so (up to that error) no strategy of sections can
//! use less hydrogen on this model.

use crate::error::{DesignError, Error};
use crate::powertrain::Configuration;
use crate::sim::{LapResult, Resistances, Simulator, Step, StepControl, StepEnd};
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
    /// Bisection iterations on the time multiplier.
    pub bisection_iterations: usize,
}

impl Default for BoundSettings {
    fn default() -> Self {
        Self {
            speed_step_mps: 0.1,
            current_step_a: 5.0,
            bisection_iterations: 24,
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
    /// `hydrogen` (fuel cell active, exact on the grid) or `motor_energy` (hybrid).
    pub objective: &'static str,
    /// Whether the hydrogen figure is approximate (hybrid).
    pub approximate: bool,
    /// The DP's own value of the objective at the optimum, J.
    pub dp_objective_j: f64,
    /// The DP's lap time, s.
    pub dp_lap_time_s: f64,
    /// The multiplier found, J/s.
    pub lambda_j_per_s: f64,
    /// The optimal controls as a strategy of sections (one per run of equal current).
    pub strategy: Strategy,
    /// That strategy re-simulated by the simulator (continuous speed).
    pub result: LapResult,
    /// The bound on hydrogen per lap, J: the DP value for fuel cell active; for the
    /// hybrid, the hydrogen of the re-simulated DP strategy through the energy manager.
    pub hydrogen_j: f64,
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

/// The gap of a strategy's hydrogen (J) to a bound. Below an exact bound only the
/// discretisation can put a strategy; below the hybrid's approximate bound a strategy
/// can also go by cycling less energy through the supercapacitor, which the bound's
/// motor-energy objective does not see.
pub fn gap(hydrogen_j: f64, bound_hydrogen_j: f64, approximate: bool) -> Gap {
    let gap_pct = 100.0 * (hydrogen_j - bound_hydrogen_j) / bound_hydrogen_j;
    let kind = if approximate {
        "the approximate (hybrid) bound"
    } else {
        "the bound"
    };
    let text = if gap_pct >= 0.0 {
        format!("{gap_pct:.2} % more hydrogen than {kind}")
    } else if approximate {
        format!(
            "{:.2} % less hydrogen than {kind}: the bound minimises motor energy and leaves out the supercapacitor's losses, which this strategy keeps lower",
            -gap_pct
        )
    } else {
        format!(
            "{:.2} % less hydrogen than {kind}, within its discretisation",
            -gap_pct
        )
    };
    Gap {
        gap_pct,
        approximate,
        text,
    }
}

/// The bound, and the same on a grid twice as fine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinedBound {
    /// On the requested grid.
    pub coarse: Bound,
    /// On a grid with half the speed and current steps.
    pub fine: Bound,
    /// Change of the hydrogen bound from coarse to fine, % of coarse: the stated
    /// discretisation error.
    pub discretisation_error_pct: f64,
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
    Ok(())
}

/// The step objective: hydrogen (fuel cell active) or motor energy (hybrid), J.
#[inline]
fn step_cost(sim: &Simulator, fc_active: bool, eta_d: f64, e_m: f64, dt: f64) -> f64 {
    if e_m <= 0.0 {
        return 0.0;
    }
    if fc_active {
        let e_fc = e_m / eta_d;
        e_fc / sim.fuel_cell().efficiency(e_fc / dt)
    } else {
        e_m
    }
}

/// Solve the DP for one multiplier λ (J/s).
pub fn solve_fixed(sim: &Simulator, s: &BoundSettings, lambda: f64) -> DpSolution {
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
    let fc_active = sim.powertrain().configuration == Configuration::FuelCellActive;
    let eta_d = sim.powertrain().dcdc_efficiency;
    let m_coast = sim.coast_mass_kg();
    let lap = track.length_m;
    const INF: f64 = f64::INFINITY;
    // Cost-to-go at node i+1 (next) and i (cur), over the speed grid.
    let mut next = vec![INF; nv];
    next[0] = 0.0; // at rest at the lap line
    let mut cur = vec![INF; nv];
    // Cost-to-go at every node (row i+1 is what node i looks ahead to).
    let mut table = vec![INF; (n + 1) * nv];
    table[n * nv..].copy_from_slice(&next);
    let interp = |vals: &[f64], v: f64| -> f64 {
        let f = v / dv;
        let j = f as usize;
        if j + 1 >= nv {
            return if j < nv && (f - j as f64) < 1e-9 {
                vals[j]
            } else {
                INF
            };
        }
        let t = f - j as f64;
        let (a, b) = (vals[j], vals[j + 1]);
        // Next to an unreachable grid speed take the reachable neighbour: optimistic, as
        // a lower bound should be (strict rules erode the reachable set a cell a step).
        match (a.is_finite(), b.is_finite()) {
            (true, true) => a + t * (b - a),
            (true, false) => a,
            (false, true) => b,
            (false, false) => INF,
        }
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
    // The best control at node `i` and speed `v` against the cost-to-go `ahead` of node
    // i+1: (its cost, and the control with its next speed, step time and step objective).
    let best_at = |i: usize, v: f64, ahead: &[f64]| -> (f64, Option<(Control, f64, f64, f64)>) {
        let remaining = lap - i as f64 * ds;
        let mut best = INF;
        let mut choice = None;
        if v > 0.0 {
            let worst_ahead = static_ahead[i] + sim.aero_n(v) + cmap.drag_n(v, kappa_ahead[i]);
            if m_coast * v * v / (2.0 * remaining) - worst_ahead >= 0.0 {
                best = lambda * 2.0 * remaining / v;
                choice = Some((Control::Brake, 0.0, 2.0 * remaining / v, 0.0));
            }
        }
        let vv = v * v;
        let res = sim.resistances(i, v, vv);
        for k in 0..=currents.len() {
            let Some((ctl, st)) = evaluate(sim, i, v, vv, &res, (k > 0).then(|| currents[k - 1]))
            else {
                continue;
            };
            let (v1, dt, e_m) = (st.v_next_mps, st.dt_s, st.motor_energy_j);
            if v1 > v_max {
                continue;
            }
            let h = step_cost(sim, fc_active, eta_d, e_m, dt);
            let cost = h + lambda * dt + interp(ahead, v1);
            if cost < best {
                best = cost;
                choice = Some((ctl, v1, dt, h));
            }
        }
        (best, choice)
    };
    for i in (0..n).rev() {
        for (j, slot) in cur.iter_mut().enumerate() {
            *slot = best_at(i, j as f64 * dv, &next).0;
        }
        table[i * nv..(i + 1) * nv].copy_from_slice(&cur);
        std::mem::swap(&mut cur, &mut next);
    }
    // Forward from rest at the actual (continuous) speed: at each node take the control
    // that minimises step cost + interpolated cost-to-go of the next node.
    let mut controls = Vec::with_capacity(n);
    let value_j = next[0];
    let (mut v, mut objective, mut time) = (0.0f64, 0.0f64, 0.0f64);
    let mut complete = false;
    for i in 0..n {
        let (_, choice) = best_at(i, v, &table[(i + 1) * nv..(i + 2) * nv]);
        let Some((ctl, v1, dt, h)) = choice else {
            break;
        };
        if ctl == Control::Brake {
            time += dt;
            controls.extend(std::iter::repeat_n(Control::Brake, n - i));
            complete = true;
            break;
        }
        objective += h;
        time += dt;
        controls.push(ctl);
        v = v1;
    }
    let time = if complete { time } else { INF };
    DpSolution {
        lambda_j_per_s: lambda,
        objective_j: objective,
        lap_time_s: time,
        controls,
        complete,
        value_j,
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

/// The bound: bisect λ for the smallest multiplier whose optimum meets the lap-time
/// limit, then re-simulate its strategy.
pub fn solve(sim: &mut Simulator, s: &BoundSettings) -> Result<Bound, Error> {
    validate(s)?;
    let limit = sim.lap_time_limit_s();
    let mut lo = 0.0f64;
    let mut hi = 50.0f64;
    // Grow hi until its optimum meets the limit.
    let mut best = solve_fixed(sim, s, hi);
    let mut grow = 0;
    while best.lap_time_s > limit && grow < 12 {
        lo = hi;
        hi *= 2.0;
        best = solve_fixed(sim, s, hi);
        grow += 1;
    }
    if best.lap_time_s > limit {
        return Err(DesignError::Invalid {
            field: "event.lap_time_limit_s".into(),
            message: format!(
                "no strategy on the bound's grid meets {limit} s (fastest found {:.1} s)",
                best.lap_time_s
            ),
        }
        .into());
    }
    // A λ of 0 may already meet the limit (a generous limit).
    let zero = solve_fixed(sim, s, 0.0);
    if zero.complete && zero.lap_time_s <= limit {
        best = zero;
        hi = 0.0;
    }
    if hi > 0.0 {
        for _ in 0..s.bisection_iterations {
            let mid = 0.5 * (lo + hi);
            let sol = solve_fixed(sim, s, mid);
            if sol.lap_time_s <= limit {
                hi = mid;
                best = sol;
                if limit - best.lap_time_s < 0.05 {
                    break; // within 0.05 s of the limit: close enough
                }
            } else {
                lo = mid;
            }
        }
    }
    let strategy = controls_to_strategy(&best.controls, sim.track().step_m);
    let result = sim.simulate(&strategy, true);
    let fc_active = sim.powertrain().configuration == Configuration::FuelCellActive;
    Ok(Bound {
        objective: if fc_active {
            "hydrogen"
        } else {
            "motor_energy"
        },
        approximate: !fc_active,
        dp_objective_j: best.objective_j,
        dp_lap_time_s: best.lap_time_s,
        lambda_j_per_s: best.lambda_j_per_s,
        hydrogen_j: if fc_active {
            best.objective_j
        } else {
            result.energy_j.hydrogen
        },
        strategy,
        result,
        settings: *s,
    })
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
    let fine = solve(sim, &fine_s)?;
    let err = 100.0 * (coarse.hydrogen_j - fine.hydrogen_j).abs() / fine.hydrogen_j.max(1e-9);
    Ok(RefinedBound {
        coarse,
        fine,
        discretisation_error_pct: err,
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
