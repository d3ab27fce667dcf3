//! The constraints a lap can break, each with where and by how much
//! (docs/model.md#feasibility), and the range accumulator that merges a violation over
//! consecutive steps into one span.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A constraint the strategy breaks, with where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Violation {
    /// The lap takes longer than the limit.
    LapTime {
        /// Lap time, s.
        time_s: f64,
        /// Limit, s.
        limit_s: f64,
    },
    /// Faster than the speed limit.
    SpeedLimit {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Highest speed there, km/h.
        max_kmh: f64,
        /// The limit, km/h.
        limit_kmh: f64,
    },
    /// More tractive force than the driven wheel(s) can transmit.
    Traction {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Largest tractive force there, N.
        tractive_n: f64,
        /// Traction available at that point, N.
        available_n: f64,
    },
    /// More braking force than the tyres can give: braking to the stop from too close, at
    /// too high a speed, for the road's friction (all wheels braked).
    Braking {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Largest braking force there (mechanical and regenerative), N.
        braking_n: f64,
        /// What the tyres can give there, `μ·W·cos θ`, N.
        available_n: f64,
    },
    /// The car comes to rest before the end of the lap (not at a stop).
    Stall {
        /// Where it stops, m.
        at_m: f64,
    },
    /// The car is at rest and nothing drives it on.
    CannotStart {
        /// Where, m.
        at_m: f64,
    },
    /// The car passes a mandatory stop without stopping.
    MissedStop {
        /// The stop, m.
        at_m: f64,
        /// Speed there, km/h.
        speed_kmh: f64,
    },
    /// Two sections overlap (the earlier one is used where they do).
    Overlap {
        /// 1-based number of the earlier section.
        first: usize,
        /// 1-based number of the later one.
        second: usize,
        /// Where the later one starts, m.
        at_m: f64,
    },
    /// The fuel cell would have to deliver more than its rated power.
    FuelCellPower {
        /// Power needed, W.
        required_w: f64,
        /// Rated power, W.
        rated_w: f64,
    },
    /// The supercapacitor ends the lap below its starting charge (competition rule).
    SupercapEndCharge {
        /// End charge relative to the start, J.
        end_j: f64,
    },
    /// A battery cell carries more current than its rating.
    BatteryCurrent {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Largest current of one cell there, A.
        cell_current_a: f64,
        /// The cell's rating, A.
        max_a: f64,
    },
    /// A battery cell is loaded below its cut-off voltage (or the pack cannot give the
    /// power asked for at all).
    BatteryVoltage {
        /// From, m.
        from_m: f64,
        /// To, m.
        to_m: f64,
        /// Lowest voltage of one cell there, V.
        cell_voltage_v: f64,
        /// The cell's cut-off, V.
        min_v: f64,
    },
    /// The full pack's voltage is over the class's limit.
    BatteryMaxVoltage {
        /// The full pack's open-circuit voltage, V.
        pack_v: f64,
        /// The limit, V.
        limit_v: f64,
    },
    /// The pack's energy is over the class's limit.
    BatteryEnergy {
        /// The pack's energy from full to empty, Wh.
        pack_wh: f64,
        /// The limit, Wh.
        limit_wh: f64,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::LapTime { time_s, limit_s } => write!(f, "lap time {time_s:.1} s is over the limit {limit_s:.1} s"),
            Violation::SpeedLimit { from_m, to_m, max_kmh, limit_kmh } => write!(f, "{from_m:.0}–{to_m:.0} m: {max_kmh:.1} km/h over the {limit_kmh:.1} km/h limit"),
            Violation::Traction { from_m, to_m, tractive_n, available_n } => write!(f, "{from_m:.0}–{to_m:.0} m: tractive force {tractive_n:.0} N over the {available_n:.0} N traction available"),
            Violation::Braking { from_m, to_m, braking_n, available_n } => write!(f, "{from_m:.0}–{to_m:.0} m: braking force {braking_n:.0} N over the {available_n:.0} N the tyres can give (start braking earlier)"),
            Violation::Stall { at_m } => write!(f, "the car stalls at {at_m:.1} m"),
            Violation::CannotStart { at_m } => write!(f, "the car is at rest at {at_m:.1} m with no motoring section to start it"),
            Violation::MissedStop { at_m, speed_kmh } => write!(f, "the stop at {at_m:.1} m is passed at {speed_kmh:.1} km/h (needs a braking section ending there)"),
            Violation::Overlap { first, second, at_m } => write!(f, "sections {first} and {second} overlap at {at_m:.1} m"),
            Violation::FuelCellPower { required_w, rated_w } => write!(f, "the fuel cell must deliver {required_w:.0} W, over its rated {rated_w:.0} W"),
            Violation::SupercapEndCharge { end_j } => write!(f, "the supercapacitor ends the lap {:.1} J below its starting charge", -end_j),
            Violation::BatteryCurrent { from_m, to_m, cell_current_a, max_a } => write!(f, "{from_m:.0}–{to_m:.0} m: each battery cell carries up to {cell_current_a:.1} A, over its {max_a:.1} A rating (less current, or more cells in parallel)"),
            Violation::BatteryVoltage { from_m, to_m, cell_voltage_v, min_v } => write!(f, "{from_m:.0}–{to_m:.0} m: the battery's cells sag to {cell_voltage_v:.2} V under load, below their {min_v:.2} V cut-off (less current, a fuller pack, or cells with less resistance)"),
            Violation::BatteryMaxVoltage { pack_v, limit_v } => write!(f, "the full battery pack is {pack_v:.1} V, over the class's {limit_v:.1} V limit (fewer cells in series)"),
            Violation::BatteryEnergy { pack_wh, limit_wh } => write!(f, "the battery pack holds {pack_wh:.0} Wh, over the class's {limit_wh:.0} Wh limit (fewer cells)"),
        }
    }
}

/// Range accumulator for violations that extend over many steps.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Span {
    pub(super) open: bool,
    pub(super) from: f64,
    pub(super) to: f64,
    pub(super) a: f64,
    pub(super) b: f64,
}

impl Span {
    /// Extend with a point; `a` keeps the max, `b` the min.
    #[inline]
    pub(super) fn hit(&mut self, x: f64, a: f64, b: f64) {
        if !self.open {
            *self = Span {
                open: true,
                from: x,
                to: x,
                a,
                b,
            };
        } else {
            self.to = x;
            self.a = self.a.max(a);
            self.b = self.b.min(b);
        }
    }
    #[inline]
    pub(super) fn close(&mut self) -> Option<Span> {
        if self.open {
            self.open = false;
            Some(*self)
        } else {
            None
        }
    }
}
