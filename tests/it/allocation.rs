//! The run loop allocates nothing per step and a streaming run needs memory independent of its
//! length: the allocations of a run with the streaming band recorder are counted (this test
//! binary's global allocator counts the calls and live bytes of the test's own thread) and must
//! not grow with the record length, for every integrator.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use wheelrail::excitation::Sinusoid;
use wheelrail::integrate::{DormandPrince, Exponential, Rk4};
use wheelrail::observe::Quiet;
use wheelrail::solver::{BandRecorder, InteractionSolver, RunSettings};
use wheelrail::spectrum::BandSet;
use wheelrail::wheel::MassSpringWheel;
use wheelrail::{config::AnyIntegrator, presets};

struct Counting;

thread_local! {
    static CALLS: Cell<u64> = const { Cell::new(0) };
    static LIVE: Cell<i64> = const { Cell::new(0) };
    static PEAK: Cell<i64> = const { Cell::new(0) };
    static BYTES: Cell<u64> = const { Cell::new(0) };
}

fn note(bytes: i64, call: bool) {
    if bytes > 0 {
        let _ = BYTES.try_with(|b| b.set(b.get() + bytes as u64));
    }
    // `try_with`: the thread-locals may be gone while a thread shuts down
    let _ = CALLS.try_with(|c| {
        if call {
            c.set(c.get() + 1)
        }
    });
    let _ = LIVE.try_with(|l| {
        let v = l.get() + bytes;
        l.set(v);
        let _ = PEAK.try_with(|p| p.set(p.get().max(v)));
    });
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size() as i64, true);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        note(-(layout.size() as i64), false);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size as i64 - layout.size() as i64, true);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// (allocation calls, peak live bytes above the start) of `f`.
fn measure(f: impl FnOnce()) -> (u64, i64) {
    let (c0, l0) = (CALLS.with(Cell::get), LIVE.with(Cell::get));
    PEAK.with(|p| p.set(l0));
    f();
    (CALLS.with(Cell::get) - c0, PEAK.with(Cell::get) - l0)
}

/// Bytes allocated by `f` in all (freed or not).
fn allocated_bytes(f: impl FnOnce()) -> u64 {
    let b0 = BYTES.with(Cell::get);
    f();
    BYTES.with(Cell::get) - b0
}

/// A serial study sweep's points reuse the first point's record-length buffers (the roughness
/// history, the force records, the FFT plans and buffers of the spectra): each further point
/// allocates less than one record of its length.
#[test]
fn study_points_reuse_their_buffers() {
    use wheelrail::integrate::Rk4;
    use wheelrail::roughness::PaperRoughness;
    use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
    use wheelrail::wheel::RigidWheel;
    let config = StudyConfig::builder()
        .duration_s(0.5)
        .settle_s(0.1)
        .build()
        .unwrap();
    let record_bytes = (8 * config.samples()) as u64;
    let study = RoughnessStudy::new(
        RigidWheel::default(),
        presets::standard_track_fit(),
        presets::hertz(),
        Rk4::default(),
        config,
    );
    let v = 100.0 / 3.6;
    let case = StudyCase::new(PaperRoughness::Corrugated.spectrum(v).unwrap(), 1e5, v).unwrap();
    // the preset fit is made once per process: not part of what is counted
    let _ = study.sweep_serial(std::slice::from_ref(&case)).unwrap();
    let one = allocated_bytes(|| {
        study.sweep_serial(std::slice::from_ref(&case)).unwrap();
    });
    let five = allocated_bytes(|| {
        study.sweep_serial(&vec![case.clone(); 5]).unwrap();
    });
    // the first point allocates its buffers: several records' worth
    assert!(one > 4 * record_bytes, "{one} B for one point");
    let further = (five - one) / 4;
    assert!(
        further < record_bytes,
        "each further point allocates {further} B, a record is {record_bytes} B (one point: {one} B)"
    );
}

#[test]
fn streaming_runs_allocate_nothing_per_step() {
    let exc = Sinusoid::new(5e-6, 800.0).unwrap();
    let bands = BandSet::rolling_noise();
    for integrator in [
        AnyIntegrator::from(Rk4::default()),
        AnyIntegrator::from(DormandPrince::default()),
        AnyIntegrator::from(Exponential::default()),
    ] {
        let solver = InteractionSolver::new(
            MassSpringWheel::default(),
            presets::standard_track_fit(),
            presets::hertz(),
            integrator,
        );
        let run = |seconds: f64| {
            let st = RunSettings::builder()
                .preload_n(1e5)
                .sample_rate_hz(20_480.0)
                .duration_s(seconds)
                .settle_s(0.1)
                .build()
                .unwrap();
            measure(|| {
                let out = solver
                    .run_with(
                        &exc,
                        &st,
                        BandRecorder::new(bands, 8192).unwrap(),
                        &mut Quiet,
                    )
                    .unwrap();
                assert!(out.summary().peak_force_n() > 1e5);
            })
        };
        // records of 0.4 s and 4 s (whole segments of 8192 samples at 20.48 kHz)
        let (short, long) = (run(0.4), run(4.0));
        // the counter counts: setting a run up allocates (plans, workspaces, the transform)
        assert!(short.0 > 0 && short.1 > 0, "{short:?}");
        assert_eq!(
            short.0, long.0,
            "{integrator:?}: {} allocations for 0.4 s, {} for 4 s",
            short.0, long.0
        );
        assert_eq!(
            short.1, long.1,
            "{integrator:?}: peak memory grows with the record"
        );
    }
}
