//! Supercapacitor: the store's extremes over the optimum's lap and the size it needs
//! (the seed's §4.3.6).

use super::breakdown::optimum;
use super::{g, num, BarItems, Body, PlotSpec, PointResult, Rows, StudyDef};

/// The study.
pub(super) const STUDY: StudyDef = StudyDef {
    name: "supercap",
    title: "supercapacitor sizing",
    points: optimum,
    table,
    findings,
    search_short: true,
    // One unit per chart: the energies in J (the capacitance and the fuel cell's power
    // are in the findings).
    plot: PlotSpec::Bars {
        title: "Supercapacitor energy over the lap (relative to the start)",
        y_label: "energy, J",
        items: BarItems::FirstRow(&[
            ("highest stored energy", "supercap_max_j"),
            ("lowest stored energy", "supercap_min_j"),
            ("usable capacity needed", "required_capacity_j"),
        ]),
    },
    current: |_, _| None,
    sweep: None,
    choice: false,
    usable: false,
};

fn table(results: &[PointResult]) -> Body {
    Body {
        columns: vec![
            "supercap_max_j",
            "supercap_min_j",
            "required_capacity_j",
            "required_capacitance_f",
            "fuel_cell_power_w",
        ],
        rows: results
            .iter()
            .map(|r| {
                vec![
                    g(r, |l| l.supercap.max_j),
                    g(r, |l| l.supercap.min_j),
                    g(r, |l| l.supercap.required_capacity_j),
                    g(r, |l| l.supercap.required_capacitance_f),
                    g(r, |l| l.fuel_cell_power_w),
                ]
            })
            .collect(),
        ..Body::default()
    }
}

fn findings(t: &Rows) -> Vec<String> {
    let mut out = Vec::new();
    let cap = t.at(0, t.col("required_capacity_j"));
    let farad = t.at(0, t.col("required_capacitance_f"));
    if cap.is_some_and(|j| j.abs() < 1e-6) {
        out.push("the supercapacitor is never charged or drawn on in this lap (the fuel cell supplies the motor directly): it needs no storage".to_string());
    } else if let (Some(j), Some(f)) = (cap, farad) {
        out.push(format!(
            "the lap needs {} J of usable storage: a supercapacitor of at least {} F",
            num(j),
            num(f)
        ));
    }
    if let Some(w) = t.at(0, t.col("fuel_cell_power_w")).filter(|w| *w > 0.0) {
        out.push(format!("the fuel cell runs at {} W while on", num(w)));
    }
    out
}
