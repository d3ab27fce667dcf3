//! Files in and out: reading a design, a track (a built-in name or a file, relative
//! paths also tried from the design's folder) and any text; writing files and JSON. Every
//! error is a message naming the file.

use crate::args::Common;
use mileage_studio::design::{Design, DEFAULT_DESIGN_JSON};
use mileage_studio::log::{match_onto, Log, MatchedLog, ReadOptions};
use mileage_studio::track::{rules, Track, TrackOptions, TrackSource, BUILTIN_TRACKS};
use std::path::{Path, PathBuf};

/// The text of a file.
pub fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
}

/// Write `text` to a file.
pub fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Print a value as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<(), String> {
    println!(
        "{}",
        serde_json::to_string_pretty(value).map_err(|e| e.to_string())?
    );
    Ok(())
}

/// The design (the file given, or the shipped seed design) and its track (`--track`, or
/// the design's own, relative to the design's folder).
pub fn load_design(common: &Common) -> Result<(Design, Track), String> {
    load_design_source(common).map(|(d, t, _)| (d, t))
}

/// [`load_design`] with where the track came from (for placing a log on it).
pub fn load_design_source(common: &Common) -> Result<(Design, Track, TrackSource), String> {
    let (d, base) = match &common.design {
        Some(p) => (
            Design::from_json(&read(p)?).map_err(|e| format!("{}: {e}", p.display()))?,
            p.parent().map(Path::to_path_buf),
        ),
        None => (
            Design::from_json(DEFAULT_DESIGN_JSON).map_err(|e| e.to_string())?,
            None,
        ),
    };
    let (tr, src) =
        load_track_source(common.track.as_deref().unwrap_or(&d.track), base.as_deref())?;
    // As in the page: a design moved to another track takes that track's own rules where
    // they are known (lap-time limit, laps, stops), and says so.
    let mut d = d;
    let (old_key, new_key) = (rules::track_key(&d.track, ""), src.key());
    if common.track.is_some() {
        if let Some((event, k)) = rules::rules_on_move(&d.event, &old_key, &new_key) {
            d.event = event;
            eprintln!(
                "rules of {new_key}: lap-time limit {} s, {} laps ({})",
                k.lap_time_limit_s, k.laps, k.source
            );
        }
    }
    Ok((d, tr, src))
}

/// A built-in track name, or a file (relative paths from `base`).
pub fn load_track(spec: &str, base: Option<&Path>) -> Result<Track, String> {
    load_track_source(spec, base).map(|(t, _)| t)
}

/// [`load_track`] with its source: the built-in name, or the file's name and text.
pub fn load_track_source(spec: &str, base: Option<&Path>) -> Result<(Track, TrackSource), String> {
    if BUILTIN_TRACKS.iter().any(|(n, _)| *n == spec) {
        let t = Track::builtin(spec).map_err(|e| e.to_string())?;
        let src = TrackSource {
            name: spec.into(),
            text: String::new(),
        };
        return Ok((t, src));
    }
    let mut p = PathBuf::from(spec);
    if p.is_relative() && !p.exists() {
        if let Some(b) = base {
            p = b.join(spec);
        }
    }
    // Bytes, not text: an Excel workbook is read too (kept in the source as a data URL).
    let bytes = std::fs::read(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    let name = p
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(spec)
        .to_string();
    let src = TrackSource::from_bytes(&name, &bytes);
    let t = Track::from_text(&name, &src.text, &TrackOptions::default())
        .map_err(|e| format!("{}: {e}", p.display()))?;
    Ok((t, src))
}

/// A log file read (with what the file does not say, `opts`) and matched onto a track (the
/// track's geographic frame from its source); errors name the file and say which line and
/// why.
pub fn load_log(
    path: &Path,
    track: &Track,
    source: &TrackSource,
    opts: &ReadOptions,
) -> Result<(Log, MatchedLog), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let log = Log::from_bytes_with(&file_name(path), &bytes, opts)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let m = match_onto(&log, track, source).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((log, m))
}

/// A path's file name (for provenance and messages), or the whole path.
pub fn file_name(path: &Path) -> String {
    path.file_name()
        .and_then(|s| s.to_str())
        .map_or_else(|| path.display().to_string(), str::to_string)
}
