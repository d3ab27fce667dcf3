//! How sure a plan is when a person drives it (docs/model.md#driven-by-a-person): a Monte
//! Carlo over the design's attempt with the driver's and the car's tolerances — switch
//! points, currents, a late start, the mass — from a fixed seed, giving the distribution of
//! the score and of the attempt's time and the probability of running out of time, with its
//! confidence interval. `plan.rs`: the robust plan (the least margin a lap for which the
//! limit holds in a chosen share of the attempts); `view.rs`: the page's form, the report's
//! rows, the histograms.

use crate::error::{DesignError, Error};
use crate::log::matching::percentile;
use crate::optimize::rng::Rng;
use crate::sim::Simulator;
use crate::strategy::{Section, Strategy};
use crate::{Design, Track};
use serde::{Deserialize, Serialize};

mod plan;
mod view;
pub use plan::{parse_hold, robust_plan, Candidate, RobustPlan, RESOLUTION_S};
pub use view::{histogram, Bin, RobustnessChart, RobustnessForm, RobustnessView, BINS};

/// The tolerances a sample is drawn within: each is the half-width of a uniform
/// distribution around the plan (0: exactly as planned).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Where the driver switches the motor on or off, ± m, drawn for every switch of every
    /// lap (the first lap's start at the line stays where it is).
    pub switch_m: f64,
    /// The current the driver holds, ± A, drawn for every section of every lap (its start
    /// and its end current moved together).
    pub current_a: f64,
    /// A late start on the grid, 0 to this many seconds (the attempt's clock runs).
    pub start_delay_s: f64,
    /// The car's mass on the day (driver, ballast, fuel), ± kg, drawn once an attempt.
    pub mass_kg: f64,
    /// The wind on the day, ± m/s around the design's mean speed, drawn once an attempt
    /// (never below calm), from the design's direction — or, in a calm design, a speed
    /// from 0 to this from a direction drawn uniformly; 0 by default (a gust figure is a good value: the
    /// command line takes the design's `gust_m_s` when it is not given). Needs a track
    /// with map coordinates when above 0 (docs/model.md#wind).
    pub wind_m_s: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            switch_m: 10.0,
            current_a: 0.5,
            start_delay_s: 3.0,
            mass_kg: 2.0,
            wind_m_s: 0.0,
        }
    }
}

impl Tolerances {
    /// Every tolerance zero: every sample is the plan itself.
    pub fn none() -> Tolerances {
        Tolerances {
            switch_m: 0.0,
            current_a: 0.0,
            start_delay_s: 0.0,
            mass_kg: 0.0,
            wind_m_s: 0.0,
        }
    }

    fn validate(&self) -> Result<(), Error> {
        for (field, v, max, unit) in [
            ("the switch-point tolerance", self.switch_m, 200.0, "m"),
            ("the current tolerance", self.current_a, 50.0, "A"),
            ("the start-delay tolerance", self.start_delay_s, 120.0, "s"),
            ("the mass tolerance", self.mass_kg, 100.0, "kg"),
            ("the wind tolerance", self.wind_m_s, 30.0, "m/s"),
        ] {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(DesignError::Invalid {
                    field: field.into(),
                    message: format!(
                        "{v} {unit} is not a tolerance: give a number from 0 to {max} {unit}"
                    ),
                }
                .into());
            }
        }
        Ok(())
    }
}

/// The Monte Carlo's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobustnessSettings {
    /// Attempts drawn.
    pub samples: usize,
    /// Random seed: the same seed gives the same samples.
    pub seed: u64,
    /// The tolerances.
    pub tolerances: Tolerances,
}

impl Default for RobustnessSettings {
    fn default() -> Self {
        RobustnessSettings {
            samples: 500,
            seed: 1,
            tolerances: Tolerances::default(),
        }
    }
}

/// One drawn attempt.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// The attempt's time, its late start included, s.
    pub time_s: f64,
    /// Its score (km/kWh or km/m³).
    pub score: f64,
    /// Its energy, J.
    pub energy_j: f64,
    /// Every lap finished without a breach and within the limit.
    pub valid: bool,
    /// Every lap finished (none stalled or stopped short).
    pub finished: bool,
    /// Finished, but over the attempt's time limit.
    pub time_limit_missed: bool,
}

/// The distribution over the drawn attempts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Robustness {
    /// The settings it was drawn with.
    pub settings: RobustnessSettings,
    /// The plan as planned (every tolerance zero).
    pub nominal: Sample,
    /// The attempt's time limit, s.
    pub time_limit_s: f64,
    /// The score's unit.
    pub score_unit: &'static str,
    /// Share of the samples over the time limit.
    pub p_time_limit_missed: f64,
    /// Its 95 % confidence interval (Wilson score interval), low and high.
    pub p_time_limit_missed_ci95: (f64, f64),
    /// Share of the samples with any breach (time included).
    pub p_invalid: f64,
    /// Share of the samples in which a lap did not finish (a stall, a stop short of the
    /// line).
    pub p_not_finished: f64,
    /// The score's 5th, 25th, 50th, 75th and 95th percentiles.
    pub score_quantiles: [f64; 5],
    /// The attempt time's 5th, 25th, 50th, 75th and 95th percentiles, s.
    pub time_quantiles: [f64; 5],
    /// The samples in order.
    pub samples: Vec<Sample>,
    /// The finding in words.
    pub finding: String,
}

/// The percentiles [`Robustness`] reports.
pub const QUANTILES: [f64; 5] = [0.05, 0.25, 0.5, 0.75, 0.95];

/// Draw `settings.samples` attempts of the design's plan (its `first_lap_strategy`,
/// `strategy` and `last_lap_strategy` as the attempt drives them) with the tolerances.
pub fn robustness(
    design: &Design,
    track: &Track,
    settings: &RobustnessSettings,
) -> Result<Robustness, Error> {
    settings.tolerances.validate()?;
    if settings.samples == 0 || settings.samples > 100_000 {
        return Err(DesignError::Invalid {
            field: "the number of samples".into(),
            message: format!(
                "{} samples: give a whole number from 1 to 100,000",
                settings.samples
            ),
        }
        .into());
    }
    let mut sim = Simulator::new(design, track)?;
    let repeated = design.strategy.clone();
    let first = design
        .first_lap_strategy
        .clone()
        .unwrap_or(repeated.clone());
    let last = design.last_lap_strategy.clone();
    for s in [Some(&first), Some(&repeated), last.as_ref()]
        .into_iter()
        .flatten()
    {
        sim.check_strategy(s)?;
    }
    let n = sim.attempt_lap_count() as usize;
    let plan: Vec<&Strategy> = (1..=n)
        .map(|k| match (k, &last) {
            (1, _) => &first,
            (k, Some(l)) if k == n && n > 1 => l,
            _ => &repeated,
        })
        .collect();
    let lap_m = track.length_m;
    let limit = sim.attempt_limit_s();
    let run = |sim: &mut Simulator, laps: &[&Strategy], delay: f64| -> Sample {
        let ran = sim.laps_of(laps, None);
        let a = sim.attempt_result(&ran, delay);
        Sample {
            time_s: a.total_time_s,
            score: a.score,
            energy_j: a.energy_j,
            valid: a.feasible,
            finished: ran.len() == n && ran.iter().all(|l| l.completed),
            time_limit_missed: ran.len() == n
                && ran.iter().all(|l| l.completed)
                && a.total_time_s > limit + 1e-9,
        }
    };
    let nominal = run(&mut sim, &plan, 0.0);
    let tol = settings.tolerances;
    let mut rng = Rng::new(settings.seed);
    let mut samples = Vec::with_capacity(settings.samples);
    let mass0 = design.vehicle.vehicle_mass_kg;
    let wind0 = design.environment.wind;
    let draw = |rng: &mut Rng, half: f64| {
        if half > 0.0 {
            half * (2.0 * rng.uniform() - 1.0)
        } else {
            0.0
        }
    };
    for _ in 0..settings.samples {
        let dm = draw(&mut rng, tol.mass_kg);
        let delay = if tol.start_delay_s > 0.0 {
            tol.start_delay_s * rng.uniform()
        } else {
            0.0
        };
        let laps: Vec<Strategy> = plan
            .iter()
            .enumerate()
            .map(|(k, s)| {
                // A lap from rest (lap 1, or every lap of laps from a stop) still starts
                // motoring at the line.
                let from_rest = k == 0 || !sim.flying_laps();
                perturbed(s, from_rest, lap_m, &tol, &mut |h| draw(&mut rng, h))
            })
            .collect();
        // The day's wind, drawn only when it has a tolerance (the other draws stay as
        // they were without it).
        let wind = (tol.wind_m_s > 0.0).then(|| {
            let mut w = wind0;
            if wind0.is_calm() {
                // A calm forecast: any wind up to the tolerance, from anywhere.
                w.speed_m_s = tol.wind_m_s * rng.uniform();
                w.from_deg = 360.0 * rng.uniform();
            } else {
                w.speed_m_s = (wind0.speed_m_s + draw(&mut rng, tol.wind_m_s)).max(0.0);
            }
            w
        });
        let refs: Vec<&Strategy> = laps.iter().collect();
        let sample = if dm != 0.0 || wind.is_some() {
            let mut d = design.clone();
            d.vehicle.vehicle_mass_kg = (mass0 + dm).max(1.0);
            if let Some(w) = wind {
                d.environment.wind = w;
            }
            let mut s = Simulator::new(&d, track)?;
            run(&mut s, &refs, delay)
        } else {
            run(&mut sim, &refs, delay)
        };
        samples.push(sample);
    }
    let k = samples.iter().filter(|s| s.time_limit_missed).count();
    let m = samples.len() as f64;
    let p = k as f64 / m;
    let invalid = samples.iter().filter(|s| !s.valid).count() as f64 / m;
    let not_finished = samples.iter().filter(|s| !s.finished).count() as f64 / m;
    let quantiles = |mut v: Vec<f64>| -> [f64; 5] {
        v.sort_by(f64::total_cmp);
        QUANTILES.map(|q| percentile(&v, 100.0 * q).unwrap_or(f64::NAN))
    };
    let score_quantiles = quantiles(samples.iter().map(|s| s.score).collect());
    let time_quantiles = quantiles(samples.iter().map(|s| s.time_s).collect());
    let ci = wilson(k, samples.len());
    let unit = sim.score(lap_m, 1.0).1;
    let mut finding = finding(
        p,
        ci,
        k,
        samples.len(),
        &score_quantiles,
        &nominal,
        unit,
        limit,
    );
    if not_finished > 0.0 {
        finding.push_str(&format!(
            " In {:.1} % of them a lap did not finish at all (a stall or a stop short of the line).",
            100.0 * not_finished
        ));
    }
    Ok(Robustness {
        settings: *settings,
        nominal,
        time_limit_s: limit,
        score_unit: unit,
        p_time_limit_missed: p,
        p_time_limit_missed_ci95: ci,
        p_invalid: invalid,
        p_not_finished: not_finished,
        score_quantiles,
        time_quantiles,
        samples,
        finding,
    })
}

/// `s` as a driver with the tolerances drives it: each switch point and each section's
/// current moved by a draw, sections kept in order within the lap and at least a metre
/// long; lap 1 still starts motoring at the line (`from_rest`).
fn perturbed(
    s: &Strategy,
    from_rest: bool,
    lap_m: f64,
    tol: &Tolerances,
    draw: &mut dyn FnMut(f64) -> f64,
) -> Strategy {
    let mut out = Vec::with_capacity(s.sections.len());
    let mut prev_end = 0.0f64;
    for (k, sec) in s.sections.iter().enumerate() {
        match *sec {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } => {
                let keep_start = from_rest && k == 0 && start_m == 0.0;
                let ds = if keep_start { 0.0 } else { draw(tol.switch_m) };
                let de = draw(tol.switch_m);
                let dc = draw(tol.current_a);
                let start = (start_m + ds).max(prev_end).min(lap_m - 1.0);
                let end = (start_m + length_m + de).min(lap_m).max(start + 1.0);
                out.push(Section::Motor {
                    start_m: start,
                    length_m: end - start,
                    current_a: (current_a + dc).max(0.0),
                    current_end_a: current_end_a.map(|c| (c + dc).max(0.0)),
                });
                prev_end = end;
            }
            Section::Brake { start_m } => {
                let b = (start_m + draw(tol.switch_m))
                    .max(prev_end)
                    .min(lap_m - 1.0);
                out.push(Section::Brake { start_m: b });
                prev_end = b;
            }
        }
    }
    Strategy { sections: out }
}

/// The Wilson score interval at 95 % for `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054f64;
    let (n, p) = (n as f64, k as f64 / n as f64);
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

#[allow(clippy::too_many_arguments)]
fn finding(
    p: f64,
    ci: (f64, f64),
    k: usize,
    n: usize,
    score_q: &[f64; 5],
    nominal: &Sample,
    unit: &str,
    limit: f64,
) -> String {
    let time = if k == 0 {
        format!(
            "None of the {n} attempts drawn ran out of time (at most 1 in {:.0} would, at 95 % confidence).",
            (1.0 / ci.1).floor().max(1.0)
        )
    } else if p <= 0.5 {
        format!(
            "1 attempt in {:.0} would run out of time ({k} of {n} drawn over {limit:.0} s; between {:.1} % and {:.1} % at 95 % confidence).",
            (1.0 / p).round(),
            100.0 * ci.0,
            100.0 * ci.1
        )
    } else {
        format!(
            "{:.0} % of attempts would run out of time ({k} of {n} drawn over {limit:.0} s; between {:.1} % and {:.1} % at 95 % confidence).",
            100.0 * p,
            100.0 * ci.0,
            100.0 * ci.1
        )
    };
    format!(
        "{time} The score would be between {:.1} and {:.1} {unit} in 9 attempts of 10 (the plan as planned: {:.1} {unit}).",
        score_q[0], score_q[4], nominal.score
    )
}
