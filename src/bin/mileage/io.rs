//! Files in and out: reading a design, a track (a built-in name or a file, relative
//! paths also tried from the design's folder) and any text; writing files and JSON. Every
//! error is a message naming the file.

use crate::args::Common;
use mileage_studio::design::{Design, DEFAULT_DESIGN_JSON};
use mileage_studio::track::{Track, TrackOptions, BUILTIN_TRACKS};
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
    let tr = load_track(common.track.as_deref().unwrap_or(&d.track), base.as_deref())?;
    Ok((d, tr))
}

/// A built-in track name, or a file (relative paths from `base`).
pub fn load_track(spec: &str, base: Option<&Path>) -> Result<Track, String> {
    if BUILTIN_TRACKS.iter().any(|(n, _)| *n == spec) {
        return Track::builtin(spec).map_err(|e| e.to_string());
    }
    let mut p = PathBuf::from(spec);
    if p.is_relative() && !p.exists() {
        if let Some(b) = base {
            p = b.join(spec);
        }
    }
    let text = read(&p)?;
    let name = p
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(spec)
        .to_string();
    Track::from_text(&name, &text, &TrackOptions::default())
        .map_err(|e| format!("{}: {e}", p.display()))
}
