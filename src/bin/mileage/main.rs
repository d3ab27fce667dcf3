//! `mileage`: the native command line over the Mileage Studio core.
//!
//! - `mileage simulate --design D [--track T] [--strategy S] [--json] [--trace out.csv]`
//! - `mileage simulate … --log LOG [--trace out.csv]` (the logged lap beside the simulated)
//! - `mileage track info T [--json]`
//! - `mileage log info LOG --track T [--speed-unit U] [--wheel-circumference-m M] [--json]`
//! - `mileage calibrate [--design D] [--track T] --log LOG [--log LOG]… [--coast FROM-TO]…
//!   [--fix crr|cda] [--fit-mass] [--json] [--out design.json]`
//! - `mileage motor map M [--csv] [--json]`
//! - `mileage optimize --design D [--track T] [--sections N] [--seed S] [--generations G]
//!   [--population P] [--threads K] [--json] [--out best.json]`
//! - `mileage bound --design D [--track T] [--json]`
//! - `mileage study NAME --design D [--threads K] [--csv out.csv] [--json] [--points 0,3]`
//! - `mileage study NAME … --shard K/N --out part-K.json` (one shard of the points, for a
//!   cluster) and `mileage study merge PARTS… [--out table.csv] [--json]`
//!
//! One module per command (`simulate`, `track`, `log`, `calibrate`, `motor`, `optimize`,
//! `bound`, `study`, and `shard` for a study's shards and their merge),
//! each with its arguments and its `run`; `pool` shares a generation's laps out over
//! threads; `args` holds the arguments several commands
//! share, `io` reading files and tracks, `output` the readable lap summary. The commands
//! compute nothing themselves: they parse, call the core, and print what it returns.
//! Errors go to stderr with a non-zero exit status.
//!
//! Native only: the argument parser, progress bars and Ctrl-C handling (the `cli`
//! feature's dependencies) do not build for wasm32, where this binary is an empty stub.

#[cfg(not(target_arch = "wasm32"))]
mod args;
#[cfg(not(target_arch = "wasm32"))]
mod bound;
#[cfg(not(target_arch = "wasm32"))]
mod calibrate;
#[cfg(not(target_arch = "wasm32"))]
mod io;
#[cfg(not(target_arch = "wasm32"))]
mod log;
#[cfg(not(target_arch = "wasm32"))]
mod motor;
#[cfg(not(target_arch = "wasm32"))]
mod optimize;
#[cfg(not(target_arch = "wasm32"))]
mod optimize_attempt;
#[cfg(not(target_arch = "wasm32"))]
mod output;
#[cfg(not(target_arch = "wasm32"))]
mod plan;
#[cfg(not(target_arch = "wasm32"))]
mod pool;
#[cfg(not(target_arch = "wasm32"))]
mod robustness;
#[cfg(not(target_arch = "wasm32"))]
mod shard;
#[cfg(not(target_arch = "wasm32"))]
mod simulate;
#[cfg(not(target_arch = "wasm32"))]
mod study;
#[cfg(not(target_arch = "wasm32"))]
mod track;

/// Mileage Studio: lap simulation and powertrain design for Shell Eco-marathon cars.
#[cfg(not(target_arch = "wasm32"))]
#[derive(clap::Parser)]
#[command(name = "mileage", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[cfg(not(target_arch = "wasm32"))]
#[derive(clap::Subcommand)]
enum Command {
    /// Simulate one lap of a design and print the result.
    Simulate(simulate::Args),
    /// Track tools.
    Track {
        #[command(subcommand)]
        command: track::Command,
    },
    /// Logged laps: what a log's import and match onto a track produced.
    Log {
        #[command(subcommand)]
        command: log::Command,
    },
    /// Fit rolling resistance and C_D·A to the coast-downs of a logged lap.
    Calibrate(calibrate::Args),
    /// Motor tools.
    Motor {
        #[command(subcommand)]
        command: motor::Command,
    },
    /// Optimise the strategy (and optionally gear and motor) with the genetic algorithm.
    Optimize(optimize::Args),
    /// The dynamic-programming bound: the least hydrogen any strategy could reach.
    Bound(bound::Args),
    /// Run a design study; every point re-optimised.
    Study(study::Args),
    /// The driver plan: each action at its place, with a landmark and the expected speed
    /// and time there.
    Plan(plan::Args),
    /// How sure the plan is when a person drives it: a Monte Carlo over the attempt with
    /// the driver's and the car's tolerances.
    Robustness(robustness::Args),
}

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    use clap::Parser;
    let result = match Cli::parse().command {
        Command::Simulate(a) => simulate::run(a),
        Command::Track { command } => track::run(command),
        Command::Log { command } => log::run(command),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Motor { command } => motor::run(command),
        Command::Optimize(a) => optimize::run(a),
        Command::Bound(a) => bound::run(a),
        Command::Study(a) => study::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Robustness(a) => robustness::run(a),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {}
