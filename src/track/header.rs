//! Header recognition for the track readers: what a column's name stands for (latitude,
//! longitude, east, north, altitude, distance, a lap number) under any of its usual
//! spellings, and the unit its header gives (`(km)`, `[m]`, `_km`, ` ft`), or none.

/// What a column of a track table holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// Latitude, degrees north.
    Latitude,
    /// Longitude, degrees east.
    Longitude,
    /// East coordinate (UTM easting, local x), a length.
    East,
    /// North coordinate (UTM northing, local y), a length.
    North,
    /// Altitude or elevation, a length.
    Altitude,
    /// Distance along the lap, a length.
    Distance,
    /// A lap number (in a logged lap's file).
    Lap,
}

impl Role {
    /// The role in words, for the summary.
    pub(crate) fn words(self) -> &'static str {
        match self {
            Role::Latitude => "latitude",
            Role::Longitude => "longitude",
            Role::East => "east coordinate",
            Role::North => "north coordinate",
            Role::Altitude => "elevation",
            Role::Distance => "distance along the lap",
            Role::Lap => "lap number",
        }
    }

    /// Whether the role is an angle (degrees) rather than a length.
    fn is_angle(self) -> bool {
        matches!(self, Role::Latitude | Role::Longitude)
    }
}

/// Names (normalised: lower case, `_` for spaces, dashes and dots) each role goes by.
const NAMES: &[(Role, &[&str])] = &[
    (
        Role::Latitude,
        &[
            "lat",
            "latitude",
            "laty",
            "lat_y",
            "gps_lat",
            "gps_latitude",
            "latitude_y",
            "position_lat",
        ],
    ),
    (
        Role::Longitude,
        &[
            "lon",
            "lng",
            "long",
            "longitude",
            "longx",
            "long_x",
            "lon_x",
            "lng_x",
            "gps_lon",
            "gps_lng",
            "gps_long",
            "gps_longitude",
            "longitude_x",
            "position_long",
        ],
    ),
    (
        Role::East,
        &[
            "utmx",
            "utm_x",
            "utm_e",
            "utm_east",
            "utm_easting",
            "easting",
            "east",
            "x",
            "pos_x",
            "position_x",
        ],
    ),
    (
        Role::North,
        &[
            "utmy",
            "utm_y",
            "utm_n",
            "utm_north",
            "utm_northing",
            "northing",
            "north",
            "y",
            "pos_y",
            "position_y",
        ],
    ),
    (
        Role::Altitude,
        &[
            "alt",
            "altitude",
            "elevation",
            "elev",
            "ele",
            "height",
            "z",
            "gps_alt",
            "gps_altitude",
            "altitude_msl",
            "alt_msl",
            "elevation_msl",
            "pos_z",
        ],
    ),
    (
        Role::Distance,
        &[
            "distance",
            "dist",
            "s",
            "distance_from_lap_line",
            "distance_from_start",
            "distance_along_lap",
            "lap_distance",
            "lapdist",
            "cumulative_distance",
            "cum_distance",
            "chainage",
            "station",
        ],
    ),
    (
        Role::Lap,
        &[
            "lap",
            "lap_number",
            "lap_no",
            "lap_nr",
            "lap_#",
            "lapnumber",
            "lap_index",
        ],
    ),
];

/// Lengths the studio reads: (spelling, metres per unit, shown as).
const LENGTH_UNITS: &[(&str, f64, &str)] = &[
    ("m", 1.0, "m"),
    ("meter", 1.0, "m"),
    ("meters", 1.0, "m"),
    ("metre", 1.0, "m"),
    ("metres", 1.0, "m"),
    ("km", 1000.0, "km"),
    ("kilometer", 1000.0, "km"),
    ("kilometers", 1000.0, "km"),
    ("kilometre", 1000.0, "km"),
    ("kilometres", 1000.0, "km"),
    ("ft", 0.3048, "ft"),
    ("feet", 0.3048, "ft"),
    ("foot", 0.3048, "ft"),
    ("mi", 1609.344, "mi"),
    ("mile", 1609.344, "mi"),
    ("miles", 1609.344, "mi"),
    ("cm", 0.01, "cm"),
    ("mm", 0.001, "mm"),
];

/// Angles the studio reads for latitude and longitude (degrees only).
const ANGLE_UNITS: &[&str] = &[
    "deg",
    "degree",
    "degrees",
    "°",
    "dd",
    "decimal_degrees",
    "º",
];

/// The unit a header gives a column.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Unit {
    /// None given.
    Missing,
    /// A length: metres per unit and how it is shown.
    Length(f64, &'static str),
    /// Degrees.
    Degrees,
    /// A unit the studio does not read for this role (as written).
    Unknown(String),
}

/// A recognised header cell.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Heading {
    /// Its index in the header.
    pub index: usize,
    /// What it holds.
    pub role: Role,
    /// Its unit.
    pub unit: Unit,
}

/// Lower case, quotes gone, spaces, dashes and dots as `_`, no `_` at the ends.
fn normalise(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.trim().trim_matches('"').chars() {
        let c = c.to_lowercase().next().unwrap_or(c);
        if c == ' ' || c == '-' || c == '.' {
            if !out.ends_with('_') {
                out.push('_');
            }
        } else {
            out.push(c);
        }
    }
    out.trim_matches('_').to_string()
}

/// The role a normalised base name stands for.
fn role_of(base: &str) -> Option<Role> {
    NAMES
        .iter()
        .find(|(_, names)| names.contains(&base))
        .map(|(r, _)| *r)
}

/// The unit text read for a role.
fn unit_of(role: Role, text: &str) -> Unit {
    let t = normalise(text);
    if t.is_empty() {
        return Unit::Missing;
    }
    if role.is_angle() {
        return if ANGLE_UNITS.contains(&t.as_str()) {
            Unit::Degrees
        } else {
            Unit::Unknown(text.trim().to_string())
        };
    }
    if role == Role::Lap {
        return Unit::Missing;
    }
    match LENGTH_UNITS.iter().find(|(s, ..)| *s == t) {
        Some((_, f, shown)) => Unit::Length(*f, shown),
        None => Unit::Unknown(text.trim().to_string()),
    }
}

/// What a header cell stands for and its unit: `altitude (m)`, `Distance [km]`,
/// `distance_km`, `Latitude (deg)`, `UTMX`. `None` for a column that is none of the
/// roles (an id, a time, a speed…).
pub(crate) fn recognise(index: usize, cell: &str) -> Option<Heading> {
    let raw = cell.trim().trim_matches('"').trim();
    // A unit in brackets: `name (unit)` or `name [unit]`.
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let (Some(a), true) = (raw.rfind(open), raw.ends_with(close)) {
            let base = normalise(&raw[..a]);
            if let Some(role) = role_of(&base) {
                let unit = unit_of(role, &raw[a + 1..raw.len() - 1]);
                return Some(Heading { index, role, unit });
            }
        }
    }
    let n = normalise(raw);
    if let Some(role) = role_of(&n) {
        return Some(Heading {
            index,
            role,
            unit: Unit::Missing,
        });
    }
    // A unit as a suffix: `distance_km`, `alt m`, `lat_deg`.
    let (base, suffix) = n.rsplit_once('_')?;
    let role = role_of(base)?;
    match unit_of(role, suffix) {
        Unit::Unknown(_) | Unit::Missing => None,
        unit => Some(Heading { index, role, unit }),
    }
}

/// The unit in words, for the summary (`m`, `km`, `deg`, or `no unit given`).
pub(crate) fn unit_words(unit: &Unit) -> String {
    match unit {
        Unit::Missing => "no unit given".into(),
        Unit::Length(_, s) => (*s).into(),
        Unit::Degrees => "deg".into(),
        Unit::Unknown(s) => s.clone(),
    }
}

/// The lengths the studio reads, for messages (`m, km, ft, mi, cm, mm`).
pub(crate) fn length_units_words() -> String {
    let mut shown: Vec<&str> = Vec::new();
    for (_, _, s) in LENGTH_UNITS {
        if !shown.contains(s) {
            shown.push(s);
        }
    }
    shown.join(", ")
}

/// Every distinct length unit: (metres per unit, shown as).
pub(crate) fn length_units() -> Vec<(f64, &'static str)> {
    let mut out: Vec<(f64, &'static str)> = Vec::new();
    for (_, f, s) in LENGTH_UNITS {
        if !out.iter().any(|(_, t)| t == s) {
            out.push((*f, s));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(cell: &str) -> Option<(Role, Unit)> {
        recognise(0, cell).map(|h| (h.role, h.unit))
    }

    #[test]
    fn usual_names_and_units() {
        assert_eq!(
            r("altitude (m)"),
            Some((Role::Altitude, Unit::Length(1.0, "m")))
        );
        assert_eq!(
            r("distance (km)"),
            Some((Role::Distance, Unit::Length(1000.0, "km")))
        );
        assert_eq!(
            r("Distance [km]"),
            Some((Role::Distance, Unit::Length(1000.0, "km")))
        );
        assert_eq!(
            r("distance_km"),
            Some((Role::Distance, Unit::Length(1000.0, "km")))
        );
        assert_eq!(r("Latitude (deg)"), Some((Role::Latitude, Unit::Degrees)));
        assert_eq!(r("\"lng\""), Some((Role::Longitude, Unit::Missing)));
        assert_eq!(r("UTMX"), Some((Role::East, Unit::Missing)));
        assert_eq!(
            r("Distance from Lap Line (m)"),
            Some((Role::Distance, Unit::Length(1.0, "m")))
        );
        assert_eq!(
            r("Elevation (ft)"),
            Some((Role::Altitude, Unit::Length(0.3048, "ft")))
        );
        assert_eq!(r("x (m)"), Some((Role::East, Unit::Length(1.0, "m"))));
        assert_eq!(r("lap_number"), Some((Role::Lap, Unit::Missing)));
        assert_eq!(
            r("altitude (furlongs)"),
            Some((Role::Altitude, Unit::Unknown("furlongs".into())))
        );
        assert_eq!(r("Id"), None);
        assert_eq!(r("speed (km/h)"), None);
        assert_eq!(r("time"), None);
    }
}
