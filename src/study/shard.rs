//! A study split over machines: shard K of N runs every N-th point of the study from K
//! ([`Shard`]) and writes what its searches found as a [`ShardFile`] (JSON text: each
//! point's index and each seed's best genes, with the study, design, track, GA settings
//! and seeds it was run with). The merge of a set of shard files into the whole run is
//! `merge.rs`'s.

use super::StudyRun;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::GaSettings;
use crate::track::TrackSource;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// What a shard file says it is (its `format`).
pub const SHARD_FORMAT: &str = "mileage study shard";
/// The layout of the shard files this build writes and reads (their `version`).
pub const SHARD_VERSION: u32 = 1;
/// The build that writes a shard (its `program`): the merge simulates each point's best
/// strategies again, so it must be the build that ran them.
const PROGRAM: &str = concat!("mileage ", env!("CARGO_PKG_VERSION"));

/// Shard `index` of `count` (counted from 0): the study's points `index`, `index + count`,
/// `index + 2·count`, … — the points `--points` would run given that list.
///
/// Why every N-th point rather than N blocks of neighbouring points: a study lists its
/// points along what it sweeps (the sections study by section count; the gear study motor
/// by motor, configuration by configuration, ratio by ratio), and a point's cost follows
/// its place in that list in runs of neighbours. More sections are more genes and more
/// laps per generation; a motor whose fastest lap misses the time limit at every ratio is
/// ruled out without a search (no laps at all); and the high ratios of one motor can take
/// half of a whole gear study's laps (the README's benchmarks: the BG95 at 12–16:1, ten of
/// 56 searched points, 119,592 of 218,412 laps), because their GAs find a first feasible
/// strategy late. Blocks would give one shard a whole expensive run and another a free
/// one; every N-th point puts any N neighbouring points on N different shards, so each
/// shard gets its share of every run, and shard sizes differ by at most one point. (When N
/// divides the length of a curve, the same place on every curve falls to the same shard;
/// for the gear study that stacks at most the two configurations of the one expensive
/// motor.) A weighting by expected cost was not chosen: what a point costs is known only
/// once it has run (whether its fastest lap rules it out, when its GA converges), and every
/// shard has to find its own points from K and N alone, without the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// This shard, 0 to `count − 1`.
    pub index: usize,
    /// How many shards the study is split into.
    pub count: usize,
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "shard {} of {}", self.index, self.count)
    }
}

/// A refusal in words, as the study's other errors are.
pub(super) fn refuse(field: &str, message: String) -> Error {
    DesignError::Field {
        field: field.into(),
        message,
    }
    .into()
}

/// Numbers in words: `1, 4 and 7`, the middle of a long list left out.
pub(super) fn list(v: &[usize]) -> String {
    let words: Vec<String> = if v.len() > 8 {
        let mut w: Vec<String> = v[..6].iter().map(usize::to_string).collect();
        w.push("…".into());
        w.push(v[v.len() - 1].to_string());
        w
    } else {
        v.iter().map(usize::to_string).collect()
    };
    match words.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => words.join(""),
    }
}

/// `point 3` or `points 3, 7 and 11`.
pub(super) fn points_words(v: &[usize]) -> String {
    format!("point{} {}", if v.len() == 1 { "" } else { "s" }, list(v))
}

impl Shard {
    /// Shard `index` of `count`; the error says which shards there are.
    pub fn new(index: usize, count: usize) -> Result<Shard, Error> {
        if count == 0 {
            return Err(refuse(
                "shard",
                "A study is split into at least 1 shard, not 0: a shard is K/N, shard K of N counted from 0 (0/1 runs every point)".into(),
            ));
        }
        if index >= count {
            return Err(refuse(
                "shard",
                format!(
                    "There is no shard {index} of {count}: the shards of {count} are counted from 0, 0/{count} to {}/{count} (a scheduler's array numbered from 0, as --array=0-{} numbers it)",
                    count - 1,
                    count - 1
                ),
            ));
        }
        Ok(Shard { index, count })
    }

    /// A shard as the command line takes it, `K/N` (shard K of N, counted from 0).
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let bad = || {
            refuse(
                "shard",
                format!(
                    "\"{text}\" is not a shard: a shard is K/N, shard K of N shards counted from 0, two whole numbers (1/4 is the second of four)"
                ),
            )
        };
        let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }

    /// Its points among a study's `n`, in order (none when `index ≥ n`).
    pub fn points(self, n: usize) -> Vec<usize> {
        (self.index..n).step_by(self.count.max(1)).collect()
    }

    /// Whether point `i` is this shard's.
    pub fn holds(self, i: usize) -> bool {
        i % self.count.max(1) == self.index
    }
}

/// What one shard of a study's run found, as its file keeps it: the run it is a shard of
/// (study, design, track, GA settings, seeds and range, exactly as run) and, for each of
/// its points, what each seed's search found. The merge needs nothing else to make the
/// whole table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardFile {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// [`SHARD_VERSION`].
    pub version: u32,
    /// The build that ran it (`mileage 0.1.0`).
    pub program: String,
    /// The study's name.
    pub study: String,
    /// Which shard this is.
    pub shard: Shard,
    /// Points in the whole study.
    pub point_count: usize,
    /// Seeds each point was searched from.
    pub seeds: usize,
    /// The swept range asked for (None: the study's own).
    pub range: Option<[f64; 2]>,
    /// The GA settings.
    pub ga: GaSettings,
    /// The base design, as the study was run on it (after any move to `--track`'s rules).
    pub design: Design,
    /// The track: a built-in name, or the file's name and text.
    pub track: TrackSource,
    /// This shard's points, in point order.
    pub points: Vec<ShardPoint>,
}

/// One point of a shard: its index in the study, its label, what its preparation found
/// and each seed's search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardPoint {
    /// The point's index in the study (the table's row order).
    pub point: usize,
    /// Its label.
    pub label: String,
    /// The fastest lap there can be missed the lap-time limit: no search was run.
    pub out_of_reach: bool,
    /// Its DP bound on hydrogen per lap, J, when solved as a true bound.
    pub bound_hydrogen_j: Option<f64>,
    /// Each seed's search, in seed order.
    pub seeds: Vec<ShardSeed>,
}

/// One seed's search of a point: the genes of its best (what the merge simulates again)
/// and, to check that simulation, the figures its best scored where the shard ran.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardSeed {
    /// The GA's random seed.
    pub seed: u64,
    /// GA laps it took.
    pub evaluations: u64,
    /// Its best feasible genes (None: it found no feasible strategy).
    pub genes: Option<Vec<f64>>,
    /// Its best's hydrogen per lap, g, where the shard ran.
    pub hydrogen_g: Option<f64>,
    /// Its best's score, km/m³, where the shard ran.
    pub km_per_m3: Option<f64>,
}

impl ShardFile {
    /// The shard file of a finished run of shard `shard`'s points (`StudyRun::only` with
    /// [`Shard::points`]) on the track that came from `track`.
    pub fn of(run: &StudyRun, shard: Shard, track: &TrackSource) -> Result<ShardFile, Error> {
        if !run.options().robust.is_empty() {
            return Err(refuse(
                "shard",
                "The robustness check is not split into shards: merge the study, then run it with --robust on this machine".into(),
            ));
        }
        let n = run.points().len();
        let want = shard.points(n);
        if run.order() != want.as_slice() {
            return Err(refuse(
                "shard",
                format!(
                    "The run holds {}, not {shard}'s {}",
                    points_words(run.order()),
                    points_words(&want)
                ),
            ));
        }
        let mut points = Vec::with_capacity(want.len());
        for &i in &want {
            let not_run = || refuse("shard", format!("Point {i} of the shard has not run yet"));
            let (start, searches, result) = (
                run.start(i).ok_or_else(not_run)?,
                run.searches(i).ok_or_else(not_run)?,
                run.result(i).ok_or_else(not_run)?,
            );
            let bound = start.bound_hydrogen_j;
            if searches
                .iter()
                .any(|s| s.bound_hydrogen_j.map(f64::to_bits) != bound.map(f64::to_bits))
                && !start.out_of_reach
            {
                return Err(refuse(
                    "shard",
                    format!("Point {i}'s searches started from another bound than its own"),
                ));
            }
            points.push(ShardPoint {
                point: i,
                label: run.points()[i].label.clone(),
                out_of_reach: start.out_of_reach,
                bound_hydrogen_j: bound,
                seeds: searches
                    .iter()
                    .zip(&result.seeds)
                    .map(|(s, r)| ShardSeed {
                        seed: r.seed,
                        evaluations: s.evaluations,
                        genes: s.genes.clone(),
                        hydrogen_g: r.hydrogen_g,
                        km_per_m3: r.km_per_m3,
                    })
                    .collect(),
            });
        }
        Ok(ShardFile {
            format: SHARD_FORMAT.into(),
            version: SHARD_VERSION,
            program: PROGRAM.into(),
            study: run.study().name().into(),
            shard,
            point_count: n,
            seeds: run.options().seeds,
            range: run.options().range,
            ga: run.ga().clone(),
            design: run.base().clone(),
            track: track.clone(),
            points,
        })
    }

    /// As the file's text (JSON).
    pub fn to_json(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(self).map_err(|e| {
            refuse(
                "shard",
                format!(
                    "The shard could not be written as JSON: {e} (a number that is not finite?)"
                ),
            )
        })
    }

    /// A shard file's text, read; `file` names it in the error, which says what the file
    /// is instead.
    pub fn from_json(file: &str, text: &str) -> Result<ShardFile, Error> {
        let what = "A shard file is what mileage study NAME --shard K/N --out FILE writes";
        let v: Value = serde_json::from_str(text).map_err(|e| {
            refuse(
                "shard file",
                format!("{file} is not a study shard: it is not JSON ({}). {what}; one cut short by a task that stopped early is written again by running that shard again", serde_words(&e)),
            )
        })?;
        if v.get("format").and_then(Value::as_str) != Some(SHARD_FORMAT) {
            return Err(refuse(
                "shard file",
                format!(
                    "{file} is not a study shard: its format is not \"{SHARD_FORMAT}\". {what}"
                ),
            ));
        }
        let version = v.get("version").and_then(Value::as_u64);
        if version != Some(u64::from(SHARD_VERSION)) {
            let was = version.map_or("no version".to_string(), |n| format!("version {n}"));
            return Err(refuse(
                "shard file",
                format!("{file} is a study shard of {was}, and this build of mileage reads version {SHARD_VERSION}: merge it with the build that wrote it"),
            ));
        }
        let program = v.get("program").and_then(Value::as_str).unwrap_or("");
        if program != PROGRAM {
            return Err(refuse(
                "shard file",
                format!("{file} was written by {}, and this is {PROGRAM}: the merge simulates each point's best strategies again, so merge with the build that ran the shards", if program.is_empty() { "an unnamed program" } else { program }),
            ));
        }
        serde_json::from_value(v).map_err(|e| {
            refuse(
                "shard file",
                format!(
                    "{file} is not a whole study shard: {}. {what}",
                    serde_words(&e)
                ),
            )
        })
    }
}

/// A JSON reader's complaint in words: no code marks, and where in the file.
fn serde_words(e: &serde_json::Error) -> String {
    let text = e.to_string().replace('`', "\"");
    let text = text.split(" at line ").next().unwrap_or(&text).to_string();
    if e.line() > 0 {
        format!("{text}, at line {}, column {}", e.line(), e.column())
    } else {
        text
    }
}
