//! The elevation of a track made from a log: the log's altitude along the lap, smoothed,
//! when it is good enough, else flat. "Good enough" is judged on three figures, each
//! reported: the altitude is there on at least 80 % of the lap's samples; it comes back
//! within `max_altitude_drift_m` of where it started after a lap (GPS altitude wanders
//! slowly, and a lap that does not close in height shows it); and it scatters at most
//! `max_altitude_noise_m` (rms) about its own smoothed profile. The drift is taken out
//! linearly along the lap, and the profile is a periodic local-linear Gaussian smooth of
//! scale `elevation_smoothing_m`; its uncertainty is the scatter over the square root of
//! the samples the smoothing averages.

use super::smooth::local_linear;
use super::FromLogOptions;
use serde::Serialize;

/// How far into the lap, from each end, the drift is measured, m.
const END_M: f64 = 20.0;

/// What became of the log's altitude.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElevationReport {
    /// Whether the track's elevation is the log's altitude (else it is flat).
    pub from_altitude: bool,
    /// Share of the lap's samples with an altitude, 0–1.
    pub coverage: f64,
    /// Altitude at the end of the lap less at its start, m (before it was taken out).
    pub drift_m: Option<f64>,
    /// Scatter of the altitude about its smoothed profile, m (rms).
    pub noise_m: Option<f64>,
    /// Uncertainty of the smoothed profile, m (the scatter over √ the samples averaged).
    pub uncertainty_m: Option<f64>,
    /// The elevation of a flat track, m (the altitude's median, or 0).
    pub flat_at_m: f64,
    /// What was done and why, in words.
    pub words: String,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

/// The elevation at the parameters `at` (m along the lap of length `period`) from the
/// altitudes `z` of the samples at `u`, and what was decided.
pub(crate) fn elevation(
    u: &[f64],
    z: &[Option<f64>],
    period: f64,
    at: &[f64],
    opts: &FromLogOptions,
) -> (Vec<f64>, ElevationReport) {
    let have: Vec<(f64, f64)> = u
        .iter()
        .zip(z)
        .filter_map(|(u, z)| z.map(|z| (*u, z)))
        .collect();
    let coverage = if u.is_empty() {
        0.0
    } else {
        have.len() as f64 / u.len() as f64
    };
    let flat_at_m = median(have.iter().map(|p| p.1).collect()).unwrap_or(0.0);
    let mut report = ElevationReport {
        from_altitude: false,
        coverage,
        drift_m: None,
        noise_m: None,
        uncertainty_m: None,
        flat_at_m,
        words: String::new(),
    };
    let flat = |mut r: ElevationReport, why: String| {
        r.words = format!("flat at {:.1} m: {why}", r.flat_at_m);
        (vec![r.flat_at_m; at.len()], r)
    };
    if have.is_empty() {
        return flat(report, "the log has no altitude".into());
    }
    if coverage < 0.8 {
        return flat(
            report,
            format!(
                "only {:.0} % of the lap's samples have an altitude (at least 80 % needed)",
                coverage * 100.0
            ),
        );
    }
    let mean_where = |f: &dyn Fn(f64) -> bool| {
        let v: Vec<f64> = have.iter().filter(|p| f(p.0)).map(|p| p.1).collect();
        (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
    };
    let drift = match (
        mean_where(&|x| x < END_M),
        mean_where(&|x| x > period - END_M),
    ) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    report.drift_m = Some(drift);
    let (uu, zz): (Vec<f64>, Vec<f64>) = have
        .iter()
        .map(|(x, z)| (*x, z - drift * x / period))
        .unzip();
    let sigma = opts.elevation_smoothing_m;
    let fit = local_linear(&uu, &zz, period, sigma, &uu);
    let noise = (zz
        .iter()
        .zip(&fit)
        .map(|(z, f)| (z - f) * (z - f))
        .sum::<f64>()
        / zz.len() as f64)
        .sqrt();
    // Samples a Gaussian of scale σ averages: (Σw)²/Σw² = 2√π σ × samples per metre.
    let averaged = (2.0 * std::f64::consts::PI.sqrt() * sigma * uu.len() as f64 / period).max(1.0);
    let uncertainty = noise / averaged.sqrt();
    report.noise_m = Some(noise);
    report.uncertainty_m = Some(uncertainty);
    if noise > opts.max_altitude_noise_m {
        return flat(
            report,
            format!(
                "the log's altitude scatters {noise:.1} m (rms) about its smoothed profile; at most {} m is used",
                opts.max_altitude_noise_m
            ),
        );
    }
    if drift.abs() > opts.max_altitude_drift_m {
        return flat(
            report,
            format!(
                "the log's altitude ends the lap {drift:+.1} m from where it started; at most ±{} m is used (GPS altitude drifts)",
                opts.max_altitude_drift_m
            ),
        );
    }
    report.from_altitude = true;
    report.words = format!(
        "from the log's altitude: scatter {noise:.2} m (rms) about a {sigma} m smoothing, so about ±{uncertainty:.2} m after it; it ended the lap {drift:+.2} m from its start, taken out linearly"
    );
    (local_linear(&uu, &zz, period, sigma, at), report)
}
