//! Where a track came from: a built-in name or an imported file's name and text. This is
//! what the page saves, what a share link carries and what the optimiser's worker is
//! given; loading it gives the same track again.

use super::{rules, Track, TrackOptions, BUILTIN_TRACKS, DEFAULT_TRACK};
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// Where the track came from: a built-in name (`text` empty) or an imported file's name
/// and text. This is what the page saves and what the optimiser's worker is given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackSource {
    /// A built-in track's name, or the imported file's name.
    pub name: String,
    /// The imported file's text; empty for a built-in track.
    pub text: String,
}

impl TrackSource {
    /// The default built-in track.
    pub fn default_track() -> TrackSource {
        TrackSource {
            name: DEFAULT_TRACK.to_string(),
            text: String::new(),
        }
    }

    /// The source of an imported file's bytes: its text (decoded from UTF-8, UTF-16 or
    /// Latin-1), or, for an Excel workbook, the workbook as a data URL of its bytes (see
    /// [`super::bytes::data_url`]), so what the user imported is kept whole.
    pub fn from_bytes(name: &str, bytes: &[u8]) -> TrackSource {
        let text = if super::bytes::is_zip(bytes) {
            super::bytes::data_url(bytes)
        } else {
            super::bytes::decode_text(bytes)
        };
        TrackSource {
            name: name.into(),
            text,
        }
    }

    /// Read the track: the built-in by name when `text` is empty, else the file's text.
    pub fn load(&self) -> Result<Track, Error> {
        Ok(if self.text.is_empty() {
            Track::builtin(&self.name)?
        } else {
            Track::from_text(&self.name, &self.text, &TrackOptions::default())?
        })
    }

    /// The key this track's strategy and rules are kept under (see [`rules::track_key`]).
    pub fn key(&self) -> String {
        rules::track_key(&self.name, &self.text)
    }

    /// The track file's text: the imported file's, or the built-in track's own.
    pub fn file_text(&self) -> &str {
        if self.text.is_empty() {
            BUILTIN_TRACKS
                .iter()
                .find(|(n, _)| *n == self.name)
                .map_or("", |(_, t)| *t)
        } else {
            &self.text
        }
    }
}
