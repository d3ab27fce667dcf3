//! One study point: its design and GA settings, its search (the point's own DP bound,
//! then the seeded GA, as `mileage optimize` runs it) and its result with the gap to
//! that bound.

use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::{Best, GaSettings, Optimizer};
use crate::track::Track;
use serde::Serialize;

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
        .map(|(h, b)| crate::optimize::bound::gap(b.result.scored_energy_j, h, false).gap_pct);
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
