//! Contact laws between wheel and rail.
//!
//! A [`ContactLaw`] gives the normal contact force `F` (N, positive in compression) for a contact
//! compression `d = x_w − x_r − r` (m, positive when the bodies overlap; paper eq. 1).
//!
//! * [`Hertz`] — the non-linear Hertzian spring `F = C_H d^{3/2}` for `d > 0`, `F = 0` otherwise
//!   (loss of contact), from `C_H` or from the [`ContactGeometry`];
//! * [`LinearContact`] — an affine spring, the tangent of any law at a preload (paper eq. 2,
//!   [`ContactLaw::linearised`]), the contact of the linear model, which may go into tension;
//! * [`MattressContact`] — the 2-D "mattress" of linear springs along the rolling direction
//!   (paper §6, Ford & Thompson), matched to Hertz, which sees the roughness or defect profile
//!   across the current patch: a contact filter in the time domain.
//!
//! [`filter`] holds the frequency-domain contact filters.

mod elliptic;
pub mod filter;
mod geometry;
mod hertz;
mod linear;
mod mattress;

pub use elliptic::{complete_elliptic_e, complete_elliptic_k};
pub use geometry::{ContactGeometry, ContactGeometryBuilder};
pub use hertz::{ContactPatch, Hertz, HertzSpec};
pub use linear::{LinearContact, LinearContactSpec};
pub use mattress::{Mattress, MattressContact, MattressFilter, MattressSpec};

use crate::error::{Error, Result};

/// A normal contact law `F(d)`.
///
/// `force` and `stiffness` are called on the time-stepping hot path: they must be cheap and must
/// not allocate. A law knows its own linearisation about a preload ([`ContactLaw::linearised`]),
/// which the linear model and the studies use.
///
/// ```
/// use wheelrail::contact::ContactLaw;
/// /// A linear spring that cannot pull.
/// struct Winkler { k: f64 }
/// impl ContactLaw for Winkler {
///     fn force(&self, d: f64) -> f64 { if d > 0.0 { self.k * d } else { 0.0 } }
///     fn stiffness(&self, d: f64) -> f64 { if d > 0.0 { self.k } else { 0.0 } }
///     fn static_compression(&self, preload_n: f64) -> wheelrail::Result<f64> {
///         Ok(wheelrail::error::validate::positive("preload_n", preload_n)? / self.k)
///     }
/// }
/// let c = Winkler { k: 1e9 };
/// assert_eq!(c.force(1e-4), 1e5);
/// let lin = c.linearised(1e5)?; // tangent at 100 kN: the same spring, unloaded at d = 0
/// assert_eq!(lin.unloaded_compression_m(), 0.0);
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub trait ContactLaw: Send + Sync {
    /// Contact force for compression `compression_m`, N. The crate's laws are finite for every
    /// compression up to [`MAX_DISPLACEMENT_M`](crate::limits::MAX_DISPLACEMENT_M) in size.
    fn force(&self, compression_m: f64) -> f64;

    /// Tangent stiffness `dF/dd` at `compression_m`, N/m.
    fn stiffness(&self, compression_m: f64) -> f64;

    /// The compression `d0` at which the force equals `preload_n`, m.
    ///
    /// # Errors
    /// A preload the law cannot carry (outside [`PRELOAD_N`](crate::limits::PRELOAD_N), the
    /// preloads a run takes, or one whose compression over- or underflows). The crate's laws
    /// check [`PRELOAD_N`](crate::limits::PRELOAD_N); a run checks it before it asks the law.
    fn static_compression(&self, preload_n: f64) -> Result<f64>;

    /// Whether the law lets the contact open (force zero for `d ≤ 0`). The solver counts loss of
    /// contact as `F ≤ 0`, which for a law that can pull means tension.
    fn can_separate(&self) -> bool {
        true
    }

    /// The tangent of the law at `preload_n` (paper eq. 2): `F ≈ W + k (d − d0)` with
    /// `d0 = static_compression(W)` and `k = stiffness(d0)`.
    ///
    /// # Errors
    /// As [`ContactLaw::static_compression`]; a tangent stiffness that is not positive.
    fn linearised(&self, preload_n: f64) -> Result<LinearContact> {
        let d0 = self.static_compression(preload_n)?;
        let k = self.stiffness(d0);
        if !(k.is_finite() && k > 0.0) {
            return Err(Error::param(
                "preload_n",
                preload_n,
                format!("the contact law's tangent stiffness there is {k:e}, not positive"),
            ));
        }
        LinearContact::new(k, d0 - preload_n / k).map_err(|e| {
            Error::param(
                "preload_n",
                preload_n,
                format!("gives a tangent contact spring the linear model cannot use: {e}"),
            )
        })
    }

    /// The force at time `t_s` (s) for the compression `compression_m`. A law that resolves the
    /// roughness across the contact patch (the [`MattressContact`]) reads its own profile at the
    /// contact position at `t_s`; for point laws (the default) this is [`ContactLaw::force`].
    #[inline]
    fn force_at(&self, compression_m: f64, _t_s: f64) -> f64 {
        self.force(compression_m)
    }

    /// A quantity that is positive while the bodies touch and changes sign when contact is lost
    /// or regained (the switching function of an event-locating integrator), m. For point laws,
    /// the compression itself.
    #[inline]
    fn separation_at(&self, compression_m: f64, _t_s: f64) -> f64 {
        compression_m
    }

    /// Whether the law carries the roughness profile itself. The solver then refuses an
    /// excitation that is not zero (the profile would enter twice).
    fn resolves_profile(&self) -> bool {
        false
    }

    /// The compression that carries `preload_n` at time `t_s`: where the run starts. For point
    /// laws [`ContactLaw::static_compression`]; a law that reads a profile solves on the profile
    /// under the patch at `t_s`.
    ///
    /// # Errors
    /// As [`ContactLaw::static_compression`].
    fn static_compression_at(&self, preload_n: f64, _t_s: f64) -> Result<f64> {
        self.static_compression(preload_n)
    }

    /// The cost of one force evaluation at most, in units of the derivative of one state (1
    /// for a point law). A run paces its observer calls by it, so that a costly law (the
    /// [`MattressContact`], which sums its cells) is still cancelled promptly.
    fn evaluation_cost(&self) -> u64 {
        1
    }
}

impl<C: ContactLaw + ?Sized> ContactLaw for &C {
    fn evaluation_cost(&self) -> u64 {
        (**self).evaluation_cost()
    }
    #[inline]
    fn force(&self, compression_m: f64) -> f64 {
        (**self).force(compression_m)
    }
    #[inline]
    fn stiffness(&self, compression_m: f64) -> f64 {
        (**self).stiffness(compression_m)
    }
    fn static_compression(&self, preload_n: f64) -> Result<f64> {
        (**self).static_compression(preload_n)
    }
    fn can_separate(&self) -> bool {
        (**self).can_separate()
    }
    fn linearised(&self, preload_n: f64) -> Result<LinearContact> {
        (**self).linearised(preload_n)
    }
    #[inline]
    fn force_at(&self, compression_m: f64, t_s: f64) -> f64 {
        (**self).force_at(compression_m, t_s)
    }
    #[inline]
    fn separation_at(&self, compression_m: f64, t_s: f64) -> f64 {
        (**self).separation_at(compression_m, t_s)
    }
    fn resolves_profile(&self) -> bool {
        (**self).resolves_profile()
    }
    fn static_compression_at(&self, preload_n: f64, t_s: f64) -> Result<f64> {
        (**self).static_compression_at(preload_n, t_s)
    }
}

/// A static compression `d0` of the crate's laws must lie within
/// [`MAX_DISPLACEMENT_M`](crate::limits::MAX_DISPLACEMENT_M): beyond it no run, roughness or
/// defect of the crate is meant to work (a soft law under a heavy preload gives kilometres).
pub(crate) fn check_static_compression(preload_n: f64, d0: f64) -> Result<f64> {
    if d0.abs() <= crate::limits::MAX_DISPLACEMENT_M {
        Ok(d0)
    } else {
        Err(Error::param(
            "preload_n",
            preload_n,
            format!(
                "gives a static compression of {d0:e} m for this law, beyond {:e} m (limits::MAX_DISPLACEMENT_M)",
                crate::limits::MAX_DISPLACEMENT_M
            ),
        ))
    }
}
