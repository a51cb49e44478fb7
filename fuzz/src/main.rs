//! Fuzz harness: seeded random calls across the public API with hostile inputs.
//!
//! ```text
//! cargo run --release -p wheelrail-fuzz -- --cases 100000 --seed 1
//! cargo run --release -p wheelrail-fuzz -- --case 4711 --seed 1   # replay one, traced
//! ```
//!
//! The harness is a package of the workspace of its own (`fuzz/`), so that the crate's `cargo
//! test` does not compile it; it depends on the crate with every feature.
//!
//! ```text
//! ```
//!
//! Every case draws a family of the public API (spectra, roughness, contact, wheels, tracks,
//! state spaces and rationals, defects and excitations, linear coupling and hybrid, solver runs
//! with every recorder, studies, fits, every deserialisable type, whole scenarios) and a hostility
//! (the probability that each generated number, count or vector is hostile: NaN, ±∞, zero, a flipped
//! sign, a subnormal, an extreme, an empty, huge or unsorted vector). Each call runs under
//! `catch_unwind`; a finding is
//!
//! * `panic` — a call panicked;
//! * `abort` — the worker process died (an allocation over the memory budget, a stack overflow);
//! * `hang` — a worker printed nothing for `--hang-s` seconds;
//! * `slow` — a call used more than 2 s of CPU, or a cancellable call outlived its 0.3 s
//!   deadline by more than 1 s;
//! * `non-finite-ok` — an `Ok` (or a plain evaluation inside its documented domain) holds NaN or ∞;
//! * `round-trip` — an accepted configuration does not read back as itself;
//! * `bad-error` — an error with an empty message, or one naming a parameter the call does not
//!   take (where a family states the names, e.g. `DiscreteTrack::receptance_at` may name only
//!   `omega_rad_per_s` or `position_m`);
//! * `long-error` — an error message longer than 2 kB (it quotes its input whole);
//! * `bad-ok` — an `Ok` the contract excludes: an input the crate documents as refused was
//!   accepted (an excitation beyond ±1 m), or a value outside its documented range (a contact
//!   filter above 0 dB).
//!
//! A call that uses more than twice the CPU budget is stopped by a watchdog in the worker: it is
//! reported `slow` and the worker restarts at the next case, so that a call of minutes costs the
//! run seconds.
//!
//! Before the cases, the limit probes run once: every call that cannot be cancelled at the largest
//! sizes the [limits](wheelrail::limits) admit, and FFTs at the slowest admitted lengths (a prime
//! near 2¹⁹); each must also stay within the CPU budget, and an FFT within the 1 s a cancellable
//! call may take past its deadline, since it cannot be cancelled (findings from them show case
//! 18446744073709551615).
//!
//! The `cli` family and a probe beside the cases run the `wheelrail` binary on every JSON block
//! of `docs/scenario.md` (see `cli.rs`); build it first into the same target directory,
//! `cargo build --release --features cli --bin wheelrail` (beside `target/release/fuzz`), or the
//! report says it was not run.
//!
//! Release builds wrap integer overflow silently (`(reach / dx).ceil() as usize + 1` at a spacing
//! of 1e-300 becomes 0); to have such overflows reported as panics, build the crate with
//! overflow checks: `--config 'profile.release.package.wheelrail.overflow-checks=true'`.
//!
//! Cases run in worker processes (this executable with `--worker`) under an address-space limit
//! (`--mem-gib`, default 4 GiB, via `prlimit` or python3's `resource`), so that an absurd
//! allocation is caught as an abort of one case instead of taking the machine down. The exit code
//! is non-zero when anything was found; each finding prints the command that replays its case.

mod cli;
mod composite;
mod cx;
mod extremes;
mod families;
mod gen;
mod json;
mod probes;
mod readers;
mod user;

use cx::{Cx, Finding, Kind};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

struct Args {
    cases: u64,
    seed: u64,
    quiet: bool,
    stats: bool,
    worker: Option<(u64, u64)>,
    replay: Option<u64>,
    chunk: u64,
    mem_gib: u64,
    hang_s: u64,
    cli_probe: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        cases: 10_000,
        seed: 1,
        quiet: false,
        stats: false,
        worker: None,
        replay: None,
        chunk: 2_000,
        mem_gib: 4,
        hang_s: 60,
        cli_probe: false,
    };
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let mut it = argv.iter();
    let num = |v: Option<&String>, name: &str| -> Result<u64, String> {
        v.ok_or(format!("{name} needs a value"))?
            .parse()
            .map_err(|e| format!("{name}: {e}"))
    };
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--cases" => a.cases = num(it.next(), "--cases")?,
            "--seed" => a.seed = num(it.next(), "--seed")?,
            "--quiet" => a.quiet = true,
            "--stats" => a.stats = true,
            "--case" => a.replay = Some(num(it.next(), "--case")?),
            "--chunk" => a.chunk = num(it.next(), "--chunk")?.max(1),
            "--mem-gib" => a.mem_gib = num(it.next(), "--mem-gib")?.max(1),
            "--hang-s" => a.hang_s = num(it.next(), "--hang-s")?.max(1),
            "--cli-probe" => a.cli_probe = true,
            "--worker" => {
                let from = num(it.next(), "--worker FROM")?;
                let to = num(it.next(), "--worker TO")?;
                a.worker = Some((from, to));
            }
            "--help" | "-h" => return Err(
                "usage: fuzz [--cases N] [--seed S] [--quiet] [--stats] [--case K] [--chunk N] \
                            [--mem-gib G] [--hang-s S]"
                    .into(),
            ),
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

/// Runs case `case` and returns its context (findings and counts).
fn run_case(seed: u64, case: u64, trace: bool) -> Cx {
    let mut cx = Cx::new(seed, case, trace);
    let total: u32 = families::FAMILIES.iter().map(|f| f.1).sum();
    let mut pick = (cx.rng_index(total as usize)) as u32;
    for (name, w, f) in families::FAMILIES {
        if pick < *w {
            if trace {
                println!("case {case}: family {name}, hostility {}", cx.hostility);
            }
            let t0 = Instant::now();
            f(&mut cx);
            // time per family, reported by --stats as "family <name>": cases, ms in all
            let ms = t0.elapsed().as_millis() as u64;
            let e = cx.stats.entry(format!("family {name}")).or_default();
            e[0] += 1;
            e[1] += ms;
            break;
        }
        pick -= w;
    }
    cx
}

fn family_of(seed: u64, case: u64) -> &'static str {
    let mut cx = Cx::new(seed, case, false);
    let total: u32 = families::FAMILIES.iter().map(|f| f.1).sum();
    let mut pick = cx.rng_index(total as usize) as u32;
    for (name, w, _) in families::FAMILIES {
        if pick < *w {
            return name;
        }
        pick -= w;
    }
    "?"
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r', '\t'], " ")
}

/// Worker: runs cases `from..to`, one protocol line per event on stdout.
fn worker(seed: u64, from: u64, to: u64) {
    cx::install_panic_hook();
    cx::start_watchdog();
    // the cached preset fit is shared by many families; build it before any budget counts
    let _ = wheelrail::presets::standard_track_fit();
    let mut stats: BTreeMap<String, [u64; 3]> = BTreeMap::new();
    for case in from..to {
        println!("B {case}");
        let cx = run_case(seed, case, false);
        for f in &cx.findings {
            println!(
                "F {case} {} {} {}",
                f.kind.name(),
                one_line(&f.call),
                one_line(&f.detail)
            );
        }
        for (k, v) in &cx.stats {
            let e = stats.entry(k.clone()).or_default();
            (0..3).for_each(|i| e[i] += v[i]);
        }
        println!("E {case} {} {} {}", cx.calls, cx.oks, cx.errs);
    }
    for (k, v) in &stats {
        println!("S {} {} {} {k}", v[0], v[1], v[2]);
    }
}

/// How the worker is started under the memory budget.
fn limited(exe: &str, bytes: u64) -> Command {
    let have = |prog: &str, args: &[&str]| {
        Command::new(prog)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if have("prlimit", &["--version"]) {
        let mut c = Command::new("prlimit");
        c.arg(format!("--as={bytes}")).arg("--").arg(exe);
        c
    } else if have("python3", &["-c", "import resource"]) {
        let mut c = Command::new("python3");
        c.args([
            "-c",
            "import os,resource,sys; n=int(sys.argv[1]); \
             resource.setrlimit(resource.RLIMIT_AS,(n,n)); os.execv(sys.argv[2], sys.argv[2:])",
        ])
        .arg(bytes.to_string())
        .arg(exe);
        c
    } else {
        eprintln!("fuzz: neither prlimit nor python3 found; running without a memory limit");
        Command::new(exe)
    }
}

struct Totals {
    cases: u64,
    calls: u64,
    oks: u64,
    errs: u64,
    findings: Vec<(u64, Finding)>,
    stats: BTreeMap<String, [u64; 3]>,
}

enum Line {
    Out(String),
    Eof,
}

fn spawn(args: &Args, exe: &str, from: u64, to: u64) -> std::io::Result<Child> {
    limited(exe, args.mem_gib << 30)
        .args([
            "--worker",
            &from.to_string(),
            &to.to_string(),
            "--seed",
            &args.seed.to_string(),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
}

/// Runs `from..to` in workers, restarting after a crash or a hang at the case after it.
fn drive(args: &Args, exe: &str, from: u64, to: u64, t: &mut Totals) -> std::io::Result<()> {
    let mut next = from;
    while next < to {
        let mut child = spawn(args, exe, next, to)?;
        let stdout = child.stdout.take().expect("piped stdout");
        let mut stderr = child.stderr.take().expect("piped stderr");
        let err_text = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = stderr.read_to_string(&mut s);
            s
        });
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                match line {
                    Ok(l) => {
                        if tx.send(Line::Out(l)).is_err() {
                            return;
                        }
                    }
                    Err(_) => break,
                }
            }
            let _ = tx.send(Line::Eof);
        });
        let mut open: Option<u64> = None;
        let died = loop {
            match rx.recv_timeout(Duration::from_secs(args.hang_s)) {
                Ok(Line::Out(l)) => {
                    let mut p = l.splitn(5, ' ');
                    match (p.next(), p.next().and_then(|c| c.parse::<u64>().ok())) {
                        (Some("B"), Some(c)) => open = Some(c),
                        (Some("E"), Some(c)) => {
                            let n: Vec<u64> = p
                                .flat_map(|v| v.split(' '))
                                .filter_map(|v| v.parse().ok())
                                .collect();
                            t.cases += 1;
                            t.calls += n.first().copied().unwrap_or(0);
                            t.oks += n.get(1).copied().unwrap_or(0);
                            t.errs += n.get(2).copied().unwrap_or(0);
                            open = None;
                            next = c + 1;
                        }
                        (Some("S"), Some(calls)) => {
                            let rest: Vec<&str> = p.collect();
                            if let [ok, err, name] = rest.as_slice() {
                                let e = t.stats.entry(name.to_string()).or_default();
                                e[0] += calls;
                                e[1] += ok.parse::<u64>().unwrap_or(0);
                                e[2] += err.parse::<u64>().unwrap_or(0);
                            }
                        }
                        (Some("F"), Some(c)) => {
                            let kind = p.next().and_then(Kind::parse).unwrap_or(Kind::Panic);
                            let call = p.next().unwrap_or("").to_string();
                            let detail = p.next().unwrap_or("").to_string();
                            let f = Finding { kind, call, detail };
                            t.findings.push((c, f));
                        }
                        _ => {}
                    }
                }
                Ok(Line::Eof) => break None,
                Err(_) => {
                    let _ = child.kill();
                    break Some(Kind::Hang);
                }
            }
        };
        let status = child.wait()?;
        let stderr_text = err_text.join().unwrap_or_default();
        if status.code() == Some(cx::WATCHDOG_EXIT) {
            // the watchdog stopped a call after reporting it: go on at the next case
            continue;
        }
        let kind = died.or(if status.success() {
            None
        } else {
            Some(Kind::Abort)
        });
        if let Some(kind) = kind {
            let case = open.unwrap_or(next);
            let last = stderr_text
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("");
            t.findings.push((
                case,
                Finding {
                    kind,
                    call: family_of(args.seed, case).into(),
                    detail: format!("{status}: {}", one_line(last)),
                },
            ));
            t.cases += 1;
            next = case + 1;
        } else if next < to && open.is_none() {
            // a clean exit before the end: nothing more will come
            break;
        }
    }
    Ok(())
}

fn report(args: &Args, t: &Totals, elapsed: f64) -> bool {
    let mut by_kind: BTreeMap<Kind, u64> = BTreeMap::new();
    let mut distinct: BTreeMap<(Kind, String), (u64, u64, String)> = BTreeMap::new();
    for (case, f) in &t.findings {
        *by_kind.entry(f.kind).or_default() += 1;
        let place = if f.kind == Kind::Panic {
            f.detail.split(": ").next().unwrap_or("").to_string()
        } else {
            f.call.clone()
        };
        let e = distinct
            .entry((f.kind, place))
            .or_insert((*case, 0, f.detail.clone()));
        e.1 += 1;
    }
    println!(
        "fuzz: {} cases, {} calls ({} Ok, {} Err) in {elapsed:.1} s, seed {}, memory budget {} GiB",
        t.cases, t.calls, t.oks, t.errs, args.seed, args.mem_gib
    );
    for k in cx::KINDS {
        println!(
            "  {:<14} {}",
            k.name(),
            by_kind.get(&k).copied().unwrap_or(0)
        );
    }
    for ((k, place), (case, n, detail)) in &distinct {
        println!(
            "  {} ×{n} at {place}: {}\n    replay: cargo run --release -p wheelrail-fuzz -- \
             --seed {} --case {case}",
            k.name(),
            detail.chars().take(300).collect::<String>(),
            args.seed
        );
    }
    t.findings.is_empty()
}

/// `--cli-probe`: every JSON block of the guide once through the command line, in a process of
/// its own (its children's CPU is then theirs alone); one protocol line per run and finding.
fn cli_probe(seed: u64) {
    let mut cx = Cx::new(seed, u64::MAX, false);
    match cli::binary() {
        Ok(b) => println!("N command line: {}", b.display()),
        Err(e) => println!("N command line not run: {e}"),
    }
    for (name, s) in cli::probe_all(&mut cx) {
        println!("P {s:.2} {name}");
    }
    for f in &cx.findings {
        println!(
            "F {} {} {} {}",
            u64::MAX,
            f.kind.name(),
            one_line(&f.call),
            one_line(&f.detail)
        );
    }
}

type CliProbe = std::thread::JoinHandle<Vec<String>>;

/// Starts the command-line probe beside the cases (under the memory budget).
fn spawn_cli_probe(args: &Args, exe: &str) -> Option<CliProbe> {
    let mut c = limited(exe, args.mem_gib << 30);
    c.args(["--cli-probe", "--seed", &args.seed.to_string()])
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    let child = c.spawn().ok()?;
    Some(std::thread::spawn(move || {
        let out = child
            .wait_with_output()
            .map(|o| o.stdout)
            .unwrap_or_default();
        String::from_utf8_lossy(&out)
            .lines()
            .map(String::from)
            .collect()
    }))
}

/// The command-line probe's findings (its table printed unless quiet).
fn collect_cli_probe(args: &Args, h: Option<CliProbe>) -> Vec<(u64, Finding)> {
    let lines = h.and_then(|h| h.join().ok()).unwrap_or_default();
    let mut out = Vec::new();
    for l in lines {
        if let Some(note) = l.strip_prefix("N ") {
            println!("fuzz: {note}");
        } else if let Some(row) = l.strip_prefix("P ") {
            if !args.quiet {
                println!("  cli probe (CPU s): {row}");
            }
        } else if let Some(f) = l.strip_prefix("F ") {
            let mut p = f.splitn(4, ' ').skip(1);
            let kind = p.next().and_then(Kind::parse).unwrap_or(Kind::Abort);
            let call = p.next().unwrap_or("").to_string();
            let detail = p.next().unwrap_or("").to_string();
            out.push((u64::MAX, Finding { kind, call, detail }));
        }
    }
    out
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    if let Some((from, to)) = args.worker {
        worker(args.seed, from, to);
        return;
    }
    if args.cli_probe {
        cli_probe(args.seed);
        return;
    }
    if let Some(case) = args.replay {
        cx::install_panic_hook();
        let cx = run_case(args.seed, case, true);
        println!(
            "case {case}: {} calls, {} Ok, {} Err, {} findings",
            cx.calls,
            cx.oks,
            cx.errs,
            cx.findings.len()
        );
        std::process::exit(i32::from(!cx.findings.is_empty()));
    }
    // the worst cases the limits admit, once, in this process
    cx::install_panic_hook();
    let mut pcx = Cx::new(args.seed, u64::MAX, false);
    let table = probes::run(&mut pcx);
    if !args.quiet {
        println!("limit probes (wall time, s):");
        for (name, s) in &table {
            println!("  {s:>6.2}  {name}");
        }
    }
    let probe_findings: Vec<(u64, Finding)> =
        pcx.findings.into_iter().map(|f| (u64::MAX, f)).collect();
    let exe = std::env::current_exe().expect("own path");
    let exe = exe.to_string_lossy().to_string();
    let start = Instant::now();
    let cli_probes = spawn_cli_probe(&args, &exe);
    let mut totals = Totals {
        cases: 0,
        calls: 0,
        oks: 0,
        errs: 0,
        findings: Vec::new(),
        stats: BTreeMap::new(),
    };
    // two workers side by side, each taking the next chunk when it is done with one (a fixed
    // split left one idle for the last chunks: 1.6 of 2 cores busy over 10⁴ cases)
    let chunks: Vec<(u64, u64)> = (0..args.cases)
        .step_by(args.chunk as usize)
        .map(|a| (a, (a + args.chunk).min(args.cases)))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::io::Result<Totals>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                let (chunks, next) = (&chunks, &next);
                let chunks = std::iter::from_fn(move || {
                    chunks
                        .get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
                        .copied()
                });
                let args = &args;
                let exe = &exe;
                s.spawn(move || {
                    let mut t = Totals {
                        cases: 0,
                        calls: 0,
                        oks: 0,
                        errs: 0,
                        findings: Vec::new(),
                        stats: BTreeMap::new(),
                    };
                    for (a, b) in chunks {
                        drive(args, exe, a, b, &mut t)?;
                        if !args.quiet {
                            eprintln!(
                                "fuzz: cases {a}..{b} done ({:.0} s)",
                                start.elapsed().as_secs_f64()
                            );
                        }
                    }
                    Ok(t)
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("driver thread"))
            .collect()
    });
    for r in results {
        match r {
            Ok(t) => {
                totals.cases += t.cases;
                totals.calls += t.calls;
                totals.oks += t.oks;
                totals.errs += t.errs;
                totals.findings.extend(t.findings);
                for (k, v) in t.stats {
                    let e = totals.stats.entry(k).or_default();
                    (0..3).for_each(|i| e[i] += v[i]);
                }
            }
            Err(e) => {
                eprintln!("fuzz: cannot run a worker: {e}");
                std::process::exit(2);
            }
        }
    }
    totals.findings.extend(probe_findings);
    totals.findings.extend(collect_cli_probe(&args, cli_probes));
    totals.findings.sort_by_key(|(c, f)| (*c, f.kind));
    if args.stats {
        println!(
            "{:<48} {:>9} {:>9} {:>9}",
            "call (family: cases, ms)", "calls", "Ok", "Err"
        );
        for (k, v) in &totals.stats {
            println!("{k:<48} {:>9} {:>9} {:>9}", v[0], v[1], v[2]);
        }
    }
    let clean = report(&args, &totals, start.elapsed().as_secs_f64());
    if totals.cases != args.cases {
        println!("fuzz: only {} of {} cases ran", totals.cases, args.cases);
        std::process::exit(1);
    }
    std::process::exit(i32::from(!clean));
}
