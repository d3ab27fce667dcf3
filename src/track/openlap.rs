//! OpenLAP's track: the segment table with OpenLAP's own column names (`Type`, `Section
//! Length`, `Corner Radius`; types `Straight`, `Left`, `Right`, a straight's radius 0 or
//! blank), as a CSV a team exported from the `Shape` sheet, or the OpenTRACK workbook
//! itself (see [`super::xlsx`]: sheets `Info`, `Shape`, `Elevation`, `Banking`, `Grip
//! Factors`, `Sectors`). As OpenTRACK reads it: lengths and radii in metres, zero-length
//! segments dropped, the `Elevation` sheet's points (`Point [m]`, `Elevation [m]`)
//! joined linearly, `Mirror: On` turning left for right, `Direction: Backward` driving
//! the lap the other way. OpenLAP's tracks are drawn by hand and rarely close, so, as
//! OpenTRACK does for a `Closed` track, the heading left over from a whole number of
//! turns is spread evenly over the lap (a uniform curvature) and the remaining gap in
//! plan (and in height) closed linearly; the summary says by how much. Banking and grip
//! factors are not part of the studio's model and are left out (said in the summary).

use super::segments::{sample, Segment};
use super::text::{self, Table};
use super::{Plan, RawTrack, TrackColumn};
use crate::error::TrackError;
use std::f64::consts::PI;

/// The largest heading error spread over the lap, degrees: beyond it the segments are not
/// a closed lap drawn roughly but a mistake (a `Left` for a `Right`, a missing segment).
pub const MAX_HEADING_CORRECTION_DEG: f64 = 30.0;

/// The largest plan gap closed linearly, as a fraction of the lap length.
pub const MAX_GAP_FRACTION: f64 = 0.10;

/// What OpenLAP's `Info` sheet says (the defaults when there is none).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Info {
    /// The track's name.
    pub name: Option<String>,
    /// `Closed` (a lap) or `Open`.
    pub closed: bool,
    /// `Backward`: drive the segments in reverse.
    pub backward: bool,
    /// `On`: left for right.
    pub mirror: bool,
}

impl Default for Info {
    fn default() -> Self {
        Info {
            name: None,
            closed: true,
            backward: false,
            mirror: false,
        }
    }
}

/// One row of the `Shape` table as read: row, type, length (m), radius (m; 0 or blank for
/// a straight).
pub(crate) type ShapeRow = (usize, String, f64, Option<f64>);

/// Where the rows came from, for errors: a CSV (rows are lines) or a sheet of a workbook.
pub(crate) struct Source<'a> {
    /// The sheet's name, `None` for a text file.
    pub sheet: Option<&'a str>,
}

impl Source<'_> {
    fn error(&self, row: usize, message: String) -> TrackError {
        match self.sheet {
            None => TrackError::BadSegment { row, message },
            Some(s) => TrackError::Workbook(format!("sheet `{s}`, row {row}: {message}")),
        }
    }
}

/// A header cell's name without its unit, normalised (`Section Length [m]` →
/// `section_length`).
pub(crate) fn base_name(cell: &str) -> String {
    let t = cell.trim().trim_matches('"');
    let t = t.split(['(', '[']).next().unwrap_or(t);
    t.trim()
        .to_lowercase()
        .split(|c: char| c.is_whitespace() || c == '_' || c == '-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("_")
}

/// Whether a header line names OpenLAP's shape columns (`Section Length` among them).
pub(crate) fn looks_like(header_line: &str) -> bool {
    [',', '\t', ';'].iter().any(|&sep| {
        let names: Vec<String> = text::split_line(header_line, sep)
            .iter()
            .map(|c| base_name(c))
            .collect();
        names.iter().any(|n| n == "type") && names.iter().any(|n| n == "section_length")
    })
}

/// The shape rows of a table with OpenLAP's column names.
pub(crate) fn shape_rows(table: &Table, src: &Source) -> Result<Vec<ShapeRow>, TrackError> {
    let names: Vec<String> = table.header.iter().map(|c| base_name(c)).collect();
    let find = |n: &str| names.iter().position(|h| h == n);
    let missing = |n: &str| TrackError::MissingColumn {
        column: n.into(),
        found: table.header.join(","),
        format: "OpenLAP's segment table".into(),
        expected: "Type, Section Length, Corner Radius".into(),
    };
    let ct = find("type").ok_or_else(|| missing("Type"))?;
    let cl = find("section_length").ok_or_else(|| missing("Section Length"))?;
    let cr = find("corner_radius").ok_or_else(|| missing("Corner Radius"))?;
    let mut out = Vec::new();
    for (row, cells) in &table.rows {
        let cell = |i: usize| cells.get(i).map_or("", |s| s.trim());
        if cells.iter().all(|c| c.trim().is_empty()) {
            continue;
        }
        let kind = cell(ct).to_string();
        let length = text::number(cell(cl), *row, &table.header[cl], table.decimal_comma)
            .map_err(|e| src.error(*row, e.to_string()))?;
        let radius = match cell(cr) {
            "" => None,
            r => Some(
                text::number(r, *row, &table.header[cr], table.decimal_comma)
                    .map_err(|e| src.error(*row, e.to_string()))?,
            ),
        };
        out.push((*row, kind, length, radius));
    }
    Ok(out)
}

/// Read OpenLAP's segment table from a CSV (comma, tab or semicolon separated). There is
/// no `Info` or `Elevation` here: a closed, flat lap.
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let table = text::read_table(text)?;
    let src = Source { sheet: None };
    let rows = shape_rows(&table, &src)?;
    let notes = vec![format!(
        "OpenLAP's segment table, read as {}-separated text; no elevation in it: the track is flat (0 m)",
        table.separator
    )];
    build(name, &rows, &[], &Info::default(), &src, notes)
}

/// Build the lap from OpenLAP's shape rows, elevation points (`(row, point m, elevation
/// m)`) and `Info`, adding what was done to `notes`.
pub(crate) fn build(
    name: &str,
    rows: &[ShapeRow],
    elevation: &[(usize, f64, f64)],
    info: &Info,
    src: &Source,
    mut notes: Vec<String>,
) -> Result<RawTrack, TrackError> {
    if !info.closed {
        return Err(TrackError::Workbook(
            "the `Info` sheet says `Configuration: Open`: the studio simulates closed laps; set it to `Closed` if the track is a lap".into(),
        ));
    }
    let mut segs = Vec::with_capacity(rows.len());
    let mut dropped = 0usize;
    for (row, kind, length, radius) in rows {
        if !length.is_finite() || *length < 0.0 || *length >= 1.0e5 {
            return Err(src.error(
                *row,
                format!("`Section Length` = {length}: a segment needs a length in [0, 100000) m"),
            ));
        }
        let sign = match kind.to_ascii_lowercase().as_str() {
            "straight" => 0.0,
            "left" => 1.0,
            "right" => -1.0,
            _ => {
                return Err(src.error(
                    *row,
                    format!("`Type` = `{kind}`: OpenLAP's types are Straight, Left and Right"),
                ))
            }
        };
        if *length == 0.0 {
            dropped += 1;
            continue;
        }
        let k = if sign == 0.0 {
            0.0
        } else {
            match radius {
                Some(r) if *r > 0.5 && *r < 1.0e6 => sign / r,
                _ => {
                    return Err(src.error(
                        *row,
                        format!(
                        "`Corner Radius` = {}: a {kind} corner needs a radius in (0.5, 1000000) m",
                        radius.map_or("blank".to_string(), |r| r.to_string())
                    ),
                    ))
                }
            }
        };
        segs.push(Segment {
            length_m: *length,
            curvature_per_m: if info.mirror { -k } else { k },
            row: *row,
        });
    }
    if dropped > 0 {
        notes.push(format!(
            "{dropped} segments of zero length left out (as OpenLAP does)"
        ));
    }
    if segs.len() < 2 {
        return Err(TrackError::TooFewRows {
            rows: segs.len(),
            min_rows: 2,
        });
    }
    let length_m: f64 = segs.iter().map(|s| s.length_m).sum();
    if length_m > super::MAX_LAP_LENGTH_M {
        return Err(TrackError::TooLong {
            length_m,
            max_m: super::MAX_LAP_LENGTH_M,
        });
    }
    let mut elev: Vec<(f64, f64)> = elevation
        .iter()
        .map(|(_, x, z)| (*x, *z))
        .filter(|(x, _)| *x <= length_m)
        .collect();
    for w in elevation.windows(2) {
        if w[1].1.partial_cmp(&w[0].1) != Some(std::cmp::Ordering::Greater) {
            return Err(src.error(
                w[1].0,
                format!(
                    "`Point` = {} m is not after the previous point's {} m: elevation points must increase",
                    w[1].1, w[0].1
                ),
            ));
        }
    }
    if info.backward {
        segs.reverse();
        for s in &mut segs {
            s.curvature_per_m = -s.curvature_per_m;
        }
        elev = elev.iter().rev().map(|(x, z)| (length_m - x, *z)).collect();
        notes.push("`Direction: Backward`: the segments are driven in reverse".into());
    }
    if info.mirror {
        notes.push("`Mirror: On`: left and right swapped".into());
    }

    // Heading: spread what is left over from a whole number of turns evenly over the lap.
    let heading: f64 = segs.iter().map(|s| s.curvature_per_m * s.length_m).sum();
    let turns = (heading / (2.0 * PI)).round();
    let dh = heading - turns * 2.0 * PI;
    if dh.abs().to_degrees() > MAX_HEADING_CORRECTION_DEG {
        return Err(TrackError::Workbook(format!(
            "the segments turn {:.1}°, {:.1}° from a whole number of turns: too far from a closed lap to close it (at most {MAX_HEADING_CORRECTION_DEG}°); check the types (Left, Right) and the lengths",
            heading.to_degrees(),
            dh.to_degrees()
        )));
    }
    let k_fix = -dh / length_m;
    if dh.abs().to_degrees() > 0.01 {
        for s in &mut segs {
            s.curvature_per_m += k_fix;
        }
        notes.push(format!(
            "the segments turn {:.2}°: the {:.2}° left over from {} turn(s) is spread evenly over the lap, as OpenLAP closes a lap (a curvature of {:.2e} 1/m added everywhere, radius {:.1} km)",
            heading.to_degrees(),
            dh.to_degrees(),
            turns.abs(),
            k_fix,
            1.0 / k_fix.abs() / 1000.0
        ));
    }
    let (ex, ez): (Vec<f64>, Vec<f64>) = if elev.is_empty() {
        (vec![0.0, length_m], vec![0.0, 0.0])
    } else {
        elev.iter().copied().unzip()
    };
    let (d, k, rows_out, mut z, mut c) = sample(&segs, &ex, &ez);

    // Plan: close the remaining gap linearly in distance.
    let end = c.last().copied().unwrap_or([0.0, 0.0]);
    let gap = end[0].hypot(end[1]);
    if gap > MAX_GAP_FRACTION * length_m {
        return Err(TrackError::Workbook(format!(
            "after its heading is closed the lap ends {gap:.1} m from its start, more than {:.0} % of its {length_m:.1} m: check the segments' lengths and radii",
            MAX_GAP_FRACTION * 100.0
        )));
    }
    if gap > 0.01 {
        for (p, x) in c.iter_mut().zip(&d) {
            p[0] -= end[0] * x / length_m;
            p[1] -= end[1] * x / length_m;
        }
        notes.push(format!(
            "the segments end {gap:.1} m from the start: the map is closed by a linear shift along the lap (as OpenLAP does)"
        ));
    }
    let dz = z.last().copied().unwrap_or(0.0) - z.first().copied().unwrap_or(0.0);
    if dz.abs() > 0.01 {
        for (zi, x) in z.iter_mut().zip(&d) {
            *zi -= dz * x / length_m;
        }
        notes.push(format!(
            "the elevation ends {dz:+.2} m from where it starts: closed linearly along the lap (as OpenLAP does)"
        ));
    }
    let columns = ["Type", "Section Length", "Corner Radius"]
        .iter()
        .zip([
            "segment kind (Straight, Left, Right)",
            "segment length",
            "corner radius (0 or blank: straight)",
        ])
        .zip(["", "m", "m"])
        .map(|((c, u), n)| TrackColumn {
            column: match src.sheet {
                Some(s) => format!("{s}: {c}"),
                None => (*c).to_string(),
            },
            used_for: u.into(),
            unit: n.into(),
        })
        .collect();
    Ok(RawTrack {
        name: name.into(),
        format: "openlap".into(),
        distance_m: d,
        elevation_m: z,
        rows: rows_out,
        plan: Plan::Curvature {
            curvature_per_m: k,
            coordinates: Some(c),
            piecewise_constant: true,
        },
        origin_lon_lat: None,
        plan_oriented: false,
        ends_at_start: true,
        exact_plan: true,
        columns,
        notes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_of_four_quarter_turns_closes_and_a_rough_one_is_closed_by_hand() {
        // Four 50 m straights and four R 10 m quarter turns to the left: closed exactly.
        let q = 10.0 * PI / 2.0;
        let mut t = String::from("Type,Section Length [m],Corner Radius [m]\n");
        for _ in 0..4 {
            t.push_str(&format!("Straight,50,0\nLeft,{q},10\n"));
        }
        let raw = read("sq", &t).unwrap();
        assert_eq!(raw.format, "openlap");
        let Plan::Curvature {
            coordinates: Some(c),
            ..
        } = &raw.plan
        else {
            panic!()
        };
        let e = c.last().unwrap();
        assert!(e[0].hypot(e[1]) < 1e-9, "{e:?}");
        assert_eq!(raw.notes.len(), 1, "{:?}", raw.notes);
        // A 52 m straight and a corner of 95°: closed by OpenLAP's rule, and said so.
        let rough = t.replacen("Straight,50", "Straight,52", 1).replacen(
            &format!("Left,{q}"),
            &format!("Left,{}", q * 95.0 / 90.0),
            1,
        );
        let raw = read("sq", &rough).unwrap();
        assert!(
            raw.notes.iter().any(|n| n.contains("spread evenly")),
            "{:?}",
            raw.notes
        );
        assert!(
            raw.notes.iter().any(|n| n.contains("linear shift")),
            "{:?}",
            raw.notes
        );
    }

    #[test]
    fn a_bad_type_names_its_row() {
        let e = read(
            "x",
            "Type;Section Length;Corner Radius\nStraight;10;0\nStrait;5;0\n",
        )
        .unwrap_err();
        assert!(
            matches!(&e, TrackError::BadSegment { row: 3, message } if message.contains("Strait")),
            "{e}"
        );
    }
}
