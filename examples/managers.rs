//! Compare the hybrid's energy managers on the default lap and Silesia, and the optimal
//! manager against the reference dynamic programme: `cargo run --release --example managers`.
use mileage_studio::powertrain::{self, reference, Configuration, EnergyManager};
use mileage_studio::{Design, Simulator, Track};

fn main() {
    let d0 = Design::default_design();
    for track in ["synthetic-london-2016", "silesia-ring-2025"] {
        let t = Track::builtin(track).expect("built in");
        let mut d = d0.clone();
        if track != d0.track {
            d.strategy = mileage_studio::Strategy {
                sections: vec![
                    mileage_studio::Section::motor(0.0, 220.0, 30.0),
                    mileage_studio::Section::motor(500.0, 200.0, 20.0),
                    mileage_studio::Section::motor(950.0, 150.0, 20.0),
                    mileage_studio::Section::Brake { start_m: 1300.0 },
                ],
            };
        }
        for (name, cfg, mgr) in [
            (
                "fuel cell active",
                Configuration::FuelCellActive,
                EnergyManager::default(),
            ),
            (
                "hybrid, constant power",
                Configuration::ParallelHybrid,
                EnergyManager::ConstantPower,
            ),
            (
                "hybrid, on/off",
                Configuration::ParallelHybrid,
                EnergyManager::OnOff { band_j: 500.0 },
            ),
            (
                "hybrid, optimal",
                Configuration::ParallelHybrid,
                EnergyManager::default(),
            ),
        ] {
            d.powertrain.configuration = cfg;
            d.powertrain.energy_manager = mgr;
            let mut sim = Simulator::new(&d, &t).expect("sim");
            let lap = sim.simulate(&d.strategy, false);
            println!(
                "{track:22} {name:24} {:8.1} J  {:6.1} km/m³  cycles {:3}  swing {:7.0} J  feasible {}",
                lap.energy_j.hydrogen, lap.km_per_m3, lap.power_cycles,
                lap.supercap.max_j - lap.supercap.min_j, lap.feasible
            );
        }
        // The optimal manager against the reference on this lap's demand.
        d.powertrain.configuration = Configuration::ParallelHybrid;
        let mut sim = Simulator::new(&d, &t).expect("sim");
        let (_, steps) = sim.simulate_recorded(&d.strategy);
        let e_m: Vec<f64> = steps.iter().map(|s| s.step.motor_energy_j).collect();
        let dt: Vec<f64> = steps.iter().map(|s| s.step.dt_s).collect();
        let pt = &d.powertrain;
        let fc = sim.fuel_cell().clone();
        let mut scratch = powertrain::optimal::Scratch::certifying();
        let (fast, rep) = powertrain::hybrid_optimal(
            &e_m,
            &dt,
            pt.dcdc_efficiency,
            pt.supercap_efficiency,
            &fc,
            0.0,
            &mut scratch,
            None,
        );
        scratch.certify = false;
        let t0 = std::time::Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(powertrain::hybrid_optimal(
                &e_m,
                &dt,
                pt.dcdc_efficiency,
                pt.supercap_efficiency,
                &fc,
                0.0,
                &mut scratch,
                None,
            ));
        }
        let t_fast = t0.elapsed() / 1000;
        let t0 = std::time::Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(powertrain::hybrid_constant_power(
                &e_m,
                &dt,
                pt.dcdc_efficiency,
                pt.supercap_efficiency,
                &fc,
                None,
            ));
        }
        println!(
            "  constant power manager: {:?} per call",
            t0.elapsed() / 1000
        );
        let t0 = std::time::Instant::now();
        let dp = reference::hybrid_reference(
            &e_m,
            &dt,
            pt.dcdc_efficiency,
            pt.supercap_efficiency,
            &fc,
            &Default::default(),
        );
        println!(
            "  fast {:.2} J (lower bound {:.2} J, gap {:.4} %, {:?}), reference DP {dp:.2} J ({:?}): fast − DP = {:+.4} %",
            fast.hydrogen_j, rep.lower_bound_j, 100.0 * (fast.hydrogen_j - rep.lower_bound_j) / fast.hydrogen_j, t_fast,
            t0.elapsed(), 100.0 * (fast.hydrogen_j - dp) / dp
        );
    }
}
