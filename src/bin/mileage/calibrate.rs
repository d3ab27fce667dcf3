//! `mileage calibrate`: the rolling-resistance coefficient and C_D·A (optionally the
//! coasting effective mass) fitted to the coast-downs of one or several logged laps of one
//! car, each with its 95 % interval, their correlation, the road load with its band over
//! the coasted speeds, whether the split between them is determined, the residual and the
//! samples used; `--fix` holds one at the design's value; `--out` writes the design with
//! the fitted values and their provenance ("calibrated from LOG on TODAY").

use crate::args::{Common, LogArgs};
use crate::io::{file_name, load_design_source, load_log, print_json, write};
use mileage_studio::calibrate::calibration_text;
use mileage_studio::calibrate::{calibrate_logs, calibrated_design, CalibrationOptions, Fixed};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// A logged lap (CSV, GPX, RaceChrono or TrackAddict) on the track; repeat it to fit
    /// one car on several logs at once.
    #[arg(long, required = true)]
    log: Vec<PathBuf>,
    /// What the log files do not say (the same for every log).
    #[command(flatten)]
    read: LogArgs,
    /// Hold one coefficient at the design's value and fit the other: `crr` (the rolling
    /// resistance, a tyre maker's figure) or `cda` (the drag area, from a wind tunnel or
    /// CFD).
    #[arg(long, value_name = "crr|cda", value_parser = parse_fix)]
    fix: Option<Fixed>,
    /// A coasting range `FROM-TO` in metres along the lap (repeat for several; `FROM` after
    /// `TO` wraps over the lap line). Without it the coasts are found from the log's motor
    /// current (else power, else consumption) being zero.
    #[arg(long = "coast", value_name = "FROM-TO", value_parser = parse_range)]
    coast: Vec<[f64; 2]>,
    /// Fit the coasting effective mass too (needs real grades on the track).
    #[arg(long)]
    fit_mass: bool,
    /// Print JSON: `rolling_resistance`, `cda_m2`, `ci95` {`rolling_resistance`, `cda_m2`:
    /// [low, high]}, `correlation` (null when one is held), `road_load_n` ([{`speed_kmh`,
    /// `force_n`, `ci95_n`}] across the coasted speeds), `fixed` (`crr`, `cda` or null),
    /// `split` {`determined`, `words`}, `residual_rms_kmh`, `samples`, and the segments and
    /// diagnostics.
    #[arg(long)]
    json: bool,
    /// Write the design with the fitted values (and their provenance) to this file.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// `crr` or `cda`.
fn parse_fix(s: &str) -> Result<Fixed, String> {
    match Fixed::parse(s) {
        Ok(Some(f)) => Ok(f),
        Ok(None) => Err("give crr or cda (or leave --fix out to fit both)".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// `FROM-TO` in metres.
fn parse_range(s: &str) -> Result<[f64; 2], String> {
    let bad = || format!("`{s}`: expected FROM-TO in metres along the lap, e.g. 250-560");
    let (a, b) = s.trim().split_once('-').ok_or_else(bad)?;
    let a: f64 = a.trim().parse().map_err(|_| bad())?;
    let b: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(bad());
    }
    Ok([a, b])
}

/// Fit and print.
pub fn run(a: Args) -> Result<(), String> {
    let (d, tr, source) = load_design_source(&a.common)?;
    let read = a.read.read_options()?;
    let matched = a
        .log
        .iter()
        .map(|p| load_log(p, &tr, &source, &read).map(|(_, m)| m))
        .collect::<Result<Vec<_>, _>>()?;
    let opts = CalibrationOptions {
        ranges_m: a.coast.clone(),
        fit_coast_mass: a.fit_mass,
        fix: a.fix,
        ..CalibrationOptions::default()
    };
    let refs: Vec<&_> = matched.iter().collect();
    let cal = calibrate_logs(&d, &tr, &refs, &opts).map_err(|e| format!("calibration: {e}"))?;
    if let Some(p) = &a.out {
        let names: Vec<String> = a.log.iter().map(|p| file_name(p)).collect();
        let fitted = calibrated_design(&d, &cal, &names.join(", "), &today())
            .map_err(|e| format!("calibration: {e}"))?;
        write(p, &fitted.to_json())?;
    }
    if a.json {
        return print_json(&cal);
    }
    println!("log      {} on {}", cal.log, cal.track);
    println!("{}", calibration_text(&cal));
    println!("segments");
    for s in &cal.segments {
        let from = if cal.logs.len() > 1 {
            format!("{} ", s.log)
        } else {
            String::new()
        };
        println!(
            "  {from}lap {} {:>7.1}–{:<7.1} m ({:>5.0} m, {:>3} samples): {:>5.1} → {:>5.1} km/h, rms {:.2} km/h",
            s.lap, s.start_m, s.end_m, s.length_m, s.samples, s.logged_start_kmh, s.logged_end_kmh, s.rms_kmh
        );
    }
    if let Some(p) = &a.out {
        println!(
            "wrote    {} (the design with the fitted values)",
            p.display()
        );
    }
    Ok(())
}

/// Today's date (UTC) as YYYY-MM-DD, from the system clock.
pub fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, m, d) = civil_from_days((secs / 86_400) as i64);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The proleptic Gregorian date of a day count since 1970-01-01 (Howard Hinnant's
/// algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = if z >= 0 { z } else { z - 146_096 } / 146_097;
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_017), (2000, 3, 1));
        assert_eq!(civil_from_days(20_232), (2025, 5, 24));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        assert_eq!(parse_range("250-560").unwrap(), [250.0, 560.0]);
        assert!(parse_range("250").is_err());
        assert_eq!(parse_fix("CdA").unwrap(), Fixed::Cda);
        assert!(parse_fix("mass").is_err());
    }
}
