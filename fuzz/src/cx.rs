//! The per-case context: the seeded generator, the call guard (panic capture, CPU budget,
//! non-finite audit of every `Ok`) and the findings.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::time::{Duration, Instant};
use wheelrail::observe::Deadline;

/// CPU budget of one call, s: the "more than 2 s of CPU" criterion.
pub const CPU_BUDGET_S: f64 = 2.0;
/// Output samples up to which a plain (unobserved) time-domain run is timed (see [`Cx::run_call`]).
pub const PLAIN_RUN_SAMPLES: f64 = 64.0;
/// Wall-clock deadline given to every cancellable call.
pub const DEADLINE: Duration = Duration::from_millis(300);
/// How long after its deadline a cancellable call may take to return.
pub const CANCEL_GRACE_S: f64 = 1.0;
/// The longest error message that is still a message, bytes (a longer one quotes its input).
pub const MAX_ERROR_BYTES: usize = 2048;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    Panic,
    Abort,
    Hang,
    Slow,
    NonFinite,
    RoundTrip,
    BadError,
    LongError,
    BadOk,
}

/// Every kind, in report order.
pub const KINDS: [Kind; 9] = [
    Kind::Panic,
    Kind::Abort,
    Kind::Hang,
    Kind::Slow,
    Kind::NonFinite,
    Kind::RoundTrip,
    Kind::BadError,
    Kind::LongError,
    Kind::BadOk,
];

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Panic => "panic",
            Kind::Abort => "abort",
            Kind::Hang => "hang",
            Kind::Slow => "slow",
            Kind::NonFinite => "non-finite-ok",
            Kind::RoundTrip => "round-trip",
            Kind::BadError => "bad-error",
            Kind::LongError => "long-error",
            Kind::BadOk => "bad-ok",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        KINDS.into_iter().find(|k| k.name() == s)
    }
}

#[derive(Debug, Clone)]
pub struct Finding {
    pub kind: Kind,
    pub call: String,
    pub detail: String,
}

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    static IN_CALL: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Records panics (location and message) instead of printing them.
pub fn install_panic_hook() {
    panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        let loc = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()))
            .unwrap_or_default();
        if !IN_CALL.with(|c| c.get()) {
            eprintln!("fuzz harness panicked at {loc}: {msg}");
        }
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{loc}: {msg}")));
    }));
}

/// CPU a call may use before the watchdog stops the worker, s (twice the budget: the call is
/// `slow` whatever it would have taken, and the run goes on at the next case).
pub const WATCHDOG_CPU_S: f64 = 2.0 * CPU_BUDGET_S;
/// Exit code of a worker stopped by the watchdog (the driver restarts at the next case).
pub const WATCHDOG_EXIT: i32 = 3;

/// The call now running (name, case, process CPU at its start), when the watchdog is on.
static RUNNING: std::sync::Mutex<Option<(String, u64, f64)>> = std::sync::Mutex::new(None);
static WATCHDOG_ON: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Sets the running call (for nested calls: returns the outer one, to be set back).
fn watch(now: Option<(String, u64, f64)>) -> Option<(String, u64, f64)> {
    if !WATCHDOG_ON.load(std::sync::atomic::Ordering::Relaxed) {
        return None;
    }
    let mut r = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
    std::mem::replace(&mut *r, now)
}

/// Starts the worker's watchdog: a call that uses more than [`WATCHDOG_CPU_S`] of CPU is
/// reported `slow` and the worker exits with [`WATCHDOG_EXIT`], so that one call of minutes
/// costs seconds of the run (the worker's driver goes on at the next case).
pub fn start_watchdog() {
    WATCHDOG_ON.store(true, std::sync::atomic::Ordering::Relaxed);
    let epoch = Instant::now();
    std::thread::spawn(move || loop {
        std::thread::sleep(Duration::from_millis(100));
        let r = RUNNING.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let Some((name, case, cpu0)) = r else {
            continue;
        };
        let cpu = cpu_time_s(epoch) - cpu0;
        if cpu > WATCHDOG_CPU_S {
            use std::io::Write;
            let mut o = std::io::stdout().lock();
            let _ = writeln!(
                o,
                "F {case} slow {name} more than {cpu:.1} s CPU (stopped by the watchdog)\nE {case} 1 0 0"
            );
            let _ = o.flush();
            std::process::exit(WATCHDOG_EXIT);
        }
    });
}

/// Process CPU time (all threads), s, from `/proc/self/stat`; wall time where that is missing.
pub fn cpu_time_s(start: Instant) -> f64 {
    stat_ticks(start, 11)
}

/// CPU time of the waited-for child processes, s (`cutime + cstime`; 0 without `/proc`).
pub fn children_cpu_s() -> f64 {
    if std::fs::metadata("/proc/self/stat").is_err() {
        return 0.0;
    }
    stat_ticks(Instant::now(), 13)
}

/// Fields `first` and `first + 1` after the command name of `/proc/self/stat`, s.
fn stat_ticks(start: Instant, first: usize) -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return start.elapsed().as_secs_f64();
    };
    let fields: Vec<&str> = stat
        .rsplit_once(')')
        .map(|(_, r)| r.split_whitespace().collect())
        .unwrap_or_default();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // utime and stime are fields 14 and 15 of the line, 11 and 12 after the command name;
    // cutime and cstime the next two
    (ticks(first) + ticks(first + 1)) / 100.0
}

pub struct Cx {
    pub rng: ChaCha8Rng,
    /// Probability that a generated parameter is hostile, fixed per case.
    pub hostility: f64,
    pub findings: Vec<Finding>,
    pub calls: u64,
    pub oks: u64,
    pub errs: u64,
    pub trace: bool,
    /// Per call name: calls, `Ok`s, `Err`s.
    pub stats: std::collections::BTreeMap<String, [u64; 3]>,
    /// The case number (for the watchdog's report).
    pub case: u64,
    /// Parameter names the next checked call may name in an error (see [`Cx::naming`]).
    expect: Option<&'static [&'static str]>,
    epoch: Instant,
}

impl Cx {
    pub fn new(seed: u64, case: u64, trace: bool) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(case);
        let hostility = [0.0, 0.0, 0.03, 0.1, 0.3, 0.6][rng.random_range(0..6)];
        Self {
            rng,
            hostility,
            findings: Vec::new(),
            calls: 0,
            oks: 0,
            errs: 0,
            trace,
            stats: Default::default(),
            case,
            expect: None,
            epoch: Instant::now(),
        }
    }

    pub fn find(&mut self, kind: Kind, call: &str, detail: String) {
        if self.trace {
            println!("    FINDING {} in {call}: {detail}", kind.name());
        }
        self.findings.push(Finding {
            kind,
            call: call.to_string(),
            detail,
        });
    }

    fn guarded<T>(&mut self, name: &str, cancellable: bool, f: impl FnOnce() -> T) -> Option<T> {
        self.calls += 1;
        self.stats.entry(name.to_string()).or_default()[0] += 1;
        if self.trace {
            println!("  call {name}");
        }
        let cpu0 = cpu_time_s(self.epoch);
        let wall0 = Instant::now();
        LAST_PANIC.with(|p| *p.borrow_mut() = None);
        let outer = IN_CALL.with(|c| c.replace(true));
        let watched = watch(Some((name.to_string(), self.case, cpu0)));
        let r = panic::catch_unwind(AssertUnwindSafe(f));
        watch(watched);
        IN_CALL.with(|c| c.set(outer));
        let cpu = cpu_time_s(self.epoch) - cpu0;
        let wall = wall0.elapsed().as_secs_f64();
        if cpu > CPU_BUDGET_S {
            self.find(
                Kind::Slow,
                name,
                format!("{cpu:.2} s CPU ({wall:.2} s wall)"),
            );
        } else if cancellable && wall > DEADLINE.as_secs_f64() + CANCEL_GRACE_S {
            self.find(
                Kind::Slow,
                name,
                format!("{wall:.2} s wall despite a {DEADLINE:?} deadline"),
            );
        }
        match r {
            Ok(v) => Some(v),
            Err(_) => {
                let msg = LAST_PANIC
                    .with(|p| p.borrow_mut().take())
                    .unwrap_or_default();
                self.find(Kind::Panic, name, msg);
                None
            }
        }
    }

    /// A call returning `Result`: panics, budget, error text and the `Ok` value are checked.
    pub fn call<T: Serialize>(
        &mut self,
        name: &str,
        f: impl FnOnce() -> wheelrail::Result<T>,
    ) -> Option<T> {
        self.result(name, false, f, |v| first_non_finite(v))
    }

    /// As [`Cx::call`] for results that are not `Serialize`; `floats` lists their numbers.
    pub fn call_with<T>(
        &mut self,
        name: &str,
        f: impl FnOnce() -> wheelrail::Result<T>,
        floats: impl FnOnce(&T) -> Vec<f64>,
    ) -> Option<T> {
        self.result(name, false, f, |v| non_finite_in(&floats(v)))
    }

    /// A cancellable call: `f` gets a fresh [`Deadline`].
    pub fn cancellable<T: Serialize>(
        &mut self,
        name: &str,
        f: impl FnOnce(&mut Deadline) -> wheelrail::Result<T>,
    ) -> Option<T> {
        let mut d = Deadline::after(DEADLINE);
        self.result(name, true, move || f(&mut d), |v| first_non_finite(v))
    }

    /// A cancellable call whose result is not `Serialize`.
    pub fn cancellable_with<T>(
        &mut self,
        name: &str,
        f: impl FnOnce(&mut Deadline) -> wheelrail::Result<T>,
        floats: impl FnOnce(&T) -> Vec<f64>,
    ) -> Option<T> {
        let mut d = Deadline::after(DEADLINE);
        self.result(name, true, move || f(&mut d), |v| non_finite_in(&floats(v)))
    }

    /// A time-domain run of `samples` output samples (settling included): a plain run lasts as
    /// long as its caller asks, its model included (the limits page), so it is timed against the
    /// CPU budget only for a record of at most [`PLAIN_RUN_SAMPLES`] samples; a longer one is
    /// run observed, under the deadline (seeds 305, 307, 308: a mutated rate or duration; seed
    /// 308: 950 samples on a 90-bay rail at about 50 ms a sample; seed 309: a lateral run of
    /// 279 s at 44 kHz).
    pub fn run_call<T>(
        &mut self,
        (plain_name, observed_name): (&str, &str),
        samples: f64,
        plain: impl FnOnce() -> wheelrail::Result<T>,
        observed: impl FnOnce(&mut Deadline) -> wheelrail::Result<T>,
        floats: impl FnOnce(&T) -> Vec<f64>,
    ) -> Option<T> {
        if samples <= PLAIN_RUN_SAMPLES {
            self.call_with(plain_name, plain, floats)
        } else {
            self.cancellable_with(observed_name, observed, floats)
        }
    }

    fn result<T>(
        &mut self,
        name: &str,
        cancellable: bool,
        f: impl FnOnce() -> wheelrail::Result<T>,
        audit: impl FnOnce(&T) -> Option<String>,
    ) -> Option<T> {
        let expect = self.expect.take();
        match self.guarded(name, cancellable, f)? {
            Ok(v) => {
                self.oks += 1;
                self.stats.entry(name.to_string()).or_default()[1] += 1;
                if let Some(what) = audit(&v) {
                    self.find(Kind::NonFinite, name, format!("Ok holds {what}"));
                } else if self.trace {
                    println!("    ok");
                }
                Some(v)
            }
            Err(e) => {
                self.error(name, &e, expect);
                None
            }
        }
    }

    /// Counts a call made outside the guard (a child process): calls, and `Ok` or `Err`.
    pub fn tally(&mut self, name: &str, ok: bool) {
        self.calls += 1;
        let e = self.stats.entry(name.to_string()).or_default();
        e[0] += 1;
        if ok {
            self.oks += 1;
            e[1] += 1;
        } else {
            self.errs += 1;
            e[2] += 1;
        }
    }

    /// The next checked call's error may name only one of `allowed` (each compared with the
    /// name's root, before any `.` or `[`): an error naming another parameter is a `bad-error`.
    pub fn naming(&mut self, allowed: &'static [&'static str]) -> &mut Self {
        self.expect = Some(allowed);
        self
    }

    fn error(&mut self, name: &str, e: &wheelrail::Error, expect: Option<&[&str]>) {
        self.errs += 1;
        self.stats.entry(name.to_string()).or_default()[2] += 1;
        let text = e.to_string();
        if self.trace {
            println!("    error: {}", text.chars().take(400).collect::<String>());
        }
        if text.trim().is_empty() {
            self.find(Kind::BadError, name, "empty error message".into());
        }
        if text.len() > MAX_ERROR_BYTES {
            let head: String = text.chars().take(120).collect();
            self.find(
                Kind::LongError,
                name,
                format!("a {} B message: {head}…", text.len()),
            );
        }
        if let (Some(allowed), Some(p)) = (expect, e.parameter()) {
            let root = p.split(['.', '[']).next().unwrap_or(p);
            if !allowed.contains(&root) {
                let head: String = text.chars().take(160).collect();
                self.find(
                    Kind::BadError,
                    name,
                    format!("names `{p}`, not one of {allowed:?}: {head}"),
                );
            }
        }
    }

    /// A plain evaluation inside its documented domain: it must not panic, and the value must
    /// be finite.
    pub fn eval(&mut self, name: &str, f: impl FnOnce() -> f64) -> Option<f64> {
        let v = self.guarded(name, false, f)?;
        if !v.is_finite() {
            self.find(
                Kind::NonFinite,
                name,
                format!("returned {v} inside its domain"),
            );
        }
        Some(v)
    }

    /// A plain call whose value is not audited (outside a documented domain): only panics and
    /// the budget are checked.
    pub fn touch<T>(&mut self, name: &str, f: impl FnOnce() -> T) -> Option<T> {
        self.guarded(name, false, f)
    }
}

// ---- the non-finite audit: a serde serializer that walks a value and reports its first
// non-finite float, with its path -------------------------------------------------------------

fn non_finite_in(v: &[f64]) -> Option<String> {
    v.iter()
        .position(|x| !x.is_finite())
        .map(|i| format!("{} at [{i}]", v[i]))
}

pub fn first_non_finite<T: Serialize + ?Sized>(v: &T) -> Option<String> {
    let mut a = Audit {
        path: Vec::new(),
        found: None,
    };
    let _ = v.serialize(&mut a);
    a.found
}

struct Audit {
    path: Vec<String>,
    found: Option<String>,
}

#[derive(Debug)]
struct Stop;

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("stop")
    }
}

impl std::error::Error for Stop {}

impl serde::ser::Error for Stop {
    fn custom<T: std::fmt::Display>(_: T) -> Self {
        Stop
    }
}

impl Audit {
    fn float(&mut self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            Ok(())
        } else {
            self.found = Some(format!("{} = {v}", self.path.join(".")));
            Err(Stop)
        }
    }
}

macro_rules! ignore {
    ($($m:ident: $t:ty),*) => {
        $(fn $m(self, _: $t) -> Result<(), Stop> { Ok(()) })*
    };
}

impl<'a> serde::Serializer for &'a mut Audit {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = &'a mut Audit;
    type SerializeTuple = &'a mut Audit;
    type SerializeTupleStruct = &'a mut Audit;
    type SerializeTupleVariant = &'a mut Audit;
    type SerializeMap = &'a mut Audit;
    type SerializeStruct = &'a mut Audit;
    type SerializeStructVariant = &'a mut Audit;

    ignore!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_u8: u8, serialize_u16: u16, serialize_u32: u32,
        serialize_u64: u64, serialize_char: char, serialize_str: &str, serialize_bytes: &[u8]);

    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.float(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.float(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), Stop> {
        self.path.push(variant.into());
        v.serialize(&mut *self)?;
        self.path.pop();
        Ok(())
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        Ok(self)
    }
}

macro_rules! compound {
    ($tr:ident, $m:ident) => {
        impl serde::ser::$tr for &mut Audit {
            type Ok = ();
            type Error = Stop;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
                v.serialize(&mut **self)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    };
}

compound!(SerializeSeq, serialize_element);
compound!(SerializeTuple, serialize_element);
compound!(SerializeTupleStruct, serialize_field);
compound!(SerializeTupleVariant, serialize_field);

impl serde::ser::SerializeMap for &mut Audit {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, _: &T) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Stop> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        Ok(())
    }
}

macro_rules! fields {
    ($tr:ident) => {
        impl serde::ser::$tr for &mut Audit {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                key: &'static str,
                v: &T,
            ) -> Result<(), Stop> {
                self.path.push(key.into());
                v.serialize(&mut **self)?;
                self.path.pop();
                Ok(())
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    };
}

fields!(SerializeStruct);
fields!(SerializeStructVariant);
