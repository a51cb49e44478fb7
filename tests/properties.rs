//! Property tests: at small roughness the non-linear and linear models agree; the non-linear
//! force never pulls; without roughness the force stays at the preload.

use proptest::prelude::*;
use wheelrail::contact::LinearContact;
use wheelrail::excitation::Smooth;
use wheelrail::integrate::Rk4;
use wheelrail::roughness::{PaperRoughness, Synthesis};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::spectrum::BandSet;
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, ContactLaw};

const FS: f64 = 65_536.0;
const N: usize = 32_768; // 0.5 s: one period of the synthesised roughness

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    #[test]
    fn small_roughness_linear_and_nonlinear_agree(
        load_kn in 25.0f64..150.0,
        speed_kmh in 50.0f64..160.0,
        ratio in 0.01f64..0.05,
        seed in any::<u64>(),
    ) {
        let w = load_kn * 1e3;
        let v = speed_kmh / 3.6;
        let hertz = presets::hertz();
        let d0 = hertz.static_compression(w).unwrap();
        let spectrum = PaperRoughness::Moderate
            .spectrum(v)
            .unwrap()
            .scaled_to_rms(ratio * d0, v, 250.0, 5000.0)
            .unwrap();
        let r = spectrum.synthesize(&Synthesis::new(v, FS, N, seed)).unwrap();
        let settings = RunSettings::new(w, FS, N as f64 / FS).with_settling(0.1);
        let track = presets::standard_track_fit();
        let nl = InteractionSolver::new(RigidWheel::default(), track.clone(), hertz, Rk4::default())
            .run(&r, &settings)
            .unwrap();
        let lin = InteractionSolver::new(RigidWheel::default(), track, LinearContact::about(&hertz, w).unwrap(), Rk4::default())
            .run(&r, &settings)
            .unwrap();
        prop_assert!(nl.force_n.iter().all(|f| *f >= 0.0));
        let bands = BandSet::rolling_noise();
        let diff = nl.force_band_spectrum(bands).unwrap().difference_db(&lin.force_band_spectrum(bands).unwrap()).unwrap();
        let worst = diff.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        eprintln!("W = {w:.0} N, v = {v:.1} m/s, r/d0 = {ratio:.3}: worst band {worst:.3} dB");
        prop_assert!(worst < 0.5, "W = {w} N, v = {v} m/s, r/d0 = {ratio}: worst band {worst} dB");
    }

    #[test]
    fn no_roughness_no_force_change(load_kn in 5.0f64..200.0) {
        let w = load_kn * 1e3;
        let sim = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default())
            .run(&Smooth, &RunSettings::new(w, 10_000.0, 0.5))
            .unwrap();
        prop_assert!(sim.force_n.iter().all(|f| (f / w - 1.0).abs() < 1e-9));
    }
}
