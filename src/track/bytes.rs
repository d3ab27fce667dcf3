//! A track file as bytes (a file picked in the page, read by the command line): an Excel
//! workbook (a zip archive) goes to [`super::xlsx`], text in UTF-8, UTF-16 (with its
//! byte-order mark) or, failing those, Latin-1 to the text readers. A workbook is kept
//! (saved by the page, carried by a share link, given to the optimiser's worker) as a data
//! URL of its bytes in base64, [`data_url`], which [`super::Track::from_text`] reads back.

use super::{recognise, xlsx, RawTrack};
use crate::error::TrackError;
use base64::Engine;

/// How a workbook's data URL begins.
pub const XLSX_DATA_URL_PREFIX: &str =
    "data:application/vnd.openxmlformats-officedocument.spreadsheetml.sheet;base64,";

/// The largest file read, bytes (a track file of 100 km at 1 m is far less).
pub const MAX_FILE_BYTES: usize = 50_000_000;

/// Whether bytes are a zip archive (an `.xlsx` workbook is one).
pub(crate) fn is_zip(bytes: &[u8]) -> bool {
    bytes.starts_with(b"PK\x03\x04")
}

/// A workbook's bytes as a data URL (see [`XLSX_DATA_URL_PREFIX`]).
pub fn data_url(bytes: &[u8]) -> String {
    let mut s = String::from(XLSX_DATA_URL_PREFIX);
    base64::engine::general_purpose::STANDARD.encode_string(bytes, &mut s);
    s
}

/// The bytes of a workbook's data URL, `None` when `text` is not one.
pub(crate) fn from_data_url(text: &str) -> Option<Result<Vec<u8>, TrackError>> {
    let b64 = text.trim().strip_prefix(XLSX_DATA_URL_PREFIX)?;
    Some(
        base64::engine::general_purpose::STANDARD
            .decode(b64.trim())
            .map_err(|e| {
                TrackError::Workbook(format!("the saved workbook is not valid base64 ({e})"))
            }),
    )
}

/// The text of a file's bytes: UTF-8 (a byte-order mark dropped later), UTF-16 with its
/// byte-order mark, else Latin-1 (every byte a character).
pub fn decode_text(bytes: &[u8]) -> String {
    let utf16 = |le: bool| {
        let units: Vec<u16> = bytes[2..]
            .chunks_exact(2)
            .map(|c| {
                if le {
                    u16::from_le_bytes([c[0], c[1]])
                } else {
                    u16::from_be_bytes([c[0], c[1]])
                }
            })
            .collect();
        String::from_utf16_lossy(&units)
    };
    if bytes.starts_with(&[0xFF, 0xFE]) {
        utf16(true)
    } else if bytes.starts_with(&[0xFE, 0xFF]) {
        utf16(false)
    } else {
        match std::str::from_utf8(bytes) {
            Ok(t) => t.to_string(),
            Err(_) => bytes.iter().map(|&b| b as char).collect(),
        }
    }
}

/// The raw samples of a file's bytes: a workbook, or text.
pub(crate) fn raw_from_bytes(name: &str, bytes: &[u8]) -> Result<RawTrack, TrackError> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(TrackError::Workbook(format!(
            "the file has {} bytes: at most {MAX_FILE_BYTES} are read",
            bytes.len()
        )));
    }
    if is_zip(bytes) {
        xlsx::read(name, bytes)
    } else {
        recognise::raw_from_text(name, &decode_text(bytes))
    }
}
