//! The whole attempt (docs/model.md#the-whole-attempt): lap 1 from rest on the grid, then the
//! repeated laps (flying, or from a stop at the line), each starting where the one before
//! ended (its speed and a battery's charge), under the attempt's total time limit.

use super::result::LapStart;
use super::{LapResult, Simulator, Violation};
use crate::strategy::Strategy;
use serde::Serialize;

/// One lap of an attempt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptLap {
    /// 1-based lap number.
    pub lap: u32,
    /// Lap time, s.
    pub time_s: f64,
    /// Energy scored over the lap, J (hydrogen's lower heating value, or the joulemeter).
    pub energy_j: f64,
    /// Speed at the lap line at the start, km/h.
    pub start_kmh: f64,
    /// Speed at the lap line at the end, km/h.
    pub end_kmh: f64,
    /// A battery design's state of charge at the end of the lap, 0–1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub soc_end: Option<f64>,
    /// The lap's own rule breaches, in words (the per-lap time limit left out: the attempt's
    /// total limit is the one that counts).
    pub violations: Vec<String>,
}

/// An attempt: its laps, its totals and its score.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttemptResult {
    /// The laps in order.
    pub laps: Vec<AttemptLap>,
    /// Sum of the lap times, s.
    pub total_time_s: f64,
    /// The attempt's time limit, s.
    pub time_limit_s: f64,
    /// Distance driven, m.
    pub distance_m: f64,
    /// Energy scored over the attempt, J.
    pub energy_j: f64,
    /// The score over the attempt (km/kWh at the joulemeter, km/m³ of hydrogen).
    pub score: f64,
    /// Its unit.
    pub score_unit: &'static str,
    /// Every lap completed without a breach, and the total within the limit.
    pub feasible: bool,
    /// Why the attempt is not valid, in words (empty when it is).
    pub reasons: Vec<String>,
}

impl Simulator {
    /// The attempt's laps as the simulator ran them: lap 1 with `first` from rest, the last
    /// with `last` (if given and the attempt has more than one lap), the others with
    /// `repeated`, each from the speed (flying laps) and the pack the lap before left; it
    /// stops after a lap that does not finish. Lap `traced` (1-based) keeps its trace.
    pub fn attempt_laps(
        &mut self,
        first: &Strategy,
        repeated: &Strategy,
        last: Option<&Strategy>,
        traced: Option<u32>,
    ) -> Vec<LapResult> {
        let laps = self.c.laps.max(1);
        let plan: Vec<&Strategy> = (1..=laps)
            .map(|k| match (k, last) {
                (1, _) => first,
                (k, Some(l)) if k == laps => l,
                _ => repeated,
            })
            .collect();
        self.laps_of(&plan, traced)
    }

    /// The laps of an attempt driven with `strategies`, one per lap in order (as many laps
    /// as given), each from the speed (flying laps) and the pack the lap before left; it
    /// stops after a lap that does not finish. Lap `traced` (1-based) keeps its trace.
    pub fn laps_of(&mut self, strategies: &[&Strategy], traced: Option<u32>) -> Vec<LapResult> {
        let mut out = Vec::with_capacity(strategies.len());
        let mut start = LapStart::default();
        for (i, strategy) in strategies.iter().enumerate() {
            let k = i as u32 + 1;
            let r = self.simulate_from(strategy, traced == Some(k), start);
            start = LapStart {
                speed_mps: if self.c.flying {
                    r.lap_end_kmh / 3.6
                } else {
                    0.0
                },
                pack: r.battery.map(|b| b.pack_end),
            };
            let completed = r.completed;
            out.push(r);
            if !completed {
                break;
            }
        }
        out
    }

    /// The attempt's target, s: its time limit less the design's lap-time margin on every
    /// lap (docs/model.md#lap-time-margin), what the attempt's optimiser and bound aim at.
    pub fn attempt_target_s(&self) -> f64 {
        self.c.t_attempt - f64::from(self.c.laps.max(1)) * self.c.t_margin
    }

    /// Laps in the attempt (the event's count, at least 1).
    pub fn attempt_lap_count(&self) -> u32 {
        self.c.laps.max(1)
    }

    /// The attempt's time limit, s.
    pub fn attempt_limit_s(&self) -> f64 {
        self.c.t_attempt
    }

    /// The attempt summarised as one lap for the GA ([`crate::optimize::Evaluator`] planning
    /// one of its laps): its scored energy, time and distance are the attempt's; its
    /// violations every lap's but the per-lap time limit, plus one [`Violation::LapTime`]
    /// when the total is over `limit_s`; it is complete when every lap is. Its trace, its
    /// lap-line speeds and its other figures are lap `shown`'s (1-based; with its trace
    /// when `trace`).
    pub fn attempt_as_lap(
        &mut self,
        strategies: (&Strategy, &Strategy, Option<&Strategy>),
        limit_s: f64,
        shown: u32,
        trace: bool,
    ) -> LapResult {
        let (first, repeated, last) = strategies;
        let planned = self.attempt_lap_count();
        let shown = shown.clamp(1, planned);
        let laps = self.attempt_laps(first, repeated, last, trace.then_some(shown));
        let ran = laps.len();
        let mut total = (0.0, 0.0, 0.0);
        let mut completed = ran == planned as usize;
        let mut violations = Vec::new();
        for l in &laps {
            total.0 += l.scored_energy_j;
            total.1 += l.lap_time_s;
            total.2 += l.distance_m;
            completed &= l.completed;
            violations.extend(
                l.violations
                    .iter()
                    .filter(|v| !matches!(v, Violation::LapTime { .. }))
                    .cloned(),
            );
        }
        let k = (shown as usize).min(ran) - 1;
        let mut r = laps
            .into_iter()
            .nth(k)
            .expect("an attempt runs its first lap");
        r.lap_length_m *= f64::from(planned);
        (r.scored_energy_j, r.lap_time_s, r.distance_m) = total;
        r.completed = completed;
        r.lap_time_limit_s = limit_s;
        if completed && total.1 > limit_s {
            violations.push(Violation::LapTime {
                time_s: total.1,
                limit_s,
            });
        }
        r.violations = violations;
        r.feasible = r.completed && r.violations.is_empty();
        (r.score, r.score_unit) = self.score(r.distance_m, r.scored_energy_j);
        r
    }

    /// Run the attempt: lap 1 with `first` from rest, the last lap with `last` when given,
    /// the others with `repeated`, each from the speed (flying laps) and the pack the lap
    /// before left. A hybrid's supercapacitor is balanced within each lap (each lap ends at
    /// least as charged as it started), which is stricter than balancing it over the
    /// attempt.
    pub fn attempt(
        &mut self,
        first: &Strategy,
        repeated: &Strategy,
        last: Option<&Strategy>,
    ) -> AttemptResult {
        let laps = self.attempt_laps(first, repeated, last, None);
        self.attempt_result(&laps, 0.0)
    }

    /// The attempt as the rules judge it from its laps as run ([`Simulator::laps_of`]), its
    /// clock started `delay_s` late (a late start on the grid counts against the limit).
    pub fn attempt_result(&self, laps: &[LapResult], delay_s: f64) -> AttemptResult {
        let mut out = Vec::new();
        let (mut time, mut energy, mut distance) = (delay_s, 0.0, 0.0);
        let mut reasons = Vec::new();
        for (i, r) in laps.iter().enumerate() {
            let k = i as u32 + 1;
            let violations: Vec<String> = r
                .violations
                .iter()
                .filter(|v| !matches!(v, Violation::LapTime { .. }))
                .map(|v| v.to_string())
                .collect();
            if !r.completed {
                reasons.push(format!("lap {k} does not finish"));
            } else if !violations.is_empty() {
                reasons.push(format!("lap {k}: {}", violations.join("; ")));
            }
            time += r.lap_time_s;
            energy += r.scored_energy_j;
            distance += r.distance_m;
            out.push(lap_of(k, r, violations));
        }
        let limit = self.c.t_attempt;
        if time > limit + 1e-9 {
            reasons.push(format!(
                "the attempt takes {time:.1} s, {:.1} s over its limit of {limit:.1} s",
                time - limit
            ));
        }
        let (score, score_unit) = self.score(distance, energy);
        AttemptResult {
            laps: out,
            total_time_s: time,
            time_limit_s: limit,
            distance_m: distance,
            energy_j: energy,
            score,
            score_unit,
            feasible: reasons.is_empty(),
            reasons,
        }
    }
}

fn lap_of(k: u32, r: &LapResult, violations: Vec<String>) -> AttemptLap {
    AttemptLap {
        lap: k,
        time_s: r.lap_time_s,
        energy_j: r.scored_energy_j,
        start_kmh: r.lap_start_kmh,
        end_kmh: r.lap_end_kmh,
        soc_end: r.battery.map(|b| b.soc_end),
        violations,
    }
}
