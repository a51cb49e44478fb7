use super::WheelModel;
use crate::error::{validate, Error, Result};
use crate::system::{Receptance, StateSpace, StateSpaceModel};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// One flexible wheel mode as seen at the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WheelMode {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Damping ratio ζ (fraction of critical).
    pub damping_ratio: f64,
    /// Mass-normalised (radial) mode shape at the contact, ψ_n, kg^{-1/2}.
    pub mode_shape_per_sqrt_kg: f64,
}

impl WheelMode {
    /// From the modal mass referred to the contact, `m_n = 1/ψ_n²` (kg).
    ///
    /// # Errors
    /// Non-positive frequency or modal mass, negative damping.
    pub fn from_modal_mass(
        frequency_hz: f64,
        damping_ratio: f64,
        modal_mass_kg: f64,
    ) -> Result<Self> {
        validate::positive("modal_mass_kg", modal_mass_kg)?;
        let m = Self {
            frequency_hz,
            damping_ratio,
            mode_shape_per_sqrt_kg: 1.0 / modal_mass_kg.sqrt(),
        };
        m.validate()?;
        Ok(m)
    }

    fn validate(&self) -> Result<()> {
        validate::positive("frequency_hz", self.frequency_hz)?;
        validate::non_negative("damping_ratio", self.damping_ratio)?;
        validate::finite("mode_shape_per_sqrt_kg", self.mode_shape_per_sqrt_kg)?;
        Ok(())
    }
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
/// **synthetic**, not finite-element data; use [`ModalWheel::new`] with your FE modal table.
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ModalWheel {
    rigid_mass_kg: f64,
    modes: Vec<WheelMode>,
}

impl ModalWheel {
    /// From the rigid-body mass (kg) and a modal table.
    ///
    /// # Errors
    /// Non-positive mass; an invalid mode (its parameter named).
    pub fn new(rigid_mass_kg: f64, modes: Vec<WheelMode>) -> Result<Self> {
        validate::positive("rigid_mass_kg", rigid_mass_kg)?;
        for m in &modes {
            m.validate()?;
        }
        Ok(Self {
            rigid_mass_kg,
            modes,
        })
    }

    /// From rows `(frequency_hz, damping_ratio, modal_mass_kg)`.
    ///
    /// # Errors
    /// As [`ModalWheel::new`] and [`WheelMode::from_modal_mass`].
    pub fn from_table(rigid_mass_kg: f64, rows: &[(f64, f64, f64)]) -> Result<Self> {
        if rows.iter().any(|r| r.2 <= 0.0) {
            let bad = rows.iter().find(|r| r.2 <= 0.0).map_or(0.0, |r| r.2);
            return Err(Error::InvalidParameter {
                name: "modal_mass_kg",
                value: bad,
                reason: "must be positive",
            });
        }
        let modes = rows
            .iter()
            .map(|&(f, z, m)| WheelMode::from_modal_mass(f, z, m))
            .collect::<Result<Vec<_>>>()?;
        Self::new(rigid_mass_kg, modes)
    }

    /// The synthetic 12-mode wheel of REFERENCE §4.3: 600 kg rigid mass, modes at 1350 … 4900 Hz
    /// with modal masses 100–400 kg and ζ = 1e-3. Not real FE data.
    pub fn synthetic_freight() -> Self {
        const F: [f64; 12] = [
            1350.0, 1550.0, 1900.0, 2100.0, 2450.0, 2800.0, 3050.0, 3450.0, 3800.0, 4100.0, 4500.0,
            4900.0,
        ];
        const M: [f64; 12] = [
            250.0, 400.0, 150.0, 120.0, 300.0, 100.0, 250.0, 120.0, 200.0, 150.0, 250.0, 180.0,
        ];
        let rows: Vec<(f64, f64, f64)> = F.iter().zip(M).map(|(f, m)| (*f, 1e-3, m)).collect();
        Self::from_table(600.0, &rows).expect("built-in table is valid")
    }

    /// The rigid-body mass, kg.
    pub fn rigid_mass_kg(&self) -> f64 {
        self.rigid_mass_kg
    }

    /// The flexible modes.
    pub fn modes(&self) -> &[WheelMode] {
        &self.modes
    }

    /// `(ω_n, ζ_n, ψ_n)` of every mode, rigid-body mode first.
    fn modal_triples(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        std::iter::once((0.0, 0.0, 1.0 / self.rigid_mass_kg.sqrt())).chain(self.modes.iter().map(
            |m| {
                (
                    2.0 * PI * m.frequency_hz,
                    m.damping_ratio,
                    m.mode_shape_per_sqrt_kg,
                )
            },
        ))
    }
}

impl Receptance for ModalWheel {
    fn receptance(&self, w: f64) -> Complex64 {
        self.modal_triples()
            .map(|(wn, z, psi)| psi * psi / Complex64::new(wn * wn - w * w, 2.0 * z * wn * w))
            .sum()
    }
}

impl StateSpaceModel for ModalWheel {
    fn state_dim(&self) -> usize {
        2 * (self.modes.len() + 1)
    }
    fn state_space(&self) -> StateSpace {
        let n = self.state_dim();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        for (i, (wn, z, psi)) in self.modal_triples().enumerate() {
            a[(2 * i, 2 * i + 1)] = 1.0;
            a[(2 * i + 1, 2 * i)] = -wn * wn;
            a[(2 * i + 1, 2 * i + 1)] = -2.0 * z * wn;
            b[2 * i + 1] = psi;
            c[2 * i] = psi;
        }
        StateSpace { a, b, c }
    }
    #[inline]
    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        let psi0 = 1.0 / self.rigid_mass_kg.sqrt();
        dx[0] = x[1];
        dx[1] = psi0 * u;
        for (i, m) in self.modes.iter().enumerate() {
            let j = 2 * (i + 1);
            let wn = 2.0 * PI * m.frequency_hz;
            dx[j] = x[j + 1];
            dx[j + 1] = m.mode_shape_per_sqrt_kg * u
                - wn * wn * x[j]
                - 2.0 * m.damping_ratio * wn * x[j + 1];
        }
    }
    #[inline]
    fn output(&self, x: &[f64]) -> f64 {
        let mut y = x[0] / self.rigid_mass_kg.sqrt();
        for (i, m) in self.modes.iter().enumerate() {
            y += m.mode_shape_per_sqrt_kg * x[2 * (i + 1)];
        }
        y
    }
    fn max_rate_rad_per_s(&self) -> f64 {
        self.modes
            .iter()
            .map(|m| 2.0 * PI * m.frequency_hz)
            .fold(0.0, f64::max)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::testing::assert_realises_receptance;

    #[test]
    fn state_space_realises_receptance() {
        assert_realises_receptance(&ModalWheel::synthetic_freight(), 1e-9);
    }

    /// A single undamped mode: the receptance vanishes between the rigid-body line and the
    /// mode (anti-resonance where 1/(M ω²) = ψ²/(ω_n² − ω²)) and the mode peaks at ω_n.
    #[test]
    fn single_mode_closed_form() {
        let w = ModalWheel::from_table(600.0, &[(1000.0, 1e-3, 200.0)]).unwrap();
        let wn = 2.0 * PI * 1000.0;
        // anti-resonance: m_n (ω_n² − ω²) = M ω²  ⇒  ω² = ω_n² m_n / (M + m_n); with ζ = 1e-3 the
        // real part vanishes there to (2ζω_nω/(ω_n² − ω²))² ≈ 2e-6 of the rigid-body term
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
        assert!(ModalWheel::from_table(600.0, &[(1000.0, 1e-3, -1.0)]).is_err());
        assert!(ModalWheel::from_table(600.0, &[(-1000.0, 1e-3, 100.0)]).is_err());
        assert!(ModalWheel::from_table(600.0, &[(1000.0, -1e-3, 100.0)]).is_err());
        assert!(ModalWheel::from_table(0.0, &[]).is_err());
    }
}
