//! Roughness spectra in one-third-octave *wavelength* bands, their conversion to frequency bands
//! at a speed, built-in spectra and the synthesis of roughness time histories.
//!
//! # Model
//! Roughness levels are `L = 20 log10(r_rms,band / 1 µm)` per one-third-octave wavelength band, as
//! TWINS, ISO 3095 and EN 15610 state them. At speed `v` a wavelength `λ` excites frequency
//! `f = v / λ`. Constant-percentage bands map onto constant-percentage bands, so a band level is
//! preserved and only its centre moves; to evaluate the spectrum on the standard frequency bands the
//! levels are interpolated linearly in `log λ` (no bandwidth correction), the convention of
//! TWINS-type tools and of the crate's reference values. Outside the tabulated wavelengths the
//! roughness is taken to be zero (no energy is invented).
//!
//! Interpolating levels does not conserve the mean square of a *narrow-band* roughness
//! (corrugation, a tone) when the speed puts its band between two frequency-band centres: a
//! 63 mm tone read at 80 km/h loses nearly all its energy in the interpolation.
//! [`RoughnessSpectrum::to_frequency_bands_conserving`] maps energy instead (the table as a
//! level per third octave, constant in `log λ` around each entry, each frequency band receiving
//! the energy of the wavelengths it covers); the two agree exactly when the band centres align.
//!
//! The time history is synthesised as in the paper (§2.2): an equivalent narrow-band spectrum with
//! random phase on every FFT line, inverse real FFT. Each band's mean square is shared equally
//! among the FFT lines it holds, so the synthesised band levels equal the target exactly (up to
//! rounding) whatever the line count.

mod builtin;
pub mod measured;
mod synthesis;

pub use builtin::{BrakeType, PaperRoughness};
pub use measured::{
    LimitComparison, MeasuredRoughness, ProfileAnalysis, ProfileAnalysisSpec, Verdict,
    ISO3095_LONGEST_M, ISO3095_SHORTEST_M,
};
pub use synthesis::{
    Amplitudes, RoughnessHistory, RoughnessHistorySpec, Synthesis, SynthesisBuilder,
};

use crate::error::{validate, Error, Result};
use crate::limits::MAX_SPECTRUM_ENTRIES;
use crate::spectrum::{BandSet, BandSpectrum, Reference};

/// A one-third octave in decades (base-10 bands).
const THIRD_OCTAVE_DECADES: f64 = 0.1;

/// Admissible roughness levels, dB re 1 µm (−300 dB to 130 dB ≈ 3 m).
const LEVEL_RANGE_DB: (f64, f64) = (-300.0, 130.0);
/// Admissible wavelengths, m.
const WAVELENGTH_RANGE_M: (f64, f64) = (1e-9, 1e6);

/// A roughness spectrum: levels in dB re 1 µm at one-third-octave wavelength band centres.
///
/// Configuration form: `{"wavelengths_m": […], "levels_db": […]}`.
///
/// ```
/// use wheelrail::roughness::RoughnessSpectrum;
/// let iso = RoughnessSpectrum::iso3095_limit();
/// let v = 100.0 / 3.6; // 100 km/h
/// let r = iso.rms_m(v, 250.0, 5000.0)?;
/// assert!(r > 1e-6 && r < 10e-6);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RoughnessSpectrum {
    /// Band-centre wavelengths, m, strictly decreasing.
    wavelengths_m: Vec<f64>,
    /// Levels, dB re 1 µm.
    levels_db: Vec<f64>,
}

impl RoughnessSpectrum {
    /// From band-centre wavelengths (m, any order, distinct) and levels (dB re 1 µm).
    ///
    /// # Errors
    /// Empty, non-finite or mismatched inputs; wavelengths outside 1 nm – 1000 km or repeated;
    /// levels outside −300 … 130 dB; more than [`MAX_SPECTRUM_ENTRIES`] entries.
    pub fn new(wavelengths_m: Vec<f64>, levels_db: Vec<f64>) -> Result<Self> {
        validate::finite_slice("wavelengths_m", &wavelengths_m)?;
        validate::finite_slice("levels_db", &levels_db)?;
        validate::same_len("levels_db", levels_db.len(), wavelengths_m.len())?;
        validate::max_len(
            "wavelengths_m",
            wavelengths_m.len(),
            MAX_SPECTRUM_ENTRIES,
            "entries",
        )?;
        for (i, w) in wavelengths_m.iter().enumerate() {
            validate::in_range(
                &format!("wavelengths_m[{i}]"),
                *w,
                WAVELENGTH_RANGE_M.0,
                WAVELENGTH_RANGE_M.1,
            )?;
        }
        for (i, l) in levels_db.iter().enumerate() {
            validate::in_range(
                &format!("levels_db[{i}]"),
                *l,
                LEVEL_RANGE_DB.0,
                LEVEL_RANGE_DB.1,
            )?;
        }
        let mut pairs: Vec<(f64, f64)> = wavelengths_m.into_iter().zip(levels_db).collect();
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        if let Some(w) = pairs.windows(2).find(|w| w[0].0.total_cmp(&w[1].0).is_eq()) {
            return Err(Error::param("wavelengths_m", w[0].0, "appears twice"));
        }
        Ok(Self {
            wavelengths_m: pairs.iter().map(|p| p.0).collect(),
            levels_db: pairs.iter().map(|p| p.1).collect(),
        })
    }

    /// A roughness given on frequency bands at `speed_m_per_s` (e.g. an equivalent roughness,
    /// dB re 1 µm) as a spectrum on wavelength bands: the band at centre `f` is the wavelength
    /// band at `λ = V / f` with the same level (constant-percentage bands map onto
    /// constant-percentage bands). Bands without energy (or below −300 dB) are left out. Written by
    /// [`csv::roughness_spectrum_to_csv`](crate::csv::roughness_spectrum_to_csv), it reads back
    /// as a scenario's `roughness_csv`.
    ///
    /// ```
    /// use wheelrail::roughness::RoughnessSpectrum;
    /// use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
    /// let f = BandSpectrum::from_levels_db(BandSet::new(100.0, 1000.0)?, vec![3.0; 11], Reference::Displacement)?;
    /// let r = RoughnessSpectrum::from_frequency_bands(&f, 20.0)?;
    /// assert!((r.wavelengths_m()[0] - 0.2).abs() < 1e-12); // 20 m/s at 100 Hz
    /// assert!((r.level_at_wavelength_db(0.02).unwrap() - 3.0).abs() < 1e-9);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A spectrum that is not a displacement (dB re 1 µm) or has no energy; a speed outside
    /// [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S); a level or wavelength out of range.
    pub fn from_frequency_bands(spectrum: &BandSpectrum, speed_m_per_s: f64) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        if spectrum.reference() != Reference::Displacement {
            return Err(Error::input("spectrum", "must be a roughness (dB re 1 µm)"));
        }
        let (w, l): (Vec<f64>, Vec<f64>) = spectrum
            .bands()
            .bands()
            .zip(spectrum.levels_db())
            .filter(|(_, l)| l.is_finite() && *l >= LEVEL_RANGE_DB.0)
            .map(|(b, l)| (speed_m_per_s / b.center_hz(), l))
            .unzip();
        if w.is_empty() {
            return Err(Error::input("spectrum", "has no energy in any band"));
        }
        Self::new(w, l)
    }

    /// From levels on the standard one-third-octave wavelength bands given by their nominal
    /// wavelengths in millimetres (2000, 1600, …, 1.0, 0.8 mm); the exact base-10 centre
    /// `10^(−x/10)` m nearest each nominal value is used.
    ///
    /// # Errors
    /// As [`RoughnessSpectrum::new`].
    pub fn from_nominal_mm(nominal_mm: &[f64], levels_db: &[f64]) -> Result<Self> {
        validate::finite_slice("nominal_mm", nominal_mm)?;
        let exact = nominal_mm
            .iter()
            .map(|mm| {
                validate::positive("nominal_mm", *mm)?;
                let x = (-10.0 * (mm * 1e-3).log10()).round();
                Ok(10f64.powf(-x / 10.0))
            })
            .collect::<Result<Vec<f64>>>()?;
        Self::new(exact, levels_db.to_vec())
    }

    /// Band-centre wavelengths, m, longest first.
    pub fn wavelengths_m(&self) -> &[f64] {
        &self.wavelengths_m
    }

    /// Levels, dB re 1 µm, in the order of [`RoughnessSpectrum::wavelengths_m`].
    pub fn levels_db(&self) -> &[f64] {
        &self.levels_db
    }

    /// Level at wavelength `lambda_m`, interpolated linearly in `log λ`; `None` outside the
    /// tabulated range.
    pub fn level_at_wavelength_db(&self, lambda_m: f64) -> Option<f64> {
        let w = &self.wavelengths_m;
        let n = w.len();
        let tol = 1e-9;
        if !(lambda_m.is_finite() && lambda_m > 0.0) {
            return None;
        }
        if lambda_m > w[0] * (1.0 + tol) || lambda_m < w[n - 1] * (1.0 - tol) {
            return None;
        }
        if n == 1 {
            return Some(self.levels_db[0]);
        }
        // first index with w[i] <= lambda (w decreasing)
        let i = w.partition_point(|&x| x > lambda_m).clamp(1, n - 1);
        let (x0, x1) = (w[i - 1].ln(), w[i].ln());
        let t = ((lambda_m.ln() - x0) / (x1 - x0)).clamp(0.0, 1.0);
        Some(self.levels_db[i - 1] + t * (self.levels_db[i] - self.levels_db[i - 1]))
    }

    /// The spectrum on one-third-octave *frequency* bands at `speed_m_per_s` (dB re 1 µm); bands
    /// whose wavelength `v/f_m` lies outside the table carry no energy. Levels are interpolated
    /// at the band centres (the [module](self)'s convention), which loses the energy of a
    /// narrow-band roughness between band centres: see
    /// [`RoughnessSpectrum::to_frequency_bands_conserving`].
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
    pub fn to_frequency_bands(&self, speed_m_per_s: f64, bands: BandSet) -> Result<BandSpectrum> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let ms = bands
            .bands()
            .map(|b| {
                self.level_at_wavelength_db(speed_m_per_s / b.center_hz())
                    .map_or(0.0, |l| 1e-12 * 10f64.powf(l / 10.0))
            })
            .collect();
        BandSpectrum::from_mean_squares(bands, ms, Reference::Displacement)
    }

    /// The spectrum on one-third-octave *frequency* bands at `speed_m_per_s` (dB re 1 µm) with
    /// the mean square conserved: each frequency band holds the energy of the table over the
    /// wavelengths `v/f` it covers (the table a level per third octave, constant in `log λ`
    /// from each entry to the geometric midpoints to its neighbours, and half a third octave
    /// beyond the first and last). Equal to [`RoughnessSpectrum::to_frequency_bands`] when the
    /// band centres align; for a narrow-band roughness between band centres, the energy it
    /// keeps is shared between the two bands it straddles.
    ///
    /// ```
    /// use wheelrail::roughness::RoughnessSpectrum;
    /// use wheelrail::spectrum::BandSet;
    /// // a single 63 mm tone of 0.707 µm r.m.s. (−3 dB): its r.m.s. over 250–5000 Hz is the same
    /// // at any speed that puts it inside the range, on a band centre or between two
    /// let tone = RoughnessSpectrum::from_nominal_mm(&[80.0, 63.0, 50.0], &[-200.0, -3.0103, -200.0])?;
    /// let bands = BandSet::new(250.0, 5000.0)?;
    /// for kmh in [80.0, 85.0, 90.0, 95.0, 100.0] {
    ///     let r = tone.to_frequency_bands_conserving(kmh / 3.6, bands)?.rms();
    ///     assert!((r / 0.7071e-6 - 1.0).abs() < 1e-3, "{kmh} km/h: {r}");
    /// }
    /// // interpolating the levels loses it between band centres
    /// assert!(tone.rms_m(80.0 / 3.6, 250.0, 5000.0)? < 0.1e-6);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
    pub fn to_frequency_bands_conserving(
        &self,
        speed_m_per_s: f64,
        bands: BandSet,
    ) -> Result<BandSpectrum> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let cells = self.cells();
        let log_v = speed_m_per_s.log10();
        let ms = bands
            .bands()
            .map(|b| {
                // the band's wavelengths in log10: [log v − log f_upper, log v − log f_lower]
                let (lo, hi) = (log_v - b.upper_hz().log10(), log_v - b.lower_hz().log10());
                cells
                    .iter()
                    .map(|&(c_lo, c_hi, e)| {
                        let overlap = hi.min(c_hi) - lo.max(c_lo);
                        if overlap > 0.0 {
                            e * overlap / THIRD_OCTAVE_DECADES
                        } else {
                            0.0
                        }
                    })
                    .sum::<f64>()
            })
            .collect();
        BandSpectrum::from_mean_squares(bands, ms, Reference::Displacement)
    }

    /// The table as cells of constant level per one-third octave in `log10 λ`: `(lower, upper,
    /// mean square per third octave in m²)`, shortest wavelength last.
    fn cells(&self) -> Vec<(f64, f64, f64)> {
        let u: Vec<f64> = self.wavelengths_m.iter().map(|w| w.log10()).collect();
        let n = u.len();
        (0..n)
            .map(|i| {
                let upper = if i == 0 {
                    u[0] + 0.5 * THIRD_OCTAVE_DECADES
                } else {
                    0.5 * (u[i - 1] + u[i])
                };
                let lower = if i + 1 == n {
                    u[n - 1] - 0.5 * THIRD_OCTAVE_DECADES
                } else {
                    0.5 * (u[i] + u[i + 1])
                };
                (lower, upper, 1e-12 * 10f64.powf(self.levels_db[i] / 10.0))
            })
            .collect()
    }

    /// The wavelengths the table covers, m: from half a third octave below its shortest entry to
    /// half a third octave above its longest (where
    /// [`RoughnessSpectrum::to_frequency_bands_conserving`] finds energy).
    pub fn wavelength_range_m(&self) -> (f64, f64) {
        let w = &self.wavelengths_m;
        let half = 10f64.powf(0.5 * THIRD_OCTAVE_DECADES);
        (w[w.len() - 1] / half, w[0] * half)
    }

    /// Root-mean-square roughness over the frequency bands `low_hz..=high_hz` at
    /// `speed_m_per_s`, m: `1e-6 · sqrt(Σ 10^(L_i/10))` (e.g. 250–5000 Hz, the paper's r_rms).
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S), an empty band range.
    pub fn rms_m(&self, speed_m_per_s: f64, low_hz: f64, high_hz: f64) -> Result<f64> {
        Ok(self
            .to_frequency_bands(speed_m_per_s, BandSet::new(low_hz, high_hz)?)?
            .rms())
    }

    /// The same shape with every level raised by `offset_db`.
    ///
    /// # Errors
    /// A non-finite offset, or one that takes a level outside −300 … 130 dB.
    pub fn shifted_db(&self, offset_db: f64) -> Result<Self> {
        validate::finite("offset_db", offset_db)?;
        let levels_db: Vec<f64> = self.levels_db.iter().map(|l| l + offset_db).collect();
        if levels_db
            .iter()
            .any(|l| !(LEVEL_RANGE_DB.0..=LEVEL_RANGE_DB.1).contains(l))
        {
            return Err(Error::param(
                "offset_db",
                offset_db,
                "takes a level outside −300 … 130 dB re 1 µm",
            ));
        }
        Ok(Self {
            wavelengths_m: self.wavelengths_m.clone(),
            levels_db,
        })
    }

    /// The same shape scaled so that its r.m.s. over `low_hz..=high_hz` at `speed_m_per_s`
    /// equals `target_rms_m`.
    ///
    /// ```
    /// use wheelrail::roughness::{BrakeType, RoughnessSpectrum};
    /// let v = 100.0 / 3.6;
    /// let s = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock)
    ///     .scaled_to_rms(7.6e-6, v, 250.0, 5000.0).unwrap();
    /// assert!((s.rms_m(v, 250.0, 5000.0).unwrap() - 7.6e-6).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// A target outside `(0, 1]` m; a speed outside `(0, 1000]` m/s; a spectrum with no energy in
    /// the range; a scale that takes a level outside −300 … 130 dB.
    pub fn scaled_to_rms(
        &self,
        target_rms_m: f64,
        speed_m_per_s: f64,
        low_hz: f64,
        high_hz: f64,
    ) -> Result<Self> {
        validate::in_range("target_rms_m", target_rms_m, 1e-15, 1.0)?;
        let now = self.rms_m(speed_m_per_s, low_hz, high_hz)?;
        if now <= 0.0 {
            return Err(Error::input(
                "roughness spectrum",
                format!("has no energy between {low_hz:e} and {high_hz:e} Hz at this speed"),
            ));
        }
        self.shifted_db(20.0 * (target_rms_m / now).log10())
            .map_err(|_| {
                Error::param(
                    "target_rms_m",
                    target_rms_m,
                    "needs a level outside −300 … 130 dB",
                )
            })
    }

    /// Incoherent (energy) sum with another spectrum, e.g. wheel + rail roughness:
    /// `L = 10 log10(10^(L1/10) + 10^(L2/10))`, on this spectrum's wavelengths (the other one
    /// interpolated; where it is undefined it adds nothing).
    ///
    /// # Errors
    /// A sum above the 130 dB a spectrum may hold (the sum of two levels near the limit).
    pub fn combine_incoherent(&self, other: &Self) -> Result<Self> {
        let levels_db = self
            .wavelengths_m
            .iter()
            .zip(&self.levels_db)
            .map(|(w, l)| match other.level_at_wavelength_db(*w) {
                Some(m) => 10.0 * (10f64.powf(l / 10.0) + 10f64.powf(m / 10.0)).log10(),
                None => *l,
            })
            .collect();
        Self::new(self.wavelengths_m.clone(), levels_db)
    }
}

/// The serialised form of a [`RoughnessSpectrum`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RoughnessSpectrumSpec {
    /// Band-centre wavelengths, m.
    pub wavelengths_m: Vec<f64>,
    /// Levels, dB re 1 µm.
    pub levels_db: Vec<f64>,
}

impl TryFrom<RoughnessSpectrumSpec> for RoughnessSpectrum {
    type Error = Error;
    fn try_from(s: RoughnessSpectrumSpec) -> Result<Self> {
        RoughnessSpectrum::new(s.wavelengths_m, s.levels_db)
    }
}
impl From<RoughnessSpectrum> for RoughnessSpectrumSpec {
    fn from(r: RoughnessSpectrum) -> Self {
        RoughnessSpectrumSpec {
            wavelengths_m: r.wavelengths_m,
            levels_db: r.levels_db,
        }
    }
}
serde_via!(RoughnessSpectrum, RoughnessSpectrumSpec);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_in_log_wavelength() {
        let s = RoughnessSpectrum::new(vec![0.1, 0.01], vec![10.0, -10.0]).unwrap();
        assert_eq!(s.level_at_wavelength_db(0.1), Some(10.0));
        // a quarter of the way in log λ
        assert!((s.level_at_wavelength_db(10f64.powf(-1.25)).unwrap() - 5.0).abs() < 1e-9);
        assert!((s.level_at_wavelength_db(10f64.powf(-1.5)).unwrap()).abs() < 1e-9);
        assert_eq!(s.level_at_wavelength_db(0.2), None);
        assert_eq!(s.level_at_wavelength_db(0.001), None);
    }

    #[test]
    fn band_levels_are_preserved_under_speed_change() {
        // A level tabulated at λ appears unchanged at f = v/λ, whatever the speed.
        let s = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock);
        for v in [10.0, 27.0, 40.0] {
            let bands = BandSet::new(100.0, 2000.0).unwrap();
            let fb = s.to_frequency_bands(v, bands).unwrap();
            for (b, l) in bands.bands().zip(fb.levels_db()) {
                let expect = s.level_at_wavelength_db(v / b.center_hz()).unwrap();
                assert!((l - expect).abs() < 1e-9);
            }
        }
        // at speeds that put the band centres on the table's, both mappings agree
        let bands = BandSet::new(100.0, 2000.0).unwrap();
        for k in [10i32, 13, 15, 17] {
            let v = 10f64.powf(k as f64 / 10.0);
            let a = s.to_frequency_bands(v, bands).unwrap();
            let b = s.to_frequency_bands_conserving(v, bands).unwrap();
            for (x, y) in a.levels_db().iter().zip(b.levels_db()) {
                assert!((x - y).abs() < 1e-9, "{v}: {x} vs {y}");
            }
        }
    }

    /// Slow oracle: the energy of the table between two wavelengths by sampling the cells'
    /// density on a fine grid in log λ.
    fn energy_between(s: &RoughnessSpectrum, lam_lo: f64, lam_hi: f64) -> f64 {
        let (a, b) = (lam_lo.log10(), lam_hi.log10());
        let n = 200_000;
        let du = (b - a) / n as f64;
        let u: Vec<f64> = s.wavelengths_m.iter().map(|w| w.log10()).collect();
        (0..n)
            .map(|k| {
                let x = a + (k as f64 + 0.5) * du;
                // the entry nearest in log λ, within half a third octave of the ends
                let (i, d) = u
                    .iter()
                    .enumerate()
                    .map(|(i, ui)| (i, (ui - x).abs()))
                    .min_by(|p, q| p.1.total_cmp(&q.1))
                    .unwrap();
                let inside = x <= u[0] + 0.05 && x >= u[u.len() - 1] - 0.05;
                if inside && d.is_finite() {
                    1e-12 * 10f64.powf(s.levels_db[i] / 10.0) * du / 0.1
                } else {
                    0.0
                }
            })
            .sum()
    }

    #[test]
    fn energy_is_conserved_at_any_speed() {
        let s = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock);
        let bands = BandSet::new(50.0, 5000.0).unwrap();
        for v in [9.7, 13.3, 27.0, 33.333, 41.0] {
            let fb = s.to_frequency_bands_conserving(v, bands).unwrap();
            for (b, ms) in bands.bands().zip(fb.mean_squares()) {
                let oracle = energy_between(&s, v / b.upper_hz(), v / b.lower_hz());
                assert!(
                    (ms - oracle).abs() <= 1e-4 * oracle.max(1e-30),
                    "{v} m/s, {} Hz: {ms} vs {oracle}",
                    b.nominal_hz()
                );
            }
        }
        // a tone keeps its energy over the bands that cover it, whatever the speed
        let tone = RoughnessSpectrum::new(vec![0.05], vec![0.0]).unwrap();
        for v in [10.0, 11.0, 12.3, 14.9] {
            let total: f64 = tone
                .to_frequency_bands_conserving(v, BandSet::new(20.0, 2000.0).unwrap())
                .unwrap()
                .mean_squares()
                .iter()
                .sum();
            assert!((total / 1e-12 - 1.0).abs() < 1e-12, "{v}: {total}");
        }
    }

    #[test]
    fn incoherent_sum_of_equal_spectra_adds_3db() {
        let s = RoughnessSpectrum::iso3095_limit();
        let t = s.combine_incoherent(&s).unwrap();
        for (a, b) in s.levels_db().iter().zip(t.levels_db()) {
            assert!((b - a - 10.0 * 2f64.log10()).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_spectra_are_rejected() {
        assert!(RoughnessSpectrum::new(vec![], vec![]).is_err());
        assert!(RoughnessSpectrum::new(vec![0.1], vec![f64::NAN]).is_err());
        assert!(RoughnessSpectrum::new(vec![0.1, -0.1], vec![0.0, 0.0]).is_err());
        assert!(RoughnessSpectrum::new(vec![0.1, 0.1], vec![0.0, 0.0]).is_err());
        assert!(RoughnessSpectrum::new(vec![0.1], vec![0.0, 1.0]).is_err());
        assert!(RoughnessSpectrum::new(vec![0.1], vec![1e300]).is_err());
        assert!(RoughnessSpectrum::new(vec![5e-324], vec![0.0]).is_err());
        let s = RoughnessSpectrum::iso3095_limit();
        assert!(s.rms_m(0.0, 250.0, 5000.0).is_err());
        assert!(s.rms_m(-3.0, 250.0, 5000.0).is_err());
        assert!(s.scaled_to_rms(-1.0, 27.0, 250.0, 5000.0).is_err());
    }
}
