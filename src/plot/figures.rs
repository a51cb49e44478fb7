//! Charts of the crate's results: force histories, band spectra with their intervals, sound
//! power per component, roughness on wavelength bands.

use super::chart::{Axes, Chart, Scale, Series};
use crate::radiation::SoundPower;
use crate::roughness::RoughnessSpectrum;
use crate::solver::Simulation;
use crate::spectrum::{BandIntervals, BandSpectrum, EnsembleBands, Reference};

/// Samples a time history keeps at most: longer ones are drawn as their envelope (the least and
/// the largest value of each of this many equal spans, in time order), so that no peak is lost.
pub const HISTORY_POINTS: usize = 4000;

/// The unit of a level: "dB re 1 N" etc.
pub fn reference_label(reference: Reference) -> &'static str {
    match reference {
        Reference::Force => "dB re 1 N",
        Reference::Displacement => "dB re 1 µm",
        Reference::Velocity => "dB re 1 nm/s",
        Reference::SoundPower => "dB re 1 pW",
        #[allow(unreachable_patterns)]
        _ => "dB",
    }
}

/// The label of the time axis of a history.
pub(super) const TIME_LABEL: &str = "Time from the record's start, s";

/// A band spectrum's levels (dB) at its bands' exact centre frequencies, Hz.
pub(super) fn band_points(spectrum: &BandSpectrum) -> Vec<(f64, f64)> {
    let centres = spectrum.bands().centers_hz();
    centres.into_iter().zip(spectrum.levels_db()).collect()
}

/// The legend entry of band intervals: "90 % interval of the true level".
pub(super) fn interval_name(intervals: &BandIntervals) -> String {
    format!(
        "{:.0} % interval of the true level",
        100.0 * intervals.confidence()
    )
}

impl Series {
    /// A band spectrum's levels at the bands' exact centre frequencies, Hz (a band without
    /// energy, −∞ dB, breaks the line).
    pub fn of_bands(name: impl Into<String>, spectrum: &BandSpectrum) -> Self {
        Series::line_markers(name, band_points(spectrum))
    }
    /// Band intervals as bars from low to high with a marker at the estimate.
    pub fn of_intervals(name: impl Into<String>, intervals: &BandIntervals) -> Self {
        let centres = intervals.bands().centers_hz();
        let (lo, hi) = (intervals.low_db(), intervals.high_db());
        let rows = centres
            .into_iter()
            .zip(intervals.level_db())
            .zip(lo.into_iter().zip(hi))
            .map(|((f, l), (a, b))| (f, *l, a, b));
        Series::intervals(name, rows)
    }
}

/// The envelope of `values` at sample times `t(i)`: every point when there are at most
/// [`HISTORY_POINTS`], else the least and largest of each span, in time order (NaN left out
/// of a span that has a number; a span of NaN keeps one, which breaks the line).
pub fn envelope(values: &[f64], t: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
    let n = values.len();
    if n <= HISTORY_POINTS {
        return values.iter().enumerate().map(|(i, v)| (t(i), *v)).collect();
    }
    let spans = HISTORY_POINTS / 2;
    let mut out = Vec::with_capacity(HISTORY_POINTS);
    for k in 0..spans {
        let (a, b) = (k * n / spans, ((k + 1) * n / spans).max(k * n / spans + 1));
        // the least and largest value of the span, NaN left out (kept only in a span of NaN)
        let (mut lo, mut hi) = (a, a);
        for i in a..b {
            let v = values[i];
            if v < values[lo] || values[lo].is_nan() {
                lo = i;
            }
            if v > values[hi] || values[hi].is_nan() {
                hi = i;
            }
        }
        let (first, second) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t(first), values[first]));
        out.push((t(second), values[second]));
    }
    out
}

/// The contact force of a run against the time from the record's start, with the static load
/// and, after each loss of contact, the impact that ends it (its peak force and time) marked.
pub fn force_history(simulation: &Simulation) -> Chart {
    let t0 = simulation.start_time_s();
    let f = simulation.force_n();
    let end = simulation.record_time_s(f.len().saturating_sub(1));
    let episodes = simulation.loss_episodes();
    let title = match episodes.len() {
        0 => "Contact force".to_string(),
        1 => "Contact force: 1 loss of contact".to_string(),
        k => format!("Contact force: {k} losses of contact"),
    };
    let mut chart = Chart::new(Axes::new(title, TIME_LABEL, "Contact force, N"))
        .with(Series::line(
            "contact force",
            envelope(f, |i| simulation.record_time_s(i)),
        ))
        .with(Series::line(
            "static load",
            [(0.0, simulation.preload_n()), (end, simulation.preload_n())],
        ));
    let impacts: Vec<(f64, f64)> = episodes
        .iter()
        .filter_map(|e| Some((e.impact_time_s? - t0, e.impact_force_n?)))
        .collect();
    if !impacts.is_empty() {
        chart.push(Series::markers(
            "impact: largest force after a loss",
            impacts,
        ));
    }
    chart
}

/// One-third-octave band spectra on one chart (all with the reference of the first, which
/// labels the y axis), each at its bands' exact centres; `intervals`, when given, as bars with
/// a marker at each level (the spectra are then lines without markers).
pub fn band_spectra(
    title: impl Into<String>,
    spectra: &[(&str, &BandSpectrum)],
    intervals: Option<(&str, &BandIntervals)>,
) -> Chart {
    let reference = spectra
        .first()
        .map(|s| s.1.reference())
        .or(intervals.map(|i| i.1.reference()))
        .unwrap_or(Reference::Force);
    let mut chart = Chart::new(
        Axes::new(
            title,
            "One-third-octave band centre frequency, Hz",
            format!("Level, {}", reference_label(reference)),
        )
        .x_scale(Scale::LogFrequency),
    );
    for (name, s) in spectra {
        // beside interval bars (markers at their levels), the spectra as lines
        chart.push(match intervals {
            Some(_) => Series::line(*name, band_points(s)),
            None => Series::of_bands(*name, s),
        });
    }
    if let Some((name, iv)) = intervals {
        chart.push(Series::of_intervals(name, iv));
    }
    chart
}

/// A band spectrum with the interval of each band's true level.
pub fn bands_with_intervals(title: impl Into<String>, intervals: &BandIntervals) -> Chart {
    band_spectra(title, &[], Some((&interval_name(intervals), intervals)))
}

/// Sound power per component and in total, dB re 1 pW per band, the total's L_WA in the title.
pub fn sound_power(power: &SoundPower) -> Chart {
    let lwa = power.lwa_db();
    let title = if lwa.is_finite() {
        format!("Sound power: L_WA = {lwa:.1} dB(A) re 1 pW")
    } else {
        "Sound power (silence)".to_string()
    };
    let mut parts: Vec<(&str, &BandSpectrum)> = vec![("rail", power.rail())];
    if power.wheel().mean_squares().iter().any(|w| *w > 0.0) {
        parts.push(("wheel", power.wheel()));
    }
    if power.sleeper().mean_squares().iter().any(|w| *w > 0.0) {
        parts.push(("sleepers", power.sleeper()));
    }
    parts.push(("total", power.total()));
    band_spectra(title, &parts, None)
}

/// The mean band levels of an ensemble of realisations with the interval of the true mean
/// (Student t over the realisations).
pub fn ensemble_bands(title: impl Into<String>, ensemble: &EnsembleBands) -> Chart {
    let name = format!(
        "{:.0} % interval of the mean over {} realisations",
        100.0 * ensemble.intervals().confidence(),
        ensemble.realisations()
    );
    band_spectra(title, &[], Some((&name, ensemble.intervals())))
}

/// Roughness spectra against wavelength, mm, long wavelengths on the left (as EN 15610 and
/// ISO 3095 plot them), dB re 1 µm.
pub fn roughness(title: impl Into<String>, spectra: &[(&str, &RoughnessSpectrum)]) -> Chart {
    let mut chart = Chart::new(
        Axes::new(title, "Wavelength, mm", "Roughness level, dB re 1 µm")
            .x_scale(Scale::LogWavelength),
    );
    for (name, r) in spectra {
        let pts = r
            .wavelengths_m()
            .iter()
            .map(|w| w * 1e3)
            .zip(r.levels_db().iter().copied());
        chart.push(Series::line_markers(*name, pts));
    }
    chart
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_keeps_a_peak_after_a_nan() {
        let mut v = vec![0.0; 10_000];
        v[0] = f64::NAN;
        v[1] = 1e6;
        v[5000] = -3.0;
        let e = envelope(&v, |i| i as f64);
        assert!(e.len() <= HISTORY_POINTS);
        let max = e.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = e.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!((max, min), (1e6, -3.0));
        // a span of NaN keeps one, so that the line breaks there
        assert!(envelope(&[f64::NAN; 10_000], |i| i as f64)[0].1.is_nan());
    }
}
