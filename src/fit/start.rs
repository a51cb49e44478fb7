//! Starting points of a fit: a Sanathanan–Koerner linearised fit and log-spaced poles.

use super::data::Data;
use super::lstsq;
use super::model::Poles;
use crate::error::Result;
use crate::observe::{self, Observer, Progress, Stage};
use crate::system::poly;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Poles from Sanathanan–Koerner iterations (the Levy linearisation `N − H D = 0` reweighted by
/// `1/|D_prev|`, relative to `|H|`), or `None` if they fail. The observer is called before each
/// iteration and may cancel.
pub(crate) fn sanathanan_koerner<O: Observer + ?Sized>(
    d: &Data,
    order: usize,
    iterations: usize,
    observer: &mut O,
) -> Result<Option<Poles>> {
    let n = order;
    let m = d.s.len();
    let mut den = vec![1.0; n]; // a'_1..a'_n, monic
    let monic = |a: &[f64], s: Complex64| {
        a.iter()
            .fold(Complex64::new(1.0, 0.0), |acc, ai| acc * s + ai)
    };
    let mut first = true;
    let total = iterations.max(1);
    for it in 0..total {
        observe::check(
            observer,
            "fit",
            Progress::new(Stage::Fitting, it as u64, total as u64, None),
        )?;
        let mut a = DMatrix::zeros(2 * m, 2 * n);
        let mut rhs = DVector::zeros(2 * m);
        for (k, ((sk, hk), wk)) in d.s.iter().zip(&d.h).zip(&d.w).enumerate() {
            let d_prev = if first {
                Complex64::new(1.0, 0.0)
            } else {
                monic(&den, *sk)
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
        let Some(x) = lstsq(&a, &rhs) else {
            return Ok(None);
        };
        let next: Vec<f64> = x.iter().take(n).copied().collect();
        if next.iter().any(|v| !v.is_finite()) || next[n - 1].abs() < 1e-300 {
            break;
        }
        den = next;
        first = false;
    }
    // ascending coefficients of the monic denominator
    let mut asc: Vec<f64> = den.iter().rev().copied().collect();
    asc.push(1.0);
    let Some(roots) = poly::roots(&asc) else {
        return Ok(None);
    };
    let poles = Poles::from_roots(&roots);
    Ok((poles.order() == order).then_some(poles))
}

/// Complex pairs at log-spaced frequencies across the band with damping ratio `zeta`, and a real
/// pole at the band centre for an odd order.
pub(crate) fn log_spaced(
    d: &Data,
    low_hz: f64,
    high_hz: f64,
    order: usize,
    zeta: f64,
    shift: f64,
) -> Poles {
    let n_quad = order / 2;
    let to_norm = |f: f64| 2.0 * std::f64::consts::PI * f / d.omega_n;
    let (lo, hi) = (to_norm(low_hz).ln(), to_norm(high_hz).ln());
    let quadratic = (0..n_quad)
        .map(|i| {
            let w = (lo + (hi - lo) * (i as f64 + 0.5 + shift) / n_quad as f64).exp();
            (2.0 * zeta * w, w * w)
        })
        .collect();
    Poles {
        quadratic,
        linear: (order % 2 == 1).then_some(1.0),
    }
}
