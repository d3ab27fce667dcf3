#![cfg(not(target_arch = "wasm32"))]
//! Analytic physics on authored test tracks (docs/model.md#longitudinal-dynamics): each case has a closed form,
//! and the tolerance says how far the 1 m scheme may drift from it.

mod common;

use common::{design, native_track};
use mileage_studio::cornering::{cornering_drag_direct, CorneringMap};
use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::Simulator;

fn motor(start_m: f64, length_m: f64, current_a: f64) -> Section {
    Section::motor(start_m, length_m, current_a)
}

/// On a long flat straight at a constant current the car settles at the speed where the
/// tractive force equals the resistances; there the trace must show exactly that balance.
#[test]
fn constant_speed_on_flat_straight_tractive_force_equals_resistances() {
    // The speed approaches its terminal value as e^(−2Bx/m) (m/2B ≈ 900 m here), so the
    // straight is long enough for e^(−20).
    let track = native_track(20000, |_| 10.0, |_| 0.0);
    let mut sim = Simulator::new(&design(), &track).unwrap();
    let s = Strategy {
        sections: vec![
            motor(0.0, 19990.0, 12.0),
            Section::Brake { start_m: 19990.0 },
        ],
    };
    let r = sim.simulate(&s, true);
    let t = r.trace.as_ref().unwrap();
    let i = 19000; // well after the speed has settled
    let col = |n: &str| t.column(n).unwrap()[i];
    let resist = col("aero_n")
        + col("rolling_n")
        + col("grade_n")
        + col("cornering_n")
        + col("compensation_n");
    let fx = col("tractive_n");
    assert!(
        col("accel_mps2").abs() < 1e-6,
        "not settled: a = {}",
        col("accel_mps2")
    );
    assert!(
        (fx - resist).abs() / resist < 1e-4,
        "F_x {fx} N vs resistances {resist} N"
    );
    // And the speed is steady.
    let v = t.column("speed_kmh").unwrap();
    assert!((v[18000] - v[19000]).abs() < 1e-6);
}

/// Coast-down on a flat straight: `m v dv/dx = −(A + B v²)` has
/// `v(x)² = (v₀² + A/B) e^{−2B(x−x₀)/m} − A/B` (m including the wheels' inertia, the motor
/// decoupled by the freehub). The scheme holds forces over 1 m steps, so it may differ
/// from the closed form by a little; 0.5 % is the bound asked for.
#[test]
fn coast_down_matches_closed_form() {
    let track = native_track(1600, |_| 10.0, |_| 0.0);
    let d = design();
    let mut sim = Simulator::new(&d, &track).unwrap();
    let s = Strategy {
        sections: vec![motor(0.0, 300.0, 40.0), Section::Brake { start_m: 1590.0 }],
    };
    let r = sim.simulate(&s, true);
    assert!(r.completed);
    let t = r.trace.as_ref().unwrap();
    let v = t.column("speed_kmh").unwrap();
    let mass = d.vehicle.mass_kg();
    let m = mass + d.vehicle.wheel_inertia_kgm2 / d.tyres.radius_m.powi(2);
    let a = d.tyres.rolling_resistance * mass * d.environment.gravity_m_s2;
    let b = 0.5
        * d.environment.air_density_kg_m3
        * d.vehicle.drag_coefficient
        * d.vehicle.frontal_area_m2;
    let ds = track.step_m;
    let i0 = track.node_at(300.0);
    let v0 = v[i0] / 3.6;
    let mut worst = 0.0f64;
    for i in (i0..track.node_at(1580.0)).step_by(10) {
        let x = (i - i0) as f64 * ds;
        let exact = ((v0 * v0 + a / b) * (-2.0 * b * x / m).exp() - a / b).sqrt();
        let got = v[i] / 3.6;
        worst = worst.max((got - exact).abs() / exact);
    }
    assert!(worst < 0.005, "worst relative error {worst}");
}

/// A pure climb costs `m g Δh` at the wheel: the grade work over the ramp equals the
/// potential energy gained, and over a closed lap it nets to zero.
#[test]
fn pure_climb_costs_m_g_delta_h() {
    // Up 10 m over 400 m, flat, down 10 m over 400 m, flat.
    let z = |x: f64| {
        if x < 200.0 {
            0.0
        } else if x < 600.0 {
            (x - 200.0) / 40.0
        } else if x < 1000.0 {
            10.0
        } else if x < 1400.0 {
            10.0 - (x - 1000.0) / 40.0
        } else {
            0.0
        }
    };
    let track = native_track(1800, z, |_| 0.0);
    let d = design();
    let mut sim = Simulator::new(&d, &track).unwrap();
    let s = Strategy {
        sections: vec![motor(0.0, 1000.0, 45.0), Section::Brake { start_m: 1700.0 }],
    };
    let r = sim.simulate(&s, true);
    assert!(r.completed, "{:?}", r.violations);
    let t = r.trace.as_ref().unwrap();
    let g = t.column("grade_n").unwrap();
    let ds = track.step_m;
    let climb_work: f64 = g[..track.node_at(800.0)].iter().map(|f| f * ds).sum();
    let mgh = d.vehicle.mass_kg()
        * d.environment.gravity_m_s2
        * (track.elevation_m[track.node_at(800.0)] - track.elevation_m[0]);
    assert!(
        (climb_work - mgh).abs() / mgh < 1e-3,
        "climb work {climb_work} J vs m g Δh {mgh} J"
    );
    assert!((mgh - 170.0 * 9.80665 * 10.0).abs() / mgh < 1e-3);
    assert!(
        r.energy_j.grade.abs() < 1e-3 * mgh,
        "net grade work over the lap {}",
        r.energy_j.grade
    );
}

/// Time is the integral of dx / v: with the acceleration held over a step the exact step
/// time is `2 Δx / (v_i + v_{i+1})`, and the lap time is their sum.
#[test]
fn time_is_integral_of_dx_over_v() {
    let track = common::silesia();
    let mut sim = Simulator::new(&design(), &track).unwrap();
    let s = Strategy {
        sections: vec![
            motor(0.0, 200.0, 30.0),
            motor(500.0, 200.0, 20.0),
            motor(900.0, 200.0, 20.0),
            Section::Brake { start_m: 1290.0 },
        ],
    };
    let r = sim.simulate(&s, true);
    assert!(r.completed, "{:?}", r.violations);
    let v = r.trace.as_ref().unwrap().column("speed_kmh").unwrap();
    let ds = track.step_m;
    let integral: f64 = v.windows(2).map(|w| 2.0 * ds / ((w[0] + w[1]) / 3.6)).sum();
    assert!(
        (integral - r.lap_time_s).abs() / r.lap_time_s < 1e-9,
        "∫dx/v {integral} s vs lap time {} s",
        r.lap_time_s
    );
}

/// The pre-computed cornering map agrees with the direct bicycle-model solution.
#[test]
fn cornering_map_matches_direct_solution() {
    let d = design();
    let track = common::silesia();
    let sim = Simulator::new(&d, &track).unwrap();
    let map: &CorneringMap = sim.cornering_map();
    let p = *map.params();
    let mut bad = Vec::new();
    for v in [1.3, 4.77, 7.0, 9.72, 12.05, 16.6] {
        for r in [12.0, 19.6, 33.3, 50.0, 140.0, 900.0] {
            for sign in [1.0, -1.0] {
                let direct = cornering_drag_direct(&p, v, sign / r);
                let mapped = map.drag_n(v, sign / r);
                let err = (mapped - direct).abs();
                if err > 0.01 * direct + 1e-4 {
                    bad.push((v, r, direct, mapped));
                }
            }
        }
    }
    // 1 % of the value, or 0.1 mN where the drag itself is negligible (a 900 m radius).
    assert!(
        bad.is_empty(),
        "(speed, radius, direct, mapped) out of tolerance: {bad:?}"
    );
    assert_eq!(map.drag_n(7.0, 0.0), 0.0);
    // Outside the grid it falls back to the direct solution.
    assert_eq!(
        map.drag_n(30.0, 0.02),
        cornering_drag_direct(&p, 30.0, 0.02)
    );
}

/// Freehub: with the motor off the effective mass excludes motor and gearbox inertia, so
/// a coasting car decelerates exactly by resistances / (M + J_w/r²).
#[test]
fn freehub_decouples_motor_inertia_when_coasting() {
    let track = native_track(1000, |_| 10.0, |_| 0.0);
    let d = design();
    let mut sim = Simulator::new(&d, &track).unwrap();
    let s = Strategy {
        sections: vec![motor(0.0, 200.0, 40.0), Section::Brake { start_m: 990.0 }],
    };
    let r = sim.simulate(&s, true);
    let t = r.trace.as_ref().unwrap();
    let i = track.node_at(400.0);
    let m_coast = d.vehicle.mass_kg() + d.vehicle.wheel_inertia_kgm2 / d.tyres.radius_m.powi(2);
    let res = t.column("aero_n").unwrap()[i] + t.column("rolling_n").unwrap()[i];
    let a = t.column("accel_mps2").unwrap()[i];
    assert!(
        (a + res / m_coast).abs() < 1e-12,
        "a = {a}, expected {}",
        -res / m_coast
    );
    // Motoring, the rotor inertia through the ratio is in the effective mass.
    assert!(r.energy_j.rotor_freewheel > 0.0);
}

/// Braking grip (docs/model.md#braking-grip): every wheel brakes, so the tyres give at
/// most `μ·W·cos θ`. Braking to the lap line from the last metre after a push on a flat
/// kilometre asks several times that and the lap is not valid, with where and by how much;
/// braking over 30 m asks less and is.
#[test]
fn braking_harder_than_the_tyres_grip_is_a_violation() {
    use mileage_studio::sim::Violation;
    let d = design();
    let t = native_track(1000, |_| 0.0, |_| 0.0);
    let lap = t.length_m;
    let mut sim = Simulator::new(&d, &t).unwrap();
    // A long push, then braking to the stop from `from_end` metres before the line.
    let strategy = |from_end: f64| Strategy {
        sections: vec![
            motor(0.0, lap - 60.0, 30.0),
            Section::Brake {
                start_m: (lap - from_end).floor(),
            },
        ],
    };
    let late = sim.simulate(&strategy(1.0), false);
    let v = late
        .violations
        .iter()
        .find_map(|v| match *v {
            Violation::Braking {
                from_m,
                braking_n,
                available_n,
                ..
            } => Some((from_m, braking_n, available_n)),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{:?}", late.violations));
    assert!(!late.feasible);
    assert!(v.0 >= lap - 2.0, "at {} m", v.0);
    // μ·W for the default car: 0.8 × its weight.
    let weight = d.vehicle.mass_kg() * 9.81;
    assert!(
        (v.2 - d.tyres.friction_dry * weight).abs() < 0.02 * weight,
        "{v:?}"
    );
    assert!(v.1 > 2.0 * v.2, "{v:?}");
    let text = late
        .violations
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join("; ");
    assert!(text.contains("the tyres can give"), "{text}");
    let early = sim.simulate(&strategy(30.0), false);
    assert!(
        !early
            .violations
            .iter()
            .any(|v| matches!(v, Violation::Braking { .. })),
        "{:?}",
        early.violations
    );
}

/// The controller holds the current at the motor's limit when a section asks for more:
/// the lap stays valid and the held stretch is reported with what was asked and what was
/// delivered (docs/model.md#current-held-at-the-motors-limit), and a lap asking exactly
/// the delivered current drives the same.
#[test]
fn current_asked_above_the_motors_limit_is_held_there_and_the_lap_stays_valid() {
    use mileage_studio::track::{Track, DEFAULT_TRACK};
    let d = design();
    let t = Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = Simulator::new(&d, &t).unwrap();
    let peak = sim.motor().i_peak;
    let lap = |sim: &mut Simulator, a: f64| {
        let s = Strategy {
            sections: vec![
                motor(0.0, 200.0, a),
                motor(900.0, 300.0, 25.0),
                Section::Brake {
                    start_m: t.length_m - 40.0,
                },
            ],
        };
        sim.simulate(&s, false)
    };
    let asked = lap(&mut sim, peak + 40.0);
    assert!(!asked.current_held.is_empty());
    let h = asked.current_held[0];
    assert_eq!(h.from_m, 0.0);
    assert!(
        h.requested_a == peak + 40.0 && h.delivered_a <= peak + 1e-9,
        "{h:?}"
    );
    assert!(h.to_m <= 200.0 + 1.0);
    assert!(h.to_string().contains("held at the motor's limit"), "{h}");
    let at_peak = lap(&mut sim, peak);
    assert_eq!(asked.feasible, at_peak.feasible, "{:?}", asked.violations);
    assert_eq!(asked.violations, at_peak.violations);
    assert_eq!(asked.lap_time_s, at_peak.lap_time_s);
    assert_eq!(asked.scored_energy_j, at_peak.scored_energy_j);
    let json = serde_json::to_value(&asked).unwrap();
    let held = &json["current_held"][0];
    for key in ["from_m", "to_m", "requested_a", "delivered_a"] {
        assert!(held[key].is_number(), "{key}: {held}");
    }
}
