//! One path from a scenario to its outputs whatever its configuration: [`Scenario::run_any`]
//! runs one wheel, a wheel set or a lateral coupling, and [`ScenarioRun::files`] and
//! [`ScenarioRun::report`] give what `wheelrail run` writes and prints.

use super::*;

/// The outcome of [`Scenario::run_any`]: the run of the scenario's configuration.
// one per run, returned once: the size of its largest variant does not matter
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AnyOutput {
    /// One wheel ([`Scenario::run`]).
    Single(ScenarioOutput),
    /// Several wheels on a moving-load rail ([`Scenario::run_wheel_set`]).
    WheelSet(WheelSetOutput),
    /// One wheel with lateral coupling ([`Scenario::run_lateral`]).
    Lateral(LateralOutput),
    /// One wheel over several roughness seeds ([`Scenario::run_ensemble`]).
    Ensemble(EnsembleOutput),
}

/// A finished run of a scenario ([`Scenario::run_any`]): its output, with what the scenario
/// said of its files (the time history or not) and its preload, so that the files and the report
/// are those of the scenario that ran.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioRun {
    output: AnyOutput,
    preload_n: f64,
    time_history: bool,
}

impl Scenario {
    /// The [`ScenarioRun`] of an ensemble this scenario ran ([`Scenario::run_ensemble`] on a
    /// pool: what [`Scenario::run_any`] gives one seed after another).
    pub fn ensemble_run(&self, output: EnsembleOutput) -> ScenarioRun {
        ScenarioRun {
            output: AnyOutput::Ensemble(output),
            preload_n: self.s.settings.preload_n(),
            time_history: self.s.outputs.time_history,
        }
    }
}

impl ScenarioRun {
    /// The run's output.
    pub fn output(&self) -> &AnyOutput {
        &self.output
    }

    /// The run's output, by value.
    pub fn into_output(self) -> AnyOutput {
        self.output
    }

    /// Every warning of the run.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        self.output.diagnostics()
    }
}

impl AnyOutput {
    /// Every warning of the run.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        match self {
            AnyOutput::Single(o) => o.diagnostics().to_vec(),
            AnyOutput::WheelSet(o) => o.diagnostics(),
            AnyOutput::Lateral(o) => o.diagnostics().to_vec(),
            AnyOutput::Ensemble(o) => o.diagnostics().to_vec(),
        }
    }
}

/// An ensemble's band statistics as CSV: `centre_hz,nominal_hz,mean_level_db_re_…,
/// level_std_db,low_db_re_…,high_db_re_…` (the interval of the expected level), and with eq. 3
/// `eq3_db_re_1n,versus_eq3_db,significant`.
fn ensemble_bands(
    e: &EnsembleBands,
    eq3: Option<(&BandSpectrum, Vec<Option<BandDifference>>)>,
) -> String {
    use std::fmt::Write as _;
    let (re, _) = crate::csv::reference_suffixes(e.mean().reference());
    let mut s =
        format!("centre_hz,nominal_hz,mean_level_db_{re},level_std_db,low_db_{re},high_db_{re}");
    if eq3.is_some() {
        s.push_str(",eq3_lines_db_re_1n,versus_eq3_db,significant");
    }
    s.push('\n');
    let opt = crate::csv::field;
    let iv = e.intervals();
    let (lo, hi) = (iv.low_db(), iv.high_db());
    for (i, b) in e.mean().bands().bands().enumerate() {
        let _ = write!(
            s,
            "{:e},{},{},{},{},{}",
            b.center_hz(),
            b.nominal_hz(),
            opt(Some(iv.level_db()[i])),
            opt(e.level_std_db()[i]),
            opt(Some(lo[i])),
            opt(Some(hi[i]))
        );
        if let Some((sp, d)) = &eq3 {
            let l = sp.levels_db()[i];
            let _ = write!(
                s,
                ",{},{},{}",
                opt(Some(l)),
                opt(d[i].map(|d| d.difference_db)),
                d[i].map_or(String::new(), |d| d.significant.to_string())
            );
        }
        s.push('\n');
    }
    s
}

/// An ensemble's force band statistics, with eq. 3 when it was computed.
fn ensemble_force_bands(o: &EnsembleOutput) -> String {
    let eq3 = o.expected_force_spectrum().zip(o.versus_eq3());
    ensemble_bands(o.force(), eq3)
}

/// One row per realisation of an ensemble:
/// `seed,peak_force_n,min_force_n,contact_loss_fraction,lwa_db,warnings`.
fn ensemble_runs(o: &EnsembleOutput) -> String {
    use std::fmt::Write as _;
    let mut s =
        String::from("seed,peak_force_n,min_force_n,contact_loss_fraction,lwa_db,warnings\n");
    for (seed, m) in o.seeds().iter().zip(o.summaries()) {
        let _ = writeln!(
            s,
            "{seed},{:e},{:e},{:e},{},{}",
            m.peak_force_n(),
            m.min_force_n(),
            m.contact_loss_fraction(),
            crate::csv::field(m.lwa_db()),
            m.diagnostics().len()
        );
    }
    s
}

/// The report line of an ensemble: the peaks over the seeds, the mean sound power, the bands
/// where the mean differs from eq. 3 beyond its interval.
fn ensemble_report(o: &EnsembleOutput, w: f64) -> String {
    let peaks: Vec<f64> = o.summaries().iter().map(Summary::peak_force_n).collect();
    let (lo, hi) = peaks
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(*p), b.max(*p))
        });
    let mean = peaks.iter().sum::<f64>() / peaks.len() as f64;
    let lwa = o.mean_lwa_db().map_or(String::new(), |l| {
        format!(", mean sound power {l:.1} dB(A)")
    });
    let significant = o.versus_eq3().map_or(String::new(), |d| {
        let n = d.iter().flatten().filter(|d| d.significant).count();
        format!(
            ", ensemble mean differs from eq. 3 beyond its {:.0} % interval in {n} of {} bands",
            100.0 * o.force().intervals().confidence(),
            d.len()
        )
    });
    format!(
            "{} seeds: peak force {mean:.1} N on average ({lo:.1} … {hi:.1} N, {:.3} … {:.3} W){lwa}{significant}",
            o.seeds().len(),
            lo / w,
            hi / w
        )
}

/// The files of a single-wheel run (see [`ScenarioRun::files`]).
fn single_files(
    o: &ScenarioOutput,
    history: bool,
    add: &mut impl FnMut(&str, String),
) -> Result<()> {
    use crate::csv::band_spectrum_to_csv as bands;
    if history {
        add(
            "time_history.csv",
            crate::csv::time_history_to_csv(o.simulation()),
        );
    }
    add("summary.json", json("summary", o.summary())?);
    add("force_bands.csv", force_bands(o.summary())?);
    let episodes = o.simulation().loss_episodes();
    if !episodes.is_empty() {
        add(
            "loss_episodes.csv",
            loss_episodes(&episodes, o.simulation().start_time_s()),
        );
    }
    if let Some(b) = o.linear_force_spectrum() {
        add("linear_force_bands.csv", bands(b));
    }
    if let Some(b) = o.linearised_force_spectrum() {
        add("linearised_force_bands.csv", bands(b));
    }
    if let Some(c) = o.comparison() {
        add("linear_comparison.csv", c.to_csv());
    }
    if let Some(b) = o.equivalent_roughness() {
        add("equivalent_roughness.csv", bands(b));
    }
    if let Some(r) = o.equivalent_roughness_by_wavelength() {
        add(
            "equivalent_roughness_wavelength.csv",
            crate::csv::roughness_spectrum_to_csv(r),
        );
    }
    if let Some(a) = o.advice() {
        add("advice.json", json("advice", a)?);
    }
    if let Some(r) = o.fit_report() {
        add("fit_report.json", json("fit report", r)?);
    }
    if let Some(p) = o.sound() {
        let filter = o.summary().contact_filter().unwrap_or_default();
        add(
            "sound_power.csv",
            format!(
                "# contact filter: {}\n{}",
                serde_json::to_string(&filter).unwrap_or_default(),
                crate::csv::sound_power_to_csv(p)
            ),
        );
    }
    Ok(())
}

/// The losses of contact of a run as CSV, one row each:
/// `start_s,duration_s,impact_time_s,impact_force_n,start_run_s` (times from the start of the
/// record, `start_run_s` from the start of the run; empty impact fields when the record ends
/// without contact).
fn loss_episodes(episodes: &[crate::solver::LossEpisode], start_time_s: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("start_s,duration_s,impact_time_s,impact_force_n,start_run_s\n");
    let opt = crate::csv::field;
    for e in episodes {
        let _ = writeln!(
            s,
            "{:e},{:e},{},{},{:e}",
            e.start_s - start_time_s,
            e.duration_s,
            opt(e.impact_time_s.map(|t| t - start_time_s)),
            opt(e.impact_force_n),
            e.start_s
        );
    }
    s
}

/// A summary's force bands as CSV, with their intervals for a random record.
fn force_bands(summary: &Summary) -> Result<String> {
    match summary.force_interval() {
        Some(i) => crate::csv::band_intervals_to_csv(summary.force_spectrum(), i),
        None => Ok(crate::csv::band_spectrum_to_csv(summary.force_spectrum())),
    }
}

/// `value` as pretty JSON, an error naming `what` if it cannot be written.
fn json<T: Serialize>(what: &str, value: &T) -> Result<String> {
    serde_json::to_string_pretty(value).map_err(|e| Error::input(what, e.to_string()))
}

impl Scenario {
    /// Runs the scenario whatever its configuration: [`Scenario::run`] for one wheel,
    /// [`Scenario::run_wheel_set`] with `wheels`, [`Scenario::run_lateral`] with `lateral`,
    /// [`Scenario::run_ensemble`] (one seed after another) with `ensemble`.
    ///
    /// ```
    /// use wheelrail::scenario::{AnyOutput, Scenario};
    /// let s = Scenario::from_json(include_str!("../../docs/scenario_bogie.json"))?;
    /// let run = s.run_any()?;
    /// assert!(matches!(run.output(), AnyOutput::WheelSet(_)));
    /// let names: Vec<String> = run.files()?.into_iter().map(|(name, _)| name).collect();
    /// assert_eq!(names, ["time_history.csv", "summary.json", "force_bands_wheel_0.csv", "force_bands_wheel_1.csv"]);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// As the run of the configuration.
    pub fn run_any(&self) -> Result<ScenarioRun> {
        self.run_any_observed(&mut Quiet)
    }

    /// As [`Scenario::run_any`], reporting the fits and the run to `observer`, which may cancel
    /// them.
    ///
    /// # Errors
    /// As [`Scenario::run_any`]; [`Error::Cancelled`].
    pub fn run_any_observed<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<ScenarioRun> {
        let output = if self.s.ensemble.is_some() {
            AnyOutput::Ensemble(self.run_ensemble_serial(observer)?)
        } else if self.s.wheels.is_some() {
            AnyOutput::WheelSet(self.run_wheel_set_observed(observer)?)
        } else if self.s.lateral.is_some() {
            AnyOutput::Lateral(self.run_lateral_observed(observer)?)
        } else {
            AnyOutput::Single(self.run_observed(observer)?)
        };
        Ok(ScenarioRun {
            output,
            preload_n: self.s.settings.preload_n(),
            time_history: self.s.outputs.time_history,
        })
    }
}

impl ScenarioRun {
    /// The files of a run of this scenario, `(name, contents)` in the order `wheelrail run`
    /// writes them: `time_history.csv` (unless `outputs.time_history` is false), `summary.json`,
    /// and the band spectra and results the configuration and the outputs give (one wheel:
    /// `force_bands.csv` (with the intervals of a random record), `loss_episodes.csv` (when
    /// contact was lost), `linear_force_bands.csv`,
    /// `linearised_force_bands.csv`, `linear_comparison.csv`, `equivalent_roughness.csv`,
    /// `equivalent_roughness_wavelength.csv`, `advice.json`,
    /// `fit_report.json`, `sound_power.csv`; a wheel set: `force_bands_wheel_I.csv` per wheel;
    /// lateral: `force_bands.csv`, `lateral_force_bands.csv`, `fit_report.json`). The formats
    /// are in docs/scenario.md.
    ///
    /// # Errors
    /// A result that cannot be written as JSON.
    pub fn files(&self) -> Result<Vec<(String, String)>> {
        use crate::csv::band_spectrum_to_csv as bands;
        let mut files = Vec::new();
        let mut add = |name: &str, text: String| files.push((name.to_string(), text));
        let history = self.time_history;
        match &self.output {
            AnyOutput::Single(o) => single_files(o, history, &mut add)?,
            AnyOutput::WheelSet(o) => {
                if history {
                    add("time_history.csv", o.time_history_csv());
                }
                add("summary.json", json("summary", o.summary())?);
                for (i, w) in o.summaries().iter().enumerate() {
                    add(&format!("force_bands_wheel_{i}.csv"), force_bands(w)?);
                }
            }
            AnyOutput::Ensemble(o) => {
                add("summary.json", json("summary", o)?);
                add("ensemble_force_bands.csv", ensemble_force_bands(o));
                add("ensemble_runs.csv", ensemble_runs(o));
                if let Some(p) = o.sound_power() {
                    add("ensemble_sound_power.csv", ensemble_bands(p, None));
                }
            }
            AnyOutput::Lateral(o) => {
                if history {
                    add("time_history.csv", o.time_history_csv());
                }
                let sm = o.summary();
                add("summary.json", json("summary", sm)?);
                add("force_bands.csv", bands(sm.vertical_force_spectrum()));
                add(
                    "lateral_force_bands.csv",
                    bands(sm.lateral_force_spectrum()),
                );
                if let Some(r) = o.fit_reports() {
                    add("fit_report.json", json("fit report", r)?);
                }
            }
        }
        Ok(files)
    }

    /// The short report of a run that `wheelrail run` prints: for one wheel and for lateral
    /// coupling one line (peak force, also as a multiple of the preload `W`, minimum force,
    /// contact lost, and the sound power level or the lateral force), for a wheel set one line
    /// per wheel.
    pub fn report(&self) -> Vec<String> {
        let w = self.preload_n;
        let line = |peak: f64, min: f64, lost: f64| {
            format!(
                "peak force {peak:.1} N ({:.3} W), minimum {min:.1} N, contact lost {:.2} % of the time",
                peak / w,
                100.0 * lost
            )
        };
        match &self.output {
            AnyOutput::Single(o) => {
                let sm = o.summary();
                let lwa = match (sm.lwa_db(), sm.sound_energy_a_db()) {
                    (Some(l), Some(e)) => format!(
                        ", L_WA {l:.1} dB(A) over the {:.3} s record (sound energy {e:.1} dB(A) re 1 pJ)",
                        sm.record_s()
                    ),
                    (Some(l), None) => format!(", L_WA {l:.1} dB(A) over the {:.3} s record", sm.record_s()),
                    _ => String::new(),
                };
                vec![format!(
                    "{}{lwa}",
                    line(
                        sm.peak_force_n(),
                        sm.min_force_n(),
                        sm.contact_loss_fraction()
                    )
                )]
            }
            AnyOutput::WheelSet(o) => o
                .summaries()
                .iter()
                .zip(o.summary().offsets_m())
                .map(|(s, x)| {
                    let sign = if x.is_sign_negative() { "" } else { "+" };
                    format!(
                        "wheel at {sign}{} m: {}",
                        crate::error::readable(*x),
                        line(s.peak_force_n(), s.min_force_n(), s.contact_loss_fraction())
                    )
                })
                .collect(),
            AnyOutput::Ensemble(o) => vec![ensemble_report(o, w)],
            AnyOutput::Lateral(o) => {
                let sm = o.summary();
                vec![format!(
                    "{}, peak lateral force {:.1} N, max |F_y|/F_z {:.4}",
                    line(
                        sm.peak_vertical_force_n(),
                        sm.min_vertical_force_n(),
                        sm.contact_loss_fraction()
                    )
                    .replacen("peak force", "peak vertical force", 1),
                    sm.peak_lateral_force_n(),
                    sm.max_lateral_to_normal_ratio()
                )]
            }
        }
    }
}
