//! Fuzz the header-named CSV log reader (`log::csv::read_with`: header recognition, the
//! speed unit that must be given, `#` markers inside the data, TrackAddict's `GPS_Update`,
//! wheel ticks and the distance worked out for a log without position), with the options a
//! leading control byte picks (`mileage_studio_fuzz::log_options`). A file either errors or
//! gives a log that passes `check_log`, and its match onto the default lap passes
//! `check_match`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::log::csv;
use mileage_studio_fuzz::{check_log, check_match, log_options, text};

fuzz_target!(|data: &[u8]| {
    let (opts, data) = log_options(data);
    let Some(text) = text(data) else { return };
    if let Ok(log) = csv::read_with("fuzz", text, &opts) {
        check_log(&log);
        check_match(&log);
    }
});
