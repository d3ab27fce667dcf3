//! What a user checks after an import: the corners found on the lap and the
//! [`TrackSummary`] (length, closure, direction, elevation and grade ranges, corners).

use super::{Corner, Track, TrackOptions, TrackSummary};

impl Track {
    /// The corners: runs of |κ| above `1 / corner_radius_m` with one sign, merged across
    /// gaps up to `corner_merge_gap_m` and across the lap line, kept when they turn at
    /// least `corner_min_angle_deg`.
    pub(super) fn find_corners(&self, opts: &TrackOptions) -> Vec<Corner> {
        let threshold = 1.0 / opts.corner_radius_m;
        let k = &self.curvature_per_m;
        let n = self.steps();
        // Runs of |κ| > threshold with one sign, as node ranges [a, b).
        let mut runs: Vec<(usize, usize, f64)> = Vec::new();
        let mut i = 0;
        while i < n {
            if k[i].abs() > threshold {
                let s = k[i].signum();
                let a = i;
                while i < n && k[i].abs() > threshold && k[i].signum() == s {
                    i += 1;
                }
                runs.push((a, i, s));
            } else {
                i += 1;
            }
        }
        // Merge runs of the same hand separated by short gaps.
        let gap_nodes = (opts.corner_merge_gap_m / self.step_m).round() as usize;
        let mut merged: Vec<(usize, usize, f64)> = Vec::new();
        for r in runs {
            if let Some(last) = merged.last_mut() {
                if last.2 == r.2 && r.0 - last.1 <= gap_nodes {
                    last.1 = r.1;
                    continue;
                }
            }
            merged.push(r);
        }
        // A corner that straddles the lap line.
        if merged.len() >= 2 {
            let first = merged[0];
            let last = merged[merged.len() - 1];
            if first.0 == 0 && last.1 == n && first.2 == last.2 {
                merged.remove(0);
                let l = merged.len() - 1;
                merged[l].1 = n + first.1;
            }
        }
        merged
            .into_iter()
            .filter_map(|(a, b, s)| {
                let mut angle = 0.0;
                let mut kmax = 0.0f64;
                let mut apex = a;
                for j in a..b {
                    let jj = j % n;
                    angle += k[jj] * self.step_m;
                    if k[jj].abs() > kmax {
                        kmax = k[jj].abs();
                        apex = jj;
                    }
                }
                let angle_deg = angle.to_degrees();
                (angle_deg.abs() >= opts.corner_min_angle_deg).then(|| Corner {
                    start_m: self.x_m(a),
                    end_m: self.x_m(b) % (self.length_m + 1e-9),
                    hand: if s > 0.0 {
                        "left".into()
                    } else {
                        "right".into()
                    },
                    min_radius_m: 1.0 / kmax,
                    apex_m: self.x_m(apex),
                    angle_deg,
                })
            })
            .collect()
    }

    /// The summary of what came out of the import.
    pub fn summary(&self) -> TrackSummary {
        let zmin = self
            .elevation_m
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let zmax = self
            .elevation_m
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let gmin = self.grade_rad.iter().copied().fold(f64::INFINITY, f64::min);
        let gmax = self
            .grade_rad
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let climb = self
            .elevation_m
            .windows(2)
            .map(|w| (w[1] - w[0]).max(0.0))
            .sum();
        TrackSummary {
            name: self.name.clone(),
            format: self.format.clone(),
            length_m: self.length_m,
            steps: self.steps(),
            step_m: self.step_m,
            closure_gap_m: self.closure_gap_m,
            direction: self.direction(),
            heading_change_deg: self.heading_change_rad().to_degrees(),
            elevation_min_m: zmin,
            elevation_max_m: zmax,
            grade_min_pct: crate::math::tan(gmin) * 100.0,
            grade_max_pct: crate::math::tan(gmax) * 100.0,
            total_climb_m: climb,
            stops_m: self.stops_m.clone(),
            corners: self.corners.clone(),
            columns: self.columns.clone(),
            notes: self.notes.clone(),
        }
    }
}
