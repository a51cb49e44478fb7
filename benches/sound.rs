//! Cost of the sound chain: contact filters, the mattress contact (per evaluation and per run
//! against the point Hertz law on the same flat), the rolling-noise and hybrid sound powers.
#[path = "common/flat_case.rs"]
mod flat_case;

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
use wheelrail::contact::ContactLaw;
use wheelrail::excitation::Smooth;
use wheelrail::observe::Quiet;
use wheelrail::presets;
use wheelrail::radiation::{NoiseModel, Radiation};
use wheelrail::roughness::PaperRoughness;
use wheelrail::spectrum::BandSet;
use wheelrail::track::TimoshenkoTrack;

fn bench(c: &mut Criterion) {
    let w = 100e3;
    let hertz = presets::hertz();
    let analytical = AnalyticalFilter::from_patch(&hertz.contact_patch(w).unwrap(), 2.0).unwrap();
    let cnossos = CnossosFilter::new(0.92, w).unwrap();
    c.bench_function("analytical filter (α = 2), one band at 5 mm", |b| {
        b.iter(|| analytical.band_attenuation_db(black_box(5e-3)))
    });
    c.bench_function("CNOSSOS filter, one band", |b| {
        b.iter(|| cnossos.band_attenuation_db(black_box(5e-3)))
    });

    // a 2 mm new flat at 30 km/h, one wheel revolution at 40.96 kHz (the examples' settings)
    let case = flat_case::FlatCase::new().unwrap();
    let v = 30.0 / 3.6;
    let (exc, settings) = (&case.excitation, &case.settings);
    let d0 = hertz.static_compression(w).unwrap();
    c.bench_function("mattress force_at, 100 kN patch, 0.1 mm cells", |b| {
        b.iter(|| {
            case.mattress
                .contact()
                .force_at(black_box(d0), black_box(0.03))
        })
    });
    let (point, matt) = (&case.point, &case.mattress);
    let mut g = c.benchmark_group("2 mm flat, 30 km/h, one revolution at 40.96 kHz");
    g.sample_size(10);
    g.bench_function("point Hertz", |b| {
        b.iter(|| point.run(black_box(exc), settings).unwrap())
    });
    g.bench_function("mattress contact", |b| {
        b.iter(|| matt.run(black_box(&Smooth), settings).unwrap())
    });
    // a corrugation everywhere: the profile is nowhere constant under the patch
    let (rough_exc, rough) = case.corrugated().unwrap();
    g.bench_function("point Hertz, 0.1 µm corrugation everywhere", |b| {
        b.iter(|| point.run(black_box(&rough_exc), settings).unwrap())
    });
    g.bench_function("mattress contact, 0.1 µm corrugation everywhere", |b| {
        b.iter(|| rough.run(black_box(&Smooth), settings).unwrap())
    });
    let (wheel, track) = (presets::modal_wheel(), TimoshenkoTrack::standard());
    let model = NoiseModel::new(&wheel, &track, &hertz, w, Radiation::reference()).unwrap();
    g.bench_function(
        "hybrid::impact_noise (run + equivalent roughness + radiation)",
        |b| {
            b.iter(|| {
                wheelrail::hybrid::impact_noise(
                    point,
                    black_box(exc),
                    settings,
                    &model,
                    v,
                    BandSet::new(50.0, 10_000.0).unwrap(),
                    &mut Quiet,
                )
                .unwrap()
            })
        },
    );
    g.finish();
    let rough = PaperRoughness::Moderate.spectrum(v).unwrap();
    c.bench_function("rolling noise, moderate roughness, 21 bands", |b| {
        b.iter(|| {
            model
                .rolling_noise(black_box(&rough), v, BandSet::rolling_noise())
                .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
