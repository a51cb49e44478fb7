use super::TrackModel;
use crate::error::{Error, Result};
use crate::system::{FixedForm, Rational, Receptance, StateSpace, StateSpaceModel};
use num_complex::Complex64;

/// The paper's equivalent track (eqs. 4–5): a strictly proper, stable and passive rational
/// receptance of any order,
///
/// ```text
/// H(s) = (b₁ s^{n−1} + … + b_n) / (s^n + a₁ s^{n−1} + … + a_n),   s = iω
/// (Dⁿ + a₁Dⁿ⁻¹ + … + a_n) x_r = (b₁Dⁿ⁻¹ + … + b_n) F             (time domain)
/// ```
///
/// (the paper uses order 4 for the vertical track, 8 for a discretely supported one), run through
/// the well-scaled realisation of [`Rational`]. Build one from its coefficients or fit one to a
/// continuous track with [`RationalTrack::fit`](crate::fit).
///
/// Configuration form: `{"b": [b₁, …, b_n], "a": [a₁, …, a_n]}`.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::RationalTrack;
/// // a mass-spring-damper rail support: H = 1/(m s² + c s + k) = (1/m)/(s² + (c/m) s + k/m)
/// let (m, c, k) = (100.0, 2e4, 1e8);
/// let t = RationalTrack::new(vec![0.0, 1.0 / m], vec![c / m, k / m])?;
/// assert!((t.receptance(0.0).re - 1.0 / k).abs() < 1e-20);
/// assert!(RationalTrack::new(vec![0.0, -1.0 / m], vec![c / m, k / m]).is_err()); // pulls back
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RationalTrack {
    h: Rational,
}

impl RationalTrack {
    /// From numerator `b = [b₁ … b_n]` and denominator `a = [a₁ … a_n]` coefficients (SI units).
    ///
    /// # Errors
    /// As [`Rational::new`]; a non-positive static receptance `b_n/a_n`; a receptance that is not
    /// passive at some frequency (`Im H > 0`: such a track feeds energy into the contact).
    pub fn new(b: Vec<f64>, a: Vec<f64>) -> Result<Self> {
        Self::from_rational(Rational::new(b, a)?)
    }

    /// From a rational receptance.
    ///
    /// # Errors
    /// As [`RationalTrack::new`].
    pub fn from_rational(h: Rational) -> Result<Self> {
        let h0 = h.static_receptance_m_per_n();
        if !(h0 > 0.0) {
            return Err(Error::param(
                &format!("b[{}]", h.order() - 1),
                h.numerator()[h.order() - 1],
                format!("gives a static receptance b_n/a_n = {h0:e} m/N, which must be positive"),
            ));
        }
        if let Some(v) = h.passivity().violation() {
            return Err(Error::input(
                "b",
                format!("the receptance is not passive: Im H > 0 {v}"),
            ));
        }
        Ok(Self { h })
    }

    /// The rational receptance.
    pub fn rational(&self) -> &Rational {
        &self.h
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.h.order()
    }

    /// Static receptance `H(0) = b_n / a_n`, m/N.
    pub fn static_receptance_m_per_n(&self) -> f64 {
        self.h.static_receptance_m_per_n()
    }
}

impl Receptance for RationalTrack {
    fn receptance(&self, w: f64) -> Complex64 {
        self.h.receptance(w)
    }
}

impl StateSpaceModel for RationalTrack {
    #[inline]
    fn state_dim(&self) -> usize {
        self.h.order()
    }
    fn state_space(&self) -> Result<StateSpace> {
        self.h.state_space()
    }
    #[inline(always)]
    fn derivative(&self, z: &[f64], force_n: f64, dz: &mut [f64]) {
        self.h.derivative(z, force_n, dz)
    }
    #[inline(always)]
    fn output(&self, z: &[f64]) -> f64 {
        self.h.output(z)
    }
    fn fixed_form(&self) -> Option<FixedForm> {
        self.h.fixed_form()
    }
}

impl TrackModel for RationalTrack {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        self.h.static_state(force_n, state)
    }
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
        RationalCoefficients {
            b: t.h.numerator().to_vec(),
            a: t.h.denominator().to_vec(),
        }
    }
}

serde_via!(RationalTrack, RationalCoefficients);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    #[test]
    fn realisation_matches_transfer_function() {
        // an independently published order-4 fit of the standard track (SK + LM, 20 Hz–5 kHz)
        let t = RationalTrack::new(
            vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
            vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
        )
        .unwrap();
        assert_realises_receptance(&t, 1e-9);
        for f in [20.0, 100.0, 1000.0, 5000.0] {
            let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
            let (b, a) = (t.rational().numerator(), t.rational().denominator());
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
    fn unstable_or_bad_coefficients_are_rejected() {
        assert!(RationalTrack::new(vec![0.0, 1.0], vec![-1.0, 1.0]).is_err()); // s² − s + 1
        assert!(RationalTrack::new(vec![0.0, 1.0], vec![1.0, -1.0]).is_err());
        assert!(RationalTrack::new(vec![0.0, -1.0], vec![1.0, 1.0]).is_err());
        assert!(RationalTrack::new(vec![1.0], vec![1.0, 1.0]).is_err());
        assert!(RationalTrack::new(vec![], vec![]).is_err());
        assert!(RationalTrack::new(vec![0.0, f64::NAN], vec![1.0, 1.0]).is_err());
        // stable, positive static receptance, but Im H > 0 at low frequency
        assert!(RationalTrack::new(vec![-1.0, 1.0], vec![1.0, 1.0]).is_err());
    }
}
