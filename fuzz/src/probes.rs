//! The worst cases the limits admit, each run once: the largest accepted sizes of every call
//! that cannot be cancelled, and the FFT lengths that are slowest per sample (large primes). Each
//! must stay within the CPU budget of one call; an FFT, which runs uncancellable inside cancellable
//! calls, within their grace past a deadline.

use crate::cx::{Cx, Kind, CANCEL_GRACE_S};
use std::f64::consts::PI;
use std::time::Instant;
use wheelrail::contact::{ContactGeometry, Hertz};
use wheelrail::defect::{geometric_filter, Passage, Profile, RailJoint, WheelFlat};
use wheelrail::hybrid;
use wheelrail::limits::{
    MAX_FFT_SAMPLES, MAX_FFT_SAMPLES_OTHER, MAX_MODES, MAX_PROFILE_SAMPLES, MAX_RATIONAL_ORDER,
    MAX_SPECTRUM_ENTRIES, MAX_STATES,
};
use wheelrail::linear::{Advisor, LinearCoupling, MatrixCoupling};
use wheelrail::nalgebra::{DMatrix, DVector};
use wheelrail::num_complex::Complex64;
use wheelrail::presets;
use wheelrail::roughness::{PaperRoughness, RoughnessSpectrum, Synthesis};
use wheelrail::spectrum::{narrowband_mean_squares, BandSet, BandSpectrum, Reference};
use wheelrail::system::{Rational, StateSpace};
use wheelrail::track::TimoshenkoTrack;
use wheelrail::wheel::{ModalWheel, WheelMode};

fn largest_prime_at_most(mut n: usize) -> usize {
    let is_prime = |k: usize| {
        k > 1
            && (2..)
                .take_while(|d| d * d <= k)
                .all(|d| !k.is_multiple_of(d))
    };
    while !is_prime(n) {
        n -= 1;
    }
    n
}

/// Runs `f`, an FFT at an admitted length, and reports it `slow` when it outlasts the grace a
/// cancellable call has past its deadline: an FFT cannot be cancelled part-way, and scenario runs,
/// studies and band recorders run one inside a cancellable call.
fn within_grace<T>(cx: &mut Cx, name: &str, f: impl FnOnce(&mut Cx) -> T) -> T {
    let t = Instant::now();
    let r = f(cx);
    let wall = t.elapsed().as_secs_f64();
    if wall > CANCEL_GRACE_S {
        cx.find(
            Kind::Slow,
            name,
            format!(
                "{wall:.2} s wall for one FFT, which runs uncancellable inside cancellable calls \
                 (their grace past a deadline is {CANCEL_GRACE_S} s)"
            ),
        );
    }
    r
}

fn signal(n: usize) -> Vec<f64> {
    (0..n).map(|i| 1e-6 * ((i as f64) * 0.37).sin()).collect()
}

/// Runs every probe; returns the table of CPU times and adds any `slow` finding to `cx`.
pub fn run(cx: &mut Cx) -> Vec<(String, f64)> {
    let mut table = Vec::new();
    let mut probe = |cx: &mut Cx, name: String, f: &mut dyn FnMut(&mut Cx, &str)| {
        let t = Instant::now();
        let before = cx.findings.len();
        f(cx, &name);
        let clean = cx.findings.len() == before;
        let ok = cx.stats.get(name.as_str()).is_some_and(|s| s[1] > 0);
        let cancelled = name.contains("deadline");
        let note = match (clean, ok, cancelled) {
            (false, _, _) => "  FINDING",
            (true, _, true) => "  (cancelled in time)",
            (true, false, false) => "  (refused: not a probe of the limit)",
            _ => "",
        };
        table.push((format!("{name}{note}"), t.elapsed().as_secs_f64()));
    };
    let prime = largest_prime_at_most(MAX_FFT_SAMPLES_OTHER);
    let corrugated = PaperRoughness::Corrugated.spectrum(30.0).expect("preset");
    for n in [MAX_FFT_SAMPLES, prime] {
        probe(
            cx,
            format!("RoughnessSpectrum::synthesize, {n} samples"),
            &mut |cx, name| {
                let s = Synthesis::builder()
                    .speed_m_per_s(30.0)
                    .sample_rate_hz(102_400.0)
                    .samples(n)
                    .build();
                if let Some(s) = cx.call("Synthesis::build", || s) {
                    within_grace(cx, name, |cx| cx.call(name, || corrugated.synthesize(&s)));
                }
            },
        );
        let x = signal(n);
        probe(
            cx,
            format!("narrowband_mean_squares, {n} samples"),
            &mut |cx, name| {
                within_grace(cx, name, |cx| {
                    cx.call_with(name, || narrowband_mean_squares(&x, 102_400.0), |_| vec![])
                });
            },
        );
        probe(
            cx,
            format!("BandSpectrum::from_signal, {n} samples"),
            &mut |cx, name| {
                let b = BandSet::new(20.0, 20_000.0).expect("bands");
                within_grace(cx, name, |cx| {
                    cx.call(name, || {
                        BandSpectrum::from_signal(&x, 102_400.0, b, Reference::Force)
                    })
                });
            },
        );
    }
    probe(
        cx,
        format!("geometric_filter, {MAX_PROFILE_SAMPLES} points"),
        &mut |cx, name| {
            let dx = 1e-5;
            let end = -0.5 + dx * (MAX_PROFILE_SAMPLES - 1) as f64;
            let p = cx.call("Profile::sample", || {
                Profile::sample(-0.5, end, dx, |x| 1e-4 * (x * 40.0).sin().abs())
            });
            if let Some(p) = p {
                cx.call_with(name, || geometric_filter(&p, 10.0), |_| vec![]);
            }
        },
    );
    probe(
        cx,
        "WheelFlat::filtered_profile, finest spacing".into(),
        &mut |cx, name| {
            let f = WheelFlat::builder()
                .depth_m(1e-3)
                .wheel_radius_m(0.46)
                .rounded_length_m(0.3)
                .build();
            if let Some(f) = cx.call("WheelFlat::build", || f) {
                let dx = 2.0 * PI * 0.46 / MAX_PROFILE_SAMPLES as f64 * 1.01;
                cx.call(name, || f.filtered_profile(dx));
            }
        },
    );
    probe(
        cx,
        "RailJoint::excitation, longest passage".into(),
        &mut |cx, name| {
            let v = 10.0;
            let p = Passage::builder()
                .speed_m_per_s(v)
                .duration_s(0.95 * MAX_PROFILE_SAMPLES as f64 * 1e-5 / v)
                .spacing_m(1e-5)
                .build();
            let j = RailJoint::builder().build();
            if let (Some(p), Some(j)) = (
                cx.call("Passage::build", || p),
                cx.call("RailJoint::build", || j),
            ) {
                cx.call(name, || j.excitation(&p, 0.46));
            }
        },
    );
    probe(
        cx,
        format!("Rational::new + passivity, order {MAX_RATIONAL_ORDER}"),
        &mut |cx, name| {
            // a Butterworth denominator at 1 kHz: pole pairs at angles θ_k from the negative real axis
            let (n, w) = (MAX_RATIONAL_ORDER, 2.0 * PI * 1000.0);
            let mut den = vec![1.0];
            for k in 0..n / 2 {
                let th = PI * (2 * k + 1) as f64 / (2 * n) as f64;
                den = mul(&den, &[1.0, 2.0 * th.cos() * w, w * w]);
            }
            let a = den[1..].to_vec();
            let mut b = vec![0.0; a.len()];
            b[a.len() - 1] = 1e-9 * a[a.len() - 1];
            if let Some(r) = cx.call_with(name, || Rational::new(b, a), |_| vec![]) {
                cx.touch("Rational::passivity", || r.passivity());
                cx.touch("Rational::poles", || r.poles());
            }
        },
    );
    probe(
        cx,
        format!("StateSpace::max_eigen_magnitude, {MAX_STATES} states"),
        &mut |cx, name| {
            let n = MAX_STATES;
            let a = DMatrix::from_fn(n, n, |i, j| {
                if i == j {
                    -1.0 - i as f64
                } else {
                    1e-3 * ((i * 7 + j * 3) % 11) as f64
                }
            });
            let ss = StateSpace::new(
                a,
                DVector::from_element(n, 1.0),
                DVector::from_element(n, 1e-9),
            );
            if let Some(ss) = cx.call_with("StateSpace::new", || ss, |_| vec![]) {
                cx.call(name, || ss.max_eigen_magnitude());
            }
        },
    );
    probe(
        cx,
        "fit_rational_observed at the largest sizes, 0.3 s deadline".into(),
        &mut |cx, name| {
            let o = wheelrail::fit::FitOptions::builder()
                .order(wheelrail::limits::MAX_FIT_ORDER)
                .band_points(wheelrail::limits::MAX_FIT_POINTS - 200)
                .out_of_band_points(100)
                .sk_iterations(wheelrail::limits::MAX_FIT_ITERATIONS)
                .lm_iterations(wheelrail::limits::MAX_FIT_ITERATIONS)
                .starts(64)
                .build();
            if let Some(o) = cx.call("FitOptions::build", || o) {
                let t = TimoshenkoTrack::standard();
                cx.cancellable_with(
                    name,
                    |d| wheelrail::fit::fit_rational_observed(&t, &o, d),
                    |_| vec![],
                );
            }
        },
    );
    probe(
        cx,
        format!("ModalWheel {MAX_MODES} modes: coupled_max_rate"),
        &mut |cx, name| {
            let modes: Vec<WheelMode> = (0..MAX_MODES)
                .filter_map(|k| {
                    WheelMode::builder()
                        .frequency_hz(300.0 + 40.0 * k as f64)
                        .damping_ratio(1e-3)
                        .modal_mass_kg(100.0)
                        .build()
                        .ok()
                })
                .collect();
            if let Some(w) = cx.call_with(
                "ModalWheel::new",
                || ModalWheel::new(600.0, modes),
                |_| vec![],
            ) {
                let s = wheelrail::solver::InteractionSolver::new(
                    w,
                    presets::standard_track_fit(),
                    presets::hertz(),
                    wheelrail::integrate::Rk4::default(),
                );
                cx.call(name, || s.coupled_max_rate(1e5));
            }
        },
    );
    probe(
        cx,
        format!("RoughnessSpectrum {MAX_SPECTRUM_ENTRIES} entries → 121 bands"),
        &mut |cx, name| {
            let n = MAX_SPECTRUM_ENTRIES;
            let w: Vec<f64> = (0..n)
                .map(|i| 1e3 * (1e-9f64 / 1e3).powf(i as f64 / (n - 1) as f64))
                .collect();
            let l = vec![0.0; n];
            if let Some(s) = cx.call("RoughnessSpectrum::new", || RoughnessSpectrum::new(w, l)) {
                let b = BandSet::from_indices(-60, 60).expect("bands");
                cx.call(name, || s.to_frequency_bands(30.0, b));
            }
        },
    );
    probe(
        cx,
        "MatrixCoupling 64 × 64: response".into(),
        &mut |cx, name| {
            let n = 64;
            let m = |s: f64| {
                DMatrix::from_fn(n, n, |i, j| {
                    Complex64::new(if i == j { s } else { 0.01 * s }, 0.1 * s)
                })
            };
            let c = MatrixCoupling::new(m(1e-9), m(2e-9), m(1e-10));
            if let Some(c) = cx.call_with("MatrixCoupling::new", || c, |_| vec![]) {
                let r = DVector::from_element(n, Complex64::new(1e-6, 0.0));
                cx.call_with(name, || c.response(&r), |_| vec![]);
            }
        },
    );
    probe(
        cx,
        "linear and hybrid over 1 mHz – 1 GHz (121 bands), Timoshenko track".into(),
        &mut |cx, name| {
            let track = TimoshenkoTrack::standard();
            let wheel = presets::modal_wheel();
            let b = BandSet::from_indices(-60, 60).expect("bands");
            let r = BandSpectrum::from_levels_db(b, vec![0.0; b.len()], Reference::Displacement)
                .expect("levels");
            if let Some(lc) = cx.call_with(
                "LinearCoupling::from_contact",
                || LinearCoupling::from_contact(&wheel, &track, &presets::hertz(), 1e5),
                |_| vec![],
            ) {
                cx.call(name, || lc.force_spectrum(&r));
                cx.call("hybrid::predict", || hybrid::predict(&r, &lc, &lc));
            }
            let a = Advisor::new(&wheel, &track, presets::hertz()).bands(b);
            cx.call("Advisor::advise", || {
                a.advise(&RoughnessSpectrum::iso3095_limit(), 30.0, 1e5)
            });
        },
    );
    probe(
        cx,
        "Hertz::from_geometry (elliptic integrals), most slender ellipse".into(),
        &mut |cx, name| {
            let g = ContactGeometry::builder()
                .wheel_rolling_radius_m(1e3)
                .rail_transverse_radius_m(1e-3)
                .build();
            if let Some(g) = cx.call("ContactGeometry::build", || g) {
                cx.call_with(
                    name,
                    || Hertz::from_geometry(&g),
                    |h| vec![h.hertz_constant()],
                );
            }
        },
    );
    probe(
        cx,
        "AnalyticalFilter, most elongated patch and largest α, ka just below the asymptote".into(),
        &mut |cx, name| {
            use wheelrail::contact::filter::{AnalyticalFilter, ContactFilter};
            if let Some(f) = cx.call("AnalyticalFilter::new", || {
                AnalyticalFilter::new(1e-6, 1.0, 100.0)
            }) {
                let lambda = 2.0 * PI * 1e-6 / 399.0 * 10f64.powf(-0.05);
                cx.call(name, || {
                    Ok::<f64, wheelrail::Error>(f.band_attenuation_db(lambda))
                });
            }
        },
    );
    probe(
        cx,
        "NoiseModel::from_force_lines at MAX_RADIATION_WORK, with sleepers".into(),
        &mut |cx, name| {
            use wheelrail::radiation::{NoiseModel, Radiation, SleeperRadiation};
            let (wheel, track) = (presets::modal_wheel(), TimoshenkoTrack::standard());
            let lines = wheelrail::limits::MAX_RADIATION_WORK
                / (wheel.modes().len() + wheelrail::limits::RADIATION_LINE_COST);
            let model = NoiseModel::new(
                &wheel,
                &track,
                &presets::hertz(),
                1e5,
                Radiation::reference(),
            )
            .and_then(|m| m.with_sleepers(&track, SleeperRadiation::reference()));
            let (sw, st) = (presets::mass_spring_wheel(), presets::standard_track_fit());
            let simple = LinearCoupling::from_contact(&sw, &st, &presets::hertz(), 1e5);
            if let (Some(m), Some(s)) = (
                cx.call_with("NoiseModel::new", || model, |_| vec![]),
                cx.call_with("LinearCoupling::from_contact", || simple, |_| vec![]),
            ) {
                let f: Vec<f64> = (0..lines).map(|i| 1.0 + i as f64 * 1e-3).collect();
                let ms = vec![1.0; lines];
                cx.call(name, || {
                    m.from_force_lines(&f, &ms, &s, 30.0, BandSet::rolling_noise())
                });
            }
        },
    );
    probe(
        cx,
        "Mattress::filter_from_profiles, 1 m roughness, longest profiles, 0.3 s deadline".into(),
        &mut |cx, name| {
            use wheelrail::contact::Mattress;
            use wheelrail::excitation::SampledProfile;
            let Some(m) = cx.call("Mattress::matched", || {
                Mattress::matched(&presets::hertz(), 1e5)
            }) else {
                return;
            };
            let n = MAX_PROFILE_SAMPLES;
            let s: Vec<f64> = (0..n).map(|i| ((i as f64) * 1e-3).sin()).collect();
            if let Some(p) = cx.call("SampledProfile::new", || SampledProfile::new(0.0, 1e-4, s)) {
                let b = BandSet::new(10.0, 1000.0).expect("bands");
                cx.cancellable_with(
                    name,
                    |d| m.filter_from_profiles_observed(std::slice::from_ref(&p), 1e5, b, d),
                    |_| vec![],
                );
            }
        },
    );
    table
}

fn mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}
