//! The documented sample scenario runs, and malformed files are refused with the field named.
#![cfg(feature = "serde")]

use wheelrail::scenario::Scenario;
use wheelrail::Error;

const SAMPLE: &str = include_str!("../docs/scenario.json");

#[test]
fn sample_scenario_runs() {
    let s = Scenario::from_json(SAMPLE).unwrap();
    let out = s.run().unwrap();
    assert_eq!(out.simulation.len(), 16384);
    assert!(out.summary.peak_force_n > 50e3);
    assert_eq!(out.summary.force_levels_db.len(), 21);
    assert!(out.summary.force_levels_db.iter().all(|l| l.is_finite()));
    // round trip
    assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
}

fn reason(e: Error) -> String {
    match e {
        Error::Scenario { reason } => reason,
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn unknown_and_missing_fields_are_named() {
    let unknown = SAMPLE.replace("\"preload_n\"", "\"preload_kn\": 1, \"preload_n\"");
    assert!(reason(Scenario::from_json(&unknown).unwrap_err()).contains("preload_kn"));
    let missing = SAMPLE.replace("\"sample_rate_hz\": 32768.0,", "");
    assert!(reason(Scenario::from_json(&missing).unwrap_err()).contains("sample_rate_hz"));
    let inner = SAMPLE.replace(
        "\"contact_mass_kg\"",
        "\"contact_mass\": 3, \"contact_mass_kg\"",
    );
    assert!(reason(Scenario::from_json(&inner).unwrap_err()).contains("contact_mass"));
}

#[test]
fn invalid_values_are_named() {
    let bad = SAMPLE.replace("\"preload_n\": 50000.0", "\"preload_n\": -5.0");
    match Scenario::from_json(&bad).unwrap().run() {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "preload_n"),
        other => panic!("{other:?}"),
    }
    let bad = SAMPLE.replace("\"mass_kg\": 600.0", "\"mass_kg\": 0.0");
    match Scenario::from_json(&bad).unwrap().run() {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "mass_kg"),
        other => panic!("{other:?}"),
    }
}
