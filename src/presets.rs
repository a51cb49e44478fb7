//! Reference parameter sets (REFERENCE.md §14; the paper itself gives none of these values).
//!
//! * contact: a 920 mm wheel (rolling radius 0.46 m, conical tread) on a UIC60 rail crown of
//!   0.30 m, steel: `C_H = 9.41e10 N/m^{3/2}`;
//! * track: UIC60 on the standard ballasted support (pad 350 MN/m, η 0.25; half-sleeper 162 kg;
//!   ballast 50 MN/m, η 1.0; spacing 0.6 m), Timoshenko, and its order-4 rational fit;
//! * wheels: rigid 600 kg; mass–spring 600 kg / 1e10 N/m / 3 kg; the synthetic 12-mode wheel;
//! * the paper's wheel loads 10 … 100 kN.

use crate::contact::{ContactGeometry, Hertz};
use crate::track::{FitOptions, RationalTrack, TimoshenkoTrack};
use crate::wheel::{MassSpringWheel, ModalWheel, RigidWheel};
use std::sync::OnceLock;

/// Wheel rolling radius of a 920 mm freight/passenger wheel, m.
pub const WHEEL_RADIUS_M: f64 = 0.46;

/// UIC60 rail crown radius, m.
pub const RAIL_CROWN_RADIUS_M: f64 = 0.30;

/// The static wheel loads of the paper's Figs 4–5, N.
pub const PAPER_LOADS_N: [f64; 7] = [10e3, 15e3, 25e3, 35e3, 50e3, 70e3, 100e3];

/// Fit range of [`standard_track_fit`], Hz.
pub const STANDARD_FIT_RANGE_HZ: (f64, f64) = (20.0, 5000.0);

/// The contact geometry of the reference wheel on the reference rail.
pub fn contact_geometry() -> ContactGeometry {
    ContactGeometry::steel(WHEEL_RADIUS_M, RAIL_CROWN_RADIUS_M)
}

/// The Hertzian contact of the reference wheel and rail (`C_H ≈ 9.41e10 N/m^{3/2}`).
///
/// ```
/// let h = wheelrail::presets::hertz();
/// assert!((h.hertz_constant() / 9.41e10 - 1.0).abs() < 2e-3);
/// ```
pub fn hertz() -> Hertz {
    Hertz::from_geometry(&contact_geometry()).expect("reference geometry is valid")
}

/// UIC60 on the standard ballasted track (Timoshenko beam).
pub fn standard_track() -> TimoshenkoTrack {
    TimoshenkoTrack::standard()
}

/// The order-4 rational fit of [`standard_track`] over 20–5000 Hz (the paper's eq. 4 track),
/// computed once and cached.
///
/// ```
/// use wheelrail::system::Receptance;
/// let fit = wheelrail::presets::standard_track_fit();
/// let t = wheelrail::presets::standard_track();
/// let err_db = 20.0 * (fit.receptance_hz(1000.0).norm() / t.receptance_hz(1000.0).norm()).log10();
/// assert!(err_db.abs() < 3.0);
/// ```
pub fn standard_track_fit() -> RationalTrack {
    static FIT: OnceLock<RationalTrack> = OnceLock::new();
    FIT.get_or_init(|| {
        let (lo, hi) = STANDARD_FIT_RANGE_HZ;
        RationalTrack::fit(&standard_track(), lo, hi, 4, &FitOptions::default())
            .expect("the standard track fits")
            .0
    })
    .clone()
}

/// The rigid half-wheelset, 600 kg.
pub fn rigid_wheel() -> RigidWheel {
    RigidWheel::default()
}

/// The mass–spring wheel: 600 kg on 1e10 N/m with a 3 kg contact mass.
pub fn mass_spring_wheel() -> MassSpringWheel {
    MassSpringWheel::default()
}

/// The synthetic 12-mode wheel (not FE data).
pub fn modal_wheel() -> ModalWheel {
    ModalWheel::synthetic_freight()
}
