//! The whole attempt in the page's words (`www/attempt.js`): lap 1 from rest on the grid
//! with the design's first-lap strategy (or its strategy), then the event's other laps with
//! its strategy, each from where the one before ended, under the attempt's time limit
//! (docs/model.md#flying-laps-and-the-attempt). The core writes every figure.

use super::Studio;
use crate::hydrogen::HydrogenSettings;
use crate::sim::AttemptResult;
use serde::Serialize;

/// One lap of the attempt as the page's table shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptRow {
    /// `1`, `2`, …
    pub lap: String,
    /// Its time, `185.9 s`.
    pub time: String,
    /// Its scored energy: `2.31 Wh` at a battery car's joulemeter, `0.640 g` of hydrogen.
    pub energy: String,
    /// Speed at the lap line at its start and end, `0.0 → 24.4 km/h`.
    pub speeds: String,
    /// A battery car's charge at its end, `98.3 %` (empty for hydrogen).
    pub charge: String,
    /// Its own breaches in words (the per-lap time limit left out), empty when none.
    pub notes: Vec<String>,
}

/// The attempt as the page shows it: a row per lap, the totals and the verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptView {
    /// The laps, in order.
    pub rows: Vec<AttemptRow>,
    /// The totals in words: time against the limit, energy and the score over the attempt.
    pub total: String,
    /// Whether the attempt is valid: every lap finished without a breach, the total within
    /// the limit.
    pub valid: bool,
    /// Why not, in words (empty when valid).
    pub reasons: Vec<String>,
    /// Which strategies it ran, in words.
    pub strategies: String,
}

impl Studio {
    /// Run the whole attempt with the design's strategies and describe it.
    pub fn attempt_view(&mut self) -> AttemptView {
        let d = &self.doc.design;
        let first = d.first_lap_strategy.clone();
        let last = d.last_lap_strategy.clone();
        let strategies = match (&first, &last) {
            (Some(_), Some(_)) => "lap 1 with the design's first-lap strategy, the last lap with its last-lap strategy, the others with its strategy",
            (Some(_), None) => "lap 1 with the design's first-lap strategy, the others with its strategy",
            (None, Some(_)) => "the last lap with the design's last-lap strategy, the others with its strategy",
            (None, None) => {
                "every lap with the design's strategy (it has no first-lap strategy of its own)"
            }
        };
        let repeated = d.strategy.clone();
        let first = first.unwrap_or_else(|| repeated.clone());
        let battery = d.battery.is_some()
            && d.powertrain.configuration == crate::powertrain::Configuration::BatteryElectric;
        let h2 = d.environment.hydrogen;
        let a = self.derived.sim.attempt(&first, &repeated, last.as_ref());
        view(&a, battery, &h2, strategies)
    }
}

/// An energy in the unit the car is scored in: Wh at the joulemeter, or g of hydrogen (by
/// the design's lower heating value).
fn energy_words(j: f64, battery: bool, h2: &HydrogenSettings) -> String {
    if battery {
        format!("{:.2} Wh", j / 3600.0)
    } else {
        format!("{:.3} g", h2.mass_kg(j) * 1e3)
    }
}

/// The view of an attempt.
pub(crate) fn view(
    a: &AttemptResult,
    battery: bool,
    h2: &HydrogenSettings,
    strategies: &str,
) -> AttemptView {
    let rows = a
        .laps
        .iter()
        .map(|l| AttemptRow {
            lap: l.lap.to_string(),
            time: format!("{:.1} s", l.time_s),
            energy: energy_words(l.energy_j, battery, h2),
            speeds: format!("{:.1} → {:.1} km/h", l.start_kmh, l.end_kmh),
            charge: l
                .soc_end
                .map_or(String::new(), |s| format!("{:.1} %", s * 100.0)),
            notes: l.violations.clone(),
        })
        .collect();
    let total = format!(
        "{} laps in {:.1} s of the attempt's {:.1} s ({}), {} → {:.1} {} over the attempt",
        a.laps.len(),
        a.total_time_s,
        a.time_limit_s,
        if a.total_time_s <= a.time_limit_s {
            format!("{:.1} s to spare", a.time_limit_s - a.total_time_s)
        } else {
            format!("{:.1} s over", a.total_time_s - a.time_limit_s)
        },
        energy_words(a.energy_j, battery, h2),
        a.score,
        a.score_unit
    );
    AttemptView {
        rows,
        total,
        valid: a.feasible,
        reasons: a.reasons.clone(),
        strategies: strategies.to_string(),
    }
}

/// The strategies of a planned attempt, as the page hands them back to use
/// ([`Studio::apply_attempt_plan`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttemptStrategies {
    /// Lap 1's.
    pub first_lap_strategy: crate::Strategy,
    /// The repeated laps'.
    pub strategy: crate::Strategy,
    /// The last lap's, if it has its own.
    #[serde(default)]
    pub last_lap_strategy: Option<crate::Strategy>,
    /// The margin on every lap the plan was made with (a robust plan's), s: set with the
    /// strategies when given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lap_time_margin_s: Option<f64>,
}

impl Studio {
    /// Use a planned attempt's strategies in the design (one edit, undone by Undo); on
    /// error (a plan that does not fit the track any more) nothing changes.
    pub fn apply_attempt_plan(&mut self, strategies_json: &str) -> Result<(), crate::Error> {
        let p: AttemptStrategies = serde_json::from_str(strategies_json).map_err(|e| {
            crate::error::DesignError::Invalid {
                field: "planned attempt".into(),
                message: format!("the plan cannot be read ({e}); plan the attempt again"),
            }
        })?;
        let label = match p.lap_time_margin_s {
            Some(_) => "use the robust plan",
            None => "use the planned attempt",
        };
        let strategies = [
            Some(&p.first_lap_strategy),
            Some(&p.strategy),
            p.last_lap_strategy.as_ref(),
        ];
        self.use_strategies(strategies, label, |d| {
            d.strategy = p.strategy.clone();
            d.first_lap_strategy = Some(p.first_lap_strategy.clone());
            d.last_lap_strategy = p.last_lap_strategy.clone();
            if let Some(m) = p.lap_time_margin_s {
                d.event.lap_time_margin_s = m;
            }
        })
    }

    /// Check each of `strategies` against the track, then `edit` the design as one edit
    /// labelled `label` (undone by Undo); on error nothing changes.
    pub(super) fn use_strategies(
        &mut self,
        strategies: [Option<&crate::Strategy>; 3],
        label: &str,
        edit: impl FnOnce(&mut crate::Design),
    ) -> Result<(), crate::Error> {
        for s in strategies.into_iter().flatten() {
            self.derived.sim.check_strategy(s)?;
        }
        let before = self.snapshot();
        let mut d = self.doc.design.clone();
        edit(&mut d);
        self.set_design(d)?;
        self.record(before, label);
        Ok(())
    }
}
