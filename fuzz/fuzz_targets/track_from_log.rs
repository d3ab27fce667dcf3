//! Fuzz a track made from a log: the log's text read by `Log::from_text`, its positions
//! and text given to `track::from_log::track_from_log` with the default options. Any text
//! either errors or gives a track that passes `mileage_studio_fuzz::check_track`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::log::Log;
use mileage_studio::track::from_log::{track_from_log, FromLogOptions};
use mileage_studio_fuzz::{check_track, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    let Ok(log) = Log::from_text("fuzz", text) else { return };
    let points = log.lap_points();
    if let Ok(made) = track_from_log("fuzz", &points, Some(text), &FromLogOptions::default()) {
        check_track(&made.track);
    }
});
