//! Flying laps (docs/model.md#flying-laps): the lap line is not a stop, and the speed at
//! which a lap of a strategy crosses it is the one at which the same lap ends.

use super::result::LapStart;
use super::Simulator;
use crate::strategy::Strategy;

/// Most laps [`Simulator::flying_start`] runs to find a flying lap's start speed.
pub const FLYING_ITERATIONS: usize = 12;

impl Simulator {
    /// The speed at the lap line at which a flying lap of `strategy` ends as fast as it
    /// started, m/s (docs/model.md#flying-laps): the fixed point of start speed → end
    /// speed, found by the secant method on `v_end(v₀) − v₀` from a lap from rest (at most
    /// [`FLYING_ITERATIONS`] laps, stopping within 10⁻⁶ m/s). A strategy that cannot keep
    /// the car going gives the last start tried.
    pub fn flying_start(&mut self, strategy: &Strategy) -> f64 {
        let end_of = |sim: &mut Simulator, v0: f64| -> Option<f64> {
            let r = sim.simulate_from(
                strategy,
                false,
                LapStart {
                    speed_mps: v0,
                    pack: None,
                },
            );
            r.completed.then(|| r.lap_end_kmh / 3.6)
        };
        // First guesses: the attempt's mean speed (a flying lap need not motor at the line,
        // so a lap from rest may not start at all), then from rest.
        let mean = (self.track.length_m / self.c.t_max.max(1e-9)).min(self.c.v_max);
        let (mut a, mut ha, mut b) = match end_of(self, mean) {
            Some(e) => (mean, e - mean, e),
            None => match end_of(self, 0.0) {
                Some(e0) => (0.0, e0, e0),
                None => return mean,
            },
        };
        for _ in 0..FLYING_ITERATIONS {
            let Some(eb) = end_of(self, b) else {
                return b;
            };
            let hb = eb - b;
            if hb.abs() < 1e-6 {
                return b;
            }
            // Secant on h(v) = v_end(v) − v; a step that would go below rest or not move
            // falls back to plain iteration (v ← v_end).
            let next = if (hb - ha).abs() > 1e-12 {
                b - hb * (b - a) / (hb - ha)
            } else {
                eb
            };
            let next = if next.is_finite() && next >= 0.0 {
                next
            } else {
                eb
            };
            (a, ha) = (b, hb);
            b = next;
        }
        b
    }
}
