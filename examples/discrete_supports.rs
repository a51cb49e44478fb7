//! A rail on discrete supports (issue: beyond one wheel on a continuous rail, items 1–2):
//!
//! * the point receptance over a sleeper, at a quarter and at mid-span against the smeared
//!   (continuous) track, Timoshenko and Euler–Bernoulli, with the pinned–pinned frequency
//!   (cf. the receptances of a discretely supported track in Thompson, *Railway Noise and
//!   Vibration*, §3.5);
//! * the decay rates of the discrete and the smeared track;
//! * the modal moving-load rail of the time domain against the Floquet receptance;
//! * a rigid wheel rolling over the sleepers of a smooth rail: the force lines at the
//!   sleeper-passing frequency V/d against speed and pad stiffness, and the band spectrum of the
//!   same run against the force of the paper's moderate roughness on the same track.
//!
//! Run: `cargo run --release --features plot --example discrete_supports` (`-- --quick`: fewer speeds).

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use std::f64::consts::PI;
use wheelrail::excitation::Smooth;
use wheelrail::integrate::Rk4;
use wheelrail::roughness::{PaperRoughness, Synthesis};
use wheelrail::solver::{InteractionSolver, RunSettings};
use wheelrail::spectrum::{BandSet, BandSpectrum, Reference};
use wheelrail::system::Receptance;
use wheelrail::track::{
    BeamTheory, DiscreteTrack, Foundation, FoundationSpec, MovingLoadRail, SupportLayer,
    TimoshenkoTrack, WaveguideTrack,
};
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, Result};

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

fn supports(pad_n_per_m: f64) -> Result<Foundation> {
    Foundation::new(FoundationSpec::TwoLayer {
        pad: SupportLayer::hysteretic(pad_n_per_m, 0.25)?,
        sleeper_mass_kg: 162.0,
        ballast: SupportLayer::hysteretic(5e7, 1.0)?,
        spacing_m: 0.6,
    })
}

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = common::out_dir("discrete_supports");

    // 1. receptances
    let timo = DiscreteTrack::standard();
    let eb = timo.with_beam(BeamTheory::EulerBernoulli);
    let smeared = TimoshenkoTrack::standard();
    let freqs: Vec<f64> = (0..=(if quick { 120 } else { 400 }))
        .map(|i| 20.0 * (5000.0f64 / 20.0).powf(i as f64 / if quick { 120.0 } else { 400.0 }))
        .collect();
    let mut rows = Vec::new();
    for &f in &freqs {
        let w = 2.0 * PI * f;
        rows.push(vec![
            f,
            timo.receptance_at(w, 0.0)?.norm(),
            timo.receptance_at(w, 0.15)?.norm(),
            timo.receptance_at(w, 0.3)?.norm(),
            smeared.receptance(w).norm(),
            eb.receptance_at(w, 0.0)?.norm(),
            eb.receptance_at(w, 0.3)?.norm(),
        ]);
    }
    write_csv(
        &out.join("receptances.csv"),
        &[
            "f_hz",
            "timoshenko_over_sleeper_m_per_n",
            "timoshenko_quarter_span_m_per_n",
            "timoshenko_mid_span_m_per_n",
            "continuous_timoshenko_m_per_n",
            "euler_bernoulli_over_sleeper_m_per_n",
            "euler_bernoulli_mid_span_m_per_n",
        ],
        &rows,
    );
    let names = [
        "Timoshenko, over a sleeper",
        "Timoshenko, quarter span",
        "Timoshenko, mid-span",
        "continuous (smeared) Timoshenko",
        "Euler-Bernoulli, over a sleeper",
        "Euler-Bernoulli, mid-span",
    ];
    let series: Vec<Series> = names
        .iter()
        .enumerate()
        .map(|(i, n)| Series::line(*n, rows.iter().map(|r| (r[0], db(r[1 + i]))).collect()))
        .collect();
    plot(
        &out.join("receptances.svg"),
        &Axes {
            title: "Point receptance of a rail on discrete supports (0.6 m, stiff pads)",
            x_label: "Frequency, Hz",
            y_label: "Receptance magnitude, dB re 1 m/N",
            x_scale: Scale::LogFrequency,
            x_range: Some((20.0, 5000.0)),
            y_range: Some((-210.0, -155.0)),
            ..Default::default()
        },
        &series,
    );
    let peak = |t: &DiscreteTrack, x: f64, lo: f64, hi: f64| -> Result<(f64, f64)> {
        let mut best = (lo, 0.0);
        for i in 0..=400 {
            let f = lo + (hi - lo) * i as f64 / 400.0;
            let a = t.receptance_at(2.0 * PI * f, x)?.norm();
            if a > best.1 {
                best = (f, a);
            }
        }
        Ok(best)
    };
    println!("Pinned–pinned resonance (0.6 m spacing, UIC60, pad 3.5e8 N/m)");
    println!(
        "{:<16} {:>10} {:>16} {:>22}",
        "beam", "f_pp (Hz)", "mid-span peak", "over sleeper / mid-span"
    );
    for (name, t) in [("Timoshenko", &timo), ("Euler–Bernoulli", &eb)] {
        let fpp = t.pinned_pinned_frequency_hz();
        let (fp, _) = peak(t, 0.3, 0.8 * fpp, 1.2 * fpp)?;
        let w = 2.0 * PI * fpp;
        let ratio = db(t.receptance_at(w, 0.0)?.norm() / t.receptance_at(w, 0.3)?.norm());
        println!("{name:<16} {fpp:>10.1} {:>13.1} Hz {ratio:>19.1} dB", fp);
    }

    // 2. decay rates in one-third-octave bands
    let bands = BandSet::new(50.0, 5000.0)?;
    let mut decay_rows = Vec::new();
    for f in bands.centers_hz() {
        let w = 2.0 * PI * f;
        decay_rows.push(vec![
            f,
            timo.decay_rate_db_per_m(w)?,
            eb.decay_rate_db_per_m(w)?,
            smeared.decay_rate_db_per_m(w),
        ]);
    }
    write_csv(
        &out.join("decay_rates.csv"),
        &[
            "f_hz",
            "discrete_timoshenko_db_per_m",
            "discrete_euler_bernoulli_db_per_m",
            "continuous_timoshenko_db_per_m",
        ],
        &decay_rows,
    );
    let dnames = [
        "discrete, Timoshenko",
        "discrete, Euler-Bernoulli",
        "continuous Timoshenko",
    ];
    plot(
        &out.join("decay_rates.svg"),
        &Axes {
            title: "Vertical decay rate of rail waves",
            x_label: "Frequency, Hz",
            y_label: "Decay rate, dB/m",
            x_scale: Scale::LogFrequency,
            x_range: Some((50.0, 5000.0)),
            y_range: Some((0.0, 25.0)),
            ..Default::default()
        },
        &dnames
            .iter()
            .enumerate()
            .map(|(i, n)| {
                Series::line_markers(*n, decay_rows.iter().map(|r| (r[0], r[1 + i])).collect())
            })
            .collect::<Vec<_>>(),
    );
    println!("\nDecay rates, dB/m (discrete T / discrete EB / continuous T)");
    for r in decay_rows.iter().step_by(5) {
        println!(
            "  {:>6.0} Hz  {:>6.2} {:>6.2} {:>6.2}",
            r[0], r[1], r[2], r[3]
        );
    }

    // 3. the time-domain model against the Floquet receptance (Euler–Bernoulli, the same
    // supports with viscous layers, as the time domain has them)
    let viscous = {
        let c = |k: f64, eta: f64| eta * k / (2.0 * PI * 500.0);
        Foundation::new(FoundationSpec::TwoLayer {
            pad: SupportLayer::viscous(3.5e8, c(3.5e8, 0.25))?,
            sleeper_mass_kg: 162.0,
            ballast: SupportLayer::viscous(5e7, c(5e7, 1.0))?,
            spacing_m: 0.6,
        })?
    };
    let floquet = DiscreteTrack::new(
        wheelrail::track::Rail::uic60(),
        viscous,
        BeamTheory::EulerBernoulli,
    )?;
    let modal = MovingLoadRail::builder().foundation(viscous).build()?;
    let centre = modal.contact_position_m(0.0);
    println!(
        "\nModal moving-load rail ({} bays, {} modes, {} states) against the Floquet receptance",
        modal.bays(),
        modal.modes(),
        wheelrail::system::StateSpaceModel::state_dim(&modal)
    );
    for f in [50.0, 200.0, 500.0, 1000.0, 2000.0, 3000.0] {
        let w = 2.0 * PI * f;
        let e = |x: f64| -> Result<f64> {
            Ok(db(modal.receptance_at_position(w, centre + x)?.norm()
                / floquet.receptance_at(w, x)?.norm()))
        };
        println!(
            "  {f:>6.0} Hz: over a sleeper {:+.2} dB, mid-span {:+.2} dB",
            e(0.0)?,
            e(0.3)?
        );
    }

    // 4. parametric excitation on a smooth rail
    let fs = 10_240.0;
    let speeds: Vec<f64> = if quick {
        vec![80.0, 120.0]
    } else {
        vec![40.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0]
    };
    let pads = [1.2e8, 3.5e8, 1.0e9];
    println!("\nSmooth rail, rigid 600 kg wheel, 100 kN: force line at V/d (N), first harmonic");
    print!("{:>10}", "km/h");
    for p in pads {
        print!(" {:>14}", format!("pad {p:.1e}"));
    }
    println!();
    let mut line_rows = Vec::new();
    let run = |pad: f64, kmh: f64, rough: bool| -> Result<(Vec<f64>, MovingLoadRail)> {
        let rail = MovingLoadRail::builder()
            .foundation(supports(pad)?)
            .bays(80)
            .max_frequency_hz(2000.0)
            .speed_m_per_s(kmh / 3.6)
            .build()?;
        let t = rail.valid_until_s() * 0.99;
        let st = RunSettings::builder()
            .preload_n(100e3)
            .sample_rate_hz(fs)
            .duration_s(0.75 * t)
            .settle_s(0.25 * t)
            .build()?;
        let solver = InteractionSolver::new(
            RigidWheel::default(),
            rail.clone(),
            presets::hertz(),
            Rk4::default(),
        );
        let f = if rough {
            let synthesis = Synthesis::builder()
                .speed_m_per_s(kmh / 3.6)
                .sample_rate_hz(fs)
                .samples(1 << 13)
                .seed(7)
                .build()?;
            let r = PaperRoughness::Moderate
                .spectrum(kmh / 3.6)?
                .synthesize(&synthesis)?;
            solver.run(&r, &st)?.force_n().to_vec()
        } else {
            solver.run(&Smooth, &st)?.force_n().to_vec()
        };
        Ok((f, rail))
    };
    for &kmh in &speeds {
        let mut row = vec![kmh, kmh / 3.6 / 0.6];
        print!("{kmh:>10.0}");
        for &p in &pads {
            let (f, rail) = run(p, kmh, false)?;
            let a = common::hann_line(&f, fs, rail.sleeper_passing_frequency_hz());
            print!(" {a:>14.1}");
            row.push(a);
        }
        println!();
        line_rows.push(row);
    }
    write_csv(
        &out.join("sleeper_passing_lines.csv"),
        &[
            "speed_kmh",
            "sleeper_passing_hz",
            "line_n_pad_1.2e8",
            "line_n_pad_3.5e8",
            "line_n_pad_1e9",
        ],
        &line_rows,
    );
    plot(
        &out.join("sleeper_passing_lines.svg"),
        &Axes {
            title: "Force at the sleeper-passing frequency, smooth rail",
            x_label: "Train speed, km/h",
            y_label: "Line amplitude, dB re 1 N",
            x_scale: Scale::Linear,
            ..Default::default()
        },
        &pads
            .iter()
            .enumerate()
            .map(|(i, p)| {
                Series::line_markers(
                    format!("pad {p:.1e} N/m"),
                    line_rows.iter().map(|r| (r[0], db(r[2 + i]))).collect(),
                )
            })
            .collect::<Vec<_>>(),
    );

    // parametric against roughness excitation, 100 km/h, standard pads
    let bands = BandSet::new(20.0, 2000.0)?;
    let spectrum = |f: &[f64]| {
        BandSpectrum::from_signal(
            &f.iter().map(|x| x - 100e3).collect::<Vec<_>>(),
            fs,
            bands,
            Reference::Force,
        )
    };
    let (smooth, rail) = run(3.5e8, 100.0, false)?;
    let (rough, _) = run(3.5e8, 100.0, true)?;
    let (ls, lr) = (spectrum(&smooth)?, spectrum(&rough)?);
    let mut band_rows = Vec::new();
    println!(
        "\n100 km/h (V/d = {:.1} Hz), pad 3.5e8 N/m: band levels of F − W, dB re 1 N",
        rail.sleeper_passing_frequency_hz()
    );
    println!(
        "{:>8} {:>10} {:>12}",
        "band Hz", "smooth", "rough (moderate)"
    );
    for (i, f) in bands.centers_hz().iter().enumerate() {
        let (a, b) = (ls.levels_db()[i], lr.levels_db()[i]);
        band_rows.push(vec![*f, a, b]);
        if i % 3 == 0 {
            println!("{f:>8.0} {a:>10.1} {b:>12.1}");
        }
    }
    write_csv(
        &out.join("parametric_vs_roughness.csv"),
        &[
            "band_hz",
            "smooth_rail_db_re_1n",
            "moderate_roughness_db_re_1n",
        ],
        &band_rows,
    );
    plot(
        &out.join("parametric_vs_roughness.svg"),
        &Axes {
            title: "Contact force on discrete supports, 100 km/h: sleeper passing vs roughness",
            x_label: "Frequency, Hz",
            y_label: "Force band level, dB re 1 N",
            x_scale: Scale::LogFrequency,
            x_range: Some((20.0, 2000.0)),
            ..Default::default()
        },
        &[
            Series::line_markers(
                "smooth rail (sleeper passing only)",
                band_rows.iter().map(|r| (r[0], r[1])).collect(),
            ),
            Series::line_markers(
                "moderate roughness (paper, 7.6 µm)",
                band_rows.iter().map(|r| (r[0], r[2])).collect(),
            ),
        ],
    );
    println!("\nwrote CSV and SVG plots to {}", out.display());
    Ok(())
}
