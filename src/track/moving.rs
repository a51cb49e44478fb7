//! A finite rail on discrete supports with a moving contact, in modal coordinates.

use super::support::{Foundation, FoundationSpec, Rail, SupportLayer};
use super::TrackModel;
use crate::error::{validate, Error, Result};
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The most states a [`MovingLoadRail`] may have (leaving room for the wheel within
/// [`MAX_STATES`](crate::limits::MAX_STATES)).
const MAX_RAIL_STATES: usize = 360;
/// Floquet quadrature points for the residual table's static receptances, all positions
/// together, when the direct solution does not settle (measured 0.4 s; 2²⁴ took 1.5–2.2 s).
const RESIDUAL_FLOQUET_POINTS: usize = 1 << 22;

/// A wheel rolling over discrete supports, in the time domain: a finite Euler–Bernoulli rail,
/// pinned at both ends, on pad – sleeper – ballast supports (or pads alone) at every sleeper,
/// written in its own modes, with the contact point moving along it at the train speed.
///
/// # Model
/// The rail of length `L = bays · d` has the modes `ψ_n(x) = √(2/(ρAL)) sin(nπx/L)` (unit modal
/// mass), `ω_n² = EI (nπ/L)⁴ / ρA`, `n = 1 … N` up to `max_frequency_hz`, each damped with the
/// ratio `η/2` of the rail's loss factor (the loss factor at resonance). The supports sit at
/// `x_j = j d`, `j = 1 … bays − 1` (the pinned ends take the place of the two outermost); each
/// pushes on the rail with `P_j = k_p (w(x_j) − u_j) + c_p (ẇ(x_j) − u̇_j)`, its sleeper mass
/// obeying `m_s ü_j = P_j − k_b u_j − c_b u̇_j`. The contact is at
/// `x_c(t) = L/2 + start_m + V t` (`start_m` from the middle support: 0 over a sleeper, `d/2`
/// mid-span), where the force acts and the rail displacement is read:
///
/// ```text
/// q̈_n + 2ζω_n q̇_n + ω_n² q_n = ψ_n(x_c(t)) F − Σ_j ψ_n(x_j) P_j,     x_r = Σ_n ψ_n(x_c(t)) q_n
/// ```
///
/// As the wheel passes the supports its receptance varies with the period `d/V`: this is the
/// parametric excitation at the sleeper-passing frequency `V/d` and its harmonics.
///
/// Much of that variation lies in the modes above the cut-off (the rail bends locally between
/// the supports): the model keeps their static flexibility as a residual compliance in series
/// with the contact, `c(x) = α_static(x) − α_modal,static(x)`, the exact static receptance of
/// the infinite rail on these supports ([`DiscreteTrack`]) less the modal one, tabulated at
/// 128 positions across a bay ([`MovingLoadRail::residual_compliance_m_per_n`],
/// [`TrackModel::contact_compliance_at`]). Without it the force line at `V/d` came out 40 % low
/// with modes to 5 kHz (found by an independent finite-element calculation); with it the
/// static deflections over a sleeper and mid-span match the Floquet model within 1 % of their
/// difference. The compliance is quasi-static: exact well below the cut-off, less so towards
/// it.
///
/// A hysteretic support layer is given the viscous damping with the same loss at
/// `damping_reference_hz` (`c = η k / 2πf_ref`); give viscous layers to set it exactly. At
/// `t = 0` and zero speed the model is time-invariant, and its receptance
/// ([`Receptance`], at the starting position) tends to [`DiscreteTrack`]'s (Floquet, the same
/// supports, Euler–Bernoulli) as the rail grows long and the modes many — the check in the
/// tests and `docs/validation.md`.
///
/// # Limits
/// Euler–Bernoulli only: the Timoshenko rail's shear makes its modal series converge too slowly
/// for a state-space model of this size (open work). The ends reflect waves: the run must end
/// before the contact is within a quarter of the length of the end it rolls towards
/// ([`MovingLoadRail::valid_until_s`]; the solver refuses a longer run), and at the least
/// damped frequencies (1–2 kHz, about 1 dB/m) reflections from ends 9 m away are 20 dB down.
///
/// ```
/// use wheelrail::track::{MovingLoadRail, TrackModel};
/// let rail = MovingLoadRail::builder().speed_m_per_s(100.0 / 3.6).build()?;
/// assert_eq!(rail.bays(), 60);
/// assert!(rail.is_time_varying());
/// assert!((rail.valid_until_s() - 9.0 / (100.0 / 3.6)).abs() < 1e-9); // 36 m of rail
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// [`DiscreteTrack`]: super::DiscreteTrack
#[derive(Debug, Clone, PartialEq)]
pub struct MovingLoadRail {
    spec: MovingLoadRailBuilder,
    length_m: f64,
    /// `ω_n²`, `2ζω_n`.
    omega_sq: Vec<f64>,
    two_zeta_omega: Vec<f64>,
    /// `ψ_n(x_j)`, row-major `J × N`.
    at_supports: Vec<f64>,
    /// `√(2/(ρAL))`.
    scale: f64,
    /// Pad, ballast `(k, c)` and sleeper mass (`None` for pads alone).
    pad: (f64, f64),
    sleeper: Option<(f64, f64, f64)>,
    /// The static state per unit force at the starting position.
    unit_static: Vec<f64>,
    /// The residual compliance at 128 positions across a bay from a support, m/N.
    residual: Vec<f64>,
}

/// Builder of a [`MovingLoadRail`]; the defaults are the standard ballasted track
/// ([`Foundation::standard_ballasted`]) under UIC60, 60 bays (36 m), modes to 5 kHz, the
/// contact starting over the middle sleeper, hysteretic layers taken at 500 Hz, speed 0.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct MovingLoadRailBuilder {
    rail: Rail,
    foundation: Foundation,
    bays: usize,
    max_frequency_hz: f64,
    speed_m_per_s: f64,
    start_m: f64,
    damping_reference_hz: f64,
}

impl Default for MovingLoadRailBuilder {
    fn default() -> Self {
        Self {
            rail: Rail::uic60(),
            foundation: Foundation::standard_ballasted(),
            bays: 60,
            max_frequency_hz: 5000.0,
            speed_m_per_s: 0.0,
            start_m: 0.0,
            damping_reference_hz: 500.0,
        }
    }
}

impl MovingLoadRailBuilder {
    setters! {
        /// The rail (its shear modulus and shear coefficient are not used).
        rail: Rail,
        /// The supports and their spacing.
        foundation: Foundation,
        /// Bays of rail: the length is `bays` spacings.
        bays: usize,
        /// The highest rail mode kept, Hz.
        max_frequency_hz: f64,
        /// Train speed, m/s (0: a stationary contact).
        speed_m_per_s: f64,
        /// The contact position at `t = 0` from the middle support, m.
        start_m: f64,
        /// Frequency at which a hysteretic support layer's loss is matched by a viscous
        /// damper, Hz.
        damping_reference_hz: f64,
    }

    /// Validates and builds the model.
    ///
    /// # Errors
    /// Fewer than 4 bays; a maximum frequency outside `[10 Hz, 100 kHz]` or below the first
    /// mode; more than 360 states (`2 (modes + supports)`: fewer bays or a lower maximum
    /// frequency); a speed that is neither 0 nor in `[1e-6, 1000]` m/s; a start more than a quarter of the length
    /// from the middle; a reference frequency outside `[0.1 Hz, 1 MHz]`.
    pub fn build(self) -> Result<MovingLoadRail> {
        MovingLoadRail::new(self)
    }
}

fn viscous(layer: &SupportLayer, f_ref_hz: f64) -> (f64, f64) {
    let k = layer.stiffness_n_per_m();
    let c = match (layer.loss_factor(), layer.damping_n_s_per_m()) {
        (Some(eta), _) => eta * k / (2.0 * PI * f_ref_hz),
        (None, Some(c)) => c,
        (None, None) => 0.0,
    };
    (k, c)
}

/// The builder's parameters in their ranges: bays, maximum frequency, speed, damping reference,
/// start.
fn check_parameters(p: &MovingLoadRailBuilder) -> Result<()> {
    if p.bays < 4 {
        return Err(Error::param("bays", p.bays as f64, "must be at least 4"));
    }
    crate::limits::check("bays", p.bays, MAX_RAIL_STATES / 2, "bays")?;
    validate::in_range("max_frequency_hz", p.max_frequency_hz, 10.0, 1e5)?;
    if p.speed_m_per_s != 0.0 {
        // 0 is a stationary contact; a moving one takes the crate's speeds (a subnormal
        // speed would make the model valid for ever and its sleeper passing never come)
        validate::in_limits(
            "speed_m_per_s",
            p.speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )
        .map_err(|e| match e {
            Error::InvalidParameter { name, value, .. } => Error::InvalidParameter {
                name,
                value,
                reason: "must be 0 (a stationary contact) or lie in [1e-6, 1e3]".into(),
            },
            e => e,
        })?;
    }
    validate::in_range("damping_reference_hz", p.damping_reference_hz, 0.1, 1e6)?;
    let length = p.bays as f64 * p.foundation.spacing_m();
    validate::in_range("start_m", p.start_m, -0.25 * length, 0.25 * length)?;
    Ok(())
}

/// The rail's modes up to the maximum frequency (from the free rail's dispersion relation), its
/// states (2 per mode, 2 per sleeper of a two-layer support) within the limit.
fn mode_count(p: &MovingLoadRailBuilder, length: f64) -> Result<usize> {
    let r = &p.rail;
    let (ei, rho_a) = (r.youngs_modulus_pa() * r.second_moment_m4(), r.mass_per_m());
    // the mode count from the free rail's dispersion relation at the maximum frequency
    let k_max = (rho_a * (2.0 * PI * p.max_frequency_hz).powi(2) / ei).powf(0.25);
    let modes = (k_max * length / PI).floor();
    if modes < 1.0 {
        return Err(Error::param(
            "max_frequency_hz",
            p.max_frequency_hz,
            "is below the rail's first mode",
        ));
    }
    let supports = p.bays - 1;
    let per_support = match p.foundation.spec() {
        FoundationSpec::TwoLayer { .. } => 2,
        _ => 0,
    };
    let states = 2.0 * modes + (per_support * supports) as f64;
    if states > MAX_RAIL_STATES as f64 {
        // name what can fix it: the sleepers alone may already be too many
        let sleepers_alone = (per_support * supports) as f64 + 2.0 > MAX_RAIL_STATES as f64;
        return Err(Error::TooLarge {
            name: if sleepers_alone {
                "bays"
            } else {
                "max_frequency_hz"
            }
            .into(),
            value: if sleepers_alone {
                p.bays as f64
            } else {
                p.max_frequency_hz
            },
            what: "rail states (2 per mode, 2 per sleeper)",
            requested: states,
            limit: MAX_RAIL_STATES as f64,
        });
    }
    Ok(modes as usize)
}

impl MovingLoadRail {
    /// A builder with the defaults.
    pub fn builder() -> MovingLoadRailBuilder {
        MovingLoadRailBuilder::default()
    }

    fn new(p: MovingLoadRailBuilder) -> Result<Self> {
        check_parameters(&p)?;
        let length = p.bays as f64 * p.foundation.spacing_m();
        let r = &p.rail;
        let (ei, rho_a) = (r.youngs_modulus_pa() * r.second_moment_m4(), r.mass_per_m());
        let n = mode_count(&p, length)?;
        let supports = p.bays - 1;
        let eta = r.loss_factor();
        let omega_sq: Vec<f64> = (1..=n)
            .map(|m| ei * (m as f64 * PI / length).powi(4) / rho_a)
            .collect();
        let two_zeta_omega = omega_sq.iter().map(|w2| eta * w2.sqrt()).collect();
        let scale = (2.0 / (rho_a * length)).sqrt();
        let at_supports = (1..=supports)
            .flat_map(|j| {
                (1..=n).map(move |m| scale * (m as f64 * PI * j as f64 / p.bays as f64).sin())
            })
            .collect();
        let (pad, sleeper) = match *p.foundation.spec() {
            FoundationSpec::OneLayer { pad, .. } => (viscous(&pad, p.damping_reference_hz), None),
            FoundationSpec::TwoLayer {
                pad,
                sleeper_mass_kg,
                ballast,
                ..
            } => {
                let (kb, cb) = viscous(&ballast, p.damping_reference_hz);
                (
                    viscous(&pad, p.damping_reference_hz),
                    Some((sleeper_mass_kg, kb, cb)),
                )
            }
            #[allow(unreachable_patterns)]
            _ => {
                return Err(Error::input(
                    "foundation",
                    "this kind of support is not modelled",
                ))
            }
        };
        let mut rail = Self {
            spec: p,
            length_m: length,
            omega_sq,
            two_zeta_omega,
            at_supports,
            scale,
            pad,
            sleeper,
            unit_static: Vec::new(),
            residual: Vec::new(),
        };
        rail.unit_static = rail.solve_static()?;
        rail.residual = rail.residual_table()?;
        Ok(rail)
    }

    /// The parameters.
    pub fn spec(&self) -> &MovingLoadRailBuilder {
        &self.spec
    }
    /// Bays of rail.
    pub fn bays(&self) -> usize {
        self.spec.bays
    }
    /// Rail modes kept.
    pub fn modes(&self) -> usize {
        self.omega_sq.len()
    }
    /// Rail length, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }
    /// Train speed, m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.spec.speed_m_per_s
    }
    /// The contact position at `t = 0` from the middle support, m.
    pub fn start_m(&self) -> f64 {
        self.spec.start_m
    }
    /// The sleeper-passing frequency `V/d`, Hz.
    pub fn sleeper_passing_frequency_hz(&self) -> f64 {
        self.spec.speed_m_per_s / self.spec.foundation.spacing_m()
    }

    /// The contact position along the rail at time `t`, m from the rail's left end (a
    /// stationary load, speed 0, stays at its start whatever `t`, ±∞ included).
    #[inline]
    pub fn contact_position_m(&self, time_s: f64) -> f64 {
        let travelled = if self.spec.speed_m_per_s > 0.0 {
            self.spec.speed_m_per_s * time_s
        } else {
            0.0
        };
        self.middle_support_m() + self.spec.start_m + travelled
    }

    /// The contact position at `time_s` as the trait methods use it: kept on the rail (a time
    /// beyond [`valid_until_s`](Self::valid_until_s) the solvers refuse; called by hand, the
    /// contact stops at the rail's end), and a NaN time taken as 0.
    #[inline]
    fn contact_on_rail_m(&self, time_s: f64) -> f64 {
        let t = if time_s.is_nan() { 0.0 } else { time_s };
        self.contact_position_m(t).clamp(0.0, self.length_m)
    }

    /// The support nearest the middle of the rail, m from its left end (the origin of
    /// `start_m` and of the positions of [`TransferReceptance`](super::TransferReceptance)).
    pub fn middle_support_m(&self) -> f64 {
        (self.spec.bays / 2) as f64 * self.spec.foundation.spacing_m()
    }

    /// The residual compliance at `x` (m from the left end), m/N: the static flexibility of the
    /// modes above the cut-off, in series with the contact (see the type's documentation).
    pub fn residual_compliance_m_per_n(&self, x: f64) -> f64 {
        let d = self.spec.foundation.spacing_m();
        let n = self.residual.len();
        let from_middle = x - self.middle_support_m();
        let bays = from_middle / d;
        // near f64::MAX the count of bays overflows; the offset in the bay does not
        let in_bay = if bays.is_finite() {
            bays.rem_euclid(1.0)
        } else {
            from_middle.rem_euclid(d) / d
        };
        let u = in_bay * n as f64;
        let i = (u.floor() as usize).min(n - 1);
        let frac = u - i as f64;
        self.residual[i] * (1.0 - frac) + self.residual[(i + 1) % n] * frac
    }

    /// The last time at which the model may be used, s: when the contact comes within a
    /// quarter of the length of the end it rolls towards (infinite at zero speed).
    pub fn valid_until_s(&self) -> f64 {
        if self.spec.speed_m_per_s > 0.0 {
            (0.25 * self.length_m - self.spec.start_m) / self.spec.speed_m_per_s
        } else {
            f64::INFINITY
        }
    }

    fn n(&self) -> usize {
        self.omega_sq.len()
    }
    fn supports(&self) -> usize {
        self.spec.bays - 1
    }

    /// Calls `f(n, ψ_n(x))` for every mode (one sine and a recurrence).
    #[inline(always)]
    fn for_each_mode_shape(&self, x: f64, mut f: impl FnMut(usize, f64)) {
        let theta = PI * x / self.length_m;
        let (s1, c1) = theta.sin_cos();
        let two_c = 2.0 * c1;
        let (mut prev, mut cur) = (0.0, s1);
        for n in 0..self.n() {
            f(n, self.scale * cur);
            let next = two_c * cur - prev;
            prev = cur;
            cur = next;
        }
    }

    /// The rail states `(q, v)` and sleeper states `(u, u̇)` of a state vector.
    #[inline(always)]
    fn rail_derivative(&self, x_c: f64, z: &[f64], force_n: f64, dz: &mut [f64]) {
        self.rail_derivative_loads(z, dz, |rail, dv| {
            rail.for_each_mode_shape(x_c, |i, psi| dv[i] += psi * force_n)
        })
    }

    /// `ż` with the contact loads added to the modal forces by `loads(self, dv)`.
    #[inline(always)]
    fn rail_derivative_loads(
        &self,
        z: &[f64],
        dz: &mut [f64],
        loads: impl FnOnce(&Self, &mut [f64]),
    ) {
        let n = self.n();
        let j_count = self.supports();
        let (q, rest) = z.split_at(n);
        let (v, sl) = rest.split_at(n);
        let (dq, drest) = dz.split_at_mut(n);
        let (dv, dsl) = drest.split_at_mut(n);
        dq.copy_from_slice(v);
        // the modal forces of the contact and the rail's own stiffness and damping
        for i in 0..n {
            dv[i] = -self.omega_sq[i] * q[i] - self.two_zeta_omega[i] * v[i];
        }
        loads(self, dv);
        let (kp, cp) = self.pad;
        match self.sleeper {
            Some((ms, kb, cb)) => {
                let (u, ud) = sl.split_at(j_count);
                let (du, dud) = dsl.split_at_mut(j_count);
                du.copy_from_slice(ud);
                for j in 0..j_count {
                    let row = &self.at_supports[j * n..(j + 1) * n];
                    let (w, wd) = row
                        .iter()
                        .zip(q.iter().zip(v))
                        .fold((0.0, 0.0), |(a, b), (p, (qi, vi))| (a + p * qi, b + p * vi));
                    let pj = kp * (w - u[j]) + cp * (wd - ud[j]);
                    dud[j] = (pj - kb * u[j] - cb * ud[j]) / ms;
                    for (dvi, p) in dv.iter_mut().zip(row) {
                        *dvi -= p * pj;
                    }
                }
            }
            None => {
                for j in 0..j_count {
                    let row = &self.at_supports[j * n..(j + 1) * n];
                    let (w, wd) = row
                        .iter()
                        .zip(q.iter().zip(v))
                        .fold((0.0, 0.0), |(a, b), (p, (qi, vi))| (a + p * qi, b + p * vi));
                    let pj = kp * w + cp * wd;
                    for (dvi, p) in dv.iter_mut().zip(row) {
                        *dvi -= p * pj;
                    }
                }
            }
        }
    }

    #[inline(always)]
    fn rail_output(&self, x_c: f64, z: &[f64]) -> f64 {
        let mut x = 0.0;
        self.for_each_mode_shape(x_c, |i, psi| x += psi * z[i]);
        x
    }

    /// `ż` with contact forces `forces_n[i]` (N) at `positions_m[i]` (m from the rail's left
    /// end) — several wheels on the rail.
    pub(crate) fn derivative_with_loads(
        &self,
        z: &[f64],
        positions_m: &[f64],
        forces_n: &[f64],
        dz: &mut [f64],
    ) {
        self.rail_derivative_loads(z, dz, |rail, dv| {
            for (x, f) in positions_m.iter().zip(forces_n) {
                rail.for_each_mode_shape(*x, |i, psi| dv[i] += psi * f);
            }
        })
    }

    /// The rail displacement at `x` (m from the left end), m.
    pub(crate) fn displacement_at(&self, x: f64, z: &[f64]) -> f64 {
        self.rail_output(x, z)
    }

    /// The realisation with contacts at `positions_m`: the common state matrix and one input
    /// and output vector per contact (`ż = A z + Σ_i b_i F_i`, `x_r,i = c_iᵀ z`).
    pub(crate) fn multi_state_space(
        &self,
        positions_m: &[f64],
    ) -> Result<(DMatrix<f64>, Vec<DVector<f64>>)> {
        let ss = self.state_space()?;
        let n = self.n();
        let inputs = positions_m
            .iter()
            .map(|x| {
                let mut b = DVector::zeros(ss.dim());
                b.rows_mut(n, n)
                    .copy_from(&DVector::from_vec(self.shapes(*x)));
                b
            })
            .collect();
        Ok((ss.a().clone(), inputs))
    }

    /// The transfer receptance with the load at `load_m` and the response at `response_m`
    /// (m from the rail's left end), m/N: the modes' own, viscous damping as in the time
    /// domain (without the residual compliance, which
    /// [`MovingLoadRail::receptance_at_position`] adds).
    ///
    /// # Errors
    /// A non-finite frequency or a position off the rail.
    pub fn transfer_receptance_at_positions(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> Result<Complex64> {
        validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        validate::in_range("load_m", load_m, 0.0, self.length_m)?;
        validate::in_range("response_m", response_m, 0.0, self.length_m)?;
        let (m, c, k, f) = self.second_order(load_m);
        let g = self.second_order(response_m).3;
        let w = omega_rad_per_s;
        let dofs = f.len();
        let mut z = DMatrix::<Complex64>::zeros(dofs, dofs);
        for r in 0..dofs {
            for col in 0..dofs {
                z[(r, col)] = Complex64::new(k[(r, col)], w * c[(r, col)]);
            }
            z[(r, r)] -= m[r] * w * w;
        }
        let fc = f.map(|v| Complex64::new(v, 0.0));
        let x = z
            .lu()
            .solve(&fc)
            .ok_or_else(|| Error::input("omega_rad_per_s", "the dynamic stiffness is singular"))?;
        let a = g.map(|v| Complex64::new(v, 0.0)).dot(&x);
        if !(a.re.is_finite() && a.im.is_finite()) {
            return Err(Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                "gives a non-finite receptance (overflow)",
            ));
        }
        Ok(a)
    }

    /// Mode shapes at a position.
    fn shapes(&self, x: f64) -> Vec<f64> {
        let mut s = vec![0.0; self.n()];
        self.for_each_mode_shape(x, |i, p| s[i] = p);
        s
    }

    /// Mass, damping and stiffness of the second-order system in `[q (N), u (J)]`, and the
    /// force input at position `x`.
    #[allow(clippy::type_complexity)]
    fn second_order(&self, x: f64) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>, DVector<f64>) {
        let (n, jn) = (self.n(), self.supports());
        let dofs = n + if self.sleeper.is_some() { jn } else { 0 };
        let mut m = DVector::from_element(dofs, 1.0);
        let mut c = DMatrix::zeros(dofs, dofs);
        let mut k = DMatrix::zeros(dofs, dofs);
        for i in 0..n {
            k[(i, i)] = self.omega_sq[i];
            c[(i, i)] = self.two_zeta_omega[i];
        }
        let (kp, cp) = self.pad;
        let phi = DMatrix::from_row_slice(jn, n, &self.at_supports);
        let ptp = phi.transpose() * &phi;
        let mut kv = k.view_mut((0, 0), (n, n));
        kv += &ptp * kp;
        let mut cv = c.view_mut((0, 0), (n, n));
        cv += &ptp * cp;
        if let Some((ms, kb, cb)) = self.sleeper {
            let pt = phi.transpose();
            k.view_mut((0, n), (n, jn)).copy_from(&(&pt * -kp));
            k.view_mut((n, 0), (jn, n)).copy_from(&(&phi * -kp));
            c.view_mut((0, n), (n, jn)).copy_from(&(&pt * -cp));
            c.view_mut((n, 0), (jn, n)).copy_from(&(&phi * -cp));
            for j in 0..jn {
                k[(n + j, n + j)] = kp + kb;
                c[(n + j, n + j)] = cp + cb;
                m[n + j] = ms;
            }
        }
        let mut f = DVector::zeros(dofs);
        f.rows_mut(0, n)
            .copy_from(&DVector::from_vec(self.shapes(x)));
        (m, c, k, f)
    }

    /// The residual compliance across a bay: the exact static receptance of the infinite rail
    /// on these supports ([`DiscreteTrack`](super::DiscreteTrack), Euler–Bernoulli, at 0.1 Hz)
    /// less the modal model's, at 128 positions from the middle support.
    fn residual_table(&self) -> Result<Vec<f64>> {
        let p = &self.spec;
        // the same supports without damping, a rail with the least damping the Floquet method
        // takes: the real part at 0.1 Hz is the static receptance to parts in 10⁶
        let lossless = |l: &SupportLayer| SupportLayer::viscous(l.stiffness_n_per_m(), 0.0);
        let foundation = match *p.foundation.spec() {
            FoundationSpec::OneLayer { pad, spacing_m } => {
                Foundation::new(FoundationSpec::OneLayer {
                    pad: lossless(&pad)?,
                    spacing_m,
                })?
            }
            FoundationSpec::TwoLayer {
                pad,
                sleeper_mass_kg,
                ballast,
                spacing_m,
            } => Foundation::new(FoundationSpec::TwoLayer {
                pad: lossless(&pad)?,
                sleeper_mass_kg,
                ballast: lossless(&ballast)?,
                spacing_m,
            })?,
            #[allow(unreachable_patterns)]
            _ => {
                return Err(Error::input(
                    "foundation",
                    "this kind of support is not modelled",
                ))
            }
        };
        let rail = super::RailBuilder::from(p.rail).loss_factor(1e-3).build()?;
        let exact = super::DiscreteTrack::new(rail, foundation, super::BeamTheory::EulerBernoulli)
            .map_err(|e| e.within("foundation"))?;
        let (_, _, k, _) = self.second_order(self.middle_support_m());
        let lu = k.lu();
        let d = p.foundation.spacing_m();
        let n = 128;
        let offsets: Vec<f64> = (0..n).map(|i| d * i as f64 / n as f64).collect();
        // one factorisation for every position; if that does not settle, the direct solution
        // with its rounding floor, each position settling on its own (a few tenths of a second
        // at most), then the Floquet integral within a budget of points for all positions (a
        // build cannot be cancelled; the integral was first, and took 2 s where it then failed)
        let w0 = 2.0 * PI * 0.1;
        let full: Vec<f64> = exact
            .point_receptances_direct(w0, &offsets)
            .or_else(|_| exact.point_receptances_direct_each(w0, &offsets))
            .or_else(|_| exact.point_receptances_floquet(w0, &offsets, RESIDUAL_FLOQUET_POINTS))?
            .iter()
            .map(|a| a.re)
            .collect();
        offsets
            .iter()
            .zip(full)
            .map(|(u, full)| {
                let (_, _, _, f) = self.second_order(self.middle_support_m() + u);
                let modal = lu.solve(&f).map(|q| f.dot(&q)).ok_or_else(|| {
                    Error::input("foundation", "the static stiffness is singular")
                })?;
                // the truncated modes can only add flexibility; rounding may leave a hair below 0
                Ok((full - modal).max(0.0))
            })
            .collect()
    }

    /// The static state per unit force at the starting position.
    fn solve_static(&self) -> Result<Vec<f64>> {
        self.unit_static_at(self.contact_position_m(0.0))
    }

    /// The static state per unit force at `x` (m from the rail's left end).
    pub(crate) fn unit_static_at(&self, x: f64) -> Result<Vec<f64>> {
        let (_, _, k, f) = self.second_order(x);
        let x = k
            .lu()
            .solve(&f)
            .ok_or_else(|| Error::input("foundation", "the static stiffness is singular"))?;
        let (n, dofs) = (self.n(), x.len());
        let mut state = vec![0.0; 2 * dofs];
        state[..n].copy_from_slice(&x.as_slice()[..n]);
        state[2 * n..2 * n + (dofs - n)].copy_from_slice(&x.as_slice()[n..]);
        if !state.iter().all(|v| v.is_finite()) {
            return Err(Error::input(
                "foundation",
                "the static deflection overflows",
            ));
        }
        Ok(state)
    }

    /// The receptance with the contact held at `position_m` from the rail's left end, m/N
    /// (the model's own transfer function, viscous damping as in the time domain).
    ///
    /// # Errors
    /// A non-finite frequency or a position off the rail.
    pub fn receptance_at_position(
        &self,
        omega_rad_per_s: f64,
        position_m: f64,
    ) -> Result<Complex64> {
        validate::in_range("position_m", position_m, 0.0, self.length_m)?;
        Ok(
            self.transfer_receptance_at_positions(omega_rad_per_s, position_m, position_m)?
                + self.residual_compliance_m_per_n(position_m),
        )
    }
}

/// Positions for several wheels are measured as `start_m` is, from the middle support; the point
/// receptance includes the residual compliance of the modes above the cut-off, a transfer
/// receptance between two points only the modes (the residual part is local).
impl super::TransferReceptance for MovingLoadRail {
    fn transfer_receptance_m_per_n(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> Result<Complex64> {
        let mid = self.middle_support_m();
        // positions relative to the middle support, checked (and quoted) as the caller gave them
        validate::in_range("load_m", load_m, -mid, self.length_m - mid)?;
        validate::in_range("response_m", response_m, -mid, self.length_m - mid)?;
        let on_rail = |x: f64| (mid + x).clamp(0.0, self.length_m);
        let modal = self.transfer_receptance_at_positions(
            omega_rad_per_s,
            on_rail(load_m),
            on_rail(response_m),
        )?;
        // the residual compliance is local: it belongs to the point receptance alone
        Ok(if load_m.to_bits() == response_m.to_bits() {
            modal + self.residual_compliance_m_per_n(mid + load_m)
        } else {
            modal
        })
    }

    /// One dense complex factorisation of the modes and sleepers per evaluation: counted as
    /// `(modes + sleepers)³ / 256` continuous-track evaluations (measured, on a loaded machine:
    /// 15 000–24 000 for the default 60 bays to 5 kHz, counted 19 533; 180–253 for 20 bays to
    /// 1 kHz, counted 168).
    fn evaluation_cost(&self) -> u64 {
        let sleepers = if self.sleeper.is_some() {
            self.supports() as u64
        } else {
            0
        };
        1 + (self.n() as u64 + sleepers).pow(3) / 256
    }
}

impl Receptance for MovingLoadRail {
    /// The receptance at the starting position (NaN for a non-finite frequency).
    fn receptance(&self, w: f64) -> Complex64 {
        self.receptance_at_position(w, self.contact_position_m(0.0))
            .unwrap_or(Complex64::new(f64::NAN, f64::NAN))
    }
}

impl StateSpaceModel for MovingLoadRail {
    #[inline]
    fn state_dim(&self) -> usize {
        2 * self.n()
            + if self.sleeper.is_some() {
                2 * self.supports()
            } else {
                0
            }
    }

    /// The modal forces and the sleepers' coupling: each support's row of mode shapes is
    /// read twice (the rail's displacement and velocity there, the pad force back onto the
    /// modes), `4 n J` operations besides the states' own.
    fn derivative_work(&self) -> u64 {
        let (n, j) = (self.n() as u64, self.supports() as u64);
        (self.state_dim() as u64).saturating_add(n.saturating_mul(j).saturating_mul(4))
    }

    /// The realisation with the contact at its starting position.
    fn state_space(&self) -> Result<StateSpace> {
        let x0 = self.contact_position_m(0.0);
        let (m, c, k, f) = self.second_order(x0);
        let dofs = f.len();
        let mut a = DMatrix::zeros(2 * dofs, 2 * dofs);
        for i in 0..dofs {
            a[(i, dofs + i)] = 1.0;
        }
        for r in 0..dofs {
            for col in 0..dofs {
                a[(dofs + r, col)] = -k[(r, col)] / m[r];
                a[(dofs + r, dofs + col)] = -c[(r, col)] / m[r];
            }
        }
        // states are [q, v, u, u̇]: reorder the [q, u, v, u̇] blocks
        let n = self.n();
        let order: Vec<usize> = (0..n)
            .chain(dofs..dofs + n)
            .chain(n..dofs)
            .chain(dofs + n..2 * dofs)
            .collect();
        let a = DMatrix::from_fn(2 * dofs, 2 * dofs, |r, col| a[(order[r], order[col])]);
        let mut b = DVector::zeros(2 * dofs);
        b.rows_mut(n, n).copy_from(&f.rows(0, n));
        let mut cv = DVector::zeros(2 * dofs);
        cv.rows_mut(0, n).copy_from(&f.rows(0, n));
        StateSpace::new(a, b, cv)
    }

    #[inline]
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]) {
        self.rail_derivative(self.contact_position_m(0.0), state, input_n, d_state)
    }

    #[inline]
    fn output(&self, state: &[f64]) -> f64 {
        self.rail_output(self.contact_position_m(0.0), state)
    }
}

impl TrackModel for MovingLoadRail {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        for (s, u) in state.iter_mut().zip(&self.unit_static) {
            *s = u * force_n;
        }
    }

    #[inline]
    fn derivative_at(&self, time_s: f64, state: &[f64], force_n: f64, d_state: &mut [f64]) {
        self.rail_derivative(self.contact_on_rail_m(time_s), state, force_n, d_state)
    }

    #[inline]
    fn output_at(&self, time_s: f64, state: &[f64]) -> f64 {
        self.rail_output(self.contact_on_rail_m(time_s), state)
    }

    fn is_time_varying(&self) -> bool {
        self.spec.speed_m_per_s > 0.0
    }

    fn valid_until_s(&self) -> f64 {
        MovingLoadRail::valid_until_s(self)
    }

    fn contact_compliance_at(&self, time_s: f64) -> f64 {
        self.residual_compliance_m_per_n(self.contact_on_rail_m(time_s))
    }
}
