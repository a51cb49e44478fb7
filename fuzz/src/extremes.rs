//! Subnormal, tiny and near-`f64::MAX` speeds, preloads and frequencies (7.4e-309, 5e-324,
//! `f64::MIN_POSITIVE`, 1.7e308, ω = 5e-324 …) for every entry point that takes one, each
//! error checked to name the parameter the caller passed.

use crate::composite::{OMEGAS, PRELOADS, SPEEDS};
use crate::cx::Cx;
use std::f64::consts::PI;
use wheelrail::linear::{Advisor, LinearCoupling};
use wheelrail::presets;
use wheelrail::roughness::{PaperRoughness, RoughnessSpectrum, Synthesis};
use wheelrail::spectrum::BandSet;
use wheelrail::track::{DiscreteTrack, TimoshenkoTrack, TransferReceptance};

/// The family: one kind of argument at an extreme value through every entry point taking it.
pub fn extremes(cx: &mut Cx) {
    match cx.pick(&[0, 1, 2, 2, 3]) {
        0 => {
            let v = cx_pick_speed(cx);
            speeds(cx, v)
        }
        1 => {
            let p = cx_pick_load(cx);
            preloads(cx, p)
        }
        2 => {
            let w = cx_pick_omega(cx);
            omegas(cx, w)
        }
        _ => discrete_direct(cx),
    }
}

fn cx_pick_speed(cx: &mut Cx) -> f64 {
    cx.extreme(0.85, &SPEEDS, 30.0)
}
fn cx_pick_load(cx: &mut Cx) -> f64 {
    cx.extreme(0.85, &PRELOADS, 1e5)
}
fn cx_pick_omega(cx: &mut Cx) -> f64 {
    cx.extreme(0.85, &OMEGAS, 2.0 * PI * 800.0)
}

/// Every entry point taking a train speed.
fn speeds(cx: &mut Cx, v: f64) {
    use wheelrail::excitation::{ProfileAtSpeed, SampledProfile};
    let case = cx.pick(&[PaperRoughness::Moderate, PaperRoughness::Corrugated]);
    cx.naming(&["speed_m_per_s", "roughness spectrum"])
        .call("PaperRoughness::spectrum", || case.spectrum(v));
    cx.naming(&["reference_speed_m_per_s", "roughness spectrum"])
        .call("PaperRoughness::fixed_at", || case.fixed_at(v));
    let r = RoughnessSpectrum::iso3095_limit();
    let b = BandSet::rolling_noise();
    cx.naming(&["speed_m_per_s"])
        .call("RoughnessSpectrum::to_frequency_bands", || {
            r.to_frequency_bands(v, b)
        });
    cx.naming(&["speed_m_per_s"])
        .call("RoughnessSpectrum::to_frequency_bands_conserving", || {
            r.to_frequency_bands_conserving(v, b)
        });
    cx.naming(&["speed_m_per_s", "low_hz", "high_hz"])
        .call("RoughnessSpectrum::rms_m", || r.rms_m(v, 250.0, 5000.0));
    let sb = Synthesis::builder()
        .speed_m_per_s(v)
        .sample_rate_hz(20_480.0)
        .samples(4096);
    if let Some(s) = cx
        .naming(&["speed_m_per_s"])
        .call("Synthesis::build", || sb.build())
    {
        cx.call("RoughnessSpectrum::synthesize", || r.synthesize(&s));
    }
    if let Ok(p) = SampledProfile::new(0.0, 1e-3, vec![1e-6; 100]) {
        cx.naming(&["speed_m_per_s"]).call_with(
            "ProfileAtSpeed::new",
            || ProfileAtSpeed::new(p, v, 0.0),
            |e| vec![e.end_time_s()],
        );
    }
    let pb = wheelrail::defect::Passage::builder()
        .speed_m_per_s(v)
        .duration_s(0.01);
    cx.naming(&["speed_m_per_s"])
        .call("Passage::build", || pb.build());
    let (w, t) = (presets::mass_spring_wheel(), presets::standard_track());
    let a = Advisor::new(&w, &t, presets::hertz());
    cx.naming(&["speed_m_per_s", "preload_n"])
        .call("Advisor::advise", || a.advise(&r, v, 1e5));
    cx.naming(&["speed_m_per_s", "preload_n"]).call_with(
        "StudyCase::new",
        || wheelrail::study::StudyCase::new(r.clone(), 1e5, v),
        |c| vec![c.speed_m_per_s()],
    );
    noise_at_speed(cx, v);
}

fn noise_at_speed(cx: &mut Cx, v: f64) {
    use wheelrail::radiation::{NoiseModel, Radiation};
    let (w, t) = (presets::modal_wheel(), TimoshenkoTrack::standard());
    let Ok(m) = NoiseModel::new(&w, &t, &presets::hertz(), 1e5, Radiation::reference()) else {
        return;
    };
    let r = RoughnessSpectrum::iso3095_limit();
    let b = BandSet::rolling_noise();
    if let Some(sp) = cx
        .naming(&["speed_m_per_s"])
        .call("NoiseModel::rolling_noise", || m.rolling_noise(&r, v, b))
    {
        cx.naming(&["window_s", "speed_m_per_s", "spacing_m", "sound power"])
            .call("SoundPower::spacing_average_lwa_db", || {
                sp.spacing_average_lwa_db(0.125, v, 20.0)
            });
    }
}

/// Every entry point taking a static load.
fn preloads(cx: &mut Cx, p: f64) {
    use wheelrail::radiation::{NoiseModel, Radiation};
    use wheelrail::solver::{InteractionSolver, RunSettings};
    let (w, t) = (presets::mass_spring_wheel(), presets::standard_track());
    cx.naming(&["preload_n"]).call_with(
        "LinearCoupling::from_contact",
        || LinearCoupling::from_contact(&w, &t, &presets::hertz(), p),
        |l| vec![l.contact_receptance_m_per_n()],
    );
    let s = InteractionSolver::new(
        presets::mass_spring_wheel(),
        presets::standard_track_fit(),
        presets::hertz(),
        wheelrail::integrate::Rk4::default(),
    );
    cx.naming(&["preload_n"])
        .call("InteractionSolver::coupled_max_rate", || {
            s.coupled_max_rate(p)
        });
    cx.naming(&["preload_n"]).call_with(
        "InteractionSolver::linearised",
        || s.linearised(p),
        |_| vec![],
    );
    let b = RunSettings::builder()
        .preload_n(p)
        .sample_rate_hz(20_000.0)
        .duration_s(0.01);
    if let Some(st) = cx
        .naming(&["preload_n"])
        .call("RunSettings::build", || b.build())
    {
        cx.cancellable("InteractionSolver::run_with(Peak)", |d| {
            s.run_with(
                &wheelrail::excitation::Smooth,
                &st,
                wheelrail::solver::PeakRecorder::default(),
                d,
            )
        });
        let p2 = cx.pick(&PRELOADS);
        cx.naming(&["preload_n"])
            .call("RunSettings::with_preload_n", || st.with_preload_n(p2));
    }
    let a = Advisor::new(&w, &t, presets::hertz());
    let r = RoughnessSpectrum::iso3095_limit();
    cx.naming(&["speed_m_per_s", "preload_n"])
        .call("Advisor::advise", || a.advise(&r, 30.0, p));
    let (mw, tt) = (presets::modal_wheel(), TimoshenkoTrack::standard());
    let Some(m) = cx.naming(&["preload_n"]).call_with(
        "NoiseModel::new",
        || NoiseModel::new(&mw, &tt, &presets::hertz(), p, Radiation::reference()),
        |_| vec![],
    ) else {
        return;
    };
    let Ok(simple) = LinearCoupling::from_contact(&w, &t, &presets::hertz(), 1e5) else {
        return;
    };
    let force: Vec<f64> = (0..4096)
        .map(|i| 1e5 + 1e3 * (i as f64 * 0.3).sin())
        .collect();
    cx.naming(&["force_n", "sample_rate_hz", "preload_n", "speed_m_per_s"])
        .call("NoiseModel::from_force_record", || {
            m.from_force_record(&force, 20_000.0, p, &simple, 30.0, BandSet::rolling_noise())
        });
}

/// Every entry point taking a frequency.
fn omegas(cx: &mut Cx, w: f64) {
    let c = |a: &wheelrail::num_complex::Complex64| vec![a.re, a.im];
    let d = DiscreteTrack::standard();
    let x = cx.extreme(0.3, &[f64::INFINITY, f64::NEG_INFINITY, f64::NAN, 1e7], 0.3);
    cx.naming(&["omega_rad_per_s", "position_m"]).call_with(
        "DiscreteTrack::receptance_at",
        || d.receptance_at(w, x),
        c,
    );
    cx.naming(&["omega_rad_per_s", "load_m", "response_m"])
        .call_with(
            "DiscreteTrack::transfer_receptance",
            || d.transfer_receptance(w, 0.0, x),
            c,
        );
    cx.naming(&["omega_rad_per_s", "foundation"])
        .call("DiscreteTrack::decay_rate_db_per_m", || {
            d.decay_rate_db_per_m(w)
        });
    let t = TimoshenkoTrack::standard();
    cx.naming(&["omega_rad_per_s", "load_m", "response_m"])
        .call_with(
            "TimoshenkoTrack::transfer_receptance_m_per_n",
            || t.transfer_receptance_m_per_n(w, 0.0, x),
            c,
        );
    if let Ok(p) = wheelrail::track::PinJointedTrack::new(
        wheelrail::track::Rail::uic60(),
        wheelrail::track::Foundation::standard_ballasted(),
        wheelrail::track::BeamTheory::Timoshenko,
    ) {
        cx.naming(&["omega_rad_per_s", "distance_m", "track"])
            .call_with(
                "PinJointedTrack::receptance_at",
                || p.receptance_at(w, x),
                c,
            );
    }
    let (wh, tr) = (presets::mass_spring_wheel(), presets::standard_track());
    if let Ok(lc) = LinearCoupling::new(&wh, &tr, 1.4e9) {
        cx.naming(&["omega", "omega_rad_per_s", "receptances"])
            .call_with(
                "LinearCoupling::transfer",
                || lc.transfer(w),
                |t| vec![t.force_n_per_m.re, t.force_n_per_m.im],
            );
        let f = w / (2.0 * PI);
        cx.naming(&["f_hz", "omega", "omega_rad_per_s", "receptances"])
            .call_with(
                "LinearCoupling::transfer_hz",
                || lc.transfer_hz(f),
                |t| vec![t.force_n_per_m.re],
            );
    }
    if let Ok(tt) = wheelrail::lateral::TorsionTrack::builder().build() {
        cx.naming(&["omega_rad_per_s"])
            .call("TorsionTrack::decay_rate_db_per_m", || {
                tt.decay_rate_db_per_m(w)
            });
    }
    let f = w / (2.0 * PI);
    cx.naming(&["amplitude_m", "frequency_hz"])
        .call("Sinusoid::new", || {
            wheelrail::excitation::Sinusoid::new(1e-6, f)
        });
    cx.naming(&["frequency_hz", "f_hz"])
        .call("ThirdOctaveBand::from_frequency_hz", || {
            wheelrail::spectrum::ThirdOctaveBand::from_frequency_hz(f)
        });
}

/// The direct (dense) transfer receptance of a discrete track: the outside harness's
/// `(6000 rad/s, 0, 0.3 m, 1000 supports)` one time in three, else other sizes.
fn discrete_direct(cx: &mut Cx) {
    let d = DiscreteTrack::standard();
    // the larger sizes take seconds (the outside harness's case 7-8 s): drawn rarely
    let (w, n) = if cx.coin(0.05) {
        (6000.0, 1000)
    } else if cx.coin(0.03) {
        (
            cx.extreme(0.3, &OMEGAS, 6000.0),
            cx.pick(&[600, 2048, 2049]),
        )
    } else {
        (
            cx.extreme(0.3, &OMEGAS, 6000.0),
            cx.pick(&[16, 64, 128, 256]),
        )
    };
    let x = cx.extreme(0.2, &[1e6, -1e6, 5e-324], 0.3);
    cx.naming(&[
        "omega_rad_per_s",
        "load_m",
        "response_m",
        "supports_each_side",
    ])
    .call_with(
        "DiscreteTrack::transfer_receptance_direct",
        || d.transfer_receptance_direct(w, 0.0, x, n),
        |a| vec![a.re, a.im],
    );
}
