//! Runs the default lap many times (for profilers: `valgrind --tool=callgrind`).
//! `lap_loop [N] [optimal|constant|on-off|fuel-cell-active]` (default: 2000 laps, the
//! design's own energy manager).
use mileage_studio::powertrain::{Configuration, EnergyManager};
use mileage_studio::track::{Track, DEFAULT_TRACK};
use mileage_studio::{Design, Simulator};
fn main() {
    let mut d = Design::default_design();
    let t = Track::builtin(DEFAULT_TRACK).expect("track");
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(2000);
    match args.next().as_deref() {
        Some("optimal") => d.powertrain.energy_manager = EnergyManager::default(),
        Some("constant") => d.powertrain.energy_manager = EnergyManager::ConstantPower,
        Some("on-off") => d.powertrain.energy_manager = EnergyManager::OnOff { band_j: 500.0 },
        Some("fuel-cell-active") => d.powertrain.configuration = Configuration::FuelCellActive,
        _ => {}
    }
    let mut sim = Simulator::new(&d, &t).expect("sim");
    let mut h = 0.0;
    for _ in 0..n {
        h += sim.simulate(&d.strategy, false).hydrogen_kg;
    }
    println!("{n} laps, mean hydrogen {:.6} g", h / n as f64 * 1e3);
}
