//! Synthesises the paper's four roughness cases (§2.3) at 100 km/h, prints their band levels and
//! r.m.s. amplitudes, and writes CSV + SVG under `target/wheelrail-examples/roughness/`.
//!
//! Run: `cargo run --release --features plot --example roughness`

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use wheelrail::roughness::{PaperRoughness, Synthesis};
use wheelrail::spectrum::BandSet;

fn main() -> Result<(), wheelrail::Error> {
    let speed = 100.0 / 3.6;
    let fs = 20_480.0;
    let n = 40_960; // 2 s, 0.5 Hz lines
    let bands = BandSet::new(50.0, 5000.0)?;
    let out = common::out_dir("roughness");

    let mut rows: Vec<Vec<f64>> = bands
        .bands()
        .map(|b| vec![b.nominal_hz(), speed / b.center_hz() * 1e3])
        .collect();
    let mut series = Vec::new();
    println!(
        "Paper roughness cases at {:.0} km/h (synthesised, {n} samples at {fs} Hz)",
        speed * 3.6
    );
    println!(
        "{:<13} {:>14} {:>16} {:>18}",
        "case", "target r_rms", "spectrum r_rms", "synthesised r_rms"
    );
    for (i, case) in PaperRoughness::ALL.iter().enumerate() {
        let spec = case.spectrum(speed)?;
        let synth = Synthesis::builder()
            .speed_m_per_s(speed)
            .sample_rate_hz(fs)
            .samples(n)
            .seed(1000 + i as u64)
            .build()?;
        let history = spec.synthesize(&synth)?;
        let target = spec.to_frequency_bands(speed, bands)?;
        let got = history.band_spectrum(bands)?;
        let r_spec = spec.rms_m(speed, 250.0, 5000.0)?;
        let r_syn = history.band_spectrum(BandSet::new(250.0, 5000.0)?)?.rms();
        let max_err = got
            .difference_db(&target)?
            .iter()
            .fold(0.0f64, |m, d| m.max(d.abs()));
        println!(
            "{:<13} {:>11.2} µm {:>13.2} µm {:>15.2} µm   (max band error {:.2e} dB)",
            case.name(),
            case.rms_m() * 1e6,
            r_spec * 1e6,
            r_syn * 1e6,
            max_err
        );
        for (row, l) in rows.iter_mut().zip(got.levels_db()) {
            row.push(l);
        }
        series.push(Series::line(
            format!("{} ({:.1} µm)", case.name(), case.rms_m() * 1e6),
            // at the wavelength λ = v / f of each band centre, in cm
            bands
                .bands()
                .zip(got.levels_db())
                .map(|(b, l)| (100.0 * speed / b.center_hz(), l))
                .collect(),
        ));
    }
    println!("\nBand levels (dB re 1 µm):");
    println!(
        "{:>7} {:>8} {:>9} {:>13} {:>11} {:>8}",
        "f (Hz)", "λ (mm)", "moderate", "intermediate", "corrugated", "extreme"
    );
    for r in &rows {
        println!(
            "{:>7} {:>8.1} {:>9.1} {:>13.1} {:>11.1} {:>8.1}",
            r[0], r[1], r[2], r[3], r[4], r[5]
        );
    }
    let csv = out.join("roughness_bands.csv");
    write_csv(
        &csv,
        &[
            "f_nominal_hz",
            "wavelength_mm",
            "moderate_db",
            "intermediate_db",
            "corrugated_db",
            "extreme_db",
        ],
        &rows,
    );
    let svg = out.join("roughness_bands.svg");
    plot(
        &svg,
        &Axes {
            title: "Paper roughness cases (synthesised at 100 km/h, one-third octave bands)",
            x_label: "Wavelength, cm",
            y_label: "Roughness level, dB re 1 µm",
            x_scale: Scale::LogWavelength,
            ..Default::default()
        },
        &series,
    );
    println!("\nwrote {} and {}", csv.display(), svg.display());
    Ok(())
}
