//! The strategy laid onto the lap's steps (docs/model.md#controls-laid-onto-steps): each 1 m step
//! gets one control — coast, a motor current (a ramping section's current at the step's
//! midpoint) or "brake to rest at the next stop".

use super::{Simulator, Violation};
use crate::strategy::{next_stop, Section, Strategy};

/// The control of one step, as the lap loop and the DP bound apply it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepControl {
    /// Freewheel: the freehub decouples motor and gearbox.
    Coast,
    /// Drive the motor at this DC current, A (the controller limits it to what the
    /// motor's peak current and the bus voltage allow).
    Motor(f64),
    /// Brake to rest at this node (the next stop) at constant deceleration.
    Brake(usize),
}

impl Simulator {
    /// Lay the strategy onto the per-step control array `ctl` (one entry per step);
    /// overlaps go to `violations` (the earlier section wins where they do).
    pub(super) fn lay_out(
        &self,
        s: &Strategy,
        ctl_out: &mut [StepControl],
        violations: &mut Vec<Violation>,
    ) {
        let n = self.track.steps();
        ctl_out.iter_mut().for_each(|c| *c = StepControl::Coast);
        let mut taken_until = 0usize; // first node not yet taken by a section
        let mut last_index = 0usize;
        for (k, sec) in s.sections.iter().enumerate() {
            let start = sec.start_m();
            if !start.is_finite() {
                continue;
            }
            let a = self.track.node_at(start);
            let (b, ctl, ramp) = match *sec {
                Section::Motor {
                    length_m,
                    current_a,
                    current_end_a,
                    ..
                } => {
                    let end = if length_m.is_finite() {
                        start + length_m.max(0.0)
                    } else {
                        start
                    };
                    let clean = |i: f64| {
                        if i.is_finite() {
                            i.clamp(0.0, 1.0e4)
                        } else {
                            0.0
                        }
                    };
                    let cur = clean(current_a);
                    let ramp = current_end_a.map(|e| clean(e) - cur).filter(|d| *d != 0.0);
                    (self.track.node_at(end), StepControl::Motor(cur), ramp)
                }
                Section::Brake { start_m } => {
                    let stop =
                        self.track
                            .node_at(next_stop(start_m, self.track.length_m, &self.stops_m));
                    (stop, StepControl::Brake(stop), None)
                }
            };
            let a = if a < taken_until {
                if k > 0 {
                    violations.push(Violation::Overlap {
                        first: last_index,
                        second: k + 1,
                        at_m: start,
                    });
                }
                taken_until
            } else {
                a
            };
            match (ctl, ramp) {
                (StepControl::Motor(i0), Some(di)) if b > a => {
                    // Linear in distance, each step at its midpoint.
                    let span = (b - a) as f64;
                    for (j, c) in ctl_out.iter_mut().take(b.min(n)).skip(a).enumerate() {
                        *c = StepControl::Motor(i0 + di * (j as f64 + 0.5) / span);
                    }
                }
                _ => {
                    for c in ctl_out.iter_mut().take(b.min(n)).skip(a) {
                        *c = ctl;
                    }
                }
            }
            if b > taken_until {
                taken_until = b;
                last_index = k + 1;
            }
        }
    }
}
