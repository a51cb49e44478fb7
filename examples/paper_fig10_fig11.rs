//! Noise from wheel flats against rolling noise (paper §3.2): the band sound power of the 2 mm new
//! flat and of the moderate roughness at 30, 50, 80 and 120 km/h, 100 kN (Fig. 10a/b), and the
//! A-weighted sound power against speed for the new and rounded 1 and 2 mm flats and the
//! moderate and corrugated roughness at 50 and 100 kN (Fig. 11).
//!
//! Flats: the hybrid method — the mass–spring wheel on the fitted track with the Hertz contact in
//! the time domain over one wheel revolution, its equivalent roughness, the detailed model (the
//! synthetic 12-mode wheel on the Timoshenko track) and its radiation, averaged over the
//! revolution; no contact filter (as the paper). Roughness: the detailed linear model directly,
//! through the CNOSSOS contact filter (the paper's spectra were already filtered).
//!
//! Run: `cargo run --release --features plot --example paper_fig10_fig11` (`-- --quick`: three speeds).
//! Writes `target/wheelrail-examples/paper_fig10_fig11/{fig10_bands.csv, fig11_lwa.csv,
//! fig10a.svg, fig10b.svg, fig11_100kn.svg, fig11_50kn.svg}`.

mod common;

use common::paper::{flat_noise, flats, rolling_noise, slope_per_decade};
use common::{plot, write_table, Axes, Scale, Series};
use wheelrail::radiation::SoundPower;
use wheelrail::roughness::PaperRoughness;
use wheelrail::Result;

fn band_series(name: &str, p: &SoundPower) -> Series {
    let pts = p
        .bands()
        .centers_hz()
        .into_iter()
        .zip(p.total().levels_db())
        .collect();
    Series::line(name, pts)
}

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = common::out_dir("paper_fig10_fig11");
    let flats = flats()?;
    let fig10_speeds: &[f64] = if quick {
        &[30.0, 120.0]
    } else {
        &[30.0, 50.0, 80.0, 120.0]
    };
    let speeds: &[f64] = if quick {
        &[30.0, 80.0, 160.0]
    } else {
        &common::paper::FIG11_SPEEDS_KMH
    };

    // Fig. 10
    let mut rows = Vec::new();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for &kmh in fig10_speeds {
        let flat = flat_noise(&flats[0].1, kmh, 100e3)?;
        let rough = rolling_noise(PaperRoughness::Moderate, kmh, 100e3)?;
        for (case, p, list) in [
            ("2 mm new flat", flat.sound(), &mut a),
            ("moderate roughness", &rough, &mut b),
        ] {
            list.push(band_series(&format!("{kmh:.0} km/h"), p));
            for (i, f) in p.bands().centers_hz().iter().enumerate() {
                rows.push(vec![
                    case.to_string(),
                    format!("{kmh}"),
                    format!(
                        "{:.1}",
                        p.bands().bands().nth(i).map_or(*f, |b| b.nominal_hz())
                    ),
                    format!("{:.3}", p.total().levels_db()[i]),
                    format!("{:.3}", p.rail().levels_db()[i]),
                    format!("{:.3}", p.wheel().levels_db()[i]),
                ]);
            }
        }
    }
    write_table(
        &out.join("fig10_bands.csv"),
        &[
            "case",
            "speed_kmh",
            "band_hz",
            "lw_db",
            "rail_db",
            "wheel_db",
        ],
        &rows,
    );
    for (file, title, series) in [
        (
            "fig10a.svg",
            "Fig. 10a: 2 mm new flat, 100 kN (one-revolution average)",
            &a,
        ),
        ("fig10b.svg", "Fig. 10b: moderate roughness, 100 kN", &b),
    ] {
        plot(
            &out.join(file),
            &Axes {
                title,
                x_label: "Frequency, Hz",
                y_label: "Sound power level, dB re 1 pW",
                x_scale: Scale::LogFrequency,
                ..Default::default()
            },
            series,
        );
    }

    // Fig. 11
    let mut rows = Vec::new();
    // (case, load in kN, (speed in km/h, L_WA in dB))
    type Curve = (String, f64, Vec<(f64, f64)>);
    let mut curves: Vec<Curve> = Vec::new();
    for load_kn in [50.0, 100.0] {
        let w = load_kn * 1e3;
        for (name, flat) in &flats {
            let mut pts = Vec::new();
            for &kmh in speeds {
                pts.push((kmh, flat_noise(flat, kmh, w)?.sound().lwa_db()));
            }
            curves.push((format!("{name} flat"), load_kn, pts));
        }
        for case in [PaperRoughness::Moderate, PaperRoughness::Corrugated] {
            let mut pts = Vec::new();
            for &kmh in speeds {
                pts.push((kmh, rolling_noise(case, kmh, w)?.lwa_db()));
            }
            curves.push((format!("{} roughness", case.name()), load_kn, pts));
        }
    }
    for (case, load, pts) in &curves {
        for (v, l) in pts {
            rows.push(vec![
                case.clone(),
                format!("{load}"),
                format!("{v}"),
                format!("{l:.3}"),
            ]);
        }
    }
    write_table(
        &out.join("fig11_lwa.csv"),
        &["case", "load_kn", "speed_kmh", "lwa_db"],
        &rows,
    );
    for (file, load) in [("fig11_100kn.svg", 100.0), ("fig11_50kn.svg", 50.0)] {
        let series: Vec<Series> = curves
            .iter()
            .filter(|c| c.1 == load)
            .map(|c| Series::line_markers(c.0.clone(), c.2.clone()))
            .collect();
        plot(
            &out.join(file),
            &Axes {
                title: &format!(
                    "Fig. 11: A-weighted sound power, one wheel and its track, {load:.0} kN"
                ),
                x_label: "Train speed, km/h",
                y_label: "A-weighted sound power level L_WA, dB(A) re 1 pW",
                x_scale: Scale::Log,
                ..Default::default()
            },
            &series,
        );
    }

    println!(
        "Fig. 11: L_WA (dB(A) re 1 pW) and its slope (dB per decade of speed, from 30 km/h; \
         rounded flats from 50 km/h, where they lose contact; as docs/validation.md)"
    );
    let head: Vec<String> = speeds.iter().map(|v| format!("{v:>6.0}")).collect();
    println!("{:<26} {:>4} {}  slope", "case", "kN", head.join(""));
    for (case, load, pts) in &curves {
        let k0 = if case.contains("rounded") { 50.0 } else { 30.0 };
        let from30: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0 >= k0).collect();
        let row: Vec<String> = pts.iter().map(|p| format!("{:>6.1}", p.1)).collect();
        println!(
            "{case:<26} {load:>4.0} {}  {:>5.1}",
            row.join(""),
            slope_per_decade(&from30)
        );
    }
    let at = |case: &str, load: f64| {
        curves
            .iter()
            .find(|c| c.0 == case && c.1 == load)
            .map(|c| c.2.clone())
    };
    if let (Some(a), Some(b)) = (at("2 mm new flat", 50.0), at("2 mm new flat", 100.0)) {
        let d: Vec<String> = a
            .iter()
            .zip(&b)
            .map(|(x, y)| format!("{:+.1}", y.1 - x.1))
            .collect();
        println!("2 mm new flat, 50 → 100 kN: {} dB", d.join(" "));
    }
    println!("wrote {}", out.display());
    Ok(())
}
