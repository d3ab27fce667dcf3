//! A track table whose header names its columns (the organisers' files of other regions,
//! a spreadsheet's export, a logger's track points): position as latitude/longitude or
//! as east/north (UTM or local), optional altitude and distance columns, units read from
//! the header. Where a length has no unit, the positions decide it when they can (a
//! distance column ending at 3.676 beside a 3,676 m path is in km) and the summary says
//! what was assumed; where they cannot, the import is refused naming the column and the
//! units it could be. See `tracks/README.md`.

use super::header::{self, recognise, Heading, Role, Unit};
use super::text::{self, Table};
use super::{Plan, RawTrack, TrackColumn};
use crate::error::TrackError;

/// Mean Earth radius of the local projection, m (as the GPX reader's).
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// How far a length column may be from what the positions say and still agree (10 %:
/// chords cut corners, and a distance column may be measured along another line).
const AGREE: f64 = 0.10;

/// The format's name in words, for messages.
const FORMAT: &str = "a track table whose header names its columns";

/// What a table needs, for messages.
const EXPECTED: &str = "lat/latitude and lon/lng/longitude (degrees), or UTMX/easting/x and UTMY/northing/y (metres), with optional altitude/elevation and distance columns";

/// Read a header-named track table from text (comma, tab or semicolon separated).
pub fn read(name: &str, text: &str) -> Result<RawTrack, TrackError> {
    from_table(name, &text::read_table(text)?)
}

/// Whether a header line names a position (a latitude or a longitude, or east and north)
/// under any separator: such a file goes to this reader.
pub(crate) fn looks_like(header_line: &str) -> bool {
    [',', '\t', ';'].iter().any(|&sep| {
        let roles: Vec<Role> = text::split_line(header_line, sep)
            .iter()
            .enumerate()
            .filter_map(|(i, c)| recognise(i, c).map(|h| h.role))
            .collect();
        let has = |r| roles.contains(&r);
        // Half a latitude/longitude pair comes here too, to be told what is missing.
        has(Role::Latitude) || has(Role::Longitude) || (has(Role::East) && has(Role::North))
    })
}

/// The recognised columns of a header: the first of each role, and the columns used.
struct Columns {
    lat: Option<Heading>,
    lon: Option<Heading>,
    east: Option<Heading>,
    north: Option<Heading>,
    alt: Option<Heading>,
    dist: Option<Heading>,
    /// What each header cell was read as.
    uses: Vec<TrackColumn>,
}

impl Columns {
    fn of(header: &[String]) -> Columns {
        let mut taken: Vec<Heading> = Vec::new();
        let mut uses = Vec::with_capacity(header.len());
        for (i, cell) in header.iter().enumerate() {
            let h = recognise(i, cell).filter(|h| h.role != Role::Lap);
            let (used_for, unit) = match h {
                Some(h) if !taken.iter().any(|t| t.role == h.role) => {
                    // Latitude and longitude are read in degrees, the one unit they have.
                    let u = match (&h.unit, h.role) {
                        (Unit::Missing, Role::Latitude | Role::Longitude) => "deg".to_string(),
                        (u, _) => header::unit_words(u),
                    };
                    let used_for = h.role.words().to_string();
                    taken.push(h);
                    (used_for, u)
                }
                Some(h) => (
                    format!("not used (a second {} column)", h.role.words()),
                    String::new(),
                ),
                None => ("not used".to_string(), String::new()),
            };
            uses.push(TrackColumn {
                column: cell.clone(),
                used_for,
                unit,
            });
        }
        let pick = |r: Role| taken.iter().find(|h| h.role == r).cloned();
        Columns {
            lat: pick(Role::Latitude),
            lon: pick(Role::Longitude),
            east: pick(Role::East),
            north: pick(Role::North),
            alt: pick(Role::Altitude),
            dist: pick(Role::Distance),
            uses,
        }
    }

    fn set_unit(&mut self, index: usize, unit: String) {
        if let Some(u) = self.uses.get_mut(index) {
            u.unit = unit;
        }
    }
}

/// A length column's unit as given: metres per unit, or `None` when the header gives none.
fn length_factor(h: &Heading, name: &str) -> Result<Option<f64>, TrackError> {
    let written = match &h.unit {
        Unit::Missing => return Ok(None),
        Unit::Length(f, _) => return Ok(Some(*f)),
        Unit::Unknown(u) => u.clone(),
        Unit::Degrees => "deg".to_string(),
    };
    Err(TrackError::Column {
        column: name.into(),
        message: format!(
            "the unit `{written}` is not a length the studio reads; write one of {} in the header, e.g. `{name} (m)`",
            header::length_units_words()
        ),
    })
}

/// The unit of a length column with no unit in its header, decided by comparing what it
/// spans with what the positions say (`span` in the column's numbers, `path_m` in metres).
fn decide_unit(
    column: &str,
    span: f64,
    path_m: f64,
    what: &str,
) -> Result<(f64, &'static str), TrackError> {
    let units = header::length_units();
    let fits: Vec<(f64, &str)> = units
        .iter()
        .copied()
        .filter(|(f, _)| ((span * f) - path_m).abs() <= AGREE * path_m)
        .collect();
    match fits.as_slice() {
        [one] => Ok(*one),
        _ => {
            let each: Vec<String> = units
                .iter()
                .map(|(f, s)| format!("in {s} {:.0} m", span * f))
                .collect();
            Err(TrackError::Column {
                column: column.into(),
                message: format!(
                    "no unit in the header, and what it spans ({span}) matches no unit against {what} ({path_m:.0} m): {}; write its unit in the header, e.g. `{column} (m)` or `{column} (km)`",
                    each.join(", ")
                ),
            })
        }
    }
}

/// Plan length of a polyline, m.
fn path_length(c: &[[f64; 2]]) -> f64 {
    c.windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// Read a header-named track table (from text or a workbook's sheet) into samples.
pub(crate) fn from_table(name: &str, table: &Table) -> Result<RawTrack, TrackError> {
    let mut cols = Columns::of(&table.header);
    let header_text = table.header.join(",");
    let has_geo = cols.lat.is_some() && cols.lon.is_some();
    let has_grid = cols.east.is_some() && cols.north.is_some();
    if !has_geo && !has_grid {
        let half = match (&cols.lat, &cols.lon, &cols.east, &cols.north) {
            (Some(_), None, ..) => "a latitude column but no longitude".to_string(),
            (None, Some(_), ..) => "a longitude column but no latitude".to_string(),
            (_, _, Some(_), None) => "an east column but no north".to_string(),
            (_, _, None, Some(_)) => "a north column but no east".to_string(),
            _ => "no position".to_string(),
        };
        return Err(TrackError::MissingColumn {
            column: format!("position ({half})"),
            found: header_text,
            format: FORMAT.into(),
            expected: EXPECTED.into(),
        });
    }
    let decimal_comma = table.decimal_comma;
    let head = |h: &Heading| table.header[h.index].clone();
    for h in [&cols.lat, &cols.lon].into_iter().flatten() {
        if let Unit::Unknown(u) = &h.unit {
            return Err(TrackError::Column {
                column: head(h),
                message: format!(
                    "the unit `{u}` is not one the studio reads for a {}: degrees (`deg`, `°`, or no unit)",
                    h.role.words()
                ),
            });
        }
    }
    let grid_factor = match (&cols.east, &cols.north) {
        (Some(e), Some(n)) if has_grid => {
            let fe = length_factor(e, &head(e))?;
            let fn_ = length_factor(n, &head(n))?;
            if let (Some(a), Some(b)) = (fe, fn_) {
                if a != b {
                    return Err(TrackError::Column {
                        column: head(n),
                        message: format!(
                            "its unit differs from `{}`'s: east and north must be in the same unit",
                            head(e)
                        ),
                    });
                }
            }
            fe.or(fn_)
        }
        _ => None,
    };
    let alt_factor = match &cols.alt {
        Some(a) => length_factor(a, &head(a))?,
        None => None,
    };
    let dist_factor = match &cols.dist {
        Some(d) => length_factor(d, &head(d))?,
        None => None,
    };

    // The values, row by row.
    let n = table.rows.len();
    let (mut geo, mut grid, mut alt, mut dist, mut rows) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    for (line, cells) in &table.rows {
        let get = |h: &Heading| {
            text::number(
                cells.get(h.index).map_or("", String::as_str),
                *line,
                &table.header[h.index],
                decimal_comma,
            )
        };
        if let (Some(la), Some(lo)) = (&cols.lat, &cols.lon) {
            let (lat, lon) = (get(la)?, get(lo)?);
            for (v, h, max) in [(lat, la, 90.0), (lon, lo, 180.0)] {
                if v.abs() > max {
                    return Err(TrackError::SampleOutOfRange {
                        row: *line,
                        column: table.header[h.index].clone(),
                        value: v,
                        valid: format!("[-{max}, {max}] degrees"),
                    });
                }
            }
            geo.push([lon, lat]);
        }
        if let (Some(e), Some(nn)) = (&cols.east, &cols.north) {
            grid.push([get(e)?, get(nn)?]);
        }
        if let Some(a) = &cols.alt {
            alt.push(get(a)?);
        }
        if let Some(d) = &cols.dist {
            dist.push(get(d)?);
        }
        rows.push(*line);
    }
    let mut notes = vec![format!(
        "read as a {}-separated table{} (header on line {})",
        table.separator,
        if decimal_comma {
            " with decimal commas"
        } else {
            ""
        },
        table.header_line
    )];
    if table.separator == "sheet" {
        notes[0] = format!(
            "read from the sheet's table (header on row {})",
            table.header_line
        );
    }

    // The plan in metres, relative to the first row.
    let origin = geo.first().copied();
    let geo_plan: Vec<[f64; 2]> = match origin {
        Some([lon0, lat0]) => {
            let coslat = crate::math::cos(lat0.to_radians());
            geo.iter()
                .map(|[lon, lat]| {
                    [
                        (lon - lon0).to_radians() * coslat * EARTH_RADIUS_M,
                        (lat - lat0).to_radians() * EARTH_RADIUS_M,
                    ]
                })
                .collect()
        }
        None => Vec::new(),
    };
    let plan: Vec<[f64; 2]> = if has_grid {
        let (e, nn) = (
            cols.east.clone().expect("has_grid"),
            cols.north.clone().expect("has_grid"),
        );
        let raw: Vec<[f64; 2]> = grid
            .iter()
            .map(|p| [p[0] - grid[0][0], p[1] - grid[0][1]])
            .collect();
        let f = match grid_factor {
            Some(f) => f,
            None => {
                // No unit: the latitude/longitude path or the distance column decides.
                let span = path_length(&raw);
                let (f, shown, by) = if has_geo {
                    let (f, s) = decide_unit(
                        &head(&e),
                        span,
                        path_length(&geo_plan),
                        "the path of the latitude/longitude columns",
                    )?;
                    (f, s, "the latitude/longitude path")
                } else if let (Some(df), Some(d)) = (dist_factor, dist.last()) {
                    let (f, s) =
                        decide_unit(&head(&e), span, (d - dist[0]) * df, "the distance column")?;
                    (f, s, "the distance column")
                } else {
                    (1.0, "m", "")
                };
                let why = if by.is_empty() {
                    format!(
                        "no unit in the header: read as metres (write `{} (km)` or `(ft)` if not)",
                        head(&e)
                    )
                } else {
                    format!("no unit in the header: {shown}, from {by}")
                };
                notes.push(format!("`{}` and `{}`: {why}", head(&e), head(&nn)));
                cols.set_unit(e.index, format!("{shown} (assumed: {why})"));
                cols.set_unit(nn.index, format!("{shown} (assumed)"));
                f
            }
        };
        raw.iter().map(|p| [p[0] * f, p[1] * f]).collect()
    } else {
        geo_plan
    };
    if has_geo && has_grid {
        notes.push("the plan is taken from the east/north columns; latitude/longitude of the first row place it on the map".into());
    }
    let path_m = path_length(&plan);

    // Elevation.
    let elevation_m: Vec<f64> = match (&cols.alt, alt_factor) {
        (None, _) => {
            notes.push("no altitude or elevation column: the track is flat (0 m)".into());
            vec![0.0; rows.len()]
        }
        (Some(a), Some(f)) => {
            let _ = a;
            alt.iter().map(|z| z * f).collect()
        }
        (Some(a), None) => {
            let why = format!(
                "no unit in the header: read as metres (write `{} (ft)` in the header for feet)",
                head(a)
            );
            notes.push(format!("`{}`: {why}", head(a)));
            cols.set_unit(a.index, format!("m (assumed: {why})"));
            alt.clone()
        }
    };

    // Distance along the lap: the file's when it increases, else from the positions.
    let mut distance_m: Vec<f64> = Vec::new();
    if let Some(d) = cols.dist.clone() {
        let span = dist.last().copied().unwrap_or(0.0) - dist[0];
        let f = match dist_factor {
            Some(f) => {
                if path_m > 0.0 && (span * f - path_m).abs() > AGREE * path_m {
                    return Err(TrackError::Column {
                        column: head(&d),
                        message: format!(
                            "it runs over {:.1} m but the positions give a path of {path_m:.1} m; check the column and the unit in its header",
                            span * f
                        ),
                    });
                }
                f
            }
            None => {
                let (f, shown) =
                    decide_unit(&head(&d), span, path_m, "the path the positions give")?;
                let why = format!(
                    "no unit in the header: {shown}, since it ends at {} beside a path of {path_m:.1} m from the positions",
                    dist.last().copied().unwrap_or(0.0)
                );
                notes.push(format!("`{}`: {why}", head(&d)));
                cols.set_unit(d.index, format!("{shown} (assumed: {why})"));
                f
            }
        };
        let converted: Vec<f64> = dist.iter().map(|x| (x - dist[0]) * f).collect();
        match converted.windows(2).position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater)) {
            None => distance_m = converted,
            Some(k) => notes.push(format!(
                "`{}` does not increase at line {} ({} after {}): the distances are taken from the positions (the column only set its unit)",
                head(&d),
                rows[k + 1],
                dist[k + 1],
                dist[k]
            )),
        }
    }
    let (mut keep_plan, mut keep_z, mut keep_rows) = (Vec::new(), Vec::new(), Vec::new());
    if distance_m.is_empty() {
        let mut repeated = 0usize;
        let mut s = 0.0;
        for (k, p) in plan.iter().enumerate() {
            if let Some(q) = keep_plan.last() {
                let q: &[f64; 2] = q;
                let step = (p[0] - q[0]).hypot(p[1] - q[1]);
                if step < 1e-6 {
                    repeated += 1;
                    continue;
                }
                s += step;
            }
            distance_m.push(s);
            keep_plan.push(*p);
            keep_z.push(elevation_m[k]);
            keep_rows.push(rows[k]);
        }
        if repeated > 0 {
            notes.push(format!(
                "{repeated} rows repeat the previous position and were skipped"
            ));
        }
    } else {
        (keep_plan, keep_z, keep_rows) = (plan, elevation_m, rows);
    }
    let ends_at_start = match (keep_plan.first(), keep_plan.last()) {
        (Some(a), Some(b)) if keep_plan.len() > 2 => (a[0] - b[0]).hypot(a[1] - b[1]) < 0.5,
        _ => false,
    };
    Ok(RawTrack {
        name: name.into(),
        format: "table".into(),
        distance_m,
        elevation_m: keep_z,
        rows: keep_rows,
        plan: Plan::Coordinates(keep_plan),
        origin_lon_lat: origin,
        plan_oriented: true,
        ends_at_start,
        exact_plan: false,
        columns: cols.uses,
        notes,
    })
}
