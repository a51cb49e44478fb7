//! Documented limits on the work and memory a call may ask for.
//!
//! Every size that the crate derives from the caller's numbers (samples of a record, substeps of a
//! step, bands of a band set, points of a fit …) is checked against these limits *before* anything
//! is allocated or any loop starts; a request beyond one is refused with
//! [`Error::TooLarge`] naming the parameter. The limits are generous for
//! real work — a figure of the paper needs well under a thousandth of each — and keep a careless
//! or hostile call within a few gigabytes and, for the calls that cannot be cancelled, within
//! about a second of CPU. Calls that may legitimately run longer (time-domain runs, fits, studies,
//! sweeps) take an [`Observer`](crate::observe::Observer) that can cancel them.
//!
//! | limit | value | what it bounds |
//! |---|---|---|
//! | [`MAX_RECORDED_SAMPLES`] | 2²⁵ ≈ 3.4e7 | samples kept by a full recording (5.5 min at 102.4 kHz, 1.3 GB) |
//! | [`MAX_RUN_SAMPLES`] | 2³³ ≈ 8.6e9 | output samples of one run, settling included (23 h at 102.4 kHz; streaming recorders) |
//! | [`MAX_TOTAL_STEPS`] | 2³⁶ ≈ 6.9e10 | integrator steps of one run |
//! | [`MAX_SUBSTEPS`] | 10⁴ | RK4 substeps per output sample |
//! | [`MAX_INTERVAL_CONTACT_WORK`] | 2²⁵ ≈ 3.4e7 | contact-law work (forces × the law's evaluation cost) within one output interval of a time-domain run, the stretch it cannot be cancelled in (about 0.6 s of mattress cells) |
//! | [`MAX_SYNTHESIS_SAMPLES`] | 2²² ≈ 4.2e6 | samples of a synthesised roughness history (41 s at 102.4 kHz, 128 s at 32.768 kHz) |
//! | [`MAX_FFT_SAMPLES`] | 2²² ≈ 4.2e6 | length of one FFT (synthesis, band analysis of a record) whose prime factors are ≤ 7 (an FFT cannot be cancelled part-way, and a cancellable call may run one: a synthesis of 2²³ samples took most of a second) |
//! | [`MAX_FFT_SAMPLES_OTHER`] | 2¹⁹ ≈ 5.2e5 | length of one FFT with a larger prime factor (radix-11 and -13 passes, or Bluestein's algorithm for larger primes: many times slower per sample, and an FFT cannot be cancelled part-way; the error names the nearest length without such a factor) |
//! | [`MAX_PROFILE_SAMPLES`] | 2²² ≈ 4.2e6 | samples of a defect or measured profile (420 m at 0.1 mm) |
//! | [`MIN_BAND_INDEX`], [`MAX_BAND_INDEX`] | −60, 60 | one-third-octave bands from 1 mHz to 1 GHz |
//! | [`MAX_SPECTRUM_ENTRIES`] | 10⁴ | entries of a roughness spectrum or a receptance table |
//! | [`MAX_MODES`] | 160 | flexible modes of a modal wheel |
//! | [`MAX_STATES`] | 384 | states of one model and of a coupled wheel–track system (its eigenvalues are computed) |
//! | [`MAX_FIT_ORDER`] | 24 | order of a rational fit |
//! | [`MAX_RATIONAL_ORDER`] | 48 | order of a rational receptance given by its coefficients (beyond it the coefficient form cannot place the poles reliably) |
//! | [`MAX_FIT_POINTS`] | 2·10⁴ | frequencies sampled by a fit |
//! | [`MAX_FIT_ITERATIONS`] | 10⁴ | iterations of a fit's Sanathanan–Koerner and Levenberg–Marquardt stages |
//! | [`MAX_SEEDS`] | 10⁴ | roughness realisations averaged per study point |
//! | [`MAX_SWEEP_POINTS`] | 10⁶ | points of a sweep |
//! | [`MAX_WHEEL_SET_WORK`] | 2²² ≈ 4.2e6 | wheel pairs (× bands × 64 for spectra) × the track's evaluation cost of a linear wheel-set call without an observer (`force_spectra_observed` takes more) |
//! | [`MAX_RADIATION_WORK`] | 2²⁶ ≈ 6.7e7 | force lines × (wheel modes + [`RADIATION_LINE_COST`]) of one narrow-band sound power (600 000 lines with 12 modes, under a second) |
//!
//! ## Calls whose work grows with their inputs
//!
//! Each is either bounded before it starts (by the limits above, or an estimate of its work
//! against one of them) or takes an observer that can cancel it; nothing else runs for more
//! than about a second on a 2 GHz core, whatever its admitted inputs.
//!
//! | call | how it is bounded |
//! |---|---|
//! | [`InteractionSolver::run_with`](crate::solver::InteractionSolver::run_with), [`WheelSetSolver::run_observed`](crate::solver::WheelSetSolver::run_observed), [`LateralSolver::run_observed`](crate::lateral::LateralSolver::run_observed) | observer (every 1024 samples and every few ms of integration); [`MAX_RUN_SAMPLES`], [`MAX_TOTAL_STEPS`], [`MAX_RECORDED_SAMPLES`] |
//! | `InteractionSolver::run`, `WheelSetSolver::run`, `LateralSolver::run` | the same limits and no observer: the work is the caller's choice, samples (duration × rate) × the integrator's steps per sample × the model's states, and a stiff model raises the steps (automatic RK4 substeps up to [`MAX_SUBSTEPS`]); use the observed forms for a run that may take more than a second |
//! | `wheelrail run` (command line) | observer (a progress bar); `--time-limit-s` stops it at a wall time (exit 1) |
//! | [`fit_rational_observed`](crate::fit::fit_rational_observed), `RationalTrack::fit_observed`, [`LateralTrack::fit_observed`](crate::lateral::LateralTrack::fit_observed), scenario builds and runs (`…_observed`), studies and sweeps | observer; [`MAX_FIT_POINTS`], [`MAX_FIT_ITERATIONS`], [`MAX_SEEDS`], [`MAX_SWEEP_POINTS`] |
//! | [`Mattress::filter_from_profiles_observed`](crate::contact::Mattress::filter_from_profiles_observed) | observer; [`MAX_PROFILE_SAMPLES`] |
//! | [`WheelSet::force_spectra`](crate::linear::WheelSet::force_spectra) | [`MAX_WHEEL_SET_WORK`] (bands × 64 × wheel pairs × the track's evaluation cost); `force_spectra_observed`: observer |
//! | `WheelSet::forces`, `matrices`, `effective_rail_receptance` | [`MAX_WHEEL_SET_WORK`]: wheel pairs × the track's evaluation cost (16 wheels on continuous or moving-load tracks, 5 over discrete supports) |
//! | [`DiscreteTrack`](crate::track::DiscreteTrack) receptances | Floquet integral of at most 2²⁰ points, then a direct solution of at most ±256 supports |
//! | [`DiscreteTrack::transfer_receptance_direct`](crate::track::DiscreteTrack::transfer_receptance_direct) | at most 512 supports each side of the load (one dense solve of 1025 unknowns, about a second) |
//! | [`MovingLoadRail`](crate::track::MovingLoadRail) build | at most 360 states; its static residual from a direct solution of at most ±256 supports (all positions together, then each on its own), else a Floquet integral of at most 2²² points for all positions together |
//! | narrow-band sound power ([`radiation`](crate::radiation)) | [`MAX_RADIATION_WORK`] |
//! | FFT-based spectra and syntheses | [`MAX_FFT_SAMPLES`], [`MAX_FFT_SAMPLES_OTHER`], [`MAX_SYNTHESIS_SAMPLES`] |
//! | CSV readers ([`csv`](crate::csv)) | rows: [`MAX_SPECTRUM_ENTRIES`] for a roughness spectrum, [`MAX_FFT_SAMPLES`] for a profile (refused as the row past the limit is reached; linear in the text, about 0.2 µs a row) |
//!
//! Error messages are short too: every text in a message (a name, a path, a reason) is cut at
//! [`MAX_MESSAGE_TEXT_CHARS`](crate::error::MAX_MESSAGE_TEXT_CHARS) characters, every value quoted
//! from the caller's input at [`MAX_QUOTED_CHARS`](crate::error::MAX_QUOTED_CHARS).
//!
//! ## Physical ranges
//!
//! Model parameters are refused outside these ranges. They span many orders of magnitude beyond
//! any wheel or track, and keep every documented evaluation finite: inside them, every model's
//! receptance is finite at every frequency in [`FREQUENCY_HZ`] (an undamped model is infinite only
//! exactly at its resonances, a free one at 0 Hz), and contact forces are finite for compressions
//! up to [`MAX_DISPLACEMENT_M`].
//!
//! | range | value |
//! |---|---|
//! | [`FREQUENCY_HZ`] | 1 mHz – 1 GHz: bands, mode frequencies, the receptance domain |
//! | [`MASS_KG`] | 10⁻⁹ – 10¹² kg (wheels, contact, modal, rigid and sleeper masses) |
//! | [`STIFFNESS_N_PER_M`] | 10⁻³ – 10¹⁶ N/m (springs, pads, ballast, linear contact) |
//! | [`DAMPING_N_S_PER_M`] | 0 – 10¹² N s/m |
//! | [`LOSS_FACTOR`] | 0 – 10 |
//! | [`HERTZ_CONSTANT_N_PER_M1_5`] | 10³ – 10¹⁶ N/m^1.5 |
//! | [`MODULUS_PA`] | 10³ – 10¹⁸ Pa (Young's and shear moduli; 10¹⁸ allows a stiff-shear limit) |
//! | [`RECEPTANCE_SCALE_M_PER_N`] | up to 10³ m/N: static and high-frequency scale of a rational receptance |
//! | [`MIN_POLE_DAMPING_RATIO`] | 10⁻⁹: least damping ratio of a rational receptance's poles |
//! | [`MAX_DISPLACEMENT_M`] | 1 m: roughness, profiles, unloaded compressions |
//! | [`PRELOAD_N`] | 2.2e-308 N – 100 MN: static wheel loads, wherever a preload is taken |
//! | [`SPEED_M_PER_S`] | 1 µm/s – 1 km/s |
//! | [`MAX_POSITION_M`] | 10⁹ m: positions along the track |
//! | [`MAX_SPACING_M`] | 1 km: spacing of a sampled profile |

use crate::error::{Error, Result};
use std::ops::RangeInclusive;

/// Frequencies the crate works at, Hz: band centres, mode frequencies, and the domain in which
/// every model's receptance is finite.
pub const FREQUENCY_HZ: RangeInclusive<f64> = 1e-3..=1e9;
/// Masses: wheels, contact masses, modal masses, rigid masses, sleepers, kg.
pub const MASS_KG: RangeInclusive<f64> = 1e-9..=1e12;
/// Stiffnesses: springs, pads, ballast, linear contact springs, N/m.
pub const STIFFNESS_N_PER_M: RangeInclusive<f64> = 1e-3..=1e16;
/// Viscous damping coefficients, N s/m.
pub const DAMPING_N_S_PER_M: RangeInclusive<f64> = 0.0..=1e12;
/// Loss factors (hysteretic damping).
pub const LOSS_FACTOR: RangeInclusive<f64> = 0.0..=10.0;
/// Hertz constants `C_H`, N/m^1.5.
pub const HERTZ_CONSTANT_N_PER_M1_5: RangeInclusive<f64> = 1e3..=1e16;
/// Young's and shear moduli, Pa.
pub const MODULUS_PA: RangeInclusive<f64> = 1e3..=1e18;
/// Largest scale of a rational receptance (its static value and its normalised numerator
/// coefficients), m/N.
pub const RECEPTANCE_SCALE_M_PER_N: f64 = 1e3;
/// Least damping ratio `−Re p / |p|` of a pole of a rational receptance.
pub const MIN_POLE_DAMPING_RATIO: f64 = 1e-9;
/// Largest roughness, profile depth or unloaded compression, m.
pub const MAX_DISPLACEMENT_M: f64 = 1.0;
/// Static wheel loads (preloads of the contact), N: from the least positive normal number to
/// 100 MN (a heavy freight wheel carries about 0.15 MN).
pub const PRELOAD_N: RangeInclusive<f64> = f64::MIN_POSITIVE..=1e8;
/// Rolling speeds, m/s.
pub const SPEED_M_PER_S: RangeInclusive<f64> = 1e-6..=1e3;
/// Largest position along the track (a profile's start, a contact's position at `t = 0`), m.
pub const MAX_POSITION_M: f64 = 1e9;
/// Largest spacing of a sampled profile, m.
pub const MAX_SPACING_M: f64 = 1e3;

/// Samples kept by a full recording ([`FullRecorder`](crate::solver::FullRecorder)); longer runs
/// use a streaming recorder.
pub const MAX_RECORDED_SAMPLES: usize = 1 << 25;
/// Output samples of one run, settling included.
pub const MAX_RUN_SAMPLES: u64 = 1 << 33;
/// Integrator steps of one run (output samples × substeps).
pub const MAX_TOTAL_STEPS: u64 = 1 << 36;
/// RK4 substeps per output sample, automatic or fixed.
pub const MAX_SUBSTEPS: usize = 10_000;
/// Contact-law work within one output interval of a time-domain run, in units of
/// [`ContactLaw::evaluation_cost`](crate::contact::ContactLaw::evaluation_cost) (for the
/// mattress a cell, about 20 ns): 2²⁵, about 0.6 s. An interval is the stretch a run cannot be
/// cancelled in; a costly law (a mattress, up to 40 000 cells per force) at many substeps per
/// sample would otherwise take minutes per sample. A run that needs more stops with an error
/// naming `sample_rate_hz`. Laws of cost 1 (the point laws) are not counted.
pub const MAX_INTERVAL_CONTACT_WORK: u64 = 1 << 25;
/// Samples of a synthesised roughness time history or profile.
pub const MAX_SYNTHESIS_SAMPLES: usize = MAX_FFT_SAMPLES;
/// Length of one Fourier transform (a synthesis, a band analysis of a record) whose prime factors
/// are all at most 7 — the lengths the FFT handles fastest. An FFT cannot be cancelled part-way
/// and runs inside cancellable calls (a scenario synthesises its roughness and transforms its
/// record), so one must take well under the second such a call may take to stop: a synthesis of
/// 2²³ samples (plans, phases, transform) took most of a second, 2²² half of it.
pub const MAX_FFT_SAMPLES: usize = 1 << 22;
/// Length of one Fourier transform with a prime factor above 7: the FFT's radix-11 and -13
/// passes, and Bluestein's algorithm for larger primes, cost many times more per sample (planning
/// and running a prime length near 2²¹ takes longer than a length of 2²³, and an FFT cannot be
/// cancelled part-way, so such lengths stop at 2¹⁹). The error refusing a length for its factors
/// names the next length without them, [`fft_friendly_len`].
pub const MAX_FFT_SAMPLES_OTHER: usize = 1 << 19;
/// Samples of a defect or measured profile, and of the excitations built from them.
pub const MAX_PROFILE_SAMPLES: usize = 1 << 22;
/// Lowest one-third-octave band index (mid-band 1 mHz).
pub const MIN_BAND_INDEX: i32 = -60;
/// Highest one-third-octave band index (mid-band 1 GHz).
pub const MAX_BAND_INDEX: i32 = 60;
/// Entries of a roughness spectrum or a receptance table.
pub const MAX_SPECTRUM_ENTRIES: usize = 10_000;
/// Flexible modes of a modal wheel.
pub const MAX_MODES: usize = 160;
/// States of one model, and of a coupled wheel–track system.
pub const MAX_STATES: usize = 384;
/// Order of a rational fit.
pub const MAX_FIT_ORDER: usize = 24;
/// Order of a rational receptance given by its coefficients.
pub const MAX_RATIONAL_ORDER: usize = 48;
/// Frequencies sampled by a fit.
pub const MAX_FIT_POINTS: usize = 20_000;
/// Iterations of each stage of a fit.
pub const MAX_FIT_ITERATIONS: usize = 10_000;
/// Roughness realisations averaged per study point.
pub const MAX_SEEDS: usize = 10_000;
/// Points of a sweep.
pub const MAX_SWEEP_POINTS: usize = 1_000_000;
/// Force lines × (flexible wheel modes + [`RADIATION_LINE_COST`]) of one narrow-band
/// sound-power calculation.
pub const MAX_RADIATION_WORK: usize = 1 << 26;
/// Cost-weighted transfer-receptance evaluations of one
/// [`WheelSet::force_spectra`](crate::linear::WheelSet::force_spectra): bands × 64 × wheel
/// pairs × the track's [`evaluation_cost`](crate::track::TransferReceptance::evaluation_cost)
/// (a unit is a continuous track's evaluation, about 0.25 µs; with the solve that uses it
/// about 0.45 µs: a second of work or less).
pub const MAX_WHEEL_SET_WORK: u64 = 1 << 22;
/// The cost of one force line's track and contact evaluations (the Timoshenko track's
/// wavenumbers, receptance and decay rate), in units of one wheel mode's evaluation (measured:
/// about a microsecond against ten nanoseconds).
pub const RADIATION_LINE_COST: usize = 100;

/// The count `value` (e.g. `duration_s × sample_rate_hz`) rounded to the nearest integer, checked:
/// NaN, negative values and values above `limit` are errors naming `name` (the parameter the
/// count comes from, with its own value `source`).
pub(crate) fn count(
    name: &str,
    source: f64,
    value: f64,
    limit: u64,
    what: &'static str,
) -> Result<u64> {
    let rounded = value.round();
    if rounded.is_nan() || rounded < 0.0 {
        return Err(Error::param(
            name,
            source,
            format!("gives a {what} count of {value:e}"),
        ));
    }
    if rounded > limit as f64 {
        return Err(Error::TooLarge {
            name: name.to_string(),
            value: source,
            what,
            requested: rounded,
            limit: limit as f64,
        });
    }
    Ok(rounded as u64)
}

/// As [`count`], for the `usize` sizes of allocations.
pub(crate) fn count_usize(
    name: &str,
    source: f64,
    value: f64,
    limit: usize,
    what: &'static str,
) -> Result<usize> {
    // the limits are far below 2^53 and usize is at least 32 bits wide on every target we build
    count(name, source, value, limit as u64, what).map(|n| n as usize)
}

/// The length of one FFT, checked against [`MAX_FFT_SAMPLES`] or, for a length with a prime
/// factor above 7, [`MAX_FFT_SAMPLES_OTHER`].
pub(crate) fn check_fft_len(name: &str, n: usize) -> Result<usize> {
    let limit = if largest_prime_factor_at_most(n, 7) {
        MAX_FFT_SAMPLES
    } else {
        MAX_FFT_SAMPLES_OTHER
    };
    let what = if limit == MAX_FFT_SAMPLES {
        "samples of one FFT"
    } else {
        "samples of one FFT with a prime factor above 7 (`limits::fft_friendly_len` gives the \
         next length without one, admitted up to 2^22)"
    };
    check(name, n, limit, what)
}

/// A record of `n` samples — `duration_s` (parameter `name`, s) at `sample_rate_hz` — that is
/// transformed whole, checked as one FFT ([`check_fft_len`]) in the caller's terms: beyond
/// [`MAX_FFT_SAMPLES`] an [`Error::TooLarge`] counting `what`; a length with a prime factor above
/// 7 beyond [`MAX_FFT_SAMPLES_OTHER`] an error naming the duration that gives the next length
/// without one.
pub(crate) fn check_fft_record(
    name: &str,
    duration_s: f64,
    sample_rate_hz: f64,
    n: usize,
    what: &'static str,
) -> Result<usize> {
    if n > MAX_FFT_SAMPLES {
        return Err(Error::TooLarge {
            name: name.to_string(),
            value: duration_s,
            what,
            requested: n as f64,
            limit: MAX_FFT_SAMPLES as f64,
        });
    }
    check_fft_len(name, n).map_err(|_| {
        let next = fft_friendly_len(n).unwrap_or(n);
        Error::param(
            name,
            duration_s,
            format!(
                "gives {n} {what}, a length with a prime factor above 7 that the FFT handles \
                 slowly (such lengths are limited to 2^19); a duration of {} s ({next} samples) \
                 would be admitted",
                crate::error::readable(next as f64 / sample_rate_hz)
            ),
        )
    })
}

/// The smallest length at least `n` whose prime factors are all at most 7 (2, 3, 5 and 7: the
/// lengths the FFT handles fastest, admitted up to [`MAX_FFT_SAMPLES`]); `n` itself when it has
/// no larger factor, 1 for 0, `None` when the answer does not fit a `usize`. The answer is below
/// `2 n` (a power of two lies there).
///
/// ```
/// use wheelrail::limits::fft_friendly_len;
/// assert_eq!(fft_friendly_len(1_048_573), Some(1_048_576));
/// assert_eq!(fft_friendly_len(1_000_001), Some(1_000_188));
/// assert_eq!(fft_friendly_len(44_100), Some(44_100));
/// assert_eq!(fft_friendly_len(usize::MAX), None);
/// ```
pub fn fft_friendly_len(n: usize) -> Option<usize> {
    let n = n.max(1) as u128;
    let mut best = n.next_power_of_two();
    // every 7-smooth m in [n, 2n) is 2^a times an odd 7-smooth q < 2n: for each q, the least
    // power of two that lifts it to n or above
    let mut p7 = 1u128;
    while p7 < 2 * n {
        let mut p5 = p7;
        while p5 < 2 * n {
            let mut q = p5;
            while q < 2 * n {
                let mut m = q;
                while m < n {
                    m *= 2;
                }
                best = best.min(m);
                q *= 3;
            }
            p5 *= 5;
        }
        p7 *= 7;
    }
    usize::try_from(best).ok()
}

/// Whether every prime factor of `n` is at most `p` (true for 0 and 1).
fn largest_prime_factor_at_most(mut n: usize, p: usize) -> bool {
    if n == 0 {
        return true;
    }
    for f in 2..=p {
        while n.is_multiple_of(f) {
            n /= f;
        }
    }
    n == 1
}

/// [`check`] of a count that the parameter `name` = `value` (not the count itself, e.g. a
/// duration in seconds) leads to.
#[cfg(feature = "serde")]
pub(crate) fn check_count(
    name: &str,
    value: f64,
    count: usize,
    limit: usize,
    what: &'static str,
) -> Result<usize> {
    check(name, count, limit, what).map_err(|e| match e {
        Error::TooLarge {
            name,
            what,
            requested,
            limit,
            ..
        } => Error::TooLarge {
            name,
            value,
            what,
            requested,
            limit,
        },
        e => e,
    })
}

/// An integer size checked against its limit.
pub(crate) fn check(name: &str, value: usize, limit: usize, what: &'static str) -> Result<usize> {
    if value > limit {
        return Err(Error::TooLarge {
            name: name.to_string(),
            value: value as f64,
            what,
            requested: value as f64,
            limit: limit as f64,
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fft_lengths_are_checked_by_their_cost() {
        assert!(check_fft_len("n", 1 << 22).is_ok());
        assert!(check_fft_len("n", 3 << 20).is_ok());
        assert!(check_fft_len("n", 7usize.pow(7) * 5).is_ok());
        assert!(check_fft_len("n", 7usize.pow(8)).is_err());
        assert!(check_fft_len("n", (1 << 22) + 1).is_err());
        assert!(check_fft_len("n", 1 << 23).is_err());
        // radix-11 and -13 passes are slow: 13^5·5 ≈ 1.9e6 is refused, 13^5 ≈ 3.7e5 is not
        assert!(check_fft_len("n", 13usize.pow(6)).is_err());
        assert!(check_fft_len("n", 13usize.pow(5) * 5).is_err());
        assert!(check_fft_len("n", 13usize.pow(5)).is_ok());
        assert!(check_fft_len("n", 11 * (1 << 16)).is_err());
        // 2097143 and 524287 are prime: Bluestein's algorithm, limited to 2^19
        let e = check_fft_len("n", 2_097_143).unwrap_err();
        assert!(
            matches!(e, Error::TooLarge { ref name, .. } if name == "n"),
            "{e}"
        );
        assert!(e.to_string().contains("fft_friendly_len"), "{e}");
        assert!(check_fft_len("n", 524_287).is_ok());
        assert!(largest_prime_factor_at_most(2 * 3 * 5 * 7 * 11 * 13, 13));
        assert!(!largest_prime_factor_at_most(2 * 3 * 5 * 7 * 11, 7));
        assert!(!largest_prime_factor_at_most(17, 13));
    }

    #[test]
    fn counts_are_checked() {
        assert_eq!(count("n", 1.0, 2.4, 10, "samples").unwrap(), 2);
        assert!(count("n", f64::NAN, f64::NAN, 10, "samples").is_err());
        assert!(count("n", -1.0, -3.0, 10, "samples").is_err());
        let e = count("duration_s", 1e300, 1e305, 10, "samples").unwrap_err();
        assert!(matches!(e, Error::TooLarge { .. }), "{e}");
        assert!(e.to_string().contains("1e305"), "{e}");
        assert!(count("n", f64::INFINITY, f64::INFINITY, 10, "samples").is_err());
        assert!(check("order", 25, MAX_FIT_ORDER, "poles").is_err());
    }
}
