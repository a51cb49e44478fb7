// Index loops over the stage vectors read like the method's formulas.
#![allow(clippy::needless_range_loop)]

use super::{Integrator, OdeSystem, StepStats};
use crate::error::{validate, Error, Result};
use crate::limits::MAX_SUBSTEPS;

/// How [`Rk4`] chooses its internal step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Substeps {
    /// The fewest substeps per output step such that `ω_max h ≤ max_rate_step`.
    Auto,
    /// Exactly this many substeps per output step; refused if too coarse.
    Fixed(usize),
}

/// The classical fourth-order Runge–Kutta method with a fixed step.
///
/// The internal step `h` is the output step divided by a number of substeps, either chosen
/// automatically so that `ω_max h ≤ max_rate_step` (default 0.5, well inside RK4's stability
/// limit of 2.83 on the imaginary axis and accurate to ~(ωh)⁴/120 per unit phase), where `ω_max`
/// is the coupled system's fastest eigenvalue, or fixed by the user — in which case a step that
/// violates the bound is an error naming the largest admissible step, never silent garbage.
/// Either way at most [`MAX_SUBSTEPS`] substeps per output sample.
///
/// The excitation also has to be resolved: `h` should stay below about a tenth of the shortest
/// excitation period of interest (choose the sample rate accordingly).
///
/// Configuration form: `{"substeps": null}` (automatic) or `{"substeps": 2}`, with an optional
/// `"max_rate_step"`.
///
/// ```
/// use wheelrail::integrate::{Rk4, Substeps};
/// assert_eq!(Rk4::default().substeps(), Substeps::Auto);
/// assert!(Rk4::with_substeps(0).is_err());
/// assert!(Rk4::with_substeps(1 << 40).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    substeps: Substeps,
    max_rate_step: f64,
}

impl Default for Rk4 {
    fn default() -> Self {
        Self {
            substeps: Substeps::Auto,
            max_rate_step: 0.5,
        }
    }
}

impl Rk4 {
    /// Automatic substeps with the bound `ω_max h ≤ max_rate_step` (0.5 by default).
    ///
    /// # Errors
    /// A bound outside `(0, 2.8]` (RK4's stability limit on the imaginary axis is 2.83).
    pub fn auto(max_rate_step: f64) -> Result<Self> {
        Ok(Self {
            substeps: Substeps::Auto,
            max_rate_step: validate::in_range("max_rate_step", max_rate_step, 1e-6, 2.8)?,
        })
    }

    /// One internal step per output sample (refused at run time if too coarse).
    pub fn one_step_per_sample() -> Self {
        Self {
            substeps: Substeps::Fixed(1),
            ..Self::default()
        }
    }

    /// A fixed number of internal steps per output sample.
    ///
    /// # Errors
    /// `n = 0` or `n >` [`MAX_SUBSTEPS`].
    pub fn with_substeps(n: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::param("substeps", 0.0, "must be at least 1"));
        }
        crate::limits::check("substeps", n, MAX_SUBSTEPS, "substeps per sample")?;
        Ok(Self {
            substeps: Substeps::Fixed(n),
            ..Self::default()
        })
    }

    /// How the internal step is chosen.
    pub fn substeps(&self) -> Substeps {
        self.substeps
    }

    /// The largest admissible `ω_max h`.
    pub fn max_rate_step(&self) -> f64 {
        self.max_rate_step
    }
}

/// The serialised form of an [`Rk4`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Rk4Spec {
    /// Substeps per output sample, `None` for automatic.
    #[cfg_attr(feature = "serde", serde(default))]
    pub substeps: Option<usize>,
    /// The bound `ω_max h` (default 0.5).
    #[cfg_attr(feature = "serde", serde(default = "half"))]
    pub max_rate_step: f64,
}

#[cfg(feature = "serde")]
fn half() -> f64 {
    0.5
}

impl TryFrom<Rk4Spec> for Rk4 {
    type Error = Error;
    fn try_from(s: Rk4Spec) -> Result<Self> {
        let auto = Rk4::auto(s.max_rate_step)?;
        match s.substeps {
            None => Ok(auto),
            Some(n) => Ok(Rk4 {
                max_rate_step: auto.max_rate_step,
                ..Rk4::with_substeps(n)?
            }),
        }
    }
}
impl From<Rk4> for Rk4Spec {
    fn from(r: Rk4) -> Self {
        Rk4Spec {
            substeps: match r.substeps {
                Substeps::Auto => None,
                Substeps::Fixed(n) => Some(n),
            },
            max_rate_step: r.max_rate_step,
        }
    }
}
serde_via!(Rk4, Rk4Spec);

/// Stage vectors of [`Rk4`].
#[derive(Debug, Clone)]
pub struct Rk4Workspace {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    stats: StepStats,
}

/// The number of RK4 substeps per output step, fixed by [`Integrator::plan`] (and only by it, so
/// that it respects [`MAX_SUBSTEPS`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Plan(usize, f64);

impl Rk4Plan {
    /// Substeps per output step.
    pub fn substeps(&self) -> usize {
        self.0
    }
    /// The output step the plan was made for, s.
    pub fn output_step_s(&self) -> f64 {
        self.1
    }

    /// Refuses a step from `t0` to `t1` longer than the plan was made for.
    #[inline]
    pub(crate) fn check_step(&self, t0: f64, t1: f64) -> Result<()> {
        // times are i·dt: their difference carries the rounding of t1
        if t1 - t0 > self.1 * (1.0 + 1e-9) + 4.0 * f64::EPSILON * t1.abs() {
            return Err(Error::param(
                "t1",
                t1,
                format!(
                    "makes a step of {:e} s; the plan was made for steps of at most {:e} s",
                    t1 - t0,
                    self.1
                ),
            ));
        }
        Ok(())
    }
}

impl Integrator for Rk4 {
    type Workspace = Rk4Workspace;
    type Plan = Rk4Plan;

    /// Stage vectors for `dim` states, at most [`MAX_STATES`](crate::limits::MAX_STATES).
    fn workspace(&self, dim: usize) -> Rk4Workspace {
        let dim = dim.min(crate::limits::MAX_STATES);
        Rk4Workspace {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
            stats: StepStats::default(),
        }
    }

    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<Rk4Plan> {
        validate::positive("output_step_s", output_step_s)?;
        let rate = system.max_rate_rad_per_s();
        if !rate.is_finite() || rate < 0.0 {
            return Err(Error::input(
                "system",
                "its fastest time scale could not be determined",
            ));
        }
        let h_max = if rate > 0.0 {
            self.max_rate_step / rate
        } else {
            f64::INFINITY
        };
        let max_frequency_hz = rate / (2.0 * std::f64::consts::PI);
        match self.substeps {
            Substeps::Auto => {
                let n = (output_step_s / h_max).ceil().max(1.0);
                if n > MAX_SUBSTEPS as f64 {
                    return Err(Error::TooLarge {
                        name: "output_step_s".into(),
                        value: output_step_s,
                        what: "RK4 substeps per sample",
                        requested: n,
                        limit: MAX_SUBSTEPS as f64,
                    });
                }
                Ok(Rk4Plan(n as usize, output_step_s))
            }
            Substeps::Fixed(n) => {
                let h = output_step_s / n as f64;
                if h > h_max {
                    Err(Error::StepTooCoarse {
                        step_s: h,
                        max_frequency_hz,
                        max_step_s: h_max,
                    })
                } else {
                    Ok(Rk4Plan(n, output_step_s))
                }
            }
        }
    }

    fn steps_per_output(&self, plan: &Rk4Plan) -> Option<u64> {
        Some(plan.0 as u64)
    }

    fn classical_rk4(&self, plan: &Rk4Plan) -> Option<Rk4Plan> {
        Some(*plan)
    }

    #[inline(always)]
    fn advance<S: OdeSystem>(
        &self,
        sys: &S,
        plan: &Rk4Plan,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut Rk4Workspace,
    ) -> Result<()> {
        let substeps = &plan.0;
        let n = y.len();
        super::check_advance(sys, t0, t1, n, ws.k1.len())?;
        plan.check_step(t0, t1)?;
        let h = (t1 - t0) / *substeps as f64;
        let ws_ = &mut *ws;
        let (k1, k2, k3, k4, tmp) = (
            &mut ws_.k1[..n],
            &mut ws_.k2[..n],
            &mut ws_.k3[..n],
            &mut ws_.k4[..n],
            &mut ws_.tmp[..n],
        );
        for i in 0..*substeps {
            // the end of one substep is bit-for-bit the start of the next (and the last ends
            // exactly on t1), so that a system caching its excitation by time hits the cache
            let t = t0 + i as f64 * h;
            let t_end = if i + 1 == *substeps {
                t1
            } else {
                t0 + (i + 1) as f64 * h
            };
            sys.rhs(t, y, k1);
            for ((x, y), k) in tmp.iter_mut().zip(y.iter()).zip(k1.iter()) {
                *x = y + 0.5 * h * k;
            }
            sys.rhs(t + 0.5 * h, tmp, k2);
            for ((x, y), k) in tmp.iter_mut().zip(y.iter()).zip(k2.iter()) {
                *x = y + 0.5 * h * k;
            }
            sys.rhs(t + 0.5 * h, tmp, k3);
            for ((x, y), k) in tmp.iter_mut().zip(y.iter()).zip(k3.iter()) {
                *x = y + h * k;
            }
            sys.rhs(t_end, tmp, k4);
            for j in 0..n {
                y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
            }
        }
        // a NaN or infinity propagates through every later step, so one check per output
        // interval catches it
        if !y.iter().all(|v| v.is_finite()) {
            return Err(Error::Diverged {
                time_s: t1,
                reason: "non-finite state",
            });
        }
        ws.stats.accepted_steps += *substeps as u64;
        ws.stats.rhs_evaluations += 4 * *substeps as u64;
        Ok(())
    }

    fn stats(&self, ws: &Rk4Workspace) -> StepStats {
        ws.stats
    }

    fn reset(&self, ws: &mut Rk4Workspace) {
        ws.stats = StepStats::default();
    }
}
