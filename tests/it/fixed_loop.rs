//! The solver's fixed-size RK4 loop (models with a `FixedForm`) against its oracle, the generic
//! loop over the same models: a wrapper that forwards everything but `fixed_form` sends a run
//! down the generic path, and the two runs must agree bit for bit, in every recorded value, the
//! work counters, the observer's calls and the errors.

use proptest::prelude::*;
use std::ops::ControlFlow;
use wheelrail::contact::{ContactLaw, LinearContact};
use wheelrail::defect::{Passage, WheelFlat};
use wheelrail::excitation::{Excitation, Sinusoid};
use wheelrail::integrate::Rk4;
use wheelrail::num_complex::Complex64;
use wheelrail::observe::{Observer, Progress};
use wheelrail::presets;
use wheelrail::solver::{InteractionSolver, RunSettings, Simulation};
use wheelrail::system::{Receptance, StateSpace, StateSpaceModel};
use wheelrail::track::{RationalTrack, TrackModel};
use wheelrail::wheel::{MassSpringWheel, RigidWheel, WheelModel};

/// A model without a fixed form: everything else forwarded.
struct Generic<M>(M);

impl<M: Receptance> Receptance for Generic<M> {
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        self.0.receptance(omega_rad_per_s)
    }
}
impl<M: StateSpaceModel> StateSpaceModel for Generic<M> {
    fn state_dim(&self) -> usize {
        self.0.state_dim()
    }
    fn state_space(&self) -> wheelrail::Result<StateSpace> {
        self.0.state_space()
    }
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]) {
        self.0.derivative(state, input_n, d_state)
    }
    fn output(&self, state: &[f64]) -> f64 {
        self.0.output(state)
    }
}
impl<M: WheelModel> WheelModel for Generic<M> {
    fn rest_state(&self, x: f64, state: &mut [f64]) {
        self.0.rest_state(x, state)
    }
    fn total_mass_kg(&self) -> f64 {
        self.0.total_mass_kg()
    }
}
impl<M: TrackModel> TrackModel for Generic<M> {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        self.0.static_state(force_n, state)
    }
}

/// Records every observer call's sample and cancels after `stop` calls.
struct Calls {
    seen: Vec<(u64, u64, [u64; 6])>,
    stop: usize,
}

impl Observer for Calls {
    fn observe(&mut self, p: &Progress<'_>) -> ControlFlow<()> {
        let s = p.sample().map_or([0; 6], |s| {
            [
                s.time_s,
                s.force_n,
                s.compression_m,
                s.wheel_displacement_m,
                s.rail_displacement_m,
                s.excitation_m,
            ]
            .map(f64::to_bits)
        });
        self.seen.push((p.done(), p.total(), s));
        if self.seen.len() >= self.stop {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

fn bits(sim: &Simulation) -> Vec<u64> {
    sim.force_n()
        .iter()
        .chain(sim.compression_m())
        .chain(sim.wheel_displacement_m())
        .chain(sim.rail_displacement_m())
        .chain(sim.excitation_m())
        .map(|v| v.to_bits())
        .collect()
}

/// Runs the fixed and the generic loop (generic wheel, and generic track), asserts that they
/// agree, and returns whether the runs succeeded.
fn same<W, C, E>(
    wheel: W,
    track: RationalTrack,
    contact: C,
    rk4: Rk4,
    e: &E,
    st: &RunSettings,
    stop: usize,
) -> bool
where
    W: WheelModel + Clone,
    C: ContactLaw + Clone,
    E: Excitation + ?Sized,
{
    let fixed = InteractionSolver::new(wheel.clone(), track.clone(), contact.clone(), rk4);
    let by_wheel =
        InteractionSolver::new(Generic(wheel.clone()), track.clone(), contact.clone(), rk4);
    let by_track = InteractionSolver::new(wheel, Generic(track), contact, rk4);
    let mut obs = [0, 1, 2].map(|_| Calls { seen: vec![], stop });
    let runs = [
        fixed.run_with(
            e,
            st,
            wheelrail::solver::FullRecorder::default(),
            &mut obs[0],
        ),
        by_wheel.run_with(
            e,
            st,
            wheelrail::solver::FullRecorder::default(),
            &mut obs[1],
        ),
        by_track.run_with(
            e,
            st,
            wheelrail::solver::FullRecorder::default(),
            &mut obs[2],
        ),
    ];
    for (k, r) in runs.iter().enumerate().skip(1) {
        match (&runs[0], r) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a.stats(), b.stats(), "run {k}");
                assert!(bits(a) == bits(b), "run {k}: the records differ");
            }
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "run {k}"),
            (a, b) => panic!(
                "run {k}: {:?} against {:?}",
                a.as_ref().err(),
                b.as_ref().err()
            ),
        }
        assert_eq!(
            obs[0].seen, obs[k].seen,
            "run {k}: the observer's calls differ"
        );
    }
    runs[0].is_ok()
}

fn settings(fs: f64, duration_s: f64, preload_n: f64) -> RunSettings {
    RunSettings::builder()
        .preload_n(preload_n)
        .sample_rate_hz(fs)
        .duration_s(duration_s)
        .settle_s(0.002)
        .build()
        .unwrap()
}

#[test]
fn rigid_and_mass_spring_wheels_under_a_flat_lose_contact_alike() {
    // a 2 mm flat at 30 km/h: loss of contact and the impact
    let flat = WheelFlat::builder().depth_m(2e-3).build().unwrap();
    let pass = Passage::builder()
        .speed_m_per_s(30.0 / 3.6)
        .arrival_s(0.01)
        .duration_s(0.05)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let e = flat.excitation(&pass).unwrap();
    let st = settings(102_400.0, 0.04, 100e3);
    let track = presets::standard_track_fit();
    let runs = InteractionSolver::new(
        RigidWheel::default(),
        track.clone(),
        presets::hertz(),
        Rk4::one_step_per_sample(),
    )
    .run(&e, &st)
    .unwrap();
    assert!(
        runs.min_force_n() == 0.0,
        "the flat makes the wheel lose contact"
    );
    assert!(same(
        RigidWheel::default(),
        track.clone(),
        presets::hertz(),
        Rk4::one_step_per_sample(),
        &e,
        &st,
        usize::MAX,
    ));
    assert!(same(
        MassSpringWheel::default(),
        track.clone(),
        presets::hertz(),
        Rk4::default(),
        &e,
        &st,
        usize::MAX,
    ));
    assert!(same(
        MassSpringWheel::default(),
        track,
        presets::hertz(),
        Rk4::with_substeps(3).unwrap(),
        &e,
        &st,
        usize::MAX,
    ));
}

#[test]
fn a_cancelled_run_stops_alike() {
    let e = Sinusoid::new(10e-6, 800.0).unwrap();
    let st = settings(102_400.0, 0.1, 100e3);
    for stop in [1, 2, 4] {
        // a cancelled run is an error, the same for both loops
        assert!(!same(
            RigidWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            Rk4::default(),
            &e,
            &st,
            stop,
        ));
    }
}

/// A sinusoid that is NaN halfway between two samples (where RK4's midpoint stages evaluate it)
/// from `nan_from_s` on, and finite at the samples, where the solver checks it before a run:
/// the state goes non-finite in the step after the last good sample.
struct Breaks {
    sine: Sinusoid,
    dt: f64,
    nan_from_s: f64,
}

impl Excitation for Breaks {
    fn displacement_m(&self, t_s: f64) -> f64 {
        let x = t_s / self.dt;
        if t_s >= self.nan_from_s && ((x - x.floor()) - 0.5).abs() < 1e-6 {
            f64::NAN
        } else {
            self.sine.displacement_m(t_s)
        }
    }
}

#[test]
fn a_diverging_run_fails_alike() {
    // 1 000 samples, so that the solver's check of the excitation (on a grid of 1 001 times)
    // sees only sample times
    let fs = 50_000.0;
    let st = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(fs)
        .duration_s(0.018)
        .settle_s(0.002)
        .build()
        .unwrap();
    let dt = 1.0 / fs;
    // in the first step (the first sample is recorded, and the observer called on it, before
    // the error), within the first block, in a later one, and in the step after a block
    for nan_from_s in [0.0, 30.0 * dt, 500.0 * dt, 63.2 * dt] {
        let e = Breaks {
            sine: Sinusoid::new(10e-6, 800.0).unwrap(),
            dt,
            nan_from_s,
        };
        for rk4 in [Rk4::one_step_per_sample(), Rk4::with_substeps(3).unwrap()] {
            let run = InteractionSolver::new(
                RigidWheel::default(),
                presets::standard_track_fit(),
                presets::hertz(),
                rk4,
            )
            .run(&e, &st);
            match run {
                Err(wheelrail::Error::Diverged { time_s, .. }) => {
                    assert!(
                        time_s > nan_from_s && time_s <= nan_from_s + 1.01 * dt,
                        "{time_s}"
                    )
                }
                other => panic!("{nan_from_s}: {:?}", other.err()),
            }
            assert!(!same(
                RigidWheel::default(),
                presets::standard_track_fit(),
                presets::hertz(),
                rk4,
                &e,
                &st,
                usize::MAX,
            ));
        }
    }
}

#[test]
fn blocks_that_end_early_on_work_are_stepped_alike() {
    // 2 000 substeps per sample: a block ends on its work after a few samples, and the
    // observer is called on work, not on samples
    let e = Sinusoid::new(10e-6, 800.0).unwrap();
    let st = settings(51_200.0, 0.004, 100e3);
    for stop in [usize::MAX, 3] {
        let ok = same(
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            Rk4::with_substeps(2000).unwrap(),
            &e,
            &st,
            stop,
        );
        assert_eq!(ok, stop == usize::MAX);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn fixed_and_generic_loops_agree_bit_for_bit(
        mass_kg in 50.0..3000.0f64,
        preload_kn in 5.0..200.0f64,
        amplitude_um in 0.1..80.0f64,
        freq_hz in 20.0..5000.0f64,
        substeps in prop_oneof![Just(0usize), Just(1), Just(2), Just(5)],
        linear in any::<bool>(),
        mass_spring in any::<bool>(),
        damping_n_s_per_m in prop_oneof![Just(0.0), 1e2..1e5f64],
    ) {
        let e = Sinusoid::new(amplitude_um * 1e-6, freq_hz).unwrap();
        let st = settings(51_200.0, 0.01, preload_kn * 1e3);
        let rk4 = if substeps == 0 { Rk4::default() } else { Rk4::with_substeps(substeps).unwrap() };
        let track = presets::standard_track_fit();
        let hertz = presets::hertz();
        // the linear contact of the Hertz law's tangent at the preload, offset to its rest point
        let lin: LinearContact = hertz.linearised(preload_kn * 1e3).unwrap();
        macro_rules! both {
            ($wheel:expr) => {
                if linear {
                    same($wheel, track.clone(), lin, rk4, &e, &st, usize::MAX)
                } else {
                    same($wheel, track.clone(), hertz, rk4, &e, &st, usize::MAX)
                }
            };
        }
        // automatic substeps always make a plan; a fixed count may be refused as too coarse
        let ok = if mass_spring {
            let w = MassSpringWheel::builder()
                .mass_kg(mass_kg)
                .damping_n_s_per_m(damping_n_s_per_m)
                .build()
                .unwrap();
            both!(w)
        } else {
            both!(RigidWheel::new(mass_kg).unwrap())
        };
        prop_assert!(ok || substeps != 0);
    }
}
