//! A wheel in the vertical and lateral directions.

use crate::error::{validate, Error, Result};
use nalgebra::Matrix2;
use num_complex::Complex64;

/// One flexible mode of a [`CoupledWheel`]: its frequency, damping and the mass-normalised
/// mode shape at the contact in the vertical (radial) and lateral (axial) directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledMode {
    frequency_hz: f64,
    damping_ratio: f64,
    shape: [f64; 2],
}

impl CoupledMode {
    /// A mode at `frequency_hz` with damping ratio `damping_ratio` and mass-normalised mode
    /// shape `ψ_z`, `ψ_y` at the contact, 1/√kg (a mode with modal mass `m` referred to the
    /// contact in one direction has `ψ = 1/√m` there).
    ///
    /// # Errors
    /// A frequency outside [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ); a damping ratio
    /// outside `[0, 10]`; a non-finite shape, both shape entries zero, or one above 1 kg^{-1/2}.
    pub fn new(
        frequency_hz: f64,
        damping_ratio: f64,
        shape_vertical_per_sqrt_kg: f64,
        shape_lateral_per_sqrt_kg: f64,
    ) -> Result<Self> {
        validate::in_limits("frequency_hz", frequency_hz, &crate::limits::FREQUENCY_HZ)?;
        validate::in_range("damping_ratio", damping_ratio, 0.0, 10.0)?;
        validate::in_range(
            "shape_vertical_per_sqrt_kg",
            shape_vertical_per_sqrt_kg,
            -1.0,
            1.0,
        )?;
        validate::in_range(
            "shape_lateral_per_sqrt_kg",
            shape_lateral_per_sqrt_kg,
            -1.0,
            1.0,
        )?;
        if shape_vertical_per_sqrt_kg == 0.0 && shape_lateral_per_sqrt_kg == 0.0 {
            return Err(Error::input(
                "shape",
                "a mode with no motion at the contact does not couple",
            ));
        }
        Ok(Self {
            frequency_hz,
            damping_ratio,
            shape: [shape_vertical_per_sqrt_kg, shape_lateral_per_sqrt_kg],
        })
    }
    /// Natural frequency, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_hz
    }
    /// Damping ratio.
    pub fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }
    /// Mode shape at the contact `[ψ_z, ψ_y]`, 1/√kg.
    pub fn shape(&self) -> [f64; 2] {
        self.shape
    }
}

/// A wheel seen at its contact in the vertical and lateral directions: rigid masses in each
/// direction (the unsprung mass of half a wheelset) and flexible modes whose shapes move the
/// contact point both radially and axially.
///
/// # Model
/// ```text
/// A_w(ω) = diag(−1/(M_z ω²), −1/(M_y ω²)) + Σ_n ψ_n ψ_nᵀ / (ω_n² − ω² + 2iζ_n ω_n ω)
/// ```
///
/// with `ψ_n = (ψ_z, ψ_y)`; the modes' cross terms `ψ_z ψ_y` are the wheel's cross receptance
/// (in a real wheel from the web's offset, which makes one-nodal-circle and axial modes move
/// the tread radially). In the time domain each mode is `q̈ + 2ζω_n q̇ + ω_n² q = ψ_z(W − F_z)
/// − ψ_y F_y` and the contact moves by `x + Σ ψ q`.
///
/// ```
/// use wheelrail::lateral::CoupledWheel;
/// let w = CoupledWheel::rigid(600.0, 600.0)?;
/// let a = w.receptance_matrix(100.0);
/// assert!((a[(0, 0)].re * 600.0 * 1e4 + 1.0).abs() < 1e-12);
/// assert_eq!(a[(0, 1)].norm(), 0.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledWheel {
    mass_kg: [f64; 2],
    modes: Vec<CoupledMode>,
}

impl CoupledWheel {
    /// A rigid wheel of vertical mass `vertical_mass_kg` and lateral mass `lateral_mass_kg`.
    ///
    /// # Errors
    /// A mass outside [`MASS_KG`](crate::limits::MASS_KG).
    pub fn rigid(vertical_mass_kg: f64, lateral_mass_kg: f64) -> Result<Self> {
        validate::in_limits(
            "vertical_mass_kg",
            vertical_mass_kg,
            &crate::limits::MASS_KG,
        )?;
        validate::in_limits("lateral_mass_kg", lateral_mass_kg, &crate::limits::MASS_KG)?;
        Ok(Self {
            mass_kg: [vertical_mass_kg, lateral_mass_kg],
            modes: Vec::new(),
        })
    }

    /// The wheel with flexible modes added.
    ///
    /// # Errors
    /// More than [`MAX_MODES`](crate::limits::MAX_MODES) modes.
    pub fn with_modes(mut self, modes: &[CoupledMode]) -> Result<Self> {
        crate::limits::check(
            "modes",
            self.modes.len() + modes.len(),
            crate::limits::MAX_MODES,
            "modes",
        )?;
        self.modes.extend_from_slice(modes);
        Ok(self)
    }

    /// A synthetic freight wheel, *not real data* (the paper gives none): 600 kg vertically and
    /// laterally; the twelve radial-type modes of
    /// [`ModalWheel::synthetic_freight`](crate::wheel::ModalWheel::synthetic_freight), each
    /// moving the contact axially by 0.3 of its radial motion; and four axial (zero-nodal-circle)
    /// modes at 350, 1000, 1800 and 2700 Hz with axial modal masses 80, 60, 50 and 50 kg,
    /// moving the contact radially by 0.1 of their axial motion. All damping ratios 1e-3.
    pub fn synthetic_freight() -> Self {
        let radial = crate::wheel::ModalWheel::synthetic_freight();
        let mut modes: Vec<CoupledMode> = radial
            .modes()
            .iter()
            .filter_map(|m| {
                let psi = 1.0 / m.modal_mass_kg().sqrt();
                CoupledMode::new(m.frequency_hz(), 1e-3, psi, 0.3 * psi).ok()
            })
            .collect();
        for (f, m) in [
            (350.0, 80.0),
            (1000.0, 60.0),
            (1800.0, 50.0),
            (2700.0, 50.0),
        ] {
            let psi = 1.0 / f64::sqrt(m);
            if let Ok(mode) = CoupledMode::new(f, 1e-3, 0.1 * psi, psi) {
                modes.push(mode);
            }
        }
        Self {
            mass_kg: [600.0, 600.0],
            modes,
        }
    }

    /// The rigid masses `[M_z, M_y]`, kg.
    pub fn masses_kg(&self) -> [f64; 2] {
        self.mass_kg
    }

    /// The flexible modes.
    pub fn modes(&self) -> &[CoupledMode] {
        &self.modes
    }

    /// The receptance matrix at the contact (index 0 vertical, 1 lateral), m/N; at `ω = 0` the
    /// rigid masses make it infinite.
    pub fn receptance_matrix(&self, omega_rad_per_s: f64) -> Matrix2<Complex64> {
        let w = omega_rad_per_s.abs();
        let mut a = Matrix2::new(
            Complex64::new(-1.0 / (self.mass_kg[0] * w * w), 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(-1.0 / (self.mass_kg[1] * w * w), 0.0),
        );
        for m in &self.modes {
            let wn = 2.0 * std::f64::consts::PI * m.frequency_hz;
            let d = Complex64::new(wn * wn - w * w, 2.0 * m.damping_ratio * wn * w);
            let [z, y] = m.shape;
            a[(0, 0)] += z * z / d;
            a[(0, 1)] += z * y / d;
            a[(1, 0)] += z * y / d;
            a[(1, 1)] += y * y / d;
        }
        a
    }
}
