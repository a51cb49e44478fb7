//! The settings of one run.

use crate::error::{validate, Error, Result};
use crate::limits::{count, MAX_RUN_SAMPLES};

/// Settings of one run: the static wheel load, the output sample rate, the recorded duration and
/// the settling time simulated before recording.
///
/// The preload is set here and nowhere else: the solver takes the contact's static compression,
/// and a linear contact's operating point, from it.
///
/// ```
/// use wheelrail::solver::RunSettings;
/// let s = RunSettings::builder().preload_n(100e3).sample_rate_hz(51_200.0).duration_s(0.05).build()?;
/// assert_eq!(s.recorded_samples(), 2560);
/// let e = RunSettings::builder().preload_n(100e3).sample_rate_hz(1e9).duration_s(1e6).build().unwrap_err();
/// assert!(matches!(e, wheelrail::Error::TooLarge { .. }));
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    p: RunSettingsBuilder,
    recorded: u64,
    settling: u64,
}

/// Builder of [`RunSettings`]; also their configuration form
/// `{"preload_n": 1e5, "sample_rate_hz": 51200, "duration_s": 0.5, "settle_s": 0.1}` (settling
/// optional).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RunSettingsBuilder {
    preload_n: f64,
    sample_rate_hz: f64,
    duration_s: f64,
    #[cfg_attr(feature = "serde", serde(default))]
    settle_s: f64,
}

impl Default for RunSettingsBuilder {
    /// NaN preload, sample rate and duration (all must be set), no settling.
    fn default() -> Self {
        Self {
            preload_n: f64::NAN,
            sample_rate_hz: f64::NAN,
            duration_s: f64::NAN,
            settle_s: 0.0,
        }
    }
}

impl RunSettingsBuilder {
    setters! {
        /// Static wheel load `W`, N.
        preload_n: f64,
        /// Output sample rate, Hz.
        sample_rate_hz: f64,
        /// Recorded duration, s.
        duration_s: f64,
        /// Time simulated before recording starts (lets the start-up transient of a roughness
        /// that is already moving at `t = 0` decay), s.
        settle_s: f64,
    }

    /// Validates the settings.
    ///
    /// # Errors
    /// A preload outside `(0, 1e8]` N, a sample rate outside `(0, 1 GHz]`, a non-positive
    /// duration, a negative settling time; fewer than one recorded sample, or more than
    /// [`MAX_RUN_SAMPLES`] samples with settling.
    pub fn build(self) -> Result<RunSettings> {
        validate::in_limits("preload_n", self.preload_n, &crate::limits::PRELOAD_N)?;
        validate::in_range(
            "sample_rate_hz",
            self.sample_rate_hz,
            f64::MIN_POSITIVE,
            1e9,
        )?;
        validate::positive("duration_s", self.duration_s)?;
        validate::non_negative("settle_s", self.settle_s)?;
        let recorded = count(
            "duration_s",
            self.duration_s,
            self.duration_s * self.sample_rate_hz,
            MAX_RUN_SAMPLES,
            "output samples",
        )?;
        if recorded == 0 {
            return Err(Error::param(
                "duration_s",
                self.duration_s,
                "gives no sample at this sample rate",
            ));
        }
        let settling = count(
            "settle_s",
            self.settle_s,
            self.settle_s * self.sample_rate_hz,
            MAX_RUN_SAMPLES - recorded,
            "output samples (with the recorded ones)",
        )?;
        Ok(RunSettings {
            p: self,
            recorded,
            settling,
        })
    }
}

impl RunSettings {
    /// A builder (preload, sample rate and duration must be set).
    pub fn builder() -> RunSettingsBuilder {
        RunSettingsBuilder::default()
    }
    /// Static wheel load `W`, N.
    pub fn preload_n(&self) -> f64 {
        self.p.preload_n
    }
    /// Output sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.p.sample_rate_hz
    }
    /// Recorded duration, s.
    pub fn duration_s(&self) -> f64 {
        self.p.duration_s
    }
    /// Settling time, s.
    pub fn settle_s(&self) -> f64 {
        self.p.settle_s
    }
    /// Number of recorded samples, `round(duration × sample rate)`.
    pub fn recorded_samples(&self) -> u64 {
        self.recorded
    }
    /// Number of settling samples, `round(settle × sample rate)`.
    pub fn settling_samples(&self) -> u64 {
        self.settling
    }
    /// The same settings with another preload (a sweep over loads).
    ///
    /// # Errors
    /// As [`RunSettingsBuilder::build`].
    pub fn with_preload_n(&self, preload_n: f64) -> Result<Self> {
        self.p.preload_n(preload_n).build()
    }
}

impl TryFrom<RunSettingsBuilder> for RunSettings {
    type Error = Error;
    fn try_from(b: RunSettingsBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<RunSettings> for RunSettingsBuilder {
    fn from(s: RunSettings) -> Self {
        s.p
    }
}
serde_via!(RunSettings, RunSettingsBuilder);
