//! One-third-octave bands per IEC 61260-1 (base 10).

use crate::error::{validate, Error, Result};

/// Nominal mid-band labels of one decade (IEC 61260-1, base 10), times a power of ten.
const NOMINAL_DECADE: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

/// One one-third-octave band, identified by its integer index `x`: the exact mid-band frequency is
/// `1000 · 10^(x/10)` Hz, so `x = 0` is the 1 kHz band and `x = -13` the 50 Hz band.
///
/// ```
/// use wheelrail::spectrum::ThirdOctaveBand;
/// let b = ThirdOctaveBand::from_frequency_hz(1000.0);
/// assert_eq!(b.index(), 0);
/// assert!((b.lower_hz() - 891.25).abs() < 0.01);
/// assert!((b.upper_hz() - 1122.02).abs() < 0.01);
/// assert_eq!(ThirdOctaveBand::new(-13).nominal_hz(), 50.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ThirdOctaveBand {
    index: i32,
}

impl ThirdOctaveBand {
    /// The band with index `x` (mid-band frequency `1000 · 10^(x/10)` Hz).
    pub const fn new(index: i32) -> Self {
        Self { index }
    }

    /// The band that contains frequency `f_hz` (lower edge inclusive, upper edge exclusive).
    ///
    /// `f_hz` must be positive and finite; for anything else the result is meaningless, so the
    /// checked entry points of the crate validate it first.
    pub fn from_frequency_hz(f_hz: f64) -> Self {
        Self {
            index: band_index_of(f_hz),
        }
    }

    /// The band index `x`.
    pub const fn index(&self) -> i32 {
        self.index
    }

    /// Exact mid-band frequency `1000 · 10^(x/10)`, Hz.
    pub fn center_hz(&self) -> f64 {
        1000.0 * 10f64.powf(self.index as f64 / 10.0)
    }

    /// Lower band edge, `f_m · 10^(-1/20)`, Hz.
    pub fn lower_hz(&self) -> f64 {
        1000.0 * 10f64.powf((self.index as f64 - 0.5) / 10.0)
    }

    /// Upper band edge, `f_m · 10^(+1/20)`, Hz.
    pub fn upper_hz(&self) -> f64 {
        1000.0 * 10f64.powf((self.index as f64 + 0.5) / 10.0)
    }

    /// Bandwidth `f_upper − f_lower` (≈ 0.2316 f_m), Hz.
    pub fn bandwidth_hz(&self) -> f64 {
        self.upper_hz() - self.lower_hz()
    }

    /// The nominal label (50, 63, 80, …, 5000, 6300 …), Hz.
    pub fn nominal_hz(&self) -> f64 {
        let decade = self.index.div_euclid(10);
        let r = self.index.rem_euclid(10) as usize;
        // Round to kill the representation error of 10^decade for negative decades.
        let v = NOMINAL_DECADE[r] * 1000.0 * 10f64.powi(decade);
        let scale = 10f64.powi(6 - (v.log10().floor() as i32));
        (v * scale).round() / scale
    }
}

/// The band index containing `f_hz`: `round(10 log10(f/1000))`, with lines exactly on an edge
/// counted in the upper band. Shared by the analysis and the synthesis so that both agree.
pub(crate) fn band_index_of(f_hz: f64) -> i32 {
    (10.0 * (f_hz / 1000.0).log10() + 0.5).floor() as i32
}

/// A contiguous set of one-third-octave bands.
///
/// ```
/// use wheelrail::spectrum::BandSet;
/// let bands = BandSet::new(50.0, 5000.0).unwrap();
/// assert_eq!(bands.len(), 21);
/// assert_eq!(bands.bands().next().unwrap().nominal_hz(), 50.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BandSet {
    first: i32,
    last: i32,
}

impl BandSet {
    /// All bands from the one whose mid-band frequency is nearest `low_hz` to the one nearest
    /// `high_hz`, inclusive; nominal frequencies may be given (`50.0`, `5000.0`).
    ///
    /// # Errors
    /// Non-finite or non-positive limits, or `low_hz > high_hz`.
    pub fn new(low_hz: f64, high_hz: f64) -> Result<Self> {
        validate::positive("low_hz", low_hz)?;
        validate::positive("high_hz", high_hz)?;
        let first = band_index_of(low_hz);
        let last = band_index_of(high_hz);
        if first > last {
            return Err(Error::EmptyBandRange { low_hz, high_hz });
        }
        Ok(Self { first, last })
    }

    /// The bands with indices `first..=last`.
    ///
    /// # Errors
    /// `first > last`.
    pub fn from_indices(first: i32, last: i32) -> Result<Self> {
        if first > last {
            return Err(Error::EmptyBandRange {
                low_hz: ThirdOctaveBand::new(first).center_hz(),
                high_hz: ThirdOctaveBand::new(last).center_hz(),
            });
        }
        Ok(Self { first, last })
    }

    /// The paper's range of interest for rolling noise, 50–5000 Hz (21 bands).
    pub fn rolling_noise() -> Self {
        Self {
            first: -13,
            last: 7,
        }
    }

    /// Number of bands.
    #[allow(clippy::len_without_is_empty)] // a band set is never empty
    pub fn len(&self) -> usize {
        (self.last - self.first + 1) as usize
    }

    /// Index of the first (lowest) band.
    pub fn first_index(&self) -> i32 {
        self.first
    }

    /// Index of the last (highest) band.
    pub fn last_index(&self) -> i32 {
        self.last
    }

    /// The bands, lowest first.
    pub fn bands(&self) -> impl ExactSizeIterator<Item = ThirdOctaveBand> + Clone {
        (self.first..self.last + 1).map(ThirdOctaveBand::new)
    }

    /// Exact mid-band frequencies, Hz, lowest first.
    pub fn centers_hz(&self) -> Vec<f64> {
        self.bands().map(|b| b.center_hz()).collect()
    }

    /// Position of `band` in this set, if it belongs to it.
    pub fn position(&self, band: ThirdOctaveBand) -> Option<usize> {
        (self.first..=self.last)
            .contains(&band.index)
            .then(|| (band.index - self.first) as usize)
    }

    /// Lower edge of the lowest band, Hz.
    pub fn lower_hz(&self) -> f64 {
        ThirdOctaveBand::new(self.first).lower_hz()
    }

    /// Upper edge of the highest band, Hz.
    pub fn upper_hz(&self) -> f64 {
        ThirdOctaveBand::new(self.last).upper_hz()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_labels_match_the_standard() {
        let labels: Vec<f64> = BandSet::new(10.0, 10000.0)
            .unwrap()
            .bands()
            .map(|b| b.nominal_hz())
            .collect();
        let expected = [
            10.0, 12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0,
            250.0, 315.0, 400.0, 500.0, 630.0, 800.0, 1000.0, 1250.0, 1600.0, 2000.0, 2500.0,
            3150.0, 4000.0, 5000.0, 6300.0, 8000.0, 10000.0,
        ];
        assert_eq!(labels, expected);
    }

    #[test]
    fn edges_match_reference_values() {
        let b250 = ThirdOctaveBand::from_frequency_hz(250.0);
        assert!((b250.center_hz() - 251.19).abs() < 0.01);
        assert!((b250.lower_hz() - 223.87).abs() < 0.01);
        assert!((b250.upper_hz() - 281.84).abs() < 0.01);
        let b5k = ThirdOctaveBand::from_frequency_hz(5000.0);
        assert!((b5k.lower_hz() - 4466.84).abs() < 0.01);
        assert!((b5k.upper_hz() - 5623.41).abs() < 0.01);
        // edges are shared and a frequency on an edge belongs to the upper band
        let up = ThirdOctaveBand::new(1);
        assert_eq!(
            ThirdOctaveBand::from_frequency_hz(up.lower_hz() * (1.0 + 1e-12)).index(),
            1
        );
        assert!((ThirdOctaveBand::new(0).upper_hz() - up.lower_hz()).abs() < 1e-9);
    }

    #[test]
    fn band_set_range_and_errors() {
        let s = BandSet::new(250.0, 5000.0).unwrap();
        assert_eq!(s.len(), 14);
        assert_eq!(
            BandSet::rolling_noise(),
            BandSet::new(50.0, 5000.0).unwrap()
        );
        assert!(BandSet::new(5000.0, 50.0).is_err());
        assert!(BandSet::new(0.0, 50.0).is_err());
        assert!(BandSet::new(f64::NAN, 50.0).is_err());
        assert_eq!(s.position(ThirdOctaveBand::new(-6)), Some(0));
        assert_eq!(s.position(ThirdOctaveBand::new(-7)), None);
    }
}
