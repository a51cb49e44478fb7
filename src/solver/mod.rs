//! The time-domain wheel/rail interaction solver (paper §2.2: eqs. 1, 5, 7, 8 solved with a
//! Runge–Kutta method).
//!
//! * [`InteractionSolver`] — the executor: composes a wheel, a track, a contact law and an
//!   integrator, and owns the run loop;
//! * [`RunSettings`] — the preload, sample rate, duration and settling time of a run;
//! * [`Recorder`] — what a run keeps: everything ([`FullRecorder`] → [`Simulation`]), the force
//!   ([`ForceRecorder`]), peaks and loss of contact ([`PeakRecorder`], O(1) memory) or a
//!   streaming band spectrum ([`BandRecorder`], memory independent of the record length);
//! * the observer of [`InteractionSolver::run_with`] sees the current [`Sample`] and may cancel;
//! * [`WheelSetSolver`] — several wheels rolling together on one
//!   [`MovingLoadRail`](crate::track::MovingLoadRail), each on its own contact;
//! * [`TimeDomainSolver`] — the run protocol of every time-domain solver (these two and
//!   [`LateralSolver`](crate::lateral::LateralSolver)): one excitation and one copy of the
//!   recorder per contact, the observer seeing every contact, one [`Run`] of per-contact
//!   outputs, so that one generic function runs any configuration.

pub(crate) mod coupled;
mod fixed;
mod record;
mod run;
mod settings;
mod wheel_set;

pub use record::{
    BandRecorder, BandSummary, ForceHistory, ForceRecorder, FullRecorder, LossEpisode,
    PeakRecorder, PeakSummary, Recorder, RunInfo, Sample, Simulation,
};
pub use run::{Run, TimeDomainSolver};
pub use settings::{RunSettings, RunSettingsBuilder};
pub use wheel_set::WheelSetSolver;

use crate::contact::{ContactLaw, LinearContact};
use crate::error::{Error, Result};
use crate::excitation::{check_finite, Excitation};
use crate::integrate::{Integrator, OdeSystem, StepStats};
use crate::limits::{MAX_STATES, MAX_TOTAL_STEPS};
use crate::observe::{self, Observer, Progress, Quiet, Stage};
use crate::system::StateSpace;
use crate::track::TrackModel;
use crate::wheel::WheelModel;
use coupled::{checked_state_space, coupled_matrix, Coupled};
use fixed::{Drive, Stepper};
use nalgebra::DVector;
use std::cell::Cell;

/// Samples between two calls of the observer.
/// The observer is called at least every `OBSERVE_EVERY` samples…
const OBSERVE_EVERY: u64 = 1024;
/// …and whenever the integrator has done this much work (right-hand-side evaluations × states,
/// a few milliseconds) since the last call, so that a run with many substeps per sample can
/// still be cancelled promptly.
const OBSERVE_WORK: u64 = 1 << 22;

/// Samples stepped before they are recorded.
const BLOCK: usize = 64;

/// The contact-law work of one output interval, counted against
/// [`MAX_INTERVAL_CONTACT_WORK`](crate::limits::MAX_INTERVAL_CONTACT_WORK) (shared by every
/// time-domain run loop). Laws of cost 1 are not counted. Once the budget is spent the system's
/// forces are NaN, which ends the interval quickly (a NaN state), and the run loop reports the
/// budget, not the NaN.
pub(crate) struct IntervalBudget {
    cost: u64,
    used: std::cell::Cell<u64>,
}

impl IntervalBudget {
    pub(crate) fn new(cost_per_force: u64) -> Self {
        Self {
            cost: cost_per_force,
            used: std::cell::Cell::new(0),
        }
    }

    /// Counts `forces` evaluations of the law; false once the interval's budget is spent.
    #[inline(always)]
    pub(crate) fn spend(&self, forces: u64) -> bool {
        if self.cost <= 1 {
            return true;
        }
        let used = self
            .used
            .get()
            .saturating_add(self.cost.saturating_mul(forces));
        self.used.set(used);
        used <= crate::limits::MAX_INTERVAL_CONTACT_WORK
    }

    /// Advances one output interval `t0 → t1` with `advance`, within the budget.
    pub(crate) fn interval(
        &self,
        t0: f64,
        t1: f64,
        advance: impl FnOnce() -> Result<()>,
    ) -> Result<()> {
        self.used.set(0);
        let r = advance();
        let used = self.used.get();
        if used > crate::limits::MAX_INTERVAL_CONTACT_WORK {
            return Err(Error::param(
                "sample_rate_hz",
                1.0 / (t1 - t0),
                format!(
                    "one output interval (at {t0:e} s) needs more than {:e} units of contact-law work (its evaluation cost {} per force): an interval cannot be cancelled, so this is refused; raise the sample rate, take fewer substeps, or use a law with fewer cells",
                    crate::limits::MAX_INTERVAL_CONTACT_WORK as f64,
                    self.cost
                ),
            ));
        }
        r
    }
}

/// When the next observer call is due (shared by every time-domain run loop).
pub(crate) struct Cadence {
    /// The work of one right-hand-side evaluation.
    dim: u64,
    /// Samples and evaluations at the last call; `None` before the first.
    last: Option<(u64, u64)>,
    samples: u64,
}

impl Cadence {
    /// The cadence of a run whose right-hand side costs `work` units per evaluation (the
    /// models' [`derivative_work`](crate::system::StateSpaceModel::derivative_work) and the
    /// contact laws' evaluation cost).
    pub(crate) fn new(work: u64) -> Self {
        Self {
            dim: work.max(1),
            last: None,
            samples: 0,
        }
    }

    /// Called once per sample with the integrator's running count of evaluations; true on the
    /// first sample and whenever a call is due.
    pub(crate) fn due(&mut self, evaluations: u64) -> bool {
        self.samples += 1;
        let due = match self.last {
            None => true,
            Some((s, e)) => {
                let work = evaluations.saturating_sub(e).saturating_mul(self.dim);
                self.samples - s >= OBSERVE_EVERY || work >= OBSERVE_WORK
            }
        };
        if due {
            self.last = Some((self.samples, evaluations));
        }
        due
    }

    /// Called once per sample `k` of a run of `n_settle` settling and `n_rec` recorded
    /// samples: reports the stage and its progress to `observer` when a call is due.
    pub(crate) fn report<O: Observer + ?Sized>(
        &mut self,
        observer: &mut O,
        evaluations: u64,
        k: u64,
        (n_settle, n_rec): (u64, u64),
        sample: Option<&Sample>,
    ) -> Result<()> {
        if !self.due(evaluations) {
            return Ok(());
        }
        Self::progress(
            observer,
            k,
            (n_settle, n_rec),
            sample.map(std::slice::from_ref).unwrap_or(&[]),
        )
    }

    /// Reports sample `k` of a run, the current sample of every contact, to `observer`.
    pub(crate) fn progress<O: Observer + ?Sized>(
        observer: &mut O,
        k: u64,
        (n_settle, n_rec): (u64, u64),
        contacts: &[Sample],
    ) -> Result<()> {
        let (stage, done, of) = if k >= n_settle {
            (Stage::Recording, k - n_settle, n_rec)
        } else {
            (Stage::Settling, k, n_settle)
        };
        observe::check(
            observer,
            "run",
            Progress::of_contacts(stage, done, of, contacts),
        )
    }
}

/// The sample loop of the wheel-set and lateral runs, over any integrator, its observer paced
/// by `work`, the work of one evaluation of `sys` (as [`Cadence::new`] counts it): for each of the
/// `n_settle + n_rec` samples at `k · dt`, `check(t)` (the excitations), `sample(k, t, y,
/// recording, contacts)` (the contact state, kept when recording; when the observer's report
/// is due, every contact's [`Sample`] pushed into `contacts`), the report, then one output
/// interval within the contact-law budget. Returns the integrator's work.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_loop<S: OdeSystem, I: Integrator, O: Observer + ?Sized>(
    sys: &S,
    integrator: &I,
    plan: &I::Plan,
    budget: &IntervalBudget,
    work: u64,
    y: &mut [f64],
    (dt, n_settle, n_rec): (f64, u64, u64),
    observer: &mut O,
    mut check: impl FnMut(f64) -> Result<()>,
    mut sample: impl FnMut(u64, f64, &[f64], bool, Option<&mut Vec<Sample>>) -> Result<()>,
) -> Result<StepStats> {
    let total = n_settle + n_rec;
    let mut ws = integrator.workspace(sys.dim());
    let mut cadence = Cadence::new(work);
    let mut contacts = Vec::with_capacity(crate::linear::MAX_WHEELS);
    for k in 0..total {
        let t = k as f64 * dt;
        check(t)?;
        let due = cadence.due(integrator.stats(&ws).rhs_evaluations);
        contacts.clear();
        sample(k, t, y, k >= n_settle, due.then_some(&mut contacts))?;
        if due {
            Cadence::progress(observer, k, (n_settle, n_rec), &contacts)?;
        }
        if k + 1 < total {
            let t1 = (k + 1) as f64 * dt;
            budget.interval(t, t1, || integrator.advance(sys, plan, t, t1, y, &mut ws))?;
        }
    }
    Ok(integrator.stats(&ws))
}

/// The generic interaction solver: a wheel, a track and a contact law, stepped by an
/// integrator — the executor, with the models as the problem and the integrator as the
/// algorithm. Everything is monomorphised; the models are immutable and the mutable state lives
/// in the run. Borrowed models work too (`InteractionSolver::new(&wheel, &track, …)`).
///
/// With [`Rk4`](crate::integrate::Rk4), a point contact law and models that have a
/// [`FixedForm`](crate::system::FixedForm) (today the rational track of order 4 with the rigid
/// or the mass–spring wheel), a run is stepped in a fixed-size loop: the states in stack arrays,
/// the right-hand side inlined. Any other combination, a user's own model included, takes the
/// generic loop over slices; the two loops give bit-identical results.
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
/// use wheelrail::excitation::Sinusoid;
/// use wheelrail::integrate::Rk4;
/// use wheelrail::solver::{InteractionSolver, RunSettings};
/// use wheelrail::{presets, wheel::RigidWheel};
///
/// let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
/// let settings = RunSettings::builder().preload_n(100e3).sample_rate_hz(51_200.0).duration_s(0.05).build()?;
/// let run = solver.run(&Sinusoid::new(5e-6, 500.0)?, &settings)?;
/// assert!(run.min_force_n() > 0.0 && run.peak_force_n() > 100e3);
/// // the linear model (paper eq. 2) of the same run: the contact's tangent at the preload
/// let lin = solver.linearised(settings.preload_n())?.run(&Sinusoid::new(5e-6, 500.0)?, &settings)?;
/// assert!((lin.peak_force_n() / run.peak_force_n() - 1.0).abs() < 0.01);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct InteractionSolver<W, T, C, I> {
    wheel: W,
    track: T,
    contact: C,
    integrator: I,
}

impl<W, T, C, I> InteractionSolver<W, T, C, I> {
    /// Composes a solver.
    pub fn new(wheel: W, track: T, contact: C, integrator: I) -> Self {
        Self {
            wheel,
            track,
            contact,
            integrator,
        }
    }
    /// The wheel.
    pub fn wheel(&self) -> &W {
        &self.wheel
    }
    /// The track.
    pub fn track(&self) -> &T {
        &self.track
    }
    /// The contact law.
    pub fn contact(&self) -> &C {
        &self.contact
    }
    /// The integrator.
    pub fn integrator(&self) -> &I {
        &self.integrator
    }
    /// The same models with another contact law.
    pub fn with_contact<C2>(self, contact: C2) -> InteractionSolver<W, T, C2, I> {
        InteractionSolver::new(self.wheel, self.track, contact, self.integrator)
    }
    /// The same models with another integrator.
    pub fn with_integrator<I2>(self, integrator: I2) -> InteractionSolver<W, T, C, I2> {
        InteractionSolver::new(self.wheel, self.track, self.contact, integrator)
    }
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, I: Integrator> InteractionSolver<W, T, C, I> {
    /// The linear model of this solver at `preload_n` (paper eq. 2): the same wheel, track and
    /// integrator (borrowed) with the contact law's tangent at the preload.
    ///
    /// # Errors
    /// As [`ContactLaw::linearised`].
    pub fn linearised(
        &self,
        preload_n: f64,
    ) -> Result<InteractionSolver<&W, &T, LinearContact, &I>> {
        Ok(InteractionSolver::new(
            &self.wheel,
            &self.track,
            self.contact.linearised(preload_n)?,
            &self.integrator,
        ))
    }

    /// The fastest time scale of the coupled system linearised about `preload_n`, rad/s: the
    /// largest eigenvalue magnitude with the contact stiffness taken at twice the static
    /// compression (covering transient forces up to ≈ 2.8 W).
    ///
    /// # Errors
    /// A preload the contact law cannot carry; models whose realisations are invalid or too
    /// large ([`MAX_STATES`] states in all).
    pub fn coupled_max_rate(&self, preload_n: f64) -> Result<f64> {
        let (t, w) = self.realisations()?;
        self.max_rate(preload_n, &t, &w)
    }

    fn realisations(&self) -> Result<(StateSpace, StateSpace)> {
        let t = checked_state_space(&self.track, "track")?;
        let w = checked_state_space(&self.wheel, "wheel")?;
        crate::limits::check(
            "wheel + track",
            t.dim() + w.dim(),
            MAX_STATES,
            "states of the coupled model",
        )?;
        Ok((t, w))
    }

    fn max_rate(&self, preload_n: f64, t: &StateSpace, w: &StateSpace) -> Result<f64> {
        let d0 = coupled::carried(
            preload_n,
            self.contact.static_compression(preload_n)?,
            |d| self.contact.force(d),
        )?;
        let k = self
            .contact
            .stiffness(2.0 * d0)
            .max(self.contact.stiffness(d0));
        if !(k.is_finite() && k >= 0.0) {
            return Err(Error::input(
                "contact",
                format!("its stiffness near its static compression under the preload {:e} N is {k:e} N/m", preload_n),
            ));
        }
        let a = coupled_matrix(t, w, k);
        crate::system::coupled_max_rate(&a)
    }

    /// Runs the model under an excitation, recording everything.
    ///
    /// # Errors
    /// As [`InteractionSolver::run_with`].
    pub fn run<E: Excitation + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
    ) -> Result<Simulation> {
        self.run_with(excitation, settings, FullRecorder::default(), &mut Quiet)
    }

    /// Runs the model, keeping what `recorder` keeps.
    ///
    /// # Errors
    /// As [`InteractionSolver::run_with`].
    pub fn run_recorded<E: Excitation + ?Sized, R: Recorder>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        recorder: R,
    ) -> Result<R::Output> {
        self.run_with(excitation, settings, recorder, &mut Quiet)
    }

    /// Runs the model, keeping what `recorder` keeps and reporting progress (with the current
    /// sample, settling included) to `observer`, which may cancel.
    ///
    /// # Errors
    /// A preload the contact cannot carry; invalid or inconsistent models (a realisation of the
    /// wrong size, a static state that is not an equilibrium); an excitation that is not finite
    /// or beyond ±1 m, on a grid of times before the run and at every sample during it (at the
    /// integrator's stage times between samples it is not checked: a non-finite value there
    /// makes the run diverge); a step too coarse for the models ([`Error::SampleRateTooLow`]); more than
    /// [`MAX_TOTAL_STEPS`] integrator steps; a recorder that cannot hold the run; a diverging
    /// integration ([`Error::Diverged`]); [`Error::Cancelled`].
    pub fn run_with<E: Excitation + ?Sized, R: Recorder, O: Observer + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        recorder: R,
        observer: &mut O,
    ) -> Result<R::Output> {
        let (recorder, info, stats) = self.drive(excitation, settings, recorder, observer)?;
        recorder.finish(&info, stats)
    }

    /// The run of [`InteractionSolver::run_with`]: the recorder as the run left it, the run's
    /// information as it was begun with, the integrator's work.
    fn drive<E: Excitation + ?Sized, R: Recorder, O: Observer + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        mut recorder: R,
        observer: &mut O,
    ) -> Result<(R, RunInfo, StepStats)> {
        let w = settings.preload_n();
        let fs = settings.sample_rate_hz();
        let dt = 1.0 / fs;
        let (n_settle, n_rec) = (settings.settling_samples(), settings.recorded_samples());
        let total = n_settle + n_rec;
        let valid = self.track.valid_until_s();
        if (total.saturating_sub(1)) as f64 * dt > valid {
            return Err(Error::param(
                "duration_s",
                settings.duration_s(),
                format!(
                    "with the settling time the run lasts {:e} s, but the track model holds only for {valid:e} s (a moving contact would come too near the end of its rail)",
                    total.saturating_sub(1) as f64 * dt
                ),
            ));
        }
        check_finite(excitation, 0.0, total as f64 * dt, 1000)?;
        if self.contact.resolves_profile() {
            crate::excitation::check_zero(excitation, 0.0, total as f64 * dt, 1000)?;
        }
        let (t_ss, w_ss) = self.realisations()?;
        let sys = Coupled {
            wheel: &self.wheel,
            track: &self.track,
            contact: &self.contact,
            excitation,
            preload_n: w,
            n_track: t_ss.dim(),
            max_rate: self.max_rate(w, &t_ss, &w_ss)?,
            structure: (t_ss, w_ss),
            last_r: Cell::new((f64::NAN, 0.0)),
            last_f: Cell::new((f64::NAN.to_bits(), 0, 0.0)),
            cache_force: self.contact.evaluation_cost() > 1,
            budget: IntervalBudget::new(self.contact.evaluation_cost()),
        };
        let plan = checked_plan(&self.integrator, &sys, settings)?;
        let y = self.static_equilibrium(&sys, excitation)?;
        let info = RunInfo::new(fs, w, n_rec, n_settle as f64 * dt);
        recorder.begin(&info)?;
        // the work of one evaluation: the models' derivatives and the contact force
        let cadence = Cadence::new(
            self.track
                .derivative_work()
                .saturating_add(self.wheel.derivative_work())
                .saturating_add(self.contact.evaluation_cost().min(1 << 30)),
        );
        let run = RunLoop {
            sys: &sys,
            recorder: &mut recorder,
            observer,
            cadence,
            dt,
            n_settle,
            n_rec,
        };
        let stats = fixed::with_stepper(&sys, &self.integrator, plan, y, run)?;
        Ok((recorder, info, stats))
    }

    /// The static state under `W`, checked to be an equilibrium of the models' own equations.
    fn static_equilibrium<E: Excitation + ?Sized>(
        &self,
        sys: &Coupled<'_, W, T, C, E>,
        excitation: &E,
    ) -> Result<Vec<f64>> {
        let w = sys.preload_n;
        let nt = sys.n_track;
        let mut y = vec![0.0; sys.dim()];
        let d0 = coupled::carried(w, self.contact.static_compression_at(w, 0.0)?, |d| {
            self.contact.force_at(d, 0.0)
        })?;
        let (z, wh) = y.split_at_mut(nt);
        self.track.static_state(w, z);
        // a compliance in series with the contact carries the preload too
        let x_r0 = self.track.output(z) + self.track.contact_compliance_at(0.0) * w;
        let x_w0 = x_r0 + d0 + excitation.displacement_m(0.0);
        self.wheel.rest_state(x_w0, wh);
        let (t_ss, w_ss) = &sys.structure;
        at_rest(
            t_ss,
            z,
            w,
            "track",
            "its static_state is not an equilibrium under the preload",
        )?;
        at_rest(w_ss, wh, 0.0, "wheel", "its rest_state is not at rest")?;
        let x_w = self.wheel.output(wh);
        if !((x_w - x_w0).abs() <= 1e-9 * x_w0.abs().max(d0)) {
            return Err(Error::input(
                "wheel",
                format!("its rest_state gives a contact displacement of {x_w:e} m instead of the requested {x_w0:e} m"),
            ));
        }
        Ok(y)
    }
}

/// The one-contact case: `excitations` holds the one excitation, the output the one contact's.
impl<W: WheelModel, T: TrackModel, C: ContactLaw, I: Integrator> TimeDomainSolver
    for InteractionSolver<W, T, C, I>
{
    fn contacts(&self) -> usize {
        1
    }

    fn run_contacts<R: Recorder + Clone, O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        recorder: R,
        observer: &mut O,
    ) -> Result<Run<R::Output>> {
        crate::error::validate::same_len("excitations", excitations.len(), 1)?;
        let (recorder, info, stats) = self.drive(excitations[0], settings, recorder, observer)?;
        let output = recorder.finish(&info, stats)?;
        Ok(Run::new(info, stats, vec![output]))
    }
}

/// The sample loop of [`InteractionSolver::run_with`], over any [`Stepper`].
struct RunLoop<'r, 's, 'a, W, T, C, E: ?Sized, R, O: ?Sized> {
    sys: &'s Coupled<'a, W, T, C, E>,
    recorder: &'r mut R,
    observer: &'r mut O,
    cadence: Cadence,
    dt: f64,
    n_settle: u64,
    n_rec: u64,
}

impl<W, T, C, E, R, O> Drive for RunLoop<'_, '_, '_, W, T, C, E, R, O>
where
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    E: Excitation + ?Sized,
    R: Recorder,
    O: Observer + ?Sized,
{
    fn drive<S: Stepper>(self, mut st: S) -> Result<StepStats> {
        let RunLoop {
            sys,
            recorder,
            observer,
            mut cadence,
            dt,
            n_settle,
            n_rec,
        } = self;
        let total = n_settle + n_rec;
        // Samples are stepped in blocks and recorded after each block (each sample's contact
        // state and evaluation count are kept; the fixed-size loop takes the contact force of a
        // sample from the first stage of the step after it), so that the stepping loop runs
        // without the recorder's and the observer's work between its steps. The
        // recorder and the observer see the same samples, in the same order, with the same
        // values as when each sample is recorded before the next step, and an error of a step
        // is returned after the samples before it are recorded, as it would be then. A block
        // ends early once it has done a quarter of the work between observer calls; a costly
        // contact law (whose force the recording shares with the next step's first evaluation)
        // records sample by sample.
        let block = if sys.cache_force { 1 } else { BLOCK };
        let block_work = OBSERVE_WORK / 4 / (sys.dim().max(1) as u64);
        // per sample: the contact state and the evaluations before it
        let mut kept = [((0.0, 0.0, 0.0, 0.0, 0.0), 0u64); BLOCK];
        let mut i = 0;
        while i < total {
            let m = (block as u64).min(total - i) as usize;
            let (m, failed) = st.step_block(i, dt, block_work, &mut kept[..m]);
            for (j, &((x_r, x_w, r, d, f), work)) in kept[..m].iter().enumerate() {
                let k = i + j as u64;
                let tk = k as f64 * dt;
                // checked at every sample, as on the grid before the run
                crate::excitation::check_value(tk, r)?;
                if !f.is_finite() {
                    return Err(Error::Diverged {
                        time_s: tk,
                        reason: "non-finite contact force",
                    });
                }
                let sample = Sample::new(tk, f, d, x_w, x_r, r);
                let recording = k >= n_settle;
                if recording {
                    recorder.record(&sample);
                }
                cadence.report(observer, work, k, (n_settle, n_rec), Some(&sample))?;
            }
            if let Some(e) = failed {
                return Err(e);
            }
            i += m as u64;
            // the block's last step, taken after its samples are recorded
            if i < total {
                let ti = (i - 1) as f64 * dt;
                st.advance(ti, i as f64 * dt)?;
            }
        }
        Ok(st.stats())
    }
}

/// The integrator's plan for a run with `settings`, checked against [`MAX_TOTAL_STEPS`]; a fixed
/// step too coarse for the models is reported as the sample rate it would need.
pub(crate) fn checked_plan<I: Integrator, S: OdeSystem>(
    integrator: &I,
    sys: &S,
    settings: &RunSettings,
) -> Result<I::Plan> {
    let fs = settings.sample_rate_hz();
    let plan = integrator.plan(sys, 1.0 / fs).map_err(|e| match e {
        Error::StepTooCoarse {
            step_s,
            max_frequency_hz,
            max_step_s,
        } => Error::SampleRateTooLow {
            sample_rate_hz: fs,
            min_sample_rate_hz: fs * step_s / max_step_s,
            max_frequency_hz,
        },
        // the integrator names its own argument; in a run it is the sample interval
        Error::TooLarge {
            name,
            requested,
            limit,
            what,
            ..
        } if name == "output_step_s" => Error::param(
            "sample_rate_hz",
            fs,
            format!(
                "the coupled model's fastest time scale ({:e} Hz) needs {requested:e} {what} at this rate, more than the limit {limit:e}: raise the sample rate to at least {:e} Hz, or look for an unphysically stiff or light part of the wheel or track",
                sys.max_rate_rad_per_s() / (2.0 * std::f64::consts::PI),
                fs * requested / limit
            ),
        ),
        other => other,
    })?;
    if let Some(per) = integrator.steps_per_output(&plan) {
        let steps = per as f64 * (settings.settling_samples() + settings.recorded_samples()) as f64;
        if steps > MAX_TOTAL_STEPS as f64 {
            return Err(Error::TooLarge {
                name: "duration_s".into(),
                value: settings.duration_s(),
                what: "integrator steps",
                requested: steps,
                limit: MAX_TOTAL_STEPS as f64,
            });
        }
    }
    Ok(plan)
}

/// Checks `A x + B u ≈ 0` relative to the size of its terms.
fn at_rest(ss: &StateSpace, x: &[f64], u: f64, name: &str, reason: &str) -> Result<()> {
    let xv = DVector::from_column_slice(x);
    let dx = ss.a() * &xv + ss.b() * u;
    let scale = ss.a().abs() * xv.abs() + ss.b().abs() * u.abs();
    let ok = x.iter().all(|v| v.is_finite())
        && dx
            .iter()
            .zip(scale.iter())
            .all(|(d, s)| d.abs() <= 1e-9 * s + f64::MIN_POSITIVE);
    if ok {
        Ok(())
    } else {
        Err(Error::input(name, reason))
    }
}
