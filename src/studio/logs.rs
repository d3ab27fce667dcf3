//! Logged laps in the page (`www/logs.js`): a log imported (with the options the file does
//! not say: a speed unit, a wheel circumference) and matched onto the track, kept with the
//! studio's saved state so it comes back after a reload, its overlay on the traces, the
//! comparison with the simulated lap, and the coast-down calibration and its use in the
//! design.

use super::saved_log::SavedLog;
use super::Studio;
use crate::calibrate::{self, Calibration, CalibrationError, CalibrationOptions, Fixed};
use crate::log::{
    difference_text, match_onto, match_report_text, speed_difference, Log, LogError, LogSummary,
    MatchReport, MatchedLog, Overlay, OverlayOptions, ReadOptions, SpeedDifference,
};

/// What the driver did on one logged lap, for the map and the traces
/// ([`Studio::debrief_marks`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DebriefMarks {
    /// The lap, counted from 1.
    pub lap: usize,
    /// The lap in words, with its number.
    pub words: String,
    /// Each thing the words name, at its place.
    pub marks: Vec<MapMark>,
}

/// A debrief mark on the map: its words, the track node where it happened and the node
/// where the plan has it (a switch's).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MapMark {
    /// In words: "motor on 29 m late", "3.0 A more".
    pub label: String,
    /// Where it happened, m, and its track node.
    pub position_m: f64,
    /// See [`MapMark::position_m`].
    pub node: usize,
    /// The plan's place, m, and its node (a switch's; none for a current).
    pub plan_m: Option<f64>,
    /// See [`MapMark::plan_m`].
    pub plan_node: Option<usize>,
}

/// A logged lap held by the studio (its text, name and options are in the document: see
/// [`SavedLog`]): the parsed log, its match onto the current track (or why it does not
/// match it), the last coast-down fit on it, and whether the browser could store it.
#[derive(Debug, Clone)]
pub(super) struct LoadedLog {
    pub(super) log: Log,
    pub(super) matched: Result<MatchedLog, LogError>,
    pub(super) calibration: Option<Calibration>,
    pub(super) storage: LogStorage,
}

/// What became of the log when the page last saved its state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(super) enum LogStorage {
    /// Saved with the state (or not tried yet).
    #[default]
    Stored,
    /// Too large: the state was saved without it.
    TooLarge,
    /// The browser keeps nothing for the page (storage off or full).
    Unavailable,
}

/// Logged laps: import, match, overlay, compare and calibrate (docs/model.md, "Logged laps
/// and calibration"). The log stays through design changes and is matched again when the
/// track changes; a log that does not parse, or does not lie on the track, is refused and
/// the previous one stays.
impl Studio {
    /// Import a log from its text (CSV, GPX or RaceChrono, recognised from the content),
    /// named `name`, and match it onto the track; returns the match report. On error (a
    /// line that cannot be read, or a log that is not on this track) the previous log
    /// stays.
    pub fn set_log_text(&mut self, name: &str, text: &str) -> Result<&MatchReport, LogError> {
        self.set_log_text_with(name, text, &ReadOptions::default())
    }

    /// [`Studio::set_log_text`] with what the file does not say (a speed unit, a wheel
    /// circumference: [`ReadOptions`]).
    pub fn set_log_text_with(
        &mut self,
        name: &str,
        text: &str,
        opts: &ReadOptions,
    ) -> Result<&MatchReport, LogError> {
        let log = Log::from_text_with(name, text, opts)?;
        let matched = match_onto(&log, &self.derived.track, &self.doc.source)?;
        self.doc.log = Some(SavedLog::new(name, text, *opts));
        let loaded = self.session.log.insert(LoadedLog {
            log,
            matched: Ok(matched),
            calibration: None,
            storage: LogStorage::Stored,
        });
        match &loaded.matched {
            Ok(m) => Ok(&m.report),
            Err(e) => Err(e.clone()),
        }
    }

    /// Make a track from a logged lap and load both (the page's "Make a track from this
    /// log"): the log read with `opts`, one lap of its positions made into a closed track
    /// ([`crate::track::from_log::track_from_log`]: the lap from its lap numbers or its line
    /// crossings, the most complete one), loaded as an imported track named after the log
    /// (the strategy and rules follow it, one edit to undo), then the log matched onto it.
    /// Returns what was made, in words (the track's report, then the match's). On error
    /// (no position in the log, too few samples, no lap) nothing changes.
    pub fn make_track_from_log(
        &mut self,
        name: &str,
        text: &str,
        opts: &ReadOptions,
    ) -> Result<String, crate::error::Error> {
        use crate::track::from_log::{report_text, track_from_log, FromLogOptions};
        let log = Log::from_text_with(name, text, opts)?;
        let stem = name.rsplit_once('.').map_or(name, |(s, _)| s);
        let made = track_from_log(
            stem,
            &log.lap_points(),
            Some(text),
            &FromLogOptions::default(),
        )?;
        let file = format!("{stem}.csv");
        self.set_track_source(crate::track::TrackSource::from_bytes(
            &file,
            made.text.as_bytes(),
        ))?;
        let mut words = report_text(&made.report);
        match self.set_log_text_with(name, text, opts) {
            Ok(r) => {
                words.push('\n');
                words.push_str(&match_report_text(r));
            }
            Err(e) => words.push_str(&format!(
                "\nthe log does not match the track made from it: {e}"
            )),
        }
        Ok(words)
    }

    /// Read the loaded log again with other options (a speed unit chosen, a circumference
    /// given); on error the log stays as it was. Without a log, nothing to do.
    pub fn set_log_options(&mut self, opts: &ReadOptions) -> Result<(), LogError> {
        let Some(l) = self.doc.log.as_ref() else {
            return Ok(());
        };
        let (name, text) = (
            l.name.clone(),
            l.text().map_err(|why| LogError::BadRow {
                line: 0,
                message: format!("the saved log {why}; import it again"),
            })?,
        );
        self.set_log_text_with(&name, &text, opts).map(|_| ())
    }

    /// The options the loaded log was read with (the defaults without a log).
    pub fn log_options(&self) -> ReadOptions {
        self.doc
            .log
            .as_ref()
            .map_or_else(ReadOptions::default, |l| l.options)
    }

    /// The log as the page saves it (name, options, text packed when long).
    pub fn saved_log(&self) -> Option<&SavedLog> {
        self.doc.log.as_ref()
    }

    /// Say what became of the log when the page saved its state: `stored`, else whether
    /// the browser's storage works at all (`false`: it keeps nothing for the page). The
    /// log's text says it, until the next import.
    pub fn mark_log_stored(&mut self, stored: bool, storage_available: bool) {
        if let Some(l) = self.session.log.as_mut() {
            l.storage = match (stored, storage_available) {
                (true, _) => LogStorage::Stored,
                (false, true) => LogStorage::TooLarge,
                (false, false) => LogStorage::Unavailable,
            };
        }
    }

    /// The log back from a saved state: read and matched again (see [`Studio::open`]).
    /// A log that no longer reads is dropped and `notes` says why; one that reads but is
    /// not on this track stays, saying so.
    pub(super) fn restore_log(&mut self, saved: SavedLog, notes: &mut Vec<String>) {
        let text = match saved.text() {
            Ok(t) => t,
            Err(why) => {
                notes.push(format!("saved log `{}` not restored: {why}", saved.name));
                return;
            }
        };
        match Log::from_text_with(&saved.name, &text, &saved.options) {
            Ok(log) => {
                let matched = match_onto(&log, &self.derived.track, &self.doc.source);
                self.doc.log = Some(saved);
                self.session.log = Some(LoadedLog {
                    log,
                    matched,
                    calibration: None,
                    storage: LogStorage::Stored,
                });
            }
            Err(e) => notes.push(format!("saved log `{}` not restored: {e}", saved.name)),
        }
    }

    /// Forget the log.
    pub fn clear_log(&mut self) {
        self.session.log = None;
        self.doc.log = None;
    }

    /// Whether a log is loaded (matched onto this track or not).
    pub fn has_log(&self) -> bool {
        self.session.log.is_some()
    }

    pub(super) fn rematch_log(&mut self) {
        if let Some(l) = self.session.log.as_mut() {
            l.matched = match_onto(&l.log, &self.derived.track, &self.doc.source);
            l.calibration = None;
        }
    }

    /// What the log's import produced.
    pub fn log_summary(&self) -> Option<LogSummary> {
        self.session.log.as_ref().map(|l| l.log.summary())
    }

    /// The loaded log matched onto this track: `None` without a log, the reason when it
    /// does not lie on this track (after a change of track).
    pub fn matched_log(&self) -> Option<Result<&MatchedLog, &LogError>> {
        self.session.log.as_ref().map(|l| l.matched.as_ref())
    }

    /// The match report of the loaded log on this track.
    pub fn log_report(&self) -> Option<&MatchReport> {
        match self.matched_log() {
            Some(Ok(m)) => Some(&m.report),
            _ => None,
        }
    }

    /// The loaded log in words for the page: its match report on this track, the import's
    /// notes, or why it does not lie on this track. Empty without a log.
    pub fn log_text(&self) -> String {
        let Some(l) = self.session.log.as_ref() else {
            return String::new();
        };
        let mut s = match &l.matched {
            Ok(m) => match_report_text(&m.report),
            Err(e) => format!(
                "log {}: {} samples read; not on this track: {e}",
                l.log.name,
                l.log.samples.len()
            ),
        };
        // The import's notes say what was skipped (each reader notes its skipped rows
        // once, in its own words).
        for n in &l.log.notes {
            s.push_str("\nnote: ");
            s.push_str(n);
        }
        match l.storage {
            LogStorage::Stored => {}
            LogStorage::TooLarge => s.push_str(&format!(
                "\nnot kept in this browser: at {:.1} MB as saved the log is too large for its storage, so it will not come back after a reload (the design and the track do); import it again then",
                self.doc.log.as_ref().map_or(0, SavedLog::stored_chars) as f64 / 1.0e6
            )),
            LogStorage::Unavailable => s.push_str(
                "\nnot kept in this browser: it keeps nothing for this page (its storage is off or full), so the log will not come back after a reload",
            ),
        }
        s
    }

    /// The logged lap overlaid ([`MatchedLog::best_lap`]) resampled onto the last lap's
    /// positions. `None` without a lap, a log, or a match on this track.
    pub fn log_overlay(&self) -> Option<Overlay> {
        let Some(Ok(m)) = self.matched_log() else {
            return None;
        };
        let lap = m.best_lap()?;
        let x = self.trace().ok()?.column("position_m")?;
        Some(m.overlay(lap, x, &OverlayOptions::default()))
    }

    /// What the driver did on the logged lap the traces show, against the plan
    /// ([`crate::plan::debrief()`]): the lap's words and each thing named at its place, for the
    /// map. `None` without a matched log, or when it cannot be read against the plan (no
    /// current: the plan sheet says why).
    pub fn debrief_marks(&self) -> Option<DebriefMarks> {
        let Some(Ok(m)) = self.matched_log() else {
            return None;
        };
        let track = &self.derived.track;
        let db = crate::plan::debrief(&self.doc.design, track, m).ok()?;
        let shown = m.best_lap().map(|l| l + 1);
        let l = db
            .laps
            .iter()
            .find(|l| Some(l.lap) == shown)
            .or_else(|| db.laps.first())?;
        Some(DebriefMarks {
            lap: l.lap,
            words: format!("What the driver did against the plan, {}", l.words),
            marks: l
                .marks()
                .into_iter()
                .map(|m| MapMark {
                    node: track.node_at(m.position_m),
                    plan_node: m.plan_m.map(|p| track.node_at(p)),
                    label: m.label,
                    position_m: m.position_m,
                    plan_m: m.plan_m,
                })
                .collect(),
        })
    }

    /// How the logged lap's speed compares with the last lap's (see [`speed_difference`]).
    pub fn log_difference(&self) -> Option<SpeedDifference> {
        let o = self.log_overlay()?;
        let v = self.trace().ok()?.column("speed_kmh")?;
        speed_difference(o.lap, &o.position_m, v, &o.speed_kmh)
    }

    /// The comparison in words (for the page under the traces; see [`difference_text`]),
    /// the stretch where they differ most marked on the map. Empty when there is none.
    pub fn log_difference_text(&self) -> String {
        self.log_difference()
            .map(|d| format!("{}, marked on the map", difference_text(&d)))
            .unwrap_or_default()
    }

    /// Fit C_rr and C_D·A to the loaded log's coast-downs on this track, for this design
    /// (see [`calibrate::calibrate`]); `ranges_m` are coasting ranges in metres along the
    /// lap (empty: found from the log's motor channel); `fix` holds one coefficient at the
    /// design's value. The fit is kept until the design or the track changes.
    pub fn calibrate(
        &mut self,
        ranges_m: Vec<[f64; 2]>,
        fit_coast_mass: bool,
        fix: Option<Fixed>,
    ) -> Result<&Calibration, CalibrationError> {
        let opts = CalibrationOptions {
            ranges_m,
            fit_coast_mass,
            fix,
            ..CalibrationOptions::default()
        };
        let Some(l) = self.session.log.as_mut() else {
            return Err(CalibrationError::Design(
                "no log loaded: import a logged lap first".into(),
            ));
        };
        let m = l
            .matched
            .as_ref()
            .map_err(|e| CalibrationError::Design(format!("the log is not on this track: {e}")))?;
        let c = calibrate::calibrate(&self.doc.design, &self.derived.track, m, &opts)?;
        Ok(l.calibration.insert(c))
    }

    /// The last fit, while it holds (same design and track).
    pub fn calibration(&self) -> Option<&Calibration> {
        self.session
            .log
            .as_ref()
            .and_then(|l| l.calibration.as_ref())
    }

    /// Use the fitted values in the design ([`calibrate::calibrated_design`]: C_rr, C_D
    /// and, if fitted, the wheel inertia, each with the provenance "calibrated from LOG
    /// on DATE"). `date` is given by the caller (the core has no clock), as YYYY-MM-DD.
    /// On error the design stays.
    pub fn use_calibration(&mut self, date: &str) -> Result<(), CalibrationError> {
        let (Some(l), Some(c)) = (self.session.log.as_ref(), self.calibration()) else {
            return Err(CalibrationError::Design(
                "no calibration to use: run the fit first".into(),
            ));
        };
        let d = calibrate::calibrated_design(&self.doc.design, c, &l.log.name, date)?;
        let before = self.snapshot();
        self.set_design(d)
            .map_err(|e| CalibrationError::Design(e.to_string()))?;
        self.session.migration = None;
        self.record(before, "use calibration");
        Ok(())
    }
}
