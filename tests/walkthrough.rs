#![cfg(not(target_arch = "wasm32"))]
//! What a walk-through of the page as a new user found, natively (issue 22, §5): every
//! message a person reads in words and units, a section added past the lap refused in
//! words, a refused field saying which value the lap uses, the optimiser's feasible share
//! of what, the share link's Undo and the long link's alternatives, the lap's texts with no
//! negative zero, and the charts with no lap saying so.

use mileage_studio::design::{Design, DEFAULT_DESIGN_JSON};
use mileage_studio::studio::{Studio, TrackSource, LONG_LINK_CHARS};
use mileage_studio::track::DEFAULT_TRACK;

fn repo_track(name: &str) -> String {
    let p = format!("{}/tracks/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(p).expect("a track of the repository")
}

/// A message a person reads: words and units, no code notation (a file key, a snake_case
/// name, an interval in brackets, a backtick, a lap counted from 0).
fn assert_in_words(m: &str) {
    assert!(!m.contains('`'), "a backtick in: {m}");
    for code in [
        "(0, ",
        "[0, ",
        "lap 0",
        "_m ",
        "_a ",
        "_s ",
        "valid range is",
    ] {
        assert!(!m.contains(code), "{code:?} in: {m}");
    }
    // (A file's or a repository's name is the user's, not code: `my_lap.csv`, `a/b_c`.)
    let snake = m.split(|c: char| !(c.is_ascii_alphanumeric() || "_./".contains(c)));
    for w in snake {
        let w = w.trim_matches('.');
        if w.contains('/') || [".csv", ".gpx", ".json"].iter().any(|x| w.ends_with(x)) {
            continue;
        }
        assert!(
            !(w.contains('_') && w.chars().any(|c| c.is_ascii_lowercase())),
            "code notation {w:?} in: {m}"
        );
    }
}

#[test]
fn every_message_a_person_reads_is_in_words_and_units() {
    let mut s = Studio::default();
    let mut said = Vec::new();
    // A refused field, a design file out of range, a strategy out of range.
    said.push(
        s.set_field_text("vehicle.vehicle_mass_kg", "-5")
            .unwrap_err()
            .user_message(),
    );
    said.push(
        s.set_field_text("event.lap_time_limit_s", "0")
            .unwrap_err()
            .user_message(),
    );
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["vehicle"]["frontal_area_m2"] = (-1.0).into();
    said.push(Design::from_json(&v.to_string()).unwrap_err().to_string());
    v = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["event"]["lap_time_margin_s"] = 400.0.into();
    said.push(Design::from_json(&v.to_string()).unwrap_err().to_string());
    v = serde_json::from_str(DEFAULT_DESIGN_JSON).unwrap();
    v["motor"] = serde_json::json!({"catalogue": "no-such-motor"});
    said.push(Design::from_json(&v.to_string()).unwrap_err().to_string());
    for bad in [
        r#"[{"kind":"motor","start_m":0,"length_m":100,"current_a":500},{"kind":"brake","start_m":2190}]"#,
        r#"[{"kind":"motor","start_m":0,"length_m":100,"current_a":20,"current_end_a":-2},{"kind":"brake","start_m":2190}]"#,
        r#"[{"kind":"motor","start_m":5000,"length_m":100,"current_a":20}]"#,
    ] {
        said.push(s.set_strategy_json(bad).unwrap_err().user_message());
    }
    // The note after switching to Silesia, and the rules there.
    s.use_builtin_track("silesia-ring-2025").unwrap();
    said.push(s.strategy_note().expect("the London strategy does not fit"));
    said.push(s.rules_text());
    // The bound of a design that cannot make the limit.
    let mut d = Design::default_design();
    d.event.lap_time_limit_s = 100.0;
    let t = mileage_studio::Track::builtin(DEFAULT_TRACK).unwrap();
    let mut sim = mileage_studio::Simulator::new(&d, &t).unwrap();
    said.push(
        mileage_studio::optimize::bound::solve(&mut sim, &Default::default())
            .unwrap_err()
            .to_string(),
    );
    // A section added past the lap.
    said.push(
        s.add_section(5000.0, 100.0, 25.0)
            .unwrap_err()
            .user_message(),
    );
    for m in &said {
        eprintln!("{m}");
        assert_in_words(m);
    }
    assert!(said[0].starts_with("Vehicle mass must be more than 0 and at most 2000 kg"));
    assert!(said[2].contains("Frontal area -1 m² is out of range: it must be more than 0 and at most 10 m² (Aerodynamics)"), "{}", said[2]);
    assert!(
        said[4].contains("no motor “no-such-motor” in the catalogue"),
        "{}",
        said[4]
    );
    assert!(said[5].contains("section 1: current 500 A is out of range: it must be more than 0 and at most 90 A (the motor's peak current)"), "{}", said[5]);
}

#[test]
fn a_section_past_the_lap_is_refused_saying_which_value_and_what_is_valid() {
    let mut s = Studio::default();
    let before = s.design().strategy.clone();
    let e = s
        .add_section(5000.0, 100.0, 25.0)
        .unwrap_err()
        .user_message();
    assert_eq!(
        e,
        "strategy: new section: a start of 5000 m is past the end of this 2204.7 m lap: give a start from 0 to 2199.7 m"
    );
    assert_eq!(s.design().strategy, before, "nothing added");
    let e = s.add_section(100.0, 2.0, 25.0).unwrap_err().user_message();
    assert!(
        e.contains("a length of 2 m is too short: a section is at least 5 m long"),
        "{e}"
    );
    let e = s
        .add_section(100.0, 50.0, 500.0)
        .unwrap_err()
        .user_message();
    assert!(
        e.contains("a current of 500 A is more than this motor can take"),
        "{e}"
    );
    // Inside the braking section to the line: no room, said so.
    let e = s
        .add_section(2195.0, 50.0, 25.0)
        .unwrap_err()
        .user_message();
    assert!(e.contains("there is no room for it from 2195 m"), "{e}");
    // One that fits is added.
    assert!(s.add_section(1300.0, 60.0, 25.0).unwrap());
}

#[test]
fn a_refused_field_says_which_value_the_lap_goes_on_using() {
    let mut s = Studio::default();
    let e = s
        .set_field_text("vehicle.vehicle_mass_kg", "-5")
        .unwrap_err()
        .user_message();
    assert_eq!(
        e,
        "Vehicle mass must be more than 0 and at most 2000 kg. The lap uses the last valid value, 100 kg."
    );
    s.set_field_text("vehicle.drag_coefficient", "0.2").unwrap();
    assert_eq!(
        s.field_refusal("vehicle.drag_coefficient", "-1").as_deref(),
        Some("Drag coefficient must be more than 0 and at most 2. The lap uses the last valid value, 0.2.")
    );
}

#[test]
fn the_optimisers_feasible_share_says_of_what() {
    use mileage_studio::optimize::{GaSettings, Optimizer};
    use mileage_studio::studio::progress_text_of;
    let d = Design::default_design();
    let t = mileage_studio::Track::builtin(DEFAULT_TRACK).unwrap();
    let mut o = Optimizer::new(
        &d,
        &t,
        GaSettings {
            population: 20,
            generations: 3,
            ..Default::default()
        },
    )
    .unwrap();
    let p = o.step(1);
    let text = progress_text_of(&p, Some(20), 5.0);
    eprintln!("{text}");
    let n = (p.feasible_share * 20.0).round();
    assert!(
        text.starts_with("generation 1 of 3: ")
            && text.ends_with(&format!(
                "; {n} of this generation's 20 strategies ({:.0} %) finish within the rules, keeping the 5.0 s lap-time margin",
                p.feasible_share * 100.0
            )),
        "{text}"
    );
    assert_in_words(&text);
}

#[test]
fn the_work_a_link_replaced_comes_back_with_undo_and_it_says_so() {
    let mut before = Studio::default();
    before
        .set_field_text("vehicle.vehicle_mass_kg", "123")
        .unwrap();
    let mut linked = Studio::default();
    linked
        .set_field_text("vehicle.vehicle_mass_kg", "110")
        .unwrap();
    let opened = Studio::open(&linked.share_fragment(), Some(&before.saved_state()));
    let m = &opened.link_note().unwrap().message;
    assert!(
        m.contains(
            "It replaces the work this browser had: Undo (top right, or Ctrl+Z) brings that back."
        ),
        "{m}"
    );
    // Nothing saved before: nothing replaced, and it does not say so.
    let fresh = Studio::open(&linked.share_fragment(), None);
    let m = &fresh.link_note().unwrap().message;
    assert!(!m.contains("replaces") && !m.contains("Undo"), "{m}");
}

#[test]
fn a_long_link_offers_the_design_alone_or_the_files() {
    let mut s = Studio::default();
    s.set_track_text(
        "silesia_ring_2025.csv",
        &repo_track("silesia_ring_2025.csv"),
    )
    .unwrap();
    let link = s.share_fragment().len() + 40;
    assert!(link > LONG_LINK_CHARS, "{link}");
    let note = s.share_copy_note(link, true);
    assert!(
        note.contains("Links over 8,000 characters are cut by many mail and chat apps: copy a link to the design alone (the track by name), or download the design and track files to send instead."),
        "{note}"
    );
    assert!(!Studio::default()
        .share_copy_note(2_200, true)
        .contains("Links over"));
    // The design alone: the file is Silesia's own, so the link names the built-in track.
    let alone = s.share_fragment_design_only();
    assert!(alone.len() < 3_000, "{}", alone.len());
    let mut opened = Studio::open(&alone, None);
    assert_eq!(opened.track_source().name, "silesia-ring-2025");
    assert_eq!(
        opened.simulate().energy_j.hydrogen.to_bits(),
        s.simulate().energy_j.hydrogen.to_bits()
    );
    assert!(s
        .share_design_only_note(alone.len(), true)
        .contains("the design on the built-in track silesia-ring-2025"));
    // A file of its own: the link carries the design, and says to import the file.
    let mut own = Studio::default();
    let text = format!("# a copy\n{}", repo_track("synthetic_london_2016.csv"));
    own.set_track_text("my_lap.csv", &text).unwrap();
    assert!(own
        .share_design_only_note(100, true)
        .contains("whoever opens it must import the track file my_lap.csv too"));
    let opened = Studio::open(&own.share_fragment_design_only(), None);
    assert_eq!(opened.track_source(), &TrackSource::default_track());
    let m = &opened.link_note().unwrap().message;
    assert!(
        m.contains("The link carries the design alone: import the track file my_lap.csv"),
        "{m}"
    );
}

#[test]
fn no_figure_reads_as_a_negative_zero() {
    use mileage_studio::studio::fixed;
    assert_eq!(fixed(-0.3, 0), "0");
    assert_eq!(fixed(-0.04, 1), "0.0");
    assert_eq!(fixed(-0.6, 0), "-1");
    assert_eq!(fixed(2.5, 1), "2.5");
    // Every node's read-out of a lap of each configuration.
    for hybrid in [true, false] {
        let mut d = Design::default_design();
        if !hybrid {
            d.powertrain.configuration = mileage_studio::powertrain::Configuration::FuelCellActive;
        }
        let mut s = Studio::new(&d.to_json()).unwrap();
        s.simulate();
        let nodes = s.trace_column("position_m").unwrap().len();
        for i in 0..nodes {
            let t = s.readout(i).unwrap();
            let negative_zero = t.split([' ', ',']).any(|w| {
                w.starts_with("-0")
                    && w.trim_start_matches("-0")
                        .chars()
                        .all(|c| c == '.' || c == '0')
            });
            assert!(!negative_zero, "node {i}: {t}");
        }
        for r in s.result_rows().unwrap() {
            assert!(
                !r.text.contains("-0 ") && !r.text.contains("-0.0 "),
                "{}",
                r.text
            );
        }
    }
}

#[test]
fn a_study_png_is_drawn_large_and_no_energy_reads_as_minus_zero() {
    use mileage_studio::plot::{self, STUDY_PNG_CSS_PX, STUDY_PNG_SCALE};
    // The PNG is the study's SVG at this size, rasterised: 1600 × 900 px, not the
    // column-wide canvas's 459 × 258.
    let (w, h) = STUDY_PNG_CSS_PX;
    assert_eq!((w * STUDY_PNG_SCALE, h * STUDY_PNG_SCALE), (1600, 900));
    // An energy that rounds to nothing reads 0 J, never "-0 J" (a store the lap leaves
    // as it found it).
    let links = vec![
        (
            "hydrogen".to_string(),
            "fuel-cell output".to_string(),
            900.0,
        ),
        (
            "fuel-cell output".to_string(),
            "motor input".to_string(),
            700.0,
        ),
        (
            "fuel-cell output".to_string(),
            "fuel-cell loss".to_string(),
            200.0,
        ),
        (
            "motor input".to_string(),
            "supercapacitor".to_string(),
            -0.3,
        ),
    ];
    let svg = plot::sankey_svg("energy", &links, 640, 420).unwrap();
    assert!(!svg.contains("-0 J") && !svg.contains("-0.0"), "{svg}");
    for hybrid in [true, false] {
        let mut d = Design::default_design();
        if !hybrid {
            d.powertrain.configuration = mileage_studio::powertrain::Configuration::FuelCellActive;
        }
        let mut s = Studio::new(&d.to_json()).unwrap();
        s.simulate();
        let links = s.sankey_links().unwrap();
        let svg = plot::sankey_svg("energy", &links, 640, 420).unwrap();
        assert!(!svg.contains(">-0 J") && !svg.contains(" -0 J"), "{svg}");
    }
}
