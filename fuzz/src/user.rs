//! User-supplied models: the public traits (`Receptance`, `TransferReceptance`,
//! `WaveguideTrack`, `StateSpaceModel` + `WheelModel` / `TrackModel`, `ContactLaw`,
//! `Excitation`) implemented as a caller might, returning 0, ±∞, NaN, 1e300 or 5e-324 (always,
//! or only in part of the frequency range or of the state space), and driven through every call
//! that takes them. Each such call must give an `Err` or a finite `Ok`; a solver run must not
//! accept an excitation beyond ±1 m.

use crate::cx::{Cx, Kind};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};
use wheelrail::contact::ContactLaw;
use wheelrail::excitation::Excitation;
use wheelrail::nalgebra::{dmatrix, dvector, DMatrix, DVector};
use wheelrail::num_complex::Complex64;
use wheelrail::system::{Receptance, StateSpace, StateSpaceModel};
use wheelrail::track::{TrackModel, TransferReceptance, WaveguideTrack};
use wheelrail::wheel::WheelModel;

/// The values a hostile user model returns.
pub const POISON: [f64; 9] = [
    0.0,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
    1e300,
    -1e300,
    5e-324,
    f64::MIN_POSITIVE,
    f64::MAX,
];

/// Where in its domain a hostile model misbehaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Where {
    /// Everywhere: the receptance is the poison value itself.
    Always,
    /// A mass of the poison value: `−1/(m ω²)` (mass 0 or 5e-324 give −∞).
    Mass,
    /// Physical (a 1e-9 m/N spring) below 1 kHz, the poison above.
    Above1k,
    /// Physical except within 1 % of 800 Hz (a resonance a band average meets).
    Near800,
}

/// A receptance, transfer receptance and waveguide written outside the crate.
#[derive(Debug, Clone, Copy)]
pub struct Hostile {
    pub poison: f64,
    pub at: Where,
}

impl Hostile {
    pub fn draw(cx: &mut Cx) -> Self {
        let poison = cx.pick(&POISON);
        let at = cx.pick(&[Where::Always, Where::Mass, Where::Above1k, Where::Near800]);
        Self { poison, at }
    }
}

impl Receptance for Hostile {
    fn receptance(&self, w: f64) -> Complex64 {
        let spring = Complex64::new(1e-9, -1e-11);
        let f = w.abs() / (2.0 * PI);
        match self.at {
            Where::Always => Complex64::new(self.poison, 0.0),
            Where::Mass => Complex64::new(-1.0 / (self.poison * w * w), 0.0),
            Where::Above1k if f > 1000.0 => Complex64::new(self.poison, self.poison),
            Where::Near800 if (f / 800.0 - 1.0).abs() < 0.01 => Complex64::new(self.poison, 0.0),
            _ => spring,
        }
    }
}

impl TransferReceptance for Hostile {
    fn transfer_receptance_m_per_n(
        &self,
        w: f64,
        load_m: f64,
        response_m: f64,
    ) -> wheelrail::Result<Complex64> {
        let decay = (-(response_m - load_m).abs()).exp();
        Ok(self.receptance(w) * decay)
    }
}

impl WaveguideTrack for Hostile {
    fn wavenumbers(&self, w: f64) -> (Complex64, Complex64) {
        let k = Complex64::new(self.poison, -self.poison.abs()) * w.abs().sqrt();
        (k, k * 2.0)
    }
}

/// A one-mass wheel (or a mass on a spring as a track) with hostile numbers in its equations.
#[derive(Debug, Clone, Copy)]
pub struct UserMass {
    pub mass_kg: f64,
    pub stiffness_n_per_m: f64,
    /// Added to the acceleration (0: a clean model).
    pub poison: f64,
}

impl Receptance for UserMass {
    fn receptance(&self, w: f64) -> Complex64 {
        Complex64::new(1.0 / (self.stiffness_n_per_m - self.mass_kg * w * w), 0.0)
    }
}

impl StateSpaceModel for UserMass {
    fn state_dim(&self) -> usize {
        2
    }
    fn state_space(&self) -> wheelrail::Result<StateSpace> {
        let (m, k) = (self.mass_kg, self.stiffness_n_per_m);
        StateSpace::new(
            dmatrix![0.0, 1.0; -k / m, 0.0],
            dvector![0.0, 1.0 / m],
            dvector![1.0, 0.0],
        )
    }
    fn derivative(&self, x: &[f64], u: f64, dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (u - self.stiffness_n_per_m * x[0]) / self.mass_kg + self.poison;
    }
    fn output(&self, x: &[f64]) -> f64 {
        x[0]
    }
}

impl WheelModel for UserMass {
    fn rest_state(&self, d: f64, state: &mut [f64]) {
        state[0] = d;
        state[1] = self.poison;
    }
    fn total_mass_kg(&self) -> f64 {
        self.mass_kg
    }
}

impl TrackModel for UserMass {
    fn static_state(&self, force_n: f64, state: &mut [f64]) {
        state[0] = force_n / self.stiffness_n_per_m;
        state[1] = self.poison;
    }
}

/// A contact law written outside the crate: a Hertz-like spring whose numbers may be hostile.
#[derive(Debug, Clone, Copy)]
pub struct UserContact {
    pub constant: f64,
    /// What `static_compression` returns (`None`: the true value).
    pub compression: Option<f64>,
    /// What `force` returns beyond 1e-4 m of compression (`None`: the true value).
    pub force_beyond: Option<f64>,
}

impl ContactLaw for UserContact {
    fn force(&self, d: f64) -> f64 {
        match self.force_beyond {
            Some(f) if d > 1e-4 => f,
            _ if d > 0.0 => self.constant * d * d.sqrt(),
            _ => 0.0,
        }
    }
    fn stiffness(&self, d: f64) -> f64 {
        if d > 0.0 {
            1.5 * self.constant * d.sqrt()
        } else {
            0.0
        }
    }
    fn static_compression(&self, preload_n: f64) -> wheelrail::Result<f64> {
        Ok(self
            .compression
            .unwrap_or((preload_n / self.constant).powf(2.0 / 3.0)))
    }
}

/// An excitation that records the worst value it returned (∞ for NaN), so that a run that
/// returns `Ok` after its excitation left ±1 m can be told.
pub struct Recorded<F> {
    pub f: F,
    worst: AtomicU64,
}

impl<F: Fn(f64) -> f64 + Send + Sync> Recorded<F> {
    pub fn new(f: F) -> Self {
        Self {
            f,
            worst: AtomicU64::new(0f64.to_bits()),
        }
    }
    /// The largest `|r|` returned so far, m (∞ for a NaN).
    pub fn worst(&self) -> f64 {
        f64::from_bits(self.worst.load(Ordering::Relaxed))
    }
}

impl<F: Fn(f64) -> f64 + Send + Sync> Excitation for Recorded<F> {
    fn displacement_m(&self, t: f64) -> f64 {
        let r = (self.f)(t);
        let a = if r.is_nan() { f64::INFINITY } else { r.abs() };
        self.worst.fetch_max(a.to_bits(), Ordering::Relaxed);
        r
    }
}

/// A hostile excitation: mostly a smooth 1 µm sine, with off-grid spikes of 2 m (the outside
/// harness's `(t·1e6).fract() > 0.3`), a NaN or ∞ after 10 ms, or 1e300.
pub fn hostile_excitation(cx: &mut Cx) -> Recorded<Box<dyn Fn(f64) -> f64 + Send + Sync>> {
    let kind = cx.pick(&[0, 1, 1, 2, 3, 4]);
    hostile_excitation_of(cx, kind)
}

/// Hostile excitation number `kind` (see [`hostile_excitation`]; 1 is the outside harness's).
pub fn hostile_excitation_of(
    cx: &mut Cx,
    kind: u8,
) -> Recorded<Box<dyn Fn(f64) -> f64 + Send + Sync>> {
    if cx.trace {
        println!("  hostile excitation {kind}");
    }
    let f: Box<dyn Fn(f64) -> f64 + Send + Sync> = match kind {
        0 => Box::new(|t: f64| 1e-6 * (2.0 * PI * 500.0 * t).sin()),
        1 => Box::new(|t: f64| {
            if t > 0.01 && (t * 1e6).fract() > 0.3 {
                2.0
            } else {
                0.0
            }
        }),
        2 => {
            let v = cx.pick(&POISON);
            Box::new(move |t: f64| if t > 0.01 { v } else { 0.0 })
        }
        3 => Box::new(|t: f64| {
            if (t * 19_000.0).fract() > 0.5 {
                1.5
            } else {
                0.0
            }
        }),
        _ => Box::new(|t: f64| 1e-4 * (2.0 * PI * 50.0 * t).sin()),
    };
    Recorded::new(f)
}

/// After a run: an `Ok` whose excitation returned a value beyond ±1 m (or non-finite) is a
/// `bad-ok`.
pub fn check_excitation_refused<F: Fn(f64) -> f64 + Send + Sync>(
    cx: &mut Cx,
    name: &str,
    ok: bool,
    e: &Recorded<F>,
) {
    let worst = e.worst();
    if cx.trace {
        println!("    the excitation's largest |r|: {worst:e} m");
    }
    if ok && (worst.is_nan() || worst > wheelrail::limits::MAX_DISPLACEMENT_M) {
        cx.find(
            Kind::BadOk,
            name,
            format!("Ok although the excitation returned |r| = {worst:e} m (beyond ±1 m)"),
        );
    }
}

/// A hostile user wheel or track: a mass and stiffness from the poison values or plausible ones,
/// and sometimes a poisoned acceleration.
pub fn user_mass(cx: &mut Cx, mass: f64, k: f64) -> UserMass {
    let mass_kg = if cx.coin(0.4) { cx.pick(&POISON) } else { mass };
    let stiffness_n_per_m = if cx.coin(0.3) { cx.pick(&POISON) } else { k };
    let poison = if cx.coin(0.3) { cx.pick(&POISON) } else { 0.0 };
    UserMass {
        mass_kg,
        stiffness_n_per_m,
        poison,
    }
}

pub fn user_contact(cx: &mut Cx) -> UserContact {
    UserContact {
        constant: if cx.coin(0.3) {
            cx.pick(&POISON)
        } else {
            9.4e10
        },
        compression: if cx.coin(0.5) {
            Some(cx.pick(&POISON))
        } else {
            None
        },
        force_beyond: if cx.coin(0.4) {
            Some(cx.pick(&POISON))
        } else {
            None
        },
    }
}

/// Diagonal receptance matrices whose entries are a hostile model's at `w`.
pub fn hostile_matrix(h: &Hostile, n: usize, w: f64) -> DMatrix<Complex64> {
    DMatrix::from_diagonal(&DVector::from_element(n, h.receptance(w)))
}

// ---- the family ------------------------------------------------------------------------------

fn transfer_floats(t: &wheelrail::linear::Transfer) -> Vec<f64> {
    [t.force_n_per_m, t.wheel, t.rail, t.compression]
        .iter()
        .flat_map(|z| [z.re, z.im])
        .collect()
}

fn complex_floats(v: &[Complex64]) -> Vec<f64> {
    v.iter().flat_map(|z| [z.re, z.im]).collect()
}

/// A roughness band spectrum over 50 Hz – 5 kHz (or the hostile bands), displacement units.
fn roughness_bands(cx: &mut Cx) -> Option<wheelrail::spectrum::BandSpectrum> {
    use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
    let b = if cx.coin(0.7) {
        BandSet::new(50.0, 5000.0).ok()?
    } else {
        crate::families::bands(cx)?
    };
    let levels = (0..b.len()).map(|_| cx.num(0.0) - 10.0).collect();
    cx.call("BandSpectrum::from_levels_db", || {
        BandSpectrum::from_levels_db(b, levels, Reference::Displacement)
    })
}

/// User-supplied models (every public trait) with hostile values, through every call that
/// takes them: linear coupling, hybrid, advisor, matrix coupling, wheel sets, the time-domain
/// solver, noise, lateral coupling, fits and the conformance kit.
pub fn user_models(cx: &mut Cx) {
    match cx.pick(&[0, 0, 1, 1, 2, 3, 4]) {
        0 => user_linear(cx),
        1 => user_solver(cx),
        2 => user_matrix(cx),
        3 => user_lateral(cx),
        _ => user_noise_and_fit(cx),
    }
}

fn user_linear(cx: &mut Cx) {
    use wheelrail::linear::{Advisor, LinearCoupling};
    let (hw, ht) = (Hostile::draw(cx), Hostile::draw(cx));
    let good = wheelrail::track::TimoshenkoTrack::standard();
    let wheel: &dyn Receptance = if cx.coin(0.6) { &hw } else { &good };
    let track: &dyn Receptance = if cx.coin(0.6) { &ht } else { &good };
    let k = cx.num(1.4e9);
    let Some(lc) = cx.call_with(
        "LinearCoupling::new(user)",
        || LinearCoupling::new(wheel, track, k),
        |l| vec![l.contact_receptance_m_per_n()],
    ) else {
        return;
    };
    for f in [cx.num(800.0), 800.0, 2000.0, 5e-324, 1e-3] {
        let w = 2.0 * PI * f;
        cx.call_with(
            "LinearCoupling::transfer(user)",
            || lc.transfer(w),
            transfer_floats,
        );
        cx.call_with(
            "LinearCoupling::transfer_hz(user)",
            || lc.transfer_hz(f),
            transfer_floats,
        );
    }
    if let Ok(band) = wheelrail::spectrum::ThirdOctaveBand::new(29) {
        cx.call("LinearCoupling::band_average(user)", || {
            lc.band_average(band, |t| t.force_n_per_m)
        });
    }
    if let Some(r) = roughness_bands(cx) {
        cx.call("LinearCoupling::force_spectrum(user)", || {
            lc.force_spectrum(&r)
        });
        cx.call("LinearCoupling::wheel_spectrum(user)", || {
            lc.wheel_spectrum(&r)
        });
        cx.call("LinearCoupling::rail_spectrum(user)", || {
            lc.rail_spectrum(&r)
        });
    }
    // the hybrid method starts from a force spectrum (dB re 1 N)
    let fb = wheelrail::spectrum::BandSet::new(50.0, 5000.0).ok();
    let f = fb.and_then(|b| {
        wheelrail::spectrum::BandSpectrum::from_levels_db(
            b,
            vec![100.0; b.len()],
            wheelrail::spectrum::Reference::Force,
        )
        .ok()
    });
    if let Some(f) = f {
        cx.call("hybrid::equivalent_roughness(user)", || {
            wheelrail::hybrid::equivalent_roughness(&f, &lc)
        });
        cx.call("hybrid::predict(user)", || {
            wheelrail::hybrid::predict(&f, &lc, &lc)
        });
    }
    let freqs = [100.0, 500.0, 800.0, 2000.0];
    let lines = [Complex64::new(1.0, 0.0); 4];
    cx.call_with(
        "hybrid::equivalent_roughness_lines(user)",
        || wheelrail::hybrid::equivalent_roughness_lines(&freqs, &lines, &lc),
        |v| complex_floats(v),
    );
    let a = Advisor::new(wheel, track, wheelrail::presets::hertz());
    let (v, p) = (cx.num(30.0), cx.num(1e5));
    cx.call("Advisor::advise(user)", || {
        a.advise(
            &wheelrail::roughness::RoughnessSpectrum::iso3095_limit(),
            v,
            p,
        )
    });
    let c = user_contact(cx);
    cx.call_with(
        "LinearCoupling::from_contact(user contact)",
        || LinearCoupling::from_contact(wheel, track, &c, p),
        |l| vec![l.contact_receptance_m_per_n()],
    );
}

fn user_matrix(cx: &mut Cx) {
    use wheelrail::linear::{MatrixCoupling, WheelSet};
    let h = Hostile::draw(cx);
    let n = cx.pick(&[1, 2, 4]);
    let w = 2.0 * PI * cx.pick(&[800.0, 2000.0, 5e-324, 1e9]);
    let good = DMatrix::from_element(n, n, Complex64::new(1e-10, -1e-12))
        + DMatrix::from_diagonal_element(n, n, Complex64::new(1e-9, 0.0));
    let bad = hostile_matrix(&h, n, w);
    let which = cx.pick(&[0, 1, 2]);
    let m = |i: usize| {
        if i == which {
            bad.clone()
        } else {
            good.clone()
        }
    };
    if let Some(mc) = cx.call_with(
        "MatrixCoupling::new(user)",
        || MatrixCoupling::new(m(0), m(1), m(2)),
        |_| vec![],
    ) {
        let r = DVector::from_element(n, Complex64::new(1e-6, 0.0));
        cx.call_with(
            "MatrixCoupling::response(user)",
            || mc.response(&r),
            |o| complex_floats(o.force().as_slice()),
        );
    }
    let (hw, ht) = (Hostile::draw(cx), Hostile::draw(cx));
    let good_track = wheelrail::track::TimoshenkoTrack::standard();
    let wheel: &dyn Receptance = if cx.coin(0.5) { &hw } else { &good_track };
    let track: &dyn TransferReceptance = if cx.coin(0.6) { &ht } else { &good_track };
    let positions: Vec<f64> = (0..n).map(|i| -2.5 * i as f64).collect();
    let Some(set) = cx.call_with(
        "WheelSet::new(user)",
        || WheelSet::new(wheel, track, 1.4e9, positions),
        |_| vec![],
    ) else {
        return;
    };
    crate::composite::exercise_wheel_set(cx, &set, "(user)");
}

/// Short run settings (20 ms at 20 kHz after 10 ms of settling; hostile at the case's rate).
fn short_settings(cx: &mut Cx) -> Option<wheelrail::solver::RunSettings> {
    let b = wheelrail::solver::RunSettings::builder()
        .preload_n(cx.num(5e4))
        .sample_rate_hz(cx.num(20_000.0))
        .duration_s(cx.num(0.02))
        .settle_s(0.01);
    cx.call("RunSettings::build", || b.build())
}

fn user_solver(cx: &mut Cx) {
    use wheelrail::integrate::Rk4;
    use wheelrail::solver::{InteractionSolver, PeakRecorder};
    let uw = user_mass(cx, 600.0, 0.0);
    let ut = user_mass(cx, 200.0, 1e8);
    let uc = user_contact(cx);
    let exc = hostile_excitation(cx);
    let Some(s) = short_settings(cx) else { return };
    let p = s.preload_n();
    macro_rules! drive {
        ($name:expr, $w:expr, $t:expr, $c:expr) => {{
            let solver = InteractionSolver::new($w, $t, $c, Rk4::default());
            cx.call(
                concat!("InteractionSolver::coupled_max_rate", $name),
                || solver.coupled_max_rate(p),
            );
            let ok = cx
                .cancellable(concat!("InteractionSolver::run_with", $name), |d| {
                    solver.run_with(&exc, &s, PeakRecorder::default(), d)
                })
                .is_some();
            check_excitation_refused(cx, concat!("InteractionSolver::run_with", $name), ok, &exc);
        }};
    }
    let fit = wheelrail::presets::standard_track_fit();
    let hertz = wheelrail::presets::hertz();
    match cx.pick(&[0, 1, 2, 3]) {
        0 => drive!("(user_wheel)", uw, fit.clone(), hertz),
        1 => drive!(
            "(user_track)",
            wheelrail::wheel::RigidWheel::default(),
            ut,
            hertz
        ),
        2 => drive!(
            "(user_contact)",
            wheelrail::wheel::RigidWheel::default(),
            fit.clone(),
            uc
        ),
        _ => drive!(
            "(user_excitation)",
            wheelrail::wheel::RigidWheel::default(),
            fit.clone(),
            hertz
        ),
    }
    cx.touch("testing::check_wheel_model(user)", || {
        wheelrail::testing::check_wheel_model(&uw)
    });
    cx.touch("testing::check_track_model(user)", || {
        wheelrail::testing::check_track_model(&ut)
    });
    cx.touch("testing::check_contact_law(user)", || {
        wheelrail::testing::check_contact_law(&uc)
    });
    cx.call("ContactLaw::linearised(user)", || {
        uc.linearised(p).map(|l| l.stiffness_n_per_m())
    });
}

fn user_lateral(cx: &mut Cx) {
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralTrack};
    let (v, l, t) = (Hostile::draw(cx), Hostile::draw(cx), Hostile::draw(cx));
    let good = wheelrail::track::TimoshenkoTrack::standard();
    let vert: &dyn Receptance = if cx.coin(0.5) { &v } else { &good };
    let Some(track) = cx.call_with(
        "LateralTrack::new(user)",
        || LateralTrack::new(vert, l, t, 0.01, 0.13),
        |_| vec![],
    ) else {
        return;
    };
    let hertz = wheelrail::presets::hertz();
    let Ok(creep) = KalkerCreep::new(&hertz, 1e5, 8.1e10) else {
        return;
    };
    let Ok(wheel) = CoupledWheel::rigid(600.0, 600.0) else {
        return;
    };
    let speed = cx.num(30.0);
    let Some(c) = cx.call_with(
        "LateralCoupling::new(user)",
        || LateralCoupling::new(&wheel, &track, &hertz, &creep, speed),
        |_| vec![],
    ) else {
        return;
    };
    crate::composite::exercise_lateral(cx, &c, "(user)");
}

fn user_noise_and_fit(cx: &mut Cx) {
    use wheelrail::radiation::{NoiseModel, Radiation};
    let h = Hostile::draw(cx);
    let wheel = wheelrail::presets::modal_wheel();
    let hertz = wheelrail::presets::hertz();
    if let Some(m) = cx.call_with(
        "NoiseModel::new(user)",
        || NoiseModel::new(&wheel, &h, &hertz, 1e5, Radiation::reference()),
        |_| vec![],
    ) {
        let r = wheelrail::roughness::RoughnessSpectrum::iso3095_limit();
        let b = wheelrail::spectrum::BandSet::rolling_noise();
        let v = cx.num(30.0);
        cx.call("NoiseModel::rolling_noise(user)", || {
            m.rolling_noise(&r, v, b)
        });
    }
    if cx.coin(0.3) {
        let o = wheelrail::fit::FitOptions::default();
        let fitted = cx.cancellable_with(
            "fit_rational_observed(user)",
            |d| wheelrail::fit::fit_rational_observed(&h, &o, d),
            |(r, _)| {
                r.numerator()
                    .iter()
                    .chain(r.denominator())
                    .copied()
                    .collect()
            },
        );
        if let Some((r, _)) = fitted {
            cx.call("FitReport::evaluate(user)", || {
                wheelrail::fit::FitReport::evaluate(&r, &h, &o)
            });
        }
    }
}
