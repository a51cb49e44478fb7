//! Built-in roughness spectra.

use super::RoughnessSpectrum;
use crate::error::Result;

/// The 35 standard wavelength bands, 2000 mm … 0.8 mm (nominal, mm).
const NOMINAL_MM: [f64; 35] = [
    2000.0, 1600.0, 1250.0, 1000.0, 800.0, 630.0, 500.0, 400.0, 315.0, 250.0, 200.0, 160.0, 125.0,
    100.0, 80.0, 63.0, 50.0, 40.0, 31.5, 25.0, 20.0, 16.0, 12.5, 10.0, 8.0, 6.3, 5.0, 4.0, 3.15,
    2.5, 2.0, 1.6, 1.25, 1.0, 0.8,
];

/// ISO 3095:2013 Figure 2 rail roughness limit, 400 mm … 3.15 mm, extended with 17.1 dB for the
/// longer wavelengths and the customary continuation to 0.8 mm.
const ISO3095_DB: [f64; 35] = [
    17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, // 2000 … 500 mm (extension)
    17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9, 0.9, -1.1, -3.2, // 400 … 40 mm
    -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0, // 31.5 … 3.15 mm
    -11.6, -12.2, -12.8, -13.4, -14.0, -14.0, // 2.5 … 0.8 mm (extension)
];

/// CNOSSOS-EU / IMAGINE wheel roughness, 160 mm … 2 mm (20 bands).
const CNOSSOS_CAST_IRON_DB: [f64; 20] = [
    2.37, 0.61, 2.61, 5.76, 8.78, 11.11, 10.96, 9.79, 7.49, 5.15, 3.02, 1.29, 0.17, -0.70, -1.17,
    -1.02, 0.27, 0.24, 1.32, 3.10,
];
const CNOSSOS_COMPOSITE_DB: [f64; 20] = [
    -3.95, -3.95, -3.95, -4.34, -4.62, -4.90, -5.22, -6.31, -6.80, -7.24, -7.27, -7.27, -7.14,
    -6.94, -6.68, -5.99, -3.75, -2.38, -2.59, -2.46,
];
const CNOSSOS_DISC_DB: [f64; 20] = [
    2.56, 1.22, 2.06, 0.92, -0.25, -1.57, -2.85, -4.94, -7.00, -8.58, -9.32, -9.51, -10.12, -10.25,
    -10.33, -10.81, -10.91, -9.52, -9.52, -9.52,
];

/// Wheel braking systems with a CNOSSOS-EU default wheel roughness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum BrakeType {
    /// Cast-iron tread brake blocks (the "tread-braked wheel" of the paper).
    CastIronBlock,
    /// Composite (K/LL) tread brake blocks.
    CompositeBlock,
    /// Disc brakes (no tread braking).
    Disc,
}

/// The four roughness cases of the paper's §2.3 (Figs 4 and 5).
///
/// The paper gives only their r.m.s. amplitudes over 250–5000 Hz (7.6, 13.2, 25 and 50 µm), not
/// their shapes. The shapes chosen here (documented, not the paper's data):
///
/// * [`Moderate`](PaperRoughness::Moderate) and [`Intermediate`](PaperRoughness::Intermediate):
///   the CNOSSOS-EU cast-iron tread-brake wheel roughness, which by itself gives 7.9 µm at
///   100 km/h, i.e. already the paper's "moderate roughness found on tread-braked wheels".
///   13.2 µm = 7.6 µm · √3 suggests the paper scaled one shape.
/// * [`Corrugated`](PaperRoughness::Corrugated) and [`Extreme`](PaperRoughness::Extreme): the same
///   shape with a corrugation peak, +15 dB in the 31.5 mm band and +7 dB in its two neighbours (the
///   paper's "large excitation around 1 kHz" at 100–140 km/h means λ ≈ 28–39 mm); the extreme case
///   is twice the corrugated amplitude (+6.02 dB), as the paper states.
///
/// Every case is scaled at the chosen speed to its r.m.s. amplitude over 250–5000 Hz, so the band
/// levels depend (slightly) on that speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum PaperRoughness {
    /// Moderate roughness of tread-braked wheels, r_rms = 7.6 µm.
    Moderate,
    /// Intermediate roughness, r_rms = 13.2 µm.
    Intermediate,
    /// Corrugated rail, r_rms = 25 µm.
    Corrugated,
    /// Extreme: twice the corrugated amplitude, r_rms = 50 µm.
    Extreme,
}

impl PaperRoughness {
    /// All four cases, mildest first.
    pub const ALL: [PaperRoughness; 4] = [
        PaperRoughness::Moderate,
        PaperRoughness::Intermediate,
        PaperRoughness::Corrugated,
        PaperRoughness::Extreme,
    ];

    /// The paper's r.m.s. amplitude over 250–5000 Hz, m.
    pub fn rms_m(&self) -> f64 {
        match self {
            PaperRoughness::Moderate => 7.6e-6,
            PaperRoughness::Intermediate => 13.2e-6,
            PaperRoughness::Corrugated => 25e-6,
            PaperRoughness::Extreme => 50e-6,
        }
    }

    /// A short name for tables and file names.
    pub fn name(&self) -> &'static str {
        match self {
            PaperRoughness::Moderate => "moderate",
            PaperRoughness::Intermediate => "intermediate",
            PaperRoughness::Corrugated => "corrugated",
            PaperRoughness::Extreme => "extreme",
        }
    }

    /// The spectrum, scaled so that its r.m.s. over 250–5000 Hz at `speed_m_per_s` is
    /// [`PaperRoughness::rms_m`] — the paper's definition. **The levels therefore change with the
    /// speed**: in a speed sweep `r_rms/d₀` stays constant, which is what the paper's study of
    /// Figs 4–5 wants but not what a rail does. For a roughness that is a property of the
    /// surface (levels fixed at each wavelength, the speed only mapping them to frequency), use
    /// [`PaperRoughness::fixed_at`] once and the same spectrum at every speed.
    ///
    /// ```
    /// use wheelrail::roughness::PaperRoughness;
    /// let v = 100.0 / 3.6;
    /// let s = PaperRoughness::Corrugated.spectrum(v).unwrap();
    /// assert!((s.rms_m(v, 250.0, 5000.0).unwrap() - 25e-6).abs() < 1e-12);
    /// ```
    ///
    /// # Errors
    /// A speed outside `(0, 1000]` m/s.
    pub fn spectrum(&self, speed_m_per_s: f64) -> Result<RoughnessSpectrum> {
        let base = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock);
        let shape = match self {
            PaperRoughness::Moderate | PaperRoughness::Intermediate => base,
            PaperRoughness::Corrugated | PaperRoughness::Extreme => {
                let levels: Vec<f64> = NOMINAL_MM
                    .iter()
                    .zip(base.levels_db())
                    .map(|(mm, l)| match *mm {
                        31.5 => l + 15.0,
                        40.0 | 25.0 => l + 7.0,
                        _ => *l,
                    })
                    .collect();
                RoughnessSpectrum::from_nominal_mm(&NOMINAL_MM, &levels)?
            }
        };
        shape.scaled_to_rms(self.rms_m(), speed_m_per_s, 250.0, 5000.0)
    }

    /// A fixed physical roughness: the spectrum of [`PaperRoughness::spectrum`] at
    /// `reference_speed_m_per_s`, to be used unchanged at every speed (the same as
    /// `spectrum(reference_speed_m_per_s)`; named so that a sweep says which it means).
    ///
    /// ```
    /// use wheelrail::roughness::PaperRoughness;
    /// use wheelrail::units::km_per_h;
    /// let fixed = PaperRoughness::Moderate.fixed_at(km_per_h(120.0))?;
    /// // at 60 km/h the same surface excites lower frequencies: less r.m.s. within 250–5000 Hz
    /// let at_60 = fixed.rms_m(km_per_h(60.0), 250.0, 5000.0)?;
    /// assert!(at_60 < 7.6e-6);
    /// # Ok::<(), wheelrail::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`PaperRoughness::spectrum`].
    pub fn fixed_at(&self, reference_speed_m_per_s: f64) -> Result<RoughnessSpectrum> {
        self.spectrum(reference_speed_m_per_s)
            .map_err(|e| e.renamed("speed_m_per_s", "reference_speed_m_per_s"))
    }
}

impl RoughnessSpectrum {
    /// ISO 3095:2013 (Figure 2) limit spectrum for the rail roughness of a test track,
    /// 400 mm … 3.15 mm, extended by 17.1 dB to 2 m and by −11.6 … −14 dB to 0.8 mm.
    pub fn iso3095_limit() -> Self {
        builtin(&ISO3095_DB)
    }

    /// CNOSSOS-EU default wheel roughness for a braking system, 2 m … 0.8 mm (the tabulated
    /// 160–2 mm values continued with the CNOSSOS constants at both ends).
    pub fn cnossos_wheel(brake: BrakeType) -> Self {
        let (long, short, table): (&[f64], f64, &[f64; 20]) = match brake {
            BrakeType::CastIronBlock => (&[2.17; 11], 3.10, &CNOSSOS_CAST_IRON_DB),
            BrakeType::CompositeBlock => (&[-3.95; 11], -2.46, &CNOSSOS_COMPOSITE_DB),
            // 2000 … 315 mm: −5.93; 250 mm: 2.32; 200 mm: 2.82
            BrakeType::Disc => (
                &[
                    -5.93, -5.93, -5.93, -5.93, -5.93, -5.93, -5.93, -5.93, -5.93, 2.32, 2.82,
                ],
                -9.52,
                &CNOSSOS_DISC_DB,
            ),
        };
        let levels: Vec<f64> = long
            .iter()
            .chain(table.iter())
            .copied()
            .chain(std::iter::repeat_n(short, 4))
            .collect();
        builtin(&levels)
    }
}

/// A built-in table on the 35 standard wavelength bands (valid by construction: the nominal
/// wavelengths are distinct and the levels finite and in range).
fn builtin(levels_db: &[f64]) -> RoughnessSpectrum {
    match RoughnessSpectrum::from_nominal_mm(&NOMINAL_MM, levels_db) {
        Ok(s) => s,
        Err(_) => unreachable!("the built-in roughness tables are valid"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_have_the_standard_grid() {
        for s in [
            RoughnessSpectrum::iso3095_limit(),
            RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock),
            RoughnessSpectrum::cnossos_wheel(BrakeType::CompositeBlock),
            RoughnessSpectrum::cnossos_wheel(BrakeType::Disc),
        ] {
            assert_eq!(s.wavelengths_m().len(), 35);
            assert!((s.wavelengths_m()[0] - 1.9953).abs() < 1e-4);
            assert!((s.wavelengths_m()[34] - 0.000794).abs() < 1e-6);
        }
        let iso = RoughnessSpectrum::iso3095_limit();
        let at = |mm: f64| {
            iso.level_at_wavelength_db(10f64.powf((-10.0 * (mm * 1e-3f64).log10()).round() / -10.0))
                .unwrap()
        };
        assert_eq!(at(40.0), -3.2);
        assert_eq!(at(100.0), 4.9);
        assert_eq!(at(3.15), -11.0);
        let ci = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock);
        assert_eq!(ci.levels_db()[11], 2.37); // 160 mm
        assert_eq!(ci.levels_db()[16], 11.11); // 50 mm
    }

    /// The unscaled cast-iron spectrum gives 7.9 µm at 100 km/h (an independent calculation of
    /// the CNOSSOS-EU table).
    #[test]
    fn cast_iron_rms_matches_reference_value() {
        let ci = RoughnessSpectrum::cnossos_wheel(BrakeType::CastIronBlock);
        let r = ci.rms_m(100.0 / 3.6, 250.0, 5000.0).unwrap();
        assert!((r - 7.9e-6).abs() < 0.06e-6, "{r}");
        let r120 = ci.rms_m(120.0 / 3.6, 250.0, 5000.0).unwrap();
        assert!((r120 - 7.95e-6).abs() < 0.06e-6, "{r120}");
    }

    #[test]
    fn paper_cases_hit_their_rms_and_extreme_is_twice_corrugated() {
        for v in [100.0 / 3.6, 140.0 / 3.6] {
            for c in PaperRoughness::ALL {
                let s = c.spectrum(v).unwrap();
                let r = s.rms_m(v, 250.0, 5000.0).unwrap();
                assert!((r / c.rms_m() - 1.0).abs() < 1e-9);
            }
            let cor = PaperRoughness::Corrugated.spectrum(v).unwrap();
            let ext = PaperRoughness::Extreme.spectrum(v).unwrap();
            for (a, b) in cor.levels_db().iter().zip(ext.levels_db()) {
                assert!((b - a - 20.0 * 2f64.log10()).abs() < 1e-9);
            }
        }
    }
}
