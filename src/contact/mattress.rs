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
        let extent = (2.0 * self.radius_m * reach).sqrt();
        // a patch of more than MAX_CELLS per side (an approach far beyond any load) is integrated
        // on a coarser grid: still exact on smooth surfaces, and the work stays bounded
        let h = self.cell_m.max(extent / MAX_CELLS as f64);
        let grid = CellGrid::new(h, self.radius_m);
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
            let (da, dl, top) = cell(d, u, &grid, r_u, r_v);
            area += da;
            length += dl;
            sep = sep.max(top);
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

/// The cell `h` of a patch integral with the wheel's modified radius `R*`, and the reciprocals
/// the cells use (multiplications in the hot loop rather than divisions).
#[derive(Debug, Clone, Copy)]
struct CellGrid {
    h: f64,
    inv_h: f64,
    inv_2r: f64,
    radius: f64,
}

impl CellGrid {
    fn new(h: f64, radius: f64) -> Self {
        Self {
            h,
            inv_h: 1.0 / h,
            inv_2r: 0.5 / radius,
            radius,
        }
    }
}

/// One cell `[u, u + h]` of the patch integral for approach `d`, the profile linear from `r_u`
/// to `r_v` across it: the area of `q⁺` (m²), the length where `q > 0` (m) and the largest
/// `q` in the cell (m), where `q(t) = d − r(u + t) − (u + t)²/2R*` (`inv_2r = 1/2R*`).
#[inline]
fn cell(d: f64, u: f64, g: &CellGrid, r_u: f64, r_v: f64) -> (f64, f64, f64) {
    let (h, inv_2r) = (g.h, g.inv_2r);
    // q(t) = A + B t + C t² on t ∈ [0, h], t = x − u
    let s = (r_v - r_u) * g.inv_h;
    let c = -inv_2r;
    let b = -s - 2.0 * inv_2r * u;
    let a = d - r_u - inv_2r * u * u;
    // the largest value in the cell, at t = −B/2C = B R*
    let t_top = (b * g.radius).clamp(0.0, h);
    let top = a + t_top * (b + c * t_top);
    let prim = |t: f64| t * (a + t * (0.5 * b + t * c / 3.0));
    // q is concave: in contact over the whole cell when both ends are, nowhere when its top
    // is not (the roots below give the same: [0, h], or nothing)
    if a >= 0.0 && a + h * (b + c * h) >= 0.0 {
        return (prim(h), h, top);
    }
    if top < 0.0 {
        return (0.0, 0.0, top);
    }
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
            return (prim(hi) - prim(lo), hi - lo, top);
        }
    }
    (0.0, 0.0, top)
}

/// Cells per block of the fast force evaluation ([`Strided`]).
const CELL_BLOCK: usize = 16;
/// Cells per sub-block: a block that holds an edge of the patch is taken by sub-blocks.
const FINE_BLOCK: usize = 4;

/// A profile whose sample spacing divides the mattress cell `m` times, arranged for the force
/// of the time-domain contact in time proportional to the patch's edges rather than its cells.
///
/// The cell ends `x_c + j h` all fall at the same fraction `f` of a sample interval, at samples
/// `i₀ + j m`: the profile at cell end `j` is `S[i₀ + jm] + f (S[i₀ + jm + 1] − S[i₀ + jm])`.
/// Per residue `c = i₀ mod m` the strided sequences `S[c + l m]` and `S[c + l m + 1]` are cut
/// into blocks of [`CELL_BLOCK`] values of `l`, each with its bounds and its prefix sums (local
/// to the block, so that they carry no rounding of the whole profile's sum): a run of cells in
/// one block wholly in contact is integrated in closed form, one wholly out of contact is
/// skipped, and only the blocks that hold an edge of the patch are integrated cell by cell, by
/// [`cell`] as [`Mattress::evaluate`] does. The result is the cell-by-cell sum in another order
/// of summation.
#[derive(Debug, Clone, PartialEq)]
struct Strided {
    /// Samples per cell.
    m: usize,
    /// Per residue: its first block in the block arrays.
    base: Vec<usize>,
    /// Per block: the largest and the smallest of `S[c + l m]`, `S[c + l m + 1]` over its `l`.
    block_max: Vec<f64>,
    block_min: Vec<f64>,
    /// The same bounds per sub-block of `FINE_BLOCK` values of `l` (`CELL_BLOCK / FINE_BLOCK`
    /// per block, from the block's first entry `base · CELL_BLOCK / FINE_BLOCK`).
    fine_max: Vec<f64>,
    fine_min: Vec<f64>,
    /// Per block, `CELL_BLOCK + 1` entries: `Σ_{bB ≤ l < bB + k} S[c + l m]` for
    /// `k = 0 ..= CELL_BLOCK` (held at the block's total past its last `l`), and the same of
    /// `S[c + l m + 1]`.
    prefix_lo: Vec<f64>,
    prefix_hi: Vec<f64>,
}

impl Strided {
    /// The arrangement of `samples` (spacing `spacing_m`) for cells of `cell_m`, when the cell
    /// is a whole number of sample spacings (to 1 part in 10⁹), at most 1 000; `None` otherwise.
    fn new(samples: &[f64], spacing_m: f64, cell_m: f64) -> Option<Self> {
        let ratio = cell_m / spacing_m;
        let m = ratio.round();
        if !((1.0..=1000.0).contains(&m) && (ratio - m).abs() <= 1e-9 * m) || samples.len() < 2 {
            return None;
        }
        let m = m as usize;
        let n = samples.len();
        let mut s = Self {
            m,
            base: Vec::with_capacity(m),
            block_max: Vec::new(),
            block_min: Vec::new(),
            fine_max: Vec::new(),
            fine_min: Vec::new(),
            prefix_lo: Vec::new(),
            prefix_hi: Vec::new(),
        };
        for c in 0..m {
            // the l with c + l m + 1 ≤ n − 1
            let count = if c + 1 < n { (n - 2 - c) / m + 1 } else { 0 };
            s.base.push(s.block_max.len());
            for b in (0..count).step_by(CELL_BLOCK) {
                let (mut top, mut bottom) = (f64::NEG_INFINITY, f64::INFINITY);
                let (mut sum_lo, mut sum_hi) = (0.0, 0.0);
                s.prefix_lo.push(0.0);
                s.prefix_hi.push(0.0);
                let (mut fine_top, mut fine_bottom) = (f64::NEG_INFINITY, f64::INFINITY);
                for l in b..b + CELL_BLOCK {
                    if l < count {
                        let (lo, hi) = (samples[c + l * m], samples[c + l * m + 1]);
                        top = top.max(lo).max(hi);
                        bottom = bottom.min(lo).min(hi);
                        fine_top = fine_top.max(lo).max(hi);
                        fine_bottom = fine_bottom.min(lo).min(hi);
                        sum_lo += lo;
                        sum_hi += hi;
                    }
                    if (l + 1) % FINE_BLOCK == 0 {
                        s.fine_max.push(fine_top);
                        s.fine_min.push(fine_bottom);
                        (fine_top, fine_bottom) = (f64::NEG_INFINITY, f64::INFINITY);
                    }
                    s.prefix_lo.push(sum_lo);
                    s.prefix_hi.push(sum_hi);
                }
                s.block_max.push(top);
                s.block_min.push(bottom);
            }
        }
        Some(s)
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
    /// `min_levels[k − 1][i]`: the smallest of `block_min[i .. i + 2^k]`, `k = 1 ..=`
    /// [`MIN_LEVELS`] (a sparse table: the patch's bound in a few steps, not one per block).
    min_levels: Vec<Vec<f64>>,
    /// The profile arranged for the force by blocks of cells, when its spacing divides the cell.
    strided: Option<Strided>,
    /// `run_end[i]`: the first sample after `i` whose value differs from sample `i`'s (the
    /// samples `i .. run_end[i]` are equal); empty for a profile of more than `u32::MAX`
    /// samples.
    run_end: Vec<u32>,
}

/// Levels of the sparse table of block minima (runs of up to 2⁸ blocks, 4 096 samples).
const MIN_LEVELS: usize = 8;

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
        let strided = Strided::new(s, profile.profile().spacing_m(), mattress.cell_m);
        let mut run_end = Vec::new();
        if u32::try_from(s.len()).is_ok() {
            run_end = vec![s.len() as u32; s.len()];
            for i in (0..s.len().saturating_sub(1)).rev() {
                // exactly equal (a different zero breaks the run: only a shorter run)
                if s[i + 1].to_bits() == s[i].to_bits() {
                    run_end[i] = run_end[i + 1];
                } else {
                    run_end[i] = (i + 1) as u32;
                }
            }
        }
        let mut min_levels: Vec<Vec<f64>> = Vec::new();
        for k in 1..=MIN_LEVELS {
            let half = 1usize << (k - 1);
            let below = min_levels.last().unwrap_or(&block_min);
            if below.len() <= half {
                break;
            }
            let level = (0..below.len() - half)
                .map(|i| below[i].min(below[i + half]))
                .collect();
            min_levels.push(level);
        }
        Ok(Self {
            mattress,
            profile,
            block_min,
            global_min,
            global_max,
            min_levels,
            strided,
            run_end,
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
        let i1 = i1.min(self.block_min.len() - 1);
        // the minimum of the blocks i0 ..= i1 from the sparse table: two overlapping runs of
        // 2^k blocks, a longer window as runs of the longest level (the minimum is exact)
        let len = i1 - i0 + 1;
        let k = (usize::BITS - 1 - len.leading_zeros()) as usize;
        let k = k.min(self.min_levels.len());
        let level = |k: usize| -> &[f64] {
            if k == 0 {
                &self.block_min
            } else {
                &self.min_levels[k - 1]
            }
        };
        let run = 1usize << k;
        let (table, mut lowest, mut i) = (level(k), f64::INFINITY, i0);
        while i + run <= i1 + 1 {
            lowest = lowest.min(table[i]);
            i += run;
        }
        if i <= i1 {
            lowest = lowest.min(table[i1 + 1 - run]);
        }
        lowest
    }

    /// The contact centre at `t` and the half-width of the widest patch the approach `d` can
    /// have there (bounded by the profile's global minimum), one cell more, m.
    fn widest_patch(&self, d: f64, t: f64) -> (f64, f64) {
        let xc = self.profile.position_at_zero_m() + self.profile.speed_m_per_s() * t;
        let m = &self.mattress;
        (xc, m.semi_length_m(d - self.global_min.min(0.0)) + m.cell_m)
    }

    /// The contact centre at `t` and the lower bound of the profile over the widest patch
    /// the approach `d` can have there.
    fn centre_and_bound(&self, d: f64, t: f64) -> (f64, f64) {
        // bound the patch by the global minimum, then by the minimum over that reach
        let (xc, wide) = self.widest_patch(d, t);
        (xc, self.min_over(xc - wide, xc + wide).min(0.0))
    }

    fn state(&self, d: f64, t: f64) -> PatchState {
        let (xc, local) = self.centre_and_bound(d, t);
        let p = self.profile.profile();
        self.mattress.evaluate(d, local, |x| p.value_at(xc + x))
    }

    /// The force where the profile is one constant `r₀` over the widest patch the approach
    /// `d` can have at `t` (every sample from the patch's reach, one cell more, to the other
    /// end): the smooth law at `d − r₀`, which the cells' exact integrals sum to (a wheel flat
    /// or a rail joint away from the defect). `None` elsewhere.
    fn constant_patch_force(&self, d: f64, t: f64) -> Option<f64> {
        let p = self.profile.profile();
        let samples = p.samples();
        if self.run_end.len() != samples.len() {
            return None;
        }
        let (xc, wide) = self.widest_patch(d, t);
        let first = (xc - wide - p.start_m()) / p.spacing_m() - 1.0;
        let last = (xc + wide - p.start_m()) / p.spacing_m() + 2.0;
        // within the samples (a NaN fails too); the casts truncate a non-negative value
        if !(first >= 0.0 && last < samples.len() as f64) {
            return None;
        }
        let (first, last) = (first as usize, last as usize);
        (self.run_end[first] as usize > last)
            .then(|| self.mattress.smooth_force(d - samples[first]))
    }

    /// The force of [`MattressContact::state`] by blocks of cells ([`Strided`]), for an
    /// approach with a patch on the profile's own grid; `None` elsewhere (no patch, a patch
    /// coarsened beyond the cell, cell ends past the samples, no arrangement).
    fn fast_force(&self, d: f64, t: f64) -> Option<f64> {
        if let Some(force) = self.constant_patch_force(d, t) {
            return Some(force);
        }
        let g = self.strided.as_ref()?;
        let (xc, local) = self.centre_and_bound(d, t);
        let m = &self.mattress;
        let reach = d - local;
        if !(reach > 0.0 && reach.is_finite()) {
            return None;
        }
        let extent = (2.0 * m.radius_m * reach).sqrt();
        if m.cell_m < extent / MAX_CELLS as f64 {
            return None;
        }
        // the cells of Mattress::evaluate: j ∈ [−cells, cells), ends at x_c + j h
        let cells = ((extent / m.cell_m).ceil() as i64).max(1);
        let p = self.profile.profile();
        let samples = p.samples();
        let pos = (xc - p.start_m()) / p.spacing_m();
        let first = pos.floor();
        let span = (cells * g.m as i64) as f64;
        if !(first - span >= 0.0 && first + span + 1.0 <= (samples.len() - 1) as f64) {
            return None;
        }
        let (i0, step) = (first as i64, g.m as i64);
        let walk = Walk {
            g,
            samples,
            i0,
            step,
            // cell end j is l = l0 + j of residue c
            l0: i0 / step,
            c: (i0 % step) as usize,
            f: pos - first,
            d,
            grid: CellGrid::new(m.cell_m, m.radius_m),
        };
        let mut area = 0.0;
        let mut j = -cells;
        while j < cells {
            let block = (walk.l0 + j) as usize / CELL_BLOCK;
            let jb = cells.min(((block + 1) * CELL_BLOCK) as i64 - walk.l0);
            area += walk.block(block, j, jb);
            j = jb;
        }
        Some((m.k * area).max(0.0))
    }
}

/// One force evaluation by blocks of cells ([`MattressContact::fast_force`]): the profile at
/// the cell ends `j` (samples `i₀ + j m`, at the fraction `f` of their interval), the
/// approach `d`.
struct Walk<'a> {
    g: &'a Strided,
    samples: &'a [f64],
    i0: i64,
    step: i64,
    l0: i64,
    c: usize,
    f: f64,
    d: f64,
    grid: CellGrid,
}

impl Walk<'_> {
    /// The profile at cell end `j`, m.
    #[inline]
    fn r_at(&self, j: i64) -> f64 {
        let k = (self.i0 + j * self.step) as usize;
        let s = self.samples;
        s[k] + self.f * (s[k + 1] - s[k])
    }

    /// Whether cells `[a, b)` with the profile within `[bottom, top]` are wholly in contact
    /// (`Some(true)`), wholly out of it (`Some(false)`) or unknown (`None`).
    #[inline]
    fn class(&self, a: i64, b: i64, bottom: f64, top: f64) -> Option<bool> {
        let (h, inv_2r) = (self.grid.h, self.grid.inv_2r);
        let (ua, ub) = (a as f64 * h, b as f64 * h);
        let u2_max = (ua * ua).max(ub * ub);
        let u2_min = if a <= 0 && b >= 0 {
            0.0
        } else {
            (ua * ua).min(ub * ub)
        };
        if self.d - top - inv_2r * u2_max >= 0.0 {
            Some(true)
        } else if self.d - bottom - inv_2r * u2_min < 0.0 {
            Some(false)
        } else {
            None
        }
    }

    /// The integral over cells `[a, b)` of block `block` (global `gb`), wholly in contact:
    /// `∫ (d − r − x²/2R*) dx` from the block's prefix sums.
    fn closed(&self, block: usize, gb: usize, (a, b): (i64, i64), (r_a, r_b): (f64, f64)) -> f64 {
        let g = self.g;
        let at = |prefix: &[f64], l: usize| prefix[gb * (CELL_BLOCK + 1) + l % CELL_BLOCK];
        let end = |prefix: &[f64]| {
            let k = (self.l0 + b) as usize;
            if k / CELL_BLOCK == block {
                at(prefix, k)
            } else {
                prefix[gb * (CELL_BLOCK + 1) + CELL_BLOCK]
            }
        };
        let la = (self.l0 + a) as usize;
        let sum_lo = end(&g.prefix_lo) - at(&g.prefix_lo, la);
        let sum_hi = end(&g.prefix_hi) - at(&g.prefix_hi, la);
        let sum_r = sum_lo + self.f * (sum_hi - sum_lo);
        let (h, inv_2r) = (self.grid.h, self.grid.inv_2r);
        let (ua, ub) = (a as f64 * h, b as f64 * h);
        (b - a) as f64 * h * self.d
            - h * (sum_r + 0.5 * (r_b - r_a))
            - (ub * ub * ub - ua * ua * ua) * inv_2r / 3.0
    }

    /// The area over cells `[j, jb)` of block `block`.
    fn block(&self, block: usize, j: i64, jb: i64) -> f64 {
        let g = self.g;
        let gb = g.base[self.c] + block;
        // the right end of the run may be the next block's first value
        let (r_a, r_b) = (self.r_at(j), self.r_at(jb));
        let (bottom, top) = (g.block_min[gb].min(r_b), g.block_max[gb].max(r_b));
        match self.class(j, jb, bottom, top) {
            Some(true) => self.closed(block, gb, (j, jb), (r_a, r_b)),
            Some(false) => 0.0,
            // an edge of the patch in the block: by sub-blocks
            None => {
                let (mut area, mut a, mut r_left) = (0.0, j, r_a);
                while a < jb {
                    let la = (self.l0 + a) as usize;
                    let b = jb.min(((la / FINE_BLOCK + 1) * FINE_BLOCK) as i64 - self.l0);
                    let r_right = if b == jb { r_b } else { self.r_at(b) };
                    let fb = gb * (CELL_BLOCK / FINE_BLOCK) + (la % CELL_BLOCK) / FINE_BLOCK;
                    let (bottom, top) = (g.fine_min[fb].min(r_right), g.fine_max[fb].max(r_right));
                    area += match self.class(a, b, bottom, top) {
                        Some(true) => self.closed(block, gb, (a, b), (r_left, r_right)),
                        Some(false) => 0.0,
                        None => self.cells(a, b, r_left, r_right),
                    };
                    (a, r_left) = (b, r_right);
                }
                area
            }
        }
    }

    /// The area over cells `[a, b)`, cell by cell (as [`Mattress::evaluate`]).
    fn cells(&self, a: i64, b: i64, r_a: f64, r_b: f64) -> f64 {
        let (mut area, mut r_u) = (0.0, r_a);
        for j in a..b {
            let r_v = if j + 1 == b { r_b } else { self.r_at(j + 1) };
            area += cell(self.d, j as f64 * self.grid.h, &self.grid, r_u, r_v).0;
            r_u = r_v;
        }
        area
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
        self.fast_force(compression_m, t_s)
            .unwrap_or_else(|| self.state(compression_m, t_s).force_n)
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

    /// The force by blocks of cells is the cell-by-cell force (another order of summation):
    /// rough profiles, a flat's dip, approaches from first touch to far beyond the load, patch
    /// positions over the whole profile, spacings dividing the cell 1, 2, 5 and 10 times; where
    /// the dip's profile is constant under the widest patch, the smooth law.
    #[test]
    fn blocks_of_cells_give_the_cell_by_cell_force() {
        use rand::{Rng, SeedableRng};
        let m = Mattress::matched(&presets::hertz(), 100e3).unwrap();
        let d0 = (100e3 / m.hertz_constant()).powf(2.0 / 3.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (mut fast, mut constant, mut worst) = (0, 0, 0.0f64);
        for per_cell in [1usize, 2, 5, 10] {
            let dx = m.cell_m() / per_cell as f64;
            let n = 4000 * per_cell;
            for shape in 0..3 {
                let samples: Vec<f64> = (0..n)
                    .map(|i| {
                        let x = i as f64 * dx;
                        match shape {
                            // random roughness of a few µm
                            0 => 3e-6 * rng.random::<f64>() - 1e-6,
                            // a dip of 2 mm over 80 mm, as a flat's
                            1 => {
                                let c = (x - 0.2).abs();
                                if c < 0.04 {
                                    2e-3 * (1.0 - (c / 0.04).powi(2))
                                } else {
                                    0.0
                                }
                            }
                            // a corrugation
                            _ => 20e-6 * (2.0 * std::f64::consts::PI * x / 0.05).sin(),
                        }
                    })
                    .collect();
                let profile =
                    ProfileAtSpeed::new(SampledProfile::new(0.0, dx, samples).unwrap(), 10.0, 0.0)
                        .unwrap();
                let c = MattressContact::new(m, profile).unwrap();
                assert!(c.strided.is_some(), "{per_cell}");
                for _ in 0..300 {
                    let t = rng.random::<f64>() * 0.04;
                    let d = d0 * (rng.random::<f64>() * 3.0 - 0.2) + 2e-3 * f64::from(shape == 1);
                    let slow = c.state(d, t).force_n;
                    constant += usize::from(c.constant_patch_force(d, t).is_some());
                    if let Some(f) = c.fast_force(d, t) {
                        fast += 1;
                        let err = (f - slow).abs() / slow.abs().max(1.0);
                        worst = worst.max(err);
                        assert!(err < 1e-11, "{per_cell} {shape} d {d} t {t}: {f} vs {slow}");
                    }
                }
            }
        }
        assert!(fast > 2000, "{fast}");
        // the dip's profile is 0 away from it: there the smooth law (the cells' sum)
        assert!(constant > 300, "{constant}");
        assert!(worst < 1e-11, "{worst}");
    }

    /// A run with the force by blocks of cells is the run cell by cell, to 1e-9 of the peak:
    /// the 2 mm new flat at 30 km/h over one wheel revolution (the benchmark's case).
    #[test]
    fn a_flat_run_by_blocks_is_the_run_cell_by_cell() {
        use crate::defect::{Passage, WheelFlat};
        use crate::excitation::Smooth;
        use crate::integrate::Rk4;
        use crate::solver::{InteractionSolver, RunSettings};
        let (hertz, w) = (presets::hertz(), 100e3);
        let flat = WheelFlat::builder().build().unwrap();
        let v = 30.0 / 3.6;
        let period = 2.0 * std::f64::consts::PI * flat.wheel_radius_m() / v;
        let pass = Passage::builder()
            .speed_m_per_s(v)
            .arrival_s(0.025 + 0.5 * flat.length_m() / v)
            .duration_s(0.03 + period)
            .spacing_m(2e-5)
            .build()
            .unwrap();
        let exc = flat.excitation(&pass).unwrap();
        let settings = RunSettings::builder()
            .preload_n(w)
            .sample_rate_hz(40_960.0)
            .duration_s(0.1)
            .settle_s(0.02)
            .build()
            .unwrap();
        let fast = MattressContact::new(Mattress::matched(&hertz, w).unwrap(), exc).unwrap();
        assert!(fast.strided.is_some());
        let slow = MattressContact {
            strided: None,
            run_end: Vec::new(),
            ..fast.clone()
        };
        let run = |c: MattressContact| {
            InteractionSolver::new(
                presets::mass_spring_wheel(),
                presets::standard_track_fit(),
                c,
                Rk4::default(),
            )
            .run(&Smooth, &settings)
            .unwrap()
        };
        let (a, b) = (run(fast), run(slow));
        let peak = b.peak_force_n();
        assert!(peak > 2.0 * w, "{peak}");
        let worst = a
            .force_n()
            .iter()
            .zip(b.force_n())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 1e-9 * peak, "{worst} of {peak}");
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
