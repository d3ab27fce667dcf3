//! The Monte Carlo as a person reads it: the page's form (each field as typed, refused in
//! words), the report's rows, the histograms' bins and the chart's data — the same numbers
//! for the page (`www/robustness.js`) and the command line.

use super::{Robustness, RobustnessSettings, Tolerances};
use crate::error::{DesignError, Error};
use serde::{Deserialize, Serialize};

/// The page's form: every field's text as the user typed it (an empty wind: the design's
/// gusts).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RobustnessForm {
    /// Attempts drawn.
    pub samples: String,
    /// Random seed.
    pub seed: String,
    /// Switch points, ± m.
    pub switch_m: String,
    /// Currents, ± A.
    pub current_a: String,
    /// A late start, up to s.
    pub start_delay_s: String,
    /// Mass, ± kg.
    pub mass_kg: String,
    /// Wind, ± m/s (empty: the design's gusts).
    pub wind_m_s: String,
}

impl RobustnessForm {
    /// The form filled with the defaults (the wind left empty: the design's gusts).
    pub fn defaults() -> RobustnessForm {
        let s = RobustnessSettings::default();
        let t = s.tolerances;
        RobustnessForm {
            samples: s.samples.to_string(),
            seed: s.seed.to_string(),
            switch_m: t.switch_m.to_string(),
            current_a: t.current_a.to_string(),
            start_delay_s: t.start_delay_s.to_string(),
            mass_kg: t.mass_kg.to_string(),
            wind_m_s: String::new(),
        }
    }

    /// The settings the form asks for, `gust_m_s` standing in for an empty wind; a field
    /// that is not a number is refused in words, naming it (the ranges are checked when
    /// the attempts are drawn).
    pub fn settings(&self, gust_m_s: f64) -> Result<RobustnessSettings, Error> {
        let number = |field: &str, text: &str, unit: &str| -> Result<f64, Error> {
            let t = text.trim();
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    DesignError::invalid(
                        field,
                        format!("“{t}” is not a number: give a number of {unit}"),
                    )
                })
        };
        let whole = |field: &str, text: &str, what: &str| -> Result<u64, Error> {
            let t = text.trim();
            t.parse::<u64>()
                .map_err(|_| DesignError::invalid(field, format!("“{t}” is not {what}")))
        };
        let wind = if self.wind_m_s.trim().is_empty() {
            gust_m_s
        } else {
            number("the wind tolerance", &self.wind_m_s, "m/s")?
        };
        Ok(RobustnessSettings {
            samples: usize::try_from(whole(
                "the number of samples",
                &self.samples,
                "a whole number of attempts: give one from 1 to 100,000",
            )?)
            // A count too large for the platform (wasm32) is refused, not wrapped.
            .map_err(|_| {
                DesignError::invalid(
                    "the number of samples",
                    "give a whole number from 1 to 100,000",
                )
            })?,
            seed: whole(
                "the seed",
                &self.seed,
                "a seed: give a whole number from 0 up (the same seed draws the same attempts)",
            )?,
            tolerances: Tolerances {
                switch_m: number("the switch-point tolerance", &self.switch_m, "metres")?,
                current_a: number("the current tolerance", &self.current_a, "amperes")?,
                start_delay_s: number("the start-delay tolerance", &self.start_delay_s, "seconds")?,
                mass_kg: number("the mass tolerance", &self.mass_kg, "kilograms")?,
                wind_m_s: wind,
            },
        })
    }
}

/// One bar of a histogram: values in `[from, to)` (the last bar's `to` included).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bin {
    /// Its lower edge.
    pub from: f64,
    /// Its upper edge.
    pub to: f64,
    /// How many values fall in it.
    pub count: usize,
}

/// `values` (the finite ones) in `bins` bars of equal width from the least to the
/// greatest; one bar when they are all equal, none when there are none.
pub fn histogram(values: &[f64], bins: usize) -> Vec<Bin> {
    let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if v.is_empty() {
        return Vec::new();
    }
    if hi <= lo || bins <= 1 {
        return vec![Bin {
            from: lo,
            to: hi,
            count: v.len(),
        }];
    }
    let w = (hi - lo) / bins as f64;
    let mut out: Vec<Bin> = (0..bins)
        .map(|k| Bin {
            from: lo + k as f64 * w,
            to: if k + 1 == bins {
                hi
            } else {
                lo + (k + 1) as f64 * w
            },
            count: 0,
        })
        .collect();
    for x in v {
        let k = (((x - lo) / w) as usize).min(bins - 1);
        out[k].count += 1;
    }
    out
}

/// Bars the page's and the command line's histograms have.
pub const BINS: usize = 12;

/// What the chart draws: the histograms of the attempt's time (the limit marked) and of
/// the score (the plan as planned marked).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustnessChart {
    /// The attempt's time, s.
    pub time_bins: Vec<Bin>,
    /// The score.
    pub score_bins: Vec<Bin>,
    /// The attempt's time limit, s.
    pub time_limit_s: f64,
    /// The plan as planned: its time, s, and score.
    pub nominal_time_s: f64,
    /// See [`RobustnessChart::nominal_time_s`].
    pub nominal_score: f64,
    /// km/kWh or km/m³.
    pub score_unit: String,
    /// Attempts drawn.
    pub samples: usize,
}

/// The report as the page shows it: the finding in words, a small table, the chart's data
/// and the samples as CSV.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustnessView {
    /// The finding ("1 attempt in 3 would run out of time …").
    pub finding: String,
    /// (what, figure) rows.
    pub rows: Vec<[String; 2]>,
    /// The histograms.
    pub chart: RobustnessChart,
    /// Every sample: `attempt,time_s,score,energy_j,valid,finished,time_limit_missed`.
    pub csv: String,
}

impl Robustness {
    /// The histograms' data.
    pub fn chart(&self) -> RobustnessChart {
        let times: Vec<f64> = self.samples.iter().map(|s| s.time_s).collect();
        let scores: Vec<f64> = self.samples.iter().map(|s| s.score).collect();
        RobustnessChart {
            time_bins: histogram(&times, BINS),
            score_bins: histogram(&scores, BINS),
            time_limit_s: self.time_limit_s,
            nominal_time_s: self.nominal.time_s,
            nominal_score: self.nominal.score,
            score_unit: self.score_unit.to_string(),
            samples: self.samples.len(),
        }
    }

    /// The report's rows, every figure written here.
    pub fn rows(&self) -> Vec<[String; 2]> {
        let t = self.settings.tolerances;
        let q = |v: &[f64; 5]| {
            v.iter()
                .map(|x| format!("{x:.1}"))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let pct = |p: f64| format!("{:.1} %", 100.0 * p);
        vec![
            [
                "drawn".into(),
                format!(
                    "{} attempts (seed {}): switch points ± {} m, currents ± {} A, a late start up to {} s, mass ± {} kg, wind ± {} m/s",
                    self.samples.len(),
                    self.settings.seed,
                    t.switch_m,
                    t.current_a,
                    t.start_delay_s,
                    t.mass_kg,
                    t.wind_m_s
                ),
            ],
            [
                "as planned".into(),
                format!(
                    "{:.1} s of {:.1} s, {:.1} {}",
                    self.nominal.time_s, self.time_limit_s, self.nominal.score, self.score_unit
                ),
            ],
            [
                "score (5 / 25 / 50 / 75 / 95 %)".into(),
                format!("{} {}", q(&self.score_quantiles), self.score_unit),
            ],
            [
                "attempt time (5 / 25 / 50 / 75 / 95 %)".into(),
                format!("{} s", q(&self.time_quantiles)),
            ],
            [
                "over the time limit".into(),
                format!(
                    "{} (95 % confidence {:.1}–{:.1} %)",
                    pct(self.p_time_limit_missed),
                    100.0 * self.p_time_limit_missed_ci95.0,
                    100.0 * self.p_time_limit_missed_ci95.1
                ),
            ],
            ["a lap not finished".into(), pct(self.p_not_finished)],
            ["any breach (the time included)".into(), pct(self.p_invalid)],
        ]
    }

    /// Every sample as CSV, one row per attempt drawn.
    pub fn csv(&self) -> String {
        let mut out =
            String::from("attempt,time_s,score,energy_j,valid,finished,time_limit_missed\n");
        for (k, s) in self.samples.iter().enumerate() {
            out.push_str(&format!(
                "{},{},{},{},{},{},{}\n",
                k + 1,
                s.time_s,
                s.score,
                s.energy_j,
                s.valid,
                s.finished,
                s.time_limit_missed
            ));
        }
        out
    }

    /// The page's view of the report.
    pub fn view(&self) -> RobustnessView {
        RobustnessView {
            finding: self.finding.clone(),
            rows: self.rows(),
            chart: self.chart(),
            csv: self.csv(),
        }
    }
}
