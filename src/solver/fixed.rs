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

/// What the run loop needs of the state and its integrator.
pub(crate) trait Stepper {
    /// The rail's and the wheel's displacements `(x_r, x_w)` of the current state at `t`.
    fn outputs(&self, t: f64) -> (f64, f64);
    /// Advances the state from `t0` to `t1`.
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()>;
    /// The work counters so far.
    fn stats(&self) -> StepStats;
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
    fn outputs(&self, t: f64) -> (f64, f64) {
        self.sys.outputs(t, &self.y)
    }
    #[inline(always)]
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()> {
        self.integrator
            .advance(self.sys, &self.plan, t0, t1, &mut self.y, &mut self.ws)
    }
    #[inline(always)]
    fn stats(&self) -> StepStats {
        self.integrator.stats(&self.ws)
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

    /// `Coupled::rhs`.
    #[inline(always)]
    fn rhs(&self, t: f64, z: &[f64; NT], w: &[f64; NW], dz: &mut [f64; NT], dw: &mut [f64; NW]) {
        let sys = self.sys;
        let (x_r, x_w) = (self.track.output(z), self.wheel.output(w));
        let f = sys.point_force(t, compression_m(x_w, x_r, sys.excitation_at(t)), 0.0);
        self.track.derivative(z, f, dz);
        self.wheel.derivative(w, sys.preload_n - f, dw);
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
    #[inline(always)]
    fn outputs(&self, _t: f64) -> (f64, f64) {
        (self.track.output(&self.z), self.wheel.output(&self.w))
    }

    /// `Rk4::advance`.
    #[inline(always)]
    fn advance(&mut self, t0: f64, t1: f64) -> Result<()> {
        check_advance(self.sys, t0, t1, NT + NW, NT + NW)?;
        self.plan.check_step(t0, t1)?;
        let substeps = self.plan.substeps();
        let h = (t1 - t0) / substeps as f64;
        let (mut z, mut w) = (self.z, self.w);
        let (mut k1z, mut k2z, mut k3z, mut k4z, mut tz) =
            ([0.0; NT], [0.0; NT], [0.0; NT], [0.0; NT], [0.0; NT]);
        let (mut k1w, mut k2w, mut k3w, mut k4w, mut tw) =
            ([0.0; NW], [0.0; NW], [0.0; NW], [0.0; NW], [0.0; NW]);
        for i in 0..substeps {
            let t = t0 + i as f64 * h;
            let t_end = if i + 1 == substeps {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            self.rhs(t, &z, &w, &mut k1z, &mut k1w);
            for j in 0..NT {
                tz[j] = z[j] + 0.5 * h * k1z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + 0.5 * h * k1w[j];
            }
            self.rhs(t + 0.5 * h, &tz, &tw, &mut k2z, &mut k2w);
            for j in 0..NT {
                tz[j] = z[j] + 0.5 * h * k2z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + 0.5 * h * k2w[j];
            }
            self.rhs(t + 0.5 * h, &tz, &tw, &mut k3z, &mut k3w);
            for j in 0..NT {
                tz[j] = z[j] + h * k3z[j];
            }
            for j in 0..NW {
                tw[j] = w[j] + h * k3w[j];
            }
            self.rhs(t_end, &tz, &tw, &mut k4z, &mut k4w);
            for j in 0..NT {
                z[j] += h / 6.0 * (k1z[j] + 2.0 * (k2z[j] + k3z[j]) + k4z[j]);
            }
            for j in 0..NW {
                w[j] += h / 6.0 * (k1w[j] + 2.0 * (k2w[j] + k3w[j]) + k4w[j]);
            }
        }
        self.z = z;
        self.w = w;
        if !(z.iter().all(|v| v.is_finite()) && w.iter().all(|v| v.is_finite())) {
            return Err(Error::Diverged {
                time_s: t1,
                reason: "non-finite state",
            });
        }
        self.stats.accepted_steps += substeps as u64;
        self.stats.rhs_evaluations += 4 * substeps as u64;
        Ok(())
    }

    #[inline(always)]
    fn stats(&self) -> StepStats {
        self.stats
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
