//! GPX as a log: the track points of every track and segment, in order (or the first
//! route's points), each with latitude/longitude, `<time>` and a speed. The speed is the
//! GPX 1.0 `<speed>` element or, in GPX 1.1, any extension element whose local name is
//! `speed` (Garmin's `gpxtpx:speed`, say), in m/s as GPX defines it; `power` and
//! `current` extension elements are read too (W, A). A file with times but no speeds gets
//! its speed from the positions (central differences, noted): noisier than a logged
//! speed, but usable for an overlay.
//!
//! Structure and times are read by the `gpx` crate; the extension elements, which it
//! skips, by a light scan of each `<trkpt>` element's text.

use super::cells::parse_iso8601;
use super::{Channel, ColumnUse, Log, LogError, LogFormat, LogSample};

/// Mean Earth radius for the speed-from-positions fallback, m.
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// Extension values found in one point element: (speed m/s, power W, current A).
type Extras = (Option<f64>, Option<f64>, Option<f64>);

/// Read a GPX log.
pub fn read(name: &str, text: &str) -> Result<Log, LogError> {
    let g = ::gpx::read(text.as_bytes()).map_err(|e| LogError::Gpx(e.to_string()))?;
    let (points, tag): (Vec<::gpx::Waypoint>, &str) = if !g.tracks.is_empty() {
        (
            g.tracks
                .iter()
                .flat_map(|t| t.segments.iter().flat_map(|s| s.points.iter().cloned()))
                .collect(),
            "trkpt",
        )
    } else if let Some(r) = g.routes.first() {
        (r.points.clone(), "rtept")
    } else {
        return Err(LogError::Gpx(
            "no track (<trk>) or route (<rte>) in the file".into(),
        ));
    };
    let mut notes = Vec::new();
    let extras = scan_extensions(text, tag);
    let extras = if extras.len() == points.len() {
        extras
    } else {
        notes.push(format!(
            "extension elements ignored: {} <{tag}> elements in the text but {} points parsed",
            extras.len(),
            points.len()
        ));
        vec![(None, None, None); points.len()]
    };
    let mut samples = Vec::with_capacity(points.len());
    let mut t0: Option<f64> = None;
    let mut any_speed = false;
    let (mut any_power, mut any_current, mut any_time) = (false, false, false);
    for (k, (w, (sp_ext, p_ext, i_ext))) in points.iter().zip(extras).enumerate() {
        let line = k + 1;
        let p = w.point();
        let (lon, lat) = (p.x(), p.y());
        let time_s = match &w.time {
            None => None,
            Some(t) => {
                let text = t.format().map_err(|e| LogError::Gpx(e.to_string()))?;
                let (v, _) = parse_iso8601(&text).ok_or_else(|| LogError::BadTime {
                    line,
                    column: "time".into(),
                    text: text.clone(),
                })?;
                any_time = true;
                Some(v - *t0.get_or_insert(v))
            }
        };
        let speed = w.speed.or(sp_ext);
        any_speed |= speed.is_some();
        any_power |= p_ext.is_some();
        any_current |= i_ext.is_some();
        let mut s = LogSample::new(line, speed.unwrap_or(f64::NAN));
        s.time_s = time_s;
        s.lat_deg = Some(lat);
        s.lon_deg = Some(lon);
        s.power_w = p_ext;
        s.current_a = i_ext;
        samples.push(s);
    }
    if !any_speed {
        if !any_time || samples.iter().any(|s| s.time_s.is_none()) {
            return Err(LogError::NoSpeed {
                found: "GPX points without <speed> or a speed extension, and without a <time> on every point to derive one".into(),
            });
        }
        speeds_from_positions(&mut samples);
        notes.push(
            "no speed in the file: speeds derived from positions and times (central differences)"
                .into(),
        );
    } else if let Some(s) = samples.iter().find(|s| s.speed_mps.is_nan()) {
        return Err(LogError::Gpx(format!(
            "track point {} has no speed while others do: every point needs one",
            s.line
        )));
    }
    let mut columns = vec![
        ColumnUse {
            column: "lat".into(),
            channel: Channel::Latitude,
            unit: "deg".into(),
            source: None,
        },
        ColumnUse {
            column: "lon".into(),
            channel: Channel::Longitude,
            unit: "deg".into(),
            source: None,
        },
        ColumnUse {
            column: if any_speed {
                "speed"
            } else {
                "(from positions)"
            }
            .into(),
            channel: Channel::Speed,
            unit: "m/s".into(),
            source: None,
        },
    ];
    if any_time {
        columns.push(ColumnUse {
            column: "time".into(),
            channel: Channel::Time,
            unit: "ISO-8601".into(),
            source: None,
        });
    }
    if any_power {
        columns.push(ColumnUse {
            column: "power".into(),
            channel: Channel::Power,
            unit: "W".into(),
            source: None,
        });
    }
    if any_current {
        columns.push(ColumnUse {
            column: "current".into(),
            channel: Channel::Current,
            unit: "A".into(),
            source: None,
        });
    }
    Log {
        name: name.into(),
        format: LogFormat::Gpx,
        samples,
        columns,
        consumption_column: None,
        start_unix_s: t0,
        skipped_rows: 0,
        notes,
        markers: Vec::new(),
        distance_source: None,
    }
    .checked()
}

/// Central-difference speeds from positions and times (one-sided at the ends).
fn speeds_from_positions(samples: &mut [LogSample]) {
    let n = samples.len();
    let dist = |a: &LogSample, b: &LogSample| -> f64 {
        let (Some((la, oa)), Some((lb, ob))) = (a.lat_lon(), b.lat_lon()) else {
            return 0.0;
        };
        let coslat = crate::math::cos((0.5 * (la + lb)).to_radians());
        let e = (ob - oa).to_radians() * coslat * EARTH_RADIUS_M;
        let nn = (lb - la).to_radians() * EARTH_RADIUS_M;
        (e * e + nn * nn).sqrt()
    };
    let speeds: Vec<f64> = (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            let dt = samples[b].time_s.unwrap_or(0.0) - samples[a].time_s.unwrap_or(0.0);
            if dt > 0.0 {
                dist(&samples[a], &samples[b]) / dt
            } else {
                0.0
            }
        })
        .collect();
    for (s, v) in samples.iter_mut().zip(speeds) {
        s.speed_mps = v;
    }
}

/// For each `<tag …>` element in order, the numbers in its `speed`, `power` and `current`
/// child elements (any namespace prefix).
fn scan_extensions(text: &str, tag: &str) -> Vec<Extras> {
    let open = format!("<{tag}");
    let close = format!("</{tag}>");
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(a) = rest.find(&open) {
        let after = &rest[a + open.len()..];
        // Must be the element itself, not `<trkptx`.
        if !after.starts_with([' ', '>', '\t', '\n', '\r', '/']) {
            rest = after;
            continue;
        }
        let start_tag_end = after.find('>').unwrap_or(after.len());
        let self_closing = after[..start_tag_end].ends_with('/');
        let body_end = if self_closing {
            start_tag_end
        } else {
            after.find(&close).unwrap_or(after.len())
        };
        let body = &after[..body_end];
        out.push((
            child_number(body, "speed"),
            child_number(body, "power"),
            child_number(body, "current"),
        ));
        rest = &after[body_end..];
    }
    out
}

/// The number inside the first child element whose local name is `local`.
fn child_number(body: &str, local: &str) -> Option<f64> {
    let mut rest = body;
    while let Some(a) = rest.find('<') {
        let after = &rest[a + 1..];
        let end = after
            .find(['>', ' ', '/', '\t', '\n'])
            .unwrap_or(after.len());
        let name = &after[..end];
        let lname = name.rsplit(':').next().unwrap_or(name);
        if !name.starts_with('/') && lname.eq_ignore_ascii_case(local) {
            let gt = after.find('>')?;
            let content = &after[gt + 1..];
            let lt = content.find('<').unwrap_or(content.len());
            return content[..lt].trim().parse().ok();
        }
        rest = after;
    }
    None
}
