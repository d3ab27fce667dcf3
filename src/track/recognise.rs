//! Which reader a track file's text goes to, recognised from its content (the XML prolog
//! for GPX, else the first line that is neither blank nor a comment): the organisers'
//! layout, the native CSV, the segment table, OpenLAP's segment table, or any table
//! whose header names a position. The command line and the page both come through here.

use super::{gpx, native, openlap, segments, shell, table, text, RawTrack};
use crate::error::TrackError;

/// The raw samples of a track file's text, by the reader its content calls for.
pub(crate) fn raw_from_text(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let text = text::strip_bom(text);
    let first = text::first_content_line(text);
    if first.is_empty() {
        return Err(TrackError::Empty { min_rows: 4 });
    }
    if first.starts_with("<?xml") || first.starts_with("<gpx") {
        return gpx::read(name, text);
    }
    let lower = first.to_ascii_lowercase();
    let comma_separated = !first.contains(['\t', ';']);
    let first_hash = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    // The fixed layouts keep their own readers (and their figures) when written as they
    // are specified: comma-separated, `#` comments only.
    let fixed = comma_separated && first_hash == first;
    if fixed && lower.starts_with("distance from lap line") {
        shell::read(name, text)
    } else if fixed && lower.starts_with("distance_m") {
        native::read(name, text)
    } else if openlap::looks_like(first) {
        openlap::read(name, text)
    } else if fixed && lower.starts_with("type") {
        segments::read(name, text)
    } else if table::looks_like(first) {
        table::read(name, text)
    } else {
        Err(TrackError::UnknownFormat {
            header: first.chars().take(120).collect(),
        })
    }
}
