//! Scenario files: a complete run (wheel, track, contact, integrator, excitation, preload,
//! speed, duration, sample rate) described in JSON. Requires the `serde` feature.
//!
//! The format is documented in `docs/scenario.md`; every field is checked (unknown fields and
//! missing fields are errors naming the field).
//!
//! ```
//! # #[cfg(feature = "serde")] {
//! use wheelrail::scenario::Scenario;
//! let json = r#"{
//!   "wheel": { "rigid": { "mass_kg": 600.0 } },
//!   "track": { "standard_fit": { "order": 4 } },
//!   "contact": { "hertz": { "hertz_constant_n_per_m1_5": 9.41e10 } },
//!   "integrator": { "rk4": { "substeps": null } },
//!   "excitation": { "sinusoid": { "amplitude_m": 5e-6, "frequency_hz": 500.0 } },
//!   "preload_n": 100000.0, "speed_m_per_s": 27.8, "duration_s": 0.02, "sample_rate_hz": 51200.0,
//!   "band_range_hz": [500.0, 5000.0]
//! }"#;
//! let out = Scenario::from_json(json).unwrap().run().unwrap();
//! assert!(out.summary.peak_force_n > 100e3);
//! # }
//! ```

use crate::contact::{ContactGeometry, Hertz, LinearContact};
use crate::error::{validate, Error, Result};
use crate::excitation::{Excitation, Sinusoid, Smooth};
use crate::integrate::{DormandPrince, Integrator, Rk4, Substeps};
use crate::roughness::{PaperRoughness, RoughnessSpectrum, Synthesis};
use crate::solver::{InteractionSolver, RunSettings, Simulation};
use crate::spectrum::BandSet;
use crate::track::{FitOptions, Foundation, Rail, RationalTrack};
use crate::wheel::{MassSpringWheel, ModalWheel, RigidWheel, WheelModel};
use crate::ContactLaw;
use serde::{Deserialize, Serialize};

/// The wheel of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum WheelConfig {
    /// [`RigidWheel`].
    Rigid {
        /// Mass, kg.
        mass_kg: f64,
    },
    /// [`MassSpringWheel`].
    MassSpring {
        /// Wheel mass, kg.
        mass_kg: f64,
        /// Spring stiffness, N/m.
        stiffness_n_per_m: f64,
        /// Contact mass, kg.
        contact_mass_kg: f64,
        /// Damper across the spring, N s/m (default 0).
        #[serde(default)]
        damping_n_s_per_m: f64,
    },
    /// [`ModalWheel`] from a modal table.
    Modal {
        /// Rigid-body mass, kg.
        rigid_mass_kg: f64,
        /// Rows `[frequency_hz, damping_ratio, modal_mass_kg]`.
        modes: Vec<[f64; 3]>,
    },
    /// The synthetic 12-mode wheel.
    SyntheticModal,
}

/// The track of a scenario (always a rational track in the time domain).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TrackConfig {
    /// A fit of the standard Timoshenko track over 20–5000 Hz.
    StandardFit {
        /// Order of the rational fit.
        order: usize,
    },
    /// A fit of a Timoshenko track with the given rail and foundation.
    TimoshenkoFit {
        /// The rail.
        rail: Rail,
        /// The foundation.
        foundation: Foundation,
        /// Order of the fit.
        order: usize,
        /// Fit range, Hz.
        low_hz: f64,
        /// Fit range, Hz.
        high_hz: f64,
    },
    /// Given coefficients (paper eq. 4).
    Rational(RationalTrack),
}

/// The contact law of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ContactConfig {
    /// Non-linear Hertz with a given constant.
    Hertz {
        /// `C_H`, N/m^{3/2}.
        hertz_constant_n_per_m1_5: f64,
    },
    /// Non-linear Hertz from the geometry.
    HertzGeometry(ContactGeometry),
    /// Hertz with the given constant, linearised about the preload.
    LinearisedHertz {
        /// `C_H`, N/m^{3/2}.
        hertz_constant_n_per_m1_5: f64,
    },
}

/// The integrator of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum IntegratorConfig {
    /// [`Rk4`]; `substeps: null` chooses them automatically.
    Rk4 {
        /// Substeps per output sample, or `null` for automatic.
        substeps: Option<usize>,
    },
    /// [`DormandPrince`].
    DormandPrince {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (SI units of the states).
        atol: f64,
    },
}

/// The excitation of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ExcitationConfig {
    /// No roughness.
    Smooth,
    /// A sinusoid.
    Sinusoid {
        /// Amplitude, m.
        amplitude_m: f64,
        /// Frequency, Hz.
        frequency_hz: f64,
    },
    /// One of the paper's four roughness cases, synthesised at the scenario's speed.
    PaperRoughness {
        /// `moderate`, `intermediate`, `corrugated` or `extreme`.
        case: PaperRoughnessName,
        /// Seed of the random phases.
        seed: u64,
    },
    /// A roughness spectrum in wavelength bands, synthesised at the scenario's speed.
    Roughness {
        /// Band-centre wavelengths, m.
        wavelengths_m: Vec<f64>,
        /// Levels, dB re 1 µm.
        levels_db: Vec<f64>,
        /// Seed of the random phases.
        seed: u64,
    },
}

/// Names of the paper's roughness cases in scenario files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[allow(missing_docs)]
pub enum PaperRoughnessName {
    Moderate,
    Intermediate,
    Corrugated,
    Extreme,
}

impl From<PaperRoughnessName> for PaperRoughness {
    fn from(n: PaperRoughnessName) -> Self {
        match n {
            PaperRoughnessName::Moderate => PaperRoughness::Moderate,
            PaperRoughnessName::Intermediate => PaperRoughness::Intermediate,
            PaperRoughnessName::Corrugated => PaperRoughness::Corrugated,
            PaperRoughnessName::Extreme => PaperRoughness::Extreme,
        }
    }
}

/// A complete run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The wheel.
    pub wheel: WheelConfig,
    /// The track.
    pub track: TrackConfig,
    /// The contact law.
    pub contact: ContactConfig,
    /// The integrator.
    pub integrator: IntegratorConfig,
    /// The excitation.
    pub excitation: ExcitationConfig,
    /// Static wheel load, N.
    pub preload_n: f64,
    /// Train speed, m/s (maps roughness wavelengths to frequencies).
    pub speed_m_per_s: f64,
    /// Recorded duration, s.
    pub duration_s: f64,
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Simulated time before recording, s (default 0).
    #[serde(default)]
    pub settle_s: f64,
    /// Frequency range of the summary's force band spectrum, Hz (default 50–5000).
    #[serde(default = "default_bands")]
    pub band_range_hz: [f64; 2],
}

fn default_bands() -> [f64; 2] {
    [50.0, 5000.0]
}

/// The summary written next to the time history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Peak contact force, N.
    pub peak_force_n: f64,
    /// Minimum contact force, N.
    pub min_force_n: f64,
    /// Fraction of samples with `F ≤ 0`.
    pub contact_loss_fraction: f64,
    /// Nominal band centres of the force spectrum, Hz.
    pub band_nominal_hz: Vec<f64>,
    /// Force band levels of `F − W`, dB re 1 N.
    pub force_levels_db: Vec<f64>,
}

/// The outcome of [`Scenario::run`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioOutput {
    /// The time histories.
    pub simulation: Simulation,
    /// The summary.
    pub summary: Summary,
}

fn scenario_err(e: serde_json::Error) -> Error {
    Error::Scenario {
        reason: e.to_string(),
    }
}

impl Scenario {
    /// Parses a JSON scenario.
    ///
    /// # Errors
    /// [`Error::Scenario`] naming an unknown, missing or ill-typed field, with its line.
    pub fn from_json(json: &str) -> Result<Self> {
        serde_json::from_str(json).map_err(scenario_err)
    }

    /// The scenario as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scenario always serialises")
    }

    /// Builds the models and runs the scenario.
    ///
    /// # Errors
    /// Any invalid parameter (named), or a failing run.
    pub fn run(&self) -> Result<ScenarioOutput> {
        validate::positive("speed_m_per_s", self.speed_m_per_s)?;
        let settings = RunSettings::new(self.preload_n, self.sample_rate_hz, self.duration_s)
            .with_settling(self.settle_s);
        let track = match &self.track {
            // the preset is that very fit for order 4 (cached); other orders over its range
            TrackConfig::StandardFit { order: 4 } => crate::presets::standard_track_fit(),
            TrackConfig::StandardFit { order } => {
                let (lo, hi) = crate::presets::STANDARD_FIT_RANGE_HZ;
                RationalTrack::fit(
                    &crate::presets::standard_track(),
                    lo,
                    hi,
                    *order,
                    &FitOptions::default(),
                )?
                .0
            }
            TrackConfig::TimoshenkoFit {
                rail,
                foundation,
                order,
                low_hz,
                high_hz,
            } => {
                let t = crate::track::TimoshenkoTrack::new(*rail, *foundation)?;
                RationalTrack::fit(&t, *low_hz, *high_hz, *order, &FitOptions::default())?.0
            }
            TrackConfig::Rational(t) => t.clone(),
        };
        let excitation = self.excitation()?;
        let simulation = match &self.wheel {
            WheelConfig::Rigid { mass_kg } => {
                self.with_contact(RigidWheel::new(*mass_kg)?, track, &*excitation, &settings)
            }
            WheelConfig::MassSpring {
                mass_kg,
                stiffness_n_per_m,
                contact_mass_kg,
                damping_n_s_per_m,
            } => self.with_contact(
                MassSpringWheel::with_damping(
                    *mass_kg,
                    *stiffness_n_per_m,
                    *damping_n_s_per_m,
                    *contact_mass_kg,
                )?,
                track,
                &*excitation,
                &settings,
            ),
            WheelConfig::Modal {
                rigid_mass_kg,
                modes,
            } => {
                let rows: Vec<(f64, f64, f64)> = modes.iter().map(|m| (m[0], m[1], m[2])).collect();
                self.with_contact(
                    ModalWheel::from_table(*rigid_mass_kg, &rows)?,
                    track,
                    &*excitation,
                    &settings,
                )
            }
            WheelConfig::SyntheticModal => self.with_contact(
                ModalWheel::synthetic_freight(),
                track,
                &*excitation,
                &settings,
            ),
        }?;
        let bands = BandSet::new(self.band_range_hz[0], self.band_range_hz[1])?;
        let spectrum = simulation.force_band_spectrum(bands)?;
        let summary = Summary {
            peak_force_n: simulation.peak_force_n(),
            min_force_n: simulation.min_force_n(),
            contact_loss_fraction: simulation.contact_loss_fraction(),
            band_nominal_hz: bands.bands().map(|b| b.nominal_hz()).collect(),
            force_levels_db: spectrum.levels_db(),
        };
        Ok(ScenarioOutput {
            simulation,
            summary,
        })
    }

    fn excitation(&self) -> Result<Box<dyn Excitation>> {
        let n = ((self.settle_s + self.duration_s) * self.sample_rate_hz)
            .ceil()
            .max(2.0) as usize;
        let synth = |spec: RoughnessSpectrum, seed: u64| -> Result<Box<dyn Excitation>> {
            Ok(Box::new(spec.synthesize(&Synthesis::new(
                self.speed_m_per_s,
                self.sample_rate_hz,
                n,
                seed,
            ))?))
        };
        match &self.excitation {
            ExcitationConfig::Smooth => Ok(Box::new(Smooth)),
            ExcitationConfig::Sinusoid {
                amplitude_m,
                frequency_hz,
            } => Ok(Box::new(Sinusoid::new(*amplitude_m, *frequency_hz)?)),
            ExcitationConfig::PaperRoughness { case, seed } => synth(
                PaperRoughness::from(*case).spectrum(self.speed_m_per_s)?,
                *seed,
            ),
            ExcitationConfig::Roughness {
                wavelengths_m,
                levels_db,
                seed,
            } => synth(
                RoughnessSpectrum::new(wavelengths_m.clone(), levels_db.clone())?,
                *seed,
            ),
        }
    }

    fn with_contact<W: WheelModel>(
        &self,
        wheel: W,
        track: RationalTrack,
        exc: &dyn Excitation,
        s: &RunSettings,
    ) -> Result<Simulation> {
        match &self.contact {
            ContactConfig::Hertz {
                hertz_constant_n_per_m1_5,
            } => self.with_integrator(
                wheel,
                track,
                Hertz::new(*hertz_constant_n_per_m1_5)?,
                exc,
                s,
            ),
            ContactConfig::HertzGeometry(g) => {
                self.with_integrator(wheel, track, Hertz::from_geometry(g)?, exc, s)
            }
            ContactConfig::LinearisedHertz {
                hertz_constant_n_per_m1_5,
            } => {
                let lin =
                    LinearContact::about(&Hertz::new(*hertz_constant_n_per_m1_5)?, self.preload_n)?;
                self.with_integrator(wheel, track, lin, exc, s)
            }
        }
    }

    fn with_integrator<W: WheelModel, C: ContactLaw>(
        &self,
        wheel: W,
        track: RationalTrack,
        contact: C,
        exc: &dyn Excitation,
        s: &RunSettings,
    ) -> Result<Simulation> {
        fn go<W: WheelModel, C: ContactLaw, I: Integrator>(
            w: W,
            t: RationalTrack,
            c: C,
            i: I,
            e: &dyn Excitation,
            s: &RunSettings,
        ) -> Result<Simulation> {
            InteractionSolver::new(w, t, c, i).run(e, s)
        }
        match &self.integrator {
            IntegratorConfig::Rk4 { substeps } => {
                let rk4 = Rk4 {
                    substeps: substeps.map_or(Substeps::Auto, Substeps::Fixed),
                    ..Rk4::default()
                };
                go(wheel, track, contact, rk4, exc, s)
            }
            IntegratorConfig::DormandPrince { rtol, atol } => go(
                wheel,
                track,
                contact,
                DormandPrince::new(*rtol, *atol)?,
                exc,
                s,
            ),
        }
    }
}
