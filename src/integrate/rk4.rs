// Index loops over the stage vectors read like the method's formulas.
#![allow(clippy::needless_range_loop)]

use super::{Integrator, OdeSystem, StepStats};
use crate::error::{validate, Error, Result};

/// How [`Rk4`] chooses its internal step.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
///
/// The excitation also has to be resolved: `h` should stay below about a tenth of the shortest
/// excitation period of interest (choose the sample rate accordingly).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Rk4 {
    /// How the internal step is chosen.
    pub substeps: Substeps,
    /// Largest admissible `ω_max h`.
    pub max_rate_step: f64,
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
    /// One internal step per output sample (refused if too coarse).
    pub fn one_step_per_sample() -> Self {
        Self {
            substeps: Substeps::Fixed(1),
            ..Self::default()
        }
    }

    /// A fixed number of internal steps per output sample.
    pub fn with_substeps(n: usize) -> Self {
        Self {
            substeps: Substeps::Fixed(n),
            ..Self::default()
        }
    }
}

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

impl Integrator for Rk4 {
    type Workspace = Rk4Workspace;
    /// Number of substeps per output step.
    type Plan = usize;

    fn workspace(&self, dim: usize) -> Rk4Workspace {
        Rk4Workspace {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
            stats: StepStats::default(),
        }
    }

    fn plan<S: OdeSystem>(&self, system: &S, output_step_s: f64) -> Result<usize> {
        validate::positive("output_step_s", output_step_s)?;
        validate::positive("max_rate_step", self.max_rate_step)?;
        let rate = system.max_rate_rad_per_s();
        if !rate.is_finite() {
            return Err(Error::InvalidInput {
                name: "system",
                reason: "its fastest time scale could not be determined".into(),
            });
        }
        let h_max = if rate > 0.0 {
            self.max_rate_step / rate
        } else {
            f64::INFINITY
        };
        match self.substeps {
            Substeps::Auto => {
                let n = (output_step_s / h_max).ceil();
                if n > 1e6 {
                    return Err(Error::InvalidInput {
                        name: "integrator",
                        reason: format!(
                            "the coupled model's fastest time scale ({:.3e} Hz) would need {n:.3e} RK4 \
                             substeps per output sample; check the model parameters",
                            rate / (2.0 * std::f64::consts::PI)
                        ),
                    });
                }
                Ok((n as usize).max(1))
            }
            Substeps::Fixed(0) => Err(Error::InvalidInput {
                name: "substeps",
                reason: "must be at least 1".into(),
            }),
            Substeps::Fixed(n) => {
                let h = output_step_s / n as f64;
                if h > h_max {
                    Err(Error::StepTooCoarse {
                        step_s: h,
                        max_frequency_hz: rate / (2.0 * std::f64::consts::PI),
                        max_step_s: h_max,
                    })
                } else {
                    Ok(n)
                }
            }
        }
    }

    fn advance<S: OdeSystem>(
        &self,
        sys: &S,
        substeps: &usize,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        ws: &mut Rk4Workspace,
    ) -> Result<()> {
        let h = (t1 - t0) / *substeps as f64;
        let n = y.len();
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
}
