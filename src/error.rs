//! The crate's error type and the validation helpers every constructor uses.
//!
//! Every fallible function in `wheelrail` returns [`Result<T>`]; user input is never allowed to
//! cause a panic or a silent NaN. Errors carry the name of the offending parameter (with its unit)
//! and the value that was rejected, so that a message such as
//!
//! ```text
//! invalid parameter `mass_kg` = -600: must be positive
//! ```
//!
//! points straight at the mistake.

/// Convenient alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in `wheelrail`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scalar parameter is NaN, infinite or outside its admissible range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name, with its unit where it has one (e.g. `mass_kg`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A sequence (spectrum, table, sample vector) is empty, too short or inconsistent.
    #[error("invalid input `{name}`: {reason}")]
    InvalidInput {
        /// Name of the sequence.
        name: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// Two sequences that must have the same length do not.
    #[error("length mismatch: `{name}` has {found} entries, expected {expected}")]
    LengthMismatch {
        /// Name of the sequence with the wrong length.
        name: &'static str,
        /// Its length.
        found: usize,
        /// The length it must have.
        expected: usize,
    },
    /// A requested frequency range contains no one-third-octave band.
    #[error("no one-third-octave band lies within {low_hz} Hz .. {high_hz} Hz")]
    EmptyBandRange {
        /// Lower end of the requested range, Hz.
        low_hz: f64,
        /// Upper end of the requested range, Hz.
        high_hz: f64,
    },
    /// A rational fit could not be made stable or was otherwise unusable.
    #[error("rational fit failed: {reason}")]
    FitFailed {
        /// Why the fit failed.
        reason: String,
    },
    /// The time step is too coarse for the stiffest part of the coupled model.
    #[error(
        "time step {step_s} s is too coarse: the model's highest natural frequency \
         {max_frequency_hz:.1} Hz needs a step of at most {max_step_s} s"
    )]
    StepTooCoarse {
        /// The requested step, s.
        step_s: f64,
        /// The highest natural frequency found in the coupled model, Hz.
        max_frequency_hz: f64,
        /// The largest admissible step for the chosen integrator, s.
        max_step_s: f64,
    },
    /// The output sample rate is too low for the models with a fixed number of substeps.
    #[error(
        "sample rate {sample_rate_hz} Hz is too low: the coupled model's fastest time scale \
         ({max_frequency_hz:.1} Hz) needs at least {min_sample_rate_hz:.0} Hz with this integrator \
         (or use automatic substeps)"
    )]
    SampleRateTooLow {
        /// The requested sample rate, Hz.
        sample_rate_hz: f64,
        /// The smallest admissible sample rate, Hz.
        min_sample_rate_hz: f64,
        /// The fastest time scale of the coupled model, as a frequency, Hz.
        max_frequency_hz: f64,
    },
    /// The integration produced a non-finite state or force.
    #[error("solver diverged at t = {time_s} s: {reason}")]
    Diverged {
        /// Simulation time at which divergence was detected, s.
        time_s: f64,
        /// What was detected.
        reason: &'static str,
    },
    /// An adaptive integrator could not meet its tolerance with a step above its minimum.
    #[error("step size collapsed to {step_s} s at t = {time_s} s")]
    StepSizeTooSmall {
        /// Simulation time, s.
        time_s: f64,
        /// The step size that fell below the minimum, s.
        step_s: f64,
    },
    /// The user's progress observer asked the run to stop.
    #[error("run cancelled by the observer at t = {time_s} s")]
    Cancelled {
        /// Simulation time at cancellation, s.
        time_s: f64,
    },
    /// A scenario file could not be understood.
    #[error("scenario: {reason}")]
    Scenario {
        /// What is wrong, naming the field.
        reason: String,
    },
}

/// Validation helpers shared by every constructor in the crate.
///
/// Each returns the value unchanged when it is admissible, or an [`Error::InvalidParameter`]
/// naming the parameter.
pub mod validate {
    use super::{Error, Result};

    /// The value must be finite (not NaN, not ±∞).
    pub fn finite(name: &'static str, value: f64) -> Result<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Error::InvalidParameter {
                name,
                value,
                reason: "must be finite",
            })
        }
    }

    /// The value must be finite and strictly positive.
    pub fn positive(name: &'static str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(Error::InvalidParameter {
                name,
                value,
                reason: "must be positive",
            })
        }
    }

    /// The value must be finite and not negative.
    pub fn non_negative(name: &'static str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(Error::InvalidParameter {
                name,
                value,
                reason: "must not be negative",
            })
        }
    }

    /// The value must be finite and lie in the closed interval `[low, high]`.
    pub fn in_range(name: &'static str, value: f64, low: f64, high: f64) -> Result<f64> {
        finite(name, value)?;
        if (low..=high).contains(&value) {
            Ok(value)
        } else {
            Err(Error::InvalidParameter {
                name,
                value,
                reason: "is outside its admissible range",
            })
        }
    }

    /// Every entry must be finite; the sequence must not be empty.
    pub fn finite_slice(name: &'static str, values: &[f64]) -> Result<()> {
        if values.is_empty() {
            return Err(Error::InvalidInput {
                name,
                reason: "must not be empty".into(),
            });
        }
        if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::InvalidInput {
                name,
                reason: format!("entry {i} is {v}, must be finite"),
            });
        }
        Ok(())
    }

    /// The sequence must have the expected length.
    pub fn same_len(name: &'static str, found: usize, expected: usize) -> Result<()> {
        if found == expected {
            Ok(())
        } else {
            Err(Error::LengthMismatch {
                name,
                found,
                expected,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::validate::*;
    use super::Error;

    #[test]
    fn validators_name_the_parameter() {
        let e = positive("mass_kg", -600.0).unwrap_err();
        assert_eq!(
            e,
            Error::InvalidParameter {
                name: "mass_kg",
                value: -600.0,
                reason: "must be positive"
            }
        );
        assert_eq!(
            e.to_string(),
            "invalid parameter `mass_kg` = -600: must be positive"
        );
        assert!(finite("x", f64::NAN).is_err());
        assert!(finite("x", f64::INFINITY).is_err());
        assert!(positive("x", 0.0).is_err());
        assert_eq!(non_negative("eta", 0.0).unwrap(), 0.0);
        assert!(non_negative("eta", -1e-3).is_err());
        assert!(in_range("nu", 0.3, 0.0, 0.5).is_ok());
        assert!(in_range("nu", 0.6, 0.0, 0.5).is_err());
        assert!(finite_slice("levels", &[]).is_err());
        assert!(finite_slice("levels", &[1.0, f64::NAN]).is_err());
        assert!(same_len("levels", 3, 4).is_err());
    }
}
