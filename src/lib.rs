//! # Mileage Studio core
//!
//! The simulation core of a design studio for Shell Eco-marathon cars: a lap at 1 m steps
//! with longitudinal dynamics, bicycle-model cornering drag, traction, a BLDC motor, the
//! transmission, the fuel cell, DC-DC converters and an optional supercapacitor, giving lap
//! time, an energy ledger, hydrogen and the score. Pure Rust: no JavaScript types, no
//! files, no clock, no threads (the command line and the web face bring those).
//!
//! Modules, one line each:
//! - [`error`]: the typed errors every fallible call returns.
//! - [`units`]: unit conversions used at the edges (km/h, rpm, %).
//! - [`math`]: portable transcendental functions (same bits natively and in wasm).
//! - [`track`]: the resampled lap and its importers (organisers' file, GPX, native CSV,
//!   segment table), smoothing and the track summary.
//! - [`vehicle`]: mass, geometry, aero and tyre parameters, and the derived constants.
//! - [`cornering`]: the steady-state bicycle model, its (speed, curvature) map and the
//!   one-driven-wheel compensation drag.
//! - [`traction`]: rear-axle load and the traction limit (docs/model.md#traction, corrected formula).
//! - [`transmission`]: gear ratio as a number or as stages/teeth, efficiencies, inertia.
//! - [`motor`]: the DC-side BLDC model, its limits, the efficiency map and the catalogue.
//! - [`fuel_cell`]: fuel-cell efficiency curves and the catalogue.
//! - [`catalogue`]: the one lookup of the shipped catalogues (an entry by id, or an error
//!   listing the ids), used by [`motor`] and [`fuel_cell`].
//! - [`powertrain`]: fuel-cell-active and parallel-active-hybrid energy flows, the energy
//!   managers and supercapacitor sizing.
//! - [`hydrogen`]: hydrogen mass, volume at the reference state, and the scores.
//! - [`strategy`]: the Adaptive Sections driving strategy.
//! - [`study`]: the design studies (sections, gear, regen, sensitivity, breakdown,
//!   supercap, traction, time-limit), each point re-optimised.
//! - [`design`]: the versioned design file (JSON, `"schema": 3`, older schemas migrated) and its validation.
//! - [`designs`]: the shipped designs (the seed's car, battery-electric Urban Concept and Prototype, hydrogen Prototype) and switching a design's powertrain.
//! - [`robustness`]: how sure a plan is when a person drives it: a Monte Carlo over the
//!   attempt with the driver's and the car's tolerances.
//! - [`plot`]: the charts (studies, Sankey diagram, efficiency map), drawn with plotters.
//! - [`fields`]: the editor's view of a design: grouped fields in user units with provenance.
//! - [`labels`]: the fields' names, units and editor groups, and ranges said in words.
//! - [`glossary`]: the page's short glossary (km/m³, feasible, DP bound, …), tied to `docs/model.md`.
//! - [`studio`]: the studio's state and edits (design, track, drags, lap, views), natively.
//! - [`share`]: share links, the design and track compressed into the URL fragment.
//! - [`sim`]: the lap simulation, its violations, trace and energy ledger.
//! - [`selfcheck`]: a fixed workload printed bit for bit (native vs wasm comparison).
//! - [`log`]: a team's own logged laps (CSV, GPX, RaceChrono), map-matched onto a track.
//! - [`calibrate`]: rolling resistance and C_D·A fitted to the coast-downs of a logged lap.
//! - `web` (wasm32-unknown-unknown only): the wasm-bindgen face for the page.
//! - [`optimize`]: the mixed-integer genetic algorithm (stepped) and the
//!   dynamic-programming bound on the least hydrogen.
//!
//! ## Sign conventions (written once, here)
//!
//! - `x` is distance along the lap from the lap line, metres, `x ∈ [0, lap_length_m]`.
//! - Forces are positive forward; resistances are reported as positive magnitudes that
//!   oppose motion (grade is signed: positive uphill).
//! - Motor DC current is positive when motoring, negative when braking electrically.
//! - Curvature is signed: positive for a left (counter-clockwise) turn, `1/R` in 1/m.
//! - Energies in the ledger are joules per lap, positive as losses/consumption.
//!
//! SI units inside: m, s, kg, N, N·m, rad/s, W, J, V, A. Every field name or doc carries
//! its unit.
//!
//! ## Use
//!
//! ```
//! use mileage_studio::{Design, Simulator, Track};
//!
//! let design = Design::default_design(); // the seed's car, on the default track
//! let track = Track::builtin(&design.track)?;
//! let mut sim = Simulator::new(&design, &track)?;
//! let lap = sim.simulate(&design.strategy, false);
//! assert!(lap.feasible && lap.lap_time_s <= 322.5);
//! assert!(lap.energy_j.residual_pct_of_motor_input < 0.5);
//! println!("{:.1} km/m³ in {:.1} s", lap.km_per_m3, lap.lap_time_s);
//! # Ok::<(), mileage_studio::Error>(())
//! ```

#![warn(missing_docs)]

pub mod calibrate;
pub mod catalogue;
pub mod cornering;
pub mod design;
pub mod designs;
pub mod error;
pub mod fields;
pub mod fuel_cell;
pub mod glossary;
pub mod hydrogen;
pub mod labels;
pub mod log;
pub mod math;
pub mod motor;
pub mod optimize;
pub mod plan;
pub mod plot;
pub mod powertrain;
pub mod robustness;
pub mod selfcheck;
pub mod share;
pub mod sim;
pub mod strategy;
pub mod studio;
pub mod study;
pub mod track;
pub mod traction;
pub mod transmission;
pub mod units;
pub mod vehicle;

#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
pub mod web;

pub use design::Design;
pub use error::{Error, Result};
pub use sim::{LapResult, Simulator};
pub use strategy::{Section, Strategy};
pub use track::Track;

/// Standard gravity, m/s² (the default of [`design::Environment::gravity_m_s2`]).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
