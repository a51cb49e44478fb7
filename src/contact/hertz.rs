//! The non-linear Hertzian contact spring (paper eq. 1).

use super::elliptic::{complete_elliptic_e, complete_elliptic_k};
use super::{ContactGeometry, ContactLaw};
use crate::error::{validate, Error, Result};
use std::f64::consts::PI;

/// The elliptical contact patch under a load.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ContactPatch {
    semi_axis_rolling_m: f64,
    semi_axis_lateral_m: f64,
    approach_m: f64,
    peak_pressure_pa: f64,
}

impl ContactPatch {
    /// Semi-axis along the rolling direction, m.
    pub fn semi_axis_rolling_m(&self) -> f64 {
        self.semi_axis_rolling_m
    }
    /// Semi-axis across the rail, m.
    pub fn semi_axis_lateral_m(&self) -> f64 {
        self.semi_axis_lateral_m
    }
    /// Mutual approach (contact compression), m.
    pub fn approach_m(&self) -> f64 {
        self.approach_m
    }
    /// Peak contact pressure `3P / (2π a b)`, Pa.
    pub fn peak_pressure_pa(&self) -> f64 {
        self.peak_pressure_pa
    }
}

/// Elliptical-contact solution per unit load, from the geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Ellipse {
    /// `a / P^{1/3}` for the longer semi-axis, m N^{-1/3}.
    major_per_cbrt_n: f64,
    /// `b/a = √(1 − m)`.
    axis_ratio: f64,
    /// Whether the longer semi-axis lies along the rolling direction.
    major_along_rolling: bool,
}

/// The Hertzian contact spring: `F = C_H d^{3/2}` for `d > 0`, `0` otherwise (paper eq. 1).
///
/// # Model
/// `C_H` depends on the radii of curvature and the materials. [`Hertz::from_geometry`] computes it
/// from Hertz's theory of elliptical contact with the exact complete elliptic integrals: with the
/// relative curvatures `A ≤ B` and `m = e²` solving
/// `B/A = [E(m)/(1−m) − K(m)] / [K(m) − E(m)]`, the semi-axes and approach under load `P` are
/// `a³ = 3P (K−E) / (2π E* m A)`, `b = a √(1−m)`, `δ = 3P K / (2π a E*)`, and `C_H = P / δ^{3/2}`
/// (independent of `P`).
///
/// Linearised about a preload `W` (eq. 2): `d0 = (W/C_H)^{2/3}`, `k_H = (3/2) C_H d0^{1/2}`.
///
/// In a configuration file a Hertz law is `{"hertz_constant_n_per_m1_5": 9.41e10}` or
/// `{"geometry": {…}}` (a [`ContactGeometry`]).
///
/// ```
/// use wheelrail::contact::{ContactGeometry, ContactLaw, Hertz};
/// let h = Hertz::from_geometry(&ContactGeometry::reference())?;
/// assert!((h.hertz_constant() / 9.41e10 - 1.0).abs() < 2e-3); // N/m^1.5
/// let d0 = h.static_compression(100e3)?;
/// assert!((d0 - 104.1e-6).abs() < 0.2e-6);
/// assert_eq!(h.force(-1e-6), 0.0); // loss of contact
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # References
/// K. L. Johnson, *Contact Mechanics*, §4.2; Wu & Thompson, the paper, eqs. 1–2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    c_h: f64,
    geometry: Option<ContactGeometry>,
    ellipse: Option<Ellipse>,
}

impl Hertz {
    /// From a given Hertz constant `C_H`, N/m^{3/2}. The contact patch is then unknown.
    ///
    /// # Errors
    /// A constant outside
    /// [`HERTZ_CONSTANT_N_PER_M1_5`](crate::limits::HERTZ_CONSTANT_N_PER_M1_5).
    pub fn new(hertz_constant_n_per_m1_5: f64) -> Result<Self> {
        validate::in_limits(
            "hertz_constant_n_per_m1_5",
            hertz_constant_n_per_m1_5,
            &crate::limits::HERTZ_CONSTANT_N_PER_M1_5,
        )?;
        Ok(Self {
            c_h: hertz_constant_n_per_m1_5,
            geometry: None,
            ellipse: None,
        })
    }

    /// From the contact geometry and materials (exact elliptical Hertz theory).
    ///
    /// # Errors
    /// A constant that over- or underflows (absurd radii or moduli).
    pub fn from_geometry(g: &ContactGeometry) -> Result<Self> {
        let e_star = g.combined_modulus_pa();
        let (curv_rolling, curv_lateral) = g.relative_curvatures();
        let (a_curv, b_curv, major_along_rolling) = if curv_rolling <= curv_lateral {
            (curv_rolling, curv_lateral, true)
        } else {
            (curv_lateral, curv_rolling, false)
        };
        let ratio = b_curv / a_curv;
        let circular = ratio - 1.0 < 1e-10;
        let m = if circular {
            0.0
        } else {
            solve_eccentricity(ratio)
        };
        // the constants are independent of the load: take P = 1 N
        let (a3, approach_times_a) = if circular {
            // limit m → 0: (K−E)/m → π/4, K → π/2
            (3.0 / (8.0 * e_star * a_curv), 3.0 / (4.0 * e_star))
        } else {
            let (k, e) = (complete_elliptic_k(m), complete_elliptic_e(m));
            (
                3.0 * (k - e) / (2.0 * PI * e_star * m * a_curv),
                3.0 * k / (2.0 * PI * e_star),
            )
        };
        let a = a3.cbrt();
        let c_h = 1.0 / (approach_times_a / a).powf(1.5);
        let range = crate::limits::HERTZ_CONSTANT_N_PER_M1_5;
        if !(range.contains(&c_h) && a.is_finite() && a > 0.0) {
            return Err(Error::param(
                "wheel_rolling_radius_m",
                g.wheel_rolling_radius_m(),
                format!(
                    "with these radii and moduli the Hertz constant is {c_h:e} N/m^1.5, outside [{:e}, {:e}]",
                    range.start(),
                    range.end()
                ),
            ));
        }
        Ok(Self {
            c_h,
            geometry: Some(*g),
            ellipse: Some(Ellipse {
                major_per_cbrt_n: a,
                axis_ratio: (1.0 - m).sqrt(),
                major_along_rolling,
            }),
        })
    }

    /// The Hertz constant `C_H`, N/m^{3/2}.
    pub fn hertz_constant(&self) -> f64 {
        self.c_h
    }

    /// The geometry the law was built from, if any.
    pub fn geometry(&self) -> Option<&ContactGeometry> {
        self.geometry.as_ref()
    }

    /// The linearised contact stiffness `k_H = (3/2) C_H^{2/3} W^{1/3}` at preload `W`, N/m.
    ///
    /// # Errors
    /// As [`ContactLaw::static_compression`].
    pub fn linear_stiffness(&self, preload_n: f64) -> Result<f64> {
        let d0 = self.static_compression(preload_n)?;
        Ok(self.stiffness(d0))
    }

    /// The contact patch at preload `W`.
    ///
    /// # Errors
    /// A preload outside [`PRELOAD_N`](crate::limits::PRELOAD_N), or a law built from `C_H` alone
    /// (no geometry).
    pub fn contact_patch(&self, preload_n: f64) -> Result<ContactPatch> {
        let d0 = self.static_compression(preload_n)?;
        let el = self.ellipse.ok_or_else(|| {
            Error::input(
                "hertz",
                "built from C_H alone; use Hertz::from_geometry for the contact patch",
            )
        })?;
        let major = el.major_per_cbrt_n * preload_n.cbrt();
        let minor = major * el.axis_ratio;
        let (rolling, lateral) = if el.major_along_rolling {
            (major, minor)
        } else {
            (minor, major)
        };
        let patch = ContactPatch {
            semi_axis_rolling_m: rolling,
            semi_axis_lateral_m: lateral,
            approach_m: d0,
            peak_pressure_pa: 3.0 * preload_n / (2.0 * PI * major * minor),
        };
        if [rolling, lateral, patch.peak_pressure_pa]
            .iter()
            .any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(Error::param(
                "preload_n",
                preload_n,
                "gives a contact patch that over- or underflows",
            ));
        }
        Ok(patch)
    }
}

/// Solves `B/A = [E/(1−m) − K]/[K − E]` for `m` in (0, 1) by bisection (the right side grows
/// monotonically from 1 to ∞).
fn solve_eccentricity(ratio: f64) -> f64 {
    let g = |m: f64| {
        let (k, e) = (complete_elliptic_k(m), complete_elliptic_e(m));
        (e / (1.0 - m) - k) / (k - e)
    };
    let (mut lo, mut hi) = (1e-12f64, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-16 {
            break;
        }
    }
    0.5 * (lo + hi)
}

impl ContactLaw for Hertz {
    /// `C_H d^{3/2}` for `d > 0`, 0 for `d ≤ 0`, NaN for a NaN compression.
    #[inline]
    fn force(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            self.c_h * compression_m * compression_m.sqrt()
        } else if compression_m.is_nan() {
            // a NaN input must not read as loss of contact
            f64::NAN
        } else {
            0.0
        }
    }

    #[inline]
    fn stiffness(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            1.5 * self.c_h * compression_m.sqrt()
        } else if compression_m.is_nan() {
            f64::NAN
        } else {
            0.0
        }
    }

    fn static_compression(&self, preload_n: f64) -> Result<f64> {
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let d0 = (preload_n / self.c_h).powf(2.0 / 3.0);
        if !(d0.is_finite()
            && d0 > 0.0
            && self.stiffness(d0).is_finite()
            && self.stiffness(d0) > 0.0)
        {
            return Err(Error::param(
                "preload_n",
                preload_n,
                "gives a static compression that over- or underflows for this Hertz constant",
            ));
        }
        crate::contact::check_static_compression(preload_n, d0)
    }
}

/// The serialised form of a [`Hertz`] law: its constant or its geometry (exactly one).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct HertzSpec {
    /// `C_H`, N/m^{3/2}.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub hertz_constant_n_per_m1_5: Option<f64>,
    /// The geometry and materials.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub geometry: Option<ContactGeometry>,
}

impl TryFrom<HertzSpec> for Hertz {
    type Error = Error;
    fn try_from(s: HertzSpec) -> Result<Self> {
        match (s.hertz_constant_n_per_m1_5, s.geometry) {
            (Some(c), None) => Hertz::new(c),
            (None, Some(g)) => Hertz::from_geometry(&g),
            _ => Err(Error::input(
                "hertz",
                "give exactly one of `hertz_constant_n_per_m1_5` and `geometry`",
            )),
        }
    }
}

impl From<Hertz> for HertzSpec {
    fn from(h: Hertz) -> Self {
        match h.geometry {
            Some(g) => HertzSpec {
                hertz_constant_n_per_m1_5: None,
                geometry: Some(g),
            },
            None => HertzSpec {
                hertz_constant_n_per_m1_5: Some(h.c_h),
                geometry: None,
            },
        }
    }
}

serde_via!(Hertz, HertzSpec);

#[cfg(test)]
mod tests {
    use super::*;

    /// Johnson's elliptical Hertz solution as tabulated for the reference wheel and rail
    /// (W kN, d0 µm, k_H N/m, a mm, b mm), computed independently with scipy's elliptic
    /// integrals.
    const TABLE: [(f64, f64, f64, f64, f64); 7] = [
        (10.0, 22.4, 6.69e8, 3.32, 2.50),
        (15.0, 29.4, 7.66e8, 3.81, 2.86),
        (25.0, 41.3, 9.08e8, 4.51, 3.39),
        (35.0, 51.7, 1.015e9, 5.05, 3.80),
        (50.0, 65.6, 1.143e9, 5.68, 4.28),
        (70.0, 82.1, 1.279e9, 6.36, 4.78),
        (100.0, 104.1, 1.441e9, 7.16, 5.39),
    ];

    #[test]
    fn reference_table_is_reproduced() {
        let h = Hertz::from_geometry(&ContactGeometry::reference()).unwrap();
        assert!(
            (h.hertz_constant() - 9.41e10).abs() < 0.005e10,
            "{}",
            h.hertz_constant()
        );
        for (w_kn, d0_um, k_h, a_mm, b_mm) in TABLE {
            let w = w_kn * 1e3;
            let rel = |x: f64, y: f64| (x / y - 1.0).abs();
            let d0 = h.static_compression(w).unwrap();
            assert!(rel(d0 * 1e6, d0_um) < 3e-3, "d0 at {w_kn} kN: {}", d0 * 1e6);
            assert!(
                rel(h.linear_stiffness(w).unwrap(), k_h) < 3e-3,
                "k_H at {w_kn} kN"
            );
            let p = h.contact_patch(w).unwrap();
            assert!(
                rel(p.semi_axis_rolling_m() * 1e3, a_mm) < 3e-3,
                "a at {w_kn} kN"
            );
            assert!(
                rel(p.semi_axis_lateral_m() * 1e3, b_mm) < 3e-3,
                "b at {w_kn} kN"
            );
            assert!(rel(p.approach_m(), d0) < 1e-12);
        }
    }

    #[test]
    fn other_wheel_radii() {
        for (r, c) in [
            (0.375, 8.92e10),
            (0.42, 9.19e10),
            (0.45, 9.36e10),
            (0.50, 9.63e10),
        ] {
            let g = ContactGeometry::builder()
                .wheel_rolling_radius_m(r)
                .build()
                .unwrap();
            let h = Hertz::from_geometry(&g).unwrap();
            assert!(
                (h.hertz_constant() / c - 1.0).abs() < 1.5e-3,
                "R = {r}: {}",
                h.hertz_constant()
            );
        }
    }

    /// Sphere on a plane (equal curvatures): P = 4 E* a³ / (3R), δ = a²/R.
    #[test]
    fn circular_limit_is_the_sphere_plane_solution() {
        let b = ContactGeometry::builder()
            .wheel_rolling_radius_m(0.3)
            .rail_transverse_radius_m(0.3);
        let g = b.build().unwrap();
        let h = Hertz::from_geometry(&g).unwrap();
        let e_star = g.combined_modulus_pa();
        let (r, p) = (0.3, 50e3);
        let patch = h.contact_patch(p).unwrap();
        let a = (3.0 * p * r / (4.0 * e_star)).cbrt();
        assert!((patch.semi_axis_rolling_m() / a - 1.0).abs() < 1e-9);
        assert!((patch.approach_m() / (a * a / r) - 1.0).abs() < 1e-9);
        // and a nearly circular ellipse joins it continuously
        let g2 = b
            .rail_transverse_radius_m(0.3 * (1.0 - 1e-6))
            .build()
            .unwrap();
        let h2 = Hertz::from_geometry(&g2).unwrap();
        assert!((h2.hertz_constant() / h.hertz_constant() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn force_law_and_errors() {
        let h = Hertz::new(9.41e10).unwrap();
        let d0 = h.static_compression(50e3).unwrap();
        assert!((h.force(d0) / 50e3 - 1.0).abs() < 1e-12);
        let eps = 1e-9;
        let fd = (h.force(d0 + eps) - h.force(d0 - eps)) / (2.0 * eps);
        assert!((h.stiffness(d0) / fd - 1.0).abs() < 1e-6);
        assert_eq!(h.force(0.0), 0.0);
        assert_eq!(h.stiffness(-1e-5), 0.0);
        assert_eq!(h.force(-1e300), 0.0);
        assert_eq!(h.force(f64::NEG_INFINITY), 0.0);
        assert!(h.force(f64::NAN).is_nan() && h.stiffness(f64::NAN).is_nan());
        assert!(h.contact_patch(50e3).is_err());
        assert!(Hertz::new(-1.0).is_err());
        assert!(Hertz::new(f64::NAN).is_err());
        assert!(h.static_compression(0.0).is_err());
        let g = ContactGeometry::builder().wheel_transverse_radius_m(-0.29); // more conformal than the rail crown
        assert!(g.build().is_err());
        assert!(ContactGeometry::builder()
            .wheel_transverse_radius_m(0.0)
            .build()
            .is_err());
        assert!(ContactGeometry::builder()
            .wheel_rolling_radius_m(-0.46)
            .build()
            .is_err());
        // absurd but finite numbers: an error, not an infinite constant
        let tiny = ContactGeometry::builder()
            .wheel_rolling_radius_m(1e-300)
            .rail_transverse_radius_m(1e-300)
            .build();
        if let Ok(g) = tiny {
            if let Ok(h) = Hertz::from_geometry(&g) {
                assert!(h.hertz_constant().is_finite());
            }
        }
    }
}
