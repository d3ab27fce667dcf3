//! Fuzz the header-named table reader (`track::table::read`), then resample it with
//! `Track::from_raw` and the default options. A file either errors or gives a lap that passes
//! `mileage_studio_fuzz::check_track` (finite positive length, finite samples, …).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::track::table;
use mileage_studio_fuzz::{check_raw, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    if let Ok(raw) = table::read("fuzz", text) {
        check_raw(raw);
    }
});
