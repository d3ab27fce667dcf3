//! What the user tells the importer that the file does not say: the speed's unit when its
//! header names none ([`SpeedUnit`]), and the wheel's circumference and ticks per turn for a
//! log that counts wheel ticks ([`ReadOptions`]).

use super::LogError;
use serde::{Deserialize, Serialize};

/// A speed unit the user can choose for a speed column whose header names none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpeedUnit {
    /// Kilometres per hour.
    #[serde(rename = "km/h")]
    Kmh,
    /// Metres per second.
    #[serde(rename = "m/s")]
    Mps,
    /// Miles per hour.
    #[serde(rename = "mph")]
    Mph,
}

/// The units to choose from, as the messages and the page list them.
pub const SPEED_UNIT_CHOICES: &str = "km/h, m/s or mph";

impl SpeedUnit {
    /// Every unit, in the order the page offers them.
    pub const ALL: [SpeedUnit; 3] = [SpeedUnit::Kmh, SpeedUnit::Mps, SpeedUnit::Mph];

    /// Metres per second in one of this unit.
    pub fn mps_per_unit(self) -> f64 {
        match self {
            SpeedUnit::Kmh => 1.0 / 3.6,
            SpeedUnit::Mps => 1.0,
            SpeedUnit::Mph => 0.44704,
        }
    }

    /// The unit as written (`km/h`, `m/s`, `mph`).
    pub fn name(self) -> &'static str {
        match self {
            SpeedUnit::Kmh => "km/h",
            SpeedUnit::Mps => "m/s",
            SpeedUnit::Mph => "mph",
        }
    }

    /// The unit from its name: `km/h` (`kmh`, `kph`), `m/s` (`mps`) or `mph`, any case;
    /// blank text is no unit (`Ok(None)`).
    pub fn parse(text: &str) -> Result<Option<SpeedUnit>, LogError> {
        let t = text.trim().to_ascii_lowercase().replace(' ', "");
        Ok(Some(match t.as_str() {
            "" => return Ok(None),
            "km/h" | "kmh" | "kph" | "km_h" => SpeedUnit::Kmh,
            "m/s" | "mps" | "m_s" => SpeedUnit::Mps,
            "mph" => SpeedUnit::Mph,
            _ => {
                return Err(LogError::BadSpeedUnit {
                    text: text.trim().into(),
                })
            }
        }))
    }
}

/// What the importer is told beside the file (all optional; the default reads the file as
/// it is). Saved with the log in the page, so a reload reads it the same way.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReadOptions {
    /// The unit of a speed column whose header names none. Without it such a column is
    /// refused: a speed is never read in a guessed unit. A unit in the header wins.
    pub speed_unit: Option<SpeedUnit>,
    /// The wheel's rolling circumference, m (the distance of one turn under load: about
    /// 2π × the loaded radius). With it, a wheel-tick column places a log that has no
    /// position: distance = ticks × circumference / ticks per turn.
    pub wheel_circumference_m: Option<f64>,
    /// Ticks the wheel sensor counts per turn of the wheel (magnets on the wheel). Default 1.
    pub ticks_per_revolution: f64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            speed_unit: None,
            wheel_circumference_m: None,
            ticks_per_revolution: 1.0,
        }
    }
}

impl ReadOptions {
    /// Refuse a circumference or ticks per turn no wheel has.
    pub fn validate(&self) -> Result<(), LogError> {
        if let Some(c) = self.wheel_circumference_m {
            if !(c.is_finite() && (0.1..=10.0).contains(&c)) {
                return Err(LogError::BadOption {
                    field: "wheel circumference (m)".into(),
                    value: c,
                    valid:
                        "0.1 to 10 m (2π × the wheel's loaded radius: 1.73 m for a 0.275 m wheel)"
                            .into(),
                });
            }
        }
        let t = self.ticks_per_revolution;
        if !(t.is_finite() && (1.0..=10_000.0).contains(&t)) {
            return Err(LogError::BadOption {
                field: "wheel ticks per turn".into(),
                value: t,
                valid: "1 to 10000".into(),
            });
        }
        Ok(())
    }

    /// The options from the page's fields as typed: a speed unit (`km/h`, `m/s`, `mph`, or
    /// blank), a wheel circumference in metres (blank: none) and ticks per turn (blank: 1);
    /// checked as [`ReadOptions::validate`] does.
    pub fn from_fields(
        speed_unit: &str,
        wheel_circumference_m: &str,
        ticks_per_revolution: &str,
    ) -> Result<ReadOptions, LogError> {
        let number = |field: &str, text: &str, valid: &str| -> Result<Option<f64>, LogError> {
            let t = text.trim();
            if t.is_empty() {
                return Ok(None);
            }
            t.replace(',', ".")
                .parse::<f64>()
                .map(Some)
                .map_err(|_| LogError::BadOptionText {
                    field: field.into(),
                    text: t.into(),
                    valid: valid.into(),
                })
        };
        let o = ReadOptions {
            speed_unit: SpeedUnit::parse(speed_unit)?,
            wheel_circumference_m: number(
                "wheel circumference (m)",
                wheel_circumference_m,
                "a length in metres, e.g. 1.73",
            )?,
            ticks_per_revolution: number(
                "wheel ticks per turn",
                ticks_per_revolution,
                "a whole number, e.g. 1",
            )?
            .unwrap_or(1.0),
        };
        o.validate()?;
        Ok(o)
    }

    /// Metres travelled per wheel tick, when a circumference is given.
    pub fn metres_per_tick(&self) -> Option<f64> {
        self.wheel_circumference_m
            .map(|c| c / self.ticks_per_revolution)
    }
}
