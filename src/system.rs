//! The linear building blocks shared by wheels and tracks: receptances and state-space models.
//!
//! A wheel or a track at the contact is a single-input single-output linear system: the input is
//! a downward force at the contact (N), the output the downward displacement there (m). In the
//! frequency domain it is described by its point [`Receptance`] `α(ω)` (m/N); in the time domain
//! by a state-space realisation `ẋ = A x + B u`, `y = C x` ([`StateSpace`]), stepped through the
//! allocation-free [`StateSpaceModel::derivative`]. The two descriptions of one model must agree:
//! `C (iωI − A)⁻¹ B = α(ω)`; every model in the crate is tested for it.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// A point receptance: downward displacement per unit downward force at the contact, m/N, for
/// the time dependence `e^{iωt}`.
pub trait Receptance: Send + Sync {
    /// Receptance at circular frequency `omega_rad_per_s` (rad/s), m/N.
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64;

    /// Receptance at frequency `f_hz` (Hz), m/N.
    fn receptance_hz(&self, f_hz: f64) -> Complex64 {
        self.receptance(2.0 * std::f64::consts::PI * f_hz)
    }
}

impl<R: Receptance + ?Sized> Receptance for &R {
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        (**self).receptance(omega_rad_per_s)
    }
}

/// A receptance given by a closure, e.g. a measured or tabulated one.
///
/// ```
/// use wheelrail::system::{FnReceptance, Receptance};
/// use wheelrail::num_complex::Complex64;
/// let spring = FnReceptance(|_w: f64| Complex64::new(1e-9, 0.0));
/// assert_eq!(spring.receptance(100.0).re, 1e-9);
/// ```
pub struct FnReceptance<F>(pub F);

impl<F: Fn(f64) -> Complex64 + Send + Sync> Receptance for FnReceptance<F> {
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        (self.0)(omega_rad_per_s)
    }
}

/// A single-input single-output state-space realisation `ẋ = A x + B u`, `y = C x`.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// State matrix, n × n, 1/s.
    pub a: DMatrix<f64>,
    /// Input vector, n.
    pub b: DVector<f64>,
    /// Output (row) vector, n.
    pub c: DVector<f64>,
}

impl StateSpace {
    /// The transfer function `C (iωI − A)⁻¹ B` at `omega_rad_per_s`. Returns `None` if
    /// `iωI − A` is singular (ω at an undamped pole, or ω = 0 for a free body).
    pub fn transfer(&self, omega_rad_per_s: f64) -> Option<Complex64> {
        let n = self.a.nrows();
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
        Some(
            x.iter()
                .zip(self.c.iter())
                .map(|(x, c)| x * *c)
                .sum::<Complex64>(),
        )
    }

    /// The largest magnitude of the eigenvalues of `A`, rad/s: the fastest time scale of the
    /// model, which bounds the step of an explicit integrator.
    ///
    /// Returns `+∞` if the eigenvalues cannot be computed (non-finite entries).
    pub fn max_eigen_magnitude(&self) -> f64 {
        eigenvalues(&self.a).map_or(f64::INFINITY, |ev| {
            ev.iter().map(|l| l.norm()).fold(0.0, f64::max)
        })
    }
}

/// Eigenvalues of a square matrix through a real Schur decomposition with an iteration cap, so
/// that a pathological matrix gives `None` rather than an endless loop.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<num_complex::Complex64>> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 100_000)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

/// A linear model with a state-space realisation that can be stepped in the time domain.
///
/// Implementations keep no mutable state: the solver owns the state vector and passes it in, so
/// a model can be shared between threads and simulations. `derivative` and `output` are on the
/// hot path and must not allocate.
pub trait StateSpaceModel: Receptance {
    /// Number of states.
    fn state_dim(&self) -> usize;

    /// The realisation `(A, B, C)`; `derivative` and `output` must implement exactly it.
    fn state_space(&self) -> StateSpace;

    /// Writes `ẋ = A x + B u` into `d_state` for the input force `input_n` (N, downward at the
    /// contact). Slices have length [`StateSpaceModel::state_dim`].
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]);

    /// The output `y = C x`: downward displacement at the contact, m.
    fn output(&self, state: &[f64]) -> f64;

    /// The fastest time scale of the model, rad/s (largest eigenvalue magnitude of `A`).
    fn max_rate_rad_per_s(&self) -> f64 {
        self.state_space().max_eigen_magnitude()
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Shared checks: every state-space model must realise its own receptance.
    use super::*;

    /// Checks `C (iωI − A)⁻¹ B = α(ω)` to `rel_tol` on 200 log-spaced frequencies, 10 Hz–10 kHz,
    /// and that `derivative`/`output` implement `(A, B, C)`.
    pub fn assert_realises_receptance<M: StateSpaceModel>(m: &M, rel_tol: f64) {
        let ss = m.state_space();
        let n = m.state_dim();
        assert_eq!(ss.a.nrows(), n);
        for i in 0..200 {
            let f = 10.0 * 1000f64.powf(i as f64 / 199.0);
            let w = 2.0 * std::f64::consts::PI * f;
            let h = ss.transfer(w).expect("regular");
            let a = m.receptance(w);
            assert!(
                (h - a).norm() <= rel_tol * a.norm(),
                "{f} Hz: state space {h} vs receptance {a}"
            );
        }
        // derivative/output against the matrices on a pseudo-random state
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7 + 3) % 11) as f64 * 1e-4 - 4e-4)
            .collect();
        let u = 1234.5;
        let mut dx = vec![0.0; n];
        m.derivative(&x, u, &mut dx);
        let xv = DVector::from_vec(x.clone());
        let expect = &ss.a * &xv + &ss.b * u;
        for i in 0..n {
            let scale = expect.amax().max(1e-300);
            assert!((dx[i] - expect[i]).abs() <= 1e-12 * scale, "state {i}");
        }
        let y = m.output(&x);
        let ey = ss.c.dot(&xv);
        assert!((y - ey).abs() <= 1e-12 * ey.abs().max(1e-300));
    }
}
