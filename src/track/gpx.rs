//! GPX import and export. Import reads the file with the small XML reader in `xml`, so
//! any GPX 1.0 or 1.1 file reads whatever else its points carry (GPX 1.0 `<speed>` and
//! `<course>`, extensions): the points of the first track (`<trk>`, all its segments in
//! order), or of the first route (`<rte>`) when there is no track. A point needs `lat`
//! and `lon`; `<ele>` is optional: without any the track is flat, with some the gaps are
//! filled linearly, and the summary says so. Times are not used (a track needs none), so
//! repeated or whole-second timestamps change nothing. Points are projected to a local
//! east/north frame (equirectangular about the first point; the error is below 0.1 m over
//! a few km). The lap closes if the last point comes back near the first. Export goes
//! through the `gpx` crate.

use super::xml::{events, Event};
use super::{Plan, RawTrack, Track, TrackColumn};
use crate::error::TrackError;

/// Mean Earth radius used for the local projection, m.
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// Default origin for tracks that have no geographic reference (authored laps): the
/// Queen Elizabeth Olympic Park, London (longitude, latitude).
pub const DEFAULT_ORIGIN_LON_LAT: [f64; 2] = [-0.0166, 51.5432];

/// One point as read: its number in the file (1-based), line, longitude, latitude and
/// elevation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Point {
    pub number: usize,
    pub line: usize,
    pub lon: f64,
    pub lat: f64,
    pub ele: Option<f64>,
}

/// The points of a GPX file: every track's (`all_tracks`) or the first track's, else the
/// first route's, with the element they came from (`trkpt` or `rtept`) and how many
/// tracks and routes the file has.
pub(crate) fn points(
    text: &str,
    all_tracks: bool,
) -> Result<(Vec<Point>, &'static str, usize, usize), TrackError> {
    let ev = events(text)?;
    if !ev
        .iter()
        .any(|e| matches!(e, Event::Start { name, .. } if name == "gpx"))
    {
        return Err(TrackError::Gpx(
            "no `<gpx>` element: this is not a GPX file".into(),
        ));
    }
    let (mut tracks, mut routes) = (0usize, 0usize);
    let mut trk: Vec<Point> = Vec::new();
    let mut rte: Vec<Point> = Vec::new();
    // Where we are: inside the n-th trk / rte, inside a point, inside its <ele>.
    let (mut in_trk, mut in_rte) = (false, false);
    let mut point: Option<Point> = None;
    let mut in_ele = false;
    let mut ele_text = String::new();
    let mut number = 0usize;
    for e in &ev {
        match e {
            Event::Start { name, attrs, line } => match name.as_str() {
                "trk" => {
                    tracks += 1;
                    in_trk = true;
                }
                "rte" => {
                    routes += 1;
                    in_rte = true;
                }
                "trkpt" | "rtept" => {
                    let attr = |k: &str| attrs.iter().find(|(a, _)| a == k).map(|(_, v)| v.trim());
                    let coord = |k: &str, max: f64| -> Result<f64, TrackError> {
                        let Some(v) = attr(k) else {
                            return Err(TrackError::Gpx(format!(
                                "line {line}: a `<{name}>` needs `lat` and `lon` attributes; this one has no `{k}`"
                            )));
                        };
                        let x: f64 = v.parse().map_err(|_| TrackError::BadNumber {
                            row: *line,
                            column: k.into(),
                            text: v.chars().take(40).collect(),
                        })?;
                        if !x.is_finite() || x.abs() > max {
                            return Err(TrackError::SampleOutOfRange {
                                row: *line,
                                column: k.into(),
                                value: x,
                                valid: format!("[-{max}, {max}] degrees"),
                            });
                        }
                        Ok(x)
                    };
                    number += 1;
                    point = Some(Point {
                        number,
                        line: *line,
                        lat: coord("lat", 90.0)?,
                        lon: coord("lon", 180.0)?,
                        ele: None,
                    });
                }
                "ele" if point.is_some() => {
                    in_ele = true;
                    ele_text.clear();
                }
                _ => {}
            },
            Event::Text(t) if in_ele => ele_text.push_str(t),
            Event::Text(_) => {}
            Event::End { name } => match name.as_str() {
                "trk" => in_trk = false,
                "rte" => in_rte = false,
                "ele" if in_ele => {
                    in_ele = false;
                    if let Some(p) = point.as_mut() {
                        let t = ele_text.trim();
                        let z: f64 = t.parse().map_err(|_| TrackError::BadNumber {
                            row: p.line,
                            column: "ele".into(),
                            text: t.chars().take(40).collect(),
                        })?;
                        if !z.is_finite() {
                            return Err(TrackError::NonFinite {
                                row: p.line,
                                column: "ele".into(),
                                value: z,
                            });
                        }
                        p.ele = Some(z);
                    }
                }
                "trkpt" | "rtept" => {
                    if let Some(p) = point.take() {
                        if name == "trkpt" && in_trk && (all_tracks || tracks == 1) {
                            trk.push(p);
                        } else if name == "rtept" && in_rte && routes == 1 {
                            rte.push(p);
                        }
                    }
                }
                _ => {}
            },
        }
    }
    if !trk.is_empty() {
        Ok((trk, "trkpt", tracks, routes))
    } else if !rte.is_empty() {
        Ok((rte, "rtept", tracks, routes))
    } else {
        Err(TrackError::Gpx(
            "no track points (`<trk>` with `<trkpt>`) or route points (`<rte>` with `<rtept>`) in the file".into(),
        ))
    }
}

/// Read a GPX file: the points of the first track (all its segments, in order), or of the
/// first route if there is no track.
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let (pts, tag, tracks, routes) = points(text, false)?;
    if pts.len() < 4 {
        return Err(TrackError::TooFewRows {
            rows: pts.len(),
            min_rows: 4,
        });
    }
    let mut notes = Vec::new();
    if tag == "trkpt" && tracks > 1 {
        notes.push(format!("the file has {tracks} tracks: the first is used"));
    } else if tag == "rtept" && routes > 1 {
        notes.push(format!("the file has {routes} routes: the first is used"));
    }
    let (lon0, lat0) = (pts[0].lon, pts[0].lat);
    let coslat = crate::math::cos(lat0.to_radians());
    let (mut d, mut z, mut rows): (Vec<f64>, Vec<Option<f64>>, Vec<usize>) =
        (vec![], vec![], vec![]);
    let mut c: Vec<[f64; 2]> = vec![];
    let mut dist = 0.0;
    let mut repeated = 0usize;
    for p in &pts {
        let e = (p.lon - lon0).to_radians() * coslat * EARTH_RADIUS_M;
        let n = (p.lat - lat0).to_radians() * EARTH_RADIUS_M;
        if let Some(&[pe, pn]) = c.last() {
            let step: f64 = ((e - pe) * (e - pe) + (n - pn) * (n - pn)).sqrt();
            if step < 1e-6 {
                repeated += 1;
                continue;
            }
            dist += step;
        }
        d.push(dist);
        z.push(p.ele);
        c.push([e, n]);
        rows.push(p.line);
    }
    if repeated > 0 {
        notes.push(format!(
            "{repeated} points repeat the previous position and were skipped"
        ));
    }
    let with_ele = z.iter().filter(|v| v.is_some()).count();
    let elevation_m: Vec<f64> = if with_ele == 0 {
        notes.push("no `<ele>` in the points: the track is flat (elevation 0 m)".to_string());
        vec![0.0; z.len()]
    } else {
        if with_ele < z.len() {
            notes.push(format!(
                "{} of {} points have no `<ele>`: their elevation is interpolated from their neighbours'",
                z.len() - with_ele,
                z.len()
            ));
        }
        let (xs, ys): (Vec<f64>, Vec<f64>) = d
            .iter()
            .zip(&z)
            .filter_map(|(x, v)| v.map(|v| (*x, v)))
            .unzip();
        d.iter()
            .zip(&z)
            .map(|(x, v)| v.unwrap_or_else(|| super::interp(&xs, &ys, *x)))
            .collect()
    };
    let columns = vec![
        TrackColumn {
            column: format!("<{tag}> lat, lon"),
            used_for: "position".into(),
            unit: "deg".into(),
        },
        TrackColumn {
            column: "<ele>".into(),
            used_for: if with_ele > 0 {
                "elevation".into()
            } else {
                "absent: flat".into()
            },
            unit: "m".into(),
        },
    ];
    Ok(RawTrack {
        name: name.into(),
        format: "gpx".into(),
        distance_m: d,
        elevation_m,
        rows,
        plan: Plan::Coordinates(c),
        origin_lon_lat: Some([lon0, lat0]),
        plan_oriented: true,
        ends_at_start: false,
        exact_plan: false,
        columns,
        notes,
    })
}

/// Write a track as GPX 1.1: one track, one segment, a point per node (the lap line is
/// not repeated at the end).
pub fn write(track: &Track) -> Result<String, TrackError> {
    let [lon0, lat0] = track.origin_lon_lat.unwrap_or(DEFAULT_ORIGIN_LON_LAT);
    let coslat = crate::math::cos(lat0.to_radians());
    let mut seg = ::gpx::TrackSegment::new();
    for i in 0..track.steps() {
        let lat = lat0
            + (track.north_m[i] - track.north_m[0]) / EARTH_RADIUS_M * 180.0 / std::f64::consts::PI;
        let lon = lon0
            + (track.east_m[i] - track.east_m[0]) / (EARTH_RADIUS_M * coslat) * 180.0
                / std::f64::consts::PI;
        let mut w = ::gpx::Waypoint::new(geo_types::Point::new(lon, lat));
        w.elevation = Some(track.elevation_m[i]);
        seg.points.push(w);
    }
    let mut t = ::gpx::Track::new();
    t.name = Some(track.name.clone());
    t.segments.push(seg);
    let g = ::gpx::Gpx {
        version: ::gpx::GpxVersion::Gpx11,
        creator: Some("Mileage Studio".into()),
        tracks: vec![t],
        ..Default::default()
    };
    let mut out = Vec::new();
    ::gpx::write(&g, &mut out).map_err(|e| TrackError::Gpx(e.to_string()))?;
    String::from_utf8(out).map_err(|e| TrackError::Gpx(e.to_string()))
}
