//! The least-squares fit: the [`Problem`] handed to `rmpfit` (model − logged speeds over
//! the segments, parameters scaled to order one), Student's t quantile
//! ([`student_t_975`]), and [`calibrate`], which finds the segments, fits, and judges the
//! result from the Jacobian at the optimum.

use super::road_load;
use super::segments::{segments, SegData, MIN_SEGMENT_SAMPLES};
use super::{
    Calibration, CalibrationError, CalibrationOptions, Ci95, CoastModel, CoastParams, CoastSegment,
    Fixed,
};
use crate::design::Design;
use crate::log::matching::MatchedLog;
use crate::track::Track;
use nalgebra::DMatrix;
use rmpfit::{MPConfig, MPFitter, MPPar, MPResult, MPSide, MPStatus, MPSuccess};

/// The least-squares problem for rmpfit: parameters scaled to order one.
struct Problem<'a> {
    model: &'a CoastModel,
    segs: &'a [SegData],
    scale: [f64; 3],
    fit_mass: bool,
    fit_v0: bool,
    pars: Vec<MPPar>,
    config: MPConfig,
    n: usize,
    buf: Vec<f64>,
}

impl Problem<'_> {
    fn params(&self, x: &[f64]) -> CoastParams {
        CoastParams {
            rolling_resistance: x[0] * self.scale[0],
            cda_m2: x[1] * self.scale[1],
            coast_mass_kg: if self.fit_mass {
                x[2] * self.scale[2]
            } else {
                self.scale[2]
            },
        }
    }

    fn first_v0(&self) -> usize {
        if self.fit_mass {
            3
        } else {
            2
        }
    }

    /// Residuals (model − logged, m/s) into `out`.
    fn residuals(&mut self, x: &[f64], out: &mut [f64]) {
        let p = self.params(x);
        let mut k = 0;
        let j0 = self.first_v0();
        for (j, seg) in self.segs.iter().enumerate() {
            let (at, logged, v0) = if self.fit_v0 {
                (&seg.s[..], &seg.v[..], x[j0 + j])
            } else {
                (&seg.s[1..], &seg.v[1..], seg.v[0])
            };
            self.buf.resize(at.len(), 0.0);
            self.model.speeds_into(&p, seg.s[0], v0, at, &mut self.buf);
            for (m, l) in self.buf.iter().zip(logged) {
                out[k] = m - l;
                k += 1;
            }
        }
    }
}

impl MPFitter for Problem<'_> {
    fn eval(&mut self, params: &[f64], deviates: &mut [f64]) -> MPResult<()> {
        self.residuals(params, deviates);
        Ok(())
    }

    fn number_of_points(&self) -> usize {
        self.n
    }

    fn config(&self) -> &MPConfig {
        &self.config
    }

    fn parameters(&self) -> &[MPPar] {
        &self.pars
    }
}

/// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom (the
/// Cornish–Fisher expansion about the normal 1.959964; better than 1e-3 from 5 dof up).
pub fn student_t_975(dof: usize) -> f64 {
    let z: f64 = 1.959_963_984_540_054;
    let n = dof.max(1) as f64;
    let (z3, z5, z7, z9) = (z.powi(3), z.powi(5), z.powi(7), z.powi(9));
    z + (z3 + z) / (4.0 * n)
        + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * n * n)
        + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * n.powi(3))
        + (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / (92_160.0 * n.powi(4))
}

/// Fit C_rr and C_D·A (and optionally the coasting mass) to the coast-downs of a matched
/// log, starting from the design's values (see the module doc).
pub fn calibrate(
    design: &Design,
    track: &Track,
    matched: &MatchedLog,
    opts: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    calibrate_logs(design, track, &[matched], opts)
}

/// [`calibrate`] on several logs of one car on one track at once: the coast segments of
/// every log in one fit (each segment its own start speed).
pub fn calibrate_logs(
    design: &Design,
    track: &Track,
    logs: &[&MatchedLog],
    opts: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    if logs.is_empty() {
        return Err(CalibrationError::NoLogs);
    }
    opts.validate(track.length_m)?;
    let model = CoastModel::new(design, track)?;
    let segs = coast_segments(design, track, logs, opts)?;
    let (samples, n) = residual_count(&segs, opts)?;
    let d = model.design_params();
    let (scale, mut x, pars) = start_and_bounds(&d, &segs, opts);
    let free: Vec<usize> = (0..x.len()).filter(|&i| !pars[i].fixed).collect();
    let mut config = MPConfig::new();
    config.max_iter = 200;
    let mut prob = Problem {
        model: &model,
        segs: &segs,
        scale,
        fit_mass: opts.fit_coast_mass,
        fit_v0: opts.fit_start_speeds,
        pars,
        config,
        n,
        buf: Vec::new(),
    };
    let status = least_squares(&mut prob, &mut x)?;
    let fitted = prob.params(&x);
    let (r0, rss, jtj) = normal_matrix(&mut prob, &x, &free);
    let (cov_free, dof) = covariance(jtj, rss, n, free.len())?;
    let mut cov = DMatrix::<f64>::zeros(x.len(), x.len());
    for (i, &fi) in free.iter().enumerate() {
        for (j, &fj) in free.iter().enumerate() {
            cov[(fi, fj)] = cov_free[(i, j)];
        }
    }
    let (vmin, vmax) = speed_range(&segs);
    let correlation = opts
        .fix
        .is_none()
        .then(|| cov[(0, 1)] / (cov[(0, 0)] * cov[(1, 1)]).sqrt());
    separable(correlation, [vmin, vmax], opts)?;
    not_at_bound(&fitted, opts.fix, correlation)?;
    let (t, standard_error, ci95) = intervals(&cov, &scale, &fitted, dof, opts.fit_coast_mass);
    let inputs = road_load::Inputs {
        weight_n: model.weight_n(),
        half_rho: model.half_rho(),
        crr: fitted.rolling_resistance,
        cda_m2: fitted.cda_m2,
        cov: [
            [
                cov[(0, 0)] * scale[0] * scale[0],
                cov[(0, 1)] * scale[0] * scale[1],
            ],
            [
                cov[(1, 0)] * scale[0] * scale[1],
                cov[(1, 1)] * scale[1] * scale[1],
            ],
        ],
        t,
        speeds_mps: [vmin, vmax],
        fixed: opts.fix,
        correlation,
    };
    let seg_reports = segment_reports(
        &segs,
        &r0,
        &x,
        prob.first_v0(),
        opts.fit_start_speeds,
        track.length_m,
        logs,
    );
    let names: Vec<String> = logs.iter().map(|m| m.report.log.clone()).collect();
    Ok(Calibration {
        rolling_resistance: fitted.rolling_resistance,
        cda_m2: fitted.cda_m2,
        ci95,
        residual_rms_kmh: (rss / n as f64).sqrt() * 3.6,
        samples,
        segments: seg_reports,
        drag_coefficient: fitted.cda_m2 / model.frontal_area_m2,
        frontal_area_m2: model.frontal_area_m2,
        coast_mass_kg: fitted.coast_mass_kg,
        coast_mass_fitted: opts.fit_coast_mass,
        start_speeds_fitted: opts.fit_start_speeds,
        standard_error,
        correlation,
        fixed: opts.fix,
        road_load_n: road_load::road_load(&inputs),
        split: road_load::split(&inputs),
        speed_range_kmh: [vmin * 3.6, vmax * 3.6],
        degrees_of_freedom: dof,
        interval: format!(
            "Student t 95 % (t = {t:.4}, {dof} degrees of freedom) on cov = σ²(JᵀJ)⁻¹, σ² = RSS/(n − p), J at the optimum"
        ),
        iterations: status.n_iter,
        design_values: [d.rolling_resistance, d.cda_m2],
        log: names.join(", "),
        logs: names,
        track: track.name.clone(),
    })
}

/// The slowest and fastest coasting speed fitted, m/s.
fn speed_range(segs: &[SegData]) -> (f64, f64) {
    segs.iter()
        .flat_map(|s| s.v.iter())
        .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)))
}

/// The coast segments of the matched logs (each segment knowing its log), the design's
/// stops and the lap line excluded before; none usable is an error.
fn coast_segments(
    design: &Design,
    track: &Track,
    logs: &[&MatchedLog],
    opts: &CalibrationOptions,
) -> Result<Vec<SegData>, CalibrationError> {
    let mut stops: Vec<f64> = design
        .event
        .stops_m
        .iter()
        .copied()
        .filter(|s| *s > 0.0 && *s < track.length_m)
        .collect();
    stops.push(track.length_m);
    let mut all = Vec::new();
    let mut candidates = 0;
    for (k, m) in logs.iter().enumerate() {
        let (segs, c) = segments(m, &stops, track.length_m, opts)?;
        candidates += c;
        all.extend(segs.into_iter().map(|s| SegData { log: k, ..s }));
    }
    if all.is_empty() {
        return Err(CalibrationError::NoSegments {
            candidates,
            min_segment_m: opts.min_segment_m,
            min_samples_per_segment: MIN_SEGMENT_SAMPLES,
            min_speed_kmh: opts.min_speed_kmh,
        });
    }
    Ok(all)
}

/// The coasting samples and the residuals they give (each segment's first sample gives
/// none when its start speed is not fitted); too few for the parameters is an error.
fn residual_count(
    segs: &[SegData],
    opts: &CalibrationOptions,
) -> Result<(usize, usize), CalibrationError> {
    let samples: usize = segs.iter().map(|s| s.s.len()).sum();
    let n = if opts.fit_start_speeds {
        samples
    } else {
        samples - segs.len()
    };
    let p_count = 2 - usize::from(opts.fix.is_some())
        + usize::from(opts.fit_coast_mass)
        + if opts.fit_start_speeds { segs.len() } else { 0 };
    let needed = opts.min_samples.max(p_count + 5);
    if n < needed {
        return Err(CalibrationError::TooFewSamples {
            samples,
            segments: segs.len(),
            needed,
        });
    }
    Ok((samples, n))
}

/// The parameters' scales (the design's values, or typical ones when those are about
/// zero), the scaled start (one, and each segment's first logged speed) and the bounds.
fn start_and_bounds(
    d: &CoastParams,
    segs: &[SegData],
    opts: &CalibrationOptions,
) -> ([f64; 3], Vec<f64>, Vec<MPPar>) {
    let scale = [
        if d.rolling_resistance > 1e-5 {
            d.rolling_resistance
        } else {
            0.002
        },
        if d.cda_m2 > 1e-3 { d.cda_m2 } else { 0.15 },
        d.coast_mass_kg,
    ];
    let mut x: Vec<f64> = vec![1.0, 1.0];
    let mut pars: Vec<MPPar> = Vec::new();
    let bounded = |lo: f64, hi: f64| MPPar {
        limited_low: true,
        limited_up: true,
        limit_low: lo,
        limit_up: hi,
        side: MPSide::Both,
        ..MPPar::new()
    };
    // C_rr in [0, 0.1], C_D·A in [0, 5] m² (scaled), m_coast within ±50 %; a held one
    // exactly at the design's value.
    pars.push(bounded(0.0, 0.1 / scale[0]));
    pars.push(bounded(0.0, 5.0 / scale[1]));
    let held = match opts.fix {
        Some(Fixed::Crr) => Some((0, d.rolling_resistance)),
        Some(Fixed::Cda) => Some((1, d.cda_m2)),
        None => None,
    };
    if let Some((i, v)) = held {
        x[i] = v / scale[i];
        pars[i].fixed = true;
        pars[i].limited_low = false;
        pars[i].limited_up = false;
    }
    if opts.fit_coast_mass {
        x.push(1.0);
        pars.push(bounded(0.5, 1.5));
    }
    if opts.fit_start_speeds {
        for s in segs {
            x.push(s.v[0]);
            pars.push(bounded(0.0, 100.0));
        }
    }
    (scale, x, pars)
}

/// Levenberg–Marquardt from `x` (left at the optimum); an optimiser that fails or stops
/// at its iteration limit is an error.
fn least_squares(prob: &mut Problem<'_>, x: &mut [f64]) -> Result<MPStatus, CalibrationError> {
    let status = prob.mpfit(x).map_err(|e| CalibrationError::NotConverged {
        iterations: 0,
        why: e.to_string(),
    })?;
    if matches!(status.success, MPSuccess::MaxIter | MPSuccess::NotDone) {
        return Err(CalibrationError::NotConverged {
            iterations: status.n_iter,
            why: "the iteration limit was reached".into(),
        });
    }
    Ok(status)
}

/// The residuals at the optimum `x`, their sum of squares, and JᵀJ over the free
/// parameters (`free`, indices into `x`).
fn normal_matrix(
    prob: &mut Problem<'_>,
    x: &[f64],
    free: &[usize],
) -> (Vec<f64>, f64, DMatrix<f64>) {
    let n = prob.n;
    // Jacobian at the optimum by central differences of the model (not of the data).
    let mut r0 = vec![0.0; n];
    prob.residuals(x, &mut r0);
    let rss: f64 = r0.iter().map(|r| r * r).sum();
    let mut jac = DMatrix::<f64>::zeros(n, free.len());
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    for (c, &i) in free.iter().enumerate() {
        let xc = x[i];
        let h = 1e-4 * xc.abs().max(1.0);
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[i] += h;
        xm[i] -= h;
        prob.residuals(&xp, &mut rp);
        prob.residuals(&xm, &mut rm);
        for (r, (a, b)) in rp.iter().zip(&rm).enumerate() {
            jac[(r, c)] = (a - b) / (2.0 * h);
        }
    }
    let jtj = jac.transpose() * &jac;
    (r0, rss, jtj)
}

/// `cov = σ² (JᵀJ)⁻¹` with `σ² = RSS/(n − p)` (of the scaled parameters), and the degrees
/// of freedom `n − p`; a JᵀJ that is singular or nearly so is an error.
fn covariance(
    jtj: DMatrix<f64>,
    rss: f64,
    n: usize,
    p: usize,
) -> Result<(DMatrix<f64>, usize), CalibrationError> {
    // Condition of the correlation form (diagonal scaled to one).
    let dinv: Vec<f64> = (0..p)
        .map(|i| 1.0 / jtj[(i, i)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let corr_form = DMatrix::from_fn(p, p, |i, j| jtj[(i, j)] * dinv[i] * dinv[j]);
    let eig = corr_form.symmetric_eigenvalues();
    let (emin, emax) = eig
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    let condition = if emin > 0.0 {
        emax / emin
    } else {
        f64::INFINITY
    };
    let Some(inv) = jtj.cholesky().map(|c| c.inverse()) else {
        return Err(CalibrationError::Singular {
            condition,
            what: "rolling resistance and C_D·A together (JᵀJ is not positive definite)".into(),
        });
    };
    if condition > 1e12 {
        return Err(CalibrationError::Singular {
            condition,
            what: "some combination of the parameters".into(),
        });
    }
    let dof = n - p;
    let sigma2 = rss / dof as f64;
    let cov = inv * sigma2;
    Ok((cov, dof))
}

/// Estimates correlated beyond [`CalibrationOptions::max_correlation`] are an error when
/// it is below 1 (by default a strong correlation is answered: see the module doc).
fn separable(
    correlation: Option<f64>,
    speeds_mps: [f64; 2],
    opts: &CalibrationOptions,
) -> Result<(), CalibrationError> {
    let Some(correlation) = correlation else {
        return Ok(());
    };
    let refuse = correlation.is_nan()
        || (opts.max_correlation < 1.0 && correlation.abs() > opts.max_correlation);
    if refuse {
        return Err(CalibrationError::CannotSeparate {
            correlation,
            max_correlation: opts.max_correlation,
            speed_min_kmh: speeds_mps[0] * 3.6,
            speed_max_kmh: speeds_mps[1] * 3.6,
        });
    }
    Ok(())
}

/// A fitted (not held) C_rr or C_D·A at zero is an error; with strongly correlated
/// estimates it says that holding one would answer.
fn not_at_bound(
    fitted: &CoastParams,
    fix: Option<Fixed>,
    correlation: Option<f64>,
) -> Result<(), CalibrationError> {
    let hint = match correlation {
        Some(r) if r.abs() > 0.95 => format!(
            "; the two estimates are correlated at {r:.3} on these coasts, so noise alone can push one to zero: hold one at a known value (--fix cda or --fix crr on the command line, Hold in the page) and fit the other"
        ),
        _ => String::new(),
    };
    for (name, v, lo, held) in [
        (
            "rolling_resistance",
            fitted.rolling_resistance,
            1e-7,
            fix == Some(Fixed::Crr),
        ),
        ("cda_m2", fitted.cda_m2, 1e-5, fix == Some(Fixed::Cda)),
    ] {
        if v <= lo && !held {
            return Err(CalibrationError::AtBound {
                parameter: name.into(),
                value: v,
                others: format!(
                    "rolling_resistance = {:.5}, cda_m2 = {:.4}",
                    fitted.rolling_resistance, fitted.cda_m2
                ),
                hint,
            });
        }
    }
    Ok(())
}

/// Student's t quantile, the standard errors `[C_rr, C_D·A m²]` and the 95 % intervals.
fn intervals(
    cov: &DMatrix<f64>,
    scale: &[f64; 3],
    fitted: &CoastParams,
    dof: usize,
    fit_coast_mass: bool,
) -> (f64, [f64; 2], Ci95) {
    let t = student_t_975(dof);
    let se = |i: usize, s: f64| cov[(i, i)].sqrt() * s;
    let se_crr = se(0, scale[0]);
    let se_cda = se(1, scale[1]);
    let mass_ci = fit_coast_mass.then(|| {
        let s = se(2, scale[2]);
        [fitted.coast_mass_kg - t * s, fitted.coast_mass_kg + t * s]
    });
    let ci95 = Ci95 {
        rolling_resistance: [
            fitted.rolling_resistance - t * se_crr,
            fitted.rolling_resistance + t * se_crr,
        ],
        cda_m2: [fitted.cda_m2 - t * se_cda, fitted.cda_m2 + t * se_cda],
        coast_mass_kg: mass_ci,
    };
    (t, [se_crr, se_cda], ci95)
}

/// Per-segment report: each segment's residuals `r0` (in segment order), start speeds from
/// `x[j0 + j]` when fitted, positions wrapped onto the lap.
fn segment_reports(
    segs: &[SegData],
    r0: &[f64],
    x: &[f64],
    j0: usize,
    fit_start_speeds: bool,
    lap_length_m: f64,
    logs: &[&MatchedLog],
) -> Vec<CoastSegment> {
    let mut k = 0;
    segs.iter()
        .enumerate()
        .map(|(j, s)| {
            let m = if fit_start_speeds {
                s.s.len()
            } else {
                s.s.len() - 1
            };
            let res = &r0[k..k + m];
            let ss: f64 = res.iter().map(|r| r * r).sum();
            k += m;
            // Model speed = logged + residual; without fitted start speeds the first sample
            // is the model's start and has no residual.
            let skip = s.s.len() - m;
            let points: Vec<[f64; 3]> =
                s.s.iter()
                    .zip(&s.v)
                    .enumerate()
                    .map(|(i, (&x, &v))| {
                        let model = if i < skip { v } else { v + res[i - skip] };
                        [x.rem_euclid(lap_length_m), v * 3.6, model * 3.6]
                    })
                    .collect();
            let v0 = if fit_start_speeds { x[j0 + j] } else { s.v[0] };
            CoastSegment {
                log: logs
                    .get(s.log)
                    .map_or(String::new(), |m| m.report.log.clone()),
                lap: s.lap,
                start_m: s.start_pos_m,
                end_m: s.end_pos_m,
                length_m: s.s[s.s.len() - 1] - s.s[0],
                samples: s.s.len(),
                logged_start_kmh: s.v[0] * 3.6,
                model_start_kmh: v0 * 3.6,
                logged_end_kmh: s.v[s.v.len() - 1] * 3.6,
                rms_kmh: (ss / m.max(1) as f64).sqrt() * 3.6,
                points,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantile_matches_tables() {
        // Tabulated t_{0.975}: 10 dof 2.2281, 30 dof 2.0423, 120 dof 1.9799.
        assert!((student_t_975(10) - 2.2281).abs() < 2e-3);
        assert!((student_t_975(30) - 2.0423).abs() < 1e-4);
        assert!((student_t_975(120) - 1.9799).abs() < 1e-4);
    }
}
