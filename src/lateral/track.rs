//! The vertical–lateral receptance matrix of a rail at an offset contact.

use super::TorsionTrack;
use crate::error::{validate, Result};
use crate::fit::{FitOptions, FitReport};
use crate::system::Receptance;
use crate::track::RationalTrack;
use crate::track::{
    EulerBernoulliTrack, Foundation, FoundationSpec, Rail, SupportLayer, TimoshenkoTrack,
};
use nalgebra::Matrix2;
use num_complex::Complex64;

/// A rail in vertical bending, lateral bending and torsion, loaded at a contact point offset
/// from its centre line: the 2 × 2 receptance matrix at the contact (vertical, lateral).
///
/// # Model
/// The contact point lies `e` ([`contact_offset_m`](Self::contact_offset_m), positive in the
/// lateral direction `y`) from the rail's centre line and `h`
/// ([`contact_height_m`](Self::contact_height_m)) above its shear centre. The section moves by
/// `w` (vertical, down), `v` (lateral, `+y`) and a roll `θ` that moves the contact point by
/// `eθ` down and `hθ` along `+y`. The contact forces `(F_z, F_y)` on the rail are a vertical
/// force, a lateral force and the torque `T = e F_z + h F_y`, so
///
/// ```text
/// A_r = [ α_v + e² α_θ     e h α_θ      ]
///       [ e h α_θ          α_l + h² α_θ ]
/// ```
///
/// with `α_v`, `α_l` the vertical and lateral bending receptances and `α_θ` the roll receptance.
/// Vertical bending, lateral bending and torsion are taken as uncoupled about the shear centre
/// (a symmetric section); the cross receptance comes from the offset and height of the contact
/// only. The matrix is symmetric, and passive (`Im A_r` negative semi-definite) whenever the
/// three receptances are.
///
/// Limits: the pads act at the rail foot, below the shear centre, which couples lateral bending
/// and roll in the rail itself — left out here. The standard track smears the pads' roll
/// stiffness; its roll wave decays within 0.4 m statically, less than a sleeper spacing, so
/// discrete pads change the roll receptance by about ±2 dB at 10–100 Hz (above a pad / mid-span)
/// and by +13 / −15 dB at the torsional pinned–pinned frequency near 580 Hz (an outside
/// finite-element check). The vertical–lateral results that depend on the roll (an offset
/// contact, 250–315 Hz) carry that uncertainty.
///
/// ```
/// use wheelrail::lateral::LateralTrack;
/// use wheelrail::system::Receptance;
/// let t = LateralTrack::standard().with_contact_offset_m(0.0)?;
/// let w = 2.0 * std::f64::consts::PI * 500.0;
/// let a = t.receptance_matrix(w);
/// assert_eq!(a[(0, 0)], t.vertical().receptance(w)); // centred contact: no roll, no coupling
/// assert_eq!(a[(0, 1)].norm(), 0.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralTrack<V = TimoshenkoTrack, L = EulerBernoulliTrack, T = TorsionTrack> {
    vertical: V,
    lateral: L,
    torsion: T,
    offset_m: f64,
    height_m: f64,
}

impl LateralTrack {
    /// The standard track: vertically the standard Timoshenko track (UIC60 on the standard
    /// ballasted support); laterally an Euler–Bernoulli beam with the lateral second moment
    /// of UIC60, 5.123e-6 m⁴, on pads of 5e7 N/m (η 0.25), the 162 kg half sleepers and a
    /// lateral ballast stiffness of 3.5e7 N/m (η 1.0) at 0.6 m; the default [`TorsionTrack`];
    /// the contact on the centre line, 0.13 m above the shear centre.
    ///
    /// The lateral and roll parameters are typical values (an order of magnitude, not data from
    /// the paper, which gives none): the vertical interaction's insensitivity to them is what
    /// the `lateral_coupling` example measures.
    pub fn standard() -> Self {
        let lateral = || -> Result<EulerBernoulliTrack> {
            let rail = Rail::builder().second_moment_m4(5.123e-6).build()?;
            let f = Foundation::new(FoundationSpec::TwoLayer {
                pad: SupportLayer::hysteretic(5e7, 0.25)?,
                sleeper_mass_kg: 162.0,
                ballast: SupportLayer::hysteretic(3.5e7, 1.0)?,
                spacing_m: 0.6,
            })?;
            EulerBernoulliTrack::new(rail, f)
        };
        let torsion = TorsionTrack::builder().build();
        match (lateral(), torsion) {
            (Ok(lateral), Ok(torsion)) => Self {
                vertical: TimoshenkoTrack::standard(),
                lateral,
                torsion,
                offset_m: 0.0,
                height_m: 0.13,
            },
            _ => unreachable!("the standard lateral parameters are valid"),
        }
    }
}

impl<V: Receptance, L: Receptance, T: Receptance> LateralTrack<V, L, T> {
    /// From the vertical and lateral bending receptances (m/N), the roll receptance
    /// (rad/(N·m)), and the contact's lateral offset from the centre line and height above the
    /// shear centre, m.
    ///
    /// # Errors
    /// An offset outside ±0.1 m or a height outside `[0, 0.5]` m (or non-finite).
    pub fn new(
        vertical: V,
        lateral: L,
        torsion: T,
        contact_offset_m: f64,
        contact_height_m: f64,
    ) -> Result<Self> {
        validate::in_range("contact_offset_m", contact_offset_m, -0.1, 0.1)?;
        validate::in_range("contact_height_m", contact_height_m, 0.0, 0.5)?;
        Ok(Self {
            vertical,
            lateral,
            torsion,
            offset_m: contact_offset_m,
            height_m: contact_height_m,
        })
    }

    /// The same track with the contact at another lateral offset, m.
    ///
    /// # Errors
    /// As [`LateralTrack::new`].
    pub fn with_contact_offset_m(self, contact_offset_m: f64) -> Result<Self> {
        let h = self.height_m;
        Self::new(
            self.vertical,
            self.lateral,
            self.torsion,
            contact_offset_m,
            h,
        )
    }

    /// The vertical bending receptance.
    pub fn vertical(&self) -> &V {
        &self.vertical
    }
    /// The lateral bending receptance.
    pub fn lateral(&self) -> &L {
        &self.lateral
    }
    /// The roll receptance.
    pub fn torsion(&self) -> &T {
        &self.torsion
    }
    /// The contact's lateral offset from the centre line `e`, m.
    pub fn contact_offset_m(&self) -> f64 {
        self.offset_m
    }
    /// The contact's height above the shear centre `h`, m.
    pub fn contact_height_m(&self) -> f64 {
        self.height_m
    }

    /// The receptance matrix at the contact (index 0 vertical, 1 lateral), m/N.
    pub fn receptance_matrix(&self, omega_rad_per_s: f64) -> Matrix2<Complex64> {
        let (e, h) = (self.offset_m, self.height_m);
        let v = self.vertical.receptance(omega_rad_per_s);
        let l = self.lateral.receptance(omega_rad_per_s);
        let t = self.torsion.receptance(omega_rad_per_s);
        Matrix2::new(v + e * e * t, e * h * t, e * h * t, l + h * h * t)
    }
}

impl<V: Receptance, L: Receptance, T: Receptance> LateralTrack<V, L, T> {
    /// Rational fits of the three receptances (for the time domain, [`LateralSolver`]), each
    /// with its own options, and the fits' reports (vertical, lateral, roll).
    ///
    /// # Errors
    /// A fit that fails its physical requirements, with the receptance named
    /// (`vertical`, `lateral`, `roll`).
    ///
    /// [`LateralSolver`]: super::LateralSolver
    pub fn fit(
        &self,
        vertical: &FitOptions,
        lateral: &FitOptions,
        roll: &FitOptions,
    ) -> Result<(super::RationalLateralTrack, [FitReport; 3])> {
        self.fit_observed(vertical, lateral, roll, &mut crate::observe::Quiet)
    }

    /// [`LateralTrack::fit`] with `observer` told of each fit's progress and asked whether to go
    /// on (three fits of up to [`MAX_FIT_ITERATIONS`](crate::limits::MAX_FIT_ITERATIONS) each
    /// can take tens of seconds at the highest orders).
    ///
    /// # Errors
    /// As [`LateralTrack::fit`]; [`Error::Cancelled`](crate::Error::Cancelled).
    pub fn fit_observed<O: crate::observe::Observer + ?Sized>(
        &self,
        vertical: &FitOptions,
        lateral: &FitOptions,
        roll: &FitOptions,
        observer: &mut O,
    ) -> Result<(super::RationalLateralTrack, [FitReport; 3])> {
        let (v, rv) = RationalTrack::fit_observed(&self.vertical, vertical, observer)
            .map_err(|e| e.within("vertical"))?;
        let (l, rl) = RationalTrack::fit_observed(&self.lateral, lateral, observer)
            .map_err(|e| e.within("lateral"))?;
        let (r, rr) = RationalTrack::fit_observed(&self.torsion, roll, observer)
            .map_err(|e| e.within("roll"))?;
        Ok((
            LateralTrack::new(v, l, r, self.offset_m, self.height_m)?,
            [rv, rl, rr],
        ))
    }
}
