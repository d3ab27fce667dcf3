//! The lap simulation (MODEL.md §3–§10): the seed's 1 m scheme, every quantity held over a
//! step, `v_{i+1} = √(v_i² + 2 a Δx)`, `Δt = (v_{i+1} − v_i)/a` (or `Δx/v` when a ≈ 0),
//! motor energy by the trapezoid (3.4). It reports every constraint the strategy breaks,
//! with where, an energy ledger that closes, the supercapacitor sizing and the traction
//! check, and optionally a per-node trace.
//!
//! A [`Simulator`] is built once per (design, track) — it pre-maps the cornering model
//! and the fuel-cell curve and precomputes the track's per-step constants — and then
//! simulates any number of strategies with no allocation per step.

use crate::cornering::{BicycleParams, CorneringMap};
use crate::design::{Design, Road};
use crate::error::{Error, StrategyError};
use crate::fuel_cell::FuelCell;
use crate::hydrogen::HydrogenSettings;
use crate::motor::Motor;
use crate::powertrain::{
    self, Configuration, EnergyManager, FlowTrace, Flows, PowertrainSpec, SupercapSizing,
};
use crate::strategy::{next_stop, Section, Strategy};
use crate::track::Track;
use crate::traction::available_traction_n;
use crate::units::{mps_to_kmh, rad_s_to_rpm};
use serde::{Deserialize, Serialize};
use std::fmt;

/// A constraint the strategy breaks, with where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Violation {
    /// The lap takes longer than the limit.
    LapTime {
        /// Lap time, s.
        time_s: f64,
        /// Limit, s.
        limit_s: f64,
    },
    /// Faster than the speed limit.
    SpeedLimit {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Highest speed there, km/h.
        max_kmh: f64,
        /// The limit, km/h.
        limit_kmh: f64,
    },
    /// More tractive force than the driven wheel(s) can transmit.
    Traction {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Largest tractive force there, N.
        tractive_n: f64,
        /// Traction available at that point, N.
        available_n: f64,
    },
    /// The section asks for more current than the motor's current or voltage limit allows
    /// (the controller delivers the limit instead).
    CurrentLimit {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Current asked for, A.
        requested_a: f64,
        /// Smallest current available there, A.
        available_a: f64,
    },
    /// The car comes to rest before the end of the lap (not at a stop).
    Stall {
        /// Where it stops, m.
        at_m: f64,
    },
    /// The car is at rest and nothing drives it on.
    CannotStart {
        /// Where, m.
        at_m: f64,
    },
    /// The car passes a mandatory stop without stopping.
    MissedStop {
        /// The stop, m.
        at_m: f64,
        /// Speed there, km/h.
        speed_kmh: f64,
    },
    /// Two sections overlap (the earlier one is used where they do).
    Overlap {
        /// 1-based number of the earlier section.
        first: usize,
        /// 1-based number of the later one.
        second: usize,
        /// Where the later one starts, m.
        at_m: f64,
    },
    /// The fuel cell would have to deliver more than its rated power.
    FuelCellPower {
        /// Power needed, W.
        required_w: f64,
        /// Rated power, W.
        rated_w: f64,
    },
    /// The supercapacitor ends the lap below its starting charge (competition rule).
    SupercapEndCharge {
        /// End charge relative to the start, J.
        end_j: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::LapTime { time_s, limit_s } => write!(f, "lap time {time_s:.1} s is over the limit {limit_s:.1} s"),
            Violation::SpeedLimit { from_m, to_m, max_kmh, limit_kmh } => write!(f, "{from_m:.0}–{to_m:.0} m: {max_kmh:.1} km/h over the {limit_kmh:.1} km/h limit"),
            Violation::Traction { from_m, to_m, tractive_n, available_n } => write!(f, "{from_m:.0}–{to_m:.0} m: tractive force {tractive_n:.0} N over the {available_n:.0} N traction available"),
            Violation::CurrentLimit { from_m, to_m, requested_a, available_a } => write!(f, "{from_m:.0}–{to_m:.0} m: {requested_a:.1} A asked for, only {available_a:.1} A available (current/voltage limit)"),
            Violation::Stall { at_m } => write!(f, "the car stalls at {at_m:.1} m"),
            Violation::CannotStart { at_m } => write!(f, "the car is at rest at {at_m:.1} m with no motoring section to start it"),
            Violation::MissedStop { at_m, speed_kmh } => write!(f, "the stop at {at_m:.1} m is passed at {speed_kmh:.1} km/h (needs a braking section ending there)"),
            Violation::Overlap { first, second, at_m } => write!(f, "sections {first} and {second} overlap at {at_m:.1} m"),
            Violation::FuelCellPower { required_w, rated_w } => write!(f, "the fuel cell must deliver {required_w:.0} W, over its rated {rated_w:.0} W"),
            Violation::SupercapEndCharge { end_j } => write!(f, "the supercapacitor ends the lap {:.1} J below its starting charge", -end_j),
        }
    }
}

/// The energy ledger of one lap, J. From hydrogen down to the road, each item from its
/// own physics; `residual` is what the items leave unexplained (discretisation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EnergyLedger {
    /// Hydrogen chemical energy (LHV).
    pub hydrogen: f64,
    /// Fuel-cell loss.
    pub fuel_cell_loss: f64,
    /// DC-DC converter losses.
    pub dcdc_loss: f64,
    /// Supercapacitor charge loss.
    pub supercap_loss: f64,
    /// Supercapacitor charge gained over the lap (end − start).
    pub supercap_stored: f64,
    /// Regenerated energy with nowhere to go (fuel cell active).
    pub regen_dumped: f64,
    /// Motor electrical input (net of regeneration).
    pub motor_input: f64,
    /// Motor loss: copper + damping + commutation.
    pub motor_loss: f64,
    /// Copper loss R I².
    pub motor_copper_loss: f64,
    /// Viscous damping loss B ω².
    pub motor_damping_loss: f64,
    /// Commutation-overlap loss (3/π) p ω L I².
    pub motor_commutation_loss: f64,
    /// Transmission loss.
    pub transmission_loss: f64,
    /// Aerodynamic drag.
    pub aero: f64,
    /// Rolling resistance.
    pub rolling: f64,
    /// Cornering tyre drag.
    pub cornering: f64,
    /// One-driven-wheel compensation drag (4.13).
    pub compensation: f64,
    /// Net work against gravity (≈ 0 on a closed lap).
    pub grade: f64,
    /// Mechanical braking.
    pub mechanical_braking: f64,
    /// Energy taken from the car's motion by regenerative braking (for information: it
    /// passes through the transmission and motor into the electrical side, so it is not
    /// a separate term of the sum).
    pub regen_at_wheel: f64,
    /// Kinetic energy of the motor and gearbox rotors left spinning when the freehub
    /// disengages (net over the lap).
    pub rotor_freewheel: f64,
    /// Change of the car's kinetic energy (translation + wheels), end − start.
    pub kinetic_change: f64,
    /// Hydrogen minus the sum of all items.
    pub residual: f64,
    /// |residual| as a percentage of motor input.
    pub residual_pct_of_motor_input: f64,
}

/// The traction check (MODEL.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TractionReport {
    /// Largest tractive force in the lap, N.
    pub peak_tractive_n: f64,
    /// Where, m.
    pub peak_at_m: f64,
    /// Traction available there, dry, N.
    pub available_dry_n: f64,
    /// Traction available there, wet, N.
    pub available_wet_n: f64,
    /// Smallest ratio available (on the design's road) / tractive force while motoring.
    pub min_margin: f64,
}

/// What a driver needs to execute a section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectionReport {
    /// 1-based section number.
    pub index: usize,
    /// `motor` or `brake`.
    pub kind: &'static str,
    /// Start, m.
    pub start_m: f64,
    /// End, m.
    pub end_m: f64,
    /// Current asked for at the start, A (0 for braking).
    pub current_a: f64,
    /// Current asked for at the end, A (equal to `current_a` unless the section ramps).
    pub current_end_a: f64,
    /// Speed at the start, km/h (when simulated with a trace).
    pub speed_start_kmh: Option<f64>,
    /// Speed at the end, km/h (when simulated with a trace).
    pub speed_end_kmh: Option<f64>,
    /// Time at the start, s (when simulated with a trace).
    pub time_start_s: Option<f64>,
}

/// The result of one lap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapResult {
    /// Lap length, m.
    pub lap_length_m: f64,
    /// Distance covered (less than the lap if the car stalled), m.
    pub distance_m: f64,
    /// Whether the car reached the end of the lap.
    pub completed: bool,
    /// Lap time, s.
    pub lap_time_s: f64,
    /// The lap-time limit, s.
    pub lap_time_limit_s: f64,
    /// No violations.
    pub feasible: bool,
    /// Every constraint broken, with where.
    pub violations: Vec<Violation>,
    /// Hydrogen per lap, kg.
    pub hydrogen_kg: f64,
    /// Hydrogen per lap at the reference state, m³.
    pub hydrogen_m3: f64,
    /// Hydrogen per run (laps × per lap), kg.
    pub hydrogen_per_run_kg: f64,
    /// The score, km/m³.
    pub km_per_m3: f64,
    /// km per kWh of hydrogen.
    pub km_per_kwh: f64,
    /// Gasoline-equivalent km/L.
    pub gasoline_km_per_l: f64,
    /// Fuel-cell power cycles per lap.
    pub power_cycles: u32,
    /// Constant fuel-cell power (hybrid, constant-power manager), W.
    pub fuel_cell_power_w: f64,
    /// Highest fuel-cell power, W.
    pub fuel_cell_peak_w: f64,
    /// Highest speed, km/h.
    pub max_speed_kmh: f64,
    /// Mean speed, km/h.
    pub mean_speed_kmh: f64,
    /// Energy ledger, J.
    pub energy_j: EnergyLedger,
    /// Supercapacitor extremes and sizing.
    pub supercap: SupercapSizing,
    /// Traction check.
    pub traction: TractionReport,
    /// Per-section speeds and times, for the driver.
    pub sections: Vec<SectionReport>,
    /// Per-node trace, when asked for.
    #[serde(skip)]
    pub trace: Option<Trace>,
}

/// Per-node trace: one row per node, columns named with units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Column names (with units).
    pub names: Vec<&'static str>,
    /// Columns, each `steps + 1` long (or shorter if the car stalled).
    pub columns: Vec<Vec<f64>>,
}

/// Trace column names, in order.
pub const TRACE_COLUMNS: &[&str] = &[
    "position_m",
    "time_s",
    "speed_kmh",
    "accel_mps2",
    "grade_pct",
    "curvature_per_m",
    "elevation_m",
    "aero_n",
    "rolling_n",
    "grade_n",
    "cornering_n",
    "compensation_n",
    "brake_n",
    "tractive_n",
    "traction_available_dry_n",
    "traction_available_wet_n",
    "motor_current_a",
    "motor_voltage_v",
    "motor_torque_nm",
    "motor_speed_rpm",
    "motor_efficiency",
    "motor_power_w",
    "fuel_cell_power_w",
    "supercap_energy_j",
    "hydrogen_cumulative_g",
];

impl Trace {
    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| *n == name)
            .map(|i| self.columns[i].as_slice())
    }
    /// As CSV with a header row.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut s = self.names.join(",");
        s.push('\n');
        let rows = self.columns.first().map_or(0, Vec::len);
        for r in 0..rows {
            for (c, col) in self.columns.iter().enumerate() {
                if c > 0 {
                    s.push(',');
                }
                let _ = write!(s, "{:.6}", col[r]);
            }
            s.push('\n');
        }
        s
    }
}

/// Control in one step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Ctl {
    Coast,
    Motor(f64),
    /// Brake to rest at this node.
    Brake(usize),
}

/// Range accumulator for violations that extend over many steps.
#[derive(Debug, Clone, Copy, Default)]
struct Span {
    open: bool,
    from: f64,
    to: f64,
    a: f64,
    b: f64,
}

impl Span {
    /// Extend with a point; `a` keeps the max, `b` the min.
    #[inline]
    fn hit(&mut self, x: f64, a: f64, b: f64) {
        if !self.open {
            *self = Span {
                open: true,
                from: x,
                to: x,
                a,
                b,
            };
        } else {
            self.to = x;
            self.a = self.a.max(a);
            self.b = self.b.min(b);
        }
    }
    #[inline]
    fn close(&mut self) -> Option<Span> {
        if self.open {
            self.open = false;
            Some(*self)
        } else {
            None
        }
    }
}

/// Vehicle constants derived once.
#[derive(Debug, Clone)]
struct Consts {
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
    mu_dry: f64,
    mu_wet: f64,
    mu_road: f64,
    one_wheel: bool,
    v_max: f64,
    t_max: f64,
    laps: u32,
    regen: bool,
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
    ctl: Vec<Ctl>,
    e_m: Vec<f64>,
    dt: Vec<f64>,
    /// Transmission inertia seen from the motor, kg·m² (kept for [`Simulator::set_powertrain`]).
    j_transmission: f64,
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

    /// Resistances at node `i` and speed `v`: aero + rolling + grade + cornering, N.
    /// The same force model as the lap loop (for the DP bound).
    #[inline]
    pub(crate) fn resistance_n(&self, i: usize, v: f64) -> f64 {
        let c = &self.c;
        c.rho_cda_half * v * v
            + c.fr * c.weight * self.cos_t[i]
            + c.weight * self.sin_t[i]
            + self.cmap.drag_n(v, self.track.curvature_per_m[i])
    }

    /// One step's acceleration at node `i`, speed `v`, under a motor current (`None`:
    /// coast), with the lap loop's physics: returns (acceleration m/s², engaged,
    /// current used A), or `None` if the current is out of reach at this speed (over the
    /// current or voltage limit) or gives no positive torque.
    #[inline]
    pub(crate) fn step_accel(
        &self,
        i: usize,
        v: f64,
        current: Option<f64>,
    ) -> Option<(f64, bool, f64)> {
        self.step_accel_with(i, v, self.resistance_n(i, v), current)
    }

    /// [`Self::step_accel`] with the resistances already computed.
    #[inline]
    pub(crate) fn step_accel_with(
        &self,
        _i: usize,
        v: f64,
        res: f64,
        current: Option<f64>,
    ) -> Option<(f64, bool, f64)> {
        let c = &self.c;
        match current {
            None => Some((-res * c.inv_m_coast, false, 0.0)),
            Some(i_cmd) => {
                let w = c.n_over_r * v;
                let m = &self.motor;
                if i_cmd > m.i_peak || m.voltage_v(w, i_cmd) > c.u_bus {
                    return None;
                }
                let tq = m.torque_nm(w, i_cmd);
                if tq <= 0.0 {
                    return None;
                }
                let fx = tq * c.n_t * c.eta_t / c.r_w;
                let comp = if c.one_wheel {
                    c.comp_per_fx2 * fx * fx
                } else {
                    0.0
                };
                Some(((fx - res - comp) * c.inv_m_drive, true, i_cmd))
            }
        }
    }

    /// Speed-independent resistance at node `i` (rolling + grade), N.
    pub(crate) fn static_resistance_n(&self, i: usize) -> f64 {
        self.c.fr * self.c.weight * self.cos_t[i] + self.c.weight * self.sin_t[i]
    }

    /// Aero drag at speed `v`, N.
    pub(crate) fn aero_n(&self, v: f64) -> f64 {
        self.c.rho_cda_half * v * v
    }

    /// Motor DC input power at speed `v` and current `i`, W.
    #[inline]
    pub(crate) fn motor_power_w(&self, v: f64, i: f64) -> f64 {
        self.motor.voltage_v(self.c.n_over_r * v, i) * i
    }

    /// Effective mass while coasting (M + J_w/r²), kg.
    pub(crate) fn coast_mass_kg(&self) -> f64 {
        self.c.m_coast
    }

    /// Speed limit, m/s.
    pub(crate) fn speed_limit_mps(&self) -> f64 {
        self.c.v_max
    }

    /// The powertrain settings.
    pub fn powertrain(&self) -> &PowertrainSpec {
        &self.pt
    }

    /// The hydrogen constants.
    pub fn hydrogen_settings(&self) -> &HydrogenSettings {
        &self.h2
    }

    /// The overall gear ratio in use.
    pub fn gear_ratio(&self) -> f64 {
        self.c.n_t
    }

    /// The lap-time limit, s.
    pub fn lap_time_limit_s(&self) -> f64 {
        self.c.t_max
    }

    /// Change the lap-time limit (for the time-limit study), s.
    pub fn set_lap_time_limit_s(&mut self, limit_s: f64) {
        self.c.t_max = limit_s;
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
            comp_per_fx2: {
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
            u_bus: design.powertrain.bus_voltage_v,
            nw: v.driven_wheels,
            mu_dry: t.friction_dry,
            mu_wet: t.friction_wet,
            mu_road: match env.road {
                Road::Dry => t.friction_dry,
                Road::Wet => t.friction_wet,
            },
            one_wheel: v.driven_wheels == 1,
            v_max: design.event.speed_limit_kmh / 3.6,
            t_max: design.event.lap_time_limit_s,
            laps: design.event.laps,
            regen: design.powertrain.regeneration,
        };
        let n = track.steps();
        Ok(Simulator {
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
            ctl: vec![Ctl::Coast; n],
            e_m: vec![0.0; n],
            dt: vec![0.0; n],
            j_transmission: design.transmission.inertia_kgm2,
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

    /// The cornering map.
    pub fn cornering_map(&self) -> &CorneringMap {
        &self.cmap
    }

    /// Mandatory stops used (always including the lap line, 0), m.
    pub fn stops_m(&self) -> &[f64] {
        &self.stops_m
    }

    /// Check a strategy's shape against this track (values, order, overlap).
    pub fn check_strategy(&self, s: &Strategy) -> Result<(), StrategyError> {
        s.validate(self.track.length_m, &self.stops_m, self.motor.i_peak)
    }

    /// Lay the strategy onto the per-step control array; returns overlap violations.
    fn lay_out(&mut self, s: &Strategy, violations: &mut Vec<Violation>) {
        let n = self.track.steps();
        self.ctl.iter_mut().for_each(|c| *c = Ctl::Coast);
        let mut taken_until = 0usize; // first node not yet taken by a section
        let mut last_index = 0usize;
        for (k, sec) in s.sections.iter().enumerate() {
            let start = sec.start_m();
            if !start.is_finite() {
                continue;
            }
            let a = self.track.node_at(start);
            let (b, ctl, ramp) = match *sec {
                Section::Motor {
                    length_m,
                    current_a,
                    current_end_a,
                    ..
                } => {
                    let end = if length_m.is_finite() {
                        start + length_m.max(0.0)
                    } else {
                        start
                    };
                    let clean = |i: f64| {
                        if i.is_finite() {
                            i.clamp(0.0, 1.0e4)
                        } else {
                            0.0
                        }
                    };
                    let cur = clean(current_a);
                    let ramp = current_end_a.map(|e| clean(e) - cur).filter(|d| *d != 0.0);
                    (self.track.node_at(end), Ctl::Motor(cur), ramp)
                }
                Section::Brake { start_m } => {
                    let stop =
                        self.track
                            .node_at(next_stop(start_m, self.track.length_m, &self.stops_m));
                    (stop, Ctl::Brake(stop), None)
                }
            };
            let a = if a < taken_until {
                if k > 0 {
                    violations.push(Violation::Overlap {
                        first: last_index,
                        second: k + 1,
                        at_m: start,
                    });
                }
                taken_until
            } else {
                a
            };
            match (ctl, ramp) {
                (Ctl::Motor(i0), Some(di)) if b > a => {
                    // Linear in distance, each step at its midpoint.
                    let span = (b - a) as f64;
                    for (j, c) in self.ctl.iter_mut().take(b.min(n)).skip(a).enumerate() {
                        *c = Ctl::Motor(i0 + di * (j as f64 + 0.5) / span);
                    }
                }
                _ => {
                    for c in self.ctl.iter_mut().take(b.min(n)).skip(a) {
                        *c = ctl;
                    }
                }
            }
            if b > taken_until {
                taken_until = b;
                last_index = k + 1;
            }
        }
    }

    /// Simulate one lap. Never panics and never returns NaN: a stall or a start that
    /// cannot be made ends the lap with a violation.
    pub fn simulate(&mut self, strategy: &Strategy, want_trace: bool) -> LapResult {
        let mut violations = Vec::new();
        self.lay_out(strategy, &mut violations);
        let n = self.track.steps();
        let ds = self.track.step_m;
        let c = self.c.clone();
        let m = &self.motor;
        let mut trace = want_trace.then(|| {
            let mut t = Trace {
                names: TRACE_COLUMNS.to_vec(),
                columns: vec![Vec::with_capacity(n + 1); TRACE_COLUMNS.len()],
            };
            t.columns.iter_mut().for_each(|c| c.resize(n + 1, 0.0));
            t
        });

        let mut led = EnergyLedger::default();
        let (mut v, mut t) = (0.0f64, 0.0f64);
        // v², carried as state beside v: a coasting step on a straight then needs no square
        // root on the step-to-step dependency chain (the root is still taken, off it).
        let mut vv = 0.0f64;
        let mut completed = true;
        let mut steps_done = n;
        let mut vmax = 0.0f64;
        let mut tr = TractionReport {
            min_margin: f64::INFINITY,
            ..Default::default()
        };
        let (mut sp_speed, mut sp_trac, mut sp_cur) =
            (Span::default(), Span::default(), Span::default());
        let mut cur_req = 0.0f64;
        // Mid-lap stops as node indices, in order; `next_stop` points at the next one.
        let stop_nodes: Vec<usize> = self
            .stops_m
            .iter()
            .skip(1)
            .map(|s| self.track.node_at(*s))
            .collect();
        let mut next_stop = 0usize;
        // Slices of exactly `n` let the compiler drop the bounds checks in the loop.
        let (sin_t, cos_t) = (&self.sin_t[..n], &self.cos_t[..n]);
        let curvature = &self.track.curvature_per_m[..n];
        let ctl = &self.ctl[..n];
        let (e_m_out, dt_out) = (&mut self.e_m[..n], &mut self.dt[..n]);
        for i in 0..n {
            let x = i as f64 * ds;
            let (sin, cos) = (sin_t[i], cos_t[i]);
            let kappa = curvature[i];
            let aero = c.rho_cda_half * vv;
            let roll = c.fr * c.weight * cos;
            let grade = c.weight * sin;
            let corner = self.cmap.drag_n(v, kappa);
            let res = aero + roll + grade + corner;
            let w0 = c.n_over_r * v;
            // Per-step outputs.
            let (mut fx, mut comp, mut fb, mut f_regen) = (0.0, 0.0, 0.0, 0.0);
            let (mut i_m, mut u0, mut torque) = (0.0, 0.0, 0.0);
            let mut engaged = false;
            let a = match ctl[i] {
                Ctl::Motor(i_cmd) => {
                    // The limit needs a division; only compute it when the command is
                    // out of reach (over peak current or over the bus voltage).
                    let within = i_cmd <= m.i_peak && m.voltage_v(w0, i_cmd) <= c.u_bus;
                    let lim = if within {
                        i_cmd
                    } else {
                        m.current_limit_a(w0, c.u_bus)
                    };
                    let i_act = if i_cmd > lim + 1e-9 {
                        sp_cur.hit(x, i_cmd, lim);
                        cur_req = i_cmd;
                        lim
                    } else {
                        if let Some(s) = sp_cur.close() {
                            violations.push(Violation::CurrentLimit {
                                from_m: s.from,
                                to_m: s.to + ds,
                                requested_a: cur_req,
                                available_a: s.b,
                            });
                        }
                        i_cmd
                    };
                    let tq = m.torque_nm(w0, i_act);
                    if tq > 0.0 {
                        engaged = true;
                        i_m = i_act;
                        torque = tq;
                        u0 = m.voltage_v(w0, i_act);
                        fx = tq * c.n_t * c.eta_t / c.r_w;
                        if c.one_wheel {
                            comp = c.comp_per_fx2 * fx * fx;
                        }
                        (fx - res - comp) * c.inv_m_drive
                    } else {
                        -res * c.inv_m_coast
                    }
                }
                Ctl::Coast => -res * c.inv_m_coast,
                Ctl::Brake(stop) => {
                    let d = (stop.saturating_sub(i)) as f64 * ds;
                    let need = if d > 0.0 {
                        c.m_coast * vv / (2.0 * d) - res
                    } else {
                        0.0
                    };
                    fb = need.max(0.0);
                    if c.regen && fb > 0.0 && v > 0.0 {
                        // The motor takes what it can (peak current) through the transmission.
                        let t_needed = fb * c.r_w * c.eta_t / c.n_t;
                        let i_gen = m.current_for_torque_a(w0, -t_needed).max(-m.i_peak);
                        let t_gen = m.torque_nm(w0, i_gen).min(0.0);
                        f_regen = (-t_gen * c.n_t / (c.r_w * c.eta_t)).min(fb);
                        if f_regen > 0.0 {
                            i_m = m.current_for_torque_a(w0, -f_regen * c.r_w * c.eta_t / c.n_t);
                            torque = m.torque_nm(w0, i_m);
                            u0 = m.voltage_v(w0, i_m);
                            fb -= f_regen;
                        }
                    }
                    (-res - fb - f_regen) * c.inv_m_coast
                }
            };
            let v2 = vv + 2.0 * a * ds;
            let arrives_at_stop = matches!(ctl[i], Ctl::Brake(s) if s == i + 1);
            let v_next = if arrives_at_stop {
                0.0
            } else if v <= 0.0 && a <= 1e-12 {
                violations.push(Violation::CannotStart { at_m: x });
                completed = false;
                steps_done = i;
                break;
            } else if v2 <= 0.0 {
                let at = if a < 0.0 { x + vv / (-2.0 * a) } else { x };
                violations.push(Violation::Stall { at_m: at });
                completed = false;
                steps_done = i;
                break;
            } else {
                v2.sqrt()
            };
            let vv_next = if arrives_at_stop { 0.0 } else { v2 };
            let dt = if a.abs() < 1e-9 {
                ds / v.max(1e-9)
            } else {
                (v_next - v) / a
            };
            let w1 = c.n_over_r * v_next;
            // Motor energy by the trapezoid (3.4), the current held over the step.
            let (p0, p1) = if engaged || f_regen > 0.0 {
                (u0 * i_m, m.voltage_v(w1, i_m) * i_m)
            } else {
                (0.0, 0.0)
            };
            let e_m = 0.5 * (p0 + p1) * dt;
            e_m_out[i] = e_m;
            dt_out[i] = dt;
            if engaged || f_regen > 0.0 {
                led.motor_input += e_m;
                led.motor_copper_loss += m.r * i_m * i_m * dt;
                led.motor_damping_loss += m.b * 0.5 * (w0 * w0 + w1 * w1) * dt;
                led.motor_commutation_loss += m.c_l * i_m * i_m * 0.5 * (w0 + w1) * dt;
            }
            if engaged {
                led.transmission_loss += fx * ds * (1.0 / c.eta_t - 1.0);
                led.rotor_freewheel += 0.5 * (c.m_drive - c.m_coast) * (vv_next - vv);
            }
            if f_regen > 0.0 {
                led.regen_at_wheel += f_regen * ds;
                led.transmission_loss += f_regen * ds * (1.0 - c.eta_t);
            }
            led.aero += aero * ds;
            led.rolling += roll * ds;
            led.cornering += corner * ds;
            led.compensation += comp * ds;
            led.grade += grade * ds;
            led.mechanical_braking += fb * ds;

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
            let (mut avail_dry, mut avail_wet) = (0.0, 0.0);
            if engaged || f_regen > 0.0 || want_trace {
                let w_r =
                    c.weight * cos * c.b_over_l + (aero + c.weight * sin + c.mass * a) * c.h_over_l;
                avail_dry = available_traction_n(c.mu_dry, w_r, c.nw);
                avail_wet = available_traction_n(c.mu_wet, w_r, c.nw);
                let avail = available_traction_n(c.mu_road, w_r, c.nw);
                let f_drive = fx.max(f_regen);
                if engaged || f_regen > 0.0 {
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
            if let Some(tc) = trace.as_mut() {
                let eff = if engaged && p0 > 0.0 {
                    torque * w0 / p0
                } else {
                    0.0
                };
                let row = [
                    x,
                    t,
                    mps_to_kmh(v),
                    a,
                    sin / cos * 100.0,
                    kappa,
                    self.track.elevation_m[i],
                    aero,
                    roll,
                    grade,
                    corner,
                    comp,
                    fb,
                    fx - f_regen,
                    avail_dry,
                    avail_wet,
                    i_m,
                    u0,
                    torque,
                    rad_s_to_rpm(w0),
                    eff,
                    p0,
                ];
                for (k, val) in row.iter().enumerate() {
                    tc.columns[k][i] = *val;
                }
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
        if let Some(s) = sp_cur.close() {
            violations.push(Violation::CurrentLimit {
                from_m: s.from,
                to_m: s.to + ds,
                requested_a: cur_req,
                available_a: s.b,
            });
        }
        if completed && v > 1e-6 {
            violations.push(Violation::MissedStop {
                at_m: self.track.length_m,
                speed_kmh: mps_to_kmh(v),
            });
        }
        led.kinetic_change = 0.5 * c.m_coast * v * v;
        if completed && t > c.t_max {
            violations.push(Violation::LapTime {
                time_s: t,
                limit_s: c.t_max,
            });
        }

        // Powertrain: from motor energy to hydrogen.
        let (e_m, dt) = (&self.e_m[..steps_done], &self.dt[..steps_done]);
        let eta_d = self.pt.dcdc_efficiency;
        let eta_sc = self.pt.supercap_efficiency;
        let flows: Flows = {
            let ft = trace.as_mut().map(|tc| {
                let [fc_w, sc_j, h2_j] = tc
                    .columns
                    .get_disjoint_mut([22, 23, 24])
                    .expect("distinct trace columns");
                FlowTrace {
                    fuel_cell_w: &mut fc_w[..steps_done],
                    supercap_j: &mut sc_j[..=steps_done],
                    hydrogen_j: &mut h2_j[..=steps_done],
                }
            });
            match (self.pt.configuration, self.pt.energy_manager) {
                (Configuration::FuelCellActive, _) => {
                    powertrain::fuel_cell_active(e_m, dt, eta_d, &self.fc, ft)
                }
                (Configuration::ParallelHybrid, EnergyManager::ConstantPower) => {
                    powertrain::hybrid_constant_power(e_m, dt, eta_d, eta_sc, &self.fc, ft)
                }
                (Configuration::ParallelHybrid, EnergyManager::OnOff { band_j }) => {
                    powertrain::hybrid_on_off(e_m, dt, eta_d, eta_sc, &self.fc, band_j, ft)
                }
            }
        };
        if flows.fuel_cell_peak_w > self.fc.rated_power_w() * (1.0 + 1e-9) {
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
        led.hydrogen = flows.hydrogen_j;
        led.fuel_cell_loss = flows.fuel_cell_loss_j;
        led.dcdc_loss = flows.dcdc_loss_j;
        led.supercap_loss = flows.supercap_loss_j;
        led.supercap_stored = flows.supercap_stored_j;
        led.regen_dumped = flows.regen_dumped_j;
        led.motor_loss =
            led.motor_copper_loss + led.motor_damping_loss + led.motor_commutation_loss;
        // Regenerated wheel energy is taken from the car's motion and handed to the motor,
        // so it cancels out of the sum (it is reported for information).
        let explained = led.fuel_cell_loss
            + led.dcdc_loss
            + led.supercap_loss
            + led.supercap_stored
            + led.regen_dumped
            + led.motor_loss
            + led.transmission_loss
            + led.aero
            + led.rolling
            + led.cornering
            + led.compensation
            + led.grade
            + led.mechanical_braking
            + led.rotor_freewheel
            + led.kinetic_change;
        led.residual = led.hydrogen - explained;
        led.residual_pct_of_motor_input = if led.motor_input.abs() > 0.0 {
            100.0 * led.residual.abs() / led.motor_input.abs()
        } else {
            0.0
        };

        if let Some(tc) = trace.as_mut() {
            // The node after the last step: position, time, speed; hydrogen in grams.
            let last = steps_done;
            tc.columns[0][last] = last as f64 * ds;
            tc.columns[1][last] = t;
            tc.columns[2][last] = mps_to_kmh(v);
            tc.columns[6][last] = self.track.elevation_m[last.min(n)];
            for val in tc.columns[24].iter_mut() {
                *val = self.h2.mass_kg(*val) * 1000.0;
            }
            if !completed {
                tc.columns.iter_mut().for_each(|c| c.truncate(last + 1));
            }
        }

        let distance_m = steps_done as f64 * ds;
        let scores = self.h2.scores(distance_m, flows.hydrogen_j);
        let sizing = powertrain::size_supercap(
            flows.supercap_max_j,
            flows.supercap_min_j,
            self.pt.supercap_usable_fraction,
            self.pt.supercap_max_voltage_v,
        );
        if !tr.min_margin.is_finite() {
            tr.min_margin = 0.0;
        }
        let sections = self.section_reports(strategy, trace.as_ref());
        LapResult {
            lap_length_m: self.track.length_m,
            distance_m,
            completed,
            lap_time_s: t,
            lap_time_limit_s: c.t_max,
            feasible: violations.is_empty(),
            violations,
            hydrogen_kg: scores.hydrogen_kg,
            hydrogen_m3: scores.hydrogen_m3,
            hydrogen_per_run_kg: scores.hydrogen_kg * c.laps as f64,
            km_per_m3: scores.km_per_m3,
            km_per_kwh: scores.km_per_kwh,
            gasoline_km_per_l: scores.gasoline_km_per_l,
            power_cycles: flows.power_cycles,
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
            traction: tr,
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
