#![allow(clippy::needless_range_loop)]
//! Cost of one RK4 step of the non-linear model (standard order-4 track + Hertz) at 102.4 kHz
//! with the rigid, mass–spring and 12-mode wheels. Reported per output sample: divide by the
//! substep count printed for the stiffer wheels.
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

#[path = "common/hand_loop.rs"]
mod hand_loop;
use std::hint::black_box;
use wheelrail::defect::{Passage, WheelFlat};
use wheelrail::excitation::Sinusoid;
use wheelrail::integrate::{Exponential, Rk4};
use wheelrail::observe::Quiet;
use wheelrail::presets;
use wheelrail::roughness::{PaperRoughness, Synthesis};
use wheelrail::solver::{BandRecorder, FullRecorder, InteractionSolver, PeakRecorder, RunSettings};
use wheelrail::spectrum::BandSet;

fn settings() -> RunSettings {
    RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(FS)
        .duration_s(N as f64 / FS)
        .build()
        .unwrap()
}
use wheelrail::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelModel};

const FS: f64 = 102_400.0;
const N: u64 = 102_400;

fn bench_wheel<W: WheelModel + Clone>(c: &mut Criterion, name: &str, wheel: W) {
    let solver = InteractionSolver::new(
        wheel,
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let settings = settings();
    let v = 100.0 / 3.6;
    let rough = PaperRoughness::Moderate
        .spectrum(v)
        .unwrap()
        .synthesize(
            &Synthesis::builder()
                .speed_m_per_s(v)
                .sample_rate_hz(FS)
                .samples(N as usize)
                .seed(1)
                .build()
                .unwrap(),
        )
        .unwrap();
    let sine = Sinusoid::new(10e-6, 800.0).unwrap();
    let rate = solver.coupled_max_rate(100e3).unwrap();
    let substeps = ((1.0 / FS) * rate / 0.5).ceil().max(1.0);
    eprintln!("{name}: {substeps} RK4 substep(s) per sample at {FS} Hz");
    let mut g = c.benchmark_group(format!("RK4 non-linear, {name} wheel, 1 s at 102.4 kHz"));
    g.throughput(Throughput::Elements(N));
    g.sample_size(10);
    g.bench_function("sinusoidal roughness", |b| {
        b.iter(|| solver.run(black_box(&sine), &settings).unwrap())
    });
    g.bench_function("synthesised roughness", |b| {
        b.iter(|| solver.run(black_box(&rough), &settings).unwrap())
    });
    g.finish();
    // what keeping every channel of every sample costs against keeping the peaks
    let mut g = c.benchmark_group(format!(
        "recorders, {name} wheel, sinusoid, 1 s at 102.4 kHz"
    ));
    g.throughput(Throughput::Elements(N));
    g.sample_size(10);
    g.bench_function("full recorder", |b| {
        b.iter(|| {
            solver
                .run_with(
                    black_box(&sine),
                    &settings,
                    FullRecorder::default(),
                    &mut Quiet,
                )
                .unwrap()
        })
    });
    g.bench_function("peak recorder", |b| {
        b.iter(|| {
            solver
                .run_with(
                    black_box(&sine),
                    &settings,
                    PeakRecorder::default(),
                    &mut Quiet,
                )
                .unwrap()
        })
    });
    g.finish();
}

/// The marginal cost of one RK4 step, without the per-sample recording: compare a run with one
/// substep per sample and one with five (the difference is four steps per sample).
fn bench_step(c: &mut Criterion) {
    let settings = settings();
    let sine = Sinusoid::new(10e-6, 800.0).unwrap();
    let mut g = c.benchmark_group("RK4 non-linear, rigid wheel, sinusoid: substeps per sample");
    g.throughput(Throughput::Elements(N));
    g.sample_size(20);
    for n in [1usize, 5] {
        let solver = InteractionSolver::new(
            RigidWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            Rk4::with_substeps(n).unwrap(),
        );
        g.bench_function(format!("{n}"), |b| {
            b.iter(|| solver.run(black_box(&sine), &settings).unwrap())
        });
    }
    g.finish();
}

/// A hand-specialised loop of the same model (fixed arrays, the track in the same scaled
/// companion form, three sin() per step), to see what the generic solver costs over it.
fn bench_hand_specialised(c: &mut Criterion) {
    let p = hand_loop::HandModel::standard(100e3);
    let (w0, a1, a2, a3, a4, c1, c2, c3, c4, c_h, w, m) = p.parameters();
    let (amp, om, h) = (p.amplitude_m, p.omega_rad_per_s, 1.0 / FS);
    let y0 = p.initial_state();
    let mut g = c.benchmark_group("hand-specialised RK4, rigid wheel, sinusoid, 1 s at 102.4 kHz");
    g.throughput(Throughput::Elements(N));
    g.sample_size(20);
    g.bench_function("fixed arrays", |b| b.iter(|| black_box(p.run(N, FS))));
    // the same loop with the state and stage vectors in heap slices of runtime length and the
    // right-hand side behind a non-inlined call: the generic solver's layout
    #[inline(never)]
    fn rhs(p: &[f64; 12], y: &[f64], r: f64, dy: &mut [f64]) {
        let (w0, a1, a2, a3, a4, c1, c2, c3, c4, c_h, w, m) = (
            p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], p[11],
        );
        let xr = c1 * y[0] + c2 * y[1] + c3 * y[2] + c4 * y[3];
        let d = (y[4] - r) - xr;
        let force = if d > 0.0 { c_h * d * d.sqrt() } else { 0.0 };
        dy[0] = w0 * y[1];
        dy[1] = w0 * y[2];
        dy[2] = w0 * y[3];
        dy[3] = w0 * (force - (a4 * y[0] + a3 * y[1] + a2 * y[2] + a1 * y[3]));
        dy[4] = y[5];
        dy[5] = (w - force) / m;
    }
    let params = [w0, a1, a2, a3, a4, c1, c2, c3, c4, c_h, w, m];
    g.bench_function("heap slices, non-inlined rhs", |b| {
        let n = black_box(6usize);
        let (mut y, mut k1, mut k2, mut k3, mut k4, mut tmp) = (
            y0.to_vec(),
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        );
        b.iter(|| {
            y.copy_from_slice(&y0);
            let mut peak = 0.0f64;
            for i in 0..N {
                let t = i as f64 * h;
                let (r0, rm, r1) = (
                    amp * (om * t).sin(),
                    amp * (om * (t + 0.5 * h)).sin(),
                    amp * (om * (t + h)).sin(),
                );
                rhs(&params, &y, r0, &mut k1);
                for j in 0..n {
                    tmp[j] = y[j] + 0.5 * h * k1[j];
                }
                rhs(&params, &tmp, rm, &mut k2);
                for j in 0..n {
                    tmp[j] = y[j] + 0.5 * h * k2[j];
                }
                rhs(&params, &tmp, rm, &mut k3);
                for j in 0..n {
                    tmp[j] = y[j] + h * k3[j];
                }
                rhs(&params, &tmp, r1, &mut k4);
                for j in 0..n {
                    y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
                }
                peak = peak.max(y[4]);
            }
            black_box(peak)
        })
    });
    g.finish();
}

/// The exponential integrator against RK4: the cost per output sample with every wheel at
/// 102.4 kHz, and the 2 mm flat at 30 km/h run at the rate each needs for its peak (RK4 at
/// 102.4 kHz, within 0.001 % of converged; the exponential at 6.4 kHz, within 0.5 %, as
/// `tests/exponential.rs` checks).
fn bench_exponential(c: &mut Criterion) {
    let settings = settings();
    let sine = Sinusoid::new(10e-6, 800.0).unwrap();
    let mut g = c.benchmark_group("exponential vs RK4, sinusoid, 1 s at 102.4 kHz");
    g.throughput(Throughput::Elements(N));
    g.sample_size(10);
    macro_rules! both {
        ($name:expr, $wheel:expr) => {
            let rk4 = InteractionSolver::new(
                $wheel,
                presets::standard_track_fit(),
                presets::hertz(),
                Rk4::default(),
            );
            let exp = InteractionSolver::new(
                $wheel,
                presets::standard_track_fit(),
                presets::hertz(),
                Exponential::default(),
            );
            g.bench_function(format!("{} wheel, RK4", $name), |b| {
                b.iter(|| rk4.run(black_box(&sine), &settings).unwrap())
            });
            g.bench_function(format!("{} wheel, exponential", $name), |b| {
                b.iter(|| exp.run(black_box(&sine), &settings).unwrap())
            });
        };
    }
    both!("rigid", RigidWheel::default());
    both!("mass-spring", MassSpringWheel::default());
    both!("12-mode", ModalWheel::synthetic_freight());
    g.finish();

    let v = 30.0 / 3.6;
    let flat = WheelFlat::builder().depth_m(2e-3).build().unwrap();
    let pass = Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.035)
        .duration_s(0.14)
        .spacing_m(2e-5)
        .build()
        .unwrap();
    let exc = flat.excitation(&pass).unwrap();
    let run_settings = |fs: f64| {
        RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(fs)
            .duration_s(0.1)
            .settle_s(0.02)
            .build()
            .unwrap()
    };
    let mut g = c.benchmark_group("2 mm flat at 30 km/h, 0.12 s");
    g.sample_size(10);
    let rk4 = InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let exp = InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Exponential::default(),
    );
    let (s_rk4, s_exp) = (run_settings(102_400.0), run_settings(6_400.0));
    g.bench_function("RK4 at 102.4 kHz", |b| {
        b.iter(|| rk4.run(black_box(&exc), &s_rk4).unwrap())
    });
    g.bench_function("exponential at 6.4 kHz", |b| {
        b.iter(|| exp.run(black_box(&exc), &s_exp).unwrap())
    });
    g.finish();
}

/// A 60 s run at 102.4 kHz whose band spectrum is accumulated on the fly (memory independent of
/// the length: `tests/allocation.rs`), with RK4 and the exponential integrator.
fn bench_streaming(c: &mut Criterion) {
    let fs = 102_400.0;
    let settings = RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(fs)
        .duration_s(60.0)
        .build()
        .unwrap();
    let sine = Sinusoid::new(10e-6, 800.0).unwrap();
    let mut g = c.benchmark_group("streaming band spectrum, 60 s at 102.4 kHz, rigid wheel");
    g.throughput(Throughput::Elements((60.0 * fs) as u64));
    g.sample_size(10);
    let rk4 = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
    );
    let exp = InteractionSolver::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Exponential::default(),
    );
    let recorder = || BandRecorder::new(BandSet::rolling_noise(), 1 << 16).unwrap();
    g.bench_function("RK4", |b| {
        b.iter(|| {
            rk4.run_with(black_box(&sine), &settings, recorder(), &mut Quiet)
                .unwrap()
        })
    });
    g.bench_function("exponential", |b| {
        b.iter(|| {
            exp.run_with(black_box(&sine), &settings, recorder(), &mut Quiet)
                .unwrap()
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    bench_wheel(c, "rigid", RigidWheel::default());
    bench_wheel(c, "mass-spring", MassSpringWheel::default());
    bench_wheel(c, "12-mode", ModalWheel::synthetic_freight());
    bench_step(c);
    bench_hand_specialised(c);
    bench_exponential(c);
    bench_streaming(c);
}

criterion_group!(benches, bench);
criterion_main!(benches);
