#![cfg(not(target_arch = "wasm32"))]
//! What the driver did (docs/model.md#what-the-driver-did): a synthetic "driver" log made by
//! the simulator from a perturbed plan — a switch point 30 m late, a section ended 20 m
//! early at 3 A more — read back against the plan finds the perturbations within 5 m and
//! 0.5 A, the time lost at the checkpoints and the lap's energy from the power channel; a
//! log without the motor current is refused in words.

use mileage_studio::designs::builtin_design;
use mileage_studio::log::geo::GeoFrame;
use mileage_studio::log::matching::{match_log, MatchOptions};
use mileage_studio::log::Log;
use mileage_studio::plan::{debrief, debrief_text};
use mileage_studio::strategy::{Section, Strategy};
use mileage_studio::{Design, Simulator, Track};

/// Linear interpolation of `y` over increasing `x` at `at`.
fn interp(x: &[f64], y: &[f64], at: f64) -> f64 {
    let i = x.partition_point(|&v| v < at).clamp(1, x.len() - 1);
    let (x0, x1) = (x[i - 1], x[i]);
    let f = if x1 > x0 {
        ((at - x0) / (x1 - x0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    y[i - 1] + f * (y[i] - y[i - 1])
}

/// Two laps of `s` driven from rest, 5 s at the line between them, logged at 10 Hz:
/// time, distance travelled, speed, motor current and power (with or without current).
fn driver_log(d: &Design, t: &Track, s: &Strategy, with_current: bool) -> String {
    let mut sim = Simulator::new(d, t).unwrap();
    let r = sim.simulate(s, true);
    assert!(r.completed, "the driver's lap finishes");
    let tr = r.trace.unwrap();
    let col = |n: &str| tr.column(n).unwrap();
    let (x, time, v, i, p) = (
        col("position_m"),
        col("time_s"),
        col("speed_kmh"),
        col("motor_current_a"),
        col("motor_power_w"),
    );
    let lap_time = *time.last().unwrap();
    let period = lap_time + 5.0;
    let mut text = if with_current {
        String::from("Time (s),Distance (m),Speed (km/h),Current (A),Power (W)\n")
    } else {
        String::from("Time (s),Distance (m),Speed (km/h)\n")
    };
    for k in 0.. {
        let clock = k as f64 * 0.1;
        let lap = (clock / period).floor();
        if lap >= 2.0 {
            break;
        }
        let tl = clock - lap * period;
        let (pos, speed, cur, pow) = if tl > lap_time {
            (t.length_m, 0.0, 0.0, 0.0)
        } else {
            (
                interp(time, x, tl),
                interp(time, v, tl),
                interp(time, i, tl),
                interp(time, p, tl),
            )
        };
        let dist = lap * t.length_m + pos;
        if with_current {
            text.push_str(&format!(
                "{clock:.1},{dist:.2},{speed:.2},{cur:.3},{pow:.2}\n"
            ));
        } else {
            text.push_str(&format!("{clock:.1},{dist:.2},{speed:.2}\n"));
        }
    }
    text
}

fn matched(t: &Track, text: &str) -> mileage_studio::log::matching::MatchedLog {
    let log = Log::from_text("driver.csv", text).unwrap();
    match_log(&log, t, &GeoFrame::for_track(t), &MatchOptions::default()).unwrap()
}

#[test]
fn a_perturbed_drive_is_read_back_within_5_m_and_half_an_ampere() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    // The plan: 25 A from the line to 250 m, 34 A from 560 to 895 m, 12 A from 1485 to
    // 1830 m, brake at 2190 m. The driver: on 30 m late at 590 m, and 15 A from 1485 m,
    // off 20 m early at 1810 m.
    let mut driven = d.strategy.clone();
    for s in &mut driven.sections {
        if let Section::Motor {
            start_m,
            length_m,
            current_a,
            ..
        } = s
        {
            if *start_m == 560.0 {
                *start_m = 590.0;
                *length_m = 895.0 - 590.0;
            } else if *start_m == 1485.0 {
                *current_a = 15.0;
                *length_m = 1810.0 - 1485.0;
            }
        }
    }
    let m = matched(&t, &driver_log(&d, &t, &driven, true));
    let db = debrief(&d, &t, &m).unwrap();
    assert_eq!(db.laps.len(), 2, "{:?}", m.report.laps);
    let mut sim = Simulator::new(&d, &t).unwrap();
    let planned = sim.simulate(&d.strategy, false);
    let drove = sim.simulate(&driven, false);
    for l in &db.laps {
        let late = |kind: &str, at: f64| {
            l.switches
                .iter()
                .find(|s| s.kind == kind && s.plan_m == at)
                .and_then(|s| s.late_m)
                .unwrap_or_else(|| panic!("{kind} at {at}: {:?}", l.switches))
        };
        for (kind, at, want) in [
            ("motor on", 0.0, 0.0),
            ("coast", 250.0, 0.0),
            ("motor on", 560.0, 30.0),
            ("coast", 895.0, 0.0),
            ("motor on", 1485.0, 0.0),
            ("coast", 1830.0, -20.0),
        ] {
            let got = late(kind, at);
            assert!(
                (got - want).abs() <= 5.0,
                "lap {}: {kind} at {at} m: {got} m, want {want}",
                l.lap
            );
        }
        for (from, want) in [(0.0, 25.0), (560.0, 34.0), (1485.0, 15.0)] {
            let h = l.held.iter().find(|h| h.start_m == from).unwrap();
            let got = h.logged_current_a.unwrap();
            assert!(
                (got - want).abs() <= 0.5,
                "lap {}: from {from} m held {got} A, want {want}",
                l.lap
            );
        }
        // Behind the plan at the last checkpoint by what the driven lap lost there.
        let g = l.gaps.last().unwrap();
        assert!(g.behind_s.unwrap() > 0.0, "{g:?}");
        // The energy from the power channel is the driven lap's motor energy.
        let e = l.logged_energy_j.unwrap();
        let want = drove.energy_j.motor_input;
        assert!(
            (e / want - 1.0).abs() < 0.02,
            "lap {}: {e} J logged, {want} J driven",
            l.lap
        );
        assert!(
            l.words.contains("motor on 29 m late")
                || l.words.contains("motor on 30 m late")
                || l.words.contains("motor on 31 m late"),
            "{}",
            l.words
        );
        assert!(l.words.contains("coast 20 m early"), "{}", l.words);
        assert!(
            l.words.contains("3.0 A more than planned from 1485 m"),
            "{}",
            l.words
        );
    }
    assert!(drove.lap_time_s > planned.lap_time_s - 60.0);
    // For the map: the late switch where the log has it, the early one, the stronger
    // current in its section, and nothing else.
    for l in &db.laps {
        let marks = l.marks();
        assert_eq!(marks.len(), 3, "{marks:?}");
        let on = marks
            .iter()
            .find(|m| m.label.starts_with("motor on"))
            .unwrap();
        assert_eq!(on.plan_m, Some(560.0));
        assert!((on.position_m - 590.0).abs() <= 5.0, "{on:?}");
        assert!(on.label.ends_with("m late"), "{on:?}");
        let off = marks.iter().find(|m| m.label.starts_with("coast")).unwrap();
        assert!(
            (off.position_m - 1810.0).abs() <= 5.0 && off.label.ends_with("m early"),
            "{off:?}"
        );
        let a = marks.iter().find(|m| m.label.ends_with("A more")).unwrap();
        assert!(a.position_m > 1485.0 && a.position_m < 1830.0, "{a:?}");
        assert!(
            l.words
                .contains(&a.label.replace(" more", " more than planned")),
            "{} / {a:?}",
            l.words
        );
    }
    // On the speed trace the page draws (its SVG): each mark's words, the title saying what
    // the purple lines are; against time as well as distance.
    {
        use mileage_studio::studio::Studio;
        let mut st = Studio::new(&serde_json::to_string(&d).unwrap()).unwrap();
        st.set_log_text("driver.csv", &driver_log(&d, &t, &driven, true))
            .unwrap();
        st.simulate();
        let dm = st.debrief_marks().unwrap();
        assert_eq!(dm.marks.len(), 3, "{:?}", dm.marks);
        for x in ["position_m", "time_s"] {
            let svg = st.traces_svg(x, 800, 400).unwrap();
            assert!(svg.contains("purple: what the driver did"), "{x}");
            for m in &dm.marks {
                assert!(svg.contains(&m.label), "{x}: {}", m.label);
            }
        }
        st.clear_log();
        st.simulate();
        let svg = st.traces_svg("position_m", 800, 400).unwrap();
        assert!(!svg.contains("purple: what the driver did"));
    }
    let text = debrief_text(&db);
    assert!(text.contains("what the driver did"), "{text}");
}

#[test]
fn the_plan_driven_exactly_reads_as_driven_as_planned() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let m = matched(&t, &driver_log(&d, &t, &d.strategy, true));
    let db = debrief(&d, &t, &m).unwrap();
    for l in &db.laps {
        assert!(l.words.contains("driven as planned"), "{}", l.words);
        for g in &l.gaps {
            assert!(g.behind_s.unwrap().abs() < 0.5, "{g:?}");
        }
    }
}

/// A log with the voltage and the current but no power: the lap's energy is read from
/// their product, as from the power column, and the log's notes say so.
#[test]
fn a_log_with_voltage_and_current_gives_the_energy_from_their_product() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let with_power = driver_log(&d, &t, &d.strategy, true);
    let mut lines = with_power.lines();
    lines.next();
    let mut text =
        String::from("Time (s),Distance (m),Speed (km/h),Current (A),Battery voltage (mV)\n");
    for l in lines {
        let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        let volts = if c[3].abs() > 1e-3 { c[4] / c[3] } else { 48.0 };
        text.push_str(&format!(
            "{},{},{},{},{:.1}\n",
            c[0],
            c[1],
            c[2],
            c[3],
            1000.0 * volts
        ));
    }
    let log = Log::from_text("driver.csv", &text).unwrap();
    assert!(
        log.notes
            .iter()
            .any(|n| n.contains("power taken as Battery voltage (mV) × Current (A)")),
        "{:?}",
        log.notes
    );
    let k = log.samples.len() / 2;
    let s = log.samples[k];
    let (i, u) = (s.current_a.unwrap(), s.voltage_v.unwrap());
    assert!((s.power_w.unwrap() - u * i).abs() < 1e-9, "mV read as V");
    let a = debrief(&d, &t, &matched(&t, &with_power)).unwrap();
    let b = debrief(&d, &t, &matched(&t, &text)).unwrap();
    assert_eq!(a.laps.len(), b.laps.len());
    for (x, y) in a.laps.iter().zip(&b.laps) {
        let (ex, ey) = (x.logged_energy_j.unwrap(), y.logged_energy_j.unwrap());
        assert!(
            (ey / ex - 1.0).abs() < 1e-3,
            "lap {}: {ey} J from U·I, {ex} J from power",
            x.lap
        );
    }
    // With a power column beside the voltage, the power column is read.
    let both = with_power.replacen("Power (W)\n", "Power (W),Voltage (V)\n", 1);
    let both: String = both
        .lines()
        .enumerate()
        .map(|(n, l)| {
            if n == 0 {
                format!("{l}\n")
            } else {
                format!("{l},1000\n")
            }
        })
        .collect();
    let log = Log::from_text("both.csv", &both).unwrap();
    let s = log.samples[k];
    assert!(s.power_w.unwrap() < 0.5 * 1000.0 * s.current_a.unwrap().abs().max(1.0));
    assert!(!log.notes.iter().any(|n| n.contains("power taken as")));
}

#[test]
fn a_log_without_the_motor_current_is_refused_in_words() {
    let d = builtin_design("seed_urban_concept").unwrap();
    let t = Track::builtin(&d.track).unwrap();
    let m = matched(&t, &driver_log(&d, &t, &d.strategy, false));
    let e = debrief(&d, &t, &m).unwrap_err().to_string();
    assert!(e.contains("no motor current"), "{e}");
}

/// The page's plan sheet ends with what the driver did once a log is loaded, says why when
/// the log cannot say, and adds the ahead-or-behind sheet when asked for.
#[test]
fn the_pages_plan_reads_the_loaded_log_and_adds_ahead_or_behind_when_asked() {
    use mileage_studio::studio::Studio;
    let mut s = Studio::new(mileage_studio::design::DEFAULT_DESIGN_JSON).unwrap();
    let html = s.driver_plan_html(false).unwrap();
    assert!(!html.contains("What the driver did"));
    assert!(!html.contains("section class=\"checkpoints\""));
    let d = s.design().clone();
    let t = Track::builtin(&d.track).unwrap();
    s.set_log_text("driver.csv", &driver_log(&d, &t, &d.strategy, true))
        .unwrap();
    let html = s.driver_plan_html(true).unwrap();
    assert!(html.contains("What the driver did: driver.csv"), "{html}");
    assert!(html.contains("lap 1: driven as planned"), "{html}");
    assert!(html.contains("section class=\"checkpoints\""));
    // Beside the traces and on the map: the lap shown, in words, with nothing to mark.
    let dm = s
        .debrief_marks()
        .expect("a log with the current is read against the plan");
    assert!(
        dm.words
            .starts_with("What the driver did against the plan, lap "),
        "{}",
        dm.words
    );
    assert!(dm.words.contains("driven as planned"), "{}", dm.words);
    assert!(dm.marks.is_empty(), "{:?}", dm.marks);
    s.set_log_text("speed-only.csv", &driver_log(&d, &t, &d.strategy, false))
        .unwrap();
    let html = s.driver_plan_html(false).unwrap();
    assert!(html.contains("cannot be read against the plan"), "{html}");
    assert!(html.contains("no motor current"), "{html}");
    assert!(
        s.debrief_marks().is_none(),
        "the sheet says why; the map marks nothing"
    );
}
