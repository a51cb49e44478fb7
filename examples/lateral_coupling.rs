//! Vertical–lateral coupling at the contact (`wheelrail::lateral`): the paper's §5 statement,
//! after its ref. [19], that "the vertical interaction is found to be largely unaffected by the
//! addition of lateral coupling, although the lateral response is only correctly predicted when
//! the lateral coupling is included".
//!
//! 1. The rail's receptance matrix at a contact 10 mm off the centre line (vertical, lateral,
//!    cross).
//! 2. Linear model, the paper's moderate roughness at 100 km/h: the vertical contact force band
//!    spectra with and without the creep coupling, and the lateral force, for a rigid wheel and
//!    a synthetic flexible wheel with cross terms, contact offsets 0, 10 and 20 mm.
//! 3. Time domain (Hertz contact, creep force following the normal load): a 2 mm flat at
//!    50 km/h with and without the lateral coupling — peak force, loss of contact, and the creep
//!    force, which must vanish while the wheel is off the rail.
//!
//! The lateral and roll parameters of the track and the synthetic wheel's mode shapes are
//! typical values, not data (the paper gives none); the spread over the contact offsets is part
//! of the answer.
//!
//! Run: `cargo run --release --features plot --example lateral_coupling`

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use std::f64::consts::PI;
use wheelrail::fit::FitOptions;
use wheelrail::lateral::{CoupledWheel, KalkerCreep, LateralCoupling, LateralSolver, LateralTrack};
use wheelrail::roughness::PaperRoughness;
use wheelrail::solver::RunSettings;
use wheelrail::spectrum::BandSet;
use wheelrail::{presets, Result};

const W: f64 = 100e3;
const G_PA: f64 = 8.1e10;

fn main() -> Result<()> {
    let out = common::out_dir("lateral_coupling");
    let hertz = presets::hertz();
    let creep = KalkerCreep::new(&hertz, W, G_PA)?;
    println!(
        "Hertz patch at 100 kN: a = {:.2} mm, b = {:.2} mm, Kalker C22 = {:.3}, f22 = {:.3e} N",
        creep.patch().semi_axis_rolling_m() * 1e3,
        creep.patch().semi_axis_lateral_m() * 1e3,
        creep.coefficients().c22,
        creep.creep_coefficient_n(W)
    );

    // 1. the rail receptance matrix
    let track10 = LateralTrack::standard().with_contact_offset_m(0.01)?;
    let freqs: Vec<f64> = (0..=300)
        .map(|i| 20.0 * (5000.0f64 / 20.0).powf(i as f64 / 300.0))
        .collect();
    let rows: Vec<Vec<f64>> = freqs
        .iter()
        .map(|&f| {
            let a = track10.receptance_matrix(2.0 * PI * f);
            vec![f, a[(0, 0)].norm(), a[(1, 1)].norm(), a[(0, 1)].norm()]
        })
        .collect();
    write_csv(
        &out.join("rail_receptance_matrix.csv"),
        &[
            "f_hz",
            "vertical_m_per_n",
            "lateral_m_per_n",
            "cross_m_per_n",
        ],
        &rows,
    );
    let db = |x: f64| 20.0 * x.log10();
    plot(
        &out.join("rail_receptance_matrix.svg"),
        &Axes {
            title: "Rail receptance matrix at a contact 10 mm off the centre line",
            x_label: "Frequency, Hz",
            y_label: "Receptance, dB re 1 m/N",
            x_scale: Scale::LogFrequency,
            x_range: Some((20.0, 5000.0)),
            ..Default::default()
        },
        &[
            Series::line("vertical", rows.iter().map(|r| (r[0], db(r[1]))).collect()),
            Series::line("lateral", rows.iter().map(|r| (r[0], db(r[2]))).collect()),
            Series::line("cross", rows.iter().map(|r| (r[0], db(r[3]))).collect()),
        ],
    );

    // 2. linear model: vertical force with and without the lateral coupling
    let speed = 100.0 / 3.6;
    let bands = BandSet::new(50.0, 5000.0)?;
    let roughness = PaperRoughness::Moderate
        .spectrum(speed)?
        .to_frequency_bands(speed, bands)?;
    let wheels = [
        ("rigid", CoupledWheel::rigid(600.0, 600.0)?),
        ("synthetic flexible", CoupledWheel::synthetic_freight()),
    ];
    println!("\nModerate roughness, 100 km/h, 100 kN, bands 50-5000 Hz (linear model):");
    println!(
        "{:<20} {:>9} {:>22} {:>12} {:>22} {:>22} {:>24}",
        "wheel",
        "offset",
        "max |dL| vertical dB",
        "at band Hz",
        "overall dL vertical dB",
        "lateral - vertical dB",
        "rail lateral, dL dB"
    );
    let mut summary = Vec::new();
    let mut spectra_rows: Vec<Vec<f64>> = bands.centers_hz().iter().map(|f| vec![*f]).collect();
    let mut series = Vec::new();
    for (name, wheel) in &wheels {
        for e_mm in [0.0, 10.0, 20.0] {
            let track = LateralTrack::standard().with_contact_offset_m(e_mm * 1e-3)?;
            let c = LateralCoupling::new(wheel, &track, &hertz, &creep, speed)?;
            let s = c.force_spectra(&roughness)?;
            let (lv, lu, ll) = (
                s.vertical.levels_db(),
                s.uncoupled_vertical.levels_db(),
                s.lateral.levels_db(),
            );
            let (at_hz, dmax) = s.largest_vertical_change();
            let overall = s.overall_vertical_change_db();
            let lat = s.lateral.overall_db() - s.vertical.overall_db();
            let rail_lat = s.rail_lateral.overall_db() - s.uncoupled_rail_lateral.overall_db();
            let show = |x: f64| {
                if x.is_finite() {
                    format!("{x:+.1}")
                } else {
                    "none".into()
                }
            };
            println!(
                "{:<20} {:>6.0} mm {:>+22.2} {:>12.0} {:>+22.2} {:>22} {:>24}",
                name,
                e_mm,
                dmax,
                at_hz,
                overall,
                show(lat),
                show(rail_lat)
            );
            summary.push(vec![
                if *name == "rigid" { 0.0 } else { 1.0 },
                e_mm,
                dmax,
                at_hz,
                overall,
                lat,
                rail_lat,
            ]);
            for (row, (a, (b, l))) in spectra_rows
                .iter_mut()
                .zip(lv.iter().zip(lu.iter().zip(&ll)))
            {
                row.extend([*a, *b, *l]);
            }
            if *name != "rigid" && e_mm == 10.0 {
                let pts = |v: &[f64]| {
                    bands
                        .centers_hz()
                        .iter()
                        .copied()
                        .zip(v.iter().copied())
                        .collect()
                };
                series.push(Series::line_markers("vertical, coupled", pts(&lv)));
                series.push(Series::line_markers(
                    "vertical, vertical-only model",
                    pts(&lu),
                ));
                series.push(Series::line_markers("lateral (creep) force", pts(&ll)));
            }
        }
    }
    write_csv(
        &out.join("linear_summary.csv"),
        &[
            "flexible_wheel",
            "offset_mm",
            "max_band_difference_db",
            "at_band_hz",
            "overall_difference_db",
            "lateral_minus_vertical_db",
            "rail_lateral_coupled_minus_uncoupled_db",
        ],
        &summary,
    );
    let mut header = vec!["band_hz".to_string()];
    for (name, _) in &wheels {
        for e in [0, 10, 20] {
            for q in ["vertical_coupled_db", "vertical_only_db", "lateral_db"] {
                header.push(format!("{}_{e}mm_{q}", name.replace(' ', "_")));
            }
        }
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out.join("force_spectra.csv"), &header, &spectra_rows);
    plot(
        &out.join("force_spectra.svg"),
        &Axes {
            title: "Contact forces, synthetic flexible wheel, contact 10 mm off centre, 100 km/h",
            x_label: "Frequency, Hz",
            y_label: "Force level, dB re 1 N",
            x_scale: Scale::LogFrequency,
            x_range: Some((50.0, 5000.0)),
            ..Default::default()
        },
        &series,
    );

    // 3. time domain: a 2 mm flat at 50 km/h, rigid wheel, contact 10 mm off centre
    let v = 50.0 / 3.6;
    let opts = FitOptions::default();
    let lateral_opts = FitOptions::builder().order(6).build()?;
    let (fitted, reports) = track10.fit(&opts, &lateral_opts, &opts)?;
    println!("\nRational fits over 50-5000 Hz (max error, dB): vertical {:.2}, lateral {:.2}, roll {:.2}",
        reports[0].max_error_db(), reports[1].max_error_db(), reports[2].max_error_db());
    let flat = wheelrail::defect::WheelFlat::builder()
        .depth_m(2e-3)
        .wheel_radius_m(0.46)
        .build()?;
    let fs = 102_400.0;
    let pass = wheelrail::defect::Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(0.05)
        .duration_s(0.11)
        .spacing_m(2e-5)
        .build()?;
    let exc = flat.excitation(&pass)?;
    let settings = RunSettings::builder()
        .preload_n(W)
        .sample_rate_hz(fs)
        .duration_s(0.1)
        .build()?;
    let wheel = CoupledWheel::rigid(600.0, 600.0)?;
    let coupled = LateralSolver::new(wheel, fitted, hertz, creep, v)?;
    let alone = coupled.clone().without_lateral_coupling();
    let unsaturated = LateralSolver::new(
        CoupledWheel::rigid(600.0, 600.0)?,
        coupled.track().clone(),
        hertz,
        creep.without_saturation(),
        v,
    )?;
    println!("\n2 mm flat, 50 km/h, rigid wheel, contact 10 mm off centre (time domain, Hertz):");
    println!(
        "{:<26} {:>14} {:>18} {:>16} {:>18} {:>28}",
        "",
        "peak force kN",
        "no contact (ms)",
        "peak |F_y| kN",
        "max |F_y|/F_z",
        "max |F_y| without contact N"
    );
    let mut hist = Vec::new();
    for (name, s) in [
        ("with lateral coupling", &coupled),
        ("vertical only", &alone),
        ("coupled, creep unsaturated", &unsaturated),
    ] {
        let run = s.run(&exc, &settings)?;
        let (peak, off, fy, fy_off) = (
            run.peak_force_n(),
            run.samples_without_contact(),
            run.peak_lateral_force_n().unwrap(),
            run.max_lateral_force_without_contact_n().unwrap(),
        );
        println!(
            "{:<26} {:>14.1} {:>18.2} {:>16.2} {:>18.3} {:>28.1}",
            name,
            peak / 1e3,
            off as f64 / fs * 1e3,
            fy / 1e3,
            run.max_lateral_to_normal_ratio().unwrap(),
            fy_off
        );
        hist.push(run);
    }
    let t0 = 0.03;
    let rows: Vec<Vec<f64>> = (0..hist[0].len())
        .map(|i| {
            vec![
                i as f64 / fs,
                hist[0].force_n()[i],
                hist[0].lateral_force_n().unwrap()[i],
                hist[1].force_n()[i],
            ]
        })
        .collect();
    write_csv(
        &out.join("flat_time_history.csv"),
        &[
            "t_s",
            "vertical_coupled_n",
            "lateral_coupled_n",
            "vertical_only_n",
        ],
        &rows,
    );
    let window = |k: usize, scale: f64| -> Vec<(f64, f64)> {
        rows.iter()
            .filter(|r| r[0] >= t0 && r[0] <= t0 + 0.04)
            .map(|r| ((r[0] - t0) * 1e3, r[k] * scale))
            .collect()
    };
    plot(
        &out.join("flat_time_history.svg"),
        &Axes {
            title: "2 mm flat, 50 km/h: contact forces with and without lateral coupling",
            x_label: "Time, ms",
            y_label: "Force, kN",
            ..Default::default()
        },
        &[
            Series::line("vertical, coupled", window(1, 1e-3)),
            Series::line("vertical, vertical only", window(3, 1e-3)),
            Series::line("lateral creep force x 10", window(2, 1e-2)),
        ],
    );
    println!("\nwritten to {}", out.display());
    Ok(())
}
