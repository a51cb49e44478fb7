//! Progress reports and cancellation for the calls that may run long.
//!
//! Time-domain runs, rational fits, studies and sweeps take an [`Observer`] (the `…_observed`
//! variants of their methods). It is called regularly — every few hundred samples of a run,
//! settling included, once per iteration of a fit, once per run of a study — with a [`Progress`];
//! returning [`ControlFlow::Break`] stops the call with [`Error::Cancelled`](crate::Error::Cancelled).
//! Parallel sweeps take a [`SweepObserver`], which is shared between threads.
//!
//! ```
//! use std::ops::ControlFlow;
//! use wheelrail::excitation::Smooth;
//! use wheelrail::integrate::Rk4;
//! use wheelrail::observe::Progress;
//! use wheelrail::solver::{FullRecorder, InteractionSolver, RunSettings};
//! use wheelrail::{presets, wheel::RigidWheel};
//!
//! let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
//! let settings = RunSettings::builder().preload_n(50e3).sample_rate_hz(20_000.0).duration_s(1.0).build()?;
//! // stop after a tenth of the run
//! let mut stop_early = |p: &Progress<'_>| if p.fraction_done() > 0.1 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) };
//! let e = solver.run_with(&Smooth, &settings, FullRecorder::default(), &mut stop_early).unwrap_err();
//! assert!(matches!(e, wheelrail::Error::Cancelled { .. }));
//! # Ok::<(), wheelrail::Error>(())
//! ```

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

/// The state of the contact at one output sample.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Sample {
    /// Time, s.
    pub time_s: f64,
    /// Contact force `F`, N.
    pub force_n: f64,
    /// Contact compression `d = x_w − x_r − r`, m.
    pub compression_m: f64,
    /// Wheel displacement at the contact `x_w`, m (downward).
    pub wheel_displacement_m: f64,
    /// Rail displacement `x_r`, m (downward).
    pub rail_displacement_m: f64,
    /// The excitation `r`, m.
    pub excitation_m: f64,
    /// Lateral (creep) force on the rail `F_y`, N (0 at a vertical-only contact).
    pub lateral_force_n: f64,
    /// Lateral displacement of the wheel at the contact, m (0 at a vertical-only contact).
    pub wheel_lateral_m: f64,
    /// Lateral displacement of the rail at the contact, m (0 at a vertical-only contact).
    pub rail_lateral_m: f64,
}

impl Sample {
    /// A sample (for recorders tested outside a run).
    pub fn new(
        time_s: f64,
        force_n: f64,
        compression_m: f64,
        wheel_displacement_m: f64,
        rail_displacement_m: f64,
        excitation_m: f64,
    ) -> Self {
        Self {
            time_s,
            force_n,
            compression_m,
            wheel_displacement_m,
            rail_displacement_m,
            excitation_m,
            lateral_force_n: 0.0,
            wheel_lateral_m: 0.0,
            rail_lateral_m: 0.0,
        }
    }

    /// The same sample with the lateral channels of a vertical–lateral contact: the creep
    /// force on the rail `F_y`, N, and the wheel's and the rail's lateral displacements at the
    /// contact, m.
    #[must_use]
    pub fn with_lateral(
        mut self,
        lateral_force_n: f64,
        wheel_lateral_m: f64,
        rail_lateral_m: f64,
    ) -> Self {
        self.lateral_force_n = lateral_force_n;
        self.wheel_lateral_m = wheel_lateral_m;
        self.rail_lateral_m = rail_lateral_m;
        self
    }
}

/// What a long call is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Stage {
    /// A run's settling time, before recording starts.
    Settling,
    /// A run's recorded part.
    Recording,
    /// A rational fit (one report per iteration).
    Fitting,
    /// A study point (one report per time-domain run).
    Study,
}

/// A progress report.
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    stage: Stage,
    done: u64,
    total: u64,
    contacts: &'a [Sample],
}

impl<'a> Progress<'a> {
    pub(crate) fn new(stage: Stage, done: u64, total: u64, sample: Option<&'a Sample>) -> Self {
        Self::of_contacts(
            stage,
            done,
            total,
            sample.map(std::slice::from_ref).unwrap_or(&[]),
        )
    }

    /// A report of a run with the current sample of every contact.
    pub(crate) fn of_contacts(stage: Stage, done: u64, total: u64, contacts: &'a [Sample]) -> Self {
        Self {
            stage,
            done,
            total,
            contacts,
        }
    }

    /// What the call is doing.
    pub fn stage(&self) -> Stage {
        self.stage
    }

    /// Units of work done in this stage (samples, iterations, runs).
    pub fn done(&self) -> u64 {
        self.done
    }

    /// Units of work in this stage (an upper bound for iterative stages).
    pub fn total(&self) -> u64 {
        self.total
    }

    /// `done / total`, in `[0, 1]`.
    pub fn fraction_done(&self) -> f64 {
        if self.total == 0 {
            1.0
        } else {
            (self.done as f64 / self.total as f64).min(1.0)
        }
    }

    /// The current sample of a time-domain run (force, displacements, excitation): of its
    /// first contact ([`Progress::contacts`]).
    pub fn sample(&self) -> Option<&'a Sample> {
        self.contacts.first()
    }

    /// The current sample of every contact of a time-domain run, at the same time: one for a
    /// single wheel and for a lateral run (its vertical contact; the wheel and rail
    /// displacements are vertical, at the contact), one per wheel of a wheel set (wheel 0 the
    /// leading; the rail's displacement under each wheel). Empty outside a run.
    pub fn contacts(&self) -> &'a [Sample] {
        self.contacts
    }
}

/// Watches a long call and may cancel it.
pub trait Observer {
    /// Called regularly; `ControlFlow::Break(())` cancels the call.
    fn observe(&mut self, progress: &Progress<'_>) -> ControlFlow<()>;
}

impl<F: FnMut(&Progress<'_>) -> ControlFlow<()>> Observer for F {
    fn observe(&mut self, progress: &Progress<'_>) -> ControlFlow<()> {
        self(progress)
    }
}

/// An observer that never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Observer for Quiet {
    fn observe(&mut self, _: &Progress<'_>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// An observer that cancels once a wall-clock budget is spent.
///
/// ```
/// use std::time::Duration;
/// use wheelrail::observe::{Deadline, Observer};
/// let d = Deadline::after(Duration::from_secs(3600));
/// assert!(!d.expired());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Deadline {
    end: Instant,
}

impl Deadline {
    /// A deadline `budget` from now.
    pub fn after(budget: Duration) -> Self {
        Self {
            end: Instant::now() + budget,
        }
    }

    /// Whether the budget is spent.
    pub fn expired(&self) -> bool {
        Instant::now() >= self.end
    }

    fn flow(&self) -> ControlFlow<()> {
        if self.expired() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

impl Observer for Deadline {
    fn observe(&mut self, _: &Progress<'_>) -> ControlFlow<()> {
        self.flow()
    }
}

impl SweepObserver for Deadline {
    fn point_done(&self, _: usize, _: usize, _: usize) -> ControlFlow<()> {
        self.flow()
    }
    fn poll(&self) -> ControlFlow<()> {
        self.flow()
    }
}

/// Watches a sweep, possibly from several threads at once.
pub trait SweepObserver: Sync {
    /// Called when point `index` has finished (points may finish in any order), with the number
    /// of points done so far and the total; `Break` stops the sweep.
    fn point_done(&self, index: usize, done: usize, total: usize) -> ControlFlow<()>;

    /// Polled regularly while points run; `Break` cancels the running points too.
    fn poll(&self) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl SweepObserver for Quiet {
    fn point_done(&self, _: usize, _: usize, _: usize) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

impl<F: Fn(usize, usize, usize) -> ControlFlow<()> + Sync> SweepObserver for F {
    fn point_done(&self, index: usize, done: usize, total: usize) -> ControlFlow<()> {
        self(index, done, total)
    }
}

/// The [`Observer`] a sweep hands to the runs of one point: it polls the sweep's observer.
pub(crate) struct PollSweep<'a, S: SweepObserver + ?Sized>(pub &'a S);

impl<S: SweepObserver + ?Sized> Observer for PollSweep<'_, S> {
    fn observe(&mut self, _: &Progress<'_>) -> ControlFlow<()> {
        self.0.poll()
    }
}

/// Calls `observer` and turns a `Break` into [`Error::Cancelled`](crate::Error::Cancelled).
pub(crate) fn check<O: Observer + ?Sized>(
    observer: &mut O,
    task: &'static str,
    progress: Progress<'_>,
) -> crate::Result<()> {
    match observer.observe(&progress) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => Err(crate::Error::Cancelled {
            task,
            done: progress.done,
            total: progress.total,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadline_expires() {
        let mut d = Deadline::after(Duration::ZERO);
        assert!(d.expired());
        let p = Progress::new(Stage::Fitting, 1, 10, None);
        assert!(d.observe(&p).is_break());
        assert!(check(&mut d, "fit", p).is_err());
        assert!(check(&mut Quiet, "fit", p).is_ok());
        assert!((p.fraction_done() - 0.1).abs() < 1e-15);
    }
}
