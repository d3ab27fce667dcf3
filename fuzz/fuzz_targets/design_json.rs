//! Fuzz the design loader: `design::migrate` on any JSON value, and
//! `Design::from_json_migrating` (which `Design::from_json` and the studio's `setDesign`
//! call) on any text.
//!
//! Checks: a migrated document has the current schema and migrating it again does
//! nothing; a document `migrate` accepts as current has the current schema; a loaded
//! design validates and its saved JSON loads back, without migration, to an equal design
//! (`mileage_studio_fuzz::check_design`); `from_json` agrees with `from_json_migrating`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::design::{self, Design, SCHEMA};
use mileage_studio_fuzz::{check_design, text};

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    if let Ok(mut v) = serde_json::from_str::<serde_json::Value>(text) {
        match design::migrate(&mut v) {
            Ok(None) => assert_eq!(v.get("schema").and_then(|s| s.as_u64()), Some(SCHEMA)),
            Ok(Some(m)) => {
                assert_eq!(m.to, SCHEMA);
                assert!(m.from < SCHEMA);
                assert!(!m.notes.is_empty(), "a migration says what it did");
                assert_eq!(v.get("schema").and_then(|s| s.as_u64()), Some(SCHEMA));
                assert_eq!(design::migrate(&mut v), Ok(None), "migrating twice");
            }
            Err(_) => {}
        }
    }
    let loaded = Design::from_json_migrating(text);
    assert_eq!(
        Design::from_json(text).ok(),
        loaded.as_ref().ok().map(|(d, _)| d.clone())
    );
    if let Ok((d, _)) = loaded {
        check_design(&d);
    }
});
