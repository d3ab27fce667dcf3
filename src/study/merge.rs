//! The merge of a study's shard files ([`super::ShardFile`]) into the whole run: [`merge`]
//! checks that the files are one whole run (the same study, design, track, GA settings,
//! seeds and range, split the same way, by this build; each point there exactly once),
//! hands their searches to a [`StudyRun`] of the whole study as the page's pool workers'
//! answers are handed to it, and so makes the unsharded run's table, bit for bit. Every
//! refusal is in words, naming the file.

use super::shard::{list, points_words, refuse};
use super::{
    Answer, Job, PointSearch, PointStart, ShardFile, ShardPoint, Study, StudyOptions, StudyRun,
};
use crate::error::Error;
use serde::Serialize;
use serde_json::Value;

/// The leaves where two JSON values differ, in words (`vehicle mass kg is 120 in a.json
/// and 115 in b.json`, the files' names in `names`), at most three of them.
fn differences(a: &Value, b: &Value, path: &str, names: [&str; 2], out: &mut Vec<String>) {
    if out.len() >= 3 || a == b {
        return;
    }
    let at = |k: &str| {
        let k = k.replace('_', " ");
        if path.is_empty() {
            k
        } else {
            format!("{path} {k}")
        }
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                differences(
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                    &at(k),
                    names,
                    out,
                );
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (k, (p, q)) in x.iter().zip(y).enumerate() {
                differences(p, q, &at(&format!("item {}", k + 1)), names, out);
            }
        }
        _ => out.push(format!(
            "{} is {} in {} and {} in {}",
            if path.is_empty() { "the whole" } else { path },
            value_words(a),
            names[0],
            value_words(b),
            names[1]
        )),
    }
}

/// A JSON value in words.
fn value_words(v: &Value) -> String {
    match v {
        Value::Null => "not set".into(),
        Value::Bool(b) => if *b { "on" } else { "off" }.into(),
        Value::Number(n) => n.to_string(),
        Value::String(s) if s.chars().count() > 40 => {
            let start: String = s.chars().take(40).collect();
            format!("\"{}…\"", start.trim_end())
        }
        Value::String(s) => format!("\"{s}\""),
        Value::Array(a) => format!("a list of {}", a.len()),
        Value::Object(_) => "a group of settings".into(),
    }
}

/// A range in the study's words (`gear ratios 11:1 to 12:1`).
fn range_words(kind: Option<Study>, range: Option<[f64; 2]>) -> String {
    match (kind.and_then(|k| k.def().sweep), range) {
        (_, None) => "the study's own range".into(),
        (Some(s), Some([a, b])) => format!("{} {} to {}", s.plural, (s.words)(a), (s.words)(b)),
        (None, Some([a, b])) => format!("the range {a} to {b}"),
    }
}

/// How part `p` (file `pf`) differs from the first part `f` (file `ff`), in words, or
/// None when they are shards of the same run.
fn run_differs(ff: &str, f: &ShardFile, pf: &str, p: &ShardFile) -> Option<String> {
    if p.study != f.study {
        return Some(format!(
            "it is a shard of the {} study, and {ff} of the {} study",
            p.study, f.study
        ));
    }
    if p.shard.count != f.shard.count {
        return Some(format!(
            "it is {}, and {ff} is {} (a part left over from a run split another way? every part must be split into the same number of shards)",
            p.shard, f.shard
        ));
    }
    if p.seeds != f.seeds {
        return Some(format!(
            "its points were searched from {} seeds each, and {ff}'s from {}",
            p.seeds, f.seeds
        ));
    }
    if p.range != f.range {
        let kind = Study::from_name(&f.study).ok();
        return Some(format!(
            "it sweeps {}, and {ff} {}",
            range_words(kind, p.range),
            range_words(kind, f.range)
        ));
    }
    for (what, a, b) in [
        ("GA settings differ", json(&p.ga), json(&f.ga)),
        ("design differs", json(&p.design), json(&f.design)),
        ("track differs", json(&p.track), json(&f.track)),
    ] {
        if a != b {
            let mut d = Vec::new();
            differences(&a, &b, "", [pf, ff], &mut d);
            return Some(format!("its {what} from {ff}'s: {}", d.join("; ")));
        }
    }
    if p.point_count != f.point_count {
        return Some(format!(
            "its study has {} points, and {ff}'s {} ({pf} may have been edited)",
            p.point_count, f.point_count
        ));
    }
    None
}

/// A part of a shard file as JSON, to compare it field by field.
fn json<T: Serialize>(x: &T) -> Value {
    serde_json::to_value(x).unwrap_or(Value::Null)
}

/// The whole run made from its shard files (file name and text, in any order): checked
/// to be one run (the same study, design, track, GA settings, seeds and range, split the
/// same way, by this build), each point there exactly once, then every seed's best
/// simulated again here and checked against the figures it scored where its shard ran.
/// The run is finished, and its [`StudyRun::table`] is the unsharded run's, bit for bit.
/// The error names the file, says what is wrong and what would be valid.
pub fn merge(parts: &[(String, String)]) -> Result<StudyRun, Error> {
    let refuse = |m: String| refuse("study shards", m);
    let files = parts
        .iter()
        .map(|(name, text)| ShardFile::from_json(name, text))
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<&str> = parts.iter().map(|(n, _)| n.as_str()).collect();
    let (Some(first), Some(&ff)) = (files.first(), names.first()) else {
        return Err(refuse(
            "No shard files to merge: give every shard's file, from 0/N to N−1/N".into(),
        ));
    };
    for (k, p) in files.iter().enumerate().skip(1) {
        if let Some(why) = run_differs(ff, first, names[k], p) {
            return Err(refuse(format!(
                "{} is not a shard of the same run as {ff}: {why}. Every part must come from the same mileage study command, with only --shard changed",
                names[k]
            )));
        }
    }
    let (count, n) = (first.shard.count, first.point_count);
    // Each part holds its own shard's points, each once, each with every seed.
    for (k, p) in files.iter().enumerate() {
        let name = names[k];
        if let Some(j) = (0..k).find(|&j| files[j].shard == p.shard) {
            return Err(refuse(if names[j] == name {
                format!("{name} is given twice: give each shard's file once")
            } else {
                format!(
                    "{} and {name} are both {}, so its {} would be merged twice: give each shard's file once",
                    names[j],
                    p.shard,
                    points_words(&p.shard.points(n))
                )
            }));
        }
        let mut seen: Vec<usize> = Vec::new();
        for q in &p.points {
            let i = q.point;
            if i >= n {
                return Err(refuse(format!(
                    "{name} holds point {i}, and the study has points 0 to {}",
                    n.saturating_sub(1)
                )));
            }
            if !p.shard.holds(i) {
                return Err(refuse(format!(
                    "{name} is {} and holds point {i}, which is shard {} of {count}'s: each shard holds only its own points ({})",
                    p.shard,
                    i % count,
                    points_words(&p.shard.points(n))
                )));
            }
            if seen.contains(&i) {
                return Err(refuse(format!(
                    "{name} holds point {i} twice: a shard holds each of its points once"
                )));
            }
            seen.push(i);
            if q.seeds.len() != first.seeds {
                return Err(refuse(format!(
                    "{name} holds {} seeds' searches of point {i}, and the run searched each point from {}",
                    q.seeds.len(),
                    first.seeds
                )));
            }
        }
        let lacking: Vec<usize> = p
            .shard
            .points(n)
            .into_iter()
            .filter(|i| !seen.contains(i))
            .collect();
        if !lacking.is_empty() {
            return Err(refuse(format!(
                "{name} is {} and lacks its {}: run that shard again to write its whole file",
                p.shard,
                points_words(&lacking)
            )));
        }
    }
    // Every shard there.
    let missing: Vec<usize> = (0..count)
        .filter(|&s| !files.iter().any(|p| p.shard.index == s))
        .filter(|&s| s < n)
        .collect();
    if !missing.is_empty() {
        let lost: Vec<usize> = (0..n).filter(|i| missing.contains(&(i % count))).collect();
        let given: Vec<usize> = files.iter().map(|p| p.shard.index).collect();
        return Err(refuse(format!(
            "The parts hold {} of the study's {n} points: {} missing, {}. Merge one file of every shard from 0/{count} to {}/{count}; the files given are {} of {count}",
            n - lost.len(),
            if missing.len() == 1 {
                format!("shard {} of {count} is", missing[0])
            } else {
                format!("shards {} of {count} are", list(&missing))
            },
            points_words(&lost),
            count - 1,
            if given.len() == 1 {
                format!("shard {}", given[0])
            } else {
                format!("shards {}", list(&{
                    let mut g = given.clone();
                    g.sort_unstable();
                    g
                }))
            },
        )));
    }
    // The run again, here, and every search handed to it.
    let kind = Study::from_name(&first.study).map_err(|e| {
        refuse(format!(
            "{ff} is a shard of a study this build does not know: {e}"
        ))
    })?;
    let track = first.track.load().map_err(|e| {
        refuse(format!(
            "{ff}: its track {} does not load here: {e}",
            first.track.name
        ))
    })?;
    let options = StudyOptions {
        seeds: first.seeds,
        range: first.range,
        robust: Vec::new(),
    };
    let mut run = StudyRun::new(kind, &first.design, &track, &first.ga, options).map_err(|e| {
        refuse(format!(
            "{ff}: the study does not run here: {}",
            e.user_message()
        ))
    })?;
    if run.points().len() != n {
        return Err(refuse(format!(
            "{ff} is a shard of a study of {n} points, and this build makes {} of that study and design: merge with the build that ran the shards",
            run.points().len()
        )));
    }
    for (k, p) in files.iter().enumerate() {
        let name = names[k];
        for q in &p.points {
            let i = q.point;
            let here = &run.points()[i].label;
            if *here != q.label {
                return Err(refuse(format!(
                    "{name}: point {i} is \"{}\" there, and this build makes \"{here}\" of that study and design: merge with the build that ran the shards",
                    q.label
                )));
            }
            let start = PointStart {
                out_of_reach: q.out_of_reach,
                bound_hydrogen_j: q.bound_hydrogen_j,
                seeds: None,
            };
            let fed = run.answer(Job::Prepare { point: i }, Answer::Start(start));
            let fed = fed.and_then(|()| {
                if q.out_of_reach {
                    return Ok(());
                }
                q.seeds.iter().enumerate().try_for_each(|(seed, s)| {
                    let search = PointSearch {
                        genes: s.genes.clone(),
                        evaluations: s.evaluations,
                        bound_hydrogen_j: q.bound_hydrogen_j,
                    };
                    run.answer(Job::Search { point: i, seed }, Answer::Search(search))
                })
            });
            fed.map_err(|e| refuse(format!("{name}: point {i}: {}", e.user_message())))?;
            check_seeds(name, i, q, &run)?;
        }
    }
    if !run.finished() {
        return Err(refuse(
            "The parts do not finish the study: a point has no result".into(),
        ));
    }
    Ok(run)
}

/// Point `i`'s seeds simulated here, checked against what file `name` says they scored
/// where its shard ran: the same bits, or the merge is refused.
fn check_seeds(name: &str, i: usize, q: &ShardPoint, run: &StudyRun) -> Result<(), Error> {
    let Some(r) = run.result(i) else {
        return Err(refuse(
            "study shards",
            format!("{name}: point {i} has no result after its searches were handed in"),
        ));
    };
    let bits = |x: Option<f64>| x.map(f64::to_bits);
    let words = |x: Option<f64>, unit: &str| match x {
        Some(v) => format!("{v} {unit}"),
        None => "no feasible strategy".into(),
    };
    for (k, (s, here)) in q.seeds.iter().zip(&r.seeds).enumerate() {
        let differs = if s.seed != here.seed || s.evaluations != here.evaluations {
            Some(format!(
                "seed {} is random seed {} with {} laps there, and random seed {} with {} laps here",
                k + 1,
                s.seed,
                s.evaluations,
                here.seed,
                here.evaluations
            ))
        } else if bits(s.km_per_m3) != bits(here.km_per_m3)
            || bits(s.hydrogen_g) != bits(here.hydrogen_g)
        {
            Some(format!(
                "seed {}'s best strategy scores {} where its shard ran and {} simulated here",
                k + 1,
                words(s.km_per_m3, "km/m³"),
                words(here.km_per_m3, "km/m³")
            ))
        } else {
            None
        };
        if let Some(why) = differs {
            return Err(refuse(
                "study shards",
                format!(
                    "{name}: point {i} ({}): {why}, so the merged table would not be the one the shards found. Merge with the build of mileage that ran the shards, on a machine of the same kind",
                    q.label
                ),
            ));
        }
    }
    Ok(())
}
