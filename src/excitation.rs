//! Excitations: the relative displacement input `r(t)` between wheel and rail (m, positive for
//! an indentation), as a function of time.

use crate::error::{validate, Error, Result};
use crate::limits::MAX_PROFILE_SAMPLES;
use crate::roughness::RoughnessHistory;

/// A relative displacement input `r(t)`, m (positive for an indentation).
///
/// Evaluated on the integrator's hot path (at intermediate stage times too): cheap, no
/// allocation. A function of time alone: the solver evaluates each time once and uses the
/// value for every stage at that time, in an order of its choosing. It checks the excitation
/// for finite values before and during a run.
pub trait Excitation: Send + Sync {
    /// `r(t)` at time `t_s`, m.
    fn displacement_m(&self, t_s: f64) -> f64;

    /// When the excitation's own record ends, s from the start of the run, if it has one: a
    /// profile keeps its last value beyond it (a flat's [`Passage`](crate::defect::Passage)
    /// shorter than the run gives fewer impacts than the run's revolutions). Provided: `None`
    /// (defined for all time). Checked by [`diagnostics::excitation_end`](crate::diagnostics::excitation_end).
    fn end_time_s(&self) -> Option<f64> {
        None
    }
}

impl<E: Excitation + ?Sized> Excitation for &E {
    fn displacement_m(&self, t_s: f64) -> f64 {
        (**self).displacement_m(t_s)
    }
    fn end_time_s(&self) -> Option<f64> {
        (**self).end_time_s()
    }
}

impl<E: Excitation + ?Sized> Excitation for Box<E> {
    fn displacement_m(&self, t_s: f64) -> f64 {
        (**self).displacement_m(t_s)
    }
    fn end_time_s(&self) -> Option<f64> {
        (**self).end_time_s()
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

/// A sinusoidal roughness `r(t) = A sin(2π f t + φ)`. Configuration form:
/// `{"amplitude_m": 1e-5, "frequency_hz": 800, "phase_rad": 0}` (phase optional).
///
/// ```
/// use wheelrail::excitation::{Excitation, Sinusoid};
/// let s = Sinusoid::new(1e-6, 250.0)?;
/// assert!((s.displacement_m(1e-3) - 1e-6).abs() < 1e-18); // a quarter period
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    p: SinusoidSpec,
}

/// The parameters of a [`Sinusoid`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SinusoidSpec {
    /// Amplitude `A`, m.
    pub amplitude_m: f64,
    /// Frequency `f`, Hz.
    pub frequency_hz: f64,
    /// Phase `φ`, rad.
    #[cfg_attr(feature = "serde", serde(default))]
    pub phase_rad: f64,
}

impl Sinusoid {
    /// A sine of amplitude `amplitude_m` (m) at `frequency_hz` (Hz), zero phase.
    ///
    /// # Errors
    /// An amplitude beyond ±1 m or non-finite; a frequency outside
    /// [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ).
    pub fn new(amplitude_m: f64, frequency_hz: f64) -> Result<Self> {
        Self::try_from(SinusoidSpec {
            amplitude_m,
            frequency_hz,
            phase_rad: 0.0,
        })
    }

    /// The same sine with phase `phase_rad`.
    ///
    /// # Errors
    /// A non-finite phase.
    pub fn with_phase_rad(self, phase_rad: f64) -> Result<Self> {
        Self::try_from(SinusoidSpec {
            phase_rad,
            ..self.p
        })
    }

    /// The parameters.
    pub fn spec(&self) -> &SinusoidSpec {
        &self.p
    }
}

impl TryFrom<SinusoidSpec> for Sinusoid {
    type Error = Error;
    fn try_from(p: SinusoidSpec) -> Result<Self> {
        validate::in_range("amplitude_m", p.amplitude_m, -1.0, 1.0)?;
        validate::in_limits("frequency_hz", p.frequency_hz, &crate::limits::FREQUENCY_HZ)?;
        validate::in_range("phase_rad", p.phase_rad, -1e6, 1e6)?;
        Ok(Self { p })
    }
}
impl From<Sinusoid> for SinusoidSpec {
    fn from(s: Sinusoid) -> Self {
        s.p
    }
}
serde_via!(Sinusoid, SinusoidSpec);

impl Excitation for Sinusoid {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        let p = &self.p;
        let cycles = p.frequency_hz * t_s;
        // within 2³⁰ periods the phase is taken directly (no division in the hot loop); beyond,
        // one period first, so that `f t` cannot overflow for huge finite times
        let t = if cycles.abs() < (1u64 << 30) as f64 {
            t_s
        } else {
            t_s.rem_euclid(1.0 / p.frequency_hz)
        };
        p.amplitude_m * (2.0 * std::f64::consts::PI * p.frequency_hz * t + p.phase_rad).sin()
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
///
/// Configuration form: `{"start_m": 0, "spacing_m": 1e-4, "samples": […]}`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledProfile {
    start_m: f64,
    spacing_m: f64,
    samples: Vec<f64>,
}

impl SampledProfile {
    /// From the position of the first sample (m), the spacing (m) and the samples (m).
    ///
    /// # Errors
    /// A start beyond ±[`MAX_POSITION_M`](crate::limits::MAX_POSITION_M), a spacing that is not
    /// positive or exceeds [`MAX_SPACING_M`](crate::limits::MAX_SPACING_M), empty or non-finite
    /// samples, a sample beyond ±[`MAX_DISPLACEMENT_M`](crate::limits::MAX_DISPLACEMENT_M), more
    /// than [`MAX_PROFILE_SAMPLES`] samples.
    pub fn new(start_m: f64, spacing_m: f64, samples: Vec<f64>) -> Result<Self> {
        use crate::limits::{MAX_POSITION_M, MAX_SPACING_M};
        validate::in_range("start_m", start_m, -MAX_POSITION_M, MAX_POSITION_M)?;
        validate::positive("spacing_m", spacing_m)?;
        validate::in_range("spacing_m", spacing_m, 0.0, MAX_SPACING_M)?;
        validate::finite_slice("samples", &samples)?;
        validate::max_len("samples", samples.len(), MAX_PROFILE_SAMPLES, "samples")?;
        let max = crate::limits::MAX_DISPLACEMENT_M;
        if let Some((i, v)) = samples.iter().enumerate().find(|(_, v)| v.abs() > max) {
            return Err(Error::param(
                &format!("samples[{i}]"),
                *v,
                format!("a profile displacement must lie within ±{max:e} m"),
            ));
        }
        let p = Self {
            start_m,
            spacing_m,
            samples,
        };
        validate::finite("spacing_m", p.end_m()).map_err(|_| {
            Error::param(
                "spacing_m",
                spacing_m,
                "puts the last sample at a non-finite position",
            )
        })?;
        Ok(p)
    }

    /// The profile's value at position `x_m`, linearly interpolated (NaN for a NaN position).
    #[inline]
    pub fn value_at(&self, x_m: f64) -> f64 {
        let pos = (x_m - self.start_m) / self.spacing_m;
        let last = self.samples.len() - 1;
        if pos.is_nan() {
            return f64::NAN;
        }
        if pos <= 0.0 {
            return self.samples[0];
        }
        if pos >= last as f64 {
            return self.samples[last];
        }
        let i = (pos.floor() as usize).min(last - 1);
        let f = pos - i as f64;
        self.samples[i] + f * (self.samples[i + 1] - self.samples[i])
    }

    /// Position of the first sample, m.
    pub fn start_m(&self) -> f64 {
        self.start_m
    }

    /// Sample spacing, m.
    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }

    /// The samples, m.
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// Position of the last sample, m.
    pub fn end_m(&self) -> f64 {
        self.start_m + self.spacing_m * (self.samples.len() - 1) as f64
    }
}

/// The serialised form of a [`SampledProfile`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SampledProfileSpec {
    /// Position of the first sample, m.
    pub start_m: f64,
    /// Spacing, m.
    pub spacing_m: f64,
    /// Samples, m.
    pub samples: Vec<f64>,
}

impl TryFrom<SampledProfileSpec> for SampledProfile {
    type Error = Error;
    fn try_from(s: SampledProfileSpec) -> Result<Self> {
        SampledProfile::new(s.start_m, s.spacing_m, s.samples)
    }
}
impl From<SampledProfile> for SampledProfileSpec {
    fn from(p: SampledProfile) -> Self {
        SampledProfileSpec {
            start_m: p.start_m,
            spacing_m: p.spacing_m,
            samples: p.samples,
        }
    }
}
serde_via!(SampledProfile, SampledProfileSpec);

/// A profile traversed at constant speed: `r(t) = profile(x₀ + v t)`. Configuration form:
/// `{"profile": {…}, "speed_m_per_s": 27.8, "position_at_zero_m": 0}`.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileAtSpeed {
    profile: SampledProfile,
    speed_m_per_s: f64,
    position_at_zero_m: f64,
}

impl ProfileAtSpeed {
    /// A profile at a speed (m/s), with the contact at `position_at_zero_m` (m) at `t = 0`.
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S), a start position beyond
    /// ±[`MAX_POSITION_M`](crate::limits::MAX_POSITION_M).
    pub fn new(
        profile: SampledProfile,
        speed_m_per_s: f64,
        position_at_zero_m: f64,
    ) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let x_max = crate::limits::MAX_POSITION_M;
        validate::in_range("position_at_zero_m", position_at_zero_m, -x_max, x_max)?;
        Ok(Self {
            profile,
            speed_m_per_s,
            position_at_zero_m,
        })
    }

    /// The profile.
    pub fn profile(&self) -> &SampledProfile {
        &self.profile
    }
    /// The speed, m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.speed_m_per_s
    }
    /// The contact position at `t = 0`, m.
    pub fn position_at_zero_m(&self) -> f64 {
        self.position_at_zero_m
    }
    /// The time at which the contact reaches the last sample, s.
    pub fn end_time_s(&self) -> f64 {
        (self.profile.end_m() - self.position_at_zero_m) / self.speed_m_per_s
    }
}

impl Excitation for ProfileAtSpeed {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.profile
            .value_at(self.position_at_zero_m + self.speed_m_per_s * t_s)
    }
    fn end_time_s(&self) -> Option<f64> {
        Some(ProfileAtSpeed::end_time_s(self))
    }
}

/// The serialised form of a [`ProfileAtSpeed`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ProfileAtSpeedSpec {
    /// The profile.
    pub profile: SampledProfile,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Position of the contact at `t = 0`, m.
    #[cfg_attr(feature = "serde", serde(default))]
    pub position_at_zero_m: f64,
}

impl TryFrom<ProfileAtSpeedSpec> for ProfileAtSpeed {
    type Error = Error;
    fn try_from(s: ProfileAtSpeedSpec) -> Result<Self> {
        ProfileAtSpeed::new(s.profile, s.speed_m_per_s, s.position_at_zero_m)
    }
}
impl From<ProfileAtSpeed> for ProfileAtSpeedSpec {
    fn from(p: ProfileAtSpeed) -> Self {
        ProfileAtSpeedSpec {
            profile: p.profile,
            speed_m_per_s: p.speed_m_per_s,
            position_at_zero_m: p.position_at_zero_m,
        }
    }
}
serde_via!(ProfileAtSpeed, ProfileAtSpeedSpec);

/// An excitation given by a closure.
pub struct FnExcitation<F>(pub F);

impl<F: Fn(f64) -> f64 + Send + Sync> Excitation for FnExcitation<F> {
    fn displacement_m(&self, t_s: f64) -> f64 {
        (self.0)(t_s)
    }
}

/// Checks an excitation for finite values on a grid (used by the solver before a run).
/// For a contact law that carries the profile itself: the excitation must be zero (sampled at
/// `n + 1` times).
pub(crate) fn check_zero<E: Excitation + ?Sized>(e: &E, t0: f64, t1: f64, n: usize) -> Result<()> {
    for i in 0..=n {
        let t = t0 + (t1 - t0) * i as f64 / n.max(1) as f64;
        let r = e.displacement_m(t);
        if r != 0.0 {
            return Err(Error::input(
                "excitation",
                format!("r({t:e} s) = {r:e}: the contact law carries the roughness profile itself, run it with `Smooth`"),
            ));
        }
    }
    Ok(())
}

pub(crate) fn check_finite<E: Excitation + ?Sized>(
    e: &E,
    t0: f64,
    t1: f64,
    n: usize,
) -> Result<()> {
    for i in 0..=n {
        let t = t0 + (t1 - t0) * i as f64 / n.max(1) as f64;
        check_value(t, e.displacement_m(t))?;
    }
    Ok(())
}

/// Checks one value `r = r(t)` of an excitation: finite and within ±1 m.
#[inline]
pub(crate) fn check_value(t: f64, r: f64) -> Result<()> {
    if r.abs() <= 1.0 {
        return Ok(());
    }
    excitation_out_of_range(t, r)
}

#[cold]
#[inline(never)]
fn excitation_out_of_range(t: f64, r: f64) -> Result<()> {
    if !r.is_finite() {
        return Err(Error::input(
            "excitation",
            format!("r({t:e} s) = {r:e}, must be finite"),
        ));
    }
    Err(Error::input(
        "excitation",
        format!("r({t:e} s) = {r:e} m: an input beyond ±1 m is not a roughness or defect"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_interpolates_and_holds_ends() {
        let mm = 1e-3;
        let p = SampledProfile::new(1.0, 0.5, vec![0.0, mm, 3.0 * mm]).unwrap();
        assert_eq!(p.value_at(0.0), 0.0);
        assert!((p.value_at(1.25) - 0.5 * mm).abs() < 1e-18);
        assert!((p.value_at(1.75) - 2.0 * mm).abs() < 1e-18);
        assert_eq!(p.value_at(5.0), 3.0 * mm);
        assert!(p.value_at(f64::NAN).is_nan());
        assert_eq!(p.end_m(), 2.0);
        let e = ProfileAtSpeed::new(p, 2.0, 0.0).unwrap();
        assert!((e.displacement_m(0.625) - 0.5 * mm).abs() < 1e-18);
        assert!(SampledProfile::new(0.0, 0.0, vec![1e-3]).is_err());
        assert!(SampledProfile::new(0.0, 1.0, vec![]).is_err());
        assert!(SampledProfile::new(0.0, 1e308, vec![0.0; 3]).is_err());
        // displacements beyond a metre are refused by index
        let big = SampledProfile::new(0.0, 1.0, vec![0.0, 1.5]).unwrap_err();
        assert_eq!(big.parameter(), Some("samples[1]"));
        assert!(Sinusoid::new(1e-6, 0.0).is_err());
        let one = SampledProfile::new(0.0, 1.0, vec![2.0 * mm]).unwrap();
        assert_eq!(one.value_at(0.5), 2.0 * mm);
    }
}
