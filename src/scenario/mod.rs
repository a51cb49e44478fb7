//! Scenario files: a complete run (wheel, track, contact, integrator, excitation, run settings,
//! speed, bands) described in JSON. Requires the `serde` feature.
//!
//! The format is documented in `docs/scenario.md` (every snippet there is parsed by a test). The
//! models are the [`config`](crate::config) enums, whose serialised forms are the file format;
//! every value is validated exactly as its constructor validates it, and an error names the
//! field's path in the document. Numbers round-trip exactly through [`Scenario::to_json`] and
//! [`Scenario::from_json`].
//!
//! Besides the rational tracks (the preset fit, a fit of a continuous track, of a rail on
//! discrete supports at a position in the bay or of a pin-jointed rail at a distance from the
//! joint: [`FitTarget`]), a scenario may run the time-varying modal rail on discrete supports
//! ([`TrackConfig::MovingLoadRail`], at the scenario's speed), with one wheel
//! ([`Scenario::run`]) or several ([`ScenarioSpec::wheels`], [`Scenario::run_wheel_set`]).
//! With [`ScenarioSpec::lateral`] a scenario adds the lateral direction at an offset contact
//! ([`crate::lateral`], [`Scenario::run_lateral`]).
//!
//! ```
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "rigid": { "mass_kg": 600.0 } },
//!   "track": "standard_fit",
//!   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
//!   "integrator": { "rk4": { "substeps": null } },
//!   "excitation": { "sinusoid": { "amplitude_m": 5e-6, "frequency_hz": 500.0 } },
//!   "settings": { "preload_n": 100000.0, "duration_s": 0.02, "sample_rate_hz": 51200.0 },
//!   "speed_m_per_s": 27.8,
//!   "bands": { "low_hz": 500.0, "high_hz": 5000.0 }
//! }"#;
//! let out = Scenario::from_json(json)?.run()?;
//! assert!(out.summary().peak_force_n() > 100e3);
//! let bad = json.replace("600.0", "-1.0");
//! let e = Scenario::from_json(&bad).unwrap_err();
//! assert!(e.to_string().contains("wheel.rigid"), "{e}");
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::config::{AnyContact, AnyExcitation, AnyIntegrator, AnyTrack, AnyWheel};
use crate::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
use crate::contact::ContactLaw;
use crate::contact::Hertz;
use crate::defect::{MeasuredFlat, Passage, Profile, RailJoint, WheelFlat};
use crate::diagnostics::{self, Diagnostic};
use crate::error::{validate, Error, Result};
use crate::excitation::{Excitation, ProfileAtSpeed, Sinusoid, Smooth};
use crate::fit::{FitOptions, FitReport};
use crate::lateral::{
    CoupledMode, CoupledWheel, KalkerCreep, LateralSolver, LateralTrack, RationalLateralTrack,
};
use crate::limits::MAX_SYNTHESIS_SAMPLES;
use crate::linear::{Advice, Advisor, LinearCoupling};
use crate::observe::{Observer, PollSweep, Quiet, SweepObserver};
use crate::radiation::{NoiseModel, Radiation, SleeperRadiation, SoundPower};
use crate::roughness::{Amplitudes, PaperRoughness, RoughnessSpectrum, Synthesis};
use crate::solver::{
    FullRecorder, InteractionSolver, Run, RunSettings, Simulation, WheelSetSolver,
};
use crate::spectrum::{
    BandDifference, BandEstimate, BandIntervals, BandSet, BandSpectrum, EnsembleBands,
    LevelInterval, Reference,
};
use crate::track::{
    DiscreteTrack, EulerBernoulliTrack, MovingLoadRail, MovingLoadRailBuilder, PinJointedTrack,
    RationalTrack, TimoshenkoTrack, TrackModel,
};
use crate::wheel::ModalWheel;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

mod build;
mod checks;
mod ensemble;
mod files;
mod output;
mod run;
mod spec;
mod sweep;

use build::*;
use checks::*;
pub use ensemble::*;
pub use files::*;
pub use output::*;
pub use spec::*;
pub use sweep::*;

/// A complete run, validated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ScenarioSpec", into = "ScenarioSpec")]
pub struct Scenario {
    s: ScenarioSpec,
    /// The folder relative file paths are taken from.
    base: Option<PathBuf>,
}

impl From<Scenario> for ScenarioSpec {
    fn from(s: Scenario) -> Self {
        s.s
    }
}

/// Parses any configuration type from JSON with the path of an error in the document.
///
/// # Errors
/// [`Error::Scenario`] with the path (e.g. `wheel.mass_spring.mass_kg`) and what is wrong.
pub fn from_json_str<T: serde::de::DeserializeOwned>(json: &str) -> Result<T> {
    let mut de = serde_json::Deserializer::from_str(json);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| Error::Scenario {
        path: e.path().to_string(),
        reason: e.inner().to_string(),
    })?;
    de.end().map_err(|e| Error::Scenario {
        path: ".".into(),
        reason: e.to_string(),
    })?;
    Ok(value)
}

/// Largest file a scenario reads, bytes.
const MAX_FILE_BYTES: u64 = 1 << 29;

/// Reads a text file, with the error naming `field` and the file: a regular file only (not a
/// device or a pipe, which could block or never end), at most [`MAX_FILE_BYTES`] read.
fn read_text(field: &str, path: &Path) -> Result<String> {
    use std::io::Read;
    let fail = |reason: String| Error::Scenario {
        path: field.into(),
        reason,
    };
    let meta = std::fs::metadata(path)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    if !meta.is_file() {
        return Err(fail(format!("{} is not a regular file", path.display())));
    }
    let file = std::fs::File::open(path)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(fail(format!(
            "{} holds more than {MAX_FILE_BYTES} bytes",
            path.display()
        )));
    }
    String::from_utf8(bytes).map_err(|e| fail(format!("{} is not UTF-8 text: {e}", path.display())))
}

/// Reads a text file as a scenario does (a regular file of at most 512 MiB), for a program that
/// reads the files a user names.
///
/// # Errors
/// [`Error::Scenario`] naming `field` and the file.
pub fn read_text_file(field: &str, path: impl AsRef<Path>) -> Result<String> {
    read_text(field, path.as_ref())
}

impl Scenario {
    /// From its parts.
    ///
    /// # Errors
    /// A speed outside `(0, 1000]` m/s; an arrival time or wheel radius out of range; an output
    /// that the excitation or the track cannot give (advice without a roughness spectrum, a fit
    /// report without a fit); an invalid contact filter.
    pub fn new(spec: ScenarioSpec) -> Result<Self> {
        Self::try_from(spec)
    }

    /// The parts.
    pub fn spec(&self) -> &ScenarioSpec {
        &self.s
    }

    /// Parses a JSON scenario (relative file paths in it are taken from the working directory).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the path of an unknown, missing, ill-typed or invalid field.
    pub fn from_json(json: &str) -> Result<Self> {
        from_json_str(json)
    }

    /// Reads a JSON scenario file; relative file paths in it are taken from its folder.
    ///
    /// # Errors
    /// [`Error::Scenario`]: a file that cannot be read, or as [`Scenario::from_json`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = read_text(".", path)?;
        Ok(Self::from_json(&text)?.with_base_dir(path.parent().map(Path::to_path_buf)))
    }

    /// The same scenario with relative file paths taken from `dir` (`None`: the working
    /// directory).
    #[must_use]
    pub fn with_base_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.base = dir.filter(|d| !d.as_os_str().is_empty());
        self
    }

    /// The folder relative file paths are taken from (`None`: the working directory).
    pub fn base_dir(&self) -> Option<&Path> {
        self.base.as_deref()
    }

    /// The scenario as pretty JSON (numbers written so that they read back exactly).
    ///
    /// # Errors
    /// None for a validated scenario (every number is finite).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| Error::Scenario {
            path: ".".into(),
            reason: e.to_string(),
        })
    }
}
