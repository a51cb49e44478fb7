//! One generator per part of the public API. Each builds its inputs with the case's hostility,
//! calls constructors, then — for whatever was accepted — the methods that use it.

use crate::cx::{first_non_finite, Cx, Kind};
use std::f64::consts::PI;
use wheelrail::config::{AnyContact, AnyIntegrator, AnyWheel};
use wheelrail::contact::LinearContact;
use wheelrail::contact::{complete_elliptic_e, complete_elliptic_k, ContactGeometry, Hertz};
use wheelrail::defect::{geometric_filter, Passage, Profile, RailJoint, WheelFlat};
use wheelrail::excitation::{Excitation, ProfileAtSpeed, SampledProfile, Sinusoid, Smooth};
use wheelrail::fit::{fit_rational_observed, FitOptions, FitReport};
use wheelrail::hybrid;
use wheelrail::integrate::{DormandPrince, Exponential, Rk4};
use wheelrail::integrate::{Integrator, StepStats};
use wheelrail::linear::{Advisor, LinearCoupling, MatrixCoupling};
use wheelrail::nalgebra::{DMatrix, DVector};
use wheelrail::num_complex::Complex64;
use wheelrail::presets;
use wheelrail::roughness::{
    BrakeType, PaperRoughness, RoughnessHistory, RoughnessSpectrum, Synthesis,
};
use wheelrail::solver::{
    BandRecorder, ForceRecorder, FullRecorder, InteractionSolver, PeakRecorder, Recorder, RunInfo,
    RunSettings, Sample, TimeDomainSolver,
};
use wheelrail::spectrum::{
    a_weighting_db, band_sums, check_bands_resolved, lines_per_band, narrowband_mean_squares,
    BandSet, BandSpectrum, Reference, ThirdOctaveBand,
};
use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
use wheelrail::system::{Rational, Receptance, StateSpace, StateSpaceModel};
use wheelrail::track::{
    BeamTheory, DiscreteTrack, EulerBernoulliTrack, Foundation, FoundationSpec, MovingLoadRail,
    PinJointedTrack, Rail, RationalTrack, SupportLayer, TimoshenkoTrack, TransferReceptance,
};
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelMode};
use wheelrail::ContactLaw;

/// The families and their relative weights.
/// A family: its name, its weight and its generator.
pub type Family = (&'static str, u32, fn(&mut Cx));

pub const FAMILIES: &[Family] = &[
    ("spectrum", 10, spectrum),
    ("statistics", 4, statistics),
    ("plot", 3, plot),
    ("roughness", 8, roughness),
    ("contact", 8, contact),
    ("wheel", 8, wheel),
    ("track", 8, track),
    ("system", 8, system),
    ("defect", 10, defect),
    ("linear", 10, linear),
    ("solver", 12, solver),
    ("recorder", 4, recorder),
    ("contact filter", 6, contact_filters),
    ("sound", 6, sound),
    ("measured", 4, measured),
    ("integrator", 4, integrate),
    ("study", 3, study),
    ("fit", 2, fit),
    ("discrete supports", 4, discrete_supports),
    ("lateral", 4, lateral),
    ("serde", 16, crate::json::typed),
    ("scenario", 6, crate::json::scenario),
    // the classes an outside harness found and this one missed: composite objects through every
    // method, user models, extreme arguments, hostile CSV, the command line
    ("wheel sets", 6, crate::composite::wheel_sets),
    ("moving rails", 4, crate::composite::moving_rails),
    ("wheel set runs", 3, crate::composite::wheel_set_runs),
    ("lateral all", 5, crate::composite::lateral_all),
    ("hertz extremes", 4, crate::composite::hertz_extremes),
    ("filter bounds", 3, crate::composite::filter_bounds),
    ("spacings", 5, crate::composite::spacings),
    ("user models", 8, crate::user::user_models),
    ("extremes", 8, crate::extremes::extremes),
    ("csv", 4, crate::readers::csv_readers),
    ("cli", 1, crate::cli::cli),
];

// ---- shared makers ---------------------------------------------------------------------------

pub fn bands(cx: &mut Cx) -> Option<BandSet> {
    if cx.coin(0.5) {
        let lo = cx.num(50.0);
        let hi = cx.num(5000.0);
        cx.call("BandSet::new", || BandSet::new(lo, hi))
    } else {
        let a = cx.int(10, 30) as i32;
        let b = cx.int(20, 40) as i32;
        cx.call("BandSet::from_indices", || BandSet::from_indices(a, b))
    }
}

fn reference(cx: &mut Cx) -> Reference {
    cx.pick(&[
        Reference::Force,
        Reference::Displacement,
        Reference::Velocity,
        Reference::SoundPower,
    ])
}

pub fn band_spectrum(cx: &mut Cx) -> Option<BandSpectrum> {
    let b = bands(cx)?;
    let r = reference(cx);
    let n = if cx.coin(0.8) {
        b.len()
    } else {
        cx.len(b.len())
    };
    if cx.coin(0.5) {
        let levels = (0..n).map(|_| cx.num(80.0)).collect();
        cx.call("BandSpectrum::from_levels_db", || {
            BandSpectrum::from_levels_db(b, levels, r)
        })
    } else {
        let ms = (0..n).map(|_| cx.num(1e-6)).collect();
        cx.call("BandSpectrum::from_mean_squares", || {
            BandSpectrum::from_mean_squares(b, ms, r)
        })
    }
}

pub fn roughness_spectrum(cx: &mut Cx) -> Option<RoughnessSpectrum> {
    match cx.pick(&[0, 1, 2, 3]) {
        0 => {
            let n = cx.len(20);
            let w = cx.log_grid(n, 0.5, 0.003);
            let l = (0..w.len()).map(|_| cx.num(5.0) - 10.0).collect();
            cx.call("RoughnessSpectrum::new", || RoughnessSpectrum::new(w, l))
        }
        1 => {
            let mm = cx.log_grid(20, 500.0, 3.15);
            let l: Vec<f64> = (0..mm.len()).map(|_| cx.num(5.0)).collect();
            cx.call("RoughnessSpectrum::from_nominal_mm", || {
                RoughnessSpectrum::from_nominal_mm(&mm, &l)
            })
        }
        2 => {
            let case = cx.pick(&[
                PaperRoughness::Moderate,
                PaperRoughness::Intermediate,
                PaperRoughness::Corrugated,
                PaperRoughness::Extreme,
            ]);
            let v = cx.num(30.0);
            cx.call("PaperRoughness::spectrum", || case.spectrum(v))
        }
        _ => Some(if cx.coin(0.5) {
            RoughnessSpectrum::iso3095_limit()
        } else {
            let b = cx.pick(&[
                BrakeType::CastIronBlock,
                BrakeType::CompositeBlock,
                BrakeType::Disc,
            ]);
            RoughnessSpectrum::cnossos_wheel(b)
        }),
    }
}

pub fn rigid(cx: &mut Cx) -> Option<RigidWheel> {
    let m = cx.num(600.0);
    cx.call("RigidWheel::new", || RigidWheel::new(m))
}

pub fn mass_spring(cx: &mut Cx) -> Option<MassSpringWheel> {
    let b = MassSpringWheel::builder()
        .mass_kg(cx.num(600.0))
        .stiffness_n_per_m(cx.num(1e9))
        .contact_mass_kg(cx.num(3.0))
        .damping_n_s_per_m(cx.num(1e4));
    cx.call("MassSpringWheel::build", || b.build())
}

pub fn modal(cx: &mut Cx) -> Option<ModalWheel> {
    let n = cx.len(4).min(300);
    let mut modes = Vec::with_capacity(n);
    for _ in 0..n {
        let b = WheelMode::builder()
            .frequency_hz(cx.num(2000.0))
            .damping_ratio(cx.num(1e-3))
            .modal_mass_kg(cx.num(50.0));
        modes.push(cx.call("WheelMode::build", || b.build())?);
    }
    let m = cx.num(600.0);
    cx.call("ModalWheel::new", || ModalWheel::new(m, modes))
}

pub fn any_wheel(cx: &mut Cx) -> Option<AnyWheel> {
    Some(match cx.pick(&[0, 1, 2, 3]) {
        0 => AnyWheel::Rigid(rigid(cx)?),
        1 => AnyWheel::MassSpring(mass_spring(cx)?),
        2 => AnyWheel::Modal(modal(cx)?),
        _ => AnyWheel::Modal(ModalWheel::synthetic_freight()),
    })
}

pub fn hertz(cx: &mut Cx) -> Option<Hertz> {
    if cx.coin(0.5) {
        let c = cx.num(9.4e10);
        cx.call("Hertz::new", || Hertz::new(c))
    } else {
        let g = ContactGeometry::builder()
            .wheel_rolling_radius_m(cx.num(0.46))
            .wheel_transverse_radius_m(if cx.coin(0.5) {
                f64::INFINITY
            } else {
                cx.num(0.5)
            })
            .rail_transverse_radius_m(cx.num(0.3))
            .wheel_youngs_modulus_pa(cx.num(2.1e11))
            .wheel_poisson_ratio(cx.range(0.0, 0.49))
            .rail_youngs_modulus_pa(cx.num(2.1e11))
            .rail_poisson_ratio(cx.range(0.0, 0.49));
        let g = cx.call("ContactGeometry::build", || g.build())?;
        cx.call("Hertz::from_geometry", || Hertz::from_geometry(&g))
    }
}

pub fn any_contact(cx: &mut Cx) -> Option<AnyContact> {
    if cx.coin(0.7) {
        Some(AnyContact::Hertz(hertz(cx)?))
    } else {
        let k = cx.num(1.4e9);
        let du = if cx.coin(0.5) { 0.0 } else { cx.num(-5e-5) };
        let c = cx.call("LinearContact::new", || LinearContact::new(k, du))?;
        Some(AnyContact::Linear(c))
    }
}

pub fn integrator(cx: &mut Cx) -> Option<AnyIntegrator> {
    Some(match cx.pick(&[0, 1, 2, 3, 4, 5, 6]) {
        0 => AnyIntegrator::Rk4(Rk4::default()),
        5 => AnyIntegrator::Exponential(Exponential::default()),
        6 => {
            let n = cx.count(16);
            AnyIntegrator::Exponential(cx.call("Exponential::with_event_substeps", || {
                Exponential::with_event_substeps(n)
            })?)
        }
        1 => {
            let x = cx.num(0.5);
            AnyIntegrator::Rk4(cx.call("Rk4::auto", || Rk4::auto(x))?)
        }
        2 => {
            let n = cx.count(4);
            AnyIntegrator::Rk4(cx.call("Rk4::with_substeps", || Rk4::with_substeps(n))?)
        }
        3 => AnyIntegrator::Rk4(Rk4::one_step_per_sample()),
        _ => {
            let b = DormandPrince::builder()
                .rtol(cx.num(1e-6))
                .atol(cx.num(1e-12))
                .min_step_s(cx.num(1e-10))
                .event_resolution(cx.num(1e-3));
            AnyIntegrator::DormandPrince(cx.call("DormandPrince::build", || b.build())?)
        }
    })
}

pub fn rail(cx: &mut Cx) -> Option<Rail> {
    if cx.coin(0.3) {
        return Some(Rail::uic60());
    }
    let b = Rail::builder()
        .youngs_modulus_pa(cx.num(2.1e11))
        .shear_modulus_pa(cx.num(8.1e10))
        .density_kg_per_m3(cx.num(7850.0))
        .area_m2(cx.num(7.69e-3))
        .second_moment_m4(cx.num(3.06e-5))
        .shear_coefficient(cx.num(0.4))
        .loss_factor(cx.num(0.02));
    cx.call("Rail::build", || b.build())
}

pub fn layer(cx: &mut Cx, k: f64) -> Option<SupportLayer> {
    let k = cx.num(k);
    if cx.coin(0.5) {
        let eta = cx.num(0.25);
        cx.call("SupportLayer::hysteretic", || {
            SupportLayer::hysteretic(k, eta)
        })
    } else {
        let c = cx.num(5e4);
        cx.call("SupportLayer::viscous", || SupportLayer::viscous(k, c))
    }
}

pub fn foundation(cx: &mut Cx) -> Option<Foundation> {
    if cx.coin(0.2) {
        return Some(Foundation::standard_ballasted());
    }
    let pad = layer(cx, 3.5e8)?;
    let spacing_m = cx.num(0.6);
    let spec = if cx.coin(0.5) {
        FoundationSpec::OneLayer { pad, spacing_m }
    } else {
        let ballast = layer(cx, 5e7)?;
        FoundationSpec::TwoLayer {
            pad,
            sleeper_mass_kg: cx.num(150.0),
            ballast,
            spacing_m,
        }
    };
    cx.call("Foundation::new", || Foundation::new(spec))
}

/// A small rational receptance (positive static, usually stable).
pub fn rational_coefficients(cx: &mut Cx) -> (Vec<f64>, Vec<f64>) {
    let n = cx.len(4).min(100);
    // (s² + 2ζω s + ω²) factors, then perturbed
    let mut den = vec![1.0];
    let mut k = 0;
    while k + 2 <= n {
        let w = 2.0 * PI * cx.num(300.0) * 10f64.powi(k as i32 / 2);
        let z = cx.num(0.3);
        den = poly_mul(&den, &[1.0, 2.0 * z * w, w * w]);
        k += 2;
    }
    if k < n {
        den = poly_mul(&den, &[1.0, 2.0 * PI * cx.num(500.0)]);
    }
    let a = den[1..].to_vec();
    let static_m_per_n = cx.num(5e-9);
    let mut b = vec![0.0; a.len()];
    if let Some(last) = b.last_mut() {
        *last = static_m_per_n * a.last().copied().unwrap_or(1.0);
    }
    let n_b = b.len();
    for (i, v) in b.iter_mut().enumerate().take(n_b.saturating_sub(1)) {
        if cx.coin(0.3) {
            // a small zero, scaled like the static term over a 1 kHz time scale
            *v = static_m_per_n * cx.num(1.0) * 6e3f64.powi((n_b - i) as i32 - 1) * 1e-3;
        }
    }
    if cx.coin(cx.hostility) && !b.is_empty() {
        let i = cx.rng_index(b.len());
        b[i] = cx.special();
    }
    (b, a)
}

fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

impl Cx {
    pub fn rng_index(&mut self, n: usize) -> usize {
        use rand::Rng;
        self.rng.random_range(0..n)
    }
}

// ---- exercisers: what a caller does with an accepted model -----------------------------------

/// Receptance at random frequencies inside the documented domain (finite ω > 0).
pub fn exercise_receptance<R: Receptance + std::fmt::Debug + ?Sized>(
    cx: &mut Cx,
    name: &str,
    r: &R,
) {
    if cx.trace {
        println!("    model {r:?}");
    }
    for _ in 0..4 {
        let f = 10f64.powf(cx.rng_f64(-2.0, 9.0));
        let h = cx.touch(name, || r.receptance_hz(f));
        if let Some(h) = h {
            if !(h.re.is_finite() && h.im.is_finite()) {
                cx.find(
                    Kind::NonFinite,
                    name,
                    format!("receptance at {f:e} Hz is {h}"),
                );
            }
        }
    }
    let w = cx.special();
    cx.touch(name, || r.receptance(w));
}

pub fn exercise_state_space<M: StateSpaceModel + std::fmt::Debug + ?Sized>(
    cx: &mut Cx,
    name: &str,
    m: &M,
) {
    exercise_receptance(cx, name, m);
    let ss = cx.call_with(
        "StateSpaceModel::state_space",
        || m.state_space(),
        |s: &StateSpace| {
            s.a()
                .iter()
                .chain(s.b().iter())
                .chain(s.c().iter())
                .copied()
                .collect()
        },
    );
    if let Some(ss) = ss {
        exercise_state_space_matrices(cx, &ss);
        let n = m.state_dim();
        if n != ss.dim() {
            cx.find(
                Kind::NonFinite,
                name,
                format!("state_dim {n} but state space {}", ss.dim()),
            );
        }
        let x = vec![1e-6; n];
        let mut dx = vec![0.0; n];
        cx.touch("StateSpaceModel::derivative", || {
            m.derivative(&x, 1e3, &mut dx)
        });
        if let Some(bad) = dx.iter().find(|v| !v.is_finite()) {
            cx.find(
                Kind::NonFinite,
                "StateSpaceModel::derivative",
                format!("{bad}"),
            );
        }
        cx.eval("StateSpaceModel::output", || m.output(&x));
    }
}

fn exercise_state_space_matrices(cx: &mut Cx, ss: &StateSpace) {
    let f = 10f64.powf(cx.rng_f64(-1.0, 6.0));
    if let Some(Some(h)) = cx.touch("StateSpace::transfer", || ss.transfer(2.0 * PI * f)) {
        if !(h.re.is_finite() && h.im.is_finite()) {
            cx.find(
                Kind::NonFinite,
                "StateSpace::transfer",
                format!("{h} at {f:e} Hz"),
            );
        }
    }
    let w = cx.special();
    cx.touch("StateSpace::transfer", || ss.transfer(w));
    cx.call("StateSpace::max_eigen_magnitude", || {
        ss.max_eigen_magnitude()
    });
}

pub fn exercise_contact<C: ContactLaw + std::fmt::Debug + ?Sized>(cx: &mut Cx, c: &C) {
    if cx.trace {
        println!("    contact {c:?}");
    }
    for _ in 0..3 {
        let d = cx.rng_f64(-1e-3, 1e-3);
        cx.eval("ContactLaw::force", || c.force(d));
        cx.eval("ContactLaw::stiffness", || c.stiffness(d));
    }
    let s = cx.special();
    cx.touch("ContactLaw::force", || c.force(s));
    let p = cx.num(1e5);
    cx.call("ContactLaw::static_compression", || c.static_compression(p));
    cx.call_with(
        "ContactLaw::linearised",
        || c.linearised(p),
        |l| {
            vec![
                l.stiffness_n_per_m(),
                l.unloaded_compression_m(),
                l.receptance_m_per_n(),
            ]
        },
    );
}

pub fn exercise_spectrum(cx: &mut Cx, s: &BandSpectrum) {
    let levels = s.levels_db();
    if let Some(v) = levels.iter().find(|v| v.is_nan() || **v == f64::INFINITY) {
        cx.find(Kind::NonFinite, "BandSpectrum::levels_db", format!("{v}"));
    }
    cx.eval("BandSpectrum::rms", || s.rms());
    let o = cx
        .touch("BandSpectrum::overall_db", || s.overall_db())
        .unwrap_or(0.0);
    let a = cx
        .touch("BandSpectrum::a_weighted_db", || s.a_weighted_db())
        .unwrap_or(0.0);
    for (name, v) in [("overall_db", o), ("a_weighted_db", a)] {
        if v.is_nan() || v == f64::INFINITY {
            cx.find(Kind::NonFinite, name, format!("{v}"));
        }
    }
    let other = s.clone();
    cx.call("BandSpectrum::add_incoherent", || s.add_incoherent(&other));
    let h = cx.num(2.0);
    cx.call("BandSpectrum::scaled", || s.scaled(h));
    cx.call("BandSpectrum::difference_db", || s.difference_db(&other));
    let band = ThirdOctaveBand::new(cx.int(-70, 70) as i32);
    if let Ok(b) = band {
        cx.touch("BandSpectrum::level_db", || s.level_db(b));
    }
}

impl Cx {
    pub fn rng_f64(&mut self, lo: f64, hi: f64) -> f64 {
        use rand::Rng;
        self.rng.random_range(lo..hi)
    }
}

// ---- families ---------------------------------------------------------------------------------

fn spectrum(cx: &mut Cx) {
    let i = cx.int(-70, 70) as i32;
    if let Some(b) = cx.call("ThirdOctaveBand::new", || ThirdOctaveBand::new(i)) {
        for (n, v) in [
            ("center_hz", b.center_hz()),
            ("lower_hz", b.lower_hz()),
            ("upper_hz", b.upper_hz()),
            ("bandwidth_hz", b.bandwidth_hz()),
            ("nominal_hz", b.nominal_hz()),
        ] {
            cx.eval(n, || v);
        }
    }
    let f = cx.num(1000.0);
    cx.call("ThirdOctaveBand::from_frequency_hz", || {
        ThirdOctaveBand::from_frequency_hz(f)
    });
    let f = cx.num(1000.0);
    if f.is_finite() && f > 0.0 {
        cx.eval("a_weighting_db", || a_weighting_db(f));
    }
    if let Some(b) = bands(cx) {
        let n = cx.count(4096);
        let fs = cx.num(20_000.0);
        cx.call("lines_per_band", || lines_per_band(n, fs, b));
        cx.call("check_bands_resolved", || check_bands_resolved(n, fs, b));
        let len = cx.len(2048);
        let sig: Vec<f64> = (0..len)
            .map(|i| (i as f64 * 0.1).sin() * cx.num(1e-6))
            .collect();
        cx.call_with(
            "narrowband_mean_squares",
            || narrowband_mean_squares(&sig, fs),
            |(f, m)| f.iter().chain(m).copied().collect(),
        );
        let r = reference(cx);
        cx.call("BandSpectrum::from_signal", || {
            BandSpectrum::from_signal(&sig, fs, b, r)
        });
        let freqs = cx.log_grid(200, 10.0, 10_000.0);
        let ms: Vec<f64> = (0..if cx.coin(0.9) {
            freqs.len()
        } else {
            cx.len(10)
        })
            .map(|_| cx.num(1e-9))
            .collect();
        cx.call("band_sums", || band_sums(&freqs, &ms, b));
        cx.call("BandSpectrum::from_lines", || {
            BandSpectrum::from_lines(&freqs, &ms, b, r)
        });
    }
    if let Some(s) = band_spectrum(cx) {
        exercise_spectrum(cx, &s);
        if let Some(t) = band_spectrum(cx) {
            cx.call("BandSpectrum::add_incoherent", || s.add_incoherent(&t));
            cx.call("BandSpectrum::difference_db", || s.difference_db(&t));
        }
    }
}

fn roughness(cx: &mut Cx) {
    let Some(s) = roughness_spectrum(cx) else {
        return;
    };
    let v = cx.num(30.0);
    let lam = cx.num(0.05);
    cx.touch("RoughnessSpectrum::level_at_wavelength_db", || {
        s.level_at_wavelength_db(lam)
    });
    if let Some(b) = bands(cx) {
        if let Some(bs) = cx.call("RoughnessSpectrum::to_frequency_bands", || {
            s.to_frequency_bands(v, b)
        }) {
            exercise_spectrum(cx, &bs);
        }
    }
    let (lo, hi) = (cx.num(50.0), cx.num(5000.0));
    cx.call("RoughnessSpectrum::rms_m", || s.rms_m(v, lo, hi));
    let off = cx.num(3.0);
    cx.call("RoughnessSpectrum::shifted_db", || s.shifted_db(off));
    let target = cx.num(1e-6);
    cx.call("RoughnessSpectrum::scaled_to_rms", || {
        s.scaled_to_rms(target, v, lo, hi)
    });
    if let Some(t) = roughness_spectrum(cx) {
        cx.call("RoughnessSpectrum::combine_incoherent", || {
            s.combine_incoherent(&t)
        });
    }
    let mut b = Synthesis::builder()
        .speed_m_per_s(v)
        .sample_rate_hz(cx.num(20_000.0))
        .samples(cx.count(4096))
        .seed(cx.seed());
    if cx.coin(0.3) {
        if let Some(bs) = bands(cx) {
            b = b.bands(bs);
        }
    }
    if let Some(syn) = cx.call("Synthesis::build", || b.build()) {
        cx.call("Synthesis::bands", || syn.bands());
        if let Some(h) = cx.call("RoughnessSpectrum::synthesize", || s.synthesize(&syn)) {
            exercise_history(cx, &h);
        }
    }
    let (dx, n, seed) = (cx.num(1e-3), cx.count(2048), cx.seed());
    cx.call("RoughnessSpectrum::synthesize_profile", || {
        s.synthesize_profile(dx, n, seed)
    });
    let samples = cx.vec(1024, 1e-6);
    let fs = cx.num(20_000.0);
    if let Some(h) = cx.call("RoughnessHistory::new", || {
        RoughnessHistory::new(fs, samples)
    }) {
        exercise_history(cx, &h);
    }
}

fn exercise_history(cx: &mut Cx, h: &RoughnessHistory) {
    cx.eval("RoughnessHistory::rms_m", || h.rms_m());
    cx.eval("RoughnessHistory::period_s", || h.period_s());
    let t = cx.num(0.01);
    if t.is_finite() {
        cx.eval("RoughnessHistory::value_at", || h.value_at(t));
        cx.eval("Excitation::displacement_m", || h.displacement_m(t));
    }
    if let Some(b) = bands(cx) {
        cx.call("RoughnessHistory::band_spectrum", || h.band_spectrum(b));
    }
}

fn contact(cx: &mut Cx) {
    let m = cx.range(0.0, 0.999);
    if (0.0..=0.999).contains(&m) {
        cx.eval("complete_elliptic_k", || complete_elliptic_k(m));
        cx.eval("complete_elliptic_e", || complete_elliptic_e(m));
    } else {
        cx.touch("complete_elliptic_k", || complete_elliptic_k(m));
        cx.touch("complete_elliptic_e", || complete_elliptic_e(m));
    }
    if let Some(h) = hertz(cx) {
        exercise_contact(cx, &h);
        let p = cx.num(1e5);
        cx.call("Hertz::linear_stiffness", || h.linear_stiffness(p));
        cx.call("Hertz::contact_patch", || h.contact_patch(p));
    }
    if let Some(AnyContact::Linear(l)) = any_contact(cx) {
        exercise_contact(cx, &l);
    }
}

fn wheel(cx: &mut Cx) {
    match cx.pick(&[0, 1, 2]) {
        0 => {
            if let Some(w) = rigid(cx) {
                exercise_state_space(cx, "RigidWheel::receptance", &w);
            }
        }
        1 => {
            if let Some(w) = mass_spring(cx) {
                exercise_state_space(cx, "MassSpringWheel::receptance", &w);
            }
        }
        _ => {
            if let Some(w) = modal(cx) {
                exercise_state_space(cx, "ModalWheel::receptance", &w);
            }
        }
    }
}

fn track(cx: &mut Cx) {
    match cx.pick(&[0, 1, 2]) {
        0 | 1 => {
            let (Some(r), Some(f)) = (rail(cx), foundation(cx)) else {
                return;
            };
            if cx.coin(0.5) {
                if let Some(t) = cx.call("TimoshenkoTrack::new", || TimoshenkoTrack::new(r, f)) {
                    exercise_receptance(cx, "TimoshenkoTrack::receptance", &t);
                }
            } else if let Some(t) = cx.call("EulerBernoulliTrack::new", || {
                EulerBernoulliTrack::new(r, f)
            }) {
                exercise_receptance(cx, "EulerBernoulliTrack::receptance", &t);
            }
        }
        _ => {
            let (b, a) = rational_coefficients(cx);
            if let Some(t) = cx.call("RationalTrack::new", || RationalTrack::new(b, a)) {
                exercise_state_space(cx, "RationalTrack::receptance", &t);
                cx.eval("RationalTrack::static_receptance_m_per_n", || {
                    t.static_receptance_m_per_n()
                });
            }
        }
    }
}

fn system(cx: &mut Cx) {
    let n = cx.len(4).min(600);
    let m = if cx.coin(0.9) { n } else { cx.len(4).min(600) };
    let p = if cx.coin(0.9) { n } else { cx.len(4).min(600) };
    let a = DMatrix::from_fn(n, m, |i, j| {
        if i == j {
            -cx.num(100.0)
        } else {
            cx.num(1.0) * 0.1
        }
    });
    let b = DVector::from_fn(p, |_, _| cx.num(1.0));
    let c = DVector::from_fn(n, |_, _| cx.num(1e-9));
    if let Some(ss) = cx.call_with(
        "StateSpace::new",
        || StateSpace::new(a, b, c),
        |s| s.a().iter().copied().collect(),
    ) {
        exercise_state_space_matrices(cx, &ss);
    }
    let (b, a) = rational_coefficients(cx);
    let den = a;
    let num = if cx.coin(0.8) {
        b
    } else {
        b.into_iter().rev().collect()
    };
    if let Some(r) = cx.call_with(
        "Rational::new",
        || Rational::new(num, den),
        |r| {
            r.numerator()
                .iter()
                .chain(r.denominator())
                .copied()
                .collect()
        },
    ) {
        cx.eval("Rational::static_receptance_m_per_n", || {
            r.static_receptance_m_per_n()
        });
        cx.eval("Rational::time_scale_rad_per_s", || {
            r.time_scale_rad_per_s()
        });
        cx.eval("Rational::max_pole_magnitude_rad_per_s", || {
            r.max_pole_magnitude_rad_per_s()
        });
        if let Some(poles) = cx.touch("Rational::poles", || r.poles()) {
            if poles
                .iter()
                .any(|p| !(p.re.is_finite() && p.im.is_finite()))
            {
                cx.find(Kind::NonFinite, "Rational::poles", format!("{poles:?}"));
            }
        }
        if let Some(ps) = cx.touch("Rational::passivity", || r.passivity()) {
            if let Some(path) = first_non_finite(&ps) {
                cx.find(Kind::NonFinite, "Rational::passivity", path);
            }
        }
        exercise_receptance(cx, "Rational::receptance", &r);
        if let Some(ss) = cx.call_with(
            "Rational::state_space",
            || r.state_space(),
            |s| {
                s.a()
                    .iter()
                    .chain(s.b().iter())
                    .chain(s.c().iter())
                    .copied()
                    .collect()
            },
        ) {
            exercise_state_space_matrices(cx, &ss);
        }
    }
}

fn defect(cx: &mut Cx) {
    let passage = Passage::builder()
        .speed_m_per_s(cx.num(20.0))
        .arrival_s(cx.num(0.01))
        .duration_s(cx.num(0.1))
        .spacing_m(cx.num(1e-3));
    let passage = cx.call("Passage::build", || passage.build());
    match cx.pick(&[0, 1, 2, 3]) {
        0 => {
            let mut b = WheelFlat::builder()
                .depth_m(cx.num(1e-3))
                .wheel_radius_m(cx.num(0.46));
            if cx.coin(0.5) {
                b = b.rounded_length_m(cx.num(0.1));
            }
            if cx.coin(0.2) {
                b = b.new_shape();
            }
            let Some(f) = cx.call("WheelFlat::build", || b.build()) else {
                return;
            };
            let x = cx.num(0.01);
            if x.is_finite() {
                cx.eval("WheelFlat::profile_m", || f.profile_m(x));
                cx.eval("WheelFlat::input_m", || f.input_m(x));
            } else {
                cx.touch("WheelFlat::input_m", || f.input_m(x));
            }
            let dx = cx.num(1e-4);
            cx.call("WheelFlat::filtered_profile", || f.filtered_profile(dx));
            if let Some(p) = passage {
                if let Some(e) = cx.call("WheelFlat::excitation", || f.excitation(&p)) {
                    exercise_excitation(cx, &e);
                }
            }
        }
        1 => {
            let b = RailJoint::builder()
                .gap_m(cx.num(5e-3))
                .step_up_m(cx.num(1e-3) * if cx.coin(0.5) { -1.0 } else { 1.0 })
                .dip_depth_m(cx.num(1e-3))
                .dip_length_m(cx.num(0.5));
            let Some(j) = cx.call("RailJoint::build", || b.build()) else {
                return;
            };
            let x = cx.num(0.01);
            if x.is_finite() {
                cx.eval("RailJoint::profile_m", || j.profile_m(x));
            }
            let (r, before, after, dx) = (cx.num(0.46), cx.num(0.2), cx.num(0.2), cx.num(1e-4));
            cx.call("RailJoint::filtered_profile", || {
                j.filtered_profile(r, before, after, dx)
            });
            if let Some(p) = passage {
                if let Some(e) = cx.call("RailJoint::excitation", || j.excitation(&p, r)) {
                    exercise_excitation(cx, &e);
                }
            }
        }
        2 => {
            let x = cx.log_grid(500, 1e-3, 1.0);
            let y: Vec<f64> = (0..if cx.coin(0.9) { x.len() } else { cx.len(10) })
                .map(|_| cx.num(1e-4) - 1e-4)
                .collect();
            let p = if cx.coin(0.5) {
                cx.call("Profile::new", || Profile::new(x, y))
            } else {
                let (a, b, dx) = (cx.num(-0.1), cx.num(0.1), cx.num(1e-4));
                let depth = cx.num(1e-4);
                cx.call("Profile::sample", || {
                    Profile::sample(a, b, dx, |x| depth * (x * 50.0).cos())
                })
            };
            let Some(p) = p else { return };
            let r = cx.num(0.46);
            cx.call("geometric_filter", || geometric_filter(&p, r));
            let dx = cx.num(1e-4);
            if let Some(s) = cx.call("Profile::to_sampled", || p.to_sampled(dx)) {
                exercise_sampled(cx, s, passage);
            }
        }
        _ => {
            let (start, dx) = (cx.num(0.1) - 0.1, cx.num(1e-3));
            let samples = cx.vec(1000, 1e-5);
            if let Some(s) = cx.call("SampledProfile::new", || {
                SampledProfile::new(start, dx, samples)
            }) {
                exercise_sampled(cx, s, passage);
            }
            let (a, f) = (cx.num(1e-5), cx.num(500.0));
            if let Some(s) = cx.call("Sinusoid::new", || Sinusoid::new(a, f)) {
                let ph = cx.num(1.0);
                if let Some(s) = cx.call("Sinusoid::with_phase_rad", || s.with_phase_rad(ph)) {
                    exercise_excitation(cx, &s);
                }
            }
        }
    }
}

fn exercise_sampled(cx: &mut Cx, s: SampledProfile, passage: Option<Passage>) {
    let x = cx.num(0.05);
    if x.is_finite() {
        cx.eval("SampledProfile::value_at", || s.value_at(x));
    }
    let v = passage.map_or(20.0, |p| p.speed_m_per_s());
    let x0 = cx.num(0.0);
    if let Some(e) = cx.call("ProfileAtSpeed::new", || ProfileAtSpeed::new(s, v, x0)) {
        cx.eval("ProfileAtSpeed::end_time_s", || e.end_time_s());
        exercise_excitation(cx, &e);
    }
}

fn exercise_excitation<E: Excitation + std::fmt::Debug + ?Sized>(cx: &mut Cx, e: &E) {
    if cx.trace {
        println!("    excitation {e:?}");
    }
    for _ in 0..3 {
        let t = cx.rng_f64(-1.0, 10.0);
        cx.eval("Excitation::displacement_m", || e.displacement_m(t));
    }
    let t = cx.special();
    if t.is_finite() {
        cx.eval("Excitation::displacement_m", || e.displacement_m(t));
    } else {
        cx.touch("Excitation::displacement_m", || e.displacement_m(t));
    }
}

fn linear(cx: &mut Cx) {
    let track = presets::standard_track();
    let Some(w) = any_wheel(cx) else { return };
    let Some(c) = any_contact(cx) else { return };
    let p = cx.num(1e5);
    match cx.pick(&[0, 1, 2, 3]) {
        0 | 1 => {
            let lc = if cx.coin(0.5) {
                cx.call_with(
                    "LinearCoupling::from_contact",
                    || LinearCoupling::from_contact(&w, &track, &c, p),
                    |l| vec![l.contact_receptance_m_per_n()],
                )
            } else {
                let k = cx.num(1.4e9);
                cx.call_with(
                    "LinearCoupling::new",
                    || LinearCoupling::new(&w, &track, k),
                    |l| vec![l.contact_receptance_m_per_n()],
                )
            };
            let Some(lc) = lc else { return };
            let om = cx.num(2.0 * PI * 1000.0);
            let tr = |t: &wheelrail::linear::Transfer| {
                vec![
                    t.force_n_per_m.re,
                    t.force_n_per_m.im,
                    t.wheel.re,
                    t.wheel.im,
                    t.rail.re,
                    t.rail.im,
                    t.compression.re,
                    t.compression.im,
                ]
            };
            cx.call_with("LinearCoupling::transfer", || lc.transfer(om), tr);
            let f = cx.num(1000.0);
            cx.call_with("LinearCoupling::transfer_hz", || lc.transfer_hz(f), tr);
            if let Ok(band) = ThirdOctaveBand::new(cx.int(17, 37) as i32) {
                cx.call("LinearCoupling::band_average", || {
                    lc.band_average(band, |t| t.force_n_per_m)
                });
            }
            if let Some(r) = band_spectrum(cx) {
                for (name, out) in [
                    ("LinearCoupling::force_spectrum", lc.force_spectrum(&r)),
                    ("LinearCoupling::wheel_spectrum", lc.wheel_spectrum(&r)),
                    ("LinearCoupling::rail_spectrum", lc.rail_spectrum(&r)),
                ] {
                    cx.call(name, || out);
                }
                cx.call("hybrid::equivalent_roughness", || {
                    hybrid::equivalent_roughness(&r, &lc)
                });
                cx.call("hybrid::predict", || hybrid::predict(&r, &lc, &lc));
            }
            let freqs = cx.log_grid(50, 20.0, 5000.0);
            let lines: Vec<Complex64> = (0..if cx.coin(0.9) { freqs.len() } else { cx.len(5) })
                .map(|_| Complex64::new(cx.num(100.0), cx.num(100.0)))
                .collect();
            cx.call_with(
                "hybrid::equivalent_roughness_lines",
                || hybrid::equivalent_roughness_lines(&freqs, &lines, &lc),
                |v| v.iter().flat_map(|z| [z.re, z.im]).collect(),
            );
        }
        2 => {
            let n = cx.len(2).min(80);
            let m = if cx.coin(0.9) { n } else { cx.len(2).min(80) };
            let mk = |cx: &mut Cx, s: f64| {
                DMatrix::from_fn(n, m, |i, j| {
                    let d = if i == j { 1.0 } else { 0.1 };
                    Complex64::new(cx.num(s) * d, cx.num(s) * 0.1 * d)
                })
            };
            let (wm, rm, cm) = (mk(cx, 1e-9), mk(cx, 1e-9), mk(cx, 1e-9));
            let mc = cx.call_with(
                "MatrixCoupling::new",
                || MatrixCoupling::new(wm, rm, cm),
                |_| vec![],
            );
            if let Some(mc) = mc {
                let k = if cx.coin(0.9) { n } else { cx.len(2) };
                let r = DVector::from_fn(k, |_, _| Complex64::new(cx.num(1e-6), 0.0));
                cx.call_with(
                    "MatrixCoupling::response",
                    || mc.response(&r),
                    |o| {
                        o.force()
                            .iter()
                            .chain(o.wheel().iter())
                            .chain(o.rail().iter())
                            .flat_map(|z| [z.re, z.im])
                            .collect()
                    },
                );
            }
        }
        _ => {
            let Some(s) = roughness_spectrum(cx) else {
                return;
            };
            let mut a = Advisor::new(&w, &track, c);
            if cx.coin(0.3) {
                if let Some(b) = bands(cx) {
                    a = a.bands(b);
                }
            }
            let v = cx.num(30.0);
            cx.call("Advisor::advise", || a.advise(&s, v, p));
        }
    }
}

fn settings(cx: &mut Cx) -> Option<RunSettings> {
    let b = RunSettings::builder()
        .preload_n(cx.num(5e4))
        .sample_rate_hz(cx.num(20_000.0))
        .duration_s(cx.num(0.02))
        .settle_s(cx.num(0.01));
    cx.call("RunSettings::build", || b.build())
}

fn solver(cx: &mut Cx) {
    let Some(w) = any_wheel(cx) else { return };
    let track = if cx.coin(0.8) {
        presets::standard_track_fit()
    } else {
        let (b, a) = rational_coefficients(cx);
        let Some(t) = cx.call("RationalTrack::new", || RationalTrack::new(b, a)) else {
            return;
        };
        t
    };
    let Some(c) = any_contact(cx) else { return };
    let Some(i) = integrator(cx) else { return };
    let Some(s) = settings(cx) else { return };
    let solver = InteractionSolver::new(w, track, c, i);
    let p = s.preload_n();
    cx.call("InteractionSolver::coupled_max_rate", || {
        solver.coupled_max_rate(p)
    });
    let p2 = cx.num(5e4);
    cx.call("RunSettings::with_preload_n", || s.with_preload_n(p2));
    let exc: Box<dyn Excitation> = match cx.pick(&[0, 1, 2, 3]) {
        0 => Box::new(Smooth),
        1 => {
            let (a, f) = (cx.num(1e-5), cx.num(500.0));
            let Some(e) = cx.call("Sinusoid::new", || Sinusoid::new(a, f)) else {
                return;
            };
            Box::new(e)
        }
        2 => {
            let case = cx.pick(&[
                PaperRoughness::Moderate,
                PaperRoughness::Corrugated,
                PaperRoughness::Extreme,
            ]);
            let Some(sp) = cx.call("PaperRoughness::spectrum", || case.spectrum(30.0)) else {
                return;
            };
            let b = Synthesis::builder()
                .speed_m_per_s(30.0)
                .sample_rate_hz(s.sample_rate_hz())
                .samples(cx.count(4096))
                .seed(cx.seed());
            let Some(syn) = cx.call("Synthesis::build", || b.build()) else {
                return;
            };
            let Some(h) = cx.call("RoughnessSpectrum::synthesize", || sp.synthesize(&syn)) else {
                return;
            };
            Box::new(h)
        }
        _ => {
            let f = WheelFlat::builder()
                .depth_m(cx.num(1e-3))
                .wheel_radius_m(0.46)
                .build();
            let Some(f) = cx.call("WheelFlat::build", || f) else {
                return;
            };
            let pb = Passage::builder()
                .speed_m_per_s(cx.num(20.0))
                .arrival_s(0.005)
                .duration_s(s.duration_s().min(1.0))
                .spacing_m(1e-3);
            let Some(pa) = cx.call("Passage::build", || pb.build()) else {
                return;
            };
            let Some(e) = cx.call("WheelFlat::excitation", || f.excitation(&pa)) else {
                return;
            };
            Box::new(e)
        }
    };
    if cx.coin(0.2) {
        let Some(l) = cx.call_with(
            "InteractionSolver::linearised",
            || solver.linearised(p),
            |_| vec![],
        ) else {
            return;
        };
        run_solver(cx, &l, &*exc, &s);
    } else {
        run_solver(cx, &solver, &*exc, &s);
    }
}

fn run_solver<W, T, C, I>(
    cx: &mut Cx,
    solver: &InteractionSolver<W, T, C, I>,
    exc: &dyn Excitation,
    s: &RunSettings,
) where
    W: wheelrail::wheel::WheelModel,
    T: wheelrail::track::TrackModel,
    C: ContactLaw,
    I: wheelrail::integrate::Integrator,
{
    match cx.pick(&[0, 1, 2, 3, 4]) {
        4 => {
            // the run protocol of every solver, with a hostile number of excitations
            let n = if cx.coin(0.8) { 1 } else { cx.len(2).min(16) };
            let excitations = vec![exc; n];
            cx.cancellable_with(
                "TimeDomainSolver::run_contacts(Full)",
                |d| solver.run_contacts(&excitations, s, FullRecorder::default(), d),
                |run| {
                    let mut v = vec![run.sample_rate_hz(), run.preload_n(), run.start_time_s()];
                    for sim in run {
                        v.extend_from_slice(sim.force_n());
                        v.extend_from_slice(sim.compression_m());
                        v.extend_from_slice(sim.wheel_displacement_m());
                        v.extend_from_slice(sim.rail_displacement_m());
                        v.extend_from_slice(sim.excitation_m());
                    }
                    v
                },
            );
        }
        0 => {
            if let Some(sim) = cx.cancellable("InteractionSolver::run_with(Full)", |d| {
                solver.run_with(exc, s, FullRecorder::default(), d)
            }) {
                let b = BandSet::new(500.0, 5000.0).expect("valid bands");
                cx.call("Simulation::force_band_spectrum", || {
                    sim.force_band_spectrum(b)
                });
                cx.call("Simulation::loss_episodes", || Ok(sim.loss_episodes()));
            }
        }
        1 => {
            if let Some(h) = cx.cancellable("InteractionSolver::run_with(Force)", |d| {
                solver.run_with(exc, s, ForceRecorder::default(), d)
            }) {
                let b = BandSet::new(500.0, 5000.0).expect("valid bands");
                cx.call("ForceHistory::force_band_spectrum", || {
                    h.force_band_spectrum(b)
                });
            }
        }
        2 => {
            cx.cancellable("InteractionSolver::run_with(Peak)", |d| {
                solver.run_with(exc, s, PeakRecorder::default(), d)
            });
        }
        _ => {
            let Some(b) = bands(cx) else { return };
            let seg = cx.count(2048);
            let Some(r) = cx.call_with(
                "BandRecorder::new",
                || BandRecorder::new(b, seg),
                |_| vec![],
            ) else {
                return;
            };
            cx.cancellable("InteractionSolver::run_with(Band)", |d| {
                solver.run_with(exc, s, r, d)
            });
        }
    }
}

fn study(cx: &mut Cx) {
    let mut b = StudyConfig::builder()
        .sample_rate_hz(cx.num(20_000.0))
        .duration_s(cx.num(0.05))
        .settle_s(cx.num(0.01))
        .seeds(cx.count(2))
        .base_seed(cx.seed());
    if cx.coin(0.3) {
        if let Some(bs) = bands(cx) {
            b = b.bands(bs);
        }
    }
    if cx.coin(0.2) {
        if let Some(bs) = bands(cx) {
            b = b.synthesis_bands(bs);
        }
    }
    let Some(config) = cx.call_with("StudyConfig::build", || b.build(), |_| vec![]) else {
        return;
    };
    let Some(w) = any_wheel(cx) else { return };
    let Some(c) = any_contact(cx) else { return };
    let Some(i) = integrator(cx) else { return };
    let st = RoughnessStudy::new(w, presets::standard_track_fit(), c, i, config);
    let n = cx.len(2).min(6);
    let mut cases = Vec::new();
    for _ in 0..n {
        let Some(s) = roughness_spectrum(cx) else {
            continue;
        };
        let (p, v) = (cx.num(5e4), cx.num(30.0));
        if let Some(case) = cx.call_with(
            "StudyCase::new",
            || StudyCase::new(s, p, v),
            |c| vec![c.preload_n(), c.speed_m_per_s()],
        ) {
            cases.push(case);
        }
    }
    if let Some(case) = cases.first() {
        let idx = cx.count(0);
        cx.cancellable("RoughnessStudy::run_case_observed", |d| {
            st.run_case_observed(case, idx, d)
        });
    }
    if cx.coin(0.3) {
        let d = wheelrail::observe::Deadline::after(crate::cx::DEADLINE);
        cx.cancellable("RoughnessStudy::sweep_observed", |_| {
            st.sweep_observed(&cases, &d)
        });
    }
}

fn fit(cx: &mut Cx) {
    let b = FitOptions::builder()
        .low_hz(cx.num(50.0))
        .high_hz(cx.num(5000.0))
        .order(cx.count(4).min(1 << 20))
        .band_points(cx.count(100))
        .below_factor(cx.num(20.0))
        .above_factor(cx.num(10.0))
        .out_of_band_points(cx.count(20))
        .below_band_weight(cx.num(1.0))
        .above_band_weight(cx.num(1.0))
        .static_weight(cx.num(30.0))
        .min_damping_ratio(cx.num(1e-3))
        .starts(cx.count(2))
        .sk_iterations(cx.count(10))
        .lm_iterations(cx.count(50))
        .max_static_error(cx.num(0.05));
    let Some(o) = cx.call("FitOptions::build", || b.build()) else {
        return;
    };
    let target: Box<dyn Receptance> = match cx.pick(&[0, 1, 2]) {
        0 => Box::new(presets::standard_track()),
        1 => Box::new(EulerBernoulliTrack::standard()),
        _ => match mass_spring(cx) {
            Some(w) => Box::new(w),
            None => return,
        },
    };
    let audit = |(r, rep): &(Rational, FitReport)| {
        let mut v: Vec<f64> = r
            .numerator()
            .iter()
            .chain(r.denominator())
            .copied()
            .collect();
        if first_non_finite(rep).is_some() {
            v.push(f64::NAN);
        }
        v
    };
    let fitted = cx.cancellable_with(
        "fit_rational_observed",
        |d| fit_rational_observed(&*target, &o, d),
        audit,
    );
    if let Some((r, _)) = fitted {
        cx.call("FitReport::evaluate", || {
            FitReport::evaluate(&r, &*target, &o)
        });
        if let Some(t) = cx.call("RationalTrack::from_rational", || {
            RationalTrack::from_rational(r)
        }) {
            exercise_state_space(cx, "RationalTrack::receptance", &t);
        }
    }
}

/// Recorders driven by hand, as a user-written run loop would: hostile run descriptions and
/// samples.
fn recorder(cx: &mut Cx) {
    let mut info = RunInfo::new(
        cx.num(20_000.0),
        cx.num(5e4),
        cx.count(256) as u64,
        cx.num(0.01) - 0.01,
    );
    // the recorder of one contact of several, with or without lateral channels
    if cx.coin(0.3) {
        info = info.with_contact(cx.count(1), cx.count(3));
    }
    if cx.coin(0.3) {
        info = info.with_lateral(true);
    }
    let lateral = cx.coin(0.3);
    let n = (info.recorded_samples as usize).min(4096);
    let samples: Vec<Sample> = (0..if cx.coin(0.9) { n } else { cx.len(10) })
        .map(|i| {
            let t = i as f64 / 20_000.0;
            let s = Sample::new(
                t,
                cx.num(5e4),
                cx.num(5e-5),
                cx.num(1e-4),
                cx.num(1e-4),
                cx.num(1e-6) - 1e-6,
            );
            if lateral {
                s.with_lateral(cx.num(1e3), cx.num(1e-5), cx.num(1e-5))
            } else {
                s
            }
        })
        .collect();
    let stats = StepStats::default();
    macro_rules! drive {
        ($name:expr, $rec:expr) => {{
            let mut r = $rec;
            if cx
                .call_with(concat!($name, "::begin"), || r.begin(&info), |_| vec![])
                .is_some()
            {
                for s in &samples {
                    r.record(s);
                }
                cx.call(concat!($name, "::finish"), || r.finish(&info, stats));
            }
        }};
    }
    match cx.pick(&[0, 1, 2, 3]) {
        0 => drive!("FullRecorder", FullRecorder::default()),
        1 => drive!("ForceRecorder", ForceRecorder::default()),
        2 => drive!("PeakRecorder", PeakRecorder::default()),
        _ => {
            let Some(b) = bands(cx) else { return };
            let seg = cx.count(1024);
            if let Some(r) = cx.call_with(
                "BandRecorder::new",
                || BandRecorder::new(b, seg),
                |_| vec![],
            ) {
                drive!("BandRecorder", r);
            }
        }
    }
}

/// An ODE `ẏ = −λ y` with hostile size, rate and time interval, stepped by hand.
#[derive(Debug)]
struct Decay {
    dim: usize,
    rate: f64,
}

impl wheelrail::integrate::OdeSystem for Decay {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        for (d, v) in dy.iter_mut().zip(y) {
            *d = -self.rate * v;
        }
    }
    fn max_rate_rad_per_s(&self) -> f64 {
        self.rate
    }
}

fn integrate(cx: &mut Cx) {
    let Some(i) = integrator(cx) else { return };
    let sys = Decay {
        dim: cx.count(4).min(1 << 16),
        rate: cx.num(1e3),
    };
    let ws_dim = if cx.coin(0.9) { sys.dim } else { cx.count(4) };
    let mut ws = cx.touch("Integrator::workspace", || i.workspace(ws_dim));
    let dt = cx.num(1e-4);
    let Some(plan) = cx.call_with("Integrator::plan", || i.plan(&sys, dt), |_| vec![]) else {
        return;
    };
    let Some(ws) = ws.as_mut() else { return };
    let mut y = vec![1.0; if cx.coin(0.9) { sys.dim } else { cx.len(4) }];
    let (t0, t1) = (cx.num(0.1) - 0.1, cx.num(1e-4));
    let stepped = cx.call_with(
        "Integrator::advance",
        || i.advance(&sys, &plan, t0, t0 + t1, &mut y, ws),
        |_| vec![],
    );
    if stepped.is_some() && y.iter().any(|v| !v.is_finite()) {
        cx.find(
            Kind::NonFinite,
            "Integrator::advance",
            "Ok left a non-finite state".into(),
        );
    }
    cx.touch("Integrator::stats", || i.stats(ws));
    cx.touch("Integrator::reset", || i.reset(ws));
}

/// Contact filters and the mattress, frequency and time domain.
fn contact_filters(cx: &mut Cx) {
    use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter, FilterCurve};
    use wheelrail::contact::{Mattress, MattressContact};
    let lam = if cx.coin(0.8) {
        10f64.powf(cx.rng_f64(-4.0, 0.5))
    } else {
        cx.special()
    };
    match cx.pick(&[0, 1, 2, 3, 4]) {
        0 => {
            let (a, b, al) = (cx.num(7e-3), cx.num(5e-3), cx.num(1.0));
            if let Some(f) = cx.call("AnalyticalFilter::new", || AnalyticalFilter::new(a, b, al)) {
                if lam.is_finite() && lam > 0.0 {
                    cx.eval("AnalyticalFilter::band_attenuation_db", || {
                        f.band_attenuation_db(lam)
                    });
                    cx.eval("AnalyticalFilter::power", || f.power(2.0 * PI / lam));
                }
                if let Some(r) = roughness_spectrum(cx) {
                    cx.call("ContactFilter::apply", || f.apply(&r));
                }
            }
        }
        1 => {
            let (d, w) = (cx.num(0.9), cx.num(5e4));
            if let Some(f) = cx.call("CnossosFilter::new", || CnossosFilter::new(d, w)) {
                if lam.is_finite() && lam > 0.0 {
                    cx.eval("CnossosFilter::band_attenuation_db", || {
                        f.band_attenuation_db(lam)
                    });
                }
            }
        }
        2 => {
            let w = cx.log_grid(20, 0.1, 0.001);
            let a: Vec<f64> = (0..if cx.coin(0.9) { w.len() } else { cx.len(5) })
                .map(|_| cx.num(10.0) - 10.0)
                .collect();
            if let Some(f) = cx.call("FilterCurve::new", || FilterCurve::new(w, a)) {
                if lam.is_finite() && lam > 0.0 {
                    cx.eval("FilterCurve::band_attenuation_db", || {
                        f.band_attenuation_db(lam)
                    });
                }
            }
        }
        3 => {
            let (k, r, h) = (cx.num(1e11), cx.num(0.25), cx.num(1e-4));
            let Some(m) = cx.call("Mattress::new", || Mattress::new(k, r, h)) else {
                return;
            };
            let d = cx.num(1e-4);
            let rmin = cx.num(1e-5) - 1e-5;
            cx.touch("Mattress::force", || {
                m.force(d, rmin, |x| 1e-6 * (x * 300.0).sin())
            });
            let n = cx.len(4000).min(40_000);
            let amp = cx.num(1e-5);
            let s: Vec<f64> = (0..n).map(|i| amp * (i as f64 * 0.05).sin()).collect();
            let dx = cx.num(5e-5);
            let Some(p) = cx.call("SampledProfile::new", || SampledProfile::new(0.0, dx, s)) else {
                return;
            };
            let Some(b) = bands(cx) else { return };
            let w = cx.num(1e5);
            cx.cancellable("Mattress::filter_from_profiles_observed", |d| {
                m.filter_from_profiles_observed(std::slice::from_ref(&p), w, b, d)
            });
        }
        _ => {
            let Some(h) = hertz(cx) else { return };
            let w = cx.num(1e5);
            let Some(m) = cx.call("Mattress::matched", || Mattress::matched(&h, w)) else {
                return;
            };
            let n = cx.len(2000).min(20_000);
            let amp = cx.num(1e-5);
            let s: Vec<f64> = (0..n).map(|i| amp * (i as f64 * 0.01).cos()).collect();
            let (dx, v, x0) = (cx.num(1e-4), cx.num(20.0), cx.num(0.02));
            let Some(p) = cx.call("SampledProfile::new", || SampledProfile::new(0.0, dx, s)) else {
                return;
            };
            let Some(pa) = cx.call("ProfileAtSpeed::new", || ProfileAtSpeed::new(p, v, x0)) else {
                return;
            };
            let Some(c) = cx.call_with(
                "MattressContact::new",
                || MattressContact::new(m, pa),
                |_| vec![],
            ) else {
                return;
            };
            let d = cx.num(1e-4);
            let t = cx.rng_f64(0.0, 0.1);
            if cx.trace {
                println!("  d {d:e} at t {t:e}; profile of {n} samples of {amp:e} m at {dx:e} m, speed {v:e}, start {x0:e}, preload {w:e}");
            }
            // a NaN compression gives a NaN force by design (it must not pass as loss of
            // contact): audited only for a number
            let d = d.clamp(-1.0, 1.0);
            if d.is_nan() {
                cx.touch("MattressContact::force_at", || c.force_at(d, t));
                cx.touch("MattressContact::separation_at", || c.separation_at(d, t));
            } else {
                cx.eval("MattressContact::force_at", || c.force_at(d, t));
                cx.eval("MattressContact::separation_at", || c.separation_at(d, t));
            }
            cx.call("MattressContact::static_compression_at", || {
                c.static_compression_at(w, t)
            });
            let Some(s) = settings(cx) else { return };
            let solver = InteractionSolver::new(
                MassSpringWheel::default(),
                presets::standard_track_fit(),
                c,
                Rk4::default(),
            );
            if cx.coin(0.8) {
                cx.cancellable("InteractionSolver::run_with(Mattress)", |d| {
                    solver.run_with(&Smooth, &s, PeakRecorder::default(), d)
                });
            } else {
                let e = Sinusoid::new(1e-6, 100.0).unwrap_or_else(|_| unreachable!());
                cx.cancellable("InteractionSolver::run_with(Mattress + roughness)", |d| {
                    solver.run_with(&e, &s, PeakRecorder::default(), d)
                });
            }
        }
    }
}

/// Radiation, sound power and the hybrid chain.
fn sound(cx: &mut Cx) {
    use wheelrail::radiation::{
        Air, ModeFamily, NoiseModel, Radiation, RadiationEfficiency, RailRadiation,
        SleeperRadiation, WheelRadiation,
    };
    let f = if cx.coin(0.8) {
        10f64.powf(cx.rng_f64(-3.0, 9.0))
    } else {
        cx.special()
    };
    let air = Air::standard();
    let eff = match cx.pick(&[0, 1, 2, 3, 4]) {
        0 => cx.call_with(
            "RadiationEfficiency::high_pass",
            || RadiationEfficiency::high_pass(cx_num_static(600.0), 3.0),
            |_| vec![],
        ),
        1 => {
            let (a, n) = (cx.num(0.08), cx.count(1).min(1 << 10) as u32);
            cx.call_with(
                "RadiationEfficiency::cylinder",
                || RadiationEfficiency::cylinder(a, n),
                |_| vec![],
            )
        }
        2 => {
            let (a, n) = (cx.num(0.2), cx.count(1).min(1 << 10) as u32);
            cx.call_with(
                "RadiationEfficiency::sphere",
                || RadiationEfficiency::sphere(a, n),
                |_| vec![],
            )
        }
        3 => {
            let a = cx.num(0.2);
            cx.call_with(
                "RadiationEfficiency::baffled_piston",
                || RadiationEfficiency::baffled_piston(a),
                |_| vec![],
            )
        }
        _ => Some(RadiationEfficiency::unity()),
    };
    if let Some(e) = eff {
        if f.is_finite() {
            cx.eval("RadiationEfficiency::value", || e.value(f, &air));
        } else {
            cx.touch("RadiationEfficiency::value", || e.value(f, &air));
        }
        let w = cx.num(0.15);
        cx.call_with(
            "RailRadiation::new",
            || RailRadiation::new(e, w),
            |_| vec![],
        );
        let sa = cx.num(0.3);
        cx.call_with(
            "SleeperRadiation::new",
            || SleeperRadiation::new(sa, e),
            |_| vec![],
        );
    }
    let (rho, c) = (cx.num(1.2), cx.num(343.0));
    cx.call("Air::new", || Air::new(rho, c));
    let (area, mass) = (cx.num(1.27), cx.num(350.0));
    let wr = cx.call_with(
        "WheelRadiation::new",
        || WheelRadiation::new(area, mass),
        |_| vec![],
    );
    let fams: Vec<ModeFamily> = (0..cx.len(12).min(400))
        .map(|i| {
            if i % 3 == 0 {
                ModeFamily::Axial
            } else {
                ModeFamily::Radial
            }
        })
        .collect();
    let wr = wr.and_then(|w| {
        cx.call_with(
            "WheelRadiation::with_families",
            || w.with_families(fams),
            |_| vec![],
        )
    });
    let radiation =
        Radiation::reference().with_wheel(wr.or_else(|| Some(WheelRadiation::reference())));
    let Some(wheel) = modal(cx) else { return };
    let track = presets::standard_track();
    let Some(contact) = any_contact(cx) else {
        return;
    };
    let p = cx.num(1e5);
    let Some(model) = cx.call_with(
        "NoiseModel::new",
        || NoiseModel::new(&wheel, &track, &contact, p, radiation.clone()),
        |_| vec![],
    ) else {
        return;
    };
    let model = if cx.coin(0.3) {
        match cx.call_with(
            "NoiseModel::with_sleepers",
            || {
                NoiseModel::new(&wheel, &track, &contact, p, radiation.clone())?
                    .with_sleepers(&track, SleeperRadiation::reference())
            },
            |_| vec![],
        ) {
            Some(m) => m,
            None => model,
        }
    } else {
        model
    };
    let v = cx.num(30.0);
    let Some(b) = bands(cx) else { return };
    if let Some(r) = roughness_spectrum(cx) {
        if let Some(sp) = cx.call("NoiseModel::rolling_noise", || {
            model.rolling_noise(&r, v, b)
        }) {
            let (rec, win) = (cx.num(0.25), cx.num(0.125));
            cx.call("SoundPower::rescaled", || sp.rescaled(rec, win));
            let (w, spc) = (cx.num(0.125), cx.num(20.0));
            cx.call("SoundPower::spacing_average_lwa_db", || {
                sp.spacing_average_lwa_db(w, v, spc)
            });
            let t = cx.num(0.25);
            cx.call("SoundPower::energy_level_a_db", || sp.energy_level_a_db(t));
        }
    }
    let simple_wheel = presets::mass_spring_wheel();
    let simple_track = presets::standard_track_fit();
    let Some(simple) = cx.call_with(
        "LinearCoupling::from_contact",
        || LinearCoupling::from_contact(&simple_wheel, &simple_track, &presets::hertz(), 1e5),
        |_| vec![],
    ) else {
        return;
    };
    let freqs = cx.log_grid(500, 5.0, 8000.0);
    let ms: Vec<f64> = (0..if cx.coin(0.9) {
        freqs.len()
    } else {
        cx.len(10)
    })
        .map(|_| cx.num(1e4))
        .collect();
    cx.call("NoiseModel::from_force_lines", || {
        model.from_force_lines(&freqs, &ms, &simple, v, b)
    });
    if cx.coin(0.2) {
        let force: Vec<f64> = (0..cx.len(4096))
            .map(|i| 1e5 + cx.num(1e3) * (i as f64 * 0.3).sin())
            .collect();
        let fs = cx.num(20_000.0);
        cx.call("NoiseModel::from_force_record", || {
            model.from_force_record(&force, fs, 1e5, &simple, v, b)
        });
    }
    if cx.coin(0.1) {
        let solver = InteractionSolver::new(
            presets::mass_spring_wheel(),
            presets::standard_track_fit(),
            presets::hertz(),
            Rk4::default(),
        );
        let Some(s) = settings(cx) else { return };
        let e = Sinusoid::new(1e-6, 500.0).unwrap_or_else(|_| unreachable!());
        if let Some(n) = cx.cancellable("hybrid::impact_noise", |d| {
            wheelrail::hybrid::impact_noise(&solver, &e, &s, &model, v, b, d)
        }) {
            cx.call("ImpactNoise::sound_energy_a_db", || n.sound_energy_a_db());
            let t = cx.num(0.125);
            cx.call("ImpactNoise::equivalent_lwa_db", || n.equivalent_lwa_db(t));
        }
    }
}

/// A constant through the hostile generator's plumbing without borrowing the context twice.
fn cx_num_static(x: f64) -> f64 {
    x
}

/// Measured roughness (EN 15610 manner), CSV parsing of mutated tables, sweeps.
fn measured(cx: &mut Cx) {
    use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec};
    match cx.pick(&[0, 1, 2]) {
        0 => {
            let spec = ProfileAnalysisSpec {
                segment_length_m: cx.num(1.0),
                overlap: cx.num(0.5).clamp(-1.0, 2.0),
                spike_curvature_per_m: if cx.coin(0.8) {
                    Some(cx.num(1e3))
                } else {
                    None
                },
                min_lines_per_band: cx.count(16),
            };
            let longest = cx.num(0.4);
            cx.call("ProfileAnalysisSpec::segment_length_resolving_m", || {
                spec.segment_length_resolving_m(longest)
            });
            let Some(a) = cx.call_with(
                "ProfileAnalysis::new",
                || ProfileAnalysis::new(spec),
                |_| vec![],
            ) else {
                return;
            };
            let n = cx.len(20_000);
            let (amp, dx) = (cx.num(1e-5), cx.num(2.5e-4));
            let r: Vec<f64> = (0..n).map(|i| amp * ((i as f64) * 0.37).sin()).collect();
            if let Some(m) = cx.call("ProfileAnalysis::analyse", || a.analyse(dx, &r)) {
                cx.call("MeasuredRoughness::compare", || {
                    m.compare(&RoughnessSpectrum::iso3095_limit())
                });
                cx.call("MeasuredRoughness::compare_iso3095", || m.compare_iso3095());
                let (l, sh) = (cx.num(0.4), cx.num(3e-3));
                cx.call("MeasuredRoughness::compare_in", || {
                    m.compare_in(&RoughnessSpectrum::iso3095_limit(), l, sh)
                });
            }
            let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
            cx.call("ProfileAnalysis::analyse_record", || {
                a.analyse_record(&x, &r)
            });
        }
        1 => {
            let mut text = String::from(if cx.coin(0.5) {
                "wavelength_m,level_db\n"
            } else {
                "distance_m,displacement_um\n"
            });
            for _ in 0..cx.len(40) {
                let (a, b) = (cx.num(0.01), cx.num(3.0));
                let sep = if cx.coin(0.95) { "," } else { ";" };
                text.push_str(&format!("{a:e}{sep}{b:e}\n"));
                if cx.coin(0.05) {
                    text.push_str("# comment\n\n");
                }
            }
            cx.call("csv::roughness_spectrum_from_csv", || {
                wheelrail::csv::roughness_spectrum_from_csv(&text)
            });
            cx.call("csv::profile_from_csv", || {
                wheelrail::csv::profile_from_csv(&text)
            });
        }
        _ => {
            let speeds: Vec<f64> = (0..cx.len(2).min(4)).map(|_| cx.num(20.0)).collect();
            let loads: Vec<f64> = (0..cx.len(2).min(4)).map(|_| cx.num(5e4)).collect();
            let seeds: Vec<u64> = (0..cx.len(2).min(4)).map(|_| cx.seed()).collect();
            // one wheel, a bogie, lateral coupling: every configuration sweeps
            let base = [
                crate::json::SCENARIO,
                include_str!("../../docs/scenario_bogie.json"),
                include_str!("../../docs/scenario_lateral.json"),
            ][cx.rng_index(3)];
            let Ok(sc) = wheelrail::scenario::Scenario::from_json(base) else {
                return;
            };
            let spec = wheelrail::scenario::SweepSpec {
                scenario: sc,
                speeds_m_per_s: speeds,
                loads_n: loads,
                seeds,
            };
            if let Some(sw) = cx.call_with(
                "Sweep::new",
                || wheelrail::scenario::Sweep::new(spec),
                |_| vec![],
            ) {
                let (k, n) = (cx.count(0), cx.count(3));
                cx.call("Sweep::shard", || sw.shard(k, n));
                let i = cx.count(1);
                cx.call_with("Sweep::scenario_at", || sw.scenario_at(i), |_| vec![]);
                if cx.coin(0.2) {
                    cx.cancellable("Sweep::run_point_observed", |d| sw.run_point_observed(i, d));
                }
            }
        }
    }
}

/// The discretely supported, pin-jointed and moving-load tracks and the wheel sets.
fn discrete_supports(cx: &mut Cx) {
    let (Some(r), Some(f)) = (rail(cx), foundation(cx)) else {
        return;
    };
    let beam = cx.pick(&[BeamTheory::Timoshenko, BeamTheory::EulerBernoulli]);
    if cx.trace {
        println!("  {r:?} on {f:?}, {beam:?}");
    }
    match cx.pick(&[0, 1, 2, 3]) {
        0 => {
            let Some(t) = cx.call_with(
                "DiscreteTrack::new",
                || DiscreteTrack::new(r, f, beam),
                |_| vec![],
            ) else {
                return;
            };
            let w = 2.0 * PI * 10f64.powf(cx.rng_f64(-2.0, 5.0));
            let (x, y) = (cx.num(0.3), cx.num(2.0));
            if cx.trace {
                println!("  ω {w:e} rad/s, x {x:e} m, y {y:e} m");
            }
            let w2 = if cx.coin(0.2) { cx.special() } else { w };
            cx.call_with(
                "DiscreteTrack::receptance_at",
                || t.receptance_at(w2, x),
                |a| vec![a.re, a.im],
            );
            cx.call_with(
                "DiscreteTrack::transfer_receptance",
                || t.transfer_receptance(w, x, y),
                |a| vec![a.re, a.im],
            );
            cx.call("DiscreteTrack::decay_rate_db_per_m", || {
                t.decay_rate_db_per_m(w2)
            });
            cx.eval("DiscreteTrack::pinned_pinned_frequency_hz", || {
                t.pinned_pinned_frequency_hz()
            });
            if let Some(p) = cx.call_with("DiscreteTrack::at", || t.at(x), |_| vec![]) {
                let a = cx.touch("DiscreteTrackPoint::receptance", || p.receptance(w));
                if let Some(a) = a {
                    // NaN is the documented answer where neither method converges (as
                    // `receptance_at` says); an active value never is
                    let unconverged = t.receptance_at(w, x).is_err();
                    let nan = a.re.is_nan() && a.im.is_nan();
                    let finite = a.re.is_finite() && a.im.is_finite();
                    if !(finite || nan && unconverged) || a.im > 1e-9 * a.norm() {
                        cx.find(
                            Kind::NonFinite,
                            "DiscreteTrackPoint::receptance",
                            format!("{a} at {w} rad/s"),
                        );
                    }
                }
            }
        }
        1 => {
            let Some(t) = cx.call_with(
                "PinJointedTrack::new",
                || PinJointedTrack::new(r, f, beam),
                |_| vec![],
            ) else {
                return;
            };
            let a = cx.num(0.3);
            if let Some(p) = cx.call_with("PinJointedTrack::at", || t.at(a), |_| vec![]) {
                exercise_receptance(cx, "PinJointedPoint::receptance", &p);
            }
            let w = cx.special();
            cx.call_with(
                "PinJointedTrack::receptance_at",
                || t.receptance_at(w, a),
                |v| vec![v.re, v.im],
            );
        }
        2 => {
            let wheel = RigidWheel::default();
            let track = TimoshenkoTrack::standard();
            let n = cx.len(3).min(20);
            let positions: Vec<f64> = (0..n).map(|i| -2.5 * i as f64 + cx.num(0.1)).collect();
            let k = cx.num(1.4e9);
            let discrete = DiscreteTrack::standard();
            let t: &dyn TransferReceptance = if cx.coin(0.7) { &track } else { &discrete };
            let Some(set) = cx.call_with(
                "WheelSet::new",
                || wheelrail::linear::WheelSet::new(&wheel, t, k, positions),
                |_| vec![],
            ) else {
                return;
            };
            let w = 2.0 * PI * cx.num(800.0);
            let v = cx.num(30.0);
            cx.call_with(
                "WheelSet::forces_for_rail_roughness",
                || set.forces_for_rail_roughness(w, v),
                |f| f.iter().flat_map(|c| [c.re, c.im]).collect(),
            );
            let i = cx.count(1);
            cx.call_with(
                "WheelSet::effective_rail_receptance",
                || set.effective_rail_receptance(w, i),
                |a| vec![a.re, a.im],
            );
        }
        _ => {
            let b = MovingLoadRail::builder()
                .foundation(f)
                .rail(r)
                .bays(cx.count(12))
                .max_frequency_hz(cx.num(800.0))
                .speed_m_per_s(cx.num(20.0).abs())
                .start_m(cx.num(0.1));
            let Some(rail) = cx.call_with("MovingLoadRailBuilder::build", || b.build(), |_| vec![])
            else {
                return;
            };
            let x = rail.middle_support_m() + cx.num(0.3);
            let w = 2.0 * PI * cx.num(300.0);
            cx.call_with(
                "MovingLoadRail::receptance_at_position",
                || rail.receptance_at_position(w, x),
                |a| vec![a.re, a.im],
            );
            let fs = cx.num(4096.0);
            let dur = cx.num(0.005);
            let Some(st) = cx.call_with(
                "RunSettings::build",
                || {
                    RunSettings::builder()
                        .preload_n(1e5)
                        .sample_rate_hz(fs)
                        .duration_s(dur)
                        .build()
                },
                |_| vec![],
            ) else {
                return;
            };
            let wheels: Vec<f64> = if cx.coin(0.5) {
                vec![0.0]
            } else {
                vec![0.0, -cx.num(2.5)]
            };
            let n = wheels.len();
            if let Some(solver) = cx.call_with(
                "WheelSetSolver::new",
                || {
                    wheelrail::solver::WheelSetSolver::new(
                        RigidWheel::default(),
                        rail.clone(),
                        presets::hertz(),
                        Rk4::default(),
                        wheels,
                    )
                },
                |_| vec![],
            ) {
                let ex: Vec<&dyn Excitation> = vec![&Smooth; n];
                let forces = crate::composite::wheel_set_channels;
                cx.run_call(
                    ("WheelSetSolver::run", "WheelSetSolver::run_observed"),
                    fs * (dur + st.settle_s()),
                    || solver.run(&ex, &st),
                    |d| solver.run_observed(&ex, &st, d),
                    forces,
                );
                if cx.coin(0.3) {
                    // through the run protocol, the wheels' peaks, a hostile excitation count
                    let m = if cx.coin(0.7) { n } else { cx.len(2).min(16) };
                    let ex: Vec<&dyn Excitation> = vec![&Smooth; m];
                    cx.cancellable_with(
                        "TimeDomainSolver::run_contacts(Peak)",
                        |d| solver.run_contacts(&ex, &st, PeakRecorder::default(), d),
                        |run| {
                            run.iter()
                                .flat_map(|p| [p.peak_force_n(), p.min_force_n(), p.peak_time_s()])
                                .collect()
                        },
                    );
                }
            }
        }
    }
}

/// The fitted standard lateral track, built once (a fit per case would dominate the run).
fn lateral_fit() -> &'static wheelrail::lateral::RationalLateralTrack {
    static FIT: std::sync::OnceLock<wheelrail::lateral::RationalLateralTrack> =
        std::sync::OnceLock::new();
    FIT.get_or_init(|| {
        let o = FitOptions::default();
        match wheelrail::lateral::LateralTrack::standard().fit(&o, &o, &o) {
            Ok((t, _)) => t,
            Err(e) => panic!("the standard lateral track fits: {e}"),
        }
    })
}

fn lateral(cx: &mut Cx) {
    use wheelrail::lateral::{
        CoupledMode, CoupledWheel, KalkerCoefficients, KalkerCreep, LateralCoupling, LateralSolver,
        LateralTrack, TorsionTrack,
    };
    let (mz, my) = (cx.num(600.0), cx.num(600.0));
    let Some(mut wheel) = cx.call_with(
        "CoupledWheel::rigid",
        || CoupledWheel::rigid(mz, my),
        |_| vec![],
    ) else {
        return;
    };
    for _ in 0..cx.count(2).min(8) {
        let (f, z, a, b) = (cx.num(1500.0), cx.num(1e-3), cx.num(0.05), cx.num(0.05));
        if let Some(m) = cx.call_with(
            "CoupledMode::new",
            || CoupledMode::new(f, z, a, b),
            |_| vec![],
        ) {
            if let Some(w) = cx.call_with(
                "CoupledWheel::with_modes",
                || wheel.clone().with_modes(&[m]),
                |_| vec![],
            ) {
                wheel = w;
            }
        }
    }
    let (ra, rb) = (cx.num(7e-3), cx.num(5e-3));
    cx.call_with(
        "KalkerCoefficients::for_semi_axes",
        || KalkerCoefficients::for_semi_axes(ra, rb),
        |c| vec![c.c11, c.c22, c.c23, c.c33],
    );
    let b = TorsionTrack::builder()
        .torsion_constant_m4(cx.num(2.1e-6))
        .polar_moment_m4(cx.num(4.5e-5))
        .pad_roll_stiffness_n_m_per_rad(cx.num(6.6e5))
        .pad_loss_factor(cx.num(0.25))
        .loss_factor(cx.num(0.02))
        .spacing_m(cx.num(0.6));
    if let Some(t) = cx.call_with("TorsionTrackBuilder::build", || b.build(), |_| vec![]) {
        exercise_receptance(cx, "TorsionTrack::receptance", &t);
        let w = cx.special();
        cx.call("TorsionTrack::decay_rate_db_per_m", || {
            t.decay_rate_db_per_m(w)
        });
    }
    let e = cx.num(0.01);
    let Some(track) = cx.call_with(
        "LateralTrack::with_contact_offset_m",
        || LateralTrack::standard().with_contact_offset_m(e),
        |_| vec![],
    ) else {
        return;
    };
    let (preload, g) = (cx.num(1e5), cx.num(8.1e10));
    let hertz = presets::hertz();
    let Some(creep) = cx.call_with(
        "KalkerCreep::new",
        || KalkerCreep::new(&hertz, preload, g),
        |_| vec![],
    ) else {
        return;
    };
    let (n, sl, v) = (cx.num(1e5), cx.num(1e-3), cx.num(30.0));
    cx.call("KalkerCreep::creep_force_n", || {
        creep.creep_force_n(n, sl, v)
    });
    let speed = cx.num(30.0);
    let Some(c) = cx.call_with(
        "LateralCoupling::new",
        || LateralCoupling::new(&wheel, &track, &hertz, &creep, speed),
        |_| vec![],
    ) else {
        return;
    };
    let w = if cx.coin(0.3) {
        cx.special()
    } else {
        2.0 * PI * cx.num(800.0)
    };
    cx.call_with(
        "LateralCoupling::transfer",
        || c.transfer(w),
        |t| {
            [
                t.vertical_n_per_m,
                t.lateral_n_per_m,
                t.uncoupled_vertical_n_per_m,
                t.rail_lateral_m_per_m,
            ]
            .iter()
            .flat_map(|z| [z.re, z.im])
            .collect()
        },
    );
    if cx.coin(0.3) {
        if let Some(bs) = bands(cx) {
            let levels: Vec<f64> = (0..bs.len()).map(|_| cx.num(0.0)).collect();
            if let Some(r) = cx.call_with(
                "BandSpectrum::from_levels_db",
                || BandSpectrum::from_levels_db(bs, levels, Reference::Displacement),
                |_| vec![],
            ) {
                if let Some(sp) = cx.call_with(
                    "LateralCoupling::force_spectra",
                    || c.force_spectra(&r),
                    |s| {
                        let mut v = s.vertical_change_db();
                        v.push(s.overall_vertical_change_db());
                        v.push(s.largest_vertical_change().1);
                        v
                    },
                ) {
                    let _ = sp;
                }
            }
        }
    }
    if cx.coin(0.15) {
        let fitted = lateral_fit();
        let Some(fitted) = cx.call_with(
            "RationalLateralTrack::with_contact_offset_m",
            || fitted.clone().with_contact_offset_m(e),
            |_| vec![],
        ) else {
            return;
        };
        let fs = cx.num(20480.0);
        let dur = cx.num(0.004);
        let Some(st) = cx.call_with(
            "RunSettings::build",
            || {
                RunSettings::builder()
                    .preload_n(preload)
                    .sample_rate_hz(fs)
                    .duration_s(dur)
                    .build()
            },
            |_| vec![],
        ) else {
            return;
        };
        let Some(solver) = cx.call_with(
            "LateralSolver::new",
            || LateralSolver::new(wheel, fitted, hertz, creep, speed),
            |_| vec![],
        ) else {
            return;
        };
        let (amp, f) = (cx.num(1e-5), cx.num(500.0));
        let Some(exc) = cx.call_with("Sinusoid::new", || Sinusoid::new(amp, f), |_| vec![]) else {
            return;
        };
        if cx.trace {
            println!("    lateral run: fs {fs:e} Hz, duration {dur:e} s, speed {speed:e}, sinusoid {amp:e} m at {f:e} Hz");
        }
        let solver = if cx.coin(0.3) {
            solver.without_lateral_coupling()
        } else {
            solver
        };
        cx.run_call(
            ("LateralSolver::run", "LateralSolver::run_observed"),
            fs * (dur + st.settle_s()),
            || solver.run(&exc, &st),
            |d| solver.run_observed(&exc, &st, d),
            |run| {
                let mut v = run.force_n().to_vec();
                // a lateral run without its lateral channels is reported as non-finite
                v.extend_from_slice(run.lateral_force_n().unwrap_or(&[f64::NAN]));
                v.extend_from_slice(run.wheel_lateral_m().unwrap_or(&[f64::NAN]));
                v.extend_from_slice(run.rail_lateral_m().unwrap_or(&[f64::NAN]));
                v.push(run.max_lateral_to_normal_ratio().unwrap_or(f64::NAN));
                v
            },
        );
    }
}

// ---- the statistics of random records (issue 25) ---------------------------------------------

/// The finite numbers of band intervals (offsets always; levels and ends where the band has
/// energy: an empty band's −∞ is documented).
fn interval_floats(i: &wheelrail::spectrum::BandIntervals) -> Vec<f64> {
    let mut v: Vec<f64> = i.high_offset_db().to_vec();
    for (k, l) in i.level_db().iter().enumerate() {
        if l.is_finite() {
            v.push(i.high_db()[k]);
            // an ensemble's lower end may be −∞ (no lower end), a record's never
            if i.low_offset_db()[k].is_finite() {
                v.push(i.low_db()[k]);
            }
        }
    }
    v
}

pub fn statistics(cx: &mut Cx) {
    use wheelrail::spectrum::{
        chi_squared_offsets_db, chi_squared_quantile, student_t_quantile, BandEstimate,
        EnsembleBands, LevelInterval,
    };
    let (p, nu, c) = (cx.range(0.0, 1.0), cx.num(20.0), cx.range(0.5, 0.999));
    cx.call("chi_squared_quantile", || chi_squared_quantile(p, nu));
    cx.call("student_t_quantile", || student_t_quantile(p, nu));
    cx.call("chi_squared_offsets_db", || chi_squared_offsets_db(nu, c));
    let Some(s) = band_spectrum(cx) else { return };
    let n = s.bands().len();
    let dof: Vec<f64> = (0..if cx.coin(0.9) { n } else { cx.len(n) })
        .map(|_| cx.num(20.0))
        .collect();
    if let Some(e) = cx.call("BandEstimate::new", || BandEstimate::new(s.clone(), dof)) {
        cx.call_with("BandEstimate::interval", || e.interval(c), interval_floats);
        let other = s.clone();
        cx.call("BandEstimate::compare", || e.compare(&other, c));
        cx.call_with(
            "BandEstimate::a_weighted_interval",
            || e.a_weighted_interval(c),
            |l| l.map_or(Vec::new(), |l| vec![l.level_db, l.low_db, l.high_db]),
        );
    }
    let samples = cx.count(4096);
    let rate = cx.num(8192.0);
    cx.call_with(
        "BandEstimate::of_record",
        || BandEstimate::of_record(s.clone(), samples, rate),
        |e| e.degrees_of_freedom().to_vec(),
    );
    // an ensemble of the spectrum scaled by hostile factors
    let k = cx.int(0, 6).clamp(0, 6) as usize;
    let spectra: Vec<BandSpectrum> = (0..k)
        .filter_map(|_| {
            let f = cx.num(1.0);
            s.scaled(f).ok()
        })
        .collect();
    cx.call_with(
        "EnsembleBands::new",
        || EnsembleBands::new(&spectra, c),
        |e| {
            let mut v = interval_floats(e.intervals());
            v.extend(e.mean().mean_squares());
            v.extend(e.level_std_db().iter().flatten());
            v
        },
    );
    let powers: Vec<f64> = (0..cx.int(0, 6).clamp(0, 6)).map(|_| cx.num(1.0)).collect();
    let reference = cx.num(1.0);
    cx.call_with(
        "LevelInterval::of_mean",
        || LevelInterval::of_mean(&powers, reference, c),
        |l| vec![l.level_db, l.high_db],
    );
    // an expected line shape on a record's own lines
    // a record's lines reaching past the bands (or hostile ones)
    let lines = cx.len(4096);
    let step = if cx.coin(0.7) {
        2.5 * s.bands().upper_hz() / lines.max(1) as f64
    } else {
        cx.num(4.0)
    };
    let freqs: Vec<f64> = (0..lines).map(|k| k as f64 * step).collect();
    let shape: Vec<f64> = freqs.iter().map(|_| cx.num(1.0)).collect();
    cx.call_with(
        "BandEstimate::with_expected_lines",
        || BandEstimate::with_expected_lines(s.clone(), &freqs, &shape),
        |e| e.degrees_of_freedom().to_vec(),
    );
}

// ---- figures (issue 25, item 8) ----------------------------------------------------------------

/// An SVG document's defects as numbers the harness flags: NaN for a `NaN` or `inf` in it, for
/// a character XML does not allow, or for a document larger than 512 bytes per point drawn (an
/// interval bar and its marker; plus a fixed 1 MB).
fn svg_defects(svg: &str, points: usize) -> Vec<f64> {
    let bad_char = svg.chars().any(|c| {
        (c.is_control() && !matches!(c, '\n' | '\t' | '\r')) || c == '\u{FFFE}' || c == '\u{FFFF}'
    });
    let too_big = svg.len() > 1_000_000 + 512 * points;
    if svg.contains("NaN") || svg.contains("inf") || bad_char || too_big || !svg.starts_with("<svg")
    {
        vec![f64::NAN]
    } else {
        Vec::new()
    }
}

pub fn plot(cx: &mut Cx) {
    use wheelrail::plot::{self, Axes, Chart, Scale, Series};
    let texts = ["Level, dB re 1 N", "", "<&\"'>", "a\u{0}b\u{FFFE}c\u{FFFF}", "WWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWWW", "Frequency, Hz"];
    let scale = cx.pick(&[
        Scale::Linear,
        Scale::LogFrequency,
        Scale::LogWavelength,
        Scale::Log,
    ]);
    let mut axes = Axes::new(cx.pick(&texts), cx.pick(&texts), cx.pick(&texts)).x_scale(scale);
    if cx.coin(0.3) {
        let lo = cx.num(10.0);
        axes = axes.x_range(lo, lo * cx.num(100.0));
    }
    if cx.coin(0.3) {
        let lo = cx.num(-10.0);
        axes = axes.y_range(lo, lo + cx.num(50.0));
    }
    if cx.coin(0.2) {
        axes = axes.y_step(cx.num(5.0));
    }
    let mut chart = Chart::new(axes);
    let mut points = 0;
    // at most about 10⁶ points a chart: drawing costs about 0.6 µs a point (3.4 million points
    // took 2.1 s, over the harness's 2 s budget for one call; seed 1, case 490)
    for k in 0..cx.len(3).min(64) {
        if points > 1_000_000 {
            break;
        }
        let n = cx.len(200).min(200_000);
        points += n;
        let x0 = cx.num(20.0);
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| (x0 * (1.0 + i as f64), cx.num(60.0)))
            .collect();
        let name = format!("{} {k}", cx.pick(&texts));
        chart.push(match cx.int(0, 3) {
            0 => Series::line(name, pts),
            1 => Series::markers(name, pts),
            2 => Series::line_markers(name, pts),
            _ => Series::intervals(
                name,
                pts.iter()
                    .map(|p| (p.0, p.1, p.1 - cx.num(3.0), p.1 + cx.num(3.0)))
                    .collect::<Vec<_>>(),
            ),
        });
    }
    cx.call_with(
        "Chart::to_svg",
        || chart.to_svg(),
        |svg| svg_defects(svg, points),
    );
    // the figures of results with hostile data
    if let Some(s) = band_spectrum(cx) {
        let n = s.bands().len();
        cx.call_with(
            "plot::band_spectra",
            || plot::band_spectra("t", &[("s", &s)], None).to_svg(),
            |svg| svg_defects(svg, n),
        );
    }
    if let Some(r) = roughness_spectrum(cx) {
        let n = r.wavelengths_m().len();
        cx.call_with(
            "plot::roughness",
            || plot::roughness("t", &[("r", &r)]).to_svg(),
            |svg| svg_defects(svg, n),
        );
    }
    let values: Vec<f64> = cx.vec(5000, 1e5);
    cx.eval("plot::envelope keeps the largest value", || {
        let e = plot::envelope(&values, |i| i as f64);
        let largest = |v: &mut dyn Iterator<Item = f64>| {
            v.filter(|x| !x.is_nan()).fold(f64::NEG_INFINITY, f64::max)
        };
        let (max_in, max_out) = (
            largest(&mut values.iter().copied()),
            largest(&mut e.iter().map(|p| p.1)),
        );
        let bounded = e.len() <= plot::HISTORY_POINTS.max(values.len().min(plot::HISTORY_POINTS));
        if bounded && max_in == max_out {
            0.0
        } else {
            f64::NAN
        }
    });
}
