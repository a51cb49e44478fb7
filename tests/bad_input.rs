//! Arbitrary, hostile numbers into the constructors and entry points: a typed error or a valid
//! value, never a panic, never a NaN result.

use proptest::prelude::*;
use wheelrail::contact::{ContactGeometry, Hertz, LinearContact};
use wheelrail::excitation::Sinusoid;
use wheelrail::integrate::Rk4;
use wheelrail::roughness::{RoughnessSpectrum, Synthesis};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
use wheelrail::track::{FitOptions, RationalTrack, TimoshenkoTrack};
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel};
use wheelrail::{presets, ContactLaw};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-1.0),
        Just(1e300),
        Just(1e-300),
        -1e6f64..1e6,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn constructors_never_panic(a in any_f64(), b in any_f64(), c in any_f64()) {
        let _ = BandSet::new(a, b);
        let _ = RoughnessSpectrum::new(vec![a, b], vec![c, c]);
        if let Ok(h) = Hertz::new(a) {
            prop_assert!(h.hertz_constant().is_finite());
            if let Ok(d) = h.static_compression(b) {
                prop_assert!(d.is_finite() && d > 0.0);
            }
        }
        let _ = Hertz::from_geometry(&ContactGeometry { wheel_rolling_radius_m: a, wheel_transverse_radius_m: b, rail_transverse_radius_m: c, ..ContactGeometry::steel(0.46, 0.3) });
        let _ = LinearContact::new(a, b, c);
        let _ = RigidWheel::new(a);
        let _ = MassSpringWheel::new(a, b, c);
        let _ = ModalWheel::from_table(600.0, &[(a, b, c)]);
        if let Ok(t) = RationalTrack::new(vec![a, b], vec![c, 1.0]) {
            prop_assert!(t.static_receptance_m_per_n() > 0.0);
        }
        let _ = Sinusoid::new(a, b);
        let _ = RunSettings::new(a, b, c);
        let bands = BandSet::new(100.0, 200.0).unwrap();
        let _ = BandSpectrum::from_levels_db(bands, vec![a, b, c, a], Reference::Force);
        let _ = RationalTrack::fit(&TimoshenkoTrack::standard(), a, b, 4, &FitOptions { n_points: 40, ..FitOptions::default() });
    }

    #[test]
    fn runs_never_panic(w in any_f64(), fs in any_f64(), dur in any_f64(), amp in any_f64()) {
        let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
        if let Ok(exc) = Sinusoid::new(amp, 100.0) {
            // keep the successful runs short
            let settings = RunSettings::new(w, fs.abs().min(1e5), dur.abs().min(0.01));
            if let Ok(sim) = solver.run(&exc, &settings) {
                prop_assert!(sim.force_n.iter().all(|f| f.is_finite() && *f >= 0.0));
            }
        }
        let spec = RoughnessSpectrum::iso3095_limit();
        let _ = spec.synthesize(&Synthesis::new(w, fs, (dur.abs().min(1e4)) as usize, 1));
        let _ = spec.rms_m(w, fs, dur);
    }
}

#[test]
fn huge_requests_are_refused_not_attempted() {
    let spec = RoughnessSpectrum::iso3095_limit();
    assert!(spec
        .synthesize(&Synthesis::new(30.0, 1e4, usize::MAX, 1))
        .is_err());
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let e = Sinusoid::new(1e-6, 100.0).unwrap();
    assert!(solver.run(&e, &RunSettings::new(1e5, 1e6, 1e6)).is_err());
    assert!(solver
        .run(&e, &RunSettings::new(1e5, 1e4, 0.01).with_settling(1e300))
        .is_err());
    let h = presets::hertz();
    assert!(h.static_compression(f64::NAN).is_err());
}
