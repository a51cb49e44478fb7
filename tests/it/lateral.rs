//! Vertical–lateral coupling (`wheelrail::lateral`): its limits, its time domain against its
//! frequency domain, and hostile input.

use num_complex::Complex64;
use proptest::prelude::*;
use std::f64::consts::PI;
use wheelrail::contact::ContactLaw;
use wheelrail::excitation::{Excitation, Sinusoid};
use wheelrail::fit::FitOptions;
use wheelrail::lateral::{
    CoupledMode, CoupledWheel, KalkerCoefficients, KalkerCreep, LateralCoupling, LateralSolver,
    LateralTrack, RationalLateralTrack, TorsionTrack,
};
use wheelrail::linear::LinearCoupling;
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::track::TimoshenkoTrack;
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, Result};

const W: f64 = 100e3;
const G_PA: f64 = 8.1e10;

fn hz(f: f64) -> f64 {
    2.0 * PI * f
}

fn creep() -> KalkerCreep {
    KalkerCreep::new(&presets::hertz(), W, G_PA).unwrap()
}

fn fitted(offset_m: f64) -> RationalLateralTrack {
    let o = FitOptions::default();
    let lat = FitOptions::builder().order(6).build().unwrap();
    LateralTrack::standard()
        .with_contact_offset_m(offset_m)
        .unwrap()
        .fit(&o, &lat, &o)
        .unwrap()
        .0
}

/// Complex amplitude of `x` at `f` over a record of whole periods starting at `t0`.
fn amplitude(x: &[f64], fs: f64, t0: f64, f: f64) -> Complex64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let s: Complex64 = x
        .iter()
        .enumerate()
        .map(|(i, v)| (v - mean) * Complex64::from_polar(1.0, -hz(f) * (t0 + i as f64 / fs)))
        .sum();
    s * 2.0 / x.len() as f64
}

/// A centred contact on a wheel without cross terms is the vertical eq. 3 exactly, and no
/// lateral force arises.
#[test]
fn centred_contact_is_eq3() -> Result<()> {
    let hertz = presets::hertz();
    let creep = creep();
    let track = LateralTrack::standard();
    let wheel = CoupledWheel::rigid(600.0, 600.0)?;
    let c = LateralCoupling::new(&wheel, &track, &hertz, &creep, 30.0)?;
    let k = hertz.linear_stiffness(W)?;
    let (rigid, vertical) = (RigidWheel::new(600.0)?, TimoshenkoTrack::standard());
    let eq3 = LinearCoupling::new(&rigid, &vertical, k)?;
    for f in [20.0, 100.0, 500.0, 1000.0, 3000.0, 5000.0] {
        let t = c.transfer(hz(f))?;
        let e = eq3.transfer(hz(f))?.force_n_per_m;
        assert!((t.vertical_n_per_m - e).norm() < 1e-12 * e.norm(), "{f} Hz");
        assert!((t.uncoupled_vertical_n_per_m - e).norm() < 1e-12 * e.norm());
        assert_eq!(t.lateral_n_per_m.norm(), 0.0);
    }
    Ok(())
}

/// The creep coefficient's growth with the load, `f₂₂ ∝ N^{2/3}`, is the Hertz patch's: a law
/// built at another preload gives the value the scaling predicts.
#[test]
fn creep_coefficient_scales_as_the_hertz_patch() -> Result<()> {
    let hertz = presets::hertz();
    let at_100 = creep();
    for n in [10e3, 50e3, 200e3] {
        let direct = KalkerCreep::new(&hertz, n, G_PA)?;
        let p = direct.patch();
        let c22 =
            KalkerCoefficients::for_semi_axes(p.semi_axis_rolling_m(), p.semi_axis_lateral_m())?
                .c22;
        let f22 = G_PA * p.semi_axis_rolling_m() * p.semi_axis_lateral_m() * c22;
        assert!((direct.creep_coefficient_n(n) - f22).abs() < 1e-9 * f22);
        assert!(
            (at_100.creep_coefficient_n(n) / f22 - 1.0).abs() < 1e-9,
            "{n} N"
        );
    }
    assert_eq!(at_100.creep_coefficient_n(0.0), 0.0);
    assert_eq!(at_100.creep_coefficient_n(f64::NAN), 0.0);
    Ok(())
}

/// The rail and wheel matrices are symmetric and passive (`Im A` negative semi-definite) on a
/// grid from 1 Hz to 20 kHz, at offsets across the rail head.
#[test]
fn matrices_are_symmetric_and_passive_on_a_grid() -> Result<()> {
    let wheel = CoupledWheel::synthetic_freight();
    for e in [-0.03, 0.0, 0.015, 0.03] {
        let track = LateralTrack::standard().with_contact_offset_m(e)?;
        for i in 0..=120 {
            let f = 10f64.powf(i as f64 / 120.0 * 4.3);
            for a in [
                track.receptance_matrix(hz(f)),
                wheel.receptance_matrix(hz(f)),
            ] {
                assert!((a[(0, 1)] - a[(1, 0)]).norm() <= 1e-15 * a.norm());
                let (p, q, r) = (a[(0, 0)].im, a[(0, 1)].im, a[(1, 1)].im);
                // a real symmetric 2 × 2 is negative semi-definite iff its trace ≤ 0 and det ≥ 0
                assert!(
                    p + r <= 0.0 && p * r - q * q >= -1e-12 * (p * r).abs(),
                    "{e} m, {f} Hz"
                );
            }
        }
    }
    Ok(())
}

/// The time domain with a linear contact spring and a sinusoidal roughness reproduces the
/// frequency-domain 2 × 2 coupling of the same (fitted) receptances, vertically and laterally.
#[test]
fn time_domain_matches_the_matrix_coupling() -> Result<()> {
    let hertz = presets::hertz();
    // the linear law at any creepage: the frequency domain's
    let creep = creep().without_saturation();
    let track = fitted(0.01);
    let v = 100.0 / 3.6;
    let modes = [
        CoupledMode::new(600.0, 2e-2, 0.02, 0.08)?,
        CoupledMode::new(1500.0, 1e-2, 0.06, 0.02)?,
    ];
    for wheel in [
        CoupledWheel::rigid(600.0, 600.0)?,
        CoupledWheel::rigid(600.0, 900.0)?.with_modes(&modes)?,
    ] {
        let solver =
            LateralSolver::new(wheel.clone(), track.clone(), hertz.linearised(W)?, creep, v)?;
        let lin = LateralCoupling::new(&wheel, &track, &hertz, &creep, v)?;
        let fs = 51_200.0;
        for f in [160.0, 1000.0] {
            let r0 = 1e-7;
            let settings = RunSettings::builder()
                .preload_n(W)
                .sample_rate_hz(fs)
                .duration_s(0.1)
                .settle_s(0.4)
                .build()?;
            let run = solver.run(&Sinusoid::new(r0, f)?, &settings)?;
            let t0 = run.start_time_s();
            let fz = amplitude(run.force_n(), fs, t0, f);
            let fy = amplitude(run.lateral_force_n().unwrap(), fs, t0, f);
            let t = lin.transfer(hz(f))?;
            // r0 sin ωt has the complex amplitude −i r0
            let r = Complex64::new(0.0, -r0);
            let (ez, ey) = (t.vertical_n_per_m * r, t.lateral_n_per_m * r);
            assert!((fz - ez).norm() < 1e-5 * ez.norm(), "{f} Hz: {fz} vs {ez}");
            assert!((fy - ey).norm() < 1e-5 * ey.norm(), "{f} Hz: {fy} vs {ey}");
        }
    }
    Ok(())
}

/// Without the creep force the time-domain model is the crate's vertical interaction: on a
/// centred contact it reproduces `InteractionSolver` with the same fitted vertical track.
#[test]
fn uncoupled_time_domain_is_the_vertical_solver() -> Result<()> {
    let hertz = presets::hertz();
    let track = fitted(0.0);
    let exc = Sinusoid::new(2e-6, 700.0)?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(51_200.0)
        .duration_s(0.05)
        .build()?;
    let lateral = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        track.clone(),
        hertz,
        creep(),
        30.0,
    )?
    .without_lateral_coupling()
    .run(&exc, &settings)?;
    let vertical = InteractionSolver::new(
        RigidWheel::new(600.0)?,
        track.vertical().clone(),
        hertz,
        wheelrail::integrate::Rk4::default(),
    )
    .run(&exc, &settings)?;
    let worst = lateral
        .force_n()
        .iter()
        .zip(vertical.force_n())
        .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
    assert!(worst < 1e-6 * W, "{worst} N");
    assert!(lateral.lateral_force_n().unwrap().iter().all(|&f| f == 0.0));
    Ok(())
}

/// The observer of a lateral run sees its vertical contact at each report, and a recorder at
/// every sample: the force and the compression the plain run records, bit for bit.
#[test]
fn the_observer_sees_the_contact() -> Result<()> {
    use std::ops::ControlFlow;
    use wheelrail::observe::{Progress, Sample, Stage};
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(20_480.0)
        .duration_s(0.12)
        .build()?;
    let solver = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        fitted(0.01),
        presets::hertz(),
        creep(),
        30.0,
    )?;
    let exc = Sinusoid::new(5e-6, 400.0)?;
    let mut seen: Vec<(u64, Vec<Sample>)> = Vec::new();
    let mut observer = |p: &Progress<'_>| {
        if p.stage() == Stage::Recording {
            seen.push((p.done(), p.contacts().to_vec()));
        }
        ControlFlow::Continue(())
    };
    let run = solver.run_observed(&exc, &settings, &mut observer)?;
    assert!(seen.len() >= 2, "{} reports", seen.len());
    for (k, contacts) in &seen {
        let k = *k as usize;
        assert_eq!(contacts.len(), 1);
        let c = contacts[0];
        assert_eq!(c.force_n, run.force_n()[k]);
        assert_eq!(c.compression_m, run.compression_m()[k]);
        assert_eq!(c.excitation_m, exc.displacement_m(c.time_s));
        let d = c.wheel_displacement_m - c.rail_displacement_m - c.excitation_m;
        assert!((c.compression_m - d).abs() <= 1e-12 * c.wheel_displacement_m.abs());
        assert!(c.force_n > 50e3 && c.rail_displacement_m > 1e-4);
    }
    // a recorder keeps the same vertical contact
    let full = solver.run_with(
        &exc,
        &settings,
        wheelrail::solver::FullRecorder::default(),
        &mut wheelrail::observe::Quiet,
    )?;
    assert_eq!(full.force_n(), run.force_n());
    assert_eq!(full.compression_m(), run.compression_m());
    let peaks = solver.run_with(
        &exc,
        &settings,
        wheelrail::solver::PeakRecorder::default(),
        &mut wheelrail::observe::Quiet,
    )?;
    assert_eq!(peaks.peak_force_n(), run.peak_force_n());
    Ok(())
}

/// Over a wheel flat the contact is lost; the creep force is exactly zero while it is, and
/// the coupled and vertical-only peaks differ by little.
#[test]
fn creep_force_vanishes_with_the_contact() -> Result<()> {
    let v = 50.0 / 3.6;
    let flat = wheelrail::defect::WheelFlat::builder()
        .depth_m(2e-3)
        .wheel_radius_m(0.46)
        .build()?;
    let pass = wheelrail::defect::Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.03)
        .duration_s(0.07)
        .spacing_m(2e-5)
        .build()?;
    let exc = flat.excitation(&pass)?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(102_400.0)
        .duration_s(0.06)
        .build()?;
    let solver = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        fitted(0.01),
        presets::hertz(),
        creep(),
        v,
    )?;
    let run = solver.run(&exc, &settings)?;
    let lost = run.force_n().iter().filter(|&&f| f <= 0.0).count();
    assert!(
        lost > 100,
        "the flat should lift the wheel ({lost} samples)"
    );
    for (fz, fy) in run.force_n().iter().zip(run.lateral_force_n().unwrap()) {
        if *fz <= 0.0 {
            assert_eq!(*fy, 0.0);
        }
    }
    let fy_peak = run
        .lateral_force_n()
        .unwrap()
        .iter()
        .fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(
        fy_peak > 1e3,
        "the offset contact makes a lateral force ({fy_peak} N)"
    );
    let alone = solver.without_lateral_coupling().run(&exc, &settings)?;
    let peak = |x: &[f64]| x.iter().fold(0.0f64, |a, &b| a.max(b));
    let (a, b) = (peak(run.force_n()), peak(alone.force_n()));
    assert!((a / b - 1.0).abs() < 0.05, "{a} vs {b}");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]
    /// At small roughness the Hertz contact with its load-following creep law agrees with the
    /// linear 2 × 2 coupling.
    #[test]
    fn hertz_at_small_roughness_is_linear(f in 100.0f64..2500.0, e_mm in -20.0f64..20.0) {
        let hertz = presets::hertz();
        let creep = creep();
        let track = fitted(e_mm * 1e-3);
        let wheel = CoupledWheel::rigid(600.0, 600.0).unwrap();
        let v = 80.0 / 3.6;
        let fs = 51_200.0;
        let dur = (0.05 * f).round() / f;
        let settings = RunSettings::builder().preload_n(W).sample_rate_hz(fs).duration_s(dur).settle_s(0.3).build().unwrap();
        let r0 = 2e-8;
        let run = LateralSolver::new(wheel.clone(), track.clone(), hertz, creep, v).unwrap()
            .run(&Sinusoid::new(r0, f).unwrap(), &settings).unwrap();
        let t = LateralCoupling::new(&wheel, &track, &hertz, &creep, v).unwrap().transfer(hz(f)).unwrap();
        let r = Complex64::new(0.0, -r0);
        let fz = amplitude(run.force_n(), fs, run.start_time_s(), f);
        let ez = t.vertical_n_per_m * r;
        prop_assert!((fz - ez).norm() < 2e-3 * ez.norm(), "{} vs {}", fz, ez);
        if e_mm.abs() > 1.0 {
            let fy = amplitude(run.lateral_force_n().unwrap(), fs, run.start_time_s(), f);
            let ey = t.lateral_n_per_m * r;
            prop_assert!((fy - ey).norm() < 2e-3 * ey.norm(), "{} vs {}", fy, ey);
        }
    }
}

/// Bad input is a typed error naming the parameter.
#[test]
fn hostile_input_is_refused() -> Result<()> {
    let name = |e: wheelrail::Error| e.parameter().map(str::to_string).unwrap_or_default();
    assert_eq!(
        name(CoupledWheel::rigid(f64::NAN, 600.0).unwrap_err()),
        "vertical_mass_kg"
    );
    assert_eq!(
        name(CoupledWheel::rigid(600.0, 0.0).unwrap_err()),
        "lateral_mass_kg"
    );
    assert!(CoupledMode::new(1000.0, 0.01, 0.0, 0.0).is_err());
    assert_eq!(
        name(CoupledMode::new(1000.0, -0.1, 0.1, 0.0).unwrap_err()),
        "damping_ratio"
    );
    assert_eq!(
        name(CoupledMode::new(f64::INFINITY, 0.1, 0.1, 0.0).unwrap_err()),
        "frequency_hz"
    );
    assert_eq!(
        name(
            LateralTrack::standard()
                .with_contact_offset_m(f64::NAN)
                .unwrap_err()
        ),
        "contact_offset_m"
    );
    assert_eq!(
        name(
            LateralTrack::standard()
                .with_contact_offset_m(0.5)
                .unwrap_err()
        ),
        "contact_offset_m"
    );
    assert_eq!(
        name(
            TorsionTrack::builder()
                .torsion_constant_m4(-1.0)
                .build()
                .unwrap_err()
        ),
        "torsion_constant_m4"
    );
    assert_eq!(
        name(
            TorsionTrack::builder()
                .pad_loss_factor(f64::NAN)
                .build()
                .unwrap_err()
        ),
        "pad_loss_factor"
    );
    assert_eq!(
        name(TorsionTrack::builder().spacing_m(0.0).build().unwrap_err()),
        "spacing_m"
    );
    let hertz = presets::hertz();
    assert_eq!(
        name(KalkerCreep::new(&hertz, 100e3, -1.0).unwrap_err()),
        "shear_modulus_pa"
    );
    assert_eq!(
        name(KalkerCreep::new(&hertz, 0.0, G_PA).unwrap_err()),
        "preload_n"
    );
    // a Hertz law without geometry has no patch
    assert!(KalkerCreep::new(&wheelrail::contact::Hertz::new(9.4e10)?, W, G_PA).is_err());
    let creep = creep();
    assert_eq!(
        name(creep.receptance(0.0, 30.0).unwrap_err()),
        "omega_rad_per_s"
    );
    assert_eq!(
        name(creep.receptance(100.0, f64::NAN).unwrap_err()),
        "speed_m_per_s"
    );
    let wheel = CoupledWheel::rigid(600.0, 600.0)?;
    let track = LateralTrack::standard();
    assert_eq!(
        name(LateralCoupling::new(&wheel, &track, &hertz, &creep, 0.0).unwrap_err()),
        "speed_m_per_s"
    );
    let c = LateralCoupling::new(&wheel, &track, &hertz, &creep, 30.0)?;
    for w in [f64::NAN, -1.0, 1e-300, 1e300] {
        assert_eq!(name(c.transfer(w).unwrap_err()), "omega_rad_per_s", "{w}");
    }
    assert_eq!(
        name(KalkerCreep::new(&hertz, 1e12, G_PA).unwrap_err()),
        "preload_n"
    );
    let solver = LateralSolver::new(wheel.clone(), fitted(0.01), hertz, creep, 30.0)?;
    // a preload other than the creep law's
    let s50 = RunSettings::builder()
        .preload_n(50e3)
        .sample_rate_hz(51_200.0)
        .duration_s(0.01)
        .build()?;
    assert_eq!(
        name(
            solver
                .run(&wheelrail::excitation::Smooth, &s50)
                .unwrap_err()
        ),
        "preload_n"
    );
    // a non-finite excitation
    struct Bad;
    impl Excitation for Bad {
        fn displacement_m(&self, t: f64) -> f64 {
            if t > 1e-3 {
                f64::NAN
            } else {
                0.0
            }
        }
    }
    let s = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(51_200.0)
        .duration_s(0.01)
        .build()?;
    assert!(solver.run(&Bad, &s).is_err());
    // an absurdly light wheel: the error names the sample rate and says what to look for
    let light = LateralSolver::new(
        CoupledWheel::rigid(1e-9, 1e-9)?,
        fitted(0.01),
        hertz,
        creep,
        30.0,
    )?;
    let e = light.run(&wheelrail::excitation::Smooth, &s).unwrap_err();
    assert_eq!(e.parameter(), Some("sample_rate_hz"), "{e}");
    assert!(e.to_string().contains("unphysically"), "{e}");
    let e = InteractionSolver::new(
        RigidWheel::new(1e-9)?,
        presets::standard_track_fit(),
        hertz,
        wheelrail::integrate::Rk4::default(),
    )
    .run(&wheelrail::excitation::Smooth, &s)
    .unwrap_err();
    assert_eq!(e.parameter(), Some("sample_rate_hz"), "{e}");
    // too many modes
    let mode = CoupledMode::new(1000.0, 0.01, 0.1, 0.1)?;
    assert!(wheel.clone().with_modes(&vec![mode; 200]).is_err());
    // a smooth run stays at rest
    let run = solver.run(&wheelrail::excitation::Smooth, &s)?;
    assert!(run.force_n().iter().all(|f| (f - W).abs() < 1e-6 * W));
    assert!(run
        .lateral_force_n()
        .unwrap()
        .iter()
        .all(|f| f.abs() < 1e-6));
    assert!(hertz.static_compression(W).is_ok());
    Ok(())
}

/// The adaptive Dormand–Prince integrator and RK4 give the same run (Hertz, saturating creep,
/// an offset contact over a sinusoid large enough to load the creep law non-linearly).
#[test]
fn dormand_prince_agrees_with_rk4() -> Result<()> {
    let solver = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        fitted(0.015),
        presets::hertz(),
        creep(),
        20.0,
    )?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(25_600.0)
        .duration_s(0.04)
        .build()?;
    let exc = Sinusoid::new(2e-5, 300.0)?;
    let a = solver.run(&exc, &settings)?;
    let b = solver
        .clone()
        .with_integrator(wheelrail::integrate::DormandPrince::default())
        .run(&exc, &settings)?;
    let diff = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
    };
    assert!(diff(a.force_n(), b.force_n()) < 1e-4 * W);
    let fy = a
        .lateral_force_n()
        .unwrap()
        .iter()
        .fold(0.0f64, |m, y| m.max(y.abs()));
    assert!(fy > 100.0, "{fy}");
    assert!(diff(a.lateral_force_n().unwrap(), b.lateral_force_n().unwrap()) < 1e-3 * fy);
    Ok(())
}
