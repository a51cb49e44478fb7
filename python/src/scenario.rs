//! Scenarios, their runs, sweeps and sweep results.

use crate::{array, from_json_text, json_text, supervised, to_python, IntoPy, Watch};
use numpy::PyArray1;
use pyo3::exceptions::{PyIndexError, PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyType};
use std::path::PathBuf;
use wheelrail::scenario::{AnyOutput, ScenarioRun, SweepRow};

/// What `__reduce__` returns: the function that rebuilds the object, and its arguments.
pub(crate) type Reduced<'py, A> = (Bound<'py, PyAny>, A);

/// A complete run (wheel, track, contact, integrator, excitation, settings, speed, bands,
/// outputs), validated: the JSON scenario format of `docs/scenario.md`.
///
/// `Scenario(spec, base_dir=None)` takes the document as a dict (plain Python data) or as a JSON
/// text; `base_dir` is the folder relative file paths in it are taken from (default: the working
/// directory). `Scenario.from_file(path)` reads a file (its folder is the base).
#[pyclass(module = "wheelrail._wheelrail", frozen)]
pub struct Scenario {
    pub(crate) inner: wheelrail::scenario::Scenario,
}

fn scenario_kind(s: &wheelrail::scenario::Scenario) -> &'static str {
    let spec = s.spec();
    if spec.ensemble.is_some() {
        "ensemble"
    } else if spec.wheels.is_some() {
        "wheel_set"
    } else if spec.lateral.is_some() {
        "lateral"
    } else {
        "single"
    }
}

#[pymethods]
impl Scenario {
    #[new]
    #[pyo3(signature = (spec, base_dir = None))]
    fn new(py: Python<'_>, spec: &Bound<'_, PyAny>, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Ok(Self {
            inner: parse(&document(py, spec)?, absolute(base_dir)?)?,
        })
    }

    /// Reads a JSON scenario file; relative paths in it are taken from its folder.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: read(&path)?,
        })
    }

    /// The scenario as JSON text (numbers read back exactly).
    fn to_json(&self) -> PyResult<String> {
        self.inner.to_json().py()
    }

    /// The scenario as plain Python data (every default filled in).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json_text(py, &self.to_json()?)
    }

    /// The folder relative file paths are taken from (None: the working directory).
    #[getter]
    fn base_dir(&self) -> Option<PathBuf> {
        self.inner.base_dir().map(PathBuf::from)
    }

    /// What `run()` runs: "single", "ensemble", "wheel_set" or "lateral".
    #[getter]
    fn kind(&self) -> &'static str {
        scenario_kind(&self.inner)
    }

    /// Runs the scenario (the configuration it describes: one wheel, an ensemble of roughness
    /// seeds, a wheel set or lateral coupling) with the GIL released. `progress(done, total,
    /// stage)` is called from this thread as the run proceeds (return False to stop it);
    /// Ctrl-C stops it with KeyboardInterrupt.
    #[pyo3(signature = (progress = None))]
    fn run(&self, py: Python<'_>, progress: Option<&Bound<'_, PyAny>>) -> PyResult<Run> {
        let inner = &self.inner;
        let run = supervised(py, progress, |m| inner.run_any_observed(&mut Watch(m)))?;
        Ok(Run {
            kind: scenario_kind(inner),
            run,
            files: std::sync::OnceLock::new(),
        })
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Reduced<'py, (String, Option<PathBuf>)>> {
        Ok((
            py.get_type::<Scenario>().getattr("_restore")?,
            (self.to_json()?, self.base_dir()),
        ))
    }

    #[staticmethod]
    fn _restore(json: String, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Ok(Self {
            inner: parse(&json, base_dir)?,
        })
    }

    fn __repr__(&self) -> String {
        let s = self.inner.spec();
        format!(
            "Scenario(kind={:?}, speed_m_per_s={}, preload_n={}, duration_s={})",
            scenario_kind(&self.inner),
            s.speed_m_per_s,
            s.settings.preload_n(),
            s.settings.duration_s()
        )
    }
}

/// A folder as an absolute path (relative paths in a document are read from it, also after the
/// object was pickled and sent elsewhere); `None` and the empty path stay the working directory.
fn absolute(dir: Option<PathBuf>) -> PyResult<Option<PathBuf>> {
    match dir {
        Some(d) if !d.as_os_str().is_empty() => std::path::absolute(&d)
            .map(Some)
            .map_err(|e| crate::bad_argument("base_dir", format!("{}: {e}", d.display()))),
        _ => Ok(None),
    }
}

/// A scenario or a sweep: read from JSON, its relative paths taken from a folder.
trait Doc: Sized {
    fn from_json(json: &str) -> wheelrail::Result<Self>;
    fn with_base_dir(self, dir: Option<PathBuf>) -> Self;
}

impl Doc for wheelrail::scenario::Scenario {
    fn from_json(json: &str) -> wheelrail::Result<Self> {
        Self::from_json(json)
    }
    fn with_base_dir(self, dir: Option<PathBuf>) -> Self {
        self.with_base_dir(dir)
    }
}

impl Doc for wheelrail::scenario::Sweep {
    fn from_json(json: &str) -> wheelrail::Result<Self> {
        Self::from_json(json)
    }
    fn with_base_dir(self, dir: Option<PathBuf>) -> Self {
        self.with_base_dir(dir)
    }
}

/// A document from its JSON text, relative paths from `base_dir`.
fn parse<D: Doc>(json: &str, base_dir: Option<PathBuf>) -> PyResult<D> {
    Ok(D::from_json(json).py()?.with_base_dir(base_dir))
}

/// A document from its file (an unreadable file named `path`), relative paths from its folder.
fn read<D: Doc>(path: &std::path::Path) -> PyResult<D> {
    let text = wheelrail::scenario::read_text_file("path", path).py()?;
    parse(&text, absolute(path.parent().map(PathBuf::from))?)
}

/// A scenario or sweep document as JSON text: a dict, or a text that is JSON (a text that is
/// not, e.g. a file's name, is refused with a hint).
fn document(py: Python<'_>, spec: &Bound<'_, PyAny>) -> PyResult<String> {
    let text = json_text(py, "spec", spec)?;
    if spec.extract::<String>().is_ok() && !text.trim_start().starts_with('{') {
        let shown: String = text.chars().take(60).collect();
        return Err(crate::bad_argument(
            "spec",
            format!("`{shown}` is not a JSON document (for a file, use from_file(path))"),
        ));
    }
    Ok(text)
}

/// Point indices from any iterable of integers, checked before they are gathered: at most the
/// sweep's own limit, each an integer (not a bool, not a float) below `points`.
fn point_indices(obj: &Bound<'_, PyAny>, points: usize) -> PyResult<Vec<usize>> {
    let limit = wheelrail::limits::MAX_SWEEP_POINTS;
    if let Ok(n) = obj.len() {
        if n > limit {
            return Err(crate::bad_argument(
                "indices",
                format!("holds {n} indices, more than a sweep has points at most ({limit})"),
            ));
        }
    }
    let mut out = Vec::new();
    for (k, item) in obj.try_iter()?.enumerate() {
        let item = item?;
        if k >= limit {
            return Err(crate::bad_argument(
                "indices",
                format!("holds more than {limit} indices"),
            ));
        }
        let name = format!("indices[{k}]");
        if item.is_instance_of::<pyo3::types::PyBool>() {
            return Err(PyTypeError::new_err(format!(
                "`{name}`: a bool is not a point index"
            )));
        }
        let i: i128 = item.extract().map_err(|_| {
            let kind = item
                .get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default();
            PyTypeError::new_err(format!(
                "`{name}`: expected an integer point index, got {kind}"
            ))
        })?;
        if i < 0 || i >= points as i128 {
            return Err(PyIndexError::new_err(format!(
                "`{name}` = {i}: a sweep of {points} points has indices 0 ..= {}",
                points.saturating_sub(1)
            )));
        }
        out.push(i as usize);
    }
    Ok(out)
}

/// A finished run of a scenario: the files `wheelrail run` writes (`files()`), the summary as a
/// dict, the time history as numpy arrays (`record()`), any CSV result as columns (`table()`).
#[pyclass(module = "wheelrail._wheelrail", frozen)]
pub struct Run {
    kind: &'static str,
    run: ScenarioRun,
    files: std::sync::OnceLock<Vec<(String, String)>>,
}

impl Run {
    fn files_list(&self) -> PyResult<&Vec<(String, String)>> {
        if let Some(f) = self.files.get() {
            return Ok(f);
        }
        let f = self.run.files().py()?;
        Ok(self.files.get_or_init(|| f))
    }

    fn file(&self, name: &str) -> PyResult<&str> {
        let files = self.files_list()?;
        files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.as_str())
            .ok_or_else(|| {
                let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
                crate::bad_argument(
                    "name",
                    format!(
                        "`{name}` is not a file of this run (it has {})",
                        names.join(", ")
                    ),
                )
            })
    }
}

#[pymethods]
impl Run {
    /// "single", "ensemble", "wheel_set" or "lateral".
    #[getter]
    fn kind(&self) -> &'static str {
        self.kind
    }

    /// The files `wheelrail run` writes for this run, name → text, in its order (the same
    /// bytes).
    fn files<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, t) in self.files_list()? {
            d.set_item(n, t)?;
        }
        Ok(d)
    }

    /// The summary (`summary.json`) as plain Python data.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json_text(py, self.file("summary.json")?)
    }

    /// The warnings of the run, as sentences.
    #[getter]
    fn diagnostics(&self) -> Vec<String> {
        self.run
            .diagnostics()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// The warnings of the run as plain data (kind and numbers).
    fn diagnostics_data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.run.diagnostics())
    }

    /// The lines `wheelrail run` prints.
    fn report(&self) -> Vec<String> {
        self.run.report()
    }

    /// A CSV file of the run (`files()`) as columns: header name → numpy float array (an empty
    /// field, a band without energy or a value not given, is NaN).
    fn table<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
        csv_columns(py, name, self.csv_text(name)?)
    }

    /// The text of one CSV file of the run (as `table` checks it: a CSV file of this run).
    fn csv_text(&self, name: &str) -> PyResult<&str> {
        let text = self.file(name)?;
        if !name.ends_with(".csv") {
            return Err(crate::bad_argument(
                "name",
                format!("`{name}` is not a CSV file (read it from files())"),
            ));
        }
        Ok(text)
    }

    /// The names of the run's files, in `files()`'s order (their texts are not copied).
    fn file_names(&self) -> PyResult<Vec<String>> {
        Ok(self.files_list()?.iter().map(|(n, _)| n.clone()).collect())
    }

    /// The recorded time history, column name → numpy array: `time_s` (from the start of the
    /// record), `force_n`, `compression_m`, `wheel_displacement_m`, `rail_displacement_m`,
    /// `excitation_m`, `run_time_s` (from the start of the run) for one wheel; the columns of
    /// `time_history.csv` for a wheel set and a lateral run. Not kept by an ensemble.
    fn record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        match self.run.output() {
            AnyOutput::Single(o) => {
                let s = o.simulation();
                let d = PyDict::new(py);
                let col = |v: Vec<f64>| -> Bound<'py, PyArray1<f64>> { array(py, v) };
                d.set_item(
                    "time_s",
                    col((0..s.len()).map(|i| s.record_time_s(i)).collect()),
                )?;
                d.set_item("force_n", col(s.force_n().to_vec()))?;
                d.set_item("compression_m", col(s.compression_m().to_vec()))?;
                d.set_item(
                    "wheel_displacement_m",
                    col(s.wheel_displacement_m().to_vec()),
                )?;
                d.set_item("rail_displacement_m", col(s.rail_displacement_m().to_vec()))?;
                d.set_item("excitation_m", col(s.excitation_m().to_vec()))?;
                d.set_item("run_time_s", col(s.times_s().collect()))?;
                Ok(d)
            }
            AnyOutput::WheelSet(o) => csv_columns(py, "time_history", &o.time_history_csv()),
            AnyOutput::Lateral(o) => csv_columns(py, "time_history", &o.time_history_csv()),
            _ => Err(crate::bad_argument(
                "record",
                "an ensemble keeps no time history: run one of its seeds as a single scenario",
            )),
        }
    }

    fn __repr__(&self) -> String {
        format!("Run(kind={:?}, report={:?})", self.kind, self.run.report())
    }
}

/// A CSV text with a header line as columns: numbers as float arrays (an empty field NaN), a
/// column of `true`/`false` as a bool array, any other as an array of strings.
pub(crate) fn csv_columns<'py>(
    py: Python<'py>,
    _name: &str,
    text: &str,
) -> PyResult<Bound<'py, PyDict>> {
    // comment lines (`# contact filter: …`) come before the header
    let mut lines = text.lines().skip_while(|l| l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap_or("").split(',').collect();
    let mut cells: Vec<Vec<&str>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (j, cell) in line.split(',').enumerate() {
            if let Some(c) = cells.get_mut(j) {
                c.push(cell);
            }
        }
    }
    let np = py.import("numpy")?;
    let d = PyDict::new(py);
    for (h, c) in header.into_iter().zip(cells) {
        let numbers: Option<Vec<f64>> = c
            .iter()
            .map(|x| {
                if x.is_empty() {
                    Some(f64::NAN)
                } else {
                    x.parse::<f64>().ok()
                }
            })
            .collect();
        if let Some(v) = numbers {
            d.set_item(h, array(py, v))?;
        } else if c.iter().all(|x| *x == "true" || *x == "false") {
            let v: Vec<bool> = c.iter().map(|x| *x == "true").collect();
            d.set_item(h, np.call_method1("array", (v,))?)?;
        } else {
            d.set_item(h, np.call_method1("array", (c,))?)?;
        }
    }
    Ok(d)
}

/// The most threads a sweep runs on.
const MAX_THREADS: usize = 1024;

/// A scenario run over speeds × loads × roughness seeds (the sweep format of
/// `docs/scenario.md`). `Sweep(spec, base_dir=None)` from a dict or JSON text,
/// `Sweep.from_file(path)`.
#[pyclass(module = "wheelrail._wheelrail", frozen)]
pub struct Sweep {
    inner: wheelrail::scenario::Sweep,
}

#[pymethods]
impl Sweep {
    #[new]
    #[pyo3(signature = (spec, base_dir = None))]
    fn new(py: Python<'_>, spec: &Bound<'_, PyAny>, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Ok(Self {
            inner: parse(&document(py, spec)?, absolute(base_dir)?)?,
        })
    }

    /// Reads a JSON sweep file; relative paths in its scenario are taken from its folder.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            inner: read(&path)?,
        })
    }

    /// The sweep as JSON text.
    fn to_json(&self) -> PyResult<String> {
        self.inner.to_json().py()
    }

    /// The sweep as plain Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json_text(py, &self.to_json()?)
    }

    /// The folder relative file paths are taken from.
    #[getter]
    fn base_dir(&self) -> Option<PathBuf> {
        self.inner.base_dir().map(PathBuf::from)
    }

    /// 16 hex digits that tell sweeps apart (shard files carry it).
    #[getter]
    fn fingerprint(&self) -> String {
        self.inner.fingerprint()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// The indices of shard `k` of `n` (`i % n == k`).
    fn shard(&self, k: usize, n: usize) -> PyResult<Vec<usize>> {
        self.inner.shard(k, n).py()
    }

    /// The scenario of point `index` and its roughness seed (None: not a seeded excitation).
    fn scenario_at(&self, index: usize) -> PyResult<(Scenario, Option<u64>)> {
        if index >= self.inner.len() {
            return Err(PyIndexError::new_err(format!(
                "point {index} of a sweep of {} points",
                self.inner.len()
            )));
        }
        let (inner, seed) = self.inner.scenario_at(index).py()?;
        Ok((Scenario { inner }, seed))
    }

    /// Runs the points `indices` (default: all) with the GIL released, on `threads` threads
    /// (default: rayon's pool, every core), and returns their rows in the order given: equal
    /// bit for bit to `wheelrail sweep`'s, whatever the threads or the grouping of points.
    /// `progress(done, total, stage)` as for `Scenario.run`; Ctrl-C stops the sweep.
    #[pyo3(signature = (indices = None, progress = None, threads = None))]
    fn run(
        &self,
        py: Python<'_>,
        indices: Option<&Bound<'_, PyAny>>,
        progress: Option<&Bound<'_, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<SweepResult> {
        let indices = match indices {
            None => (0..self.inner.len()).collect(),
            Some(obj) => point_indices(obj, self.inner.len())?,
        };
        let pool = match threads {
            None => None,
            Some(n) if n == 0 || n > MAX_THREADS => {
                return Err(crate::py_error(wheelrail::Error::InvalidParameter {
                    name: "threads".into(),
                    value: n as f64,
                    reason: format!("must lie in [1, {MAX_THREADS}]"),
                }))
            }
            Some(n) => Some(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| PyRuntimeError::new_err(format!("threads: {e}")))?,
            ),
        };
        let sweep = &self.inner;
        let rows = supervised(py, progress, |m| match &pool {
            Some(p) => p.install(|| sweep.run_observed(&indices, m)),
            None => sweep.run_observed(&indices, m),
        })?;
        Ok(SweepResult {
            sweep: self.inner.clone(),
            rows,
        })
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Reduced<'py, (String, Option<PathBuf>)>> {
        Ok((
            py.get_type::<Sweep>().getattr("_restore")?,
            (self.to_json()?, self.base_dir()),
        ))
    }

    #[staticmethod]
    fn _restore(json: String, base_dir: Option<PathBuf>) -> PyResult<Self> {
        Ok(Self {
            inner: parse(&json, base_dir)?,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Sweep(points={}, fingerprint={:?})",
            self.inner.len(),
            self.inner.fingerprint()
        )
    }
}

/// The rows of some or all points of a sweep.
#[pyclass(module = "wheelrail._wheelrail", frozen)]
pub struct SweepResult {
    sweep: wheelrail::scenario::Sweep,
    rows: Vec<SweepRow>,
}

#[pymethods]
impl SweepResult {
    /// The rows, each a dict of the `sweep.csv` columns (None for an empty field).
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &self.rows)
    }

    /// The points' indices, in the order of the rows.
    #[getter]
    fn indices(&self) -> Vec<usize> {
        self.rows.iter().map(|r| r.index).collect()
    }

    /// Whether every point of the sweep is present once.
    #[getter]
    fn complete(&self) -> bool {
        self.rows.len() == self.sweep.len()
            && self.rows.iter().enumerate().all(|(i, r)| r.index == i)
    }

    /// The sweep's points count.
    #[getter]
    fn points(&self) -> usize {
        self.sweep.len()
    }

    /// The fingerprint of the sweep the rows belong to.
    #[getter]
    fn fingerprint(&self) -> String {
        self.sweep.fingerprint()
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    /// The text `wheelrail sweep` writes (`sweep.csv`, or a shard's file for some points).
    fn to_csv(&self) -> String {
        self.sweep.csv(&self.rows)
    }

    /// The results of parts of one sweep as one, ordered by point index. A part of another
    /// sweep, or a point that appears twice, is an error.
    #[classmethod]
    fn concat(_cls: &Bound<'_, PyType>, parts: &Bound<'_, PyList>) -> PyResult<Self> {
        let mut sweep: Option<wheelrail::scenario::Sweep> = None;
        let mut rows: Vec<SweepRow> = Vec::new();
        for (k, part) in parts.iter().enumerate() {
            let part = part
                .cast::<SweepResult>()
                .map_err(|_| crate::bad_argument(&format!("parts[{k}]"), "is not a SweepResult"))?;
            let p = part.get();
            match &sweep {
                None => sweep = Some(p.sweep.clone()),
                Some(s)
                    if s.fingerprint() != p.sweep.fingerprint()
                        || s.base_dir() != p.sweep.base_dir() =>
                {
                    return Err(crate::bad_argument(
                        &format!("parts[{k}]"),
                        "belongs to another sweep (its fingerprint or its base folder differs)",
                    ))
                }
                Some(_) => {}
            }
            rows.extend_from_slice(&p.rows);
        }
        let sweep = sweep.ok_or_else(|| crate::bad_argument("parts", "must not be empty"))?;
        rows.sort_by_key(|r| r.index);
        if let Some(w) = rows.windows(2).find(|w| w[0].index == w[1].index) {
            return Err(crate::bad_argument(
                "parts",
                format!("point {} appears twice", w[0].index),
            ));
        }
        Ok(Self { sweep, rows })
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Reduced<'py, (String, Option<PathBuf>, String)>> {
        let rows = serde_json::to_string(&self.rows)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok((
            py.get_type::<SweepResult>().getattr("_restore")?,
            (
                self.sweep.to_json().py()?,
                self.sweep.base_dir().map(PathBuf::from),
                rows,
            ),
        ))
    }

    #[staticmethod]
    fn _restore(sweep: String, base_dir: Option<PathBuf>, rows: String) -> PyResult<Self> {
        let sweep: wheelrail::scenario::Sweep = parse(&sweep, base_dir)?;
        let rows: Vec<SweepRow> =
            serde_json::from_str(&rows).map_err(|e| crate::bad_argument("rows", e.to_string()))?;
        if let Some(r) = rows.iter().find(|r| r.index >= sweep.len()) {
            return Err(crate::bad_argument(
                "rows",
                format!("point {} is beyond the sweep of {}", r.index, sweep.len()),
            ));
        }
        Ok(Self { sweep, rows })
    }

    fn __repr__(&self) -> String {
        format!(
            "SweepResult(rows={}, points={}, complete={})",
            self.rows.len(),
            self.sweep.len(),
            self.complete()
        )
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scenario>()?;
    m.add_class::<Run>()?;
    m.add_class::<Sweep>()?;
    m.add_class::<SweepResult>()?;
    Ok(())
}
