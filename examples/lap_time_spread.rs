//! How much a driver's lap varies around an optimised strategy, and what keeping a
//! lap-time margin costs (the figures behind docs/model.md, "Lap-time margin").
//!
//! For each built-in track (with its own rules) the default design is optimised as
//! `mileage optimize` does (the bound first, then the seeded GA) with no margin and with
//! the default margin. The first optimum is then driven 400 times as a person would drive
//! it: every section's start and end moved by up to ±`EDGE_M` (uniform; a driver's marks and
//! reaction), every current off by up to ±`CURRENT_FRACTION` (the controller's setting),
//! and the car's C_D·A and C_rr off by up to ±`CAR_FRACTION` (wind, tyre temperature and
//! pressure on the day). It prints how much longer than the optimum those laps take.
//!
//! `cargo run --release --example lap_time_spread`
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::strategy::Section;
use mileage_studio::track::{rules, Track, BUILTIN_TRACKS, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator, Strategy};

/// How far a driver misses a section's start or end, m (±, uniform).
const EDGE_M: f64 = 5.0;
/// How far a current is off, as a fraction (±, uniform).
const CURRENT_FRACTION: f64 = 0.03;
/// How far C_D·A and C_rr are off on the day, as a fraction (±, uniform, each).
const CAR_FRACTION: f64 = 0.10;
/// Laps driven per track.
const LAPS: usize = 400;

/// A small deterministic stream (xorshift64*), uniform in [-1, 1).
struct Stream(u64);
impl Stream {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        2.0 * ((x >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// The optimum of `d` on `t` as `mileage optimize` finds it: (strategy, lap s, km/m³).
fn optimise(d: &Design, t: &Track) -> (Strategy, f64, f64) {
    let mut o = Optimizer::new(d, t, GaSettings::default()).expect("optimiser");
    let mut sim = Simulator::new(d, t).expect("simulator");
    let (b, mut physics) =
        bound::solve_keeping_physics(&mut sim, &BoundSettings::default()).expect("bound");
    o.seed_from_bound_with(&b, Some(&mut physics));
    o.step(GaSettings::default().generations);
    let best = o.best().expect("a feasible strategy");
    (best.strategy, best.result.lap_time_s, best.result.km_per_m3)
}

/// `s` as a driver drives it: each section's edges moved by up to ±`EDGE_M` (kept in
/// order and on the lap), each current off by up to ±`CURRENT_FRACTION`.
fn drive(s: &Strategy, rng: &mut Stream, lap_m: f64) -> Strategy {
    let mut out = s.clone();
    let mut prev_end = 0.0f64;
    for sec in &mut out.sections {
        match sec {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } => {
                let end = (*start_m + *length_m + EDGE_M * rng.next()).min(lap_m - 2.0);
                if *start_m > 0.0 {
                    *start_m = (*start_m + EDGE_M * rng.next()).max(prev_end);
                }
                *length_m = (end - *start_m).max(1.0);
                prev_end = *start_m + *length_m;
                *current_a *= 1.0 + CURRENT_FRACTION * rng.next();
                if let Some(e) = current_end_a {
                    *e *= 1.0 + CURRENT_FRACTION * rng.next();
                }
            }
            Section::Brake { start_m } => {
                *start_m = (*start_m + EDGE_M * rng.next()).clamp(prev_end, lap_m - 1.0)
            }
        }
    }
    out
}

fn main() {
    let mut rng = Stream(0x9E37_79B9_7F4A_7C15);
    for (name, _) in BUILTIN_TRACKS {
        let t = Track::builtin(name).expect("built-in track");
        let mut d = Design::default_design();
        if let Some((event, _)) = rules::rules_on_move(&d.event, DEFAULT_TRACK, name) {
            d.event = event;
        }
        let margin = d.event.lap_time_margin_s;
        d.event.lap_time_margin_s = 0.0;
        let (s, lap0, km0) = optimise(&d, &t);
        let mut with = d.clone();
        with.event.lap_time_margin_s = margin;
        let (_, lap_m, km_m) = optimise(&with, &t);
        println!(
            "{name} (limit {:.1} s): optimum {lap0:.1} s, {km0:.1} km/m³; with a {margin:.1} s margin {lap_m:.1} s, {km_m:.1} km/m³ ({:+.2} %)",
            d.event.lap_time_limit_s,
            100.0 * (km_m / km0 - 1.0)
        );
        // The optimum with no margin, driven as a person drives it: the driver's errors
        // alone, the day's alone, and both.
        for (what, driver, day) in [
            ("the driver's errors", true, false),
            ("the day's car", false, true),
            ("both", true, true),
        ] {
            let mut late = Vec::with_capacity(LAPS);
            let mut stopped = 0;
            for _ in 0..LAPS {
                let mut car = d.clone();
                if day {
                    car.vehicle.drag_coefficient *= 1.0 + CAR_FRACTION * rng.next();
                    car.tyres.rolling_resistance *= 1.0 + CAR_FRACTION * rng.next();
                }
                let driven = if driver {
                    drive(&s, &mut rng, t.length_m)
                } else {
                    s.clone()
                };
                let mut sim = Simulator::new(&car, &t).expect("simulator");
                sim.check_strategy(&driven)
                    .expect("a strategy kept in order");
                let r = sim.simulate(&driven, false);
                if r.completed {
                    late.push(r.lap_time_s - lap0);
                } else {
                    stopped += 1;
                }
            }
            late.sort_by(f64::total_cmp);
            let q = |p: f64| late[((late.len() - 1) as f64 * p).round() as usize];
            let mean = late.iter().sum::<f64>() / late.len() as f64;
            let sd = (late.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>()
                / late.len() as f64)
                .sqrt();
            println!(
                "  {what}: {} laps of {LAPS} finished ({stopped} stopped short); later than the optimum by mean {mean:+.2} s, sd {sd:.2} s, median {:+.2} s, 90 % {:+.2} s, 95 % {:+.2} s, max {:+.2} s",
                late.len(),
                q(0.5),
                q(0.9),
                q(0.95),
                q(1.0)
            );
        }
    }
}
