//! Cost of the rational track fit and of the receptance evaluations.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wheelrail::fit::FitOptions;
use wheelrail::system::Receptance;
use wheelrail::track::{RationalTrack, TimoshenkoTrack};

fn bench(c: &mut Criterion) {
    let t = TimoshenkoTrack::standard();
    let mut g = c.benchmark_group("rational fit of the standard track, 50-5000 Hz");
    g.sample_size(10);
    for order in [4, 8] {
        let o = FitOptions::builder().order(order).build().unwrap();
        g.bench_function(format!("order {order}"), |b| {
            b.iter(|| RationalTrack::fit(black_box(&t), &o).unwrap())
        });
    }
    g.finish();
    // the discrete track's Floquet receptance is milliseconds a frequency: the fit's cost
    let mut g = c.benchmark_group("rational fit of the standard discrete track at mid-span");
    g.sample_size(10);
    let point = wheelrail::track::DiscreteTrack::standard().at(0.3).unwrap();
    let o6 = FitOptions::builder().order(6).build().unwrap();
    g.bench_function("order 6", |b| {
        b.iter(|| RationalTrack::fit(black_box(&point), &o6).unwrap())
    });
    g.finish();
    // the geometric filter: a 1 m profile at 0.1 mm (10 001 points) with a 2 mm flat and roughness
    let flat = wheelrail::defect::WheelFlat::builder().build().unwrap();
    let p = wheelrail::defect::Profile::sample(-0.5, 0.5, 1e-4, |x| {
        flat.profile_m(x) + 1e-5 * (x * 300.0).sin()
    })
    .unwrap();
    c.bench_function("geometric filter, 1 m at 0.1 mm", |b| {
        b.iter(|| wheelrail::defect::geometric_filter(black_box(&p), 0.46).unwrap())
    });
    c.bench_function("Timoshenko receptance", |b| {
        b.iter(|| t.receptance_hz(black_box(1000.0)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
