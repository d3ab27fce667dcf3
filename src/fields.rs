//! The design editor's view of a design: every numeric field, grouped as an engineer
//! thinks of the car, labelled, in the units people think in (km/h, rpm, %, mH…), with
//! its provenance; and the one way the page changes a field ([`set_field`]), which
//! converts back to the file's SI value and validates the whole design.
//!
//! Field keys are dotted paths into the design file (`vehicle.vehicle_mass_kg`,
//! `transmission.stages.1.driven_teeth`, `fuel_cell.custom.curve.3.efficiency`), the same
//! keys the design's `provenance` map uses.

use crate::design::{Component, Design};
use crate::error::{DesignError, Error};
use crate::labels::{
    capitalised, editor_key, label_of_key, range_in_words, shown, unit_suffix, GROUPS,
};
use serde::Serialize;
use serde_json::Value;

/// One editable number.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldView {
    /// Dotted path into the design file.
    pub key: String,
    /// The group it is shown in.
    pub group: &'static str,
    /// Human label (the file's name without its unit suffix).
    pub label: String,
    /// The unit shown (the user unit), empty for a plain number.
    pub unit: &'static str,
    /// The value in the user unit.
    pub value: f64,
    /// User units per file (SI) unit.
    pub factor: f64,
    /// The file's unit.
    pub file_unit: &'static str,
    /// Whole numbers only (teeth, laps, pole pairs…).
    pub integer: bool,
    /// Where the value comes from, when known (datasheet, seed, estimated, edited…).
    pub provenance: Option<String>,
}

fn get<'a>(v: &'a Value, key: &str) -> Option<&'a Value> {
    key.split('.').try_fold(v, |v, k| match v {
        Value::Object(m) => m.get(k),
        Value::Array(a) => k.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => None,
    })
}

fn get_mut<'a>(v: &'a mut Value, key: &str) -> Option<&'a mut Value> {
    key.split('.').try_fold(v, |v, k| match v {
        Value::Object(m) => m.get_mut(k),
        Value::Array(a) => k.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
        _ => None,
    })
}

/// Numeric leaves under `v` as (key, value, integer), in file order.
fn leaves(v: &Value, key: &str, out: &mut Vec<(String, f64, bool)>) {
    match v {
        Value::Number(n) => out.push((key.to_string(), n.as_f64().unwrap_or(f64::NAN), n.is_u64())),
        Value::Object(m) => {
            for (k, x) in m {
                leaves(x, &format!("{key}.{k}"), out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                leaves(x, &format!("{key}.{i}"), out);
            }
        }
        _ => {}
    }
}

/// Every editable numeric field of a design, grouped and in user units.
pub fn field_views(design: &Design) -> Vec<FieldView> {
    let v = serde_json::to_value(design).unwrap_or(Value::Null);
    let motor_sources = match &design.motor {
        Component::Custom(m) => Some(&m.field_sources),
        Component::Catalogue(_) => None,
    };
    let battery =
        design.powertrain.configuration == crate::powertrain::Configuration::BatteryElectric;
    let mut out = Vec::new();
    for &(group, prefix, keys) in GROUPS {
        // A battery car shows its pack and controller, a hydrogen car its fuel cell and
        // supercapacitor; the other's fields stay in the file, unused.
        let hydrogen_only = matches!(group, "Fuel cell" | "Supercapacitor and converters");
        let battery_only = matches!(group, "Battery pack" | "Battery cell" | "Motor controller");
        if (battery && hydrogen_only) || (!battery && battery_only) {
            continue;
        }
        let Some(root) = get(&v, prefix) else {
            continue;
        };
        let mut found = Vec::new();
        if keys.is_empty() {
            leaves(root, prefix, &mut found);
        } else {
            for k in keys {
                if let Some(x) = root.get(*k) {
                    leaves(x, &format!("{prefix}.{k}"), &mut found);
                }
            }
        }
        for (key, si, integer) in found {
            if !battery && key == "powertrain.controller_efficiency" {
                continue;
            }
            let Some((label, file_unit, unit, factor)) = label_of_key(&key) else {
                continue;
            };
            let provenance = design.provenance.get(&key).cloned().or_else(|| {
                key.strip_prefix("motor.custom.")
                    .and_then(|f| motor_sources.and_then(|s| s.get(f)))
                    .and_then(|s| serde_json::to_value(s).ok())
                    .and_then(|s| s.as_str().map(String::from))
            });
            out.push(FieldView {
                key,
                group,
                label,
                unit,
                value: shown(si * factor),
                factor,
                file_unit,
                integer,
                provenance,
            });
        }
    }
    out
}

/// The plain words for text in a number field that is not a number:
/// `Vehicle mass: not a number; type a number of kg`.
pub fn not_a_number_message(view: &FieldView) -> String {
    if view.unit.is_empty() {
        format!("{}: not a number; type a number", capitalised(&view.label))
    } else {
        format!(
            "{}: not a number; type a number in {}",
            capitalised(&view.label),
            view.unit
        )
    }
}

/// Plain words for a design refused after `view` was set to `user_value`: which field,
/// and what would be valid in the units the field shows
/// (`Vehicle mass must be more than 0 and at most 2000 kg`).
fn refusal_message(design: &Design, view: &FieldView, user_value: f64, e: &Error) -> String {
    let typed = format!("{}{}", shown(user_value), unit_suffix(view.unit));
    if let Error::Design(DesignError::OutOfRange { field, valid, .. }) = e {
        let key = editor_key(field);
        if key == view.key {
            return match range_in_words(valid, view.factor, view.unit) {
                Some(words) => format!("{} must be {words}", capitalised(&view.label)),
                None => format!("{} must be {valid}", capitalised(&view.label)),
            };
        }
        if let Some(other) = field_views(design).into_iter().find(|f| f.key == key) {
            let words =
                range_in_words(valid, other.factor, other.unit).unwrap_or_else(|| valid.clone());
            return format!(
                "{} {typed} is refused: with it, {} would have to be {words}",
                capitalised(&view.label),
                other.label
            );
        }
    }
    let why = match e {
        Error::Design(d) => d.to_string(),
        other => other.to_string(),
    };
    // Name the other fields a check mentions by their labels, not their file keys.
    let mut why = why;
    for f in field_views(design) {
        why = why.replace(&format!("`{}`", f.key), &f.label);
    }
    format!("{} {typed} is refused: {why}", capitalised(&view.label))
}

/// Set one field from a value in its user unit, and validate the design. On success the
/// field's provenance becomes `edited`; on error the design is unchanged and the error
/// ([`DesignError::Field`]) says in plain words, in the units the field shows, what
/// would be valid (`Vehicle mass must be more than 0 and at most 2000 kg`).
pub fn set_field(design: &Design, key: &str, user_value: f64) -> Result<Design, Error> {
    let view = field_views(design)
        .into_iter()
        .find(|f| f.key == key)
        .ok_or_else(|| DesignError::Invalid {
            field: key.into(),
            message: "no such editable field in this design".into(),
        })?;
    let bad = |message: String| DesignError::Field {
        field: key.into(),
        message,
    };
    if !user_value.is_finite() {
        return Err(bad(not_a_number_message(&view)).into());
    }
    let si = user_value / view.factor;
    let number = if view.integer {
        if user_value.fract() != 0.0 || user_value < 0.0 {
            return Err(bad(format!(
                "{} must be a whole number (0, 1, 2, …)",
                capitalised(&view.label)
            ))
            .into());
        }
        Value::from(user_value as u64)
    } else {
        serde_json::Number::from_f64(si)
            .map(Value::Number)
            .ok_or_else(|| bad(not_a_number_message(&view)))?
    };
    let mut v = serde_json::to_value(design).map_err(|e| bad(e.to_string()))?;
    *get_mut(&mut v, key).ok_or_else(|| bad("no such field".into()))? = number;
    let mut next =
        Design::from_value(v).map_err(|e| bad(refusal_message(design, &view, user_value, &e)))?;
    next.provenance.insert(key.into(), "edited".into());
    Ok(next)
}
