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
