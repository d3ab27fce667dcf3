//! The lap's results (`www/results.js`): result rows, violations with their place, the
//! traces and the hover read-out, the Sankey links, the efficiency map and the motor's
//! operating points.

use super::trust::{lap_verdict, LapVerdict};
use super::{no_lap, Studio};
use crate::error::{DesignError, Error};
use crate::motor::EfficiencyMap;
use crate::sim::{Trace, Violation, TRACE_COLUMNS};
use serde::Serialize;
use std::collections::BTreeMap;

/// The trace columns drawn live (the lap's traces and the optimiser's best so far).
pub const LIVE_COLUMNS: [&str; 6] = [
    "position_m",
    "time_s",
    "speed_kmh",
    "motor_power_w",
    "fuel_cell_power_w",
    "supercap_energy_j",
];

/// Title of the lap's Sankey diagram.
pub const BREAKDOWN_TITLE: &str = "This lap's energy, J";

/// What the traces can be drawn against: (trace column, label), the first the default.
pub const TRACE_AXES: [(&str, &str); 2] = [("position_m", "distance"), ("time_s", "time")];

/// Resolution of the efficiency map the page shows: speeds × torques.
pub const EFFICIENCY_MAP_GRID: (usize, usize) = (48, 36);

/// One row of the lap's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResultRow {
    /// What it is (`score`, `lap time`, …; empty for a continuation of the row above).
    pub key: &'static str,
    /// The value, formatted with its unit.
    pub text: String,
    /// Shown large (the score).
    pub big: bool,
    /// The lap is not valid: this row says why instead of giving a score.
    pub invalid: bool,
}

/// A violated constraint in words, with where it is on the lap.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViolationView {
    /// The sentence.
    pub text: String,
    /// Where it happens (or starts), m, when it has a place.
    pub at_m: Option<f64>,
    /// A stretch of current held at the motor's limit: reported, not a violation.
    pub held: bool,
}

/// `v` with `decimals` decimals, never a negative zero (`-0.3` with none reads `0`, not
/// `-0`): for every figure of the lap the page prints.
pub fn fixed(v: f64, decimals: usize) -> String {
    let t = format!("{v:.decimals$}");
    match t.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => t,
    }
}

/// Where a violation is on the lap (its start for a stretch), if it has a place.
pub fn violation_at_m(v: &Violation) -> Option<f64> {
    match *v {
        Violation::SpeedLimit { from_m, .. }
        | Violation::Traction { from_m, .. }
        | Violation::Braking { from_m, .. }
        | Violation::BatteryCurrent { from_m, .. }
        | Violation::BatteryVoltage { from_m, .. } => Some(from_m),
        Violation::Stall { at_m }
        | Violation::CannotStart { at_m }
        | Violation::MissedStop { at_m, .. }
        | Violation::Overlap { at_m, .. } => Some(at_m),
        Violation::LapTime { .. }
        | Violation::FuelCellPower { .. }
        | Violation::SupercapEndCharge { .. }
        | Violation::BatteryMaxVoltage { .. }
        | Violation::BatteryEnergy { .. } => None,
    }
}

impl Studio {
    /// Set or clear the traces drawn dashed over the lap (the optimiser's best so far).
    pub fn set_overlay(&mut self, overlay: Option<BTreeMap<String, Vec<f64>>>) {
        self.session.overlay = overlay;
    }

    /// The overlay, if set.
    pub fn overlay(&self) -> Option<&BTreeMap<String, Vec<f64>>> {
        self.session.overlay.as_ref()
    }

    /// The last lap's trace.
    pub fn trace(&self) -> Result<&Trace, Error> {
        self.derived
            .last
            .as_ref()
            .and_then(|r| r.trace.as_ref())
            .ok_or_else(no_lap)
    }

    /// A trace column of the last lap, one value per node.
    pub fn trace_column(&self, name: &str) -> Result<&[f64], Error> {
        self.trace()?.column(name).ok_or_else(|| {
            DesignError::Invalid {
                field: "trace column".into(),
                message: format!(
                    "no trace column `{name}`; columns: {}",
                    TRACE_COLUMNS.join(", ")
                ),
            }
            .into()
        })
    }

    /// Every trace column's value at node `index` of the last lap, in the order of
    /// [`TRACE_COLUMNS`] (NaN past the end).
    pub fn trace_row(&self, index: usize) -> Result<Vec<f64>, Error> {
        let t = self.trace()?;
        Ok(TRACE_COLUMNS
            .iter()
            .map(|c| {
                t.column(c)
                    .and_then(|col| col.get(index).copied())
                    .unwrap_or(f64::NAN)
            })
            .collect())
    }

    /// The node of the last lap whose `column` value (a rising one: `position_m`,
    /// `time_s`) is nearest to `value`.
    pub fn trace_index_at(&self, column: &str, value: f64) -> Result<usize, Error> {
        let c = self.trace_column(column)?;
        if c.is_empty() || !value.is_finite() {
            return Ok(0);
        }
        let k = c.partition_point(|&v| v < value).min(c.len() - 1);
        Ok(if k > 0 && (value - c[k - 1]) < (c[k] - value) {
            k - 1
        } else {
            k
        })
    }

    /// The node of the last lap under a pointer at `px` on a traces chart `width_px`
    /// wide drawn against `x_column` (the layout of [`crate::plot::traces`]).
    pub fn trace_index_at_pixel(
        &self,
        x_column: &str,
        px: f64,
        width_px: f64,
    ) -> Result<usize, Error> {
        let t = self.trace()?;
        let overlay = self
            .session
            .overlay
            .as_ref()
            .map(|o| o as &dyn crate::plot::Columns);
        let x_max = crate::plot::trace_x_max(t, x_column, overlay);
        self.trace_index_at(x_column, crate::plot::trace_x_at_pixel(px, width_px, x_max))
    }

    /// The hover read-out at node `index` of the last lap, in words with units.
    pub fn readout(&self, index: usize) -> Result<String, Error> {
        let row = self.trace_row(index)?;
        let v = |c: &str| {
            TRACE_COLUMNS
                .iter()
                .position(|n| *n == c)
                .and_then(|i| row.get(i).copied())
                .unwrap_or(f64::NAN)
        };
        // With a logged lap: its speed at the same place, when the log covers it.
        let logged = self
            .log_overlay()
            .and_then(|o| o.speed_kmh.get(index).copied())
            .filter(|v| v.is_finite())
            .map_or(String::new(), |l| format!(" (logged {} km/h)", fixed(l, 1)));
        Ok(format!(
            "{} m, {} s: {} km/h{logged}, motor {} W at {} A, {} rpm, {} N·m, η {} %, fuel cell {} W, supercapacitor {} J",
            fixed(v("position_m"), 0),
            fixed(v("time_s"), 1),
            fixed(v("speed_kmh"), 1),
            fixed(v("motor_power_w"), 0),
            fixed(v("motor_current_a"), 1),
            fixed(v("motor_speed_rpm"), 0),
            fixed(v("motor_torque_nm"), 2),
            fixed(100.0 * v("motor_efficiency"), 1),
            fixed(v("fuel_cell_power_w"), 0),
            fixed(v("supercap_energy_j"), 0),
        ))
    }

    /// The last lap's traces against `x_column` as an SVG document, with the optimiser's
    /// overlay dashed and the logged speed (when a log is matched) drawn with the simulated
    /// one (see [`crate::plot::traces_with_log`]), what the driver did against the plan
    /// marked on the speed panel ([`Studio::debrief_marks`]).
    pub fn traces_svg(&self, x_column: &str, width: u32, height: u32) -> Result<String, Error> {
        let t = self.trace()?;
        let overlay = self
            .session
            .overlay
            .as_ref()
            .map(|o| o as &dyn crate::plot::Columns);
        let logged = self.log_overlay();
        let baseline = self
            .baseline_trace()
            .map(|b| b as &dyn crate::plot::Columns);
        let marks: Vec<crate::plot::TraceMark> = self
            .debrief_marks()
            .map(|d| d.marks)
            .unwrap_or_default()
            .into_iter()
            .map(|m| crate::plot::TraceMark {
                position_m: m.position_m,
                plan_m: m.plan_m,
                label: m.label,
            })
            .collect();
        let (w, h) = (width.clamp(100, 4000), height.clamp(100, 4000));
        let mut out = String::new();
        {
            use plotters::prelude::*;
            let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
            crate::plot::traces_marked(
                &root,
                t,
                x_column,
                overlay,
                logged.as_ref().map(|o| o.speed_kmh.as_slice()),
                baseline,
                &marks,
            )?;
            root.present().map_err(crate::plot::PlotError::from)?;
        }
        Ok(out)
    }

    /// The last lap's results as rows of text with units.
    pub fn result_rows(&self) -> Result<Vec<ResultRow>, Error> {
        let r = self.derived.last.as_ref().ok_or_else(no_lap)?;
        let row = |key, text: String| ResultRow {
            key,
            text,
            big: false,
            invalid: false,
        };
        let verdict = lap_verdict(r);
        // An invalid lap has no score: what is wrong takes its place, and the figures
        // derived from the score are not shown.
        let equivalents = if verdict.valid && r.battery.is_some() {
            "energy counted at the joulemeter, between the pack and the car".to_string()
        } else if verdict.valid {
            format!(
                "{:.1} km/kWh · {:.0} km/L gasoline eq.",
                r.km_per_kwh, r.gasoline_km_per_l
            )
        } else {
            "no score: the lap does not count".to_string()
        };
        let lap_time = if r.completed {
            self.doc.design.event.lap_time_text(r.lap_time_s)
        } else {
            format!(
                "none: stopped at {:.0} m of {:.0} m after {:.1} s (limit {:.1} s)",
                r.distance_m, r.lap_length_m, r.lap_time_s, r.lap_time_limit_s
            )
        };
        let rows = vec![
            ResultRow {
                key: "score",
                text: verdict.text,
                big: true,
                invalid: !verdict.valid,
            },
            row("", equivalents),
            row("lap time", lap_time),
            row("feasible", if r.feasible { "yes" } else { "no" }.into()),
            row(
                "traction",
                format!(
                    "peak {:.0} N of {:.0} N dry / {:.0} N wet",
                    r.traction.peak_tractive_n,
                    r.traction.available_dry_n,
                    r.traction.available_wet_n
                ),
            ),
        ];
        let mut rows = rows;
        let at = rows.len() - 1;
        let source: Vec<ResultRow> = match &r.battery {
            Some(b) => vec![
                row(
                    "battery",
                    format!(
                        "{:.2} Wh/lap at the joulemeter · pack loss {:.2} Wh (not scored)",
                        r.scored_energy_j / 3600.0,
                        r.energy_j.battery_loss / 3600.0
                    ),
                ),
                row(
                    "pack",
                    format!(
                        "charge {:.1} % → {:.1} % · lowest cell {:.2} V · largest cell current {:.1} A",
                        b.soc_start * 100.0,
                        b.soc_end * 100.0,
                        b.lowest_cell_voltage_v,
                        b.peak_cell_current_a
                    ),
                ),
            ],
            None => vec![
                row(
                    "hydrogen",
                    format!(
                        "{:.3} g/lap · {:.2} g/run",
                        r.hydrogen_kg * 1e3,
                        r.hydrogen_per_run_kg * 1e3
                    ),
                ),
                row(
                    "supercapacitor",
                    format!(
                        "{} J, {} F",
                        fixed(r.supercap.required_capacity_j, 0),
                        fixed(r.supercap.required_capacitance_f, 1)
                    ),
                ),
                row("fuel-cell cycles", r.power_cycles.to_string()),
            ],
        };
        rows.splice(at..at, source);
        if r.lap_start_kmh > 0.0 {
            rows.push(row(
                "flying lap",
                format!(
                    "crosses the line at {:.1} km/h and ends at {:.1} km/h",
                    r.lap_start_kmh, r.lap_end_kmh
                ),
            ));
        }
        Ok(rows)
    }

    /// The verdict on the last lap: its score, or what is wrong in words.
    pub fn verdict(&self) -> Result<LapVerdict, Error> {
        Ok(lap_verdict(self.derived.last.as_ref().ok_or_else(no_lap)?))
    }

    /// The last lap's trace as CSV (a header of column names with units, one row per
    /// node: [`Trace::to_csv`], as `mileage simulate --trace` writes it).
    pub fn trace_csv(&self) -> Result<String, Error> {
        Ok(self.trace()?.to_csv())
    }

    /// Each violated constraint of the last lap, in words, with its place; then each
    /// stretch where the current was held at the motor's limit (`held`: not a violation,
    /// the lap stays valid).
    pub fn violations(&self) -> Vec<ViolationView> {
        self.derived
            .last
            .as_ref()
            .map(|r| {
                let broken = r.violations.iter().map(|v| ViolationView {
                    text: v.to_string(),
                    at_m: violation_at_m(v),
                    held: false,
                });
                let held = r.current_held.iter().map(|h| ViolationView {
                    text: h.to_string(),
                    at_m: Some(h.from_m),
                    held: true,
                });
                broken.chain(held).collect()
            })
            .unwrap_or_default()
    }

    /// The last lap's energy as Sankey links (from, to, J): see [`crate::study::sankey_links`].
    pub fn sankey_links(&self) -> Result<Vec<(String, String, f64)>, Error> {
        let r = self.derived.last.as_ref().ok_or_else(no_lap)?;
        Ok(crate::study::sankey_links(&r.energy_j)
            .into_iter()
            .map(|(a, b, j)| (a.to_string(), b.to_string(), j))
            .collect())
    }

    /// The motor's efficiency map at the bus voltage, computed once per design; the flag
    /// says whether it was computed by this call (the design changed since).
    pub fn efficiency_map(&mut self) -> (&EfficiencyMap, bool) {
        let fresh = self.derived.efficiency.is_none();
        let (w, h) = EFFICIENCY_MAP_GRID;
        let bus = self.doc.design.powertrain.bus_voltage_v;
        let sim = &self.derived.sim;
        let map = self
            .derived
            .efficiency
            .get_or_insert_with(|| sim.motor().efficiency_map(bus, w, h));
        (map, fresh)
    }

    /// The last lap's motor operating points (speed rpm, torque N·m), every other node
    /// (enough for the eye).
    pub fn operating_points(&self) -> Result<Vec<(f64, f64)>, Error> {
        let (rpm, tq) = (
            self.trace_column("motor_speed_rpm")?,
            self.trace_column("motor_torque_nm")?,
        );
        Ok(rpm
            .iter()
            .copied()
            .zip(tq.iter().copied())
            .step_by(2)
            .collect())
    }
}
