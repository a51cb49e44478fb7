//! One run protocol for every configuration: the single wheel, the wheel set and the
//! vertical–lateral contact run through one generic function ([`TimeDomainSolver`]), with the
//! same recorders and observer, and give what their own run methods give, bit for bit.

use std::ops::ControlFlow;
use wheelrail::excitation::{Excitation, Sinusoid};
use wheelrail::fit::FitOptions;
use wheelrail::integrate::{Rk4, StepStats};
use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralSolver, LateralTrack};
use wheelrail::observe::{Progress, Quiet, Sample, Stage};
use wheelrail::solver::{
    FullRecorder, InteractionSolver, PeakRecorder, Recorder, Run, RunInfo, RunSettings, Simulation,
    TimeDomainSolver, WheelSetSolver,
};
use wheelrail::track::MovingLoadRail;
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, Error, Result};

const W: f64 = 100e3;

/// A recorder that keeps what it was told before the run and how many samples it saw.
#[derive(Debug, Clone, Default)]
struct Told {
    info: Option<RunInfo>,
    samples: u64,
}

impl Recorder for Told {
    type Output = (Option<RunInfo>, u64);
    fn begin(&mut self, run: &RunInfo) -> Result<()> {
        self.info = Some(*run);
        Ok(())
    }
    fn record(&mut self, _: &Sample) {
        self.samples += 1;
    }
    fn finish(self, _: &RunInfo, _: StepStats) -> Result<(Option<RunInfo>, u64)> {
        Ok((self.info, self.samples))
    }
}

/// What any solver gives through the one protocol: the full record, the peaks, what each
/// recorder was told, and every observer report of the recording stage (every contact's
/// sample).
struct Through {
    full: Run<Simulation>,
    peaks: Run<wheelrail::solver::PeakSummary>,
    told: Run<(Option<RunInfo>, u64)>,
    seen: Vec<(u64, Vec<Sample>)>,
}

fn through<S: TimeDomainSolver>(
    solver: &S,
    excitations: &[&dyn Excitation],
    st: &RunSettings,
) -> Result<Through> {
    let mut seen = Vec::new();
    let mut observer = |p: &Progress<'_>| {
        if p.stage() == Stage::Recording {
            seen.push((p.done(), p.contacts().to_vec()));
        }
        ControlFlow::Continue(())
    };
    let full = solver.run_contacts(excitations, st, FullRecorder::default(), &mut observer)?;
    let peaks = solver.run_contacts(excitations, st, PeakRecorder::default(), &mut Quiet)?;
    let told = solver.run_contacts(excitations, st, Told::default(), &mut Quiet)?;
    Ok(Through {
        full,
        peaks,
        told,
        seen,
    })
}

/// The protocol's own promises, whatever the configuration: one output per contact, each
/// recorder told its contact, the lateral flag and the run's sample count; the peaks those of
/// the full record; every observed sample the full record's sample at that index.
fn check_protocol<S: TimeDomainSolver>(s: &S, t: &Through, lateral: bool) {
    let n = s.contacts();
    assert_eq!(t.full.contact_count(), n);
    assert_eq!(t.peaks.contact_count(), n);
    assert_eq!(t.told.contact_count(), n);
    for (i, ((info, samples), (full, peaks))) in t
        .told
        .iter()
        .zip(t.full.iter().zip(t.peaks.iter()))
        .enumerate()
    {
        let info = info.expect("every recorder is begun");
        assert_eq!((info.contact, info.contacts, info.lateral), (i, n, lateral));
        assert_eq!(*samples, info.recorded_samples);
        assert_eq!(full.len() as u64, info.recorded_samples);
        assert_eq!(full.contact(), i);
        assert_eq!(full.is_lateral(), lateral);
        assert_eq!(peaks.peak_force_n(), full.peak_force_n());
        assert_eq!(peaks.min_force_n(), full.min_force_n());
        assert_eq!(
            peaks.samples_without_contact(),
            full.samples_without_contact()
        );
        assert_eq!(full.start_time_s(), t.full.start_time_s());
    }
    assert!(t.seen.len() >= 2, "{} reports", t.seen.len());
    for (k, contacts) in &t.seen {
        let k = *k as usize;
        assert_eq!(contacts.len(), n);
        for (c, full) in contacts.iter().zip(&t.full) {
            // the sample's time is its index from the start of settling times the step, the
            // record's its start plus its index over the rate: equal to an ulp or two
            let t = full.time_s(k);
            assert!(
                (c.time_s - t).abs() <= 4.0 * f64::EPSILON * t,
                "{} vs {t}",
                c.time_s
            );
            assert_eq!(c.force_n, full.force_n()[k]);
            assert_eq!(c.compression_m, full.compression_m()[k]);
            assert_eq!(c.wheel_displacement_m, full.wheel_displacement_m()[k]);
            assert_eq!(c.rail_displacement_m, full.rail_displacement_m()[k]);
            assert_eq!(c.excitation_m, full.excitation_m()[k]);
            let lat = [c.lateral_force_n, c.wheel_lateral_m, c.rail_lateral_m];
            match (
                full.lateral_force_n(),
                full.wheel_lateral_m(),
                full.rail_lateral_m(),
            ) {
                (Some(f), Some(w), Some(r)) => assert_eq!(lat, [f[k], w[k], r[k]]),
                _ => assert_eq!(lat, [0.0; 3]),
            }
        }
    }
}

/// A rigid wheel rolling at `speed_m_per_s` on the fitted standard lateral track, its contact
/// 10 mm off the rail's centre, Hertz and Kalker's creep at 100 kN; the creep law.
fn lateral_solver(
    speed_m_per_s: f64,
) -> Result<(LateralSolver<wheelrail::contact::Hertz>, KalkerCreep)> {
    let o = FitOptions::default();
    let track = LateralTrack::standard()
        .with_contact_offset_m(0.01)?
        .fit(&o, &FitOptions::builder().order(6).build()?, &o)?
        .0;
    let creep = KalkerCreep::new(&presets::hertz(), W, 8.1e10)?;
    let solver = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        track,
        presets::hertz(),
        creep,
        speed_m_per_s,
    )?;
    Ok((solver, creep))
}

#[test]
fn every_configuration_runs_through_one_function() -> Result<()> {
    let sine = Sinusoid::new(5e-6, 400.0)?;
    let one: [&dyn Excitation; 1] = [&sine];

    // one wheel on a rational track: the fixed-size loop, bit for bit through the protocol
    let single = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let st = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(51_200.0)
        .duration_s(0.05)
        .build()?;
    let t = through(&single, &one, &st)?;
    check_protocol(&single, &t, false);
    assert_eq!(t.full[0], single.run(&sine, &st)?);

    // a wheel set: wheel i of the run is contact i
    let rail = MovingLoadRail::builder()
        .bays(40)
        .max_frequency_hz(1500.0)
        .speed_m_per_s(20.0)
        .build()?;
    let set = WheelSetSolver::new(
        RigidWheel::default(),
        rail,
        presets::hertz(),
        Rk4::default(),
        vec![0.0, -2.5, -5.0],
    )?;
    let st_set = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(5120.0)
        .duration_s(0.25)
        .build()?;
    let delayed = Sinusoid::new(5e-6, 200.0)?;
    let three: [&dyn Excitation; 3] = [&delayed, &wheelrail::excitation::Smooth, &delayed];
    let t = through(&set, &three, &st_set)?;
    check_protocol(&set, &t, false);
    assert_eq!(t.full, set.run(&three, &st_set)?);
    // the second wheel, on a smooth rail, is excited only through the rail
    assert!(t.full[1].peak_force_n() < t.full[0].peak_force_n());

    // the vertical–lateral contact: its samples carry the lateral channels
    let (lateral, _) = lateral_solver(27.8)?;
    let t = through(&lateral, &one, &st)?;
    check_protocol(&lateral, &t, true);
    assert_eq!(t.full[0], lateral.run(&sine, &st)?);
    Ok(())
}

/// The lateral channels hold the creep law: the recorded creep force is the law's force at the
/// recorded normal force and the sliding velocity differentiated from the recorded lateral
/// displacements (central differences), within the differences' own error.
#[test]
fn lateral_channels_satisfy_the_creep_law() -> Result<()> {
    let v = 27.8;
    let (solver, creep) = lateral_solver(v)?;
    let fs = 409_600.0;
    let st = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(fs)
        .duration_s(0.02)
        .build()?;
    let run = solver.run(&Sinusoid::new(10e-6, 300.0)?, &st)?;
    let (fy, wy, ry) = (
        run.lateral_force_n().expect("lateral channels"),
        run.wheel_lateral_m().expect("lateral channels"),
        run.rail_lateral_m().expect("lateral channels"),
    );
    let fz = run.force_n();
    let peak = run.peak_lateral_force_n().expect("lateral channels");
    assert!(peak > 10.0, "a lateral force to check ({peak} N)");
    let mut worst = 0.0f64;
    for k in 1..fz.len() - 1 {
        let sliding = ((wy[k + 1] - ry[k + 1]) - (wy[k - 1] - ry[k - 1])) * fs / 2.0;
        let law = creep.creep_force_n(fz[k], sliding, v)?;
        worst = worst.max((fy[k] - law).abs());
    }
    // central differences at 409.6 kHz: measured 3.2e-5 of the peak (the 300 Hz response and
    // the track's resonances near 1 kHz, (ω Δt)²/6 ≈ 4e-5 at 1 kHz); a channel off by one
    // sample is off by ω Δt ≈ 5e-3 at 300 Hz
    assert!(worst < 1e-3 * peak, "worst {worst} N of a peak {peak} N");
    Ok(())
}

/// The protocol refuses, naming the parameter: not one excitation per contact; a recorder told a
/// contact outside its run; a full record of every wheel together beyond the memory limit.
#[test]
fn the_protocol_refuses_what_it_cannot_run() -> Result<()> {
    let sine = Sinusoid::new(5e-6, 400.0)?;
    let single = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let st = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(51_200.0)
        .duration_s(0.01)
        .build()?;
    for excitations in [&[][..], &[&sine as &dyn Excitation, &sine][..]] {
        let e = single.run_all(excitations, &st).unwrap_err();
        assert!(
            matches!(&e, Error::LengthMismatch { name, .. } if name == "excitations"),
            "{e}"
        );
    }
    // a recorder begun for contact 2 of a run of 2
    let mut r = FullRecorder::default();
    let e = r
        .begin(&RunInfo::new(1000.0, W, 10, 0.0).with_contact(2, 2))
        .unwrap_err();
    assert!(e.to_string().contains("contact"), "{e}");
    // each wheel's record fits the limit, all of them together do not
    let n = wheelrail::limits::MAX_RECORDED_SAMPLES as u64 / 2;
    let e = FullRecorder::default()
        .begin(&RunInfo::new(1000.0, W, n, 0.0).with_contact(0, 3))
        .unwrap_err();
    assert!(
        matches!(&e, Error::TooLarge { name, .. } if name == "duration_s"),
        "{e}"
    );
    Ok(())
}

/// A set of one wheel is the single-wheel run on the same rail, every channel bit for bit (the
/// rail's displacement under the wheel includes the residual compliance's share `c F`, the
/// compression is the one the law sees), at rest and rolling, over a wheel flat with loss of
/// contact.
#[test]
fn a_set_of_one_wheel_is_the_single_wheel_run() -> Result<()> {
    let flat = wheelrail::defect::WheelFlat::builder()
        .depth_m(1e-3)
        .wheel_radius_m(0.46)
        .build()?;
    for speed in [0.0, 20.0] {
        let rail = MovingLoadRail::builder()
            .bays(40)
            .max_frequency_hz(1500.0)
            .speed_m_per_s(speed)
            .build()?;
        let set = WheelSetSolver::new(
            RigidWheel::default(),
            rail.clone(),
            presets::hertz(),
            Rk4::default(),
            vec![0.0],
        )?;
        let single = InteractionSolver::new(
            RigidWheel::default(),
            rail,
            presets::hertz(),
            Rk4::default(),
        );
        let st = RunSettings::builder()
            .preload_n(W)
            .sample_rate_hz(20_480.0)
            .duration_s(0.05)
            .build()?;
        let sine = Sinusoid::new(20e-6, 200.0)?;
        let pass = wheelrail::defect::Passage::builder()
            .speed_m_per_s(20.0)
            .arrival_s(0.01)
            .duration_s(0.06)
            .spacing_m(1e-4)
            .build()?;
        let impact = flat.excitation(&pass)?;
        for e in [&sine as &dyn Excitation, &impact] {
            let a = set.run_all(&[e], &st)?;
            let b = single.run_all(&[e], &st)?;
            assert_eq!(a, b, "speed {speed} m/s");
            // the channels are consistent: d = x_w − x_r − r, and the law's force at d
            let s = &a[0];
            for k in 0..s.len() {
                let d =
                    s.wheel_displacement_m()[k] - s.rail_displacement_m()[k] - s.excitation_m()[k];
                assert!((s.compression_m()[k] - d).abs() <= 1e-15, "sample {k}");
                let f =
                    wheelrail::contact::ContactLaw::force(&presets::hertz(), s.compression_m()[k]);
                assert!(
                    (f - s.force_n()[k]).abs() <= 1e-6 * W,
                    "sample {k}: {f} vs {}",
                    s.force_n()[k]
                );
            }
        }
    }
    Ok(())
}

/// A user's contact law whose static compression does not carry the preload is refused before
/// the run by every solver, naming the contact (it ran, out of equilibrium).
#[test]
fn a_law_whose_static_compression_does_not_carry_the_preload_is_refused() -> Result<()> {
    #[derive(Debug, Clone, Copy)]
    struct Liar(f64);
    impl wheelrail::contact::ContactLaw for Liar {
        fn force(&self, d: f64) -> f64 {
            1e9 * d.max(0.0)
        }
        fn stiffness(&self, d: f64) -> f64 {
            if d > 0.0 {
                1e9
            } else {
                0.0
            }
        }
        fn static_compression(&self, _: f64) -> Result<f64> {
            Ok(self.0)
        }
    }
    let sine = Sinusoid::new(5e-6, 400.0)?;
    let st = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(10_240.0)
        .duration_s(0.01)
        .build()?;
    let is_contact = |e: &Error| matches!(e, Error::InvalidInput { name, .. } if name == "contact");
    for d0 in [2e-4, -1.0, 0.0, f64::INFINITY, f64::NAN] {
        let single = InteractionSolver::new(
            RigidWheel::default(),
            presets::standard_track_fit(),
            Liar(d0),
            Rk4::default(),
        );
        let e = single.run_all(&[&sine], &st).unwrap_err();
        assert!(is_contact(&e), "{d0}: {e}");
        let rail = MovingLoadRail::builder()
            .bays(40)
            .max_frequency_hz(1500.0)
            .build()?;
        let set = WheelSetSolver::new(
            RigidWheel::default(),
            rail,
            Liar(d0),
            Rk4::default(),
            vec![0.0],
        )?;
        let e = set.run_all(&[&sine], &st).unwrap_err();
        assert!(is_contact(&e), "{d0}: {e}");
    }
    // the law that tells the truth runs
    let honest = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        Liar(W / 1e9),
        Rk4::default(),
    );
    assert!(honest.run_all(&[&sine], &st).is_ok());
    Ok(())
}
