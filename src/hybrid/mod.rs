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
//!
//! # Contact filters: which excitation gets which
//! The contact patch (about 10–15 mm long) averages the roughness across it; a point-contact
//! model leaves that out. The conventions, after the paper's §6, the same in scenario files
//! (`outputs.sound.filter`, docs/scenario.md) and here:
//!
//! | excitation | contact filter | why |
//! |---|---|---|
//! | the paper's roughness cases ([`PaperRoughness`](crate::roughness::PaperRoughness)) | none | their spectra are filtered already |
//! | a roughness spectrum of your own, a measured profile | one, on the roughness or the equivalent roughness ([`NoiseModel::with_filter`]: analytical, CNOSSOS-EU, or a mattress filter of profiles) | without one the sound above `V / 10 mm` is too high ([`Diagnostic::NoContactFilter`](crate::diagnostics::Diagnostic::NoContactFilter) in scenarios) |
//! | a wheel flat, a rail joint ([`impact_noise`]) | none by default | the patch varies during an impact: a frequency-domain filter is only an approximation ([`Diagnostic::FrequencyFilterOnImpact`](crate::diagnostics::Diagnostic::FrequencyFilterOnImpact) when one is set) |
//! | the mattress contact in the time domain ([`MattressContact`](crate::contact::MattressContact)) | none | the contact law sees the profile across the patch: it is the filter |
//!
//! Every sound output says which filter it applied ([`ImpactNoise::contact_filter`], a
//! scenario's `Summary::contact_filter` and the first line of its `sound_power.csv`).

use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::excitation::Excitation;
use crate::integrate::Integrator;
use crate::linear::LinearCoupling;
use crate::observe::Observer;
use crate::radiation::{NoiseModel, SoundPower};
use crate::solver::{ForceRecorder, InteractionSolver, PeakSummary, RunSettings};
use crate::spectrum::{BandSet, BandSpectrum, Reference};
use crate::track::TrackModel;
use crate::wheel::WheelModel;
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
/// let simple = LinearCoupling::from_contact(&wheel, &track, &presets::hertz(), 1e5)?;
/// let bands = BandSet::new(50.0, 5000.0)?;
/// let r = BandSpectrum::from_levels_db(bands, vec![10.0; 21], Reference::Displacement)?;
/// let f = simple.force_spectrum(&r)?;
/// let back = equivalent_roughness(&f, &simple)?;
/// assert!(back.difference_db(&r)?.iter().all(|d| d.abs() < 1e-9));
/// # Ok::<(), wheelrail::Error>(())
/// ```
///
/// # Errors
/// A force spectrum not in force units; a simple model whose response is not finite or is zero
/// in a band.
pub fn equivalent_roughness(force: &BandSpectrum, simple: &LinearCoupling) -> Result<BandSpectrum> {
    if force.reference() != Reference::Force {
        return Err(Error::input(
            "force",
            "must be a force spectrum (dB re 1 N)",
        ));
    }
    let bands = force.bands();
    let ms = bands
        .bands()
        .zip(force.mean_squares())
        .map(|(b, f2)| {
            let g = simple.band_average(b, |t| t.force_n_per_m)?;
            if !(g > 0.0) {
                return Err(Error::input(
                    "simple",
                    format!(
                        "its force response vanishes in the {} Hz band",
                        b.nominal_hz()
                    ),
                ));
            }
            Ok(f2 / g)
        })
        .collect::<Result<Vec<f64>>>()?;
    BandSpectrum::response_of(bands, ms, Reference::Displacement, "force")
}

/// The narrow-band equivalent roughness `R_eq(f) = −F(f) S(f)` of complex force lines (N) at
/// `frequencies_hz`, m.
///
/// # Errors
/// Length mismatch; non-finite or negative frequencies or non-finite force lines; a simple
/// model whose receptance is not finite at one of the frequencies.
pub fn equivalent_roughness_lines(
    frequencies_hz: &[f64],
    force_lines_n: &[Complex64],
    simple: &LinearCoupling,
) -> Result<Vec<Complex64>> {
    validate::finite_slice("frequencies_hz", frequencies_hz)?;
    validate::same_len("force_lines_n", force_lines_n.len(), frequencies_hz.len())?;
    frequencies_hz
        .iter()
        .zip(force_lines_n)
        .enumerate()
        .map(|(i, (f, x))| {
            validate::non_negative(&format!("frequencies_hz[{i}]"), *f)?;
            let r = -x * simple.total_receptance(2.0 * std::f64::consts::PI * f);
            if !(r.re.is_finite() && r.im.is_finite()) {
                return Err(Error::input(
                    "force_lines_n",
                    format!("line {i} at {f:e} Hz gives a non-finite equivalent roughness"),
                ));
            }
            Ok(r)
        })
        .collect()
}

/// What the detailed linear model predicts from the equivalent roughness.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HybridPrediction {
    equivalent_roughness: BandSpectrum,
    force: BandSpectrum,
    wheel: BandSpectrum,
    rail: BandSpectrum,
}

impl HybridPrediction {
    /// The equivalent roughness, dB re 1 µm.
    pub fn equivalent_roughness(&self) -> &BandSpectrum {
        &self.equivalent_roughness
    }
    /// Contact force in the detailed model, dB re 1 N.
    pub fn force(&self) -> &BandSpectrum {
        &self.force
    }
    /// Wheel displacement at the contact in the detailed model, dB re 1 µm.
    pub fn wheel(&self) -> &BandSpectrum {
        &self.wheel
    }
    /// Rail displacement in the detailed model, dB re 1 µm.
    pub fn rail(&self) -> &BandSpectrum {
        &self.rail
    }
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

/// The narrow-band lines of the fluctuating force `F − W` of a record and their band spectrum
/// (dB re 1 N), from one transform: the same spectrum as
/// [`Simulation::force_band_spectrum`](crate::solver::Simulation::force_band_spectrum), and the
/// lines [`NoiseModel::from_force_lines`] takes (what
/// [`NoiseModel::from_force_record`] would transform again).
pub(crate) struct ForceLines {
    pub frequencies_hz: Vec<f64>,
    pub mean_squares_n2: Vec<f64>,
    pub spectrum: BandSpectrum,
}

impl ForceLines {
    pub(crate) fn of(
        force_n: &[f64],
        sample_rate_hz: f64,
        preload_n: f64,
        bands: BandSet,
    ) -> Result<Self> {
        let fluct: Vec<f64> = force_n.iter().map(|f| f - preload_n).collect();
        crate::spectrum::check_bands_resolved(fluct.len(), sample_rate_hz, bands)?;
        let (frequencies_hz, mean_squares_n2) =
            crate::spectrum::narrowband_mean_squares(&fluct, sample_rate_hz)?;
        let spectrum =
            BandSpectrum::from_lines(&frequencies_hz, &mean_squares_n2, bands, Reference::Force)?;
        Ok(Self {
            frequencies_hz,
            mean_squares_n2,
            spectrum,
        })
    }
}

/// The outcome of [`impact_noise`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ImpactNoise {
    summary: PeakSummary,
    force: BandSpectrum,
    equivalent_roughness: BandSpectrum,
    sound: SoundPower,
    record_s: f64,
    contact_filter: Option<String>,
    diagnostics: Vec<crate::diagnostics::Diagnostic>,
}

impl ImpactNoise {
    /// The contact filter the detailed model applied
    /// ([`ContactFilter::describe`](crate::contact::filter::ContactFilter::describe)), `None`
    /// for none — the default for an impact (module docs).
    pub fn contact_filter(&self) -> Option<&str> {
        self.contact_filter.as_deref()
    }
    /// Peak force, minimum force and loss of contact of the non-linear simple model.
    pub fn summary(&self) -> &PeakSummary {
        &self.summary
    }
    /// The simple model's contact-force spectrum (`F − W`, dB re 1 N, mean over the record).
    pub fn force(&self) -> &BandSpectrum {
        &self.force
    }
    /// The equivalent roughness (dB re 1 µm, band form).
    pub fn equivalent_roughness(&self) -> &BandSpectrum {
        &self.equivalent_roughness
    }
    /// The sound power of the detailed model (mean over the record).
    pub fn sound(&self) -> &SoundPower {
        &self.sound
    }
    /// The record length the powers are averaged over, s.
    pub fn record_s(&self) -> f64 {
        self.record_s
    }
    /// The warnings of the record: a peak between samples
    /// ([`sampled_peak`](crate::diagnostics::sampled_peak)), a record that ends before the
    /// impact's response has decayed ([`undecayed_end`](crate::diagnostics::undecayed_end): the
    /// sound energy then includes the cut), a contact filter on the impact
    /// ([`Diagnostic::FrequencyFilterOnImpact`](crate::diagnostics::Diagnostic::FrequencyFilterOnImpact)),
    /// an Euler–Bernoulli rail radiating where it departs from the Timoshenko rail
    /// ([`euler_bernoulli_radiation`](crate::diagnostics::euler_bernoulli_radiation)).
    pub fn diagnostics(&self) -> &[crate::diagnostics::Diagnostic] {
        &self.diagnostics
    }
    /// The A-weighted sound energy of the event, dB(A) re 1 pJ: the mean power over the record
    /// times the record's length ([`SoundPower::energy_level_a_db`]). For a record that holds
    /// the whole event it does not depend on the record's length (lengthening the record 4×
    /// around one joint changes it by less than 0.1 dB, tests/it/defects.rs), unlike the mean
    /// power [`SoundPower::lwa_db`] of [`ImpactNoise::sound`].
    ///
    /// A record that ends before the impact's response has decayed gives too much energy (the
    /// cut adds some): [`ImpactNoise::diagnostics`] says so.
    ///
    /// # Errors
    /// A record outside 1 µs – 10⁶ s; silence (a sound power zero in every band).
    pub fn sound_energy_a_db(&self) -> Result<f64> {
        self.sound.energy_level_a_db(self.record_s)
    }
    /// The A-weighted equivalent sound power level of the event's energy spread over
    /// `averaging_s` (s; the paper's window for joints, the passage of a joint spacing, a train):
    /// `L_EA − 10 log₁₀(averaging_s / 1 s)`, dB(A) re 1 pW. Over the record itself it is the
    /// record's mean [`SoundPower::lwa_db`].
    ///
    /// # Errors
    /// A record or an averaging time outside 1 µs – 10⁶ s; silence.
    pub fn equivalent_lwa_db(&self, averaging_s: f64) -> Result<f64> {
        crate::error::validate::in_range("averaging_s", averaging_s, 1e-6, 1e6)?;
        Ok(self.sound_energy_a_db()? - 10.0 * averaging_s.log10())
    }
}

/// The paper's §3.2 chain for a transient (a flat, a joint): the non-linear simple model in the
/// time domain → its contact force over the recorded window → the equivalent roughness through
/// the linear model of the same simple elements (line by line) → the detailed linear model and
/// its radiation (`detailed`, with its optional contact filter) → sound power per band, averaged
/// over the record (choose the record as the averaging window: one wheel revolution for a flat,
/// 1/8 s for a joint).
///
/// `speed_m_per_s` must be the speed the excitation was made for (e.g. the
/// [`Passage`](crate::defect::Passage) of a flat or joint): it places the detailed model's
/// contact filter at `λ = V/f` and cannot be read back from a generic excitation.
///
/// # Errors
/// As [`InteractionSolver::run_with`] (including [`Error::Cancelled`] from `observer`),
/// [`LinearCoupling::from_contact`] and [`NoiseModel::from_force_lines`].
pub fn impact_noise<W, T, C, I, E, O>(
    simple: &InteractionSolver<W, T, C, I>,
    excitation: &E,
    settings: &RunSettings,
    detailed: &NoiseModel<'_>,
    speed_m_per_s: f64,
    bands: BandSet,
    observer: &mut O,
) -> Result<ImpactNoise>
where
    W: WheelModel,
    T: TrackModel,
    C: ContactLaw,
    I: Integrator,
    E: Excitation + ?Sized,
    O: Observer + ?Sized,
{
    // everything that can be checked is checked before the run
    crate::error::validate::in_limits(
        "speed_m_per_s",
        speed_m_per_s,
        &crate::limits::SPEED_M_PER_S,
    )?;
    let w = settings.preload_n();
    let coupling =
        LinearCoupling::from_contact(simple.wheel(), simple.track(), simple.contact(), w)?;
    let history = simple.run_with(excitation, settings, ForceRecorder::default(), observer)?;
    let fs = settings.sample_rate_hz();
    // one transform of the record serves the force spectrum and the sound
    let lines = ForceLines::of(history.force_n(), fs, w, bands)?;
    let equivalent = equivalent_roughness(&lines.spectrum, &coupling)?;
    let sound = detailed.from_force_lines(
        &lines.frequencies_hz,
        &lines.mean_squares_n2,
        &coupling,
        speed_m_per_s,
        bands,
    )?;
    let force = lines.spectrum;
    let diagnostics = crate::diagnostics::excitation_end(excitation, settings)
        .into_iter()
        .chain(crate::diagnostics::sampled_peak(history.force_n(), fs, w))
        .chain(crate::diagnostics::undecayed_end(history.force_n(), fs, w))
        .chain(
            detailed
                .contact_filter()
                .map(|_| crate::diagnostics::Diagnostic::FrequencyFilterOnImpact),
        )
        .chain(crate::diagnostics::euler_bernoulli_radiation(
            detailed.track(),
            bands,
        ))
        .collect();
    Ok(ImpactNoise {
        summary: *history.summary(),
        force,
        equivalent_roughness: equivalent,
        sound,
        record_s: history.force_n().len() as f64 / fs,
        contact_filter: detailed.contact_filter().map(|f| f.describe()),
        diagnostics,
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
            .map(|f| simple.transfer_hz(*f).unwrap().force_n_per_m * r)
            .collect();
        for back in equivalent_roughness_lines(&f, &force, &simple).unwrap() {
            assert!((back - r).norm() < 1e-12 * r.norm());
        }
    }
}
