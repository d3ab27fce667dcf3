//! One step of the model (docs/model.md#the-1-m-scheme): from the state at node `i`
//! (speed `v` and its square `vv`) and the step's control to the forces, the motor's
//! operating point, the acceleration, the state at node `i + 1`, the step's duration and
//! the motor's electrical energy. This is the one copy of the one-step physics: the lap
//! loop ([`Simulator::simulate`]) and the DP bound (`optimize::bound`) both call it, and a
//! test runs the two side by side and finds them equal step for step.
//!
//! Everything is held over the step at its value at node `i` (resistances, current,
//! torque), except the motor power, which is integrated by the trapezoid between the
//! speeds at both ends (3.4). `v²` is carried as state beside `v` so a coasting step on a
//! straight waits on no square root.

use super::{Simulator, StepControl};

/// The resistances at one node and speed, N (positive opposing motion; grade signed,
/// positive uphill).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Resistances {
    /// Aerodynamic drag ½ρC_DAv², N.
    pub aero_n: f64,
    /// Rolling resistance C_rr·m·g·cos θ, N.
    pub rolling_n: f64,
    /// Grade force m·g·sin θ, N.
    pub grade_n: f64,
    /// Cornering tyre drag from the bicycle model, N.
    pub cornering_n: f64,
}

impl Resistances {
    /// Their sum, N.
    #[inline]
    pub fn total_n(&self) -> f64 {
        self.aero_n + self.rolling_n + self.grade_n + self.cornering_n
    }
}

/// How a step ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepEnd {
    /// The car reaches node `i + 1` moving (or at rest at the stop it brakes for).
    Reached,
    /// The car comes to rest inside the step, at this position, m.
    Stall {
        /// Where it stops, m.
        at_m: f64,
    },
    /// The car is at rest and nothing drives it on.
    CannotStart,
}

/// One step's forces, motor operating point and outcome.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The resistances at the step's start.
    pub resist: Resistances,
    /// Tractive force at the wheel while motoring, N.
    pub tractive_n: f64,
    /// One-driven-wheel compensation drag, N.
    pub compensation_n: f64,
    /// Mechanical braking force, N.
    pub brake_n: f64,
    /// Braking force taken by the motor as a generator (regeneration), N.
    pub regen_n: f64,
    /// Motor DC current held over the step, A (negative when regenerating).
    pub current_a: f64,
    /// Motor terminal voltage at the step's start, V.
    pub voltage_v: f64,
    /// Motor shaft torque, N·m.
    pub torque_nm: f64,
    /// Whether the motor drives the wheel through the freehub.
    pub engaged: bool,
    /// When the command was over what the motor's peak current and the bus voltage
    /// allow: the current limit used instead, A.
    pub limited_to_a: Option<f64>,
    /// Acceleration over the step, m/s².
    pub accel_mps2: f64,
    /// How the step ends; the fields below are zero unless it is [`StepEnd::Reached`].
    pub end: StepEnd,
    /// Speed at node `i + 1`, m/s.
    pub v_next_mps: f64,
    /// Its square, m²/s² (carried as state).
    pub vv_next: f64,
    /// Duration of the step, s.
    pub dt_s: f64,
    /// Motor speed at both ends, rad/s.
    pub motor_speed_rad_s: [f64; 2],
    /// Motor DC power at the step's start, W.
    pub motor_power_start_w: f64,
    /// Motor electrical energy over the step (trapezoid), J (negative when regenerating).
    pub motor_energy_j: f64,
}

/// Motoring steps from one state for many current commands at once
/// ([`Simulator::motor_steps`]), one entry per command.
#[derive(Debug, Clone, Default)]
pub struct MotorSteps {
    /// Speed at node `i + 1`, m/s.
    pub v_next_mps: Vec<f64>,
    /// Duration of the step, s.
    pub dt_s: Vec<f64>,
    /// Motor electrical energy over the step, J.
    pub motor_energy_j: Vec<f64>,
    /// Whether the motor delivers the command as asked (within its current and voltage
    /// limits, with positive torque) and the car reaches the next node; the other
    /// fields mean nothing where it does not.
    pub ok: Vec<bool>,
}

impl Simulator {
    /// The resistances at node `i` at speed `v` (with `vv` = v², carried as state).
    #[inline]
    pub fn resistances(&self, i: usize, v: f64, vv: f64) -> Resistances {
        let c = &self.c;
        Resistances {
            aero_n: match self.wind_along.get(i) {
                Some(&w) => {
                    let u = v - w;
                    c.rho_cda_half * u * u.abs()
                }
                None => c.rho_cda_half * vv,
            },
            rolling_n: c.fr * c.weight * self.cos_t[i],
            grade_n: c.weight * self.sin_t[i],
            cornering_n: self.cmap.drag_n(v, self.track.curvature_per_m[i]),
        }
    }

    /// One step from node `i` at speed `v` (`vv` = v²) under `control`.
    #[inline]
    pub fn step(&self, i: usize, v: f64, vv: f64, control: StepControl) -> Step {
        let r = self.resistances(i, v, vv);
        self.step_with(i, v, vv, &r, control)
    }

    /// [`Self::step`] with the resistances already computed (the DP tries many controls
    /// at one state).
    #[inline]
    pub fn step_with(
        &self,
        i: usize,
        v: f64,
        vv: f64,
        r: &Resistances,
        control: StepControl,
    ) -> Step {
        self.step_on_bus(i, v, vv, r, control, self.c.u_bus)
    }

    /// [`Self::step_with`] on a bus of `u_bus` volts instead of the design's (a battery
    /// car's bus follows its pack's terminal voltage from step to step).
    #[inline]
    pub fn step_on_bus(
        &self,
        i: usize,
        v: f64,
        vv: f64,
        r: &Resistances,
        control: StepControl,
        u_bus: f64,
    ) -> Step {
        let c = &self.c;
        let m = &self.motor;
        let ds = self.track.step_m;
        let res = r.total_n();
        let w0 = c.n_over_r * v;
        let mut s = Step {
            resist: *r,
            tractive_n: 0.0,
            compensation_n: 0.0,
            brake_n: 0.0,
            regen_n: 0.0,
            current_a: 0.0,
            voltage_v: 0.0,
            torque_nm: 0.0,
            engaged: false,
            limited_to_a: None,
            accel_mps2: 0.0,
            end: StepEnd::Reached,
            v_next_mps: 0.0,
            vv_next: 0.0,
            dt_s: 0.0,
            motor_speed_rad_s: [w0, 0.0],
            motor_power_start_w: 0.0,
            motor_energy_j: 0.0,
        };
        let a = match control {
            StepControl::Motor(i_cmd) => {
                // The limit needs a division; only compute it when the command is out of
                // reach (over peak current or over the bus voltage).
                let within = i_cmd <= m.i_peak && m.voltage_v(w0, i_cmd) <= u_bus;
                let lim = if within {
                    i_cmd
                } else {
                    m.current_limit_a(w0, u_bus)
                };
                let i_act = if i_cmd > lim + 1e-9 {
                    s.limited_to_a = Some(lim);
                    lim
                } else {
                    i_cmd
                };
                let tq = m.torque_nm(w0, i_act);
                if tq > 0.0 {
                    s.engaged = true;
                    s.current_a = i_act;
                    s.torque_nm = tq;
                    s.voltage_v = m.voltage_v(w0, i_act);
                    let fx = tq * c.n_t * c.eta_t / c.r_w;
                    s.tractive_n = fx;
                    if c.one_wheel {
                        s.compensation_n = c.comp_per_fx2 * fx * fx;
                    }
                    (fx - res - s.compensation_n) * c.inv_m_drive
                } else {
                    -res * c.inv_m_coast
                }
            }
            StepControl::Coast => -res * c.inv_m_coast,
            StepControl::Brake(stop) => {
                let d = (stop.saturating_sub(i)) as f64 * ds;
                let need = if d > 0.0 {
                    c.m_coast * vv / (2.0 * d) - res
                } else {
                    0.0
                };
                let mut fb = need.max(0.0);
                let mut f_regen = 0.0;
                if c.regen && fb > 0.0 && v > 0.0 {
                    // The motor takes what it can through the transmission: no more than
                    // its peak current, nor more than the current that returns the most
                    // power (beyond it a larger braking current returns less, and at
                    // twice it the motor would draw power to brake); the mechanical brake
                    // takes the rest.
                    let t_needed = fb * c.r_w * c.eta_t / c.n_t;
                    let i_gen = m
                        .current_for_torque_a(w0, -t_needed)
                        .max(-m.i_peak)
                        .max(m.best_generating_current_a(w0));
                    let t_gen = m.torque_nm(w0, i_gen).min(0.0);
                    f_regen = (-t_gen * c.n_t / (c.r_w * c.eta_t)).min(fb);
                    if f_regen > 0.0 {
                        let i_m = m.current_for_torque_a(w0, -f_regen * c.r_w * c.eta_t / c.n_t);
                        s.current_a = i_m;
                        s.torque_nm = m.torque_nm(w0, i_m);
                        s.voltage_v = m.voltage_v(w0, i_m);
                        fb -= f_regen;
                    }
                }
                s.brake_n = fb;
                s.regen_n = f_regen;
                (-res - fb - f_regen) * c.inv_m_coast
            }
        };
        s.accel_mps2 = a;
        let v2 = vv + 2.0 * a * ds;
        let arrives_at_stop = matches!(control, StepControl::Brake(stop) if stop == i + 1);
        let v_next = if arrives_at_stop {
            0.0
        } else if v <= 0.0 && a <= 1e-12 {
            s.end = StepEnd::CannotStart;
            return s;
        } else if v2 <= 0.0 {
            let x = i as f64 * ds;
            let at_m = if a < 0.0 { x + vv / (-2.0 * a) } else { x };
            s.end = StepEnd::Stall { at_m };
            return s;
        } else {
            v2.sqrt()
        };
        s.v_next_mps = v_next;
        s.vv_next = if arrives_at_stop { 0.0 } else { v2 };
        let dt = if a.abs() < 1e-9 {
            ds / v.max(1e-9)
        } else {
            (v_next - v) / a
        };
        s.dt_s = dt;
        let w1 = c.n_over_r * v_next;
        s.motor_speed_rad_s[1] = w1;
        // Motor energy by the trapezoid (3.4), the current held over the step.
        if s.engaged || s.regen_n > 0.0 {
            let i_m = s.current_a;
            let p0 = s.voltage_v * i_m;
            let p1 = m.voltage_v(w1, i_m) * i_m;
            s.motor_power_start_w = p0;
            s.motor_energy_j = 0.5 * (p0 + p1) * dt;
        }
        s
    }

    /// [`Self::step_with`] under `StepControl::Motor(i)` for every command `i` of
    /// `currents` at once, from speed `v` (`vv` = v²) with the resistances `r`, into
    /// `out`: the same arithmetic in the same order, so the same numbers bit for bit
    /// where a step is `ok` (a test holds them to it). Written without branches that
    /// differ between commands, so the loop runs several commands per instruction; the
    /// DP bound steps every current level of its grid at every state with it.
    // The negated comparisons are `step_with`'s branches as masks: a NaN goes the same way.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn motor_steps(
        &self,
        v: f64,
        vv: f64,
        r: &Resistances,
        currents: &[f64],
        out: &mut MotorSteps,
    ) {
        let c = &self.c;
        let m = &self.motor;
        let ds = self.track.step_m;
        let res = r.total_n();
        let w0 = c.n_over_r * v;
        let lim = m.current_limit_a(w0, c.u_bus);
        let n = currents.len();
        out.v_next_mps.resize(n, 0.0);
        out.dt_s.resize(n, 0.0);
        out.motor_energy_j.resize(n, 0.0);
        out.ok.resize(n, false);
        let (v_out, dt_out) = (&mut out.v_next_mps[..n], &mut out.dt_s[..n]);
        let (e_out, ok_out) = (&mut out.motor_energy_j[..n], &mut out.ok[..n]);
        let cannot_start_below = v <= 0.0;
        for k in 0..n {
            let i = currents[k];
            let u0 = m.voltage_v(w0, i);
            // Held to the limit (refused here) only when out of reach by more than the
            // lap's tolerance.
            let within = i <= m.i_peak && u0 <= c.u_bus;
            let delivered = within || !(i > lim + 1e-9);
            let tq = m.torque_nm(w0, i);
            let fx = tq * c.n_t * c.eta_t / c.r_w;
            let comp = if c.one_wheel {
                c.comp_per_fx2 * fx * fx
            } else {
                0.0
            };
            let a = (fx - res - comp) * c.inv_m_drive;
            let v2 = vv + 2.0 * a * ds;
            let v1 = v2.sqrt();
            let dt = if a.abs() < 1e-9 {
                ds / v.max(1e-9)
            } else {
                (v1 - v) / a
            };
            let w1 = c.n_over_r * v1;
            let p0 = u0 * i;
            let p1 = m.voltage_v(w1, i) * i;
            v_out[k] = v1;
            dt_out[k] = dt;
            e_out[k] = 0.5 * (p0 + p1) * dt;
            ok_out[k] =
                delivered & (tq > 0.0) & !(cannot_start_below & (a <= 1e-12)) & !(v2 <= 0.0);
        }
    }
}
