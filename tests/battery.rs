#![cfg(not(target_arch = "wasm32"))]
//! Battery-electric cars, flying laps and the attempt (docs/model.md#battery-electric-powertrain,
//! docs/model.md#flying-laps-and-the-attempt): the joulemeter counts the pack's terminal
//! energy step by step, an ideal pack gives the motor's input, a flying lap ends as fast
//! as it starts, an attempt's laps add up to its totals, bad pack input is refused by
//! field, and the DP's estimate is within half a percent under every shipped design's own
//! strategy (it is an estimate, not a proven bound).

use mileage_studio::design::Design;
use mileage_studio::designs::{builtin_design, BUILTIN_DESIGNS};
use mileage_studio::error::{DesignError, Error};
use mileage_studio::optimize::bound::{self, BoundSettings};
use mileage_studio::{Simulator, Track};

fn shipped(id: &str) -> (Design, Track) {
    let d = builtin_design(id).unwrap();
    let t = Track::builtin(&d.track).unwrap();
    (d, t)
}

#[test]
fn the_joulemeter_counts_terminal_voltage_times_current_step_by_step() {
    for id in ["battery_urban_concept", "battery_prototype"] {
        let (d, t) = shipped(id);
        let mut sim = Simulator::new(&d, &t).unwrap();
        assert!(sim.scored_at_joulemeter());
        let r = sim.simulate(&d.strategy, true);
        assert!(r.completed, "{id}");
        let tr = r.trace.as_ref().unwrap();
        let (u, i, time) = (
            tr.column("terminal_voltage_v").unwrap(),
            tr.column("battery_current_a").unwrap(),
            tr.column("time_s").unwrap(),
        );
        let sum: f64 = (0..time.len() - 1)
            .map(|k| u[k] * i[k] * (time[k + 1] - time[k]))
            .sum();
        let jm = r.energy_j.joulemeter;
        assert!(jm > 0.0);
        assert!(
            (sum - jm).abs() <= 1e-9 * jm,
            "{id}: Σ U·I·Δt = {sum} J, joulemeter {jm} J"
        );
        assert_eq!(r.scored_by, "joulemeter");
        assert_eq!(r.scored_energy_j, jm);
        assert_eq!(r.score_unit, "km/kWh");
        let km_per_kwh = r.distance_m / 1000.0 / (jm / 3.6e6);
        assert!((r.score - km_per_kwh).abs() < 1e-9 * km_per_kwh);
        // The pack's own I²R loss is real, and not scored.
        assert!(r.energy_j.battery_loss > 0.0);
        let b = r.battery.unwrap();
        assert!(b.soc_end < b.soc_start);
    }
}

#[test]
fn an_ideal_pack_gives_exactly_the_motors_input() {
    let (mut d, t) = shipped("battery_urban_concept");
    let b = d.battery.as_mut().unwrap();
    b.cell.internal_resistance_ohm = 0.0;
    b.cell.ocv_v = vec![[0.0, 3.6], [1.0, 3.6]];
    d.powertrain.controller_efficiency = 1.0;
    d.powertrain.regeneration = false;
    let mut sim = Simulator::new(&d, &t).unwrap();
    let r = sim.simulate(&d.strategy, false);
    assert!(r.completed);
    let (jm, input) = (r.energy_j.joulemeter, r.energy_j.motor_input);
    assert!(input > 0.0);
    assert!(
        (jm - input).abs() <= 1e-9 * input,
        "joulemeter {jm} J against the motor's input {input} J"
    );
    assert_eq!(r.energy_j.battery_loss, 0.0);
}

#[test]
fn a_flying_lap_ends_as_fast_as_it_starts() {
    for id in ["battery_prototype", "hydrogen_prototype"] {
        let (d, t) = shipped(id);
        assert!(d.event.flying_laps, "{id}");
        let mut sim = Simulator::new(&d, &t).unwrap();
        let r = sim.simulate(&d.strategy, false);
        assert!(r.completed, "{id}");
        assert!(r.lap_start_kmh > 5.0, "{id}: {}", r.lap_start_kmh);
        assert!(
            (r.lap_end_kmh - r.lap_start_kmh).abs() < 1e-3,
            "{id}: starts at {} km/h, ends at {} km/h",
            r.lap_start_kmh,
            r.lap_end_kmh
        );
    }
}

#[test]
fn an_attempts_laps_add_up_to_its_totals() {
    for (id, _) in BUILTIN_DESIGNS {
        let (d, t) = shipped(id);
        let mut sim = Simulator::new(&d, &t).unwrap();
        let first = d.first_lap_strategy.clone().unwrap_or(d.strategy.clone());
        let a = sim.attempt(&first, &d.strategy, d.last_lap_strategy.as_ref());
        if a.laps.len() < d.event.laps as usize {
            // A lap that does not finish ends the attempt, which is then not valid.
            assert!(!a.feasible && !a.reasons.is_empty(), "{id}");
        }
        let time: f64 = a.laps.iter().map(|l| l.time_s).sum();
        let energy: f64 = a.laps.iter().map(|l| l.energy_j).sum();
        assert!((time - a.total_time_s).abs() < 1e-9 * time, "{id}");
        assert!((energy - a.energy_j).abs() < 1e-9 * energy, "{id}");
        if a.feasible {
            assert!((a.distance_m - t.length_m * d.event.laps as f64).abs() < 1e-6);
        }
        assert_eq!(a.laps[0].start_kmh, 0.0, "{id}: lap 1 starts on the grid");
        for w in a.laps.windows(2) {
            let expected = if d.event.flying_laps {
                w[0].end_kmh
            } else {
                0.0
            };
            assert_eq!(w[1].start_kmh, expected, "{id}");
            if let (Some(s0), Some(s1)) = (w[0].soc_end, w[1].soc_end) {
                assert!(s1 < s0, "{id}: the pack's charge carries over and falls");
            }
        }
        assert_eq!(a.time_limit_s, d.event.attempt_limit_s());
        assert_eq!(a.feasible, a.reasons.is_empty());
    }
}

fn refused(change: impl FnOnce(&mut Design)) -> Error {
    let (mut d, _) = shipped("battery_urban_concept");
    change(&mut d);
    Design::from_json(&d.to_json()).unwrap_err()
}

#[test]
fn bad_pack_input_is_refused_naming_the_field() {
    let e = refused(|d| d.battery.as_mut().unwrap().cell.internal_resistance_ohm = -0.01);
    assert!(
        matches!(&e, Error::Design(DesignError::OutOfRange { field, .. }) if field == "battery.cell.internal_resistance_ohm"),
        "{e}"
    );
    assert!(e.to_string().contains("negative"), "{e}");
    let e = refused(|d| d.battery.as_mut().unwrap().soc_start = 1.2);
    assert!(
        matches!(&e, Error::Design(DesignError::OutOfRange { field, .. }) if field == "battery.soc_start"),
        "{e}"
    );
    let e = refused(|d| {
        d.battery.as_mut().unwrap().cell.ocv_v =
            vec![[0.0, 3.0], [0.6, 3.9], [0.5, 3.7], [1.0, 4.2]]
    });
    assert!(
        matches!(&e, Error::Design(DesignError::Invalid { field, .. }) if field == "battery.cell.ocv_v"),
        "{e}"
    );
    assert!(e.to_string().contains("from empty to full"), "{e}");
    let e = refused(|d| {
        d.battery.as_mut().unwrap().cell.ocv_v = vec![[0.0, 3.9], [0.5, 3.7], [1.0, 4.2]]
    });
    assert!(
        e.to_string().contains("rises with its state of charge"),
        "{e}"
    );
    let e = refused(|d| d.battery = None);
    assert!(e.to_string().contains("battery"), "{e}");
}

#[test]
fn the_dp_estimate_is_never_beaten_by_more_than_half_a_percent() {
    for (id, _) in BUILTIN_DESIGNS {
        let (d, t) = shipped(id);
        let mut sim = Simulator::new(&d, &t).unwrap();
        let r = sim.simulate(&d.strategy, false);
        assert!(r.feasible, "{id}: {:?}", r.violations);
        let b = bound::solve(&mut sim, &BoundSettings::default()).unwrap();
        // The DP's figure is the optimum on its grid, an estimate: a strategy between its
        // grid points can come out below it (0.41 % is the most seen, on a gear-study
        // point), so it is held to within 0.5 % (docs/model.md#the-dp-bound-is-an-estimate).
        assert!(
            r.scored_energy_j >= 0.995 * b.energy_j,
            "{id}: the shipped strategy uses {} J, the DP's estimate is {} J",
            r.scored_energy_j,
            b.energy_j
        );
        assert_eq!(b.score_unit, r.score_unit, "{id}");
    }
}

#[test]
fn a_study_that_does_not_apply_to_a_battery_car_says_so() {
    use mileage_studio::optimize::GaSettings;
    use mileage_studio::study::Study;
    let (d, _) = shipped("battery_urban_concept");
    let e = Study::from_name("supercap")
        .unwrap()
        .points_in(&d, &GaSettings::default(), None)
        .unwrap_err();
    assert!(e.to_string().contains("has no supercapacitor"), "{e}");
    // The gear study runs for it (in km/kWh, tests/battery_studies.rs); the cells study is
    // a battery car's alone.
    assert!(!Study::from_name("gear")
        .unwrap()
        .points_in(&d, &GaSettings::default(), None)
        .unwrap()
        .is_empty());
    // A hydrogen design still runs the supercapacitor sizing, and not the cells study.
    let (h, _) = shipped("hydrogen_prototype");
    assert!(!Study::from_name("supercap")
        .unwrap()
        .points_in(&h, &GaSettings::default(), None)
        .unwrap()
        .is_empty());
    let e = Study::from_name("cells")
        .unwrap()
        .points_in(&h, &GaSettings::default(), None)
        .unwrap_err();
    assert!(e.to_string().contains("has no battery pack"), "{e}");
}
