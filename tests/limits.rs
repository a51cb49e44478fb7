//! Requests too large to attempt are refused with a typed error before anything is allocated (an
//! attempted allocation of the sizes below would abort the test process), and parameters outside
//! the physical ranges are refused by name. The fuzz harness (`examples/fuzz/`) covers hostile
//! input at large and times the worst admitted cases.

mod common;
use common::{settings, synthesis};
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

/// FFT lengths are limited by cost: a length with a prime factor above 7 (a prime length, or
/// 13⁶, whose radix-13 passes took longer than the 2²³ samples of the limit) is limited more
/// tightly.
#[test]
fn slow_fft_lengths_are_refused() {
    for n in [4_194_301, 13usize.pow(6)] {
        let s = Synthesis::builder()
            .speed_m_per_s(30.0)
            .sample_rate_hz(102_400.0)
            .samples(n); // a prime; 13⁶
        too_large(s.build());
        match wheelrail::spectrum::narrowband_mean_squares(&vec![0.0; n], 1000.0) {
            Err(Error::TooLarge { name, .. }) => assert_eq!(name, "signal"),
            other => panic!("{n} samples: {other:?}"),
        }
    }
    let s = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(102_400.0)
        .samples(7usize.pow(8));
    assert!(s.build().is_ok());
    let s = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(102_400.0)
        .samples(1 << 22);
    assert!(s.build().is_ok());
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
