//! The rail on discrete supports: the modal moving-load rail against the Floquet receptance of
//! the same track, its time domain against eq. 3, and the parametric excitation of a wheel
//! rolling over the sleepers of a smooth rail.

use num_complex::Complex64;
use std::f64::consts::PI;
use wheelrail::contact::ContactLaw;
use wheelrail::excitation::{Sinusoid, Smooth};
use wheelrail::integrate::{Exponential, Rk4};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::system::Receptance;
use wheelrail::track::{
    BeamTheory, DiscreteTrack, Foundation, FoundationSpec, MovingLoadRail, Rail, SupportLayer,
    TrackModel,
};
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, Result};

/// The standard supports with viscous layers (the loss factors matched at 500 Hz), so that the
/// modal rail and the Floquet model have exactly the same support damping.
fn viscous_supports(pad_n_per_m: f64) -> Foundation {
    let c = |k: f64, eta: f64| eta * k / (2.0 * PI * 500.0);
    Foundation::new(FoundationSpec::TwoLayer {
        pad: SupportLayer::viscous(pad_n_per_m, c(pad_n_per_m, 0.25)).unwrap(),
        sleeper_mass_kg: 162.0,
        ballast: SupportLayer::viscous(5e7, c(5e7, 1.0)).unwrap(),
        spacing_m: 0.6,
    })
    .unwrap()
}

fn db(a: Complex64, b: Complex64) -> f64 {
    20.0 * (a.norm() / b.norm()).log10()
}

/// The amplitude of the line at `f` in a force record, N (Hann window, mean removed).
fn line_n(force: &[f64], fs: f64, f: f64) -> f64 {
    let n = force.len() as f64;
    let mean = force.iter().sum::<f64>() / n;
    let (mut s, mut wsum) = (Complex64::new(0.0, 0.0), 0.0);
    for (i, x) in force.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * PI * i as f64 / n).cos();
        wsum += w;
        s += w * (x - mean) * Complex64::cis(-2.0 * PI * f * i as f64 / fs);
    }
    2.0 * s.norm() / wsum
}

/// The modal finite rail (36 m, modes to 5 kHz, with the residual compliance of the rest) held
/// at one position is the Floquet model of the infinite rail on the same supports: within
/// 0.1 dB below 150 Hz, 0.5 dB to 1 kHz and 1.5 dB to 3 kHz, over a sleeper and mid-span (the
/// difference grows with frequency: the residual of the cut modes is quasi-static, the rail's
/// damping is modal instead of hysteretic, and the ends reflect what has not decayed); more
/// modes bring it closer.
#[test]
fn modal_rail_matches_the_floquet_receptance() -> Result<()> {
    let supports = viscous_supports(3.5e8);
    let floquet = DiscreteTrack::new(Rail::uic60(), supports, BeamTheory::EulerBernoulli)?;
    let modal = MovingLoadRail::builder().foundation(supports).build()?;
    let coarse = MovingLoadRail::builder()
        .foundation(supports)
        .max_frequency_hz(3000.0)
        .build()?;
    let centre = modal.contact_position_m(0.0);
    for f in [
        0.0, 20.0, 60.0, 100.0, 150.0, 300.0, 550.0, 1000.0, 1422.0, 2000.0, 3000.0,
    ] {
        let w = 2.0 * PI * f;
        for x in [0.0, 0.3] {
            let e = db(
                modal.receptance_at_position(w, centre + x)?,
                floquet.receptance_at(w, x)?,
            );
            // the residual compliance of the modes above the cut-off is quasi-static: exact
            // well below the cut-off, less so towards it
            let tol = if f <= 150.0 {
                0.1
            } else if f <= 1000.0 {
                0.5
            } else {
                1.5
            };
            assert!(e.abs() < tol, "{f} Hz at {x} m: {e:+.2} dB");
        }
    }
    let w = 2.0 * PI * 2000.0;
    let exact = floquet.receptance_at(w, 0.0)?;
    let (fine, rough) = (
        db(modal.receptance_at_position(w, centre)?, exact).abs(),
        db(coarse.receptance_at_position(w, centre)?, exact).abs(),
    );
    assert!(fine < rough, "{fine} vs {rough}");
    Ok(())
}

/// What drives the parametric excitation is how the receptance varies along a bay; the
/// modes above the cut-off carry much of that variation, which the model keeps as a residual
/// compliance: the static deflection under 100 kN over a sleeper and mid-span, and their
/// difference (8.65 µm), match the Floquet model within 1 % of the difference for cut-offs of
/// 1.5 and 5 kHz alike.
#[test]
fn along_bay_variation_is_kept_by_the_residual_compliance() -> Result<()> {
    let supports = viscous_supports(3.5e8);
    let floquet = DiscreteTrack::new(Rail::uic60(), supports, BeamTheory::EulerBernoulli)?;
    let exact = |x: f64| floquet.receptance_at(0.0, x).map(|a| a.re * 1e5);
    let exact_variation = exact(0.3)? - exact(0.0)?;
    for f_max in [1500.0, 5000.0] {
        let rail = MovingLoadRail::builder()
            .foundation(supports)
            .max_frequency_hz(f_max)
            .build()?;
        let mid = rail.middle_support_m();
        let modal = |x: f64| {
            rail.receptance_at_position(0.0, mid + x)
                .map(|a| a.re * 1e5)
        };
        let variation = modal(0.3)? - modal(0.0)?;
        assert!(
            (variation / exact_variation - 1.0).abs() < 0.01,
            "{f_max} Hz: {variation:e} m vs {exact_variation:e} m"
        );
        for x in [0.0, 0.15, 0.3] {
            assert!((modal(x)? / exact(x)? - 1.0).abs() < 1e-3);
        }
    }
    Ok(())
}

/// The conformance kit's track contract (realisation = receptance, passivity, static state), and
/// the time-varying calls agree with the fixed ones at t = 0.
#[cfg(feature = "testing")]
#[test]
fn moving_rail_passes_the_track_contract() -> Result<()> {
    use wheelrail::system::StateSpaceModel;
    let rail = MovingLoadRail::builder()
        .max_frequency_hz(1500.0)
        .bays(30)
        .speed_m_per_s(30.0)
        .build()?;
    wheelrail::testing::check_track_model(&rail).map_err(|f| wheelrail::Error::InvalidInput {
        name: "track".into(),
        reason: f.to_string(),
    })?;
    let n = rail.state_dim();
    let z: Vec<f64> = (0..n).map(|i| ((i * 5 + 1) % 7) as f64 * 1e-6).collect();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    rail.derivative(&z, 1e4, &mut a);
    rail.derivative_at(0.0, &z, 1e4, &mut b);
    assert_eq!(a, b);
    assert_eq!(rail.output(&z), rail.output_at(0.0, &z));
    // a tenth of a second later the contact is 3 m on: another receptance
    rail.derivative_at(0.1, &z, 1e4, &mut b);
    assert_ne!(a, b);
    Ok(())
}

/// At zero speed the moving-load rail is time-invariant: with a linear contact and a sinusoid the
/// time-domain force equals eq. 3 with the rail's own receptance.
#[test]
fn stationary_contact_obeys_eq3() -> Result<()> {
    let rail = MovingLoadRail::builder().max_frequency_hz(2500.0).build()?;
    let lin = presets::hertz().linearised(100e3)?;
    let wheel = RigidWheel::default();
    let solver = InteractionSolver::new(wheel, rail.clone(), lin, Rk4::default());
    let fs = 20_480.0;
    for f in [100.0, 640.0] {
        let st = RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(fs)
            .duration_s(0.1)
            .settle_s(0.2)
            .build()?;
        let run = solver.run(&Sinusoid::new(1e-6, f)?, &st)?;
        let w = 2.0 * PI * f;
        let eq3 = 1e-6
            / (wheel.receptance(w)
                + rail.receptance(w)
                + Complex64::new(lin.receptance_m_per_n(), 0.0))
            .norm();
        let amp = line_n(run.force_n(), fs, f);
        assert!(
            (amp / eq3 - 1.0).abs() < 1e-3,
            "{f} Hz: {amp} N vs eq. 3 {eq3} N"
        );
    }
    Ok(())
}

/// A rigid wheel rolling at 120 km/h over the sleepers of a smooth rail: the force has a line at
/// the sleeper-passing frequency V/d (55.6 Hz) and one at its second harmonic, each far above
/// the spectrum between them; stiffer pads vary the receptance more along the bay and raise the
/// line. Nothing of the kind at zero speed.
#[test]
fn sleeper_passing_excites_lines_at_v_over_d() -> Result<()> {
    let v = 120.0 / 3.6;
    let fs = 10_240.0;
    let run = |pad: f64, speed: f64| -> Result<(Vec<f64>, f64)> {
        let rail = MovingLoadRail::builder()
            .foundation(viscous_supports(pad))
            .max_frequency_hz(2500.0)
            .speed_m_per_s(speed)
            .build()?;
        let t = if speed > 0.0 {
            rail.valid_until_s() * 0.99
        } else {
            0.3
        };
        let solver = InteractionSolver::new(
            RigidWheel::default(),
            rail.clone(),
            presets::hertz(),
            Rk4::default(),
        );
        let st = RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(fs)
            .duration_s(0.75 * t)
            .settle_s(0.25 * t)
            .build()?;
        Ok((
            solver.run(&Smooth, &st)?.force_n().to_vec(),
            rail.sleeper_passing_frequency_hz(),
        ))
    };
    let (f, fp) = run(3.5e8, v)?;
    assert!((fp - v / 0.6).abs() < 1e-12);
    let (l1, l2, between) = (
        line_n(&f, fs, fp),
        line_n(&f, fs, 2.0 * fp),
        line_n(&f, fs, 1.5 * fp),
    );
    assert!(
        l1 > 100.0 * between && l2 > 2.0 * between,
        "{l1} {l2} {between}"
    );
    let (soft, _) = run(1.2e8, v)?;
    assert!(line_n(&soft, fs, fp) < 0.7 * l1);
    let (still, _) = run(3.5e8, 0.0)?;
    assert!(still.iter().all(|x| (x - 100e3).abs() < 1e-6 * 100e3));
    Ok(())
}

/// The moving contact must stay away from the rail's ends, and an integrator that needs one
/// linear structure for the whole run refuses a time-varying track.
#[test]
fn refusals() -> Result<()> {
    let rail = MovingLoadRail::builder()
        .max_frequency_hz(1000.0)
        .speed_m_per_s(40.0)
        .build()?;
    let st = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(5120.0)
        .duration_s(rail.valid_until_s() * 1.1)
        .build()?;
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        rail.clone(),
        presets::hertz(),
        Rk4::default(),
    );
    let e = solver.run(&Smooth, &st).unwrap_err();
    assert!(e.to_string().contains("duration_s"), "{e}");
    let short = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(5120.0)
        .duration_s(0.01)
        .build()?;
    let e = solver
        .with_integrator(Exponential::default())
        .run(&Smooth, &short)
        .unwrap_err();
    assert!(e.to_string().contains("time-varying"), "{e}");
    // bad parameters name themselves
    for (b, name) in [
        (MovingLoadRail::builder().bays(2), "bays"),
        (
            MovingLoadRail::builder().speed_m_per_s(f64::NAN),
            "speed_m_per_s",
        ),
        (MovingLoadRail::builder().start_m(100.0), "start_m"),
        (
            MovingLoadRail::builder().max_frequency_hz(1e5),
            "max_frequency_hz",
        ),
        (
            MovingLoadRail::builder().max_frequency_hz(11.0).bays(4),
            "max_frequency_hz",
        ),
    ] {
        let e = b.build().unwrap_err();
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
    Ok(())
}

/// Called by hand at a NaN time or long after the run the track holds, the moving-load rail's
/// trait methods keep the contact on the rail instead of returning NaN.
#[test]
fn moving_load_rail_trait_methods_stay_on_the_rail() -> Result<()> {
    use wheelrail::track::{MovingLoadRail, TrackModel};
    let rail = MovingLoadRail::builder()
        .bays(20)
        .max_frequency_hz(1000.0)
        .speed_m_per_s(30.0)
        .build()?;
    let n = wheelrail::system::StateSpaceModel::state_dim(&rail);
    let mut z = vec![0.0; n];
    rail.static_state(1e5, &mut z);
    let mut dz = vec![0.0; n];
    for t in [f64::NAN, -1e9, 1e9, f64::INFINITY] {
        assert!(rail.output_at(t, &z).is_finite(), "{t}");
        assert!(rail.contact_compliance_at(t).is_finite(), "{t}");
        rail.derivative_at(t, &z, 1e5, &mut dz);
        assert!(dz.iter().all(|v| v.is_finite()), "{t}");
    }
    Ok(())
}
