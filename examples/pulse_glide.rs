//! How much of the DP bound's pulse and glide on Silesia rests on the model's free
//! re-engagement: `cargo run --release --example pulse_glide`.
//!
//! The lap model takes the motor's rotor to be turning at road speed whenever the freehub
//! engages again (docs/model.md#rotor-freewheel-energy). A real rotor left to itself runs
//! down under its own damping `B ω` with time constant `τ = J / B`, and the motor must spin
//! it back up. This re-simulates the bound's strategy (fuel cell active, 193 s limit),
//! counts its engagements, and prices the spin-up the model does not charge:
//! `½ ΔM (v² − v_r²)` at each engagement, `v_r` the rotor's road-equivalent speed after
//! running down from where it was released.
use mileage_studio::optimize::bound::{solve, BoundSettings};
use mileage_studio::optimize::{GaSettings, Optimizer};
use mileage_studio::powertrain::Configuration;
use mileage_studio::sim::StepRecord;
use mileage_studio::track::Track;
use mileage_studio::{Design, Simulator, Strategy};

/// (engagements, spin-up energy the model does not charge, J at the shaft).
fn uncharged_spin_up(steps: &[StepRecord], tau_s: f64, dm_kg: f64) -> (usize, f64) {
    let (mut engaged_before, mut v_released, mut t_coast) = (true, 0.0, 0.0);
    let (mut n, mut e) = (0, 0.0);
    for s in steps {
        if s.step.engaged {
            if !engaged_before {
                n += 1;
                let v_r: f64 = v_released * (-t_coast / tau_s).exp();
                e += 0.5 * dm_kg * (s.v_mps * s.v_mps - v_r * v_r).max(0.0);
            }
        } else {
            if engaged_before {
                (v_released, t_coast) = (s.v_mps, 0.0);
            }
            t_coast += s.step.dt_s;
        }
        engaged_before = s.step.engaged;
    }
    (n, e)
}

fn main() {
    let mut d = Design::default_design();
    let t = Track::builtin("silesia-ring-2025").expect("built in");
    d.event.lap_time_limit_s = 193.0;
    d.powertrain.configuration = Configuration::FuelCellActive;
    let mut sim = Simulator::new(&d, &t).expect("simulator");
    let b = solve(&mut sim, &BoundSettings::default()).expect("bound");
    let m = sim.motor().clone();
    let (n_t, _) = d.transmission.ratio_and_efficiency().expect("ratio");
    let r = d.tyres.radius_m;
    let j = m.inertia_kgm2 + d.transmission.inertia_kgm2;
    let tau = j / m.b;
    let dm = j * n_t * n_t / (r * r);
    println!(
        "rotor and gearbox J = {j:.2e} kg·m², damping B = {:.2e} N·m·s, run-down τ = {tau:.2} s, ΔM = {dm:.3} kg",
        m.b
    );
    let report = |name: &str, s: &Strategy, sim: &mut Simulator| {
        let (lap, steps) = sim.simulate_recorded(s);
        let (n, e) = uncharged_spin_up(&steps, tau, dm);
        // Hydrogen per joule at the motor shaft, over the lap.
        let shaft_j: f64 = steps
            .iter()
            .filter(|s| s.step.engaged)
            .map(|s| s.step.torque_nm * s.v_mps * n_t / r * s.step.dt_s)
            .sum();
        let h = lap.energy_j.hydrogen;
        println!(
            "{name:24} hydrogen {h:6.0} J, {:2} sections, {n:2} engagements, spin-up not charged {e:4.0} J at the shaft ≈ {:4.0} J of hydrogen ({:.2} %)",
            s.sections.len(),
            e * h / shaft_j,
            100.0 * e / shaft_j
        );
    };
    report("bound's strategy", &b.strategy, &mut sim);
    let mut o = Optimizer::new(&d, &t, GaSettings::default()).expect("optimizer");
    o.seed_from_bound(&b);
    o.step(usize::MAX);
    let best = o.best().expect("a feasible strategy");
    report("GA's best (4 sections)", &best.strategy, &mut sim);
    println!("bound {:.0} J", b.hydrogen_j);
}
