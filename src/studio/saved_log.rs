//! The logged lap as the page saves it between visits ([`SavedLog`]): its name, the
//! options it was read with, and its text: as it is when small, compressed (zlib, then
//! base64) when larger than [`PACK_ABOVE_BYTES`], so that the browser's few megabytes of
//! storage hold a long session's log. Restoring reads and matches it again.

use crate::log::ReadOptions;
use base64::engine::general_purpose::STANDARD;
use base64::Engine as _;
use serde::{Deserialize, Serialize};

/// Texts longer than this are saved compressed, bytes.
pub const PACK_ABOVE_BYTES: usize = 64 << 10;

/// The most bytes a saved log may unpack to (a log longer than this is not one this studio
/// saved).
pub const MAX_UNPACKED_BYTES: usize = 64 << 20;

/// The zlib level (miniz_oxide's 0–10): 6 packs a megabyte of CSV in tens of milliseconds.
const LEVEL: u8 = 6;

/// A logged lap as saved with the studio's state (JSON keys final).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedLog {
    /// The log's name (its file name).
    pub name: String,
    /// Its text, when saved as it is (empty when packed).
    #[serde(default)]
    pub text: String,
    /// Its text compressed (zlib, base64), when saved so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub packed: Option<String>,
    /// What it was read with.
    #[serde(default)]
    pub options: ReadOptions,
}

impl SavedLog {
    /// A log's name, text and options as saved: the text compressed when longer than
    /// [`PACK_ABOVE_BYTES`].
    pub fn new(name: &str, text: &str, options: ReadOptions) -> SavedLog {
        let packed = (text.len() > PACK_ABOVE_BYTES).then(|| {
            STANDARD.encode(miniz_oxide::deflate::compress_to_vec_zlib(
                text.as_bytes(),
                LEVEL,
            ))
        });
        SavedLog {
            name: name.into(),
            text: if packed.is_some() {
                String::new()
            } else {
                text.into()
            },
            packed,
            options,
        }
    }

    /// Its text, unpacked when it was saved compressed; why not, in words, when that fails.
    pub fn text(&self) -> Result<String, String> {
        let Some(p) = &self.packed else {
            return Ok(self.text.clone());
        };
        let bytes = STANDARD
            .decode(p)
            .map_err(|_| "its saved text is damaged (not base64)".to_string())?;
        let raw =
            miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(&bytes, MAX_UNPACKED_BYTES)
                .map_err(|_| "its saved text is damaged (it does not unpack)".to_string())?;
        String::from_utf8(raw).map_err(|_| "its saved text is not UTF-8".to_string())
    }

    /// Characters it takes in the saved state (what the browser's storage counts).
    pub fn stored_chars(&self) -> usize {
        self.text.len() + self.packed.as_ref().map_or(0, String::len) + self.name.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_log_is_packed_and_comes_back_whole() {
        let small = SavedLog::new("a.csv", "t,v\n1,2\n", ReadOptions::default());
        assert!(small.packed.is_none());
        assert_eq!(small.text().unwrap(), "t,v\n1,2\n");
        let long: String = (0..20_000)
            .map(|k| format!("{k},{:.3}\n", (k as f64 * 0.37).sin()))
            .collect();
        let saved = SavedLog::new("b.csv", &long, ReadOptions::default());
        assert!(saved.text.is_empty());
        assert!(saved.stored_chars() < long.len() / 2);
        assert_eq!(saved.text().unwrap(), long);
        let mut bad = saved.clone();
        bad.packed = Some("not base64!".into());
        assert!(bad.text().is_err());
    }
}
