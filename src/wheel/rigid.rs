use super::WheelModel;
use crate::error::{validate, Error, Result};
use crate::system::{
    states, states_mut, FixedForm, Form, Part, Receptance, Rigid, StateSpace, StateSpaceModel,
};
use nalgebra::{dmatrix, dvector};
use num_complex::Complex64;

/// A rigid wheel: a mass `M` (kg), `M ẍ_w = W − F`, `α_w = −1/(M ω²)`.
///
/// The mass is the unsprung mass per wheel, i.e. half a wheelset (default 600 kg: the paper's
/// 30 km/h onset of contact loss for a 2 mm flat at 100 kN points to about this; the paper itself
/// gives no value). Configuration form: `{"mass_kg": 600}`.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::wheel::RigidWheel;
/// let w = RigidWheel::new(600.0)?;
/// let a = w.receptance_hz(100.0);
/// assert!((a.re + 1.0 / (600.0 * (200.0 * std::f64::consts::PI).powi(2))).abs() < 1e-18);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidWheel {
    mass_kg: f64,
    /// `1/M`, 1/kg: the input gain of the realisation, so that the derivative multiplies (a
    /// division's latency sat on the step's critical path) and matches the realisation bit for bit
    inverse_mass: f64,
}

impl RigidWheel {
    /// A wheel of mass `mass_kg`.
    ///
    /// # Errors
    /// A mass outside [`MASS_KG`](crate::limits::MASS_KG).
    pub fn new(mass_kg: f64) -> Result<Self> {
        validate::in_limits("mass_kg", mass_kg, &crate::limits::MASS_KG).map(Self::of_valid_mass)
    }

    /// The wheel of a mass already checked.
    fn of_valid_mass(mass_kg: f64) -> Self {
        Self {
            mass_kg,
            inverse_mass: 1.0 / mass_kg,
        }
    }

    /// The mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// The equations, the one copy both run loops call.
    #[inline(always)]
    fn kernel(&self) -> Rigid {
        Rigid {
            inverse_mass: self.inverse_mass,
        }
    }
}

impl Default for RigidWheel {
    /// The half wheelset of 600 kg.
    fn default() -> Self {
        Self::of_valid_mass(600.0)
    }
}

impl Receptance for RigidWheel {
    fn receptance(&self, w: f64) -> Complex64 {
        Complex64::new(-1.0 / (self.mass_kg * w * w), 0.0)
    }
}

impl StateSpaceModel for RigidWheel {
    #[inline]
    fn state_dim(&self) -> usize {
        2
    }
    fn state_space(&self) -> Result<StateSpace> {
        StateSpace::new(
            dmatrix![0.0, 1.0; 0.0, 0.0],
            dvector![0.0, self.inverse_mass],
            dvector![1.0, 0.0],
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
        Some(FixedForm(Form::Rigid(self.kernel())))
    }
}

impl WheelModel for RigidWheel {
    fn rest_state(&self, x_w: f64, state: &mut [f64]) {
        state[0] = x_w;
        state[1] = 0.0;
    }
    fn total_mass_kg(&self) -> f64 {
        self.mass_kg
    }
}

/// The serialised form of a [`RigidWheel`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RigidWheelSpec {
    /// Mass, kg.
    pub mass_kg: f64,
}

impl TryFrom<RigidWheelSpec> for RigidWheel {
    type Error = Error;
    fn try_from(s: RigidWheelSpec) -> Result<Self> {
        RigidWheel::new(s.mass_kg)
    }
}

impl From<RigidWheel> for RigidWheelSpec {
    fn from(w: RigidWheel) -> Self {
        RigidWheelSpec { mass_kg: w.mass_kg }
    }
}

serde_via!(RigidWheel, RigidWheelSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    #[test]
    fn state_space_realises_receptance() {
        assert_realises_receptance(&RigidWheel::default(), 1e-9);
        assert!(RigidWheel::new(0.0).is_err());
        assert!(RigidWheel::new(-600.0).is_err());
        assert!(RigidWheel::new(f64::NAN).is_err());
    }
}
