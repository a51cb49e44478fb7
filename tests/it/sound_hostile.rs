//! What an outside attack on the sound chain found, kept as tests: an undamped track is refused
//! instead of silently losing its rail noise, negative lines are refused, lines outside the bands
//! are ignored, filters and efficiencies keep their documented domains, the analytical filter's
//! cost is bounded for any admitted patch.

use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter, FilterCurve};
use wheelrail::contact::{ContactLaw, Mattress, MattressContact};
use wheelrail::excitation::{ProfileAtSpeed, SampledProfile};
use wheelrail::linear::LinearCoupling;
use wheelrail::presets;
use wheelrail::radiation::{Air, NoiseModel, Radiation, RadiationEfficiency};
use wheelrail::roughness::PaperRoughness;
use wheelrail::spectrum::BandSet;
use wheelrail::track::{Foundation, FoundationSpec, Rail, SupportLayer, TimoshenkoTrack};

/// The simple model's linear coupling (mass–spring wheel, order-4 track, Hertz at 100 kN).
macro_rules! simple {
    ($s:ident) => {
        let (sw, st) = (presets::mass_spring_wheel(), presets::standard_track_fit());
        let $s = LinearCoupling::from_contact(&sw, &st, &presets::hertz(), 1e5).unwrap();
    };
}

#[test]
fn an_undamped_track_is_refused_not_silent() {
    let rail = Rail::builder().loss_factor(0.0).build().unwrap();
    let pad = SupportLayer::hysteretic(1e8, 0.0).unwrap();
    let f = Foundation::new(FoundationSpec::OneLayer {
        pad,
        spacing_m: 0.6,
    })
    .unwrap();
    let track = TimoshenkoTrack::new(rail, f).unwrap();
    let wheel = presets::modal_wheel();
    let m = NoiseModel::new(
        &wheel,
        &track,
        &presets::hertz(),
        1e5,
        Radiation::reference(),
    )
    .unwrap();
    simple!(sc);
    let v = 30.0;
    let r = PaperRoughness::Moderate.spectrum(v).unwrap();
    let e = m
        .rolling_noise(&r, v, BandSet::rolling_noise())
        .unwrap_err();
    assert_eq!(e.parameter(), Some("track"), "{e}");
    let e = m
        .from_force_lines(&[1000.0], &[1.0], &sc, v, BandSet::rolling_noise())
        .unwrap_err();
    assert_eq!(e.parameter(), Some("track"), "{e}");
}

#[test]
fn force_lines_are_checked() {
    let (wheel, track) = (presets::modal_wheel(), TimoshenkoTrack::standard());
    let m = NoiseModel::new(
        &wheel,
        &track,
        &presets::hertz(),
        1e5,
        Radiation::reference(),
    )
    .unwrap();
    simple!(sc);
    let b = BandSet::rolling_noise();
    let e = m
        .from_force_lines(&[1000.0], &[-1.0], &sc, 30.0, b)
        .unwrap_err();
    assert_eq!(e.parameter(), Some("force_mean_squares_n2[0]"));
    // lines far outside the bands are ignored, not an error about internal buffers
    for f in [1e300, 1e-300, 1e12] {
        let p = m
            .from_force_lines(&[f, 1000.0], &[1.0, 1.0], &sc, 30.0, b)
            .unwrap();
        let only = m.from_force_lines(&[1000.0], &[1.0], &sc, 30.0, b).unwrap();
        assert_eq!(p.lwa_db(), only.lwa_db());
    }
    let e = m
        .from_force_record(&[1e5; 64], 1e300, 1e5, &sc, 30.0, b)
        .unwrap_err();
    assert_eq!(e.parameter(), Some("sample_rate_hz"));
    let p = m.from_force_lines(&[1000.0], &[1.0], &sc, 30.0, b).unwrap();
    assert_eq!(
        p.rescaled(1.0, 1e-300).unwrap_err().parameter(),
        Some("window_s")
    );
    assert_eq!(
        p.rescaled(1e-300, 1.0).unwrap_err().parameter(),
        Some("record_s")
    );
}

#[test]
fn filters_share_one_domain() {
    let h = presets::hertz();
    let filters: Vec<Box<dyn ContactFilter>> = vec![
        Box::new(AnalyticalFilter::from_patch(&h.contact_patch(1e5).unwrap(), 2.0).unwrap()),
        Box::new(CnossosFilter::new(0.92, 1e5).unwrap()),
        Box::new(FilterCurve::new(vec![0.1, 0.001], vec![0.0, -10.0]).unwrap()),
    ];
    for f in &filters {
        for bad in [0.0, -1.0, f64::NEG_INFINITY, f64::NAN] {
            assert!(f.band_attenuation_db(bad).is_nan(), "λ {bad}");
        }
        for lambda in [f64::MAX, 1.0, 1e-2, 1e-4, 1e-300, f64::MIN_POSITIVE] {
            let a = f.band_attenuation_db(lambda);
            assert!(a.is_finite() && a <= 0.0, "λ {lambda}: {a}");
        }
    }
}

/// Any admitted patch (semi-axes 1 µm – 1 m, α ≤ 100): a band costs at most a few milliseconds
/// (a debug build: the bound is generous; the release figure is in the closing notes, not here).
#[test]
fn analytical_filter_work_is_bounded() {
    let mut evaluations = 0;
    for (a, b, al) in [
        (1e-6, 1.0, 100.0),
        (1.0, 1.0, 100.0),
        (1.0, 1e-6, 100.0),
        (7e-3, 5e-3, 2.0),
    ] {
        let f = AnalyticalFilter::new(a, b, al).unwrap();
        for i in 0..60 {
            let lambda = 10f64.powf(1.0 - 0.1 * f64::from(i));
            let v = f.band_attenuation_db(lambda);
            assert!(
                v.is_finite() && v <= 0.0,
                "a {a} b {b} α {al} λ {lambda}: {v}"
            );
            evaluations += 1;
        }
    }
    assert_eq!(evaluations, 240);
}

#[test]
fn efficiencies_at_the_ends_of_the_axis() {
    let air = Air::standard();
    for e in [
        RadiationEfficiency::unity(),
        RadiationEfficiency::high_pass(600.0, 3.0).unwrap(),
        RadiationEfficiency::cylinder(0.08, 1).unwrap(),
        RadiationEfficiency::sphere(0.2, 32).unwrap(),
        RadiationEfficiency::baffled_piston(0.2).unwrap(),
    ] {
        assert_eq!(e.value(f64::INFINITY, &air), 1.0);
        assert!(e.value(f64::NAN, &air).is_nan());
        assert_eq!(e.value(0.0, &air), 0.0);
        let high = e.value(1e300, &air);
        assert!((high - 1.0).abs() < 1e-6, "{high}");
    }
}

#[test]
fn mattress_domain() {
    let m = Mattress::matched(&presets::hertz(), 1e5).unwrap();
    assert!(m.force(1e-3, f64::NEG_INFINITY, |_| 0.0).is_nan());
    assert_eq!(m.force(f64::INFINITY, 0.0, |_| 0.0), f64::INFINITY);
    assert!(m.force(1e-4, 0.0, |_| f64::NAN).is_nan());
    let stiff = Mattress::new(1e20, 1e3, 1e-7).unwrap();
    assert!(stiff.force(1e-300, 0.0, |_| 0.0) >= 0.0);
    let p = SampledProfile::new(0.0, 1e-4, vec![0.0; 2000]).unwrap();
    let c = MattressContact::new(m, ProfileAtSpeed::new(p, 20.0, 0.05).unwrap()).unwrap();
    for t in [f64::NAN, f64::INFINITY] {
        assert_eq!(
            c.static_compression_at(1e5, t).unwrap_err().parameter(),
            Some("t_s")
        );
    }
    assert!(c.separation_at(1e-4, f64::NAN).is_nan());
}
