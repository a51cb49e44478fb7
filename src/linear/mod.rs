//! Linear frequency-domain coupling of wheel, rail and contact (paper eq. 3), and the
//! linear-validity advisor.
//!
//! # Model
//! With the contact linearised (`α_c = 1/k_H`), a roughness `r` at frequency ω gives
//!
//! ```text
//! S = α_w + α_r + α_c
//! x_w = r α_w / S,   x_r = −r α_r / S,   F = −r / S,   d = −r α_c / S       (eq. 3)
//! ```
//!
//! (`F` is the fluctuating contact force; its sign follows from `d = x_w − x_r − r` with
//! displacements positive downwards and `r` positive for an indentation.) For several coordinate
//! directions the receptances become matrices: see [`MatrixCoupling`]; for several wheels on one
//! rail, coupled through its transfer receptances, [`WheelSet`]. [`Advisor`] tells from the
//! linear model alone whether the non-linear contact matters (paper §2.3–2.4).

mod advisor;
mod matrix;
mod multi;

pub use advisor::{Advice, Advisor, Verdict};
pub use matrix::{MatrixCoupling, MatrixResponse};
pub use multi::{WheelSet, MAX_WHEELS};

use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::spectrum::{BandSpectrum, Reference, ThirdOctaveBand};
use crate::system::Receptance;
use num_complex::Complex64;

/// Response per unit roughness at one frequency (all complex, `e^{iωt}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transfer {
    /// Contact force per unit roughness `F/r = −1/S`, N/m.
    pub force_n_per_m: Complex64,
    /// Wheel displacement per unit roughness `x_w/r = α_w/S`.
    pub wheel: Complex64,
    /// Rail displacement per unit roughness `x_r/r = −α_r/S`.
    pub rail: Complex64,
    /// Contact compression per unit roughness `d/r = −α_c/S`.
    pub compression: Complex64,
}

impl Transfer {
    fn is_finite(&self) -> bool {
        [self.force_n_per_m, self.wheel, self.rail, self.compression]
            .iter()
            .all(|c| c.re.is_finite() && c.im.is_finite())
    }
}

/// The single-direction linear coupling of a wheel, a track and a linear contact spring.
///
/// ```
/// use wheelrail::linear::LinearCoupling;
/// use wheelrail::{presets, wheel::RigidWheel};
/// let wheel = RigidWheel::default();
/// let track = presets::standard_track();
/// let c = LinearCoupling::from_contact(&wheel, &track, &presets::hertz(), 100e3)?;
/// let t = c.transfer_hz(2000.0)?;
/// // kinematics: x_w − x_r − r = d
/// assert!((t.wheel - t.rail - 1.0 - t.compression).norm() < 1e-12);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Clone, Copy)]
pub struct LinearCoupling<'a> {
    wheel: &'a dyn Receptance,
    track: &'a dyn Receptance,
    contact_receptance_m_per_n: f64,
}

impl std::fmt::Debug for LinearCoupling<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinearCoupling")
            .field(
                "contact_receptance_m_per_n",
                &self.contact_receptance_m_per_n,
            )
            .finish_non_exhaustive()
    }
}

impl<'a> LinearCoupling<'a> {
    /// From the wheel and track receptances and the linear contact stiffness `k_H` (N/m).
    ///
    /// # Errors
    /// Non-positive or non-finite stiffness.
    pub fn new(
        wheel: &'a dyn Receptance,
        track: &'a dyn Receptance,
        contact_stiffness_n_per_m: f64,
    ) -> Result<Self> {
        validate::positive("contact_stiffness_n_per_m", contact_stiffness_n_per_m)?;
        let alpha = 1.0 / contact_stiffness_n_per_m;
        validate::positive("contact_stiffness_n_per_m", alpha).map_err(|_| {
            Error::param(
                "contact_stiffness_n_per_m",
                contact_stiffness_n_per_m,
                "is too large",
            )
        })?;
        Ok(Self {
            wheel,
            track,
            contact_receptance_m_per_n: alpha,
        })
    }

    /// With the tangent stiffness of `contact` at `preload_n` (paper eq. 2).
    ///
    /// # Errors
    /// As [`ContactLaw::linearised`].
    pub fn from_contact<C: ContactLaw + ?Sized>(
        wheel: &'a dyn Receptance,
        track: &'a dyn Receptance,
        contact: &C,
        preload_n: f64,
    ) -> Result<Self> {
        let lin = contact.linearised(preload_n)?;
        Self::new(wheel, track, lin.stiffness_n_per_m())
    }

    /// The contact receptance `α_c = 1/k_H`, m/N.
    pub fn contact_receptance_m_per_n(&self) -> f64 {
        self.contact_receptance_m_per_n
    }

    /// The sum `S = α_w + α_r + α_c` at `omega`, m/N (unchecked: may be non-finite at a frequency
    /// where a receptance is).
    pub fn total_receptance(&self, omega: f64) -> Complex64 {
        self.wheel.receptance(omega)
            + self.track.receptance(omega)
            + self.contact_receptance_m_per_n
    }

    /// Eq. 3 at circular frequency `omega` (rad/s).
    ///
    /// # Errors
    /// A negative or non-finite frequency; receptances that make the response non-finite there
    /// (e.g. `S = 0` at an undamped resonance, or a free wheel at `ω = 0`).
    pub fn transfer(&self, omega: f64) -> Result<Transfer> {
        validate::non_negative("omega_rad_per_s", omega)?;
        let (aw, ar) = (self.wheel.receptance(omega), self.track.receptance(omega));
        check_models(omega, aw, ar)?;
        let t = self.transfer_from(aw, ar);
        if !t.is_finite() {
            return Err(Error::param(
                "omega_rad_per_s",
                omega,
                "the coupled response is not finite at this frequency",
            ));
        }
        Ok(t)
    }

    /// [`check_models`] at `omega`.
    fn check_models_at(&self, omega: f64) -> Result<()> {
        check_models(
            omega,
            self.wheel.receptance(omega),
            self.track.receptance(omega),
        )
    }

    fn transfer_unchecked(&self, omega: f64) -> Transfer {
        self.transfer_from(self.wheel.receptance(omega), self.track.receptance(omega))
    }

    /// Eq. 3 from the wheel's and the track's receptances at one frequency.
    fn transfer_from(&self, aw: Complex64, ar: Complex64) -> Transfer {
        let s = aw + ar + self.contact_receptance_m_per_n;
        Transfer {
            force_n_per_m: -1.0 / s,
            wheel: aw / s,
            rail: -ar / s,
            compression: -self.contact_receptance_m_per_n / s,
        }
    }

    /// Eq. 3 at frequency `f_hz` (Hz).
    ///
    /// # Errors
    /// As [`LinearCoupling::transfer`].
    pub fn transfer_hz(&self, f_hz: f64) -> Result<Transfer> {
        validate::non_negative("f_hz", f_hz)?;
        self.transfer(2.0 * std::f64::consts::PI * f_hz)
    }

    /// The band average of `|g(f)|²` over a band: `(1/Δf) ∫ |g|² df` by the midpoint rule on 64
    /// points (uniform in frequency, as for a roughness whose spectral density is constant
    /// across the band).
    ///
    /// # Errors
    /// A non-finite response inside the band.
    pub fn band_average(
        &self,
        band: ThirdOctaveBand,
        g: impl Fn(&Transfer) -> Complex64,
    ) -> Result<f64> {
        let v = band_average(band, |f| {
            g(&self.transfer_unchecked(2.0 * std::f64::consts::PI * f)).norm_sqr()
        });
        if !v.is_finite() {
            // name the model at fault if one of them is
            let (lo, hi) = (band.lower_hz(), band.upper_hz());
            for i in 0..64 {
                let f = lo + (i as f64 + 0.5) * (hi - lo) / 64.0;
                self.check_models_at(2.0 * std::f64::consts::PI * f)?;
            }
            return Err(Error::input(
                "receptances",
                format!(
                    "the coupled response is not finite in the {} Hz band",
                    band.nominal_hz()
                ),
            ));
        }
        Ok(v)
    }

    /// One-third-octave spectrum of the contact force (dB re 1 N) for a roughness band spectrum
    /// (dB re 1 µm, on frequency bands): `F²_i = r²_i ⟨|1/S|²⟩_i`, energy-averaged over each
    /// band rather than taken at the mid-band frequency.
    ///
    /// # Errors
    /// A roughness spectrum not in displacement units; a non-finite response in a band.
    pub fn force_spectrum(&self, roughness: &BandSpectrum) -> Result<BandSpectrum> {
        self.band_response(roughness, Reference::Force, |t| t.force_n_per_m)
    }

    /// Eq. 3 for a record of a synthesis: the expected force band spectrum (dB re 1 N) of a
    /// record of `record_samples` (taken from a steady response) of a roughness synthesised as
    /// the crate does ([`Synthesis`](crate::roughness::Synthesis), `synthesis_samples` at
    /// `sample_rate_hz`: each band's mean square shared equally among its lines strictly below
    /// the Nyquist frequency). Each synthesis line `k` carries `|1/S(f_k)|² r²_i / M_i`; a
    /// record shorter than the synthesis spreads it over its own lines `m` by the Fejér kernel
    /// `(|D_N(f_k/f_s − m/N)|² + |D_N(f_k/f_s + m/N)|²) / N²` (rectangular window, random
    /// phases), the leakage that moves energy across band edges. This, not the band average of
    /// [`LinearCoupling::force_spectrum`], is what a linear time-domain run on that synthesis
    /// gives on average: in bands of few lines, near a resonance, the two differ by a few
    /// tenths of a dB. Bands whose record holds more than 64 lines take the band average of
    /// the synthesis' lines (64 points uniform in frequency beyond 64 lines), their leakage a
    /// fraction `~1/M` of their energy; the leakage into a band of fewer lines comes from the
    /// synthesis' lines up to three bands either side.
    ///
    /// # Errors
    /// As [`LinearCoupling::force_spectrum`]; fewer than 2 samples, a record longer than the
    /// synthesis, or a non-positive sample rate.
    pub fn force_spectrum_of_record(
        &self,
        roughness: &BandSpectrum,
        synthesis_samples: usize,
        record_samples: usize,
        sample_rate_hz: f64,
    ) -> Result<BandSpectrum> {
        check_record_args(roughness, synthesis_samples, record_samples, sample_rate_hz)?;
        let (ns, nr) = (synthesis_samples as f64, record_samples as f64);
        let (dfs, dfr) = (sample_rate_hz / ns, sample_rate_hz / nr);
        let bands = roughness.bands();
        // the lines of a synthesis (k ≥ 1, below Nyquist) or of the record in band `index`
        let lines_in = |index: i32, df: f64, k_end: u64| -> Vec<u64> {
            let b = crate::spectrum::ThirdOctaveBand::at(index);
            let first = ((b.lower_hz() / df).floor() as u64)
                .saturating_sub(1)
                .max(1);
            let last = (b.upper_hz() / df).ceil() as u64 + 1;
            (first..=last.min(k_end.saturating_sub(1)))
                .filter(|&k| crate::spectrum::band_index_of(k as f64 * df) == index)
                .collect()
        };
        let ks_end = synthesis_samples.div_ceil(2) as u64;
        let kr_end = record_samples.div_ceil(2) as u64;
        // each synthesis band's mean square per line (0 outside the roughness' bands)
        let share = |index: i32| -> f64 {
            bands
                .position(crate::spectrum::ThirdOctaveBand::at(index))
                .map_or(0.0, |p| {
                    let m = lines_in(index, dfs, ks_end).len();
                    if m == 0 {
                        0.0
                    } else {
                        roughness.mean_squares()[p] / m as f64
                    }
                })
        };
        let g2 = |f: f64| -> Result<f64> {
            Ok(self
                .transfer(2.0 * std::f64::consts::PI * f)?
                .force_n_per_m
                .norm_sqr())
        };
        let mut ms = Vec::with_capacity(bands.len());
        for (b, r2) in bands.bands().zip(roughness.mean_squares()) {
            let record_lines = lines_in(b.index(), dfr, kr_end);
            let own = lines_in(b.index(), dfs, ks_end);
            if record_lines.len() > 64 || own.len() > 64 || synthesis_samples == record_samples {
                // leakage negligible (or none): the band's own lines, as the synthesis shares them
                let g = if own.is_empty() || *r2 == 0.0 {
                    0.0
                } else if own.len() > 64 {
                    self.band_average(b, |t| t.force_n_per_m)?
                } else {
                    let mut sum = 0.0;
                    for &k in &own {
                        sum += g2(k as f64 * dfs)?;
                    }
                    sum / own.len() as f64
                };
                ms.push(r2 * g);
                continue;
            }
            // the record's lines of this band receive every nearby synthesis line's energy
            let mut total = 0.0;
            for index in b.index() - 3..=b.index() + 3 {
                let p = share(index);
                if p == 0.0 {
                    continue;
                }
                for k in lines_in(index, dfs, ks_end) {
                    let fk = k as f64 * dfs;
                    total += p * g2(fk)? * leakage(fk / sample_rate_hz, &record_lines, nr);
                }
            }
            ms.push(total);
        }
        BandSpectrum::from_mean_squares(bands, ms, Reference::Force)
    }

    /// One-third-octave spectrum of the wheel displacement (dB re 1 µm) for a roughness band
    /// spectrum.
    ///
    /// # Errors
    /// As [`LinearCoupling::force_spectrum`].
    pub fn wheel_spectrum(&self, roughness: &BandSpectrum) -> Result<BandSpectrum> {
        self.band_response(roughness, Reference::Displacement, |t| t.wheel)
    }

    /// One-third-octave spectrum of the rail displacement (dB re 1 µm) for a roughness band
    /// spectrum.
    ///
    /// # Errors
    /// As [`LinearCoupling::force_spectrum`].
    pub fn rail_spectrum(&self, roughness: &BandSpectrum) -> Result<BandSpectrum> {
        self.band_response(roughness, Reference::Displacement, |t| t.rail)
    }

    fn band_response(
        &self,
        roughness: &BandSpectrum,
        reference: Reference,
        g: impl Fn(&Transfer) -> Complex64,
    ) -> Result<BandSpectrum> {
        check_displacement(roughness)?;
        let bands = roughness.bands();
        let ms = bands
            .bands()
            .zip(roughness.mean_squares())
            .map(|(b, r2)| Ok(r2 * self.band_average(b, &g)?))
            .collect::<Result<Vec<f64>>>()?;
        BandSpectrum::response_of(bands, ms, reference, "roughness")
    }
}

/// The wheel's receptance `aw` and the track's `ar` at `omega` must be finite. Within the crate's
/// frequencies ([`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ)), where every model of the crate
/// is finite, a model that returns ±∞ or NaN is named as the one at fault (a user's model,
/// before its value is lost in `S`); outside them (a free wheel at 0 Hz) the frequency is.
fn check_models(omega: f64, aw: Complex64, ar: Complex64) -> Result<()> {
    for (name, a) in [("wheel", aw), ("track", ar)] {
        if !(a.re.is_finite() && a.im.is_finite()) {
            let reason = format!("the {name}'s receptance there is {a:e} m/N");
            let f_hz = omega / (2.0 * std::f64::consts::PI);
            return Err(if crate::limits::FREQUENCY_HZ.contains(&f_hz) {
                Error::input(
                    name,
                    format!("its receptance at {omega:e} rad/s is {a:e} m/N, must be finite"),
                )
            } else {
                Error::param("omega_rad_per_s", omega, reason)
            });
        }
    }
    Ok(())
}

pub(crate) fn check_displacement(s: &BandSpectrum) -> Result<()> {
    if s.reference() != Reference::Displacement {
        return Err(Error::input(
            "roughness",
            "must be a displacement spectrum (dB re 1 µm)",
        ));
    }
    Ok(())
}

/// The checks of [`LinearCoupling::force_spectrum_of_record`]'s arguments.
fn check_record_args(
    roughness: &BandSpectrum,
    synthesis_samples: usize,
    record_samples: usize,
    sample_rate_hz: f64,
) -> Result<()> {
    validate::positive("sample_rate_hz", sample_rate_hz)?;
    for (name, n) in [
        ("synthesis_samples", synthesis_samples),
        ("record_samples", record_samples),
    ] {
        if n < 2 {
            return Err(Error::param(name, n as f64, "must be at least 2"));
        }
    }
    if record_samples > synthesis_samples {
        return Err(Error::param(
            "record_samples",
            record_samples as f64,
            format!("must not exceed synthesis_samples ({synthesis_samples})"),
        ));
    }
    if roughness.reference() != Reference::Displacement {
        return Err(Error::input(
            "roughness",
            "must be a displacement spectrum (dB re 1 µm)",
        ));
    }
    Ok(())
}

/// The share of a line at `x = f/f_s` (unit mean square, random phase) that a record of `n`
/// samples puts on its lines `record_lines`: Σ_m (|D_N(x − m/N)|² + |D_N(x + m/N)|²) / N².
fn leakage(x: f64, record_lines: &[u64], n: f64) -> f64 {
    record_lines
        .iter()
        .map(|&m| {
            let y = m as f64 / n;
            fejer(x - y, n) + fejer(x + y, n)
        })
        .sum()
}

/// The Fejér kernel `|D_N(x)|² / N² = sin²(π N x) / (N² sin²(π x))`, 1 at integer `x`.
fn fejer(x: f64, n: f64) -> f64 {
    let s = (std::f64::consts::PI * x).sin();
    if s.abs() < 1e-12 {
        1.0
    } else {
        ((std::f64::consts::PI * n * x).sin() / (n * s)).powi(2)
    }
}

/// `(1/Δf) ∫_band h(f) df` by the midpoint rule on 64 points.
pub(crate) fn band_average(band: ThirdOctaveBand, h: impl Fn(f64) -> f64) -> f64 {
    band_averages(band, |f| [h(f)])[0]
}

/// [`band_average`] of several integrands that share their work, each point evaluated once.
pub(crate) fn band_averages<const N: usize>(
    band: ThirdOctaveBand,
    h: impl Fn(f64) -> [f64; N],
) -> [f64; N] {
    let (lo, hi) = (band.lower_hz(), band.upper_hz());
    let n = 64;
    let df = (hi - lo) / n as f64;
    let mut sum = [0.0; N];
    for i in 0..n {
        for (s, v) in sum.iter_mut().zip(h(lo + (i as f64 + 0.5) * df)) {
            *s += v;
        }
    }
    sum.map(|s| s / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::BandSet;
    use crate::system::FnReceptance;

    /// Wheel mass on a contact spring on a rigid rail: F/r = −1/(α_w + α_c) has its resonance
    /// at √(k_H/M).
    #[test]
    fn mass_on_contact_spring_resonance() {
        let m = 600.0;
        let k = 1.44e9;
        let wheel = crate::wheel::RigidWheel::new(m).unwrap();
        let rigid = FnReceptance(|_w: f64| Complex64::new(0.0, 0.0));
        let c = LinearCoupling::new(&wheel, &rigid, k).unwrap();
        let w0 = (k / m).sqrt();
        assert!(c.total_receptance(w0).norm() < 1e-12 * c.contact_receptance_m_per_n());
        assert!(c.transfer(w0).is_err()); // an undamped resonance: no finite response
                                          // quasi-static limit: the wheel follows the roughness
        let t = c.transfer(1.0).unwrap();
        assert!((t.wheel - 1.0).norm() < 1e-6);
        assert!(c.transfer(f64::NAN).is_err());
    }

    #[test]
    fn band_force_spectrum_is_energy_averaged() {
        let wheel = crate::wheel::RigidWheel::default();
        let track = crate::track::TimoshenkoTrack::standard();
        let c = LinearCoupling::new(&wheel, &track, 1.4e9).unwrap();
        let bands = BandSet::new(100.0, 1000.0).unwrap();
        let r =
            BandSpectrum::from_levels_db(bands, vec![0.0; bands.len()], Reference::Displacement)
                .unwrap();
        let f = c.force_spectrum(&r).unwrap();
        for (b, ms) in bands.bands().zip(f.mean_squares()) {
            // slow oracle: 2000-point trapezoid over the band
            let n = 2000;
            let (lo, hi) = (b.lower_hz(), b.upper_hz());
            let mut acc = 0.0;
            for i in 0..=n {
                let fq = lo + (hi - lo) * i as f64 / n as f64;
                let w = if i == 0 || i == n { 0.5 } else { 1.0 };
                acc += w * c.transfer_hz(fq).unwrap().force_n_per_m.norm_sqr();
            }
            let oracle = 1e-12 * acc / n as f64;
            assert!((ms / oracle - 1.0).abs() < 1e-3, "{} Hz", b.nominal_hz());
        }
        let force_ref =
            BandSpectrum::from_levels_db(bands, vec![0.0; bands.len()], Reference::Force).unwrap();
        assert!(c.force_spectrum(&force_ref).is_err());
    }
}
