//! The 2-D "mattress" contact (paper §6; Ford & Thompson, JSV 293, 2006): linear springs of
//! stiffness `k'` per unit length along the rolling direction, between the wheel, whose surface
//! near the contact is the parabola `x²/(2R*)`, and one line of the roughness or defect profile:
//!
//! ```text
//! F(δ) = k' ∫ (δ − x²/(2R*) − r(x_c + x))⁺ dx
//! ```
//!
//! with `δ` the approach of wheel and rail (`x_w − x_r`) and `x_c` the position of the contact
//! centre. On smooth surfaces the patch is `|x| ≤ a = √(2R*δ)` and `F = (4/3) k' √(2R*) δ^{3/2}`:
//! Hertzian with linear springs. [`Mattress::matched`] chooses `k' = 3C_H/(4√(2R*))` (the same
//! force law as the Hertz contact) and `R* = a_H²/(2δ_H)` (the same patch length at the load;
//! load independent since `a_H² ∝ δ_H`), i.e. the modified radius of the paper (≈ half the wheel
//! radius). For small roughness the mattress averages `r` uniformly over the current patch, the
//! filter `sinc²(ka)`; for larger roughness the patch itself moves and breaks up.
//!
//! The integral is evaluated exactly for a profile that is linear within each cell of a grid of
//! spacing `cell_m` moving with the contact (0.1 mm by default): on smooth surfaces the force is
//! the closed form to rounding.
//!
//! Two uses: [`MattressContact`], a [`ContactLaw`] for the time-domain solver that reads its
//! profile at the contact position at each instant (run it with [`Smooth`](crate::excitation::Smooth)
//! excitation: the roughness enters through the contact); and
//! [`Mattress::filter_from_profiles`], the quasi-static contact filter of an ensemble of
//! roughness profiles (the paper averages six sets).

use super::filter::FilterCurve;
use super::{ContactLaw, Hertz};
use crate::error::{validate, Error, Result};
use crate::excitation::{ProfileAtSpeed, SampledProfile};
use crate::observe::{self, Observer, Progress, Quiet, Stage};
use crate::spectrum::{BandSet, BandSpectrum, Reference};

/// Cells per side of the patch beyond which the grid is coarsened.
const MAX_CELLS: usize = 20_000;

/// Cells integrated between observer calls in the filter computation (a few milliseconds).
const OBSERVER_WORK: u64 = 1 << 20;

/// The mattress parameters: spring stiffness per unit length, modified wheel radius, grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mattress {
    k: f64,
    radius_m: f64,
    cell_m: f64,
}

/// What one evaluation of the patch gives.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PatchState {
    force_n: f64,
    /// `dF/dδ`, N/m: `k'` times the length in contact.
    stiffness_n_per_m: f64,
    /// `max_x (δ − x²/2R* − r)`: positive in contact, m.
    separation_m: f64,
    /// Cells integrated (the work of this evaluation).
    cells: u64,
}

impl Mattress {
    /// Springs of `stiffness_n_per_m2` (N/m per m of patch), a wheel of modified radius
    /// `radius_m`, integration cells of `cell_m`.
    ///
    /// # Errors
    /// A stiffness outside `[1, 10²⁰]` N/m², a radius outside `[1 mm, 1 km]`, a cell outside
    /// `[0.1 µm, 10 mm]`.
    pub fn new(stiffness_n_per_m2: f64, radius_m: f64, cell_m: f64) -> Result<Self> {
        validate::in_range("stiffness_n_per_m2", stiffness_n_per_m2, 1.0, 1e20)?;
        validate::in_range("radius_m", radius_m, 1e-3, 1e3)?;
        validate::in_range("cell_m", cell_m, 1e-7, 1e-2)?;
        Ok(Self {
            k: stiffness_n_per_m2,
            radius_m,
            cell_m,
        })
    }

    /// The mattress matched to a Hertzian contact at `preload_n`: the same force law on smooth
    /// surfaces and the same patch length at that load (cells of 0.1 mm).
    ///
    /// # Errors
    /// A Hertz contact without geometry (its patch is unknown); a preload it cannot carry; a
    /// geometry whose matched radius or stiffness leaves the mattress's ranges (named `hertz`).
    pub fn matched(hertz: &Hertz, preload_n: f64) -> Result<Self> {
        let patch = hertz.contact_patch(preload_n)?;
        let a = patch.semi_axis_rolling_m();
        let d = hertz.static_compression(preload_n)?;
        let r = a * a / (2.0 * d);
        let k = 3.0 * hertz.hertz_constant() / (4.0 * (2.0 * r).sqrt());
        // the radius and stiffness follow from the Hertz law's geometry (the radius does not
        // depend on the preload), not from a parameter of the caller's
        Self::new(k, r, 1e-4).map_err(|e| {
            Error::input(
                "hertz",
                format!("its patch gives a mattress outside the mattress's ranges: {e}"),
            )
        })
    }

    /// The same mattress on a grid of `cell_m`.
    ///
    /// # Errors
    /// As [`Mattress::new`].
    pub fn with_cell_m(self, cell_m: f64) -> Result<Self> {
        Self::new(self.k, self.radius_m, cell_m)
    }

    /// `k'`, N/m².
    pub fn stiffness_n_per_m2(&self) -> f64 {
        self.k
    }
    /// `R*`, m.
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }
    /// The integration cell, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }
    /// The Hertz constant of the smooth-surface law, `(4/3) k' √(2R*)`, N/m^1.5.
    pub fn hertz_constant(&self) -> f64 {
        4.0 / 3.0 * self.k * (2.0 * self.radius_m).sqrt()
    }
    /// The smooth-surface force `(4/3) k' √(2R*) δ^{3/2}`, N (0 for `δ ≤ 0`).
    pub fn smooth_force(&self, approach_m: f64) -> f64 {
        if approach_m > 0.0 {
            self.hertz_constant() * approach_m * approach_m.sqrt()
        } else if approach_m.is_nan() {
            f64::NAN
        } else {
            0.0
        }
    }
    /// The smooth-surface patch semi-length `√(2R*δ)`, m.
    pub fn semi_length_m(&self, approach_m: f64) -> f64 {
        (2.0 * self.radius_m * approach_m.max(0.0)).sqrt()
    }

    /// Force, stiffness and separation for approach `d` with the profile `r(x)` (m, at offsets
    /// `x` from the contact centre), whose minimum over `|x| ≤ √(2R*(d − r_min))` is at least
    /// `r_min`.
    fn evaluate(&self, d: f64, r_min: f64, r: impl Fn(f64) -> f64) -> PatchState {
        let reach = d - r_min;
        if !reach.is_finite() && !reach.is_nan() && reach > 0.0 {
            // an infinite approach or an unbounded profile: no patch can be integrated
            return PatchState {
                force_n: if d == f64::INFINITY {
                    f64::INFINITY
                } else {
                    f64::NAN
                },
                stiffness_n_per_m: f64::NAN,
                separation_m: f64::NAN,
                cells: 0,
            };
        }
        if !(reach > 0.0) {
            return PatchState {
                force_n: if d.is_nan() { f64::NAN } else { 0.0 },
                stiffness_n_per_m: 0.0,
                separation_m: reach,
                cells: 0,
            };
        }
        let inv_2r = 0.5 / self.radius_m;
        let extent = (2.0 * self.radius_m * reach).sqrt();
        // a patch of more than MAX_CELLS per side (an approach far beyond any load) is integrated
        // on a coarser grid: still exact on smooth surfaces, and the work stays bounded
        let h = self.cell_m.max(extent / MAX_CELLS as f64);
        // at least one cell: a reach so small that its extent underflows still has a top
        let cells = ((extent / h).ceil() as i64).max(1);
        let (mut area, mut length, mut sep) = (0.0, 0.0, f64::NEG_INFINITY);
        let mut r_u = r(-(cells as f64) * h);
        for j in -cells..cells {
            let u = j as f64 * h;
            let r_v = r(u + h);
            if !r_v.is_finite() {
                return PatchState {
                    force_n: f64::NAN,
                    stiffness_n_per_m: f64::NAN,
                    separation_m: f64::NAN,
                    cells: 2 * cells as u64,
                };
            }
            // q(t) = A + B t + C t² on t ∈ [0, h], t = x − u
            let s = (r_v - r_u) / h;
            let c = -inv_2r;
            let b = -s - 2.0 * inv_2r * u;
            let a = d - r_u - inv_2r * u * u;
            // the largest value in the cell
            let t_top = (-b / (2.0 * c)).clamp(0.0, h);
            sep = sep.max(a + t_top * (b + c * t_top));
            let disc = b * b - 4.0 * a * c;
            if disc > 0.0 {
                let sq = disc.sqrt();
                let qq = -0.5 * (b + b.signum() * sq);
                let (mut t1, mut t2) = if qq != 0.0 {
                    (qq / c, a / qq)
                } else {
                    (0.0, 0.0)
                };
                if t1 > t2 {
                    std::mem::swap(&mut t1, &mut t2);
                }
                let (lo, hi) = (t1.max(0.0), t2.min(h));
                if hi > lo {
                    let prim = |t: f64| t * (a + t * (0.5 * b + t * c / 3.0));
                    area += prim(hi) - prim(lo);
                    length += hi - lo;
                }
            }
            r_u = r_v;
        }
        PatchState {
            // the area is a sum of non-negative cell areas; rounding can leave a hair below 0
            force_n: (self.k * area).max(0.0),
            stiffness_n_per_m: self.k * length,
            separation_m: sep,
            cells: 2 * cells as u64,
        }
    }

    /// The force for approach `approach_m` with the profile `profile` (m, as a function of the
    /// offset from the contact centre, m), N. `profile_min_m` must bound the profile from below
    /// over the patch (e.g. its global minimum) and be finite. NaN for a NaN approach, an
    /// infinite bound or a profile value that is not finite; ∞ for an infinite approach.
    pub fn force(&self, approach_m: f64, profile_min_m: f64, profile: impl Fn(f64) -> f64) -> f64 {
        self.evaluate(approach_m, profile_min_m.min(0.0), profile)
            .force_n
    }

    /// The quasi-static contact filter of an ensemble of roughness profiles under `preload_n`:
    /// at each position of each profile the approach `δ` that carries the load is found, and the
    /// band spectrum of `δ − δ₀` (the roughness the contact passes on) is compared with that of
    /// the profile, in the one-third-octave wavelength bands `bands` (a band of centre `f` in
    /// `bands` is the wavelength `1/f` m: give `BandSet::new(1/λ_max, 1/λ_min)`). Returns each
    /// profile's filter and their average in dB.
    ///
    /// # Errors
    /// No profiles; a preload outside `(0, 10⁸]` N; profiles too short for the bands or for the
    /// patch; an approach that cannot be found; as [`Mattress::filter_from_profiles_observed`].
    pub fn filter_from_profiles(
        &self,
        profiles: &[SampledProfile],
        preload_n: f64,
        bands: BandSet,
    ) -> Result<MattressFilter> {
        self.filter_from_profiles_observed(profiles, preload_n, bands, &mut Quiet)
    }

    /// [`Mattress::filter_from_profiles`] with an observer, called after every 2²⁰ patch cells
    /// integrated (a few milliseconds; stage [`Stage::Fitting`]), which may cancel.
    ///
    /// # Errors
    /// As [`Mattress::filter_from_profiles`]; [`Error::Cancelled`].
    pub fn filter_from_profiles_observed<O: Observer + ?Sized>(
        &self,
        profiles: &[SampledProfile],
        preload_n: f64,
        bands: BandSet,
        observer: &mut O,
    ) -> Result<MattressFilter> {
        if profiles.is_empty() {
            return Err(Error::input("profiles", "must not be empty"));
        }
        crate::limits::check("profiles", profiles.len(), 64, "profiles")?;
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let d0 = (preload_n / self.hertz_constant()).powf(2.0 / 3.0);
        let total: u64 = profiles.iter().map(|p| p.samples().len() as u64).sum();
        let mut done = 0u64;
        let mut curves = Vec::with_capacity(profiles.len());
        for (pi, p) in profiles.iter().enumerate() {
            let (input, passed) = self
                .passed_roughness(p, preload_n, d0, bands, observer, &mut done, total)
                .map_err(|e| e.within(&format!("profiles[{pi}]")))?;
            let fs = 1.0 / p.spacing_m();
            let a = BandSpectrum::from_signal(&input, fs, bands, Reference::Displacement)
                .map_err(|e| e.within(&format!("profiles[{pi}]")))?;
            let b = BandSpectrum::from_signal(&passed, fs, bands, Reference::Displacement)?;
            let (mut w, mut att) = (Vec::new(), Vec::new());
            for ((band, ma), mb) in bands.bands().zip(a.mean_squares()).zip(b.mean_squares()) {
                if *ma > 0.0 && *mb > 0.0 {
                    w.push(1.0 / band.center_hz());
                    att.push(10.0 * (mb.log10() - ma.log10()));
                }
            }
            if w.is_empty() {
                return Err(Error::input(
                    &format!("profiles[{pi}]"),
                    "has no roughness energy (or passes none on) in the bands",
                ));
            }
            curves
                .push(FilterCurve::new(w, att).map_err(|e| e.within(&format!("profiles[{pi}]")))?);
        }
        // the average in dB over the wavelengths every curve has
        let first = &curves[0];
        let (mut w, mut att) = (Vec::new(), Vec::new());
        for lambda in first.wavelengths_m() {
            let values: Vec<f64> = curves
                .iter()
                .filter_map(|c| {
                    c.wavelengths_m()
                        .iter()
                        .position(|x| x.total_cmp(lambda).is_eq())
                        .map(|j| c.attenuation_db()[j])
                })
                .collect();
            if values.len() == curves.len() {
                w.push(*lambda);
                att.push(values.iter().sum::<f64>() / values.len() as f64);
            }
        }
        Ok(MattressFilter {
            average: FilterCurve::new(w, att)?,
            per_profile: curves,
        })
    }

    /// The profile and the roughness the contact passes on, `δ(x_c) − δ₀`, over the positions
    /// where the whole patch lies on the profile.
    #[allow(clippy::too_many_arguments)]
    fn passed_roughness<O: Observer + ?Sized>(
        &self,
        p: &SampledProfile,
        w: f64,
        d0: f64,
        bands: BandSet,
        observer: &mut O,
        done: &mut u64,
        total: u64,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let s = p.samples();
        let dx = p.spacing_m();
        let r_min = s.iter().copied().fold(f64::INFINITY, f64::min).min(0.0);
        let r_max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max).max(0.0);
        // the patch cannot reach further than the approach that carries the load on the lowest
        // roughness allows
        let reach = self.semi_length_m(d0 + r_max - r_min) + 2.0 * self.cell_m;
        // in floating point first: with a tiny spacing the count overflows any integer
        let margin_f = (reach / dx).ceil() + 1.0;
        if !(2.0 * margin_f + 16.0 < s.len() as f64) {
            return Err(Error::input(
                "profile",
                format!(
                    "holds {} samples at a spacing of {dx:e} m; the patch needs {margin_f:e} \
                     at each end and some in between",
                    s.len()
                ),
            ));
        }
        let margin = margin_f as usize;
        // the record the bands are taken from must resolve them: checked before the work
        crate::spectrum::check_bands_resolved(s.len() - 2 * margin, 1.0 / dx, bands)?;
        let mut input = Vec::with_capacity(s.len() - 2 * margin);
        let mut passed = Vec::with_capacity(s.len() - 2 * margin);
        let mut d = d0;
        // the observer is called after a fixed amount of work (cells integrated), however
        // large the patch
        let mut work = 0u64;
        for (i, &si) in s.iter().enumerate().take(s.len() - margin).skip(margin) {
            let xc = p.start_m() + i as f64 * dx;
            let prof = |x: f64| p.value_at(xc + x);
            d = self
                .solve_approach(w, d, r_min, r_max, &prof, &mut work)
                .ok_or_else(|| {
                    Error::input(
                        "profile",
                        format!("no approach carries the load at x = {xc:e} m"),
                    )
                })?;
            input.push(si);
            passed.push(d - d0);
            *done += 1;
            if work >= OBSERVER_WORK {
                work = 0;
                observe::check(
                    observer,
                    "mattress filter",
                    Progress::new(Stage::Fitting, *done, total, None),
                )?;
            }
        }
        Ok((input, passed))
    }

    /// The approach at which the force equals `w`, by safeguarded Newton from `guess`.
    fn solve_approach(
        &self,
        w: f64,
        guess: f64,
        r_min: f64,
        r_max: f64,
        prof: &impl Fn(f64) -> f64,
        work: &mut u64,
    ) -> Option<f64> {
        // F(r_min) = 0 < w; F(d0 + r_max) ≥ w since the profile lies below r_max everywhere
        let (mut lo, mut hi) = (r_min, (w / self.hertz_constant()).powf(2.0 / 3.0) + r_max);
        let mut d = guess.clamp(lo, hi);
        for _ in 0..100 {
            let st = self.evaluate(d, r_min, prof);
            *work += st.cells + 1;
            let f = st.force_n - w;
            if f.abs() <= 1e-12 * w {
                return Some(d);
            }
            if f < 0.0 {
                lo = d;
            } else {
                hi = d;
            }
            let newton = if st.stiffness_n_per_m > 0.0 {
                d - f / st.stiffness_n_per_m
            } else {
                f64::NAN
            };
            d = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-15 * hi.abs().max(1e-12) {
                return Some(d);
            }
        }
        None
    }
}

/// The mattress filter of an ensemble of profiles: each profile's curve and their average (dB).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MattressFilter {
    per_profile: Vec<FilterCurve>,
    average: FilterCurve,
}

impl MattressFilter {
    /// One curve per profile.
    pub fn per_profile(&self) -> &[FilterCurve] {
        &self.per_profile
    }
    /// The average in dB.
    pub fn average(&self) -> &FilterCurve {
        &self.average
    }
}

/// Samples per block of the running minimum used to bound the patch.
const BLOCK: usize = 16;

/// The mattress as a time-domain contact law: the force depends on the profile across the
/// current patch, centred at `position_at_zero_m + V t`.
///
/// The profile is the *input* the contact sees — for a wheel flat or a rail joint the
/// geometrically filtered profile of the defect (the wheel's true curvature, [`WheelFlat::excitation`](crate::defect::WheelFlat::excitation)),
/// on which the mattress then resolves the patch; for roughness a sampled roughness profile.
/// Run it with [`Smooth`](crate::excitation::Smooth) excitation (the solver refuses any other).
///
/// ```
/// use wheelrail::contact::{ContactLaw, Mattress, MattressContact};
/// use wheelrail::excitation::{ProfileAtSpeed, SampledProfile};
/// use wheelrail::presets;
/// let hertz = presets::hertz();
/// let m = Mattress::matched(&hertz, 100e3)?;
/// // a smooth profile: the point Hertz law
/// let flat = ProfileAtSpeed::new(SampledProfile::new(0.0, 1e-4, vec![0.0; 1000])?, 20.0, 0.05)?;
/// let c = MattressContact::new(m, flat)?;
/// let d = hertz.static_compression(100e3)?;
/// assert!((c.force_at(d, 0.001) / 100e3 - 1.0).abs() < 1e-9);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MattressContact {
    mattress: Mattress,
    profile: ProfileAtSpeed,
    block_min: Vec<f64>,
    global_min: f64,
    global_max: f64,
}

impl MattressContact {
    /// The mattress `mattress` rolling over `profile`.
    ///
    /// # Errors
    /// None beyond the validation of the parts; kept fallible for future checks.
    pub fn new(mattress: Mattress, profile: ProfileAtSpeed) -> Result<Self> {
        let s = profile.profile().samples();
        let block_min: Vec<f64> = s
            .chunks(BLOCK)
            .map(|c| c.iter().copied().fold(f64::INFINITY, f64::min))
            .collect();
        let global_min = block_min.iter().copied().fold(f64::INFINITY, f64::min);
        let global_max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            mattress,
            profile,
            block_min,
            global_min,
            global_max,
        })
    }

    /// The mattress.
    pub fn mattress(&self) -> &Mattress {
        &self.mattress
    }
    /// The profile and its motion.
    pub fn profile(&self) -> &ProfileAtSpeed {
        &self.profile
    }

    /// The smallest profile value over `[x0, x1]` (m), from whole blocks (a lower bound).
    fn min_over(&self, x0: f64, x1: f64) -> f64 {
        let p = self.profile.profile();
        let n = p.samples().len();
        let idx = |x: f64| -> usize {
            let pos = ((x - p.start_m()) / p.spacing_m()).floor();
            if pos.is_nan() || pos < 0.0 {
                0
            } else {
                (pos as usize).min(n - 1)
            }
        };
        let (i0, i1) = (idx(x0) / BLOCK, (idx(x1) + 1).min(n - 1) / BLOCK);
        self.block_min[i0..=i1.min(self.block_min.len() - 1)]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    }

    fn state(&self, d: f64, t: f64) -> PatchState {
        let xc = self.profile.position_at_zero_m() + self.profile.speed_m_per_s() * t;
        let m = &self.mattress;
        // bound the patch by the global minimum, then by the minimum over that reach
        let wide = m.semi_length_m(d - self.global_min.min(0.0)) + m.cell_m;
        let local = self.min_over(xc - wide, xc + wide).min(0.0);
        let p = self.profile.profile();
        m.evaluate(d, local, |x| p.value_at(xc + x))
    }
}

impl ContactLaw for MattressContact {
    /// The smooth-surface (point Hertz) law.
    fn force(&self, compression_m: f64) -> f64 {
        self.mattress.smooth_force(compression_m)
    }
    fn stiffness(&self, compression_m: f64) -> f64 {
        if compression_m > 0.0 {
            2.0 * self.mattress.k * self.mattress.semi_length_m(compression_m)
        } else if compression_m.is_nan() {
            f64::NAN
        } else {
            0.0
        }
    }
    fn static_compression(&self, preload_n: f64) -> Result<f64> {
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let d = (preload_n / self.mattress.hertz_constant()).powf(2.0 / 3.0);
        if !(d.is_finite() && d > 0.0) {
            return Err(Error::param(
                "preload_n",
                preload_n,
                "gives a non-finite compression for this stiffness",
            ));
        }
        crate::contact::check_static_compression(preload_n, d)
    }
    fn force_at(&self, compression_m: f64, t_s: f64) -> f64 {
        self.state(compression_m, t_s).force_n
    }
    fn separation_at(&self, compression_m: f64, t_s: f64) -> f64 {
        self.state(compression_m, t_s).separation_m
    }
    fn resolves_profile(&self) -> bool {
        true
    }
    /// The cells summed per force, at most (`MAX_CELLS` each side of the patch's centre).
    fn evaluation_cost(&self) -> u64 {
        2 * MAX_CELLS as u64
    }
    fn static_compression_at(&self, preload_n: f64, t_s: f64) -> Result<f64> {
        validate::finite("t_s", t_s)?;
        let smooth = self.static_compression(preload_n)?;
        let xc = self.profile.position_at_zero_m() + self.profile.speed_m_per_s() * t_s;
        let p = self.profile.profile();
        let (lo, hi) = (self.global_min.min(0.0), self.global_max.max(0.0));
        self.mattress
            .solve_approach(
                preload_n,
                smooth,
                lo,
                hi,
                &|x: f64| p.value_at(xc + x),
                &mut 0,
            )
            .ok_or_else(|| {
                Error::param(
                    "preload_n",
                    preload_n,
                    format!("no approach carries it on the profile at x = {xc:e} m"),
                )
            })
    }
}

/// The serialised form of a [`Mattress`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MattressSpec {
    /// `k'`, N/m².
    pub stiffness_n_per_m2: f64,
    /// `R*`, m.
    pub radius_m: f64,
    /// Integration cell, m.
    pub cell_m: f64,
}

impl TryFrom<MattressSpec> for Mattress {
    type Error = Error;
    fn try_from(s: MattressSpec) -> Result<Self> {
        Mattress::new(s.stiffness_n_per_m2, s.radius_m, s.cell_m)
    }
}

impl From<Mattress> for MattressSpec {
    fn from(m: Mattress) -> Self {
        Self {
            stiffness_n_per_m2: m.k,
            radius_m: m.radius_m,
            cell_m: m.cell_m,
        }
    }
}

serde_via!(Mattress, MattressSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    /// The REFERENCE values: R* = 0.246 m, k' = 1.006e11 N/m² for the reference wheel at 100 kN.
    #[test]
    fn matched_mattress_has_the_hertz_law_and_patch() {
        let h = presets::hertz();
        let m = Mattress::matched(&h, 100e3).unwrap();
        assert!((m.radius_m() - 0.246).abs() < 0.002, "{}", m.radius_m());
        assert!((m.stiffness_n_per_m2() / 1.006e11 - 1.0).abs() < 0.01);
        let patch = h.contact_patch(100e3).unwrap();
        let d = h.static_compression(100e3).unwrap();
        assert!((m.semi_length_m(d) / patch.semi_axis_rolling_m() - 1.0).abs() < 1e-12);
        // at every load the smooth force is Hertz's, to rounding, from the cell integral
        for w in [10e3, 50e3, 100e3, 200e3] {
            let d = h.static_compression(w).unwrap();
            let f = m.force(d, 0.0, |_| 0.0);
            assert!((f / w - 1.0).abs() < 1e-12, "{w}: {f}");
        }
    }

    /// A profile raised uniformly by `c` shifts the law by `c`: `F(δ; r = c) = F(δ − c; 0)`.
    #[test]
    fn a_uniform_offset_shifts_the_law() {
        let m = Mattress::matched(&presets::hertz(), 100e3).unwrap();
        let d = 1e-4;
        let f = m.force(d, -2e-5, |_| -2e-5);
        assert!((f / m.smooth_force(d + 2e-5) - 1.0).abs() < 1e-12);
    }

    /// Small sinusoidal roughness: the mattress responds to the uniform average of `r` over the
    /// patch, `F ≈ F₀ − k'·2a·A sinc(ka) cos(k x_c)`.
    #[test]
    fn small_roughness_is_averaged_over_the_patch() {
        let m = Mattress::matched(&presets::hertz(), 100e3)
            .unwrap()
            .with_cell_m(2e-5)
            .unwrap();
        let d = (100e3 / m.hertz_constant()).powf(2.0 / 3.0);
        let a = m.semi_length_m(d);
        let amp = 1e-9;
        for lambda in [0.05, 0.02, 0.01, 0.005] {
            let k = 2.0 * std::f64::consts::PI / lambda;
            let f = m.force(d, -amp, |x| amp * (k * x).cos());
            let sinc = (k * a).sin() / (k * a);
            let want = 100e3 - m.stiffness_n_per_m2() * 2.0 * a * amp * sinc;
            let df = 100e3 - f;
            let dwant = 100e3 - want;
            assert!(
                (df - dwant).abs() < 2e-3 * dwant.abs() + 1e-6,
                "λ {lambda}: {df} vs {dwant}"
            );
        }
    }
}
