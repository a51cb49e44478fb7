//! Real polynomial algebra for the rational fits and the exact passivity test. Coefficients are
//! stored in ascending powers.

use super::eigenvalues;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// The product `p · q`.
pub(crate) fn mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    if p.is_empty() || q.is_empty() {
        return Vec::new();
    }
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

/// `p(x)` by Horner's rule.
pub(crate) fn eval(p: &[f64], x: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

/// `p(s)` for complex `s`.
#[cfg(test)]
pub(crate) fn eval_complex(p: &[f64], s: Complex64) -> Complex64 {
    p.iter()
        .rev()
        .fold(Complex64::new(0.0, 0.0), |acc, c| acc * s + c)
}

/// The roots of `p` (its leading coefficient must be non-zero), from the companion matrix;
/// `None` when they cannot be computed.
pub(crate) fn roots(p: &[f64]) -> Option<Vec<Complex64>> {
    let m = p.len().checked_sub(1)?;
    if m == 0 {
        return Some(Vec::new());
    }
    let lead = p[m];
    if !(lead.is_finite() && lead != 0.0) {
        return None;
    }
    let mut c = DMatrix::zeros(m, m);
    for i in 0..m - 1 {
        c[(i + 1, i)] = 1.0;
    }
    for i in 0..m {
        c[(i, m - 1)] = -p[i] / lead;
    }
    eigenvalues(&c).filter(|r| r.len() == m)
}

/// Real and imaginary parts of `p(iw)` as polynomials in `w`.
fn split_at_imaginary_axis(p: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut re = vec![0.0; p.len()];
    let mut im = vec![0.0; p.len()];
    for (k, c) in p.iter().enumerate() {
        let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
        if k % 2 == 0 {
            re[k] = sign * c;
        } else {
            im[k] = sign * c;
        }
    }
    (re, im)
}

/// The polynomial `Q` with `Im[N(iw) / D(iw)] = w Q(w²) / |D(iw)|²`.
fn imaginary_part_polynomial(num: &[f64], den: &[f64]) -> Vec<f64> {
    let (nr, ni) = split_at_imaginary_axis(num);
    let (dr, di) = split_at_imaginary_axis(den);
    // Im(N conj D) = Ni Dr − Nr Di, an odd polynomial in w
    let p1 = mul(&ni, &dr);
    let p2 = mul(&nr, &di);
    let len = p1.len().max(p2.len());
    (0..len / 2)
        .map(|j| {
            let k = 2 * j + 1;
            p1.get(k).copied().unwrap_or(0.0) - p2.get(k).copied().unwrap_or(0.0)
        })
        .collect()
}

/// The first interval `(w_low, w_high)` of the positive frequency axis (in the variable of the
/// polynomials) where `Im[N(iw)/D(iw)] > 0`, or `None` if there is none.
///
/// Exact up to rounding: the sign of `Q(x)`, `x = w²`, is tested between consecutive positive real
/// roots of `Q`.
pub(crate) fn first_active_interval(num: &[f64], den: &[f64]) -> Option<(f64, f64)> {
    let q = imaginary_part_polynomial(num, den);
    let scale = q.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    if q.is_empty() || scale == 0.0 {
        return None;
    }
    let mut deg = q.len() - 1;
    while deg > 0 && q[deg].abs() <= 1e-13 * scale {
        deg -= 1;
    }
    let q = &q[..=deg];
    let mut xs: Vec<f64> = roots(q)
        .unwrap_or_default()
        .into_iter()
        .filter(|r| r.re > 0.0 && r.im.abs() <= 1e-6 * r.norm())
        .map(|r| r.re)
        .collect();
    xs.sort_by(f64::total_cmp);
    let mut edges = vec![0.0];
    edges.extend(&xs);
    edges.push(f64::INFINITY);
    let abs_q: Vec<f64> = q.iter().map(|c| c.abs()).collect();
    edges.windows(2).find_map(|e| {
        let (lo, hi) = (e[0], e[1]);
        let x = match (lo == 0.0, hi.is_infinite()) {
            (true, true) => 1.0,
            (false, true) => 2.0 * lo,
            (true, false) => 0.5 * hi,
            (false, false) => (lo * hi).sqrt(),
        };
        (eval(q, x) > 1e-10 * eval(&abs_q, x)).then(|| (lo.sqrt(), hi.sqrt()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn algebra() {
        assert_eq!(mul(&[1.0, 1.0], &[-1.0, 1.0]), vec![-1.0, 0.0, 1.0]);
        assert_eq!(eval(&[1.0, 2.0, 3.0], 2.0), 17.0);
        let mut r: Vec<f64> = roots(&[-6.0, 11.0, -6.0, 1.0])
            .unwrap()
            .iter()
            .map(|r| r.re)
            .collect();
        r.sort_by(f64::total_cmp);
        for (a, b) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((a - b).abs() < 1e-9);
        }
        assert!(roots(&[1.0, 0.0]).is_none());
    }

    #[test]
    fn imaginary_part_identity() {
        let num = [0.3, -0.7, 0.2];
        let den = [2.0, 1.5, 0.8, 1.0];
        let q = imaginary_part_polynomial(&num, &den);
        for w in [0.1, 0.7, 1.3, 4.0] {
            let s = Complex64::new(0.0, w);
            let d = eval_complex(&den, s);
            let h = eval_complex(&num, s) / d;
            let expect = w * eval(&q, w * w) / d.norm_sqr();
            assert!((h.im - expect).abs() < 1e-12, "{w}");
        }
    }
}
