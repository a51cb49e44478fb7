//! The uncertainty of band levels taken from random records: χ² intervals for one record,
//! Student-t intervals from the spread of an ensemble, and the quantiles they need.
//!
//! # One record
//! The band level of one record of a stationary Gaussian random signal is itself random: with a
//! rectangular window each FFT line's mean square is an exponential variable (two degrees of
//! freedom, one for the Nyquist line), and a band's sum over `M` lines of a spectrum that is
//! smooth within the band has `ν = 2M ≈ 2 B T` degrees of freedom (`B` the bandwidth, `T` the
//! record length): `ν P̂ / P ~ χ²_ν`, with `P` the band's true (expected) mean square. The
//! interval of confidence `c` of the true level is therefore
//! `[L̂ + 10 log₁₀(ν/χ²_{ν,(1+c)/2}), L̂ + 10 log₁₀(ν/χ²_{ν,(1−c)/2})]`, whose width falls as
//! `1/√(B T)`. It is *the* interval of a measured record or of a Gaussian roughness
//! ([`Amplitudes::Gaussian`](crate::roughness::Amplitudes::Gaussian)); the paper's random-phase
//! synthesis fixes every line's amplitude, so a record spanning most of its period scatters less
//! and the interval is conservative for it. A band whose spectrum varies strongly across it (a
//! tone, a sharp resonance) has fewer effective degrees of freedom than `2M` and a wider true
//! interval.
//!
//! # An ensemble
//! `N` records of independent seeds give `N` estimates of each band's mean square; their mean
//! estimates the expectation, and the Student-t interval `m ± t_{N−1,(1+c)/2} s/√N` from their
//! spread `s` assumes nothing about the records' statistics ([`EnsembleBands`]).

use super::{BandSet, BandSpectrum, Reference, ThirdOctaveBand};
use crate::error::{validate, Error, Result};

/// The confidence of the intervals the crate reports when none is named: 90 %.
pub const DEFAULT_CONFIDENCE: f64 = 0.9;

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, nine terms: relative error about 1e-15).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // reflection
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The regularised incomplete gamma functions `(P(a, x), Q(a, x))`, `a > 0`, `x ≥ 0`, each
/// to full relative precision where it is the smaller (the series gives `P` below `x = a + 1`,
/// the continued fraction `Q` above; the other is one minus it).
fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    let log_prefactor = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        // series Σ xⁿ / (a (a+1) … (a+n)): its terms fall once n exceeds x − a, within
        // ~10 √a terms of it
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-17 {
                break;
            }
        }
        let p = (sum.ln() + log_prefactor).exp().min(1.0);
        (p, 1.0 - p)
    } else {
        // continued fraction for Q(a, x) (modified Lentz)
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..100_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            let delta = lentz(&mut c, &mut d, an, b);
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        let q = (h.ln() + log_prefactor).exp().min(1.0);
        (1.0 - q, q)
    }
}

/// One step of the modified Lentz algorithm for a continued fraction `b + a/(b + …)`: updates
/// `c` and `d` and returns the factor `c d` of the convergent.
fn lentz(c: &mut f64, d: &mut f64, a: f64, b: f64) -> f64 {
    let tiny = 1e-300;
    *d = b + a * *d;
    if d.abs() < tiny {
        *d = tiny;
    }
    *c = b + a / *c;
    if c.abs() < tiny {
        *c = tiny;
    }
    *d = 1.0 / *d;
    *d * *c
}

/// The regularised incomplete beta function `I_x(a, b)`, `a, b > 0`, `0 ≤ x ≤ 1`.
fn beta_i(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let log_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    // the continued fraction converges fast for x < (a+1)/(a+b+2); use the symmetry otherwise
    if x < (a + 1.0) / (a + b + 2.0) {
        (log_front.exp() * beta_fraction(a, b, x) / a).min(1.0)
    } else {
        (1.0 - log_front.exp() * beta_fraction(b, a, 1.0 - x) / b).max(0.0)
    }
}

/// The continued fraction of the incomplete beta function (modified Lentz).
fn beta_fraction(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..100_000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        h *= lentz(&mut c, &mut d, aa, 1.0);
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        let delta = lentz(&mut c, &mut d, aa, 1.0);
        h *= delta;
        if (delta - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// The root of the increasing function `cdf(x) = p` in `[low, high]` by bisection (to the
/// resolution of `f64`).
fn invert(cdf: impl Fn(f64) -> f64, p: f64, mut low: f64, mut high: f64) -> f64 {
    for _ in 0..2200 {
        let mid = 0.5 * (low + high);
        if mid <= low || mid >= high {
            break;
        }
        if cdf(mid) < p {
            low = mid;
        } else {
            high = mid;
        }
    }
    0.5 * (low + high)
}

/// The checks of a quantile's arguments.
fn check_quantile_args(probability: f64, degrees_of_freedom: f64) -> Result<()> {
    validate::positive("degrees_of_freedom", degrees_of_freedom)?;
    // below 1e-3 the distributions put nearly all their mass at 0 or ∞ (and ν/2 of a
    // subnormal ν is 0): no band level has so few
    if !(1e-3..=1e12).contains(&degrees_of_freedom) {
        return Err(Error::param(
            "degrees_of_freedom",
            degrees_of_freedom,
            "must lie in [1e-3, 1e12]",
        ));
    }
    if !(probability > 0.0 && probability < 1.0) {
        return Err(Error::param(
            "probability",
            probability,
            "must lie strictly between 0 and 1",
        ));
    }
    Ok(())
}

/// A quantile too far in a tail for `f64`.
fn beyond(probability: f64, nu: f64) -> Error {
    Error::param(
        "probability",
        probability,
        format!("puts the quantile for {nu:e} degrees of freedom beyond the range of f64"),
    )
}

/// The standard normal quantile of the upper-tail probability `q` (`0 < q ≤ 0.5`):
/// `z ≥ 0` with `P(Z > z) = q`, from `χ²₁` (`P(χ²₁ > z²) = 2q`).
fn normal_upper(q: f64) -> f64 {
    chi_squared_tail(2.0 * q, 1.0, true).sqrt()
}

/// The χ² quantile of a lower (`upper == false`) or upper tail probability `q`, `0 < q < 1`
/// checked by the caller; `0` when below the smallest positive `f64`.
fn chi_squared_tail(q: f64, nu: f64, upper: bool) -> f64 {
    let a = 0.5 * nu;
    if nu > 1e6 {
        // the series would need ~10 √(ν/2) terms at each step; Wilson–Hilferty about the
        // normal quantile is exact to ~1e-10 relative from here on
        let z = if q >= 0.5 {
            -normal_upper(1.0 - q)
        } else {
            normal_upper(q)
        };
        let z = if upper { z } else { -z };
        let k = 2.0 / (9.0 * nu);
        return nu * (1.0 - k + z * k.sqrt()).powi(3);
    }
    if upper {
        // Q(a, x/2) falls from 1: bracket by doubling
        let mut high = nu + 10.0;
        while gamma_pq(a, 0.5 * high).1 > q && high < 1e300 {
            high *= 2.0;
        }
        // −Q rises: invert it on −q, each value to full relative precision
        invert(|x| -gamma_pq(a, 0.5 * x).1, -q, 0.0, high)
    } else {
        let mut high = nu + 10.0;
        while gamma_pq(a, 0.5 * high).0 < q && high < 1e300 {
            high *= 2.0;
        }
        invert(|x| gamma_pq(a, 0.5 * x).0, q, 0.0, high)
    }
}

/// The quantile `x` of the χ² distribution with `degrees_of_freedom` (`ν > 0`, not necessarily
/// an integer): `P(χ²_ν ≤ x) = probability`. Each tail is inverted on its own probability, so
/// that `1 − probability` loses nothing near 1.
///
/// ```
/// use wheelrail::spectrum::chi_squared_quantile;
/// // the tabulated 5 % and 95 % points of χ² with 10 degrees of freedom
/// assert!((chi_squared_quantile(0.95, 10.0)? - 18.307).abs() < 1e-3);
/// assert!((chi_squared_quantile(0.05, 10.0)? - 3.940).abs() < 1e-3);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// A probability outside `(0, 1)`; degrees of freedom outside `[1e-3, 1e12]`; a quantile below
/// the smallest positive `f64` (a tiny probability at a small `ν`).
pub fn chi_squared_quantile(probability: f64, degrees_of_freedom: f64) -> Result<f64> {
    check_quantile_args(probability, degrees_of_freedom)?;
    let nu = degrees_of_freedom;
    let x = if probability > 0.5 {
        chi_squared_tail(1.0 - probability, nu, true)
    } else {
        chi_squared_tail(probability, nu, false)
    };
    // the smallest positive f64 still holds more than `probability` below it
    if probability <= 0.5
        && nu <= 1e6
        && (x <= 0.0 || gamma_pq(0.5 * nu, 0.5 * x).0 > probability * (1.0 + 1e-9))
    {
        return Err(beyond(probability, nu));
    }
    if !x.is_finite() {
        return Err(beyond(probability, nu));
    }
    Ok(x)
}

/// The quantile `t` of Student's t distribution with `degrees_of_freedom` (`ν > 0`):
/// `P(T_ν ≤ t) = probability`. The centre (`|p − ½| < ¼`) is inverted on `P(|T| < t)`, the
/// tails on their own probability, so that neither loses digits.
///
/// ```
/// use wheelrail::spectrum::student_t_quantile;
/// assert!((student_t_quantile(0.95, 1.0)? - 6.3138).abs() < 1e-4);
/// assert!((student_t_quantile(0.95, 9.0)? - 1.8331).abs() < 1e-4);
/// assert!((student_t_quantile(0.05, 9.0)? + 1.8331).abs() < 1e-4);
/// assert_eq!(student_t_quantile(0.5, 1e6)?, 0.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// As [`chi_squared_quantile`]; a quantile beyond the range of `f64` (a tiny tail probability
/// at a small `ν`).
pub fn student_t_quantile(probability: f64, degrees_of_freedom: f64) -> Result<f64> {
    check_quantile_args(probability, degrees_of_freedom)?;
    let sign = if probability < 0.5 { -1.0 } else { 1.0 };
    // the tail beyond |t| and the distance from the median, both exact in f64
    let q = if probability < 0.5 {
        probability
    } else {
        1.0 - probability
    };
    let centre = (probability - 0.5).abs();
    student_t_upper(q, centre, degrees_of_freedom)
        .map(|t| sign * t)
        .map_err(|_| beyond(probability, degrees_of_freedom))
}

/// `t ≥ 0` with `P(T_ν > t) = q` (`0 < q ≤ ½`, `centre = ½ − q` given exactly by the caller).
fn student_t_upper(q: f64, centre: f64, nu: f64) -> Result<f64> {
    if centre == 0.0 {
        return Ok(0.0);
    }
    let t = if nu > 1e5 {
        // the incomplete beta function loses digits at such ν; the Cornish–Fisher expansion
        // about the normal quantile z is exact to O(ν⁻³) there
        // near the median from P(|Z| < z) = 2 (p − ½) = P(χ²₁ < z²), which keeps its digits
        let z = if centre < 0.25 {
            chi_squared_tail(2.0 * centre, 1.0, false).sqrt()
        } else {
            normal_upper(q)
        };
        z + (z.powi(3) + z) / (4.0 * nu)
            + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * nu * nu)
    } else if centre < 0.25 {
        // P(|T| < t) = I_y(1/2, ν/2), y = t² / (ν + t²)
        let y = invert(|y| beta_i(0.5, 0.5 * nu, y), 2.0 * centre, 0.0, 1.0);
        (nu * y / (1.0 - y)).sqrt()
    } else {
        // P(T > t) = I_x(ν/2, 1/2) / 2, x = ν / (ν + t²), increasing in x
        let x = invert(|x| 0.5 * beta_i(0.5 * nu, 0.5, x), q, 0.0, 1.0);
        if x <= 0.0 || 0.5 * beta_i(0.5 * nu, 0.5, x) > q * (1.0 + 1e-9) {
            return Err(beyond(q, nu));
        }
        (nu * (1.0 - x) / x).sqrt()
    };
    if t.is_finite() {
        Ok(t)
    } else {
        Err(beyond(q, nu))
    }
}

/// The Student-t half-width factor of a two-sided interval of confidence `c` with `ν` degrees
/// of freedom, `t_{ν,(1+c)/2}`, without forming `(1 + c)/2` (which rounds to 1 near `c = 1`).
fn student_t_two_sided(confidence: f64, nu: f64) -> Result<f64> {
    let q = 0.5 * (1.0 - confidence);
    check_quantile_args(q, nu)?;
    student_t_upper(q, 0.5 * confidence, nu).map_err(|_| {
        Error::param(
            "confidence",
            confidence,
            format!("is too close to 1 for {nu:e} degrees of freedom: the interval is beyond f64"),
        )
    })
}

/// The check of a confidence level.
fn check_confidence(confidence: f64) -> Result<f64> {
    if confidence > 0.0 && confidence < 1.0 {
        Ok(confidence)
    } else {
        Err(Error::param(
            "confidence",
            confidence,
            "must lie strictly between 0 and 1 (e.g. 0.9 for 90 %)",
        ))
    }
}

/// The offsets `(low, high)`, dB, from a band level estimated with `ν` degrees of freedom to the
/// ends of the interval of confidence `c` of the true level:
/// `(10 log₁₀(ν/χ²_{ν,(1+c)/2}), 10 log₁₀(ν/χ²_{ν,(1−c)/2}))`; `low < 0 < high`.
///
/// ```
/// use wheelrail::spectrum::chi_squared_offsets_db;
/// let (low, high) = chi_squared_offsets_db(12.0, 0.9)?; // a 50 Hz band over 0.5 s
/// assert!(low < -2.0 && low > -2.5 && high > 3.0 && high < 4.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// A confidence outside `(0, 1)`; degrees of freedom outside `[1e-3, 1e12]`.
pub fn chi_squared_offsets_db(degrees_of_freedom: f64, confidence: f64) -> Result<(f64, f64)> {
    let c = check_confidence(confidence)?;
    let nu = degrees_of_freedom;
    // both ends from the tail probability (1 − c)/2: (1 + c)/2 would round to 1 near c = 1
    let q = 0.5 * (1.0 - c);
    check_quantile_args(q, nu)?;
    let hi = chi_squared_tail(q, nu, true);
    let lo = chi_squared_tail(q, nu, false);
    // a very high confidence at ν ≤ 1 puts the lower quantile below the smallest normal number
    if lo <= 0.0 || !lo.is_normal() {
        return Err(Error::param(
            "confidence",
            confidence,
            format!(
                "is too close to 1 for {nu:e} degrees of freedom: the interval has no upper end"
            ),
        ));
    }
    Ok((10.0 * (nu / hi).log10(), 10.0 * (nu / lo).log10()))
}

/// The number of degrees of freedom of each band's mean square in the spectrum of one record of
/// `n_samples` at `sample_rate_hz` (rectangular window, [`BandSpectrum::from_signal`]): two per
/// FFT line in the band, one for the Nyquist line of an even record.
///
/// ```
/// use wheelrail::spectrum::{band_degrees_of_freedom, BandSet};
/// // 1 Hz lines: the 1 kHz band (891–1122 Hz) holds 231 of them
/// let nu = band_degrees_of_freedom(8192, 8192.0, BandSet::new(1000.0, 1000.0)?)?;
/// assert_eq!(nu, vec![462.0]);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// As [`lines_per_band`](super::lines_per_band).
pub fn band_degrees_of_freedom(
    n_samples: usize,
    sample_rate_hz: f64,
    bands: BandSet,
) -> Result<Vec<f64>> {
    let lines = super::lines_per_band(n_samples, sample_rate_hz, bands)?;
    let mut dof: Vec<f64> = lines.iter().map(|&m| 2.0 * m as f64).collect();
    if n_samples.is_multiple_of(2) && n_samples >= 2 {
        let nyquist_hz = 0.5 * sample_rate_hz;
        let i = super::band_index_of(nyquist_hz);
        if let Some(p) = bands.position(ThirdOctaveBand::at(i)) {
            if dof[p] > 0.0 {
                dof[p] -= 1.0;
            }
        }
    }
    Ok(dof)
}

/// A band spectrum estimated from a random record, with the degrees of freedom of each band's
/// estimate: the intervals and the significance tests of one realisation (module docs).
///
/// ```
/// use wheelrail::spectrum::{BandEstimate, BandSet, Reference};
/// use rand::{Rng, SeedableRng};
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let x: Vec<f64> = (0..8192).map(|_| rng.random::<f64>() - 0.5).collect();
/// let e = BandEstimate::from_signal(&x, 8192.0, BandSet::new(100.0, 1000.0)?, Reference::Force)?;
/// let i = e.interval(0.9)?;
/// // the 100 Hz band holds 23 lines (46 degrees of freedom): about −2 … +3 dB
/// assert_eq!(e.degrees_of_freedom()[0], 46.0);
/// assert!(i.low_db()[0] < i.level_db()[0] && i.level_db()[0] < i.high_db()[0]);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct BandEstimate {
    spectrum: BandSpectrum,
    degrees_of_freedom: Vec<f64>,
}

impl BandEstimate {
    /// A spectrum with the degrees of freedom of each band (`ν > 0`).
    ///
    /// # Errors
    /// A count different from the band count; a value not positive or not finite.
    pub fn new(spectrum: BandSpectrum, degrees_of_freedom: Vec<f64>) -> Result<Self> {
        validate::same_len(
            "degrees_of_freedom",
            degrees_of_freedom.len(),
            spectrum.bands().len(),
        )?;
        for (i, &nu) in degrees_of_freedom.iter().enumerate() {
            validate::positive(&format!("degrees_of_freedom[{i}]"), nu)?;
            if nu > 1e12 {
                return Err(Error::param(
                    &format!("degrees_of_freedom[{i}]"),
                    nu,
                    "must be at most 1e12",
                ));
            }
        }
        Ok(Self {
            spectrum,
            degrees_of_freedom,
        })
    }

    /// [`BandSpectrum::from_signal`] with the degrees of freedom of one record
    /// ([`band_degrees_of_freedom`]).
    ///
    /// # Errors
    /// As [`BandSpectrum::from_signal`].
    pub fn from_signal(
        signal: &[f64],
        sample_rate_hz: f64,
        bands: BandSet,
        reference: Reference,
    ) -> Result<Self> {
        let spectrum = BandSpectrum::from_signal(signal, sample_rate_hz, bands, reference)?;
        Self::of_record(spectrum, signal.len(), sample_rate_hz)
    }

    /// A spectrum taken from one record of `n_samples` at `sample_rate_hz`, with that record's
    /// degrees of freedom.
    ///
    /// # Errors
    /// As [`band_degrees_of_freedom`]; a band that holds no line.
    pub fn of_record(
        spectrum: BandSpectrum,
        n_samples: usize,
        sample_rate_hz: f64,
    ) -> Result<Self> {
        let dof = band_degrees_of_freedom(n_samples, sample_rate_hz, spectrum.bands())?;
        Self::new(spectrum, dof)
    }

    /// A spectrum taken from one record whose *expected* narrow-band spectrum is known in
    /// shape (`expected_mean_squares` at `frequencies_hz`, the lines of the record: e.g. eq. 3
    /// line by line for a roughness spectrum): each band's degrees of freedom are the
    /// Satterthwaite count `ν = 2 (Σ w_k)² / Σ w_k²` of its lines' expected mean squares `w_k`,
    /// which is `2M` for a spectrum flat across the band and fewer where it varies. A band
    /// whose expected lines are all zero keeps `2M`.
    ///
    /// # Errors
    /// Length mismatch, non-finite or negative expected mean squares; a band that holds no line.
    pub fn with_expected_lines(
        spectrum: BandSpectrum,
        frequencies_hz: &[f64],
        expected_mean_squares: &[f64],
    ) -> Result<Self> {
        let bands = spectrum.bands();
        let sums = super::band_sums(frequencies_hz, expected_mean_squares, bands)?;
        // squares scaled by the largest line: no overflow
        let scale = expected_mean_squares.iter().fold(0.0f64, |a, b| a.max(*b));
        let squares: Vec<f64> = expected_mean_squares
            .iter()
            .map(|w| {
                if scale > 0.0 {
                    (w / scale).powi(2)
                } else {
                    0.0
                }
            })
            .collect();
        let sum_sq = super::band_sums(frequencies_hz, &squares, bands)?;
        let lines = super::band_sums(frequencies_hz, &vec![1.0; frequencies_hz.len()], bands)?;
        let mut dof = Vec::with_capacity(bands.len());
        for (i, ((s, q), m)) in sums.iter().zip(&sum_sq).zip(&lines).enumerate() {
            if *m == 0.0 {
                return Err(Error::input(
                    "frequencies_hz",
                    format!("holds no line in band {i} of the spectrum"),
                ));
            }
            let s = if scale > 0.0 { s / scale } else { 0.0 };
            dof.push(if *q > 0.0 {
                (2.0 * s * s / q).min(2.0 * m)
            } else {
                2.0 * m
            });
        }
        Self::new(spectrum, dof)
    }

    /// The estimated spectrum.
    pub fn spectrum(&self) -> &BandSpectrum {
        &self.spectrum
    }

    /// The degrees of freedom of each band.
    pub fn degrees_of_freedom(&self) -> &[f64] {
        &self.degrees_of_freedom
    }

    /// The interval of confidence `confidence` (e.g. 0.9) of each band's true level.
    ///
    /// # Errors
    /// A confidence outside `(0, 1)`, or too close to 1 for a band's degrees of freedom.
    pub fn interval(&self, confidence: f64) -> Result<BandIntervals> {
        let mut low = Vec::with_capacity(self.degrees_of_freedom.len());
        let mut high = Vec::with_capacity(self.degrees_of_freedom.len());
        for &nu in &self.degrees_of_freedom {
            let (l, h) = chi_squared_offsets_db(nu, confidence)?;
            low.push(l);
            high.push(h);
        }
        BandIntervals::from_offsets(&self.spectrum, confidence, low, high)
    }

    /// Compares the estimate with an expected spectrum (eq. 3, a limit, another model's
    /// prediction) band by band: the difference `estimate − expectation`, the interval of the
    /// true difference, and whether the expectation lies outside the estimate's interval of
    /// confidence `confidence` (the difference is then larger than the record's scatter).
    ///
    /// ```
    /// use wheelrail::spectrum::{BandEstimate, BandSet, BandSpectrum, Reference};
    /// let bands = BandSet::new(50.0, 1000.0)?;
    /// let est = BandSpectrum::from_levels_db(bands, vec![60.0; 14], Reference::Force)?;
    /// let lines = vec![12.0; 14]; // few lines per band: ±3 dB of scatter
    /// let e = BandEstimate::new(est, lines)?;
    /// let mut exp = vec![62.0; 14];
    /// exp[0] = 70.0;
    /// let d = e.compare(&BandSpectrum::from_levels_db(bands, exp, Reference::Force)?, 0.9)?;
    /// assert!(d[0].significant && !d[1].significant);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// Different bands or references; a band empty in either spectrum; as
    /// [`BandEstimate::interval`].
    pub fn compare(
        &self,
        expectation: &BandSpectrum,
        confidence: f64,
    ) -> Result<Vec<BandDifference>> {
        let d = self.spectrum.difference_db(expectation)?;
        let iv = self.interval(confidence)?;
        Ok(self
            .spectrum
            .bands()
            .bands()
            .zip(d)
            .zip(iv.low_offset_db.iter().zip(&iv.high_offset_db))
            .map(|((band, d), (lo, hi))| BandDifference::of(band, d, *lo, *hi))
            .collect())
    }
}

impl BandEstimate {
    /// The A-weighted overall level of the estimate (dB(A) re the reference) with the interval of
    /// confidence `confidence` of its true value: χ² with the Satterthwaite count
    /// `ν = (Σ w_b)² / Σ (w_b² / ν_b)` of the bands' A-weighted mean squares `w_b` (estimated,
    /// so itself approximate), which lies between the smallest band's `ν_b` and their sum.
    /// `None` for a spectrum without energy. For a sound power computed from a force record
    /// band by band, give it the force bands' degrees of freedom: each band's power is that
    /// band's force through a fixed transfer.
    ///
    /// # Errors
    /// As [`BandEstimate::interval`].
    pub fn a_weighted_interval(&self, confidence: f64) -> Result<Option<LevelInterval>> {
        let r = self.spectrum.reference().reference_mean_square();
        let weights: Vec<f64> = self
            .spectrum
            .bands()
            .bands()
            .zip(self.spectrum.mean_squares())
            .map(|(b, ms)| ms / r * 10f64.powf(super::a_weighting_db(b.center_hz()) / 10.0))
            .collect();
        let scale = weights.iter().fold(0.0f64, |a, b| a.max(*b));
        if scale <= 0.0 {
            return Ok(None);
        }
        let sum: f64 = weights.iter().map(|w| w / scale).sum();
        let sq: f64 = weights
            .iter()
            .zip(&self.degrees_of_freedom)
            .map(|(w, nu)| (w / scale).powi(2) / nu)
            .sum();
        let nu = (sum * sum / sq).min(1e12);
        let (lo, hi) = chi_squared_offsets_db(nu, confidence)?;
        let level = 10.0 * (sum * scale).log10();
        Ok(Some(LevelInterval {
            level_db: level,
            low_db: level + lo,
            high_db: level + hi,
            confidence,
        }))
    }
}

/// A level with the interval of confidence of its true (expected) value, dB.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LevelInterval {
    /// The estimated level, dB.
    pub level_db: f64,
    /// The lower end of the interval, dB (−∞ where an ensemble's spread reaches zero).
    pub low_db: f64,
    /// The upper end of the interval, dB.
    pub high_db: f64,
    /// The confidence of the interval.
    pub confidence: f64,
}

impl LevelInterval {
    /// The level of the mean of `powers` (mean squares or powers of independent realisations,
    /// at least two, each ≥ 0 and finite) re `reference`, with the Student-t interval of the
    /// expected power from their spread: `m ± t_{N−1,(1+c)/2} s/√N`.
    ///
    /// ```
    /// use wheelrail::spectrum::LevelInterval;
    /// let l = LevelInterval::of_mean(&[1.0, 1.2, 0.8, 1.1, 0.9], 1.0, 0.9)?;
    /// assert!(l.level_db.abs() < 1e-12 && l.low_db < 0.0 && l.high_db > 0.0);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// Fewer than two powers, a negative or non-finite one, a mean of zero (no level); a
    /// reference not positive; a confidence outside `(0, 1)`.
    pub fn of_mean(powers: &[f64], reference: f64, confidence: f64) -> Result<Self> {
        let c = check_confidence(confidence)?;
        validate::positive("reference", reference)?;
        validate::finite_slice("powers", powers)?;
        if powers.len() < 2 {
            return Err(Error::input(
                "powers",
                format!("must hold at least two realisations, not {}", powers.len()),
            ));
        }
        if let Some((i, p)) = powers.iter().enumerate().find(|(_, p)| **p < 0.0) {
            return Err(Error::param(
                &format!("powers[{i}]"),
                *p,
                "must not be negative",
            ));
        }
        if powers.iter().all(|p| *p == 0.0) {
            return Err(Error::input("powers", "are all zero: silence has no level"));
        }
        let t = student_t_two_sided(c, powers.len() as f64 - 1.0)?;
        let (mean, low, high) = mean_with_t_offsets(powers, t);
        let level = 10.0 * (mean / reference).log10();
        if !level.is_finite() || !(level + high).is_finite() {
            return Err(Error::param(
                "reference",
                reference,
                "puts the mean's level beyond the range of f64",
            ));
        }
        Ok(Self {
            level_db: level,
            low_db: level + low,
            high_db: level + high,
            confidence: c,
        })
    }
}

/// The mean of `values` (each ≥ 0 and finite) and the offsets, dB, from its level to the ends of
/// the Student-t interval `m ± t s/√N` of the expected value (`t` the two-sided factor for
/// `N − 1` degrees of freedom): a lower offset of −∞ where the half-width reaches the mean,
/// `(0, 0)` for a mean of zero. Computed in units of the largest value, so that the squares do
/// not overflow.
fn mean_with_t_offsets(values: &[f64], t: f64) -> (f64, f64, f64) {
    let scale = values.iter().fold(0.0f64, |a, b| a.max(*b));
    if scale <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let n = values.len() as f64;
    let m = values.iter().map(|p| p / scale).sum::<f64>() / n;
    let v = values.iter().map(|p| (p / scale - m).powi(2)).sum::<f64>() / (n - 1.0);
    let half = t * v.sqrt() / n.sqrt();
    let low = if m > half {
        10.0 * ((m - half) / m).log10()
    } else {
        f64::NEG_INFINITY
    };
    (m * scale, low, 10.0 * ((m + half) / m).log10())
}

/// The serialised form of a [`BandEstimate`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BandEstimateSpec {
    /// The estimated spectrum.
    pub spectrum: BandSpectrum,
    /// The degrees of freedom of each band.
    pub degrees_of_freedom: Vec<f64>,
}

impl TryFrom<BandEstimateSpec> for BandEstimate {
    type Error = Error;
    fn try_from(s: BandEstimateSpec) -> Result<Self> {
        BandEstimate::new(s.spectrum, s.degrees_of_freedom)
    }
}
impl From<BandEstimate> for BandEstimateSpec {
    fn from(e: BandEstimate) -> Self {
        BandEstimateSpec {
            spectrum: e.spectrum,
            degrees_of_freedom: e.degrees_of_freedom,
        }
    }
}
serde_via!(BandEstimate, BandEstimateSpec);

impl BandDifference {
    /// The difference `difference_db` in `band` with the interval offsets of the estimate.
    pub(crate) fn of(
        band: ThirdOctaveBand,
        difference_db: f64,
        low_offset: f64,
        high_offset: f64,
    ) -> Self {
        let (lo, hi) = (difference_db + low_offset, difference_db + high_offset);
        Self {
            center_hz: band.center_hz(),
            nominal_hz: band.nominal_hz(),
            difference_db,
            low_db: lo,
            high_db: hi,
            significant: lo > 0.0 || hi < 0.0,
        }
    }
}

/// One band of [`BandEstimate::compare`]: the difference estimate − expectation, dB, and the
/// interval of the true difference.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BandDifference {
    /// The band's exact centre frequency, Hz.
    pub center_hz: f64,
    /// The band's nominal frequency, Hz.
    pub nominal_hz: f64,
    /// The estimated level minus the expected level, dB.
    pub difference_db: f64,
    /// The lower end of the interval of the true difference, dB.
    pub low_db: f64,
    /// The upper end of the interval of the true difference, dB.
    pub high_db: f64,
    /// Whether the interval excludes 0 dB: the difference is larger than the scatter of the
    /// record (at the stated confidence).
    pub significant: bool,
}

/// Band levels with the interval of confidence of each (from [`BandEstimate::interval`] or
/// [`EnsembleBands`]): the interval of the band's *true* (expected) level.
///
/// A band without energy has the level −∞ and an interval from −∞ to −∞; its offsets are
/// finite.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BandIntervals {
    bands: BandSet,
    reference: Reference,
    confidence: f64,
    level_db: Vec<f64>,
    low_offset_db: Vec<f64>,
    high_offset_db: Vec<f64>,
}

impl BandIntervals {
    fn from_offsets(
        spectrum: &BandSpectrum,
        confidence: f64,
        low_offset_db: Vec<f64>,
        high_offset_db: Vec<f64>,
    ) -> Result<Self> {
        Ok(Self {
            bands: spectrum.bands(),
            reference: spectrum.reference(),
            confidence: check_confidence(confidence)?,
            level_db: spectrum.levels_db(),
            low_offset_db,
            high_offset_db,
        })
    }

    /// The bands.
    pub fn bands(&self) -> BandSet {
        self.bands
    }
    /// The dB reference of the levels.
    pub fn reference(&self) -> Reference {
        self.reference
    }
    /// The confidence of the intervals (e.g. 0.9).
    pub fn confidence(&self) -> f64 {
        self.confidence
    }
    /// The estimated level of each band, dB re the reference.
    pub fn level_db(&self) -> &[f64] {
        &self.level_db
    }
    /// The lower end of each band's interval, dB re the reference (−∞ for an empty band).
    pub fn low_db(&self) -> Vec<f64> {
        self.level_db
            .iter()
            .zip(&self.low_offset_db)
            .map(|(l, o)| l + o)
            .collect()
    }
    /// The upper end of each band's interval, dB re the reference (−∞ for an empty band).
    pub fn high_db(&self) -> Vec<f64> {
        self.level_db
            .iter()
            .zip(&self.high_offset_db)
            .map(|(l, o)| l + o)
            .collect()
    }
    /// The offsets from each level to the lower end of its interval, dB (≤ 0).
    pub fn low_offset_db(&self) -> &[f64] {
        &self.low_offset_db
    }
    /// The offsets from each level to the upper end of its interval, dB (≥ 0).
    pub fn high_offset_db(&self) -> &[f64] {
        &self.high_offset_db
    }
    /// Whether each band's interval contains `level_db` (e.g. an expectation's level).
    ///
    /// # Errors
    /// A count different from the band count.
    pub fn contains_db(&self, level_db: &[f64]) -> Result<Vec<bool>> {
        validate::same_len("level_db", level_db.len(), self.level_db.len())?;
        Ok(self
            .low_db()
            .iter()
            .zip(self.high_db())
            .zip(level_db)
            .map(|((lo, hi), l)| *lo <= *l && *l <= hi)
            .collect())
    }
}

/// Band statistics over an ensemble of records of independent seeds (the same bands and
/// reference): the mean mean-square, the spread of the levels, and the Student-t interval of the
/// expected mean square from that spread (module docs).
///
/// ```
/// use wheelrail::spectrum::{BandEstimate, BandSet, EnsembleBands, Reference};
/// use rand::{Rng, SeedableRng};
/// let bands = BandSet::new(100.0, 1000.0)?;
/// let runs: Vec<_> = (0..16u64)
///     .map(|seed| {
///         let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
///         let x: Vec<f64> = (0..4096).map(|_| rng.random::<f64>() - 0.5).collect();
///         wheelrail::spectrum::BandSpectrum::from_signal(&x, 8192.0, bands, Reference::Force)
///     })
///     .collect::<Result<_, _>>()?;
/// let e = EnsembleBands::new(&runs, 0.9)?;
/// assert_eq!(e.realisations(), 16);
/// // uniform noise of variance 1/12: each 2 Hz line holds 2σ²/N of it on average
/// let lines = wheelrail::spectrum::lines_per_band(4096, 8192.0, bands)?;
/// let expected_db = 10.0 * (2.0 / 12.0 / 4096.0 * lines[10] as f64).log10(); // 1 kHz
/// assert!((e.mean().levels_db()[10] - expected_db).abs() < 0.5);
/// let i = e.intervals();
/// assert!(i.low_db()[10] < i.level_db()[10] && i.level_db()[10] < i.high_db()[10]);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EnsembleBands {
    realisations: usize,
    mean: BandSpectrum,
    level_std_db: Vec<Option<f64>>,
    intervals: BandIntervals,
}

impl EnsembleBands {
    /// The statistics of `spectra` (at least two, the same bands and reference), their
    /// intervals of confidence `confidence`.
    ///
    /// # Errors
    /// Fewer than two spectra; different bands or references; a confidence outside `(0, 1)`.
    pub fn new(spectra: &[BandSpectrum], confidence: f64) -> Result<Self> {
        let c = check_confidence(confidence)?;
        let Some(first) = spectra.first() else {
            return Err(Error::input(
                "spectra",
                "must hold at least two realisations, not 0",
            ));
        };
        let n = spectra.len();
        if n < 2 {
            return Err(Error::input(
                "spectra",
                "must hold at least two realisations (one has no spread), not 1",
            ));
        }
        for (i, s) in spectra.iter().enumerate() {
            if s.bands() != first.bands() || s.reference() != first.reference() {
                return Err(Error::input(
                    &format!("spectra[{i}]"),
                    "has other bands or another dB reference than spectra[0]",
                ));
            }
        }
        let bands = first.bands().len();
        let nf = n as f64;
        let t = student_t_two_sided(c, nf - 1.0)?;
        let mut mean_ms = Vec::with_capacity(bands);
        let mut std_db = Vec::with_capacity(bands);
        let mut low = Vec::with_capacity(bands);
        let mut high = Vec::with_capacity(bands);
        for b in 0..bands {
            let ms: Vec<f64> = spectra.iter().map(|s| s.mean_squares()[b]).collect();
            let (m, lo, hi) = mean_with_t_offsets(&ms, t);
            mean_ms.push(m);
            let levels: Vec<f64> = ms
                .iter()
                .filter(|x| **x > 0.0)
                .map(|x| 10.0 * x.log10())
                .collect();
            std_db.push((levels.len() >= 2).then(|| {
                let k = levels.len() as f64;
                let lm = levels.iter().sum::<f64>() / k;
                (levels.iter().map(|l| (l - lm).powi(2)).sum::<f64>() / (k - 1.0)).sqrt()
            }));
            low.push(lo);
            high.push(hi);
        }
        let mean = BandSpectrum::from_mean_squares(first.bands(), mean_ms, first.reference())?;
        let intervals = BandIntervals::from_offsets(&mean, c, low, high)?;
        Ok(Self {
            realisations: n,
            mean,
            level_std_db: std_db,
            intervals,
        })
    }

    /// The number of realisations.
    pub fn realisations(&self) -> usize {
        self.realisations
    }
    /// The mean over the realisations of each band's mean square: the ensemble's estimate of
    /// the expected spectrum.
    pub fn mean(&self) -> &BandSpectrum {
        &self.mean
    }
    /// The standard deviation of each band's level over the realisations, dB (`None` where
    /// fewer than two realisations have energy in the band): the scatter of one record.
    pub fn level_std_db(&self) -> &[Option<f64>] {
        &self.level_std_db
    }
    /// The interval of each band's expected level (Student t on the mean square; a lower end of
    /// −∞ where the spread reaches zero).
    pub fn intervals(&self) -> &BandIntervals {
        &self.intervals
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_and_beta_functions_have_their_closed_forms() {
        // Γ(n) = (n−1)!, Γ(1/2) = √π
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
        assert!((ln_gamma(171.0) - (1..171).map(|k| (k as f64).ln()).sum::<f64>()).abs() < 1e-9);
        // P(1, x) = 1 − e^{−x}
        for x in [0.01, 0.5, 1.0, 3.0, 20.0] {
            assert!((gamma_pq(1.0, x).0 - (1.0 - (-x).exp())).abs() < 1e-14);
        }
        // I_x(1, 1) = x; I_x(a, 1) = x^a
        for x in [0.1, 0.5, 0.9] {
            assert!((beta_i(1.0, 1.0, x) - x).abs() < 1e-14);
            assert!((beta_i(3.0, 1.0, x) - x.powi(3)).abs() < 1e-14);
        }
    }

    #[test]
    fn quantiles_match_tables() {
        // χ² table values (Abramowitz & Stegun 26.8)
        for (p, nu, x) in [
            (0.95, 1.0, 3.841_46),
            (0.05, 1.0, 0.003_932_14),
            (0.95, 2.0, 5.991_46),
            (0.95, 100.0, 124.342),
            (0.05, 100.0, 77.929_5),
        ] {
            let q = chi_squared_quantile(p, nu).unwrap();
            assert!((q - x).abs() < 1e-5 * x.max(1.0), "{p} {nu}: {q} vs {x}");
        }
        // ν = 2: P(χ² ≤ x) = 1 − e^{−x/2}
        let q = chi_squared_quantile(0.3, 2.0).unwrap();
        assert!((q + 2.0 * 0.7f64.ln()).abs() < 1e-12);
        // t with large ν tends to the normal quantile
        assert!((student_t_quantile(0.95, 1e9).unwrap() - 1.644_853_6).abs() < 1e-6);
        // either side of the switch to the expansion
        let (a, b) = (
            student_t_quantile(0.95, 0.999e5).unwrap(),
            student_t_quantile(0.95, 1.001e5).unwrap(),
        );
        assert!((a - b).abs() < 1e-7, "{a} {b}");
        // the normal quantile itself, from χ²₁
        assert!((chi_squared_quantile(0.9, 1.0).unwrap().sqrt() - 1.644_853_6).abs() < 1e-7);
        assert!((student_t_quantile(0.975, 30.0).unwrap() - 2.042_27).abs() < 1e-5);
        // large ν: the χ² quantile tends to ν + z √(2ν)
        let nu = 1e8;
        let q = chi_squared_quantile(0.95, nu).unwrap();
        assert!(((q - nu) / (2.0 * nu).sqrt() - 1.644_853_6).abs() < 1e-3);
    }

    #[test]
    fn quantiles_hold_in_the_tails_and_at_the_centre() {
        // references from mpmath at 50 digits (regularised incomplete beta, bisection)
        for (p, nu, t) in [
            (1e-17, 10.0, -128.495_091_458_892_74),
            (1e-300, 1000.0, -54.291_388_553_051_743),
            (0.500_000_1, 1e4, 2.506_690_941_121_116e-7),
            (0.500_000_1, 1000.0, 2.507_255_009_933_877_4e-7),
            (0.75, 7.5, 0.708_599_580_444_259_5),
            (0.500_000_1, 1e6, 2.506_628_901_288_173_7e-7),
            (1.0 - f64::EPSILON / 2.0, 1.0, 2_867_080_569_611_329.3),
        ] {
            let q = student_t_quantile(p, nu).unwrap();
            assert!(((q - t) / t).abs() < 1e-9, "t({p}, {nu}) = {q}, not {t}");
        }
        // the median at any ν, and tails beyond f64 refused
        for nu in [0.5, 1.0, 1e5, 2e5, 1e6, 1e12] {
            assert_eq!(student_t_quantile(0.5, nu).unwrap(), 0.0);
        }
        assert!(student_t_quantile(1e-300, 1.0).is_err());
        assert!(student_t_quantile(1e-300, 0.5).is_err());
        assert!(student_t_quantile(0.3, 1e-4).is_err());
        assert!(chi_squared_quantile(0.5, 1e-300).is_err());
        assert!(chi_squared_quantile(0.97, 5e-324).is_err());
        // χ² at ν = 1e12 against its Cornish–Fisher expansion ν + z√(2ν) + 2(z² − 1)/3
        let (nu, z) = (1e12, -1.644_853_626_951_472_2);
        let x = chi_squared_quantile(0.05, nu).unwrap();
        let cf = nu + z * (2.0 * nu).sqrt() + 2.0 * (z * z - 1.0) / 3.0;
        assert!((x - cf).abs() < 1.0, "{x} vs {cf}");
        // a confidence whose (1 + c)/2 rounds to 1 still has its interval
        let (lo, hi) = chi_squared_offsets_db(100.0, 1.0 - 1e-16).unwrap();
        assert!(lo < 0.0 && hi > 0.0 && lo.is_finite() && hi.is_finite());
    }

    #[test]
    fn quantile_arguments_are_checked() {
        assert!(chi_squared_quantile(0.0, 3.0).is_err());
        assert!(chi_squared_quantile(1.0, 3.0).is_err());
        assert!(chi_squared_quantile(f64::NAN, 3.0).is_err());
        assert!(chi_squared_quantile(0.5, 0.0).is_err());
        assert!(chi_squared_quantile(0.5, f64::INFINITY).is_err());
        assert!(student_t_quantile(0.5, -1.0).is_err());
        // ν = 1e-3: the 95 % point is about 10^1300, beyond any f64
        assert!(student_t_quantile(0.95, 1e-3).is_err());
        assert!(chi_squared_offsets_db(10.0, 1.0).is_err());
        assert!(chi_squared_offsets_db(10.0, 0.0).is_err());
    }
}
