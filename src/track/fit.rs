//! Fitting a rational receptance to a track (paper §2.2: "the coefficients … are chosen to ensure
//! that H(iω) fits closely to the receptance of a track").

use super::RationalTrack;
use crate::error::{validate, Error, Result};
use crate::system::Receptance;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Settings of [`RationalTrack::fit`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FitOptions {
    /// Number of log-spaced frequencies in the fit range.
    pub n_points: usize,
    /// Sanathanan–Koerner iterations of the initial linearised fit.
    pub sk_iterations: usize,
    /// Maximum Levenberg–Marquardt iterations of the refinement.
    pub lm_iterations: usize,
    /// Weight of the target's static receptance `α(0)`, in units of one frequency sample, added
    /// to the fit when `α(0)` is finite and non-zero (0 disables it). The low-frequency end is
    /// otherwise poorly constrained and a high-order fit may put a pole near zero.
    pub static_weight: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            n_points: 400,
            sk_iterations: 20,
            lm_iterations: 300,
            static_weight: 10.0,
        }
    }
}

/// The quality of a rational fit over a frequency range.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitReport {
    /// Lower end of the evaluated range, Hz.
    pub low_hz: f64,
    /// Upper end of the evaluated range, Hz.
    pub high_hz: f64,
    /// Largest magnitude error `|20 log10 |H_fit/H||`, dB.
    pub max_error_db: f64,
    /// Root-mean-square magnitude error over the log-spaced points, dB.
    pub rms_error_db: f64,
    /// Largest phase error, degrees.
    pub max_phase_error_deg: f64,
    /// Whether `Im H_fit(iω) ≤ 0` at every evaluated frequency (the fitted track dissipates
    /// energy; a non-passive track can feed energy into the contact loop).
    pub passive: bool,
    /// Largest `Im H_fit / |H_fit|` found (≤ 0 for a passive fit).
    pub max_normalised_imag: f64,
    /// Static receptance of the fit, m/N.
    pub static_receptance_m_per_n: f64,
}

impl FitReport {
    /// Compares `fit` with `target` on `n_points` log-spaced frequencies in `low_hz..=high_hz`.
    ///
    /// # Errors
    /// Invalid range, fewer than 2 points, a target that is zero or not finite.
    pub fn evaluate(
        fit: &RationalTrack,
        target: &dyn Receptance,
        low_hz: f64,
        high_hz: f64,
        n_points: usize,
    ) -> Result<Self> {
        let (freqs, h) = sample(target, low_hz, high_hz, n_points)?;
        let (mut max_db, mut sum_sq, mut max_ph, mut max_im) =
            (0.0f64, 0.0, 0.0f64, f64::NEG_INFINITY);
        for (f, h) in freqs.iter().zip(&h) {
            let g = fit.receptance_hz(*f);
            let ratio = g / h;
            let db = 20.0 * ratio.norm().log10();
            max_db = max_db.max(db.abs());
            sum_sq += db * db;
            max_ph = max_ph.max(ratio.arg().to_degrees().abs());
            max_im = max_im.max(g.im / g.norm());
        }
        Ok(Self {
            low_hz,
            high_hz,
            max_error_db: max_db,
            rms_error_db: (sum_sq / freqs.len() as f64).sqrt(),
            max_phase_error_deg: max_ph,
            passive: max_im <= 0.0,
            max_normalised_imag: max_im,
            static_receptance_m_per_n: fit.static_receptance_m_per_n(),
        })
    }
}

fn sample(
    target: &dyn Receptance,
    low_hz: f64,
    high_hz: f64,
    n: usize,
) -> Result<(Vec<f64>, Vec<Complex64>)> {
    validate::positive("low_hz", low_hz)?;
    validate::positive("high_hz", high_hz)?;
    if high_hz <= low_hz {
        return Err(Error::InvalidParameter {
            name: "high_hz",
            value: high_hz,
            reason: "must exceed low_hz (the fit range is empty)",
        });
    }
    if n < 2 {
        return Err(Error::InvalidInput {
            name: "n_points",
            reason: format!("is {n}, need at least 2"),
        });
    }
    let freqs: Vec<f64> = (0..n)
        .map(|i| low_hz * (high_hz / low_hz).powf(i as f64 / (n - 1) as f64))
        .collect();
    let h: Vec<Complex64> = freqs.iter().map(|f| target.receptance_hz(*f)).collect();
    if let Some((f, v)) = freqs
        .iter()
        .zip(&h)
        .find(|(_, v)| !(v.re.is_finite() && v.im.is_finite()) || v.norm() == 0.0)
    {
        return Err(Error::InvalidInput {
            name: "target receptance",
            reason: format!("is {v} at {f} Hz; it must be finite and non-zero"),
        });
    }
    Ok((freqs, h))
}

/// Denominator factors in the normalised variable: quadratics `s² + 2ζω s + ω²` given by
/// `(ln ω, ln ζ)`, and at most one linear factor `s + σ` given by `ln σ`. Every factor is stable
/// by construction.
#[derive(Debug, Clone)]
struct Factors {
    quadratic: Vec<(f64, f64)>,
    linear: Option<f64>,
}

impl Factors {
    fn params(&self) -> Vec<f64> {
        let mut p: Vec<f64> = self.quadratic.iter().flat_map(|(w, z)| [*w, *z]).collect();
        p.extend(self.linear);
        p
    }

    fn from_params(p: &[f64], n_quad: usize, linear: bool) -> Self {
        Self {
            quadratic: (0..n_quad).map(|i| (p[2 * i], p[2 * i + 1])).collect(),
            linear: linear.then(|| p[2 * n_quad]),
        }
    }

    /// The factors' `(2ζω, ω²)` and `σ`, evaluated once per solve.
    fn coefficients(&self) -> (Vec<(f64, f64)>, Option<f64>) {
        (
            self.quadratic
                .iter()
                .map(|(lw, lz)| {
                    let (w, z) = (lw.exp(), lz.exp());
                    (2.0 * z * w, w * w)
                })
                .collect(),
            self.linear.map(f64::exp),
        )
    }

    /// From roots in the normalised variable, unstable ones reflected into the left half-plane.
    fn from_roots(roots: &[Complex64]) -> Self {
        let mut complex = Vec::new();
        let mut real = Vec::new();
        for r in roots {
            let mut r = *r;
            if r.re >= 0.0 {
                r = Complex64::new(-r.re.abs().max(1e-3 * r.norm()), r.im);
            }
            if r.im.abs() > 1e-9 * r.norm() {
                if r.im > 0.0 {
                    complex.push(r);
                }
            } else {
                real.push(r.re);
            }
        }
        let mut quadratic: Vec<(f64, f64)> = complex
            .iter()
            .map(|r| {
                let w = r.norm();
                (w.ln(), (-r.re / w).ln())
            })
            .collect();
        real.sort_by(|a, b| a.total_cmp(b));
        let mut it = real.chunks_exact(2);
        for pair in it.by_ref() {
            let w = (pair[0] * pair[1]).sqrt();
            quadratic.push((w.ln(), (-(pair[0] + pair[1]) / (2.0 * w)).ln()));
        }
        let linear = it.remainder().first().map(|r| (-r).ln());
        Self { quadratic, linear }
    }
}

/// Basis functions at `s`: `1/Q, s/Q` per quadratic, `1/(s+σ)` for the linear factor.
fn basis_at(coef: &(Vec<(f64, f64)>, Option<f64>), s: Complex64, out: &mut Vec<Complex64>) {
    out.clear();
    for (c1, c0) in &coef.0 {
        let q = s * s + c1 * s + c0;
        out.push(1.0 / q);
        out.push(s / q);
    }
    if let Some(sigma) = coef.1 {
        out.push(1.0 / (s + sigma));
    }
}

/// Weighted least squares for the residue coefficients with the poles fixed; returns the
/// coefficients and the relative complex residual `(Ĥ − H)/H` stacked as real numbers.
///
/// The basis (`1/Q`, `s/Q` in the normalised variable) is well conditioned, so the normal
/// equations are solved by Cholesky after Jacobi scaling; QR is the fallback.
fn solve_residues(
    f: &Factors,
    s: &[Complex64],
    h: &[Complex64],
    weight: &[f64],
    basis: &mut Vec<Complex64>,
) -> (DVector<f64>, DVector<f64>) {
    let m = s.len();
    let nb = 2 * f.quadratic.len() + usize::from(f.linear.is_some());
    let coef = f.coefficients();
    let mut ata = DMatrix::<f64>::zeros(nb, nb);
    let mut atb = DVector::<f64>::zeros(nb);
    let mut row = vec![Complex64::new(0.0, 0.0); nb];
    for ((sk, hk), wk) in s.iter().zip(h).zip(weight) {
        basis_at(&coef, *sk, basis);
        for (r, phi) in row.iter_mut().zip(basis.iter()) {
            *r = phi / hk * *wk;
        }
        for i in 0..nb {
            atb[i] += row[i].re * *wk;
            for j in 0..=i {
                ata[(i, j)] += row[i].re * row[j].re + row[i].im * row[j].im;
            }
        }
    }
    for i in 0..nb {
        for j in 0..i {
            ata[(j, i)] = ata[(i, j)];
        }
    }
    let d: Vec<f64> = (0..nb).map(|i| 1.0 / ata[(i, i)].sqrt()).collect();
    let scaled = DMatrix::from_fn(nb, nb, |i, j| ata[(i, j)] * d[i] * d[j]);
    let rhs = DVector::from_fn(nb, |i, _| atb[i] * d[i]);
    let c = match (d.iter().all(|v| v.is_finite()), scaled.cholesky()) {
        (true, Some(ch)) => {
            let y = ch.solve(&rhs);
            DVector::from_fn(nb, |i, _| y[i] * d[i])
        }
        _ => {
            // fall back to QR on the full system
            let mut a = DMatrix::zeros(2 * m, nb);
            let mut b = DVector::zeros(2 * m);
            for (k, ((sk, hk), wk)) in s.iter().zip(h).zip(weight).enumerate() {
                basis_at(&coef, *sk, basis);
                for (j, phi) in basis.iter().enumerate() {
                    let v = phi / hk * *wk;
                    a[(2 * k, j)] = v.re;
                    a[(2 * k + 1, j)] = v.im;
                }
                b[2 * k] = *wk;
            }
            lstsq(&a, &b)
        }
    };
    let mut r = DVector::<f64>::zeros(2 * m);
    for (k, ((sk, hk), wk)) in s.iter().zip(h).zip(weight).enumerate() {
        basis_at(&coef, *sk, basis);
        let fit: Complex64 = basis.iter().zip(c.iter()).map(|(phi, c)| phi * *c).sum();
        let e = (fit / hk - 1.0) * *wk;
        r[2 * k] = e.re;
        r[2 * k + 1] = e.im;
    }
    (c, r)
}

/// Least squares with column scaling, by QR (SVD with an iteration cap when QR is
/// rank-deficient). Non-finite input gives a NaN solution, which the callers reject.
fn lstsq(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return DVector::from_element(a.ncols(), f64::NAN);
    }
    let scale: Vec<f64> = (0..a.ncols())
        .map(|j| {
            let n = a.column(j).norm();
            if n > 0.0 {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    let mut scaled = a.clone();
    for (j, s) in scale.iter().enumerate() {
        scaled.column_mut(j).scale_mut(*s);
    }
    let qr = scaled.clone().qr();
    let r = qr.r();
    let rmax = r.diagonal().amax();
    let well_posed = r.diagonal().iter().all(|d| d.abs() > 1e-12 * rmax);
    let x = if well_posed {
        r.solve_upper_triangular(&(qr.q().transpose() * b))
    } else {
        None
    }
    .unwrap_or_else(|| {
        nalgebra::linalg::SVD::try_new(scaled.clone(), true, true, f64::EPSILON, 10_000)
            .and_then(|svd| svd.solve(b, 1e-14).ok())
            .unwrap_or_else(|| DVector::from_element(a.ncols(), f64::NAN))
    });
    DVector::from_iterator(x.len(), x.iter().zip(&scale).map(|(x, s)| x * s))
}

/// Sanathanan–Koerner iterations on the monic denominator in the normalised variable; returns
/// the denominator roots.
fn sanathanan_koerner(
    s: &[Complex64],
    h: &[Complex64],
    weight: &[f64],
    order: usize,
    iterations: usize,
) -> Vec<Complex64> {
    let n = order;
    let mut den = vec![1.0; n]; // a'_1..a'_n (arbitrary start: weights 1/|D| updated below)
    let mut first = true;
    for _ in 0..iterations.max(1) {
        let m = s.len();
        let mut a = DMatrix::zeros(2 * m, 2 * n);
        let mut rhs = DVector::zeros(2 * m);
        for (k, ((sk, hk), wk)) in s.iter().zip(h).zip(weight).enumerate() {
            let d_prev = if first {
                Complex64::new(1.0, 0.0)
            } else {
                poly_monic(&den, *sk)
            };
            let w = wk / (d_prev.norm() * hk.norm());
            // Σ b_j s^{n−j} − H Σ a_i s^{n−i} = H s^n
            for i in 0..n {
                let p = sk.powi((n - 1 - i) as i32);
                let va = -hk * p * w;
                let vb = p * w;
                a[(2 * k, i)] = va.re;
                a[(2 * k + 1, i)] = va.im;
                a[(2 * k, n + i)] = vb.re;
                a[(2 * k + 1, n + i)] = vb.im;
            }
            let r = hk * sk.powi(n as i32) * w;
            rhs[2 * k] = r.re;
            rhs[2 * k + 1] = r.im;
        }
        let x = lstsq(&a, &rhs);
        let next: Vec<f64> = x.iter().take(n).copied().collect();
        if next.iter().any(|v| !v.is_finite()) || next[n - 1].abs() < 1e-300 {
            break;
        }
        den = next;
        first = false;
    }
    roots_monic(&den)
}

fn poly_monic(a: &[f64], s: Complex64) -> Complex64 {
    a.iter()
        .fold(Complex64::new(1.0, 0.0), |acc, ai| acc * s + ai)
}

/// Roots of `s^n + a₁ s^{n−1} + … + a_n` from the companion matrix.
fn roots_monic(a: &[f64]) -> Vec<Complex64> {
    let n = a.len();
    if a.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    let mut c = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        c[(i + 1, i)] = 1.0;
    }
    for (i, ai) in a.iter().enumerate() {
        c[(0, i)] = -ai;
    }
    crate::system::eigenvalues(&c).unwrap_or_default()
}

/// Polynomial product, ascending powers.
fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

/// Levenberg–Marquardt over the log pole parameters (variable projection: residues solved
/// inside).
///
/// The parameters are kept in a box: natural frequencies within a factor 20 outside the fit
/// range (`ln ω` in `omega_bounds`) and `1e-4 ≤ ζ ≤ 20`, so that no pole escapes to zero or
/// infinity where the data cannot constrain it.
fn refine(
    init: Factors,
    s: &[Complex64],
    h: &[Complex64],
    weight: &[f64],
    iterations: usize,
    omega_bounds: (f64, f64),
) -> (Factors, f64) {
    let n_quad = init.quadratic.len();
    let lin = init.linear.is_some();
    let zeta_bounds = (1e-4f64.ln(), 20f64.ln());
    let clamp = |p: &mut [f64]| {
        for (i, v) in p.iter_mut().enumerate() {
            let (lo, hi) = if i < 2 * n_quad && i % 2 == 1 {
                zeta_bounds
            } else {
                omega_bounds
            };
            *v = v.clamp(lo, hi);
        }
    };
    let mut p = init.params();
    clamp(&mut p);
    let np = p.len();
    let mut basis = Vec::new();
    let mut current = Factors::from_params(&p, n_quad, lin);
    let (_, mut r) = solve_residues(&current, s, h, weight, &mut basis);
    let mut c0 = r.norm_squared();
    let mut lambda = 1e-3;
    for _ in 0..iterations {
        let mut j = DMatrix::zeros(r.len(), np);
        for k in 0..np {
            let mut q = p.clone();
            let step = 1e-6;
            q[k] += step;
            let (_, rq) = solve_residues(
                &Factors::from_params(&q, n_quad, lin),
                s,
                h,
                weight,
                &mut basis,
            );
            j.set_column(k, &((rq - &r) / step));
        }
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut improved = false;
        while lambda < 1e12 {
            let mut m = jtj.clone();
            for d in 0..np {
                m[(d, d)] += lambda * jtj[(d, d)].max(1e-12);
            }
            let Some(delta) = m.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let mut q: Vec<f64> = p
                .iter()
                .zip(delta.iter())
                .map(|(a, d)| a + d.clamp(-1.0, 1.0))
                .collect();
            clamp(&mut q);
            let trial = Factors::from_params(&q, n_quad, lin);
            let (_, rq) = solve_residues(&trial, s, h, weight, &mut basis);
            let c1 = rq.norm_squared();
            if c1.is_finite() && c1 < c0 {
                let rel = (c0 - c1) / c0;
                p = q;
                current = trial;
                r = rq;
                c0 = c1;
                lambda = (lambda / 3.0).max(1e-12);
                improved = rel > 1e-7;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    (current, c0)
}

impl RationalTrack {
    /// Fits a rational receptance of order `order` (numerator of degree `order − 1`) to
    /// `target` over `low_hz..=high_hz`.
    ///
    /// # Method
    /// Frequencies are normalised by `ω_n = 2π √(f_low f_high)`. Sanathanan–Koerner iterations
    /// with relative (dB-like) weights give initial poles; unstable ones are reflected into the
    /// left half-plane. The denominator is then parameterised as a product of quadratic (and at
    /// most one linear) factors with positive `ω` and `ζ`, so every iterate is stable, and refined
    /// by Levenberg–Marquardt on the relative complex error with the residues solved by linear
    /// least squares at every step (variable projection). A second start from log-spaced poles is
    /// refined too and the better fit kept. The procedure is deterministic.
    ///
    /// ```
    /// use wheelrail::track::{FitOptions, RationalTrack, TimoshenkoTrack};
    /// let track = TimoshenkoTrack::standard();
    /// let (fit, report) = RationalTrack::fit(&track, 50.0, 5000.0, 4, &FitOptions::default()).unwrap();
    /// assert!(report.rms_error_db < 1.3 && report.max_error_db < 3.0);
    /// assert!(fit.poles().iter().all(|p| p.re < 0.0));
    /// ```
    ///
    /// # Errors
    /// Invalid or empty range, order 0, fewer points than unknowns (`2·order`), a target that is
    /// zero or not finite, or a fit whose static receptance is not positive.
    pub fn fit(
        target: &dyn Receptance,
        low_hz: f64,
        high_hz: f64,
        order: usize,
        options: &FitOptions,
    ) -> Result<(RationalTrack, FitReport)> {
        if order == 0 || order > 24 {
            return Err(Error::InvalidInput {
                name: "order",
                reason: format!("is {order}, must be 1 … 24"),
            });
        }
        if options.n_points < 2 * order {
            return Err(Error::InvalidInput {
                name: "n_points",
                reason: format!(
                    "is {}, fewer than the {} unknowns of an order-{order} fit",
                    options.n_points,
                    2 * order
                ),
            });
        }
        let (freqs, h) = sample(target, low_hz, high_hz, options.n_points)?;
        let wn = 2.0 * PI * (low_hz * high_hz).sqrt();
        let mut s: Vec<Complex64> = freqs
            .iter()
            .map(|f| Complex64::new(0.0, 2.0 * PI * f / wn))
            .collect();
        let mut h = h;
        let mut weight = vec![1.0; s.len()];
        validate::non_negative("static_weight", options.static_weight)?;
        let h0 = target.receptance(0.0);
        if options.static_weight > 0.0 && h0.re.is_finite() && h0.im.is_finite() && h0.norm() > 0.0
        {
            s.push(Complex64::new(0.0, 0.0));
            h.push(h0);
            weight.push(options.static_weight.sqrt());
        }

        let mut starts = Vec::new();
        let sk_roots = sanathanan_koerner(&s, &h, &weight, order, options.sk_iterations);
        if sk_roots.len() == order {
            starts.push(Factors::from_roots(&sk_roots));
        }
        // log-spaced complex pairs across the range, ζ = 0.3
        let n_quad = order / 2;
        let (lo, hi) = (
            (low_hz / (low_hz * high_hz).sqrt()).ln(),
            (high_hz / (low_hz * high_hz).sqrt()).ln(),
        );
        starts.push(Factors {
            quadratic: (0..n_quad)
                .map(|i| {
                    (
                        lo + (hi - lo) * (i as f64 + 0.5) / n_quad as f64,
                        0.3f64.ln(),
                    )
                })
                .collect(),
            linear: (order % 2 == 1).then_some(0.0),
        });
        let mut basis = Vec::new();
        let best = starts
            .into_iter()
            .map(|f| {
                refine(
                    f,
                    &s,
                    &h,
                    &weight,
                    options.lm_iterations,
                    (lo - 20f64.ln(), hi + 20f64.ln()),
                )
            })
            .filter(|(_, c)| c.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .ok_or_else(|| Error::FitFailed {
                reason: "no start converged".into(),
            })?
            .0;
        let (c, _) = solve_residues(&best, &s, &h, &weight, &mut basis);

        // multiply out: D = Π factors, N = Σ (residue numerator) Π other factors (ascending powers)
        let mut polys: Vec<Vec<f64>> = best
            .quadratic
            .iter()
            .map(|(lw, lz)| {
                let (w, z) = (lw.exp(), lz.exp());
                vec![w * w, 2.0 * z * w, 1.0]
            })
            .collect();
        let mut nums: Vec<Vec<f64>> = (0..best.quadratic.len())
            .map(|q| vec![c[2 * q], c[2 * q + 1]])
            .collect();
        if let Some(ls) = best.linear {
            polys.push(vec![ls.exp(), 1.0]);
            nums.push(vec![c[c.len() - 1]]);
        }
        let den = polys.iter().fold(vec![1.0], |acc, p| poly_mul(&acc, p));
        let mut num = vec![0.0; order];
        for (q, nq) in nums.iter().enumerate() {
            let others = polys
                .iter()
                .enumerate()
                .filter(|(r, _)| *r != q)
                .fold(vec![1.0], |acc, (_, p)| poly_mul(&acc, p));
            for (i, v) in poly_mul(nq, &others).iter().enumerate() {
                num[i] += v;
            }
        }
        // back to physical s = ω_n s': coefficient of s^{n−j} scales by ω_n^j
        let a: Vec<f64> = (1..=order)
            .map(|j| den[order - j] * wn.powi(j as i32))
            .collect();
        let b: Vec<f64> = (1..=order)
            .map(|j| num[order - j] * wn.powi(j as i32))
            .collect();
        let fit = RationalTrack::new(b, a).map_err(|e| Error::FitFailed {
            reason: format!("the fitted model is unusable: {e}"),
        })?;
        let report = FitReport::evaluate(&fit, target, low_hz, high_hz, options.n_points)?;
        Ok((fit, report))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::TimoshenkoTrack;

    #[test]
    fn recovers_an_exact_rational_receptance() {
        let truth = RationalTrack::new(
            vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
            vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
        )
        .unwrap();
        let (fit, report) =
            RationalTrack::fit(&truth, 20.0, 5000.0, 4, &FitOptions::default()).unwrap();
        assert!(report.max_error_db < 1e-4, "{report:?}");
        assert!(
            (fit.static_receptance_m_per_n() / truth.static_receptance_m_per_n() - 1.0).abs()
                < 1e-4
        );
    }

    #[test]
    fn standard_track_floors() {
        let t = TimoshenkoTrack::standard();
        let opts = FitOptions::default();
        let (f4, r4) = RationalTrack::fit(&t, 50.0, 5000.0, 4, &opts).unwrap();
        assert!(
            r4.rms_error_db <= 1.3 && r4.max_error_db <= 3.0,
            "order 4: {r4:?}"
        );
        assert!(f4.poles().iter().all(|p| p.re < 0.0));
        let (f8, r8) = RationalTrack::fit(&t, 50.0, 5000.0, 8, &opts).unwrap();
        assert!(r8.rms_error_db <= 0.5, "order 8: {r8:?}");
        assert!(f8.poles().iter().all(|p| p.re < 0.0));
        assert!(r4.static_receptance_m_per_n > 0.0 && r8.static_receptance_m_per_n > 0.0);
        // deterministic
        let (f4b, _) = RationalTrack::fit(&t, 50.0, 5000.0, 4, &opts).unwrap();
        assert_eq!(f4, f4b);
    }

    #[test]
    fn bad_fit_requests_are_rejected() {
        let t = TimoshenkoTrack::standard();
        let o = FitOptions::default();
        assert!(RationalTrack::fit(&t, 500.0, 50.0, 4, &o).is_err());
        assert!(RationalTrack::fit(&t, 0.0, 50.0, 4, &o).is_err());
        assert!(RationalTrack::fit(&t, 50.0, 5000.0, 0, &o).is_err());
        let few = FitOptions { n_points: 7, ..o };
        assert!(RationalTrack::fit(&t, 50.0, 5000.0, 4, &few).is_err());
        let zero = crate::system::FnReceptance(|_w: f64| Complex64::new(0.0, 0.0));
        assert!(RationalTrack::fit(&zero, 50.0, 5000.0, 4, &o).is_err());
    }
}
