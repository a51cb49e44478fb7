//! SVG figures of results (feature `plot`): what `wheelrail run … --plot` writes, and the chart
//! behind it for a program's own figures.
//!
//! - [`Chart`] — [`Axes`] (title, labels with units, a linear or logarithmic x scale with
//!   one-third-octave ticks for frequencies, wavelengths long-to-short) and [`Series`] (lines,
//!   markers, interval bars), drawn by [`Chart::to_svg`] with plotters' SVG backend only (text
//!   as SVG `<text>`, no font library needed);
//! - charts of results: [`force_history`] (the impacts after each loss of contact marked),
//!   [`band_spectra`] and [`bands_with_intervals`] (band levels with the interval of each band's
//!   true level), [`sound_power`] (per component), [`ensemble_bands`], [`roughness`] (against
//!   wavelength);
//! - with feature `serde`, the scenario's figures: [`comparison`] (the linear/non-linear
//!   comparison with its significance) and [`figures`] (every figure of a
//!   [`ScenarioRun`](crate::scenario::ScenarioRun), named as `wheelrail run --plot` writes
//!   them).
//!
//! A chart is data until it is drawn: a caller may add series, change the title, or draw it.
//!
//! ```
//! use wheelrail::plot;
//! use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
//! let bands = BandSet::new(100.0, 1000.0)?;
//! let force = BandSpectrum::from_levels_db(bands, vec![60.0; bands.len()], Reference::Force)?;
//! let svg = plot::band_spectra("Contact force", &[("F − W", &force)], None).to_svg()?;
//! assert!(svg.contains("dB re 1 N") && svg.contains("Hz"));
//! std::fs::write(std::env::temp_dir().join("force_bands.svg"), svg).unwrap();
//! # Ok::<(), wheelrail::Error>(())
//! ```

mod chart;
mod figures;
#[cfg(feature = "serde")]
mod scenario;

pub use chart::{Axes, Chart, Draw, Scale, Series, LEGEND_ROWS};
pub use figures::{
    band_spectra, bands_with_intervals, ensemble_bands, envelope, force_history, reference_label,
    roughness, sound_power, HISTORY_POINTS,
};
#[cfg(feature = "serde")]
#[cfg_attr(docsrs, doc(cfg(feature = "serde")))]
pub use scenario::{comparison, figures};
