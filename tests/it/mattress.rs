//! The 2-D mattress as a time-domain contact: it reproduces the point Hertz law on smooth
//! surfaces, and its frequency-domain filter (the uniform patch average, `sinc(ka)`) for small
//! roughness.

use crate::common::settled;
use std::f64::consts::PI;
use wheelrail::contact::{ContactLaw, Mattress, MattressContact};
use wheelrail::excitation::{ProfileAtSpeed, SampledProfile, Sinusoid, Smooth};
use wheelrail::integrate::Rk4;
use wheelrail::presets;
use wheelrail::solver::InteractionSolver;
use wheelrail::wheel::MassSpringWheel;

const W: f64 = 100e3;

/// A sinusoidal profile `amp cos(2π x/λ)` over `0 … length` at spacing `dx`.
fn cosine_profile(amp: f64, lambda: f64, length: f64, dx: f64) -> SampledProfile {
    let n = (length / dx) as usize + 1;
    let s = (0..n)
        .map(|i| amp * (2.0 * PI * i as f64 * dx / lambda).cos())
        .collect();
    SampledProfile::new(0.0, dx, s).unwrap()
}

/// The force amplitude of the steady part of a record at frequency `f`, by projection.
fn amplitude(force: &[f64], fs: f64, f: f64) -> f64 {
    let n = force.len();
    let mean = force.iter().sum::<f64>() / n as f64;
    let (mut c, mut s) = (0.0, 0.0);
    for (i, x) in force.iter().enumerate() {
        let ph = 2.0 * PI * f * i as f64 / fs;
        c += (x - mean) * ph.cos();
        s += (x - mean) * ph.sin();
    }
    2.0 * (c * c + s * s).sqrt() / n as f64
}

fn solver<C: ContactLaw>(
    c: C,
) -> InteractionSolver<MassSpringWheel, wheelrail::track::RationalTrack, C, Rk4> {
    InteractionSolver::new(
        MassSpringWheel::default(),
        presets::standard_track_fit(),
        c,
        Rk4::default(),
    )
}

/// Smooth surfaces, moving: a very long wavelength (10 m) seen by the point law and by the
/// mattress gives the same force to 1e-6 of the force.
#[test]
fn smooth_surfaces_give_the_point_hertz_law() {
    let hertz = presets::hertz();
    let m = Mattress::matched(&hertz, W).unwrap();
    let (v, lambda, amp) = (20.0, 10.0, 2e-5);
    let profile = cosine_profile(amp, lambda, 12.0, 1e-3);
    let st = settled(W, 20_000.0, 0.05, 0.02);
    let mattress =
        solver(MattressContact::new(m, ProfileAtSpeed::new(profile, v, 0.5).unwrap()).unwrap())
            .run(&Smooth, &st)
            .unwrap();
    // the point law sees r(t) = amp cos(2π (0.5 + v t)/λ)
    let phase = 2.0 * PI * 0.5 / lambda + PI / 2.0;
    let point_exc = Sinusoid::new(amp, v / lambda)
        .unwrap()
        .with_phase_rad(phase)
        .unwrap();
    let point = solver(hertz).run(&point_exc, &st).unwrap();
    let worst = mattress
        .force_n()
        .iter()
        .zip(point.force_n())
        .map(|(a, b)| (a - b).abs() / W)
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "largest difference {worst:e} of W");
}

/// Small roughness of a wavelength comparable with the patch: the mattress passes on
/// `sinc(ka)` of it (a = the Hertz semi-axis at the load), the frequency-domain mattress filter.
#[test]
fn small_roughness_is_filtered_by_the_patch_average() {
    let hertz = presets::hertz();
    let m = Mattress::matched(&hertz, W)
        .unwrap()
        .with_cell_m(2e-5)
        .unwrap();
    let a = m.semi_length_m(hertz.static_compression(W).unwrap());
    let (v, amp) = (20.0, 1e-8);
    for lambda in [0.05, 0.02, 0.012] {
        let f = v / lambda;
        let k = 2.0 * PI / lambda;
        let sinc = (k * a).sin() / (k * a);
        let fs = 40.0 * f;
        let st = settled(W, fs, 40.0 / f, 0.03);
        let profile = cosine_profile(amp, lambda, v * (0.03 + 40.0 / f) + 0.2, lambda / 200.0);
        let mattress = solver(
            MattressContact::new(m, ProfileAtSpeed::new(profile, v, 0.05).unwrap()).unwrap(),
        )
        .run(&Smooth, &st)
        .unwrap();
        let point = solver(hertz)
            .run(&Sinusoid::new(amp * sinc.abs(), f).unwrap(), &st)
            .unwrap();
        let (am, ap) = (
            amplitude(mattress.force_n(), fs, f),
            amplitude(point.force_n(), fs, f),
        );
        assert!(
            (am / ap - 1.0).abs() < 0.02,
            "λ {lambda}: mattress {am} vs point × sinc {ap}"
        );
    }
}

/// The mattress carries its own profile: a non-zero excitation is refused.
#[test]
fn the_mattress_refuses_a_second_roughness() {
    let hertz = presets::hertz();
    let m = Mattress::matched(&hertz, W).unwrap();
    let c = MattressContact::new(
        m,
        ProfileAtSpeed::new(cosine_profile(1e-6, 0.05, 1.0, 1e-4), 20.0, 0.0).unwrap(),
    )
    .unwrap();
    let st = settled(W, 20_000.0, 0.01, 0.0);
    let e = solver(c)
        .run(&Sinusoid::new(1e-6, 400.0).unwrap(), &st)
        .unwrap_err();
    assert!(e.to_string().contains("Smooth"), "{e}");
}
