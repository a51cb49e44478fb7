//! Several wheels rolling on one rail over discrete supports, in the time domain.

use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::excitation::{check_finite, Excitation};
use crate::integrate::{Integrator, OdeSystem, StepStats};
use crate::limits::MAX_STATES;
use crate::linear::MAX_WHEELS;
use crate::observe::{Observer, Quiet};
use crate::system::{StateSpace, StateSpaceModel};
use crate::track::MovingLoadRail;
use crate::wheel::WheelModel;
use nalgebra::DMatrix;

use super::{
    FullRecorder, Recorder, Run, RunInfo, RunSettings, Sample, Simulation, TimeDomainSolver,
};

/// Several identical wheels (a bogie, adjacent bogies) rolling together on one
/// [`MovingLoadRail`], each on its own non-linear contact: the time-domain counterpart of
/// [`WheelSet`](crate::linear::WheelSet), coupled through the rail's modes.
///
/// # Model
/// Wheel `i` is `offsets_m[i]` ahead of the rail's starting contact position (negative: behind),
/// so its contact is at `x_c(t) + offsets_m[i]`; each carries the preload `W` through its own
/// contact force `F_i = contact(x_w,i − x_r,i − r_i(t))` with its own excitation `r_i(t)`:
///
/// ```text
/// rail:    ż = A z + Σ_i b(x_i(t)) F_i,      x_r,i = c(x_i(t))·z
/// wheel i: ẇ_i = A_w w_i + B_w (W − F_i),    x_w,i = C_w w_i
/// ```
///
/// The run starts from the static equilibrium of every wheel under `W`. Loss and regain of
/// contact are not located inside a step (the system has one switching function per wheel):
/// resolve them with the sample rate, or an adaptive integrator's error control. A run reports
/// its progress to an observer, which may cancel it ([`WheelSetSolver::run_observed`]).
///
/// ```
/// use wheelrail::excitation::{Excitation, Smooth};
/// use wheelrail::integrate::Rk4;
/// use wheelrail::solver::{RunSettings, WheelSetSolver};
/// use wheelrail::track::MovingLoadRail;
/// use wheelrail::{presets, wheel::RigidWheel};
/// let rail = MovingLoadRail::builder().max_frequency_hz(1500.0).bays(40).build()?;
/// let bogie = WheelSetSolver::new(RigidWheel::default(), rail, presets::hertz(), Rk4::default(), vec![0.0, -2.5])?;
/// let settings = RunSettings::builder().preload_n(100e3).sample_rate_hz(5120.0).duration_s(0.02).build()?;
/// let run = bogie.run(&[&Smooth as &dyn Excitation, &Smooth], &settings)?;
/// // at rest on a smooth rail each wheel carries its preload
/// for i in 0..2 {
///     assert!(run[i].force_n().iter().all(|f| (f - 100e3).abs() < 1e-3));
/// }
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct WheelSetSolver<W, C, I> {
    wheel: W,
    rail: MovingLoadRail,
    contact: C,
    integrator: I,
    offsets_m: Vec<f64>,
}

impl<W: WheelModel, C: ContactLaw, I: Integrator> WheelSetSolver<W, C, I> {
    /// Wheels at `offsets_m` (m, ahead of the rail's starting contact position; one of them
    /// usually 0) on `rail`.
    ///
    /// # Errors
    /// No wheel or more than [`MAX_WHEELS`]; a non-finite offset, two wheels within 1 mm, a
    /// wheel starting more than a quarter of the rail's length from its middle.
    pub fn new(
        wheel: W,
        rail: MovingLoadRail,
        contact: C,
        integrator: I,
        offsets_m: Vec<f64>,
    ) -> Result<Self> {
        if offsets_m.is_empty() {
            return Err(Error::input("offsets_m", "must hold at least one wheel"));
        }
        crate::limits::check("offsets_m", offsets_m.len(), MAX_WHEELS, "wheels")?;
        let quarter = 0.25 * rail.length_m();
        let start = rail.start_m();
        for (i, x) in offsets_m.iter().enumerate() {
            let name = format!("offsets_m[{i}]");
            validate::in_range(&name, *x, -quarter - start, quarter - start)?;
            if offsets_m[..i].iter().any(|y| (x - y).abs() < 1e-3) {
                return Err(Error::param(&name, *x, "is within 1 mm of another wheel"));
            }
        }
        Ok(Self {
            wheel,
            rail,
            contact,
            integrator,
            offsets_m,
        })
    }

    /// The rail.
    pub fn rail(&self) -> &MovingLoadRail {
        &self.rail
    }
    /// The wheel offsets, m.
    pub fn offsets_m(&self) -> &[f64] {
        &self.offsets_m
    }

    /// The last time the leading wheel stays a quarter of the rail's length from its end, s.
    pub fn valid_until_s(&self) -> f64 {
        let lead = self
            .offsets_m
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let v = self.rail.speed_m_per_s();
        if v > 0.0 {
            (0.25 * self.rail.length_m() - self.rail.start_m() - lead) / v
        } else {
            f64::INFINITY
        }
    }

    /// Runs the wheels, wheel `i` on `excitations[i]`, recording everything: wheel `i`'s
    /// [`Simulation`] is `run[i]`.
    ///
    /// # Errors
    /// As [`InteractionSolver::run_with`](super::InteractionSolver::run_with); one excitation
    /// per wheel required; a run longer than [`WheelSetSolver::valid_until_s`]; more than
    /// [`MAX_RECORDED_SAMPLES`](crate::limits::MAX_RECORDED_SAMPLES) samples of all the wheels
    /// together.
    pub fn run(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
    ) -> Result<Run<Simulation>> {
        self.run_observed(excitations, settings, &mut Quiet)
    }

    /// As [`WheelSetSolver::run`], reporting progress to `observer` (settling, then recording)
    /// as [`InteractionSolver::run_with`](super::InteractionSolver::run_with) does, at least
    /// every 1024 samples and after every few milliseconds of integration work; it may cancel
    /// the run ([`Error::Cancelled`]). Each wheel's excitation is checked at every sample (finite,
    /// within ±1 m), as the single-wheel run checks it.
    ///
    /// # Errors
    /// As [`WheelSetSolver::run`]; [`Error::Cancelled`].
    pub fn run_observed<O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        observer: &mut O,
    ) -> Result<Run<Simulation>> {
        self.run_with(excitations, settings, FullRecorder::default(), observer)
    }

    /// Runs the wheels as [`WheelSetSolver::run_observed`] does, each wheel's contact kept by
    /// its own copy of `recorder` (a [`FullRecorder`] keeps each wheel's whole
    /// [`Simulation`], a [`PeakRecorder`](super::PeakRecorder) its peaks in constant memory, a
    /// [`BandRecorder`](super::BandRecorder) its band spectrum as it runs), told which wheel it
    /// keeps ([`RunInfo::contact`]): the outputs in the order of the wheels. Each wheel's
    /// [`Sample`] holds the rail's displacement under it, the wheel's at its contact, its
    /// excitation, compression and force.
    ///
    /// ```
    /// use wheelrail::excitation::{Excitation, Sinusoid};
    /// use wheelrail::integrate::Rk4;
    /// use wheelrail::observe::Quiet;
    /// use wheelrail::solver::{PeakRecorder, RunSettings, WheelSetSolver};
    /// use wheelrail::track::MovingLoadRail;
    /// use wheelrail::{presets, wheel::RigidWheel};
    ///
    /// let rail = MovingLoadRail::builder().bays(40).max_frequency_hz(1500.0).speed_m_per_s(20.0).build()?;
    /// let set = WheelSetSolver::new(RigidWheel::default(), rail, presets::hertz(), Rk4::default(), vec![0.0, -2.5])?;
    /// let st = RunSettings::builder().preload_n(100e3).sample_rate_hz(5120.0).duration_s(0.1).build()?;
    /// let sine = Sinusoid::new(5e-6, 200.0)?;
    /// let excitations = [&sine as &dyn Excitation, &sine];
    /// let peaks = set.run_with(&excitations, &st, PeakRecorder::default(), &mut Quiet)?;
    /// let full = set.run(&excitations, &st)?;
    /// for (p, f) in peaks.iter().zip(&full) {
    ///     assert_eq!(p.peak_force_n(), f.peak_force_n());
    /// }
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`WheelSetSolver::run_observed`]; a recorder that cannot hold the run or form its
    /// result.
    pub fn run_with<R: Recorder + Clone, O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        recorder: R,
        observer: &mut O,
    ) -> Result<Run<R::Output>> {
        let mut recorders = vec![recorder; self.offsets_m.len()];
        let (stats, info) = self.drive(excitations, settings, observer, &mut recorders)?;
        let outputs = recorders
            .into_iter()
            .enumerate()
            .map(|(i, r)| r.finish(&info.with_contact(i, self.offsets_m.len()), stats))
            .collect::<Result<Vec<_>>>()?;
        Ok(Run::new(info, stats, outputs))
    }

    /// The run: the checks, the coupled system, the plan, the recorders' beginning (one per
    /// wheel), the static state and the sample loop, each wheel's recorded samples handed to
    /// its recorder; the integrator's work and the run's information (as the first recorder
    /// was begun with).
    fn drive<O: Observer + ?Sized, R: Recorder>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        observer: &mut O,
        recorders: &mut [R],
    ) -> Result<(StepStats, RunInfo)> {
        let n = self.offsets_m.len();
        validate::same_len("excitations", excitations.len(), n)?;
        let fs = settings.sample_rate_hz();
        let dt = 1.0 / fs;
        let (n_settle, n_rec) = (settings.settling_samples(), settings.recorded_samples());
        let total = n_settle + n_rec;
        let end = total.saturating_sub(1) as f64 * dt;
        if end > self.valid_until_s() {
            return Err(Error::param(
                "duration_s",
                settings.duration_s(),
                format!(
                    "with the settling time the run lasts {end:e} s, but the leading wheel reaches the last quarter of the rail after {:e} s",
                    self.valid_until_s()
                ),
            ));
        }
        for e in excitations {
            check_finite(*e, 0.0, total as f64 * dt, 1000)?;
        }
        let sys = self.system(excitations, settings.preload_n())?;
        let plan = super::checked_plan(&self.integrator, &sys, settings)?;
        let info = RunInfo::new(fs, settings.preload_n(), n_rec, n_settle as f64 * dt);
        for (i, r) in recorders.iter_mut().enumerate() {
            r.begin(&info.with_contact(i, n))?;
        }
        let mut y = self.static_state(&sys, excitations)?;
        let mut samples = [Sample::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0); MAX_WHEELS];
        super::sample_loop(
            &sys,
            &self.integrator,
            &plan,
            &sys.budget,
            sys.work(),
            &mut y,
            (dt, n_settle, n_rec),
            observer,
            |t| {
                for e in excitations {
                    crate::excitation::check_value(t, e.displacement_m(t))?;
                }
                Ok(())
            },
            |_, t, y, recording, contacts| {
                let s = &mut samples[..n];
                sys.samples(t, y, s);
                if s.iter().any(|v| !v.force_n.is_finite()) {
                    return Err(Error::Diverged {
                        time_s: t,
                        reason: "non-finite contact force",
                    });
                }
                if recording {
                    for (r, si) in recorders.iter_mut().zip(s.iter()) {
                        r.record(si);
                    }
                }
                if let Some(contacts) = contacts {
                    contacts.extend_from_slice(s);
                }
                Ok(())
            },
        )
        .map(|stats| (stats, info.with_contact(0, n)))
    }

    /// The coupled system of the rail and the wheels under the preload `w`, N, its states
    /// within [`MAX_STATES`].
    fn system<'a>(
        &'a self,
        excitations: &'a [&'a dyn Excitation],
        w: f64,
    ) -> Result<SetSystem<'a, W, C>> {
        let rail_ss = self.rail.state_space().map_err(|e| e.within("rail"))?;
        let wheel_ss = self.wheel.state_space().map_err(|e| e.within("wheel"))?;
        if wheel_ss.dim() != self.wheel.state_dim() {
            return Err(Error::input(
                "wheel",
                "its realisation has another state count than state_dim()",
            ));
        }
        let (nr, nw) = (rail_ss.dim(), wheel_ss.dim());
        crate::limits::check(
            "offsets_m",
            nr + self.offsets_m.len() * nw,
            MAX_STATES,
            "states of the coupled model",
        )?;
        let x0: Vec<f64> = self
            .offsets_m
            .iter()
            .map(|o| self.rail.contact_position_m(0.0) + o)
            .collect();
        Ok(SetSystem {
            wheel: &self.wheel,
            rail: &self.rail,
            contact: &self.contact,
            excitations,
            x0: x0.clone(),
            speed: self.rail.speed_m_per_s(),
            preload_n: w,
            n_rail: nr,
            n_wheel: nw,
            max_rate: self.max_rate(w, &rail_ss, &wheel_ss, &x0)?,
            budget: super::IntervalBudget::new(self.contact.evaluation_cost()),
        })
    }

    /// The static state: the rail under every preload, each wheel at rest on its contact.
    fn static_state(
        &self,
        sys: &SetSystem<'_, W, C>,
        excitations: &[&dyn Excitation],
    ) -> Result<Vec<f64>> {
        let (w, x0, nr, nw) = (sys.preload_n, &sys.x0, sys.n_rail, sys.n_wheel);
        let d0 = super::coupled::carried(w, self.contact.static_compression_at(w, 0.0)?, |d| {
            self.contact.force_at(d, 0.0)
        })?;
        let mut y = vec![0.0; sys.dim()];
        for x in x0 {
            let unit = self.rail.unit_static_at(*x)?;
            for (yi, u) in y[..nr].iter_mut().zip(&unit) {
                *yi += w * u;
            }
        }
        for (i, e) in excitations.iter().enumerate() {
            let x_r = self.rail.displacement_at(x0[i], &y[..nr])
                + self.rail.residual_compliance_m_per_n(x0[i]) * w;
            let (_, rest) = y.split_at_mut(nr + i * nw);
            self.wheel
                .rest_state(x_r + d0 + e.displacement_m(0.0), &mut rest[..nw]);
        }
        Ok(y)
    }

    /// The fastest time scale of the coupled system with each contact at the stiffness of
    /// twice its static compression, rad/s.
    fn max_rate(&self, w: f64, rail: &StateSpace, wheel: &StateSpace, x0: &[f64]) -> Result<f64> {
        let d0 = super::coupled::carried(w, self.contact.static_compression(w)?, |d| {
            self.contact.force(d)
        })?;
        let k = self
            .contact
            .stiffness(2.0 * d0)
            .max(self.contact.stiffness(d0));
        if !(k.is_finite() && k >= 0.0) {
            return Err(Error::input(
                "contact",
                format!("its stiffness near its static compression under the preload {:e} N is {k:e} N/m", w),
            ));
        }
        let (a_rail, inputs) = self.rail.multi_state_space(x0)?;
        let (nr, nw, n) = (rail.dim(), wheel.dim(), x0.len());
        let mut a = DMatrix::zeros(nr + n * nw, nr + n * nw);
        a.view_mut((0, 0), (nr, nr)).copy_from(&a_rail);
        for (i, b) in inputs.iter().enumerate() {
            // the rail's output at a contact has the mode shapes on the displacements, its
            // input the same shapes on the velocities
            let n_modes = self.rail.modes();
            let mut c = nalgebra::DVector::zeros(nr);
            c.rows_mut(0, n_modes).copy_from(&b.rows(n_modes, n_modes));
            let o = nr + i * nw;
            let mut rr = a.view_mut((0, 0), (nr, nr));
            rr -= b * c.transpose() * k;
            a.view_mut((0, o), (nr, nw))
                .copy_from(&(b * wheel.c().transpose() * k));
            a.view_mut((o, 0), (nw, nr))
                .copy_from(&(wheel.b() * c.transpose() * k));
            a.view_mut((o, o), (nw, nw))
                .copy_from(&(wheel.a() - wheel.b() * wheel.c().transpose() * k));
        }
        crate::system::coupled_max_rate(&a)
    }
}

/// The coupled rail and wheels.
struct SetSystem<'a, W, C> {
    wheel: &'a W,
    rail: &'a MovingLoadRail,
    contact: &'a C,
    excitations: &'a [&'a dyn Excitation],
    x0: Vec<f64>,
    speed: f64,
    preload_n: f64,
    n_rail: usize,
    n_wheel: usize,
    max_rate: f64,
    /// The law's work in the current output interval.
    budget: super::IntervalBudget,
}

impl<W: WheelModel, C: ContactLaw> SetSystem<'_, W, C> {
    /// Every wheel's contact at time `t` for the state `y` (its force as
    /// [`SetSystem::forces`] gives it, the rail's displacement under the wheel with the
    /// residual compliance's share, the wheel's at its contact, its excitation, the compression
    /// the law sees), one evaluation of the law per wheel counted against the interval's budget
    /// as [`SetSystem::forces`] counts it.
    fn samples(&self, t: f64, y: &[f64], out: &mut [Sample]) {
        let spent = self.budget.spend(out.len() as u64);
        let (z, ws) = y.split_at(self.n_rail);
        for (i, s) in out.iter_mut().enumerate() {
            let (x, x_r, x_w, r, d) = self.geometry(i, t, z, ws);
            let (c, f) = self.force_at(x, d, t);
            let f = if spent { f } else { f64::NAN };
            // the rail under the wheel includes the residual compliance's share `c F`; the
            // contact sees the rest (as the single-wheel run reports them)
            *s = if c > 0.0 {
                Sample::new(t, f, d - c * f, x_w, x_r + c * f, r)
            } else {
                Sample::new(t, f, d, x_w, x_r, r)
            };
        }
    }

    /// Where wheel `i` is at time `t` for the rail's states `z` and the wheels' `ws`: its
    /// position along the rail, the rail's displacement there, the wheel's at its contact, its
    /// excitation and compression.
    #[inline(always)]
    fn geometry(&self, i: usize, t: f64, z: &[f64], ws: &[f64]) -> (f64, f64, f64, f64, f64) {
        let x = self.x0[i] + self.speed * t;
        let x_r = self.rail.displacement_at(x, z);
        let x_w = self
            .wheel
            .output(&ws[i * self.n_wheel..(i + 1) * self.n_wheel]);
        let r = self.excitations[i].displacement_m(t);
        (
            x,
            x_r,
            x_w,
            r,
            crate::solver::coupled::compression_m(x_w, x_r, r),
        )
    }

    /// The residual compliance `c` (m/N) at the rail position `x` and the contact force there
    /// for the compression `d` at time `t` (NaN for a NaN compression): one rule for the
    /// right-hand side and the recorded samples.
    #[inline(always)]
    fn force_at(&self, x: f64, d: f64, t: f64) -> (f64, f64) {
        let c = self.rail.residual_compliance_m_per_n(x);
        let f = if d.is_nan() {
            f64::NAN
        } else {
            crate::solver::coupled::series_force(self.contact, d, t, c)
        };
        (c, f)
    }

    /// The contact forces at time `t` for the state `y`.
    #[inline]
    fn forces(&self, t: f64, y: &[f64], f: &mut [f64]) {
        if !self.budget.spend(f.len() as u64) {
            f.fill(f64::NAN);
            return;
        }
        let (z, ws) = y.split_at(self.n_rail);
        for (i, fi) in f.iter_mut().enumerate() {
            let (x, _, _, _, d) = self.geometry(i, t, z, ws);
            *fi = self.force_at(x, d, t).1;
        }
    }
}

impl<W: WheelModel, C: ContactLaw> SetSystem<'_, W, C> {
    /// The work of one evaluation: the rail's derivative, each wheel's derivative and contact
    /// (its law, and the rail's mode shapes at it twice: its displacement, its load).
    fn work(&self) -> u64 {
        let per_wheel = self
            .wheel
            .derivative_work()
            .saturating_add(self.contact.evaluation_cost().min(1 << 30))
            .saturating_add(2 * self.n_rail as u64);
        self.rail
            .derivative_work()
            .saturating_add(per_wheel.saturating_mul(self.x0.len() as u64))
    }
}

impl<W: WheelModel, C: ContactLaw> OdeSystem for SetSystem<'_, W, C> {
    fn dim(&self) -> usize {
        self.n_rail + self.x0.len() * self.n_wheel
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.x0.len();
        let mut f = [0.0; MAX_WHEELS];
        let mut x = [0.0; MAX_WHEELS];
        self.forces(t, y, &mut f[..n]);
        for (xi, x0) in x.iter_mut().zip(&self.x0) {
            *xi = x0 + self.speed * t;
        }
        let (z, ws) = y.split_at(self.n_rail);
        let (dz, dws) = dy.split_at_mut(self.n_rail);
        self.rail.derivative_with_loads(z, &x[..n], &f[..n], dz);
        for (i, fi) in f[..n].iter().enumerate() {
            let r = i * self.n_wheel..(i + 1) * self.n_wheel;
            self.wheel
                .derivative(&ws[r.clone()], self.preload_n - fi, &mut dws[r]);
        }
    }

    fn max_rate_rad_per_s(&self) -> f64 {
        self.max_rate
    }
}

/// Wheel `i` of the set is contact `i`, on `excitations[i]`.
impl<W: WheelModel, C: ContactLaw, I: Integrator> TimeDomainSolver for WheelSetSolver<W, C, I> {
    fn contacts(&self) -> usize {
        self.offsets_m.len()
    }

    fn run_contacts<R: Recorder + Clone, O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        recorder: R,
        observer: &mut O,
    ) -> Result<Run<R::Output>> {
        self.run_with(excitations, settings, recorder, observer)
    }
}
