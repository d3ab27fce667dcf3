//! Fuzz the studio's `setDesign(json)` natively: `Design::from_json_migrating` on any
//! text, then what the studio's `rebuild` does on the default lap (`Simulator::new`,
//! `Simulator::check_strategy`, `Strategy::starter` for a strategy that does not fit).
//!
//! Checks: a loaded design validates and saves/loads equal (`check_design`), and a
//! design that loads can always be simulated (`Simulator::new` accepts what
//! `Design::validate` accepts), so the page never takes a design it cannot run.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::design::Design;
use mileage_studio_fuzz::{check_design, default_track, studio_rebuild, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    let Ok((d, _migration)) = Design::from_json_migrating(text) else {
        return;
    };
    check_design(&d);
    assert!(
        studio_rebuild(&d, default_track()),
        "a design that loads cannot be simulated"
    );
});
