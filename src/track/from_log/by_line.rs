//! What a logged lap's file says on each line beyond what the log reader keeps: the
//! altitude and the lap number, read from the same text so they join the log's samples
//! by line (the line of a CSV row, the number of a GPX point). A CSV-like file's header is
//! its first line naming a latitude and a longitude (a RaceChrono or TrackAddict preamble
//! before it is passed over); the columns are recognised as the track tables' are
//! (`altitude`, `alt (ft)`, `elevation`; `lap`, `lap_number`), rows that do not read as
//! numbers there (a units row, a marker) are passed over. GPX gives each point's `<ele>`.

use super::super::header::{recognise, Role, Unit};
use super::super::{gpx, text};
use std::collections::BTreeMap;

/// A line's altitude (m) and lap number, when the file has them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LineValues {
    /// Altitude, m.
    pub altitude_m: Option<f64>,
    /// Lap number as logged.
    pub lap: Option<i64>,
}

/// The altitude and lap number of each line (CSV) or point (GPX) of a log's text, and the
/// columns they came from (for the report).
pub fn by_line(log_text: &str) -> (BTreeMap<usize, LineValues>, Vec<String>) {
    let t = text::strip_bom(log_text);
    let first = text::first_content_line(t);
    if first.starts_with("<?xml") || first.starts_with("<gpx") {
        return gpx_values(t);
    }
    let mut out = BTreeMap::new();
    let mut lines = text::content_lines(t);
    // The header: the first line naming a latitude and a longitude.
    let mut found = None;
    for (_, l) in lines.by_ref() {
        for sep in [',', '\t', ';'] {
            let cells = text::split_line(l, sep);
            let heads: Vec<_> = cells
                .iter()
                .enumerate()
                .filter_map(|(i, c)| recognise(i, c))
                .collect();
            let has = |r| heads.iter().any(|h| h.role == r);
            if has(Role::Latitude) && has(Role::Longitude) {
                found = Some((sep, cells, heads));
                break;
            }
        }
        if found.is_some() {
            break;
        }
    }
    let Some((sep, cells, heads)) = found else {
        return (out, Vec::new());
    };
    let alt = heads.iter().find(|h| h.role == Role::Altitude);
    let lap = heads.iter().find(|h| h.role == Role::Lap);
    let factor = match alt.map(|h| &h.unit) {
        Some(Unit::Length(f, _)) => Some(*f),
        Some(Unit::Missing) => Some(1.0),
        _ => None,
    };
    let mut used = Vec::new();
    if let (Some(a), Some(f)) = (alt, factor) {
        used.push(format!(
            "`{}` for the altitude ({} m per unit)",
            cells[a.index], f
        ));
    }
    if let Some(l) = lap {
        used.push(format!("`{}` for the lap numbers", cells[l.index]));
    }
    for (line, l) in lines {
        let row = text::split_line(l, sep);
        let num = |i: usize| -> Option<f64> {
            let c = row.get(i)?.trim();
            let c = if sep != ',' {
                c.replace(',', ".")
            } else {
                c.to_string()
            };
            c.parse::<f64>().ok().filter(|v| v.is_finite())
        };
        let v = LineValues {
            altitude_m: alt
                .zip(factor)
                .and_then(|(a, f)| num(a.index).map(|z| z * f)),
            lap: lap
                .and_then(|h| num(h.index))
                .filter(|x| x.fract() == 0.0 && x.abs() < 1e9)
                .map(|x| x as i64),
        };
        if v != LineValues::default() {
            out.insert(line, v);
        }
    }
    (out, used)
}

/// A GPX log's points: number (1-based, tracks first, all of them) → `<ele>`.
fn gpx_values(t: &str) -> (BTreeMap<usize, LineValues>, Vec<String>) {
    let Ok((pts, tag, ..)) = gpx::points(t, true) else {
        return (BTreeMap::new(), Vec::new());
    };
    let out: BTreeMap<usize, LineValues> = pts
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            p.ele.map(|z| {
                (
                    k + 1,
                    LineValues {
                        altitude_m: Some(z),
                        lap: None,
                    },
                )
            })
        })
        .collect();
    let used = if out.is_empty() {
        Vec::new()
    } else {
        vec![format!("`<ele>` of each `<{tag}>` for the altitude")]
    };
    (out, used)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_racechrono_preamble_and_units_row_are_passed_over() {
        let t = "This file is created using RaceChrono\nFormat,3\n\ntimestamp,lap_number,altitude,latitude,longitude\nunix time,,m,deg,deg\n1.0,1,205.4,50.5,18.1\n2.0,1,205.6,50.5,18.1\n";
        let (m, used) = by_line(t);
        assert_eq!(m.len(), 2, "{m:?}");
        assert_eq!(
            m[&6],
            LineValues {
                altitude_m: Some(205.4),
                lap: Some(1)
            }
        );
        assert_eq!(used.len(), 2);
        let (m, _) = by_line("lat\tlon\talt (ft)\n50\t18\t100\n");
        assert!((m[&2].altitude_m.unwrap() - 30.48).abs() < 1e-9);
    }
}
