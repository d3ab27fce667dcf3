//! Fuzz OpenLAP's segment-table reader (`track::openlap::read`), then resample it with
//! `Track::from_raw` and the default options. A file either errors or gives a lap that passes
//! `mileage_studio_fuzz::check_track` (finite positive length, finite samples, …).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::track::openlap;
use mileage_studio_fuzz::{check_raw, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    if let Ok(raw) = openlap::read("fuzz", text) {
        check_raw(raw);
    }
});
