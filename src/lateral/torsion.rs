//! Torsion of a continuously supported rail.

use crate::error::{validate, Result};
use crate::system::Receptance;
use num_complex::Complex64;

/// An infinite rail in St Venant torsion on a continuous rotational support (the rail pads'
/// roll stiffness smeared over the sleeper spacing): the roll receptance at the load, rad/(N·m).
///
/// # Model
/// `−G*J θ'' − ρ I_p ω² θ + k_θ* θ = T δ(x)` with `G* = G(1 + iη)`, `k_θ* = (k_pθ/d)(1 + iη_p)`
/// gives `θ(x) = T e^{−γ|x|} / (2 G*J γ)`, `γ² = (k_θ* − ρ I_p ω²)/(G*J)`, `Re γ ≥ 0`, so
///
/// ```text
/// α_θ = θ(0)/T = 1 / (2 √(G*J (k_θ* − ρ I_p ω²)))
/// ```
///
/// — the form of a string on an elastic bed. Warping and the distortion of the section are left
/// out, which limits the model to the lower kilohertz range. The sleeper's own roll is not
/// modelled (the pads' roll stiffness acts on a blocked sleeper).
///
/// The defaults are estimates for UIC60 (60E1), not data from the paper: `G` = 8.1e10 Pa,
/// torsion constant `J` = 2.1e-6 m⁴ (a thin-wall sum over head, web and foot), polar second
/// moment about the shear centre `I_p` = 4.5e-5 m⁴, `ρ` = 7850 kg/m³, rail loss factor 0.02,
/// pad roll stiffness 6.6e5 N·m/rad per pad (a 3.5e8 N/m pad under a 150 mm foot:
/// `k_p w²/12`) with loss factor 0.25, spacing 0.6 m.
///
/// ```
/// use wheelrail::lateral::TorsionTrack;
/// use wheelrail::system::Receptance;
/// let t = TorsionTrack::builder().build()?;
/// // static: 1/(2√(GJ k_θ))
/// let (gj, k): (f64, f64) = (8.1e10 * 2.1e-6, 6.6e5 / 0.6);
/// let static_rad_per_n_m = 1.0 / (2.0 * (gj * k).sqrt());
/// let r = t.receptance(1e-3);
/// assert!((r.norm() / static_rad_per_n_m - 1.0).abs() < 0.02); // the loss factors shift it
/// assert!(t.receptance(2.0 * std::f64::consts::PI * 1000.0).im < 0.0); // passive
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionTrack {
    p: TorsionTrackBuilder,
}

/// Builder of a [`TorsionTrack`] (defaults: UIC60 estimates on standard pads, see there).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorsionTrackBuilder {
    shear_modulus_pa: f64,
    torsion_constant_m4: f64,
    polar_moment_m4: f64,
    density_kg_per_m3: f64,
    loss_factor: f64,
    pad_roll_stiffness_n_m_per_rad: f64,
    pad_loss_factor: f64,
    spacing_m: f64,
}

impl Default for TorsionTrackBuilder {
    fn default() -> Self {
        Self {
            shear_modulus_pa: 8.1e10,
            torsion_constant_m4: 2.1e-6,
            polar_moment_m4: 4.5e-5,
            density_kg_per_m3: 7850.0,
            loss_factor: 0.02,
            pad_roll_stiffness_n_m_per_rad: 6.6e5,
            pad_loss_factor: 0.25,
            spacing_m: 0.6,
        }
    }
}

impl TorsionTrackBuilder {
    setters! {
        /// Shear modulus of the rail steel, Pa.
        shear_modulus_pa: f64,
        /// St Venant torsion constant of the section, m⁴.
        torsion_constant_m4: f64,
        /// Polar second moment of area about the shear centre, m⁴.
        polar_moment_m4: f64,
        /// Rail density, kg/m³.
        density_kg_per_m3: f64,
        /// Rail loss factor.
        loss_factor: f64,
        /// Roll stiffness of one rail pad, N·m/rad.
        pad_roll_stiffness_n_m_per_rad: f64,
        /// Loss factor of the pad in roll.
        pad_loss_factor: f64,
        /// Sleeper spacing, m.
        spacing_m: f64,
    }

    /// Validates and builds the model.
    ///
    /// # Errors
    /// A modulus outside [`MODULUS_PA`](crate::limits::MODULUS_PA); a non-positive or non-finite
    /// torsion constant, polar moment, density, pad stiffness or spacing (above
    /// [`MAX_SPACING_M`](crate::limits::MAX_SPACING_M)); a loss factor outside
    /// [`LOSS_FACTOR`](crate::limits::LOSS_FACTOR).
    pub fn build(self) -> Result<TorsionTrack> {
        validate::in_limits(
            "shear_modulus_pa",
            self.shear_modulus_pa,
            &crate::limits::MODULUS_PA,
        )?;
        validate::in_range("torsion_constant_m4", self.torsion_constant_m4, 1e-12, 1.0)?;
        validate::in_range("polar_moment_m4", self.polar_moment_m4, 1e-12, 1.0)?;
        validate::in_range("density_kg_per_m3", self.density_kg_per_m3, 1.0, 1e5)?;
        validate::in_limits("loss_factor", self.loss_factor, &crate::limits::LOSS_FACTOR)?;
        validate::in_limits(
            "pad_roll_stiffness_n_m_per_rad",
            self.pad_roll_stiffness_n_m_per_rad,
            &crate::limits::STIFFNESS_N_PER_M,
        )?;
        validate::in_limits(
            "pad_loss_factor",
            self.pad_loss_factor,
            &crate::limits::LOSS_FACTOR,
        )?;
        validate::in_range(
            "spacing_m",
            self.spacing_m,
            1e-3,
            crate::limits::MAX_SPACING_M,
        )?;
        Ok(TorsionTrack { p: self })
    }
}

impl TorsionTrack {
    /// A builder with the defaults.
    pub fn builder() -> TorsionTrackBuilder {
        TorsionTrackBuilder::default()
    }

    /// The parameters.
    pub fn spec(&self) -> &TorsionTrackBuilder {
        &self.p
    }

    /// The complex torsional stiffness `G*J = G(1 + iη) J`, N·m².
    pub fn torsional_stiffness_n_m2(&self) -> Complex64 {
        let p = &self.p;
        Complex64::new(1.0, p.loss_factor) * p.shear_modulus_pa * p.torsion_constant_m4
    }

    /// The complex roll stiffness of the support per unit length `k_θ* = (k_pθ/d)(1 + iη_p)`,
    /// N·m/(rad·m).
    pub fn support_roll_stiffness_per_m(&self) -> Complex64 {
        let p = &self.p;
        Complex64::new(1.0, p.pad_loss_factor) * p.pad_roll_stiffness_n_m_per_rad / p.spacing_m
    }

    /// The rail's roll inertia per unit length `ρ I_p`, kg·m²/m.
    pub fn roll_inertia_kg_m(&self) -> f64 {
        self.p.density_kg_per_m3 * self.p.polar_moment_m4
    }

    /// The roll receptance `α_θ`, rad/(N·m), at `|ω|`.
    pub fn roll_receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        let gj = self.torsional_stiffness_n_m2();
        1.0 / (2.0 * gj * self.wavenumber(omega_rad_per_s))
    }

    /// `γ = √((k_θ* − ρ I_p ω²)/G*J)` with `Re γ ≥ 0` (the principal root): a wave decaying
    /// away from the load, and outgoing once the section's roll inertia dominates.
    fn wavenumber(&self, omega_rad_per_s: f64) -> Complex64 {
        let w = omega_rad_per_s.abs();
        ((self.support_roll_stiffness_per_m() - self.roll_inertia_kg_m() * w * w)
            / self.torsional_stiffness_n_m2())
        .sqrt()
    }

    /// The roll wave's decay rate away from the load, `20 log₁₀(e) Re γ`, dB/m.
    ///
    /// # Errors
    /// A frequency outside [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ) (in rad/s), or NaN.
    pub fn decay_rate_db_per_m(&self, omega_rad_per_s: f64) -> Result<f64> {
        let f = omega_rad_per_s.abs() / (2.0 * std::f64::consts::PI);
        if !(f <= *crate::limits::FREQUENCY_HZ.end()) {
            return Err(crate::Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                "must be finite and at most 2π × 1e9 rad/s",
            ));
        }
        Ok(20.0 * std::f64::consts::LOG10_E * self.wavenumber(omega_rad_per_s).re)
    }
}

impl Receptance for TorsionTrack {
    /// The roll receptance, rad/(N·m) (not m/N).
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        self.roll_receptance(omega_rad_per_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form against the wavenumber integral `(1/π) ∫₀^∞ dξ / (G*J ξ² + b)`, by a
    /// substitution `ξ = tan u` and the midpoint rule.
    #[test]
    fn closed_form_matches_the_wavenumber_integral() {
        let t = TorsionTrack::builder().build().unwrap();
        let p = *t.spec();
        for f in [1.0, 50.0, 300.0, 1000.0, 3000.0] {
            let w = 2.0 * std::f64::consts::PI * f;
            // from the parameters, not the accessors the model uses
            let gj =
                Complex64::new(1.0, p.loss_factor) * p.shear_modulus_pa * p.torsion_constant_m4;
            let b = Complex64::new(1.0, p.pad_loss_factor) * p.pad_roll_stiffness_n_m_per_rad
                / p.spacing_m
                - p.density_kg_per_m3 * p.polar_moment_m4 * w * w;
            // scale ξ by the wavenumber so the integrand is O(1) on [0, π/2)
            let s = (b.norm() / gj.norm()).sqrt();
            let n = 400_000;
            let h = std::f64::consts::FRAC_PI_2 / n as f64;
            let mut sum = Complex64::new(0.0, 0.0);
            for i in 0..n {
                let u = (i as f64 + 0.5) * h;
                let xi = s * u.tan();
                sum += s / u.cos().powi(2) / (gj * xi * xi + b) * h;
            }
            let integral = sum / std::f64::consts::PI;
            let r = t.roll_receptance(w);
            assert!(
                (integral - r).norm() < 1e-5 * r.norm(),
                "{f} Hz: {integral} vs {r}"
            );
            assert!(r.im <= 0.0);
        }
    }
}
