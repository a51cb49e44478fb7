//! What a scenario reports beside its numbers (issue 25, items 4 and 5): the contact filter and
//! its warnings, the equivalent roughness on wavelength bands, times from the record's start,
//! the losses of contact.

use wheelrail::diagnostics::Diagnostic;
use wheelrail::scenario::Scenario;

/// A small scenario with `excitation` and `outputs`.
fn scenario(excitation: &str, outputs: &str) -> Scenario {
    Scenario::from_json(&format!(
        r#"{{
  "wheel": {{ "rigid": {{ "mass_kg": 600.0 }} }},
  "track": "standard_fit",
  "contact": {{ "hertz": {{ "hertz_constant_n_per_m1_5": 9.41e10 }} }},
  "excitation": {excitation},
  "settings": {{ "preload_n": 50000.0, "sample_rate_hz": 16384.0, "duration_s": 0.25, "settle_s": 0.05 }},
  "speed_m_per_s": 27.8,
  "bands": {{ "low_hz": 63.0, "high_hz": 2000.0 }},
  "outputs": {outputs}
}}"#
    ))
    .unwrap()
}

const USER_ROUGHNESS: &str = r#"{ "roughness": { "spectrum": { "wavelengths_m": [0.2, 0.1, 0.05, 0.025, 0.0125, 0.0063], "levels_db": [8.0, 6.0, 3.0, 0.0, -3.0, -6.0] }, "seed": 2 } }"#;
const PAPER: &str = r#"{ "paper_roughness": { "case": "moderate", "seed": 2 } }"#;
const FLAT: &str = r#"{ "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 } } }"#;

fn has(d: &[Diagnostic], f: impl Fn(&Diagnostic) -> bool) -> bool {
    d.iter().any(f)
}

#[test]
fn the_contact_filter_is_reported_and_its_absence_on_a_random_roughness_warned() {
    let none = scenario(USER_ROUGHNESS, r#"{ "sound": {} }"#)
        .run()
        .unwrap();
    assert!(has(none.diagnostics(), |d| matches!(
        d,
        Diagnostic::NoContactFilter { .. }
    )));
    assert_eq!(
        serde_json::to_string(&none.summary().contact_filter().unwrap()).unwrap(),
        "\"none\""
    );
    // the paper's cases are filtered already; a filter set is no warning
    let paper = scenario(PAPER, r#"{ "sound": {} }"#).run().unwrap();
    assert!(!has(paper.diagnostics(), |d| matches!(
        d,
        Diagnostic::NoContactFilter { .. }
    )));
    let cnossos = r#"{ "sound": { "filter": { "cnossos": { "wheel_diameter_m": 0.92 } } } }"#;
    let filtered = scenario(USER_ROUGHNESS, cnossos).run().unwrap();
    assert!(!has(filtered.diagnostics(), |d| matches!(
        d,
        Diagnostic::NoContactFilter { .. }
    )));
    // and the filter lowers the sound (it only attenuates)
    assert!(filtered.summary().lwa_db().unwrap() < none.summary().lwa_db().unwrap());
    // a frequency-domain filter on a flat is an approximation, said so
    let flat = scenario(FLAT, cnossos).run().unwrap();
    assert!(has(flat.diagnostics(), |d| matches!(
        d,
        Diagnostic::FrequencyFilterOnImpact
    )));
    let text = serde_json::to_string(flat.summary()).unwrap();
    assert!(text.contains("\"contact_filter\":{\"cnossos\""), "{text}");
}

#[test]
fn the_equivalent_roughness_on_wavelength_bands_reads_back_as_the_same_roughness() {
    let s = scenario(PAPER, r#"{ "equivalent_roughness": true }"#);
    let o = s.run().unwrap();
    let by_frequency = o.equivalent_roughness().unwrap();
    let by_wavelength = o.equivalent_roughness_by_wavelength().unwrap();
    // written and read back as a roughness table, it maps onto the same frequency bands
    let text = wheelrail::csv::roughness_spectrum_to_csv(by_wavelength);
    assert!(text.starts_with("wavelength_m,level_db_re_1um\n"));
    let back = wheelrail::csv::roughness_spectrum_from_csv(&text).unwrap();
    let again = back.to_frequency_bands(27.8, by_frequency.bands()).unwrap();
    for (a, b) in again.levels_db().iter().zip(by_frequency.levels_db()) {
        assert!((a - b).abs() < 1e-9, "{a} {b}");
    }
    let names: Vec<String> = s
        .run_any()
        .unwrap()
        .files()
        .unwrap()
        .into_iter()
        .map(|(n, _)| n)
        .collect();
    assert!(names.contains(&"equivalent_roughness_wavelength.csv".to_string()));
}

#[test]
fn times_count_from_the_record_and_each_loss_of_contact_is_a_row() {
    // a 2 mm flat at 27.8 m/s loses contact
    let s = scenario(
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } }"#,
        "{}",
    );
    let o = s.run().unwrap();
    let sim = o.simulation();
    let episodes = sim.loss_episodes();
    assert!(!episodes.is_empty());
    let files = s.run_any().unwrap().files().unwrap();
    let find = |n: &str| &files.iter().find(|(name, _)| name == n).unwrap().1;
    let csv = find("loss_episodes.csv");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("start_s,duration_s,impact_time_s,impact_force_n,start_run_s")
    );
    let settle = sim.start_time_s();
    for (line, e) in lines.zip(&episodes) {
        let c: Vec<&str> = line.split(',').collect();
        let start: f64 = c[0].parse().unwrap();
        assert_eq!(start, e.start_s - settle);
        assert_eq!(c[1].parse::<f64>().unwrap(), e.duration_s);
        assert_eq!(c[4].parse::<f64>().unwrap(), e.start_s);
        assert!((0.0..sim.len() as f64 / 16384.0).contains(&start));
    }
    // the time history's first column is the record's clock, the last the run's
    let history = find("time_history.csv");
    let row: Vec<f64> = history
        .lines()
        .nth(11)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(row[0], 10.0 / 16384.0);
    assert_eq!(row[6], sim.time_s(10));
    assert_eq!(row[6] - row[0], settle);
}

/// The figures of item 8 (`wheelrail::plot`), checked on their data and their SVG.
#[cfg(feature = "plot")]
mod plots {
    use super::*;
    use wheelrail::plot;
    use wheelrail::scenario::AnyOutput;

    /// An SVG document as a viewer needs it: one root, balanced text elements, no number that
    /// is not one, and the given labels.
    fn well_formed(name: &str, svg: &str, labels: &[&str]) {
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert_eq!(
            svg.matches("<text").count(),
            svg.matches("</text>").count(),
            "{name}"
        );
        for bad in ["NaN", "inf"] {
            assert!(!svg.contains(bad), "{name} holds {bad}");
        }
        for l in labels {
            assert!(svg.contains(l), "{name} lacks the label {l:?}");
        }
    }

    #[test]
    fn the_force_history_keeps_every_peak_and_marks_each_impact() {
        let o = scenario(
            r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } }"#,
            "{}",
        )
        .run()
        .unwrap();
        let sim = o.simulation();
        let chart = plot::force_history(sim);
        let force = &chart.series()[0];
        // the envelope of a record longer than the drawn points keeps its extremes
        assert!(sim.len() > plot::HISTORY_POINTS);
        assert!(force.points().len() <= plot::HISTORY_POINTS);
        let max = force.points().map(|p| p.1).fold(f64::MIN, f64::max);
        let min = force.points().map(|p| p.1).fold(f64::MAX, f64::min);
        assert_eq!(max, sim.peak_force_n());
        assert_eq!(min, sim.min_force_n());
        // one marker per impact, at its time from the record's start and its force
        let impacts: Vec<(f64, f64)> = sim
            .loss_episodes()
            .iter()
            .filter_map(|e| Some((e.impact_time_s? - sim.start_time_s(), e.impact_force_n?)))
            .collect();
        assert!(!impacts.is_empty());
        let marked: Vec<(f64, f64)> = chart.series()[2].points().collect();
        assert_eq!(marked, impacts);
        let svg = chart.to_svg().unwrap();
        well_formed(
            "force history",
            &svg,
            &["Contact force, N", "Time from the record"],
        );
    }

    #[test]
    fn every_configuration_has_its_figures_with_labelled_axes() {
        let single = scenario(
            PAPER,
            r#"{ "linear": true, "equivalent_roughness": true, "sound": {} }"#,
        );
        let run = single.run_any().unwrap();
        let figures = plot::figures(&run).unwrap();
        let names: Vec<&str> = figures.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "force_history.svg",
                "force_bands.svg",
                "linear_comparison.svg",
                "equivalent_roughness.svg",
                "sound_power.svg"
            ]
        );
        let labels: [&[&str]; 5] = [
            &["Contact force, N"],
            &[
                "dB re 1 N",
                "Hz",
                "90 % interval of the true level",
                "linearised run",
            ],
            &[
                "Level difference, dB",
                "non-linear − linearised run (exact)",
                "significant",
            ],
            &["Wavelength, mm", "dB re 1 µm"],
            &["dB re 1 pW", "L_WA", "rail", "wheel", "total"],
        ];
        for ((n, svg), l) in figures.iter().zip(labels) {
            well_formed(n, svg, l);
        }
        // the comparison's data are the scenario's numbers
        let AnyOutput::Single(o) = run.output() else {
            unreachable!()
        };
        let c = o.comparison().unwrap();
        let chart = plot::comparison(c);
        let drawn: Vec<f64> = chart.series()[1].ranges().map(|r| r.0).collect();
        let low: Vec<f64> = c
            .bands()
            .iter()
            .map(|b| b.versus_eq3.map_or(f64::NAN, |d| d.low_db))
            .collect();
        assert_eq!(drawn.len(), low.len());
        assert!(drawn
            .iter()
            .zip(&low)
            .all(|(a, b)| a == b || (a.is_nan() && b.is_nan())));

        // an ensemble, a wheel set and lateral coupling
        let ensemble = single.with_ensemble(3).unwrap().run_any().unwrap();
        let e = plot::figures(&ensemble).unwrap();
        assert_eq!(e[0].0, "ensemble_force_bands.svg");
        well_formed(&e[0].0, &e[0].1, &["over 3 realisations", "dB re 1 N"]);
        for (file, names) in [
            (
                "scenario_bogie.json",
                &["force_history_wheel_0.svg", "force_bands_wheel_0.svg"][..],
            ),
            (
                "scenario_lateral.json",
                &[
                    "force_history.svg",
                    "lateral_force_history.svg",
                    "force_bands.svg",
                ][..],
            ),
        ] {
            let path = format!("{}/docs/{file}", env!("CARGO_MANIFEST_DIR"));
            let s = Scenario::from_file(path).unwrap();
            let figs = plot::figures(&s.run_any().unwrap()).unwrap();
            for n in names {
                let (_, svg) = figs.iter().find(|(m, _)| m == n).unwrap();
                let label = if n.contains("bands") {
                    "Hz"
                } else {
                    "Time from the record"
                };
                well_formed(n, svg, &[label]);
            }
        }
    }
}
