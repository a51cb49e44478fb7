//! Track models.
//!
//! * [`TimoshenkoTrack`] and [`EulerBernoulliTrack`] — an infinite rail on a continuous one- or
//!   two-layer support (rail pad – sleeper mass – ballast): closed-form point receptances and
//!   decay rates, for the frequency domain.
//! * [`DiscreteTrack`] — an infinite Timoshenko or Euler–Bernoulli rail on periodic discrete
//!   supports (pad – sleeper – ballast at each sleeper): point and transfer receptances at any
//!   position in the bay by the Floquet method, the pinned–pinned frequency, decay rates.
//! * [`MovingLoadRail`] — a finite Euler–Bernoulli rail on discrete supports in modal
//!   coordinates, with the contact moving along it at the train speed: the time-domain model of
//!   a wheel rolling over sleepers (parametric excitation at the sleeper-passing frequency).
//! * [`PinJointedTrack`] — a continuously supported rail with a pin joint (a fish-plated
//!   joint: no bending moment carried): the receptance at any distance from the joint.
//! * [`RationalTrack`] — the paper's equivalent state-space track (eqs. 4–5): a rational
//!   receptance, fitted to a continuous track by [`RationalTrack::fit`], which runs in the time
//!   domain.
//!
//! A track is driven by the contact force `F` (N, downward on the rail) and its output is the
//! rail displacement `x_r` (m, downward). Every track gives its point receptance through
//! [`Receptance`]; tracks that can run in the time domain implement [`TrackModel`].

mod discrete;
mod euler_bernoulli;
mod moving;
mod pin_jointed;
mod rational;
pub(crate) mod support;
mod timoshenko;

pub use discrete::{BeamTheory, DiscreteTrack, DiscreteTrackPoint, SupportedRailSpec};
pub use euler_bernoulli::EulerBernoulliTrack;
pub use moving::{MovingLoadRail, MovingLoadRailBuilder};
pub use pin_jointed::{PinJointedPoint, PinJointedTrack};
pub use rational::{RationalCoefficients, RationalTrack};
pub use support::{Foundation, FoundationSpec, Rail, RailBuilder, SupportLayer, SupportLayerSpec};
pub use timoshenko::{BeamTrackSpec, TimoshenkoTrack};

use crate::system::{Receptance, StateSpaceModel};
use num_complex::Complex64;

/// A track that runs in the time domain: a [`StateSpaceModel`] driven by the contact force `F`
/// (N) with the rail displacement `x_r` (m) as output.
///
/// A track along which the contact point moves — a wheel rolling over discrete supports
/// ([`MovingLoadRail`]) — has dynamics that change with time: its
/// [`TrackModel::derivative_at`] and [`TrackModel::output_at`] take the time and put the
/// contact where the wheel is then, and [`StateSpaceModel::state_space`],
/// [`StateSpaceModel::derivative`], [`StateSpaceModel::output`] and
/// [`TrackModel::static_state`] describe it at `t = 0`. A time-invariant track keeps the
/// defaults, which ignore the time.
pub trait TrackModel: StateSpaceModel {
    /// Writes into `state` the static state under a constant force `force_n` (N) (for a moving
    /// contact: with the contact where it is at `t = 0`).
    fn static_state(&self, force_n: f64, state: &mut [f64]);

    /// `ẋ` at time `time_s` (s) for the contact force `force_n` (N); by default
    /// [`StateSpaceModel::derivative`].
    #[inline(always)]
    fn derivative_at(&self, time_s: f64, state: &[f64], force_n: f64, d_state: &mut [f64]) {
        let _ = time_s;
        self.derivative(state, force_n, d_state)
    }

    /// The rail displacement under the contact at time `time_s`, m; by default
    /// [`StateSpaceModel::output`].
    #[inline(always)]
    fn output_at(&self, time_s: f64, state: &[f64]) -> f64 {
        let _ = time_s;
        self.output(state)
    }

    /// Whether the track's dynamics change with time (a moving contact). Integrators that need
    /// one linear structure for the whole run (the exponential integrator) refuse such a
    /// track.
    fn is_time_varying(&self) -> bool {
        false
    }

    /// The last time at which the model holds, s (a moving contact must not reach the ends of
    /// a finite rail); the solver refuses a longer run. Infinite by default.
    fn valid_until_s(&self) -> f64 {
        f64::INFINITY
    }

    /// A compliance in series with the contact at time `time_s`, m/N: track flexibility its
    /// states leave out (a modal model's modes above the cut-off, acting quasi-statically). The
    /// contact force then solves `F = contact(d − c F)` and the rail under the wheel moves by
    /// `c F` more than [`TrackModel::output_at`]. Zero by default.
    fn contact_compliance_at(&self, time_s: f64) -> f64 {
        let _ = time_s;
        0.0
    }
}

impl<T: TrackModel + ?Sized> TrackModel for &T {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        (**self).static_state(force_n, state)
    }
    #[inline(always)]
    fn derivative_at(&self, time_s: f64, state: &[f64], force_n: f64, d_state: &mut [f64]) {
        (**self).derivative_at(time_s, state, force_n, d_state)
    }
    #[inline(always)]
    fn output_at(&self, time_s: f64, state: &[f64]) -> f64 {
        (**self).output_at(time_s, state)
    }
    fn is_time_varying(&self) -> bool {
        (**self).is_time_varying()
    }
    fn valid_until_s(&self) -> f64 {
        (**self).valid_until_s()
    }
    fn contact_compliance_at(&self, time_s: f64) -> f64 {
        (**self).contact_compliance_at(time_s)
    }
}

/// A track whose rail displacement at one point under a force at another is known: what
/// couples several wheels on one rail ([`WheelSet`](crate::linear::WheelSet)).
pub trait TransferReceptance {
    /// The rail displacement at `response_m` per unit force at `load_m` (positions along the
    /// rail, m) at `omega_rad_per_s`, m/N.
    ///
    /// # Errors
    /// Invalid positions or frequency; a computation that does not converge.
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> crate::Result<Complex64>;

    /// The cost of one evaluation (at the slow end of its frequencies), in units of a
    /// continuous track's (a Timoshenko track's closed form, about a quarter of a microsecond): what the calls that cannot be cancelled
    /// ([`WheelSet::force_spectra`](crate::linear::WheelSet::force_spectra)) weigh their work
    /// by before they start. 1 unless a track says otherwise.
    fn evaluation_cost(&self) -> u64 {
        1
    }
}

impl<T: TransferReceptance + ?Sized> TransferReceptance for &T {
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> crate::Result<Complex64> {
        (**self).transfer_receptance_m_per_n(omega_rad_per_s, load_m, response_m)
    }
    fn evaluation_cost(&self) -> u64 {
        (**self).evaluation_cost()
    }
}

/// A transfer receptance that must be finite: outside the crate's frequencies the closed forms
/// can overflow or cancel (0/0) at extreme `ω`.
fn finite_transfer(omega_rad_per_s: f64, a: Complex64) -> crate::Result<Complex64> {
    if a.re.is_finite() && a.im.is_finite() {
        Ok(a)
    } else {
        Err(crate::Error::param(
            "omega_rad_per_s",
            omega_rad_per_s,
            format!("gives a transfer receptance of {a:e} m/N"),
        ))
    }
}

/// The distance between two positions along a continuous (uniform) rail, validated.
fn separation(load_m: f64, response_m: f64) -> crate::Result<f64> {
    crate::error::validate::in_range("load_m", load_m, -1e6, 1e6)?;
    crate::error::validate::in_range("response_m", response_m, -1e6, 1e6)?;
    Ok((response_m - load_m).abs())
}

impl TransferReceptance for TimoshenkoTrack {
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> crate::Result<Complex64> {
        crate::error::validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        finite_transfer(
            omega_rad_per_s,
            self.transfer_receptance(omega_rad_per_s, separation(load_m, response_m)?),
        )
    }
}

impl TransferReceptance for EulerBernoulliTrack {
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> crate::Result<Complex64> {
        crate::error::validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        finite_transfer(
            omega_rad_per_s,
            self.transfer_receptance(omega_rad_per_s, separation(load_m, response_m)?),
        )
    }
}

impl TransferReceptance for DiscreteTrack {
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> crate::Result<Complex64> {
        self.transfer_receptance(omega_rad_per_s, load_m, response_m)
    }
    /// The Floquet integral's thousands to a million points: measured on the standard track,
    /// 0.12 ms (5 kHz) to 5.6 ms (50 Hz) per evaluation, 0.85 ms on average over 50 Hz – 5 kHz,
    /// and about 50 ms where its waves hardly decay (16 wheels took 7 s at one frequency),
    /// against 0.24 µs for the Timoshenko track's closed form: counted at the slow end, so that
    /// a call that cannot be cancelled stays within about a second wherever it is asked.
    fn evaluation_cost(&self) -> u64 {
        DISCRETE_EVALUATION_COST
    }
}

/// [`TransferReceptance::evaluation_cost`] of a [`DiscreteTrack`]: about 60 ms of 0.24 µs.
const DISCRETE_EVALUATION_COST: u64 = 1 << 18;

/// A track modelled as an infinite waveguide, with free-wave wavenumbers and a decay rate.
pub trait WaveguideTrack: Receptance {
    /// The two free-wave wavenumbers at `omega_rad_per_s` (rad/m), with `Im k ≤ 0` (waves
    /// `e^{i(ωt − kx)}` decaying for `x > 0`), the propagating (least decaying) one first.
    fn wavenumbers(&self, omega_rad_per_s: f64) -> (Complex64, Complex64);

    /// Decay rate of the propagating wave, `Δ = 20 log10(e) |Im k| ≈ 8.686 |Im k|` dB/m.
    fn decay_rate_db_per_m(&self, omega_rad_per_s: f64) -> f64 {
        20.0 * std::f64::consts::E.log10() * self.wavenumbers(omega_rad_per_s).0.im.abs()
    }

    /// For a rail model without shear deformation and rotary inertia (the Euler–Bernoulli
    /// rail), the Timoshenko rail on the same foundation: the model it departs from at high
    /// frequency (its decay rate falls too low above about 1 kHz on the standard track, so its
    /// rail radiation is too high; [`diagnostics::euler_bernoulli_radiation`](crate::diagnostics::euler_bernoulli_radiation)).
    /// `None` (the default) for a model that includes them.
    fn timoshenko_counterpart(&self) -> Option<TimoshenkoTrack> {
        None
    }
}

impl<T: WaveguideTrack + ?Sized> WaveguideTrack for &T {
    fn wavenumbers(&self, omega_rad_per_s: f64) -> (Complex64, Complex64) {
        (**self).wavenumbers(omega_rad_per_s)
    }
    fn decay_rate_db_per_m(&self, omega_rad_per_s: f64) -> f64 {
        (**self).decay_rate_db_per_m(omega_rad_per_s)
    }
    fn timoshenko_counterpart(&self) -> Option<TimoshenkoTrack> {
        (**self).timoshenko_counterpart()
    }
}

/// Orders two roots so that the one with the smaller `|Im k|` (the propagating wave) comes first.
pub(crate) fn propagating_first(k1: Complex64, k2: Complex64) -> (Complex64, Complex64) {
    if k1.im.abs() <= k2.im.abs() {
        (k1, k2)
    } else {
        (k2, k1)
    }
}
