//! Measured roughness: from a raw displacement record along a rail or round a wheel to
//! one-third-octave wavelength band levels, in the manner of EN 15610.
//!
//! The steps, each with its parameter in [`ProfileAnalysis`]:
//!
//! 1. **Spikes** — samples whose curvature `|r[i−1] − 2r[i] + r[i+1]| / Δx²` exceeds
//!    `spike_curvature_per_m` (dust, a stylus jump: far beyond what any acoustic roughness
//!    reaches: a 10 µm sinusoid of 1 mm wavelength has a curvature of 395 m⁻¹, a one-sample
//!    dust particle of 50 µm at 0.25 mm spacing 1600 m⁻¹; default 10³ m⁻¹) are replaced
//!    by linear interpolation between their nearest unaffected neighbours. The count is reported.
//! 2. **Segments** — the record is cut into segments of about `segment_length_m` (rounded
//!    down to a length of `2^a 3^b 5^c` samples, for fast FFTs) overlapping by `overlap` (½ by
//!    default), each detrended (the straight line through it removed: the measuring beam's
//!    inclination) and Hann-windowed. If more than 1 % of the samples would be replaced as
//!    spikes, the record's own roughness exceeds the spike limit and the analysis is refused
//!    rather than erasing it.
//! 3. **Band levels** — the Welch estimate of the mean square per FFT line (normalised by `Σw²`,
//!    so band energies are preserved), averaged over the segments, summed over each
//!    one-third-octave wavenumber band (IEC 61260-1 base-10 edges in cycles per metre,
//!    `1/λ`), `L = 10 log₁₀(⟨r²⟩ / (1 µm)²)`.
//! 4. **Resolved bands** — a band is reported only if it holds at least `min_lines_per_band` FFT
//!    lines of one segment (16 by default: the Hann window's main lobe, ±2 lines, then leaks
//!    little across band edges, and the random error of a band estimate from ten or more
//!    segments stays within ±0.4 dB) and lies below the record's Nyquist wavenumber with a
//!    margin of a band. The longest resolved wavelength is reported (about a seventieth of the
//!    segment length by default); longer wavelengths need longer segments.
//!
//! EN 15610 leaves parts of this open (the spike criterion, the band estimator); the choices
//! here are stated so that results are reproducible, and the accuracy is tested against records
//! whose spectrum is known: sums of sinusoids at band centres within 0.5 dB, and the crate's
//! random-phase profiles (exact band energies) within 0.5 dB per band on a 131 m record in 4 m
//! segments. A band estimate of a Gaussian random record has a statistical error that grows
//! as the record or the band shortens: about 0.25 dB standard deviation in the 50 mm band of a
//! 131 m record in 4 m segments (an outside check found 0.55 dB at the worst of six seeds).
//!
//! ```
//! use wheelrail::roughness::{ProfileAnalysis, RoughnessSpectrum};
//! // a 10 µm-amplitude sinusoid in the 20 mm band (exact centre 19.95 mm), 4 m at 0.25 mm
//! let (dx, lambda) = (2.5e-4, 1.0 / (1000.0 * 10f64.powf(-1.3)));
//! let r: Vec<f64> = (0..16_000)
//!     .map(|i| 10e-6 * (2.0 * std::f64::consts::PI * i as f64 * dx / lambda).sin())
//!     .collect();
//! let m = ProfileAnalysis::default().analyse(dx, &r)?;
//! // the band holds the sinusoid's r.m.s., 10/√2 µm = 17.0 dB re 1 µm
//! let l = m.spectrum().level_at_wavelength_db(lambda).unwrap();
//! assert!((l - 17.0).abs() < 0.5);
//! let iso = m.compare(&RoughnessSpectrum::iso3095_limit())?;
//! assert!(!iso.complies()); // 17 dB at 20 mm is far above the ISO 3095 limit
//! # Ok::<(), wheelrail::Error>(())
//! ```

use super::RoughnessSpectrum;
use crate::error::{validate, Error, Result};
use crate::spectrum::ThirdOctaveBand;
use realfft::RealFftPlanner;

/// How a raw displacement record is turned into band levels (see the [module](self) docs).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "ProfileAnalysisSpec", into = "ProfileAnalysisSpec")
)]
pub struct ProfileAnalysis {
    p: ProfileAnalysisSpec,
}

/// The parameters of a [`ProfileAnalysis`] (its configuration form).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields, default))]
pub struct ProfileAnalysisSpec {
    /// Segment length, m (the record's length if it is shorter).
    pub segment_length_m: f64,
    /// Overlap of consecutive segments, a fraction in `[0, 0.9]`.
    pub overlap: f64,
    /// Curvature above which a sample is a spike, 1/m; `None`: no spike removal.
    pub spike_curvature_per_m: Option<f64>,
    /// FFT lines of one segment a reported band must hold, at least 1.
    pub min_lines_per_band: usize,
}

impl Default for ProfileAnalysisSpec {
    fn default() -> Self {
        Self {
            segment_length_m: 2.0,
            overlap: 0.5,
            spike_curvature_per_m: Some(1e3),
            min_lines_per_band: 16,
        }
    }
}

impl ProfileAnalysisSpec {
    /// The segment length, m, whose FFT lines resolve the one-third-octave band of centre
    /// wavelength `wavelength_m` with [`min_lines_per_band`](Self::min_lines_per_band) lines, and
    /// every shorter band: `(min_lines + 1) / Δk` for the band's width `Δk` (cycles/m), with 10 %
    /// to spare for the rounding of a segment to a fast FFT length: 32.3 m for the 400 mm band
    /// at 16 lines ([`ISO3095_LONGEST_M`]). A record shorter than the segment is analysed as one
    /// segment of its own length ([`MeasuredRoughness::segment_length_m`]), which resolves less.
    ///
    /// ```
    /// use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec, ISO3095_LONGEST_M};
    /// let mut spec = ProfileAnalysisSpec::default();
    /// spec.segment_length_m = spec.segment_length_resolving_m(ISO3095_LONGEST_M)?;
    /// // the band of centre 398.1 mm spans 2.226 … 2.806 cycles/m: 17 lines and 10 % to spare
    /// assert!((spec.segment_length_m - 1.1 * 17.0 / 0.5797).abs() < 0.05);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// A wavelength outside the crate's one-third-octave bands (1 µm … 1 km), or one whose
    /// segment lies outside the 0.1 mm – 1 km a [`ProfileAnalysis`] takes; a
    /// `min_lines_per_band` outside `[1, 10 000]`.
    pub fn segment_length_resolving_m(&self, wavelength_m: f64) -> Result<f64> {
        validate::in_range("wavelength_m", wavelength_m, 1e-6, 1e3)?;
        if self.min_lines_per_band == 0 || self.min_lines_per_band > 10_000 {
            return Err(Error::param(
                "min_lines_per_band",
                self.min_lines_per_band as f64,
                "must lie in [1, 10000]",
            ));
        }
        let index = (10.0 * (1.0 / wavelength_m / 1000.0).log10()).round() as i32;
        let band = ThirdOctaveBand::new(index).map_err(|e| e.within("wavelength_m"))?;
        let width = band.upper_hz() - band.lower_hz();
        let length = 1.1 * (self.min_lines_per_band as f64 + 1.0) / width;
        if !(1e-4..=1e3).contains(&length) {
            return Err(Error::param(
                "wavelength_m",
                wavelength_m,
                format!(
                    "needs segments of {length:e} m at {} lines per band, outside the 0.1 mm – 1 km a ProfileAnalysis takes",
                    self.min_lines_per_band
                ),
            ));
        }
        Ok(length)
    }
}

impl Default for ProfileAnalysis {
    /// 2 m segments overlapping by half, spikes above 10³ m⁻¹ removed, 16 lines per band.
    fn default() -> Self {
        Self {
            p: ProfileAnalysisSpec::default(),
        }
    }
}

impl TryFrom<ProfileAnalysisSpec> for ProfileAnalysis {
    type Error = Error;
    fn try_from(p: ProfileAnalysisSpec) -> Result<Self> {
        validate::in_range("segment_length_m", p.segment_length_m, 1e-4, 1e3)?;
        validate::in_range("overlap", p.overlap, 0.0, 0.9)?;
        if let Some(c) = p.spike_curvature_per_m {
            validate::positive("spike_curvature_per_m", c)?;
        }
        if p.min_lines_per_band == 0 || p.min_lines_per_band > 10_000 {
            return Err(Error::param(
                "min_lines_per_band",
                p.min_lines_per_band as f64,
                "must lie in [1, 10000]",
            ));
        }
        Ok(Self { p })
    }
}

impl From<ProfileAnalysis> for ProfileAnalysisSpec {
    fn from(a: ProfileAnalysis) -> Self {
        a.p
    }
}

impl ProfileAnalysis {
    /// From its parameters.
    ///
    /// # Errors
    /// A segment outside 0.1 mm – 1 km, an overlap outside `[0, 0.9]`, a non-positive spike
    /// curvature, `min_lines_per_band` outside `[1, 10 000]`.
    pub fn new(spec: ProfileAnalysisSpec) -> Result<Self> {
        Self::try_from(spec)
    }

    /// The parameters.
    pub fn spec(&self) -> &ProfileAnalysisSpec {
        &self.p
    }

    /// Analyses a record of `displacement_m` sampled every `spacing_m` along the surface
    /// (m; a rail record or a wheel circumference).
    ///
    /// # Errors
    /// A spacing outside 0.1 µm – 1 m; fewer than 16 or non-finite samples, or more than
    /// [`MAX_FFT_SAMPLES`](crate::limits::MAX_FFT_SAMPLES); displacements beyond
    /// ±[`MAX_DISPLACEMENT_M`](crate::limits::MAX_DISPLACEMENT_M); a record too short to
    /// resolve any band.
    pub fn analyse(&self, spacing_m: f64, displacement_m: &[f64]) -> Result<MeasuredRoughness> {
        validate::in_range("spacing_m", spacing_m, 1e-7, 1.0)?;
        validate::finite_slice("displacement_m", displacement_m)?;
        let n = displacement_m.len();
        if n < 16 {
            return Err(Error::input(
                "displacement_m",
                format!("holds {n} samples; at least 16 are needed"),
            ));
        }
        crate::limits::check(
            "displacement_m",
            n,
            crate::limits::MAX_FFT_SAMPLES,
            "samples",
        )?;
        let max = crate::limits::MAX_DISPLACEMENT_M;
        if let Some((i, v)) = displacement_m
            .iter()
            .enumerate()
            .find(|(_, v)| v.abs() > max)
        {
            return Err(Error::param(
                &format!("displacement_m[{i}]"),
                *v,
                format!("must lie within ±{max:e} m"),
            ));
        }
        let mut r = displacement_m.to_vec();
        let spikes = match self.p.spike_curvature_per_m {
            Some(c) => remove_spikes(&mut r, spacing_m, c),
            None => 0,
        };
        if spikes * 100 > n {
            return Err(Error::param(
                "spike_curvature_per_m",
                self.p.spike_curvature_per_m.unwrap_or(f64::NAN),
                format!(
                    "flags {spikes} of {n} samples as spikes: the record's own roughness exceeds \
                     the limit (more than 1 % would be removed); raise the limit or switch spike \
                     removal off"
                ),
            ));
        }
        let (lines, seg, count) = self.mean_square_lines(&r, spacing_m)?;
        let seg_len_m = seg as f64 * spacing_m;
        let (wl, lv) = self.band_levels(&lines, seg_len_m, spacing_m)?;
        let longest = wl.iter().copied().fold(0.0, f64::max);
        Ok(MeasuredRoughness {
            spectrum: RoughnessSpectrum::new(wl, lv)?,
            longest_resolved_m: longest,
            segments: count,
            segment_length_m: seg_len_m,
            spikes_removed: spikes,
        })
    }

    /// The mean square per wavenumber line of the record `r` (spacing `spacing_m`), averaged
    /// over Hann-windowed, detrended segments (Welch), with the segment length (samples) and
    /// the number of segments.
    fn mean_square_lines(&self, r: &[f64], spacing_m: f64) -> Result<(Vec<f64>, usize, usize)> {
        let n = r.len();
        // segments of a length whose prime factors are 2, 3 and 5 (fast FFTs), the record's
        // length at most
        let seg =
            smooth_at_most(((self.p.segment_length_m / spacing_m).round() as usize).clamp(16, n));
        let hop = (((1.0 - self.p.overlap) * seg as f64).round() as usize).max(1);
        let count = 1 + (n - seg) / hop;
        crate::limits::check(
            "segment_length_m",
            count.saturating_mul(seg),
            16 * crate::limits::MAX_FFT_SAMPLES,
            "samples transformed (segments × segment length)",
        )?;
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(seg);
        let window: Vec<f64> = (0..seg)
            .map(|i| {
                let s = (std::f64::consts::PI * i as f64 / seg as f64).sin();
                s * s
            })
            .collect();
        let w2: f64 = window.iter().map(|w| w * w).sum();
        let mut input = fft.make_input_vec();
        let mut output = fft.make_output_vec();
        let mut lines = vec![0.0; output.len()];
        for s in 0..count {
            let part = &r[s * hop..s * hop + seg];
            detrend_into(part, &mut input);
            for (x, w) in input.iter_mut().zip(&window) {
                *x *= w;
            }
            fft.process(&mut input, &mut output)
                .map_err(|e| Error::input("displacement_m", e.to_string()))?;
            let last = output.len() - 1;
            for (k, (acc, x)) in lines.iter_mut().zip(&output).enumerate() {
                let single = k == 0 || (seg.is_multiple_of(2) && k == last);
                let factor = if single { 1.0 } else { 2.0 };
                // mean square per line: |X|²/(N Σw²) keeps the band energy of a stationary
                // record under the window
                *acc += factor * x.norm_sqr() / (seg as f64 * w2) / count as f64;
            }
        }
        Ok((lines, seg, count))
    }

    /// The one-third-octave wavelength bands that segments of `seg_len_m` at `spacing_m`
    /// resolve (at least `min_lines_per_band` lines, below the Nyquist wavenumber), and their
    /// levels from the line mean squares `lines`, dB re 1 µm (−300 for an empty band).
    fn band_levels(
        &self,
        lines: &[f64],
        seg_len_m: f64,
        spacing_m: f64,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        // resolved bands, in cycles per metre
        let dk = 1.0 / seg_len_m;
        let nyquist = 0.5 / spacing_m;
        // candidate band indices (10 log10(centre/1 kHz)); the exact test follows
        let index = |k: f64| {
            (10.0 * (k / 1000.0).log10()).round().clamp(
                f64::from(crate::limits::MIN_BAND_INDEX),
                f64::from(crate::limits::MAX_BAND_INDEX),
            ) as i32
        };
        let first = index(self.p.min_lines_per_band as f64 * dk / 0.23) - 1;
        let last = index(nyquist * 10f64.powf(-0.15)) + 1;
        let bands = (first..=last)
            .filter_map(|i| ThirdOctaveBand::new(i).ok())
            .filter(|b| {
                let n_lines = (b.upper_hz() / dk).ceil() - (b.lower_hz() / dk).ceil();
                n_lines >= self.p.min_lines_per_band as f64 && b.upper_hz() < nyquist
            })
            .collect::<Vec<_>>();
        if bands.is_empty() {
            return Err(Error::input(
                "displacement_m",
                format!(
                    "a segment of {seg_len_m:e} m at {spacing_m:e} m spacing resolves no \
                     one-third-octave wavelength band; use a longer record or segment"
                ),
            ));
        }
        // each line k (wavenumber k·dk) counts in the band whose [lower, upper) holds it
        let (mut wl, mut lv) = (Vec::new(), Vec::new());
        for b in &bands {
            let lo = ((b.lower_hz() / dk).ceil() as usize).max(1);
            let hi = ((b.upper_hz() / dk).ceil() as usize).min(lines.len());
            let ms: f64 = lines[lo.min(hi)..hi].iter().sum();
            wl.push(1.0 / b.center_hz());
            lv.push(if ms > 0.0 {
                (10.0 * (ms / 1e-12).log10()).max(-300.0)
            } else {
                -300.0
            });
        }
        Ok((wl, lv))
    }

    /// Analyses a record given as `(distance_m, displacement_m)` pairs: the distances must be
    /// increasing and uniform within 1 % of their mean spacing (a trolley record); the record is
    /// then analysed at that mean spacing.
    ///
    /// # Errors
    /// Mismatched lengths, non-increasing or non-uniform distances; as
    /// [`ProfileAnalysis::analyse`].
    pub fn analyse_record(
        &self,
        distance_m: &[f64],
        displacement_m: &[f64],
    ) -> Result<MeasuredRoughness> {
        validate::finite_slice("distance_m", distance_m)?;
        validate::same_len("displacement_m", displacement_m.len(), distance_m.len())?;
        if distance_m.len() < 16 {
            return Err(Error::input(
                "distance_m",
                format!("holds {} samples; at least 16 are needed", distance_m.len()),
            ));
        }
        let n = distance_m.len();
        let mean = (distance_m[n - 1] - distance_m[0]) / (n - 1) as f64;
        if !(mean > 0.0) {
            return Err(Error::input("distance_m", "must increase"));
        }
        if let Some(i) = (1..n).find(|&i| {
            let d = distance_m[i] - distance_m[i - 1];
            !((d - mean).abs() <= 0.01 * mean)
        }) {
            return Err(Error::input(
                "distance_m",
                format!(
                    "step {i} is {:e} m against a mean spacing of {mean:e} m; the record must be \
                     uniformly sampled (within 1 %)",
                    distance_m[i] - distance_m[i - 1]
                ),
            ));
        }
        self.analyse(mean, displacement_m)
    }
}

/// The largest `2^a 3^b 5^c` not above `n` (n ≥ 16).
fn smooth_at_most(n: usize) -> usize {
    let mut best = 16;
    let mut p2 = 1usize;
    while p2 <= n {
        let mut p3 = p2;
        while p3 <= n {
            let mut p5 = p3;
            while p5 <= n {
                best = best.max(p5);
                p5 *= 5;
            }
            p3 *= 3;
        }
        p2 *= 2;
    }
    best
}

/// Replaces the samples whose curvature exceeds `limit` by linear interpolation between the
/// nearest samples on either side that do not; returns how many were replaced.
fn remove_spikes(r: &mut [f64], dx: f64, limit: f64) -> usize {
    let n = r.len();
    let bad: Vec<bool> = (0..n)
        .map(|i| {
            if i == 0 || i + 1 == n {
                return false;
            }
            ((r[i - 1] - 2.0 * r[i] + r[i + 1]) / (dx * dx)).abs() > limit
        })
        .collect();
    // a run of flagged samples (a large spike flags its neighbours too) is bridged from the last
    // good sample before it to the first good one after
    let mut count = 0;
    let mut i = 0;
    while i < n {
        if !bad[i] {
            i += 1;
            continue;
        }
        let start = i.saturating_sub(1);
        let mut end = i;
        while end < n && bad[end] {
            end += 1;
        }
        let stop = end.min(n - 1);
        let (a, b) = (r[start], r[stop]);
        for (j, v) in r.iter_mut().enumerate().take(stop).skip(start + 1) {
            let t = (j - start) as f64 / (stop - start) as f64;
            *v = a + t * (b - a);
            count += 1;
        }
        i = end;
    }
    count
}

/// `out` = `part` minus its least-squares straight line.
fn detrend_into(part: &[f64], out: &mut [f64]) {
    let n = part.len() as f64;
    let mid = 0.5 * (n - 1.0);
    let mean = part.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, y) in part.iter().enumerate() {
        let x = i as f64 - mid;
        sxy += x * (y - mean);
        sxx += x * x;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    for (i, (o, y)) in out.iter_mut().zip(part).enumerate() {
        *o = y - mean - slope * (i as f64 - mid);
    }
}

/// The result of a [`ProfileAnalysis`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct MeasuredRoughness {
    spectrum: RoughnessSpectrum,
    longest_resolved_m: f64,
    segments: usize,
    segment_length_m: f64,
    spikes_removed: usize,
}

impl MeasuredRoughness {
    /// The band levels, dB re 1 µm, in the resolved wavelength bands.
    pub fn spectrum(&self) -> &RoughnessSpectrum {
        &self.spectrum
    }
    /// The centre wavelength of the longest resolved band, m.
    pub fn longest_resolved_wavelength_m(&self) -> f64 {
        self.longest_resolved_m
    }
    /// Segments averaged.
    pub fn segments(&self) -> usize {
        self.segments
    }
    /// Length of one segment, m.
    pub fn segment_length_m(&self) -> f64 {
        self.segment_length_m
    }
    /// Samples replaced as spikes.
    pub fn spikes_removed(&self) -> usize {
        self.spikes_removed
    }

    /// The band levels against a limit spectrum over every band the limit tabulates: the bands
    /// the segments resolve are assessed, the others are listed as not assessed
    /// ([`LimitComparison::not_assessed_m`]), so that the [`verdict`](LimitComparison::verdict) is
    /// [`Met`](Verdict::Met) only when every band of the limit was measured and met. For the
    /// ISO 3095 limit over its own range, [`MeasuredRoughness::compare_iso3095`].
    ///
    /// # Errors
    /// As [`MeasuredRoughness::compare_in`].
    pub fn compare(&self, limit: &RoughnessSpectrum) -> Result<LimitComparison> {
        let w = limit.wavelengths_m();
        let (longest, shortest) = w
            .iter()
            .fold((0.0_f64, f64::INFINITY), |(l, s), &x| (l.max(x), s.min(x)));
        self.compare_in(limit, longest, shortest)
    }

    /// The band levels against the ISO 3095:2013 limit
    /// ([`RoughnessSpectrum::iso3095_limit`]) over the limit's own range, the bands of
    /// [`ISO3095_LONGEST_M`] (400 mm) to [`ISO3095_SHORTEST_M`] (3.15 mm): a band of that range
    /// the segments do not resolve is not assessed (resolving 400 mm takes segments of about
    /// 32 m at 16 lines per band, [`ProfileAnalysisSpec::segment_length_resolving_m`]).
    ///
    /// ```
    /// use wheelrail::roughness::{ProfileAnalysis, Verdict};
    /// // 8 m of a 5 µm, 50 mm corrugation, sampled every 0.25 mm
    /// let dx = 2.5e-4;
    /// let r: Vec<f64> = (0..32_000)
    ///     .map(|i| 5e-6 * (2.0 * std::f64::consts::PI * i as f64 * dx / 0.05).sin())
    ///     .collect();
    /// // 2 m segments resolve the bands up to 25 mm: the corrugation is not assessed, not met
    /// let short = ProfileAnalysis::default().analyse(dx, &r)?.compare_iso3095()?;
    /// assert_eq!(short.verdict(), Verdict::NotAssessed);
    /// assert!(short.not_assessed_m().iter().any(|w| (w / 0.05 - 1.0).abs() < 0.02));
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`MeasuredRoughness::compare_in`].
    pub fn compare_iso3095(&self) -> Result<LimitComparison> {
        self.compare_in(
            &RoughnessSpectrum::iso3095_limit(),
            ISO3095_LONGEST_M,
            ISO3095_SHORTEST_M,
        )
    }

    /// The band levels against a limit spectrum in the limit's bands of centre wavelength
    /// `shortest_wavelength_m` … `longest_wavelength_m` (m, within 2 % of a band centre): those
    /// the segments resolve are assessed, the others listed as not assessed.
    ///
    /// # Errors
    /// A wavelength that is not positive and finite, a shortest above the longest; a range
    /// holding none of the limit's bands.
    pub fn compare_in(
        &self,
        limit: &RoughnessSpectrum,
        longest_wavelength_m: f64,
        shortest_wavelength_m: f64,
    ) -> Result<LimitComparison> {
        validate::positive("longest_wavelength_m", longest_wavelength_m)?;
        validate::positive("shortest_wavelength_m", shortest_wavelength_m)?;
        if shortest_wavelength_m > longest_wavelength_m {
            return Err(Error::param(
                "shortest_wavelength_m",
                shortest_wavelength_m,
                format!("is above longest_wavelength_m = {longest_wavelength_m:e} m"),
            ));
        }
        let in_range =
            |w: f64| w <= longest_wavelength_m * 1.02 && w >= shortest_wavelength_m / 1.02;
        let (mut bands, mut not_assessed_m) = (Vec::new(), Vec::new());
        for (lw, lim) in limit.wavelengths_m().iter().zip(limit.levels_db()) {
            if !in_range(*lw) {
                continue;
            }
            let measured = self
                .spectrum
                .wavelengths_m()
                .iter()
                .zip(self.spectrum.levels_db())
                .find(|(w, _)| (*lw / **w - 1.0).abs() < 0.02);
            match measured {
                Some((w, l)) => bands.push(BandMargin {
                    wavelength_m: *w,
                    level_db: *l,
                    limit_db: *lim,
                }),
                None => not_assessed_m.push(*lw),
            }
        }
        if bands.is_empty() && not_assessed_m.is_empty() {
            return Err(Error::input(
                "limit",
                format!(
                    "has no band between {shortest_wavelength_m:e} m and {longest_wavelength_m:e} m"
                ),
            ));
        }
        Ok(LimitComparison {
            bands,
            not_assessed_m,
        })
    }
}

/// The longest band of the ISO 3095:2013 rail roughness limit, m (its 400 mm band).
pub const ISO3095_LONGEST_M: f64 = 0.4;
/// The shortest band of the ISO 3095:2013 rail roughness limit, m (its 3.15 mm band).
pub const ISO3095_SHORTEST_M: f64 = 0.00315;

/// One band of a [`LimitComparison`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BandMargin {
    /// Band-centre wavelength, m.
    pub wavelength_m: f64,
    /// Measured level, dB re 1 µm.
    pub level_db: f64,
    /// Limit, dB re 1 µm.
    pub limit_db: f64,
}

impl BandMargin {
    /// Level above the limit, dB (negative: below).
    pub fn excess_db(&self) -> f64 {
        self.level_db - self.limit_db
    }
}

/// Whether a measured roughness meets a limit over the range compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// Every band of the range was measured, none above the limit.
    Met,
    /// At least one measured band lies above the limit (whatever the bands not assessed hold).
    Exceeded,
    /// Every measured band is at or below the limit, but some bands of the range were not
    /// resolved by the segments: the record may exceed the limit there.
    NotAssessed,
}

/// Measured band levels against a limit spectrum over a range of its bands: the bands assessed
/// and those the measurement does not resolve.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LimitComparison {
    bands: Vec<BandMargin>,
    not_assessed_m: Vec<f64>,
}

impl LimitComparison {
    /// The bands assessed (measured and compared), longest wavelength first.
    pub fn bands(&self) -> &[BandMargin] {
        &self.bands
    }
    /// The limit's band-centre wavelengths of the range that the measurement does not resolve
    /// (m, as the limit tabulates them): not assessed, neither met nor exceeded.
    pub fn not_assessed_m(&self) -> &[f64] {
        &self.not_assessed_m
    }
    /// The verdict: exceeded if any assessed band exceeds, met only if every band of the range
    /// was assessed and none exceeds, not assessed otherwise.
    pub fn verdict(&self) -> Verdict {
        if self.bands.iter().any(|b| b.excess_db() > 0.0) {
            Verdict::Exceeded
        } else if self.not_assessed_m.is_empty() {
            Verdict::Met
        } else {
            Verdict::NotAssessed
        }
    }
    /// Whether the limit is met: every band of the range assessed and at or below it
    /// ([`Verdict::Met`]).
    pub fn complies(&self) -> bool {
        self.verdict() == Verdict::Met
    }
    /// The assessed band of the largest excess over the limit (dB, negative: the smallest
    /// margin below it); `None` when no band was assessed.
    pub fn worst(&self) -> Option<BandMargin> {
        self.bands
            .iter()
            .copied()
            .reduce(|a, b| if b.excess_db() > a.excess_db() { b } else { a })
    }
}
