//! The time-domain solver against its oracles: eq. 3 for a linear contact, analytic limits,
//! RK4's convergence order, and the adaptive integrator against a tiny-step reference.
#![cfg(feature = "testing")]

use crate::common::{settings, settled};
use std::f64::consts::PI;
use std::ops::ControlFlow;
use wheelrail::contact::{ContactLaw, Hertz};
use wheelrail::excitation::{FnExcitation, Sinusoid, Smooth};
use wheelrail::integrate::{DormandPrince, Integrator, Rk4};
use wheelrail::observe::{Progress, Stage};
use wheelrail::solver::{FullRecorder, InteractionSolver, RunSettings, Simulation};
use wheelrail::system::{Receptance, StateSpaceModel};
use wheelrail::testing::models;
use wheelrail::track::{RationalTrack, TrackModel};
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelModel};
use wheelrail::{presets, Error};

/// Least-squares amplitude of the component at `f` (with a constant) over the record.
fn amplitude_at(sim: &Simulation, f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let (mut scc, mut sss, mut scs, mut sc, mut ss, mut yc, mut ys, mut y1, mut y0) =
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let n = sim.len() as f64;
    for (t, fo) in sim.times_s().zip(sim.force_n()) {
        let (c, s) = ((w * t).cos(), (w * t).sin());
        let y = fo - sim.preload_n();
        scc += c * c;
        sss += s * s;
        scs += c * s;
        sc += c;
        ss += s;
        yc += y * c;
        ys += y * s;
        y1 += y;
        y0 += 1.0;
    }
    let m = wheelrail::nalgebra::Matrix3::new(scc, scs, sc, scs, sss, ss, sc, ss, n);
    let x = m
        .lu()
        .solve(&wheelrail::nalgebra::Vector3::new(yc, ys, y1))
        .unwrap();
    let _ = y0;
    x[0].hypot(x[1])
}

fn check_against_eq3<W: WheelModel>(wheel: W, name: &str) {
    let track = presets::standard_track_fit();
    let w = 100e3;
    let lin = presets::hertz().linearised(w).unwrap();
    let solver = InteractionSolver::new(&wheel, &track, lin, Rk4::default());
    let fs = 102_400.0;
    for f in [63.0f64, 100.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0] {
        let amp = 1e-6;
        // settle 0.3 s, then fit over an integer number of periods (~0.2 s)
        let periods = (0.2 * f).round();
        let dur = periods / f;
        let sim = solver
            .run(&Sinusoid::new(amp, f).unwrap(), &settled(w, fs, dur, 0.3))
            .unwrap();
        let got = amplitude_at(&sim, f);
        let expect =
            models::linear_contact_force_amplitude(&wheel, &track, lin.stiffness_n_per_m(), amp, f)
                .unwrap();
        let db = 20.0 * (got / expect).log10();
        eprintln!("{name:<12} {f:>6} Hz: time domain {got:.4} N, eq. 3 {expect:.4} N, {db:+.4} dB");
        assert!(db.abs() < 0.05, "{name} at {f} Hz: {db} dB");
    }
}

#[test]
fn linear_contact_matches_eq3_rigid_wheel() {
    check_against_eq3(RigidWheel::default(), "rigid");
}

#[test]
fn linear_contact_matches_eq3_mass_spring_wheel() {
    check_against_eq3(MassSpringWheel::default(), "mass-spring");
}

#[test]
fn linear_contact_matches_eq3_modal_wheel() {
    check_against_eq3(ModalWheel::synthetic_freight(), "modal");
}

#[test]
fn zero_roughness_keeps_the_static_force() {
    let w = 75e3;
    let track = presets::standard_track_fit();
    let check = |sim: Simulation, what: &str| {
        let dev = sim
            .force_n()
            .iter()
            .map(|f| (f / w - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(dev < 1e-9, "{what}: relative deviation {dev:e}");
    };
    let s = settings(w, 20_000.0, 2.0);
    check(
        InteractionSolver::new(
            RigidWheel::default(),
            track.clone(),
            presets::hertz(),
            Rk4::default(),
        )
        .run(&Smooth, &s)
        .unwrap(),
        "rigid, RK4",
    );
    check(
        InteractionSolver::new(
            MassSpringWheel::default(),
            track.clone(),
            presets::hertz(),
            Rk4::default(),
        )
        .run(&Smooth, &s)
        .unwrap(),
        "mass-spring, RK4",
    );
    check(
        InteractionSolver::new(
            ModalWheel::synthetic_freight(),
            track.clone(),
            presets::hertz(),
            Rk4::default(),
        )
        .run(&Smooth, &settings(w, 20_000.0, 0.5))
        .unwrap(),
        "modal, RK4",
    );
    check(
        InteractionSolver::new(
            RigidWheel::default(),
            track,
            presets::hertz(),
            DormandPrince::default(),
        )
        .run(&Smooth, &s)
        .unwrap(),
        "rigid, Dormand-Prince",
    );
}

/// The wheel mass bouncing on the linearised Hertz spring (the kit's test model): f0 = √(k_H/M)/2π
/// (≈ 246 Hz at 100 kN, 600 kg), measured from zero crossings of the free vibration after a
/// small bump.
#[test]
fn wheel_on_contact_spring_natural_frequency() {
    let p = models::wheel_on_contact_spring().unwrap();
    let w = p.preload_n;
    let solver = InteractionSolver::new(p.wheel, p.track, p.contact, Rk4::default());
    let sim = solver.run(&p.bump, &settings(w, 200_000.0, 0.2)).unwrap();
    let fs = sim.sample_rate_hz();
    let start = (0.01 * fs) as usize;
    let x: Vec<f64> = sim.force_n()[start..].iter().map(|f| f - w).collect();
    let crossings: Vec<f64> = x
        .windows(2)
        .enumerate()
        .filter(|(_, p)| p[0] <= 0.0 && p[1] > 0.0)
        .map(|(i, p)| (start + i) as f64 / fs + p[0] / (p[0] - p[1]) / fs)
        .collect();
    let n = crossings.len() - 1;
    let f = n as f64 / (crossings[n] - crossings[0]);
    assert!(
        (f / p.frequency_hz - 1.0).abs() < 1e-3,
        "measured {f} Hz, analytic {} Hz",
        p.frequency_hz
    );
}

/// After a slow ramp of the roughness by h, the wheel has risen... sunk by h and the contact is
/// back at its Hertzian static deflection d0 = (W/C_H)^{2/3}.
#[test]
fn static_deflection_after_a_slow_step() {
    let w = 50e3;
    let (hertz, d0) = models::hertz_static_deflection(w).unwrap();
    let h = 20e-6;
    let ramp = FnExcitation(move |t: f64| {
        h * if t < 0.2 {
            0.5 - 0.5 * (PI * t / 0.2).cos()
        } else {
            1.0
        }
    });
    let track = presets::standard_track_fit();
    let solver =
        InteractionSolver::new(RigidWheel::default(), track.clone(), hertz, Rk4::default());
    let sim = solver.run(&ramp, &settings(w, 10_000.0, 1.5)).unwrap();
    let last = sim.len() - 1;
    assert!(
        (sim.compression_m()[last] / d0 - 1.0).abs() < 1e-4,
        "{} vs {d0}",
        sim.compression_m()[last]
    );
    let x_r0 = track.static_receptance_m_per_n() * w;
    assert!((sim.rail_displacement_m()[last] / x_r0 - 1.0).abs() < 1e-4);
    assert!((sim.wheel_displacement_m()[last] - (x_r0 + d0 + h)).abs() < 1e-3 * h);
}

fn nonlinear_reference_solver<I: Integrator>(
    i: I,
) -> InteractionSolver<MassSpringWheel, RationalTrack, Hertz, I> {
    InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        i,
    )
}

/// Fixed-step RK4 is fourth order: halving the step cuts the error ≈ 16×.
#[test]
fn rk4_convergence_order() {
    let exc = Sinusoid::new(20e-6, 700.0).unwrap();
    let settings = settings(100e3, 10_000.0, 0.02);
    let reference = nonlinear_reference_solver(Rk4::with_substeps(2048).unwrap())
        .run(&exc, &settings)
        .unwrap();
    let err = |n: usize| {
        let s = nonlinear_reference_solver(Rk4::with_substeps(n).unwrap())
            .run(&exc, &settings)
            .unwrap();
        s.force_n()
            .iter()
            .zip(reference.force_n())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (err(16), err(32), err(64));
    let (r1, r2) = (e1 / e2, e2 / e3);
    eprintln!("RK4 errors {e1:e} {e2:e} {e3:e}, ratios {r1:.2} {r2:.2}");
    assert!(
        r1 > 12.0 && r1 < 20.0 && r2 > 12.0 && r2 < 20.0,
        "ratios {r1} {r2}"
    );
}

/// The adaptive integrator agrees with the tiny-step RK4 reference to its tolerance, also
/// through loss and regain of contact.
#[test]
fn dormand_prince_matches_tiny_step_reference() {
    // large enough to lose contact: above 1 kHz d ≈ r, and r = 1.5 d0
    let exc = Sinusoid::new(150e-6, 1000.0).unwrap();
    let settings = settings(100e3, 10_000.0, 0.03);
    let reference = nonlinear_reference_solver(Rk4::with_substeps(1024).unwrap())
        .run(&exc, &settings)
        .unwrap();
    assert!(
        reference.contact_loss_fraction() > 0.05,
        "the case must lose contact"
    );
    for rtol in [1e-6, 1e-9] {
        let dp = DormandPrince::builder().rtol(rtol).build().unwrap();
        let sim = nonlinear_reference_solver(dp).run(&exc, &settings).unwrap();
        let err = sim
            .force_n()
            .iter()
            .zip(reference.force_n())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / reference.peak_force_n();
        eprintln!(
            "Dormand-Prince rtol {rtol:e}: max force error {err:e} of peak, {:?}",
            sim.stats()
        );
        assert!(err < 20.0 * rtol, "rtol {rtol}: error {err}");
        assert!(sim.stats().events_located > 0);
    }
}

#[test]
fn dormand_prince_at_rest_does_not_chase_rounding_noise() {
    // A constant excitation leaves the system at rest. Its velocities are zero, so without a
    // floor only `atol` (1e-16 in each state's unit) would bound their error, and the rounding
    // noise of the derivatives (grown with the offset, through `x_w - r`) set the step: an
    // offset of 0.1 m took 900 times the work of no offset (3.2e6 evaluations for 20 ms).
    let settings = settings(100e3, 25_600.0, 0.02);
    let work = |offset: f64| {
        let sim = InteractionSolver::new(
            RigidWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            DormandPrince::default(),
        )
        .run(&FnExcitation(move |_t: f64| offset), &settings)
        .unwrap();
        // at rest: the force stays at the preload
        for f in sim.force_n() {
            assert!((f / 100e3 - 1.0).abs() < 1e-9, "offset {offset}: force {f}");
        }
        sim.stats().rhs_evaluations
    };
    let still = work(0.0);
    for offset in [-0.01, 0.1, 0.5] {
        let w = work(offset);
        eprintln!("offset {offset} m: {w} evaluations, {still} without offset");
        assert!(
            w < 10 * still,
            "offset {offset} m: {w} evaluations against {still}"
        );
    }
}

#[test]
fn too_coarse_steps_and_bad_settings_are_refused() {
    let solver = InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::one_step_per_sample(),
    );
    match solver.run(&Smooth, &settings(100e3, 20_000.0, 0.1)) {
        Err(Error::SampleRateTooLow {
            min_sample_rate_hz, ..
        }) => {
            assert!(min_sample_rate_hz > 20_000.0);
            // and the minimum it names is enough
            solver
                .run(&Smooth, &settings(100e3, min_sample_rate_hz * 1.01, 0.01))
                .unwrap();
        }
        other => panic!("expected SampleRateTooLow, got {other:?}"),
    }
    let ok = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let b = RunSettings::builder()
        .preload_n(1e5)
        .sample_rate_hz(1e4)
        .duration_s(0.1);
    for s in [
        b.preload_n(0.0),
        b.sample_rate_hz(0.0),
        b.duration_s(-0.1),
        b.duration_s(f64::NAN),
        b.settle_s(-1.0),
        b.duration_s(1e300),
    ] {
        assert!(s.build().is_err(), "{s:?}");
    }
    let nan = FnExcitation(|t: f64| if t > 0.05 { f64::NAN } else { 0.0 });
    assert!(ok.run(&nan, &settings(1e5, 1e4, 0.1)).is_err());
    // a NaN that the pre-run check does not see is caught as divergence
    let late = FnExcitation(|t: f64| {
        if t > 0.05012 && t < 0.05018 {
            f64::NAN
        } else {
            0.0
        }
    });
    assert!(matches!(
        ok.run(&late, &settings(1e5, 1e4, 0.1)),
        Err(Error::Diverged { .. })
    ));
}

/// A contact law that blows up is reported as divergence, not returned as NaN.
#[test]
fn divergence_is_an_error() {
    struct Exploding;
    impl ContactLaw for Exploding {
        // the preload at its static compression 1e-4 m, then a force that explodes above it
        fn force(&self, d: f64) -> f64 {
            1e9 * d * (1e12 * (d * d - 1e-8)).max(0.0).exp()
        }
        fn stiffness(&self, _d: f64) -> f64 {
            1e9
        }
        fn static_compression(&self, w: f64) -> wheelrail::Result<f64> {
            Ok(w / 1e9)
        }
    }
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        Exploding,
        Rk4::default(),
    );
    let e = solver
        .run(
            &Sinusoid::new(1e-4, 100.0).unwrap(),
            &settings(1e5, 1e4, 0.1),
        )
        .unwrap_err();
    assert!(matches!(e, Error::Diverged { .. }), "{e:?}");
}

#[test]
fn observer_reports_progress_with_the_sample_and_cancels() {
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let mut seen = Vec::new();
    let mut obs = |p: &Progress<'_>| {
        seen.push((p.stage(), p.fraction_done(), p.sample().map(|s| s.force_n)));
        // one wheel: one contact, the sample's
        assert_eq!(p.contacts().len(), 1);
        assert_eq!(p.contacts().first(), p.sample());
        if p.stage() == Stage::Recording && p.fraction_done() > 0.5 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let s = settled(1e5, 1e4, 1.0, 0.5);
    let e = solver
        .run_with(&Smooth, &s, FullRecorder::default(), &mut obs)
        .unwrap_err();
    assert!(matches!(e, Error::Cancelled { .. }));
    // the observer is called while settling too, and sees the force
    assert!(seen.iter().any(|p| p.0 == Stage::Settling));
    assert!(seen.iter().all(|p| (p.2.unwrap() / 1e5 - 1.0).abs() < 1e-9));
    let rec: Vec<f64> = seen
        .iter()
        .filter(|p| p.0 == Stage::Recording)
        .map(|p| p.1)
        .collect();
    assert!(rec.len() > 4 && rec.windows(2).all(|p| p[1] > p[0]));
}

#[test]
fn receptances_used_by_the_solver_are_the_models() {
    // sanity of the composition: the fitted track's static receptance sets the rail's
    // static displacement
    let t = presets::standard_track_fit();
    let mut z = vec![0.0; 4];
    t.static_state(1e5, &mut z);
    assert!((t.output(&z) - t.receptance(0.0).re * 1e5).abs() < 1e-15);
}
