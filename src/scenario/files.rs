//! One path from a scenario to its outputs whatever its configuration: [`Scenario::run_any`]
//! runs one wheel, a wheel set or a lateral coupling, and [`ScenarioRun::files`] and
//! [`ScenarioRun::report`] give what `wheelrail run` writes and prints.

use super::*;

/// The outcome of [`Scenario::run_any`]: the run of the scenario's configuration.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum AnyOutput {
    /// One wheel ([`Scenario::run`]).
    Single(ScenarioOutput),
    /// Several wheels on a moving-load rail ([`Scenario::run_wheel_set`]).
    WheelSet(WheelSetOutput),
    /// One wheel with lateral coupling ([`Scenario::run_lateral`]).
    Lateral(LateralOutput),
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
        }
    }
}

/// `value` as pretty JSON, an error naming `what` if it cannot be written.
fn json<T: Serialize>(what: &str, value: &T) -> Result<String> {
    serde_json::to_string_pretty(value).map_err(|e| Error::input(what, e.to_string()))
}

impl Scenario {
    /// Runs the scenario whatever its configuration: [`Scenario::run`] for one wheel,
    /// [`Scenario::run_wheel_set`] with `wheels`, [`Scenario::run_lateral`] with `lateral`.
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
        let output = if self.s.wheels.is_some() {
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
    /// `force_bands.csv`, `linear_force_bands.csv`, `equivalent_roughness.csv`, `advice.json`,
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
            AnyOutput::Single(o) => {
                if history {
                    add(
                        "time_history.csv",
                        crate::csv::time_history_to_csv(o.simulation()),
                    );
                }
                add("summary.json", json("summary", o.summary())?);
                add("force_bands.csv", bands(o.summary().force_spectrum()));
                if let Some(b) = o.linear_force_spectrum() {
                    add("linear_force_bands.csv", bands(b));
                }
                if let Some(b) = o.equivalent_roughness() {
                    add("equivalent_roughness.csv", bands(b));
                }
                if let Some(a) = o.advice() {
                    add("advice.json", json("advice", a)?);
                }
                if let Some(r) = o.fit_report() {
                    add("fit_report.json", json("fit report", r)?);
                }
                if let Some(p) = o.sound() {
                    add("sound_power.csv", crate::csv::sound_power_to_csv(p));
                }
            }
            AnyOutput::WheelSet(o) => {
                if history {
                    add("time_history.csv", o.time_history_csv());
                }
                add("summary.json", json("summary", o.summary())?);
                for (i, w) in o.summaries().iter().enumerate() {
                    add(
                        &format!("force_bands_wheel_{i}.csv"),
                        bands(w.force_spectrum()),
                    );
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
