use super::support::check_finite_receptance;
use super::{propagating_first, BeamTrackSpec, Foundation, Rail, WaveguideTrack};
use crate::error::{Error, Result};
use crate::system::Receptance;
use num_complex::Complex64;

/// An infinite Euler–Bernoulli rail on a continuous one- or two-layer support (the classic
/// closed form).
///
/// # Model
/// `k⁴ = (m_r ω² − s(ω)) / (EI)` with `EI` complex (rail loss factor); with `k₁` the fourth root
/// with `Re k ≥ 0`, `Im k ≤ 0`: `α = −(1 + i) / (4 EI k₁³)`. For a static Winkler support of
/// stiffness `s` this is `1/(8EIβ³)`, `β = (s/4EI)^{1/4}`.
///
/// ```
/// use wheelrail::system::Receptance;
/// use wheelrail::track::{EulerBernoulliTrack, Foundation, FoundationSpec, Rail, SupportLayer};
/// let rail = Rail::builder().loss_factor(0.0).build()?;
/// let found = Foundation::new(FoundationSpec::OneLayer { pad: SupportLayer::hysteretic(6e7, 0.0)?, spacing_m: 0.6 })?;
/// let t = EulerBernoulliTrack::new(rail, found)?;
/// let ei: f64 = 2.1e11 * 3.055e-5;
/// let beta = (1e8 / (4.0 * ei)).powf(0.25);
/// assert!((t.receptance(0.0).re * 8.0 * ei * beta.powi(3) - 1.0).abs() < 1e-12);
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// Configuration form: as [`TimoshenkoTrack`](super::TimoshenkoTrack), `{"rail": …, "foundation": …}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerBernoulliTrack {
    rail: Rail,
    foundation: Foundation,
}

impl EulerBernoulliTrack {
    /// A rail on a foundation (the rail's shear modulus and shear coefficient are not used).
    ///
    /// # Errors
    /// Parameters whose combination overflows the receptance (checked from 0 Hz to 1 MHz).
    pub fn new(rail: Rail, foundation: Foundation) -> Result<Self> {
        let t = Self { rail, foundation };
        check_finite_receptance(&t)?;
        Ok(t)
    }

    /// UIC60 on the standard ballasted support.
    pub fn standard() -> Self {
        Self {
            rail: Rail::uic60(),
            foundation: Foundation::standard_ballasted(),
        }
    }

    /// The rail.
    pub fn rail(&self) -> &Rail {
        &self.rail
    }

    /// The foundation.
    pub fn foundation(&self) -> &Foundation {
        &self.foundation
    }

    fn k1_ei(&self, w: f64) -> (Complex64, Complex64) {
        let r = &self.rail;
        let ei =
            Complex64::new(1.0, r.loss_factor()) * r.youngs_modulus_pa() * r.second_moment_m4();
        let k4 = (r.mass_per_m() * w * w - self.foundation.stiffness_per_m(w)) / ei;
        (fourth_root(k4), ei)
    }
}

/// The fourth root of `k⁴` with `Re k ≥ 0`, `Im k ≤ 0`: the bending wave `e^{−ikx}` that
/// travels or decays towards `x > 0` (its partner is `−i k`).
pub(crate) fn fourth_root(k4: Complex64) -> Complex64 {
    let root = k4.powf(0.25);
    for turn in [
        Complex64::new(1.0, 0.0),
        -Complex64::i(),
        Complex64::new(-1.0, 0.0),
        Complex64::i(),
    ] {
        let c = root * turn;
        if c.re >= 0.0 && c.im <= 0.0 {
            return c;
        }
    }
    root
}

impl EulerBernoulliTrack {
    /// The transfer receptance: rail displacement at `x_m` along the rail (either side) per unit
    /// force at `x = 0`, m/N: `−(i e^{−ik₁|x|} + e^{−k₁|x|}) / (4 EI k₁³)`. At `x = 0` the point
    /// receptance.
    pub fn transfer_receptance(&self, omega_rad_per_s: f64, x_m: f64) -> Complex64 {
        let (k1, ei) = self.k1_ei(omega_rad_per_s);
        let x = x_m.abs();
        let i = Complex64::i();
        -(i * (-i * k1 * x).exp() + (-k1 * x).exp()) / (4.0 * ei * k1 * k1 * k1)
    }
}

impl Receptance for EulerBernoulliTrack {
    fn receptance(&self, w: f64) -> Complex64 {
        let (k1, ei) = self.k1_ei(w);
        -Complex64::new(1.0, 1.0) / (4.0 * ei * k1 * k1 * k1)
    }
}

impl WaveguideTrack for EulerBernoulliTrack {
    fn wavenumbers(&self, w: f64) -> (Complex64, Complex64) {
        let (k1, _) = self.k1_ei(w);
        propagating_first(k1, -Complex64::i() * k1)
    }
    fn timoshenko_counterpart(&self) -> Option<super::TimoshenkoTrack> {
        super::TimoshenkoTrack::new(self.rail, self.foundation).ok()
    }
}

impl TryFrom<BeamTrackSpec> for EulerBernoulliTrack {
    type Error = Error;
    fn try_from(s: BeamTrackSpec) -> Result<Self> {
        EulerBernoulliTrack::new(s.rail, s.foundation)
    }
}
impl From<EulerBernoulliTrack> for BeamTrackSpec {
    fn from(t: EulerBernoulliTrack) -> Self {
        BeamTrackSpec {
            rail: t.rail,
            foundation: t.foundation,
        }
    }
}
serde_via!(EulerBernoulliTrack, BeamTrackSpec);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::TimoshenkoTrack;

    /// EB and Timoshenko agree within ~1–2 dB below 1 kHz, EB is too low above 2 kHz (about
    /// −4 dB at 3 kHz: shear and rotary inertia are missing).
    #[test]
    fn compared_with_timoshenko() {
        let (eb, t) = (EulerBernoulliTrack::standard(), TimoshenkoTrack::standard());
        let db = |f: f64| 20.0 * (eb.receptance_hz(f).norm() / t.receptance_hz(f).norm()).log10();
        for f in [100.0, 200.0, 500.0, 631.0, 1000.0] {
            assert!(db(f).abs() < 2.0, "{f} Hz: {} dB", db(f));
        }
        assert!((db(3000.0) + 4.0).abs() < 1.0, "3 kHz: {}", db(3000.0));
        let eb_row = [(100.0, 7.47e-9), (1000.0, 8.12e-10), (5012.0, 5.85e-11)];
        for (f, m) in eb_row {
            assert!(
                (eb.receptance_hz(f).norm() / m - 1.0).abs() < 0.01,
                "{f} Hz"
            );
        }
    }

    #[test]
    fn bad_parameters_are_rejected() {
        assert!(Rail::builder().second_moment_m4(-1.0).build().is_err());
        assert!(crate::track::SupportLayer::hysteretic(1e8, -0.1).is_err());
        // beyond the physical ranges
        assert!(Rail::builder().youngs_modulus_pa(1e300).build().is_err());
        assert!(Rail::builder().second_moment_m4(1e300).build().is_err());
    }
}
