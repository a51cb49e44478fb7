//! Enum dispatch over the crate's models: [`AnyWheel`], [`AnyTrack`], [`AnyContact`],
//! [`AnyIntegrator`] and [`AnyExcitation`] implement the model traits by `match`, so that a model
//! chosen at run time (from a configuration file, a command line) enters the generic, monomorphised
//! solver once, at the boundary. With the `serde` feature their serialised forms *are* the
//! configuration file format: an externally tagged object, e.g. `{"rigid": {"mass_kg": 600}}`.
//!
//! Adding a wheel model to the configuration files is one new file (the model, implementing
//! [`WheelModel`]) and one line in the list of [`AnyWheel`]'s variants below; the same holds for
//! tracks and contact laws.
//!
//! ```
//! use wheelrail::config::{AnyContact, AnyIntegrator, AnyWheel, AnyTrack};
//! use wheelrail::excitation::Sinusoid;
//! use wheelrail::solver::{InteractionSolver, RunSettings};
//! use wheelrail::{presets, wheel::MassSpringWheel};
//! let solver = InteractionSolver::new(
//!     AnyWheel::from(MassSpringWheel::default()),
//!     AnyTrack::from(presets::standard_track_fit()),
//!     AnyContact::from(presets::hertz()),
//!     AnyIntegrator::default(),
//! );
//! let s = RunSettings::builder().preload_n(100e3).sample_rate_hz(102_400.0).duration_s(0.01).build()?;
//! let run = solver.run(&Sinusoid::new(1e-6, 1000.0)?, &s)?;
//! assert!(run.peak_force_n() > 100e3);
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::contact::{ContactLaw, Hertz, LinearContact};
use crate::error::{Error, Result};
use crate::excitation::{Excitation, ProfileAtSpeed, Sinusoid, Smooth};
use crate::integrate::{
    DopriPlan, DopriWorkspace, DormandPrince, Exponential, ExponentialPlan, ExponentialWorkspace,
    Integrator, OdeSystem, Rk4, Rk4Plan, Rk4Workspace, StepStats,
};
use crate::roughness::RoughnessHistory;
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use crate::track::{RationalTrack, TrackModel};
use crate::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelModel};
use num_complex::Complex64;

/// An enum over model types, with `From` for each and the linear-system traits by dispatch.
macro_rules! any_linear_model {
    ($(#[$m:meta])* $name:ident { $( $(#[$vm:meta])* $variant:ident($ty:ty), )* }) => {
        $(#[$m])*
        #[derive(Debug, Clone, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
        #[non_exhaustive]
        pub enum $name {
            $( $(#[$vm])* $variant($ty), )*
        }
        $(
            impl From<$ty> for $name {
                fn from(m: $ty) -> Self {
                    $name::$variant(m)
                }
            }
        )*
        impl Receptance for $name {
            fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
                match self { $( $name::$variant(m) => m.receptance(omega_rad_per_s), )* }
            }
        }
        impl StateSpaceModel for $name {
            fn state_dim(&self) -> usize {
                match self { $( $name::$variant(m) => m.state_dim(), )* }
            }
            fn state_space(&self) -> Result<StateSpace> {
                match self { $( $name::$variant(m) => m.state_space(), )* }
            }
            #[inline]
            fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]) {
                match self { $( $name::$variant(m) => m.derivative(state, input_n, d_state), )* }
            }
            #[inline]
            fn output(&self, state: &[f64]) -> f64 {
                match self { $( $name::$variant(m) => m.output(state), )* }
            }
            fn fixed_form(&self) -> Option<crate::system::FixedForm> {
                match self { $( $name::$variant(m) => m.fixed_form(), )* }
            }
            fn derivative_work(&self) -> u64 {
                match self { $( $name::$variant(m) => m.derivative_work(), )* }
            }
        }
    };
}

macro_rules! any_wheel {
    ($($(#[$vm:meta])* $variant:ident($ty:ty),)*) => {
        any_linear_model! {
            /// Any of the crate's wheel models (configuration form: `{"rigid": {…}}`,
            /// `{"mass_spring": {…}}`, `{"modal": {…}}`).
            AnyWheel { $($(#[$vm])* $variant($ty),)* }
        }
        impl WheelModel for AnyWheel {
            fn rest_state(&self, x: f64, state: &mut [f64]) {
                match self { $( AnyWheel::$variant(m) => m.rest_state(x, state), )* }
            }
            fn total_mass_kg(&self) -> f64 {
                match self { $( AnyWheel::$variant(m) => m.total_mass_kg(), )* }
            }
        }
    };
}

macro_rules! any_track {
    ($($(#[$vm:meta])* $variant:ident($ty:ty),)*) => {
        any_linear_model! {
            /// Any of the crate's time-domain track models (configuration form:
            /// `{"rational": {"b": […], "a": […]}}`).
            AnyTrack { $($(#[$vm])* $variant($ty),)* }
        }
        impl TrackModel for AnyTrack {
            fn static_state(&self, force_n: f64, state: &mut [f64]) {
                match self { $( AnyTrack::$variant(m) => m.static_state(force_n, state), )* }
            }
            #[inline]
            fn derivative_at(&self, time_s: f64, state: &[f64], force_n: f64, d_state: &mut [f64]) {
                match self { $( AnyTrack::$variant(m) => m.derivative_at(time_s, state, force_n, d_state), )* }
            }
            #[inline]
            fn output_at(&self, time_s: f64, state: &[f64]) -> f64 {
                match self { $( AnyTrack::$variant(m) => m.output_at(time_s, state), )* }
            }
            fn is_time_varying(&self) -> bool {
                match self { $( AnyTrack::$variant(m) => m.is_time_varying(), )* }
            }
            fn valid_until_s(&self) -> f64 {
                match self { $( AnyTrack::$variant(m) => m.valid_until_s(), )* }
            }
            fn contact_compliance_at(&self, time_s: f64) -> f64 {
                match self { $( AnyTrack::$variant(m) => m.contact_compliance_at(time_s), )* }
            }
        }
    };
}

macro_rules! any_contact {
    ($($(#[$vm:meta])* $variant:ident($ty:ty),)*) => {
        /// Any of the crate's contact laws (configuration form: `{"hertz": {…}}`,
        /// `{"linear": {…}}`).
        #[derive(Debug, Clone, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
        #[non_exhaustive]
        pub enum AnyContact {
            $( $(#[$vm])* $variant($ty), )*
        }
        $(
            impl From<$ty> for AnyContact {
                fn from(m: $ty) -> Self {
                    AnyContact::$variant(m)
                }
            }
        )*
        impl ContactLaw for AnyContact {
            #[inline]
            fn force(&self, d: f64) -> f64 {
                match self { $( AnyContact::$variant(m) => m.force(d), )* }
            }
            #[inline]
            fn stiffness(&self, d: f64) -> f64 {
                match self { $( AnyContact::$variant(m) => m.stiffness(d), )* }
            }
            fn static_compression(&self, preload_n: f64) -> Result<f64> {
                match self { $( AnyContact::$variant(m) => m.static_compression(preload_n), )* }
            }
            fn can_separate(&self) -> bool {
                match self { $( AnyContact::$variant(m) => m.can_separate(), )* }
            }
            fn linearised(&self, preload_n: f64) -> Result<LinearContact> {
                match self { $( AnyContact::$variant(m) => m.linearised(preload_n), )* }
            }
            fn evaluation_cost(&self) -> u64 {
                match self { $( AnyContact::$variant(m) => m.evaluation_cost(), )* }
            }
        }
    };
}

// ---- the lists: one line per model ----

any_wheel! {
    /// A [`RigidWheel`].
    Rigid(RigidWheel),
    /// A [`MassSpringWheel`].
    MassSpring(MassSpringWheel),
    /// A [`ModalWheel`].
    Modal(ModalWheel),
}

any_track! {
    /// A [`RationalTrack`] (paper eqs. 4–5).
    Rational(RationalTrack),
}

any_contact! {
    /// The Hertzian law (paper eq. 1).
    Hertz(Hertz),
    /// An affine spring (paper eq. 2).
    Linear(LinearContact),
}

/// Any of the crate's integrators (configuration form: `{"rk4": {"substeps": null}}`,
/// `{"dormand_prince": {"rtol": 1e-8}}`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum AnyIntegrator {
    /// [`Rk4`].
    Rk4(Rk4),
    /// [`DormandPrince`].
    DormandPrince(DormandPrince),
    /// [`Exponential`].
    Exponential(Exponential),
}

impl Default for AnyIntegrator {
    /// RK4 with automatic substeps.
    fn default() -> Self {
        AnyIntegrator::Rk4(Rk4::default())
    }
}
impl From<Rk4> for AnyIntegrator {
    fn from(i: Rk4) -> Self {
        AnyIntegrator::Rk4(i)
    }
}
impl From<DormandPrince> for AnyIntegrator {
    fn from(i: DormandPrince) -> Self {
        AnyIntegrator::DormandPrince(i)
    }
}
impl From<Exponential> for AnyIntegrator {
    fn from(i: Exponential) -> Self {
        AnyIntegrator::Exponential(i)
    }
}

/// The workspace of an [`AnyIntegrator`].
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum AnyWorkspace {
    /// Of [`Rk4`].
    Rk4(Rk4Workspace),
    /// Of [`DormandPrince`].
    DormandPrince(DopriWorkspace),
    /// Of [`Exponential`].
    Exponential(ExponentialWorkspace),
}

/// The plan of an [`AnyIntegrator`].
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AnyPlan {
    /// The plan of [`Rk4`].
    Rk4(Rk4Plan),
    /// The plan of [`DormandPrince`].
    DormandPrince(DopriPlan),
    /// The plan of [`Exponential`].
    Exponential(ExponentialPlan),
}

fn mismatch() -> Error {
    Error::input("workspace", "was made by another integrator")
}

impl Integrator for AnyIntegrator {
    type Workspace = AnyWorkspace;
    type Plan = AnyPlan;

    fn workspace(&self, dim: usize) -> AnyWorkspace {
        match self {
            AnyIntegrator::Rk4(i) => AnyWorkspace::Rk4(i.workspace(dim)),
            AnyIntegrator::DormandPrince(i) => AnyWorkspace::DormandPrince(i.workspace(dim)),
            AnyIntegrator::Exponential(i) => AnyWorkspace::Exponential(i.workspace(dim)),
        }
    }
    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<AnyPlan> {
        Ok(match self {
            AnyIntegrator::Rk4(i) => AnyPlan::Rk4(i.plan(system, output_step_s)?),
            AnyIntegrator::DormandPrince(i) => {
                AnyPlan::DormandPrince(i.plan(system, output_step_s)?)
            }
            AnyIntegrator::Exponential(i) => AnyPlan::Exponential(i.plan(system, output_step_s)?),
        })
    }
    fn steps_per_output(&self, plan: &AnyPlan) -> Option<u64> {
        match (self, plan) {
            (AnyIntegrator::Rk4(i), AnyPlan::Rk4(p)) => i.steps_per_output(p),
            (AnyIntegrator::Exponential(i), AnyPlan::Exponential(p)) => i.steps_per_output(p),
            _ => None,
        }
    }
    fn classical_rk4(&self, plan: &AnyPlan) -> Option<Rk4Plan> {
        match (self, plan) {
            (AnyIntegrator::Rk4(i), AnyPlan::Rk4(p)) => i.classical_rk4(p),
            _ => None,
        }
    }
    fn advance<S: OdeSystem>(
        &self,
        system: &S,
        plan: &AnyPlan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut AnyWorkspace,
    ) -> Result<()> {
        match (self, plan, ws) {
            (AnyIntegrator::Rk4(i), AnyPlan::Rk4(p), AnyWorkspace::Rk4(w)) => {
                i.advance(system, p, t0, t1, y, w)
            }
            (
                AnyIntegrator::DormandPrince(i),
                AnyPlan::DormandPrince(p),
                AnyWorkspace::DormandPrince(w),
            ) => i.advance(system, p, t0, t1, y, w),
            (
                AnyIntegrator::Exponential(i),
                AnyPlan::Exponential(p),
                AnyWorkspace::Exponential(w),
            ) => i.advance(system, p, t0, t1, y, w),
            _ => Err(mismatch()),
        }
    }
    fn stats(&self, ws: &AnyWorkspace) -> StepStats {
        match (self, ws) {
            (AnyIntegrator::Rk4(i), AnyWorkspace::Rk4(w)) => i.stats(w),
            (AnyIntegrator::DormandPrince(i), AnyWorkspace::DormandPrince(w)) => i.stats(w),
            (AnyIntegrator::Exponential(i), AnyWorkspace::Exponential(w)) => i.stats(w),
            _ => StepStats::default(),
        }
    }
    fn reset(&self, ws: &mut AnyWorkspace) {
        match (self, ws) {
            (AnyIntegrator::Rk4(i), AnyWorkspace::Rk4(w)) => i.reset(w),
            (AnyIntegrator::DormandPrince(i), AnyWorkspace::DormandPrince(w)) => i.reset(w),
            (AnyIntegrator::Exponential(i), AnyWorkspace::Exponential(w)) => i.reset(w),
            _ => {}
        }
    }
}

/// Any of the crate's excitations.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum AnyExcitation {
    /// No roughness.
    Smooth(Smooth),
    /// A sinusoid.
    Sinusoid(Sinusoid),
    /// A sampled, periodic time history.
    History(RoughnessHistory),
    /// A profile traversed at constant speed (defects, measured profiles).
    Profile(ProfileAtSpeed),
}

impl Excitation for AnyExcitation {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        match self {
            AnyExcitation::Smooth(e) => e.displacement_m(t_s),
            AnyExcitation::Sinusoid(e) => e.displacement_m(t_s),
            AnyExcitation::History(e) => e.displacement_m(t_s),
            AnyExcitation::Profile(e) => e.displacement_m(t_s),
        }
    }
    fn end_time_s(&self) -> Option<f64> {
        match self {
            AnyExcitation::Profile(e) => Excitation::end_time_s(e),
            _ => None,
        }
    }
}
