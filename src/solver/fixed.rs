//! The run loop's steppers: the generic one (any integrator, any model, state vectors of a
//! run-time length) and the fixed-size RK4 loop for models with a [`FixedForm`], whose states
//! live in stack arrays and whose right-hand side is inlined, so that the compiler keeps them in
//! registers. The fixed loop repeats the generic loop's arithmetic operation for operation
//! (`Rk4::advance` over `Coupled::rhs`), so the two give bit-identical results.
//!
//! [`FixedForm`]: crate::system::FixedForm

// Index loops over the stage arrays read like the method's formulas.
#![allow(clippy::needless_range_loop)]

use super::coupled::{compression_m, Coupled};
use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::excitation::Excitation;
use crate::integrate::{check_advance, Integrator, OdeSystem, Rk4Plan, StepStats};
use crate::system::{Form, Part};
use crate::track::TrackModel;
use crate::wheel::WheelModel;

/// What the run loop keeps of a sample until it records it: the contact state
/// `(x_r, x_w, r, d, F)` of [`Coupled::contact_from`] and the right-hand-side evaluations made
/// before the sample.
pub(crate) type Kept = ((f64, f64, f64, f64, f64), u64);

/// What the run loop needs of the state and its integrator.
pub(crate) trait Stepper {
    /// Advances the state from `t0` to `t1`.
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()>;
    /// The work counters so far.
    fn stats(&self) -> StepStats;
    /// Keeps samples `first, first + 1, …` (at times `k · dt`) in `kept`, one per entry, and
    /// steps from each to the next, but not beyond the last: the block ends early after the
    /// sample at which more than `block_work` evaluations were made since its first. Returns
    /// how many samples were kept and the error of a step that failed (the samples before it
    /// are kept).
    fn step_block(
        &mut self,
        first: u64,
        dt: f64,
        block_work: u64,
        kept: &mut [Kept],
    ) -> (usize, Option<Error>);
}

/// Any integrator on the state vector.
pub(crate) struct Generic<'s, 'a, W, T, C, E: ?Sized, I: Integrator> {
    pub sys: &'s Coupled<'a, W, T, C, E>,
    pub integrator: &'s I,
    pub plan: I::Plan,
    pub y: Vec<f64>,
    pub ws: I::Workspace,
}

impl<W, T, C, E, I> Stepper for Generic<'_, '_, W, T, C, E, I>
where
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    E: Excitation + ?Sized,
    I: Integrator,
{
    #[inline(always)]
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()> {
        let (sys, plan, y, ws) = (self.sys, &self.plan, &mut self.y, &mut self.ws);
        let integrator = self.integrator;
        sys.budget
            .interval(t0, t1, || integrator.advance(sys, plan, t0, t1, y, ws))
    }
    #[inline(always)]
    fn stats(&self) -> StepStats {
        self.integrator.stats(&self.ws)
    }
    fn step_block(
        &mut self,
        first: u64,
        dt: f64,
        block_work: u64,
        kept: &mut [Kept],
    ) -> (usize, Option<Error>) {
        let mut m = kept.len();
        let mut j = 0;
        while j < m {
            let ti = (first + j as u64) as f64 * dt;
            let work = self.stats().rhs_evaluations;
            kept[j] = (self.sys.contact_state(ti, &self.y), work);
            j += 1;
            if work.saturating_sub(kept[0].1) > block_work {
                m = j;
            }
            if j < m {
                if let Err(e) = self.advance(ti, (first + j as u64) as f64 * dt) {
                    return (j, Some(e));
                }
            }
        }
        (m, None)
    }
}

/// The classical RK4 method on a track of `NT` and a wheel of `NW` states in stack arrays.
pub(crate) struct FixedRk4<'s, 'a, P, Q, const NT: usize, const NW: usize, W, T, C, E: ?Sized> {
    sys: &'s Coupled<'a, W, T, C, E>,
    track: P,
    wheel: Q,
    z: [f64; NT],
    w: [f64; NW],
    plan: Rk4Plan,
    stats: StepStats,
}

impl<'s, 'a, P, Q, const NT: usize, const NW: usize, W, T, C, E>
    FixedRk4<'s, 'a, P, Q, NT, NW, W, T, C, E>
where
    P: Part<NT>,
    Q: Part<NW>,
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    E: Excitation + ?Sized,
{
    /// The loop from the state `y` (`None` if `y` is not of `NT + NW` states).
    fn new(
        sys: &'s Coupled<'a, W, T, C, E>,
        track: P,
        wheel: Q,
        y: &[f64],
        plan: Rk4Plan,
    ) -> Option<Self> {
        if sys.n_track != NT || y.len() != NT + NW {
            return None;
        }
        let (z, w) = y.split_at(NT);
        Some(Self {
            sys,
            track,
            wheel,
            z: z.try_into().ok()?,
            w: w.try_into().ok()?,
            plan,
            stats: StepStats::default(),
        })
    }

    /// `Coupled::contact_from` of the state `(z, w)` at `t`, where the excitation is `r` (the
    /// track has no series compliance): `(x_r, x_w, r, d, F)`.
    #[inline(always)]
    fn contact(&self, t: f64, r: f64, z: &[f64; NT], w: &[f64; NW]) -> (f64, f64, f64, f64, f64) {
        let (x_r, x_w) = (self.track.output(z), self.wheel.output(w));
        let d = compression_m(x_w, x_r, r);
        (x_r, x_w, r, d, self.sys.point_force(t, d, 0.0))
    }

    /// The derivatives under the contact force `f`.
    #[inline(always)]
    fn driven(&self, f: f64, z: &[f64; NT], w: &[f64; NW], dz: &mut [f64; NT], dw: &mut [f64; NW]) {
        self.track.derivative(z, f, dz);
        self.wheel.derivative(w, self.sys.preload_n - f, dw);
    }

    /// `Coupled::rhs` at `t`, where the excitation is `r`.
    #[inline(always)]
    fn rhs(
        &self,
        t: f64,
        r: f64,
        z: &[f64; NT],
        w: &[f64; NW],
        dz: &mut [f64; NT],
        dw: &mut [f64; NW],
    ) {
        self.driven(self.contact(t, r, z, w).4, z, w, dz, dw);
    }

    /// `Rk4::advance` of `(z, w)` from `t0`, where the excitation is `r0` and the contact
    /// force `f0`, to `t1`; returns the excitation at `t1`. The excitation is a function of
    /// time alone: each time's value is computed once and handed on (the end of a substep is
    /// the start of the next).
    #[inline(always)]
    fn rk4(
        &self,
        z: &mut [f64; NT],
        w: &mut [f64; NW],
        t0: f64,
        t1: f64,
        (r0, f0): (f64, f64),
    ) -> f64 {
        let excitation = self.sys.excitation;
        let substeps = self.plan.substeps();
        let h = (t1 - t0) / substeps as f64;
        let (mut k1z, mut k2z, mut k3z, mut k4z, mut tz) =
            ([0.0; NT], [0.0; NT], [0.0; NT], [0.0; NT], [0.0; NT]);
        let (mut k1w, mut k2w, mut k3w, mut k4w, mut tw) =
            ([0.0; NW], [0.0; NW], [0.0; NW], [0.0; NW], [0.0; NW]);
        let mut r = r0;
        for i in 0..substeps {
            let t = t0 + i as f64 * h;
            let t_end = if i + 1 == substeps {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            if i == 0 {
                self.driven(f0, z, w, &mut k1z, &mut k1w);
            } else {
                self.rhs(t, r, z, w, &mut k1z, &mut k1w);
            }
            for j in 0..NT {
                tz[j] = z[j] + 0.5 * h * k1z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + 0.5 * h * k1w[j];
            }
            let t_mid = t + 0.5 * h;
            let r_mid = excitation.displacement_m(t_mid);
            self.rhs(t_mid, r_mid, &tz, &tw, &mut k2z, &mut k2w);
            for j in 0..NT {
                tz[j] = z[j] + 0.5 * h * k2z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + 0.5 * h * k2w[j];
            }
            self.rhs(t_mid, r_mid, &tz, &tw, &mut k3z, &mut k3w);
            for j in 0..NT {
                tz[j] = z[j] + h * k3z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + h * k3w[j];
            }
            r = excitation.displacement_m(t_end);
            self.rhs(t_end, r, &tz, &tw, &mut k4z, &mut k4w);
            for j in 0..NT {
                z[j] += h / 6.0 * (k1z[j] + 2.0 * (k2z[j] + k3z[j]) + k4z[j]);
            }
            for j in 0..NW {
                w[j] += h / 6.0 * (k1w[j] + 2.0 * (k2w[j] + k3w[j]) + k4w[j]);
            }
        }
        r
    }

    /// The error of a state that is not finite after the step to `t1`.
    #[inline(always)]
    fn check_finite(z: &[f64; NT], w: &[f64; NW], t1: f64) -> Result<()> {
        if z.iter().all(|v| v.is_finite()) && w.iter().all(|v| v.is_finite()) {
            return Ok(());
        }
        Err(Error::Diverged {
            time_s: t1,
            reason: "non-finite state",
        })
    }

    /// Counts `steps` samples' steps.
    #[inline(always)]
    fn count(&mut self, steps: u64) {
        let substeps = self.plan.substeps() as u64;
        self.stats.accepted_steps += steps * substeps;
        self.stats.rhs_evaluations += steps * 4 * substeps;
    }
}

impl<P, Q, const NT: usize, const NW: usize, W, T, C, E> Stepper
    for FixedRk4<'_, '_, P, Q, NT, NW, W, T, C, E>
where
    P: Part<NT>,
    Q: Part<NW>,
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    E: Excitation + ?Sized,
{
    /// `Rk4::advance`.
    #[inline(always)]
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()> {
        check_advance(self.sys, t0, t1, NT + NW, NT + NW)?;
        self.plan.check_step(t0, t1)?;
        let (mut z, mut w) = (self.z, self.w);
        let r0 = self.sys.excitation_at(t0);
        let f0 = self.contact(t0, r0, &z, &w).4;
        self.rk4(&mut z, &mut w, t0, t1, (r0, f0));
        (self.z, self.w) = (z, w);
        Self::check_finite(&z, &w, t1)?;
        self.count(1);
        Ok(())
    }

    #[inline(always)]
    fn stats(&self) -> StepStats {
        self.stats
    }

    /// The generic block of [`Generic::step_block`], with the state kept in registers across
    /// it. Its steps' times are the run loop's `k · dt`, forward and of one sample interval, the
    /// steps the plan was made for: the checks of `advance` hold by construction. Each sample
    /// costs the same `4 × substeps` evaluations, so where the block ends is known before it
    /// starts.
    #[inline(always)]
    fn step_block(
        &mut self,
        first: u64,
        dt: f64,
        block_work: u64,
        kept: &mut [Kept],
    ) -> (usize, Option<Error>) {
        let per_sample = 4 * self.plan.substeps() as u64;
        // the block ends after the first sample `j` with `j · per_sample > block_work`
        let m = kept
            .len()
            .min((block_work / per_sample.max(1)).saturating_add(2) as usize);
        let work = self.stats.rhs_evaluations;
        let (mut z, mut w) = (self.z, self.w);
        let mut t = first as f64 * dt;
        let mut r = self.sys.excitation_at(t);
        for j in 0..m {
            // the sample's contact state is the first stage's of the step from it
            let c = self.contact(t, r, &z, &w);
            kept[j] = (c, work + j as u64 * per_sample);
            if j + 1 == m {
                break;
            }
            let t_next = (first + j as u64 + 1) as f64 * dt;
            debug_assert!(self.plan.check_step(t, t_next).is_ok() && t_next > t);
            r = self.rk4(&mut z, &mut w, t, t_next, (r, c.4));
            if let Err(e) = Self::check_finite(&z, &w, t_next) {
                (self.z, self.w) = (z, w);
                self.count(j as u64);
                return (j + 1, Some(e));
            }
            t = t_next;
        }
        (self.z, self.w) = (z, w);
        self.count(m.saturating_sub(1) as u64);
        (m, None)
    }
}

/// Runs `drive` with the fixed-size loop if the integrator is RK4, the contact a point law, the
/// track time-invariant without a series compliance, and the models have fixed forms the loop
/// knows; else with the [`Generic`] stepper over the integrator's own `advance`.
pub(crate) fn with_stepper<W, T, C, E, I, D>(
    sys: &Coupled<'_, W, T, C, E>,
    integrator: &I,
    plan: I::Plan,
    y: Vec<f64>,
    drive: D,
) -> Result<StepStats>
where
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    E: Excitation + ?Sized,
    I: Integrator,
    D: Drive,
{
    let fixed = (!sys.cache_force && sys.is_plain())
        .then(|| integrator.classical_rk4(&plan))
        .flatten();
    if let (Some(rk4), Some(tf), Some(wf)) = (fixed, sys.track.fixed_form(), sys.wheel.fixed_form())
    {
        match (tf.0, wf.0) {
            (Form::Chain4(track), Form::Rigid(wheel)) => {
                if let Some(s) = FixedRk4::new(sys, track, wheel, &y, rk4) {
                    return drive.drive(s);
                }
            }
            (Form::Chain4(track), Form::MassSpring(wheel)) => {
                if let Some(s) = FixedRk4::new(sys, track, wheel, &y, rk4) {
                    return drive.drive(s);
                }
            }
            _ => {}
        }
    }
    let ws = integrator.workspace(sys.dim());
    drive.drive(Generic {
        sys,
        integrator,
        plan,
        y,
        ws,
    })
}

/// The run loop, over any stepper.
pub(crate) trait Drive {
    fn drive<S: Stepper>(self, stepper: S) -> Result<StepStats>;
}
