#![cfg(not(target_arch = "wasm32"))]
#![allow(missing_docs)] // criterion_group! generates undocumented items
//! Benchmarks of the lap simulation (native): one lap of the default design on the
//! default track, without trace, for both powertrain configurations (the hybrid with its
//! default optimal energy manager and the two rules); the certificate before the optimal
//! manager's sort (how often it settles a GA's laps, and a lap with and without it); and
//! the one-off cost of building a simulator (cornering map, fuel-cell table).
//!
//! Run with `cargo bench --bench lap`.

use criterion::{criterion_group, criterion_main, Criterion};
use mileage_studio::optimize::{Evaluator, GaSettings, Optimizer};
use mileage_studio::powertrain::{Configuration, EnergyManager};
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};
use std::hint::black_box;

fn lap(c: &mut Criterion) {
    let track = Track::builtin(DEFAULT_TRACK).expect("default track");
    let base = Design::default_design();
    for (name, cfg, mgr) in [
        (
            "lap/parallel_hybrid_optimal (the default design)",
            Configuration::ParallelHybrid,
            base.powertrain.energy_manager,
        ),
        (
            "lap/parallel_hybrid_constant_power",
            Configuration::ParallelHybrid,
            EnergyManager::ConstantPower,
        ),
        (
            "lap/fuel_cell_active",
            Configuration::FuelCellActive,
            EnergyManager::ConstantPower,
        ),
        (
            "lap/parallel_hybrid_on_off",
            Configuration::ParallelHybrid,
            EnergyManager::OnOff { band_j: 500.0 },
        ),
    ] {
        let mut d = base.clone();
        d.powertrain.configuration = cfg;
        d.powertrain.energy_manager = mgr;
        let mut sim = Simulator::new(&d, &track).expect("simulator");
        let strategy = d.strategy.clone();
        c.bench_function(name, |b| {
            b.iter(|| black_box(sim.simulate(black_box(&strategy), false)).hydrogen_kg)
        });
    }
    certificate(c);
    // With the per-node trace, as the page simulates (to compare with the wasm figure).
    let mut sim = Simulator::new(&base, &track).expect("simulator");
    let strategy = base.strategy.clone();
    c.bench_function("lap/parallel_hybrid_with_trace", |b| {
        b.iter(|| black_box(sim.simulate(black_box(&strategy), true)).hydrogen_kg)
    });
    c.bench_function("simulator/new (cornering map + tables)", |b| {
        b.iter(|| Simulator::new(black_box(&base), &track).expect("simulator"))
    });
    let text = mileage_studio::track::BUILTIN_TRACKS[0].1;
    c.bench_function("track/import default segment table", |b| {
        b.iter(|| Track::from_text("t", black_box(text), &Default::default()).expect("track"))
    });
}

/// The certificate before the optimal manager's sort (docs/model.md#following-the-demand-certified):
/// how often it settles the laps a GA asks for (the default design on both built-in tracks,
/// one GA of the default settings, printed), and one lap it settles timed with it and with
/// the manager made to search.
fn certificate(c: &mut Criterion) {
    let base = Design::default_design();
    let ga = GaSettings::default();
    let mut settled = None;
    for (name, _) in mileage_studio::track::BUILTIN_TRACKS {
        let track = Track::builtin(name).expect("built-in track");
        let mut eval = Evaluator::for_design(&base, &track, &ga).expect("evaluator");
        let mut opt = Optimizer::new(&base, &track, ga.clone()).expect("optimiser");
        opt.step_with(ga.generations, &mut eval);
        let (followed, searched) = eval.simulator().manager_laps();
        eprintln!(
            "certificate: {followed} of {} GA laps of the default design on {name} settled \
             without the manager's search ({:.1} %)",
            followed + searched,
            100.0 * followed as f64 / (followed + searched).max(1) as f64
        );
        if followed > 0 && settled.is_none() {
            if let Some(best) = opt.best() {
                settled = Some((track, best.strategy));
            }
        }
    }
    let Some((track, strategy)) = settled else {
        eprintln!("certificate: no lap settled; nothing to time");
        return;
    };
    for (label, on) in [
        ("settled by the certificate", true),
        ("always searching", false),
    ] {
        let mut sim = Simulator::new(&base, &track).expect("simulator");
        sim.set_manager_certificate(on);
        let name = format!(
            "lap/parallel_hybrid_optimal, GA best on {}, {label}",
            track.name
        );
        c.bench_function(&name, |b| {
            b.iter(|| black_box(sim.simulate(black_box(&strategy), false)).hydrogen_kg)
        });
        let (followed, searched) = sim.manager_laps();
        eprintln!("certificate: {label}: {followed} laps settled, {searched} searched");
    }
}

criterion_group!(benches, lap);
criterion_main!(benches);
