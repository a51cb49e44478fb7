//! Fitting a physical rational receptance to a target (paper §2.2: "the coefficients … are
//! chosen to ensure that H(iω) fits closely to the receptance of a track").
//!
//! [`fit_rational`] fits a [`Rational`] of a given order to any [`Receptance`] with a finite
//! static value — a continuous track, a measured receptance — and returns it only if it is
//! **physical everywhere, not only in the fit band**:
//!
//! * stable: every pole in the left half-plane (by construction);
//! * passive at every frequency: `Im H(iω) ≤ 0` for all `ω > 0`, decided exactly
//!   ([`Rational::passivity`]);
//! * bounded: no pole on a search limit, and `|H|` nowhere above `max_peak_ratio` (2) × the
//!   target's peak over 0 Hz – 10 × the band top;
//! * the static receptance within `max_static_error` (5 %) of `|α(0)|`.
//!
//! # Method
//! The target is sampled on log-spaced frequencies in the band (weight 1), below and above it
//! (from `low/below_factor` to `high·above_factor`, weights `below_band_weight` and
//! `above_band_weight`) and at 0 Hz
//! (weight `static_weight`). The denominator is a product of quadratic factors (and one linear
//! factor for an odd order) whose roots are confined to a box around the sampled range with a
//! minimum damping ratio, through unconstrained (logistic) parameters, so that every iterate is
//! stable. Starting poles come from Sanathanan–Koerner iterations and from log-spaced complex
//! pairs; each start is refined by Levenberg–Marquardt on the relative complex error with the
//! residues solved by linear least squares at every step (variable projection). The best starts
//! are then polished with poles and residues free and a penalty on `Im H > 0` over a grid; where
//! the exact passivity test still finds a violation, the grid is refined there and the penalty
//! raised. The best fit that meets every requirement is returned. The procedure is
//! deterministic.
//!
//! ```
//! use wheelrail::fit::FitOptions;
//! use wheelrail::track::{RationalTrack, TimoshenkoTrack};
//! let track = TimoshenkoTrack::standard();
//! let options = FitOptions::builder().low_hz(50.0).high_hz(5000.0).order(4).build()?;
//! let (fit, report) = RationalTrack::fit(&track, &options)?;
//! assert!(report.rms_error_db() < 1.3 && report.max_error_db() < 3.0);
//! assert!(report.is_passive() && report.static_error().abs() < 0.05);
//! assert!(fit.rational().poles().iter().all(|p| p.re < 0.0));
//! # Ok::<(), wheelrail::Error>(())
//! ```

mod data;
mod lm;
mod model;
mod report;
mod start;

pub use report::FitReport;

use crate::error::{validate, Error, Result};
use crate::limits::{MAX_FIT_ITERATIONS, MAX_FIT_ORDER, MAX_FIT_POINTS};
use crate::observe::{Observer, Quiet};
use crate::system::{Rational, Receptance};
use crate::track::RationalTrack;
use data::Data;
use model::{Bounds, Poles};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Settings of a rational fit.
///
/// ```
/// use wheelrail::fit::FitOptions;
/// let o = FitOptions::builder().low_hz(20.0).high_hz(5000.0).order(8).build()?;
/// assert_eq!(o.order(), 8);
/// assert!(FitOptions::builder().low_hz(500.0).high_hz(50.0).build().is_err());
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    low_hz: f64,
    high_hz: f64,
    order: usize,
    band_points: usize,
    below_factor: f64,
    above_factor: f64,
    out_of_band_points: usize,
    below_band_weight: f64,
    above_band_weight: f64,
    static_weight: f64,
    min_damping_ratio: f64,
    starts: usize,
    sk_iterations: usize,
    lm_iterations: usize,
    max_static_error: f64,
    max_peak_ratio: f64,
}

/// Builder of [`FitOptions`]; also their configuration form (every field optional).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct FitOptionsBuilder {
    low_hz: f64,
    high_hz: f64,
    order: usize,
    band_points: usize,
    below_factor: f64,
    above_factor: f64,
    out_of_band_points: usize,
    below_band_weight: f64,
    above_band_weight: f64,
    static_weight: f64,
    min_damping_ratio: f64,
    starts: usize,
    sk_iterations: usize,
    lm_iterations: usize,
    max_static_error: f64,
    max_peak_ratio: f64,
}

impl Default for FitOptionsBuilder {
    /// The paper's order 4 over its rolling-noise band 50–5000 Hz, 400 band points, 40 points
    /// on each side out to 1/20 of the band bottom and 10 × the band top, static weight 30,
    /// damping ratio at least 1e-3, four log-spaced starts besides Sanathanan–Koerner, 20 SK
    /// and 300 Levenberg–Marquardt iterations, static receptance within 5 %, peak within 2 × the
    /// target's.
    fn default() -> Self {
        Self {
            low_hz: 50.0,
            high_hz: 5000.0,
            order: 4,
            band_points: 400,
            below_factor: 20.0,
            above_factor: 10.0,
            out_of_band_points: 40,
            below_band_weight: 1.0,
            above_band_weight: 1.0,
            static_weight: 30.0,
            min_damping_ratio: 1e-3,
            starts: 4,
            sk_iterations: 20,
            lm_iterations: 300,
            max_static_error: 0.05,
            max_peak_ratio: 2.0,
        }
    }
}

impl FitOptionsBuilder {
    setters! {
        /// Lower end of the fit band, Hz.
        low_hz: f64,
        /// Upper end of the fit band, Hz.
        high_hz: f64,
        /// Order of the rational receptance (number of poles).
        order: usize,
        /// Log-spaced fit frequencies in the band.
        band_points: usize,
        /// The out-of-band samples below the band start at `low_hz / below_factor`.
        below_factor: f64,
        /// The out-of-band samples above the band end at `high_hz × above_factor`.
        above_factor: f64,
        /// Out-of-band samples on each side of the band.
        out_of_band_points: usize,
        /// Weight of each sample below the band (in-band samples weigh 1).
        below_band_weight: f64,
        /// Weight of each sample above the band (in-band samples weigh 1).
        above_band_weight: f64,
        /// Weight of the static sample.
        static_weight: f64,
        /// Smallest damping ratio a complex pole pair may have.
        min_damping_ratio: f64,
        /// Log-spaced starts besides the Sanathanan–Koerner start.
        starts: usize,
        /// Sanathanan–Koerner iterations.
        sk_iterations: usize,
        /// Levenberg–Marquardt iterations of each refinement.
        lm_iterations: usize,
        /// Largest admissible `|H(0)/|α(0)| − 1|`.
        max_static_error: f64,
        /// Largest admissible ratio of the fit's peak magnitude to the target's.
        max_peak_ratio: f64,
    }

    /// Validates the settings.
    ///
    /// # Errors
    /// A band that is empty, not positive or above 1 GHz; an order of 0 or above
    /// [`MAX_FIT_ORDER`]; fewer band points than twice the order or more samples than
    /// [`MAX_FIT_POINTS`]; factors below 1 or above 1e6; negative weights; a minimum damping
    /// ratio outside `[1e-6, 0.9]`; no start; iterations above [`MAX_FIT_ITERATIONS`];
    /// a static tolerance outside `(0, 1]` or a peak ratio below 1.
    pub fn build(self) -> Result<FitOptions> {
        validate::in_range("low_hz", self.low_hz, 1e-6, 1e9)?;
        validate::in_range("high_hz", self.high_hz, 1e-6, 1e9)?;
        if self.high_hz <= self.low_hz * 1.01 {
            return Err(Error::param(
                "high_hz",
                self.high_hz,
                "must exceed low_hz by at least 1 %",
            ));
        }
        if self.order == 0 {
            return Err(Error::param("order", 0.0, "must be at least 1"));
        }
        crate::limits::check("order", self.order, MAX_FIT_ORDER, "poles")?;
        if self.band_points < 2 * self.order {
            return Err(Error::param(
                "band_points",
                self.band_points as f64,
                format!("must be at least twice the order ({})", 2 * self.order),
            ));
        }
        let total = self
            .band_points
            .saturating_add(self.out_of_band_points.saturating_mul(2));
        crate::limits::check("band_points", total, MAX_FIT_POINTS, "fit frequencies")?;
        validate::in_range("below_factor", self.below_factor, 1.0, 1e6)?;
        validate::in_range("above_factor", self.above_factor, 1.0, 1e6)?;
        validate::in_range("below_band_weight", self.below_band_weight, 0.0, 1e6)?;
        validate::in_range("above_band_weight", self.above_band_weight, 0.0, 1e6)?;
        validate::in_range("static_weight", self.static_weight, 0.0, 1e6)?;
        validate::in_range("min_damping_ratio", self.min_damping_ratio, 1e-6, 0.9)?;
        if self.starts == 0 {
            return Err(Error::param("starts", 0.0, "must be at least 1"));
        }
        crate::limits::check("starts", self.starts, 64, "starts")?;
        crate::limits::check(
            "sk_iterations",
            self.sk_iterations,
            MAX_FIT_ITERATIONS,
            "iterations",
        )?;
        crate::limits::check(
            "lm_iterations",
            self.lm_iterations,
            MAX_FIT_ITERATIONS,
            "iterations",
        )?;
        validate::in_range("max_static_error", self.max_static_error, 1e-12, 1.0)?;
        validate::in_range("max_peak_ratio", self.max_peak_ratio, 1.0, 1e12)?;
        let b = self;
        Ok(FitOptions {
            low_hz: b.low_hz,
            high_hz: b.high_hz,
            order: b.order,
            band_points: b.band_points,
            below_factor: b.below_factor,
            above_factor: b.above_factor,
            out_of_band_points: b.out_of_band_points,
            below_band_weight: b.below_band_weight,
            above_band_weight: b.above_band_weight,
            static_weight: b.static_weight,
            min_damping_ratio: b.min_damping_ratio,
            starts: b.starts,
            sk_iterations: b.sk_iterations,
            lm_iterations: b.lm_iterations,
            max_static_error: b.max_static_error,
            max_peak_ratio: b.max_peak_ratio,
        })
    }
}

impl FitOptions {
    /// A builder with the defaults.
    pub fn builder() -> FitOptionsBuilder {
        FitOptionsBuilder::default()
    }
    /// The fit band, Hz.
    pub fn band_hz(&self) -> (f64, f64) {
        (self.low_hz, self.high_hz)
    }
    /// The order.
    pub fn order(&self) -> usize {
        self.order
    }
}

impl Default for FitOptions {
    fn default() -> Self {
        match FitOptionsBuilder::default().build() {
            Ok(o) => o,
            Err(_) => unreachable!("the default fit options are valid"),
        }
    }
}

impl TryFrom<FitOptionsBuilder> for FitOptions {
    type Error = Error;
    fn try_from(b: FitOptionsBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<FitOptions> for FitOptionsBuilder {
    fn from(o: FitOptions) -> Self {
        FitOptionsBuilder {
            low_hz: o.low_hz,
            high_hz: o.high_hz,
            order: o.order,
            band_points: o.band_points,
            below_factor: o.below_factor,
            above_factor: o.above_factor,
            out_of_band_points: o.out_of_band_points,
            below_band_weight: o.below_band_weight,
            above_band_weight: o.above_band_weight,
            static_weight: o.static_weight,
            min_damping_ratio: o.min_damping_ratio,
            starts: o.starts,
            sk_iterations: o.sk_iterations,
            lm_iterations: o.lm_iterations,
            max_static_error: o.max_static_error,
            max_peak_ratio: o.max_peak_ratio,
        }
    }
}
serde_via!(FitOptions, FitOptionsBuilder);

/// Fits a physical rational receptance to `target` (see the [module documentation](self)).
///
/// # Errors
/// A target that is not finite and non-zero at every sampled frequency or has no finite static
/// receptance; [`Error::FitFailed`] naming the requirement the best fit misses.
pub fn fit_rational<R: Receptance + ?Sized>(
    target: &R,
    options: &FitOptions,
) -> Result<(Rational, FitReport)> {
    fit_rational_observed(target, options, &mut Quiet)
}

/// As [`fit_rational`], reporting each Levenberg–Marquardt iteration to `observer`, which may
/// cancel.
///
/// # Errors
/// As [`fit_rational`]; [`Error::Cancelled`].
pub fn fit_rational_observed<R: Receptance + ?Sized, O: Observer + ?Sized>(
    target: &R,
    options: &FitOptions,
    observer: &mut O,
) -> Result<(Rational, FitReport)> {
    // the data, the passivity grids of every candidate and the report ask for the target at
    // many of the same frequencies: each is evaluated once
    let target = &Memo::new(target);
    let o = options;
    let data = Data::new(target, o, observer)?;
    let problem = Problem::new(&data, o);
    let mut refined = Vec::new();
    for poles in starts(&data, o, observer)? {
        let mut p = problem.bounds.params(&poles);
        let cost = lm::minimise(
            &mut |p: &[f64], r: &mut Vec<f64>| problem.varpro_residual(&data, p, r),
            &mut p,
            o.lm_iterations,
            observer,
        )?;
        if cost.is_finite() {
            refined.push((cost, p));
        }
    }
    refined.sort_by(|a, b| a.0.total_cmp(&b.0));
    // polish the best starts; stop once CANDIDATES of them meet every requirement
    let mut best: Option<(f64, Rational, FitReport)> = None;
    let mut passed = 0;
    let mut failure = String::from("no start converged");
    for (_, p) in &refined {
        match problem.polish(target, data.clone(), p, o, observer)? {
            Ok((cost, fit, report)) => {
                passed += 1;
                if best.as_ref().is_none_or(|b| cost < b.0) {
                    best = Some((cost, fit, report));
                }
            }
            Err(reason) => failure = reason,
        }
        if passed >= CANDIDATES {
            break;
        }
    }
    best.map(|(_, f, r)| (f, r))
        .ok_or(Error::FitFailed { reason: failure })
}

impl RationalTrack {
    /// Fits a [`RationalTrack`] to `target` (e.g. a [`TimoshenkoTrack`](crate::track::TimoshenkoTrack)):
    /// [`fit_rational`] and [`RationalTrack::from_rational`].
    ///
    /// # Errors
    /// As [`fit_rational`].
    pub fn fit<R: Receptance + ?Sized>(
        target: &R,
        options: &FitOptions,
    ) -> Result<(RationalTrack, FitReport)> {
        Self::fit_observed(target, options, &mut Quiet)
    }

    /// As [`RationalTrack::fit`], with an observer that may cancel.
    ///
    /// # Errors
    /// As [`fit_rational_observed`].
    pub fn fit_observed<R: Receptance + ?Sized, O: Observer + ?Sized>(
        target: &R,
        options: &FitOptions,
        observer: &mut O,
    ) -> Result<(RationalTrack, FitReport)> {
        let (h, report) = fit_rational_observed(target, options, observer)?;
        Ok((RationalTrack::from_rational(h)?, report))
    }
}

/// A receptance that remembers its values: each frequency is evaluated once (a discrete
/// track's Floquet sum costs milliseconds a frequency, and a fit asks for many frequencies more
/// than once). The values are the target's, bit for bit.
struct Memo<'a, R: ?Sized> {
    target: &'a R,
    values: std::sync::Mutex<std::collections::HashMap<u64, Complex64>>,
}

impl<'a, R: Receptance + ?Sized> Memo<'a, R> {
    fn new(target: &'a R) -> Self {
        Self {
            target,
            values: std::sync::Mutex::new(std::collections::HashMap::new()),
        }
    }
}

impl<R: Receptance + ?Sized> Receptance for Memo<'_, R> {
    fn receptance(&self, omega_rad_per_s: f64) -> Complex64 {
        let key = omega_rad_per_s.to_bits();
        let known = self
            .values
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .get(&key)
            .copied();
        known.unwrap_or_else(|| {
            let h = self.target.receptance(omega_rad_per_s);
            self.values
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .insert(key, h);
            h
        })
    }
}

/// Physical fits compared before the best is returned.
const CANDIDATES: usize = 2;
/// A barrier on the pole parameters beyond `BARRIER_START` (in the logistic variables, ±6 is
/// within 0.25 % of a limit): it keeps poles the data do not determine (an order higher than the
/// target needs) off the search limits without biasing the others.
const BARRIER: f64 = 0.1;
const BARRIER_START: f64 = 6.0;

fn barrier(p: &[f64]) -> impl Iterator<Item = f64> + '_ {
    p.iter()
        .map(|v| BARRIER * (v.abs() - BARRIER_START).max(0.0))
}
/// Rounds of grid refinement for passivity.
const PASSIVITY_ROUNDS: usize = 6;

fn starts<O: Observer + ?Sized>(
    data: &Data,
    o: &FitOptions,
    observer: &mut O,
) -> Result<Vec<Poles>> {
    let mut v = Vec::new();
    if let Some(p) = start::sanathanan_koerner(data, o.order, o.sk_iterations, observer)? {
        v.push(p);
    }
    const ZETA: [f64; 4] = [0.3, 0.6, 0.15, 1.0];
    const SHIFT: [f64; 4] = [0.0, -0.25, 0.25, 0.5];
    for k in 0..o.starts {
        let (z, s) = (
            ZETA[k % 4],
            SHIFT[(k / 4 + k) % 4] * (1.0 + (k / 4) as f64 * 0.3),
        );
        v.push(start::log_spaced(data, o.low_hz, o.high_hz, o.order, z, s));
    }
    Ok(v)
}

/// The fixed parts of a fit: the search box and the factor structure.
struct Problem {
    bounds: Bounds,
    n_quad: usize,
    linear: bool,
    n_pole_params: usize,
}

impl Problem {
    fn new(data: &Data, o: &FitOptions) -> Self {
        let norm = |f: f64| 2.0 * PI * f / data.omega_n;
        let n_quad = o.order / 2;
        let linear = o.order % 2 == 1;
        Self {
            bounds: Bounds {
                r_min: 0.5 * norm(o.low_hz / o.below_factor),
                r_max: norm(o.high_hz * o.above_factor),
                zeta_min: o.min_damping_ratio,
            },
            n_quad,
            linear,
            n_pole_params: 2 * n_quad + usize::from(linear),
        }
    }

    fn poles(&self, p: &[f64]) -> Poles {
        self.bounds.poles(p, self.n_quad, self.linear)
    }

    /// Residues by weighted linear least squares for given poles.
    fn residues(&self, poles: &Poles, d: &Data) -> Option<Vec<f64>> {
        let n = poles.order();
        let m = d.s.len();
        let mut a = DMatrix::zeros(2 * m, n);
        let mut b = DVector::zeros(2 * m);
        let mut phi = Vec::with_capacity(n);
        for (k, ((s, h), w)) in d.s.iter().zip(&d.h).zip(&d.w).enumerate() {
            poles.basis(*s, &mut phi);
            for (j, p) in phi.iter().enumerate() {
                let v = p / h * *w;
                a[(2 * k, j)] = v.re;
                a[(2 * k + 1, j)] = v.im;
            }
            b[2 * k] = *w;
        }
        lstsq(&a, &b).map(|x| x.iter().copied().collect())
    }

    /// Weighted relative errors `w (H_fit/h − 1)`, real and imaginary parts.
    fn data_residual(poles: &Poles, c: &[f64], d: &Data, out: &mut Vec<f64>) {
        let mut scratch = Vec::new();
        for ((s, h), w) in d.s.iter().zip(&d.h).zip(&d.w) {
            let e = (poles.eval(c, *s, &mut scratch) / h - 1.0) * *w;
            out.push(e.re);
            out.push(e.im);
        }
    }

    fn varpro_residual(&self, d: &Data, p: &[f64], out: &mut Vec<f64>) -> bool {
        out.clear();
        let poles = self.poles(p);
        let Some(c) = self.residues(&poles, d) else {
            return false;
        };
        Self::data_residual(&poles, &c, d, out);
        out.extend(barrier(p));
        true
    }

    /// Data residual plus `mu · max(0, Im H_fit + margin |h|) / |h|` on the passivity grid.
    fn full_residual(&self, d: &Data, mu: f64, x: &[f64], out: &mut Vec<f64>) -> bool {
        out.clear();
        let (p, c) = x.split_at(self.n_pole_params);
        let poles = self.poles(p);
        Self::data_residual(&poles, c, d, out);
        out.extend(barrier(p));
        let mut scratch = Vec::new();
        for (s, mag) in &d.grid {
            let im = poles.eval(c, *s, &mut scratch).im;
            out.push(mu * (im / mag + 1e-4).max(0.0));
        }
        true
    }

    /// The physical coefficients of a parameter vector `[poles, residues]`.
    fn rational(&self, d: &Data, x: &[f64]) -> Result<Rational> {
        let (p, c) = x.split_at(self.n_pole_params);
        let (num, den) = self.poles(p).multiply_out(c);
        let n = den.len() - 1;
        let a: Vec<f64> = (1..=n)
            .map(|j| den[n - j] * d.omega_n.powi(j as i32))
            .collect();
        let b: Vec<f64> = (1..=n)
            .map(|j| d.h_ref * num[n - j] * d.omega_n.powi(j as i32))
            .collect();
        Rational::new(b, a)
    }

    /// Poles and residues free, with the passivity penalty, grid refinement where the exact test
    /// finds a violation; then the physical checks. `Ok(Err(reason))` for a fit that misses a
    /// requirement.
    #[allow(clippy::type_complexity)]
    fn polish<R: Receptance + ?Sized, O: Observer + ?Sized>(
        &self,
        target: &R,
        mut d: Data,
        p: &[f64],
        o: &FitOptions,
        observer: &mut O,
    ) -> Result<std::result::Result<(f64, Rational, FitReport), String>> {
        let Some(c) = self.residues(&self.poles(p), &d) else {
            return Ok(Err("the residues could not be solved".into()));
        };
        let mut x: Vec<f64> = p.iter().copied().chain(c).collect();
        let mut mu = 10.0;
        let mut fit = None;
        for _ in 0..PASSIVITY_ROUNDS {
            lm::minimise(
                &mut |x: &[f64], r: &mut Vec<f64>| self.full_residual(&d, mu, x, r),
                &mut x,
                o.lm_iterations,
                observer,
            )?;
            let Ok(h) = self.rational(&d, &x) else {
                return Ok(Err("the fitted coefficients cannot be realised".into()));
            };
            let violation = h.passivity().violation().map(|v| v.bounds());
            fit = Some(h);
            match violation {
                None => break,
                Some((lo, hi)) => {
                    d.refine_grid(target, lo, hi);
                    mu *= 10.0;
                }
            }
        }
        let Some(fit) = fit else {
            return Ok(Err("no refinement ran".into()));
        };
        let pinned = Bounds::pinned(&x[..self.n_pole_params]);
        let report =
            FitReport::evaluate_observed(&fit, target, o, observer)?.with_search_limit(pinned);
        if let Some(reason) = report.failed_requirement(o) {
            return Ok(Err(format!("order {}: {reason}", o.order)));
        }
        let mut r = Vec::new();
        let poles = self.poles(&x[..self.n_pole_params]);
        Self::data_residual(&poles, &x[self.n_pole_params..], &d, &mut r);
        let band_cost: f64 = r[..2 * d.n_band].iter().map(|v| v * v).sum();
        Ok(Ok((band_cost, fit, report)))
    }
}

/// Least squares with column scaling, by QR (SVD with an iteration cap when QR is
/// rank-deficient); `None` for non-finite input or a failed decomposition.
pub(crate) fn lstsq(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<DVector<f64>> {
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let scale: Vec<f64> = (0..a.ncols())
        .map(|j| {
            let n = a.column(j).norm();
            if n > 0.0 {
                1.0 / n
            } else {
                1.0
            }
        })
        .collect();
    let mut scaled = a.clone();
    for (j, s) in scale.iter().enumerate() {
        scaled.column_mut(j).scale_mut(*s);
    }
    let qr = scaled.clone().qr();
    let r = qr.r();
    let rmax = r.diagonal().amax();
    let well_posed = rmax > 0.0 && r.diagonal().iter().all(|d| d.abs() > 1e-12 * rmax);
    let x = if well_posed {
        r.solve_upper_triangular(&(qr.q().transpose() * b))
    } else {
        None
    }
    .or_else(|| {
        nalgebra::linalg::SVD::try_new(scaled.clone(), true, true, f64::EPSILON, 10_000)
            .and_then(|svd| svd.solve(b, 1e-14).ok())
    })?;
    let out = DVector::from_iterator(x.len(), x.iter().zip(&scale).map(|(x, s)| x * s));
    out.iter().all(|v| v.is_finite()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::TimoshenkoTrack;
    use num_complex::Complex64;

    #[test]
    fn recovers_an_exact_rational_receptance() {
        let truth = Rational::new(
            vec![3.36397e-06, 1.91774e-02, 2.28715e+01, 4.33397e+04],
            vec![2.07435e+03, 1.26688e+07, 9.42256e+09, 4.53278e+12],
        )
        .unwrap();
        let o = FitOptions::builder().low_hz(20.0).build().unwrap();
        let (fit, report) = fit_rational(&truth, &o).unwrap();
        assert!(report.max_error_db() < 1e-3, "{report:?}");
        assert!(
            (fit.static_receptance_m_per_n() / truth.static_receptance_m_per_n() - 1.0).abs()
                < 1e-4
        );
    }

    #[test]
    fn standard_track_orders_4_and_8_are_physical() {
        let t = TimoshenkoTrack::standard();
        for order in [4, 8] {
            let o = FitOptions::builder().order(order).build().unwrap();
            let (fit, r) = fit_rational(&t, &o).unwrap();
            eprintln!("order {order}: {r:?}");
            assert!(r.is_passive() && fit.passivity().is_passive());
            assert!(r.static_error().abs() <= 0.05);
            assert!(!r.at_search_limit());
            assert!(r.peak_magnitude().0 <= 2.0 * r.target_peak_magnitude_m_per_n());
            if order == 4 {
                assert!(r.rms_error_db() <= 1.3 && r.max_error_db() <= 3.0, "{r:?}");
            } else {
                assert!(r.rms_error_db() <= 0.5, "{r:?}");
            }
            // deterministic
            assert_eq!(fit, fit_rational(&t, &o).unwrap().0);
        }
    }

    #[test]
    fn bad_requests_are_rejected() {
        let o = FitOptions::builder();
        assert!(o.low_hz(500.0).high_hz(50.0).build().is_err());
        assert!(o.low_hz(0.0).build().is_err());
        assert!(o.order(0).build().is_err());
        assert!(o.order(25).build().is_err());
        assert!(o.band_points(7).build().is_err());
        assert!(o.lm_iterations(usize::MAX).build().is_err());
        let zero = crate::system::FnReceptance(|_w: f64| Complex64::new(0.0, 0.0));
        assert!(fit_rational(&zero, &FitOptions::default()).is_err());
    }
}
