//! The default-grid DP bound on London and Silesia (193 s), both configurations, with its
//! time: `cargo run --release --example bound_cases`.
use mileage_studio::optimize::bound::{solve, BoundSettings};
use mileage_studio::powertrain::Configuration;
use mileage_studio::{Design, Simulator, Track};
fn main() {
    for (track_name, limit) in [
        ("synthetic-london-2016", None),
        ("silesia-ring-2025", Some(193.0)),
    ] {
        let t = Track::builtin(track_name).expect("built in");
        for cfg in [Configuration::ParallelHybrid, Configuration::FuelCellActive] {
            let mut d = Design::default_design();
            d.powertrain.configuration = cfg;
            if let Some(l) = limit {
                d.event.lap_time_limit_s = l;
            }
            let mut sim = Simulator::new(&d, &t).expect("sim");
            let t0 = std::time::Instant::now();
            let b = solve(&mut sim, &BoundSettings::default()).expect("bound");
            println!(
                "{track_name} {cfg:?}: bound {:.2} J, λ {:.2} J/s, μ {:?}, DP lap {:.2} s, resim {:.1} J ({:.3} s)",
                b.hydrogen_j, b.lambda_j_per_s, b.store_price, b.dp_lap_time_s, b.result.energy_j.hydrogen, t0.elapsed().as_secs_f64()
            );
        }
    }
}
