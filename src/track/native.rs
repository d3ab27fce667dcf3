//! The native CSV: `distance_m,elevation_m,curvature_per_m` with optional `east_m,north_m`.
//! One row per sample; distance from the lap line, strictly increasing; signed curvature
//! (positive left); the last row is the lap line again (distance = lap length). A comment
//! line `# origin_lon_lat_deg: LON, LAT` places the plan's first node on the map (a track
//! made from a logged lap has one, so the log matches it again). See `tracks/README.md`.

use super::{column, parse_cell, read_csv, Plan, RawTrack, Track, TrackColumn};
use crate::error::TrackError;
use std::fmt::Write;

const FORMAT: &str = "the native CSV";
const EXPECTED: &str = "distance_m,elevation_m,curvature_per_m[,east_m,north_m]";

/// The comment that gives the geographic origin (longitude, latitude in degrees) of the
/// plan's first node.
pub const ORIGIN_COMMENT: &str = "# origin_lon_lat_deg:";
/// The comment line that says the east and north columns are a shape only (integrated
/// from a segment table's curvature), not oriented on the ground: a track read with it
/// takes no wind from a compass direction.
pub const SHAPE_ONLY_COMMENT: &str = "# shape only: east and north are not oriented on the ground";

/// How a comment line that is a note for the summary begins (a track made from a log says
/// how it was made in them).
pub const NOTE_COMMENT: &str = "# note:";

/// The file's note comments, for the summary.
fn notes(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| l.trim().strip_prefix(NOTE_COMMENT))
        .map(|n| n.trim().to_string())
        .collect()
}

/// The origin comment's (longitude, latitude), when the file has one that reads.
fn origin(text: &str) -> Result<Option<[f64; 2]>, TrackError> {
    for (i, line) in super::text::strip_bom(text).lines().enumerate() {
        let Some(rest) = line.trim().strip_prefix(ORIGIN_COMMENT) else {
            continue;
        };
        let v: Vec<&str> = rest.split(',').map(str::trim).collect();
        let bad = || {
            TrackError::BadRow {
            row: i + 1,
            message: format!(
                "`{}` needs a longitude and a latitude in degrees, e.g. `{ORIGIN_COMMENT} 18.096, 50.529`",
                line.trim()
            ),
        }
        };
        let [lon, lat] = v.as_slice() else {
            return Err(bad());
        };
        let (Ok(lon), Ok(lat)) = (lon.parse::<f64>(), lat.parse::<f64>()) else {
            return Err(bad());
        };
        if !(lon.abs() <= 180.0 && lat.abs() <= 90.0) {
            return Err(bad());
        }
        return Ok(Some([lon, lat]));
    }
    Ok(None)
}

/// Read the native CSV.
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let (header, records) = read_csv(text)?;
    let cd = column(&header, "distance_m", FORMAT, EXPECTED)?;
    let cz = column(&header, "elevation_m", FORMAT, EXPECTED)?;
    let ck = column(&header, "curvature_per_m", FORMAT, EXPECTED)?;
    let ce = header.iter().position(|h| h.eq_ignore_ascii_case("east_m"));
    let cn = header
        .iter()
        .position(|h| h.eq_ignore_ascii_case("north_m"));
    let has_coords = ce.is_some() && cn.is_some();
    let (mut d, mut z, mut k, mut c, mut rows) = (vec![], vec![], vec![], vec![], vec![]);
    for (line, r) in &records {
        let get = |i: usize| parse_cell(r.get(i).unwrap_or(""), *line, &header[i]);
        d.push(get(cd)?);
        z.push(get(cz)?);
        k.push(get(ck)?);
        if let (Some(a), Some(b)) = (ce, cn) {
            c.push([get(a)?, get(b)?]);
        }
        rows.push(*line);
    }
    let origin_lon_lat = origin(text)?;
    let mut columns: Vec<TrackColumn> = [
        (Some(cd), "distance along the lap", "m"),
        (Some(cz), "elevation", "m"),
        (Some(ck), "curvature (positive left)", "1/m"),
        (ce.filter(|_| has_coords), "east coordinate", "m"),
        (cn.filter(|_| has_coords), "north coordinate", "m"),
    ]
    .iter()
    .filter_map(|(i, u, n)| {
        i.map(|i| TrackColumn {
            column: header[i].clone(),
            used_for: (*u).into(),
            unit: (*n).into(),
        })
    })
    .collect();
    if origin_lon_lat.is_some() {
        columns.push(TrackColumn {
            column: ORIGIN_COMMENT
                .trim_start_matches("# ")
                .trim_end_matches(':')
                .into(),
            used_for: "the map's geographic origin (first node)".into(),
            unit: "deg".into(),
        });
    }
    Ok(RawTrack {
        name: name.into(),
        format: "native".into(),
        distance_m: d,
        elevation_m: z,
        rows,
        plan: Plan::Curvature {
            curvature_per_m: k,
            coordinates: has_coords.then_some(c),
            piecewise_constant: false,
        },
        origin_lon_lat,
        plan_oriented: has_coords && !text.lines().any(|l| l.trim() == SHAPE_ONLY_COMMENT),
        ends_at_start: true,
        exact_plan: true,
        columns,
        notes: notes(text),
    })
}

/// Write a track as the native CSV (every node, with coordinates; the origin comment when
/// the track has a geographic origin and its first node is at the plan's origin, the
/// shape-only comment when its plan is not oriented on the ground).
pub fn write(track: &Track) -> String {
    let mut s = String::new();
    if let Some([lon, lat]) = track.origin_lon_lat {
        if track.east_m.first() == Some(&0.0) && track.north_m.first() == Some(&0.0) {
            let _ = writeln!(s, "{ORIGIN_COMMENT} {lon}, {lat}");
        }
    }
    if !track.plan_oriented {
        s.push_str(SHAPE_ONLY_COMMENT);
        s.push('\n');
    }
    s.push_str("distance_m,elevation_m,curvature_per_m,east_m,north_m\n");
    for i in 0..=track.steps() {
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            track.x_m(i),
            track.elevation_m[i],
            track.curvature_per_m[i],
            track.east_m[i],
            track.north_m[i]
        );
    }
    s
}
