//! Ensembles: one scenario over independent roughness realisations, the statistics of their
//! band levels.

use super::*;

/// What one realisation of an ensemble keeps: its summary, its total sound power spectrum,
/// eq. 3's force spectrum in band form and on the synthesis' lines.
type Realisation = (
    Summary,
    Option<BandSpectrum>,
    Option<BandSpectrum>,
    Option<BandSpectrum>,
);

/// The outcome of [`Scenario::run_ensemble`]: one [`Summary`] per seed, and the statistics of
/// the force (and sound power) band levels over the seeds ([`EnsembleBands`]: the mean
/// mean-square, the spread of one record's level, the Student-t interval of the expected level
/// from the spread alone), beside eq. 3 when `outputs.linear` asks for it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnsembleOutput {
    seeds: Vec<u64>,
    #[serde(skip)]
    summaries: Vec<Summary>,
    force: EnsembleBands,
    #[serde(skip_serializing_if = "Option::is_none")]
    eq3_force_spectrum: Option<BandSpectrum>,
    #[serde(skip_serializing_if = "Option::is_none")]
    expected_force_spectrum: Option<BandSpectrum>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sound_power: Option<EnsembleBands>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lwa: Option<LevelInterval>,
    diagnostics: Vec<Diagnostic>,
}

impl EnsembleOutput {
    /// The seeds, in the order of the realisations.
    pub fn seeds(&self) -> &[u64] {
        &self.seeds
    }
    /// Each realisation's summary, in the order of the seeds.
    pub fn summaries(&self) -> &[Summary] {
        &self.summaries
    }
    /// The statistics of the force band levels (`F − W`, dB re 1 N).
    pub fn force(&self) -> &EnsembleBands {
        &self.force
    }
    /// Eq. 3's force spectrum (the expectation; the same for every seed), with
    /// `outputs.linear`.
    pub fn eq3_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.eq3_force_spectrum.as_ref()
    }
    /// Eq. 3 on the lines of the roughness synthesis: the expectation of every realisation's
    /// record ([`ScenarioOutput::expected_force_spectrum`]), with `outputs.linear`.
    pub fn expected_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.expected_force_spectrum.as_ref()
    }
    /// Ensemble mean minus its expectation (eq. 3 on the synthesis' lines) per band, with the
    /// ensemble's interval of the true difference and whether it excludes 0 dB (with
    /// `outputs.linear`; `None` for a band empty in either). A significant difference is the
    /// non-linearity (or the time-domain model's discretisation), not scatter.
    pub fn versus_eq3(&self) -> Option<Vec<Option<BandDifference>>> {
        let eq3 = self.expected_force_spectrum.as_ref()?;
        let iv = self.force.intervals();
        let mean = self.force.mean();
        Some(
            mean.bands()
                .bands()
                .enumerate()
                .map(|(i, b)| {
                    let (m, e) = (mean.mean_squares()[i], eq3.mean_squares()[i]);
                    (m > 0.0 && e > 0.0).then(|| {
                        let d = 10.0 * (m.log10() - e.log10());
                        BandDifference::of(b, d, iv.low_offset_db()[i], iv.high_offset_db()[i])
                    })
                })
                .collect(),
        )
    }
    /// The statistics of the total sound power band levels (dB re 1 pW), with `outputs.sound`.
    pub fn sound_power(&self) -> Option<&EnsembleBands> {
        self.sound_power.as_ref()
    }
    /// The A-weighted level of the ensemble's mean sound power, dB(A) re 1 pW, with
    /// `outputs.sound` (and not silence).
    pub fn mean_lwa_db(&self) -> Option<f64> {
        self.lwa.map(|l| l.level_db)
    }
    /// The level of the mean A-weighted sound power over the seeds (each seed's L_WA as a
    /// power) with the Student-t interval of its expectation from their spread, with
    /// `outputs.sound` (`None` when a seed is silent).
    pub fn lwa(&self) -> Option<&LevelInterval> {
        self.lwa.as_ref()
    }
    /// The warnings of the first realisation (those of the scenario; every realisation's own
    /// are in its summary).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

impl Scenario {
    /// The same scenario run as an ensemble of `seeds` realisations ([`EnsembleConfig`]).
    ///
    /// # Errors
    /// As [`Scenario::new`] with `ensemble` set: fewer than 2 seeds, an excitation without a
    /// seed, a wheel set or a lateral coupling.
    pub fn with_ensemble(&self, seeds: usize) -> Result<Self> {
        let mut s = self.s.clone();
        s.ensemble = Some(EnsembleConfig { seeds });
        Ok(Scenario::new(s)?.with_base_dir(self.base.clone()))
    }

    /// Runs the scenario's [`ensemble`](ScenarioSpec::ensemble): seeds `s, s + 1, …` of its
    /// roughness, on a rayon pool with the `parallel` feature (serially otherwise), the track
    /// built (fitted) once; the result equals a serial run's bit for bit.
    ///
    /// ```
    /// use wheelrail::scenario::Scenario;
    /// let json = r#"{
    ///   "wheel": { "rigid": { "mass_kg": 600.0 } },
    ///   "track": "standard_fit",
    ///   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
    ///   "excitation": { "paper_roughness": { "case": "moderate", "seed": 1, "amplitudes": "gaussian" } },
    ///   "settings": { "preload_n": 100000.0, "sample_rate_hz": 16384.0, "duration_s": 0.25, "settle_s": 0.1 },
    ///   "speed_m_per_s": 27.8,
    ///   "bands": { "low_hz": 100.0, "high_hz": 2000.0 },
    ///   "ensemble": { "seeds": 8 }
    /// }"#;
    /// let out = Scenario::from_json(json)?.run_ensemble()?;
    /// assert_eq!(out.seeds(), &[1, 2, 3, 4, 5, 6, 7, 8]);
    /// let iv = out.force().intervals();
    /// // eight records pin the expected level down better than one record's scatter
    /// let one = out.force().level_std_db()[5].unwrap();
    /// assert!(iv.high_db()[5] - iv.low_db()[5] < 2.0 * 1.645 * one);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A scenario without `ensemble`; as [`Scenario::run`] for any seed (the lowest failing
    /// seed's error, naming it); [`Error::Cancelled`].
    pub fn run_ensemble(&self) -> Result<EnsembleOutput> {
        self.run_ensemble_observed(&Quiet)
    }

    /// As [`Scenario::run_ensemble`], reporting each finished realisation to `observer`, which
    /// may stop the ensemble.
    ///
    /// # Errors
    /// As [`Scenario::run_ensemble`].
    pub fn run_ensemble_observed<S: SweepObserver + ?Sized>(
        &self,
        observer: &S,
    ) -> Result<EnsembleOutput> {
        let seeds = self.ensemble_seeds()?;
        let shared = self.shared_track(&mut PollSweep(observer));
        let runs = crate::study::sweep_points(
            seeds.len(),
            observer,
            || (),
            |(), i| self.realisation(seeds[i], &mut PollSweep(observer), shared.as_ref()),
        )?;
        self.ensemble_output(seeds, runs)
    }

    /// [`Scenario::run_ensemble`] one seed after another, each reporting to `observer` (as
    /// [`Scenario::run_any_observed`] runs it): the same result bit for bit.
    pub(super) fn run_ensemble_serial<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
    ) -> Result<EnsembleOutput> {
        let shared = self.shared_track(observer);
        self.run_ensemble_on(observer, shared.as_ref())
    }

    /// The ensemble one seed after another on `shared`, a track built for this scenario (or
    /// none, for a moving-load rail): a sweep's point.
    pub(super) fn run_ensemble_on<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        shared: Option<&Result<(AnyTrack, Option<FitReport>)>>,
    ) -> Result<EnsembleOutput> {
        let seeds = self.ensemble_seeds()?;
        let runs = seeds
            .iter()
            .map(|&seed| self.realisation(seed, observer, shared))
            .collect::<Result<Vec<_>>>()?;
        self.ensemble_output(seeds, runs)
    }

    /// The ensemble's seeds.
    fn ensemble_seeds(&self) -> Result<Vec<u64>> {
        let Some(e) = self.s.ensemble else {
            return Err(Error::input(
                "ensemble",
                "is not set: give the scenario `\"ensemble\": {\"seeds\": N}` or use Scenario::with_ensemble",
            ));
        };
        let mut s = self.s.excitation.clone();
        let first = *s
            .seed_mut()
            .ok_or_else(|| Error::input("ensemble", "needs a synthesised roughness excitation"))?;
        Ok((0..e.seeds as u64).map(|i| first.wrapping_add(i)).collect())
    }

    /// The track every realisation shares (built and fitted once), unless it is a moving-load
    /// rail (built by each run at its speed).
    fn shared_track<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
    ) -> Option<Result<(AnyTrack, Option<FitReport>)>> {
        match &self.s.track {
            TrackConfig::MovingLoadRail(_) => None,
            t => Some(t.build_with_report_observed(observer)),
        }
    }

    /// One realisation: the scenario at `seed`, its summary and total sound power.
    fn realisation<O: Observer + ?Sized>(
        &self,
        seed: u64,
        observer: &mut O,
        shared: Option<&Result<(AnyTrack, Option<FitReport>)>>,
    ) -> Result<Realisation> {
        let mut s = self.s.clone();
        s.ensemble = None;
        let first = s.excitation.seed_mut().map(|x| std::mem::replace(x, seed));
        // eq. 3 does not depend on the seed: the first realisation computes it, the others do
        // not; no realisation keeps a linearised run, so none makes one (a summary depends on
        // neither)
        s.outputs.linearised_run = false;
        if first != Some(seed) {
            s.outputs.linear = false;
        }
        let sc = Scenario {
            s,
            base: self.base.clone(),
        };
        let o = sc
            .run_on_shared(observer, shared)
            .map_err(|e| e.within(&format!("ensemble.seed_{seed}")))?;
        let sound = o.sound().map(|p| p.total().clone());
        let ScenarioOutput {
            summary,
            linear_force_spectrum,
            expected_force_spectrum,
            ..
        } = o;
        Ok((
            summary,
            sound,
            linear_force_spectrum,
            expected_force_spectrum,
        ))
    }

    /// The statistics of the realisations.
    fn ensemble_output(&self, seeds: Vec<u64>, runs: Vec<Realisation>) -> Result<EnsembleOutput> {
        let c = self.s.outputs.confidence;
        let forces: Vec<BandSpectrum> = runs.iter().map(|r| r.0.force_spectrum.clone()).collect();
        let force = EnsembleBands::new(&forces, c)?;
        let sounds: Option<Vec<BandSpectrum>> = runs.iter().map(|r| r.1.clone()).collect();
        let sound_power = sounds.map(|p| EnsembleBands::new(&p, c)).transpose()?;
        let lwa_powers: Option<Vec<f64>> = runs
            .iter()
            .map(|r| r.0.lwa_db.map(|l| 10f64.powf(l / 10.0)))
            .collect();
        let lwa = lwa_powers
            .map(|p| LevelInterval::of_mean(&p, 1.0, c))
            .transpose()?;
        // eq. 3 comes from the roughness table, the same for every seed
        let eq3_force_spectrum = runs.first().and_then(|r| r.2.clone());
        let expected_force_spectrum = runs.first().and_then(|r| r.3.clone());
        let diagnostics = runs
            .first()
            .map(|r| r.0.diagnostics.clone())
            .unwrap_or_default();
        Ok(EnsembleOutput {
            seeds,
            summaries: runs.into_iter().map(|r| r.0).collect(),
            force,
            eq3_force_spectrum,
            expected_force_spectrum,
            sound_power,
            lwa,
            diagnostics,
        })
    }
}
