//! Frequency-domain vertical–lateral coupling (the 2 × 2 form of eq. 3).

use super::{CoupledWheel, KalkerCreep, LateralTrack};
use crate::contact::Hertz;
use crate::error::{validate, Error, Result};
use crate::linear::MatrixCoupling;
use crate::spectrum::{BandSpectrum, Reference};
use crate::system::Receptance;
use nalgebra::{DMatrix, DVector, Matrix2};
use num_complex::Complex64;

/// Contact forces per unit vertical roughness at one frequency (complex, `e^{iωt}`), N/m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralTransfer {
    /// Vertical force with the lateral coupling.
    pub vertical_n_per_m: Complex64,
    /// Lateral (creep) force on the rail.
    pub lateral_n_per_m: Complex64,
    /// Vertical force of the vertical-only model (no creep force), `−1/(A_zz + α_c)`.
    pub uncoupled_vertical_n_per_m: Complex64,
    /// Lateral rail displacement at the contact with the lateral coupling, m/m.
    pub rail_lateral_m_per_m: Complex64,
    /// Lateral rail displacement at the contact in the vertical-only model (from the roll under
    /// an offset vertical force alone), `A_r,yz F_z`, m/m.
    pub uncoupled_rail_lateral_m_per_m: Complex64,
}

/// Band spectra of a [`LateralCoupling`]'s forces for a roughness spectrum, dB re 1 N.
#[derive(Debug, Clone, PartialEq)]
pub struct LateralSpectra {
    /// Vertical force with the lateral coupling.
    pub vertical: BandSpectrum,
    /// Lateral creep force.
    pub lateral: BandSpectrum,
    /// Vertical force of the vertical-only model.
    pub uncoupled_vertical: BandSpectrum,
    /// Lateral rail displacement at the contact with the coupling, dB re 1 µm.
    pub rail_lateral: BandSpectrum,
    /// Lateral rail displacement at the contact in the vertical-only model, dB re 1 µm.
    pub uncoupled_rail_lateral: BandSpectrum,
}

impl LateralSpectra {
    /// The change of the vertical force level that the lateral coupling makes in each band,
    /// coupled minus vertical-only, dB (0 in a band without roughness).
    pub fn vertical_change_db(&self) -> Vec<f64> {
        self.vertical
            .mean_squares()
            .iter()
            .zip(self.uncoupled_vertical.mean_squares())
            .map(|(a, b)| change_db(*a, *b))
            .collect()
    }

    /// The largest change of a band's vertical force level by the lateral coupling: the band's
    /// nominal frequency (Hz) and the change (dB, signed).
    pub fn largest_vertical_change(&self) -> (f64, f64) {
        let bands = self.vertical.bands();
        self.vertical_change_db()
            .into_iter()
            .zip(bands.bands().map(|b| b.nominal_hz()))
            .fold((f64::NAN, 0.0), |best, (d, f)| {
                if d.abs() > best.1.abs() || best.0.is_nan() {
                    (f, d)
                } else {
                    best
                }
            })
    }

    /// The change of the overall vertical force level by the lateral coupling, dB (0 without
    /// roughness).
    pub fn overall_vertical_change_db(&self) -> f64 {
        let sum = |s: &BandSpectrum| s.mean_squares().iter().sum::<f64>();
        change_db(sum(&self.vertical), sum(&self.uncoupled_vertical))
    }
}

/// A circular frequency whose frequency lies in [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ).
fn check_omega(omega_rad_per_s: f64) -> Result<()> {
    let f_hz = omega_rad_per_s / (2.0 * std::f64::consts::PI);
    if crate::limits::FREQUENCY_HZ.contains(&f_hz) {
        Ok(())
    } else {
        Err(Error::param(
            "omega_rad_per_s",
            omega_rad_per_s,
            "must correspond to a frequency in [1e-3, 1e9] Hz",
        ))
    }
}

/// `10 log₁₀(a/b)` for mean squares, 0 when both vanish.
fn change_db(a: f64, b: f64) -> f64 {
    if a > 0.0 && b > 0.0 {
        10.0 * (a / b).log10()
    } else {
        0.0
    }
}

/// The linear vertical–lateral coupling of a wheel and a rail through the Hertz spring and the
/// creep damper, excited by the vertical roughness.
///
/// # Model
/// With the receptance matrices `A_w` ([`CoupledWheel`]), `A_r` ([`LateralTrack`]) and
/// `A_c = diag(1/k_H, V/(iω f₂₂))` (the linearised Hertz spring and the creep damper of
/// [`KalkerCreep`]), [`MatrixCoupling`] solves `(A_w + A_r + A_c) F = −(r, 0)ᵀ`. The vertical
/// force is then `−r / (A_zz − A_zy A_yz / A_yy)`: the lateral coupling changes the vertical
/// interaction only through the cross receptances `A_zy` (the contact's offset on the rail and
/// the wheel's mode shapes). Without creep (`f₂₂ → 0`) it is the vertical eq. 3 with
/// `A_zz + α_c`.
///
/// ```
/// use wheelrail::lateral::{CoupledWheel, LateralCoupling, LateralTrack, KalkerCreep};
/// use wheelrail::presets;
/// let hertz = presets::hertz();
/// let creep = KalkerCreep::new(&hertz, 100e3, 8.1e10)?;
/// let track = LateralTrack::standard().with_contact_offset_m(0.01)?;
/// let wheel = CoupledWheel::rigid(600.0, 600.0)?;
/// let c = LateralCoupling::new(&wheel, &track, &hertz, &creep, 100.0 / 3.6)?;
/// let t = c.transfer(2.0 * std::f64::consts::PI * 1000.0)?;
/// let db = 20.0 * (t.vertical_n_per_m.norm() / t.uncoupled_vertical_n_per_m.norm()).log10();
/// assert!(db.abs() < 1.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct LateralCoupling<'a, V, L, T> {
    wheel: &'a CoupledWheel,
    track: &'a LateralTrack<V, L, T>,
    contact_m_per_n: f64,
    creep: KalkerCreep,
    speed_m_per_s: f64,
}

impl<'a, V: Receptance, L: Receptance, T: Receptance> LateralCoupling<'a, V, L, T> {
    /// The coupling of `wheel` and `track` through `hertz` linearised at the creep law's
    /// preload, rolling at `speed_m_per_s`.
    ///
    /// # Errors
    /// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S); a Hertz law that has no
    /// stiffness at the preload.
    pub fn new(
        wheel: &'a CoupledWheel,
        track: &'a LateralTrack<V, L, T>,
        hertz: &Hertz,
        creep: &KalkerCreep,
        speed_m_per_s: f64,
    ) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        let k = hertz.linear_stiffness(creep.preload_n())?;
        Ok(Self {
            wheel,
            track,
            contact_m_per_n: 1.0 / k,
            creep: *creep,
            speed_m_per_s,
        })
    }

    /// The contact receptance matrix `diag(1/k_H, V/(iω f₂₂))`, m/N.
    ///
    /// # Errors
    /// As [`LateralCoupling::transfer`]: a frequency outside
    /// [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ) (or NaN); a non-finite creep receptance.
    pub fn contact_matrix(&self, omega_rad_per_s: f64) -> Result<Matrix2<Complex64>> {
        check_omega(omega_rad_per_s)?;
        let lat = self.creep.receptance(omega_rad_per_s, self.speed_m_per_s)?;
        if !(lat.re.is_finite() && lat.im.is_finite()) {
            return Err(Error::param(
                "omega_rad_per_s",
                omega_rad_per_s,
                format!("gives a creep receptance of {lat:e} m/N"),
            ));
        }
        Ok(Matrix2::new(
            Complex64::new(self.contact_m_per_n, 0.0),
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
            lat,
        ))
    }

    /// The forces per unit vertical roughness at `omega_rad_per_s`.
    ///
    /// # Errors
    /// A frequency outside [`FREQUENCY_HZ`](crate::limits::FREQUENCY_HZ) (or NaN); a singular
    /// or non-finite coupled matrix.
    pub fn transfer(&self, omega_rad_per_s: f64) -> Result<LateralTransfer> {
        check_omega(omega_rad_per_s)?;
        let aw = self.wheel.receptance_matrix(omega_rad_per_s);
        let ar = self.track.receptance_matrix(omega_rad_per_s);
        // a model's own infinite or NaN receptance is that model's, before it is lost in S
        for (name, m) in [("wheel", &aw), ("track", &ar)] {
            if let Some(c) = m.iter().find(|c| !(c.re.is_finite() && c.im.is_finite())) {
                return Err(Error::input(
                    name,
                    format!("its receptance matrix at {omega_rad_per_s:e} rad/s holds {c}"),
                ));
            }
        }
        let ac = self.contact_matrix(omega_rad_per_s)?;
        let d = |m: Matrix2<Complex64>| DMatrix::from_iterator(2, 2, m.iter().copied());
        let m = MatrixCoupling::new(d(aw), d(ar), d(ac))?;
        let r = m.response(&DVector::from_column_slice(&[
            Complex64::new(1.0, 0.0),
            Complex64::new(0.0, 0.0),
        ]))?;
        let szz = aw[(0, 0)] + ar[(0, 0)] + ac[(0, 0)];
        let uncoupled = -1.0 / szz;
        let t = LateralTransfer {
            vertical_n_per_m: r.force()[0],
            lateral_n_per_m: r.force()[1],
            uncoupled_vertical_n_per_m: uncoupled,
            rail_lateral_m_per_m: r.rail()[1],
            uncoupled_rail_lateral_m_per_m: ar[(1, 0)] * uncoupled,
        };
        let ok = [
            t.vertical_n_per_m,
            t.lateral_n_per_m,
            t.uncoupled_vertical_n_per_m,
            t.rail_lateral_m_per_m,
            t.uncoupled_rail_lateral_m_per_m,
        ]
        .iter()
        .all(|c| c.re.is_finite() && c.im.is_finite());
        if !ok {
            return Err(Error::input(
                "receptances",
                format!("the coupled response is not finite at {omega_rad_per_s:e} rad/s"),
            ));
        }
        Ok(t)
    }

    /// One-third-octave spectra of the forces and the rail's lateral displacement for a vertical roughness band spectrum (dB re
    /// 1 µm), each energy-averaged over its band as [`LinearCoupling::force_spectrum`].
    ///
    /// # Errors
    /// A roughness spectrum not in displacement units; a non-finite response in a band.
    ///
    /// [`LinearCoupling::force_spectrum`]: crate::linear::LinearCoupling::force_spectrum
    pub fn force_spectra(&self, roughness: &BandSpectrum) -> Result<LateralSpectra> {
        crate::linear::check_displacement(roughness)?;
        let bands = roughness.bands();
        let mut ms = [Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (b, r2) in bands.bands().zip(roughness.mean_squares()) {
            // one transfer per frequency for all five responses; a failed one is NaN, which the
            // averages carry through
            let v = crate::linear::band_averages(b, |f| {
                self.transfer(2.0 * std::f64::consts::PI * f)
                    .map_or([f64::NAN; 5], |t| {
                        [
                            t.vertical_n_per_m,
                            t.lateral_n_per_m,
                            t.uncoupled_vertical_n_per_m,
                            t.rail_lateral_m_per_m,
                            t.uncoupled_rail_lateral_m_per_m,
                        ]
                        .map(|c| c.norm_sqr())
                    })
            });
            if v.iter().any(|x| !x.is_finite()) {
                return Err(Error::input(
                    "receptances",
                    format!(
                        "the coupled response is not finite in the {} Hz band",
                        b.nominal_hz()
                    ),
                ));
            }
            for (m, x) in ms.iter_mut().zip(v) {
                m.push(r2 * x);
            }
        }
        let [v, l, u, rl, ru] = ms;
        let force = |m| BandSpectrum::response_of(bands, m, Reference::Force, "roughness");
        let disp = |m| BandSpectrum::response_of(bands, m, Reference::Displacement, "roughness");
        Ok(LateralSpectra {
            vertical: force(v)?,
            lateral: force(l)?,
            uncoupled_vertical: force(u)?,
            rail_lateral: disp(rl)?,
            uncoupled_rail_lateral: disp(ru)?,
        })
    }
}
