//! What a run keeps: the [`Recorder`] trait and the recorders of the crate.
//!
//! * [`FullRecorder`] → [`Simulation`]: every channel at every sample (the default of
//!   [`InteractionSolver::run`](super::InteractionSolver::run));
//! * [`ForceRecorder`] → [`ForceHistory`]: the contact force only;
//! * [`PeakRecorder`] → [`PeakSummary`]: peak and minimum force, contact loss — O(1) memory;
//! * [`BandRecorder`] → [`BandSummary`]: the one-third-octave spectrum of `F − W`, accumulated
//!   segment by segment, plus the peak summary — memory O(segment), independent of the record
//!   length.

use crate::error::{validate, Error, Result};
use crate::integrate::StepStats;
use crate::limits::MAX_RECORDED_SAMPLES;
use crate::spectrum::{
    band_index_of, check_bands_resolved, BandSet, BandSpectrum, Reference, SpectrumScratch,
};
use num_complex::Complex64;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

pub use crate::observe::Sample;

/// What a recorder is told before a run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct RunInfo {
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Static load `W`, N (per contact).
    pub preload_n: f64,
    /// Number of samples that will be recorded (per contact).
    pub recorded_samples: u64,
    /// Time of the first recorded sample, s.
    pub start_time_s: f64,
    /// The contact this recorder keeps, `0..contacts` (0 for a one-contact run).
    pub contact: usize,
    /// Number of contacts in the run, each kept by its own recorder (1 for a single wheel).
    pub contacts: usize,
    /// Whether the samples carry lateral channels ([`Sample::lateral_force_n`] and the lateral
    /// displacements): true for the vertical–lateral run of
    /// [`LateralSolver`](crate::lateral::LateralSolver).
    pub lateral: bool,
}

impl RunInfo {
    /// Run information (for recorders tested outside a run): one vertical contact.
    pub fn new(
        sample_rate_hz: f64,
        preload_n: f64,
        recorded_samples: u64,
        start_time_s: f64,
    ) -> Self {
        Self {
            sample_rate_hz,
            preload_n,
            recorded_samples,
            start_time_s,
            contact: 0,
            contacts: 1,
            lateral: false,
        }
    }

    /// The same run told to the recorder of contact `contact` of `contacts`.
    #[must_use]
    pub fn with_contact(mut self, contact: usize, contacts: usize) -> Self {
        self.contact = contact;
        self.contacts = contacts;
        self
    }

    /// The same run with (`true`) or without lateral channels.
    #[must_use]
    pub fn with_lateral(mut self, lateral: bool) -> Self {
        self.lateral = lateral;
        self
    }
}

/// Decides what a run keeps.
///
/// `begin` is called once before the first recorded sample (allocate there, within the
/// [`limits`](crate::limits)), `record` at every recorded sample (the hot loop: no allocation),
/// `finish` once at the end.
pub trait Recorder {
    /// What the run returns.
    type Output;

    /// Prepares for a run.
    ///
    /// # Errors
    /// A run this recorder cannot hold (e.g. longer than its memory limit).
    fn begin(&mut self, run: &RunInfo) -> Result<()>;

    /// Records one sample.
    fn record(&mut self, sample: &Sample);

    /// The result.
    ///
    /// # Errors
    /// A result that cannot be formed (e.g. a band spectrum of a record too short for a band).
    fn finish(self, run: &RunInfo, stats: StepStats) -> Result<Self::Output>;
}

/// Running peak, minimum and contact-loss bookkeeping.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Peaks {
    peak: (f64, f64),
    min: f64,
    lost: u64,
    episodes: u64,
    first_loss: Option<f64>,
    in_loss: bool,
    n: u64,
    /// Time of the first sample holding a non-finite value.
    non_finite: Option<f64>,
}

impl Default for Peaks {
    fn default() -> Self {
        Self {
            peak: (f64::NEG_INFINITY, 0.0),
            min: f64::INFINITY,
            lost: 0,
            episodes: 0,
            first_loss: None,
            in_loss: false,
            n: 0,
            non_finite: None,
        }
    }
}

impl Peaks {
    #[inline]
    fn add(&mut self, s: &Sample) {
        let finite = [
            s.time_s,
            s.force_n,
            s.compression_m,
            s.wheel_displacement_m,
            s.rail_displacement_m,
            s.excitation_m,
            s.lateral_force_n,
            s.wheel_lateral_m,
            s.rail_lateral_m,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite && self.non_finite.is_none() {
            self.non_finite = Some(s.time_s);
        }
        if s.force_n > self.peak.0 {
            self.peak = (s.force_n, s.time_s);
        }
        self.min = self.min.min(s.force_n);
        let lost = s.force_n <= 0.0;
        if lost {
            self.lost += 1;
            if !self.in_loss {
                self.episodes += 1;
                self.first_loss.get_or_insert(s.time_s);
            }
        }
        self.in_loss = lost;
        self.n += 1;
    }

    /// The summary; an error for a record without samples or with a non-finite one (possible
    /// only when a recorder is driven by hand: a run stops with [`Error::Diverged`] first).
    fn summary(&self, run: &RunInfo, stats: StepStats) -> Result<PeakSummary> {
        check_run(run)?;
        if self.n == 0 {
            return Err(Error::input("recorder", "no sample was recorded"));
        }
        if let Some(t) = self.non_finite {
            return Err(Error::input(
                "sample",
                format!("a sample recorded at t = {t:e} s holds a non-finite value"),
            ));
        }
        Ok(PeakSummary {
            sample_rate_hz: run.sample_rate_hz,
            preload_n: run.preload_n,
            samples: self.n,
            peak_force_n: self.peak.0,
            peak_time_s: self.peak.1,
            min_force_n: self.min,
            loss_samples: self.lost,
            loss_episodes: self.episodes,
            first_loss_time_s: self.first_loss,
            stats,
        })
    }
}

/// Peak and minimum force and loss of contact over a run.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PeakSummary {
    sample_rate_hz: f64,
    preload_n: f64,
    samples: u64,
    peak_force_n: f64,
    peak_time_s: f64,
    min_force_n: f64,
    loss_samples: u64,
    loss_episodes: u64,
    first_loss_time_s: Option<f64>,
    stats: StepStats,
}

impl PeakSummary {
    /// Output sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }
    /// Static load, N.
    pub fn preload_n(&self) -> f64 {
        self.preload_n
    }
    /// Recorded samples.
    pub fn samples(&self) -> u64 {
        self.samples
    }
    /// Largest contact force, N.
    pub fn peak_force_n(&self) -> f64 {
        self.peak_force_n
    }
    /// When the largest force occurred, s.
    pub fn peak_time_s(&self) -> f64 {
        self.peak_time_s
    }
    /// Smallest contact force, N (negative only for a contact law that can pull).
    pub fn min_force_n(&self) -> f64 {
        self.min_force_n
    }
    /// Fraction of the samples with `F ≤ 0`: loss of contact for the Hertzian law, tension for
    /// the linear one.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.loss_samples as f64 / self.samples as f64
    }
    /// Number of samples with `F ≤ 0`.
    pub fn samples_without_contact(&self) -> u64 {
        self.loss_samples
    }
    /// Number of separate episodes of `F ≤ 0`.
    pub fn loss_episodes(&self) -> u64 {
        self.loss_episodes
    }
    /// When `F ≤ 0` first occurred, s.
    pub fn first_loss_time_s(&self) -> Option<f64> {
        self.first_loss_time_s
    }
    /// Integrator counters.
    pub fn stats(&self) -> StepStats {
        self.stats
    }
}

/// Keeps every channel at every sample ([`Simulation`]), at most
/// [`MAX_RECORDED_SAMPLES`] of them.
///
/// The channels share one allocation, channel after channel (`n` samples each): one block of
/// memory per run rather than one per channel, which the allocator keeps for the next run of
/// the same size instead of returning it to the system and taking it back page by page.
#[derive(Debug, Clone, Default)]
pub struct FullRecorder {
    /// `channels × n` values: force, compression, wheel, rail, excitation (and the lateral
    /// force, wheel and rail displacement), each `n` long.
    data: Vec<f64>,
    /// Samples per channel the buffer holds.
    n: usize,
    /// Samples recorded.
    len: usize,
    /// Whether the lateral channels are kept ([`RunInfo::lateral`]).
    lateral: bool,
    peaks: Peaks,
}

/// The vertical channels of a record.
const VERTICAL_CHANNELS: usize = 5;
/// The channels of a record with the lateral ones.
const ALL_CHANNELS: usize = 8;

impl FullRecorder {
    fn channels(&self) -> usize {
        if self.lateral {
            ALL_CHANNELS
        } else {
            VERTICAL_CHANNELS
        }
    }

    /// Room for twice the samples (a recorder driven by hand past the samples it was told
    /// of): each channel moved to its new place.
    #[cold]
    fn grow(&mut self) {
        let (old, n) = (self.n, (2 * self.n).max(16));
        let mut data = vec![0.0; self.channels() * n];
        for c in 0..self.channels() {
            data[c * n..c * n + old].copy_from_slice(&self.data[c * old..(c + 1) * old]);
        }
        self.data = data;
        self.n = n;
    }
}

/// A run description a recorder can work with: a positive sample rate, a positive finite
/// preload, a finite start time, at least one sample.
fn check_run(run: &RunInfo) -> Result<()> {
    validate::positive("sample_rate_hz", run.sample_rate_hz)?;
    validate::in_limits("preload_n", run.preload_n, &crate::limits::PRELOAD_N)?;
    validate::finite("start_time_s", run.start_time_s)?;
    if run.recorded_samples == 0 {
        return Err(Error::input("recorded_samples", "must be at least 1"));
    }
    if run.contact >= run.contacts {
        return Err(Error::input(
            "contact",
            format!(
                "is {} of a run of {} contacts (0..contacts)",
                run.contact, run.contacts
            ),
        ));
    }
    Ok(())
}

/// The samples one recorder keeps, checked with those of the run's other contacts (each kept
/// by its own copy of the recorder) against `limit`.
fn check_recorded(run: &RunInfo, limit: usize, what: &'static str) -> Result<usize> {
    check_run(run)?;
    let all = run.recorded_samples.saturating_mul(run.contacts as u64);
    if all > limit as u64 {
        return Err(Error::TooLarge {
            name: "duration_s".into(),
            value: run.recorded_samples as f64 / run.sample_rate_hz,
            what,
            requested: all as f64,
            limit: limit as f64,
        });
    }
    Ok(run.recorded_samples as usize)
}

impl Recorder for FullRecorder {
    type Output = Simulation;

    fn begin(&mut self, run: &RunInfo) -> Result<()> {
        let n = check_recorded(
            run,
            MAX_RECORDED_SAMPLES,
            "recorded samples (use a streaming recorder)",
        )?;
        self.lateral = run.lateral;
        self.n = n;
        self.len = 0;
        self.data = vec![0.0; self.channels() * n];
        self.peaks = Peaks::default();
        Ok(())
    }

    #[inline]
    fn record(&mut self, s: &Sample) {
        if self.len == self.n {
            self.grow();
        }
        let (i, n) = (self.len, self.n);
        let d = &mut self.data;
        d[i] = s.force_n;
        d[n + i] = s.compression_m;
        d[2 * n + i] = s.wheel_displacement_m;
        d[3 * n + i] = s.rail_displacement_m;
        d[4 * n + i] = s.excitation_m;
        if self.lateral {
            d[5 * n + i] = s.lateral_force_n;
            d[6 * n + i] = s.wheel_lateral_m;
            d[7 * n + i] = s.rail_lateral_m;
        }
        self.len += 1;
        self.peaks.add(s);
    }

    fn finish(mut self, run: &RunInfo, stats: StepStats) -> Result<Simulation> {
        let summary = self.peaks.summary(run, stats)?;
        // fewer samples than room (a recorder driven by hand): the channels closed up
        let (len, n, channels) = (self.len, self.n, self.channels());
        if len < n {
            for c in 1..channels {
                self.data.copy_within(c * n..c * n + len, c * len);
            }
            self.data.truncate(channels * len);
        }
        Ok(Simulation {
            start_time_s: run.start_time_s,
            contact: run.contact,
            summary,
            data: self.data,
            len,
            lateral: self.lateral,
        })
    }
}

/// One loss of contact of a [`Simulation`] ([`Simulation::loss_episodes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[non_exhaustive]
pub struct LossEpisode {
    /// Time of its first sample without contact, s.
    pub start_s: f64,
    /// How long the contact stays lost, s (its samples over the sample rate).
    pub duration_s: f64,
    /// The impact that ends it: the largest force, N, from the regained contact to the next
    /// loss; `None` when the record ends without contact.
    pub impact_force_n: Option<f64>,
    /// When that impact's force peaks, s.
    pub impact_time_s: Option<f64>,
}

/// The fully recorded history of one contact: sampled time histories and derived quantities.
///
/// A single-wheel run gives one; a run of several contacts (a
/// [`WheelSetSolver`](super::WheelSetSolver), or any [`TimeDomainSolver`](super::TimeDomainSolver)
/// run with a [`FullRecorder`]) gives one per contact in its [`Run`](super::Run). The lateral
/// channels ([`Simulation::lateral_force_n`] …) are there for a vertical–lateral contact
/// ([`LateralSolver`](crate::lateral::LateralSolver)) and `None` otherwise.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    start_time_s: f64,
    contact: usize,
    summary: PeakSummary,
    /// The channels one after the other, `len` samples each (as [`FullRecorder`] keeps them).
    data: Vec<f64>,
    len: usize,
    lateral: bool,
}

/// The serialised form: the channels by name, as when each was a field of its own.
#[cfg(feature = "serde")]
impl serde::Serialize for Simulation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Lateral<'a> {
            force_n: &'a [f64],
            wheel_m: &'a [f64],
            rail_m: &'a [f64],
        }
        #[derive(serde::Serialize)]
        struct View<'a> {
            start_time_s: f64,
            contact: usize,
            summary: &'a PeakSummary,
            force_n: &'a [f64],
            compression_m: &'a [f64],
            wheel_displacement_m: &'a [f64],
            rail_displacement_m: &'a [f64],
            excitation_m: &'a [f64],
            #[serde(skip_serializing_if = "Option::is_none")]
            lateral: Option<Lateral<'a>>,
        }
        View {
            start_time_s: self.start_time_s,
            contact: self.contact,
            summary: &self.summary,
            force_n: self.channel(0),
            compression_m: self.channel(1),
            wheel_displacement_m: self.channel(2),
            rail_displacement_m: self.channel(3),
            excitation_m: self.channel(4),
            lateral: self.lateral.then(|| Lateral {
                force_n: self.channel(5),
                wheel_m: self.channel(6),
                rail_m: self.channel(7),
            }),
        }
        .serialize(s)
    }
}

impl Simulation {
    /// Channel `c` of the record.
    fn channel(&self, c: usize) -> &[f64] {
        &self.data[c * self.len..(c + 1) * self.len]
    }
    /// Number of samples (at least 1).
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether the record is empty (never, for a completed run).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// Output sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.summary.sample_rate_hz
    }
    /// Static load, N.
    pub fn preload_n(&self) -> f64 {
        self.summary.preload_n
    }
    /// Time of the first sample (the settling time), s.
    pub fn start_time_s(&self) -> f64 {
        self.start_time_s
    }
    /// Time of sample `i`, s (the record starts after the settling time).
    pub fn time_s(&self, i: usize) -> f64 {
        self.start_time_s + i as f64 / self.summary.sample_rate_hz
    }
    /// The time of sample `i` from the start of the record, s (`i / f_s`; [`Simulation::time_s`]
    /// counts from the start of the run, settling included).
    pub fn record_time_s(&self, i: usize) -> f64 {
        i as f64 / self.summary.sample_rate_hz
    }
    /// The sample times, s.
    pub fn times_s(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        (0..self.len()).map(|i| self.time_s(i))
    }
    /// Contact force `F`, N.
    pub fn force_n(&self) -> &[f64] {
        self.channel(0)
    }
    /// Contact compression `d = x_w − x_r − r`, m.
    pub fn compression_m(&self) -> &[f64] {
        self.channel(1)
    }
    /// Wheel displacement at the contact `x_w`, m (downward).
    pub fn wheel_displacement_m(&self) -> &[f64] {
        self.channel(2)
    }
    /// Rail displacement `x_r`, m (downward).
    pub fn rail_displacement_m(&self) -> &[f64] {
        self.channel(3)
    }
    /// The excitation `r`, m.
    pub fn excitation_m(&self) -> &[f64] {
        self.channel(4)
    }
    /// Peaks, minimum and loss of contact.
    pub fn summary(&self) -> &PeakSummary {
        &self.summary
    }
    /// Largest contact force, N.
    pub fn peak_force_n(&self) -> f64 {
        self.summary.peak_force_n
    }
    /// Smallest contact force, N.
    pub fn min_force_n(&self) -> f64 {
        self.summary.min_force_n
    }
    /// Fraction of the samples with `F ≤ 0`.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.summary.contact_loss_fraction()
    }
    /// Integrator counters.
    pub fn stats(&self) -> StepStats {
        self.summary.stats
    }
    /// Samples with `F ≤ 0` (no contact for the Hertzian law).
    pub fn samples_without_contact(&self) -> u64 {
        self.summary.loss_samples
    }
    /// Every loss of contact in the record (`F ≤ 0` on consecutive samples), in time order,
    /// each with the impact that ends it: the largest force from the sample contact is regained
    /// to the next loss (or the record's end). Times as [`Simulation::time_s`]; a duration is
    /// the episode's samples over the sample rate. The count is
    /// [`PeakSummary::loss_episodes`], the durations sum to
    /// [`Simulation::samples_without_contact`] samples.
    pub fn loss_episodes(&self) -> Vec<LossEpisode> {
        let fs = self.summary.sample_rate_hz;
        let f = self.force_n();
        let mut out: Vec<LossEpisode> = Vec::new();
        let mut k = 0;
        while k < f.len() {
            if f[k] > 0.0 {
                k += 1;
                continue;
            }
            let start = k;
            while k < f.len() && f[k] <= 0.0 {
                k += 1;
            }
            let (lost, back) = (k - start, k);
            // the impact: the largest force until the next loss
            let mut end = back;
            while end < f.len() && f[end] > 0.0 {
                end += 1;
            }
            let impact = (back..end).fold(None, |best: Option<(f64, usize)>, i| match best {
                Some((p, _)) if p >= f[i] => best,
                _ => Some((f[i], i)),
            });
            out.push(LossEpisode {
                start_s: self.time_s(start),
                duration_s: lost as f64 / fs,
                impact_force_n: impact.map(|(p, _)| p),
                impact_time_s: impact.map(|(_, i)| self.time_s(i)),
            });
        }
        out
    }
    /// Which contact of its run this record is (0 for a single wheel; wheel `i` of a wheel
    /// set).
    pub fn contact(&self) -> usize {
        self.contact
    }

    /// Whether the record holds lateral channels (a vertical–lateral contact).
    pub fn is_lateral(&self) -> bool {
        self.lateral
    }
    /// Lateral creep force on the rail `F_y`, N; `None` for a vertical-only contact.
    pub fn lateral_force_n(&self) -> Option<&[f64]> {
        self.lateral.then(|| self.channel(5))
    }
    /// Lateral displacement of the wheel at the contact, m; `None` for a vertical-only contact.
    pub fn wheel_lateral_m(&self) -> Option<&[f64]> {
        self.lateral.then(|| self.channel(6))
    }
    /// Lateral displacement of the rail at the contact, m; `None` for a vertical-only contact.
    pub fn rail_lateral_m(&self) -> Option<&[f64]> {
        self.lateral.then(|| self.channel(7))
    }
    /// The largest lateral creep force in magnitude, N; `None` for a vertical-only contact.
    pub fn peak_lateral_force_n(&self) -> Option<f64> {
        self.lateral_force_n()
            .map(|fy| fy.iter().fold(0.0_f64, |a, &f| a.max(f.abs())))
    }
    /// The largest lateral force in magnitude at a sample without contact (`F ≤ 0`), N (0 by
    /// the creep law: the force vanishes with the normal load); `None` for a vertical-only
    /// contact.
    pub fn max_lateral_force_without_contact_n(&self) -> Option<f64> {
        self.lateral_force_n().map(|fy| {
            self.force_n()
                .iter()
                .zip(fy)
                .filter(|(z, _)| **z <= 0.0)
                .fold(0.0_f64, |a, (_, y)| a.max(y.abs()))
        })
    }
    /// The largest ratio `|F_y| / F` over the samples in contact: the linear creep law holds
    /// while it stays well below the friction coefficient (0 when the contact never closes);
    /// `None` for a vertical-only contact.
    pub fn max_lateral_to_normal_ratio(&self) -> Option<f64> {
        self.lateral_force_n().map(|fy| {
            self.force_n()
                .iter()
                .zip(fy)
                .filter(|(z, _)| **z > 0.0)
                .fold(0.0_f64, |a, (z, y)| a.max(y.abs() / z))
        })
    }

    /// One-third-octave spectrum of the fluctuating force `F − W`, dB re 1 N (mean square over
    /// the record).
    ///
    /// # Errors
    /// Bands above the Nyquist frequency or not resolved by the record length.
    pub fn force_band_spectrum(&self, bands: BandSet) -> Result<BandSpectrum> {
        force_spectrum(
            self.force_n(),
            self.summary.sample_rate_hz,
            self.summary.preload_n,
            bands,
        )
    }
}

fn force_spectrum(force: &[f64], fs: f64, preload: f64, bands: BandSet) -> Result<BandSpectrum> {
    force_spectrum_with(force, fs, preload, bands, &mut SpectrumScratch::default())
}

/// [`force_spectrum`] with a thread's FFT plans and buffers.
fn force_spectrum_with(
    force: &[f64],
    fs: f64,
    preload: f64,
    bands: BandSet,
    scratch: &mut SpectrumScratch,
) -> Result<BandSpectrum> {
    scratch.input.clear();
    scratch.input.extend(force.iter().map(|f| f - preload));
    scratch.band_spectrum(fs, bands, Reference::Force)
}

/// Keeps the contact force only ([`ForceHistory`]).
#[derive(Debug, Clone, Default)]
pub struct ForceRecorder {
    force: Vec<f64>,
    peaks: Peaks,
}

impl ForceRecorder {
    /// A recorder that records into `buffer`'s allocation (a sweep's previous record).
    pub(crate) fn reusing(mut buffer: Vec<f64>) -> Self {
        buffer.clear();
        Self {
            force: buffer,
            peaks: Peaks::default(),
        }
    }
}

impl Recorder for ForceRecorder {
    type Output = ForceHistory;
    fn begin(&mut self, run: &RunInfo) -> Result<()> {
        // one channel instead of five
        let n = check_recorded(run, 5 * MAX_RECORDED_SAMPLES, "recorded force samples")?;
        self.force.clear();
        self.force.reserve_exact(n);
        self.peaks = Peaks::default();
        Ok(())
    }
    #[inline]
    fn record(&mut self, s: &Sample) {
        self.force.push(s.force_n);
        self.peaks.add(s);
    }
    fn finish(self, run: &RunInfo, stats: StepStats) -> Result<ForceHistory> {
        Ok(ForceHistory {
            start_time_s: run.start_time_s,
            summary: self.peaks.summary(run, stats)?,
            force_n: self.force,
        })
    }
}

/// The contact force of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ForceHistory {
    start_time_s: f64,
    summary: PeakSummary,
    force_n: Vec<f64>,
}

impl ForceHistory {
    /// Contact force, N.
    pub fn force_n(&self) -> &[f64] {
        &self.force_n
    }
    /// Time of sample `i`, s.
    pub fn time_s(&self, i: usize) -> f64 {
        self.start_time_s + i as f64 / self.summary.sample_rate_hz
    }
    /// Peaks, minimum and loss of contact.
    pub fn summary(&self) -> &PeakSummary {
        &self.summary
    }
    /// One-third-octave spectrum of `F − W`, dB re 1 N.
    ///
    /// # Errors
    /// As [`Simulation::force_band_spectrum`].
    pub fn force_band_spectrum(&self, bands: BandSet) -> Result<BandSpectrum> {
        self.force_band_spectrum_with(bands, &mut SpectrumScratch::default())
    }

    /// [`ForceHistory::force_band_spectrum`] with a thread's FFT plans and buffers.
    pub(crate) fn force_band_spectrum_with(
        &self,
        bands: BandSet,
        scratch: &mut SpectrumScratch,
    ) -> Result<BandSpectrum> {
        force_spectrum_with(
            self.force_n(),
            self.summary.sample_rate_hz,
            self.summary.preload_n,
            bands,
            scratch,
        )
    }

    /// The force's allocation, for the next record of a sweep.
    pub(crate) fn into_force(self) -> Vec<f64> {
        self.force_n
    }
}

/// Keeps only the peak summary: O(1) memory.
#[derive(Debug, Clone, Default)]
pub struct PeakRecorder {
    peaks: Peaks,
}

impl Recorder for PeakRecorder {
    type Output = PeakSummary;
    fn begin(&mut self, run: &RunInfo) -> Result<()> {
        check_run(run)?;
        self.peaks = Peaks::default();
        Ok(())
    }
    #[inline]
    fn record(&mut self, s: &Sample) {
        self.peaks.add(s);
    }
    fn finish(self, run: &RunInfo, stats: StepStats) -> Result<PeakSummary> {
        self.peaks.summary(run, stats)
    }
}

/// Accumulates the one-third-octave spectrum of `F − W` segment by segment, with memory
/// proportional to the segment length and independent of the record length.
///
/// The record is cut into consecutive segments of `segment_samples` (the last one may be
/// shorter); each is analysed with a rectangular window like
/// [`BandSpectrum::from_signal`], and the band energies are summed and divided by the record
/// length. The total equals the record's mean square exactly (Parseval); per band the result
/// equals the analysis of the whole record when one segment spans it, and otherwise differs by
/// the leakage between segments (for a stationary broadband force, a fraction of a dB in bands
/// with a few lines, less with many). Each segment must resolve every band: its length must be at
/// least `1 / bandwidth` of the lowest band.
///
/// ```
/// use wheelrail::solver::{BandRecorder, InteractionSolver, RunSettings};
/// use wheelrail::excitation::Sinusoid;
/// use wheelrail::integrate::Rk4;
/// use wheelrail::spectrum::BandSet;
/// use wheelrail::{presets, wheel::RigidWheel};
/// let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
/// let settings = RunSettings::builder().preload_n(100e3).sample_rate_hz(20_480.0).duration_s(2.0).build()?;
/// let rec = BandRecorder::new(BandSet::new(500.0, 1000.0)?, 8192)?;
/// let out = solver.run_recorded(&Sinusoid::new(1e-6, 800.0)?, &settings, rec)?;
/// let levels = out.spectrum().levels_db(); // 500, 630, 800, 1000 Hz
/// assert!(levels[2] > levels[0] + 20.0 && levels[2] > levels[3] + 20.0); // 800 Hz carries it
/// // the same run fully recorded and analysed at once: the tone falls on a line of every
/// // 8192-sample segment, so the bands agree
/// let full = solver.run(&Sinusoid::new(1e-6, 800.0)?, &settings)?.force_band_spectrum(BandSet::new(500.0, 1000.0)?)?;
/// assert!((full.levels_db()[2] - levels[2]).abs() < 0.01);
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Clone)]
pub struct BandRecorder {
    bands: BandSet,
    segment: usize,
    buffer: Vec<f64>,
    scratch: Vec<Complex64>,
    spectrum: Vec<Complex64>,
    fft: Option<Arc<dyn RealToComplex<f64>>>,
    energy: Vec<f64>,
    preload: f64,
    fs: f64,
    peaks: Peaks,
}

impl std::fmt::Debug for BandRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BandRecorder")
            .field("bands", &self.bands)
            .field("segment", &self.segment)
            .finish_non_exhaustive()
    }
}

impl BandRecorder {
    /// A recorder of the spectrum in `bands` with segments of `segment_samples`.
    ///
    /// # Errors
    /// A segment of fewer than 16 or more than [`MAX_FFT_SAMPLES`](crate::limits::MAX_FFT_SAMPLES)
    /// samples ([`MAX_FFT_SAMPLES_OTHER`](crate::limits::MAX_FFT_SAMPLES_OTHER) for a length with a
    /// prime factor above 7).
    pub fn new(bands: BandSet, segment_samples: usize) -> Result<Self> {
        if segment_samples < 16 {
            return Err(Error::param(
                "segment_samples",
                segment_samples as f64,
                "must be at least 16",
            ));
        }
        crate::limits::check_fft_len("segment_samples", segment_samples)?;
        Ok(Self {
            bands,
            segment: segment_samples,
            buffer: Vec::new(),
            scratch: Vec::new(),
            spectrum: Vec::new(),
            fft: None,
            energy: vec![0.0; bands.len()],
            preload: 0.0,
            fs: 0.0,
            peaks: Peaks::default(),
        })
    }

    /// Adds the band energies (mean square × length) of the buffered segment.
    fn flush(&mut self, fft: &Arc<dyn RealToComplex<f64>>) {
        let n = self.buffer.len();
        if n == 0 {
            return;
        }
        // the transform overwrites its input; the buffer is refilled afterwards
        if fft
            .process_with_scratch(&mut self.buffer, &mut self.spectrum, &mut self.scratch)
            .is_err()
        {
            return;
        }
        let df = self.fs / n as f64;
        let last = self.spectrum.len() - 1;
        for (k, x) in self.spectrum.iter().enumerate().skip(1) {
            let i = band_index_of(k as f64 * df);
            if let Some(pos) = (i >= self.bands.first_index() && i <= self.bands.last_index())
                .then(|| (i - self.bands.first_index()) as usize)
            {
                let single = n.is_multiple_of(2) && k == last;
                let factor = if single { 1.0 } else { 2.0 };
                // mean square over the segment × its length
                self.energy[pos] += factor * x.norm_sqr() / n as f64;
            }
        }
        self.buffer.clear();
    }
}

impl Recorder for BandRecorder {
    type Output = BandSummary;

    fn begin(&mut self, run: &RunInfo) -> Result<()> {
        check_run(run)?;
        let seg = self.segment.min(run.recorded_samples.max(1) as usize);
        check_bands_resolved(seg, run.sample_rate_hz, self.bands)?;
        self.segment = seg;
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(seg);
        self.buffer = Vec::with_capacity(seg);
        self.scratch = fft.make_scratch_vec();
        self.spectrum = fft.make_output_vec();
        self.fft = Some(fft);
        self.energy.iter_mut().for_each(|e| *e = 0.0);
        self.preload = run.preload_n;
        self.fs = run.sample_rate_hz;
        self.peaks = Peaks::default();
        Ok(())
    }

    #[inline]
    fn record(&mut self, s: &Sample) {
        self.buffer.push(s.force_n - self.preload);
        self.peaks.add(s);
        if self.buffer.len() == self.segment {
            if let Some(fft) = self.fft.clone() {
                self.flush(&fft);
            }
        }
    }

    fn finish(mut self, run: &RunInfo, stats: StepStats) -> Result<BandSummary> {
        let rest = self.buffer.len();
        if rest > 0 {
            // the last, shorter segment: its own transform (the only allocation after `begin`)
            check_bands_resolved(rest, self.fs, self.bands).map_err(|e| {
                Error::input(
                    "duration_s",
                    format!("the last segment ({rest} samples) is too short for the bands: {e}; choose a record length that is a multiple of the segment"),
                )
            })?;
            crate::limits::check_fft_len("duration_s", rest).map_err(|e| {
                Error::input(
                    "duration_s",
                    format!("the last segment ({rest} samples) is too long for a fast transform: {e}; choose a record length that is a multiple of the segment"),
                )
            })?;
            let fft = RealFftPlanner::<f64>::new().plan_fft_forward(rest);
            self.scratch = fft.make_scratch_vec();
            self.spectrum = fft.make_output_vec();
            self.flush(&fft);
        }
        let n = self.peaks.n.max(1) as f64;
        let ms = self.energy.iter().map(|e| e / n).collect();
        Ok(BandSummary {
            spectrum: BandSpectrum::from_mean_squares(self.bands, ms, Reference::Force)?,
            peaks: self.peaks.summary(run, stats)?,
        })
    }
}

/// The streaming band spectrum of `F − W` (dB re 1 N) and the peak summary of a run.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BandSummary {
    spectrum: BandSpectrum,
    peaks: PeakSummary,
}

impl BandSummary {
    /// The force spectrum.
    pub fn spectrum(&self) -> &BandSpectrum {
        &self.spectrum
    }
    /// Peaks, minimum and loss of contact.
    pub fn summary(&self) -> &PeakSummary {
        &self.peaks
    }
}
