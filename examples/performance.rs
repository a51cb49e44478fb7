//! Measures the performance ratios of `docs/performance.md` on this machine and rewrites that
//! page: the generic RK4 path against a hand-specialised loop of the same model, the
//! exponential integrator against RK4 (per sample, and on a flat at the rate each needs), and
//! sweeps on 2 threads against 1 (results compared bit for bit).
//!
//! Run on an otherwise idle machine: `cargo run --release --features parallel,serde --example
//! performance`. Each time is the fastest of repeated wall-clock runs, and the two sides of a
//! ratio run alternately, so that a busy (virtual) machine, which only ever adds time, disturbs
//! the ratios least; the criterion benches in `benches/` give the same quantities with
//! confidence intervals.

#[path = "../benches/common/hand_loop.rs"]
mod hand_loop;

#[path = "../benches/common/flat_case.rs"]
mod flat_case;

use std::fmt::Write as _;
use std::time::Instant;
use wheelrail::defect::{Passage, WheelFlat};
use wheelrail::excitation::Sinusoid;
use wheelrail::integrate::{Exponential, Rk4};
use wheelrail::num_complex::Complex64;
use wheelrail::observe::Quiet;
use wheelrail::presets;
use wheelrail::roughness::PaperRoughness;
use wheelrail::scenario::Sweep;
use wheelrail::solver::{FullRecorder, InteractionSolver, PeakRecorder, RunSettings};
use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
use wheelrail::system::{Receptance, StateSpace, StateSpaceModel};
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelModel};

/// A wheel as a user would write it: `wheel` with every method forwarded but `fixed_form`, so
/// that the solver steps it in its generic loop (slices of a run-time length).
#[derive(Clone)]
struct UserWheel<W>(W);

impl<W: Receptance> Receptance for UserWheel<W> {
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        self.0.receptance(omega_rad_per_s)
    }
}
impl<W: StateSpaceModel> StateSpaceModel for UserWheel<W> {
    fn state_dim(&self) -> usize {
        self.0.state_dim()
    }
    fn state_space(&self) -> wheelrail::Result<StateSpace> {
        self.0.state_space()
    }
    #[inline]
    fn derivative(&self, state: &[f64], input_n: f64, d_state: &mut [f64]) {
        self.0.derivative(state, input_n, d_state)
    }
    #[inline]
    fn output(&self, state: &[f64]) -> f64 {
        self.0.output(state)
    }
}
impl<W: WheelModel> WheelModel for UserWheel<W> {
    fn rest_state(&self, x: f64, state: &mut [f64]) {
        self.0.rest_state(x, state)
    }
    fn total_mass_kg(&self) -> f64 {
        self.0.total_mass_kg()
    }
}

/// The wall times of `reps` calls of `a` and of `b`, taken alternately after one call of each
/// to warm up, s.
fn alternating(reps: usize, mut a: impl FnMut(), mut b: impl FnMut()) -> Vec<(f64, f64)> {
    let time = |f: &mut dyn FnMut()| {
        let s = Instant::now();
        f();
        s.elapsed().as_secs_f64()
    };
    a();
    b();
    (0..reps).map(|_| (time(&mut a), time(&mut b))).collect()
}

/// The fastest wall time of `reps` calls of `a` and of `b`, taken alternately, s.
fn fastest_pair(reps: usize, a: impl FnMut(), b: impl FnMut()) -> (f64, f64) {
    alternating(reps, a, b)
        .into_iter()
        .fold((f64::INFINITY, f64::INFINITY), |(ta, tb), (x, y)| {
            (ta.min(x), tb.min(y))
        })
}

/// A two-thread speed-up measured from `reps` alternating runs of the serial `a` and the
/// parallel `b` (whose results the caller has found equal): `(fastest a, fastest b, note)`,
/// the note stating the fastest times, the spread of the ratio over the pairs (the machine's
/// variance) and whether the target of 1.85 is met.
fn speedup(reps: usize, a: impl FnMut(), b: impl FnMut()) -> (f64, f64, String) {
    let pairs = alternating(reps, a, b);
    let ta = pairs.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let tb = pairs.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let mut ratios: Vec<f64> = pairs.iter().map(|(x, y)| x / y).collect();
    ratios.sort_by(f64::total_cmp);
    let note = format!(
        "{ta:.3} s vs {tb:.3} s, the fastest of {reps} alternating runs each; the ratio of each \
         pair ranged {:.2}–{:.2} (median {:.2}); results bit-identical{}",
        ratios[0],
        ratios[reps - 1],
        ratios[reps / 2],
        if ta / tb >= 1.85 {
            ""
        } else {
            "; not met on this run"
        }
    );
    (ta, tb, note)
}

/// The fastest wall time of `reps` calls, s.
fn fastest(reps: usize, f: impl FnMut()) -> f64 {
    fastest_pair(reps, f, || {}).0
}

fn settings(fs: f64, duration: f64, settle: f64, load: f64) -> RunSettings {
    RunSettings::builder()
        .preload_n(load)
        .sample_rate_hz(fs)
        .duration_s(duration)
        .settle_s(settle)
        .build()
        .expect("valid settings")
}

/// A run of `n` samples at 102.4 kHz under a 10 µm sinusoid at 800 Hz (the hand loop's model
/// with `wheel`), as a closure.
fn sample_run<W: WheelModel + Clone, I: wheelrail::integrate::Integrator>(
    wheel: &W,
    integrator: I,
    n: u64,
) -> impl FnMut() {
    let fs = 102_400.0;
    let st = settings(fs, n as f64 / fs, 0.0, 100e3);
    let solver = InteractionSolver::new(
        wheel.clone(),
        presets::standard_track_fit(),
        presets::hertz(),
        integrator,
    );
    let sine = Sinusoid::new(10e-6, 800.0).expect("valid");
    move || {
        std::hint::black_box(
            solver
                .run_with(&sine, &st, PeakRecorder::default(), &mut Quiet)
                .expect("run"),
        );
    }
}

/// The fastest wall time of `reps` runs of `duration` s after `settle` s at 65.5 kHz, s: with a
/// one-sample duration all set-up and no stepping, with 0.25 s + 0.1 s one Fig. 4 case.
fn run_s<W: WheelModel + Clone>(
    wheel: &W,
    duration: f64,
    settle: f64,
    reps: usize,
) -> wheelrail::Result<f64> {
    let fs = 65_536.0;
    let st = settings(fs, duration.max(1.0 / fs), settle, 100e3);
    let solver = InteractionSolver::new(
        wheel.clone(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let sine = Sinusoid::new(1e-6, 800.0)?;
    Ok(fastest(reps, || {
        std::hint::black_box(
            solver
                .run_with(&sine, &st, PeakRecorder::default(), &mut Quiet)
                .expect("run"),
        );
    }))
}

/// The set-up of a run: two samples, no stepping, s.
fn setup_s<W: WheelModel + Clone>(wheel: &W) -> wheelrail::Result<f64> {
    run_s(wheel, 0.0, 0.0, 21)
}

/// One run as long as a Fig. 4 case (0.1 s settling + 0.25 s), s.
fn case_s<W: WheelModel + Clone>(wheel: &W) -> wheelrail::Result<f64> {
    run_s(wheel, 0.25, 0.1, 3)
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let threads = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!(
        "{cpu}, {threads} hardware threads, {}",
        std::env::consts::OS
    )
}

/// The hand loop of `model` in C, built with the system C compiler (`cc -O3`) and run `n` steps
/// at 102.4 kHz, the best of `reps` runs: `(seconds per run, peak force, minimum force,
/// compiler)`; `None` (with the reason) when there is no C compiler or the build fails.
fn c_loop(
    model: &hand_loop::HandModel,
    n: u64,
    reps: u32,
) -> Result<(f64, f64, f64, String), String> {
    let (w0, a1, a2, a3, a4, c1, c2, c3, c4, c_h, w, m) = model.parameters();
    let y0 = model.initial_state();
    let v = |x: f64| format!("{x:e}");
    let source = format!(
        r#"#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
/* The hand loop of benches/common/hand_loop.rs, in C: the same model and arithmetic. */
static const double W0 = {w0}, A[4] = {{{a1}, {a2}, {a3}, {a4}}}, C[4] = {{{c1}, {c2}, {c3}, {c4}}};
static const double CH = {c_h}, WL = {w}, M = {m}, AMP = {amp}, OM = {om};
static const double Y0[6] = {{{y0}}};
static inline double force_of(const double *y, double r) {{
    double d = (y[4] - r) - (C[0] * y[0] + C[1] * y[1] + C[2] * y[2] + C[3] * y[3]);
    return d > 0.0 ? CH * d * sqrt(d) : 0.0;
}}
static inline void f(const double *y, double r, double *k) {{
    double force = force_of(y, r);
    k[0] = W0 * y[1]; k[1] = W0 * y[2]; k[2] = W0 * y[3];
    k[3] = W0 * (force - (A[3] * y[0] + A[2] * y[1] + A[1] * y[2] + A[0] * y[3]));
    k[4] = y[5]; k[5] = (WL - force) / M;
}}
static void run(long n, double fs, double *peak, double *min) {{
    double h = 1.0 / fs, y[6], k1[6], k2[6], k3[6], k4[6], t[6];
    for (int j = 0; j < 6; j++) y[j] = Y0[j];
    *peak = -INFINITY; *min = INFINITY;
    for (long i = 0; i < n; i++) {{
        double t0 = (double)i * h;
        double r0 = AMP * sin(OM * t0), rm = AMP * sin(OM * (t0 + 0.5 * h)), r1 = AMP * sin(OM * (t0 + h));
        double force = force_of(y, r0);
        if (force > *peak) *peak = force;
        if (force < *min) *min = force;
        f(y, r0, k1);
        for (int j = 0; j < 6; j++) t[j] = y[j] + 0.5 * h * k1[j];
        f(t, rm, k2);
        for (int j = 0; j < 6; j++) t[j] = y[j] + 0.5 * h * k2[j];
        f(t, rm, k3);
        for (int j = 0; j < 6; j++) t[j] = y[j] + h * k3[j];
        f(t, r1, k4);
        for (int j = 0; j < 6; j++) y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
    }}
}}
int main(int argc, char **argv) {{
    long n = atol(argv[1]); int reps = atoi(argv[2]);
    double best = 1e300, peak = 0.0, min = 0.0;
    for (int k = 0; k < reps; k++) {{
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        run(n, 102400.0, &peak, &min);
        clock_gettime(CLOCK_MONOTONIC, &b);
        double dt = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
        if (dt < best) best = dt;
    }}
    printf("%.17g %.17g %.17g\n", best, peak, min);
    return 0;
}}
"#,
        w0 = v(w0),
        a1 = v(a1),
        a2 = v(a2),
        a3 = v(a3),
        a4 = v(a4),
        c1 = v(c1),
        c2 = v(c2),
        c3 = v(c3),
        c4 = v(c4),
        c_h = v(c_h),
        w = v(w),
        m = v(m),
        amp = v(model.amplitude_m),
        om = v(model.omega_rad_per_s),
        y0 = y0.iter().map(|x| v(*x)).collect::<Vec<_>>().join(", "),
    );
    let dir = std::env::temp_dir().join(format!("wheelrail-c-loop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot make {}: {e}", dir.display()))?;
    let (src, exe) = (dir.join("hand_loop.c"), dir.join("hand_loop"));
    std::fs::write(&src, source).map_err(|e| format!("cannot write {}: {e}", src.display()))?;
    let version = std::process::Command::new("cc")
        .arg("--version")
        .output()
        .map_err(|_| "no C compiler (`cc`) on this machine".to_string())?;
    let compiler = String::from_utf8_lossy(&version.stdout)
        .lines()
        .next()
        .unwrap_or("cc")
        .to_string();
    let built = std::process::Command::new("cc")
        .args(["-O3", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-lm")
        .status()
        .map_err(|e| format!("cc failed to start: {e}"))?;
    if !built.success() {
        return Err("cc -O3 failed on the C loop".into());
    }
    let out = std::process::Command::new(&exe)
        .args([n.to_string(), reps.to_string()])
        .output()
        .map_err(|e| format!("the C loop failed to run: {e}"))?;
    let _ = std::fs::remove_dir_all(&dir);
    let text = String::from_utf8_lossy(&out.stdout);
    let nums: Vec<f64> = text
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    match nums.as_slice() {
        [t, peak, min] => Ok((*t, *peak, *min, compiler)),
        _ => Err(format!("the C loop printed `{}`", text.trim())),
    }
}

/// What a study costs before it is started: wall time on 1 and on 2 threads of one scenario of
/// each kind, an ensemble, a sweep, a discrete track's fit and each paper figure's example
/// (a separate process, when its binary is built), as rows `(what, 1 thread, 2 threads, note)`.
fn time_to_answer() -> wheelrail::Result<Vec<(String, f64, f64, String)>> {
    use wheelrail::scenario::Scenario;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = |name: &str| -> wheelrail::Result<serde_json::Value> {
        let text = wheelrail::scenario::read_text_file("docs", root.join("docs").join(name))?;
        wheelrail::scenario::from_json_str(&text)
    };
    let pool = |k: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .expect("a thread pool")
    };
    let (one, two) = (pool(1), pool(2));
    let mut rows = Vec::new();
    let mut scenario = |what: &str, v: serde_json::Value, note: &str| -> wheelrail::Result<()> {
        let sc = Scenario::from_json(&v.to_string())?.with_base_dir(Some(root.join("docs")));
        let run = |p: &rayon::ThreadPool| {
            let t = Instant::now();
            p.install(|| {
                if sc.spec().ensemble.is_some() {
                    sc.run_ensemble().map(|_| ())
                } else {
                    sc.run_any().map(|_| ())
                }
            })
            .map(|()| t.elapsed().as_secs_f64())
        };
        let (t1, t2) = (run(&one)?, run(&two)?);
        rows.push((what.to_string(), t1, t2, note.to_string()));
        Ok(())
    };
    let base = doc("scenario.json")?;
    scenario(
        "roughness (docs/scenario.json: corrugated, 0.5 s at 32.8 kHz)",
        base.clone(),
        "",
    )?;
    let mut full = base.clone();
    full["outputs"] = serde_json::json!({"linear": true, "equivalent_roughness": true, "advice": true, "sound": {"sleepers": true}});
    scenario(
        "the same with eq. 3, equivalent roughness, advice and sound power",
        full,
        "",
    )?;
    let mut flat = base.clone();
    flat["excitation"] =
        serde_json::json!({"flat": {"flat": {"depth_m": 2e-3, "wheel_radius_m": 0.46}}});
    flat["settings"]["sample_rate_hz"] = 102_400.0.into();
    flat["settings"]["duration_s"] = 0.1.into();
    scenario("2 mm flat, 0.1 s at 102.4 kHz", flat, "")?;
    let mut joint = base.clone();
    joint["excitation"] = serde_json::json!({"joint": {"joint": {"gap_m": 7e-3, "step_up_m": 0.0, "dip_depth_m": 5e-3, "dip_length_m": 0.5}}});
    joint["settings"]["sample_rate_hz"] = 102_400.0.into();
    joint["settings"]["duration_s"] = 0.1.into();
    scenario("rail joint, 0.1 s at 102.4 kHz", joint, "")?;
    scenario(
        "wheel set on the moving-load rail (docs/scenario_bogie.json)",
        doc("scenario_bogie.json")?,
        "",
    )?;
    scenario(
        "lateral coupling (docs/scenario_lateral.json)",
        doc("scenario_lateral.json")?,
        "three rational fits",
    )?;
    let mut discrete = base.clone();
    discrete["track"] = serde_json::json!({"fit": {"target": {"discrete": {"track": {}, "position_m": 0.3}}, "options": {"order": 6}}});
    scenario(
        "roughness on a discrete track at mid-span (its order-6 fit included)",
        discrete,
        "the fit is serial",
    )?;
    let mut ensemble = base.clone();
    ensemble["ensemble"] = serde_json::json!({"seeds": 32});
    scenario(
        "32-seed ensemble of docs/scenario.json",
        ensemble,
        "seeds in parallel",
    )?;
    // a sweep of 100 points: 10 speeds × 10 seeds of docs/sweep.json's scenario
    let mut sweep = doc("sweep.json")?;
    sweep["speeds_m_per_s"] = (1..=10).map(|k| 5.0 * k as f64).collect::<Vec<_>>().into();
    sweep["loads_n"] = serde_json::json!([1e5]);
    sweep["seeds"] = (1..=10).collect::<Vec<u64>>().into();
    let sw: Sweep = wheelrail::scenario::from_json_str(&sweep.to_string())?;
    let all: Vec<usize> = (0..sw.len()).collect();
    let time = |p: &rayon::ThreadPool| {
        let t = Instant::now();
        p.install(|| sw.run_observed(&all, &Quiet))
            .map(|_| t.elapsed().as_secs_f64())
    };
    let (t1, t2) = (time(&one)?, time(&two)?);
    rows.push((
        format!(
            "sweep of {} points (docs/sweep.json: 10 speeds × 10 seeds)",
            sw.len()
        ),
        t1,
        t2,
        String::new(),
    ));
    rows.extend(figure_examples(root));
    Ok(rows)
}

/// Each paper figure's example run whole as its own process (`RAYON_NUM_THREADS` = 1, 2),
/// when its binary is built (`cargo build --release --features parallel,plot --examples`).
fn figure_examples(root: &std::path::Path) -> Vec<(String, f64, f64, String)> {
    let bin = root.join("target/release/examples");
    let mut rows = Vec::new();
    for name in [
        "paper_fig4_fig5",
        "paper_fig8_fig9",
        "paper_joints",
        "paper_fig10_fig11",
        "paper_fig12_fig13",
        "paper_fig16",
    ] {
        let exe = bin.join(name);
        if !exe.is_file() {
            rows.push((
                format!("example {name}"),
                f64::NAN,
                f64::NAN,
                "not built".into(),
            ));
            continue;
        }
        let run = |threads: &str| {
            let t = Instant::now();
            let ok = std::process::Command::new(&exe)
                .env("RAYON_NUM_THREADS", threads)
                .stdout(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success());
            if ok {
                t.elapsed().as_secs_f64()
            } else {
                f64::NAN
            }
        };
        let (t1, t2) = (run("1"), run("2"));
        rows.push((
            format!("example {name} (the whole figure)"),
            t1,
            t2,
            String::new(),
        ));
    }
    rows
}

/// The rows of the work where users wait: the full recorder against the peak recorder, the
/// mattress contact against the point contact, a discrete track's fit.
/// The wheel set's loop per contact: 2 and 4 wheels on the standard moving-load rail against
/// one wheel on it, in time per wheel (the rail's modes are shared by the wheels).
fn wheel_set_per_contact(row: &mut impl FnMut(&str, f64, &str, String)) -> wheelrail::Result<()> {
    use wheelrail::excitation::Excitation;
    use wheelrail::solver::WheelSetSolver;
    let rail = wheelrail::track::MovingLoadRail::builder().build()?;
    let st = settings(20_480.0, 0.05, 0.0, 100e3);
    let sine = Sinusoid::new(1e-6, 800.0)?;
    let time = |offsets: Vec<f64>| -> wheelrail::Result<f64> {
        let n = offsets.len();
        let set = WheelSetSolver::new(
            RigidWheel::default(),
            rail.clone(),
            presets::hertz(),
            Rk4::default(),
            offsets,
        )?;
        let exc: Vec<&dyn Excitation> = (0..n).map(|_| &sine as &dyn Excitation).collect();
        Ok(fastest(3, || {
            std::hint::black_box(set.run(&exc, &st)).ok();
        }) / n as f64)
    };
    let one = time(vec![0.0])?;
    let two = time(vec![0.0, -2.5])?;
    let four = time(vec![0.0, -2.5, -6.0, -8.5])?;
    row(
        "wheel set on the moving-load rail, time per wheel: 2 wheels / 1 wheel",
        two / one,
        "≤ 1.2",
        format!(
            "{:.1} ms vs {:.1} ms per wheel for 0.05 s at 20.48 kHz (4 wheels: {:.1} ms per \
             wheel, {:.2}×); rigid wheels on the default rail, its modes shared by every \
             wheel, so a wheel more costs its contact (the rail's mode shapes at its position, \
             its force) and not a run. The lateral contact's loop is not timed against the \
             vertical one: it carries three rational tracks and the creep force, other work",
            1e3 * two,
            1e3 * one,
            1e3 * four,
            four / one
        ),
    );
    Ok(())
}

fn costs_of_issue_27(row: &mut impl FnMut(&str, f64, &str, String)) -> wheelrail::Result<()> {
    // every channel of every sample kept, against the peaks only: the same 1 s run
    let solver = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let (sine, st) = (
        Sinusoid::new(10e-6, 800.0)?,
        settings(102_400.0, 1.0, 0.0, 100e3),
    );
    let (t_full, t_peak) = fastest_pair(
        15,
        || {
            std::hint::black_box(solver.run_with(&sine, &st, FullRecorder::default(), &mut Quiet))
                .ok();
        },
        || {
            std::hint::black_box(solver.run_with(&sine, &st, PeakRecorder::default(), &mut Quiet))
                .ok();
        },
    );
    row(
        "RK4, rigid wheel, 1 s at 102.4 kHz: every channel recorded / peaks only",
        t_full / t_peak,
        "≤ 1.10",
        format!(
            "{:.0} ns vs {:.0} ns per sample: the full record is one allocation per run, the \
             channels one after the other, which the allocator keeps for the next run (one \
             vector per channel was returned to the system at every drop and faulted back page \
             by page); what is left is writing five channels a sample{}",
            1e9 * t_full / 102_400.0,
            1e9 * t_peak / 102_400.0,
            if t_full / t_peak <= 1.10 {
                ""
            } else {
                "; not met on this run"
            }
        ),
    );
    // the mattress contact over a 2 mm flat, one revolution at 30 km/h (benches/sound.rs)
    let case = flat_case::FlatCase::new()?;
    let (exc, st, point, matt) = (
        &case.excitation,
        &case.settings,
        &case.point,
        &case.mattress,
    );
    let (t_m, t_p) = fastest_pair(
        5,
        || {
            std::hint::black_box(matt.run(&wheelrail::excitation::Smooth, st)).ok();
        },
        || {
            std::hint::black_box(point.run(exc, st)).ok();
        },
    );
    // the same with a corrugation everywhere: no constant profile under the patch
    let (rough_exc, rough_matt) = case.corrugated()?;
    let (t_rm, t_rp) = fastest_pair(
        5,
        || {
            std::hint::black_box(rough_matt.run(&wheelrail::excitation::Smooth, st)).ok();
        },
        || {
            std::hint::black_box(point.run(&rough_exc, st)).ok();
        },
    );
    row(
        "2 mm flat, 30 km/h, one revolution at 40.96 kHz: mattress contact / point Hertz",
        t_m / t_p,
        "≤ 10",
        format!(
            "{:.1} ms vs {:.1} ms{}: where the profile is one constant under the widest patch \
             the approach can have (the flat's profile away from the flat, most of a \
             revolution) the force is the smooth law, which the cells' exact integrals sum to; \
             elsewhere the patch is integrated by blocks of 16 cells of 0.1 mm (a block wholly \
             in or out of contact in closed form, those at the patch's two edges by 4 cells, \
             then cell by cell). The same run with a 0.1 µm corrugation everywhere (no constant \
             profile): {:.0} ms vs {:.1} ms, {:.1}× — the walk over the blocks and the two edges \
             at each of the run's force evaluations, several a sample with RK4's substeps, \
             against a few nanoseconds for the point law",
            1e3 * t_m,
            1e3 * t_p,
            if t_m / t_p <= 10.0 { "" } else { "; not met" },
            1e3 * t_rm,
            1e3 * t_rp,
            t_rm / t_rp,
        ),
    );
    wheel_set_per_contact(row)?;
    // the order-6 fit of the standard discrete track at mid-span (a Floquet integral a
    // frequency)
    let at = wheelrail::track::DiscreteTrack::standard().at(0.3)?;
    let o6 = wheelrail::fit::FitOptions::builder().order(6).build()?;
    let t_fit = fastest(3, || {
        std::hint::black_box(wheelrail::track::RationalTrack::fit(&at, &o6)).ok();
    });
    row(
        "order-6 fit of the standard discrete track at mid-span, s",
        t_fit,
        "≤ 0.5",
        format!(
            "{}each point receptance is the Floquet integral in closed form (its four poles in \
             cos θ, microseconds a frequency; the trapezoid rule took milliseconds, up to 2²⁰ \
             points below 10 Hz) and each frequency is evaluated once (the fit's data, \
             passivity grids and report share a memo); what is left is the fit itself",
            if t_fit <= 0.5 { "" } else { "not met: " }
        ),
    );
    Ok(())
}

fn main() -> wheelrail::Result<()> {
    let mut rows: Vec<(String, String, String, String)> = Vec::new();
    let mut row = |what: &str, ratio: f64, target: &str, note: String| {
        println!("{what:58} {ratio:7.3}  (target {target})  {note}");
        rows.push((what.into(), format!("{ratio:.3}"), target.into(), note));
    };

    // 1. the generic RK4 path against the hand-specialised loop of the same model that keeps
    // what the library's PeakRecorder keeps, in runs of 20 000 steps taken alternately
    let n = 20_000;
    let hand = hand_loop::HandModel::standard(100e3);
    // the inputs pass through black_box, so that the runs are not hoisted out of the timing
    let hand_recording = || {
        std::hint::black_box(
            std::hint::black_box(&hand).run_recording(std::hint::black_box(n), 102_400.0),
        );
    };
    let hand_plain = || {
        std::hint::black_box(std::hint::black_box(&hand).run(std::hint::black_box(n), 102_400.0));
    };
    let (t_lib, t_hand) = fastest_pair(
        101,
        sample_run(&RigidWheel::default(), Rk4::one_step_per_sample(), n),
        hand_recording,
    );
    let (t_hand_rec, t_hand2) = fastest_pair(101, hand_recording, hand_plain);
    // the same model: the hand loop's peak force is the library's
    let lib_peak = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::one_step_per_sample(),
    )
    .run_with(
        &Sinusoid::new(10e-6, 800.0)?,
        &settings(102_400.0, n as f64 / 102_400.0, 0.0, 100e3),
        PeakRecorder::default(),
        &mut Quiet,
    )?
    .peak_force_n();
    let hand_peak = hand.run_recording(n, 102_400.0).0;
    let same = (hand_peak / lib_peak - 1.0).abs();
    assert!(
        same < 1e-9,
        "the hand loop's peak {hand_peak} N is not the library's {lib_peak} N"
    );
    let (t_lib, t_hand, t_hand_rec, t_hand2) = (
        t_lib / n as f64,
        t_hand / n as f64,
        t_hand_rec / n as f64,
        t_hand2 / n as f64,
    );
    row(
        "RK4, rigid wheel, peak and minimum force kept: library / hand-specialised loop",
        t_lib / t_hand,
        "≤ 1.05",
        format!(
            "{:.0} ns vs {:.0} ns per step, whole runs (peak forces equal to {same:.1e} relative); {}",
            1e9 * t_lib,
            1e9 * t_hand,
            if t_lib / t_hand <= 1.05 {
                "met: the crate's own models (the rational track of order 4, the rigid and the \
                 mass–spring wheel) are stepped a block of samples at a time in a fixed-size RK4 \
                 loop, their states in stack arrays and the right-hand side inlined, \
                 bit-identical to the generic loop (tests/fixed_loop.rs)"
            } else {
                "not met on this run. The crate's own models are stepped a block of samples at a \
                 time in a fixed-size RK4 loop, their states in stack arrays and the right-hand \
                 side inlined, as in the hand loop; what is left is work per sample that the \
                 hand loop does not do (the observer's cadence, the recorder's finite checks, \
                 the excitation's phase-range test), and the ratio moves with the machine's load \
                 and the code placement of the binary it is measured in"
            }
        ),
    );
    match c_loop(&hand, n, 101) {
        Ok((t_c, c_peak, c_min, compiler)) => {
            let t_c = t_c / n as f64;
            let hand_min = hand.run_recording(n, 102_400.0).1;
            row(
                "RK4, rigid wheel, peak and minimum force kept: library / the hand loop in C (cc -O3)",
                t_lib / t_c,
                "≤ 1.05",
                format!(
                    "{:.0} ns vs {:.0} ns per step ({compiler}; its peak and minimum force are the \
                     Rust loops' to {:.1e} relative){}. The hand loop in Rust, the same \
                     arithmetic in the same order, is {:.2}× the C loop: the gap is between the \
                     two compilers' code for one loop (both call the C library's sin three times \
                     a step), not work the library adds",
                    1e9 * t_lib,
                    1e9 * t_c,
                    ((c_peak / lib_peak - 1.0).abs()).max((c_min - hand_min).abs() / lib_peak),
                    if t_lib / t_c <= 1.05 { "" } else { "; not met on this run" },
                    t_hand / t_c,
                ),
            );
        }
        Err(why) => row(
            "RK4, rigid wheel, peak and minimum force kept: library / the hand loop in C (cc -O3)",
            f64::NAN,
            "≤ 1.05",
            format!("skipped: {why}"),
        ),
    }
    row(
        "hand loop keeping the force's peak and minimum / hand loop keeping the wheel's",
        t_hand_rec / t_hand2,
        "—",
        format!(
            "{:.0} ns vs {:.0} ns per step: the loop of the row above against the same loop keeping only the wheel's largest displacement (the work of recording is within the noise of code placement)",
            1e9 * t_hand_rec,
            1e9 * t_hand2
        ),
    );

    // the generic loop, which a user's own model takes, against the fixed one
    let (t_user, t_fixed) = fastest_pair(
        101,
        sample_run(
            &UserWheel(RigidWheel::default()),
            Rk4::one_step_per_sample(),
            n,
        ),
        sample_run(&RigidWheel::default(), Rk4::one_step_per_sample(), n),
    );
    row(
        "RK4, rigid wheel: a user's wheel (generic loop) / the crate's (fixed-size loop)",
        t_user / t_fixed,
        "—",
        format!(
            "{:.0} ns vs {:.0} ns per step: the same wheel behind a wrapper that forwards all but its fixed form, so that the solver steps slices of a run-time length (the results are bit-identical)",
            1e9 * t_user / n as f64,
            1e9 * t_fixed / n as f64
        ),
    );
    let ms = MassSpringWheel::default();
    let (t_user, t_fixed) = fastest_pair(
        21,
        sample_run(&UserWheel(ms), Rk4::default(), n),
        sample_run(&ms, Rk4::default(), n),
    );
    row(
        "RK4, mass–spring wheel: a user's wheel (generic loop) / the crate's (fixed-size loop)",
        t_user / t_fixed,
        "—",
        format!(
            "{:.0} ns vs {:.0} ns per sample at 102.4 kHz (automatic substeps)",
            1e9 * t_user / n as f64,
            1e9 * t_fixed / n as f64
        ),
    );

    // 2. exponential against RK4 per output sample at 102.4 kHz
    let per_sample = |name: &str, e: (f64, f64)| (name.to_string(), e.0 / n as f64, e.1 / n as f64);
    let wheels = [
        per_sample(
            "rigid",
            fastest_pair(
                21,
                sample_run(&RigidWheel::default(), Exponential::default(), n),
                sample_run(&RigidWheel::default(), Rk4::default(), n),
            ),
        ),
        per_sample(
            "mass–spring",
            fastest_pair(
                21,
                sample_run(&MassSpringWheel::default(), Exponential::default(), n),
                sample_run(&MassSpringWheel::default(), Rk4::default(), n),
            ),
        ),
        per_sample(
            "12-mode",
            fastest_pair(
                21,
                sample_run(&ModalWheel::synthetic_freight(), Exponential::default(), n),
                sample_run(&ModalWheel::synthetic_freight(), Rk4::default(), n),
            ),
        ),
    ];
    for (name, e, r) in wheels {
        row(
            &format!("per sample at 102.4 kHz, {name} wheel: exponential / RK4"),
            e / r,
            "—",
            format!(
                "{:.0} ns vs {:.0} ns (the exponential step is a dense n × n product; RK4 takes as many substeps as the stiffest mode needs)",
                1e9 * e,
                1e9 * r
            ),
        );
    }

    // the Fig. 4 quantity at half the study's rate: the exponential integrator at 32.768 kHz
    // against RK4 at 65.536 kHz on the same roughness history (the check of
    // tests/exponential.rs), its worst band difference and its time
    {
        use wheelrail::roughness::Synthesis;
        use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
        let (v, fs, load) = (100.0 / 3.6, 16_384.0, 100e3);
        let history = PaperRoughness::Moderate.spectrum(v)?.synthesize(
            &Synthesis::builder()
                .speed_m_per_s(v)
                .sample_rate_hz(fs)
                .samples(16_384)
                .seed(11)
                .build()?,
        )?;
        let st = |rate: f64| settings(rate, 1.0, 0.25, load);
        let (w, t, c) = (
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
        );
        let exp = InteractionSolver::new(w, t.clone(), c, Exponential::default());
        let rk4 = InteractionSolver::new(w, t, c, Rk4::default());
        let (a, b) = (
            exp.run(&history, &st(2.0 * fs))?,
            rk4.run(&history, &st(4.0 * fs))?,
        );
        let spectrum = |f: Vec<f64>| -> wheelrail::Result<BandSpectrum> {
            let fluct: Vec<f64> = f.iter().map(|x| x - load).collect();
            BandSpectrum::from_signal(&fluct, fs, BandSet::rolling_noise(), Reference::Force)
        };
        let worst = spectrum(a.force_n().iter().step_by(2).copied().collect())?
            .difference_db(&spectrum(b.force_n().iter().step_by(4).copied().collect())?)?
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()));
        let (t_exp, t_rk4) = fastest_pair(
            5,
            || {
                let _ = std::hint::black_box(exp.run_with(
                    &history,
                    &st(2.0 * fs),
                    PeakRecorder::default(),
                    &mut Quiet,
                ));
            },
            || {
                let _ = std::hint::black_box(rk4.run_with(
                    &history,
                    &st(4.0 * fs),
                    PeakRecorder::default(),
                    &mut Quiet,
                ));
            },
        );
        row(
            "Fig. 4 case (mass–spring wheel, moderate roughness, 100 kN, 1 s): exponential at 32.8 kHz / RK4 at 65.5 kHz",
            t_exp / t_rk4,
            "< 1",
            format!(
                "{:.1} ms vs {:.1} ms; force band levels 50–5000 Hz within {worst:.3} dB of RK4's (target 0.05 dB)",
                1e3 * t_exp,
                1e3 * t_rk4
            ),
        );
    }

    // 3. the 2 mm flat at 30 km/h at the rate each integrator needs for its peak
    let v = 30.0 / 3.6;
    let flat = WheelFlat::builder().depth_m(2e-3).build()?;
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.035)
        .duration_s(0.14)
        .spacing_m(2e-5)
        .build()?;
    let exc = flat.excitation(&pass)?;
    let flat_run = |exp: bool, fs: f64| -> wheelrail::Result<f64> {
        let st = settings(fs, 0.1, 0.02, 100e3);
        let (w, t, c) = (
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
        );
        Ok(if exp {
            InteractionSolver::new(w, t, c, Exponential::default())
                .run_with(&exc, &st, PeakRecorder::default(), &mut Quiet)?
                .peak_force_n()
        } else {
            InteractionSolver::new(w, t, c, Rk4::default())
                .run_with(&exc, &st, PeakRecorder::default(), &mut Quiet)?
                .peak_force_n()
        })
    };
    let converged = flat_run(false, 409_600.0)?;
    let (p_rk4, p_exp) = (flat_run(false, 102_400.0)?, flat_run(true, 6_400.0)?);
    let (t_rk4, t_exp) = fastest_pair(
        7,
        || {
            let _ = flat_run(false, 102_400.0);
        },
        || {
            let _ = flat_run(true, 6_400.0);
        },
    );
    row(
        "2 mm flat, 30 km/h: exponential at 6.4 kHz / RK4 at 102.4 kHz",
        t_exp / t_rk4,
        "< 1",
        format!(
            "peaks {:+.3} % and {:+.4} % of converged (RK4 at 409.6 kHz)",
            100.0 * (p_exp / converged - 1.0),
            100.0 * (p_rk4 / converged - 1.0)
        ),
    );

    // what a sweep point's set-up costs beside its run: the set-up of a run (the models'
    // realisations, the coupled eigenvalues, the static state, the workspace), which depends
    // on the point's load, against one case of the Fig. 4 study (0.35 s at 65.5 kHz); the
    // record buffers and FFT plans are what a thread's points reuse
    for (name, setup, case) in [
        (
            "rigid",
            setup_s(&RigidWheel::default())?,
            case_s(&RigidWheel::default())?,
        ),
        (
            "12-mode",
            setup_s(&ModalWheel::synthetic_freight())?,
            case_s(&ModalWheel::synthetic_freight())?,
        ),
    ] {
        row(
            &format!("set-up of a run / one Fig. 4 case, {name} wheel"),
            setup / case,
            "—",
            format!(
                "{:.0} µs vs {:.1} ms: a run's set-up (it depends on the point's load, and is made per point; a thread's points reuse their record buffers and FFT plans)",
                1e6 * setup,
                1e3 * case
            ),
        );
    }

    // 4. sweeps on 2 threads against 1, bit for bit
    let pool = |k: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .expect("a thread pool")
    };
    let config = StudyConfig::builder()
        .duration_s(0.25)
        .settle_s(0.1)
        .build()?;
    let wheel = RigidWheel::default();
    let track = presets::standard_track_fit();
    let study = RoughnessStudy::new(&wheel, &track, presets::hertz(), Rk4::default(), config);
    let speed = 120.0 / 3.6;
    let mut cases = Vec::new();
    for case in PaperRoughness::ALL {
        for load in presets::PAPER_LOADS_N {
            cases.push(StudyCase::new(case.spectrum(speed)?, load, speed)?);
        }
    }
    let (one, two) = (pool(1), pool(2));
    let serial = one.install(|| study.sweep(&cases))?;
    let parallel = two.install(|| study.sweep(&cases))?;
    assert!(
        serial == parallel,
        "the study differs between 1 and 2 threads"
    );
    let (t1, t2, spread) = speedup(
        15,
        || {
            let _ = one.install(|| study.sweep(&cases));
        },
        || {
            let _ = two.install(|| study.sweep(&cases));
        },
    );
    row(
        "Fig. 4 study (28 cases, 0.25 s each): 1 thread / 2 threads",
        t1 / t2,
        "≥ 1.85",
        spread,
    );
    // the same study with 32 seeds per point, on 2 threads
    let seeded = StudyConfig::builder()
        .duration_s(0.25)
        .settle_s(0.1)
        .seeds(32)
        .build()?;
    let study32 = RoughnessStudy::new(&wheel, &track, presets::hertz(), Rk4::default(), seeded);
    let t32 = fastest(2, || {
        let _ = two.install(|| study32.sweep(&cases));
    });
    row(
        "Fig. 4 study on 2 threads: 32 seeds per point / 1 seed",
        t32 / t2,
        "≤ 8",
        format!(
            "{t32:.2} s vs {t2:.3} s{}: each seed is a run of its own (its own realisation of \
             the roughness, stepped sample by sample), so 32 seeds are 32 times the stepping of \
             one; what the seeds share (the track's fit, the set-up, FFT plans and buffers per \
             thread: the set-up is under 3 % of a run, rows above) cannot bring that to 8",
            if t32 / t2 <= 8.0 { "" } else { "; not met" }
        ),
    );

    let scenario = r#"{
      "wheel": { "mass_spring": { "mass_kg": 600, "stiffness_n_per_m": 1e10, "contact_mass_kg": 3 } },
      "track": "standard_fit",
      "contact": { "hertz": { "geometry": { "wheel_rolling_radius_m": 0.46, "rail_transverse_radius_m": 0.3 } } },
      "excitation": { "flat": { "flat": { "depth_m": 2e-3, "wheel_radius_m": 0.46 } } },
      "settings": { "preload_n": 1e5, "sample_rate_hz": 102400, "duration_s": 0.1, "settle_s": 0.02 },
      "speed_m_per_s": 10.0
    }"#;
    let sweep_json = format!(
        r#"{{"scenario": {scenario}, "speeds_m_per_s": [2.8, 5.6, 8.3, 11.1, 13.9, 16.7, 19.4, 22.2, 25.0, 27.8, 30.6, 33.3]}}"#
    );
    let sweep: Sweep = wheelrail::scenario::from_json_str(&sweep_json)?;
    let all: Vec<usize> = (0..sweep.len()).collect();
    let s1 = one.install(|| sweep.run_observed(&all, &Quiet))?;
    let s2 = two.install(|| sweep.run_observed(&all, &Quiet))?;
    assert!(s1 == s2, "the flat sweep differs between 1 and 2 threads");
    let (t1, t2, spread) = speedup(
        15,
        || {
            let _ = one.install(|| sweep.run_observed(&all, &Quiet));
        },
        || {
            let _ = two.install(|| sweep.run_observed(&all, &Quiet));
        },
    );
    row(
        "Fig. 9 flat speed sweep (12 speeds): 1 thread / 2 threads",
        t1 / t2,
        "≥ 1.85",
        spread,
    );

    costs_of_issue_27(&mut row)?;

    let mut page = String::new();
    let _ = writeln!(page, "# Performance\n");
    let _ = writeln!(
        page,
        "Measured by `cargo run --release --features parallel,serde --example performance`, which \
         rewrites this page (each time is the fastest of repeated wall-clock runs, the two sides of \
         a ratio taken alternately; the criterion benches in `benches/` measure the same \
         quantities with confidence intervals). Machine: {}.\n",
        machine()
    );
    let _ = writeln!(page, "| ratio | value | target | notes |");
    let _ = writeln!(page, "|---|---|---|---|");
    for (a, b, c, d) in &rows {
        let _ = writeln!(page, "| {a} | {b} | {c} | {d} |");
    }
    let _ = writeln!(
        page,
        "\nA target that the value misses is open work (see the CHANGELOG); numbers taken on a \
         machine that was busy at the time are noisy, the sweep ratios most of all."
    );
    let _ = writeln!(
        page,
        "\n## Time to answer\n\nWall time of one run on this machine, in this process (the \
         examples as processes of their own), on a pool of 1 and of 2 threads: what a study \
         costs before it is started. A process's first run also fits the standard track once \
         (the preset's fit, a fraction of a second), not counted here.\n"
    );
    let _ = writeln!(page, "| run | 1 thread, s | 2 threads, s | notes |");
    let _ = writeln!(page, "|---|---|---|---|");
    for (what, t1, t2, note) in time_to_answer()? {
        let cell = |t: f64| {
            if t.is_finite() {
                format!("{t:.3}")
            } else {
                "—".into()
            }
        };
        println!("{what:70} {:>9} {:>9}  {note}", cell(t1), cell(t2));
        let _ = writeln!(page, "| {what} | {} | {} | {note} |", cell(t1), cell(t2));
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/performance.md");
    std::fs::write(&path, page).expect("cannot write docs/performance.md");
    println!("wrote {}", path.display());
    Ok(())
}
