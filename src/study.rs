//! The roughness study of the paper's §2 (Figs 4 and 5): the non-linear contact law against its
//! linearisation (paper eq. 2), in the time domain, on the same synthesised roughness; and
//! sweeps over many cases, serial or parallel with identical results.

use crate::contact::ContactLaw;
use crate::error::{validate, Error, Result};
use crate::integrate::Integrator;
use crate::limits::{MAX_SEEDS, MAX_SWEEP_POINTS, MAX_SYNTHESIS_SAMPLES};
use crate::observe::{self, Observer, PollSweep, Progress, Quiet, Stage, SweepObserver};
use crate::roughness::{RoughnessSpectrum, Synthesis};
use crate::solver::{ForceRecorder, InteractionSolver, RunSettings};
use crate::spectrum::{check_bands_resolved_as, BandSet, BandSpectrum, Reference, SpectrumScratch};
use crate::track::TrackModel;
use crate::wheel::WheelModel;
use std::ops::ControlFlow;

/// Settings shared by every point of a study.
///
/// ```
/// use wheelrail::study::StudyConfig;
/// let c = StudyConfig::builder().sample_rate_hz(32_768.0).duration_s(0.25).settle_s(0.05).build()?;
/// assert_eq!(c.samples(), 8192);
/// assert!(StudyConfig::builder().sample_rate_hz(1e300).build().is_err());
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyConfig {
    p: StudyConfigBuilder,
    samples: usize,
}

/// Builder of a [`StudyConfig`]; also its configuration form (every field optional).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct StudyConfigBuilder {
    sample_rate_hz: f64,
    duration_s: f64,
    settle_s: f64,
    bands: BandSet,
    synthesis_bands: BandSet,
    seeds: usize,
    base_seed: u64,
}

impl Default for StudyConfigBuilder {
    /// 65.536 kHz, 1 s recorded after 0.2 s, bands 50–5000 Hz, one seed, base seed 2024.
    fn default() -> Self {
        Self {
            sample_rate_hz: 65_536.0,
            duration_s: 1.0,
            settle_s: 0.2,
            bands: BandSet::rolling_noise(),
            synthesis_bands: BandSet::rolling_noise(),
            seeds: 1,
            base_seed: 2024,
        }
    }
}

impl StudyConfigBuilder {
    setters! {
        /// Sample rate of roughness and simulation, Hz.
        sample_rate_hz: f64,
        /// Recorded duration (one period of the synthesised roughness), s.
        duration_s: f64,
        /// Settling time before recording, s.
        settle_s: f64,
        /// Bands in which the force spectra are compared.
        bands: BandSet,
        /// Bands in which the roughness is synthesised (the paper's 50–5000 Hz; shorter
        /// wavelengths would be removed by the contact filter, which these spectra do not
        /// include).
        synthesis_bands: BandSet,
        /// Number of roughness realisations (seeds) averaged per point.
        seeds: usize,
        /// Base seed; point `i`, realisation `j` uses `derive_seed(derive_seed(base, i), j)`.
        base_seed: u64,
    }

    /// Validates the settings.
    ///
    /// # Errors
    /// A sample rate outside `(0, 1 GHz]`; a non-positive duration or negative settling time;
    /// more than [`MAX_SYNTHESIS_SAMPLES`] samples; bands the record cannot resolve or that lie
    /// above the Nyquist frequency; 0 or more than [`MAX_SEEDS`] seeds.
    pub fn build(self) -> Result<StudyConfig> {
        validate::in_range("sample_rate_hz", self.sample_rate_hz, 1e-6, 1e9)?;
        validate::positive("duration_s", self.duration_s)?;
        validate::non_negative("settle_s", self.settle_s)?;
        let n = crate::limits::count_usize(
            "duration_s",
            self.duration_s,
            self.duration_s * self.sample_rate_hz,
            MAX_SYNTHESIS_SAMPLES,
            "samples",
        )?;
        crate::limits::check_fft_record(
            "duration_s",
            self.duration_s,
            self.sample_rate_hz,
            n,
            "samples",
        )?;
        check_bands_resolved_as("duration_s", n.max(1), self.sample_rate_hz, self.bands)?;
        if self.synthesis_bands.upper_hz() > self.sample_rate_hz / 2.0 {
            return Err(Error::input(
                "synthesis_bands",
                "reach above the Nyquist frequency",
            ));
        }
        // a synthesis band without a line would silently lose its energy
        check_bands_resolved_as(
            "duration_s",
            n.max(1),
            self.sample_rate_hz,
            self.synthesis_bands,
        )?;
        if self.seeds == 0 {
            return Err(Error::param("seeds", 0.0, "must be at least 1"));
        }
        crate::limits::check("seeds", self.seeds, MAX_SEEDS, "seeds")?;
        // the settling and recording of one run
        RunSettings::builder()
            .preload_n(1.0)
            .sample_rate_hz(self.sample_rate_hz)
            .duration_s(n as f64 / self.sample_rate_hz)
            .settle_s(self.settle_s)
            .build()?;
        Ok(StudyConfig {
            p: self,
            samples: n,
        })
    }
}

impl StudyConfig {
    /// A builder with the defaults.
    pub fn builder() -> StudyConfigBuilder {
        StudyConfigBuilder::default()
    }
    /// Samples per run (and per synthesised roughness).
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// Sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.p.sample_rate_hz
    }
    /// Bands of the comparison.
    pub fn bands(&self) -> BandSet {
        self.p.bands
    }
    /// Seeds per point.
    pub fn seeds(&self) -> usize {
        self.p.seeds
    }
}

impl Default for StudyConfig {
    fn default() -> Self {
        match StudyConfigBuilder::default().build() {
            Ok(c) => c,
            Err(_) => unreachable!("the default study settings are valid"),
        }
    }
}

impl TryFrom<StudyConfigBuilder> for StudyConfig {
    type Error = Error;
    fn try_from(b: StudyConfigBuilder) -> Result<Self> {
        b.build()
    }
}
impl From<StudyConfig> for StudyConfigBuilder {
    fn from(c: StudyConfig) -> Self {
        c.p
    }
}
serde_via!(StudyConfig, StudyConfigBuilder);

/// One point of a study: a roughness spectrum at a load and a speed.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyCase {
    spectrum: RoughnessSpectrum,
    preload_n: f64,
    speed_m_per_s: f64,
}

impl StudyCase {
    /// A case: the roughness (wavelength bands), the static load (N) and the speed (m/s).
    ///
    /// # Errors
    /// A load outside `(0, 1e8]` N, a speed outside `(0, 1000]` m/s.
    pub fn new(spectrum: RoughnessSpectrum, preload_n: f64, speed_m_per_s: f64) -> Result<Self> {
        Ok(Self {
            spectrum,
            preload_n: validate::in_limits("preload_n", preload_n, &crate::limits::PRELOAD_N)?,
            speed_m_per_s: validate::in_limits(
                "speed_m_per_s",
                speed_m_per_s,
                &crate::limits::SPEED_M_PER_S,
            )?,
        })
    }
    /// The roughness.
    pub fn spectrum(&self) -> &RoughnessSpectrum {
        &self.spectrum
    }
    /// Static load, N.
    pub fn preload_n(&self) -> f64 {
        self.preload_n
    }
    /// Speed, m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.speed_m_per_s
    }
}

/// The outcome of one study point.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct StudyResult {
    preload_n: f64,
    speed_m_per_s: f64,
    r_rms_m: f64,
    static_deflection_m: f64,
    nonlinear: BandSpectrum,
    linear: BandSpectrum,
    difference_db: Vec<f64>,
    mean_abs_difference_db: f64,
    mean_abs_difference_spread_db: f64,
    contact_loss_fraction: f64,
    contact_loss_spread: f64,
    peak_force_ratio: f64,
}

impl StudyResult {
    /// Static wheel load, N.
    pub fn preload_n(&self) -> f64 {
        self.preload_n
    }
    /// Speed, m/s.
    pub fn speed_m_per_s(&self) -> f64 {
        self.speed_m_per_s
    }
    /// r.m.s. roughness over 250–5000 Hz, m.
    pub fn r_rms_m(&self) -> f64 {
        self.r_rms_m
    }
    /// Static contact deflection `d0`, m.
    pub fn static_deflection_m(&self) -> f64 {
        self.static_deflection_m
    }
    /// `r_rms / d0`.
    pub fn ratio(&self) -> f64 {
        self.r_rms_m / self.static_deflection_m
    }
    /// Non-linear force band spectrum (energy average over the seeds), dB re 1 N.
    pub fn nonlinear(&self) -> &BandSpectrum {
        &self.nonlinear
    }
    /// Linear force band spectrum (energy average over the seeds), dB re 1 N.
    pub fn linear(&self) -> &BandSpectrum {
        &self.linear
    }
    /// `L_nonlinear − L_linear` per band, dB.
    pub fn difference_db(&self) -> &[f64] {
        &self.difference_db
    }
    /// Mean of `|difference|` over the bands, dB.
    pub fn mean_abs_difference_db(&self) -> f64 {
        self.mean_abs_difference_db
    }
    /// Standard deviation over the seeds of the per-seed mean `|difference|`, dB (0 for one
    /// seed).
    pub fn mean_abs_difference_spread_db(&self) -> f64 {
        self.mean_abs_difference_spread_db
    }
    /// Fraction of time with `F = 0` in the non-linear model (mean over seeds).
    pub fn contact_loss_fraction(&self) -> f64 {
        self.contact_loss_fraction
    }
    /// Standard deviation over the seeds of the contact-loss fraction.
    pub fn contact_loss_spread(&self) -> f64 {
        self.contact_loss_spread
    }
    /// Largest non-linear force over the seeds, as a multiple of the load.
    pub fn peak_force_ratio(&self) -> f64 {
        self.peak_force_ratio
    }
}

/// A well-mixed seed for item `index` of a run with base seed `base` (SplitMix64), so that
/// sweeps run in any order or in parallel give the same results.
pub fn derive_seed(base: u64, index: u64) -> u64 {
    let mut z = base.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(index.wrapping_add(1)));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Runs a contact law and its linearisation (paper eq. 2) in the time domain on the same
/// roughness, with any wheel, track, contact law and integrator.
///
/// ```
/// use wheelrail::integrate::Rk4;
/// use wheelrail::roughness::PaperRoughness;
/// use wheelrail::study::{RoughnessStudy, StudyCase, StudyConfig};
/// use wheelrail::{presets, wheel::RigidWheel};
/// let config = StudyConfig::builder().duration_s(0.25).settle_s(0.05).sample_rate_hz(32_768.0).build()?;
/// let study = RoughnessStudy::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default(), config);
/// let v = 120.0 / 3.6;
/// let case = StudyCase::new(PaperRoughness::Moderate.spectrum(v)?, 100e3, v)?;
/// let r = study.run_case(&case, 0)?;
/// assert!(r.mean_abs_difference_db() < 0.5); // 7.6 µm at 100 kN: linear is fine
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct RoughnessStudy<W, T, C, I> {
    wheel: W,
    track: T,
    contact: C,
    integrator: I,
    config: StudyConfig,
}

impl<W: WheelModel, T: TrackModel, C: ContactLaw, I: Integrator> RoughnessStudy<W, T, C, I> {
    /// A study of these models (borrowed models work too).
    pub fn new(wheel: W, track: T, contact: C, integrator: I, config: StudyConfig) -> Self {
        Self {
            wheel,
            track,
            contact,
            integrator,
            config,
        }
    }

    /// The shared settings.
    pub fn config(&self) -> &StudyConfig {
        &self.config
    }

    /// Runs point `index` of a study (the index sets its seeds).
    ///
    /// # Errors
    /// A load the contact law cannot carry; failing runs.
    pub fn run_case(&self, case: &StudyCase, index: usize) -> Result<StudyResult> {
        self.run_case_observed(case, index, &mut Quiet)
    }

    /// As [`RoughnessStudy::run_case`], reporting every time-domain run (and polling within it)
    /// to `observer`, which may cancel.
    ///
    /// # Errors
    /// As [`RoughnessStudy::run_case`]; [`Error::Cancelled`].
    pub fn run_case_observed<O: Observer + ?Sized>(
        &self,
        case: &StudyCase,
        index: usize,
        observer: &mut O,
    ) -> Result<StudyResult> {
        self.run_case_with(case, index, observer, &mut PointScratch::default())
    }

    /// [`RoughnessStudy::run_case_observed`] in the FFT plans and buffers of the points before
    /// it on this thread.
    fn run_case_with<O: Observer + ?Sized>(
        &self,
        case: &StudyCase,
        index: usize,
        observer: &mut O,
        scratch: &mut PointScratch,
    ) -> Result<StudyResult> {
        let c = &self.config.p;
        let n = self.config.samples;
        let (w, v) = (case.preload_n, case.speed_m_per_s);
        let d0 = self.contact.static_compression(w)?;
        let settings = RunSettings::builder()
            .preload_n(w)
            .sample_rate_hz(c.sample_rate_hz)
            .duration_s(n as f64 / c.sample_rate_hz)
            .settle_s(c.settle_s)
            .build()?;
        let nl = InteractionSolver::new(&self.wheel, &self.track, &self.contact, &self.integrator);
        let lin = nl.linearised(w)?;
        let point_seed = derive_seed(c.base_seed, index as u64);
        let synthesis = Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(c.sample_rate_hz)
            .samples(n)
            .bands(c.synthesis_bands)
            .build()?;
        let mut acc = Accumulator::new(c.bands.len());
        let runs = 2 * c.seeds as u64;
        for s in 0..c.seeds {
            let r = case.spectrum.synthesize_with(
                &synthesis.with_seed(derive_seed(point_seed, s as u64)),
                &mut scratch.spectra,
                std::mem::take(&mut scratch.roughness),
            )?;
            observe::check(
                observer,
                "study",
                Progress::new(Stage::Study, 2 * s as u64, runs, None),
            )?;
            let record = |buffer: &mut Vec<f64>| ForceRecorder::reusing(std::mem::take(buffer));
            let a = nl.run_with(&r, &settings, record(&mut scratch.forces[0]), observer)?;
            observe::check(
                observer,
                "study",
                Progress::new(Stage::Study, 2 * s as u64 + 1, runs, None),
            )?;
            let b = lin.run_with(&r, &settings, record(&mut scratch.forces[1]), observer)?;
            let (fa, fb) = (
                a.force_band_spectrum_with(c.bands, &mut scratch.spectra)?,
                b.force_band_spectrum_with(c.bands, &mut scratch.spectra)?,
            );
            acc.add(
                &fa,
                &fb,
                a.summary().contact_loss_fraction(),
                a.summary().peak_force_n() / w,
            )?;
            scratch.roughness = r.into_samples();
            scratch.forces = [a.into_force(), b.into_force()];
        }
        acc.finish(
            c.bands,
            c.seeds,
            w,
            v,
            case.spectrum.rms_m(v, 250.0, 5000.0)?,
            d0,
        )
    }

    /// Runs every case serially, point `i` with index `i`. The points reuse one another's FFT
    /// plans and record buffers (a point's result is that of [`RoughnessStudy::run_case`]).
    ///
    /// # Errors
    /// The first failing point's error; more than [`MAX_SWEEP_POINTS`] cases.
    pub fn sweep_serial(&self, cases: &[StudyCase]) -> Result<Vec<StudyResult>> {
        crate::limits::check("cases", cases.len(), MAX_SWEEP_POINTS, "points")?;
        let mut scratch = PointScratch::default();
        cases
            .iter()
            .enumerate()
            .map(|(i, c)| self.run_case_with(c, i, &mut Quiet, &mut scratch))
            .collect()
    }

    /// Runs every case, on a rayon pool with the `parallel` feature (serially otherwise); the
    /// results equal [`RoughnessStudy::sweep_serial`]'s exactly, and so does the error: that of
    /// the lowest failing index. The points a thread runs reuse one another's FFT plans and
    /// record buffers.
    ///
    /// # Errors
    /// As [`RoughnessStudy::sweep_serial`].
    pub fn sweep(&self, cases: &[StudyCase]) -> Result<Vec<StudyResult>>
    where
        W: Sync,
        T: Sync,
        C: Sync,
        I: Sync,
    {
        self.sweep_observed(cases, &Quiet)
    }

    /// As [`RoughnessStudy::sweep`], reporting each finished point to `observer` (from any
    /// thread), which may stop the sweep.
    ///
    /// # Errors
    /// As [`RoughnessStudy::sweep_serial`]; [`Error::Cancelled`].
    pub fn sweep_observed<S: SweepObserver + ?Sized>(
        &self,
        cases: &[StudyCase],
        observer: &S,
    ) -> Result<Vec<StudyResult>>
    where
        W: Sync,
        T: Sync,
        C: Sync,
        I: Sync,
    {
        crate::limits::check("cases", cases.len(), MAX_SWEEP_POINTS, "points")?;
        sweep_points(
            cases.len(),
            observer,
            PointScratch::default,
            |scratch, i| self.run_case_with(&cases[i], i, &mut PollSweep(observer), scratch),
        )
    }
}

/// Runs `point(i)` for `i < n` (in parallel with the `parallel` feature) and returns the results
/// in order, or the error of the lowest failing index — the same as a serial loop. A point is
/// skipped only when a lower index has already failed, so the lowest failure always runs.
///
/// `init` makes a scratch value for each run of consecutive points a thread takes (the serial
/// loop makes one for all), handed to each of them in turn, so that the points reuse one
/// another's allocations. A point's result must not depend on the scratch's earlier contents.
pub(crate) fn sweep_points<R: Send, S: SweepObserver + ?Sized, X>(
    n: usize,
    observer: &S,
    init: impl Fn() -> X + Sync + Send,
    point: impl Fn(&mut X, usize) -> Result<R> + Sync,
) -> Result<Vec<R>> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let lowest_failure = AtomicUsize::new(usize::MAX);
    let done = AtomicUsize::new(0);
    let run = |x: &mut X, i: usize| -> Option<Result<R>> {
        if i > lowest_failure.load(Ordering::Acquire) {
            return None;
        }
        let r = point(x, i);
        let stop = match &r {
            Err(_) => true,
            Ok(_) => {
                let d = done.fetch_add(1, Ordering::AcqRel) + 1;
                observer.point_done(i, d, n) == ControlFlow::Break(())
            }
        };
        if stop {
            lowest_failure.fetch_min(i, Ordering::AcqRel);
        }
        match (stop, r) {
            (true, Ok(_)) => Some(Err(Error::Cancelled {
                task: "sweep",
                done: done.load(Ordering::Acquire) as u64,
                total: n as u64,
            })),
            (_, r) => Some(r),
        }
    };
    #[cfg(feature = "parallel")]
    let results: Vec<Option<Result<R>>> = {
        use rayon::prelude::*;
        (0..n).into_par_iter().map_init(init, run).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let results: Vec<Option<Result<R>>> = {
        let mut x = init();
        (0..n).map(|i| run(&mut x, i)).collect()
    };
    let mut out = Vec::with_capacity(n);
    for r in results {
        match r {
            Some(Ok(v)) => out.push(v),
            Some(Err(e)) => return Err(e),
            // skipped: a lower index failed and its error comes first
            None => {}
        }
    }
    if out.len() == n {
        Ok(out)
    } else {
        Err(Error::input(
            "sweep",
            "points were skipped without a failure",
        ))
    }
}

/// What a thread's study points reuse: the FFT plans and buffers of the roughness synthesis
/// and the force spectra, the roughness history's and the two force records' allocations.
#[derive(Default)]
struct PointScratch {
    spectra: SpectrumScratch,
    roughness: Vec<f64>,
    forces: [Vec<f64>; 2],
}

/// Energy averages over the seeds of one point.
struct Accumulator {
    nl: Vec<f64>,
    lin: Vec<f64>,
    diffs: Vec<f64>,
    losses: Vec<f64>,
    peak: f64,
}

impl Accumulator {
    fn new(bands: usize) -> Self {
        Self {
            nl: vec![0.0; bands],
            lin: vec![0.0; bands],
            diffs: Vec::new(),
            losses: Vec::new(),
            peak: 0.0,
        }
    }

    fn add(
        &mut self,
        nl: &BandSpectrum,
        lin: &BandSpectrum,
        loss: f64,
        peak_ratio: f64,
    ) -> Result<()> {
        let d = nl.difference_db(lin)?;
        self.diffs
            .push(d.iter().map(|x| x.abs()).sum::<f64>() / d.len() as f64);
        self.losses.push(loss);
        self.peak = self.peak.max(peak_ratio);
        for (acc, m) in self.nl.iter_mut().zip(nl.mean_squares()) {
            *acc += m;
        }
        for (acc, m) in self.lin.iter_mut().zip(lin.mean_squares()) {
            *acc += m;
        }
        Ok(())
    }

    fn finish(
        self,
        bands: BandSet,
        seeds: usize,
        w: f64,
        v: f64,
        r_rms: f64,
        d0: f64,
    ) -> Result<StudyResult> {
        // a preload near the least normal number gives a static deflection whose ratios to
        // the roughness and the peak force overflow: refused, not returned as ∞
        let ratio = r_rms / d0;
        if !(ratio.is_finite() && self.peak.is_finite()) {
            return Err(Error::param(
                "preload_n",
                w,
                format!(
                    "gives a static deflection of {d0:e} m: the ratios r_rms/d0 = {ratio:e} and peak/W = {:e} are not finite",
                    self.peak
                ),
            ));
        }
        let avg = |x: Vec<f64>| x.into_iter().map(|m| m / seeds as f64).collect();
        let nonlinear = BandSpectrum::from_mean_squares(bands, avg(self.nl), Reference::Force)?;
        let linear = BandSpectrum::from_mean_squares(bands, avg(self.lin), Reference::Force)?;
        let difference_db = nonlinear.difference_db(&linear)?;
        let mean_abs_difference_db =
            difference_db.iter().map(|x| x.abs()).sum::<f64>() / difference_db.len() as f64;
        Ok(StudyResult {
            preload_n: w,
            speed_m_per_s: v,
            r_rms_m: r_rms,
            static_deflection_m: d0,
            nonlinear,
            linear,
            difference_db,
            mean_abs_difference_db,
            mean_abs_difference_spread_db: std_dev(&self.diffs),
            contact_loss_fraction: self.losses.iter().sum::<f64>() / self.losses.len() as f64,
            contact_loss_spread: std_dev(&self.losses),
            peak_force_ratio: self.peak,
        })
    }
}

fn std_dev(x: &[f64]) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_are_distinct_and_stable() {
        assert_eq!(derive_seed(1, 0), derive_seed(1, 0));
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
        assert_ne!(derive_seed(1, 0), derive_seed(2, 0));
    }

    #[test]
    fn sweeps_return_the_lowest_failing_index() {
        for _ in 0..20 {
            let r = sweep_points(
                64,
                &Quiet,
                || (),
                |(), i| {
                    if i % 7 == 3 {
                        Err(Error::param("point", i as f64, "fails"))
                    } else {
                        Ok(i)
                    }
                },
            );
            match r {
                Err(Error::InvalidParameter { value, .. }) => assert_eq!(value, 3.0),
                other => panic!("{other:?}"),
            }
        }
        let ok = sweep_points(10, &Quiet, || (), |(), i| Ok(i)).unwrap();
        assert_eq!(ok, (0..10).collect::<Vec<_>>());
    }
}
