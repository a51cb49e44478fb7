//! The `wheelrail` command line end to end, as a user runs it: each command's outputs equal what
//! the library computes for the same input, bit for bit; bad files and bad values give exit codes
//! 2 and 1 with the file or parameter named.
#![cfg(feature = "cli")]

use std::path::PathBuf;
use std::process::Command;
use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec, RoughnessSpectrum};
use wheelrail::scenario::Scenario;
use wheelrail::track::TimoshenkoTrack;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wheelrail"))
}

/// Asserts that a command succeeded, showing its standard error if not.
fn succeeded(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn scratch(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn run_writes_what_the_library_computes() {
    let dir = scratch("cli_run");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.json");
    let out = bin()
        .args(["run", scenario, "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    succeeded(&out);
    let lib = Scenario::from_json(&std::fs::read_to_string(scenario).unwrap())
        .unwrap()
        .run()
        .unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["peak_force_n"].as_f64().unwrap(),
        lib.summary().peak_force_n()
    );
    let history = std::fs::read_to_string(dir.join("time_history.csv")).unwrap();
    assert_eq!(history.lines().count(), lib.simulation().len() + 1);
    let row: Vec<f64> = history
        .lines()
        .nth(5)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(row[1], lib.simulation().force_n()[4]);
    assert!(std::fs::read_to_string(dir.join("force_bands.csv"))
        .unwrap()
        .starts_with("centre_hz,"));
}

/// A bogie on the moving-load rail: one force column and one summary per wheel, as the library
/// computes them.
#[test]
fn run_writes_every_wheel_of_a_bogie() {
    let dir = scratch("cli_bogie");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario_bogie.json");
    let out = bin()
        .args(["run", scenario, "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    succeeded(&out);
    let lib = Scenario::from_file(scenario)
        .unwrap()
        .run_wheel_set()
        .unwrap();
    let history = std::fs::read_to_string(dir.join("time_history.csv")).unwrap();
    let mut lines = history.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,wheel_0_force_n,wheel_1_force_n,run_time_s")
    );
    assert_eq!(lines.count(), lib.run().recorded_samples() as usize);
    let row: Vec<f64> = history
        .lines()
        .nth(900)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap())
        .collect();
    assert_eq!(row[0], 899.0 / lib.run().sample_rate_hz());
    assert_eq!(row[1], lib.run()[0].force_n()[899]);
    assert_eq!(row[2], lib.run()[1].force_n()[899]);
    assert_eq!(row[3], lib.run()[0].time_s(899));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for i in 0..2 {
        assert_eq!(
            summary["wheels"][i]["peak_force_n"].as_f64().unwrap(),
            lib.summaries()[i].peak_force_n()
        );
        assert!(
            std::fs::read_to_string(dir.join(format!("force_bands_wheel_{i}.csv")))
                .unwrap()
                .starts_with("centre_hz,")
        );
    }
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("wheel at -2.5 m"), "{said}");
}

/// A lateral scenario: both forces and the lateral displacements, the summary of both forces and
/// both band files, as the library computes them.
#[test]
fn run_writes_the_lateral_forces() {
    let dir = scratch("cli_lateral");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario_lateral.json");
    let out = bin()
        .args(["run", scenario, "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    succeeded(&out);
    let lib = Scenario::from_file(scenario)
        .unwrap()
        .run_lateral()
        .unwrap();
    let history = std::fs::read_to_string(dir.join("time_history.csv")).unwrap();
    assert_eq!(history, lib.time_history_csv());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["peak_vertical_force_n"].as_f64().unwrap(),
        lib.summary().peak_vertical_force_n()
    );
    assert_eq!(
        summary["peak_lateral_force_n"].as_f64().unwrap(),
        lib.summary().peak_lateral_force_n()
    );
    assert_eq!(
        summary["max_lateral_to_normal_ratio"].as_f64().unwrap(),
        lib.summary().max_lateral_to_normal_ratio()
    );
    for f in ["force_bands.csv", "lateral_force_bands.csv"] {
        assert!(std::fs::read_to_string(dir.join(f))
            .unwrap()
            .starts_with("centre_hz,"));
    }
    let said = String::from_utf8_lossy(&out.stdout);
    assert_eq!(said.lines().count(), 1, "{said}");
    assert!(said.contains("peak lateral force"), "{said}");
}

#[test]
fn roughness_of_a_record() {
    let dir = scratch("cli_roughness");
    let dx = 2.5e-4;
    let iso = RoughnessSpectrum::iso3095_limit();
    let r = iso
        .shifted_db(-3.0)
        .unwrap()
        .synthesize_profile(dx, 1 << 15, 5)
        .unwrap();
    let x: Vec<f64> = (0..r.samples().len()).map(|i| i as f64 * dx).collect();
    let mut csv = String::from("distance_m,displacement_m\n");
    for (a, b) in x.iter().zip(r.samples()) {
        csv.push_str(&format!("{a:e},{b:e}\n"));
    }
    let record = dir.join("record.csv");
    std::fs::write(&record, csv).unwrap();
    let spectrum = dir.join("spectrum.csv");
    let out = bin()
        .arg("roughness")
        .arg(&record)
        .arg("--out")
        .arg(&spectrum)
        .output()
        .unwrap();
    succeeded(&out);
    // 8 m of record: one segment of its length, shorter than the 32 m that resolve the
    // limit's 400 mm band, so the longest bands are not assessed and the limit is not "met"
    let message = String::from_utf8_lossy(&out.stderr);
    assert!(message.contains("the record is shorter"), "{message}");
    assert!(
        message.contains("ISO 3095:2013 limit not assessed over its whole range")
            && message.contains("not assessed (longer segments resolve them)"),
        "{message}"
    );
    let got =
        wheelrail::csv::roughness_spectrum_from_csv(&std::fs::read_to_string(&spectrum).unwrap())
            .unwrap();
    let spec = ProfileAnalysisSpec::default();
    let want = ProfileAnalysis::new(ProfileAnalysisSpec {
        segment_length_m: spec
            .segment_length_resolving_m(wheelrail::roughness::ISO3095_LONGEST_M)
            .unwrap(),
        ..spec
    })
    .unwrap()
    .analyse_record(&x, r.samples())
    .unwrap();
    assert_eq!(&got, want.spectrum());
    assert_eq!(want.segments(), 1);

    // a 5 µm, 50 mm corrugation on 40 m of record below the limit: exceeded by default, not
    // assessed with 2 m segments — never met
    let r = iso
        .shifted_db(-6.0)
        .unwrap()
        .synthesize_profile(dx, 160_000, 7)
        .unwrap();
    let mut csv = String::from("distance_m,displacement_m\n");
    for (i, b) in r.samples().iter().enumerate() {
        let c = 5e-6 * (2.0 * std::f64::consts::PI * i as f64 * dx / 0.05).sin();
        csv.push_str(&format!("{:e},{:e}\n", i as f64 * dx, b + c));
    }
    std::fs::write(&record, csv).unwrap();
    let said = |args: &[&str]| {
        let out = bin()
            .arg("roughness")
            .arg(&record)
            .args(args)
            .arg("--out")
            .arg(&spectrum)
            .output()
            .unwrap();
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let m = said(&[]);
    assert!(m.contains("limit exceeded (worst band 50 mm"), "{m}");
    let m = said(&["--segment-m", "2"]);
    assert!(m.contains("limit not assessed over its whole range"), "{m}");
    assert!(m.contains("400–31.5 mm not assessed"), "{m}");
}

#[test]
fn fit_a_track() {
    let dir = scratch("cli_fit");
    let track = dir.join("track.json");
    std::fs::write(
        &track,
        serde_json::to_string(&TimoshenkoTrack::standard()).unwrap(),
    )
    .unwrap();
    let fitted = dir.join("fitted.json");
    let out = bin()
        .arg("fit")
        .arg(&track)
        .args(["--order", "4", "--out"])
        .arg(&fitted)
        .output()
        .unwrap();
    succeeded(&out);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&fitted).unwrap()).unwrap();
    let t: wheelrail::track::RationalTrack =
        wheelrail::scenario::from_json_str(&v["track"].to_string()).unwrap();
    let o = wheelrail::fit::FitOptions::builder()
        .order(4)
        .build()
        .unwrap();
    let (lib, _) = wheelrail::track::RationalTrack::fit(&TimoshenkoTrack::standard(), &o).unwrap();
    assert_eq!(t, lib);
    assert!(v["report"].is_object());
}

#[test]
fn errors_name_the_file_or_the_parameter() {
    let dir = scratch("cli_errors");
    let missing = dir.join("missing.json");
    let out = bin()
        .arg("run")
        .arg(&missing)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"wheel": {"rigid": {"mass_kg": -1}}}"#).unwrap();
    let out = bin()
        .arg("run")
        .arg(&bad)
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.json"));
    let track = dir.join("track.json");
    std::fs::write(
        &track,
        serde_json::to_string(&TimoshenkoTrack::standard()).unwrap(),
    )
    .unwrap();
    let out = bin()
        .arg("fit")
        .arg(&track)
        .args(["--order", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("order"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // an invalid track file is called a track, not a scenario
    let bad_track = dir.join("bad_track.json");
    std::fs::write(&bad_track, r#"{"rail": 1}"#).unwrap();
    let out = bin().arg("fit").arg(&bad_track).output().unwrap();
    let e = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("track: at") && !e.contains("scenario"), "{e}");
    let record = dir.join("record.csv");
    std::fs::write(&record, "distance_m,displacement_m\n0,1e-6\n0.001,abc\n").unwrap();
    let out = bin().arg("roughness").arg(&record).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("record.csv") && e.contains("line 3"), "{e}");
}

/// A sweep split into three shards and merged is the unsharded sweep byte for byte; a missing
/// shard is reported.
#[test]
fn sharded_sweep_merges_to_the_whole() {
    let dir = scratch("cli_sweep");
    let scenario: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.json"))
            .unwrap(),
    )
    .unwrap();
    let sweep = serde_json::json!({
        "scenario": scenario,
        "speeds_m_per_s": [20.0, 30.0],
        "loads_n": [50e3, 100e3],
        "seeds": [1, 2],
    });
    let file = dir.join("sweep.json");
    std::fs::write(&file, sweep.to_string()).unwrap();
    let whole = dir.join("whole");
    let out = bin()
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&whole)
        .output()
        .unwrap();
    succeeded(&out);
    let shards = dir.join("shards");
    for k in 0..3 {
        let out = bin()
            .arg("sweep")
            .arg(&file)
            .arg("--out")
            .arg(&shards)
            .args(["--shard", &format!("{k}/3")])
            .output()
            .unwrap();
        succeeded(&out);
    }
    let merged = dir.join("merged.csv");
    let out = bin()
        .arg("merge")
        .arg(&shards)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    succeeded(&out);
    let a = std::fs::read(whole.join("sweep.csv")).unwrap();
    let b = std::fs::read(&merged).unwrap();
    assert_eq!(a, b);
    assert_eq!(String::from_utf8(a).unwrap().lines().count(), 2 + 8);
    std::fs::remove_file(shards.join("sweep-1-of-3.csv")).unwrap();
    let out = bin()
        .arg("merge")
        .arg(&shards)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
    let out = bin()
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&shards)
        .args(["--shard", "3/3"])
        .output()
        .unwrap();
    // a bad argument, like one that does not parse
    assert_eq!(out.status.code(), Some(2));
}

/// `wheelrail run` of a scenario with every output and a referenced roughness file writes one
/// file per output, equal to the library's result, prints the run's warnings, and exits 2 naming
/// the field and the file when the referenced file is missing.
#[test]
fn run_writes_every_output_and_the_warnings() {
    let dir = scratch("cli_outputs");
    // a table that does not reach every band: warnings expected
    std::fs::write(
        dir.join("rail.csv"),
        "wavelength_mm,level_db\n80,6\n40,3\n20,0\n10,-4\n",
    )
    .unwrap();
    let scenario = r#"{
  "wheel": { "rigid": { "mass_kg": 600 } },
  "track": "standard_fit",
  "contact": { "hertz": { "geometry": { "wheel_rolling_radius_m": 0.46, "rail_transverse_radius_m": 0.30 } } },
  "excitation": { "roughness_csv": { "path": "rail.csv", "seed": 4 } },
  "settings": { "preload_n": 1e5, "sample_rate_hz": 32768, "duration_s": 0.25, "settle_s": 0.05 },
  "speed_m_per_s": 27.8,
  "outputs": { "time_history": false, "linear": true, "equivalent_roughness": true, "advice": true,
               "fit_report": true, "sound": { "filter": { "cnossos": { "wheel_diameter_m": 0.92 } } } }
}"#;
    let file = dir.join("scenario.json");
    std::fs::write(&file, scenario).unwrap();
    let out_dir = dir.join("out");
    let out = bin()
        .args(["run"])
        .arg(&file)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: the roughness table does not reach the 50 Hz band"),
        "{stderr}"
    );
    let lib = Scenario::from_file(&file).unwrap().run().unwrap();
    // a random record's bands carry their intervals
    let text = std::fs::read_to_string(out_dir.join("force_bands.csv")).unwrap();
    let iv = lib.summary().force_interval().unwrap();
    assert_eq!(
        text,
        wheelrail::csv::band_intervals_to_csv(lib.summary().force_spectrum(), iv).unwrap()
    );
    for (name, expected) in [
        ("linear_force_bands.csv", lib.linear_force_spectrum()),
        ("equivalent_roughness.csv", lib.equivalent_roughness()),
    ] {
        let text = std::fs::read_to_string(out_dir.join(name)).unwrap();
        assert_eq!(
            text,
            wheelrail::csv::band_spectrum_to_csv(expected.unwrap()),
            "{name}"
        );
    }
    let sound = std::fs::read_to_string(out_dir.join("sound_power.csv")).unwrap();
    // the contact filter applied is stated first
    assert_eq!(
        sound,
        format!(
            "# contact filter: {}\n{}",
            serde_json::to_string(&lib.summary().contact_filter().unwrap()).unwrap(),
            wheelrail::csv::sound_power_to_csv(lib.sound().unwrap())
        )
    );
    assert!(!out_dir.join("time_history.csv").exists());
    let advice: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("advice.json")).unwrap())
            .unwrap();
    assert_eq!(
        advice["r_rms_m"].as_f64().unwrap(),
        lib.advice().unwrap().r_rms_m()
    );
    assert!(out_dir.join("fit_report.json").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        summary["lwa_db"].as_f64().unwrap(),
        lib.summary().lwa_db().unwrap()
    );
    assert_eq!(
        summary["sound_energy_a_db"].as_f64().unwrap(),
        lib.summary().sound_energy_a_db().unwrap()
    );
    assert_eq!(
        summary["record_s"].as_f64().unwrap(),
        lib.summary().record_s()
    );
    assert_eq!(
        summary["diagnostics"].as_array().unwrap().len(),
        lib.diagnostics().len()
    );

    std::fs::remove_file(dir.join("rail.csv")).unwrap();
    let out = bin()
        .args(["run"])
        .arg(&file)
        .arg("--out")
        .arg(&out_dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("excitation.roughness_csv.path") && stderr.contains("rail.csv"),
        "{stderr}"
    );
}

/// `wheelrail roughness --speed-kmh` reports the r.m.s. the library computes.
#[test]
fn roughness_rms_at_a_speed() {
    let dir = scratch("cli_rms");
    let dx = 2.5e-4;
    let r = RoughnessSpectrum::iso3095_limit()
        .synthesize_profile(dx, 1 << 15, 9)
        .unwrap();
    let mut csv = String::from("distance_m,displacement_m\n");
    for (i, b) in r.samples().iter().enumerate() {
        csv.push_str(&format!("{:e},{b:e}\n", i as f64 * dx));
    }
    let record = dir.join("record.csv");
    std::fs::write(&record, &csv).unwrap();
    let out = bin()
        .args(["roughness"])
        .arg(&record)
        .args(["--speed-kmh", "80", "--segment-m", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let (x, y) = wheelrail::csv::profile_from_csv(&csv).unwrap();
    let m = ProfileAnalysis::default().analyse_record(&x, &y).unwrap();
    let rms = m.spectrum().rms_m(80.0 / 3.6, 250.0, 5000.0).unwrap();
    assert!(
        stderr.contains(&format!("at 80 km/h: {:.3} µm", 1e6 * rms)),
        "{stderr}"
    );
}

/// Hostile files and closed pipes: a device or a pipe is not read (exit 2), a shard claiming
/// absurd point counts or from another sweep is refused (exit 2), and a closed standard output
/// ends the program quietly instead of a panic.
#[test]
fn hostile_files_and_closed_pipes() {
    let dir = scratch("cli_hostile");
    for args in [
        vec!["run", "/dev/zero", "--out"],
        vec!["sweep", "/dev/zero", "--out"],
    ] {
        let out = bin().args(&args).arg(&dir).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("not a regular file"), "{stderr}");
    }
    let out = bin().args(["roughness", "/dev/zero"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));

    // merge: an absurd count, and shards of two different sweeps
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(
        bad.join("sweep-0-of-1.csv"),
        format!(
            "# points 18446744073709551615 sweep 0123456789abcdef\n{}\n",
            wheelrail::scenario::SweepRow::CSV_HEADER
        ),
    )
    .unwrap();
    let out = bin()
        .arg("merge")
        .arg(&bad)
        .arg("--out")
        .arg(dir.join("m.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("more than a sweep can have"), "{stderr}");

    let sweep = |speeds: &str| {
        format!(
            r#"{{"scenario": {}, "speeds_m_per_s": {speeds}}}"#,
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.json"))
                .unwrap()
                .replace("\"duration_s\": 0.5", "\"duration_s\": 0.1")
        )
    };
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    std::fs::write(&a, sweep("[10, 20]")).unwrap();
    std::fs::write(&b, sweep("[11, 21]")).unwrap();
    let mixed = dir.join("mixed");
    for (file, k) in [(&a, 0), (&b, 1)] {
        let out = bin()
            .arg("sweep")
            .arg(file)
            .arg("--out")
            .arg(&mixed)
            .args(["--shard", &format!("{k}/2")])
            .output()
            .unwrap();
        succeeded(&out);
    }
    let out = bin()
        .arg("merge")
        .arg(&mixed)
        .arg("--out")
        .arg(dir.join("m.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("another sweep"), "{stderr}");

    // a closed standard output: the spectrum is written to a pipe nobody reads
    let dx = 2.5e-4;
    let r = wheelrail::roughness::RoughnessSpectrum::iso3095_limit()
        .synthesize_profile(dx, 1 << 14, 2)
        .unwrap();
    let mut csv = String::from("distance_m,displacement_m\n");
    for (i, v) in r.samples().iter().enumerate() {
        csv.push_str(&format!("{:e},{v:e}\n", i as f64 * dx));
    }
    let record = dir.join("record.csv");
    std::fs::write(&record, csv).unwrap();
    let mut child = bin()
        .arg("roughness")
        .arg(&record)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before the program writes
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}

/// `--time-limit-s` stops a run whose work is far beyond its simulated time (a wheel spring of
/// 9e15 N/m puts a mode at 8.7 MHz: RK4 takes thousands of substeps per sample, hours for 60
/// seconds of record) with exit 1 and nothing written; a limit that is not a positive number of
/// seconds is a bad argument (exit 2); a limit the run stays within changes nothing.
#[test]
fn time_limit_stops_a_run() {
    let mut doc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.json"))
            .unwrap(),
    )
    .unwrap();
    let plain = scratch("cli_time_limit_plain");
    std::fs::write(plain.join("scenario.json"), doc.to_string()).unwrap();
    doc["wheel"]["mass_spring"]["stiffness_n_per_m"] = serde_json::json!(9e15);
    doc["settings"]["duration_s"] = serde_json::json!(60.0);
    let dir = scratch("cli_time_limit");
    std::fs::write(dir.join("scenario.json"), doc.to_string()).unwrap();
    let run = |dir: &PathBuf, limit: &str| {
        bin()
            .current_dir(dir)
            .args(["run", "scenario.json", "--out", "out"])
            .arg(format!("--time-limit-s={limit}"))
            .output()
            .unwrap()
    };
    let out = run(&dir, "0.2");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("stopped at the time limit of 0.2 s (--time-limit-s), the run at"),
        "{err}"
    );
    assert!(!dir.join("out/summary.json").exists());
    // an extreme limit is quoted in exponent form, not with its 300 digits
    let out = run(&dir, "1e-300");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("time limit of 1e-300 s"), "{err}");
    for bad in ["0", "-1", "nan", "inf", "abc"] {
        let out = run(&dir, bad);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("time-limit-s"), "{bad}: {err}");
    }
    let out = run(&plain, "1e6");
    assert!(out.status.success());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(plain.join("out/summary.json")).unwrap())
            .unwrap();
    let lib = Scenario::from_json(&std::fs::read_to_string(plain.join("scenario.json")).unwrap())
        .unwrap()
        .run()
        .unwrap();
    assert_eq!(
        summary["peak_force_n"].as_f64().unwrap(),
        lib.summary().peak_force_n()
    );
}

/// A command that fails writes nothing, and finds an output it cannot write before computing:
/// `roughness` with a bad `--speed-kmh` leaves no spectrum file; `sweep` and `run` into a folder
/// that cannot be made (a path under a file) stop with exit 2 naming the folder, the computation
/// not begun (nothing is written, no progress drawn).
#[test]
fn failing_commands_write_nothing_and_check_their_output_first() {
    let dir = scratch("cli_write_nothing");
    let dx = 2.5e-4;
    let r = RoughnessSpectrum::iso3095_limit()
        .synthesize_profile(dx, 1 << 14, 3)
        .unwrap();
    let mut csv = String::from("distance_m,displacement_m\n");
    for (i, v) in r.samples().iter().enumerate() {
        csv.push_str(&format!("{:e},{v:e}\n", i as f64 * dx));
    }
    let record = dir.join("record.csv");
    std::fs::write(&record, csv).unwrap();
    let spectrum = dir.join("spectrum.csv");
    let out = bin()
        .arg("roughness")
        .arg(&record)
        .args(["--speed-kmh", "-5", "--out"])
        .arg(&spectrum)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // a negative number is a value, refused by its range, not an unknown argument
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(
        said.contains("--speed-kmh -5: must lie in (0, 3600] km/h"),
        "{said}"
    );
    assert!(!spectrum.exists(), "a failed command wrote its spectrum");

    let under_a_file = record.join("out");
    let docs = concat!(env!("CARGO_MANIFEST_DIR"), "/docs");
    for args in [
        vec!["sweep".to_string(), format!("{docs}/sweep.json")],
        vec!["run".to_string(), format!("{docs}/scenario.json")],
    ] {
        let out = bin()
            .args(&args)
            .arg("--out")
            .arg(&under_a_file)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("cannot create") && stderr.contains("record.csv/out"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn run_with_seeds_writes_the_ensemble_the_library_computes() {
    let dir = scratch("cli_seeds");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.json");
    let out = bin()
        .args(["run", scenario, "--seeds", "3", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    succeeded(&out);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with("3 seeds: peak force"), "{stdout}");
    let lib = Scenario::from_json(&std::fs::read_to_string(scenario).unwrap())
        .unwrap()
        .with_ensemble(3)
        .unwrap()
        .run_ensemble()
        .unwrap();
    let runs = std::fs::read_to_string(dir.join("ensemble_runs.csv")).unwrap();
    let peaks: Vec<f64> = runs
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let expected: Vec<f64> = lib.summaries().iter().map(|s| s.peak_force_n()).collect();
    assert_eq!(peaks, expected);
    let bands = std::fs::read_to_string(dir.join("ensemble_force_bands.csv")).unwrap();
    assert!(bands.starts_with(
        "centre_hz,nominal_hz,mean_level_db_re_1n,level_std_db,low_db_re_1n,high_db_re_1n\n"
    ));
    // one seed has no spread: a bad argument, exit 2, nothing written
    let bad = scratch("cli_seeds_bad");
    let out = bin()
        .args(["run", scenario, "--seeds", "1", "--out"])
        .arg(bad.join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ensemble.seeds"));
    assert!(!bad.join("o").exists());
    // a time limit stops an ensemble and says how far it got
    let out = bin()
        .args([
            "run",
            scenario,
            "--seeds",
            "100000",
            "--time-limit-s",
            "0.5",
            "--out",
        ])
        .arg(bad.join("o"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("of 100000 realisations finished"),
        "{stderr}"
    );
    assert!(!bad.join("o").join("summary.json").exists());
}

#[test]
fn run_plot_writes_the_library_figures() {
    let dir = scratch("cli_run_plot");
    let scenario = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario_bogie.json");
    let out = bin()
        .args(["run", scenario, "--plot", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    succeeded(&out);
    let run = Scenario::from_file(scenario).unwrap().run_any().unwrap();
    let figures = wheelrail::plot::figures(&run).unwrap();
    assert!(figures.len() >= 4);
    for (name, svg) in figures {
        assert_eq!(
            std::fs::read_to_string(dir.join(&name)).unwrap(),
            svg,
            "{name}"
        );
    }
}
