//! The exponential integrator against its oracles: exact for a linear contact and an input that
//! is linear between samples (refining the step changes nothing), the tiny-step RK4 on the
//! non-linear problem with second-order convergence, the converged flat peak at a low sample
//! rate, and stability at steps that RK4 refuses.

use wheelrail::contact::ContactLaw;
use wheelrail::defect::{Passage, WheelFlat};
use wheelrail::excitation::Sinusoid;
use wheelrail::integrate::{Exponential, Rk4};
use wheelrail::roughness::{PaperRoughness, Synthesis};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::wheel::{MassSpringWheel, RigidWheel};
use wheelrail::{presets, Error};

fn settings(fs: f64, duration: f64, settle: f64) -> RunSettings {
    RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(fs)
        .duration_s(duration)
        .settle_s(settle)
        .build()
        .unwrap()
}

/// With the contact linearised and a roughness history sampled at the output rate (linear
/// between its samples), the exponential integrator is exact: four times finer steps give the
/// same forces to round-off, and a 64-substep RK4 agrees to its own error.
#[test]
fn exact_for_a_linear_contact_and_a_piecewise_linear_input() {
    let (fs, v) = (20_480.0, 100.0 / 3.6);
    let spec = PaperRoughness::Moderate.spectrum(v).unwrap();
    let syn = Synthesis::builder()
        .speed_m_per_s(v)
        .sample_rate_hz(fs)
        .samples(8192)
        .seed(3)
        .build()
        .unwrap();
    let history = spec.synthesize(&syn).unwrap();
    let lin = presets::hertz().linearised(1e5).unwrap();
    let track = presets::standard_track_fit();
    let run = |fs: f64, exp: bool| {
        let st = settings(fs, 0.3, 0.1);
        if exp {
            InteractionSolver::new(
                MassSpringWheel::default(),
                &track,
                lin,
                Exponential::default(),
            )
            .run(&history, &st)
            .unwrap()
        } else {
            InteractionSolver::new(
                MassSpringWheel::default(),
                &track,
                lin,
                Rk4::with_substeps(64).unwrap(),
            )
            .run(&history, &st)
            .unwrap()
        }
    };
    let (coarse, fine, rk4) = (run(fs, true), run(4.0 * fs, true), run(fs, false));
    let range = rk4.peak_force_n() - rk4.min_force_n();
    for i in 0..coarse.len() {
        let f = coarse.force_n()[i];
        assert!(
            (f - fine.force_n()[4 * i]).abs() < 1e-10 * range,
            "sample {i}"
        );
        assert!((f - rk4.force_n()[i]).abs() < 1e-7 * range, "sample {i}");
    }
}

/// On the conformance kit's non-linear problem (rigid wheel, Hertz, 20 µm at 700 Hz) the error
/// against a 64-substep RK4 at 160 kHz falls by 4 per halving of the step: second order.
#[test]
fn second_order_for_the_hertz_law() {
    let exc = Sinusoid::new(20e-6, 700.0).unwrap();
    let track = presets::standard_track_fit();
    let run = |fs: f64, exp: bool| {
        let st = RunSettings::builder()
            .preload_n(50e3)
            .sample_rate_hz(fs)
            .duration_s(0.05)
            .build()
            .unwrap();
        if exp {
            InteractionSolver::new(
                RigidWheel::default(),
                &track,
                presets::hertz(),
                Exponential::default(),
            )
            .run(&exc, &st)
            .unwrap()
        } else {
            InteractionSolver::new(
                RigidWheel::default(),
                &track,
                presets::hertz(),
                Rk4::with_substeps(64).unwrap(),
            )
            .run(&exc, &st)
            .unwrap()
        }
    };
    let reference = run(160_000.0, false);
    let range = reference.peak_force_n() - reference.min_force_n();
    let error = |fs: f64| {
        let e = run(fs, true);
        let k = (160_000.0 / fs) as usize;
        (0..e.len())
            .map(|i| (e.force_n()[i] - reference.force_n()[k * i]).abs())
            .fold(0.0, f64::max)
            / range
    };
    let (e20, e40, e80) = (error(20_000.0), error(40_000.0), error(80_000.0));
    assert!(e20 < 2e-4, "{e20}");
    for (a, b) in [(e20, e40), (e40, e80)] {
        let order = (a / b).log2();
        assert!(
            order > 1.8 && order < 2.2,
            "observed order {order} ({a:e} → {b:e})"
        );
    }
}

/// The 2 mm flat at 30 km/h: at 6.4 kHz the exponential integrator's peak is within 0.5 % of the
/// converged one (RK4 at 409.6 kHz), where RK4 at the same rate is further off.
#[test]
fn flat_peak_at_a_low_sample_rate() {
    let v = 30.0 / 3.6;
    let flat = WheelFlat::builder().depth_m(2e-3).build().unwrap();
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.035)
        .duration_s(0.14)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let exc = flat.excitation(&pass).unwrap();
    let solver = |exp: bool, fs: f64| {
        let st = settings(fs, 0.1, 0.02);
        let (w, t, c) = (
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
        );
        if exp {
            InteractionSolver::new(w, t, c, Exponential::default()).run(&exc, &st)
        } else {
            InteractionSolver::new(w, t, c, Rk4::default()).run(&exc, &st)
        }
        .unwrap()
    };
    let converged = solver(false, 409_600.0).peak_force_n();
    let exp = solver(true, 6_400.0);
    let rk4 = solver(false, 6_400.0).peak_force_n();
    let e = (exp.peak_force_n() / converged - 1.0).abs();
    assert!(e < 5e-3, "exponential at 6.4 kHz: {e}");
    assert!(
        e < (rk4 / converged - 1.0).abs(),
        "RK4 at 6.4 kHz is closer"
    );
    assert!(exp.stats().events_located >= 2, "{:?}", exp.stats());
}

/// At steps that one-substep RK4 refuses, the exponential integrator runs and stays bounded.
#[test]
fn stable_where_rk4_refuses_the_step() {
    let exc = Sinusoid::new(10e-6, 100.0).unwrap();
    for fs in [500.0, 2000.0] {
        let st = settings(fs, 0.5, 0.1);
        let rk4 = InteractionSolver::new(
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            Rk4::one_step_per_sample(),
        )
        .run(&exc, &st);
        assert!(
            matches!(rk4, Err(Error::SampleRateTooLow { .. })),
            "{rk4:?}"
        );
        let sim = InteractionSolver::new(
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            Exponential::default(),
        )
        .run(&exc, &st)
        .unwrap();
        assert!(sim.force_n().iter().all(|f| f.is_finite() && *f < 3e5));
        // the documented plan: ω_max h ≤ 10 per substep
        let outputs = (0.6 * fs) as u64;
        assert!(
            sim.stats().accepted_steps <= 64 * outputs,
            "{:?}",
            sim.stats()
        );
    }
}

/// The Fig. 4 study's quantity at half its sample rate: with the same roughness (one period
/// synthesised at 16.384 kHz, linear between its samples), the exponential integrator at
/// 32.768 kHz gives the force band levels of RK4 at 65.536 kHz (the study's rate; both sampled
/// at the same instants) within 0.05 dB in every band 50–5000 Hz, for a mild and a
/// contact-losing case. (At 16.384 kHz the exponential integrator's worst band is 0.08 dB off:
/// its second-order hold of the contact force is the limit, not the step's stability.)
#[test]
fn fig4_bands_at_half_the_sample_rate() {
    use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
    let v = 100.0 / 3.6;
    let fs = 16_384.0;
    let bands = BandSet::rolling_noise();
    for (case, load) in [
        (PaperRoughness::Moderate, 100e3),
        (PaperRoughness::Extreme, 25e3),
    ] {
        let history = case
            .spectrum(v)
            .unwrap()
            .synthesize(
                &Synthesis::builder()
                    .speed_m_per_s(v)
                    .sample_rate_hz(fs)
                    .samples(16_384)
                    .seed(11)
                    .build()
                    .unwrap(),
            )
            .unwrap();
        let st = |rate: f64| {
            RunSettings::builder()
                .preload_n(load)
                .sample_rate_hz(rate)
                .duration_s(1.0)
                .settle_s(0.25)
                .build()
                .unwrap()
        };
        let (w, t, c) = (
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
        );
        let exp = InteractionSolver::new(w, t.clone(), c, Exponential::default())
            .run(&history, &st(2.0 * fs))
            .unwrap();
        let rk4 = InteractionSolver::new(w, t, c, Rk4::default())
            .run(&history, &st(4.0 * fs))
            .unwrap();
        let spectrum = |f: Vec<f64>| {
            let fluct: Vec<f64> = f.iter().map(|x| x - load).collect();
            BandSpectrum::from_signal(&fluct, fs, bands, Reference::Force).unwrap()
        };
        let a = spectrum(exp.force_n().iter().step_by(2).copied().collect());
        let b = spectrum(rk4.force_n().iter().step_by(4).copied().collect());
        let worst = a
            .difference_db(&b)
            .unwrap()
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()));
        assert!(worst < 0.05, "{case:?} at {load} N: {worst} dB");
        if case == PaperRoughness::Extreme {
            assert!(exp.contact_loss_fraction() > 0.0, "the case loses contact");
        }
    }
}

/// A very stiff, undamped wheel spring (10¹⁶ N/m on a 1 g contact mass, inside the model
/// limits): the plan refines the step or refuses; it never returns forces that no model could
/// produce (an outside attack saw 10⁴⁴ N before the plan checked its own exponential).
#[test]
fn a_stiff_undamped_wheel_is_refined_or_refused() {
    let wheel = MassSpringWheel::builder()
        .stiffness_n_per_m(1e16)
        .contact_mass_kg(1e-3)
        .build()
        .unwrap();
    let exc = Sinusoid::new(10e-6, 10.0).unwrap();
    for fs in [100.0, 1000.0, 10_000.0] {
        let st = settings(fs, 0.5, 0.0);
        let r = InteractionSolver::new(
            wheel,
            presets::standard_track_fit(),
            presets::hertz(),
            Exponential::default(),
        )
        .run(&exc, &st);
        if let Ok(sim) = r {
            // a 10 µm, 10 Hz input on a near-rigid wheel: the force stays near the load
            assert!(
                sim.peak_force_n() < 1.1e5 && sim.min_force_n() > 0.9e5,
                "fs {fs}: {} … {} N",
                sim.min_force_n(),
                sim.peak_force_n()
            );
        }
    }
}

/// Output times `i·dt` carry rounding: a run long enough that `t1 − t0` differs from the step
/// by more than 10⁻⁹ of it (here 4600 s at 1 kHz) still runs.
#[test]
fn long_runs_tolerate_the_rounding_of_time() {
    let st = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(1000.0)
        .duration_s(0.1)
        .settle_s(4600.0)
        .build()
        .unwrap();
    let exc = Sinusoid::new(1e-6, 50.0).unwrap();
    for exp in [true, false] {
        let r = if exp {
            InteractionSolver::new(
                RigidWheel::default(),
                presets::standard_track_fit(),
                presets::hertz(),
                Exponential::default(),
            )
            .run_with(
                &exc,
                &st,
                wheelrail::solver::PeakRecorder::default(),
                &mut wheelrail::observe::Quiet,
            )
        } else {
            InteractionSolver::new(
                RigidWheel::default(),
                presets::standard_track_fit(),
                presets::hertz(),
                Rk4::default(),
            )
            .run_with(
                &exc,
                &st,
                wheelrail::solver::PeakRecorder::default(),
                &mut wheelrail::observe::Quiet,
            )
        };
        assert!(r.is_ok(), "{r:?}");
    }
}

/// On smooth surfaces the static state stays at rest: the steps are taken in the deviation
/// from the linear part's rest, so the force keeps the load to round-off (an outside check saw
/// 1e-8 … 9e-8 of W before).
#[test]
fn smooth_surfaces_keep_the_load() {
    use wheelrail::excitation::Smooth;
    use wheelrail::wheel::ModalWheel;
    for fs in [1000.0, 20_480.0] {
        let st = settings(fs, 0.2, 0.0);
        let check = |sim: wheelrail::solver::Simulation, name: &str| {
            let worst = sim
                .force_n()
                .iter()
                .map(|f| (f / 1e5 - 1.0).abs())
                .fold(0.0, f64::max);
            assert!(worst < 1e-12, "{name} at {fs} Hz: {worst:e} of W");
        };
        let (t, c) = (presets::standard_track_fit(), presets::hertz());
        check(
            InteractionSolver::new(RigidWheel::default(), &t, c, Exponential::default())
                .run(&Smooth, &st)
                .unwrap(),
            "rigid",
        );
        check(
            InteractionSolver::new(MassSpringWheel::default(), &t, c, Exponential::default())
                .run(&Smooth, &st)
                .unwrap(),
            "mass–spring",
        );
        check(
            InteractionSolver::new(
                ModalWheel::synthetic_freight(),
                &t,
                c,
                Exponential::default(),
            )
            .run(&Smooth, &st)
            .unwrap(),
            "12-mode",
        );
    }
}
