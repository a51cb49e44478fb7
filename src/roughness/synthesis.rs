//! Roughness time histories from band spectra (the paper's §2.2 procedure).

use super::RoughnessSpectrum;
use crate::error::{validate, Error, Result};
use crate::limits::{MAX_BAND_INDEX, MAX_SYNTHESIS_SAMPLES, MIN_BAND_INDEX};
use crate::spectrum::{
    band_index_of, check_bands_resolved_as, BandSet, BandSpectrum, Reference, SpectrumScratch,
    ThirdOctaveBand,
};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Settings of a roughness synthesis: speed, sample rate, number of samples, seed, and
/// optionally the bands to synthesise.
///
/// ```
/// use wheelrail::roughness::{PaperRoughness, Synthesis};
/// let v = 100.0 / 3.6;
/// let spec = PaperRoughness::Moderate.spectrum(v)?;
/// let synth = Synthesis::builder().speed_m_per_s(v).sample_rate_hz(20_480.0).samples(20_480).seed(1).build()?;
/// let r = spec.synthesize(&synth)?;
/// assert_eq!(r.samples().len(), 20480);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    p: SynthesisBuilder,
}

/// Builder of a [`Synthesis`]; also its configuration form
/// `{"speed_m_per_s": 27.8, "sample_rate_hz": 20480, "samples": 20480, "seed": 1, "bands": null}`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SynthesisBuilder {
    speed_m_per_s: f64,
    sample_rate_hz: f64,
    samples: usize,
    seed: u64,
    #[cfg_attr(feature = "serde", serde(default))]
    bands: Option<BandSet>,
    #[cfg_attr(feature = "serde", serde(default))]
    amplitudes: Amplitudes,
}

/// How a synthesis draws each FFT line's amplitude.
///
/// Configuration form: `"deterministic"` or `"gaussian"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Amplitudes {
    /// The paper's §2.2 procedure (the default): every line carries exactly its share of the
    /// band's mean square, with a random phase, so a band of the whole period has exactly the
    /// target level in every realisation.
    #[default]
    Deterministic,
    /// A Gaussian random process: every line's mean square is an exponential variable whose
    /// mean is that share (a Rayleigh amplitude with a random phase), as a measured record of a
    /// random roughness. A band's level then scatters from realisation to realisation as the
    /// χ² interval of [`BandEstimate`](crate::spectrum::BandEstimate) states.
    Gaussian,
}

impl Default for SynthesisBuilder {
    /// NaN speed and sample rate (both must be set), no samples, seed 0, every resolvable band.
    fn default() -> Self {
        Self {
            speed_m_per_s: f64::NAN,
            sample_rate_hz: f64::NAN,
            samples: 0,
            seed: 0,
            bands: None,
            amplitudes: Amplitudes::Deterministic,
        }
    }
}

impl SynthesisBuilder {
    setters! {
        /// Rolling speed, m/s.
        speed_m_per_s: f64,
        /// Sample rate of the time history, Hz.
        sample_rate_hz: f64,
        /// Number of samples (the history is periodic with period `samples / sample_rate_hz`).
        samples: usize,
        /// Seed of the ChaCha8 generator that draws the phases.
        seed: u64,
        /// How each line's amplitude is drawn (default: the paper's deterministic amplitudes;
        /// [`Amplitudes::Gaussian`] draws the phases from another stream of the same seed).
        amplitudes: Amplitudes,
    }

    /// Synthesise only `bands` (default: every band from the one holding the first FFT line up
    /// to the highest that lies wholly below the Nyquist frequency; those among them too narrow
    /// to hold a line stay empty). Each band given must hold a line below the Nyquist frequency.
    #[must_use]
    pub fn bands(mut self, bands: BandSet) -> Self {
        self.bands = Some(bands);
        self
    }

    /// Validates the settings.
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S), a sample rate outside
    /// `(0, 1 GHz]`, fewer than 2 or more than [`MAX_SYNTHESIS_SAMPLES`] samples (or
    /// [`MAX_FFT_SAMPLES_OTHER`](crate::limits::MAX_FFT_SAMPLES_OTHER) for a count with a prime
    /// factor above 7), bands above the Nyquist frequency or holding no FFT line.
    pub fn build(self) -> Result<Synthesis> {
        validate::in_limits(
            "speed_m_per_s",
            self.speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        validate::in_range("sample_rate_hz", self.sample_rate_hz, 1e-6, 1e9)?;
        if self.samples < 2 {
            return Err(Error::param(
                "samples",
                self.samples as f64,
                "must be at least 2",
            ));
        }
        crate::limits::check("samples", self.samples, MAX_SYNTHESIS_SAMPLES, "samples")?;
        crate::limits::check_fft_len("samples", self.samples)?;
        if let Some(b) = self.bands {
            let nyquist = self.sample_rate_hz / 2.0;
            if b.upper_hz() > nyquist {
                return Err(Error::input(
                    "bands",
                    format!(
                        "reach {:e} Hz, above the Nyquist frequency {nyquist:e} Hz",
                        b.upper_hz()
                    ),
                ));
            }
            // a band without a line would silently lose its energy
            check_bands_resolved_as("samples", self.samples, self.sample_rate_hz, b)?;
        }
        Ok(Synthesis { p: self })
    }
}

impl Synthesis {
    /// A builder (speed and sample rate must be set).
    pub fn builder() -> SynthesisBuilder {
        SynthesisBuilder::default()
    }
    /// Rolling speed, m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.p.speed_m_per_s
    }
    /// Sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.p.sample_rate_hz
    }
    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.p.samples
    }
    /// The seed.
    pub fn seed(&self) -> u64 {
        self.p.seed
    }
    /// How each line's amplitude is drawn.
    pub fn amplitudes(&self) -> Amplitudes {
        self.p.amplitudes
    }
    /// The same settings with another seed.
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.p.seed = seed;
        self
    }
    /// The bands synthesised (explicitly chosen ones, or every resolvable band).
    pub fn bands(&self) -> Result<BandSet> {
        if let Some(b) = self.p.bands {
            return Ok(b);
        }
        let df = self.p.sample_rate_hz / self.p.samples as f64;
        let nyquist = self.p.sample_rate_hz / 2.0;
        let first = band_index_of(df).max(MIN_BAND_INDEX);
        let mut last = band_index_of(nyquist).min(MAX_BAND_INDEX);
        if ThirdOctaveBand::at(last).upper_hz() > nyquist {
            last -= 1;
        }
        BandSet::from_indices(first, last).map_err(|_| {
            Error::param(
                "samples",
                self.p.samples as f64,
                "too few samples to hold a whole one-third-octave band",
            )
        })
    }
}

impl TryFrom<SynthesisBuilder> for Synthesis {
    type Error = Error;
    fn try_from(b: SynthesisBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<Synthesis> for SynthesisBuilder {
    fn from(s: Synthesis) -> Self {
        s.p
    }
}
serde_via!(Synthesis, SynthesisBuilder);

/// A sampled, periodic roughness time history r(t), m (positive for an indentation).
/// Configuration form: `{"sample_rate_hz": 20480, "samples": […]}`.
#[derive(Debug, Clone, PartialEq)]
pub struct RoughnessHistory {
    sample_rate_hz: f64,
    samples: Vec<f64>,
}

impl RoughnessHistory {
    /// From samples (m) at a sample rate (Hz).
    ///
    /// # Errors
    /// Empty or non-finite samples or samples beyond ±1 m, more than [`MAX_SYNTHESIS_SAMPLES`]
    /// samples, a sample rate outside `(0, 1 GHz]`.
    pub fn new(sample_rate_hz: f64, samples: Vec<f64>) -> Result<Self> {
        validate::in_range("sample_rate_hz", sample_rate_hz, 1e-6, 1e9)?;
        validate::finite_slice("samples", &samples)?;
        validate::max_len("samples", samples.len(), MAX_SYNTHESIS_SAMPLES, "samples")?;
        if let Some((i, v)) = samples.iter().enumerate().find(|(_, v)| v.abs() > 1.0) {
            return Err(Error::input(
                "samples",
                format!("entry {i} is {v:e} m, beyond ±1 m"),
            ));
        }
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
    /// periodic by construction); NaN for a non-finite time.
    pub fn value_at(&self, t_s: f64) -> f64 {
        let n = self.samples.len();
        let mut pos = t_s * self.sample_rate_hz;
        if !(0.0..n as f64).contains(&pos) {
            // wrap the time first: `t × fs` overflows for huge finite times
            let p = self.period_s();
            // within the first repetition `t − p` is exact (Sterbenz) and is `t mod p`, bit for
            // bit, without the remainder's cost (a run's settling makes it longer than one period)
            let wrapped = if t_s >= p && t_s < p + p {
                t_s - p
            } else {
                t_s.rem_euclid(p)
            };
            pos = wrapped * self.sample_rate_hz;
            if !(0.0..n as f64).contains(&pos) {
                pos = pos.rem_euclid(n as f64);
            }
        }
        let i = (pos as usize).min(n - 1);
        let frac = pos - i as f64;
        let j = if i + 1 == n { 0 } else { i + 1 };
        self.samples[i] + frac * (self.samples[j] - self.samples[i])
    }

    /// The samples' allocation, for the next synthesis of a sweep.
    pub(crate) fn into_samples(self) -> Vec<f64> {
        self.samples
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
    /// A synthesis too short to hold a whole band, or a band asked for that holds no line below
    /// the Nyquist frequency; a history beyond ±1 m.
    pub fn synthesize(&self, s: &Synthesis) -> Result<RoughnessHistory> {
        self.synthesize_with(s, &mut SpectrumScratch::default(), Vec::new())
    }

    /// [`RoughnessSpectrum::synthesize`] with a thread's FFT plans and buffers, into `out`'s
    /// allocation.
    pub(crate) fn synthesize_with(
        &self,
        s: &Synthesis,
        scratch: &mut SpectrumScratch,
        mut out: Vec<f64>,
    ) -> Result<RoughnessHistory> {
        let n = s.samples();
        let df = s.sample_rate_hz() / n as f64;
        let bands = s.bands()?;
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
        // bands asked for must each get a line, or their energy is silently lost (the
        // settings' check counts the Nyquist line too, which a synthesis leaves empty); the
        // default bands start at the first line, and those of them too narrow for a line stay
        // empty
        let empty = bands.bands().zip(&per_band).find(|(_, c)| **c == 0);
        if let (Some((b, _)), Some(_)) = (empty, s.p.bands) {
            return Err(Error::input(
                "samples",
                format!(
                    "{n} samples at {:e} Hz give no line below the Nyquist frequency in the {} Hz band",
                    s.sample_rate_hz(),
                    b.nominal_hz()
                ),
            ));
        }
        let target = self.to_frequency_bands(s.speed_m_per_s(), bands)?;
        let mut rng = ChaCha8Rng::seed_from_u64(s.seed());
        let ifft = scratch.planner.plan_fft_inverse(n);
        let spectrum = &mut scratch.spectrum;
        spectrum.clear();
        spectrum.resize(n / 2 + 1, Complex64::default());
        for (k, x) in spectrum.iter_mut().enumerate().take(n_lines).skip(1) {
            // draw a phase for every line so that the phases do not depend on the band choice
            let phase = 2.0 * std::f64::consts::PI * rng.random::<f64>();
            // an exponential variable of mean 1: the line's share of the band's mean square
            let share = match s.p.amplitudes {
                Amplitudes::Deterministic => 1.0,
                // 1 − u lies in (0, 1]: its logarithm is finite
                Amplitudes::Gaussian => -(1.0 - rng.random::<f64>()).ln(),
            };
            let i = band_index_of(k as f64 * df);
            if !(bands.first_index()..=bands.last_index()).contains(&i) {
                continue;
            }
            let b = (i - bands.first_index()) as usize;
            let amplitude = (2.0 * share * target.mean_squares()[b] / per_band[b] as f64).sqrt();
            *x = Complex64::from_polar(amplitude / 2.0, phase);
        }
        out.clear();
        out.resize(n, 0.0);
        let fft_scratch = &mut scratch.fft_scratch;
        fft_scratch.resize(ifft.get_scratch_len(), Complex64::default());
        ifft.process_with_scratch(spectrum, &mut out, fft_scratch)
            .map_err(|e| Error::input("synthesis", e.to_string()))?;
        // a history beyond ±1 m comes from the spectrum's levels, not from the samples asked for
        RoughnessHistory::new(s.sample_rate_hz(), out).map_err(|e| match e.parameter() {
            Some("samples") => Error::input(
                "spectrum",
                format!(
                    "gives a roughness history the crate refuses ({e}): its levels are too high"
                ),
            ),
            _ => e,
        })
    }

    /// Synthesises a roughness *profile* r(x) along the running surface at spacing `dx_m` (m),
    /// `n_samples` long: the same procedure in the space domain (wavelength bands directly).
    ///
    /// # Errors
    /// As [`RoughnessSpectrum::synthesize`]; a spacing outside `[1 nm, 1 km]`.
    pub fn synthesize_profile(
        &self,
        dx_m: f64,
        n_samples: usize,
        seed: u64,
    ) -> Result<RoughnessHistory> {
        validate::in_range("dx_m", dx_m, 1e-9, 1e3)?;
        // a profile is the time history at 1 m/s
        let s = Synthesis::builder()
            .speed_m_per_s(1.0)
            .sample_rate_hz(1.0 / dx_m)
            .samples(n_samples)
            .seed(seed)
            .build()?;
        self.synthesize(&s)
    }
}

/// The serialised form of a [`RoughnessHistory`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RoughnessHistorySpec {
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Samples, m.
    pub samples: Vec<f64>,
}

impl TryFrom<RoughnessHistorySpec> for RoughnessHistory {
    type Error = Error;
    fn try_from(s: RoughnessHistorySpec) -> Result<Self> {
        RoughnessHistory::new(s.sample_rate_hz, s.samples)
    }
}
impl From<RoughnessHistory> for RoughnessHistorySpec {
    fn from(h: RoughnessHistory) -> Self {
        RoughnessHistorySpec {
            sample_rate_hz: h.sample_rate_hz,
            samples: h.samples,
        }
    }
}
serde_via!(RoughnessHistory, RoughnessHistorySpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::roughness::PaperRoughness;
    use crate::spectrum::lines_per_band;

    /// `value_at`'s shortcut for the first repetition is the remainder, bit for bit.
    #[test]
    fn first_repetition_shortcut_is_the_remainder() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..100_000 {
            let p = 10f64.powf(rng.random_range(-4.0..4.0));
            let t = p * rng.random_range(1.0..2.0);
            let t = if t < p + p { t } else { p };
            assert_eq!(
                (t - p).to_bits(),
                t.rem_euclid(p).to_bits(),
                "t {t:e} p {p:e}"
            );
        }
        // the edges: t = p, the float below 2p
        let p = 0.25f64;
        let below = f64::from_bits((p + p).to_bits() - 1);
        for t in [p, below] {
            assert_eq!((t - p).to_bits(), t.rem_euclid(p).to_bits());
        }
    }

    fn synth(v: f64, fs: f64, n: usize, seed: u64) -> Result<Synthesis> {
        Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(fs)
            .samples(n)
            .seed(seed)
            .build()
    }

    #[test]
    fn synthesised_band_levels_match_target_within_0_1_db() {
        let v = 100.0 / 3.6;
        let fs = 20480.0;
        let n = 8192; // 0.4 s: 2.5 Hz lines, the 50 Hz band holds 4–5
        let bands = BandSet::new(50.0, 5000.0).unwrap();
        for case in PaperRoughness::ALL {
            let spec = case.spectrum(v).unwrap();
            let target = spec.to_frequency_bands(v, bands).unwrap();
            let r = spec.synthesize(&synth(v, fs, n, 42).unwrap()).unwrap();
            let got = r.band_spectrum(bands).unwrap();
            let lines = lines_per_band(n, fs, bands).unwrap();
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
            .synthesize(&synth(v, 16384.0, 16384, 1).unwrap())
            .unwrap();
        let a2 = spec
            .synthesize(&synth(v, 16384.0, 16384, 1).unwrap())
            .unwrap();
        let b = spec
            .synthesize(&synth(v, 16384.0, 16384, 2).unwrap())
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
        assert!(synth(0.0, 1000.0, 100, 0).is_err());
        assert!(synth(27.0, -1.0, 100, 0).is_err());
        assert!(synth(27.0, 1000.0, 0, 0).is_err());
        assert!(synth(27.0, 1000.0, usize::MAX, 0).is_err());
        let b = Synthesis::builder()
            .speed_m_per_s(27.0)
            .sample_rate_hz(1000.0)
            .samples(100);
        assert!(b
            .bands(BandSet::new(50.0, 5000.0).unwrap())
            .build()
            .is_err());
        let spec = PaperRoughness::Moderate.spectrum(27.0).unwrap();
        assert!(spec.synthesize_profile(0.0, 100, 0).is_err());
        // too short for any band
        assert!(spec
            .synthesize(&synth(27.0, 1000.0, 2, 0).unwrap())
            .is_err());
    }
}
