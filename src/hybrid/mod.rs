//! The hybrid method of the paper's §3.2: an *equivalent roughness* that, through the linear
//! model built from the same simple wheel and track elements, reproduces the contact-force
//! spectrum of the non-linear simulation; fed to a more detailed linear model (modal wheel,
//! continuous track, radiation) it predicts the response to the impact.
//!
//! # Model
//! The linear band model gives `F²_i = r²_i ⟨|1/S|²⟩_i` (energy-averaged over band `i`, see
//! [`LinearCoupling::force_spectrum`]), so the equivalent roughness of a non-linear force spectrum
//! is
//!
//! ```text
//! r²_eq,i = F²_nl,i / ⟨|1/S_simple|²⟩_i                 (one-third-octave bands)
//! R_eq(f_k) = −F_nl(f_k) S_simple(f_k)                  (narrow band, complex FFT lines)
//! ```
//!
//! and the detailed prediction is `F²_det,i = r²_eq,i ⟨|1/S_detailed|²⟩_i` (likewise for the wheel
//! and rail displacements). The band form is the exact inverse of the forward band model, so the
//! round trip is exact; the often-quoted `L_F + 10 log10⟨|S|²⟩` agrees with it where `S` varies
//! little across a band.

use crate::error::{validate, Error, Result};
use crate::linear::LinearCoupling;
use crate::spectrum::{BandSpectrum, Reference};
use num_complex::Complex64;

/// The equivalent roughness (dB re 1 µm) of a non-linear contact-force band spectrum (dB re 1 N,
/// of `F − W`) for the simple models in `simple`.
///
/// ```
/// use wheelrail::hybrid::equivalent_roughness;
/// use wheelrail::linear::LinearCoupling;
/// use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
/// use wheelrail::{presets, wheel::RigidWheel};
/// let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
/// let simple = LinearCoupling::new(&wheel, &track, presets::hertz().linear_stiffness(1e5).unwrap()).unwrap();
/// let bands = BandSet::new(50.0, 5000.0).unwrap();
/// let r = BandSpectrum::from_levels_db(bands, vec![10.0; 21], Reference::Displacement).unwrap();
/// let f = simple.force_spectrum(&r).unwrap();
/// let back = equivalent_roughness(&f, &simple).unwrap();
/// assert!(back.difference_db(&r).unwrap().iter().all(|d| d.abs() < 1e-9));
/// ```
///
/// # Errors
/// A force spectrum not in force units.
pub fn equivalent_roughness(force: &BandSpectrum, simple: &LinearCoupling) -> Result<BandSpectrum> {
    if force.reference() != Reference::Force {
        return Err(Error::InvalidInput {
            name: "force",
            reason: "must be a force spectrum (dB re 1 N)".into(),
        });
    }
    let bands = force.bands();
    let ms = bands
        .bands()
        .zip(force.mean_squares())
        .map(|(b, f2)| f2 / simple.band_average(b, |t| t.force_n_per_m))
        .collect();
    BandSpectrum::from_mean_squares(bands, ms, Reference::Displacement)
}

/// The narrow-band equivalent roughness `R_eq(f) = −F(f) S(f)` of complex force lines (N) at
/// `frequencies_hz`, m.
///
/// # Errors
/// Length mismatch or non-finite frequencies.
pub fn equivalent_roughness_lines(
    frequencies_hz: &[f64],
    force_lines_n: &[Complex64],
    simple: &LinearCoupling,
) -> Result<Vec<Complex64>> {
    validate::finite_slice("frequencies_hz", frequencies_hz)?;
    validate::same_len("force_lines_n", force_lines_n.len(), frequencies_hz.len())?;
    Ok(frequencies_hz
        .iter()
        .zip(force_lines_n)
        .map(|(f, x)| -x * simple.total_receptance(2.0 * std::f64::consts::PI * f))
        .collect())
}

/// What the detailed linear model predicts from the equivalent roughness.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridPrediction {
    /// The equivalent roughness, dB re 1 µm.
    pub equivalent_roughness: BandSpectrum,
    /// Contact force in the detailed model, dB re 1 N.
    pub force: BandSpectrum,
    /// Wheel displacement at the contact in the detailed model, dB re 1 µm.
    pub wheel: BandSpectrum,
    /// Rail displacement in the detailed model, dB re 1 µm.
    pub rail: BandSpectrum,
}

/// The hybrid prediction: the equivalent roughness of `force` for the `simple` models, fed
/// through the `detailed` linear model.
///
/// # Errors
/// As [`equivalent_roughness`].
pub fn predict(
    force: &BandSpectrum,
    simple: &LinearCoupling,
    detailed: &LinearCoupling,
) -> Result<HybridPrediction> {
    let r = equivalent_roughness(force, simple)?;
    Ok(HybridPrediction {
        force: detailed.force_spectrum(&r)?,
        wheel: detailed.wheel_spectrum(&r)?,
        rail: detailed.rail_spectrum(&r)?,
        equivalent_roughness: r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::BandSet;

    #[test]
    fn round_trip_is_exact() {
        let wheel = crate::wheel::MassSpringWheel::default();
        let track = crate::presets::standard_track_fit();
        let simple = LinearCoupling::new(&wheel, &track, 1.2e9).unwrap();
        let bands = BandSet::new(50.0, 5000.0).unwrap();
        let levels: Vec<f64> = (0..21)
            .map(|i| 80.0 + 3.0 * (i as f64 * 0.7).sin())
            .collect();
        let f = BandSpectrum::from_levels_db(bands, levels, Reference::Force).unwrap();
        let r = equivalent_roughness(&f, &simple).unwrap();
        let back = simple.force_spectrum(&r).unwrap();
        for d in back.difference_db(&f).unwrap() {
            assert!(d.abs() < 0.01, "{d}");
        }
        // the same models as "detailed" reproduce the force exactly
        let p = predict(&f, &simple, &simple).unwrap();
        assert!(p
            .force
            .difference_db(&f)
            .unwrap()
            .iter()
            .all(|d| d.abs() < 1e-9));
        assert!(equivalent_roughness(&r, &simple).is_err());
    }

    #[test]
    fn narrow_band_inverse_of_eq3() {
        let wheel = crate::wheel::RigidWheel::default();
        let track = crate::track::TimoshenkoTrack::standard();
        let simple = LinearCoupling::new(&wheel, &track, 1.4e9).unwrap();
        let f = [100.0, 900.0, 3000.0];
        let r = Complex64::new(1e-6, 2e-6);
        let force: Vec<Complex64> = f
            .iter()
            .map(|f| simple.transfer_hz(*f).force_n_per_m * r)
            .collect();
        for back in equivalent_roughness_lines(&f, &force, &simple).unwrap() {
            assert!((back - r).norm() < 1e-12 * r.norm());
        }
    }
}
