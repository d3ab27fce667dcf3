//! The readable output of a lap (`simulate`, and `optimize` for its best): the core's
//! `LapResult` as text, every figure as the core computed it.

use mileage_studio::design::Design;
use mileage_studio::sim::{AttemptResult, LapResult};
use mileage_studio::track::Track;

/// The readable lap summary `simulate` and `optimize` print: lap, feasibility and each
/// violation, hydrogen and scores, fuel cell, supercapacitor, traction, the energy ledger
/// and the section table.
pub fn print_summary(d: &Design, track: &Track, r: &LapResult) {
    println!("design   {}", d.name);
    println!("track    {} ({:.1} m)", track.name, r.lap_length_m);
    let lap = if r.completed {
        d.event.lap_time_text(r.lap_time_s)
    } else {
        format!(
            "none: stopped at {:.0} m of {:.0} m after {:.1} s (limit {:.1} s)",
            r.distance_m, r.lap_length_m, r.lap_time_s, r.lap_time_limit_s
        )
    };
    println!(
        "lap      {lap}; mean {:.1} km/h, max {:.1} km/h",
        r.mean_speed_kmh, r.max_speed_kmh
    );
    println!("feasible {}", if r.feasible { "yes" } else { "NO" });
    for v in &r.violations {
        println!("  ✗ {v}");
    }
    for h in &r.current_held {
        println!("held     {h}");
    }
    if r.lap_start_kmh > 0.0 || r.lap_end_kmh > 0.0 {
        println!(
            "line     crossed at {:.1} km/h, left at {:.1} km/h (flying lap)",
            r.lap_start_kmh, r.lap_end_kmh
        );
    }
    match &r.battery {
        Some(b) => {
            println!(
                "battery  {:.2} Wh at the joulemeter → {:.1} km/kWh; pack loss {:.2} Wh",
                r.scored_energy_j / 3600.0,
                r.score,
                r.energy_j.battery_loss / 3600.0
            );
            println!(
                "pack     charge {:.1} % → {:.1} %, lowest cell {:.3} V, largest cell current {:.2} A",
                b.soc_start * 100.0,
                b.soc_end * 100.0,
                b.lowest_cell_voltage_v,
                b.peak_cell_current_a
            );
        }
        None => {
            println!(
                "hydrogen {:.3} g/lap = {:.5} m³ → {:.1} km/m³ ({:.1} km/kWh, {:.0} km/L gasoline eq.)",
                r.hydrogen_kg * 1e3,
                r.hydrogen_m3,
                r.km_per_m3,
                r.km_per_kwh,
                r.gasoline_km_per_l
            );
            println!(
                "fuel cell {} power cycle(s), {:.1} W constant / {:.1} W peak",
                r.power_cycles, r.fuel_cell_power_w, r.fuel_cell_peak_w
            );
            // (Never a negative zero: a store that stays empty reads 0.0 J, not -0.0 J.)
            let signed = |v: f64| format!("{:+.1}", if v.abs() < 0.05 { 0.0 } else { v });
            println!(
                "supercap  {} J … {} J → capacity {:.0} J, {:.2} F",
                signed(r.supercap.min_j),
                signed(r.supercap.max_j),
                r.supercap.required_capacity_j.max(0.0),
                r.supercap.required_capacitance_f.max(0.0)
            );
        }
    }
    println!(
        "traction  peak {:.1} N at {:.0} m; available there {:.0} N dry / {:.0} N wet",
        r.traction.peak_tractive_n,
        r.traction.peak_at_m,
        r.traction.available_dry_n,
        r.traction.available_wet_n
    );
    let e = &r.energy_j;
    println!("energy ledger (J per lap)");
    let source: Vec<(&str, f64)> = if r.battery.is_some() {
        vec![
            ("joulemeter", e.joulemeter),
            ("pack loss (not scored)", e.battery_loss),
            ("DC-DC loss", e.dcdc_loss),
            ("controller loss", e.controller_loss),
        ]
    } else {
        vec![
            ("hydrogen", e.hydrogen),
            ("fuel-cell loss", e.fuel_cell_loss),
            ("DC-DC loss", e.dcdc_loss),
            ("supercap loss", e.supercap_loss),
            ("supercap stored", e.supercap_stored),
        ]
    };
    let items = [
        ("motor input", e.motor_input),
        ("motor loss", e.motor_loss),
        ("transmission loss", e.transmission_loss),
        ("aero", e.aero),
        ("rolling", e.rolling),
        ("cornering", e.cornering),
        ("1-wheel compensation", e.compensation),
        ("grade (net)", e.grade),
        ("mechanical braking", e.mechanical_braking),
        ("rotor freewheel", e.rotor_freewheel),
        ("kinetic change", e.kinetic_change),
        ("residual", e.residual),
    ];
    for (k, v) in source.into_iter().chain(items) {
        println!("  {k:<22}{v:>11.1}");
    }
    println!(
        "  residual = {:.4} % of motor input",
        e.residual_pct_of_motor_input
    );
    println!("sections");
    for s in &r.sections {
        let current = if s.current_end_a == s.current_a {
            format!("{:>5.1} A      ", s.current_a)
        } else {
            format!("{:>5.1}→{:<5.1} A", s.current_a, s.current_end_a)
        };
        println!(
            "  {} {:<5} {:>7.0}–{:<7.0} m {current}  {:>5.1} → {:>5.1} km/h  at {:>6.1} s",
            s.index,
            s.kind,
            s.start_m,
            s.end_m,
            s.speed_start_kmh.unwrap_or(f64::NAN),
            s.speed_end_kmh.unwrap_or(f64::NAN),
            s.time_start_s.unwrap_or(f64::NAN)
        );
    }
}

/// The readable attempt `simulate --attempt` prints: a line per lap and the totals.
pub fn print_attempt(a: &AttemptResult) {
    println!("attempt  {} laps", a.laps.len());
    for l in &a.laps {
        let soc = l
            .soc_end
            .map(|s| format!(", charge {:.1} %", s * 100.0))
            .unwrap_or_default();
        println!(
            "  lap {:>2}  {:>6.1} s  {:>8.1} J  {:>5.1} → {:>5.1} km/h{soc}",
            l.lap, l.time_s, l.energy_j, l.start_kmh, l.end_kmh
        );
        for v in &l.violations {
            println!("           ✗ {v}");
        }
    }
    println!(
        "  total {:.1} s of {:.1} s, {:.0} J → {:.1} {}; valid {}",
        a.total_time_s,
        a.time_limit_s,
        a.energy_j,
        a.score,
        a.score_unit,
        if a.feasible { "yes" } else { "NO" }
    );
    for r in &a.reasons {
        println!("  ✗ {r}");
    }
}

/// A strategy's sections, one line each (a ramp as "I→J A", a constant current as "I A").
pub fn print_sections(s: &mileage_studio::Strategy) {
    use mileage_studio::strategy::Section;
    for (k, sec) in s.sections.iter().enumerate() {
        match *sec {
            Section::Motor {
                start_m,
                length_m,
                current_a,
                current_end_a,
            } => println!(
                "  {} motor  {:>5.0}–{:<5.0} m  {}",
                k + 1,
                start_m,
                start_m + length_m,
                match current_end_a {
                    Some(j) => format!("{current_a:.1}→{j:.1} A"),
                    None => format!("{current_a:.2} A"),
                }
            ),
            Section::Brake { start_m } => {
                println!("  {} brake  from {start_m:.0} m to the stop", k + 1)
            }
        }
    }
}
