//! The DP bound on the default design and track, both configurations (for tuning).
use mileage_studio::optimize::bound::{solve, solve_with_refinement, BoundSettings};
use mileage_studio::powertrain::Configuration;
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};
fn main() {
    let mut d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).expect("track");
    for cfg in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
        d.powertrain.configuration = cfg;
        let mut sim = Simulator::new(&d, &t).expect("sim");
        let t0 = std::time::Instant::now();
        let r = solve_with_refinement(&mut sim, &BoundSettings::default()).expect("bound");
        println!(
            "{cfg:?} refined: bound {:.1} J ({:.1} km/m3), coarse {:.1} J, fine {:.1} J, error {:.3} % ({:.2} s)",
            r.hydrogen_j, r.km_per_m3, r.coarse.hydrogen_j, r.fine.hydrogen_j, r.discretisation_error_pct, t0.elapsed().as_secs_f64()
        );
        for s in [
            BoundSettings::default(),
            BoundSettings {
                speed_step_mps: 0.05,
                current_step_a: 2.5,
                ..Default::default()
            },
        ] {
            let t0 = std::time::Instant::now();
            let b = solve(&mut sim, &s).expect("bound");
            println!(
                "{cfg:?} dv={} di={}: bound {:.1} J; DP H={:.0} J T={:.1} s λ={:.2}; resim H={:.0} J T={:.1} s feasible={} km/m3={:.1} sections={} ({:.2} s)",
                s.speed_step_mps, s.current_step_a, b.hydrogen_j, b.dp_objective_j, b.dp_lap_time_s, b.lambda_j_per_s, b.result.energy_j.hydrogen, b.result.lap_time_s,
                b.result.feasible, b.result.km_per_m3, b.strategy.sections.len(), t0.elapsed().as_secs_f64()
            );
        }
    }
}
