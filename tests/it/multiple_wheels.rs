//! Several wheels on one rail in the linear model (`linear::WheelSet`): its limits and the
//! rail transfer receptances it is built on.

use num_complex::Complex64;
use std::f64::consts::PI;
use wheelrail::linear::{LinearCoupling, WheelSet};
use wheelrail::system::Receptance;
use wheelrail::track::{DiscreteTrack, EulerBernoulliTrack, TimoshenkoTrack, TransferReceptance};
use wheelrail::wheel::RigidWheel;
use wheelrail::Result;

const K_H: f64 = 1.4e9;

fn hz(f: f64) -> f64 {
    2.0 * PI * f
}

/// One wheel is eq. 3; two wheels 300 m apart (the waves between them decayed by more than
/// 200 dB) are two single wheels.
#[test]
fn one_wheel_and_far_apart_wheels_are_eq3() -> Result<()> {
    let (wheel, track) = (RigidWheel::default(), TimoshenkoTrack::standard());
    let single = LinearCoupling::new(&wheel, &track, K_H)?;
    let one = WheelSet::new(&wheel, &track, K_H, vec![3.0])?;
    let far = WheelSet::new(&wheel, &track, K_H, vec![0.0, 300.0])?;
    for f in [100.0, 500.0, 1000.0, 3000.0] {
        let w = hz(f);
        let expect = single.transfer(w)?.force_n_per_m;
        let a = one.forces(w, &[Complex64::new(1.0, 0.0)])?[0];
        assert!(
            (a - expect).norm() < 1e-12 * expect.norm(),
            "{f} Hz: {a} vs {expect}"
        );
        let b = far.forces(w, &[Complex64::new(1.0, 0.0), Complex64::new(0.0, 1.0)])?;
        assert!(
            (b[0] - expect).norm() < 1e-6 * expect.norm(),
            "{f} Hz: {}",
            b[0]
        );
        assert!((b[1] - Complex64::i() * expect).norm() < 1e-6 * expect.norm());
        let e = far.effective_rail_receptance(w, 1)?;
        assert!((e - track.receptance(w)).norm() < 1e-6 * e.norm());
    }
    Ok(())
}

/// The rail under a wheel of a pair sees the other wheel through the waves between them: the
/// effective receptance fluctuates about the single-wheel one, the more the closer the wheels
/// (less decay between them), and is the same under either wheel of a symmetric pair.
#[test]
fn receptance_fluctuations_fall_with_spacing() -> Result<()> {
    let (wheel, track) = (RigidWheel::default(), TimoshenkoTrack::standard());
    let fluctuation = |spacing: f64| -> Result<f64> {
        let set = WheelSet::new(&wheel, &track, K_H, vec![0.0, spacing])?;
        let mut worst = 0.0f64;
        for i in 0..=60 {
            let w = hz(500.0 * 6f64.powf(i as f64 / 60.0));
            let (a, b) = (
                set.effective_rail_receptance(w, 0)?,
                set.effective_rail_receptance(w, 1)?,
            );
            assert!((a - b).norm() < 1e-9 * a.norm());
            worst = worst.max((20.0 * (a.norm() / track.receptance(w).norm()).log10()).abs());
        }
        Ok(worst)
    };
    let (near, mid, far) = (fluctuation(2.5)?, fluctuation(10.0)?, fluctuation(40.0)?);
    assert!(near > mid && mid > far && near > 0.3, "{near} {mid} {far}");
    Ok(())
}

/// The Euler–Bernoulli transfer receptance against its wavenumber integral
/// `α(x) = (1/π) ∫₀^∞ cos(κx) / (EIκ⁴ − mω² + s(ω)) dκ` (trapezoid on a fine grid; the tail
/// beyond 300 rad/m, at most `1/(3π EI κ³)`, is below 1e-6 of the point receptance).
#[test]
fn euler_bernoulli_transfer_receptance_is_its_wavenumber_integral() {
    let t = EulerBernoulliTrack::standard();
    let rail = wheelrail::track::Rail::uic60();
    let foundation = wheelrail::track::Foundation::standard_ballasted();
    let ei = Complex64::new(1.0, rail.loss_factor())
        * rail.youngs_modulus_pa()
        * rail.second_moment_m4();
    for f in [80.0, 400.0, 1500.0] {
        let w = hz(f);
        let s = foundation.stiffness_per_m(w);
        for x in [0.0, 0.7, 3.0] {
            let (n, kmax) = (6_000_000, 300.0);
            let h = kmax / n as f64;
            let mut sum = Complex64::new(0.0, 0.0);
            for j in 0..=n {
                let k = j as f64 * h;
                let v = (k * x).cos() / (ei * k.powi(4) - rail.mass_per_m() * w * w + s);
                sum += if j == 0 || j == n { 0.5 * v } else { v };
            }
            let integral = sum * h / PI;
            let a = t.transfer_receptance(w, x);
            assert!(
                (a - integral).norm() < 1e-5 * t.receptance(w).norm(),
                "{f} Hz, {x} m: {a} vs {integral}"
            );
        }
    }
}

/// The wheel set works on every track with transfer receptances, and refuses bad input with
/// the parameter's name.
#[test]
fn every_transfer_track_and_bad_input() -> Result<()> {
    let wheel = RigidWheel::default();
    let tracks: Vec<Box<dyn TransferReceptance>> = vec![
        Box::new(TimoshenkoTrack::standard()),
        Box::new(EulerBernoulliTrack::standard()),
        Box::new(DiscreteTrack::standard()),
    ];
    for t in &tracks {
        let set = WheelSet::new(&wheel, t.as_ref(), K_H, vec![0.0, 2.5, 7.5, 10.0])?;
        let f = set.forces_for_rail_roughness(hz(800.0), 100.0 / 3.6)?;
        assert!(f
            .iter()
            .all(|v| v.re.is_finite() && v.im.is_finite() && v.norm() > 0.0));
        // reciprocity of the rail matrix
        let m = set.matrices(hz(800.0))?;
        assert!((m.rail_matrix()[(0, 3)] - m.rail_matrix()[(3, 0)]).norm() == 0.0);
    }
    let t = TimoshenkoTrack::standard();
    for (positions, name) in [
        (vec![], "positions_m"),
        (vec![0.0, f64::NAN], "positions_m[1]"),
        (vec![0.0, 0.0004], "positions_m[1]"),
        ((0..17).map(|i| i as f64).collect(), "positions_m"),
    ] {
        let e = WheelSet::new(&wheel, &t, K_H, positions).unwrap_err();
        assert!(e.to_string().contains(name), "{name}: {e}");
    }
    assert!(WheelSet::new(&wheel, &t, f64::INFINITY, vec![0.0]).is_err());
    let set = WheelSet::new(&wheel, &t, K_H, vec![0.0, 2.5])?;
    assert!(set.effective_rail_receptance(1.0, 2).is_err());
    assert!(set.forces_for_rail_roughness(1.0, 0.0).is_err());
    assert!(set.forces(1.0, &[Complex64::new(1.0, 0.0)]).is_err());
    Ok(())
}

mod time_domain {
    use super::*;
    use proptest::prelude::*;
    use wheelrail::contact::ContactLaw;
    use wheelrail::excitation::{Excitation, Sinusoid, Smooth};
    use wheelrail::integrate::Rk4;
    use wheelrail::presets;
    use wheelrail::solver::{InteractionSolver, RunSettings, WheelSetSolver};
    use wheelrail::track::MovingLoadRail;

    /// The complex amplitude of the line at `f` (least squares on cos and sin), N.
    fn phasor(force: &[f64], fs: f64, f: f64, t0: f64, mean: f64) -> Complex64 {
        let w = 2.0 * PI * f;
        let (mut c, mut s, mut cc, mut ss, mut cs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, x) in force.iter().enumerate() {
            let t = t0 + i as f64 / fs;
            let (co, si) = ((w * t).cos(), (w * t).sin());
            c += (x - mean) * co;
            s += (x - mean) * si;
            cc += co * co;
            ss += si * si;
            cs += co * si;
        }
        let det = cc * ss - cs * cs;
        let (a, b) = ((c * ss - s * cs) / det, (s * cc - c * cs) / det);
        // x = a cos + b sin = Re[(a − i b) e^{iωt}]
        Complex64::new(a, -b)
    }

    fn rail(speed: f64) -> MovingLoadRail {
        MovingLoadRail::builder()
            .max_frequency_hz(2000.0)
            .bays(40)
            .speed_m_per_s(speed)
            .build()
            .unwrap()
    }

    fn settings(fs: f64, dur: f64, settle: f64) -> RunSettings {
        RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(fs)
            .duration_s(dur)
            .settle_s(settle)
            .build()
            .unwrap()
    }

    /// One wheel in the wheel-set solver is the single-wheel solver on the same rail.
    #[test]
    fn one_wheel_is_the_single_wheel_solver() -> Result<()> {
        let r = rail(25.0);
        let st = settings(10_240.0, 0.05, 0.02);
        let sine = Sinusoid::new(2e-6, 300.0)?;
        let set = WheelSetSolver::new(
            RigidWheel::default(),
            r.clone(),
            presets::hertz(),
            Rk4::default(),
            vec![0.0],
        )?
        .run(&[&sine as &dyn Excitation], &st)?;
        let single =
            InteractionSolver::new(RigidWheel::default(), r, presets::hertz(), Rk4::default())
                .run(&sine, &st)?;
        for (a, b) in set[0].force_n().iter().zip(single.force_n()) {
            assert!((a - b).abs() < 1e-9 * 100e3, "{a} vs {b}");
        }
        Ok(())
    }

    /// Two wheels at rest 2.5 m apart on a linear contact, each on its own sinusoidal roughness
    /// (the second with a phase lag): the time-domain forces are the matrix eq. 3 of
    /// `WheelSet` with the rail's own transfer receptances.
    fn linear_agreement(
        f: f64,
        spacing: f64,
        phase: f64,
        amplitude: f64,
        linear: bool,
    ) -> Result<(f64, Vec<Complex64>)> {
        let r = rail(0.0);
        let hertz = presets::hertz();
        let k = hertz.linearised(100e3)?.stiffness_n_per_m();
        let wheel = RigidWheel::default();
        let fs = 20_480.0;
        let (dur, settle) = (0.1, 0.25);
        let (r1, r2) = (
            Sinusoid::new(amplitude, f)?,
            Sinusoid::new(amplitude, f)?.with_phase_rad(phase)?,
        );
        let ex: [&dyn Excitation; 2] = [&r1, &r2];
        let offsets = vec![0.0, -spacing];
        let run = if linear {
            WheelSetSolver::new(
                wheel,
                r.clone(),
                hertz.linearised(100e3)?,
                Rk4::default(),
                offsets.clone(),
            )?
            .run(&ex, &settings(fs, dur, settle))?
        } else {
            WheelSetSolver::new(wheel, r.clone(), hertz, Rk4::default(), offsets.clone())?
                .run(&ex, &settings(fs, dur, settle))?
        };
        let set = WheelSet::new(&wheel, &r, k, offsets)?;
        // r = A sin(ωt + φ) = Re[−i A e^{iφ} e^{iωt}]
        let rough = [
            Complex64::new(0.0, -amplitude),
            Complex64::new(0.0, -amplitude) * Complex64::cis(phase),
        ];
        let expect = set.forces(2.0 * PI * f, &rough)?;
        let mut worst = 0.0f64;
        let mut got = Vec::new();
        for (i, e) in expect.iter().enumerate() {
            let mean = run[i].force_n().iter().sum::<f64>() / run.recorded_samples() as f64;
            got.push(phasor(run[i].force_n(), fs, f, run.start_time_s(), mean));
            worst = worst.max((got[i] - e).norm() / e.norm());
        }
        Ok((worst, got))
    }

    #[test]
    fn two_wheels_at_rest_obey_the_matrix_eq3() -> Result<()> {
        for (f, spacing, phase) in [(150.0, 2.5, 0.0), (900.0, 2.5, 1.0), (1700.0, 1.8, -2.0)] {
            let (e, _) = linear_agreement(f, spacing, phase, 1e-6, true)?;
            assert!(e < 1e-3, "{f} Hz, {spacing} m: {e}");
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 4, ..ProptestConfig::default() })]
        /// With the Hertz contact and a roughness of 0.02 µm (a compression change of 0.04 % of
        /// the static compression) the non-linear wheel pair follows the linearised pair (the
        /// contact's tangent at the preload, the same time-domain model) within 1e-4: the
        /// multi-wheel form of the single-wheel property test. The linearised pair's agreement
        /// with the matrix eq. 3 is `two_wheels_at_rest_obey_the_matrix_eq3`.
        #[test]
        fn hertz_pair_at_small_roughness_is_linear(
            f in 100.0f64..1500.0,
            spacing in 1.5f64..4.0,
            phase in -3.0f64..3.0,
        ) {
            // the non-linear pair against the linearised pair in the time domain, the same
            // discretisation: the non-linearity alone (the time domain's own distance to the
            // matrix eq. 3, checked above, is 0.27 % at 1427 Hz and 1.5 m, where this property
            // once compared with eq. 3 directly and failed)
            let (_, hertz) = linear_agreement(f, spacing, phase, 2e-8, false).unwrap();
            let (_, linear) = linear_agreement(f, spacing, phase, 2e-8, true).unwrap();
            let e = hertz
                .iter()
                .zip(&linear)
                .map(|(h, l)| (h - l).norm() / l.norm())
                .fold(0.0f64, f64::max);
            prop_assert!(e < 1e-4, "{} Hz, {} m: {}", f, spacing, e);
        }
    }

    /// The observer of a wheel-set run sees every wheel's contact at each report: the force the
    /// run records at that sample, bit for bit, and the compression `x_w − x_r − r`.
    #[test]
    fn the_observer_sees_every_wheel() -> Result<()> {
        use std::ops::ControlFlow;
        use wheelrail::observe::{Progress, Sample, Stage};
        let solver = WheelSetSolver::new(
            RigidWheel::default(),
            rail(25.0),
            presets::hertz(),
            Rk4::default(),
            vec![0.0, -2.5],
        )?;
        let (s1, s2) = (Sinusoid::new(2e-6, 300.0)?, Sinusoid::new(3e-6, 410.0)?);
        let st = settings(10_240.0, 0.2, 0.02);
        let mut seen: Vec<(Stage, u64, Vec<Sample>)> = Vec::new();
        let mut observer = |p: &Progress<'_>| {
            seen.push((p.stage(), p.done(), p.contacts().to_vec()));
            assert_eq!(p.sample(), p.contacts().first());
            ControlFlow::Continue(())
        };
        let run = solver.run_observed(&[&s1 as &dyn Excitation, &s2], &st, &mut observer)?;
        let recorded: Vec<_> = seen
            .iter()
            .filter(|(stage, _, _)| *stage == Stage::Recording)
            .collect();
        assert!(recorded.len() >= 2, "{} reports", recorded.len());
        for (_, k, contacts) in recorded {
            assert_eq!(contacts.len(), 2);
            for (i, c) in contacts.iter().enumerate() {
                assert_eq!(
                    c.force_n,
                    run[i].force_n()[*k as usize],
                    "wheel {i}, sample {k}"
                );
                let t = run.start_time_s() + *k as f64 / 10_240.0;
                assert!((c.time_s - t).abs() <= 1e-12, "{} vs {t}", c.time_s);
                let exc = if i == 0 { &s1 } else { &s2 };
                assert_eq!(c.excitation_m, exc.displacement_m(c.time_s));
                let d = c.wheel_displacement_m - c.rail_displacement_m - c.excitation_m;
                assert!((c.compression_m - d).abs() <= 1e-12 * c.wheel_displacement_m.abs());
                // under 100 kN the wheel sits on a deflected rail
                assert!(c.rail_displacement_m > 1e-4 && c.force_n > 50e3);
            }
        }
        Ok(())
    }

    /// A wheel set's recorders, one per wheel: each wheel's full record holds the force the
    /// plain run records, bit for bit, with its compression `x_w − x_r − r`; the peak recorder
    /// gives the same peaks in constant memory; a recorder that cannot hold the run is refused.
    #[test]
    fn recorders_per_wheel() -> Result<()> {
        use wheelrail::observe::Quiet;
        use wheelrail::solver::{FullRecorder, PeakRecorder};
        let solver = WheelSetSolver::new(
            RigidWheel::default(),
            rail(25.0),
            presets::hertz(),
            Rk4::default(),
            vec![0.0, -2.5, -5.0],
        )?;
        let (s1, s2) = (Sinusoid::new(2e-6, 300.0)?, Sinusoid::new(3e-6, 410.0)?);
        let ex = [&s1 as &dyn Excitation, &s2, &s1];
        let st = settings(10_240.0, 0.1, 0.02);
        let run = solver.run(&ex, &st)?;
        let full = solver.run_with(&ex, &st, FullRecorder::default(), &mut Quiet)?;
        let peaks = solver.run_with(&ex, &st, PeakRecorder::default(), &mut Quiet)?;
        // a streaming band recorder per wheel: each wheel's bands hold its force record's
        // fluctuation (the total mean square equals the record's, by Parseval)
        let bands = wheelrail::spectrum::BandSet::new(100.0, 1000.0)?;
        let streamed = solver.run_with(
            &ex,
            &st,
            wheelrail::solver::BandRecorder::new(bands, 1024)?,
            &mut Quiet,
        )?;
        assert_eq!(streamed.contact_count(), 3);
        for (i, b) in streamed.iter().enumerate() {
            let levels = b.spectrum().levels_db();
            assert!(
                levels.iter().all(|l| l.is_finite()),
                "wheel {i}: {levels:?}"
            );
            assert_eq!(b.summary().peak_force_n(), run[i].peak_force_n());
        }
        assert_eq!((full.contact_count(), peaks.contact_count()), (3, 3));
        for (i, sim) in full.iter().enumerate() {
            assert_eq!(sim.force_n(), run[i].force_n(), "wheel {i}");
            assert_eq!(sim.len() as u64, run.recorded_samples());
            assert_eq!(peaks[i].peak_force_n(), run[i].peak_force_n());
            for k in 0..sim.len() {
                let d = sim.wheel_displacement_m()[k]
                    - sim.rail_displacement_m()[k]
                    - sim.excitation_m()[k];
                let scale = sim.wheel_displacement_m()[k].abs();
                assert!((sim.compression_m()[k] - d).abs() <= 1e-12 * scale);
            }
        }
        // the wheels see their own excitations: wheels 0 and 2 share one, 1 has another
        assert_ne!(full[0].excitation_m(), full[1].excitation_m());
        assert_eq!(full[0].excitation_m(), full[2].excitation_m());
        // a full record beyond the recorded-sample limit is refused before the run, a peak
        // recorder is not (its run is then cancelled at once)
        let long = RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(1e9)
            .duration_s(0.05)
            .build()?;
        let e = solver
            .run_with(&ex, &long, FullRecorder::default(), &mut Quiet)
            .unwrap_err();
        assert!(e.to_string().contains("streaming recorder"), "{e}");
        let mut stop = |_: &wheelrail::observe::Progress<'_>| std::ops::ControlFlow::Break(());
        let e = solver
            .run_with(&ex, &long, PeakRecorder::default(), &mut stop)
            .unwrap_err();
        assert!(matches!(e, wheelrail::Error::Cancelled { .. }), "{e}");
        Ok(())
    }

    /// A bogie rolling over the sleepers of a smooth rail: both wheels feel the sleeper-passing
    /// line V/d.
    #[test]
    fn a_rolling_bogie_sees_the_sleepers() -> Result<()> {
        let v = 120.0 / 3.6;
        let r = rail(v);
        let solver = WheelSetSolver::new(
            RigidWheel::default(),
            r.clone(),
            presets::hertz(),
            Rk4::default(),
            vec![0.0, -2.5],
        )?;
        let t = solver.valid_until_s() * 0.99;
        let fs = 5120.0;
        let run = solver.run(
            &[&Smooth as &dyn Excitation, &Smooth],
            &settings(fs, 0.75 * t, 0.25 * t),
        )?;
        let fp = r.sleeper_passing_frequency_hz();
        for i in 0..2 {
            let mean = run[i].force_n().iter().sum::<f64>() / run.recorded_samples() as f64;
            let (line, between) = (
                phasor(run[i].force_n(), fs, fp, 0.0, mean).norm(),
                phasor(run[i].force_n(), fs, 1.5 * fp, 0.0, mean).norm(),
            );
            assert!(
                line > 10.0 * between && line > 1.0,
                "wheel {i}: {line} vs {between}"
            );
        }
        // the run may not take the leading wheel into the last quarter of the rail
        assert!(solver
            .run(
                &[&Smooth as &dyn Excitation, &Smooth],
                &settings(fs, 1.1 * solver.valid_until_s(), 0.0)
            )
            .is_err());
        assert!(solver
            .run(&[&Smooth as &dyn Excitation], &settings(fs, 0.01, 0.0))
            .is_err());
        Ok(())
    }
}
