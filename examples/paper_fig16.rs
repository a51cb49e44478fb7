//! Contact filters (paper §6, Fig. 16) for a 920 mm wheel at 100 kN: the analytical filter with
//! α = 1 and α = 2, the 2-D mattress filter of six roughness sets and their average, and the
//! CNOSSOS-EU table; then what the mattress does as a *time-domain* contact to the 2 mm new flat
//! and the 2 mm step-up joint (peak force, L_WA, and the band above which it removes more than
//! 3 dB), which the paper proposed but had not done.
//!
//! The six sets are synthesised profiles (random phase, seeded) of the CNOSSOS cast-iron,
//! composite and disc-braked wheel roughness, the ISO 3095 limit and the paper's moderate and
//! corrugated cases, 1.6 m at 0.05 mm; the mattress filter of each is the quasi-static ratio of
//! the roughness the loaded patch passes on to the roughness itself.
//!
//! Run: `cargo run --release --features plot --example paper_fig16` (`-- --quick`: fewer speeds).
//! Writes `target/wheelrail-examples/paper_fig16/{fig16_filters.csv, fig16.svg,
//! mattress_time_domain.csv}`.

mod common;

use common::paper::{filter_bands, filter_sets, mattress_effect, mattress_filter, W};
use common::{plot, write_csv, write_table, Axes, Scale, Series};
use wheelrail::contact::filter::{AnalyticalFilter, CnossosFilter, ContactFilter};
use wheelrail::{presets, Result};

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = common::out_dir("paper_fig16");
    let patch = presets::hertz().contact_patch(W)?;
    let a1 = AnalyticalFilter::from_patch(&patch, 1.0)?;
    let a2 = AnalyticalFilter::from_patch(&patch, 2.0)?;
    let cnossos = CnossosFilter::new(0.92, W)?;
    let sets = filter_sets()?;
    let m = mattress_filter(W)?;
    let bands = filter_bands()?;

    let lambdas: Vec<f64> = bands.bands().map(|b| 1.0 / b.center_hz()).collect();
    let mut rows = Vec::new();
    for l in &lambdas {
        let mut r = vec![
            l * 1e3,
            a1.band_attenuation_db(*l),
            a2.band_attenuation_db(*l),
        ];
        for c in m.per_profile() {
            r.push(c.band_attenuation_db(*l));
        }
        r.push(m.average().band_attenuation_db(*l));
        r.push(cnossos.band_attenuation_db(*l));
        rows.push(r);
    }
    let mut header = vec![
        "wavelength_mm",
        "analytical_alpha1_db",
        "analytical_alpha2_db",
    ];
    let set_names: Vec<String> = sets
        .iter()
        .map(|s| format!("mattress_{}_db", s.0.replace(' ', "_")))
        .collect();
    header.extend(set_names.iter().map(String::as_str));
    header.extend(["mattress_average_db", "cnossos_db"]);
    write_csv(&out.join("fig16_filters.csv"), &header, &rows);
    // plotted against the wavelength in cm
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        lambdas.iter().map(|l| (l * 1e2, f(*l))).collect()
    };
    let mut series = vec![
        Series::line("analytical α = 1", curve(&|l| a1.band_attenuation_db(l))),
        Series::line("analytical α = 2", curve(&|l| a2.band_attenuation_db(l))),
    ];
    for (c, (name, _)) in m.per_profile().iter().zip(&sets) {
        series.push(Series::markers(
            format!("2-D mattress, {name}"),
            curve(&|l| c.band_attenuation_db(l)),
        ));
    }
    series.push(Series::line(
        "2-D mattress, average",
        curve(&|l| m.average().band_attenuation_db(l)),
    ));
    series.push(Series::line(
        "CNOSSOS-EU (DPRS-like)",
        curve(&|l| cnossos.band_attenuation_db(l)),
    ));
    plot(
        &out.join("fig16.svg"),
        &Axes {
            title: "Fig. 16: contact filters, 920 mm wheel, 100 kN",
            x_label: "Wavelength, cm",
            y_label: "Contact filter, dB",
            x_scale: Scale::LogWavelength,
            y_range: Some((-40.0, 2.0)),
            ..Default::default()
        },
        &series,
    );
    println!(
        "Contact filters (dB), 920 mm wheel, 100 kN (patch 2a = {:.1} mm):",
        2e3 * patch.semi_axis_rolling_m()
    );
    println!(
        "{:>8} {:>8} {:>8} {:>9} {:>8}",
        "λ (mm)", "α = 1", "α = 2", "mattress", "CNOSSOS"
    );
    for r in rows.iter().filter(|r| {
        [80.0, 40.0, 20.0, 10.0, 5.0, 2.5, 1.25]
            .iter()
            .any(|m| (r[0] / m - 1.0).abs() < 0.05)
    }) {
        println!(
            "{:>8.2} {:>8.1} {:>8.1} {:>9.1} {:>8.1}",
            r[0],
            r[1],
            r[2],
            r[r.len() - 2],
            r[r.len() - 1]
        );
    }

    // the mattress in the time domain
    let speeds: &[f64] = if quick {
        &[30.0, 160.0]
    } else {
        &[30.0, 50.0, 80.0, 120.0, 160.0]
    };
    let mut rows = Vec::new();
    println!("Mattress against point contact in the time domain (100 kN):");
    println!(
        "{:<18} {:>6} {:>8} {:>8} {:>9} {:>9} {:>12}",
        "defect", "km/h", "peak pt", "peak mt", "LWA pt", "LWA mt", "−3 dB above"
    );
    for (name, is_flat) in [("2 mm new flat", true), ("2 mm step-up joint", false)] {
        for &kmh in speeds {
            let e = mattress_effect(is_flat, kmh)?;
            println!(
                "{name:<18} {kmh:>6.0} {:>8.2} {:>8.2} {:>9.1} {:>9.1} {:>9.0} Hz",
                e.peak_point, e.peak_mattress, e.lwa_point, e.lwa_mattress, e.cut_3db_hz
            );
            rows.push(vec![
                name.to_string(),
                format!("{kmh}"),
                format!("{:.4}", e.peak_point),
                format!("{:.4}", e.peak_mattress),
                format!("{:.3}", e.lwa_point),
                format!("{:.3}", e.lwa_mattress),
                format!("{}", e.cut_3db_hz),
            ]);
        }
    }
    write_table(
        &out.join("mattress_time_domain.csv"),
        &[
            "defect",
            "speed_kmh",
            "peak_point_w",
            "peak_mattress_w",
            "lwa_point_db",
            "lwa_mattress_db",
            "reduction_3db_above_hz",
        ],
        &rows,
    );
    println!("wrote {}", out.display());
    Ok(())
}
