//! The DP kernel: the backward pass over (position, speed) for one or several multipliers
//! λ, with or without a limit on runs of motoring, and its forward pass from the standing
//! start ([`solve_many`] and its wrappers, [`DpSolution`], [`Control`]).

use super::cache::StepCache;
use super::lambda::LAMBDAS_PER_PASS;
use super::objective::{initial_price, Objective};
use super::step::evaluate;
use super::{BoundSettings, MAX_RUNS};
use crate::sim::{MotorSteps, Simulator};
use serde::Serialize;

/// One step's control in the DP solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) enum Control {
    /// Freewheel.
    Coast,
    /// Motor at this current, A.
    Motor(f64),
    /// Brake to rest at the lap line from here.
    Brake,
}

/// The DP solution for one multiplier.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct DpSolution {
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
    /// on the grid reaches the stop); for flying laps with the start's and the end's
    /// kinetic energy charged and credited.
    pub value_j: f64,
    /// Speed at the lap line at the start, m/s (0 from rest).
    pub start_mps: f64,
    /// Speed at the lap line at the end, m/s.
    pub end_mps: f64,
    /// A flying lap's solution from rest on the same table (the attempt's first lap: from
    /// the grid, ending at the lap line at any speed with its kinetic energy credited);
    /// none for laps from rest and for a pass limited in runs.
    pub from_rest: Option<Box<DpSolution>>,
}

/// Solve the DP for one multiplier λ (J/s), the hybrid's steps priced at the price where
/// its fuel cell starts to serve demand.
pub(crate) fn solve_fixed(sim: &Simulator, s: &BoundSettings, lambda: f64) -> DpSolution {
    solve_priced(sim, s, lambda, &Objective::of(sim, initial_price(sim)))
}

/// Solve the DP for one multiplier λ (J/s) and one step objective.
pub(crate) fn solve_priced(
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
pub(crate) fn solve_many(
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
pub(crate) fn solve_many_cached(
    sim: &Simulator,
    s: &BoundSettings,
    lambdas: &[f64],
    objective: &Objective,
    cache: Option<&mut StepCache>,
) -> Vec<DpSolution> {
    solve_many_ending(sim, s, lambdas, objective, cache, None)
}

/// [`solve_many_cached`] for flying laps whose end is credited at `end_credit` J per J of
/// kinetic energy instead of the settings' credit (the start is still charged at it):
/// with `Some(0.0)`, the attempt's last lap, whose speed over the line is worth nothing
/// (docs/model.md#a-bound-on-the-attempt). Unlimited in runs.
pub(crate) fn solve_many_ending(
    sim: &Simulator,
    s: &BoundSettings,
    lambdas: &[f64],
    objective: &Objective,
    mut cache: Option<&mut StepCache>,
    end_credit: Option<f64>,
) -> Vec<DpSolution> {
    const L: usize = LAMBDAS_PER_PASS;
    if s.max_runs.is_some() {
        // A limit on runs multiplies the states by 2(runs + 1): one multiplier a pass
        // keeps the table within about what an unlimited pass of eight takes (1.5 times
        // it at five runs).
        return lambdas
            .iter()
            .flat_map(|&l| {
                solve_lanes::<1, true>(sim, s, [l], objective, cache.as_deref_mut(), &[], None)
            })
            .collect();
    }
    if lambdas.len() == 1 {
        return solve_lanes::<1, false>(sim, s, [lambdas[0]], objective, cache, &[], end_credit);
    }
    let mut out = Vec::with_capacity(lambdas.len());
    for chunk in lambdas.chunks(L) {
        // A short chunk repeats its last multiplier in the spare lanes.
        let lanes: [f64; L] = std::array::from_fn(|l| chunk[l.min(chunk.len() - 1)]);
        let sols = solve_lanes::<L, false>(
            sim,
            s,
            lanes,
            objective,
            cache.as_deref_mut(),
            &[],
            end_credit,
        );
        out.extend(sols.into_iter().take(chunk.len()));
    }
    out
}

/// The DP limited to `s.max_runs` runs of motoring (at least one) for one multiplier λ
/// (J/s), solved once and followed from the start with each run budget of `budgets`
/// (each at most the limit): one solution per budget, in order, each the one
/// [`solve_many_cached`] gives with that budget as its limit, bit for bit (a budget's
/// optimum reads only the table's states of that many runs or fewer).
pub(crate) fn solve_run_budgets(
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
    solve_lanes::<1, true>(sim, &s, [lambda], objective, cache, budgets, None)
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
    end_credit: Option<f64>,
) -> Vec<DpSolution> {
    let track = sim.track();
    let n = track.steps();
    let ds = track.step_m;
    let v_max = sim.speed_limit_mps().min(30.0);
    let dv = s.speed_step_mps;
    let nv = (v_max / dv).floor() as usize + 1;
    let i_peak = sim.motor().i_peak;
    let mut currents = Vec::new();
    let step = if s.fixed_current_step {
        s.current_step_a
    } else {
        current_step_for(s.current_step_a, i_peak)
    };
    let mut c = step;
    while c <= i_peak + 1e-9 {
        currents.push(c);
        c += step;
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
    // The end of the lap: at rest at the lap line (cost 0), or for flying laps at any
    // speed, credited its kinetic energy at `credit` J per J
    // (docs/model.md#a-bound-for-flying-laps): with the start charged the same, a lap that
    // ends as fast as it started pays nothing for it, so the DP relaxes "ends as it started".
    let flying = sim.flying_laps();
    let credit = if flying {
        s.kinetic_credit_j_per_j
            .unwrap_or_else(|| objective.per_wheel_joule(sim))
    } else {
        0.0
    };
    let kinetic = |j: usize| 0.5 * m_coast * (j as f64 * dv) * (j as f64 * dv);
    for sub in 0..ns {
        if flying {
            let end = end_credit.unwrap_or(credit);
            for j in 0..nv {
                table[n * row + j * ns + sub] = [-end * kinetic(j); NL];
            }
        } else {
            table[n * row + sub] = [0.0; NL];
        }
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
    // In wind, the aero drag ahead is at most its value in the strongest head wind (the
    // least along-track wind) still ahead.
    let mut static_ahead = vec![f64::NEG_INFINITY; n + 1];
    let mut kappa_ahead = vec![0.0f64; n + 1];
    let mut wind_ahead = vec![f64::INFINITY; n + 1];
    for i in (0..n).rev() {
        static_ahead[i] = static_ahead[i + 1].max(sim.static_resistance_n(i));
        kappa_ahead[i] = kappa_ahead[i + 1].max(track.curvature_per_m[i].abs());
        wind_ahead[i] = wind_ahead[i + 1].min(sim.wind_along_mps(i));
    }
    let aero_ahead = |i: usize, v: f64| -> f64 {
        if sim.windy() {
            let u = v - wind_ahead[i];
            sim.aero_n(1.0) * u * u.abs()
        } else {
            sim.aero_n(v)
        }
    };
    let cmap = sim.cornering_map();
    // Braking to the stop from node `i` at `v`, if allowed: (its time, its objective).
    // The lap's first braking step needs `M·v²/(2d)` less the resistances there from the
    // brakes; more than the tyres give (`μ·W·cos θ`) and the lap is not valid, so the DP
    // leaves it out (the later steps are not checked: a bound may only be optimistic).
    let brake_at = |i: usize, v: f64| -> Option<(f64, f64)> {
        // Flying laps do not stop at the lap line.
        if v <= 0.0 || flying {
            return None;
        }
        let remaining = lap - i as f64 * ds;
        let decel_force = m_coast * v * v / (2.0 * remaining);
        let here = sim.resistances(i, v, v * v).total_n();
        if decel_force - here > sim.braking_grip_n(i) {
            return None;
        }
        let worst_ahead = static_ahead[i] + aero_ahead(i, v) + cmap.drag_n(v, kappa_ahead[i]);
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
    // One forward pass: from rest (`from_rest`, or any lap not flying), or a flying lap
    // from the start speed where the table, with the start's kinetic energy charged at the
    // same credit, is least.
    let mut forward = |start_sub: usize, l: usize, from_rest: bool| -> DpSolution {
        let lambda = lambdas[l];
        let mut controls = Vec::with_capacity(n);
        let (value_j, v0) = if flying && !from_rest {
            (0..nv)
                .map(|j| {
                    (
                        table[j * ns + start_sub][l] + credit * kinetic(j),
                        j as f64 * dv,
                    )
                })
                .fold((INF, 0.0), |a, b| if b.0 < a.0 { b } else { a })
        } else {
            (table[start_sub][l], 0.0)
        };
        let (mut v, mut objective, mut time) = (v0, 0.0f64, 0.0f64);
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
            // A flying lap is complete at the lap line, at whatever speed.
            if flying && i + 1 == n {
                complete = true;
            }
        }
        DpSolution {
            lambda_j_per_s: lambda,
            objective_j: objective,
            lap_time_s: if complete { time } else { INF },
            controls,
            complete,
            value_j,
            start_mps: v0,
            end_mps: if complete { v } else { 0.0 },
            from_rest: None,
        }
    };
    for (start_sub, l) in starts.iter().flat_map(|&st| (0..NL).map(move |l| (st, l))) {
        let mut sol = forward(start_sub, l, false);
        // A flying lap also from rest: the attempt's first lap (docs/model.md#a-bound-on-the-attempt).
        if flying && !LIMITED {
            sol.from_rest = Some(Box::new(forward(start_sub, l, true)));
        }
        out.push(sol);
    }
    out
}

/// The DP's current step for a motor of peak current `i_peak` (A): the settings' step, or
/// a tenth of the peak current where the settings' would give the motor fewer than ten
/// levels (a small motor's currents are a few amperes: 5 A steps would leave it none).
pub(crate) fn current_step_for(step_a: f64, i_peak: f64) -> f64 {
    if i_peak < 10.0 * step_a {
        i_peak / 10.0
    } else {
        step_a
    }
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
