//! The simulated lap by place: what the plan expects at a position on the lap (its time
//! and speed there), read from the lap's trace.

use crate::error::{DesignError, Error};
use crate::sim::LapResult;

/// A simulated lap's trace, looked up by position.
pub(crate) struct LapAt<'a> {
    position_m: &'a [f64],
    time_s: &'a [f64],
    speed_kmh: &'a [f64],
}

impl<'a> LapAt<'a> {
    /// The lap `r` by place; refused in words when it was simulated without its trace.
    pub(crate) fn of(r: &'a LapResult) -> Result<LapAt<'a>, Error> {
        let trace = r.trace.as_ref().ok_or_else(|| {
            DesignError::invalid("plan", "the lap was simulated without its trace")
        })?;
        Ok(LapAt {
            position_m: trace.column("position_m").unwrap_or_default(),
            time_s: trace.column("time_s").unwrap_or_default(),
            speed_kmh: trace.column("speed_kmh").unwrap_or_default(),
        })
    }

    /// (elapsed time, s; speed, km/h) at `p` m: the lap's node there (the lap is on a 1 m
    /// grid; a place past where the car stopped reads the last node).
    pub(crate) fn at(&self, p: f64) -> (f64, f64) {
        let i = self
            .position_m
            .partition_point(|&x| x < p - 1e-9)
            .min(self.position_m.len().saturating_sub(1));
        (
            self.time_s.get(i).copied().unwrap_or(0.0),
            self.speed_kmh.get(i).copied().unwrap_or(0.0),
        )
    }
}
