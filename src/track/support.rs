//! Rail and support parameters shared by the continuous track models.

use crate::error::{validate, Result};
use num_complex::Complex64;

/// Damping of a support layer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Damping {
    /// Hysteretic: complex stiffness `k (1 + iη)`.
    LossFactor(f64),
    /// Viscous: complex stiffness `k + iωc`, `c` in N s/m.
    Viscous(f64),
}

/// One resilient layer per sleeper (per rail): a stiffness (N/m) and its damping.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SupportLayer {
    /// Stiffness per support point, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping model.
    pub damping: Damping,
}

impl SupportLayer {
    /// A layer with a loss factor.
    pub fn hysteretic(stiffness_n_per_m: f64, loss_factor: f64) -> Self {
        Self {
            stiffness_n_per_m,
            damping: Damping::LossFactor(loss_factor),
        }
    }

    /// A layer with a viscous damper, N s/m.
    pub fn viscous(stiffness_n_per_m: f64, damping_n_s_per_m: f64) -> Self {
        Self {
            stiffness_n_per_m,
            damping: Damping::Viscous(damping_n_s_per_m),
        }
    }

    /// Complex stiffness at `omega`, N/m.
    pub fn complex_stiffness(&self, omega: f64) -> Complex64 {
        match self.damping {
            Damping::LossFactor(eta) => {
                Complex64::new(self.stiffness_n_per_m, self.stiffness_n_per_m * eta)
            }
            Damping::Viscous(c) => Complex64::new(self.stiffness_n_per_m, omega * c),
        }
    }

    fn validate(&self, stiffness: &'static str, damping: &'static str) -> Result<()> {
        validate::positive(stiffness, self.stiffness_n_per_m)?;
        match self.damping {
            Damping::LossFactor(v) | Damping::Viscous(v) => validate::non_negative(damping, v)?,
        };
        Ok(())
    }
}

/// The support under the rail, smeared over the sleeper spacing into a continuous foundation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Foundation {
    /// A single resilient layer (e.g. a slab track's pads, or a Winkler bed).
    OneLayer {
        /// The layer, per support point.
        pad: SupportLayer,
        /// Support spacing, m.
        spacing_m: f64,
    },
    /// Rail pad – sleeper mass – ballast.
    TwoLayer {
        /// Rail pad, per sleeper.
        pad: SupportLayer,
        /// Sleeper mass per rail (half a monobloc sleeper), kg.
        sleeper_mass_kg: f64,
        /// Ballast, per half sleeper.
        ballast: SupportLayer,
        /// Sleeper spacing, m.
        spacing_m: f64,
    },
}

impl Foundation {
    /// The standard ballasted track of REFERENCE §2.5: pad 3.5e8 N/m (η 0.25), half-sleeper
    /// 162 kg, ballast 5e7 N/m (η 1.0), spacing 0.6 m.
    pub fn standard_ballasted() -> Self {
        Foundation::TwoLayer {
            pad: SupportLayer::hysteretic(3.5e8, 0.25),
            sleeper_mass_kg: 162.0,
            ballast: SupportLayer::hysteretic(5e7, 1.0),
            spacing_m: 0.6,
        }
    }

    /// Foundation dynamic stiffness per unit length `s(ω)`, N/m²:
    /// `s = s_p (s_b − m_s' ω²) / (s_p + s_b − m_s' ω²)` for two layers, `s_p` for one.
    pub fn stiffness_per_m(&self, omega: f64) -> Complex64 {
        match *self {
            Foundation::OneLayer { pad, spacing_m } => pad.complex_stiffness(omega) / spacing_m,
            Foundation::TwoLayer {
                pad,
                sleeper_mass_kg,
                ballast,
                spacing_m,
            } => {
                let sp = pad.complex_stiffness(omega) / spacing_m;
                let sb = ballast.complex_stiffness(omega) / spacing_m;
                let ms = sleeper_mass_kg / spacing_m * omega * omega;
                sp * (sb - ms) / (sp + sb - ms)
            }
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        match self {
            Foundation::OneLayer { pad, spacing_m } => {
                pad.validate("pad.stiffness_n_per_m", "pad.damping")?;
                validate::positive("spacing_m", *spacing_m)?;
            }
            Foundation::TwoLayer {
                pad,
                sleeper_mass_kg,
                ballast,
                spacing_m,
            } => {
                pad.validate("pad.stiffness_n_per_m", "pad.damping")?;
                ballast.validate("ballast.stiffness_n_per_m", "ballast.damping")?;
                validate::positive("sleeper_mass_kg", *sleeper_mass_kg)?;
                validate::positive("spacing_m", *spacing_m)?;
            }
        }
        Ok(())
    }
}

/// Rail section and material (vertical bending).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Rail {
    /// Young's modulus, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus, Pa.
    pub shear_modulus_pa: f64,
    /// Density, kg/m³.
    pub density_kg_per_m3: f64,
    /// Cross-section area, m².
    pub area_m2: f64,
    /// Second moment of area for vertical bending, m⁴.
    pub second_moment_m4: f64,
    /// Timoshenko shear coefficient κ.
    pub shear_coefficient: f64,
    /// Loss factor of the rail material η_r.
    pub loss_factor: f64,
}

impl Rail {
    /// UIC60 (60E1) steel rail: E = 2.1e11 Pa, G = 8.1e10 Pa, ρ = 7850 kg/m³, A = 7.69e-3 m²,
    /// I = 3.055e-5 m⁴, κ = 0.4, η = 0.02 (REFERENCE §2.5).
    pub fn uic60() -> Self {
        Self {
            youngs_modulus_pa: 2.1e11,
            shear_modulus_pa: 8.1e10,
            density_kg_per_m3: 7850.0,
            area_m2: 7.69e-3,
            second_moment_m4: 3.055e-5,
            shear_coefficient: 0.4,
            loss_factor: 0.02,
        }
    }

    /// Mass per unit length ρA, kg/m.
    pub fn mass_per_m(&self) -> f64 {
        self.density_kg_per_m3 * self.area_m2
    }

    pub(crate) fn validate(&self) -> Result<()> {
        validate::positive("youngs_modulus_pa", self.youngs_modulus_pa)?;
        validate::positive("shear_modulus_pa", self.shear_modulus_pa)?;
        validate::positive("density_kg_per_m3", self.density_kg_per_m3)?;
        validate::positive("area_m2", self.area_m2)?;
        validate::positive("second_moment_m4", self.second_moment_m4)?;
        validate::positive("shear_coefficient", self.shear_coefficient)?;
        validate::non_negative("loss_factor", self.loss_factor)?;
        Ok(())
    }
}
