//! The strategy on the map and the strip (`www/sections.js`, `www/map.js`'s drags): what
//! a pointer holds, a drag in progress, sections added and edited, and the sections as
//! they are drawn.

use super::Studio;
use crate::error::{Error, StrategyError};
use crate::strategy::{Part, Section, Strategy};
use serde::Serialize;

/// A typed number as people write it (at most three decimals).
fn shown(v: f64) -> f64 {
    (v * 1e3).round() / 1e3
}

/// Shortest section a drag or the add-section form makes, m.
pub const MIN_SECTION_M: f64 = 5.0;

/// A drag in progress on the map or the strip.
#[derive(Debug, Clone, PartialEq)]
pub enum Drag {
    /// Section `index`'s `part`, grabbed at `grab_m`, of the strategy as it was.
    Section {
        /// The strategy when the drag began (each move starts from it again).
        origin: Strategy,
        /// The section held.
        index: usize,
        /// Which part of it.
        part: Part,
        /// Where it was grabbed, m.
        grab_m: f64,
    },
    /// A new motoring section from `from_m` at `current_a`, added to the strategy as it was.
    New {
        /// The strategy when the drag began.
        origin: Strategy,
        /// Where the drag began, m.
        from_m: f64,
        /// Its current, A.
        current_a: f64,
    },
}

/// What a pointer holds: a section and the part of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Hit {
    /// Index of the section in the strategy.
    pub index: usize,
    /// Its start, end or body.
    pub part: Part,
}

/// A section of the strategy as the map and the strip draw it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectionView {
    /// `motor` or `brake`.
    pub kind: &'static str,
    /// Start, m.
    pub start_m: f64,
    /// End, m (a braking section ends at the next stop).
    pub end_m: f64,
    /// Node of the start on the track.
    pub start_node: usize,
    /// Node of the end on the track.
    pub end_node: usize,
    /// The label drawn on the strip (`2: 25→10 A`, `4: brake`).
    pub label: String,
    /// Where the last lap held this section's current at the motor's limit, the current
    /// delivered in words (`held at the motor's limit from 560 m (as low as 43.2 A)`); none where it got what it asked.
    pub delivered: Option<String>,
}

impl Studio {
    /// The section and part at a lap position within `tolerance_m` of an edge.
    pub fn hit(&self, x_m: f64, tolerance_m: f64) -> Option<Hit> {
        self.doc
            .design
            .strategy
            .hit(
                x_m,
                tolerance_m,
                self.derived.track.length_m,
                self.derived.sim.stops_m(),
            )
            .map(|(index, part)| Hit { index, part })
    }

    /// Start dragging what is at `x_m`; returns it, or None (nothing there: then
    /// [`Studio::begin_new_section`] draws a new one).
    pub fn grab(&mut self, x_m: f64, tolerance_m: f64) -> Option<Hit> {
        self.end_drag();
        let h = self.hit(x_m, tolerance_m);
        self.session.drag = h.map(|h| Drag::Section {
            origin: self.doc.design.strategy.clone(),
            index: h.index,
            part: h.part,
            grab_m: x_m,
        });
        h
    }

    /// Start drawing a new motoring section at `x_m` with `current_a`.
    pub fn begin_new_section(&mut self, x_m: f64, current_a: f64) {
        self.end_drag();
        self.session.drag = Some(Drag::New {
            origin: self.doc.design.strategy.clone(),
            from_m: x_m,
            current_a,
        });
    }

    /// The drag in progress.
    pub fn drag(&self) -> Option<&Drag> {
        self.session.drag.as_ref()
    }

    /// Move the drag to `x_m`: the strategy follows, kept free of overlaps. Returns
    /// whether the strategy changed (then simulate and redraw).
    pub fn drag_to(&mut self, x_m: f64) -> bool {
        if !x_m.is_finite() {
            return false;
        }
        let (lap, stops) = (self.derived.track.length_m, self.derived.sim.stops_m());
        let next = match &self.session.drag {
            None => return false,
            Some(Drag::Section {
                origin,
                index,
                part,
                grab_m,
            }) => origin.dragged(*index, *part, *grab_m, x_m, lap, stops, MIN_SECTION_M),
            Some(Drag::New {
                origin,
                from_m,
                current_a,
            }) => {
                let (a, b) = (from_m.min(x_m).round(), from_m.max(x_m).round());
                let mut s = origin.clone();
                if !s.add_motor_section(a, b - a, *current_a, lap, stops, MIN_SECTION_M) {
                    s = origin.clone();
                }
                s
            }
        };
        if next == self.doc.design.strategy || self.derived.sim.check_strategy(&next).is_err() {
            return false;
        }
        self.doc.design.strategy = next;
        true
    }

    /// End the drag (the strategy stays as dragged); a drag that changed the strategy is
    /// one edit to undo.
    pub fn end_drag(&mut self) {
        let Some(drag) = self.session.drag.take() else {
            return;
        };
        let (origin, label) = match drag {
            Drag::Section { origin, index, .. } => (origin, format!("drag section {}", index + 1)),
            Drag::New { origin, .. } => (origin, "new section".to_string()),
        };
        let mut before = self.snapshot();
        before.design.strategy = origin;
        self.record(before, label);
    }

    /// Replace the strategy from a JSON list of sections, checked against the track.
    pub fn set_strategy_json(&mut self, strategy_json: &str) -> Result<(), Error> {
        let s = Strategy::from_json(strategy_json)?;
        self.set_strategy(s)
    }

    fn replace_strategy(&mut self, s: Strategy, label: &str) -> Result<(), Error> {
        self.derived.sim.check_strategy(&s)?;
        let before = self.snapshot();
        self.doc.design.strategy = s;
        self.record(before, label);
        Ok(())
    }

    /// Replace the strategy, checked against the track (order, overlap, ranges).
    pub fn set_strategy(&mut self, s: Strategy) -> Result<(), Error> {
        self.replace_strategy(s, "strategy edit")
    }

    /// Add a motoring section, clipped so it overlaps nothing (see
    /// [`Strategy::add_motor_section`]); `Ok(true)` when it was added. A section that
    /// cannot be added is refused in words: which value, and what would be valid (a start
    /// past the end of the lap, a length under [`MIN_SECTION_M`], a current the motor
    /// cannot take, or no room left there).
    pub fn add_section(
        &mut self,
        start_m: f64,
        length_m: f64,
        current_a: f64,
    ) -> Result<bool, Error> {
        let lap = self.derived.track.length_m;
        let peak = self.derived.sim.motor().i_peak;
        let refuse = |message: String| -> Error {
            StrategyError::Refused(format!("new section: {message}")).into()
        };
        let last_start = lap - MIN_SECTION_M;
        if !(start_m.is_finite() && length_m.is_finite() && current_a.is_finite()) {
            return Err(refuse(
                "type a number for its start (m), its length (m) and its current (A)".into(),
            ));
        }
        if !(0.0..=last_start).contains(&start_m) {
            return Err(refuse(format!(
                "a start of {} m is {} this {lap:.1} m lap: give a start from 0 to {last_start:.1} m",
                shown(start_m),
                if start_m < 0.0 { "before the line of" } else { "past the end of" },
            )));
        }
        if length_m < MIN_SECTION_M {
            return Err(refuse(format!(
                "a length of {} m is too short: a section is at least {MIN_SECTION_M} m long",
                shown(length_m)
            )));
        }
        if !(current_a > 0.0 && current_a <= peak) {
            return Err(refuse(format!(
                "a current of {} A is more than this motor can take: give more than 0 and at most {peak} A (its peak current)",
                shown(current_a)
            )));
        }
        let mut s = self.doc.design.strategy.clone();
        if !s.add_motor_section(
            start_m,
            length_m,
            current_a,
            lap,
            self.derived.sim.stops_m(),
            MIN_SECTION_M,
        ) {
            return Err(refuse(format!(
                "there is no room for it from {} m: the sections there leave less than {MIN_SECTION_M} m free before the next one (move or shorten one first)",
                shown(start_m)
            )));
        }
        self.replace_strategy(s, "add section")?;
        Ok(true)
    }

    /// The strategy's sections as the map and the strip draw them.
    pub fn section_views(&self) -> Vec<SectionView> {
        let (lap, stops) = (self.derived.track.length_m, self.derived.sim.stops_m());
        let s = &self.doc.design.strategy;
        s.sections
            .iter()
            .enumerate()
            .map(|(k, sec)| {
                let start_m = sec.start_m();
                let end_m = match sec {
                    Section::Motor { length_m, .. } => start_m + length_m,
                    Section::Brake { .. } => s.end_m(k, lap, stops),
                };
                let (kind, label) = match sec {
                    Section::Motor {
                        current_a,
                        current_end_a,
                        ..
                    } => (
                        "motor",
                        match current_end_a {
                            Some(e) => format!("{}: {current_a}→{e} A", k + 1),
                            None => format!("{}: {current_a} A", k + 1),
                        },
                    ),
                    Section::Brake { .. } => ("brake", format!("{}: brake", k + 1)),
                };
                let delivered = self.derived.last.as_ref().and_then(|r| {
                    let inside: Vec<_> = r
                        .current_held
                        .iter()
                        .filter(|h| h.from_m < end_m && h.to_m > start_m)
                        .collect();
                    let first = inside.first()?;
                    let least = inside
                        .iter()
                        .map(|h| h.delivered_a)
                        .fold(f64::INFINITY, f64::min);
                    Some(format!(
                        "held at the motor's limit from {:.0} m (as low as {least:.1} A)",
                        first.from_m.max(start_m)
                    ))
                });
                SectionView {
                    kind,
                    start_m,
                    end_m,
                    start_node: self.derived.track.node_at(start_m),
                    end_node: self.derived.track.node_at(end_m),
                    label,
                    delivered,
                }
            })
            .collect()
    }
}
