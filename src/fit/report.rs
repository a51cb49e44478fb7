//! The quality and the physical checks of a rational fit.

use super::FitOptions;
use crate::error::{Error, Result};
use crate::system::{FrequencyInterval, Rational, Receptance};
use std::f64::consts::PI;

/// How well a rational receptance matches its target, in the fit band and beyond it.
///
/// In-band figures use the band's log-spaced fit frequencies; the wide-range figures (peak
/// magnitude, largest normalised imaginary part) use 0 Hz and 400 log-spaced frequencies from the
/// lowest out-of-band sample to `above_factor` × the band top (10× by default). Passivity is
/// decided exactly for *all* frequencies ([`Rational::passivity`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FitReport {
    low_hz: f64,
    high_hz: f64,
    order: usize,
    rms_error_db: f64,
    max_error_db: f64,
    max_phase_error_deg: f64,
    passive: bool,
    passivity_violation: Option<FrequencyInterval>,
    max_normalised_imag: f64,
    peak_magnitude_m_per_n: f64,
    peak_frequency_hz: f64,
    target_peak_magnitude_m_per_n: f64,
    static_receptance_m_per_n: f64,
    target_static_receptance_m_per_n: f64,
    fastest_pole_hz: f64,
    slowest_pole_hz: f64,
    min_damping_ratio: f64,
    at_search_limit: bool,
}

impl FitReport {
    /// Compares `fit` with `target` on the frequencies of `options`.
    ///
    /// # Errors
    /// A target that is zero or not finite at one of the frequencies.
    pub fn evaluate<R: Receptance + ?Sized>(
        fit: &Rational,
        target: &R,
        options: &FitOptions,
    ) -> Result<Self> {
        Self::evaluate_observed(fit, target, options, &mut crate::observe::Quiet)
    }

    /// As [`FitReport::evaluate`], letting `observer` cancel between samples of the target.
    pub(crate) fn evaluate_observed<
        R: Receptance + ?Sized,
        O: crate::observe::Observer + ?Sized,
    >(
        fit: &Rational,
        target: &R,
        options: &FitOptions,
        observer: &mut O,
    ) -> Result<Self> {
        let (lo, hi) = (options.low_hz, options.high_hz);
        let n = options.band_points;
        let (mut max_db, mut sum_sq, mut max_ph) = (0.0f64, 0.0, 0.0f64);
        for i in 0..n {
            super::data::poll(observer, i, n)?;
            let f = lo * (hi / lo).powf(i as f64 / (n - 1).max(1) as f64);
            let h = target_at(target, f)?;
            let ratio = fit.receptance_hz(f) / h;
            let db = 20.0 * ratio.norm().log10();
            max_db = max_db.max(db.abs());
            sum_sq += db * db;
            max_ph = max_ph.max(ratio.arg().to_degrees().abs());
        }
        let (wide_lo, wide_hi) = (lo / options.below_factor, hi * options.above_factor);
        let mut peak = (0.0f64, 0.0f64);
        let mut target_peak = 0.0f64;
        let mut max_im = f64::NEG_INFINITY;
        for i in 0..=400 {
            super::data::poll(observer, i, 401)?;
            let f = if i == 0 {
                0.0
            } else {
                wide_lo * (wide_hi / wide_lo).powf((i - 1) as f64 / 399.0)
            };
            let g = fit.receptance_hz(f);
            if g.norm() > peak.0 {
                peak = (g.norm(), f);
            }
            target_peak = target_peak.max(target_at(target, f)?.norm());
            if f > 0.0 {
                max_im = max_im.max(g.im / g.norm());
            }
        }
        let passivity = fit.passivity();
        let poles = fit.poles();
        let hz = |w: f64| w / (2.0 * PI);
        let min_zeta = poles
            .iter()
            .filter(|p| p.im.abs() > 1e-12 * p.norm())
            .map(|p| -p.re / p.norm())
            .fold(1.0, f64::min);
        let report = Self {
            low_hz: lo,
            high_hz: hi,
            order: fit.order(),
            rms_error_db: (sum_sq / n as f64).sqrt(),
            max_error_db: max_db,
            max_phase_error_deg: max_ph,
            passive: passivity.is_passive(),
            passivity_violation: passivity.violation(),
            max_normalised_imag: max_im,
            peak_magnitude_m_per_n: peak.0,
            peak_frequency_hz: peak.1,
            target_peak_magnitude_m_per_n: target_peak,
            static_receptance_m_per_n: fit.static_receptance_m_per_n(),
            target_static_receptance_m_per_n: target_at(target, 0.0)?.norm(),
            fastest_pole_hz: hz(poles.iter().map(|p| p.norm()).fold(0.0, f64::max)),
            slowest_pole_hz: hz(poles.iter().map(|p| p.norm()).fold(f64::INFINITY, f64::min)),
            min_damping_ratio: min_zeta,
            at_search_limit: false,
        };
        report.check_finite()?;
        Ok(report)
    }

    /// Every figure of the report must be finite (a target at the edge of what a fit can
    /// represent could make a dB error or a peak overflow).
    fn check_finite(&self) -> Result<()> {
        let figures = [
            ("rms_error_db", self.rms_error_db),
            ("max_error_db", self.max_error_db),
            ("max_phase_error_deg", self.max_phase_error_deg),
            ("max_normalised_imag", self.max_normalised_imag),
            ("peak_magnitude_m_per_n", self.peak_magnitude_m_per_n),
            ("peak_frequency_hz", self.peak_frequency_hz),
            (
                "target_peak_magnitude_m_per_n",
                self.target_peak_magnitude_m_per_n,
            ),
            ("static_receptance_m_per_n", self.static_receptance_m_per_n),
            (
                "target_static_receptance_m_per_n",
                self.target_static_receptance_m_per_n,
            ),
            ("fastest_pole_hz", self.fastest_pole_hz),
            ("slowest_pole_hz", self.slowest_pole_hz),
            ("min_damping_ratio", self.min_damping_ratio),
        ];
        match figures.iter().find(|(_, v)| !v.is_finite()) {
            Some((name, v)) => Err(Error::FitFailed {
                reason: format!("its report's {name} is {v}: the fit cannot be assessed"),
            }),
            None => Ok(()),
        }
    }

    pub(crate) fn with_search_limit(mut self, pinned: bool) -> Self {
        self.at_search_limit = pinned;
        self
    }

    /// The fit band, Hz.
    pub fn band_hz(&self) -> (f64, f64) {
        (self.low_hz, self.high_hz)
    }
    /// The order of the fit.
    pub fn order(&self) -> usize {
        self.order
    }
    /// Root-mean-square magnitude error in the band, dB.
    pub fn rms_error_db(&self) -> f64 {
        self.rms_error_db
    }
    /// Largest magnitude error `|20 log10 |H_fit/H||` in the band, dB.
    pub fn max_error_db(&self) -> f64 {
        self.max_error_db
    }
    /// Largest phase error in the band, degrees.
    pub fn max_phase_error_deg(&self) -> f64 {
        self.max_phase_error_deg
    }
    /// Whether `Im H_fit(iω) ≤ 0` at every frequency (exact test, not a grid).
    pub fn is_passive(&self) -> bool {
        self.passive
    }
    /// The first frequency interval where `Im H_fit > 0`, if any.
    pub fn passivity_violation(&self) -> Option<FrequencyInterval> {
        self.passivity_violation
    }
    /// Largest `Im H_fit / |H_fit|` over the wide-range frequencies above 0 Hz (≤ 0 when
    /// passive).
    pub fn max_normalised_imag(&self) -> f64 {
        self.max_normalised_imag
    }
    /// Largest `|H_fit|` over 0 Hz – `above_factor` × band top, m/N, and where, Hz.
    pub fn peak_magnitude(&self) -> (f64, f64) {
        (self.peak_magnitude_m_per_n, self.peak_frequency_hz)
    }
    /// Largest `|target|` over the same frequencies, m/N.
    pub fn target_peak_magnitude_m_per_n(&self) -> f64 {
        self.target_peak_magnitude_m_per_n
    }
    /// Static receptance of the fit `H(0)`, m/N.
    pub fn static_receptance_m_per_n(&self) -> f64 {
        self.static_receptance_m_per_n
    }
    /// `|α(0)|` of the target, m/N.
    pub fn target_static_receptance_m_per_n(&self) -> f64 {
        self.target_static_receptance_m_per_n
    }
    /// `H(0)/|α(0)| − 1`.
    pub fn static_error(&self) -> f64 {
        self.static_receptance_m_per_n / self.target_static_receptance_m_per_n - 1.0
    }
    /// The largest pole magnitude, as a frequency, Hz (the time scale an explicit integrator
    /// must resolve).
    pub fn fastest_pole_hz(&self) -> f64 {
        self.fastest_pole_hz
    }
    /// The smallest pole magnitude, Hz.
    pub fn slowest_pole_hz(&self) -> f64 {
        self.slowest_pole_hz
    }
    /// The smallest damping ratio of the complex pole pairs (1 if there are none).
    pub fn min_damping_ratio(&self) -> f64 {
        self.min_damping_ratio
    }
    /// Whether the fit left a pole on one of its search limits (never for a fit returned by
    /// [`fit_rational`](super::fit_rational), which refuses such fits).
    pub fn at_search_limit(&self) -> bool {
        self.at_search_limit
    }

    /// The first physical requirement the fit misses, if any: passivity, the static receptance
    /// within `max_static_error`, a peak within `max_peak_ratio` × the target's, no pole on a
    /// search limit.
    pub(crate) fn failed_requirement(&self, o: &FitOptions) -> Option<String> {
        if let Some(v) = self.passivity_violation {
            return Some(format!("not passive: Im H > 0 {v}"));
        }
        if self.static_error().abs() > o.max_static_error {
            return Some(format!(
                "static receptance {:e} m/N is {:+.1} % off the target's {:e} m/N",
                self.static_receptance_m_per_n,
                100.0 * self.static_error(),
                self.target_static_receptance_m_per_n
            ));
        }
        if self.peak_magnitude_m_per_n > o.max_peak_ratio * self.target_peak_magnitude_m_per_n {
            return Some(format!(
                "peak |H| {:e} m/N at {:e} Hz exceeds {} × the target's peak {:e} m/N",
                self.peak_magnitude_m_per_n,
                self.peak_frequency_hz,
                o.max_peak_ratio,
                self.target_peak_magnitude_m_per_n
            ));
        }
        if self.at_search_limit {
            return Some("a pole sits on a search limit".into());
        }
        None
    }
}

fn target_at<R: Receptance + ?Sized>(target: &R, f: f64) -> Result<num_complex::Complex64> {
    let h = target.receptance_hz(f);
    if !(h.re.is_finite() && h.im.is_finite()) || h.norm() == 0.0 {
        return Err(Error::input(
            "target",
            format!("its receptance is {h} at {f:e} Hz; it must be finite and non-zero"),
        ));
    }
    Ok(h)
}
