//! A study's table: its columns with units, its rows, its labels and the findings they
//! support, assembled from each study's own part ([`super::StudyDef`]) with what every
//! study adds: the range of its figures over each point's seeds (`…_min`, `…_max`, and
//! each seed's score in JSON), each point's bound and gap, the search's spread, the points
//! where the search fell short, the points out of reach and the points with no feasible
//! strategy. As CSV for export.

use super::basis::{battery_column, battery_words};
use super::spread::{fig, max_column, min_column};
use super::{
    BarItems, CurrentMark, Extension, PlotSpec, PointResult, Rows, Study, SEARCH_SHORT_PCT,
};
use crate::strategy::Strategy;
use serde::Serialize;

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
    /// Seeds each point was searched from (0 for results made without seeds).
    pub seeds: usize,
    /// Each point's seeds and best strategy, in point order (one per point also where the
    /// rows are not points, as in the breakdown's energy links).
    pub points: Vec<PointSeeds>,
    /// The design's own value, as the chart marks it.
    pub current: Option<CurrentMark>,
    /// An offer to sweep further, when a best point lies on the edge of the range.
    pub extension: Option<Extension>,
    /// The points (indices in the study) the robustness check re-runs: the three best.
    pub best_points: Vec<usize>,
    /// Whether a row's point can be written into the design ("Use this point").
    pub usable: bool,
}

/// One point's searches as the table keeps them: its index in the study, its label,
/// each seed's figures and the best strategy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSeeds {
    /// The point's index in the study.
    pub index: usize,
    /// Its label.
    pub label: String,
    /// Each seed's search, in seed order.
    pub seeds: Vec<SeedValue>,
    /// The best seed's strategy (None if no seed found a feasible one).
    pub strategy: Option<Strategy>,
}

/// One seed's search of a point, as the table keeps it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedValue {
    /// The GA's random seed.
    pub seed: u64,
    /// GA laps it took.
    pub evaluations: u64,
    /// Its best's hydrogen per lap, g (None: no feasible strategy; a battery car: its
    /// joulemeter's energy, Wh).
    pub hydrogen_g: Option<f64>,
    /// Its best's score, km/m³ (a battery car: km/kWh).
    pub km_per_m3: Option<f64>,
}

/// Each row's least and most of a column over its seeds.
type Ranges = Vec<Option<(f64, f64)>>;

/// The columns whose range over the seeds every table with them carries: the scores.
const SCORES: [&str; 2] = ["hydrogen_g", "km_per_m3"];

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

/// The columns a study's chart draws on its value axis.
pub(crate) fn plotted(spec: PlotSpec) -> Vec<&'static str> {
    match spec {
        PlotSpec::Lines(l) => vec![l.y],
        PlotSpec::Panels(a, b) => vec![a.y, b.y],
        PlotSpec::Bars { items, .. } => match items {
            BarItems::EachRow { column, .. } => vec![column],
            BarItems::FirstRow(list) => list.iter().map(|(_, c)| *c).collect(),
        },
        PlotSpec::Sankey { .. } => Vec::new(),
        PlotSpec::Polar(p) => vec![p.optimised, p.kept],
    }
}

impl Study {
    /// Assemble point results (in point order; point `k` the study's `k`-th) into the
    /// table.
    pub fn table(self, results: &[PointResult]) -> Table {
        let indices: Vec<usize> = (0..results.len()).collect();
        self.table_of(results, &indices)
    }

    /// Assemble point results into the table, `indices` saying which point of the study
    /// each result is.
    pub(crate) fn table_of(self, results: &[PointResult], indices: &[usize]) -> Table {
        let mut t = self.table_in_hydrogen_names(results, indices);
        if results.iter().any(|r| r.battery) {
            t.columns = t.columns.iter().map(|c| battery_column(c)).collect();
            t.findings = t.findings.iter().map(|f| battery_words(f)).collect();
        }
        t
    }

    /// [`Study::table_of`] with every column and finding named for hydrogen (a battery
    /// car's figures, Wh and km/kWh, under those names until `table_of` renames them).
    fn table_in_hydrogen_names(self, results: &[PointResult], indices: &[usize]) -> Table {
        let body = (self.def().table)(results);
        let seeds = results.iter().map(|r| r.seeds.len()).max().unwrap_or(0);
        let mut findings = body.findings;
        let mut columns: Vec<String> = body.columns.iter().map(|c| c.to_string()).collect();
        let mut rows = body.rows;
        let points = results
            .iter()
            .zip(indices)
            .map(|(r, &index)| PointSeeds {
                index,
                label: r.label.clone(),
                seeds: r
                    .seeds
                    .iter()
                    .map(|s| SeedValue {
                        seed: s.seed,
                        evaluations: s.evaluations,
                        hydrogen_g: s.hydrogen_g,
                        km_per_m3: s.km_per_m3,
                    })
                    .collect(),
                strategy: r.best.as_ref().map(|b| b.strategy.clone()),
            })
            .collect();
        let table = |columns, rows, labels, findings| Table {
            study: self.name(),
            method: self.method(),
            columns,
            rows,
            labels,
            findings,
            seeds,
            points,
            current: None,
            extension: None,
            best_points: Vec::new(),
            usable: false,
        };
        if let Some(labels) = body.labels {
            let t = Rows {
                columns: &columns,
                rows: &rows,
                labels: &labels,
                seeds,
            };
            findings.extend(findings_for(self, &t));
            findings.extend(seed_findings(results, seeds));
            return table(columns, rows, labels, findings);
        }
        let labels: Vec<String> = results.iter().map(|r| r.label.clone()).collect();
        let by_point = rows.len() == results.len();
        // The range of the scores and the charted figures over each point's seeds.
        if by_point && seeds > 0 {
            for (name, ranges) in self.seed_ranges(results, &body.columns) {
                columns.extend([min_column(name), max_column(name)]);
                for (row, r) in rows.iter_mut().zip(ranges) {
                    row.extend([r.map(|x| x.0), r.map(|x| x.1)]);
                }
            }
        }
        let t = Rows {
            columns: &columns,
            rows: &rows,
            labels: &labels,
            seeds,
        };
        findings.extend(findings_for(self, &t));
        findings.extend(seed_findings(results, seeds));
        // Each point's bound and how far its search ended from it, after the study's own
        // columns (one row per point in every study that reaches here).
        if by_point {
            columns.extend([
                "bound_km_per_m3".into(),
                "gap_to_bound_pct".into(),
                "floor_km_per_m3".into(),
            ]);
            for (row, r) in rows.iter_mut().zip(results) {
                row.extend([r.bound_km_per_m3, r.gap_to_bound_pct, r.floor_km_per_m3]);
            }
            findings.extend(above_estimate(&Rows {
                columns: &columns,
                rows: &rows,
                labels: &labels,
                seeds,
            }));
            findings.extend(floor_findings(results));
            findings.extend(refined(results));
            if self.def().search_short {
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
        table(columns, rows, labels, findings)
    }

    /// For each score and charted column of the study's own (in its order), each point's
    /// least and most over its seeds: the study's table made with that point's optimum
    /// replaced by each seed's in turn (the other points at their best), so a figure that
    /// depends on another point (the sensitivity's change from the baseline) is that of
    /// this point's seed against the other's best.
    fn seed_ranges(
        self,
        results: &[PointResult],
        columns: &[&'static str],
    ) -> Vec<(&'static str, Ranges)> {
        let charted = plotted(self.plot());
        let wanted: Vec<(usize, &'static str)> = columns
            .iter()
            .enumerate()
            .filter(|(_, c)| SCORES.contains(c) || charted.contains(c))
            .map(|(i, c)| (i, *c))
            .collect();
        let mut light: Vec<PointResult> = results
            .iter()
            .map(|r| PointResult {
                label: r.label.clone(),
                params: r.params.clone(),
                best: r.best.clone().map(|mut b| {
                    b.result.trace = None;
                    b
                }),
                evaluations: r.evaluations,
                out_of_reach: r.out_of_reach.clone(),
                bound_km_per_m3: r.bound_km_per_m3,
                gap_to_bound_pct: r.gap_to_bound_pct,
                bound_refined: r.bound_refined,
                floor_km_per_m3: r.floor_km_per_m3,
                seeds: Vec::new(),
                own: r.own,
                battery: r.battery,
            })
            .collect();
        let mut out: Vec<Vec<Option<(f64, f64)>>> = vec![vec![None; results.len()]; wanted.len()];
        for (i, r) in results.iter().enumerate() {
            for s in &r.seeds {
                let mut seed_best = s.best.clone();
                std::mem::swap(&mut light[i].best, &mut seed_best);
                let body = (self.def().table)(&light);
                std::mem::swap(&mut light[i].best, &mut seed_best);
                let Some(row) = body.rows.get(i) else {
                    continue;
                };
                for (k, &(c, _)) in wanted.iter().enumerate() {
                    if let Some(v) = row.get(c).copied().flatten().filter(|v| v.is_finite()) {
                        let e = out[k][i].get_or_insert((v, v));
                        *e = (e.0.min(v), e.1.max(v));
                    }
                }
            }
        }
        wanted.into_iter().map(|(_, c)| c).zip(out).collect()
    }
}

/// What the seeds say about the search: how far apart the searches of a point ended
/// (the widest and the median over the points), or that one seed cannot tell.
fn seed_findings(results: &[PointResult], seeds: usize) -> Vec<String> {
    if seeds == 0 {
        return Vec::new();
    }
    if seeds == 1 {
        return vec!["each point was searched from one random seed, so the search's spread is not known: search from three seeds or more to see it".into()];
    }
    // Per point with two seeds or more that found a strategy: its hydrogen's range, %.
    let spreads: Vec<(&PointResult, f64, f64, f64)> = results
        .iter()
        .filter_map(|r| {
            let h: Vec<f64> = r.seeds.iter().filter_map(|s| s.hydrogen_g).collect();
            if h.len() < 2 {
                return None;
            }
            let lo = h.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = h.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            Some((r, lo, hi, 100.0 * (hi - lo) / lo))
        })
        .collect();
    let first = results
        .iter()
        .find_map(|r| r.seeds.first())
        .map_or(0, |s| s.seed);
    let each = format!(
        "the best of {seeds} searches from different random seeds (the GA's seeds {first}–{})",
        first + seeds as u64 - 1
    );
    let Some(widest) = spreads.iter().max_by(|a, b| a.3.total_cmp(&b.3)) else {
        return vec![format!("each point is {each}")];
    };
    if results.len() == 1 {
        return vec![format!(
            "the optimum is {each}; their hydrogen spans {}–{} g per lap ({:.2} %), the search's spread",
            fig(widest.1),
            fig(widest.2),
            widest.3
        )];
    }
    let mut pct: Vec<f64> = spreads.iter().map(|s| s.3).collect();
    pct.sort_by(f64::total_cmp);
    let median = pct[pct.len() / 2];
    vec![format!(
        "each point is {each}; their hydrogen differs by up to {:.2} % ({}) and by {median:.2} % at the median point: a difference smaller than a point's spread is the search's, not the design's",
        widest.3, widest.0.label
    )]
}

/// The proven floors in one finding: how far the points' best sit below the most any lap
/// could score there, and — which would be a fault in the model — any point above it.
fn floor_findings(results: &[PointResult]) -> Vec<String> {
    let pairs: Vec<(&PointResult, f64, f64)> = results
        .iter()
        .filter_map(|r| {
            Some((
                r,
                super::basis::score(&r.best.as_ref()?.result),
                r.floor_km_per_m3?,
            ))
        })
        .filter(|(_, s, f)| *s > 0.0 && *f > 0.0)
        .collect();
    if pairs.is_empty() {
        return Vec::new();
    }
    if let Some((r, s, f)) = pairs.iter().find(|(_, s, f)| s > f) {
        return vec![format!(
            "{} scores {s:.1} km/m³, above its proven floor's {f:.1}: the floor is proven for the model, so this is a fault in the studio; please report it with the design",
            r.label
        )];
    }
    let share: Vec<f64> = pairs.iter().map(|(_, s, f)| 100.0 * s / f).collect();
    let lo = share.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = share.iter().cloned().fold(0.0, f64::max);
    let range = if hi.round() == lo.round() {
        format!("{lo:.0} %")
    } else {
        format!("{lo:.0}–{hi:.0} %")
    };
    let each = if pairs.len() == 1 {
        "the best scores"
    } else {
        "every point's best scores"
    };
    vec![format!(
        "{each} {range} of the most its proven floor allows (the floor column: no valid lap there can score more): the floor always holds but is loose, so judge the search by the DP estimate"
    )]
}

/// Points above the DP's figure, in one finding: it is the optimum on its grid, an
/// estimate, and a continuous strategy can beat it
/// (docs/model.md#the-dp-bound-is-an-estimate). None for rows without the gap column.
fn above_estimate(t: &Rows) -> Option<String> {
    let gap = t.col("gap_to_bound_pct");
    let above: Vec<(usize, f64)> = (0..t.rows.len())
        .filter_map(|i| t.at(i, gap).filter(|g| *g < 0.0).map(|g| (i, -g)))
        .collect();
    let &(worst, by) = above.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    Some(format!(
        "{} of {} points score above their DP estimate, {} by the most ({by:.2} %): the estimate is the optimum on the DP's grid, not a proven bound",
        above.len(),
        t.rows.len(),
        t.label(worst)
    ))
}

/// The points whose DP estimate was solved again on a finer grid because their search
/// beat the first one, in one finding (none when there are none).
fn refined(results: &[PointResult]) -> Option<String> {
    let names: Vec<&str> = results
        .iter()
        .filter(|r| r.bound_refined)
        .map(|r| r.label.as_str())
        .collect();
    (!names.is_empty()).then(|| {
        format!(
            "at {} of them ({}) the best strategy used less than the DP's first estimate, so the estimate was solved again with half its speed and current steps: their bound and gap are from that finer grid",
            names.len(),
            names.join(", ")
        )
    })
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

/// The findings a study's rows support, in words (the ones [`Study::table`] adds to
/// what it finds on the laps themselves): the study's own (the best point, the largest
/// effect, what the lap needs), then which points found no feasible strategy. Every study
/// gets at least one line; a table of infeasible points says so. The seeds' ranges are
/// read from the `…_min` and `…_max` columns when the table has them.
pub fn row_findings(
    study: Study,
    columns: &[String],
    rows: &[Vec<Option<f64>>],
    labels: &[String],
) -> Vec<String> {
    let f = findings_for(
        study,
        &Rows {
            columns,
            rows,
            labels,
            seeds: 0,
        },
    );
    if super::basis::is_battery_table(columns) {
        f.iter().map(|x| battery_words(x)).collect()
    } else {
        f
    }
}

/// [`row_findings`] of rows that know their seeds.
fn findings_for(study: Study, t: &Rows) -> Vec<String> {
    let mut out = (study.def().findings)(t);
    // Infeasible points, by name (they are drawn as such, not left out).
    let score = t
        .col("hydrogen_g")
        .or(t.col("km_per_m3"))
        .or_else(|| t.col("energy_j"));
    let missing: Vec<&str> = (0..t.rows.len())
        .filter(|&i| score.is_some() && t.at(i, score).is_none())
        .map(|i| t.label(i))
        .collect();
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().copied().take(6).collect();
        out.push(format!(
            "{} of {} points found no feasible strategy: {}{}",
            missing.len(),
            t.rows.len(),
            shown.join(", "),
            if missing.len() > shown.len() {
                ", …"
            } else {
                ""
            }
        ));
    }
    out.extend(above_estimate(t));
    if out.is_empty() {
        out.push(if t.rows.is_empty() {
            "no point has been run".to_string()
        } else {
            "no feasible strategy found at any point".to_string()
        });
    }
    out
}
