//! The time-domain wheel/rail interaction solver (paper §2.2: eqs. 1, 5, 7, 8 solved with a
//! Runge–Kutta method).

use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::excitation::{check_finite, Excitation};
use crate::integrate::{Integrator, LinearStructure, OdeSystem, StepStats};
use crate::spectrum::{BandSet, BandSpectrum, Reference};
use crate::track::TrackModel;
use crate::wheel::WheelModel;
use nalgebra::{DMatrix, DVector};
use std::cell::Cell;
use std::ops::ControlFlow;

/// Settings of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RunSettings {
    /// Static wheel load `W`, N.
    pub preload_n: f64,
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Time simulated before recording starts (lets the start-up transient of a roughness that
    /// is already moving at `t = 0` decay), s.
    pub settle_s: f64,
}

impl RunSettings {
    /// A run of `duration_s` at `sample_rate_hz` under `preload_n`, recorded from `t = 0`.
    pub fn new(preload_n: f64, sample_rate_hz: f64, duration_s: f64) -> Self {
        Self {
            preload_n,
            sample_rate_hz,
            duration_s,
            settle_s: 0.0,
        }
    }

    /// The same settings with a settling time before recording.
    pub fn with_settling(mut self, settle_s: f64) -> Self {
        self.settle_s = settle_s;
        self
    }

    fn validate(&self) -> Result<usize> {
        validate::positive("preload_n", self.preload_n)?;
        validate::positive("sample_rate_hz", self.sample_rate_hz)?;
        validate::positive("duration_s", self.duration_s)?;
        validate::non_negative("settle_s", self.settle_s)?;
        let n = (self.duration_s * self.sample_rate_hz).round();
        // six recorded channels of 8 bytes: 1e8 samples is 4.8 GB
        if !(1.0..=1e8).contains(&n) {
            return Err(Error::InvalidParameter {
                name: "duration_s",
                value: self.duration_s,
                reason: "gives fewer than 1 or more than 1e8 samples at this sample rate",
            });
        }
        let settle = (self.settle_s * self.sample_rate_hz).round();
        if settle > 1e10 {
            return Err(Error::InvalidParameter {
                name: "settle_s",
                value: self.settle_s,
                reason: "gives more than 1e10 settling steps at this sample rate",
            });
        }
        Ok(n as usize)
    }
}

/// Watches a run's progress and may cancel it.
pub trait Observer {
    /// Called every few hundred samples with the simulated time and the fraction done;
    /// returning `ControlFlow::Break(())` cancels the run with [`Error::Cancelled`].
    fn observe(&mut self, time_s: f64, fraction_done: f64) -> ControlFlow<()>;
}

impl<F: FnMut(f64, f64) -> ControlFlow<()>> Observer for F {
    fn observe(&mut self, time_s: f64, fraction_done: f64) -> ControlFlow<()> {
        self(time_s, fraction_done)
    }
}

/// An observer that never interrupts.
struct Silent;
impl Observer for Silent {
    fn observe(&mut self, _: f64, _: f64) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// The result of a run: sampled time histories and derived quantities.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Simulation {
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Static load, N.
    pub preload_n: f64,
    /// Sample times, s (from `settle_s`).
    pub time_s: Vec<f64>,
    /// Contact force `F`, N.
    pub force_n: Vec<f64>,
    /// Contact compression `d = x_w − x_r − r`, m.
    pub compression_m: Vec<f64>,
    /// Wheel displacement at the contact `x_w`, m (downward).
    pub wheel_displacement_m: Vec<f64>,
    /// Rail displacement `x_r`, m (downward).
    pub rail_displacement_m: Vec<f64>,
    /// The excitation `r`, m.
    pub excitation_m: Vec<f64>,
    /// Integrator counters.
    pub stats: StepStats,
}

impl Simulation {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.force_n.len()
    }

    /// Whether the record is empty.
    pub fn is_empty(&self) -> bool {
        self.force_n.is_empty()
    }

    /// Largest contact force, N.
    pub fn peak_force_n(&self) -> f64 {
        self.force_n
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Smallest contact force, N (negative only for a contact law that can pull).
    pub fn min_force_n(&self) -> f64 {
        self.force_n.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Fraction of the samples with `F ≤ 0`: loss of contact for the Hertzian law, tension for
    /// the linear one.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.force_n.iter().filter(|f| **f <= 0.0).count() as f64 / self.len() as f64
    }

    /// One-third-octave spectrum of the fluctuating force `F − W`, dB re 1 N (mean square over
    /// the record).
    ///
    /// # Errors
    /// Bands above the Nyquist frequency or not resolved by the record length.
    pub fn force_band_spectrum(&self, bands: BandSet) -> Result<BandSpectrum> {
        let fluct: Vec<f64> = self.force_n.iter().map(|f| f - self.preload_n).collect();
        BandSpectrum::from_signal(&fluct, self.sample_rate_hz, bands, Reference::Force)
    }
}

/// The coupled wheel–track–contact system under an excitation, as an [`OdeSystem`].
/// States: `[track (n_t), wheel (n_w)]`.
struct Coupled<'a, W, T, C, E: ?Sized> {
    wheel: &'a W,
    track: &'a T,
    contact: &'a C,
    excitation: &'a E,
    preload_n: f64,
    n_track: usize,
    max_rate: f64,
    /// The last excitation evaluation `(t, r(t))`: RK4 evaluates the midpoint twice and the end
    /// of one step is the start of the next, so this saves a quarter to a half of the calls.
    last_r: Cell<(f64, f64)>,
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, E: Excitation + ?Sized> Coupled<'_, W, T, C, E> {
    #[inline]
    fn excitation_at(&self, t: f64) -> f64 {
        let (tc, rc) = self.last_r.get();
        if tc.to_bits() == t.to_bits() {
            return rc;
        }
        let r = self.excitation.displacement_m(t);
        self.last_r.set((t, r));
        r
    }

    #[inline]
    fn compression(&self, t: f64, y: &[f64]) -> f64 {
        let (z, w) = y.split_at(self.n_track);
        self.wheel.output(w) - self.track.output(z) - self.excitation_at(t)
    }
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, E: Excitation + ?Sized> OdeSystem
    for Coupled<'_, W, T, C, E>
{
    fn dim(&self) -> usize {
        self.n_track + self.wheel.state_dim()
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let f = self.contact.force(self.compression(t, y));
        let (z, w) = y.split_at(self.n_track);
        let (dz, dw) = dy.split_at_mut(self.n_track);
        self.track.derivative(z, f, dz);
        self.wheel.derivative(w, self.preload_n - f, dw);
    }

    fn switching(&self, t: f64, y: &[f64]) -> Option<f64> {
        self.contact.can_separate().then(|| self.compression(t, y))
    }

    fn max_rate_rad_per_s(&self) -> f64 {
        self.max_rate
    }

    fn linear_structure(&self) -> Option<LinearStructure> {
        let (t, w) = (self.track.state_space(), self.wheel.state_space());
        let (nt, nw) = (t.a.nrows(), w.a.nrows());
        let mut a = DMatrix::zeros(nt + nw, nt + nw);
        a.view_mut((0, 0), (nt, nt)).copy_from(&t.a);
        a.view_mut((nt, nt), (nw, nw)).copy_from(&w.a);
        let mut force_input = DVector::zeros(nt + nw);
        force_input.rows_mut(0, nt).copy_from(&t.b);
        force_input.rows_mut(nt, nw).copy_from(&(-&w.b));
        let mut constant_input = DVector::zeros(nt + nw);
        constant_input
            .rows_mut(nt, nw)
            .copy_from(&(&w.b * self.preload_n));
        let mut compression_output = DVector::zeros(nt + nw);
        compression_output.rows_mut(0, nt).copy_from(&(-&t.c));
        compression_output.rows_mut(nt, nw).copy_from(&w.c);
        Some(LinearStructure {
            a,
            force_input,
            constant_input,
            compression_output,
        })
    }
}

/// The generic interaction solver: a wheel, a track and a contact law, stepped by an
/// integrator (argmin's executor, with the models as the problem and the integrator as the
/// algorithm). Everything is monomorphised; the models are immutable and the mutable state lives
/// in the run.
///
/// # Model
/// ```text
/// d = x_w − x_r − r(t),   F = contact.force(d)                       (eq. 1 or eq. 2)
/// track: ż = A_t z + B_t F,       x_r = C_t z                        (eq. 5)
/// wheel: ẇ = A_w w + B_w (W − F), x_w = C_w w                        (eqs. 7–8)
/// ```
/// The run starts from the static equilibrium under `W` (track deflected by `H(0) W`, contact
/// compressed by `d0`), so that with no excitation the force stays at `W`.
///
/// ```
/// use wheelrail::contact::Hertz;
/// use wheelrail::excitation::Sinusoid;
/// use wheelrail::integrate::Rk4;
/// use wheelrail::solver::{InteractionSolver, RunSettings};
/// use wheelrail::{presets, wheel::RigidWheel};
///
/// let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
/// let run = solver.run(&Sinusoid::new(5e-6, 500.0)?, &RunSettings::new(100e3, 51_200.0, 0.05))?;
/// assert!(run.min_force_n() > 0.0 && run.peak_force_n() > 100e3);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct InteractionSolver<W, T, C, I> {
    /// The wheel.
    pub wheel: W,
    /// The track.
    pub track: T,
    /// The contact law.
    pub contact: C,
    /// The integrator.
    pub integrator: I,
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, I: Integrator> InteractionSolver<W, T, C, I> {
    /// Composes a solver.
    pub fn new(wheel: W, track: T, contact: C, integrator: I) -> Self {
        Self {
            wheel,
            track,
            contact,
            integrator,
        }
    }

    /// The fastest time scale of the coupled system linearised about `preload_n`, rad/s: the
    /// largest eigenvalue magnitude with the contact stiffness taken at twice the static
    /// compression (covering transient forces up to ≈ 2.8 W).
    ///
    /// # Errors
    /// A preload the contact law cannot carry.
    pub fn coupled_max_rate(&self, preload_n: f64) -> Result<f64> {
        let d0 = self.contact.static_compression(preload_n)?;
        let k = self
            .contact
            .stiffness(2.0 * d0)
            .max(self.contact.stiffness(d0));
        let (t, w) = (self.track.state_space(), self.wheel.state_space());
        let (nt, nw) = (t.a.nrows(), w.a.nrows());
        let mut a = DMatrix::zeros(nt + nw, nt + nw);
        a.view_mut((0, 0), (nt, nt))
            .copy_from(&(&t.a - &t.b * t.c.transpose() * k));
        a.view_mut((0, nt), (nt, nw))
            .copy_from(&(&t.b * w.c.transpose() * k));
        a.view_mut((nt, 0), (nw, nt))
            .copy_from(&(&w.b * t.c.transpose() * k));
        a.view_mut((nt, nt), (nw, nw))
            .copy_from(&(&w.a - &w.b * w.c.transpose() * k));
        crate::system::eigenvalues(&a)
            .map(|ev| ev.iter().map(|l| l.norm()).fold(0.0, f64::max))
            .ok_or_else(|| Error::InvalidInput {
                name: "models",
                reason: "the eigenvalues of the coupled model could not be computed".into(),
            })
    }

    /// Runs the model under an excitation.
    ///
    /// # Errors
    /// Invalid settings or preload, a non-finite excitation, a step too coarse for the models, a
    /// diverging integration.
    pub fn run<E: Excitation + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
    ) -> Result<Simulation> {
        self.run_observed(excitation, settings, &mut Silent)
    }

    /// As [`InteractionSolver::run`], reporting progress to `observer`, which may cancel.
    ///
    /// # Errors
    /// As [`InteractionSolver::run`]; [`Error::Cancelled`] when the observer stops the run.
    pub fn run_observed<E: Excitation + ?Sized, O: Observer + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        observer: &mut O,
    ) -> Result<Simulation> {
        let n_samples = settings.validate()?;
        let w = settings.preload_n;
        let dt = 1.0 / settings.sample_rate_hz;
        let t_end = settings.settle_s + settings.duration_s;
        check_finite(excitation, 0.0, t_end, 1000)?;
        let sys = Coupled {
            wheel: &self.wheel,
            track: &self.track,
            contact: &self.contact,
            excitation,
            preload_n: w,
            n_track: self.track.state_dim(),
            max_rate: self.coupled_max_rate(w)?,
            last_r: Cell::new((f64::NAN, 0.0)),
        };
        let plan = self.integrator.plan(&sys, dt).map_err(|e| match e {
            Error::StepTooCoarse {
                step_s,
                max_frequency_hz,
                max_step_s,
            } => Error::SampleRateTooLow {
                sample_rate_hz: settings.sample_rate_hz,
                min_sample_rate_hz: settings.sample_rate_hz * step_s / max_step_s,
                max_frequency_hz,
            },
            other => other,
        })?;

        // static equilibrium
        let nt = sys.n_track;
        let mut y = vec![0.0; sys.dim()];
        let d0 = self.contact.static_compression(w)?;
        {
            let (z, wh) = y.split_at_mut(nt);
            self.track.static_state(w, z);
            let x_r0 = self.track.output(z);
            self.wheel
                .rest_state(x_r0 + d0 + excitation.displacement_m(0.0), wh);
        }
        let mut ws = self.integrator.workspace(sys.dim());

        // settle
        let n_settle = (settings.settle_s * settings.sample_rate_hz).round() as usize;
        let mut t = 0.0;
        for i in 0..n_settle {
            let t1 = (i + 1) as f64 * dt;
            self.integrator
                .advance(&sys, &plan, t, t1, &mut y, &mut ws)?;
            t = t1;
        }

        let mut out = Simulation {
            sample_rate_hz: settings.sample_rate_hz,
            preload_n: w,
            time_s: Vec::with_capacity(n_samples),
            force_n: Vec::with_capacity(n_samples),
            compression_m: Vec::with_capacity(n_samples),
            wheel_displacement_m: Vec::with_capacity(n_samples),
            rail_displacement_m: Vec::with_capacity(n_samples),
            excitation_m: Vec::with_capacity(n_samples),
            stats: StepStats::default(),
        };
        let report_every = (n_samples / 200).max(256);
        for i in 0..n_samples {
            let ti = (n_settle + i) as f64 * dt;
            let (z, wh) = y.split_at(nt);
            let x_r = self.track.output(z);
            let x_w = self.wheel.output(wh);
            let r = sys.excitation_at(ti);
            let d = x_w - x_r - r;
            let f = self.contact.force(d);
            if !f.is_finite() {
                return Err(Error::Diverged {
                    time_s: ti,
                    reason: "non-finite contact force",
                });
            }
            out.time_s.push(ti);
            out.force_n.push(f);
            out.compression_m.push(d);
            out.wheel_displacement_m.push(x_w);
            out.rail_displacement_m.push(x_r);
            out.excitation_m.push(r);
            if i + 1 < n_samples {
                self.integrator.advance(
                    &sys,
                    &plan,
                    ti,
                    (n_settle + i + 1) as f64 * dt,
                    &mut y,
                    &mut ws,
                )?;
            }
            if i % report_every == 0 && observer.observe(ti, i as f64 / n_samples as f64).is_break()
            {
                return Err(Error::Cancelled { time_s: ti });
            }
        }
        out.stats = self.integrator.stats(&ws);
        Ok(out)
    }
}
