//! Cells: a battery-electric car's cells in series × the overall gear ratio, each point
//! re-optimised. The pack's voltage sets the motor's no-load speed and so the ratio that
//! suits it: more cells let a higher ratio run the motor faster at the same road speed.
//! The counts are the design's own and half, three quarters, five quarters and one and a
//! half times it (at least one cell), those over the event's pack voltage limit left out;
//! the ratios 4:1…16:1 in steps of 2 (or the range asked for). The strings in parallel,
//! the cell and the motor stay the design's. A design without a battery is refused
//! ([`super::Study::applies_to`]).

use super::gear::{findings, ratio_words};
use super::{g, h2, km, point, Body, LinesSpec, PlotSpec, PointResult, StudyDef, Sweep};
use crate::design::Design;
use crate::optimize::GaSettings;
use crate::transmission::TransmissionSpec;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "cells",
    title: "cells in series × gear ratios",
    points,
    table,
    findings,
    search_short: true,
    // One curve per cell count (the label without its ratio), each with its bounds.
    plot: PlotSpec::Lines(LinesSpec {
        title: "Score against overall gear ratio, one curve per pack (each point re-optimised)",
        x_label: "gear ratio (motor turns per wheel turn)",
        y_label: "score, km/m³",
        x: "gear_ratio",
        y: "km_per_m3",
        name: "",
        grouped: true,
        bound: Some("bound_km_per_m3"),
        whole: (true, false),
    }),
    current,
    sweep: Some(SWEEP),
    choice: true,
    usable: true,
};

/// The overall ratios swept: 4:1 to 16:1 in steps of 2; at most 2:1 to 30:1.
const SWEEP: Sweep = Sweep {
    column: "gear_ratio",
    plural: "gear ratios",
    what: "gear ratio",
    words: ratio_words,
    default: [4.0, 16.0],
    step: 2.0,
    limits: [2.0, 30.0],
    extend_by: 4.0,
};

/// The cell counts tried, as multiples of the design's own.
const SCALES: [f64; 5] = [0.5, 0.75, 1.0, 1.25, 1.5];

/// The design's own ratio, with its pack.
fn current(d: &Design, _: &GaSettings) -> Option<(f64, String)> {
    let (n, _) = d.transmission.ratio_and_efficiency().ok()?;
    let b = d.battery.as_ref()?;
    Some((
        n,
        format!(
            "this design: {} ({} cells in series)",
            ratio_words(n),
            b.cells_series
        ),
    ))
}

/// The cell counts tried on a pack of `own` cells in series whose full cell is at
/// `cell_max_v`, under the event's limit `limit_v` (if any): the multiples of
/// [`SCALES`], rounded, at least one, without repeats, in increasing order.
pub(crate) fn cell_counts(own: u32, cell_max_v: f64, limit_v: Option<f64>) -> Vec<u32> {
    let mut v: Vec<u32> = SCALES
        .iter()
        .map(|f| ((own as f64 * f).round() as u32).max(1))
        .filter(|&n| n == own || limit_v.is_none_or(|l| n as f64 * cell_max_v <= l))
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

fn points(base: &Design, ga: &GaSettings, range: Option<[f64; 2]>) -> Vec<super::Point> {
    let Some(b) = &base.battery else {
        return Vec::new();
    };
    let ratios = SWEEP.values(range.unwrap_or(SWEEP.default));
    let cell_max_v = b.max_voltage_v() / b.cells_series.max(1) as f64;
    let mut v = Vec::new();
    for n in cell_counts(b.cells_series, cell_max_v, base.event.battery_max_voltage_v) {
        for &ratio in &ratios {
            let mut d = base.clone();
            if let Some(b) = d.battery.as_mut() {
                b.cells_series = n;
            }
            d.transmission = TransmissionSpec::single(
                ratio,
                d.transmission
                    .ratio_and_efficiency()
                    .map(|x| x.1)
                    .unwrap_or(0.873),
                d.transmission.inertia_kgm2,
            );
            v.push(point(
                format!("{n} cells in series {}", ratio_words(ratio)),
                d,
                ga.clone(),
                vec![
                    ("gear_ratio", ratio),
                    ("cells_series", n as f64),
                    ("pack_max_voltage_v", n as f64 * cell_max_v),
                ],
            ));
        }
    }
    v
}

fn table(results: &[PointResult]) -> Body {
    Body {
        columns: vec![
            "gear_ratio",
            "cells_series",
            "hydrogen_g",
            "km_per_m3",
            "pack_max_voltage_v",
            "lowest_cell_voltage_v",
        ],
        rows: results
            .iter()
            .map(|r| {
                vec![
                    Some(r.params[0].1),
                    Some(r.params[1].1),
                    h2(r),
                    km(r),
                    Some(r.params[2].1),
                    g(r, |l| {
                        l.battery
                            .as_ref()
                            .map_or(f64::NAN, |b| b.lowest_cell_voltage_v)
                    })
                    .filter(|v| v.is_finite()),
                ]
            })
            .collect(),
        ..Body::default()
    }
}

#[cfg(test)]
mod tests {
    use super::cell_counts;

    #[test]
    fn counts_are_the_multiples_under_the_limit() {
        assert_eq!(cell_counts(12, 4.2, None), vec![6, 9, 12, 15, 18]);
        // 60 V: 14 cells of 4.2 V at most.
        assert_eq!(cell_counts(12, 4.2, Some(60.0)), vec![6, 9, 12]);
        assert_eq!(cell_counts(1, 4.2, None), vec![1, 2]);
    }
}
