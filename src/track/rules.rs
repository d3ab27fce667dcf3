//! The rules an event on a track is run under: those known for the built-in tracks, the
//! key a track's strategy and rules are kept under, and what a design moved to another
//! track takes from it (the page and the command line call the same function).

use super::BUILTIN_TRACKS;
use crate::design::EventRules;
use serde::Serialize;

/// The rules an event on a track is run under, where they are known, and where they come
/// from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackRules {
    /// Largest lap time, s.
    pub lap_time_limit_s: f64,
    /// Laps in a run.
    pub laps: u32,
    /// The whole attempt's time limit, s.
    pub attempt_time_limit_s: f64,
    /// Mandatory stops, m from the lap line (0, the lap line, always).
    pub stops_m: Vec<f64>,
    /// Where these figures come from.
    pub source: &'static str,
}

/// The rules known for a built-in track (by its built-in name), or None.
pub fn builtin_rules(track: &str) -> Option<TrackRules> {
    match track {
        "synthetic-london-2016" => Some(TrackRules {
            lap_time_limit_s: 322.5,
            laps: 8,
            attempt_time_limit_s: 2580.0,
            stops_m: vec![0.0],
            source: "the seed design: 8 laps in 43 min (London 2016)",
        }),
        // The schto173/ecomarathon_strategy_sim repository, where the track file comes
        // from, runs an attempt as 11 laps in 35 min (`Race` in its config.py, its reading
        // of the Shell Eco-marathon rules, article 226, for its prototype car).
        "silesia-ring-2025" => Some(TrackRules {
            lap_time_limit_s: 190.9,
            laps: 11,
            attempt_time_limit_s: 2100.0,
            stops_m: vec![0.0],
            source: "11 laps in 35 min (2100 s / 11 = 190.9 s), as the track file's source repository (schto173/ecomarathon_strategy_sim) runs an attempt for its prototype; not checked against the 2025 Urban Concept rules",
        }),
        _ => None,
    }
}

/// The key a track's strategy and rules are kept under: a built-in's name, also for an
/// imported file whose text is a built-in track's; else `file:` and the file's name.
pub fn track_key(name: &str, text: &str) -> String {
    if text.is_empty() {
        return name.to_string();
    }
    match BUILTIN_TRACKS.iter().find(|(_, t)| t.trim() == text.trim()) {
        Some((n, _)) => n.to_string(),
        None => format!("file:{name}"),
    }
}

/// `rules` with a track's known figures written in (the speed limit, flying laps and the
/// battery limits are the design's: its class's).
pub fn with_rules(rules: &EventRules, known: &TrackRules) -> EventRules {
    EventRules {
        lap_time_limit_s: known.lap_time_limit_s,
        laps: known.laps,
        attempt_time_limit_s: Some(known.attempt_time_limit_s),
        stops_m: known.stops_m.clone(),
        ..rules.clone()
    }
}

/// What a design takes when it moves from the track keyed `from_key` to the one keyed
/// `to_key` (see [`track_key`]): the new track's known rules written into `event` (see
/// [`with_rules`]), with those rules to say so. None when it stays on the same track or
/// the new track's rules are not known: the design's own rules then stay. The page (for a
/// track never used before in this browser) and the command line (`--track`) both call it.
pub fn rules_on_move(
    event: &EventRules,
    from_key: &str,
    to_key: &str,
) -> Option<(EventRules, TrackRules)> {
    if from_key == to_key {
        return None;
    }
    let known = builtin_rules(to_key)?;
    Some((with_rules(event, &known), known))
}
