//! Wheel flats and rail joints in the time domain: the paper's §3.1 claims (with the test
//! tolerances of docs/validation.md), sample-rate convergence of the peak force, and consistency
//! checks.

use crate::common::{settings, settled};
use wheelrail::defect::{Passage, RailJoint, WheelFlat};
use wheelrail::integrate::Rk4;
use wheelrail::presets;
use wheelrail::solver::{InteractionSolver, Simulation};
use wheelrail::wheel::{MassSpringWheel, RigidWheel};

const W: f64 = 100e3;

fn run_flat(flat: &WheelFlat, kmh: f64, fs: f64) -> Simulation {
    let v = kmh / 3.6;
    let centre = 0.02 + 0.5 * flat.length_m() / v;
    let duration = centre + 0.03;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(centre)
        .duration_s(duration + 0.01)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let exc = flat.excitation(&pass).unwrap();
    InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    )
    .run(&exc, &settings(W, fs, duration))
    .unwrap()
}

fn loses_contact(s: &Simulation) -> bool {
    s.min_force_n() <= 0.0
}

fn episodes(s: &Simulation) -> usize {
    let n = s
        .force_n()
        .windows(2)
        .filter(|w| w[0] > 0.0 && w[1] <= 0.0)
        .count();
    assert_eq!(n as u64, s.summary().loss_episodes());
    n
}

fn new_flat(depth_m: f64) -> WheelFlat {
    WheelFlat::builder()
        .depth_m(depth_m)
        .wheel_radius_m(presets::WHEEL_RADIUS_M)
        .build()
        .unwrap()
}

fn rounded_flat(depth_m: f64, length_m: f64) -> WheelFlat {
    WheelFlat::builder()
        .depth_m(depth_m)
        .wheel_radius_m(presets::WHEEL_RADIUS_M)
        .rounded_length_m(length_m)
        .build()
        .unwrap()
}

#[test]
fn new_2mm_flat_claims() {
    let f = new_flat(2e-3);
    // F2: full unloading first at about 30 km/h
    assert!(!loses_contact(&run_flat(&f, 25.0, 200e3)));
    assert!(loses_contact(&run_flat(&f, 35.0, 200e3)));
    // F3: peak ≈ 4 W at 30 km/h
    let p30 = run_flat(&f, 30.0, 200e3).peak_force_n() / W;
    assert!((p30 - 4.0).abs() <= 0.5, "peak at 30 km/h: {p30} W");
    // F4: at 80 km/h a second loss of contact, the second impact much smaller; first impact
    // 2.5–4 ms after the flat's entry
    let s = run_flat(&f, 80.0, 200e3);
    assert_eq!(episodes(&s), 2);
    let entry = 0.02;
    let i_peak = s
        .force_n()
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    let t_peak = s.time_s(i_peak) - entry;
    assert!((s.summary().peak_time_s() - s.time_s(i_peak)).abs() < 1e-12);
    assert!(
        (2.5e-3..=4e-3).contains(&t_peak),
        "first impact at {t_peak} s"
    );
    // the second impact: the largest force after the second loss of contact ends
    let f = s.force_n();
    let zeros: Vec<usize> = (1..s.len())
        .filter(|&i| f[i - 1] <= 0.0 && f[i] > 0.0)
        .collect();
    let second = f[zeros[1]..].iter().copied().fold(0.0, f64::max);
    assert!(
        second < 0.5 * s.peak_force_n(),
        "second impact {second} vs {}",
        s.peak_force_n()
    );
}

#[test]
fn rounded_2mm_flat_onset_and_lower_peak() {
    let rounded = rounded_flat(2e-3, 0.121);
    // F5: loss of contact first at about 50 km/h (40–55)
    assert!(!loses_contact(&run_flat(&rounded, 40.0, 200e3)));
    assert!(loses_contact(&run_flat(&rounded, 55.0, 200e3)));
    // the peak falls as the flat is rounded (same depth, longer)
    let p = |f: &WheelFlat| run_flat(f, 30.0, 200e3).peak_force_n();
    let new = new_flat(2e-3);
    let longer = rounded_flat(2e-3, 0.16);
    assert!(p(&new) > p(&rounded) && p(&rounded) > p(&longer));
}

/// The peak force settles with the sample rate (reported in the issue note).
#[test]
fn peak_force_converges_with_sample_rate() {
    let f = new_flat(2e-3);
    let reference = run_flat(&f, 50.0, 1.6e6).peak_force_n();
    let mut settled = None;
    for fs in [25e3, 50e3, 100e3, 200e3, 400e3] {
        let p = run_flat(&f, 50.0, fs).peak_force_n();
        let err = (p / reference - 1.0).abs();
        eprintln!(
            "fs = {fs:>9} Hz: peak {p:.1} N, {:.3} % from the 1.6 MHz run",
            100.0 * err
        );
        if err < 0.01 && settled.is_none() {
            settled = Some(fs);
        }
        if fs >= 200e3 {
            assert!(err < 0.01, "not settled at {fs} Hz: {err}");
        }
    }
    eprintln!("settles to 1 % at {settled:?} Hz");
}

#[test]
fn no_contact_loss_counted_where_the_force_stays_positive() {
    let f = new_flat(1e-3);
    let s = run_flat(&f, 10.0, 100e3);
    assert!(s.min_force_n() > 0.0);
    assert_eq!(s.contact_loss_fraction(), 0.0);
    let s = run_flat(&f, 80.0, 100e3);
    assert!(s.min_force_n() == 0.0 && s.contact_loss_fraction() > 0.0);
}

fn run_joint(j: &RailJoint, kmh: f64) -> Simulation {
    let v = kmh / 3.6;
    let arrival = 0.6 / v;
    let duration = arrival + 0.05;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival)
        .duration_s(duration)
        .spacing_m(5e-5)
        .build()
        .unwrap();
    let exc = j.excitation(&pass, presets::WHEEL_RADIUS_M).unwrap();
    InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    )
    .run(&exc, &settings(W, 100e3, duration))
    .unwrap()
}

/// J2/J3: step-up peaks grow with height and speed; step-down peaks barely change with speed.
#[test]
fn joint_trends() {
    let up = |h: f64| {
        RailJoint::builder()
            .gap_m(7e-3)
            .step_up_m(h)
            .build()
            .unwrap()
    };
    let p = |j: &RailJoint, v: f64| run_joint(j, v).peak_force_n();
    assert!(p(&up(1e-3), 100.0) < p(&up(2e-3), 100.0));
    assert!(p(&up(2e-3), 50.0) < p(&up(2e-3), 150.0));
    let down = RailJoint::builder()
        .gap_m(7e-3)
        .step_up_m(-2e-3)
        .build()
        .unwrap();
    let (lo, hi) = (p(&down, 50.0), p(&down, 150.0));
    assert!((hi / lo - 1.0).abs() < 0.15, "step-down peak {lo} → {hi}");
}

/// M2 (§5): at a 5 mm dipped joint with a 1 mm step-up, 80 km/h, the 12-mode wheel and the
/// rigid mass give nearly the same peak force, and the hybrid method corrects the mass wheel's
/// force spectrum towards the modal wheel's.
#[test]
fn modal_wheel_at_a_dipped_joint_and_the_hybrid_correction() {
    use wheelrail::hybrid;
    use wheelrail::linear::LinearCoupling;
    use wheelrail::spectrum::BandSet;
    use wheelrail::wheel::{ModalWheel, WheelModel};
    let joint = RailJoint::builder()
        .gap_m(7e-3)
        .step_up_m(1e-3)
        .dip_depth_m(5e-3)
        .build()
        .unwrap();
    let v = 80.0 / 3.6;
    let settle = 0.8 / v;
    let arrival = settle + 0.025;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival)
        .duration_s(arrival + 0.125)
        .spacing_m(5e-5)
        .build()
        .unwrap();
    let exc = joint.excitation(&pass, presets::WHEEL_RADIUS_M).unwrap();
    let settings = settled(W, 102_400.0, 0.125, settle);
    let modal = ModalWheel::synthetic_freight();
    let mass = RigidWheel::new(modal.total_mass_kg()).unwrap();
    let track = presets::standard_track_fit();
    let sm = InteractionSolver::new(
        modal.clone(),
        track.clone(),
        presets::hertz(),
        Rk4::default(),
    )
    .run(&exc, &settings)
    .unwrap();
    let sr = InteractionSolver::new(mass, track.clone(), presets::hertz(), Rk4::default())
        .run(&exc, &settings)
        .unwrap();
    assert!((sr.peak_force_n() / sm.peak_force_n() - 1.0).abs() < 0.05);
    let bands = BandSet::rolling_noise();
    let (fm, fr) = (
        sm.force_band_spectrum(bands).unwrap(),
        sr.force_band_spectrum(bands).unwrap(),
    );
    let simple = LinearCoupling::from_contact(&mass, &track, &presets::hertz(), W).unwrap();
    let detailed = LinearCoupling::from_contact(&modal, &track, &presets::hertz(), W).unwrap();
    let corrected = hybrid::predict(&fr, &simple, &detailed)
        .unwrap()
        .force()
        .clone();
    let mean = |d: Vec<f64>| d.iter().map(|x| x.abs()).sum::<f64>() / d.len() as f64;
    let before = mean(fr.difference_db(&fm).unwrap());
    let after = mean(corrected.difference_db(&fm).unwrap());
    eprintln!("mean |ΔL| against the modal wheel: mass {before:.2} dB, corrected {after:.2} dB");
    assert!(after < 1.0 && after < 0.5 * before);
}

/// The physical order-8 fit runs like the order-4 one: a 2 mm flat at 30 km/h over two
/// revolutions, the track settles between the impacts (no slow, lightly damped pole) and the peak
/// forces agree.
#[test]
fn order_8_track_settles_between_impacts_like_order_4() {
    use wheelrail::fit::FitOptions;
    use wheelrail::track::{RationalTrack, TimoshenkoTrack};
    let t = TimoshenkoTrack::standard();
    let v = 30.0 / 3.6;
    let period = 2.0 * std::f64::consts::PI * presets::WHEEL_RADIUS_M / v;
    let arrival = 0.05;
    let duration = arrival + 2.0 * period;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival)
        .duration_s(duration + 0.01)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let exc = new_flat(2e-3).excitation(&pass).unwrap();
    let fs = 100e3;
    let mut peaks = Vec::new();
    for order in [4, 8] {
        let (track, report) =
            RationalTrack::fit(&t, &FitOptions::builder().order(order).build().unwrap()).unwrap();
        assert!(report.is_passive() && report.static_error().abs() < 0.05);
        let sim = InteractionSolver::new(
            MassSpringWheel::default(),
            &track,
            presets::hertz(),
            Rk4::default(),
        )
        .run(&exc, &settings(W, fs, duration))
        .unwrap();
        let x0 = sim.rail_displacement_m()[0];
        let (a, b) = (
            ((arrival + 0.4 * period) * fs) as usize,
            ((arrival + 0.95 * period) * fs) as usize,
        );
        let ring = sim.rail_displacement_m()[a..b]
            .iter()
            .map(|x| (x - x0).abs())
            .fold(0.0, f64::max);
        let f_dev = sim.force_n()[a..b]
            .iter()
            .map(|f| (f - W).abs())
            .fold(0.0, f64::max);
        eprintln!("order {order}: peak {:.3} W, between impacts |x_r − x_r0| ≤ {:.3} µm, |F − W| ≤ {f_dev:.1} N", sim.peak_force_n() / W, ring * 1e6);
        assert!(
            ring < 0.1e-6 && f_dev < 50.0,
            "order {order}: rings by {ring:e} m, {f_dev} N"
        );
        peaks.push(sim.peak_force_n());
    }
    assert!((peaks[1] / peaks[0] - 1.0).abs() < 0.05, "{peaks:?}");
}

/// The hybrid method on a pin-jointed rail (the paper's §4): the equivalent roughness of a run
/// over a small dipped joint (a linear contact) taken with the pin-jointed receptance the run
/// used gives back the joint's own profile spectrum; taken with the continuous track's it is
/// several dB off — the correction the paper says the hybrid method needs at a joint.
#[test]
fn pin_jointed_equivalent_roughness_recovers_the_joint() -> wheelrail::Result<()> {
    use wheelrail::defect::{Passage, RailJoint};
    use wheelrail::excitation::Excitation;
    use wheelrail::linear::LinearCoupling;
    use wheelrail::solver::{InteractionSolver, RunSettings};
    use wheelrail::spectrum::{narrowband_mean_squares, BandSet, BandSpectrum, Reference};
    use wheelrail::track::{PinJointedTrack, RationalTrack};
    use wheelrail::wheel::RigidWheel;
    let w = 100e3;
    let (pin, _) = RationalTrack::fit(
        &PinJointedTrack::standard().at(0.0)?,
        &wheelrail::fit::FitOptions::builder()
            .low_hz(20.0)
            .order(6)
            .build()?,
    )?;
    let joint = RailJoint::builder().gap_m(7e-3).dip_depth_m(5e-5).build()?;
    let v = 100.0 / 3.6;
    let settle = (joint.dip_length_m() + 0.3) / v;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(settle + 0.025)
        .duration_s(settle + 0.15)
        .spacing_m(5e-5)
        .build()?;
    let exc = joint.excitation(&pass, 0.46)?;
    let fs = 102_400.0;
    let settings = RunSettings::builder()
        .preload_n(w)
        .sample_rate_hz(fs)
        .duration_s(0.125)
        .settle_s(settle)
        .build()?;
    let sim = InteractionSolver::new(
        RigidWheel::default(),
        &pin,
        presets::hertz(),
        wheelrail::integrate::Rk4::default(),
    )
    .run(&exc, &settings)?;
    let bands = BandSet::new(50.0, 5000.0)?;
    let force = sim.force_band_spectrum(bands)?;
    let r: Vec<f64> = (0..sim.len())
        .map(|i| exc.displacement_m(sim.time_s(i)))
        .collect();
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    let r: Vec<f64> = r.iter().map(|x| x - mean).collect();
    let (f, p) = narrowband_mean_squares(&r, fs)?;
    let profile = BandSpectrum::from_lines(&f, &p, bands, Reference::Displacement)?;
    let k = presets::hertz().linear_stiffness(w)?;
    let wheel = RigidWheel::default();
    let worst = |track: &RationalTrack| -> wheelrail::Result<f64> {
        let simple = LinearCoupling::new(&wheel, track, k)?;
        let d =
            wheelrail::hybrid::equivalent_roughness(&force, &simple)?.difference_db(&profile)?;
        Ok(d.iter().fold(0.0f64, |a, x| a.max(x.abs())))
    };
    let (with_pin, with_continuous) = (worst(&pin)?, worst(&presets::standard_track_fit())?);
    assert!(with_pin < 1.0, "{with_pin} dB");
    assert!(with_continuous > 3.0, "{with_continuous} dB");
    Ok(())
}

/// The hybrid noise of a 7 mm joint with a 1 mm step-up at 50 km/h (the mass–spring wheel on
/// the fitted track; detailed model: the 12-mode wheel on the Timoshenko track, reference
/// radiation) at 40.96 kHz: the joint reaches the contact at `arrival_s` (from the start of 20 ms
/// of settling), the record lasts `record_s`.
fn joint_noise(arrival_s: f64, record_s: f64) -> wheelrail::Result<wheelrail::hybrid::ImpactNoise> {
    joint_noise_with(arrival_s, record_s, None)
}

/// [`joint_noise`] with the joint's input lasting `input_s` (default: beyond the run).
fn joint_noise_with(
    arrival_s: f64,
    record_s: f64,
    input_s: Option<f64>,
) -> wheelrail::Result<wheelrail::hybrid::ImpactNoise> {
    use wheelrail::radiation::{NoiseModel, Radiation};
    let (modal, track) = (
        presets::modal_wheel(),
        wheelrail::track::TimoshenkoTrack::standard(),
    );
    let model = NoiseModel::new(&modal, &track, &presets::hertz(), W, Radiation::reference())?;
    joint_noise_through(&model, arrival_s, record_s, input_s)
}

/// [`joint_noise_with`] through the detailed model `model`.
fn joint_noise_through(
    model: &wheelrail::radiation::NoiseModel<'_>,
    arrival_s: f64,
    record_s: f64,
    input_s: Option<f64>,
) -> wheelrail::Result<wheelrail::hybrid::ImpactNoise> {
    let v = 50.0 / 3.6;
    let joint = RailJoint::builder().gap_m(7e-3).step_up_m(1e-3).build()?;
    let simple = InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival_s)
        .duration_s(input_s.unwrap_or((0.02 + record_s + 0.01).max(arrival_s + 0.05)))
        .spacing_m(5e-5)
        .build()?;
    let exc = joint.excitation(&pass, presets::WHEEL_RADIUS_M)?;
    wheelrail::hybrid::impact_noise(
        &simple,
        &exc,
        &settled(W, 40_960.0, record_s, 0.02),
        model,
        v,
        wheelrail::spectrum::BandSet::rolling_noise(),
        &mut wheelrail::observe::Quiet,
    )
}

/// Issue 25 item 2: the A-weighted sound energy of one impact (a 7 mm joint with a 1 mm
/// step-up at 50 km/h) does not depend on the record around it — lengthening the record 4×
/// changes it by less than 0.1 dB — while the record's mean power falls by 10 log₁₀ 4; the
/// equivalent level over a named averaging time follows from the energy alone.
#[test]
fn impact_sound_energy_does_not_depend_on_the_record_around_it() -> wheelrail::Result<()> {
    // the joint reaches the contact 30 ms into the record, after 20 ms of settling
    let noise = |record_s: f64| joint_noise(0.05, record_s);
    let (short, long) = (noise(0.125)?, noise(0.5)?);
    let (e_short, e_long) = (short.sound_energy_a_db()?, long.sound_energy_a_db()?);
    // measured: 103.782 and 103.783 dB(A) re 1 pJ (7e-4 dB apart); the floor is 0.1 dB
    assert!(
        (e_short - e_long).abs() < 0.1,
        "energy {e_short} vs {e_long} dB(A) re 1 pJ"
    );
    // the mean power over the record is what changes
    let (p_short, p_long) = (short.sound().lwa_db(), long.sound().lwa_db());
    let ratio = 10.0 * (long.record_s() / short.record_s()).log10();
    assert!(
        (p_short - p_long - ratio).abs() < 0.1,
        "power {p_short} vs {p_long} dB(A), ratio {ratio} dB"
    );
    // over the record the equivalent level is the record's mean power; over any averaging
    // time it differs by exactly 10 log₁₀ of the time ratio
    let own = short.equivalent_lwa_db(short.record_s())?;
    assert!((own - p_short).abs() < 1e-9, "{own} vs {p_short}");
    let (a, b) = (long.equivalent_lwa_db(0.125)?, long.equivalent_lwa_db(1.0)?);
    assert!((a - b - 10.0 * 8f64.log10()).abs() < 1e-9);
    assert!(long.equivalent_lwa_db(0.0).is_err());
    // silence has no energy level: an error, not −∞ inside Ok
    use wheelrail::radiation::{NoiseModel, Radiation};
    use wheelrail::spectrum::BandSet;
    let (modal, track) = (
        presets::modal_wheel(),
        wheelrail::track::TimoshenkoTrack::standard(),
    );
    let model = NoiseModel::new(&modal, &track, &presets::hertz(), W, Radiation::reference())?;
    let v = 50.0 / 3.6;
    let (sw, st) = (MassSpringWheel::default(), presets::standard_track_fit());
    let coupling = wheelrail::linear::LinearCoupling::from_contact(&sw, &st, &presets::hertz(), W)?;
    let silent = model.from_force_lines(
        &[100.0, 1000.0],
        &[0.0, 0.0],
        &coupling,
        v,
        BandSet::rolling_noise(),
    )?;
    assert_eq!(silent.lwa_db(), f64::NEG_INFINITY);
    let e = silent.energy_level_a_db(0.125).unwrap_err();
    assert!(e.to_string().contains("silence"), "{e}");
    Ok(())
}

/// Issue 25 item 5: each loss of contact over a new 2 mm flat at 50 km/h with its duration and
/// the impact that ends it; consistent with the peak summary (count, samples, first loss) and
/// the record (the impact is the largest force after the loss, the record's peak among them).
#[test]
fn loss_episodes_and_the_impacts_that_end_them() {
    let fs = 102_400.0;
    let s = run_flat(&new_flat(2e-3), 50.0, fs);
    let ep = s.loss_episodes();
    assert!(!ep.is_empty());
    assert_eq!(ep.len(), episodes(&s));
    let lost: f64 = ep.iter().map(|e| e.duration_s).sum();
    assert!((lost * fs - s.samples_without_contact() as f64).abs() < 1e-6);
    let first = s.summary().first_loss_time_s().unwrap();
    assert!(
        (ep[0].start_s - first).abs() <= 1e-12,
        "{} vs {first}",
        ep[0].start_s
    );
    for e in &ep {
        // contact is lost over the whole episode and regained after it
        let k0 = (e.start_s * fs).round() as usize;
        let n = (e.duration_s * fs).round() as usize;
        assert!(s.force_n()[k0..k0 + n].iter().all(|f| *f <= 0.0));
        assert!(k0 == 0 || s.force_n()[k0 - 1] > 0.0);
        if let (Some(p), Some(t)) = (e.impact_force_n, e.impact_time_s) {
            assert!(t > e.start_s + e.duration_s - 0.5 / fs && p > 0.0);
            assert_eq!(s.force_n()[(t * fs).round() as usize], p);
        }
    }
    let strongest = ep
        .iter()
        .filter_map(|e| e.impact_force_n)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(
        strongest,
        s.peak_force_n(),
        "the flat's peak is a re-contact impact"
    );
}

/// A record that ends before the impact's response has decayed: the sound energy includes the
/// cut (more than 0.5 dB too much with the joint 5 ms before the end, 2 dB at 2 ms), and
/// `ImpactNoise::diagnostics` says so from 15 ms before the end on; 20 ms and more before it,
/// no warning, and the energy is the event's within 0.1 dB. (An outside check found the
/// inflation; the documented figures of `Diagnostic::ImpactNotDecayed` are these.)
#[test]
fn an_impact_cut_by_the_record_end_is_reported() -> wheelrail::Result<()> {
    use wheelrail::diagnostics::Diagnostic;
    // the joint `before_end_s` before the end of a 0.125 s record
    let noise = |before_end_s: f64| joint_noise(0.02 + 0.125 - before_end_s, 0.125);
    let cut = |n: &wheelrail::hybrid::ImpactNoise| {
        n.diagnostics()
            .iter()
            .any(|d| matches!(d, Diagnostic::ImpactNotDecayed { .. }))
    };
    let reference = noise(0.06)?;
    assert!(!cut(&reference));
    let e0 = reference.sound_energy_a_db()?;
    for d in [0.04, 0.02] {
        let n = noise(d)?;
        assert!(!cut(&n), "{d} s before the end");
        assert!(
            (n.sound_energy_a_db()? - e0).abs() < 0.1,
            "{d} s before the end"
        );
    }
    for d in [0.015, 0.01, 0.005, 0.002] {
        assert!(cut(&noise(d)?), "{d} s before the end: no warning");
    }
    assert!(noise(0.005)?.sound_energy_a_db()? > e0 + 0.5);
    assert!(noise(0.002)?.sound_energy_a_db()? > e0 + 2.0);
    Ok(())
}

/// Issue 25 item 5: a passage shorter than the run is said, by the library's impact chain as
/// by the scenarios: the joint's input here ends 40 ms before the run does.
#[test]
fn an_impact_whose_input_ends_before_the_run_is_warned() -> wheelrail::Result<()> {
    use wheelrail::diagnostics::Diagnostic;
    let run = |input_s: f64| -> wheelrail::Result<Vec<Diagnostic>> {
        Ok(joint_noise_with(0.03, 0.1, Some(input_s))?
            .diagnostics()
            .to_vec())
    };
    let short = run(0.08)?;
    assert!(
        short
            .iter()
            .any(|d| matches!(d, Diagnostic::ExcitationShorterThanRun { .. })),
        "{short:?}"
    );
    let whole = run(0.13)?;
    assert!(!whole
        .iter()
        .any(|d| matches!(d, Diagnostic::ExcitationShorterThanRun { .. })));
    Ok(())
}

/// Issue 25 item 4: the hybrid chain reports its contact filter and warns for one on an impact,
/// and for an Euler–Bernoulli rail radiating where it departs from the Timoshenko rail — whose
/// rail sound power is then too high in every band from the warning's up (measured: 2.5–3.5 dB
/// in 1–3.15 kHz, 1.38 dB at 4 kHz, 0.13 dB at 5 kHz).
#[test]
fn the_hybrid_chain_reports_its_filter_and_an_euler_bernoulli_rail() -> wheelrail::Result<()> {
    use wheelrail::contact::filter::CnossosFilter;
    use wheelrail::diagnostics::Diagnostic;
    use wheelrail::radiation::{NoiseModel, Radiation};
    use wheelrail::track::{EulerBernoulliTrack, TimoshenkoTrack};
    let modal = presets::modal_wheel();
    let (eb, ti) = (EulerBernoulliTrack::standard(), TimoshenkoTrack::standard());
    let hertz = presets::hertz();
    let timoshenko = NoiseModel::new(&modal, &ti, &hertz, W, Radiation::reference())?;
    let plain = joint_noise_through(&timoshenko, 0.05, 0.125, None)?;
    assert_eq!(plain.contact_filter(), None);
    let impact_filter = |d: &Diagnostic| matches!(d, Diagnostic::FrequencyFilterOnImpact);
    let eb_warning = |d: &Diagnostic| matches!(d, Diagnostic::EulerBernoulliRadiation { .. });
    assert!(!plain
        .diagnostics()
        .iter()
        .any(|d| impact_filter(d) || eb_warning(d)));

    let cnossos = CnossosFilter::new(0.92, W)?;
    let filtered = joint_noise_through(&timoshenko.with_filter(&cnossos), 0.05, 0.125, None)?;
    let expected = format!("CNOSSOS-EU, wheel diameter 0.920 m, load {:.1} kN", W / 1e3);
    assert_eq!(filtered.contact_filter(), Some(expected.as_str()));
    assert!(filtered.diagnostics().iter().any(impact_filter));

    // a filter of the caller's own that is not finite is named as the fault, in Err
    struct Broken(f64);
    impl wheelrail::contact::filter::ContactFilter for Broken {
        fn band_attenuation_db(&self, _wavelength_m: f64) -> f64 {
            self.0
        }
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let broken = Broken(bad);
        let e = joint_noise_through(&timoshenko.with_filter(&broken), 0.05, 0.125, None)
            .expect_err("a filter that is not finite");
        assert_eq!(e.parameter(), Some("wavelength_m"), "{e}");
    }

    let euler = NoiseModel::new(&modal, &eb, &hertz, W, Radiation::reference())?;
    let on_eb = joint_noise_through(&euler, 0.05, 0.125, None)?;
    let Some(Diagnostic::EulerBernoulliRadiation {
        from_hz,
        to_hz,
        decay_deficit_db,
        ..
    }) = on_eb.diagnostics().iter().find(|d| eb_warning(d)).cloned()
    else {
        panic!(
            "no warning for the Euler–Bernoulli rail: {:?}",
            on_eb.diagnostics()
        )
    };
    assert_eq!((from_hz, to_hz), (1000.0, 5000.0));
    // the decay rates: 10 log10(1.421 / 0.478) at 5 kHz, the largest of the bands
    assert!((decay_deficit_db - 4.73).abs() < 0.05, "{decay_deficit_db}");
    // the rail's sound power of the same joint: higher on the Euler–Bernoulli rail in every
    // band from the warning's up, by more than 2 dB in some
    let (rail_eb, rail_ti) = (on_eb.sound().rail(), plain.sound().rail());
    let excess = rail_eb.difference_db(rail_ti)?;
    let above: Vec<f64> = rail_eb
        .bands()
        .bands()
        .zip(&excess)
        .filter(|(b, _)| b.nominal_hz() >= from_hz)
        .map(|(_, d)| *d)
        .collect();
    assert!(above.iter().all(|d| *d > 0.0), "{above:?}");
    assert!(above.iter().any(|d| *d > 2.0), "{above:?}");
    Ok(())
}
