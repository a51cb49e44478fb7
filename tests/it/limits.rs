//! Requests too large to attempt are refused with a typed error before anything is allocated (an
//! attempted allocation of the sizes below would abort the test process), and parameters outside
//! the physical ranges are refused by name. The fuzz harness (`fuzz/`) covers hostile
//! input at large and times the worst admitted cases.

use crate::common::{settings, synthesis};
use wheelrail::defect::{Passage, Profile, WheelFlat};
use wheelrail::excitation::Sinusoid;
use wheelrail::fit::FitOptions;
use wheelrail::integrate::Rk4;
use wheelrail::roughness::{RoughnessSpectrum, Synthesis};
use wheelrail::solver::{BandRecorder, FullRecorder, InteractionSolver, RunSettings};
use wheelrail::spectrum::{check_bands_resolved, BandSet};
use wheelrail::wheel::{ModalWheel, RigidWheel, WheelMode};
use wheelrail::{presets, Error};

fn too_large<T: std::fmt::Debug>(r: wheelrail::Result<T>) {
    match r {
        Err(Error::TooLarge { .. })
        | Err(Error::InvalidParameter { .. })
        | Err(Error::InvalidInput { .. }) => {}
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn huge_requests_are_refused_not_attempted() {
    too_large(
        Synthesis::builder()
            .speed_m_per_s(30.0)
            .sample_rate_hz(1e4)
            .samples(usize::MAX)
            .build(),
    );
    too_large(
        RunSettings::builder()
            .preload_n(1e5)
            .sample_rate_hz(1e9)
            .duration_s(1e6)
            .build(),
    );
    too_large(
        RunSettings::builder()
            .preload_n(1e5)
            .sample_rate_hz(1e4)
            .duration_s(0.01)
            .settle_s(1e300)
            .build(),
    );
    too_large(Rk4::with_substeps(1 << 40));
    too_large(BandSet::new(5e-324, 50.0));
    too_large(Profile::sample(0.0, 1e6, 1e-6, |_| 0.0));
    too_large(
        Passage::builder()
            .speed_m_per_s(100.0)
            .duration_s(1e4)
            .build(),
    );
    too_large(FitOptions::builder().order(1000).build());
    too_large(FitOptions::builder().band_points(1 << 30).build());
    let mode = WheelMode::builder()
        .frequency_hz(1e3)
        .damping_ratio(1e-3)
        .modal_mass_kg(100.0)
        .build()
        .unwrap();
    too_large(ModalWheel::new(600.0, vec![mode; 10_000]));
    // closed forms: a record of usize::MAX samples is answered at once
    check_bands_resolved(usize::MAX, 2e4, BandSet::rolling_noise()).unwrap();
}

/// A full recording refuses a run beyond its memory limit; a streaming recorder takes it (and is
/// cancellable like any run).
#[test]
fn long_runs_need_a_streaming_recorder() {
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let exc = Sinusoid::new(1e-6, 100.0).unwrap();
    let long = settings(1e5, 1e5, 400.0); // 4e7 samples
    too_large(solver.run_with(
        &exc,
        &long,
        FullRecorder::default(),
        &mut wheelrail::observe::Quiet,
    ));
    let mut stop = wheelrail::observe::Deadline::after(std::time::Duration::from_millis(200));
    let rec = BandRecorder::new(BandSet::rolling_noise(), 1 << 16).unwrap();
    let e = solver.run_with(&exc, &long, rec, &mut stop).unwrap_err();
    assert!(matches!(e, Error::Cancelled { .. }), "{e:?}");
}

#[test]
fn roughness_levels_that_overflow_are_refused() {
    assert!(RoughnessSpectrum::new(vec![0.1], vec![1e300]).is_err());
    let s = RoughnessSpectrum::iso3095_limit();
    assert!(s.shifted_db(200.0).is_err());
    let synth = synthesis(30.0, 20_000.0, 20_000, 1);
    // a 3 m roughness is not a roughness: refused rather than run
    let big = s.shifted_db(110.0).unwrap();
    assert!(big.synthesize(&synth).is_err());
    let _ = WheelFlat::builder().build().unwrap();
}

/// Parameters outside the documented physical ranges are refused by name, so that every
/// evaluation inside them stays finite.
#[test]
fn parameters_outside_the_physical_ranges_are_refused_by_name() {
    use wheelrail::contact::{Hertz, LinearContact};
    use wheelrail::system::Rational;
    let name = |r: Result<(), Error>| r.unwrap_err().parameter().map(str::to_owned);
    assert_eq!(
        name(RigidWheel::new(1e-300).map(|_| ())).as_deref(),
        Some("mass_kg")
    );
    assert_eq!(
        name(Hertz::new(1e300).map(|_| ())).as_deref(),
        Some("hertz_constant_n_per_m1_5")
    );
    assert_eq!(
        name(LinearContact::new(1e9, 2.0).map(|_| ())).as_deref(),
        Some("unloaded_compression_m")
    );
    // a time scale a_n^(1/n) of 1e-307 rad/s: evaluating it at any audible frequency overflows
    assert!(Rational::new(vec![1e-315], vec![1e-307]).is_err());
    // a receptance scale of 1e300 m/N
    assert!(Rational::new(vec![0.0, 1e277], vec![1.0, 1e-23]).is_err());
    // a free wheel at the bottom of the frequency range: finite
    let w = RigidWheel::new(1e-9).unwrap();
    use wheelrail::system::Receptance;
    assert!(w.receptance_hz(1e-3).norm().is_finite());
}

/// Plain evaluations stay finite over their documented domain, whatever the argument's size.
#[test]
fn periodic_and_weighting_evaluations_are_finite_for_huge_arguments() {
    use wheelrail::excitation::Excitation;
    use wheelrail::spectrum::a_weighting_db;
    let s = Sinusoid::new(1e-5, 500.0).unwrap();
    assert!(s.displacement_m(f64::MAX).is_finite());
    let h = wheelrail::roughness::RoughnessHistory::new(1000.0, vec![0.0, 1e-6, -1e-6]).unwrap();
    assert!(h.value_at(-f64::MAX).is_finite());
    for f in [5e-324, 1e-300, 1.0, 1e300, f64::MAX] {
        assert!(a_weighting_db(f).is_finite(), "A({f:e})");
    }
}

/// FFT lengths are limited by cost, since an FFT cannot be cancelled part-way: to 2²², and a
/// length with a prime factor above 7 (a prime length, or 13⁶ and 13⁵·5, whose radix-13 passes
/// are slow) more tightly, to 2¹⁹ (a prime near 2²¹ held an observed scenario run a second past
/// its deadline: fuzz seed 403, case 90083).
#[test]
fn slow_fft_lengths_are_refused() {
    for n in [
        1 << 23,
        4_194_301,
        2_097_143,
        13usize.pow(6),
        13usize.pow(5) * 5,
    ] {
        let s = Synthesis::builder()
            .speed_m_per_s(30.0)
            .sample_rate_hz(102_400.0)
            .samples(n);
        too_large(s.build());
        match wheelrail::spectrum::narrowband_mean_squares(&vec![0.0; n], 1000.0) {
            Err(Error::TooLarge { name, .. }) => assert_eq!(name, "signal"),
            other => panic!("{n} samples: {other:?}"),
        }
    }
    let s = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(102_400.0)
        .samples(7usize.pow(7) * 5);
    assert!(s.build().is_ok());
    let s = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(102_400.0)
        .samples(1 << 22);
    assert!(s.build().is_ok());
}

/// The replayed fuzz case: the guide's scenario recording 51.3 s at 32 768 Hz synthesised 1 684 275
/// samples over settling and recording (3 × 5² × 17 × 1 321: Bluestein's algorithm, a second that
/// cannot be cancelled). Its record of 1 680 998 samples (2 × 11 × 109 × 701) is now refused when read,
/// naming the duration and one that is admitted. A record without a prime factor above 7 (60 s,
/// 1 966 080 samples) whose settling makes the synthesis's length one with such a factor
/// (1 969 357 = 13² × 43 × 271) has its synthesis lengthened to the next length without one.
#[test]
fn a_scenario_whose_fft_lengths_are_slow_is_lengthened_or_refused() {
    use wheelrail::config::AnyExcitation;
    use wheelrail::limits::fft_friendly_len;
    use wheelrail::scenario::Scenario;
    let sample = include_str!("../../docs/scenario.json");
    let with = |d: f64| sample.replace("\"duration_s\": 0.5", &format!("\"duration_s\": {d}"));
    let text = Scenario::from_json(&with(51.3)).unwrap_err().to_string();
    assert!(text.contains("`settings.duration_s` = 5.13e1"), "{text}");
    let duration: f64 = text
        .split("a duration of ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("no admitted duration in: {text}"));
    let samples = (duration * 32768.0).round() as usize;
    assert!(samples > 1_680_998, "{text}");
    assert_eq!(fft_friendly_len(samples), Some(samples), "{text}");
    assert!(Scenario::from_json(&with(duration)).is_ok(), "{text}");
    match Scenario::from_json(&with(60.0))
        .unwrap()
        .excitation()
        .unwrap()
    {
        AnyExcitation::History(h) => {
            let n = h.samples().len();
            assert_eq!(Some(n), fft_friendly_len(1_969_357));
            assert!(n > 1_969_357);
        }
        other => panic!("not a synthesised history: {other:?}"),
    }
    // shorter syntheses keep their exact length, and their histories
    match Scenario::from_json(sample).unwrap().excitation().unwrap() {
        AnyExcitation::History(h) => assert_eq!(h.samples().len(), 16384 + 3277),
        other => panic!("not a synthesised history: {other:?}"),
    }
}

/// A recorder driven by hand refuses what a run would never give it.
#[test]
fn hand_driven_recorders_refuse_empty_and_non_finite_records() {
    use wheelrail::integrate::StepStats;
    use wheelrail::solver::{PeakRecorder, Recorder, RunInfo, Sample};
    let info = RunInfo::new(1000.0, 5e4, 2, 0.0);
    let r = PeakRecorder::default();
    assert!(r.finish(&info, StepStats::default()).is_err(), "no samples");
    let mut r = PeakRecorder::default();
    r.begin(&info).unwrap();
    r.record(&Sample::new(0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0));
    assert!(
        r.finish(&info, StepStats::default()).is_err(),
        "a NaN force"
    );
    let bad = RunInfo::new(f64::NAN, 5e4, 2, 0.0);
    assert!(PeakRecorder::default().begin(&bad).is_err());
}

/// An integrator stepped by hand checks the state against the system and the workspace.
#[test]
fn hand_driven_integrators_check_sizes_and_times() {
    use wheelrail::integrate::{Integrator, OdeSystem};
    struct Decay;
    impl OdeSystem for Decay {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
            dy[0] = -y[0];
            dy[1] = -y[1];
        }
        fn max_rate_rad_per_s(&self) -> f64 {
            1.0
        }
    }
    let i = Rk4::default();
    let plan = i.plan(&Decay, 0.01).unwrap();
    let mut ws = i.workspace(2);
    assert!(i
        .advance(&Decay, &plan, 0.0, 0.01, &mut [1.0; 3], &mut ws)
        .is_err());
    assert!(i
        .advance(&Decay, &plan, 0.0, f64::NAN, &mut [1.0; 2], &mut ws)
        .is_err());
    let mut small = i.workspace(1);
    assert!(i
        .advance(&Decay, &plan, 0.0, 0.01, &mut [1.0; 2], &mut small)
        .is_err());
    let mut y = [1.0; 2];
    i.advance(&Decay, &plan, 0.0, 0.01, &mut y, &mut ws)
        .unwrap();
    assert!((y[0] - (-0.01f64).exp()).abs() < 1e-12);
}

/// Spectra of records refuse a sample rate whose line spacing underflows, and a level out of
/// range is blamed on the signal.
#[test]
fn spectra_name_what_is_wrong_with_the_record() {
    use wheelrail::spectrum::{narrowband_mean_squares, BandSpectrum, Reference};
    let name = |e: Error| match e {
        Error::InvalidInput { name, .. } | Error::InvalidParameter { name, .. } => name,
        e => panic!("{e}"),
    };
    let x: Vec<f64> = (1..=8).map(f64::from).collect();
    // 5e-324 / 8 underflows to 0: every line would sit at 0 Hz
    assert_eq!(
        name(narrowband_mean_squares(&x, 5e-324).unwrap_err()),
        "sample_rate_hz"
    );
    assert!(narrowband_mean_squares(&x, 1e-300).is_ok());
    // a tone of 1e153 (about 3000 dB re 1 N) is the signal's fault, not an internal name's
    let fs = 8192.0;
    let tone: Vec<f64> = (0..8192)
        .map(|n| 1e153 * (2.0 * std::f64::consts::PI * 1000.0 * f64::from(n) / fs).cos())
        .collect();
    let e = BandSpectrum::from_signal(
        &tone,
        fs,
        BandSet::new(800.0, 1250.0).unwrap(),
        Reference::Force,
    )
    .unwrap_err();
    assert_eq!(name(e), "signal");
}

/// An excitation out of range at a sample the check before the run does not see is refused
/// when the sample is reached, naming the excitation (an outside check found +1e300 m and 2 m
/// there recorded silently).
#[test]
fn excitations_are_checked_at_every_sample() {
    use wheelrail::excitation::FnExcitation;
    let fs = 102_400.0;
    let st = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(fs)
        .duration_s(64.0 / fs)
        .build()
        .unwrap();
    let sine = Sinusoid::new(10e-6, 800.0).unwrap();
    for bad in [1e300, 2.0, -2.0, f64::INFINITY] {
        let e = FnExcitation(move |t: f64| {
            if (t * fs - 30.0).abs() < 1e-9 {
                bad
            } else {
                wheelrail::excitation::Excitation::displacement_m(&sine, t)
            }
        });
        for rk4 in [Rk4::one_step_per_sample(), Rk4::with_substeps(3).unwrap()] {
            let solver = InteractionSolver::new(
                RigidWheel::default(),
                presets::standard_track_fit(),
                presets::hertz(),
                rk4,
            );
            match solver.run(&e, &st) {
                Err(Error::InvalidInput { name, reason }) => {
                    assert_eq!(name, "excitation");
                    assert!(reason.contains("2.9296875e-4 s"), "{reason}");
                }
                other => panic!("{bad}: {:?}", other.map(|s| s.len())),
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Found by an independent harness written outside the crate (issue 23): each input replayed
// exactly, each must now give an `Ok` with finite values or an `Err` naming the right parameter,
// within the documented time.
// ---------------------------------------------------------------------------------------------

/// The parameter an error names (panics on an `Ok`).
fn named<T: std::fmt::Debug>(r: wheelrail::Result<T>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got Ok({v:?})"),
        Err(e) => e
            .parameter()
            .unwrap_or_else(|| panic!("{e} names no parameter"))
            .to_string(),
    }
}

/// A spacing of 1e-300 m made the mattress filter's margin count overflow (a panic with overflow
/// checks, a wrapped count without).
#[test]
fn a_mattress_filter_on_a_tiny_spacing_is_refused_naming_the_profile() {
    use wheelrail::contact::Mattress;
    use wheelrail::excitation::SampledProfile;
    use wheelrail::observe::Quiet;
    let m = Mattress::matched(&presets::hertz(), 1e5).unwrap();
    for spacing in [1e-300, 5e-324] {
        let p = SampledProfile::new(0.0, spacing, vec![1e-7; 853]).unwrap();
        let r = m.filter_from_profiles_observed(
            &[p],
            1e5,
            BandSet::from_indices(-3, 3).unwrap(),
            &mut Quiet,
        );
        assert!(named(r).starts_with("profile"), "spacing {spacing:e}");
    }
}

/// The linear wheel set on a discrete track refuses, before it starts, more work than about a
/// second (16 wheels took 182 s), and its observed form can be cancelled.
#[test]
fn wheel_set_spectra_on_a_discrete_track_are_bounded_or_cancellable() {
    use wheelrail::linear::WheelSet;
    use wheelrail::spectrum::{BandSpectrum, Reference};
    use wheelrail::track::{DiscreteTrack, TimoshenkoTrack};
    let wheel = RigidWheel::default();
    let discrete = DiscreteTrack::standard();
    let bands = BandSet::new(100.0, 5000.0).unwrap();
    let r = BandSpectrum::from_levels_db(bands, vec![0.0; bands.len()], Reference::Displacement)
        .unwrap();
    let positions: Vec<f64> = (0..16).map(|i| 2.5 * i as f64).collect();
    let set = WheelSet::new(&wheel, &discrete, 1.4e9, positions.clone()).unwrap();
    match set.force_spectra(&r, 30.0) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "positions_m"),
        other => panic!("{:?}", other.map(|s| s.len())),
    }
    let mut calls = 0;
    let mut stop = |_: &wheelrail::observe::Progress<'_>| {
        calls += 1;
        if calls > 3 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    };
    assert!(matches!(
        set.force_spectra_observed(&r, 30.0, &mut stop),
        Err(Error::Cancelled { .. })
    ));
    // a continuous track's 16 wheels stay within the limit, and the observed form gives the
    // same numbers
    let timoshenko = TimoshenkoTrack::standard();
    let set = WheelSet::new(&wheel, &timoshenko, 1.4e9, positions).unwrap();
    let a = set.force_spectra(&r, 30.0).unwrap();
    let b = set
        .force_spectra_observed(&r, 30.0, &mut wheelrail::observe::Quiet)
        .unwrap();
    assert_eq!(a, b);
    // over discrete supports a single frequency of 16 wheels took 7 s: refused without an
    // observer, cancellable within one transfer receptance with one
    let set = WheelSet::new(
        &wheel,
        &discrete,
        1.4e9,
        (0..16).map(|i| 2.5 * i as f64).collect(),
    )
    .unwrap();
    match set.forces(6000.0, &[1.0.into(); 16]) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "positions_m"),
        other => panic!("{:?}", other.map(|s| s.len())),
    }
    let few = WheelSet::new(&wheel, &discrete, 1.4e9, vec![0.0, 2.5, 5.0]).unwrap();
    assert_eq!(few.forces(6000.0, &[1.0.into(); 3]).unwrap().len(), 3);
}

/// The direct solution of a discrete track is one dense solve: its size is limited so that it
/// takes about a second (1000 supports each side took 7–8 s).
#[test]
fn the_direct_discrete_solution_is_limited() {
    use wheelrail::track::DiscreteTrack;
    let t = DiscreteTrack::standard();
    match t.transfer_receptance_direct(6000.0, 0.0, 0.3, 1000) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "supports_each_side"),
        other => panic!("{other:?}"),
    }
    // a response far from the load makes the system larger: named as the response
    match t.transfer_receptance_direct(6000.0, 0.0, 700.0, 16) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "response_m"),
        other => panic!("{other:?}"),
    }
    let a = t.transfer_receptance_direct(6000.0, 0.0, 0.3, 64).unwrap();
    assert!(a.re.is_finite() && a.im.is_finite());
}

/// The wheel-set run checks every wheel's excitation at every sample, as the single-wheel run
/// does (2 m between the grid points was accepted with a peak of 4.26e5 N), and takes an
/// observer that can cancel it.
#[test]
fn wheel_set_runs_check_excitations_at_every_sample_and_can_be_cancelled() {
    use wheelrail::excitation::{Excitation, FnExcitation, Smooth};
    use wheelrail::solver::WheelSetSolver;
    use wheelrail::track::MovingLoadRail;
    let rail = MovingLoadRail::builder()
        .max_frequency_hz(1500.0)
        .bays(40)
        .speed_m_per_s(20.0)
        .build()
        .unwrap();
    let set = WheelSetSolver::new(
        RigidWheel::default(),
        rail,
        presets::hertz(),
        Rk4::default(),
        vec![0.0, -2.5],
    )
    .unwrap();
    let st = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(19_000.0)
        .duration_s(0.03)
        .build()
        .unwrap();
    let bad = FnExcitation(|t: f64| {
        if t > 0.01 && (t * 1e6).fract() > 0.3 {
            2.0
        } else {
            0.0
        }
    });
    let e = set
        .run(&[&bad as &dyn Excitation, &Smooth], &st)
        .unwrap_err();
    assert_eq!(e.parameter(), Some("excitation"), "{e}");
    let mut stop = |_: &wheelrail::observe::Progress<'_>| std::ops::ControlFlow::Break(());
    assert!(matches!(
        set.run_observed(&[&Smooth as &dyn Excitation, &Smooth], &st, &mut stop),
        Err(Error::Cancelled { .. })
    ));
}

/// `contact_matrix` checks its frequency as `transfer` does (ω = 5e-324 gave −∞i inside `Ok`).
#[test]
fn the_lateral_contact_matrix_checks_its_frequency() {
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralTrack};
    let hertz = presets::hertz();
    let creep = KalkerCreep::new(&hertz, 100e3, 8.1e10).unwrap();
    let track = LateralTrack::standard();
    let wheel = CoupledWheel::rigid(600.0, 600.0).unwrap();
    let c = LateralCoupling::new(&wheel, &track, &hertz, &creep, 30.0).unwrap();
    for w in [5e-324, 0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(named(c.contact_matrix(w)), "omega_rad_per_s", "{w:e}");
        assert_eq!(named(c.transfer(w)), "omega_rad_per_s", "{w:e}");
    }
    let m = c
        .contact_matrix(2.0 * std::f64::consts::PI * 1000.0)
        .unwrap();
    assert!(m.iter().all(|v| v.re.is_finite() && v.im.is_finite()));
}

/// A creep law at the least normal preload: its ratio N / W overflowed into an infinite creep
/// coefficient; the coefficient is finite and scales as (N / W)^{2/3}.
#[test]
fn a_creep_law_at_a_tiny_preload_stays_finite() {
    use wheelrail::lateral::KalkerCreep;
    let h = presets::hertz();
    let c = KalkerCreep::new(&h, f64::MIN_POSITIVE, 8.1e10).unwrap();
    let d = c.damping_n_s_per_m(5e4, 30.0).unwrap();
    assert!(d.is_finite() && d > 0.0, "{d:e}");
    let f = c.creep_coefficient_n(5e4);
    assert!(f.is_finite() && f > 0.0, "{f:e}");
    // the law at a normal preload gives the same coefficient at the same force: f22 ∝ N^{2/3}
    let normal = KalkerCreep::new(&h, 1e5, 8.1e10).unwrap();
    let g = normal.creep_coefficient_n(5e4);
    assert!((f / g - 1.0).abs() < 1e-9, "{f:e} vs {g:e}");
    assert!(KalkerCreep::new(&h, 5e-324, 8.1e10).is_err());
}

/// A moving-load rail takes a speed of 0 or one in the crate's range (7.4e-309 m/s was accepted,
/// and the model was then valid for ever).
#[test]
fn a_moving_load_rail_refuses_a_subnormal_speed() {
    use wheelrail::track::MovingLoadRail;
    for v in [7.4e-309, 5e-324, 1e-7, -1.0, 1001.0, f64::NAN] {
        let r = MovingLoadRail::builder()
            .bays(8)
            .max_frequency_hz(500.0)
            .speed_m_per_s(v)
            .build();
        assert_eq!(named(r), "speed_m_per_s", "{v:e}");
    }
    let still = MovingLoadRail::builder()
        .bays(8)
        .max_frequency_hz(500.0)
        .build()
        .unwrap();
    assert_eq!(still.valid_until_s(), f64::INFINITY);
}

/// Static compressions take the preloads a run takes: 1.79e308 N gave 1.5e198 m.
#[test]
fn static_compressions_take_the_run_preloads() {
    use wheelrail::contact::{ContactLaw, LinearContact};
    let h = presets::hertz();
    for w in [1.79e308, 1.1e8, 5e-324, 0.0, -1.0] {
        assert_eq!(named(h.static_compression(w)), "preload_n", "{w:e}");
    }
    let d = h.static_compression(1e8).unwrap();
    assert!(d.is_finite() && h.force(d).is_finite());
    // a compression beyond MAX_DISPLACEMENT_M (the soft Hertz constant 1e3 under 100 MN: 2 km)
    let soft = wheelrail::contact::Hertz::new(1e3).unwrap();
    assert_eq!(named(soft.static_compression(1e8)), "preload_n");
    let lin = LinearContact::new(1e9, 0.0).unwrap();
    assert_eq!(named(lin.static_compression(1.79e308)), "preload_n");
}

/// A user's receptance that is infinite (a mass of 0 or 5e-324) is named as the model at fault
/// by the linear coupling, never carried into an `Ok`.
#[test]
fn infinite_user_receptances_are_named_at_the_linear_boundary() {
    use num_complex::Complex64;
    use wheelrail::linear::LinearCoupling;
    use wheelrail::spectrum::{BandSpectrum, Reference};
    use wheelrail::system::FnReceptance;
    let track = wheelrail::track::TimoshenkoTrack::standard();
    let bands = BandSet::new(100.0, 1000.0).unwrap();
    let r = BandSpectrum::from_levels_db(bands, vec![0.0; bands.len()], Reference::Displacement)
        .unwrap();
    for mass in [0.0, 5e-324] {
        let wheel = FnReceptance(move |w: f64| Complex64::new(-1.0 / (mass * w * w), 0.0));
        let c = LinearCoupling::new(&wheel, &track, 1.4e9).unwrap();
        assert_eq!(named(c.transfer(1000.0)), "wheel", "mass {mass:e}");
        assert_eq!(named(c.force_spectrum(&r)), "wheel", "mass {mass:e}");
        let rigid = RigidWheel::default();
        let c = LinearCoupling::new(&rigid, &wheel, 1.4e9).unwrap();
        assert_eq!(named(c.transfer(1000.0)), "track", "mass {mass:e}");
        assert_eq!(named(c.rail_spectrum(&r)), "track", "mass {mass:e}");
    }
    // the crate's own free wheel is infinite at 0 Hz, outside the crate's frequencies: the
    // frequency is at fault, not the wheel
    let rigid = RigidWheel::default();
    let c = LinearCoupling::new(&rigid, &track, 1.4e9).unwrap();
    assert_eq!(named(c.transfer(0.0)), "omega_rad_per_s");
    assert_eq!(named(c.transfer(5e-324)), "omega_rad_per_s");
}

/// Errors name the caller's parameter: `receptance_at` named its inner `load_m`, `fixed_at` the
/// inner `speed_m_per_s`.
#[test]
fn errors_name_the_callers_parameter() {
    use wheelrail::roughness::PaperRoughness;
    use wheelrail::track::DiscreteTrack;
    let t = DiscreteTrack::standard();
    for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 2e6] {
        assert_eq!(named(t.receptance_at(6000.0, x)), "position_m", "{x:e}");
    }
    for v in [f64::INFINITY, f64::NAN, 0.0, -1.0, 1e4] {
        assert_eq!(
            named(PaperRoughness::Moderate.fixed_at(v)),
            "reference_speed_m_per_s",
            "{v:e}"
        );
    }
}

/// A CSV cell of 10⁵ digits was quoted whole (a 99 kB message); every quoted value is cut at
/// `MAX_QUOTED_CHARS` and every text of a message at `MAX_MESSAGE_TEXT_CHARS`.
#[test]
fn error_messages_are_short_whatever_the_input() {
    use wheelrail::csv::roughness_spectrum_from_csv;
    use wheelrail::error::{MAX_MESSAGE_TEXT_CHARS, MAX_QUOTED_CHARS};
    let long = "1".repeat(100_000);
    let cases = [
        format!("wavelength_m,level_db\n0.1,1\n{long}x,2\n"),
        format!("wavelength_m,level_db\n{long}e999,2\n"),
        format!("wavelength_m{long},level_db\n0.1,1\n"),
        format!("wavelength_m,level_db,{long}\n0.1\n"),
    ];
    for text in &cases {
        let e = roughness_spectrum_from_csv(text).unwrap_err().to_string();
        assert!(
            e.chars().count() < 2 * MAX_QUOTED_CHARS + 200,
            "{} chars",
            e.len()
        );
    }
    // a message built from a huge reason is cut when shown
    let e = Error::InvalidInput {
        name: "x".repeat(5000),
        reason: "y".repeat(1_000_000),
    };
    assert!(e.to_string().chars().count() <= 2 * MAX_MESSAGE_TEXT_CHARS + 40);
}

/// A contact filter never amplifies: the CNOSSOS interpolation between the tables gave
/// +0.0032 dB at 0.136 m for a 0.4528 m wheel under 48 342 N.
#[test]
fn the_cnossos_filter_never_amplifies() {
    use wheelrail::contact::filter::{CnossosFilter, ContactFilter};
    let f = CnossosFilter::new(0.4528, 48342.0).unwrap();
    assert!(f.band_attenuation_db(0.136) <= 0.0);
    for i in 0..=40 {
        let d = 0.36 + 0.56 * i as f64 / 40.0;
        for j in 0..=40 {
            let w = 25e3 * 4f64.powf(j as f64 / 40.0);
            let f = CnossosFilter::new(d, w).unwrap();
            assert!(f.table().all(|(_, db)| db <= 0.0), "{d} m, {w} N");
            for k in 0..400 {
                let lambda = 2.5 * 10f64.powf(-(k as f64) / 100.0);
                assert!(f.band_attenuation_db(lambda) <= 0.0);
            }
        }
    }
    // the tabulated combinations are unchanged: 920 mm at 100 kN, the table's first non-zero
    let t = CnossosFilter::new(0.92, 100e3).unwrap();
    let table: Vec<f64> = t.table().map(|(_, db)| db).collect();
    assert_eq!(table[11], -0.1);
    assert_eq!(table[34], -30.2);
}

/// Found by the extended fuzz harness: the creep receptance at a tiny ω was `Ok(−∞i)`, the
/// continuous tracks' transfer receptance `Ok(NaN)` at extreme ω, a wheel set on a moving-load
/// rail blamed wheels off the rail on the track's `response_m`, and its spectra had no limit.
#[test]
fn composites_name_and_bound_what_their_parts_refuse() {
    use wheelrail::lateral::KalkerCreep;
    use wheelrail::linear::WheelSet;
    use wheelrail::spectrum::{BandSpectrum, Reference};
    use wheelrail::track::{
        EulerBernoulliTrack, MovingLoadRail, TimoshenkoTrack, TransferReceptance,
    };
    let creep = KalkerCreep::new(&presets::hertz(), 1e5, 8.1e10).unwrap();
    for w in [5e-324, 1e-320] {
        assert_eq!(named(creep.receptance(w, 30.0)), "omega_rad_per_s", "{w:e}");
    }
    let tracks: [&dyn TransferReceptance; 2] = [
        &TimoshenkoTrack::standard(),
        &EulerBernoulliTrack::standard(),
    ];
    for t in tracks {
        for w in [5e-324, 1e-300, 1e-30, 1e30, 1e300, -1e300, f64::MAX] {
            for (a, b) in [(0.0, 0.0), (0.0, 2.5)] {
                match t.transfer_receptance_m_per_n(w, a, b) {
                    Ok(v) => assert!(v.re.is_finite() && v.im.is_finite(), "{w:e}: {v}"),
                    Err(e) => assert_eq!(e.parameter(), Some("omega_rad_per_s"), "{e}"),
                }
            }
        }
    }
    let rail = MovingLoadRail::builder()
        .bays(20)
        .max_frequency_hz(1000.0)
        .build()
        .unwrap();
    let wheel = RigidWheel::default();
    // 20 bays of 0.6 m: a wheel 100 m from the middle is off the rail
    let set = WheelSet::new(&wheel, &rail, 1.4e9, vec![0.0, 100.0]).unwrap();
    assert_eq!(
        named(set.forces(6000.0, &[1.0.into(), 1.0.into()])),
        "positions_m[1]"
    );
    // a wheel off the rail was quoted in the rail's own coordinate (42 m for the caller's 30 m,
    // outside check): positions are checked as the caller gave them
    let set = WheelSet::new(&wheel, &rail, 1.4e9, vec![0.0, 30.0]).unwrap();
    match set.forces(6000.0, &[1.0.into(), 1.0.into()]) {
        Err(Error::InvalidParameter { name, value, .. }) => {
            assert_eq!((name.as_str(), value), ("positions_m[1]", 30.0));
        }
        other => panic!("{other:?}"),
    }
    let rail = MovingLoadRail::builder().build().unwrap();
    let set = WheelSet::new(&wheel, &rail, 1.4e9, vec![0.0, 2.5, 5.0, 7.5]).unwrap();
    let bands = BandSet::new(50.0, 5000.0).unwrap();
    let r = BandSpectrum::from_levels_db(bands, vec![0.0; bands.len()], Reference::Displacement)
        .unwrap();
    match set.force_spectra(&r, 30.0) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "positions_m"),
        other => panic!("{:?}", other.map(|s| s.len())),
    }
}

/// Found by the 10⁵-case run of the extended harness (seed 101): the moving-load rail's
/// residual compliance was NaN at x = f64::MAX (its count of bays overflowed), and a creep law
/// on a patch beyond Kalker's table named the inner `semi-axis ratio`, not the Hertz law.
#[test]
fn extreme_positions_and_patch_shapes_are_handled() {
    use wheelrail::contact::{ContactGeometry, Hertz};
    use wheelrail::lateral::KalkerCreep;
    use wheelrail::track::MovingLoadRail;
    let rail = MovingLoadRail::builder()
        .bays(8)
        .max_frequency_hz(500.0)
        .build()
        .unwrap();
    for x in [f64::MAX, -f64::MAX, 1e300, 0.3] {
        let c = rail.residual_compliance_m_per_n(x);
        assert!(c.is_finite() && c >= 0.0, "{x:e}: {c:e}");
    }
    let mut refused = 0;
    for rail_radius in [0.3, 3.0, 30.0, 300.0, 1000.0, f64::INFINITY, 1e-3] {
        let Ok(g) = ContactGeometry::builder()
            .wheel_rolling_radius_m(0.46)
            .rail_transverse_radius_m(rail_radius)
            .build()
        else {
            continue;
        };
        let Ok(h) = Hertz::from_geometry(&g) else {
            continue;
        };
        if let Err(e) = KalkerCreep::new(&h, 1e5, 8.1e10) {
            assert_eq!(e.parameter(), Some("hertz"), "{e}");
            refused += 1;
        }
    }
    assert!(
        refused > 0,
        "no patch beyond the table: the test tests nothing"
    );
}

/// A mattress matched to a Hertz law whose patch radius leaves the mattress's ranges names the
/// Hertz law (it named its inner `radius_m`; seed 102 of the extended harness).
#[test]
fn a_matched_mattress_names_the_hertz_law() {
    use wheelrail::contact::{ContactGeometry, Hertz, Mattress};
    let mut refused = 0;
    for r in [1e-3, 2e-3, 5e-3, 0.46] {
        let Ok(g) = ContactGeometry::builder()
            .wheel_rolling_radius_m(r)
            .rail_transverse_radius_m(r)
            .build()
        else {
            continue;
        };
        let Ok(h) = Hertz::from_geometry(&g) else {
            continue;
        };
        if let Err(e) = Mattress::matched(&h, 1e5) {
            assert_eq!(e.parameter(), Some("hertz"), "{r:e}: {e}");
            refused += 1;
        }
    }
    assert!(
        refused > 0,
        "no geometry out of the mattress's ranges: the test tests nothing"
    );
    assert!(Mattress::matched(&presets::hertz(), 1e5).is_ok());
}

/// Found by an outside harness (helper, this stop): the lateral run allocated its five records
/// before checking them against `MAX_RECORDED_SAMPLES` (34 GB asked, the process aborted); the
/// CSV readers kept a name per header column and a cell per row column (a header of 1.5e8
/// commas asked 6 GB); an unsaturated creep law returned `Ok(inf)`.
#[test]
fn lateral_records_csv_columns_and_creep_forces_are_bounded() {
    use wheelrail::csv::profile_from_csv;
    use wheelrail::excitation::Smooth;
    use wheelrail::fit::FitOptions;
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralSolver, LateralTrack};
    let o = FitOptions::default();
    let creep = KalkerCreep::new(&presets::hertz(), 1e5, 8.1e10).unwrap();
    let track = LateralTrack::standard().fit(&o, &o, &o).unwrap().0;
    let wheel = CoupledWheel::rigid(600.0, 600.0).unwrap();
    let solver = LateralSolver::new(wheel, track, presets::hertz(), creep, 30.0).unwrap();
    let st = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(1e6)
        .duration_s(4295.0)
        .build()
        .unwrap();
    match solver.run(&Smooth, &st) {
        Err(Error::TooLarge { name, .. }) => assert_eq!(name, "duration_s"),
        other => panic!("{:?}", other.map(|r| r.len())),
    }
    let wide = format!("distance_m,displacement_m{}\n0,0\n", ",".repeat(5000));
    assert!(profile_from_csv(&wide).is_err());
    let long_row = format!(
        "distance_m,displacement_m\n0,1e-6{}\n",
        ",".repeat(1_000_000)
    );
    let (x, r) = profile_from_csv(&long_row).unwrap();
    assert_eq!((x, r), (vec![0.0], vec![1e-6]));
    let free = creep.without_saturation();
    assert_eq!(
        named(free.creep_force_n(1e5, 1e300, 1e-6)),
        "sliding_m_per_s"
    );
    let mu = creep.with_friction_coefficient(10.0).unwrap();
    assert!(mu.creep_force_n(1.7e308, 1e-3, 30.0).is_err());
}

/// A roughness study at the least normal preload returned `Ok` with `ratio()` and
/// `peak_force_ratio()` infinite (outside check, this stop): refused naming the preload.
#[test]
fn a_study_at_a_subnormal_deflection_is_refused() {
    use wheelrail::contact::LinearContact;
    use wheelrail::roughness::PaperRoughness;
    use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
    let config = StudyConfig::builder()
        .sample_rate_hz(16384.0)
        .duration_s(0.25)
        .settle_s(0.0)
        .seeds(1)
        .build()
        .unwrap();
    let study = RoughnessStudy::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        LinearContact::new(1.4e9, 0.0).unwrap(),
        Rk4::default(),
        config,
    );
    let case = StudyCase::new(
        PaperRoughness::Moderate.spectrum(30.0).unwrap(),
        f64::MIN_POSITIVE,
        30.0,
    )
    .unwrap();
    match study.run_case(&case, 0) {
        Ok(r) => assert!(r.ratio().is_finite() && r.peak_force_ratio().is_finite()),
        Err(e) => assert_eq!(e.parameter(), Some("preload_n"), "{e}"),
    }
}

/// Responses above 400 dB named the inner `mean_squares` of the result (outside check, this
/// stop); they name the caller's input that drives them.
#[test]
fn responses_out_of_range_name_the_input_that_drives_them() {
    use wheelrail::hybrid;
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralTrack};
    use wheelrail::linear::{LinearCoupling, WheelSet};
    use wheelrail::radiation::{NoiseModel, Radiation};
    use wheelrail::spectrum::{BandSpectrum, Reference};
    use wheelrail::track::TimoshenkoTrack;
    let level = |bands: BandSet, db: f64, r: Reference| {
        BandSpectrum::from_levels_db(bands, vec![db; bands.len()], r).unwrap()
    };
    let track = TimoshenkoTrack::standard();
    let low = BandSet::new(1e-3, 1e-3).unwrap();
    let heavy = RigidWheel::new(1e12).unwrap();
    let c = LinearCoupling::new(&heavy, &track, 1.4e9).unwrap();
    let r = level(low, 400.0, Reference::Displacement);
    assert_eq!(named(c.force_spectrum(&r)), "roughness");
    let light = RigidWheel::new(1e-9).unwrap();
    let c = LinearCoupling::new(&light, &track, 1e-3).unwrap();
    assert_eq!(named(c.wheel_spectrum(&r)), "roughness");
    let f = level(low, 100.0, Reference::Force);
    assert_eq!(named(hybrid::equivalent_roughness(&f, &c)), "force");
    let mid = BandSet::new(50.0, 5000.0).unwrap();
    let wheel = RigidWheel::default();
    let set = WheelSet::new(&wheel, &track, 1e16, vec![0.0, 0.001]).unwrap();
    let r300 = level(mid, 300.0, Reference::Displacement);
    assert_eq!(named(set.force_spectra(&r300, 1e-6)), "rail_roughness");
    let hertz = presets::hertz();
    let creep = KalkerCreep::new(&hertz, 1.0, 8.1e10).unwrap();
    let cw = CoupledWheel::rigid(600.0, 600.0).unwrap();
    let lt = LateralTrack::standard();
    let lc = LateralCoupling::new(&cw, &lt, &hertz, &creep, 1e-6).unwrap();
    let r400 = level(mid, 400.0, Reference::Displacement);
    assert_eq!(named(lc.force_spectra(&r400)), "roughness");
    let simple = LinearCoupling::from_contact(&wheel, &track, &hertz, 1e5).unwrap();
    let modal = presets::modal_wheel();
    let noise = NoiseModel::new(&modal, &track, &hertz, 1e5, Radiation::reference()).unwrap();
    let lines = noise.from_force_lines(&[100.0, 1000.0], &[1e300, 1e300], &simple, 30.0, mid);
    match lines {
        Ok(p) => assert!(p.total().mean_squares().iter().all(|v| v.is_finite())),
        Err(e) => assert_eq!(e.parameter(), Some("force_mean_squares_n2"), "{e}"),
    }
}

/// `forces_for_rail_roughness(1.7e308, 1e-6)` named the inner `roughness` (its phase ω x / V
/// overflowed); it names the frequency.
#[test]
fn a_roughness_phase_that_overflows_names_the_frequency() {
    use wheelrail::linear::WheelSet;
    use wheelrail::track::DiscreteTrack;
    let wheel = RigidWheel::default();
    let track = DiscreteTrack::standard();
    let set = WheelSet::new(&wheel, &track, 1e-3, vec![0.0, 2.5]).unwrap();
    assert_eq!(
        named(set.forces_for_rail_roughness(1.7e308, 1e-6)),
        "omega_rad_per_s"
    );
}

/// A user's track that returns ±∞ was named `rail` (the inner matrix) by the wheel set and the
/// lateral coupling; it is the track's.
#[test]
fn an_infinite_user_track_is_named_track_by_the_composites() {
    use num_complex::Complex64;
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralTrack};
    use wheelrail::linear::WheelSet;
    use wheelrail::system::FnReceptance;
    use wheelrail::track::TransferReceptance;
    let inf = || FnReceptance(|_w: f64| Complex64::new(f64::INFINITY, -0.1 * f64::INFINITY));
    struct Infinite;
    impl TransferReceptance for Infinite {
        fn transfer_receptance_m_per_n(
            &self,
            _: f64,
            _: f64,
            _: f64,
        ) -> wheelrail::Result<Complex64> {
            Ok(Complex64::new(f64::INFINITY, f64::NEG_INFINITY))
        }
    }
    let wheel = RigidWheel::default();
    let set = WheelSet::new(&wheel, &Infinite, 1.4e9, vec![0.0, 2.5]).unwrap();
    let w = 2.0 * std::f64::consts::PI * 2000.0;
    assert_eq!(named(set.matrices(w)), "track");
    assert_eq!(named(set.effective_rail_receptance(w, 0)), "track");
    let hertz = presets::hertz();
    let creep = KalkerCreep::new(&hertz, 1e5, 8.1e10).unwrap();
    let cw = CoupledWheel::rigid(600.0, 600.0).unwrap();
    let lt = LateralTrack::new(inf(), inf(), inf(), 0.05, 0.13).unwrap();
    let lc = LateralCoupling::new(&cw, &lt, &hertz, &creep, 30.0).unwrap();
    assert_eq!(named(lc.transfer(w)), "track");
}

/// RK4 at 10⁴ substeps per sample on a mattress of 0.1 µm cells took about 30 s inside one
/// sample, where no observer is asked (outside check, this stop; Dormand–Prince 16 s): one
/// output interval's contact work is limited, and the run says so naming the sample rate.
#[test]
fn a_costly_contact_law_cannot_hold_one_sample_for_long() {
    use wheelrail::contact::{Mattress, MattressContact};
    use wheelrail::excitation::{ProfileAtSpeed, SampledProfile, Smooth};
    use wheelrail::integrate::DormandPrince;
    use wheelrail::observe::Deadline;
    use wheelrail::solver::PeakRecorder;
    let m = Mattress::new(1e11, 1e3, 1e-7).unwrap();
    let p = SampledProfile::new(0.0, 1e-4, vec![0.0; 1 << 20]).unwrap();
    let mc = MattressContact::new(m, ProfileAtSpeed::new(p, 1.0, 50.0).unwrap()).unwrap();
    let st = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(1000.0)
        .duration_s(1.0)
        .build()
        .unwrap();
    let deadline = || Deadline::after(std::time::Duration::from_millis(300));
    let rk = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        &mc,
        Rk4::with_substeps(10_000).unwrap(),
    );
    let r = rk.run_with(&Smooth, &st, PeakRecorder::default(), &mut deadline());
    assert_eq!(named(r), "sample_rate_hz");
    let dp = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        &mc,
        DormandPrince::default(),
    );
    // cancelled by the deadline, or refused for the interval's work: never minutes
    match dp.run_with(&Smooth, &st, PeakRecorder::default(), &mut deadline()) {
        Ok(s) => assert!(s.peak_force_n().is_finite()),
        Err(Error::Cancelled { .. }) => {}
        Err(e) => assert_eq!(e.parameter(), Some("sample_rate_hz"), "{e}"),
    }
}

/// A stationary load on a moving-load rail was placed at `0 · t`, NaN for a time of ±∞, and its
/// derivative and output were NaN (seed 102 of the extended harness); it stays at its start.
/// The rail of seed 102, case 77680 (4 bays of 0.174 m, E 1e3 Pa) took 2.2 s to build, most of
/// it in a Floquet integral tried before the direct solution that settles.
#[test]
fn a_stationary_load_stays_put_and_a_soft_rail_builds_quickly() {
    use wheelrail::system::StateSpaceModel;
    use wheelrail::track::TrackModel;
    use wheelrail::track::{Foundation, FoundationSpec, MovingLoadRail, Rail, SupportLayer};
    let two_layer = |spacing_m: f64| {
        Foundation::new(FoundationSpec::TwoLayer {
            pad: SupportLayer::hysteretic(3.5e8, 0.25).unwrap(),
            sleeper_mass_kg: 162.0,
            ballast: SupportLayer::hysteretic(5e7, 1.0).unwrap(),
            spacing_m,
        })
        .unwrap()
    };
    let rail = MovingLoadRail::builder()
        .rail(Rail::builder().youngs_modulus_pa(7.08e11).build().unwrap())
        .foundation(two_layer(5.0))
        .bays(4)
        .max_frequency_hz(2500.0)
        .speed_m_per_s(0.0)
        .damping_reference_hz(0.1)
        .build()
        .unwrap();
    let n = rail.state_space().unwrap().dim();
    let mut st = vec![0.0; n];
    rail.static_state(1e5, &mut st);
    let x0 = rail.contact_position_m(0.0);
    for t in [f64::NEG_INFINITY, f64::INFINITY, -1e300, 5e-324] {
        assert_eq!(rail.contact_position_m(t), x0, "{t:e}");
        let mut d = vec![0.0; n];
        rail.derivative_at(t, &st, 1e5, &mut d);
        assert!(d.iter().all(|v| v.is_finite()), "{t:e}");
        assert!(rail.output_at(t, &st).is_finite(), "{t:e}");
    }
    // the soft rail: built (each position's direct solution settles)
    let soft = MovingLoadRail::builder()
        .rail(Rail::builder().youngs_modulus_pa(1e3).build().unwrap())
        .foundation(two_layer(0.174))
        .bays(4)
        .max_frequency_hz(638.1167980232871)
        .speed_m_per_s(76.91815285964762)
        .damping_reference_hz(518.2584785440073)
        .build()
        .unwrap();
    let c = soft.residual_compliance_m_per_n(soft.middle_support_m());
    assert!(c.is_finite() && c >= 0.0, "{c:e}");
}

/// `LateralTrack::fit` had no observed form: three fits of order 24 with 10⁴ iterations each ran
/// beyond 30 s with no way to stop them (outside check, last stop). `fit_observed` reports every
/// fit's progress and stops when asked; its result is `fit`'s.
#[test]
fn a_lateral_track_fit_is_observed_and_cancellable() {
    use std::ops::ControlFlow;
    use wheelrail::lateral::LateralTrack;
    use wheelrail::observe::{Progress, Quiet};
    let track = LateralTrack::standard();
    let heavy = FitOptions::builder()
        .order(24)
        .sk_iterations(10_000)
        .lm_iterations(10_000)
        .build()
        .unwrap();
    let mut calls = 0u32;
    let mut stop_at_third = |_: &Progress<'_>| {
        calls += 1;
        if calls >= 3 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    match track.fit_observed(&heavy, &heavy, &heavy, &mut stop_at_third) {
        Err(Error::Cancelled { .. }) => {}
        other => panic!("expected a cancellation, got {:?}", other.map(|r| r.1)),
    }
    assert_eq!(calls, 3);
    let o = FitOptions::default();
    let (plain, plain_reports) = track.fit(&o, &o, &o).unwrap();
    let (seen, seen_reports) = track.fit_observed(&o, &o, &o, &mut Quiet).unwrap();
    assert_eq!(format!("{plain_reports:?}"), format!("{seen_reports:?}"));
    let w = 2.0 * std::f64::consts::PI * 500.0;
    assert_eq!(plain.receptance_matrix(w), seen.receptance_matrix(w));
}

/// A discrete track's point receptance (the `Receptance` of `DiscreteTrack::at`) returned its
/// best unconverged Floquet estimate where neither method converged, and that estimate was
/// active (Im > 0: 2.9e-7 + 1.6e-7i m/N at 1.55 Hz on supports 4.2 mm apart; harness seed 302,
/// case 4925). An estimate that is not passive is NaN; a converged value is unchanged. Since the
/// point receptance has a closed form (issue 27) this case converges: supports 4.2 mm apart act
/// as the smeared foundation, and the value is the continuous Euler–Bernoulli track's within
/// 1e-8 (the truncated direct solution of ±300 supports, 2.5 m of rail, is 3e-7 away).
#[test]
fn an_unconverged_discrete_receptance_is_never_active() {
    use wheelrail::system::Receptance;
    use wheelrail::track::{
        BeamTheory, DiscreteTrack, EulerBernoulliTrack, Foundation, FoundationSpec, Rail,
        SupportLayer,
    };
    let f = Foundation::new(FoundationSpec::TwoLayer {
        pad: SupportLayer::viscous(192921117.82467213, 1e-12).unwrap(),
        sleeper_mass_kg: 96.74935147358063,
        ballast: SupportLayer::hysteretic(16165782784.309607, 0.08388751244089415).unwrap(),
        spacing_m: 0.004235257039378225,
    })
    .unwrap();
    let t = DiscreteTrack::new(Rail::uic60(), f, BeamTheory::EulerBernoulli).unwrap();
    let w = 9.739959607479422;
    let x = 1.5938009723653806e4;
    let smeared = EulerBernoulliTrack::new(Rail::uic60(), f)
        .unwrap()
        .receptance(w);
    let exact = t.receptance_at(w, x).unwrap();
    assert!(
        (exact - smeared).norm() < 1e-8 * smeared.norm(),
        "{exact} vs {smeared}"
    );
    let a = t.at(x).unwrap().receptance(w);
    assert_eq!(a, exact);
    assert!(a.re.is_finite() && a.im <= 1e-9 * a.norm(), "{a}");
    // where the methods converge, the trait's value is receptance_at's
    let std = DiscreteTrack::standard();
    for f_hz in [100.0, 1000.0] {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        assert_eq!(
            std.at(0.2).unwrap().receptance(w),
            std.receptance_at(w, 0.2).unwrap()
        );
    }
}
