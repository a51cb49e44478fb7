//! One-third-octave spectra: bands (IEC 61260-1, base 10), A-weighting (IEC 61672-1), band levels
//! of sampled signals and of narrow-band spectra.
//!
//! All analyses use a rectangular window over the whole record and report *mean squares over the
//! record*: for a transient, multiply by `record length / averaging time` (see
//! [`BandSpectrum::scaled`]) to refer it to another averaging time (one wheel revolution for flats,
//! 0.125 s for joints in the paper).

mod analysis;
mod band_spectrum;
mod bands;
mod confidence;
mod weighting;

pub use analysis::{band_sums, check_bands_resolved, lines_per_band, narrowband_mean_squares};
pub(crate) use analysis::{check_bands_resolved_as, SpectrumScratch};
pub use band_spectrum::{BandSpectrum, BandSpectrumSpec, EmptyBands, Reference};
pub(crate) use bands::band_index_of;
pub use bands::{BandSet, BandSetSpec, ThirdOctaveBand};
pub use confidence::{
    band_degrees_of_freedom, chi_squared_offsets_db, chi_squared_quantile, student_t_quantile,
    BandDifference, BandEstimate, BandEstimateSpec, BandIntervals, EnsembleBands, LevelInterval,
    DEFAULT_CONFIDENCE,
};
pub use weighting::a_weighting_db;
