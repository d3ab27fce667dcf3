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

/// Suffix → (file unit, user unit, user units per file unit), longest first.
const UNITS: &[(&str, &str, &str, f64)] = &[
    ("_j_per_kg", "J/kg", "MJ/kg", 1.0e-6),
    ("_m3_per_l", "m³/L", "m³/L", 1.0),
    ("_n_per_rad", "N/rad", "N/rad", 1.0),
    ("_nm_per_a", "N·m/A", "N·m/A", 1.0),
    ("_efficiency", "", "%", 100.0),
    ("_fraction", "", "%", 100.0),
    ("_kg_m3", "kg/m³", "kg/m³", 1.0),
    ("_m_s2", "m/s²", "m/s²", 1.0),
    (
        "_rad_s",
        "rad/s",
        "rpm",
        60.0 / (2.0 * std::f64::consts::PI),
    ),
    ("_kgm2", "kg·m²", "kg·m²", 1.0),
    ("_kmh", "km/h", "km/h", 1.0),
    ("_mps", "m/s", "km/h", 3.6),
    ("_rpm", "rpm", "rpm", 1.0),
    ("_ohm", "Ω", "mΩ", 1.0e3),
    ("_m2", "m²", "m²", 1.0),
    ("_nm", "N·m", "N·m", 1.0),
    ("_kg", "kg", "kg", 1.0),
    ("_pa", "Pa", "kPa", 1.0e-3),
    ("_h", "H", "mH", 1.0e3),
    ("_m", "m", "m", 1.0),
    ("_v", "V", "V", 1.0),
    ("_a", "A", "A", 1.0),
    ("_s", "s", "s", 1.0),
    ("_w", "W", "W", 1.0),
    ("_j", "J", "J", 1.0),
    ("_c", "°C", "°C", 1.0),
];

/// Labels people use, for the file names that read badly once their unit is cut off.
const LABELS: &[(&str, &str)] = &[
    ("dcdc_efficiency", "DC-DC efficiency"),
    ("supercap_efficiency", "supercapacitor efficiency"),
    ("supercap_max_voltage_v", "supercapacitor maximum voltage"),
    ("supercap_usable_fraction", "supercapacitor usable fraction"),
    ("cg_height_m", "CG height"),
    ("cg_to_rear_axle_m", "CG to rear axle"),
    ("lap_time_limit_s", "lap-time limit"),
    ("lap_time_margin_s", "lap-time margin the optimiser keeps"),
    ("friction_dry", "tyre friction, dry"),
    ("friction_wet", "tyre friction, wet"),
];

/// (label, file unit, user unit, factor) for a field name.
fn unit_of(name: &str) -> (String, &'static str, &'static str, f64) {
    let (label, file, user, factor) = unit_of_name(name);
    match LABELS.iter().find(|(n, _)| *n == name) {
        Some((_, l)) => ((*l).to_string(), file, user, factor),
        None => (label, file, user, factor),
    }
}

/// (label, file unit, user unit, factor) from the name's unit suffix.
fn unit_of_name(name: &str) -> (String, &'static str, &'static str, f64) {
    if name == "efficiency" {
        return ("efficiency".into(), "", "%", 100.0);
    }
    for &(suffix, file, user, factor) in UNITS {
        if let Some(stem) = name.strip_suffix(suffix) {
            if !stem.is_empty() {
                // A percentage keeps its noun (“dcdc efficiency”, “usable fraction”).
                let label = if user == "%" { name } else { stem };
                return (label.replace('_', " "), file, user, factor);
            }
        }
    }
    (name.replace('_', " "), "", "", 1.0)
}

/// The groups, in order: (title, path prefix, keys of the prefix's object it takes; empty
/// for all).
const GROUPS: &[(&str, &str, &[&str])] = &[
    (
        "Mass and geometry",
        "vehicle",
        &[
            "vehicle_mass_kg",
            "driver_mass_kg",
            "wheelbase_m",
            "front_track_m",
            "rear_track_m",
            "cg_height_m",
            "cg_to_rear_axle_m",
            "wheel_inertia_kgm2",
            "driven_wheels",
        ],
    ),
    (
        "Aerodynamics",
        "vehicle",
        &["drag_coefficient", "frontal_area_m2"],
    ),
    ("Tyres", "tyres", &[]),
    ("Transmission", "transmission", &[]),
    ("Motor", "motor.custom", &[]),
    ("Fuel cell", "fuel_cell.custom", &[]),
    ("Supercapacitor and converters", "powertrain", &[]),
    ("Environment", "environment", &[]),
    ("Event rules", "event", &[]),
];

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

/// A converted value as people would type it: 12 significant digits, so 119 930 000 J/kg
/// shows as 119.93 MJ/kg and not 119.92999999999999.
fn shown(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 11 - v.abs().log10().floor() as i32;
    let p = 10f64.powi(digits.clamp(-300, 300));
    (v * p).round() / p
}

/// Every editable numeric field of a design, grouped and in user units.
pub fn field_views(design: &Design) -> Vec<FieldView> {
    let v = serde_json::to_value(design).unwrap_or(Value::Null);
    let motor_sources = match &design.motor {
        Component::Custom(m) => Some(&m.field_sources),
        Component::Catalogue(_) => None,
    };
    let mut out = Vec::new();
    for &(group, prefix, keys) in GROUPS {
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
            let parts: Vec<&str> = key.split('.').collect();
            let row = |i: &str| i.parse::<usize>().map(|n| n + 1).ok();
            let (label, file_unit, unit, factor) = match parts.as_slice() {
                // A list of plain numbers (the stops): named after the list.
                [.., list, i] if row(i).is_some() => {
                    let (l, f, u, k) = unit_of(list);
                    (
                        format!("{} {}", l.trim_end_matches('s'), row(i).unwrap_or(0)),
                        f,
                        u,
                        k,
                    )
                }
                // A table (stages, curve points): the row, then the column.
                [.., list, i, name] if row(i).is_some() => {
                    let (l, f, u, k) = unit_of(name);
                    (
                        format!(
                            "{} {}: {l}",
                            list.trim_end_matches('s'),
                            row(i).unwrap_or(0)
                        ),
                        f,
                        u,
                        k,
                    )
                }
                [.., name] => unit_of(name),
                [] => continue,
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

/// The field's label with a capital first letter, as a sentence starts.
fn capitalised(label: &str) -> String {
    let mut c = label.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// ` kg`, or nothing for a plain number.
fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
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

/// A design check's range (`(0, 2000] kg`, `[0.3, 5] m`, `(0, 1.6) m (…)`) in words, in the
/// field's user unit: `more than 0 and at most 2000 kg`. `None` for a range written
/// otherwise.
fn range_in_words(valid: &str, factor: f64, unit: &str) -> Option<String> {
    let t = valid.trim();
    let lo_open = match t.chars().next()? {
        '(' => true,
        '[' => false,
        _ => return None,
    };
    let close = t.find([')', ']'])?;
    let hi_open = t[close..].starts_with(')');
    let (lo, hi) = t[1..close].split_once(',')?;
    let lo: f64 = lo.trim().parse().ok()?;
    let hi: f64 = hi.trim().parse().ok()?;
    let (lo, hi) = (shown(lo * factor), shown(hi * factor));
    Some(format!(
        "{} {lo} and {} {hi}{}",
        if lo_open { "more than" } else { "at least" },
        if hi_open { "less than" } else { "at most" },
        unit_suffix(unit)
    ))
}

/// A dotted key as the design check writes it (`event.stops_m[0]`) in the editor's form
/// (`event.stops_m.0`).
fn editor_key(field: &str) -> String {
    field.replace('[', ".").replace(']', "")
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
