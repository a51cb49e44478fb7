use super::TrackModel;
use crate::error::{validate, Error, Result};
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The paper's equivalent track (eqs. 4–5): a strictly proper rational receptance
///
/// ```text
/// H(s) = (b₁ s^{n−1} + … + b_n) / (s^n + a₁ s^{n−1} + … + a_n),   s = iω
/// (Dⁿ + a₁Dⁿ⁻¹ + … + a_n) x_r = (b₁Dⁿ⁻¹ + … + b_n) F             (time domain)
/// ```
///
/// of any order `n` (the paper uses 4 for the vertical track, 8 for a discretely supported one).
///
/// # Realisation
/// The direct companion form is badly scaled (`a₄ ~ 10¹²`). The time-domain realisation uses
/// the time scale `ω₀ = a_n^{1/n}`: with `a'_i = a_i/ω₀^i`, `b'_j = b_j/ω₀^j` the states obey
/// `ż = ω₀ (A' z + B' F)`, `x_r = C' z`, with `A'` the companion matrix of the `a'` (all of
/// order one). The transfer function is unchanged.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::RationalTrack;
/// // a mass-spring-damper rail support: H = 1/(m s² + c s + k) = (1/m)/(s² + (c/m) s + k/m)
/// let (m, c, k) = (100.0, 2e4, 1e8);
/// let t = RationalTrack::new(vec![0.0, 1.0 / m], vec![c / m, k / m]).unwrap();
/// assert!((t.receptance(0.0).re - 1.0 / k).abs() < 1e-20);
/// assert!((t.static_receptance_m_per_n() - 1.0 / k).abs() < 1e-20);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "RationalCoefficients", into = "RationalCoefficients")
)]
pub struct RationalTrack {
    b: Vec<f64>,
    a: Vec<f64>,
    omega0: f64,
    a_scaled: Vec<f64>,
    /// Output vector `C' = [b'_n, …, b'_1]`.
    c_scaled: Vec<f64>,
}

/// The serialised form of a [`RationalTrack`]: its coefficients.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RationalCoefficients {
    /// Numerator `b₁ … b_n` (highest power first), SI units.
    pub b: Vec<f64>,
    /// Denominator `a₁ … a_n` (highest power first, the leading 1 omitted), SI units.
    pub a: Vec<f64>,
}

impl TryFrom<RationalCoefficients> for RationalTrack {
    type Error = Error;
    fn try_from(c: RationalCoefficients) -> Result<Self> {
        RationalTrack::new(c.b, c.a)
    }
}

impl From<RationalTrack> for RationalCoefficients {
    fn from(t: RationalTrack) -> Self {
        RationalCoefficients { b: t.b, a: t.a }
    }
}

impl RationalTrack {
    /// From numerator `b = [b₁ … b_n]` and denominator `a = [a₁ … a_n]` coefficients (SI units).
    ///
    /// # Errors
    /// Empty, non-finite or mismatched coefficients; `a_n ≤ 0`; a denominator with a root in the
    /// closed right half-plane (unstable); a non-positive static receptance `b_n/a_n`.
    pub fn new(b: Vec<f64>, a: Vec<f64>) -> Result<Self> {
        validate::finite_slice("a", &a)?;
        validate::finite_slice("b", &b)?;
        validate::same_len("b", b.len(), a.len())?;
        let n = a.len();
        validate::positive("a_n", a[n - 1])?;
        let omega0 = a[n - 1].powf(1.0 / n as f64);
        let a_scaled: Vec<f64> = a
            .iter()
            .enumerate()
            .map(|(i, ai)| ai / omega0.powi(i as i32 + 1))
            .collect();
        let c_scaled: Vec<f64> = (0..n)
            .map(|j| b[n - 1 - j] / omega0.powi((n - j) as i32))
            .collect();
        let t = Self {
            b,
            a,
            omega0,
            a_scaled,
            c_scaled,
        };
        let poles = t.poles();
        if poles.len() != n {
            return Err(Error::FitFailed {
                reason: "the poles of the denominator could not be computed".into(),
            });
        }
        if let Some(p) = poles.iter().find(|p| p.re >= 0.0) {
            return Err(Error::FitFailed {
                reason: format!("denominator has an unstable root {p} rad/s"),
            });
        }
        validate::positive("static receptance b_n/a_n", t.static_receptance_m_per_n())?;
        Ok(t)
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.a.len()
    }

    /// Numerator coefficients `b₁ … b_n`.
    pub fn numerator(&self) -> &[f64] {
        &self.b
    }

    /// Denominator coefficients `a₁ … a_n`.
    pub fn denominator(&self) -> &[f64] {
        &self.a
    }

    /// The realisation's time scale `ω₀ = a_n^{1/n}`, rad/s.
    pub fn time_scale_rad_per_s(&self) -> f64 {
        self.omega0
    }

    /// Static receptance `H(0) = b_n / a_n`, m/N.
    pub fn static_receptance_m_per_n(&self) -> f64 {
        self.b[self.b.len() - 1] / self.a[self.a.len() - 1]
    }

    /// The poles (roots of the denominator), rad/s.
    pub fn poles(&self) -> Vec<Complex64> {
        // the coefficients are finite (validated), so the capped Schur iteration converges; an
        // empty list would only come from a failure to converge
        crate::system::eigenvalues(&self.state_space().a).unwrap_or_default()
    }
}

impl Receptance for RationalTrack {
    fn receptance(&self, w: f64) -> Complex64 {
        // evaluate in the scaled variable s' = iω/ω₀
        let s = Complex64::new(0.0, w / self.omega0);
        let n = self.order();
        let mut den = Complex64::new(1.0, 0.0);
        for ai in &self.a_scaled {
            den = den * s + ai;
        }
        let mut num = Complex64::new(0.0, 0.0);
        for j in (0..n).rev() {
            num = num * s + self.c_scaled[j];
        }
        num / den
    }
}

impl StateSpaceModel for RationalTrack {
    fn state_dim(&self) -> usize {
        self.order()
    }
    fn state_space(&self) -> StateSpace {
        let n = self.order();
        let w0 = self.omega0;
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n - 1 {
            a[(i, i + 1)] = w0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -w0 * self.a_scaled[n - 1 - j];
        }
        let mut b = DVector::zeros(n);
        b[n - 1] = w0;
        StateSpace {
            a,
            b,
            c: DVector::from_column_slice(&self.c_scaled),
        }
    }
    #[inline]
    fn derivative(&self, z: &[f64], force_n: f64, dz: &mut [f64]) {
        let w0 = self.omega0;
        if let ([a1, a2, a3, a4], [z0, z1, z2, z3], [d0, d1, d2, d3]) =
            (self.a_scaled.as_slice(), z, &mut *dz)
        {
            // the paper's fourth-order track, unrolled
            *d0 = w0 * z1;
            *d1 = w0 * z2;
            *d2 = w0 * z3;
            *d3 = w0 * (force_n - a4 * z0 - a3 * z1 - a2 * z2 - a1 * z3);
            return;
        }
        let n = self.a_scaled.len();
        let acc = force_n
            - self
                .a_scaled
                .iter()
                .rev()
                .zip(z)
                .map(|(a, z)| a * z)
                .sum::<f64>();
        for i in 0..n - 1 {
            dz[i] = w0 * z[i + 1];
        }
        dz[n - 1] = w0 * acc;
    }
    #[inline]
    fn output(&self, z: &[f64]) -> f64 {
        if let ([c0, c1, c2, c3], [z0, z1, z2, z3]) = (self.c_scaled.as_slice(), z) {
            return c0 * z0 + c1 * z1 + c2 * z2 + c3 * z3;
        }
        self.c_scaled.iter().zip(z).map(|(c, z)| c * z).sum()
    }
}

impl TrackModel for RationalTrack {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        state.fill(0.0);
        state[0] = force_n / self.a_scaled[self.order() - 1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    fn reference_fit() -> RationalTrack {
        // REFERENCE §3.1, fit of the standard Timoshenko track
        RationalTrack::new(
            vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
            vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
        )
        .unwrap()
    }

    #[test]
    fn realisation_matches_transfer_function() {
        let t = reference_fit();
        assert_realises_receptance(&t, 1e-9);
        // and the unscaled polynomial form
        for f in [20.0, 100.0, 1000.0, 5000.0] {
            let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
            let (b, a) = (t.numerator(), t.denominator());
            let num = b[0] * s * s * s + b[1] * s * s + b[2] * s + b[3];
            let den = s.powi(4) + a[0] * s * s * s + a[1] * s * s + a[2] * s + a[3];
            assert!((num / den - t.receptance(s.im)).norm() < 1e-9 * t.receptance(s.im).norm());
        }
        let mut z = vec![0.0; 4];
        t.static_state(1e5, &mut z);
        assert!((t.output(&z) / (1e5 * 4.33397e4 / 4.53278e12) - 1.0).abs() < 1e-12);
        let mut dz = vec![1.0; 4];
        t.derivative(&z, 1e5, &mut dz);
        assert!(dz.iter().all(|d| d.abs() < 1e-9));
    }

    #[test]
    fn reference_poles() {
        let mut p = reference_fit().poles();
        p.sort_by(|x, y| x.im.total_cmp(&y.im));
        // −641 ± 3292i and −396 ± 496i
        let expect = [
            (-641.0, -3292.0),
            (-396.0, -496.0),
            (-396.0, 496.0),
            (-641.0, 3292.0),
        ];
        for (p, (re, im)) in p.iter().zip(expect) {
            assert!((p.re - re).abs() < 2.0 && (p.im - im).abs() < 2.0, "{p}");
        }
    }

    #[test]
    fn unstable_or_bad_coefficients_are_rejected() {
        assert!(RationalTrack::new(vec![0.0, 1.0], vec![-1.0, 1.0]).is_err()); // s² − s + 1
        assert!(RationalTrack::new(vec![0.0, 1.0], vec![1.0, -1.0]).is_err());
        assert!(RationalTrack::new(vec![0.0, -1.0], vec![1.0, 1.0]).is_err());
        assert!(RationalTrack::new(vec![1.0], vec![1.0, 1.0]).is_err());
        assert!(RationalTrack::new(vec![], vec![]).is_err());
        assert!(RationalTrack::new(vec![0.0, f64::NAN], vec![1.0, 1.0]).is_err());
    }
}
