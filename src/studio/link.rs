//! What a share link did when the page opened with it (loaded, or refused and why), and
//! what the page says after "Copy link": the words around the codec of [`crate::share`].

use crate::track::TrackSource;
use serde::Serialize;

/// What opening a page with a link did, for the page to show: `loaded` when its design
/// (and track) replaced the work in this browser, else why not (the work is kept).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkNote {
    /// The link's design and track were loaded.
    pub loaded: bool,
    /// What happened, in words.
    pub message: String,
}

/// What became of the work this browser had when a link replaced it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Replaced {
    /// There was none saved.
    Nothing,
    /// It was replaced, and Undo brings it back.
    Undoable,
    /// It was saved but could not be loaded again (so Undo cannot bring it back).
    Lost,
}

/// A link this long (characters, the whole address) or longer is offered as the design
/// alone or as files too: some mail and chat apps cut links past a few thousand
/// characters.
pub const LONG_LINK_CHARS: usize = 8_000;

impl LinkNote {
    /// The link loaded: what it brought (`track`, the track now loaded), what became of the
    /// work it replaced, and why the link's own track could not be used (`track_note`),
    /// when it could not; `design_only` when the link carried the design alone (its track
    /// by the name of a file the page does not have).
    pub fn loaded(
        track: &TrackSource,
        track_note: Option<&str>,
        replaced: Replaced,
        design_only: Option<&str>,
    ) -> LinkNote {
        let replaced = match replaced {
            Replaced::Nothing => String::new(),
            Replaced::Undoable => " It replaces the work this browser had: Undo (top right, or Ctrl+Z) brings that back.".to_string(),
            Replaced::Lost => " It replaces the work this browser had, which could not be loaded again to keep for Undo.".to_string(),
        };
        let mut message = format!(
            "Opened the shared design on {}.{replaced} Your edits from here on are saved as usual (the link has left the address bar, so a reload keeps them).",
            describe_track(track),
        );
        match (design_only, track_note) {
            (Some(file), _) => message.push_str(&format!(
                " The link carries the design alone: import the track file {file} to drive it on its own track (the default track is loaded meanwhile)."
            )),
            (None, Some(n)) => message.push_str(&format!(
                " The link's track could not be used ({n}); the default track is loaded."
            )),
            (None, None) => {}
        }
        LinkNote {
            loaded: true,
            message,
        }
    }

    /// The link was refused: why, and that the work is kept.
    pub fn refused(why: &str) -> LinkNote {
        LinkNote {
            loaded: false,
            message: format!(
                "This share link cannot be opened: {why}{} Your current work is kept.",
                if why.ends_with(['.', '?']) { "" } else { "." }
            ),
        }
    }
}

/// "the built-in track NAME" or "the imported track NAME".
fn describe_track(track: &TrackSource) -> String {
    if track.text.is_empty() {
        format!("the built-in track {}", track.name)
    } else {
        format!("the imported track {}", track.name)
    }
}

/// What the page says after "Copy link": the link's length in characters (`link_chars`,
/// the whole address) and what it carries; `copied` false when the browser refused the
/// clipboard (the link is then in the box to copy by hand).
pub fn copy_note(track: &TrackSource, link_chars: usize, copied: bool) -> String {
    let what = format!(
        "it carries the design and {}{}",
        describe_track(track),
        if track.text.is_empty() {
            ""
        } else {
            " (its file, compressed, in the link)"
        }
    );
    let n = group_thousands(link_chars);
    let mut note = if copied {
        format!("Link copied ({n} characters): {what}.")
    } else {
        format!("The browser did not allow copying: select the link in the box and copy it ({n} characters): {what}.")
    };
    if is_long(link_chars) {
        note.push_str(&format!(
            " Links over {} characters are cut by many mail and chat apps: copy a link to the design alone (the track by name), or download the design and track files to send instead.",
            group_thousands(LONG_LINK_CHARS)
        ));
    }
    note
}

/// Whether a link of `link_chars` characters is long enough to offer the design alone or
/// the files instead ([`LONG_LINK_CHARS`]).
pub fn is_long(link_chars: usize) -> bool {
    link_chars >= LONG_LINK_CHARS
}

/// What the page says after "Copy a link to the design alone": what it carries, and that
/// the track must be sent with it when the receiver cannot have it by name.
pub fn design_only_note(track: &TrackSource, link_chars: usize, copied: bool) -> String {
    let n = group_thousands(link_chars);
    let key = crate::track::rules::track_key(&track.name, &track.text);
    let what = if track.text.is_empty() || !key.starts_with("file:") {
        format!("the design on the built-in track {key}")
    } else {
        format!(
            "the design alone: whoever opens it must import the track file {} too (download it with the design file)",
            track.name
        )
    };
    if copied {
        format!("Link to the design copied ({n} characters): {what}.")
    } else {
        format!("The browser did not allow copying: select the link in the box and copy it ({n} characters): {what}.")
    }
}

fn group_thousands(n: usize) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}
