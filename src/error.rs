//! The crate's error type and the validation helpers every constructor uses.
//!
//! Every fallible function in `wheelrail` returns [`Result<T>`]; user input never causes a panic,
//! and an `Ok` never holds NaN or ∞. Errors carry the name of the offending parameter as the caller
//! wrote it (with its unit, and with a path such as `pad.stiffness_n_per_m` or
//! `modes[3].frequency_hz` for nested values) and the rejected value, printed in scientific
//! notation so that `1e300` stays readable:
//!
//! ```
//! let e = wheelrail::wheel::RigidWheel::new(-600.0).unwrap_err();
//! assert_eq!(e.to_string(), "invalid parameter `mass_kg` = -6e2: must lie in [1e-9, 1e12]");
//! assert_eq!(e.parameter(), Some("mass_kg"));
//! ```

/// The most characters of any one text (a parameter name, a path, a reason) shown in an error
/// message; a longer text is cut there and ends in `…`. Every message is therefore at most a few
/// thousand characters, whatever the input (a CSV cell of a million digits, a JSON key of a
/// megabyte).
pub const MAX_MESSAGE_TEXT_CHARS: usize = 1000;

/// The most characters of a value quoted from the caller's input (a CSV cell, a header) inside a
/// message; a longer value is cut there and ends in `…`.
pub const MAX_QUOTED_CHARS: usize = 80;

/// `text` cut to `limit` characters, with `…` where it was cut.
fn cut(text: &str, limit: usize) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(limit) {
        None => std::borrow::Cow::Borrowed(text),
        Some((end, _)) => std::borrow::Cow::Owned(format!("{}…", &text[..end])),
    }
}

/// A text of an error message, cut to [`MAX_MESSAGE_TEXT_CHARS`].
fn capped(text: &str) -> std::borrow::Cow<'_, str> {
    cut(text, MAX_MESSAGE_TEXT_CHARS)
}

/// A value quoted from the caller's input, cut to [`MAX_QUOTED_CHARS`].
pub(crate) fn quoted(text: &str) -> std::borrow::Cow<'_, str> {
    cut(text, MAX_QUOTED_CHARS)
}

/// A number as a short, readable text: as written (`2.5`, `-0.25`) between 10⁻³ and 10⁷ in
/// magnitude and for 0, else in exponent form (`5e-324`, not its 324 digits).
pub(crate) fn readable(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A bound of a range as a short text: [`readable`], and at most five significant digits
/// beyond that (`2.2251e-308` for `f64::MIN_POSITIVE`, not all 17).
pub(crate) fn bound(x: f64) -> String {
    let s = readable(x);
    if s.len() <= 12 {
        return s;
    }
    let e = format!("{x:.4e}");
    match e.split_once('e') {
        Some((m, exp)) if m.contains('.') => {
            format!("{}e{exp}", m.trim_end_matches('0').trim_end_matches('.'))
        }
        _ => e,
    }
}

/// Convenient alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in `wheelrail`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A scalar parameter is NaN, infinite or outside its admissible range.
    #[error("invalid parameter `{}` = {value:e}: {}", capped(.name), capped(.reason))]
    InvalidParameter {
        /// Parameter name, with its unit where it has one (e.g. `mass_kg`).
        name: String,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: String,
    },
    /// A sequence (spectrum, table, sample vector) is empty, too short or inconsistent.
    #[error("invalid input `{}`: {}", capped(.name), capped(.reason))]
    InvalidInput {
        /// Name of the sequence.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// Two sequences that must have the same length do not.
    #[error("length mismatch: `{}` has {found} entries, expected {expected}", capped(.name))]
    LengthMismatch {
        /// Name of the sequence with the wrong length.
        name: String,
        /// Its length.
        found: usize,
        /// The length it must have.
        expected: usize,
    },
    /// A size derived from the caller's numbers exceeds one of the documented
    /// [`limits`](crate::limits); nothing was allocated.
    #[error("`{}` = {value:e} asks for {requested:e} {what}, more than the limit {limit:e} (see wheelrail::limits)", capped(.name))]
    TooLarge {
        /// The parameter whose value leads to the size.
        name: String,
        /// That parameter's value.
        value: f64,
        /// What is counted (samples, steps, bands …).
        what: &'static str,
        /// The size it asks for.
        requested: f64,
        /// The limit.
        limit: f64,
    },
    /// A requested frequency range contains no one-third-octave band.
    #[error("no one-third-octave band lies within {low_hz:e} Hz .. {high_hz:e} Hz")]
    EmptyBandRange {
        /// Lower end of the requested range, Hz.
        low_hz: f64,
        /// Upper end of the requested range, Hz.
        high_hz: f64,
    },
    /// A rational fit could not meet its physical requirements (stable, passive, bounded, static
    /// receptance) or failed numerically.
    #[error("rational fit failed: {}", capped(.reason))]
    FitFailed {
        /// Why the fit failed.
        reason: String,
    },
    /// The time step is too coarse for the stiffest part of the coupled model.
    #[error(
        "time step {step_s:e} s is too coarse: the model's fastest time scale \
         ({max_frequency_hz:e} Hz) needs a step of at most {max_step_s:e} s"
    )]
    StepTooCoarse {
        /// The requested step, s.
        step_s: f64,
        /// The fastest time scale of the coupled model, as a frequency, Hz.
        max_frequency_hz: f64,
        /// The largest admissible step for the chosen integrator, s.
        max_step_s: f64,
    },
    /// The output sample rate is too low for the models with a fixed number of substeps.
    #[error(
        "sample rate {sample_rate_hz:e} Hz is too low: the coupled model's fastest time scale \
         ({max_frequency_hz:e} Hz) needs at least {min_sample_rate_hz:e} Hz with this integrator \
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
    #[error("solver diverged at t = {time_s:e} s: {reason}")]
    Diverged {
        /// Simulation time at which divergence was detected, s.
        time_s: f64,
        /// What was detected.
        reason: &'static str,
    },
    /// An adaptive integrator could not meet its tolerance with a step above its minimum.
    #[error("step size collapsed to {step_s:e} s at t = {time_s:e} s")]
    StepSizeTooSmall {
        /// Simulation time, s.
        time_s: f64,
        /// The step size that fell below the minimum, s.
        step_s: f64,
    },
    /// An adaptive integrator needed more trial steps in one output interval than it may take.
    #[error("more than {limit} trial steps in one output interval at t = {time_s:e} s: loosen the tolerances or raise the sample rate")]
    TooManySteps {
        /// Simulation time, s.
        time_s: f64,
        /// The limit on trial steps per output interval.
        limit: u64,
    },
    /// An [`Observer`](crate::observe::Observer) asked a long call to stop.
    #[error("{task} cancelled by the observer after {done} of {total}")]
    Cancelled {
        /// What was cancelled (`run`, `fit`, `study`, `sweep`).
        task: &'static str,
        /// Units of work done (samples, iterations, points).
        done: u64,
        /// Units of work in all.
        total: u64,
    },
    /// A scenario or configuration file could not be understood.
    #[error("scenario: at `{}`: {}", capped(.path), capped(.reason))]
    Scenario {
        /// Where in the document, e.g. `wheel.mass_spring.mass_kg` (`.` for the top level).
        path: String,
        /// What is wrong.
        reason: String,
    },
}

impl Error {
    /// The name of the parameter or input the error is about, if it is about one.
    pub fn parameter(&self) -> Option<&str> {
        match self {
            Error::InvalidParameter { name, .. }
            | Error::InvalidInput { name, .. }
            | Error::LengthMismatch { name, .. }
            | Error::TooLarge { name, .. } => Some(name),
            _ => None,
        }
    }

    /// The same error with its parameter name prefixed by `prefix` (`pad` + `stiffness_n_per_m`
    /// → `pad.stiffness_n_per_m`), for errors raised while validating a nested value.
    pub fn within(mut self, prefix: &str) -> Self {
        if let Error::InvalidParameter { name, .. }
        | Error::InvalidInput { name, .. }
        | Error::LengthMismatch { name, .. }
        | Error::TooLarge { name, .. } = &mut self
        {
            *name = if name.starts_with('[') {
                format!("{prefix}{name}")
            } else {
                format!("{prefix}.{name}")
            };
        }
        self
    }

    /// The same error with the parameter `from` named `to` instead (a call that passes its own
    /// argument on to a function whose parameter has another name).
    pub(crate) fn renamed(mut self, from: &str, to: &str) -> Self {
        if let Error::InvalidParameter { name, .. }
        | Error::InvalidInput { name, .. }
        | Error::LengthMismatch { name, .. }
        | Error::TooLarge { name, .. } = &mut self
        {
            if name == from {
                *name = to.to_string();
            }
        }
        self
    }

    /// An [`Error::InvalidParameter`].
    pub(crate) fn param(name: &str, value: f64, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: name.to_string(),
            value,
            reason: reason.into(),
        }
    }

    /// An [`Error::InvalidInput`].
    pub(crate) fn input(name: &str, reason: impl Into<String>) -> Self {
        Error::InvalidInput {
            name: name.to_string(),
            reason: reason.into(),
        }
    }
}

/// Validation helpers shared by every constructor in the crate (and available to models written
/// outside it).
///
/// Each returns the value unchanged when it is admissible, or an [`Error::InvalidParameter`]
/// naming the parameter.
pub mod validate {
    use super::{Error, Result};

    /// The value must be finite (not NaN, not ±∞).
    pub fn finite(name: &str, value: f64) -> Result<f64> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(Error::param(name, value, "must be finite"))
        }
    }

    /// The value must be finite and strictly positive.
    pub fn positive(name: &str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(Error::param(name, value, "must be positive"))
        }
    }

    /// The value must be finite and not negative.
    pub fn non_negative(name: &str, value: f64) -> Result<f64> {
        finite(name, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(Error::param(name, value, "must not be negative"))
        }
    }

    /// The value must be finite and lie in the closed interval `[low, high]`.
    pub fn in_range(name: &str, value: f64, low: f64, high: f64) -> Result<f64> {
        finite(name, value)?;
        if (low..=high).contains(&value) {
            Ok(value)
        } else {
            Err(Error::param(
                name,
                value,
                format!(
                    "must lie in [{}, {}]",
                    super::bound(low),
                    super::bound(high)
                ),
            ))
        }
    }

    /// The value must be finite and lie in one of the [physical ranges](crate::limits).
    pub fn in_limits(name: &str, value: f64, range: &std::ops::RangeInclusive<f64>) -> Result<f64> {
        in_range(name, value, *range.start(), *range.end())
    }

    /// Every entry must be finite; the sequence must not be empty.
    pub fn finite_slice(name: &str, values: &[f64]) -> Result<()> {
        if values.is_empty() {
            return Err(Error::input(name, "must not be empty"));
        }
        if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::input(
                name,
                format!("entry {i} is {v:e}, must be finite"),
            ));
        }
        Ok(())
    }

    /// The sequence must have the expected length.
    pub fn same_len(name: &str, found: usize, expected: usize) -> Result<()> {
        if found == expected {
            Ok(())
        } else {
            Err(Error::LengthMismatch {
                name: name.to_string(),
                found,
                expected,
            })
        }
    }

    /// The sequence must not be longer than `limit` (one of [`crate::limits`]).
    pub fn max_len(name: &str, len: usize, limit: usize, what: &'static str) -> Result<()> {
        if len <= limit {
            Ok(())
        } else {
            Err(Error::TooLarge {
                name: name.to_string(),
                value: len as f64,
                what,
                requested: len as f64,
                limit: limit as f64,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::bound;
    use super::validate::*;
    use super::Error;

    #[test]
    fn bounds_are_short() {
        assert_eq!(bound(f64::MIN_POSITIVE), "2.2251e-308");
        assert_eq!(bound(1e-6), "1e-6");
        assert_eq!(bound(0.25), "0.25");
        assert_eq!(bound(1e8), "1e8");
        assert_eq!(bound(1.0 / 3.0), "3.3333e-1");
    }

    #[test]
    fn validators_name_the_parameter() {
        let e = positive("mass_kg", -600.0).unwrap_err();
        assert_eq!(e, Error::param("mass_kg", -600.0, "must be positive"));
        assert_eq!(
            e.to_string(),
            "invalid parameter `mass_kg` = -6e2: must be positive"
        );
        let big = finite("x", 1e300).unwrap();
        assert_eq!(big, 1e300);
        assert!(positive("x", -1e300)
            .unwrap_err()
            .to_string()
            .contains("-1e300"));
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
        assert!(max_len("levels", 5, 4, "entries").is_err());
    }

    #[test]
    fn nested_names() {
        let e = positive("stiffness_n_per_m", -1.0)
            .unwrap_err()
            .within("pad");
        assert_eq!(e.parameter(), Some("pad.stiffness_n_per_m"));
        let e = positive("frequency_hz", -1.0)
            .unwrap_err()
            .within("[3]")
            .within("modes");
        assert_eq!(e.parameter(), Some("modes[3].frequency_hz"));
    }
}
