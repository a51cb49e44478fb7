//! Running a scenario: the single-wheel, wheel-set and lateral paths and the sound they share.

use super::*;

/// What a single-wheel run's linear model gives, those outputs asked for.
struct LinearOutputs {
    force_spectrum: Option<BandSpectrum>,
    /// Eq. 3 on the synthesis' lines (a synthesised roughness): the record's expectation.
    expected_force_spectrum: Option<BandSpectrum>,
    equivalent_roughness: Option<BandSpectrum>,
    advice: Option<Advice>,
    sound: Option<SoundPower>,
}

impl Scenario {
    /// Builds the models and runs the scenario.
    ///
    /// # Errors
    /// Any invalid parameter (named), or a failing run.
    pub fn run(&self) -> Result<ScenarioOutput> {
        self.run_observed(&mut Quiet)
    }

    /// As [`Scenario::run`], reporting the fit (if any) and the run to `observer`, which may
    /// cancel.
    ///
    /// # Errors
    /// As [`Scenario::run`]; [`Error::Cancelled`].
    pub fn run_observed<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<ScenarioOutput> {
        self.run_on_track(observer, None)
    }

    /// [`Scenario::run_observed`], on `track` (the track this scenario's config builds) if
    /// given: a sweep's points share one fit.
    pub(super) fn run_on_track<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        track: Option<&(AnyTrack, Option<FitReport>)>,
    ) -> Result<ScenarioOutput> {
        if self.s.wheels.is_some() {
            return Err(Error::input(
                "wheels",
                "a scenario with several wheels runs with Scenario::run_wheel_set",
            ));
        }
        if self.s.lateral.is_some() {
            return Err(Error::input(
                "lateral",
                "a scenario with lateral coupling runs with Scenario::run_lateral",
            ));
        }
        match &self.s.track {
            TrackConfig::MovingLoadRail(b) => {
                let rail = moving_load_rail(b, self.s.speed_m_per_s)?;
                self.run_on(&rail, None, observer)
            }
            t => match track {
                Some((track, report)) => self.run_on(track, report.clone(), observer),
                None => {
                    let (track, report) = t.build_with_report_observed(observer)?;
                    self.run_on(&track, report, observer)
                }
            },
        }
    }

    /// The single-wheel run on a built track.
    pub(super) fn run_on<T: TrackModel, O: Observer + ?Sized>(
        &self,
        track: &T,
        report: Option<FitReport>,
        observer: &mut O,
    ) -> Result<ScenarioOutput> {
        let s = &self.s;
        let (w, fs, bands) = (s.settings.preload_n(), s.settings.sample_rate_hz(), s.bands);
        let mut built = self.build()?;
        let contact = self.contact_law()?;
        let solver = InteractionSolver::new(&s.wheel, track, &contact, &s.integrator);
        let simulation = solver.run_with(
            &built.excitation,
            &s.settings,
            FullRecorder::default(),
            observer,
        )?;
        // one transform of the force record serves its band spectrum and the sound
        let lines = crate::hybrid::ForceLines::of(simulation.force_n(), fs, w, bands)?;
        let mut diagnostics = std::mem::take(&mut built.diagnostics);
        if s.excitation.is_impact() {
            diagnostics.extend(diagnostics::sampled_peak(simulation.force_n(), fs, w));
            diagnostics.extend(diagnostics::undecayed_end(simulation.force_n(), fs, w));
        }
        let linear = self.linear_outputs(track, &contact, &built, &simulation, &lines)?;
        let sound = linear.sound;
        if let Some(spec) = &s.outputs.sound {
            diagnostics.extend(self.filter_diagnostic(spec.filter));
        }
        let force_interval = self.force_interval(&lines.spectrum, simulation.len())?;
        let linearised_force_spectrum = match (&linear.force_spectrum, s.linearise_contact) {
            (Some(_), true) => Some(lines.spectrum.clone()),
            (Some(_), false) if s.outputs.linearised_run => {
                Some(self.linearised_run(track, &built, observer)?)
            }
            _ => None,
        };
        let comparison = linear.force_spectrum.as_ref().map(|eq3| {
            comparison(
                s.outputs.confidence,
                &lines.spectrum,
                linearised_force_spectrum.as_ref(),
                eq3,
                linear.expected_force_spectrum.as_ref(),
                force_interval.as_ref(),
            )
        });
        let summary = self.summary(
            &simulation,
            lines.spectrum,
            force_interval,
            sound.as_ref(),
            diagnostics,
        )?;
        Ok(ScenarioOutput {
            simulation,
            summary,
            linear_force_spectrum: linear.force_spectrum,
            expected_force_spectrum: linear.expected_force_spectrum,
            linearised_force_spectrum,
            comparison,
            equivalent_roughness_wavelength: match &linear.equivalent_roughness {
                Some(r) if r.mean_squares().iter().any(|m| *m > 0.0) => Some(
                    RoughnessSpectrum::from_frequency_bands(r, s.speed_m_per_s)
                        .map_err(|e| e.within("outputs.equivalent_roughness"))?,
                ),
                _ => None,
            },
            equivalent_roughness: linear.equivalent_roughness,
            advice: linear.advice,
            fit_report: if s.outputs.fit_report { report } else { None },
            sound,
        })
    }

    /// The summary of a single-wheel run.
    fn summary(
        &self,
        simulation: &Simulation,
        force_spectrum: BandSpectrum,
        force_interval: Option<BandIntervals>,
        sound: Option<&SoundPower>,
        diagnostics: Vec<Diagnostic>,
    ) -> Result<Summary> {
        let record_s = simulation.len() as f64 / self.s.settings.sample_rate_hz();
        Ok(Summary {
            peak_force_n: simulation.peak_force_n(),
            min_force_n: simulation.min_force_n(),
            contact_loss_fraction: simulation.contact_loss_fraction(),
            force_interval,
            force_spectrum,
            // silence (−∞) is no level: the summary and the sweep rows stay finite
            lwa_db: sound.map(SoundPower::lwa_db).filter(|l| l.is_finite()),
            // silence has no energy level, as it has no L_WA
            sound_energy_a_db: sound
                .filter(|p| p.lwa_db().is_finite())
                .map(|p| p.energy_level_a_db(record_s))
                .transpose()?,
            lwa_interval: self.lwa_interval(sound, simulation.len())?,
            contact_filter: self.s.outputs.sound.as_ref().map(|p| p.filter),
            record_s,
            diagnostics,
        })
    }

    /// The force spectrum of the run with the contact linearised at the preload on the same
    /// excitation: the non-linearity's effect without the record's scatter.
    fn linearised_run<T: TrackModel, O: Observer + ?Sized>(
        &self,
        track: &T,
        built: &Built,
        observer: &mut O,
    ) -> Result<BandSpectrum> {
        let s = &self.s;
        let (w, fs) = (s.settings.preload_n(), s.settings.sample_rate_hz());
        let tangent = AnyContact::Linear(s.contact.linearised(w)?);
        let solver = InteractionSolver::new(&s.wheel, track, &tangent, &s.integrator);
        let run = solver.run_with(
            &built.excitation,
            &s.settings,
            FullRecorder::default(),
            observer,
        )?;
        Ok(crate::hybrid::ForceLines::of(run.force_n(), fs, w, s.bands)?.spectrum)
    }

    /// Eq. 3 for the recorded window of the scenario's roughness synthesis `h` (`n` samples):
    /// the record's expected force spectrum on the scenario's bands, the leakage into them
    /// taken from three bands either side, as far as the synthesis filled them
    /// ([`Synthesis::bands`]).
    fn expected_force(
        &self,
        c: &LinearCoupling,
        spectrum: &RoughnessSpectrum,
        h: &crate::roughness::RoughnessHistory,
        n: usize,
    ) -> Result<BandSpectrum> {
        let (fs, v, bands) = (
            self.s.settings.sample_rate_hz(),
            self.s.speed_m_per_s,
            self.s.bands,
        );
        let ns = h.samples().len();
        // the bands the synthesis filled, as it chose them
        let synthesised = Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(fs)
            .samples(ns)
            .build()?
            .bands()?;
        let wide = BandSet::from_indices(
            (bands.first_index() - 3)
                .max(synthesised.first_index())
                .min(bands.first_index()),
            (bands.last_index() + 3)
                .min(synthesised.last_index())
                .max(bands.last_index()),
        )?;
        let r_wide = spectrum.to_frequency_bands(v, wide)?;
        let expected = c.force_spectrum_of_record(&r_wide, ns, n.min(ns), fs)?;
        let skip = (bands.first_index() - wide.first_index()) as usize;
        BandSpectrum::from_mean_squares(
            bands,
            expected.mean_squares()[skip..skip + bands.len()].to_vec(),
            Reference::Force,
        )
    }

    /// The interval of a force spectrum of a record of `n` samples, for a synthesised
    /// roughness (a random record).
    pub(super) fn force_interval(
        &self,
        spectrum: &BandSpectrum,
        n: usize,
    ) -> Result<Option<BandIntervals>> {
        if !self.s.excitation.is_spectrum() {
            return Ok(None);
        }
        let fs = self.s.settings.sample_rate_hz();
        let e = BandEstimate::of_record(spectrum.clone(), n, fs)?;
        e.interval(self.s.outputs.confidence).map(Some)
    }

    /// The interval of the L_WA of a random record of `n` samples: the sound power's bands
    /// carry the force bands' degrees of freedom.
    fn lwa_interval(&self, sound: Option<&SoundPower>, n: usize) -> Result<Option<LevelInterval>> {
        let Some(p) = sound.filter(|_| self.s.excitation.is_spectrum()) else {
            return Ok(None);
        };
        let fs = self.s.settings.sample_rate_hz();
        let dof = crate::spectrum::band_degrees_of_freedom(n, fs, p.total().bands())?;
        BandEstimate::new(p.total().clone(), dof)?.a_weighted_interval(self.s.outputs.confidence)
    }

    /// The warning the scenario's contact filter calls for: none on a user's random roughness
    /// or measured profile (the paper's cases are filtered already), a frequency-domain one on
    /// a flat or a joint.
    fn filter_diagnostic(&self, filter: FilterConfig) -> Option<Diagnostic> {
        let none = matches!(filter, FilterConfig::None);
        match &self.s.excitation {
            ExcitationConfig::Roughness { .. }
            | ExcitationConfig::RoughnessCsv { .. }
            | ExcitationConfig::MeasuredProfile { .. }
                if none =>
            {
                let v = self.s.speed_m_per_s;
                Some(Diagnostic::NoContactFilter {
                    speed_m_per_s: v,
                    from_hz: v / 0.01,
                })
            }
            ExcitationConfig::Flat { .. }
            | ExcitationConfig::MeasuredFlat { .. }
            | ExcitationConfig::Joint { .. }
                if !none =>
            {
                Some(Diagnostic::FrequencyFilterOnImpact)
            }
            _ => None,
        }
    }

    /// The contact law of the run: the scenario's, or its tangent at the preload when the
    /// scenario asks for the linearised contact.
    fn contact_law(&self) -> Result<AnyContact> {
        let s = &self.s;
        Ok(if s.linearise_contact {
            AnyContact::Linear(s.contact.linearised(s.settings.preload_n())?)
        } else {
            s.contact.clone()
        })
    }

    /// The summary of each wheel of a wheel-set run (peak and minimum force, contact-loss
    /// fraction, force bands; a warning for a peak between samples).
    fn wheel_summaries(&self, run: &Run<Simulation>) -> Result<Vec<Summary>> {
        let s = &self.s;
        let (w, fs, bands) = (s.settings.preload_n(), s.settings.sample_rate_hz(), s.bands);
        let mut summaries = Vec::with_capacity(run.contact_count());
        for wheel in run {
            let force = wheel.force_n();
            let lines = crate::hybrid::ForceLines::of(force, fs, w, bands)?;
            let mut diagnostics = Vec::new();
            if s.excitation.is_impact() {
                diagnostics.extend(diagnostics::sampled_peak(force, fs, w));
            }
            summaries.push(Summary {
                peak_force_n: wheel.peak_force_n(),
                min_force_n: wheel.min_force_n(),
                contact_loss_fraction: wheel.contact_loss_fraction(),
                force_interval: self.force_interval(&lines.spectrum, force.len())?,
                force_spectrum: lines.spectrum,
                lwa_db: None,
                sound_energy_a_db: None,
                lwa_interval: None,
                contact_filter: None,
                record_s: wheel.len() as f64 / fs,
                diagnostics,
            });
        }
        Ok(summaries)
    }

    /// The outputs of a single-wheel run that its linear model gives (eq. 3's force spectrum,
    /// the equivalent roughness, the advice, the sound), those asked for.
    fn linear_outputs<T: TrackModel>(
        &self,
        track: &T,
        contact: &AnyContact,
        built: &Built,
        simulation: &Simulation,
        lines: &crate::hybrid::ForceLines,
    ) -> Result<LinearOutputs> {
        let s = &self.s;
        let (w, fs, v, bands) = (
            s.settings.preload_n(),
            s.settings.sample_rate_hz(),
            s.speed_m_per_s,
            s.bands,
        );
        let o = &s.outputs;
        let coupling = if o.linear || o.equivalent_roughness || o.sound.is_some() {
            Some(LinearCoupling::from_contact(&s.wheel, track, contact, w)?)
        } else {
            None
        };
        let (force_spectrum, expected_force_spectrum) = match (&coupling, o.linear) {
            (Some(c), true) => match (&built.spectrum, &built.excitation) {
                (Some(sp), AnyExcitation::History(h)) => {
                    let r = sp.to_frequency_bands(v, bands)?;
                    let expected = self.expected_force(c, sp, h, simulation.len())?;
                    (Some(c.force_spectrum(&r)?), Some(expected))
                }
                _ => {
                    let r = BandSpectrum::from_signal(
                        simulation.excitation_m(),
                        fs,
                        bands,
                        Reference::Displacement,
                    )?;
                    (Some(c.force_spectrum(&r)?), None)
                }
            },
            _ => (None, None),
        };
        let equivalent_roughness = match (&coupling, o.equivalent_roughness) {
            (Some(c), true) => Some(crate::hybrid::equivalent_roughness(&lines.spectrum, c)?),
            _ => None,
        };
        let advice = match (&built.spectrum, o.advice) {
            (Some(sp), true) => Some(
                Advisor::new(&s.wheel, track, contact.clone())
                    .bands(bands)
                    .advise(sp, v, w)?,
            ),
            _ => None,
        };
        let sound = match (&coupling, &o.sound) {
            (Some(c), Some(spec)) => Some(self.sound(spec, lines, c, contact)?),
            _ => None,
        };
        Ok(LinearOutputs {
            force_spectrum,
            expected_force_spectrum,
            equivalent_roughness,
            advice,
            sound,
        })
    }

    /// Runs a scenario with several [`wheels`](ScenarioSpec::wheels) on its moving-load rail
    /// ([`WheelSetSolver`]), each wheel meeting the excitation at its own time (see
    /// [`WheelsConfig`]); the summary per wheel as [`Scenario::run`]'s (peak and minimum force,
    /// contact-loss fraction, force band spectrum; a warning for a peak between samples).
    ///
    /// ```
    /// use wheelrail::scenario::Scenario;
    /// let json = r#"{
    ///   "wheel": { "rigid": { "mass_kg": 600.0 } },
    ///   "track": { "moving_load_rail": { "bays": 40, "max_frequency_hz": 1500.0 } },
    ///   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
    ///   "excitation": "smooth",
    ///   "settings": { "preload_n": 100000.0, "duration_s": 0.1, "sample_rate_hz": 5120.0 },
    ///   "speed_m_per_s": 20.0,
    ///   "bands": { "low_hz": 100.0, "high_hz": 1000.0 },
    ///   "wheels": { "offsets_m": [0.0, -2.5] }
    /// }"#;
    /// let out = Scenario::from_json(json)?.run_wheel_set()?;
    /// assert_eq!(out.wheels(), 2);
    /// // on a smooth rail each wheel's force varies only as it passes the sleepers
    /// for w in out.summaries() {
    ///     assert!(w.min_force_n() > 90e3 && w.peak_force_n() < 110e3);
    /// }
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A scenario without `wheels` (run it with [`Scenario::run`]); as [`Scenario::run`];
    /// [`WheelSetSolver::run`]'s errors.
    pub fn run_wheel_set(&self) -> Result<WheelSetOutput> {
        self.run_wheel_set_observed(&mut Quiet)
    }

    /// As [`Scenario::run_wheel_set`], reporting the run to `observer`, which may cancel it
    /// ([`WheelSetSolver::run_observed`]).
    ///
    /// # Errors
    /// As [`Scenario::run_wheel_set`]; [`Error::Cancelled`].
    pub fn run_wheel_set_observed<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
    ) -> Result<WheelSetOutput> {
        let s = &self.s;
        let (wheels, b) = match (&s.wheels, &s.track) {
            (Some(w), TrackConfig::MovingLoadRail(b)) => (w, b),
            _ => {
                return Err(Error::input(
                    "wheels",
                    "the scenario has no `wheels` (on a moving_load_rail track): run it with Scenario::run",
                ))
            }
        };
        let v = s.speed_m_per_s;
        let rail = moving_load_rail(b, v)?;
        let offsets = wheels.offsets_m.clone();
        // the offsets are validated and listed from the leading wheel back
        let (lead, last) = (offsets[0], offsets[offsets.len() - 1]);
        let window = Window {
            before_s: (-last).max(0.0) / v,
            after_s: lead.max(0.0) / v,
        };
        let built = self.build_in(window)?;
        let contact = self.contact_law()?;
        let shifted: Vec<Shifted> = offsets
            .iter()
            .map(|o| Shifted {
                inner: &built.excitation,
                shift_s: built.origin_s + o / v,
            })
            .collect();
        let leading_only = wheels.excited == ExcitedWheels::Leading;
        let excitations: Vec<&dyn Excitation> = shifted
            .iter()
            .enumerate()
            .map(|(i, e)| {
                if leading_only && i > 0 {
                    &crate::excitation::Smooth as &dyn Excitation
                } else {
                    e as &dyn Excitation
                }
            })
            .collect();
        let solver = WheelSetSolver::new(&s.wheel, rail, &contact, s.integrator, offsets.clone())
            .map_err(|e| e.within("wheels"))?;
        let run = solver.run_observed(&excitations, &s.settings, observer)?;
        let summaries = self.wheel_summaries(&run)?;
        Ok(WheelSetOutput {
            run,
            summary: WheelSetSummary {
                offsets_m: offsets,
                wheels: summaries,
                diagnostics: built.diagnostics,
            },
        })
    }

    /// Runs a scenario with [`lateral`](ScenarioSpec::lateral) coupling ([`LateralSolver`]):
    /// the scenario's rational track fit is the rail's vertical receptance, the lateral bending
    /// and roll receptances of [`LateralTrack::standard`] are fitted here (order 6 and the
    /// default options, about half a second), the contact offset and height are the
    /// [`LateralConfig`]'s. The summary gives the vertical force as [`Scenario::run`]'s does and
    /// the lateral creep force beside it.
    ///
    /// ```
    /// use wheelrail::scenario::Scenario;
    /// let json = r#"{
    ///   "wheel": { "rigid": { "mass_kg": 600.0 } },
    ///   "track": "standard_fit",
    ///   "contact": { "hertz": { "geometry": { "wheel_rolling_radius_m": 0.46, "rail_transverse_radius_m": 0.30 } } },
    ///   "excitation": { "sinusoid": { "amplitude_m": 5e-6, "frequency_hz": 500.0 } },
    ///   "settings": { "preload_n": 100000.0, "duration_s": 0.02, "sample_rate_hz": 51200.0 },
    ///   "speed_m_per_s": 27.8,
    ///   "bands": { "low_hz": 200.0, "high_hz": 2000.0 },
    ///   "lateral": { "contact_offset_m": 0.01 }
    /// }"#;
    /// let s = Scenario::from_json(json)?;
    /// assert!(s.run().is_err()); // the vertical-only run refuses it
    /// let out = s.run_lateral()?;
    /// assert!(out.summary().peak_vertical_force_n() > 100e3);
    /// assert!(out.summary().peak_lateral_force_n() > 0.0);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A scenario without `lateral` (run it with [`Scenario::run`]); a fit that fails (named
    /// `track.fit`, `lateral.lateral_fit`, `lateral.roll_fit`); as [`Scenario::run`];
    /// [`LateralSolver::run`]'s errors.
    pub fn run_lateral(&self) -> Result<LateralOutput> {
        self.run_lateral_observed(&mut Quiet)
    }

    /// As [`Scenario::run_lateral`], reporting the fits and the run to `observer`, which may
    /// cancel them ([`LateralSolver::run_observed`]).
    ///
    /// # Errors
    /// As [`Scenario::run_lateral`]; [`Error::Cancelled`].
    pub fn run_lateral_observed<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
    ) -> Result<LateralOutput> {
        self.run_lateral_on(observer, None)
    }

    /// [`Scenario::run_lateral_observed`], on `track` (the lateral track and fit reports this
    /// scenario builds, [`Scenario::lateral_track_observed`]) if given: a sweep's points share
    /// one set of fits.
    pub(super) fn run_lateral_on<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
        track: Option<&(RationalLateralTrack, LateralFitReports)>,
    ) -> Result<LateralOutput> {
        let s = &self.s;
        let Some(l) = &s.lateral else {
            return Err(Error::input(
                "lateral",
                "the scenario has no `lateral` coupling: run it with Scenario::run",
            ));
        };
        let parts = lateral_parts(s, l)?;
        let (w, fs, v, bands) = (
            s.settings.preload_n(),
            s.settings.sample_rate_hz(),
            s.speed_m_per_s,
            s.bands,
        );
        let (track, reports) = match track {
            Some((t, r)) => (t.clone(), r.clone()),
            None => self.lateral_track_observed(l, observer)?,
        };
        let contact = if s.linearise_contact {
            AnyContact::Linear(s.contact.linearised(w)?)
        } else {
            AnyContact::Hertz(parts.hertz)
        };
        let mut solver = LateralSolver::new(parts.wheel, track, contact, parts.creep, v)?;
        if !l.coupled {
            solver = solver.without_lateral_coupling();
        }
        let built = self.build()?;
        let run = solver.with_integrator(s.integrator).run_observed(
            &built.excitation,
            &s.settings,
            observer,
        )?;
        let fz = run.force_n();
        let fy = run
            .lateral_force_n()
            .ok_or_else(|| Error::input("lateral", "the run kept no lateral channels"))?;
        let vertical_lines = crate::hybrid::ForceLines::of(fz, fs, w, bands)?;
        let lateral_lines = crate::hybrid::ForceLines::of(fy, fs, 0.0, bands)?;
        let mut diagnostics = built.diagnostics;
        if s.excitation.is_impact() {
            diagnostics.extend(diagnostics::sampled_peak(fz, fs, w));
        }
        let summary = LateralSummary {
            peak_vertical_force_n: run.peak_force_n(),
            min_vertical_force_n: run.min_force_n(),
            contact_loss_fraction: run.contact_loss_fraction(),
            vertical_force_spectrum: vertical_lines.spectrum,
            peak_lateral_force_n: run.peak_lateral_force_n().unwrap_or(0.0),
            max_lateral_to_normal_ratio: run.max_lateral_to_normal_ratio().unwrap_or(0.0),
            lateral_force_spectrum: lateral_lines.spectrum,
            diagnostics,
        };
        Ok(LateralOutput {
            run,
            summary,
            fit_reports: s.outputs.fit_report.then_some(reports),
        })
    }

    /// The lateral scenario's track: its own track fit as the vertical part, the standard
    /// lateral and roll receptances fitted (order 6 and the default), each fit reporting to
    /// `observer`.
    pub(super) fn lateral_track_observed<O: Observer + ?Sized>(
        &self,
        l: &LateralConfig,
        observer: &mut O,
    ) -> Result<(RationalLateralTrack, LateralFitReports)> {
        let s = &self.s;
        // the scenario's own track fit is the vertical part
        let (vertical, vertical_report) = match s.track.build_with_report_observed(observer)? {
            (AnyTrack::Rational(t), Some(report)) => (t, report),
            // refused when the scenario was read
            _ => {
                return Err(Error::input(
                    "track",
                    "with `lateral` the track is standard_fit or a fit of a timoshenko or euler_bernoulli track",
                ))
            }
        };
        let st = LateralTrack::standard();
        let (lateral, lateral_report) = RationalTrack::fit_observed(
            st.lateral(),
            &FitOptions::builder().order(6).build()?,
            observer,
        )
        .map_err(|e| e.within("lateral.lateral_fit"))?;
        let (roll, roll_report) =
            RationalTrack::fit_observed(st.torsion(), &FitOptions::default(), observer)
                .map_err(|e| e.within("lateral.roll_fit"))?;
        let track: RationalLateralTrack = LateralTrack::new(
            vertical,
            lateral,
            roll,
            l.contact_offset_m,
            l.contact_height_m,
        )
        .map_err(|e| e.within("lateral"))?;
        Ok((
            track,
            LateralFitReports {
                vertical: vertical_report,
                lateral: lateral_report,
                roll: roll_report,
            },
        ))
    }

    /// The sound power of a finished run through the hybrid chain.
    pub(super) fn sound(
        &self,
        spec: &SoundSpec,
        lines: &crate::hybrid::ForceLines,
        coupling: &LinearCoupling,
        contact: &AnyContact,
    ) -> Result<SoundPower> {
        let s = &self.s;
        let (power, _) =
            spec.with_noise_model(contact, s.settings.preload_n(), "outputs.sound", |m| {
                m.from_force_lines(
                    &lines.frequencies_hz,
                    &lines.mean_squares_n2,
                    coupling,
                    s.speed_m_per_s,
                    s.bands,
                )
            })?;
        Ok(power)
    }
}

/// The level of a band's mean square, `None` for an empty band.
fn level(ms: f64, reference: Reference) -> Option<f64> {
    (ms > 0.0).then(|| 10.0 * (ms / reference.reference_mean_square()).log10())
}

/// The comparison of a non-linear force spectrum with the linearised run and eq. 3 (in band
/// form, and on the synthesis' lines: the expectation a random record is compared with).
fn comparison(
    confidence: f64,
    nonlinear: &BandSpectrum,
    linearised: Option<&BandSpectrum>,
    eq3: &BandSpectrum,
    expected: Option<&BandSpectrum>,
    interval: Option<&BandIntervals>,
) -> LinearComparison {
    let r = nonlinear.reference();
    let bands = nonlinear
        .bands()
        .bands()
        .enumerate()
        .map(|(i, b)| {
            let nl = level(nonlinear.mean_squares()[i], r);
            let lin = linearised.and_then(|l| level(l.mean_squares()[i], r));
            let e3 = level(eq3.mean_squares()[i], r);
            let lines = expected.and_then(|e| level(e.mean_squares()[i], r));
            let diff = |a: Option<f64>, b: Option<f64>| a.zip(b).map(|(a, b)| a - b);
            // a random record against its expectation; any other against eq. 3
            let versus_eq3_db = diff(nl, if expected.is_some() { lines } else { e3 });
            let versus_eq3 = versus_eq3_db.zip(interval).map(|(d, iv)| {
                BandDifference::of(b, d, iv.low_offset_db()[i], iv.high_offset_db()[i])
            });
            ComparisonBand {
                center_hz: b.center_hz(),
                nominal_hz: b.nominal_hz(),
                nonlinear_db_re_1n: nl,
                linearised_run_db_re_1n: lin,
                eq3_db_re_1n: e3,
                eq3_lines_db_re_1n: lines,
                nonlinearity_db: diff(nl, lin),
                versus_eq3_db,
                versus_eq3,
            }
        })
        .collect();
    LinearComparison { confidence, bands }
}
