//! The design studies of the seed's section 4, each a table whose columns carry units.
//! Every point re-optimises the strategy with the GA (the seed's method); a study that
//! re-simulates a fixed strategy says so in its `method`.
//!
//! A study is a list of [`Point`]s (a modified design and GA settings); each is searched
//! from several random seeds ([`StudyOptions::seeds`]): [`prepare_point`] solves its DP
//! bound once, [`search_seed`] runs one seed's GA from it, and [`point_results`] keeps the
//! best with every seed's figures. [`StudyRun`] schedules those jobs (the command line
//! runs them on its threads, the page's worker on its pool of workers) and makes the
//! [`Table`]: the best, the seeds' range and the findings that respect it
//! ([`spread`](self)), the design's own value, the edge of the swept range, the three best
//! points for the robustness check ([`robust`](self)) and what "Use this point" writes
//! ([`choose_point`]). A subset of points can be run by index, and a study split over
//! machines: each runs one [`Shard`] of the points and writes a [`ShardFile`], and
//! [`merge()`] makes the whole run's table from them.
//!
//! Each study is one file here holding its [`StudyDef`]: its points, its table, its
//! findings and its chart. **A new study is one new file and one line in the list of
//! `studies!` below.**

pub mod basis;
mod choice;
mod merge;
mod point;
mod robust;
mod run;
mod shard;
mod spread;
mod table;

pub use choice::{choose_point, Chosen};
pub use merge::merge;
pub use point::{
    point_result, point_results, prepare_point, run_point, run_points, search_point, search_seed,
    OwnLap, Point, PointResult, PointSearch, PointStart, SeedResult, SEARCH_SHORT_PCT,
};
pub use robust::{Robustness, VARIATIONS};
pub use run::{run_job, Answer, Job, StudyRun};
pub use shard::{Shard, ShardFile, ShardPoint, ShardSeed, SHARD_FORMAT, SHARD_VERSION};
pub use spread::{coincide, coincide_words, Versus, COINCIDE_PCT, WITHIN_SPREAD};
pub use table::{row_findings, PointSeeds, SeedValue, Table};

use crate::design::Design;
use crate::error::DesignError;
use crate::optimize::GaSettings;
use crate::powertrain::Configuration;
use crate::sim::LapResult;
use serde::{Deserialize, Serialize};

/// Declares the study files and the list of studies, in the order the page and the
/// command line offer them: one line per study (its file, a module whose `STUDY` is its
/// [`StudyDef`]).
macro_rules! studies {
    ($($file:ident),* $(,)?) => {
        $(mod $file;)*
        /// Every study, in the order the page and the command line offer them.
        pub const STUDIES: &[&StudyDef] = &[$(&$file::STUDY),*];
    };
}

studies! {
    sections,
    gear,
    regen,
    sensitivity,
    breakdown,
    supercap,
    traction,
    time_limit,
    cells,
    wind,
}

const STUDY_COUNT: usize = STUDIES.len();
const NAMES: [&str; STUDY_COUNT] = {
    let mut names = [""; STUDY_COUNT];
    let mut i = 0;
    while i < STUDY_COUNT {
        names[i] = STUDIES[i].name;
        i += 1;
    }
    names
};

/// Every study name, as the command line spells it.
pub const STUDY_NAMES: &[&str] = &NAMES;

/// What a study is, as one table-driven description: its name, its points for a design,
/// the columns and rows it makes of the points' results, the findings those rows
/// support, and how its table is charted.
#[derive(Debug)]
pub struct StudyDef {
    /// The name, as the command line spells it (`gear`, `time-limit`).
    pub name: &'static str,
    /// What it sweeps, in words, for the page's picker (`motors × gear ratios`).
    pub title: &'static str,
    /// The points for a base design and GA settings, over the swept range asked for
    /// (None: the study's own, [`Sweep::default`]; only studies with a [`Sweep`] read it).
    pub points: fn(&Design, &GaSettings, Option<[f64; 2]>) -> Vec<Point>,
    /// The study's own columns and rows from the points' results, in point order (the
    /// bound and gap columns and the common findings are added by [`Study::table`]).
    pub table: fn(&[PointResult]) -> Body,
    /// The findings the rows support, in words (the best point, the largest effect, what
    /// the lap needs); [`row_findings`] adds the points with no feasible strategy.
    pub findings: fn(&Rows) -> Vec<String>,
    /// Whether a point far above its bound means the search fell short (false where the
    /// points differ in the strategy's own form, which the design's one bound does not).
    pub search_short: bool,
    /// How the table is charted.
    pub plot: PlotSpec,
    /// The design's own value in the study's swept column (the chart marks it), with
    /// words for the mark: its gear ratio, the optimiser's sections, its lap-time limit,
    /// its braking; None where the design has no value of it (the sensitivity study's
    /// baseline is its first row, the optimum's studies are the design itself).
    pub current: fn(&Design, &GaSettings) -> Option<(f64, String)>,
    /// The range the points sweep, when they lie along one number that can be extended
    /// (gear ratios, section counts).
    pub sweep: Option<Sweep>,
    /// Whether the best point is a choice for the design (a gear ratio and motor, a
    /// number of sections, regeneration): a best at the edge of the sweep is warned of,
    /// and the three best can be checked for robustness.
    pub choice: bool,
    /// Whether a point can be written into the design ("Use this point"): not where the
    /// points change the event's rules (the lap-time limit) or nothing (the optimum).
    pub usable: bool,
}

/// The range a study's points sweep along one number: its column, its words, the
/// study's own range, the step and the widest range that may be asked for.
#[derive(Debug, Clone, Copy)]
pub struct Sweep {
    /// The table's column of the swept number (`gear_ratio`, `sections`).
    pub column: &'static str,
    /// What it is, in words (`gear ratio`).
    pub what: &'static str,
    /// Its plural, in words (`gear ratios`).
    pub plural: &'static str,
    /// A value in words, from the value (`12:1`, `5 sections`).
    pub words: fn(f64) -> String,
    /// The study's own range, [from, to].
    pub default: [f64; 2],
    /// The step between points.
    pub step: f64,
    /// The widest range that may be asked for, [from, to].
    pub limits: [f64; 2],
    /// How far an extension of the range reaches past its edge.
    pub extend_by: f64,
}

impl Sweep {
    /// A range asked for, checked: both ends on the step from the limits' start, within
    /// the limits, from ≤ to; None gives the study's own. The error says what is valid.
    pub fn check(&self, range: Option<[f64; 2]>) -> Result<[f64; 2], DesignError> {
        let Some([a, b]) = range else {
            return Ok(self.default);
        };
        let on_step = |v: f64| {
            let k = (v - self.limits[0]) / self.step;
            v.is_finite() && (k - k.round()).abs() < 1e-9
        };
        let [lo, hi] = self.limits;
        if !(on_step(a) && on_step(b) && lo <= a && a <= b && b <= hi) {
            return Err(DesignError::Field {
                field: "study range".into(),
                message: format!(
                    "The {} from {} to {} are not a range this study can sweep: both ends between {} and {}, the first no higher than the second, in steps of {}",
                    self.plural,
                    (self.words)(a),
                    (self.words)(b),
                    (self.words)(lo),
                    (self.words)(hi),
                    self.step
                ),
            });
        }
        Ok([a, b])
    }

    /// The values from `range[0]` to `range[1]` in steps.
    pub fn values(&self, range: [f64; 2]) -> Vec<f64> {
        let n = ((range[1] - range[0]) / self.step).round().max(0.0) as usize;
        (0..=n).map(|k| range[0] + k as f64 * self.step).collect()
    }
}

/// How a study is run: how many random seeds search each point, the swept range, and
/// whether it is the robustness check of some of its points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StudyOptions {
    /// Searches per point, each from its own random seed (the GA's seed, then the next
    /// ones): the table gives the best, and the range over them is the search's spread.
    /// 1 to [`MAX_SEEDS`]; [`DEFAULT_SEEDS`] by default.
    pub seeds: usize,
    /// The swept range [from, to] of a study with a [`Sweep`] (gear ratios, sections);
    /// None: the study's own.
    pub range: Option<[f64; 2]>,
    /// The robustness check instead of the study: these points (indices, as the study's
    /// table names its three best) each with mass, rolling resistance and drag area
    /// ±20 % ([`VARIATIONS`]), every one re-optimised.
    pub robust: Vec<usize>,
}

/// Seeds per point by default, in the page and on the command line.
pub const DEFAULT_SEEDS: usize = 3;
/// The most seeds per point.
pub const MAX_SEEDS: usize = 10;

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            seeds: DEFAULT_SEEDS,
            range: None,
            robust: Vec::new(),
        }
    }
}

impl StudyOptions {
    /// One seed per point, the study's own range (what a study was before seeds).
    pub fn one_seed() -> StudyOptions {
        StudyOptions {
            seeds: 1,
            ..StudyOptions::default()
        }
    }
}

/// The design's own value as a study's chart marks it: its x (or the row it is), in
/// words.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurrentMark {
    /// Its value in the swept column (the chart's x).
    pub x: f64,
    /// In words (`this design: 7.5:1`).
    pub text: String,
    /// The row whose point is the design's own value, if one is.
    pub row: Option<usize>,
}

/// An offer to sweep further, when a best point lies on the edge of the swept range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Extension {
    /// The range to sweep instead, [from, to].
    pub range: [f64; 2],
    /// In words, for a button (`extend the gear ratios to 3:1 … 20:1 and run again`).
    pub text: String,
}

/// A study's own part of its table: columns (names with units) and rows, any findings
/// found on the laps themselves, and its own row labels when its rows are not one per
/// point (the breakdown's energy links).
#[derive(Debug, Clone, Default)]
pub struct Body {
    /// Column names, with units.
    pub columns: Vec<&'static str>,
    /// Rows.
    pub rows: Vec<Vec<Option<f64>>>,
    /// Findings from the laps.
    pub findings: Vec<String>,
    /// Row labels when the rows are not one per point.
    pub labels: Option<Vec<String>>,
}

/// A table's rows as a study's findings read them.
#[derive(Debug, Clone, Copy)]
pub struct Rows<'a> {
    /// Column names, with units.
    pub columns: &'a [String],
    /// Rows.
    pub rows: &'a [Vec<Option<f64>>],
    /// Row labels.
    pub labels: &'a [String],
    /// Seeds each point was searched from (0 when not known: the seeds' ranges, if the
    /// columns hold them, are then taken as measured).
    pub seeds: usize,
}

impl Rows<'_> {
    /// The index of a column, by its hydrogen name also in a battery table (which names
    /// it as [`basis::battery_column`] does).
    pub fn col(&self, name: &str) -> Option<usize> {
        let at = |n: &str| self.columns.iter().position(|c| c == n);
        at(name).or_else(|| basis::battery_alias(name).and_then(|b| at(&b)))
    }

    /// The value of row `r` in column `c`, when both exist and it has one.
    pub fn at(&self, r: usize, c: Option<usize>) -> Option<f64> {
        c.and_then(|c| self.rows.get(r)?.get(c).copied().flatten())
    }

    /// Row `i`'s label (empty past the end).
    pub fn label(&self, i: usize) -> &str {
        self.labels.get(i).map_or("", String::as_str)
    }

    /// The row with the least value in column `c`, and that value (`None` when no row
    /// has one).
    pub fn least(&self, c: Option<usize>) -> Option<(usize, f64)> {
        (0..self.rows.len())
            .filter_map(|i| self.at(i, c).map(|v| (i, v)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// How a study's table is charted (drawn by [`crate::plot::study`]).
#[derive(Debug, Clone, Copy)]
pub enum PlotSpec {
    /// One chart of lines.
    Lines(LinesSpec),
    /// Two charts of lines, one above the other (the upper three fifths high).
    Panels(LinesSpec, LinesSpec),
    /// Bars, one per item.
    Bars {
        /// The chart's title.
        title: &'static str,
        /// The value axis, with its unit.
        y_label: &'static str,
        /// Which values make the bars.
        items: BarItems,
    },
    /// The table's rows as the links of a Sankey diagram (labels `from → to`).
    Sankey {
        /// The chart's title.
        title: &'static str,
        /// The column of each link's energy.
        column: &'static str,
    },
    /// A polar chart of the score against a direction, one closed line per speed
    /// (the wind study).
    Polar(PolarSpec),
}

/// A polar chart: each row's score as a share of the calm row's, at the direction it
/// names, one closed line per speed for the re-optimised score and one for the kept
/// plan's.
#[derive(Debug, Clone, Copy)]
pub struct PolarSpec {
    /// The chart's title.
    pub title: &'static str,
    /// The column of the speed (0 in the calm row, the reference).
    pub speed: &'static str,
    /// The column of the direction, degrees clockwise from north.
    pub direction: &'static str,
    /// The column of the re-optimised score.
    pub optimised: &'static str,
    /// The column of the kept plan's score.
    pub kept: &'static str,
    /// The column that says whether the kept plan meets the rules (1) or not (0): a
    /// point where it does not is drawn as a cross.
    pub kept_valid: &'static str,
}

/// One chart of lines: a column against another, as one line or one per group of rows.
#[derive(Debug, Clone, Copy)]
pub struct LinesSpec {
    /// The chart's title.
    pub title: &'static str,
    /// The horizontal axis, with its unit.
    pub x_label: &'static str,
    /// The vertical axis, with its unit.
    pub y_label: &'static str,
    /// The column along the horizontal axis.
    pub x: &'static str,
    /// The column along the vertical axis.
    pub y: &'static str,
    /// The legend name of the one line (unused when grouped).
    pub name: &'static str,
    /// One line per group of rows whose labels agree but for their last word (the gear
    /// study's motor and configuration), instead of one line.
    pub grouped: bool,
    /// A column of each point's bound, drawn dashed beside its line.
    pub bound: Option<&'static str>,
    /// Whole-number ticks on the horizontal and vertical axes.
    pub whole: (bool, bool),
}

/// Which values of a table make a bar chart's bars.
#[derive(Debug, Clone, Copy)]
pub enum BarItems {
    /// One bar per row (labelled by the row), of this column; rows labelled `skip` left out.
    EachRow {
        /// The column.
        column: &'static str,
        /// A row label to leave out (the sensitivity study's baseline).
        skip: Option<&'static str>,
    },
    /// Bars of the first row's values: (bar label, column).
    FirstRow(&'static [(&'static str, &'static str)]),
}

/// A study: a handle on one [`StudyDef`] of [`STUDIES`]; equal when the names are.
#[derive(Clone, Copy)]
pub struct Study(&'static StudyDef);

impl PartialEq for Study {
    fn eq(&self, other: &Study) -> bool {
        self.0.name == other.0.name
    }
}

impl Eq for Study {}

impl std::fmt::Debug for Study {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Study({})", self.0.name)
    }
}

impl Serialize for Study {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.name)
    }
}

impl Study {
    /// By name (`sections`, `gear`, …).
    pub fn from_name(name: &str) -> Result<Study, DesignError> {
        STUDIES
            .iter()
            .find(|d| d.name == name)
            .map(|d| Study(d))
            .ok_or_else(|| DesignError::Field {
                field: "study".into(),
                message: format!("`{name}`: the studies are {}", STUDY_NAMES.join(", ")),
            })
    }

    /// Every study, in order.
    pub fn all() -> impl Iterator<Item = Study> {
        STUDIES.iter().map(|d| Study(d))
    }

    /// Its description.
    pub fn def(self) -> &'static StudyDef {
        self.0
    }

    /// Name.
    pub fn name(self) -> &'static str {
        self.0.name
    }

    /// What it sweeps, in words (`motors × gear ratios`).
    pub fn title(self) -> &'static str {
        self.0.title
    }

    /// The points of this study for a base design, over its own range.
    pub fn points(self, base: &Design, ga: &GaSettings) -> Vec<Point> {
        (self.0.points)(base, ga, None)
    }

    /// The points of this study for a base design over a swept range (checked against
    /// its [`Sweep`]; a study without one has only its own points and refuses a range).
    pub fn points_in(
        self,
        base: &Design,
        ga: &GaSettings,
        range: Option<[f64; 2]>,
    ) -> Result<Vec<Point>, DesignError> {
        self.applies_to(base)?;
        let range = match (self.0.sweep, range) {
            (_, None) => None,
            (Some(s), r) => Some(s.check(r)?),
            (None, Some(_)) => {
                return Err(DesignError::Field {
                    field: "study range".into(),
                    message: format!(
                        "The {} study sweeps no range that can be changed",
                        self.0.name
                    ),
                })
            }
        };
        Ok((self.0.points)(base, ga, range))
    }

    /// Whether the study applies to the design, and why not in words: the supercapacitor
    /// sizing has no supercapacitor to size on a battery car. Every other study runs for
    /// every powertrain, a battery car's in Wh at the joulemeter and km/kWh ([`basis`]).
    pub fn applies_to(self, base: &Design) -> Result<(), DesignError> {
        let battery = base.powertrain.configuration == Configuration::BatteryElectric;
        let message = match self.0.name {
            "supercap" if battery => "The supercapacitor sizing study does not apply to a battery-electric car: it has no supercapacitor",
            "cells" if !battery || base.battery.is_none() => "The cells study varies a battery-electric car's cells in series: this design has no battery pack",
            _ => return Ok(()),
        };
        Err(DesignError::Field {
            field: "study".into(),
            message: message.into(),
        })
    }

    /// The design's own value as the chart marks it (None where the study has none).
    pub fn current(self, base: &Design, ga: &GaSettings) -> Option<(f64, String)> {
        (self.0.current)(base, ga)
    }

    /// How the points were computed.
    pub fn method(self) -> &'static str {
        "each point re-optimised by the GA (strategy re-searched for the changed design)"
    }

    /// How its table is charted.
    pub fn plot(self) -> PlotSpec {
        self.0.plot
    }
}

/// A point of a study: its label, design, GA settings and swept parameters.
pub(crate) fn point(
    label: String,
    design: Design,
    ga: GaSettings,
    params: Vec<(&'static str, f64)>,
) -> Point {
    Point {
        label,
        design,
        ga,
        params,
    }
}

/// The optimum's lap of a point, if it has one.
pub(crate) fn lap(r: &PointResult) -> Option<&LapResult> {
    r.best.as_ref().map(|b| &b.result)
}

/// A figure of a point's optimum, if it has one.
pub(crate) fn g(r: &PointResult, f: impl Fn(&LapResult) -> f64) -> Option<f64> {
    lap(r).map(f)
}

/// A point's scored energy per lap: hydrogen in g, or a battery car's joulemeter energy
/// in Wh ([`basis`]).
pub(crate) fn h2(r: &PointResult) -> Option<f64> {
    g(r, basis::energy_per_lap)
}

/// A point's score: km/m³, or km/kWh for a battery car ([`basis`]).
pub(crate) fn km(r: &PointResult) -> Option<f64> {
    g(r, basis::score)
}

/// A number to three significant figures or so, for findings.
pub(crate) fn num(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

/// A configuration as people say it (`fuel cell active`, `parallel hybrid`).
pub fn configuration_name(c: Configuration) -> &'static str {
    match c {
        Configuration::FuelCellActive => "fuel cell active",
        Configuration::ParallelHybrid => "parallel hybrid",
        Configuration::BatteryElectric => "battery electric",
    }
}

pub use breakdown::sankey_links;
pub use sections::NEAR_PCT;
pub use sensitivity::param_label;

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
