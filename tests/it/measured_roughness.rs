//! Measured-roughness processing (EN 15610 manner) against records whose spectrum is known:
//! sums of sinusoids and synthesised random profiles, within 0.5 dB per band; spikes removed;
//! bad records refused by name.

use std::f64::consts::PI;
use wheelrail::roughness::{
    PaperRoughness, ProfileAnalysis, ProfileAnalysisSpec, RoughnessSpectrum, Verdict,
    ISO3095_LONGEST_M,
};

/// Exact one-third-octave band-centre wavelength of wavenumber band index `x` (1/λ = 1000·10^{x/10}).
fn centre_m(x: i32) -> f64 {
    1.0 / (1000.0 * 10f64.powf(f64::from(x) / 10.0))
}

/// Six sinusoids at band centres from 50 mm to 2.5 mm (4 m segments) with amplitudes from 30 µm down to 0.3 µm
/// and arbitrary phases: each band holds its sinusoid's mean square `A²/2` (within 0.5 dB), the
/// bands between only the Hann window's leakage (60 dB below the loudest), and the longest resolved band follows from the
/// segment length (8 lines per band).
#[test]
fn sum_of_sinusoids_gives_their_band_levels() {
    let dx = 2.5e-4;
    let n = 40_000; // 10 m
    let tones = [
        (-17, 30e-6),
        (-13, 10e-6),
        (-10, 5e-6),
        (-7, 2e-6),
        (-4, 1e-6),
        (-1, 0.3e-6),
    ];
    let r: Vec<f64> = (0..n)
        .map(|i| {
            let x = i as f64 * dx;
            tones
                .iter()
                .enumerate()
                .map(|(j, (b, a))| a * (2.0 * PI * x / centre_m(*b) + 0.7 * j as f64).sin())
                .sum()
        })
        .collect();
    let m = ProfileAnalysis::new(ProfileAnalysisSpec {
        segment_length_m: 4.0,
        ..ProfileAnalysisSpec::default()
    })
    .unwrap()
    .analyse(dx, &r)
    .unwrap();
    let s = m.spectrum();
    for (b, a) in tones {
        let want = 20.0 * (a / 2f64.sqrt() / 1e-6).log10();
        let got = s.level_at_wavelength_db(centre_m(b)).unwrap();
        assert!((got - want).abs() < 0.5, "band {b}: {got} vs {want} dB");
    }
    // the bands between hold only the window's leakage, 60 dB below the loudest tone
    let loudest = 20.0 * (30e-6 / 2f64.sqrt() / 1e-6).log10();
    for (w, l) in s.wavelengths_m().iter().zip(s.levels_db()) {
        if tones
            .iter()
            .all(|(b, _)| (centre_m(*b) / w - 1.0).abs() > 1e-9)
        {
            assert!(*l < loudest - 60.0, "λ {w}: {l} dB");
        }
    }
    // 4 m segments, 0.25 c/m lines: the lowest band with 16 lines is centred at 1/λ ≈ 17 c/m
    assert!(m.longest_resolved_wavelength_m() < 0.058 && m.longest_resolved_wavelength_m() > 0.04);
    assert!((m.segment_length_m() - 4.0).abs() < 1e-9);
    assert_eq!(m.segments(), 4);
    assert_eq!(m.spikes_removed(), 0);
}

/// A random profile synthesised from the ISO 3095 limit and from the paper's moderate roughness
/// (the crate's own synthesis, which sets every band exactly), 131 m at 0.25 mm analysed in 4 m
/// segments (65 with the overlap): the analysis gives the spectrum back within 0.5 dB in every
/// resolved band from 50 mm to 2.5 mm, for three seeds. (Seeds 1–20 also pass; on a 33 m record
/// the longest band's random error reaches 0.5 dB.)
#[test]
fn synthesised_random_profiles_are_recovered() {
    let dx = 2.5e-4;
    let n = 1 << 19; // 131 m
    for (name, spec) in [
        ("ISO 3095", RoughnessSpectrum::iso3095_limit()),
        ("moderate", PaperRoughness::Moderate.spectrum(30.0).unwrap()),
    ] {
        for seed in 1..=3 {
            let r = spec.synthesize_profile(dx, n, seed).unwrap();
            let m = ProfileAnalysis::new(ProfileAnalysisSpec {
                segment_length_m: 4.0,
                ..ProfileAnalysisSpec::default()
            })
            .unwrap()
            .analyse(dx, r.samples())
            .unwrap();
            let mut compared = 0;
            for (w, l) in m
                .spectrum()
                .wavelengths_m()
                .iter()
                .zip(m.spectrum().levels_db())
            {
                // the bands the source covers, away from where it ends
                if *w > 0.16 || *w < 2e-3 {
                    continue;
                }
                let Some(want) = spec.level_at_wavelength_db(*w) else {
                    continue;
                };
                compared += 1;
                assert!(
                    (l - want).abs() < 0.5,
                    "{name} seed {seed}, λ {w}: {l} vs {want}"
                );
            }
            assert!(compared >= 13, "{name}: {compared} bands");
        }
    }
}

/// Spikes (a 50 µm dust particle every metre, one sample wide) are removed and counted; the band
/// levels then match the clean record within 0.1 dB. Without spike removal they do not.
#[test]
fn spikes_are_removed() {
    let dx = 2.5e-4;
    let n = 40_000;
    let clean: Vec<f64> = (0..n)
        .map(|i| 5e-6 * (2.0 * PI * i as f64 * dx / 0.01).sin())
        .collect();
    let mut dirty = clean.clone();
    for i in (2000..n).step_by(4000) {
        dirty[i] -= 50e-6;
    }
    let a = ProfileAnalysis::default();
    let m0 = a.analyse(dx, &clean).unwrap();
    let m1 = a.analyse(dx, &dirty).unwrap();
    assert_eq!(m0.spikes_removed(), 0);
    assert!(m1.spikes_removed() >= 10, "{}", m1.spikes_removed());
    for (l0, l1) in m0
        .spectrum()
        .levels_db()
        .iter()
        .zip(m1.spectrum().levels_db())
    {
        if *l0 > -20.0 {
            assert!((l0 - l1).abs() < 0.1, "{l0} vs {l1}");
        }
    }
    let raw = ProfileAnalysis::new(ProfileAnalysisSpec {
        spike_curvature_per_m: None,
        ..ProfileAnalysisSpec::default()
    })
    .unwrap()
    .analyse(dx, &dirty)
    .unwrap();
    let short = raw.spectrum().level_at_wavelength_db(centre_m(0)).unwrap();
    let short_clean = m0.spectrum().level_at_wavelength_db(centre_m(0)).unwrap();
    assert!(short > short_clean + 10.0, "{short} vs {short_clean}");
}

/// A trolley record as (distance, displacement): uniform spacing accepted, a gap refused; the ISO
/// 3095 comparison of a record at the limit complies within rounding, 6 dB above does not.
#[test]
fn records_and_the_iso_comparison() {
    let dx = 2.5e-4;
    let n = 1 << 16;
    let iso = RoughnessSpectrum::iso3095_limit();
    let below = iso
        .shifted_db(-3.0)
        .unwrap()
        .synthesize_profile(dx, n, 3)
        .unwrap();
    let above = iso
        .shifted_db(6.0)
        .unwrap()
        .synthesize_profile(dx, n, 3)
        .unwrap();
    let x: Vec<f64> = (0..n).map(|i| 10.0 + i as f64 * dx).collect();
    let a = ProfileAnalysis::default();
    let cb = a
        .analyse_record(&x, below.samples())
        .unwrap()
        .compare(&iso)
        .unwrap();
    let ca = a
        .analyse_record(&x, above.samples())
        .unwrap()
        .compare(&iso)
        .unwrap();
    // 2 m segments of a 16 m record assess the bands up to 25 mm: below the limit there, the
    // longer bands not assessed, so the limit is not met; 6 dB above it is exceeded
    let worst_below = cb.worst().expect("bands assessed");
    assert_eq!(cb.verdict(), Verdict::NotAssessed, "worst {worst_below:?}");
    assert!(!cb.complies() && worst_below.excess_db() <= 0.0);
    assert!(cb.not_assessed_m().iter().all(|w| *w > 0.026));
    assert_eq!(ca.verdict(), Verdict::Exceeded);
    assert!((ca.worst().expect("bands assessed").excess_db() - 6.0).abs() < 0.6);
    let mut gap = x.clone();
    for v in gap.iter_mut().skip(100) {
        *v += 0.01;
    }
    let e = a.analyse_record(&gap, below.samples()).unwrap_err();
    assert_eq!(e.parameter(), Some("distance_m"));
}

/// Bad input is refused by name.
#[test]
fn bad_records_are_refused() {
    let a = ProfileAnalysis::default();
    let ok = vec![1e-6; 1000];
    assert_eq!(
        a.analyse(0.0, &ok).unwrap_err().parameter(),
        Some("spacing_m")
    );
    assert_eq!(
        a.analyse(f64::NAN, &ok).unwrap_err().parameter(),
        Some("spacing_m")
    );
    assert_eq!(
        a.analyse(1e-4, &ok[..10]).unwrap_err().parameter(),
        Some("displacement_m")
    );
    let mut nan = ok.clone();
    nan[5] = f64::NAN;
    assert!(a.analyse(1e-4, &nan).is_err());
    let mut big = ok.clone();
    big[7] = 2.0;
    assert_eq!(
        a.analyse(1e-4, &big).unwrap_err().parameter(),
        Some("displacement_m[7]")
    );
    // 1000 samples at 1 m: no band holds 8 lines
    assert!(a.analyse(1.0, &ok).is_err());
    for bad in [
        ProfileAnalysisSpec {
            overlap: 0.95,
            ..Default::default()
        },
        ProfileAnalysisSpec {
            segment_length_m: -1.0,
            ..Default::default()
        },
        ProfileAnalysisSpec {
            spike_curvature_per_m: Some(0.0),
            ..Default::default()
        },
        ProfileAnalysisSpec {
            min_lines_per_band: 0,
            ..Default::default()
        },
    ] {
        assert!(ProfileAnalysis::new(bad).is_err());
    }
}

/// A record whose own roughness exceeds the spike limit (40 µm at 1 mm: curvature ≈ 1600 m⁻¹)
/// is refused instead of being erased and reported as compliant; with spike removal off it is
/// analysed, 43 dB above the ISO 3095 limit at 1 mm.
#[test]
fn spike_removal_does_not_erase_real_roughness() {
    let dx = 2.5e-4;
    let r: Vec<f64> = (0..16_000)
        .map(|i| 40e-6 * (2.0 * PI * i as f64 * dx / 1e-3).sin())
        .collect();
    let e = ProfileAnalysis::default().analyse(dx, &r).unwrap_err();
    assert_eq!(e.parameter(), Some("spike_curvature_per_m"), "{e}");
    let m = ProfileAnalysis::new(ProfileAnalysisSpec {
        spike_curvature_per_m: None,
        ..ProfileAnalysisSpec::default()
    })
    .unwrap()
    .analyse(dx, &r)
    .unwrap();
    let c = m.compare(&RoughnessSpectrum::iso3095_limit()).unwrap();
    let worst = c.worst().expect("bands assessed");
    assert!(
        c.verdict() == Verdict::Exceeded && worst.excess_db() > 40.0,
        "{worst:?}"
    );
}

/// A prime record length (no fast FFT of that size) is analysed in segments of a smooth length.
#[test]
fn prime_record_lengths_are_cheap() {
    let dx = 2.5e-4;
    let n = 40_009; // prime
    let r: Vec<f64> = (0..n).map(|i| 1e-6 * (i as f64 * 0.3).sin()).collect();
    let m = ProfileAnalysis::new(ProfileAnalysisSpec {
        segment_length_m: 1e3,
        ..ProfileAnalysisSpec::default()
    })
    .unwrap()
    .analyse(dx, &r)
    .unwrap();
    let seg = (m.segment_length_m() / dx).round() as usize;
    assert!(seg <= n && seg >= n * 9 / 10, "{seg}");
    let mut k = seg;
    for p in [2, 3, 5] {
        while k.is_multiple_of(p) {
            k /= p;
        }
    }
    assert_eq!(k, 1, "{seg} has a factor other than 2, 3, 5");
}

/// A 5 µm, 50 mm corrugation on a record below the ISO 3095 limit (12 dB above the limit in its
/// band): never reported as met. Segments that resolve the limit's whole range (the
/// default of `wheelrail roughness`) find it exceeded at 50 mm; 2 m segments, which resolve only
/// the bands up to 25 mm, report the 50 mm band not assessed; a record shorter than the
/// segments is one segment of its own length, which leaves the longest bands not assessed.
#[test]
fn a_corrugation_the_segments_do_not_resolve_is_not_assessed_never_met() {
    let dx = 2.5e-4;
    let n = 160_000; // 40 m
    let base = RoughnessSpectrum::iso3095_limit()
        .shifted_db(-6.0)
        .unwrap()
        .synthesize_profile(dx, n, 7)
        .unwrap();
    let r: Vec<f64> = base
        .samples()
        .iter()
        .enumerate()
        .map(|(i, b)| b + 5e-6 * (2.0 * PI * i as f64 * dx / 0.05).sin())
        .collect();
    let near = |w: f64, target: f64| (w / target - 1.0).abs() < 0.02;
    let spec = ProfileAnalysisSpec::default();
    let whole = ProfileAnalysisSpec {
        segment_length_m: spec.segment_length_resolving_m(ISO3095_LONGEST_M).unwrap(),
        ..spec
    };
    let m = ProfileAnalysis::new(whole)
        .unwrap()
        .analyse(dx, &r)
        .unwrap();
    assert!(m.longest_resolved_wavelength_m() >= 0.4 / 1.02);
    let c = m.compare_iso3095().unwrap();
    assert_eq!(c.verdict(), Verdict::Exceeded, "{:?}", c.worst());
    assert!(c.not_assessed_m().is_empty(), "{:?}", c.not_assessed_m());
    let worst = c.worst().unwrap();
    // 5 µm amplitude: 3.54 µm r.m.s., 11.0 dB re 1 µm, against −1.1 dB at 50 mm
    assert!(near(worst.wavelength_m, 0.05), "{worst:?}");
    assert!((worst.excess_db() - 12.1).abs() < 0.5, "{worst:?}");

    let short = ProfileAnalysis::default().analyse(dx, &r).unwrap();
    let c = short.compare_iso3095().unwrap();
    assert_eq!(c.verdict(), Verdict::NotAssessed);
    assert!(c.not_assessed_m().iter().any(|w| near(*w, 0.05)));
    assert!(c.bands().iter().all(|b| !near(b.wavelength_m, 0.05)));

    // 8 m of it, analysed with the segments the whole range needs: one segment of 8 m
    let m = ProfileAnalysis::new(whole)
        .unwrap()
        .analyse(dx, &r[..32_000])
        .unwrap();
    assert_eq!(m.segments(), 1);
    let c = m.compare_iso3095().unwrap();
    assert_ne!(c.verdict(), Verdict::Met);
    assert!(c.not_assessed_m().iter().any(|w| near(*w, 0.4)));
}
