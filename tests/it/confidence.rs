//! The intervals of band levels from random records (issue 25 item 1): the stated 90 % interval
//! covers the true band level in 90 ± 3 % of 1 000 independent seeds, for records whose true
//! band level is known exactly; its width falls as 1/√(bandwidth × duration).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wheelrail::integrate::Rk4;
use wheelrail::linear::LinearCoupling;
use wheelrail::presets;
use wheelrail::roughness::{Amplitudes, PaperRoughness, RoughnessHistory, Synthesis};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::spectrum::{
    chi_squared_offsets_db, lines_per_band, BandEstimate, BandSet, BandSpectrum, EnsembleBands,
    Reference,
};
use wheelrail::wheel::RigidWheel;
use wheelrail::ContactLaw;

/// Gaussian white noise of unit variance (Box–Muller on ChaCha8).
fn white_noise(seed: u64, n: usize) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let (u, v): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
            (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
        })
        .collect()
}

/// The fraction of `trials` in which each band's interval held the true level.
fn coverage(hits: &[usize], trials: usize) -> Vec<f64> {
    hits.iter().map(|&h| h as f64 / trials as f64).collect()
}

#[test]
fn the_interval_of_one_record_covers_white_noise_in_ninety_percent_of_seeds() {
    // 1 Hz lines: the 20 Hz band holds 5 lines (ν = 10), the 1 kHz band 231 (ν = 462)
    let (fs, n, trials) = (4096.0, 4096, 1000);
    let bands = BandSet::new(20.0, 1000.0).unwrap();
    let lines = lines_per_band(n, fs, bands).unwrap();
    // a unit-variance white noise puts 2/N of its variance on each line
    let truth: Vec<f64> = lines
        .iter()
        .map(|&m| 10.0 * (2.0 * m as f64 / n as f64).log10())
        .collect();
    let mut hits = vec![0usize; bands.len()];
    for seed in 0..trials as u64 {
        let e =
            BandEstimate::from_signal(&white_noise(seed, n), fs, bands, Reference::Force).unwrap();
        let inside = e.interval(0.9).unwrap().contains_db(&truth).unwrap();
        for (h, i) in hits.iter_mut().zip(inside) {
            *h += usize::from(i);
        }
    }
    let c = coverage(&hits, trials);
    eprintln!("coverage per band, {trials} seeds: {c:.3?}");
    for (b, c) in bands.bands().zip(&c) {
        assert!((c - 0.9).abs() <= 0.03, "{} Hz: {c}", b.nominal_hz());
    }
}

#[test]
fn the_interval_of_a_gaussian_roughness_covers_its_target_in_ninety_percent_of_seeds() {
    // the crate's synthesis with Gaussian amplitudes: over its whole period a record's band
    // level scatters around the target spectrum exactly as χ² says
    let v = 100.0 / 3.6;
    let (fs, n, trials) = (8192.0, 4096, 1000);
    let bands = BandSet::new(50.0, 2000.0).unwrap();
    let spectrum = PaperRoughness::Moderate.spectrum(v).unwrap();
    let target = spectrum.to_frequency_bands(v, bands).unwrap().levels_db();
    let mut hits = vec![0usize; bands.len()];
    for seed in 0..trials as u64 {
        let s = Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(fs)
            .samples(n)
            .seed(seed)
            .amplitudes(Amplitudes::Gaussian)
            .build()
            .unwrap();
        let r = spectrum.synthesize(&s).unwrap();
        let e = BandEstimate::from_signal(r.samples(), fs, bands, Reference::Displacement).unwrap();
        for (h, i) in hits
            .iter_mut()
            .zip(e.interval(0.9).unwrap().contains_db(&target).unwrap())
        {
            *h += usize::from(i);
        }
    }
    let c = coverage(&hits, trials);
    eprintln!("coverage per band, {trials} seeds: {c:.3?}");
    for (b, c) in bands.bands().zip(&c) {
        assert!((c - 0.9).abs() <= 0.03, "{} Hz: {c}", b.nominal_hz());
    }
}

#[test]
fn the_interval_of_a_linear_run_covers_the_line_by_line_eq3_level() {
    // The time-domain solver with the linearised contact, driven by a periodic Gaussian
    // roughness whose period is the record: after settling the response is periodic, so each
    // force line is eq. 3 at the line's frequency times the roughness line, and the true band
    // mean square is Σ |F/r(f_k)|² E|r_k|² over the band's lines (no band-centre
    // approximation). Within a band the transfer varies, so the χ² interval (which assumes a
    // flat spectrum in the band) may cover a little less than 90 %.
    let v = 100.0 / 3.6;
    let (fs, n, trials) = (16384.0, 4096, 1000);
    let w = 100e3;
    let bands = BandSet::new(63.0, 2000.0).unwrap();
    let spectrum = PaperRoughness::Moderate.spectrum(v).unwrap();
    let wheel = RigidWheel::new(600.0).unwrap();
    let track = presets::standard_track_fit();
    let contact = presets::hertz().linearised(w).unwrap();
    let coupling = LinearCoupling::from_contact(&wheel, &track, &contact, w).unwrap();
    let solver = InteractionSolver::new(&wheel, &track, contact, Rk4::default());
    let settings = RunSettings::builder()
        .preload_n(w)
        .sample_rate_hz(fs)
        .duration_s(n as f64 / fs)
        .settle_s(0.5)
        .build()
        .unwrap();
    // the expected mean square of each line, from a synthesis with deterministic amplitudes
    // (each line's share of its band, which a Gaussian line has on average)
    let synthesis = |seed: u64, a: Amplitudes| {
        Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(fs)
            .samples(n)
            .seed(seed)
            .amplitudes(a)
            .build()
            .unwrap()
    };
    let mean_lines = {
        let r = spectrum
            .synthesize(&synthesis(0, Amplitudes::Deterministic))
            .unwrap();
        wheelrail::spectrum::narrowband_mean_squares(r.samples(), fs).unwrap()
    };
    let force_lines: Vec<f64> = mean_lines
        .0
        .iter()
        .zip(&mean_lines.1)
        .map(|(&f, &p)| {
            if f > 0.0 {
                p * coupling.transfer_hz(f).unwrap().force_n_per_m.norm_sqr()
            } else {
                0.0
            }
        })
        .collect();
    let truth = BandSpectrum::from_lines(&mean_lines.0, &force_lines, bands, Reference::Force)
        .unwrap()
        .levels_db();
    let mut hits = vec![0usize; bands.len()];
    let mut flat_hits = vec![0usize; bands.len()];
    let mut spectra = Vec::with_capacity(trials);
    for seed in 0..trials as u64 {
        let r: RoughnessHistory = spectrum
            .synthesize(&synthesis(seed, Amplitudes::Gaussian))
            .unwrap();
        let sim = solver.run(&r, &settings).unwrap();
        let f: Vec<f64> = sim.force_n().iter().map(|f| f - w).collect();
        let e = BandEstimate::from_signal(&f, fs, bands, Reference::Force).unwrap();
        let shaped =
            BandEstimate::with_expected_lines(e.spectrum().clone(), &mean_lines.0, &force_lines)
                .unwrap();
        for (h, i) in flat_hits
            .iter_mut()
            .zip(e.interval(0.9).unwrap().contains_db(&truth).unwrap())
        {
            *h += usize::from(i);
        }
        for (h, i) in hits
            .iter_mut()
            .zip(shaped.interval(0.9).unwrap().contains_db(&truth).unwrap())
        {
            *h += usize::from(i);
        }
        spectra.push(e.spectrum().clone());
    }
    let c = coverage(&hits, trials);
    let flat = coverage(&flat_hits, trials);
    let mean = |c: &[f64]| c.iter().sum::<f64>() / c.len() as f64;
    eprintln!(
        "coverage per band, {trials} seeds, shaped ν: {c:.3?} (mean {:.4})",
        mean(&c)
    );
    eprintln!(
        "                         flat ν = 2M: {flat:.3?} (mean {:.4})",
        mean(&flat)
    );
    // the ensemble of all seeds estimates the true level to a few hundredths of a dB
    let ens = EnsembleBands::new(&spectra, 0.9).unwrap();
    for ((b, m), t) in bands.bands().zip(ens.mean().levels_db()).zip(&truth) {
        eprintln!(
            "{:>6} Hz: ensemble {m:.3} dB, line-by-line eq. 3 {t:.3} dB",
            b.nominal_hz()
        );
        assert!((m - t).abs() < 0.2, "{} Hz: {m} vs {t}", b.nominal_hz());
    }
    for (b, c) in bands.bands().zip(&c) {
        assert!((c - 0.9).abs() <= 0.03, "{} Hz: {c}", b.nominal_hz());
    }
}

#[test]
fn the_interval_narrows_as_one_over_the_root_of_bandwidth_times_duration() {
    // four times the record: four times the lines, half the width (in the limit of many lines)
    for nu in [100.0, 1000.0, 10_000.0] {
        let (l1, h1) = chi_squared_offsets_db(nu, 0.9).unwrap();
        let (l4, h4) = chi_squared_offsets_db(4.0 * nu, 0.9).unwrap();
        let ratio = (h1 - l1) / (h4 - l4);
        eprintln!(
            "ν = {nu}: width {:.4} dB, at 4ν {:.4} dB, ratio {ratio:.4}",
            h1 - l1,
            h4 - l4
        );
        // the ratio tends to 2 as 1/ν
        assert!((ratio - 2.0).abs() < 2.0 / nu.sqrt(), "{nu}: {ratio}");
    }
    // and the limit itself: 2 z √(2/ν) × 10/ln 10
    let nu = 1e6;
    let (l, h) = chi_squared_offsets_db(nu, 0.9).unwrap();
    let expect = 2.0 * 1.644_853_6 * (2.0 / nu).sqrt() * 10.0 / std::f64::consts::LN_10;
    assert!(((h - l) / expect - 1.0).abs() < 1e-3);
}

#[test]
fn an_ensemble_interval_covers_the_true_level_from_the_spread_alone() {
    // 125 ensembles of 8 white-noise records: the Student-t interval of the mean mean-square
    // (which assumes nothing about χ²) holds the truth in about 90 % of them
    let (fs, n) = (4096.0, 4096);
    let bands = BandSet::new(100.0, 1000.0).unwrap();
    let lines = lines_per_band(n, fs, bands).unwrap();
    let truth: Vec<f64> = lines
        .iter()
        .map(|&m| 10.0 * (2.0 * m as f64 / n as f64).log10())
        .collect();
    let (ensembles, size) = (250, 8);
    let mut hits = 0;
    let mut total = 0;
    for e in 0..ensembles {
        let spectra: Vec<_> = (0..size)
            .map(|k| {
                BandSpectrum::from_signal(
                    &white_noise(10_000 + (e * size + k) as u64, n),
                    fs,
                    bands,
                    Reference::Force,
                )
                .unwrap()
            })
            .collect();
        let ens = EnsembleBands::new(&spectra, 0.9).unwrap();
        for inside in ens.intervals().contains_db(&truth).unwrap() {
            hits += usize::from(inside);
            total += 1;
        }
    }
    let c = hits as f64 / total as f64;
    eprintln!("ensemble coverage {c:.4} over {total} band intervals");
    assert!((c - 0.9).abs() < 0.03, "{c}");
}

/// A small roughness scenario (rigid wheel, fitted track) with `extra` fields.
fn roughness_scenario(extra: &str) -> String {
    format!(
        r#"{{
  "wheel": {{ "rigid": {{ "mass_kg": 600.0 }} }},
  "track": "standard_fit",
  "contact": {{ "hertz": {{ "hertz_constant_n_per_m1_5": 9.41e10 }} }},
  "excitation": {{ "paper_roughness": {{ "case": "moderate", "seed": 3, "amplitudes": "gaussian" }} }},
  "settings": {{ "preload_n": 100000.0, "sample_rate_hz": 16384.0, "duration_s": 0.25, "settle_s": 0.1 }},
  "speed_m_per_s": 27.8,
  "bands": {{ "low_hz": 63.0, "high_hz": 2000.0 }}{extra}
}}"#
    )
}

#[test]
fn a_scenario_compares_like_with_like_and_states_the_scatter() {
    use wheelrail::scenario::Scenario;
    let s = Scenario::from_json(&roughness_scenario(r#", "outputs": { "linear": true }"#)).unwrap();
    let o = s.run().unwrap();
    let iv = o
        .summary()
        .force_interval()
        .expect("a random record has an interval");
    assert_eq!(iv.confidence(), 0.9);
    let c = o.comparison().unwrap();
    // the same run with the linearised contact is the comparison's linearised run, bit for bit
    let lin = Scenario::from_json(&roughness_scenario(
        r#", "linearise_contact": true, "outputs": { "linear": true }"#,
    ))
    .unwrap()
    .run()
    .unwrap();
    assert_eq!(
        o.linearised_force_spectrum().unwrap(),
        lin.summary().force_spectrum()
    );
    for b in c.bands() {
        let d = b.versus_eq3.unwrap();
        // the difference to eq. 3 is the level difference, its interval the record's
        assert!(d.low_db < d.difference_db && d.difference_db < d.high_db);
        assert_eq!(d.significant, d.low_db > 0.0 || d.high_db < 0.0);
        // at r/d0 of a moderate roughness the contact is nearly linear: the exact effect of
        // the non-linearity is far smaller than the record's scatter
        assert!(b.nonlinearity_db.unwrap().abs() < 0.5, "{b:?}");
    }
    // the files carry the intervals and the references
    let run = s.run_any().unwrap();
    let files = run.files().unwrap();
    let find = |n: &str| &files.iter().find(|(name, _)| name == n).unwrap().1;
    assert!(find("force_bands.csv").starts_with(
        "centre_hz,nominal_hz,level_db_re_1n,low_db_re_1n,high_db_re_1n,mean_square_n2\n"
    ));
    assert!(find("linear_comparison.csv").starts_with("centre_hz,nominal_hz,nonlinear_db_re_1n,"));
    assert!(find("summary.json").contains("\"force_interval\""));
}

#[test]
fn an_ensemble_is_the_same_in_parallel_and_serially_and_its_runs_are_the_lone_seeds() {
    use wheelrail::scenario::{AnyOutput, Scenario};
    let s = Scenario::from_json(&roughness_scenario(
        r#", "outputs": { "linear": true, "linearised_run": false }, "ensemble": { "seeds": 6 }"#,
    ))
    .unwrap();
    let pooled = s.run_ensemble().unwrap();
    let AnyOutput::Ensemble(serial) = s.run_any().unwrap().into_output() else {
        panic!("an ensemble scenario runs as an ensemble");
    };
    assert_eq!(pooled, serial);
    assert_eq!(pooled.seeds(), &[3, 4, 5, 6, 7, 8]);
    // realisation k is the scenario run alone at seed 3 + k
    let lone = Scenario::from_json(
        &roughness_scenario(r#", "outputs": { "linear": true, "linearised_run": false }"#)
            .replace("\"seed\": 3", "\"seed\": 7"),
    )
    .unwrap()
    .run()
    .unwrap();
    assert_eq!(&pooled.summaries()[4], lone.summary());
    // the ensemble's mean level is the mean of the realisations' mean squares
    let b = 7;
    let mean = pooled
        .summaries()
        .iter()
        .map(|s| s.force_spectrum().mean_squares()[b])
        .sum::<f64>()
        / 6.0;
    assert!((pooled.force().mean().mean_squares()[b] / mean - 1.0).abs() < 1e-12);
    assert!(pooled.versus_eq3().unwrap().iter().all(Option::is_some));
    // refusals, named
    for (extra, field) in [
        (r#", "ensemble": { "seeds": 1 }"#, "ensemble.seeds"),
        (
            r#", "outputs": { "confidence": 1.0 }"#,
            "outputs.confidence",
        ),
        (
            r#", "outputs": { "confidence": 0.0 }"#,
            "outputs.confidence",
        ),
    ] {
        let e = Scenario::from_json(&roughness_scenario(extra)).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
    let smooth = roughness_scenario(r#", "ensemble": { "seeds": 4 }"#).replace(
        r#"{ "paper_roughness": { "case": "moderate", "seed": 3, "amplitudes": "gaussian" } }"#,
        r#""smooth""#,
    );
    let e = Scenario::from_json(&smooth).unwrap_err();
    assert!(e.to_string().contains("ensemble"), "{e}");
}

#[test]
fn the_a_weighted_interval_of_one_record_covers_the_true_level() {
    // white noise through the A-weighting of its bands: the true A-weighted level is known
    // exactly; the Satterthwaite count is estimated from the record's own bands
    let (fs, n, trials) = (4096.0, 4096, 1000);
    let bands = BandSet::new(50.0, 1600.0).unwrap();
    let lines = lines_per_band(n, fs, bands).unwrap();
    let truth = 10.0
        * bands
            .bands()
            .zip(&lines)
            .map(|(b, &m)| {
                2.0 * m as f64 / n as f64
                    * 10f64.powf(wheelrail::spectrum::a_weighting_db(b.center_hz()) / 10.0)
            })
            .sum::<f64>()
            .log10();
    let mut hits = 0;
    for seed in 0..trials as u64 {
        let e =
            BandEstimate::from_signal(&white_noise(50_000 + seed, n), fs, bands, Reference::Force)
                .unwrap();
        let i = e.a_weighted_interval(0.9).unwrap().unwrap();
        assert!((i.level_db - e.spectrum().a_weighted_db()).abs() < 1e-9);
        hits += usize::from(i.low_db <= truth && truth <= i.high_db);
    }
    let c = hits as f64 / trials as f64;
    eprintln!("A-weighted coverage {c:.3} over {trials} seeds");
    assert!((c - 0.9).abs() <= 0.03, "{c}");
}

#[test]
fn a_sweep_of_ensembles_gives_each_point_its_ensemble() {
    use wheelrail::scenario::{Scenario, Sweep};
    let scenario =
        roughness_scenario(r#", "outputs": { "sound": {} }, "ensemble": { "seeds": 4 }"#);
    let sweep: Sweep = wheelrail::scenario::from_json_str(&format!(
        r#"{{ "scenario": {scenario}, "speeds_m_per_s": [20.0, 27.8] }}"#
    ))
    .unwrap();
    let rows = sweep
        .run_observed(&[0, 1], &wheelrail::observe::Quiet)
        .unwrap();
    let alone = Scenario::from_json(&scenario.replace("27.8", "20.0"))
        .unwrap()
        .run_ensemble()
        .unwrap();
    let r = rows[0];
    assert_eq!(r.realisations, 4);
    let lwa = alone.lwa().unwrap();
    assert_eq!(
        (r.lwa_db, r.lwa_low_db, r.lwa_high_db),
        (
            Some(lwa.level_db),
            Some(lwa.low_db).filter(|l| l.is_finite()),
            Some(lwa.high_db)
        )
    );
    let peak = alone
        .summaries()
        .iter()
        .map(|s| s.peak_force_n())
        .fold(f64::MIN, f64::max);
    assert_eq!(r.peak_force_n, peak);
    // the CSV line reads back
    let back = wheelrail::scenario::SweepRow::from_csv_line(&r.to_csv_line()).unwrap();
    assert_eq!(back, r);
    // one record's interval, without the ensemble, in a row of its own
    let one = Scenario::from_json(&roughness_scenario(r#", "outputs": { "sound": {} }"#))
        .unwrap()
        .run()
        .unwrap();
    let i = one.summary().lwa_interval().unwrap();
    assert!(
        i.low_db < one.summary().lwa_db().unwrap() && one.summary().lwa_db().unwrap() < i.high_db
    );
}

#[test]
fn a_linear_ensemble_agrees_with_the_expectation_of_its_records() {
    // The linearised model over 400 Gaussian seeds: its ensemble mean matches eq. 3 for the
    // records (the synthesis' lines through the Fejér kernel of the record) within the time
    // domain's discretisation (≈ 0.1 dB at 500 Hz at 16 kHz, O(1/f_s²)); the band form of
    // eq. 3 misses by up to 0.35 dB near the track's resonance, which an ensemble would call
    // significant.
    use wheelrail::scenario::Scenario;
    let json = roughness_scenario(
        r#", "linearise_contact": true, "outputs": { "linear": true }, "ensemble": { "seeds": 400 }"#,
    )
    .replace("16384.0", "32768.0");
    let o = Scenario::from_json(&json).unwrap().run_ensemble().unwrap();
    let versus = o.versus_eq3().unwrap();
    let band_form = o.eq3_force_spectrum().unwrap().levels_db();
    let mut significant = 0;
    let mut worst_band_form: f64 = 0.0;
    for ((d, mean), eq3) in versus
        .iter()
        .zip(o.force().mean().levels_db())
        .zip(&band_form)
    {
        let d = d.unwrap();
        eprintln!(
            "{:>6} Hz: ensemble − expectation {:+.3} dB [{:+.3}, {:+.3}], ensemble − band eq. 3 {:+.3} dB",
            d.nominal_hz,
            d.difference_db,
            d.low_db,
            d.high_db,
            mean - eq3
        );
        assert!(d.difference_db.abs() < 0.12, "{d:?}");
        significant += usize::from(d.significant);
        worst_band_form = worst_band_form.max((mean - eq3).abs());
    }
    // a 90 % interval misses 10 % of the time: 1.6 of 16 bands on average
    assert!(significant <= 4, "{significant} significant bands");
    eprintln!("largest ensemble − band-form eq. 3: {worst_band_form:.3} dB");
}
