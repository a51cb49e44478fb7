//! Composite objects driven through every public method with the extremes their constructors
//! admit: wheel sets on every kind of track, the moving-load rail and its wheel-set solver, the
//! lateral coupling and Kalker's creep law, the Hertz law at subnormal and near-`f64::MAX`
//! preloads, contact filters, and every call that takes a spacing at 1e-300 or 5e-324.

use crate::cx::{Cx, Kind};
use crate::families as fam;
use crate::user::{self, Hostile};
use std::f64::consts::PI;
use wheelrail::contact::{ContactLaw, Hertz, Mattress};
use wheelrail::excitation::{Excitation, SampledProfile};
use wheelrail::linear::WheelSet;
use wheelrail::num_complex::Complex64;
use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
use wheelrail::system::Receptance;
use wheelrail::track::{
    BeamTheory, DiscreteTrack, EulerBernoulliTrack, Foundation, FoundationSpec, MovingLoadRail,
    Rail, TimoshenkoTrack, TrackModel, TransferReceptance,
};

/// Speeds at the edges of what is admitted and beyond: subnormal, the smallest normal, the
/// documented limits, near `f64::MAX`.
pub const SPEEDS: [f64; 9] = [
    5e-324,
    7.4e-309,
    f64::MIN_POSITIVE,
    1e-300,
    1e-6,
    27.8,
    1e3,
    1.7e308,
    f64::MAX,
];
/// Preloads likewise, N.
pub const PRELOADS: [f64; 10] = [
    5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    1e-6,
    1e5,
    1e8,
    1e12,
    1e300,
    1.7e308,
    f64::MAX,
];
/// Circular frequencies, rad/s: subnormal and tiny ones, the ends of `FREQUENCY_HZ`, huge.
pub const OMEGAS: [f64; 10] = [
    5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    2.0 * PI * 1e-3,
    2.0 * PI * 800.0,
    2.0 * PI * 2000.0,
    2.0 * PI * 1e9,
    1e300,
    f64::MAX,
    -2.0 * PI * 800.0,
];
/// Spacings, m: the finest a caller can write.
pub const SPACINGS: [f64; 6] = [1e-300, 5e-324, f64::MIN_POSITIVE, 1e-12, 1e-9, 1e-4];

impl Cx {
    /// One of `extremes` (with probability `p`), else `typical` through the hostile generator.
    pub fn extreme(&mut self, p: f64, extremes: &[f64], typical: f64) -> f64 {
        if self.coin(p) {
            self.pick(extremes)
        } else {
            self.num(typical)
        }
    }
}

fn cfloats(v: &[Complex64]) -> Vec<f64> {
    v.iter().flat_map(|z| [z.re, z.im]).collect()
}

/// A displacement band spectrum on `bands` with levels near `level_db`.
fn displacement(cx: &mut Cx, bands: BandSet, level_db: f64) -> Option<BandSpectrum> {
    let l = (0..bands.len()).map(|_| cx.num(1.0) + level_db).collect();
    cx.call("BandSpectrum::from_levels_db", || {
        BandSpectrum::from_levels_db(bands, l, Reference::Displacement)
    })
}

// ---- wheel sets ------------------------------------------------------------------------------

const WHEEL_SET_NAMES: &[&str] = &[
    "wheel",
    "rail",
    "track",
    "roughness",
    "omega",
    "omega_rad_per_s",
    "speed_m_per_s",
    "positions_m",
    "receptances",
    "roughness_m",
    "rail_roughness",
    "k",
];

/// Every method of a wheel set, at extreme frequencies and speeds. `spectra`: also the band
/// spectra (64 solves per band).
pub fn exercise_wheel_set(cx: &mut Cx, set: &WheelSet, tag: &str) {
    let n = set.positions_m().len();
    for _ in 0..2 {
        let w = cx.extreme(0.5, &OMEGAS, 2.0 * PI * 800.0);
        let name = format!("WheelSet::matrices{tag}");
        cx.call_with(
            &name,
            || set.matrices(w),
            |m| {
                let mut v = cfloats(m.rail_matrix().as_slice());
                v.extend(cfloats(m.wheel_matrix().as_slice()));
                v
            },
        );
        let len = if cx.coin(0.9) { n } else { n + 1 };
        let r = vec![Complex64::new(1e-6, 0.0); len];
        let name = format!("WheelSet::forces{tag}");
        cx.naming(WHEEL_SET_NAMES)
            .call_with(&name, || set.forces(w, &r), |f| cfloats(f));
        let v = cx.extreme(0.5, &SPEEDS, 30.0);
        let name = format!("WheelSet::forces_for_rail_roughness{tag}");
        cx.naming(WHEEL_SET_NAMES).call_with(
            &name,
            || set.forces_for_rail_roughness(w, v),
            |f| cfloats(f),
        );
        let k = cx.rng_index(n + 1);
        let name = format!("WheelSet::effective_rail_receptance{tag}");
        cx.naming(WHEEL_SET_NAMES).call_with(
            &name,
            || set.effective_rail_receptance(w, k),
            |a| vec![a.re, a.im],
        );
    }
}

/// The band spectra of a wheel set (the expensive method: 64 solves of every pair per band).
fn wheel_set_spectra(cx: &mut Cx, set: &WheelSet, tag: &str) {
    let bands = if cx.coin(0.6) {
        BandSet::new(50.0, 5000.0).ok()
    } else {
        fam::bands(cx)
    };
    let Some(b) = bands else { return };
    let Some(r) = displacement(cx, b, -10.0) else {
        return;
    };
    let v = cx.extreme(0.3, &SPEEDS, 30.0);
    let name = format!("WheelSet::force_spectra{tag}");
    cx.naming(WHEEL_SET_NAMES)
        .call(&name, || set.force_spectra(&r, v));
}

/// A track of every kind that couples several wheels.
enum SetTrack {
    Timoshenko(TimoshenkoTrack),
    EulerBernoulli(EulerBernoulliTrack),
    Discrete(DiscreteTrack),
    Moving(Box<MovingLoadRail>),
    User(Hostile),
}

fn set_track(cx: &mut Cx) -> Option<(SetTrack, &'static str)> {
    let plain = cx.coin(0.6);
    Some(match cx.pick(&[0, 0, 1, 2, 3, 4]) {
        0 if plain => (
            SetTrack::Timoshenko(TimoshenkoTrack::standard()),
            "(timoshenko)",
        ),
        0 | 1 => {
            let (r, f) = (fam::rail(cx)?, fam::foundation(cx)?);
            if cx.coin(0.5) {
                let t = cx.call_with(
                    "TimoshenkoTrack::new",
                    || TimoshenkoTrack::new(r, f),
                    |_| vec![],
                )?;
                (SetTrack::Timoshenko(t), "(timoshenko)")
            } else {
                let t = cx.call_with(
                    "EulerBernoulliTrack::new",
                    || EulerBernoulliTrack::new(r, f),
                    |_| vec![],
                )?;
                (SetTrack::EulerBernoulli(t), "(euler_bernoulli)")
            }
        }
        2 => {
            let beam = cx.pick(&[BeamTheory::Timoshenko, BeamTheory::EulerBernoulli]);
            let t = if plain {
                DiscreteTrack::standard().with_beam(beam)
            } else {
                let (r, f) = (fam::rail(cx)?, fam::foundation(cx)?);
                cx.call_with(
                    "DiscreteTrack::new",
                    || DiscreteTrack::new(r, f, beam),
                    |_| vec![],
                )?
            };
            (SetTrack::Discrete(t), "(discrete)")
        }
        3 => {
            let b = MovingLoadRail::builder().bays(40).max_frequency_hz(2000.0);
            let t = cx.call_with("MovingLoadRailBuilder::build", || b.build(), |_| vec![])?;
            (SetTrack::Moving(Box::new(t)), "(moving_load_rail)")
        }
        _ => (SetTrack::User(Hostile::draw(cx)), "(user)"),
    })
}

/// `linear::WheelSet` with 1, 2, 4 or 16 wheels on every kind of track (Timoshenko,
/// Euler–Bernoulli, discrete supports, the moving-load rail, a user's transfer receptance),
/// every method at extreme frequencies and speeds, and the band spectra.
pub fn wheel_sets(cx: &mut Cx) {
    let Some((track, tag)) = set_track(cx) else {
        return;
    };
    let t: &dyn TransferReceptance = match &track {
        SetTrack::Timoshenko(t) => t,
        SetTrack::EulerBernoulli(t) => t,
        SetTrack::Discrete(t) => t,
        SetTrack::Moving(t) => &**t,
        SetTrack::User(t) => t,
    };
    let (rigid, modal, hostile) = (
        wheelrail::wheel::RigidWheel::default(),
        wheelrail::presets::modal_wheel(),
        Hostile::draw(cx),
    );
    let wheel: &dyn Receptance = match cx.pick(&[0, 1, 2]) {
        0 => &rigid,
        1 => &modal,
        _ => &hostile,
    };
    // sixteen wheels over discrete supports cost seconds per frequency: drawn rarely
    let n = if matches!(track, SetTrack::Discrete(_)) && cx.coin(0.9) {
        cx.pick(&[1, 2, 4])
    } else {
        cx.pick(&[1, 2, 4, 16])
    };
    let gap = if cx.coin(0.8) { 2.5 } else { cx.num(2.5) };
    let positions: Vec<f64> = (0..n).map(|i| -gap * i as f64).collect();
    let k = cx.extreme(0.2, &[5e-324, 1e-300, 1e300, f64::MAX], 1.4e9);
    let Some(set) = cx.call_with(
        &format!("WheelSet::new{tag}"),
        || WheelSet::new(wheel, t, k, positions),
        |_| vec![],
    ) else {
        return;
    };
    exercise_wheel_set(cx, &set, tag);
    // the spectra over discrete supports cost seconds per wheel pair: drawn rarely
    let p = if matches!(track, SetTrack::Discrete(_)) {
        0.06
    } else {
        0.5
    };
    if cx.coin(p) {
        wheel_set_spectra(cx, &set, tag);
    }
}

// ---- the moving-load rail --------------------------------------------------------------------

/// The standard two-layer foundation at another sleeper spacing.
fn spaced(spacing_m: f64) -> wheelrail::Result<Foundation> {
    let mut spec = *Foundation::standard_ballasted().spec();
    if let FoundationSpec::OneLayer { spacing_m: s, .. }
    | FoundationSpec::TwoLayer { spacing_m: s, .. } = &mut spec
    {
        *s = spacing_m;
    }
    Foundation::new(spec)
}

fn rail_with_modulus(cx: &mut Cx, e: f64) -> Option<Rail> {
    let b = Rail::builder().youngs_modulus_pa(e);
    cx.call_with("Rail::build", || b.build(), |_| vec![])
}

/// A moving-load rail with many bays, extreme moduli, frequencies and speeds (and, one time in
/// five, the outside harness's 17 bays of 0.174 m at 7.08e11 Pa and 635 Hz).
pub fn moving_rail(cx: &mut Cx) -> Option<MovingLoadRail> {
    let replay = cx.coin(0.2);
    let bays = if replay {
        17
    } else {
        cx.pick(&[4, 17, 40, 60, 90, 179, 180, 400])
    };
    let spacing = if replay {
        0.174
    } else {
        cx.extreme(0.5, &[0.174, 0.1, 5.0, 1e-3], 0.6)
    };
    let e = if replay {
        7.08e11
    } else {
        cx.extreme(0.5, &[7.08e11, 1e3, 1e9, 1e18], 2.1e11)
    };
    let fmax = if replay {
        635.0
    } else {
        cx.extreme(0.6, &[10.0, 635.0, 2500.0, 1e5], 2000.0)
    };
    let speed = cx.extreme(0.4, &SPEEDS, 27.8).abs();
    let found = cx.call_with("Foundation::new", || spaced(spacing), |_| vec![])?;
    let rail = rail_with_modulus(cx, e)?;
    let b = MovingLoadRail::builder()
        .rail(rail)
        .foundation(found)
        .bays(bays)
        .max_frequency_hz(fmax)
        .speed_m_per_s(speed)
        .start_m(if cx.coin(0.8) { 0.0 } else { cx.num(0.3) })
        .damping_reference_hz(cx.extreme(0.1, &[0.1, 1e6], 500.0));
    if cx.trace {
        println!("  {b:?}");
    }
    cx.call_with("MovingLoadRailBuilder::build", || b.build(), |_| vec![])
}

const MOVING_NAMES: &[&str] = &["omega_rad_per_s", "position_m", "load_m", "response_m"];

/// Every public method of a moving-load rail.
fn exercise_moving_rail(cx: &mut Cx, r: &MovingLoadRail) {
    for (n, v) in [
        ("MovingLoadRail::length_m", r.length_m()),
        ("MovingLoadRail::middle_support_m", r.middle_support_m()),
        (
            "MovingLoadRail::sleeper_passing_frequency_hz",
            r.sleeper_passing_frequency_hz(),
        ),
        (
            "MovingLoadRail::contact_compliance_at",
            r.contact_compliance_at(0.0),
        ),
    ] {
        cx.eval(n, || v);
    }
    if r.speed_m_per_s() > 0.0 {
        cx.eval("MovingLoadRail::valid_until_s", || r.valid_until_s());
    }
    let t = cx.extreme(0.3, &[5e-324, 1e300, -1e300], 0.01);
    let x = r.middle_support_m() + cx.num(0.3);
    // a plain evaluation is audited only inside its domain (a finite time and position)
    if (r.speed_m_per_s() * t).is_finite() {
        cx.eval("MovingLoadRail::contact_position_m", || {
            r.contact_position_m(t)
        });
    }
    if x.is_finite() {
        cx.eval("MovingLoadRail::residual_compliance_m_per_n", || {
            r.residual_compliance_m_per_n(x)
        });
    } else {
        cx.touch("MovingLoadRail::residual_compliance_m_per_n", || {
            r.residual_compliance_m_per_n(x)
        });
    }
    let w = cx.extreme(0.4, &OMEGAS, 2.0 * PI * 300.0);
    let c = |a: &Complex64| vec![a.re, a.im];
    cx.naming(MOVING_NAMES).call_with(
        "MovingLoadRail::receptance_at_position",
        || r.receptance_at_position(w, x),
        c,
    );
    let y = x + cx.num(1.0);
    cx.naming(MOVING_NAMES).call_with(
        "MovingLoadRail::transfer_receptance_at_positions",
        || r.transfer_receptance_at_positions(w, x, y),
        c,
    );
    cx.naming(MOVING_NAMES).call_with(
        "MovingLoadRail::transfer_receptance_m_per_n",
        || r.transfer_receptance_m_per_n(w, 0.0, 2.5),
        c,
    );
    cx.touch("MovingLoadRail::receptance", || r.receptance(w));
    if let Some(ss) = cx.call_with(
        "MovingLoadRail::state_space",
        || wheelrail::system::StateSpaceModel::state_space(r),
        |s| s.a().iter().copied().collect(),
    ) {
        let n = ss.dim();
        let mut st = vec![0.0; n];
        cx.touch("MovingLoadRail::static_state", || {
            r.static_state(1e5, &mut st)
        });
        let mut d = vec![0.0; n];
        cx.touch("MovingLoadRail::derivative_at", || {
            r.derivative_at(t, &st, 1e5, &mut d)
        });
        if let Some(i) = st.iter().chain(&d).position(|v| !v.is_finite()) {
            let (what, j) = if i < n {
                ("state", i)
            } else {
                ("derivative", i - n)
            };
            cx.find(
                Kind::NonFinite,
                "MovingLoadRail::static_state",
                format!(
                    "{what}[{j}] of {n} is {} (t = {t:e})",
                    st.iter().chain(&d).nth(i).unwrap()
                ),
            );
        }
        cx.eval("MovingLoadRail::output_at", || r.output_at(t, &st));
    }
}

/// `MovingLoadRail` built with many bays, extreme Young's moduli, frequencies and speeds
/// (subnormal and near `f64::MAX`), then every public method.
pub fn moving_rails(cx: &mut Cx) {
    if let Some(r) = moving_rail(cx) {
        exercise_moving_rail(cx, &r);
    }
}

/// A rail for a solver run: the bogie scenario's (60 bays, 2.5 kHz, starting 4 m back), a
/// shorter cheaper one, or an extreme one.
fn run_rail(cx: &mut Cx, speed: f64) -> Option<MovingLoadRail> {
    match cx.pick(&[0, 1, 1, 2]) {
        0 => {
            let b = MovingLoadRail::builder()
                .bays(60)
                .max_frequency_hz(2500.0)
                .start_m(-4.0)
                .speed_m_per_s(speed);
            cx.call_with("MovingLoadRailBuilder::build", || b.build(), |_| vec![])
        }
        1 => {
            let b = MovingLoadRail::builder()
                .bays(30)
                .max_frequency_hz(1500.0)
                .speed_m_per_s(speed);
            cx.call_with("MovingLoadRailBuilder::build", || b.build(), |_| vec![])
        }
        _ => moving_rail(cx),
    }
}

/// `WheelSetSolver::run` (no observer: within the CPU budget for short records, observed under
/// the deadline for longer ones) with 1–4 wheels on a moving-load rail, every wheel on a hostile excitation (off-grid 2 m spikes at 19 kHz, NaN, ∞ …): a run
/// whose excitation left ±1 m must be refused.
pub fn wheel_set_runs(cx: &mut Cx) {
    use wheelrail::integrate::Rk4;
    use wheelrail::solver::{RunSettings, WheelSetSolver};
    let speed = cx.extreme(0.2, &SPEEDS, 27.8).abs();
    let Some(rail) = run_rail(cx, speed) else {
        return;
    };
    let n = cx.pick(&[1, 1, 2, 4]);
    let offsets: Vec<f64> = (0..n)
        .map(|i| -cx.extreme(0.1, &[1e-3, 1e-300], 2.5) * i as f64)
        .collect();
    let Some(solver) = cx.call_with(
        "WheelSetSolver::new",
        || {
            WheelSetSolver::new(
                wheelrail::wheel::RigidWheel::default(),
                rail,
                wheelrail::presets::hertz(),
                Rk4::default(),
                offsets,
            )
        },
        |_| vec![],
    ) else {
        return;
    };
    if solver.rail().speed_m_per_s() > 0.0 {
        cx.eval("WheelSetSolver::valid_until_s", || solver.valid_until_s());
    }
    // the outside harness's run (19 kHz, 30 ms, off-grid 2 m spikes) three times in ten
    let replay = cx.coin(0.3);
    let fs = if replay {
        19_000.0
    } else {
        cx.extreme(0.5, &[19_000.0, 20_480.0], 20_000.0)
    };
    let dur = if replay {
        0.03
    } else {
        cx.extreme(0.5, &[0.03, 0.005, 0.3], 0.01)
    };
    let p = if replay {
        1e5
    } else {
        cx.extreme(0.2, &PRELOADS, 1e5)
    };
    let b = RunSettings::builder()
        .preload_n(p)
        .sample_rate_hz(fs)
        .duration_s(dur)
        .settle_s(if replay || cx.coin(0.5) { 0.0 } else { 0.02 });
    let Some(st) = cx.call("RunSettings::build", || b.build()) else {
        return;
    };
    if cx.trace {
        println!("  {n} wheels, {fs:e} Hz for {dur:e} s, replay {replay}");
    }
    let exc: Vec<_> = (0..n)
        .map(|_| {
            if replay {
                user::hostile_excitation_of(cx, 1)
            } else {
                user::hostile_excitation(cx)
            }
        })
        .collect();
    let refs: Vec<&dyn Excitation> = exc.iter().map(|e| e as &dyn Excitation).collect();
    let forces = wheel_set_channels;
    let samples = fs * (dur + st.settle_s());
    let ok = cx
        .run_call(
            ("WheelSetSolver::run", "WheelSetSolver::run_observed"),
            samples,
            || solver.run(&refs, &st),
            |d| solver.run_observed(&refs, &st, d),
            forces,
        )
        .is_some();
    for e in &exc {
        user::check_excitation_refused(cx, "WheelSetSolver::run", ok, e);
    }
}

// ---- lateral coupling and creep -------------------------------------------------------------

fn lateral_floats(t: &wheelrail::lateral::LateralTransfer) -> Vec<f64> {
    cfloats(&[
        t.vertical_n_per_m,
        t.lateral_n_per_m,
        t.uncoupled_vertical_n_per_m,
        t.rail_lateral_m_per_m,
        t.uncoupled_rail_lateral_m_per_m,
    ])
}

/// Every method of a lateral coupling: the contact matrix and the transfer at the same
/// (extreme) frequencies, and the band spectra.
pub fn exercise_lateral<V: Receptance, L: Receptance, T: Receptance>(
    cx: &mut Cx,
    c: &wheelrail::lateral::LateralCoupling<'_, V, L, T>,
    tag: &str,
) {
    for _ in 0..3 {
        let w = cx.extreme(0.6, &OMEGAS, 2.0 * PI * 800.0);
        cx.naming(&["omega_rad_per_s", "speed_m_per_s"]).call_with(
            &format!("LateralCoupling::contact_matrix{tag}"),
            || c.contact_matrix(w),
            |m| cfloats(m.as_slice()),
        );
        cx.call_with(
            &format!("LateralCoupling::transfer{tag}"),
            || c.transfer(w),
            lateral_floats,
        );
    }
    if cx.coin(0.3) {
        let Some(b) = (if cx.coin(0.7) {
            BandSet::new(100.0, 2000.0).ok()
        } else {
            fam::bands(cx)
        }) else {
            return;
        };
        let Some(r) = displacement(cx, b, 0.0) else {
            return;
        };
        cx.call_with(
            &format!("LateralCoupling::force_spectra{tag}"),
            || c.force_spectra(&r),
            |s| {
                let mut v = s.vertical_change_db();
                v.push(s.overall_vertical_change_db());
                v.push(s.largest_vertical_change().1);
                v
            },
        );
    }
}

/// Every method of Kalker's creep law at extreme normal forces, speeds and frequencies.
fn exercise_creep(cx: &mut Cx, creep: &wheelrail::lateral::KalkerCreep) {
    let n = cx.extreme(0.5, &PRELOADS, 5e4);
    let v = cx.extreme(0.5, &SPEEDS, 30.0);
    let w = cx.extreme(0.5, &OMEGAS, 2.0 * PI * 800.0);
    if n > 0.0 && n <= 1e8 {
        cx.eval("KalkerCreep::creep_coefficient_n", || {
            creep.creep_coefficient_n(n)
        });
    }
    let sl = cx.extreme(0.3, &[5e-324, 1e300, -1e300], 1e-3);
    cx.call("KalkerCreep::creep_force_n", || {
        creep.creep_force_n(n, sl, v)
    });
    cx.naming(&["normal_force_n", "speed_m_per_s"])
        .call("KalkerCreep::damping_n_s_per_m", || {
            creep.damping_n_s_per_m(n, v)
        });
    cx.naming(&["omega_rad_per_s", "speed_m_per_s"]).call_with(
        "KalkerCreep::receptance",
        || creep.receptance(w, v),
        |a| vec![a.re, a.im],
    );
    let p = creep.patch();
    for (name, x) in [
        ("ContactPatch::semi_axis_rolling_m", p.semi_axis_rolling_m()),
        ("ContactPatch::semi_axis_lateral_m", p.semi_axis_lateral_m()),
        ("ContactPatch::approach_m", p.approach_m()),
        ("ContactPatch::peak_pressure_pa", p.peak_pressure_pa()),
        ("KalkerCreep::preload_n", creep.preload_n()),
    ] {
        cx.eval(name, || x);
    }
    let mu = cx.extreme(0.3, &[1e-6, 10.0, 5e-324], 0.3);
    cx.call_with(
        "KalkerCreep::with_friction_coefficient",
        || creep.with_friction_coefficient(mu),
        |c| vec![c.friction_coefficient().unwrap_or(0.0)],
    );
}

/// `KalkerCreep` at subnormal, tiny and huge preloads and shear moduli, every method, and
/// `LateralCoupling` through every method (the contact matrix and the transfer at the same
/// extreme ω, down to 5e-324 rad/s).
pub fn lateral_all(cx: &mut Cx) {
    use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralTrack};
    let hertz = if cx.coin(0.7) {
        wheelrail::presets::hertz()
    } else {
        match fam::hertz(cx) {
            Some(h) => h,
            None => return,
        }
    };
    let p = cx.extreme(0.5, &PRELOADS, 1e5);
    let g = cx.extreme(0.2, &[1e3, 1e18, 5e-324], 8.1e10);
    let Some(creep) = cx
        .naming(&[
            "preload_n",
            "shear_modulus_pa",
            "hertz",
            "creep coefficient",
            "rolling_m",
            "lateral_m",
        ])
        .call_with(
            "KalkerCreep::new",
            || KalkerCreep::new(&hertz, p, g),
            |c| vec![c.preload_n()],
        )
    else {
        return;
    };
    exercise_creep(cx, &creep);
    let creep = if cx.coin(0.3) {
        creep.without_saturation()
    } else {
        creep
    };
    let e = cx.extreme(0.2, &[0.1, -0.1, 5e-324], 0.01);
    let Ok(track) = LateralTrack::standard().with_contact_offset_m(e) else {
        return;
    };
    let wheel = if cx.coin(0.5) {
        CoupledWheel::synthetic_freight()
    } else {
        match CoupledWheel::rigid(600.0, 600.0) {
            Ok(w) => w,
            Err(_) => return,
        }
    };
    let v = cx.extreme(0.4, &SPEEDS, 30.0);
    let Some(c) = cx.naming(&["speed_m_per_s", "preload_n"]).call_with(
        "LateralCoupling::new",
        || LateralCoupling::new(&wheel, &track, &hertz, &creep, v),
        |_| vec![],
    ) else {
        return;
    };
    exercise_lateral(cx, &c, "");
}

// ---- Hertz and contact filters ---------------------------------------------------------------

/// The static compression at `p`: finite, and within `MAX_DISPLACEMENT_M` (1 m) — a law that
/// accepts a preload only to answer with a compression of 1e198 m has accepted what it cannot
/// model.
fn static_compression_checked<C: ContactLaw + ?Sized>(cx: &mut Cx, name: &str, c: &C, p: f64) {
    let d = cx
        .naming(&["preload_n"])
        .call(name, || c.static_compression(p));
    if let Some(d) = d {
        if d.abs() > wheelrail::limits::MAX_DISPLACEMENT_M {
            cx.find(
                Kind::BadOk,
                name,
                format!("preload {p:e} N accepted with a compression of {d:e} m (beyond MAX_DISPLACEMENT_M)"),
            );
        }
    }
}

/// Hertz laws (from a constant, the geometry, the preset) at subnormal, tiny, huge and
/// near-`f64::MAX` preloads through every method, and the linear contact and the matched
/// mattress likewise.
pub fn hertz_extremes(cx: &mut Cx) {
    let h = match cx.pick(&[0, 1, 2]) {
        0 => wheelrail::presets::hertz(),
        1 => {
            let c = cx.extreme(0.4, &[1e3, 1e16], 9.4e10);
            match cx.call_with("Hertz::new", || Hertz::new(c), |h| vec![h.hertz_constant()]) {
                Some(h) => h,
                None => return,
            }
        }
        _ => match fam::hertz(cx) {
            Some(h) => h,
            None => return,
        },
    };
    for _ in 0..3 {
        let p = cx.extreme(0.7, &PRELOADS, 1e5);
        static_compression_checked(cx, "Hertz::static_compression", &h, p);
        cx.naming(&["preload_n"])
            .call("Hertz::linear_stiffness", || h.linear_stiffness(p));
        cx.naming(&["preload_n", "hertz"]).call_with(
            "Hertz::contact_patch",
            || h.contact_patch(p),
            |c| {
                vec![
                    c.semi_axis_rolling_m(),
                    c.semi_axis_lateral_m(),
                    c.approach_m(),
                    c.peak_pressure_pa(),
                ]
            },
        );
        cx.naming(&["preload_n"]).call_with(
            "Hertz::linearised",
            || h.linearised(p),
            |l| {
                vec![
                    l.stiffness_n_per_m(),
                    l.unloaded_compression_m(),
                    l.receptance_m_per_n(),
                ]
            },
        );
        cx.naming(&["preload_n", "hertz"]).call_with(
            "Mattress::matched",
            || Mattress::matched(&h, p),
            |m| {
                vec![
                    m.stiffness_n_per_m2(),
                    m.radius_m(),
                    m.cell_m(),
                    m.hertz_constant(),
                ]
            },
        );
    }
    let d = cx.extreme(0.5, &[5e-324, 1e-300, 1.0, -1.0], 1e-4);
    if d.abs() <= wheelrail::limits::MAX_DISPLACEMENT_M {
        cx.eval("Hertz::force", || h.force(d));
        cx.eval("Hertz::stiffness", || h.stiffness(d));
    }
    let (k, du) = (
        cx.extreme(0.4, &[1e-3, 1e16, 5e-324], 1.4e9),
        cx.extreme(0.3, &[-1.0, 1.0, 5e-324], 0.0),
    );
    if let Some(l) = cx.call_with(
        "LinearContact::new",
        || wheelrail::contact::LinearContact::new(k, du),
        |l| vec![l.stiffness_n_per_m()],
    ) {
        let p = cx.extreme(0.7, &PRELOADS, 1e5);
        cx.naming(&["preload_n"])
            .call("LinearContact::static_compression", || {
                l.static_compression(p)
            });
    }
}

/// A contact filter's band attenuation must be finite and at most 0 dB (a patch averages).
fn attenuation_checked(cx: &mut Cx, name: &str, db: Option<f64>, lambda: f64) {
    if let Some(db) = db {
        if db > 1e-9 {
            cx.find(
                Kind::BadOk,
                name,
                format!(
                    "{db:e} dB at a wavelength of {lambda:e} m: a contact filter is at most 0 dB"
                ),
            );
        }
    }
}

/// The CNOSSOS-EU and analytical contact filters over their admitted diameters, loads and
/// patches (the outside harness's 0.4528 m, 48342 N at 0.136 m one time in five): every band
/// attenuation finite and ≤ 0 dB.
pub fn filter_bounds(cx: &mut Cx) {
    use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
    let replay = cx.coin(0.2);
    let (dia, load) = if replay {
        (0.4528, 48342.0)
    } else {
        (cx.rng_f64(0.36, 0.92), cx.rng_f64(25e3, 100e3))
    };
    if let Some(f) = cx.call_with(
        "CnossosFilter::new",
        || CnossosFilter::new(dia, load),
        |_| vec![],
    ) {
        for i in 0..12 {
            let lam = if replay && i == 0 {
                0.136
            } else {
                10f64.powf(cx.rng_f64(-3.5, 0.0))
            };
            let db = cx.eval("CnossosFilter::band_attenuation_db", || {
                f.band_attenuation_db(lam)
            });
            attenuation_checked(cx, "CnossosFilter::band_attenuation_db", db, lam);
        }
    }
    let (a, b) = (
        10f64.powf(cx.rng_f64(-6.0, 0.0)),
        10f64.powf(cx.rng_f64(-6.0, 0.0)),
    );
    let al = cx.rng_f64(0.0, 100.0);
    if let Some(f) = cx.call_with(
        "AnalyticalFilter::new",
        || AnalyticalFilter::new(a, b, al),
        |_| vec![],
    ) {
        for _ in 0..6 {
            let lam = 10f64.powf(cx.rng_f64(-6.0, 1.0));
            let db = cx.eval("AnalyticalFilter::band_attenuation_db", || {
                f.band_attenuation_db(lam)
            });
            attenuation_checked(cx, "AnalyticalFilter::band_attenuation_db", db, lam);
        }
    }
}

// ---- spacings --------------------------------------------------------------------------------

/// A sampled profile at an extreme spacing through the mattress filter (the outside harness's
/// 853 samples of 1e-7 m at 1e-300 m, bands −3…3, three times in ten), the moving profile, the
/// mattress contact, and the measured-roughness analysis.
fn spacing_profiles(cx: &mut Cx, dx: f64) {
    use wheelrail::contact::MattressContact;
    use wheelrail::excitation::ProfileAtSpeed;
    use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec};
    let replay = cx.coin(0.3);
    let dx = if replay { 1e-300 } else { dx };
    let n = if replay {
        853
    } else {
        cx.pick(&[853, 1000, 4000])
    };
    let flat = replay || cx.coin(0.5);
    let s: Vec<f64> = (0..n)
        .map(|i| 1e-7 * if flat { 1.0 } else { (i as f64 * 0.3).sin() })
        .collect();
    let Some(p) = cx.call("SampledProfile::new", || {
        SampledProfile::new(0.0, dx, s.clone())
    }) else {
        return;
    };
    let b = if replay || cx.coin(0.5) {
        BandSet::from_indices(-3, 3).ok()
    } else {
        fam::bands(cx)
    };
    let m = Mattress::matched(&wheelrail::presets::hertz(), 1e5);
    if let (Some(b), Ok(m)) = (b, m) {
        cx.cancellable_with(
            "Mattress::filter_from_profiles_observed",
            |d| m.filter_from_profiles_observed(std::slice::from_ref(&p), 1e5, b, d),
            |f| f.average().attenuation_db().to_vec(),
        );
        let v = cx.extreme(0.3, &SPEEDS, 20.0);
        if let Some(pa) = cx.call("ProfileAtSpeed::new", || ProfileAtSpeed::new(p, v, 0.0)) {
            cx.eval("ProfileAtSpeed::end_time_s", || pa.end_time_s());
            if let Some(c) = cx.call_with(
                "MattressContact::new",
                || MattressContact::new(m, pa),
                |_| vec![],
            ) {
                cx.call("MattressContact::static_compression_at", || {
                    c.static_compression_at(1e5, 0.0)
                });
                cx.eval("MattressContact::force_at", || c.force_at(1e-5, 0.0));
            }
        }
    }
    if let Some(a) = cx.call_with(
        "ProfileAnalysis::new",
        || ProfileAnalysis::new(ProfileAnalysisSpec::default()),
        |_| vec![],
    ) {
        cx.call("ProfileAnalysis::analyse", || a.analyse(dx, &s));
        let x: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
        cx.call("ProfileAnalysis::analyse_record", || {
            a.analyse_record(&x, &s)
        });
    }
}

/// Defect profiles, synthesis, passages, mattress cells and sleeper spacings at `dx`.
fn spacing_elsewhere(cx: &mut Cx, dx: f64) {
    use wheelrail::defect::{Passage, Profile, RailJoint, WheelFlat};
    cx.call("Profile::sample", || {
        Profile::sample(-1e-3, 1e-3, dx, |x| 1e-4 * x.cos())
    })
    .map(|p| cx.call("Profile::to_sampled", || p.to_sampled(dx)));
    if let Ok(f) = WheelFlat::builder()
        .depth_m(1e-3)
        .wheel_radius_m(0.46)
        .build()
    {
        cx.call("WheelFlat::filtered_profile", || f.filtered_profile(dx));
        let pb = Passage::builder()
            .speed_m_per_s(20.0)
            .duration_s(0.05)
            .spacing_m(dx)
            .build();
        if let Some(pa) = cx.call("Passage::build", || pb) {
            cx.call("WheelFlat::excitation", || f.excitation(&pa));
        }
    }
    if let Ok(j) = RailJoint::builder().build() {
        cx.call("RailJoint::filtered_profile", || {
            j.filtered_profile(0.46, 0.2, 0.2, dx)
        });
    }
    let r = wheelrail::roughness::RoughnessSpectrum::iso3095_limit();
    let n = cx.count(1024);
    cx.call("RoughnessSpectrum::synthesize_profile", || {
        r.synthesize_profile(dx, n, 1)
    });
    let (k, rad) = (cx.num(1e11), cx.num(0.25));
    if let Some(m) = cx.call_with("Mattress::new", || Mattress::new(k, rad, dx), |_| vec![]) {
        cx.call_with(
            "Mattress::with_cell_m",
            || m.with_cell_m(dx),
            |m| vec![m.cell_m()],
        );
    }
    if let Some(f) = cx.call_with("Foundation::new", || spaced(dx), |_| vec![]) {
        if let Some(t) = cx.call_with(
            "DiscreteTrack::new",
            || DiscreteTrack::new(Rail::uic60(), f, BeamTheory::Timoshenko),
            |_| vec![],
        ) {
            let w = 2.0 * PI * 800.0;
            cx.naming(&["omega_rad_per_s", "position_m"]).call_with(
                "DiscreteTrack::receptance_at",
                || t.receptance_at(w, 0.0),
                |a| vec![a.re, a.im],
            );
        }
        if let Some(t) = cx.call_with(
            "TimoshenkoTrack::new",
            || TimoshenkoTrack::new(Rail::uic60(), f),
            |_| vec![],
        ) {
            fam::exercise_receptance(cx, "TimoshenkoTrack::receptance", &t);
        }
    }
    let tb = wheelrail::lateral::TorsionTrack::builder().spacing_m(dx);
    cx.call_with("TorsionTrackBuilder::build", || tb.build(), |_| vec![]);
}

/// Every call that takes a spacing (sampled and defect profiles, the mattress filter, passages,
/// synthesis, measured roughness, sleeper spacings), at 1e-300, 5e-324 and other extremes.
pub fn spacings(cx: &mut Cx) {
    let dx = cx.extreme(0.8, &SPACINGS, 1e-4);
    if cx.trace {
        println!("  spacing {dx:e} m");
    }
    if cx.coin(0.5) {
        spacing_profiles(cx, dx);
    } else {
        spacing_elsewhere(cx, dx);
    }
}

/// Every number of a wheel set's records: each wheel's force, compression and displacements.
pub fn wheel_set_channels(run: &wheelrail::solver::Run<wheelrail::solver::Simulation>) -> Vec<f64> {
    run.iter()
        .flat_map(|w| {
            [
                w.force_n(),
                w.compression_m(),
                w.wheel_displacement_m(),
                w.rail_displacement_m(),
            ]
            .concat()
        })
        .collect()
}
