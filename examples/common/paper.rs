//! The paper's cases, shared by the figure examples and the validation report.
#![allow(dead_code)]

use wheelrail::defect::{Passage, RailJoint, WheelFlat};
use wheelrail::integrate::Rk4;
use wheelrail::roughness::PaperRoughness;
use wheelrail::solver::{InteractionSolver, RunSettings, Simulation};
use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig, StudyResult};
use wheelrail::wheel::{MassSpringWheel, RigidWheel, WheelModel};
use wheelrail::{presets, Result};

/// The static load of the flat and joint cases, N.
pub const W: f64 = 100e3;
/// The speed of the roughness study, m/s.
pub const STUDY_SPEED: f64 = 120.0 / 3.6;

/// The cases of a study with their results and the settings.
pub type StudyOutput = (
    Vec<(PaperRoughness, StudyCase)>,
    Vec<StudyResult>,
    StudyConfig,
);

/// The 28 cases of Figs 4–5 (four roughness cases × seven loads) at 120 km/h and their results.
pub fn roughness_study(quick: bool) -> Result<StudyOutput> {
    let (duration, settle, seeds) = if quick { (0.25, 0.1, 1) } else { (1.0, 0.2, 4) };
    let config = StudyConfig::builder()
        .duration_s(duration)
        .settle_s(settle)
        .seeds(seeds)
        .build()?;
    let wheel = RigidWheel::default();
    let track = presets::standard_track_fit();
    let study = RoughnessStudy::new(&wheel, &track, presets::hertz(), Rk4::default(), config);
    let mut cases = Vec::new();
    for case in PaperRoughness::ALL {
        for load in presets::PAPER_LOADS_N {
            cases.push((
                case,
                StudyCase::new(case.spectrum(STUDY_SPEED)?, load, STUDY_SPEED)?,
            ));
        }
    }
    let results = study.sweep(&cases.iter().map(|c| c.1.clone()).collect::<Vec<_>>())?;
    Ok((cases, results, config))
}

/// The flats of Fig. 9: new and rounded 1 and 2 mm (rounded: a haversine with the paper's 121 mm
/// for 2 mm, and l = √(16Rd) for 1 mm).
pub fn flats() -> Result<Vec<(&'static str, WheelFlat)>> {
    let r = presets::WHEEL_RADIUS_M;
    let flat = |d: f64| WheelFlat::builder().depth_m(d).wheel_radius_m(r);
    Ok(vec![
        ("2 mm new", flat(2e-3).build()?),
        ("1 mm new", flat(1e-3).build()?),
        ("2 mm rounded", flat(2e-3).rounded_length_m(0.121).build()?),
        (
            "1 mm rounded",
            flat(1e-3)
                .rounded_length_m((16.0 * r * 1e-3f64).sqrt())
                .build()?,
        ),
    ])
}

/// When the flat starts in a [`run_flat`] record, s.
pub const FLAT_ENTRY_S: f64 = 0.02;

/// A mass–spring wheel with `flat` over the standard track at `kmh`, 100 kN, sampled at `fs`; the
/// flat starts at [`FLAT_ENTRY_S`].
pub fn run_flat(flat: &WheelFlat, kmh: f64, fs: f64) -> Result<Simulation> {
    let v = kmh / 3.6;
    let centre = FLAT_ENTRY_S + 0.5 * flat.length_m() / v;
    let period = 2.0 * std::f64::consts::PI * flat.wheel_radius_m() / v;
    let duration = centre + (0.04f64).min(0.8 * period - 0.5 * flat.length_m() / v);
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(centre)
        .duration_s(duration + 0.01)
        .spacing_m(2e-5)
        .build()?;
    let exc = flat.excitation(&pass)?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(fs)
        .duration_s(duration)
        .build()?;
    InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    )
    .run(&exc, &settings)
}

/// Loss-of-contact episodes: (start, end) times of runs of zero force.
pub fn episodes(sim: &Simulation) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (t, f) in sim.times_s().zip(sim.force_n()) {
        match (start, *f <= 0.0) {
            (None, true) => start = Some(t),
            (Some(s), false) => {
                out.push((s, t));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// The joints of Figs 12–13 (7 mm gap).
pub fn joints() -> Result<Vec<(&'static str, RailJoint)>> {
    let j = |step: f64, dip: f64| {
        RailJoint::builder()
            .gap_m(7e-3)
            .step_up_m(step)
            .dip_depth_m(dip)
            .build()
    };
    Ok(vec![
        ("1 mm step-up", j(1e-3, 0.0)?),
        ("2 mm step-up", j(2e-3, 0.0)?),
        ("3 mm step-up", j(3e-3, 0.0)?),
        ("2 mm step-down", j(-2e-3, 0.0)?),
        ("1 mm step-down", j(-1e-3, 0.0)?),
        ("5 mm dip", j(0.0, 5e-3)?),
        ("10 mm dip", j(0.0, 10e-3)?),
        ("5 mm dip + 2 mm up", j(2e-3, 5e-3)?),
        ("5 mm dip + 2 mm down", j(-2e-3, 5e-3)?),
        ("10 mm dip + 2 mm up", j(2e-3, 10e-3)?),
        ("10 mm dip + 2 mm down", j(-2e-3, 10e-3)?),
    ])
}

/// The record of a joint run: 0.125 s.
pub const JOINT_WINDOW_S: f64 = 0.125;
/// Sample rate of the joint runs, Hz.
pub const JOINT_FS: f64 = 102_400.0;

/// The excitation and run settings of a wheel passing `joint` at `kmh`, 100 kN, sampled at
/// `fs`: the record is the 0.125 s starting 25 ms before the joint, after settling on straight
/// rail before the dip.
pub fn joint_passage(
    joint: &RailJoint,
    kmh: f64,
    fs: f64,
) -> Result<(ProfileAtSpeed, RunSettings)> {
    let v = kmh / 3.6;
    let settle = (joint.dip_length_m() + 0.3) / v;
    let arrival = settle + 0.025;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival)
        .duration_s(arrival + JOINT_WINDOW_S)
        .spacing_m(5e-5)
        .build()?;
    let exc = joint.excitation(&pass, presets::WHEEL_RADIUS_M)?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(fs)
        .duration_s(JOINT_WINDOW_S)
        .settle_s(settle)
        .build()?;
    Ok((exc, settings))
}

/// A wheel passing `joint` at `kmh` on the standard track, 100 kN; the record is the 0.125 s
/// starting 25 ms before the joint, after settling on straight rail before the dip.
pub fn run_joint<Wh: WheelModel>(wheel: Wh, joint: &RailJoint, kmh: f64) -> Result<Simulation> {
    let (exc, settings) = joint_passage(joint, kmh, JOINT_FS)?;
    InteractionSolver::new(
        wheel,
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    )
    .run(&exc, &settings)
}

/// The pin-jointed rail at a fish-plated joint: its receptance at the joint, fitted (order 6
/// from 20 Hz) for the time domain, and the fit's report.
pub fn pin_jointed_fit() -> Result<(wheelrail::track::RationalTrack, wheelrail::fit::FitReport)> {
    let at_joint = wheelrail::track::PinJointedTrack::standard().at(0.0)?;
    wheelrail::track::RationalTrack::fit(
        &at_joint,
        &wheelrail::fit::FitOptions::builder()
            .low_hz(20.0)
            .order(6)
            .build()?,
    )
}

/// The equivalent roughness of a rigid wheel's force passing `joint` at `kmh` on the
/// pin-jointed rail `pin` (its fit), against the joint's own profile over the same record:
/// per band, the equivalent roughness computed with the pin-jointed receptance minus the
/// profile's level, and the same with the continuous track's receptance (the correction the
/// paper's §4 says the hybrid method needs), dB, and the bands.
pub fn pin_equivalent_roughness(
    joint: &RailJoint,
    kmh: f64,
    pin: &wheelrail::track::RationalTrack,
) -> Result<(Vec<f64>, Vec<f64>, BandSet)> {
    use wheelrail::excitation::Excitation;
    use wheelrail::linear::LinearCoupling;
    use wheelrail::spectrum::{narrowband_mean_squares, BandSpectrum, Reference};
    let (exc, settings) = joint_passage(joint, kmh, JOINT_FS)?;
    let sim = InteractionSolver::new(RigidWheel::default(), pin, presets::hertz(), Rk4::default())
        .run(&exc, &settings)?;
    let bands = BandSet::new(50.0, 5000.0)?;
    let force = sim.force_band_spectrum(bands)?;
    let r: Vec<f64> = (0..sim.len())
        .map(|i| exc.displacement_m(sim.time_s(i)))
        .collect();
    let mean = r.iter().sum::<f64>() / r.len() as f64;
    let r: Vec<f64> = r.iter().map(|x| x - mean).collect();
    let (f, p) = narrowband_mean_squares(&r, JOINT_FS)?;
    let profile = BandSpectrum::from_lines(&f, &p, bands, Reference::Displacement)?;
    let k = presets::hertz().linear_stiffness(W)?;
    let wheel = RigidWheel::default();
    let continuous = presets::standard_track_fit();
    let with = |track: &wheelrail::track::RationalTrack| -> Result<Vec<f64>> {
        let simple = LinearCoupling::new(&wheel, track, k)?;
        wheelrail::hybrid::equivalent_roughness(&force, &simple)?.difference_db(&profile)
    };
    Ok((with(pin)?, with(&continuous)?, bands))
}

// ---- sound power (Figs 10–13) ------------------------------------------------------------------

use wheelrail::contact::filter::CnossosFilter;
use wheelrail::contact::{Mattress, MattressContact, MattressFilter};
use wheelrail::excitation::SampledProfile;
use wheelrail::excitation::{ProfileAtSpeed, Smooth};
use wheelrail::hybrid::{impact_noise, ImpactNoise};
use wheelrail::observe::Quiet;
use wheelrail::radiation::{NoiseModel, Radiation, SoundPower};
use wheelrail::roughness::{BrakeType, RoughnessSpectrum};
use wheelrail::spectrum::BandSet;
use wheelrail::track::TimoshenkoTrack;

/// Sample rate of the noise runs, Hz (bands up to 5 kHz).
pub const NOISE_FS: f64 = 40_960.0;
/// Joint spacing for the time-averaged joint noise, m (typical 18–25 m; the paper gives none).
pub const JOINT_SPACING_M: f64 = 20.0;

/// The speeds of Fig. 11 (L_WA against speed), km/h: `paper_fig10_fig11` and the F10 rows of
/// docs/validation.md (slopes from 30 km/h) use the same.
pub const FIG11_SPEEDS_KMH: [f64; 10] = [
    20.0, 30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0,
];

/// The bands of the sound-power results.
pub fn noise_bands() -> BandSet {
    BandSet::rolling_noise()
}

/// The detailed model: the synthetic 12-mode wheel on the Timoshenko track, reference radiation.
pub fn with_detailed<T>(load_n: f64, f: impl FnOnce(&NoiseModel) -> Result<T>) -> Result<T> {
    let wheel = presets::modal_wheel();
    let track = TimoshenkoTrack::standard();
    let model = NoiseModel::new(
        &wheel,
        &track,
        &presets::hertz(),
        load_n,
        Radiation::reference(),
    )?;
    f(&model)
}

/// Rolling noise of a paper roughness case at `kmh` under `load_n`: the surface is the case's
/// spectrum as the paper defines it at the study speed (its r.m.s. over 250–5000 Hz at 120 km/h),
/// rolled at `kmh`, through the CNOSSOS-EU contact filter of a 920 mm wheel at the load (the
/// paper's roughness spectra were "already filtered"; the CNOSSOS shape they are built on is a
/// raw roughness).
pub fn rolling_noise(case: PaperRoughness, kmh: f64, load_n: f64) -> Result<SoundPower> {
    let v = kmh / 3.6;
    let surface = case.spectrum(STUDY_SPEED)?;
    let filter = CnossosFilter::new(0.92, load_n.clamp(25e3, 100e3))?;
    with_detailed(load_n, |m| {
        m.with_filter(&filter)
            .rolling_noise(&surface, v, noise_bands())
    })
}

/// The contact of the simple model in the noise runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// The point Hertz law (the paper).
    Point,
    /// The 2-D mattress matched to Hertz at the load, reading the defect's input profile.
    Mattress,
}

/// The hybrid noise of a defect input `exc` (a profile moving past the contact) under `settings`.
fn defect_noise(
    exc: ProfileAtSpeed,
    settings: &RunSettings,
    speed_m_per_s: f64,
    contact: Contact,
) -> Result<ImpactNoise> {
    let load = settings.preload_n();
    let wheel = MassSpringWheel::default;
    let track = presets::standard_track_fit;
    with_detailed(load, |m| match contact {
        Contact::Point => {
            let simple = InteractionSolver::new(wheel(), track(), presets::hertz(), Rk4::default());
            impact_noise(
                &simple,
                &exc,
                settings,
                m,
                speed_m_per_s,
                noise_bands(),
                &mut Quiet,
            )
        }
        Contact::Mattress => {
            let mattress = Mattress::matched(&presets::hertz(), load)?;
            let c = MattressContact::new(mattress, exc.clone())?;
            let simple = InteractionSolver::new(wheel(), track(), c, Rk4::default());
            impact_noise(
                &simple,
                &Smooth,
                settings,
                m,
                speed_m_per_s,
                noise_bands(),
                &mut Quiet,
            )
        }
    })
}

/// A flat's noise at `kmh` under `load_n`: the mass–spring wheel over one wheel revolution that
/// starts 5 ms before the flat reaches the contact (after settling on the round part), averaged
/// over the revolution.
pub fn flat_noise(flat: &WheelFlat, kmh: f64, load_n: f64) -> Result<ImpactNoise> {
    flat_noise_with(flat, kmh, load_n, Contact::Point)
}

/// [`flat_noise`] with a choice of contact.
pub fn flat_noise_with(
    flat: &WheelFlat,
    kmh: f64,
    load_n: f64,
    contact: Contact,
) -> Result<ImpactNoise> {
    let v = kmh / 3.6;
    let period = 2.0 * std::f64::consts::PI * flat.wheel_radius_m() / v;
    let settle = 0.02;
    let entry = settle + 0.005;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(entry + 0.5 * flat.length_m() / v)
        .duration_s(settle + period + 0.01)
        .spacing_m(2e-5)
        .build()?;
    let exc = flat.excitation(&pass)?;
    let settings = RunSettings::builder()
        .preload_n(load_n)
        .sample_rate_hz(NOISE_FS)
        .duration_s(period)
        .settle_s(settle)
        .build()?;
    defect_noise(exc, &settings, v, contact)
}

/// A joint's noise at `kmh`, 100 kN: the mass–spring wheel over the 0.125 s window starting
/// 25 ms before the joint, the power within the window.
pub fn joint_noise(joint: &RailJoint, kmh: f64) -> Result<ImpactNoise> {
    joint_noise_with(joint, kmh, Contact::Point)
}

/// [`joint_noise`] with a choice of contact.
pub fn joint_noise_with(joint: &RailJoint, kmh: f64, contact: Contact) -> Result<ImpactNoise> {
    let (exc, settings) = joint_passage(joint, kmh, NOISE_FS)?;
    let v = kmh / 3.6;
    defect_noise(exc, &settings, v, contact)
}

/// The hybrid noise of `joint` at `kmh`, 100 kN, with `wheel` as the simple model's wheel (point
/// contact): the §5 comparison of a modal and a mass wheel in the time domain.
pub fn joint_noise_for<Wh: WheelModel>(
    wheel: Wh,
    joint: &RailJoint,
    kmh: f64,
) -> Result<ImpactNoise> {
    let (exc, settings) = joint_passage(joint, kmh, JOINT_FS)?;
    let v = kmh / 3.6;
    let simple = InteractionSolver::new(
        wheel,
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    with_detailed(W, |m| {
        impact_noise(&simple, &exc, &settings, m, v, noise_bands(), &mut Quiet)
    })
}

/// Profile spacing of the mattress-filter roughness sets, m.
pub const FILTER_DX_M: f64 = 5e-5;
/// Samples of each mattress-filter roughness profile (1.6 m).
pub const FILTER_SAMPLES: usize = 1 << 15;

/// The six roughness sets of the mattress filter (Fig. 16): the CNOSSOS cast-iron, composite and
/// disc-braked wheel roughness, the ISO 3095 limit, the paper's moderate and corrugated cases.
pub fn filter_sets() -> Result<Vec<(&'static str, RoughnessSpectrum)>> {
    Ok(vec![
        (
            "cast iron",
            RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock),
        ),
        (
            "composite",
            RoughnessSpectrum::cnossos_wheel(BrakeType::CompositeBlock),
        ),
        ("disc", RoughnessSpectrum::cnossos_wheel(BrakeType::Disc)),
        ("ISO 3095", RoughnessSpectrum::iso3095_limit()),
        ("moderate", PaperRoughness::Moderate.spectrum(STUDY_SPEED)?),
        (
            "corrugated",
            PaperRoughness::Corrugated.spectrum(STUDY_SPEED)?,
        ),
    ])
}

/// The wavelength bands of the filters, 80 mm … 1 mm (as "frequencies" 1/λ per metre).
pub fn filter_bands() -> Result<BandSet> {
    BandSet::new(12.5, 1000.0)
}

/// The 2-D mattress filter at `load_n` of seeded profiles of the [`filter_sets`].
pub fn mattress_filter(load_n: f64) -> Result<MattressFilter> {
    let profiles = filter_sets()?
        .iter()
        .enumerate()
        .map(|(i, (_, s))| {
            let h = s.synthesize_profile(FILTER_DX_M, FILTER_SAMPLES, 100 + i as u64)?;
            SampledProfile::new(0.0, FILTER_DX_M, h.samples().to_vec())
        })
        .collect::<Result<Vec<_>>>()?;
    Mattress::matched(&presets::hertz(), load_n)?.filter_from_profiles(
        &profiles,
        load_n,
        filter_bands()?,
    )
}

/// Point against mattress contact for a defect at one speed: peak force ratio of both (W), L_WA of
/// both, and the lowest band from which every higher band is reduced by more than 3 dB (NaN if
/// none).
pub struct MattressEffect {
    pub peak_point: f64,
    pub peak_mattress: f64,
    pub lwa_point: f64,
    pub lwa_mattress: f64,
    pub cut_3db_hz: f64,
}

/// [`MattressEffect`] of the 2 mm new flat (`flat = true`) or the 2 mm step-up joint at `kmh`.
pub fn mattress_effect(flat: bool, kmh: f64) -> Result<MattressEffect> {
    let f = &flats()?[0].1;
    let joint = RailJoint::builder().gap_m(7e-3).step_up_m(2e-3).build()?;
    let run = |c| {
        if flat {
            flat_noise_with(f, kmh, W, c)
        } else {
            joint_noise_with(&joint, kmh, c)
        }
    };
    let (p, q) = (run(Contact::Point)?, run(Contact::Mattress)?);
    let diff = q.sound().total().difference_db(p.sound().total())?;
    let centres = p.sound().bands().centers_hz();
    let cut = (0..diff.len())
        .find(|&i| diff[i..].iter().all(|d| *d < -3.0))
        .map_or(f64::NAN, |i| centres[i]);
    Ok(MattressEffect {
        peak_point: p.summary().peak_force_n() / W,
        peak_mattress: q.summary().peak_force_n() / W,
        lwa_point: p.sound().lwa_db(),
        lwa_mattress: q.sound().lwa_db(),
        cut_3db_hz: cut,
    })
}

/// The least-squares slope of `y` against `log10(x)`, dB per decade.
pub fn slope_per_decade(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x.log10(), b + y));
    let (mx, my) = (sx / n, sy / n);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        let dx = x.log10() - mx;
        (a + dx * (y - my), b + dx * dx)
    });
    num / den
}
