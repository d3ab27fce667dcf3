//! The parallel hybrid's optimal energy manager (docs/model.md#optimal-energy-manager):
//! for the lap's motor demand, the fuel-cell power of every step that uses the least
//! hydrogen while the supercapacitor ends the lap at or above its starting charge, the
//! fuel cell either off or between its minimum and rated power.
//!
//! Per step `i` (duration `Δt_i`), write the motor's demand as the fuel-cell power that
//! would meet it with no store flow, `d_i = E_M,i / (η_D Δt_i)`. Running at `p` changes
//! the store at the rate `σ(p, d) = c (p − d)` when `p ≥ d` (charging, `c = η_SC η_D²`)
//! and `p − d` when `p < d` (discharging), and draws hydrogen at `h(p) = p/η_FC(p)`
//! (`h(0) = 0`: off). The problem `min Σ Δt_i h(p_i)` subject to `Σ Δt_i σ(p_i, d_i) ≥ 0`
//! couples the steps through one constraint only, so with a price `μ` (J of hydrogen per
//! J of store charge) it separates: each step minimises `h(p) − μ σ(p, d)` alone. With
//! `h` convex on the running range that minimum is the demand clamped between two
//! thresholds, `p = clamp(d, p_lo(μ), p_hi(μ))` with `h'(p_lo) = μ c` and `h'(p_hi) = μ`,
//! or off, whichever is cheaper. The end charge grows with `μ`; a bracketing search finds
//! the price where it crosses zero (on running sums over the steps sorted by demand,
//! its bracket checked by sweeps), and the steps whose choice differs across the final
//! bracket are switched, in lap order, while the charge holds. For any `μ ≥ 0` the
//! separated minimum is a lower bound on the hydrogen (weak duality), so the manager can
//! certify how far its schedule is from optimal ([`OptimalReport::lower_bound_j`]).
//!
//! The thresholds sit on the lower convex hull of `h` ([`HydrogenHull`]): for a convex
//! curve the schedule is optimal; for a curve that is not, it is optimal for the hull, the
//! hydrogen is always counted on the real curve, and the certificate still bounds the gap.
//! The catalogue's curve is convex but between its sparse table points at low power
//! (`h = p/η(p)` with `η` linear between them): up to 2.8 % over its hull at 14 W, 0.8 %
//! at 61 W; the certificate puts the default lap's schedule within 0.02 % of optimal.

// The loops walk several per-step arrays (demand, hydrogen, durations, schedule) in step;
// an index reads better than a four-way zip.
#![allow(clippy::needless_range_loop)]

use super::{hybrid_run, FlowTrace, Flows};
use crate::fuel_cell::{FuelCell, HydrogenHull};

/// What the optimal manager found besides the flows.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OptimalReport {
    /// The price of store charge at the optimum, J of hydrogen per J.
    pub price: f64,
    /// A lower bound on the hydrogen any schedule could use on this demand, J (the dual
    /// value at the prices that bracket the optimum); computed when asked
    /// ([`Scratch::certify`]), else 0.
    pub lower_bound_j: f64,
    /// Whether the demand could be met at all (else the fuel cell runs at its rated power
    /// all lap and the store still ends below its start).
    pub feasible: bool,
    /// Whether the certificate before the search settled the schedule: following the
    /// demand is optimal for this lap (docs/model.md#following-the-demand-certified), so
    /// the sort and the price search were skipped and `price` is (just above) the least
    /// price that proves it.
    pub followed: bool,
}

/// The two thresholds at one price.
#[derive(Debug, Clone, Copy)]
struct Thresholds {
    mu: f64,
    c: f64,
    /// (power W, hydrogen power W) of the charging threshold.
    lo: (f64, f64),
    /// (power W, hydrogen power W) of the discharging threshold.
    hi: (f64, f64),
}

impl Thresholds {
    fn at(hull: &HydrogenHull, mu: f64, c: f64) -> Thresholds {
        Thresholds {
            mu,
            c,
            lo: hull.argmin_linear(mu * c),
            hi: hull.argmin_linear(mu),
        }
    }

    /// The best running choice (not off) for demand `d` (W) whose hydrogen power at
    /// `p = d` is `h_d`: (power W, hydrogen power W, store rate W).
    #[inline]
    fn running(&self, d: f64, h_d: f64) -> (f64, f64, f64) {
        if d <= self.lo.0 {
            (self.lo.0, self.lo.1, self.c * (self.lo.0 - d))
        } else if d >= self.hi.0 {
            (self.hi.0, self.hi.1, self.hi.0 - d)
        } else {
            (d, h_d, 0.0)
        }
    }

    /// The store rate with the fuel cell off, W.
    #[inline]
    fn sigma_off(&self, d: f64) -> f64 {
        if d > 0.0 {
            -d
        } else {
            -self.c * d
        }
    }

    /// The cheapest way to run the step: (power W, 0 when off; hydrogen power W; store
    /// rate W).
    #[inline]
    fn choose(&self, d: f64, h_d: f64) -> (f64, f64, f64) {
        let (p, h, sigma) = self.running(d, h_d);
        let sigma_off = self.sigma_off(d);
        if h - self.mu * sigma < -self.mu * sigma_off {
            (p, h, sigma)
        } else {
            (0.0, 0.0, sigma_off)
        }
    }

    /// The least Lagrangian rate of the step on the hull (`hull_d`: the hull at `d`,
    /// used when `d` lies between the thresholds), W.
    #[inline]
    fn dual_rate(&self, d: f64, hull_d: f64) -> f64 {
        let (_, h, sigma) = self.running(d, hull_d);
        (h - self.mu * sigma).min(-self.mu * self.sigma_off(d))
    }
}

/// A price on the store's charge, for pricing one step of motor demand on its own: the
/// least over fuel-cell powers (off, or on the hull of the running range) of hydrogen
/// minus the price times the charge gained. Summed over a lap's steps it is a lower
/// bound on the hydrogen of any schedule that keeps the charge, for any price ≥ 0 (weak
/// duality); the DP bound prices its steps with it.
#[derive(Debug, Clone)]
pub struct StorePrice {
    th: Thresholds,
    hull: HydrogenHull,
    eta_d: f64,
}

impl StorePrice {
    /// The price `mu` (J of hydrogen per J of charge) for a fuel cell behind DC-DC
    /// converters of efficiency `eta_d` and a store of charge efficiency `eta_sc`.
    pub fn new(fc: &FuelCell, eta_d: f64, eta_sc: f64, mu: f64) -> StorePrice {
        let hull = fc.hydrogen_hull().clone();
        let th = Thresholds::at(&hull, mu.max(0.0), eta_sc * eta_d * eta_d);
        StorePrice { th, hull, eta_d }
    }

    /// The price, J/J.
    pub fn mu(&self) -> f64 {
        self.th.mu
    }

    /// The priced cost of a step of motor energy `e_m` (J) over `dt` (s), J.
    #[inline]
    pub fn step_cost_j(&self, e_m: f64, dt: f64) -> f64 {
        if dt <= 0.0 {
            return 0.0;
        }
        self.cost_at_demand_j(self.demand_w(e_m, dt), dt)
    }

    /// The fuel-cell power that would meet motor energy `e_m` (J) over `dt` (s > 0) with
    /// no store flow, W: what [`StorePrice::cost_at_demand_j`] prices.
    #[inline]
    pub fn demand_w(&self, e_m: f64, dt: f64) -> f64 {
        e_m / (self.eta_d * dt)
    }

    /// [`StorePrice::step_cost_j`] of a step of demand `d` (W, from
    /// [`StorePrice::demand_w`]) over `dt` (s > 0), J.
    #[inline(always)]
    pub fn cost_at_demand_j(&self, d: f64, dt: f64) -> f64 {
        let hull_d = if d > self.th.lo.0 && d < self.th.hi.0 {
            self.hull.at(d)
        } else {
            0.0
        };
        self.th.dual_rate(d, hull_d) * dt
    }
}

/// Reusable buffers of the manager (one lap's steps), so a lap allocates nothing once
/// warm, and its options.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    /// Compute the certificate [`OptimalReport::lower_bound_j`] (two more passes).
    pub certify: bool,
    /// Always sort and search, even where following the demand is proven optimal (for the
    /// tests and the benchmark that compare the two ways).
    pub always_search: bool,
    /// Laps whose schedule the certificate before the search settled, and laps that
    /// searched the price, since these buffers were made (what the benchmark counts).
    pub laps_followed: u64,
    /// See [`Scratch::laps_followed`].
    pub laps_searched: u64,
    /// Demand per step, W.
    d: Vec<f64>,
    /// Hydrogen power at the demand on the curve, W (0 outside the running range).
    h_d: Vec<f64>,
    /// The steps with a non-zero demand, packed in lap order: (demand W, hydrogen power
    /// at the demand W, duration s) — what the price search sweeps many times a lap.
    active: Vec<[f64; 3]>,
    /// `active` sorted by demand, and the running sums over it of the durations (s)
    /// and of duration × demand (J), from 0: what [`fast_end`] sums from.
    sorted: Vec<[f64; 3]>,
    sum_t: Vec<f64>,
    sum_dt_d: Vec<f64>,
    /// The schedule, W per step.
    schedule: Vec<f64>,
    /// Two-state programme: per step, where the best way into each state came from.
    from: Vec<u8>,
}

impl Scratch {
    /// Buffers for a manager that also computes its certificate.
    pub fn certifying() -> Scratch {
        Scratch {
            certify: true,
            ..Default::default()
        }
    }
}

/// Parallel-active-hybrid flows with the optimal energy manager (see the module doc).
/// `start_cost_j` is a price in hydrogen, J, on each fuel-cell start (0: none); with a
/// price the steps are no longer separate, and each price's schedule comes from a
/// two-state (on/off) dynamic programme over the steps.
pub fn hybrid_optimal(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    eta_sc: f64,
    fc: &FuelCell,
    start_cost_j: f64,
    scratch: &mut Scratch,
    trace: Option<FlowTrace<'_>>,
) -> (Flows, OptimalReport) {
    let n = e_m.len();
    let hull = fc.hydrogen_hull();
    let (p_min, p_max) = (hull.power_w[0], fc.rated_power_w());
    let c = eta_sc * eta_d * eta_d;
    let s = scratch;
    // Sized once and written by index: the loop then keeps no vector's length in memory.
    s.d.resize(n, 0.0);
    s.h_d.resize(n, 0.0);
    s.active.resize(n, [0.0; 3]);
    let mut idle_t = 0.0; // total time of the steps with no demand
    let mut m = 0; // steps with demand so far

    // What the certificate needs: every demand inside the running range (none negative),
    // the least and the largest demand, and the largest hydrogen per watt at a demand
    // (kept as a fraction, compared by cross-multiplying).
    let mut follow = Follow::default();
    {
        let (d_out, h_out, act) = (&mut s.d[..n], &mut s.h_d[..n], &mut s.active[..n]);
        let (e_m, dt) = (&e_m[..n], &dt[..n]);
        for i in 0..n {
            let d = if dt[i] > 0.0 {
                e_m[i] / (eta_d * dt[i])
            } else {
                0.0
            };
            d_out[i] = d;
            let inside = d > p_min && d < p_max;
            let h_d = if inside { fc.hydrogen_power_w(d) } else { 0.0 };
            h_out[i] = h_d;
            if d == 0.0 {
                idle_t += dt[i];
            } else {
                act[m] = [d, h_d, dt[i]];
                m += 1;
                follow.add(d, h_d, inside);
            }
        }
    }
    s.active.truncate(m);
    let start_cost = start_cost_j.max(0.0);
    if start_cost == 0.0 && c < 1.0 && !s.always_search {
        if let Some(mu) = follow.price(hull, c, idle_t > 0.0) {
            // Following the demand is optimal (see `Follow`): no sort, no search.
            s.laps_followed += 1;
            s.schedule.clear();
            s.schedule
                .extend(s.d[..n].iter().map(|&d| if d > 0.0 { d } else { 0.0 }));
            let lower_bound_j = if s.certify {
                dual_value(s, hull, &Thresholds::at(hull, mu, c), idle_t)
            } else {
                0.0
            };
            let report = OptimalReport {
                price: mu,
                lower_bound_j,
                feasible: true,
                followed: true,
            };
            let schedule = &s.schedule;
            let flows = hybrid_run(e_m, dt, eta_d, eta_sc, fc, |i, _| schedule[i], trace);
            return (flows, report);
        }
    }
    s.laps_searched += 1;
    // With no start cost the end charge at a price can be summed from the steps sorted by
    // demand (`fast_end`); the bracket it finds is checked by two sweeps, and searched
    // again by sweeps if they disagree (as they may where the curve leaves its hull).
    let sorted = start_cost == 0.0 && c < 1.0 && s.active.iter().all(|x| !x[0].is_nan());
    if sorted {
        s.sorted.clear();
        s.sorted.extend_from_slice(&s.active);
        // No demand is NaN (checked above), so this is a total order; a stable sort finds
        // the lap's runs of rising and falling demand, and `partial_cmp` is cheaper than
        // `total_cmp` in wasm.
        s.sorted
            .sort_by(|a, b| a[0].partial_cmp(&b[0]).unwrap_or(std::cmp::Ordering::Equal));
        s.sum_t.clear();
        s.sum_dt_d.clear();
        let (mut t, mut td) = (0.0, 0.0);
        s.sum_t.push(t);
        s.sum_dt_d.push(td);
        for &[d, _, dt] in &s.sorted {
            t += dt;
            td += dt * d;
            s.sum_t.push(t);
            s.sum_dt_d.push(td);
        }
    }
    // The end charge at a price, J (the only figure the search needs); with no start
    // cost the idle steps share one decision. `fast`: from the sorted sums.
    let end_at = |s: &mut Scratch, mu: f64, fast: bool| -> f64 {
        let th = Thresholds::at(hull, mu, c);
        if start_cost > 0.0 {
            return schedule_with_starts(s, dt, &th, start_cost);
        }
        if fast {
            fast_end(s, &th, idle_t)
        } else {
            sweep_end(s, &th, idle_t)
        }
    };
    // The end charge jumps where whole classes of steps switch on: at μ₁ = 1/η_best the
    // fuel cell starts to serve demand, at μ₁/c it starts to charge the store while the
    // car coasts. Bracket the root between those first, then search inside.
    let mu1 = hull.min_ratio();
    let mu_max = (hull.max_slope().max(mu1) / c) * 1.5 + 1.0;
    let mut probes = [
        0.0,
        mu1 * (1.0 - 1e-9),
        mu1 * (1.0 + 1e-9),
        mu1 / c * (1.0 - 1e-9),
    ];
    probes.sort_by(f64::total_cmp);
    let e_zero = end_at(s, 0.0, false);
    let e_max = end_at(s, mu_max, false);
    let feasible = e_max >= 0.0;
    let demand_j: f64 = e_m.iter().map(|e| e.abs()).sum();
    // The bracket (μ_lo, μ_hi) of the price, the end charge from the sums or sweeps.
    let search = |s: &mut Scratch, fast: bool| -> (f64, f64) {
        if e_zero >= 0.0 {
            // Off all lap already keeps the charge (no demand, or regeneration only).
            return (0.0, 0.0);
        } else if !feasible {
            return (mu_max, mu_max);
        }
        let (mut lo, mut e_lo) = (0.0, e_zero);
        let (mut hi, mut e_hi) = (mu_max, e_max);
        for &mu in probes.iter().chain(&[mu1 / c * (1.0 + 1e-9)]) {
            if mu <= lo || mu >= hi {
                continue;
            }
            let e = end_at(s, mu, fast);
            if e >= 0.0 {
                (hi, e_hi) = (mu, e);
                break;
            }
            (lo, e_lo) = (mu, e);
        }
        // Inside the bracket the end charge rises in many small steps: regula falsi
        // with the Illinois correction, falling back to bisection. The switch below costs
        // at most (hi − lo) × (charge moved) over the optimum (each switched step is
        // optimal at `lo`), so stop once that is under a millionth of the lap's demand,
        // or the feasible end overshoots by under a joule.
        let (mut side, mut f_lo, mut f_hi) = (0i8, e_lo, e_hi);
        for _ in 0..60 {
            if e_hi <= 1.0 || (hi - lo) * (e_hi - e_lo) <= 1e-6 * demand_j {
                break;
            }
            let secant = hi - f_hi * (hi - lo) / (f_hi - f_lo);
            let mid = if secant > lo && secant < hi && side.abs() < 3 {
                secant
            } else {
                side = 0;
                0.5 * (lo + hi)
            };
            let e = end_at(s, mid, fast);
            if e >= 0.0 {
                (hi, e_hi, f_hi) = (mid, e, e);
                if side > 0 {
                    f_lo *= 0.5;
                }
                side = side.max(0) + 1;
            } else {
                (lo, e_lo, f_lo) = (mid, e, e);
                if side < 0 {
                    f_hi *= 0.5;
                }
                side = side.min(0) - 1;
            }
        }
        (lo, hi)
    };
    let (mut lo, mut hi) = search(s, sorted);
    if sorted && feasible && lo < hi {
        // The sums round differently from a sweep: keep their bracket only if a sweep
        // agrees on both ends, else search again by sweeps.
        let ok = end_at(s, hi, false) >= 0.0 && (lo == 0.0 || end_at(s, lo, false) < 0.0);
        if !ok {
            (lo, hi) = search(s, false);
        }
    }
    let th_hi = Thresholds::at(hull, hi, c);
    let th_lo = Thresholds::at(hull, lo, c);
    let mut report = OptimalReport {
        price: hi,
        feasible,
        lower_bound_j: 0.0,
        followed: false,
    };
    if s.certify {
        report.lower_bound_j = dual_value(s, hull, &th_hi, idle_t);
        if lo < hi {
            report.lower_bound_j = report
                .lower_bound_j
                .max(dual_value(s, hull, &th_lo, idle_t));
        }
    }
    // The schedule: the feasible price's choices, then the steps whose choice at the
    // other end of the bracket uses less hydrogen switched over, in lap order, while the
    // charge holds.
    let mut h_sched = 0.0;
    if start_cost > 0.0 {
        schedule_with_starts(s, dt, &th_hi, start_cost);
    } else {
        s.schedule.clear();
        let mut end = 0.0;
        for i in 0..n {
            let (p, h, sigma) = th_hi.choose(s.d[i], s.h_d[i]);
            end += sigma * dt[i];
            h_sched += h * dt[i];
            s.schedule.push(p);
        }
        if feasible && lo < hi {
            for i in 0..n {
                let (pa, ha, sa) = th_hi.choose(s.d[i], s.h_d[i]);
                let (pb, hb, sb) = th_lo.choose(s.d[i], s.h_d[i]);
                if pb != pa && hb < ha {
                    let next = end + (sb - sa) * dt[i];
                    if next >= 0.0 {
                        end = next;
                        h_sched += (hb - ha) * dt[i];
                        s.schedule[i] = pb;
                    }
                }
            }
        }
        if feasible && end > 0.0 {
            h_sched -= trim(s, dt, fc, c, end);
        }
        follow_if_better(s, dt, fc, c, h_sched);
    }
    let schedule = &s.schedule;
    let flows = hybrid_run(e_m, dt, eta_d, eta_sc, fc, |i, _| schedule[i], trace);
    (flows, report)
}

/// The certificate before the search (docs/model.md#following-the-demand-certified): the
/// fuel cell following the demand step by step, the store idle, is optimal when one price
/// `μ` makes following the demand every step's own cheapest choice on the hull. For a step
/// of demand `d` inside the running range that asks `ȟ′₋(d) ≤ μ ≤ ȟ′₊(d)/c` (the priced
/// cost `ȟ(p) − μσ(p, d)` falls up to `d` and rises after it) and `h(d) ≤ μ·d` (running
/// beats off, on the curve the lap counts); for a step with no demand, `μ ≤ μ₁/c` (off beats
/// charging at any running power, `μ₁ = min ȟ(p)/p`). The hull's slopes rise with the
/// power, so the slope conditions of every step are those at the largest and the smallest
/// demand. Such a `μ` exists when the largest lower end is under the least upper end; then
/// weak duality gives that no schedule which keeps the charge uses less hydrogen on the
/// hull, and the search would end on the same schedule.
#[derive(Debug, Clone, Copy)]
struct Follow {
    /// Every demand so far lies strictly inside the running range.
    inside: bool,
    d_min: f64,
    d_max: f64,
    /// The largest hydrogen per watt at a demand so far, as (hydrogen W, demand W).
    ratio: (f64, f64),
}

impl Default for Follow {
    fn default() -> Follow {
        Follow {
            inside: true,
            d_min: f64::INFINITY,
            d_max: 0.0,
            ratio: (0.0, 1.0),
        }
    }
}

impl Follow {
    /// One step with a non-zero demand `d` (W), whose hydrogen power on the curve is `h_d`
    /// (W) and which lies inside the running range or not.
    #[inline]
    fn add(&mut self, d: f64, h_d: f64, inside: bool) {
        self.inside &= inside;
        self.d_min = self.d_min.min(d);
        self.d_max = self.d_max.max(d);
        if h_d * self.ratio.1 > self.ratio.0 * d {
            self.ratio = (h_d, d);
        }
    }

    /// A price that proves following the demand optimal, if there is one (`idle`: the lap
    /// has steps with no demand): the least such price, nudged inside the interval.
    fn price(&self, hull: &HydrogenHull, c: f64, idle: bool) -> Option<f64> {
        if !self.inside || self.d_max <= 0.0 || c <= 0.0 {
            return None;
        }
        let low = hull
            .slopes_at(self.d_max)
            .0
            .max(self.ratio.0 / self.ratio.1);
        let mut high = hull.slopes_at(self.d_min).1 / c;
        if idle {
            high = high.min(hull.min_ratio() / c);
        }
        // A price just inside the interval, where the manager's own rule (running strictly
        // cheaper than off, thresholds on either side of every demand) follows the demand:
        // the price the full search ends near.
        (low <= high).then(|| (low * (1.0 + 1e-9)).min(0.5 * (low + high)))
    }
}

/// The end charge at thresholds `th` (J), by a sweep over the steps with demand (the idle
/// ones, `idle_t` s of them, share one choice).
fn sweep_end(s: &Scratch, th: &Thresholds, idle_t: f64) -> f64 {
    let mut end = th.choose(0.0, 0.0).2 * idle_t;
    for &[d, h_d, dt] in &s.active {
        end += th.choose(d, h_d).2 * dt;
    }
    end
}

/// The end charge at thresholds `th` (J), summed from the steps sorted by demand in a few
/// binary searches instead of a sweep: each class of steps (none or regeneration, below
/// the charging threshold, between the thresholds, above the discharging one) runs or is
/// off by one test on the demand, so its charge is a difference of running sums. Between
/// the thresholds a step runs when its hydrogen per watt is under the price, which on a
/// convex curve holds above one demand and not below it.
fn fast_end(s: &Scratch, th: &Thresholds, idle_t: f64) -> f64 {
    let (mu, c) = (th.mu, th.c);
    let ((lo_p, lo_h), (hi_p, hi_h)) = (th.lo, th.hi);
    let srt = &s.sorted;
    let (st, sd) = (&s.sum_t, &s.sum_dt_d);
    let sum = |a: usize, b: usize| (st[b] - st[a], sd[b] - sd[a]);
    let ia = srt.partition_point(|x| x[0] < 0.0);
    let ib = srt.partition_point(|x| x[0] <= lo_p).max(ia);
    let ic = srt.partition_point(|x| x[0] < hi_p).max(ib);
    let m = srt.len();
    let mut e = 0.0;
    // No demand or regeneration: at the charging threshold or off, all alike.
    let (t, td) = sum(0, ia);
    e += if lo_h - mu * c * lo_p < 0.0 {
        c * lo_p * (t + idle_t) - c * td
    } else {
        -c * td
    };
    // Up to the charging threshold: running (charging up to it) above a demand d_B.
    let kb = if mu > 0.0 {
        let d_b = (lo_h - mu * c * lo_p) / (mu * (1.0 - c));
        ia + srt[ia..ib].partition_point(|x| x[0] <= d_b)
    } else {
        ib
    };
    let td_off = sum(ia, kb).1;
    let (t_on, td_on) = sum(kb, ib);
    e += -td_off + c * (lo_p * t_on - td_on);
    // Between the thresholds: following the demand above the lowest demand that pays.
    let kc = ib + srt[ib..ic].partition_point(|x| x[1] >= mu * x[0]);
    e -= sum(ib, kc).1;
    // Above the discharging threshold: all running at it, or all off.
    let (t, td) = sum(ic, m);
    e += if hi_h < mu * hi_p { hi_p * t - td } else { -td };
    e
}

/// Take the charge left over after the split (`excess`, J; at most one step's flow) off
/// the one running step where lowering the power saves the most hydrogen, staying within
/// the running range and on the same side of the demand. Returns the hydrogen saved, J.
fn trim(s: &mut Scratch, dt: &[f64], fc: &FuelCell, c: f64, excess: f64) -> f64 {
    let p_min = fc.hydrogen_hull().power_w[0];
    let mut best: Option<(usize, f64, f64)> = None; // (step, new power, hydrogen saved)
    for i in 0..s.d.len() {
        let (p, d) = (s.schedule[i], s.d[i]);
        if p <= 0.0 || dt[i] <= 0.0 {
            continue;
        }
        // The store rate falls by c per watt while charging (p ≥ d), by 1 below.
        let rate = if p >= d { c } else { 1.0 };
        let q = p - excess / (rate * dt[i]);
        let floor = if p >= d { p_min.max(d) } else { p_min };
        if q < floor {
            continue;
        }
        let saved = (fc.hydrogen_power_w(p) - fc.hydrogen_power_w(q)) * dt[i];
        if best.is_none_or(|(_, _, b)| saved > b) {
            best = Some((i, q, saved));
        }
    }
    match best {
        Some((i, q, saved)) if saved > 0.0 => {
            s.schedule[i] = q;
            saved
        }
        _ => 0.0,
    }
}

/// The dual value at a price: the least Lagrangian cost of every step on the curve's
/// convex hull (each step alone), a lower bound on the hydrogen of any schedule that
/// keeps the charge, J (weak duality; the hull lies under the curve).
fn dual_value(s: &Scratch, hull: &HydrogenHull, th: &Thresholds, idle_t: f64) -> f64 {
    let mut v = th.dual_rate(0.0, 0.0) * idle_t;
    for &[d, _, dt] in &s.active {
        let hull_d = if d > th.lo.0 && d < th.hi.0 {
            hull.at(d)
        } else {
            0.0
        };
        v += th.dual_rate(d, hull_d) * dt;
    }
    v
}

/// The fuel-cell-active schedule run in the hybrid — follow the demand where the fuel
/// cell can, off when there is none — replaces the schedule (of hydrogen `h_sched`, J)
/// when it keeps the charge and uses less hydrogen. On a convex curve it does not (the
/// schedule is optimal); it makes "the hybrid is never worse than fuel cell active" hold
/// by construction on any curve.
fn follow_if_better(s: &mut Scratch, dt: &[f64], fc: &FuelCell, c: f64, h_sched: f64) {
    let (p_min, p_max) = (
        fc.spec.min_power_w.max(fc.hydrogen_hull().power_w[0]),
        fc.rated_power_w(),
    );
    let (h_min, h_max) = (fc.hydrogen_power_w(p_min), fc.hydrogen_power_w(p_max));
    let (mut h_follow, mut end_follow) = (0.0, 0.0);
    for i in 0..s.d.len() {
        let d = s.d[i];
        let (h, sigma) = if d <= 0.0 {
            (0.0, -c * d)
        } else if d <= p_min {
            (h_min, c * (p_min - d))
        } else if d >= p_max {
            (h_max, p_max - d)
        } else {
            (s.h_d[i], 0.0)
        };
        h_follow += h * dt[i];
        end_follow += sigma * dt[i];
    }
    if end_follow >= 0.0 && h_follow < h_sched {
        for i in 0..s.d.len() {
            let d = s.d[i];
            s.schedule[i] = if d <= 0.0 { 0.0 } else { d.clamp(p_min, p_max) };
        }
    }
}

/// The schedule at one price with a price on each fuel-cell start: a two-state dynamic
/// programme (fuel cell off or on) over the steps, written to `s.schedule`. Returns the
/// end charge relative to the start, J.
fn schedule_with_starts(s: &mut Scratch, dt: &[f64], th: &Thresholds, start_cost: f64) -> f64 {
    let n = s.d.len();
    // Forward: the least Lagrangian cost to be off or on after each step; remember
    // whether the best way into "on" came from "off" (a start, bit 1) and into "off"
    // from "on" (bit 2). The lap starts with the fuel cell off.
    let (mut off, mut on) = (0.0f64, f64::INFINITY);
    s.from.clear();
    for i in 0..n {
        let (_, h, sigma) = th.running(s.d[i], s.h_d[i]);
        let on_cost = (h - th.mu * sigma) * dt[i];
        let off_cost = -th.mu * th.sigma_off(s.d[i]) * dt[i];
        let mut bits = 0u8;
        let into_on = if off + start_cost < on {
            bits |= 1;
            off + start_cost
        } else {
            on
        };
        let into_off = if on < off {
            bits |= 2;
            on
        } else {
            off
        };
        s.from.push(bits);
        on = into_on + on_cost;
        off = into_off + off_cost;
    }
    // Backward: follow the choices from the cheaper end state.
    s.schedule.clear();
    s.schedule.resize(n, 0.0);
    let mut state_on = on < off;
    let mut end_j = 0.0;
    for i in (0..n).rev() {
        let d = s.d[i];
        if state_on {
            let (p, _, sigma) = th.running(d, s.h_d[i]);
            s.schedule[i] = p;
            end_j += sigma * dt[i];
            state_on = s.from[i] & 1 == 0;
        } else {
            end_j += th.sigma_off(d) * dt[i];
            state_on = s.from[i] & 2 != 0;
        }
    }
    end_j
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The end charge summed from the sorted steps is the sweep's at every price, on a lap
    /// with regeneration, coasting, demand under, between and over the thresholds.
    #[test]
    fn sorted_sums_give_the_sweeps_end_charge() {
        let d = crate::Design::default_design();
        let fc = FuelCell::new(d.fuel_cell_spec().unwrap()).unwrap();
        let (eta_d, eta_sc) = (0.9, 0.95);
        // Motor energy per step, J, over 0.1–0.3 s steps: regeneration to beyond rated.
        let n = 600;
        let dt: Vec<f64> = (0..n)
            .map(|i| 0.1 + 0.2 * ((i * 7) % 11) as f64 / 10.0)
            .collect();
        let e_m: Vec<f64> = (0..n)
            .map(|i| match i % 5 {
                0 => 0.0,
                1 => -20.0 * ((i % 3) as f64 + 0.5),
                _ => dt[i] * fc.rated_power_w() * 1.3 * ((i * 13) % 97) as f64 / 97.0,
            })
            .collect();
        let mut s = Scratch::default();
        hybrid_optimal(&e_m, &dt, eta_d, eta_sc, &fc, 0.0, &mut s, None);
        assert!(!s.sorted.is_empty() && s.sorted.len() == s.active.len());
        let idle_t: f64 = (0..n).filter(|&i| s.d[i] == 0.0).map(|i| dt[i]).sum();
        let c = eta_sc * eta_d * eta_d;
        let hull = fc.hydrogen_hull();
        for k in 0..400 {
            let mu = 6.0 * k as f64 / 400.0;
            let th = Thresholds::at(hull, mu, c);
            let sweep = sweep_end(&s, &th, idle_t);
            let fast = fast_end(&s, &th, idle_t);
            assert!(
                (fast - sweep).abs() <= 1e-9 * (1.0 + sweep.abs()),
                "μ = {mu}: sums {fast} J, sweep {sweep} J"
            );
        }
    }
}
