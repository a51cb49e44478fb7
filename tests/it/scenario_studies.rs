//! Scenario files for every study: each excitation and output of a scenario equals the same
//! computation assembled by hand through the library, the warnings fire where they must (and
//! not where they must not), and files referenced by a scenario are found and named in errors.
#![cfg(feature = "serde")]

use std::path::PathBuf;
use wheelrail::config::AnyContact;
use wheelrail::defect::{Passage, RailJoint, WheelFlat};
use wheelrail::diagnostics::Diagnostic;
use wheelrail::excitation::Excitation;
use wheelrail::integrate::Rk4;
use wheelrail::linear::LinearCoupling;
use wheelrail::roughness::{PaperRoughness, RoughnessSpectrum};
use wheelrail::scenario::{Scenario, Sweep};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::spectrum::BandSet;
use wheelrail::wheel::MassSpringWheel;
use wheelrail::{presets, Error};

/// A scratch folder of this test binary.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wheelrail-scenario-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A scenario: the mass–spring wheel on the standard fit with the preset Hertz law, 100 kN,
/// with `excitation`, `settings` and `outputs` as JSON fragments.
fn scenario_json(excitation: &str, settings: &str, speed: f64, outputs: &str) -> String {
    format!(
        r#"{{
  "wheel": {{ "mass_spring": {{ "mass_kg": 600.0, "stiffness_n_per_m": 1.0e10, "contact_mass_kg": 3.0 }} }},
  "track": "standard_fit",
  "contact": {{ "hertz": {{ "geometry": {{ "wheel_rolling_radius_m": 0.46, "rail_transverse_radius_m": 0.30 }} }} }},
  "excitation": {excitation},
  "settings": {settings},
  "speed_m_per_s": {speed:?},
  "outputs": {outputs}
}}"#
    )
}

fn solver() -> InteractionSolver<
    MassSpringWheel,
    wheelrail::track::RationalTrack,
    wheelrail::contact::Hertz,
    Rk4,
> {
    InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    )
}

fn has(d: &[Diagnostic], pred: impl Fn(&Diagnostic) -> bool) -> bool {
    d.iter().any(pred)
}

/// A flat scenario is the hand-assembled flat run, bit for bit; its peak is the paper's order
/// (2 mm new flat at 30 km/h: a few times the static load), with no warning at 102.4 kHz.
#[test]
fn flat_scenario_is_the_hand_assembled_run() {
    let v = 30.0 / 3.6;
    let settings =
        r#"{ "preload_n": 1e5, "sample_rate_hz": 102400, "duration_s": 0.1, "settle_s": 0.02 }"#;
    let json = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 }, "arrival_s": 0.035 } }"#,
        settings,
        v,
        "{}",
    );
    let out = Scenario::from_json(&json).unwrap().run().unwrap();
    let flat = WheelFlat::builder()
        .depth_m(2e-3)
        .wheel_radius_m(0.46)
        .build()
        .unwrap();
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.035)
        .duration_s(0.12 + 0.01)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let st = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(102400.0)
        .duration_s(0.1)
        .settle_s(0.02)
        .build()
        .unwrap();
    let hand = solver().run(&flat.excitation(&pass).unwrap(), &st).unwrap();
    assert_eq!(out.simulation().force_n(), hand.force_n());
    let w = 1e5;
    let peak = out.summary().peak_force_n() / w;
    assert!(peak > 2.0 && peak < 6.0, "peak {peak} W");
    assert!(out.diagnostics().is_empty(), "{:?}", out.diagnostics());
}

/// The same flat sampled at 2 kHz: the peak falls between samples and the run says so.
#[test]
fn an_impact_sampled_too_slowly_is_flagged() {
    let v = 30.0 / 3.6;
    let json = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 2000, "duration_s": 0.1, "settle_s": 0.02 }"#,
        v,
        "{}",
    )
    .replace(
        r#""outputs""#,
        r#""bands": { "low_hz": 50, "high_hz": 630 }, "outputs""#,
    );
    let out = Scenario::from_json(&json).unwrap().run().unwrap();
    assert!(
        has(out.diagnostics(), |d| matches!(
            d,
            Diagnostic::SampledPeakLow { .. }
        )),
        "{:?}",
        out.diagnostics()
    );
    // and the warning is right: the 2 kHz peak is below the 102.4 kHz one
    let fine = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 102400, "duration_s": 0.1, "settle_s": 0.02 }"#,
        v,
        "{}",
    );
    let f = Scenario::from_json(&fine).unwrap().run().unwrap();
    assert!(out.summary().peak_force_n() < 0.99 * f.summary().peak_force_n());
}

/// A joint scenario equals the hand-assembled joint passage.
#[test]
fn joint_scenario_is_the_hand_assembled_run() {
    let v = 100.0 / 3.6;
    let json = scenario_json(
        r#"{ "joint": { "joint": { "gap_m": 7e-3, "step_up_m": 0.0, "dip_depth_m": 5e-3, "dip_length_m": 0.5 } } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 51200, "duration_s": 0.1, "settle_s": 0.03 }"#,
        v,
        "{}",
    );
    let out = Scenario::from_json(&json).unwrap().run().unwrap();
    let joint = RailJoint::builder()
        .gap_m(7e-3)
        .dip_depth_m(5e-3)
        .build()
        .unwrap();
    // the default arrival: settle + a fifth of the record
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.03 + 0.02)
        .duration_s(0.13 + 0.01)
        .spacing_m(5e-5)
        .build()
        .unwrap();
    let st = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(51200.0)
        .duration_s(0.1)
        .settle_s(0.03)
        .build()
        .unwrap();
    let hand = solver()
        .run(&joint.excitation(&pass, 0.46).unwrap(), &st)
        .unwrap();
    assert_eq!(out.simulation().force_n(), hand.force_n());
    assert!(out.summary().peak_force_n() > 1.2e5);
}

/// A measured flat read from CSV (a new 2 mm flat sampled every 0.2 mm) gives the closed-form
/// flat's peak within 1 %.
#[test]
fn measured_flat_from_csv_matches_the_closed_form() {
    let dir = scratch("flat");
    let flat = WheelFlat::builder().depth_m(2e-3).build().unwrap();
    let half = flat.length_m();
    let n = (2.0 * half / 2e-4).round() as usize;
    let mut csv = String::from("distance_m,displacement_m\n");
    for i in 0..=n {
        let x = -half + i as f64 * 2.0 * half / n as f64;
        csv.push_str(&format!("{x:e},{:e}\n", flat.profile_m(x)));
    }
    std::fs::write(dir.join("flat.csv"), csv).unwrap();
    let settings =
        r#"{ "preload_n": 1e5, "sample_rate_hz": 102400, "duration_s": 0.1, "settle_s": 0.02 }"#;
    let v = 30.0 / 3.6;
    let measured = scenario_json(
        r#"{ "measured_flat": { "path": "flat.csv", "wheel_radius_m": 0.46 } }"#,
        settings,
        v,
        "{}",
    );
    std::fs::write(dir.join("s.json"), &measured).unwrap();
    let m = Scenario::from_file(dir.join("s.json"))
        .unwrap()
        .run()
        .unwrap();
    let closed = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } }"#,
        settings,
        v,
        "{}",
    );
    let c = Scenario::from_json(&closed).unwrap().run().unwrap();
    let (a, b) = (m.summary().peak_force_n(), c.summary().peak_force_n());
    assert!(
        (a / b - 1.0).abs() < 0.01,
        "measured {a} vs closed form {b}"
    );
    // the file is named when it is missing, with the field
    let gone = Scenario::from_json(&measured).unwrap().run().unwrap_err();
    match gone {
        Error::Scenario { path, reason } => {
            assert_eq!(path, "excitation.measured_flat.path");
            assert!(reason.contains("flat.csv"), "{reason}");
        }
        e => panic!("{e}"),
    }
}

/// A roughness CSV is the inline spectrum, bit for bit; a table that does not reach a band is
/// flagged per band; the advisor and eq. 3 are the library's own.
#[test]
fn roughness_csv_equals_the_inline_spectrum_and_outputs_are_the_library_s() {
    let dir = scratch("csv");
    let table = RoughnessSpectrum::new(
        vec![0.1, 0.063, 0.04, 0.025, 0.016, 0.01],
        vec![6.0, 4.0, 2.0, 0.0, -3.0, -6.0],
    )
    .unwrap();
    std::fs::write(
        dir.join("r.csv"),
        wheelrail::csv::roughness_spectrum_to_csv(&table),
    )
    .unwrap();
    let settings =
        r#"{ "preload_n": 1e5, "sample_rate_hz": 32768, "duration_s": 0.25, "settle_s": 0.05 }"#;
    let v = 100.0 / 3.6;
    let outputs =
        r#"{ "linear": true, "equivalent_roughness": true, "advice": true, "fit_report": true }"#;
    let from_file = scenario_json(
        r#"{ "roughness_csv": { "path": "r.csv", "seed": 3 } }"#,
        settings,
        v,
        outputs,
    );
    std::fs::write(dir.join("s.json"), &from_file).unwrap();
    let a = Scenario::from_file(dir.join("s.json"))
        .unwrap()
        .run()
        .unwrap();
    let inline = scenario_json(
        &format!(
            r#"{{ "roughness": {{ "spectrum": {}, "seed": 3 }} }}"#,
            serde_json::to_string(&table).unwrap()
        ),
        settings,
        v,
        outputs,
    );
    let b = Scenario::from_json(&inline).unwrap().run().unwrap();
    assert_eq!(a.simulation().force_n(), b.simulation().force_n());
    assert_eq!(a.summary(), b.summary());

    // the table reaches 100 mm … 10 mm: at 27.8 m/s, 278 Hz … 2.78 kHz
    let missing: Vec<f64> = a
        .diagnostics()
        .iter()
        .filter_map(|d| match d {
            Diagnostic::BandNotCovered { band_hz, .. } => Some(*band_hz),
            _ => None,
        })
        .collect();
    let bands = BandSet::rolling_noise();
    let expected: Vec<f64> = bands
        .bands()
        .filter(|b| table.level_at_wavelength_db(v / b.center_hz()).is_none())
        .map(|b| b.nominal_hz())
        .collect();
    assert_eq!(missing, expected);
    assert!(missing.contains(&50.0) && missing.contains(&5000.0) && !missing.contains(&1000.0));

    // eq. 3 from the table through the same linear coupling
    let track = presets::standard_track_fit();
    let wheel = MassSpringWheel::default();
    let c = LinearCoupling::from_contact(&wheel, &track, &presets::hertz(), 1e5).unwrap();
    let expect = c
        .force_spectrum(&table.to_frequency_bands(v, bands).unwrap())
        .unwrap();
    assert_eq!(a.linear_force_spectrum(), Some(&expect));
    let eq = wheelrail::hybrid::equivalent_roughness(a.summary().force_spectrum(), &c).unwrap();
    assert_eq!(a.equivalent_roughness(), Some(&eq));
    let advice = wheelrail::linear::Advisor::new(&wheel, &track, presets::hertz())
        .advise(&table, v, 1e5)
        .unwrap();
    assert_eq!(a.advice(), Some(&advice));
    assert_eq!(a.fit_report(), Some(&presets::standard_track_fit_report()));
}

/// With the contact linearised, the time-domain force spectrum of a sinusoidal input equals
/// eq. 3 from the recorded input in the band of the sine (0.05 dB), and so does the equivalent
/// roughness give back the input there.
#[test]
fn linearised_scenario_agrees_with_eq3_in_the_excited_band() {
    let json = scenario_json(
        r#"{ "sinusoid": { "amplitude_m": 1e-6, "frequency_hz": 800 } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 51200, "duration_s": 0.5, "settle_s": 0.2 }"#,
        30.0,
        r#"{ "linear": true, "equivalent_roughness": true }"#,
    )
    .replace(
        r#""track": "standard_fit","#,
        r#""track": "standard_fit", "linearise_contact": true,"#,
    );
    let out = Scenario::from_json(&json).unwrap().run().unwrap();
    let band = BandSet::rolling_noise()
        .bands()
        .position(|b| (b.nominal_hz() - 800.0).abs() < 1.0)
        .unwrap();
    let nl = out.summary().force_spectrum().levels_db()[band];
    let lin = out.linear_force_spectrum().unwrap().levels_db()[band];
    assert!(
        (nl - lin).abs() < 0.05,
        "time domain {nl} dB vs eq. 3 {lin} dB"
    );
    // equivalent roughness = the sine's band level: 20 log10(1 µm/√2 / 1 µm) = −3.01 dB
    let r = out.equivalent_roughness().unwrap().levels_db()[band];
    assert!((r + 3.0103).abs() < 0.05, "equivalent roughness {r} dB");
}

/// A measured profile read from CSV: a sampled sine of 40 mm wavelength rolled at 32 m/s is the
/// 800 Hz sinusoid scenario's force within 0.05 dB in its band; a profile that ends early, or one
/// sampled every 5 mm, is flagged.
#[test]
fn measured_profile_from_csv_and_its_warnings() {
    let dir = scratch("profile");
    let (lambda, amp) = (0.04, 1e-6);
    let mut csv = String::from("distance_m,displacement_um\n");
    let dx = 2e-4;
    for i in 0..=100_000 {
        let x = i as f64 * dx;
        csv.push_str(&format!(
            "{x:e},{:e}\n",
            1e6 * amp * (2.0 * std::f64::consts::PI * x / lambda).sin()
        ));
    }
    std::fs::write(dir.join("p.csv"), csv).unwrap();
    let v = 32.0;
    let settings =
        r#"{ "preload_n": 1e5, "sample_rate_hz": 51200, "duration_s": 0.4, "settle_s": 0.2 }"#;
    let json = scenario_json(
        r#"{ "measured_profile": { "path": "p.csv" } }"#,
        settings,
        v,
        "{}",
    );
    std::fs::write(dir.join("s.json"), &json).unwrap();
    let p = Scenario::from_file(dir.join("s.json"))
        .unwrap()
        .run()
        .unwrap();
    // 20 m of profile, 0.6 s × 32 m/s = 19.2 m of run: covered
    assert!(
        !has(p.diagnostics(), |d| matches!(
            d,
            Diagnostic::ExcitationShorterThanRun { .. }
        )),
        "{:?}",
        p.diagnostics()
    );
    let s = scenario_json(
        r#"{ "sinusoid": { "amplitude_m": 1e-6, "frequency_hz": 800 } }"#,
        settings,
        v,
        "{}",
    );
    let s = Scenario::from_json(&s).unwrap().run().unwrap();
    let band = BandSet::rolling_noise()
        .bands()
        .position(|b| (b.nominal_hz() - 800.0).abs() < 1.0)
        .unwrap();
    let (a, b) = (
        p.summary().force_spectrum().levels_db()[band],
        s.summary().force_spectrum().levels_db()[band],
    );
    assert!((a - b).abs() < 0.05, "profile {a} dB vs sinusoid {b} dB");

    // a faster run outlasts the profile
    let fast = scenario_json(
        r#"{ "measured_profile": { "path": "p.csv" } }"#,
        settings,
        40.0,
        "{}",
    );
    let f = Scenario::from_json(&fast)
        .unwrap()
        .with_base_dir(Some(dir.clone()))
        .run()
        .unwrap();
    assert!(has(f.diagnostics(), |d| matches!(
        d,
        Diagnostic::ExcitationShorterThanRun { .. }
    )));
    // a 5 mm spacing is coarse against the 100 kN patch (2a ≈ 14 mm)
    let mut coarse = String::from("distance_m,displacement_m\n");
    for i in 0..=5000 {
        coarse.push_str(&format!("{:e},0\n", i as f64 * 5e-3));
    }
    std::fs::write(dir.join("coarse.csv"), coarse).unwrap();
    let c = scenario_json(
        r#"{ "measured_profile": { "path": "coarse.csv" } }"#,
        settings,
        v,
        "{}",
    );
    let c = Scenario::from_json(&c)
        .unwrap()
        .with_base_dir(Some(dir))
        .run()
        .unwrap();
    let found = c.diagnostics().iter().find_map(|d| match d {
        Diagnostic::ProfileSpacingCoarse {
            spacing_m,
            patch_length_m,
            ..
        } => Some((*spacing_m, *patch_length_m)),
        _ => None,
    });
    let (s, patch) = found.expect("a coarse spacing is flagged");
    let a = presets::hertz()
        .contact_patch(1e5)
        .unwrap()
        .semi_axis_rolling_m();
    assert!((s - 5e-3).abs() < 1e-12 && (patch - 2.0 * a).abs() < 1e-12);
}

/// A profile the contact never reaches gives a constant force and no impact warning.
#[test]
fn no_peak_warning_without_an_impact() {
    let dir = scratch("far");
    std::fs::write(
        dir.join("p.csv"),
        "distance_m,displacement_m\n0,0\n1,1e-6\n2,0\n",
    )
    .unwrap();
    let json = scenario_json(
        r#"{ "measured_profile": { "path": "p.csv", "start_m": 1e6 } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 16384, "duration_s": 0.1 }"#,
        30.0,
        "{}",
    );
    let out = Scenario::from_json(&json)
        .unwrap()
        .with_base_dir(Some(dir))
        .run()
        .unwrap();
    assert!(
        !has(out.diagnostics(), |d| matches!(
            d,
            Diagnostic::SampledPeakLow { .. }
        )),
        "{:?}",
        out.diagnostics()
    );
}

/// A paper case rescaled at the run's speed says so; fixed at a speed it does not.
#[test]
fn rescaled_paper_roughness_is_flagged_fixed_is_not() {
    let settings = r#"{ "preload_n": 1e5, "sample_rate_hz": 16384, "duration_s": 0.1 }"#;
    let rescaled = scenario_json(
        r#"{ "paper_roughness": { "case": "moderate", "seed": 1 } }"#,
        settings,
        20.0,
        "{}",
    );
    let a = Scenario::from_json(&rescaled).unwrap().run().unwrap();
    assert!(has(a.diagnostics(), |d| matches!(
        d,
        Diagnostic::RoughnessRescaledWithSpeed { .. }
    )));
    let fixed = scenario_json(
        r#"{ "paper_roughness": { "case": "moderate", "seed": 1, "fixed_at_speed_m_per_s": 33.333333333333336 } }"#,
        settings,
        20.0,
        "{}",
    );
    let b = Scenario::from_json(&fixed).unwrap().run().unwrap();
    assert!(!has(b.diagnostics(), |d| matches!(
        d,
        Diagnostic::RoughnessRescaledWithSpeed { .. }
    )));
    // the fixed surface at 20 m/s has less r.m.s. in 250–5000 Hz than the rescaled one
    let fixed_spec = PaperRoughness::Moderate.fixed_at(120.0 / 3.6).unwrap();
    assert!(fixed_spec.rms_m(20.0, 250.0, 5000.0).unwrap() < PaperRoughness::Moderate.rms_m());
    assert!(b.summary().force_spectrum().rms() < a.summary().force_spectrum().rms());
}

/// Outputs that the scenario cannot give are refused when it is read, naming the output.
#[test]
fn impossible_outputs_are_refused_by_name() {
    let settings = r#"{ "preload_n": 1e5, "sample_rate_hz": 16384, "duration_s": 0.1 }"#;
    let flat = r#"{ "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 } } }"#;
    let e = Scenario::from_json(&scenario_json(
        flat,
        settings,
        10.0,
        r#"{ "advice": true }"#,
    ))
    .unwrap_err();
    assert!(e.to_string().contains("outputs.advice"), "{e}");
    let model = scenario_json("\"smooth\"", settings, 10.0, r#"{ "fit_report": true }"#).replace(
        r#""standard_fit""#,
        r#"{ "model": { "rational": { "b": [0.0, 0.01], "a": [200.0, 1e6] } } }"#,
    );
    let e = Scenario::from_json(&model).unwrap_err();
    assert!(e.to_string().contains("outputs.fit_report"), "{e}");
    let bad_filter = r#"{ "sound": { "filter": { "cnossos": { "wheel_diameter_m": -1 } } } }"#;
    let e = Scenario::from_json(&scenario_json(flat, settings, 10.0, bad_filter)).unwrap_err();
    assert!(e.to_string().contains("wheel_diameter_m"), "{e}");
    let late =
        r#"{ "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 }, "arrival_s": -1 } }"#;
    let e = Scenario::from_json(&scenario_json(late, settings, 10.0, "{}")).unwrap_err();
    assert!(e.to_string().contains("excitation.flat.arrival_s"), "{e}");
}

/// The sound output is the hybrid chain of the library, called by hand.
#[test]
fn sound_output_is_the_library_hybrid_chain() {
    let v = 50.0 / 3.6;
    let json = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 } } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 40960, "duration_s": 0.2, "settle_s": 0.02 }"#,
        v,
        r#"{ "sound": { "filter": { "cnossos": { "wheel_diameter_m": 0.92 } } } }"#,
    );
    let out = Scenario::from_json(&json).unwrap().run().unwrap();
    let sound = out.sound().unwrap();
    let wheel = presets::modal_wheel();
    let track = wheelrail::track::TimoshenkoTrack::standard();
    let model = wheelrail::radiation::NoiseModel::new(
        &wheel,
        &track,
        &AnyContact::from(presets::hertz()),
        1e5,
        wheelrail::radiation::Radiation::reference(),
    )
    .unwrap();
    let filter = wheelrail::contact::filter::CnossosFilter::new(0.92, 1e5).unwrap();
    let (sw, st) = (MassSpringWheel::default(), presets::standard_track_fit());
    let simple = LinearCoupling::from_contact(&sw, &st, &presets::hertz(), 1e5).unwrap();
    let hand = model
        .with_filter(&filter)
        .from_force_record(
            out.simulation().force_n(),
            40960.0,
            1e5,
            &simple,
            v,
            BandSet::rolling_noise(),
        )
        .unwrap();
    assert_eq!(sound, &hand);
    let lwa = out.summary().lwa_db().unwrap();
    assert_eq!(lwa, hand.lwa_db());
    assert!(lwa > 90.0 && lwa < 140.0, "{lwa}");
    // the energy over the record: the record's length as sampled, the same chain
    let record_s = out.simulation().len() as f64 / 40960.0;
    assert_eq!(out.summary().record_s(), record_s);
    assert_eq!(
        out.summary().sound_energy_a_db(),
        Some(hand.energy_level_a_db(record_s).unwrap())
    );
}

/// A sweep from a file finds its scenario's files; the parallel run equals point-by-point runs.
#[test]
fn sweep_from_file_runs_in_parallel_as_in_series() {
    let dir = scratch("sweep");
    let table = RoughnessSpectrum::iso3095_limit();
    std::fs::write(
        dir.join("iso.csv"),
        wheelrail::csv::roughness_spectrum_to_csv(&table),
    )
    .unwrap();
    let sc = scenario_json(
        r#"{ "roughness_csv": { "path": "iso.csv", "seed": 1 } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 16384, "duration_s": 0.1, "settle_s": 0.02 }"#,
        20.0,
        "{}",
    );
    let sweep =
        format!(r#"{{ "scenario": {sc}, "speeds_m_per_s": [10, 20], "seeds": [1, 2, 3] }}"#);
    std::fs::write(dir.join("sweep.json"), sweep).unwrap();
    let sw = Sweep::from_file(dir.join("sweep.json")).unwrap();
    assert_eq!(sw.len(), 6);
    let all: Vec<usize> = (0..sw.len()).collect();
    let par = sw.run_observed(&all, &wheelrail::observe::Quiet).unwrap();
    for (i, row) in par.iter().enumerate() {
        let one = sw
            .run_point_observed(i, &mut wheelrail::observe::Quiet)
            .unwrap();
        assert_eq!(row, &one);
        assert_eq!(row.seed, Some([1, 2, 3][i % 3]));
    }
    let line = par[4].to_csv_line();
    assert_eq!(
        wheelrail::scenario::SweepRow::from_csv_line(&line).unwrap(),
        par[4]
    );
}

/// The excitation of a flat scenario is the flat's, at the default arrival time.
#[test]
fn default_arrival_is_a_fifth_into_the_record() {
    let json = scenario_json(
        r#"{ "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 } } }"#,
        r#"{ "preload_n": 1e5, "sample_rate_hz": 16384, "duration_s": 0.5, "settle_s": 0.1 }"#,
        10.0,
        "{}",
    );
    let e = Scenario::from_json(&json).unwrap().excitation().unwrap();
    // the centre of the flat (its deepest input) at 0.1 + 0.2 × 0.5 = 0.2 s
    assert!((e.displacement_m(0.2) - 1e-3).abs() < 2e-5);
    assert!(e.displacement_m(0.15).abs() < 1e-12);
}
