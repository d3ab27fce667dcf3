//! One lap, in named phases (docs/model.md#the-1-m-scheme): lay the strategy onto the
//! steps, drive the steps (the one-step physics of `step`, the constraint checks and the
//! wheel-side ledger), the powertrain (motor energy to hydrogen through the energy
//! manager), close the ledger, and report (scores, sizing, traction, sections, trace).

use super::controls::StepControl;
use super::result::{
    BatteryReport, CurrentHeld, LapResult, LapStart, SectionReport, TractionReport,
};
use super::step::{Step, StepEnd};
use super::trace::{Trace, TraceColumn};
use super::violation::{Span, Violation};
use super::{EnergyLedger, Simulator};
use crate::powertrain::battery::PackState;
use crate::powertrain::{self, Configuration, EnergyManager, FlowTrace, Flows};
use crate::strategy::{Section, Strategy};
use crate::traction::traction_limit_n;
use crate::units::{mps_to_kmh, rad_s_to_rpm};

/// One step of a lap as the lap loop took it: the state and control it started from, and
/// what [`Simulator::step`] gave. Recorded by [`Simulator::simulate_recorded`], so other
/// users of the step function (the DP bound) can be checked against the lap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Node index (the step runs from this node to the next).
    pub node: usize,
    /// Speed at the node, m/s.
    pub v_mps: f64,
    /// Its square as carried by the loop, m²/s².
    pub vv: f64,
    /// The step's control.
    pub control: StepControl,
    /// The step.
    pub step: Step,
}

/// Where the lap loop sends each step: nowhere in a normal lap, a list when recording.
trait StepSink {
    fn record(&mut self, node: usize, v: f64, vv: f64, control: StepControl, step: &Step);
}

/// The normal lap: records nothing (compiled away).
struct NoSink;

impl StepSink for NoSink {
    #[inline(always)]
    fn record(&mut self, _: usize, _: f64, _: f64, _: StepControl, _: &Step) {}
}

impl StepSink for Vec<StepRecord> {
    fn record(&mut self, node: usize, v: f64, vv: f64, control: StepControl, step: &Step) {
        self.push(StepRecord {
            node,
            v_mps: v,
            vv,
            control,
            step: *step,
        });
    }
}

/// What driving the steps leaves for the later phases.
struct Driven {
    /// Steps completed (the lap's steps unless the car stalled).
    steps: usize,
    completed: bool,
    /// Time and speed at the last node reached.
    t: f64,
    v: f64,
    vmax: f64,
    /// The wheel-side part of the ledger.
    led: EnergyLedger,
    traction: TractionReport,
    /// Speed at the start, m/s.
    v_start: f64,
    /// A battery design's flows and pack.
    battery: Option<(Flows, BatteryReport)>,
    /// Where the current was held at the motor's limit.
    held: Vec<CurrentHeld>,
}

impl Simulator {
    /// Simulate one lap. Never panics and never returns NaN: a stall or a start that
    /// cannot be made ends the lap with a violation.
    ///
    /// With flying laps (`event.flying_laps`) this is the repeated flying lap: it starts at
    /// the speed it ends with ([`Simulator::flying_start`]), from the design's starting
    /// charge.
    pub fn simulate(&mut self, strategy: &Strategy, want_trace: bool) -> LapResult {
        let start = if self.c.flying {
            LapStart {
                speed_mps: self.flying_start(strategy),
                pack: None,
            }
        } else {
            LapStart::default()
        };
        self.run(strategy, want_trace, &mut NoSink, start)
    }

    /// Simulate one lap from a given start (a flying lap's speed at the lap line, the
    /// pack an attempt's earlier laps left).
    pub fn simulate_from(
        &mut self,
        strategy: &Strategy,
        want_trace: bool,
        start: LapStart,
    ) -> LapResult {
        self.run(strategy, want_trace, &mut NoSink, start)
    }

    /// Simulate one lap (with its trace) and record every step it took, for checks of
    /// the step function's other users against the lap.
    pub fn simulate_recorded(&mut self, strategy: &Strategy) -> (LapResult, Vec<StepRecord>) {
        let mut steps = Vec::with_capacity(self.track.steps());
        let lap = self.run(strategy, true, &mut steps, LapStart::default());
        (lap, steps)
    }

    fn run<S: StepSink>(
        &mut self,
        strategy: &Strategy,
        want_trace: bool,
        sink: &mut S,
        start: LapStart,
    ) -> LapResult {
        let mut violations = Vec::new();
        // The per-step scratch arrays, taken for the lap and put back after.
        let mut ctl = std::mem::take(&mut self.ctl);
        let mut e_m = std::mem::take(&mut self.e_m);
        let mut dt = std::mem::take(&mut self.dt);
        self.lay_out(strategy, &mut ctl, &mut violations);
        let n = self.track.steps();
        let mut trace = want_trace.then(|| Trace::zeros(n + 1));
        let driven = self.drive(
            &ctl,
            &mut e_m,
            &mut dt,
            trace.as_mut(),
            &mut violations,
            sink,
            start,
        );
        let flows = match &driven.battery {
            Some((f, _)) => *f,
            None => {
                let mut scratch = std::mem::take(&mut self.manager_scratch);
                let f = self.flows(
                    &e_m[..driven.steps],
                    &dt[..driven.steps],
                    &mut scratch,
                    trace.as_mut(),
                );
                self.manager_scratch = scratch;
                f
            }
        };
        self.ctl = ctl;
        self.e_m = e_m;
        self.dt = dt;
        self.report(strategy, driven, &flows, violations, trace)
    }

    /// Drive the lap's steps: the step physics, the constraint checks and the wheel-side
    /// ledger, with the motor energy and duration of each step written out for the
    /// powertrain phase.
    fn drive<S: StepSink>(
        &self,
        ctl: &[StepControl],
        e_m_out: &mut [f64],
        dt_out: &mut [f64],
        mut trace: Option<&mut Trace>,
        violations: &mut Vec<Violation>,
        sink: &mut S,
        start: LapStart,
    ) -> Driven {
        let n = self.track.steps();
        let ds = self.track.step_m;
        let c = &self.c;
        let m = &self.motor;
        let want_trace = trace.is_some();
        let mut led = EnergyLedger::default();
        let (mut v, mut t) = (start.speed_mps.max(0.0), 0.0f64);
        // v², carried as state beside v: a coasting step on a straight then needs no square
        // root on the step-to-step dependency chain (the root is still taken, off it).
        let mut vv = v * v;
        let v_start = v;
        // A battery design's pack: its state, what went through it, and its limits' spans.
        let bat = self.battery.as_ref();
        let mut pack = bat.map(|b| start.pack.unwrap_or_else(|| PackState::start(b)));
        let soc_start = pack.map_or(0.0, |p| p.soc);
        let mut bflows = Flows {
            battery: true,
            ..Flows::default()
        };
        let (mut lowest_cell_v, mut peak_cell_a) = (f64::INFINITY, 0.0f64);
        let (mut sp_bcur, mut sp_bvolt) = (Span::default(), Span::default());
        let mut completed = true;
        let mut steps_done = n;
        let mut vmax = 0.0f64;
        let mut tr = TractionReport {
            min_margin: f64::INFINITY,
            ..Default::default()
        };
        let (mut sp_speed, mut sp_trac, mut sp_cur, mut sp_brake) = (
            Span::default(),
            Span::default(),
            Span::default(),
            Span::default(),
        );
        // Where the current is held at the motor's limit (reported, not a violation).
        let mut held: Vec<CurrentHeld> = Vec::new();
        // Mid-lap stops as node indices, in order; `next_stop` points at the next one.
        let stop_nodes = self.mid_lap_stop_nodes();
        let mut next_stop = 0usize;
        // Slices of exactly `n` let the compiler drop the bounds checks in the loop.
        let (sin_t, cos_t) = (&self.sin_t[..n], &self.cos_t[..n]);
        let ctl = &ctl[..n];
        let (e_m_out, dt_out) = (&mut e_m_out[..n], &mut dt_out[..n]);
        for i in 0..n {
            let x = i as f64 * ds;
            let control = ctl[i];
            // Without a DC-DC a battery car's bus is its pack's terminal, sagging with the
            // current of the step before.
            let st = match (bat, pack.as_ref()) {
                (Some(b), Some(ps)) if b.dcdc.is_none() => {
                    let r = self.resistances(i, v, vv);
                    self.step_on_bus(i, v, vv, &r, control, b.bus_voltage_v(ps))
                }
                _ => self.step(i, v, vv, control),
            };
            sink.record(i, v, vv, control, &st);
            match (control, st.limited_to_a) {
                (StepControl::Motor(i_cmd), Some(lim)) => sp_cur.hit(x, i_cmd, lim),
                _ => held.extend(sp_cur.close().map(|s| held_of(s, ds))),
            }
            match st.end {
                StepEnd::Reached => {}
                StepEnd::CannotStart => {
                    violations.push(Violation::CannotStart { at_m: x });
                    completed = false;
                    steps_done = i;
                    break;
                }
                StepEnd::Stall { at_m } => {
                    violations.push(Violation::Stall { at_m });
                    completed = false;
                    steps_done = i;
                    break;
                }
            }
            let (v_next, vv_next, dt) = (st.v_next_mps, st.vv_next, st.dt_s);
            let a = st.accel_mps2;
            let r = &st.resist;
            e_m_out[i] = st.motor_energy_j;
            dt_out[i] = dt;
            account(&mut led, &st, vv, m, c, ds);
            if let (Some(b), Some(ps)) = (bat, pack.as_mut()) {
                let soc_here = ps.soc;
                let k = b.step(ps, st.motor_energy_j, dt, self.pt.controller_efficiency);
                bflows.joulemeter_j += k.joulemeter_j;
                bflows.battery_loss_j += k.loss_j;
                bflows.controller_loss_j += k.converter_loss_j;
                let cell_a = k.current_a / b.cells_parallel as f64;
                let cell_v = k.terminal_v / b.cells_series as f64;
                peak_cell_a = peak_cell_a.max(cell_a);
                lowest_cell_v = lowest_cell_v.min(cell_v);
                if cell_a > b.cell.max_current_a {
                    sp_bcur.hit(x, cell_a, b.cell.max_current_a);
                } else if let Some(s) = sp_bcur.close() {
                    violations.push(Violation::BatteryCurrent {
                        from_m: s.from,
                        to_m: s.to + ds,
                        cell_current_a: s.a,
                        max_a: b.cell.max_current_a,
                    });
                }
                if !k.delivered || cell_v < b.cell.min_voltage_v {
                    sp_bvolt.hit(x, b.cell.min_voltage_v, cell_v);
                } else if let Some(s) = sp_bvolt.close() {
                    violations.push(Violation::BatteryVoltage {
                        from_m: s.from,
                        to_m: s.to + ds,
                        cell_voltage_v: s.b,
                        min_v: b.cell.min_voltage_v,
                    });
                }
                if let Some(tc) = trace.as_deref_mut() {
                    tc.set(TraceColumn::BatteryCurrentA, i, k.current_a);
                    tc.set(TraceColumn::TerminalVoltageV, i, k.terminal_v);
                    tc.set(TraceColumn::Soc, i, soc_here);
                }
            }

            // Constraints.
            if v_next > c.v_max {
                sp_speed.hit(x + ds, v_next, 0.0);
            } else if let Some(s) = sp_speed.close() {
                violations.push(Violation::SpeedLimit {
                    from_m: s.from,
                    to_m: s.to,
                    max_kmh: mps_to_kmh(s.a),
                    limit_kmh: mps_to_kmh(c.v_max),
                });
            }
            let (sin, cos) = (sin_t[i], cos_t[i]);
            let (mut avail_dry, mut avail_wet) = (0.0, 0.0);
            let driving = st.engaged || st.regen_n > 0.0;
            if driving || want_trace {
                let w_r = c.weight * cos * c.b_over_l
                    + (r.aero_n + c.weight * sin + c.mass * a) * c.h_over_l;
                avail_dry = traction_limit_n(c.mu_dry, w_r, c.nw, c.rear_wheels);
                avail_wet = traction_limit_n(c.mu_wet, w_r, c.nw, c.rear_wheels);
                let avail = traction_limit_n(c.mu_road, w_r, c.nw, c.rear_wheels);
                let f_drive = st.tractive_n.max(st.regen_n);
                if driving {
                    if f_drive > tr.peak_tractive_n {
                        tr.peak_tractive_n = f_drive;
                        tr.peak_at_m = x;
                        tr.available_dry_n = avail_dry;
                        tr.available_wet_n = avail_wet;
                    }
                    if f_drive > 0.0 {
                        tr.min_margin = tr.min_margin.min(avail / f_drive);
                    }
                    if f_drive > avail {
                        sp_trac.hit(x, f_drive, avail);
                    } else if let Some(s) = sp_trac.close() {
                        violations.push(Violation::Traction {
                            from_m: s.from,
                            to_m: s.to + ds,
                            tractive_n: s.a,
                            available_n: s.b,
                        });
                    }
                }
            }
            // Braking grip: every wheel brakes, so the tyres give at most μ·W·cos θ
            // (docs/model.md#braking-grip).
            let braking = st.brake_n + st.regen_n;
            let grip = self.braking_grip_n(i);
            if braking > grip {
                sp_brake.hit(x, braking, grip);
            } else if let Some(s) = sp_brake.close() {
                violations.push(Violation::Braking {
                    from_m: s.from,
                    to_m: s.to + ds,
                    braking_n: s.a,
                    available_n: s.b,
                });
            }
            // A mandatory mid-lap stop passed without stopping.
            if next_stop < stop_nodes.len() && stop_nodes[next_stop] == i + 1 {
                next_stop += 1;
                if v_next > 0.0 {
                    violations.push(Violation::MissedStop {
                        at_m: (i + 1) as f64 * ds,
                        speed_kmh: mps_to_kmh(v_next),
                    });
                }
            }
            if let Some(tc) = trace.as_deref_mut() {
                let p0 = st.motor_power_start_w;
                let w0 = st.motor_speed_rad_s[0];
                let eff = if st.engaged && p0 > 0.0 {
                    st.torque_nm * w0 / p0
                } else {
                    0.0
                };
                use TraceColumn as C;
                tc.set(C::PositionM, i, x);
                tc.set(C::TimeS, i, t);
                tc.set(C::SpeedKmh, i, mps_to_kmh(v));
                tc.set(C::AccelMps2, i, a);
                tc.set(C::GradePct, i, sin / cos * 100.0);
                tc.set(C::CurvaturePerM, i, self.track.curvature_per_m[i]);
                tc.set(C::ElevationM, i, self.track.elevation_m[i]);
                tc.set(C::AeroN, i, r.aero_n);
                tc.set(C::WindAlongMps, i, self.wind_along_mps(i));
                tc.set(C::RollingN, i, r.rolling_n);
                tc.set(C::GradeN, i, r.grade_n);
                tc.set(C::CorneringN, i, r.cornering_n);
                tc.set(C::CompensationN, i, st.compensation_n);
                tc.set(C::BrakeN, i, st.brake_n);
                tc.set(C::TractiveN, i, st.tractive_n - st.regen_n);
                tc.set(C::TractionAvailableDryN, i, avail_dry);
                tc.set(C::TractionAvailableWetN, i, avail_wet);
                tc.set(C::MotorCurrentA, i, st.current_a);
                tc.set(C::MotorVoltageV, i, st.voltage_v);
                tc.set(C::MotorTorqueNm, i, st.torque_nm);
                tc.set(C::MotorSpeedRpm, i, rad_s_to_rpm(w0));
                tc.set(C::MotorEfficiency, i, eff);
                tc.set(C::MotorPowerW, i, p0);
            }
            vmax = vmax.max(v_next);
            t += dt;
            v = v_next;
            vv = vv_next;
        }
        // Close open spans.
        if let Some(s) = sp_speed.close() {
            violations.push(Violation::SpeedLimit {
                from_m: s.from,
                to_m: s.to,
                max_kmh: mps_to_kmh(s.a),
                limit_kmh: mps_to_kmh(c.v_max),
            });
        }
        if let Some(s) = sp_trac.close() {
            violations.push(Violation::Traction {
                from_m: s.from,
                to_m: s.to + ds,
                tractive_n: s.a,
                available_n: s.b,
            });
        }
        if let Some(s) = sp_brake.close() {
            violations.push(Violation::Braking {
                from_m: s.from,
                to_m: s.to + ds,
                braking_n: s.a,
                available_n: s.b,
            });
        }
        held.extend(sp_cur.close().map(|s| held_of(s, ds)));
        if let Some(s) = sp_bcur.close() {
            violations.push(Violation::BatteryCurrent {
                from_m: s.from,
                to_m: s.to + ds,
                cell_current_a: s.a,
                max_a: bat.map_or(0.0, |b| b.cell.max_current_a),
            });
        }
        if let Some(s) = sp_bvolt.close() {
            violations.push(Violation::BatteryVoltage {
                from_m: s.from,
                to_m: s.to + ds,
                cell_voltage_v: s.b,
                min_v: bat.map_or(0.0, |b| b.cell.min_voltage_v),
            });
        }
        // The lap line is a stop unless the laps are flying.
        if completed && v > 1e-6 && !c.flying {
            violations.push(Violation::MissedStop {
                at_m: self.track.length_m,
                speed_kmh: mps_to_kmh(v),
            });
        }
        led.kinetic_change = 0.5 * c.m_coast * (v * v - v_start * v_start);
        if completed && t > c.t_max {
            violations.push(Violation::LapTime {
                time_s: t,
                limit_s: c.t_max,
            });
        }
        if !tr.min_margin.is_finite() {
            tr.min_margin = 0.0;
        }
        let battery = pack.map(|p| {
            if let Some(tc) = trace {
                tc.set(TraceColumn::Soc, steps_done, p.soc);
                tc.set(
                    TraceColumn::TerminalVoltageV,
                    steps_done,
                    bat.map_or(0.0, |b| b.bus_voltage_v(&p)),
                );
            }
            (
                bflows,
                BatteryReport {
                    soc_start,
                    soc_end: p.soc,
                    lowest_cell_voltage_v: if lowest_cell_v.is_finite() {
                        lowest_cell_v
                    } else {
                        bat.map_or(0.0, |b| b.cell_ocv_v(p.soc))
                    },
                    peak_cell_current_a: peak_cell_a,
                    pack_end: p,
                },
            )
        });
        Driven {
            steps: steps_done,
            completed,
            t,
            v,
            vmax,
            led,
            traction: tr,
            v_start,
            battery,
            held,
        }
    }

    /// The powertrain phase: the steps' motor energies through the configuration's
    /// energy manager to hydrogen (and the fuel-cell, supercapacitor and hydrogen
    /// columns of the trace).
    fn flows(
        &self,
        e_m: &[f64],
        dt: &[f64],
        scratch: &mut powertrain::optimal::Scratch,
        trace: Option<&mut Trace>,
    ) -> Flows {
        let steps = e_m.len();
        let eta_d = self.pt.dcdc_efficiency;
        let eta_sc = self.pt.supercap_efficiency;
        let ft = trace.map(|tc| {
            let [fc_w, sc_j, h2_j] = tc
                .columns
                .get_disjoint_mut([
                    TraceColumn::FuelCellPowerW as usize,
                    TraceColumn::SupercapEnergyJ as usize,
                    TraceColumn::HydrogenCumulativeG as usize,
                ])
                .expect("distinct trace columns");
            FlowTrace {
                fuel_cell_w: &mut fc_w[..steps],
                supercap_j: &mut sc_j[..=steps],
                hydrogen_j: &mut h2_j[..=steps],
            }
        });
        match (self.pt.configuration, self.pt.energy_manager) {
            (Configuration::FuelCellActive, _) => {
                powertrain::fuel_cell_active(e_m, dt, eta_d, &self.fc, ft)
            }
            (Configuration::ParallelHybrid, EnergyManager::Optimal { start_cost_j }) => {
                powertrain::hybrid_optimal(
                    e_m,
                    dt,
                    eta_d,
                    eta_sc,
                    &self.fc,
                    start_cost_j,
                    scratch,
                    ft,
                )
                .0
            }
            (Configuration::ParallelHybrid, EnergyManager::ConstantPower) => {
                powertrain::hybrid_constant_power(e_m, dt, eta_d, eta_sc, &self.fc, ft)
            }
            (Configuration::ParallelHybrid, EnergyManager::OnOff { band_j }) => {
                powertrain::hybrid_on_off(e_m, dt, eta_d, eta_sc, &self.fc, band_j, ft)
            }
            // A battery design's flows are the pack's, taken step by step in the drive.
            (Configuration::BatteryElectric, _) => Flows {
                battery: true,
                ..Flows::default()
            },
        }
    }

    /// The report phase: the powertrain's violations, the closed ledger, the finished
    /// trace, scores, sizing and the driver's section table.
    fn report(
        &self,
        strategy: &Strategy,
        driven: Driven,
        flows: &Flows,
        mut violations: Vec<Violation>,
        mut trace: Option<Trace>,
    ) -> LapResult {
        let c = &self.c;
        let ds = self.track.step_m;
        let Driven {
            steps,
            completed,
            t,
            v,
            vmax,
            mut led,
            traction,
            v_start,
            battery,
            held,
        } = driven;
        if let Some(b) = self.battery.as_ref() {
            let ev = &self.event_limits;
            if let Some(limit_v) = ev.0 {
                if b.max_voltage_v() > limit_v {
                    violations.push(Violation::BatteryMaxVoltage {
                        pack_v: b.max_voltage_v(),
                        limit_v,
                    });
                }
            }
            if let Some(limit_wh) = ev.1 {
                if b.energy_wh() > limit_wh {
                    violations.push(Violation::BatteryEnergy {
                        pack_wh: b.energy_wh(),
                        limit_wh,
                    });
                }
            }
        }
        if !flows.battery && flows.fuel_cell_peak_w > self.fc.rated_power_w() * (1.0 + 1e-9) {
            violations.push(Violation::FuelCellPower {
                required_w: flows.fuel_cell_peak_w,
                rated_w: self.fc.rated_power_w(),
            });
        }
        if self.pt.configuration == Configuration::ParallelHybrid && flows.supercap_stored_j < -1e-6
        {
            violations.push(Violation::SupercapEndCharge {
                end_j: flows.supercap_stored_j,
            });
        }
        led.close(flows);

        if let Some(tc) = trace.as_mut() {
            // The node after the last step: position, time, speed; hydrogen in grams.
            let n = self.track.steps();
            tc.set(TraceColumn::PositionM, steps, steps as f64 * ds);
            tc.set(TraceColumn::TimeS, steps, t);
            tc.set(TraceColumn::SpeedKmh, steps, mps_to_kmh(v));
            tc.set(
                TraceColumn::ElevationM,
                steps,
                self.track.elevation_m[steps.min(n)],
            );
            for val in tc.get_mut(TraceColumn::HydrogenCumulativeG).iter_mut() {
                *val = self.h2.mass_kg(*val) * 1000.0;
            }
            if battery.is_none() {
                tc.drop_battery_columns();
            }
            if !completed {
                tc.columns.iter_mut().for_each(|c| c.truncate(steps + 1));
            }
        }

        let distance_m = steps as f64 * ds;
        let scores = self.h2.scores(distance_m, flows.hydrogen_j);
        let (scored_by, scored_energy_j, score, score_unit) = if flows.battery {
            let e = flows.joulemeter_j;
            let km_per_kwh = if e > 0.0 {
                distance_m / 1000.0 / (e / 3.6e6)
            } else {
                0.0
            };
            ("joulemeter", e, km_per_kwh, "km/kWh")
        } else {
            ("hydrogen", flows.hydrogen_j, scores.km_per_m3, "km/m³")
        };
        let sizing = powertrain::size_supercap(
            flows.supercap_max_j,
            flows.supercap_min_j,
            self.pt.supercap_usable_fraction,
            self.pt.supercap_max_voltage_v,
        );
        let sections = self.section_reports(strategy, trace.as_ref());
        LapResult {
            lap_length_m: self.track.length_m,
            lap_start_kmh: mps_to_kmh(v_start),
            lap_end_kmh: mps_to_kmh(v),
            scored_by,
            scored_energy_j,
            score,
            score_unit,
            battery: battery.map(|(_, r)| r),
            distance_m,
            completed,
            lap_time_s: t,
            lap_time_limit_s: c.t_max,
            feasible: violations.is_empty(),
            violations,
            current_held: held,
            hydrogen_kg: scores.hydrogen_kg,
            hydrogen_m3: scores.hydrogen_m3,
            hydrogen_per_run_kg: scores.hydrogen_kg * c.laps as f64,
            km_per_m3: scores.km_per_m3,
            km_per_kwh: if flows.battery {
                score
            } else {
                scores.km_per_kwh
            },
            gasoline_km_per_l: scores.gasoline_km_per_l,
            power_cycles: flows.power_cycles,
            energy_manager: (self.pt.configuration == Configuration::ParallelHybrid)
                .then(|| self.pt.energy_manager.label()),
            fuel_cell_power_w: flows.fuel_cell_power_w,
            fuel_cell_peak_w: flows.fuel_cell_peak_w,
            max_speed_kmh: mps_to_kmh(vmax),
            mean_speed_kmh: if t > 0.0 {
                mps_to_kmh(distance_m / t)
            } else {
                0.0
            },
            energy_j: led,
            supercap: sizing,
            traction,
            sections,
            trace,
        }
    }

    fn section_reports(&self, s: &Strategy, trace: Option<&Trace>) -> Vec<SectionReport> {
        let speed = trace.and_then(|t| t.column("speed_kmh"));
        let time = trace.and_then(|t| t.column("time_s"));
        let at =
            |col: Option<&[f64]>, x: f64| col.and_then(|c| c.get(self.track.node_at(x)).copied());
        s.sections
            .iter()
            .enumerate()
            .map(|(k, sec)| {
                let start = sec.start_m();
                let end = s.end_m(k, self.track.length_m, &self.stops_m);
                let (kind, current_a, current_end_a) = match *sec {
                    Section::Motor {
                        current_a,
                        current_end_a,
                        ..
                    } => ("motor", current_a, current_end_a.unwrap_or(current_a)),
                    Section::Brake { .. } => ("brake", 0.0, 0.0),
                };
                SectionReport {
                    index: k + 1,
                    kind,
                    start_m: start,
                    end_m: end,
                    current_a,
                    current_end_a,
                    speed_start_kmh: at(speed, start),
                    speed_end_kmh: at(speed, end),
                    time_start_s: at(time, start),
                }
            })
            .collect()
    }
}

/// Add one step to the wheel-side and motor items of the ledger.
#[inline]
fn account(
    led: &mut EnergyLedger,
    st: &Step,
    vv: f64,
    m: &crate::motor::Motor,
    c: &super::Consts,
    ds: f64,
) {
    let r = &st.resist;
    let (i_m, dt) = (st.current_a, st.dt_s);
    let [w0, w1] = st.motor_speed_rad_s;
    if st.engaged || st.regen_n > 0.0 {
        led.motor_input += st.motor_energy_j;
        led.motor_copper_loss += m.r * i_m * i_m * dt;
        led.motor_damping_loss += m.b * 0.5 * (w0 * w0 + w1 * w1) * dt;
        led.motor_commutation_loss += m.c_l * i_m * i_m * 0.5 * (w0 + w1) * dt;
    }
    if st.engaged {
        led.transmission_loss += st.tractive_n * ds * (1.0 / c.eta_t - 1.0);
        led.rotor_freewheel += 0.5 * (c.m_drive - c.m_coast) * (st.vv_next - vv);
    }
    if st.regen_n > 0.0 {
        led.regen_at_wheel += st.regen_n * ds;
        led.transmission_loss += st.regen_n * ds * (1.0 - c.eta_t);
    }
    led.aero += r.aero_n * ds;
    led.rolling += r.rolling_n * ds;
    led.cornering += r.cornering_n * ds;
    led.compensation += st.compensation_n * ds;
    led.grade += r.grade_n * ds;
    led.mechanical_braking += st.brake_n * ds;
}

/// A stretch of current held at the motor's limit from its span (the most asked for, the
/// least delivered), to the end of its last step.
fn held_of(s: Span, ds: f64) -> CurrentHeld {
    CurrentHeld {
        from_m: s.from,
        to_m: s.to + ds,
        requested_a: s.a,
        delivered_a: s.b,
    }
}
