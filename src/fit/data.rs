//! The sampled target of a fit, normalised.

use super::FitOptions;
use crate::error::{Error, Result};
use crate::observe::{self, Observer, Progress, Stage};
use crate::system::Receptance;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Weighted samples `(s'_k, h_k, w_k)` in the normalised variable `s' = iω/ω_n`, with `h_k` the
/// target divided by `h_ref`; and the grid on which passivity is penalised.
#[derive(Debug, Clone)]
pub(crate) struct Data {
    pub omega_n: f64,
    pub h_ref: f64,
    pub s: Vec<Complex64>,
    pub h: Vec<Complex64>,
    pub w: Vec<f64>,
    /// Number of in-band samples (the first ones).
    pub n_band: usize,
    /// `(s', |h|)` of the passivity grid.
    pub grid: Vec<(Complex64, f64)>,
}

fn log_spaced(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| {
        if n == 1 {
            lo
        } else {
            lo * (hi / lo).powf(i as f64 / (n - 1) as f64)
        }
    })
}

/// Lets `observer` cancel between samples of a slow target (e.g. a discretely supported track,
/// milliseconds per frequency): a report every [`SAMPLES_PER_REPORT`] samples.
/// The report counts the samples of the current sweep (`i` of `n`).
pub(crate) fn poll<O: Observer + ?Sized>(observer: &mut O, i: usize, n: usize) -> Result<()> {
    if i.is_multiple_of(SAMPLES_PER_REPORT) {
        let p = Progress::new(Stage::Fitting, i as u64, n as u64, None);
        observe::check(observer, "fit (sampling the target)", p)?;
    }
    Ok(())
}

/// Target samples between two observer reports.
const SAMPLES_PER_REPORT: usize = 16;

fn sample<R: Receptance + ?Sized>(target: &R, f_hz: f64) -> Result<Complex64> {
    let h = target.receptance_hz(f_hz);
    if !(h.re.is_finite() && h.im.is_finite()) || h.norm() == 0.0 {
        return Err(Error::input(
            "target",
            format!("its receptance is {h} at {f_hz:e} Hz; it must be finite and non-zero"),
        ));
    }
    Ok(h)
}

impl Data {
    pub fn new<R: Receptance + ?Sized, O: Observer + ?Sized>(
        target: &R,
        o: &FitOptions,
        observer: &mut O,
    ) -> Result<Self> {
        let (lo, hi) = (o.low_hz, o.high_hz);
        let omega_n = 2.0 * PI * (lo * hi).sqrt();
        let h0 = sample(target, 0.0).map_err(|_| {
            Error::input(
                "target",
                "has no finite, non-zero static receptance (a track fit needs one)",
            )
        })?;
        let h_ref = h0.norm();
        if !(1e-20..=crate::limits::RECEPTANCE_SCALE_M_PER_N).contains(&h_ref) {
            return Err(Error::input(
                "target",
                format!(
                    "has a static receptance of {h_ref:e} m/N, outside the [1e-20, {:e}] m/N a fit works in",
                    crate::limits::RECEPTANCE_SCALE_M_PER_N
                ),
            ));
        }
        let mut freqs: Vec<(f64, f64)> = log_spaced(lo, hi, o.band_points)
            .map(|f| (f, 1.0))
            .collect();
        let n_band = freqs.len();
        let below = lo / o.below_factor;
        let above = hi * o.above_factor;
        if o.out_of_band_points > 0 {
            let n = o.out_of_band_points;
            // strictly outside the band
            freqs.extend(
                log_spaced(below, lo, n + 1)
                    .take(n)
                    .map(|f| (f, o.below_band_weight)),
            );
            freqs.extend(
                log_spaced(hi, above, n + 1)
                    .skip(1)
                    .map(|f| (f, o.above_band_weight)),
            );
        }
        let mut s = Vec::with_capacity(freqs.len() + 1);
        let mut h = Vec::with_capacity(freqs.len() + 1);
        let mut w = Vec::with_capacity(freqs.len() + 1);
        let n_freqs = freqs.len();
        for (i, (f, wt)) in freqs.into_iter().enumerate() {
            poll(observer, i, n_freqs)?;
            s.push(Complex64::new(0.0, 2.0 * PI * f / omega_n));
            h.push(sample(target, f)? / h_ref);
            w.push(wt);
        }
        // the static receptance, as a real magnitude: a hysteretic target has a complex α(0),
        // which no real rational function can match; its magnitude is the static stiffness
        s.push(Complex64::new(0.0, 0.0));
        h.push(Complex64::new(1.0, 0.0));
        w.push(o.static_weight);
        let grid = log_spaced(below / 10.0, above * 10.0, 240)
            .enumerate()
            .map(|(i, f)| {
                poll(observer, i, 240)?;
                Ok((
                    Complex64::new(0.0, 2.0 * PI * f / omega_n),
                    sample(target, f)?.norm() / h_ref,
                ))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            omega_n,
            h_ref,
            s,
            h,
            w,
            n_band,
            grid,
        })
    }

    /// Adds passivity-grid points log-spaced over `(lo, hi)` Hz.
    pub fn refine_grid<R: Receptance + ?Sized>(&mut self, target: &R, lo: f64, hi: f64) {
        let lo = lo.max(1e-3);
        let hi = if hi.is_finite() {
            hi.max(lo * 1.01)
        } else {
            lo * 100.0
        };
        for f in log_spaced(lo, hi, 24) {
            let h = target.receptance_hz(f);
            if h.re.is_finite() && h.im.is_finite() && h.norm() > 0.0 {
                self.grid.push((
                    Complex64::new(0.0, 2.0 * PI * f / self.omega_n),
                    h.norm() / self.h_ref,
                ));
            }
        }
    }
}
