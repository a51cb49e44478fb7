//! The one result of a time-domain run of any number of contacts, and the trait every
//! time-domain solver implements.

use super::{FullRecorder, Recorder, RunInfo, RunSettings, Simulation};
use crate::error::Result;
use crate::excitation::Excitation;
use crate::integrate::StepStats;
use crate::observe::{Observer, Quiet};

/// What a run of one or more contacts kept: one recorder's output per contact, in the order of
/// the contacts (the wheels of a [`WheelSetSolver`](super::WheelSetSolver) from its first
/// offset; the one contact of an [`InteractionSolver`](super::InteractionSolver) or a
/// [`LateralSolver`](crate::lateral::LateralSolver)), with the run's sample rate, preload,
/// start time and integrator work.
///
/// `Run<Simulation>` is the full record of every contact ([`TimeDomainSolver::run_all`]);
/// `Run<PeakSummary>` or `Run<BandSummary>` their peaks or band spectra in constant memory.
///
/// ```
/// use wheelrail::excitation::{Excitation, Sinusoid};
/// use wheelrail::integrate::Rk4;
/// use wheelrail::solver::{InteractionSolver, RunSettings, TimeDomainSolver};
/// use wheelrail::{presets, wheel::RigidWheel};
///
/// let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
/// let settings = RunSettings::builder().preload_n(100e3).sample_rate_hz(51_200.0).duration_s(0.02).build()?;
/// let sine = Sinusoid::new(5e-6, 500.0)?;
/// let run = solver.run_all(&[&sine as &dyn Excitation], &settings)?;
/// assert_eq!(run.contact_count(), 1);
/// // the one contact's record is the single-wheel run's, bit for bit
/// assert_eq!(run[0].force_n(), solver.run(&sine, &settings)?.force_n());
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Run<T> {
    info: RunInfo,
    stats: StepStats,
    contacts: Vec<T>,
}

impl<T> Run<T> {
    /// A run's outputs `contacts`, begun with `info` (of its first contact), with the
    /// integrator's work `stats`.
    pub(crate) fn new(info: RunInfo, stats: StepStats, contacts: Vec<T>) -> Self {
        Self {
            info: info.with_contact(0, contacts.len().max(1)),
            stats,
            contacts,
        }
    }
    /// Number of contacts (at least 1).
    pub fn contact_count(&self) -> usize {
        self.contacts.len()
    }
    /// Every contact's output, in the order of the contacts.
    pub fn contacts(&self) -> &[T] {
        &self.contacts
    }
    /// Contact `i`'s output; `None` for `i ≥ contact_count()`.
    pub fn contact(&self, i: usize) -> Option<&T> {
        self.contacts.get(i)
    }
    /// The outputs, in the order of the contacts.
    pub fn into_contacts(self) -> Vec<T> {
        self.contacts
    }
    /// The run's information as its recorders were told it (of contact 0).
    pub fn info(&self) -> &RunInfo {
        &self.info
    }
    /// Output sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.info.sample_rate_hz
    }
    /// Static load of each contact, N.
    pub fn preload_n(&self) -> f64 {
        self.info.preload_n
    }
    /// Time of the first recorded sample (the settling time), s.
    pub fn start_time_s(&self) -> f64 {
        self.info.start_time_s
    }
    /// Samples recorded per contact.
    pub fn recorded_samples(&self) -> u64 {
        self.info.recorded_samples
    }
    /// The integrator's work over the whole run (all contacts together).
    pub fn stats(&self) -> StepStats {
        self.stats
    }
    /// The outputs in the order of the contacts.
    pub fn iter(&self) -> std::slice::Iter<'_, T> {
        self.contacts.iter()
    }
}

impl<T> std::ops::Index<usize> for Run<T> {
    type Output = T;
    /// Contact `i`'s output (panics for `i ≥ contact_count()`, like slice indexing).
    fn index(&self, i: usize) -> &T {
        &self.contacts[i]
    }
}

impl<T> IntoIterator for Run<T> {
    type Item = T;
    type IntoIter = std::vec::IntoIter<T>;
    fn into_iter(self) -> Self::IntoIter {
        self.contacts.into_iter()
    }
}

impl<'a, T> IntoIterator for &'a Run<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.contacts.iter()
    }
}

/// A time-domain solver of one or more contacts: the one run protocol of
/// [`InteractionSolver`](super::InteractionSolver) (one wheel, any track),
/// [`WheelSetSolver`](super::WheelSetSolver) (several wheels on one moving-load rail) and
/// [`LateralSolver`](crate::lateral::LateralSolver) (one vertical–lateral contact), so that one
/// function runs any configuration with the same recorders and observer.
///
/// Each contact meets its own excitation and is kept by its own copy of the recorder, told
/// which contact it keeps ([`RunInfo::contact`], [`RunInfo::contacts`]) and whether its
/// samples carry lateral channels ([`RunInfo::lateral`]); the observer sees every contact's
/// current sample ([`Progress::contacts`](crate::observe::Progress::contacts)) and may
/// cancel. The samples of a one-contact solver are those of its own `run_with`, bit for bit.
///
/// ```
/// use wheelrail::excitation::{Excitation, Sinusoid};
/// use wheelrail::integrate::Rk4;
/// use wheelrail::observe::Quiet;
/// use wheelrail::solver::{PeakRecorder, RunSettings, TimeDomainSolver, WheelSetSolver};
/// use wheelrail::track::MovingLoadRail;
/// use wheelrail::{presets, wheel::RigidWheel};
///
/// /// The largest force of any contact, whatever the configuration.
/// fn peak<S: TimeDomainSolver>(s: &S, e: &[&dyn Excitation], st: &RunSettings) -> wheelrail::Result<f64> {
///     let run = s.run_contacts(e, st, PeakRecorder::default(), &mut Quiet)?;
///     Ok(run.iter().map(|p| p.peak_force_n()).fold(f64::NEG_INFINITY, f64::max))
/// }
/// let rail = MovingLoadRail::builder().bays(40).max_frequency_hz(1500.0).speed_m_per_s(20.0).build()?;
/// let set = WheelSetSolver::new(RigidWheel::default(), rail, presets::hertz(), Rk4::default(), vec![0.0, -2.5])?;
/// let st = RunSettings::builder().preload_n(100e3).sample_rate_hz(5120.0).duration_s(0.05).build()?;
/// let sine = Sinusoid::new(5e-6, 200.0)?;
/// assert!(peak(&set, &[&sine, &sine], &st)? > 100e3);
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub trait TimeDomainSolver {
    /// Number of contacts, the number of excitations a run takes.
    fn contacts(&self) -> usize;

    /// Runs every contact `i` on `excitations[i]` under `settings`, each kept by its own copy
    /// of `recorder`, reporting progress to `observer`, which may cancel.
    ///
    /// # Errors
    /// Not one excitation per contact ([`Error::LengthMismatch`](crate::Error::LengthMismatch)
    /// naming `excitations`); the solver's own run errors; a recorder that cannot hold the
    /// run (its limits count the samples of every contact) or form its result;
    /// [`Error::Cancelled`](crate::Error::Cancelled).
    fn run_contacts<R: Recorder + Clone, O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        recorder: R,
        observer: &mut O,
    ) -> Result<Run<R::Output>>;

    /// Runs every contact on its excitation, recording everything.
    ///
    /// # Errors
    /// As [`TimeDomainSolver::run_contacts`].
    fn run_all(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
    ) -> Result<Run<Simulation>> {
        self.run_contacts(excitations, settings, FullRecorder::default(), &mut Quiet)
    }
}
