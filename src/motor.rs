//! The BLDC motor: a DC-side model of a six-step drive (docs/model.md#bldc-motor), its limits, the
//! efficiency map over (speed, torque), and the motor catalogue (`assets/motors.json`).
//!
//! With DC-link current I (A), mechanical speed ω (rad/s), pole pairs p:
//!
//! - voltage `U = R I + k_e ω + ΔU_L`, with the commutation-overlap drop of a six-pulse
//!   bridge `ΔU_L = (3/π) p ω L_ph I` (L_ph = terminal inductance / 2, the inductance of
//!   one phase). Derivation: at each of the 6 commutations per electrical period the
//!   current moves from one phase to the next through the loop of two phase inductances
//!   driven by the line back-EMF; the volt-seconds lost per commutation are `L_ph I` per
//!   phase pair, i.e. `2 L_ph I` over the loop, and with 6 commutations per period
//!   `2π/(p ω)` the mean drop is `6 · L_ph I · p ω / (2π) = (3/π) p ω L_ph I` — the
//!   classic rectifier result with the commutating inductance of one phase;
//! - torque `T = k_t I − B ω`, `k_e = k_t` in SI;
//! - damping from the no-load point `B = k_t I_nl / ω_nl` (2.8);
//! - power `P = U I`, efficiency `T ω / P`;
//! - limits `|I| ≤ I_peak` and `U ≤ U_bus`, so the current available at speed ω is
//!   `min(I_peak, (U_bus − k_e ω) / (R + (3/π) p ω L_ph))` (4.5).
//!
//! Iron (eddy-current, hysteresis) losses are not modelled beyond the viscous B ω: as
//! the seed notes, the efficiency is optimistic at very low torque and speed.

use crate::catalogue::CatalogueEntry;
use crate::error::DesignError;
use crate::units::{rad_s_to_rpm, rpm_to_rad_s};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Where a catalogue field comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// From the manufacturer's datasheet.
    Datasheet,
    /// From the seed paper.
    Seed,
    /// Fitted so the model reproduces given figures.
    Fitted,
    /// An engineering estimate.
    Estimated,
    /// Derived from other fields.
    Derived,
}

/// A motor catalogue entry: datasheet fields, each with its provenance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// Catalogue id (kebab-case).
    pub id: String,
    /// Human-readable name.
    pub name: String,
    /// Where the numbers come from, overall.
    pub provenance: String,
    /// Rated (bus) voltage, V.
    pub rated_voltage_v: f64,
    /// No-load speed at rated voltage, rpm.
    pub no_load_speed_rpm: f64,
    /// No-load current, A.
    pub no_load_current_a: f64,
    /// Torque constant k_t, N·m/A (= k_e in V·s/rad).
    pub torque_constant_nm_per_a: f64,
    /// Terminal (line-to-line) resistance, Ω.
    pub terminal_resistance_ohm: f64,
    /// Terminal (line-to-line) inductance, H.
    pub terminal_inductance_h: f64,
    /// Pole pairs p.
    pub pole_pairs: u32,
    /// Rotor inertia J_M, kg·m².
    pub rotor_inertia_kgm2: f64,
    /// Rated torque, N·m.
    pub rated_torque_nm: f64,
    /// Rated speed, rpm.
    pub rated_speed_rpm: f64,
    /// Peak (controller) current, A.
    pub peak_current_a: f64,
    /// An in-wheel (hub) motor: it drives its wheel directly, so a design study does not
    /// sweep a gear ratio for it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub in_wheel: bool,
    /// Provenance of each numeric field, by field name.
    #[serde(default)]
    pub field_sources: std::collections::BTreeMap<String, Source>,
}

/// The motor catalogue shipped in `assets/motors.json`.
pub fn catalogue() -> Vec<MotorSpec> {
    crate::catalogue::parse(include_str!("../assets/motors.json"), "assets/motors.json")
}

/// A catalogue entry by id.
pub fn find(id: &str) -> Result<MotorSpec, DesignError> {
    crate::catalogue::find(&catalogue(), id).cloned()
}

impl CatalogueEntry for MotorSpec {
    fn id(&self) -> &str {
        &self.id
    }

    fn unknown(id: &str, known: String) -> DesignError {
        DesignError::UnknownMotor {
            id: id.into(),
            known,
        }
    }
}

fn check(field: &str, value: f64, lo: f64, hi: f64, lo_open: bool) -> Result<(), DesignError> {
    let ok = value.is_finite() && (if lo_open { value > lo } else { value >= lo }) && value <= hi;
    if ok {
        Ok(())
    } else {
        Err(DesignError::OutOfRange {
            field: format!("motor.{field}"),
            value,
            valid: format!("{}{lo}, {hi}]", if lo_open { "(" } else { "[" }),
        })
    }
}

impl MotorSpec {
    /// Check every field is in a physically sensible range.
    pub fn validate(&self) -> Result<(), DesignError> {
        check("rated_voltage_v", self.rated_voltage_v, 0.0, 1000.0, true)?;
        check(
            "no_load_speed_rpm",
            self.no_load_speed_rpm,
            0.0,
            100_000.0,
            true,
        )?;
        check(
            "no_load_current_a",
            self.no_load_current_a,
            0.0,
            100.0,
            false,
        )?;
        check(
            "torque_constant_nm_per_a",
            self.torque_constant_nm_per_a,
            0.0,
            100.0,
            true,
        )?;
        check(
            "terminal_resistance_ohm",
            self.terminal_resistance_ohm,
            0.0,
            100.0,
            false,
        )?;
        check(
            "terminal_inductance_h",
            self.terminal_inductance_h,
            0.0,
            1.0,
            false,
        )?;
        check("pole_pairs", self.pole_pairs as f64, 1.0, 100.0, false)?;
        check(
            "rotor_inertia_kgm2",
            self.rotor_inertia_kgm2,
            0.0,
            10.0,
            false,
        )?;
        check("rated_torque_nm", self.rated_torque_nm, 0.0, 1000.0, true)?;
        check(
            "rated_speed_rpm",
            self.rated_speed_rpm,
            0.0,
            100_000.0,
            true,
        )?;
        check("peak_current_a", self.peak_current_a, 0.0, 10_000.0, true)?;
        Ok(())
    }
}

/// The motor model with its derived constants.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// The catalogue entry it was built from.
    pub spec: MotorSpec,
    /// k_t = k_e, N·m/A.
    pub k: f64,
    /// Terminal resistance R, Ω.
    pub r: f64,
    /// Commutation-drop coefficient (3/π) p L_ph, V/((rad/s)·A).
    pub c_l: f64,
    /// Viscous damping B, N·m·s/rad.
    pub b: f64,
    /// Peak current, A.
    pub i_peak: f64,
    /// Rotor inertia, kg·m².
    pub inertia_kgm2: f64,
}

/// One operating point of the motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// DC current, A.
    pub current_a: f64,
    /// DC voltage, V.
    pub voltage_v: f64,
    /// Shaft torque, N·m.
    pub torque_nm: f64,
    /// Electrical input power, W.
    pub power_w: f64,
}

impl Motor {
    /// Build the model from a validated entry.
    pub fn new(spec: MotorSpec) -> Result<Self, DesignError> {
        spec.validate()?;
        let k = spec.torque_constant_nm_per_a;
        let w_nl = rpm_to_rad_s(spec.no_load_speed_rpm);
        let b = k * spec.no_load_current_a / w_nl;
        let c_l = 3.0 / PI * spec.pole_pairs as f64 * spec.terminal_inductance_h / 2.0;
        Ok(Self {
            k,
            r: spec.terminal_resistance_ohm,
            c_l,
            b,
            i_peak: spec.peak_current_a,
            inertia_kgm2: spec.rotor_inertia_kgm2,
            spec,
        })
    }

    /// DC voltage needed to drive current `i` at speed `w`, V.
    #[inline]
    pub fn voltage_v(&self, w: f64, i: f64) -> f64 {
        self.r * i + self.k * w + self.c_l * w * i
    }

    /// Shaft torque at current `i` and speed `w`, N·m.
    #[inline]
    pub fn torque_nm(&self, w: f64, i: f64) -> f64 {
        self.k * i - self.b * w
    }

    /// The generating current that returns the most electrical power at speed `w`, A
    /// (negative): the electrical power `U·I = (R + c_L·ω)·I² + k·ω·I` is least at
    /// `I = −k·ω / (2 (R + c_L·ω))`. A larger braking current returns less (the winding's
    /// loss grows as its square) and beyond twice this one the motor draws power.
    #[inline]
    pub fn best_generating_current_a(&self, w: f64) -> f64 {
        -self.k * w / (2.0 * (self.r + self.c_l * w))
    }

    /// Current that gives torque `t` at speed `w`, A.
    #[inline]
    pub fn current_for_torque_a(&self, w: f64, t: f64) -> f64 {
        (t + self.b * w) / self.k
    }

    /// Largest motoring current at speed `w` on a bus of `u_bus` volts, A (≥ 0).
    #[inline]
    pub fn current_limit_a(&self, w: f64, u_bus: f64) -> f64 {
        let by_voltage = (u_bus - self.k * w) / (self.r + self.c_l * w);
        by_voltage.min(self.i_peak).max(0.0)
    }

    /// The operating point at speed `w` and current `i`.
    pub fn point(&self, w: f64, i: f64) -> OperatingPoint {
        let u = self.voltage_v(w, i);
        OperatingPoint {
            current_a: i,
            voltage_v: u,
            torque_nm: self.torque_nm(w, i),
            power_w: u * i,
        }
    }

    /// Speed at which the motor delivers torque `t` on a bus of `u` volts (the positive
    /// root of `(c_L B/k) ω² + (R B/k + k + c_L t/k) ω + (R t/k − u) = 0`), rad/s.
    pub fn speed_at_torque_rad_s(&self, t: f64, u: f64) -> f64 {
        let a = self.c_l * self.b / self.k;
        let bq = self.r * self.b / self.k + self.k + self.c_l * t / self.k;
        let c = self.r * t / self.k - u;
        if a.abs() < 1e-15 {
            return (-c / bq).max(0.0);
        }
        let disc = bq * bq - 4.0 * a * c;
        ((-bq + disc.max(0.0).sqrt()) / (2.0 * a)).max(0.0)
    }

    /// The model's no-load speed at rated voltage, rpm.
    pub fn model_no_load_rpm(&self) -> f64 {
        rad_s_to_rpm(self.speed_at_torque_rad_s(0.0, self.spec.rated_voltage_v))
    }

    /// The model's speed at rated torque and rated voltage, rpm.
    pub fn model_rated_rpm(&self) -> f64 {
        rad_s_to_rpm(
            self.speed_at_torque_rad_s(self.spec.rated_torque_nm, self.spec.rated_voltage_v),
        )
    }

    /// Efficiency T ω / (U I) at speed `w` and torque `t` on bus `u_bus`, or `None` where
    /// the point is out of reach (voltage or current limit) or not motoring.
    pub fn efficiency(&self, w: f64, t: f64, u_bus: f64) -> Option<f64> {
        let i = self.current_for_torque_a(w, t);
        if i.is_nan() || i <= 0.0 || i > self.i_peak || t <= 0.0 || w <= 0.0 {
            return None;
        }
        let u = self.voltage_v(w, i);
        if u > u_bus + 1e-9 {
            return None;
        }
        Some(t * w / (u * i))
    }

    /// The efficiency map over speed (rpm) and torque (N·m), `speed_points × torque_points`
    /// from zero to the no-load speed and to the peak torque.
    pub fn efficiency_map(
        &self,
        u_bus: f64,
        speed_points: usize,
        torque_points: usize,
    ) -> EfficiencyMap {
        let w_max = self.speed_at_torque_rad_s(0.0, u_bus);
        let t_max = self.torque_nm(0.0, self.current_limit_a(0.0, u_bus));
        let ns = speed_points.max(2);
        let nt = torque_points.max(2);
        let speeds_rpm: Vec<f64> = (0..ns)
            .map(|i| rad_s_to_rpm(w_max * i as f64 / (ns - 1) as f64))
            .collect();
        let torques_nm: Vec<f64> = (0..nt)
            .map(|j| t_max * j as f64 / (nt - 1) as f64)
            .collect();
        let efficiency = speeds_rpm
            .iter()
            .map(|&n| {
                torques_nm
                    .iter()
                    .map(|&t| self.efficiency(rpm_to_rad_s(n), t, u_bus))
                    .collect()
            })
            .collect();
        let max_torque_nm = speeds_rpm
            .iter()
            .map(|&n| {
                let w = rpm_to_rad_s(n);
                self.torque_nm(w, self.current_limit_a(w, u_bus)).max(0.0)
            })
            .collect();
        EfficiencyMap {
            motor: self.spec.id.clone(),
            bus_voltage_v: u_bus,
            speeds_rpm,
            torques_nm,
            efficiency,
            max_torque_nm,
        }
    }
}

/// Motor efficiency over (speed, torque); `None` where the point is out of reach.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EfficiencyMap {
    /// Motor id.
    pub motor: String,
    /// Bus voltage the map is for, V.
    pub bus_voltage_v: f64,
    /// Speed axis, rpm.
    pub speeds_rpm: Vec<f64>,
    /// Torque axis, N·m.
    pub torques_nm: Vec<f64>,
    /// `efficiency[speed][torque]`, 0–1, or null where out of reach.
    pub efficiency: Vec<Vec<Option<f64>>>,
    /// Torque limit at each speed (current and voltage limits), N·m.
    pub max_torque_nm: Vec<f64>,
}

impl EfficiencyMap {
    /// As CSV: one row per speed, one column per torque (empty cell where out of reach).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut s = String::from("speed_rpm");
        for t in &self.torques_nm {
            let _ = write!(s, ",eff_at_{t:.3}_nm");
        }
        s.push_str(",max_torque_nm\n");
        for (i, n) in self.speeds_rpm.iter().enumerate() {
            let _ = write!(s, "{n:.1}");
            for e in &self.efficiency[i] {
                match e {
                    Some(e) => {
                        let _ = write!(s, ",{e:.4}");
                    }
                    None => s.push(','),
                }
            }
            let _ = writeln!(s, ",{:.4}", self.max_torque_nm[i]);
        }
        s
    }
}
