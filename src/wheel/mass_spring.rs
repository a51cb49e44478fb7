use super::WheelModel;
use crate::error::{validate, Result};
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use nalgebra::{dmatrix, dvector};
use num_complex::Complex64;

/// A wheel mass `M` on a spring `k_w` (with optional viscous damping `c_w`) and a small contact
/// mass `m` under the spring (the paper's Fig. 3 model with the "additional small mass attached on
/// the underside of the spring", §3.1).
///
/// # Model
/// With the net contact force `u = W − F` acting on the contact mass:
///
/// ```text
/// M ẍ_M = −k_w (x_M − x_w) − c_w (ẋ_M − ẋ_w)
/// m ẍ_w =  k_w (x_M − x_w) + c_w (ẋ_M − ẋ_w) + u
/// α_w(ω) = −1 / [ k̃ M ω² / (k̃ − M ω²) + m ω² ],   k̃ = k_w + iω c_w
/// ```
///
/// As `m → 0`, `α_w → 1/k̃ − 1/(M ω²)`. States: `[x_w, ẋ_w, x_M, ẋ_M]`.
///
/// Defaults (REFERENCE §4.2, typical values, not the paper's): `M = 600 kg`, `k_w = 1e10 N/m`,
/// `m = 3 kg`, no damping. `k_w` sets the average wheel receptance above ~1.5 kHz and is genuinely
/// uncertain; it is a parameter.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::wheel::MassSpringWheel;
/// let w = MassSpringWheel::default();
/// // far above the wheel-on-spring resonance the spring dominates: |α| ≈ 1/k_w
/// assert!((w.receptance_hz(2000.0).norm() * 1e10 - 1.0).abs() < 0.1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MassSpringWheel {
    mass_kg: f64,
    stiffness_n_per_m: f64,
    damping_n_s_per_m: f64,
    contact_mass_kg: f64,
}

impl MassSpringWheel {
    /// A wheel mass on an undamped spring with a contact mass.
    ///
    /// # Errors
    /// Non-positive or non-finite mass, stiffness or contact mass.
    pub fn new(mass_kg: f64, stiffness_n_per_m: f64, contact_mass_kg: f64) -> Result<Self> {
        Self::with_damping(mass_kg, stiffness_n_per_m, 0.0, contact_mass_kg)
    }

    /// As [`MassSpringWheel::new`] with a viscous damper `damping_n_s_per_m` across the spring.
    ///
    /// # Errors
    /// As [`MassSpringWheel::new`]; negative damping.
    pub fn with_damping(
        mass_kg: f64,
        stiffness_n_per_m: f64,
        damping_n_s_per_m: f64,
        contact_mass_kg: f64,
    ) -> Result<Self> {
        Ok(Self {
            mass_kg: validate::positive("mass_kg", mass_kg)?,
            stiffness_n_per_m: validate::positive("stiffness_n_per_m", stiffness_n_per_m)?,
            damping_n_s_per_m: validate::non_negative("damping_n_s_per_m", damping_n_s_per_m)?,
            contact_mass_kg: validate::positive("contact_mass_kg", contact_mass_kg)?,
        })
    }

    /// The wheel mass `M`, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
    /// The spring stiffness `k_w`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.stiffness_n_per_m
    }
    /// The damper `c_w`, N s/m.
    pub fn damping_n_s_per_m(&self) -> f64 {
        self.damping_n_s_per_m
    }
    /// The contact mass `m`, kg.
    pub fn contact_mass_kg(&self) -> f64 {
        self.contact_mass_kg
    }
}

impl Default for MassSpringWheel {
    /// 600 kg on 1e10 N/m with a 3 kg contact mass, undamped.
    fn default() -> Self {
        Self {
            mass_kg: 600.0,
            stiffness_n_per_m: 1e10,
            damping_n_s_per_m: 0.0,
            contact_mass_kg: 3.0,
        }
    }
}

impl Receptance for MassSpringWheel {
    fn receptance(&self, w: f64) -> Complex64 {
        let k = Complex64::new(self.stiffness_n_per_m, w * self.damping_n_s_per_m);
        let mw2 = self.mass_kg * w * w;
        -1.0 / (k * mw2 / (k - mw2) + self.contact_mass_kg * w * w)
    }
}

impl StateSpaceModel for MassSpringWheel {
    fn state_dim(&self) -> usize {
        4
    }
    fn state_space(&self) -> StateSpace {
        let (k, c, m, mm) = (
            self.stiffness_n_per_m,
            self.damping_n_s_per_m,
            self.contact_mass_kg,
            self.mass_kg,
        );
        StateSpace {
            a: dmatrix![
                0.0, 1.0, 0.0, 0.0;
                -k / m, -c / m, k / m, c / m;
                0.0, 0.0, 0.0, 1.0;
                k / mm, c / mm, -k / mm, -c / mm
            ],
            b: dvector![0.0, 1.0 / m, 0.0, 0.0],
            c: dvector![1.0, 0.0, 0.0, 0.0],
        }
    }
    #[inline]
    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        let spring =
            self.stiffness_n_per_m * (x[2] - x[0]) + self.damping_n_s_per_m * (x[3] - x[1]);
        dx[0] = x[1];
        dx[1] = (spring + u) / self.contact_mass_kg;
        dx[2] = x[3];
        dx[3] = -spring / self.mass_kg;
    }
    #[inline]
    fn output(&self, x: &[f64]) -> f64 {
        x[0]
    }
}

impl WheelModel for MassSpringWheel {
    fn rest_state(&self, x_w: f64, state: &mut [f64]) {
        state.copy_from_slice(&[x_w, 0.0, x_w, 0.0]);
    }
    fn total_mass_kg(&self) -> f64 {
        self.mass_kg + self.contact_mass_kg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    #[test]
    fn state_space_realises_receptance() {
        assert_realises_receptance(&MassSpringWheel::default(), 1e-9);
        let damped = MassSpringWheel::with_damping(600.0, 1e9, 2e4, 3.0).unwrap();
        assert_realises_receptance(&damped, 1e-9);
    }

    /// Mass-on-spring analytic check: the receptance of the contact mass on the spring, with the
    /// wheel mass blocked, would resonate at √(k/m); here the free system's anti-resonance
    /// (zero receptance) sits at the wheel-on-spring frequency √(k/M).
    #[test]
    fn antiresonance_at_wheel_on_spring_frequency() {
        let w = MassSpringWheel::new(600.0, 1e9, 3.0).unwrap();
        let omega = (1e9f64 / 600.0).sqrt();
        assert!(w.receptance(omega * (1.0 + 1e-9)).norm() < 1e-12);
        // and the small-m limit 1/k − 1/(M ω²)
        let small = MassSpringWheel::new(600.0, 1e9, 1e-9).unwrap();
        let om = 2.0 * std::f64::consts::PI * 300.0;
        let lim = 1.0 / 1e9 - 1.0 / (600.0 * om * om);
        assert!((small.receptance(om).re / lim - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(MassSpringWheel::new(0.0, 1e10, 3.0).is_err());
        assert!(MassSpringWheel::new(600.0, -1e10, 3.0).is_err());
        assert!(MassSpringWheel::new(600.0, 1e10, 0.0).is_err());
        assert!(MassSpringWheel::with_damping(600.0, 1e10, -1.0, 3.0).is_err());
    }
}
