//! The designs the studio ships (`assets/designs/`): the seed's hydrogen Urban Concept (the
//! default), a battery-electric Urban Concept, a battery-electric Prototype and a hydrogen
//! Prototype, each with its sources in its provenance; and switching a design's powertrain
//! while keeping the rest of the car.

use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::powertrain::Configuration;

/// The shipped designs as `(id, file)`, the default first.
pub const BUILTIN_DESIGNS: &[(&str, &str)] = &[
    ("seed_urban_concept", crate::design::DEFAULT_DESIGN_JSON),
    (
        "battery_urban_concept",
        include_str!("../assets/designs/battery_urban_concept.json"),
    ),
    (
        "battery_prototype",
        include_str!("../assets/designs/battery_prototype.json"),
    ),
    (
        "hydrogen_prototype",
        include_str!("../assets/designs/hydrogen_prototype.json"),
    ),
];

/// A shipped design by its id.
pub fn builtin_design(id: &str) -> Result<Design, Error> {
    let file = BUILTIN_DESIGNS
        .iter()
        .find(|(i, _)| *i == id)
        .map(|(_, f)| *f)
        .ok_or_else(|| {
            Error::Design(DesignError::Field {
                field: "design".into(),
                message: format!(
                    "There is no shipped design called \"{id}\"; the shipped designs are {}.",
                    builtin_list()
                        .into_iter()
                        .map(|(_, n)| n)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
        })?;
    Design::from_json(file)
}

/// The shipped designs as `(id, name)`, for a picker.
pub fn builtin_list() -> Vec<(&'static str, String)> {
    BUILTIN_DESIGNS
        .iter()
        .filter_map(|(id, f)| Design::from_json(f).ok().map(|d| (*id, d.name)))
        .collect()
}

/// The design with another powertrain and everything else kept. A battery-electric
/// powertrain needs a pack: a design without one takes the shipped battery Urban Concept's
/// (said in its provenance); switching back keeps the pack in the file, unused.
pub fn with_configuration(design: &Design, c: Configuration) -> Result<Design, Error> {
    let mut d = design.clone();
    d.powertrain.configuration = c;
    if c == Configuration::BatteryElectric && d.battery.is_none() {
        let donor = builtin_design("battery_urban_concept")?;
        d.battery = donor.battery;
        for (k, v) in donor.provenance {
            if k.starts_with("battery.") {
                d.provenance
                    .insert(k, format!("{v} (the shipped battery Urban Concept's pack)"));
            }
        }
    }
    d.validate()?;
    Ok(d)
}

/// A configuration from the name a file or the page uses (`fuel_cell_active`,
/// `parallel_hybrid`, `battery_electric`), refused in words otherwise.
pub fn configuration_named(name: &str) -> Result<Configuration, Error> {
    serde_json::from_value(serde_json::Value::String(name.to_string())).map_err(|_| {
        Error::Design(DesignError::Field {
            field: "powertrain.configuration".into(),
            message: format!(
                "\"{name}\" is not a powertrain: choose fuel cell active, fuel cell with supercapacitor (hybrid) or battery electric."
            ),
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_design_reads_and_validates() {
        assert_eq!(builtin_list().len(), BUILTIN_DESIGNS.len());
        for (id, _) in BUILTIN_DESIGNS {
            builtin_design(id).unwrap();
        }
        assert!(builtin_design("nope").is_err());
    }

    #[test]
    fn switching_to_battery_electric_keeps_the_car_and_adds_a_pack() {
        let d = Design::default_design();
        let b = with_configuration(&d, Configuration::BatteryElectric).unwrap();
        assert!(b.battery.is_some());
        assert_eq!(b.vehicle, d.vehicle);
        assert_eq!(b.strategy, d.strategy);
        let back = with_configuration(&b, Configuration::ParallelHybrid).unwrap();
        assert_eq!(back.powertrain.configuration, Configuration::ParallelHybrid);
        assert!(configuration_named("diesel").is_err());
        assert_eq!(
            configuration_named("battery_electric").unwrap(),
            Configuration::BatteryElectric
        );
    }
}
