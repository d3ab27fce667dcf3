#![cfg(not(target_arch = "wasm32"))]
//! The certificate before the optimal manager's sort
//! (docs/model.md#following-the-demand-certified): where one pass over the lap's demand
//! proves that following the demand is optimal, the manager skips its sort and price
//! search. On every shipped hydrogen design (as a hybrid) on both built-in tracks, over the
//! laps a GA asks for: a lap the certificate settles uses no more hydrogen than the full
//! search finds (the same schedule but for ties), keeps the charge, is within 0.1 % of the
//! reference dynamic programme over the store's charge, and its dual value is below the
//! reference.

mod common;

use common::small_ga;
use mileage_studio::optimize::{Evaluate, Evaluator, GaSettings, Optimizer, Outcome};
use mileage_studio::powertrain::optimal::Scratch;
use mileage_studio::powertrain::reference::{hybrid_reference, ReferenceSettings};
use mileage_studio::powertrain::{hybrid_optimal, Configuration, EnergyManager};
use mileage_studio::track::BUILTIN_TRACKS;
use mileage_studio::{Design, Simulator, Strategy, Track};

/// Simulates a GA's generations and keeps every `every`-th strategy it asked for.
struct Keeping {
    eval: Evaluator,
    every: usize,
    seen: usize,
    kept: Vec<Strategy>,
}

impl Evaluate for Keeping {
    fn evaluate(&mut self, batch: &[Vec<f64>]) -> Vec<Outcome> {
        for g in batch {
            self.seen += 1;
            let d = self.eval.genome().decode(g);
            if self.seen % self.every == 0 && d.gear_ratio.is_none() && d.motor.is_none() {
                self.kept.push(d.strategy);
            }
        }
        self.eval.evaluate(batch)
    }
}

/// The design as a parallel hybrid with the optimal manager and no price on starts.
fn hybrid(id: &str) -> Design {
    let mut d = mileage_studio::designs::builtin_design(id).unwrap();
    d.powertrain.configuration = Configuration::ParallelHybrid;
    d.powertrain.energy_manager = EnergyManager::Optimal { start_cost_j: 0.0 };
    d
}

#[test]
fn a_lap_the_certificate_settles_is_the_full_searchs_and_the_references() {
    let settings = ReferenceSettings {
        charge_cells: 300,
        power_step_w: 10.0,
        ..Default::default()
    };
    let mut followed_in_all = 0;
    for id in ["seed_urban_concept", "hydrogen_prototype"] {
        let d = hybrid(id);
        let pt = &d.powertrain;
        for (name, _) in BUILTIN_TRACKS {
            let t = Track::builtin(name).unwrap();
            // Long enough to converge: the settled laps are mostly the late, near-optimal
            // ones (a pulse at one current, no low-current tails).
            let ga = GaSettings {
                population: 40,
                generations: 100,
                ..small_ga()
            };
            let mut keep = Keeping {
                eval: Evaluator::for_design(&d, &t, &ga).unwrap(),
                every: 20,
                seen: 0,
                kept: vec![d.strategy.clone()],
            };
            let mut opt = Optimizer::new(&d, &t, ga.clone()).unwrap();
            opt.step_with(ga.generations, &mut keep);
            keep.kept.extend(opt.best().map(|b| b.strategy));
            let mut sim = Simulator::new(&d, &t).unwrap();
            let (mut followed, mut referenced) = (0, 0);
            for s in &keep.kept {
                let (lap, steps) = sim.simulate_recorded(s);
                if !lap.completed {
                    continue;
                }
                let e_m: Vec<f64> = steps.iter().map(|r| r.step.motor_energy_j).collect();
                let dt: Vec<f64> = steps.iter().map(|r| r.step.dt_s).collect();
                let fc = sim.fuel_cell();
                let run = |always_search: bool| {
                    let mut scratch = Scratch::certifying();
                    scratch.always_search = always_search;
                    hybrid_optimal(
                        &e_m,
                        &dt,
                        pt.dcdc_efficiency,
                        pt.supercap_efficiency,
                        fc,
                        0.0,
                        &mut scratch,
                        None,
                    )
                };
                let (fast, rep) = run(false);
                let (full, full_rep) = run(true);
                assert!(!full_rep.followed);
                if !rep.followed {
                    // Not settled: the same search runs, so the same flows.
                    assert_eq!(fast.hydrogen_j, full.hydrogen_j, "{id} on {name}");
                    continue;
                }
                followed += 1;
                let what = format!("{id} on {name}, lap {followed}");
                assert!(fast.supercap_stored_j >= -1e-9, "{what}: {fast:?}");
                assert!(
                    fast.hydrogen_j <= full.hydrogen_j * (1.0 + 1e-9)
                        && fast.hydrogen_j >= full.hydrogen_j * (1.0 - 1e-6),
                    "{what}: settled {} J, searched {} J",
                    fast.hydrogen_j,
                    full.hydrogen_j
                );
                assert!(rep.lower_bound_j <= fast.hydrogen_j * (1.0 + 1e-12));
                if referenced < 2 {
                    referenced += 1;
                    let dp = hybrid_reference(
                        &e_m,
                        &dt,
                        pt.dcdc_efficiency,
                        pt.supercap_efficiency,
                        fc,
                        &settings,
                    );
                    eprintln!(
                        "{what}: settled {:.2} J, searched {:.2} J, reference {dp:.2} J, \
                         dual {:.2} J",
                        fast.hydrogen_j, full.hydrogen_j, rep.lower_bound_j
                    );
                    assert!(fast.hydrogen_j <= dp * 1.001, "{what}: reference {dp} J");
                    assert!(rep.lower_bound_j <= dp * (1.0 + 1e-9), "{what}: {rep:?}");
                }
            }
            eprintln!(
                "{id} on {name}: {followed} of {} laps settled by the certificate",
                keep.kept.len()
            );
            followed_in_all += followed;
        }
    }
    // The certificate is not idle: somewhere on the shipped designs it settles laps.
    assert!(followed_in_all > 0);
}
