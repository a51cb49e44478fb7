//! A checked single-input single-output state-space realisation.

use crate::error::{validate, Error, Result};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A single-input single-output state-space realisation `ẋ = A x + B u`, `y = C x`.
///
/// The constructor checks that `A` is square, that `B` and `C` have as many entries as `A` has
/// rows, and that every entry is finite, so the other methods cannot index out of bounds.
///
/// ```
/// use wheelrail::nalgebra::{dmatrix, dvector};
/// use wheelrail::system::StateSpace;
/// // a 600 kg mass: ẍ = u/M
/// let ss = StateSpace::new(dmatrix![0.0, 1.0; 0.0, 0.0], dvector![0.0, 1.0 / 600.0], dvector![1.0, 0.0]).unwrap();
/// let h = ss.transfer(100.0).unwrap();
/// assert!((h.re + 1.0 / (600.0 * 100.0 * 100.0)).abs() < 1e-18);
/// assert!(StateSpace::new(dmatrix![0.0, 1.0], dvector![0.0], dvector![1.0]).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DVector<f64>,
}

impl StateSpace {
    /// From the state matrix `a` (n × n, 1/s), the input vector `b` and the output vector `c`
    /// (n entries each).
    ///
    /// # Errors
    /// An empty or non-square `a`, `b` or `c` of the wrong length, non-finite entries, or more
    /// than [`MAX_STATES`](crate::limits::MAX_STATES) states.
    pub fn new(a: DMatrix<f64>, b: DVector<f64>, c: DVector<f64>) -> Result<Self> {
        let n = a.nrows();
        if n == 0 {
            return Err(Error::input("a", "must have at least one state"));
        }
        crate::limits::check("a", n, crate::limits::MAX_STATES, "states")?;
        validate::same_len("a (columns)", a.ncols(), n)?;
        validate::same_len("b", b.len(), n)?;
        validate::same_len("c", c.len(), n)?;
        for (name, v) in [
            ("a", a.as_slice()),
            ("b", b.as_slice()),
            ("c", c.as_slice()),
        ] {
            validate::finite_slice(name, v)?;
        }
        Ok(Self { a, b, c })
    }

    /// Number of states.
    pub fn dim(&self) -> usize {
        self.a.nrows()
    }

    /// The state matrix `A`, 1/s.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// The input vector `B`.
    pub fn b(&self) -> &DVector<f64> {
        &self.b
    }

    /// The output vector `C`.
    pub fn c(&self) -> &DVector<f64> {
        &self.c
    }

    /// The transfer function `C (iωI − A)⁻¹ B` at `omega_rad_per_s`. Returns `None` if
    /// `iωI − A` is singular (ω at an undamped pole, or ω = 0 for a free body) or `omega` is not
    /// finite.
    pub fn transfer(&self, omega_rad_per_s: f64) -> Option<Complex64> {
        if !omega_rad_per_s.is_finite() {
            return None;
        }
        let n = self.dim();
        let m = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            let d = if i == j {
                Complex64::new(0.0, omega_rad_per_s)
            } else {
                Complex64::new(0.0, 0.0)
            };
            d - self.a[(i, j)]
        });
        let b = DVector::<Complex64>::from_fn(n, |i, _| Complex64::new(self.b[i], 0.0));
        let x = m.lu().solve(&b)?;
        let h: Complex64 = x.iter().zip(self.c.iter()).map(|(x, c)| x * *c).sum();
        (h.re.is_finite() && h.im.is_finite()).then_some(h)
    }

    /// The largest magnitude of the eigenvalues of `A`, rad/s: the fastest time scale of the
    /// model, which bounds the step of an explicit integrator.
    ///
    /// # Errors
    /// The eigenvalues could not be computed.
    pub fn max_eigen_magnitude(&self) -> Result<f64> {
        max_eigen_magnitude(&self.a)
    }
}

/// The largest eigenvalue magnitude of a square matrix, rad/s.
pub(crate) fn max_eigen_magnitude(a: &DMatrix<f64>) -> Result<f64> {
    eigenvalues(a)
        .map(|ev| ev.iter().map(|l| l.norm()).fold(0.0, f64::max))
        .filter(|r| r.is_finite())
        .ok_or_else(|| {
            Error::input(
                "model",
                "the eigenvalues of its state matrix could not be computed",
            )
        })
}

/// Eigenvalues of a square matrix through a real Schur decomposition with an iteration cap, so
/// that a pathological matrix gives `None` rather than an endless loop.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex64>> {
    if a.nrows() != a.ncols() || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if a.nrows() == 0 {
        return Some(Vec::new());
    }
    // balancing (a diagonal similarity) leaves the eigenvalues unchanged and lets the QR
    // iteration converge on the badly scaled matrices of coupled models
    // scaled by a power of two to a largest entry near 1 (the eigenvalues scale with it,
    // exactly), so that the QR iteration neither overflows nor underflows
    let mut m = balanced(a);
    let peak = m.amax();
    if peak == 0.0 {
        return Some(vec![Complex64::new(0.0, 0.0); a.nrows()]);
    }
    let e = peak.log2().round().clamp(-1000.0, 1000.0) as i32;
    m.scale_mut(2f64.powi(-e));
    let scale = 2f64.powi(e);
    nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 100_000)
        .map(|s| s.complex_eigenvalues().iter().map(|l| l * scale).collect())
}

/// A diagonal similarity `D⁻¹ A D` with power-of-two `D` (exact, eigenvalues unchanged) that
/// equalises the off-diagonal row and column 1-norms (Parlett–Reinsch), with a bounded number
/// of sweeps. Unlike nalgebra's `balance_parlett_reinsch` it cannot loop forever when a norm
/// overflows; a balancing that would overflow an entry is not applied.
fn balanced(a: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut m = a.clone();
    for _ in 0..64 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r, mut c_max, mut r_max) = (0.0, 0.0, 0.0f64, 0.0f64);
            for j in (0..n).filter(|&j| j != i) {
                c += m[(j, i)].abs();
                r += m[(i, j)].abs();
                c_max = c_max.max(m[(j, i)].abs());
                r_max = r_max.max(m[(i, j)].abs());
            }
            if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
                continue;
            }
            let e = (0.5 * (r.log2() - c.log2())).round().clamp(-256.0, 256.0) as i32;
            if e == 0 {
                continue;
            }
            let f = 2f64.powi(e);
            if c * f + r / f < 0.95 * (c + r) && (c_max * f).is_finite() && (r_max / f).is_finite()
            {
                // the diagonal entry is unchanged: scaled by f and back
                let d = m[(i, i)];
                m.column_mut(i).scale_mut(f);
                m.row_mut(i).scale_mut(1.0 / f);
                m[(i, i)] = d;
                converged = false;
            }
        }
        if converged {
            break;
        }
    }
    m
}

/// An upper bound on the spectral radius: the largest absolute row sum of the balanced matrix.
/// The largest eigenvalue magnitude of a coupled model's state matrix, or where the QR
/// iteration cannot converge (e.g. many repeated, overdamped modes: a defective matrix) a norm
/// bound on it, which only costs an explicit integrator substeps.
///
/// # Errors
/// A matrix whose bound is not finite (named `wheel`, the model part that is usually at fault).
pub(crate) fn coupled_max_rate(a: &DMatrix<f64>) -> crate::error::Result<f64> {
    max_eigen_magnitude(a).or_else(|_| {
        let b = spectral_radius_bound(a);
        if b.is_finite() {
            Ok(b)
        } else {
            Err(crate::error::Error::input(
                "wheel",
                "the coupled model's state matrix is not finite",
            ))
        }
    })
}

pub(crate) fn spectral_radius_bound(a: &DMatrix<f64>) -> f64 {
    balanced(a)
        .row_iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{dmatrix, dvector};

    /// Norms that overflow (nalgebra's balancing loops forever on these) and a badly scaled
    /// oscillator whose eigenvalues are known: `±1e200` and `−ζω ± iω√(1−ζ²)` with `ω = 1`.
    #[test]
    fn balancing_survives_overflowing_norms() {
        let big = StateSpace::new(
            dmatrix![0.0, 1e200; 1e200, 0.0],
            dvector![1.0, 0.0],
            dvector![1.0, 0.0],
        )
        .unwrap();
        let r = big.max_eigen_magnitude().unwrap();
        assert!((r / 1e200 - 1.0).abs() < 1e-12, "{r:e}");
        let zeta = 0.01;
        let scaled = dmatrix![0.0, 1e150; -1e-150, -2.0 * zeta];
        let ev = eigenvalues(&scaled).unwrap();
        for l in ev {
            assert!(
                (l.norm() - 1.0).abs() < 1e-12 && (l.re + zeta).abs() < 1e-12,
                "{l}"
            );
        }
        assert!(spectral_radius_bound(&scaled) >= 1.0);
    }

    #[test]
    fn shapes_and_values_are_checked() {
        let ok = StateSpace::new(dmatrix![-1.0], dvector![1.0], dvector![1.0]).unwrap();
        assert!((ok.transfer(0.0).unwrap().re - 1.0).abs() < 1e-15);
        assert_eq!(ok.max_eigen_magnitude().unwrap(), 1.0);
        assert!(ok.transfer(f64::NAN).is_none());
        assert!(StateSpace::new(DMatrix::zeros(0, 0), dvector![], dvector![]).is_err());
        assert!(StateSpace::new(dmatrix![-1.0], dvector![1.0, 2.0], dvector![1.0]).is_err());
        assert!(StateSpace::new(dmatrix![-1.0], dvector![1.0], dvector![f64::NAN]).is_err());
        // a free mass at ω = 0 is singular
        let mass = StateSpace::new(
            dmatrix![0.0, 1.0; 0.0, 0.0],
            dvector![0.0, 1.0],
            dvector![1.0, 0.0],
        )
        .unwrap();
        assert!(mass.transfer(0.0).is_none());
    }
}
