//! Where the default optimisation's time goes (1 thread).
use mileage_studio::optimize::bound::{solve_keeping_physics, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::{Design, Simulator, Track};
use std::time::Instant;
fn main() {
    let d = Design::default_design();
    let t = Track::builtin(mileage_studio::track::DEFAULT_TRACK).expect("track");
    let t0 = Instant::now();
    let mut o = Optimizer::new(&d, &t, GaSettings::default()).expect("opt");
    let mut sim = Simulator::new(&d, &t).expect("sim");
    let t1 = Instant::now();
    let (b, mut physics) = solve_keeping_physics(&mut sim, &BoundSettings::default()).expect("b");
    let t2 = Instant::now();
    o.seed_from_bound_with(&b, Some(&mut physics));
    let t3 = Instant::now();
    let p = o.step(GaSettings::default().generations);
    let t4 = Instant::now();
    println!(
        "setup {:.3} s, bound {:.3} s, seeds {:.3} s, GA {:.3} s ({} laps, best {:?})",
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        (t3 - t2).as_secs_f64(),
        (t4 - t3).as_secs_f64(),
        p.evaluations,
        p.best_km_per_m3
    );
}
