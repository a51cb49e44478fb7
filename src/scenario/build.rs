//! Building the models of a scenario: its excitation over the run's window, the lateral parts, the files it reads.

use super::*;

/// The parts of a lateral scenario that need no fit: the coupled wheel and the creep law.
pub(super) struct LateralParts {
    pub(super) wheel: CoupledWheel,
    pub(super) hertz: Hertz,
    pub(super) creep: KalkerCreep,
}

/// The rules of a lateral scenario (checked when it is read), and the parts they build.
pub(super) fn lateral_parts(s: &ScenarioSpec, l: &LateralConfig) -> Result<LateralParts> {
    check_lateral_rules(s, l)?;
    let hertz = match &s.contact {
        AnyContact::Hertz(h) if h.geometry().is_some() => *h,
        _ => {
            return Err(Error::input(
                "contact",
                "the lateral creep law needs the contact patch: give a Hertz law from its geometry, {\"hertz\": {\"geometry\": {...}}}",
            ))
        }
    };
    let wheel = lateral_wheel(s, l)?;
    let creep = KalkerCreep::new(&hertz, s.settings.preload_n(), l.shear_modulus_pa).map_err(
        |e| match e.parameter() {
            Some("shear_modulus_pa") => e.within("lateral"),
            _ => e.within("contact.hertz"),
        },
    )?;
    let creep = match l.friction_coefficient {
        Some(mu) => creep
            .with_friction_coefficient(mu)
            .map_err(|e| e.within("lateral"))?,
        None => creep.without_saturation(),
    };
    Ok(LateralParts {
        wheel,
        hertz,
        creep,
    })
}

/// The rules of a lateral scenario on its contact offset and height, wheels, track, integrator
/// and outputs.
fn check_lateral_rules(s: &ScenarioSpec, l: &LateralConfig) -> Result<()> {
    let field = "lateral";
    // the offset and height, by the track's constructor
    let st = LateralTrack::standard();
    LateralTrack::new(
        *st.vertical(),
        *st.lateral(),
        *st.torsion(),
        l.contact_offset_m,
        l.contact_height_m,
    )
    .map_err(|e| e.within(field))?;
    if s.wheels.is_some() {
        return Err(Error::input(
            "wheels",
            "a lateral scenario runs one wheel (leave out `wheels` or `lateral`)",
        ));
    }
    match &s.track {
        TrackConfig::StandardFit
        | TrackConfig::Fit {
            target: FitTarget::Timoshenko(_) | FitTarget::EulerBernoulli(_),
            ..
        } => {}
        _ => {
            return Err(Error::input(
                "track",
                "with `lateral` the track is standard_fit or a fit of a timoshenko or euler_bernoulli track (its vertical receptance)",
            ))
        }
    }
    refuse_exponential_and_linear_outputs(
        s,
        "the exponential integrator does not apply to the lateral model (two non-linear forces): use rk4 or dormand_prince",
        "needs the linear vertical model, which a lateral scenario does not build: leave it out (or leave out `lateral`)",
    )
}

/// The coupled wheel of a lateral scenario: its rigid mass (the lateral mass as given, else the
/// same) and the modal wheel's modes, shaped 1/√m vertically.
fn lateral_wheel(s: &ScenarioSpec, l: &LateralConfig) -> Result<CoupledWheel> {
    let (mass, modes) = match &s.wheel {
        AnyWheel::Rigid(r) => (r.mass_kg(), Vec::new()),
        AnyWheel::Modal(m) => {
            let modes = m
                .modes()
                .iter()
                .enumerate()
                .map(|(i, w)| {
                    let name = format!("wheel.modal.modes[{i}]");
                    if w.modal_mass_kg() < 1.0 {
                        return Err(Error::param(
                            &format!("{name}.modal_mass_kg"),
                            w.modal_mass_kg(),
                            "the lateral model takes modal masses of 1 kg or more (its mode shape 1/√m is at most 1 kg^-1/2)",
                        ));
                    }
                    CoupledMode::new(
                        w.frequency_hz(),
                        w.damping_ratio(),
                        1.0 / w.modal_mass_kg().sqrt(),
                        0.0,
                    )
                    .map_err(|e| e.within(&name))
                })
                .collect::<Result<Vec<_>>>()?;
            (m.rigid_mass_kg(), modes)
        }
        _ => return Err(Error::input(
            "wheel",
            "with `lateral` the wheel is rigid or modal (a mass-spring wheel has no lateral model)",
        )),
    };
    let lateral_mass = l.lateral_mass_kg.unwrap_or(mass);
    CoupledWheel::rigid(mass, lateral_mass)
        .map_err(|e| match e.parameter() {
            Some("lateral_mass_kg") => e.within("lateral"),
            _ => e.within("wheel"),
        })?
        .with_modes(&modes)
        .map_err(|e| e.within("wheel"))
}

/// The excitation of a scenario with what the outputs and the checks need to know of it.
pub(super) struct Built {
    pub(super) excitation: AnyExcitation,
    /// The roughness table of a spectrum excitation.
    pub(super) spectrum: Option<RoughnessSpectrum>,
    pub(super) diagnostics: Vec<Diagnostic>,
    /// The time of `excitation` at which the run starts for a wheel at offset 0, s (a defect's
    /// passage built over a widened [`Window`] starts earlier).
    pub(super) origin_s: f64,
}

impl Built {
    /// An excitation that needs no table and warns of nothing.
    fn plain(excitation: AnyExcitation) -> Self {
        Self {
            excitation,
            spectrum: None,
            diagnostics: Vec::new(),
            origin_s: 0.0,
        }
    }
}

/// Extra time a defect's passage covers before the run starts and after it ends, s: the wheels
/// behind and ahead of offset 0 meet it later and earlier.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Window {
    pub(super) before_s: f64,
    pub(super) after_s: f64,
}

/// An excitation advanced by `shift_s`: `r(t + shift_s)` (a wheel ahead meets the rail's
/// features earlier).
pub(super) struct Shifted<'a> {
    pub(super) inner: &'a AnyExcitation,
    pub(super) shift_s: f64,
}

impl Excitation for Shifted<'_> {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.inner.displacement_m(t_s + self.shift_s)
    }
}

impl Scenario {
    pub(super) fn resolve(&self, path: &Path) -> PathBuf {
        match &self.base {
            Some(b) if path.is_relative() => b.join(path),
            _ => path.to_path_buf(),
        }
    }

    /// Reads a referenced CSV file and parses it with `parse`, errors naming `field`.
    pub(super) fn read_csv<T>(
        &self,
        field: &str,
        path: &Path,
        parse: fn(&str) -> Result<T>,
    ) -> Result<T> {
        let full = self.resolve(path);
        let text = read_text(field, &full)?;
        parse(&text).map_err(|e| Error::Scenario {
            path: field.into(),
            reason: format!("{}: {e}", full.display()),
        })
    }

    /// A measured profile from a CSV file as a [`Profile`].
    pub(super) fn read_profile(&self, field: &str, path: &Path) -> Result<Profile> {
        let (x, r) = self.read_csv(field, path, crate::csv::profile_from_csv)?;
        Profile::new(x, r).map_err(|e| Error::Scenario {
            path: field.into(),
            reason: format!("{}: {e}", self.resolve(path).display()),
        })
    }

    /// The contact-patch length `2a` at the preload: the scenario's Hertz law if it has a
    /// geometry, otherwise the standard wheel/rail geometry's.
    pub(super) fn patch_length_m(&self) -> Result<f64> {
        let hertz = match &self.s.contact {
            AnyContact::Hertz(h) if h.geometry().is_some() => *h,
            _ => crate::presets::hertz(),
        };
        Ok(2.0
            * hertz
                .contact_patch(self.s.settings.preload_n())?
                .semi_axis_rolling_m())
    }

    /// The passage of a defect in this scenario's run (the input is built from the start of
    /// the run to its end: `V (settle_s + duration_s)` at the spacing), widened by the
    /// window's times before and after.
    pub(super) fn passage(
        &self,
        field: &str,
        arrival_s: Option<f64>,
        spacing_m: f64,
        window: Window,
    ) -> Result<Passage> {
        let st = &self.s.settings;
        let end = st.settle_s() + st.duration_s() + 0.01 + window.before_s + window.after_s;
        let v = self.s.speed_m_per_s;
        let samples = v * end / spacing_m;
        if spacing_m > 0.0 && samples > crate::limits::MAX_PROFILE_SAMPLES as f64 {
            return Err(Error::param(
                &format!("{field}.spacing_m"),
                spacing_m,
                format!(
                    "the run covers {:.4e} m of track at {v:e} m/s, {samples:.3e} input samples at this spacing, more than {}: use a coarser spacing or a shorter run",
                    v * end,
                    crate::limits::MAX_PROFILE_SAMPLES
                ),
            ));
        }
        Passage::builder()
            .speed_m_per_s(v)
            .arrival_s(arrival_s.unwrap_or(st.settle_s() + 0.2 * st.duration_s()) + window.before_s)
            .duration_s(end)
            .spacing_m(spacing_m)
            .build()
            .map_err(|e| e.within(field))
    }

    pub(super) fn build(&self) -> Result<Built> {
        self.build_in(Window::default())
    }

    /// The excitation of a wheel at offset 0, a defect's passage widened by `window` (its
    /// time origin then `window.before_s` earlier: [`Built::origin_s`]).
    pub(super) fn build_in(&self, window: Window) -> Result<Built> {
        let v = self.s.speed_m_per_s;
        match &self.s.excitation {
            ExcitationConfig::Smooth => Ok(Built::plain(AnyExcitation::Smooth(Smooth))),
            ExcitationConfig::Sinusoid(s) => Ok(Built::plain(AnyExcitation::Sinusoid(*s))),
            ExcitationConfig::PaperRoughness {
                case,
                seed,
                fixed_at_speed_m_per_s,
                ..
            } => match fixed_at_speed_m_per_s {
                Some(v0) => self.synthesised(case.fixed_at(*v0)?, *seed, Vec::new()),
                None => self.synthesised(
                    case.spectrum(v)?,
                    *seed,
                    vec![Diagnostic::RoughnessRescaledWithSpeed {
                        case: *case,
                        speed_m_per_s: v,
                        r_rms_m: case.rms_m(),
                    }],
                ),
            },
            ExcitationConfig::Roughness { spectrum, seed, .. } => {
                self.synthesised(spectrum.clone(), *seed, Vec::new())
            }
            ExcitationConfig::RoughnessCsv { path, seed, .. } => {
                let spectrum = self.read_csv(
                    "excitation.roughness_csv.path",
                    path,
                    crate::csv::roughness_spectrum_from_csv,
                )?;
                self.synthesised(spectrum, *seed, Vec::new())
            }
            ExcitationConfig::MeasuredProfile { path, start_m } => {
                self.measured_profile(path, *start_m)
            }
            ExcitationConfig::Flat {
                flat,
                arrival_s,
                spacing_m,
            } => {
                let field = "excitation.flat";
                let pass = self.passage(field, *arrival_s, spacing_m.unwrap_or(2e-5), window)?;
                let p = flat.excitation(&pass).map_err(|e| e.within(field))?;
                self.profile_built(p, window.before_s)
            }
            ExcitationConfig::MeasuredFlat {
                path,
                wheel_radius_m,
                arrival_s,
                spacing_m,
            } => {
                let field = "excitation.measured_flat";
                let p = self.read_profile("excitation.measured_flat.path", path)?;
                let flat = MeasuredFlat::new(p, *wheel_radius_m).map_err(|e| e.within(field))?;
                let pass = self.passage(field, *arrival_s, spacing_m.unwrap_or(2e-5), window)?;
                let p = flat.excitation(&pass).map_err(|e| e.within(field))?;
                self.profile_built(p, window.before_s)
            }
            ExcitationConfig::Joint {
                joint,
                wheel_radius_m,
                arrival_s,
                spacing_m,
            } => self.joint(joint, *wheel_radius_m, *arrival_s, *spacing_m, window),
        }
    }

    /// A roughness history synthesised from `spec` over settling and recording, with the
    /// diagnostics of `spec`'s band coverage added to `diagnostics`.
    fn synthesised(
        &self,
        spec: RoughnessSpectrum,
        seed: u64,
        mut diagnostics: Vec<Diagnostic>,
    ) -> Result<Built> {
        let st = &self.s.settings;
        let v = self.s.speed_m_per_s;
        let n = (st.settling_samples() + st.recorded_samples()).max(2);
        // a long synthesis whose length has a prime factor above 7 would be one slow FFT that
        // cannot be cancelled: it is lengthened to the next length without one (the run uses
        // its first `n` samples; shorter ones keep their length, and their histories)
        let n = match n as usize {
            m if m <= crate::limits::MAX_FFT_SAMPLES_OTHER || m > MAX_SYNTHESIS_SAMPLES => n,
            m => crate::limits::fft_friendly_len(m).map_or(n, |f| f as u64),
        };
        // the setting that asks for most of the samples is the one named
        let (name, value) = if st.settling_samples() > st.recorded_samples() {
            ("settings.settle_s", st.settle_s())
        } else {
            ("settings.duration_s", st.duration_s())
        };
        let s = Synthesis::builder()
            .speed_m_per_s(v)
            .sample_rate_hz(st.sample_rate_hz())
            .samples(crate::limits::check_count(
                name,
                value,
                n as usize,
                MAX_SYNTHESIS_SAMPLES,
                "synthesised samples (settling included)",
            )?)
            .seed(seed)
            .amplitudes(self.s.excitation.amplitudes())
            .build()
            .map_err(|e| e.renamed("samples", "settings.duration_s"))?;
        diagnostics.extend(diagnostics::band_coverage(&spec, v, self.s.bands)?);
        let history = spec
            .synthesize(&s)
            .map_err(|e| e.renamed("samples", "settings.duration_s"))?;
        Ok(Built {
            excitation: AnyExcitation::History(history),
            spectrum: Some(spec),
            diagnostics,
            origin_s: 0.0,
        })
    }

    /// A profile rolled over, with the diagnostics of its sampling against the run's.
    fn profile_built(&self, p: ProfileAtSpeed, origin_s: f64) -> Result<Built> {
        let diagnostics =
            diagnostics::profile_excitation(&p, &self.s.settings, self.patch_length_m()?);
        Ok(Built {
            excitation: AnyExcitation::Profile(p),
            spectrum: None,
            diagnostics,
            origin_s,
        })
    }

    /// A measured profile (file `path`), resampled at its mean spacing, its sample at `start_m`
    /// (default: the first) under the contact at the start.
    fn measured_profile(&self, path: &Path, start_m: Option<f64>) -> Result<Built> {
        let field = "excitation.measured_profile.path";
        let p = self.read_profile(field, path)?;
        let x = p.positions_m();
        if x.len() < 2 {
            return Err(Error::Scenario {
                path: field.into(),
                reason: "a profile needs at least two samples".into(),
            });
        }
        let dx = (x[x.len() - 1] - x[0]) / (x.len() - 1) as f64;
        let sampled = p.to_sampled(dx).map_err(|e| e.within(field))?;
        let at_speed = ProfileAtSpeed::new(sampled, self.s.speed_m_per_s, start_m.unwrap_or(x[0]))?;
        self.profile_built(at_speed, 0.0)
    }

    /// A rail joint's passage (geometrically filtered by the wheel radius), refused when the
    /// wheel would reach it after the run ends.
    fn joint(
        &self,
        joint: &RailJoint,
        wheel_radius_m: Option<f64>,
        arrival_s: Option<f64>,
        spacing_m: Option<f64>,
        window: Window,
    ) -> Result<Built> {
        let field = "excitation.joint";
        let st = &self.s.settings;
        let end = st.settle_s() + st.duration_s();
        if let Some(t) = arrival_s.filter(|t| *t > end) {
            return Err(Error::param(
                "excitation.joint.arrival_s",
                t,
                format!("is after the run ends ({end:e} s): the wheel would never reach the joint"),
            ));
        }
        let pass = self.passage(field, arrival_s, spacing_m.unwrap_or(5e-5), window)?;
        let r = wheel_radius_m.unwrap_or(crate::presets::WHEEL_RADIUS_M);
        let p = joint.excitation(&pass, r).map_err(|e| e.within(field))?;
        self.profile_built(p, window.before_s)
    }

    /// The excitation as a time history (roughness is synthesised over settling and recording;
    /// files are read).
    ///
    /// # Errors
    /// A synthesis longer than [`MAX_SYNTHESIS_SAMPLES`] or one that fails; a file that cannot
    /// be read or parsed ([`Error::Scenario`] naming the field and the file); a defect the
    /// passage cannot sample.
    pub fn excitation(&self) -> Result<AnyExcitation> {
        Ok(self.build()?.excitation)
    }
}
