//! A rail on periodic discrete supports: receptances by the Floquet (lattice-sum) method.

use super::support::{Foundation, Rail};
use super::timoshenko::timoshenko_roots;
use crate::error::{validate, Error, Result};
use crate::system::Receptance;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// The beam theory of a rail.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum BeamTheory {
    /// Bending only (no shear deformation, no rotary inertia).
    EulerBernoulli,
    /// Bending with shear deformation and rotary inertia.
    Timoshenko,
}

/// Relative accuracy the Floquet integral is converged to (the change between `M` and `2M`
/// quadrature points, relative to the receptance).
const TOLERANCE: f64 = 1e-10;
/// The most quadrature points of the Floquet integral.
const MAX_POINTS: usize = 1 << 20;
/// The fewest points.
const MIN_POINTS: usize = 64;
/// Supports each side of the load in [`DiscreteTrack::transfer_receptance_direct`].
const MAX_DIRECT_HALF: usize = 512;

/// An infinite rail on discrete supports at a uniform spacing `d`: each support a rail pad,
/// a sleeper mass and the ballast (or a pad alone), the parameters of a [`Foundation`] used
/// *as they are* — at points — instead of smeared into a continuous bed as in
/// [`TimoshenkoTrack`](super::TimoshenkoTrack).
///
/// # Method
/// The free rail (no support) has the point-force Green's function
/// `G(x) = Σ_j a_j e^{−i k_j |x|}` (two waves, `Im k_j < 0`; Euler–Bernoulli or Timoshenko).
/// The supports at `x_n = n d` push back with `R_n = −k_s(ω) w(x_n)`, `k_s` the support's
/// dynamic stiffness ([`Foundation::support_stiffness`]). For a unit force at `x_F` the
/// periodicity turns the infinite set of equations for the `R_n` into one equation per
/// Floquet wavenumber `θ` (the lattice transform `ρ(θ) = Σ R_n e^{inθ}`), whose solution gives
///
/// ```text
/// α(x_R, x_F) = G(x_R − x_F) − (1/2π) ∫_{−π}^{π} k_s Ĝ_F(θ) Ĝ_R(−θ) / (1 + k_s Ĝ_0(θ)) dθ
/// Ĝ_x(θ) = Σ_n G(n d − x) e^{inθ}     (geometric series of each wave: closed form)
/// ```
///
/// For a load and a response in the same bay (every point receptance) the integrand is a
/// rational function of `cos θ` and the integral is evaluated in closed form from its four
/// poles: the free rail's two waves, whose contributions cancel the direct term, and the two
/// Floquet waves of the supported rail, `1 + k_s Ĝ_0 = 0` (see `floquet_closed_form` in the
/// source), a few microseconds a frequency. Its rounding error is estimated by evaluating it
/// twice more with every operation's rounding perturbed (Monte Carlo arithmetic); the form is
/// used where ten times that estimate is below 1e-9 of the value, or where the estimate is
/// below the numerical methods' own floor (1e-13 of the free rail's receptance), and not
/// where its terms exceed the value 10⁵-fold. Elsewhere — closely spaced supports (`|k d|`
/// small, where the two waves' terms cancel inside the form), transfer receptances decayed to
/// their terms' rounding, between bays — the integral is evaluated numerically:
/// the integrand is smooth and 2π-periodic, so the trapezoid rule converges exponentially; the
/// number of points is doubled until two estimates agree to 1e-10 of the receptance plus
/// 1e-13 of the integrand's size (at most 2²⁰ points). At low frequency the free rail's
/// propagating wave hardly decays over a bay and the integrand has a narrow peak; there (when
/// more than 2¹⁸ points would be needed), and wherever the integral has not converged, the same
/// equations are solved directly for the reactions of `±N` supports around the load, `N`
/// doubled from 16 to 256 until the receptance settles — the method of
/// [`DiscreteTrack::transfer_receptance_direct`], the independent oracle of the Floquet
/// integral in the tests. When neither converges (a rail whose waves hardly decay: supports of
/// almost no stiffness or damping at very low frequency) the fallible methods return an error;
/// each call is bounded (about a second at worst).
///
/// Accuracy, relative, of point receptances over a support, measured against a trapezoid sum
/// of the same receptance in a form without the free rail's cancellation
/// (`cargo test --release --lib accuracy_table -- --ignored --nocapture`; an outside harness
/// with its own free rail agreed): the standard track 2e-12 at 1 Hz, 1e-11 at 0.5 Hz, 3e-10 at
/// 0.1 Hz (the double-precision trapezoid of the method above: 9e-9 there, against an
/// extended-precision sum, `tests/oracles/floquet_extended.py`); in general about 1e-9 or
/// 1e-13 of the free rail's receptance, whichever is larger, for supports 5 cm apart or more.
/// That floor matters where the supports are stiff for the rail at low frequency
/// (`|G_free(0)| ≫ |α|`), where every method here loses digits: 1e10 N/m supports 0.6 m apart
/// 2e-7 at 0.1 Hz; 1e12 N/m up to 4e-6 at 0.6 m and 2e-5 at 5 cm below 1 Hz. Closely spaced
/// supports are outside that claim: 1 cm apart (1e6 N/m) the numerical integral is within
/// 7e-9 (2–10 Hz); 3 mm apart and closer, below 100 Hz, neither method converges (an error).
/// A transfer receptance between bays is accurate to about 1e-13 of the point receptance in
/// absolute terms, so far from the load, where it has decayed below that, its value is
/// rounding noise.
///
/// Frequencies: the free rail has no Green's function at 0 Hz, and below 0.1 Hz the value at
/// 0.1 Hz is returned (the receptance is flat there to about `(0.1 Hz / f₁)²`, parts in 10⁴ for
/// a track whose first resonance `f₁` is above 10 Hz); above 1 GHz the value at 1 GHz. A
/// negative frequency gives the value at `|ω|` (as the continuous tracks).
///
/// Positions are along the rail, m, with a support at `x = 0` (so `x = d/2` is mid-span).
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::{DiscreteTrack, TimoshenkoTrack};
/// let track = DiscreteTrack::standard();
/// let w = 2.0 * std::f64::consts::PI * 100.0;
/// let over_sleeper = track.receptance_at(w, 0.0)?;
/// let mid_span = track.receptance_at(w, 0.3)?;
/// // at 100 Hz the bay is short compared with the bending wavelength: both positions
/// // are within 0.3 dB of the smeared (continuous) track
/// let smeared = TimoshenkoTrack::standard().receptance(w);
/// for a in [over_sleeper, mid_span] {
///     assert!((20.0 * (a.norm() / smeared.norm()).log10()).abs() < 0.3);
/// }
/// // at the pinned–pinned frequency the rail bends between supports that do not move:
/// // mid-span is far more flexible than the rail above a sleeper
/// let pp = 2.0 * std::f64::consts::PI * track.pinned_pinned_frequency_hz();
/// assert!(track.receptance_at(pp, 0.3)?.norm() > 5.0 * track.receptance_at(pp, 0.0)?.norm());
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// Configuration form: `{"rail": {…}, "foundation": {…}, "beam": "timoshenko"}`
/// ([`SupportedRailSpec`]).
///
/// # References
/// D. J. Thompson, *Railway Noise and Vibration* (2009), §3.4–3.5 (periodic supports,
/// pinned–pinned resonance); D. J. Mead, "Wave propagation in continuous periodic structures",
/// JSV 190 (1996) 495–524.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteTrack {
    rail: Rail,
    foundation: Foundation,
    beam: BeamTheory,
}

/// The free rail's two waves `a_j e^{−i k_j |x|}`.
#[derive(Debug, Clone, Copy)]
struct FreeRail {
    a: [Complex64; 2],
    k: [Complex64; 2],
}

impl FreeRail {
    fn at(&self, x: f64) -> Complex64 {
        let x = x.abs();
        let i = Complex64::i();
        self.a[0] * (-i * self.k[0] * x).exp() + self.a[1] * (-i * self.k[1] * x).exp()
    }
}

/// The parts of the lattice sums of one wave at one offset `u ∈ [0, d)`:
/// `Σ_n e^{−ik|nd − u|} e^{inθ} = e^{iθ} A / (1 − e^{iθ}E) + B / (1 − e^{−iθ}E)` with
/// `A = e^{−ik(d−u)}`, `B = e^{−iku}`, `E = e^{−ikd}`.
#[derive(Debug, Clone, Copy)]
struct Offset {
    a: [Complex64; 2],
    b: [Complex64; 2],
}

/// The closed form is used where ten times its estimated rounding error ([`Noisy`]; the
/// estimate was up to 7 times below the error measured against the trapezoid rule) is below
/// this, relative.
const CLOSED_FORM_TOLERANCE: f64 = 1e-9;
/// The factor on the closed form's error estimate.
const CLOSED_FORM_SAFETY: f64 = 10.0;
/// The closed form is used where its terms are at most this many times its value (their sum's
/// rounding then below 1e-10 of it).
const CLOSED_FORM_MAX_TERMS: f64 = 1e5;
/// Where neither numerical method converges, the closed form is used if its estimated rounding
/// error is below this, relative.
const CLOSED_FORM_FALLBACK: f64 = 1e-6;

/// A complex value in an arithmetic whose every operation may perturb its result by a
/// pseudo-random relative amount of up to one unit roundoff (Monte Carlo arithmetic, the
/// CESTAC method: J. Vignes, *Math. Comput. Simul.* 35 (1993) 233–261): the spread of a few
/// evaluations so perturbed estimates the rounding error of the plain one, cancellations
/// inside the formula included, where a worst-case running bound overestimates it by orders of
/// magnitude. `s` is the perturbation's seed, mixed through every operation (0: the plain
/// arithmetic, no perturbation).
#[derive(Debug, Clone, Copy)]
struct Noisy {
    v: Complex64,
    s: u64,
}

impl Noisy {
    /// A value of evaluation `run` (0: plain), the `n`-th input.
    fn input(v: Complex64, run: u64, n: u64) -> Self {
        let s = if run == 0 {
            0
        } else {
            mix(run.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ n) | 1
        };
        Self { v, s }.rounded()
    }
    /// `v` perturbed by the seed's relative amount in each part.
    fn rounded(self) -> Self {
        if self.s == 0 {
            return self;
        }
        let s = mix(self.s) | 1;
        let unit = |bits: u64| (bits >> 11) as f64 / (1u64 << 52) as f64 - 1.0;
        let (a, b) = (unit(s), unit(mix(s ^ 0x5851_f42d_4c95_7f2d)));
        Self {
            v: Complex64::new(
                self.v.re * (1.0 + a * f64::EPSILON),
                self.v.im * (1.0 + b * f64::EPSILON),
            ),
            s,
        }
    }
    fn of(v: Complex64, a: u64, b: u64, op: u64) -> Self {
        let s = if a == 0 && b == 0 {
            0
        } else {
            mix(a ^ b.rotate_left(23) ^ op) | 1
        };
        Self { v, s }.rounded()
    }
    fn sin(self) -> Self {
        Self::of(self.v.sin(), self.s, 0, 1)
    }
    fn cos(self) -> Self {
        Self::of(self.v.cos(), self.s, 0, 2)
    }
    fn sqrt(self) -> Self {
        Self::of(self.v.sqrt(), self.s, 0, 3)
    }
}

/// A 64-bit mixer (splitmix64's finaliser).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl std::ops::Add for Noisy {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::of(self.v + o.v, self.s, o.s, 4)
    }
}

impl std::ops::Sub for Noisy {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::of(self.v - o.v, self.s, o.s, 5)
    }
}

impl std::ops::Mul for Noisy {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::of(self.v * o.v, self.s, o.s, 6)
    }
}

/// Scaling by a real (a position, 4, ½).
impl std::ops::Mul<f64> for Noisy {
    type Output = Self;
    fn mul(self, x: f64) -> Self {
        Self::of(self.v * x, self.s, 0, 7)
    }
}

impl std::ops::Div for Noisy {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        Self::of(self.v / o.v, self.s, o.s, 8)
    }
}

/// The closed form of the Floquet integral: its value, the estimate of its rounding error
/// (m/N) and the sum of its terms' magnitudes (m/N).
#[derive(Debug, Clone, Copy)]
struct ClosedForm {
    value: Complex64,
    spread: f64,
    size: f64,
}

impl ClosedForm {
    /// Whether it is used: its terms within 10⁵ of the result (a transfer receptance decayed
    /// below its terms' rounding is not, nor the two residues of a double Floquet root; the
    /// spread underestimated such a cancellation 27-fold), and either ten times its estimated
    /// error within the tolerance, or its estimated error within the floor of the numerical
    /// methods (1e-13 of the free rail's receptance, their convergence tests' own: estimated no
    /// worse than they, where at low frequency every method loses digits).
    fn accepted(&self, g: &FreeRail) -> bool {
        self.within(CLOSED_FORM_TOLERANCE)
            || (self.terms_within_limit() && self.spread <= 1e-13 * g.at(0.0).norm())
    }

    /// Its terms within 10⁵ of the result and ten times its estimated error within `relative`
    /// of it.
    fn within(&self, relative: f64) -> bool {
        self.terms_within_limit()
            && CLOSED_FORM_SAFETY * self.spread <= relative * self.value.norm()
    }

    fn terms_within_limit(&self) -> bool {
        self.size <= CLOSED_FORM_MAX_TERMS * self.value.norm()
    }
}

/// The position of `x` in its bay: `(bay index, offset in [0, d))`.
fn bay(x: f64, d: f64) -> (i64, f64) {
    let m = (x / d).floor();
    let u = (x - m * d).clamp(0.0, d);
    if u >= d {
        (m as i64 + 1, 0.0)
    } else {
        (m as i64, u)
    }
}

impl DiscreteTrack {
    /// A rail of the given beam theory on discrete supports with the foundation's parameters
    /// (its spacing is the support spacing).
    ///
    /// # Errors
    /// A rail with almost no material damping (`loss_factor` below 1e-3: the method needs the
    /// waves to decay); parameters whose smeared receptance overflows (as
    /// [`TimoshenkoTrack::new`](super::TimoshenkoTrack::new)).
    pub fn new(rail: Rail, foundation: Foundation, beam: BeamTheory) -> Result<Self> {
        if !(rail.loss_factor() >= 1e-3) {
            return Err(Error::param(
                "rail.loss_factor",
                rail.loss_factor(),
                "must be at least 1e-3 for a discretely supported rail (its waves must decay for the method to converge)",
            ));
        }
        // the smeared track has the same parameters: its check catches an overflow over
        // 1 mHz – 1 MHz
        super::TimoshenkoTrack::new(rail, foundation)?;
        let t = Self {
            rail,
            foundation,
            beam,
        };
        Ok(t)
    }

    /// UIC60, Timoshenko, on the standard ballasted supports at 0.6 m
    /// ([`Foundation::standard_ballasted`]).
    pub fn standard() -> Self {
        Self {
            rail: Rail::uic60(),
            foundation: Foundation::standard_ballasted(),
            beam: BeamTheory::Timoshenko,
        }
    }

    /// The same track with another beam theory.
    pub fn with_beam(self, beam: BeamTheory) -> Self {
        Self { beam, ..self }
    }

    /// The rail.
    pub fn rail(&self) -> &Rail {
        &self.rail
    }
    /// The supports.
    pub fn foundation(&self) -> &Foundation {
        &self.foundation
    }
    /// The beam theory.
    pub fn beam(&self) -> BeamTheory {
        self.beam
    }
    /// Support spacing, m.
    pub fn spacing_m(&self) -> f64 {
        self.foundation.spacing_m()
    }

    /// The free rail's Green's function at `w` rad/s (> 0).
    fn free_rail(&self, w: f64) -> FreeRail {
        let r = &self.rail;
        match self.beam {
            BeamTheory::EulerBernoulli => {
                let ei = Complex64::new(1.0, r.loss_factor())
                    * r.youngs_modulus_pa()
                    * r.second_moment_m4();
                let k = super::euler_bernoulli::fourth_root(r.mass_per_m() * w * w / ei);
                let k3 = k * k * k;
                FreeRail {
                    a: [-Complex64::i() / (4.0 * ei * k3), -1.0 / (4.0 * ei * k3)],
                    k: [k, -Complex64::i() * k],
                }
            }
            BeamTheory::Timoshenko => {
                let (k1, k2, b1, b2, kga) = timoshenko_roots(r, Complex64::new(0.0, 0.0), w);
                let c = -Complex64::i() / (2.0 * kga * (b2 - b1));
                FreeRail {
                    a: [c * b2 / k1, -c * b1 / k2],
                    k: [k1, k2],
                }
            }
        }
    }

    /// The frequency the computation is made at: `|ω|` within 0.1 Hz – 1 GHz.
    fn working_omega(omega: f64) -> f64 {
        omega.abs().clamp(2.0 * PI * 0.1, 2.0 * PI * 1e9)
    }

    /// The point receptance at `position_m` along the rail (a support at 0, mid-span at
    /// `d/2`), m/N, at `omega_rad_per_s`.
    ///
    /// # Errors
    /// A non-finite frequency or position, or a position beyond ±1e6 m; neither the Floquet
    /// integral nor the direct solution converging (see the type's documentation).
    pub fn receptance_at(&self, omega_rad_per_s: f64, position_m: f64) -> Result<Complex64> {
        // named as the caller wrote it, before the transfer receptance names its load point
        validate::in_range("position_m", position_m, -1e6, 1e6)?;
        self.transfer_receptance(omega_rad_per_s, position_m, position_m)
    }

    /// The transfer receptance: the rail displacement at `response_m` per unit force at
    /// `load_m` (positions along the rail, a support at 0), m/N, at `omega_rad_per_s`.
    /// Symmetric in the two positions (reciprocity).
    ///
    /// # Errors
    /// As [`DiscreteTrack::receptance_at`]; positions more than 1000 bays apart.
    pub fn transfer_receptance(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> Result<Complex64> {
        let (value, converged) = self.transfer_best_effort(omega_rad_per_s, load_m, response_m)?;
        if converged {
            Ok(value)
        } else {
            Err(Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                "neither the Floquet integral (2²⁰ points) nor the direct solution (±256 supports) converged: the track's waves hardly decay here",
            ))
        }
    }

    /// The transfer receptance and whether it converged (if not, the Floquet estimate with
    /// the most points).
    fn transfer_best_effort(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
    ) -> Result<(Complex64, bool)> {
        validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        validate::in_range("load_m", load_m, -1e6, 1e6)?;
        validate::in_range("response_m", response_m, -1e6, 1e6)?;
        let d = self.spacing_m();
        let (mf, uf) = bay(load_m, d);
        let (mr, ur) = bay(response_m, d);
        let m = mr - mf;
        if m.unsigned_abs() > 1000 {
            return Err(Error::param(
                "response_m",
                response_m,
                format!("is more than 1000 bays from the load at {load_m} m"),
            ));
        }
        let w = Self::working_omega(omega_rad_per_s);
        let g = self.free_rail(w);
        let ks = self.foundation.support_stiffness(w);
        // the free rail's propagating wave decays by |Im k| d per bay: the integrand's narrowest
        // feature; the trapezoid rule needs about 30 / that many points
        let narrowest = g.k.iter().map(|k| k.im.abs()).fold(f64::INFINITY, f64::min) * d;
        let xr = m as f64 * d + ur;
        // within a bay the closed form, where its estimated rounding error is within the
        // tolerance or the numerical methods' own floor (1e-13 of the free rail's receptance)
        let closed = (m == 0)
            .then(|| self.floquet_closed_form(&g, ks, uf, ur))
            .flatten();
        if let Some(cf) = closed.filter(|cf| cf.accepted(&g)) {
            return Ok((cf.value, true));
        }
        if 30.0 / narrowest > (MAX_POINTS / 4) as f64 {
            if let Ok(a) = self.direct(&g, ks, uf, xr) {
                return Ok((a, true));
            }
        }
        let (estimate, converged, _) = self.floquet(&g, ks, d, uf, ur, m, MAX_POINTS);
        if converged {
            return Ok((estimate, true));
        }
        match (self.direct(&g, ks, uf, xr), closed) {
            (Ok(a), _) => Ok((a, true)),
            // neither numerical method converges (closely spaced supports, waves that hardly
            // decay): the closed form where its estimated error is below the fallback's bound
            (Err(_), Some(cf)) if cf.within(CLOSED_FORM_FALLBACK) => Ok((cf.value, true)),
            (Err(_), _) => Ok((estimate, false)),
        }
    }

    /// The Floquet integral for a load and a response in the same bay (offsets `uf`, `ur`) in
    /// closed form, with an estimate of its rounding error (m/N; the spread of two evaluations
    /// whose every operation's rounding is perturbed, [`Noisy`]); `None` where it overflows.
    ///
    /// With `t = cos θ` the lattice sums are rational in `t`: for wave `j`, with
    /// `c_j = cos k_j d`, `Ĝ_u(±θ) = Σ_j (P_j z^{±1} + Q_j)/(t − c_j)`,
    /// `P_j = −i a_j sin k_j u`, `Q_j = −i a_j sin k_j(d − u)`, and
    /// `Ĝ_0 = Σ_j β_j/(t − c_j)`, `β_j = −i a_j sin k_j d`. The odd part of `Ĝ_F(θ)Ĝ_R(−θ)`
    /// integrates to zero against the even `1/(1 + k_s Ĝ_0)`, so the integrand is a proper
    /// rational function of `t` with simple poles at `c_j` and at the two roots `τ` of
    /// `1 + k_s Ĝ_0(τ) = 0` (the Floquet waves, `cos κd = τ`), and
    /// `(1/2π) ∫ dθ / (τ − cos θ) = 1/√(τ² − 1)` (the branch with `|τ + √(τ² − 1)| > 1`).
    /// The poles at `c_j` (the free rail's waves) have residues `n_jj(c_j)/β_j`; with the
    /// direct term they sum to `−i Σ_j a_j sin k_j|u_R − u_F|` (zero for a point receptance:
    /// the free rail's waves cancel exactly), which leaves
    ///
    /// ```text
    /// α = −i Σ_j a_j sin k_j|u_R − u_F| + Σ_τ N(τ) / (G₀′(τ) √(τ² − 1))
    /// N(t) = Σ_{jj′} (P_j^F P_j′^R + Q_j^F Q_j′^R + t (P_j^F Q_j′^R + Q_j^F P_j′^R)) / ((t − c_j)(t − c_j′))
    /// ```
    ///
    /// The form loses digits where `|k_j d|` is small — the two waves' terms then nearly cancel
    /// in `β₀ + β₁` and in `N`, and `τ` and the `c_j` crowd near 1 — that is at low frequency
    /// with stiff supports and at any frequency with closely spaced ones, and near a double
    /// Floquet root; the error estimate sees each of these (a worst-case running bound
    /// overestimated it by 10⁴–10⁶ on the standard track at 0.1 Hz).
    fn floquet_closed_form(
        &self,
        g: &FreeRail,
        ks: Complex64,
        uf: f64,
        ur: f64,
    ) -> Option<ClosedForm> {
        let (value, size) = self.floquet_closed_form_in(g, ks, uf, ur, 0);
        // the rounding error: the spread of two evaluations with perturbed rounding
        let spread = (1..=2)
            .map(|run| (self.floquet_closed_form_in(g, ks, uf, ur, run).0 - value).norm())
            .fold(0.0, f64::max);
        let finite = value.re.is_finite() && value.im.is_finite() && spread.is_finite();
        finite.then_some(ClosedForm {
            value,
            spread,
            size,
        })
    }

    /// The closed form of [`DiscreteTrack::floquet_closed_form`] in the arithmetic of
    /// evaluation `run` (0: plain; others perturb each operation's rounding, [`Noisy`]).
    // the two waves indexed alike in several arrays read like the formula
    #[allow(clippy::needless_range_loop)]
    fn floquet_closed_form_in(
        &self,
        g: &FreeRail,
        ks: Complex64,
        uf: f64,
        ur: f64,
        run: u64,
    ) -> (Complex64, f64) {
        let d = self.spacing_m();
        let zero = Noisy::input(Complex64::new(0.0, 0.0), 0, 0);
        let minus_i = Noisy::input(-Complex64::i(), 0, 0);
        let (mut c, mut beta) = ([zero; 2], [zero; 2]);
        let (mut pf, mut qf, mut pr, mut qr) = (c, c, c, c);
        let mut direct = zero;
        for j in 0..2 {
            let a = Noisy::input(g.a[j], run, 2 * j as u64);
            let k = Noisy::input(g.k[j], run, 2 * j as u64 + 1);
            let ia = minus_i * a;
            c[j] = (k * d).cos();
            beta[j] = ia * (k * d).sin();
            pf[j] = ia * (k * uf).sin();
            qf[j] = ia * (k * (d - uf)).sin();
            pr[j] = ia * (k * ur).sin();
            qr[j] = ia * (k * (d - ur)).sin();
            direct = direct + ia * (k * (ur - uf).abs()).sin();
        }
        // (t − c₀)(t − c₁) + k_s β₀ (t − c₁) + k_s β₁ (t − c₀) = t² − b t + p
        let ks = Noisy::input(ks, run, 4);
        let (s0, s1) = (ks * beta[0], ks * beta[1]);
        let b = c[0] + c[1] - s0 - s1;
        let p = c[0] * c[1] - s0 * c[1] - s1 * c[0];
        let disc = (b * b - p * 4.0).sqrt();
        let big = if (b.v.conj() * disc.v).re >= 0.0 {
            (b + disc) * 0.5
        } else {
            (b - disc) * 0.5
        };
        let roots = [big, p / big];
        let numerator = |t: Noisy| {
            let mut n = zero;
            for j in 0..2 {
                for l in 0..2 {
                    let top = pf[j] * pr[l] + qf[j] * qr[l] + t * (pf[j] * qr[l] + qf[j] * pr[l]);
                    n = n + top / ((t - c[j]) * (t - c[l]));
                }
            }
            n
        };
        let slope = |t: Noisy| {
            zero - (beta[0] / ((t - c[0]) * (t - c[0])) + beta[1] / ((t - c[1]) * (t - c[1])))
        };
        let one = Noisy::input(Complex64::new(1.0, 0.0), 0, 0);
        let (mut value, mut size) = (direct, direct.v.norm());
        for tau in roots {
            let term = numerator(tau) / (slope(tau) * (tau - one).sqrt() * (tau + one).sqrt());
            value = value + term;
            size += term.v.norm();
        }
        (value.v, size)
    }

    /// The Floquet integral for a load at offset `uf` and the response at offset `ur` in the
    /// bay `m` bays away, on at most `max_points` points: the estimate, whether it converged,
    /// and the integrand evaluations it took.
    // the two waves indexed alike in five arrays read like the formula
    #[allow(clippy::needless_range_loop, clippy::too_many_arguments)]
    fn floquet(
        &self,
        g: &FreeRail,
        ks: Complex64,
        d: f64,
        uf: f64,
        ur: f64,
        m: i64,
        max_points: usize,
    ) -> (Complex64, bool, usize) {
        let i = Complex64::i();
        let e = [(-i * g.k[0] * d).exp(), (-i * g.k[1] * d).exp()];
        let offset = |u: f64| Offset {
            a: [(-i * g.k[0] * (d - u)).exp(), (-i * g.k[1] * (d - u)).exp()],
            b: [(-i * g.k[0] * u).exp(), (-i * g.k[1] * u).exp()],
        };
        let (of, or, o0) = (offset(uf), offset(ur), offset(0.0));
        let integrand = |theta: f64| -> Complex64 {
            let z = Complex64::cis(theta);
            let zc = z.conj();
            let mut gf = Complex64::new(0.0, 0.0);
            let mut gr = Complex64::new(0.0, 0.0);
            let mut g0 = Complex64::new(0.0, 0.0);
            for j in 0..2 {
                let dp = 1.0 - z * e[j];
                let dm = 1.0 - zc * e[j];
                gf += g.a[j] * (z * of.a[j] / dp + of.b[j] / dm);
                g0 += g.a[j] * (z * o0.a[j] / dp + o0.b[j] / dm);
                // Ĝ_R(−θ): θ → −θ swaps the two denominators
                gr += g.a[j] * (zc * or.a[j] / dm + or.b[j] / dp);
            }
            ks * gf * gr * Complex64::cis(-(m as f64) * theta) / (1.0 + ks * g0)
        };
        let direct = g.at(m as f64 * d + ur - uf);
        let mut n = MIN_POINTS.max(16 * (m.unsigned_abs() as usize + 1).next_power_of_two());
        // the sum and the sum of magnitudes (the rounding floor of a far transfer receptance)
        let add = |(s, a): (Complex64, f64), v: Complex64| (s + v, a + v.norm());
        let (mut sum, mut size) = (0..n)
            .map(|j| integrand(2.0 * PI * j as f64 / n as f64))
            .fold((Complex64::new(0.0, 0.0), 0.0), add);
        let mut estimate = direct - sum / n as f64;
        while n < max_points {
            let (mid, mid_size) = (0..n)
                .map(|j| integrand(2.0 * PI * (j as f64 + 0.5) / n as f64))
                .fold((Complex64::new(0.0, 0.0), 0.0), add);
            sum += mid;
            size += mid_size;
            n *= 2;
            let next = direct - sum / n as f64;
            let change = (next - estimate).norm();
            estimate = next;
            let floor = 1e-13 * (size / n as f64 + direct.norm());
            if !(next.re.is_finite() && next.im.is_finite()) {
                break;
            }
            if change <= TOLERANCE * next.norm() + floor {
                return (next, true, n);
            }
        }
        (estimate, false, n)
    }

    /// Point receptances at several offsets within a bay (m from a support) by the Floquet
    /// integral, with at most `budget` integrand evaluations for all of them together: an
    /// error naming `foundation` once the budget is spent or an integral does not converge.
    pub(crate) fn point_receptances_floquet(
        &self,
        omega_rad_per_s: f64,
        offsets_m: &[f64],
        budget: usize,
    ) -> Result<Vec<Complex64>> {
        let w = Self::working_omega(omega_rad_per_s);
        let g = self.free_rail(w);
        let ks = self.foundation.support_stiffness(w);
        let d = self.spacing_m();
        let mut left = budget;
        offsets_m
            .iter()
            .map(|&u| {
                let (_, u) = bay(u, d);
                let (a, converged, used) = self.floquet(&g, ks, d, u, u, 0, left.min(MAX_POINTS));
                left = left.saturating_sub(used);
                if converged && a.re.is_finite() && a.im.is_finite() {
                    Ok(a)
                } else {
                    Err(Error::input(
                        "foundation",
                        format!(
                            "the rail's static receptance over these supports does not converge within {budget} quadrature points (the waves hardly decay along the rail)"
                        ),
                    ))
                }
            })
            .collect()
    }

    /// The direct solution: the reactions of `±N` supports around the load solved as a dense
    /// system, `N` doubled until the response at `xr` (relative to the load's bay) settles.
    fn direct(&self, g: &FreeRail, ks: Complex64, uf: f64, xr: f64) -> Result<Complex64> {
        let d = self.spacing_m();
        // supports around the load (at bay 0) and the response alike
        let centre = (xr / (2.0 * d)).round() as i64;
        let mut last: Option<Complex64> = None;
        let mut half = 16usize.max(centre.unsigned_abs() as usize + 16);
        let floor = 1e-13 * g.at(0.0).norm();
        while half <= 256 {
            let a = reactions_response(g, ks, d, uf, xr, centre, half)?;
            if let Some(prev) = last {
                if (a - prev).norm() <= 10.0 * TOLERANCE * a.norm() + floor {
                    return Ok(a);
                }
            }
            last = Some(a);
            half *= 2;
        }
        Err(Error::input(
            "omega_rad_per_s",
            "the support reactions did not settle within ±256 supports",
        ))
    }

    /// The transfer receptance by the slow, obvious method (the oracle of the Floquet
    /// integral): the reactions of the `supports_each_side` supports on either side of the load
    /// (and as many around the response) solved as one dense system, the rail beyond them free,
    /// m/N. It tends to [`DiscreteTrack::transfer_receptance`] as the supports become many
    /// enough for the waves to decay before they reach the last.
    ///
    /// # Errors
    /// As [`DiscreteTrack::transfer_receptance`]; more than 512 supports each side of the load,
    /// counting those between the load and the response (the dense system of `2·512 + 1`
    /// reactions takes about a second).
    pub fn transfer_receptance_direct(
        &self,
        omega_rad_per_s: f64,
        load_m: f64,
        response_m: f64,
        supports_each_side: usize,
    ) -> Result<Complex64> {
        validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        validate::in_range("load_m", load_m, -1e6, 1e6)?;
        validate::in_range("response_m", response_m, -1e6, 1e6)?;
        // one dense complex LU of 2·half + 1 unknowns: 1025 take about a second
        crate::limits::check(
            "supports_each_side",
            supports_each_side,
            MAX_DIRECT_HALF,
            "supports each side",
        )?;
        let d = self.spacing_m();
        let (mf, uf) = bay(load_m, d);
        let xr = response_m - mf as f64 * d;
        let centre = (xr / (2.0 * d)).round() as i64;
        let half = supports_each_side + centre.unsigned_abs() as usize;
        crate::limits::check(
            "response_m",
            half,
            MAX_DIRECT_HALF,
            "supports each side of the load, those up to the response included",
        )?;
        let w = Self::working_omega(omega_rad_per_s);
        let g = self.free_rail(w);
        reactions_response(
            &g,
            self.foundation.support_stiffness(w),
            d,
            uf,
            xr,
            centre,
            half,
        )
    }

    /// Point receptances at several offsets within a bay (m from a support) by the direct
    /// solution, one factorisation for all of them, the supports doubled from ±16 to ±256
    /// until every value settles.
    pub(crate) fn point_receptances_direct(
        &self,
        omega_rad_per_s: f64,
        offsets_m: &[f64],
    ) -> Result<Vec<Complex64>> {
        self.direct_settled(omega_rad_per_s, offsets_m, false)
            .map_err(|_| {
                Error::input(
                    "omega_rad_per_s",
                    "the support reactions did not settle within ±256 supports",
                )
            })
    }

    /// As [`DiscreteTrack::point_receptances_direct`], each offset settling on its own with the
    /// rounding floor of [`DiscreteTrack::transfer_receptance`]'s direct solution (the value
    /// that solution gives at each offset, one factorisation per size for all of them).
    pub(crate) fn point_receptances_direct_each(
        &self,
        omega_rad_per_s: f64,
        offsets_m: &[f64],
    ) -> Result<Vec<Complex64>> {
        self.direct_settled(omega_rad_per_s, offsets_m, true)
    }

    /// The direct solution doubled from ±16 to ±256 supports until the values settle: all
    /// together without a floor, or (`each`) each on its own with the rounding floor.
    fn direct_settled(
        &self,
        omega_rad_per_s: f64,
        offsets_m: &[f64],
        each: bool,
    ) -> Result<Vec<Complex64>> {
        let w = Self::working_omega(omega_rad_per_s);
        let g = self.free_rail(w);
        let ks = self.foundation.support_stiffness(w);
        let floor = if each { 1e-13 * g.at(0.0).norm() } else { 0.0 };
        let mut settled: Vec<Option<Complex64>> = vec![None; offsets_m.len()];
        let mut last: Option<Vec<Complex64>> = None;
        let mut half = 16usize;
        while half <= 256 {
            let values = self.direct_values(&g, ks, half, offsets_m)?;
            if let Some(prev) = &last {
                let close = |a: &Complex64, b: &Complex64| {
                    (a - b).norm() <= 10.0 * TOLERANCE * a.norm() + floor
                };
                if each {
                    for ((s, a), b) in settled.iter_mut().zip(&values).zip(prev) {
                        if s.is_none() && close(a, b) {
                            *s = Some(*a);
                        }
                    }
                } else if values.iter().zip(prev).all(|(a, b)| close(a, b))
                    && values.iter().all(|v| v.re.is_finite() && v.im.is_finite())
                {
                    return Ok(values);
                }
            }
            if each && settled.iter().all(Option::is_some) {
                return Ok(settled.into_iter().flatten().collect());
            }
            last = Some(values);
            half *= 2;
        }
        Err(Error::input(
            "foundation",
            "the support reactions did not settle within ±256 supports",
        ))
    }

    /// The point receptances at `offsets_m` with the reactions of the supports `±half` around
    /// the load's bay, one factorisation for all of them.
    fn direct_values(
        &self,
        g: &FreeRail,
        ks: Complex64,
        half: usize,
        offsets_m: &[f64],
    ) -> Result<Vec<Complex64>> {
        let d = self.spacing_m();
        let n = 2 * half + 1;
        let x = |j: usize| (j as f64 - half as f64) * d;
        let gd: Vec<Complex64> = (0..n).map(|j| g.at(j as f64 * d)).collect();
        let mut a = DMatrix::<Complex64>::zeros(n, n);
        for r in 0..n {
            for c in 0..n {
                a[(r, c)] = ks * gd[r.abs_diff(c)];
            }
            a[(r, r)] += Complex64::new(1.0, 0.0);
        }
        let lu = a.lu();
        let mut values = Vec::with_capacity(offsets_m.len());
        for &u in offsets_m {
            let rhs = DVector::from_iterator(n, (0..n).map(|j| -ks * g.at(x(j) - u)));
            let r = lu
                .solve(&rhs)
                .ok_or_else(|| Error::input("foundation", "the support equations are singular"))?;
            let mut v = g.at(0.0);
            for (j, rj) in r.iter().enumerate() {
                v += rj * g.at(u - x(j));
            }
            values.push(v);
        }
        Ok(values)
    }

    /// The pinned–pinned frequency, Hz: the bending wave of wavelength `2d`, whose nodes sit on
    /// the supports (so that they do not move it, whatever their stiffness), from the free
    /// rail's dispersion relation without damping.
    pub fn pinned_pinned_frequency_hz(&self) -> f64 {
        let r = &self.rail;
        let k = PI / self.spacing_m();
        let (e, g, rho) = (
            r.youngs_modulus_pa(),
            r.shear_modulus_pa(),
            r.density_kg_per_m3(),
        );
        let (a, i, kap) = (r.area_m2(), r.second_moment_m4(), r.shear_coefficient());
        let w2 = match self.beam {
            BeamTheory::EulerBernoulli => e * i * k.powi(4) / (rho * a),
            BeamTheory::Timoshenko => {
                // k⁴ − B k² − C = 0 as a quadratic in ω²: p ω⁴ − q ω² + k⁴ = 0
                let p = rho * rho / (e * kap * g);
                let q = k * k * rho * (1.0 / e + 1.0 / (kap * g)) + rho * a / (e * i);
                // the smaller root, written without cancellation
                2.0 * k.powi(4) / (q + (q * q - 4.0 * p * k.powi(4)).max(0.0).sqrt())
            }
        };
        w2.sqrt() / (2.0 * PI)
    }

    /// The decay rate of waves along the rail at `omega_rad_per_s`, dB/m: the fall of the
    /// support reactions with distance from a load above a support, between the bays where the
    /// near field has died away (from a quarter to the whole of the distance at which the
    /// reactions have fallen by 160 dB, at most 64 bays), per metre. For supports close
    /// together compared with the wavelength this is the decay of the smeared track's
    /// propagating wave.
    ///
    /// # Errors
    /// As [`DiscreteTrack::receptance_at`].
    pub fn decay_rate_db_per_m(&self, omega_rad_per_s: f64) -> Result<f64> {
        validate::finite("omega_rad_per_s", omega_rad_per_s)?;
        let d = self.spacing_m();
        let w = Self::working_omega(omega_rad_per_s);
        let g = self.free_rail(w);
        let ks = self.foundation.support_stiffness(w);
        let r = reactions(&g, ks, d, 0.0, 0, 128)?;
        let level = |n: usize| 20.0 * r[128 + n].norm().log10();
        let top = level(0);
        let last = (1..=64)
            .take_while(|&n| level(n) > top - 160.0)
            .last()
            .unwrap_or(1);
        let first = (last / 4).max(1).min(last.saturating_sub(1));
        let rate = if last <= first {
            // everything gone within one bay
            (top - level(1)) / d
        } else {
            (level(first) - level(last)) / ((last - first) as f64 * d)
        };
        if rate.is_finite() {
            Ok(rate)
        } else {
            Err(Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                "the support reactions vanish within one bay (more than 300 dB): no decay rate can be measured",
            ))
        }
    }

    /// The point receptance at one position, as a [`Receptance`] (for the linear model, the
    /// rational fit and the equivalent roughness).
    ///
    /// # Errors
    /// A position that is not finite or beyond ±1e6 m.
    pub fn at(&self, position_m: f64) -> Result<DiscreteTrackPoint> {
        validate::in_range("position_m", position_m, -1e6, 1e6)?;
        Ok(DiscreteTrackPoint {
            track: *self,
            position_m,
        })
    }
}

/// The serialised form of a [`DiscreteTrack`] or a [`PinJointedTrack`](super::PinJointedTrack):
/// `{"rail": {…}, "foundation": {…}, "beam": "timoshenko"}`, deserialised through the type's
/// constructor (the same validation and error).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SupportedRailSpec {
    /// The rail (fields left out take the UIC60 values).
    #[cfg_attr(feature = "serde", serde(default = "Rail::uic60"))]
    pub rail: Rail,
    /// The supports and their spacing (left out: the standard ballasted track).
    #[cfg_attr(feature = "serde", serde(default = "Foundation::standard_ballasted"))]
    pub foundation: Foundation,
    /// The beam theory (left out: Timoshenko).
    #[cfg_attr(feature = "serde", serde(default = "timoshenko"))]
    pub beam: BeamTheory,
}

#[cfg(feature = "serde")]
fn timoshenko() -> BeamTheory {
    BeamTheory::Timoshenko
}

impl TryFrom<SupportedRailSpec> for DiscreteTrack {
    type Error = Error;
    fn try_from(s: SupportedRailSpec) -> Result<Self> {
        DiscreteTrack::new(s.rail, s.foundation, s.beam)
    }
}
impl From<DiscreteTrack> for SupportedRailSpec {
    fn from(t: DiscreteTrack) -> Self {
        SupportedRailSpec {
            rail: t.rail,
            foundation: t.foundation,
            beam: t.beam,
        }
    }
}
serde_via!(DiscreteTrack, SupportedRailSpec);

/// The reactions `R_n` (per unit force at offset `uf` of bay 0) of the supports
/// `centre − half ..= centre + half`, solved directly.
fn reactions(
    g: &FreeRail,
    ks: Complex64,
    d: f64,
    uf: f64,
    centre: i64,
    half: usize,
) -> Result<Vec<Complex64>> {
    let n = 2 * half + 1;
    let x = |j: usize| (centre - half as i64 + j as i64) as f64 * d;
    let gd: Vec<Complex64> = (0..n).map(|j| g.at(j as f64 * d)).collect();
    let mut a = DMatrix::<Complex64>::zeros(n, n);
    for r in 0..n {
        for c in 0..n {
            a[(r, c)] = ks * gd[r.abs_diff(c)];
        }
        a[(r, r)] += Complex64::new(1.0, 0.0);
    }
    let rhs = DVector::from_iterator(n, (0..n).map(|j| -ks * g.at(x(j) - uf)));
    let sol = a
        .lu()
        .solve(&rhs)
        .ok_or_else(|| Error::input("foundation", "the support equations are singular"))?;
    if !sol.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
        return Err(Error::input("foundation", "the support reactions overflow"));
    }
    Ok(sol.iter().copied().collect())
}

/// The rail displacement at `xr` per unit force at `uf` with the reactions of the supports
/// `centre ± half`.
fn reactions_response(
    g: &FreeRail,
    ks: Complex64,
    d: f64,
    uf: f64,
    xr: f64,
    centre: i64,
    half: usize,
) -> Result<Complex64> {
    let r = reactions(g, ks, d, uf, centre, half)?;
    let mut w = g.at(xr - uf);
    for (j, rj) in r.iter().enumerate() {
        let xj = (centre - half as i64 + j as i64) as f64 * d;
        w += rj * g.at(xr - xj);
    }
    Ok(w)
}

/// A [`DiscreteTrack`]'s point receptance at one position along the rail
/// ([`DiscreteTrack::at`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteTrackPoint {
    track: DiscreteTrack,
    position_m: f64,
}

impl DiscreteTrackPoint {
    /// The track.
    pub fn track(&self) -> &DiscreteTrack {
        &self.track
    }
    /// The position, m (a support at 0).
    pub fn position_m(&self) -> f64 {
        self.position_m
    }
}

impl Receptance for DiscreteTrackPoint {
    /// As [`DiscreteTrack::receptance_at`], except that where neither method converges the
    /// Floquet estimate with the most points is returned instead of an error (use
    /// `receptance_at` to know), if it is passive (`Im ≤ 0`, as every receptance of this
    /// passive track is); an estimate that is not, and a non-finite frequency, give NaN. (An
    /// active estimate was returned at 1.55 Hz on a track whose waves hardly decay: harness
    /// seed 302.)
    fn receptance(&self, w: f64) -> Complex64 {
        const NAN: Complex64 = Complex64::new(f64::NAN, f64::NAN);
        match self
            .track
            .transfer_best_effort(w, self.position_m, self.position_m)
        {
            Ok((a, true)) => a,
            Ok((a, false)) if a.im <= 1e-9 * a.norm() => a,
            _ => NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{FoundationSpec, SupportLayer, TimoshenkoTrack, WaveguideTrack};

    fn hz(f: f64) -> f64 {
        2.0 * PI * f
    }

    fn db(a: Complex64, b: Complex64) -> f64 {
        20.0 * (a.norm() / b.norm()).log10()
    }

    fn with_pad(kp: f64) -> Foundation {
        Foundation::new(FoundationSpec::TwoLayer {
            pad: SupportLayer::hysteretic(kp, 0.25).unwrap(),
            sleeper_mass_kg: 162.0,
            ballast: SupportLayer::hysteretic(5e7, 1.0).unwrap(),
            spacing_m: 0.6,
        })
        .unwrap()
    }

    /// The Floquet integral against the direct solution of ±200 supports (240 m of track:
    /// every wave has decayed by more than 100 dB before it meets the truncation), for both
    /// beam theories, at the support, mid-span and between bays.
    #[test]
    fn floquet_integral_equals_direct_solution_of_many_supports() {
        for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            let t = DiscreteTrack::standard().with_beam(beam);
            let d = t.spacing_m();
            for f in [60.0, 300.0, 1056.0, 2000.0, 4500.0] {
                let w = hz(f);
                let g = t.free_rail(w);
                let ks = t.foundation.support_stiffness(w);
                for (load, resp) in [(0.0, 0.0), (0.3, 0.3), (0.1, 2.5)] {
                    let (_, uf) = bay(load, d);
                    let (fl, converged, _) =
                        t.floquet(&g, ks, d, uf, bay(resp, d).1, bay(resp, d).0, MAX_POINTS);
                    assert!(converged);
                    let dir = reactions_response(&g, ks, d, uf, resp, 0, 200).unwrap();
                    let err = (fl - dir).norm() / dir.norm();
                    assert!(
                        err < 1e-7,
                        "{beam:?} {f} Hz {load}→{resp}: {fl} vs {dir} ({err:e})"
                    );
                }
            }
        }
    }

    /// The closed form of the Floquet integral against the trapezoid rule from 1 Hz to
    /// 100 kHz, both beam theories, three foundations, point and within-bay transfer
    /// receptances: where its error estimate accepts it, within 3e-10 (the trapezoid's own
    /// rounding error is up to 1.6e-11 at 2 Hz and 3e-10 at 0.5 Hz, measured against the same
    /// sum in extended precision by `tests/oracles/floquet_extended.py`; below 1 Hz it reaches
    /// 9e-9, so the comparison starts at 1 Hz); everywhere, the difference is within ten times
    /// the estimate and the trapezoid's error. Point receptances are always accepted.
    #[test]
    fn closed_form_is_the_floquet_integral() {
        let mut refused = 0;
        for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            for f0 in [
                Foundation::standard_ballasted(),
                with_pad(5e7),
                with_pad(1e9),
            ] {
                let t = DiscreteTrack::new(Rail::uic60(), f0, beam).unwrap();
                let d = t.spacing_m();
                for n in 0..=100 {
                    let w = hz(10f64.powf(n as f64 / 20.0));
                    let g = t.free_rail(w);
                    let ks = t.foundation.support_stiffness(w);
                    for (uf, ur) in [(0.0, 0.0), (0.3, 0.3), (0.1, 0.1), (0.1, 0.45), (0.5, 0.05)] {
                        let cf = t.floquet_closed_form(&g, ks, uf, ur).unwrap();
                        let (c, spread) = (cf.value, cf.spread);
                        let (fl, converged, _) = t.floquet(&g, ks, d, uf, ur, 0, MAX_POINTS);
                        assert!(converged);
                        let err = (c - fl).norm();
                        let what = format!("{beam:?} {} Hz {uf}→{ur}: {c} vs {fl}", w / (2.0 * PI));
                        assert!(
                            !cf.terms_within_limit()
                                || err <= CLOSED_FORM_SAFETY * spread + 3e-10 * fl.norm(),
                            "{what} ({err:e}, estimate {spread:e})"
                        );
                        if cf.accepted(&g) {
                            assert!(err < (CLOSED_FORM_TOLERANCE + 3e-10) * fl.norm(), "{what}");
                        } else {
                            assert!(uf != ur, "{what}: a point receptance refused");
                            refused += 1;
                        }
                    }
                }
            }
        }
        assert!(refused < 100, "{refused} refused");
    }

    /// Closely spaced supports (1 cm, Euler–Bernoulli, 100 Hz: `|k d|` ≈ 0.03): the two waves'
    /// terms cancel inside the closed form, which is then 9.5e-9 from the value (an outside
    /// review's finding: the receptance jumped at the bay's end, where the closed form gave
    /// way to the numerical integral); its error estimate sees it, and the receptance is the
    /// trapezoid's.
    #[test]
    fn the_closed_form_is_refused_where_it_loses_digits() {
        let f0 = Foundation::new(FoundationSpec::OneLayer {
            pad: SupportLayer::hysteretic(1e6, 0.1).unwrap(),
            spacing_m: 1e-2,
        })
        .unwrap();
        let t = DiscreteTrack::new(Rail::uic60(), f0, BeamTheory::EulerBernoulli).unwrap();
        let w = hz(100.0);
        let (g, ks) = (t.free_rail(w), t.foundation.support_stiffness(w));
        let cf = t.floquet_closed_form(&g, ks, 0.0, 0.0).unwrap();
        let (c, spread) = (cf.value, cf.spread);
        let (trapezoid, converged, _) = t.floquet(&g, ks, 1e-2, 0.0, 0.0, 0, MAX_POINTS);
        assert!(converged);
        let err = (c - trapezoid).norm() / trapezoid.norm();
        assert!(err > 1e-9 && !cf.accepted(&g), "{err:e} {spread:e}");
        assert!(
            err < CLOSED_FORM_SAFETY * spread / c.norm(),
            "{err:e} {spread:e}"
        );
        assert_eq!(t.receptance_at(w, 0.0).unwrap(), trapezoid);
        // the point receptance of the next support, by periodicity, and the transfer receptance
        // from one support to the next (the trapezoid both) are continuous at the bay's end
        let end = t.transfer_receptance(w, 0.0, 1e-2 * (1.0 - 1e-12)).unwrap();
        let next = t.transfer_receptance(w, 0.0, 1e-2).unwrap();
        assert!((end - next).norm() < 1e-10 * next.norm(), "{end} vs {next}");
    }

    /// The accuracy table of the type's documentation: `receptance_at` over a support against
    /// the trapezoid rule on `(1/2π) ∫ Ĝ₀/(1 + k_s Ĝ₀) dθ`, the same receptance in a form
    /// without the free rail's cancellation (points doubled until the sums agree to 1e-14),
    /// for the standard track, stiff one-layer supports 0.6 m and 5 cm apart, and soft ones
    /// 1 cm and 3 mm apart:
    /// `cargo test --release --lib accuracy_table -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn accuracy_table() {
        let pads = |k: f64, spacing_m: f64| {
            Foundation::new(FoundationSpec::OneLayer {
                pad: SupportLayer::hysteretic(k, 0.1).unwrap(),
                spacing_m,
            })
            .unwrap()
        };
        let i = Complex64::i();
        for beam in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            for (name, f0) in [
                ("standard", Foundation::standard_ballasted()),
                ("1e10 N/m", pads(1e10, 0.6)),
                ("1e12 N/m", pads(1e12, 0.6)),
                ("1e12 N/m, 5 cm", pads(1e12, 0.05)),
                ("1e6 N/m, 1 cm", pads(1e6, 0.01)),
                ("1e6 N/m, 3 mm", pads(1e6, 0.003)),
            ] {
                let t = DiscreteTrack::new(Rail::uic60(), f0, beam).unwrap();
                let d = t.spacing_m();
                let mut line = format!("{beam:?} {name}:");
                for f in [0.1, 0.2, 0.5, 1.0, 2.0, 10.0, 100.0, 1000.0] {
                    let w = hz(f);
                    let (g, ks) = (t.free_rail(w), t.foundation.support_stiffness(w));
                    let e = [(-i * g.k[0] * d).exp(), (-i * g.k[1] * d).exp()];
                    let h = |theta: f64| {
                        let (z, zc) = (Complex64::cis(theta), Complex64::cis(-theta));
                        let g0: Complex64 = (0..2)
                            .map(|j| {
                                g.a[j] * (z * e[j] / (1.0 - z * e[j]) + 1.0 / (1.0 - zc * e[j]))
                            })
                            .sum();
                        g0 / (1.0 + ks * g0)
                    };
                    let mut n = 1024usize;
                    let mut sum: Complex64 =
                        (0..n).map(|j| h(2.0 * PI * j as f64 / n as f64)).sum();
                    let mut last = sum / n as f64;
                    while n < 1 << 24 {
                        let mid: Complex64 = (0..n)
                            .map(|j| h(2.0 * PI * (j as f64 + 0.5) / n as f64))
                            .sum();
                        sum += mid;
                        n *= 2;
                        let next = sum / n as f64;
                        let done = (next - last).norm() <= 1e-14 * next.norm();
                        last = next;
                        if done {
                            break;
                        }
                    }
                    line += &match t.receptance_at(w, 0.0) {
                        Ok(a) => format!("  {f} Hz {:.0e}", (a - last).norm() / last.norm()),
                        Err(_) => format!("  {f} Hz error"),
                    };
                }
                println!("{line}");
            }
        }
    }

    /// The inputs and results of the closed form and of the trapezoid rule at a few
    /// frequencies, one line each, for `tests/oracles/floquet_extended.py` (which redoes the
    /// trapezoid sum in extended precision): `cargo test --release --lib oracle_cases --
    /// --ignored --nocapture | grep CASE > cases.txt`.
    #[test]
    #[ignore]
    fn oracle_cases() {
        for beam in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
            let t = DiscreteTrack::standard().with_beam(beam);
            for f in [0.1, 0.5, 2.0, 1000.0] {
                let w = hz(f);
                let g = t.free_rail(w);
                let ks = t.foundation.support_stiffness(w);
                for u in [0.0, 0.3] {
                    let c = t.floquet_closed_form(&g, ks, u, u).unwrap().value;
                    let (fl, _, _) = t.floquet(&g, ks, t.spacing_m(), u, u, 0, MAX_POINTS);
                    let v = [g.a[0], g.a[1], g.k[0], g.k[1], ks, c, fl];
                    let v: Vec<String> =
                        v.iter().map(|z| format!("{:e} {:e}", z.re, z.im)).collect();
                    println!("CASE {beam:?} {f} {u} {} {}", t.spacing_m(), v.join(" "));
                }
            }
        }
    }

    /// The free rail's Green's function is the continuous track's transfer receptance with a
    /// vanishing foundation (1e-3 N/m per 0.6 m, against a rail inertia ρAω² of 10⁵ N/m² and
    /// more): Timoshenko against `TimoshenkoTrack::transfer_receptance` (itself checked against
    /// the wavenumber integral), Euler–Bernoulli against the classic point receptance.
    #[test]
    fn free_rail_is_the_continuous_rail_without_support() {
        let bare = Foundation::new(FoundationSpec::OneLayer {
            pad: SupportLayer::hysteretic(1e-3, 0.0).unwrap(),
            spacing_m: 0.6,
        })
        .unwrap();
        let t = DiscreteTrack::standard();
        let ct = TimoshenkoTrack::new(Rail::uic60(), bare).unwrap();
        let ce = crate::track::EulerBernoulliTrack::new(Rail::uic60(), bare).unwrap();
        for f in [10.0, 300.0, 3000.0, 8000.0] {
            let w = hz(f);
            let g = t.free_rail(w);
            for x in [0.0, 0.25, 1.9, 7.0] {
                let (a, b) = (g.at(x), ct.transfer_receptance(w, x));
                assert!(
                    (a - b).norm() < 1e-7 * b.norm(),
                    "{f} Hz, {x} m: {a} vs {b}"
                );
            }
            let (a, b) = (
                t.with_beam(BeamTheory::EulerBernoulli).free_rail(w).at(0.0),
                ce.receptance(w),
            );
            assert!((a - b).norm() < 1e-7 * b.norm(), "EB {f} Hz: {a} vs {b}");
        }
    }

    #[test]
    fn reciprocal_and_periodic() {
        let t = DiscreteTrack::standard();
        let w = hz(800.0);
        let a = t.transfer_receptance(w, 0.13, 1.7).unwrap();
        let b = t.transfer_receptance(w, 1.7, 0.13).unwrap();
        assert!((a - b).norm() < 1e-9 * a.norm(), "{a} vs {b}");
        let p = t.receptance_at(w, 0.2).unwrap();
        let q = t.receptance_at(w, 0.2 + 5.0 * t.spacing_m()).unwrap();
        let r = t.receptance_at(w, 0.6 - 0.2).unwrap(); // mirror image in the bay
        assert!((p - q).norm() < 1e-9 * p.norm() && (p - r).norm() < 1e-9 * p.norm());
    }

    /// Where the bay is short compared with the wavelength, the discrete supports act like the
    /// smeared ones: below 100 Hz within 0.3 dB at any position (the static deflection over a
    /// sleeper is 0.14 dB below the smeared value, at mid-span 0.2 dB above), and the decay rate
    /// of the waves within 0.1 dB/m of the smeared track's `8.686 |Im k|`.
    #[test]
    fn agrees_with_the_continuous_track_at_low_frequency() {
        let t = DiscreteTrack::standard();
        let c = TimoshenkoTrack::standard();
        for f in [0.0, 10.0, 40.0, 100.0] {
            let w = hz(f);
            for x in [0.0, 0.15, 0.3] {
                let e = db(t.receptance_at(w, x).unwrap(), c.receptance(w));
                assert!(e.abs() < 0.3, "{f} Hz at {x} m: {e} dB");
            }
            let (dd, dc) = (t.decay_rate_db_per_m(w).unwrap(), c.decay_rate_db_per_m(w));
            assert!((dd - dc).abs() < 0.1, "{f} Hz: decay {dd} vs {dc}");
        }
    }

    /// Softer pads make the supports matter less: the largest difference from the smeared
    /// track over 20–800 Hz (over a sleeper or mid-span) falls as the pads soften, and is below
    /// 0.5 dB for 3e7 N/m pads.
    #[test]
    fn softer_pads_bring_it_closer_to_the_continuous_track() {
        let worst = |kp: f64| {
            let f = with_pad(kp);
            let t = DiscreteTrack::new(Rail::uic60(), f, BeamTheory::Timoshenko).unwrap();
            let c = TimoshenkoTrack::new(Rail::uic60(), f).unwrap();
            (0..=28)
                .map(|i| hz(20.0 * 10f64.powf(i as f64 / 17.5)))
                .flat_map(|w| {
                    let a = c.receptance(w);
                    [0.0, 0.3].map(|x| db(t.receptance_at(w, x).unwrap(), a).abs())
                })
                .fold(0.0, f64::max)
        };
        let (stiff, medium, soft) = (worst(3.5e8), worst(1.2e8), worst(3e7));
        assert!(
            stiff > medium && medium > soft && soft < 0.5,
            "{stiff} {medium} {soft}"
        );
    }

    /// The pinned–pinned resonance: the bending mode `w = W sin(πx/d)`, `ψ = Ψ cos(πx/d)` of a
    /// span pinned at both ends, found here from its 2 × 2 determinant (independently of the
    /// dispersion relation the crate solves); the mid-span receptance peaks within 0.5 % of it
    /// (damping moves the peak a little), where the rail over a sleeper is more than 10 dB
    /// stiffer.
    #[test]
    fn pinned_pinned_resonance() {
        let r = Rail::uic60();
        let k = PI / 0.6;
        let (ei, kga) = (
            r.youngs_modulus_pa() * r.second_moment_m4(),
            r.shear_coefficient() * r.shear_modulus_pa() * r.area_m2(),
        );
        let (ra, ri) = (r.mass_per_m(), r.density_kg_per_m3() * r.second_moment_m4());
        // det [[κGA k² − ρAω², −κGA k], [−κGA k, EI k² + κGA − ρIω²]] = 0, smallest root by
        // bisection
        let det =
            |w2: f64| (kga * k * k - ra * w2) * (ei * k * k + kga - ri * w2) - kga * kga * k * k;
        let (mut lo, mut hi) = (0.0, ei * k.powi(4) / ra);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if det(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let timoshenko = lo.sqrt() / (2.0 * PI);
        let euler_bernoulli = k * k * (ei / ra).sqrt() / (2.0 * PI);
        for (beam, expect) in [
            (BeamTheory::Timoshenko, timoshenko),
            (BeamTheory::EulerBernoulli, euler_bernoulli),
        ] {
            let t = DiscreteTrack::standard().with_beam(beam);
            let fpp = t.pinned_pinned_frequency_hz();
            assert!(
                (fpp / expect - 1.0).abs() < 1e-9,
                "{beam:?}: {fpp} vs {expect}"
            );
            let (mut best, mut peak) = (0.0, 0.0);
            for i in 0..=400 {
                let f = fpp * (0.96 + 0.0002 * i as f64);
                let a = t.receptance_at(hz(f), 0.3).unwrap().norm();
                if a > peak {
                    (best, peak) = (f, a);
                }
            }
            assert!(
                (best / fpp - 1.0).abs() < 0.005,
                "{beam:?}: peak {best} vs {fpp}"
            );
            let w = hz(fpp);
            let e = db(
                t.receptance_at(w, 0.0).unwrap(),
                t.receptance_at(w, 0.3).unwrap(),
            );
            assert!(e < -10.0, "{beam:?}: {e} dB");
        }
    }

    #[test]
    fn bad_input_is_refused() {
        let t = DiscreteTrack::standard();
        assert!(t.receptance_at(f64::NAN, 0.0).is_err());
        assert!(t.receptance_at(1.0, f64::INFINITY).is_err());
        assert!(t.transfer_receptance(1.0, 0.0, 1e5).is_err()); // 10⁴ bays
        let undamped = Rail::builder().loss_factor(0.0).build().unwrap();
        let e = DiscreteTrack::new(
            undamped,
            Foundation::standard_ballasted(),
            BeamTheory::Timoshenko,
        )
        .unwrap_err();
        assert!(e.to_string().contains("rail.loss_factor"), "{e}");
        // waves gone within a bay: an error, not an infinite decay rate
        assert!(t.decay_rate_db_per_m(1e10).is_err());
        // beyond 1 GHz the value at 1 GHz; a far transfer beyond 1000 bays is refused
        let p = t.at(0.3).unwrap();
        assert_eq!(p.receptance(1e300), p.receptance(2.0 * PI * 1e9));
        assert!(p.receptance(1e300).re.is_finite());
        assert!(t.transfer_receptance(1.0, 0.0, 700.0).is_err());
        // the receptance is finite and passive (Im α ≤ 0) wherever it is asked for
        for i in 0..=30 {
            let w = hz(10f64.powf(-2.0 + i as f64 / 5.0));
            let a = t.receptance_at(w, 0.21).unwrap();
            assert!(a.re.is_finite() && a.im <= 0.0, "{a} at {w} rad/s");
        }
    }

    /// The batched point receptances (the moving-load rail's static residual) are the ones
    /// `receptance_at` gives (its closed form): by the trapezoid rule within that rule's
    /// rounding, by the direct solution with its rounding floor; a budget too small for one integral is refused naming the
    /// foundation.
    #[test]
    fn batched_point_receptances_are_the_single_ones() {
        let t = DiscreteTrack::standard();
        let offsets = [0.0, 0.1, 0.3, 0.45];
        for f in [0.1, 300.0, 2000.0] {
            let w = hz(f);
            let single: Vec<Complex64> = offsets
                .iter()
                .map(|u| t.receptance_at(w, *u).unwrap())
                .collect();
            // the trapezoid rule against the closed form: within the trapezoid's rounding
            // (9e-9 at 0.1 Hz against an extended-precision sum, see
            // `closed_form_is_the_floquet_integral`)
            let floquet = t.point_receptances_floquet(w, &offsets, 1 << 24).unwrap();
            let tolerance = if f < 1.0 { 2e-8 } else { 3e-10 };
            for (a, b) in floquet.iter().zip(&single) {
                assert!((a - b).norm() < tolerance * b.norm(), "{f} Hz: {a} vs {b}");
            }
            // the direct solution settles where the waves decay within ±256 supports
            let Ok(direct) = t.point_receptances_direct_each(w, &offsets) else {
                assert!(f > 1000.0, "{f} Hz");
                continue;
            };
            for (a, b) in direct.iter().zip(&single) {
                assert!((a - b).norm() < 1e-8 * b.norm(), "{f} Hz: {a} vs {b}");
            }
        }
        let e = t
            .point_receptances_floquet(hz(0.1), &offsets, 16)
            .unwrap_err();
        assert_eq!(e.parameter(), Some("foundation"));
    }
}
