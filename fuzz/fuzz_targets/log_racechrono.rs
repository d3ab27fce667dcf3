//! Fuzz RaceChrono's CSV export reader (`log::racechrono::read_with`: the preamble in any
//! order with blank lines, the names row found by what it names, the units and sources
//! rows, a channel logged from several sources), with the options a leading control byte
//! picks (`mileage_studio_fuzz::log_options`). A file either errors or gives a log that
//! passes `check_log`, and its match onto the default lap passes `check_match`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::log::racechrono;
use mileage_studio_fuzz::{check_log, check_match, log_options, text};

fuzz_target!(|data: &[u8]| {
    let (opts, data) = log_options(data);
    let Some(text) = text(data) else { return };
    if let Ok(log) = racechrono::read_with("fuzz", text, &opts) {
        check_log(&log);
        check_match(&log);
    }
});
