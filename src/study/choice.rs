//! "Use this point": what a study's point writes into the design — the point's design
//! with a gear ratio turned into the tooth counts the design's transmission can have
//! ([`crate::transmission::TransmissionSpec::with_ratio`]), a motor as its catalogue
//! entry, the point's best strategy from the study — and the optimiser's number of
//! sections at the point.

use super::Study;
use crate::design::Design;
use crate::error::{DesignError, Error};
use crate::optimize::GaSettings;
use crate::strategy::Strategy;

/// A study point as the design takes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Chosen {
    /// The point's label.
    pub label: String,
    /// The design with the point's values (its strategy the point's best, when given).
    pub design: Design,
    /// The optimiser's number of sections at the point.
    pub sections: usize,
    /// What a comparison of the fields would not say, in words: the teeth a gear ratio
    /// became, and where the strategy came from.
    pub notes: Vec<String>,
}

/// Point `index` of study `kind` (run on `base` with `ga` over `range`) as the design
/// takes it: the point's design, its gear ratio as the nearest the base design's
/// transmission can have, and `strategy` (the point's best in the study) when given. The
/// error says why a point cannot be used (a study whose points are the event's rules or
/// the design itself, no such point).
pub fn choose_point(
    kind: Study,
    base: &Design,
    ga: &GaSettings,
    range: Option<[f64; 2]>,
    index: usize,
    strategy: Option<&Strategy>,
) -> Result<Chosen, Error> {
    if !kind.def().usable {
        return Err(DesignError::Field {
            field: "study point".into(),
            message: format!(
                "The {} study's points are not choices for the design (they change the event's rules, or they are the design as it is)",
                kind.name()
            ),
        }
        .into());
    }
    let points = kind.points_in(base, ga, range)?;
    let p = points
        .get(index)
        .ok_or_else(|| super::run::no_point(index, points.len()))?;
    let mut design = p.design.clone();
    let mut notes = Vec::new();
    if p.design.transmission != base.transmission {
        let (ratio, _) = p.design.transmission.ratio_and_efficiency()?;
        let re = base.transmission.with_ratio(ratio)?;
        design.transmission = re.spec;
        notes.push(format!(
            "gear ratio {}: {}",
            super::gear::ratio_words(ratio),
            re.text
        ));
    }
    // What a comparison of the numeric fields does not show.
    let cfg = p.design.powertrain.configuration;
    if cfg != base.powertrain.configuration {
        notes.push(format!("configuration {}", super::configuration_name(cfg)));
    }
    let regen = p.design.powertrain.regeneration;
    if regen != base.powertrain.regeneration {
        notes.push(format!(
            "regenerative braking {}",
            if regen { "on" } else { "off" }
        ));
    }
    if let Some(s) = strategy {
        design.strategy = s.clone();
        notes.push("the point's best strategy from the study".into());
    }
    design.validate()?;
    Ok(Chosen {
        label: p.label.clone(),
        design,
        sections: p.ga.sections,
        notes,
    })
}
