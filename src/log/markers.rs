//! `#` comment lines inside a CSV log's data, as phone loggers write them (TrackAddict and
//! RaceRender's data format: `# Lap 3: 00:01:07.354`, `# Pit lane`, `# Session End`): each
//! read as a [`LogMarker`] rather than skipped or refused. A lap marker between samples is a
//! lap boundary ([`lap_numbers`]); lap markers after the last sample are the logger's own
//! lap times, and are only reported. Comment lines before the header are the file's
//! preamble, not markers ([`preamble_app`] reads which app wrote it).

use super::LogSample;
use serde::Serialize;

/// What a marker says.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum MarkerKind {
    /// The end of a lap (the car crossed the lap line): `# Lap 3`, `# Lap 3: 00:01:07.354`
    /// (RaceRender's convention: the line closes lap 3), `# New lap`.
    Lap {
        /// The lap it closes, when the marker numbers it.
        lap: Option<u32>,
        /// The lap's time as the logger timed it, s, when given.
        lap_time_s: Option<f64>,
    },
    /// Pit lane, pit in or pit out.
    Pit,
    /// Anything else (`# Session End`, a note).
    Other,
}

/// A `#` comment line inside the data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogMarker {
    /// 1-based line of the file.
    pub line: usize,
    /// Its text after the `#`, trimmed (cut to 120 characters).
    pub text: String,
    /// What it says.
    #[serde(flatten)]
    pub kind: MarkerKind,
    /// Index of the first sample after it (the number of samples when none follows).
    pub before_sample: usize,
}

/// `hh:mm:ss.f`, `mm:ss.f` or seconds → seconds.
fn duration_s(text: &str) -> Option<f64> {
    let mut total = 0.0;
    let parts: Vec<&str> = text.trim().split(':').collect();
    if parts.len() > 3 {
        return None;
    }
    for p in &parts {
        let v: f64 = p.trim().parse().ok()?;
        if !(v.is_finite() && v >= 0.0) {
            return None;
        }
        total = total * 60.0 + v;
    }
    Some(total)
}

/// What a comment's text (after the `#`) says.
fn kind_of(text: &str) -> MarkerKind {
    let lower = text.trim().to_ascii_lowercase();
    if lower.contains("pit") {
        return MarkerKind::Pit;
    }
    let rest = lower
        .strip_prefix("new lap")
        .or_else(|| lower.strip_prefix("lap"));
    let Some(rest) = rest else {
        return MarkerKind::Other;
    };
    // `lap`, `lap 3`, `lap 3: 00:01:07.354`, `lap 3 1:07.354`; not `lapse …`.
    if rest.starts_with(|c: char| c.is_ascii_alphabetic()) {
        return MarkerKind::Other;
    }
    let rest = rest.trim_start_matches([' ', '#', '=']);
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let lap = digits.parse::<u32>().ok();
    let after = rest[digits.len()..].trim_start_matches([':', ' ', ',', '\t']);
    let lap_time_s = (!after.is_empty()).then(|| duration_s(after)).flatten();
    MarkerKind::Lap { lap, lap_time_s }
}

/// The comment lines of `text` after line `header_line` (1-based), as markers (their
/// `before_sample` still 0: see [`place_markers`]).
pub(crate) fn scan(text: &str, header_line: usize) -> Vec<LogMarker> {
    text.lines()
        .enumerate()
        .skip(header_line)
        .filter_map(|(i, l)| {
            let body = l.trim_start().strip_prefix('#')?;
            let body = body.trim_matches(|c: char| c.is_whitespace() || c == ',');
            if body.is_empty() {
                return None;
            }
            Some(LogMarker {
                line: i + 1,
                text: body.chars().take(120).collect(),
                kind: kind_of(body),
                before_sample: 0,
            })
        })
        .collect()
}

/// Set each marker's `before_sample` from the samples' lines.
pub(crate) fn place_markers(markers: &mut [LogMarker], samples: &[LogSample]) {
    for m in markers {
        m.before_sample = samples.partition_point(|s| s.line < m.line);
    }
}

/// The app a CSV's comment preamble names (`# RaceRender Data: TrackAddict 4.8.2 on
/// Android 14 …` → `TrackAddict 4.8.2`), if any.
pub(crate) fn preamble_app(text: &str) -> Option<String> {
    let first = text.lines().map(str::trim).find(|l| !l.is_empty())?;
    let body = first.strip_prefix('#')?.trim();
    let rest = body
        .strip_prefix("RaceRender Data")
        .or_else(|| body.strip_prefix("RaceRender data"))?;
    let app = rest.trim_start_matches([':', ' ']);
    let app = app.split(" on ").next().unwrap_or("").trim();
    Some(if app.is_empty() {
        "RaceRender".to_string()
    } else {
        app.chars().take(60).collect()
    })
}

/// Lap numbers from the lap markers between samples, for a log without a lap column:
/// a marker closing lap N starts lap N + 1 (an unnumbered one, the next lap); samples
/// before the first marker are in the lap it closes. Returns whether any sample got one
/// (markers only before the first sample or after the last say nothing about laps).
pub(crate) fn lap_numbers(markers: &[LogMarker], samples: &mut [LogSample]) -> bool {
    let n = samples.len();
    let inline: Vec<&LogMarker> = markers
        .iter()
        .filter(|m| matches!(m.kind, MarkerKind::Lap { .. }) && m.before_sample > 0)
        .filter(|m| m.before_sample < n)
        .collect();
    let Some(first) = inline.first() else {
        return false;
    };
    let first_lap = match first.kind {
        MarkerKind::Lap { lap: Some(l), .. } => l,
        _ => 0,
    };
    let mut lap = first_lap;
    let mut next = inline.iter().peekable();
    for (k, s) in samples.iter_mut().enumerate() {
        while let Some(m) = next.next_if(|m| m.before_sample <= k) {
            lap = match m.kind {
                MarkerKind::Lap { lap: Some(l), .. } => l.saturating_add(1).max(lap),
                _ => lap.saturating_add(1),
            };
        }
        s.lap = Some(lap);
    }
    true
}

/// The markers in words for the import's notes (one line, or none without markers).
pub(crate) fn note(markers: &[LogMarker], samples: usize, used_for_laps: bool) -> Option<String> {
    if markers.is_empty() {
        return None;
    }
    let laps = markers
        .iter()
        .filter(|m| matches!(m.kind, MarkerKind::Lap { .. }))
        .count();
    let trailing = markers
        .iter()
        .filter(|m| matches!(m.kind, MarkerKind::Lap { .. }) && m.before_sample >= samples)
        .count();
    let pits = markers
        .iter()
        .filter(|m| matches!(m.kind, MarkerKind::Pit))
        .count();
    let mut parts = vec![format!(
        "{} comment line(s) inside the data read as markers (first at line {}: `{}`)",
        markers.len(),
        markers[0].line,
        markers[0].text
    )];
    if laps > 0 {
        let how = if used_for_laps {
            "lap boundaries"
        } else if trailing == laps {
            "the logger's lap times (after the last sample: not boundaries)"
        } else {
            "lap markers (the log's own lap column is used)"
        };
        parts.push(format!("{laps} lap marker(s) as {how}"));
    }
    if pits > 0 {
        parts.push(format!("{pits} pit-lane marker(s)"));
    }
    Some(parts.join("; "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_say_what_they_mean() {
        assert_eq!(
            kind_of(" Lap 3: 00:01:07.354"),
            MarkerKind::Lap {
                lap: Some(3),
                lap_time_s: Some(67.354)
            }
        );
        assert_eq!(
            kind_of("New lap"),
            MarkerKind::Lap {
                lap: None,
                lap_time_s: None
            }
        );
        assert_eq!(kind_of("Pit lane"), MarkerKind::Pit);
        assert_eq!(kind_of("Session End"), MarkerKind::Other);
        assert_eq!(kind_of("lapse of GPS"), MarkerKind::Other);
        assert_eq!(
            preamble_app("# RaceRender Data: TrackAddict 4.8.2 on Android 14 [x]\n"),
            Some("TrackAddict 4.8.2".into())
        );
        assert_eq!(preamble_app("time,lat\n"), None);
    }

    #[test]
    fn lap_markers_between_samples_number_the_laps() {
        let mut samples: Vec<LogSample> = (0..6).map(|k| LogSample::new(10 + k, 5.0)).collect();
        let text = "a\n".repeat(11) + "# Lap 1: 1:05.0\n";
        let mut m = scan(&text, 1);
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].line, 12);
        place_markers(&mut m, &samples);
        assert_eq!(m[0].before_sample, 2);
        assert!(lap_numbers(&m, &mut samples));
        let laps: Vec<u32> = samples.iter().map(|s| s.lap.unwrap()).collect();
        assert_eq!(laps, [1, 1, 2, 2, 2, 2]);
    }
}
