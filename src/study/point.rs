//! One study point: its design and GA settings, its searches — the point's own DP bound
//! solved once ([`prepare_point`]), then one seeded GA per random seed from it
//! ([`search_seed`]), as `mileage optimize` runs it — and its result: the best of its
//! seeds, every seed's figures, and the gap to that bound ([`point_results`]).

use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::{Best, BoundSeeds, Evaluator, GaSettings, Optimizer};
use crate::track::Track;
use serde::{Deserialize, Serialize};

/// One point of a study.
#[derive(Debug, Clone)]
pub struct Point {
    /// What it is.
    pub label: String,
    /// The design at this point.
    pub design: Design,
    /// GA settings (its `seed` is the first seed's; seed `k` searches with `seed + k`).
    pub ga: GaSettings,
    /// The swept parameters and their values.
    pub params: Vec<(&'static str, f64)>,
}

/// One seed's search of a point: its GA seed, the laps it took and its best.
#[derive(Debug, Clone, Serialize)]
pub struct SeedResult {
    /// The GA's random seed.
    pub seed: u64,
    /// GA laps this search took.
    pub evaluations: u64,
    /// Its best strategy and lap (without the trace), or None if it found no feasible
    /// strategy.
    #[serde(skip)]
    pub best: Option<Best>,
    /// Its best's hydrogen per lap, g (a battery car: its joulemeter's energy, Wh).
    pub hydrogen_g: Option<f64>,
    /// Its best's score, km/m³ (a battery car: km/kWh).
    pub km_per_m3: Option<f64>,
}

/// The outcome of one point.
#[derive(Debug, Clone, Serialize, Default)]
pub struct PointResult {
    /// The point's label.
    pub label: String,
    /// Swept parameters.
    pub params: Vec<(&'static str, f64)>,
    /// The optimum: the best of its seeds' (least scored energy: hydrogen, or the joulemeter's), with its trace; None if no
    /// seed's GA found a feasible strategy.
    pub best: Option<Best>,
    /// GA evaluations used, over every seed.
    pub evaluations: u64,
    /// Why no strategy can meet the lap-time limit at this point, when the fastest lap
    /// there can be ([`crate::Simulator::fastest_lap`]) rules it out (the point was then
    /// not searched).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub out_of_reach: Option<String>,
    /// The point's DP bound as a score, km/m³ (the DP's estimate of the best any strategy scores), when its
    /// search solved it and it holds as a true bound (not with regeneration or mid-lap
    /// stops).
    pub bound_km_per_m3: Option<f64>,
    /// How much more hydrogen the best strategy found uses than that bound, %: how far
    /// the search ended from the least any strategy could use.
    pub gap_to_bound_pct: Option<f64>,
    /// Whether the bound was solved again on a grid twice as fine because the point's
    /// best used less than the first grid's figure (the bound and the gap are then the
    /// finer grid's; docs/model.md#gap-to-the-bound).
    #[serde(default)]
    pub bound_refined: bool,
    /// The point's proven floor as a score, km/m³: the best any valid lap can score there
    /// (docs/model.md#the-proven-floor).
    #[serde(default)]
    pub floor_km_per_m3: Option<f64>,
    /// Each seed's search, in seed order (empty for a result made by hand).
    pub seeds: Vec<SeedResult>,
    /// The point's design's own strategy, kept as it is and simulated at the point (the
    /// wind study's calm plan on a windy day); none where it cannot run there.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub own: Option<OwnLap>,
    /// Whether the point's design is battery-electric: its figures are then the
    /// joulemeter's (Wh, km/kWh) under the hydrogen names, and its table renames them
    /// ([`super::basis`]).
    #[serde(default)]
    pub battery: bool,
}

/// A point's design's own strategy simulated at the point: its figures in the study's
/// units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OwnLap {
    /// Scored energy per lap: hydrogen in g, or a battery car's joulemeter energy in Wh.
    pub energy_per_lap: f64,
    /// Score: km/m³, or km/kWh for a battery car.
    pub score: f64,
    /// Lap time, s.
    pub lap_time_s: f64,
    /// Whether the lap completes within every rule (the lap-time limit among them).
    pub valid: bool,
}

/// What every search of a point starts from, worked out once per point (the bound does
/// not depend on the random seed): whether the point is out of reach, its DP bound and
/// the seeds the bound gives the GA. A pool worker sends it back as JSON and the
/// searches of the point's seeds, on any worker, take it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointStart {
    /// The fastest lap there can be misses the lap-time limit: no search is run.
    pub out_of_reach: bool,
    /// The point's DP bound on hydrogen per lap, J, when it was solved and is a true
    /// bound (none with regeneration or mid-lap stops, which its controls leave out).
    pub bound_hydrogen_j: Option<f64>,
    /// The bound's seeds for the GA (None: no bound could be solved, and the GA searches
    /// unseeded over every planned generation).
    pub seeds: Option<BoundSeeds>,
}

/// What one search of a point hands back (a pool worker sends these to the handle that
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

/// Optimise one point from one seed (its GA settings' own).
pub fn run_point(point: &Point, track: &Track) -> Result<PointResult, Error> {
    point_result(point, track, &search_point(point, track)?)
}

/// The search of one point from its GA settings' own seed: [`prepare_point`], then
/// [`search_seed`] 0. A worker sends its answer back; [`point_result`] turns it into the
/// point's result wherever it runs, so a study is the same whichever worker ran which
/// point.
///
/// The search is the one `mileage optimize` runs on the point's design: it starts from
/// the design's own DP bound (the default grid) and stops once converged, so a point
/// scores what optimising its design alone scores. A point whose bound cannot be solved
/// (no lap on the bound's grid meets the limit) is searched unseeded, over every planned
/// generation. A point whose [fastest lap there can be](crate::Simulator::fastest_lap)
/// misses the limit has no feasible strategy, and is not searched (0 laps), unless its GA
/// searches the powertrain too.
pub fn search_point(point: &Point, track: &Track) -> Result<PointSearch, Error> {
    search_seed(point, track, &prepare_point(point, track)?, 0)
}

/// What every search of a point starts from: whether the fastest lap there can be rules
/// it out, and else its DP bound (the default grid) and the seeds it gives the GA
/// ([`BoundSeeds`]), solved once for all its seeds.
pub fn prepare_point(point: &Point, track: &Track) -> Result<PointStart, Error> {
    // The evaluator the searches will have (its settings checked here first).
    let eval = Evaluator::for_design(&point.design, track, &point.ga)?;
    let mut sim = crate::Simulator::new(&point.design, track)?;
    if fixed_powertrain(point) && sim.cannot_meet_time_limit().is_some() {
        return Ok(PointStart {
            out_of_reach: true,
            ..PointStart::default()
        });
    }
    let Ok((b, mut physics)) =
        crate::optimize::bound::solve_keeping_physics(&mut sim, &Default::default())
    else {
        return Ok(PointStart::default());
    };
    let seeds = BoundSeeds::of(&eval, point.ga.ramps, &b, Some(&mut physics));
    Ok(PointStart {
        out_of_reach: false,
        // A bound of a GA that also searches the powertrain is the design's own
        // powertrain's, not one for every strategy the GA could find.
        bound_hydrogen_j: (b.exact && fixed_powertrain(point)).then_some(b.hydrogen_j),
        seeds: Some(seeds),
    })
}

/// The GA settings of seed `k` of a point: its own, with the random seed `seed + k`.
pub(crate) fn seed_settings(ga: &GaSettings, k: usize) -> GaSettings {
    GaSettings {
        seed: ga.seed.wrapping_add(k as u64),
        ..ga.clone()
    }
}

/// Seed `k`'s search of a point from what [`prepare_point`] found: the GA with the random
/// seed `seed + k`, seeded from the bound, stopped once converged, then polished. A point
/// out of reach is not searched (0 laps).
pub fn search_seed(
    point: &Point,
    track: &Track,
    start: &PointStart,
    k: usize,
) -> Result<PointSearch, Error> {
    if start.out_of_reach {
        return Ok(PointSearch::default());
    }
    let mut o = Optimizer::new(&point.design, track, seed_settings(&point.ga, k))?;
    if let Some(s) = &start.seeds {
        o.seed_from_bound_seeds(s);
    }
    let p = o.step(point.ga.generations);
    Ok(PointSearch {
        genes: o.best_genes().map(<[f64]>::to_vec),
        evaluations: p.evaluations,
        bound_hydrogen_j: start.bound_hydrogen_j,
    })
}

/// Whether a point's GA keeps its design's gear ratio and motor (the fastest lap there can
/// be then speaks for every strategy it could find).
fn fixed_powertrain(point: &Point) -> bool {
    point.ga.gear_ratio.is_none() && point.ga.motors.is_empty()
}

/// A point's result from one search ([`search_point`]): [`point_results`] of it alone.
pub fn point_result(
    point: &Point,
    track: &Track,
    search: &PointSearch,
) -> Result<PointResult, Error> {
    point_results(point, track, std::slice::from_ref(search))
}

/// A point's result from its seeds' searches, in seed order (seed `k` the `k`-th): each
/// seed's best genes re-simulated on a new evaluator of the point's design, the best of
/// them (least scored energy; the first of equals) kept with its trace as the point's optimum,
/// its gap to the bound, and every seed's figures.
pub fn point_results(
    point: &Point,
    track: &Track,
    searches: &[PointSearch],
) -> Result<PointResult, Error> {
    let found = searches.iter().any(|s| s.genes.is_some());
    let battery =
        point.design.powertrain.configuration == crate::powertrain::Configuration::BatteryElectric;
    let out_of_reach = if !found && fixed_powertrain(point) {
        let sim = crate::Simulator::new(&point.design, track)?;
        sim.cannot_meet_time_limit().map(|f| {
            match crate::optimize::bound::no_lap_meets(sim.target_time_s(), &f) {
                DesignError::Invalid { message, .. } => message,
                other => other.to_string(),
            }
        })
    } else {
        None
    };
    let mut e = crate::optimize::Evaluator::for_design(&point.design, track, &point.ga)?;
    let mut seeds = Vec::with_capacity(searches.len());
    let mut best: Option<(usize, Best)> = None;
    for (k, s) in searches.iter().enumerate() {
        let b = match s.genes.as_deref() {
            Some(g) => {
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
        let h = b.as_ref().map(|b| b.result.scored_energy_j);
        if let (Some(h), Some(b)) = (h, &b) {
            if best
                .as_ref()
                .is_none_or(|(_, x)| h < x.result.scored_energy_j)
            {
                best = Some((k, b.clone()));
            }
        }
        let light = b.map(|mut b| {
            b.result.trace = None;
            b
        });
        seeds.push(SeedResult {
            seed: seed_settings(&point.ga, k).seed,
            evaluations: s.evaluations,
            hydrogen_g: light
                .as_ref()
                .map(|b| super::basis::energy_per_lap(&b.result)),
            km_per_m3: light.as_ref().map(|b| super::basis::score(&b.result)),
            best: light,
        });
    }
    let best = best.map(|(_, b)| b);
    let mut bound = searches
        .iter()
        .find_map(|s| s.bound_hydrogen_j)
        .filter(|h| h.is_finite() && *h > 0.0);
    // A best below the estimate says the grid is too coarse at this point: solve again
    // on the grid twice as fine and keep the lower (as `bound::refine_if_beaten` does).
    let mut bound_refined = false;
    if let (Some(h), Some(b)) = (bound, &best) {
        if b.result.scored_energy_j < h {
            use crate::optimize::bound;
            let mut sim = crate::Simulator::new(&point.design, track)?;
            let fine = bound::finer_settings(&sim, &Default::default());
            if let Ok(f) = bound::solve(&mut sim, &fine) {
                if f.exact && f.hydrogen_j < h {
                    bound = Some(f.hydrogen_j);
                    bound_refined = true;
                }
            }
        }
    }
    let gap_to_bound_pct = bound
        .zip(best.as_ref())
        .map(|(h, b)| crate::optimize::bound::gap(b.result.scored_energy_j, h, false).gap_pct);
    let floor_km_per_m3 = match &best {
        Some(b) => Some(point_floor(point, track, b)?),
        None => None,
    };
    let own = own_lap(point, track)?;
    Ok(PointResult {
        label: point.label.clone(),
        params: point.params.clone(),
        floor_km_per_m3,
        best,
        evaluations: searches.iter().map(|s| s.evaluations).sum(),
        out_of_reach,
        bound_km_per_m3: bound.map(|h| {
            if battery {
                super::basis::km_per_kwh(track.length_m, h)
            } else {
                point
                    .design
                    .environment
                    .hydrogen
                    .scores(track.length_m, h)
                    .km_per_m3
            }
        }),
        gap_to_bound_pct,
        bound_refined,
        seeds,
        own,
        battery,
    })
}

/// The point's design's own strategy at the point, judged at the lap-time limit; none
/// when the strategy does not fit the track (written for another lap).
fn own_lap(point: &Point, track: &Track) -> Result<Option<OwnLap>, Error> {
    let mut sim = crate::Simulator::new(&point.design, track)?;
    if sim.check_strategy(&point.design.strategy).is_err() {
        return Ok(None);
    }
    let r = sim.simulate(&point.design.strategy, false);
    Ok(Some(OwnLap {
        energy_per_lap: super::basis::energy_per_lap(&r),
        score: super::basis::score(&r),
        lap_time_s: r.lap_time_s,
        valid: r.completed && r.violations.is_empty(),
    }))
}

/// The proven floor of a point's design with its best's motor and gear ratio, as a score
/// (km/m³, or km/kWh for a battery car): what no valid lap there can beat.
fn point_floor(point: &Point, track: &Track, best: &Best) -> Result<f64, Error> {
    let mut sim = crate::Simulator::new(&point.design, track)?;
    let motor = crate::motor::find(&best.motor).ok();
    sim.set_powertrain(motor.as_ref(), Some(best.gear_ratio))?;
    Ok(crate::optimize::bound::floor(&sim).score)
}

/// Run points by index on this thread, each from one seed (the command line and the
/// page run studies through [`super::StudyRun`], which spreads seeds and points).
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
