//! The battery-electric powertrain (docs/model.md#battery-electric-powertrain): a pack of
//! `cells_series × cells_parallel` cells, each an open-circuit voltage that depends on its
//! state of charge and an internal resistance; the motor controller between the pack and
//! the motor; an optional DC-DC converter between the pack and the motor's bus.
//!
//! Per step the controller asks the pack for `P = E_M/(η_c·Δt)` (the motor's electrical
//! energy through the controller's efficiency; while regenerating the pack takes
//! `E_M·η_c/Δt`). The pack gives it at the terminal voltage `U = OCV(SOC) − I·R_pack`,
//! so `R·I² − OCV·I + P = 0` and `I = (OCV − √(OCV² − 4 R P)) / (2R)`; the state of
//! charge falls by `I·Δt / (3600·C_Ah·parallel)`. The competition measures the energy at
//! the **joulemeter** between the pack and the rest of the car, `∫ U·I dt = Σ P·Δt`: that
//! is what is scored (km/kWh). The pack's own `I²·R` loss happens before the joulemeter:
//! shown in the ledger, not scored.
//!
//! Without a DC-DC the motor's bus is the pack's terminal: its voltage limit follows the
//! sag. The lap takes the terminal voltage at the start of a step from the state of charge
//! and the pack current of the step before (an explicit step, like the rest of the 1 m
//! scheme).

use crate::error::DesignError;
use serde::{Deserialize, Serialize};

/// One cell of the pack.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellSpec {
    /// Capacity, A·h.
    pub capacity_ah: f64,
    /// DC internal resistance, Ω (the datasheet's or a pulse test's; it rises in the cold
    /// and at a low state of charge).
    pub internal_resistance_ohm: f64,
    /// Open-circuit voltage against state of charge: `[[soc, volts], …]`, state of charge
    /// from 0 to 1, increasing, voltages increasing.
    pub ocv_v: Vec<[f64; 2]>,
    /// Largest continuous discharge current of one cell, A.
    pub max_current_a: f64,
    /// Lowest voltage a cell may be loaded down to, V (its discharge cut-off).
    pub min_voltage_v: f64,
}

/// A DC-DC converter between the pack and the motor's bus (most battery cars have none:
/// the motor runs from the pack).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryDcdc {
    /// Its efficiency, (0, 1].
    pub efficiency: f64,
    /// The bus voltage it holds, V.
    pub output_voltage_v: f64,
}

/// The battery pack of a battery-electric design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatterySpec {
    /// Cells in series (the pack's voltage is this many cells').
    pub cells_series: u32,
    /// Strings in parallel (the pack's capacity is this many cells').
    pub cells_parallel: u32,
    /// The cell.
    pub cell: CellSpec,
    /// State of charge at the start of the attempt, (0, 1].
    pub soc_start: f64,
    /// A DC-DC converter between the pack and the bus, if the car has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dcdc: Option<BatteryDcdc>,
}

fn out_of_range(field: &str, value: f64, valid: &str) -> DesignError {
    DesignError::OutOfRange {
        field: field.into(),
        value,
        valid: valid.into(),
    }
}

impl BatterySpec {
    /// Check every value (field names as in the design file, under `battery.`).
    pub fn validate(&self) -> Result<(), DesignError> {
        let within = |field: &str, v: f64, lo: f64, hi: f64, valid: &str| {
            if v.is_finite() && v > lo && v <= hi {
                Ok(())
            } else {
                Err(out_of_range(field, v, valid))
            }
        };
        if !(1..=400).contains(&self.cells_series) {
            return Err(out_of_range(
                "battery.cells_series",
                self.cells_series as f64,
                "1 to 400 cells",
            ));
        }
        if !(1..=100).contains(&self.cells_parallel) {
            return Err(out_of_range(
                "battery.cells_parallel",
                self.cells_parallel as f64,
                "1 to 100 strings",
            ));
        }
        let c = &self.cell;
        within(
            "battery.cell.capacity_ah",
            c.capacity_ah,
            0.0,
            1000.0,
            "more than 0 and at most 1000 A·h",
        )?;
        if !(c.internal_resistance_ohm.is_finite()
            && (0.0..=1.0).contains(&c.internal_resistance_ohm))
        {
            return Err(out_of_range(
                "battery.cell.internal_resistance_ohm",
                c.internal_resistance_ohm,
                "0 to 1 Ω (a cell's resistance is a few milliohms; it cannot be negative)",
            ));
        }
        within(
            "battery.cell.max_current_a",
            c.max_current_a,
            0.0,
            10_000.0,
            "more than 0 and at most 10000 A",
        )?;
        within(
            "battery.cell.min_voltage_v",
            c.min_voltage_v,
            0.0,
            10.0,
            "more than 0 and at most 10 V",
        )?;
        within(
            "battery.soc_start",
            self.soc_start,
            0.0,
            1.0,
            "more than 0 and at most 1 (a full pack is 1)",
        )?;
        if c.ocv_v.len() < 2 {
            return Err(DesignError::Invalid {
                field: "battery.cell.ocv_v".into(),
                message: format!(
                    "{} point(s): the open-circuit voltage needs at least two points of state of charge and voltage, from empty (0) to full (1)",
                    c.ocv_v.len()
                ),
            });
        }
        for (k, [soc, u]) in c.ocv_v.iter().copied().enumerate() {
            let field = format!("battery.cell.ocv_v point {}", k + 1);
            if !(soc.is_finite() && (0.0..=1.0).contains(&soc)) {
                return Err(out_of_range(
                    &format!("{field}, state of charge"),
                    soc,
                    "0 to 1",
                ));
            }
            if !(u.is_finite() && u > 0.0 && u <= 10.0) {
                return Err(out_of_range(
                    &format!("{field}, voltage"),
                    u,
                    "more than 0 and at most 10 V",
                ));
            }
            if k > 0 {
                let [s0, u0] = c.ocv_v[k - 1];
                if soc <= s0 {
                    return Err(DesignError::Invalid {
                        field: "battery.cell.ocv_v".into(),
                        message: format!(
                            "point {} has state of charge {soc} after {s0}: the points must go from empty to full, each state of charge higher than the one before",
                            k + 1
                        ),
                    });
                }
                if u < u0 {
                    return Err(DesignError::Invalid {
                        field: "battery.cell.ocv_v".into(),
                        message: format!(
                            "point {} has {u} V after {u0} V: a cell's open-circuit voltage rises with its state of charge, so each voltage must be at least the one before",
                            k + 1
                        ),
                    });
                }
            }
        }
        if c.min_voltage_v >= c.ocv_v[c.ocv_v.len() - 1][1] {
            return Err(out_of_range(
                "battery.cell.min_voltage_v",
                c.min_voltage_v,
                "below the full cell's open-circuit voltage",
            ));
        }
        if let Some(d) = &self.dcdc {
            within(
                "battery.dcdc.efficiency",
                d.efficiency,
                0.0,
                1.0,
                "more than 0 and at most 100 %",
            )?;
            within(
                "battery.dcdc.output_voltage_v",
                d.output_voltage_v,
                0.0,
                1000.0,
                "more than 0 and at most 1000 V",
            )?;
        }
        Ok(())
    }

    /// One cell's open-circuit voltage at a state of charge (clamped to 0–1), V: linear
    /// between the table's points, the end points' values beyond them.
    pub fn cell_ocv_v(&self, soc: f64) -> f64 {
        let t = &self.cell.ocv_v;
        let s = soc.clamp(0.0, 1.0);
        if s <= t[0][0] {
            return t[0][1];
        }
        for w in t.windows(2) {
            let ([s0, u0], [s1, u1]) = (w[0], w[1]);
            if s <= s1 {
                return u0 + (u1 - u0) * (s - s0) / (s1 - s0);
            }
        }
        t[t.len() - 1][1]
    }

    /// The pack's open-circuit voltage, V.
    pub fn pack_ocv_v(&self, soc: f64) -> f64 {
        self.cell_ocv_v(soc) * self.cells_series as f64
    }

    /// The pack's resistance, Ω.
    pub fn pack_resistance_ohm(&self) -> f64 {
        self.cell.internal_resistance_ohm * self.cells_series as f64 / self.cells_parallel as f64
    }

    /// The pack's charge, A·s.
    pub fn pack_charge_as(&self) -> f64 {
        self.cell.capacity_ah * 3600.0 * self.cells_parallel as f64
    }

    /// The full pack's open-circuit voltage (the rules' maximum voltage is checked on it), V.
    pub fn max_voltage_v(&self) -> f64 {
        self.pack_ocv_v(1.0)
    }

    /// The pack's energy from full to empty at open circuit (the area under the OCV curve
    /// times the pack's charge), Wh: what an energy limit in the rules is checked on.
    pub fn energy_wh(&self) -> f64 {
        let t = &self.cell.ocv_v;
        let mut area = t[0][1] * t[0][0];
        for w in t.windows(2) {
            area += 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0]);
        }
        area += t[t.len() - 1][1] * (1.0 - t[t.len() - 1][0]);
        area * self.cells_series as f64 * self.cell.capacity_ah * self.cells_parallel as f64
    }

    /// The highest voltage the motor's bus can have at the start of an attempt, V: the
    /// DC-DC's output, else the pack's open circuit at its starting charge (the DP bound
    /// takes it, which can only allow the motor more).
    pub fn bus_voltage_ceiling_v(&self) -> f64 {
        match &self.dcdc {
            Some(d) => d.output_voltage_v,
            None => self.pack_ocv_v(self.soc_start),
        }
    }
}

/// The pack's state through a lap or an attempt.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PackState {
    /// State of charge, 0–1.
    pub soc: f64,
    /// The pack current of the last step, A (positive discharging).
    pub current_a: f64,
}

impl PackState {
    /// A pack at its design's starting charge, at rest.
    pub fn start(b: &BatterySpec) -> PackState {
        PackState {
            soc: b.soc_start,
            current_a: 0.0,
        }
    }
}

/// What one step took from the pack.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PackStep {
    /// Pack current, A (positive discharging).
    pub current_a: f64,
    /// Terminal voltage, V.
    pub terminal_v: f64,
    /// Energy through the joulemeter, J (negative while regenerating into the pack).
    pub joulemeter_j: f64,
    /// The pack's own I²R loss, J.
    pub loss_j: f64,
    /// The controller's (and DC-DC's) loss, J.
    pub converter_loss_j: f64,
    /// Whether the pack could deliver the power at all (the power asked for is within
    /// what its open-circuit voltage and resistance give: `P ≤ OCV²/4R`).
    pub delivered: bool,
}

impl BatterySpec {
    /// The terminal voltage the motor's bus has at the start of a step, V: the DC-DC's
    /// output, else the pack's open circuit less the last step's current through its
    /// resistance.
    pub fn bus_voltage_v(&self, s: &PackState) -> f64 {
        match &self.dcdc {
            Some(d) => d.output_voltage_v,
            None => self.pack_ocv_v(s.soc) - s.current_a * self.pack_resistance_ohm(),
        }
    }

    /// One step: the motor took `e_m` J (negative regenerating) over `dt` s through a
    /// controller of efficiency `eta_c`; the pack gives (or takes) it and its state moves on.
    pub fn step(&self, s: &mut PackState, e_m: f64, dt: f64, eta_c: f64) -> PackStep {
        if dt <= 0.0 {
            return PackStep {
                delivered: true,
                terminal_v: self.pack_ocv_v(s.soc),
                ..PackStep::default()
            };
        }
        let eta = eta_c * self.dcdc.map_or(1.0, |d| d.efficiency);
        // Energy at the pack's terminals (the joulemeter), J.
        let e_t = if e_m >= 0.0 { e_m / eta } else { e_m * eta };
        let p = e_t / dt;
        let ocv = self.pack_ocv_v(s.soc);
        let r = self.pack_resistance_ohm();
        let (current, delivered) = if r <= 0.0 {
            (p / ocv, true)
        } else {
            let disc = ocv * ocv - 4.0 * r * p;
            if disc >= 0.0 {
                // The smaller root: the pack's working point (the other is past its peak power).
                (2.0 * p / (ocv + disc.sqrt()), true)
            } else {
                // More than the pack can give: it gives its most, at half its open circuit.
                (ocv / (2.0 * r), false)
            }
        };
        let terminal = ocv - current * r;
        s.soc -= current * dt / self.pack_charge_as();
        s.current_a = current;
        PackStep {
            current_a: current,
            terminal_v: terminal,
            joulemeter_j: e_t,
            loss_j: current * current * r * dt,
            converter_loss_j: (e_t - e_m).abs(),
            delivered,
        }
    }
}
