//! The linearised contact spring (paper eq. 2).

use super::ContactLaw;
use crate::error::{validate, Error, Result};

/// An affine contact spring `F = k (d − d_u)`: the contact of the linear frequency-domain model.
/// The force may become negative (tension) and the contact never opens.
///
/// [`ContactLaw::linearised`] gives the tangent of any law at a preload `W` (paper eq. 2):
/// `k = k_H = F'(d0)`, `d_u = d0 − W/k_H`, so that `F = W + k_H (d − d0)`. The law itself does not
/// store the preload — a run's preload is set once, in its
/// [`RunSettings`](crate::solver::RunSettings) — so a linear contact loaded by another preload
/// `W'` sits at `d_u + W'/k`, on the same straight line.
///
/// ```
/// use wheelrail::contact::{ContactLaw, Hertz};
/// let h = Hertz::new(9.41e10)?;
/// let lin = h.linearised(100e3)?;
/// let d0 = h.static_compression(100e3)?;
/// assert!((lin.force(d0) - 100e3).abs() < 1e-6);
/// assert!((lin.stiffness_n_per_m() - h.linear_stiffness(100e3)?).abs() < 1e-3);
/// assert!(lin.force(0.0) < 0.0); // the linear spring can pull
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearContact {
    stiffness_n_per_m: f64,
    unloaded_compression_m: f64,
}

impl LinearContact {
    /// A spring of stiffness `stiffness_n_per_m` (N/m) whose force vanishes at the compression
    /// `unloaded_compression_m` (m).
    ///
    /// # Errors
    /// A stiffness outside [`STIFFNESS_N_PER_M`](crate::limits::STIFFNESS_N_PER_M); an offset
    /// beyond ±[`MAX_DISPLACEMENT_M`](crate::limits::MAX_DISPLACEMENT_M).
    pub fn new(stiffness_n_per_m: f64, unloaded_compression_m: f64) -> Result<Self> {
        Ok(Self {
            stiffness_n_per_m: validate::in_limits(
                "stiffness_n_per_m",
                stiffness_n_per_m,
                &crate::limits::STIFFNESS_N_PER_M,
            )?,
            unloaded_compression_m: validate::in_range(
                "unloaded_compression_m",
                unloaded_compression_m,
                -crate::limits::MAX_DISPLACEMENT_M,
                crate::limits::MAX_DISPLACEMENT_M,
            )?,
        })
    }

    /// The stiffness `k`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.stiffness_n_per_m
    }

    /// The compression at which the force vanishes, `d_u`, m.
    pub fn unloaded_compression_m(&self) -> f64 {
        self.unloaded_compression_m
    }

    /// The contact receptance `α_c = 1/k`, m/N.
    pub fn receptance_m_per_n(&self) -> f64 {
        1.0 / self.stiffness_n_per_m
    }
}

impl ContactLaw for LinearContact {
    #[inline]
    fn force(&self, compression_m: f64) -> f64 {
        self.stiffness_n_per_m * (compression_m - self.unloaded_compression_m)
    }

    #[inline]
    fn stiffness(&self, _compression_m: f64) -> f64 {
        self.stiffness_n_per_m
    }

    fn static_compression(&self, preload_n: f64) -> Result<f64> {
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let d = self.unloaded_compression_m + preload_n / self.stiffness_n_per_m;
        if !d.is_finite() {
            return Err(Error::param(
                "preload_n",
                preload_n,
                "gives a non-finite compression for this stiffness",
            ));
        }
        crate::contact::check_static_compression(preload_n, d)
    }

    fn can_separate(&self) -> bool {
        false
    }

    fn linearised(&self, _preload_n: f64) -> Result<LinearContact> {
        Ok(*self)
    }
}

/// The serialised form of a [`LinearContact`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LinearContactSpec {
    /// `k`, N/m.
    pub stiffness_n_per_m: f64,
    /// `d_u`, m.
    pub unloaded_compression_m: f64,
}

impl TryFrom<LinearContactSpec> for LinearContact {
    type Error = Error;
    fn try_from(s: LinearContactSpec) -> Result<Self> {
        LinearContact::new(s.stiffness_n_per_m, s.unloaded_compression_m)
    }
}

impl From<LinearContact> for LinearContactSpec {
    fn from(c: LinearContact) -> Self {
        LinearContactSpec {
            stiffness_n_per_m: c.stiffness_n_per_m,
            unloaded_compression_m: c.unloaded_compression_m,
        }
    }
}

serde_via!(LinearContact, LinearContactSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Hertz;

    #[test]
    fn linearisation_is_tangent_to_hertz() {
        let h = Hertz::new(9.41e10).unwrap();
        for w in [10e3, 50e3, 100e3] {
            let lin = h.linearised(w).unwrap();
            let d0 = h.static_compression(w).unwrap();
            assert!((lin.static_compression(w).unwrap() / d0 - 1.0).abs() < 1e-12);
            // k_H = 1.5 C_H^(2/3) W^(1/3)
            let k = 1.5 * 9.41e10f64.powf(2.0 / 3.0) * w.cbrt();
            assert!((lin.stiffness_n_per_m() / k - 1.0).abs() < 1e-12);
            // for Hertz, d_u = d0/3 (W = (2/3) k_H d0)
            assert!((lin.unloaded_compression_m() / (d0 / 3.0) - 1.0).abs() < 1e-9);
            let dd = 1e-3 * d0;
            assert!((lin.force(d0 + dd) - h.force(d0 + dd)).abs() < 1e-5 * w);
            // the paper's Fig. 2 ratio: F_nl/W = (1+ε)^1.5, F_lin/W = 1 + 1.5ε
            let eps = -0.5;
            let d = d0 * (1.0 + eps);
            assert!((h.force(d) / w - (1.0f64 + eps).powf(1.5)).abs() < 1e-12);
            assert!((lin.force(d) / w - (1.0 + 1.5 * eps)).abs() < 1e-9);
        }
        assert!(LinearContact::new(-1.0, 0.0).is_err());
        assert!(LinearContact::new(1.0, f64::NAN).is_err());
    }
}
