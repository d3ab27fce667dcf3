//! The Adaptive Sections driving strategy (docs/model.md#adaptive-sections-strategy, the seed's 4.8–4.12): a list of
//! active sections along the lap. A motoring section drives the motor at a DC current
//! over its length, constant as in the seed or ramping linearly from its start current to
//! an end current (the optimiser's default: one more number per section, and the shape
//! the dynamic-programming optimum takes at the start and on climbs); a braking section starts at a position and brakes the car to
//! rest exactly at the next stop (mechanically, or by regeneration where the design
//! enables it). Between sections the car freewheels. Positions are metres from the lap
//! line (whole metres when an optimiser searches them).

use crate::error::StrategyError;
use serde::{Deserialize, Serialize};

/// One active section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Section {
    /// Drive the motor at `current_a` from `start_m` for `length_m`.
    Motor {
        /// Start, m from the lap line.
        start_m: f64,
        /// Length, m.
        length_m: f64,
        /// Motor DC current, A (limited by the motor's current and voltage limits); at
        /// the section's start when it ramps.
        current_a: f64,
        /// Motor DC current at the section's end, A, when the current ramps linearly in
        /// distance from `current_a` (each 1 m step takes the value at its midpoint);
        /// absent for a constant current (the seed's form).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        current_end_a: Option<f64>,
    },
    /// Brake from `start_m` to rest at the next stop.
    Brake {
        /// Start, m from the lap line.
        start_m: f64,
    },
}

impl Section {
    /// `sections` with every motoring current (a ramp's both ends) scaled by `f`, every
    /// coast kept.
    pub fn scaled(sections: &[Section], f: f64) -> Vec<Section> {
        sections
            .iter()
            .map(|s| match *s {
                Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } => Section::Motor {
                    start_m,
                    length_m,
                    current_a: current_a * f,
                    current_end_a: current_end_a.map(|j| j * f),
                },
                b => b,
            })
            .collect()
    }

    /// A motoring section at a constant current.
    pub fn motor(start_m: f64, length_m: f64, current_a: f64) -> Section {
        Section::Motor {
            start_m,
            length_m,
            current_a,
            current_end_a: None,
        }
    }

    /// Start, m.
    pub fn start_m(&self) -> f64 {
        match *self {
            Section::Motor { start_m, .. } | Section::Brake { start_m } => start_m,
        }
    }
}

/// The part of a section a pointer holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// Its start: dragging resizes it, the end stays.
    Start,
    /// Its end (motoring sections): dragging resizes it, the start stays.
    End,
    /// Inside it: dragging moves it whole.
    Body,
}

/// A strategy: sections in lap order. Serialised as a plain JSON list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(transparent)]
pub struct Strategy {
    /// The sections, in lap order.
    pub sections: Vec<Section>,
}

impl Strategy {
    /// Parse a JSON list of sections.
    pub fn from_json(text: &str) -> Result<Strategy, StrategyError> {
        serde_json::from_str(text).map_err(|e| StrategyError::Parse(e.to_string()))
    }

    /// The end of section `k`: its start + length for a motoring section, the next stop
    /// for a braking one.
    pub fn end_m(&self, k: usize, lap_length_m: f64, stops_m: &[f64]) -> f64 {
        match self.sections[k] {
            Section::Motor {
                start_m, length_m, ..
            } => start_m + length_m,
            Section::Brake { start_m } => next_stop(start_m, lap_length_m, stops_m),
        }
    }

    /// A starting strategy for a lap the current one does not fit: one motoring section
    /// from the standing start over 15 % of the lap at 30 A, then braking over the last
    /// 20 m to the stop at the lap line.
    pub fn starter(lap_length_m: f64) -> Strategy {
        Strategy {
            sections: vec![
                Section::motor(0.0, (lap_length_m * 0.15).round(), 30.0),
                Section::Brake {
                    start_m: (lap_length_m - 20.0).round().max(0.0),
                },
            ],
        }
    }

    /// Add a motoring section without overlapping any other: a start inside a section
    /// moves to that section's end, and the length is cut where the next section (or the
    /// braking one) begins. Returns `false`, leaving the strategy unchanged, if less than
    /// `min_length_m` would remain. Sections stay in lap order.
    pub fn add_motor_section(
        &mut self,
        start_m: f64,
        length_m: f64,
        current_a: f64,
        lap_length_m: f64,
        stops_m: &[f64],
        min_length_m: f64,
    ) -> bool {
        if !(start_m.is_finite() && length_m.is_finite() && current_a.is_finite()) {
            return false;
        }
        self.sections
            .sort_by(|a, b| a.start_m().total_cmp(&b.start_m()));
        let mut start = start_m.max(0.0);
        for k in 0..self.sections.len() {
            let (a, b) = (
                self.sections[k].start_m(),
                self.end_m(k, lap_length_m, stops_m),
            );
            if start >= a && start < b {
                start = b;
            }
        }
        let next = self
            .sections
            .iter()
            .map(Section::start_m)
            .filter(|&a| a >= start)
            .fold(lap_length_m, f64::min);
        let length = length_m.min(next - start);
        if length < min_length_m {
            return false;
        }
        let at = self.sections.partition_point(|s| s.start_m() < start);
        self.sections
            .insert(at, Section::motor(start, length, current_a));
        true
    }

    /// The section and part at `x_m` (m from the lap line) within `tolerance_m` of an
    /// edge, edges first (the nearest one), else the section `x_m` is inside.
    pub fn hit(
        &self,
        x_m: f64,
        tolerance_m: f64,
        lap_length_m: f64,
        stops_m: &[f64],
    ) -> Option<(usize, Part)> {
        if !(x_m.is_finite() && tolerance_m.is_finite()) {
            return None;
        }
        let mut edge: Option<(f64, usize, Part)> = None;
        let mut body = None;
        for k in 0..self.sections.len() {
            let (a, b) = (
                self.sections[k].start_m(),
                self.end_m(k, lap_length_m, stops_m),
            );
            let mut consider = |d: f64, part: Part| {
                if d <= tolerance_m && edge.is_none_or(|(e, _, _)| d < e) {
                    edge = Some((d, k, part));
                }
            };
            consider((x_m - a).abs(), Part::Start);
            if matches!(self.sections[k], Section::Motor { .. }) {
                consider((x_m - b).abs(), Part::End);
            }
            if x_m > a && x_m < b {
                body = Some((k, Part::Body));
            }
        }
        edge.map(|(_, k, p)| (k, p)).or(body)
    }

    /// This strategy with section `k`'s `part` dragged from `grab_m` to `now_m`, in whole
    /// metres, held between its neighbours so nothing overlaps and no motoring section
    /// gets shorter than `min_length_m` (a braking section keeps `min_length_m` before
    /// its stop). Sections keep their currents. An index out of range changes nothing.
    #[allow(clippy::too_many_arguments)] // one drag: what, where from, where to, and the lap
    pub fn dragged(
        &self,
        k: usize,
        part: Part,
        grab_m: f64,
        now_m: f64,
        lap_length_m: f64,
        stops_m: &[f64],
        min_length_m: f64,
    ) -> Strategy {
        let mut out = self.clone();
        if k >= self.sections.len() || !(grab_m.is_finite() && now_m.is_finite()) {
            return out;
        }
        let prev_end = if k == 0 {
            0.0
        } else {
            self.end_m(k - 1, lap_length_m, stops_m)
        };
        let next_start = self
            .sections
            .get(k + 1)
            .map_or(lap_length_m, Section::start_m);
        let (start, end) = (
            self.sections[k].start_m(),
            self.end_m(k, lap_length_m, stops_m),
        );
        let delta = (now_m - grab_m).round();
        let clamp = |x: f64, lo: f64, hi: f64| if hi < lo { lo } else { x.clamp(lo, hi) };
        match &mut out.sections[k] {
            Section::Motor {
                start_m, length_m, ..
            } => match part {
                Part::Start => {
                    let a = clamp(now_m.round(), prev_end, end - min_length_m);
                    *start_m = a;
                    *length_m = end - a;
                }
                Part::End => {
                    let b = clamp(now_m.round(), start + min_length_m, next_start);
                    *length_m = b - start;
                }
                Part::Body => {
                    *start_m = clamp(start + delta, prev_end, next_start - (end - start));
                }
            },
            Section::Brake { start_m } => {
                let to = match part {
                    Part::Start => now_m.round(),
                    Part::Body => start + delta,
                    Part::End => start,
                };
                *start_m = clamp(to, prev_end, end - min_length_m);
            }
        }
        out
    }

    /// Check the shape: values in range, sections in order and not overlapping, inside
    /// the lap. `max_current_a` bounds the current field (the motor's peak current).
    pub fn validate(
        &self,
        lap_length_m: f64,
        stops_m: &[f64],
        max_current_a: f64,
    ) -> Result<(), StrategyError> {
        if self.sections.is_empty() {
            return Err(StrategyError::Empty);
        }
        let range =
            |index: usize, field: &str, value: f64, valid: String| StrategyError::OutOfRange {
                index,
                field: field.into(),
                value,
                valid,
            };
        for (k, s) in self.sections.iter().enumerate() {
            let start = s.start_m();
            if !(start.is_finite() && start >= 0.0 && start < lap_length_m) {
                return Err(range(
                    k + 1,
                    "start_m",
                    start,
                    format!("[0, {lap_length_m:.1}) m (the lap is {lap_length_m:.1} m long)"),
                ));
            }
            if let Section::Motor {
                length_m,
                current_a,
                start_m,
                current_end_a,
            } = *s
            {
                if !(length_m.is_finite()
                    && length_m > 0.0
                    && start_m + length_m <= lap_length_m + 1e-9)
                {
                    return Err(range(
                        k + 1,
                        "length_m",
                        length_m,
                        format!(
                            "(0, {:.1}] m (to the end of the lap)",
                            lap_length_m - start_m
                        ),
                    ));
                }
                if !(current_a.is_finite() && current_a > 0.0 && current_a <= max_current_a) {
                    return Err(range(
                        k + 1,
                        "current_a",
                        current_a,
                        format!("(0, {max_current_a}] A (the motor's peak current)"),
                    ));
                }
                if let Some(end) = current_end_a {
                    if !(end.is_finite() && end > 0.0 && end <= max_current_a) {
                        return Err(range(
                            k + 1,
                            "current_end_a",
                            end,
                            format!("(0, {max_current_a}] A (the motor's peak current)"),
                        ));
                    }
                }
            }
        }
        for k in 1..self.sections.len() {
            let end = self.end_m(k - 1, lap_length_m, stops_m);
            let start = self.sections[k].start_m();
            if start < end - 1e-9 {
                return Err(StrategyError::Overlap {
                    first: k,
                    second: k + 1,
                    first_end_m: end,
                    second_start_m: start,
                });
            }
        }
        Ok(())
    }
}

/// The first stop after `x_m` (the lap end if the lap line is the next stop), m.
pub fn next_stop(x_m: f64, lap_length_m: f64, stops_m: &[f64]) -> f64 {
    stops_m
        .iter()
        .copied()
        .filter(|&s| s > x_m + 1e-9 && s < lap_length_m)
        .fold(lap_length_m, f64::min)
}
