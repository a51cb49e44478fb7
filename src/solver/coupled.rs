//! The coupled wheel–track–contact system under an excitation, as an [`OdeSystem`].

use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::excitation::Excitation;
use crate::integrate::{LinearStructure, OdeSystem};
use crate::system::{StateSpace, StateSpaceModel};
use crate::track::TrackModel;
use crate::wheel::WheelModel;
use nalgebra::{DMatrix, DVector};
use std::cell::Cell;

/// The block matrix of wheel and track coupled through a linear contact spring `k` (N/m):
/// states `[track (n_t), wheel (n_w)]`, the rail driven by `+F`, the wheel by `−F`,
/// `F = k (x_w − x_r)`. With `k = 0` the blocks are uncoupled.
pub(crate) fn coupled_matrix(track: &StateSpace, wheel: &StateSpace, k: f64) -> DMatrix<f64> {
    let (t, w) = (track, wheel);
    let (nt, nw) = (t.dim(), w.dim());
    let mut a = DMatrix::zeros(nt + nw, nt + nw);
    a.view_mut((0, 0), (nt, nt))
        .copy_from(&(t.a() - t.b() * t.c().transpose() * k));
    a.view_mut((0, nt), (nt, nw))
        .copy_from(&(t.b() * w.c().transpose() * k));
    a.view_mut((nt, 0), (nw, nt))
        .copy_from(&(w.b() * t.c().transpose() * k));
    a.view_mut((nt, nt), (nw, nw))
        .copy_from(&(w.a() - w.b() * w.c().transpose() * k));
    a
}

/// The contact force `F` with a compliance `c` (m/N) in series: the root of
/// `g(F) = F − force(δ − c F)`, which increases with `F` and changes sign between 0 and
/// `force(δ)`; safeguarded Newton steps on that bracket. Without a compliance (`c ≤ 0`), the
/// force at `δ`.
#[inline]
pub(crate) fn series_force<C: ContactLaw + ?Sized>(contact: &C, delta: f64, t: f64, c: f64) -> f64 {
    let f0 = contact.force_at(delta, t);
    if !(c > 0.0) || !f0.is_finite() || f0 == 0.0 {
        return f0;
    }
    let (mut lo, mut hi) = if f0 > 0.0 { (0.0, f0) } else { (f0, 0.0) };
    let k0 = contact.stiffness(delta);
    let mut f = (f0 / (1.0 + c * k0)).clamp(lo, hi);
    for _ in 0..60 {
        let x = delta - c * f;
        let g = f - contact.force_at(x, t);
        if g == 0.0 {
            return f;
        }
        if g > 0.0 {
            hi = f;
        } else {
            lo = f;
        }
        let slope = 1.0 + c * contact.stiffness(x);
        let mut next = f - g / slope;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - f).abs() <= 1e-14 * f.abs().max(f64::MIN_POSITIVE) {
            return next;
        }
        f = next;
    }
    f
}

/// How far the force at a law's static compression may be from the preload it was asked for,
/// relative: far looser than the crate's laws need (their static compressions give the preload
/// to a few ulp), far tighter than a law whose `static_compression` and `force` disagree.
const STATIC_FORCE_TOLERANCE: f64 = 1e-6;

/// The static compression `d0` (m) a law gave for the preload `w` (N), checked against the law's
/// own `force` at it: a run starts from it, so a user's law whose `static_compression` does not
/// carry the preload (or is not finite) is named, before the run, instead of starting the run
/// out of equilibrium.
pub(crate) fn carried(w: f64, d0: f64, force: impl FnOnce(f64) -> f64) -> Result<f64> {
    let f = if d0.is_finite() { force(d0) } else { f64::NAN };
    if (f - w).abs() <= STATIC_FORCE_TOLERANCE * w.abs() {
        Ok(d0)
    } else {
        Err(Error::input(
            "contact",
            format!(
                "its static compression under the preload {w:e} N is {d0:e} m, where its force is {f:e} N: the run would not start in equilibrium"
            ),
        ))
    }
}

/// The contact compression `d = x_w − x_r − r` (m) of every solver, formed as
/// `(x_w − r) − x_r`: the rail's displacement, the freshest of the three within an integrator
/// stage, enters last, one operation before the force instead of two. One function, so that the
/// solvers round alike (a one-wheel set is bit-identical to the single-wheel run).
#[inline(always)]
pub(crate) fn compression_m(x_w: f64, x_r: f64, r: f64) -> f64 {
    (x_w - r) - x_r
}

/// The realisation of a model, checked against its declared state count.
pub(crate) fn checked_state_space<M: StateSpaceModel + ?Sized>(
    m: &M,
    name: &str,
) -> Result<StateSpace> {
    let ss = m.state_space().map_err(|e| e.within(name))?;
    if ss.dim() != m.state_dim() {
        return Err(Error::input(
            name,
            format!(
                "declares {} states but its realisation has {}",
                m.state_dim(),
                ss.dim()
            ),
        ));
    }
    Ok(ss)
}

/// The coupled system. States: `[track (n_t), wheel (n_w)]`.
pub(crate) struct Coupled<'a, W, T, C, E: ?Sized> {
    pub wheel: &'a W,
    pub track: &'a T,
    pub contact: &'a C,
    pub excitation: &'a E,
    pub preload_n: f64,
    pub n_track: usize,
    pub max_rate: f64,
    pub structure: (StateSpace, StateSpace),
    /// The last excitation evaluation `(t, r(t))`: RK4 evaluates the midpoint twice and the end
    /// of one step is the start of the next, so this saves a quarter to a half of the calls.
    pub last_r: Cell<(f64, f64)>,
    /// The last force evaluation `(t, d, F)`, keyed on the bits of `t` and `d` (the force is a
    /// function of them alone), used if `cache_force`: a run with a costly law records each
    /// sample just before the step that starts from it, so each sample's force is computed
    /// once. (A point law's force is cheaper to compute again than to look up, and its run
    /// records samples in blocks, after their steps.)
    pub last_f: Cell<(u64, u64, f64)>,
    /// Whether `last_f` is used.
    pub cache_force: bool,
    /// The law's work in the current output interval.
    pub budget: super::IntervalBudget,
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, E: Excitation + ?Sized> Coupled<'_, W, T, C, E> {
    #[inline(always)]
    pub fn excitation_at(&self, t: f64) -> f64 {
        let (tc, rc) = self.last_r.get();
        if tc.to_bits() == t.to_bits() {
            return rc;
        }
        let r = self.excitation.displacement_m(t);
        self.last_r.set((t, r));
        r
    }

    /// The contact force (N) at the compression `d` (m) through the series compliance `c`
    /// (m/N), not cached. A NaN compression (a NaN excitation) gives a NaN force: it must not
    /// pass as loss of contact.
    #[inline(always)]
    pub fn point_force(&self, t: f64, d: f64, c: f64) -> f64 {
        if d.is_nan() || !self.budget.spend(1) {
            return f64::NAN;
        }
        series_force(self.contact, d, t, c)
    }

    /// Whether the track is time-invariant and has no series compliance: then the system is
    /// the one [`OdeSystem::linear_structure`] describes (and the fixed-size loop steps).
    #[inline]
    pub fn is_plain(&self) -> bool {
        !self.track.is_time_varying() && self.track.contact_compliance_at(0.0) == 0.0
    }

    /// `(x_r, x_w, r, d, F)` at time `t`.
    #[inline(always)]
    pub fn contact_state(&self, t: f64, y: &[f64]) -> (f64, f64, f64, f64, f64) {
        let (x_r, x_w) = self.outputs(t, y);
        self.contact_from(t, x_r, x_w, self.excitation_at(t))
    }

    /// The rail's and the wheel's displacements `(x_r, x_w)` at time `t` (the rail's without
    /// the series compliance's share).
    #[inline(always)]
    pub fn outputs(&self, t: f64, y: &[f64]) -> (f64, f64) {
        let (z, w) = y.split_at(self.n_track);
        (self.track.output_at(t, z), self.wheel.output(w))
    }

    /// [`Coupled::contact_state`] from the displacements of [`Coupled::outputs`] and the
    /// excitation `r = r(t)`.
    #[inline(always)]
    pub fn contact_from(&self, t: f64, x_r: f64, x_w: f64, r: f64) -> (f64, f64, f64, f64, f64) {
        let d = compression_m(x_w, x_r, r);
        let c = self.track.contact_compliance_at(t);
        let f = if !self.cache_force {
            self.point_force(t, d, c)
        } else {
            match self.last_f.get() {
                (tc, dc, fc) if tc == t.to_bits() && dc == d.to_bits() => fc,
                _ => {
                    let f = self.point_force(t, d, c);
                    self.last_f.set((t.to_bits(), d.to_bits(), f));
                    f
                }
            }
        };
        if c > 0.0 {
            // the rail under the wheel includes the series compliance; the contact sees the rest
            return (x_r + c * f, x_w, r, d - c * f, f);
        }
        (x_r, x_w, r, d, f)
    }
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, E: Excitation + ?Sized> OdeSystem
    for Coupled<'_, W, T, C, E>
{
    fn dim(&self) -> usize {
        self.n_track + self.wheel.state_dim()
    }

    #[inline(always)]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        let (.., f) = self.contact_state(t, y);
        let (z, w) = y.split_at(self.n_track);
        let (dz, dw) = dy.split_at_mut(self.n_track);
        self.track.derivative_at(t, z, f, dz);
        self.wheel.derivative(w, self.preload_n - f, dw);
    }

    fn switching(&self, t: f64, y: &[f64]) -> Option<f64> {
        self.contact
            .can_separate()
            .then(|| self.contact.separation_at(self.contact_state(t, y).3, t))
    }

    fn max_rate_rad_per_s(&self) -> f64 {
        self.max_rate
    }

    fn linear_structure(&self) -> Option<LinearStructure> {
        if !self.is_plain() {
            return None;
        }
        let (t, w) = (&self.structure.0, &self.structure.1);
        let (nt, nw) = (t.dim(), w.dim());
        let a = coupled_matrix(t, w, 0.0);
        let mut force_input = DVector::zeros(nt + nw);
        force_input.rows_mut(0, nt).copy_from(t.b());
        force_input.rows_mut(nt, nw).copy_from(&(-w.b()));
        let mut constant_input = DVector::zeros(nt + nw);
        constant_input
            .rows_mut(nt, nw)
            .copy_from(&(w.b() * self.preload_n));
        let mut compression_output = DVector::zeros(nt + nw);
        compression_output.rows_mut(0, nt).copy_from(&(-t.c()));
        compression_output.rows_mut(nt, nw).copy_from(w.c());
        // the parts are the validated realisations of the models: finite and of matching sizes
        let ls = LinearStructure::new(a, force_input, constant_input, compression_output).ok()?;
        // the tangent at the preload, where the run starts (a law that cannot be linearised
        // leaves the whole force to the held remainder)
        let w = self.preload_n;
        let point = match (
            self.contact.linearised(w),
            self.contact.static_compression(w),
        ) {
            (Ok(lin), Ok(d0)) => Some((lin.stiffness_n_per_m(), d0)),
            _ => None,
        };
        Some(match point {
            Some((k0, d0)) => ls.clone().with_operating_point(k0, d0, w).unwrap_or(ls),
            None => ls,
        })
    }

    #[inline]
    fn excitation_m(&self, t: f64) -> f64 {
        self.excitation_at(t)
    }

    #[inline]
    fn contact_force(&self, t: f64, compression_m: f64) -> (f64, f64) {
        if compression_m.is_nan() || !self.budget.spend(1) {
            return (f64::NAN, f64::NAN);
        }
        (
            self.contact.force_at(compression_m, t),
            self.contact.stiffness(compression_m),
        )
    }
}
