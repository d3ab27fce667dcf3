//! The optimiser: a mixed-integer genetic algorithm over the Adaptive Sections strategy
//! (docs/model.md#genetic-algorithm, the seed's 4.8) and, optionally, the powertrain choices (overall
//! gear ratio, motor from the catalogue); and in [`bound`] a dynamic-programming solver
//! that gives the least hydrogen any strategy could reach on its discretisation.
//!
//! ## The genetic algorithm
//!
//! An individual with `N` active sections (`N − 1` motoring, the last braking to the
//! stop) carries the genes `[x_2…x_{N−1}, x_N, d_1…d_{N−1}, I_1…I_{N−1}, J_1…J_{N−1}]`
//! (section 1 starts at the standing start; `J` are the end currents of sections that ramp
//! linearly from `I` to `J`, left out with `ramps: false` for the seed's constant
//! currents), plus a gear-ratio gene and a motor-index gene when those are searched; the
//! [`genome`] module is the one place that knows where each gene lives.
//! Ramps are the default because the DP optimum ramps: it starts hard and eases off, and
//! builds the current up the climb; constant sections cannot follow it and stayed 2.4–3.4 %
//! from the bound on the default design, ramps come within about 1 %. Positions and lengths are whole metres, currents are stepped finely
//! (`current_step_a`), the motor index is an integer; the ratio is stepped too.
//!
//! - **Repair** keeps every individual inside the lap and the sections in order without
//!   overlap (sort by start, push starts past the previous end, shrink what no longer
//!   fits), and writes the repaired genes back (Lamarckian repair).
//! - **Penalties** for what repair cannot fix — lap time, speed, traction,
//!   stall, missed stop, fuel-cell power — are graded in joules of hydrogen, so the search
//!   can walk from infeasible to feasible. Only feasible individuals can become the
//!   reported best, which is re-simulated without penalties; if none is found, the
//!   optimiser says so.
//! - **Operators**: tournament selection, blend (BLX-α) crossover, Gaussian mutation with
//!   a step that shrinks over the run, elitism, and a final pattern-search polish of the
//!   best feasible individual (a memetic step). All are settings with defaults.
//! - **Reproducible**: one seeded xoshiro256++ stream, no clock, no threads, and portable
//!   maths, so the same seed gives the same result bit for bit natively and in wasm.
//! - **Stepped**: [`Optimizer::step`] runs some generations and returns [`Progress`]; the
//!   search can stop between steps and resume. The page's worker and the command line
//!   both drive this one API.
//! - **Batched**: a generation's laps are one batch ([`Optimizer::ask`], then
//!   [`Optimizer::tell`] their [`Outcome`]s, or [`Optimizer::step_with`] an
//!   [`Evaluate`]r), so the command line's threads and the page's pool of workers can share
//!   them out; an outcome depends only on its genes, so the result is the same bit for bit
//!   for any number of threads or workers.
//!
//! ## Where things are
//!
//! - `settings`: [`GaSettings`] and [`GearGene`], with defaults and validation.
//! - [`genome`]: the gene layout, bounds, random initialisation, repair, decoding and
//!   extraction from a strategy.
//! - [`penalty_j`]: the graded penalties.
//! - `evaluate`: [`Evaluator`] (genes → lap → [`Outcome`]) and the [`Evaluate`] trait.
//! - `ga`: the loop ([`Optimizer`]): selection, crossover, mutation, elitism; `ga/seed.rs`
//!   the seeds (the DP bound's among them), `ga/polish.rs` the final polish.
//! - `result`: [`Progress`] and [`Best`] (with [`Best::apply_to`] a design).
//! - `rng`: the seeded stream and its draws.
//! - [`attempt`]: planning the whole attempt, the first lap and the repeated one under one
//!   total time ([`attempt::plan_attempt`]).
//! - [`drivable`]: the best made drivable (switch points on landmarks, a few constant
//!   currents, no section too short) and what that costs.
//! - [`bound`]: the DP bound (its folder: the entry points in `mod.rs`, the kernel in
//!   `dp.rs`, the multiplier search in `lambda.rs`, the projection in `project.rs`).

pub mod attempt;
pub mod bound;
pub mod drivable;
mod evaluate;
mod ga;
pub mod genome;
mod penalty;
mod result;
pub(crate) mod rng;
mod settings;

pub use evaluate::{AttemptLapKind, Evaluate, Evaluator, Outcome};
pub use ga::{BoundSeeds, Optimizer};
pub use genome::{Genome, Layout};
pub use penalty::penalty_j;
pub use result::{Best, Progress};
pub use settings::{GaSettings, GearGene};

/// A small run of everything a default optimisation runs — a DP bound on a coarse grid
/// (its passes unlimited and limited to the sections), the GA seeded from it for two
/// generations of a small population, its polish — on the default design and track. It
/// answers nothing: a browser first compiles WebAssembly for a quick start and compiles a
/// function again for speed only once it has run a while, and a call already under way
/// keeps the code it began with (a DP pass is one long call). The page's workers run this
/// when they start, so the user's first optimisation or study runs at full speed. Returns
/// the laps it ran.
pub fn warm_up() -> Result<u64, crate::Error> {
    let track = crate::track::Track::builtin(crate::track::DEFAULT_TRACK)?;
    let design = crate::Design::default_design();
    let coarse = bound::BoundSettings {
        speed_step_mps: 1.0,
        current_step_a: 15.0,
        ..Default::default()
    };
    let settings = GaSettings {
        population: 12,
        generations: 2,
        polish_evaluations: 40,
        ..GaSettings::default()
    };
    let mut sim = crate::Simulator::new(&design, &track)?;
    let mut o = Optimizer::new(&design, &track, settings)?;
    let (b, mut physics) = bound::solve_keeping_physics(&mut sim, &coarse)?;
    o.seed_from_bound_with(&b, Some(&mut physics));
    Ok(o.step(2).evaluations)
}
