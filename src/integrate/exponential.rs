//! An exponential (exact-discretisation) integrator for systems whose only non-linearity is a
//! scalar contact force.

use super::{Integrator, LinearStructure, OdeSystem, StepStats};
use crate::error::{validate, Error, Result};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// Largest `|κ| k₀` (coupling of the implicit scalar equation) a plan admits per substep: with
/// `κ ≤ 0` and `|κ| k₀ < 1` the equation `G(d) = d − d_p − κ N(d)` has `G' ≥ 1 − |κ| k₀ > 0`
/// for every law with `F' ≥ 0`, so its root is unique. (The compression's response to the
/// held force through a passive structure, a driving-point ramp response, makes `κ ≤ 0`; over
/// long steps `|κ| k₀` tends to `k₀α/(1 + k₀α) < 1`, `α` the static compliance.)
const MAX_COUPLING: f64 = 0.9;
/// Substeps per output step at most (the plan halves the step until the coupling bound holds).
const MAX_EXP_SUBSTEPS: usize = 1 << 10;
/// Largest `ω_max h` of one substep: beyond it the exponential of a stiff, lightly damped mode
/// loses accuracy to round-off in the squarings (a 10¹⁶ N/m wheel spring gave 10⁴⁴ N).
const MAX_RATE_STEP: f64 = 10.0;
/// Largest discrepancy of `Φ(h)` against `Φ(h/2)²`, relative to `max(1, ‖Φ‖)`, that a plan
/// accepts.
const MAX_SELF_CHECK: f64 = 1e-9;

/// The exponential integrator: the linear part of the system — wheel and track, coupled through
/// the contact's tangent stiffness `k₀` at the preload — is advanced *exactly* by its matrix
/// exponential and its integrals (computed once per run); only the non-linear remainder of the
/// contact force, `N(d) = F(d) − W − k₀ (d − d₀)`, is approximated, by a first-order hold over
/// the step whose end value is found by a scalar Newton solve on the compression. The excitation
/// enters through a quadratic hold (its values at the start, middle and end of the step).
///
/// * **Exact for a linear contact** (`N ≡ 0`) and an excitation that is linear between the
///   points it is held at: e.g. a synthesised roughness history sampled at the output rate;
///   otherwise the excitation's hold errs by `O(h³)` per step.
/// * **Stable at any sample rate** for a stable linear part (a passive wheel and track): the
///   propagator is `e^{A h}`, not a polynomial in `A h`. The plan subdivides the output step
///   only as far as accuracy needs: a unique root of the scalar equation (`κ ≤ 0` and
///   `|κ| k₀ ≤ 0.9`, where `κ` is the compression's response to the held force over one step),
///   and `ω_max h ≤ 10` for the fastest mode; for the preset mass–spring wheel that is one
///   substep down to 6.4 kHz. More than 1024 substeps per sample is refused.
/// * **Second order** in the step for a non-linear law (the hold of `N`).
/// * **Loss and regain of contact** are located inside the step: a step over which the force
///   switches on or off is redone as `event_substeps` equal substeps (default 16), so the kink
///   of `F` at `d = 0` is resolved to a sixteenth of a step.
///
/// * **The excitation is read at the start, middle and end of each substep** (like any
///   integrator, it sees nothing between the points it evaluates): roughness above about a
///   quarter of the sample rate is not resolved; choose the sample rate for the excitation, not
///   only for the structure.
/// * **Substeps**: besides the contact equation, the plan keeps `ω_max h ≤ 10` for the fastest
///   mode and checks `Φ(h) = Φ(h/2)²` to 10⁻⁹, refining the step (at most 1024 substeps) or
///   refusing a structure it cannot discretise accurately (a very stiff, lightly damped mode).
///
/// Systems must expose [`OdeSystem::linear_structure`] (the crate's
/// [`InteractionSolver`](crate::solver::InteractionSolver) does); `plan` refuses others. A
/// contact law whose [`linearised`](crate::contact::ContactLaw::linearised) fails leaves `k₀ = 0`:
/// the whole force is then held over the step, which is stable but less accurate.
///
/// Configuration form: `{"event_substeps": 16}` (optional).
///
/// ```
/// use wheelrail::integrate::Exponential;
/// assert_eq!(Exponential::default().event_substeps(), 16);
/// assert!(Exponential::with_event_substeps(0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Exponential {
    event_substeps: usize,
}

impl Default for Exponential {
    fn default() -> Self {
        Self { event_substeps: 16 }
    }
}

impl Exponential {
    /// With `n` substeps for a step in which contact is lost or regained.
    ///
    /// # Errors
    /// `n` outside `1 ..= 1024`.
    pub fn with_event_substeps(n: usize) -> Result<Self> {
        if !(1..=1024).contains(&n) {
            return Err(Error::param(
                "event_substeps",
                n as f64,
                "must lie in 1 ..= 1024",
            ));
        }
        Ok(Self { event_substeps: n })
    }

    /// Substeps for a step in which contact is lost or regained.
    pub fn event_substeps(&self) -> usize {
        self.event_substeps
    }
}

/// The serialised form of an [`Exponential`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ExponentialSpec {
    /// Substeps for a step with a contact event (default 16).
    #[cfg_attr(feature = "serde", serde(default = "sixteen"))]
    pub event_substeps: usize,
}

#[cfg(feature = "serde")]
fn sixteen() -> usize {
    16
}

impl TryFrom<ExponentialSpec> for Exponential {
    type Error = Error;
    fn try_from(s: ExponentialSpec) -> Result<Self> {
        Exponential::with_event_substeps(s.event_substeps)
    }
}
impl From<Exponential> for ExponentialSpec {
    fn from(e: Exponential) -> Self {
        ExponentialSpec {
            event_substeps: e.event_substeps,
        }
    }
}
serde_via!(Exponential, ExponentialSpec);

/// The discretisation of the linear part over one step `h`: `y⁺ = Φ y + Σ` of the held inputs.
#[derive(Debug, Clone, PartialEq)]
struct Step {
    h: f64,
    /// `e^{A h}`.
    phi: DMatrix<f64>,
    /// Response to the force input held constant, first-order and quadratic over the step
    /// (`∫ e^{A(h−s)} b (s/h)^j ds`, j = 0, 1, 2).
    g: [DVector<f64>; 3],
    /// Response to the constant input.
    ge: DVector<f64>,
    /// `c · g[1]`: the compression's response to a unit force ramp over the step, m/N.
    kappa: f64,
}

/// What [`Exponential`] decided before the run: the step's matrices (shared, read-only).
#[derive(Debug, Clone, PartialEq)]
pub struct ExponentialPlan {
    inner: Arc<PlanInner>,
}

#[derive(Debug, PartialEq)]
struct PlanInner {
    output_step_s: f64,
    substeps: usize,
    /// The regular substep and the event substep.
    regular: Step,
    event: Step,
    event_substeps: usize,
    c: DVector<f64>,
    k0: f64,
    d0: f64,
    f0: f64,
    /// The static state of the coupled linear part, `A_c y* + b (F₀ − k₀ d₀) + e = 0`, if it
    /// has one: the steps are taken in the deviation `y − y*`, so that a state at rest stays
    /// at rest to round-off of the deviation, not of the state.
    rest: Option<DVector<f64>>,
}

impl ExponentialPlan {
    /// Substeps per output step.
    pub fn substeps(&self) -> usize {
        self.inner.substeps
    }
    /// The output step the plan was made for, s.
    pub fn output_step_s(&self) -> f64 {
        self.inner.output_step_s
    }
}

/// Scratch vectors of [`Exponential`].
#[derive(Debug, Clone)]
pub struct ExponentialWorkspace {
    p: Vec<f64>,
    y0: Vec<f64>,
    stats: StepStats,
}

/// The substeps per output step (`output_step_s`) and their discretisation: from the
/// fastest rate's `by_rate`, doubled (or raised at once by the coupling's guess) until the step's
/// coupling `κ k₀` stays within `MAX_COUPLING` and the step passes its self-check
/// `Φ(h) = Φ(h/2)²`; beyond `MAX_EXP_SUBSTEPS` the error of `too_many`.
fn substeps_and_step(
    ls: &LinearStructure,
    a: &DMatrix<f64>,
    k0: f64,
    output_step_s: f64,
    by_rate: f64,
    too_many: impl Fn(f64) -> Error,
) -> Result<(usize, Step)> {
    let mut substeps = (by_rate as usize).next_power_of_two();
    // κ grows like h² for short steps: guess the substeps from the step's coupling, then
    // double only if the guess falls short (each try is one exponential); the step must
    // also pass the self-check Φ(h) = Φ(h/2)²
    let mut tries = 0;
    let regular = loop {
        let h = output_step_s / substeps as f64;
        let step = discretise(ls, a, h)?;
        let coupling = step.kappa.abs() * k0;
        let coupled_ok = step.kappa <= 0.0 && coupling <= MAX_COUPLING;
        let accurate = coupled_ok && {
            let half = discretise(ls, a, 0.5 * h)?;
            let twice = &half.phi * &half.phi;
            let scale = step.phi.amax().max(1.0);
            (&twice - &step.phi).amax() <= MAX_SELF_CHECK * scale
        };
        if accurate {
            break step;
        }
        tries += 1;
        let factor = if tries == 1 && !coupled_ok {
            ((coupling / MAX_COUPLING).sqrt().ceil() as usize).next_power_of_two()
        } else {
            2
        };
        substeps = substeps.saturating_mul(factor.max(2));
        if substeps > MAX_EXP_SUBSTEPS {
            return Err(too_many(substeps as f64));
        }
        if tries > 10 {
            return Err(Error::input(
                "system",
                "the exponential integrator cannot discretise it accurately at any substep tried (a non-passive or ill-conditioned structure?)",
            ));
        }
    };
    Ok((substeps, regular))
}

/// `Φ`, the held-input responses and `κ` for step `h` by one matrix exponential of an augmented
/// matrix (Van Loan): in the time `τ = s/h`, `x' = hA x + h b q + h e q_e` with the chain
/// `q' = p₁, p₁' = p₂`; starting from `q = 1`, `p₁ = 1` or `p₂ = 1` the input is `1`, `τ` or
/// `τ²/2`, and `q_e = 1` holds the constant input.
fn discretise(ls: &LinearStructure, a: &DMatrix<f64>, h: f64) -> Result<Step> {
    let n = a.nrows();
    let m = n + 4;
    let mut big = DMatrix::<f64>::zeros(m, m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    big.view_mut((0, n), (n, 1))
        .copy_from(&(ls.force_input() * h));
    big.view_mut((0, n + 3), (n, 1))
        .copy_from(&(ls.constant_input() * h));
    big[(n, n + 1)] = 1.0;
    big[(n + 1, n + 2)] = 1.0;
    let e = expm(&big)?;
    let phi = e.view((0, 0), (n, n)).into_owned();
    let g = [
        e.view((0, n), (n, 1)).column(0).into_owned(),
        e.view((0, n + 1), (n, 1)).column(0).into_owned(),
        e.view((0, n + 2), (n, 1)).column(0) * 2.0,
    ];
    let ge = e.view((0, n + 3), (n, 1)).column(0).into_owned();
    let kappa = ls.compression_output().dot(&g[1]);
    if !(phi.iter().all(|v| v.is_finite())
        && g.iter().all(|v| v.iter().all(|x| x.is_finite()))
        && ge.iter().all(|v| v.is_finite())
        && kappa.is_finite())
    {
        return Err(Error::input(
            "system",
            "its matrix exponential over one step overflows (an unstable linear part?)",
        ));
    }
    Ok(Step {
        h,
        phi,
        g,
        ge,
        kappa,
    })
}

/// The matrix exponential by scaling and squaring with a degree-13 Padé approximant
/// (Higham 2005), in the norm-bounded form: `‖M‖₁` is brought below 5.37 by halvings.
fn expm(m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    let norm = m
        .column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    if !norm.is_finite() {
        return Err(Error::input("system", "its state matrix is not finite"));
    }
    let theta13 = 5.371_920_351_148_152;
    let s = if norm > theta13 {
        (norm / theta13).log2().ceil() as i32
    } else {
        0
    };
    if s > 1000 {
        return Err(Error::input(
            "system",
            "its state matrix is too large for the exponential",
        ));
    }
    let a = m * 2f64.powi(-s);
    let n = a.nrows();
    let b = [
        64_764_752_532_480_000.0,
        32_382_376_266_240_000.0,
        7_771_770_303_897_600.0,
        1_187_353_796_428_800.0,
        129_060_195_264_000.0,
        10_559_470_521_600.0,
        670_442_572_800.0,
        33_522_128_640.0,
        1_323_241_920.0,
        40_840_800.0,
        960_960.0,
        16_380.0,
        182.0,
        1.0,
    ];
    let id = DMatrix::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * b[13] + &a4 * b[11] + &a2 * b[9]);
    let u = &a * (u_inner + &a6 * b[7] + &a4 * b[5] + &a2 * b[3] + &id * b[1]);
    let v_inner = &a6 * (&a6 * b[12] + &a4 * b[10] + &a2 * b[8]);
    let v = v_inner + &a6 * b[6] + &a4 * b[4] + &a2 * b[2] + &id * b[0];
    let p = &v + &u;
    let q = &v - &u;
    let mut r = q.lu().solve(&p).ok_or_else(|| {
        Error::input(
            "system",
            "the Padé approximant of its exponential is singular",
        )
    })?;
    for _ in 0..s {
        r = &r * &r;
    }
    Ok(r)
}

impl Integrator for Exponential {
    type Workspace = ExponentialWorkspace;
    type Plan = ExponentialPlan;

    fn workspace(&self, dim: usize) -> ExponentialWorkspace {
        let dim = dim.min(crate::limits::MAX_STATES);
        ExponentialWorkspace {
            p: vec![0.0; dim],
            y0: vec![0.0; dim],
            stats: StepStats::default(),
        }
    }

    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<ExponentialPlan> {
        validate::positive("output_step_s", output_step_s)?;
        let ls = system.linear_structure().ok_or_else(|| {
            Error::input(
                "system",
                "the exponential integrator needs the system's linear structure (a time-varying track such as a MovingLoadRail has none)",
            )
        })?;
        let n = system.dim();
        crate::limits::check("states", n, crate::limits::MAX_STATES, "states")?;
        if ls.a().nrows() != n || ls.a().ncols() != n {
            return Err(Error::input(
                "system",
                "its linear structure does not match its state count",
            ));
        }
        let (k0, d0, f0) = ls.operating_point();
        // the linear part coupled through the tangent stiffness: A + k₀ b cᵀ
        let a = ls.a() + ls.force_input() * ls.compression_output().transpose() * k0;
        // the step must not span more than MAX_RATE_STEP radians of the fastest mode
        let rate = system.max_rate_rad_per_s();
        if !(rate.is_finite() && rate >= 0.0) {
            return Err(Error::input(
                "system",
                "its fastest time scale could not be determined",
            ));
        }
        let too_many = |substeps: f64| Error::TooLarge {
            name: "output_step_s".into(),
            value: output_step_s,
            what: "exponential substeps per sample",
            requested: substeps,
            limit: MAX_EXP_SUBSTEPS as f64,
        };
        let by_rate = (rate * output_step_s / MAX_RATE_STEP).ceil().max(1.0);
        if by_rate > MAX_EXP_SUBSTEPS as f64 {
            return Err(too_many(by_rate));
        }
        let (substeps, regular) = substeps_and_step(&ls, &a, k0, output_step_s, by_rate, too_many)?;
        let event = discretise(&ls, &a, regular.h / self.event_substeps as f64)?;
        let rhs = -(ls.force_input() * (f0 - k0 * d0) + ls.constant_input());
        let rest = a
            .clone()
            .lu()
            .solve(&rhs)
            .filter(|y| y.iter().all(|v| v.is_finite()));
        Ok(ExponentialPlan {
            inner: Arc::new(PlanInner {
                output_step_s,
                substeps,
                regular,
                event,
                event_substeps: self.event_substeps,
                c: ls.compression_output().clone(),
                k0,
                d0,
                f0,
                rest,
            }),
        })
    }

    fn steps_per_output(&self, plan: &ExponentialPlan) -> Option<u64> {
        Some(plan.inner.substeps as u64)
    }

    fn advance<S: OdeSystem>(
        &self,
        sys: &S,
        plan: &ExponentialPlan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut ExponentialWorkspace,
    ) -> Result<()> {
        let n = y.len();
        super::check_advance(sys, t0, t1, n, ws.p.len())?;
        let pi = &*plan.inner;
        let h_out = t1 - t0;
        // times are i·dt: their difference carries the rounding of t1 (a run of 10⁷ samples
        // loses ~1e-9 of a step)
        let slack = 1e-9 * pi.output_step_s + 4.0 * f64::EPSILON * t1.abs();
        if (h_out - pi.output_step_s).abs() > slack {
            return Err(Error::param(
                "t1",
                t1,
                format!(
                    "makes a step of {:e} s; the plan was made for steps of {:e} s",
                    h_out, pi.output_step_s
                ),
            ));
        }
        let h = h_out / pi.substeps as f64;
        for i in 0..pi.substeps {
            let t = t0 + i as f64 * h;
            let t_end = if i + 1 == pi.substeps {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            ws.y0[..n].copy_from_slice(y);
            let touching = step(
                sys,
                pi,
                &pi.regular,
                t,
                t_end,
                y,
                &mut ws.p[..n],
                &mut ws.stats,
            );
            // a step over which the force switches on or off is redone in finer substeps
            if touching.0 != touching.1 && pi.event_substeps > 1 {
                y.copy_from_slice(&ws.y0[..n]);
                let he = (t_end - t) / pi.event_substeps as f64;
                for j in 0..pi.event_substeps {
                    let ta = t + j as f64 * he;
                    let tb = if j + 1 == pi.event_substeps {
                        t_end
                    } else {
                        t + (j + 1) as f64 * he
                    };
                    step(sys, pi, &pi.event, ta, tb, y, &mut ws.p[..n], &mut ws.stats);
                }
                ws.stats.events_located += 1;
            }
        }
        if !y.iter().all(|v| v.is_finite()) {
            return Err(Error::Diverged {
                time_s: t1,
                reason: "non-finite state",
            });
        }
        Ok(())
    }

    fn stats(&self, ws: &ExponentialWorkspace) -> StepStats {
        ws.stats
    }

    fn reset(&self, ws: &mut ExponentialWorkspace) {
        ws.stats = StepStats::default();
    }
}

/// The root of `g` (returning the value and the derivative; `g` increases through its root,
/// towards −∞ below and +∞ above for a contact law that stiffens) from `d`, by Newton's method
/// kept inside the bracket it builds, bisecting when it leaves it, to 4 ε of `scale`; with the
/// evaluations of `g` made.
fn safeguarded_newton(g: impl Fn(f64) -> (f64, f64), mut d: f64, scale: f64) -> (f64, u64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut evals = 0u64;
    for _ in 0..100 {
        let (gv, dg) = g(d);
        evals += 1;
        if gv.abs() <= 4.0 * f64::EPSILON * scale || !gv.is_finite() {
            break;
        }
        if gv < 0.0 {
            lo = lo.max(d);
        } else {
            hi = hi.min(d);
        }
        let newton = if dg > 0.0 && dg.is_finite() {
            d - gv / dg
        } else {
            f64::NAN
        };
        let next = if newton > lo && newton < hi {
            newton
        } else if lo.is_finite() && hi.is_finite() {
            0.5 * (lo + hi)
        } else if lo.is_finite() {
            lo + 2.0 * (lo - d).abs().max(scale)
        } else {
            hi - 2.0 * (hi - d).abs().max(scale)
        };
        let done = (next - d).abs() <= 4.0 * f64::EPSILON * scale;
        d = next;
        if done {
            break;
        }
    }
    (d, evals)
}

/// The inputs of one exponential step held over it: `N` at the start, `k₀`, and the quadratic
/// hold of the excitation (`r0`, its linear and quadratic terms), with `u0`, the held force
/// input at the start.
#[derive(Clone, Copy)]
struct Held {
    n_start: f64,
    k0: f64,
    r0: f64,
    r_lin: f64,
    r_quad: f64,
    u0: f64,
}

/// The known part of the state after the step into `p`: `Φ y` (or `Φ δ`, the deviation from
/// `rest`) plus the held inputs' responses, everything but the end value of `N`'s hold.
#[inline(always)]
fn known_part(st: &Step, rest: Option<&[f64]>, y: &[f64], p: &mut [f64], held: &Held) {
    let (g0, g1, g2) = (st.g[0].as_slice(), st.g[1].as_slice(), st.g[2].as_slice());
    let ge = st.ge.as_slice();
    let n = y.len();
    let Held {
        n_start,
        k0,
        r0,
        r_lin,
        r_quad,
        u0,
    } = *held;
    // Φ y (or Φ δ) column by column, each row summed in the order of the columns: contiguous,
    // and the same sums as row by row
    p.fill(0.0);
    for (j, column) in st.phi.as_slice().chunks_exact(n).enumerate() {
        let yj = match rest {
            Some(rest) => y[j] - rest[j],
            None => y[j],
        };
        for (pv, a) in p.iter_mut().zip(column) {
            *pv += a * yj;
        }
    }
    match rest {
        // in the deviation from rest: δ⁺ = Φ δ + the held inputs less their resting value
        Some(rest) => {
            for (i, pv) in p.iter_mut().enumerate() {
                *pv = rest[i] + *pv + g0[i] * (n_start - k0 * r0)
                    - g1[i] * (n_start + k0 * r_lin)
                    - g2[i] * k0 * r_quad;
            }
        }
        None => {
            for (i, pv) in p.iter_mut().enumerate() {
                // N held linearly from n_start to the unknown n_end: g1 carries n_end − n_start
                *pv =
                    *pv + g0[i] * u0 + ge[i] - g1[i] * (n_start + k0 * r_lin) - g2[i] * k0 * r_quad;
            }
        }
    }
}

/// One step of the discretisation `st` from `t` to `t_end`; returns whether the force was
/// positive at the start and at the end.
#[allow(clippy::too_many_arguments)]
fn step<S: OdeSystem>(
    sys: &S,
    pi: &PlanInner,
    st: &Step,
    t: f64,
    t_end: f64,
    y: &mut [f64],
    p: &mut [f64],
    stats: &mut StepStats,
) -> (bool, bool) {
    let (k0, d0, f0) = (pi.k0, pi.d0, pi.f0);
    let c = pi.c.as_slice();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    // the excitation at the start, middle and end, held quadratically
    let (r0, rm, r1) = (
        sys.excitation_m(t),
        sys.excitation_m(0.5 * (t + t_end)),
        sys.excitation_m(t_end),
    );
    let d_start = dot(c, y) - r0;
    let f_start = sys.contact_force(t, d_start).0;
    // the held force input: u(s) = N(s) − k₀ r(s) + (W − k₀ d₀)... with N = F − W − k₀(d − d₀)
    // and d = c·y − r, the part of F not in A is F − k₀ c·y = N + W − k₀ d₀ − k₀ r
    let n_start = f_start - f0 - k0 * (d_start - d0);
    // quadratic hold of −k₀ r through r0, rm, r1: r(τ) = r0 + (4rm − 3r0 − r1) τ + (2r0 − 4rm + 2r1) τ²
    let r_lin = 4.0 * rm - 3.0 * r0 - r1;
    let r_quad = 2.0 * r0 - 4.0 * rm + 2.0 * r1;
    let u0 = n_start + f0 - k0 * d0 - k0 * r0;
    // the known part of y⁺ (everything but the end value of N's hold)
    let n = y.len();
    let p = &mut p[..n];
    let held = Held {
        n_start,
        k0,
        r0,
        r_lin,
        r_quad,
        u0,
    };
    known_part(st, pi.rest.as_ref().map(|r| r.as_slice()), y, p, &held);
    let g1 = st.g[1].as_slice();
    // d⁺ = c·p − r₁ + κ n_end; solve d = d_p + κ N(d) with N(d) = F(d) − W − k₀(d − d₀)
    let d_p = dot(c, p) - r1;
    let kappa = st.kappa;
    let big_n = |d: f64| {
        let (f, k) = sys.contact_force(t_end, d);
        (f - f0 - k0 * (d - d0), k - k0)
    };
    let g_of = |d: f64| {
        let (nv, dn) = big_n(d);
        (d - d_p - kappa * nv, 1.0 - kappa * dn)
    };
    // Newton from the predictor
    let start = d_p + kappa * n_start;
    let (d, mut evals) = safeguarded_newton(g_of, start, d_p.abs().max(start.abs()).max(1e-12));
    let n_end = big_n(d).0;
    evals += 1;
    for (i, yi) in y.iter_mut().enumerate() {
        *yi = p[i] + g1[i] * n_end;
    }
    stats.accepted_steps += 1;
    stats.rhs_evaluations += evals;
    let f_end = n_end + f0 + k0 * (d - d0);
    (f_start > 0.0, f_end > 0.0)
}
