//! Recipes: the common tasks of a railway-noise engineer, each a complete program (every one is a
//! doctest, so each runs as written). The reference for every type is its own page; the
//! conventions (units, signs, `e^{iωt}`) are on the [crate page](crate).
//!
//! 1. [My roughness → force spectra and equivalent roughness](#1-my-roughness--force-spectra-non-linear-and-eq-3-and-the-equivalent-roughness)
//! 2. [My track → a fit I can trust](#2-my-track--a-rational-fit-i-can-trust)
//! 3. [A flat or a joint → peak force and loss of contact](#3-a-flat-or-a-joint--peak-force-and-loss-of-contact)
//! 4. [A measured record → roughness levels and the ISO 3095 check](#4-a-measured-record--one-third-octave-roughness-levels-and-the-iso-3095-check)
//! 5. [A sweep in parallel, with progress](#5-a-sweep-in-parallel-with-progress)
//! 6. [A scenario from the command line](#6-a-scenario-from-the-command-line-or-from-rust)
//! 7. [Is this difference real?](#7-is-this-difference-real)
//! 8. [Look at it: SVG figures of a run](#8-look-at-it-svg-figures-of-a-run)
//!
//! # 1. My roughness → force spectra (non-linear and eq. 3) and the equivalent roughness
//!
//! A roughness table in wavelength bands (here from CSV text; a file works the same way) is a
//! property of the surface: the speed only maps each wavelength to a frequency `f = V/λ`. Check
//! which bands the table reaches at the speed, synthesise one period of the roughness, run the
//! non-linear model over exactly that period after settling, and compare with the linear
//! prediction of paper eq. 3. The equivalent roughness is the roughness that, through the linear
//! model, gives the non-linear force.
//!
//! ```
//! use wheelrail::diagnostics::band_coverage;
//! use wheelrail::integrate::Rk4;
//! use wheelrail::linear::LinearCoupling;
//! use wheelrail::roughness::Synthesis;
//! use wheelrail::solver::{InteractionSolver, RunSettings};
//! use wheelrail::spectrum::{BandSet, EmptyBands};
//! use wheelrail::units::km_per_h;
//! use wheelrail::{csv, hybrid, presets};
//!
//! let table = csv::roughness_spectrum_from_csv(
//!     "wavelength_mm,level_db\n100,6\n50,4\n25,1\n12.5,-3\n6.3,-7\n",
//! )?;
//! let v = km_per_h(100.0);
//! let bands = BandSet::new(315.0, 4000.0)?;
//! assert!(band_coverage(&table, v, bands)?.is_empty()); // the table reaches every band
//!
//! let (fs, w) = (32_768.0, 100e3);
//! let (wheel, track, hertz) = (
//!     presets::mass_spring_wheel(),
//!     presets::standard_track_fit(),
//!     presets::hertz(),
//! );
//! // one period of 0.5 s, recorded after 0.25 s of settling (the history repeats)
//! let synthesis = Synthesis::builder()
//!     .speed_m_per_s(v)
//!     .sample_rate_hz(fs)
//!     .samples(16_384)
//!     .seed(1)
//!     .build()?;
//! let roughness = table.synthesize(&synthesis)?;
//! let settings = RunSettings::builder()
//!     .preload_n(w)
//!     .sample_rate_hz(fs)
//!     .duration_s(0.5)
//!     .settle_s(0.25)
//!     .build()?;
//! let solver = InteractionSolver::new(wheel, track.clone(), hertz, Rk4::default());
//! let run = solver.run(&roughness, &settings)?;
//! let nonlinear = run.force_band_spectrum(bands)?;
//!
//! // paper eq. 3 with the Hertz law linearised at the load
//! let coupling = LinearCoupling::from_contact(&wheel, &track, &hertz, w)?;
//! let linear = coupling.force_spectrum(&table.to_frequency_bands(v, bands)?)?;
//! let equivalent = hybrid::equivalent_roughness(&nonlinear, &coupling)?;
//!
//! // a few µm against a static compression of about 50 µm: linear is nearly right
//! for d in nonlinear.difference_db_with(&linear, EmptyBands::Skip)?.into_iter().flatten() {
//!     assert!(d.abs() < 0.2, "{d} dB");
//! }
//! // and the equivalent roughness gives back the table
//! let back = equivalent.difference_db(&table.to_frequency_bands(v, bands)?)?;
//! assert!(back.iter().all(|d| d.abs() < 0.2));
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! [`linear::Advisor`](crate::linear::Advisor) says beforehand whether the linear model will do;
//! [`study::RoughnessStudy`](crate::study::RoughnessStudy) runs the comparison over many
//! cases and seeds (paper Figs 4–5).
//!
//! # 2. My track → a rational fit I can trust
//!
//! The time-domain solver needs the track as a rational (state-space) receptance. Fit it to the
//! continuous model, then read the report before using it: the fit is refused unless it is
//! stable, passive at every frequency and close to the static receptance, and the report says
//! how close it is in the band.
//!
//! ```
//! use wheelrail::fit::FitOptions;
//! use wheelrail::track::{Foundation, FoundationSpec, Rail, RationalTrack, SupportLayer, TimoshenkoTrack};
//!
//! // a stiff-pad track: 1.2e9 N/m pads, 162 kg half-sleepers, 0.6 m spacing
//! let foundation = Foundation::new(FoundationSpec::TwoLayer {
//!     pad: SupportLayer::hysteretic(1.2e9, 0.2)?,
//!     sleeper_mass_kg: 162.0,
//!     ballast: SupportLayer::hysteretic(5e7, 1.0)?,
//!     spacing_m: 0.6,
//! })?;
//! let track = TimoshenkoTrack::new(Rail::uic60(), foundation)?;
//! let options = FitOptions::builder().order(4).low_hz(50.0).high_hz(5000.0).build()?;
//! let (fitted, report) = RationalTrack::fit(&track, &options)?;
//! assert!(report.is_passive());
//! assert!(report.rms_error_db() < 1.5, "{} dB", report.rms_error_db());
//! assert!(report.static_error().abs() < 0.05);
//! // `fitted` is a TrackModel: give it to an InteractionSolver
//! # let _ = fitted;
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! Raise the order for a closer fit (the report of order 8 on the standard track is in
//! `docs/validation.md`); the command line does the same: `wheelrail fit track.json --order 8`.
//!
//! # 3. A flat or a joint → peak force and loss of contact
//!
//! A defect is a profile seen through the wheel's geometric filter, traversed as a
//! [`Passage`](crate::defect::Passage) says. Sample fast enough for the impact:
//! [`diagnostics::sampled_peak`](crate::diagnostics::sampled_peak) tells from the record whether
//! the peak may fall between samples.
//!
//! ```
//! use wheelrail::defect::{Passage, RailJoint, WheelFlat};
//! use wheelrail::diagnostics::sampled_peak;
//! use wheelrail::integrate::Rk4;
//! use wheelrail::solver::{InteractionSolver, RunSettings};
//! use wheelrail::units::km_per_h;
//! use wheelrail::presets;
//!
//! let (v, w, fs) = (km_per_h(50.0), 100e3, 102_400.0);
//! let solver = InteractionSolver::new(
//!     presets::mass_spring_wheel(),
//!     presets::standard_track_fit(),
//!     presets::hertz(),
//!     Rk4::default(),
//! );
//! let settings = RunSettings::builder().preload_n(w).sample_rate_hz(fs).duration_s(0.1).settle_s(0.02).build()?;
//!
//! // a new 1 mm flat, its centre reaching the contact at 40 ms
//! let flat = WheelFlat::builder().depth_m(1e-3).wheel_radius_m(0.46).build()?;
//! let pass = Passage::builder().speed_m_per_s(v).arrival_s(0.04).duration_s(0.13).spacing_m(2e-5).build()?;
//! let run = solver.run(&flat.excitation(&pass)?, &settings)?;
//! println!(
//!     "flat: peak {:.2} W, contact lost {} times ({:.1} % of the record)",
//!     run.peak_force_n() / w,
//!     run.summary().loss_episodes(),
//!     100.0 * run.contact_loss_fraction()
//! );
//! assert!(run.peak_force_n() > 2.0 * w);
//! assert!(run.summary().loss_episodes() >= 1); // at 50 km/h the wheel leaves the rail
//! assert!(sampled_peak(run.force_n(), fs, w).is_none()); // 102.4 kHz resolves the impact
//!
//! // a dipped joint: 7 mm gap, 5 mm dip over 0.5 m each side
//! let joint = RailJoint::builder().gap_m(7e-3).dip_depth_m(5e-3).build()?;
//! let run = solver.run(&joint.excitation(&pass, 0.46)?, &settings)?;
//! assert!(run.peak_force_n() > 1.5 * w);
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! The sound of an impact: [`hybrid::impact_noise`](crate::hybrid::impact_noise), or a scenario
//! with `"outputs": {"sound": {}}` (recipe 6).
//!
//! # 4. A measured record → one-third-octave roughness levels and the ISO 3095 check
//!
//! A trolley record (distance, displacement) becomes wavelength-band levels the way EN 15610
//! does it: spikes removed, Hann-windowed segments with overlap, band energies, only the
//! wavelengths the segments resolve.
//!
//! ```
//! use wheelrail::roughness::{ProfileAnalysis, RoughnessSpectrum, Verdict};
//! use wheelrail::units::km_per_h;
//!
//! // a synthetic 16 m record at the ISO 3095 limit, sampled every 0.25 mm
//! let dx = 2.5e-4;
//! let iso = RoughnessSpectrum::iso3095_limit();
//! let record = iso.synthesize_profile(dx, 1 << 16, 3)?;
//! let x: Vec<f64> = (0..record.samples().len()).map(|i| i as f64 * dx).collect();
//!
//! let measured = ProfileAnalysis::default().analyse_record(&x, record.samples())?;
//! let check = measured.compare_iso3095()?;
//! // 2 m segments (the default) assess the bands up to 25 mm; the limit's longer bands need
//! // longer segments (`ProfileAnalysisSpec::segment_length_resolving_m`) and a longer record
//! assert!(check.not_assessed_m().iter().any(|w| (w / 0.1 - 1.0).abs() < 0.02)); // 100 mm
//! assert_ne!(check.verdict(), Verdict::Met); // never met with bands not assessed
//! let worst = check.worst().expect("the bands up to 25 mm are assessed");
//! assert!(worst.excess_db().abs() < 1.0); // at the limit, within the estimate's spread
//! let r_rms = measured.spectrum().rms_m(km_per_h(80.0), 250.0, 5000.0)?;
//! assert!(r_rms > 1e-6 && r_rms < 10e-6);
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! The wheel's roughness adds incoherently:
//! [`RoughnessSpectrum::combine_incoherent`](crate::roughness::RoughnessSpectrum::combine_incoherent).
//! From the command line: `wheelrail roughness record.csv --speed-kmh 80 --out spectrum.csv`.
//!
//! # 5. A sweep in parallel, with progress
//!
//! A [`Sweep`](crate::scenario::Sweep) runs one scenario over speeds × loads × seeds (feature
//! `serde`); with the `parallel` feature the points run on a rayon pool, and the rows equal a
//! serial run's bit for bit. The observer sees every finished point (from any thread) and can
//! stop the sweep.
//!
//! ```
//! # #[cfg(feature = "serde")] {
//! use std::ops::ControlFlow;
//! use std::sync::atomic::{AtomicUsize, Ordering};
//! use wheelrail::scenario::Sweep;
//!
//! let sweep = Sweep::from_file(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/sweep.json"))?;
//! let done = AtomicUsize::new(0);
//! let progress = |_index: usize, finished: usize, total: usize| {
//!     done.store(finished, Ordering::Relaxed); // e.g. move a progress bar
//!     assert!(finished <= total);
//!     ControlFlow::Continue(())
//! };
//! let all: Vec<usize> = (0..sweep.len()).collect();
//! let rows = sweep.run_observed(&all, &progress)?;
//! assert_eq!(done.load(Ordering::Relaxed), 18);
//! // the slowest point has the lowest peak: the same surface excites less at low speed
//! let slow = rows.iter().filter(|r| r.speed_m_per_s < 12.0).map(|r| r.peak_force_n / r.load_n);
//! let fast = rows.iter().filter(|r| r.speed_m_per_s > 30.0).map(|r| r.peak_force_n / r.load_n);
//! assert!(slow.fold(0.0, f64::max) < fast.fold(0.0, f64::max));
//! // one shard of three, as one task of an array job runs it
//! let shard = sweep.shard(1, 3)?;
//! assert_eq!(sweep.run_observed(&shard, &wheelrail::observe::Quiet)?[0], rows[1]);
//! # }
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! # 6. A scenario from the command line, or from Rust
//!
//! A scenario file (format: `docs/scenario.md`) describes a run and the outputs wanted:
//!
//! ```sh
//! cargo install wheelrail --features cli
//! wheelrail run docs/scenario.json --out results/      # time history, summary, band spectra
//! wheelrail sweep docs/sweep.json --out shards/ --shard 0/4
//! wheelrail merge shards/ --out sweep.csv
//! ```
//!
//! The same from Rust, here with a flat and the sound power of the paper's hybrid chain:
//!
//! ```
//! # #[cfg(feature = "serde")] {
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "mass_spring": { "mass_kg": 600, "stiffness_n_per_m": 1e10, "contact_mass_kg": 3 } },
//!   "track": "standard_fit",
//!   "contact": { "hertz": { "geometry": { "wheel_rolling_radius_m": 0.46, "rail_transverse_radius_m": 0.3 } } },
//!   "excitation": { "flat": { "flat": { "depth_m": 1e-3, "wheel_radius_m": 0.46 } } },
//!   "settings": { "preload_n": 1e5, "sample_rate_hz": 40960, "duration_s": 0.2, "settle_s": 0.02 },
//!   "speed_m_per_s": 13.9,
//!   "outputs": { "equivalent_roughness": true, "sound": { "filter": { "cnossos": { "wheel_diameter_m": 0.92 } } } }
//! }"#;
//! let out = Scenario::from_json(json)?.run()?;
//! let lwa = out.summary().lwa_db().expect("sound was asked for");
//! assert!(lwa > 90.0 && lwa < 140.0);
//! for warning in out.diagnostics() {
//!     eprintln!("warning: {warning}"); // the library returns them; the caller decides
//! }
//! # }
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! # 7. Is this difference real?
//!
//! A non-linear force spectrum from one synthesised roughness differs from eq. 3 by two things:
//! the non-linearity, and the scatter of one finite random record about its expectation. The
//! linearised run on the same r(t) isolates the first exactly; the record's interval bounds the
//! second; an ensemble of seeds pins the expectation down.
//!
//! ```
//! # #[cfg(feature = "serde")] {
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "rigid": { "mass_kg": 600.0 } },
//!   "track": "standard_fit",
//!   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
//!   "excitation": { "paper_roughness": { "case": "moderate", "seed": 1, "amplitudes": "gaussian" } },
//!   "settings": { "preload_n": 100000.0, "sample_rate_hz": 16384.0, "duration_s": 0.25, "settle_s": 0.1 },
//!   "speed_m_per_s": 27.8,
//!   "bands": { "low_hz": 63.0, "high_hz": 2000.0 },
//!   "outputs": { "linear": true }
//! }"#;
//! let out = Scenario::from_json(json)?.run()?;
//! for b in out.comparison().expect("outputs.linear").bands() {
//!     let d = b.versus_eq3.expect("a random record has an interval");
//!     // the non-linearity's own effect is exact; a difference to eq. 3 inside the record's
//!     // interval is scatter, not physics
//!     println!(
//!         "{:>5} Hz: non-linearity {:+.2} dB, versus eq. 3 {:+.2} dB in [{:+.2}, {:+.2}]{}",
//!         b.nominal_hz,
//!         b.nonlinearity_db.unwrap(),
//!         d.difference_db,
//!         d.low_db,
//!         d.high_db,
//!         if d.significant { " (significant)" } else { "" }
//!     );
//! }
//! // sixteen seeds: the expected level within a fraction of one record's scatter
//! let ensemble = Scenario::from_json(json)?.with_ensemble(16)?.run_ensemble()?;
//! let iv = ensemble.force().intervals();
//! assert!(iv.high_db()[0] - iv.low_db()[0] < ensemble.force().level_std_db()[0].unwrap() * 2.0);
//! # }
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! # 8. Look at it: SVG figures of a run
//!
//! `wheelrail run scenario.json --out results/ --plot` writes the figures beside the CSV files;
//! from Rust, [`plot::figures`](crate::plot::figures) gives the same documents (feature `plot`),
//! and the charts behind them take series of your own.
//!
//! ```
//! # #[cfg(all(feature = "serde", feature = "plot"))] {
//! use wheelrail::plot::{self, Series};
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "rigid": { "mass_kg": 600.0 } },
//!   "track": "standard_fit",
//!   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
//!   "excitation": { "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } },
//!   "settings": { "preload_n": 50000.0, "sample_rate_hz": 16384.0, "duration_s": 0.25, "settle_s": 0.05 },
//!   "speed_m_per_s": 27.8,
//!   "bands": { "low_hz": 63.0, "high_hz": 2000.0 }
//! }"#;
//! let run = Scenario::from_json(json)?.run_any()?;
//! let dir = std::env::temp_dir().join("wheelrail-guide-figures");
//! std::fs::create_dir_all(&dir).unwrap();
//! for (name, svg) in plot::figures(&run)? {
//!     std::fs::write(dir.join(name), svg).unwrap(); // force_history.svg, force_bands.svg
//! }
//! // a chart of one's own: the force history with the static load doubled marked
//! let wheelrail::scenario::AnyOutput::Single(o) = run.output() else { unreachable!() };
//! let mut chart = plot::force_history(o.simulation());
//! chart.push(Series::line("2 W", [(0.0, 1e5), (0.25, 1e5)]));
//! assert!(chart.to_svg()?.contains("Contact force, N"));
//! # }
//! # Ok::<(), wheelrail::Error>(())
//! ```
