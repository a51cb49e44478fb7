//! Kalker's linear creep theory for the lateral contact force.

use crate::contact::{ContactPatch, Hertz};
use crate::error::{validate, Error, Result};
use num_complex::Complex64;

/// Kalker's creep coefficients `C₁₁, C₂₂, C₂₃, C₃₃` of linear rolling-contact theory, for
/// Poisson's ratio 0.25 (Kalker's table, as reproduced in Johnson, *Contact Mechanics*, and in
/// railway-dynamics texts), against the ratio of the semi-axes `g`: the first table for
/// `g = a/b ≤ 1` (`a` along the rolling direction), the second for `g = b/a ≤ 1`.
const G: [f64; 10] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];
// 3.14 is Kalker's tabulated C₂₂ at a/b = 0.6, not π
#[allow(clippy::approx_constant)]
const A_OVER_B: [[f64; 4]; 10] = [
    [3.31, 2.52, 0.473, 8.28],
    [3.37, 2.63, 0.603, 4.27],
    [3.44, 2.75, 0.715, 2.96],
    [3.53, 2.88, 0.823, 2.32],
    [3.62, 3.01, 0.929, 1.93],
    [3.72, 3.14, 1.03, 1.68],
    [3.81, 3.28, 1.14, 1.50],
    [3.91, 3.41, 1.25, 1.37],
    [4.01, 3.54, 1.36, 1.27],
    [4.12, 3.67, 1.47, 1.19],
];
const B_OVER_A: [[f64; 4]; 10] = [
    [11.7, 12.8, 14.6, 0.526],
    [7.78, 8.14, 6.63, 0.601],
    [6.34, 6.40, 4.32, 0.674],
    [5.57, 5.48, 3.24, 0.747],
    [5.10, 4.90, 2.62, 0.819],
    [4.78, 4.50, 2.23, 0.892],
    [4.54, 4.21, 1.95, 0.965],
    [4.36, 3.99, 1.75, 1.04],
    [4.22, 3.81, 1.59, 1.11],
    [4.12, 3.67, 1.47, 1.19],
];

/// Kalker's dimensionless creep coefficients for one contact ellipse (Poisson's ratio 0.25).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCoefficients {
    /// Longitudinal creepage `C₁₁`.
    pub c11: f64,
    /// Lateral creepage `C₂₂`.
    pub c22: f64,
    /// Lateral–spin coupling `C₂₃`.
    pub c23: f64,
    /// Spin `C₃₃`.
    pub c33: f64,
}

impl KalkerCoefficients {
    /// The coefficients for semi-axes `a` (rolling direction) and `b` (lateral), linearly
    /// interpolated in Kalker's table between its nodes `g = 0.1, 0.2 … 1` (`g = a/b` or `b/a`,
    /// whichever is below 1).
    ///
    /// ```
    /// use wheelrail::lateral::KalkerCoefficients;
    /// let c = KalkerCoefficients::for_semi_axes(5e-3, 5e-3)?; // circular contact
    /// assert_eq!(c.c22, 3.67);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// Non-positive or non-finite semi-axes; a ratio of the semi-axes beyond 10 (outside the
    /// table).
    pub fn for_semi_axes(rolling_m: f64, lateral_m: f64) -> Result<Self> {
        validate::positive("rolling_m", rolling_m)?;
        validate::positive("lateral_m", lateral_m)?;
        let (g, table) = if rolling_m <= lateral_m {
            (rolling_m / lateral_m, &A_OVER_B)
        } else {
            (lateral_m / rolling_m, &B_OVER_A)
        };
        if g < G[0] {
            return Err(Error::param(
                "semi-axis ratio",
                1.0 / g,
                "is beyond Kalker's table (at most 10)",
            ));
        }
        let i = G
            .iter()
            .rposition(|&x| x <= g)
            .unwrap_or(0)
            .min(G.len() - 2);
        let t = ((g - G[i]) / (G[i + 1] - G[i])).clamp(0.0, 1.0);
        let c = |k: usize| table[i][k] + t * (table[i + 1][k] - table[i][k]);
        Ok(Self {
            c11: c(0),
            c22: c(1),
            c23: c(2),
            c33: c(3),
        })
    }
}

/// The lateral creep force of a rolling contact: Kalker's linear theory for small creepage,
/// saturating at the friction limit.
///
/// # Model
/// The lateral creepage is the lateral sliding velocity of the wheel over the rail divided by
/// the rolling speed, `ξ = (ẏ_w − ẏ_r)/V`. For small creepage the force on the rail is
/// `F_y = f₂₂ ξ`, a damper of `f₂₂/V` N·s/m between wheel and rail, with Kalker's coefficient
/// `f₂₂ = G a b C₂₂` of the Hertz patch. The semi-axes grow as `N^{1/3}` with the normal force,
/// so `f₂₂(N) = f₂₂(W) (N/W)^{2/3}`: the creep force follows the normal load and vanishes with it
/// when the contact is lost (the paper, §5, after its ref. \[19\]).
///
/// With a friction coefficient `μ` (0.3 by default) the force saturates at `μN` by the
/// Johnson–Vermeulen law: with `ψ = f₂₂|ξ|/(μN)`, `|F_y|/(μN) = ψ − ψ²/3 + ψ³/27` for `ψ < 3`
/// and 1 beyond (continuous with its slope). The linear frequency-domain coupling
/// ([`LateralCoupling`](super::LateralCoupling)) uses the slope at zero, `f₂₂`;
/// [`KalkerCreep::without_saturation`] makes the time domain use it too. Spin and longitudinal
/// creepage are left out, and so is the creep's relaxation (the time the patch takes to build
/// its creep force, about `a/V`): the steady law overestimates the creep force above about
/// `V/(2πa)` — 620 Hz at 100 km/h, 300 Hz at 50 km/h for the 7 mm patch. Kalker's coefficients are taken for Poisson's ratio 0.25 (his table);
/// steel's 0.3 raises `C₂₂` by about 1 %.
///
/// ```
/// use wheelrail::lateral::KalkerCreep;
/// use wheelrail::presets;
/// let creep = KalkerCreep::new(&presets::hertz(), 100e3, 8.1e10)?;
/// // a 7.16 × 5.39 mm patch at 100 kN: f₂₂ = G a b C₂₂ ≈ 1.3e7 N
/// assert!((creep.creep_coefficient_n(100e3) / 1.28e7 - 1.0).abs() < 0.02);
/// assert_eq!(creep.creep_coefficient_n(-1.0), 0.0); // no contact, no creep force
/// // a lateral slip of 1 m/s at 30 m/s saturates: at most μN
/// assert!((creep.creep_force_n(100e3, 1.0, 30.0)? - 0.3 * 100e3).abs() < 1e-6);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KalkerCreep {
    preload_n: f64,
    f22_at_preload_n: f64,
    coefficients: KalkerCoefficients,
    patch: ContactPatch,
    friction: Option<f64>,
}

impl KalkerCreep {
    /// The creep law of a Hertz contact (built from its geometry) at the preload `preload_n`,
    /// with the shear modulus `shear_modulus_pa` of wheel and rail steel and a friction
    /// coefficient of 0.3.
    ///
    /// # Errors
    /// A Hertz law built from `C_H` alone (no patch geometry); a preload outside `(0, 1e8]` N
    /// (that of [`RunSettings`](crate::solver::RunSettings)); a shear
    /// modulus outside [`MODULUS_PA`](crate::limits::MODULUS_PA); a patch beyond Kalker's table.
    pub fn new(hertz: &Hertz, preload_n: f64, shear_modulus_pa: f64) -> Result<Self> {
        validate::in_limits(
            "shear_modulus_pa",
            shear_modulus_pa,
            &crate::limits::MODULUS_PA,
        )?;
        // the run settings' range of preloads
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let patch = hertz.contact_patch(preload_n)?;
        let (a, b) = (patch.semi_axis_rolling_m(), patch.semi_axis_lateral_m());
        // the patch's shape is the Hertz law's geometry
        let coefficients = KalkerCoefficients::for_semi_axes(a, b)
            .map_err(|e| e.renamed("semi-axis ratio", "hertz"))?;
        let f22 = shear_modulus_pa * a * b * coefficients.c22;
        validate::positive("creep coefficient", f22)?;
        Ok(Self {
            preload_n,
            f22_at_preload_n: f22,
            coefficients,
            patch,
            friction: Some(0.3),
        })
    }

    /// The same law saturating at the friction coefficient `friction_coefficient`.
    ///
    /// # Errors
    /// A coefficient outside `(0, 10]`.
    pub fn with_friction_coefficient(mut self, friction_coefficient: f64) -> Result<Self> {
        validate::in_range("friction_coefficient", friction_coefficient, 1e-6, 10.0)?;
        self.friction = Some(friction_coefficient);
        Ok(self)
    }

    /// The same law without saturation: `F_y = f₂₂ ξ` at any creepage.
    #[must_use]
    pub fn without_saturation(mut self) -> Self {
        self.friction = None;
        self
    }

    /// The friction coefficient the force saturates at (`None`: linear at any creepage).
    pub fn friction_coefficient(&self) -> Option<f64> {
        self.friction
    }

    /// The lateral creep force on the rail, N, under the normal force `normal_force_n` for the
    /// wheel's lateral sliding velocity over the rail `sliding_m_per_s` at the rolling speed
    /// `speed_m_per_s` (0 without contact, `N ≤ 0`).
    ///
    /// # Errors
    /// A non-finite normal force or sliding velocity; a speed outside
    /// [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
    pub fn creep_force_n(
        &self,
        normal_force_n: f64,
        sliding_m_per_s: f64,
        speed_m_per_s: f64,
    ) -> Result<f64> {
        validate::finite("normal_force_n", normal_force_n)?;
        validate::finite("sliding_m_per_s", sliding_m_per_s)?;
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let f = self.force_unchecked(normal_force_n, sliding_m_per_s, speed_m_per_s);
        if !f.is_finite() {
            // an unsaturated law under a huge sliding speed, or μN overflowing
            return Err(Error::param(
                "sliding_m_per_s",
                sliding_m_per_s,
                format!("gives a creep force of {f:e} N under {normal_force_n:e} N"),
            ));
        }
        Ok(f)
    }

    /// [`KalkerCreep::creep_force_n`] for checked inputs (the solver's).
    pub(crate) fn force_unchecked(
        &self,
        normal_force_n: f64,
        sliding_m_per_s: f64,
        speed_m_per_s: f64,
    ) -> f64 {
        let linear = self.damping_unchecked(normal_force_n, speed_m_per_s) * sliding_m_per_s;
        match self.friction {
            Some(mu) if linear != 0.0 => {
                let limit = mu * normal_force_n;
                let psi = linear.abs() / limit;
                let x = if psi < 3.0 {
                    psi - psi * psi / 3.0 + psi * psi * psi / 27.0
                } else {
                    1.0
                };
                limit * x * linear.signum()
            }
            _ => linear,
        }
    }

    /// The slope `∂F_y/∂(sliding)` of [`KalkerCreep::creep_force_n`], N·s/m.
    fn creep_slope(&self, normal_force_n: f64, sliding_m_per_s: f64, speed_m_per_s: f64) -> f64 {
        let c = self.damping_unchecked(normal_force_n, speed_m_per_s);
        match self.friction {
            Some(mu) if c > 0.0 => {
                let psi = (c * sliding_m_per_s).abs() / (mu * normal_force_n);
                if psi < 3.0 {
                    c * (1.0 - psi / 3.0).powi(2)
                } else {
                    0.0
                }
            }
            _ => c,
        }
    }

    /// The creep force when the rail's own velocity responds to it: solves
    /// `F = F_creep(N, s₀ − g₁ F)` (`g₁ ≥ 0`, m/(N·s), the rail's direct velocity response), whose
    /// left side minus right side increases with `F`, so the root is unique; Newton's method
    /// safeguarded by bisection on the bracket between 0 and `F_creep(N, s₀)`.
    pub(crate) fn force_with_feedthrough(
        &self,
        normal_force_n: f64,
        free_sliding_m_per_s: f64,
        g1: f64,
        speed_m_per_s: f64,
    ) -> f64 {
        let c = self.damping_unchecked(normal_force_n, speed_m_per_s);
        if !(c > 0.0) {
            return 0.0;
        }
        if self.friction.is_none() {
            // linear in F: solved directly
            return c * free_sliding_m_per_s / (1.0 + c * g1.max(0.0));
        }
        if !(g1 > 0.0) {
            // no feedback from the rail: the law itself
            return self.force_unchecked(normal_force_n, free_sliding_m_per_s, speed_m_per_s);
        }
        let f_at = |f: f64| {
            f - self.force_unchecked(normal_force_n, free_sliding_m_per_s - g1 * f, speed_m_per_s)
        };
        let end = self.force_unchecked(normal_force_n, free_sliding_m_per_s, speed_m_per_s);
        let (mut lo, mut hi) = if end >= 0.0 { (0.0, end) } else { (end, 0.0) };
        // start from the unsaturated solution, inside the bracket
        let mut f = (c * free_sliding_m_per_s / (1.0 + c * g1)).clamp(lo, hi);
        for _ in 0..60 {
            let g = f_at(f);
            if g == 0.0 {
                return f;
            }
            if g > 0.0 {
                hi = f;
            } else {
                lo = f;
            }
            let slope = 1.0
                + g1 * self.creep_slope(
                    normal_force_n,
                    free_sliding_m_per_s - g1 * f,
                    speed_m_per_s,
                );
            let step = g / slope;
            if step.abs() <= 1e-13 * f.abs() {
                return f - step;
            }
            let next = f - step;
            f = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-13 * (lo.abs() + hi.abs()) {
                break;
            }
        }
        f
    }

    /// The preload the law was built at, N.
    pub fn preload_n(&self) -> f64 {
        self.preload_n
    }

    /// The contact patch at the preload.
    pub fn patch(&self) -> &ContactPatch {
        &self.patch
    }

    /// Kalker's coefficients of the patch at the preload.
    pub fn coefficients(&self) -> &KalkerCoefficients {
        &self.coefficients
    }

    /// The lateral creep coefficient `f₂₂` under a normal force `normal_force_n`, N:
    /// `f₂₂(W) (N/W)^{2/3}`, and 0 for `N ≤ 0` (or NaN).
    #[inline]
    pub fn creep_coefficient_n(&self, normal_force_n: f64) -> f64 {
        if normal_force_n > 0.0 {
            let ratio = normal_force_n / self.preload_n;
            if ratio.is_finite() {
                self.f22_at_preload_n * ratio.powf(2.0 / 3.0)
            } else {
                // a subnormal preload: the ratio overflows, its two-thirds power need not
                self.f22_at_preload_n / self.preload_n.powf(2.0 / 3.0)
                    * normal_force_n.powf(2.0 / 3.0)
            }
        } else {
            0.0
        }
    }

    /// The creep damper `f₂₂(N)/V` under a normal force at speed `speed_m_per_s` (the slope of
    /// the force at zero creepage), N·s/m.
    ///
    /// # Errors
    /// A non-finite normal force; a speed outside
    /// [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
    pub fn damping_n_s_per_m(&self, normal_force_n: f64, speed_m_per_s: f64) -> Result<f64> {
        validate::finite("normal_force_n", normal_force_n)?;
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let c = self.damping_unchecked(normal_force_n, speed_m_per_s);
        if c.is_finite() {
            Ok(c)
        } else {
            Err(Error::param(
                "normal_force_n",
                normal_force_n,
                format!("gives a creep damper of {c:e} N s/m"),
            ))
        }
    }

    /// [`KalkerCreep::damping_n_s_per_m`] for checked inputs.
    #[inline]
    pub(crate) fn damping_unchecked(&self, normal_force_n: f64, speed_m_per_s: f64) -> f64 {
        self.creep_coefficient_n(normal_force_n) / speed_m_per_s
    }

    /// The lateral contact receptance at the preload, `V / (iω f₂₂)`, m/N (that of the creep
    /// damper).
    ///
    /// # Errors
    /// A non-positive or non-finite `omega_rad_per_s` or `speed_m_per_s`.
    pub fn receptance(&self, omega_rad_per_s: f64, speed_m_per_s: f64) -> Result<Complex64> {
        validate::positive("omega_rad_per_s", omega_rad_per_s)?;
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let im = -speed_m_per_s / (omega_rad_per_s * self.f22_at_preload_n);
        if !im.is_finite() {
            return Err(Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                format!("gives a creep receptance of {im:e}i m/N"),
            ));
        }
        Ok(Complex64::new(0.0, im))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_nodes_and_symmetry() {
        let c = KalkerCoefficients::for_semi_axes(1.0, 1.0).unwrap();
        assert_eq!((c.c11, c.c22, c.c23, c.c33), (4.12, 3.67, 1.47, 1.19));
        let c = KalkerCoefficients::for_semi_axes(2.0, 1.0).unwrap(); // b/a = 0.5
        assert_eq!(c.c22, 4.90);
        let c = KalkerCoefficients::for_semi_axes(1.0, 2.0).unwrap(); // a/b = 0.5
        assert_eq!(c.c22, 3.01);
        let mid = KalkerCoefficients::for_semi_axes(1.0, 1.0 / 0.55).unwrap();
        assert!((mid.c22 - 0.5 * (A_OVER_B[4][1] + A_OVER_B[5][1])).abs() < 1e-12);
        assert!(KalkerCoefficients::for_semi_axes(1.0, 11.0).is_err());
        assert!(KalkerCoefficients::for_semi_axes(f64::NAN, 1.0).is_err());
        // C₂₂ grows as the patch narrows across the rail
        let mut last = 0.0;
        for g in [1.0, 0.8, 0.5, 0.2, 0.1] {
            let c = KalkerCoefficients::for_semi_axes(1.0, g).unwrap().c22;
            assert!(c > last);
            last = c;
        }
    }

    #[test]
    fn saturation_and_the_implicit_solve() {
        let creep = KalkerCreep::new(&crate::presets::hertz(), 100e3, 8.1e10).unwrap();
        let (n, v) = (80e3, 25.0);
        let c = creep.damping_unchecked(n, v);
        // small creepage: the linear law; the slope at zero is f₂₂/V
        let s = 1e-9;
        assert!((creep.force_unchecked(n, s, v) / (c * s) - 1.0).abs() < 1e-6);
        assert!((creep.creep_slope(n, 0.0, v) - c).abs() < 1e-9 * c);
        // odd, monotone, continuous with its slope at ψ = 3, bounded by μN
        let s3 = 3.0 * 0.3 * n / c;
        let below = creep.force_unchecked(n, s3 * (1.0 - 1e-9), v);
        assert!((below - 0.3 * n).abs() < 1e-6 * n);
        assert!(creep.creep_slope(n, s3 * (1.0 - 1e-6), v) < 1e-9 * c);
        let mut last = f64::NEG_INFINITY;
        for i in -200..=200 {
            let si = s3 * f64::from(i) / 50.0;
            let f = creep.force_unchecked(n, si, v);
            assert!(f >= last && f.abs() <= 0.3 * n * (1.0 + 1e-12));
            assert_eq!(f, -creep.force_unchecked(n, -si, v));
            last = f;
        }
        // the implicit solve satisfies its equation, saturated or not
        for (s0, g1) in [
            (1e-4, 0.0),
            (1e-4, 1e-7),
            (-3e-3, 5e-7),
            (0.2, 2e-6),
            (-1.0, 1e-8),
            (1e-7, 1e-3),
            (-1e-6, 1e-1),
            (3e-7, 1e-5),
            (7.9e-8, 3.4e-5),
        ] {
            let f = creep.force_with_feedthrough(n, s0, g1, v);
            let r = f - creep.force_unchecked(n, s0 - g1 * f, v);
            assert!(
                r.abs() <= 1e-9 * (1.0 + f.abs()),
                "{s0} {g1}: {f} residual {r}"
            );
            let lin = creep
                .without_saturation()
                .force_with_feedthrough(n, s0, g1, v);
            assert!((lin - c * s0 / (1.0 + c * g1)).abs() <= 1e-12 * lin.abs());
            if lin.abs() < 1e-4 * n {
                assert!((f / lin - 1.0).abs() < 1e-3, "{s0} {g1}: {f} vs {lin}");
            }
        }
        assert_eq!(creep.force_with_feedthrough(0.0, 1.0, 1e-7, v), 0.0);
        assert!(creep.with_friction_coefficient(0.0).is_err());
    }
}
