#![cfg(not(target_arch = "wasm32"))]
//! Wind on the day (docs/model.md#wind): on an out-and-back test track with map
//! coordinates, each step's aerodynamic force against the closed form
//! `½ρC_DA·(v − w)|v − w|` for a head wind and a tail wind; a crosswind leaves the
//! straights' drag as in still air; a calm day is today's lap bit for bit; a track that
//! gives only its shape refuses a wind instead of ignoring it; bad wind input is refused
//! in words; and the proven floor still holds in wind.

mod common;

use mileage_studio::designs::{builtin_design, BUILTIN_DESIGNS};
use mileage_studio::optimize::bound::{self, FloorBasis};
use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::track::{native, Track, TrackOptions};
use mileage_studio::{Design, Simulator};

/// Straights of this length, m.
const STRAIGHT_M: f64 = 500.0;
/// Radius of the two half circles, m.
const RADIUS_M: f64 = 30.0;

/// A flat out-and-back lap with map coordinates: east along y = 0 for 500 m, a left half
/// circle, west back along y = 60 m, a left half circle to the line; every metre.
fn out_and_back() -> Track {
    let arc = std::f64::consts::PI * RADIUS_M;
    let lap = 2.0 * STRAIGHT_M + 2.0 * arc;
    let n = lap.floor() as usize;
    let at = |x: f64| -> (f64, f64, f64) {
        if x < STRAIGHT_M {
            (x, 0.0, 0.0)
        } else if x < STRAIGHT_M + arc {
            let a = (x - STRAIGHT_M) / RADIUS_M;
            (
                STRAIGHT_M + RADIUS_M * a.sin(),
                RADIUS_M - RADIUS_M * a.cos(),
                1.0 / RADIUS_M,
            )
        } else if x < 2.0 * STRAIGHT_M + arc {
            (STRAIGHT_M - (x - STRAIGHT_M - arc), 2.0 * RADIUS_M, 0.0)
        } else {
            let a = (x - 2.0 * STRAIGHT_M - arc) / RADIUS_M;
            (
                -RADIUS_M * a.sin(),
                RADIUS_M + RADIUS_M * a.cos(),
                1.0 / RADIUS_M,
            )
        }
    };
    let mut s = String::from("distance_m,elevation_m,curvature_per_m,east_m,north_m\n");
    for i in 0..=n {
        let x = i as f64;
        let (e, nn, k) = at(x);
        s.push_str(&format!("{x},0,{k},{e},{nn}\n"));
    }
    s.push_str(&format!("{lap},0,{},0,0\n", 1.0 / RADIUS_M));
    Track::from_text("out and back", &s, &TrackOptions::default()).expect("test track")
}

fn windy(mut d: Design, speed_m_s: f64, from_deg: f64) -> Design {
    d.environment.wind.speed_m_s = speed_m_s;
    d.environment.wind.from_deg = from_deg;
    d
}

/// A strategy that drives the whole out-and-back lap at a steady current.
fn steady() -> Strategy {
    let arc = std::f64::consts::PI * RADIUS_M;
    let lap = 2.0 * STRAIGHT_M + 2.0 * arc;
    Strategy {
        sections: vec![
            Section::motor(0.0, lap - 60.0, 14.0),
            Section::Brake {
                start_m: lap - 40.0,
            },
        ],
    }
}

/// Steps on the eastbound straight (0–480 m) and the westbound one, away from the bends.
fn straights(track: &Track) -> (Vec<usize>, Vec<usize>) {
    let arc = std::f64::consts::PI * RADIUS_M;
    let east = (5..480).collect();
    let w0 = (STRAIGHT_M + arc).ceil() as usize + 5;
    let west = (w0..w0 + 470).filter(|&i| i < track.steps()).collect();
    (east, west)
}

#[test]
fn head_and_tail_wind_drag_is_the_closed_form_on_each_straight() {
    let track = out_and_back();
    assert!(track.plan_oriented);
    let base = common::design();
    let half_rho_cda = 0.5
        * base.environment.air_density_kg_m3
        * base.vehicle.drag_coefficient
        * base.vehicle.frontal_area_m2;
    let w = 4.0;
    // A west wind (from 270°) blows east: a tail wind out, a head wind back.
    let mut sim = Simulator::new(&windy(base, w, 270.0), &track).unwrap();
    let (lap, steps) = sim.simulate_recorded(&steady());
    assert!(lap.completed, "{:?}", lap.violations);
    let (east, west) = straights(&track);
    let mut checked = 0;
    for (idx, along) in [(&east, w), (&west, -w)] {
        for &i in idx {
            let r = &steps[i];
            assert_eq!(r.node, i);
            assert!((sim.wind_along_mps(i) - along).abs() < 1e-9, "step {i}");
            let u = r.v_mps - along;
            let want = half_rho_cda * u * u.abs();
            let got = r.step.resist.aero_n;
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1e-3),
                "step {i} at {:.3} m/s: {got} N against {want} N",
                r.v_mps
            );
            checked += 1;
        }
    }
    assert!(checked > 900, "{checked}");
    // The trace's wind column is the wind along each step: +4 m/s out, −4 back, and its
    // drag the recorded step's; in calm air the column is zero.
    let traced = sim.simulate(&steady(), true);
    let t = traced.trace.as_ref().unwrap();
    let (wind, aero) = (
        t.column("wind_along_m_s").unwrap(),
        t.column("aero_n").unwrap(),
    );
    for (idx, along) in [(&east, w), (&west, -w)] {
        for &i in idx {
            assert_eq!(wind[i], along, "node {i}");
            assert_eq!(aero[i], steps[i].step.resist.aero_n, "node {i}");
        }
    }
    let mut calm = Simulator::new(&common::design(), &track).unwrap();
    let c = calm.simulate(&steady(), true);
    assert!(c
        .trace
        .unwrap()
        .column("wind_along_m_s")
        .unwrap()
        .iter()
        .all(|v| *v == 0.0));
    // The car goes faster than this wind, so its tail wind lowers the drag and its head
    // wind raises it against still air at the same speed.
    let i = east[200];
    let v = steps[i].v_mps;
    assert!(v > w);
    assert!(steps[i].step.resist.aero_n < half_rho_cda * v * v);
    let j = west[200];
    let v = steps[j].v_mps;
    assert!(steps[j].step.resist.aero_n > half_rho_cda * v * v);
}

#[test]
fn a_tail_wind_faster_than_the_car_pushes_it() {
    let track = out_and_back();
    let sim = Simulator::new(&windy(common::design(), 10.0, 270.0), &track).unwrap();
    // At 3 m/s eastbound in a 10 m/s tail wind the air pushes: negative drag.
    let r = sim.resistances(100, 3.0, 9.0);
    assert!(r.aero_n < 0.0, "{}", r.aero_n);
    let d = common::design();
    let half_rho_cda = 0.5
        * d.environment.air_density_kg_m3
        * d.vehicle.drag_coefficient
        * d.vehicle.frontal_area_m2;
    assert!((r.aero_n + half_rho_cda * 49.0).abs() < 1e-9);
}

#[test]
fn a_crosswind_leaves_the_straights_as_in_still_air() {
    let track = out_and_back();
    // From the south: square to both straights.
    let mut calm = Simulator::new(&common::design(), &track).unwrap();
    let mut cross = Simulator::new(&windy(common::design(), 5.0, 180.0), &track).unwrap();
    let (east, west) = straights(&track);
    for &i in east.iter().chain(&west) {
        assert!(cross.wind_along_mps(i).abs() < 1e-9, "step {i}");
        let a = calm.resistances(i, 7.0, 49.0).aero_n;
        let b = cross.resistances(i, 7.0, 49.0).aero_n;
        assert!((a - b).abs() < 1e-9 * a, "step {i}: {a} against {b}");
    }
    // In the bends the wind is along the track somewhere: the laps differ.
    let a = calm.simulate(&steady(), false);
    let b = cross.simulate(&steady(), false);
    assert_ne!(a.lap_time_s, b.lap_time_s);
}

#[test]
fn a_calm_day_is_todays_lap_bit_for_bit() {
    for (id, _) in BUILTIN_DESIGNS {
        let d = builtin_design(id).unwrap();
        for t in ["silesia-ring-2025", "synthetic-london-2016"] {
            let track = Track::builtin(t).unwrap();
            let Ok(mut a) = Simulator::new(&d, &track) else {
                continue;
            };
            // A calm day with a direction and gusts set: the lap takes the mean, 0.
            let mut dc = d.clone();
            dc.environment.wind.from_deg = 123.0;
            dc.environment.wind.gust_m_s = 2.0;
            let mut b = Simulator::new(&dc, &track).unwrap();
            assert!(!b.windy());
            let ra = a.simulate(&d.strategy, true);
            let rb = b.simulate(&d.strategy, true);
            assert_eq!(ra, rb, "{id} on {t}");
            assert_eq!(bound::floor(&a), bound::floor(&b), "{id} on {t}");
            assert_eq!(a.fastest_lap(), b.fastest_lap(), "{id} on {t}");
        }
    }
}

#[test]
fn a_track_that_gives_only_its_shape_refuses_a_wind() {
    let track = Track::builtin("synthetic-london-2016").unwrap();
    assert!(!track.plan_oriented);
    let e = Simulator::new(&windy(common::design(), 3.0, 90.0), &track)
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot be applied"), "{e}");
    assert!(e.contains("synthetic"), "{e}");
    assert!(!e.contains('_'), "no code notation: {e}");
    // Calm is fine on it.
    Simulator::new(&windy(common::design(), 0.0, 90.0), &track).unwrap();
    // Written as the native file and read back, it still says it is a shape only.
    let text = native::write(&track);
    assert!(text.contains(native::SHAPE_ONLY_COMMENT));
    let back = Track::from_text("back", &text, &TrackOptions::default()).unwrap();
    assert!(!back.plan_oriented);
    // The organisers' file has map coordinates.
    let silesia = Track::builtin("silesia-ring-2025").unwrap();
    assert!(silesia.plan_oriented);
    let text = native::write(&silesia);
    assert!(!text.contains(native::SHAPE_ONLY_COMMENT));
    let back = Track::from_text("back", &text, &TrackOptions::default()).unwrap();
    assert!(back.plan_oriented);
}

#[test]
fn bad_wind_input_is_refused_in_words() {
    for (speed, from, gust, field) in [
        (-1.0, 0.0, 0.0, "wind speed"),
        (f64::NAN, 0.0, 0.0, "wind speed"),
        (40.0, 0.0, 0.0, "wind speed"),
        (3.0, 400.0, 0.0, "wind from"),
        (3.0, -10.0, 0.0, "wind from"),
        (3.0, 10.0, -1.0, "gusts"),
    ] {
        let mut d = windy(common::design(), speed, from);
        d.environment.wind.gust_m_s = gust;
        let e = d.validate().unwrap_err().to_string().to_lowercase();
        assert!(e.contains(field), "{speed} {from} {gust}: {e}");
        assert!(e.contains("m/s") || e.contains('°'), "{e}");
    }
    // The design file refuses a misspelt wind field.
    let mut v = serde_json::to_value(common::design()).unwrap();
    v["environment"]["wind"]["speed_kmh"] = serde_json::json!(3.0);
    assert!(Design::from_json(&v.to_string()).is_err());
}

#[test]
fn the_floor_holds_in_wind_on_every_shipped_design() {
    let track = Track::builtin("silesia-ring-2025").unwrap();
    for (id, _) in BUILTIN_DESIGNS {
        let d = builtin_design(id).unwrap();
        let Ok(mut calm) = Simulator::new(&d, &track) else {
            continue;
        };
        let calm_lap = calm.simulate(&d.strategy, false);
        for from in [0.0, 90.0, 180.0, 270.0, 45.0] {
            let mut sim = Simulator::new(&windy(d.clone(), 4.0, from), &track).unwrap();
            assert!(sim.windy());
            let r = sim.simulate(&d.strategy, false);
            if !r.completed {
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
            assert!(
                r.scored_energy_j >= f.energy_j,
                "{id} from {from}°: {} J below its floor {} J",
                r.scored_energy_j,
                f.energy_j
            );
            // The wind changes the lap (which way depends on where the strategy drives
            // and coasts: a steady wind need not slow a lap of sections).
            assert_ne!(r.lap_time_s, calm_lap.lap_time_s, "{id} from {from}°");
        }
    }
}

#[test]
fn robustness_draws_the_days_wind_and_refuses_it_on_a_shape_only_track() {
    use mileage_studio::robustness::{robustness, RobustnessSettings, Tolerances};
    let d = builtin_design("battery_prototype").unwrap();
    let track = Track::builtin(&d.track).unwrap();
    let only_wind = Tolerances {
        wind_m_s: 3.0,
        ..Tolerances::none()
    };
    let s = RobustnessSettings {
        samples: 12,
        seed: 7,
        tolerances: only_wind,
    };
    let r = robustness(&d, &track, &s).unwrap();
    // Every draw is a different day: no sample is the calm plan itself.
    assert!(r.samples.iter().all(|x| x.time_s != r.nominal.time_s));
    let spread = r.samples.iter().map(|x| x.time_s).fold(f64::NAN, f64::max)
        - r.samples.iter().map(|x| x.time_s).fold(f64::NAN, f64::min);
    assert!(spread > 0.1, "{spread} s");
    // The same seed, the same days.
    assert_eq!(robustness(&d, &track, &s).unwrap().samples, r.samples);
    // No tolerance at all: every sample is the plan.
    let none = RobustnessSettings {
        tolerances: Tolerances::none(),
        ..s
    };
    let r0 = robustness(&d, &track, &none).unwrap();
    assert!(r0.samples.iter().all(|x| *x == r0.nominal));
    // On a shape-only track a drawn wind has no direction to take: refused in words.
    let seed = builtin_design("seed_urban_concept").unwrap();
    let london = Track::builtin(&seed.track).unwrap();
    let e = robustness(&seed, &london, &s).unwrap_err().to_string();
    assert!(e.contains("cannot be applied"), "{e}");
}

#[test]
fn the_page_edits_the_wind_in_words_and_refuses_it_where_it_cannot_apply() {
    use mileage_studio::design::DEFAULT_DESIGN_JSON;
    use mileage_studio::studio::Studio;
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let views = mileage_studio::fields::field_views(s.design());
    for (key, label, unit) in [
        ("environment.wind.speed_m_s", "wind speed", "m/s"),
        ("environment.wind.from_deg", "wind from", "°"),
        ("environment.wind.gust_m_s", "gusts", "m/s"),
    ] {
        let v = views.iter().find(|v| v.key == key).expect(key);
        assert!(v.label.contains(label), "{key}: {}", v.label);
        assert_eq!(v.unit, unit, "{key}");
        assert_eq!(v.group, "Environment", "{key}");
    }
    // The default track is a segment table: a wind is refused, and the design kept.
    let before = s.design_json();
    let e = s
        .set_field("environment.wind.speed_m_s", 3.0)
        .unwrap_err()
        .user_message();
    assert!(e.contains("cannot be applied") && !e.contains('_'), "{e}");
    assert_eq!(s.design_json(), before);
    // A direction alone is fine anywhere.
    s.set_field("environment.wind.from_deg", 270.0).unwrap();
    // On the organisers' Silesia file the wind applies, and undo takes it back.
    s.load_builtin_design("battery_prototype").unwrap();
    s.set_field("environment.wind.speed_m_s", 4.0).unwrap();
    assert_eq!(s.design().environment.wind.speed_m_s, 4.0);
    s.undo();
    assert_eq!(s.design().environment.wind.speed_m_s, 0.0);
}

/// GA settings small enough for a test of the wind study's machinery.
fn tiny_ga() -> mileage_studio::optimize::GaSettings {
    mileage_studio::optimize::GaSettings {
        population: 12,
        generations: 4,
        polish_evaluations: 20,
        ..Default::default()
    }
}

#[test]
fn the_wind_study_keeps_the_calm_plan_beside_the_replanned_one_and_draws_a_polar_chart() {
    use mileage_studio::plot::{study_svg, TableView};
    use mileage_studio::study::{run_points, Study};
    let d = builtin_design("battery_prototype").unwrap();
    let track = Track::builtin(&d.track).unwrap();
    let s = Study::from_name("wind").unwrap();
    let pts = s.points(&d, &tiny_ga());
    assert_eq!(pts.len(), 17);
    // Only every other direction, to keep the test short: calm, then 3 m/s from N, E, S, W.
    let idx = [0, 1, 3, 5, 7];
    let res = run_points(&pts, &idx, &track).unwrap();
    let table = s.table(&res);
    let c = |n: &str| {
        table
            .columns
            .iter()
            .position(|x| x == n)
            .unwrap_or_else(|| panic!("{n}: {:?}", table.columns))
    };
    // A battery table: no hydrogen names.
    assert!(
        table.columns.iter().all(|n| !n.contains("hydrogen")),
        "{:?}",
        table.columns
    );
    let (cs, cd) = (c("wind_m_s"), c("from_deg"));
    let (ck, ct, cm) = (
        c("calm_plan_km_per_kwh"),
        c("calm_plan_lap_time_s"),
        c("calm_plan_meets_limit"),
    );
    assert_eq!(table.rows[0][cs], Some(0.0));
    for row in &table.rows {
        // The kept plan is the design's own strategy in that wind, simulated directly.
        let w = windy(d.clone(), row[cs].unwrap(), row[cd].unwrap());
        let mut sim = Simulator::new(&w, &track).unwrap();
        let lap = sim.simulate(&d.strategy, false);
        assert_eq!(row[ck], Some(lap.score), "{row:?}");
        assert_eq!(row[ct], Some(lap.lap_time_s), "{row:?}");
        let valid = lap.completed && lap.violations.is_empty();
        assert_eq!(row[cm], Some(if valid { 1.0 } else { 0.0 }), "{row:?}");
    }
    assert!(
        table
            .findings
            .iter()
            .any(|f| f.contains("re-optimised for the day")),
        "{:?}",
        table.findings
    );
    assert!(
        table
            .findings
            .iter()
            .any(|f| f.contains("the calm plan kept as it is")),
        "{:?}",
        table.findings
    );
    let svg = study_svg(&TableView::from(&table), 640, 480).unwrap();
    for text in [
        "calm (100 %)",
        "3 m/s, re-optimised",
        "3 m/s, calm plan kept",
        "\nN\n",
        "\nE\n",
    ] {
        assert!(svg.contains(text), "{text} not in the chart");
    }
    // On a shape-only track the windy points are refused in words.
    let seed = builtin_design("seed_urban_concept").unwrap();
    let london = Track::builtin(&seed.track).unwrap();
    let pts = s.points(&seed, &tiny_ga());
    let e = run_points(&pts, &[1], &london).unwrap_err().to_string();
    assert!(e.contains("cannot be applied"), "{e}");
    // And a run of the whole study there is refused before any point is searched.
    let options = mileage_studio::study::StudyOptions {
        seeds: 1,
        range: None,
        robust: Vec::new(),
    };
    let e = match mileage_studio::study::StudyRun::new(s, &seed, &london, &tiny_ga(), options) {
        Ok(_) => panic!("a wind study on a shape-only track ran"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("needs a track that says which way it points"),
        "{e}"
    );
}
