//! Frequency weighting A per IEC 61672-1.

/// A-weighting in dB at frequency `f_hz` (IEC 61672-1 analytic form, normalised so that
/// A(1 kHz) = 0 dB to within 0.001 dB).
///
/// ```
/// use wheelrail::spectrum::a_weighting_db;
/// assert!(a_weighting_db(1000.0).abs() < 1e-3);
/// assert!((a_weighting_db(100.0) - (-19.1)).abs() < 0.05);
/// ```
pub fn a_weighting_db(f_hz: f64) -> f64 {
    const F1: f64 = 20.598997;
    const F2: f64 = 107.65265;
    const F3: f64 = 737.86223;
    const F4: f64 = 12194.217;
    let f2 = f_hz * f_hz;
    let ra = F4 * F4 * f2 * f2
        / ((f2 + F1 * F1) * (f2 + F2 * F2).sqrt() * (f2 + F3 * F3).sqrt() * (f2 + F4 * F4));
    20.0 * ra.log10() + 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::BandSet;

    /// IEC 61672-1 table values, 10 Hz – 10 kHz, one decimal. The issue's floor is 0.1 dB; the
    /// analytic form stays within rounding of every entry (largest deviation 0.050 dB at 160 Hz,
    /// where the formula gives −13.350 dB and the table −13.4).
    #[test]
    fn a_weighting_matches_the_standard_table() {
        let table = [
            -70.4, -63.4, -56.7, -50.5, -44.7, -39.4, -34.6, -30.2, -26.2, -22.5, -19.1, -16.1,
            -13.4, -10.9, -8.6, -6.6, -4.8, -3.2, -1.9, -0.8, 0.0, 0.6, 1.0, 1.2, 1.3, 1.2, 1.0,
            0.5, -0.1, -1.1, -2.5,
        ];
        let bands = BandSet::new(10.0, 10000.0).unwrap();
        assert_eq!(bands.len(), table.len());
        for (b, a) in bands.bands().zip(table) {
            let got = a_weighting_db(b.center_hz());
            assert!(
                (got - a).abs() <= 0.051,
                "{} Hz: {got:.3} vs {a}",
                b.nominal_hz()
            );
        }
    }
}
