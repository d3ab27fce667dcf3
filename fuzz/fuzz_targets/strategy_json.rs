//! Fuzz the strategy parser `Strategy::from_json` (a JSON list of sections, what the
//! studio's `setStrategy` takes).
//!
//! Checks: a parsed strategy serialises and parses back equal; shape-checking it
//! (`Strategy::validate`) against the default lap, and taking each section's end
//! (`Strategy::end_m`), never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::strategy::Strategy;
use mileage_studio_fuzz::{check_strategy_roundtrip, default_track, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    let Ok(s) = Strategy::from_json(text) else {
        return;
    };
    check_strategy_roundtrip(&s);
    let lap = default_track().length_m;
    let stops = [0.0, 1000.0];
    let _ = s.validate(lap, &stops, 60.0);
    for k in 0..s.sections.len() {
        let _ = s.end_m(k, lap, &stops);
    }
});
