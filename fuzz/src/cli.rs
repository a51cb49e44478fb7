//! The `wheelrail` command line (feature `cli`) on every JSON block of `docs/scenario.md`: a
//! scenario block is written as it stands, any other block is spliced into the base document of
//! its kind (`docs/scenario.json`, `docs/scenario_bogie.json` for `wheels`,
//! `docs/scenario_lateral.json` for `lateral`), and `wheelrail run` runs it with
//! `--time-limit-s` ([`TIME_LIMIT_S`], or a hostile value that must be refused), so a run must
//! stay within the CPU budget (its CPU measured as the waited-for child's). Every block as it
//! stands is also run once without a limit (the probe beside the cases) and must finish within
//! the same budget or, for a document whose work the guide documents as longer, within that
//! documented time: a fit of a `discrete` target is documented as "a few seconds" (it evaluates
//! the Floquet receptance some 500–1500 times and draws its progress), and is allowed
//! [`DOCUMENTED_FIT_S`]. A run must exit 0, 1 or 2, and its error must be short and not empty.
//!
//! The binary is `$WHEELRAIL_BIN`, or `wheelrail` beside this executable
//! (`cargo build --release --features cli --bin wheelrail` with the same target directory). A missing binary, or one older than a file in `src/`, is not run: the family
//! then does nothing and the report says so.

use crate::cx::{children_cpu_s, Cx, Kind, CPU_BUDGET_S, MAX_ERROR_BYTES};
use serde_json::Value;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

const GUIDE: &str = include_str!("../../docs/scenario.md");
const BOGIE: &str = include_str!("../../docs/scenario_bogie.json");
const LATERAL: &str = include_str!("../../docs/scenario_lateral.json");
/// The `--time-limit-s` of the family's runs: it must stop any run within [`CPU_BUDGET_S`].
const TIME_LIMIT_S: f64 = 1.5;
/// Time limits that must be refused (exit 2) or stop a run at once.
const HOSTILE_TIME_LIMITS: [&str; 9] = [
    "nan", "-1", "0", "inf", "-inf", "5e-324", "1e-300", "abc", "",
];
/// Wall time after which a run is killed (and reported `slow`), s.
const KILL_AFTER_S: f64 = 30.0;

/// A JSON block of the guide: the line of its fence, its type, its text.
pub struct Block {
    pub line: usize,
    pub kind: &'static str,
    pub text: String,
}

/// Every ```json block of `docs/scenario.md` with the type named above it.
pub fn blocks() -> Vec<Block> {
    let mut out = Vec::new();
    let mut kind = "scenario";
    let mut open: Option<(usize, String)> = None;
    for (i, line) in GUIDE.lines().enumerate() {
        let t = line.trim();
        if let Some(k) = t
            .strip_prefix("<!-- type: ")
            .and_then(|r| r.strip_suffix(" -->"))
        {
            kind = k;
        } else if t == "```json" {
            open = Some((i + 1, String::new()));
        } else if t == "```" && open.is_some() {
            if let Some((line, text)) = open.take() {
                out.push(Block { line, kind, text });
            }
        } else if let Some((_, b)) = open.as_mut() {
            b.push_str(line);
            b.push('\n');
        }
    }
    out
}

/// The scenario document a block runs as (`None`: the block is not JSON).
pub fn document(b: &Block) -> Option<Value> {
    if b.kind == "sweep" {
        // a sweep file is run by `wheelrail sweep`, not `wheelrail run`
        return None;
    }
    let v: Value = serde_json::from_str(&b.text).ok()?;
    if b.kind == "scenario" {
        return Some(v);
    }
    let base = match b.kind {
        "wheels" => BOGIE,
        "lateral" => LATERAL,
        _ => crate::json::SCENARIO,
    };
    let mut doc: Value = serde_json::from_str(base).ok()?;
    doc[b.kind] = v;
    Some(doc)
}

/// The binary, once per process, or why it is not run.
pub fn binary() -> &'static Result<PathBuf, String> {
    static BIN: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    BIN.get_or_init(find_binary)
}

fn newest_source(dir: &Path) -> Option<std::time::SystemTime> {
    let mut newest = None;
    for e in std::fs::read_dir(dir).ok()?.flatten() {
        let p = e.path();
        let t = if p.is_dir() {
            newest_source(&p)
        } else {
            e.metadata().ok().and_then(|m| m.modified().ok())
        };
        newest = newest.max(t);
    }
    newest
}

fn find_binary() -> Result<PathBuf, String> {
    let path = match std::env::var_os("WHEELRAIL_BIN") {
        Some(p) => PathBuf::from(p),
        None => {
            // target/release/fuzz, beside target/release/wheelrail
            let exe = std::env::current_exe().map_err(|e| e.to_string())?;
            let release = exe.parent().ok_or("no target folder")?;
            release.join("wheelrail")
        }
    };
    let built = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .map_err(|_| format!("{} not found: build it with `cargo build --release --features cli --bin wheelrail`", path.display()))?;
    // the crate's sources, beside this package's folder
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../src");
    if newest_source(&src).is_some_and(|s| s > built) {
        return Err(format!("{} is older than src/: rebuild it (`cargo build --release --features cli --bin wheelrail`)", path.display()));
    }
    Ok(path)
}

/// What one run of the command line did.
pub struct Outcome {
    pub code: Option<i32>,
    pub cpu_s: f64,
    pub wall_s: f64,
    pub killed: bool,
    pub stderr: String,
}

/// Runs `wheelrail run` on `doc` in a fresh folder (removed afterwards), with
/// `--time-limit-s time_limit` when one is given.
pub fn run(bin: &Path, doc: &str, tag: &str, time_limit: Option<&str>) -> std::io::Result<Outcome> {
    let dir = std::env::temp_dir().join(format!("wheelrail-fuzz-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    std::fs::write(dir.join("scenario.json"), doc)?;
    let cpu0 = children_cpu_s();
    let t0 = Instant::now();
    let mut child = Command::new(bin)
        .args(["run", "scenario.json", "--out", "out"])
        .args(time_limit.map(|t| format!("--time-limit-s={t}")))
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()?;
    let mut err = child.stderr.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = err.as_mut() {
            let _ = e.read_to_string(&mut s);
        }
        s
    });
    let mut killed = false;
    let status = loop {
        if let Some(s) = child.try_wait()? {
            break s;
        }
        if t0.elapsed().as_secs_f64() > KILL_AFTER_S {
            let _ = child.kill();
            killed = true;
            break child.wait()?;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let out = Outcome {
        code: status.code(),
        cpu_s: children_cpu_s() - cpu0,
        wall_s: t0.elapsed().as_secs_f64(),
        killed,
        stderr: reader.join().unwrap_or_default(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    Ok(out)
}

/// CPU seconds allowed to a run whose document fits a discrete track (documented as a few
/// seconds in docs/scenario.md).
pub const DOCUMENTED_FIT_S: f64 = 10.0;

/// The CPU budget of a run of `doc`: [`DOCUMENTED_FIT_S`] for a discrete-track fit, else the
/// harness's budget.
pub fn budget_s(doc: &Value) -> f64 {
    if doc["track"]["fit"]["target"].get("discrete").is_some() {
        DOCUMENTED_FIT_S
    } else {
        CPU_BUDGET_S
    }
}

/// The findings of one run: a panic or a signal, the CPU budget, the error text.
pub fn judge(cx: &mut Cx, call: &str, o: &Outcome, budget_s: f64) {
    let last = o
        .stderr
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("");
    let last: String = last.chars().take(300).collect();
    cx.tally(call, o.code == Some(0));
    if o.killed || o.cpu_s > budget_s {
        let how = if o.killed { "killed after" } else { "took" };
        cx.find(
            Kind::Slow,
            call,
            format!(
                "{how} {:.2} s CPU ({:.2} s wall) and cannot be cancelled",
                o.cpu_s, o.wall_s
            ),
        );
    }
    match o.code {
        Some(0..=2) => {}
        Some(101) => cx.find(Kind::Panic, call, last.clone()),
        c if !o.killed => cx.find(Kind::Abort, call, format!("exit {c:?}: {last}")),
        _ => {}
    }
    if o.code.is_some_and(|c| c != 0) && o.stderr.trim().is_empty() && !o.killed {
        cx.find(
            Kind::BadError,
            call,
            "failed with nothing on standard error".into(),
        );
    }
    if let Some(l) = o.stderr.lines().find(|l| l.len() > MAX_ERROR_BYTES) {
        let head: String = l.chars().take(120).collect();
        cx.find(
            Kind::LongError,
            call,
            format!("a {} B line on standard error: {head}…", l.len()),
        );
    }
}

/// The family: one block of the guide (mutated with the case's hostility, its simulated
/// durations kept to 0.1 s) through `wheelrail run`.
pub fn cli(cx: &mut Cx) {
    let Ok(bin) = binary() else { return };
    let all = blocks();
    let b = &all[cx.rng_index(all.len())];
    let Some(mut doc) = document(b) else { return };
    if cx.hostility > 0.0 && cx.coin(0.5) {
        crate::json::mutate(cx, &mut doc, true);
    }
    // a run lasts as long as the caller asks, its model included (a wheel spring mutated to
    // 9e15 N/m makes a 0.2 s run on a 60-bay rail take hours, seed 310): every run is given
    // the time limit TIME_LIMIT_S, which must stop it within the CPU budget (or a hostile
    // limit, which must be refused or stop it at once); the simulated times are kept to 0.1 s
    // each and to 10 240 samples at the (possibly mutated) sample rate, except those beyond
    // 10⁶ s, which the run limits refuse, so that most runs finish
    let fs = doc["settings"]["sample_rate_hz"].as_f64().unwrap_or(0.0);
    let cap = if fs.is_finite() && fs > 0.0 {
        0.1f64.min(10_240.0 / fs)
    } else {
        0.1
    };
    for key in ["duration_s", "settle_s"] {
        if let Some(d) = doc["settings"][key].as_f64() {
            if d > cap && d <= 1e6 {
                doc["settings"][key] = serde_json::json!(cap);
            }
        }
    }
    let call = format!("wheelrail_run(docs/scenario.md:{}:{})", b.line, b.kind);
    if cx.trace {
        println!("  cli {call}: {doc}");
    }
    let limit = if cx.hostility > 0.0 && cx.coin(0.1) {
        HOSTILE_TIME_LIMITS[cx.rng_index(HOSTILE_TIME_LIMITS.len())].to_string()
    } else {
        TIME_LIMIT_S.to_string()
    };
    if cx.trace {
        println!("  --time-limit-s={limit}");
    }
    match run(bin, &doc.to_string(), &cx.case.to_string(), Some(&limit)) {
        Ok(o) => judge(cx, &call, &o, budget_s(&doc)),
        Err(e) => cx.find(
            Kind::Abort,
            &call,
            format!("cannot run {}: {e}", bin.display()),
        ),
    }
}

/// Every block once, as it stands (run beside the cases): returns the table of runs.
pub fn probe_all(cx: &mut Cx) -> Vec<(String, f64)> {
    let Ok(bin) = binary() else { return Vec::new() };
    let mut table = Vec::new();
    for (i, b) in blocks().iter().enumerate() {
        let Some(doc) = document(b) else { continue };
        let call = format!("wheelrail_run(docs/scenario.md:{}:{})", b.line, b.kind);
        match run(bin, &doc.to_string(), &format!("probe{i}"), None) {
            Ok(o) => {
                judge(cx, &call, &o, budget_s(&doc));
                table.push((format!("{call} exit {:?}", o.code), o.cpu_s));
            }
            Err(e) => cx.find(
                Kind::Abort,
                &call,
                format!("cannot run {}: {e}", bin.display()),
            ),
        }
    }
    table
}
