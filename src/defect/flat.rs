//! Wheel flats (paper §3.1, Figs 6–7).

use super::{geometric_filter, Passage, Profile};
use crate::error::{validate, Error, Result};
use crate::excitation::{ProfileAtSpeed, SampledProfile};
use crate::limits::{count_usize, MAX_PROFILE_SAMPLES};
use std::f64::consts::PI;

/// Spacing of the filtered profile a rounded flat keeps for [`WheelFlat::input_m`], m.
const ROUNDED_GRID_M: f64 = 5e-5;

/// A wheel flat of depth `d` on a wheel of radius `R`.
///
/// * New (the default shape) — the idealised flat, a chord of length `l0 = 2√(2Rd − d²)`
///   (86 mm for 2 mm on R = 0.46 m). As it rolls, the wheel pivots on the leading corner, then on
///   the trailing corner, so the input is `r_in(x) = R − √(R² − (l0/2 − |x|)²)` for
///   `|x| ≤ l0/2` (paper Fig. 7): zero slope at the ends, the full depth at the centre with a
///   slope jump of `±√(2d/R)` — the impact.
/// * Rounded ([`WheelFlatBuilder::rounded_length_m`]) — a worn flat: longer, with rounded ends,
///   represented (an interpretation of the paper's "a curve of a similar shape … but
///   elongated") by the haversine indentation `(d/2)(1 + cos(2πx/l))` over `|x| ≤ l/2`, seen
///   through the wheel's geometric filter; the paper's 2 mm rounded flat is 121 mm long
///   (≈ √(16Rd)).
///
/// Positions `x` are measured along the running surface from the flat's centre. Configuration
/// form: `{"depth_m": 2e-3, "wheel_radius_m": 0.46, "rounded_length_m": null}`.
///
/// ```
/// use wheelrail::defect::WheelFlat;
/// let f = WheelFlat::builder().depth_m(2e-3).wheel_radius_m(0.46).build()?;
/// assert!((f.length_m() - 0.0858).abs() < 0.5e-3);
/// assert!((f.input_m(0.0) - 2e-3).abs() < 1e-9);
/// assert_eq!(f.input_m(0.05), 0.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WheelFlat {
    p: WheelFlatBuilder,
    /// The filtered input of a rounded flat on a fine grid, computed once.
    rounded_input: Option<SampledProfile>,
}

/// Builder of a [`WheelFlat`] (defaults: a new 2 mm flat on a 0.46 m wheel).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WheelFlatBuilder {
    depth_m: f64,
    wheel_radius_m: f64,
    #[cfg_attr(feature = "serde", serde(default))]
    rounded_length_m: Option<f64>,
}

impl Default for WheelFlatBuilder {
    fn default() -> Self {
        Self {
            depth_m: 2e-3,
            wheel_radius_m: 0.46,
            rounded_length_m: None,
        }
    }
}

impl WheelFlatBuilder {
    setters! {
        /// Depth of the flat, m.
        depth_m: f64,
        /// Wheel (rolling) radius, m.
        wheel_radius_m: f64,
    }

    /// A rounded (worn) flat of overall length `length_m` (m).
    #[must_use]
    pub fn rounded_length_m(mut self, length_m: f64) -> Self {
        self.rounded_length_m = Some(length_m);
        self
    }

    /// A newly formed flat (the default).
    #[must_use]
    pub fn new_shape(mut self) -> Self {
        self.rounded_length_m = None;
        self
    }

    /// Validates the flat (and filters a rounded one's profile once).
    ///
    /// # Errors
    /// A wheel radius outside `[1 mm, 10 m]`; a depth not in `(0, R)` or above 0.1 m; a rounded
    /// length not in `(0, πR]`.
    pub fn build(self) -> Result<WheelFlat> {
        validate::in_range("wheel_radius_m", self.wheel_radius_m, 1e-3, 10.0)?;
        validate::in_range("depth_m", self.depth_m, f64::MIN_POSITIVE, 0.1)?;
        if self.depth_m >= self.wheel_radius_m {
            return Err(Error::param(
                "depth_m",
                self.depth_m,
                "must be smaller than the wheel radius",
            ));
        }
        let mut flat = WheelFlat {
            p: self,
            rounded_input: None,
        };
        if let Some(l) = self.rounded_length_m {
            validate::in_range(
                "rounded_length_m",
                l,
                f64::MIN_POSITIVE,
                PI * self.wheel_radius_m,
            )?;
            flat.rounded_input = Some(flat.filtered_profile(ROUNDED_GRID_M.min(l / 100.0))?);
        }
        Ok(flat)
    }
}

impl WheelFlat {
    /// A builder (defaults: a new 2 mm flat on a 0.46 m wheel).
    pub fn builder() -> WheelFlatBuilder {
        WheelFlatBuilder::default()
    }

    /// Depth, m.
    pub fn depth_m(&self) -> f64 {
        self.p.depth_m
    }

    /// Wheel radius, m.
    pub fn wheel_radius_m(&self) -> f64 {
        self.p.wheel_radius_m
    }

    /// Whether the flat is rounded (worn).
    pub fn is_rounded(&self) -> bool {
        self.p.rounded_length_m.is_some()
    }

    /// Overall length of the flat, m.
    pub fn length_m(&self) -> f64 {
        match self.p.rounded_length_m {
            None => {
                let (r, d) = (self.p.wheel_radius_m, self.p.depth_m);
                2.0 * (2.0 * r * d - d * d).sqrt()
            }
            Some(l) => l,
        }
    }

    /// The unfiltered indentation profile at `x_m` from the centre, m: the material removed
    /// from the circle (`√(R² − x²) − (R − d)` for the new flat, the haversine for the rounded
    /// one).
    pub fn profile_m(&self, x_m: f64) -> f64 {
        let half = 0.5 * self.length_m();
        if !(x_m.abs() <= half) {
            return 0.0;
        }
        match self.p.rounded_length_m {
            None => {
                let r = self.p.wheel_radius_m;
                ((r * r - x_m * x_m).sqrt() - (r - self.p.depth_m)).max(0.0)
            }
            Some(l) => 0.5 * self.p.depth_m * (1.0 + (2.0 * PI * x_m / l).cos()),
        }
    }

    /// The relative displacement input at `x_m`, m: for the new flat the closed form of the
    /// pivoting wheel; for the rounded flat the geometric filter of its profile, computed once on
    /// a 0.05 mm grid and interpolated (no allocation per call).
    pub fn input_m(&self, x_m: f64) -> f64 {
        match &self.rounded_input {
            None => {
                let half = 0.5 * self.length_m();
                if !(x_m.abs() <= half) {
                    return 0.0;
                }
                let r = self.p.wheel_radius_m;
                let u = half - x_m.abs();
                r - (r * r - u * u).sqrt()
            }
            Some(p) => p.value_at(x_m),
        }
    }

    /// The input sampled at spacing `dx_m` over the flat and a margin of half a flat length on
    /// each side (flat centre at `x = 0`), through the general geometric filter.
    ///
    /// # Errors
    /// A non-positive spacing, or one giving more than [`MAX_PROFILE_SAMPLES`] samples.
    pub fn filtered_profile(&self, dx_m: f64) -> Result<SampledProfile> {
        validate::positive("dx_m", dx_m)?;
        let half = self.length_m();
        let p = Profile::sample(-half, half, dx_m, |x| self.profile_m(x))?;
        let r = geometric_filter(&p, self.p.wheel_radius_m)?;
        SampledProfile::new(-half, dx_m, r)
    }

    /// The excitation of a wheel with this flat rolling as `passage` describes: the flat's
    /// centre passes the contact at `passage.arrival_s()` and once per revolution (`2πR / v`)
    /// before and after it, over the whole passage.
    ///
    /// ```
    /// use wheelrail::defect::{Passage, WheelFlat};
    /// use wheelrail::excitation::Excitation;
    /// let f = WheelFlat::builder().depth_m(1e-3).build()?;
    /// let pass = Passage::builder().speed_m_per_s(10.0).arrival_s(0.05).duration_s(1.0).build()?;
    /// let e = f.excitation(&pass)?;
    /// let period = 2.0 * std::f64::consts::PI * 0.46 / 10.0;
    /// // the depth at each pass, to the sampling error slope × dx/2 ≈ 3 µm at the V-shaped centre
    /// assert!((e.displacement_m(0.05) - 1e-3).abs() < 5e-6);
    /// assert!((e.displacement_m(0.05 + period) - 1e-3).abs() < 5e-6);
    /// assert!(e.displacement_m(0.05 + 0.5 * period).abs() < 1e-12);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A spacing too coarse for the flat (fewer than 10 samples along it).
    pub fn excitation(&self, passage: &Passage) -> Result<ProfileAtSpeed> {
        let dx = passage.spacing_m();
        if dx > self.length_m() / 10.0 {
            return Err(Error::param(
                "spacing_m",
                dx,
                format!(
                    "is too coarse for a flat {:e} m long (use at most a tenth of it)",
                    self.length_m()
                ),
            ));
        }
        let one = self.filtered_profile(dx)?;
        revolving(&one, self.p.wheel_radius_m, passage)
    }
}

/// The input `one` (centred on `x = 0`) repeated once per revolution of a wheel of radius
/// `wheel_radius_m`, its centre reaching the contact at `passage.arrival_s()`.
fn revolving(
    one: &SampledProfile,
    wheel_radius_m: f64,
    passage: &Passage,
) -> Result<ProfileAtSpeed> {
    let dx = passage.spacing_m();
    let circumference = 2.0 * PI * wheel_radius_m;
    let v = passage.speed_m_per_s();
    let x_first = v * passage.arrival_s();
    let n = count_usize(
        "duration_s",
        passage.duration_s(),
        (passage.length_m() / dx).ceil() + 1.0,
        MAX_PROFILE_SAMPLES,
        "samples",
    )?;
    let samples = (0..n)
        .map(|i| {
            let x = i as f64 * dx - x_first;
            // position relative to the nearest flat centre
            let k = (x / circumference).round();
            one.value_at(x - k * circumference)
        })
        .collect();
    ProfileAtSpeed::new(SampledProfile::new(0.0, dx, samples)?, v, 0.0)
}

/// A measured wheel flat (or any local tread defect): the tread's indentation measured along the
/// circumference around the defect, seen by the contact through the wheel's geometric filter
/// once per revolution.
///
/// The positions are measured from the point that reaches the contact at
/// [`Passage::arrival_s`]; the record should start and end on round tread (indentation ≈ 0),
/// because beyond its ends the filtered input keeps its end values, up to half a circumference
/// away. Configuration form: `{"profile": {"positions_m": […], "indentation_m": […]},
/// "wheel_radius_m": 0.46}`.
///
/// ```
/// use wheelrail::defect::{MeasuredFlat, Passage, Profile, WheelFlat};
/// use wheelrail::excitation::Excitation;
/// // a new 1 mm flat "measured" every 0.3 mm agrees with the closed form
/// let flat = WheelFlat::builder().depth_m(1e-3).build()?;
/// let half = flat.length_m();
/// let x: Vec<f64> = (0..=400).map(|i| -half + i as f64 * half / 200.0).collect();
/// let r: Vec<f64> = x.iter().map(|x| flat.profile_m(*x)).collect();
/// let measured = MeasuredFlat::new(Profile::new(x, r)?, 0.46)?;
/// let pass = Passage::builder().speed_m_per_s(10.0).arrival_s(0.05).duration_s(0.2).build()?;
/// let (a, b) = (measured.excitation(&pass)?, flat.excitation(&pass)?);
/// for k in 0..200 {
///     let t = 0.04 + k as f64 * 1e-4;
///     assert!((a.displacement_m(t) - b.displacement_m(t)).abs() < 2e-5);
/// }
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredFlat {
    profile: Profile,
    wheel_radius_m: f64,
    /// The geometric filter of the profile, at the profile's positions.
    input: Profile,
}

impl MeasuredFlat {
    /// From the measured indentation profile (m, positive where material is missing) and the
    /// wheel radius (m).
    ///
    /// # Errors
    /// A wheel radius outside `[1 mm, 10 m]`; a profile longer than the circumference.
    pub fn new(profile: Profile, wheel_radius_m: f64) -> Result<Self> {
        validate::in_range("wheel_radius_m", wheel_radius_m, 1e-3, 10.0)?;
        let x = profile.positions_m();
        if x.len() < 2 {
            return Err(Error::input(
                "profile.positions_m",
                "a measured flat needs at least two samples",
            ));
        }
        let span = x[x.len() - 1] - x[0];
        if span >= 2.0 * PI * wheel_radius_m {
            return Err(Error::param(
                "profile.positions_m",
                span,
                format!("spans more than the circumference of a {wheel_radius_m:e} m wheel"),
            ));
        }
        let filtered = geometric_filter(&profile, wheel_radius_m)?;
        let input = Profile::new(x.to_vec(), filtered)?;
        Ok(Self {
            profile,
            wheel_radius_m,
            input,
        })
    }

    /// The measured profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    /// Wheel radius, m.
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// The relative displacement input (the geometric filter of the profile), at the profile's
    /// positions.
    pub fn input(&self) -> &Profile {
        &self.input
    }

    /// The excitation of the wheel rolling as `passage` describes: position 0 of the profile
    /// reaches the contact at `passage.arrival_s()` and once per revolution before and after
    /// it, over the whole passage.
    ///
    /// # Errors
    /// A passage spacing coarser than a tenth of the profile's span; too many samples.
    pub fn excitation(&self, passage: &Passage) -> Result<ProfileAtSpeed> {
        let x = self.input.positions_m();
        let span = x[x.len() - 1] - x[0];
        let dx = passage.spacing_m();
        if dx > span / 10.0 {
            return Err(Error::param(
                "spacing_m",
                dx,
                format!(
                    "is too coarse for a measured flat {span:e} m long (use at most a tenth of it)"
                ),
            ));
        }
        let sampled = self.input.to_sampled(dx)?;
        revolving(&sampled, self.wheel_radius_m, passage)
    }
}

/// The serialised form of a [`MeasuredFlat`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MeasuredFlatSpec {
    /// The measured indentation profile.
    pub profile: Profile,
    /// Wheel radius, m.
    pub wheel_radius_m: f64,
}

impl TryFrom<MeasuredFlatSpec> for MeasuredFlat {
    type Error = Error;
    fn try_from(s: MeasuredFlatSpec) -> Result<Self> {
        MeasuredFlat::new(s.profile, s.wheel_radius_m)
    }
}
impl From<MeasuredFlat> for MeasuredFlatSpec {
    fn from(f: MeasuredFlat) -> Self {
        MeasuredFlatSpec {
            profile: f.profile,
            wheel_radius_m: f.wheel_radius_m,
        }
    }
}
serde_via!(MeasuredFlat, MeasuredFlatSpec);

impl TryFrom<WheelFlatBuilder> for WheelFlat {
    type Error = Error;
    fn try_from(b: WheelFlatBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<WheelFlat> for WheelFlatBuilder {
    fn from(f: WheelFlat) -> Self {
        f.p
    }
}
serde_via!(WheelFlat, WheelFlatBuilder);

#[cfg(test)]
mod tests {
    use super::*;

    fn new_flat(d: f64) -> WheelFlat {
        WheelFlat::builder().depth_m(d).build().unwrap()
    }

    #[test]
    fn new_flat_filter_matches_closed_form() {
        let f = new_flat(2e-3);
        assert!((f.length_m() - 0.0858).abs() < 0.5e-3); // 86 mm
        assert!((new_flat(1e-3).length_m() - 0.0607).abs() < 0.2e-3);
        let p = f.filtered_profile(1e-4).unwrap();
        let mut worst = 0.0f64;
        for (i, v) in p.samples().iter().enumerate() {
            let x = p.start_m() + i as f64 * p.spacing_m();
            worst = worst.max((v - f.input_m(x)).abs());
        }
        // the grid need not hit the corners: a corner displaced by up to dx/2 shifts the input by
        // at most its slope √(2d/R) times dx/2 (4.7 µm at 0.1 mm)
        assert!(
            worst < (2.0f64 * 2e-3 / 0.46).sqrt() * 0.5e-4,
            "worst {worst}"
        );
        // the pivoting input: slope jump ±√(2d/R) at the centre
        let h = 1e-6;
        let slope = (f.input_m(-h) - f.input_m(-2.0 * h)) / h;
        assert!((slope - (2.0f64 * 2e-3 / 0.46).sqrt()).abs() < 1e-3);
    }

    #[test]
    fn rounded_flat_is_smoother() {
        let r = WheelFlat::builder()
            .rounded_length_m(0.121)
            .build()
            .unwrap();
        let p = r.filtered_profile(1e-4).unwrap();
        let peak = p.samples().iter().copied().fold(0.0, f64::max);
        // the filter trims the haversine's sharp bottom: 1.94 mm
        assert!((peak - 1.94e-3).abs() < 0.03e-3, "{peak}");
        // input_m uses the stored fine profile
        assert!((r.input_m(0.0) - peak).abs() < 0.01e-3);
        // maximum curvature of the input below the 1/R of the new flat's pivots (no slope jump)
        let s = p.samples();
        let c = s
            .windows(3)
            .map(|w| (w[0] - 2.0 * w[1] + w[2]) / (p.spacing_m() * p.spacing_m()))
            .fold(0.0, f64::max);
        assert!(c < 1.0 / 0.46, "{c}");
        // the wheel still bridges the bottom of the haversine (curvature 2.7 m⁻¹ > 1/R), so the
        // input keeps a kink there, but a smaller one than the new flat's 2√(2d/R) = 0.19
        let jump = |p: &SampledProfile| {
            p.samples()
                .windows(3)
                .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs() / p.spacing_m())
                .fold(0.0, f64::max)
        };
        let new = new_flat(2e-3).filtered_profile(1e-4).unwrap();
        assert!((jump(&new) - 2.0 * (2.0f64 * 2e-3 / 0.46).sqrt()).abs() < 0.01);
        assert!(
            jump(&p) < 0.6 * jump(&new),
            "{} vs {}",
            jump(&p),
            jump(&new)
        );
    }

    #[test]
    fn bad_flats_are_rejected() {
        assert!(WheelFlat::builder().depth_m(0.5).build().is_err());
        assert!(WheelFlat::builder().depth_m(-1e-3).build().is_err());
        assert!(WheelFlat::builder().rounded_length_m(0.0).build().is_err());
        assert!(WheelFlat::builder()
            .rounded_length_m(1e300)
            .build()
            .is_err());
        assert!(Passage::builder().speed_m_per_s(0.0).build().is_err());
        let pass = Passage::builder()
            .speed_m_per_s(10.0)
            .spacing_m(1e-2)
            .build()
            .unwrap();
        assert!(new_flat(1e-3).excitation(&pass).is_err()); // 10 mm spacing on a 61 mm flat
    }
}
