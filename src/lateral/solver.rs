//! Time-domain vertical–lateral interaction.

use super::{CoupledWheel, KalkerCreep, LateralTrack};
use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::excitation::Excitation;
use crate::integrate::{Integrator, OdeSystem, Rk4};
use crate::observe::{Observer, Quiet};
use crate::solver::{
    FullRecorder, Recorder, Run, RunInfo, RunSettings, Simulation, TimeDomainSolver,
};
use crate::system::StateSpaceModel;
use crate::track::{RationalTrack, TrackModel};
use nalgebra::DMatrix;

/// The three rational tracks of a fitted [`LateralTrack`]: vertical bending, lateral bending,
/// roll.
pub type RationalLateralTrack = LateralTrack<RationalTrack, RationalTrack, RationalTrack>;

/// A wheel rolling on a rail with vertical and lateral coupling, in the time domain: the
/// normal contact force from a [`ContactLaw`] (Hertz), the lateral force from the linearised
/// creep law [`KalkerCreep`], whose coefficient follows the normal force and vanishes with it
/// at a loss of contact.
///
/// # Model
/// The wheel is a [`CoupledWheel`]; the rail is a [`LateralTrack`] whose three receptances
/// (vertical bending, lateral bending, roll) are rational state-space models (paper eqs. 4–5,
/// e.g. fitted with [`LateralTrack::fit`]). With the contact point of wheel and rail at
/// `(u_z, u_y)` (the rail's `u_z = x_v + e θ`, `u_y = x_l + h θ`):
///
/// ```text
/// d   = u_wz − u_rz − r(t),                   F_z = F(d)            (the contact law)
/// F_y = (f₂₂(F_z)/V) (u̇_wy − u̇_ry)                                 (creep on the rail, +y)
/// rail:  vertical driven by F_z, lateral by F_y, roll by T = e F_z + h F_y
/// wheel: M_z ẍ_z = W − F_z,  M_y ẍ_y = −F_y,  q̈ + 2ζω_n q̇ + ω_n² q = ψ_z (W − F_z) − ψ_y F_y
/// ```
///
/// When the rail's lateral velocity depends directly on the force (a rational receptance with
/// a leading numerator term), the creep law is solved for `F_y` exactly (it is linear in it).
/// Only the vertical roughness excites; the lateral response comes from the cross receptances.
/// [`LateralSolver::without_lateral_coupling`] runs the same model with the creep force
/// switched off — the vertical-only model the paper compares with.
///
/// The exponential integrator does not apply (two non-linear forces); RK4 (the default, its
/// substeps chosen from the coupled model's fastest rate) and Dormand–Prince do.
#[derive(Debug, Clone)]
pub struct LateralSolver<C, I = Rk4> {
    wheel: CoupledWheel,
    track: RationalLateralTrack,
    contact: C,
    creep: KalkerCreep,
    speed_m_per_s: f64,
    coupled: bool,
    integrator: I,
}

impl<C: ContactLaw> LateralSolver<C> {
    /// A solver for `wheel` on `track` with the normal contact law `contact` and the creep law
    /// `creep`, rolling at `speed_m_per_s`, integrated by RK4 with automatic substeps.
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S); more states than
    /// [`MAX_STATES`](crate::limits::MAX_STATES).
    pub fn new(
        wheel: CoupledWheel,
        track: RationalLateralTrack,
        contact: C,
        creep: KalkerCreep,
        speed_m_per_s: f64,
    ) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let states = 4
            + 2 * wheel.modes().len()
            + track.vertical().state_dim()
            + track.lateral().state_dim()
            + track.torsion().state_dim();
        crate::limits::check(
            "wheel + track",
            states,
            crate::limits::MAX_STATES,
            "states of the coupled model",
        )?;
        Ok(Self {
            wheel,
            track,
            contact,
            creep,
            speed_m_per_s,
            coupled: true,
            integrator: Rk4::default(),
        })
    }
}

impl<C: ContactLaw, I: Integrator> LateralSolver<C, I> {
    /// The same solver with another integrator.
    pub fn with_integrator<I2: Integrator>(self, integrator: I2) -> LateralSolver<C, I2> {
        LateralSolver {
            wheel: self.wheel,
            track: self.track,
            contact: self.contact,
            creep: self.creep,
            speed_m_per_s: self.speed_m_per_s,
            coupled: self.coupled,
            integrator,
        }
    }

    /// The same solver with the creep force switched off (`F_y = 0`): the vertical interaction
    /// alone, with the roll of the rail under an offset contact still in its vertical
    /// receptance.
    #[must_use]
    pub fn without_lateral_coupling(mut self) -> Self {
        self.coupled = false;
        self
    }

    /// Whether the lateral coupling (the creep force) is on.
    pub fn is_coupled(&self) -> bool {
        self.coupled
    }

    /// The track.
    pub fn track(&self) -> &RationalLateralTrack {
        &self.track
    }

    /// Runs the model under the vertical roughness `excitation` from static equilibrium under
    /// the preload of `settings` (the preload must be the creep law's: its coefficient is
    /// scaled from there).
    ///
    /// # Errors
    /// A preload other than the creep law's; an excitation that is not finite; a divergent run
    /// ([`Error::Diverged`]); the integrator's errors (a sample rate too low for RK4's
    /// substep limit).
    pub fn run<E: Excitation + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
    ) -> Result<Simulation> {
        self.run_observed(excitation, settings, &mut Quiet)
    }

    /// The coupled system under the preload `w`, N (its fastest rate still to be found).
    fn system<'a, E: Excitation + ?Sized>(
        &'a self,
        excitation: &'a E,
        w: f64,
    ) -> Result<System<'a, C, I, E>> {
        let d0 = crate::solver::coupled::carried(w, self.contact.static_compression(w)?, |d| {
            self.contact.force(d)
        })?;
        let (e, h) = (self.track.contact_offset_m(), self.track.contact_height_m());
        Ok(System {
            s: self,
            excitation,
            preload_n: w,
            d0,
            layout: Layout::new(&self.wheel, &self.track),
            g1: direct_velocity(self.track.lateral())
                + h * h * direct_velocity(self.track.torsion()),
            g_fz: h * direct_velocity(self.track.torsion()) * e,
            ca_l: velocity_row(self.track.lateral()),
            ca_r: velocity_row(self.track.torsion()),
            modes: self
                .wheel
                .modes()
                .iter()
                .map(|m| {
                    let wn = 2.0 * std::f64::consts::PI * m.frequency_hz();
                    let [pz, py] = m.shape();
                    [-2.0 * m.damping_ratio() * wn, wn * wn, pz, py]
                })
                .collect(),
            max_rate: 0.0,
            budget: crate::solver::IntervalBudget::new(self.contact.evaluation_cost()),
        })
    }

    /// As [`LateralSolver::run`], reporting progress to `observer` (settling, then recording)
    /// as [`InteractionSolver::run_with`](crate::solver::InteractionSolver::run_with) does, at
    /// least every 1024 samples and after every few milliseconds of integration work; it may
    /// cancel the run ([`Error::Cancelled`]). The excitation is checked at every sample (finite,
    /// within ±1 m), as the single-wheel run checks it.
    ///
    /// # Errors
    /// As [`LateralSolver::run`]; [`Error::Cancelled`].
    pub fn run_observed<E: Excitation + ?Sized, O: Observer + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        observer: &mut O,
    ) -> Result<Simulation> {
        self.run_with(excitation, settings, FullRecorder::default(), observer)
    }

    /// Runs the model as [`LateralSolver::run_observed`] does, the contact kept by `recorder`,
    /// told that the samples carry lateral channels ([`RunInfo::lateral`]): each
    /// [`Sample`](crate::observe::Sample) holds the normal force `F_z`, the compression, the
    /// wheel's and the rail's vertical displacements at the contact, the excitation, and the
    /// creep force `F_y` with the wheel's and the rail's lateral displacements. A
    /// [`FullRecorder`] keeps them all (a [`Simulation`] whose lateral channels are set), a
    /// [`BandRecorder`](crate::solver::BandRecorder) the normal force's band spectrum of a long
    /// run in constant memory, a [`PeakRecorder`](crate::solver::PeakRecorder) its peaks.
    ///
    /// # Errors
    /// As [`LateralSolver::run_observed`]; a recorder that cannot hold the run or form its
    /// result.
    pub fn run_with<E: Excitation + ?Sized, R: Recorder, O: Observer + ?Sized>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        mut recorder: R,
        observer: &mut O,
    ) -> Result<R::Output> {
        let (stats, info) = self.drive(excitation, settings, observer, &mut recorder)?;
        recorder.finish(&info, stats)
    }

    /// The run: the checks, the coupled system, the plan, the recorder's beginning and the
    /// sample loop, each recorded contact state handed to the recorder; the integrator's work
    /// and the run's information (as the recorder was begun with).
    fn drive<E: Excitation + ?Sized, O: Observer + ?Sized, R: Recorder>(
        &self,
        excitation: &E,
        settings: &RunSettings,
        observer: &mut O,
        recorder: &mut R,
    ) -> Result<(crate::integrate::StepStats, RunInfo)> {
        let w = settings.preload_n();
        let wc = self.creep.preload_n();
        if !((w - wc).abs() <= 1e-9 * wc) {
            return Err(Error::param(
                "preload_n",
                w,
                format!("differs from the creep law's preload {wc:e} N"),
            ));
        }
        let fs = settings.sample_rate_hz();
        let dt = 1.0 / fs;
        let (n_settle, n_rec) = (settings.settling_samples(), settings.recorded_samples());
        let total = n_settle + n_rec;
        crate::excitation::check_finite(excitation, 0.0, total as f64 * dt, 1000)?;
        let mut sys = self.system(excitation, w)?;
        sys.max_rate = sys.max_rate()?;
        let plan = crate::solver::checked_plan(&self.integrator, &sys, settings)?;
        let mut y = sys.rest_state();
        let info = RunInfo::new(fs, w, n_rec, n_settle as f64 * dt).with_lateral(true);
        recorder.begin(&info)?;
        crate::solver::sample_loop(
            &sys,
            &self.integrator,
            &plan,
            &sys.budget,
            (sys.layout.dim as u64).saturating_add(self.contact.evaluation_cost().min(1 << 30)),
            &mut y,
            (dt, n_settle, n_rec),
            observer,
            |t| crate::excitation::check_value(t, excitation.displacement_m(t)),
            |_, t, y, recording, contacts| {
                let c = sys.contact_state(t, y);
                if !(c.fz.is_finite() && c.fy.is_finite()) {
                    return Err(Error::Diverged {
                        time_s: t,
                        reason: "non-finite contact force",
                    });
                }
                let sample = c.sample(t);
                if recording {
                    recorder.record(&sample);
                }
                if let Some(contacts) = contacts {
                    contacts.push(sample);
                }
                Ok(())
            },
        )
        .map(|stats| (stats, info))
    }
}

/// The one vertical–lateral contact, on `excitations[0]`.
impl<C: ContactLaw, I: Integrator> TimeDomainSolver for LateralSolver<C, I> {
    fn contacts(&self) -> usize {
        1
    }

    fn run_contacts<R: Recorder + Clone, O: Observer + ?Sized>(
        &self,
        excitations: &[&dyn Excitation],
        settings: &RunSettings,
        mut recorder: R,
        observer: &mut O,
    ) -> Result<Run<R::Output>> {
        validate::same_len("excitations", excitations.len(), 1)?;
        let (stats, info) = self.drive(excitations[0], settings, observer, &mut recorder)?;
        let output = recorder.finish(&info, stats)?;
        Ok(Run::new(info, stats, vec![output]))
    }
}

/// `C B` of a rational track: its output's direct response in velocity to its input.
fn direct_velocity(m: &RationalTrack) -> f64 {
    let n = m.state_dim();
    let (z, mut dz) = (vec![0.0; n], vec![0.0; n]);
    m.derivative(&z, 1.0, &mut dz);
    m.output(&dz)
}

/// `C A` of a rational track: its output's velocity per unit of each state (no input).
fn velocity_row(m: &RationalTrack) -> Vec<f64> {
    let n = m.state_dim();
    let (mut z, mut dz) = (vec![0.0; n], vec![0.0; n]);
    (0..n)
        .map(|j| {
            z[j] = 1.0;
            m.derivative(&z, 0.0, &mut dz);
            z[j] = 0.0;
            m.output(&dz)
        })
        .collect()
}

/// Where each part's states sit in the coupled state vector.
#[derive(Debug, Clone, Copy)]
struct Layout {
    modes: usize,
    v: usize,
    l: usize,
    r: usize,
    dim: usize,
}

impl Layout {
    fn new(wheel: &CoupledWheel, track: &RationalLateralTrack) -> Self {
        let modes = wheel.modes().len();
        let v = 4 + 2 * modes;
        let l = v + track.vertical().state_dim();
        let r = l + track.lateral().state_dim();
        let dim = r + track.torsion().state_dim();
        Self {
            modes,
            v,
            l,
            r,
            dim,
        }
    }
}

struct System<'a, C, I, E: ?Sized> {
    s: &'a LateralSolver<C, I>,
    excitation: &'a E,
    preload_n: f64,
    d0: f64,
    layout: Layout,
    /// The rail's lateral velocity at the contact responds directly to the forces, by `g1` per
    /// unit `F_y` and `g_fz` per unit `F_z` (through the roll of an offset contact).
    g1: f64,
    g_fz: f64,
    /// `C A` of the lateral and roll tracks: their outputs' velocity per unit state.
    ca_l: Vec<f64>,
    ca_r: Vec<f64>,
    /// Per wheel mode: `−2ζω_n`, `ω_n²`, `ψ_z`, `ψ_y`.
    modes: Vec<[f64; 4]>,
    max_rate: f64,
    /// The law's work in the current output interval.
    budget: crate::solver::IntervalBudget,
}

#[derive(Debug, Clone, Copy)]
struct ContactState {
    fz: f64,
    fy: f64,
    d: f64,
    u_wy: f64,
    u_ry: f64,
    /// The wheel's and the rail's vertical displacements at the contact, the excitation.
    u_wz: f64,
    u_rz: f64,
    r: f64,
}

impl ContactState {
    /// The contact at time `t` as a [`Sample`](crate::observe::Sample) with its lateral
    /// channels.
    fn sample(&self, t: f64) -> crate::observe::Sample {
        crate::observe::Sample::new(t, self.fz, self.d, self.u_wz, self.u_rz, self.r)
            .with_lateral(self.fy, self.u_wy, self.u_ry)
    }
}

/// How the two contact forces are computed: the model's laws, or their linearisation about the
/// static state (for the coupled model's fastest rate).
#[derive(Clone, Copy)]
enum Forces {
    Laws,
    Linear { k: f64, c: f64 },
}

impl<C: ContactLaw, I: Integrator, E: Excitation + ?Sized> System<'_, C, I, E> {
    fn parts<'y>(&self, y: &'y [f64]) -> (&'y [f64], &'y [f64], &'y [f64], &'y [f64]) {
        let l = &self.layout;
        (&y[..l.v], &y[l.v..l.l], &y[l.l..l.r], &y[l.r..l.dim])
    }

    /// The contact forces and kinematics; fills the tracks' derivatives when `d` is given.
    fn evaluate(
        &self,
        t: f64,
        y: &[f64],
        forces: Forces,
        d_tracks: Option<(&mut [f64], &mut [f64], &mut [f64])>,
    ) -> ContactState {
        let s = self.s;
        let tr = &s.track;
        let (e, h) = (tr.contact_offset_m(), tr.contact_height_m());
        let (wh, zv, zl, zr) = self.parts(y);
        let m = self.layout.modes;
        let (q, qd) = (&wh[4..4 + m], &wh[4 + m..4 + 2 * m]);
        let (mut u_wz, mut u_wy, mut v_wy) = (wh[0], wh[1], wh[3]);
        for (i, &[_, _, pz, py]) in self.modes.iter().enumerate() {
            u_wz += pz * q[i];
            u_wy += py * q[i];
            v_wy += py * qd[i];
        }
        let (xv, xl, xr) = (
            tr.vertical().output(zv),
            tr.lateral().output(zl),
            tr.torsion().output(zr),
        );
        let u_rz = xv + e * xr;
        let u_ry = xl + h * xr;
        let r = self.excitation.displacement_m(t);
        let d = crate::solver::coupled::compression_m(u_wz, u_rz, r);
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        // the rail's lateral velocity at the contact is g0 + g1 F_y
        let g0 = || dot(&self.ca_l, zl) + h * dot(&self.ca_r, zr);
        let (fz, fy) = match forces {
            Forces::Laws => {
                let fz = if self.budget.spend(1) {
                    s.contact.force(d)
                } else {
                    f64::NAN
                };
                let fy = if s.coupled && fz > 0.0 {
                    let g0 = g0() + self.g_fz * fz;
                    s.creep
                        .force_with_feedthrough(fz, v_wy - g0, self.g1, s.speed_m_per_s)
                } else {
                    0.0
                };
                (fz, fy)
            }
            Forces::Linear { k, c } => {
                let fz = self.preload_n + k * (d - self.d0);
                let g0 = g0() + self.g_fz * fz;
                (fz, c * (v_wy - g0) / (1.0 + c * self.g1))
            }
        };
        if let Some((dv, dl, dr)) = d_tracks {
            tr.vertical().derivative(zv, fz, dv);
            tr.lateral().derivative(zl, fy, dl);
            tr.torsion().derivative(zr, e * fz + h * fy, dr);
        }
        ContactState {
            fz,
            fy,
            d,
            u_wy,
            u_ry,
            u_wz,
            u_rz,
            r,
        }
    }

    fn contact_state(&self, t: f64, y: &[f64]) -> ContactState {
        self.evaluate(t, y, Forces::Laws, None)
    }

    fn rhs_with(&self, t: f64, y: &[f64], dy: &mut [f64], forces: Forces) {
        let l = self.layout;
        let (dw, rest) = dy.split_at_mut(l.v);
        let (dv, rest) = rest.split_at_mut(l.l - l.v);
        let (dl, dr) = rest.split_at_mut(l.r - l.l);
        let c = self.evaluate(t, y, forces, Some((dv, dl, dr)));
        let s = self.s;
        let [mz, my] = s.wheel.masses_kg();
        let w = self.preload_n;
        let m = l.modes;
        dw[0] = y[2];
        dw[1] = y[3];
        dw[2] = (w - c.fz) / mz;
        dw[3] = -c.fy / my;
        for (i, &[neg_two_zeta_wn, wn2, pz, py]) in self.modes.iter().enumerate() {
            let (q, qd) = (y[4 + i], y[4 + m + i]);
            dw[4 + i] = qd;
            dw[4 + m + i] = neg_two_zeta_wn * qd - wn2 * q + pz * (w - c.fz) - py * c.fy;
        }
    }

    /// The state at rest under the preload: no relative lateral motion, the roll of an offset
    /// contact included.
    fn rest_state(&self) -> Vec<f64> {
        let l = self.layout;
        let tr = &self.s.track;
        let (e, h) = (tr.contact_offset_m(), tr.contact_height_m());
        let w = self.preload_n;
        let mut y = vec![0.0; l.dim];
        tr.vertical().static_state(w, &mut y[l.v..l.l]);
        tr.torsion().static_state(e * w, &mut y[l.r..l.dim]);
        let xv = tr.vertical().output(&y[l.v..l.l]);
        let xr = tr.torsion().output(&y[l.r..l.dim]);
        y[0] = xv + e * xr + self.d0 + self.excitation.displacement_m(0.0);
        y[1] = h * xr;
        y
    }

    /// The largest eigenvalue magnitude of the model linearised about rest, with the contact
    /// stiffness and creep damper at their largest near the preload (at twice the compression
    /// and twice the load).
    fn max_rate(&self) -> Result<f64> {
        let s = self.s;
        let k = s
            .contact
            .stiffness(2.0 * self.d0)
            .max(s.contact.stiffness(self.d0));
        let c = if s.coupled {
            s.creep
                .damping_unchecked(2.0 * self.preload_n, s.speed_m_per_s)
        } else {
            0.0
        };
        if !(k.is_finite() && k >= 0.0 && c.is_finite()) {
            return Err(Error::param(
                "preload_n",
                self.preload_n,
                format!("the contact stiffness near it is {k:e}"),
            ));
        }
        let n = self.layout.dim;
        let forces = Forces::Linear { k, c };
        // the linearised right-hand side is affine: its columns are exact differences
        let base = vec![0.0; n];
        let mut f0 = vec![0.0; n];
        self.rhs_with(0.0, &base, &mut f0, forces);
        let mut a = DMatrix::zeros(n, n);
        let mut yj = vec![0.0; n];
        let mut fj = vec![0.0; n];
        for j in 0..n {
            yj[j] = 1.0;
            self.rhs_with(0.0, &yj, &mut fj, forces);
            for i in 0..n {
                a[(i, j)] = fj[i] - f0[i];
            }
            yj[j] = 0.0;
        }
        crate::system::coupled_max_rate(&a)
    }
}

impl<C: ContactLaw, I: Integrator, E: Excitation + ?Sized> OdeSystem for System<'_, C, I, E> {
    fn dim(&self) -> usize {
        self.layout.dim
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs_with(t, y, dy, Forces::Laws);
    }

    fn switching(&self, t: f64, y: &[f64]) -> Option<f64> {
        Some(self.contact_state(t, y).d)
    }

    fn max_rate_rad_per_s(&self) -> f64 {
        self.max_rate
    }
}
