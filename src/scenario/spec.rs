//! The file format: the serialised specs of a scenario's parts (serde), their defaults.

use super::*;

/// The track a scenario fits its rational track to: a continuous track, or the point receptance
/// of a rail on discrete supports or of a pin-jointed rail at one position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum FitTarget {
    /// A [`TimoshenkoTrack`].
    Timoshenko(TimoshenkoTrack),
    /// An [`EulerBernoulliTrack`].
    EulerBernoulli(EulerBernoulliTrack),
    /// A [`DiscreteTrack`]'s point receptance at one position in the bay
    /// ([`DiscreteTrack::at`]): `{"track": {"rail": …, "foundation": …, "beam": …},
    /// "position_m": 0.3}`. The default order 4 misses the pinned–pinned resonance (12 dB at
    /// most, 3.6 dB r.m.s. over a sleeper of the standard track); order 6 is within about 5 dB,
    /// order 8 within 4–5 dB (0.7–1 dB r.m.s.).
    Discrete {
        /// The track (its foundation's spacing is the support spacing).
        track: DiscreteTrack,
        /// The position along the rail, m: a support at 0, mid-span at half the spacing.
        position_m: f64,
    },
    /// A [`PinJointedTrack`]'s point receptance at one distance from the joint
    /// ([`PinJointedTrack::at`]).
    PinJointed {
        /// The track.
        track: PinJointedTrack,
        /// The distance from the joint, m (0: at the joint).
        distance_m: f64,
    },
}

/// The track of a scenario (it always runs as a time-domain model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum TrackConfig {
    /// The preset order-4 fit of the standard track over 20–5000 Hz.
    StandardFit,
    /// A rational fit of a continuous track.
    Fit {
        /// The track fitted.
        target: FitTarget,
        /// The fit's settings (band, order …; defaults for the fields left out).
        #[serde(default)]
        options: FitOptions,
    },
    /// A time-domain track given directly.
    Model(AnyTrack),
    /// A modal rail on discrete supports with the contact rolling along it
    /// ([`MovingLoadRail`]): the wheel passes the sleepers at the scenario's speed (parametric
    /// excitation at `V/d`). The builder's `speed_m_per_s` is left out (0) or equals the
    /// scenario's `speed_m_per_s`; the rail runs at the scenario's speed. The only track that
    /// takes several [`wheels`](ScenarioSpec::wheels). Not an [`AnyTrack`]:
    /// [`TrackConfig::build`] refuses it, [`Scenario::run`] builds it.
    MovingLoadRail(MovingLoadRailBuilder),
}

impl TrackConfig {
    /// The time-domain track.
    ///
    /// # Errors
    /// A fit that fails its physical requirements, a position off the rail; a
    /// [`TrackConfig::MovingLoadRail`] (a time-varying rail, built by the scenario at its speed).
    pub fn build(&self) -> Result<AnyTrack> {
        self.build_observed(&mut Quiet)
    }

    /// As [`TrackConfig::build`], with an observer of the fit that may cancel it.
    ///
    /// # Errors
    /// As [`TrackConfig::build`]; [`Error::Cancelled`].
    pub fn build_observed<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<AnyTrack> {
        Ok(self.build_with_report_observed(observer)?.0)
    }

    /// As [`TrackConfig::build_observed`], with the fit's report (`None` for a track given
    /// directly).
    ///
    /// # Errors
    /// As [`TrackConfig::build_observed`].
    pub fn build_with_report_observed<O: Observer + ?Sized>(
        &self,
        observer: &mut O,
    ) -> Result<(AnyTrack, Option<FitReport>)> {
        Ok(match self {
            TrackConfig::StandardFit => (
                crate::presets::standard_track_fit().into(),
                Some(crate::presets::standard_track_fit_report()),
            ),
            TrackConfig::Fit { target, options } => {
                let fit = match target {
                    FitTarget::Timoshenko(t) => RationalTrack::fit_observed(t, options, observer),
                    FitTarget::EulerBernoulli(t) => {
                        RationalTrack::fit_observed(t, options, observer)
                    }
                    FitTarget::Discrete { track, position_m } => {
                        let point = track
                            .at(*position_m)
                            .map_err(|e| e.within("track.fit.target.discrete"))?;
                        RationalTrack::fit_observed(&point, options, observer)
                    }
                    FitTarget::PinJointed { track, distance_m } => {
                        let point = track
                            .at(*distance_m)
                            .map_err(|e| e.within("track.fit.target.pin_jointed"))?;
                        RationalTrack::fit_observed(&point, options, observer)
                    }
                };
                let (track, report) = fit.map_err(|e| e.within("track.fit"))?;
                (track.into(), Some(report))
            }
            TrackConfig::Model(t) => (t.clone(), None),
            TrackConfig::MovingLoadRail(_) => {
                return Err(Error::input(
                    "track.moving_load_rail",
                    "is a time-varying rail, not an AnyTrack: a scenario builds it at its speed (Scenario::run)",
                ))
            }
        })
    }
}

/// The excitation of a scenario.
///
/// Times (`arrival_s`) count from the start of the run, settling included; by default a defect
/// reaches the contact a fifth of the way into the recorded window (`settle_s + 0.2 ·
/// duration_s`). Files (`path`) are CSV (see [`crate::csv`]); a relative path is taken from the
/// folder of the scenario file ([`Scenario::from_file`]), or from the working directory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum ExcitationConfig {
    /// No roughness.
    Smooth,
    /// A sinusoid.
    Sinusoid(Sinusoid),
    /// One of the paper's four roughness cases, synthesised at the scenario's speed.
    ///
    /// Without `fixed_at_speed_m_per_s` the case is **rescaled at every speed** to the paper's
    /// r.m.s. over 250–5000 Hz (the paper's Figs 4–5; in a speed sweep `r_rms/d₀` stays
    /// constant, and a [`Diagnostic::RoughnessRescaledWithSpeed`] says so). With it, the surface
    /// is the case's spectrum at that speed, fixed in wavelength: a physical rail.
    PaperRoughness {
        /// `moderate`, `intermediate`, `corrugated` or `extreme`.
        case: PaperRoughness,
        /// Seed of the random phases.
        seed: u64,
        /// Fix the surface as the case's spectrum at this speed, m/s (default: rescale at every
        /// speed, as the paper does).
        #[serde(default)]
        fixed_at_speed_m_per_s: Option<f64>,
        /// How the synthesis draws each line's amplitude: `"deterministic"` (the paper's, the
        /// default) or `"gaussian"` (a Gaussian random roughness, whose band levels scatter as
        /// the χ² interval of the summary states).
        #[serde(default, skip_serializing_if = "is_deterministic")]
        amplitudes: Amplitudes,
    },
    /// A roughness spectrum in wavelength bands (a physical surface: the speed only maps it to
    /// frequency), synthesised at the scenario's speed.
    Roughness {
        /// The spectrum, dB re 1 µm.
        spectrum: RoughnessSpectrum,
        /// Seed of the random phases.
        seed: u64,
        /// How the synthesis draws each line's amplitude: `"deterministic"` (the paper's, the
        /// default) or `"gaussian"` (a Gaussian random roughness, whose band levels scatter as
        /// the χ² interval of the summary states).
        #[serde(default, skip_serializing_if = "is_deterministic")]
        amplitudes: Amplitudes,
    },
    /// As `roughness`, the spectrum read from a CSV file (`wavelength_m,level_db`).
    RoughnessCsv {
        /// The file.
        path: PathBuf,
        /// Seed of the random phases.
        seed: u64,
        /// How the synthesis draws each line's amplitude: `"deterministic"` (the paper's, the
        /// default) or `"gaussian"` (a Gaussian random roughness, whose band levels scatter as
        /// the χ² interval of the summary states).
        #[serde(default, skip_serializing_if = "is_deterministic")]
        amplitudes: Amplitudes,
    },
    /// A measured rail (or wheel) profile, CSV `distance_m` with `displacement_m` or
    /// `displacement_um` (positive for an indentation), rolled over at the scenario's speed
    /// without further processing, resampled at its mean spacing.
    MeasuredProfile {
        /// The file.
        path: PathBuf,
        /// Where on the profile the contact is at the start of the run, m (default: its first
        /// sample).
        #[serde(default)]
        start_m: Option<f64>,
    },
    /// A wheel flat, new or rounded ([`WheelFlat`]), once per wheel revolution.
    Flat {
        /// The flat (`{"depth_m": 2e-3, "wheel_radius_m": 0.46, "rounded_length_m": 0.121}`;
        /// no `rounded_length_m` for a new flat).
        flat: WheelFlat,
        /// A time at which the flat's centre reaches the contact, s; the flat passes once per
        /// revolution before and after it too (the wheel turns from the start of the run).
        #[serde(default)]
        arrival_s: Option<f64>,
        /// Input sample spacing along the tread, m (default 0.02 mm).
        #[serde(default)]
        spacing_m: Option<f64>,
    },
    /// A measured flat: the tread's indentation around it (CSV as `measured_profile`, positions
    /// from the point that reaches the contact at `arrival_s`), through the wheel's geometric
    /// filter, once per revolution ([`MeasuredFlat`]).
    MeasuredFlat {
        /// The file.
        path: PathBuf,
        /// Wheel radius, m.
        wheel_radius_m: f64,
        /// A time at which position 0 of the profile reaches the contact, s (and once per
        /// revolution before and after).
        #[serde(default)]
        arrival_s: Option<f64>,
        /// Input sample spacing along the tread, m (default 0.02 mm).
        #[serde(default)]
        spacing_m: Option<f64>,
    },
    /// A rail joint ([`RailJoint`]) passed once.
    Joint {
        /// The joint (`{"gap_m": 7e-3, "step_up_m": 0.0, "dip_depth_m": 5e-3, "dip_length_m": 0.5}`).
        joint: RailJoint,
        /// Wheel radius for the geometric filter, m (default 0.46).
        #[serde(default)]
        wheel_radius_m: Option<f64>,
        /// When the wheel reaches the joint, s.
        #[serde(default)]
        arrival_s: Option<f64>,
        /// Input sample spacing along the rail, m (default 0.05 mm).
        #[serde(default)]
        spacing_m: Option<f64>,
    },
}

impl ExcitationConfig {
    /// Whether the excitation has a roughness seed.
    pub(super) fn seed_mut(&mut self) -> Option<&mut u64> {
        match self {
            ExcitationConfig::PaperRoughness { seed, .. }
            | ExcitationConfig::Roughness { seed, .. }
            | ExcitationConfig::RoughnessCsv { seed, .. } => Some(seed),
            _ => None,
        }
    }

    /// The amplitudes of a synthesised roughness (the paper's deterministic ones for any other
    /// excitation).
    pub(super) fn amplitudes(&self) -> Amplitudes {
        match self {
            ExcitationConfig::PaperRoughness { amplitudes, .. }
            | ExcitationConfig::Roughness { amplitudes, .. }
            | ExcitationConfig::RoughnessCsv { amplitudes, .. } => *amplitudes,
            _ => Amplitudes::Deterministic,
        }
    }

    /// Whether the excitation is a roughness spectrum (for the advisor; exactly the excitations
    /// with a seed).
    pub(super) fn is_spectrum(&self) -> bool {
        matches!(
            self,
            ExcitationConfig::PaperRoughness { .. }
                | ExcitationConfig::Roughness { .. }
                | ExcitationConfig::RoughnessCsv { .. }
        )
    }

    /// Whether the excitation is an impact (a flat, a joint, a measured profile).
    pub(super) fn is_impact(&self) -> bool {
        matches!(
            self,
            ExcitationConfig::MeasuredProfile { .. }
                | ExcitationConfig::Flat { .. }
                | ExcitationConfig::MeasuredFlat { .. }
                | ExcitationConfig::Joint { .. }
        )
    }
}

/// The contact filter applied in the sound-power chain (at `λ = V/f`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum FilterConfig {
    /// No filter (the default).
    #[default]
    None,
    /// The CNOSSOS-EU table ([`CnossosFilter`]) for a wheel diameter and load.
    Cnossos {
        /// Wheel diameter, m.
        wheel_diameter_m: f64,
        /// Load, N (default: the scenario's preload).
        #[serde(default)]
        load_n: Option<f64>,
    },
    /// The analytical elliptical-patch filter ([`AnalyticalFilter`]).
    Analytical {
        /// Semi-axis along the rail, m.
        semi_axis_rolling_m: f64,
        /// Semi-axis across the rail, m.
        semi_axis_lateral_m: f64,
        /// Correlation parameter α across the patch.
        alpha: f64,
    },
}

impl FilterConfig {
    /// The filter (`None` for [`FilterConfig::None`]); a CNOSSOS table without its own load
    /// takes `preload_n`.
    ///
    /// # Errors
    /// A parameter its filter refuses, named under `outputs.sound.filter`.
    pub fn build(&self, preload_n: f64) -> Result<Option<Box<dyn ContactFilter>>> {
        Ok(match *self {
            FilterConfig::None => None,
            FilterConfig::Cnossos {
                wheel_diameter_m,
                load_n,
            } => Some(Box::new(
                CnossosFilter::new(wheel_diameter_m, load_n.unwrap_or(preload_n))
                    .map_err(|e| e.within("outputs.sound.filter.cnossos"))?,
            )),
            FilterConfig::Analytical {
                semi_axis_rolling_m,
                semi_axis_lateral_m,
                alpha,
            } => Some(Box::new(
                AnalyticalFilter::new(semi_axis_rolling_m, semi_axis_lateral_m, alpha)
                    .map_err(|e| e.within("outputs.sound.filter.analytical"))?,
            )),
        })
    }
}

/// The sound-power output: the paper's hybrid chain (§3.2). The scenario's non-linear contact
/// force over the recorded window becomes an equivalent roughness through the linear model of
/// the scenario's own wheel and track, which then drives a detailed model (a modal wheel on a
/// Timoshenko track) and its radiation (as [`NoiseModel::from_force_record`]); the powers are
/// means over the recorded window.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoundSpec {
    /// The contact filter (default none).
    #[serde(default)]
    pub filter: FilterConfig,
    /// The detailed wheel (default [`presets::modal_wheel`](crate::presets::modal_wheel)).
    #[serde(default)]
    pub detailed_wheel: Option<ModalWheel>,
    /// The detailed track (default [`TimoshenkoTrack::standard`]).
    #[serde(default)]
    pub detailed_track: Option<TimoshenkoTrack>,
    /// Add the sleepers' radiation (needs a two-layer foundation; default false).
    #[serde(default)]
    pub sleepers: bool,
}

impl SoundSpec {
    /// Calls `f` with the detailed noise model this spec describes — its `detailed_wheel`
    /// (default the preset modal wheel), its `detailed_track` (default the standard Timoshenko
    /// track), the sleepers when asked for, its contact `filter` — with `contact` linearised at
    /// `preload_n`, and returns `f`'s result with the filter's description (`None` without
    /// one). The scenario's sound output and the Python package's `rolling_noise` both use it.
    ///
    /// # Errors
    /// A preload the contact cannot carry; sleepers or a filter their models refuse (named
    /// under `path`, e.g. `outputs.sound`); as `f`.
    pub fn with_noise_model<T>(
        &self,
        contact: &AnyContact,
        preload_n: f64,
        path: &str,
        f: impl FnOnce(&NoiseModel) -> Result<T>,
    ) -> Result<(T, Option<String>)> {
        let wheel = self
            .detailed_wheel
            .clone()
            .unwrap_or_else(crate::presets::modal_wheel);
        let track = self
            .detailed_track
            .unwrap_or_else(TimoshenkoTrack::standard);
        let mut model =
            NoiseModel::new(&wheel, &track, contact, preload_n, Radiation::reference())?;
        if self.sleepers {
            model = model
                .with_sleepers(&track, SleeperRadiation::reference())
                .map_err(|e| e.within(&format!("{path}.sleepers")))?;
        }
        match self.filter.build(preload_n)? {
            Some(filter) => Ok((
                f(&model.with_filter(filter.as_ref()))?,
                Some(filter.describe()),
            )),
            None => Ok((f(&model)?, None)),
        }
    }
}

pub(super) fn yes() -> bool {
    true
}

fn is_deterministic(a: &Amplitudes) -> bool {
    *a == Amplitudes::Deterministic
}

fn default_confidence() -> f64 {
    crate::spectrum::DEFAULT_CONFIDENCE
}

/// What a scenario computes besides the time history and its force band spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Whether `wheelrail run` writes the time history (default true; the library keeps it in
    /// any case).
    #[serde(default = "yes")]
    pub time_history: bool,
    /// The linear prediction (paper eq. 3): the force spectrum of the contact law linearised at
    /// the preload, from the roughness table (a spectrum excitation) or from the band spectrum
    /// of the recorded input (any other).
    #[serde(default)]
    pub linear: bool,
    /// The equivalent roughness of the non-linear force spectrum (band form,
    /// [`hybrid::equivalent_roughness`](crate::hybrid::equivalent_roughness)).
    #[serde(default)]
    pub equivalent_roughness: bool,
    /// The advisor's verdict on whether the linear model suffices (spectrum excitations only).
    #[serde(default)]
    pub advice: bool,
    /// The report of the track's rational fit (`standard_fit` and `fit` tracks only).
    #[serde(default)]
    pub fit_report: bool,
    /// Sound power (default: not computed).
    #[serde(default)]
    pub sound: Option<SoundSpec>,
    /// With `linear`, also run the time-domain model with the contact linearised at the
    /// preload on the same excitation (default true): the non-linear minus this run is the
    /// exact effect of the non-linearity, free of the record's scatter, beside eq. 3 (the
    /// expectation) with the interval of the record.
    #[serde(default = "yes")]
    pub linearised_run: bool,
    /// The confidence of the intervals of the band levels of random records (default 0.9).
    #[serde(default = "default_confidence")]
    pub confidence: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            time_history: true,
            linear: false,
            equivalent_roughness: false,
            advice: false,
            fit_report: false,
            sound: None,
            linearised_run: true,
            confidence: crate::spectrum::DEFAULT_CONFIDENCE,
        }
    }
}

/// Several identical wheels rolling together on a [`TrackConfig::MovingLoadRail`] (a bogie,
/// adjacent bogies), each on its own contact, coupled through the rail ([`WheelSetSolver`]):
/// `{"offsets_m": [0.0, -2.5]}`.
///
/// Wheel `i` is `offsets_m[i]` ahead of the rail's starting contact position (negative: behind);
/// the offsets are listed from the leading wheel back (strictly decreasing), at most
/// [`MAX_WHEELS`](crate::linear::MAX_WHEELS). Every wheel meets the scenario's excitation as a
/// feature of the rail, at its own time: wheel `i` gets `r(t + offsets_m[i] / V)`, `r` the
/// excitation of a wheel at offset 0 (a synthesised roughness repeats with the length of the
/// run, a measured profile keeps its end values beyond its record, a defect — a joint, or a
/// flat, which each wheel then carries — is passed by each wheel in turn). With
/// `"excited": "leading"` only the leading wheel meets the excitation and the others roll on a
/// smooth rail: a flat on one wheel of a bogie, `{"offsets_m": [0.0, -2.5], "excited":
/// "leading"}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsConfig {
    /// The wheels' offsets along the rail, m, the leading wheel first.
    pub offsets_m: Vec<f64>,
    /// Which wheels meet the excitation (default all).
    #[serde(default, skip_serializing_if = "ExcitedWheels::is_all")]
    pub excited: ExcitedWheels,
}

/// Which wheels of a [`WheelsConfig`] meet the scenario's excitation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExcitedWheels {
    /// Every wheel, each at its own time (a feature of the rail).
    #[default]
    All,
    /// The leading wheel only (a defect of that wheel); the others on a smooth rail.
    Leading,
}

impl ExcitedWheels {
    pub(super) fn is_all(&self) -> bool {
        *self == ExcitedWheels::All
    }
}

impl WheelsConfig {
    /// The offsets checked: at least one wheel and at most
    /// [`MAX_WHEELS`](crate::linear::MAX_WHEELS), finite, strictly decreasing.
    pub(super) fn check(&self) -> Result<()> {
        let o = &self.offsets_m;
        if o.is_empty() {
            return Err(Error::input(
                "wheels.offsets_m",
                "must hold at least one wheel",
            ));
        }
        crate::limits::check(
            "wheels.offsets_m",
            o.len(),
            crate::linear::MAX_WHEELS,
            "wheels",
        )?;
        for (i, x) in o.iter().enumerate() {
            let name = format!("wheels.offsets_m[{i}]");
            validate::finite(&name, *x)?;
            if i > 0 && !(*x < o[i - 1]) {
                return Err(Error::param(
                    &name,
                    *x,
                    format!(
                        "must be behind offsets_m[{}] = {:e} m: list the wheels from the leading one back",
                        i - 1,
                        o[i - 1]
                    ),
                ));
            }
        }
        Ok(())
    }
}

pub(super) fn default_contact_height_m() -> f64 {
    0.13
}

pub(super) fn default_shear_modulus_pa() -> f64 {
    8.1e10
}

pub(super) fn default_friction_coefficient() -> Option<f64> {
    Some(0.3)
}

/// Vertical–lateral coupling at the contact ([`crate::lateral`]): the scenario's wheel on a rail
/// loaded at a contact `contact_offset_m` off its centre line, with the lateral creep force
/// following the normal load ([`LateralSolver`]); run by [`Scenario::run_lateral`]:
/// `{"contact_offset_m": 0.01}`, every other field optional.
///
/// * The wheel is `rigid` ([`CoupledWheel::rigid`] with the lateral mass below) or `modal` (its
///   modes become [`CoupledMode`]s with radial shape `1/√(modal mass)` and lateral shape 0: no
///   axial motion at the contact, so its cross receptance is 0); a mass–spring wheel is refused.
/// * The contact is a Hertz law built from its geometry (the creep law needs the patch).
/// * The track is `standard_fit` or a `fit` of a Timoshenko or Euler–Bernoulli track: its
///   rational fit is the vertical receptance; the lateral bending and roll receptances are those
///   of [`LateralTrack::standard`], fitted with [`FitOptions::default`] (the lateral one at
///   order 6) when the scenario runs.
/// * The integrator is `rk4` or `dormand_prince`; `wheels` and the outputs that need the linear
///   vertical model (`linear`, `equivalent_roughness`, `advice`, `sound`) are refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LateralConfig {
    /// The contact's lateral offset from the rail's centre line `e`, m (within ±0.1 m).
    pub contact_offset_m: f64,
    /// The contact's height above the rail's shear centre `h`, m (default 0.13, in `[0, 0.5]`).
    #[serde(default = "default_contact_height_m")]
    pub contact_height_m: f64,
    /// The wheel's lateral mass, kg (default: its vertical rigid mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_mass_kg: Option<f64>,
    /// The shear modulus of wheel and rail steel, Pa (default 8.1e10).
    #[serde(default = "default_shear_modulus_pa")]
    pub shear_modulus_pa: f64,
    /// The friction coefficient the creep force saturates at (default 0.3; `null`: no
    /// saturation, [`KalkerCreep::without_saturation`]).
    #[serde(default = "default_friction_coefficient")]
    pub friction_coefficient: Option<f64>,
    /// Whether the creep force couples wheel and rail laterally (default true; false: the
    /// vertical-only model, [`LateralSolver::without_lateral_coupling`]).
    #[serde(default = "yes")]
    pub coupled: bool,
}

impl LateralConfig {
    /// A coupled contact at `contact_offset_m` with every other field at its default.
    pub fn at_offset_m(contact_offset_m: f64) -> Self {
        Self {
            contact_offset_m,
            contact_height_m: default_contact_height_m(),
            lateral_mass_kg: None,
            shear_modulus_pa: default_shear_modulus_pa(),
            friction_coefficient: default_friction_coefficient(),
            coupled: true,
        }
    }
}

/// The serialised form of a [`Scenario`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// The wheel.
    pub wheel: AnyWheel,
    /// The track.
    pub track: TrackConfig,
    /// The contact law.
    pub contact: AnyContact,
    /// Run the contact law's tangent at the preload instead (paper eq. 2); default false.
    #[serde(default)]
    pub linearise_contact: bool,
    /// The integrator (default: RK4 with automatic substeps).
    #[serde(default)]
    pub integrator: AnyIntegrator,
    /// The excitation.
    pub excitation: ExcitationConfig,
    /// Preload, sample rate, duration, settling.
    pub settings: RunSettings,
    /// Train speed, m/s (maps roughness wavelengths to frequencies).
    pub speed_m_per_s: f64,
    /// Bands of the summary's force spectrum and of every band output (default 50–5000 Hz).
    #[serde(default = "BandSet::rolling_noise")]
    pub bands: BandSet,
    /// What to compute besides the time history (default: nothing more).
    #[serde(default)]
    pub outputs: OutputSpec,
    /// Several wheels on the rail (only with [`TrackConfig::MovingLoadRail`]; run by
    /// [`Scenario::run_wheel_set`]). Left out: one wheel, run by [`Scenario::run`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheels: Option<WheelsConfig>,
    /// Vertical–lateral coupling at an offset contact (run by [`Scenario::run_lateral`]). Left
    /// out: the vertical model alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<LateralConfig>,
    /// Run the scenario for several seeds of its roughness (run by
    /// [`Scenario::run_ensemble`]; one wheel, a synthesised roughness): `{"seeds": 16}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ensemble: Option<EnsembleConfig>,
}

/// An ensemble of runs of one scenario over independent roughness realisations: seeds
/// `s, s + 1, …, s + seeds − 1` (`s` the excitation's seed, wrapping at `u64::MAX`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleConfig {
    /// The number of realisations (2 to [`MAX_ENSEMBLE_SEEDS`]).
    pub seeds: usize,
}

/// The most realisations of an ensemble.
pub const MAX_ENSEMBLE_SEEDS: usize = 100_000;
