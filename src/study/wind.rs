//! Wind: the score and the lap time over wind speed × the direction it blows from, each
//! point re-optimised, beside the design's own (calm) strategy kept as it is: how much a
//! calm plan loses on a windy day, whether it still meets the lap-time limit, and how much
//! re-planning wins back (docs/model.md#the-wind-study). Needs a track with map
//! coordinates; on a shape-only track its windy points are refused in words.

use super::{g, h2, km, point, Body, PlotSpec, PointResult, PolarSpec, Rows, StudyDef};
use crate::design::Design;
use crate::optimize::GaSettings;

/// The wind speeds swept, m/s: a breezy and a windy day (Beaufort 2–3 and 4).
pub const SPEEDS_M_S: [f64; 2] = [3.0, 6.0];
/// The directions swept (where the wind blows from), degrees clockwise from north.
pub const DIRECTIONS_DEG: [f64; 8] = [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0];

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "wind",
    title: "wind speed × direction",
    points,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Polar(PolarSpec {
        title: "Score in wind, against calm",
        speed: "wind_m_s",
        direction: "from_deg",
        optimised: "km_per_m3",
        kept: "calm_plan_km_per_m3",
        kept_valid: "calm_plan_meets_limit",
    }),
    current: |_, _| None,
    sweep: None,
    choice: false,
    // The wind is the day's, not the design's choice.
    usable: false,
};

// Calm first (the reference every row is compared with), then each speed from every
// direction.
fn points(base: &Design, ga: &GaSettings, _: Option<[f64; 2]>) -> Vec<super::Point> {
    let at = |speed: f64, from: f64| {
        let mut d = base.clone();
        d.environment.wind.speed_m_s = speed;
        d.environment.wind.from_deg = from;
        let label = if speed == 0.0 {
            "calm".to_string()
        } else {
            format!("{speed} m/s from {from}°")
        };
        point(
            label,
            d,
            ga.clone(),
            vec![("wind_m_s", speed), ("from_deg", from)],
        )
    };
    let mut out = vec![at(0.0, 0.0)];
    for s in SPEEDS_M_S {
        for f in DIRECTIONS_DEG {
            out.push(at(s, f));
        }
    }
    out
}

fn table(results: &[PointResult]) -> Body {
    let own = |r: &PointResult, f: fn(&super::OwnLap) -> f64| r.own.as_ref().map(f);
    Body {
        columns: vec![
            "wind_m_s",
            "from_deg",
            "hydrogen_g",
            "km_per_m3",
            "lap_time_s",
            "calm_plan_hydrogen_g",
            "calm_plan_km_per_m3",
            "calm_plan_lap_time_s",
            "calm_plan_meets_limit",
        ],
        rows: results
            .iter()
            .map(|r| {
                vec![
                    Some(r.params[0].1),
                    Some(r.params[1].1),
                    h2(r),
                    km(r),
                    g(r, |l| l.lap_time_s),
                    own(r, |o| o.energy_per_lap),
                    own(r, |o| o.score),
                    own(r, |o| o.lap_time_s),
                    own(r, |o| if o.valid { 1.0 } else { 0.0 }),
                ]
            })
            .collect(),
        ..Body::default()
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let (speed, from) = (t.col("wind_m_s"), t.col("from_deg"));
    let (opt, kept) = (t.col("km_per_m3"), t.col("calm_plan_km_per_m3"));
    let meets = t.col("calm_plan_meets_limit");
    let Some(calm) = (0..t.rows.len()).find(|&i| t.at(i, speed) == Some(0.0)) else {
        return out;
    };
    let Some(calm_score) = t.at(calm, opt) else {
        return out;
    };
    for s in SPEEDS_M_S {
        let rows: Vec<usize> = (0..t.rows.len())
            .filter(|&i| t.at(i, speed) == Some(s))
            .collect();
        let change = |i: usize, c| t.at(i, c).map(|v| 100.0 * (v / calm_score - 1.0));
        let dir = |i: usize| format!("{:.0}°", t.at(i, from).unwrap_or(f64::NAN));
        let by = |c| {
            let mut v: Vec<(usize, f64)> = rows
                .iter()
                .filter_map(|&i| change(i, c).map(|x| (i, x)))
                .collect();
            v.sort_by(|a, b| a.1.total_cmp(&b.1));
            v
        };
        let replanned = by(opt);
        if let (Some(&(wi, w)), Some(&(bi, b))) = (replanned.first(), replanned.last()) {
            out.push(format!(
                "in a {s:.0} m/s wind, re-optimised for the day, the score is {w:+.1} % against calm at worst (from {}) and {b:+.1} % at best (from {}){}",
                dir(wi),
                dir(bi),
                t.spread_clause(calm, wi, "km_per_m3")
            ));
        }
        let misses: Vec<usize> = rows
            .iter()
            .copied()
            .filter(|&i| t.at(i, meets) == Some(0.0))
            .collect();
        let kept_ok: Vec<(usize, f64)> = by(kept)
            .into_iter()
            .filter(|(i, _)| !misses.contains(i))
            .collect();
        let kept_words = kept_ok
            .first()
            .map(|&(i, c)| format!("; where it meets it, it scores {c:+.1} % against calm at worst (from {})", dir(i)))
            .unwrap_or_default();
        if !rows.is_empty() && misses.len() == rows.len() {
            out.push(format!(
                "the calm plan kept as it is misses the lap-time limit in a {s:.0} m/s wind from every direction swept: on such a day, re-plan"
            ));
        } else if misses.is_empty() {
            out.push(format!(
                "the calm plan kept as it is still meets the lap-time limit in a {s:.0} m/s wind from every direction swept{kept_words}"
            ));
        } else {
            let dirs: Vec<String> = misses.iter().map(|&i| dir(i)).collect();
            out.push(format!(
                "the calm plan kept as it is misses the lap-time limit in a {s:.0} m/s wind from {} of {} directions ({}): on such a day, re-plan{kept_words}",
                misses.len(),
                rows.len(),
                dirs.join(", ")
            ));
        }
    }
    out
}
