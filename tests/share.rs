#![cfg(not(target_arch = "wasm32"))]
//! Share links (`mileage_studio::share`): the design and track compressed into the URL
//! fragment round-trip (an imported track included), a cut or garbled link is refused in
//! words and keeps the saved work, old links still open, and how long the links are.

mod common;

use base64::engine::general_purpose::URL_SAFE_NO_PAD;
use base64::Engine as _;
use common::repo_track;
use mileage_studio::share::{self, ShareLinkError};
use mileage_studio::studio::{Studio, TrackSource};
use proptest::prelude::*;

fn hydrogen(s: &mut Studio) -> u64 {
    s.simulate().energy_j.hydrogen.to_bits()
}

/// A studio with an edited mass on the imported Silesia Ring file.
fn on_silesia() -> Studio {
    let mut s = Studio::default();
    s.set_field_text("vehicle.vehicle_mass_kg", "112").unwrap();
    s.set_track_text(
        "silesia_ring_2025.csv",
        &repo_track("silesia_ring_2025.csv"),
    )
    .unwrap();
    s
}

/// The first format's fragment (uncompressed base64url of the design file), as the page
/// wrote it before compression: what the lengths are compared with.
fn first_format(s: &Studio) -> String {
    format!(
        "design={}&track={}",
        URL_SAFE_NO_PAD.encode(s.design_json()),
        s.track_source().name
    )
}

#[test]
fn a_link_round_trips_the_design_and_a_built_in_track() {
    let mut s = Studio::default();
    s.set_field_text("vehicle.vehicle_mass_kg", "110").unwrap();
    let frag = s.share_fragment();
    assert!(frag.starts_with("z="));
    let mut opened = Studio::open(&format!("#{frag}"), None);
    assert!(opened.notes().is_empty(), "{:?}", opened.notes());
    assert_eq!(opened.track_source(), &TrackSource::default_track());
    assert_eq!(hydrogen(&mut opened), hydrogen(&mut s));
    let note = opened.link_note().unwrap();
    assert!(note.loaded);
    assert!(
        note.message
            .contains("the built-in track synthetic-london-2016"),
        "{}",
        note.message
    );
}

#[test]
fn an_imported_track_travels_in_the_link() {
    let mut s = on_silesia();
    let frag = s.share_fragment();
    let mut opened = Studio::open(&frag, None);
    assert!(opened.notes().is_empty(), "{:?}", opened.notes());
    assert_eq!(opened.track_source(), s.track_source());
    assert_eq!(opened.track_source().name, "silesia_ring_2025.csv");
    assert_eq!(hydrogen(&mut opened), hydrogen(&mut s));
    assert!(opened
        .link_note()
        .unwrap()
        .message
        .contains("the imported track silesia_ring_2025.csv"));
    assert!(s
        .share_copy_note(frag.len() + 30, true)
        .contains("its file, compressed, in the link"));
}

#[test]
fn a_cut_or_garbled_link_is_refused_in_words_and_keeps_the_saved_work() {
    let mut saved = Studio::default();
    saved
        .set_field_text("vehicle.vehicle_mass_kg", "123")
        .unwrap();
    let state = saved.saved_state();
    let frag = on_silesia().share_fragment();
    // Cut anywhere: never a panic, always an error, and the saved work is what opens.
    for cut in [
        3,
        10,
        frag.len() / 3,
        frag.len() / 2,
        frag.len() - 40,
        frag.len() - 1,
    ] {
        let short = &frag[..cut];
        assert!(share::decode(short).is_err(), "cut at {cut} read");
        let mut opened = Studio::open(short, Some(&state));
        assert_eq!(opened.design_json(), saved.design_json());
        assert_eq!(hydrogen(&mut opened), hydrogen(&mut saved));
        let note = opened.link_note().unwrap();
        assert!(!note.loaded);
        assert!(
            note.message
                .starts_with("This share link cannot be opened: ")
                && note.message.ends_with("Your current work is kept."),
            "{}",
            note.message
        );
    }
    // Cut at a whole number of base64 quads (else the length already shows it).
    let cut = (frag.len() - 40) / 4 * 4 + 2;
    assert_eq!(share::decode(&frag[..cut]), Err(ShareLinkError::Damaged));
    assert!(share::ShareLinkError::Damaged.to_string().contains("cut"));
    // One character changed in the middle: the check sum catches it.
    let mid = frag.len() / 2;
    let c = if &frag[mid..=mid] == "A" { "B" } else { "A" };
    let changed = format!("{}{c}{}", &frag[..mid], &frag[mid + 1..]);
    assert!(share::decode(&changed).is_err());
    // A character outside the alphabet says which.
    let bad = format!("{}!{}", &frag[..20], &frag[21..]);
    assert_eq!(
        share::decode(&bad).unwrap_err().to_string(),
        "it is not in the link alphabet (character 19 is \"!\"); was it cut or changed when it was copied?"
    );
    assert_eq!(
        Studio::open(&bad, None).link_note().unwrap().message,
        "This share link cannot be opened: it is not in the link alphabet (character 19 is \"!\"); was it cut or changed when it was copied? Your current work is kept."
    );
    // Something after # that is no link at all (an anchor): not the link's business.
    assert_eq!(share::decode("#results"), Ok(None));
    assert!(!share::is_link("#results") && share::is_link("#z=") && share::is_link("z"));
    assert!(Studio::open("#results", Some(&state)).link_note().is_none());
    // A link of the first format cut before its design.
    assert!(matches!(
        share::decode("track=x"),
        Err(ShareLinkError::NoDesign(_))
    ));
    // A link whose design the core refuses: said so, the saved work kept.
    let refused = share::encode(
        r#"{"schema": 2, "vehicle": {"vehicle_mass_kg": -5}}"#,
        &TrackSource::default_track(),
    );
    let opened = Studio::open(&refused, Some(&state));
    assert_eq!(opened.design_json(), saved.design_json());
    assert!(opened
        .link_note()
        .unwrap()
        .message
        .contains("its design is not usable"));
    // No fragment: no note.
    assert!(Studio::open("", Some(&state)).link_note().is_none());
}

#[test]
fn the_work_a_link_replaced_is_one_undo_away() {
    let mut before = Studio::default();
    before
        .set_field_text("vehicle.vehicle_mass_kg", "123")
        .unwrap();
    let mut linked = Studio::default();
    linked
        .set_field_text("vehicle.vehicle_mass_kg", "110")
        .unwrap();
    let mut opened = Studio::open(&linked.share_fragment(), Some(&before.saved_state()));
    assert_eq!(hydrogen(&mut opened), hydrogen(&mut linked));
    assert!(opened
        .link_note()
        .unwrap()
        .message
        .contains("Undo (top right, or Ctrl+Z) brings that back"));
    assert_eq!(
        opened.undo_label().as_deref(),
        Some("undo: open the share link")
    );
    assert!(opened.undo());
    assert_eq!(opened.design_json(), before.design_json());
    // Nothing to bring back: no Undo, and the note does not offer one.
    let fresh = Studio::open(&linked.share_fragment(), None);
    assert!(!fresh.can_undo());
    assert!(!fresh.link_note().unwrap().message.contains("Undo"));
}

#[test]
fn a_link_of_the_first_format_still_opens() {
    let mut s = Studio::default();
    s.set_field_text("vehicle.vehicle_mass_kg", "108").unwrap();
    let mut opened = Studio::open(&first_format(&s), None);
    assert!(opened.link_note().unwrap().loaded);
    assert_eq!(hydrogen(&mut opened), hydrogen(&mut s));
}

#[test]
fn links_are_short_figures() {
    let default = Studio::default();
    let (before, after) = (first_format(&default).len(), default.share_fragment().len());
    let silesia = on_silesia();
    let with_track = silesia.share_fragment().len();
    println!(
        "default design: {before} characters uncompressed, {after} compressed; with the imported Silesia Ring file: {with_track} (its file alone is {} bytes)",
        repo_track("silesia_ring_2025.csv").len()
    );
    assert!(after * 2 < before, "{after} vs {before}");
    assert!(after < 2_500, "{after}");
    assert!(with_track < 60_000, "{with_track}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn any_fragment_reads_or_is_refused_without_a_panic(text in ".{0,300}", z in "[A-Za-z0-9_-]{0,300}") {
        let _ = share::decode(&text);
        let _ = share::decode(&format!("z={z}"));
        let _ = Studio::open(&format!("z={z}"), None);
    }
}
