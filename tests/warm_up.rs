#![cfg(not(target_arch = "wasm32"))]
//! The workers' warm-up runs the optimisation's code through to its end and leaves
//! nothing behind: a design optimised after it gives what it gives without it.

use mileage_studio::optimize::{warm_up, GaSettings, Optimizer};
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::Design;

#[test]
fn the_warm_up_runs_a_small_seeded_optimisation_and_changes_nothing_after_it() {
    let d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let settings = GaSettings {
        population: 20,
        generations: 3,
        polish_evaluations: 30,
        ..GaSettings::default()
    };
    let run = || {
        let mut o = Optimizer::new(&d, &t, settings.clone()).unwrap();
        let p = o.step(3);
        (p.evaluations, p.best_fitness_j.to_bits())
    };
    let before = run();
    // Two seeded generations of twelve, the seeds' laps and the polish: more than the
    // population alone, and the polish ran (the run finished).
    let laps = warm_up().unwrap();
    assert!(laps > 24, "{laps} laps");
    assert_eq!(run(), before);
}
