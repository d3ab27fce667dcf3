//! The lap simulation (docs/model.md#the-1-m-scheme): the 1 m scheme, every quantity held
//! over a step, `v²_{i+1} = v²_i + 2 a Δx`, `Δt = (v_{i+1} − v_i)/a` (or `Δx/v` when
//! a ≈ 0), motor energy by the trapezoid (3.4). It reports every constraint the strategy
//! breaks, with where, an energy ledger that closes, the supercapacitor sizing and the
//! traction check, and optionally a per-node trace.
//!
//! A [`Simulator`] is built once per (design, track) — it pre-maps the cornering model
//! and the fuel-cell curve and precomputes the track's per-step constants — and then
//! simulates any number of strategies with no allocation per step.
//!
//! The parts, one file each:
//! - `step`: the one-step physics, shared by the lap loop and the DP bound;
//! - `fastest`: the least lap time any valid lap can take;
//! - `controls`: the strategy laid onto the steps;
//! - `lap`: the lap in phases (lay out, drive the steps, powertrain, ledger, report);
//! - `violation`: the constraints a lap can break;
//! - `ledger`: the energy ledger and its residual;
//! - `trace`: the per-node trace and its typed columns.

mod attempt;
mod controls;
mod fastest;
mod flying;
mod lap;
mod ledger;
mod result;
mod step;
mod trace;
mod violation;

pub use attempt::{AttemptLap, AttemptResult};
pub use controls::StepControl;
pub use fastest::{FastestLap, Stall};
pub use flying::FLYING_ITERATIONS;
pub use lap::StepRecord;
pub use ledger::EnergyLedger;
pub use result::{BatteryReport, CurrentHeld, LapResult, LapStart, SectionReport, TractionReport};
pub use step::{MotorSteps, Resistances, Step, StepEnd};
pub use trace::{Trace, TraceColumn, TRACE_COLUMNS};
pub use violation::Violation;

use crate::cornering::{BicycleParams, CorneringMap};
use crate::design::{Design, Road};
use crate::error::{Error, StrategyError};
use crate::fuel_cell::FuelCell;
use crate::hydrogen::HydrogenSettings;
use crate::motor::Motor;
use crate::powertrain::PowertrainSpec;
use crate::strategy::Strategy;
use crate::track::Track;

/// Vehicle constants derived once.
#[derive(Debug, Clone)]
pub(crate) struct Consts {
    mass: f64,
    weight: f64,
    m_coast: f64,
    m_drive: f64,
    inv_m_coast: f64,
    inv_m_drive: f64,
    /// N_t / r, rad per metre: motor speed per unit road speed.
    n_over_r: f64,
    /// Compensation drag per (tractive force)², 1/N: `2 (t_r / 4b)² / C_α` (4.13).
    comp_per_fx2: f64,
    /// b / L and h / L for the rear axle load.
    b_over_l: f64,
    h_over_l: f64,
    rho_cda_half: f64,
    fr: f64,
    n_t: f64,
    eta_t: f64,
    r_w: f64,
    u_bus: f64,
    nw: u32,
    /// Rear wheels (1: a three-wheeler's centred rear wheel).
    rear_wheels: u32,
    mu_dry: f64,
    mu_wet: f64,
    mu_road: f64,
    one_wheel: bool,
    v_max: f64,
    /// The lap-time limit the lap is judged at, s: `t_limit`, or the target
    /// (`t_limit − t_margin`) while [`Simulator::judge_at_target`] is on.
    t_max: f64,
    /// The rules' lap-time limit, s.
    t_limit: f64,
    /// The margin the optimiser and the bound keep below it, s.
    t_margin: f64,
    /// Whether the lap is judged at the target rather than the limit.
    at_target: bool,
    laps: u32,
    /// The attempt's time limit, s.
    t_attempt: f64,
    regen: bool,
    /// Flying laps: the lap line is not a stop.
    flying: bool,
}

/// A simulator for one design on one track.
#[derive(Debug, Clone)]
pub struct Simulator {
    track: Track,
    c: Consts,
    motor: Motor,
    fc: FuelCell,
    cmap: CorneringMap,
    pt: PowertrainSpec,
    h2: HydrogenSettings,
    stops_m: Vec<f64>,
    sin_t: Vec<f64>,
    cos_t: Vec<f64>,
    /// The wind's component along each step, m/s (positive: a tail wind); empty in calm
    /// air, so a calm lap is today's lap bit for bit.
    wind_along: Vec<f64>,
    ctl: Vec<StepControl>,
    e_m: Vec<f64>,
    dt: Vec<f64>,
    /// The optimal energy manager's buffers.
    manager_scratch: crate::powertrain::optimal::Scratch,
    /// Transmission inertia seen from the motor, kg·m² (kept for [`Simulator::set_powertrain`]).
    j_transmission: f64,
    /// The battery pack of a battery-electric design.
    battery: Option<crate::powertrain::battery::BatterySpec>,
    /// The class's battery limits: largest pack voltage (V) and energy (Wh), if set.
    event_limits: (Option<f64>, Option<f64>),
}

impl Simulator {
    /// Swap the motor and/or the overall gear ratio N_t — the optimiser's powertrain
    /// genes — without rebuilding the cornering map or the track arrays. The
    /// transmission efficiency stays the design's. `None` keeps the current one.
    pub fn set_powertrain(
        &mut self,
        motor: Option<&crate::motor::MotorSpec>,
        ratio: Option<f64>,
    ) -> Result<(), Error> {
        if let Some(spec) = motor {
            self.motor = Motor::new(spec.clone())?;
        }
        if let Some(n_t) = ratio {
            if !(n_t.is_finite() && (0.2..=200.0).contains(&n_t)) {
                return Err(crate::error::DesignError::OutOfRange {
                    field: "transmission (overall ratio)".into(),
                    value: n_t,
                    valid: "[0.2, 200]".into(),
                }
                .into());
            }
            self.c.n_t = n_t;
        }
        let c = &mut self.c;
        c.m_drive = c.m_coast
            + (self.motor.inertia_kgm2 + self.j_transmission) * c.n_t * c.n_t / (c.r_w * c.r_w);
        c.inv_m_drive = 1.0 / c.m_drive;
        c.n_over_r = c.n_t / c.r_w;
        Ok(())
    }

    /// Speed-independent resistance at node `i` (rolling + grade), N.
    pub(crate) fn static_resistance_n(&self, i: usize) -> f64 {
        self.c.fr * self.c.weight * self.cos_t[i] + self.c.weight * self.sin_t[i]
    }

    /// The most braking force the tyres give at node `i`, N: every wheel brakes, so
    /// `μ·W·cos θ` at the road's friction (docs/model.md#braking-grip).
    pub(crate) fn braking_grip_n(&self, i: usize) -> f64 {
        self.c.mu_road * self.c.weight * self.cos_t[i]
    }

    /// The most motoring current the motor takes at road speed `v` (m/s), A: its peak
    /// current, or less where the bus voltage limits it; a step asking for more is held
    /// to it (reported, not a violation).
    pub fn current_limit_at_a(&self, v: f64) -> f64 {
        self.motor
            .current_limit_a(self.c.n_over_r * v, self.c.u_bus)
    }

    /// Aero drag at speed `v` in still air, N.
    pub(crate) fn aero_n(&self, v: f64) -> f64 {
        self.c.rho_cda_half * v * v
    }

    /// Aero drag on step `i` at road speed `v` in the day's wind, N:
    /// `½ρC_DA·(v − w)|v − w|` with `w` the wind along the step (negative, a push, when a
    /// tail wind outruns the car); [`Self::aero_n`] in calm air.
    #[inline]
    pub(crate) fn aero_at_n(&self, i: usize, v: f64) -> f64 {
        match self.wind_along.get(i) {
            Some(&w) => {
                let u = v - w;
                self.c.rho_cda_half * u * u.abs()
            }
            None => self.aero_n(v),
        }
    }

    /// The wind's component along step `i`, m/s (positive: a tail wind; 0 in calm air).
    pub fn wind_along_mps(&self, i: usize) -> f64 {
        self.wind_along.get(i).copied().unwrap_or(0.0)
    }

    /// Whether the day has wind (the lap then takes it step by step).
    pub fn windy(&self) -> bool {
        !self.wind_along.is_empty()
    }

    /// Effective mass while coasting (M + J_w/r²), kg.
    pub(crate) fn coast_mass_kg(&self) -> f64 {
        self.c.m_coast
    }

    /// Speed limit, m/s.
    pub(crate) fn speed_limit_mps(&self) -> f64 {
        self.c.v_max
    }

    /// Effective mass while the motor drives (M + J_w/r² + the motor side's inertia through
    /// the gear), kg.
    pub(crate) fn drive_mass_kg(&self) -> f64 {
        self.c.m_drive
    }

    /// Motor speed per unit road speed, N_t / r, rad per metre.
    pub(crate) fn motor_rad_per_m(&self) -> f64 {
        self.c.n_over_r
    }

    /// The powertrain settings.
    pub fn powertrain(&self) -> &PowertrainSpec {
        &self.pt
    }

    /// How the optimal energy manager settled this simulator's laps so far: (laps whose
    /// schedule the certificate before the search proved, laps that searched the price).
    pub fn manager_laps(&self) -> (u64, u64) {
        let s = &self.manager_scratch;
        (s.laps_followed, s.laps_searched)
    }

    /// Let the optimal energy manager skip its sort and search where following the demand
    /// is proven optimal (the default), or make it always search (`false`: for the tests
    /// and the benchmark that compare the two).
    pub fn set_manager_certificate(&mut self, on: bool) {
        self.manager_scratch.always_search = !on;
    }

    /// The hydrogen constants.
    pub fn hydrogen_settings(&self) -> &HydrogenSettings {
        &self.h2
    }

    /// The transmission's efficiency.
    pub fn transmission_efficiency(&self) -> f64 {
        self.c.eta_t
    }

    /// The overall gear ratio in use.
    pub fn gear_ratio(&self) -> f64 {
        self.c.n_t
    }

    /// The rules' lap-time limit, s.
    pub fn lap_time_limit_s(&self) -> f64 {
        self.c.t_limit
    }

    /// The margin the optimiser and the bound keep below the lap-time limit, s (the
    /// design's `event.lap_time_margin_s`).
    pub fn lap_time_margin_s(&self) -> f64 {
        self.c.t_margin
    }

    /// The lap time the optimiser and the DP bound aim at: the limit less the margin, s
    /// (docs/model.md, "Lap-time margin"). A lap is still judged at the limit itself.
    pub fn target_time_s(&self) -> f64 {
        self.c.t_limit - self.c.t_margin
    }

    /// Change the lap-time limit (for the time-limit study), s; the margin stays.
    pub fn set_lap_time_limit_s(&mut self, limit_s: f64) {
        self.c.t_limit = limit_s;
        self.judge_at_target(self.c.at_target);
    }

    /// Judge the lap-time rule at the [target](Simulator::target_time_s) (`true`) or at
    /// the limit (`false`, as built). The GA's evaluator judges its laps at the target,
    /// so its feasibility, its penalties and its polish all aim there, and reports its
    /// best judged at the limit; a lap then carries the time it was judged at in
    /// [`LapResult::lap_time_limit_s`].
    pub fn judge_at_target(&mut self, on: bool) {
        self.c.at_target = on;
        self.c.t_max = if on {
            self.target_time_s()
        } else {
            self.c.t_limit
        };
    }

    /// Build a simulator: validates the design, pre-maps the cornering model.
    pub fn new(design: &Design, track: &Track) -> Result<Simulator, Error> {
        design.validate()?;
        let v = &design.vehicle;
        let t = &design.tyres;
        let env = &design.environment;
        let motor = Motor::new(design.motor_spec()?)?;
        let fc = FuelCell::new(design.fuel_cell_spec()?)?;
        let (n_t, eta_t) = design.transmission.ratio_and_efficiency()?;
        let mass = v.mass_kg();
        let r_w = t.radius_m;
        let m_coast = mass + v.wheel_inertia_kgm2 / (r_w * r_w);
        let m_drive = m_coast
            + (motor.inertia_kgm2 + design.transmission.inertia_kgm2) * n_t * n_t / (r_w * r_w);
        let b_front = v.cg_to_front_axle_m();
        let params = BicycleParams {
            mass_kg: mass,
            cg_to_front_m: b_front,
            cg_to_rear_m: v.cg_to_rear_axle_m,
            cornering_stiffness_n_per_rad: t.cornering_stiffness_n_per_rad,
            rear_tyres: v.rear_wheels,
        };
        let mut stops_m: Vec<f64> = design
            .event
            .stops_m
            .iter()
            .copied()
            .filter(|&s| s > 0.0 && s < track.length_m)
            .collect();
        stops_m.insert(0, 0.0);
        stops_m.sort_by(f64::total_cmp);
        stops_m.dedup();
        let c = Consts {
            mass,
            weight: mass * env.gravity_m_s2,
            m_coast,
            m_drive,
            inv_m_coast: 1.0 / m_coast,
            inv_m_drive: 1.0 / m_drive,
            n_over_r: n_t / r_w,
            // One rear wheel sits on the centreline: its drive has no yaw moment to balance.
            comp_per_fx2: if v.rear_wheels == 1 {
                0.0
            } else {
                let k = v.rear_track_m / (4.0 * b_front);
                2.0 * k * k / t.cornering_stiffness_n_per_rad
            },
            b_over_l: b_front / v.wheelbase_m,
            h_over_l: v.cg_height_m / v.wheelbase_m,
            rho_cda_half: 0.5 * env.air_density_kg_m3 * v.drag_coefficient * v.frontal_area_m2,
            fr: t.rolling_resistance,
            n_t,
            eta_t,
            r_w,
            // A battery car's bus is its pack's terminal (or its DC-DC's output): the highest
            // it can be is what the motor's limits are set against before a lap, and what
            // the DP bound takes (the lap follows the terminal's sag step by step).
            u_bus: match (&design.battery, design.powertrain.configuration) {
                (Some(b), crate::powertrain::Configuration::BatteryElectric) => {
                    b.bus_voltage_ceiling_v()
                }
                _ => design.powertrain.bus_voltage_v,
            },
            nw: v.driven_wheels,
            mu_dry: t.friction_dry,
            mu_wet: t.friction_wet,
            mu_road: match env.road {
                Road::Dry => t.friction_dry,
                Road::Wet => t.friction_wet,
            },
            one_wheel: v.driven_wheels == 1 && v.rear_wheels == 2,
            rear_wheels: v.rear_wheels,
            v_max: design.event.speed_limit_kmh / 3.6,
            t_max: design.event.lap_time_limit_s,
            t_limit: design.event.lap_time_limit_s,
            t_margin: design.event.lap_time_margin_s,
            at_target: false,
            laps: design.event.laps,
            t_attempt: design.event.attempt_limit_s(),
            regen: design.powertrain.regeneration,
            flying: design.event.flying_laps,
        };
        let n = track.steps();
        let wind_along = wind_along_track(&env.wind, track)?;
        Ok(Simulator {
            wind_along,
            sin_t: track
                .grade_rad
                .iter()
                .map(|g| crate::math::sin(*g))
                .collect(),
            cos_t: track
                .grade_rad
                .iter()
                .map(|g| crate::math::cos(*g))
                .collect(),
            track: track.clone(),
            c,
            motor,
            fc,
            cmap: CorneringMap::new(params),
            pt: design.powertrain.clone(),
            h2: env.hydrogen,
            stops_m,
            ctl: vec![StepControl::Coast; n],
            e_m: vec![0.0; n],
            dt: vec![0.0; n],
            manager_scratch: Default::default(),
            j_transmission: design.transmission.inertia_kgm2,
            battery: (design.powertrain.configuration
                == crate::powertrain::Configuration::BatteryElectric)
                .then(|| design.battery.clone())
                .flatten(),
            event_limits: (
                design.event.battery_max_voltage_v,
                design.event.battery_max_energy_wh,
            ),
        })
    }

    /// The track.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The motor model.
    pub fn motor(&self) -> &Motor {
        &self.motor
    }

    /// The fuel cell model.
    pub fn fuel_cell(&self) -> &FuelCell {
        &self.fc
    }

    /// The score of `energy_j` of scored energy over `distance_m` in this car's unit:
    /// km/m³ of hydrogen, or km/kWh at a battery car's joulemeter; and the unit.
    pub fn score(&self, distance_m: f64, energy_j: f64) -> (f64, &'static str) {
        if self.battery.is_some() {
            let km_per_kwh = if energy_j > 0.0 {
                distance_m / 1000.0 / (energy_j / 3.6e6)
            } else {
                0.0
            };
            (km_per_kwh, "km/kWh")
        } else {
            (self.h2.scores(distance_m, energy_j).km_per_m3, "km/m³")
        }
    }

    /// Whether the laps are flying (the lap line is not a stop).
    pub fn flying_laps(&self) -> bool {
        self.c.flying
    }

    /// Whether the car is scored at a battery's joulemeter (km/kWh) rather than on its
    /// hydrogen (km/m³).
    pub fn scored_at_joulemeter(&self) -> bool {
        self.battery.is_some()
    }

    /// The battery pack, for a battery-electric design.
    pub fn battery(&self) -> Option<&crate::powertrain::battery::BatterySpec> {
        self.battery.as_ref()
    }

    /// The bus voltage the motor's limits are set against before a lap, V (a battery
    /// car's highest: its DC-DC's output or its pack's open circuit at its starting charge).
    pub fn bus_voltage_v(&self) -> f64 {
        self.c.u_bus
    }

    /// The cornering map.
    pub fn cornering_map(&self) -> &CorneringMap {
        &self.cmap
    }

    /// Mandatory stops used (always including the lap line, 0), m.
    pub fn stops_m(&self) -> &[f64] {
        &self.stops_m
    }

    /// The mid-lap stops (all but the lap line) as node indices, in order.
    pub(crate) fn mid_lap_stop_nodes(&self) -> Vec<usize> {
        self.stops_m
            .iter()
            .skip(1)
            .map(|s| self.track.node_at(*s))
            .collect()
    }

    /// Check a strategy's shape against this track (values, order, overlap).
    pub fn check_strategy(&self, s: &Strategy) -> Result<(), StrategyError> {
        s.validate(self.track.length_m, &self.stops_m, self.motor.i_peak)
    }
}

/// The wind's component along each step of `track`, m/s (positive: a tail wind), from the
/// step's heading on the map; empty in calm air. A track whose plan is a shape only (not
/// oriented on the ground) cannot take a wind from a compass direction: refused, never
/// ignored.
fn wind_along_track(wind: &crate::design::Wind, track: &Track) -> Result<Vec<f64>, Error> {
    if wind.is_calm() {
        return Ok(Vec::new());
    }
    if !track.plan_oriented {
        return Err(crate::error::DesignError::Invalid {
            field: "environment.wind".into(),
            message: format!(
                "the track “{}” gives only its shape (a segment table or a file of curvatures), not which way it points on the ground, so a wind from a compass direction cannot be applied to it: set the wind speed to 0, or use a track file with map coordinates (latitude and longitude, UTM, or east and north)",
                track.name
            ),
        }
        .into());
    }
    let n = track.steps();
    let mut out = Vec::with_capacity(n);
    let mut last = 0.0;
    for i in 0..n {
        let de = track.east_m[i + 1] - track.east_m[i];
        let dn = track.north_m[i + 1] - track.north_m[i];
        let len = (de * de + dn * dn).sqrt();
        // Two nodes at one place (never on a resampled lap): keep the last heading's wind.
        if len > 1e-9 {
            last = wind.along_mps(de / len, dn / len);
        }
        out.push(last);
    }
    Ok(out)
}
