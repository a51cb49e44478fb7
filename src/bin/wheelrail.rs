//! The `wheelrail` command line (feature `cli`): run a scenario, analyse a measured roughness
//! record, fit a track. Exit codes: 0 success, 1 the computation failed (the message names the
//! parameter), 2 a file could not be read, parsed or written (the message names the file) or an
//! argument is invalid. A closed standard output (`| head`) ends the program quietly.
//!
//! ```text
//! cargo install wheelrail --features cli
//! wheelrail run docs/scenario.json --out results/
//! wheelrail sweep sweep.json --out results/ --shard 3/8     # one task of an array job
//! wheelrail merge results/ --out sweep.csv
//! wheelrail roughness trolley.csv --segment-m 2 --out spectrum.csv
//! wheelrail fit track.json --order 8 --out fitted.json
//! ```

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use wheelrail::fit::FitOptions;
use wheelrail::observe::{Observer, Progress, Stage, SweepObserver};
use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec, ISO3095_LONGEST_M};
use wheelrail::scenario::{AnyOutput, Scenario, Sweep, SweepRow};
use wheelrail::track::TimoshenkoTrack;

#[derive(Parser)]
#[command(
    name = "wheelrail",
    version,
    about = "Wheel/rail interaction forces and noise"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario file (docs/scenario.md): time history CSV, summary JSON, force bands CSV
    /// (for several wheels: a force column, a summary and a band file per wheel; with lateral
    /// coupling: the lateral force too, and its bands).
    Run {
        /// The scenario (JSON).
        scenario: PathBuf,
        /// Output folder (created).
        #[arg(long)]
        out: PathBuf,
        /// Stop the run (exit 1, nothing written) once it has taken this many seconds of wall
        /// time, model building included: a limit for batch jobs. The run is checked at least
        /// every 1024 samples and every few milliseconds of integration work.
        #[arg(long, value_name = "SECONDS")]
        time_limit_s: Option<f64>,
        /// Run an ensemble of N realisations of the roughness (seeds s, s+1, …; as the
        /// scenario's `"ensemble": {"seeds": N}`, which this overrides), in parallel; writes
        /// the band statistics over the seeds instead of one run's files.
        #[arg(long, value_name = "N")]
        seeds: Option<usize>,
        /// Also write SVG figures of what the run produced (the force history with the impacts
        /// marked, the force bands with their intervals and linear references, the
        /// linear/non-linear comparison, the equivalent roughness, the sound power per
        /// component, as the scenario asks for them; `wheelrail::plot::figures`).
        #[arg(long)]
        plot: bool,
    },
    /// Run a sweep file (a scenario over speeds × loads × seeds), all points or one shard;
    /// writes `sweep.csv`, or `sweep-K-of-N.csv` for a shard.
    Sweep {
        /// The sweep (JSON: `{"scenario": …, "speeds_m_per_s": […], "loads_n": […], "seeds": […]}`).
        sweep: PathBuf,
        /// Output folder (created).
        #[arg(long)]
        out: PathBuf,
        /// Only the points `i` with `i % N == K` (e.g. a Slurm array task `K` of `N`).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Merge the shard files of a sweep (`sweep-K-of-N.csv` in the folders given) into one
    /// `sweep.csv`, bit-identical to the unsharded run; every point must be present once.
    Merge {
        /// Folders holding shard files.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged file.
        #[arg(long)]
        out: PathBuf,
    },
    /// One-third-octave wavelength levels of a measured record (CSV `distance_m` and
    /// `displacement_m` or `displacement_um`), in the manner of EN 15610, with the ISO 3095:2013
    /// limit comparison.
    Roughness {
        /// The record (CSV).
        record: PathBuf,
        /// Segment length, m [default: the length that resolves the ISO 3095 limit's longest
        /// band, 400 mm, or the record's length if it is shorter].
        #[arg(long, allow_negative_numbers = true)]
        segment_m: Option<f64>,
        /// Spike curvature limit, 1/m (0: no spike removal).
        #[arg(long, default_value_t = 1e3, allow_negative_numbers = true)]
        spike_curvature_per_m: f64,
        /// Also report the r.m.s. roughness over 250–5000 Hz at this train speed, km/h.
        #[arg(long, allow_negative_numbers = true)]
        speed_kmh: Option<f64>,
        /// Write the spectrum here (CSV `wavelength_m,level_db`); otherwise to standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Fit a rational (state-space) model to a Timoshenko track (JSON), and write it with its
    /// report (JSON).
    Fit {
        /// The track (JSON, the `TimoshenkoTrack` configuration form).
        track: PathBuf,
        /// Order of the rational receptance.
        #[arg(long, default_value_t = 4)]
        order: usize,
        /// Lower end of the fit band, Hz.
        #[arg(long, default_value_t = 50.0)]
        low_hz: f64,
        /// Upper end of the fit band, Hz.
        #[arg(long, default_value_t = 5000.0)]
        high_hz: f64,
        /// Write `{"track": …, "report": …}` here; otherwise to standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// A failure and its exit code (code 0 with no message: standard output was closed early, e.g.
/// by `| head`, which ends the program quietly).
struct Failure(u8, String);

/// Writes to standard output: a closed pipe ends the program quietly, any other error is a
/// file problem (exit 2). Never panics, unlike `print!`.
fn out_text(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    match o.write_all(text.as_bytes()).and_then(|()| o.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(Failure(0, String::new())),
        Err(e) => Err(Failure(2, format!("cannot write standard output: {e}"))),
    }
}

/// Writes a line to standard error, ignoring failure (there is nowhere left to report it).
fn err_line(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

macro_rules! say {
    ($($t:tt)*) => { out_text(&format!("{}\n", format!($($t)*)))? };
}
macro_rules! note {
    ($($t:tt)*) => { err_line(&format!($($t)*)) };
}

fn file_error(path: &Path, what: &str, e: impl std::fmt::Display) -> Failure {
    Failure(2, format!("{}: {what}: {e}", path.display()))
}

/// Creates the folder `out` and checks that a file can be written in it (a probe file, removed).
fn writable_folder(out: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(out).map_err(|e| file_error(out, "cannot create", e))?;
    let probe = out.join(".wheelrail-write-check");
    std::fs::write(&probe, b"").map_err(|e| file_error(out, "cannot write in", e))?;
    // a probe that cannot be removed is harmless: the folder is writable
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Reads a regular file of at most 512 MiB (a device or a pipe is refused: it could block or
/// never end).
fn read(path: &Path) -> Result<String, Failure> {
    wheelrail::scenario::read_text_file(".", path).map_err(|e| match e {
        wheelrail::Error::Scenario { reason, .. } => Failure(2, reason),
        e => file_error(path, "cannot read", e),
    })
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| file_error(path, "cannot write", e))
}

/// A library error: a file that a scenario refers to is a file problem (2), anything else a
/// failed computation (1).
fn computation(e: wheelrail::Error) -> Failure {
    match e {
        wheelrail::Error::Scenario { .. } => Failure(2, format!("error: {e}")),
        e => Failure(1, format!("error: {e}")),
    }
}

/// A progress bar on standard error (drawn only on a terminal).
fn bar(total: u64, what: &str) -> ProgressBar {
    let b = ProgressBar::new(total);
    if let Ok(style) = ProgressStyle::with_template(&format!(
        "{what} {{bar:40}} {{pos}}/{{len}} ({{eta}} left) {{msg}}"
    )) {
        b.set_style(style);
    }
    b
}

/// A number as a short text: as written between 10⁻³ and 10⁷ in magnitude and for 0, else in
/// exponent form (a limit of 1e-300 s is not printed with its 300 digits).
fn readable(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The progress of one run (a fit, then the time steps) on a bar, stopped at the time limit
/// (`--time-limit-s`) if one is given.
struct RunBar {
    bar: ProgressBar,
    /// The start and the limit, s.
    limit: Option<(Instant, f64)>,
    /// Whether the limit stopped the run.
    stopped: bool,
    /// What the bar is showing.
    names: BarNames,
}

/// The name of what a bar shows, from the reports seen: a scenario may fit its track (several
/// steps, each counted from 0), then run, then run again with the linearised contact; each is
/// named, so that no bar seems to run backwards.
#[derive(Debug, Default)]
struct BarNames {
    /// The last report's stage and count.
    last: Option<(Stage, u64)>,
    /// The time-domain runs seen (settling and recording), and the steps of fits.
    runs: u32,
    fit_steps: u32,
}

impl BarNames {
    /// The name of the bar for the report `(stage, done)`.
    fn name(&mut self, stage: Stage, done: u64) -> String {
        let restarted = self.last.is_some_and(|(last, n)| stage == last && done < n);
        let run = matches!(stage, Stage::Settling | Stage::Recording);
        let new_run = match self.last {
            None => run,
            Some((last, _)) => {
                run && ((stage == Stage::Settling && last != Stage::Settling) || restarted)
            }
        };
        if new_run {
            self.runs += 1;
        }
        if stage == Stage::Fitting
            && (self.last.is_none_or(|(l, _)| l != Stage::Fitting) || restarted)
        {
            self.fit_steps += 1;
        }
        self.last = Some((stage, done));
        match (stage, self.runs) {
            (Stage::Fitting, _) => format!("fitting, step {}", self.fit_steps),
            (Stage::Settling | Stage::Recording, 1) => format!("{stage:?}"),
            (Stage::Settling | Stage::Recording, 2) => format!("linearised run: {stage:?}"),
            (s, k) if run => format!("run {k}: {s:?}"),
            (s, _) => format!("{s:?}"),
        }
    }
}

impl RunBar {
    /// A bar for a run; a time limit that is not a positive finite number of seconds is a bad
    /// argument.
    fn new(what: &str, time_limit_s: Option<f64>) -> Result<Self, Failure> {
        if let Some(t) = time_limit_s {
            if !(t.is_finite() && t > 0.0) {
                return Err(Failure(
                    2,
                    format!(
                        "--time-limit-s {}: must be a positive number of seconds",
                        readable(t)
                    ),
                ));
            }
        }
        Ok(Self {
            bar: bar(0, what),
            limit: time_limit_s.map(|t| (Instant::now(), t)),
            stopped: false,
            names: BarNames::default(),
        })
    }

    /// The run's result, the bar cleared; a run the limit stopped says so.
    fn finish<T>(self, r: wheelrail::Result<T>) -> Result<T, Failure> {
        self.bar.finish_and_clear();
        match (r, self.limit) {
            (Err(wheelrail::Error::Cancelled { task, done, total }), Some((_, t)))
                if self.stopped =>
            {
                Err(Failure(
                    1,
                    format!(
                        "error: stopped at the time limit of {} s (--time-limit-s), the {task} \
                         at {done} of {total}; nothing written",
                        readable(t)
                    ),
                ))
            }
            (r, _) => r.map_err(computation),
        }
    }
}

impl RunBar {
    /// `Break` once the time limit has passed (and the stop remembered).
    fn over_limit(&mut self) -> ControlFlow<()> {
        match self.limit {
            Some((start, t)) if start.elapsed().as_secs_f64() > t => {
                self.stopped = true;
                ControlFlow::Break(())
            }
            _ => ControlFlow::Continue(()),
        }
    }
}

impl Observer for RunBar {
    fn observe(&mut self, p: &Progress<'_>) -> ControlFlow<()> {
        let (stage, done) = (p.stage(), p.done());
        self.bar.set_length(p.total());
        self.bar.set_position(done);
        self.bar.set_message(self.names.name(stage, done));
        match self.limit {
            Some((start, t)) if start.elapsed().as_secs_f64() > t => {
                self.stopped = true;
                ControlFlow::Break(())
            }
            _ => ControlFlow::Continue(()),
        }
    }
}

/// The realisations of an ensemble on a run's bar, from any thread, stopped at its time limit.
struct EnsembleBar<'a>(
    std::sync::Mutex<&'a mut RunBar>,
    std::sync::atomic::AtomicUsize,
);

impl SweepObserver for EnsembleBar<'_> {
    fn point_done(&self, _index: usize, done: usize, _total: usize) -> ControlFlow<()> {
        self.1.fetch_max(done, std::sync::atomic::Ordering::Relaxed);
        let mut bar = self.0.lock().unwrap_or_else(|e| e.into_inner());
        bar.bar.set_position(done as u64);
        bar.over_limit()
    }
    fn poll(&self) -> ControlFlow<()> {
        self.0
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .over_limit()
    }
}

/// The points of a sweep on a bar (from any thread).
struct SweepBar(ProgressBar);

impl SweepObserver for SweepBar {
    fn point_done(&self, _index: usize, _done: usize, _total: usize) -> ControlFlow<()> {
        self.0.inc(1);
        ControlFlow::Continue(())
    }
}

fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run {
            scenario,
            out,
            time_limit_s,
            seeds,
            plot,
        } => run_scenario(&scenario, &out, time_limit_s, seeds, plot),
        Command::Sweep { sweep, out, shard } => run_sweep(&sweep, &out, shard.as_deref()),
        Command::Merge { dirs, out } => merge(&dirs, &out),
        Command::Roughness {
            record,
            segment_m,
            spike_curvature_per_m,
            speed_kmh,
            out,
        } => roughness(
            &record,
            segment_m,
            spike_curvature_per_m,
            speed_kmh,
            out.as_deref(),
        ),
        Command::Fit {
            track,
            order,
            low_hz,
            high_hz,
            out,
        } => fit(&track, order, low_hz, high_hz, out.as_deref()),
    }
}

/// `wheelrail run`: one scenario, whatever its configuration (one wheel, several, lateral
/// coupling): the files of `ScenarioRun::files`, the warnings, and `ScenarioRun::report`.
fn run_scenario(
    scenario: &Path,
    out: &Path,
    time_limit_s: Option<f64>,
    seeds: Option<usize>,
    plot: bool,
) -> Result<(), Failure> {
    let mut progress = RunBar::new("run", time_limit_s)?;
    let s = Scenario::from_file(scenario).map_err(|e| file_error(scenario, "invalid", e))?;
    let s = match seeds {
        Some(n) => s
            .with_ensemble(n)
            .map_err(|e| Failure(2, format!("--seeds {n}: {e}")))?,
        None => s,
    };
    // an output folder that cannot be made or written is found before the computation
    writable_folder(out)?;
    let o = match s.spec().ensemble {
        // the realisations on the thread pool, each polling the time limit
        Some(e) => {
            progress.bar.set_length(e.seeds as u64);
            progress.bar.set_message("ensemble");
            let pool = EnsembleBar(
                std::sync::Mutex::new(&mut progress),
                std::sync::atomic::AtomicUsize::new(0),
            );
            let r = s.run_ensemble_observed(&pool).map(|o| s.ensemble_run(o));
            let finished = pool.1.into_inner();
            match (r, time_limit_s) {
                (Err(wheelrail::Error::Cancelled { .. }), Some(t)) if progress.stopped => {
                    progress.bar.finish_and_clear();
                    return Err(Failure(
                        1,
                        format!(
                            "error: stopped at the time limit of {} s (--time-limit-s) with {finished} of {} realisations finished; nothing written",
                            readable(t),
                            e.seeds
                        ),
                    ));
                }
                (r, _) => progress.finish(r)?,
            }
        }
        None => {
            let o = s.run_any_observed(&mut progress);
            progress.finish(o)?
        }
    };
    let mut files = o.files().map_err(computation)?;
    if plot {
        files.extend(wheelrail::plot::figures(&o).map_err(computation)?);
    }
    // a file that cannot be written says which were written before it
    for (k, (name, text)) in files.iter().enumerate() {
        write(&out.join(name), text).map_err(|Failure(code, message)| {
            let before: Vec<&str> = files[..k].iter().map(|f| f.0.as_str()).collect();
            let written = match before.len() {
                0 => "nothing written".to_string(),
                _ => format!("written before it: {}", before.join(", ")),
            };
            Failure(code, format!("{message} ({written})"))
        })?;
    }
    for d in o.diagnostics() {
        note!("warning: {d}");
    }
    let report = o.report();
    match o.output() {
        AnyOutput::WheelSet(_) => {
            for line in report {
                say!("{line}");
            }
            say!("written to {}", out.display());
        }
        _ => say!("{}; written to {}", report.join(" "), out.display()),
    }
    Ok(())
}

/// `wheelrail sweep`: all points, or the shard `K/N`.
fn run_sweep(sweep: &Path, out: &Path, shard: Option<&str>) -> Result<(), Failure> {
    let sw = Sweep::from_file(sweep).map_err(|e| file_error(sweep, "invalid", e))?;
    let (k, n) = match shard {
        None => (0, 1),
        Some(t) => {
            let parsed = t
                .split_once('/')
                .and_then(|(a, b)| Some((a.parse().ok()?, b.parse().ok()?)));
            parsed.ok_or_else(|| Failure(2, format!("--shard {t}: expected K/N, e.g. 0/4")))?
        }
    };
    // a bad shard is a bad argument, like one that does not parse
    let indices = sw
        .shard(k, n)
        .map_err(|e| Failure(2, format!("--shard: {e}")))?;
    // an output folder that cannot be made or written is found before the computation
    writable_folder(out)?;
    let progress = SweepBar(bar(indices.len() as u64, "sweep"));
    let rows = sw.run_observed(&indices, &progress);
    progress.0.finish_and_clear();
    let rows = rows.map_err(computation)?;
    let csv = sw.csv(&rows);
    let name = if shard.is_some() {
        format!("sweep-{k}-of-{n}.csv")
    } else {
        "sweep.csv".to_string()
    };
    write(&out.join(&name), &csv)?;
    let warned = rows.iter().filter(|r| r.warnings > 0).count();
    if warned > 0 {
        note!(
            "warning: {warned} points have warnings (column `warnings`); run a point's \
             scenario alone to read them"
        );
    }
    note!(
        "{} of {} points written to {}",
        rows.len(),
        sw.len(),
        out.join(&name).display()
    );
    Ok(())
}

/// The rows of a sweep's merge so far: the sweep's point count and fingerprint (from the first
/// shard read), and each point's line once.
#[derive(Default)]
struct Merged {
    sweep: Option<(usize, String)>,
    rows: Vec<Option<String>>,
}

impl Merged {
    /// Adds the shard file `path`.
    fn add(&mut self, path: &Path) -> Result<(), Failure> {
        let invalid = |what: String| file_error(path, "invalid", what);
        let text = read(path)?;
        let mut lines = text.lines();
        // `# points N sweep FINGERPRINT`
        let head: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
        let (points, print) = match head.as_slice() {
            ["#", "points", n, "sweep", f] => (
                n.parse::<usize>()
                    .map_err(|_| invalid("the `# points N` count is not a number".into()))?,
                f.to_string(),
            ),
            _ => {
                return Err(invalid(
                    "no `# points N sweep FINGERPRINT` line (a shard of wheelrail sweep?)".into(),
                ))
            }
        };
        if points > wheelrail::limits::MAX_SWEEP_POINTS {
            return Err(invalid(format!(
                "claims {points} points, more than a sweep can have ({})",
                wheelrail::limits::MAX_SWEEP_POINTS
            )));
        }
        let expected = self.sweep.get_or_insert((points, print.clone()));
        if expected.0 != points || expected.1 != print {
            return Err(invalid(
                "belongs to another sweep (its point count or fingerprint differs)".into(),
            ));
        }
        self.rows.resize(points, None);
        if lines.next() != Some(SweepRow::CSV_HEADER) {
            return Err(invalid("the second line is not the sweep header".into()));
        }
        for (ln, line) in lines.enumerate() {
            let row = SweepRow::from_csv_line(line)
                .map_err(|e| file_error(path, &format!("line {}", ln + 3), e))?;
            match self.rows.get_mut(row.index) {
                Some(slot @ None) => *slot = Some(line.to_string()),
                Some(Some(_)) => return Err(invalid(format!("point {} appears twice", row.index))),
                None => return Err(invalid(format!("point {} is beyond the sweep", row.index))),
            }
        }
        Ok(())
    }
}

/// `wheelrail merge`: the shard files of the folders into one `sweep.csv`.
fn merge(dirs: &[PathBuf], out: &Path) -> Result<(), Failure> {
    let mut merged = Merged::default();
    for dir in dirs {
        let entries = std::fs::read_dir(dir).map_err(|e| file_error(dir, "cannot read", e))?;
        let mut names: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("sweep-") && n.ends_with(".csv"))
            })
            .collect();
        names.sort();
        for path in names {
            merged.add(&path)?;
        }
    }
    let Some((points, print)) = merged.sweep else {
        return Err(Failure(
            2,
            "merge: no sweep-K-of-N.csv files in the folders given".into(),
        ));
    };
    if let Some(i) = merged.rows.iter().position(Option::is_none) {
        return Err(Failure(
            2,
            format!("merge: point {i} of {points} is missing"),
        ));
    }
    let mut csv = format!(
        "# points {points} sweep {print}\n{}\n",
        SweepRow::CSV_HEADER
    );
    for r in merged.rows.into_iter().flatten() {
        csv.push_str(&r);
        csv.push('\n');
    }
    write(out, &csv)?;
    note!("{points} points merged into {}", out.display());
    Ok(())
}

/// `wheelrail roughness`: the wavelength levels of a measured record, with the ISO 3095 limit
/// comparison.
fn roughness(
    record: &Path,
    segment_m: Option<f64>,
    spike_curvature_per_m: f64,
    speed_kmh: Option<f64>,
    out: Option<&Path>,
) -> Result<(), Failure> {
    let text = read(record)?;
    let (x, r) =
        wheelrail::csv::profile_from_csv(&text).map_err(|e| file_error(record, "invalid", e))?;
    let mut spec = ProfileAnalysisSpec {
        // exactly 0 switches spike removal off; anything else is validated
        spike_curvature_per_m: (spike_curvature_per_m != 0.0).then_some(spike_curvature_per_m),
        ..ProfileAnalysisSpec::default()
    };
    // by default the segments resolve the limit's whole range, the record permitting
    let needed_m = spec
        .segment_length_resolving_m(ISO3095_LONGEST_M)
        .map_err(computation)?;
    spec.segment_length_m = segment_m.unwrap_or(needed_m);
    let analysis = ProfileAnalysis::new(spec).map_err(computation)?;
    let m = analysis
        .analyse_record(&x, &r)
        .map_err(|e| Failure(1, format!("{}: cannot be analysed: {e}", record.display())))?;
    let iso = m.compare_iso3095().map_err(computation)?;
    let record_m = x.last().copied().unwrap_or(0.0) - x.first().copied().unwrap_or(0.0);
    // every step that can fail comes before the spectrum is written: a failing command
    // writes nothing
    if let Some(kmh) = speed_kmh {
        rms_at_speed(&m, kmh)?;
    }
    let csv = wheelrail::csv::roughness_spectrum_to_csv(m.spectrum());
    match out {
        Some(p) => write(p, &csv)?,
        None => out_text(&csv)?,
    }
    note!(
        "{} segment{} of {} m, {} spikes removed, longest resolved wavelength {:.1} mm{}",
        m.segments(),
        if m.segments() == 1 { "" } else { "s" },
        m.segment_length_m(),
        m.spikes_removed(),
        1e3 * m.longest_resolved_wavelength_m(),
        match segment_m {
            Some(_) => String::new(),
            None if record_m < needed_m => format!(
                " (the record is shorter than the {needed_m:.1} m segments that resolve the \
                 limit's 400 mm band: one segment of its length)"
            ),
            None => " (the segments that resolve the limit's 400 mm band)".to_string(),
        }
    );
    note!(
        "{}",
        iso3095_verdict(&iso, m.longest_resolved_wavelength_m())
    );
    Ok(())
}

/// A one-third-octave band-centre wavelength (m) by its nominal name in mm (the R10 preferred
/// numbers: 31.623 mm is the 31.5 mm band, 398.1 mm the 400 mm band).
fn nominal_mm(w: f64) -> String {
    const R10: [f64; 11] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0];
    let v = 1e3 * w;
    if !(v.is_finite() && v > 0.0) {
        return format!("{v}");
    }
    let decade = 10f64.powf(v.log10().floor());
    let m = v / decade;
    let nearest = R10
        .iter()
        .copied()
        .min_by(|a, b| (m / a).ln().abs().total_cmp(&(m / b).ln().abs()))
        .unwrap_or(m);
    // the name as printed: 400, 31.5, 3.15, 0.8
    format!("{}", (nearest * decade * 1e3).round() / 1e3)
}

/// The ISO 3095 verdict as a line: met, exceeded (with the worst band) or not assessed, and
/// the bands not assessed.
fn iso3095_verdict(iso: &wheelrail::roughness::LimitComparison, longest_resolved_m: f64) -> String {
    use wheelrail::roughness::Verdict;
    let mm = nominal_mm;
    // bands longer than the segments resolve, and bands shorter than the spacing resolves
    let (long, short): (Vec<f64>, Vec<f64>) = iso
        .not_assessed_m()
        .iter()
        .partition(|w| **w > longest_resolved_m);
    let list = |bands: &[f64], cure: &str| match bands {
        [] => String::new(),
        [one] => format!(
            "; the {} mm band not assessed ({cure} resolve it)",
            mm(*one)
        ),
        [first, .., last] => format!(
            "; the bands {}–{} mm not assessed ({cure} resolve them)",
            mm(*first),
            mm(*last)
        ),
    };
    let unassessed = format!(
        "{}{}",
        list(&long, "longer segments"),
        list(&short, "a finer sample spacing would")
    );
    let worst = iso
        .worst()
        .map(|b| {
            format!(
                " (worst band {} mm: {:+.1} dB)",
                mm(b.wavelength_m),
                b.excess_db()
            )
        })
        .unwrap_or_default();
    let verdict = match iso.verdict() {
        Verdict::Met => "met in every band, 400–3.15 mm",
        Verdict::Exceeded => "exceeded",
        Verdict::NotAssessed => "not assessed over its whole range; met in the bands assessed",
    };
    format!("ISO 3095:2013 limit {verdict}{worst}{unassessed}")
}

/// The r.m.s. roughness of a measured record over 250–5000 Hz at `kmh` (`--speed-kmh`), and
/// the energy-conserving value where it differs by more than 1 dB.
fn rms_at_speed(m: &wheelrail::roughness::MeasuredRoughness, kmh: f64) -> Result<(), Failure> {
    if !(kmh > 0.0 && kmh <= 3600.0) {
        return Err(Failure(
            2,
            format!("--speed-kmh {}: must lie in (0, 3600] km/h", readable(kmh)),
        ));
    }
    let v = wheelrail::units::km_per_h(kmh);
    let rms = m.spectrum().rms_m(v, 250.0, 5000.0).map_err(computation)?;
    note!(
        "r_rms over 250–5000 Hz at {kmh} km/h: {:.3} µm (the bands the record resolves)",
        1e6 * rms
    );
    let bands = wheelrail::spectrum::BandSet::new(250.0, 5000.0).map_err(computation)?;
    let kept = m
        .spectrum()
        .to_frequency_bands_conserving(v, bands)
        .map_err(computation)?
        .rms();
    if (20.0 * (kept / rms).log10()).abs() > 1.0 || (rms == 0.0 && kept > 0.0) {
        note!(
            "note: with the energy of each wavelength band conserved it is {:.3} µm \
             (a narrow-band roughness between band centres; see \
             RoughnessSpectrum::to_frequency_bands_conserving)",
            1e6 * kept
        );
    }
    Ok(())
}

/// `wheelrail fit`: a rational model of a Timoshenko track, with its report.
fn fit(
    track: &Path,
    order: usize,
    low_hz: f64,
    high_hz: f64,
    out: Option<&Path>,
) -> Result<(), Failure> {
    let text = read(track)?;
    // the parser speaks of scenarios; this file is a track
    let t: TimoshenkoTrack = wheelrail::scenario::from_json_str(&text).map_err(|e| match e {
        wheelrail::Error::Scenario { path, reason } => {
            file_error(track, "invalid", format!("track: at `{path}`: {reason}"))
        }
        e => file_error(track, "invalid", e),
    })?;
    let options = FitOptions::builder()
        .order(order)
        .low_hz(low_hz)
        .high_hz(high_hz)
        .build()
        .map_err(computation)?;
    let mut progress = RunBar::new("fit", None)?;
    let fitted = wheelrail::track::RationalTrack::fit_observed(&t, &options, &mut progress);
    let (fitted, report) = progress.finish(fitted)?;
    let json = serde_json::to_string_pretty(&serde_json::json!({
        "track": fitted,
        "report": report,
    }))
    .map_err(|e| Failure(1, format!("error: fit: {e}")))?;
    match out {
        Some(p) => write(p, &json)?,
        None => out_text(&format!("{json}\n"))?,
    }
    note!(
        "order {order} over {low_hz}–{high_hz} Hz: {:.2} dB rms, {:.2} dB max, static \
         error {:+.2} %",
        report.rms_error_db(),
        report.max_error_db(),
        100.0 * report.static_error()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(0, _)) => ExitCode::SUCCESS,
        Err(Failure(code, message)) => {
            note!("{message}");
            ExitCode::from(code)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{BarNames, Stage};

    /// The bar's names over a scenario that fits its track in three steps, runs, and runs
    /// again with the linearised contact: the fit's steps and the two runs are named apart.
    #[test]
    fn bars_name_each_fit_step_and_each_run() {
        let mut b = BarNames::default();
        let reports = [
            (Stage::Fitting, 0, "fitting, step 1"),
            (Stage::Fitting, 40, "fitting, step 1"),
            (Stage::Fitting, 0, "fitting, step 2"),
            (Stage::Fitting, 9, "fitting, step 2"),
            (Stage::Fitting, 3, "fitting, step 3"),
            (Stage::Settling, 0, "Settling"),
            (Stage::Settling, 900, "Settling"),
            (Stage::Recording, 0, "Recording"),
            (Stage::Recording, 5000, "Recording"),
            (Stage::Settling, 0, "linearised run: Settling"),
            (Stage::Recording, 10, "linearised run: Recording"),
            (Stage::Recording, 2, "run 3: Recording"),
        ];
        for (stage, done, name) in reports {
            assert_eq!(b.name(stage, done), name, "{stage:?} {done}");
        }
        // a run without settling starts at recording
        let mut r = BarNames::default();
        assert_eq!(r.name(Stage::Recording, 0), "Recording");
        assert_eq!(r.name(Stage::Recording, 7), "Recording");
    }
}
