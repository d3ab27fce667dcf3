//! The design studies of the seed's section 4, each a table whose columns carry units.
//! Every point re-optimises the strategy with the GA (the seed's method); a study that
//! re-simulates a fixed strategy says so in its `method`.
//!
//! A study is a list of [`Point`]s (a modified design and GA settings); [`run_point`]
//! optimises one, and [`Study::table`] assembles rows into a [`Table`]. Points are
//! independent, so the command line runs them in parallel and the page's worker one by
//! one; a subset can be run by index.

use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::{Best, GaSettings, Optimizer};
use crate::powertrain::Configuration;
use crate::sim::LapResult;
use crate::track::Track;
use serde::Serialize;

/// The studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Study {
    /// Number of active sections 3…8: hydrogen and power cycles (Figure 4.2).
    Sections,
    /// Motors × overall gear ratios 3:1…16:1 × both configurations (Figures 4.3, 4.4).
    Gear,
    /// What regeneration could return (§4.3.5).
    Regen,
    /// Mass, rolling resistance, DC-DC, supercapacitor efficiency, drag coefficient
    /// (Figures 4.8–4.12), as % change in hydrogen. `parameter_code` is 1 mass (kg),
    /// 2 rolling resistance, 3 DC-DC efficiency, 4 supercapacitor efficiency, 5 drag
    /// coefficient; `parameter_value` is in that parameter's unit (the row label names it).
    Sensitivity,
    /// The energy-loss breakdown of the optimum, as Sankey links (Figure 4.7).
    Breakdown,
    /// Supercapacitor extremes and sizing on the optimum (§4.3.6).
    Supercap,
    /// Traction check and one-wheel compensation drag on the optimum (§4.3.7).
    Traction,
    /// Hydrogen against the lap-time limit: the price of a safety margin.
    TimeLimit,
}

/// Every study name, as the command line spells it.
pub const STUDY_NAMES: &[&str] = &[
    "sections",
    "gear",
    "regen",
    "sensitivity",
    "breakdown",
    "supercap",
    "traction",
    "time-limit",
];

impl Study {
    /// By name (`sections`, `gear`, …).
    pub fn from_name(name: &str) -> Result<Study, DesignError> {
        Ok(match name {
            "sections" => Study::Sections,
            "gear" => Study::Gear,
            "regen" => Study::Regen,
            "sensitivity" => Study::Sensitivity,
            "breakdown" => Study::Breakdown,
            "supercap" => Study::Supercap,
            "traction" => Study::Traction,
            "time-limit" => Study::TimeLimit,
            other => {
                return Err(DesignError::Invalid {
                    field: "study".into(),
                    message: format!("`{other}`: the studies are {}", STUDY_NAMES.join(", ")),
                })
            }
        })
    }

    /// The points of this study for a base design.
    pub fn points(self, base: &Design, ga: &GaSettings) -> Vec<Point> {
        let p = |label: String,
                 design: Design,
                 ga: GaSettings,
                 params: Vec<(&'static str, f64)>| Point {
            label,
            design,
            ga,
            params,
        };
        match self {
            Study::Sections => (3..=8)
                .map(|n| {
                    p(
                        format!("{n} sections"),
                        base.clone(),
                        GaSettings {
                            sections: n,
                            ..ga.clone()
                        },
                        vec![("sections", n as f64)],
                    )
                })
                .collect(),
            Study::Gear => {
                let mut v = Vec::new();
                for m in crate::motor::catalogue() {
                    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
                        for ratio in 3..=16 {
                            let mut d = base.clone();
                            d.motor = crate::design::Component::Catalogue(m.id.clone());
                            d.powertrain.configuration = cfg;
                            d.transmission = crate::transmission::TransmissionSpec::single(
                                ratio as f64,
                                d.transmission
                                    .ratio_and_efficiency()
                                    .map(|x| x.1)
                                    .unwrap_or(0.873),
                                d.transmission.inertia_kgm2,
                            );
                            d.powertrain.bus_voltage_v = m.rated_voltage_v;
                            let cfg_code = if cfg == Configuration::FuelCellActive {
                                0.0
                            } else {
                                1.0
                            };
                            v.push(p(
                                format!("{} {} {ratio}:1", m.id, configuration_name(cfg)),
                                d,
                                ga.clone(),
                                vec![("gear_ratio", ratio as f64), ("hybrid", cfg_code)],
                            ));
                        }
                    }
                }
                v
            }
            Study::Regen => {
                let mut d = base.clone();
                d.powertrain.regeneration = true;
                vec![
                    p(
                        "mechanical braking".into(),
                        base.clone(),
                        ga.clone(),
                        vec![("regeneration", 0.0)],
                    ),
                    p(
                        "regenerative braking".into(),
                        d,
                        ga.clone(),
                        vec![("regeneration", 1.0)],
                    ),
                ]
            }
            Study::Sensitivity => {
                let mut v = vec![p("baseline".into(), base.clone(), ga.clone(), vec![])];
                let mut add =
                    |name: &'static str, values: &[f64], set: &dyn Fn(&mut Design, f64)| {
                        for &x in values {
                            let mut d = base.clone();
                            set(&mut d, x);
                            v.push(p(param_label(name, x), d, ga.clone(), vec![(name, x)]));
                        }
                    };
                add("vehicle_mass_kg", &[70.0, 85.0, 115.0, 135.0], &|d, x| {
                    d.vehicle.vehicle_mass_kg = x
                });
                add("rolling_resistance", &[0.0015, 0.003, 0.004], &|d, x| {
                    d.tyres.rolling_resistance = x
                });
                add("dcdc_efficiency", &[0.84, 0.87, 0.93, 0.96], &|d, x| {
                    d.powertrain.dcdc_efficiency = x
                });
                add("supercap_efficiency", &[0.80, 0.90, 0.98], &|d, x| {
                    d.powertrain.supercap_efficiency = x
                });
                add("drag_coefficient", &[0.14, 0.22, 0.26, 0.30], &|d, x| {
                    d.vehicle.drag_coefficient = x
                });
                v
            }
            Study::Breakdown | Study::Supercap | Study::Traction => {
                vec![p("optimum".into(), base.clone(), ga.clone(), vec![])]
            }
            // The design's limit scaled: 0.9 to 1.09 (the seed's 310 s against 322.5 s is
            // the 0.96 point).
            Study::TimeLimit => [0.90, 0.93, 0.96, 1.0, 1.04, 1.09]
                .iter()
                .map(|&f| (f * base.event.lap_time_limit_s * 10.0).round() / 10.0)
                .map(|t| {
                    let mut d = base.clone();
                    d.event.lap_time_limit_s = t;
                    p(
                        format!("limit {t} s"),
                        d,
                        ga.clone(),
                        vec![("lap_time_limit_s", t)],
                    )
                })
                .collect(),
        }
    }

    /// How the points were computed.
    pub fn method(self) -> &'static str {
        "each point re-optimised by the GA (strategy re-searched for the changed design)"
    }
}

/// One point of a study.
#[derive(Debug, Clone)]
pub struct Point {
    /// What it is.
    pub label: String,
    /// The design at this point.
    pub design: Design,
    /// GA settings.
    pub ga: GaSettings,
    /// The swept parameters and their values.
    pub params: Vec<(&'static str, f64)>,
}

/// The outcome of one point.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    /// The point's label.
    pub label: String,
    /// Swept parameters.
    pub params: Vec<(&'static str, f64)>,
    /// The optimum, or None if the GA found no feasible strategy.
    pub best: Option<Best>,
    /// GA evaluations used.
    pub evaluations: u64,
    /// Why no strategy can meet the lap-time limit at this point, when the fastest lap
    /// there can be ([`crate::Simulator::fastest_lap`]) rules it out (the point was then
    /// not searched).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub out_of_reach: Option<String>,
    /// The point's DP bound as a score, km/m³ (no strategy scores above it), when its
    /// search solved it and it holds as a true bound (not with regeneration or mid-lap
    /// stops).
    pub bound_km_per_m3: Option<f64>,
    /// How much more hydrogen the best strategy found uses than that bound, %: how far
    /// the search ended from the least any strategy could use.
    pub gap_to_bound_pct: Option<f64>,
}

/// What one point's search hands back (a pool worker sends these to the handle that
/// collects the study): its GA's best feasible genes (None if it found none), the laps
/// it took, and the DP bound it started from.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointSearch {
    /// The best feasible genes, if any.
    pub genes: Option<Vec<f64>>,
    /// GA laps.
    pub evaluations: u64,
    /// The point's DP bound on hydrogen per lap, J, when it was solved and is a true
    /// bound (none with regeneration or mid-lap stops, which its controls leave out).
    pub bound_hydrogen_j: Option<f64>,
}

/// A point whose best strategy uses more than this much more hydrogen than its bound
/// (%) is named in the study's findings: there the search, not the design, sets its
/// figure. Every case of the default design and both built-in tracks ends within 1 %.
pub const SEARCH_SHORT_PCT: f64 = 2.0;

/// Optimise one point.
pub fn run_point(point: &Point, track: &Track) -> Result<PointResult, Error> {
    point_result(point, track, &search_point(point, track)?)
}

/// The GA of one point: its best feasible genes (None if none was found), the laps it
/// took and the bound it started from. A worker sends these back; [`point_result`] turns
/// them into the point's result wherever it runs, so a study is the same whichever worker
/// ran which point.
///
/// The search is the one `mileage optimize` runs on the point's design: it starts from
/// the design's own DP bound (the default grid) and stops once converged, so a point
/// scores what optimising its design alone scores. A point whose bound cannot be solved
/// (no lap on the bound's grid meets the limit) is searched unseeded, over every planned
/// generation. A point whose [fastest lap there can be](crate::Simulator::fastest_lap)
/// misses the limit has no feasible strategy, and is not searched (0 laps), unless its GA
/// searches the powertrain too.
pub fn search_point(point: &Point, track: &Track) -> Result<PointSearch, Error> {
    let mut o = Optimizer::new(&point.design, track, point.ga.clone())?;
    let mut sim = crate::Simulator::new(&point.design, track)?;
    if fixed_powertrain(point) && sim.cannot_meet_time_limit().is_some() {
        return Ok(PointSearch::default());
    }
    let mut bound_hydrogen_j = None;
    if let Ok((b, mut physics)) =
        crate::optimize::bound::solve_keeping_physics(&mut sim, &Default::default())
    {
        o.seed_from_bound_with(&b, Some(&mut physics));
        // A bound of a GA that also searches the powertrain is the design's own
        // powertrain's, not one for every strategy the GA could find.
        bound_hydrogen_j = (b.exact && fixed_powertrain(point)).then_some(b.hydrogen_j);
    }
    let p = o.step(point.ga.generations);
    Ok(PointSearch {
        genes: o.best_genes().map(<[f64]>::to_vec),
        evaluations: p.evaluations,
        bound_hydrogen_j,
    })
}

/// Whether a point's GA keeps its design's gear ratio and motor (the fastest lap there can
/// be then speaks for every strategy it could find).
fn fixed_powertrain(point: &Point) -> bool {
    point.ga.gear_ratio.is_none() && point.ga.motors.is_empty()
}

/// A point's result from its search ([`search_point`]): the best genes' lap re-simulated
/// with the trace on a new evaluator of the point's design, and its gap to the bound.
pub fn point_result(
    point: &Point,
    track: &Track,
    search: &PointSearch,
) -> Result<PointResult, Error> {
    let (genes, evaluations) = (search.genes.as_deref(), search.evaluations);
    let out_of_reach = if genes.is_none() && fixed_powertrain(point) {
        let sim = crate::Simulator::new(&point.design, track)?;
        sim.cannot_meet_time_limit()
            .map(|f| crate::optimize::bound::no_lap_meets(sim.lap_time_limit_s(), &f).to_string())
    } else {
        None
    };
    let best = match genes {
        Some(g) => {
            let mut e = crate::optimize::Evaluator::for_design(&point.design, track, &point.ga)?;
            if g.len() != e.genome().len() {
                return Err(DesignError::OutOfRange {
                    field: format!("study point {:?}: genes", point.label),
                    value: g.len() as f64,
                    valid: format!("exactly {} genes", e.genome().len()),
                }
                .into());
            }
            Some(e.best(g))
        }
        None => None,
    };
    let bound = search
        .bound_hydrogen_j
        .filter(|h| h.is_finite() && *h > 0.0);
    let gap_to_bound_pct = bound
        .zip(best.as_ref())
        .map(|(h, b)| crate::optimize::bound::gap(b.result.energy_j.hydrogen, h, false).gap_pct);
    Ok(PointResult {
        label: point.label.clone(),
        params: point.params.clone(),
        best,
        evaluations,
        out_of_reach,
        bound_km_per_m3: bound.map(|h| {
            point
                .design
                .environment
                .hydrogen
                .scores(track.length_m, h)
                .km_per_m3
        }),
        gap_to_bound_pct,
    })
}

/// A study's table: columns named with units, rows of numbers (NaN where no feasible
/// optimum was found, written as an empty cell in CSV and null in JSON).
#[derive(Debug, Clone, Serialize)]
pub struct Table {
    /// Study name.
    pub study: &'static str,
    /// How the points were computed.
    pub method: &'static str,
    /// Column names, with units.
    pub columns: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<Option<f64>>>,
    /// Row labels.
    pub labels: Vec<String>,
    /// Observations computed from the rows (e.g. % per 10 kg), for the note and the page.
    pub findings: Vec<String>,
}

impl Table {
    /// As CSV (a `label` column first).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut s = String::from("label,");
        s.push_str(&self.columns.join(","));
        s.push('\n');
        for (l, r) in self.labels.iter().zip(&self.rows) {
            let _ = write!(s, "\"{}\"", l.replace('"', "'"));
            for x in r {
                match x {
                    Some(v) => {
                        let _ = write!(s, ",{v}");
                    }
                    None => s.push(','),
                }
            }
            s.push('\n');
        }
        s
    }
}

fn lap(r: &PointResult) -> Option<&LapResult> {
    r.best.as_ref().map(|b| &b.result)
}

fn g(r: &PointResult, f: impl Fn(&LapResult) -> f64) -> Option<f64> {
    lap(r).map(f)
}

impl Study {
    /// Name.
    pub fn name(self) -> &'static str {
        match self {
            Study::Sections => "sections",
            Study::Gear => "gear",
            Study::Regen => "regen",
            Study::Sensitivity => "sensitivity",
            Study::Breakdown => "breakdown",
            Study::Supercap => "supercap",
            Study::Traction => "traction",
            Study::TimeLimit => "time-limit",
        }
    }

    /// Assemble point results (in point order) into the table.
    pub fn table(self, results: &[PointResult]) -> Table {
        let h2 = |r: &PointResult| g(r, |l| l.hydrogen_kg * 1e3);
        let km = |r: &PointResult| g(r, |l| l.km_per_m3);
        let mut findings = Vec::new();
        let (columns, rows): (Vec<&str>, Vec<Vec<Option<f64>>>) = match self {
            Study::Sections => (
                vec![
                    "sections",
                    "hydrogen_g",
                    "km_per_m3",
                    "power_cycles",
                    "motor_sections",
                    "lap_time_s",
                ],
                results
                    .iter()
                    .map(|r| {
                        vec![
                            Some(r.params[0].1),
                            h2(r),
                            km(r),
                            g(r, |l| l.power_cycles as f64),
                            Some(r.params[0].1 - 1.0),
                            g(r, |l| l.lap_time_s),
                        ]
                    })
                    .collect(),
            ),
            Study::Gear => (
                vec![
                    "gear_ratio",
                    "hybrid",
                    "hydrogen_g",
                    "km_per_m3",
                    "motor_input_j",
                ],
                results
                    .iter()
                    .map(|r| {
                        vec![
                            Some(r.params[0].1),
                            Some(r.params[1].1),
                            h2(r),
                            km(r),
                            g(r, |l| l.energy_j.motor_input),
                        ]
                    })
                    .collect(),
            ),
            Study::Regen => {
                let rows: Vec<Vec<Option<f64>>> = results
                    .iter()
                    .map(|r| {
                        let ideal = g(r, |l| {
                            100.0 * l.energy_j.mechanical_braking / l.energy_j.motor_input.max(1e-9)
                        });
                        let regen = g(r, |l| {
                            100.0 * l.energy_j.regen_at_wheel / l.energy_j.motor_input.max(1e-9)
                        });
                        vec![
                            Some(r.params[0].1),
                            h2(r),
                            km(r),
                            g(r, |l| l.energy_j.mechanical_braking),
                            ideal,
                            regen,
                        ]
                    })
                    .collect();
                if let (Some(a), Some(b)) = (
                    rows.first().and_then(|r| r[1]),
                    rows.get(1).and_then(|r| r[1]),
                ) {
                    findings.push(format!(
                        "regenerative braking changes hydrogen by {:+.2} % (re-optimised)",
                        100.0 * (b - a) / a
                    ));
                }
                if let Some(s) = rows.first().and_then(|r| r[4]) {
                    findings.push(format!("an ideal regenerative brake would return at most {s:.2} % of the motor's input energy (the seed: under 3 %)"));
                }
                (
                    vec![
                        "regeneration",
                        "hydrogen_g",
                        "km_per_m3",
                        "mechanical_braking_j",
                        "ideal_regen_share_pct",
                        "regen_at_wheel_share_pct",
                    ],
                    rows,
                )
            }
            Study::Sensitivity => {
                let base = results.first().and_then(h2);
                // The same change in the bounds: the least hydrogen any strategy could
                // use, so free of the search's spread (hydrogen goes as 1 / score).
                let base_bound = results.first().and_then(|r| r.bound_km_per_m3);
                let rows: Vec<Vec<Option<f64>>> = results
                    .iter()
                    .map(|r| {
                        let (name_code, value) = r
                            .params
                            .first()
                            .map_or((0.0, f64::NAN), |(n, v)| (param_code(n), *v));
                        let change = match (h2(r), base) {
                            (Some(x), Some(b)) => Some(100.0 * (x - b) / b),
                            _ => None,
                        };
                        let bound_change = base_bound
                            .zip(r.bound_km_per_m3)
                            .map(|(b0, b)| 100.0 * (b0 / b - 1.0));
                        vec![
                            Some(name_code),
                            Some(value),
                            h2(r),
                            km(r),
                            change,
                            bound_change,
                        ]
                    })
                    .collect();
                (
                    vec![
                        "parameter_code",
                        "parameter_value",
                        "hydrogen_g",
                        "km_per_m3",
                        "hydrogen_change_pct",
                        "bound_change_pct",
                    ],
                    rows.into_iter()
                        .map(|r| r.into_iter().map(|x| x.filter(|v| v.is_finite())).collect())
                        .collect(),
                )
            }
            Study::Breakdown => {
                let mut rows = Vec::new();
                let mut labels = Vec::new();
                if let Some(l) = results.first().and_then(lap) {
                    let e = &l.energy_j;
                    let links = sankey_links(e);
                    for (from, to, j) in links {
                        labels.push(format!("{from} → {to}"));
                        rows.push(vec![Some(j), Some(100.0 * j / e.hydrogen)]);
                    }
                    let road = [
                        ("aero", e.aero),
                        ("rolling", e.rolling),
                        ("cornering", e.cornering),
                        ("mechanical braking", e.mechanical_braking),
                    ];
                    if let Some((name, _)) = road.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
                        findings.push(format!("largest loss at the wheel: {name}"));
                    }
                    findings.push(format!(
                        "cornering is {:.1} % of tyre drag (rolling + cornering; the seed: ≈11 %)",
                        100.0 * e.cornering / (e.cornering + e.rolling)
                    ));
                    let columns = vec!["energy_j".into(), "share_of_hydrogen_pct".into()];
                    findings.extend(row_findings(self, &columns, &rows, &labels));
                    return Table {
                        study: self.name(),
                        method: self.method(),
                        columns,
                        rows,
                        labels,
                        findings,
                    };
                }
                (vec!["energy_j", "share_of_hydrogen_pct"], rows)
            }
            Study::Supercap => (
                vec![
                    "supercap_max_j",
                    "supercap_min_j",
                    "required_capacity_j",
                    "required_capacitance_f",
                    "fuel_cell_power_w",
                ],
                results
                    .iter()
                    .map(|r| {
                        vec![
                            g(r, |l| l.supercap.max_j),
                            g(r, |l| l.supercap.min_j),
                            g(r, |l| l.supercap.required_capacity_j),
                            g(r, |l| l.supercap.required_capacitance_f),
                            g(r, |l| l.fuel_cell_power_w),
                        ]
                    })
                    .collect(),
            ),
            Study::Traction => {
                let rows: Vec<Vec<Option<f64>>> = results
                    .iter()
                    .map(|r| {
                        vec![
                            g(r, |l| l.traction.peak_tractive_n),
                            g(r, |l| l.traction.peak_at_m),
                            g(r, |l| l.traction.available_dry_n),
                            g(r, |l| l.traction.available_wet_n),
                            g(r, |l| {
                                100.0 * l.energy_j.compensation / l.energy_j.motor_input
                            }),
                        ]
                    })
                    .collect();
                if let Some(c) = rows.first().and_then(|r| r[4]) {
                    findings.push(format!("one-driven-wheel compensation drag costs {c:.3} % of motor energy (the seed: below 0.06 %)"));
                }
                (
                    vec![
                        "peak_tractive_n",
                        "peak_at_m",
                        "available_dry_n",
                        "available_wet_n",
                        "compensation_share_of_motor_pct",
                    ],
                    rows,
                )
            }
            Study::TimeLimit => (
                vec!["lap_time_limit_s", "hydrogen_g", "km_per_m3", "lap_time_s"],
                results
                    .iter()
                    .map(|r| vec![Some(r.params[0].1), h2(r), km(r), g(r, |l| l.lap_time_s)])
                    .collect(),
            ),
        };
        let mut columns: Vec<String> = columns.into_iter().map(str::to_string).collect();
        let mut rows = rows;
        let labels: Vec<String> = results.iter().map(|r| r.label.clone()).collect();
        findings.extend(row_findings(self, &columns, &rows, &labels));
        // Each point's bound and how far its search ended from it, after the study's own
        // columns (one row per point in every study that reaches here).
        if rows.len() == results.len() {
            columns.extend(["bound_km_per_m3".into(), "gap_to_bound_pct".into()]);
            for (row, r) in rows.iter_mut().zip(results) {
                row.extend([r.bound_km_per_m3, r.gap_to_bound_pct]);
            }
            // In the sections study the points differ in the strategy's own form, which the
            // one bound of the design does not: a point far above it is the section count's
            // answer, not a search that fell short.
            if self != Study::Sections {
                findings.extend(search_short(results));
            }
        }
        let out: Vec<&PointResult> = results
            .iter()
            .filter(|r| r.out_of_reach.is_some())
            .collect();
        if let Some(first) = out.first() {
            findings.push(format!(
                "{} of them cannot meet the lap-time limit with any strategy, and were not searched; {}: {}",
                out.len(),
                first.label,
                first.out_of_reach.as_deref().unwrap_or_default()
            ));
        }
        Table {
            study: self.name(),
            method: self.method(),
            columns,
            rows,
            labels,
            findings,
        }
    }
}

/// The findings on points where the search, not the design, sets the figure: those whose
/// best ended more than [`SEARCH_SHORT_PCT`] above their bound (how many, and the
/// farthest), and those with a bound but no feasible strategy found.
fn search_short(results: &[PointResult]) -> Vec<String> {
    let mut out = Vec::new();
    let short: Vec<(&PointResult, f64)> = results
        .iter()
        .filter_map(|r| r.gap_to_bound_pct.map(|g| (r, g)))
        .filter(|(_, g)| *g > SEARCH_SHORT_PCT)
        .collect();
    if let Some((worst, gap)) = short.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
        out.push(format!(
            "at {} of them the best strategy found uses more than {SEARCH_SHORT_PCT} % more hydrogen than the least any strategy could (the most: {}, {gap:.1} % over a bound of {} km/m³): there the search with these sections, not the design, sets the figure, so compare those points with care",
            short.len(),
            worst.label,
            worst.bound_km_per_m3.map_or("–".into(), |k| format!("{k:.1}")),
        ));
    }
    let unsolved: Vec<&PointResult> = results
        .iter()
        .filter(|r| r.best.is_none() && r.bound_km_per_m3.is_some())
        .collect();
    if let Some(top) = unsolved
        .iter()
        .filter_map(|r| r.bound_km_per_m3)
        .max_by(f64::total_cmp)
    {
        let names: Vec<&str> = unsolved.iter().map(|r| r.label.as_str()).collect();
        out.push(format!(
            "at {} of them ({}) the bound still allows up to {top:.1} km/m³ (its DP finds a lap within the time limit) but the search with these sections found no valid strategy: the design is not ruled out there",
            unsolved.len(),
            names.join(", ")
        ));
    }
    out
}

/// A configuration as people say it (`fuel cell active`, `parallel hybrid`).
pub fn configuration_name(c: Configuration) -> &'static str {
    match c {
        Configuration::FuelCellActive => "fuel cell active",
        Configuration::ParallelHybrid => "parallel hybrid",
    }
}

/// A sensitivity point's label in words and the units people use
/// (`vehicle mass 70 kg`, `DC-DC efficiency 84 %`).
pub fn param_label(name: &str, value: f64) -> String {
    let pct = |v: f64| format!("{:.0} %", v * 100.0);
    match name {
        "vehicle_mass_kg" => format!("vehicle mass {value} kg"),
        "rolling_resistance" => format!("rolling resistance {value}"),
        "dcdc_efficiency" => format!("DC-DC efficiency {}", pct(value)),
        "supercap_efficiency" => format!("supercapacitor efficiency {}", pct(value)),
        "drag_coefficient" => format!("drag coefficient {value}"),
        other => format!("{} {value}", other.replace('_', " ")),
    }
}

/// Points of a sections study whose hydrogen is within this many percent of the least
/// are named as equal: about the GA's spread from seed to seed (its gap to the bound over
/// five seeds spans 0.1 % on the default lap and up to 0.6 % on Silesia).
pub const NEAR_PCT: f64 = 0.5;

/// A number to three significant figures or so, for findings.
fn num(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// The findings a study's rows support, in words (the ones [`Study::table`] adds to
/// what it finds on the laps themselves): the best point, the largest effect, what the
/// lap needs, and which points found no feasible strategy. Every study gets at least one
/// line; a table of infeasible points says so.
pub fn row_findings(
    study: Study,
    columns: &[String],
    rows: &[Vec<Option<f64>>],
    labels: &[String],
) -> Vec<String> {
    let col = |n: &str| columns.iter().position(|c| c == n);
    let at = |r: &Vec<Option<f64>>, c: Option<usize>| c.and_then(|c| r.get(c).copied().flatten());
    let label = |i: usize| labels.get(i).map_or("", String::as_str);
    let h2 = col("hydrogen_g");
    let km = col("km_per_m3");
    let mut out = Vec::new();
    // The point that uses least hydrogen (`None` when none is feasible).
    let best = |c: Option<usize>| {
        rows.iter()
            .enumerate()
            .filter_map(|(i, r)| at(r, c).map(|v| (i, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    };
    match study {
        Study::Sections => {
            if let Some((i, g)) = best(h2) {
                let cycles = at(&rows[i], col("power_cycles"));
                out.push(format!(
                    "least hydrogen with {}: {} g per lap ({} km/m³){}",
                    label(i),
                    num(g),
                    at(&rows[i], km).map_or("–".into(), num),
                    cycles.map_or(String::new(), |c| format!(
                        ", {c:.0} fuel-cell power cycles"
                    ))
                ));
                // Points this close are equal as far as the search can tell: name them,
                // and which of them switches the fuel cell least (the paper's reason for
                // four sections).
                let near: Vec<usize> = rows
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| at(r, h2).is_some_and(|v| v <= g * (1.0 + NEAR_PCT / 100.0)))
                    .map(|(i, _)| i)
                    .collect();
                if near.len() > 1 {
                    let names: Vec<&str> = near.iter().map(|&i| label(i)).collect();
                    let fewest = near
                        .iter()
                        .filter_map(|&i| at(&rows[i], col("power_cycles")).map(|c| (i, c)))
                        .min_by(|a, b| a.1.total_cmp(&b.1));
                    out.push(format!(
                        "within {NEAR_PCT} % of the least, about the search's spread from seed to seed: {}{}",
                        names.join(", "),
                        fewest.map_or(String::new(), |(i, c)| format!(
                            "; the fewest fuel-cell power cycles among them: {} ({c:.0})",
                            label(i)
                        ))
                    ));
                }
            }
        }
        Study::Gear => {
            // The best ratio per motor and configuration, best first.
            let mut groups: Vec<(String, usize, f64)> = Vec::new();
            for (i, r) in rows.iter().enumerate() {
                let Some(v) = at(r, km) else { continue };
                let key = label(i)
                    .rsplit_once(' ')
                    .map_or(label(i), |(a, _)| a)
                    .to_string();
                match groups.iter_mut().find(|g| g.0 == key) {
                    Some(g) if v > g.2 => *g = (key, i, v),
                    Some(_) => {}
                    None => groups.push((key, i, v)),
                }
            }
            groups.sort_by(|a, b| b.2.total_cmp(&a.2));
            if let Some((_, i, v)) = groups.first() {
                out.push(format!("best: {} with {} km/m³", label(*i), num(*v)));
            }
            for (k, i, v) in groups.iter().skip(1) {
                let ratio = label(*i).rsplit_once(' ').map_or("", |(_, r)| r);
                out.push(format!("{k}: best at {ratio}, {} km/m³", num(*v)));
            }
        }
        Study::Sensitivity => {
            let change = col("hydrogen_change_pct");
            let biggest = rows
                .iter()
                .enumerate()
                .filter(|(i, _)| label(*i) != "baseline")
                .filter_map(|(i, r)| at(r, change).map(|v| (i, v)))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            if let Some((i, v)) = biggest {
                out.push(format!(
                    "largest effect: {} changes hydrogen by {v:+.1} % from the baseline",
                    label(i)
                ));
            }
            if let Some(b) = rows.first().and_then(|r| at(r, h2)) {
                out.push(format!("baseline: {} g of hydrogen per lap", num(b)));
            }
        }
        Study::TimeLimit => {
            let limit = col("lap_time_limit_s");
            let feasible: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|r| Some((at(r, limit)?, at(r, h2)?)))
                .collect();
            if let (Some(a), Some(b)) = (feasible.first(), feasible.last()) {
                if feasible.len() > 1 {
                    out.push(format!(
                        "from a {} s to a {} s limit, hydrogen goes from {} g to {} g per lap ({:+.1} %)",
                        num(a.0),
                        num(b.0),
                        num(a.1),
                        num(b.1),
                        100.0 * (b.1 - a.1) / a.1
                    ));
                }
            }
        }
        Study::Supercap => {
            let cap = rows.first().and_then(|r| at(r, col("required_capacity_j")));
            let farad = rows
                .first()
                .and_then(|r| at(r, col("required_capacitance_f")));
            if cap.is_some_and(|j| j.abs() < 1e-6) {
                out.push("the supercapacitor is never charged or drawn on in this lap (the fuel cell supplies the motor directly): it needs no storage".to_string());
            } else if let (Some(j), Some(f)) = (cap, farad) {
                out.push(format!(
                    "the lap needs {} J of usable storage: a supercapacitor of at least {} F",
                    num(j),
                    num(f)
                ));
            }
            if let Some(w) = rows
                .first()
                .and_then(|r| at(r, col("fuel_cell_power_w")))
                .filter(|w| *w > 0.0)
            {
                out.push(format!("the fuel cell runs at {} W while on", num(w)));
            }
        }
        Study::Regen => {
            if let Some((i, g)) = best(h2) {
                out.push(format!(
                    "least hydrogen with {}: {} g per lap",
                    label(i),
                    num(g)
                ));
            }
        }
        Study::Traction => {
            let c = |n: &str| rows.first().and_then(|r| at(r, col(n)));
            if let (Some(peak), Some(wet)) = (c("peak_tractive_n"), c("available_wet_n")) {
                out.push(format!(
                    "peak tractive force {} N against {} N available on a wet road: {}",
                    num(peak),
                    num(wet),
                    if peak <= wet {
                        "no wheel spin"
                    } else {
                        "the wheel would spin"
                    }
                ));
            }
        }
        Study::Breakdown => {
            if let (Some(i), Some(share)) = (
                labels.iter().position(|l| l == "hydrogen → fuel-cell loss"),
                col("share_of_hydrogen_pct"),
            ) {
                if let Some(v) = at(&rows[i], Some(share)) {
                    out.push(format!(
                        "the fuel cell loses {v:.1} % of the hydrogen's energy"
                    ));
                }
            }
        }
    }
    // Infeasible points, by name (they are drawn as such, not left out).
    let score = h2.or(km).or_else(|| col("energy_j"));
    let missing: Vec<&str> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| score.is_some() && at(r, score).is_none())
        .map(|(i, _)| label(i))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().copied().take(6).collect();
        out.push(format!(
            "{} of {} points found no feasible strategy: {}{}",
            missing.len(),
            rows.len(),
            shown.join(", "),
            if missing.len() > shown.len() {
                ", …"
            } else {
                ""
            }
        ));
    }
    if out.is_empty() {
        out.push(if rows.is_empty() {
            "no point has been run".to_string()
        } else {
            "no feasible strategy found at any point".to_string()
        });
    }
    out
}

/// Numeric code of a sensitivity parameter (the label column names it).
fn param_code(name: &str) -> f64 {
    match name {
        "vehicle_mass_kg" => 1.0,
        "rolling_resistance" => 2.0,
        "dcdc_efficiency" => 3.0,
        "supercap_efficiency" => 4.0,
        "drag_coefficient" => 5.0,
        _ => 0.0,
    }
}

/// Run points by index on this thread (the command line splits the indices across
/// threads; the page's worker calls this one point at a time).
pub fn run_points(
    points: &[Point],
    indices: &[usize],
    track: &Track,
) -> Result<Vec<PointResult>, Error> {
    indices
        .iter()
        .map(|&i| {
            let p = points.get(i).ok_or_else(|| DesignError::OutOfRange {
                field: "study point".into(),
                value: i as f64,
                valid: format!("0..{}", points.len()),
            })?;
            run_point(p, track)
        })
        .collect()
}

/// A lap's energy as Sankey links (from, to, J): hydrogen through the fuel cell, the
/// converters and the supercapacitor, the motor and the transmission to the wheel, and
/// there into each resistance (the seed's Figure 4.7).
pub fn sankey_links(e: &crate::sim::EnergyLedger) -> Vec<(&'static str, &'static str, f64)> {
    let shaft = e.motor_input - e.motor_loss;
    let wheel = shaft - e.transmission_loss;
    vec![
        ("hydrogen", "fuel-cell loss", e.fuel_cell_loss),
        (
            "hydrogen",
            "fuel-cell output",
            e.hydrogen - e.fuel_cell_loss,
        ),
        ("fuel-cell output", "DC-DC loss", e.dcdc_loss),
        ("fuel-cell output", "supercapacitor loss", e.supercap_loss),
        ("fuel-cell output", "motor input", e.motor_input),
        ("motor input", "motor loss", e.motor_loss),
        ("motor input", "transmission loss", e.transmission_loss),
        ("motor input", "wheel", wheel),
        ("wheel", "aerodynamic drag", e.aero),
        ("wheel", "rolling resistance", e.rolling),
        ("wheel", "cornering drag", e.cornering),
        ("wheel", "compensation drag", e.compensation),
        ("wheel", "mechanical braking", e.mechanical_braking),
        ("wheel", "grade (net)", e.grade),
        ("wheel", "rotor freewheel", e.rotor_freewheel),
    ]
}

/// The page's progress line for a study: how many points are done and which are running
/// (by their labels), e.g. "3 of 11 points done · running point 4 of 11: mass 115 kg".
pub fn progress_text(done: usize, total: usize, running: &[(usize, &str)]) -> String {
    let mut s = format!("{done} of {total} points done");
    for (k, (i, label)) in running.iter().enumerate() {
        s.push_str(if k == 0 { " · running " } else { ", " });
        s.push_str(&format!("point {} of {total}: {label}", i + 1));
    }
    if done == total {
        s.push_str(" · finished");
    }
    s
}
