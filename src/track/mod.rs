//! The lap: a closed track resampled at a uniform step Δx (default 1 m), with elevation,
//! grade, signed curvature and plan coordinates at each node, and the summary a user needs
//! to trust an import (length, closure, direction, elevation and grade ranges, corners).
//!
//! Importers ([`shell`], [`table`], [`gpx`], [`native`], [`segments`], [`openlap`],
//! [`xlsx`]) turn a file into [`RawTrack`] samples, each saying which columns it used for
//! what and what it assumed; [`Track::from_raw`] validates, resamples and smooths them.
//! Smoothing windows are given in metres, not samples, so results do not depend on the
//! file's sampling. [`from_log`] makes a track from a logged lap's positions.
//!
//! Which reader a file goes to is in `recognise` (text) and `bytes` (a workbook, text
//! encodings, the data URL a workbook is kept as); delimited text as a spreadsheet opens
//! it in `text`, header names and units in `header`, GPX's XML in `xml`. The numerics of
//! resampling and smoothing are in `resample`, the CSV cells of the fixed layouts in
//! `cells`, the corners and the summary in `summary`, the built-in tracks in `builtin`;
//! this file holds the types and the import itself.

mod builtin;
pub mod bytes;
mod cells;
pub mod from_log;
pub mod gpx;
mod header;
pub mod native;
pub mod openlap;
mod recognise;
mod resample;
pub mod rules;
pub mod segments;
pub mod shell;
pub mod source;
mod summary;
pub mod table;
mod text;
pub mod xlsx;
mod xml;

pub use builtin::{BUILTIN_TRACKS, DEFAULT_TRACK};
pub(crate) use cells::{column, parse_cell, read_csv};
pub(crate) use resample::{integrate_plan, interp};
pub use source::TrackSource;

use crate::error::TrackError;
use resample::{
    cell_average_curvature, check_magnitudes, curvature_from_coords, periodic_moving_average,
    resample_coords, spike_check,
};
use serde::{Deserialize, Serialize};

/// Longest lap accepted, m: the lap is held (and simulated) at every step, so a file
/// whose distances run to millions of metres (a unit slip, a stray last row) is refused
/// instead of exhausting memory.
pub const MAX_LAP_LENGTH_M: f64 = 1.0e5;

/// Largest |elevation| accepted, m (far beyond any datum; keeps sums finite).
const MAX_ABS_ELEVATION_M: f64 = 1.0e5;

/// Largest |plan coordinate| accepted in the local frame, m (ten times the Earth's
/// circumference; keeps squared distances finite).
const MAX_ABS_PLAN_M: f64 = 1.0e8;

/// Largest |curvature| accepted, 1/m (a 1 mm radius; keeps the integrated heading finite).
const MAX_ABS_CURVATURE_PER_M: f64 = 1.0e3;

/// Options for turning raw samples into a [`Track`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackOptions {
    /// Resampling step, m. The step actually used is `length / round(length / step)`, so
    /// the lap length is kept exactly. Default 1 m (the seed's step).
    pub step_m: f64,
    /// Window of the centred moving average applied to elevation before the grade is
    /// taken, m. Larger values remove more GPS noise but flatten short ramps. Default 20 m.
    pub elevation_window_m: f64,
    /// Window over which heading change is measured to get curvature from coordinates, m.
    /// Larger values give smoother curvature but round off tight corners. Default 10 m.
    pub curvature_window_m: f64,
    /// Largest plan gap between the last and first point for a lap to count as closed, m.
    pub closure_tolerance_m: f64,
    /// Largest elevation gap between the end and the start of the lap, m.
    pub height_closure_tolerance_m: f64,
    /// An elevation sample further than this from the median of its neighbours (within
    /// `spike_window_m`) is an error, m.
    pub spike_threshold_m: f64,
    /// Half-window of the spike test, m.
    pub spike_window_m: f64,
    /// A corner is where |curvature| exceeds `1 / corner_radius_m`, m. Default 80 m.
    pub corner_radius_m: f64,
    /// Corners with less heading change than this are ignored, degrees.
    pub corner_min_angle_deg: f64,
    /// Corners of the same hand closer than this are merged, m.
    pub corner_merge_gap_m: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            step_m: 1.0,
            elevation_window_m: 20.0,
            curvature_window_m: 10.0,
            closure_tolerance_m: 5.0,
            height_closure_tolerance_m: 1.0,
            spike_threshold_m: 3.0,
            spike_window_m: 10.0,
            corner_radius_m: 80.0,
            corner_min_angle_deg: 20.0,
            corner_merge_gap_m: 15.0,
        }
    }
}

impl TrackOptions {
    fn validate(&self) -> Result<(), TrackError> {
        let checks: [(&str, f64, f64, f64); 8] = [
            ("step_m", self.step_m, 0.05, 20.0),
            ("elevation_window_m", self.elevation_window_m, 0.0, 500.0),
            ("curvature_window_m", self.curvature_window_m, 0.0, 200.0),
            ("closure_tolerance_m", self.closure_tolerance_m, 0.0, 1.0e4),
            (
                "height_closure_tolerance_m",
                self.height_closure_tolerance_m,
                0.0,
                1.0e3,
            ),
            ("spike_threshold_m", self.spike_threshold_m, 0.01, 1.0e4),
            ("corner_radius_m", self.corner_radius_m, 1.0, 1.0e5),
            ("corner_merge_gap_m", self.corner_merge_gap_m, 0.0, 1.0e4),
        ];
        for (field, value, lo, hi) in checks {
            if !(value.is_finite() && value >= lo && value <= hi) {
                return Err(TrackError::BadOption {
                    field: field.into(),
                    value,
                    valid: format!("[{lo}, {hi}]"),
                });
            }
        }
        Ok(())
    }
}

/// Where the plan-view shape of a raw track comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// Coordinates (east, north) in metres at each sample; curvature is computed.
    Coordinates(Vec<[f64; 2]>),
    /// Signed curvature (1/m) at each sample, exact (segment tables, native CSV); the
    /// coordinates for the map are integrated from it, or taken as given.
    Curvature {
        /// Signed curvature at each sample, 1/m.
        curvature_per_m: Vec<f64>,
        /// Whether each value holds until the next sample (a segment table's arcs), so
        /// nodes take cell averages; otherwise values are point samples, interpolated.
        piecewise_constant: bool,
        /// Coordinates, when the file has them.
        coordinates: Option<Vec<[f64; 2]>>,
    },
}

/// One column of a track file (or element of a GPX file) and what it was read as.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackColumn {
    /// The column as named in the file (`altitude (m)`, `UTMX`, `<ele>`).
    pub column: String,
    /// What it was used for, in words (`latitude`, `elevation`, `not used`…).
    pub used_for: String,
    /// The unit it was read in (`deg`, `m`, `km`), with what was assumed and why when the
    /// header gave none; empty for a column not used.
    pub unit: String,
}

/// Samples as read from a file: strictly increasing distance, elevation, and the plan.
#[derive(Debug, Clone, PartialEq)]
pub struct RawTrack {
    /// Name shown to the user.
    pub name: String,
    /// Format the samples came from (`shell`, `gpx`, `native`, `segments`).
    pub format: String,
    /// Distance from the lap line of each sample, m (strictly increasing, first is 0).
    pub distance_m: Vec<f64>,
    /// Elevation of each sample, m.
    pub elevation_m: Vec<f64>,
    /// The file row (1-based line) of each sample, for error messages.
    pub rows: Vec<usize>,
    /// The plan.
    pub plan: Plan,
    /// Geographic origin (longitude, latitude in degrees) of the east/north frame, if known.
    pub origin_lon_lat: Option<[f64; 2]>,
    /// Whether the plan's axes are east and north on the ground (map coordinates); not for
    /// a shape integrated from curvature alone (segment tables), which points wherever
    /// its first step was laid.
    pub plan_oriented: bool,
    /// Whether the samples already end at the start point (the last sample is the lap line
    /// again). If not, the closing gap is added as a last straight step.
    pub ends_at_start: bool,
    /// Whether the plan is exact (authored) rather than measured: no curvature smoothing.
    pub exact_plan: bool,
    /// What each column of the file was read as.
    pub columns: Vec<TrackColumn>,
    /// What the reader assumed or did that the user should know (a unit it decided, a lap
    /// closed by hand, no elevation so a flat track…), in words.
    pub notes: Vec<String>,
}

/// Turn direction of a lap seen from above.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Total heading change −360°.
    Clockwise,
    /// Total heading change +360°.
    CounterClockwise,
}

/// A corner found in the curvature profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Corner {
    /// Where |curvature| first exceeds the corner threshold, m from the lap line.
    pub start_m: f64,
    /// Where it falls back below it, m.
    pub end_m: f64,
    /// `left` or `right`.
    pub hand: String,
    /// The smallest radius in the corner, m.
    pub min_radius_m: f64,
    /// Where the smallest radius is, m.
    pub apex_m: f64,
    /// Heading change through the corner, degrees (signed: + left).
    pub angle_deg: f64,
}

/// What an import produced, for the user to check against the real track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackSummary {
    /// Track name.
    pub name: String,
    /// Source format.
    pub format: String,
    /// Lap length, m.
    pub length_m: f64,
    /// Number of steps.
    pub steps: usize,
    /// Step used, m.
    pub step_m: f64,
    /// Plan gap between the file's last and first point, m (0 for authored laps that close).
    pub closure_gap_m: f64,
    /// Clockwise or counter-clockwise.
    pub direction: Direction,
    /// Total heading change, degrees.
    pub heading_change_deg: f64,
    /// Lowest elevation, m.
    pub elevation_min_m: f64,
    /// Highest elevation, m.
    pub elevation_max_m: f64,
    /// Steepest descent (smoothed), %.
    pub grade_min_pct: f64,
    /// Steepest climb (smoothed), %.
    pub grade_max_pct: f64,
    /// Total climb over the lap (sum of rises of the smoothed profile), m.
    pub total_climb_m: f64,
    /// Stop positions, m.
    pub stops_m: Vec<f64>,
    /// The corners, in lap order.
    pub corners: Vec<Corner>,
    /// What each column of the file was read as (and in which unit).
    #[serde(default)]
    pub columns: Vec<TrackColumn>,
    /// What the import assumed or did, in words (a unit decided from the positions, no
    /// elevation so a flat track, a lap closed by hand…).
    #[serde(default)]
    pub notes: Vec<String>,
}

/// A closed lap resampled at a uniform step. Node `i` is at `x = i · step_m`, for
/// `i = 0..=steps`; node `steps` is the lap line again. Step `i` goes from node `i` to `i+1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// Name shown to the user.
    pub name: String,
    /// Source format.
    pub format: String,
    /// The uniform step, m.
    pub step_m: f64,
    /// Lap length, m.
    pub length_m: f64,
    /// Smoothed elevation at each node, m (`steps + 1` values).
    pub elevation_m: Vec<f64>,
    /// Grade angle of each step, rad (`steps` values; positive uphill).
    pub grade_rad: Vec<f64>,
    /// Signed curvature at each node, 1/m (`steps + 1` values; positive left).
    pub curvature_per_m: Vec<f64>,
    /// Plan coordinates (east, north) at each node, m.
    pub east_m: Vec<f64>,
    /// Plan coordinates (east, north) at each node, m.
    pub north_m: Vec<f64>,
    /// Geographic origin of the plan frame (longitude, latitude, degrees), when known.
    pub origin_lon_lat: Option<[f64; 2]>,
    /// Whether the plan's axes point east and north: the file gave map coordinates
    /// (latitude and longitude, UTM, east and north). A shape integrated from curvature
    /// alone (a segment table) points wherever its first step was put, so a wind from a
    /// compass direction cannot be applied to it.
    pub plan_oriented: bool,
    /// Mandatory stop positions, m (the lap line, 0, by default).
    pub stops_m: Vec<f64>,
    /// Plan gap the file had between its end and start, m.
    pub closure_gap_m: f64,
    /// Corners found.
    pub corners: Vec<Corner>,
    /// What each column of the file was read as.
    pub columns: Vec<TrackColumn>,
    /// What the import assumed or did, in words.
    pub notes: Vec<String>,
}

impl Track {
    /// Validate, resample and smooth raw samples into a lap.
    pub fn from_raw(raw: RawTrack, opts: &TrackOptions) -> Result<Track, TrackError> {
        opts.validate()?;
        let RawTrack {
            name,
            format,
            mut distance_m,
            mut elevation_m,
            mut rows,
            plan,
            origin_lon_lat,
            plan_oriented,
            ends_at_start,
            exact_plan,
            columns,
            notes,
        } = raw;
        const MIN_ROWS: usize = 4;
        if distance_m.len() < MIN_ROWS {
            return Err(TrackError::TooFewRows {
                rows: distance_m.len(),
                min_rows: MIN_ROWS,
            });
        }
        for k in 1..distance_m.len() {
            if distance_m[k].partial_cmp(&distance_m[k - 1]) != Some(std::cmp::Ordering::Greater) {
                return Err(TrackError::DistanceNotIncreasing {
                    row: rows[k],
                    distance_m: distance_m[k],
                    previous_m: distance_m[k - 1],
                });
            }
        }
        check_magnitudes(&elevation_m, &plan, &rows)?;
        spike_check(&distance_m, &elevation_m, &rows, opts)?;

        // Plan: coordinates for closure and curvature (or exact curvature).
        let (mut coords, curvature_raw) = match plan {
            Plan::Coordinates(c) => (Some(c), None),
            Plan::Curvature {
                curvature_per_m,
                coordinates,
                piecewise_constant,
            } => (coordinates, Some((curvature_per_m, piecewise_constant))),
        };
        let mut closure_gap_m = 0.0;
        if let Some(c) = coords.as_mut() {
            let first = c[0];
            let last = *c.last().expect("at least MIN_ROWS samples");
            let gap = ((last[0] - first[0]) * (last[0] - first[0])
                + (last[1] - first[1]) * (last[1] - first[1]))
                .sqrt();
            closure_gap_m = gap;
            if gap > opts.closure_tolerance_m {
                return Err(TrackError::NotClosed {
                    gap_m: gap,
                    tolerance_m: opts.closure_tolerance_m,
                });
            }
            if !ends_at_start && gap > 1e-9 {
                // Close the loop with a last straight step back to the first point.
                let d = distance_m.last().copied().unwrap_or(0.0) + gap;
                distance_m.push(d);
                elevation_m.push(elevation_m[0]);
                rows.push(rows.last().copied().unwrap_or(0));
                c.push(first);
            }
        }
        let z_gap = elevation_m.last().copied().unwrap_or(0.0) - elevation_m[0];
        if z_gap.abs() > opts.height_closure_tolerance_m {
            return Err(TrackError::NotClosedInHeight {
                gap_m: z_gap,
                tolerance_m: opts.height_closure_tolerance_m,
            });
        }

        let d0 = distance_m[0];
        let length_m = distance_m.last().copied().unwrap_or(0.0) - d0;
        if !(length_m.is_finite() && length_m > 10.0 * opts.step_m) {
            return Err(TrackError::TooFewRows {
                rows: distance_m.len(),
                min_rows: MIN_ROWS,
            });
        }
        if length_m > MAX_LAP_LENGTH_M {
            return Err(TrackError::TooLong {
                length_m,
                max_m: MAX_LAP_LENGTH_M,
            });
        }
        let steps = ((length_m / opts.step_m).round() as usize).max(4);
        let ds = length_m / steps as f64;
        let xs: Vec<f64> = distance_m.iter().map(|d| d - d0).collect();

        // Elevation: resample, then periodic moving average; make the lap close exactly.
        let mut z: Vec<f64> = (0..steps)
            .map(|i| interp(&xs, &elevation_m, i as f64 * ds))
            .collect();
        // Remove the residual height gap linearly (it is within tolerance).
        let zg = elevation_m.last().copied().unwrap_or(0.0) - elevation_m[0];
        for (i, zi) in z.iter_mut().enumerate() {
            *zi -= zg * (i as f64 / steps as f64);
        }
        let half_z = ((opts.elevation_window_m / ds) / 2.0).floor() as usize;
        let mut z = periodic_moving_average(&z, half_z);
        z.push(z[0]);
        let grade_rad: Vec<f64> = z
            .windows(2)
            .map(|w| crate::math::atan((w[1] - w[0]) / ds))
            .collect();

        // Curvature and plan coordinates at nodes.
        let (curvature, east, north) = match (curvature_raw, coords) {
            (Some((k_raw, piecewise_constant)), c) => {
                let mut k = if piecewise_constant {
                    cell_average_curvature(&xs, &k_raw, length_m, steps, ds)
                } else {
                    (0..=steps)
                        .map(|i| interp(&xs, &k_raw, i as f64 * ds))
                        .collect()
                };
                if !exact_plan {
                    let half = ((opts.curvature_window_m / ds) / 2.0).floor() as usize;
                    k.pop();
                    k = periodic_moving_average(&k, half);
                    k.push(k[0]);
                }
                let (e, n) = match c {
                    Some(c) => resample_coords(&xs, &c, steps, ds),
                    None => integrate_plan(&k, ds),
                };
                (k, e, n)
            }
            (None, Some(c)) => {
                let (e, n) = resample_coords(&xs, &c, steps, ds);
                let k = curvature_from_coords(&e, &n, ds, opts.curvature_window_m);
                (k, e, n)
            }
            (None, None) => {
                return Err(TrackError::Gpx(
                    "no plan data (neither coordinates nor curvature)".into(),
                ))
            }
        };
        let mut track = Track {
            name,
            format,
            step_m: ds,
            length_m,
            elevation_m: z,
            grade_rad,
            curvature_per_m: curvature,
            east_m: east,
            north_m: north,
            origin_lon_lat,
            plan_oriented,
            stops_m: vec![0.0],
            closure_gap_m,
            corners: Vec::new(),
            columns,
            notes,
        };
        track.corners = track.find_corners(opts);
        Ok(track)
    }

    /// Number of steps in the lap.
    pub fn steps(&self) -> usize {
        self.grade_rad.len()
    }

    /// Position of node `i`, m.
    pub fn x_m(&self, i: usize) -> f64 {
        i as f64 * self.step_m
    }

    /// The node nearest to a position (clamped to the lap).
    pub fn node_at(&self, x_m: f64) -> usize {
        if !x_m.is_finite() || x_m <= 0.0 {
            return 0;
        }
        ((x_m / self.step_m).round() as usize).min(self.steps())
    }

    /// Total heading change, rad (∫ κ ds).
    pub fn heading_change_rad(&self) -> f64 {
        self.curvature_per_m[..self.steps()].iter().sum::<f64>() * self.step_m
    }

    /// Clockwise or counter-clockwise, from the total heading change.
    pub fn direction(&self) -> Direction {
        if self.heading_change_rad() < 0.0 {
            Direction::Clockwise
        } else {
            Direction::CounterClockwise
        }
    }

    /// Read any supported track file from its text, recognising the format from the
    /// content (the XML prolog for GPX, else the header); a workbook kept as a data URL
    /// (see [`bytes::data_url`]) is read from its bytes. `name` is shown to the user.
    pub fn from_text(name: &str, text: &str, opts: &TrackOptions) -> Result<Track, TrackError> {
        let raw = match bytes::from_data_url(text) {
            Some(b) => xlsx::read(name, &b?)?,
            None => recognise::raw_from_text(name, text)?,
        };
        Track::from_raw(raw, opts)
    }

    /// Read any supported track file from its bytes: an Excel workbook (`.xlsx`), or text
    /// in UTF-8, UTF-16 or Latin-1 (see [`bytes`]). `name` is shown to the user.
    pub fn from_bytes(name: &str, bytes: &[u8], opts: &TrackOptions) -> Result<Track, TrackError> {
        Track::from_raw(bytes::raw_from_bytes(name, bytes)?, opts)
    }
}
