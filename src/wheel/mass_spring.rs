use super::WheelModel;
use crate::error::{validate, Error, Result};
use crate::system::{
    states, states_mut, FixedForm, Form, MassSpring, Part, Receptance, StateSpace, StateSpaceModel,
};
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
/// Defaults (typical values, not the paper's, which gives none): `M = 600 kg`, `k_w = 1e10 N/m`,
/// `m = 3 kg`, no damping. `k_w` sets the average wheel receptance above ~1.5 kHz and is genuinely
/// uncertain; it is a parameter.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::wheel::MassSpringWheel;
/// let w = MassSpringWheel::builder().stiffness_n_per_m(1e10).build()?;
/// // far above the wheel-on-spring resonance the spring dominates: |α| ≈ 1/k_w
/// assert!((w.receptance_hz(2000.0).norm() * 1e10 - 1.0).abs() < 0.1);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassSpringWheel {
    p: MassSpringWheelBuilder,
}

/// Builder of a [`MassSpringWheel`] (defaults 600 kg, 1e10 N/m, undamped, 3 kg); also its
/// configuration form, `{"mass_kg": 600, "stiffness_n_per_m": 1e10, "contact_mass_kg": 3,
/// "damping_n_s_per_m": 0}` (damping optional).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MassSpringWheelBuilder {
    mass_kg: f64,
    stiffness_n_per_m: f64,
    contact_mass_kg: f64,
    #[cfg_attr(feature = "serde", serde(default))]
    damping_n_s_per_m: f64,
}

impl Default for MassSpringWheelBuilder {
    fn default() -> Self {
        Self {
            mass_kg: 600.0,
            stiffness_n_per_m: 1e10,
            contact_mass_kg: 3.0,
            damping_n_s_per_m: 0.0,
        }
    }
}

impl MassSpringWheelBuilder {
    setters! {
        /// The wheel mass `M`, kg.
        mass_kg: f64,
        /// The spring stiffness `k_w`, N/m.
        stiffness_n_per_m: f64,
        /// The contact mass `m`, kg.
        contact_mass_kg: f64,
        /// The damper `c_w` across the spring, N s/m.
        damping_n_s_per_m: f64,
    }

    /// Validates the parameters.
    ///
    /// # Errors
    /// A mass, stiffness, contact mass or damping outside its [physical range](crate::limits).
    pub fn build(self) -> Result<MassSpringWheel> {
        use crate::limits::{DAMPING_N_S_PER_M, MASS_KG, STIFFNESS_N_PER_M};
        validate::in_limits("mass_kg", self.mass_kg, &MASS_KG)?;
        validate::in_limits(
            "stiffness_n_per_m",
            self.stiffness_n_per_m,
            &STIFFNESS_N_PER_M,
        )?;
        validate::in_limits("contact_mass_kg", self.contact_mass_kg, &MASS_KG)?;
        validate::in_limits(
            "damping_n_s_per_m",
            self.damping_n_s_per_m,
            &DAMPING_N_S_PER_M,
        )?;
        let w = MassSpringWheel { p: self };
        // the realisation divides by the masses: it must stay finite
        w.state_space().map_err(|_| {
            Error::param(
                "stiffness_n_per_m",
                self.stiffness_n_per_m,
                "with these masses gives a non-finite state matrix",
            )
        })?;
        Ok(w)
    }
}

impl MassSpringWheel {
    /// A builder with the default values.
    pub fn builder() -> MassSpringWheelBuilder {
        MassSpringWheelBuilder::default()
    }

    /// The wheel mass `M`, kg.
    pub fn mass_kg(&self) -> f64 {
        self.p.mass_kg
    }
    /// The spring stiffness `k_w`, N/m.
    pub fn stiffness_n_per_m(&self) -> f64 {
        self.p.stiffness_n_per_m
    }
    /// The damper `c_w`, N s/m.
    pub fn damping_n_s_per_m(&self) -> f64 {
        self.p.damping_n_s_per_m
    }
    /// The contact mass `m`, kg.
    pub fn contact_mass_kg(&self) -> f64 {
        self.p.contact_mass_kg
    }

    /// The equations, the one copy both run loops call.
    #[inline(always)]
    fn kernel(&self) -> MassSpring {
        let p = &self.p;
        MassSpring {
            stiffness: p.stiffness_n_per_m,
            damping: p.damping_n_s_per_m,
            contact_mass: p.contact_mass_kg,
            mass: p.mass_kg,
        }
    }
}

impl Default for MassSpringWheel {
    /// 600 kg on 1e10 N/m with a 3 kg contact mass, undamped.
    fn default() -> Self {
        Self {
            p: MassSpringWheelBuilder::default(),
        }
    }
}

impl Receptance for MassSpringWheel {
    fn receptance(&self, w: f64) -> Complex64 {
        let k = Complex64::new(self.p.stiffness_n_per_m, w * self.p.damping_n_s_per_m);
        let mw2 = self.p.mass_kg * w * w;
        -1.0 / (k * mw2 / (k - mw2) + self.p.contact_mass_kg * w * w)
    }
}

impl StateSpaceModel for MassSpringWheel {
    #[inline]
    fn state_dim(&self) -> usize {
        4
    }
    fn state_space(&self) -> Result<StateSpace> {
        let p = &self.p;
        let (k, c, m, mm) = (
            p.stiffness_n_per_m,
            p.damping_n_s_per_m,
            p.contact_mass_kg,
            p.mass_kg,
        );
        StateSpace::new(
            dmatrix![
                0.0, 1.0, 0.0, 0.0;
                -k / m, -c / m, k / m, c / m;
                0.0, 0.0, 0.0, 1.0;
                k / mm, c / mm, -k / mm, -c / mm
            ],
            dvector![0.0, 1.0 / m, 0.0, 0.0],
            dvector![1.0, 0.0, 0.0, 0.0],
        )
    }
    #[inline(always)]
    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        self.kernel().derivative(states(x), u, states_mut(dx))
    }
    #[inline(always)]
    fn output(&self, x: &[f64]) -> f64 {
        self.kernel().output(states(x))
    }
    fn fixed_form(&self) -> Option<FixedForm> {
        Some(FixedForm(Form::MassSpring(self.kernel())))
    }
}

impl WheelModel for MassSpringWheel {
    fn rest_state(&self, x_w: f64, state: &mut [f64]) {
        state.copy_from_slice(&[x_w, 0.0, x_w, 0.0]);
    }
    fn total_mass_kg(&self) -> f64 {
        self.p.mass_kg + self.p.contact_mass_kg
    }
}

impl TryFrom<MassSpringWheelBuilder> for MassSpringWheel {
    type Error = Error;
    fn try_from(b: MassSpringWheelBuilder) -> Result<Self> {
        b.build()
    }
}

impl From<MassSpringWheel> for MassSpringWheelBuilder {
    fn from(w: MassSpringWheel) -> Self {
        w.p
    }
}

serde_via!(MassSpringWheel, MassSpringWheelBuilder);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    #[test]
    fn state_space_realises_receptance() {
        assert_realises_receptance(&MassSpringWheel::default(), 1e-9);
        let damped = MassSpringWheel::builder()
            .stiffness_n_per_m(1e9)
            .damping_n_s_per_m(2e4)
            .build()
            .unwrap();
        assert_realises_receptance(&damped, 1e-9);
    }

    /// The free system's anti-resonance (zero receptance) sits at the wheel-on-spring frequency
    /// √(k/M); the small-m limit is 1/k − 1/(M ω²).
    #[test]
    fn antiresonance_at_wheel_on_spring_frequency() {
        let w = MassSpringWheel::builder()
            .stiffness_n_per_m(1e9)
            .build()
            .unwrap();
        let omega = (1e9f64 / 600.0).sqrt();
        assert!(w.receptance(omega * (1.0 + 1e-9)).norm() < 1e-12);
        let small = MassSpringWheel::builder()
            .stiffness_n_per_m(1e9)
            .contact_mass_kg(1e-9)
            .build()
            .unwrap();
        let om = 2.0 * std::f64::consts::PI * 300.0;
        let lim = 1.0 / 1e9 - 1.0 / (600.0 * om * om);
        assert!((small.receptance(om).re / lim - 1.0).abs() < 1e-6);
    }

    #[test]
    fn bad_parameters_are_rejected() {
        let b = MassSpringWheel::builder();
        assert_eq!(
            b.mass_kg(0.0).build().unwrap_err().parameter(),
            Some("mass_kg")
        );
        assert!(b.stiffness_n_per_m(-1e10).build().is_err());
        assert!(b.contact_mass_kg(0.0).build().is_err());
        assert!(b.damping_n_s_per_m(-1.0).build().is_err());
        assert!(b.contact_mass_kg(1e-320).build().is_err());
    }
}
