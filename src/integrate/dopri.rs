// Index loops over the stage vectors read like the method's formulas.
#![allow(clippy::needless_range_loop)]

use super::{Integrator, OdeSystem, StepStats};
use crate::error::{validate, Error, Result};

/// The Dormand–Prince 5(4) embedded Runge–Kutta method with adaptive step-size control.
///
/// # Method
/// Each step computes a fifth-order solution and a fourth-order embedded estimate; the
/// difference `e` is measured per state against `atol + rtol · s_i`, where `s_i` is the largest
/// `|y_i|` seen so far in the run (states of a wheel/rail model differ by many orders of
/// magnitude, so a common absolute tolerance would not do), plus `h` times the rounding noise of
/// the state's derivative at the run's start when the system exposes its
/// [linear structure](OdeSystem::linear_structure) (an error below rounding noise cannot be
/// reduced by shorter steps; at rest it would otherwise set the step). A step is accepted when the RMS of
/// these ratios is ≤ 1, and the next step is `h · clamp(0.9 err^{-1/5}, 0.2, 5)`.
///
/// Steps never cross an output sample: results are delivered exactly on the user's grid.
/// Where the system's switching function (the contact compression) changes sign within a step,
/// the step is shortened to end just past the estimated crossing, so that the kink of the contact
/// force at loss and regain of contact lies at a step boundary rather than inside a step.
/// An output interval that needs more than 10⁵ trial steps is refused
/// ([`Error::TooManySteps`]), a step below the minimum too ([`Error::StepSizeTooSmall`]).
///
/// Configuration form: `{"rtol": 1e-8, "atol": 1e-16}` (every field optional, also
/// `"min_step_s"` and `"event_resolution"`).
///
/// ```
/// use wheelrail::integrate::{DormandPrince, Integrator, OdeSystem};
/// struct Oscillator; // ÿ = −y
/// impl OdeSystem for Oscillator {
///     fn dim(&self) -> usize { 2 }
///     fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = y[1]; dy[1] = -y[0]; }
///     fn max_rate_rad_per_s(&self) -> f64 { 1.0 }
/// }
/// let dp = DormandPrince::builder().rtol(1e-10).atol(1e-14).build()?;
/// let mut ws = dp.workspace(2);
/// let plan = dp.plan(&Oscillator, 0.1)?;
/// let mut y = [1.0, 0.0];
/// for i in 0..63 {
///     dp.advance(&Oscillator, &plan, i as f64 * 0.1, (i + 1) as f64 * 0.1, &mut y, &mut ws)?;
/// }
/// assert!((y[0] - 6.3f64.cos()).abs() < 1e-8);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DormandPrince {
    p: DormandPrinceBuilder,
}

/// Builder of a [`DormandPrince`] (defaults: rtol 1e-8, atol 1e-16, minimum step 1e-13 s, event
/// resolution 1e-4 of the output step); also its configuration form.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct DormandPrinceBuilder {
    rtol: f64,
    atol: f64,
    min_step_s: f64,
    event_resolution: f64,
}

impl Default for DormandPrinceBuilder {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-16,
            min_step_s: 1e-13,
            event_resolution: 1e-4,
        }
    }
}

impl DormandPrinceBuilder {
    setters! {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance, in the units of each state (SI).
        atol: f64,
        /// Smallest step before the run is declared failed, s.
        min_step_s: f64,
        /// Shortest step used to land on a contact event, as a fraction of the output step.
        event_resolution: f64,
    }

    /// Validates the settings.
    ///
    /// # Errors
    /// Tolerances outside `(0, 1]` (rtol ≥ 1e-14), a non-positive minimum step, an event
    /// resolution outside `[1e-12, 1]`.
    pub fn build(self) -> Result<DormandPrince> {
        validate::in_range("rtol", self.rtol, 1e-14, 1.0)?;
        validate::in_range("atol", self.atol, f64::MIN_POSITIVE, 1.0)?;
        validate::in_range("min_step_s", self.min_step_s, f64::MIN_POSITIVE, 1.0)?;
        validate::in_range("event_resolution", self.event_resolution, 1e-12, 1.0)?;
        Ok(DormandPrince { p: self })
    }
}

impl DormandPrince {
    /// A builder with the defaults.
    pub fn builder() -> DormandPrinceBuilder {
        DormandPrinceBuilder::default()
    }
    /// Relative tolerance.
    pub fn rtol(&self) -> f64 {
        self.p.rtol
    }
    /// Absolute tolerance.
    pub fn atol(&self) -> f64 {
        self.p.atol
    }
}

impl TryFrom<DormandPrinceBuilder> for DormandPrince {
    type Error = Error;
    fn try_from(b: DormandPrinceBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<DormandPrince> for DormandPrinceBuilder {
    fn from(d: DormandPrince) -> Self {
        d.p
    }
}
serde_via!(DormandPrince, DormandPrinceBuilder);

/// Trial steps allowed in one output interval.
const MAX_TRIALS_PER_OUTPUT: u64 = 100_000;

/// Stage vectors and step-size memory of [`DormandPrince`].
#[derive(Debug, Clone)]
pub struct DopriWorkspace {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    y_new: Vec<f64>,
    scale: Vec<f64>,
    /// The rounding noise of each state's derivative at the run's start, per second.
    noise: Vec<f64>,
    h: f64,
    stats: StepStats,
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights minus fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

impl DormandPrince {
    /// Stages 2–7 of a step of length `h` from `(t, y)` (stage 1 is in `ws.k[0]`); the fifth-order
    /// solution goes to `ws.y_new`. Returns the RMS of the per-state error ratios.
    fn trial_step<S: OdeSystem>(
        &self,
        sys: &S,
        t: f64,
        h: f64,
        y: &[f64],
        ws: &mut DopriWorkspace,
    ) -> f64 {
        let n = y.len();
        for s in 1..7 {
            for j in 0..n {
                let mut acc = y[j];
                for (r, a) in A[s].iter().enumerate().take(s) {
                    acc += h * a * ws.k[r][j];
                }
                ws.tmp[j] = acc;
            }
            if s == 6 {
                ws.y_new.copy_from_slice(&ws.tmp);
            }
            let (_, rest) = ws.k.split_at_mut(s);
            sys.rhs(t + C[s] * h, &ws.tmp, &mut rest[0]);
        }
        ws.stats.rhs_evaluations += 6;
        let mut err = 0.0;
        for j in 0..n {
            let e: f64 = (0..7).map(|s| E[s] * ws.k[s][j]).sum::<f64>() * h;
            let sc = self.p.atol
                + self.p.rtol * ws.scale[j].max(y[j].abs()).max(ws.y_new[j].abs())
                + h * ws.noise[j];
            err += (e / sc).powi(2);
        }
        (err / n as f64).sqrt()
    }
}

/// The rounding noise of each state's derivative at `(t, y)`, per second: `ε` times the sum of
/// the magnitudes of the terms of `A y + b_F F + e`, the force's own rounding through the
/// contact's tangent stiffness included (`|F| + k₀ (Σ |c_k y_k| + |r|)`). An error below it
/// cannot be reduced by shorter steps, so it floors each state's tolerance: at rest, where the
/// velocities are zero and only `atol` would remain, the step controller would otherwise chase
/// the noise. Zero for a system without a linear structure.
fn rounding_noise<S: OdeSystem>(sys: &S, t: f64, y: &[f64], noise: &mut [f64]) {
    noise.fill(0.0);
    let Some(ls) = sys.linear_structure() else {
        return;
    };
    let n = y.len();
    let a = ls.a();
    if a.nrows() != n || a.ncols() != n || noise.len() != n {
        return;
    }
    let (k0, _, f0) = ls.operating_point();
    let r = sys.excitation_m(t);
    let d = ls
        .compression_output()
        .iter()
        .zip(y)
        .map(|(c, y)| (c * y).abs())
        .sum::<f64>()
        + r.abs();
    let f = f0.abs() + k0.abs() * d;
    for (i, v) in noise.iter_mut().enumerate() {
        let terms = (0..n).map(|k| (a[(i, k)] * y[k]).abs()).sum::<f64>()
            + ls.constant_input()[i].abs()
            + ls.force_input()[i].abs() * f;
        *v = f64::EPSILON * terms;
    }
    if !noise.iter().all(|v| v.is_finite()) {
        noise.fill(0.0);
    }
}

/// The initial step of [`DormandPrince`], fixed by [`Integrator::plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriPlan(f64);

impl DopriPlan {
    /// The first trial step, s.
    pub fn initial_step_s(&self) -> f64 {
        self.0
    }
}

/// The first step's proposal (the plan's), the error scale (the state's magnitudes) and the
/// rounding noise of the system at `t0`.
fn start<S: OdeSystem>(sys: &S, plan: &DopriPlan, t0: f64, y: &[f64], ws: &mut DopriWorkspace) {
    ws.h = plan.0;
    for (s, v) in ws.scale.iter_mut().zip(y.iter()) {
        *s = v.abs();
    }
    rounding_noise(sys, t0, y, &mut ws.noise);
}

/// The shortened step that lands just past a sign change of the switching function between
/// `g_old` and `g_new` within the step `h` (linear interpolation), if there is one and it is
/// worth taking (longer than `h_event`, clearly shorter than `h`).
fn event_step(g_old: Option<f64>, g_new: Option<f64>, h: f64, h_event: f64) -> Option<f64> {
    let (a, b) = (g_old?, g_new?);
    let crosses = (a > 0.0) != (b > 0.0);
    if !(crosses && h > h_event) {
        return None;
    }
    let theta = (a / (a - b)).clamp(0.0, 1.0);
    let target = (theta * h * (1.0 + 1e-6)).max(h_event);
    (target < 0.999 * h).then_some(target)
}

/// Accepts the trial step `h` of error `err`: the state, the error scale, the first stage of
/// the next step (FSAL), the next step's proposal (grown by the error, at least the previous
/// proposal when `keep_proposal`).
fn accept(y: &mut [f64], h: f64, err: f64, keep_proposal: bool, ws: &mut DopriWorkspace) {
    y.copy_from_slice(&ws.y_new);
    for (s, v) in ws.scale.iter_mut().zip(y.iter()) {
        *s = s.max(v.abs());
    }
    let (first, last) = ws.k.split_at_mut(6);
    first[0].copy_from_slice(&last[0]); // FSAL
    ws.stats.accepted_steps += 1;
    let grow = if err > 0.0 {
        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
    } else {
        5.0
    };
    ws.h = if keep_proposal {
        ws.h.max(h * grow)
    } else {
        h * grow
    };
}

impl Integrator for DormandPrince {
    type Workspace = DopriWorkspace;
    type Plan = DopriPlan;

    /// Stage vectors for `dim` states, at most [`MAX_STATES`](crate::limits::MAX_STATES).
    fn workspace(&self, dim: usize) -> DopriWorkspace {
        let dim = dim.min(crate::limits::MAX_STATES);
        DopriWorkspace {
            k: std::array::from_fn(|_| vec![0.0; dim]),
            tmp: vec![0.0; dim],
            y_new: vec![0.0; dim],
            scale: vec![0.0; dim],
            noise: vec![0.0; dim],
            h: 0.0,
            stats: StepStats::default(),
        }
    }

    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<DopriPlan> {
        validate::positive("output_step_s", output_step_s)?;
        let rate = system.max_rate_rad_per_s();
        Ok(DopriPlan(if rate > 0.0 && rate.is_finite() {
            output_step_s.min(0.1 / rate)
        } else {
            output_step_s
        }))
    }

    fn advance<S: OdeSystem>(
        &self,
        sys: &S,
        plan: &DopriPlan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut DopriWorkspace,
    ) -> Result<()> {
        super::check_advance(sys, t0, t1, y.len(), ws.tmp.len())?;
        if !(ws.h > 0.0) {
            start(sys, plan, t0, y, ws);
        }
        let h_event = self.p.event_resolution * (t1 - t0);
        let mut t = t0;
        sys.rhs(t, y, &mut ws.k[0]);
        ws.stats.rhs_evaluations += 1;
        let mut g_old = sys.switching(t, y);
        let mut trials = 0u64;
        while t1 - t > 1e-12 * (t1 - t0) {
            let clipped = ws.h >= t1 - t;
            let mut h = ws.h.min(t1 - t);
            let mut tries_at_event = 0;
            let mut shortened = false;
            loop {
                trials += 1;
                // a tolerance the model cannot meet in a reasonable number of steps
                if trials > MAX_TRIALS_PER_OUTPUT {
                    return Err(Error::TooManySteps {
                        time_s: t,
                        limit: MAX_TRIALS_PER_OUTPUT,
                    });
                }
                if h < self.p.min_step_s {
                    return Err(Error::StepSizeTooSmall {
                        time_s: t,
                        step_s: h,
                    });
                }
                let err = self.trial_step(sys, t, h, y, ws);
                if !err.is_finite() {
                    return Err(Error::Diverged {
                        time_s: t,
                        reason: "non-finite state or error estimate",
                    });
                }
                if err > 1.0 {
                    ws.stats.rejected_steps += 1;
                    h *= (0.9 * err.powf(-0.2)).clamp(0.2, 1.0);
                    shortened = true;
                    continue;
                }
                // locate a sign change of the switching function inside the step
                let g_new = sys.switching(t + h, &ws.y_new);
                if tries_at_event < 8 {
                    if let Some(target) = event_step(g_old, g_new, h, h_event) {
                        tries_at_event += 1;
                        ws.stats.events_located += 1;
                        h = target;
                        continue;
                    }
                }
                t += h;
                g_old = g_new;
                // a step clipped to land on an output sample (and not shortened otherwise) says
                // nothing about the step the error allows: keep the previous proposal then
                accept(y, h, err, clipped && !shortened && tries_at_event == 0, ws);
                break;
            }
        }
        Ok(())
    }

    fn stats(&self, ws: &DopriWorkspace) -> StepStats {
        ws.stats
    }

    fn reset(&self, ws: &mut DopriWorkspace) {
        ws.h = 0.0;
        ws.stats = StepStats::default();
    }
}
