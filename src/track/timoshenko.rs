use super::support::check_finite_receptance;
use super::{propagating_first, Foundation, Rail, WaveguideTrack};
use crate::error::{Error, Result};
use crate::system::Receptance;
use num_complex::Complex64;

/// An infinite Timoshenko rail on a continuous one- or two-layer support.
///
/// # Model
/// With complex moduli `E(1+iη)`, `G(1+iη)` and the foundation stiffness per metre `s(ω)`, free
/// waves `e^{i(ωt − kx)}` satisfy `k⁴ − B k² − C = 0` with
///
/// ```text
/// B = ρω²/E + ρω²/(κG) − s/(κGA)
/// C = (ρAω² − s)/(EI) · (1 − ρIω²/(κGA))
/// ```
///
/// The roots `k_{1,2}` are taken with `Im k < 0`. With `β_j = κGA / (EI k_j² + κGA − ρIω²)`
/// the point receptance under a unit force is
/// `α = −i / (2κGA (β₂ − β₁)) · (β₂/k₁ − β₁/k₂)`, which tends to the Euler–Bernoulli form as
/// `κG → ∞` and to `1/(8EIβ³)` at `ω = 0`. It is checked against the wavenumber integral
/// `α = (1/π) ∫₀^∞ dk / Z(k)` in the tests.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::TimoshenkoTrack;
/// let t = TimoshenkoTrack::standard();
/// let a0 = t.receptance(0.0).norm();
/// assert!((a0 - 7.5e-9).abs() < 0.2e-9); // static, m/N
/// ```
///
/// Configuration form: `{"rail": {…}, "foundation": {…}}` (a [`Rail`] and a [`Foundation`]).
///
/// # References
/// K. F. Graff, *Wave Motion in Elastic Solids*; D. J. Thompson, *Railway Noise and Vibration*,
/// ch. 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimoshenkoTrack {
    rail: Rail,
    foundation: Foundation,
}

impl TimoshenkoTrack {
    /// A rail on a foundation.
    ///
    /// # Errors
    /// Parameters whose combination overflows the receptance (it is checked to be finite from
    /// 0 Hz to 1 MHz).
    pub fn new(rail: Rail, foundation: Foundation) -> Result<Self> {
        let t = Self { rail, foundation };
        check_finite_receptance(&t)?;
        Ok(t)
    }

    /// UIC60 on the standard ballasted support ([`Foundation::standard_ballasted`]).
    pub fn standard() -> Self {
        Self {
            rail: Rail::uic60(),
            foundation: Foundation::standard_ballasted(),
        }
    }

    /// The rail.
    pub fn rail(&self) -> &Rail {
        &self.rail
    }

    /// The foundation.
    pub fn foundation(&self) -> &Foundation {
        &self.foundation
    }

    fn roots(&self, w: f64) -> (Complex64, Complex64, Complex64, Complex64, Complex64) {
        timoshenko_roots(&self.rail, self.foundation.stiffness_per_m(w), w)
    }
}

/// `(k₁, k₂, β₁, β₂, κGA)` of a Timoshenko rail on a foundation of stiffness `s` per metre
/// (N/m², 0 for a free rail) at `w` rad/s, roots with `Im k < 0`.
pub(crate) fn timoshenko_roots(
    r: &Rail,
    s: Complex64,
    w: f64,
) -> (Complex64, Complex64, Complex64, Complex64, Complex64) {
    let damp = Complex64::new(1.0, r.loss_factor());
    let e = r.youngs_modulus_pa() * damp;
    let g = r.shear_modulus_pa() * damp;
    let kga = r.shear_coefficient() * g * r.area_m2();
    let ei = e * r.second_moment_m4();
    let rho = r.density_kg_per_m3();
    let w2 = w * w;
    let b = rho * w2 / e + rho * w2 / (r.shear_coefficient() * g) - s / kga;
    let c = (rho * r.area_m2() * w2 - s) / ei * (1.0 - rho * r.second_moment_m4() * w2 / kga);
    let disc = (b * b + 4.0 * c).sqrt();
    let root = |k2: Complex64| {
        let k = k2.sqrt();
        if k.im > 0.0 {
            -k
        } else {
            k
        }
    };
    // k² solves x² − b x − c = 0: the larger root directly, the smaller from the product
    // −c (the difference b − disc would cancel)
    let big = if (b.conj() * disc).re >= 0.0 {
        0.5 * (b + disc)
    } else {
        0.5 * (b - disc)
    };
    let small = if big.norm() > 0.0 { -c / big } else { big };
    let k1 = root(big);
    let k2 = root(small);
    let beta = |k: Complex64| kga / (ei * k * k + kga - rho * r.second_moment_m4() * w2);
    (k1, k2, beta(k1), beta(k2), kga)
}

impl TimoshenkoTrack {
    /// The transfer receptance: rail displacement at `x_m` along the rail (either side) per unit
    /// force at `x = 0`, m/N; the sum of the two free waves,
    /// `−i/(2κGA(β₂ − β₁)) (β₂ e^{−ik₁|x|}/k₁ − β₁ e^{−ik₂|x|}/k₂)`. At `x = 0` the point
    /// receptance.
    ///
    /// Evaluated with `1/βⱼ = (EI kⱼ² + Q)/κGA`, `Q = κGA − ρIω²`, as
    /// `−i (g(k₁) − g(k₂)) / (2κGA · EI (k₁² − k₂²))` with `g(k) = (EI k² + Q) e^{−ik|x|}/k`: the same
    /// value, without the pole of `β` where `EI k² + Q` vanishes (the `β` form gives ∞/∞ there);
    /// where the two roots nearly coincide, the divided difference is taken from `g′`.
    pub fn transfer_receptance(&self, omega_rad_per_s: f64, x_m: f64) -> Complex64 {
        let (k1, k2, _, _, kga) = self.roots(omega_rad_per_s);
        let (ei, q) = self.ei_q(kga, omega_rad_per_s);
        -Complex64::i() * wave_slope(k1, k2, x_m.abs(), ei, q) / (2.0 * kga * ei * (k1 + k2))
    }

    /// `(EI, Q)` with the loss factor, `Q = κGA − ρIω²`, for the rail's `κGA` at `w` rad/s.
    fn ei_q(&self, kga: Complex64, w: f64) -> (Complex64, Complex64) {
        let r = &self.rail;
        let ei =
            r.youngs_modulus_pa() * Complex64::new(1.0, r.loss_factor()) * r.second_moment_m4();
        (
            ei,
            kga - r.density_kg_per_m3() * r.second_moment_m4() * w * w,
        )
    }
}

/// `(g(k₁) − g(k₂))/(k₁ − k₂)` for `g(k) = (EI k² + Q) e^{−ikx}/k`: directly, or from `g′` at
/// the midpoint when the roots are so close that the difference would cancel (relative error
/// about the squared closeness, at most 1e-10, against a cancellation error of 1e-16 over it).
fn wave_slope(k1: Complex64, k2: Complex64, x: f64, ei: Complex64, q: Complex64) -> Complex64 {
    let i = Complex64::i();
    let g = |k: Complex64| (ei * k * k + q) * (-i * k * x).exp() / k;
    let d = k1 - k2;
    let mean = 0.5 * (k1 + k2);
    let closeness = d.norm() * (1.0 / mean.norm() + x);
    if closeness > 1e-5 {
        (g(k1) - g(k2)) / d
    } else {
        (ei - q / (mean * mean) - i * x * (ei * mean + q / mean)) * (-i * mean * x).exp()
    }
}

impl Receptance for TimoshenkoTrack {
    /// `−i/(2κGA(β₂ − β₁)) (β₂/k₁ − β₁/k₂)`, evaluated in the cancellation-free form
    /// `−i (EI k₁k₂ − Q) / (2κGA · EI (k₁ + k₂) k₁k₂)` with `Q = κGA − ρIω²` (the two are equal
    /// algebraically; the first loses every digit when `β₁ ≈ β₂`).
    fn receptance(&self, w: f64) -> Complex64 {
        let (k1, k2, _, _, kga) = self.roots(w);
        let (ei, q) = self.ei_q(kga, w);
        let p = k1 * k2;
        -Complex64::i() * (ei * p - q) / (2.0 * kga * ei * (k1 + k2) * p)
    }
}

impl WaveguideTrack for TimoshenkoTrack {
    fn wavenumbers(&self, w: f64) -> (Complex64, Complex64) {
        let (k1, k2, ..) = self.roots(w);
        propagating_first(k1, k2)
    }
}

/// The serialised form of a [`TimoshenkoTrack`] or an
/// [`EulerBernoulliTrack`](super::EulerBernoulliTrack).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BeamTrackSpec {
    /// The rail (fields left out take the UIC60 values).
    #[cfg_attr(feature = "serde", serde(default = "Rail::uic60"))]
    pub rail: Rail,
    /// The foundation (left out: the standard ballasted track).
    #[cfg_attr(feature = "serde", serde(default = "Foundation::standard_ballasted"))]
    pub foundation: Foundation,
}

impl TryFrom<BeamTrackSpec> for TimoshenkoTrack {
    type Error = Error;
    fn try_from(s: BeamTrackSpec) -> Result<Self> {
        TimoshenkoTrack::new(s.rail, s.foundation)
    }
}
impl From<TimoshenkoTrack> for BeamTrackSpec {
    fn from(t: TimoshenkoTrack) -> Self {
        BeamTrackSpec {
            rail: t.rail,
            foundation: t.foundation,
        }
    }
}
serde_via!(TimoshenkoTrack, BeamTrackSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{EulerBernoulliTrack, FoundationSpec, SupportLayer};
    use std::f64::consts::PI;

    /// Slow oracle: α = (1/π) ∫₀^∞ dk / Z(k) by dense trapezoidal quadrature plus the tail.
    fn wavenumber_integral(t: &TimoshenkoTrack, w: f64) -> Complex64 {
        let r = t.rail;
        let damp = Complex64::new(1.0, r.loss_factor());
        let kga = r.shear_coefficient() * r.shear_modulus_pa() * damp * r.area_m2();
        let ei = r.youngs_modulus_pa() * damp * r.second_moment_m4();
        let s = t.foundation.stiffness_per_m(w);
        let z = |k: f64| {
            kga * k * k
                - (kga * k) * (kga * k)
                    / (ei * k * k + kga - r.density_kg_per_m3() * r.second_moment_m4() * w * w)
                + s
                - r.density_kg_per_m3() * r.area_m2() * w * w
        };
        let k_max = 400.0;
        let n = 4_000_000;
        let h = k_max / n as f64;
        let mut sum = 0.5 * (1.0 / z(0.0) + 1.0 / z(k_max));
        for i in 1..n {
            sum += 1.0 / z(i as f64 * h);
        }
        (sum * h + 1.0 / (kga * k_max)) / PI
    }

    #[test]
    fn wave_slope_is_continuous_where_the_roots_meet() {
        // the two branches of the divided difference agree across their threshold
        let (ei, q) = (Complex64::new(6.4e6, 6.4e4), Complex64::new(-2.0e8, 1.0e6));
        let k1 = Complex64::new(3.0, -0.5);
        for x in [0.0, 0.3, 2.0] {
            for rel in [1e-4, 1e-5, 1e-6, 1e-7] {
                let k2 = k1 * (1.0 + rel);
                let direct = {
                    let i = Complex64::i();
                    let g = |k: Complex64| (ei * k * k + q) * (-i * k * x).exp() / k;
                    (g(k1) - g(k2)) / (k1 - k2)
                };
                let used = wave_slope(k1, k2, x, ei, q);
                // the direct quotient's own error is ε/rel; the Taylor form's rel²
                let tol = 1e-15 / rel + 10.0 * rel * rel;
                assert!(
                    (used - direct).norm() <= tol * direct.norm(),
                    "x {x}, rel {rel}: {used} vs {direct}"
                );
            }
        }
    }

    #[test]
    fn transfer_receptance_has_no_pole_where_beta_has_one() {
        // outside check, this stop: E 3.1e15 Pa, G 2.1e7 Pa on stiff viscous pads; EI k₂² + Q
        // crosses zero near 112 Hz, where the β form gave ∞/∞ = NaN for every x
        let rail = Rail::builder()
            .youngs_modulus_pa(3.135915685149153e15)
            .shear_modulus_pa(2.111998107299328e7)
            .build()
            .unwrap();
        let pad = SupportLayer::viscous(7.785867879244033e13, 4.471246623302189e9).unwrap();
        let f = Foundation::new(FoundationSpec::OneLayer {
            pad,
            spacing_m: 0.6865461484069207,
        })
        .unwrap();
        let t = TimoshenkoTrack::new(rail, f).unwrap();
        for k in 0..400 {
            let w = 2.0 * std::f64::consts::PI * (100.0 + 0.05 * k as f64);
            let point = t.receptance(w);
            let at0 = t.transfer_receptance(w, 0.0);
            assert!(
                (at0 - point).norm() <= 1e-12 * point.norm(),
                "{w}: {at0} vs {point}"
            );
            // the β form of the two free waves, where it is finite
            let (k1, k2, b1, b2, kga) = t.roots(w);
            let i = Complex64::i();
            let beta_form = |x: f64| {
                -i / (2.0 * kga * (b2 - b1))
                    * (b2 * (-i * k1 * x).exp() / k1 - b1 * (-i * k2 * x).exp() / k2)
            };
            for x in [1e-3, 0.1, 2.8157351809135367, 7.72] {
                let u = t.transfer_receptance(w, x);
                assert!(
                    u.re.is_finite() && u.im.is_finite(),
                    "{w} rad/s, {x} m: {u}"
                );
                let b = beta_form(x);
                if b.re.is_finite() && b.im.is_finite() && b2.norm() < 1e30 {
                    // relative to the value and to the point receptance's scale (a value 18
                    // orders below it carries the roots' rounding in either form)
                    let tol = 1e-6 * b.norm() + 1e-12 * point.norm();
                    assert!((u - b).norm() <= tol, "{w} rad/s, {x} m: {u} vs {b}");
                }
            }
        }
    }

    #[test]
    fn closed_form_matches_wavenumber_integral() {
        let t = TimoshenkoTrack::standard();
        for f in [50.0, 260.0, 550.0, 1000.0, 3000.0, 5000.0] {
            let w = 2.0 * PI * f;
            let a = t.receptance(w);
            let q = wavenumber_integral(&t, w);
            assert!((a - q).norm() < 1e-4 * a.norm(), "{f} Hz: {a} vs {q}");
        }
    }

    /// Landmarks of the standard track, from an independent scipy calculation.
    #[test]
    fn standard_track_landmarks() {
        let t = TimoshenkoTrack::standard();
        let mag = |f: f64| t.receptance_hz(f).norm();
        let scan = |lo: f64, hi: f64, max: bool| {
            let mut best = (lo, mag(lo));
            let mut f = lo;
            while f <= hi {
                let m = mag(f);
                if (max && m > best.1) || (!max && m < best.1) {
                    best = (f, m);
                }
                f *= 1.0005;
            }
            best
        };
        let (f1, m1) = scan(30.0, 150.0, true);
        let (fd, md) = scan(150.0, 400.0, false);
        let (f2, m2) = scan(400.0, 800.0, true);
        let close = |x: f64, y: f64, tol: f64| (x / y - 1.0).abs() < tol;
        assert!(
            close(f1, 76.0, 0.03) && close(m1, 9.1e-9, 0.03),
            "first peak {f1} Hz {m1:e}"
        );
        assert!(
            close(fd, 259.0, 0.02) && close(md, 1.07e-9, 0.03),
            "dip {fd} Hz {md:e}"
        );
        assert!(
            close(f2, 549.0, 0.02) && close(m2, 4.2e-9, 0.03),
            "second peak {f2} Hz {m2:e}"
        );
        assert!(close(t.receptance(0.0).norm(), 7.5e-9, 0.02));
    }

    /// Table of the standard track from an independent scipy calculation: f, |α_T|, phase
    /// (deg), decay rate (dB/m).
    #[test]
    fn standard_track_table() {
        let rows = [
            (100.0, 7.80e-9, -81.0, 5.3),
            (200.0, 1.77e-9, -97.0, 5.7),
            (251.0, 1.08e-9, -66.0, 15.1),
            (316.0, 1.42e-9, -31.0, 20.0),
            (501.0, 3.63e-9, -44.0, 11.9),
            (631.0, 2.95e-9, -103.0, 4.2),
            (1000.0, 8.76e-10, -116.0, 1.32),
            (1585.0, 4.21e-10, -109.0, 0.91),
            (2512.0, 2.40e-10, -100.0, 0.92),
            (5012.0, 1.21e-10, -91.0, 1.42),
        ];
        let t = TimoshenkoTrack::standard();
        for (f, m, ph, dr) in rows {
            let a = t.receptance_hz(f);
            assert!(
                (a.norm() / m - 1.0).abs() < 0.01,
                "{f} Hz |α| {:e}",
                a.norm()
            );
            assert!(
                (a.arg().to_degrees() - ph).abs() < 1.0,
                "{f} Hz phase {}",
                a.arg().to_degrees()
            );
            let d = t.decay_rate_db_per_m(2.0 * PI * f);
            assert!((d / dr - 1.0).abs() < 0.02, "{f} Hz decay {d}");
            assert!(a.im <= 0.0, "passive");
        }
    }

    #[test]
    fn stiff_shear_limit_is_euler_bernoulli() {
        let rail = Rail::builder().shear_modulus_pa(8.1e16).build().unwrap();
        let found = Foundation::new(FoundationSpec::OneLayer {
            pad: SupportLayer::hysteretic(1e8, 0.1).unwrap(),
            spacing_m: 0.6,
        })
        .unwrap();
        let t = TimoshenkoTrack::new(rail, found).unwrap();
        let eb = EulerBernoulliTrack::new(rail, found).unwrap();
        // statically there is no rotary inertia: the limit is exact
        assert!((t.receptance(0.0) - eb.receptance(0.0)).norm() < 1e-6 * eb.receptance(0.0).norm());
        // the remaining difference is rotary inertia, (I/A)k² ≲ 0.3 % up to 100 Hz
        for f in [20.0, 50.0, 100.0] {
            let (a, b) = (t.receptance_hz(f), eb.receptance_hz(f));
            assert!((a - b).norm() < 3e-3 * b.norm(), "{f} Hz");
        }
    }
}

#[cfg(test)]
mod range_tests {
    use super::*;
    use crate::track::{EulerBernoulliTrack, FoundationSpec, SupportLayer};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Tracks drawn across the whole physical ranges (log-uniform, a third of the values at the
    /// range ends) have finite receptances from 1 mHz to 1 GHz.
    #[test]
    fn receptances_are_finite_across_the_physical_ranges() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut pick = |a: f64, b: f64| {
            if rng.random_bool(0.3) {
                if rng.random_bool(0.5) {
                    a
                } else {
                    b
                }
            } else {
                10f64.powf(rng.random_range(a.log10()..=b.log10()))
            }
        };
        let mut checked = 0;
        for _ in 0..400 {
            let rail = Rail::builder()
                .youngs_modulus_pa(pick(1e3, 1e18))
                .shear_modulus_pa(pick(1e3, 1e18))
                .area_m2(pick(1e-8, 10.0))
                .second_moment_m4(pick(1e-16, 10.0))
                .density_kg_per_m3(pick(1.0, 1e5))
                .shear_coefficient(pick(1e-6, 1.0))
                .loss_factor(pick(1e-9, 10.0))
                .build()
                .unwrap();
            let pad = SupportLayer::hysteretic(pick(1e-3, 1e16), pick(1e-9, 10.0)).unwrap();
            let ballast = SupportLayer::viscous(pick(1e-3, 1e16), pick(1e-6, 1e12)).unwrap();
            let spec = FoundationSpec::TwoLayer {
                pad,
                sleeper_mass_kg: pick(1e-9, 1e12),
                ballast,
                spacing_m: pick(1e-3, 1e3),
            };
            let f = Foundation::new(spec).unwrap();
            let t = TimoshenkoTrack::new(rail, f).unwrap();
            let e = EulerBernoulliTrack::new(rail, f).unwrap();
            for i in 0..400 {
                let hz = 1e-3 * 10f64.powf(12.0 * i as f64 / 399.0);
                for a in [t.receptance_hz(hz), e.receptance_hz(hz)] {
                    assert!(
                        a.re.is_finite() && a.im.is_finite(),
                        "{hz} Hz: {a} for {t:?}"
                    );
                }
            }
            checked += 1;
        }
        assert_eq!(checked, 400);
    }
}
