//! A study's run as jobs: for each point, one job solving its DP bound ([`Job::Prepare`])
//! and then one search per seed from it ([`Job::Search`]), handed to whoever is free (the
//! command line's threads, the page's pool of workers) by [`StudyRun::next_job`], their
//! answers collected in point and seed order, so the table is the same whoever ran
//! which job and however many ran at once. Then the table with what the run adds: the
//! design's own value, the edge of the swept range and the offer to extend it, the three
//! best points for the robustness check — or, for that check, its [`Robustness`].

use super::robust::{self, Robustness, PER_CANDIDATE};
use super::{
    point_results, prepare_point, search_seed, CurrentMark, Extension, PlotSpec, Point,
    PointResult, PointSearch, PointStart, Study, StudyOptions, Table, MAX_SEEDS,
};
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::GaSettings;
use crate::track::Track;
use serde::{Deserialize, Serialize};

/// One job of a study's run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Job {
    /// Solve point `point`'s DP bound and its seeds ([`prepare_point`]).
    Prepare {
        /// The point's index.
        point: usize,
    },
    /// Seed `seed`'s search of point `point` ([`search_seed`]), from what its
    /// preparation found.
    Search {
        /// The point's index.
        point: usize,
        /// The seed (0 for the GA settings' own, then 1, 2, …).
        seed: usize,
    },
}

impl Job {
    /// The point the job is for.
    pub fn point(self) -> usize {
        match self {
            Job::Prepare { point } | Job::Search { point, .. } => point,
        }
    }
}

/// The error of a point that is not in the study.
pub(crate) fn no_point(i: usize, n: usize) -> Error {
    DesignError::Field {
        field: "study point".into(),
        message: format!(
            "The study has no point {i}: its points are numbered 0 to {}",
            n.saturating_sub(1)
        ),
    }
    .into()
}

/// What a job found: a point's start, or one seed's search.
#[derive(Debug, Clone, PartialEq)]
pub enum Answer {
    /// What [`Job::Prepare`] found.
    Start(PointStart),
    /// What [`Job::Search`] found.
    Search(PointSearch),
}

/// Run a job here (a thread or a pool worker): the point, and for a search what its
/// preparation found.
pub fn run_job(
    job: Job,
    point: &Point,
    start: Option<&PointStart>,
    track: &Track,
) -> Result<Answer, Error> {
    match job {
        Job::Prepare { .. } => Ok(Answer::Start(prepare_point(point, track)?)),
        Job::Search { seed, .. } => {
            let start = start.ok_or_else(|| DesignError::Field {
                field: "study job".into(),
                message: format!("point {:?} is searched before its bound", point.label),
            })?;
            Ok(Answer::Search(search_seed(point, track, start, seed)?))
        }
    }
}

/// A study being run: its points, the jobs handed out and the answers in.
#[derive(Debug, Clone)]
pub struct StudyRun {
    kind: Study,
    base: Design,
    ga: GaSettings,
    options: StudyOptions,
    /// The swept range used (a study with a sweep).
    range: Option<[f64; 2]>,
    track: Track,
    points: Vec<Point>,
    /// The points to run, in order.
    order: Vec<usize>,
    starts: Vec<Option<PointStart>>,
    searches: Vec<Vec<Option<PointSearch>>>,
    results: Vec<Option<PointResult>>,
    /// Jobs handed out and not answered.
    running: Vec<Job>,
    /// For the robustness check: the candidates' study labels.
    candidates: Vec<String>,
}

impl StudyRun {
    /// A run of study `kind` for a base design on a track with GA settings and options
    /// (seeds 1 to [`MAX_SEEDS`]; a range only for a study with a sweep; the robustness
    /// check of points of the study). The error says which option is wrong.
    pub fn new(
        kind: Study,
        base: &Design,
        track: &Track,
        ga: &GaSettings,
        options: StudyOptions,
    ) -> Result<StudyRun, Error> {
        if !(1..=MAX_SEEDS).contains(&options.seeds) {
            return Err(DesignError::Field {
                field: "seeds per study point".into(),
                message: format!(
                    "A study searches each point from 1 to {MAX_SEEDS} seeds, not {}",
                    options.seeds
                ),
            }
            .into());
        }
        let range = match kind.def().sweep {
            Some(s) => Some(s.check(options.range)?),
            None => None,
        };
        if kind.name() == "wind" && !track.plan_oriented {
            return Err(DesignError::Field {
                field: "study".into(),
                message: format!(
                    "The wind study needs a track that says which way it points on the ground, and “{}” gives only its shape (a segment table or a file of curvatures): choose a track with map coordinates (latitude and longitude, UTM, or east and north)",
                    track.name
                ),
            }
            .into());
        }
        let study_points = kind.points_in(base, ga, options.range)?;
        let (points, candidates) = if options.robust.is_empty() {
            (study_points, Vec::new())
        } else {
            let labels = options
                .robust
                .iter()
                .filter_map(|&i| study_points.get(i).map(|p| p.label.clone()))
                .collect();
            (robust::points(&study_points, &options.robust)?, labels)
        };
        let n = points.len();
        Ok(StudyRun {
            kind,
            base: base.clone(),
            ga: ga.clone(),
            range,
            track: track.clone(),
            order: (0..n).collect(),
            starts: vec![None; n],
            searches: vec![vec![None; options.seeds]; n],
            results: vec![None; n],
            running: Vec::new(),
            candidates,
            points,
            options,
        })
    }

    /// Run only these points (indices, in this order).
    pub fn only(&mut self, indices: &[usize]) -> Result<(), Error> {
        if let Some(&bad) = indices.iter().find(|&&i| i >= self.points.len()) {
            return Err(no_point(bad, self.points.len()));
        }
        self.order = indices.to_vec();
        Ok(())
    }

    /// The study.
    pub fn study(&self) -> Study {
        self.kind
    }

    /// Every point of the run (the robustness check's, for that check).
    pub fn points(&self) -> &[Point] {
        &self.points
    }

    /// The track.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The options.
    pub fn options(&self) -> &StudyOptions {
        &self.options
    }

    /// The base design the points are made from.
    pub fn base(&self) -> &Design {
        &self.base
    }

    /// The GA settings the points are made with.
    pub fn ga(&self) -> &GaSettings {
        &self.ga
    }

    /// The points to run, in order.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// Points to run.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether there is no point to run.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Points whose every seed is in.
    pub fn done(&self) -> usize {
        self.order
            .iter()
            .filter(|&&i| self.results[i].is_some())
            .count()
    }

    /// Whether every point is done.
    pub fn finished(&self) -> bool {
        self.done() == self.order.len()
    }

    /// The jobs handed out and not answered yet.
    pub fn running(&self) -> &[Job] {
        &self.running
    }

    /// The next job to hand out, now marked as running: a search of a point whose bound
    /// is in (the first such point, the first seed), else the next point's bound. None
    /// when every job is handed out or waits for a bound being solved.
    pub fn next_job(&mut self) -> Option<Job> {
        let k = self.options.seeds;
        let job = self
            .order
            .iter()
            .filter(|&&i| self.starts[i].is_some() && self.results[i].is_none())
            .flat_map(|&i| (0..k).map(move |seed| (i, seed)))
            .find(|&(i, seed)| {
                self.searches[i][seed].is_none()
                    && !self.running.contains(&Job::Search { point: i, seed })
            })
            .map(|(point, seed)| Job::Search { point, seed })
            .or_else(|| {
                self.order
                    .iter()
                    .find(|&&i| {
                        self.starts[i].is_none()
                            && !self.running.contains(&Job::Prepare { point: i })
                    })
                    .map(|&point| Job::Prepare { point })
            })?;
        self.running.push(job);
        Some(job)
    }

    /// Point `i`, or the error naming it.
    pub fn point(&self, i: usize) -> Result<&Point, Error> {
        self.points
            .get(i)
            .ok_or_else(|| no_point(i, self.points.len()))
    }

    /// What point `i`'s preparation found, once in.
    pub fn start(&self, i: usize) -> Option<&PointStart> {
        self.starts.get(i).and_then(Option::as_ref)
    }

    /// Point `i`'s searches, in seed order, once every seed is in (what a shard of the run
    /// writes down for the merge: [`super::ShardFile`]).
    pub fn searches(&self, i: usize) -> Option<Vec<PointSearch>> {
        self.searches.get(i)?.iter().cloned().collect()
    }

    /// Point `i`'s result, once every seed is in.
    pub fn result(&self, i: usize) -> Option<&PointResult> {
        self.results.get(i).and_then(Option::as_ref)
    }

    /// Run a job here, on this thread.
    pub fn run_here(&self, job: Job) -> Result<Answer, Error> {
        run_job(
            job,
            self.point(job.point())?,
            self.start(job.point()),
            &self.track,
        )
    }

    /// Take a job's answer (from whoever ran it): a point is done, and its result made,
    /// once all its seeds are in; a point out of reach is done with its bound.
    pub fn answer(&mut self, job: Job, answer: Answer) -> Result<(), Error> {
        let i = job.point();
        self.point(i)?;
        self.running.retain(|j| *j != job);
        match (job, answer) {
            (Job::Prepare { .. }, Answer::Start(s)) => {
                if s.out_of_reach {
                    self.searches[i] = vec![Some(PointSearch::default()); self.options.seeds];
                }
                self.starts[i] = Some(s);
            }
            (Job::Search { seed, .. }, Answer::Search(s)) if seed < self.options.seeds => {
                self.searches[i][seed] = Some(s);
            }
            _ => {
                return Err(DesignError::Field {
                    field: "study job".into(),
                    message: format!("{job:?} got an answer of another job"),
                }
                .into())
            }
        }
        if self.results[i].is_none() && self.searches[i].iter().all(Option::is_some) {
            let searches: Vec<PointSearch> = self.searches[i].iter().flatten().cloned().collect();
            self.results[i] = Some(point_results(&self.points[i], &self.track, &searches)?);
        }
        Ok(())
    }

    /// Forget the jobs handed out (a cancelled run: their answers are not waited for).
    pub fn cancel(&mut self) {
        self.running.clear();
    }

    /// Run every job here, one after another.
    pub fn run_all_here(&mut self) -> Result<(), Error> {
        while let Some(job) = self.next_job() {
            let a = self.run_here(job)?;
            self.answer(job, a)?;
        }
        Ok(())
    }

    /// The progress line: how many points are done and what is running, by point and
    /// seed (`2 of 6 points done · running point 3 of 6: 5 sections (seeds 1, 2 of 3)`).
    pub fn progress_text(&self) -> String {
        let total = self.order.len();
        let mut s = format!("{} of {total} points done", self.done());
        let k = self.options.seeds;
        let mut shown: Vec<usize> = Vec::new();
        for j in &self.running {
            let i = j.point();
            if shown.contains(&i) {
                continue;
            }
            shown.push(i);
            let at = self.order.iter().position(|&x| x == i).unwrap_or(i);
            let mut what: Vec<String> = Vec::new();
            if self.running.contains(&Job::Prepare { point: i }) {
                what.push("its bound".into());
            }
            let seeds: Vec<String> = self
                .running
                .iter()
                .filter_map(|j| match *j {
                    Job::Search { point, seed } if point == i => Some((seed + 1).to_string()),
                    _ => None,
                })
                .collect();
            if !seeds.is_empty() {
                what.push(format!(
                    "seed{} {} of {k}",
                    if seeds.len() > 1 { "s" } else { "" },
                    seeds.join(", ")
                ));
            }
            s.push_str(if shown.len() == 1 {
                " · running "
            } else {
                ", "
            });
            s.push_str(&format!(
                "point {} of {total}: {} ({})",
                at + 1,
                self.points[i].label,
                what.join(", ")
            ));
        }
        if self.finished() {
            s.push_str(" · finished");
        }
        s
    }

    /// The points done, in the run's order, with their indices.
    fn done_results(&self) -> (Vec<PointResult>, Vec<usize>) {
        self.order
            .iter()
            .filter_map(|&i| self.results[i].clone().map(|r| (r, i)))
            .unzip()
    }

    /// The results of the points done, in the run's order.
    pub fn results(&self) -> Vec<PointResult> {
        self.done_results().0
    }

    /// The table of the points done: the study's, with the design's own value marked,
    /// a best point on the edge of the swept range warned of (and the wider range
    /// offered), and the three best points named for the robustness check.
    pub fn table(&self) -> Table {
        let (results, indices) = self.done_results();
        let mut t = self.kind.table_of(&results, &indices);
        let def = self.kind.def();
        let robust = !self.options.robust.is_empty();
        t.usable = def.usable && !robust;
        if robust {
            return t;
        }
        if let Some((x, text)) = self.kind.current(&self.base, &self.ga) {
            let matches =
                |r: &PointResult| r.params.first().is_some_and(|p| (p.1 - x).abs() < 1e-9);
            let own = |k: usize| {
                let d = &self.points[indices[k]].design;
                d.motor == self.base.motor
                    && d.powertrain.configuration == self.base.powertrain.configuration
            };
            let rows: Vec<usize> = (0..results.len())
                .filter(|&k| matches(&results[k]))
                .collect();
            let row = rows
                .iter()
                .copied()
                .find(|&k| own(k))
                .or(rows.first().copied());
            t.current = Some(CurrentMark {
                x,
                text,
                row: row.filter(|&r| r < t.rows.len()),
            });
        }
        if def.choice {
            // The three best by score, for the robustness check.
            let mut ranked: Vec<(usize, f64)> = results
                .iter()
                .zip(&indices)
                .filter_map(|(r, &i)| r.best.as_ref().map(|b| (i, super::basis::score(&b.result))))
                .collect();
            ranked.sort_by(|a, b| b.1.total_cmp(&a.1));
            t.best_points = ranked.iter().take(3).map(|x| x.0).collect();
            self.edges(&results, &mut t);
        }
        t
    }

    /// A best point on the edge of the swept range: a finding per curve, and the range
    /// reaching further that way as the table's extension.
    fn edges(&self, results: &[PointResult], t: &mut Table) {
        let (Some(sweep), Some(range)) = (self.kind.def().sweep, self.range) else {
            return;
        };
        let grouped = matches!(self.kind.plot(), PlotSpec::Lines(l) if l.grouped);
        let key = |label: &str| {
            if grouped {
                label.rsplit_once(' ').map_or(label, |(a, _)| a).to_string()
            } else {
                String::new()
            }
        };
        let mut best: Vec<(String, usize, f64)> = Vec::new();
        for (i, r) in results.iter().enumerate() {
            let Some(v) = r.best.as_ref().map(|b| super::basis::score(&b.result)) else {
                continue;
            };
            let k = key(&r.label);
            match best.iter_mut().find(|b| b.0 == k) {
                Some(b) if v > b.2 => *b = (k, i, v),
                Some(_) => {}
                None => best.push((k, i, v)),
            }
        }
        let (mut lo, mut hi) = (range[0], range[1]);
        for (k, i, _) in &best {
            let Some(x) = results[*i].params.first().map(|p| p.1) else {
                continue;
            };
            let (down, up) = (
                (x - range[0]).abs() < 1e-9 && range[0] > sweep.limits[0],
                (x - range[1]).abs() < 1e-9 && range[1] < sweep.limits[1],
            );
            if !(down || up) {
                continue;
            }
            if down {
                lo = (range[0] - sweep.extend_by).max(sweep.limits[0]);
            }
            if up {
                hi = (range[1] + sweep.extend_by).min(sweep.limits[1]);
            }
            let whose = if k.is_empty() {
                "the best".to_string()
            } else {
                format!("{k}'s best")
            };
            t.findings.push(format!(
                "{whose}, {}, is at the edge of the swept range ({} to {}): a {} {} may score more; sweep further to see",
                (sweep.words)(x),
                (sweep.words)(range[0]),
                (sweep.words)(range[1]),
                if up { "higher" } else { "lower" },
                sweep.what
            ));
        }
        if [lo, hi] != range {
            t.extension = Some(Extension {
                range: [lo, hi],
                text: format!(
                    "Sweep {} from {} to {} and run again",
                    sweep.plural,
                    (sweep.words)(lo),
                    (sweep.words)(hi)
                ),
            });
        }
    }

    /// The robustness check's answer, for a run of it (None for a study's own run).
    pub fn robustness(&self) -> Option<Robustness> {
        if self.options.robust.is_empty() {
            return None;
        }
        let mut results = vec![None; self.points.len()];
        for &i in &self.order {
            results[i] = self.results[i].clone();
        }
        debug_assert_eq!(self.points.len(), self.candidates.len() * PER_CANDIDATE);
        Some(Robustness::of(
            self.kind.name(),
            self.candidates.clone(),
            &results,
        ))
    }
}
