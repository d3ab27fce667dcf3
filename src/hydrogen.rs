//! Hydrogen and the score (docs/model.md#hydrogen-and-score): chemical energy → mass with the lower heating
//! value, → volume at a reference state (ideal gas), and the competition's km/m³, plus
//! km/kWh and the gasoline-equivalent km/L. Every constant is a setting.

use serde::{Deserialize, Serialize};

/// Specific gas constant of hydrogen, J/(kg·K) (R / M_H2 = 8.314462618 / 0.00201588).
pub const H2_GAS_CONSTANT_J_PER_KG_K: f64 = 4124.49;

/// The constants that turn hydrogen energy into the score.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HydrogenSettings {
    /// Net calorific (lower heating) value, J/kg (the competition's 119.93 MJ/kg).
    pub lower_heating_value_j_per_kg: f64,
    /// Temperature of the reference state for volumes, °C (the seed: 15).
    pub reference_temperature_c: f64,
    /// Pressure of the reference state, Pa (the seed: 1 atm = 101 325).
    pub reference_pressure_pa: f64,
    /// Cubic metres of hydrogen equivalent to one litre of gasoline (the seed's
    /// 370.2 km/m³ ↔ 1208 km/L implies 3.263).
    pub gasoline_equivalent_m3_per_l: f64,
}

impl Default for HydrogenSettings {
    fn default() -> Self {
        Self {
            lower_heating_value_j_per_kg: 119.93e6,
            reference_temperature_c: 15.0,
            reference_pressure_pa: 101_325.0,
            gasoline_equivalent_m3_per_l: 3.263,
        }
    }
}

impl HydrogenSettings {
    /// Density at the reference state (ideal gas), kg/m³ (≈ 0.0853 at 15 °C, 1 atm).
    pub fn density_kg_per_m3(&self) -> f64 {
        self.reference_pressure_pa
            / (H2_GAS_CONSTANT_J_PER_KG_K * (self.reference_temperature_c + 273.15))
    }
    /// Hydrogen mass for a chemical energy, kg.
    pub fn mass_kg(&self, energy_j: f64) -> f64 {
        energy_j / self.lower_heating_value_j_per_kg
    }
    /// Volume at the reference state for a chemical energy, m³.
    pub fn volume_m3(&self, energy_j: f64) -> f64 {
        self.mass_kg(energy_j) / self.density_kg_per_m3()
    }
    /// Energy in one cubic metre at the reference state, J (≈ 10.22 MJ).
    pub fn energy_per_m3_j(&self) -> f64 {
        self.density_kg_per_m3() * self.lower_heating_value_j_per_kg
    }
    /// The scores for `distance_m` driven on `energy_j` of hydrogen.
    pub fn scores(&self, distance_m: f64, energy_j: f64) -> Scores {
        let km = distance_m / 1000.0;
        let v = self.volume_m3(energy_j);
        let km_per_m3 = if v > 0.0 { km / v } else { 0.0 };
        Scores {
            hydrogen_kg: self.mass_kg(energy_j),
            hydrogen_m3: v,
            km_per_m3,
            km_per_kwh: if energy_j > 0.0 {
                km / (energy_j / 3.6e6)
            } else {
                0.0
            },
            gasoline_km_per_l: km_per_m3 * self.gasoline_equivalent_m3_per_l,
        }
    }
}

/// Hydrogen used and the score.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    /// Hydrogen mass, kg.
    pub hydrogen_kg: f64,
    /// Hydrogen volume at the reference state, m³.
    pub hydrogen_m3: f64,
    /// The competition score, km per m³ of hydrogen.
    pub km_per_m3: f64,
    /// km per kWh of hydrogen (LHV).
    pub km_per_kwh: f64,
    /// Gasoline-equivalent km per litre.
    pub gasoline_km_per_l: f64,
}
