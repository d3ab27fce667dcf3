#![cfg(not(target_arch = "wasm32"))]
//! The parallel hybrid's optimal energy manager (docs/model.md#optimal-energy-manager):
//! within 0.1 % of the reference dynamic programme over the supercapacitor's charge and of
//! its own duality certificate, never worse than fuel cell active on the same strategy,
//! and never worse than the other managers.

mod common;

use common::{design, flat_oval, hilly_loop, silesia};
use mileage_studio::powertrain::optimal::Scratch;
use mileage_studio::powertrain::reference::{hybrid_reference, ReferenceSettings};
use mileage_studio::powertrain::{hybrid_optimal, Configuration, EnergyManager};
use mileage_studio::{Design, Section, Simulator, Strategy, Track};
use proptest::prelude::*;
use rand_xoshiro::rand_core::{RngCore, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The lap's motor demand (per-step energy and duration) for a strategy.
fn demand(d: &Design, t: &Track, s: &Strategy) -> (Vec<f64>, Vec<f64>, Simulator) {
    let mut sim = Simulator::new(d, t).unwrap();
    let (lap, steps) = sim.simulate_recorded(s);
    assert!(lap.completed, "{:?}", lap.violations);
    let e_m = steps.iter().map(|r| r.step.motor_energy_j).collect();
    let dt = steps.iter().map(|r| r.step.dt_s).collect();
    (e_m, dt, sim)
}

fn silesia_strategy() -> Strategy {
    Strategy {
        sections: vec![
            Section::motor(0.0, 220.0, 30.0),
            Section::motor(500.0, 200.0, 20.0),
            Section::motor(950.0, 150.0, 20.0),
            Section::Brake { start_m: 1300.0 },
        ],
    }
}

/// A random strategy of 2–5 motoring sections on a lap of `lap_m`, ending with a brake;
/// `None` if the car does not finish the lap with it.
fn random_strategy(rng: &mut Xoshiro256PlusPlus, d: &Design, t: &Track) -> Option<Strategy> {
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let lap = t.length_m;
    let k = 2 + (u() * 4.0) as usize;
    let mut sections = vec![Section::motor(0.0, 150.0 + 150.0 * u(), 20.0 + 25.0 * u())];
    let mut x = sections[0].start_m() + 400.0;
    for _ in 1..k {
        let start = x + 100.0 * u();
        let len = 60.0 + 200.0 * u();
        if start + len > lap - 80.0 {
            break;
        }
        let (a, b) = (5.0 + 40.0 * u(), 5.0 + 40.0 * u());
        sections.push(Section::Motor {
            start_m: start,
            length_m: len,
            current_a: a,
            current_end_a: Some(b),
        });
        x = start + len + 50.0;
    }
    sections.push(Section::Brake {
        start_m: lap - 30.0,
    });
    let s = Strategy { sections };
    let mut sim = Simulator::new(d, t).ok()?;
    sim.simulate(&s, false).completed.then_some(s)
}

/// The fast manager against the reference and its own certificate, on one demand.
fn check_optimal(d: &Design, t: &Track, s: &Strategy, what: &str) {
    let (e_m, dt, sim) = demand(d, t, s);
    let pt = &d.powertrain;
    let fc = sim.fuel_cell();
    let (fast, rep) = hybrid_optimal(
        &e_m,
        &dt,
        pt.dcdc_efficiency,
        pt.supercap_efficiency,
        fc,
        0.0,
        &mut Scratch::certifying(),
        None,
    );
    assert!(
        rep.feasible && fast.supercap_stored_j >= -1e-6,
        "{what}: {fast:?}"
    );
    let settings = ReferenceSettings {
        charge_cells: 300,
        power_step_w: 10.0,
        ..Default::default()
    };
    let dp = hybrid_reference(
        &e_m,
        &dt,
        pt.dcdc_efficiency,
        pt.supercap_efficiency,
        fc,
        &settings,
    );
    let h = fast.hydrogen_j;
    eprintln!(
        "{what}: fast {h:.2} J, certified lower bound {:.2} J, reference {dp:.2} J ({:+.4} %)",
        rep.lower_bound_j,
        100.0 * (h - dp) / dp
    );
    assert!(
        h <= dp * 1.001,
        "{what}: fast {h} J vs reference {dp} J ({:+.4} %)",
        100.0 * (h - dp) / dp
    );
    // The certificate: no schedule can use less than the dual value.
    assert!(
        rep.lower_bound_j <= h * (1.0 + 1e-12),
        "{what}: {rep:?} vs {h}"
    );
    assert!(
        rep.lower_bound_j <= dp * (1.0 + 1e-9),
        "{what}: {rep:?} vs reference {dp}"
    );
    assert!(
        (h - rep.lower_bound_j) / h < 0.001,
        "{what}: fast {h} J, certified lower bound {} J",
        rep.lower_bound_j
    );
}

#[test]
fn the_optimal_manager_is_within_a_tenth_of_a_percent_of_the_reference_on_the_default_lap() {
    let d = design();
    let t = Track::builtin(&d.track).unwrap();
    check_optimal(&d, &t, &d.strategy, "default lap");
}

#[test]
fn the_optimal_manager_is_within_a_tenth_of_a_percent_of_the_reference_on_silesia() {
    check_optimal(&design(), &silesia(), &silesia_strategy(), "Silesia");
}

#[test]
fn the_optimal_manager_is_within_a_tenth_of_a_percent_of_the_reference_on_random_strategies() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let d = design();
    let tracks = [
        Track::builtin(&d.track).unwrap(),
        silesia(),
        hilly_loop(1500, 6.0),
    ];
    let mut checked = 0;
    for (k, t) in tracks.iter().enumerate() {
        let mut found = 0;
        for _ in 0..40 {
            if found == 2 {
                break;
            }
            if let Some(s) = random_strategy(&mut rng, &d, t) {
                check_optimal(&d, t, &s, &format!("track {k}, random strategy {found}"));
                found += 1;
                checked += 1;
            }
        }
    }
    assert!(checked >= 5, "{checked} random strategies checked");
}

#[test]
fn the_optimal_manager_uses_no_more_hydrogen_than_constant_power_or_on_off() {
    let mut d = design();
    let t = Track::builtin(&d.track).unwrap();
    let mut hydrogen = |m: EnergyManager| {
        d.powertrain.energy_manager = m;
        let lap = Simulator::new(&d, &t).unwrap().simulate(&d.strategy, false);
        assert!(lap.feasible, "{m:?}: {:?}", lap.violations);
        lap.energy_j.hydrogen
    };
    let optimal = hydrogen(EnergyManager::default());
    assert!(optimal <= hydrogen(EnergyManager::ConstantPower));
    assert!(optimal <= hydrogen(EnergyManager::OnOff { band_j: 500.0 }));
}

#[test]
fn a_price_on_starts_gives_fewer_power_cycles() {
    let mut d = design();
    let t = Track::builtin(&d.track).unwrap();
    let mut run = |start_cost_j: f64| {
        d.powertrain.energy_manager = EnergyManager::Optimal { start_cost_j };
        let lap = Simulator::new(&d, &t).unwrap().simulate(&d.strategy, false);
        assert!(lap.feasible, "{start_cost_j}: {:?}", lap.violations);
        (lap.power_cycles, lap.energy_j.hydrogen)
    };
    let (free_cycles, free_h) = run(0.0);
    let (priced_cycles, priced_h) = run(5_000.0);
    assert!(free_cycles > 1, "{free_cycles}");
    assert!(
        priced_cycles < free_cycles,
        "{priced_cycles} vs {free_cycles}"
    );
    assert!(priced_h >= free_h * (1.0 - 1e-9));
}

fn configured(mut d: Design, c: Configuration) -> Design {
    d.powertrain.configuration = c;
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Leaving the supercapacitor unused is one of the hybrid's policies, so on the same
    /// strategy it never uses more hydrogen than fuel cell active does (when fuel cell
    /// active's demand stays within the fuel cell's running range, as feasibility asks).
    #[test]
    fn the_hybrid_is_never_worse_than_fuel_cell_active(
        mass in 80.0f64..140.0,
        crr in 0.0012f64..0.004,
        cd in 0.12f64..0.30,
        eta_d in 0.82f64..0.97,
        eta_sc in 0.80f64..0.99,
        fc_small in any::<bool>(),
        track in 0usize..4,
        seed in 0u64..1000,
    ) {
        let mut d = design();
        d.vehicle.vehicle_mass_kg = mass;
        d.tyres.rolling_resistance = crr;
        d.vehicle.drag_coefficient = cd;
        d.powertrain.dcdc_efficiency = eta_d;
        d.powertrain.supercap_efficiency = eta_sc;
        if fc_small {
            d.fuel_cell = mileage_studio::design::Component::Catalogue("fc500-class".into());
        }
        let t = match track {
            0 => Track::builtin(&d.track).unwrap(),
            1 => silesia(),
            2 => flat_oval(1200, 40.0),
            _ => hilly_loop(1500, 6.0),
        };
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let Some(s) = random_strategy(&mut rng, &d, &t) else { return Ok(()) };
        let fca = Simulator::new(&configured(d.clone(), Configuration::FuelCellActive), &t)
            .unwrap()
            .simulate(&s, false);
        let hybrid = Simulator::new(&configured(d, Configuration::ParallelHybrid), &t)
            .unwrap()
            .simulate(&s, false);
        prop_assume!(fca.completed && !fca.violations.iter().any(|v| matches!(v, mileage_studio::sim::Violation::FuelCellPower { .. })));
        prop_assert!(hybrid.completed);
        // Equal schedules may differ in the last bits (the two sum in a different order).
        prop_assert!(
            hybrid.energy_j.hydrogen <= fca.energy_j.hydrogen * (1.0 + 1e-12),
            "hybrid {} J vs fuel cell active {} J",
            hybrid.energy_j.hydrogen,
            fca.energy_j.hydrogen
        );
        prop_assert!(hybrid.energy_j.supercap_stored >= -1e-6);
    }
}
