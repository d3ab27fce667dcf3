//! The segment table, for authoring a lap by hand the way OpenLAP users do: rows of
//! `straight` / `left` / `right` with a length and (for corners) a radius, and elevation
//! points. Header `type,length_m,radius_m,elevation_m`; the first row is `start` with the
//! elevation at the lap line; `elevation_m` on a segment row is the elevation at its end
//! (linear in between). `#` starts a comment. See `tracks/README.md`.

use super::{parse_cell, read_csv, Plan, RawTrack, Track, TrackColumn};
use crate::error::TrackError;
use std::fmt::Write;

const EXPECTED: &str = "type,length_m,radius_m,elevation_m";

/// One segment of a lap: its length, its curvature (1/m, positive left; 0 for a
/// straight) and the file row it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Length along the lap, m.
    pub length_m: f64,
    /// Signed curvature, 1/m.
    pub curvature_per_m: f64,
    /// The file row (1-based line or sheet row).
    pub row: usize,
}

/// Samples of a lap of segments, the plan integrated exactly (arcs): every 0.5 m within
/// each segment plus each boundary, the curvature of the segment a sample is in, and the
/// elevation interpolated linearly between the points (`elev_d`, `elev_z`: distance and
/// elevation, increasing distance; held flat beyond the first and last). Returns
/// (distance, curvature, rows, elevation, coordinates).
pub(crate) type Samples = (Vec<f64>, Vec<f64>, Vec<usize>, Vec<f64>, Vec<[f64; 2]>);

/// See [`Samples`].
pub(crate) fn sample(segs: &[Segment], elev_d: &[f64], elev_z: &[f64]) -> Samples {
    let total: f64 = segs.iter().map(|s| s.length_m).sum();
    let mut d = Vec::new();
    let mut k = Vec::new();
    let mut rows = Vec::new();
    let mut a = 0.0;
    for (i, s) in segs.iter().enumerate() {
        let b = if i + 1 == segs.len() {
            total
        } else {
            a + s.length_m
        };
        let m = ((b - a) / 0.5).ceil().max(1.0) as usize;
        for j in 0..m {
            d.push(a + (b - a) * j as f64 / m as f64);
            k.push(s.curvature_per_m);
            rows.push(s.row);
        }
        a = b;
    }
    d.push(total);
    k.push(segs.first().map_or(0.0, |s| s.curvature_per_m));
    rows.push(segs.last().map_or(0, |s| s.row));
    let z: Vec<f64> = d
        .iter()
        .map(|&x| super::interp(elev_d, elev_z, x))
        .collect();
    // Integrate the plan exactly (arcs) for the closure gap and the map.
    let mut c = Vec::with_capacity(d.len());
    let (mut x, mut y, mut psi) = (0.0f64, 0.0f64, 0.0f64);
    c.push([x, y]);
    for i in 1..d.len() {
        let h = d[i] - d[i - 1];
        let kk = k[i - 1];
        if kk.abs() < 1e-12 {
            x += h * crate::math::cos(psi);
            y += h * crate::math::sin(psi);
        } else {
            let psi1 = psi + kk * h;
            x += (crate::math::sin(psi1) - crate::math::sin(psi)) / kk;
            y -= (crate::math::cos(psi1) - crate::math::cos(psi)) / kk;
            psi = psi1;
        }
        c.push([x, y]);
    }
    (d, k, rows, z, c)
}

/// Read a segment table. The plan is exact (piecewise-constant curvature); coordinates
/// are integrated from it and the plan closure gap checked.
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    let (header, records) = read_csv(text)?;
    let col = |n: &str| super::column(&header, n, "the segment table", EXPECTED);
    let (ct, cl, cr, cz) = (
        col("type")?,
        col("length_m")?,
        col("radius_m")?,
        col("elevation_m")?,
    );
    let mut dist = 0.0;
    let mut segs: Vec<Segment> = Vec::new();
    let mut elev_d: Vec<f64> = Vec::new();
    let mut elev_z: Vec<f64> = Vec::new();
    for (idx, (line, r)) in records.iter().enumerate() {
        let kind = r.get(ct).unwrap_or("").to_ascii_lowercase();
        let cell = |i: usize| r.get(i).unwrap_or("").trim().to_string();
        let opt = |i: usize| -> Result<Option<f64>, TrackError> {
            let t = cell(i);
            if t.is_empty() {
                Ok(None)
            } else {
                parse_cell(&t, *line, &header[i]).map(Some)
            }
        };
        if idx == 0 {
            if kind != "start" {
                return Err(TrackError::BadSegment {
                    row: *line,
                    message: format!("the first row must be `start` with the elevation at the lap line, found `{kind}`"),
                });
            }
            let Some(z0) = opt(cz)? else {
                return Err(TrackError::BadSegment {
                    row: *line,
                    message: "`start` needs `elevation_m`".into(),
                });
            };
            elev_d.push(0.0);
            elev_z.push(z0);
            continue;
        }
        let length = opt(cl)?.unwrap_or(f64::NAN);
        if !(length > 0.0 && length < 1.0e5) {
            return Err(TrackError::BadSegment {
                row: *line,
                message: format!(
                    "`length_m` = {length}: a segment needs a length in (0, 100000) m"
                ),
            });
        }
        let k = match kind.as_str() {
            "straight" => 0.0,
            "left" | "right" => {
                let radius = opt(cr)?.unwrap_or(f64::NAN);
                if !(radius > 0.5 && radius < 1.0e6) {
                    return Err(TrackError::BadSegment {
                        row: *line,
                        message: format!("`radius_m` = {radius}: a `{kind}` corner needs a radius in (0.5, 1000000) m"),
                    });
                }
                if kind == "left" {
                    1.0 / radius
                } else {
                    -1.0 / radius
                }
            }
            other => {
                return Err(TrackError::BadSegment {
                    row: *line,
                    message: format!("unknown type `{other}`: expected `straight`, `left` or `right` (or `start` on the first row)"),
                })
            }
        };
        segs.push(Segment {
            length_m: length,
            curvature_per_m: k,
            row: *line,
        });
        dist += length;
        if let Some(z) = opt(cz)? {
            elev_d.push(dist);
            elev_z.push(z);
        }
    }
    if segs.len() < 2 {
        return Err(TrackError::TooFewRows {
            rows: segs.len(),
            min_rows: 2,
        });
    }
    // Refuse an over-long lap before sampling it (two samples a metre).
    if dist > super::MAX_LAP_LENGTH_M {
        return Err(TrackError::TooLong {
            length_m: dist,
            max_m: super::MAX_LAP_LENGTH_M,
        });
    }
    if elev_d.last().copied() != Some(dist) {
        elev_d.push(dist);
        elev_z.push(*elev_z.last().unwrap_or(&0.0));
    }
    let (d, k, rows, z, c) = sample(&segs, &elev_d, &elev_z);
    let columns = [
        ("type", "segment kind (start, straight, left, right)", ""),
        ("length_m", "segment length", "m"),
        ("radius_m", "corner radius", "m"),
        ("elevation_m", "elevation at the segment's end", "m"),
    ]
    .iter()
    .map(|(c, u, n)| TrackColumn {
        column: (*c).into(),
        used_for: (*u).into(),
        unit: (*n).into(),
    })
    .collect();
    Ok(RawTrack {
        name: name.into(),
        format: "segments".into(),
        distance_m: d,
        elevation_m: z,
        rows,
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
        notes: Vec::new(),
    })
}

/// Write a track as a segment table: runs of equal curvature and near-equal grade become
/// one segment (straight where |κ| < `straight_below_per_m`), each with its end elevation. Exact for
/// authored laps (numbers are written in full precision); for measured laps it gives one
/// short segment per change of curvature, and the plan integrated from it closes only
/// as well as the measured curvature integrates (a few metres).
pub fn write(track: &Track, straight_below_per_m: f64) -> String {
    let mut s = String::from("# Segment table written by Mileage Studio\n");
    let _ = writeln!(s, "# from: {} ({})", track.name, track.format);
    s.push_str("type,length_m,radius_m,elevation_m\n");
    let _ = writeln!(s, "start,,,{}", track.elevation_m[0]);
    let n = track.steps();
    let class = |k: f64| {
        if k.abs() < straight_below_per_m {
            0.0
        } else {
            k
        }
    };
    let mut a = 0;
    while a < n {
        let ka = class(track.curvature_per_m[a]);
        let mut b = a + 1;
        // A segment also ends where the grade changes by more than 0.05 %, so the
        // elevation points keep the profile's shape.
        let ga = track.grade_rad[a];
        while b < n
            && (class(track.curvature_per_m[b]) - ka).abs() <= 1e-9 * ka.abs().max(1e-9)
            && (track.grade_rad[b] - ga).abs() <= 5e-4
        {
            b += 1;
        }
        let len = (b - a) as f64 * track.step_m;
        let z = track.elevation_m[b];
        if ka == 0.0 {
            let _ = writeln!(s, "straight,{len},,{z}");
        } else {
            let hand = if ka > 0.0 { "left" } else { "right" };
            let _ = writeln!(s, "{hand},{len},{},{z}", 1.0 / ka.abs());
        }
        a = b;
    }
    s
}
