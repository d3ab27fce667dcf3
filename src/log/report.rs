//! A log's match report in words, as the page and `mileage log info` show it.

use super::MatchReport;

/// The match report in words, as the page and the command line show it.
pub fn match_report_text(r: &MatchReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "log {} ({}) on {} ({:.1} m): {} samples, {} matched, placed by {}, time {}",
        r.log,
        r.format.name(),
        r.track,
        r.lap_length_m,
        r.samples,
        r.matched,
        match r.placed_by.as_str() {
            "lat_lon" => "latitude and longitude".to_string(),
            other => other.replace('_', " "),
        },
        r.time
    );
    let _ = writeln!(
        s,
        "{} lap(s), {} complete; offset from the line: median {}, p95 {}, max {}",
        r.laps.len(),
        r.complete_laps,
        metres(r.median_offset_m),
        metres(r.p95_offset_m),
        metres(r.max_offset_m)
    );
    for p in &r.placement {
        let _ = writeln!(s, "  {p}");
    }
    // Laps counted from 1, as people count them (lap 1 is the one the log starts in).
    for l in &r.laps {
        let _ = writeln!(
            s,
            "  lap {}: {} samples, {:.0}–{:.0} m, covers {:.0} m{}, {:.1} s",
            l.lap + 1,
            l.samples,
            l.start_m,
            l.end_m,
            l.covered_m,
            if l.complete { " (complete)" } else { "" },
            l.duration_s
        );
    }
    for (why, n) in &r.unmatched_by_reason {
        let _ = writeln!(s, "  unmatched ({why}): {n}");
    }
    if let Some(f) = &r.frame {
        let _ = writeln!(
            s,
            "frame {}: rotation {:.2}°, scale {:.6}{}",
            f.kind,
            f.rotation_deg,
            f.scale,
            f.fit_rms_m
                .map_or(String::new(), |m| format!(", fit rms {m:.3} m"))
        );
    }
    s.trim_end().to_string()
}

fn metres(v: Option<f64>) -> String {
    v.map_or("–".into(), |m| format!("{m:.1} m"))
}
