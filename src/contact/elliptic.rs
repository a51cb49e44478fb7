//! Complete elliptic integrals by the arithmetic–geometric mean.

/// Complete elliptic integral of the first kind `K(m) = ∫₀^{π/2} dθ / √(1 − m sin²θ)`, with the
/// parameter `m = k²` in `[0, 1)`. Returns `+∞` at `m = 1` and NaN outside `[0, 1]`.
///
/// ```
/// use wheelrail::contact::complete_elliptic_k;
/// assert!((complete_elliptic_k(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// assert!((complete_elliptic_k(0.5) - 1.854_074_677_301_372).abs() < 1e-14);
/// ```
pub fn complete_elliptic_k(m: f64) -> f64 {
    agm(m).0
}

/// Complete elliptic integral of the second kind `E(m) = ∫₀^{π/2} √(1 − m sin²θ) dθ`, `m` in
/// `[0, 1]`.
///
/// ```
/// use wheelrail::contact::complete_elliptic_e;
/// assert!((complete_elliptic_e(0.5) - 1.350_643_881_047_675).abs() < 1e-14);
/// assert!((complete_elliptic_e(1.0) - 1.0).abs() < 1e-15);
/// ```
pub fn complete_elliptic_e(m: f64) -> f64 {
    agm(m).1
}

/// Returns `(K(m), E(m))` from one AGM sequence: `K = π / (2 AGM(1, √(1−m)))`,
/// `E = K (1 − Σ 2^{n−1} c_n²)`, `c_0² = m`.
fn agm(m: f64) -> (f64, f64) {
    if !(0.0..=1.0).contains(&m) {
        return (f64::NAN, f64::NAN);
    }
    if m >= 1.0 {
        return (f64::INFINITY, 1.0);
    }
    let (mut a, mut b) = (1.0f64, (1.0 - m).sqrt());
    let mut sum = 0.5 * m; // 2^{-1} c_0²
    let mut pow = 0.5;
    for _ in 0..60 {
        let c = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = an;
        pow *= 2.0;
        sum += pow * c * c;
        if c.abs() < 1e-17 * a {
            break;
        }
    }
    let k = std::f64::consts::FRAC_PI_2 / a;
    (k, k * (1.0 - sum))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Slow oracle: the defining integrals by composite Simpson quadrature.
    fn quad(f: impl Fn(f64) -> f64) -> f64 {
        let n = 20_000;
        let h = std::f64::consts::FRAC_PI_2 / n as f64;
        let mut s = f(0.0) + f(std::f64::consts::FRAC_PI_2);
        for i in 1..n {
            s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
        }
        s * h / 3.0
    }

    #[test]
    fn agm_matches_quadrature() {
        for m in [0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99] {
            let k = quad(|t| 1.0 / (1.0 - m * t.sin().powi(2)).sqrt());
            let e = quad(|t| (1.0 - m * t.sin().powi(2)).sqrt());
            assert!((complete_elliptic_k(m) - k).abs() < 1e-10, "K({m})");
            assert!((complete_elliptic_e(m) - e).abs() < 1e-10, "E({m})");
        }
        assert!(complete_elliptic_k(1.5).is_nan());
    }
}
