//! Excitations: the relative displacement input `r(t)` between wheel and rail (m, positive for
//! an indentation), as a function of time.

use crate::error::{validate, Error, Result};
use crate::roughness::RoughnessHistory;

/// A relative displacement input `r(t)`, m (positive for an indentation).
///
/// Evaluated on the integrator's hot path (at intermediate stage times too): cheap, no
/// allocation.
pub trait Excitation: Send + Sync {
    /// `r(t)` at time `t_s`, m.
    fn displacement_m(&self, t_s: f64) -> f64;
}

impl<E: Excitation + ?Sized> Excitation for &E {
    fn displacement_m(&self, t_s: f64) -> f64 {
        (**self).displacement_m(t_s)
    }
}

/// No excitation: perfectly smooth surfaces.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Smooth;

impl Excitation for Smooth {
    fn displacement_m(&self, _t_s: f64) -> f64 {
        0.0
    }
}

/// A sinusoidal roughness `r(t) = A sin(2π f t + φ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Sinusoid {
    /// Amplitude `A`, m.
    pub amplitude_m: f64,
    /// Frequency `f`, Hz.
    pub frequency_hz: f64,
    /// Phase `φ`, rad.
    pub phase_rad: f64,
}

impl Sinusoid {
    /// A sine of amplitude `amplitude_m` (m) at `frequency_hz` (Hz), zero phase.
    ///
    /// # Errors
    /// Non-finite amplitude, non-positive frequency.
    pub fn new(amplitude_m: f64, frequency_hz: f64) -> Result<Self> {
        Ok(Self {
            amplitude_m: validate::finite("amplitude_m", amplitude_m)?,
            frequency_hz: validate::positive("frequency_hz", frequency_hz)?,
            phase_rad: 0.0,
        })
    }
}

impl Excitation for Sinusoid {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.amplitude_m
            * (2.0 * std::f64::consts::PI * self.frequency_hz * t_s + self.phase_rad).sin()
    }
}

impl Excitation for RoughnessHistory {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.value_at(t_s)
    }
}

/// A sampled profile `r(x)` along the running surface (m, positive for an indentation) at a
/// uniform spacing, e.g. a measured rail roughness or a defect seen through the wheel's
/// geometric filter. Outside the sampled range the profile keeps its end values.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SampledProfile {
    /// Position of the first sample, m.
    pub start_m: f64,
    /// Sample spacing, m.
    pub spacing_m: f64,
    /// Samples, m.
    pub samples: Vec<f64>,
}

impl SampledProfile {
    /// From a start position, a spacing and samples.
    ///
    /// # Errors
    /// Non-finite start, non-positive spacing, empty or non-finite samples.
    pub fn new(start_m: f64, spacing_m: f64, samples: Vec<f64>) -> Result<Self> {
        validate::finite("start_m", start_m)?;
        validate::positive("spacing_m", spacing_m)?;
        validate::finite_slice("samples", &samples)?;
        Ok(Self {
            start_m,
            spacing_m,
            samples,
        })
    }

    /// The profile's value at position `x_m`, linearly interpolated.
    #[inline]
    pub fn value_at(&self, x_m: f64) -> f64 {
        let pos = (x_m - self.start_m) / self.spacing_m;
        let last = self.samples.len() - 1;
        if pos <= 0.0 {
            return self.samples[0];
        }
        if pos >= last as f64 {
            return self.samples[last];
        }
        let i = pos.floor() as usize;
        let f = pos - i as f64;
        self.samples[i] + f * (self.samples[i + 1] - self.samples[i])
    }

    /// Position of the last sample, m.
    pub fn end_m(&self) -> f64 {
        self.start_m + self.spacing_m * (self.samples.len() - 1) as f64
    }
}

/// A profile traversed at constant speed: `r(t) = profile(x₀ + v t)`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ProfileAtSpeed {
    /// The profile.
    pub profile: SampledProfile,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Position of the contact at `t = 0`, m.
    pub position_at_zero_m: f64,
}

impl ProfileAtSpeed {
    /// A profile at a speed, starting at `position_at_zero_m`.
    ///
    /// # Errors
    /// Non-positive speed, non-finite start.
    pub fn new(
        profile: SampledProfile,
        speed_m_per_s: f64,
        position_at_zero_m: f64,
    ) -> Result<Self> {
        validate::positive("speed_m_per_s", speed_m_per_s)?;
        validate::finite("position_at_zero_m", position_at_zero_m)?;
        Ok(Self {
            profile,
            speed_m_per_s,
            position_at_zero_m,
        })
    }
}

impl Excitation for ProfileAtSpeed {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.profile
            .value_at(self.position_at_zero_m + self.speed_m_per_s * t_s)
    }
}

/// An excitation given by a closure.
pub struct FnExcitation<F>(pub F);

impl<F: Fn(f64) -> f64 + Send + Sync> Excitation for FnExcitation<F> {
    fn displacement_m(&self, t_s: f64) -> f64 {
        (self.0)(t_s)
    }
}

/// Checks an excitation for finite values on a grid (used by the solver before a run).
pub(crate) fn check_finite<E: Excitation + ?Sized>(
    e: &E,
    t0: f64,
    t1: f64,
    n: usize,
) -> Result<()> {
    for i in 0..=n {
        let t = t0 + (t1 - t0) * i as f64 / n.max(1) as f64;
        let r = e.displacement_m(t);
        if !r.is_finite() {
            return Err(Error::InvalidInput {
                name: "excitation",
                reason: format!("r({t} s) = {r}, must be finite"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_interpolates_and_holds_ends() {
        let p = SampledProfile::new(1.0, 0.5, vec![0.0, 1.0, 3.0]).unwrap();
        assert_eq!(p.value_at(0.0), 0.0);
        assert!((p.value_at(1.25) - 0.5).abs() < 1e-15);
        assert!((p.value_at(1.75) - 2.0).abs() < 1e-15);
        assert_eq!(p.value_at(5.0), 3.0);
        assert_eq!(p.end_m(), 2.0);
        let e = ProfileAtSpeed::new(p, 2.0, 0.0).unwrap();
        assert!((e.displacement_m(0.625) - 0.5).abs() < 1e-15);
        assert!(SampledProfile::new(0.0, 0.0, vec![1.0]).is_err());
        assert!(SampledProfile::new(0.0, 1.0, vec![]).is_err());
        assert!(Sinusoid::new(1e-6, 0.0).is_err());
    }
}
