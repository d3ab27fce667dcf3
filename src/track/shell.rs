//! The organisers' track file (Shell Eco-marathon layout): header
//! `Distance from Lap Line (m),Elevation (m),UTMX,UTMY,LongX,LatY`, one row per sample,
//! the lap line at distance 0 and the last row back at the lap line. UTM coordinates are
//! used for the plan (metres); longitude/latitude of the first row is kept as the origin.

use super::{column, parse_cell, read_csv, Plan, RawTrack, TrackColumn};
use crate::error::TrackError;

const FORMAT: &str = "the organisers' track file";
const EXPECTED: &str = "Distance from Lap Line (m),Elevation (m),UTMX,UTMY[,LongX,LatY]";

/// Read the organisers' track file.
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let (header, records) = read_csv(text)?;
    let cd = column(&header, "Distance from Lap Line (m)", FORMAT, EXPECTED)?;
    let cz = column(&header, "Elevation (m)", FORMAT, EXPECTED)?;
    let cx = column(&header, "UTMX", FORMAT, EXPECTED)?;
    let cy = column(&header, "UTMY", FORMAT, EXPECTED)?;
    let clon = header.iter().position(|h| h.eq_ignore_ascii_case("LongX"));
    let clat = header.iter().position(|h| h.eq_ignore_ascii_case("LatY"));
    let mut d = Vec::with_capacity(records.len());
    let mut z = Vec::with_capacity(records.len());
    let mut c = Vec::with_capacity(records.len());
    let mut rows = Vec::with_capacity(records.len());
    let mut origin = None;
    let (mut e0, mut n0) = (0.0, 0.0);
    for (k, (line, r)) in records.iter().enumerate() {
        let get = |i: usize| parse_cell(r.get(i).unwrap_or(""), *line, &header[i]);
        let (dist, elev, e, n) = (get(cd)?, get(cz)?, get(cx)?, get(cy)?);
        if k == 0 {
            (e0, n0) = (e, n);
            if let (Some(a), Some(b)) = (clon, clat) {
                origin = Some([get(a)?, get(b)?]);
            }
        }
        d.push(dist);
        z.push(elev);
        // Local frame at the first row keeps the numbers small.
        c.push([e - e0, n - n0]);
        rows.push(*line);
    }
    let mut columns: Vec<TrackColumn> = [
        (cd, "distance along the lap", "m"),
        (cz, "elevation", "m"),
        (cx, "east coordinate (UTM)", "m"),
        (cy, "north coordinate (UTM)", "m"),
    ]
    .iter()
    .map(|(i, u, n)| TrackColumn {
        column: header[*i].clone(),
        used_for: (*u).into(),
        unit: (*n).into(),
    })
    .collect();
    for i in [clon, clat].into_iter().flatten() {
        columns.push(TrackColumn {
            column: header[i].clone(),
            used_for: "the map's geographic origin (first row)".into(),
            unit: "deg".into(),
        });
    }
    Ok(RawTrack {
        name: name.into(),
        format: "shell".into(),
        distance_m: d,
        elevation_m: z,
        rows,
        plan: Plan::Coordinates(c),
        origin_lon_lat: origin,
        plan_oriented: true,
        ends_at_start: true,
        exact_plan: false,
        columns,
        notes: Vec::new(),
    })
}
