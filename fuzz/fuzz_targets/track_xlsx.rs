//! Fuzz the workbook reader (`track::xlsx::read`, through `calamine`), then resample it
//! with `Track::from_raw` and the default options. Any bytes either error or give a lap
//! that passes `mileage_studio_fuzz::check_track` (finite positive length, finite samples, …).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::track::xlsx;
use mileage_studio_fuzz::check_raw;

fuzz_target!(|data: &[u8]| {
    if let Ok(raw) = xlsx::read("fuzz", data) {
        check_raw(raw);
    }
});
