//! Time integrators.
//!
//! An [`Integrator`] advances an [`OdeSystem`] `ẏ = f(t, y)` over one output interval. The
//! integrator is the *algorithm*; the system (wheel + track + contact + excitation, assembled by
//! the [`InteractionSolver`](crate::solver::InteractionSolver)) is the *problem*, and the solver
//! is the executor that owns the loop.
//!
//! * [`Rk4`] — classical fixed-step Runge–Kutta, with the internal step chosen from the model's
//!   fastest eigenvalue or fixed by the user (and refused when too coarse);
//! * [`DormandPrince`] — adaptive embedded Runge–Kutta 5(4) with error control, landing on every
//!   output sample and locating the loss and regain of contact (sign changes of the system's
//!   switching function) instead of stepping over them;
//! * [`Exponential`] — exact discretisation of the linear part (wheel and track coupled through
//!   the contact's tangent stiffness), the non-linear remainder of the scalar contact force held
//!   over the step and solved for at its end; stable at any step for a passive model.
//!
//! Both keep their stage vectors in a workspace allocated once per run, so the step loop does not
//! allocate; a workspace may be reused for another run of the same size (the conformance kit
//! checks that a dirty workspace gives the same result). An exact-discretisation integrator can be
//! added without changing the solver: [`OdeSystem::linear_structure`] exposes the linear part and
//! the contact coupling.

mod dopri;
mod exponential;
mod rk4;

pub use dopri::{DopriPlan, DopriWorkspace, DormandPrince, DormandPrinceBuilder};
pub use exponential::{Exponential, ExponentialPlan, ExponentialSpec, ExponentialWorkspace};
pub use rk4::{Rk4, Rk4Plan, Rk4Spec, Rk4Workspace, Substeps};

/// The checks every built-in integrator makes before stepping: a state of the system's size that
/// fits the workspace, and a finite, forward time interval.
#[inline]
pub(crate) fn check_advance<S: OdeSystem>(
    sys: &S,
    t0: f64,
    t1: f64,
    n: usize,
    capacity: usize,
) -> Result<()> {
    // the common case in one branch; the messages only when something is wrong
    if n == capacity && t0.is_finite() && t1.is_finite() && t1 > t0 && n == sys.dim() {
        return Ok(());
    }
    check_advance_slow(sys, t0, t1, n, capacity)
}

#[cold]
#[inline(never)]
fn check_advance_slow<S: OdeSystem>(
    sys: &S,
    t0: f64,
    t1: f64,
    n: usize,
    capacity: usize,
) -> Result<()> {
    crate::error::validate::same_len("y", n, sys.dim())?;
    if n != capacity {
        return Err(Error::input(
            "workspace",
            format!("holds {capacity} states, the system has {n}"),
        ));
    }
    crate::error::validate::finite("t0", t0)?;
    crate::error::validate::finite("t1", t1)?;
    if !(t1 > t0) {
        return Err(Error::param(
            "t1",
            t1,
            format!("must be later than t0 = {t0:e}"),
        ));
    }
    Ok(())
}

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// A system of ordinary differential equations `ẏ = f(t, y)`.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dy` (both of length [`OdeSystem::dim`]). Must not allocate.
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);

    /// A scalar whose sign changes mark a non-smooth event (for the interaction: the contact
    /// compression `d`, whose sign change is a loss or regain of contact). `None` for a smooth
    /// system.
    fn switching(&self, _t: f64, _y: &[f64]) -> Option<f64> {
        None
    }

    /// The fastest time scale of the system near its operating point, rad/s (largest eigenvalue
    /// magnitude of its linearisation). Explicit integrators bound their step with it.
    fn max_rate_rad_per_s(&self) -> f64;

    /// The linear structure `ẏ = A y + b_F F(t, y) + e`, where the only non-linear term is the
    /// scalar contact force `F` acting through `b_F`, if the system has one. Lets an exponential
    /// (exact-discretisation) integrator treat `A` exactly.
    fn linear_structure(&self) -> Option<LinearStructure> {
        None
    }

    /// For a system with a [`LinearStructure`]: the excitation `r(t)` in `d = c·y − r(t)`, m.
    fn excitation_m(&self, _t: f64) -> f64 {
        0.0
    }

    /// For a system with a [`LinearStructure`]: the scalar force `F` for the compression `d` at
    /// time `t`, and its slope `dF/dd` (N, N/m).
    fn contact_force(&self, _t: f64, _compression_m: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// The linear part of a system whose only non-linearity is a scalar force
/// (see [`OdeSystem::linear_structure`]).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearStructure {
    a: DMatrix<f64>,
    force_input: DVector<f64>,
    constant_input: DVector<f64>,
    compression_output: DVector<f64>,
    operating_point: (f64, f64, f64),
}

impl LinearStructure {
    /// The structure `ẏ = A y + b_F F + e` with the compression `d = c·y − r(t)`: `a` is `A`
    /// (n × n), `force_input` is `b_F`, `constant_input` is `e`, `compression_output` is `c`
    /// (each of length n). A user's [`OdeSystem`] that returns it from
    /// [`OdeSystem::linear_structure`] should also implement [`OdeSystem::excitation_m`] and
    /// [`OdeSystem::contact_force`].
    ///
    /// # Errors
    /// A matrix that is not square, vectors of another length, non-finite entries.
    pub fn new(
        a: DMatrix<f64>,
        force_input: DVector<f64>,
        constant_input: DVector<f64>,
        compression_output: DVector<f64>,
    ) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(Error::input(
                "a",
                format!("is {} × {}, not square", n, a.ncols()),
            ));
        }
        crate::error::validate::same_len("force_input", force_input.len(), n)?;
        crate::error::validate::same_len("constant_input", constant_input.len(), n)?;
        crate::error::validate::same_len("compression_output", compression_output.len(), n)?;
        crate::error::validate::finite_slice("a", a.as_slice())?;
        crate::error::validate::finite_slice("force_input", force_input.as_slice())?;
        crate::error::validate::finite_slice("constant_input", constant_input.as_slice())?;
        crate::error::validate::finite_slice("compression_output", compression_output.as_slice())?;
        Ok(Self {
            a,
            force_input,
            constant_input,
            compression_output,
            operating_point: (0.0, 0.0, 0.0),
        })
    }

    /// The same structure with the operating point of its force: the tangent stiffness `k₀`
    /// (N/m, ≥ 0) at the compression `d₀` (m) where the force is `F₀` (N).
    ///
    /// # Errors
    /// Non-finite values or a negative stiffness.
    pub fn with_operating_point(mut self, k0: f64, d0: f64, f0: f64) -> Result<Self> {
        crate::error::validate::non_negative("k0", k0)?;
        crate::error::validate::finite("d0", d0)?;
        crate::error::validate::finite("f0", f0)?;
        self.operating_point = (k0, d0, f0);
        Ok(self)
    }

    /// The operating point `(k₀, d₀, F₀)`: the force's tangent stiffness (N/m) at the compression
    /// `d₀` (m) where it carries `F₀` (N); zeros when the system has none.
    pub fn operating_point(&self) -> (f64, f64, f64) {
        self.operating_point
    }
    /// State matrix of the uncoupled linear parts.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }
    /// Input vector of the scalar force `F` (rail driven by `+F`, wheel by `−F`).
    pub fn force_input(&self) -> &DVector<f64> {
        &self.force_input
    }
    /// Constant input (the preload acting on the wheel).
    pub fn constant_input(&self) -> &DVector<f64> {
        &self.constant_input
    }
    /// Output row giving the compression without the excitation: `d = c·y − r(t)`.
    pub fn compression_output(&self) -> &DVector<f64> {
        &self.compression_output
    }
}

/// Counters of one integration run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StepStats {
    /// Accepted internal steps.
    pub accepted_steps: u64,
    /// Rejected trial steps (adaptive integrators).
    pub rejected_steps: u64,
    /// Evaluations of the right-hand side.
    pub rhs_evaluations: u64,
    /// Steps shortened to land on a sign change of the switching function.
    pub events_located: u64,
}

/// A time-stepping algorithm.
///
/// ```
/// use wheelrail::integrate::{Integrator, OdeSystem, Rk4};
/// /// ẏ = −y
/// struct Decay;
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize { 1 }
///     fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = -y[0]; }
///     fn max_rate_rad_per_s(&self) -> f64 { 1.0 }
/// }
/// let rk4 = Rk4::default();
/// let mut ws = rk4.workspace(1);
/// let mut y = [1.0];
/// let plan = rk4.plan(&Decay, 0.01)?;
/// for i in 0..100 {
///     rk4.advance(&Decay, &plan, i as f64 * 0.01, (i + 1) as f64 * 0.01, &mut y, &mut ws)?;
/// }
/// assert!((y[0] - (-1.0f64).exp()).abs() < 1e-9);
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub trait Integrator: Send + Sync {
    /// Scratch space for one run, allocated once.
    type Workspace: Send;
    /// What the integrator decided before the run (e.g. the internal step).
    type Plan: Clone + Send + Sync + std::fmt::Debug;

    /// A workspace for a system of `dim` states.
    fn workspace(&self, dim: usize) -> Self::Workspace;

    /// Checks the settings against the system for output steps of `output_step_s` and returns
    /// the plan.
    ///
    /// # Errors
    /// [`Error::StepTooCoarse`] when a fixed step cannot resolve
    /// the system's fastest time scale; more substeps than
    /// [`MAX_SUBSTEPS`](crate::limits::MAX_SUBSTEPS); invalid settings.
    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<Self::Plan>;

    /// Internal steps per output interval if the plan fixes them (used to bound a run's total
    /// work before it starts).
    fn steps_per_output(&self, _plan: &Self::Plan) -> Option<u64> {
        None
    }

    /// If this integrator is the classical RK4 method, its plan (`None` by default). The
    /// [`InteractionSolver`](crate::solver::InteractionSolver) then steps models that have a
    /// [`FixedForm`](crate::system::FixedForm) in its fixed-size loop of the same method, with
    /// bit-identical results, without calling this integrator's `advance`. An integrator (or a
    /// wrapper) may return a plan only if its `advance` is exactly [`Rk4`]'s with it; one that
    /// does anything else in `advance` (logs, counts, changes the method) must keep `None`.
    fn classical_rk4(&self, _plan: &Self::Plan) -> Option<Rk4Plan> {
        None
    }

    /// Advances `y` from `t0` to `t1` (one output interval), in place.
    ///
    /// # Errors
    /// A non-finite state ([`Error::Diverged`]); for adaptive
    /// integrators a step-size collapse.
    fn advance<S: OdeSystem>(
        &self,
        system: &S,
        plan: &Self::Plan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut Self::Workspace,
    ) -> Result<()>;

    /// Counters accumulated in a workspace.
    fn stats(&self, ws: &Self::Workspace) -> StepStats;

    /// Clears a workspace's counters and memory (e.g. an adaptive step size) for a new run.
    fn reset(&self, ws: &mut Self::Workspace);
}

impl<I: Integrator + ?Sized> Integrator for &I {
    type Workspace = I::Workspace;
    type Plan = I::Plan;
    fn workspace(&self, dim: usize) -> Self::Workspace {
        (**self).workspace(dim)
    }
    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<Self::Plan> {
        (**self).plan(system, output_step_s)
    }
    fn steps_per_output(&self, plan: &Self::Plan) -> Option<u64> {
        (**self).steps_per_output(plan)
    }
    fn classical_rk4(&self, plan: &Self::Plan) -> Option<Rk4Plan> {
        (**self).classical_rk4(plan)
    }
    fn advance<S: OdeSystem>(
        &self,
        system: &S,
        plan: &Self::Plan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut Self::Workspace,
    ) -> Result<()> {
        (**self).advance(system, plan, t0, t1, y, ws)
    }
    fn stats(&self, ws: &Self::Workspace) -> StepStats {
        (**self).stats(ws)
    }
    fn reset(&self, ws: &mut Self::Workspace) {
        (**self).reset(ws)
    }
}
