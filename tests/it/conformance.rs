//! Every model and integrator of the crate passes the conformance kit it offers to others
//! (feature `testing`).
#![cfg(feature = "testing")]

use proptest::prelude::*;
use wheelrail::config::{AnyContact, AnyIntegrator, AnyTrack, AnyWheel};
use wheelrail::contact::{ContactGeometry, ContactLaw, Hertz, LinearContact};
use wheelrail::integrate::{DormandPrince, Rk4};
use wheelrail::presets;
use wheelrail::testing::{
    check_contact_law, check_integrator, check_track_model, check_wheel_model, strategies,
};
use wheelrail::track::RationalTrack;
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel};

#[test]
fn the_crate_wheels_conform() {
    check_wheel_model(&RigidWheel::default()).unwrap();
    check_wheel_model(&MassSpringWheel::default()).unwrap();
    check_wheel_model(
        &MassSpringWheel::builder()
            .damping_n_s_per_m(3e4)
            .build()
            .unwrap(),
    )
    .unwrap();
    check_wheel_model(&ModalWheel::synthetic_freight()).unwrap();
    check_wheel_model(&AnyWheel::from(ModalWheel::synthetic_freight())).unwrap();
    check_wheel_model(&&RigidWheel::default()).unwrap();
}

#[test]
fn the_crate_tracks_conform() {
    check_track_model(&presets::standard_track_fit()).unwrap();
    check_track_model(&AnyTrack::from(presets::standard_track_fit())).unwrap();
    let reference = RationalTrack::new(
        vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
        vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
    )
    .unwrap();
    check_track_model(&reference).unwrap();
}

#[test]
fn the_crate_contact_laws_conform() {
    check_contact_law(&presets::hertz()).unwrap();
    check_contact_law(&Hertz::new(5e10).unwrap()).unwrap();
    check_contact_law(
        &Hertz::from_geometry(
            &ContactGeometry::builder()
                .wheel_rolling_radius_m(0.375)
                .build()
                .unwrap(),
        )
        .unwrap(),
    )
    .unwrap();
    check_contact_law(&presets::hertz().linearised(50e3).unwrap()).unwrap();
    check_contact_law(&LinearContact::new(1e9, 0.0).unwrap()).unwrap();
    check_contact_law(&AnyContact::from(presets::hertz())).unwrap();
}

/// RK4 at one step per output sample of the oscillator (ωh = 0.063) drifts in phase by
/// θ⁵/120 per step, 1.6e-5 rad over the 2000 steps: its tolerance is 1e-4; with four substeps
/// 256 times less. Dormand–Prince meets its own tolerance.
#[test]
fn the_crate_integrators_conform() {
    check_integrator(&Rk4::default(), 1e-4).unwrap();
    check_integrator(&Rk4::with_substeps(4).unwrap(), 1e-6).unwrap();
    check_integrator(&DormandPrince::default(), 1e-6).unwrap();
    // second order in the held contact force: 1.1e-4 of the range at 20 kHz
    check_integrator(&wheelrail::integrate::Exponential::default(), 3e-4).unwrap();
    check_integrator(
        &AnyIntegrator::from(wheelrail::integrate::Exponential::default()),
        3e-4,
    )
    .unwrap();
    check_integrator(&AnyIntegrator::default(), 1e-4).unwrap();
    check_integrator(&AnyIntegrator::from(DormandPrince::default()), 1e-6).unwrap();
    // and it refuses an integrator that is not good enough for the tolerance
    assert!(check_integrator(&Rk4::default(), 1e-7).is_err());
}

/// The kit catches what it is meant to catch.
#[test]
fn the_kit_finds_broken_models() {
    use wheelrail::nalgebra::{dmatrix, dvector};
    use wheelrail::num_complex::Complex64;
    use wheelrail::system::{Receptance, StateSpace, StateSpaceModel};
    use wheelrail::wheel::WheelModel;
    /// A mass whose derivative uses the wrong mass.
    struct Wrong;
    impl Receptance for Wrong {
        fn receptance(&self, w: f64) -> Complex64 {
            Complex64::new(-1.0 / (600.0 * w * w), 0.0)
        }
    }
    impl StateSpaceModel for Wrong {
        fn state_dim(&self) -> usize {
            2
        }
        fn state_space(&self) -> wheelrail::Result<StateSpace> {
            StateSpace::new(
                dmatrix![0.0, 1.0; 0.0, 0.0],
                dvector![0.0, 1.0 / 600.0],
                dvector![1.0, 0.0],
            )
        }
        fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
            dx[0] = x[1];
            dx[1] = u / 500.0;
        }
        fn output(&self, x: &[f64]) -> f64 {
            x[0]
        }
    }
    impl WheelModel for Wrong {
        fn rest_state(&self, x: f64, s: &mut [f64]) {
            s[0] = x;
            s[1] = 0.0;
        }
        fn total_mass_kg(&self) -> f64 {
            600.0
        }
    }
    let e = check_wheel_model(&Wrong).unwrap_err();
    assert!(e.to_string().contains("derivative"), "{e}");
    /// A contact law whose stiffness is not its slope.
    struct Sloppy;
    impl ContactLaw for Sloppy {
        fn force(&self, d: f64) -> f64 {
            if d > 0.0 {
                1e9 * d
            } else {
                0.0
            }
        }
        fn stiffness(&self, d: f64) -> f64 {
            if d > 0.0 {
                2e9
            } else {
                0.0
            }
        }
        fn static_compression(&self, w: f64) -> wheelrail::Result<f64> {
            Ok(w / 1e9)
        }
    }
    assert!(check_contact_law(&Sloppy).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn valid_models_from_the_strategies_conform(
        w in strategies::mass_spring_wheel(),
        m in strategies::modal_wheel(),
        t in strategies::second_order_track(),
        h in strategies::hertz(),
    ) {
        prop_assert!(check_wheel_model(&w).is_ok(), "{:?}", check_wheel_model(&w));
        prop_assert!(check_wheel_model(&m).is_ok(), "{:?}", check_wheel_model(&m));
        prop_assert!(check_track_model(&t).is_ok(), "{:?}", check_track_model(&t));
        prop_assert!(check_contact_law(&h).is_ok(), "{:?}", check_contact_law(&h));
    }
}
