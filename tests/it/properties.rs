//! Property tests: at small roughness the non-linear and linear models agree; the non-linear
//! force never pulls; without roughness the force stays at the preload.

#![cfg(feature = "testing")]

use crate::common::{settings, settled, synthesis};
use proptest::prelude::*;
use wheelrail::excitation::Smooth;
use wheelrail::integrate::Rk4;
use wheelrail::roughness::PaperRoughness;
use wheelrail::solver::InteractionSolver;
use wheelrail::spectrum::BandSet;
use wheelrail::testing::strategies;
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
        let r = spectrum.synthesize(&synthesis(v, FS, N, seed)).unwrap();
        let settings = settled(w, FS, N as f64 / FS, 0.1);
        let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), hertz, Rk4::default());
        let nl = solver.run(&r, &settings).unwrap();
        let lin = solver.linearised(w).unwrap().run(&r, &settings).unwrap();
        prop_assert!(nl.force_n().iter().all(|f| *f >= 0.0));
        let bands = BandSet::rolling_noise();
        let diff = nl.force_band_spectrum(bands).unwrap().difference_db(&lin.force_band_spectrum(bands).unwrap()).unwrap();
        let worst = diff.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        eprintln!("W = {w:.0} N, v = {v:.1} m/s, r/d0 = {ratio:.3}: worst band {worst:.3} dB");
        prop_assert!(worst < 0.5, "W = {w} N, v = {v} m/s, r/d0 = {ratio}: worst band {worst} dB");
    }

    #[test]
    fn no_roughness_no_force_change(
        load_kn in 5.0f64..200.0,
        wheel in strategies::mass_spring_wheel(),
        track in strategies::second_order_track(),
        hertz in strategies::hertz(),
    ) {
        let w = load_kn * 1e3;
        let sim = InteractionSolver::new(wheel, track, hertz, Rk4::default())
            .run(&Smooth, &settings(w, 10_000.0, 0.2))
            .unwrap();
        prop_assert!(sim.force_n().iter().all(|f| (f / w - 1.0).abs() < 1e-9));
    }

    /// The linear contact of any law reproduces eq. 3 for any valid wheel and track.
    #[test]
    fn linear_contact_agrees_with_eq3(
        wheel in strategies::rigid_wheel(),
        track in strategies::second_order_track(),
        hertz in strategies::hertz(),
        exc in strategies::sinusoid(),
    ) {
        let w = 80e3;
        let lin = hertz.linearised(w).unwrap();
        let f = exc.spec().frequency_hz;
        let fs = (40.0 * f).max(20_000.0);
        let periods = (0.05 * f).ceil().max(10.0);
        let sim = InteractionSolver::new(&wheel, &track, lin, Rk4::default())
            .run(&exc, &settled(w, fs, periods / f, 0.5))
            .unwrap();
        // the least-squares amplitude at f
        let (mut c, mut s, mut cc, mut ss, mut cs) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (t, force) in sim.times_s().zip(sim.force_n()) {
            let (co, si) = ((2.0 * std::f64::consts::PI * f * t).cos(), (2.0 * std::f64::consts::PI * f * t).sin());
            let y = force - w;
            c += y * co; s += y * si; cc += co * co; ss += si * si; cs += co * si;
        }
        let det = cc * ss - cs * cs;
        let (a, b) = ((c * ss - s * cs) / det, (s * cc - c * cs) / det);
        let got = a.hypot(b);
        let expect = wheelrail::testing::models::linear_contact_force_amplitude(&wheel, &track, lin.stiffness_n_per_m(), exc.spec().amplitude_m, f).unwrap();
        let db = 20.0 * (got / expect).log10();
        prop_assert!(db.abs() < 0.1, "{f} Hz: {got} N vs eq. 3 {expect} N ({db} dB)");
    }
}

/// Every model of the crate reads and writes exactly its state count: a shorter slice panics
/// (as an index out of range does), entries beyond are neither read nor written.
#[test]
fn models_use_exactly_their_state_count() {
    use wheelrail::system::StateSpaceModel;
    use wheelrail::track::RationalTrack;
    use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel};
    fn check<M: StateSpaceModel + std::panic::RefUnwindSafe>(name: &str, m: &M) {
        let n = m.state_dim();
        let x: Vec<f64> = (0..n).map(|i| 1e-6 * (i as f64 + 1.0)).collect();
        let mut dx = vec![0.0; n];
        m.derivative(&x, 1e3, &mut dx);
        let y = m.output(&x);
        // longer slices: the extra entries are ignored and left as they were
        let mut long_x = x.clone();
        long_x.extend([f64::NAN, f64::NAN]);
        let mut long_dx = vec![f64::NAN; n + 2];
        m.derivative(&long_x, 1e3, &mut long_dx);
        assert_eq!(&long_dx[..n], &dx[..], "{name}");
        assert!(long_dx[n..].iter().all(|v| v.is_nan()), "{name}");
        assert_eq!(m.output(&long_x).to_bits(), y.to_bits(), "{name}");
        // shorter ones panic
        let short =
            |f: &dyn Fn()| std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).is_err();
        assert!(
            short(&|| m.derivative(&x[..n - 1], 1e3, &mut vec![0.0; n])),
            "{name}"
        );
        assert!(
            short(&|| m.derivative(&x, 1e3, &mut vec![0.0; n - 1])),
            "{name}"
        );
        assert!(
            short(&|| {
                m.output(&x[..n - 1]);
            }),
            "{name}"
        );
    }
    check("rigid", &RigidWheel::default());
    check("mass-spring", &MassSpringWheel::default());
    check("modal", &ModalWheel::synthetic_freight());
    check("order-4 track", &presets::standard_track_fit());
    let order2 = RationalTrack::new(vec![0.0, 1e-8], vec![100.0, 1e6]).unwrap();
    check("order-2 track", &order2);
}
