//! CSV in and out for the tables an engineer exchanges: roughness spectra, measured profiles,
//! band spectra. Plain comma-separated text with a header row; blank lines and lines starting
//! with `#` are skipped, a byte-order mark is ignored; numbers in any form Rust parses (`1e-6`,
//! `0.25`); quoted fields are refused (a decimal comma in quotes would be misread). Errors name
//! the line and the column.
//!
//! | table | columns (header) | units |
//! |---|---|---|
//! | roughness spectrum | `wavelength_m,level_db_re_1um` (or `wavelength_mm`; `level_db` also read) | m (mm), dB re 1 µm |
//! | measured profile | `distance_m,displacement_m` (or `distance_m,displacement_um`) | m, m (µm) |
//! | band spectrum (out) | `centre_hz,nominal_hz,level_db_re_1n,mean_square_n2` (a force; [`reference_suffixes`] for the others) | Hz, Hz, dB re 1 N, N² |
//! | band spectrum with intervals (out) | `centre_hz,nominal_hz,level_db_re_1n,low_db_re_1n,high_db_re_1n,mean_square_n2` | Hz, Hz, dB re 1 N, N² |
//! | linear comparison (out) | [`LinearComparison::to_csv`](crate::scenario::LinearComparison::to_csv) | Hz, dB |
//! | sound power (out) | `centre_hz,nominal_hz,rail_db_re_1pw,wheel_db_re_1pw,sleeper_db_re_1pw,total_db_re_1pw,total_dba_re_1pw` | Hz, Hz, dB re 1 pW (the last A-weighted) |
//! | time history (out) | `time_s,force_n,compression_m,wheel_displacement_m,rail_displacement_m,excitation_m,run_time_s` | s (from the record's start), N, m, m, m, m, s (from the run's start) |
//!
//! ```
//! use wheelrail::csv;
//! let text = "# rail, left, measured 2026-05-04\nwavelength_mm,level_db\n20,3.5\n10,-1.0\n5,-6.5\n";
//! let r = csv::roughness_spectrum_from_csv(text)?;
//! assert_eq!(r.wavelengths_m(), &[0.02, 0.01, 0.005]);
//! let back = csv::roughness_spectrum_from_csv(&csv::roughness_spectrum_to_csv(&r))?;
//! assert_eq!(back, r);
//! # Ok::<(), wheelrail::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::roughness::RoughnessSpectrum;
use crate::spectrum::{BandIntervals, BandSpectrum, Reference};
use std::fmt::Write as _;

/// Columns of a CSV table's header at most.
const MAX_COLUMNS: usize = 1024;

/// Rows of a CSV table at most (a profile of `MAX_FFT_SAMPLES` samples fits).
const MAX_ROWS: usize = crate::limits::MAX_FFT_SAMPLES;

/// The columns of `text` named by one of the alternatives in each entry of `wanted` (header
/// names compared without surrounding spaces, case-insensitive), with the index of the
/// alternative found.
fn columns(
    text: &str,
    table: &str,
    wanted: &[&[&str]],
    max_rows: usize,
) -> Result<(Vec<usize>, Vec<Vec<f64>>)> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((_, header)) = lines.next() else {
        return Err(Error::input(table, "is empty (no header row)"));
    };
    let (names, which, index) = header_columns(header, table, wanted)?;
    let last = index.iter().copied().max().unwrap_or(0);
    let mut out = vec![Vec::new(); wanted.len()];
    for (line, row) in lines {
        if out[0].len() >= max_rows {
            // refused when the row past the limit is reached, before it is parsed
            return Err(Error::input(
                table,
                format!("has more than {max_rows} rows"),
            ));
        }
        if row.contains('"') {
            return Err(Error::input(
                table,
                format!(
                    "line {line} holds a quoted field; write plain numbers with a decimal point \
                     (a quoted \"1,5\" would be misread)"
                ),
            ));
        }
        // only the cells up to the last wanted column are kept
        let cells: Vec<&str> = row.split(',').map(str::trim).take(last + 1).collect();
        for (k, &c) in index.iter().enumerate() {
            let name = &names[c];
            let cell = cells.get(c).ok_or_else(|| {
                Error::input(
                    table,
                    format!(
                        "line {line} has no value in column `{}`",
                        crate::error::quoted(name)
                    ),
                )
            })?;
            let v = cell_value(table, line, name, cell)?;
            out[k].push(v);
        }
    }
    if out[0].is_empty() {
        return Err(Error::input(table, "has a header but no rows"));
    }
    Ok((which, out))
}

/// The header's column names (trimmed, unquoted, lower case), and for each entry of `wanted`
/// the index of the alternative found and its column.
fn header_columns(
    header: &str,
    table: &str,
    wanted: &[&[&str]],
) -> Result<(Vec<String>, Vec<usize>, Vec<usize>)> {
    // a byte-order mark (spreadsheets write one) is not part of the first column's name
    let header = header.trim_start_matches('\u{feff}');
    let shown = crate::error::quoted(header);
    // a header of millions of empty columns would take gigabytes of names
    if header.split(',').nth(MAX_COLUMNS).is_some() {
        return Err(Error::input(
            table,
            format!("the header has more than {MAX_COLUMNS} columns"),
        ));
    }
    let names: Vec<String> = header
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_ascii_lowercase())
        .collect();
    let mut which = Vec::with_capacity(wanted.len());
    let mut index = Vec::with_capacity(wanted.len());
    for alts in wanted {
        let found = alts
            .iter()
            .enumerate()
            .find_map(|(a, name)| names.iter().position(|n| n == name).map(|c| (a, c)));
        let Some((a, c)) = found else {
            return Err(Error::input(
                table,
                format!(
                    "the header `{shown}` has no column {}",
                    alts.iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            ));
        };
        which.push(a);
        index.push(c);
    }
    Ok((names, which, index))
}

/// The value of one cell (`name` the column's), a finite number.
fn cell_value(table: &str, line: usize, name: &str, cell: &str) -> Result<f64> {
    let v: f64 = cell.parse().map_err(|_| {
        Error::input(
            table,
            format!(
                "line {line}, column `{}`: `{}` is not a number",
                crate::error::quoted(name),
                crate::error::quoted(cell)
            ),
        )
    })?;
    if !v.is_finite() {
        return Err(Error::input(
            table,
            format!(
                "line {line}, column `{}`: `{}` is not finite",
                crate::error::quoted(name),
                crate::error::quoted(cell)
            ),
        ));
    }
    Ok(v)
}

/// A roughness spectrum from CSV with the columns `wavelength_m` (or `wavelength_mm`) and
/// `level_db` (dB re 1 µm), one row per one-third-octave band, in any order.
///
/// # Errors
/// A missing column, a cell that is not a finite number (named by line and column), no rows,
/// more rows than [`MAX_SPECTRUM_ENTRIES`](crate::limits::MAX_SPECTRUM_ENTRIES) (refused as that
/// row is reached); as [`RoughnessSpectrum::new`].
pub fn roughness_spectrum_from_csv(text: &str) -> Result<RoughnessSpectrum> {
    let (which, cols) = columns(
        text,
        "roughness CSV",
        &[
            &["wavelength_m", "wavelength_mm"],
            &["level_db_re_1um", "level_db"],
        ],
        crate::limits::MAX_SPECTRUM_ENTRIES,
    )?;
    let scale = if which[0] == 1 { 1e-3 } else { 1.0 };
    let mut it = cols.into_iter();
    let (w, l) = (it.next().unwrap_or_default(), it.next().unwrap_or_default());
    RoughnessSpectrum::new(w.into_iter().map(|x| x * scale).collect(), l)
        .map_err(|e| e.within("roughness CSV"))
}

/// A roughness spectrum as CSV (`wavelength_m,level_db_re_1um`, longest wavelength first),
/// numbers written so that they read back exactly.
pub fn roughness_spectrum_to_csv(spectrum: &RoughnessSpectrum) -> String {
    let mut s = String::from("wavelength_m,level_db_re_1um\n");
    for (w, l) in spectrum.wavelengths_m().iter().zip(spectrum.levels_db()) {
        let _ = writeln!(s, "{w:e},{l:e}");
    }
    s
}

/// A measured profile from CSV with the columns `distance_m` and `displacement_m` (or
/// `displacement_um`, µm), e.g. a trolley record, for
/// [`ProfileAnalysis::analyse_record`](crate::roughness::ProfileAnalysis::analyse_record).
/// Returns `(distance_m, displacement_m)`.
///
/// # Errors
/// A missing column, a cell that is not a finite number, no rows, more rows than
/// [`MAX_FFT_SAMPLES`](crate::limits::MAX_FFT_SAMPLES) (refused as that row is reached; the
/// work is linear in the text, about 0.2 µs per row).
pub fn profile_from_csv(text: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let (which, cols) = columns(
        text,
        "profile CSV",
        &[&["distance_m"], &["displacement_m", "displacement_um"]],
        MAX_ROWS,
    )?;
    let scale = if which[1] == 1 { 1e-6 } else { 1.0 };
    let mut it = cols.into_iter();
    let (x, r) = (it.next().unwrap_or_default(), it.next().unwrap_or_default());
    Ok((x, r.into_iter().map(|v| v * scale).collect()))
}

/// The suffixes of a level's and a mean square's column names for a reference: `re_1n` and
/// `n2` for a force, `re_1um` and `m2` for a displacement, `re_1nm_per_s` and `m2_per_s2` for a
/// velocity, `re_1pw` and `w` for a sound power.
pub fn reference_suffixes(reference: Reference) -> (&'static str, &'static str) {
    match reference {
        Reference::Force => ("re_1n", "n2"),
        Reference::Displacement => ("re_1um", "m2"),
        Reference::Velocity => ("re_1nm_per_s", "m2_per_s2"),
        Reference::SoundPower => ("re_1pw", "w"),
    }
}

/// A band spectrum as CSV: `centre_hz,nominal_hz,level_db_re_…,mean_square_…` per band, the
/// column names carrying the reference and the unit ([`reference_suffixes`]: a force spectrum
/// is `level_db_re_1n,mean_square_n2`; an empty band has an empty level and mean square 0, so
/// that the file holds no infinity).
pub fn band_spectrum_to_csv(spectrum: &BandSpectrum) -> String {
    band_table(spectrum, None)
}

/// A band spectrum with the interval of each band's true level as CSV:
/// `centre_hz,nominal_hz,level_db_re_…,low_db_re_…,high_db_re_…,mean_square_…` (the
/// confidence is the intervals'; an empty band has empty levels).
///
/// # Errors
/// Intervals of other bands or another reference than the spectrum's.
pub fn band_intervals_to_csv(spectrum: &BandSpectrum, intervals: &BandIntervals) -> Result<String> {
    if intervals.bands() != spectrum.bands() || intervals.reference() != spectrum.reference() {
        return Err(Error::input(
            "intervals",
            "are of other bands or another reference than the spectrum",
        ));
    }
    Ok(band_table(spectrum, Some(intervals)))
}

fn band_table(spectrum: &BandSpectrum, intervals: Option<&BandIntervals>) -> String {
    let (re, unit) = reference_suffixes(spectrum.reference());
    let mut s = match intervals {
        None => format!("centre_hz,nominal_hz,level_db_{re},mean_square_{unit}\n"),
        Some(_) => format!(
            "centre_hz,nominal_hz,level_db_{re},low_db_{re},high_db_{re},mean_square_{unit}\n"
        ),
    };
    let (low, high) = intervals.map_or((Vec::new(), Vec::new()), |i| (i.low_db(), i.high_db()));
    for (i, ((b, l), ms)) in spectrum
        .bands()
        .bands()
        .zip(spectrum.levels_db())
        .zip(spectrum.mean_squares())
        .enumerate()
    {
        let _ = write!(s, "{:e},{},{}", b.center_hz(), b.nominal_hz(), level(l));
        if intervals.is_some() {
            let _ = write!(s, ",{},{}", level(low[i]), level(high[i]));
        }
        let _ = writeln!(s, ",{ms:e}");
    }
    s
}

/// A level as a CSV field: empty for a band without energy (−∞ dB), so that no file holds an
/// infinity.
fn level(l: f64) -> String {
    field(Some(l))
}

/// An optional number as a CSV field: empty for `None` and for a non-finite value (no file
/// holds an infinity), else in a form that reads back exactly.
pub(crate) fn field(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite())
        .map_or(String::new(), |v| format!("{v:e}"))
}

/// A sound power as CSV:
/// `centre_hz,nominal_hz,rail_db_re_1pw,wheel_db_re_1pw,sleeper_db_re_1pw,total_db_re_1pw,total_dba_re_1pw`
/// per band, dB re 1 pW (an empty field for a silent component, e.g. the sleepers when not
/// asked for; `total_dba` is the A-weighted total).
pub fn sound_power_to_csv(sound: &crate::radiation::SoundPower) -> String {
    let mut s =
        String::from("centre_hz,nominal_hz,rail_db_re_1pw,wheel_db_re_1pw,sleeper_db_re_1pw,total_db_re_1pw,total_dba_re_1pw\n");
    let (rail, wheel, sleeper, total) = (
        sound.rail().levels_db(),
        sound.wheel().levels_db(),
        sound.sleeper().levels_db(),
        sound.total().levels_db(),
    );
    for (i, b) in sound.bands().bands().enumerate() {
        let _ = writeln!(
            s,
            "{:e},{},{},{},{},{},{}",
            b.center_hz(),
            b.nominal_hz(),
            level(rail[i]),
            level(wheel[i]),
            level(sleeper[i]),
            level(total[i]),
            level(total[i] + crate::spectrum::a_weighting_db(b.center_hz()))
        );
    }
    s
}

/// A recorded run as CSV: `time_s,force_n,compression_m,wheel_displacement_m,
/// rail_displacement_m,excitation_m,run_time_s`, one row per sample (numbers that read back
/// exactly): `time_s` from the start of the record, `run_time_s` from the start of the run
/// (settling included, the clock of an excitation's `arrival_s`).
pub fn time_history_to_csv(simulation: &crate::solver::Simulation) -> String {
    let mut s = String::from(
        "time_s,force_n,compression_m,wheel_displacement_m,rail_displacement_m,excitation_m,run_time_s\n",
    );
    for i in 0..simulation.len() {
        let _ = writeln!(
            s,
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            simulation.record_time_s(i),
            simulation.force_n()[i],
            simulation.compression_m()[i],
            simulation.wheel_displacement_m()[i],
            simulation.rail_displacement_m()[i],
            simulation.excitation_m()[i],
            simulation.time_s(i)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_line_and_column() {
        let e = roughness_spectrum_from_csv("wavelength_m,level_db\n0.01,abc\n").unwrap_err();
        assert!(
            e.to_string().contains("line 2") && e.to_string().contains("level_db"),
            "{e}"
        );
        let e = roughness_spectrum_from_csv("lambda,level_db\n0.01,3\n").unwrap_err();
        assert!(e.to_string().contains("wavelength_m"), "{e}");
        let e = roughness_spectrum_from_csv("wavelength_m,level_db\n0.01\n").unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        assert!(roughness_spectrum_from_csv("").is_err());
        assert!(roughness_spectrum_from_csv("wavelength_m,level_db\n").is_err());
        assert!(roughness_spectrum_from_csv("wavelength_m,level_db\n0.01,inf\n").is_err());
        let e = profile_from_csv("distance_m,displacement_m\n0,\"1,5\"\n").unwrap_err();
        assert!(e.to_string().contains("line 2"), "{e}");
        let (x, _) = profile_from_csv("\u{feff}distance_m,displacement_m\n0,1e-6\n").unwrap();
        assert_eq!(x, vec![0.0]);
        let long = format!("{}\n1,2\n", "x".repeat(10_000));
        assert!(
            roughness_spectrum_from_csv(&long)
                .unwrap_err()
                .to_string()
                .len()
                < 400
        );
        // a repeated wavelength is refused by the spectrum itself
        assert!(roughness_spectrum_from_csv("wavelength_m,level_db\n0.01,1\n0.01,2\n").is_err());
    }

    #[test]
    fn profiles_read_in_either_unit() {
        let (x, r) = profile_from_csv("distance_m, displacement_um\n0,1\n0.001,-2\n").unwrap();
        assert_eq!(x, vec![0.0, 0.001]);
        assert_eq!(r, vec![1e-6, -2e-6]);
    }

    #[test]
    fn spectra_round_trip_exactly() {
        let r = RoughnessSpectrum::iso3095_limit();
        assert_eq!(
            roughness_spectrum_from_csv(&roughness_spectrum_to_csv(&r)).unwrap(),
            r
        );
        let b = crate::spectrum::BandSpectrum::from_levels_db(
            crate::spectrum::BandSet::rolling_noise(),
            vec![10.0; 21],
            crate::spectrum::Reference::Force,
        )
        .unwrap();
        let t = band_spectrum_to_csv(&b);
        assert_eq!(t.lines().count(), 22);
        let row: Vec<f64> = t
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        assert!((row[0] - 1000.0 * 10f64.powf(-1.3)).abs() < 1e-12);
        assert_eq!(row[1], 50.0);
        assert!((row[2] - 10.0).abs() < 1e-12);
    }
}
