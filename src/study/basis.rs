//! What a study's figures count: hydrogen (g per lap, km/m³) for a fuel-cell car, the
//! joulemeter's energy (Wh per lap, km/kWh) for a battery-electric car
//! (docs/model.md#studies-of-a-battery-electric-car).
//!
//! Every study computes its columns under the hydrogen names (`hydrogen_g`, `km_per_m3`, …)
//! from `energy_per_lap` and `score`, which give the scored figures of either
//! powertrain. A battery-electric study's table is renamed on its way out: its columns
//! ([`battery_column`]), its chart's labels and its findings' words ([`battery_words`]),
//! so that no battery table says hydrogen, grams or km/m³.

use crate::sim::LapResult;

/// The hydrogen names of the studies' columns and the battery car's names for the same
/// figures.
const COLUMNS: [(&str, &str); 8] = [
    ("hydrogen_g", "energy_wh"),
    ("km_per_m3", "km_per_kwh"),
    ("bound_km_per_m3", "bound_km_per_kwh"),
    ("floor_km_per_m3", "floor_km_per_kwh"),
    ("hydrogen_change_pct", "energy_change_pct"),
    ("share_of_hydrogen_pct", "share_of_battery_pct"),
    ("calm_plan_hydrogen_g", "calm_plan_energy_wh"),
    ("calm_plan_km_per_m3", "calm_plan_km_per_kwh"),
];

/// The energy a lap's score counts, per lap: hydrogen in g (fuel cell), or the
/// joulemeter's energy in Wh (battery-electric).
pub(crate) fn energy_per_lap(l: &LapResult) -> f64 {
    if is_battery(l) {
        l.scored_energy_j / 3600.0
    } else {
        l.hydrogen_kg * 1e3
    }
}

/// A lap's score in its car's unit: km/m³ (hydrogen) or km/kWh (battery-electric).
pub(crate) fn score(l: &LapResult) -> f64 {
    if is_battery(l) {
        l.score
    } else {
        l.km_per_m3
    }
}

/// Whether a lap is scored at a battery car's joulemeter.
fn is_battery(l: &LapResult) -> bool {
    l.scored_by == "joulemeter"
}

/// A score from the energy per lap a bound gives (J) on a lap of `length_m`: km/kWh.
pub(crate) fn km_per_kwh(length_m: f64, energy_j: f64) -> f64 {
    (length_m / 1000.0) / (energy_j / 3.6e6)
}

/// A column's name for a battery car: the hydrogen names (also as `…_min` and `…_max`)
/// renamed, every other name kept.
pub fn battery_column(name: &str) -> String {
    for (h, b) in COLUMNS {
        if name == h {
            return b.to_string();
        }
        for suffix in ["_min", "_max"] {
            if name.strip_suffix(suffix) == Some(h) {
                return format!("{b}{suffix}");
            }
        }
    }
    name.to_string()
}

/// Whether a table's columns are a battery-electric study's (renamed by
/// [`battery_column`]).
pub fn is_battery_table(columns: &[String]) -> bool {
    columns.iter().any(|c| {
        COLUMNS
            .iter()
            .any(|(_, b)| c == b || c.starts_with(&format!("{b}_")))
    })
}

/// A column a chart asks for by its hydrogen name, as a battery table names it.
pub fn battery_alias(name: &str) -> Option<String> {
    let b = battery_column(name);
    (b != name).then_some(b)
}

/// The phrases of the studies' findings and charts that say hydrogen, in the order they
/// are replaced (longer phrases first, so that a shorter one does not split them).
const WORDS: [(&str, &str); 16] = [
    ("g of hydrogen per lap", "Wh at the joulemeter per lap"),
    ("hydrogen, g/lap", "energy at the joulemeter, Wh/lap"),
    ("hydrogen change, %", "energy change, %"),
    ("change in hydrogen", "change in energy at the joulemeter"),
    (
        "changes hydrogen by",
        "changes the energy at the joulemeter by",
    ),
    (
        "hydrogen goes from",
        "the energy at the joulemeter goes from",
    ),
    ("more hydrogen than", "more energy at the joulemeter than"),
    ("least hydrogen", "least energy at the joulemeter"),
    ("their hydrogen", "their energy at the joulemeter"),
    ("hydrogen per lap", "energy at the joulemeter per lap"),
    ("the hydrogen's energy", "the battery's energy"),
    ("from hydrogen to the road", "from the battery to the road"),
    ("km/m³", "km/kWh"),
    ("floor_km_per_m3", "floor_km_per_kwh"),
    ("bound_km_per_m3", "bound_km_per_kwh"),
    ("hydrogen", "energy"),
];

/// A finding or a chart's label written for hydrogen, in a battery car's words and
/// units: the hydrogen phrases replaced (`WORDS`) and the unit `g` (a word of its own
/// after a number or a range) made `Wh`.
pub fn battery_words(text: &str) -> String {
    let mut s = text.to_string();
    for (h, b) in WORDS {
        s = s.replace(h, b);
    }
    grams_to_wh(&s)
}

/// `0.63 g`, `0.63–0.64 g` and `0.63 g per lap` become `… Wh`: a `g` standing alone
/// (a space or the start before it, no letter or digit after it) whose previous word ends
/// in a digit.
fn grams_to_wh(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len() + 8);
    for (i, &c) in chars.iter().enumerate() {
        let alone = c == 'g'
            && i >= 2
            && chars[i - 1] == ' '
            && chars[i - 2].is_ascii_digit()
            && chars.get(i + 1).is_none_or(|n| !n.is_alphanumeric());
        if alone {
            out.push_str("Wh");
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_renamed_with_their_range_suffixes() {
        assert_eq!(battery_column("hydrogen_g"), "energy_wh");
        assert_eq!(battery_column("km_per_m3_max"), "km_per_kwh_max");
        assert_eq!(battery_column("gear_ratio"), "gear_ratio");
        assert!(is_battery_table(&[
            "gear_ratio".into(),
            "km_per_kwh".into()
        ]));
        assert!(!is_battery_table(&[
            "gear_ratio".into(),
            "km_per_m3".into()
        ]));
    }

    #[test]
    fn grams_become_watt_hours_only_as_a_unit() {
        let s = battery_words(
            "least hydrogen with 7 sections: 0.63 g per lap (301.9 km/m³); gear 12:1 at 0.6–0.7 g, good",
        );
        assert_eq!(
            s,
            "least energy at the joulemeter with 7 sections: 0.63 Wh per lap (301.9 km/kWh); gear 12:1 at 0.6–0.7 Wh, good"
        );
    }
}
