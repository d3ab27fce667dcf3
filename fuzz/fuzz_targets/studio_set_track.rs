//! Fuzz the studio's `setTrack(name, text)` natively: `Track::from_text` (format
//! recognition, then the shell, GPX, native or segment-table importer and
//! `Track::from_raw`) with the default options, then what the studio's `rebuild` does
//! for the default design on the new lap (`Simulator::new`, the strategy check and the
//! starter strategy), and the track summary the page shows.
//!
//! Input: `NAME\0TEXT`, or just `TEXT` (the name is then `fuzz`).
//!
//! Checks: a parsed lap passes `check_track` (finite positive length, finite samples, …),
//! keeps the name it was given, and the default design can be simulated on it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::design::Design;
use mileage_studio::track::{Track, TrackOptions};
use mileage_studio_fuzz::{check_track, name_and_text, studio_rebuild};
use std::sync::OnceLock;

/// The default design, loaded once.
fn design() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(Design::default_design)
}

fuzz_target!(|data: &[u8]| {
    let Some((name, text)) = name_and_text(data) else {
        return;
    };
    let Ok(track) = Track::from_text(name, text, &TrackOptions::default()) else {
        return;
    };
    check_track(&track);
    assert_eq!(track.name, name);
    assert!(
        studio_rebuild(design(), &track),
        "the default design cannot be simulated on an imported lap"
    );
});
