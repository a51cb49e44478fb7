//! The documented scenarios run, every JSON snippet of the documentation parses, files round-trip
//! exactly, and malformed or invalid files are refused with the path of the field.
#![cfg(feature = "serde")]

use wheelrail::scenario::{from_json_str, Scenario};
use wheelrail::Error;

const SAMPLE: &str = include_str!("../docs/scenario.json");
const GUIDE: &str = include_str!("../docs/scenario.md");

#[test]
fn sample_scenario_runs_and_round_trips() {
    let s = Scenario::from_json(SAMPLE).unwrap();
    let out = s.run().unwrap();
    assert_eq!(out.simulation().len(), 16384);
    assert!(out.summary().peak_force_n() > 50e3);
    assert_eq!(out.summary().force_spectrum().bands().len(), 21);
    // round trip: the value and the text
    let json = s.to_json().unwrap();
    let back = Scenario::from_json(&json).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.to_json().unwrap(), json);
}

/// Awkward numbers survive the round trip bit for bit.
#[test]
fn numbers_round_trip_exactly() {
    let odd = SAMPLE
        .replace("33.333", "33.33333333333333")
        .replace("600.0", "600.0000000000001");
    let s = Scenario::from_json(&odd).unwrap();
    let back = Scenario::from_json(&s.to_json().unwrap()).unwrap();
    assert_eq!(back, s);
    assert_eq!(
        back.spec().speed_m_per_s.to_bits(),
        33.33333333333333f64.to_bits()
    );
}

fn path_and_reason(e: Error) -> (String, String) {
    match e {
        Error::Scenario { path, reason } => (path, reason),
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn unknown_missing_and_invalid_fields_are_named_with_their_path() {
    let unknown = SAMPLE.replace("\"preload_n\"", "\"preload_kn\": 1, \"preload_n\"");
    let (p, r) = path_and_reason(Scenario::from_json(&unknown).unwrap_err());
    assert!(r.contains("preload_kn"), "{p}: {r}");
    let missing = SAMPLE.replace("\"sample_rate_hz\": 32768.0,", "");
    let (p, r) = path_and_reason(Scenario::from_json(&missing).unwrap_err());
    assert!(
        r.contains("sample_rate_hz") && p.starts_with("settings"),
        "{p}: {r}"
    );
    let bad_mass = SAMPLE.replace("\"mass_kg\": 600.0", "\"mass_kg\": -1");
    let (p, r) = path_and_reason(Scenario::from_json(&bad_mass).unwrap_err());
    assert_eq!(p, "wheel.mass_spring");
    assert!(r.contains("mass_kg") && r.contains("-1e0"), "{r}");
    let bad_load = SAMPLE.replace("\"preload_n\": 50000.0", "\"preload_n\": -5.0");
    let (p, r) = path_and_reason(Scenario::from_json(&bad_load).unwrap_err());
    assert_eq!(p, "settings");
    assert!(r.contains("preload_n"), "{r}");
    let trailing = format!("{SAMPLE} {{}}");
    assert!(Scenario::from_json(&trailing).is_err());
}

/// Deserialising validates exactly like the constructor: the same message.
#[test]
fn deserialising_and_constructing_give_the_same_error() {
    use wheelrail::wheel::{MassSpringWheel, RigidWheel};
    let ctor = RigidWheel::new(-1.0).unwrap_err().to_string();
    let (_, r) = path_and_reason(from_json_str::<RigidWheel>("{\"mass_kg\": -1.0}").unwrap_err());
    assert_eq!(r, ctor);
    let ctor = MassSpringWheel::builder()
        .contact_mass_kg(0.0)
        .build()
        .unwrap_err()
        .to_string();
    let json = "{\"mass_kg\": 600, \"stiffness_n_per_m\": 1e10, \"contact_mass_kg\": 0}";
    let (_, r) = path_and_reason(from_json_str::<MassSpringWheel>(json).unwrap_err());
    assert_eq!(r, ctor);
}

/// Every JSON block of docs/scenario.md parses: whole scenarios as scenarios, fragments as the
/// configuration type their heading names.
#[test]
fn every_json_snippet_in_the_guide_parses() {
    use wheelrail::config::{AnyContact, AnyIntegrator, AnyWheel};
    use wheelrail::scenario::{ExcitationConfig, OutputSpec, Sweep, TrackConfig};
    let mut n = 0;
    let mut kind = "scenario";
    let mut block: Option<String> = None;
    for line in GUIDE.lines() {
        if let Some(k) = line
            .trim()
            .strip_prefix("<!-- type: ")
            .and_then(|r| r.strip_suffix(" -->"))
        {
            kind = k;
        } else if line.trim() == "```json" {
            block = Some(String::new());
        } else if line.trim() == "```" && block.is_some() {
            let b = block.take().unwrap();
            let ok = match kind {
                "scenario" => from_json_str::<Scenario>(&b).map(|_| ()),
                "wheel" => from_json_str::<AnyWheel>(&b).map(|_| ()),
                "track" => from_json_str::<TrackConfig>(&b).map(|_| ()),
                "contact" => from_json_str::<AnyContact>(&b).map(|_| ()),
                "integrator" => from_json_str::<AnyIntegrator>(&b).map(|_| ()),
                "excitation" => from_json_str::<ExcitationConfig>(&b).map(|_| ()),
                "outputs" => from_json_str::<OutputSpec>(&b).map(|_| ()),
                "sweep" => from_json_str::<Sweep>(&b).map(|_| ()),
                other => panic!("unknown snippet type {other}"),
            };
            assert!(ok.is_ok(), "{kind} snippet does not parse:\n{b}\n{ok:?}");
            n += 1;
        } else if let Some(b) = block.as_mut() {
            b.push_str(line);
            b.push('\n');
        }
    }
    assert!(n >= 20, "only {n} snippets found");
    // docs/sweep.json is the sweep block
    let sweep = include_str!("../docs/sweep.json");
    assert!(
        GUIDE.contains(sweep.trim()),
        "docs/sweep.json differs from the guide's block"
    );
    assert_eq!(from_json_str::<Sweep>(sweep).unwrap().len(), 18);
}
