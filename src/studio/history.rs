//! Undo and redo (`www/history.js`): the snapshots an edit can change, the two stacks,
//! and going from one recorded state to another.

use super::{Studio, TrackMemory};
use crate::design::{Design, Migration};
use crate::error::Error;
use crate::track::TrackSource;
use std::collections::VecDeque;

/// How many edits [`Studio::undo`] can go back.
pub const HISTORY_LIMIT: usize = 200;

/// What an edit can change, as the studio restores it exactly: the design (its strategy
/// included), where the track came from (the track is read again from it, which gives
/// the same track), what migrating the last design file did and the optimiser's settings.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Snapshot {
    pub(super) design: Design,
    pub(super) source: TrackSource,
    pub(super) migration: Option<Migration>,
    pub(super) optimiser: super::OptimiserSetup,
}

/// A state to go back (or forward) to and what the edit between did, in words.
#[derive(Debug, Clone)]
struct HistoryEntry {
    state: Snapshot,
    label: String,
}

/// The undo and redo stacks (the oldest undo entry dropped past [`HISTORY_LIMIT`]).
#[derive(Debug, Clone, Default)]
pub(super) struct History {
    undo: VecDeque<HistoryEntry>,
    redo: VecDeque<HistoryEntry>,
}

/// One of the two stacks of [`History`]; the top is the back.
#[derive(Debug, Clone, Copy)]
enum Stack {
    Undo,
    Redo,
}

impl History {
    fn stack(&mut self, which: Stack) -> &mut VecDeque<HistoryEntry> {
        match which {
            Stack::Undo => &mut self.undo,
            Stack::Redo => &mut self.redo,
        }
    }
}

impl Studio {
    pub(super) fn snapshot(&self) -> Snapshot {
        Snapshot {
            design: self.doc.design.clone(),
            source: self.doc.source.clone(),
            migration: self.session.migration.clone(),
            optimiser: self.doc.optimiser,
        }
    }

    /// Record a successful edit: `before` is the state it started from. An edit that
    /// changed nothing is not recorded; a new edit drops what could be redone.
    pub(super) fn record(&mut self, before: Snapshot, label: impl Into<String>) {
        if before == self.snapshot() {
            return;
        }
        let h = &mut self.session.history;
        h.undo.push_back(HistoryEntry {
            state: before,
            label: label.into(),
        });
        while h.undo.len() > HISTORY_LIMIT {
            h.undo.pop_front();
        }
        h.redo.clear();
    }

    /// Go to a recorded state as the edits do (rebuilt and simulated afresh, the log
    /// matched again if the track changed). On error nothing changes.
    pub(super) fn go_to(&mut self, s: Snapshot) -> Result<(), Error> {
        let track = if s.source == self.doc.source {
            self.derived.track.clone()
        } else {
            s.source.load()?
        };
        // Leaving a track (an undone or redone change of track): what was used on it is
        // kept for when it is loaded again.
        let leaving = (s.source != self.doc.source).then(|| {
            (
                self.track_key(),
                TrackMemory {
                    strategy: self.doc.design.strategy.clone(),
                    event: self.doc.design.event.clone(),
                },
            )
        });
        self.rebuild(s.design, track, s.source)?;
        if let Some((k, m)) = leaving {
            self.doc.per_track.insert(k, m);
        }
        self.session.migration = s.migration;
        self.doc.optimiser = s.optimiser;
        Ok(())
    }

    /// Undo the last edit (of the design, the strategy, the track, a drag, an applied
    /// result or calibration); returns whether there was one to undo. A drag in progress
    /// is ended (and recorded) first. The log stays.
    pub fn undo(&mut self) -> bool {
        self.travel(Stack::Undo, Stack::Redo)
    }

    /// Redo the last edit undone; returns whether there was one to redo.
    pub fn redo(&mut self) -> bool {
        self.travel(Stack::Redo, Stack::Undo)
    }

    /// Go to the state on top of `from` (ending a drag in progress first), and put the
    /// state left, with the same label, on top of `to`. Returns whether there was one; a
    /// state that no longer loads stays where it was and nothing changes.
    fn travel(&mut self, from: Stack, to: Stack) -> bool {
        self.end_drag();
        let Some(e) = self.session.history.stack(from).pop_back() else {
            return false;
        };
        let now = self.snapshot();
        if self.go_to(e.state.clone()).is_err() {
            self.session.history.stack(from).push_back(e);
            return false;
        }
        self.session.history.stack(to).push_back(HistoryEntry {
            state: now,
            label: e.label,
        });
        true
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.session.history.undo.is_empty()
    }

    /// Whether there is an undone edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.session.history.redo.is_empty()
    }

    /// What [`Studio::undo`] would revert, in words (`undo: vehicle mass 120 kg`).
    pub fn undo_label(&self) -> Option<String> {
        self.session
            .history
            .undo
            .back()
            .map(|e| format!("undo: {}", e.label))
    }

    /// What [`Studio::redo`] would do again, in words (`redo: vehicle mass 120 kg`).
    pub fn redo_label(&self) -> Option<String> {
        self.session
            .history
            .redo
            .back()
            .map(|e| format!("redo: {}", e.label))
    }
}
