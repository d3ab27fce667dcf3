//! Fuzz the studio's `setLog(name, text, …)` natively: `Log::from_text_with` (format
//! recognition and every log reader) with the options a leading control byte picks, the
//! match onto the default lap, the log's text, and the saved state: opening the page again
//! from it brings the same log back.
//!
//! Input: an optional control byte (`mileage_studio_fuzz::log_options`), then `NAME\0TEXT`
//! or just `TEXT` (the name is then `fuzz`).
//!
//! Checks: a refused log leaves the studio without one (and its saved state as it was); an
//! accepted one passes `check_log`, and `Studio::open` on the saved state restores it with
//! the same match report.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::log::Log;
use mileage_studio::studio::Studio;
use mileage_studio_fuzz::{check_log, log_options, name_and_text};
use std::sync::OnceLock;

/// A fresh studio on the default design and lap, built once and cloned.
fn fresh() -> Studio {
    static S: OnceLock<Studio> = OnceLock::new();
    S.get_or_init(Studio::default).clone()
}

fuzz_target!(|data: &[u8]| {
    let (opts, data) = log_options(data);
    let Some((name, text)) = name_and_text(data) else {
        return;
    };
    let mut s = fresh();
    let before = s.saved_state();
    match s.set_log_text_with(name, text, &opts) {
        Err(_) => {
            assert!(!s.has_log(), "a refused log was kept");
            assert_eq!(
                s.saved_state(),
                before,
                "a refused log changed the saved state"
            );
        }
        Ok(report) => {
            let report = report.clone();
            let Some(Ok(m)) = s.matched_log() else {
                panic!("an accepted log is not matched");
            };
            assert_eq!(m.report, report);
            let log = Log::from_text_with(name, text, &opts).expect("the studio read it");
            check_log(&log);
            let _ = s.log_text();
            let back = Studio::open("", Some(&s.saved_state()));
            assert_eq!(
                back.log_report(),
                Some(&report),
                "the saved log came back otherwise"
            );
            assert_eq!(back.log_options(), opts);
        }
    }
});
