//! Contact laws between wheel and rail.
//!
//! A [`ContactLaw`] gives the normal contact force `F` (N, positive in compression) for a contact
//! compression `d = x_w − x_r − r` (m, positive when the bodies overlap; paper eq. 1).
//!
//! * [`Hertz`] — the non-linear Hertzian spring `F = C_H d^{3/2}` for `d > 0`, `F = 0` otherwise
//!   (loss of contact);
//! * [`LinearContact`] — its linearisation about a preload (paper eq. 2), the contact of the
//!   linear model, which may go into tension.

mod elliptic;
mod hertz;
mod linear;

pub use elliptic::{complete_elliptic_e, complete_elliptic_k};
pub use hertz::{ContactGeometry, ContactPatch, Hertz};
pub use linear::LinearContact;

use crate::error::Result;

/// A normal contact law `F(d)`.
///
/// The methods are called on the time-stepping hot path: they must be cheap and must not
/// allocate.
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
/// assert_eq!(c.static_compression(1e5).unwrap(), 1e-4);
/// ```
pub trait ContactLaw: Send + Sync {
    /// Contact force for compression `compression_m`, N.
    fn force(&self, compression_m: f64) -> f64;

    /// Tangent stiffness `dF/dd` at `compression_m`, N/m.
    fn stiffness(&self, compression_m: f64) -> f64;

    /// The compression `d0` at which the force equals `preload_n`, m.
    ///
    /// # Errors
    /// A preload the law cannot carry (non-positive, or different from a linear law's own).
    fn static_compression(&self, preload_n: f64) -> Result<f64>;

    /// Whether the law lets the contact open (force zero for `d ≤ 0`). The solver counts loss of
    /// contact as `F ≤ 0`, which for a law that can pull means tension.
    fn can_separate(&self) -> bool {
        true
    }
}
