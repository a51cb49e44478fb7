//! Roughness time histories from band spectra (the paper's §2.2 procedure).

use super::RoughnessSpectrum;
use crate::error::{validate, Error, Result};
use crate::spectrum::{band_index_of, BandSet, BandSpectrum, Reference};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use realfft::RealFftPlanner;

/// Settings of a roughness synthesis.
///
/// ```
/// use wheelrail::roughness::{PaperRoughness, Synthesis};
/// let v = 100.0 / 3.6;
/// let spec = PaperRoughness::Moderate.spectrum(v).unwrap();
/// let r = spec.synthesize(&Synthesis::new(v, 20480.0, 20480, 1)).unwrap();
/// assert_eq!(r.samples().len(), 20480);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Synthesis {
    /// Rolling speed, m/s.
    pub speed_m_per_s: f64,
    /// Sample rate of the time history, Hz.
    pub sample_rate_hz: f64,
    /// Number of samples (the history is periodic with period `n_samples / sample_rate_hz`).
    pub n_samples: usize,
    /// Seed of the ChaCha8 generator that draws the phases.
    pub seed: u64,
    /// Frequency bands to synthesise; `None`: every band that lies wholly below the Nyquist
    /// frequency and holds at least one FFT line.
    pub bands: Option<BandSet>,
}

impl Synthesis {
    /// Settings with every resolvable band synthesised.
    pub fn new(speed_m_per_s: f64, sample_rate_hz: f64, n_samples: usize, seed: u64) -> Self {
        Self {
            speed_m_per_s,
            sample_rate_hz,
            n_samples,
            seed,
            bands: None,
        }
    }

    /// The same settings restricted to `bands`.
    pub fn with_bands(mut self, bands: BandSet) -> Self {
        self.bands = Some(bands);
        self
    }
}

/// A sampled, periodic roughness time history r(t), m (positive for an indentation).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RoughnessHistory {
    sample_rate_hz: f64,
    samples: Vec<f64>,
}

impl RoughnessHistory {
    /// From samples (m) at a sample rate (Hz).
    ///
    /// # Errors
    /// Empty or non-finite samples, non-positive sample rate.
    pub fn new(sample_rate_hz: f64, samples: Vec<f64>) -> Result<Self> {
        validate::positive("sample_rate_hz", sample_rate_hz)?;
        validate::finite_slice("samples", &samples)?;
        Ok(Self {
            sample_rate_hz,
            samples,
        })
    }

    /// Sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Samples, m.
    pub fn samples(&self) -> &[f64] {
        &self.samples
    }

    /// Period (record length), s.
    pub fn period_s(&self) -> f64 {
        self.samples.len() as f64 / self.sample_rate_hz
    }

    /// Root-mean-square value, m.
    pub fn rms_m(&self) -> f64 {
        (self.samples.iter().map(|r| r * r).sum::<f64>() / self.samples.len() as f64).sqrt()
    }

    /// r(t), linearly interpolated and repeated periodically (the synthesised history is
    /// periodic by construction).
    pub fn value_at(&self, t_s: f64) -> f64 {
        let n = self.samples.len();
        let mut pos = t_s * self.sample_rate_hz;
        if !(0.0..n as f64).contains(&pos) {
            pos = pos.rem_euclid(n as f64);
        }
        let i = (pos as usize).min(n - 1);
        let frac = pos - i as f64;
        let j = if i + 1 == n { 0 } else { i + 1 };
        self.samples[i] + frac * (self.samples[j] - self.samples[i])
    }

    /// One-third-octave band spectrum of the history, dB re 1 µm.
    ///
    /// # Errors
    /// As [`BandSpectrum::from_signal`].
    pub fn band_spectrum(&self, bands: BandSet) -> Result<BandSpectrum> {
        BandSpectrum::from_signal(
            &self.samples,
            self.sample_rate_hz,
            bands,
            Reference::Displacement,
        )
    }
}

impl RoughnessSpectrum {
    /// Synthesises a roughness time history at a speed: each frequency band's mean square (from
    /// the spectrum at `λ = v/f_m`) is shared equally among the FFT lines the band holds, each
    /// line gets an independent uniformly random phase, and an inverse real FFT gives
    /// `r(t) = Σ A_k cos(2π f_k t + φ_k)`.
    ///
    /// The same settings and seed always give the same history.
    ///
    /// # Errors
    /// Non-positive speed or sample rate, zero samples, a band set above the Nyquist frequency.
    pub fn synthesize(&self, s: &Synthesis) -> Result<RoughnessHistory> {
        validate::positive("speed_m_per_s", s.speed_m_per_s)?;
        validate::positive("sample_rate_hz", s.sample_rate_hz)?;
        if !(2..=1 << 28).contains(&s.n_samples) {
            return Err(Error::InvalidInput {
                name: "n_samples",
                reason: format!("is {}, must be 2 … 2^28", s.n_samples),
            });
        }
        let n = s.n_samples;
        let df = s.sample_rate_hz / n as f64;
        let nyquist = s.sample_rate_hz / 2.0;
        let bands = match s.bands {
            Some(b) => {
                if b.upper_hz() > nyquist {
                    return Err(Error::InvalidInput {
                        name: "bands",
                        reason: format!(
                            "reach {:.1} Hz, above the Nyquist frequency {nyquist:.1} Hz",
                            b.upper_hz()
                        ),
                    });
                }
                b
            }
            None => {
                let first = band_index_of(df);
                let mut last = band_index_of(nyquist);
                while crate::spectrum::ThirdOctaveBand::new(last).upper_hz() > nyquist {
                    last -= 1;
                }
                BandSet::from_indices(first, last)?
            }
        };
        // lines strictly below Nyquist (the Nyquist line of an even record stays empty)
        let n_lines = n.div_ceil(2);
        let per_band = {
            let mut counts = vec![0usize; bands.len()];
            for k in 1..n_lines {
                let i = band_index_of(k as f64 * df);
                if (bands.first_index()..=bands.last_index()).contains(&i) {
                    counts[(i - bands.first_index()) as usize] += 1;
                }
            }
            counts
        };
        let target = self.to_frequency_bands(s.speed_m_per_s, bands)?;
        let mut rng = ChaCha8Rng::seed_from_u64(s.seed);
        let mut planner = RealFftPlanner::<f64>::new();
        let ifft = planner.plan_fft_inverse(n);
        let mut spectrum = ifft.make_input_vec();
        for (k, x) in spectrum.iter_mut().enumerate().take(n_lines).skip(1) {
            // draw a phase for every line so that the phases do not depend on the band choice
            let phase = 2.0 * std::f64::consts::PI * rng.random::<f64>();
            let i = band_index_of(k as f64 * df);
            if !(bands.first_index()..=bands.last_index()).contains(&i) {
                continue;
            }
            let b = (i - bands.first_index()) as usize;
            let amplitude = (2.0 * target.mean_squares()[b] / per_band[b] as f64).sqrt();
            *x = Complex64::from_polar(amplitude / 2.0, phase);
        }
        let mut out = ifft.make_output_vec();
        ifft.process(&mut spectrum, &mut out)
            .map_err(|e| Error::InvalidInput {
                name: "synthesis",
                reason: e.to_string(),
            })?;
        RoughnessHistory::new(s.sample_rate_hz, out)
    }

    /// Synthesises a roughness *profile* r(x) along the running surface at spacing `dx_m` (m),
    /// `n_samples` long: the same procedure in the space domain (wavelength bands directly).
    ///
    /// # Errors
    /// As [`RoughnessSpectrum::synthesize`].
    pub fn synthesize_profile(
        &self,
        dx_m: f64,
        n_samples: usize,
        seed: u64,
    ) -> Result<RoughnessHistory> {
        validate::positive("dx_m", dx_m)?;
        // a profile is the time history at 1 m/s
        self.synthesize(&Synthesis::new(1.0, 1.0 / dx_m, n_samples, seed))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roughness::PaperRoughness;
    use crate::spectrum::lines_per_band;

    #[test]
    fn synthesised_band_levels_match_target_within_0_1_db() {
        let v = 100.0 / 3.6;
        let fs = 20480.0;
        let n = 8192; // 0.4 s: 2.5 Hz lines, the 50 Hz band holds 4–5
        let bands = BandSet::new(50.0, 5000.0).unwrap();
        for case in PaperRoughness::ALL {
            let spec = case.spectrum(v).unwrap();
            let target = spec.to_frequency_bands(v, bands).unwrap();
            let r = spec.synthesize(&Synthesis::new(v, fs, n, 42)).unwrap();
            let got = r.band_spectrum(bands).unwrap();
            let lines = lines_per_band(n, fs, bands);
            for ((d, b), l) in got
                .difference_db(&target)
                .unwrap()
                .iter()
                .zip(bands.bands())
                .zip(lines)
            {
                if l >= 4 {
                    assert!(d.abs() < 0.1, "{:?} {} Hz: {d} dB", case, b.nominal_hz());
                }
            }
        }
    }

    #[test]
    fn seeds_change_the_signal_not_the_levels() {
        let v = 30.0;
        let spec = PaperRoughness::Corrugated.spectrum(v).unwrap();
        let bands = BandSet::new(100.0, 5000.0).unwrap();
        let a = spec
            .synthesize(&Synthesis::new(v, 16384.0, 16384, 1))
            .unwrap();
        let a2 = spec
            .synthesize(&Synthesis::new(v, 16384.0, 16384, 1))
            .unwrap();
        let b = spec
            .synthesize(&Synthesis::new(v, 16384.0, 16384, 2))
            .unwrap();
        assert_eq!(a, a2, "same seed must reproduce the same history");
        let max_diff = a
            .samples()
            .iter()
            .zip(b.samples())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            max_diff > 0.5 * a.rms_m(),
            "different seeds, nearly equal signals"
        );
        let la = a.band_spectrum(bands).unwrap();
        let lb = b.band_spectrum(bands).unwrap();
        for d in la.difference_db(&lb).unwrap() {
            assert!(d.abs() < 1e-6);
        }
    }

    #[test]
    fn interpolation_and_periodicity() {
        let h = RoughnessHistory::new(10.0, vec![0.0, 1.0, 0.0, -1.0]).unwrap();
        assert!((h.value_at(0.05) - 0.5).abs() < 1e-12);
        assert!((h.value_at(0.4 + 0.05) - 0.5).abs() < 1e-12);
        assert!((h.value_at(0.35) - (-0.5)).abs() < 1e-12);
        assert!((h.value_at(-0.05) - (-0.5)).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_are_rejected() {
        let spec = PaperRoughness::Moderate.spectrum(27.0).unwrap();
        assert!(spec
            .synthesize(&Synthesis::new(0.0, 1000.0, 100, 0))
            .is_err());
        assert!(spec
            .synthesize(&Synthesis::new(27.0, -1.0, 100, 0))
            .is_err());
        assert!(spec
            .synthesize(&Synthesis::new(27.0, 1000.0, 0, 0))
            .is_err());
        let s =
            Synthesis::new(27.0, 1000.0, 100, 0).with_bands(BandSet::new(50.0, 5000.0).unwrap());
        assert!(spec.synthesize(&s).is_err());
        assert!(spec.synthesize_profile(0.0, 100, 0).is_err());
    }
}
