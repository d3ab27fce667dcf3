//! The studies' choices in the design (`www/studies.js`): "Use this point" writes a study
//! point into the design as one edit that Undo takes back (a gear ratio as the nearest
//! tooth counts, a motor as its catalogue entry, a section count as the optimiser's
//! setting, the point's best strategy), and the optimiser's own settings it may set.

use super::trust::design_changes;
use super::Studio;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::GaSettings;
use crate::strategy::Strategy;
use crate::study::{choose_point, Study, StudyOptions};
use crate::track::TrackSource;
use serde::{Deserialize, Serialize};

/// The optimiser's own settings the page keeps with its work (saved, and undone with the
/// edits): how many active sections it searches, the braking one included.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimiserSetup {
    /// Active sections the optimiser searches, including the braking one (2 to 20).
    pub sections: usize,
}

impl Default for OptimiserSetup {
    fn default() -> Self {
        OptimiserSetup {
            sections: GaSettings::default().sections,
        }
    }
}

/// A study run as the page keeps it, to use one of its points: the study, the design
/// file and track it ran on, its GA settings and options.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyRunInfo {
    /// The study's name.
    pub name: String,
    /// The design file it ran on (JSON).
    pub design: String,
    /// The track it ran on.
    pub track: TrackSource,
    /// Its GA settings.
    #[serde(default)]
    pub settings: GaSettings,
    /// Its options (seeds, range).
    #[serde(default)]
    pub options: StudyOptions,
}

impl Studio {
    /// The optimiser's own settings.
    pub fn optimiser_setup(&self) -> OptimiserSetup {
        self.doc.optimiser
    }

    /// The GA settings the page's optimiser and studies run with: the defaults, with the
    /// optimiser's own settings.
    pub fn optimiser_settings(&self) -> GaSettings {
        GaSettings {
            sections: self.doc.optimiser.sections,
            ..GaSettings::default()
        }
    }

    /// Set the number of sections the optimiser searches (2 to 20, the braking one
    /// included); an edit Undo takes back.
    pub fn set_optimiser_sections(&mut self, sections: usize) -> Result<(), Error> {
        if !(2..=20).contains(&sections) {
            return Err(DesignError::Field {
                field: "optimiser sections".into(),
                message: format!(
                    "The optimiser searches 2 to 20 sections (the braking one included), not {sections}"
                ),
            }
            .into());
        }
        let before = self.snapshot();
        self.doc.optimiser.sections = sections;
        self.record(before, format!("optimiser sections {sections}"));
        Ok(())
    }

    /// Write point `index` of a study run into the design, as one edit: the point's
    /// design values (a gear ratio as the nearest tooth counts the transmission can have,
    /// a motor as its catalogue entry), `strategy` (the point's best in the study) when
    /// given, and its number of sections as the optimiser's. Refused, with the changes,
    /// when the design or the track changed since the study ran. Returns what was done,
    /// in words. On error nothing changes.
    pub fn use_study_point(
        &mut self,
        run: &StudyRunInfo,
        index: usize,
        strategy: Option<&Strategy>,
    ) -> Result<String, Error> {
        let base = Design::from_json(&run.design)?;
        let changes = design_changes(&base, &run.track.key(), &self.doc.design, &self.track_key());
        if !changes.is_empty() {
            return Err(DesignError::Field {
                field: "study point".into(),
                message: format!(
                    "The design changed since the study ran ({}): run the study again to use its points",
                    changes.join(", ")
                ),
            }
            .into());
        }
        let kind = Study::from_name(&run.name)?;
        let chosen = choose_point(
            kind,
            &base,
            &run.settings,
            run.options.range,
            index,
            strategy,
        )?;
        let mut d = chosen.design;
        // The fields the point changed now come from the study.
        d.provenance = self.doc.design.provenance.clone();
        let now = crate::fields::field_views(&self.doc.design);
        for f in crate::fields::field_views(&d) {
            let same = now
                .iter()
                .any(|g| g.key == f.key && g.value.to_bits() == f.value.to_bits());
            if !same {
                d.provenance
                    .insert(f.key, format!("study: {} ({})", kind.name(), chosen.label));
            }
        }
        let mut done = design_changes(&self.doc.design, "", &d, "");
        if let Some(m) = done.iter_mut().find(|c| *c == "motor") {
            *m = format!("motor {}", d.motor_spec()?.id);
        }
        let old_sections = self.doc.optimiser.sections;
        let before = self.snapshot();
        self.set_design(d)?;
        if let Err(e) = self.derived.sim.check_strategy(&self.doc.design.strategy) {
            // Back to where it was (the previous state loaded before, so this holds).
            let _ = self.go_to(before);
            return Err(e.into());
        }
        self.doc.optimiser.sections = chosen.sections;
        if chosen.sections != old_sections {
            done.push(format!(
                "the optimiser searches {} sections (was {old_sections})",
                chosen.sections
            ));
        }
        done.extend(chosen.notes);
        self.record(before, format!("use study point {}", chosen.label));
        Ok(if done.is_empty() {
            format!(
                "{}: the design already has this point's values",
                chosen.label
            )
        } else {
            format!(
                "Used {}: {}. Undo takes it back.",
                chosen.label,
                done.join("; ")
            )
        })
    }
}
