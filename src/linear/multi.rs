//! Several wheels on one rail, coupled through the rail's transfer receptances.

use super::{check_displacement, MatrixCoupling};
use crate::error::{validate, Error, Result};
use crate::observe::{self, Observer, Progress, Quiet, Stage};
use crate::spectrum::{BandSpectrum, Reference};
use crate::system::Receptance;
use crate::track::TransferReceptance;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The most wheels of a [`WheelSet`].
pub const MAX_WHEELS: usize = 16;

/// Frequencies of each band's average.
const BAND_POINTS: usize = 64;

/// Several identical wheels on one rail (a bogie, two adjacent bogies …) in the linear model:
/// eq. 3 with the receptances as matrices over the wheels, the rail's entries its transfer
/// receptances between the contact points.
///
/// # Model
/// Wheel `i` at `x_i` (m along the rail, increasing in the running direction) carries the
/// contact force `F_i`; each wheel is driven by `−F_i` alone (the axles are not coupled
/// through the vehicle), the rail by all of them:
///
/// ```text
/// x_w,i = −α_w F_i,   x_r,i = Σ_j α_r(x_i, x_j) F_j,   α_c F_i = x_w,i − x_r,i − r_i
/// (α_w I + A_r + α_c I) F = −r                                     (the matrix eq. 3)
/// ```
///
/// A rail roughness met by every wheel in turn arrives at wheel `i` earlier by `x_i / V`:
/// `r_i = r e^{iω x_i / V}` ([`WheelSet::forces_for_rail_roughness`]). Waves travelling along the
/// rail between the wheels make the rail receptance each wheel sees fluctuate with frequency
/// ([`WheelSet::effective_rail_receptance`]: the rail under wheel `k` with the other wheels
/// resting on it through their contact springs). The positions are a snapshot: over discrete
/// supports ([`DiscreteTrack`](crate::track::DiscreteTrack)) they should be read as where the
/// wheels are at one instant.
///
/// ```
/// use wheelrail::linear::{LinearCoupling, WheelSet};
/// use wheelrail::track::TimoshenkoTrack;
/// use wheelrail::wheel::RigidWheel;
/// let (wheel, track) = (RigidWheel::default(), TimoshenkoTrack::standard());
/// let w = 2.0 * std::f64::consts::PI * 1000.0;
/// // one wheel: eq. 3
/// let one = WheelSet::new(&wheel, &track, 1.4e9, vec![0.0])?;
/// let single = LinearCoupling::new(&wheel, &track, 1.4e9)?.transfer(w)?.force_n_per_m;
/// assert!((one.forces(w, &[1.0.into()])?[0] - single).norm() < 1e-9 * single.norm());
/// // a bogie: the rail under the first wheel is no longer the single-wheel receptance
/// let bogie = WheelSet::new(&wheel, &track, 1.4e9, vec![0.0, 2.5])?;
/// let ratio = bogie.effective_rail_receptance(w, 0)? / track.transfer_receptance(w, 0.0);
/// assert!((ratio.norm() - 1.0).abs() > 1e-3);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Clone)]
pub struct WheelSet<'a> {
    wheel: &'a dyn Receptance,
    track: &'a dyn TransferReceptance,
    contact_receptance_m_per_n: f64,
    positions_m: Vec<f64>,
}

impl std::fmt::Debug for WheelSet<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("WheelSet")
            .field(
                "contact_receptance_m_per_n",
                &self.contact_receptance_m_per_n,
            )
            .field("positions_m", &self.positions_m)
            .finish_non_exhaustive()
    }
}

impl<'a> WheelSet<'a> {
    /// Identical wheels at `positions_m` on `track`, each on a linear contact spring of
    /// `contact_stiffness_n_per_m` (N/m).
    ///
    /// # Errors
    /// A non-positive or non-finite stiffness; no position, more than [`MAX_WHEELS`],
    /// a non-finite position or one beyond ±1e6 m, two wheels closer than 1 mm.
    pub fn new(
        wheel: &'a dyn Receptance,
        track: &'a dyn TransferReceptance,
        contact_stiffness_n_per_m: f64,
        positions_m: Vec<f64>,
    ) -> Result<Self> {
        validate::positive("contact_stiffness_n_per_m", contact_stiffness_n_per_m)?;
        let alpha = 1.0 / contact_stiffness_n_per_m;
        validate::positive("contact_stiffness_n_per_m", alpha)?;
        if positions_m.is_empty() {
            return Err(Error::input("positions_m", "must hold at least one wheel"));
        }
        crate::limits::check("positions_m", positions_m.len(), MAX_WHEELS, "wheels")?;
        for (i, x) in positions_m.iter().enumerate() {
            validate::in_range(&format!("positions_m[{i}]"), *x, -1e6, 1e6)?;
            for (j, y) in positions_m.iter().enumerate().take(i) {
                if (x - y).abs() < 1e-3 {
                    return Err(Error::param(
                        &format!("positions_m[{i}]"),
                        *x,
                        format!("is within 1 mm of positions_m[{j}]"),
                    ));
                }
            }
        }
        Ok(Self {
            wheel,
            track,
            contact_receptance_m_per_n: alpha,
            positions_m,
        })
    }

    /// `evaluations` transfer receptances weighed by the track's
    /// [`evaluation_cost`](TransferReceptance::evaluation_cost) must stay within
    /// [`MAX_WHEEL_SET_WORK`](crate::limits::MAX_WHEEL_SET_WORK): a call that cannot be
    /// cancelled takes about a second at most.
    fn check_work(&self, evaluations: usize) -> Result<()> {
        let n = self.positions_m.len();
        let work = (evaluations as u64).saturating_mul(self.track.evaluation_cost().max(1));
        if work > crate::limits::MAX_WHEEL_SET_WORK {
            return Err(Error::TooLarge {
                name: "positions_m".into(),
                value: n as f64,
                what: "cost-weighted transfer-receptance evaluations (wheel pairs, × bands × 64 for spectra, × the track's evaluation cost; force_spectra_observed takes any number)",
                requested: work as f64,
                limit: crate::limits::MAX_WHEEL_SET_WORK as f64,
            });
        }
        Ok(())
    }

    /// The wheel positions, m.
    pub fn positions_m(&self) -> &[f64] {
        &self.positions_m
    }

    /// The receptance matrices at `omega` (rad/s).
    ///
    /// # Errors
    /// A track whose transfer receptance fails; non-finite receptances; more work than
    /// [`MAX_WHEEL_SET_WORK`](crate::limits::MAX_WHEEL_SET_WORK) (wheel pairs × the track's
    /// evaluation cost: over discrete supports, at most 5 wheels).
    pub fn matrices(&self, omega: f64) -> Result<MatrixCoupling> {
        let n = self.positions_m.len();
        self.check_work(n * (n + 1) / 2)?;
        self.matrices_observed(omega, &mut Quiet, Progress::new(Stage::Fitting, 0, 1, None))
    }

    /// [`WheelSet::matrices`] without the work limit, `observer` asked before each transfer
    /// receptance (with `progress`) whether to go on.
    fn matrices_observed<O: Observer + ?Sized>(
        &self,
        omega: f64,
        observer: &mut O,
        progress: Progress<'_>,
    ) -> Result<MatrixCoupling> {
        let n = self.positions_m.len();
        let aw = self.wheel.receptance(omega);
        let mut rail = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..=i {
                observe::check(observer, "wheel-set force spectra", progress)?;
                // the track names its own arguments; here they are the caller's positions
                let a = self
                    .track
                    .transfer_receptance_m_per_n(omega, self.positions_m[j], self.positions_m[i])
                    .map_err(|e| {
                        e.renamed("load_m", &format!("positions_m[{j}]"))
                            .renamed("response_m", &format!("positions_m[{i}]"))
                    })?;
                if !(a.re.is_finite() && a.im.is_finite()) {
                    return Err(Error::input(
                        "track",
                        format!(
                            "its transfer receptance from positions_m[{j}] to positions_m[{i}] at {omega:e} rad/s is {a} m/N"
                        ),
                    ));
                }
                rail[(i, j)] = a;
                rail[(j, i)] = a;
            }
        }
        MatrixCoupling::new(
            DMatrix::from_diagonal_element(n, n, aw),
            rail,
            DMatrix::from_diagonal_element(
                n,
                n,
                Complex64::new(self.contact_receptance_m_per_n, 0.0),
            ),
        )
    }

    /// The contact forces (N) for the roughness `r_i` (m) under each wheel at `omega`.
    ///
    /// # Errors
    /// As [`WheelSet::matrices`]; a roughness vector of the wrong length; a singular system.
    pub fn forces(&self, omega: f64, roughness_m: &[Complex64]) -> Result<Vec<Complex64>> {
        forces_of(&self.matrices(omega)?, roughness_m)
    }

    /// The contact forces per unit rail roughness (N/m) at `omega` for a train at
    /// `speed_m_per_s`: the roughness under wheel `i` is `e^{iω x_i / V}`.
    ///
    /// # Errors
    /// As [`WheelSet::forces`]; a speed outside the crate's limits.
    pub fn forces_for_rail_roughness(
        &self,
        omega: f64,
        speed_m_per_s: f64,
    ) -> Result<Vec<Complex64>> {
        self.forces(omega, &self.rail_roughness(omega, speed_m_per_s)?)
    }

    /// The roughness under each wheel per unit rail roughness, `e^{iω x_i / V}`.
    fn rail_roughness(&self, omega: f64, speed_m_per_s: f64) -> Result<Vec<Complex64>> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        self.positions_m
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let phase = omega * x / speed_m_per_s;
                if phase.is_finite() {
                    Ok(Complex64::cis(phase))
                } else {
                    Err(Error::param(
                        "omega_rad_per_s",
                        omega,
                        format!(
                            "at speed_m_per_s = {speed_m_per_s:e} gives the roughness under wheel {i} (at {x:e} m) a phase ω x / V that is not finite"
                        ),
                    ))
                }
            })
            .collect()
    }

    /// The rail receptance under wheel `k` (m/N) with the other wheels resting on the rail
    /// through their contact springs: the rail displacement at `x_k` per unit force there, the
    /// others answering with `(α_w + α_c) F_j + x_r,j = 0`. With one wheel, the track's point
    /// receptance.
    ///
    /// # Errors
    /// As [`WheelSet::matrices`]; `k` out of range.
    pub fn effective_rail_receptance(&self, omega: f64, k: usize) -> Result<Complex64> {
        let n = self.positions_m.len();
        if k >= n {
            return Err(Error::param("k", k as f64, format!("must be below {n}")));
        }
        let m = self.matrices(omega)?;
        let ar = m.rail_matrix();
        let z = self.wheel.receptance(omega) + self.contact_receptance_m_per_n;
        let others: Vec<usize> = (0..n).filter(|&j| j != k).collect();
        let p = others.len();
        let mut a = DMatrix::<Complex64>::zeros(p, p);
        let mut b = DVector::<Complex64>::zeros(p);
        for (r, &j) in others.iter().enumerate() {
            for (c, &l) in others.iter().enumerate() {
                a[(r, c)] = ar[(j, l)];
            }
            a[(r, r)] += z;
            b[r] = -ar[(j, k)];
        }
        let f = if p == 0 {
            DVector::zeros(0)
        } else {
            a.lu()
                .solve(&b)
                .ok_or_else(|| Error::input("receptances", "the wheel set's system is singular"))?
        };
        let mut x = ar[(k, k)];
        for (r, &j) in others.iter().enumerate() {
            x += ar[(k, j)] * f[r];
        }
        if !(x.re.is_finite() && x.im.is_finite()) {
            return Err(Error::input("receptances", "the response is not finite"));
        }
        Ok(x)
    }

    /// One-third-octave spectra of the contact force at each wheel (dB re 1 N) for a rail
    /// roughness band spectrum (dB re 1 µm on frequency bands, at `speed_m_per_s`) met by every
    /// wheel in turn: `F²_i = r² ⟨|F_i / r|²⟩` averaged over each band on 64 points, since the
    /// phases between the wheels turn within a band.
    ///
    /// # Errors
    /// A spectrum not in displacement units; as [`WheelSet::forces_for_rail_roughness`].
    ///
    /// This call cannot be cancelled: it refuses ([`Error::TooLarge`] naming `positions_m`)
    /// work above [`MAX_WHEEL_SET_WORK`](crate::limits::MAX_WHEEL_SET_WORK), counted as bands ×
    /// 64 × wheel pairs × the track's
    /// [`evaluation_cost`](crate::track::TransferReceptance::evaluation_cost) (about a second);
    /// [`WheelSet::force_spectra_observed`] takes any amount.
    pub fn force_spectra(
        &self,
        rail_roughness: &BandSpectrum,
        speed_m_per_s: f64,
    ) -> Result<Vec<BandSpectrum>> {
        let n = self.positions_m.len();
        self.check_work(rail_roughness.bands().len() * BAND_POINTS * n * (n + 1) / 2)?;
        self.force_spectra_observed(rail_roughness, speed_m_per_s, &mut Quiet)
    }

    /// As [`WheelSet::force_spectra`], for any amount of work, asking `observer` before every
    /// transfer receptance (stage [`Fitting`](crate::observe::Stage), done and total counted in
    /// frequency points), which may cancel it ([`Error::Cancelled`]).
    ///
    /// # Errors
    /// As [`WheelSet::force_spectra`] but for the work limit; [`Error::Cancelled`].
    pub fn force_spectra_observed<O: Observer + ?Sized>(
        &self,
        rail_roughness: &BandSpectrum,
        speed_m_per_s: f64,
        observer: &mut O,
    ) -> Result<Vec<BandSpectrum>> {
        check_displacement(rail_roughness)?;
        let bands = rail_roughness.bands();
        let n = self.positions_m.len();
        let mut ms = vec![Vec::with_capacity(bands.len()); n];
        let total = (bands.len() * BAND_POINTS) as u64;
        for (b, (band, r2)) in bands.bands().zip(rail_roughness.mean_squares()).enumerate() {
            // the midpoint rule of `band_average`, every wheel from one solve per point
            let points = BAND_POINTS;
            let (lo, hi) = (band.lower_hz(), band.upper_hz());
            let df = (hi - lo) / points as f64;
            let mut acc = vec![0.0; n];
            for p in 0..points {
                let done = (b * points + p) as u64;
                let progress = Progress::new(Stage::Fitting, done, total, None);
                let w = 2.0 * std::f64::consts::PI * (lo + (p as f64 + 0.5) * df);
                let m = self.matrices_observed(w, observer, progress)?;
                let v = forces_of(&m, &self.rail_roughness(w, speed_m_per_s)?)?;
                for (a, fi) in acc.iter_mut().zip(&v) {
                    *a += fi.norm_sqr() / points as f64;
                }
            }
            for (m, a) in ms.iter_mut().zip(acc) {
                m.push(r2 * a);
            }
        }
        ms.into_iter()
            .map(|m| BandSpectrum::response_of(bands, m, Reference::Force, "rail_roughness"))
            .collect()
    }
}

/// The contact forces (N) of a wheel set's matrices for the roughness `r_i` (m) under each wheel.
fn forces_of(m: &MatrixCoupling, roughness_m: &[Complex64]) -> Result<Vec<Complex64>> {
    let r = DVector::from_column_slice(roughness_m);
    Ok(m.response(&r)?.force().iter().copied().collect())
}
