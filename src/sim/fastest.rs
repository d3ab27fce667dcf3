//! The least lap time any valid lap can take (docs/model.md#the-fastest-lap-there-can-be):
//! a speed envelope that no lap (the current held at the motor's limit) without a speed-limit violation can leave,
//! and the time of driving it. A design whose envelope lap is slower than the lap-time
//! limit has no feasible strategy at all, and a search need not look for one.

use super::Simulator;

/// Where the speed envelope's sup over `[0, U]` is sought, m/s: the first cell below the
/// envelope is this wide, and each further one twice the last.
const FIRST_CELL_MPS: f64 = 1e-3;

/// The least time a valid lap can take, from [`Simulator::fastest_lap`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastestLap {
    /// No lap (the current held at the motor's limit) without a speed-limit violation, a stall or a start that
    /// cannot be made, is faster than this, s (infinite if none can finish).
    pub lap_time_s: f64,
    /// Where the envelope first falls to rest if no lap can finish (a climb no current
    /// can make), m.
    pub stalls_at_m: Option<f64>,
    /// Why it falls to rest there, if it does: the road's grade and the forces at rest.
    pub stall: Option<Stall>,
}

/// What stops every lap where the [fastest lap there can be](Simulator::fastest_lap)
/// falls to rest: from rest, the most force the motor can put on the road there is no more
/// than what holds the car back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stall {
    /// The road's grade there, % (positive uphill).
    pub grade_pct: f64,
    /// The most tractive force at the wheel from rest, N: the motor at its current limit
    /// through the transmission (0 if it gives none).
    pub drive_n: f64,
    /// The force holding the car back there at walking pace and below, N: rolling
    /// resistance, the grade's pull and the least cornering drag.
    pub resistance_n: f64,
}

impl Simulator {
    /// The least lap time of any lap that breaks neither the current limit nor the speed
    /// limit and does not stall: the time along a speed envelope `U` no such lap can
    /// leave.
    ///
    /// The lap's step is `v²_{i+1} = v²_i + 2 a Δx` with `a` taken at the step's start.
    /// At node `i` and speed `v` no control accelerates more than `a_max(i, v)`: the
    /// motor at the most current it may draw there (`Motor::current_limit_a`, the peak
    /// current or what the bus voltage allows; more is held to it), or
    /// coasting. Over any speed interval `[v_l, v_h]`, `a_max` is at most its value with
    /// the motor's current at `v_l` (that limit and the torque fall with speed) and the
    /// resistances at their least (rolling and grade, which do not depend on speed, aero
    /// at `v_l` — in wind too, `(v − w)|v − w|` rises with `v` —, and the least cornering drag over the interval,
    /// [`crate::cornering::CorneringMap::least_drag_n`]), so
    /// `v_h² + 2 Δx a_max(v_l)` bounds `v²_{i+1}` from any `v` in it. With `U_0 = 0`,
    /// `U²_{i+1}` is the largest such bound over cells covering `[0, U_i]`, capped at the
    /// speed limit; by induction every such lap has `v_i ≤ U_i`, so its step takes
    /// `2Δx/(v_i + v_{i+1}) ≥ 2Δx/(U_i + U_{i+1})`. A step into a stop (the line, a
    /// mid-lap stop) ends at rest by the braking rule, in what may be less time: it counts
    /// none, and the envelope restarts from rest after it.
    pub fn fastest_lap(&self) -> FastestLap {
        let c = &self.c;
        let m = &self.motor;
        let ds = self.track.step_m;
        let n = self.track.steps();
        let kappa = &self.track.curvature_per_m;
        // The most a control can accelerate at node `i` from any speed in `[lo, hi]`
        // (the motor's limit taken at `lo`).
        let a_max = |i: usize, lo: f64, hi: f64| -> f64 {
            let res = self.static_resistance_n(i)
                + self.aero_at_n(i, lo)
                + self.cmap.least_drag_n(lo, hi, kappa[i]);
            let coast = -res * c.inv_m_coast;
            let w = c.n_over_r * lo;
            // The lap lets a command through up to 1e-9 A over the limit.
            let tq = m.k * (m.current_limit_a(w, c.u_bus) + 1e-9) - m.b * w;
            if tq <= 0.0 {
                return coast;
            }
            let mut fx = tq * c.n_t * c.eta_t / c.r_w;
            let mut comp = 0.0;
            if c.one_wheel && c.comp_per_fx2 > 0.0 {
                // Less tractive force can leave more net force: the compensation drag
                // grows as its square.
                fx = fx.min(0.5 / c.comp_per_fx2);
                comp = c.comp_per_fx2 * fx * fx;
            }
            ((fx - comp - res) * c.inv_m_drive).max(coast)
        };
        let vmax2 = c.v_max * c.v_max;
        // A step into a stop (the lap line, a mid-lap stop) ends at rest by the braking
        // rule whatever the physics, and may take less than 2Δx/v (the resistances alone
        // can stop the car sooner): it counts no time and cannot stall the envelope.
        let mut stops = self.mid_lap_stop_nodes();
        stops.push(n);
        let (mut u, mut time) = (0.0f64, 0.0f64);
        for i in 0..n {
            if stops.contains(&(i + 1)) {
                // Still at most the envelope's speed (rest, here), for what follows.
                u = 0.0;
                continue;
            }
            // The bound over the whole of [0, U]: no cell below can beat it once its own
            // top speed's square plus it falls under the best found.
            let whole = 2.0 * ds * a_max(i, 0.0, u);
            let mut best = f64::NEG_INFINITY;
            let (mut hi, mut width) = (u, FIRST_CELL_MPS);
            loop {
                let lo = (hi - width).max(0.0);
                best = best.max(hi * hi + 2.0 * ds * a_max(i, lo, hi));
                if lo <= 0.0 || lo * lo + whole <= best {
                    break;
                }
                (hi, width) = (lo, 2.0 * width);
            }
            let uu = best.min(vmax2);
            if uu <= 0.0 {
                return FastestLap {
                    lap_time_s: f64::INFINITY,
                    stalls_at_m: Some(i as f64 * ds),
                    stall: Some(self.stall_at(i)),
                };
            }
            let next = uu.sqrt();
            time += 2.0 * ds / (u + next);
            u = next;
        }
        FastestLap {
            lap_time_s: time,
            stalls_at_m: None,
            stall: None,
        }
    }

    /// What holds the car at rest at node `i`: the grade there, and from rest the most
    /// tractive force against the resistances at walking pace and below.
    fn stall_at(&self, i: usize) -> Stall {
        let (c, m) = (&self.c, &self.motor);
        let tq = m.k * m.current_limit_a(0.0, c.u_bus);
        Stall {
            grade_pct: 100.0 * crate::math::tan(self.track.grade_rad[i]),
            drive_n: (tq * c.n_t * c.eta_t / c.r_w).max(0.0),
            resistance_n: self.static_resistance_n(i)
                + self
                    .cmap
                    .least_drag_n(0.0, FIRST_CELL_MPS, self.track.curvature_per_m[i]),
        }
    }

    /// Whether no strategy can meet the lap time the optimiser and the bound aim at (the
    /// [target](Simulator::target_time_s): the limit less the margin kept): the [fastest
    /// lap there can be](Simulator::fastest_lap) is slower than it (by more than the
    /// lap's rounding). With no margin, the limit itself.
    pub fn cannot_meet_time_limit(&self) -> Option<FastestLap> {
        let f = self.fastest_lap();
        let target = self.target_time_s();
        (f.lap_time_s > target * (1.0 + 1e-9) + 1e-6).then_some(f)
    }
}
