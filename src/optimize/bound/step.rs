//! The DP's one step ([`evaluate`]): a control at a state, stepped by the lap's own
//! one-step physics ([`Simulator::step_with`]).

use super::dp::Control;
use crate::sim::{Resistances, Simulator, Step, StepControl, StepEnd};

/// The DP's evaluation of one control at node `i`, speed `v` (`vv` = v², which the DP
/// takes as `v * v`), with the resistances `res` at that state: the one-step physics of
/// [`Simulator::step_with`], the lap loop's own. A motor current counts only if the
/// motor delivers it as asked (within its current and voltage limits, with positive
/// torque); coasting always counts; a step that stalls or cannot start does not.
/// Returns the control as the DP records it and the step.
#[inline]
pub(crate) fn evaluate(
    sim: &Simulator,
    i: usize,
    v: f64,
    vv: f64,
    res: &Resistances,
    current: Option<f64>,
) -> Option<(Control, Step)> {
    let (control, step_control) = match current {
        None => (Control::Coast, StepControl::Coast),
        Some(a) => (Control::Motor(a), StepControl::Motor(a)),
    };
    let st = sim.step_with(i, v, vv, res, step_control);
    if st.end != StepEnd::Reached {
        return None;
    }
    if current.is_some() && (!st.engaged || st.limited_to_a.is_some()) {
        return None;
    }
    Some((control, st))
}

/// One step of the DP's physics at node `i`, speed `v` and a motor current (`None`:
/// coast): (acceleration, engaged, current), or `None` if out of reach. For the tests that
/// check the DP against other solvers.
#[cfg(test)]
pub(crate) fn probe_step(
    sim: &Simulator,
    i: usize,
    v: f64,
    current: Option<f64>,
) -> Option<(f64, bool, f64)> {
    let vv = v * v;
    let res = sim.resistances(i, v, vv);
    evaluate(sim, i, v, vv, &res, current).map(|(_, st)| (st.accel_mps2, st.engaged, st.current_a))
}

#[cfg(test)]
mod tests {
    //! The lap loop and the DP bound share one step function: run a lap, record every step it
    //! took, and evaluate the same (node, speed, control) the way the DP does — the two must
    //! be equal, bit for bit, step for step. And the DP's value against a brute force on a
    //! tiny track, with the same one-step physics.

    use super::super::dp::{solve_fixed, Control};
    use super::super::fixtures::design;
    use super::super::BoundSettings;
    use super::{evaluate, probe_step};
    use crate::powertrain::Configuration;
    use crate::sim::{StepControl, StepEnd, StepRecord};
    use crate::track::TrackOptions;
    use crate::{Section, Simulator, Strategy, Track};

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
            match evaluate(&sim, node, v, vv, &res, current) {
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
                        step.limited_to_a.is_some()
                            || !step.engaged
                            || step.end != StepEnd::Reached,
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
        assert!(evaluate(&sim, 10, v, v * v, &res, Some(i_peak * 2.0)).is_none());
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
            let mut out = crate::sim::MotorSteps::default();
            for node in (0..track.steps()).step_by(37) {
                for j in 0..=160 {
                    let v = j as f64 * 0.1;
                    let vv = v * v;
                    let res = sim.resistances(node, v, vv);
                    let lim = sim.current_limit_at_a(v);
                    let mut currents: Vec<f64> =
                        (1..=20).map(|k| i_peak * k as f64 / 18.0).collect();
                    currents.extend([lim, lim + 5e-10, lim + 2e-9, 0.01, 1e-12]);
                    sim.motor_steps(v, vv, &res, &currents, &mut out);
                    for (k, &a) in currents.iter().enumerate() {
                        let one = evaluate(&sim, node, v, vv, &res, Some(a));
                        assert_eq!(
                            one.is_some(),
                            out.ok[k],
                            "node {node}, {v} m/s, {a} A: refused by one and not the other"
                        );
                        if let Some((_, st)) = one {
                            assert_eq!(st.v_next_mps.to_bits(), out.v_next_mps[k].to_bits());
                            assert_eq!(st.dt_s.to_bits(), out.dt_s[k].to_bits());
                            assert_eq!(
                                st.motor_energy_j.to_bits(),
                                out.motor_energy_j[k].to_bits()
                            );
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

    fn probe(sim: &Simulator, i: usize, v: f64, current: Option<f64>) -> Option<(f64, bool, f64)> {
        probe_step(sim, i, v, current)
    }

    /// A tiny flat straight (45 m in 11 steps of 4.09 m): enumerate every sequence of {coast, 20 A,
    /// 40 A} followed by "brake to the stop" from any step, and compare the best H + λT with
    /// the DP's value on a fine speed grid.
    #[test]
    fn dp_matches_brute_force_on_a_tiny_track() {
        let mut text = String::from("distance_m,elevation_m,curvature_per_m\n");
        for i in 0..=45 {
            text.push_str(&format!("{i},0,0\n"));
        }
        let t = Track::from_text(
            "tiny",
            &text,
            &TrackOptions {
                step_m: 4.0,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(t.steps(), 11);
        let mut d = design();
        d.powertrain.configuration = Configuration::FuelCellActive;
        let sim = Simulator::new(&d, &t).unwrap();
        let lambda = 40.0;
        let s = BoundSettings {
            speed_step_mps: 0.002,
            current_step_a: 20.0,
            fixed_current_step: true,
            ..Default::default()
        };
        let dp = solve_fixed(&sim, &s, lambda);
        assert!(dp.complete);
        // Brute force, with the same one-step physics, continuous speed.
        let fc = sim.fuel_cell().clone();
        let eta_d = d.powertrain.dcdc_efficiency;
        let m = sim.motor().clone();
        let n_over_r = sim.gear_ratio() / d.tyres.radius_m;
        let power = |v: f64, i: f64| m.voltage_v(n_over_r * v, i) * i;
        let sim2 = Simulator::new(&d, &t).unwrap();
        let mut best = f64::INFINITY;
        let n = t.steps();
        let ds = t.step_m;
        let mass = d.vehicle.mass_kg() + d.vehicle.wheel_inertia_kgm2 / d.tyres.radius_m.powi(2);
        for code in 0..3usize.pow(n as u32) {
            let (mut v, mut cost, mut c) = (0.0f64, 0.0f64, code);
            for i in 0..n {
                // Option: brake from here (v > 0, the car would not stop sooner by itself).
                if v > 0.0 {
                    let remaining = t.length_m - i as f64 * ds;
                    let res = crate::vehicle::aero_drag_n(1.225, 0.162, v)
                        + d.tyres.rolling_resistance * d.vehicle.mass_kg() * 9.80665;
                    if mass * v * v / (2.0 * remaining) >= res {
                        best = best.min(cost + lambda * 2.0 * remaining / v);
                    }
                }
                let u = c % 3;
                c /= 3;
                let cur = [None, Some(20.0), Some(40.0)][u];
                let Some((a, engaged, i_m)) = probe(&sim2, i, v, cur) else {
                    break;
                };
                let v2 = v * v + 2.0 * a * ds;
                if v2 <= 0.0 {
                    break;
                }
                let v1 = v2.sqrt();
                let dt = 2.0 * ds / (v + v1);
                if engaged {
                    let e_m = 0.5 * (power(v, i_m) + power(v1, i_m)) * dt;
                    let e_fc = e_m / eta_d;
                    cost += e_fc / fc.efficiency(e_fc / dt);
                }
                cost += lambda * dt;
                v = v1;
            }
        }
        assert!(best.is_finite());
        let rel = (dp.value_j - best).abs() / best;
        assert!(
            rel < 0.005,
            "DP {} vs brute force {best} ({:.3} %)",
            dp.value_j,
            100.0 * rel
        );
        assert!(matches!(dp.controls.last(), Some(Control::Brake)));
    }
}
