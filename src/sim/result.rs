//! What a lap reports (docs/model.md#feasibility): the lap's result with its scores, its
//! sections, its traction check and a battery's pack, and where a lap starts.

use super::trace::Trace;
use super::violation::Violation;
use super::EnergyLedger;
use crate::powertrain::battery::PackState;
use crate::powertrain::SupercapSizing;
use serde::{Deserialize, Serialize};

/// The traction check (docs/model.md#traction).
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

/// A stretch where the motor's controller held the current at the motor's limit
/// `I_max(ω)` (its peak current, or less where the bus voltage limits it) because the
/// strategy asked for more: the motor's answer, not a fault — the lap stays valid
/// (docs/model.md#current-held-at-the-motors-limit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurrentHeld {
    /// From, m.
    pub from_m: f64,
    /// To, m.
    pub to_m: f64,
    /// The most current asked for there, A.
    pub requested_a: f64,
    /// The least current delivered there, A.
    pub delivered_a: f64,
}

impl std::fmt::Display for CurrentHeld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.0}–{:.0} m: up to {:.1} A asked for, held at the motor's limit (as low as {:.1} A there; the lap stays valid)",
            self.from_m, self.to_m, self.requested_a, self.delivered_a
        )
    }
}

/// Where a lap starts: its speed at the lap line and a battery design's pack.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LapStart {
    /// Speed at the lap line, m/s (0: from rest).
    pub speed_mps: f64,
    /// A battery design's pack at the start (none: the design's starting charge).
    pub pack: Option<PackState>,
}

/// A battery design's pack over a lap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BatteryReport {
    /// State of charge at the start, 0–1.
    pub soc_start: f64,
    /// State of charge at the end, 0–1.
    pub soc_end: f64,
    /// The lowest voltage of one cell under load, V.
    pub lowest_cell_voltage_v: f64,
    /// The largest current of one cell, A.
    pub peak_cell_current_a: f64,
    /// The pack at the end of the lap (where the next lap of an attempt starts).
    #[serde(skip)]
    pub pack_end: PackState,
}

/// The result of one lap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LapResult {
    /// Lap length, m.
    pub lap_length_m: f64,
    /// Speed at the lap line at the start, km/h (0 from rest; a flying lap's start).
    pub lap_start_kmh: f64,
    /// Speed at the lap line at the end, km/h.
    pub lap_end_kmh: f64,
    /// What the score counts: `hydrogen` (km/m³) or a battery car's `joulemeter` (km/kWh).
    pub scored_by: &'static str,
    /// The energy the score counts, J: the hydrogen's (LHV) or the joulemeter's.
    pub scored_energy_j: f64,
    /// The score in this car's competition unit ([`LapResult::score_unit`]).
    pub score: f64,
    /// The score's unit: `km/m³` or `km/kWh`.
    pub score_unit: &'static str,
    /// A battery design's pack over the lap.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatteryReport>,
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
    /// Where the current was held at the motor's limit (not a violation).
    pub current_held: Vec<CurrentHeld>,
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
    /// The hybrid's energy manager, as the page shows it (`None`: fuel cell active).
    pub energy_manager: Option<&'static str>,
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
