//! # wheelrail
//!
//! Wheel/rail interaction forces and rolling-noise excitation, including what linear models
//! miss: the non-linear Hertzian contact spring, loss of contact, and impacts at wheel flats and
//! rail joints. The crate follows Wu & Thompson's approach ("Wheel/rail rolling noise — the effects
//! of non-linearities in the contact zone"): simple but representative wheel and track models in
//! a time-stepping solver, compared with the linear frequency-domain coupling (paper eq. 3) that a
//! TWINS-style tool uses, and a hybrid method that turns the non-linear contact force back into an
//! equivalent roughness for a detailed linear model.
//!
//! ## A first example
//!
//! Synthesise the paper's "moderate" (tread-braked wheel) roughness at 100 km/h and check its
//! r.m.s. amplitude over 250–5000 Hz:
//!
//! ```
//! use wheelrail::roughness::{PaperRoughness, Synthesis};
//! use wheelrail::spectrum::BandSet;
//!
//! let v = 100.0 / 3.6; // m/s
//! let spectrum = PaperRoughness::Moderate.spectrum(v)?;
//! assert!((spectrum.rms_m(v, 250.0, 5000.0)? - 7.6e-6).abs() < 1e-12);
//!
//! let synthesis = Synthesis::builder().speed_m_per_s(v).sample_rate_hz(20_480.0).samples(20_480).seed(7).build()?;
//! let history = spectrum.synthesize(&synthesis)?;
//! let bands = history.band_spectrum(BandSet::new(250.0, 5000.0)?)?;
//! assert!((bands.rms() - 7.6e-6).abs() < 0.01e-6);
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! A non-linear time-domain run — rigid wheel, the paper's fitted fourth-order track, Hertzian
//! contact — compared with the linear model (the contact's tangent at the preload) on the same
//! roughness:
//!
//! ```
//! use wheelrail::integrate::Rk4;
//! use wheelrail::roughness::{PaperRoughness, Synthesis};
//! use wheelrail::solver::{InteractionSolver, RunSettings};
//! use wheelrail::spectrum::BandSet;
//! use wheelrail::{presets, wheel::RigidWheel};
//!
//! let (w, v, fs) = (50e3, 100.0 / 3.6, 32_768.0);
//! let synthesis = Synthesis::builder().speed_m_per_s(v).sample_rate_hz(fs).samples(16_384).seed(1).build()?;
//! let r = PaperRoughness::Corrugated.spectrum(v)?.synthesize(&synthesis)?;
//! let settings = RunSettings::builder().preload_n(w).sample_rate_hz(fs).duration_s(0.5).settle_s(0.05).build()?;
//! let solver = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), presets::hertz(), Rk4::default());
//! let nl = solver.run(&r, &settings)?;
//! let lin = solver.linearised(w)?.run(&r, &settings)?;
//! let bands = BandSet::rolling_noise();
//! let diff = nl.force_band_spectrum(bands)?.difference_db(&lin.force_band_spectrum(bands)?)?;
//! assert_eq!(diff.len(), 21);
//! assert!(nl.min_force_n() >= 0.0 && lin.min_force_n() < nl.min_force_n()); // the linear spring pulls
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! ## Conventions (stated once, used everywhere)
//!
//! * **Units**: SI throughout — N, m, s, kg, Hz, Pa. Names carry their unit where it is not
//!   obvious (`speed_m_per_s`, `mass_kg`); receptances are in m/N.
//! * **Signs**: vertical displacements are positive **downwards** (wheel `x_w`, rail `x_r`);
//!   roughness and defect inputs `r` are positive for an **indentation** (a dip in the running
//!   surface); the contact force `F` is positive in compression; the static wheel load is `W`.
//!   The contact compression is `d = x_w − x_r − r` (paper eq. 1).
//! * **Time convention**: harmonic quantities vary as `e^{iωt}`, so a receptance of a mass is
//!   `−1/(mω²)` and a passive system has `Im α ≤ 0`.
//! * **Levels**: force in dB re 1 N, displacement and roughness in dB re 1 µm (`20 log10`),
//!   velocity in dB re 1e-9 m/s, sound power in dB re 1 pW (`10 log10`); a contact filter is
//!   the band attenuation `10 log10 |H|²` (≤ 0 dB for a patch that averages).
//! * **Bands**: one-third-octave bands per IEC 61260-1, base 10: mid-band frequencies
//!   `1000 · 10^(x/10)` Hz, edges at `±1/20` decade, nominal labels 50, 63, 80 …; roughness is
//!   stated in one-third-octave wavelength bands and mapped to frequency by `f = v/λ`.
//!   A-weighting per IEC 61672-1.
//! * **Randomness**: always seeded (`ChaCha8Rng`); the same seed gives the same result, and
//!   parallel sweeps give the serial results bit for bit.
//!
//! ## The contract
//!
//! * **Invalid states cannot be represented.** Every model, configuration and result type has
//!   private fields and a validating constructor or builder (`build() -> Result`);
//!   deserialising (feature `serde`) validates exactly like the constructor.
//! * **Bounded work.** Sizes derived from the caller's numbers are checked against the documented
//!   [`limits`] before anything is allocated; long calls (runs, fits, studies, sweeps) take an
//!   [`observe::Observer`] that may cancel them.
//! * **No silent non-finite results.** An `Ok` never holds NaN or ∞; a solver that diverges says
//!   so ([`Error::Diverged`]). Plain (non-`Result`) evaluations such as a receptance at a chosen
//!   frequency document their domain (e.g. a free wheel's receptance is infinite at 0 Hz).
//! * **Errors name the caller's parameter** and print values in scientific notation.
//!
//! ## Modules
//!
//! * [`spectrum`] — one-third-octave bands, band spectra, A-weighting, FFT band analysis.
//! * [`roughness`] — roughness spectra, built-in spectra, time-history synthesis, and measured
//!   records to band levels in the manner of EN 15610 ([`roughness::ProfileAnalysis`]).
//! * [`system`] — the receptance and state-space traits every model implements; rational
//!   receptances with an exact passivity test.
//! * [`contact`] — the Hertzian contact spring and its linearisation, the 2-D "mattress"
//!   contact (a time-domain contact law that sees the profile across the patch), and contact
//!   filters ([`contact::filter`]: analytical, CNOSSOS-EU tables, mattress ensembles).
//! * [`wheel`] — rigid, mass–spring and modal wheels.
//! * [`track`] — continuous (Timoshenko, Euler–Bernoulli), discretely supported and
//!   pin-jointed tracks, the modal moving-load rail, and the rational track.
//! * [`fit`] — physical rational fits (stable, passive everywhere, bounded) of any receptance.
//! * [`presets`] — the reference parameter sets.
//! * [`excitation`] — roughness histories, sinusoids and profiles as time inputs `r(t)`.
//! * [`integrate`] — fixed-step RK4 and adaptive Dormand–Prince integrators.
//! * [`solver`] — the generic time-domain [`InteractionSolver`](solver::InteractionSolver),
//!   wheel sets on one rail, run settings and recorders, and the run protocol every
//!   time-domain solver implements ([`TimeDomainSolver`](solver::TimeDomainSolver): one
//!   excitation and one recorder per contact, one [`Run`](solver::Run) of their outputs).
//! * [`linear`] — frequency-domain coupling (paper eq. 3), scalar and matrix, several wheels
//!   on one rail, and the linear-validity advisor.
//! * [`lateral`] — vertical–lateral coupling at the contact: rail and wheel receptance
//!   matrices, Kalker's creep law following the normal load, the 2 × 2 eq. 3 and its time
//!   domain.
//! * [`study`] — the paper's roughness study (Figs 4–5) and sweeps.
//! * [`hybrid`] — the equivalent roughness of a non-linear contact force (paper §3.2) and the
//!   chain from a time-domain run to sound power ([`hybrid::impact_noise`]).
//! * [`radiation`] — TWINS-like rail, wheel and sleeper radiation: decay rates, radiation
//!   efficiencies, one-third-octave and A-weighted sound power ([`radiation::NoiseModel`]).
//! * [`defect`] — wheel flats, rail joints and the geometric filter of a rolling wheel.
//! * [`config`] — enum dispatch over the models, the configuration file format.
//! * [`scenario`] (feature `serde`) — JSON scenario files.
//! * [`observe`] — progress reports and cancellation.
//! * [`csv`] — CSV in and out: roughness spectra, measured profiles, band spectra.
//! * [`units`] — km/h and kN helpers.
//! * [`limits`] — the documented bounds on work and memory.
//!
//! ## Feature flags
//!
//! * `serde` — `Serialize`/`Deserialize` on every configuration type (validating), JSON
//!   scenarios.
//! * `parallel` — parameter sweeps on a rayon pool; results identical to the serial run.
//! * `testing` — the conformance kit (`testing`): checkers for models and integrators written
//!   outside the crate, test models with their reference solutions, proptest strategies.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]
// `!(x <= limit)` is deliberate throughout: unlike `x > limit` it is true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![cfg_attr(docsrs, feature(doc_cfg))]
// Tests compare exact table values and exactly representable results on purpose.
#![cfg_attr(test, allow(clippy::float_cmp))]

#[macro_use]
mod macros;
mod special;

pub mod config;
pub mod contact;
pub mod csv;
pub mod defect;
pub mod diagnostics;
pub mod error;
pub mod excitation;
pub mod fit;
pub mod guide;
pub mod hybrid;
pub mod integrate;
pub mod lateral;
pub mod limits;
pub mod linear;
pub mod observe;
#[cfg(feature = "plot")]
#[cfg_attr(docsrs, doc(cfg(feature = "plot")))]
pub mod plot;
pub mod presets;
pub mod radiation;
pub mod roughness;
#[cfg(feature = "serde")]
#[cfg_attr(docsrs, doc(cfg(feature = "serde")))]
pub mod scenario;
pub mod solver;
pub mod spectrum;
pub mod study;
pub mod system;
#[cfg(feature = "testing")]
#[cfg_attr(docsrs, doc(cfg(feature = "testing")))]
pub mod testing;
pub mod track;
pub mod units;
pub mod wheel;

pub use contact::ContactLaw;
pub use error::{Error, Result};

/// Re-exported so that users need not depend on the same versions themselves.
pub use nalgebra;
/// Re-exported so that users need not depend on the same versions themselves.
pub use num_complex;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
