//! The Python extension module `wheelrail._wheelrail`: a thin layer over the Rust crate (no
//! physics here). The pure-Python package `wheelrail` (python/wheelrail) re-exports it and adds
//! the progress bar, the plots and the Dask sweeps.
//!
//! Every long call runs the crate on a thread of its own with the GIL released; the calling
//! thread waits in slices of 50 ms, checking for signals (Ctrl-C) and calling the progress
//! callback between them, so that `KeyboardInterrupt` cancels the computation through the
//! crate's observer and reaches the caller.

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicU8, Ordering};
use std::time::Duration;
use wheelrail::observe::{Observer, Progress, Stage, SweepObserver};

mod blocks;
mod scenario;

pyo3::create_exception!(
    wheelrail,
    WheelrailError,
    PyValueError,
    "An error of the wheelrail crate. `parameter` names the offending parameter or the path in \
     the document (None when the error is not about one), `value` is the rejected number \
     (None when there is none)."
);
pyo3::create_exception!(
    wheelrail,
    InvalidParameterError,
    WheelrailError,
    "A scalar parameter is NaN, infinite or outside its admissible range."
);
pyo3::create_exception!(
    wheelrail,
    InvalidInputError,
    WheelrailError,
    "An input (an array, a file, a text) is malformed, empty or inconsistent."
);
pyo3::create_exception!(
    wheelrail,
    TooLargeError,
    WheelrailError,
    "An input asks for more than the crate's limits (wheelrail::limits)."
);
pyo3::create_exception!(
    wheelrail,
    FitFailedError,
    WheelrailError,
    "A rational fit of a track failed its physical requirements."
);
pyo3::create_exception!(
    wheelrail,
    SolverError,
    WheelrailError,
    "The time-domain solver cannot run or diverged (step too coarse, sample rate too low, \
     divergence, step-size collapse, too many steps)."
);
pyo3::create_exception!(
    wheelrail,
    ScenarioError,
    WheelrailError,
    "A scenario or sweep document is invalid (syntax, a field unknown or missing, a file that cannot be read): `parameter` is the field's path. A value a model refuses is an InvalidParameterError naming its path."
);
pyo3::create_exception!(
    wheelrail,
    CancelledError,
    WheelrailError,
    "The computation was cancelled (by the progress callback returning False)."
);

/// The Python exception of a crate error: the subclass of its kind, with `parameter` and
/// `value` set.
pub(crate) fn py_error(e: wheelrail::Error) -> PyErr {
    use wheelrail::Error as E;
    let msg = e.to_string();
    let (err, value) = match &e {
        E::InvalidParameter { value, .. } => (InvalidParameterError::new_err(msg), Some(*value)),
        E::TooLarge { value, .. } => (TooLargeError::new_err(msg), Some(*value)),
        E::InvalidInput { .. } | E::LengthMismatch { .. } | E::EmptyBandRange { .. } => {
            (InvalidInputError::new_err(msg), None)
        }
        E::FitFailed { .. } => (FitFailedError::new_err(msg), None),
        E::StepTooCoarse { .. }
        | E::SampleRateTooLow { .. }
        | E::Diverged { .. }
        | E::StepSizeTooSmall { .. }
        | E::TooManySteps { .. } => (SolverError::new_err(msg), None),
        E::Cancelled { .. } => (CancelledError::new_err(msg), None),
        // a document's value the model refuses is an invalid parameter (at its path)
        E::Scenario { reason, .. } if reason.starts_with("invalid parameter `") => {
            (InvalidParameterError::new_err(msg), None)
        }
        E::Scenario { .. } => (ScenarioError::new_err(msg), None),
        _ => (WheelrailError::new_err(msg), None),
    };
    let (parameter, value) = match &e {
        E::Scenario { path, reason } => inner_parameter(path, reason),
        E::EmptyBandRange { .. } => (Some("low_hz".to_string()), value),
        _ => (e.parameter().map(str::to_string), value),
    };
    Python::attach(|py| {
        let v = err.value(py);
        // setting attributes on a fresh exception instance cannot fail but for memory
        let _ = v.setattr("parameter", parameter);
        let _ = v.setattr("value", value);
    });
    err
}

/// The parameter a scenario error is about, with its path, and its value: the document path
/// of the error joined to the name inside its reason (`settings` and "invalid parameter
/// `preload_n` = 0e0: …" give `settings.preload_n` and 0), else the path alone (`None` for
/// the document's root).
fn inner_parameter(path: &str, reason: &str) -> (Option<String>, Option<f64>) {
    let join = |name: &str| {
        if path == "." || path.is_empty() {
            name.to_string()
        } else if name.starts_with('[') {
            format!("{path}{name}")
        } else {
            format!("{path}.{name}")
        }
    };
    let quoted = |after: &str| -> Option<(String, &str)> {
        let start = reason.find(after)? + after.len();
        let rest = &reason[start..];
        let end = rest.find('`')?;
        Some((rest[..end].to_string(), &rest[end + 1..]))
    };
    if let Some((name, rest)) = quoted("invalid parameter `") {
        let value = rest
            .strip_prefix(" = ")
            .and_then(|v| v.split(':').next())
            .and_then(|v| v.trim().parse::<f64>().ok());
        return (Some(join(&name)), value);
    }
    for lead in ["invalid input `", "length mismatch: `"] {
        if let Some((name, _)) = quoted(lead) {
            return (Some(join(&name)), None);
        }
    }
    if let Some(name) = reason.strip_prefix('`').and_then(|r| r.split('`').next()) {
        // `name` = value asks for … (too large)
        let value = reason
            .split(" = ")
            .nth(1)
            .and_then(|v| v.split_whitespace().next())
            .and_then(|v| v.parse::<f64>().ok());
        return (Some(join(name)), value);
    }
    (
        (path != "." && !path.is_empty()).then(|| path.to_string()),
        None,
    )
}

/// `Result<T, wheelrail::Error>` into `PyResult<T>`.
pub(crate) trait IntoPy<T> {
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for wheelrail::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(py_error)
    }
}

/// A `ValueError` of the crate's kind for an argument of the Python layer.
pub(crate) fn bad_argument(name: &str, reason: impl std::fmt::Display) -> PyErr {
    py_error(wheelrail::Error::InvalidInput {
        name: name.to_string(),
        reason: reason.to_string(),
    })
}

/// A 1-D array of real numbers from any array-like (`numpy` array of floats or integers, list,
/// tuple), copied. A complex, boolean, string or object array is a `TypeError` naming the
/// argument; another dimension a `ValueError` naming it and its shape. NaN and ∞ are left for
/// the crate to refuse (it names the element) unless `finite` asks for it here.
pub(crate) fn floats(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("asarray", (obj,)).map_err(|e| {
        let e = PyTypeError::new_err(format!("`{name}`: not an array of numbers ({e})"));
        let _ = e.value(py).setattr("parameter", name);
        e
    })?;
    let kind: String = a.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = a.getattr("dtype")?.str()?.to_string();
        let e = PyTypeError::new_err(format!(
            "`{name}`: expected real numbers (a float or integer array), got dtype {dtype}"
        ));
        let _ = e.value(py).setattr("parameter", name);
        return Err(e);
    }
    let ndim: usize = a.getattr("ndim")?.extract()?;
    if ndim != 1 {
        let shape = a.getattr("shape")?.str()?.to_string();
        return Err(bad_argument(
            name,
            format!("must be one-dimensional, has shape {shape}"),
        ));
    }
    let f = a.call_method1("astype", ("float64",))?;
    let arr: PyReadonlyArray1<'_, f64> = f.extract()?;
    Ok(arr.as_array().iter().copied().collect())
}

/// [`floats`], every element finite (else an error naming `name[i]` and its value).
pub(crate) fn finite_floats(
    py: Python<'_>,
    name: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<Vec<f64>> {
    let v = floats(py, name, obj)?;
    if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(py_error(wheelrail::Error::InvalidParameter {
            name: format!("{name}[{i}]"),
            value: *x,
            reason: "must be finite".into(),
        }));
    }
    Ok(v)
}

/// A numpy array of `v`.
pub(crate) fn array(py: Python<'_>, v: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    v.into_pyarray(py)
}

/// A JSON text as Python objects (`json.loads`).
pub(crate) fn from_json_text<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// A value of the crate (anything `Serialize`) as plain Python objects.
pub(crate) fn to_python<'py, T: serde::Serialize + ?Sized>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value)
        .map_err(|e| PyRuntimeError::new_err(format!("cannot convert a result: {e}")))?;
    from_json_text(py, &text)
}

/// A document given as a JSON text or as Python objects (a dict), as JSON text.
pub(crate) fn json_text(py: Python<'_>, name: &str, doc: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = doc.extract::<String>() {
        // a bare name (`"standard_fit"`) is the JSON string of that name
        let bare = !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        return Ok(
            if bare && serde_json::from_str::<serde_json::Value>(&s).is_err() {
                format!("\"{s}\"")
            } else {
                s
            },
        );
    }
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    kwargs.set_item("default", wrap_pyfunction!(json_default, py)?)?;
    json.call_method("dumps", (doc,), Some(&kwargs))
        .and_then(|s| s.extract::<String>())
        .map_err(|e| {
            bad_argument(
                name,
                format!("is neither a JSON text nor JSON-serialisable plain data (dicts, lists, numbers, strings; no NaN): {e}"),
            )
        })
}

/// What `json.dumps` makes of an object it does not know: a numpy scalar or array (anything
/// with `tolist`) as its plain values.
#[pyfunction]
fn json_default<'py>(o: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if o.hasattr("tolist")? {
        return o.call_method0("tolist");
    }
    Err(PyTypeError::new_err(format!(
        "Object of type {} is not JSON serializable",
        o.get_type().name()?
    )))
}

/// A model of the crate from a JSON text or Python objects, its errors named under `name`.
pub(crate) fn model<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    name: &str,
    doc: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let text = json_text(py, name, doc)?;
    wheelrail::scenario::from_json_str::<T>(&text)
        .map_err(|e| match e {
            wheelrail::Error::Scenario { path, reason } => wheelrail::Error::Scenario {
                path: if path == "." {
                    name.to_string()
                } else {
                    format!("{name}.{path}")
                },
                reason,
            },
            other => other.within(name),
        })
        .py()
}

/// What the computing thread reports and the waiting thread reads: progress, and the request
/// to stop.
#[derive(Default)]
pub(crate) struct Monitor {
    cancel: AtomicBool,
    done: AtomicU64,
    total: AtomicU64,
    stage: AtomicU8,
}

impl Monitor {
    /// Whether the caller asked to stop.
    pub(crate) fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn flow(&self) -> ControlFlow<()> {
        if self.cancel.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    fn stage_name(code: u8) -> &'static str {
        match code {
            1 => "settling",
            2 => "recording",
            3 => "fitting",
            4 => "study",
            5 => "points",
            _ => "starting",
        }
    }
}

/// The crate's observer of one run, on the computing thread.
pub(crate) struct Watch<'a>(pub &'a Monitor);

impl Observer for Watch<'_> {
    fn observe(&mut self, p: &Progress<'_>) -> ControlFlow<()> {
        let code = match p.stage() {
            Stage::Settling => 1,
            Stage::Recording => 2,
            Stage::Fitting => 3,
            Stage::Study => 4,
            _ => 0,
        };
        self.0.stage.store(code, Ordering::Relaxed);
        self.0.done.store(p.done(), Ordering::Relaxed);
        self.0.total.store(p.total(), Ordering::Relaxed);
        self.0.flow()
    }
}

impl SweepObserver for Monitor {
    fn point_done(&self, _index: usize, done: usize, total: usize) -> ControlFlow<()> {
        self.stage.store(5, Ordering::Relaxed);
        self.done.store(done as u64, Ordering::Relaxed);
        self.total.store(total as u64, Ordering::Relaxed);
        self.flow()
    }

    fn poll(&self) -> ControlFlow<()> {
        self.flow()
    }
}

/// Runs `work` on a thread of its own with the GIL released. Meanwhile this thread checks for
/// signals and calls `progress(done, total, stage)` every 50 ms (when the numbers changed): a
/// `KeyboardInterrupt` or an exception of the callback, or a callback returning `False`,
/// cancels the work, and the exception (or [`CancelledError`]) is raised once it has stopped.
pub(crate) fn supervised<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Monitor) -> wheelrail::Result<T> + Send,
) -> PyResult<T> {
    let monitor = Monitor::default();
    let mut pending: Option<PyErr> = None;
    let mut shown = (u64::MAX, u64::MAX, u8::MAX);
    let signal = (std::sync::Mutex::new(false), std::sync::Condvar::new());
    let result = std::thread::scope(|s| {
        let (monitor, signal_ref) = (&monitor, &signal);
        let handle = s.spawn(move || {
            let r = work(monitor);
            // the waiting thread wakes at once, not at the end of its slice
            let (done, wake) = signal_ref;
            *done
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner) = true;
            wake.notify_all();
            r
        });
        loop {
            let finished = py.detach(|| {
                let (done, wake) = &signal;
                let guard = done
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                let (guard, _) = wake
                    .wait_timeout_while(guard, Duration::from_millis(50), |d| !*d)
                    .unwrap_or_else(std::sync::PoisonError::into_inner);
                *guard
            });
            if pending.is_none() {
                if let Err(e) = py.check_signals() {
                    monitor.cancel.store(true, Ordering::Relaxed);
                    pending = Some(e);
                }
            }
            let stopped = monitor.cancel.load(Ordering::Relaxed);
            if let (Some(cb), None, false) = (progress, &pending, stopped) {
                let now = (
                    monitor.done.load(Ordering::Relaxed),
                    monitor.total.load(Ordering::Relaxed),
                    monitor.stage.load(Ordering::Relaxed),
                );
                if now != shown || finished {
                    shown = now;
                    // None continues; any other false value (False, 0, numpy.False_) stops
                    let stop = cb
                        .call1((now.0, now.1, Monitor::stage_name(now.2)))
                        .and_then(|r| Ok(!r.is_none() && !r.is_truthy()?));
                    match stop {
                        Ok(true) => monitor.cancel.store(true, Ordering::Relaxed),
                        Ok(false) => {}
                        Err(e) => {
                            monitor.cancel.store(true, Ordering::Relaxed);
                            pending = Some(e);
                        }
                    }
                }
            }
            if finished {
                break;
            }
        }
        handle.join()
    });
    let result = result.map_err(|_| {
        PyRuntimeError::new_err(
            "wheelrail panicked: this is a bug of the crate; please report it with the input",
        )
    })?;
    match pending {
        Some(e) => Err(e),
        None => result.py(),
    }
}

/// The module.
#[pymodule]
fn _wheelrail(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // numpy's C API is loaded here, once: loaded later, inside an argument's conversion, a
    // pending KeyboardInterrupt would make its loading fail (and rust-numpy panic)
    let _ = numpy::PyArray1::<f64>::zeros(py, 0, false);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("WheelrailError", py.get_type::<WheelrailError>())?;
    m.add(
        "InvalidParameterError",
        py.get_type::<InvalidParameterError>(),
    )?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("TooLargeError", py.get_type::<TooLargeError>())?;
    m.add("FitFailedError", py.get_type::<FitFailedError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("CancelledError", py.get_type::<CancelledError>())?;
    scenario::register(m)?;
    blocks::register(m)?;
    Ok(())
}
