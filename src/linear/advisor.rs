//! The linear-validity advisor: does a roughness need the non-linear model?

use super::LinearCoupling;
use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::roughness::RoughnessSpectrum;
use crate::spectrum::BandSet;
use crate::system::Receptance;

/// The advisor's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// `r_rms/d0 < 1/3` and contact loss improbable (`P < 0.1 %`): the linear model is adequate.
    LinearAdequate,
    /// Between the paper's thresholds (`1/3 ≤ r_rms/d0 ≤ 1/2`), or contact loss not improbable:
    /// differences of a fraction of a dB; check with a time-domain run if it matters.
    Marginal,
    /// `r_rms/d0 > 1/2`: the paper's regime where the differences "increase considerably".
    NonLinearRequired,
}

/// What the linear-validity advisor predicts, without a time-domain run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Advice {
    r_rms_m: f64,
    static_deflection_m: f64,
    force_rms_n: f64,
    contact_loss_probability: f64,
    verdict: Verdict,
}

impl Advice {
    /// r.m.s. roughness over 250–5000 Hz, m.
    pub fn r_rms_m(&self) -> f64 {
        self.r_rms_m
    }
    /// Static contact deflection `d0`, m.
    pub fn static_deflection_m(&self) -> f64 {
        self.static_deflection_m
    }
    /// `r_rms / d0`.
    pub fn ratio(&self) -> f64 {
        self.r_rms_m / self.static_deflection_m
    }
    /// r.m.s. fluctuating contact force of the linear model over the bands, N.
    pub fn force_rms_n(&self) -> f64 {
        self.force_rms_n
    }
    /// Probability of `W + ΔF ≤ 0` for a Gaussian `ΔF` of that r.m.s.: the expected fraction of
    /// time in loss of contact.
    pub fn contact_loss_probability(&self) -> f64 {
        self.contact_loss_probability
    }
    /// The verdict.
    pub fn verdict(&self) -> Verdict {
        self.verdict
    }
    /// Whether the advisor expects the linear model to be within 1 dB on average over the bands
    /// (any verdict but [`Verdict::NonLinearRequired`]).
    pub fn linear_within_1_db(&self) -> bool {
        self.verdict != Verdict::NonLinearRequired
    }
}

/// The linear-validity advisor (beyond the paper): from a roughness spectrum, speed and load, and
/// the receptances of the models and the contact law, predicts whether the linear model is
/// adequate.
///
/// It uses the paper's findings (§2.3–2.4): differences are small for `r_rms/d0 < 1/3`, grow
/// considerably above 1/2, and follow the onset of contact loss. The contact-loss probability
/// comes from the linear model's force variance `σ_F² = Σ r²_i ⟨|1/S|²⟩_i` over the bands (the
/// paper's 50–5000 Hz by default), assuming a Gaussian fluctuation: `P = Φ(−W/σ_F)`. It works for
/// any [`ContactLaw`]: `d0` and the contact stiffness come from the law's own linearisation.
///
/// ```
/// use wheelrail::linear::{Advisor, Verdict};
/// use wheelrail::roughness::PaperRoughness;
/// use wheelrail::{presets, wheel::RigidWheel};
/// let v = 120.0 / 3.6;
/// let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
/// let advisor = Advisor::new(&wheel, &track, presets::hertz());
/// let a = advisor.advise(&PaperRoughness::Extreme.spectrum(v)?, v, 10e3)?;
/// assert_eq!(a.verdict(), Verdict::NonLinearRequired);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Clone, Copy)]
pub struct Advisor<'a, C> {
    wheel: &'a dyn Receptance,
    track: &'a dyn Receptance,
    contact: C,
    bands: BandSet,
}

impl<'a, C: ContactLaw> Advisor<'a, C> {
    /// An advisor for these receptances and this contact law, over 50–5000 Hz.
    pub fn new(wheel: &'a dyn Receptance, track: &'a dyn Receptance, contact: C) -> Self {
        Self {
            wheel,
            track,
            contact,
            bands: BandSet::rolling_noise(),
        }
    }

    /// The same advisor over other bands.
    #[must_use]
    pub fn bands(mut self, bands: BandSet) -> Self {
        self.bands = bands;
        self
    }

    /// The advice for `spectrum` at `speed_m_per_s` under the static load `preload_n`.
    ///
    /// # Errors
    /// A speed outside `(0, 1000]` m/s; a load the contact law cannot carry; receptances whose
    /// coupled response is not finite in a band.
    pub fn advise(
        &self,
        spectrum: &RoughnessSpectrum,
        speed_m_per_s: f64,
        preload_n: f64,
    ) -> Result<Advice> {
        validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?;
        let lin = self.contact.linearised(preload_n)?;
        let d0 = self.contact.static_compression(preload_n)?;
        let coupling = LinearCoupling::new(self.wheel, self.track, lin.stiffness_n_per_m())?;
        let r_rms = spectrum.rms_m(speed_m_per_s, 250.0, 5000.0)?;
        let force =
            coupling.force_spectrum(&spectrum.to_frequency_bands(speed_m_per_s, self.bands)?)?;
        let sigma = force.rms();
        let p = if sigma > 0.0 {
            0.5 * erfc(preload_n / (sigma * std::f64::consts::SQRT_2))
        } else {
            0.0
        };
        let ratio = r_rms / d0;
        if !(ratio.is_finite() && p.is_finite()) {
            return Err(Error::param(
                "preload_n",
                preload_n,
                "gives a non-finite roughness ratio",
            ));
        }
        let verdict = if ratio > 0.5 {
            Verdict::NonLinearRequired
        } else if ratio < 1.0 / 3.0 && p < 1e-3 {
            Verdict::LinearAdequate
        } else {
            Verdict::Marginal
        };
        Ok(Advice {
            r_rms_m: r_rms,
            static_deflection_m: d0,
            force_rms_n: sigma,
            contact_loss_probability: p,
            verdict,
        })
    }
}

/// Complementary error function: the Taylor series of erf below x = 2, the continued fraction
/// of erfc above (tested to 1e-10 relative against reference values from 0 to 5).
pub(crate) fn erfc(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    if x < 2.0 {
        // erf by its Taylor series: erf x = 2/√π Σ (−1)^n x^{2n+1} / (n! (2n+1))
        let mut term = x;
        let mut sum = x;
        let x2 = x * x;
        for n in 1..60 {
            term *= -x2 / n as f64;
            let t = term / (2 * n + 1) as f64;
            sum += t;
            if t.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        1.0 - 2.0 / std::f64::consts::PI.sqrt() * sum
    } else if x > 27.0 {
        0.0
    } else {
        // continued fraction: erfc x = e^{−x²}/√π · 1/(x + 1/2/(x + 1/(x + 3/2/(x + …))))
        let mut f = x;
        for k in (1..80).rev() {
            f = x + (k as f64 / 2.0) / f;
        }
        (-x * x).exp() / (std::f64::consts::PI.sqrt() * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erfc_matches_reference_values() {
        for (x, e) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_13),
            (2.0, 0.004_677_734_981_047_266),
            (3.0, 2.209_049_699_858_544e-5),
            (5.0, 1.537_459_794_428_035e-12),
            (-1.0, 1.842_700_792_949_715),
        ] {
            assert!((erfc(x) / e - 1.0).abs() < 1e-10, "erfc({x}) = {}", erfc(x));
        }
        assert_eq!(erfc(1e300), 0.0);
        assert_eq!(erfc(-1e300), 2.0);
    }
}
