//! Breakdown: where the optimum's energy goes, from hydrogen to the road, as the links of
//! a Sankey diagram (the seed's Figure 4.7).

use super::{lap, point, Body, PlotSpec, PointResult, Rows, StudyDef};
use crate::design::Design;
use crate::optimize::GaSettings;
use crate::sim::EnergyLedger;

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "breakdown",
    title: "energy breakdown",
    points: optimum,
    table,
    findings,
    search_short: true,
    plot: PlotSpec::Sankey {
        title: "Energy breakdown of the optimum, J per lap",
        column: "energy_j",
    },
    current: |_, _| None,
    sweep: None,
    choice: false,
    usable: false,
};

/// The one point of the studies of the optimum itself (breakdown, supercapacitor,
/// traction): the design as it is.
pub(super) fn optimum(
    base: &Design,
    ga: &GaSettings,
    _: Option<[f64; 2]>,
) -> Vec<super::Point> {
    vec![point("optimum".into(), base.clone(), ga.clone(), vec![])]
}

fn table(results: &[PointResult]) -> Body {
    let columns = vec!["energy_j", "share_of_hydrogen_pct"];
    let Some(l) = results.first().and_then(lap) else {
        return Body {
            columns,
            ..Body::default()
        };
    };
    let mut rows = Vec::new();
    let mut labels = Vec::new();
    let mut findings = Vec::new();
    let e = &l.energy_j;
    // The share is of what the source gave: the hydrogen, or a battery car's pack (the
    // joulemeter's energy and the pack's own loss before it).
    let source = if e.joulemeter > 0.0 {
        e.joulemeter + e.battery_loss
    } else {
        e.hydrogen
    };
    for (from, to, j) in sankey_links(e) {
        labels.push(format!("{from} → {to}"));
        rows.push(vec![Some(j), Some(100.0 * j / source)]);
    }
    let road = [
        ("aero", e.aero),
        ("rolling", e.rolling),
        ("cornering", e.cornering),
        ("mechanical braking", e.mechanical_braking),
    ];
    if let Some((name, _)) = road.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
        findings.push(format!("largest loss at the wheel: {name}"));
    }
    findings.push(format!(
        "cornering is {:.1} % of tyre drag (rolling + cornering; the seed: ≈11 %)",
        100.0 * e.cornering / (e.cornering + e.rolling)
    ));
    Body {
        columns,
        rows,
        findings,
        labels: Some(labels),
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    if let (Some(i), Some(share)) = (
        t.labels.iter().position(|l| l == "hydrogen → fuel-cell loss"),
        t.col("share_of_hydrogen_pct"),
    ) {
        if let Some(v) = t.at(i, Some(share)) {
            out.push(format!(
                "the fuel cell loses {v:.1} % of the hydrogen's energy"
            ));
        }
    }
    out
}

/// A lap's energy as Sankey links (from, to, J): hydrogen through the fuel cell, the
/// converters and the supercapacitor, the motor and the transmission to the wheel, and
/// there into each resistance (the seed's Figure 4.7).
pub fn sankey_links(e: &EnergyLedger) -> Vec<(&'static str, &'static str, f64)> {
    let shaft = e.motor_input - e.motor_loss;
    let wheel = shaft - e.transmission_loss;
    // Where the motor's input comes from: a battery car's pack (its own loss before the
    // joulemeter, then the controller and a DC-DC), else the fuel cell.
    let mut links = if e.joulemeter > 0.0 {
        vec![
            ("battery", "battery loss (not scored)", e.battery_loss),
            ("battery", "joulemeter", e.joulemeter),
            ("joulemeter", "controller and DC-DC loss", e.controller_loss),
            ("joulemeter", "motor input", e.motor_input),
        ]
    } else {
        vec![
            ("hydrogen", "fuel-cell loss", e.fuel_cell_loss),
            (
                "hydrogen",
                "fuel-cell output",
                e.hydrogen - e.fuel_cell_loss,
            ),
            ("fuel-cell output", "DC-DC loss", e.dcdc_loss),
            ("fuel-cell output", "supercapacitor loss", e.supercap_loss),
            ("fuel-cell output", "motor input", e.motor_input),
        ]
    };
    links.extend([
        ("motor input", "motor loss", e.motor_loss),
        ("motor input", "transmission loss", e.transmission_loss),
        ("motor input", "wheel", wheel),
        ("wheel", "aerodynamic drag", e.aero),
        ("wheel", "rolling resistance", e.rolling),
        ("wheel", "cornering drag", e.cornering),
        ("wheel", "compensation drag", e.compensation),
        ("wheel", "mechanical braking", e.mechanical_braking),
        ("wheel", "grade (net)", e.grade),
        ("wheel", "rotor freewheel", e.rotor_freewheel),
    ]);
    links
}
