//! Smoothing a closed GPS path without shrinking its corners: a periodic local-linear
//! Gaussian smoother (zero phase: a weighted straight-line fit about each point, weights
//! `exp(−½(Δu/σ)²)` out to ±4σ along the path), applied twice as "twicing": the smooth of
//! the data plus the smooth of what the first smooth left out. Twicing is the kernel
//! `2G − G∗G`, whose second moment is zero: the `σ²κ/2` pull of an average towards the
//! inside of a bend cancels, so curvature is kept to fourth order in σ instead of second.
//! The unit tests hold the figures: on a noise-free R 20 m corner, the plain smoother at
//! σ = 6 m leaves the curvature at mid-corner several per cent off, twiced well under 1 %.
//!
//! Also here: curvature of a smoothed curve, and its arc length.

/// A periodic sequence of samples `values` at increasing parameters `u` (m) in `[0,
/// period)`, smoothed at the parameters `at` (m, any, taken modulo the period) by a local
/// linear fit with Gaussian weights of scale `sigma_m`.
pub(crate) fn local_linear(
    u: &[f64],
    values: &[f64],
    period: f64,
    sigma_m: f64,
    at: &[f64],
) -> Vec<f64> {
    let n = u.len();
    if n == 0 {
        return vec![0.0; at.len()];
    }
    let reach = 4.0 * sigma_m;
    let inv = 1.0 / (2.0 * sigma_m * sigma_m);
    at.iter()
        .map(|&a0| {
            let a = a0.rem_euclid(period);
            // Samples within reach, over the seam too: the first index at or after a − reach.
            let (mut s0, mut s1, mut s2, mut t0, mut t1) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let mut add = |du: f64, v: f64| {
                let w = crate::math::exp(-du * du * inv);
                s0 += w;
                s1 += w * du;
                s2 += w * du * du;
                t0 += w * v;
                t1 += w * du * v;
            };
            for shift in [-period, 0.0, period] {
                let lo = a - reach - shift;
                let hi = a + reach - shift;
                let start = u.partition_point(|&x| x < lo);
                for k in start..n {
                    if u[k] > hi {
                        break;
                    }
                    add(u[k] + shift - a, values[k]);
                }
            }
            let det = s0 * s2 - s1 * s1;
            if s0 <= 0.0 {
                0.0
            } else if det.abs() <= 1e-12 * s0 * s2.max(1e-300) || det <= 0.0 {
                t0 / s0
            } else {
                (s2 * t0 - s1 * t1) / det
            }
        })
        .collect()
}

/// [`local_linear`] twiced: the smooth plus the smooth of the residuals at the samples.
pub(crate) fn twiced(u: &[f64], values: &[f64], period: f64, sigma_m: f64, at: &[f64]) -> Vec<f64> {
    let first_at_samples = local_linear(u, values, period, sigma_m, u);
    let residual: Vec<f64> = values
        .iter()
        .zip(&first_at_samples)
        .map(|(v, s)| v - s)
        .collect();
    let first = local_linear(u, values, period, sigma_m, at);
    let second = local_linear(u, &residual, period, sigma_m, at);
    first.iter().zip(&second).map(|(a, b)| a + b).collect()
}

/// Signed curvature (1/m, positive left) of a closed curve sampled at a uniform parameter
/// step, from central differences (the parameter need not be arc length).
pub(crate) fn curvature(e: &[f64], n: &[f64]) -> Vec<f64> {
    let m = e.len();
    (0..m)
        .map(|i| {
            let (p, q) = ((i + m - 1) % m, (i + 1) % m);
            let (dx, dy) = (0.5 * (e[q] - e[p]), 0.5 * (n[q] - n[p]));
            let (ddx, ddy) = (e[q] - 2.0 * e[i] + e[p], n[q] - 2.0 * n[i] + n[p]);
            let speed2 = dx * dx + dy * dy;
            if speed2 <= 1e-18 {
                0.0
            } else {
                (dx * ddy - dy * ddx) / (speed2 * speed2.sqrt())
            }
        })
        .collect()
}

/// Cumulative arc length of a closed polyline at each point (0 first) and its total
/// (back to the first point).
pub(crate) fn arc_length(e: &[f64], n: &[f64]) -> (Vec<f64>, f64) {
    let m = e.len();
    let mut s = Vec::with_capacity(m);
    let mut total = 0.0;
    for i in 0..m {
        s.push(total);
        let j = (i + 1) % m;
        total += (e[j] - e[i]).hypot(n[j] - n[i]);
    }
    (s, total)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A closed stadium: two straights of `straight` m and two half circles of radius `r`,
    /// sampled every `h` m: (u, east, north, true curvature).
    fn stadium(straight: f64, r: f64, h: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, f64) {
        let arc = PI * r;
        let period = 2.0 * (straight + arc);
        let n = (period / h).round() as usize;
        let (mut u, mut e, mut no, mut k) = (vec![], vec![], vec![], vec![]);
        for i in 0..n {
            let s = i as f64 * period / n as f64;
            let (x, y, kk) = if s < straight {
                (s, -r, 0.0)
            } else if s < straight + arc {
                let a = (s - straight) / r - PI / 2.0;
                (straight + r * a.cos(), r * a.sin(), 1.0 / r)
            } else if s < 2.0 * straight + arc {
                (straight - (s - straight - arc), r, 0.0)
            } else {
                let a = (s - 2.0 * straight - arc) / r + PI / 2.0;
                (r * a.cos(), r * a.sin(), 1.0 / r)
            };
            u.push(s);
            e.push(x);
            no.push(y);
            k.push(kk);
        }
        (u, e, no, k, period)
    }

    #[test]
    fn twicing_keeps_a_20_m_corner_where_one_pass_cuts_it() {
        let (u, e, n, _, period) = stadium(100.0, 20.0, 0.5);
        let sigma = 6.0;
        let once = (
            local_linear(&u, &e, period, sigma, &u),
            local_linear(&u, &n, period, sigma, &u),
        );
        let twice = (
            twiced(&u, &e, period, sigma, &u),
            twiced(&u, &n, period, sigma, &u),
        );
        // Mid-corner of the first half circle.
        let mid = u.iter().position(|&s| s >= 100.0 + 10.0 * PI).unwrap();
        let k1 = curvature(&once.0, &once.1)[mid];
        let k2 = curvature(&twice.0, &twice.1)[mid];
        let err1 = (k1 * 20.0 - 1.0).abs();
        let err2 = (k2 * 20.0 - 1.0).abs();
        assert!(err1 > 0.02, "one pass: {err1}");
        assert!(err2 < 0.01, "twiced: {err2}");
        let (_, l) = arc_length(&twice.0, &twice.1);
        assert!((l - period).abs() < 0.005 * period, "{l} vs {period}");
    }
}
