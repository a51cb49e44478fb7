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
//! let history = spectrum.synthesize(&Synthesis::new(v, 20_480.0, 20_480, 7))?;
//! let bands = history.band_spectrum(BandSet::new(250.0, 5000.0)?)?;
//! assert!((bands.rms() - 7.6e-6).abs() < 0.01e-6);
//! # Ok::<(), wheelrail::Error>(())
//! ```
//!
//! A non-linear time-domain run — rigid wheel, the paper's fitted fourth-order track, Hertzian
//! contact — compared with the linear model on the same roughness:
//!
//! ```
//! use wheelrail::contact::LinearContact;
//! use wheelrail::integrate::Rk4;
//! use wheelrail::roughness::{PaperRoughness, Synthesis};
//! use wheelrail::solver::{InteractionSolver, RunSettings};
//! use wheelrail::spectrum::BandSet;
//! use wheelrail::{presets, wheel::RigidWheel};
//!
//! let (w, v, fs) = (50e3, 100.0 / 3.6, 32_768.0);
//! let r = PaperRoughness::Corrugated.spectrum(v)?.synthesize(&Synthesis::new(v, fs, 16_384, 1))?;
//! let settings = RunSettings::new(w, fs, 0.5).with_settling(0.05);
//! let hertz = presets::hertz();
//! let nl = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), hertz, Rk4::default())
//!     .run(&r, &settings)?;
//! let lin = InteractionSolver::new(RigidWheel::default(), presets::standard_track_fit(), LinearContact::about(&hertz, w)?, Rk4::default())
//!     .run(&r, &settings)?;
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
//!   `−1/(mω²)` and a damped system has `Im α ≤ 0`.
//! * **Levels**: force in dB re 1 N, displacement and roughness in dB re 1 µm (`20 log10`),
//!   sound power in dB re 1 pW (`10 log10`).
//! * **Bands**: one-third-octave bands per IEC 61260-1, base 10: mid-band frequencies
//!   `1000 · 10^(x/10)` Hz, edges at `±1/20` decade, nominal labels 50, 63, 80 …; roughness is
//!   stated in one-third-octave wavelength bands and mapped to frequency by `f = v/λ`.
//!   A-weighting per IEC 61672-1.
//! * **Randomness**: always seeded (`ChaCha8Rng`); the same seed gives the same result.
//!
//! ## Modules
//!
//! * [`spectrum`] — one-third-octave bands, band spectra, A-weighting, FFT band analysis.
//! * [`roughness`] — roughness spectra, built-in spectra, time-history synthesis.
//! * [`system`] — the receptance and state-space traits every model implements.
//! * [`contact`] — the Hertzian contact spring and its linearisation.
//! * [`wheel`] — rigid, mass–spring and modal wheels.
//! * [`track`] — Timoshenko and Euler–Bernoulli tracks and the fitted rational track.
//! * [`presets`] — the reference parameter sets.
//! * [`excitation`] — roughness histories, sinusoids and profiles as time inputs `r(t)`.
//! * [`integrate`] — fixed-step RK4 and adaptive Dormand–Prince integrators.
//! * [`solver`] — the generic time-domain [`InteractionSolver`](solver::InteractionSolver).
//! * [`linear`] — frequency-domain coupling (paper eq. 3), scalar and matrix.
//! * [`study`] — the paper's roughness study (Figs 4–5), parallel sweeps, the linear-validity
//!   advisor.
//! * [`hybrid`] — the equivalent roughness of a non-linear contact force (paper §3.2).
//! * [`defect`] — wheel flats, rail joints and the geometric filter of a rolling wheel.
//! * [`scenario`] (feature `serde`) — JSON scenario files.
//!
//! ## Feature flags
//!
//! * `serde` — `Serialize`/`Deserialize` on every configuration type.
//! * `parallel` — parameter sweeps on a rayon pool; results identical to the serial run.
#![warn(missing_docs)]
#![deny(clippy::float_cmp)]
// Tests compare exact table values and exactly representable results on purpose.
#![cfg_attr(test, allow(clippy::float_cmp))]

pub mod contact;
pub mod defect;
pub mod error;
pub mod excitation;
pub mod hybrid;
pub mod integrate;
pub mod linear;
pub mod presets;
pub mod roughness;
#[cfg(feature = "serde")]
pub mod scenario;
pub mod solver;
pub mod spectrum;
pub mod study;
pub mod system;
pub mod track;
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
