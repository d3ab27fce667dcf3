//! Fuzz the segment table (`track::segments::read`), then resample it with `Track::from_raw` and the
//! default options. A file either errors or gives a lap that passes
//! `mileage_studio_fuzz::check_track` (finite positive length, finite samples, …).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::track::segments;
use mileage_studio_fuzz::{check_raw, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    if let Ok(raw) = segments::read("fuzz", text) {
        assert_eq!(raw.format, "segments");
        check_raw(raw);
    }
});
