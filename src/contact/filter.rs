//! Contact filters: the attenuation of roughness wavelengths comparable with or shorter than the
//! contact patch (paper §6).
//!
//! A filter gives, per one-third-octave *wavelength* band, the band average of `|H(k)|²` in dB
//! (≤ 0), and applies to a [`RoughnessSpectrum`] by adding it to the band levels. Three filters:
//!
//! * [`AnalyticalFilter`] — Remington's form: a uniform average over an elliptical patch of a
//!   roughness whose lateral wavenumbers are spread uniformly up to `|k_y| ≤ α k_x`,
//!   `|H|² = 4/(α'(ka)²) ∫₀^{atan α'} J₁²(ka sec ψ) dψ` with `α' = α b/a` (`a` the semi-axis along
//!   the rail, `b` across); the paper compares `α = 1` and `α = 2`.
//! * [`CnossosFilter`] — the CNOSSOS-EU tables (wheel diameters 920, 680, 360 mm; loads 25, 50,
//!   100 kN), interpolated as documented there.
//! * [`FilterCurve`] — a tabulated filter, e.g. the 2-D mattress filter computed from an
//!   ensemble of roughness profiles ([`Mattress::filter_from_profiles`](super::Mattress::filter_from_profiles)).
//!
//! ```
//! use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
//! // the 920 mm wheel at 100 kN: a = 7.16 mm, b = 5.39 mm
//! let analytical = AnalyticalFilter::new(7.16e-3, 5.39e-3, 1.0)?;
//! let cnossos = CnossosFilter::new(0.92, 100e3)?;
//! // at 80 mm hardly anything, at 5 mm both attenuate strongly; the analytical filter more
//! assert!(analytical.band_attenuation_db(0.08) > -1.0);
//! assert!(analytical.band_attenuation_db(0.005) < cnossos.band_attenuation_db(0.005));
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::contact::ContactPatch;
use crate::error::{validate, Error, Result};
use crate::roughness::RoughnessSpectrum;
use crate::special;
use std::f64::consts::PI;

/// A contact filter in one-third-octave wavelength bands.
pub trait ContactFilter: Send + Sync {
    /// The attenuation of the one-third-octave wavelength band centred on `wavelength_m` (m): the
    /// band average of `|H|²` in dB, ≤ 0 for a physical filter. NaN for a wavelength that is NaN,
    /// zero or negative (outside every band); 0 dB or the longest tabulated value for +∞.
    fn band_attenuation_db(&self, wavelength_m: f64) -> f64;

    /// A short description of the filter, as the outputs that applied it report it (e.g.
    /// `"CNOSSOS-EU, wheel diameter 0.92 m, load 50 kN"`); a filter of the caller's own is
    /// `"a user-defined contact filter"` unless it says otherwise.
    fn describe(&self) -> String {
        "a user-defined contact filter".into()
    }

    /// `roughness` with the filter added to each band level (levels below −300 dB are held at
    /// −300 dB).
    ///
    /// # Errors
    /// A filter value that is not finite.
    fn apply(&self, roughness: &RoughnessSpectrum) -> Result<RoughnessSpectrum> {
        let levels = roughness
            .wavelengths_m()
            .iter()
            .zip(roughness.levels_db())
            .map(|(w, l)| {
                let a = self.band_attenuation_db(*w);
                if a.is_finite() {
                    Ok((l + a).max(-300.0))
                } else {
                    Err(Error::param(
                        "wavelength_m",
                        *w,
                        "the contact filter is not finite there",
                    ))
                }
            })
            .collect::<Result<Vec<_>>>()?;
        RoughnessSpectrum::new(roughness.wavelengths_m().to_vec(), levels)
    }
}

impl<F: ContactFilter + ?Sized> ContactFilter for &F {
    fn band_attenuation_db(&self, wavelength_m: f64) -> f64 {
        (**self).band_attenuation_db(wavelength_m)
    }
    fn describe(&self) -> String {
        (**self).describe()
    }
}

/// Gauss–Legendre nodes and weights on `[−1, 1]`, 8 points.
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

/// The nodes and weights of 8-point Gauss–Legendre on `panels` equal panels of `[a, b]`.
pub(crate) fn gauss_legendre_nodes(
    a: f64,
    b: f64,
    panels: usize,
) -> impl Iterator<Item = (f64, f64)> {
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    (0..panels).flat_map(move |p| {
        let mid = a + (p as f64 + 0.5) * h;
        let half = 0.5 * h;
        GL8.iter()
            .flat_map(move |(x, w)| [(mid - half * x, half * w), (mid + half * x, half * w)])
    })
}

/// `∫_a^b f` by 8-point Gauss–Legendre on `panels` equal panels.
pub(crate) fn gauss_legendre(a: f64, b: f64, panels: usize, f: impl Fn(f64) -> f64) -> f64 {
    let panels = panels.max(1);
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        let half = 0.5 * h;
        for (x, w) in GL8 {
            sum += w * (f(mid - half * x) + f(mid + half * x));
        }
    }
    0.5 * h * sum
}

/// The one-third-octave band around `wavelength_m`: wavenumbers `k = 2π/λ` from
/// `k_c 10^{−1/20}` to `k_c 10^{1/20}`.
fn band_wavenumbers(wavelength_m: f64) -> (f64, f64) {
    let k = 2.0 * PI / wavelength_m;
    (k * 10f64.powf(-0.05), k * 10f64.powf(0.05))
}

/// Above this `ka` the analytical filter's `power` is its asymptote.
const KA_ASYMPTOTIC_POWER: f64 = 400.0;
/// Above this `ka` the band filter is the band average of the asymptote (within 0.02 dB of the
/// exact band average there).
const KA_ASYMPTOTIC: f64 = 2000.0;

/// Remington's analytical contact filter for an elliptical patch.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct AnalyticalFilter {
    a_m: f64,
    alpha_eff: f64,
}

impl AnalyticalFilter {
    /// A patch of semi-axes `semi_axis_rolling_m` (along the rail) and `semi_axis_lateral_m`,
    /// and the lateral-correlation parameter `alpha` (0: roughness fully correlated across the
    /// width; the paper uses 1 and 2).
    ///
    /// # Errors
    /// Semi-axes outside `[1 µm, 1 m]`; `alpha` outside `[0, 100]`.
    pub fn new(semi_axis_rolling_m: f64, semi_axis_lateral_m: f64, alpha: f64) -> Result<Self> {
        validate::in_range("semi_axis_rolling_m", semi_axis_rolling_m, 1e-6, 1.0)?;
        validate::in_range("semi_axis_lateral_m", semi_axis_lateral_m, 1e-6, 1.0)?;
        validate::in_range("alpha", alpha, 0.0, 100.0)?;
        Ok(Self {
            a_m: semi_axis_rolling_m,
            alpha_eff: alpha * semi_axis_lateral_m / semi_axis_rolling_m,
        })
    }

    /// The filter of a Hertzian contact patch.
    ///
    /// # Errors
    /// As [`AnalyticalFilter::new`].
    pub fn from_patch(patch: &ContactPatch, alpha: f64) -> Result<Self> {
        Self::new(
            patch.semi_axis_rolling_m(),
            patch.semi_axis_lateral_m(),
            alpha,
        )
    }

    /// `|H(k)|²` at wavenumber `k_rad_per_m` (`2π/λ`), not band-averaged (it has notches at the
    /// zeros of `J₁` when `α = 0`). Beyond `ka = 400` (λ shorter than about a hundredth of the
    /// patch) the high-wavenumber asymptote `4/(π (ka)³ √(1 + α'²))`, the local average, is
    /// returned instead (within 2 % of the band-averaged exact value there), so that the work
    /// stays bounded.
    pub fn power(&self, k_rad_per_m: f64) -> f64 {
        let ka = k_rad_per_m.abs() * self.a_m;
        let al = self.alpha_eff;
        if ka > KA_ASYMPTOTIC_POWER {
            return 4.0 / (PI * ka.powi(3) * (1.0 + al * al).sqrt());
        }
        if al < 1e-9 || ka < 1e-9 {
            return special::jinc_sq(ka);
        }
        // (1/α') ∫₀^α' jinc²(ka √(1 + t²)) dt, t the lateral wavenumber ratio
        let f = |t: f64| special::jinc_sq(ka * (1.0 + t * t).sqrt());
        lateral_integral(al, ka, 32, f) / al
    }
}

impl ContactFilter for AnalyticalFilter {
    /// The band average of `|H|²` over the band's wavenumbers, computed through the universal
    /// function `G(x) = ∫₀ˣ J₁²(t)/t² dt` (tabulated once, exact derivative): for each lateral
    /// wavenumber ratio `t = tan ψ` the band integral over `k` is a difference of `G`, so only
    /// the smooth lateral integral is left to quadrature. Beyond `ka = 2000` the asymptote
    /// `4/(π (ka)³ √(1 + α'²))`, band-averaged in logarithms (finite at any wavelength).
    fn band_attenuation_db(&self, wavelength_m: f64) -> f64 {
        if wavelength_m.is_nan() {
            return f64::NAN;
        }
        if !(wavelength_m > 0.0) {
            // no band there: a wavelength of zero or below is outside the filter's domain
            return f64::NAN;
        }
        // log10(k0 a) of the lower band edge, finite for every positive wavelength
        let log_ka0 = (2.0 * PI * self.a_m).log10() - wavelength_m.log10() - 0.05;
        if log_ka0 > KA_ASYMPTOTIC.log10() {
            // the band average of the asymptote c (ka)⁻³, c = 4/(π√(1+α'²)), over k0 … g k0
            // with g = 10^0.1: c (k0 a)⁻³ (1 − g⁻²)/(2(g − 1)), in logarithms
            let g = 10f64.powf(0.1);
            let c = 4.0 / (PI * (1.0 + self.alpha_eff * self.alpha_eff).sqrt());
            let factor = c * (1.0 - g.powi(-2)) / (2.0 * (g - 1.0));
            return 10.0 * factor.log10() - 30.0 * log_ka0;
        }
        let (k0, k1) = band_wavenumbers(wavelength_m);
        if !(k0 > 0.0) {
            // an infinite wavelength is not filtered
            return 0.0;
        }
        let (x0, x1) = (k0 * self.a_m, k1 * self.a_m);
        let al = self.alpha_eff;
        let mean = if al < 1e-9 {
            4.0 * g_diff(x0, x1) / (x1 - x0)
        } else {
            // (4/(α'(x1 − x0))) ∫₀^α' ΔG(x0 s, x1 s)/s dt, s = √(1 + t²); where x0 s is beyond
            // the table, ΔG/s = (1/x0² − 1/x1²)/(2π s³) + O((x s)⁻⁴): its integral is
            // t/√(1 + t²) in closed form (the oscillating remainder is below 10⁻³ of it)
            let f = |t: f64| {
                let s = (1.0 + t * t).sqrt();
                g_diff(x0 * s, x1 * s) / s
            };
            let t_cut = if x0 >= G_END {
                0.0
            } else {
                ((G_END / x0).powi(2) - 1.0).sqrt()
            };
            let near = if t_cut > 0.0 {
                lateral_integral(al.min(t_cut), x1, 8, f)
            } else {
                0.0
            };
            let tail = if al > t_cut {
                let h = |t: f64| t / (1.0 + t * t).sqrt();
                (1.0 / (x0 * x0) - 1.0 / (x1 * x1)) / (2.0 * PI) * (h(al) - h(t_cut))
            } else {
                0.0
            };
            4.0 * (near + tail) / (al * (x1 - x0))
        };
        // a band average of |H|² ≤ 1 (rounding can put it a hair above)
        10.0 * mean.min(1.0).log10()
    }
    fn describe(&self) -> String {
        format!(
            "analytical (Remington), patch semi-axis {:.3} mm along the rail, effective α' = {:.3}",
            1e3 * self.a_m,
            self.alpha_eff
        )
    }
}

/// `∫₀^top f(t) dt` for the lateral average: panels on `[0, min(top, 1)]` resolving the
/// oscillation at argument `x √(1 + t²)`, then geometric panels (ratio 1.2) up to `top`, each
/// split so that the argument advances by at most π, at most `cap` times (the oscillation
/// left unresolved beyond is of the Bessel tail, small and averaging out).
fn lateral_integral(top: f64, x: f64, cap: usize, f: impl Fn(f64) -> f64) -> f64 {
    let first = top.min(1.0);
    let n1 = ((x * first / PI).ceil() as usize).clamp(4, 8 * cap);
    let mut sum = gauss_legendre(0.0, first, n1, &f);
    let mut a = first;
    while a < top {
        let b = (a * 1.2).min(top);
        // the argument advances by x (√(1+b²) − √(1+a²)) ≤ x (b − a)
        let n = ((x * (b - a) / PI).ceil() as usize).clamp(1, cap);
        sum += gauss_legendre(a, b, n, &f);
        a = b;
    }
    sum
}

/// Spacing of the tabulated `G`.
const G_STEP: f64 = 0.05;
/// End of the tabulated `G`; beyond, its asymptotic expansion.
const G_END: f64 = 1000.0;

/// `G'(x) = J₁²(x)/x²`, with its limit ¼ at 0.
fn g_prime(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        0.25
    } else {
        let j = special::j1(x) / x;
        j * j
    }
}

/// `G` and `G'` at the grid points `i · G_STEP`, by 8-point Gauss–Legendre per cell (computed
/// once).
fn g_table() -> &'static [(f64, f64)] {
    static TABLE: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let n = (G_END / G_STEP).round() as usize;
        let mut t = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        t.push((0.0, g_prime(0.0)));
        for i in 0..n {
            let a = i as f64 * G_STEP;
            acc += gauss_legendre(a, a + G_STEP, 1, g_prime);
            t.push((acc, g_prime(a + G_STEP)));
        }
        t
    })
}

/// The oscillating asymptotic part of `G` beyond `G_END`: `G(x) = G∞ + a(x) + O(x⁻⁴)` with
/// `a(x) = −1/(2πx²) + cos(2x)/(2πx³)` (from `J₁²(t) ≈ (1 − sin 2t)/(πt)`).
fn g_asymptotic(x: f64) -> f64 {
    (-1.0 / (x * x) + (2.0 * x).cos() / (x * x * x)) / (2.0 * PI)
}

/// `G(x)` for `0 ≤ x ≤ G_END`, by cubic Hermite interpolation with the exact derivative.
fn g_tabulated(x: f64) -> f64 {
    let t = g_table();
    let pos = x / G_STEP;
    let i = (pos.floor() as usize).min(t.len() - 2);
    let u = pos - i as f64;
    let ((ga, pa), (gb, pb)) = (t[i], t[i + 1]);
    let (da, db) = (pa * G_STEP, pb * G_STEP);
    let (u2, u3) = (u * u, u * u * u);
    ga * (2.0 * u3 - 3.0 * u2 + 1.0)
        + da * (u3 - 2.0 * u2 + u)
        + gb * (-2.0 * u3 + 3.0 * u2)
        + db * (u3 - u2)
}

/// `G(xb) − G(xa)` for `0 ≤ xa ≤ xb`, without cancellation beyond the table.
fn g_diff(xa: f64, xb: f64) -> f64 {
    if xa >= G_END {
        g_asymptotic(xb) - g_asymptotic(xa)
    } else if xb > G_END {
        g_tabulated(G_END) - g_tabulated(xa) + g_asymptotic(xb) - g_asymptotic(G_END)
    } else {
        g_tabulated(xb) - g_tabulated(xa)
    }
}

/// Nominal wavelengths of the CNOSSOS-EU contact filter tables, mm (35 bands).
const CNOSSOS_WAVELENGTHS_MM: [f64; 35] = [
    2000.0, 1600.0, 1250.0, 1000.0, 800.0, 630.0, 500.0, 400.0, 315.0, 250.0, 200.0, 160.0, 125.0,
    100.0, 80.0, 63.0, 50.0, 40.0, 31.5, 25.0, 20.0, 16.0, 12.5, 10.0, 8.0, 6.3, 5.0, 4.0, 3.15,
    2.5, 2.0, 1.6, 1.25, 1.0, 0.8,
];

/// CNOSSOS-EU (Directive 2015/996, as tabulated in the IMAGINE/NoiseModelling railway data)
/// contact filter, dB, on [`CNOSSOS_WAVELENGTHS_MM`].
const CNOSSOS_360_50: [f64; 35] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.2, -0.3, -0.6,
    -1.0, -1.8, -3.2, -5.4, -8.7, -12.2, -16.7, -17.7, -17.8, -20.7, -22.1, -22.8, -24.0, -24.5,
    -24.7, -27.0, -27.8,
];
const CNOSSOS_680_50: [f64; 35] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.2, -0.3, -0.7, -1.2,
    -2.0, -4.1, -6.0, -9.2, -13.8, -17.2, -17.7, -18.6, -21.5, -22.3, -23.1, -24.4, -24.5, -25.0,
    -28.0, -28.8, -29.6,
];
const CNOSSOS_920_25: [f64; 35] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.3, -0.5, -1.1,
    -1.8, -3.3, -5.3, -7.9, -12.8, -16.8, -17.7, -18.2, -20.5, -22.0, -22.8, -24.2, -24.5, -25.0,
    -27.4, -28.2, -29.0,
];
const CNOSSOS_920_50: [f64; 35] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.1, -0.3, -0.6, -1.1, -1.3,
    -3.5, -5.3, -8.0, -12.0, -16.8, -17.7, -18.0, -21.5, -21.8, -22.8, -24.0, -24.5, -25.0, -27.3,
    -28.1, -28.9, -29.7,
];
const CNOSSOS_920_100: [f64; 35] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, -0.2, -0.3, -0.6, -1.0, -1.8,
    -3.2, -5.4, -8.7, -12.2, -16.7, -17.7, -17.8, -20.7, -22.1, -22.8, -24.0, -24.5, -24.7, -27.0,
    -27.8, -28.6, -29.4, -30.2,
];

/// The CNOSSOS-EU contact filter for a wheel diameter and load.
///
/// The tables exist for 920 mm at 25, 50 and 100 kN and for 360, 680 and 920 mm at 50 kN. Other
/// combinations are interpolated: linearly in `log W` along the 920 mm tables, plus the
/// difference the diameter makes at 50 kN, interpolated linearly in the diameter:
/// `A(D, W) = A₉₂₀(W) + [A_D(50 kN) − A₉₂₀(50 kN)]`, and never above 0 dB (where a load table
/// is 0 dB and the diameter correction is not, the sum would be a few thousandths of a dB above
/// 0: a contact filter does not amplify). Between the band centres the filter is
/// interpolated linearly in `log λ`; wavelengths longer than 2 m are not filtered, shorter than
/// 0.8 mm keep the last tabulated value.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CnossosFilter {
    diameter_m: f64,
    load_n: f64,
    #[cfg_attr(feature = "serde", serde(serialize_with = "as_slice"))]
    table_db: [f64; 35],
}

#[cfg(feature = "serde")]
fn as_slice<S: serde::Serializer>(v: &[f64; 35], s: S) -> std::result::Result<S::Ok, S::Error> {
    serde::Serialize::serialize(&v[..], s)
}

impl CnossosFilter {
    /// The filter for a wheel of `wheel_diameter_m` under `load_n`.
    ///
    /// # Errors
    /// A diameter outside the tables' 0.36 – 0.92 m or a load outside 25 – 100 kN (the tables do
    /// not say how to extrapolate).
    pub fn new(wheel_diameter_m: f64, load_n: f64) -> Result<Self> {
        validate::in_range("wheel_diameter_m", wheel_diameter_m, 0.36, 0.92)?;
        validate::in_range("load_n", load_n, 25e3, 100e3)?;
        let lerp = |a: &[f64; 35], b: &[f64; 35], t: f64| -> [f64; 35] {
            std::array::from_fn(|i| a[i] + t * (b[i] - a[i]))
        };
        let along_load = if load_n <= 50e3 {
            lerp(&CNOSSOS_920_25, &CNOSSOS_920_50, (load_n / 25e3).log2())
        } else {
            lerp(&CNOSSOS_920_50, &CNOSSOS_920_100, (load_n / 50e3).log2())
        };
        let along_diameter = if wheel_diameter_m <= 0.68 {
            lerp(
                &CNOSSOS_360_50,
                &CNOSSOS_680_50,
                (wheel_diameter_m - 0.36) / 0.32,
            )
        } else {
            lerp(
                &CNOSSOS_680_50,
                &CNOSSOS_920_50,
                (wheel_diameter_m - 0.68) / 0.24,
            )
        };
        // the additive interpolation can give a few thousandths of a dB above 0 where a load
        // table is 0 and the diameter correction is not; the filter of a patch of finite size
        // never amplifies, so those are 0 dB (the tabulated combinations are all ≤ 0 and stay
        // exactly as tabulated)
        let table_db = std::array::from_fn(|i| {
            (along_load[i] + along_diameter[i] - CNOSSOS_920_50[i]).min(0.0)
        });
        Ok(Self {
            diameter_m: wheel_diameter_m,
            load_n,
            table_db,
        })
    }

    /// The wheel diameter, m.
    pub fn wheel_diameter_m(&self) -> f64 {
        self.diameter_m
    }
    /// The load, N.
    pub fn load_n(&self) -> f64 {
        self.load_n
    }
    /// The table this filter uses: `(nominal wavelength in mm, dB)` for the 35 bands.
    pub fn table(&self) -> impl ExactSizeIterator<Item = (f64, f64)> + '_ {
        CNOSSOS_WAVELENGTHS_MM
            .iter()
            .copied()
            .zip(self.table_db.iter().copied())
    }
}

impl ContactFilter for CnossosFilter {
    fn band_attenuation_db(&self, wavelength_m: f64) -> f64 {
        if !(wavelength_m > 0.0) {
            // NaN, or no band there
            return f64::NAN;
        }
        // band index x of λ = 10^(−x/10) m: 2 m is x = −3, 0.8 mm is x = 31
        let x = -10.0 * wavelength_m.log10();
        let pos = x + 3.0;
        if !(pos > 0.0) {
            return if pos.is_nan() { f64::NAN } else { 0.0 };
        }
        if pos >= 34.0 {
            return self.table_db[34];
        }
        let i = pos.floor() as usize;
        let t = pos - i as f64;
        self.table_db[i] + t * (self.table_db[i + 1] - self.table_db[i])
    }
    fn describe(&self) -> String {
        format!(
            "CNOSSOS-EU, wheel diameter {:.3} m, load {:.1} kN",
            self.diameter_m,
            1e-3 * self.load_n
        )
    }
}

/// A tabulated contact filter: attenuations (dB) at band-centre wavelengths, interpolated
/// linearly in `log λ` and held constant beyond the ends.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FilterCurve {
    wavelengths_m: Vec<f64>,
    attenuation_db: Vec<f64>,
}

impl FilterCurve {
    /// From wavelengths (m, distinct, any order) and attenuations (dB).
    ///
    /// # Errors
    /// Empty, non-finite or mismatched inputs; non-positive or repeated wavelengths; more than
    /// [`MAX_SPECTRUM_ENTRIES`](crate::limits::MAX_SPECTRUM_ENTRIES) entries; attenuations
    /// beyond ±400 dB.
    pub fn new(wavelengths_m: Vec<f64>, attenuation_db: Vec<f64>) -> Result<Self> {
        validate::finite_slice("wavelengths_m", &wavelengths_m)?;
        validate::finite_slice("attenuation_db", &attenuation_db)?;
        validate::same_len("attenuation_db", attenuation_db.len(), wavelengths_m.len())?;
        validate::max_len(
            "wavelengths_m",
            wavelengths_m.len(),
            crate::limits::MAX_SPECTRUM_ENTRIES,
            "entries",
        )?;
        for (i, (w, a)) in wavelengths_m.iter().zip(&attenuation_db).enumerate() {
            validate::in_range(&format!("wavelengths_m[{i}]"), *w, 1e-9, 1e6)?;
            validate::in_range(&format!("attenuation_db[{i}]"), *a, -400.0, 400.0)?;
        }
        let mut pairs: Vec<(f64, f64)> = wavelengths_m.into_iter().zip(attenuation_db).collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        if let Some(w) = pairs.windows(2).find(|w| w[0].0.total_cmp(&w[1].0).is_eq()) {
            return Err(Error::param("wavelengths_m", w[0].0, "appears twice"));
        }
        Ok(Self {
            wavelengths_m: pairs.iter().map(|p| p.0).collect(),
            attenuation_db: pairs.iter().map(|p| p.1).collect(),
        })
    }

    /// Band-centre wavelengths, m, decreasing.
    pub fn wavelengths_m(&self) -> &[f64] {
        &self.wavelengths_m
    }
    /// Attenuations, dB.
    pub fn attenuation_db(&self) -> &[f64] {
        &self.attenuation_db
    }
}

impl ContactFilter for FilterCurve {
    fn band_attenuation_db(&self, wavelength_m: f64) -> f64 {
        let w = &self.wavelengths_m;
        let a = &self.attenuation_db;
        let n = w.len();
        if !(wavelength_m > 0.0) {
            // NaN, or no band there
            return f64::NAN;
        }
        if wavelength_m >= w[0] {
            return a[0];
        }
        if wavelength_m <= w[n - 1] {
            return a[n - 1];
        }
        let i = w.iter().position(|x| *x < wavelength_m).unwrap_or(n - 1);
        let t = (wavelength_m / w[i - 1]).ln() / (w[i] / w[i - 1]).ln();
        a[i - 1] + t * (a[i] - a[i - 1])
    }
    fn describe(&self) -> String {
        format!("tabulated, {} wavelengths", self.wavelengths_m.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `α → 0`: the roughness is correlated across the width and the filter is the 2-D disc
    /// average `(2J₁(ka)/ka)²`.
    #[test]
    fn analytical_filter_tends_to_the_disc_average() {
        let f = AnalyticalFilter::new(7e-3, 5e-3, 1e-6).unwrap();
        for ka in [0.1, 1.0, 3.0, 10.0, 40.0] {
            let k = ka / 7e-3;
            assert!(
                (f.power(k) - special::jinc_sq(ka)).abs() < 1e-5 * special::jinc_sq(ka).max(1e-6)
            );
        }
    }

    /// The ψ integral equals the average it stands for, taken directly over the lateral
    /// wavenumber: `|H|² = (1/2αk) ∫_{−αk}^{αk} (2J₁(ρ)/ρ)² dk_y` with
    /// `ρ = √((k a)² + (k_y b)²)`.
    #[test]
    fn analytical_filter_is_the_lateral_average() {
        let (a, b) = (7.16e-3, 5.39e-3);
        for alpha in [1.0, 2.0] {
            let f = AnalyticalFilter::new(a, b, alpha).unwrap();
            for lambda in [0.1, 0.03, 0.01, 0.004] {
                let k = 2.0 * PI / lambda;
                let direct = gauss_legendre(-alpha * k, alpha * k, 400, |ky| {
                    special::jinc_sq(((k * a).powi(2) + (ky * b).powi(2)).sqrt())
                }) / (2.0 * alpha * k);
                let got = f.power(k);
                assert!(
                    (got - direct).abs() < 1e-8 * direct,
                    "α {alpha} λ {lambda}: {got} vs {direct}"
                );
            }
        }
    }

    /// At short wavelength the filter falls as `4/(π (ka)³ √(1 + α'²))` (−30 dB/decade): the
    /// exact band average approaches it (within 2 % at ka = 380, just below the switch to the
    /// asymptote), and the band filter is continuous across the switch.
    #[test]
    fn analytical_filter_high_wavenumber_asymptote() {
        let a = 7e-3;
        let f = AnalyticalFilter::new(a, a, 1.0).unwrap();
        for ka in [200.0, 380.0] {
            let k = ka / a;
            let (k0, k1) = (0.95 * k, 1.05 * k);
            let mean = gauss_legendre(k0, k1, 200, |kk| f.power(kk)) / (k1 - k0);
            let asym = gauss_legendre(k0, k1, 200, |kk| {
                4.0 / (PI * (kk * a).powi(3) * 2f64.sqrt())
            }) / (k1 - k0);
            let tol = if ka > 300.0 { 0.02 } else { 0.05 };
            assert!((mean / asym - 1.0).abs() < tol, "ka {ka}: {mean} vs {asym}");
        }
        // the band filter across ka = 400: wavelengths on either side of the switch
        let lam = |ka: f64| 2.0 * PI * a / ka;
        let below = f.band_attenuation_db(lam(400.0 * 10f64.powf(-0.06)));
        let above = f.band_attenuation_db(lam(400.0 * 10f64.powf(0.06)));
        // a tenth of a decade at −30 dB/decade is −3.6 dB
        assert!((above - below + 3.6).abs() < 0.2, "{below} → {above}");
        assert!(f.band_attenuation_db(1e-9).is_finite());
    }

    /// A strongly elongated patch with large `α` (α' = 200): `power` against the lateral average
    /// `(1/α') ∫₀^α' jinc²(ka√(1+t²)) dt` on a very fine grid; far beyond the patch the band
    /// filter stays finite and keeps falling.
    #[test]
    fn analytical_filter_elongated_patch_tail() {
        let (a, b, alpha) = (0.01, 0.1, 20.0);
        let f = AnalyticalFilter::new(a, b, alpha).unwrap();
        let al = alpha * b / a;
        for ka in [0.05, 2.0, 30.0, 300.0] {
            let k = ka / a;
            let panels = 2000 + (ka * al / PI).ceil() as usize * 4;
            let exact = gauss_legendre(0.0, al, panels, |t| {
                special::jinc_sq(ka * (1.0 + t * t).sqrt())
            }) / al;
            let got = f.power(k);
            assert!(
                (got / exact - 1.0).abs() < 2e-3,
                "ka {ka}: {got} vs {exact}"
            );
        }
        let mut last = 0.0;
        for lambda in [1e-2, 1e-4, 1e-8, 1e-100, 1e-300, 5e-324] {
            let db = f.band_attenuation_db(lambda);
            assert!(db.is_finite() && db < last, "λ {lambda}: {db}");
            last = db;
        }
        assert!(f.band_attenuation_db(f64::INFINITY) == 0.0);
        assert!(f.band_attenuation_db(0.0).is_nan());
    }

    /// The band filter (through `G`) against the direct band average of `power` over the band's
    /// wavenumbers on a fine grid: within 0.01 dB for round and elongated patches, α from 0 to
    /// 100, ka from 0.05 to 300; the table of `G` ends at its closed-form limit `4/(3π)`.
    #[test]
    fn band_filter_is_the_band_average_of_the_power() {
        let g_inf = g_tabulated(G_END) - g_asymptotic(G_END);
        assert!((g_inf - 4.0 / (3.0 * PI)).abs() < 1e-9, "{g_inf}");
        for (a, b, alpha) in [
            (7.16e-3, 5.39e-3, 0.0),
            (7.16e-3, 5.39e-3, 1.0),
            (7.16e-3, 5.39e-3, 2.0),
            (1e-2, 0.1, 20.0),
            (5e-3, 1e-3, 100.0),
        ] {
            let f = AnalyticalFilter::new(a, b, alpha).unwrap();
            for ka in [0.05, 0.7, 3.0, 12.0, 60.0, 300.0] {
                let lambda = 2.0 * PI * a / ka;
                let (k0, k1) = band_wavenumbers(lambda);
                let panels = 8 + ((k1 - k0) * a).ceil() as usize * 4;
                let direct = gauss_legendre(k0, k1, panels, |k| f.power(k)) / (k1 - k0);
                let got = f.band_attenuation_db(lambda);
                let want = 10.0 * direct.log10();
                assert!(
                    (got - want).abs() < 0.01,
                    "a {a} b {b} α {alpha} ka {ka}: {got} vs {want}"
                );
            }
        }
    }

    /// The CNOSSOS tables are reproduced at their own points, and interpolation stays between.
    #[test]
    fn cnossos_tables_and_interpolation() {
        let f = CnossosFilter::new(0.92, 100e3).unwrap();
        for (mm, db) in f.table() {
            let m = 10f64.powf((10.0 * (mm * 1e-3).log10()).round() / 10.0);
            assert!((f.band_attenuation_db(m) - db).abs() < 1e-9, "{mm} mm");
        }
        let t: Vec<(f64, f64)> = f.table().collect();
        assert!(t[14].0 == 80.0 && (t[14].1 + 0.6).abs() < 1e-12);
        assert!(t[26].0 == 5.0 && (t[26].1 + 22.8).abs() < 1e-12);
        let mid = CnossosFilter::new(0.92, 70e3).unwrap();
        let lo = CnossosFilter::new(0.92, 50e3).unwrap();
        for i in 0..35 {
            let (a, b, c) = (lo.table_db[i], mid.table_db[i], f.table_db[i]);
            assert!(b <= a.max(c) + 1e-12 && b >= a.min(c) - 1e-12);
        }
        assert!(CnossosFilter::new(1.2, 50e3).is_err());
        assert!(CnossosFilter::new(0.92, 200e3).is_err());
    }

    #[test]
    fn a_filter_curve_applies_to_a_roughness_spectrum() {
        let c = FilterCurve::new(vec![0.1, 0.01], vec![0.0, -10.0]).unwrap();
        let r = RoughnessSpectrum::new(vec![0.1, 0.0316227766, 0.01], vec![5.0, 5.0, 5.0]).unwrap();
        let f = c.apply(&r).unwrap();
        assert!((f.levels_db()[0] - 5.0).abs() < 1e-12);
        assert!((f.levels_db()[1] - 0.0).abs() < 1e-6);
        assert!((f.levels_db()[2] + 5.0).abs() < 1e-12);
    }
}
