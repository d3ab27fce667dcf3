//! From motor energy to hydrogen (docs/model.md#powertrain-configurations): the fuel-cell-active configuration and
//! the parallel active hybrid with a supercapacitor, its energy managers, and the
//! supercapacitor sizing (3.10).
//!
//! Per step `i` the motor takes `E_M,i` (J, negative when regenerating) over `Δt_i`.
//! - Fuel cell active: `E_FC = E_M / η_DCDC`, hydrogen `E_FC / η_FC(P_FC)` (4.6).
//! - Parallel active hybrid, balance (3.9): `η_D (E_FC + E_SC,out) − E_M − E_SC,in/η_D = 0`,
//!   store (3.8): `E_SC,i+1 = E_SC,i + η_SC E_SC,in − E_SC,out`. The fuel cell runs as the
//!   energy manager says; the supercapacitor takes the difference. Its capacity is an
//!   output: start from a notional 0 J, record the extremes, size with (3.10).

use crate::fuel_cell::FuelCell;
use serde::{Deserialize, Serialize};

pub mod battery;
pub mod optimal;
pub mod reference;

pub use optimal::{hybrid_optimal, OptimalReport};

/// Powertrain configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Configuration {
    /// Fuel cell → DC-DC → motor; the fuel cell follows the load.
    FuelCellActive,
    /// Fuel cell and supercapacitor, each through a DC-DC, in parallel on the bus.
    ParallelHybrid,
    /// A battery pack (the design's `battery`) through the motor controller, scored at the
    /// joulemeter (docs/model.md#battery-electric-powertrain).
    BatteryElectric,
}

/// How the hybrid's fuel cell is run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum EnergyManager {
    /// The least hydrogen for the lap's demand with the supercapacitor ending at or above
    /// its starting charge (docs/model.md#optimal-energy-manager): the default.
    Optimal {
        /// A price on each fuel-cell start, J of hydrogen (0: starts are free). A higher
        /// price gives fewer power cycles for a little more hydrogen.
        #[serde(default)]
        start_cost_j: f64,
    },
    /// One constant fuel-cell power for the whole lap, solved so that the
    /// supercapacitor ends the lap with exactly its starting charge.
    ConstantPower,
    /// The fuel cell runs at its best-efficiency power when the supercapacitor charge is
    /// below a threshold and stops when it is `band_j` above it; the threshold is solved
    /// so the lap ends at or above the starting charge.
    OnOff {
        /// Hysteresis band, J (larger: fewer fuel-cell cycles, bigger supercapacitor).
        band_j: f64,
    },
}

/// The powertrain part of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowertrainSpec {
    /// Configuration.
    pub configuration: Configuration,
    /// Energy manager (hybrid only).
    pub energy_manager: EnergyManager,
    /// Efficiency of each DC-DC converter, (0, 1] (seed: 0.90).
    pub dcdc_efficiency: f64,
    /// Supercapacitor charge efficiency η_SC, (0, 1] (seed: 0.95).
    pub supercap_efficiency: f64,
    /// Supercapacitor maximum voltage for the sizing (3.10), V.
    pub supercap_max_voltage_v: f64,
    /// Usable fraction of the supercapacitor's energy (3.10 assumes 0.75).
    pub supercap_usable_fraction: f64,
    /// Motor bus voltage set by the DC-DC converters, V.
    pub bus_voltage_v: f64,
    /// Regenerative braking in the braking section (the seed: none).
    pub regeneration: bool,
    /// Efficiency of the motor controller between the energy source and the motor, (0, 1]
    /// (1: the motor model's DC side is the source's; a battery car's controller loses a
    /// few percent).
    #[serde(default = "one")]
    pub controller_efficiency: f64,
}

fn one() -> f64 {
    1.0
}

/// Energy flows of one lap between hydrogen and the motor.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Flows {
    /// Hydrogen chemical energy (LHV), J.
    pub hydrogen_j: f64,
    /// Fuel-cell electrical output, J.
    pub fuel_cell_out_j: f64,
    /// Fuel-cell loss (hydrogen − output), J.
    pub fuel_cell_loss_j: f64,
    /// DC-DC losses (all converters), J.
    pub dcdc_loss_j: f64,
    /// Supercapacitor charge loss (1 − η_SC) E_SC,in, J.
    pub supercap_loss_j: f64,
    /// Supercapacitor end − start charge, J (≥ 0 when the rule is met).
    pub supercap_stored_j: f64,
    /// Energy through the supercapacitor converter into the store, J.
    pub supercap_in_j: f64,
    /// Energy out of the store, J.
    pub supercap_out_j: f64,
    /// Regenerated energy with nowhere to go (fuel cell active), J.
    pub regen_dumped_j: f64,
    /// Highest supercapacitor charge relative to the start, J.
    pub supercap_max_j: f64,
    /// Lowest supercapacitor charge relative to the start, J.
    pub supercap_min_j: f64,
    /// Highest fuel-cell power in any step, W.
    pub fuel_cell_peak_w: f64,
    /// Fuel-cell power cycles (off → on transitions, counting the first start).
    pub power_cycles: u32,
    /// The constant fuel-cell power (constant-power manager), W.
    pub fuel_cell_power_w: f64,
    /// A battery design's energy through the joulemeter (what is scored), J.
    pub joulemeter_j: f64,
    /// The battery pack's own I²R loss (before the joulemeter: not scored), J.
    pub battery_loss_j: f64,
    /// The motor controller's (and a battery DC-DC's) loss, J.
    pub controller_loss_j: f64,
    /// Whether these are a battery design's flows (the ledger then starts at the joulemeter).
    pub battery: bool,
}

/// Optional per-step outputs for the trace.
pub struct FlowTrace<'a> {
    /// Fuel-cell power in each step, W.
    pub fuel_cell_w: &'a mut [f64],
    /// Supercapacitor charge at each node (len steps + 1), J.
    pub supercap_j: &'a mut [f64],
    /// Cumulative hydrogen at each node (len steps + 1), J.
    pub hydrogen_j: &'a mut [f64],
}

/// Supercapacitor sizing from its charge extremes (3.10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SupercapSizing {
    /// Highest charge relative to the start, J.
    pub max_j: f64,
    /// Lowest charge relative to the start, J.
    pub min_j: f64,
    /// Energy capacity needed so that the swing uses the usable fraction, J.
    pub required_capacity_j: f64,
    /// Capacitance needed at the maximum voltage, F.
    pub required_capacitance_f: f64,
}

/// Size the supercapacitor: `E_max − E_min = u · ½ C V²`, capacity `(E_max − E_min)/u`.
pub fn size_supercap(
    max_j: f64,
    min_j: f64,
    usable_fraction: f64,
    max_voltage_v: f64,
) -> SupercapSizing {
    let swing = (max_j - min_j).max(0.0);
    let required_capacity_j = swing / usable_fraction;
    SupercapSizing {
        max_j,
        min_j,
        required_capacity_j,
        required_capacitance_f: 2.0 * required_capacity_j / (max_voltage_v * max_voltage_v),
    }
}

impl EnergyManager {
    /// The manager's name as the page and reports show it.
    pub fn label(&self) -> &'static str {
        match self {
            EnergyManager::Optimal { .. } => "optimal (least hydrogen)",
            EnergyManager::ConstantPower => "constant power",
            EnergyManager::OnOff { .. } => "on/off at best efficiency",
        }
    }
}

impl Default for EnergyManager {
    fn default() -> Self {
        EnergyManager::Optimal { start_cost_j: 0.0 }
    }
}

/// The hybrid's bus balance for one step: with fuel-cell output `e_fc` and motor demand
/// `e_m`, returns (store change, energy into the store converter, energy out of the store).
#[inline]
fn hybrid_step(e_fc: f64, e_m: f64, eta_d: f64, eta_sc: f64) -> (f64, f64, f64) {
    let bus = eta_d * e_fc - e_m;
    if bus >= 0.0 {
        let sc_in = eta_d * bus;
        (eta_sc * sc_in, sc_in, 0.0)
    } else {
        let sc_out = -bus / eta_d;
        (-sc_out, 0.0, sc_out)
    }
}

/// Fuel-cell-active flows.
pub fn fuel_cell_active(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    fc: &FuelCell,
    mut trace: Option<FlowTrace<'_>>,
) -> Flows {
    let mut f = Flows::default();
    let mut on = false;
    let mut h2 = 0.0;
    for i in 0..e_m.len() {
        let mut p_fc = 0.0;
        if e_m[i] > 0.0 && dt[i] > 0.0 {
            let e_fc = e_m[i] / eta_d;
            p_fc = e_fc / dt[i];
            let h = e_fc / fc.efficiency(p_fc);
            h2 += h;
            f.fuel_cell_out_j += e_fc;
            f.dcdc_loss_j += e_fc - e_m[i];
            f.fuel_cell_peak_w = f.fuel_cell_peak_w.max(p_fc);
            if !on {
                f.power_cycles += 1;
            }
            on = true;
        } else {
            on = false;
            if e_m[i] < 0.0 {
                f.regen_dumped_j -= e_m[i];
            }
        }
        if let Some(t) = trace.as_mut() {
            t.fuel_cell_w[i] = p_fc;
            t.hydrogen_j[i + 1] = h2;
        }
    }
    f.hydrogen_j = h2;
    f.fuel_cell_loss_j = h2 - f.fuel_cell_out_j;
    f
}

/// End charge (relative to the start) with constant fuel-cell power `p`, and its
/// derivative with respect to `p`.
fn end_charge(e_m: &[f64], dt: &[f64], p: f64, eta_d: f64, eta_sc: f64) -> (f64, f64) {
    // Written with selects rather than branches so the loop vectorises.
    let (k1, inv) = (eta_sc * eta_d, 1.0 / eta_d);
    let k2 = k1 * eta_d;
    let a = eta_d * p;
    let mut e = 0.0;
    let mut de = 0.0;
    for (&em, &t) in e_m.iter().zip(dt) {
        let bus = a * t - em;
        let charging = bus >= 0.0;
        e += if charging { k1 * bus } else { inv * bus };
        de += if charging { k2 * t } else { t };
    }
    (e, de)
}

/// Run the hybrid with a given fuel-cell power per step (`p_of(i, charge)` returns the
/// power for step `i` given the charge at its start) and collect the flows.
pub(crate) fn hybrid_run(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    eta_sc: f64,
    fc: &FuelCell,
    mut p_of: impl FnMut(usize, f64) -> f64,
    mut trace: Option<FlowTrace<'_>>,
) -> Flows {
    let mut f = Flows::default();
    let mut charge = 0.0;
    let mut on = false;
    let mut h2 = 0.0;
    let (mut last_p, mut last_eta) = (f64::NAN, 1.0);
    if let Some(t) = trace.as_mut() {
        t.supercap_j[0] = 0.0;
        t.hydrogen_j[0] = 0.0;
    }
    for i in 0..e_m.len() {
        let p = p_of(i, charge);
        let e_fc = p * dt[i];
        if p > 0.0 {
            if p != last_p {
                last_p = p;
                last_eta = fc.efficiency(p);
            }
            h2 += e_fc / last_eta;
            if !on {
                f.power_cycles += 1;
            }
            on = true;
        } else {
            on = false;
        }
        let (d, sc_in, sc_out) = hybrid_step(e_fc, e_m[i], eta_d, eta_sc);
        charge += d;
        f.fuel_cell_out_j += e_fc;
        f.supercap_in_j += sc_in;
        f.supercap_out_j += sc_out;
        f.supercap_loss_j += (1.0 - eta_sc) * sc_in;
        // FC converter loss, plus the store converter's loss in either direction.
        f.dcdc_loss_j +=
            (1.0 - eta_d) * e_fc + (1.0 - eta_d) * sc_out + sc_in * (1.0 / eta_d - 1.0);
        f.supercap_max_j = f.supercap_max_j.max(charge);
        f.supercap_min_j = f.supercap_min_j.min(charge);
        f.fuel_cell_peak_w = f.fuel_cell_peak_w.max(p);
        if let Some(t) = trace.as_mut() {
            t.fuel_cell_w[i] = p;
            t.supercap_j[i + 1] = charge;
            t.hydrogen_j[i + 1] = h2;
        }
    }
    f.hydrogen_j = h2;
    f.fuel_cell_loss_j = h2 - f.fuel_cell_out_j;
    f.supercap_stored_j = charge;
    f
}

/// Parallel-active-hybrid flows with the constant-power manager. Newton's method on the
/// end charge, which is piecewise linear, increasing and concave in the power, so the
/// iterates from P = 0 rise monotonically to the root and land on it exactly.
pub fn hybrid_constant_power(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    eta_sc: f64,
    fc: &FuelCell,
    trace: Option<FlowTrace<'_>>,
) -> Flows {
    // Start from the power that would balance the lap if storing cost nothing,
    // Σ E_M / (η_D Σ Δt): at that power the end charge is ≤ 0 (the store's losses make
    // surplus worth less than deficit), so it lies left of the root and Newton's iterates
    // still rise monotonically onto it, in a few passes instead of a dozen.
    let total_t: f64 = dt.iter().sum();
    let total_e: f64 = e_m.iter().sum();
    let mut p = if total_t > 0.0 {
        (total_e / (eta_d * total_t)).max(0.0)
    } else {
        0.0
    };
    // Stop within a micro-joule of the starting charge (far below anything measurable;
    // rounding alone leaves ~1e-8 J).
    for _ in 0..100 {
        let (e, de) = end_charge(e_m, dt, p, eta_d, eta_sc);
        if e >= -1e-6 || de <= 0.0 {
            break;
        }
        let next = p - e / de;
        if (next - p).abs() <= 1e-9 * next.abs().max(1.0) {
            p = next;
            break;
        }
        p = next;
    }
    let mut f = hybrid_run(e_m, dt, eta_d, eta_sc, fc, |_, _| p, trace);
    f.fuel_cell_power_w = p;
    f
}

/// Parallel-active-hybrid flows with the on/off manager at the best-efficiency power.
/// The threshold is found by bisection as the lowest that ends the lap at or above the
/// starting charge; if even running all lap is not enough, the fuel cell runs all lap.
pub fn hybrid_on_off(
    e_m: &[f64],
    dt: &[f64],
    eta_d: f64,
    eta_sc: f64,
    fc: &FuelCell,
    band_j: f64,
    trace: Option<FlowTrace<'_>>,
) -> Flows {
    let p_on = fc.best_power_w;
    let band = band_j.max(0.0);
    let run = |threshold: f64| {
        let mut on = true;
        move |_i: usize, charge: f64| {
            if charge < threshold {
                on = true;
            } else if charge > threshold + band {
                on = false;
            }
            if on {
                p_on
            } else {
                0.0
            }
        }
    };
    let end = |threshold: f64| {
        let mut charge = 0.0;
        let mut p_of = run(threshold);
        for i in 0..e_m.len() {
            let p = p_of(i, charge);
            charge += hybrid_step(p * dt[i], e_m[i], eta_d, eta_sc).0;
        }
        charge
    };
    let total: f64 = e_m.iter().map(|e| e.abs()).sum::<f64>() + 1.0;
    let (mut lo, mut hi) = (-total, total);
    if end(hi) < 0.0 {
        let f = hybrid_run(e_m, dt, eta_d, eta_sc, fc, |_, _| p_on, trace);
        return Flows {
            fuel_cell_power_w: p_on,
            ..f
        };
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if end(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let f = hybrid_run(e_m, dt, eta_d, eta_sc, fc, run(hi), trace);
    Flows {
        fuel_cell_power_w: p_on,
        ..f
    }
}
