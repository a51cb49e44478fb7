//! Levels per one-third-octave band.

use super::{a_weighting_db, BandSet, ThirdOctaveBand};
use crate::error::{validate, Error, Result};

/// The reference quantity of a level in dB.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Reference {
    /// Force, dB re 1 N.
    Force,
    /// Displacement or roughness, dB re 1 µm (1e-6 m).
    Displacement,
    /// Velocity, dB re 1e-9 m/s.
    Velocity,
    /// Sound power, dB re 1 pW (1e-12 W). Levels of power are `10 log10(P/P_ref)`.
    SoundPower,
}

impl Reference {
    /// The reference value of the *mean square* (or of the power, for [`Reference::SoundPower`]),
    /// so that `L = 10 log10(ms / reference_mean_square)`.
    pub fn reference_mean_square(&self) -> f64 {
        match *self {
            Reference::Force => 1.0,
            Reference::Displacement => 1e-12,
            Reference::Velocity => 1e-18,
            Reference::SoundPower => 1e-12,
        }
    }
}

/// Mean-square values (or powers) per one-third-octave band, with their dB reference.
///
/// The type stores linear mean squares; levels are derived from them. Bands with no energy have a
/// level of −∞ dB, and operations that would turn such a band into NaN return an error instead.
///
/// ```
/// use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
/// let bands = BandSet::new(100.0, 125.0).unwrap();
/// let s = BandSpectrum::from_levels_db(bands, vec![60.0, 60.0], Reference::Force).unwrap();
/// assert!((s.overall_db() - 63.0103).abs() < 1e-3); // two equal bands add 3 dB
/// ```
///
/// Configuration form: `{"bands": {"low_hz": 50, "high_hz": 5000}, "reference": "force",
/// "mean_squares": […]}`.
#[derive(Debug, Clone, PartialEq)]
pub struct BandSpectrum {
    bands: BandSet,
    mean_squares: Vec<f64>,
    reference: Reference,
}

impl BandSpectrum {
    /// From mean-square values (SI units squared) per band.
    ///
    /// # Errors
    /// Length different from the band count; negative or non-finite entries; entries whose
    /// level would exceed 400 dB (their sum could overflow).
    pub fn from_mean_squares(
        bands: BandSet,
        mean_squares: Vec<f64>,
        reference: Reference,
    ) -> Result<Self> {
        validate::same_len("mean_squares", mean_squares.len(), bands.len())?;
        validate::finite_slice("mean_squares", &mean_squares)?;
        if let Some(v) = mean_squares.iter().find(|v| **v < 0.0) {
            return Err(Error::input(
                "mean_squares",
                format!("entry {v:e} is negative"),
            ));
        }
        let ceiling = reference.reference_mean_square() * 1e40;
        if let Some(v) = mean_squares.iter().find(|v| **v > ceiling) {
            return Err(Error::input(
                "mean_squares",
                format!("entry {v:e} is above 400 dB re the reference"),
            ));
        }
        Ok(Self {
            bands,
            mean_squares,
            reference,
        })
    }

    /// A spectrum the crate computed from the caller's `input` (a response to a roughness, a
    /// power from forces): an entry out of range is that input's, and the error names it.
    pub(crate) fn response_of(
        bands: BandSet,
        mean_squares: Vec<f64>,
        reference: Reference,
        input: &str,
    ) -> Result<Self> {
        Self::from_mean_squares(bands, mean_squares, reference).map_err(|e| match e {
            Error::InvalidInput { reason, .. } => Error::input(
                input,
                format!("gives a response out of range: its {reason}"),
            ),
            other => other,
        })
    }

    /// From levels in dB re `reference` per band.
    ///
    /// # Errors
    /// Length different from the band count; NaN levels or levels above 400 dB (−∞ is an empty
    /// band).
    pub fn from_levels_db(
        bands: BandSet,
        levels_db: Vec<f64>,
        reference: Reference,
    ) -> Result<Self> {
        validate::same_len("levels_db", levels_db.len(), bands.len())?;
        if let Some(v) = levels_db.iter().find(|v| v.is_nan() || **v > 400.0) {
            return Err(Error::input(
                "levels_db",
                format!("entry {v:e} is not a level (NaN or above 400 dB)"),
            ));
        }
        let r = reference.reference_mean_square();
        let mean_squares = levels_db.iter().map(|l| r * 10f64.powf(l / 10.0)).collect();
        Ok(Self {
            bands,
            mean_squares,
            reference,
        })
    }

    /// The bands.
    pub fn bands(&self) -> BandSet {
        self.bands
    }

    /// The dB reference.
    pub fn reference(&self) -> Reference {
        self.reference
    }

    /// Mean square per band, SI units squared.
    pub fn mean_squares(&self) -> &[f64] {
        &self.mean_squares
    }

    /// Level per band, dB re the reference (−∞ for an empty band).
    pub fn levels_db(&self) -> Vec<f64> {
        let r = self.reference.reference_mean_square();
        self.mean_squares
            .iter()
            .map(|m| 10.0 * (m / r).log10())
            .collect()
    }

    /// The level of one band, if it belongs to the set.
    pub fn level_db(&self, band: ThirdOctaveBand) -> Option<f64> {
        let r = self.reference.reference_mean_square();
        self.bands
            .position(band)
            .map(|i| 10.0 * (self.mean_squares[i] / r).log10())
    }

    /// Root-mean-square value over all bands (square root of the summed mean squares), SI units.
    pub fn rms(&self) -> f64 {
        self.mean_squares.iter().sum::<f64>().sqrt()
    }

    /// Overall level: energy sum over all bands, dB.
    pub fn overall_db(&self) -> f64 {
        10.0 * (self.mean_squares.iter().sum::<f64>() / self.reference.reference_mean_square())
            .log10()
    }

    /// Overall A-weighted level, `10 log10 Σ 10^((L_i + A_i)/10)`, dB(A).
    pub fn a_weighted_db(&self) -> f64 {
        // in logarithms: a spectrum of tiny energy must not underflow to −∞
        let r = self.reference.reference_mean_square();
        let levels: Vec<f64> = self
            .bands
            .bands()
            .zip(&self.mean_squares)
            .filter(|(_, m)| **m > 0.0)
            .map(|(b, m)| 10.0 * (m.log10() - r.log10()) + a_weighting_db(b.center_hz()))
            .collect();
        let top = levels.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if top == f64::NEG_INFINITY {
            return top;
        }
        top + 10.0
            * levels
                .iter()
                .map(|l| 10f64.powf((l - top) / 10.0))
                .sum::<f64>()
                .log10()
    }

    /// Energy (incoherent) sum of two spectra on the same bands and reference.
    ///
    /// # Errors
    /// Different band sets or references; a sum above 400 dB.
    pub fn add_incoherent(&self, other: &Self) -> Result<Self> {
        self.check_compatible(other)?;
        Self::from_mean_squares(
            self.bands,
            self.mean_squares
                .iter()
                .zip(&other.mean_squares)
                .map(|(a, b)| a + b)
                .collect(),
            self.reference,
        )
    }

    /// Level difference `self − other` per band, dB; the policy [`EmptyBands::Error`] of
    /// [`BandSpectrum::difference_db_with`].
    ///
    /// # Errors
    /// Different band sets or references, or a band that is empty in either spectrum (its
    /// difference would be undefined).
    pub fn difference_db(&self, other: &Self) -> Result<Vec<f64>> {
        self.check_compatible(other)?;
        self.bands
            .bands()
            .zip(self.mean_squares.iter().zip(&other.mean_squares))
            .map(|(band, (a, b))| {
                if *a > 0.0 && *b > 0.0 {
                    // a difference of logarithms: the ratio itself may underflow
                    Ok(10.0 * (a.log10() - b.log10()))
                } else {
                    Err(Error::input(
                        "spectrum",
                        format!(
                            "band {} Hz has no energy; its level difference is undefined",
                            band.nominal_hz()
                        ),
                    ))
                }
            })
            .collect()
    }

    /// Level difference `self − other` per band, dB, with an explicit policy for bands that
    /// are empty in either spectrum (a roughness table that does not reach a band leaves it
    /// empty): [`EmptyBands::Error`] refuses them, [`EmptyBands::Skip`] gives `None` there.
    ///
    /// ```
    /// use wheelrail::spectrum::{BandSet, BandSpectrum, EmptyBands, Reference};
    /// let bands = BandSet::new(100.0, 160.0)?;
    /// let a = BandSpectrum::from_levels_db(bands, vec![10.0, 20.0, 30.0], Reference::Force)?;
    /// let b = BandSpectrum::from_mean_squares(bands, vec![1.0, 0.0, 1.0], Reference::Force)?;
    /// assert!(a.difference_db_with(&b, EmptyBands::Error).is_err());
    /// let d = a.difference_db_with(&b, EmptyBands::Skip)?;
    /// assert_eq!(d[1], None);
    /// assert!((d[2].unwrap() - 30.0).abs() < 1e-12);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// Different band sets or references; an empty band under [`EmptyBands::Error`].
    pub fn difference_db_with(&self, other: &Self, empty: EmptyBands) -> Result<Vec<Option<f64>>> {
        match empty {
            EmptyBands::Error => Ok(self.difference_db(other)?.into_iter().map(Some).collect()),
            EmptyBands::Skip => {
                self.check_compatible(other)?;
                Ok(self
                    .mean_squares
                    .iter()
                    .zip(&other.mean_squares)
                    .map(|(a, b)| (*a > 0.0 && *b > 0.0).then(|| 10.0 * (a.log10() - b.log10())))
                    .collect())
            }
        }
    }

    /// The spectrum with every mean square multiplied by `factor` (≥ 0): e.g. the ratio of the
    /// record length to an averaging time.
    ///
    /// # Errors
    /// Negative or non-finite factor, or a result above 400 dB.
    pub fn scaled(&self, factor: f64) -> Result<Self> {
        validate::non_negative("factor", factor)?;
        Self::from_mean_squares(
            self.bands,
            self.mean_squares.iter().map(|m| m * factor).collect(),
            self.reference,
        )
        .map_err(|_| Error::param("factor", factor, "scales the spectrum beyond 400 dB"))
    }

    fn check_compatible(&self, other: &Self) -> Result<()> {
        if self.bands != other.bands {
            return Err(Error::input("spectrum", "band sets differ"));
        }
        if self.reference != other.reference {
            return Err(Error::input("spectrum", "dB references differ"));
        }
        Ok(())
    }
}

/// The serialised form of a [`BandSpectrum`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct BandSpectrumSpec {
    /// The bands.
    pub bands: BandSet,
    /// The dB reference.
    pub reference: Reference,
    /// Mean square (or power) per band, SI units.
    pub mean_squares: Vec<f64>,
}

impl TryFrom<BandSpectrumSpec> for BandSpectrum {
    type Error = Error;
    fn try_from(s: BandSpectrumSpec) -> Result<Self> {
        BandSpectrum::from_mean_squares(s.bands, s.mean_squares, s.reference)
    }
}
impl From<BandSpectrum> for BandSpectrumSpec {
    fn from(b: BandSpectrum) -> Self {
        BandSpectrumSpec {
            bands: b.bands,
            reference: b.reference,
            mean_squares: b.mean_squares,
        }
    }
}
serde_via!(BandSpectrum, BandSpectrumSpec);

/// What a band-by-band comparison does with a band that has no energy in either spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum EmptyBands {
    /// Refuse the comparison (the default: an undefined difference is not a number).
    #[default]
    Error,
    /// Leave the band out (`None`).
    Skip,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_round_trip_and_arithmetic() {
        let bands = BandSet::new(100.0, 160.0).unwrap();
        let a = BandSpectrum::from_levels_db(bands, vec![0.0, 10.0, 20.0], Reference::Displacement)
            .unwrap();
        for (l, e) in a.levels_db().iter().zip([0.0, 10.0, 20.0]) {
            assert!((l - e).abs() < 1e-12);
        }
        assert!((a.mean_squares()[0] - 1e-12).abs() < 1e-24);
        let sum = a.add_incoherent(&a).unwrap();
        for d in sum.difference_db(&a).unwrap() {
            assert!((d - 10.0 * 2f64.log10()).abs() < 1e-12);
        }
        let overall = 10.0 * (1.0f64 + 10.0 + 100.0).log10();
        assert!((a.overall_db() - overall).abs() < 1e-12);
        let f =
            BandSpectrum::from_levels_db(bands, vec![0.0, 10.0, 20.0], Reference::Force).unwrap();
        assert!(a.difference_db(&f).is_err());
        let empty =
            BandSpectrum::from_mean_squares(bands, vec![0.0, 1.0, 1.0], Reference::Force).unwrap();
        assert!(f.difference_db(&empty).is_err());
        assert!(BandSpectrum::from_levels_db(bands, vec![0.0], Reference::Force).is_err());
        assert!(
            BandSpectrum::from_mean_squares(bands, vec![0.0, -1.0, 1.0], Reference::Force).is_err()
        );
    }

    #[test]
    fn a_weighted_overall_of_a_single_band() {
        let bands = BandSet::new(100.0, 100.0).unwrap();
        let s = BandSpectrum::from_levels_db(bands, vec![80.0], Reference::SoundPower).unwrap();
        assert!((s.a_weighted_db() - 60.9).abs() < 0.05);
    }
}
