//! The figures of a scenario's run (`wheelrail run … --plot`).

use super::chart::{Axes, Chart, Scale, Series};
use super::figures::{
    band_points, band_spectra, bands_with_intervals, ensemble_bands, envelope, force_history,
    interval_name, roughness, sound_power, TIME_LABEL,
};
use crate::error::Result;
use crate::scenario::{AnyOutput, EnsembleOutput, LinearComparison, ScenarioOutput, ScenarioRun};
use crate::spectrum::BandSpectrum;

/// The linear/non-linear comparison of a run ([`ScenarioOutput::comparison`]): the non-linear
/// run minus the linearised run (the exact effect of the non-linearity), and minus eq. 3 with
/// the interval of the true difference for a random record; the bands where that interval
/// excludes 0 dB (the difference is larger than the record's scatter) are marked.
pub fn comparison(comparison: &LinearComparison) -> Chart {
    let bands = comparison.bands();
    let mut chart = Chart::new(
        Axes::new(
            "Non-linear force spectrum against its linear references",
            "One-third-octave band centre frequency, Hz",
            "Level difference, dB",
        )
        .x_scale(Scale::LogFrequency),
    );
    let nan = f64::NAN;
    if bands.iter().any(|b| b.nonlinearity_db.is_some()) {
        chart.push(Series::line_markers(
            "non-linear − linearised run (exact)",
            bands
                .iter()
                .map(|b| (b.center_hz, b.nonlinearity_db.unwrap_or(nan))),
        ));
    }
    if bands.iter().any(|b| b.versus_eq3.is_some()) {
        let name = format!(
            "non-linear − eq. 3, {:.0} % interval",
            100.0 * comparison.confidence()
        );
        chart.push(Series::intervals(
            name,
            bands.iter().map(|b| match b.versus_eq3 {
                Some(d) => (b.center_hz, d.difference_db, d.low_db, d.high_db),
                None => (b.center_hz, nan, nan, nan),
            }),
        ));
        let significant: Vec<(f64, f64)> = bands
            .iter()
            .filter_map(|b| {
                Some((
                    b.center_hz,
                    b.versus_eq3.filter(|d| d.significant)?.difference_db,
                ))
            })
            .collect();
        chart.push(Series::markers(
            format!(
                "significant: {} of {} bands",
                significant.len(),
                bands.len()
            ),
            significant,
        ));
    } else if bands.iter().any(|b| b.versus_eq3_db.is_some()) {
        chart.push(Series::line_markers(
            "non-linear − eq. 3",
            bands
                .iter()
                .map(|b| (b.center_hz, b.versus_eq3_db.unwrap_or(nan))),
        ));
    }
    let (lo, hi) = bands
        .first()
        .zip(bands.last())
        .map_or((1.0, 10.0), |(a, b)| (a.center_hz, b.center_hz));
    chart.with(Series::line("0 dB", [(lo, 0.0), (hi, 0.0)]))
}

/// The force spectrum of a single-wheel run with its interval and its linear references.
fn force_bands(o: &ScenarioOutput) -> Chart {
    let s = o.summary();
    let mut spectra: Vec<(&str, &BandSpectrum)> = vec![("non-linear run", s.force_spectrum())];
    if let Some(l) = o.linearised_force_spectrum() {
        spectra.push(("linearised run", l));
    }
    match (o.expected_force_spectrum(), o.linear_force_spectrum()) {
        (Some(e), _) => spectra.push(("eq. 3, the record's expectation", e)),
        (None, Some(l)) => spectra.push(("eq. 3", l)),
        _ => {}
    }
    let name = s.force_interval().map(interval_name);
    band_spectra(
        "Contact force (F − W), one-third-octave bands",
        &spectra,
        name.as_deref().zip(s.force_interval()),
    )
}

fn single(o: &ScenarioOutput, add: &mut dyn FnMut(&str, Chart)) {
    add("force_history.svg", force_history(o.simulation()));
    add("force_bands.svg", force_bands(o));
    if let Some(c) = o.comparison() {
        add("linear_comparison.svg", comparison(c));
    }
    if let Some(r) = o.equivalent_roughness_by_wavelength() {
        add(
            "equivalent_roughness.svg",
            roughness(
                "Equivalent roughness of the non-linear force (λ = V/f)",
                &[("equivalent roughness", r)],
            ),
        );
    }
    if let Some(p) = o.sound() {
        add("sound_power.svg", sound_power(p));
    }
}

fn ensemble(o: &EnsembleOutput, add: &mut dyn FnMut(&str, Chart)) {
    let title = format!("Contact force (F − W) over {} seeds", o.seeds().len());
    let mut chart = ensemble_bands(title, o.force());
    match (o.expected_force_spectrum(), o.eq3_force_spectrum()) {
        (Some(e), _) => chart.push(Series::line(
            "eq. 3, the records' expectation",
            band_points(e),
        )),
        (None, Some(e)) => chart.push(Series::line("eq. 3", band_points(e))),
        _ => {}
    }
    add("ensemble_force_bands.svg", chart);
    if let Some(p) = o.sound_power() {
        add(
            "ensemble_sound_power.svg",
            ensemble_bands("Total sound power over the seeds", p),
        );
    }
}

/// The figures of a run, each as a file name and its SVG document: for one wheel
/// `force_history.svg` (the impacts marked), `force_bands.svg` (with the interval of a random
/// record and the linear references), and as asked for `linear_comparison.svg`,
/// `equivalent_roughness.svg`, `sound_power.svg`; for a wheel set `force_history_wheel_I.svg`
/// and `force_bands_wheel_I.svg` per wheel; with lateral coupling `force_history.svg`,
/// `lateral_force_history.svg` and `force_bands.svg`; for an ensemble
/// `ensemble_force_bands.svg` (and `ensemble_sound_power.svg`).
///
/// # Errors
/// None for the outputs of a run; the [`Chart::to_svg`] errors otherwise.
pub fn figures(run: &ScenarioRun) -> Result<Vec<(String, String)>> {
    let mut charts: Vec<(String, Chart)> = Vec::new();
    let mut add = |name: &str, c: Chart| charts.push((name.to_string(), c));
    match run.output() {
        AnyOutput::Single(o) => single(o, &mut add),
        AnyOutput::Ensemble(o) => ensemble(o, &mut add),
        AnyOutput::WheelSet(o) => {
            for (i, (sim, sm)) in o.run().iter().zip(o.summaries()).enumerate() {
                let c = force_history(sim);
                let title = format!("Wheel {i}: {}", c.axes().title());
                add(&format!("force_history_wheel_{i}.svg"), c.retitled(title));
                let bands = match sm.force_interval() {
                    Some(iv) => {
                        bands_with_intervals(format!("Wheel {i}: contact force (F − W)"), iv)
                    }
                    None => band_spectra(
                        format!("Wheel {i}: contact force (F − W)"),
                        &[("contact force", sm.force_spectrum())],
                        None,
                    ),
                };
                add(&format!("force_bands_wheel_{i}.svg"), bands);
            }
        }
        AnyOutput::Lateral(o) => {
            let sim = o.run();
            add("force_history.svg", force_history(sim));
            if let Some(lat) = sim.lateral_force_n() {
                let c = Chart::new(Axes::new(
                    "Lateral contact force",
                    TIME_LABEL,
                    "Lateral force, N",
                ))
                .with(Series::line(
                    "lateral force",
                    envelope(lat, |i| sim.record_time_s(i)),
                ));
                add("lateral_force_history.svg", c);
            }
            let sm = o.summary();
            add(
                "force_bands.svg",
                band_spectra(
                    "Contact forces, one-third-octave bands",
                    &[
                        ("vertical (F − W)", sm.vertical_force_spectrum()),
                        ("lateral", sm.lateral_force_spectrum()),
                    ],
                    None,
                ),
            );
        }
    }
    charts
        .into_iter()
        .map(|(name, c)| Ok((name, c.to_svg()?)))
        .collect()
}
