//! Receptances of the wheel models, the contact spring, the continuous tracks and their rational
//! fits, 20 Hz – 6 kHz (cf. the paper's Fig. 3), and the fit reports.
//!
//! Run: `cargo run --release --features plot --example receptances`

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use wheelrail::contact::ContactLaw;
use wheelrail::fit::{FitOptions, FitReport};
use wheelrail::system::Receptance;
use wheelrail::track::{RationalTrack, WaveguideTrack};
use wheelrail::{presets, Result};

fn main() -> Result<()> {
    let out = common::out_dir("receptances");
    let timo = presets::standard_track();
    let eb = wheelrail::track::EulerBernoulliTrack::standard();
    let t0 = std::time::Instant::now();
    let fit4 = presets::standard_track_fit();
    let t4 = t0.elapsed();
    let t0 = std::time::Instant::now();
    let (fit8, _) =
        RationalTrack::fit(&timo, &FitOptions::builder().low_hz(20.0).order(8).build()?)?;
    let t8 = t0.elapsed();
    let contact = presets::hertz().linearised(100e3)?;
    let rigid = presets::rigid_wheel();
    let ms = presets::mass_spring_wheel();
    let modal = presets::modal_wheel();

    println!("Rational fits of the standard Timoshenko track (fitted over 20–5000 Hz)");
    println!(
        "{:<6} {:>12} {:>9} {:>9} {:>11} {:>8} {:>13} {:>10} {:>10}",
        "order",
        "range (Hz)",
        "rms (dB)",
        "max (dB)",
        "phase (°)",
        "passive",
        "peak |H| m/N",
        "static",
        "time"
    );
    for (name, fit, t) in [("4", &fit4, t4), ("8", &fit8, t8)] {
        for (lo, hi) in [(20.0, 5000.0), (50.0, 5000.0)] {
            let o = FitOptions::builder().low_hz(lo).high_hz(hi).build()?;
            let r = FitReport::evaluate(fit.rational(), &timo, &o)?;
            println!(
                "{:<6} {:>12} {:>9.2} {:>9.2} {:>11.1} {:>8} {:>13.3e} {:>+9.1}% {:>10.1?}",
                name,
                format!("{lo}-{hi}"),
                r.rms_error_db(),
                r.max_error_db(),
                r.max_phase_error_deg(),
                r.is_passive(),
                r.peak_magnitude().0,
                100.0 * r.static_error(),
                t
            );
        }
    }
    println!(
        "order-4 coefficients: b = {:?}",
        fit4.rational().numerator()
    );
    println!(
        "                      a = {:?}",
        fit4.rational().denominator()
    );
    for p in fit4.rational().poles().iter().filter(|p| p.im >= 0.0) {
        println!(
            "  pole {:.1} {:+.1}i rad/s  ({:.0} Hz, ζ = {:.2})",
            p.re,
            p.im,
            p.norm() / (2.0 * std::f64::consts::PI),
            -p.re / p.norm()
        );
    }

    // landmarks of the Timoshenko track
    let mag = |f: f64| timo.receptance_hz(f).norm();
    let grid: Vec<f64> = (0..4000)
        .map(|i| 20.0 * (6000.0f64 / 20.0).powf(i as f64 / 3999.0))
        .collect();
    println!("\nTimoshenko track landmarks (local extrema of |α_r|):");
    for w in grid.windows(3) {
        let (a, b, c) = (mag(w[0]), mag(w[1]), mag(w[2]));
        if b > a && b > c {
            println!("  peak {:>7.1} Hz  {:.3e} m/N", w[1], b);
        } else if b < a && b < c {
            println!("  dip  {:>7.1} Hz  {:.3e} m/N", w[1], b);
        }
    }
    println!(
        "  static {:.3e} m/N;  contact spring at 100 kN: 1/k_H = {:.3e} m/N",
        timo.receptance(0.0).norm(),
        contact.receptance_m_per_n()
    );

    let freqs: Vec<f64> = (0..300)
        .map(|i| 20.0 * (6000.0f64 / 20.0).powf(i as f64 / 299.0))
        .collect();
    let models: Vec<(&str, &dyn Receptance)> = vec![
        ("rigid wheel", &rigid),
        ("mass-spring wheel", &ms),
        ("modal wheel", &modal),
        ("Timoshenko track", &timo),
        ("Euler-Bernoulli track", &eb),
        ("order-4 fit", &fit4),
        ("order-8 fit", &fit8),
    ];
    let mut rows = Vec::new();
    for f in &freqs {
        let mut r = vec![*f];
        for (_, m) in &models {
            let a = m.receptance_hz(*f);
            r.push(a.norm());
            r.push(a.arg().to_degrees());
        }
        r.push(contact.receptance_m_per_n());
        r.push(timo.decay_rate_db_per_m(2.0 * std::f64::consts::PI * f));
        rows.push(r);
    }
    let mut header = vec!["f_hz".to_string()];
    for (n, _) in &models {
        let n = n.replace([' ', '-'], "_");
        header.push(format!("{n}_mag_m_per_n"));
        header.push(format!("{n}_phase_deg"));
    }
    header.push("contact_100kN_m_per_n".into());
    header.push("timoshenko_decay_db_per_m".into());
    let header: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(&out.join("receptances.csv"), &header, &rows);

    let db = |x: f64| 20.0 * x.log10();
    let mut mag_series: Vec<Series> = models
        .iter()
        .enumerate()
        .map(|(i, (n, _))| {
            Series::line(
                *n,
                freqs
                    .iter()
                    .zip(&rows)
                    .map(|(f, r)| (*f, db(r[1 + 2 * i])))
                    .collect(),
            )
        })
        .collect();
    mag_series.push(Series::line(
        "contact spring, 100 kN",
        freqs
            .iter()
            .map(|f| (*f, db(contact.receptance_m_per_n())))
            .collect(),
    ));
    plot(
        &out.join("receptance_magnitude.svg"),
        &Axes {
            title: "Point receptances (cf. paper Fig. 3)",
            x_label: "Frequency, Hz",
            y_label: "Receptance magnitude, dB re 1 m/N",
            x_scale: Scale::LogFrequency,
            x_range: Some((20.0, 6000.0)),
            y_range: Some((-230.0, -140.0)),
            ..Default::default()
        },
        &mag_series,
    );
    let phase_series: Vec<Series> = models
        .iter()
        .enumerate()
        .map(|(i, (n, _))| {
            Series::line(
                *n,
                freqs
                    .iter()
                    .zip(&rows)
                    .map(|(f, r)| (*f, r[2 + 2 * i]))
                    .collect(),
            )
        })
        .collect();
    plot(
        &out.join("receptance_phase.svg"),
        &Axes {
            title: "Receptance phase",
            x_label: "Frequency, Hz",
            y_label: "Receptance phase, degrees",
            x_scale: Scale::LogFrequency,
            x_range: Some((20.0, 6000.0)),
            y_range: Some((-185.0, 185.0)),
            y_step: Some(45.0),
        },
        &phase_series,
    );
    println!("\nwrote CSV and SVG plots to {}", out.display());
    Ok(())
}
