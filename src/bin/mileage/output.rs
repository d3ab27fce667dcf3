//! The readable output of a lap (`simulate`, and `optimize` for its best): the core's
//! `LapResult` as text, every figure as the core computed it.

use mileage_studio::design::Design;
use mileage_studio::sim::LapResult;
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
    println!(
        "traction  peak {:.1} N at {:.0} m; available there {:.0} N dry / {:.0} N wet",
        r.traction.peak_tractive_n,
        r.traction.peak_at_m,
        r.traction.available_dry_n,
        r.traction.available_wet_n
    );
    let e = &r.energy_j;
    println!("energy ledger (J per lap)");
    let items = [
        ("hydrogen", e.hydrogen),
        ("fuel-cell loss", e.fuel_cell_loss),
        ("DC-DC loss", e.dcdc_loss),
        ("supercap loss", e.supercap_loss),
        ("supercap stored", e.supercap_stored),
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
    for (k, v) in items {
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
