//! The linear building blocks shared by wheels and tracks: receptances and state-space models.
//!
//! A wheel or a track at the contact is a single-input single-output linear system: the input is
//! a downward force at the contact (N), the output the downward displacement there (m). In the
//! frequency domain it is described by its point [`Receptance`] `α(ω)` (m/N); in the time domain
//! by a state-space realisation `ẋ = A x + B u`, `y = C x` ([`StateSpace`]), stepped through the
//! allocation-free [`StateSpaceModel::derivative`]. The two descriptions of one model must agree:
//! `C (iωI − A)⁻¹ B = α(ω)`; every model in the crate is tested for it (and the conformance kit
//! of the `testing` feature tests models written outside the crate).
//!
//! [`Rational`] is a strictly proper rational receptance of any order (the paper's eq. 4): the
//! form a rational fit produces and a [`RationalTrack`](crate::track::RationalTrack) runs.

mod fixed;
pub(crate) mod poly;
mod rational;
mod state_space;

pub use fixed::FixedForm;
pub(crate) use fixed::{states, states_mut, Form, MassSpring, Part, Rigid};
pub use rational::{FrequencyInterval, Passivity, Rational};
pub use state_space::StateSpace;
pub(crate) use state_space::{coupled_max_rate, eigenvalues};

use crate::error::Result;
use num_complex::Complex64;

/// A point receptance: downward displacement per unit downward force at the contact, m/N, for
/// the time dependence `e^{iωt}`.
///
/// Implementations define it for every finite `ω ≥ 0`; at `ω = 0` a model that is free to move
/// (a wheel's rigid-body mode) returns an infinite value, and `receptance(−ω)` is the complex
/// conjugate of `receptance(ω)` for every real model. The checked entry points of the crate
/// ([`LinearCoupling`](crate::linear::LinearCoupling), fits, studies) refuse non-finite
/// frequencies and non-finite receptance values with an error.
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

/// A linear model with a state-space realisation that can be stepped in the time domain.
///
/// Implementations keep no mutable state: the solver owns the state vector and passes it in, so
/// a model can be shared between threads and simulations. `derivative` and `output` are on the
/// hot path and must not allocate; the solver calls them with slices of exactly
/// [`StateSpaceModel::state_dim`] entries.
pub trait StateSpaceModel: Receptance {
    /// Number of states.
    fn state_dim(&self) -> usize;

    /// The realisation `(A, B, C)`; `derivative` and `output` must implement exactly it.
    ///
    /// # Errors
    /// A realisation that cannot be built (see [`StateSpace::new`]).
    fn state_space(&self) -> Result<StateSpace>;

    /// Writes `ẋ = A x + B u` into `d_state` for the input force `input_n` (N, downward at the
    /// contact). The slices hold [`state_dim`](Self::state_dim) states; entries beyond are
    /// neither read nor written.
    ///
    /// # Panics
    /// The crate's models panic on a slice shorter than `state_dim()`, as an index out of range
    /// does.
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]);

    /// The output `y = C x`: downward displacement at the contact, m.
    ///
    /// # Panics
    /// As [`derivative`](Self::derivative), on a slice shorter than `state_dim()`.
    fn output(&self, state: &[f64]) -> f64;

    /// The model's equations in a fixed-size form that the solver's specialised RK4 loop
    /// evaluates inline, or `None` (the default) for the generic loop over `derivative` and
    /// `output`. Both loops give bit-identical results: a fixed form repeats the model's own
    /// arithmetic, operation for operation. [`FixedForm`] is opaque, so only the crate's own
    /// models have one.
    ///
    /// The solver uses the form *instead of* the model's methods. A wrapper may forward
    /// `fixed_form` only if it forwards the equations unchanged (`derivative`, `output`, and
    /// for a track `derivative_at`, `output_at` and `contact_compliance_at`); a wrapper that
    /// changes them (adds damping, a time-varying output, …) must keep the default `None`, or
    /// its changes are silently not simulated.
    fn fixed_form(&self) -> Option<FixedForm> {
        None
    }

    /// The work of one [`derivative`](Self::derivative) with its [`output`](Self::output), in
    /// units of one state's share of a sparse derivative (a few floating-point operations); the
    /// default is [`state_dim`](Self::state_dim). The time-domain runs pace their observer
    /// calls by it, so a model whose states couple densely (the
    /// [`MovingLoadRail`](crate::track::MovingLoadRail)'s modes through its sleepers) is still
    /// reported on, and cancelled, every few milliseconds. It changes no result.
    fn derivative_work(&self) -> u64 {
        self.state_dim() as u64
    }
}

impl<M: StateSpaceModel + ?Sized> StateSpaceModel for &M {
    #[inline]
    fn state_dim(&self) -> usize {
        (**self).state_dim()
    }
    fn state_space(&self) -> Result<StateSpace> {
        (**self).state_space()
    }
    #[inline]
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]) {
        (**self).derivative(state, input_n, d_state)
    }
    #[inline]
    fn output(&self, state: &[f64]) -> f64 {
        (**self).output(state)
    }
    fn fixed_form(&self) -> Option<FixedForm> {
        (**self).fixed_form()
    }
    fn derivative_work(&self) -> u64 {
        (**self).derivative_work()
    }
}

#[cfg(test)]
pub(crate) mod testing {
    //! Shared checks: every state-space model must realise its own receptance.
    use super::*;
    use nalgebra::DVector;

    /// Checks `C (iωI − A)⁻¹ B = α(ω)` to `rel_tol` on 200 log-spaced frequencies, 10 Hz–10 kHz,
    /// and that `derivative`/`output` implement `(A, B, C)`.
    pub fn assert_realises_receptance<M: StateSpaceModel>(m: &M, rel_tol: f64) {
        let ss = m.state_space().unwrap();
        let n = m.state_dim();
        assert_eq!(ss.dim(), n);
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
        let x: Vec<f64> = (0..n)
            .map(|i| ((i * 7 + 3) % 11) as f64 * 1e-4 - 4e-4)
            .collect();
        let u = 1234.5;
        let mut dx = vec![0.0; n];
        m.derivative(&x, u, &mut dx);
        let xv = DVector::from_vec(x.clone());
        let expect = ss.a() * &xv + ss.b() * u;
        for i in 0..n {
            let scale = expect.amax().max(1e-300);
            assert!((dx[i] - expect[i]).abs() <= 1e-12 * scale, "state {i}");
        }
        let y = m.output(&x);
        let ey = ss.c().dot(&xv);
        assert!((y - ey).abs() <= 1e-12 * ey.abs().max(1e-300));
    }
}
