//! A hand-specialised RK4 loop of the crate's reference model (rigid 600 kg wheel, the preset
//! order-4 rational track in its scaled companion form, Hertz, a 10 µm sinusoid at 800 Hz):
//! fixed arrays, everything inlined, three `sin()` per step. The yardstick the generic solver
//! is measured against (`benches/solver.rs`, `examples/performance.rs`).
#![allow(dead_code, clippy::needless_range_loop)]

use wheelrail::presets;

/// The model's numbers.
pub struct HandModel {
    w0: f64,
    a: [f64; 4],
    c: [f64; 4],
    c_h: f64,
    preload_n: f64,
    mass_kg: f64,
    /// Roughness amplitude, m.
    pub amplitude_m: f64,
    /// Roughness frequency, rad/s.
    pub omega_rad_per_s: f64,
}

impl HandModel {
    /// The reference model under `preload_n`.
    pub fn standard(preload_n: f64) -> Self {
        let track = presets::standard_track_fit();
        let w0 = track.rational().time_scale_rad_per_s();
        let n = track.order();
        assert_eq!(n, 4, "the hand loop is written for an order-4 track");
        let den = track.rational().denominator();
        let num = track.rational().numerator();
        let a = [0, 1, 2, 3].map(|i| den[i] / w0.powi(i as i32 + 1));
        let c = [0, 1, 2, 3].map(|j| num[n - 1 - j] / w0.powi((n - j) as i32));
        Self {
            w0,
            a,
            c,
            c_h: presets::hertz().hertz_constant(),
            preload_n,
            mass_kg: 600.0,
            amplitude_m: 10e-6,
            omega_rad_per_s: 2.0 * std::f64::consts::PI * 800.0,
        }
    }

    /// `(w0, a1, a2, a3, a4, c1, c2, c3, c4, C_H, W, m)`.
    #[allow(clippy::type_complexity)]
    pub fn parameters(&self) -> (f64, f64, f64, f64, f64, f64, f64, f64, f64, f64, f64, f64) {
        let (a, c) = (self.a, self.c);
        (
            self.w0,
            a[0],
            a[1],
            a[2],
            a[3],
            c[0],
            c[1],
            c[2],
            c[3],
            self.c_h,
            self.preload_n,
            self.mass_kg,
        )
    }

    /// The static equilibrium.
    pub fn initial_state(&self) -> [f64; 6] {
        let d0 = (self.preload_n / self.c_h).powf(2.0 / 3.0);
        let z0 = self.preload_n / self.a[3];
        // the rail under the contact is `c · z` = c[0] z0 at rest
        [z0, 0.0, 0.0, 0.0, self.c[0] * z0 + d0, 0.0]
    }

    #[inline(always)]
    fn f(&self, y: &[f64; 6], r: f64) -> [f64; 6] {
        let (w0, a, c) = (self.w0, self.a, self.c);
        let xr = c[0] * y[0] + c[1] * y[1] + c[2] * y[2] + c[3] * y[3];
        let d = (y[4] - r) - xr;
        let force = if d > 0.0 {
            self.c_h * d * d.sqrt()
        } else {
            0.0
        };
        [
            w0 * y[1],
            w0 * y[2],
            w0 * y[3],
            // the force, the step's last value, enters last (as in the library)
            w0 * (force - (a[3] * y[0] + a[2] * y[1] + a[1] * y[2] + a[0] * y[3])),
            y[5],
            (self.preload_n - force) / self.mass_kg,
        ]
    }

    /// The excitation at the start, middle and end of the step from `t`.
    #[inline(always)]
    fn excitation(&self, t: f64, h: f64) -> (f64, f64, f64) {
        let (amp, om) = (self.amplitude_m, self.omega_rad_per_s);
        (
            amp * (om * t).sin(),
            amp * (om * (t + 0.5 * h)).sin(),
            amp * (om * (t + h)).sin(),
        )
    }

    /// One RK4 step of length `h` with the excitation `(r0, rm, r1)` at its start, middle and end.
    #[inline(always)]
    fn step(&self, y: &mut [f64; 6], h: f64, (r0, rm, r1): (f64, f64, f64)) {
        let k1 = self.f(y, r0);
        let mut tmp = [0.0; 6];
        for j in 0..6 {
            tmp[j] = y[j] + 0.5 * h * k1[j];
        }
        let k2 = self.f(&tmp, rm);
        for j in 0..6 {
            tmp[j] = y[j] + 0.5 * h * k2[j];
        }
        let k3 = self.f(&tmp, rm);
        for j in 0..6 {
            tmp[j] = y[j] + h * k3[j];
        }
        let k4 = self.f(&tmp, r1);
        for j in 0..6 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * (k2[j] + k3[j]) + k4[j]);
        }
    }

    /// `n` RK4 steps at `fs`; returns the largest wheel displacement (so that nothing is
    /// optimised away).
    pub fn run(&self, n: u64, fs: f64) -> f64 {
        let h = 1.0 / fs;
        let mut y = self.initial_state();
        let mut peak = 0.0f64;
        for i in 0..n {
            self.step(&mut y, h, self.excitation(i as f64 * h, h));
            peak = peak.max(y[4]);
        }
        peak
    }

    /// [`HandModel::run`] that also evaluates the contact force at every sample and keeps its
    /// peak and minimum (what the library's `PeakRecorder` keeps); returns `(peak, min)` force.
    pub fn run_recording(&self, n: u64, fs: f64) -> (f64, f64) {
        let h = 1.0 / fs;
        let (c, c_h) = (self.c, self.c_h);
        let mut y = self.initial_state();
        let (mut peak, mut min) = (f64::NEG_INFINITY, f64::INFINITY);
        for i in 0..n {
            let r = self.excitation(i as f64 * h, h);
            let d = (y[4] - r.0) - (c[0] * y[0] + c[1] * y[1] + c[2] * y[2] + c[3] * y[3]);
            let force = if d > 0.0 { c_h * d * d.sqrt() } else { 0.0 };
            peak = peak.max(force);
            min = min.min(force);
            self.step(&mut y, h, r);
        }
        (peak, min)
    }
}
