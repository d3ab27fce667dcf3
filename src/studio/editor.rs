//! The design editor (`www/editor.js`): the grouped fields in user units, a field set
//! from the text typed, a design file loaded, and the motor and fuel-cell pickers.

use super::Studio;
use crate::design::{Component, Design, Migration};
use crate::error::{DesignError, Error};
use crate::fields::{self, FieldView};
use crate::powertrain::Configuration;
use serde::Serialize;

/// A group of editor fields, in the order an engineer thinks of the car.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldGroup {
    /// The group's title (`Mass and geometry`, `Motor`, …).
    pub title: &'static str,
    /// For a catalogue component's group (the motor, the fuel cell): the picker.
    pub component: Option<ComponentView>,
    /// Its fields (empty for a component taken from the catalogue as is).
    pub fields: Vec<FieldView>,
}

/// A catalogue component (motor or fuel cell) as the editor shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComponentView {
    /// The design key (`motor`, `fuel_cell`).
    pub key: &'static str,
    /// The catalogue id in use, or None for a custom (edited) copy.
    pub catalogue: Option<String>,
    /// Provenance of the entry in use (catalogue entry or custom copy).
    pub provenance: String,
    /// The catalogue: (id, name) of every entry.
    pub options: Vec<(String, String)>,
}

fn unknown_component(key: &str) -> Error {
    DesignError::Invalid {
        field: key.into(),
        message: "not a catalogue component; expected `motor` or `fuel_cell`".into(),
    }
    .into()
}

impl Studio {
    /// The label of a field edit: the field's label, the value and its unit.
    fn field_label(&self, key: &str, user_value: f64) -> String {
        match fields::field_views(&self.doc.design)
            .into_iter()
            .find(|f| f.key == key)
        {
            Some(f) if f.unit.is_empty() => format!("{} {user_value}", f.label),
            Some(f) => format!("{} {user_value} {}", f.label, f.unit),
            None => format!("{key} {user_value}"),
        }
    }

    /// Replace the design from a design file's text (an older schema is migrated);
    /// returns what the migration did. On error the design stays.
    pub fn set_design_json(&mut self, design_json: &str) -> Result<Option<&Migration>, Error> {
        let before = self.snapshot();
        let (d, m) = Design::from_json_migrating(design_json)?;
        self.set_design(d)?;
        self.session.migration = m;
        self.record(before, "design file");
        Ok(self.session.migration.as_ref())
    }

    /// Start from a shipped design (`crate::designs::BUILTIN_DESIGNS`) on its own built-in
    /// track, with its own strategy and rules; undo takes it back.
    pub fn load_builtin_design(&mut self, id: &str) -> Result<(), Error> {
        let before = self.snapshot();
        let d = crate::designs::builtin_design(id)?;
        let name = d.name.clone();
        let source = crate::track::source::TrackSource {
            name: d.track.clone(),
            text: String::new(),
        };
        let t = source.load()?;
        self.rebuild(d, t, source)?;
        self.session.migration = None;
        self.record(before, format!("design {name}"));
        Ok(())
    }

    /// Switch the powertrain (`fuel_cell_active`, `parallel_hybrid`, `battery_electric`),
    /// keeping the rest of the car (see [`crate::designs::with_configuration`]); undo takes
    /// it back.
    pub fn set_configuration(&mut self, name: &str) -> Result<(), Error> {
        let before = self.snapshot();
        let c = crate::designs::configuration_named(name)?;
        let d = crate::designs::with_configuration(&self.doc.design, c)?;
        self.set_design(d)?;
        self.record(before, format!("powertrain {}", configuration_words(c)));
        Ok(())
    }

    /// The design's powertrain as the name a file uses.
    pub fn configuration(&self) -> &'static str {
        match self.doc.design.powertrain.configuration {
            Configuration::FuelCellActive => "fuel_cell_active",
            Configuration::ParallelHybrid => "parallel_hybrid",
            Configuration::BatteryElectric => "battery_electric",
        }
    }

    /// A refused field edit's words with the value the lap goes on using (`… The lap uses
    /// the last valid value, 100 kg.`): the design keeps it until the field is corrected.
    fn with_last_valid(&self, e: Error) -> Error {
        let Error::Design(DesignError::Field { field, message }) = e else {
            return e;
        };
        let kept = fields::field_views(&self.doc.design)
            .into_iter()
            .find(|f| f.key == field)
            .map(|f| {
                let unit = if f.unit.is_empty() {
                    String::new()
                } else {
                    format!(" {}", f.unit)
                };
                format!(" The lap uses the last valid value, {}{unit}.", f.value)
            })
            .unwrap_or_default();
        DesignError::Field {
            field,
            message: format!("{message}.{kept}"),
        }
        .into()
    }

    /// Set one field (by key) from a value in the unit shown (see [`fields::set_field`]).
    /// A refused value says what would be valid and which value the lap goes on using.
    pub fn set_field(&mut self, key: &str, user_value: f64) -> Result<(), Error> {
        let before = self.snapshot();
        let d = fields::set_field(&self.doc.design, key, user_value)
            .map_err(|e| self.with_last_valid(e))?;
        self.set_design(d)?;
        let label = self.field_label(key, user_value);
        self.record(before, label);
        Ok(())
    }

    /// Set one field from the text the user typed in the unit shown (surrounding blanks
    /// ignored, a decimal comma accepted); text that is not a number is refused with the
    /// field, the text and what to type.
    pub fn set_field_text(&mut self, key: &str, text: &str) -> Result<(), Error> {
        let v = self
            .field_number(key, text)
            .map_err(|e| self.with_last_valid(e))?;
        self.set_field(key, v)
    }

    /// The number typed in a field (surrounding blanks ignored, a decimal comma read as a
    /// point), or the plain words for text that is not one.
    fn field_number(&self, key: &str, text: &str) -> Result<f64, Error> {
        let t = text.trim();
        let value = t
            .parse::<f64>()
            .or_else(|_| t.replace(',', ".").parse::<f64>());
        match value {
            Ok(v) if v.is_finite() => Ok(v),
            _ => {
                let view = fields::field_views(&self.doc.design)
                    .into_iter()
                    .find(|f| f.key == key);
                Err(match view {
                    None => DesignError::Invalid {
                        field: key.into(),
                        message: "no such editable field in this design".to_string(),
                    },
                    Some(f) => DesignError::Field {
                        field: key.into(),
                        message: fields::not_a_number_message(&f),
                    },
                }
                .into())
            }
        }
    }

    /// What setting a field from `text` would say, without setting it: `None` when the
    /// design would take the value, else the plain words [`Studio::set_field_text`]
    /// refuses it with. The page shows a refused entry's message again after a reload.
    pub fn field_refusal(&self, key: &str, text: &str) -> Option<String> {
        self.field_number(key, text)
            .and_then(|v| fields::set_field(&self.doc.design, key, v))
            .err()
            .map(|e| self.with_last_valid(e).user_message())
    }

    /// Every editable field, in user units.
    pub fn field_views(&self) -> Vec<FieldView> {
        fields::field_views(&self.doc.design)
    }

    /// The editor's groups in order, each with its fields; the motor's and the fuel
    /// cell's with their catalogue picker. The order is the one [`fields::field_views`]
    /// lists them in (taken from the design with both components customised, so the
    /// component groups are placed even when they have no fields).
    pub fn field_groups(&self) -> Vec<FieldGroup> {
        let views = self.field_views();
        let mut all = self.doc.design.clone();
        if let Ok(m) = all.motor_spec() {
            all.motor = Component::Custom(m);
        }
        if let Ok(f) = all.fuel_cell_spec() {
            all.fuel_cell = Component::Custom(f);
        }
        let mut order: Vec<(&'static str, Option<&'static str>)> = Vec::new();
        for f in fields::field_views(&all) {
            if order.iter().all(|(t, _)| *t != f.group) {
                let component = ["motor", "fuel_cell"]
                    .into_iter()
                    .find(|c| f.key.starts_with(&format!("{c}.custom.")));
                order.push((f.group, component));
            }
        }
        order
            .into_iter()
            .map(|(title, component)| FieldGroup {
                title,
                component: component.and_then(|c| self.component_view(c)),
                fields: views.iter().filter(|f| f.group == title).cloned().collect(),
            })
            .collect()
    }

    /// A catalogue component as the editor shows it (`motor` or `fuel_cell`).
    pub fn component_view(&self, key: &str) -> Option<ComponentView> {
        match key {
            "motor" => Some(ComponentView {
                key: "motor",
                catalogue: match &self.doc.design.motor {
                    Component::Catalogue(id) => Some(id.clone()),
                    Component::Custom(_) => None,
                },
                provenance: self
                    .doc
                    .design
                    .motor_spec()
                    .map(|m| m.provenance)
                    .unwrap_or_default(),
                options: crate::motor::catalogue()
                    .into_iter()
                    .map(|m| (m.id, m.name))
                    .collect(),
            }),
            "fuel_cell" => Some(ComponentView {
                key: "fuel_cell",
                catalogue: match &self.doc.design.fuel_cell {
                    Component::Catalogue(id) => Some(id.clone()),
                    Component::Custom(_) => None,
                },
                provenance: self
                    .doc
                    .design
                    .fuel_cell_spec()
                    .map(|m| m.provenance)
                    .unwrap_or_default(),
                options: crate::fuel_cell::catalogue()
                    .into_iter()
                    .map(|m| (m.id, m.name))
                    .collect(),
            }),
            _ => None,
        }
    }

    /// Use a catalogue entry (by id) for a component (`motor` or `fuel_cell`).
    pub fn pick_component(&mut self, key: &str, id: &str) -> Result<(), Error> {
        let before = self.snapshot();
        let mut d = self.doc.design.clone();
        match key {
            "motor" => d.motor = Component::Catalogue(id.into()),
            "fuel_cell" => d.fuel_cell = Component::Catalogue(id.into()),
            _ => return Err(unknown_component(key)),
        }
        d.validate()?;
        self.set_design(d)?;
        self.record(before, format!("{} {id}", key.replace('_', " ")));
        Ok(())
    }

    /// Replace a component (`motor` or `fuel_cell`) by an editable copy of the one in
    /// use, whose fields then show in the editor.
    pub fn customise_component(&mut self, key: &str) -> Result<(), Error> {
        let before = self.snapshot();
        let mut d = self.doc.design.clone();
        match key {
            "motor" => d.motor = Component::Custom(d.motor_spec()?),
            "fuel_cell" => d.fuel_cell = Component::Custom(d.fuel_cell_spec()?),
            _ => return Err(unknown_component(key)),
        }
        d.validate()?;
        self.set_design(d)?;
        self.record(before, format!("customise {}", key.replace('_', " ")));
        Ok(())
    }
}

/// A powertrain in words.
pub fn configuration_words(c: Configuration) -> &'static str {
    match c {
        Configuration::FuelCellActive => "fuel cell active",
        Configuration::ParallelHybrid => "fuel cell with supercapacitor (hybrid)",
        Configuration::BatteryElectric => "battery electric",
    }
}
