//! Scenario files: a complete run (wheel, track, contact, integrator, excitation, run settings,
//! speed, bands) described in JSON. Requires the `serde` feature.
//!
//! The format is documented in `docs/scenario.md` (every snippet there is parsed by a test). The
//! models are the [`config`](crate::config) enums, whose serialised forms are the file format;
//! every value is validated exactly as its constructor validates it, and an error names the
//! field's path in the document. Numbers round-trip exactly through [`Scenario::to_json`] and
//! [`Scenario::from_json`].
//!
//! Besides the rational tracks (the preset fit, a fit of a continuous track, of a rail on
//! discrete supports at a position in the bay or of a pin-jointed rail at a distance from the
//! joint: [`FitTarget`]), a scenario may run the time-varying modal rail on discrete supports
//! ([`TrackConfig::MovingLoadRail`], at the scenario's speed), with one wheel
//! ([`Scenario::run`]) or several ([`ScenarioSpec::wheels`], [`Scenario::run_wheel_set`]).
//! With [`ScenarioSpec::lateral`] a scenario adds the lateral direction at an offset contact
//! ([`crate::lateral`], [`Scenario::run_lateral`]).
//!
//! ```
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "rigid": { "mass_kg": 600.0 } },
//!   "track": "standard_fit",
//!   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
//!   "integrator": { "rk4": { "substeps": null } },
//!   "excitation": { "sinusoid": { "amplitude_m": 5e-6, "frequency_hz": 500.0 } },
//!   "settings": { "preload_n": 100000.0, "duration_s": 0.02, "sample_rate_hz": 51200.0 },
//!   "speed_m_per_s": 27.8,
//!   "bands": { "low_hz": 500.0, "high_hz": 5000.0 }
//! }"#;
//! let out = Scenario::from_json(json)?.run()?;
//! assert!(out.summary().peak_force_n() > 100e3);
//! let bad = json.replace("600.0", "-1.0");
//! let e = Scenario::from_json(&bad).unwrap_err();
//! assert!(e.to_string().contains("wheel.rigid"), "{e}");
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::config::{AnyContact, AnyExcitation, AnyIntegrator, AnyTrack, AnyWheel};
use crate::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
use crate::contact::ContactLaw;
use crate::contact::Hertz;
use crate::defect::{MeasuredFlat, Passage, Profile, RailJoint, WheelFlat};
use crate::diagnostics::{self, Diagnostic};
use crate::error::{validate, Error, Result};
use crate::excitation::{Excitation, ProfileAtSpeed, Sinusoid, Smooth};
use crate::fit::{FitOptions, FitReport};
use crate::lateral::{
    CoupledMode, CoupledWheel, KalkerCreep, LateralRun, LateralSolver, LateralTrack,
    RationalLateralTrack,
};
use crate::limits::MAX_SYNTHESIS_SAMPLES;
use crate::linear::{Advice, Advisor, LinearCoupling};
use crate::observe::{Observer, PollSweep, Quiet, SweepObserver};
use crate::radiation::{NoiseModel, Radiation, SleeperRadiation, SoundPower};
use crate::roughness::{PaperRoughness, RoughnessSpectrum, Synthesis};
use crate::solver::{
    FullRecorder, InteractionSolver, RunSettings, Simulation, WheelSetRun, WheelSetSolver,
};
use crate::spectrum::{BandSet, BandSpectrum, Reference};
use crate::track::{
    DiscreteTrack, EulerBernoulliTrack, MovingLoadRail, MovingLoadRailBuilder, PinJointedTrack,
    RationalTrack, TimoshenkoTrack, TrackModel,
};
use crate::wheel::ModalWheel;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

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
    },
    /// A roughness spectrum in wavelength bands (a physical surface: the speed only maps it to
    /// frequency), synthesised at the scenario's speed.
    Roughness {
        /// The spectrum, dB re 1 µm.
        spectrum: RoughnessSpectrum,
        /// Seed of the random phases.
        seed: u64,
    },
    /// As `roughness`, the spectrum read from a CSV file (`wavelength_m,level_db`).
    RoughnessCsv {
        /// The file.
        path: PathBuf,
        /// Seed of the random phases.
        seed: u64,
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
    fn seed_mut(&mut self) -> Option<&mut u64> {
        match self {
            ExcitationConfig::PaperRoughness { seed, .. }
            | ExcitationConfig::Roughness { seed, .. }
            | ExcitationConfig::RoughnessCsv { seed, .. } => Some(seed),
            _ => None,
        }
    }

    /// Whether the excitation is a roughness spectrum (for the advisor; exactly the excitations
    /// with a seed).
    fn is_spectrum(&self) -> bool {
        matches!(
            self,
            ExcitationConfig::PaperRoughness { .. }
                | ExcitationConfig::Roughness { .. }
                | ExcitationConfig::RoughnessCsv { .. }
        )
    }

    /// Whether the excitation is an impact (a flat, a joint, a measured profile).
    fn is_impact(&self) -> bool {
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
    fn build(&self, preload_n: f64) -> Result<Option<Box<dyn ContactFilter>>> {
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

fn yes() -> bool {
    true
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
    fn is_all(&self) -> bool {
        *self == ExcitedWheels::All
    }
}

impl WheelsConfig {
    /// The offsets checked: at least one wheel and at most
    /// [`MAX_WHEELS`](crate::linear::MAX_WHEELS), finite, strictly decreasing.
    fn check(&self) -> Result<()> {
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

fn default_contact_height_m() -> f64 {
    0.13
}

fn default_shear_modulus_pa() -> f64 {
    8.1e10
}

fn default_friction_coefficient() -> Option<f64> {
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

/// The parts of a lateral scenario that need no fit: the coupled wheel and the creep law.
struct LateralParts {
    wheel: CoupledWheel,
    hertz: Hertz,
    creep: KalkerCreep,
}

/// The rules of a lateral scenario (checked when it is read), and the parts they build.
fn lateral_parts(s: &ScenarioSpec, l: &LateralConfig) -> Result<LateralParts> {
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
    )?;
    let hertz = match &s.contact {
        AnyContact::Hertz(h) if h.geometry().is_some() => *h,
        _ => {
            return Err(Error::input(
                "contact",
                "the lateral creep law needs the contact patch: give a Hertz law from its geometry, {\"hertz\": {\"geometry\": {...}}}",
            ))
        }
    };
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
    let wheel = CoupledWheel::rigid(mass, lateral_mass)
        .map_err(|e| match e.parameter() {
            Some("lateral_mass_kg") => e.within(field),
            _ => e.within("wheel"),
        })?
        .with_modes(&modes)
        .map_err(|e| e.within("wheel"))?;
    let creep = KalkerCreep::new(&hertz, s.settings.preload_n(), l.shear_modulus_pa).map_err(
        |e| match e.parameter() {
            Some("shear_modulus_pa") => e.within(field),
            _ => e.within("contact.hertz"),
        },
    )?;
    let creep = match l.friction_coefficient {
        Some(mu) => creep
            .with_friction_coefficient(mu)
            .map_err(|e| e.within(field))?,
        None => creep.without_saturation(),
    };
    Ok(LateralParts {
        wheel,
        hertz,
        creep,
    })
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
}

/// A complete run, validated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ScenarioSpec", into = "ScenarioSpec")]
pub struct Scenario {
    s: ScenarioSpec,
    /// The folder relative file paths are taken from.
    base: Option<PathBuf>,
}

fn check_arrival(name: &str, arrival_s: Option<f64>) -> Result<()> {
    match arrival_s {
        Some(t) => validate::in_range(name, t, 0.0, 1e6).map(|_| ()),
        None => Ok(()),
    }
}

impl TryFrom<ScenarioSpec> for Scenario {
    type Error = Error;
    fn try_from(s: ScenarioSpec) -> Result<Self> {
        validate::in_limits(
            "speed_m_per_s",
            s.speed_m_per_s,
            &crate::limits::SPEED_M_PER_S,
        )?;
        match &s.excitation {
            ExcitationConfig::PaperRoughness {
                fixed_at_speed_m_per_s: Some(v),
                ..
            } => {
                validate::in_limits(
                    "excitation.paper_roughness.fixed_at_speed_m_per_s",
                    *v,
                    &crate::limits::SPEED_M_PER_S,
                )?;
            }
            ExcitationConfig::Flat { arrival_s, .. } => {
                check_arrival("excitation.flat.arrival_s", *arrival_s)?;
            }
            ExcitationConfig::MeasuredFlat {
                arrival_s,
                wheel_radius_m,
                ..
            } => {
                check_arrival("excitation.measured_flat.arrival_s", *arrival_s)?;
                validate::in_range(
                    "excitation.measured_flat.wheel_radius_m",
                    *wheel_radius_m,
                    1e-3,
                    10.0,
                )?;
            }
            ExcitationConfig::Joint {
                arrival_s,
                wheel_radius_m,
                ..
            } => {
                check_arrival("excitation.joint.arrival_s", *arrival_s)?;
                if let Some(r) = wheel_radius_m {
                    validate::in_range("excitation.joint.wheel_radius_m", *r, 1e-3, 10.0)?;
                }
            }
            ExcitationConfig::MeasuredProfile {
                start_m: Some(x), ..
            } => {
                validate::in_range(
                    "excitation.measured_profile.start_m",
                    *x,
                    -crate::limits::MAX_POSITION_M,
                    crate::limits::MAX_POSITION_M,
                )?;
            }
            _ => {}
        }
        match &s.track {
            TrackConfig::Fit {
                target: FitTarget::Discrete { position_m, .. },
                ..
            } => {
                validate::in_range(
                    "track.fit.target.discrete.position_m",
                    *position_m,
                    -1e6,
                    1e6,
                )?;
            }
            TrackConfig::Fit {
                target: FitTarget::PinJointed { distance_m, .. },
                ..
            } => {
                validate::in_range(
                    "track.fit.target.pin_jointed.distance_m",
                    *distance_m,
                    -1e6,
                    1e6,
                )?;
            }
            TrackConfig::MovingLoadRail(b) => check_moving_load_rail(&s, b)?,
            _ => {}
        }
        if s.wheels.is_some() && !matches!(s.track, TrackConfig::MovingLoadRail(_)) {
            return Err(Error::input(
                "wheels",
                "needs the moving_load_rail track (the wheels are coupled through its modes)",
            ));
        }
        let o = &s.outputs;
        if o.advice && !s.excitation.is_spectrum() {
            return Err(Error::input(
                "outputs.advice",
                "needs a roughness spectrum excitation (paper_roughness, roughness, roughness_csv)",
            ));
        }
        if o.fit_report
            && matches!(
                s.track,
                TrackConfig::Model(_) | TrackConfig::MovingLoadRail(_)
            )
        {
            return Err(Error::input(
                "outputs.fit_report",
                "needs a fitted track (standard_fit or fit)",
            ));
        }
        if let Some(sound) = &o.sound {
            sound.filter.build(s.settings.preload_n())?;
        }
        if let Some(l) = &s.lateral {
            lateral_parts(&s, l)?;
        }
        Ok(Self { s, base: None })
    }
}

impl From<Scenario> for ScenarioSpec {
    fn from(s: Scenario) -> Self {
        s.s
    }
}

/// The moving-load rail at the scenario's speed (its own speed 0 or the same).
fn moving_load_rail(b: &MovingLoadRailBuilder, speed_m_per_s: f64) -> Result<MovingLoadRail> {
    let field = "track.moving_load_rail";
    let rail = b
        .speed_m_per_s(speed_m_per_s)
        .build()
        .map_err(|e| e.within(field))?;
    // the builder's own speed (private) by comparison: left out (0) or the scenario's
    if *b != b.speed_m_per_s(0.0) && *b != b.speed_m_per_s(speed_m_per_s) {
        let own = b.build().map_err(|e| e.within(field))?.speed_m_per_s();
        return Err(Error::param(
            "track.moving_load_rail.speed_m_per_s",
            own,
            format!(
                "differs from the scenario's speed_m_per_s ({speed_m_per_s:e} m/s), at which the rail runs: leave it out"
            ),
        ));
    }
    Ok(rail)
}

/// The last time of a run, s (the last sample, settling included; as the solvers count it).
fn run_end_s(st: &RunSettings) -> f64 {
    (st.settling_samples() + st.recorded_samples()).saturating_sub(1) as f64 / st.sample_rate_hz()
}

/// Refuses the exponential integrator and the outputs that need the linear vertical model, each
/// with its reason (for the scenario kinds that have neither).
fn refuse_exponential_and_linear_outputs(
    s: &ScenarioSpec,
    integrator_reason: &str,
    output_reason: &str,
) -> Result<()> {
    if matches!(s.integrator, AnyIntegrator::Exponential(_)) {
        return Err(Error::input("integrator", integrator_reason));
    }
    let o = &s.outputs;
    for (asked, name) in [
        (o.linear, "outputs.linear"),
        (o.equivalent_roughness, "outputs.equivalent_roughness"),
        (o.advice, "outputs.advice"),
        (o.sound.is_some(), "outputs.sound"),
    ] {
        if asked {
            return Err(Error::input(name, output_reason));
        }
    }
    Ok(())
}

/// The checks of a moving-load rail scenario that need the rail: its parameters (named), its
/// speed, the wheels' offsets on it, the run's duration against the rail's length, and what the
/// outputs and the integrator need.
fn check_moving_load_rail(s: &ScenarioSpec, b: &MovingLoadRailBuilder) -> Result<()> {
    let rail = moving_load_rail(b, s.speed_m_per_s)?;
    refuse_exponential_and_linear_outputs(
        s,
        "the exponential integrator needs a time-invariant track, and the moving-load rail changes as the wheel rolls: use rk4 or dormand_prince",
        "needs a time-invariant track (the moving-load rail's receptance changes along the bay): fit a discrete track at a position instead",
    )?;
    let (until, who) = match &s.wheels {
        Some(w) => {
            w.check()?;
            let set = WheelSetSolver::new(
                &s.wheel,
                rail.clone(),
                &s.contact,
                s.integrator,
                w.offsets_m.clone(),
            )
            .map_err(|e| e.within("wheels"))?;
            (set.valid_until_s(), "the leading wheel")
        }
        None => (rail.valid_until_s(), "the contact"),
    };
    let end = run_end_s(&s.settings);
    if end > until {
        return Err(Error::param(
            "settings.duration_s",
            s.settings.duration_s(),
            format!(
                "with the settling time the run lasts {end:e} s, but at {:e} m/s {who} comes within a quarter of the rail's length ({:e} m) of its end after {until:e} s: use more bays (track.moving_load_rail.bays), a shorter run or a start further back (start_m)",
                s.speed_m_per_s,
                0.25 * rail.length_m()
            ),
        ));
    }
    Ok(())
}

/// The summary written next to the time history.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    peak_force_n: f64,
    min_force_n: f64,
    contact_loss_fraction: f64,
    force_spectrum: BandSpectrum,
    lwa_db: Option<f64>,
    diagnostics: Vec<Diagnostic>,
}

impl Summary {
    /// Peak contact force, N.
    pub fn peak_force_n(&self) -> f64 {
        self.peak_force_n
    }
    /// Minimum contact force, N.
    pub fn min_force_n(&self) -> f64 {
        self.min_force_n
    }
    /// Fraction of samples with `F ≤ 0`.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.contact_loss_fraction
    }
    /// One-third-octave spectrum of `F − W`, dB re 1 N.
    pub fn force_spectrum(&self) -> &BandSpectrum {
        &self.force_spectrum
    }
    /// The A-weighted sound power level, dB(A) re 1 pW, when sound was asked for (and is not
    /// silence).
    pub fn lwa_db(&self) -> Option<f64> {
        self.lwa_db
    }
    /// The warnings of the run ([`crate::diagnostics`]).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The outcome of [`Scenario::run`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOutput {
    simulation: Simulation,
    summary: Summary,
    linear_force_spectrum: Option<BandSpectrum>,
    equivalent_roughness: Option<BandSpectrum>,
    advice: Option<Advice>,
    fit_report: Option<FitReport>,
    sound: Option<SoundPower>,
}

impl ScenarioOutput {
    /// The time histories.
    pub fn simulation(&self) -> &Simulation {
        &self.simulation
    }
    /// The summary.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
    /// The warnings of the run (also in the summary).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.summary.diagnostics
    }
    /// The linear prediction of the force spectrum (paper eq. 3), when asked for.
    pub fn linear_force_spectrum(&self) -> Option<&BandSpectrum> {
        self.linear_force_spectrum.as_ref()
    }
    /// The equivalent roughness of the non-linear force spectrum, when asked for.
    pub fn equivalent_roughness(&self) -> Option<&BandSpectrum> {
        self.equivalent_roughness.as_ref()
    }
    /// The advisor's verdict, when asked for.
    pub fn advice(&self) -> Option<&Advice> {
        self.advice.as_ref()
    }
    /// The track fit's report, when asked for.
    pub fn fit_report(&self) -> Option<&FitReport> {
        self.fit_report.as_ref()
    }
    /// The sound power, when asked for.
    pub fn sound(&self) -> Option<&SoundPower> {
        self.sound.as_ref()
    }
}

/// The summary of a [`Scenario::run_wheel_set`] (`summary.json` of `wheelrail run`): the
/// offsets, one [`Summary`] per wheel (in the order of the offsets, the leading wheel first;
/// no sound level), and the warnings of the excitation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelSetSummary {
    offsets_m: Vec<f64>,
    wheels: Vec<Summary>,
    diagnostics: Vec<Diagnostic>,
}

impl WheelSetSummary {
    /// The wheels' offsets, m (the leading wheel first).
    pub fn offsets_m(&self) -> &[f64] {
        &self.offsets_m
    }
    /// The summary of each wheel, in the order of the offsets (each with the warnings of its
    /// own force record).
    pub fn wheels(&self) -> &[Summary] {
        &self.wheels
    }
    /// The warnings of the excitation (shared by the wheels).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The outcome of [`Scenario::run_wheel_set`].
#[derive(Debug, Clone, PartialEq)]
pub struct WheelSetOutput {
    run: WheelSetRun,
    summary: WheelSetSummary,
}

impl WheelSetOutput {
    /// The force records.
    pub fn run(&self) -> &WheelSetRun {
        &self.run
    }
    /// The summary.
    pub fn summary(&self) -> &WheelSetSummary {
        &self.summary
    }
    /// Number of wheels.
    pub fn wheels(&self) -> usize {
        self.run.wheels()
    }
    /// The summary of each wheel, the leading wheel first.
    pub fn summaries(&self) -> &[Summary] {
        &self.summary.wheels
    }
    /// Every warning of the run: the excitation's, then each wheel's.
    pub fn diagnostics(&self) -> Vec<Diagnostic> {
        let mut all = self.summary.diagnostics.clone();
        for w in &self.summary.wheels {
            all.extend(w.diagnostics.iter().cloned());
        }
        all
    }
    /// The time history as CSV: `time_s` and each wheel's contact force,
    /// `wheel_0_force_n,wheel_1_force_n,…` (numbers that read back exactly).
    pub fn time_history_csv(&self) -> String {
        use std::fmt::Write;
        let r = &self.run;
        let mut s = String::from("time_s");
        for i in 0..r.wheels() {
            let _ = write!(s, ",wheel_{i}_force_n");
        }
        s.push('\n');
        for k in 0..r.len() {
            let _ = write!(s, "{:e}", r.start_time_s() + k as f64 / r.sample_rate_hz());
            for i in 0..r.wheels() {
                let _ = write!(s, ",{:e}", r.force_n(i)[k]);
            }
            s.push('\n');
        }
        s
    }
}

/// The summary of a [`Scenario::run_lateral`] (`summary.json` of `wheelrail run`): the vertical
/// force as [`Summary`] gives it (peak, minimum, contact-loss fraction, band spectrum of
/// `F_z − W`), the lateral creep force on the rail (peak magnitude, largest `|F_y| / F_z` in
/// contact, band spectrum of `F_y`), and the run's warnings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralSummary {
    peak_vertical_force_n: f64,
    min_vertical_force_n: f64,
    contact_loss_fraction: f64,
    vertical_force_spectrum: BandSpectrum,
    peak_lateral_force_n: f64,
    max_lateral_to_normal_ratio: f64,
    lateral_force_spectrum: BandSpectrum,
    diagnostics: Vec<Diagnostic>,
}

impl LateralSummary {
    /// Peak vertical (normal) contact force, N.
    pub fn peak_vertical_force_n(&self) -> f64 {
        self.peak_vertical_force_n
    }
    /// Minimum vertical contact force, N.
    pub fn min_vertical_force_n(&self) -> f64 {
        self.min_vertical_force_n
    }
    /// Fraction of samples with `F_z ≤ 0`.
    pub fn contact_loss_fraction(&self) -> f64 {
        self.contact_loss_fraction
    }
    /// One-third-octave spectrum of `F_z − W`, dB re 1 N.
    pub fn vertical_force_spectrum(&self) -> &BandSpectrum {
        &self.vertical_force_spectrum
    }
    /// Peak `|F_y|` of the lateral creep force, N.
    pub fn peak_lateral_force_n(&self) -> f64 {
        self.peak_lateral_force_n
    }
    /// The largest `|F_y| / F_z` over the samples in contact
    /// ([`LateralRun::max_lateral_to_normal_ratio`]).
    pub fn max_lateral_to_normal_ratio(&self) -> f64 {
        self.max_lateral_to_normal_ratio
    }
    /// One-third-octave spectrum of `F_y`, dB re 1 N.
    pub fn lateral_force_spectrum(&self) -> &BandSpectrum {
        &self.lateral_force_spectrum
    }
    /// The warnings of the run ([`crate::diagnostics`]).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

/// The reports of the three rational fits of a lateral scenario's track (`fit_report.json` of
/// `wheelrail run`): the vertical one is the scenario's own track fit (the preset report for
/// `standard_fit`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LateralFitReports {
    /// The vertical bending receptance's fit.
    pub vertical: FitReport,
    /// The lateral bending receptance's fit (order 6).
    pub lateral: FitReport,
    /// The roll receptance's fit.
    pub roll: FitReport,
}

/// The outcome of [`Scenario::run_lateral`].
#[derive(Debug, Clone, PartialEq)]
pub struct LateralOutput {
    run: LateralRun,
    summary: LateralSummary,
    fit_reports: Option<LateralFitReports>,
}

impl LateralOutput {
    /// The time histories.
    pub fn run(&self) -> &LateralRun {
        &self.run
    }
    /// The summary.
    pub fn summary(&self) -> &LateralSummary {
        &self.summary
    }
    /// The warnings of the run (also in the summary).
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.summary.diagnostics
    }
    /// The three track fits' reports, when `outputs.fit_report` asked for them.
    pub fn fit_reports(&self) -> Option<&LateralFitReports> {
        self.fit_reports.as_ref()
    }
    /// The time history as CSV,
    /// `time_s,vertical_force_n,lateral_force_n,compression_m,wheel_lateral_m,rail_lateral_m`
    /// (numbers that read back exactly).
    pub fn time_history_csv(&self) -> String {
        use std::fmt::Write;
        let r = &self.run;
        let mut s = String::from(
            "time_s,vertical_force_n,lateral_force_n,compression_m,wheel_lateral_m,rail_lateral_m\n",
        );
        for k in 0..r.len() {
            let _ = writeln!(
                s,
                "{:e},{:e},{:e},{:e},{:e},{:e}",
                r.start_time_s() + k as f64 / r.sample_rate_hz(),
                r.vertical_force_n()[k],
                r.lateral_force_n()[k],
                r.compression_m()[k],
                r.wheel_lateral_m()[k],
                r.rail_lateral_m()[k]
            );
        }
        s
    }
}

/// Parses any configuration type from JSON with the path of an error in the document.
///
/// # Errors
/// [`Error::Scenario`] with the path (e.g. `wheel.mass_spring.mass_kg`) and what is wrong.
pub fn from_json_str<T: serde::de::DeserializeOwned>(json: &str) -> Result<T> {
    let mut de = serde_json::Deserializer::from_str(json);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| Error::Scenario {
        path: e.path().to_string(),
        reason: e.inner().to_string(),
    })?;
    de.end().map_err(|e| Error::Scenario {
        path: ".".into(),
        reason: e.to_string(),
    })?;
    Ok(value)
}

/// Largest file a scenario reads, bytes.
const MAX_FILE_BYTES: u64 = 1 << 29;

/// Reads a text file, with the error naming `field` and the file: a regular file only (not a
/// device or a pipe, which could block or never end), at most [`MAX_FILE_BYTES`] read.
fn read_text(field: &str, path: &Path) -> Result<String> {
    use std::io::Read;
    let fail = |reason: String| Error::Scenario {
        path: field.into(),
        reason,
    };
    let meta = std::fs::metadata(path)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    if !meta.is_file() {
        return Err(fail(format!("{} is not a regular file", path.display())));
    }
    let file = std::fs::File::open(path)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read {}: {e}", path.display())))?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(fail(format!(
            "{} holds more than {MAX_FILE_BYTES} bytes",
            path.display()
        )));
    }
    String::from_utf8(bytes).map_err(|e| fail(format!("{} is not UTF-8 text: {e}", path.display())))
}

/// Reads a text file as a scenario does (a regular file of at most 512 MiB), for a program that
/// reads the files a user names.
///
/// # Errors
/// [`Error::Scenario`] naming `field` and the file.
pub fn read_text_file(field: &str, path: impl AsRef<Path>) -> Result<String> {
    read_text(field, path.as_ref())
}

/// The excitation of a scenario with what the outputs and the checks need to know of it.
struct Built {
    excitation: AnyExcitation,
    /// The roughness table of a spectrum excitation.
    spectrum: Option<RoughnessSpectrum>,
    diagnostics: Vec<Diagnostic>,
    /// The time of `excitation` at which the run starts for a wheel at offset 0, s (a defect's
    /// passage built over a widened [`Window`] starts earlier).
    origin_s: f64,
}

/// Extra time a defect's passage covers before the run starts and after it ends, s: the wheels
/// behind and ahead of offset 0 meet it later and earlier.
#[derive(Debug, Clone, Copy, Default)]
struct Window {
    before_s: f64,
    after_s: f64,
}

/// An excitation advanced by `shift_s`: `r(t + shift_s)` (a wheel ahead meets the rail's
/// features earlier).
struct Shifted<'a> {
    inner: &'a AnyExcitation,
    shift_s: f64,
}

impl Excitation for Shifted<'_> {
    #[inline]
    fn displacement_m(&self, t_s: f64) -> f64 {
        self.inner.displacement_m(t_s + self.shift_s)
    }
}

impl Scenario {
    /// From its parts.
    ///
    /// # Errors
    /// A speed outside `(0, 1000]` m/s; an arrival time or wheel radius out of range; an output
    /// that the excitation or the track cannot give (advice without a roughness spectrum, a fit
    /// report without a fit); an invalid contact filter.
    pub fn new(spec: ScenarioSpec) -> Result<Self> {
        Self::try_from(spec)
    }

    /// The parts.
    pub fn spec(&self) -> &ScenarioSpec {
        &self.s
    }

    /// Parses a JSON scenario (relative file paths in it are taken from the working directory).
    ///
    /// # Errors
    /// [`Error::Scenario`] naming the path of an unknown, missing, ill-typed or invalid field.
    pub fn from_json(json: &str) -> Result<Self> {
        from_json_str(json)
    }

    /// Reads a JSON scenario file; relative file paths in it are taken from its folder.
    ///
    /// # Errors
    /// [`Error::Scenario`]: a file that cannot be read, or as [`Scenario::from_json`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = read_text(".", path)?;
        Ok(Self::from_json(&text)?.with_base_dir(path.parent().map(Path::to_path_buf)))
    }

    /// The same scenario with relative file paths taken from `dir` (`None`: the working
    /// directory).
    #[must_use]
    pub fn with_base_dir(mut self, dir: Option<PathBuf>) -> Self {
        self.base = dir.filter(|d| !d.as_os_str().is_empty());
        self
    }

    /// The scenario as pretty JSON (numbers written so that they read back exactly).
    ///
    /// # Errors
    /// None for a validated scenario (every number is finite).
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| Error::Scenario {
            path: ".".into(),
            reason: e.to_string(),
        })
    }

    fn resolve(&self, path: &Path) -> PathBuf {
        match &self.base {
            Some(b) if path.is_relative() => b.join(path),
            _ => path.to_path_buf(),
        }
    }

    /// Reads a referenced CSV file and parses it with `parse`, errors naming `field`.
    fn read_csv<T>(&self, field: &str, path: &Path, parse: fn(&str) -> Result<T>) -> Result<T> {
        let full = self.resolve(path);
        let text = read_text(field, &full)?;
        parse(&text).map_err(|e| Error::Scenario {
            path: field.into(),
            reason: format!("{}: {e}", full.display()),
        })
    }

    /// A measured profile from a CSV file as a [`Profile`].
    fn read_profile(&self, field: &str, path: &Path) -> Result<Profile> {
        let (x, r) = self.read_csv(field, path, crate::csv::profile_from_csv)?;
        Profile::new(x, r).map_err(|e| Error::Scenario {
            path: field.into(),
            reason: format!("{}: {e}", self.resolve(path).display()),
        })
    }

    /// The contact-patch length `2a` at the preload: the scenario's Hertz law if it has a
    /// geometry, otherwise the standard wheel/rail geometry's.
    fn patch_length_m(&self) -> Result<f64> {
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
    fn passage(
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

    fn build(&self) -> Result<Built> {
        self.build_in(Window::default())
    }

    /// The excitation of a wheel at offset 0, a defect's passage widened by `window` (its
    /// time origin then `window.before_s` earlier: [`Built::origin_s`]).
    fn build_in(&self, window: Window) -> Result<Built> {
        let st = &self.s.settings;
        let v = self.s.speed_m_per_s;
        let n = (st.settling_samples() + st.recorded_samples()).max(2);
        let synth = |spec: RoughnessSpectrum, seed: u64, mut diagnostics: Vec<Diagnostic>| {
            let s = Synthesis::builder()
                .speed_m_per_s(v)
                .sample_rate_hz(st.sample_rate_hz())
                .samples(crate::limits::check(
                    "settings.duration_s",
                    n as usize,
                    MAX_SYNTHESIS_SAMPLES,
                    "synthesised samples",
                )?)
                .seed(seed)
                .build()?;
            diagnostics.extend(diagnostics::band_coverage(&spec, v, self.s.bands)?);
            Ok(Built {
                excitation: AnyExcitation::History(spec.synthesize(&s)?),
                spectrum: Some(spec),
                diagnostics,
                origin_s: 0.0,
            })
        };
        let profile = |p: ProfileAtSpeed, origin_s: f64| -> Result<Built> {
            let diagnostics = diagnostics::profile_excitation(&p, st, self.patch_length_m()?);
            Ok(Built {
                excitation: AnyExcitation::Profile(p),
                spectrum: None,
                diagnostics,
                origin_s,
            })
        };
        let plain = |excitation| Built {
            excitation,
            spectrum: None,
            diagnostics: Vec::new(),
            origin_s: 0.0,
        };
        match &self.s.excitation {
            ExcitationConfig::Smooth => Ok(plain(AnyExcitation::Smooth(Smooth))),
            ExcitationConfig::Sinusoid(s) => Ok(plain(AnyExcitation::Sinusoid(*s))),
            ExcitationConfig::PaperRoughness {
                case,
                seed,
                fixed_at_speed_m_per_s,
            } => match fixed_at_speed_m_per_s {
                Some(v0) => synth(case.fixed_at(*v0)?, *seed, Vec::new()),
                None => synth(
                    case.spectrum(v)?,
                    *seed,
                    vec![Diagnostic::RoughnessRescaledWithSpeed {
                        case: *case,
                        speed_m_per_s: v,
                        r_rms_m: case.rms_m(),
                    }],
                ),
            },
            ExcitationConfig::Roughness { spectrum, seed } => {
                synth(spectrum.clone(), *seed, Vec::new())
            }
            ExcitationConfig::RoughnessCsv { path, seed } => {
                let spectrum = self.read_csv(
                    "excitation.roughness_csv.path",
                    path,
                    crate::csv::roughness_spectrum_from_csv,
                )?;
                synth(spectrum, *seed, Vec::new())
            }
            ExcitationConfig::MeasuredProfile { path, start_m } => {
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
                profile(
                    ProfileAtSpeed::new(sampled, v, start_m.unwrap_or(x[0]))?,
                    0.0,
                )
            }
            ExcitationConfig::Flat {
                flat,
                arrival_s,
                spacing_m,
            } => {
                let pass = self.passage(
                    "excitation.flat",
                    *arrival_s,
                    spacing_m.unwrap_or(2e-5),
                    window,
                )?;
                profile(
                    flat.excitation(&pass)
                        .map_err(|e| e.within("excitation.flat"))?,
                    window.before_s,
                )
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
                profile(
                    flat.excitation(&pass).map_err(|e| e.within(field))?,
                    window.before_s,
                )
            }
            ExcitationConfig::Joint {
                joint,
                wheel_radius_m,
                arrival_s,
                spacing_m,
            } => {
                let field = "excitation.joint";
                let end = st.settle_s() + st.duration_s();
                if let Some(t) = arrival_s.filter(|t| *t > end) {
                    return Err(Error::param(
                        "excitation.joint.arrival_s",
                        t,
                        format!("is after the run ends ({end:e} s): the wheel would never reach the joint"),
                    ));
                }
                let pass = self.passage(field, *arrival_s, spacing_m.unwrap_or(5e-5), window)?;
                let r = wheel_radius_m.unwrap_or(crate::presets::WHEEL_RADIUS_M);
                profile(
                    joint.excitation(&pass, r).map_err(|e| e.within(field))?,
                    window.before_s,
                )
            }
        }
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
    fn run_on_track<O: Observer + ?Sized>(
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
    fn run_on<T: TrackModel, O: Observer + ?Sized>(
        &self,
        track: &T,
        report: Option<FitReport>,
        observer: &mut O,
    ) -> Result<ScenarioOutput> {
        let s = &self.s;
        let (w, fs, v, bands) = (
            s.settings.preload_n(),
            s.settings.sample_rate_hz(),
            s.speed_m_per_s,
            s.bands,
        );
        let built = self.build()?;
        let contact = if s.linearise_contact {
            AnyContact::Linear(s.contact.linearised(w)?)
        } else {
            s.contact.clone()
        };
        let solver = InteractionSolver::new(&s.wheel, track, &contact, &s.integrator);
        let simulation = solver.run_with(
            &built.excitation,
            &s.settings,
            FullRecorder::default(),
            observer,
        )?;
        // one transform of the force record serves its band spectrum and the sound
        let lines = crate::hybrid::ForceLines::of(simulation.force_n(), fs, w, bands)?;
        let mut diagnostics = built.diagnostics;
        if s.excitation.is_impact() {
            diagnostics.extend(diagnostics::sampled_peak(simulation.force_n(), fs, w));
        }
        let o = &s.outputs;
        let coupling = if o.linear || o.equivalent_roughness || o.sound.is_some() {
            Some(LinearCoupling::from_contact(&s.wheel, track, &contact, w)?)
        } else {
            None
        };
        let linear_force_spectrum = match (&coupling, o.linear) {
            (Some(c), true) => {
                let r = match &built.spectrum {
                    Some(sp) => sp.to_frequency_bands(v, bands)?,
                    None => BandSpectrum::from_signal(
                        simulation.excitation_m(),
                        fs,
                        bands,
                        Reference::Displacement,
                    )?,
                };
                Some(c.force_spectrum(&r)?)
            }
            _ => None,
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
            (Some(c), Some(spec)) => Some(self.sound(spec, &lines, c, &contact)?),
            _ => None,
        };
        let summary = Summary {
            peak_force_n: simulation.peak_force_n(),
            min_force_n: simulation.min_force_n(),
            contact_loss_fraction: simulation.contact_loss_fraction(),
            force_spectrum: lines.spectrum,
            // silence (−∞) is no level: the summary and the sweep rows stay finite
            lwa_db: sound
                .as_ref()
                .map(SoundPower::lwa_db)
                .filter(|l| l.is_finite()),
            diagnostics,
        };
        Ok(ScenarioOutput {
            simulation,
            summary,
            linear_force_spectrum,
            equivalent_roughness,
            advice,
            fit_report: if o.fit_report { report } else { None },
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
        let (w, fs, v, bands) = (
            s.settings.preload_n(),
            s.settings.sample_rate_hz(),
            s.speed_m_per_s,
            s.bands,
        );
        let rail = moving_load_rail(b, v)?;
        let offsets = wheels.offsets_m.clone();
        // the offsets are validated and listed from the leading wheel back
        let (lead, last) = (offsets[0], offsets[offsets.len() - 1]);
        let window = Window {
            before_s: (-last).max(0.0) / v,
            after_s: lead.max(0.0) / v,
        };
        let built = self.build_in(window)?;
        let contact = if s.linearise_contact {
            AnyContact::Linear(s.contact.linearised(w)?)
        } else {
            s.contact.clone()
        };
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
        let mut summaries = Vec::with_capacity(run.wheels());
        for i in 0..run.wheels() {
            let force = run.force_n(i);
            let lines = crate::hybrid::ForceLines::of(force, fs, w, bands)?;
            let mut diagnostics = Vec::new();
            if s.excitation.is_impact() {
                diagnostics.extend(diagnostics::sampled_peak(force, fs, w));
            }
            summaries.push(Summary {
                peak_force_n: run.peak_force_n(i),
                min_force_n: force.iter().copied().fold(f64::INFINITY, f64::min),
                contact_loss_fraction: run.samples_without_contact(i) as f64 / run.len() as f64,
                force_spectrum: lines.spectrum,
                lwa_db: None,
                diagnostics,
            });
        }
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
        let (fz, fy) = (run.vertical_force_n(), run.lateral_force_n());
        let vertical_lines = crate::hybrid::ForceLines::of(fz, fs, w, bands)?;
        let lateral_lines = crate::hybrid::ForceLines::of(fy, fs, 0.0, bands)?;
        let mut diagnostics = built.diagnostics;
        if s.excitation.is_impact() {
            diagnostics.extend(diagnostics::sampled_peak(fz, fs, w));
        }
        let lost = run.samples_without_contact();
        let summary = LateralSummary {
            peak_vertical_force_n: fz.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            min_vertical_force_n: fz.iter().copied().fold(f64::INFINITY, f64::min),
            contact_loss_fraction: lost as f64 / run.len().max(1) as f64,
            vertical_force_spectrum: vertical_lines.spectrum,
            peak_lateral_force_n: run.peak_lateral_force_n(),
            max_lateral_to_normal_ratio: run.max_lateral_to_normal_ratio(),
            lateral_force_spectrum: lateral_lines.spectrum,
            diagnostics,
        };
        Ok(LateralOutput {
            run,
            summary,
            fit_reports: s.outputs.fit_report.then_some(LateralFitReports {
                vertical: vertical_report,
                lateral: lateral_report,
                roll: roll_report,
            }),
        })
    }

    /// The sound power of a finished run through the hybrid chain.
    fn sound(
        &self,
        spec: &SoundSpec,
        lines: &crate::hybrid::ForceLines,
        coupling: &LinearCoupling,
        contact: &AnyContact,
    ) -> Result<SoundPower> {
        let s = &self.s;
        let w = s.settings.preload_n();
        let wheel = spec
            .detailed_wheel
            .clone()
            .unwrap_or_else(crate::presets::modal_wheel);
        let track = spec
            .detailed_track
            .unwrap_or_else(TimoshenkoTrack::standard);
        let mut model = NoiseModel::new(&wheel, &track, contact, w, Radiation::reference())?;
        if spec.sleepers {
            model = model
                .with_sleepers(&track, SleeperRadiation::reference())
                .map_err(|e| e.within("outputs.sound.sleepers"))?;
        }
        let filter = spec.filter.build(w)?;
        let run = |m: &NoiseModel| {
            m.from_force_lines(
                &lines.frequencies_hz,
                &lines.mean_squares_n2,
                coupling,
                s.speed_m_per_s,
                s.bands,
            )
        };
        match &filter {
            Some(f) => run(&model.with_filter(f.as_ref())),
            None => run(&model),
        }
    }
}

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

/// The track of a sweep's points (with its fit's report), built (fitted) once before they run.
type SharedTrack = Result<(AnyTrack, Option<FitReport>)>;

/// A validated sweep: point `i` is speed `i / (loads · seeds)`, load `(i / seeds) % loads`,
/// seed `i % seeds`, so that any machine computes any point alone and a sweep split into shards
/// (`i % n == k`) and merged equals the whole sweep bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SweepSpec", into = "SweepSpec")]
pub struct Sweep {
    s: SweepSpec,
}

impl TryFrom<SweepSpec> for Sweep {
    type Error = Error;
    fn try_from(mut s: SweepSpec) -> Result<Self> {
        if s.scenario.s.wheels.is_some() {
            return Err(Error::input(
                "scenario.wheels",
                "a sweep runs one wheel per point (leave out `wheels`)",
            ));
        }
        if s.scenario.s.lateral.is_some() {
            return Err(Error::input(
                "scenario.lateral",
                "a sweep runs the vertical model (leave out `lateral`)",
            ));
        }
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
    /// A-weighted sound power level, dB(A) re 1 pW (`None`: sound not asked for).
    pub lwa_db: Option<f64>,
    /// The number of warnings of the point's run (run the point's scenario alone,
    /// [`Sweep::scenario_at`], to read them).
    pub warnings: usize,
}

impl SweepRow {
    /// The CSV header of [`SweepRow::to_csv_line`].
    pub const CSV_HEADER: &'static str =
        "index,speed_m_per_s,load_n,seed,peak_force_n,min_force_n,contact_loss_fraction,lwa_db,warnings";

    /// The row as a CSV line (numbers that read back exactly; an empty field for `None`).
    pub fn to_csv_line(&self) -> String {
        format!(
            "{},{:e},{:e},{},{:e},{:e},{:e},{},{}",
            self.index,
            self.speed_m_per_s,
            self.load_n,
            self.seed.map(|s| s.to_string()).unwrap_or_default(),
            self.peak_force_n,
            self.min_force_n,
            self.contact_loss_fraction,
            self.lwa_db.map(|l| format!("{l:e}")).unwrap_or_default(),
            self.warnings
        )
    }

    /// A row from a line written by [`SweepRow::to_csv_line`].
    ///
    /// # Errors
    /// A line that does not hold nine fields of the right types.
    pub fn from_csv_line(line: &str) -> Result<Self> {
        let c: Vec<&str> = line.trim().split(',').collect();
        let shown: String = line.chars().take(80).collect();
        let bad = || Error::input("sweep row", format!("`{shown}` is not a sweep row"));
        if c.len() != 9 {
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
            warnings: c[8].parse().map_err(|_| bad())?,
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
        self.run_point_on(index, observer, None)
    }

    /// [`Sweep::run_point_observed`], on the track of `shared` (built once for all points)
    /// unless the track is a moving-load rail (built at each point's speed).
    fn run_point_on<O: Observer + ?Sized>(
        &self,
        index: usize,
        observer: &mut O,
        shared: Option<&SharedTrack>,
    ) -> Result<SweepRow> {
        let (sc, seed) = self.scenario_at(index)?;
        let o = match (shared, &sc.s.track) {
            // the points differ in speed, load and seed, never in their track
            (Some(built), t) if !matches!(t, TrackConfig::MovingLoadRail(_)) => built
                .as_ref()
                .map_err(Clone::clone)
                .and_then(|track| sc.run_on_track(observer, Some(track))),
            _ => sc.run_observed(observer),
        }
        .map_err(|e| e.within(&format!("points[{index}]")))?;
        Ok(SweepRow {
            index,
            speed_m_per_s: sc.s.speed_m_per_s,
            load_n: sc.s.settings.preload_n(),
            seed,
            peak_force_n: o.summary().peak_force_n(),
            min_force_n: o.summary().min_force_n(),
            contact_loss_fraction: o.summary().contact_loss_fraction(),
            lwa_db: o.summary().lwa_db(),
            warnings: o.diagnostics().len(),
        })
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
        let shared = match &self.s.scenario.s.track {
            TrackConfig::MovingLoadRail(_) => None,
            _ if indices.is_empty() => None,
            t => Some(t.build_with_report_observed(&mut PollSweep(observer))),
        };
        crate::study::sweep_points(
            indices.len(),
            observer,
            || (),
            |(), j| self.run_point_on(indices[j], &mut PollSweep(observer), shared.as_ref()),
        )
    }

    /// Reads a JSON sweep file; relative file paths in its scenario are taken from its folder.
    ///
    /// # Errors
    /// [`Error::Scenario`]: a file that cannot be read, or an invalid sweep.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = read_text(".", path)?;
        let mut sweep: Sweep = from_json_str(&text)?;
        sweep.s.scenario = sweep
            .s
            .scenario
            .with_base_dir(path.parent().map(Path::to_path_buf));
        Ok(sweep)
    }
}
