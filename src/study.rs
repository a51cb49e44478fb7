//! The roughness study of the paper's §2 (Figs 4 and 5): non-linear against linear time-domain
//! models on the same synthesised roughness, and the linear-validity advisor.

use crate::contact::{ContactLaw, Hertz, LinearContact};
use crate::error::{validate, Error, Result};
use crate::integrate::Rk4;
use crate::linear::LinearCoupling;
use crate::roughness::{RoughnessSpectrum, Synthesis};
use crate::solver::{InteractionSolver, RunSettings};
use crate::spectrum::{check_bands_resolved, BandSet, BandSpectrum, Reference};
use crate::system::Receptance;
use crate::track::TrackModel;
use crate::wheel::WheelModel;

/// Settings shared by every point of a study.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StudyConfig {
    /// Sample rate of roughness and simulation, Hz.
    pub sample_rate_hz: f64,
    /// Recorded duration (one period of the synthesised roughness), s.
    pub duration_s: f64,
    /// Settling time before recording, s.
    pub settle_s: f64,
    /// Bands in which the force spectra are compared.
    pub bands: BandSet,
    /// Bands in which the roughness is synthesised (the paper's 50–5000 Hz; shorter wavelengths
    /// would be removed by the contact filter, which these spectra do not include).
    pub synthesis_bands: BandSet,
    /// Number of roughness realisations (seeds) averaged per point.
    pub seeds: usize,
    /// Base seed; point `i`, realisation `j` uses `derive_seed(derive_seed(base, i), j)`.
    pub base_seed: u64,
}

impl Default for StudyConfig {
    /// 65.536 kHz, 1 s recorded after 0.2 s, bands 50–5000 Hz, one seed.
    fn default() -> Self {
        Self {
            sample_rate_hz: 65_536.0,
            duration_s: 1.0,
            settle_s: 0.2,
            bands: BandSet::rolling_noise(),
            synthesis_bands: BandSet::rolling_noise(),
            seeds: 1,
            base_seed: 2024,
        }
    }
}

/// One point of a study: a roughness spectrum at a load and a speed.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyCase {
    /// The roughness (wavelength bands).
    pub spectrum: RoughnessSpectrum,
    /// Static wheel load, N.
    pub load_n: f64,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
}

/// The outcome of one study point.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyResult {
    /// Static wheel load, N.
    pub load_n: f64,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// r.m.s. roughness over 250–5000 Hz, m.
    pub r_rms_m: f64,
    /// Static contact deflection `d0`, m.
    pub static_deflection_m: f64,
    /// Non-linear force band spectrum (energy average over the seeds), dB re 1 N.
    pub nonlinear: BandSpectrum,
    /// Linear force band spectrum (energy average over the seeds), dB re 1 N.
    pub linear: BandSpectrum,
    /// `L_nonlinear − L_linear` per band, dB.
    pub difference_db: Vec<f64>,
    /// Mean of `|difference|` over the bands, dB.
    pub mean_abs_difference_db: f64,
    /// Standard deviation over the seeds of the per-seed mean `|difference|`, dB (0 for one seed).
    pub mean_abs_difference_spread_db: f64,
    /// Fraction of time with `F = 0` in the non-linear model (mean over seeds).
    pub contact_loss_fraction: f64,
    /// Standard deviation over the seeds of the contact-loss fraction.
    pub contact_loss_spread: f64,
    /// Largest non-linear force over the seeds, as a multiple of the load.
    pub peak_force_ratio: f64,
}

impl StudyResult {
    /// `r_rms / d0`.
    pub fn ratio(&self) -> f64 {
        self.r_rms_m / self.static_deflection_m
    }
}

/// A well-mixed seed for item `index` of a run with base seed `base` (SplitMix64), so that
/// sweeps run in any order or in parallel give the same results.
pub fn derive_seed(base: u64, index: u64) -> u64 {
    let mut z = base.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index.wrapping_add(1)));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs the non-linear (Hertz) and linear (eq. 2) time-domain models on the same roughness.
///
/// ```
/// use wheelrail::roughness::PaperRoughness;
/// use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
/// use wheelrail::{presets, wheel::RigidWheel};
/// let config = StudyConfig { duration_s: 0.25, settle_s: 0.05, sample_rate_hz: 32_768.0, ..StudyConfig::default() };
/// let study = RoughnessStudy::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), config);
/// let v = 120.0 / 3.6;
/// let case = StudyCase { spectrum: PaperRoughness::Moderate.spectrum(v).unwrap(), load_n: 100e3, speed_m_per_s: v };
/// let r = study.run_case(&case, 0).unwrap();
/// assert!(r.mean_abs_difference_db < 0.5); // 7.6 µm at 100 kN: linear is fine
/// ```
#[derive(Debug, Clone)]
pub struct RoughnessStudy<W, T> {
    /// The wheel (the paper uses a mass for the roughness study).
    pub wheel: W,
    /// The time-domain track.
    pub track: T,
    /// The Hertzian contact.
    pub hertz: Hertz,
    /// Shared settings.
    pub config: StudyConfig,
}

impl<W: WheelModel + Clone, T: TrackModel + Clone> RoughnessStudy<W, T> {
    /// A study of these models.
    pub fn new(wheel: W, track: T, hertz: Hertz, config: StudyConfig) -> Self {
        Self {
            wheel,
            track,
            hertz,
            config,
        }
    }

    fn check(&self) -> Result<usize> {
        let c = &self.config;
        validate::positive("sample_rate_hz", c.sample_rate_hz)?;
        validate::positive("duration_s", c.duration_s)?;
        validate::non_negative("settle_s", c.settle_s)?;
        if c.seeds == 0 {
            return Err(Error::InvalidInput {
                name: "seeds",
                reason: "must be at least 1".into(),
            });
        }
        let n = (c.duration_s * c.sample_rate_hz).round() as usize;
        check_bands_resolved(n, c.sample_rate_hz, c.bands)?;
        Ok(n)
    }

    /// Runs point `index` of a study (the index sets its seeds).
    ///
    /// # Errors
    /// Bands the sample rate or duration cannot resolve, invalid load or speed, failing runs.
    pub fn run_case(&self, case: &StudyCase, index: usize) -> Result<StudyResult> {
        let n = self.check()?;
        let c = &self.config;
        let w = validate::positive("load_n", case.load_n)?;
        let v = validate::positive("speed_m_per_s", case.speed_m_per_s)?;
        let d0 = self.hertz.static_compression(w)?;
        let lin = LinearContact::about(&self.hertz, w)?;
        let settings = RunSettings::new(w, c.sample_rate_hz, n as f64 / c.sample_rate_hz)
            .with_settling(c.settle_s);
        let nl_solver = InteractionSolver::new(
            self.wheel.clone(),
            self.track.clone(),
            self.hertz,
            Rk4::default(),
        );
        let lin_solver =
            InteractionSolver::new(self.wheel.clone(), self.track.clone(), lin, Rk4::default());
        let point_seed = derive_seed(c.base_seed, index as u64);
        let mut nl_ms = vec![0.0; c.bands.len()];
        let mut lin_ms = vec![0.0; c.bands.len()];
        let (mut diffs, mut losses) = (Vec::new(), Vec::new());
        let mut peak = 0.0f64;
        for s in 0..c.seeds {
            let synth = Synthesis::new(v, c.sample_rate_hz, n, derive_seed(point_seed, s as u64))
                .with_bands(c.synthesis_bands);
            let r = case.spectrum.synthesize(&synth)?;
            let a = nl_solver.run(&r, &settings)?;
            let b = lin_solver.run(&r, &settings)?;
            let (fa, fb) = (
                a.force_band_spectrum(c.bands)?,
                b.force_band_spectrum(c.bands)?,
            );
            let d = fa.difference_db(&fb)?;
            diffs.push(d.iter().map(|x| x.abs()).sum::<f64>() / d.len() as f64);
            losses.push(a.contact_loss_fraction());
            peak = peak.max(a.peak_force_n() / w);
            for (acc, m) in nl_ms.iter_mut().zip(fa.mean_squares()) {
                *acc += m / c.seeds as f64;
            }
            for (acc, m) in lin_ms.iter_mut().zip(fb.mean_squares()) {
                *acc += m / c.seeds as f64;
            }
        }
        let nonlinear = BandSpectrum::from_mean_squares(c.bands, nl_ms, Reference::Force)?;
        let linear = BandSpectrum::from_mean_squares(c.bands, lin_ms, Reference::Force)?;
        let difference_db = nonlinear.difference_db(&linear)?;
        let mean_abs_difference_db =
            difference_db.iter().map(|x| x.abs()).sum::<f64>() / difference_db.len() as f64;
        Ok(StudyResult {
            load_n: w,
            speed_m_per_s: v,
            r_rms_m: case.spectrum.rms_m(v, 250.0, 5000.0)?,
            static_deflection_m: d0,
            nonlinear,
            linear,
            difference_db,
            mean_abs_difference_db,
            mean_abs_difference_spread_db: std_dev(&diffs),
            contact_loss_fraction: losses.iter().sum::<f64>() / losses.len() as f64,
            contact_loss_spread: std_dev(&losses),
            peak_force_ratio: peak,
        })
    }

    /// Runs every case serially, point `i` with index `i`.
    ///
    /// # Errors
    /// The first failing point's error.
    pub fn sweep_serial(&self, cases: &[StudyCase]) -> Result<Vec<StudyResult>> {
        cases
            .iter()
            .enumerate()
            .map(|(i, c)| self.run_case(c, i))
            .collect()
    }

    /// Runs every case, on a rayon pool with the `parallel` feature (serially otherwise); the
    /// results equal [`RoughnessStudy::sweep_serial`]'s exactly.
    ///
    /// # Errors
    /// The first failing point's error.
    pub fn sweep(&self, cases: &[StudyCase]) -> Result<Vec<StudyResult>>
    where
        W: Send + Sync,
        T: Send + Sync,
    {
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            cases
                .par_iter()
                .enumerate()
                .map(|(i, c)| self.run_case(c, i))
                .collect()
        }
        #[cfg(not(feature = "parallel"))]
        {
            self.sweep_serial(cases)
        }
    }
}

fn std_dev(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

/// The advisor's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Advice {
    /// r.m.s. roughness over 250–5000 Hz, m.
    pub r_rms_m: f64,
    /// Static contact deflection `d0`, m.
    pub static_deflection_m: f64,
    /// `r_rms / d0`.
    pub ratio: f64,
    /// r.m.s. fluctuating contact force of the linear model over the bands, N.
    pub force_rms_n: f64,
    /// Probability of `W + ΔF ≤ 0` for a Gaussian `ΔF` of that r.m.s.: the expected fraction of
    /// time in loss of contact.
    pub contact_loss_probability: f64,
    /// The verdict.
    pub verdict: Verdict,
}

impl Advice {
    /// Whether the advisor expects the linear model to be within 1 dB on average over the bands
    /// (any verdict but [`Verdict::NonLinearRequired`]).
    pub fn linear_within_1_db(&self) -> bool {
        self.verdict != Verdict::NonLinearRequired
    }
}

/// The linear-validity advisor (beyond the paper): from a roughness spectrum, speed and load, and
/// the receptances of the models, predicts whether the linear model is adequate.
///
/// It uses the paper's findings (§2.3–2.4): differences are small for `r_rms/d0 < 1/3`, grow
/// considerably above 1/2, and follow the onset of contact loss. The contact-loss probability
/// comes from the linear model's force variance `σ_F² = Σ r²_i ⟨|1/S|²⟩_i` over `bands`,
/// assuming a Gaussian fluctuation: `P = Φ(−W/σ_F)`.
///
/// ```
/// use wheelrail::roughness::PaperRoughness;
/// use wheelrail::spectrum::BandSet;
/// use wheelrail::study::{advise, Verdict};
/// use wheelrail::{presets, wheel::RigidWheel};
/// let v = 120.0 / 3.6;
/// let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
/// let a = advise(&PaperRoughness::Extreme.spectrum(v).unwrap(), v, 10e3, &wheel, &track, &presets::hertz(), BandSet::rolling_noise()).unwrap();
/// assert_eq!(a.verdict, Verdict::NonLinearRequired);
/// ```
///
/// # Errors
/// Non-positive load or speed.
pub fn advise(
    spectrum: &RoughnessSpectrum,
    speed_m_per_s: f64,
    load_n: f64,
    wheel: &dyn Receptance,
    track: &dyn Receptance,
    hertz: &Hertz,
    bands: BandSet,
) -> Result<Advice> {
    let d0 = hertz.static_compression(load_n)?;
    let k_h = hertz.linear_stiffness(load_n)?;
    let coupling = LinearCoupling::new(wheel, track, k_h)?;
    let r_rms = spectrum.rms_m(speed_m_per_s, 250.0, 5000.0)?;
    let force = coupling.force_spectrum(&spectrum.to_frequency_bands(speed_m_per_s, bands)?)?;
    let sigma = force.rms();
    let p = 0.5 * erfc(load_n / (sigma * std::f64::consts::SQRT_2));
    let ratio = r_rms / d0;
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
        ratio,
        force_rms_n: sigma,
        contact_loss_probability: p,
        verdict,
    })
}

/// Complementary error function: the Taylor series of erf below x = 2, the continued fraction
/// of erfc above (tested to 1e-10 relative against reference values from 0 to 5).
pub(crate) fn erfc(x: f64) -> f64 {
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
    } else {
        // continued fraction (Lentz): erfc x = e^{−x²}/√π · 1/(x + 1/2/(x + 1/(x + 3/2/(x + …))))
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
    }

    #[test]
    fn seeds_are_distinct_and_stable() {
        assert_eq!(derive_seed(1, 0), derive_seed(1, 0));
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
        assert_ne!(derive_seed(1, 0), derive_seed(2, 0));
    }
}
