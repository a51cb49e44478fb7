//! The documented scenarios run, every JSON snippet of the documentation parses, files round-trip
//! exactly, and malformed or invalid files are refused with the path of the field.
#![cfg(feature = "serde")]

use wheelrail::scenario::{from_json_str, Scenario};
use wheelrail::Error;

const SAMPLE: &str = include_str!("../../docs/scenario.json");
const GUIDE: &str = include_str!("../../docs/scenario.md");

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
    use wheelrail::scenario::{
        ExcitationConfig, LateralConfig, OutputSpec, Sweep, TrackConfig, WheelsConfig,
    };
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
                "wheels" => from_json_str::<WheelsConfig>(&b).map(|_| ()),
                "lateral" => from_json_str::<LateralConfig>(&b).map(|_| ()),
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
    let sweep = include_str!("../../docs/sweep.json");
    assert!(
        GUIDE.contains(sweep.trim()),
        "docs/sweep.json differs from the guide's block"
    );
    assert_eq!(from_json_str::<Sweep>(sweep).unwrap().len(), 18);
    // and docs/scenario_bogie.json the bogie block
    assert!(
        GUIDE.contains(BOGIE.trim()),
        "docs/scenario_bogie.json differs from the guide's block"
    );
    // and docs/scenario_lateral.json the lateral block
    assert!(
        GUIDE.contains(LATERAL.trim()),
        "docs/scenario_lateral.json differs from the guide's block"
    );
}

// ---- the discrete-support, pin-jointed and moving-load tracks; several wheels ----

const BOGIE: &str = include_str!("../../docs/scenario_bogie.json");

/// A smooth rail, one rigid wheel on the moving-load rail at `speed` (m/s).
fn moving(speed: f64) -> String {
    format!(
        r#"{{
  "wheel": {{ "rigid": {{ "mass_kg": 600.0 }} }},
  "track": {{ "moving_load_rail": {{ "max_frequency_hz": 2500.0 }} }},
  "contact": {{ "hertz": {{ "hertz_constant_n_per_m1_5": 9.41e10 }} }},
  "excitation": "smooth",
  "settings": {{ "preload_n": 100000.0, "duration_s": 0.25, "sample_rate_hz": 10240.0 }},
  "speed_m_per_s": {speed:?},
  "bands": {{ "low_hz": 31.5, "high_hz": 1000.0 }}
}}"#
    )
}

fn with_wheels(json: &str, offsets: &str) -> String {
    json.replacen(
        "\"speed_m_per_s\"",
        &format!("\"wheels\": {{ \"offsets_m\": {offsets} }}, \"speed_m_per_s\""),
        1,
    )
}

/// The error's field, whether it was found while parsing (the path and the reason) or by a
/// constructor (the parameter's name).
fn named(e: Error) -> String {
    match e {
        Error::Scenario { path, reason } => format!("{path}: {reason}"),
        e => e.to_string(),
    }
}

#[test]
fn new_tracks_and_wheels_round_trip() {
    let discrete = SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "discrete": { "track": { "beam": "euler_bernoulli" }, "position_m": 0.3 } }, "options": { "order": 6 } } }"#,
    );
    let pin = SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "pin_jointed": { "track": {}, "distance_m": 0.25 } } } }"#,
    );
    let explicit_speed = moving(20.0).replace(
        "\"max_frequency_hz\": 2500.0",
        "\"max_frequency_hz\": 2500.0, \"speed_m_per_s\": 20.0",
    );
    for json in [
        discrete,
        pin,
        moving(30.0),
        explicit_speed,
        BOGIE.to_string(),
    ] {
        let s = Scenario::from_json(&json).unwrap();
        let text = s.to_json().unwrap();
        let back = Scenario::from_json(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.to_json().unwrap(), text);
    }
    // a scenario without wheels writes no `wheels` (the JSON of existing files is unchanged)
    assert!(!Scenario::from_json(SAMPLE)
        .unwrap()
        .to_json()
        .unwrap()
        .contains("wheels"));
}

#[test]
fn bad_track_and_wheel_values_are_named() {
    use wheelrail::track::{BeamTheory, DiscreteTrack, Foundation, Rail};
    // the discrete track is validated by its constructor: the same message, at its path
    let slack = Rail::builder().loss_factor(1e-4).build().unwrap();
    let ctor = DiscreteTrack::new(
        slack,
        Foundation::standard_ballasted(),
        BeamTheory::Timoshenko,
    )
    .unwrap_err()
    .to_string();
    let json = SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "discrete": { "track": { "rail": { "loss_factor": 1e-4 } }, "position_m": 0.0 } } } }"#,
    );
    let (p, r) = path_and_reason(Scenario::from_json(&json).unwrap_err());
    assert_eq!(p, "track.fit.target.discrete.track");
    assert!(r.starts_with(&ctor), "{r}");
    let typo = SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "discrete": { "track": {}, "position_m": 0.0, "postion_m": 0.3 } } } }"#,
    );
    let (p, r) = path_and_reason(Scenario::from_json(&typo).unwrap_err());
    assert!(
        p.starts_with("track.fit.target") && r.contains("postion_m"),
        "{p}: {r}"
    );
    // a negative spacing, at the foundation's path
    let json = SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "pin_jointed": { "track": { "foundation": { "one_layer": { "pad": { "stiffness_n_per_m": 1e8, "loss_factor": 0.2 }, "spacing_m": -0.6 } } }, "distance_m": 0.0 } } } }"#,
    );
    let (p, r) = path_and_reason(Scenario::from_json(&json).unwrap_err());
    assert_eq!(p, "track.fit.target.pin_jointed.track.foundation");
    assert!(r.contains("spacing_m") && r.contains("-6e-1"), "{r}");
    let json = moving(30.0).replace(
        "\"max_frequency_hz\": 2500.0",
        r#""foundation": { "one_layer": { "pad": { "stiffness_n_per_m": 1e8, "loss_factor": 0.2 }, "spacing_m": -0.6 } }"#,
    );
    let (p, r) = path_and_reason(Scenario::from_json(&json).unwrap_err());
    assert_eq!(p, "track.moving_load_rail.foundation");
    assert!(r.contains("spacing_m"), "{r}");
    // values a scenario checks, named by their path in the document
    let cases: Vec<(String, &str)> = vec![
        (
            moving(30.0).replace("\"max_frequency_hz\": 2500.0", "\"bays\": 0"),
            "track.moving_load_rail.bays",
        ),
        (
            moving(30.0).replace(
                "\"max_frequency_hz\": 2500.0",
                "\"max_frequency_hz\": 2500.0, \"speed_m_per_s\": 20.0",
            ),
            "track.moving_load_rail.speed_m_per_s",
        ),
        (
            moving(30.0).replace("\"duration_s\": 0.25", "\"duration_s\": 0.31"),
            "settings.duration_s",
        ),
        (
            moving(30.0).replace(
                "\"smooth\"",
                "\"smooth\", \"integrator\": { \"exponential\": { \"event_substeps\": 16 } }",
            ),
            "integrator",
        ),
        (
            moving(30.0).replace(
                "\"smooth\"",
                "\"smooth\", \"outputs\": { \"linear\": true }",
            ),
            "outputs.linear",
        ),
        (with_wheels(&moving(30.0), "[]"), "wheels.offsets_m"),
        (
            with_wheels(&moving(30.0), "[0.0, 2.5]"),
            "wheels.offsets_m[1]",
        ),
        (
            with_wheels(&moving(30.0), "[0.0, -0.0005]"),
            "wheels.offsets_m[1]",
        ),
        (
            with_wheels(
                &moving(30.0),
                &format!(
                    "[{}]",
                    (0..17)
                        .map(|i| format!("{}.0", -i))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ),
            "wheels.offsets_m",
        ),
        // the trailing wheel of a long train starts off the middle half of the rail
        (
            with_wheels(&moving(30.0), "[0.0, -12.0]"),
            "wheels.offsets_m[1]",
        ),
        // the leading wheel, 2 m ahead, reaches the rail's last quarter 2 m early
        (
            with_wheels(
                &moving(30.0).replace("\"duration_s\": 0.25", "\"duration_s\": 0.24"),
                "[2.0, 0.0]",
            ),
            "settings.duration_s",
        ),
        (with_wheels(SAMPLE, "[0.0]"), "wheels"),
    ];
    for (json, field) in cases {
        let e = named(Scenario::from_json(&json).unwrap_err());
        assert!(e.contains(&format!("`{field}`")), "{field}: {e}");
    }
    // NaN is no JSON number: the Rust API names it
    let mut spec = Scenario::from_json(BOGIE).unwrap().spec().clone();
    spec.wheels.as_mut().unwrap().offsets_m[1] = f64::NAN;
    let e = Scenario::new(spec).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "wheels.offsets_m[1]"),
        "{e:?}"
    );
    let mut spec = Scenario::from_json(&SAMPLE.replace(
        "\"track\": \"standard_fit\"",
        r#""track": { "fit": { "target": { "discrete": { "track": {}, "position_m": 0.0 } } } }"#,
    ))
    .unwrap()
    .spec()
    .clone();
    if let wheelrail::scenario::TrackConfig::Fit {
        target: wheelrail::scenario::FitTarget::Discrete { position_m, .. },
        ..
    } = &mut spec.track
    {
        *position_m = f64::NAN;
    }
    let e = Scenario::new(spec).unwrap_err();
    assert!(
        matches!(&e, Error::InvalidParameter { name, .. } if name == "track.fit.target.discrete.position_m"),
        "{e:?}"
    );
    // the two runs refuse each other's scenarios
    let e = Scenario::from_json(BOGIE).unwrap().run().unwrap_err();
    assert!(e.to_string().contains("run_wheel_set"), "{e}");
    let e = Scenario::from_json(&moving(30.0))
        .unwrap()
        .run_wheel_set()
        .unwrap_err();
    assert!(e.to_string().contains("Scenario::run"), "{e}");
    // a moving-load rail is no AnyTrack
    let t: wheelrail::scenario::TrackConfig =
        from_json_str(r#"{ "moving_load_rail": {} }"#).unwrap();
    assert!(t.build().is_err());
}

/// A sweep of a moving-load rail scenario: every speed must leave the contact clear of the
/// rail's end, a rail given its own speed follows the sweep's.
#[test]
fn sweeps_of_moving_load_rails() {
    use wheelrail::scenario::{Sweep, TrackConfig};
    use wheelrail::track::MovingLoadRail;
    let sweep = |scenario: &str, speeds: &str| {
        from_json_str::<Sweep>(&format!(
            "{{\"scenario\": {scenario}, \"speeds_m_per_s\": {speeds}}}"
        ))
    };
    let explicit = moving(20.0).replace(
        "\"max_frequency_hz\": 2500.0",
        "\"max_frequency_hz\": 2500.0, \"speed_m_per_s\": 20.0",
    );
    let sw = sweep(&explicit, "[20.0, 30.0]").unwrap();
    let (point, _) = sw.scenario_at(1).unwrap();
    match &point.spec().track {
        TrackConfig::MovingLoadRail(b) => {
            assert_eq!(
                *b,
                MovingLoadRail::builder()
                    .max_frequency_hz(2500.0)
                    .speed_m_per_s(30.0)
            );
        }
        other => panic!("{other:?}"),
    }
    // 9 m of room ahead: 0.25 s at 40 m/s is 10 m
    let e = named(sweep(&moving(20.0), "[20.0, 40.0]").unwrap_err());
    assert!(e.contains("speeds_m_per_s[1]"), "{e}");
}

/// A sweep of a wheel set: each point's row is its worst wheel's (the largest peak, the
/// smallest minimum, the largest loss of contact) of the point's scenario run alone, bit for
/// bit, whether the points run in parallel or one by one; its CSV lines read back exactly.
#[test]
fn sweeps_of_wheel_sets() {
    use wheelrail::observe::Quiet;
    use wheelrail::scenario::{Summary, Sweep, SweepRow};
    let bogie = with_wheels(&moving(20.0), "[0.0, -2.5]").replace(
        "\"smooth\"",
        r#"{ "joint": { "joint": { "gap_m": 7e-3, "step_up_m": 0.0, "dip_depth_m": 0.5e-3, "dip_length_m": 0.5 }, "arrival_s": 0.05 } }"#,
    );
    let sw = from_json_str::<Sweep>(&format!(
        "{{\"scenario\": {bogie}, \"speeds_m_per_s\": [15.0, 20.0], \"loads_n\": [5e4, 1e5]}}"
    ))
    .unwrap();
    let all: Vec<usize> = (0..sw.len()).collect();
    let rows = sw.run_observed(&all, &Quiet).unwrap();
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        let (point, seed) = sw.scenario_at(i).unwrap();
        assert_eq!(seed, None);
        let o = point.run_wheel_set().unwrap();
        let w = o.summaries();
        assert_eq!(w.len(), 2);
        let peak = w.iter().map(Summary::peak_force_n).fold(f64::MIN, f64::max);
        let min = w.iter().map(Summary::min_force_n).fold(f64::MAX, f64::min);
        let lost = w
            .iter()
            .map(Summary::contact_loss_fraction)
            .fold(0.0, f64::max);
        assert_eq!(
            (row.peak_force_n, row.min_force_n, row.contact_loss_fraction),
            (peak, min, lost),
            "point {i}"
        );
        assert_eq!(row.load_n, point.spec().settings.preload_n());
        assert_eq!((row.lwa_db, row.peak_lateral_force_n), (None, None));
        // the impact is felt: above the static load, more at the higher load
        assert!(row.peak_force_n > row.load_n, "point {i}: {row:?}");
        assert_eq!(SweepRow::from_csv_line(&row.to_csv_line()).unwrap(), *row);
        // one point alone is the same row
        assert_eq!(sw.run_point_observed(i, &mut Quiet).unwrap(), *row);
    }
}

/// One wheel in a wheel set is the single-wheel scenario: the same force record bit for bit.
#[test]
fn one_wheel_set_is_the_single_wheel_run() {
    let rough = moving(30.0).replace(
        "\"smooth\"",
        r#"{ "paper_roughness": { "case": "corrugated", "seed": 3 } }"#,
    );
    let single = Scenario::from_json(&rough).unwrap().run().unwrap();
    let set = Scenario::from_json(&with_wheels(&rough, "[0.0]"))
        .unwrap()
        .run_wheel_set()
        .unwrap();
    assert_eq!(set.wheels(), 1);
    assert_eq!(set.run()[0].force_n(), single.simulation().force_n());
    let (a, b) = (&set.summaries()[0], single.summary());
    assert_eq!(a.peak_force_n(), b.peak_force_n());
    assert_eq!(a.min_force_n(), b.min_force_n());
    assert_eq!(a.contact_loss_fraction(), b.contact_loss_fraction());
    assert_eq!(a.force_spectrum(), b.force_spectrum());
    // the time history's rows are the samples
    let csv = set.time_history_csv();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("time_s,wheel_0_force_n,run_time_s"));
    let row: Vec<f64> = lines
        .nth(7)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(row[0], single.simulation().record_time_s(7));
    assert_eq!(row[1], single.simulation().force_n()[7]);
    assert_eq!(row[2], single.simulation().time_s(7));
}

/// On a smooth rail the only excitation is the wheel passing the sleepers: the force spectrum's
/// largest band is the one holding the sleeper-passing frequency V/d (0.6 m sleeper spacing),
/// 3 dB or more above every other band (the leakage of the line of a 0.25 s record into the next
/// band is 5 dB down at 20 m/s, the harmonics 10 dB or more down), at two speeds.
#[test]
fn smooth_rail_force_peaks_at_the_sleeper_passing_frequency() {
    for speed in [20.0, 30.0] {
        let out = Scenario::from_json(&moving(speed)).unwrap().run().unwrap();
        let sp = out.summary().force_spectrum();
        let f = speed / 0.6;
        let levels = sp.levels_db();
        let (k, top) =
            levels
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, f64::NEG_INFINITY),
                    |a, (i, l)| if l > a.1 { (i, l) } else { a },
                );
        let band = sp.bands().bands().nth(k).unwrap();
        assert!(
            band.lower_hz() <= f && f < band.upper_hz(),
            "{speed} m/s: V/d = {f} Hz, largest band {} Hz",
            band.center_hz()
        );
        for (i, l) in levels.iter().enumerate() {
            assert!(
                i == k || *l < top - 3.0,
                "{speed} m/s: band {i} at {l} dB, V/d band {top} dB"
            );
        }
    }
}

/// Each wheel of a bogie passes the joint in turn: the trailing wheel's impact comes 2.5 m / V
/// after the leading wheel's, within two samples, and both are impacts of similar size.
#[test]
fn the_bogie_passes_the_joint_wheel_by_wheel() {
    let s = Scenario::from_json(BOGIE).unwrap();
    let out = s.run_wheel_set().unwrap();
    assert_eq!(out.wheels(), 2);
    let run = out.run();
    let fs = run.sample_rate_hz();
    let peak_time = |i: usize| {
        let f = run[i].force_n();
        let k = (0..f.len()).fold(0, |a, j| if f[j] > f[a] { j } else { a });
        run.start_time_s() + k as f64 / fs
    };
    let v = s.spec().speed_m_per_s;
    let lag = peak_time(1) - peak_time(0);
    assert!(
        (lag - 2.5 / v).abs() <= 2.0 / fs,
        "lag {lag} s, 2.5/V = {} s",
        2.5 / v
    );
    let w = out.summaries();
    assert!(w[0].peak_force_n() > 1.2e5 && w[1].peak_force_n() > 1.2e5);
    assert!((w[0].peak_force_n() / w[1].peak_force_n() - 1.0).abs() < 0.1);
    // the summary file's form: the offsets and one summary per wheel
    let json: serde_json::Value = serde_json::to_value(out.summary()).unwrap();
    assert_eq!(json["offsets_m"][1].as_f64(), Some(-2.5));
    assert_eq!(
        json["wheels"][1]["peak_force_n"].as_f64(),
        Some(w[1].peak_force_n())
    );
}

/// A flat on the leading wheel of a bogie only (`"excited": "leading"`): the leading wheel
/// leaves the rail, the trailing one, on a smooth rail, only feels it through the rail; with every
/// wheel excited both leave it.
#[test]
fn a_flat_on_the_leading_wheel_only() {
    let flat =
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 }, "arrival_s": 0.06 } }"#;
    let json = |excited: &str| {
        BOGIE
            .replace(
                r#""wheels": { "offsets_m": [0.0, -2.5] }"#,
                &format!(r#""wheels": {{ "offsets_m": [0.0, -2.5]{excited} }}"#),
            )
            .replace(
                &BOGIE
                    [BOGIE.find(r#""excitation""#).unwrap()..BOGIE.find(r#""settings""#).unwrap()],
                &format!(r#""excitation": {flat}, "#),
            )
    };
    let leading = Scenario::from_json(&json(r#", "excited": "leading""#)).unwrap();
    assert!(leading.to_json().unwrap().contains(r#""leading""#));
    let all = Scenario::from_json(&json("")).unwrap();
    assert!(!all.to_json().unwrap().contains("excited"));
    let (l, a) = (
        leading.run_wheel_set().unwrap(),
        all.run_wheel_set().unwrap(),
    );
    let (ls, as_) = (l.summaries(), a.summaries());
    assert!(ls[0].contact_loss_fraction() > 0.0 && as_[1].contact_loss_fraction() > 0.0);
    assert_eq!(ls[1].contact_loss_fraction(), 0.0);
    assert!(ls[1].peak_force_n() < 0.5 * ls[0].peak_force_n());
    assert!(ls[0].peak_force_n() > 2.0 * 1e5 && as_[1].peak_force_n() > 2.0 * 1e5);
    assert!(Scenario::from_json(&json(r#", "excited": "trailing""#)).is_err());
}

/// The rational fit of the discrete track over a sleeper (order 6) follows the Floquet
/// receptance at frequencies between the fit's own, within the error the fit reports; and the
/// pin-jointed rail at the joint likewise.
#[test]
fn fits_of_the_discrete_and_pin_jointed_tracks_follow_their_receptances() {
    use std::f64::consts::PI;
    use wheelrail::config::AnyTrack;
    use wheelrail::system::Receptance;
    use wheelrail::track::{DiscreteTrack, PinJointedTrack};
    let fit = |target: &str| {
        let t: wheelrail::scenario::TrackConfig = from_json_str(&format!(
            r#"{{ "fit": {{ "target": {target}, "options": {{ "order": 6 }} }} }}"#
        ))
        .unwrap();
        let (track, report) = t
            .build_with_report_observed(&mut wheelrail::observe::Quiet)
            .unwrap();
        (track, report.unwrap())
    };
    let check = |track: &AnyTrack, max_db: f64, exact: &dyn Fn(f64) -> f64| {
        // 37 frequencies over 50–5000 Hz, off the fit's 400-point grid
        for i in 0..37 {
            let f = 50.0 * 100f64.powf((i as f64 + 0.37) / 37.0);
            let w = 2.0 * PI * f;
            let err = 20.0 * (track.receptance(w).norm() / exact(w)).log10();
            assert!(
                err.abs() <= max_db + 0.1,
                "{f} Hz: {err} dB, fit's maximum {max_db} dB"
            );
        }
    };
    let (track, report) = fit(r#"{ "discrete": { "track": {}, "position_m": 0.0 } }"#);
    assert!(report.max_error_db() < 6.0, "{report:?}");
    let d = DiscreteTrack::standard();
    check(&track, report.max_error_db(), &|w| {
        d.receptance_at(w, 0.0).unwrap().norm()
    });
    let (track, report) = fit(r#"{ "pin_jointed": { "track": {}, "distance_m": 0.0 } }"#);
    assert!(report.max_error_db() < 2.0, "{report:?}");
    let p = PinJointedTrack::standard();
    check(&track, report.max_error_db(), &|w| {
        p.receptance_at(w, 0.0).unwrap().norm()
    });
}

// ---- vertical–lateral coupling ----

const LATERAL: &str = include_str!("../../docs/scenario_lateral.json");

/// The documented lateral scenario with its `"lateral": {…}` object replaced by `lateral`.
fn lateral_with(lateral: &str) -> String {
    let (head, _) = LATERAL.split_once("\"lateral\":").unwrap();
    format!("{head}\"lateral\": {lateral}\n}}")
}

/// The documented lateral scenario with `from` replaced by `to` (which must occur).
fn lateral_replace(from: &str, to: &str) -> String {
    assert!(LATERAL.contains(from), "{from}");
    LATERAL.replace(from, to)
}

#[test]
fn lateral_scenarios_round_trip_and_leave_other_files_unchanged() {
    for json in [
        LATERAL.to_string(),
        lateral_with(r#"{ "contact_offset_m": -0.02 }"#),
        lateral_with(
            r#"{ "contact_offset_m": 0.0, "lateral_mass_kg": 450.0, "friction_coefficient": null, "coupled": false }"#,
        ),
    ] {
        let s = Scenario::from_json(&json).unwrap();
        let text = s.to_json().unwrap();
        let back = Scenario::from_json(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.to_json().unwrap(), text);
    }
    // the defaults, and `null` for no saturation
    let s = Scenario::from_json(&lateral_with(r#"{ "contact_offset_m": 0.01 }"#)).unwrap();
    let l = s.spec().lateral.unwrap();
    assert_eq!(l, wheelrail::scenario::LateralConfig::at_offset_m(0.01));
    assert_eq!(l.contact_height_m, 0.13);
    assert_eq!(l.shear_modulus_pa, 8.1e10);
    assert_eq!(l.friction_coefficient, Some(0.3));
    assert_eq!(l.lateral_mass_kg, None);
    assert!(l.coupled);
    let s = Scenario::from_json(&lateral_with(
        r#"{ "contact_offset_m": 0.01, "friction_coefficient": null }"#,
    ))
    .unwrap();
    assert_eq!(s.spec().lateral.unwrap().friction_coefficient, None);
    // a scenario without `lateral` writes no such field
    let plain = Scenario::from_json(SAMPLE).unwrap().to_json().unwrap();
    assert!(!plain.contains("lateral"), "{plain}");
}

#[test]
fn lateral_refusals_name_their_field() {
    let refused = |json: &str, field: &str, says: &str| {
        let e = named(Scenario::from_json(json).unwrap_err());
        assert!(e.contains(field) && e.contains(says), "{field}: {e}");
    };
    let offset = |v: &str| lateral_with(&format!("{{ \"contact_offset_m\": {v} }}"));
    let field = |f: &str| lateral_with(&format!("{{ \"contact_offset_m\": 0.01, {f} }}"));
    // the values, by the library's constructors
    refused(&offset("0.2"), "lateral.contact_offset_m", "2e-1");
    refused(
        &field("\"contact_height_m\": -0.1"),
        "lateral.contact_height_m",
        "-1e-1",
    );
    refused(
        &field("\"lateral_mass_kg\": -1"),
        "lateral.lateral_mass_kg",
        "-1e0",
    );
    refused(
        &field("\"shear_modulus_pa\": 1.0"),
        "lateral.shear_modulus_pa",
        "1e0",
    );
    refused(
        &field("\"friction_coefficient\": 0.0"),
        "lateral.friction_coefficient",
        "0e0",
    );
    refused(&field("\"offset_m\": 0.01"), "lateral", "offset_m");
    refused(&lateral_with("{}"), "lateral", "contact_offset_m");
    // the wheel
    refused(
        &lateral_replace(
            "{ \"rigid\": { \"mass_kg\": 600.0 } }",
            r#"{ "mass_spring": { "mass_kg": 600, "stiffness_n_per_m": 1e10, "contact_mass_kg": 3 } }"#,
        ),
        "wheel",
        "rigid or modal",
    );
    let light = r#"{ "modal": { "rigid_mass_kg": 600, "modes": [ { "frequency_hz": 1350, "damping_ratio": 0.001, "modal_mass_kg": 0.5 } ] } }"#;
    refused(
        &lateral_replace("{ \"rigid\": { \"mass_kg\": 600.0 } }", light),
        "wheel.modal.modes[0].modal_mass_kg",
        "1 kg or more",
    );
    // the contact: Hertz from C_H alone, or linear
    let hertz = r#"{ "hertz": { "geometry": { "wheel_rolling_radius_m": 0.46, "wheel_transverse_radius_m": null, "rail_transverse_radius_m": 0.30 } } }"#;
    for c in [
        r#"{ "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } }"#,
        r#"{ "linear": { "stiffness_n_per_m": 1.44e9, "unloaded_compression_m": 3.47e-5 } }"#,
    ] {
        refused(
            &lateral_replace(hertz, c),
            "contact",
            r#"{"hertz": {"geometry""#,
        );
    }
    // the track
    for t in [
        r#"{ "model": { "rational": { "b": [0.0, 0.01], "a": [200.0, 1e6] } } }"#,
        r#"{ "fit": { "target": { "pin_jointed": { "track": {}, "distance_m": 0.0 } } } }"#,
        r#"{ "moving_load_rail": { "max_frequency_hz": 2500.0 } }"#,
    ] {
        let json = lateral_replace("\"standard_fit\"", t);
        let e = named(Scenario::from_json(&json).unwrap_err());
        assert!(e.contains("track"), "{e}");
    }
    // the integrator
    refused(
        &lateral_replace(
            "\"excitation\"",
            r#""integrator": { "exponential": { "event_substeps": 16 } }, "excitation""#,
        ),
        "integrator",
        "exponential",
    );
    // several wheels
    refused(
        &lateral_replace(
            "\"lateral\"",
            r#""wheels": { "offsets_m": [0.0, -2.5] }, "lateral""#,
        ),
        "wheels",
        "",
    );
    // the outputs that need the linear vertical model
    for o in ["linear", "equivalent_roughness", "advice"] {
        refused(
            &lateral_replace(
                "\"lateral\"",
                &format!("\"outputs\": {{ \"{o}\": true }}, \"lateral\""),
            ),
            &format!("outputs.{o}"),
            "",
        );
    }
    refused(
        &lateral_replace("\"lateral\"", r#""outputs": { "sound": {} }, "lateral""#),
        "outputs.sound",
        "linear vertical model",
    );
    // and each run refuses the other kind
    let s = Scenario::from_json(LATERAL).unwrap();
    let e = named(s.run().unwrap_err());
    assert!(e.contains("run_lateral"), "{e}");
    let e = named(
        Scenario::from_json(SAMPLE)
            .unwrap()
            .run_lateral()
            .unwrap_err(),
    );
    assert!(e.contains("lateral") && e.contains("Scenario::run"), "{e}");
}

/// The lateral solver with the creep force off and a centred contact is the vertical model: the
/// lateral and roll receptances are then driven by nothing, and the vertical force history is
/// the single-wheel run's (same wheel, track fit, contact, excitation, integrator steps) to
/// within 1e-6 of the preload. A modal wheel checks that its modes map to radial mode shapes
/// `1/√(modal mass)`. With automatic RK4 substeps the two models take different steps (the
/// lateral model's fastest rate includes its lateral and roll states), so they agree only to the
/// integration error: 6.7 N at the flat's 400 kN impact, checked within 1e-4 of the preload.
#[test]
fn uncoupled_centred_lateral_run_is_the_vertical_run() {
    let modal = r#"{ "modal": { "rigid_mass_kg": 600, "modes": [
  { "frequency_hz": 1350, "damping_ratio": 0.01, "modal_mass_kg": 250 },
  { "frequency_hz": 2600, "damping_ratio": 0.01, "modal_mass_kg": 400 }
] } }"#;
    let rigid = "{ \"rigid\": { \"mass_kg\": 600.0 } }";
    let uncoupled = lateral_with(r#"{ "contact_offset_m": 0.0, "coupled": false }"#);
    for (wheel, integrator, tolerance) in [
        (rigid, r#"{ "rk4": { "substeps": 4 } }"#, 1e-6),
        (modal, r#"{ "rk4": { "substeps": 4 } }"#, 1e-6),
        (rigid, r#"{ "rk4": { "substeps": null } }"#, 1e-4),
    ] {
        let lateral = uncoupled.replace(rigid, wheel).replace(
            "\"excitation\"",
            &format!("\"integrator\": {integrator}, \"excitation\""),
        );
        let s = Scenario::from_json(&lateral).unwrap();
        let lat = s.run_lateral().unwrap();
        let mut spec = s.spec().clone();
        spec.lateral = None;
        let vertical = Scenario::new(spec).unwrap().run().unwrap();
        let (a, b) = (lat.run().force_n(), vertical.simulation().force_n());
        assert_eq!(a.len(), b.len());
        let w = 100e3;
        let worst = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(worst <= tolerance * w, "{wheel} {integrator}: {worst:e} N");
        // the flat really hits: contact is lost, and the peak is several times the load
        assert!(lat.summary().contact_loss_fraction() > 0.0);
        assert!(lat.summary().peak_vertical_force_n() > 2.0 * w);
        assert_eq!(
            lat.summary().contact_loss_fraction(),
            vertical.summary().contact_loss_fraction()
        );
        // no creep force, and the centred contact does not roll the rail sideways
        assert!(lat
            .run()
            .lateral_force_n()
            .unwrap()
            .iter()
            .all(|f| f.abs() == 0.0));
        assert!(lat
            .run()
            .rail_lateral_m()
            .unwrap()
            .iter()
            .all(|x| x.abs() < 1e-15));
        eprintln!("{wheel} {integrator}: worst {worst:e} N");
    }
}

/// With the coupling on and the contact 10 mm off centre, the creep force is there, bounded by
/// μ F_z, and exactly zero whenever the wheel is off the rail; the vertical force is little
/// changed (the paper's §5: "the vertical interaction is found to be largely unaffected").
#[test]
fn coupled_offset_contact_has_a_creep_force_that_vanishes_without_contact() {
    let s = Scenario::from_json(LATERAL).unwrap();
    let out = s.run_lateral().unwrap();
    let r = out.run();
    let (fz, fy) = (r.force_n(), r.lateral_force_n().unwrap());
    assert_eq!(r.len(), 10240);
    let off: Vec<usize> = (0..fz.len()).filter(|&i| fz[i] <= 0.0).collect();
    assert!(
        off.len() > 10,
        "the flat must lift the wheel: {}",
        off.len()
    );
    for &i in &off {
        assert_eq!(fy[i], 0.0, "sample {i}: F_z = {}", fz[i]);
    }
    let sm = out.summary();
    assert!(
        sm.peak_lateral_force_n() > 1e3,
        "{}",
        sm.peak_lateral_force_n()
    );
    assert!(sm.max_lateral_to_normal_ratio() <= 0.3 + 1e-9);
    assert!(sm.max_lateral_to_normal_ratio() > 0.0);
    assert!(sm.lateral_force_spectrum().overall_db().is_finite());
    // the vertical force without the coupling
    let mut spec = s.spec().clone();
    spec.lateral.as_mut().unwrap().coupled = false;
    spec.outputs.fit_report = true;
    let alone = Scenario::new(spec).unwrap().run_lateral().unwrap();
    // the three fits' reports: the preset vertical fit, the lateral one at order 6
    assert!(out.fit_reports().is_none());
    let reports = alone.fit_reports().unwrap();
    assert_eq!(reports.vertical.order(), 4);
    assert_eq!(reports.lateral.order(), 6);
    assert_eq!(reports.roll.order(), 4);
    let (p, q) = (
        sm.peak_vertical_force_n(),
        alone.summary().peak_vertical_force_n(),
    );
    eprintln!(
        "peak F_z coupled {p:.1} N, uncoupled {q:.1} N; peak |F_y| {:.1} N, max ratio {:.4}, loss {:.4}",
        sm.peak_lateral_force_n(),
        sm.max_lateral_to_normal_ratio(),
        sm.contact_loss_fraction()
    );
    assert!((p / q - 1.0).abs() < 0.05, "{p} {q}");
    assert!(alone
        .run()
        .lateral_force_n()
        .unwrap()
        .iter()
        .all(|f| f.abs() == 0.0));
    // the time history's rows are the samples
    let csv = out.time_history_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some(
            "time_s,vertical_force_n,lateral_force_n,compression_m,wheel_lateral_m,rail_lateral_m,run_time_s"
        )
    );
    let row: Vec<f64> = lines
        .nth(2000)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    // from the start of the record; the run's clock last
    assert_eq!(row[0], 2000.0 / r.sample_rate_hz());
    assert_eq!(row[6], r.start_time_s() + 2000.0 / r.sample_rate_hz());
    assert_eq!(row[1], fz[2000]);
    assert_eq!(row[2], fy[2000]);
    assert_eq!(row[3], r.compression_m()[2000]);
    assert_eq!(row[4], r.wheel_lateral_m().unwrap()[2000]);
    assert_eq!(row[5], r.rail_lateral_m().unwrap()[2000]);
}

/// A sweep fits its track once, before its points, and shares it: every row equals the point run
/// alone (which fits the track itself).
#[test]
fn a_sweep_shares_its_fitted_track_and_rows_equal_lone_points() {
    use wheelrail::scenario::Sweep;
    let scenario = SAMPLE
        .replace(
            "\"track\": \"standard_fit\"",
            r#""track": { "fit": { "target": { "timoshenko": {} } } }"#,
        )
        .replace("\"duration_s\": 0.5", "\"duration_s\": 0.1");
    let sweep: Sweep = from_json_str(&format!(
        r#"{{"scenario": {scenario}, "speeds_m_per_s": [10.0, 20.0], "loads_n": [5e4, 1e5]}}"#
    ))
    .unwrap();
    let all: Vec<usize> = (0..sweep.len()).collect();
    let rows = sweep
        .run_observed(&all, &wheelrail::observe::Quiet)
        .unwrap();
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(
            *row,
            sweep
                .run_point_observed(i, &mut wheelrail::observe::Quiet)
                .unwrap(),
            "point {i}"
        );
    }
}

/// A sweep of a lateral scenario: the three fits are made once and shared, and each point's row
/// is the vertical summary with the lateral peak and `|F_y|/F_z` of the point's scenario run
/// alone (which fits again), bit for bit.
#[test]
fn sweeps_of_lateral_scenarios() {
    use wheelrail::observe::Quiet;
    use wheelrail::scenario::{Sweep, SweepRow};
    let short = LATERAL
        .replace("\"duration_s\": 0.1", "\"duration_s\": 0.05")
        .replace("\"low_hz\": 50.0", "\"low_hz\": 100.0")
        .replace("\"arrival_s\": 0.04", "\"arrival_s\": 0.03");
    let sw = from_json_str::<Sweep>(&format!(
        "{{\"scenario\": {short}, \"speeds_m_per_s\": [20.0, 30.0]}}"
    ))
    .unwrap();
    let rows = sw.run_observed(&[1, 0], &Quiet).unwrap();
    assert_eq!((rows[0].index, rows[1].index), (1, 0));
    for row in &rows {
        let (point, _) = sw.scenario_at(row.index).unwrap();
        let sm = point.run_lateral().unwrap().summary().clone();
        assert_eq!(row.peak_force_n, sm.peak_vertical_force_n());
        assert_eq!(row.min_force_n, sm.min_vertical_force_n());
        assert_eq!(row.contact_loss_fraction, sm.contact_loss_fraction());
        assert_eq!(row.peak_lateral_force_n, Some(sm.peak_lateral_force_n()));
        assert_eq!(
            row.max_lateral_to_normal_ratio,
            Some(sm.max_lateral_to_normal_ratio())
        );
        assert_eq!(row.lwa_db, None);
        assert!(row.peak_force_n > 100e3 && sm.peak_lateral_force_n() > 0.0);
        assert_eq!(SweepRow::from_csv_line(&row.to_csv_line()).unwrap(), *row);
    }
    // the speeds differ, so do the impacts
    assert_ne!(rows[0].peak_force_n, rows[1].peak_force_n);
}

/// `run_any` runs each configuration by its own run, and `files` writes what that run gives:
/// the same summary JSON and band CSVs, the time history only when asked for.
#[test]
fn one_path_for_every_configuration() {
    use wheelrail::csv::band_spectrum_to_csv;
    use wheelrail::scenario::AnyOutput;
    let no_history = |json: &str| {
        json.replacen(
            "\"speed_m_per_s\"",
            "\"outputs\": { \"time_history\": false }, \"speed_m_per_s\"",
            1,
        )
    };
    let lateral = LATERAL
        .replace("\"duration_s\": 0.1", "\"duration_s\": 0.05")
        .replace("\"low_hz\": 50.0", "\"low_hz\": 100.0");
    let single = Scenario::from_json(SAMPLE).unwrap();
    let o = single.run_any().unwrap();
    let AnyOutput::Single(one) = o.output() else {
        panic!("{o:?}")
    };
    assert_eq!(*one, single.run().unwrap());
    let files = o.files().unwrap();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "time_history.csv",
            "summary.json",
            "force_bands.csv",
            "loss_episodes.csv"
        ]
    );
    assert_eq!(
        files[1].1,
        serde_json::to_string_pretty(one.summary()).unwrap()
    );
    assert_eq!(
        files[2].1,
        wheelrail::csv::band_intervals_to_csv(
            one.summary().force_spectrum(),
            one.summary().force_interval().unwrap()
        )
        .unwrap()
    );
    assert_eq!(
        files[0].1,
        wheelrail::csv::time_history_to_csv(one.simulation())
    );
    let report = o.report();
    assert_eq!(report.len(), 1);
    assert!(report[0].starts_with(&format!("peak force {:.1} N", one.summary().peak_force_n())));

    let bogie = Scenario::from_json(&no_history(BOGIE)).unwrap();
    let o = bogie.run_any().unwrap();
    let AnyOutput::WheelSet(set) = o.output() else {
        panic!("{o:?}")
    };
    assert_eq!(*set, bogie.run_wheel_set().unwrap());
    let files = o.files().unwrap();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "summary.json",
            "force_bands_wheel_0.csv",
            "force_bands_wheel_1.csv"
        ]
    );
    assert_eq!(
        files[2].1,
        band_spectrum_to_csv(set.summaries()[1].force_spectrum())
    );
    assert_eq!(o.report().len(), 2);

    let lat = Scenario::from_json(&lateral).unwrap();
    let o = lat.run_any().unwrap();
    let AnyOutput::Lateral(l) = o.output() else {
        panic!("{o:?}")
    };
    assert_eq!(*l, lat.run_lateral().unwrap());
    let files = o.files().unwrap();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "time_history.csv",
            "summary.json",
            "force_bands.csv",
            "lateral_force_bands.csv"
        ]
    );
    assert_eq!(files[0].1, l.time_history_csv());
    assert_eq!(
        files[3].1,
        band_spectrum_to_csv(l.summary().lateral_force_spectrum())
    );
    assert!(o.report()[0].contains("peak lateral force"));
}

/// Errors of a run name the scenario's field, not an internal one: a record too short for the
/// lowest band or too long for one FFT (`settings.duration_s`, refused when read), a synthesised
/// roughness too long for one FFT (`settings.duration_s`), a sweep index beyond the sweep (`indices[j]`); a report
/// quotes an extreme offset in exponent form.
#[test]
fn run_errors_name_the_scenario_field() {
    use wheelrail::observe::Quiet;
    let short = LATERAL.replace("\"duration_s\": 0.1", "\"duration_s\": 0.05");
    let e = named(Scenario::from_json(&short).unwrap_err());
    assert!(
        e.contains("settings.duration_s") && e.contains("50 Hz band"),
        "{e}"
    );
    // a record of 2^22 samples, the most one FFT may have, and 3 277 settling samples before it
    let long = SAMPLE.replace("\"duration_s\": 0.5", "\"duration_s\": 128.0");
    let e = named(Scenario::from_json(&long).unwrap().run().unwrap_err());
    assert!(e.contains("settings.duration_s"), "{e}");
    let longer = SAMPLE.replace("\"duration_s\": 0.5", "\"duration_s\": 128.1");
    let e = named(Scenario::from_json(&longer).unwrap_err());
    assert!(e.contains("settings.duration_s"), "{e}");
    let sw = from_json_str::<wheelrail::scenario::Sweep>(&format!(
        "{{\"scenario\": {SAMPLE}, \"loads_n\": [5e4, 6e4]}}"
    ))
    .unwrap();
    let e = named(sw.run_observed(&[1, 999], &Quiet).unwrap_err());
    assert!(e.contains("indices[1]"), "{e}");
    let tiny = BOGIE.replace("[0.0, -2.5]", "[5e-324, -2.5]");
    let run = Scenario::from_json(&tiny).unwrap().run_any().unwrap();
    let report = run.report();
    assert!(
        report[0].starts_with("wheel at +5e-324 m: peak force"),
        "{report:?}"
    );
    assert!(report.iter().all(|l| l.len() < 200), "{report:?}");
}
