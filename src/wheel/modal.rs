use super::WheelModel;
use crate::error::{validate, Error, Result};
use crate::limits::MAX_MODES;
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// One flexible wheel mode as seen at the contact. Configuration form:
/// `{"frequency_hz": 1350, "damping_ratio": 0.001, "modal_mass_kg": 250}`.
///
/// ```
/// use wheelrail::wheel::WheelMode;
/// let m = WheelMode::builder().frequency_hz(1350.0).damping_ratio(1e-3).modal_mass_kg(250.0).build()?;
/// assert!((m.mode_shape_per_sqrt_kg() - 1.0 / 250f64.sqrt()).abs() < 1e-15);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelMode {
    p: WheelModeBuilder,
}

/// Builder of a [`WheelMode`] (no defaults: every field must be set).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WheelModeBuilder {
    frequency_hz: f64,
    damping_ratio: f64,
    modal_mass_kg: f64,
}

impl Default for WheelModeBuilder {
    /// NaN everywhere: a mode must be given all three values.
    fn default() -> Self {
        Self {
            frequency_hz: f64::NAN,
            damping_ratio: f64::NAN,
            modal_mass_kg: f64::NAN,
        }
    }
}

impl WheelModeBuilder {
    setters! {
        /// Natural frequency, Hz.
        frequency_hz: f64,
        /// Damping ratio ζ (fraction of critical).
        damping_ratio: f64,
        /// Modal mass referred to the contact, `m_n = 1/ψ_n²`, kg.
        modal_mass_kg: f64,
    }

    /// Validates the mode.
    ///
    /// # Errors
    /// A frequency outside [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ), a modal mass outside
    /// [`MASS_KG`](crate::limits::MASS_KG), a damping ratio outside `[0, 1000]`.
    pub fn build(self) -> Result<WheelMode> {
        validate::in_limits(
            "frequency_hz",
            self.frequency_hz,
            &crate::limits::FREQUENCY_HZ,
        )?;
        validate::in_range("damping_ratio", self.damping_ratio, 0.0, 1e3)?;
        validate::in_limits("modal_mass_kg", self.modal_mass_kg, &crate::limits::MASS_KG)?;
        if !(1.0 / self.modal_mass_kg.sqrt()).is_finite() {
            return Err(Error::param(
                "modal_mass_kg",
                self.modal_mass_kg,
                "is too small",
            ));
        }
        Ok(WheelMode { p: self })
    }
}

impl WheelMode {
    /// A builder (all fields required).
    pub fn builder() -> WheelModeBuilder {
        WheelModeBuilder::default()
    }
    /// Natural frequency, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.p.frequency_hz
    }
    /// Damping ratio ζ.
    pub fn damping_ratio(&self) -> f64 {
        self.p.damping_ratio
    }
    /// Modal mass at the contact, kg.
    pub fn modal_mass_kg(&self) -> f64 {
        self.p.modal_mass_kg
    }
    /// Mass-normalised (radial) mode shape at the contact `ψ_n = 1/√m_n`, kg^{-1/2}.
    pub fn mode_shape_per_sqrt_kg(&self) -> f64 {
        1.0 / self.p.modal_mass_kg.sqrt()
    }
}

impl TryFrom<WheelModeBuilder> for WheelMode {
    type Error = Error;
    fn try_from(b: WheelModeBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<WheelMode> for WheelModeBuilder {
    fn from(m: WheelMode) -> Self {
        m.p
    }
}
serde_via!(WheelMode, WheelModeBuilder);

/// Per-mode constants of the hot loop: `(ψ, ω², 2ζω)`, rigid-body mode first.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coefficients {
    psi: f64,
    omega_sq: f64,
    two_zeta_omega: f64,
}

/// A modal wheel: a rigid-body mass plus `N` flexible modes (paper eqs. 6–8).
///
/// # Model
/// ```text
/// α_w(ω) = −1/(M ω²) + Σ_n ψ_n² / (ω_n² − ω² + 2iζ_n ω_n ω)                 (eq. 6)
/// ÿ_n + 2ζ_n ω_n ẏ_n + ω_n² y_n = ψ_n (W − F)                              (eq. 7)
/// x_w = y_0/√M + Σ_n ψ_n y_n                                                (eq. 8)
/// ```
/// States: `[y_0, ẏ_0, y_1, ẏ_1, …]` (rigid-body mode first, `ψ_0 = 1/√M`).
///
/// [`ModalWheel::synthetic_freight`] is a 12-mode set up to 4.9 kHz with typical frequencies
/// and modal masses of a 920 mm freight wheel's radial and one-nodal-circle modes. It is
/// **synthetic**, not finite-element data; give your FE modal table to [`ModalWheel::new`].
/// Configuration form: `{"rigid_mass_kg": 600, "modes": [{…}, …]}`.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::wheel::ModalWheel;
/// let w = ModalWheel::synthetic_freight();
/// assert_eq!(w.modes().len(), 12);
/// // far below the first mode the wheel behaves as its mass
/// let a = w.receptance_hz(10.0);
/// assert!((a.re * 600.0 * (20.0 * std::f64::consts::PI).powi(2) + 1.0).abs() < 1e-3);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ModalWheel {
    rigid_mass_kg: f64,
    modes: Vec<WheelMode>,
    coefficients: Vec<Coefficients>,
}

impl ModalWheel {
    /// From the rigid-body mass (kg) and a modal table.
    ///
    /// # Errors
    /// A rigid mass outside [`MASS_KG`](crate::limits::MASS_KG); more than [`MAX_MODES`] modes.
    pub fn new(rigid_mass_kg: f64, modes: Vec<WheelMode>) -> Result<Self> {
        validate::in_limits("rigid_mass_kg", rigid_mass_kg, &crate::limits::MASS_KG)?;
        crate::limits::check("modes", modes.len(), MAX_MODES, "modes")?;
        let coefficients = std::iter::once(Coefficients {
            psi: 1.0 / rigid_mass_kg.sqrt(),
            omega_sq: 0.0,
            two_zeta_omega: 0.0,
        })
        .chain(modes.iter().map(|m| {
            let w = 2.0 * PI * m.frequency_hz();
            Coefficients {
                psi: m.mode_shape_per_sqrt_kg(),
                omega_sq: w * w,
                two_zeta_omega: 2.0 * m.damping_ratio() * w,
            }
        }))
        .collect::<Vec<_>>();
        if !coefficients[0].psi.is_finite() {
            return Err(Error::param("rigid_mass_kg", rigid_mass_kg, "is too small"));
        }
        Ok(Self {
            rigid_mass_kg,
            modes,
            coefficients,
        })
    }

    /// The synthetic 12-mode wheel: 600 kg rigid mass, modes at 1350 … 4900 Hz with modal
    /// masses 100–400 kg and ζ = 1e-3. Not real FE data.
    pub fn synthetic_freight() -> Self {
        const F: [f64; 12] = [
            1350.0, 1550.0, 1900.0, 2100.0, 2450.0, 2800.0, 3050.0, 3450.0, 3800.0, 4100.0, 4500.0,
            4900.0,
        ];
        const M: [f64; 12] = [
            250.0, 400.0, 150.0, 120.0, 300.0, 100.0, 250.0, 120.0, 200.0, 150.0, 250.0, 180.0,
        ];
        let modes = F
            .iter()
            .zip(M)
            .map(|(f, m)| WheelMode {
                p: WheelModeBuilder {
                    frequency_hz: *f,
                    damping_ratio: 1e-3,
                    modal_mass_kg: m,
                },
            })
            .collect();
        match Self::new(600.0, modes) {
            Ok(w) => w,
            Err(_) => unreachable!("the built-in modal table is valid"),
        }
    }

    /// The rigid-body mass, kg.
    pub fn rigid_mass_kg(&self) -> f64 {
        self.rigid_mass_kg
    }

    /// The flexible modes.
    pub fn modes(&self) -> &[WheelMode] {
        &self.modes
    }
}

impl Receptance for ModalWheel {
    fn receptance(&self, w: f64) -> Complex64 {
        self.coefficients
            .iter()
            .map(|c| c.psi * c.psi / Complex64::new(c.omega_sq - w * w, c.two_zeta_omega * w))
            .sum()
    }
}

impl StateSpaceModel for ModalWheel {
    #[inline]
    fn state_dim(&self) -> usize {
        2 * self.coefficients.len()
    }
    fn state_space(&self) -> Result<StateSpace> {
        let n = self.state_dim();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        for (i, k) in self.coefficients.iter().enumerate() {
            a[(2 * i, 2 * i + 1)] = 1.0;
            a[(2 * i + 1, 2 * i)] = -k.omega_sq;
            a[(2 * i + 1, 2 * i + 1)] = -k.two_zeta_omega;
            b[2 * i + 1] = k.psi;
            c[2 * i] = k.psi;
        }
        StateSpace::new(a, b, c)
    }
    #[inline(always)]
    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        // a slice shorter than the state count panics here instead of being silently truncated
        let n = 2 * self.coefficients.len();
        let (x, dx) = (&x[..n], &mut dx[..n]);
        for ((k, x), dx) in self
            .coefficients
            .iter()
            .zip(x.chunks_exact(2))
            .zip(dx.chunks_exact_mut(2))
        {
            dx[0] = x[1];
            // the input (the contact force, the last value a step computes) enters last
            dx[1] = k.psi * u - (k.omega_sq * x[0] + k.two_zeta_omega * x[1]);
        }
    }
    #[inline(always)]
    fn output(&self, x: &[f64]) -> f64 {
        // four running sums instead of one: the output lies on the step's critical path, and
        // a single sum over n modes is a chain of n dependent additions
        let mut acc = [0.0; 4];
        let x = &x[..2 * self.coefficients.len()];
        let (k4, k_rest) = self.coefficients.as_chunks::<4>();
        let (x8, x_rest) = x.as_chunks::<8>();
        for (k, x) in k4.iter().zip(x8) {
            for i in 0..4 {
                acc[i] += k[i].psi * x[2 * i];
            }
        }
        for (i, (k, x)) in k_rest.iter().zip(x_rest.chunks_exact(2)).enumerate() {
            acc[i] += k.psi * x[0];
        }
        (acc[0] + acc[1]) + (acc[2] + acc[3])
    }
}

impl WheelModel for ModalWheel {
    fn rest_state(&self, x_w: f64, state: &mut [f64]) {
        state.fill(0.0);
        state[0] = x_w * self.rigid_mass_kg.sqrt();
    }
    fn total_mass_kg(&self) -> f64 {
        self.rigid_mass_kg
    }
}

/// The serialised form of a [`ModalWheel`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ModalWheelSpec {
    /// Rigid-body mass, kg.
    pub rigid_mass_kg: f64,
    /// The flexible modes.
    pub modes: Vec<WheelMode>,
}

impl TryFrom<ModalWheelSpec> for ModalWheel {
    type Error = Error;
    fn try_from(s: ModalWheelSpec) -> Result<Self> {
        ModalWheel::new(s.rigid_mass_kg, s.modes)
    }
}
impl From<ModalWheel> for ModalWheelSpec {
    fn from(w: ModalWheel) -> Self {
        ModalWheelSpec {
            rigid_mass_kg: w.rigid_mass_kg,
            modes: w.modes,
        }
    }
}
serde_via!(ModalWheel, ModalWheelSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    fn mode(f: f64, z: f64, m: f64) -> Result<WheelMode> {
        WheelMode::builder()
            .frequency_hz(f)
            .damping_ratio(z)
            .modal_mass_kg(m)
            .build()
    }

    #[test]
    fn state_space_realises_receptance() {
        assert_realises_receptance(&ModalWheel::synthetic_freight(), 1e-9);
    }

    /// A single undamped mode: the receptance vanishes between the rigid-body line and the
    /// mode (anti-resonance where 1/(M ω²) = ψ²/(ω_n² − ω²)) and the mode peaks at ω_n.
    #[test]
    fn single_mode_closed_form() {
        let w = ModalWheel::new(600.0, vec![mode(1000.0, 1e-3, 200.0).unwrap()]).unwrap();
        let wn = 2.0 * PI * 1000.0;
        // anti-resonance: ω² = ω_n² m_n / (M + m_n); with ζ = 1e-3 the real part vanishes there
        // to (2ζω_nω/(ω_n² − ω²))² ≈ 2e-6 of the rigid-body term
        let wa = wn * (200.0f64 / 800.0).sqrt();
        let rigid = 1.0 / (600.0 * wa * wa);
        assert!(w.receptance(wa).re.abs() < 1e-5 * rigid);
        // at resonance the mode term is −iψ²/(2ζω_n²)
        let at = w.receptance(wn);
        assert!((at.im + 1.0 / (200.0 * 2e-3 * wn * wn)).abs() < 1e-9 * at.norm());
        let mut s = vec![1.0; w.state_dim()];
        w.rest_state(1e-4, &mut s);
        assert!((w.output(&s) - 1e-4).abs() < 1e-18);
    }

    #[test]
    fn bad_modes_are_rejected() {
        assert!(mode(1000.0, 1e-3, -1.0).is_err());
        assert!(mode(-1000.0, 1e-3, 100.0).is_err());
        assert!(mode(1000.0, -1e-3, 100.0).is_err());
        assert!(WheelMode::builder().frequency_hz(1000.0).build().is_err());
        assert!(ModalWheel::new(0.0, vec![]).is_err());
        let many = vec![mode(1000.0, 1e-3, 100.0).unwrap(); MAX_MODES + 1];
        assert!(ModalWheel::new(600.0, many).is_err());
    }
}
