//! The studio's state and every edit the page makes, as plain Rust: a design, a track
//! (with the source it came from), the simulator for them, the last lap, the drag in
//! progress and the optimiser's overlay, with the views the page shows and the edits it
//! makes. The wasm face (`src/web/`) only converts these at the edge, so all of it runs
//! and is tested natively (`tests/studio.rs`) and its string entry points can be fuzzed.
//!
//! This file holds [`Studio`], its construction, restore, accessors and `simulate`; each
//! child adds one `impl Studio` block for one part of the page, named after the page
//! module that calls it: [`history`] (undo and redo), [`editor`] (fields and components),
//! [`track`] (track loading, rules, strategy notes), [`map`] (projection, guides, bands),
//! [`sections`] (drags and section edits), [`results`] (rows, violations, traces,
//! read-out, efficiency map), [`trust`] (verdicts, baseline, stale results),
//! [`optimiser`] (results, bound report, progress, apply), [`compare`] (a baseline and
//! the design compared at their optima), [`choice`] (a study's point used in the design,
//! the optimiser's sections), [`logs`] (logged laps and calibration; [`saved_log`] the
//! log as saved), [`attempt`] (the whole attempt), [`plan`] (the driver plan to print)
//! and [`link`] (what a share link did).
//!
//! Every edit either succeeds or returns the core's error and leaves the studio as it was.

pub mod attempt;
pub mod choice;
pub mod compare;
pub mod editor;
pub mod history;
pub mod link;
pub mod logs;
pub mod map;
pub mod optimiser;
pub mod plan;
pub mod results;
pub mod saved_log;
pub mod sections;
pub mod track;
pub mod trust;

pub use crate::track::rules::TrackRules;
pub use crate::track::TrackSource;
pub use attempt::{AttemptRow, AttemptView};
pub use choice::{OptimiserSetup, StudyRunInfo};
pub use compare::{compare_at_optimum, ComparedSide, OptimumComparison};
pub use editor::{ComponentView, FieldGroup};
pub use history::HISTORY_LIMIT;
pub use link::{LinkNote, Replaced, LONG_LINK_CHARS};
pub use logs::{DebriefMarks, MapMark};
pub use map::{
    band_colour, colour_bands, nearest_position_m, MapGuide, PlanView, MAP_ARROW_EVERY_M,
    MAP_COLOURINGS, MAP_COLOURING_UNITS, MAP_MARGIN_PX, MAP_MARK_EVERY_M, MOTORING_COLOUR,
};
pub use optimiser::{
    apply_result, bound_report, bound_report_of, live_traces, progress_text, progress_text_of,
    study_summary, BoundReport, OptimiserResult,
};
pub use results::{
    fixed, violation_at_m, ResultRow, ViolationView, BREAKDOWN_TITLE, EFFICIENCY_MAP_GRID,
    LIVE_COLUMNS, TRACE_AXES,
};
pub use saved_log::SavedLog;
pub use sections::{Drag, Hit, SectionView, MIN_SECTION_M};
pub use track::{summary_text, TrackPicker};
pub use trust::{lap_verdict, LapVerdict};

use crate::design::{Design, Migration};
use crate::error::Error;
use crate::motor::EfficiencyMap;
use crate::sim::{LapResult, Simulator};
use crate::strategy::Strategy;
use crate::track::{Track, BUILTIN_TRACKS};
use history::History;
use logs::LoadedLog;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The studio: a design on a track with its simulator, the last lap, the drag in
/// progress and the optimiser's overlay.
#[derive(Debug, Clone)]
pub struct Studio {
    /// What the page saves between visits.
    doc: Document,
    /// What follows from the document, rebuilt when it changes.
    derived: Derived,
    /// The interaction around the document: nothing of it is saved.
    session: Session,
}

/// What the page saves between visits (as [`SavedState`]): the design, where the track
/// came from, what each track keeps and the logged lap's text. Everything else is derived
/// from it or transient.
#[derive(Debug, Clone)]
struct Document {
    /// The design (its strategy included).
    design: Design,
    /// Where the track came from.
    source: TrackSource,
    /// Each track's own strategy and rules, by [`crate::track::rules::track_key`].
    per_track: BTreeMap<String, TrackMemory>,
    /// The optimiser's own settings (its number of sections).
    optimiser: OptimiserSetup,
    /// The logged lap as imported (name, options, text); read and matched in
    /// [`Session::log`].
    log: Option<SavedLog>,
}

/// What follows from the document: the track read from its source, the simulator, the
/// last lap and the motor's efficiency map; rebuilt whenever the document changes.
#[derive(Debug, Clone)]
struct Derived {
    /// The track read from the document's source.
    track: Track,
    /// The simulator for the design on the track.
    sim: Simulator,
    /// The last lap simulated since the last change.
    last: Option<LapResult>,
    /// The motor's efficiency map, computed on first use.
    efficiency: Option<EfficiencyMap>,
    /// The starter put in when the design's strategy did not fit the track (see
    /// [`StarterFit`]).
    fit: Option<StarterFit>,
}

/// The starter put in when the design's strategy did not fit the track: it, why the
/// design's did not fit (in words), whether its lap finishes, and what is wrong with its
/// lap when that is not valid (in words).
#[derive(Debug, Clone)]
struct StarterFit {
    starter: Strategy,
    why: String,
    finishes: bool,
    problem: Option<String>,
}

/// The interaction around the document, never saved: the drag in progress, the undo
/// history, the optimiser's overlay and run, the baseline, the log as read and matched
/// (its text is the document's), and what opening the page did.
#[derive(Debug, Clone, Default)]
struct Session {
    /// The drag in progress.
    drag: Option<Drag>,
    /// What migrating the last loaded design file did.
    migration: Option<Migration>,
    /// The optimiser's best so far, drawn dashed over the lap.
    overlay: Option<BTreeMap<String, Vec<f64>>>,
    /// What opening the page had to fall back on.
    notes: Vec<String>,
    /// What became of the share link the page opened with.
    link: Option<LinkNote>,
    /// The logged lap read and matched, its calibration, and whether the browser stored it.
    log: Option<LoadedLog>,
    /// Undo and redo.
    history: History,
    /// The design and track an optimiser run started from (see [`Studio::begin_run`]).
    run_origin: Option<(Design, TrackSource)>,
    /// The pinned baseline.
    baseline: Option<Baseline>,
    /// The design a comparison at the optimum started from (see [`Studio::begin_compare`]).
    compare_origin: Option<Design>,
}

impl Studio {
    /// A studio over a document whose track and simulator are already built.
    fn assemble(doc: Document, track: Track, sim: Simulator) -> Studio {
        Studio {
            doc,
            derived: Derived {
                track,
                sim,
                last: None,
                efficiency: None,
                fit: None,
            },
            session: Session::default(),
        }
    }
}

/// What the studio keeps of a track when another is loaded: the strategy and the rules
/// last used on it (restored when it is loaded again).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackMemory {
    /// The strategy last used on the track.
    pub strategy: Strategy,
    /// The event rules last used on it.
    pub event: crate::design::EventRules,
}

/// A design, its strategy and its lap, pinned to compare later laps with.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// The design (its strategy included).
    pub design: Design,
    /// Where its track came from.
    pub source: TrackSource,
    /// Its lap, with the trace.
    pub result: LapResult,
}

/// What the page saves between visits (its browser storage): the design file, the
/// track's source and the logged lap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedState {
    /// The design file (JSON).
    pub design: String,
    /// Where the track came from.
    pub track: TrackSource,
    /// Each track's own strategy and rules (see [`TrackMemory`]), by track key.
    #[serde(default)]
    pub per_track: BTreeMap<String, TrackMemory>,
    /// The optimiser's own settings (see [`OptimiserSetup`]).
    #[serde(default)]
    pub optimiser: OptimiserSetup,
    /// The logged lap (its name, options and text), read and matched again on opening.
    /// Absent in states saved before logs were kept, and when it was too large to store.
    #[serde(default)]
    pub log: Option<SavedLog>,
}

/// The error of an operation that needs a lap before one was simulated.
pub(super) fn no_lap() -> Error {
    Error::NoLap
}

impl Default for Studio {
    /// The default design on the default track.
    fn default() -> Studio {
        let design = Design::default_design();
        let track = TrackSource::default_track()
            .load()
            .expect("the default track is built in and valid (checked by tests)");
        let sim = Simulator::new(&design, &track)
            .expect("the default design runs on the default track (checked by tests)");
        let doc = Document {
            design,
            source: TrackSource::default_track(),
            per_track: BTreeMap::new(),
            optimiser: OptimiserSetup::default(),
            log: None,
        };
        Studio::assemble(doc, track, sim)
    }
}

impl Studio {
    /// A studio for a design file (migrated if older) on its built-in track, or on the
    /// default track if the design names a file the studio has not loaded.
    pub fn new(design_json: &str) -> Result<Studio, Error> {
        let (design, migration) = Design::from_json_migrating(design_json)?;
        let source = if BUILTIN_TRACKS.iter().any(|(n, _)| *n == design.track) {
            TrackSource {
                name: design.track.clone(),
                text: String::new(),
            }
        } else {
            TrackSource::default_track()
        };
        let track = source.load()?;
        let sim = Simulator::new(&design, &track)?;
        let doc = Document {
            design,
            source,
            per_track: BTreeMap::new(),
            optimiser: OptimiserSetup::default(),
            log: None,
        };
        let mut s = Studio::assemble(doc, track, sim);
        s.session.migration = migration;
        Ok(s)
    }

    /// The studio as the page last left it: its saved design and track, each falling
    /// back to the default when it no longer loads (a strategy that does not fit the
    /// track is replaced by a starter). Never fails; the notes say what fell back.
    pub fn restore(design_json: &str, track: &TrackSource) -> (Studio, Vec<String>) {
        let mut notes = Vec::new();
        let mut s = match Studio::new(design_json) {
            Ok(s) => s,
            Err(e) => {
                notes.push(format!(
                    "saved design not usable ({e}); the default design is loaded"
                ));
                Studio::default()
            }
        };
        if *track != s.doc.source {
            if let Err(e) = s.load_track(track.clone(), false) {
                notes.push(format!(
                    "saved track `{}` not usable ({e}); the default track is loaded",
                    track.name
                ));
                if let Err(e) = s.load_track(TrackSource::default_track(), false) {
                    notes.push(format!("default track: {e}"));
                }
            }
        }
        // Opening is not an edit: nothing to undo yet.
        s.session.history = History::default();
        (s, notes)
    }

    /// The studio a page opens with: the design and track of a share link's fragment
    /// (see [`crate::share`]) when it carries a usable design, else the saved state (as
    /// [`SavedState`] JSON, see [`Studio::saved_state`]), else the defaults. Never fails;
    /// what fell back is in [`Studio::notes`], what became of the link in
    /// [`Studio::link_note`] (a cut or garbled link keeps the saved work).
    pub fn open(share_fragment: &str, saved_state_json: Option<&str>) -> Studio {
        let mut notes = Vec::new();
        let mut link = None;
        match crate::share::decode(share_fragment) {
            Ok(Some(shared)) => match Studio::new(&shared.design_json) {
                Ok(_) => {
                    let (mut s, mut more) = Studio::restore(&shared.design_json, &shared.track);
                    // The work this browser had stays one Undo away, and its log stays.
                    let saved =
                        saved_state_json.and_then(|t| serde_json::from_str::<SavedState>(t).ok());
                    let replaced = match saved {
                        None => link::Replaced::Nothing,
                        Some(saved) => {
                            let (before, lost) = Studio::restore(&saved.design, &saved.track);
                            if lost.is_empty() {
                                s.record(before.snapshot(), "open the share link");
                            }
                            if let Some(l) = saved.log {
                                s.restore_log(l, &mut more);
                            }
                            if s.can_undo() {
                                link::Replaced::Undoable
                            } else if lost.is_empty() {
                                // The same work as the link's: nothing was replaced.
                                link::Replaced::Nothing
                            } else {
                                link::Replaced::Lost
                            }
                        }
                    };
                    let track_note = (s.doc.source != shared.track).then(|| more.join("; "));
                    // A design-only link names a track file the page does not have.
                    let design_only = (shared.track.text.is_empty()
                        && !BUILTIN_TRACKS.iter().any(|(n, _)| *n == shared.track.name))
                    .then_some(shared.track.name.as_str());
                    s.session.link = Some(LinkNote::loaded(
                        &s.doc.source,
                        track_note.as_deref(),
                        replaced,
                        design_only,
                    ));
                    s.session.notes = more;
                    return s;
                }
                Err(e) => {
                    let why = format!("its design is not usable ({e})");
                    notes.push(format!("share link not usable: {why}"));
                    link = Some(LinkNote::refused(&why));
                }
            },
            Ok(None) => {}
            Err(e) => {
                notes.push(format!("share link not usable: {e}"));
                link = Some(LinkNote::refused(&e.to_string()));
            }
        }
        let saved = saved_state_json.and_then(|t| match serde_json::from_str::<SavedState>(t) {
            Ok(s) => Some(s),
            Err(e) => {
                notes.push(format!(
                    "saved state not readable ({e}); the defaults are loaded"
                ));
                None
            }
        });
        let (mut s, more) = match saved {
            Some(saved) => {
                let (mut s, mut more) = Studio::restore(&saved.design, &saved.track);
                s.doc.per_track = saved.per_track;
                s.doc.optimiser = saved.optimiser;
                if let Some(l) = saved.log {
                    s.restore_log(l, &mut more);
                }
                (s, more)
            }
            None => (Studio::default(), Vec::new()),
        };
        notes.extend(more);
        s.session.notes = notes;
        s.session.link = link;
        s
    }

    /// What became of the share link the page was opened with (None without one).
    pub fn link_note(&self) -> Option<&LinkNote> {
        self.session.link.as_ref()
    }

    /// What [`Studio::open`] had to fall back on, in words (empty when all loaded).
    pub fn notes(&self) -> &[String] {
        &self.session.notes
    }

    /// What the page saves ([`SavedState`] as JSON), the log included.
    pub fn saved_state(&self) -> String {
        self.saved_state_json(true)
    }

    /// [`Studio::saved_state`] without the log: what the page saves when the log does not
    /// fit the browser's storage.
    pub fn saved_state_without_log(&self) -> String {
        self.saved_state_json(false)
    }

    fn saved_state_json(&self, with_log: bool) -> String {
        let mut v = serde_json::json!({
            "design": self.design_json(),
            "track": self.doc.source,
            "per_track": self.doc.per_track,
            "optimiser": self.doc.optimiser,
        });
        if let (true, Some(l), Some(o)) = (with_log, &self.doc.log, v.as_object_mut()) {
            o.insert(
                "log".into(),
                serde_json::to_value(l).unwrap_or(serde_json::Value::Null),
            );
        }
        v.to_string()
    }

    /// Rebuild for a design and track; a strategy that does not fit the track is replaced
    /// by a starter ([`trust::finishing_starter`]). On error nothing changes.
    pub(super) fn rebuild(
        &mut self,
        mut design: Design,
        track: Track,
        source: TrackSource,
    ) -> Result<(), Error> {
        let mut sim = Simulator::new(&design, &track)?;
        let fit = match sim.check_strategy(&design.strategy) {
            Ok(()) => None,
            Err(e) => {
                let (starter, finishes) = trust::finishing_starter(&mut sim);
                let lap = sim.simulate(&starter, false);
                let problem = (!trust::lap_verdict(&lap).valid).then(|| trust::problem_text(&lap));
                design.strategy = starter;
                Some(StarterFit {
                    starter: design.strategy.clone(),
                    why: e.to_string(),
                    finishes,
                    problem,
                })
            }
        };
        let track_changed = source != self.doc.source;
        // The same track from another source (a built-in's own file imported) keeps its
        // note: the starter is still the one put in, and still not optimised.
        if fit.is_some() || source.key() != self.doc.source.key() {
            self.derived.fit = fit;
        }
        self.doc.design = design;
        self.derived.track = track;
        self.doc.source = source;
        self.derived.sim = sim;
        self.derived.last = None;
        self.session.drag = None;
        self.derived.efficiency = None;
        // A loaded log stays through any change; it is matched again only when the track
        // changed, and a fit made for another design no longer describes this one.
        if track_changed {
            self.rematch_log();
        } else if let Some(l) = self.session.log.as_mut() {
            l.calibration = None;
        }
        Ok(())
    }

    fn set_design(&mut self, design: Design) -> Result<(), Error> {
        let (t, s) = (self.derived.track.clone(), self.doc.source.clone());
        self.rebuild(design, t, s)
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.doc.design
    }

    /// The design file (JSON).
    pub fn design_json(&self) -> String {
        self.doc.design.to_json()
    }

    /// The track.
    pub fn track(&self) -> &Track {
        &self.derived.track
    }

    /// Where the track came from.
    pub fn track_source(&self) -> &TrackSource {
        &self.doc.source
    }

    /// The simulator for the design on the track.
    pub fn simulator(&self) -> &Simulator {
        &self.derived.sim
    }

    /// The last lap simulated since the last change of design or track.
    pub fn last_lap(&self) -> Option<&LapResult> {
        self.derived.last.as_ref()
    }

    /// What migrating the last loaded design file did, if it was older.
    pub fn migration(&self) -> Option<&Migration> {
        self.session.migration.as_ref()
    }

    /// Simulate the lap with its trace and keep it as the last lap.
    pub fn simulate(&mut self) -> &LapResult {
        let r = self.derived.sim.simulate(&self.doc.design.strategy, true);
        self.derived.last.insert(r)
    }

    /// For the browser benchmark: simulate the lap `n` times (with or without its trace);
    /// returns the total hydrogen, J (so the work cannot be skipped).
    pub fn bench_laps(&mut self, n: u32, trace: bool) -> f64 {
        (0..n)
            .map(|_| {
                self.derived
                    .sim
                    .simulate(&self.doc.design.strategy, trace)
                    .energy_j
                    .hydrogen
            })
            .sum()
    }

    /// The design and track (an imported track's file too) as a share link's fragment,
    /// compressed (see [`crate::share::encode`]).
    pub fn share_fragment(&self) -> String {
        crate::share::encode(&self.design_json(), &self.doc.source)
    }

    /// What the page says after "Copy link" (see [`link::copy_note`]).
    pub fn share_copy_note(&self, link_chars: usize, copied: bool) -> String {
        link::copy_note(&self.doc.source, link_chars, copied)
    }

    /// A share link's fragment with the design alone: the track by its built-in name
    /// (also for an imported file that is a built-in track's), else by the file's name
    /// only (whoever opens it imports the file; see [`link::design_only_note`]).
    pub fn share_fragment_design_only(&self) -> String {
        let key = self.track_key();
        let name = if key.starts_with("file:") {
            self.doc.source.name.clone()
        } else {
            key
        };
        crate::share::encode(
            &self.design_json(),
            &TrackSource {
                name,
                text: String::new(),
            },
        )
    }

    /// What the page says after "Copy a link to the design alone" (see
    /// [`link::design_only_note`]).
    pub fn share_design_only_note(&self, link_chars: usize, copied: bool) -> String {
        link::design_only_note(&self.doc.source, link_chars, copied)
    }
}
