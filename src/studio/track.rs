//! The track panel (`www/map.js`'s picker and import, `www/trust.js`'s rules): loading a
//! built-in or imported track, the rules and strategy that follow it, the note when the
//! design's strategy does not fit it, and the track summary in words.

use super::{trust, Studio, TrackMemory};
use crate::error::Error;
use crate::track::{rules, TrackSource, TrackSummary};
use serde::Serialize;

/// What the track picker shows (see [`Studio::track_picker`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackPicker {
    /// The built-in track loaded, or None for an imported file.
    pub builtin: Option<String>,
    /// Its entry in the picker, in words.
    pub label: String,
}

/// A track summary in words for the page: name, format, length, closure, direction,
/// elevation and grade ranges, every corner, the file's columns and what each was used
/// for, and what the import assumed.
pub fn summary_text(s: &TrackSummary) -> String {
    let direction = match s.direction {
        crate::track::Direction::Clockwise => "clockwise",
        crate::track::Direction::CounterClockwise => "counter_clockwise",
    };
    let mut t = format!(
        "{} ({}): {:.1} m, closure {:.2} m, {direction}\nelevation {:.1}–{:.1} m, grade {:.1} … {:.1} %\n{} corners\n",
        s.name,
        s.format,
        s.length_m,
        s.closure_gap_m,
        s.elevation_min_m,
        s.elevation_max_m,
        s.grade_min_pct,
        s.grade_max_pct,
        s.corners.len()
    );
    let corners: Vec<String> = s
        .corners
        .iter()
        .map(|c| {
            format!(
                "  {} {:.0}–{:.0} m, min R {:.1} m",
                c.hand, c.start_m, c.end_m, c.min_radius_m
            )
        })
        .collect();
    t.push_str(&corners.join("\n"));
    if !s.columns.is_empty() {
        t.push_str("\ncolumns:");
        for c in &s.columns {
            let unit = if c.unit.is_empty() {
                String::new()
            } else {
                format!(", {}", c.unit)
            };
            t.push_str(&format!("\n  {}: {}{unit}", c.column, c.used_for));
        }
    }
    for n in &s.notes {
        t.push_str(&format!("\nnote: {n}"));
    }
    t
}

impl Studio {
    /// Import a track file's text (any supported format) named `name`; returns its
    /// summary. On error the track stays.
    pub fn set_track_text(&mut self, name: &str, text: &str) -> Result<TrackSummary, Error> {
        self.load_track(
            TrackSource {
                name: name.into(),
                text: text.into(),
            },
            true,
        )
    }

    /// Use a built-in track; returns its summary. On error the track stays.
    pub fn use_builtin_track(&mut self, name: &str) -> Result<TrackSummary, Error> {
        self.set_track_source(TrackSource {
            name: name.into(),
            text: String::new(),
        })
    }

    /// Load a track from its source (a built-in name or a file's text).
    /// The strategy and the rules follow the track: the ones last used on it come back,
    /// and a track never used before gets its own rules where they are known (see
    /// [`rules::rules_on_move`]) and keeps the design's strategy if it fits it.
    pub fn set_track_source(&mut self, source: TrackSource) -> Result<TrackSummary, Error> {
        self.load_track(source, true)
    }

    /// Load a track; with `follow`, the strategy and rules follow it (see
    /// [`Studio::set_track_source`]), else the design stays as it is (a saved state
    /// restored). One edit to undo.
    pub(super) fn load_track(
        &mut self,
        source: TrackSource,
        follow: bool,
    ) -> Result<TrackSummary, Error> {
        let before = self.snapshot();
        let t = source.load()?;
        let label = format!("track {}", source.name);
        let mut d = self.doc.design.clone();
        let (old_key, new_key) = (self.track_key(), source.key());
        if follow && old_key != new_key {
            match self.doc.per_track.get(&new_key) {
                Some(m) => {
                    d.strategy = m.strategy.clone();
                    d.event = m.event.clone();
                }
                None => {
                    if let Some((event, _)) = rules::rules_on_move(&d.event, &old_key, &new_key) {
                        d.event = event;
                    }
                }
            }
        }
        let memory = TrackMemory {
            strategy: self.doc.design.strategy.clone(),
            event: self.doc.design.event.clone(),
        };
        self.rebuild(d, t, source)?;
        if follow && old_key != new_key {
            self.doc.per_track.insert(old_key, memory);
        }
        self.record(before, label);
        Ok(self.derived.track.summary())
    }

    /// The key this track's strategy and rules are kept under (see [`crate::track::rules::track_key`]).
    pub fn track_key(&self) -> String {
        self.doc.source.key()
    }

    /// The rules in force on this track in words, with where they come from: the track's
    /// own (known for the built-in tracks), edited, or carried over from another track
    /// when this one has none known.
    pub fn rules_text(&self) -> String {
        let ev = &self.doc.design.event;
        let source = match rules::builtin_rules(&self.track_key()) {
            Some(k)
                if k.lap_time_limit_s == ev.lap_time_limit_s
                    && k.laps == ev.laps
                    && k.stops_m == ev.stops_m =>
            {
                k.source.to_string()
            }
            Some(k) => format!(
                "edited on this page (the track's own: {:.1} s, {} laps; {})",
                k.lap_time_limit_s, k.laps, k.source
            ),
            None => "none known for this track: these are the design's, check them against your event's rules".to_string(),
        };
        trust::rules_text(ev, &source)
    }

    /// When the design's strategy did not fit this track and a starter is in place (and
    /// unchanged): why, in words, and that the optimiser can find one. None otherwise.
    pub fn strategy_note(&self) -> Option<String> {
        let f = self.derived.fit.as_ref()?;
        (f.starter == self.doc.design.strategy).then(|| {
            // "Finishes" and "finishes within the rules" are two things: say which.
            let starter = match (&f.problem, f.finishes) {
                (None, _) => "A starter strategy is in place that finishes the lap within the rules; it is not optimised.".to_string(),
                (Some(p), true) => format!(
                    "A starter strategy is in place: it finishes the lap, but not within the rules ({p})."
                ),
                (Some(p), false) => format!(
                    "A starter strategy is in place, but it does not finish the lap ({p})."
                ),
            };
            format!(
                "The design's strategy does not fit this track — {}. {starter} Run the optimiser to find a strategy for this track.",
                f.why
            )
        })
    }

    /// What the track picker shows for the track loaded: the built-in track's name, or for
    /// an imported file its own entry (`imported file silesia_ring_2025.csv (the same
    /// track as silesia-ring-2025)`), so the picker never reads blank.
    pub fn track_picker(&self) -> TrackPicker {
        let src = &self.doc.source;
        if src.text.is_empty() {
            return TrackPicker {
                builtin: Some(src.name.clone()),
                label: src.name.clone(),
            };
        }
        let key = self.track_key();
        let label = if key.starts_with("file:") {
            format!("imported file {}", src.name)
        } else {
            format!("imported file {} (the same track as {key})", src.name)
        };
        TrackPicker {
            builtin: None,
            label,
        }
    }

    /// The track summary.
    pub fn track_summary(&self) -> TrackSummary {
        self.derived.track.summary()
    }
}
