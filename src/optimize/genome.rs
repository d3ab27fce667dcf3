//! The GA's genome: where each gene lives in an individual's gene vector ([`Layout`]),
//! each gene's bounds and step ([`GeneBounds`]), and the conversions between genes and a
//! strategy — random initialisation, repair, decoding and extraction from a strategy
//! ([`Genome`]). This is the only place that does index arithmetic on genes.
//!
//! ## The layout
//!
//! An individual with `N` active sections has `m = N − 1` motoring sections (section 1
//! starts at the standing start, so it has no start gene) and a final braking one:
//!
//! | genes | meaning | unit, step |
//! | --- | --- | --- |
//! | `0 .. m−1` | starts of motoring sections 2…m | m, whole metres |
//! | `m − 1` | start of the braking section | m, whole metres |
//! | `m .. 2m` | lengths of motoring sections 1…m | m, whole metres |
//! | `2m .. 3m` | currents at the sections' starts | A, `current_step_a` |
//! | `3m .. 4m` | currents at the sections' ends (only with `ramps`) | A, `current_step_a` |
//! | next | overall gear ratio (only when searched) | –, `GearGene::step` |
//! | next | motor index into `GaSettings::motors` (only when searched) | integer |
//!
//! Code outside this module asks a [`Layout`] for an index (`layout.current(j)`) or reads
//! and writes whole sections ([`Layout::section`], [`Layout::set_section`]).

use super::rng::Rng;
use super::settings::GaSettings;
use crate::strategy::{Section, Strategy};

/// Bounds and resolution of one gene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneBounds {
    /// Lowest value (in the gene's unit: m, A, ratio or index).
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
    /// Resolution: genes are rounded to multiples of it (0 for continuous). A step of 1 or
    /// more marks an integer gene (positions, lengths, the motor index), which mutation
    /// moves by at least one step.
    pub step: f64,
}

impl GeneBounds {
    /// Round `x` to the step and clip it to the bounds (a non-finite value becomes `lo`).
    pub fn snap(&self, x: f64) -> f64 {
        let mut x = if x.is_finite() { x } else { self.lo };
        if self.step >= 1.0 {
            x = (x / self.step).round() * self.step;
        } else if self.step > 0.0 {
            // Divide by the whole number of steps per unit so 22.4 stays 22.4.
            let per_unit = (1.0 / self.step).round();
            x = (x * per_unit).round() / per_unit;
        }
        x.clamp(self.lo, self.hi)
    }
}

/// One motoring section's genes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionGenes {
    /// Start, m from the lap line (0 for the first section, which has no start gene).
    pub start_m: f64,
    /// Length, m.
    pub length_m: f64,
    /// Motor DC current at the start, A.
    pub current_a: f64,
    /// Motor DC current at the end, A (equal to `current_a` when the layout has no ramps).
    pub current_end_a: f64,
}

/// Where each gene lives (see the module docs for the table).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    motoring: usize,
    ramps: bool,
    gear_ratio: bool,
    motors: usize,
}

impl Layout {
    /// The layout for `sections` active sections (including the braking one, so at least
    /// 2), with end-current genes when `ramps`, a gear-ratio gene when `gear_ratio`, and a
    /// motor-index gene when `motors` (the number of candidate motors) is not 0.
    pub fn new(sections: usize, ramps: bool, gear_ratio: bool, motors: usize) -> Layout {
        Layout {
            motoring: sections.saturating_sub(1).max(1),
            ramps,
            gear_ratio,
            motors,
        }
    }

    /// The layout a GA run with these settings uses.
    pub fn for_settings(s: &GaSettings) -> Layout {
        Layout::new(s.sections, s.ramps, s.gear_ratio.is_some(), s.motors.len())
    }

    /// Motoring sections `m` (the active sections less the braking one).
    pub fn motoring_sections(&self) -> usize {
        self.motoring
    }

    /// Whether the sections have end-current genes (ramps).
    pub fn ramps(&self) -> bool {
        self.ramps
    }

    /// Candidate motors searched (0 when the motor is not a gene).
    pub fn motors(&self) -> usize {
        self.motors
    }

    /// Index of the start of motoring section `j` (0-based), or `None` for section 0,
    /// which starts at the standing start.
    pub fn start(&self, j: usize) -> Option<usize> {
        (j > 0).then(|| j - 1)
    }

    /// Index of the braking section's start.
    pub fn brake_start(&self) -> usize {
        self.motoring - 1
    }

    /// Index of the length of motoring section `j`.
    pub fn length(&self, j: usize) -> usize {
        self.motoring + j
    }

    /// Index of the start current of motoring section `j`.
    pub fn current(&self, j: usize) -> usize {
        2 * self.motoring + j
    }

    /// Index of the end current of motoring section `j` (`None` without ramps).
    pub fn current_end(&self, j: usize) -> Option<usize> {
        self.ramps.then(|| 3 * self.motoring + j)
    }

    /// Number of strategy genes (starts, lengths, currents, end currents); the powertrain
    /// genes follow them.
    pub fn strategy_len(&self) -> usize {
        if self.ramps {
            4 * self.motoring
        } else {
            3 * self.motoring
        }
    }

    /// Index of the gear-ratio gene (`None` when the ratio is not searched).
    pub fn gear_ratio(&self) -> Option<usize> {
        self.gear_ratio.then(|| self.strategy_len())
    }

    /// Index of the motor-index gene (`None` when the motor is not searched).
    pub fn motor_index(&self) -> Option<usize> {
        (self.motors > 0).then(|| self.strategy_len() + usize::from(self.gear_ratio))
    }

    /// Total number of genes.
    pub fn len(&self) -> usize {
        self.strategy_len() + usize::from(self.gear_ratio) + usize::from(self.motors > 0)
    }

    /// Whether there are no genes (never: a layout has at least one section).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Motoring section `j`'s genes read from `g` (a gene vector of this layout).
    pub fn section(&self, g: &[f64], j: usize) -> SectionGenes {
        let current_a = g[self.current(j)];
        SectionGenes {
            start_m: self.start(j).map_or(0.0, |k| g[k]),
            length_m: g[self.length(j)],
            current_a,
            current_end_a: self.current_end(j).map_or(current_a, |k| g[k]),
        }
    }

    /// Write motoring section `j`'s genes into `g` (the start is ignored for section 0 and
    /// the end current without ramps).
    pub fn set_section(&self, g: &mut [f64], j: usize, s: &SectionGenes) {
        if let Some(k) = self.start(j) {
            g[k] = s.start_m;
        }
        g[self.length(j)] = s.length_m;
        g[self.current(j)] = s.current_a;
        if let Some(k) = self.current_end(j) {
            g[k] = s.current_end_a;
        }
    }
}

/// What a gene vector means.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    /// The strategy: the motoring sections in gene order, then the braking one.
    pub strategy: Strategy,
    /// The overall gear ratio, when searched.
    pub gear_ratio: Option<f64>,
    /// The motor's index into `GaSettings::motors`, when searched.
    pub motor: Option<usize>,
}

/// The genome of a GA run: its layout, every gene's bounds, and the lap it lays sections on.
#[derive(Debug, Clone, PartialEq)]
pub struct Genome {
    layout: Layout,
    bounds: Vec<GeneBounds>,
    lap_m: f64,
    stop_m: f64,
    min_section_m: f64,
    min_brake_m: f64,
    /// Flying laps: no braking section (the lap line is not a stop); the brake gene is held
    /// at the end of the lap and left out of the strategy.
    flying: bool,
}

impl Genome {
    /// The same genome for flying laps (docs/model.md#flying-laps): the lap line is not a
    /// stop, so the strategy has no braking section and the motoring sections may run to
    /// the end of the lap.
    pub fn for_flying_laps(mut self) -> Genome {
        let k = self.layout.brake_start();
        self.bounds[k] = GeneBounds {
            lo: self.lap_m,
            hi: self.lap_m,
            step: 1.0,
        };
        self.min_brake_m = 0.0;
        self.flying = true;
        self
    }

    /// The genome for `settings` on a lap of `lap_m` metres, with currents up to
    /// `max_current_a` (the highest peak current among the candidate motors).
    pub fn new(settings: &GaSettings, lap_m: f64, max_current_a: f64) -> Genome {
        let layout = Layout::for_settings(settings);
        let m = layout.motoring_sections();
        let mut bounds = vec![
            GeneBounds {
                lo: 0.0,
                hi: 0.0,
                step: 0.0
            };
            layout.len()
        ];
        for j in 1..m {
            bounds[j - 1] = GeneBounds {
                lo: 0.0,
                hi: lap_m,
                step: 1.0,
            };
        }
        bounds[layout.brake_start()] = GeneBounds {
            lo: lap_m * 0.5,
            hi: lap_m - settings.min_brake_m,
            step: 1.0,
        };
        let current = GeneBounds {
            lo: 1.0,
            hi: max_current_a,
            step: settings.current_step_a,
        };
        for j in 0..m {
            bounds[layout.length(j)] = GeneBounds {
                lo: settings.min_section_m,
                hi: lap_m * 0.5,
                step: 1.0,
            };
            bounds[layout.current(j)] = current;
            if let Some(k) = layout.current_end(j) {
                bounds[k] = current;
            }
        }
        if let (Some(k), Some(g)) = (layout.gear_ratio(), settings.gear_ratio) {
            bounds[k] = GeneBounds {
                lo: g.min,
                hi: g.max,
                step: g.step,
            };
        }
        if let Some(k) = layout.motor_index() {
            bounds[k] = GeneBounds {
                lo: 0.0,
                hi: (layout.motors() - 1) as f64,
                step: 1.0,
            };
        }
        Genome {
            layout,
            bounds,
            lap_m,
            // The lap line: sections run to the end of the lap.
            stop_m: lap_m,
            min_section_m: settings.min_section_m,
            min_brake_m: settings.min_brake_m,
            flying: false,
        }
    }

    /// Where each gene lives.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Every gene's bounds, in gene order.
    pub fn bounds(&self) -> &[GeneBounds] {
        &self.bounds
    }

    /// Number of genes.
    pub fn len(&self) -> usize {
        self.bounds.len()
    }

    /// Whether there are no genes (never).
    pub fn is_empty(&self) -> bool {
        self.bounds.is_empty()
    }

    /// Individual `k` of the first generation: sections spread over the lap with random
    /// lengths and currents (the first at the standing start), half the population
    /// constant-current and half ramping either way. Draws from `rng` in a fixed order.
    pub(crate) fn random(&self, rng: &mut Rng, k: usize) -> Vec<f64> {
        let l = &self.layout;
        let m = l.motoring_sections();
        let lap = self.lap_m;
        let mut g = vec![0.0; self.len()];
        // Starts spread evenly with jitter.
        for j in 1..m {
            let base = lap * j as f64 / m as f64 * 0.9;
            g[j - 1] = base + (rng.uniform() - 0.5) * lap / m as f64 * 0.5;
        }
        g[l.brake_start()] = lap * (0.85 + 0.13 * rng.uniform());
        for j in 0..m {
            g[l.length(j)] = 20.0 + rng.uniform() * lap / (2.0 * m as f64);
            let current = 5.0 + rng.uniform() * 40.0;
            g[l.current(j)] = current;
            if let Some(e) = l.current_end(j) {
                g[e] = if k % 2 == 0 {
                    current
                } else {
                    current * (0.4 + 1.2 * rng.uniform())
                };
            }
        }
        if let Some(i) = l.gear_ratio() {
            let b = self.bounds[i];
            g[i] = b.lo + rng.uniform() * (b.hi - b.lo);
        }
        if let Some(i) = l.motor_index() {
            g[i] = rng.index(l.motors()) as f64;
        }
        g
    }

    /// Strategy genes (the first [`Layout::strategy_len`] genes) from a strategy with the
    /// layout's number of sections, or `None` if it has another number (a ramping section
    /// seeds constant-current genes with its start current when the layout has no ramps).
    pub fn encode_strategy(&self, s: &Strategy) -> Option<Vec<f64>> {
        let l = &self.layout;
        let motors: Vec<SectionGenes> = s
            .sections
            .iter()
            .filter_map(|x| match *x {
                Section::Motor {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a,
                } => Some(SectionGenes {
                    start_m,
                    length_m,
                    current_a,
                    current_end_a: current_end_a.unwrap_or(current_a),
                }),
                Section::Brake { .. } => None,
            })
            .collect();
        let brake = match s.sections.iter().find_map(|x| match *x {
            Section::Brake { start_m } => Some(start_m),
            Section::Motor { .. } => None,
        }) {
            Some(b) => b,
            None if self.flying => self.lap_m,
            None => return None,
        };
        if motors.len() != l.motoring_sections() {
            return None;
        }
        let mut g = vec![0.0; l.strategy_len()];
        for (j, sec) in motors.iter().enumerate() {
            l.set_section(&mut g, j, sec);
        }
        g[l.brake_start()] = brake;
        Some(g)
    }

    /// Round to steps, clip to bounds, and repair the layout (sorted by start with section
    /// 1 first, no overlap, inside the lap, the brake after the last section and leaving
    /// room to stop). Writes the repaired genes back (Lamarckian repair).
    pub fn repair(&self, g: &mut [f64]) {
        for (x, b) in g.iter_mut().zip(&self.bounds) {
            *x = b.snap(*x);
        }
        let l = &self.layout;
        let m = l.motoring_sections();
        let min_len = self.min_section_m;
        // Sections sorted by start (section 1 stays first).
        let mut secs: Vec<SectionGenes> = (0..m).map(|j| l.section(g, j)).collect();
        secs[1..].sort_by(|a, b| a.start_m.total_cmp(&b.start_m));
        let mut brake = g[l.brake_start()];
        let brake_latest = self.stop_m - self.min_brake_m;
        // Sweep forward: each section starts at or after the previous end.
        let mut end = 0.0f64;
        for s in secs.iter_mut() {
            s.start_m = s.start_m.max(end);
            end = s.start_m + s.length_m;
        }
        // Fit everything before the brake, which must leave room to stop: shrink the
        // sections from the last backwards if needed.
        let room = brake.min(brake_latest);
        if end > room {
            let mut limit = room;
            for s in secs.iter_mut().rev() {
                if s.start_m + s.length_m > limit {
                    s.length_m = (limit - s.start_m).max(min_len);
                    if s.start_m + s.length_m > limit {
                        s.start_m = (limit - s.length_m).max(0.0);
                    }
                }
                limit = s.start_m;
            }
            secs[0].start_m = 0.0;
            end = secs
                .iter()
                .map(|s| s.start_m + s.length_m)
                .fold(0.0, f64::max);
        }
        brake = brake.max(end).min(brake_latest);
        for (j, s) in secs.iter().enumerate() {
            // Whole metres for the driver, never past the room the section was fitted
            // into (rounding 459.6 m up would run a flying lap's last section off the lap).
            let start_m = s.start_m.round();
            let mut length_m = s.length_m.round().max(1.0);
            if start_m + length_m > room.max(s.start_m + s.length_m) + 1e-9 {
                length_m = (s.start_m + s.length_m - start_m).floor().max(1.0);
            }
            let repaired = SectionGenes {
                start_m,
                length_m,
                ..*s
            };
            l.set_section(g, j, &repaired);
        }
        g[l.brake_start()] = brake.round();
    }

    /// What repaired genes mean: the strategy, the gear ratio and the motor index.
    pub fn decode(&self, g: &[f64]) -> Decoded {
        let l = &self.layout;
        let m = l.motoring_sections();
        let mut sections = Vec::with_capacity(m + 1);
        for j in 0..m {
            let s = l.section(g, j);
            let current_end_a = l
                .ramps()
                .then_some(s.current_end_a)
                .filter(|&e| e != s.current_a);
            sections.push(Section::Motor {
                start_m: s.start_m,
                length_m: s.length_m,
                current_a: s.current_a,
                current_end_a,
            });
        }
        if !self.flying {
            sections.push(Section::Brake {
                start_m: g[l.brake_start()],
            });
        }
        Decoded {
            strategy: Strategy { sections },
            gear_ratio: l.gear_ratio().map(|k| g[k]),
            motor: l.motor_index().map(|k| g[k].round() as usize),
        }
    }
}
