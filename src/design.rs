//! The design file: one versioned JSON document (`"schema": 3`) holding the vehicle,
//! tyres, motor (catalogue reference or inline), transmission, powertrain, fuel cell,
//! environment, event rules, a track reference, a strategy and where each value comes
//! from. Loading rejects unknown fields and out-of-range values with a message naming the
//! field, the value and the valid range.
//!
//! ## Schemas and migration
//!
//! - **1**: the first release. Motoring sections at a constant current only.
//! - **2**: motoring sections may ramp (`current_end_a`), and the design records each
//!   value's provenance (`provenance`: field path → source). A schema-1 build refuses a
//!   schema-2 file (unknown fields), hence the new number.
//! - **3**: battery-electric cars (`powertrain.configuration: "battery_electric"`, the
//!   `battery` block, `powertrain.controller_efficiency`; the fuel cell may then be left
//!   out), flying laps and the whole attempt in the event rules (`flying_laps`,
//!   `attempt_time_limit_s`) and the battery class limits (`battery_max_voltage_v`,
//!   `battery_max_energy_wh`). Every new field has a default that keeps a schema-2 design
//!   as it was; and the lap-time margin the optimiser and the bound keep below the limit
//!   (`event.lap_time_margin_s`, [`DEFAULT_LAP_TIME_MARGIN_S`] when a schema-2 file is
//!   migrated). A schema-2 build refuses these (unknown fields).
//!
//! [`migrate`] brings an older file up to [`SCHEMA`] step by step, saying what it did; a
//! file from a newer build is refused with the reason, since its fields may mean what
//! this build cannot know.

use crate::error::{DesignError, Error};
use crate::fuel_cell::{self, FuelCellSpec};
use crate::hydrogen::HydrogenSettings;
use crate::motor::{self, MotorSpec};
use crate::powertrain::battery::BatterySpec;
use crate::powertrain::{Configuration, EnergyManager, PowertrainSpec};
use crate::strategy::Strategy;
use crate::transmission::TransmissionSpec;
use crate::vehicle::{TyreSpec, VehicleSpec};
use serde::{Deserialize, Serialize};

/// The schema version this build writes (it reads this one and every older one).
pub const SCHEMA: u64 = 3;

/// The lap-time margin a design keeps unless it says otherwise, s: what a driver's laps
/// vary by when they follow the strategy by eye (docs/model.md, "Lap-time margin").
pub const DEFAULT_LAP_TIME_MARGIN_S: f64 = 5.0;

/// Oldest schema this build can migrate.
pub const OLDEST_SCHEMA: u64 = 1;

/// What [`migrate`] did to a file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Migration {
    /// The file's schema.
    pub from: u64,
    /// The schema it now has ([`SCHEMA`]).
    pub to: u64,
    /// One line per step.
    pub notes: Vec<String>,
}

/// Bring a design document up to [`SCHEMA`]: `Ok(None)` if it already is, the steps taken
/// if it was older, an error saying why if it is newer, missing its schema, or of a
/// schema this build never had.
pub fn migrate(v: &mut serde_json::Value) -> Result<Option<Migration>, DesignError> {
    let found = match v.get("schema") {
        Some(s) => s.as_u64().ok_or_else(|| DesignError::Invalid {
            field: "schema".into(),
            message: format!(
                "`{s}` is not a whole number: this build reads schemas {OLDEST_SCHEMA}–{SCHEMA}"
            ),
        })?,
        None => {
            return Err(DesignError::Invalid {
                field: "schema".into(),
                message: format!(
                    "missing: a design file starts with `\"schema\": {SCHEMA}` (this build reads schemas {OLDEST_SCHEMA}–{SCHEMA})"
                ),
            })
        }
    };
    if found == SCHEMA {
        return Ok(None);
    }
    if found > SCHEMA {
        return Err(DesignError::Schema {
            found,
            why: format!(
                "this file was written by a newer Mileage Studio; this build reads schemas {OLDEST_SCHEMA}–{SCHEMA} and cannot know what the newer fields mean, so it will not guess. Open it in the newer studio, or update this one"
            ),
        });
    }
    if found < OLDEST_SCHEMA {
        return Err(DesignError::Schema {
            found,
            why: format!(
                "no Mileage Studio wrote this schema; this build reads schemas {OLDEST_SCHEMA}–{SCHEMA}"
            ),
        });
    }
    let mut notes = Vec::new();
    let mut at = found;
    while at < SCHEMA {
        match at {
            1 => {
                // 1 → 2: nothing to convert (a schema-1 strategy is all constant currents,
                // which schema 2 reads as they are); provenance starts unknown.
                let obj = v.as_object_mut().ok_or_else(|| DesignError::Invalid {
                    field: "schema".into(),
                    message: "a design file is a JSON object".into(),
                })?;
                obj.insert("schema".into(), 2.into());
                obj.entry("provenance")
                    .or_insert_with(|| serde_json::Value::Object(Default::default()));
                notes.push(
                    "schema 1 → 2: sections kept at their constant currents; no field provenance was recorded in schema 1".into(),
                );
            }
            2 => {
                // 2 → 3: the optimiser keeps a margin below the lap-time limit; a file
                // from before has none, and gets the default (said so).
                let obj = v.as_object_mut().ok_or_else(|| DesignError::Invalid {
                    field: "schema".into(),
                    message: "a design file is a JSON object".into(),
                })?;
                obj.insert("schema".into(), 3.into());
                if let Some(event) = obj.get_mut("event").and_then(|e| e.as_object_mut()) {
                    event
                        .entry("lap_time_margin_s")
                        .or_insert_with(|| DEFAULT_LAP_TIME_MARGIN_S.into());
                }
                notes.push(format!(
                    "schema 2 → 3: the optimiser now keeps a margin below the lap-time limit, set to {DEFAULT_LAP_TIME_MARGIN_S:.1} s (under Event rules; 0 s aims at the limit itself, as before); laps from rest as before (battery cars, flying laps and the attempt are new and unused here)"
                ));
            }
            _ => unreachable!("every schema below SCHEMA has a step"),
        }
        at += 1;
    }
    Ok(Some(Migration {
        from: found,
        to: SCHEMA,
        notes,
    }))
}

/// A component taken from a catalogue by id, or given inline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Component<T> {
    /// A catalogue id, e.g. `{"catalogue": "bg95x80-class"}`.
    Catalogue(String),
    /// A full entry, e.g. `{"custom": {...}}`.
    Custom(T),
}

/// Road surface, for the traction constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Road {
    /// Dry asphalt or concrete (μ = friction_dry).
    Dry,
    /// Wet (μ = friction_wet).
    Wet,
}

/// Air, gravity, road, wind and the hydrogen constants (the seed: 15 °C, 1 atm, no wind,
/// dry).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Environment {
    /// Air density ρ, kg/m³ (1.225 at 15 °C, 1 atm).
    pub air_density_kg_m3: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// Road surface for the traction constraint.
    pub road: Road,
    /// The wind on the day (calm by default; docs/model.md#wind).
    pub wind: Wind,
    /// Hydrogen constants for the score.
    pub hydrogen: HydrogenSettings,
}

impl Default for Environment {
    fn default() -> Self {
        Self {
            air_density_kg_m3: 1.225,
            gravity_m_s2: crate::STANDARD_GRAVITY_M_S2,
            road: Road::Dry,
            wind: Wind::default(),
            hydrogen: HydrogenSettings::default(),
        }
    }
}

/// The wind as a forecast gives it: a mean speed and the compass direction it blows
/// **from** (docs/model.md#wind). The lap takes the mean's component along the track at
/// every step; the gusts are for the robustness study's draws, not the lap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Wind {
    /// Mean wind speed, m/s (0: calm).
    pub speed_m_s: f64,
    /// Where the wind blows from, degrees clockwise from north (270: a west wind).
    pub from_deg: f64,
    /// Gusts above the mean, m/s: how far the wind of an attempt may stray from the mean
    /// (`mileage robustness` draws within it); the lap itself runs in the mean.
    pub gust_m_s: f64,
}

impl Wind {
    /// No wind at all.
    pub fn is_calm(&self) -> bool {
        self.speed_m_s == 0.0
    }

    /// The wind's component along a heading (degrees clockwise from north, the way the car
    /// is going), m/s: positive for a tail wind, negative for a head wind.
    pub fn along_mps(&self, heading_east: f64, heading_north: f64) -> f64 {
        // The wind blows towards `from + 180°`: its velocity is −speed·(sin from, cos from)
        // in (east, north).
        let f = self.from_deg.to_radians();
        -self.speed_m_s * (heading_east * crate::math::sin(f) + heading_north * crate::math::cos(f))
    }
}

/// The event's rules.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventRules {
    /// Largest lap time, s (the seed: 8 laps in 43 min → 322.5 s).
    pub lap_time_limit_s: f64,
    /// Seconds below the limit the optimiser, the DP bound and the studies aim at
    /// (`Simulator::target_time_s`), so a driver whose laps vary has time in hand; the
    /// lap itself is still judged at the limit. 0 aims at the limit itself; raise it for
    /// a driver new to the strategy or gusty weather (each second costs a little score:
    /// docs/model.md, "Lap-time margin").
    #[serde(default = "default_margin")]
    pub lap_time_margin_s: f64,
    /// Speed limit, km/h.
    pub speed_limit_kmh: f64,
    /// Laps in a run (for hydrogen per run).
    pub laps: u32,
    /// Mandatory stops, m from the lap line (the lap line, 0, is a stop unless the laps are
    /// flying: every lap then starts and ends at rest there).
    #[serde(default = "default_stops")]
    pub stops_m: Vec<f64>,
    /// Flying laps (Prototype class): the lap line is not a stop; only the attempt's first
    /// lap starts from rest on the grid, and each lap after it starts at the speed the one
    /// before ended with (docs/model.md#flying-laps).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub flying_laps: bool,
    /// The whole attempt's time limit, s (e.g. 11 laps in 35 min: 2100 s); none: `laps`
    /// times the lap-time limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attempt_time_limit_s: Option<f64>,
    /// The class's largest battery voltage, V (the full pack's open circuit is checked on
    /// it); none: not checked. To be set for the event from its rules.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_max_voltage_v: Option<f64>,
    /// The class's largest battery energy, Wh (the pack's energy from full to empty);
    /// none: not checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery_max_energy_wh: Option<f64>,
}

impl EventRules {
    /// The attempt's time limit, s: the rules' own, else the laps times the lap-time limit.
    pub fn attempt_limit_s(&self) -> f64 {
        self.attempt_time_limit_s
            .unwrap_or(self.lap_time_limit_s * self.laps as f64)
    }
}

impl EventRules {
    /// The lap time the optimiser and the bound aim at: the limit less the margin, s.
    pub fn target_time_s(&self) -> f64 {
        self.lap_time_limit_s - self.lap_time_margin_s
    }

    /// A completed lap's time against the limit and the margin the optimiser keeps, in
    /// words, as the page and the command line show it: `185.9 s of 190.9 s, 5.0 s
    /// margin kept`; `188.0 s of 190.9 s, 2.9 s to spare: less than the 5.0 s margin the
    /// optimiser keeps`; `195.0 s of 190.9 s: 4.1 s over the limit`. With no margin,
    /// `185.9 s of 190.9 s`.
    pub fn lap_time_text(&self, lap_time_s: f64) -> String {
        let (t, limit, m) = (lap_time_s, self.lap_time_limit_s, self.lap_time_margin_s);
        let head = format!("{t:.1} s of {limit:.1} s");
        // Compared as shown (to 0.1 s), so the words never contradict the figures.
        let tenths = |x: f64| (x * 10.0).round() as i64;
        let spare = limit - t;
        if tenths(t) > tenths(limit) {
            format!("{head}: {:.1} s over the limit", -spare)
        } else if m <= 0.0 {
            head
        } else if tenths(spare) == tenths(m) {
            format!("{head}, {m:.1} s margin kept")
        } else if tenths(spare) > tenths(m) {
            format!("{head}, {spare:.1} s to spare (the {m:.1} s margin kept)")
        } else {
            format!(
                "{head}, {spare:.1} s to spare: less than the {m:.1} s margin the optimiser keeps"
            )
        }
    }
}

fn default_margin() -> f64 {
    DEFAULT_LAP_TIME_MARGIN_S
}

fn default_stops() -> Vec<f64> {
    vec![0.0]
}

/// A whole design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Schema version; must be [`SCHEMA`].
    pub schema: u64,
    /// Design name.
    pub name: String,
    /// Free text: what this design is, where its numbers come from.
    #[serde(default)]
    pub description: String,
    /// Vehicle.
    pub vehicle: VehicleSpec,
    /// Tyres.
    pub tyres: TyreSpec,
    /// Motor.
    pub motor: Component<MotorSpec>,
    /// Transmission.
    pub transmission: TransmissionSpec,
    /// Powertrain configuration and converters.
    pub powertrain: PowertrainSpec,
    /// Fuel cell (a battery-electric design may leave it out; it is then unused).
    #[serde(default = "default_fuel_cell")]
    pub fuel_cell: Component<FuelCellSpec>,
    /// The battery pack: required for a battery-electric design, unused otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub battery: Option<BatterySpec>,
    /// Environment.
    #[serde(default)]
    pub environment: Environment,
    /// Event rules.
    pub event: EventRules,
    /// Track: a built-in track name or a path (relative to the design file).
    pub track: String,
    /// The driving strategy (every lap's, or the repeated laps' of an attempt with its
    /// own first lap).
    pub strategy: Strategy,
    /// An attempt's first lap, from rest on the grid, when it is driven differently from
    /// the laps after it (none: every lap drives `strategy`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_lap_strategy: Option<Strategy>,
    /// An attempt's last lap, when it is driven differently from the laps before it (its
    /// speed over the finish is worth nothing, so it may ease off earlier); none: it drives
    /// `strategy`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub last_lap_strategy: Option<Strategy>,
    /// Where values come from, by field path (`vehicle.vehicle_mass_kg` → `seed Table
    /// 4.1`); fields not listed have no recorded source. The page marks a field it edits
    /// as `edited`.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub provenance: std::collections::BTreeMap<String, String>,
}

fn default_fuel_cell() -> Component<FuelCellSpec> {
    Component::Catalogue(
        crate::fuel_cell::catalogue()
            .first()
            .map(|f| f.id.clone())
            .unwrap_or_default(),
    )
}

/// The seed's car on the default track (`assets/designs/seed_urban_concept.json`).
pub const DEFAULT_DESIGN_JSON: &str = include_str!("../assets/designs/seed_urban_concept.json");

struct Range<'a> {
    field: &'a str,
    value: f64,
}

impl Range<'_> {
    fn within(&self, lo: f64, hi: f64, lo_open: bool, unit: &str) -> Result<(), DesignError> {
        let v = self.value;
        let ok = v.is_finite() && (if lo_open { v > lo } else { v >= lo }) && v <= hi;
        if ok {
            Ok(())
        } else {
            Err(DesignError::OutOfRange {
                field: self.field.into(),
                value: v,
                valid: format!(
                    "{}{lo}, {hi}]{}{unit}",
                    if lo_open { "(" } else { "[" },
                    if unit.is_empty() { "" } else { " " }
                ),
            })
        }
    }
}

fn r(field: &str, value: f64) -> Range<'_> {
    Range { field, value }
}

impl Design {
    /// Parse and validate a design file (migrating an older schema).
    pub fn from_json(text: &str) -> Result<Design, Error> {
        Self::from_json_migrating(text).map(|(d, _)| d)
    }

    /// Parse and validate a design file, and say whether it was migrated from an older
    /// schema.
    pub fn from_json_migrating(text: &str) -> Result<(Design, Option<Migration>), Error> {
        // Read the schema first so an old or new file gets the right message.
        let mut v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| DesignError::Parse(e.to_string()))?;
        let migration = migrate(&mut v)?;
        let d = Self::from_value(v)?;
        Ok((d, migration))
    }

    /// From a JSON value of the current schema, validated.
    pub fn from_value(v: serde_json::Value) -> Result<Design, Error> {
        let d: Design = serde_json::from_value(v).map_err(|e| DesignError::Parse(e.to_string()))?;
        if d.schema != SCHEMA {
            return Err(DesignError::Schema {
                found: d.schema,
                why: format!("expected {SCHEMA} here (after migration)"),
            }
            .into());
        }
        d.validate()?;
        Ok(d)
    }

    /// The seed's car (Table 4.1) on the default track.
    pub fn default_design() -> Design {
        Design::from_json(DEFAULT_DESIGN_JSON)
            .expect("the shipped default design is valid (checked by tests)")
    }

    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a design always serialises")
    }

    /// The motor entry (resolving a catalogue id).
    pub fn motor_spec(&self) -> Result<MotorSpec, DesignError> {
        match &self.motor {
            Component::Catalogue(id) => motor::find(id),
            Component::Custom(m) => Ok(m.clone()),
        }
    }

    /// The fuel-cell entry (resolving a catalogue id).
    pub fn fuel_cell_spec(&self) -> Result<FuelCellSpec, DesignError> {
        match &self.fuel_cell {
            Component::Catalogue(id) => fuel_cell::find(id),
            Component::Custom(f) => Ok(f.clone()),
        }
    }

    /// Check every value is in range (the strategy is checked against the track by the
    /// simulator, which knows the lap length).
    pub fn validate(&self) -> Result<(), DesignError> {
        let v = &self.vehicle;
        r("vehicle.vehicle_mass_kg", v.vehicle_mass_kg).within(0.0, 2000.0, true, "kg")?;
        r("vehicle.driver_mass_kg", v.driver_mass_kg).within(0.0, 300.0, false, "kg")?;
        r("vehicle.wheelbase_m", v.wheelbase_m).within(0.3, 5.0, false, "m")?;
        r("vehicle.front_track_m", v.front_track_m).within(0.0, 3.0, true, "m")?;
        r("vehicle.rear_track_m", v.rear_track_m).within(0.0, 3.0, false, "m")?;
        r("vehicle.cg_height_m", v.cg_height_m).within(0.0, 2.0, true, "m")?;
        r("vehicle.cg_to_rear_axle_m", v.cg_to_rear_axle_m).within(
            0.0,
            v.wheelbase_m,
            true,
            "m (inside the wheelbase)",
        )?;
        if v.cg_to_rear_axle_m >= v.wheelbase_m {
            return Err(DesignError::OutOfRange {
                field: "vehicle.cg_to_rear_axle_m".into(),
                value: v.cg_to_rear_axle_m,
                valid: format!("(0, {}) m (strictly inside the wheelbase)", v.wheelbase_m),
            });
        }
        r("vehicle.drag_coefficient", v.drag_coefficient).within(0.0, 2.0, true, "")?;
        r("vehicle.frontal_area_m2", v.frontal_area_m2).within(0.0, 10.0, true, "m²")?;
        r("vehicle.wheel_inertia_kgm2", v.wheel_inertia_kgm2).within(0.0, 50.0, false, "kg·m²")?;
        if !(v.rear_wheels == 1 || v.rear_wheels == 2) {
            return Err(DesignError::OutOfRange {
                field: "vehicle.rear_wheels".into(),
                value: v.rear_wheels as f64,
                valid: "1 (a three-wheeler's centred rear wheel) or 2".into(),
            });
        }
        if v.driven_wheels > v.rear_wheels {
            return Err(DesignError::OutOfRange {
                field: "vehicle.driven_wheels".into(),
                value: v.driven_wheels as f64,
                valid: format!("at most the {} rear wheel(s)", v.rear_wheels),
            });
        }
        if !(v.driven_wheels == 1 || v.driven_wheels == 2) {
            return Err(DesignError::OutOfRange {
                field: "vehicle.driven_wheels".into(),
                value: v.driven_wheels as f64,
                valid: "1 or 2".into(),
            });
        }
        let t = &self.tyres;
        r("tyres.radius_m", t.radius_m).within(0.05, 1.5, false, "m")?;
        r("tyres.rolling_resistance", t.rolling_resistance).within(0.0, 0.1, false, "")?;
        r(
            "tyres.cornering_stiffness_n_per_rad",
            t.cornering_stiffness_n_per_rad,
        )
        .within(10.0, 1.0e6, false, "N/rad")?;
        r("tyres.friction_dry", t.friction_dry).within(0.0, 3.0, true, "")?;
        r("tyres.friction_wet", t.friction_wet).within(0.0, 3.0, true, "")?;
        self.transmission.ratio_and_efficiency()?;
        r("transmission.inertia_kgm2", self.transmission.inertia_kgm2)
            .within(0.0, 10.0, false, "kg·m²")?;
        let p = &self.powertrain;
        r("powertrain.dcdc_efficiency", p.dcdc_efficiency).within(0.0, 1.0, true, "")?;
        r("powertrain.supercap_efficiency", p.supercap_efficiency).within(0.0, 1.0, true, "")?;
        r(
            "powertrain.supercap_max_voltage_v",
            p.supercap_max_voltage_v,
        )
        .within(0.0, 1000.0, true, "V")?;
        r(
            "powertrain.supercap_usable_fraction",
            p.supercap_usable_fraction,
        )
        .within(0.0, 1.0, true, "")?;
        r("powertrain.bus_voltage_v", p.bus_voltage_v).within(0.0, 1000.0, true, "V")?;
        r("powertrain.controller_efficiency", p.controller_efficiency)
            .within(0.0, 1.0, true, "")?;
        match (&self.battery, p.configuration) {
            (Some(b), _) => b.validate()?,
            (None, Configuration::BatteryElectric) => {
                return Err(DesignError::Invalid {
                    field: "battery".into(),
                    message: "a battery-electric design needs its battery: cells in series and in parallel, the cell (capacity, internal resistance, open-circuit voltage against state of charge, current and voltage limits) and the starting state of charge".into(),
                })
            }
            (None, _) => {}
        }
        if let EnergyManager::Optimal { start_cost_j } = p.energy_manager {
            r("powertrain.energy_manager.start_cost_j", start_cost_j)
                .within(0.0, 1.0e6, false, "J")?;
        }
        if let EnergyManager::OnOff { band_j } = p.energy_manager {
            r("powertrain.energy_manager.band_j", band_j).within(0.0, 1.0e7, false, "J")?;
        }
        let m = self.motor_spec()?;
        m.validate()?;
        crate::fuel_cell::FuelCell::new(self.fuel_cell_spec()?)?;
        let e = &self.environment;
        r("environment.air_density_kg_m3", e.air_density_kg_m3).within(0.0, 5.0, false, "kg/m³")?;
        r("environment.gravity_m_s2", e.gravity_m_s2).within(0.0, 30.0, true, "m/s²")?;
        // A storm is 25 m/s; no event runs in one.
        r("environment.wind.speed_m_s", e.wind.speed_m_s).within(0.0, 30.0, false, "m/s")?;
        r("environment.wind.from_deg", e.wind.from_deg).within(0.0, 360.0, false, "°")?;
        r("environment.wind.gust_m_s", e.wind.gust_m_s).within(0.0, 30.0, false, "m/s")?;
        let h = &e.hydrogen;
        r(
            "environment.hydrogen.lower_heating_value_j_per_kg",
            h.lower_heating_value_j_per_kg,
        )
        .within(1.0e6, 1.0e9, false, "J/kg")?;
        r(
            "environment.hydrogen.reference_temperature_c",
            h.reference_temperature_c,
        )
        .within(-100.0, 200.0, false, "°C")?;
        r(
            "environment.hydrogen.reference_pressure_pa",
            h.reference_pressure_pa,
        )
        .within(1.0e3, 1.0e8, false, "Pa")?;
        r(
            "environment.hydrogen.gasoline_equivalent_m3_per_l",
            h.gasoline_equivalent_m3_per_l,
        )
        .within(0.0, 100.0, true, "m³/L")?;
        let ev = &self.event;
        r("event.lap_time_limit_s", ev.lap_time_limit_s).within(0.0, 1.0e5, true, "s")?;
        let m = ev.lap_time_margin_s;
        if !(m.is_finite() && m >= 0.0 && m < ev.lap_time_limit_s) {
            return Err(DesignError::OutOfRange {
                field: "event.lap_time_margin_s".into(),
                value: m,
                valid: format!(
                    "[0, {}) s (less than the lap-time limit)",
                    ev.lap_time_limit_s
                ),
            });
        }
        r("event.speed_limit_kmh", ev.speed_limit_kmh).within(0.0, 300.0, true, "km/h")?;
        r("event.laps", ev.laps as f64).within(1.0, 1000.0, false, "")?;
        for (i, s) in ev.stops_m.iter().enumerate() {
            r(&format!("event.stops_m[{i}]"), *s).within(0.0, 1.0e6, false, "m")?;
        }
        if let Some(t) = ev.attempt_time_limit_s {
            r("event.attempt_time_limit_s", t).within(0.0, 1.0e6, true, "s")?;
        }
        if let Some(u) = ev.battery_max_voltage_v {
            r("event.battery_max_voltage_v", u).within(0.0, 1000.0, true, "V")?;
        }
        if let Some(e) = ev.battery_max_energy_wh {
            r("event.battery_max_energy_wh", e).within(0.0, 1.0e6, true, "Wh")?;
        }
        if self.track.trim().is_empty() {
            return Err(DesignError::Invalid {
                field: "track".into(),
                message: "empty: give a built-in track name (e.g. `synthetic-london-2016`) or a file path".into(),
            });
        }
        Ok(())
    }
}
