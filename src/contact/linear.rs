//! The linearised contact spring (paper eq. 2).

use super::{ContactLaw, Hertz};
use crate::error::{validate, Error, Result};

/// The contact spring linearised about a preload: `F = W + k_H (d − d0)` (paper eq. 2). The force
/// may become negative (tension): this is the contact of the linear frequency-domain model.
///
/// ```
/// use wheelrail::contact::{ContactLaw, Hertz, LinearContact};
/// let h = Hertz::new(9.41e10).unwrap();
/// let lin = LinearContact::about(&h, 100e3).unwrap();
/// let d0 = lin.nominal_compression_m();
/// assert!((lin.force(d0) - 100e3).abs() < 1e-6);
/// assert!(lin.force(0.0) < 0.0); // the linear spring can pull
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LinearContact {
    preload_n: f64,
    stiffness_n_per_m: f64,
    nominal_compression_m: f64,
}

impl LinearContact {
    /// From a preload `W` (N), a stiffness `k_H` (N/m) and the nominal compression `d0` (m).
    ///
    /// # Errors
    /// Non-positive or non-finite values.
    pub fn new(preload_n: f64, stiffness_n_per_m: f64, nominal_compression_m: f64) -> Result<Self> {
        Ok(Self {
            preload_n: validate::positive("preload_n", preload_n)?,
            stiffness_n_per_m: validate::positive("stiffness_n_per_m", stiffness_n_per_m)?,
            nominal_compression_m: validate::positive(
                "nominal_compression_m",
                nominal_compression_m,
            )?,
        })
    }

    /// The linearisation of a Hertzian spring about `preload_n`.
    ///
    /// # Errors
    /// Non-positive preload.
    pub fn about(hertz: &Hertz, preload_n: f64) -> Result<Self> {
        let d0 = hertz.static_compression(preload_n)?;
        Self::new(preload_n, hertz.stiffness(d0), d0)
    }

    /// The preload `W`, N.
    pub fn preload_n(&self) -> f64 {
        self.preload_n
    }

    /// The stiffness `k_H`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.stiffness_n_per_m
    }

    /// The nominal compression `d0`, m.
    pub fn nominal_compression_m(&self) -> f64 {
        self.nominal_compression_m
    }

    /// The contact receptance `α_c = 1/k_H`, m/N.
    pub fn receptance_m_per_n(&self) -> f64 {
        1.0 / self.stiffness_n_per_m
    }
}

impl ContactLaw for LinearContact {
    #[inline]
    fn force(&self, compression_m: f64) -> f64 {
        self.preload_n + self.stiffness_n_per_m * (compression_m - self.nominal_compression_m)
    }

    #[inline]
    fn stiffness(&self, _compression_m: f64) -> f64 {
        self.stiffness_n_per_m
    }

    fn static_compression(&self, preload_n: f64) -> Result<f64> {
        validate::positive("preload_n", preload_n)?;
        if (preload_n / self.preload_n - 1.0).abs() > 1e-9 {
            return Err(Error::InvalidParameter {
                name: "preload_n",
                value: preload_n,
                reason: "differs from the preload this linear contact was built about",
            });
        }
        Ok(self.nominal_compression_m)
    }

    fn can_separate(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linearisation_is_tangent_to_hertz() {
        let h = Hertz::new(9.41e10).unwrap();
        for w in [10e3, 50e3, 100e3] {
            let lin = LinearContact::about(&h, w).unwrap();
            let d0 = lin.nominal_compression_m();
            // k_H = 1.5 C_H^(2/3) W^(1/3)
            let k = 1.5 * 9.41e10f64.powf(2.0 / 3.0) * w.cbrt();
            assert!((lin.stiffness_n_per_m() / k - 1.0).abs() < 1e-12);
            // second-order agreement near d0
            let dd = 1e-3 * d0;
            let err = (lin.force(d0 + dd) - h.force(d0 + dd)).abs();
            assert!(err < 1e-5 * w, "{err}");
            // the paper's Fig. 2 ratio: F_nl/W = (1+ε)^1.5, F_lin/W = 1 + 1.5ε
            let eps = -0.5;
            let d = d0 * (1.0 + eps);
            assert!((h.force(d) / w - (1.0f64 + eps).powf(1.5)).abs() < 1e-12);
            assert!((lin.force(d) / w - (1.0 + 1.5 * eps)).abs() < 1e-12);
        }
        let lin = LinearContact::about(&h, 50e3).unwrap();
        assert!(lin.static_compression(60e3).is_err());
        assert!(LinearContact::new(1.0, -1.0, 1.0).is_err());
    }
}
