//! Wheel flats (paper §3.1, Figs 6–7).

use super::{geometric_filter, Profile};
use crate::error::{validate, Error, Result};
use crate::excitation::{ProfileAtSpeed, SampledProfile};
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
enum Shape {
    /// A chord of the wheel circle (a newly formed flat).
    New,
    /// A haversine dip of the given overall length (a worn, rounded flat).
    Rounded { length_m: f64 },
}

/// A wheel flat of depth `d` on a wheel of radius `R`.
///
/// * [`WheelFlat::new_flat`] — the idealised new flat, a chord of length `l0 = 2√(2Rd − d²)`
///   (86 mm for 2 mm on R = 0.46 m). As it rolls, the wheel pivots on the leading corner, then
///   on the trailing corner, so the input is
///   `r_in(x) = R − √(R² − (l0/2 − |x|)²)` for `|x| ≤ l0/2` (paper Fig. 7): zero slope at the
///   ends, the full depth at the centre with a slope jump of `±√(2d/R)` — the impact.
/// * [`WheelFlat::rounded`] — a worn flat: longer, with rounded ends. Represented (REFERENCE
///   §7.4, an interpretation of "a curve of a similar shape … but elongated") by the haversine
///   indentation `(d/2)(1 + cos(2πx/l))` over `|x| ≤ l/2`, seen through the wheel's geometric
///   filter; the paper's 2 mm rounded flat is 121 mm long (≈ √(16Rd)).
///
/// Positions `x` are measured along the running surface from the flat's centre.
///
/// ```
/// use wheelrail::defect::WheelFlat;
/// let f = WheelFlat::new_flat(2e-3, 0.46).unwrap();
/// assert!((f.length_m() - 0.0858).abs() < 0.5e-3);
/// assert!((f.input_m(0.0) - 2e-3).abs() < 1e-9);
/// assert_eq!(f.input_m(0.05), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WheelFlat {
    depth_m: f64,
    wheel_radius_m: f64,
    shape: Shape,
}

impl WheelFlat {
    fn check(depth_m: f64, wheel_radius_m: f64) -> Result<()> {
        validate::positive("depth_m", depth_m)?;
        validate::positive("wheel_radius_m", wheel_radius_m)?;
        if depth_m >= wheel_radius_m {
            return Err(Error::InvalidParameter {
                name: "depth_m",
                value: depth_m,
                reason: "must be smaller than the wheel radius",
            });
        }
        Ok(())
    }

    /// A newly formed flat of depth `depth_m` on a wheel of radius `wheel_radius_m`.
    ///
    /// # Errors
    /// Non-positive depth or radius, depth ≥ radius.
    pub fn new_flat(depth_m: f64, wheel_radius_m: f64) -> Result<Self> {
        Self::check(depth_m, wheel_radius_m)?;
        Ok(Self {
            depth_m,
            wheel_radius_m,
            shape: Shape::New,
        })
    }

    /// A rounded (worn) flat of depth `depth_m` and overall length `length_m`.
    ///
    /// # Errors
    /// As [`WheelFlat::new_flat`]; non-positive length.
    pub fn rounded(depth_m: f64, length_m: f64, wheel_radius_m: f64) -> Result<Self> {
        Self::check(depth_m, wheel_radius_m)?;
        validate::positive("length_m", length_m)?;
        Ok(Self {
            depth_m,
            wheel_radius_m,
            shape: Shape::Rounded { length_m },
        })
    }

    /// Depth, m.
    pub fn depth_m(&self) -> f64 {
        self.depth_m
    }

    /// Wheel radius, m.
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// Overall length of the flat, m.
    pub fn length_m(&self) -> f64 {
        match self.shape {
            Shape::New => {
                let (r, d) = (self.wheel_radius_m, self.depth_m);
                2.0 * (2.0 * r * d - d * d).sqrt()
            }
            Shape::Rounded { length_m } => length_m,
        }
    }

    /// The unfiltered indentation profile at `x_m` from the centre, m: the material removed
    /// from the circle (`√(R² − x²) − (R − d)` for the new flat, the haversine for the rounded
    /// one).
    pub fn profile_m(&self, x_m: f64) -> f64 {
        let half = 0.5 * self.length_m();
        if x_m.abs() > half {
            return 0.0;
        }
        match self.shape {
            Shape::New => {
                let r = self.wheel_radius_m;
                ((r * r - x_m * x_m).sqrt() - (r - self.depth_m)).max(0.0)
            }
            Shape::Rounded { length_m } => {
                0.5 * self.depth_m * (1.0 + (2.0 * PI * x_m / length_m).cos())
            }
        }
    }

    /// The relative displacement input at `x_m`, m: for the new flat the closed form of the
    /// pivoting wheel; for the rounded flat the geometric filter of its profile on a 0.05 mm
    /// grid, interpolated.
    pub fn input_m(&self, x_m: f64) -> f64 {
        match self.shape {
            Shape::New => {
                let half = 0.5 * self.length_m();
                if x_m.abs() > half {
                    return 0.0;
                }
                let r = self.wheel_radius_m;
                let u = half - x_m.abs();
                r - (r * r - u * u).sqrt()
            }
            Shape::Rounded { .. } => {
                let p = self.filtered_profile(5e-5).expect("valid flat");
                p.value_at(x_m)
            }
        }
    }

    /// The input sampled at spacing `dx_m` over the flat and a margin of half a flat length on
    /// each side (flat centre at `x = 0`), through the general geometric filter.
    ///
    /// # Errors
    /// Non-positive spacing.
    pub fn filtered_profile(&self, dx_m: f64) -> Result<SampledProfile> {
        validate::positive("dx_m", dx_m)?;
        let half = self.length_m();
        let p = Profile::sample(-half, half, dx_m, |x| self.profile_m(x))?;
        let r = geometric_filter(&p, self.wheel_radius_m)?;
        SampledProfile::new(-half, dx_m, r)
    }

    /// The excitation of a wheel with this flat rolling at `speed_m_per_s`: the flat's centre
    /// passes the contact at `first_impact_s` and then once per revolution (`2πR / v`), for
    /// `duration_s` of input, sampled at `dx_m`.
    ///
    /// ```
    /// use wheelrail::defect::WheelFlat;
    /// use wheelrail::excitation::Excitation;
    /// let f = WheelFlat::new_flat(1e-3, 0.46).unwrap();
    /// let e = f.excitation(10.0, 0.05, 1.0, 1e-4).unwrap();
    /// let period = 2.0 * std::f64::consts::PI * 0.46 / 10.0;
    /// // the depth at each pass, to the sampling error slope × dx/2 ≈ 3 µm at the V-shaped centre
    /// assert!((e.displacement_m(0.05) - 1e-3).abs() < 5e-6);
    /// assert!((e.displacement_m(0.05 + period) - 1e-3).abs() < 5e-6);
    /// assert!(e.displacement_m(0.05 + 0.5 * period).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// Non-positive speed, spacing or duration; negative first-impact time.
    pub fn excitation(
        &self,
        speed_m_per_s: f64,
        first_impact_s: f64,
        duration_s: f64,
        dx_m: f64,
    ) -> Result<ProfileAtSpeed> {
        validate::positive("speed_m_per_s", speed_m_per_s)?;
        validate::non_negative("first_impact_s", first_impact_s)?;
        validate::positive("duration_s", duration_s)?;
        let one = self.filtered_profile(dx_m)?;
        let circumference = 2.0 * PI * self.wheel_radius_m;
        let x_first = speed_m_per_s * first_impact_s;
        let total = speed_m_per_s * duration_s;
        let n = (total / dx_m).ceil() as usize + 1;
        let samples = (0..n)
            .map(|i| {
                let x = i as f64 * dx_m - x_first;
                // position relative to the nearest flat centre
                let k = (x / circumference).round();
                one.value_at(x - k * circumference)
            })
            .collect();
        ProfileAtSpeed::new(SampledProfile::new(0.0, dx_m, samples)?, speed_m_per_s, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_flat_filter_matches_closed_form() {
        let f = WheelFlat::new_flat(2e-3, 0.46).unwrap();
        assert!((f.length_m() - 0.0858).abs() < 0.5e-3); // 86 mm
        assert!((WheelFlat::new_flat(1e-3, 0.46).unwrap().length_m() - 0.0607).abs() < 0.2e-3);
        let p = f.filtered_profile(1e-4).unwrap();
        let mut worst = 0.0f64;
        for i in 0..p.samples.len() {
            let x = p.start_m + i as f64 * p.spacing_m;
            worst = worst.max((p.samples[i] - f.input_m(x)).abs());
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
        let r = WheelFlat::rounded(2e-3, 0.121, 0.46).unwrap();
        let p = r.filtered_profile(1e-4).unwrap();
        let peak = p.samples.iter().copied().fold(0.0, f64::max);
        // the filter trims the haversine's sharp bottom: 1.94 mm
        assert!((peak - 1.94e-3).abs() < 0.03e-3, "{peak}");
        // maximum curvature of the input below the 1/R of the new flat's pivots (no slope jump)
        let c = p
            .samples
            .windows(3)
            .map(|w| (w[0] - 2.0 * w[1] + w[2]) / (p.spacing_m * p.spacing_m))
            .fold(0.0, f64::max);
        assert!(c < 1.0 / 0.46, "{c}");
        // the wheel still bridges the bottom of the haversine (curvature 2.7 m⁻¹ > 1/R), so the
        // input keeps a kink there, but a smaller one than the new flat's 2√(2d/R) = 0.19
        let jump = |p: &SampledProfile| {
            p.samples
                .windows(3)
                .map(|w| (w[2] - 2.0 * w[1] + w[0]).abs() / p.spacing_m)
                .fold(0.0, f64::max)
        };
        let new = WheelFlat::new_flat(2e-3, 0.46)
            .unwrap()
            .filtered_profile(1e-4)
            .unwrap();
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
        assert!(WheelFlat::new_flat(0.5, 0.46).is_err());
        assert!(WheelFlat::new_flat(-1e-3, 0.46).is_err());
        assert!(WheelFlat::rounded(1e-3, 0.0, 0.46).is_err());
        assert!(WheelFlat::new_flat(1e-3, 0.46)
            .unwrap()
            .excitation(0.0, 0.0, 1.0, 1e-4)
            .is_err());
    }
}
