#![cfg(not(target_arch = "wasm32"))]
//! The proven floor (docs/model.md#the-proven-floor): no lap the simulator completes —
//! random designs and random strategies, every shipped design and strategy, GA results on
//! both built-in tracks and both hydrogen configurations, study points — uses less than
//! the floor for its own time, top speed and kinetic change; and the floor sits below the
//! DP's estimate.

mod common;

use mileage_studio::designs::{builtin_design, with_configuration, BUILTIN_DESIGNS};
use mileage_studio::optimize::bound::{self, BoundSettings, FloorBasis};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::powertrain::Configuration;
use mileage_studio::sim::{LapResult, Violation};
use mileage_studio::strategy::{Section, Strategy as Plan};
use mileage_studio::track::Track;
use mileage_studio::{Design, Simulator};
use proptest::prelude::*;

const TRACKS: [&str; 2] = ["silesia-ring-2025", "synthetic-london-2016"];

/// Whether the floor's assumptions hold for this lap: it completed, made its stops, and
/// (a hybrid) left its store at or above its starting charge. Speed and time enter the
/// floor as the lap's own.
fn floor_applies(r: &LapResult) -> bool {
    r.completed
        && !r.violations.iter().any(|v| {
            matches!(
                v,
                Violation::Stall { .. }
                    | Violation::CannotStart { .. }
                    | Violation::MissedStop { .. }
                    | Violation::SupercapEndCharge { .. }
            )
        })
}

/// The lap's scored energy against the floor at the lap's own time, top speed and
/// kinetic change; an error naming both if it is below.
fn check(sim: &Simulator, r: &LapResult, what: &str) -> Result<(), String> {
    if !floor_applies(r) {
        return Ok(());
    }
    let (v0, v1) = (r.lap_start_kmh / 3.6, r.lap_end_kmh / 3.6);
    let f = bound::floor_at(
        sim,
        FloorBasis {
            time_s: r.lap_time_s,
            max_speed_mps: (r.max_speed_kmh / 3.6).max(v0),
            kinetic_change_m2_s2: 0.5 * (v1 * v1 - v0 * v0),
        },
    );
    if r.scored_energy_j < f.energy_j {
        return Err(format!(
            "{what}: the lap uses {:.1} J, below its floor of {:.1} J ({f:?})",
            r.scored_energy_j, f.energy_j
        ));
    }
    Ok(())
}

#[test]
fn every_shipped_design_and_strategy_is_above_its_floor_on_both_tracks() {
    let mut checked = 0;
    for (id, _) in BUILTIN_DESIGNS {
        let d = builtin_design(id).unwrap();
        for t in TRACKS {
            let track = Track::builtin(t).unwrap();
            let Ok(mut sim) = Simulator::new(&d, &track) else {
                continue;
            };
            for s in [Some(&d.strategy), d.first_lap_strategy.as_ref()]
                .into_iter()
                .flatten()
            {
                if sim.check_strategy(s).is_err() {
                    continue;
                }
                let r = sim.simulate(s, false);
                check(&sim, &r, &format!("{id} on {t}")).unwrap();
                checked += floor_applies(&r) as usize;
            }
        }
    }
    assert!(checked >= 4, "only {checked} laps could be checked");
}

#[test]
fn ga_results_are_above_the_floor_and_the_floor_below_the_dp_estimate() {
    let ga = GaSettings {
        population: 30,
        generations: 25,
        polish_evaluations: 200,
        ..Default::default()
    };
    for t in TRACKS {
        let track = Track::builtin(t).unwrap();
        for c in [Configuration::FuelCellActive, Configuration::ParallelHybrid] {
            let d = with_configuration(&common::design(), c).unwrap();
            let mut o = Optimizer::new(&d, &track, ga.clone()).unwrap();
            o.step(1_000_000);
            let b = o.best().expect("a feasible strategy");
            let mut sim = Simulator::new(&d, &track).unwrap();
            sim.judge_at_target(true);
            let f = bound::floor(&sim);
            assert!(
                b.result.scored_energy_j >= f.energy_j,
                "{t} {c:?}: GA {} J below the floor {} J",
                b.result.scored_energy_j,
                f.energy_j
            );
            check(&sim, &b.result, &format!("GA on {t}, {c:?}")).unwrap();
            let est = bound::solve(
                &mut sim,
                &BoundSettings {
                    speed_step_mps: 0.2,
                    current_step_a: 10.0,
                    ..Default::default()
                },
            )
            .unwrap();
            assert!(
                est.floor.energy_j < est.energy_j,
                "{t} {c:?}: floor above the estimate"
            );
            assert!(
                est.floor.energy_j > 0.3 * est.energy_j,
                "{t} {c:?}: floor {} J is not a floor worth showing against {} J",
                est.floor.energy_j,
                est.energy_j
            );
        }
    }
}

/// A strategy of `k` motoring sections spread evenly over a lap of `length_m`, each
/// covering `fill` of its share, at the given currents (ramping where an end current is
/// given), with the design's last section (its brake for the lap line) kept.
fn plan(currents: &[(f64, Option<f64>)], fill: f64, length_m: f64, keep: &Plan) -> Plan {
    let usable = length_m - 80.0;
    let share = usable / currents.len() as f64;
    let mut out: Vec<Section> = currents
        .iter()
        .enumerate()
        .map(|(k, &(c, e))| Section::Motor {
            start_m: (k as f64 * share).round(),
            length_m: (share * fill).round().max(5.0),
            current_a: c,
            current_end_a: e,
        })
        .collect();
    if let Some(last) = keep.sections.last() {
        if !matches!(last, Section::Motor { .. }) {
            out.push(*last);
        }
    }
    Plan { sections: out }
}

fn varied(d: &Design, mass: f64, cd: f64, regen: bool, c: u8) -> Design {
    let c = match c % 3 {
        0 => Configuration::FuelCellActive,
        1 => Configuration::ParallelHybrid,
        _ => Configuration::BatteryElectric,
    };
    let mut d = with_configuration(d, c).unwrap();
    d.vehicle.vehicle_mass_kg = mass;
    d.vehicle.drag_coefficient = cd;
    d.powertrain.regeneration = regen;
    d
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn no_random_lap_of_a_random_design_goes_below_its_floor(
        mass in 30.0f64..160.0,
        cd in 0.08f64..0.6,
        ratio in 4.0f64..20.0,
        regen in any::<bool>(),
        config in 0u8..3,
        track in 0usize..2,
        currents in proptest::collection::vec((8.0f64..60.0, proptest::option::of(8.0f64..60.0)), 1..6),
        fill in 0.3f64..1.0,
    ) {
        let base = common::design();
        let d = varied(&base, mass, cd, regen, config);
        let t = Track::builtin(TRACKS[track]).unwrap();
        let Ok(mut sim) = Simulator::new(&d, &t) else { return Ok(()) };
        sim.set_powertrain(None, Some(ratio)).unwrap();
        let s = plan(&currents, fill, t.length_m, &d.strategy);
        if sim.check_strategy(&s).is_err() {
            return Ok(());
        }
        let r = sim.simulate(&s, false);
        prop_assert!(check(&sim, &r, "random lap").is_ok(), "{}", check(&sim, &r, "random lap").unwrap_err());
    }
}

/// A deterministic sweep beside the property test: designs and strategies spread over
/// the same ranges, every completed lap checked, and enough of them completing for the
/// check to mean something.
#[test]
fn a_sweep_of_designs_and_strategies_never_goes_below_the_floor() {
    let base = common::design();
    let mut n = 0;
    let mut lo = f64::INFINITY;
    for k in 0..400u64 {
        let x = |j: u64| ((k * 2654435761 + j * 40503) % 1000) as f64 / 1000.0;
        let d = varied(
            &base,
            30.0 + 130.0 * x(1),
            0.08 + 0.5 * x(2),
            x(3) > 0.5,
            (k % 3) as u8,
        );
        let t = Track::builtin(TRACKS[(k % 2) as usize]).unwrap();
        let Ok(mut sim) = Simulator::new(&d, &t) else {
            continue;
        };
        sim.set_powertrain(None, Some(4.0 + 16.0 * x(4))).unwrap();
        let cs: Vec<(f64, Option<f64>)> = (0..1 + (k % 5))
            .map(|j| {
                (
                    8.0 + 50.0 * x(10 + j),
                    (x(20 + j) > 0.5).then(|| 8.0 + 50.0 * x(30 + j)),
                )
            })
            .collect();
        let s = plan(&cs, 0.3 + 0.7 * x(5), t.length_m, &d.strategy);
        if sim.check_strategy(&s).is_err() {
            continue;
        }
        let r = sim.simulate(&s, false);
        if !floor_applies(&r) {
            continue;
        }
        let (v0, v1) = (r.lap_start_kmh / 3.6, r.lap_end_kmh / 3.6);
        let f = bound::floor_at(
            &sim,
            FloorBasis {
                time_s: r.lap_time_s,
                max_speed_mps: (r.max_speed_kmh / 3.6).max(v0),
                kinetic_change_m2_s2: 0.5 * (v1 * v1 - v0 * v0),
            },
        );
        n += 1;
        lo = lo.min(r.scored_energy_j / f.energy_j);
        check(&sim, &r, &format!("sweep case {k}")).unwrap();
    }
    assert!(n >= 50, "only {n} of 400 laps completed to be checked");
    assert!(lo >= 1.0, "a lap used {lo} of its floor");
}
