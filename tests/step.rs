#![cfg(not(target_arch = "wasm32"))]
//! The lap loop and the DP bound share one step function: run a lap, record every step it
//! took, and evaluate the same (node, speed, control) the way the DP does — the two must
//! be equal, bit for bit, step for step.

mod common;

use common::design;
use mileage_studio::optimize::bound::{self, Control};
use mileage_studio::sim::{StepControl, StepEnd, StepRecord};
use mileage_studio::{Section, Simulator, Strategy, Track};

/// Record a lap and check each of its steps against the DP's evaluation. Returns how many
/// steps the DP evaluated (coasting and motoring within the motor's limits).
fn check_against_dp(track: &Track, strategy: &Strategy) -> usize {
    let d = design();
    let mut sim = Simulator::new(&d, track).unwrap();
    let (lap, steps) = sim.simulate_recorded(strategy);
    assert!(lap.completed, "{:?}", lap.violations);
    assert_eq!(steps.len(), track.steps());
    let mut compared = 0;
    for (k, r) in steps.iter().enumerate() {
        let StepRecord {
            node,
            v_mps: v,
            vv,
            control,
            step,
        } = *r;
        assert_eq!(node, k);
        // The lap advanced with exactly what the step returned.
        if let Some(next) = steps.get(k + 1) {
            assert_eq!(next.v_mps, step.v_next_mps, "speed after step {k}");
            assert_eq!(next.vv, step.vv_next, "v² after step {k}");
        }
        let res = sim.resistances(node, v, vv);
        let current = match control {
            StepControl::Coast => None,
            StepControl::Motor(a) => Some(a),
            // The DP brakes in closed form from any state; no per-step comparison.
            StepControl::Brake(_) => continue,
        };
        match bound::evaluate(&sim, node, v, vv, &res, current) {
            Some((ctl, dp_step)) => {
                assert_eq!(dp_step, step, "step {k} at {v} m/s under {control:?}");
                let expected = match current {
                    None => Control::Coast,
                    Some(a) => Control::Motor(a),
                };
                assert_eq!(ctl, expected);
                compared += 1;
            }
            None => {
                // The DP refuses only what the lap could not do as asked.
                assert!(
                    step.limited_to_a.is_some() || !step.engaged || step.end != StepEnd::Reached,
                    "the DP refused step {k} that the lap took as asked: {step:?}"
                );
                assert!(current.is_some(), "the DP refused to coast at step {k}");
            }
        }
    }
    compared
}

#[test]
fn lap_and_dp_take_the_same_steps_on_the_default_track() {
    let d = design();
    let track = Track::builtin(&d.track).unwrap();
    let mut strategy = d.strategy.clone();
    // A ramping section, so the comparison sees currents that change every step.
    strategy.sections[1] = Section::Motor {
        start_m: 560.0,
        length_m: 335.0,
        current_a: 40.0,
        current_end_a: Some(20.0),
    };
    let compared = check_against_dp(&track, &strategy);
    assert!(compared > 2000, "{compared} steps compared");
}

#[test]
fn lap_and_dp_take_the_same_steps_on_silesia() {
    let track = Track::builtin("silesia-ring-2025").unwrap();
    let strategy = Strategy {
        sections: vec![
            Section::motor(0.0, 220.0, 30.0),
            Section::Motor {
                start_m: 500.0,
                length_m: 200.0,
                current_a: 15.0,
                current_end_a: Some(25.0),
            },
            Section::motor(950.0, 150.0, 20.0),
            Section::Brake { start_m: 1300.0 },
        ],
    };
    let compared = check_against_dp(&track, &strategy);
    assert!(compared > 1200, "{compared} steps compared");
}

#[test]
fn a_current_over_the_motors_limit_is_limited_in_the_lap_and_refused_by_the_dp() {
    let d = design();
    let track = Track::builtin(&d.track).unwrap();
    let sim = Simulator::new(&d, &track).unwrap();
    let i_peak = sim.motor().i_peak;
    let v = 8.0;
    let st = sim.step(10, v, v * v, StepControl::Motor(i_peak * 2.0));
    assert_eq!(st.limited_to_a.map(|a| a <= i_peak), Some(true));
    assert!(st.engaged && st.current_a <= i_peak);
    let res = sim.resistances(10, v, v * v);
    assert!(bound::evaluate(&sim, 10, v, v * v, &res, Some(i_peak * 2.0)).is_none());
}

/// The DP steps every current level of a state at once (`Simulator::motor_steps`): it
/// must give what the one-step function gives for each, bit for bit, and refuse what the
/// DP's `evaluate` refuses — at rest, uphill and down, under and over the motor's limits
/// (the voltage limit binds at the top speeds of a high gear ratio), with one and with
/// two driven wheels.
#[test]
fn motor_steps_together_equal_the_one_step_function() {
    let track = Track::builtin(&design().track).unwrap();
    let mut checked = (0, 0);
    for (wheels, ratio) in [(2, None), (1, None), (2, Some(16.0))] {
        let mut d = design();
        d.vehicle.driven_wheels = wheels;
        let mut sim = Simulator::new(&d, &track).unwrap();
        if let Some(r) = ratio {
            sim.set_powertrain(None, Some(r)).unwrap();
        }
        let i_peak = sim.motor().i_peak;
        let mut out = mileage_studio::sim::MotorSteps::default();
        for node in (0..track.steps()).step_by(37) {
            for j in 0..=160 {
                let v = j as f64 * 0.1;
                let vv = v * v;
                let res = sim.resistances(node, v, vv);
                let lim = sim.current_limit_at_a(v);
                let mut currents: Vec<f64> = (1..=20).map(|k| i_peak * k as f64 / 18.0).collect();
                currents.extend([lim, lim + 5e-10, lim + 2e-9, 0.01, 1e-12]);
                sim.motor_steps(v, vv, &res, &currents, &mut out);
                for (k, &a) in currents.iter().enumerate() {
                    let one = bound::evaluate(&sim, node, v, vv, &res, Some(a));
                    assert_eq!(
                        one.is_some(),
                        out.ok[k],
                        "node {node}, {v} m/s, {a} A: refused by one and not the other"
                    );
                    if let Some((_, st)) = one {
                        assert_eq!(st.v_next_mps.to_bits(), out.v_next_mps[k].to_bits());
                        assert_eq!(st.dt_s.to_bits(), out.dt_s[k].to_bits());
                        assert_eq!(st.motor_energy_j.to_bits(), out.motor_energy_j[k].to_bits());
                        checked.0 += 1;
                    } else {
                        checked.1 += 1;
                    }
                }
            }
        }
    }
    // Both kinds seen in numbers.
    assert!(checked.0 > 50_000 && checked.1 > 10_000, "{checked:?}");
}
