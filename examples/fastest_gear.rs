//! The fastest lap there can be for every catalogue motor and overall ratio 3:1 … 16:1 on
//! the default design and lap, and whether it rules the design out:
//! `cargo run --release --example fastest_gear`. With `BOUND=1` it also solves the DP
//! bound of the BG95 at 14:1 and over, where the gear study's search is weakest.
use mileage_studio::motor::catalogue;
use mileage_studio::optimize::bound;
use mileage_studio::{Design, Simulator, Track};

fn main() {
    let t = Track::builtin(mileage_studio::track::DEFAULT_TRACK).expect("track");
    let d = Design::default_design();
    for m in &catalogue() {
        for ratio in 3..=16 {
            let mut sim = Simulator::new(&d, &t).expect("sim");
            sim.set_powertrain(Some(m), Some(ratio as f64))
                .expect("powertrain");
            let f = sim.fastest_lap();
            let verdict = match (sim.cannot_meet_time_limit(), f.stalls_at_m) {
                (Some(_), Some(x)) => format!(": out of reach, stalls at {x:.0} m"),
                (Some(_), None) => ": out of reach".to_string(),
                (None, _) => String::new(),
            };
            println!(
                "{} {ratio}:1: fastest lap {:.1} s against {} s{verdict}",
                m.id,
                f.lap_time_s,
                sim.lap_time_limit_s()
            );
            if std::env::var_os("BOUND").is_some() && ratio >= 14 && m.id.starts_with("bg95") {
                match bound::solve(&mut sim, &Default::default()) {
                    Ok(b) => println!(
                        "  bound {:.1} J, λ {:.1} J/s, DP lap {:.1} s",
                        b.hydrogen_j, b.lambda_j_per_s, b.dp_lap_time_s
                    ),
                    Err(e) => println!("  bound: {e}"),
                }
            }
        }
    }
}
