//! What a run of a scenario gives: summaries and outputs of the single-wheel, wheel-set and lateral runs.

use super::*;

/// The summary written next to the time history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub(super) peak_force_n: f64,
    pub(super) min_force_n: f64,
    pub(super) contact_loss_fraction: f64,
    pub(super) force_spectrum: BandSpectrum,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) force_interval: Option<BandIntervals>,
    pub(super) lwa_db: Option<f64>,
    pub(super) sound_energy_a_db: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) lwa_interval: Option<LevelInterval>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) contact_filter: Option<FilterConfig>,
    pub(super) record_s: f64,
    pub(super) diagnostics: Vec<Diagnostic>,
}

impl Summary {
    /// Peak contact force, N.
    pub fn peak_force_n(&self) -> f64 {
        self.peak_force_n
    }
    /// Minimum contact force, N.
    pub fn min_force_n(&self) -> f64 {
        self.min_force_n
    }
    /// Fraction of samples with `F ≤ 0`.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.contact_loss_fraction
    }
    /// One-third-octave spectrum of `F − W`, dB re 1 N.
    pub fn force_spectrum(&self) -> &BandSpectrum {
        &self.force_spectrum
    }
    /// The interval of each band's true level of [`Summary::force_spectrum`], at the
    /// scenario's `outputs.confidence`, for a synthesised roughness (a random record; `None`
    /// for a defect or a sinusoid, whose record is not a random sample): the χ² interval of
    /// one record with `2M` degrees of freedom for the `M` lines of each band
    /// ([`BandEstimate`](crate::spectrum::BandEstimate)). It is exact for a Gaussian roughness
    /// ([`Amplitudes::Gaussian`](crate::roughness::Amplitudes::Gaussian)) whose transfer is
    /// flat across each band, covers a little less where the transfer varies across a band
    /// (0.87–0.91 for a 90 % interval over 1 000 seeds of a linear run), and is conservative
    /// for the paper's deterministic amplitudes (the default), whose band levels scatter less.
    pub fn force_interval(&self) -> Option<&BandIntervals> {
        self.force_interval.as_ref()
    }
    /// The A-weighted sound power level, dB(A) re 1 pW, when sound was asked for (and is not
    /// silence).
    pub fn lwa_db(&self) -> Option<f64> {
        self.lwa_db
    }
    /// The A-weighted sound energy over the record, dB(A) re 1 pJ (`L_WA + 10 log₁₀(record_s)`,
    /// [`SoundPower::energy_level_a_db`](crate::radiation::SoundPower::energy_level_a_db)),
    /// when sound was asked for: for an impact whose response the record holds whole, it does
    /// not depend on the record's length, while [`Summary::lwa_db`] (its mean power) does.
    pub fn sound_energy_a_db(&self) -> Option<f64> {
        self.sound_energy_a_db
    }
    /// The interval of the true L_WA (dB(A) re 1 pW) of a random record, when sound was asked
    /// for: the χ² interval of the A-weighted total with the Satterthwaite degrees of freedom
    /// of its bands ([`BandEstimate::a_weighted_interval`]), at `outputs.confidence`.
    pub fn lwa_interval(&self) -> Option<&LevelInterval> {
        self.lwa_interval.as_ref()
    }
    /// The contact filter the sound chain applied (to the equivalent roughness of the force,
    /// at `λ = V/f`), when sound was asked for: the choice, reported with every sound output
    /// (`"none"` is the default; the paper's roughness cases are filtered already, a user's
    /// spectrum or profile without one gets [`Diagnostic::NoContactFilter`], a flat or a joint
    /// with one [`Diagnostic::FrequencyFilterOnImpact`]).
    pub fn contact_filter(&self) -> Option<FilterConfig> {
        self.contact_filter
    }
    /// The length of the record the levels are taken over, s (the scenario's
    /// `settings.duration_s` as sampled).
    pub fn record_s(&self) -> f64 {
        self.record_s
    }
    /// The warnings of the run ([`crate::diagnostics`]).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The outcome of [`Scenario::run`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOutput {
    pub(super) simulation: Simulation,
    pub(super) summary: Summary,
    pub(super) linear_force_spectrum: Option<BandSpectrum>,
    pub(super) expected_force_spectrum: Option<BandSpectrum>,
    pub(super) linearised_force_spectrum: Option<BandSpectrum>,
    pub(super) comparison: Option<LinearComparison>,
    pub(super) equivalent_roughness: Option<BandSpectrum>,
    pub(super) equivalent_roughness_wavelength: Option<RoughnessSpectrum>,
    pub(super) advice: Option<Advice>,
    pub(super) fit_report: Option<FitReport>,
    pub(super) sound: Option<SoundPower>,
}

impl ScenarioOutput {
    /// The time histories.
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }
    /// The summary.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
    /// The warnings of the run (also in the summary).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.summary.diagnostics
    }
    /// The linear prediction of the force spectrum (paper eq. 3), when asked for.
    pub fn linear_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.linear_force_spectrum.as_ref()
    }
    /// Eq. 3 on the lines of the scenario's roughness synthesis
    /// ([`LinearCoupling::force_spectrum_of_record`](crate::linear::LinearCoupling::force_spectrum_of_record)):
    /// the expected force spectrum of the record, with `outputs.linear` and a synthesised
    /// roughness. The band form ([`ScenarioOutput::linear_force_spectrum`]) differs from it by
    /// up to a few tenths of a dB in bands of few lines.
    pub fn expected_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.expected_force_spectrum.as_ref()
    }
    /// The force spectrum of the time-domain run with the contact linearised at the preload on
    /// the same excitation (with `outputs.linear` and `outputs.linearised_run`; the run itself
    /// when the scenario linearises its contact).
    pub fn linearised_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.linearised_force_spectrum.as_ref()
    }
    /// The comparison of the non-linear force spectrum with the linearised run and with eq. 3,
    /// with `outputs.linear` (`linear_comparison.csv` of `wheelrail run`).
    pub fn comparison(&self) -> Option<&LinearComparison> {
        self.comparison.as_ref()
    }
    /// The equivalent roughness of the non-linear force spectrum, when asked for.
    pub fn equivalent_roughness(&self) -> Option<&BandSpectrum> {
        self.equivalent_roughness.as_ref()
    }
    /// The equivalent roughness on wavelength bands (`λ = V/f`, the same levels), when asked
    /// for and not silent: as engineers read roughness, and as a scenario's `roughness_csv`
    /// reads it back ([`RoughnessSpectrum::from_frequency_bands`]).
    pub fn equivalent_roughness_by_wavelength(&self) -> Option<&RoughnessSpectrum> {
        self.equivalent_roughness_wavelength.as_ref()
    }
    /// The advisor's verdict, when asked for.
    pub fn advice(&self) -> Option<&Advice> {
        self.advice.as_ref()
    }
    /// The track fit's report, when asked for.
    pub fn fit_report(&self) -> Option<&FitReport> {
        self.fit_report.as_ref()
    }
    /// The sound power, when asked for.
    pub fn sound(&self) -> Option<&SoundPower> {
        self.sound.as_ref()
    }
}

/// The non-linear force spectrum of a run beside its linear references, band by band: the
/// time-domain run with the linearised contact on the same excitation (their difference is the
/// exact effect of the non-linearity: no scatter, the same record) and eq. 3 (the expectation;
/// for a random record, the difference carries the record's interval and says whether it
/// exceeds it). "Is this difference real?": a `nonlinearity_db` is real whatever its size; a
/// difference to eq. 3 is real only where `versus_eq3.significant`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearComparison {
    pub(super) confidence: f64,
    pub(super) bands: Vec<ComparisonBand>,
}

impl LinearComparison {
    /// The confidence of the intervals.
    pub fn confidence(&self) -> f64 {
        self.confidence
    }
    /// The bands.
    pub fn bands(&self) -> &[ComparisonBand] {
        &self.bands
    }

    /// The comparison of a run's force spectrum with the linearised run and eq. 3 as CSV:
    /// `centre_hz,nominal_hz,nonlinear_db_re_1n,linearised_run_db_re_1n,eq3_db_re_1n,eq3_lines_db_re_1n,
    /// nonlinearity_db,versus_eq3_db,versus_eq3_low_db,versus_eq3_high_db,significant` (empty
    /// fields where a level or an interval is not defined; `significant` is `true`/`false`, empty
    /// without an interval).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::from(
            "centre_hz,nominal_hz,nonlinear_db_re_1n,linearised_run_db_re_1n,eq3_db_re_1n,eq3_lines_db_re_1n,nonlinearity_db,versus_eq3_db,versus_eq3_low_db,versus_eq3_high_db,significant\n",
        );
        let opt = crate::csv::field;
        for b in self.bands() {
            let iv = b.versus_eq3;
            let _ = writeln!(
                s,
                "{:e},{},{},{},{},{},{},{},{},{},{}",
                b.center_hz,
                b.nominal_hz,
                opt(b.nonlinear_db_re_1n),
                opt(b.linearised_run_db_re_1n),
                opt(b.eq3_db_re_1n),
                opt(b.eq3_lines_db_re_1n),
                opt(b.nonlinearity_db),
                opt(b.versus_eq3_db),
                opt(iv.map(|d| d.low_db)),
                opt(iv.map(|d| d.high_db)),
                iv.map_or(String::new(), |d| d.significant.to_string()),
            );
        }
        s
    }
}

/// One band of a [`LinearComparison`]; levels in dB re 1 N (`None` for a band without energy).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct ComparisonBand {
    /// The band's exact centre frequency, Hz.
    pub center_hz: f64,
    /// The band's nominal frequency, Hz.
    pub nominal_hz: f64,
    /// The non-linear run's level.
    pub nonlinear_db_re_1n: Option<f64>,
    /// The linearised run's level (`None` also when it was not run).
    pub linearised_run_db_re_1n: Option<f64>,
    /// Eq. 3's level in band form (the band average of its transfer).
    pub eq3_db_re_1n: Option<f64>,
    /// For a synthesised roughness, eq. 3 on the synthesis' lines: the record's expected level
    /// ([`ScenarioOutput::expected_force_spectrum`]).
    pub eq3_lines_db_re_1n: Option<f64>,
    /// Non-linear minus linearised run, dB: the effect of the non-linearity alone.
    pub nonlinearity_db: Option<f64>,
    /// Non-linear minus eq. 3, dB: minus `eq3_lines_db_re_1n` for a synthesised roughness
    /// (its expectation), minus `eq3_db_re_1n` otherwise.
    pub versus_eq3_db: Option<f64>,
    /// For a random record: the interval of the true difference to its expectation and whether
    /// it excludes 0 dB.
    pub versus_eq3: Option<BandDifference>,
}

/// The summary of a [`Scenario::run_wheel_set`] (`summary.json` of `wheelrail run`): the
/// offsets, one [`Summary`] per wheel (in the order of the offsets, the leading wheel first;
/// no sound level), and the warnings of the excitation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelSetSummary {
    pub(super) offsets_m: Vec<f64>,
    pub(super) wheels: Vec<Summary>,
    pub(super) diagnostics: Vec<Diagnostic>,
}

impl WheelSetSummary {
    /// The wheels' offsets, m (the leading wheel first).
    pub fn offsets_m(&self) -> &[f64] {
        &self.offsets_m
    }
    /// The summary of each wheel, in the order of the offsets (each with the warnings of its
    /// own force record).
    pub fn wheels(&self) -> &[Summary] {
        &self.wheels
    }
    /// The warnings of the excitation (shared by the wheels).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The outcome of [`Scenario::run_wheel_set`].
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSetOutput {
    pub(super) run: Run<Simulation>,
    pub(super) summary: WheelSetSummary,
}

impl WheelSetOutput {
    /// The records of the wheels, the leading wheel first (`run()[i]` is wheel `i`'s).
    pub fn run(&self) -> &Run<Simulation> {
        &self.run
    }
    /// The summary.
    pub fn summary(&self) -> &WheelSetSummary {
        &self.summary
    }
    /// Number of wheels.
    pub fn wheels(&self) -> usize {
        self.run.contact_count()
    }
    /// The summary of each wheel, the leading wheel first.
    pub fn summaries(&self) -> &[Summary] {
        &self.summary.wheels
    }
    /// Every warning of the run: the excitation's, then each wheel's.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut all = self.summary.diagnostics.clone();
        for w in &self.summary.wheels {
            all.extend(w.diagnostics.iter().cloned());
        }
        all
    }
    /// The time history as CSV: `time_s` (from the start of the record) and each wheel's
    /// contact force, `wheel_0_force_n,wheel_1_force_n,…`, then `run_time_s` (from the start
    /// of the run, settling included: the time of the excitation's `arrival_s`); numbers that
    /// read back exactly.
    pub fn time_history_csv(&self) -> String {
        use std::fmt::Write;
        let r = &self.run;
        let mut s = String::from("time_s");
        for i in 0..r.contact_count() {
            let _ = write!(s, ",wheel_{i}_force_n");
        }
        s.push_str(",run_time_s\n");
        for k in 0..r.recorded_samples() as usize {
            let t = k as f64 / r.sample_rate_hz();
            let _ = write!(s, "{t:e}");
            for wheel in r {
                let _ = write!(s, ",{:e}", wheel.force_n()[k]);
            }
            let _ = writeln!(s, ",{:e}", r.start_time_s() + t);
        }
        s
    }
}

/// The summary of a [`Scenario::run_lateral`] (`summary.json` of `wheelrail run`): the vertical
/// force as [`Summary`] gives it (peak, minimum, contact-loss fraction, band spectrum of
/// `F_z − W`), the lateral creep force on the rail (peak magnitude, largest `|F_y| / F_z` in
/// contact, band spectrum of `F_y`), and the run's warnings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralSummary {
    pub(super) peak_vertical_force_n: f64,
    pub(super) min_vertical_force_n: f64,
    pub(super) contact_loss_fraction: f64,
    pub(super) vertical_force_spectrum: BandSpectrum,
    pub(super) peak_lateral_force_n: f64,
    pub(super) max_lateral_to_normal_ratio: f64,
    pub(super) lateral_force_spectrum: BandSpectrum,
    pub(super) diagnostics: Vec<Diagnostic>,
}

impl LateralSummary {
    /// Peak vertical (normal) contact force, N.
    pub fn peak_vertical_force_n(&self) -> f64 {
        self.peak_vertical_force_n
    }
    /// Minimum vertical contact force, N.
    pub fn min_vertical_force_n(&self) -> f64 {
        self.min_vertical_force_n
    }
    /// Fraction of samples with `F_z ≤ 0`.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.contact_loss_fraction
    }
    /// One-third-octave spectrum of `F_z − W`, dB re 1 N.
    pub fn vertical_force_spectrum(&self) -> &BandSpectrum {
        &self.vertical_force_spectrum
    }
    /// Peak `|F_y|` of the lateral creep force, N.
    pub fn peak_lateral_force_n(&self) -> f64 {
        self.peak_lateral_force_n
    }
    /// The largest `|F_y| / F_z` over the samples in contact
    /// ([`Simulation::max_lateral_to_normal_ratio`]).
    pub fn max_lateral_to_normal_ratio(&self) -> f64 {
        self.max_lateral_to_normal_ratio
    }
    /// One-third-octave spectrum of `F_y`, dB re 1 N.
    pub fn lateral_force_spectrum(&self) -> &BandSpectrum {
        &self.lateral_force_spectrum
    }
    /// The warnings of the run ([`crate::diagnostics`]).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The reports of the three rational fits of a lateral scenario's track (`fit_report.json` of
/// `wheelrail run`): the vertical one is the scenario's own track fit (the preset report for
/// `standard_fit`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralFitReports {
    /// The vertical bending receptance's fit.
    pub vertical: FitReport,
    /// The lateral bending receptance's fit (order 6).
    pub lateral: FitReport,
    /// The roll receptance's fit.
    pub roll: FitReport,
}

/// The outcome of [`Scenario::run_lateral`].
#[derive(Debug, Clone, PartialEq)]
pub struct LateralOutput {
    pub(super) run: Simulation,
    pub(super) summary: LateralSummary,
    pub(super) fit_reports: Option<LateralFitReports>,
}

impl LateralOutput {
    /// The time histories, the lateral channels with them.
    pub fn run(&self) -> &Simulation {
        &self.run
    }
    /// The summary.
    pub fn summary(&self) -> &LateralSummary {
        &self.summary
    }
    /// The warnings of the run (also in the summary).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.summary.diagnostics
    }
    /// The three track fits' reports, when `outputs.fit_report` asked for them.
    pub fn fit_reports(&self) -> Option<&LateralFitReports> {
        self.fit_reports.as_ref()
    }
    /// The time history as CSV,
    /// `time_s,vertical_force_n,lateral_force_n,compression_m,wheel_lateral_m,rail_lateral_m`
    /// (numbers that read back exactly).
    pub fn time_history_csv(&self) -> String {
        use std::fmt::Write;
        let r = &self.run;
        let mut s = String::from(
            "time_s,vertical_force_n,lateral_force_n,compression_m,wheel_lateral_m,rail_lateral_m,run_time_s\n",
        );
        let (fy, wy, ry) = (
            r.lateral_force_n().unwrap_or_default(),
            r.wheel_lateral_m().unwrap_or_default(),
            r.rail_lateral_m().unwrap_or_default(),
        );
        for k in 0..r.len().min(fy.len()) {
            let _ = writeln!(
                s,
                "{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                k as f64 / r.sample_rate_hz(),
                r.force_n()[k],
                fy[k],
                r.compression_m()[k],
                wy[k],
                ry[k],
                r.time_s(k)
            );
        }
        s
    }
}
