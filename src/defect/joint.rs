//! Rail joints (paper §4, Figs 12–13).

use super::{geometric_filter, Profile};
use crate::error::{validate, Result};
use crate::excitation::{ProfileAtSpeed, SampledProfile};

/// A rail joint at `x = 0`: a gap, a height step (positive: the rail after the joint is higher,
/// a step *up* for the wheel), and dipped rail ends — a quadratic dip of depth `h_d` over a length
/// `L` on each side, `h_d (1 − |x|/L)²` (the paper: 5 or 10 mm over 0.5 m), whose joint angle is
/// `θ = 4 h_d / L` (0.04 rad for 5 mm). All are superposed, then seen through the wheel's
/// geometric filter.
///
/// The paper modelled a fish-plated joint's reduced bending stiffness with a pin-jointed rail
/// and corrected the rail receptance in the hybrid step; that track correction is not included
/// here (the rail stays continuous).
///
/// ```
/// use wheelrail::defect::RailJoint;
/// let j = RailJoint::new(7e-3, 0.0, 5e-3, 0.5).unwrap();
/// assert!((j.joint_angle_rad() - 0.04).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RailJoint {
    /// Gap width, m.
    pub gap_m: f64,
    /// Height step, m: positive for a step up (the rail after the joint is higher).
    pub step_up_m: f64,
    /// Dip depth at the joint, m.
    pub dip_depth_m: f64,
    /// Dip length on each side, m.
    pub dip_length_m: f64,
}

impl RailJoint {
    /// A joint with the given gap, step (positive up), dip depth and dip length.
    ///
    /// # Errors
    /// Negative gap or dip depth, non-positive dip length, non-finite step.
    pub fn new(gap_m: f64, step_up_m: f64, dip_depth_m: f64, dip_length_m: f64) -> Result<Self> {
        Ok(Self {
            gap_m: validate::non_negative("gap_m", gap_m)?,
            step_up_m: validate::finite("step_up_m", step_up_m)?,
            dip_depth_m: validate::non_negative("dip_depth_m", dip_depth_m)?,
            dip_length_m: validate::positive("dip_length_m", dip_length_m)?,
        })
    }

    /// The joint angle of the dip, `θ = 4 h_d / L`, rad.
    pub fn joint_angle_rad(&self) -> f64 {
        4.0 * self.dip_depth_m / self.dip_length_m
    }

    /// The unfiltered indentation at `x_m` (m; the gap drawn 50 mm deep, far below anything a
    /// wheel can reach).
    pub fn profile_m(&self, x_m: f64) -> f64 {
        let mut r = 0.0;
        if x_m.abs() < 0.5 * self.gap_m {
            r += 0.05;
        }
        if x_m > 0.0 {
            r -= self.step_up_m;
        }
        if x_m.abs() < self.dip_length_m {
            r += self.dip_depth_m * (1.0 - x_m.abs() / self.dip_length_m).powi(2);
        }
        r
    }

    /// The input seen by a wheel of radius `wheel_radius_m`, sampled at `dx_m` over
    /// `−before_m ..= after_m` around the joint.
    ///
    /// # Errors
    /// Non-positive radius, spacing or lengths.
    pub fn filtered_profile(
        &self,
        wheel_radius_m: f64,
        before_m: f64,
        after_m: f64,
        dx_m: f64,
    ) -> Result<SampledProfile> {
        validate::positive("before_m", before_m)?;
        validate::positive("after_m", after_m)?;
        let p = Profile::sample(-before_m, after_m, dx_m, |x| self.profile_m(x))?;
        let r = geometric_filter(&p, wheel_radius_m)?;
        SampledProfile::new(-before_m, dx_m, r)
    }

    /// The excitation of a wheel passing the joint at `speed_m_per_s`, reaching it at
    /// `arrival_s`.
    ///
    /// # Errors
    /// As [`RailJoint::filtered_profile`]; non-positive speed.
    pub fn excitation(
        &self,
        wheel_radius_m: f64,
        speed_m_per_s: f64,
        arrival_s: f64,
        duration_s: f64,
        dx_m: f64,
    ) -> Result<ProfileAtSpeed> {
        validate::positive("speed_m_per_s", speed_m_per_s)?;
        validate::non_negative("arrival_s", arrival_s)?;
        validate::positive("duration_s", duration_s)?;
        let before = speed_m_per_s * arrival_s + self.dip_length_m + 0.05;
        let after = speed_m_per_s * (duration_s - arrival_s).max(0.0) + self.dip_length_m + 0.05;
        let p = self.filtered_profile(wheel_radius_m, before, after, dx_m)?;
        ProfileAtSpeed::new(p, speed_m_per_s, -speed_m_per_s * arrival_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dipped_joint_geometry() {
        let j = RailJoint::new(0.0, 0.0, 5e-3, 0.5).unwrap();
        assert!((j.joint_angle_rad() - 0.04).abs() < 1e-12);
        assert!(
            (RailJoint::new(0.0, 0.0, 10e-3, 0.5)
                .unwrap()
                .joint_angle_rad()
                - 0.08)
                .abs()
                < 1e-12
        );
        let p = j.filtered_profile(0.46, 0.6, 0.6, 1e-4).unwrap();
        let peak = p.samples.iter().copied().fold(0.0, f64::max);
        // the filter rounds the V-bottom and reduces the depth by ≈ Rθ²/8 = 0.09 mm
        let loss = 5e-3 - peak;
        assert!(
            (loss - 0.46 * 0.04f64.powi(2) / 8.0).abs() < 0.01e-3,
            "{loss}"
        );
    }

    #[test]
    fn step_down_and_bad_input() {
        let j = RailJoint::new(7e-3, -2e-3, 0.0, 0.5).unwrap();
        let p = j.filtered_profile(0.46, 0.1, 0.1, 1e-4).unwrap();
        // far after the joint the wheel runs 2 mm lower
        assert!((p.samples.last().unwrap() - 2e-3).abs() < 1e-12);
        assert!(RailJoint::new(-1e-3, 0.0, 0.0, 0.5).is_err());
        assert!(RailJoint::new(0.0, f64::NAN, 0.0, 0.5).is_err());
        assert!(RailJoint::new(0.0, 0.0, 1e-3, 0.0).is_err());
    }
}
