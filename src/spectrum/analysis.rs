//! Band levels of sampled signals and of narrow-band spectra.

use super::{band_index_of, BandSet, BandSpectrum, Reference, ThirdOctaveBand};
use crate::error::{validate, Error, Result};
use num_complex::Complex64;
use realfft::RealFftPlanner;

/// One-sided narrow-band mean-square spectrum of a real record.
///
/// Returns `(frequencies_hz, mean_squares)` for the FFT lines `k = 0 … N/2` (line spacing
/// `f_s/N`): `P_0 = |X_0|²/N²`, `P_k = 2|X_k|²/N²` for `0 < k < N/2`, `P_{N/2} = |X_{N/2}|²/N²`
/// (even `N`). By Parseval the lines sum to the signal's mean square over the record.
///
/// ```
/// use wheelrail::spectrum::narrowband_mean_squares;
/// let fs = 1000.0;
/// let x: Vec<f64> = (0..1000).map(|n| 2.0 * (2.0 * std::f64::consts::PI * 50.0 * n as f64 / fs).sin()).collect();
/// let (f, p) = narrowband_mean_squares(&x, fs).unwrap();
/// assert_eq!(f[50], 50.0);
/// assert!((p[50] - 2.0).abs() < 1e-9); // amplitude 2 -> mean square 2
/// ```
///
/// # Errors
/// Empty or non-finite signal, or one longer than one FFT may be
/// ([`MAX_FFT_SAMPLES`](crate::limits::MAX_FFT_SAMPLES), or
/// [`MAX_FFT_SAMPLES_OTHER`](crate::limits::MAX_FFT_SAMPLES_OTHER) for a length with a prime
/// factor above 7), or so large that its mean square overflows; non-positive sample rate.
pub fn narrowband_mean_squares(
    signal: &[f64],
    sample_rate_hz: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let mut scratch = SpectrumScratch::of(signal, sample_rate_hz)?;
    scratch.narrowband(sample_rate_hz)?;
    Ok((scratch.frequencies_hz, scratch.mean_squares))
}

/// The checks of [`narrowband_mean_squares`] on its arguments.
fn check_signal(signal: &[f64], sample_rate_hz: f64) -> Result<()> {
    validate::positive("sample_rate_hz", sample_rate_hz)?;
    validate::finite_slice("signal", signal)?;
    // a line spacing that underflows would put every line at 0 Hz
    if !(sample_rate_hz / signal.len() as f64).is_normal() {
        return Err(Error::param(
            "sample_rate_hz",
            sample_rate_hz,
            format!(
                "gives a line spacing f_s/N (N = {}) below the smallest normal number",
                signal.len()
            ),
        ));
    }
    crate::limits::check_fft_len("signal", signal.len()).map(drop)
}

/// The FFT plans (cached by length) and the buffers of a spectrum, kept by a thread that
/// analyses many records (a sweep's points), so that each record allocates and plans nothing
/// the previous one had. The results are those of fresh buffers, bit for bit: a plan depends
/// on the length alone.
#[derive(Default)]
pub(crate) struct SpectrumScratch {
    pub(crate) planner: RealFftPlanner<f64>,
    /// The record to analyse (overwritten by the FFT).
    pub(crate) input: Vec<f64>,
    pub(crate) spectrum: Vec<Complex64>,
    pub(crate) fft_scratch: Vec<Complex64>,
    frequencies_hz: Vec<f64>,
    mean_squares: Vec<f64>,
}

impl SpectrumScratch {
    /// A fresh scratch holding a copy of `signal`, checked before the copy: an absurd length is
    /// refused without allocating for it.
    fn of(signal: &[f64], sample_rate_hz: f64) -> Result<Self> {
        check_signal(signal, sample_rate_hz)?;
        let mut scratch = Self::default();
        scratch.input.extend_from_slice(signal);
        Ok(scratch)
    }

    /// [`narrowband_mean_squares`] of the record in `input`, into `frequencies_hz` and
    /// `mean_squares`.
    fn narrowband(&mut self, sample_rate_hz: f64) -> Result<()> {
        check_signal(&self.input, sample_rate_hz)?;
        let n = self.input.len();
        let fft = self.planner.plan_fft_forward(n);
        self.spectrum.clear();
        self.spectrum.resize(n / 2 + 1, Complex64::default());
        self.fft_scratch
            .resize(fft.get_scratch_len(), Complex64::default());
        fft.process_with_scratch(&mut self.input, &mut self.spectrum, &mut self.fft_scratch)
            .map_err(|e| Error::input("signal", e.to_string()))?;
        let df = sample_rate_hz / n as f64;
        let last = self.spectrum.len() - 1;
        self.mean_squares.clear();
        self.mean_squares
            .extend(self.spectrum.iter().enumerate().map(|(k, x)| {
                let single = k == 0 || (n.is_multiple_of(2) && k == last);
                let factor = if single { 1.0 } else { 2.0 };
                factor * (x.norm() / n as f64).powi(2)
            }));
        if self.mean_squares.iter().any(|v| !v.is_finite()) {
            return Err(Error::input(
                "signal",
                "is too large: its mean square overflows",
            ));
        }
        self.frequencies_hz.clear();
        self.frequencies_hz
            .extend((0..self.spectrum.len()).map(|k| k as f64 * df));
        Ok(())
    }

    /// [`BandSpectrum::from_signal`] of the record in `input`.
    pub(crate) fn band_spectrum(
        &mut self,
        sample_rate_hz: f64,
        bands: BandSet,
        reference: Reference,
    ) -> Result<BandSpectrum> {
        check_bands_resolved(self.input.len(), sample_rate_hz, bands)?;
        self.narrowband(sample_rate_hz)?;
        let sums = band_sums(&self.frequencies_hz, &self.mean_squares, bands)?;
        // the signal is what a level out of range comes from
        BandSpectrum::from_mean_squares(bands, sums, reference)
            .map_err(|e| Error::input("signal", format!("gives band levels out of range: {e}")))
    }
}

/// Sums narrow-band lines `(frequencies_hz[k], mean_squares[k])` into one-third-octave bands: each
/// line is counted once, in the band whose `[lower, upper)` interval contains it. Lines outside
/// the band set are ignored.
///
/// # Errors
/// Length mismatch, empty or non-finite input, negative mean squares.
pub fn band_sums(frequencies_hz: &[f64], mean_squares: &[f64], bands: BandSet) -> Result<Vec<f64>> {
    validate::finite_slice("frequencies_hz", frequencies_hz)?;
    validate::finite_slice("mean_squares", mean_squares)?;
    validate::same_len("mean_squares", mean_squares.len(), frequencies_hz.len())?;
    let mut out = vec![0.0; bands.len()];
    for (&f, &p) in frequencies_hz.iter().zip(mean_squares) {
        if p < 0.0 {
            return Err(Error::input(
                "mean_squares",
                format!("line at {f:e} Hz is negative"),
            ));
        }
        if f <= 0.0 {
            continue;
        }
        let i = band_index_of(f);
        if (bands.first_index()..=bands.last_index()).contains(&i) {
            out[(i - bands.first_index()) as usize] += p;
        }
    }
    Ok(out)
}

/// Number of FFT lines `k f_s/N`, `k = 1 … N/2`, of a record of `n_samples` at `sample_rate_hz`
/// that fall in each band (the bands [`band_sums`] assigns them to), counted in closed form.
///
/// ```
/// use wheelrail::spectrum::{lines_per_band, BandSet};
/// let n = lines_per_band(8192, 8192.0, BandSet::new(800.0, 1250.0)?)?; // 1 Hz lines
/// assert_eq!(n.iter().sum::<usize>(), (1412.5f64 - 707.9).ceil() as usize);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// A non-positive sample rate or an empty record.
pub fn lines_per_band(n_samples: usize, sample_rate_hz: f64, bands: BandSet) -> Result<Vec<usize>> {
    validate::positive("sample_rate_hz", sample_rate_hz)?;
    if n_samples == 0 {
        return Err(Error::input("signal", "must not be empty"));
    }
    let df = sample_rate_hz / n_samples as f64;
    let k_max = (n_samples / 2) as u64;
    let first = |i: i32| first_line_in_or_above(i, df, k_max);
    Ok(bands
        .bands()
        .map(|b| (first(b.index() + 1) - first(b.index())) as usize)
        .collect())
}

/// The smallest `k ≥ 1` (at most `k_max + 1`) whose line `k df` lies in band `index` or above.
fn first_line_in_or_above(index: i32, df: f64, k_max: u64) -> u64 {
    let est = (ThirdOctaveBand::at(index).lower_hz() / df).ceil();
    let mut k = if est.is_finite() {
        est.clamp(1.0, k_max as f64 + 1.0) as u64
    } else if est > 0.0 {
        k_max + 1
    } else {
        1
    };
    // rounding of the estimate is at most a line or two either way
    for _ in 0..8 {
        if k > 1 && band_index_of((k - 1) as f64 * df) >= index {
            k -= 1;
        } else {
            break;
        }
    }
    for _ in 0..8 {
        if k <= k_max && band_index_of(k as f64 * df) < index {
            k += 1;
        } else {
            break;
        }
    }
    k
}

impl BandSpectrum {
    /// One-third-octave band spectrum of a sampled record (rectangular window, the whole record):
    /// each band holds the mean square of the record's content in that band, so that the bands
    /// of a record covering all its energy add up to its mean square (Parseval).
    ///
    /// Remove any static part (e.g. the preload) first if it is not wanted in the lowest line.
    ///
    /// ```
    /// use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
    /// let fs = 8192.0;
    /// let x: Vec<f64> = (0..8192).map(|n| (2.0 * std::f64::consts::PI * 1000.0 * n as f64 / fs).cos()).collect();
    /// let s = BandSpectrum::from_signal(&x, fs, BandSet::new(800.0, 1250.0).unwrap(), Reference::Force).unwrap();
    /// assert!((s.mean_squares()[1] - 0.5).abs() < 1e-9); // all in the 1 kHz band
    /// ```
    ///
    /// # Errors
    /// Empty or non-finite signal, non-positive sample rate, bands above the Nyquist frequency, or
    /// a band that holds no FFT line (record too short for it).
    pub fn from_signal(
        signal: &[f64],
        sample_rate_hz: f64,
        bands: BandSet,
        reference: Reference,
    ) -> Result<Self> {
        check_bands_resolved(signal.len(), sample_rate_hz, bands)?;
        SpectrumScratch::of(signal, sample_rate_hz)?.band_spectrum(sample_rate_hz, bands, reference)
    }

    /// One-third-octave band spectrum from narrow-band lines (frequency, mean square).
    ///
    /// # Errors
    /// As [`band_sums`].
    pub fn from_lines(
        frequencies_hz: &[f64],
        mean_squares: &[f64],
        bands: BandSet,
        reference: Reference,
    ) -> Result<Self> {
        let sums = band_sums(frequencies_hz, mean_squares, bands)?;
        BandSpectrum::from_mean_squares(bands, sums, reference)
    }
}

/// Checks that a record of `n_samples` at `sample_rate_hz` resolves every band of `bands`:
/// the highest band lies below the Nyquist frequency and every band holds at least one line.
///
/// # Errors
/// [`Error::InvalidInput`] naming the band and the minimum sample rate or record length needed.
pub fn check_bands_resolved(n_samples: usize, sample_rate_hz: f64, bands: BandSet) -> Result<()> {
    check_bands_resolved_as("signal", n_samples, sample_rate_hz, bands)
}

/// [`check_bands_resolved`], its errors about the record's length naming `record` (the
/// parameter that sets it: `duration_s`, `samples`, …).
pub(crate) fn check_bands_resolved_as(
    record: &str,
    n_samples: usize,
    sample_rate_hz: f64,
    bands: BandSet,
) -> Result<()> {
    validate::positive("sample_rate_hz", sample_rate_hz)?;
    if n_samples == 0 {
        return Err(Error::input(record, "must not be empty"));
    }
    if bands.upper_hz() > sample_rate_hz / 2.0 {
        return Err(Error::input(
            "bands",
            format!(
                "highest band reaches {:e} Hz, above the Nyquist frequency {:e} Hz; \
                 use a sample rate of at least {:e} Hz",
                bands.upper_hz(),
                sample_rate_hz / 2.0,
                2.0 * bands.upper_hz()
            ),
        ));
    }
    let lines = lines_per_band(n_samples, sample_rate_hz, bands)?;
    if let Some((b, _)) = bands.bands().zip(&lines).find(|(_, n)| **n == 0) {
        return Err(Error::input(
            record,
            format!(
                "record of {:e} s holds no FFT line in the {} Hz band; it must last at least {:e} s",
                n_samples as f64 / sample_rate_hz,
                b.nominal_hz(),
                1.0 / b.bandwidth_hz()
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::f64::consts::PI;

    /// Slow, obviously correct oracle: the DFT by its definition.
    fn naive_dft_power(x: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..=n / 2)
            .map(|k| {
                let (mut re, mut im) = (0.0, 0.0);
                for (j, v) in x.iter().enumerate() {
                    let ph = -2.0 * PI * (k * j) as f64 / n as f64;
                    re += v * ph.cos();
                    im += v * ph.sin();
                }
                let single = k == 0 || (n.is_multiple_of(2) && k == n / 2);
                (if single { 1.0 } else { 2.0 }) * (re * re + im * im) / (n * n) as f64
            })
            .collect()
    }

    #[test]
    fn fft_path_matches_naive_dft() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for n in [64usize, 100, 127, 256] {
            let x: Vec<f64> = (0..n).map(|_| rng.random::<f64>() - 0.5).collect();
            let (_, p) = narrowband_mean_squares(&x, 1000.0).unwrap();
            let q = naive_dft_power(&x);
            assert_eq!(p.len(), q.len());
            for (a, b) in p.iter().zip(&q) {
                assert!(
                    (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                    "n = {n}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn parseval_all_lines_sum_to_mean_square() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for n in [1000usize, 1001] {
            let x: Vec<f64> = (0..n).map(|_| rng.random::<f64>() - 0.3).collect();
            let ms = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
            let (_, p) = narrowband_mean_squares(&x, 2000.0).unwrap();
            let total: f64 = p.iter().sum();
            assert!((total - ms).abs() < 1e-12 * ms);
        }
    }

    #[test]
    fn band_sums_cover_every_line_once() {
        let fs = 20480.0;
        let n = 20480;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let x: Vec<f64> = (0..n).map(|_| rng.random::<f64>() - 0.5).collect();
        let (f, p) = narrowband_mean_squares(&x, fs).unwrap();
        // bands 1.25 Hz .. 8 kHz cover every line from 1 Hz up to 8.9 kHz
        let bands = BandSet::new(1.25, 8000.0).unwrap();
        let sums = band_sums(&f, &p, bands).unwrap();
        let direct: f64 = f
            .iter()
            .zip(&p)
            .filter(|(f, _)| **f >= bands.lower_hz() && **f < bands.upper_hz())
            .map(|(_, p)| p)
            .sum();
        let total: f64 = sums.iter().sum();
        assert!((total - direct).abs() < 1e-12 * direct);
        let counted: usize = lines_per_band(n, fs, bands).unwrap().iter().sum();
        // and per band against a direct count
        let per = lines_per_band(n, fs, bands).unwrap();
        for (b, c) in bands.bands().zip(&per) {
            let direct = (1..=n / 2)
                .filter(|k| band_index_of(*k as f64 * fs / n as f64) == b.index())
                .count();
            assert_eq!(*c, direct, "{} Hz", b.nominal_hz());
        }
        // an absurd sample rate is answered at once
        assert_eq!(
            lines_per_band(1000, 1e300, bands)
                .unwrap()
                .iter()
                .sum::<usize>(),
            0
        );
        let expected = f
            .iter()
            .filter(|f| **f >= bands.lower_hz() && **f < bands.upper_hz())
            .count();
        assert_eq!(counted, expected);
    }

    #[test]
    fn unresolved_bands_are_reported() {
        let bands = BandSet::new(50.0, 5000.0).unwrap();
        let e = check_bands_resolved(1000, 8000.0, bands).unwrap_err();
        assert!(e.to_string().contains("Nyquist"), "{e}");
        // absurd sizes are answered in closed form, at once
        assert!(check_bands_resolved(usize::MAX, 1e300, bands).is_err());
        assert!(check_bands_resolved(usize::MAX, 2e4, bands).is_ok());
        let e = check_bands_resolved(100, 20000.0, bands).unwrap_err();
        assert!(e.to_string().contains("50 Hz band"), "{e}");
        assert!(narrowband_mean_squares(&[], 1000.0).is_err());
        assert!(narrowband_mean_squares(&[1.0], 0.0).is_err());
    }
}
