//! The paper's §2 claims (with the tolerances of docs/validation.md) on a short study, parallel
//! = serial, and the hybrid method's small-roughness limit.

use wheelrail::contact::Hertz;
use wheelrail::hybrid::equivalent_roughness;
use wheelrail::integrate::Rk4;
use wheelrail::linear::{Advisor, LinearCoupling};
use wheelrail::roughness::PaperRoughness;
use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig, StudyResult};
use wheelrail::track::RationalTrack;
use wheelrail::ContactLaw;
use wheelrail::{presets, wheel::RigidWheel};

type Study = RoughnessStudy<RigidWheel, RationalTrack, Hertz, Rk4>;

fn study(seeds: usize) -> Study {
    let config = StudyConfig::builder()
        .duration_s(0.5)
        .settle_s(0.1)
        .seeds(seeds)
        .build()
        .unwrap();
    RoughnessStudy::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
        config,
    )
}

fn cases(v: f64) -> Vec<(PaperRoughness, StudyCase)> {
    let mut out = Vec::new();
    for c in PaperRoughness::ALL {
        for w in presets::PAPER_LOADS_N {
            out.push((c, StudyCase::new(c.spectrum(v).unwrap(), w, v).unwrap()));
        }
    }
    out
}

#[test]
fn paper_section_2_claims() {
    let v = 120.0 / 3.6;
    let cs = cases(v);
    let s = study(1);
    let res: Vec<StudyResult> = s
        .sweep(&cs.iter().map(|c| c.1.clone()).collect::<Vec<_>>())
        .unwrap();
    let get = |c: PaperRoughness, w_kn: f64| {
        cs.iter()
            .zip(&res)
            .find(|((k, case), _)| *k == c && (case.preload_n() - w_kn * 1e3).abs() < 1.0)
            .unwrap()
            .1
    };
    let max_band = |r: &StudyResult| r.difference_db().iter().fold(0.0f64, |m, d| m.max(d.abs()));
    // R3: 7.6 µm — linear ≈ non-linear at every load, every band within 0.5 dB
    for w in [10.0, 15.0, 25.0, 35.0, 50.0, 70.0, 100.0] {
        let r = get(PaperRoughness::Moderate, w);
        assert!(max_band(r) < 0.5, "moderate {w} kN: {} dB", max_band(r));
    }
    // R4: 13.2 µm — deviations only at the two lowest loads
    for w in [25.0, 35.0, 50.0, 70.0, 100.0] {
        assert!(get(PaperRoughness::Intermediate, w).mean_abs_difference_db() <= 0.3);
    }
    for w in [10.0, 15.0] {
        assert!(
            get(PaperRoughness::Intermediate, w).mean_abs_difference_db()
                > get(PaperRoughness::Intermediate, 25.0).mean_abs_difference_db()
        );
    }
    // R5: 25 µm — small for W ≥ 50 kN, significant below
    for w in [50.0, 70.0, 100.0] {
        assert!(
            get(PaperRoughness::Corrugated, w).mean_abs_difference_db() <= 0.7,
            "corrugated {w} kN"
        );
    }
    for w in [10.0, 15.0, 25.0, 35.0] {
        assert!(
            get(PaperRoughness::Corrugated, w).mean_abs_difference_db() >= 1.0,
            "corrugated {w} kN"
        );
    }
    // R6: 50 µm — significant at all loads but 100 kN, decreasing with load
    let ext: Vec<f64> = presets::PAPER_LOADS_N
        .iter()
        .map(|w| get(PaperRoughness::Extreme, w / 1e3).mean_abs_difference_db())
        .collect();
    assert!(ext.windows(2).all(|p| p[1] < p[0]), "{ext:?}");
    assert!(ext[..6].iter().all(|d| *d >= 1.0) && ext[6] < ext[5]);
    // R7/R8: small below r/d0 = 1/3, no contact loss below 0.3, > 1 % by 0.45–0.5, growth above 1/2
    for r in &res {
        if r.ratio() < 1.0 / 3.0 {
            assert!(
                r.mean_abs_difference_db() < 0.4,
                "ratio {}: {}",
                r.ratio(),
                r.mean_abs_difference_db()
            );
        }
        if r.ratio() < 0.3 {
            assert!(
                r.contact_loss_fraction() < 1e-3,
                "ratio {}: loss {}",
                r.ratio(),
                r.contact_loss_fraction()
            );
        }
        if r.ratio() > 0.45 {
            assert!(
                r.contact_loss_fraction() > 0.01,
                "ratio {}: loss {}",
                r.ratio(),
                r.contact_loss_fraction()
            );
        }
        if r.ratio() > 1.0 {
            assert!(r.mean_abs_difference_db() > 1.0);
        }
        // R9: peaks of 2–3.5 W before contact loss sets in
        if r.contact_loss_fraction() == 0.0 && (0.25..=0.35).contains(&r.ratio()) {
            assert!(
                (2.0..=3.5).contains(&r.peak_force_ratio()),
                "ratio {}: peak {}",
                r.ratio(),
                r.peak_force_ratio()
            );
        }
    }
    // the advisor against the time domain
    let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
    let advisor = Advisor::new(&wheel, &track, presets::hertz());
    let agree = cs
        .iter()
        .zip(&res)
        .filter(|((_, c), r)| {
            let a = advisor.advise(c.spectrum(), v, c.preload_n()).unwrap();
            a.linear_within_1_db() == (r.mean_abs_difference_db() < 1.0)
        })
        .count();
    eprintln!("advisor agrees in {agree} of 28 cases");
    assert!(agree >= 25, "advisor agrees in only {agree} of 28 cases");
}

#[test]
fn parallel_equals_serial() {
    let v = 100.0 / 3.6;
    let cs: Vec<StudyCase> = cases(v).into_iter().step_by(5).map(|c| c.1).collect();
    let s = study(2);
    let serial = s.sweep_serial(&cs).unwrap();
    assert_eq!(s.sweep(&cs).unwrap(), serial);
    // the sweeps' points reuse one another's buffers and FFT plans; a point run alone has its own
    for (i, (c, r)) in cs.iter().zip(&serial).enumerate() {
        assert_eq!(s.run_case(c, i).unwrap(), *r, "point {i}");
    }
}

/// At small roughness the non-linear force maps back to the input roughness (hybrid method).
#[test]
fn equivalent_roughness_equals_input_at_small_roughness() {
    let v = 100.0 / 3.6;
    let w = 100e3;
    let s = study(1);
    let hertz = presets::hertz();
    let d0 = hertz.static_compression(w).unwrap();
    let spectrum = PaperRoughness::Moderate
        .spectrum(v)
        .unwrap()
        .scaled_to_rms(0.05 * d0, v, 250.0, 5000.0)
        .unwrap();
    let r = s
        .run_case(&StudyCase::new(spectrum.clone(), w, v).unwrap(), 0)
        .unwrap();
    let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
    let simple = LinearCoupling::from_contact(&wheel, &track, &hertz, w).unwrap();
    let req = equivalent_roughness(r.nonlinear(), &simple).unwrap();
    let bands = s.config().bands();
    let input = spectrum.to_frequency_bands(v, bands).unwrap();
    for (d, b) in req.difference_db(&input).unwrap().iter().zip(bands.bands()) {
        assert!(d.abs() < 0.5, "{} Hz: {d} dB", b.nominal_hz());
    }
}

#[test]
fn unresolvable_bands_are_refused() {
    use wheelrail::roughness::Synthesis;
    use wheelrail::spectrum::BandSet;
    use wheelrail::Error;
    let name = |e: Error| match e {
        Error::InvalidInput { name, .. } | Error::InvalidParameter { name, .. } => name,
        e => panic!("{e}"),
    };
    let e = StudyConfig::builder()
        .sample_rate_hz(8000.0)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("Nyquist"), "{e}");
    // a record too short for the 50 Hz band: the duration is what to change
    let e = StudyConfig::builder()
        .sample_rate_hz(32768.0)
        .duration_s(1e-3)
        .build()
        .unwrap_err();
    assert_eq!(name(e), "duration_s");
    // a synthesis band that the record gives no line would lose its energy
    let e = StudyConfig::builder()
        .duration_s(0.25)
        .synthesis_bands(BandSet::new(1.0, 5000.0).unwrap())
        .build()
        .unwrap_err();
    assert_eq!(name(e), "duration_s");
    // the same for a synthesis of its own: 16 samples at 20.48 kHz hold lines 1280 Hz apart
    let e = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(20480.0)
        .samples(16)
        .bands(BandSet::new(50.0, 5000.0).unwrap())
        .build()
        .unwrap_err();
    assert_eq!(name(e), "samples");
    // the default bands start at the first line and synthesise
    let s = Synthesis::builder()
        .speed_m_per_s(30.0)
        .sample_rate_hz(20480.0)
        .samples(16)
        .build()
        .unwrap();
    let r = PaperRoughness::Corrugated
        .spectrum(30.0)
        .unwrap()
        .synthesize(&s)
        .unwrap();
    assert!(r.rms_m() > 0.0);
}

/// A sweep returns the error of its lowest failing point, in parallel as serially.
#[test]
fn a_failing_sweep_reports_its_lowest_failing_point() {
    let v = 100.0 / 3.6;
    let s = study(1);
    let mut cs: Vec<StudyCase> = cases(v).into_iter().take(6).map(|c| c.1).collect();
    // points 2 and 4 carry a roughness too large for the synthesis (above ±1 m)
    let huge = PaperRoughness::Moderate
        .spectrum(v)
        .unwrap()
        .shifted_db(110.0)
        .unwrap();
    cs[4] = StudyCase::new(huge.clone(), 50e3, v).unwrap();
    cs[2] = StudyCase::new(huge.shifted_db(1.0).unwrap(), 50e3, v).unwrap();
    let serial = s.sweep_serial(&cs).unwrap_err();
    for _ in 0..3 {
        assert_eq!(s.sweep(&cs).unwrap_err(), serial);
    }
}

/// R10/R11: the contact force per unit roughness `|1/S|` peaks near the track's anti-resonance
/// (≈ 250 Hz) and again at 0.9–1.5 kHz, and above 1 kHz the contact spring dominates
/// (`|α_c| > |α_w + α_r|`), so that the contact deflection follows the roughness.
#[test]
fn where_the_contact_force_peaks() {
    use wheelrail::system::Receptance;
    let wheel = RigidWheel::default();
    let track = presets::standard_track_fit();
    let k_h = presets::hertz().linear_stiffness(50e3).unwrap();
    let c = LinearCoupling::new(&wheel, &track, k_h).unwrap();
    let f: Vec<f64> = (0..2000)
        .map(|i| 50.0 * 100f64.powf(i as f64 / 1999.0))
        .collect();
    let g: Vec<f64> = f
        .iter()
        .map(|f| c.transfer_hz(*f).unwrap().force_n_per_m.norm())
        .collect();
    let peaks: Vec<f64> = (1..f.len() - 1)
        .filter(|&i| g[i] > g[i - 1] && g[i] > g[i + 1])
        .map(|i| f[i])
        .collect();
    eprintln!("peaks of |F/r| at {peaks:?} Hz");
    assert!(
        peaks.iter().any(|p| (180.0..=300.0).contains(p)),
        "{peaks:?}"
    );
    assert!(
        peaks.iter().any(|p| (900.0..=1500.0).contains(p)),
        "{peaks:?}"
    );
    let above: Vec<&f64> = f.iter().filter(|f| **f > 1000.0).collect();
    let dominated = above
        .iter()
        .filter(|f| 1.0 / k_h > (wheel.receptance_hz(***f) + track.receptance_hz(***f)).norm())
        .count();
    assert!(dominated as f64 > 0.9 * above.len() as f64);
}
