//! Is the choice robust? A study's three best points re-run with the car's mass, its
//! rolling resistance and its drag area C_D·A each 20 % lower and 20 % higher
//! ([`VARIATIONS`]), every one re-optimised from the same seeds as the study, and in words
//! whether the best one moves, and to which ([`Robustness`]).

use super::spread::{fig, WITHIN_SPREAD};
use super::{Point, PointResult};
use crate::design::Design;
use crate::error::DesignError;
use serde::Serialize;

/// The variations of the robustness check: what is changed and by what factor.
pub const VARIATIONS: [(&str, f64); 6] = [
    ("vehicle mass", 0.8),
    ("vehicle mass", 1.2),
    ("rolling resistance", 0.8),
    ("rolling resistance", 1.2),
    ("drag area C_D·A", 0.8),
    ("drag area C_D·A", 1.2),
];

/// Points per candidate: as designed, then each variation.
pub(crate) const PER_CANDIDATE: usize = VARIATIONS.len() + 1;

/// A variation in words with the value it gives (`vehicle mass −20 % (80 kg)`).
fn variation_words(d: &Design, v: usize) -> String {
    let (what, f) = VARIATIONS[v];
    let pct = format!(
        "{}{:.0} %",
        if f < 1.0 { "−" } else { "+" },
        (f - 1.0).abs() * 100.0
    );
    let value = match v / 2 {
        0 => format!("{} kg", fig(d.vehicle.vehicle_mass_kg)),
        1 => format!("{}", d.tyres.rolling_resistance),
        _ => format!(
            "{} m²",
            fig(d.vehicle.drag_coefficient * d.vehicle.frontal_area_m2)
        ),
    };
    format!("{what} {pct} ({value})")
}

/// A design with variation `v` applied.
fn varied(base: &Design, v: usize) -> Design {
    let mut d = base.clone();
    let f = VARIATIONS[v].1;
    match v / 2 {
        0 => d.vehicle.vehicle_mass_kg *= f,
        1 => d.tyres.rolling_resistance *= f,
        // The frontal area stays: C_D·A scales with C_D.
        _ => d.vehicle.drag_coefficient *= f,
    }
    d
}

/// The robustness check's points: for each candidate (an index into `points`) the point
/// as designed, then each variation, re-labelled (`…, vehicle mass −20 % (80 kg)`), its
/// parameters followed by `variation` (0 as designed, 1–6 the variations).
pub(crate) fn points(points: &[Point], candidates: &[usize]) -> Result<Vec<Point>, DesignError> {
    let mut out = Vec::with_capacity(candidates.len() * PER_CANDIDATE);
    for &c in candidates {
        let p = points.get(c).ok_or_else(|| DesignError::Field {
            field: "robustness check".into(),
            message: format!(
                "The robustness check re-runs points of the study, numbered 0 to {}: there is no point {c}",
                points.len().saturating_sub(1)
            ),
        })?;
        for v in 0..PER_CANDIDATE {
            let (label, design) = match v {
                0 => (format!("{}, as designed", p.label), p.design.clone()),
                _ => {
                    let d = varied(&p.design, v - 1);
                    (format!("{}, {}", p.label, variation_words(&d, v - 1)), d)
                }
            };
            let mut params = p.params.clone();
            params.push(("variation", v as f64));
            out.push(Point {
                label,
                design,
                ga: p.ga.clone(),
                params,
            });
        }
    }
    Ok(out)
}

/// The robustness check's answer: each candidate's score as designed and under each
/// variation, the best under each, and in words whether the best moves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Robustness {
    /// The study's name.
    pub study: &'static str,
    /// The candidates, by the study's labels, in the order asked (the best first).
    pub candidates: Vec<String>,
    /// Each row: as designed, then each variation, in words (`vehicle mass −20 %`).
    pub variations: Vec<String>,
    /// The score's column unit in the CSV: `km_per_m3`, or `km_per_kwh` for a battery car
    /// (whose scores the fields named for km/m³ then hold).
    pub unit: &'static str,
    /// Each candidate's score under each variation, km/m³: `[variation][candidate]`
    /// (None: no feasible strategy, or not run).
    pub km_per_m3: Vec<Vec<Option<f64>>>,
    /// The spread of that score over the seeds, km/m³ (most − least).
    pub spread_km_per_m3: Vec<Vec<Option<f64>>>,
    /// The best candidate under each variation (an index into `candidates`).
    pub best: Vec<Option<usize>>,
    /// The table as the page shows it: the header (`variation`, then each candidate).
    pub header: Vec<String>,
    /// The table's cells as text (the best of each row marked).
    pub cells: Vec<Vec<String>>,
    /// What it says, in words.
    pub findings: Vec<String>,
}

impl Robustness {
    /// The check from its points' results (`results[c * 7 + v]` for candidate `c`,
    /// variation `v`; None where not run), the candidates' study labels given.
    pub fn of(
        study: &'static str,
        candidates: Vec<String>,
        results: &[Option<PointResult>],
    ) -> Robustness {
        let at = |c: usize, v: usize| results.get(c * PER_CANDIDATE + v).and_then(Option::as_ref);
        let n = candidates.len();
        let mut variations = vec!["as designed".to_string()];
        variations.extend(VARIATIONS.iter().map(|(w, f)| {
            format!(
                "{w} {}{:.0} %",
                if *f < 1.0 { "−" } else { "+" },
                (f - 1.0).abs() * 100.0
            )
        }));
        let score = |r: Option<&PointResult>| {
            r.and_then(|r| r.best.as_ref())
                .map(|b| super::basis::score(&b.result))
        };
        let battery = results.iter().flatten().any(|r| r.battery);
        let spread = |r: Option<&PointResult>| {
            let k: Vec<f64> = r?.seeds.iter().filter_map(|s| s.km_per_m3).collect();
            (k.len() > 1).then(|| {
                k.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - k.iter().copied().fold(f64::INFINITY, f64::min)
            })
        };
        let km: Vec<Vec<Option<f64>>> = (0..PER_CANDIDATE)
            .map(|v| (0..n).map(|c| score(at(c, v))).collect())
            .collect();
        let spreads: Vec<Vec<Option<f64>>> = (0..PER_CANDIDATE)
            .map(|v| (0..n).map(|c| spread(at(c, v))).collect())
            .collect();
        let ranked = |v: usize| -> Vec<(usize, f64)> {
            let mut r: Vec<(usize, f64)> = km[v]
                .iter()
                .enumerate()
                .filter_map(|(c, x)| x.map(|x| (c, x)))
                .collect();
            r.sort_by(|a, b| b.1.total_cmp(&a.1));
            r
        };
        let best: Vec<Option<usize>> = (0..PER_CANDIDATE)
            .map(|v| ranked(v).first().map(|x| x.0))
            .collect();
        let mut header = vec!["variation".to_string()];
        header.extend(candidates.iter().map(|c| format!("{c}, km/m³")));
        let cells: Vec<Vec<String>> = (0..PER_CANDIDATE)
            .map(|v| {
                let mut row = vec![variations[v].clone()];
                row.extend((0..n).map(|c| match km[v][c] {
                    Some(x) if best[v] == Some(c) => format!("{} (best)", fig(x)),
                    Some(x) => fig(x),
                    None if at(c, v).is_some() => "no feasible strategy".into(),
                    None => "not run".into(),
                }));
                row
            })
            .collect();
        let mut findings = Vec::new();
        // Whether the best under a variation is ahead of the nominal best by more than the
        // wider of their seeds' spreads.
        let beyond = |v: usize, a: usize, b: usize| -> Option<bool> {
            let (x, y) = (km[v][a]?, km[v][b]?);
            let s = spreads[v][a]
                .unwrap_or(0.0)
                .max(spreads[v][b].unwrap_or(0.0));
            let known = spreads[v][a].is_some() || spreads[v][b].is_some();
            known.then_some((x - y).abs() > s)
        };
        match best[0] {
            None => findings.push("no candidate found a feasible strategy as designed".into()),
            Some(b0) => {
                let moves: Vec<(usize, usize)> = (1..PER_CANDIDATE)
                    .filter_map(|v| best[v].filter(|&b| b != b0).map(|b| (v, b)))
                    .collect();
                let lost: Vec<usize> = (1..PER_CANDIDATE)
                    .filter(|&v| km[v][b0].is_none() && best[v].is_some())
                    .collect();
                if moves.is_empty() {
                    findings.push(format!(
                        "{} stays the best under every variation (vehicle mass, rolling resistance and drag area C_D·A each 20 % lower and higher): the choice is robust",
                        candidates[b0]
                    ));
                } else {
                    let mut real = 0;
                    let words: Vec<String> = moves
                        .iter()
                        .map(|&(v, b)| {
                            let how = match beyond(v, b, b0) {
                                Some(true) => {
                                    real += 1;
                                    ", more than the search's spread".to_string()
                                }
                                Some(false) => format!(", {WITHIN_SPREAD}"),
                                None if km[v][b0].is_none() => {
                                    real += 1;
                                    String::new()
                                }
                                None => {
                                    real += 1;
                                    " (the spread is not known: one seed)".to_string()
                                }
                            };
                            let against = km[v][b0].map_or("no feasible strategy".into(), fig);
                            format!(
                                "with {} the best is {} ({} km/m³ against {against}{how})",
                                variations[v],
                                candidates[b],
                                km[v][b].map_or("–".into(), fig)
                            )
                        })
                        .collect();
                    findings.push(format!(
                        "{} is the best as designed and in {} of {} variations; {}",
                        candidates[b0],
                        VARIATIONS.len() - moves.len(),
                        VARIATIONS.len(),
                        words.join("; ")
                    ));
                    findings.push(if real == 0 {
                        "every move is within the search's spread: as far as the search can tell, the choice holds".into()
                    } else {
                        format!(
                            "the best moves in {real} of {} variations by more than the search can explain: the choice depends on those values, so measure them",
                            VARIATIONS.len()
                        )
                    });
                }
                if !lost.is_empty() {
                    let names: Vec<&str> = lost.iter().map(|&v| variations[v].as_str()).collect();
                    findings.push(format!(
                        "{} finds no feasible strategy with {}",
                        candidates[b0],
                        names.join(", ")
                    ));
                }
            }
        }
        let (header, findings) = if battery {
            let words = |v: Vec<String>| v.iter().map(|s| super::basis::battery_words(s)).collect();
            (words(header), words(findings))
        } else {
            (header, findings)
        };
        Robustness {
            study,
            candidates,
            variations,
            unit: if battery { "km_per_kwh" } else { "km_per_m3" },
            km_per_m3: km,
            spread_km_per_m3: spreads,
            best,
            header,
            cells,
            findings,
        }
    }

    /// As CSV: a `variation` column, then each candidate's score.
    pub fn to_csv(&self) -> String {
        let quote = |s: &str| format!("\"{}\"", s.replace('"', "'"));
        let mut s = String::from("variation");
        for c in &self.candidates {
            s.push(',');
            s.push_str(&quote(&format!("{c} {}", self.unit)));
        }
        s.push('\n');
        for (v, row) in self.km_per_m3.iter().enumerate() {
            s.push_str(&quote(&self.variations[v]));
            for x in row {
                s.push(',');
                if let Some(x) = x {
                    s.push_str(&x.to_string());
                }
            }
            s.push('\n');
        }
        s
    }
}
