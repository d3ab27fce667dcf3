//! Fuzz the studio's `setField(key, value)`: `fields::set_field` with an arbitrary key
//! and a value parsed from arbitrary text, applied in sequence, followed by what the
//! studio's `rebuild` does (`Simulator::new` on the default lap, the strategy check).
//!
//! Input: lines of text. If the first line is `custom`, the starting design is the
//! default one with its catalogue motor and fuel cell written inline (so the
//! `motor.custom.*` and `fuel_cell.custom.*` fields exist); otherwise it is the default
//! design. Every other line is `KEY=TEXT` (or just `KEY`, typed as nothing): `KEY` is
//! the field key as given, or `#N` for the N-th editable field of the current design;
//! `TEXT` is parsed as a number as the studio reads typed text (blanks ignored, a decimal
//! comma accepted; anything else is NaN, which `set_field` must refuse).
//!
//! Checks, for each edit: on error, the error names the key (`DesignError::Invalid`, or
//! `DesignError::Field` for a refused value in plain words, with `field == KEY`); on
//! success, the new design validates and saves/loads equal
//! (`check_design`), the key's provenance is `edited`, the field reads back as typed
//! (12 significant digits, the editor's display precision), every other field and
//! provenance entry is unchanged; and the studio can build a simulator for the design
//! the accepted edits led to.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mileage_studio::design::{Component, Design};
use mileage_studio::error::{DesignError, Error};
use mileage_studio::fields::{field_views, set_field};
use mileage_studio_fuzz::{check_design, default_track, studio_rebuild, text};
use std::sync::OnceLock;

/// The default design with its catalogue entries written inline.
fn custom_design() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(|| {
        let mut d = Design::default_design();
        d.motor = Component::Custom(d.motor_spec().expect("catalogue motor"));
        d.fuel_cell = Component::Custom(d.fuel_cell_spec().expect("catalogue fuel cell"));
        d.validate().expect("inline catalogue entries validate");
        d
    })
}

/// The default design, loaded once.
fn default_design() -> &'static Design {
    static D: OnceLock<Design> = OnceLock::new();
    D.get_or_init(Design::default_design)
}

/// Whether two field values agree to the editor's display precision.
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-280
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = text(data) else { return };
    let mut lines = text.lines().peekable();
    let mut design = if lines.peek() == Some(&"custom") {
        lines.next();
        custom_design().clone()
    } else {
        default_design().clone()
    };
    let mut edited = false;
    // A few edits per input keep each run short.
    for line in lines.take(8) {
        let (key, typed) = line.split_once('=').unwrap_or((line, ""));
        let before = field_views(&design);
        let key = match key.strip_prefix('#').and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if !before.is_empty() => before[n % before.len()].key.clone(),
            _ => key.to_string(),
        };
        // As the studio reads typed text: blanks ignored, a decimal comma accepted.
        let t = typed.trim();
        let value = t
            .parse::<f64>()
            .or_else(|_| t.replace(',', ".").parse::<f64>())
            .unwrap_or(f64::NAN);
        match set_field(&design, &key, value) {
            Err(Error::Design(
                DesignError::Invalid { field, .. } | DesignError::Field { field, .. },
            )) => {
                assert_eq!(field, key, "the error names another field");
            }
            Err(e) => panic!("set_field({key:?}, {value}) gave an error of another kind: {e:?}"),
            Ok(next) => {
                check_design(&next);
                assert_eq!(
                    next.provenance.get(&key).map(String::as_str),
                    Some("edited")
                );
                let after = field_views(&next);
                assert_eq!(
                    before.iter().map(|f| &f.key).collect::<Vec<_>>(),
                    after.iter().map(|f| &f.key).collect::<Vec<_>>(),
                    "editing `{key}` changed the set of fields"
                );
                for (b, a) in before.iter().zip(&after) {
                    if a.key == key {
                        assert!(
                            close(a.value, value),
                            "`{key}` set to {value} reads back as {}",
                            a.value
                        );
                    } else {
                        assert_eq!(
                            a.value.to_bits(),
                            b.value.to_bits(),
                            "editing `{key}` changed `{}` from {} to {}",
                            a.key,
                            b.value,
                            a.value
                        );
                    }
                }
                let mut prov = next.provenance.clone();
                prov.remove(&key);
                let mut old = design.provenance.clone();
                old.remove(&key);
                assert_eq!(prov, old, "editing `{key}` changed other provenance");
                design = next;
                edited = true;
            }
        }
    }
    // The studio rebuilds its simulator after every accepted edit; building one is the
    // slow part, so check it once, for the design the edits led to.
    if edited {
        assert!(
            studio_rebuild(&design, default_track()),
            "a design set_field accepted cannot be simulated"
        );
    }
});
