#![cfg(not(target_arch = "wasm32"))]
//! The studio core natively (`mileage_studio::studio`): every edit the page makes, from
//! the text a user types or a file's text, succeeds or leaves the studio exactly as it
//! was; drags, the plan map's projection, an optimiser's result applied, the bound
//! report, the Sankey flows, share links and the views the page shows.

use mileage_studio::design::DEFAULT_DESIGN_JSON;
use mileage_studio::share;
use mileage_studio::strategy::{Part, Section};
use mileage_studio::studio::{
    self, apply_result, colour_bands, nearest_position_m, OptimiserResult, SavedState, Studio,
    TrackSource,
};
use mileage_studio::track::DEFAULT_TRACK;
use proptest::prelude::*;

fn hydrogen(s: &mut Studio) -> u64 {
    s.simulate().energy_j.hydrogen.to_bits()
}

fn silesia() -> String {
    let p = concat!(env!("CARGO_MANIFEST_DIR"), "/tracks/silesia_ring_2025.csv");
    std::fs::read_to_string(p).expect("tracks/silesia_ring_2025.csv is in the repository")
}

#[test]
fn a_field_set_from_typed_text_changes_the_lap_and_bad_text_keeps_it() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let before = hydrogen(&mut s);
    for bad in ["", "abc", "1e999", "NaN", "12 kg", "--3"] {
        let e = s
            .set_field_text("vehicle.vehicle_mass_kg", bad)
            .unwrap_err()
            .to_string();
        assert!(e.contains("Vehicle mass: not a number"), "{e}");
        assert_eq!(
            s.field_refusal("vehicle.vehicle_mass_kg", bad).as_deref(),
            Some("Vehicle mass: not a number; type a number in kg. The lap uses the last valid value, 100 kg.")
        );
        assert_eq!(hydrogen(&mut s), before, "{bad:?} changed the lap");
    }
    // Out of range: refused by the design's own check, with the value as typed.
    let e = s
        .set_field_text("powertrain.dcdc_efficiency", "120")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("efficiency must be more than 0 and at most 100 %"),
        "{e}"
    );
    // Which value the lap goes on using, too.
    assert_eq!(
        s.field_refusal("vehicle.vehicle_mass_kg", "-5").as_deref(),
        Some("Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 100 kg.")
    );
    assert_eq!(s.field_refusal("vehicle.vehicle_mass_kg", "125"), None);
    assert_eq!(hydrogen(&mut s), before);
    s.set_field_text("vehicle.vehicle_mass_kg", " 130 ")
        .unwrap();
    let heavier = hydrogen(&mut s);
    assert_ne!(heavier, before);
    // A decimal comma is read as a point.
    s.set_field_text("vehicle.vehicle_mass_kg", "130,0")
        .unwrap();
    assert_eq!(hydrogen(&mut s), heavier);
    let e = s
        .set_field_text("no.such.key", "1")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no such editable field"), "{e}");
}

#[test]
fn a_bad_design_or_track_file_keeps_the_studio_and_an_old_schema_says_so() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let before = hydrogen(&mut s);
    assert!(s.set_design_json("{ not json").is_err());
    let bad = DEFAULT_DESIGN_JSON.replace("\"vehicle_mass_kg\": 100.0", "\"vehicle_mass_kg\": -1");
    assert!(s.set_design_json(&bad).is_err());
    assert!(s.set_track_text("x.csv", "lat,lon\n1,2\n").is_err());
    assert_eq!(s.track_source(), &TrackSource::default_track());
    assert_eq!(hydrogen(&mut s), before);

    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["schema"] = 1.into();
    v.as_object_mut().unwrap().remove("provenance");
    let m = s.set_design_json(&v.to_string()).unwrap().cloned().unwrap();
    assert_eq!(m.from, 1);
    assert!(s.migration().is_some());

    let summary = s
        .set_track_text("silesia_ring_2025.csv", &silesia())
        .unwrap();
    assert!(
        (summary.length_m - 1319.6).abs() < 0.1,
        "{}",
        summary.length_m
    );
    assert_eq!(s.track_source().name, "silesia_ring_2025.csv");
    // The strategy was fitted to the new track.
    assert!(s.simulator().check_strategy(&s.design().strategy).is_ok());
    assert!(s.use_builtin_track("no-such-track").is_err());
    assert_eq!(s.track_source().name, "silesia_ring_2025.csv");
}

#[test]
fn dragging_an_end_resizes_a_section_its_middle_moves_it_and_empty_lap_adds_one() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    // Section 2 runs 560–895 m; section 3 starts at 1485 m.
    let h = s.grab(895.0, 5.0).unwrap();
    assert_eq!((h.index, h.part), (1, Part::End));
    assert!(s.drag_to(2000.0), "the end follows up to the next section");
    assert!(!s.drag_to(f64::NAN));
    s.end_drag();
    assert!(s.drag().is_none());
    match s.design().strategy.sections[1] {
        Section::Motor {
            start_m, length_m, ..
        } => assert_eq!((start_m, length_m), (560.0, 925.0)),
        _ => panic!("section 2 is a motoring section"),
    }
    // Its middle, dragged back, moves it whole and stops at section 1's end.
    assert_eq!(s.grab(900.0, 5.0).unwrap().part, Part::Body);
    s.drag_to(300.0);
    s.end_drag();
    assert_eq!(s.design().strategy.sections[1].start_m(), 250.0);
    // Empty lap (a new section is drawn there), then dragging draws it.
    let n = s.design().strategy.sections.len();
    assert!(s.grab(2100.0, 5.0).is_none());
    s.begin_new_section(1190.0, 20.0);
    assert!(s.drag_to(1290.0));
    s.end_drag();
    assert_eq!(s.design().strategy.sections.len(), n + 1);
    // Nothing overlaps.
    let v = s.section_views();
    assert!(v.windows(2).all(|w| w[0].end_m <= w[1].start_m), "{v:?}");
    assert_eq!(v.last().unwrap().kind, "brake");
    assert!(v[0].label.starts_with("1: 25"), "{}", v[0].label);
    // Without a drag, moving does nothing.
    assert!(!s.drag_to(500.0));
}

#[test]
fn the_nearest_point_and_the_plan_projection_map_back_to_the_lap() {
    let s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let t = s.track();
    for i in [0, 1, 250, 1000, t.steps() - 1] {
        assert_eq!(nearest_position_m(t, t.east_m[i], t.north_m[i]), t.x_m(i));
    }
    let (w, h) = (520.0, 380.0);
    for x in [0.0, 100.0, 895.0, 1500.0, 2100.0] {
        let (px, py) = s.map_pixel_at(x, w, h);
        assert!(
            (0.0..=w).contains(&px) && (0.0..=h).contains(&py),
            "{px},{py}"
        );
        let back = s.map_position_at(px, py, w, h);
        assert!(
            (back - x).abs() <= 2.0 * t.step_m,
            "{x} → ({px}, {py}) → {back}"
        );
    }
    let px = s.map_pixels(w, h);
    assert_eq!(px.len(), 2 * t.east_m.len());
    // At twice the size, a pixel spans half the metres (the tolerance of a grab).
    let (a, b) = (
        s.map_metres_per_px(8.0, w, h),
        s.map_metres_per_px(8.0, 2.0 * w, 2.0 * h),
    );
    // (The fixed margin makes it a little more than half.)
    assert!((a / b - 2.0).abs() < 0.1, "{a} {b}");
    // A degenerate size does not make the projection infinite.
    assert!(s.plan_view(0.0, f64::NAN).scale.is_finite());
}

#[test]
fn colour_bands_span_the_column_and_a_flat_column_sits_in_the_middle() {
    assert_eq!(colour_bands(&[1.0, 1.0, 1.0], 32), vec![16, 16, 16]);
    assert_eq!(
        colour_bands(&[0.0, 0.5, 1.0, f64::NAN], 4),
        vec![0, 2, 3, 2]
    );
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    assert!(s
        .map_bands("speed_kmh", 32)
        .unwrap()
        .iter()
        .all(|&b| b == 16));
    s.simulate();
    let b = s.map_bands("speed_kmh", 32).unwrap();
    assert_eq!(b.len(), s.track().steps() + 1);
    assert!(b.contains(&0) && b.contains(&31));
    assert!(s.map_bands("nope", 32).is_err());
    // On an imported track whatever the lap reaches, every node has a band.
    s.set_track_text("silesia_ring_2025.csv", &silesia())
        .unwrap();
    s.simulate();
    assert_eq!(
        s.map_bands("speed_kmh", 32).unwrap().len(),
        s.track().east_m.len()
    );
}

#[test]
fn an_optimiser_result_sets_the_strategy_and_only_the_gear_or_motor_it_changed() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let base = s.design().clone();
    let motor = base.motor_spec().unwrap().id;
    let (ratio, _) = base.transmission.ratio_and_efficiency().unwrap();
    let strategy = mileage_studio::Strategy {
        sections: vec![
            Section::motor(0.0, 300.0, 20.0),
            Section::motor(600.0, 300.0, 30.0),
            Section::motor(1500.0, 300.0, 15.0),
            Section::Brake { start_m: 2190.0 },
        ],
    };
    let same = OptimiserResult {
        strategy: strategy.clone(),
        gear_ratio: ratio,
        motor: motor.clone(),
    };
    let d = apply_result(&base, &same).unwrap();
    assert_eq!(d.strategy, strategy);
    assert_eq!(
        d.transmission, base.transmission,
        "teeth kept when the gear is unchanged"
    );
    assert_eq!(d.motor, base.motor);

    let geared = OptimiserResult {
        gear_ratio: ratio * 1.1,
        ..same.clone()
    };
    s.apply_result(&geared).unwrap();
    let r = s.design().transmission.ratio_and_efficiency().unwrap().0;
    assert!((r - ratio * 1.1).abs() < 1e-9, "{r}");
    assert_eq!(s.design().strategy, strategy);

    let before = s.design().clone();
    let unknown = OptimiserResult {
        motor: "no-such-motor".into(),
        ..same
    };
    let e = s.apply_result(&unknown).unwrap_err().to_string();
    assert!(e.contains("no-such-motor"), "{e}");
    assert_eq!(s.design(), &before);
}

#[test]
fn the_bound_report_words_the_gap() {
    let s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let r = studio::bound_report(s.design(), s.track(), None, None).unwrap();
    assert!(r.gap.is_none());
    assert!(
        r.text
            .starts_with("The DP estimates the least any strategy on this track can use at about ")
            && r.text.contains(" g of hydrogen per lap (")
            && r.text.contains("km/m³"),
        "{}",
        r.text
    );
    // The proven floor beside the estimate, below it, in words.
    assert!(r.floor.energy_j > 0.0 && r.floor.energy_j < r.hydrogen_j);
    assert!(
        r.text.contains("No valid lap can use less than ") && r.text.contains("a proven floor"),
        "{}",
        r.text
    );
    let worse =
        studio::bound_report(s.design(), s.track(), None, Some(r.hydrogen_j * 1.05)).unwrap();
    let g = worse.gap.as_ref().unwrap();
    assert!((g.gap_pct - 5.0).abs() < 1e-9, "{}", g.gap_pct);
    assert!(
        worse
            .text
            .contains("best uses 5.00 % more energy than the DP's estimate of the least any strategy could use"),
        "{}",
        worse.text
    );
}

#[test]
fn the_lap_views_need_a_lap_and_then_carry_units() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    assert!(s.sankey_links().is_err());
    assert!(s.result_rows().is_err());
    assert!(s.readout(0).is_err());
    assert!(s.trace_column("speed_kmh").is_err());
    let lap = s.simulate().clone();
    let links = s.sankey_links().unwrap();
    let from_hydrogen: f64 = links
        .iter()
        .filter(|l| l.0 == "hydrogen")
        .map(|l| l.2)
        .sum();
    assert!((from_hydrogen - lap.energy_j.hydrogen).abs() < 1e-6 * lap.energy_j.hydrogen);
    let rows = s.result_rows().unwrap();
    assert_eq!(rows[0].key, "score");
    assert!(rows[0].big && rows[0].text.ends_with("km/m³"));
    let text = s.readout(500).unwrap();
    assert!(
        text.starts_with("500 m, ") && text.contains("km/h"),
        "{text}"
    );
    assert!(s.violations().is_empty());
    // The pointer's pixel maps through the traces' layout: the left edge is the start.
    let n = s.trace_column("position_m").unwrap().len();
    assert_eq!(s.trace_index_at_pixel("position_m", 0.0, 520.0).unwrap(), 0);
    assert_eq!(
        s.trace_index_at_pixel("time_s", 520.0, 520.0).unwrap(),
        n - 1
    );
    assert!(s.trace_index_at_pixel("nope", 10.0, 520.0).is_err());
    assert_eq!(
        s.trace_row(n + 10)
            .unwrap()
            .iter()
            .filter(|v| v.is_nan())
            .count(),
        s.trace_row(0).unwrap().len()
    );
    // Too short a lap-time limit: each violation says where it is, if anywhere.
    s.set_field_text("event.lap_time_limit_s", "200").unwrap();
    s.simulate();
    let v = s.violations();
    assert!(
        v.iter()
            .any(|v| v.text.contains("lap time") && v.at_m.is_none()),
        "{v:?}"
    );
}

#[test]
fn the_editor_groups_come_in_the_core_order_with_the_component_pickers() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let titles: Vec<&str> = s.field_groups().iter().map(|g| g.title).collect();
    assert_eq!(
        titles,
        [
            "Mass and geometry",
            "Aerodynamics",
            "Tyres",
            "Transmission",
            "Motor",
            "Fuel cell",
            "Supercapacitor and converters",
            "Environment",
            "Event rules"
        ]
    );
    let motor = || {
        s.field_groups()
            .into_iter()
            .find(|g| g.title == "Motor")
            .unwrap()
    };
    let m = motor();
    let c = m.component.as_ref().unwrap();
    assert_eq!(c.key, "motor");
    assert!(c.catalogue.is_some() && m.fields.is_empty());
    assert!(c.options.len() > 1 && !c.provenance.is_empty());
    let other = c
        .options
        .iter()
        .find(|(id, _)| Some(id) != c.catalogue.as_ref())
        .unwrap()
        .0
        .clone();
    let before = hydrogen(&mut s);
    s.customise_component("motor").unwrap();
    let m = s
        .field_groups()
        .into_iter()
        .find(|g| g.title == "Motor")
        .unwrap();
    assert!(m.component.unwrap().catalogue.is_none());
    assert!(!m.fields.is_empty());
    assert_eq!(
        hydrogen(&mut s),
        before,
        "a customised copy is the same motor"
    );
    s.pick_component("motor", &other).unwrap();
    assert_ne!(hydrogen(&mut s), before);
    let now = s.design().clone();
    assert!(s.pick_component("motor", "no-such-motor").is_err());
    assert!(s.customise_component("wheels").is_err());
    assert_eq!(s.design(), &now);
}

#[test]
fn a_share_link_and_the_saved_state_reopen_the_studio() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    s.set_field_text("vehicle.vehicle_mass_kg", "110").unwrap();
    let frag = s.share_fragment();
    assert!(frag.starts_with("z="), "{frag}");
    let shared = share::decode(&format!("#{frag}")).unwrap().unwrap();
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&shared.design_json).unwrap(),
        serde_json::from_str::<serde_json::Value>(&s.design_json()).unwrap()
    );
    assert_eq!(shared.track, TrackSource::default_track());
    // Every length of input round-trips, and names are carried as they are.
    for text in ["", "a", "ab", "abc", "abcd", "é ü ∆ 🚗"] {
        let track = TrackSource {
            name: "my track/1".into(),
            text: String::new(),
        };
        let back = share::decode(&share::encode(text, &track))
            .unwrap()
            .unwrap();
        assert_eq!((back.design_json.as_str(), back.track), (text, track));
    }
    assert!(share::decode("track=x").is_err());
    assert!(share::decode("design=%%%").is_err());

    let mut opened = Studio::open(&frag, None);
    assert!(opened.notes().is_empty(), "{:?}", opened.notes());
    assert_eq!(hydrogen(&mut opened), hydrogen(&mut s));

    // The saved state, with an imported track, comes back as it was.
    s.set_track_text("silesia_ring_2025.csv", &silesia())
        .unwrap();
    let saved = s.saved_state();
    let parsed: SavedState = serde_json::from_str(&saved).unwrap();
    assert_eq!(parsed.track.name, "silesia_ring_2025.csv");
    let mut back = Studio::open("", Some(&saved));
    assert_eq!(back.track_source(), s.track_source());
    assert_eq!(hydrogen(&mut back), hydrogen(&mut s));

    // A bad link falls back to the saved state; bad saved state to the defaults.
    let back = Studio::open("design=AAAA", Some(&saved));
    assert_eq!(back.track_source(), s.track_source());
    assert!(
        back.notes().iter().any(|n| n.contains("share link")),
        "{:?}",
        back.notes()
    );
    let d = Studio::open("", Some("{ nope"));
    assert_eq!(d.track_source(), &TrackSource::default_track());
    assert!(!d.notes().is_empty());
    let unknown = serde_json::json!({ "design": DEFAULT_DESIGN_JSON, "track": { "name": "gone", "text": "" } });
    let d = Studio::open("", Some(&unknown.to_string()));
    assert_eq!(d.track_source(), &TrackSource::default_track());
    assert!(
        d.notes().iter().any(|n| n.contains("gone")),
        "{:?}",
        d.notes()
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Whatever text arrives at a string entry point, nothing panics and a refused edit
    /// leaves the lap as it was.
    #[test]
    fn string_entry_points_never_panic_and_refusals_keep_the_lap(
        key in prop_oneof![Just("vehicle.vehicle_mass_kg".to_string()), Just("transmission.stages.1.driven_teeth".to_string()), "[a-z_.0-9]{0,24}"],
        text in prop_oneof!["[-+0-9.,eE ]{0,12}", ".{0,16}"],
        file in ".{0,200}",
    ) {
        let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
        let before = hydrogen(&mut s);
        if s.set_field_text(&key, &text).is_err() {
            prop_assert_eq!(hydrogen(&mut s), before);
        }
        let now = hydrogen(&mut s);
        if s.set_design_json(&file).is_err() {
            prop_assert_eq!(hydrogen(&mut s), now);
        }
        let now = hydrogen(&mut s);
        if s.set_track_text(&text, &file).is_err() {
            prop_assert_eq!(hydrogen(&mut s), now);
        }
        let _ = Studio::open(&file, Some(&file));
        let _ = share::decode(&file);
    }
}

// Logged laps in the studio: import, keep through design changes, re-match on a track
// change, refuse a bad file keeping the previous log, overlay and compare, calibrate.

fn real_log() -> String {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/silesia_ring_2025_lap6_telemetry.csv"
    );
    std::fs::read_to_string(p).expect("the real Silesia log is in the repository")
}

fn on_silesia() -> Studio {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    s.use_builtin_track("silesia-ring-2025").unwrap();
    s
}

#[test]
fn a_log_is_matched_overlaid_and_kept_through_design_changes() {
    let mut s = on_silesia();
    assert!(!s.has_log() && s.log_text().is_empty() && s.log_overlay().is_none());
    let r = s
        .set_log_text("silesia_ring_2025_lap6_telemetry.csv", &real_log())
        .unwrap();
    assert_eq!((r.samples, r.matched, r.complete_laps), (614, 614, 1));
    assert!(s.log_text().contains("614 samples"), "{}", s.log_text());
    // No lap yet: no overlay; after one, the logged speed on the lap's positions.
    assert!(s.log_overlay().is_none());
    s.simulate();
    let o = s.log_overlay().unwrap();
    let nodes = s.trace_column("position_m").unwrap().len();
    assert_eq!(o.speed_kmh.len(), nodes);
    assert!(o.covered > nodes - 10, "covered {} of {nodes}", o.covered);
    let d = s.log_difference().unwrap();
    assert_eq!(d.covered, o.covered);
    assert!(d.rms_kmh > 0.0 && d.worst_end_m - d.worst_start_m <= 50.0 + 1e-9);
    assert!(d.worst_start_node <= d.worst_end_node && d.worst_end_node < nodes);
    // The log passes the line at speed, the simulated lap starts from rest: said so, and
    // the stretch where they differ most is looked for after the simulated car caught up.
    let text = s.log_difference_text();
    eprintln!("{text}");
    assert!(d.flying_start, "{d:?}");
    // (It ends at speed too: the simulated lap's final braking is left out the same way.)
    assert!(d.flying_finish, "{d:?}");
    assert!(
        text.contains(&format!(
            "the log passes the line at speed ({:.1} km/h at the start, {:.1} km/h at the end) while the simulated lap starts from rest and stops at the line (a flying lap against a standing one)",
            d.logged_start_kmh.unwrap(),
            d.logged_end_kmh.unwrap()
        )),
        "{text}"
    );
    assert!(
        d.start_up_end_m > 0.0
            && d.worst_start_m >= d.start_up_end_m
            && d.worst_end_m <= d.braking_start_m,
        "{d:?}"
    );
    assert!(
        text.contains("they differ most over") && text.starts_with("logged lap 1 "),
        "{text}"
    );
    // Each note once.
    let log_text = s.log_text();
    for n in ["skipped", "no speed"] {
        assert!(log_text.matches(n).count() <= 1, "{log_text}");
    }
    assert!(!log_text.contains("lap 0"), "{log_text}");
    assert!(s.readout(nodes / 2).unwrap().contains("logged"));
    let svg = s.traces_svg("position_m", 520, 314).unwrap();
    // The legend ("simulated", "logged") and the caption saying what is shaded.
    assert!(svg.matches("simulated").count() >= 2 && svg.matches("logged").count() >= 2);
    // A design change keeps the log (and its match).
    s.set_field("vehicle.vehicle_mass_kg", 120.0).unwrap();
    assert_eq!(s.log_report().unwrap().matched, 614);
    // A bad file says which line and why, and keeps the log loaded before.
    let mut bad = String::from("time_s,lat,lon,speed_kmh\n");
    for k in 0..12 {
        bad.push_str(&format!(
            "{k},50.5292,18.0960,{}\n",
            if k == 4 { "x" } else { "30" }
        ));
    }
    let e = s.set_log_text("bad.csv", &bad).unwrap_err().to_string();
    assert!(
        e.contains("line 6") && e.contains("`x` is not a number"),
        "{e}"
    );
    assert_eq!(
        s.log_report().unwrap().log,
        "silesia_ring_2025_lap6_telemetry.csv"
    );
    // A log from another place is refused too, the previous one kept.
    let synthetic = bad.replace(",x\n", ",30\n").replace("50.5292", "10.0");
    assert!(s.set_log_text("elsewhere.csv", &synthetic).is_err());
    assert_eq!(s.log_report().unwrap().samples, 614);
    // Another track: matched again, and it is not on London; back on Silesia it is.
    s.use_builtin_track(DEFAULT_TRACK).unwrap();
    assert!(s.has_log() && s.log_report().is_none());
    assert!(
        s.log_text().contains("not on this track"),
        "{}",
        s.log_text()
    );
    s.simulate();
    assert!(s.log_overlay().is_none() && s.log_difference_text().is_empty());
    s.use_builtin_track("silesia-ring-2025").unwrap();
    assert_eq!(s.log_report().unwrap().matched, 614);
    s.clear_log();
    assert!(!s.has_log());
    s.simulate();
    assert!(!s
        .traces_svg("position_m", 520, 314)
        .unwrap()
        .contains("logged"));
}

#[test]
fn calibration_in_the_studio_fits_refuses_in_words_and_writes_the_design() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    // No log: refused in words.
    assert!(s
        .calibrate(vec![], false, None)
        .unwrap_err()
        .to_string()
        .contains("no log"));
    assert!(s.use_calibration("2025-05-24").is_err());
    // A synthetic London log with the car coasting where the current is zero, made by the
    // simulator with C_rr 0.0028 and C_D 0.21 (exactly: no noise), at 2 Hz by distance.
    let text = synthetic_log(&s);
    s.set_log_text("synthetic.csv", &text).unwrap();
    let c = s.calibrate(vec![], false, None).unwrap().clone();
    assert!(
        (c.rolling_resistance - 0.0028).abs() / 0.0028 < 0.05,
        "{c:?}"
    );
    assert!((c.cda_m2 - 0.189).abs() / 0.189 < 0.05, "{c:?}");
    assert!(c.segments.iter().all(|g| g.points.len() == g.samples));
    let words = mileage_studio::calibrate::calibration_text(&c);
    assert!(
        words.contains("C_rr") && words.contains("residual rms"),
        "{words}"
    );
    assert!(mileage_studio::plot::coast_fit_svg(&c, 520, 240)
        .unwrap()
        .contains("Coast-down fit"));
    // Bad ranges are refused in words.
    assert!(mileage_studio::calibrate::parse_coast_ranges("250-560, x").is_err());
    assert_eq!(
        mileage_studio::calibrate::parse_coast_ranges(" 250-560; 900-1100 ").unwrap(),
        vec![[250.0, 560.0], [900.0, 1100.0]]
    );
    // Used: the design carries the values with their provenance, the log stays, the fit
    // (made for the old design) is dropped.
    s.use_calibration("2025-05-24").unwrap();
    assert_eq!(s.design().tyres.rolling_resistance, c.rolling_resistance);
    assert_eq!(
        s.design()
            .provenance
            .get("vehicle.drag_coefficient")
            .map(String::as_str),
        Some("calibrated from synthetic.csv on 2025-05-24")
    );
    assert!(s.has_log() && s.calibration().is_none());
}

// Undo and redo: a synthetic log of the studio's own lap on its track (coasting where
// the current is zero, C_rr 0.0028 and C_D 0.21), at 2 Hz by distance.
fn synthetic_log(s: &Studio) -> String {
    let mut truth = s.design().clone();
    truth.tyres.rolling_resistance = 0.0028;
    truth.vehicle.drag_coefficient = 0.21;
    let strategy = mileage_studio::Strategy::from_json(
        r#"[{"kind":"motor","start_m":0,"length_m":250,"current_a":28},
            {"kind":"motor","start_m":560,"length_m":335,"current_a":38},
            {"kind":"motor","start_m":1485,"length_m":345,"current_a":16},
            {"kind":"brake","start_m":2190}]"#,
    )
    .unwrap();
    let lap = mileage_studio::Simulator::new(&truth, s.track())
        .unwrap()
        .simulate(&strategy, true);
    let t = lap.trace.unwrap();
    let (x, time) = (t.column("position_m").unwrap(), t.column("time_s").unwrap());
    let (v, i) = (
        t.column("speed_kmh").unwrap(),
        t.column("motor_current_a").unwrap(),
    );
    let mut text = String::from("time_s,distance_m,speed_kmh,current_a\n");
    let mut k = 0;
    for j in 0..x.len() {
        if time[j] >= 0.5 * k as f64 {
            text.push_str(&format!("{},{},{},{}\n", time[j], x[j], v[j], i[j]));
            k += 1;
        }
    }
    text
}

fn score_bits(s: &mut Studio) -> u64 {
    s.simulate().km_per_m3.to_bits()
}

#[test]
fn undo_and_redo_walk_every_kind_of_edit_back_and_forth_exactly() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    assert!(!s.can_undo() && !s.can_redo());
    assert!(!s.undo() && !s.redo());
    assert_eq!(s.undo_label(), None);
    let mut scores = vec![score_bits(&mut s)];
    let mut designs = vec![s.design().clone()];
    let mut sources = vec![s.track_source().clone()];
    let mut keep = |s: &mut Studio| {
        scores.push(score_bits(s));
        designs.push(s.design().clone());
        sources.push(s.track_source().clone());
    };

    // 1: the mass.
    s.set_field_text("vehicle.vehicle_mass_kg", "120").unwrap();
    assert_eq!(s.undo_label().as_deref(), Some("undo: vehicle mass 120 kg"));
    keep(&mut s);
    // A refused edit records nothing.
    assert!(s.set_field_text("vehicle.vehicle_mass_kg", "abc").is_err());
    assert!(s.set_strategy_json("[not json").is_err());
    assert!(s.use_builtin_track("no-such-track").is_err());
    assert_eq!(s.undo_label().as_deref(), Some("undo: vehicle mass 120 kg"));
    assert!(!s.can_redo());
    // 2: a drag is one entry, pushed when it ends (not per frame).
    s.grab(895.0, 5.0).unwrap();
    assert!(s.drag_to(950.0));
    assert!(s.drag_to(1000.0));
    assert_eq!(
        s.undo_label().as_deref(),
        Some("undo: vehicle mass 120 kg"),
        "recorded before the drag ended"
    );
    s.end_drag();
    assert_eq!(s.undo_label().as_deref(), Some("undo: drag section 2"));
    keep(&mut s);
    // A grab released without a move records nothing.
    s.grab(1000.0, 5.0);
    s.end_drag();
    assert_eq!(s.undo_label().as_deref(), Some("undo: drag section 2"));
    // 3: calibrated values from a log (loading it and fitting are not edits).
    let log = synthetic_log(&s);
    s.set_log_text("synthetic.csv", &log).unwrap();
    s.calibrate(vec![], false, None).unwrap();
    assert_eq!(s.undo_label().as_deref(), Some("undo: drag section 2"));
    s.use_calibration("2025-05-24").unwrap();
    assert_eq!(s.undo_label().as_deref(), Some("undo: use calibration"));
    keep(&mut s);
    // 4: another track (the log stays, matched again).
    s.use_builtin_track("silesia-ring-2025").unwrap();
    assert_eq!(
        s.undo_label().as_deref(),
        Some("undo: track silesia-ring-2025")
    );
    keep(&mut s);
    let n = scores.len();
    assert!(
        scores.windows(2).all(|w| w[0] != w[1]),
        "every edit changes the lap"
    );

    // Back to the start, one edit at a time, bit for bit.
    for k in (0..n - 1).rev() {
        assert!(s.can_undo());
        assert!(s.undo(), "undo to step {k}");
        assert_eq!(
            score_bits(&mut s),
            scores[k],
            "km/m³ after undo to step {k}"
        );
        assert_eq!(s.design(), &designs[k]);
        assert_eq!(s.track_source(), &sources[k]);
        assert!(s.has_log(), "the log survives the undo to step {k}");
        assert!(s.can_redo());
    }
    assert!(!s.can_undo() && !s.undo());
    assert_eq!(s.redo_label().as_deref(), Some("redo: vehicle mass 120 kg"));
    // And forwards again.
    for k in 1..n {
        assert!(s.redo(), "redo to step {k}");
        assert_eq!(
            score_bits(&mut s),
            scores[k],
            "km/m³ after redo to step {k}"
        );
        assert_eq!(s.design(), &designs[k]);
        assert_eq!(s.track_source(), &sources[k]);
        assert!(s.has_log());
    }
    assert!(!s.can_redo() && !s.redo());
    assert_eq!(
        s.undo_label().as_deref(),
        Some("undo: track silesia-ring-2025")
    );

    // A new edit after an undo drops the redo branch.
    assert!(s.undo() && s.undo());
    assert!(s.can_redo());
    let before = (s.undo_label(), s.redo_label());
    // A refused edit leaves the history as it was.
    assert!(s
        .set_field_text("powertrain.dcdc_efficiency", "120")
        .is_err());
    assert_eq!((s.undo_label(), s.redo_label()), before);
    s.set_field_text("vehicle.vehicle_mass_kg", "110").unwrap();
    assert!(!s.can_redo());
    assert_eq!(s.undo_label().as_deref(), Some("undo: vehicle mass 110 kg"));
    assert!(s.undo());
    assert_eq!(score_bits(&mut s), scores[n - 3]);
}

#[test]
fn the_history_is_bounded_and_an_opened_studio_starts_without_one() {
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    for k in 0..(studio::HISTORY_LIMIT + 20) {
        s.set_field("vehicle.vehicle_mass_kg", 100.0 + 0.1 * (k + 1) as f64)
            .unwrap();
    }
    let mut undone = 0;
    while s.undo() {
        undone += 1;
    }
    assert_eq!(undone, studio::HISTORY_LIMIT);
    // Opening (even with a track to load) is not an edit.
    let (o, _) = Studio::restore(
        DEFAULT_DESIGN_JSON,
        &TrackSource {
            name: "silesia-ring-2025".into(),
            text: String::new(),
        },
    );
    assert!(!o.can_undo() && !o.can_redo());
}

#[test]
fn the_map_guide_gives_the_scale_distance_marks_and_direction() {
    use mileage_studio::studio::{band_colour, MOTORING_COLOUR};
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    s.simulate();
    let g = s.map_guide("speed_kmh", 32).unwrap();
    assert_eq!(g.title, "speed, km/h");
    assert_eq!(g.colours.len(), 32);
    assert_eq!(g.colours[0], band_colour(0, 32));
    assert!(
        g.low_text.ends_with(" km/h") && g.high_text.ends_with(" km/h"),
        "{g:?}"
    );
    let length = s.track().length_m;
    assert_eq!(
        g.marks.len(),
        ((length - 50.0) / 100.0).floor() as usize,
        "{length}"
    );
    let step = s.track().step_m;
    for (i, (node, text)) in g.marks.iter().enumerate() {
        let d = 100.0 * (i + 1) as f64;
        assert!((*node as f64 * step - d).abs() <= step, "{d}");
        assert_eq!(text.is_empty(), (i + 1) % 5 != 0, "{d}: {text:?}");
    }
    assert!(g.marks.iter().any(|m| m.1 == "500 m"));
    assert!(!g.arrows.is_empty());
    // Motoring is drawn in a hue the scale (240° … 0°) never takes.
    assert!(MOTORING_COLOUR.starts_with("rgba(190, 0, 190"));
    for c in &g.colours {
        let hue: f64 = c[4..c.find(',').unwrap()].parse().unwrap();
        assert!((0.0..=240.0).contains(&hue), "{c}");
    }
    assert_eq!(s.map_guide("elevation_m", 8).unwrap().title, "elevation, m");
    assert!(s.map_guide("colour", 8).is_err());
}

#[test]
fn a_workbook_picked_in_the_page_imports_and_its_summary_says_what_was_read() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tracks/lap_openlap.xlsx");
    let bytes = std::fs::read(p).unwrap();
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let summary = s
        .set_track_source(TrackSource::from_bytes("lap_openlap.xlsx", &bytes))
        .unwrap();
    assert!(
        (summary.length_m - 765.66).abs() < 0.01,
        "{}",
        summary.length_m
    );
    assert!(s
        .track_source()
        .text
        .starts_with("data:application/vnd.openxmlformats"));
    let text = studio::summary_text(&s.track_summary());
    assert!(
        text.contains("columns:\n  Shape: Type:")
            && text.contains("note: OpenLAP's track workbook"),
        "{text}"
    );
    // A text file through the same door: the summary names the assumed unit.
    let csv = std::fs::read(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tracks/lap_no_units.csv"),
    )
    .unwrap();
    s.set_track_source(TrackSource::from_bytes("lap_no_units.csv", &csv))
        .unwrap();
    let text = studio::summary_text(&s.track_summary());
    assert!(
        text.contains("distance: distance along the lap, km (assumed"),
        "{text}"
    );
}

/// A section asking more than the motor's limit: the page lists the held stretch as a note
/// (not a violation), with its place, and the strategy table says what was delivered.
#[test]
fn current_held_at_the_limit_is_a_note_and_the_section_says_what_it_got() {
    // A low bus voltage lowers the motor's limit below its peak current as it gathers
    // speed, so a section at the peak current is held there.
    let mut d: serde_json::Value = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    d["powertrain"]["bus_voltage_v"] = serde_json::json!(12.0);
    let mut s = Studio::new(&d.to_string()).unwrap();
    let mut strategy = s.design().strategy.clone();
    let peak = 90.0; // the default motor's peak current, A
    if let mileage_studio::strategy::Section::Motor { current_a, .. } = &mut strategy.sections[0] {
        *current_a = peak;
    }
    s.set_strategy(strategy).unwrap();
    s.simulate();
    let v = s.violations();
    let held: Vec<_> = v.iter().filter(|v| v.held).collect();
    assert!(!held.is_empty(), "{v:?}");
    assert!(
        held[0]
            .text
            .contains(" A asked for, held at the motor's limit (as low as "),
        "{}",
        held[0].text
    );
    assert!(held[0].at_m.is_some());
    assert!(v.iter().all(|v| v.held || !v.text.contains("A asked for")));
    let views = s.section_views();
    let d = views[0]
        .delivered
        .as_deref()
        .expect("the first section was held");
    assert!(
        d.starts_with("held at the motor's limit from ") && d.contains(" m (as low as "),
        "{d}"
    );
    // Only motoring sections can be held.
    for (k, sec) in s.design().strategy.sections.iter().enumerate() {
        if !matches!(sec, mileage_studio::strategy::Section::Motor { .. }) {
            assert!(views[k].delivered.is_none(), "section {k}: {:?}", views[k]);
        }
    }
}

/// The whole attempt in the page's words: a row per lap, lap 1 from rest, the later laps
/// from where the one before ended, totals that add up, the score over the attempt.
#[test]
fn the_attempt_view_has_a_row_per_lap_and_totals_in_words() {
    let json = mileage_studio::designs::BUILTIN_DESIGNS
        .iter()
        .find(|(id, _)| *id == "battery_prototype")
        .unwrap()
        .1;
    let mut s = Studio::new(json).unwrap();
    let v = s.attempt_view();
    let laps = s.design().event.laps as usize;
    assert_eq!(v.rows.len(), laps);
    assert!(v.rows[0].speeds.starts_with("0.0 → "), "{:?}", v.rows[0]);
    assert!(!v.rows[1].speeds.starts_with("0.0 → "), "{:?}", v.rows[1]);
    assert!(v
        .rows
        .iter()
        .all(|r| r.energy.ends_with(" Wh") && r.charge.ends_with(" %")));
    assert!(v.valid, "{:?}", v.reasons);
    assert!(
        v.total.starts_with(&format!("{laps} laps in ")),
        "{}",
        v.total
    );
    assert!(v.total.ends_with("km/kWh over the attempt"), "{}", v.total);
    assert!(
        v.strategies.contains("first-lap strategy"),
        "{}",
        v.strategies
    );
    // The rows' times add up to the total.
    let sum: f64 = v
        .rows
        .iter()
        .map(|r| r.time.trim_end_matches(" s").parse::<f64>().unwrap())
        .sum();
    let total: f64 = v
        .total
        .split(" laps in ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (sum - total).abs() < 0.1 * laps as f64,
        "{sum} against {total}"
    );
    // A hydrogen car's attempt in grams of hydrogen, every lap from rest.
    let mut h = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let v = h.attempt_view();
    assert!(v
        .rows
        .iter()
        .all(|r| r.energy.ends_with(" g") && r.charge.is_empty()));
    assert!(
        v.rows.iter().all(|r| r.speeds.starts_with("0.0 → ")),
        "{:?}",
        v.rows
    );
    assert!(v.total.ends_with("km/m³ over the attempt"), "{}", v.total);
}

/// A log of a circuit with no track file: "Make a track from this log" loads a track made from it (about its 657 m) and matches the log
/// onto it within 3 m; Undo takes the track back.
#[test]
fn a_track_is_made_from_a_log_of_a_circuit_without_a_track_file() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/tracks/synthetic_lap_log.csv"),
    )
    .unwrap();
    let mut s = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let before = s.track().length_m;
    // Imported on the default lap first (which has no map to match it by), as a user would.
    let _ = s.set_log_text("synthetic_lap_log.csv", &text);
    let words = s
        .make_track_from_log("synthetic_lap_log.csv", &text, &Default::default())
        .unwrap();
    assert!(words.contains("median"), "{words}");
    let len = s.track().length_m;
    assert!((len - 657.1).abs() < 0.01 * 657.1, "{len} m");
    assert!(s.has_log());
    let m = s.matched_log().unwrap().unwrap();
    assert!(
        m.report.median_offset_m.is_some_and(|o| o < 3.0),
        "{:?}",
        m.report.median_offset_m
    );
    // The strategy followed the new track: a lap is simulated on it.
    let r = s.simulate();
    assert!(r.lap_length_m > 600.0 && r.lap_length_m < 700.0);
    // A log without positions cannot make a track; nothing changes.
    let no_gps = "time (s),speed (km/h)\n0,10\n1,12\n2,14\n";
    assert!(s
        .make_track_from_log("no_gps.csv", no_gps, &Default::default())
        .is_err());
    assert!((s.track().length_m - len).abs() < 1e-9);
    // Undo takes the made track back.
    assert!(s.undo());
    assert!(
        (s.track().length_m - before).abs() < 1e-9,
        "{}",
        s.track().length_m
    );
}

/// The driver plan the page shows: the design's plan, its style linked from the page's
/// `plan.css` (the page refuses inline styles), a sheet per kind of lap; a strategy that
/// cannot run gives its reason in words instead.
#[test]
fn the_driver_plan_the_page_shows_links_its_style_and_has_a_sheet_per_lap_kind() {
    let json = mileage_studio::designs::BUILTIN_DESIGNS
        .iter()
        .find(|(id, _)| *id == "battery_prototype")
        .unwrap()
        .1;
    let s = Studio::new(json).unwrap();
    let html = s.driver_plan_html(false).unwrap();
    assert!(html.contains("<link rel=\"stylesheet\" href=\"plan.css\">"));
    assert!(!html.contains("<style"));
    assert!(html.contains("lap 1 (from rest on the grid)"));
    assert!(html.contains("(flying)"));
    assert_eq!(html.matches("<section class=\"lap\">").count(), 2);
    let h = Studio::new(DEFAULT_DESIGN_JSON).unwrap();
    let html = h.driver_plan_html(false).unwrap();
    assert_eq!(html.matches("<section class=\"lap\">").count(), 1);
    assert!(html.contains("every lap (from rest)"));
}

/// A planned attempt used in the page: its three strategies go into the design as one edit
/// that Undo takes back; a plan that cannot be read is refused in words and changes nothing.
#[test]
fn a_planned_attempt_is_used_as_one_edit_and_undone() {
    let json = mileage_studio::designs::BUILTIN_DESIGNS
        .iter()
        .find(|(id, _)| *id == "battery_prototype")
        .unwrap()
        .1;
    let mut s = Studio::new(json).unwrap();
    let before = s.design().clone();
    let mut last = before.strategy.clone();
    if let Some(mileage_studio::Section::Motor { current_a, .. }) = last.sections.first_mut() {
        *current_a += 1.0;
    }
    let plan = mileage_studio::studio::attempt::AttemptStrategies {
        first_lap_strategy: before.first_lap_strategy.clone().unwrap(),
        strategy: before.strategy.clone(),
        last_lap_strategy: Some(last.clone()),
        lap_time_margin_s: None,
    };
    s.apply_attempt_plan(&serde_json::to_string(&plan).unwrap())
        .unwrap();
    assert_eq!(s.design().last_lap_strategy.as_ref(), Some(&last));
    assert!(s.attempt_view().strategies.contains("last-lap strategy"));
    assert!(s.undo());
    assert_eq!(s.design().last_lap_strategy, None);
    let e = s.apply_attempt_plan("{}").unwrap_err().to_string();
    assert!(e.contains("plan the attempt again"), "{e}");
    assert_eq!(s.design().last_lap_strategy, None);
}
