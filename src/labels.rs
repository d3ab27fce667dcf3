//! The design's fields in words: each dotted key's label, unit and editor group (the
//! units people think in: km/h, rpm, %, mH…), and a check's range (`(0, 2000] kg`) said
//! as words in those units. The editor ([`crate::fields`]) shows fields by these names,
//! and the errors ([`crate::error`]) say what is out of range with them; this module uses
//! neither.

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
    ("_m_s", "m/s", "m/s", 1.0),
    ("_deg", "°", "°", 1.0),
    (
        "_rad_s",
        "rad/s",
        "rpm",
        60.0 / (2.0 * std::f64::consts::PI),
    ),
    ("_kgm2", "kg·m²", "kg·m²", 1.0),
    ("_ah", "A·h", "A·h", 1.0),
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
    ("speed_m_s", "wind speed"),
    ("from_deg", "wind from (degrees clockwise from north)"),
    ("gust_m_s", "wind gusts above the mean"),
    ("supercap_efficiency", "supercapacitor efficiency"),
    ("supercap_max_voltage_v", "supercapacitor maximum voltage"),
    ("supercap_usable_fraction", "supercapacitor usable fraction"),
    ("cg_height_m", "CG height"),
    ("cg_to_rear_axle_m", "CG to rear axle"),
    ("lap_time_limit_s", "lap-time limit"),
    ("lap_time_margin_s", "lap-time margin the optimiser keeps"),
    ("friction_dry", "tyre friction, dry"),
    ("friction_wet", "tyre friction, wet"),
    ("cells_series", "cells in series"),
    ("cells_parallel", "cells in parallel"),
    ("soc_start", "starting state of charge (0 to 1)"),
    ("capacity_ah", "cell capacity"),
    ("internal_resistance_ohm", "cell internal resistance"),
    ("max_current_a", "cell current limit"),
    ("min_voltage_v", "cell cut-off voltage"),
    ("controller_efficiency", "motor controller efficiency"),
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
pub(crate) const GROUPS: &[(&str, &str, &[&str])] = &[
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
    ("Motor controller", "powertrain", &["controller_efficiency"]),
    ("Supercapacitor and converters", "powertrain", &[]),
    (
        "Battery pack",
        "battery",
        &["cells_series", "cells_parallel", "soc_start"],
    ),
    (
        "Battery cell",
        "battery.cell",
        &[
            "capacity_ah",
            "internal_resistance_ohm",
            "max_current_a",
            "min_voltage_v",
        ],
    ),
    ("Environment", "environment", &[]),
    ("Event rules", "event", &[]),
];

/// A converted value as people would type it: 12 significant digits, so 119 930 000 J/kg
/// shows as 119.93 MJ/kg and not 119.92999999999999.
pub(crate) fn shown(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 11 - v.abs().log10().floor() as i32;
    let p = 10f64.powi(digits.clamp(-300, 300));
    (v * p).round() / p
}

/// A dotted key's (label, file unit, user unit, user units per file unit): a list of
/// plain numbers (the stops) named after the list (`stop 2`), a table's cell (stages,
/// curve points) by its row and column (`stage 2: driven teeth`), else the name's.
pub(crate) fn label_of_key(key: &str) -> Option<(String, &'static str, &'static str, f64)> {
    let parts: Vec<&str> = key.split('.').collect();
    let row = |i: &str| i.parse::<usize>().map(|n| n + 1).ok();
    Some(match parts.as_slice() {
        [.., list, i] if row(i).is_some() => {
            let (l, f, u, k) = unit_of(list);
            (
                format!("{} {}", l.trim_end_matches('s'), row(i).unwrap_or(0)),
                f,
                u,
                k,
            )
        }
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
        [] => return None,
    })
}

/// The editor group a design key is shown in (`Mass and geometry`), if any.
fn group_of_key(key: &str) -> Option<&'static str> {
    GROUPS.iter().find_map(|&(title, prefix, keys)| {
        let rest = key.strip_prefix(prefix)?.strip_prefix('.')?;
        let first = rest.split('.').next()?;
        (keys.is_empty() || keys.contains(&first)).then_some(title)
    })
}

/// A value of a design key (as the design file holds it) out of its range `valid` (as
/// the design check writes it: `(0, 2000] kg`), in words and the units the editor shows:
/// `Vehicle mass -5 kg is out of range: it must be more than 0 and at most 2000 kg
/// (Mass and geometry)`. Keys that are not the design's (GA settings, …) are named by
/// their last part.
pub fn out_of_range_words(key: &str, value: f64, valid: &str) -> String {
    let key = editor_key(key);
    let (label, _, unit, factor) =
        label_of_key(&key).unwrap_or_else(|| (key.replace('_', " "), "", "", 1.0));
    let words = range_in_words(valid, factor, unit).unwrap_or_else(|| valid.to_string());
    let group = group_of_key(&key).map_or(String::new(), |g| format!(" ({g})"));
    format!(
        "{} {}{} is out of range: it must be {words}{group}",
        capitalised(&label),
        shown(value * factor),
        unit_suffix(unit)
    )
}

/// A design key's label for a sentence (`Lap-time limit`), or the key's last part in words.
pub fn key_label(key: &str) -> String {
    let key = editor_key(key);
    match label_of_key(&key) {
        Some((l, ..)) if group_of_key(&key).is_some() => capitalised(&l),
        _ => capitalised(&key.rsplit('.').next().unwrap_or(&key).replace('_', " ")),
    }
}

/// The field's label with a capital first letter, as a sentence starts.
pub(crate) fn capitalised(label: &str) -> String {
    let mut c = label.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// ` kg`, or nothing for a plain number.
pub(crate) fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// A design check's range (`(0, 2000] kg`, `[0.3, 5] m`, `(0, 1.6) m (…)`) in words, in the
/// field's user unit: `more than 0 and at most 2000 kg`. `None` for a range written
/// otherwise.
pub(crate) fn range_in_words(valid: &str, factor: f64, unit: &str) -> Option<String> {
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
pub(crate) fn editor_key(field: &str) -> String {
    field.replace('[', ".").replace(']', "")
}

/// A section's value out of its range `valid` (`[0, 1319.6) m (the lap is 1319.6 m
/// long)`), in words: `start 1485 m is out of range: it must be at least 0 and less than
/// 1319.6 m (the lap is 1319.6 m long)`.
pub fn section_range_words(field: &str, value: f64, valid: &str) -> String {
    let (label, unit) = match field {
        "start_m" => ("start", "m"),
        "length_m" => ("length", "m"),
        "current_a" => ("current", "A"),
        "current_end_a" => ("end current", "A"),
        other => (other, ""),
    };
    let words = range_in_words(valid, 1.0, unit).unwrap_or_else(|| valid.into());
    // The remark after the range (`(the lap is … long)`), if any.
    let close = valid.find([')', ']']).map_or(valid.len(), |i| i + 1);
    let remark = valid[close..]
        .find('(')
        .map_or(String::new(), |i| format!(" {}", &valid[close + i..]));
    let v = if value.is_finite() && !unit.is_empty() {
        format!("{} {unit}", (value * 1e3).round() / 1e3)
    } else if value.is_finite() {
        format!("{}", (value * 1e3).round() / 1e3)
    } else {
        "not a number".into()
    };
    format!("{label} {v} is out of range: it must be {words}{remark}")
}
