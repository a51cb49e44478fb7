//! Structured warnings: conditions a computation was allowed to run under but that its user
//! should know of, returned with the result (the library never prints).
//!
//! Each check is a plain function of the inputs (or of a finished record), so that a caller who
//! assembles a run by hand gets the same warnings a [`Scenario`](crate::scenario) gets:
//!
//! | check | warns when |
//! |---|---|
//! | [`band_coverage`] | a band's wavelength `V/f` lies outside the roughness table (the band then carries no roughness) |
//! | [`profile_excitation`] | a profile ends before the run does (it holds its last value beyond), or its spacing is coarser than a quarter of the contact-patch length |
//! | [`history_excitation`] | a periodic history is shorter than the run (it repeats) |
//! | (scenarios) | a paper roughness case is rescaled at the run's speed ([`Diagnostic::RoughnessRescaledWithSpeed`]) |
//! | [`sampled_peak`] | the curvature of the recorded force at its peak says that the true peak may lie more than 0.2 % of the force fluctuation above the largest sample: the sample rate is too low for the impact |
//! | [`undecayed_end`] | the record ends before an impact's response has decayed (the last 5 ms hold more than 10 % of the largest fluctuation): its spectra and sound energy include the cut |
//!
//! ```
//! use wheelrail::diagnostics::{band_coverage, Diagnostic};
//! use wheelrail::roughness::RoughnessSpectrum;
//! use wheelrail::spectrum::BandSet;
//! // a table from 100 mm to 10 mm: at 22 m/s it reaches 220 Hz … 2.2 kHz only
//! let table = RoughnessSpectrum::new(vec![0.1, 0.05, 0.02, 0.01], vec![0.0; 4])?;
//! let warnings = band_coverage(&table, 22.0, BandSet::new(100.0, 5000.0)?)?;
//! let missing: Vec<f64> = warnings
//!     .iter()
//!     .filter_map(|w| match w {
//!         Diagnostic::BandNotCovered { band_hz, .. } => Some(*band_hz),
//!         _ => None,
//!     })
//!     .collect();
//! assert_eq!(missing, vec![100.0, 125.0, 160.0, 200.0, 2500.0, 3150.0, 4000.0, 5000.0]);
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::error::Result;
use crate::excitation::ProfileAtSpeed;
use crate::roughness::{RoughnessHistory, RoughnessSpectrum};
use crate::solver::RunSettings;
use crate::spectrum::BandSet;
use std::fmt;

/// Estimated worst-case shortfall of a sampled peak (as a fraction of the peak fluctuation
/// `F_max − W`) above which [`sampled_peak`] warns.
pub const PEAK_SHORTFALL_LIMIT: f64 = 2e-3;

/// A structured warning.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum Diagnostic {
    /// The roughness table does not reach the wavelength of a band at the speed: the band
    /// carries no roughness (and no force from it).
    #[non_exhaustive]
    BandNotCovered {
        /// Nominal band centre, Hz.
        band_hz: f64,
        /// Its wavelength `V/f`, m.
        wavelength_m: f64,
    },
    /// The excitation ends before the run does: a profile keeps its last value beyond its end,
    /// a periodic history repeats.
    #[non_exhaustive]
    ExcitationShorterThanRun {
        /// When the excitation ends, s from the start of the run (settling included).
        excitation_end_s: f64,
        /// When the run ends, s.
        run_end_s: f64,
    },
    /// The profile's sample spacing is coarser than a quarter of the contact-patch length: the
    /// wavelengths that the patch still passes are not represented.
    #[non_exhaustive]
    ProfileSpacingCoarse {
        /// The spacing, m.
        spacing_m: f64,
        /// The contact-patch length `2a` along the rail, m.
        patch_length_m: f64,
    },
    /// One of the paper's roughness cases rescaled at this speed to its r.m.s. over
    /// 250–5000 Hz (paper Figs 4–5): in a speed sweep `r_rms/d₀` stays constant, which a
    /// physical rail does not do (use a fixed spectrum for that).
    #[non_exhaustive]
    RoughnessRescaledWithSpeed {
        /// The case.
        case: crate::roughness::PaperRoughness,
        /// The speed, m/s.
        speed_m_per_s: f64,
        /// The r.m.s. it is rescaled to, m.
        r_rms_m: f64,
    },
    /// The recorded force peak may fall between samples: the parabola through the three
    /// samples around the maximum, with its vertex half a sample away (the worst placement),
    /// peaks higher by `shortfall_n`. The sample rate is too low for the impact. This is an
    /// estimate from the samples, not a bound: a feature narrower than a sample is not seen,
    /// and the integrator's own error at that step comes on top.
    #[non_exhaustive]
    SampledPeakLow {
        /// The sample rate, Hz.
        sample_rate_hz: f64,
        /// The largest recorded force, N.
        peak_force_n: f64,
        /// The estimated worst-case shortfall of the peak, N.
        shortfall_n: f64,
    },
    /// The record ends before the force's response to an impact has decayed: the last
    /// [`UNDECAYED_WINDOW_S`] of the record still hold more than [`UNDECAYED_LIMIT`] of its
    /// largest fluctuation. The record's spectra treat it as periodic, so the cut adds energy
    /// that is not the event's (more than 0.5 dB to a joint's sound energy 5 ms before the end,
    /// 2 dB 2 ms before it, tests/it/defects.rs): lengthen the record after the impact.
    #[non_exhaustive]
    ImpactNotDecayed {
        /// The largest `|F − W|` over the record's last [`UNDECAYED_WINDOW_S`], N.
        end_fluctuation_n: f64,
        /// The largest `|F − W|` over the record, N.
        peak_fluctuation_n: f64,
    },
    /// Sound from a random roughness without a contact filter: wavelengths shorter than the
    /// contact patch (about 10–15 mm long) excite the wheel and rail less than a point contact
    /// says, so the sound above `V / 10 mm` is overestimated, increasingly with speed (the
    /// paper's §6; its own roughness cases are filtered already and give no warning).
    #[non_exhaustive]
    NoContactFilter {
        /// The speed, m/s.
        speed_m_per_s: f64,
        /// `V / 10 mm`, Hz: above it the filter matters.
        from_hz: f64,
    },
    /// A frequency-domain contact filter on an impact (a flat, a joint, a measured profile):
    /// during an impact the patch length varies, so a filter for the static patch is only an
    /// approximation (the paper's §6 asks for a time-domain, mattress contact there).
    FrequencyFilterOnImpact,
    /// The rail radiation of an Euler–Bernoulli rail in bands where it departs from the
    /// Timoshenko rail on the same foundation: without shear deformation and rotary inertia its
    /// decay rate differs (on the standard track it falls below 0.8 dB/m from about 1.15 kHz,
    /// where the Timoshenko rail keeps 0.88–1.42 dB/m up to 5 kHz) and so does its point
    /// receptance, so the rail's sound power is in error — for a joint on the standard track
    /// 2.5–3.5 dB too high in the 1–3.15 kHz bands, 1.4 dB at 4 kHz, 0.1 dB at 5 kHz
    /// (tests/it/defects.rs). Use the Timoshenko rail for radiation.
    #[non_exhaustive]
    EulerBernoulliRadiation {
        /// The first band of the departure, Hz (nominal).
        from_hz: f64,
        /// Its last band, Hz (nominal).
        to_hz: f64,
        /// The largest `10 log₁₀(Δ_Timoshenko / Δ_EB)` in magnitude over those bands, with its
        /// sign, dB: positive where the Euler–Bernoulli rail decays too little (radiates too
        /// much).
        decay_deficit_db: f64,
    },
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Diagnostic::BandNotCovered {
                band_hz,
                wavelength_m,
            } => write!(
                f,
                "the roughness table does not reach the {band_hz} Hz band (wavelength {wavelength_m:.4e} m): the band carries no roughness"
            ),
            Diagnostic::ExcitationShorterThanRun {
                excitation_end_s,
                run_end_s,
            } => write!(
                f,
                "the excitation ends at {excitation_end_s:.4e} s but the run lasts until {run_end_s:.4e} s"
            ),
            Diagnostic::ProfileSpacingCoarse {
                spacing_m,
                patch_length_m,
            } => write!(
                f,
                "profile spacing {spacing_m:.3e} m is coarser than a quarter of the contact patch ({patch_length_m:.3e} m long)"
            ),
            Diagnostic::RoughnessRescaledWithSpeed {
                case,
                speed_m_per_s,
                r_rms_m,
            } => write!(
                f,
                "the {} roughness is rescaled to r_rms = {r_rms_m:.3e} m over 250–5000 Hz at {speed_m_per_s:.4e} m/s (the paper's study); fix it at one speed for a physical surface",
                case.name()
            ),
            Diagnostic::SampledPeakLow {
                sample_rate_hz,
                peak_force_n,
                shortfall_n,
            } => write!(
                f,
                "at {sample_rate_hz:.4e} Hz the recorded peak {peak_force_n:.5e} N may be low by up to about {shortfall_n:.3e} N (its curvature over one sample): raise the sample rate"
            ),
            Diagnostic::ImpactNotDecayed {
                end_fluctuation_n,
                peak_fluctuation_n,
            } => write!(
                f,
                "the record ends before the impact's response has decayed (|F − W| reaches {end_fluctuation_n:.3e} N in its last {} ms, against {peak_fluctuation_n:.3e} N at most): its spectra, sound power and sound energy include the cut; lengthen the record after the impact",
                1e3 * UNDECAYED_WINDOW_S
            ),
            Diagnostic::NoContactFilter {
                speed_m_per_s,
                from_hz,
            } => write!(
                f,
                "sound from a random roughness without a contact filter: above about {from_hz:.0} Hz (wavelengths below 10 mm at {speed_m_per_s:.4e} m/s) it is overestimated; set outputs.sound.filter (e.g. cnossos)"
            ),
            Diagnostic::FrequencyFilterOnImpact => write!(
                f,
                "a frequency-domain contact filter on an impact is an approximation: the contact patch varies during the impact"
            ),
            Diagnostic::EulerBernoulliRadiation {
                from_hz,
                to_hz,
                decay_deficit_db,
            } => write!(
                f,
                "an Euler–Bernoulli rail radiates in the {from_hz:.0}–{to_hz:.0} Hz bands, where its decay rate departs from the Timoshenko rail's by up to {decay_deficit_db:+.1} dB (10 log10 of their ratio; positive: it decays too little), so its rail sound power is in error; use the Timoshenko rail for radiation"
            ),
        }
    }
}

/// How far below the Timoshenko rail's the decay rate of an Euler–Bernoulli rail may fall,
/// as `10 log₁₀(Δ_T / Δ_EB)` in dB, before [`euler_bernoulli_radiation`] warns.
pub const EB_DEPARTURE_DB: f64 = 1.0;

/// Checks a track used for rail radiation over `bands`: for a rail without shear deformation
/// ([`WaveguideTrack::timoshenko_counterpart`](crate::track::WaveguideTrack::timoshenko_counterpart)
/// is `Some`: the Euler–Bernoulli rail), [`Diagnostic::EulerBernoulliRadiation`] for the first
/// run of at least three consecutive bands (all the bands, when there are fewer) in which its
/// decay rate differs from the Timoshenko rail's by more than [`EB_DEPARTURE_DB`], the same
/// way in each.
/// The standard track departs from the 1 kHz band to 5 kHz (deficits 1.2–4.7 dB); a single
/// band just over the threshold (250 Hz, 1.02 dB) is not a departure.
///
/// ```
/// use wheelrail::diagnostics::{euler_bernoulli_radiation, Diagnostic};
/// use wheelrail::spectrum::BandSet;
/// use wheelrail::track::{EulerBernoulliTrack, TimoshenkoTrack};
/// let (eb, bands) = (EulerBernoulliTrack::standard(), BandSet::new(100.0, 5000.0)?);
/// let d = euler_bernoulli_radiation(&eb, bands);
/// assert!(matches!(d, Some(Diagnostic::EulerBernoulliRadiation { from_hz, to_hz, .. })
///     if from_hz == 1000.0 && to_hz == 5000.0));
/// assert!(euler_bernoulli_radiation(&TimoshenkoTrack::standard(), bands).is_none());
/// // below 800 Hz the two rails agree (one band, 250 Hz, just over 1 dB)
/// assert!(euler_bernoulli_radiation(&eb, BandSet::new(10.0, 800.0)?).is_none());
/// // bands beyond the Timoshenko rail's second cut-on (where it decays less) do not hide it
/// use wheelrail::track::{Foundation, Rail};
/// let lossless = EulerBernoulliTrack::new(
///     Rail::builder().loss_factor(0.0).build()?,
///     Foundation::standard_ballasted(),
/// )?;
/// let d = euler_bernoulli_radiation(&lossless, BandSet::new(1000.0, 20_000.0)?);
/// assert!(matches!(d, Some(Diagnostic::EulerBernoulliRadiation { from_hz, to_hz, decay_deficit_db, .. })
///     if from_hz == 1000.0 && to_hz == 5000.0 && decay_deficit_db > 4.0));
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub fn euler_bernoulli_radiation(
    track: &dyn crate::track::WaveguideTrack,
    bands: BandSet,
) -> Option<Diagnostic> {
    let timoshenko = track.timoshenko_counterpart()?;
    use crate::track::WaveguideTrack as _;
    let deficit: Vec<(f64, f64)> = bands
        .bands()
        .map(|b| {
            let w = 2.0 * std::f64::consts::PI * b.center_hz();
            let ratio = timoshenko.decay_rate_db_per_m(w) / track.decay_rate_db_per_m(w);
            (b.nominal_hz(), 10.0 * ratio.log10())
        })
        .collect();
    let departs = |d: f64| d.is_finite() && d.abs() > EB_DEPARTURE_DB;
    let min_run = deficit.len().min(3);
    let mut k = 0;
    while k < deficit.len() {
        if !departs(deficit[k].1) {
            k += 1;
            continue;
        }
        // a run keeps one sign: the Euler–Bernoulli rail decays too little, or too much
        let positive = deficit[k].1 > 0.0;
        let end = (k..deficit.len())
            .find(|&j| !departs(deficit[j].1) || (deficit[j].1 > 0.0) != positive)
            .unwrap_or(deficit.len());
        if end - k >= min_run.max(1) {
            let run = &deficit[k..end];
            let worst = run
                .iter()
                .map(|r| r.1)
                .fold(0.0, |a: f64, d| if d.abs() > a.abs() { d } else { a });
            return Some(Diagnostic::EulerBernoulliRadiation {
                from_hz: run[0].0,
                to_hz: run[run.len() - 1].0,
                decay_deficit_db: worst,
            });
        }
        k = end;
    }
    None
}

/// The bands of `bands` whose wavelength `V/f` at `speed_m_per_s` the table `spectrum` does
/// not reach.
///
/// # Errors
/// A speed outside [`SPEED_M_PER_S`](crate::limits::SPEED_M_PER_S).
pub fn band_coverage(
    spectrum: &RoughnessSpectrum,
    speed_m_per_s: f64,
    bands: BandSet,
) -> Result<Vec<Diagnostic>> {
    crate::error::validate::in_limits(
        "speed_m_per_s",
        speed_m_per_s,
        &crate::limits::SPEED_M_PER_S,
    )?;
    Ok(bands
        .bands()
        .filter_map(|b| {
            let lambda = speed_m_per_s / b.center_hz();
            spectrum.level_at_wavelength_db(lambda).is_none().then_some(
                Diagnostic::BandNotCovered {
                    band_hz: b.nominal_hz(),
                    wavelength_m: lambda,
                },
            )
        })
        .collect())
}

/// Checks a profile excitation against a run: its end against the run's end, its spacing
/// against the contact-patch length `patch_length_m` (m; e.g.
/// `2 ×` [`ContactPatch::semi_axis_rolling_m`](crate::contact::ContactPatch::semi_axis_rolling_m)).
pub fn profile_excitation(
    profile: &ProfileAtSpeed,
    settings: &RunSettings,
    patch_length_m: f64,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let run_end_s = settings.settle_s() + settings.duration_s();
    let end = profile.end_time_s();
    if end < run_end_s {
        out.push(Diagnostic::ExcitationShorterThanRun {
            excitation_end_s: end,
            run_end_s,
        });
    }
    let spacing_m = profile.profile().spacing_m();
    if spacing_m > 0.25 * patch_length_m {
        out.push(Diagnostic::ProfileSpacingCoarse {
            spacing_m,
            patch_length_m,
        });
    }
    out
}

/// Checks any excitation against a run: [`Diagnostic::ExcitationShorterThanRun`] when its
/// record ([`Excitation::end_time_s`](crate::excitation::Excitation::end_time_s)) ends before
/// the run does.
///
/// ```
/// use wheelrail::defect::{Passage, WheelFlat};
/// use wheelrail::diagnostics::{excitation_end, Diagnostic};
/// use wheelrail::solver::RunSettings;
/// let pass = Passage::builder().speed_m_per_s(20.0).build()?; // 0.1 s of input
/// let flat = WheelFlat::builder().depth_m(1e-3).wheel_radius_m(0.46).build()?.excitation(&pass)?;
/// let run = RunSettings::builder().preload_n(1e5).sample_rate_hz(20_000.0).duration_s(0.5).build()?;
/// assert!(matches!(excitation_end(&flat, &run)[..], [Diagnostic::ExcitationShorterThanRun { .. }]));
/// # Ok::<(), wheelrail::Error>(())
/// ```
pub fn excitation_end<E: crate::excitation::Excitation + ?Sized>(
    excitation: &E,
    settings: &RunSettings,
) -> Vec<Diagnostic> {
    let run_end_s = settings.settle_s() + settings.duration_s();
    match excitation.end_time_s() {
        Some(end) if end < run_end_s * (1.0 - 1e-12) => {
            vec![Diagnostic::ExcitationShorterThanRun {
                excitation_end_s: end,
                run_end_s,
            }]
        }
        _ => Vec::new(),
    }
}

/// Checks a periodic history against a run: it repeats if shorter.
pub fn history_excitation(history: &RoughnessHistory, settings: &RunSettings) -> Vec<Diagnostic> {
    let run_end_s = settings.settle_s() + settings.duration_s();
    let end = history.samples().len() as f64 / history.sample_rate_hz();
    if end < run_end_s * (1.0 - 1e-12) {
        vec![Diagnostic::ExcitationShorterThanRun {
            excitation_end_s: end,
            run_end_s,
        }]
    } else {
        Vec::new()
    }
}

/// The end of a record [`undecayed_end`] looks at, s (at most the record's last tenth).
pub const UNDECAYED_WINDOW_S: f64 = 5e-3;
/// The fraction of a record's largest force fluctuation above which [`undecayed_end`] warns.
pub const UNDECAYED_LIMIT: f64 = 0.1;

/// Checks that a recorded force has decayed by the record's end: warns
/// ([`Diagnostic::ImpactNotDecayed`]) when the largest `|F − W|` over the last
/// [`UNDECAYED_WINDOW_S`] (at most the last tenth of the record, at least one sample) exceeds
/// [`UNDECAYED_LIMIT`] of the largest `|F − W|` of the record. Calibrated on a joint's impact at
/// 50 km/h (mass–spring wheel, fitted track, 40.96 kHz, 0.125 s record; tests/it/defects.rs): it
/// warns for the impact 15 ms or less before the end (its sound energy then too high by up to
/// 2 dB and more), not 20 ms or more (within 0.1 dB of the event's). A fluctuation below 10⁻⁶
/// of the force is not checked.
pub fn undecayed_end(force_n: &[f64], sample_rate_hz: f64, preload_n: f64) -> Option<Diagnostic> {
    if force_n.len() < 2 || !(sample_rate_hz > 0.0) {
        return None;
    }
    let fl = |f: &f64| (f - preload_n).abs();
    let peak = force_n
        .iter()
        .map(fl)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let window = ((UNDECAYED_WINDOW_S * sample_rate_hz).ceil() as usize)
        .min(force_n.len() / 10)
        .max(1);
    let end = force_n[force_n.len() - window..]
        .iter()
        .map(fl)
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let floor = 1e-6 * preload_n.abs().max(peak);
    (peak > floor && end > UNDECAYED_LIMIT * peak).then_some(Diagnostic::ImpactNotDecayed {
        end_fluctuation_n: end,
        peak_fluctuation_n: peak,
    })
}

/// Checks a recorded force for a peak that may fall between samples: with `κ = F[i−1] − 2F[i] +
/// F[i+1]` the second difference at the largest sample, a parabola with its vertex half a
/// sample away peaks `−κ/8` above the samples. Warns when that exceeds [`PEAK_SHORTFALL_LIMIT`]
/// of `F_max − W`. For a sinusoid of frequency `f` this is `sin²(πf/f_s)/2` of its amplitude
/// (the true worst case is `1 − cos(πf/f_s)`; the two agree to a factor `cos²(πf/2f_s)`), so
/// the warning comes below about `f_s ≈ 50 f`. A swing below 10⁻⁶ of the force (rounding noise
/// about a constant force) is not checked.
pub fn sampled_peak(force_n: &[f64], sample_rate_hz: f64, preload_n: f64) -> Option<Diagnostic> {
    let (i, &peak) = force_n
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if i == 0 || i + 1 >= force_n.len() {
        return None;
    }
    let curvature = force_n[i - 1] - 2.0 * peak + force_n[i + 1];
    let shortfall = -curvature / 8.0;
    let swing = peak - preload_n;
    // a swing of rounding noise about a constant force is no impact
    let floor = 1e-6 * preload_n.abs().max(peak.abs());
    (swing > floor && shortfall > PEAK_SHORTFALL_LIMIT * swing && shortfall.is_finite()).then_some(
        Diagnostic::SampledPeakLow {
            sample_rate_hz,
            peak_force_n: peak,
            shortfall_n: shortfall,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled cosine of known crest: the estimate is the worst-case miss to the stated
    /// factor, and the warning comes where the estimate passes the limit.
    #[test]
    fn sampled_peak_estimates_the_worst_crest_shortfall() {
        use std::f64::consts::PI;
        let (f, w, amp) = (1000.0f64, 1e5, 2e4);
        for fs in [4e3f64, 8e3, 16e3, 32e3, 45e3, 64e3, 128e3] {
            for offset in [0.0, 0.25, 0.5] {
                // one period, its crest near the middle
                let n = (fs / f).round() as usize + 1;
                let t0 = ((n / 2) as f64 + offset) / fs;
                let x: Vec<f64> = (0..n)
                    .map(|i| w + amp * (2.0 * PI * f * (i as f64 / fs - t0)).cos())
                    .collect();
                let worst = amp * (1.0 - (PI * f / fs).cos());
                let factor = (PI * f / (2.0 * fs)).cos().powi(2);
                let estimate = amp * (PI * f / fs).sin().powi(2) / 2.0;
                // the estimate with the crest on a sample, close to the worst case
                assert!(
                    estimate <= worst * (1.0 + 1e-12) && estimate >= factor * worst * (1.0 - 1e-12)
                );
                match sampled_peak(&x, fs, w) {
                    Some(Diagnostic::SampledPeakLow { shortfall_n, .. }) => {
                        assert!(estimate > PEAK_SHORTFALL_LIMIT * amp * 0.99, "fs {fs}");
                        // off the crest by θ ≤ πf/f_s, the curvature is cos θ of the crest's
                        let low = estimate * (PI * f / fs).cos() * (1.0 - 1e-9);
                        assert!(
                            shortfall_n >= low && shortfall_n <= estimate * (1.0 + 1e-9),
                            "fs {fs}: {shortfall_n} vs {estimate}"
                        );
                    }
                    None => assert!(
                        estimate * (PI * f / fs).cos() < PEAK_SHORTFALL_LIMIT * amp * 1.01,
                        "fs {fs}"
                    ),
                    Some(other) => panic!("{other:?}"),
                }
            }
        }
    }
}
