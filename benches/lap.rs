#![cfg(not(target_arch = "wasm32"))]
#![allow(missing_docs)] // criterion_group! generates undocumented items
//! Benchmarks of the lap simulation (native): one lap of the default design on the
//! default track, without trace, for both powertrain configurations (the hybrid with its
//! default optimal energy manager and the two rules); and the one-off
//! cost of building a simulator (cornering map, fuel-cell table).
//!
//! Run with `cargo bench --bench lap`.

use criterion::{criterion_group, criterion_main, Criterion};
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

criterion_group!(benches, lap);
criterion_main!(benches);
