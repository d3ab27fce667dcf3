//! Header recognition: which channel (speed, place, time, current, …) a column's name
//! stands for and in which unit ([`recognise`]), and the recognised columns of a header
//! ([`ColumnMap`]), shared by the CSV and RaceChrono readers.

use super::{Channel, ColumnUse, LogError, SpeedUnit};

/// How a recognised column's values become SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Scale {
    /// Multiply by this factor.
    Factor(f64),
    /// A time: seconds times the factor if numeric, else ISO-8601.
    Time(f64),
    /// Kept as logged.
    Raw,
}

/// A recognised column: its index, what it is, and its scale.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Recognised {
    pub index: usize,
    pub channel: Channel,
    pub scale: Scale,
    pub use_: ColumnUse,
    /// A speed whose header names no unit and for which none was chosen: read with factor
    /// 1 so the refusal can say what the log suggests, then refused.
    pub unit_missing: bool,
}

/// Names (normalised: lower case, `_` for spaces and dashes) that each channel goes by.
const NAMES: &[(Channel, &[&str])] = &[
    (
        Channel::Latitude,
        &["lat", "latitude", "gps_lat", "gps_latitude", "lat_deg"],
    ),
    (
        Channel::Longitude,
        &[
            "lng",
            "lon",
            "long",
            "longitude",
            "gps_lon",
            "gps_lng",
            "gps_long",
            "gps_longitude",
            "lon_deg",
            "lng_deg",
        ],
    ),
    (
        Channel::Speed,
        &[
            "speed",
            "velocity",
            "gps_speed",
            "speed_gps",
            "vehicle_speed",
            "ground_speed",
        ],
    ),
    (
        Channel::Time,
        &[
            "time",
            "timestamp",
            "elapsed",
            "elapsed_time",
            "datetime",
            "date_time",
            "utc",
            "gps_time",
            "time_utc",
        ],
    ),
    (
        Channel::Distance,
        &[
            "distance",
            "dist",
            "distance_traveled",
            "distance_travelled",
            "lap_distance",
            "position",
        ],
    ),
    (
        Channel::Current,
        &[
            "current",
            "motor_current",
            "battery_current",
            "bus_current",
            "amps",
            "amp",
            "amperes",
            "motor_amps",
            "battery_amps",
        ],
    ),
    (
        Channel::Power,
        &[
            "power",
            "motor_power",
            "electrical_power",
            "battery_power",
            "watts",
            "motor_watts",
        ],
    ),
    (
        Channel::Voltage,
        &[
            "voltage",
            "volts",
            "battery_voltage",
            "pack_voltage",
            "bus_voltage",
            "motor_voltage",
            "joulemeter_voltage",
            "terminal_voltage",
        ],
    ),
    (
        Channel::Lap,
        &[
            "lap",
            "lap_number",
            "lap_#",
            "lap_no",
            "lap_nr",
            "lap_count",
            "lapnumber",
        ],
    ),
    (
        Channel::Ticks,
        &[
            "ticks",
            "tick",
            "wheel_ticks",
            "wheel_tick",
            "pulses",
            "wheel_pulses",
            "encoder",
            "encoder_ticks",
            "hall_ticks",
            "hall_count",
        ],
    ),
];

/// A channel in words, for notes and messages.
pub(crate) fn channel_words(channel: Channel) -> &'static str {
    match channel {
        Channel::Latitude => "latitude",
        Channel::Longitude => "longitude",
        Channel::Speed => "speed",
        Channel::Time => "time",
        Channel::Distance => "distance",
        Channel::Current => "current",
        Channel::Power => "power",
        Channel::Voltage => "voltage",
        Channel::Consumption => "consumption",
        Channel::Lap => "lap number",
        Channel::Ticks => "wheel ticks",
    }
}

/// Units each channel accepts: (spelling, SI factor, shown as).
fn units(channel: Channel) -> &'static [(&'static str, f64, &'static str)] {
    match channel {
        Channel::Speed => &[
            ("km/h", 1.0 / 3.6, "km/h"),
            ("kmh", 1.0 / 3.6, "km/h"),
            ("kph", 1.0 / 3.6, "km/h"),
            ("km_h", 1.0 / 3.6, "km/h"),
            ("m/s", 1.0, "m/s"),
            ("mps", 1.0, "m/s"),
            ("ms", 1.0, "m/s"),
            ("m_s", 1.0, "m/s"),
            ("mph", 0.44704, "mph"),
            ("kn", 0.514_444, "kn"),
            ("kt", 0.514_444, "kn"),
            ("knots", 0.514_444, "kn"),
        ],
        Channel::Time => &[
            ("s", 1.0, "s"),
            ("sec", 1.0, "s"),
            ("seconds", 1.0, "s"),
            ("ms", 1.0e-3, "ms"),
            ("unix_time", 1.0, "s (Unix time)"),
            ("unix", 1.0, "s (Unix time)"),
            ("utc", 1.0, "s"),
            ("iso", 1.0, "ISO-8601"),
        ],
        Channel::Distance => &[("m", 1.0, "m"), ("km", 1000.0, "km")],
        Channel::Current => &[("a", 1.0, "A"), ("ma", 1.0e-3, "mA")],
        Channel::Power => &[("w", 1.0, "W"), ("kw", 1000.0, "kW")],
        Channel::Voltage => &[("v", 1.0, "V"), ("mv", 1.0e-3, "mV")],
        Channel::Latitude | Channel::Longitude => &[
            ("deg", 1.0, "deg"),
            ("°", 1.0, "deg"),
            ("degrees", 1.0, "deg"),
        ],
        Channel::Consumption | Channel::Lap | Channel::Ticks => &[],
    }
}

/// The unit of a column whose header gives none, where the quantity has a conventional
/// one (a speed has none: it is chosen by the user or refused).
fn default_unit(channel: Channel) -> (f64, &'static str) {
    match channel {
        Channel::Speed => (1.0, "(no unit)"),
        Channel::Time => (1.0, "s"),
        Channel::Distance => (1.0, "m"),
        Channel::Current => (1.0, "A"),
        Channel::Power => (1.0, "W"),
        Channel::Voltage => (1.0, "V"),
        Channel::Latitude | Channel::Longitude => (1.0, "deg"),
        Channel::Consumption | Channel::Lap | Channel::Ticks => (1.0, ""),
    }
}

/// Lower case, trimmed, spaces and dashes as `_`.
fn normalise(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.trim().chars() {
        let c = c.to_ascii_lowercase();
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

/// Split `speed (km/h)` / `speed [km/h]` into name and unit.
fn split_unit(header: &str) -> (String, Option<String>) {
    let h = header.trim();
    for (open, close) in [('(', ')'), ('[', ']')] {
        if let (Some(a), Some(b)) = (h.find(open), h.rfind(close)) {
            if b > a {
                let unit = h[a + 1..b].trim().to_ascii_lowercase().replace(' ', "");
                return (normalise(&h[..a]), Some(unit));
            }
        }
    }
    (normalise(h), None)
}

/// Recognise one column from its header text (and, for RaceChrono, its separate unit); a
/// speed without a unit takes `speed_unit` when given, else is marked `unit_missing`.
/// `Ok(None)` for a column that is none of the channels.
pub(crate) fn recognise(
    index: usize,
    header: &str,
    unit_row: Option<&str>,
    speed_unit: Option<SpeedUnit>,
    notes: &mut Vec<String>,
) -> Result<Option<Recognised>, LogError> {
    let (name, mut unit) = split_unit(header);
    if let Some(u) = unit_row.map(str::trim).filter(|u| !u.is_empty()) {
        unit = Some(u.to_ascii_lowercase().replace(' ', "_"));
    }
    if name.starts_with("consumption") || name.starts_with("energy") {
        return Ok(Some(Recognised {
            index,
            channel: Channel::Consumption,
            scale: Scale::Raw,
            use_: ColumnUse {
                column: header.trim().into(),
                channel: Channel::Consumption,
                unit: unit.unwrap_or_default(),
                source: None,
            },
            unit_missing: false,
        }));
    }
    for (channel, names) in NAMES {
        let us = units(*channel);
        // The name alone, or the name with a unit suffix (`speed_kmh`, `time_s`).
        let mut found: Option<Option<String>> = None;
        for base in names.iter() {
            if name == *base {
                found = Some(unit.clone());
                break;
            }
            if let Some(rest) = name.strip_prefix(base).and_then(|r| r.strip_prefix('_')) {
                if us.iter().any(|(u, _, _)| *u == rest) && unit.is_none() {
                    found = Some(Some(rest.to_string()));
                    break;
                }
            }
        }
        let Some(unit) = found else { continue };
        let mut unit_missing = false;
        let (factor, shown) = match unit.as_deref() {
            None if *channel == Channel::Speed => match speed_unit {
                Some(u) => {
                    notes.push(format!(
                        "column `{}` has no unit in its header: read in {} as chosen",
                        header.trim(),
                        u.name()
                    ));
                    (u.mps_per_unit(), u.name().to_string())
                }
                None => {
                    unit_missing = true;
                    (1.0, "(no unit)".to_string())
                }
            },
            None => {
                let (f, shown) = default_unit(*channel);
                (f, shown.to_string())
            }
            Some(_) if us.is_empty() => (1.0, String::new()),
            Some(u) => match us.iter().find(|(s, _, _)| *s == u) {
                Some((_, f, shown)) => (*f, shown.to_string()),
                None => {
                    return Err(LogError::UnknownUnit {
                        column: header.trim().into(),
                        unit: u.into(),
                        valid: us.iter().map(|(s, _, _)| *s).collect::<Vec<_>>().join(", "),
                    })
                }
            },
        };
        let scale = if *channel == Channel::Time {
            Scale::Time(factor)
        } else {
            Scale::Factor(factor)
        };
        return Ok(Some(Recognised {
            index,
            channel: *channel,
            scale,
            use_: ColumnUse {
                column: header.trim().into(),
                channel: *channel,
                unit: shown,
                source: None,
            },
            unit_missing,
        }));
    }
    Ok(None)
}

/// The recognised columns of a header: the first column of each channel is used; later
/// duplicates are noted and ignored (`prefer` may pick a later one, e.g. the GPS speed).
#[derive(Debug, Clone, Default)]
pub(crate) struct ColumnMap {
    pub cols: Vec<Recognised>,
}

impl ColumnMap {
    /// The recognised columns of a header, given as `(index, name, unit)` in the order to
    /// read them (the first column of each channel is used), checked for a speed and a
    /// place ([`ColumnMap::require`]; `found` lists the header for messages).
    pub(crate) fn from_header<'a>(
        columns: impl IntoIterator<Item = (usize, &'a str, Option<&'a str>, Option<&'a str>)>,
        found: &str,
        speed_unit: Option<SpeedUnit>,
        notes: &mut Vec<String>,
    ) -> Result<ColumnMap, LogError> {
        let mut map = ColumnMap::default();
        for (i, name, unit, source) in columns {
            if let Some(mut r) = recognise(i, name, unit, speed_unit, notes)? {
                r.use_.source = source
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(String::from);
                map.push(r, notes);
            }
        }
        map.require(found)?;
        if let (Some(u), Some(r)) = (speed_unit, map.get(Channel::Speed)) {
            if !notes
                .iter()
                .any(|n| n.contains("read in") && n.contains(&r.use_.column))
            {
                notes.push(format!(
                    "the chosen speed unit {} is not used: column `{}` names its own ({})",
                    u.name(),
                    r.use_.column,
                    r.use_.unit
                ));
            }
        }
        Ok(map)
    }

    pub(crate) fn get(&self, channel: Channel) -> Option<&Recognised> {
        self.cols.iter().find(|c| c.channel == channel)
    }

    pub(crate) fn push(&mut self, r: Recognised, notes: &mut Vec<String>) {
        let from = |u: &ColumnUse| {
            u.source
                .as_ref()
                .map_or(String::new(), |s| format!(", source `{s}`"))
        };
        if let Some(first) = self.get(r.channel) {
            notes.push(format!(
                "column `{}` (column {}{}) ignored: `{}` (column {}{}) is read as the {}",
                r.use_.column,
                r.index + 1,
                from(&r.use_),
                first.use_.column,
                first.index + 1,
                from(&first.use_),
                channel_words(r.channel)
            ));
        } else {
            self.cols.push(r);
        }
    }

    /// Check the header has a speed and a place; `found` lists the header for messages.
    pub(crate) fn require(&self, found: &str) -> Result<(), LogError> {
        if self.get(Channel::Speed).is_none() {
            return Err(LogError::NoSpeed {
                found: found.into(),
            });
        }
        match (self.get(Channel::Latitude), self.get(Channel::Longitude)) {
            (Some(a), None) => Err(LogError::HalfPosition {
                present: a.use_.column.clone(),
                missing: "a longitude (`lon`, `lng`, `longitude`)".into(),
                found: found.into(),
            }),
            (None, Some(b)) => Err(LogError::HalfPosition {
                present: b.use_.column.clone(),
                missing: "a latitude (`lat`, `latitude`)".into(),
                found: found.into(),
            }),
            (None, None)
                if self.get(Channel::Distance).is_none()
                    && self.get(Channel::Time).is_none()
                    && self.get(Channel::Ticks).is_none() =>
            {
                Err(LogError::NoPlace {
                    found: found.into(),
                })
            }
            _ => Ok(()),
        }
    }

    pub(crate) fn uses(&self) -> Vec<ColumnUse> {
        let mut v: Vec<&Recognised> = self.cols.iter().collect();
        v.sort_by_key(|r| r.index);
        v.into_iter().map(|r| r.use_.clone()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_give_channel_and_unit() {
        let mut notes = vec![];
        let r = recognise(0, "Speed (km/h)", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.channel, Channel::Speed);
        assert_eq!(r.scale, Scale::Factor(1.0 / 3.6));
        let r = recognise(0, "speed_mps", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.scale, Scale::Factor(1.0));
        let r = recognise(0, "time_s", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.channel, Channel::Time);
        let r = recognise(0, "lng", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.channel, Channel::Longitude);
        assert!(recognise(0, "rpm", None, None, &mut notes)
            .unwrap()
            .is_none());
        assert!(recognise(0, "speed (furlongs)", None, None, &mut notes).is_err());
        assert!(notes.is_empty());
        // A bare speed is never read in a guessed unit: marked, or read as chosen.
        let r = recognise(0, "speed", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert!(r.unit_missing && notes.is_empty());
        let r = recognise(0, "Speed", None, Some(SpeedUnit::Mph), &mut notes)
            .unwrap()
            .unwrap();
        assert!(!r.unit_missing && r.scale == Scale::Factor(0.44704));
        assert_eq!(notes.len(), 1);
        let r = recognise(3, "Amps", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!((r.channel, r.use_.unit.as_str()), (Channel::Current, "A"));
        let r = recognise(2, "Ticks", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.channel, Channel::Ticks);
        let r = recognise(2, "Lap #", None, None, &mut notes)
            .unwrap()
            .unwrap();
        assert_eq!(r.channel, Channel::Lap);
    }
}
