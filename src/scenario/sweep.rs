//! Sweeps: one scenario over speeds, loads and seeds, in parallel or by shard.

use super::*;

/// The serialised form of a [`Sweep`]: one scenario run over every combination of speeds, loads
/// and seeds (an empty list keeps the scenario's own value).
///
/// ```json
/// {"scenario": { … }, "speeds_m_per_s": [8.33, 13.9, 22.2], "loads_n": [50000, 100000], "seeds": [1, 2, 3]}
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The scenario each point modifies.
    pub scenario: Scenario,
    /// Speeds, m/s (outermost loop).
    #[serde(default)]
    pub speeds_m_per_s: Vec<f64>,
    /// Static wheel loads, N.
    #[serde(default)]
    pub loads_n: Vec<f64>,
    /// Roughness seeds (innermost loop); only for a synthesised roughness excitation.
    #[serde(default)]
    pub seeds: Vec<u64>,
}

/// What a sweep's points share, built (fitted) once before they run: the track with its fit's
/// report, or a lateral scenario's track with its three fits' reports (a moving-load rail is
/// built at each point's speed).
// one per sweep, built once and borrowed by every point: its size does not matter
#[allow(clippy::large_enum_variant)]
pub(super) enum Shared {
    None,
    Track(Result<(AnyTrack, Option<FitReport>)>),
    Lateral(Result<(RationalLateralTrack, LateralFitReports)>),
}

impl Shared {
    /// The built track a single-wheel point on `config` shares: the points differ in speed,
    /// load and seed, never in their track (a moving-load rail is built at each point's speed).
    fn track(&self, config: &TrackConfig) -> Option<&Result<(AnyTrack, Option<FitReport>)>> {
        match (self, config) {
            (_, TrackConfig::MovingLoadRail(_)) => None,
            (Shared::Track(built), _) => Some(built),
            _ => None,
        }
    }
}

impl Scenario {
    /// The single-wheel run on `shared`, a track built for this scenario's configuration (its
    /// fit's failure is this run's error), or on its own track when none is given.
    pub(super) fn run_on_shared<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        shared: Option<&Result<(AnyTrack, Option<FitReport>)>>,
    ) -> Result<ScenarioOutput> {
        match shared {
            Some(built) => built
                .as_ref()
                .map_err(Clone::clone)
                .and_then(|t| self.run_on_track(observer, Some(t))),
            None => self.run_on_track(observer, None),
        }
    }
}

/// A validated sweep: point `i` is speed `i / (loads · seeds)`, load `(i / seeds) % loads`,
/// seed `i % seeds`, so that any machine computes any point alone and a sweep split into shards
/// (`i % n == k`) and merged equals the whole sweep bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SweepSpec", into = "SweepSpec")]
pub struct Sweep {
    pub(super) s: SweepSpec,
}

impl TryFrom<SweepSpec> for Sweep {
    type Error = Error;
    fn try_from(mut s: SweepSpec) -> Result<Self> {
        // a moving contact must stay clear of its rail's ends at every speed of the sweep
        let room = match &s.scenario.s.track {
            TrackConfig::MovingLoadRail(b) => {
                let v = s.scenario.s.speed_m_per_s;
                Some(moving_load_rail(b, v)?.valid_until_s() * v)
            }
            _ => None,
        };
        let end = run_end_s(&s.scenario.s.settings);
        for (i, v) in s.speeds_m_per_s.iter().enumerate() {
            let name = format!("speeds_m_per_s[{i}]");
            validate::in_limits(&name, *v, &crate::limits::SPEED_M_PER_S)?;
            if let Some(room_m) = room {
                if end * v > room_m {
                    return Err(Error::param(
                        &name,
                        *v,
                        format!(
                            "the contact would roll {:e} m in the run ({end:e} s with the settling time), but the moving-load rail leaves room for {room_m:e} m: use more bays or a shorter run",
                            end * v
                        ),
                    ));
                }
            }
        }
        for (i, w) in s.loads_n.iter().enumerate() {
            s.scenario
                .s
                .settings
                .with_preload_n(*w)
                .map_err(|e| e.within(&format!("loads_n[{i}]")))?;
            if let Some(sound) = &s.scenario.s.outputs.sound {
                sound
                    .filter
                    .build(*w)
                    .map_err(|e| e.within(&format!("loads_n[{i}]")))?;
            }
        }
        let seeded = s.scenario.s.excitation.is_spectrum();
        if !s.seeds.is_empty() && !seeded {
            return Err(Error::input(
                "seeds",
                "the scenario's excitation has no seed (only a synthesised roughness has)",
            ));
        }
        // an ensemble point at seed s runs s … s + N − 1: the points' seeds must not overlap,
        // or their rows are not independent
        if let Some(e) = s.scenario.s.ensemble {
            let mut sorted = s.seeds.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted
                .windows(2)
                .find(|w| w[1].wrapping_sub(w[0]) < e.seeds as u64)
            {
                return Err(Error::input(
                    "seeds",
                    format!(
                        "seeds {} and {} are closer than the ensemble's {} seeds: the points would share realisations; space them by {} or more",
                        w[0], w[1], e.seeds, e.seeds
                    ),
                ));
            }
        }
        let n = [s.speeds_m_per_s.len(), s.loads_n.len(), s.seeds.len()]
            .iter()
            .try_fold(1usize, |acc, k| acc.checked_mul((*k).max(1)))
            .unwrap_or(usize::MAX);
        crate::limits::check("points", n, crate::limits::MAX_SWEEP_POINTS, "sweep points")?;
        // an empty list stands for the scenario's own value
        if s.speeds_m_per_s.is_empty() {
            s.speeds_m_per_s.push(s.scenario.s.speed_m_per_s);
        }
        if s.loads_n.is_empty() {
            s.loads_n.push(s.scenario.s.settings.preload_n());
        }
        Ok(Self { s })
    }
}

impl From<Sweep> for SweepSpec {
    fn from(s: Sweep) -> Self {
        s.s
    }
}

/// One computed point of a [`Sweep`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The point's index in the sweep.
    pub index: usize,
    /// Speed, m/s.
    pub speed_m_per_s: f64,
    /// Static load, N.
    pub load_n: f64,
    /// Roughness seed (`None`: not a seeded excitation).
    pub seed: Option<u64>,
    /// Peak contact force, N.
    pub peak_force_n: f64,
    /// Minimum contact force, N.
    pub min_force_n: f64,
    /// Fraction of the record without contact.
    pub contact_loss_fraction: f64,
    /// A-weighted sound power level, dB(A) re 1 pW (`None`: sound not asked for); for an
    /// ensemble point, the level of the mean power over its seeds.
    pub lwa_db: Option<f64>,
    /// The lower end of the interval of the true L_WA, dB(A) (`outputs.confidence`; the χ²
    /// interval of one random record, the Student-t interval of an ensemble's mean; `None`:
    /// no sound, not a random record, or no lower end).
    pub lwa_low_db: Option<f64>,
    /// The upper end of that interval, dB(A).
    pub lwa_high_db: Option<f64>,
    /// The number of roughness realisations the row stands for (1, or the scenario's
    /// `ensemble.seeds`: then the peak is the largest over the seeds, the minimum the smallest,
    /// the contact-loss fraction the mean, the warnings the first seed's).
    pub realisations: usize,
    /// Peak lateral contact force, N (`None`: not a lateral scenario).
    pub peak_lateral_force_n: Option<f64>,
    /// The largest `|F_y| / F_z` in contact (`None`: not a lateral scenario).
    pub max_lateral_to_normal_ratio: Option<f64>,
    /// The number of warnings of the point's run (run the point's scenario alone,
    /// [`Sweep::scenario_at`], to read them).
    pub warnings: usize,
}

impl SweepRow {
    /// The CSV header of [`SweepRow::to_csv_line`].
    pub const CSV_HEADER: &'static str =
        "index,speed_m_per_s,load_n,seed,peak_force_n,min_force_n,contact_loss_fraction,lwa_db,lwa_low_db,lwa_high_db,realisations,peak_lateral_force_n,max_lateral_to_normal_ratio,warnings";

    /// The row as a CSV line (numbers that read back exactly; an empty field for `None`).
    pub fn to_csv_line(&self) -> String {
        let optional = crate::csv::field;
        format!(
            "{},{:e},{:e},{},{:e},{:e},{:e},{},{},{},{},{},{},{}",
            self.index,
            self.speed_m_per_s,
            self.load_n,
            self.seed.map(|s| s.to_string()).unwrap_or_default(),
            self.peak_force_n,
            self.min_force_n,
            self.contact_loss_fraction,
            optional(self.lwa_db),
            optional(self.lwa_low_db),
            optional(self.lwa_high_db),
            self.realisations,
            optional(self.peak_lateral_force_n),
            optional(self.max_lateral_to_normal_ratio),
            self.warnings
        )
    }

    /// A row from a line written by [`SweepRow::to_csv_line`].
    ///
    /// # Errors
    /// A line that does not hold fourteen fields of the right types.
    pub fn from_csv_line(line: &str) -> Result<Self> {
        let c: Vec<&str> = line.trim().split(',').collect();
        let shown: String = line.chars().take(80).collect();
        let bad = || Error::input("sweep row", format!("`{shown}` is not a sweep row"));
        if c.len() != 14 {
            return Err(bad());
        }
        let f = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(bad)
        };
        let optional = |s: &str| {
            if s.is_empty() {
                Ok(None)
            } else {
                f(s).map(Some)
            }
        };
        Ok(Self {
            index: c[0].parse().map_err(|_| bad())?,
            speed_m_per_s: f(c[1])?,
            load_n: f(c[2])?,
            seed: if c[3].is_empty() {
                None
            } else {
                Some(c[3].parse().map_err(|_| bad())?)
            },
            peak_force_n: f(c[4])?,
            min_force_n: f(c[5])?,
            contact_loss_fraction: f(c[6])?,
            lwa_db: optional(c[7])?,
            lwa_low_db: optional(c[8])?,
            lwa_high_db: optional(c[9])?,
            realisations: c[10].parse().map_err(|_| bad())?,
            peak_lateral_force_n: optional(c[11])?,
            max_lateral_to_normal_ratio: optional(c[12])?,
            warnings: c[13].parse().map_err(|_| bad())?,
        })
    }
}

impl Sweep {
    /// From its parts.
    ///
    /// # Errors
    /// A speed or load that the scenario refuses (named by index), seeds for an excitation
    /// without one, more than [`MAX_SWEEP_POINTS`](crate::limits::MAX_SWEEP_POINTS) points.
    pub fn new(spec: SweepSpec) -> Result<Self> {
        Self::try_from(spec)
    }

    /// A fingerprint of the sweep (16 hex digits, FNV-1a of its JSON form): shard files carry
    /// it, so that shards of different sweeps are not merged.
    pub fn fingerprint(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.s.speeds_m_per_s.len() * self.s.loads_n.len() * self.s.seeds.len().max(1)
    }

    /// Whether the sweep has no points (never: every list holds at least the scenario's value).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The indices of shard `k` of `n` (`i % n == k`).
    ///
    /// # Errors
    /// `n = 0` or `k ≥ n`.
    pub fn shard(&self, k: usize, n: usize) -> Result<Vec<usize>> {
        if n == 0 || k >= n {
            return Err(Error::input("shard", format!("{k}/{n}: needs 0 ≤ K < N")));
        }
        Ok((k..self.len()).step_by(n).collect())
    }

    /// The scenario of point `index`.
    ///
    /// # Errors
    /// An index beyond the sweep.
    pub fn scenario_at(&self, index: usize) -> Result<(Scenario, Option<u64>)> {
        if index >= self.len() {
            return Err(Error::param(
                "index",
                index as f64,
                format!("the sweep has {} points", self.len()),
            ));
        }
        let seeds = self.s.seeds.len().max(1);
        let loads = self.s.loads_n.len();
        let (iv, il, is) = (
            index / (loads * seeds),
            (index / seeds) % loads,
            index % seeds,
        );
        let mut spec = self.s.scenario.s.clone();
        spec.speed_m_per_s = self.s.speeds_m_per_s[iv];
        // a moving-load rail given its speed runs at the point's
        if let TrackConfig::MovingLoadRail(b) = &mut spec.track {
            if *b != b.speed_m_per_s(0.0) {
                *b = b.speed_m_per_s(spec.speed_m_per_s);
            }
        }
        spec.settings = spec.settings.with_preload_n(self.s.loads_n[il])?;
        let mut seed = None;
        if let Some(s) = spec.excitation.seed_mut() {
            if let Some(v) = self.s.seeds.get(is) {
                *s = *v;
            }
            seed = Some(*s);
        }
        let base = self.s.scenario.base.clone();
        Ok((Scenario::new(spec)?.with_base_dir(base), seed))
    }

    /// Runs point `index`.
    ///
    /// # Errors
    /// As [`Sweep::scenario_at`] and [`Scenario::run_observed`] (the error names the point).
    pub fn run_point_observed<O: Observer + ?Sized>(
        &self,
        index: usize,
        observer: &mut O,
    ) -> Result<SweepRow> {
        self.run_point_on(index, observer, &Shared::None)
    }

    /// [`Sweep::run_point_observed`], on the track of `shared` (built once for all points)
    /// unless the track is a moving-load rail (built at each point's speed).
    pub(super) fn run_point_on<O: Observer + ?Sized>(
        &self,
        index: usize,
        observer: &mut O,
        shared: &Shared,
    ) -> Result<SweepRow> {
        let (sc, seed) = self.scenario_at(index)?;
        let mut row = SweepRow {
            index,
            speed_m_per_s: sc.s.speed_m_per_s,
            load_n: sc.s.settings.preload_n(),
            seed,
            peak_force_n: 0.0,
            min_force_n: 0.0,
            contact_loss_fraction: 0.0,
            lwa_db: None,
            lwa_low_db: None,
            lwa_high_db: None,
            realisations: 1,
            peak_lateral_force_n: None,
            max_lateral_to_normal_ratio: None,
            warnings: 0,
        };
        let point = |e: Error| e.within(&format!("points[{index}]"));
        if sc.s.wheels.is_some() {
            // the wheel set's row is its worst wheel's: the largest peak, the smallest
            // minimum, the largest loss of contact
            let o = sc.run_wheel_set_observed(observer).map_err(point)?;
            let w = o.summaries();
            row.peak_force_n = w.iter().map(Summary::peak_force_n).fold(f64::MIN, f64::max);
            row.min_force_n = w.iter().map(Summary::min_force_n).fold(f64::MAX, f64::min);
            row.contact_loss_fraction = w
                .iter()
                .map(Summary::contact_loss_fraction)
                .fold(0.0, f64::max);
            row.warnings = o.diagnostics().len();
        } else if sc.s.lateral.is_some() {
            let o = match shared {
                Shared::Lateral(built) => built
                    .as_ref()
                    .map_err(Clone::clone)
                    .and_then(|t| sc.run_lateral_on(observer, Some(t))),
                _ => sc.run_lateral_observed(observer),
            }
            .map_err(point)?;
            let sm = o.summary();
            row.peak_force_n = sm.peak_vertical_force_n();
            row.min_force_n = sm.min_vertical_force_n();
            row.contact_loss_fraction = sm.contact_loss_fraction();
            row.peak_lateral_force_n = Some(sm.peak_lateral_force_n());
            row.max_lateral_to_normal_ratio = Some(sm.max_lateral_to_normal_ratio());
            row.warnings = o.diagnostics().len();
        } else if sc.s.ensemble.is_some() {
            ensemble_row(&sc, observer, shared, &mut row).map_err(point)?;
        } else {
            let o = sc
                .run_on_shared(observer, shared.track(&sc.s.track))
                .map_err(point)?;
            let sm = o.summary();
            row.peak_force_n = sm.peak_force_n();
            row.min_force_n = sm.min_force_n();
            row.contact_loss_fraction = sm.contact_loss_fraction();
            row.lwa_db = sm.lwa_db();
            row.lwa_low_db = sm
                .lwa_interval()
                .map(|l| l.low_db)
                .filter(|l| l.is_finite());
            row.lwa_high_db = sm.lwa_interval().map(|l| l.high_db);
            row.warnings = o.diagnostics().len();
        }
        Ok(row)
    }

    /// Runs the points `indices` (e.g. a [`Sweep::shard`]), on a rayon pool with the
    /// `parallel` feature (serially otherwise), reporting each finished point to `observer`
    /// (which may stop the sweep). The rows are in the order of `indices` and equal a serial
    /// run's bit for bit; an error is that of the first failing point in that order. The track
    /// is built (fitted) once, before the points run, and shared by all (a moving-load rail is
    /// built at each point's speed); a failed or cancelled fit is every point's error.
    ///
    /// # Errors
    /// As [`Sweep::run_point_observed`]; [`Error::Cancelled`].
    pub fn run_observed<S: SweepObserver + ?Sized>(
        &self,
        indices: &[usize],
        observer: &S,
    ) -> Result<Vec<SweepRow>> {
        crate::limits::check(
            "indices",
            indices.len(),
            crate::limits::MAX_SWEEP_POINTS,
            "points",
        )?;
        // built before the points run, not lazily by the first of them: a thread running a
        // lazy fit whose observer enters rayon could take up another point, which would wait
        // for that same fit on the same thread
        let sc = &self.s.scenario;
        let shared = match (&sc.s.track, &sc.s.lateral) {
            _ if indices.is_empty() => Shared::None,
            (_, Some(l)) => Shared::Lateral(sc.lateral_track_observed(l, &mut PollSweep(observer))),
            (TrackConfig::MovingLoadRail(_), None) => Shared::None,
            (t, None) => Shared::Track(t.build_with_report_observed(&mut PollSweep(observer))),
        };
        crate::study::sweep_points(
            indices.len(),
            observer,
            || (),
            |(), j| {
                self.run_point_on(indices[j], &mut PollSweep(observer), &shared)
                    .map_err(|e| e.renamed("index", &format!("indices[{j}]")))
            },
        )
    }

    /// Reads a JSON sweep file; relative file paths in its scenario are taken from its folder.
    ///
    /// # Errors
    /// [`Error::Scenario`]: a file that cannot be read, or an invalid sweep.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = read_text(".", path)?;
        Ok(Self::from_json(&text)?.with_base_dir(path.parent().map(Path::to_path_buf)))
    }

    /// A sweep from its JSON form (the file format); relative file paths in its scenario are
    /// taken from the working directory ([`Sweep::with_base_dir`] to change that).
    ///
    /// # Errors
    /// [`Error::Scenario`]: an invalid sweep, naming the field's path.
    pub fn from_json(json: &str) -> Result<Self> {
        from_json_str(json)
    }

    /// The sweep as pretty JSON (numbers written so that they read back exactly; the
    /// [`fingerprint`](Sweep::fingerprint) of the sweep read back is the same).
    ///
    /// # Errors
    /// None for a validated sweep (every number is finite).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| Error::Scenario {
            path: ".".into(),
            reason: e.to_string(),
        })
    }

    /// The same sweep with its scenario's relative file paths taken from `dir`.
    #[must_use]
    pub fn with_base_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.s.scenario = self.s.scenario.with_base_dir(dir);
        self
    }

    /// The folder its scenario's relative file paths are taken from.
    pub fn base_dir(&self) -> Option<&Path> {
        self.s.scenario.base_dir()
    }

    /// The file `wheelrail sweep` writes for `rows`: a `# points N sweep FINGERPRINT` line,
    /// [`SweepRow::CSV_HEADER`], one [`SweepRow::to_csv_line`] per row in the order given.
    pub fn csv(&self, rows: &[SweepRow]) -> String {
        let mut csv = format!(
            "# points {} sweep {}\n{}\n",
            self.len(),
            self.fingerprint(),
            SweepRow::CSV_HEADER
        );
        for row in rows {
            csv.push_str(&row.to_csv_line());
            csv.push('\n');
        }
        csv
    }
}

/// A sweep row for an ensemble point: the largest peak over the seeds, the smallest minimum, the
/// mean contact loss, the mean sound power with its interval.
fn ensemble_row<O: Observer + ?Sized>(
    sc: &Scenario,
    observer: &mut O,
    shared: &Shared,
    row: &mut SweepRow,
) -> Result<()> {
    let o = sc.run_ensemble_on(observer, shared.track(&sc.s.track))?;
    let runs = o.summaries();
    row.peak_force_n = runs
        .iter()
        .map(Summary::peak_force_n)
        .fold(f64::MIN, f64::max);
    row.min_force_n = runs
        .iter()
        .map(Summary::min_force_n)
        .fold(f64::MAX, f64::min);
    row.contact_loss_fraction =
        runs.iter().map(Summary::contact_loss_fraction).sum::<f64>() / runs.len() as f64;
    row.lwa_db = o.lwa().map(|l| l.level_db);
    row.lwa_low_db = o.lwa().map(|l| l.low_db).filter(|l| l.is_finite());
    row.lwa_high_db = o.lwa().map(|l| l.high_db);
    row.realisations = runs.len();
    row.warnings = o.diagnostics().len();
    Ok(())
}
