//! Vertical–lateral coupling at the contact (the paper's §5, after its ref. \[19\]).
//!
//! The paper's model is vertical only. With the lateral direction included, the wheel and rail
//! are described by 2 × 2 receptance matrices at the contact (vertical, lateral and their cross
//! terms) and coupled laterally by the creep force, which is linear in the lateral sliding
//! velocity for small creepage (Kalker's linear theory) and proportional to `N^{2/3}` of the
//! normal load, so that it vanishes when the contact is lost.
//!
//! * [`LateralTrack`] — the rail's receptance matrix at a contact offset by `e` from the centre
//!   line and `h` above the shear centre, from its vertical bending, lateral bending and roll
//!   ([`TorsionTrack`]) receptances.
//! * [`CoupledWheel`] — rigid masses and flexible modes with radial and axial mode shapes.
//! * [`KalkerCreep`] and [`KalkerCoefficients`] — the lateral creep coefficient `f₂₂ = G a b
//!   C₂₂` of the Hertz patch.
//! * [`LateralCoupling`] — the linear 2 × 2 coupling (eq. 3 as matrices, through
//!   [`MatrixCoupling`](crate::linear::MatrixCoupling)), and the vertical-only model beside it.
//! * [`LateralSolver`] — the time domain: Hertz contact, creep force following the normal
//!   load, rational fits of the three rail receptances.
//!
//! Axes: `z` vertical (down positive, as everywhere in the crate), `y` lateral; the forces are
//! those on the rail. Index 0 of every matrix is vertical, 1 lateral.

mod coupling;
mod creep;
mod solver;
mod torsion;
mod track;
mod wheel;

pub use coupling::{LateralCoupling, LateralSpectra, LateralTransfer};
pub use creep::{KalkerCoefficients, KalkerCreep};
pub use solver::{LateralSolver, RationalLateralTrack};
pub use torsion::{TorsionTrack, TorsionTrackBuilder};
pub use track::LateralTrack;
pub use wheel::{CoupledMode, CoupledWheel};
