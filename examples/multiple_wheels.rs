//! Several wheels on one rail in the linear model (`linear::WheelSet`): the rail receptance
//! under the leading wheel of a bogie and of two adjacent bogies, which fluctuates with
//! frequency as waves travel between the wheels, and what that does to the contact force
//! spectra under a rail roughness met by every wheel in turn (cf. Wu & Thompson's multiple-wheel
//! studies, the paper's refs [20]–[21]).
//!
//! And in the time domain (`solver::WheelSetSolver` on a `track::MovingLoadRail`): a 2 mm flat
//! on the leading wheel of a bogie at 50 km/h against the same wheel alone on the rail.
//!
//! Run: `cargo run --release --features plot --example multiple_wheels`

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use std::f64::consts::PI;
use wheelrail::contact::ContactLaw;
use wheelrail::linear::{LinearCoupling, WheelSet};
use wheelrail::roughness::PaperRoughness;
use wheelrail::spectrum::BandSet;
use wheelrail::track::{DiscreteTrack, TimoshenkoTrack};
use wheelrail::wheel::RigidWheel;
use wheelrail::{presets, Result};

fn main() -> Result<()> {
    let out = common::out_dir("multiple_wheels");
    let wheel = RigidWheel::default();
    let track = TimoshenkoTrack::standard();
    let discrete = DiscreteTrack::standard();
    let k_h = presets::hertz().linearised(100e3)?.stiffness_n_per_m();
    let sets: [(&str, Vec<f64>); 3] = [
        ("one wheel", vec![0.0]),
        ("bogie, 2.5 m", vec![0.0, -2.5]),
        (
            "two bogies, 0 / 2.5 / 7.5 / 10 m",
            vec![0.0, -2.5, -7.5, -10.0],
        ),
    ];
    // 1. the rail receptance under the leading wheel
    let freqs: Vec<f64> = (0..=300)
        .map(|i| 50.0 * (5000.0f64 / 50.0).powf(i as f64 / 300.0))
        .collect();
    let mut rows = Vec::new();
    for &f in &freqs {
        let w = 2.0 * PI * f;
        let mut r = vec![f];
        for (_, x) in &sets {
            let set = WheelSet::new(&wheel, &track, k_h, x.clone())?;
            r.push(set.effective_rail_receptance(w, 0)?.norm());
        }
        // the bogie over discrete supports, the leading wheel over a sleeper and mid-span
        for lead in [0.0, 0.3] {
            let set = WheelSet::new(&wheel, &discrete, k_h, vec![lead, lead - 2.5])?;
            r.push(set.effective_rail_receptance(w, 0)?.norm());
        }
        rows.push(r);
    }
    write_csv(
        &out.join("effective_receptance.csv"),
        &[
            "f_hz",
            "one_wheel_m_per_n",
            "bogie_m_per_n",
            "two_bogies_m_per_n",
            "bogie_discrete_over_sleeper_m_per_n",
            "bogie_discrete_mid_span_m_per_n",
        ],
        &rows,
    );
    let db = |x: f64| 20.0 * x.log10();
    let names = [
        "one wheel (continuous track)",
        "bogie, 2.5 m (continuous)",
        "two bogies (continuous)",
        "bogie on discrete supports, over a sleeper",
        "bogie on discrete supports, mid-span",
    ];
    plot(
        &out.join("effective_receptance.svg"),
        &Axes {
            title: "Rail receptance under the leading wheel with the other wheels on the rail",
            x_label: "Frequency, Hz",
            y_label: "Receptance magnitude, dB re 1 m/N",
            x_scale: Scale::LogFrequency,
            x_range: Some((50.0, 5000.0)),
            y_range: Some((-205.0, -160.0)),
            ..Default::default()
        },
        &names
            .iter()
            .enumerate()
            .map(|(i, n)| Series::line(*n, rows.iter().map(|r| (r[0], db(r[1 + i]))).collect()))
            .collect::<Vec<_>>(),
    );
    println!("Rail receptance under the leading wheel against one wheel alone, dB");
    println!(
        "{:>8} {:>10} {:>12} {:>22}",
        "Hz", "bogie", "two bogies", "bogie, discrete (sl.)"
    );
    for r in rows.iter().step_by(30) {
        println!(
            "{:>8.0} {:>+10.2} {:>+12.2} {:>+22.2}",
            r[0],
            db(r[2] / r[1]),
            db(r[3] / r[1]),
            db(r[4] / discrete.receptance_at(2.0 * PI * r[0], 0.0)?.norm())
        );
    }

    // 2. contact force spectra under a rail roughness met by every wheel in turn
    let speed = 100.0 / 3.6;
    let bands = BandSet::new(100.0, 5000.0)?;
    let roughness = PaperRoughness::Moderate
        .spectrum(speed)?
        .to_frequency_bands(speed, bands)?;
    let single = LinearCoupling::new(&wheel, &track, k_h)?.force_spectrum(&roughness)?;
    let mut band_rows: Vec<Vec<f64>> = bands
        .centers_hz()
        .iter()
        .zip(single.levels_db())
        .map(|(f, l)| vec![*f, l])
        .collect();
    let mut header = vec!["band_hz".to_string(), "one_wheel_db_re_1n".to_string()];
    let mut series = vec![Series::line_markers(
        "one wheel",
        band_rows.iter().map(|r| (r[0], r[1])).collect(),
    )];
    for (name, x) in sets.iter().skip(1) {
        let set = WheelSet::new(&wheel, &track, k_h, x.clone())?;
        let spectra = set.force_spectra(&roughness, speed)?;
        for (i, s) in spectra.iter().enumerate() {
            header.push(format!(
                "{}_wheel{}_db_re_1n",
                name.split(',').next().unwrap_or(name).replace(' ', "_"),
                i + 1
            ));
            for (row, l) in band_rows.iter_mut().zip(s.levels_db()) {
                row.push(l);
            }
        }
        series.push(Series::line_markers(
            format!("{name}: leading wheel"),
            bands
                .centers_hz()
                .iter()
                .copied()
                .zip(spectra[0].levels_db())
                .collect(),
        ));
        let total_single: f64 = single.mean_squares().iter().sum();
        print!("\n{name}: total force level per wheel against one wheel alone:");
        for s in &spectra {
            let total: f64 = s.mean_squares().iter().sum();
            print!(" {:+.2} dB", 10.0 * (total / total_single).log10());
        }
        println!();
    }
    let header: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(&out.join("force_spectra.csv"), &header, &band_rows);
    plot(
        &out.join("force_spectra.svg"),
        &Axes {
            title: "Contact force, moderate rail roughness at 100 km/h",
            x_label: "Frequency, Hz",
            y_label: "Force band level, dB re 1 N",
            x_scale: Scale::LogFrequency,
            x_range: Some((100.0, 5000.0)),
            ..Default::default()
        },
        &series,
    );
    // 3. a flat on the leading wheel of a bogie, in the time domain
    let v = 50.0 / 3.6;
    let flat = wheelrail::defect::WheelFlat::builder()
        .depth_m(2e-3)
        .wheel_radius_m(0.46)
        .build()?;
    let fs = 51_200.0;
    let arrival = 0.06;
    let pass = wheelrail::defect::Passage::builder()
        .speed_m_per_s(v)
        .arrival_s(arrival)
        .duration_s(0.13)
        .spacing_m(2e-5)
        .build()?;
    let with_flat = flat.excitation(&pass)?;
    let rail = wheelrail::track::MovingLoadRail::builder()
        .max_frequency_hz(2500.0)
        .speed_m_per_s(v)
        .build()?;
    let settings = wheelrail::solver::RunSettings::builder()
        .preload_n(100e3)
        .sample_rate_hz(fs)
        .duration_s(0.12)
        .build()?;
    let smooth = wheelrail::excitation::Smooth;
    let mut histories = Vec::new();
    println!("\n2 mm flat on the leading wheel, 50 km/h, rigid wheels, discrete supports");
    println!(
        "{:<22} {:>14} {:>20} {:>18}",
        "", "peak force kN", "no contact (ms)", "trailing wheel kN"
    );
    for (name, offsets) in [
        ("wheel alone", vec![0.0]),
        ("bogie, 2.5 m", vec![0.0, -2.5]),
    ] {
        let n = offsets.len();
        let solver = wheelrail::solver::WheelSetSolver::new(
            RigidWheel::default(),
            rail.clone(),
            presets::hertz(),
            wheelrail::integrate::Rk4::default(),
            offsets,
        )?;
        let mut ex: Vec<&dyn wheelrail::excitation::Excitation> = vec![&with_flat];
        ex.extend(std::iter::repeat_n(
            &smooth as &dyn wheelrail::excitation::Excitation,
            n - 1,
        ));
        let run = solver.run(&ex, &settings)?;
        let trailing = if n > 1 {
            let f = run[1].force_n();
            let (lo, hi) = f
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(*x), b.max(*x))
                });
            format!("{:.1} – {:.1}", lo / 1e3, hi / 1e3)
        } else {
            "—".into()
        };
        println!(
            "{name:<22} {:>14.1} {:>20.2} {:>18}",
            run[0].peak_force_n() / 1e3,
            1e3 * run[0].samples_without_contact() as f64 / fs,
            trailing
        );
        histories.push((name, run));
    }
    let mut rows = Vec::new();
    for i in 0..histories[0].1.recorded_samples() as usize {
        rows.push(vec![
            i as f64 / fs,
            histories[0].1[0].force_n()[i],
            histories[1].1[0].force_n()[i],
            histories[1].1[1].force_n()[i],
        ]);
    }
    write_csv(
        &out.join("flat_bogie.csv"),
        &["t_s", "alone_n", "bogie_leading_n", "bogie_trailing_n"],
        &rows,
    );
    let window = |r: &&Vec<f64>| r[0] >= arrival - 0.01 && r[0] <= arrival + 0.03;
    plot(
        &out.join("flat_bogie.svg"),
        &Axes {
            title: "2 mm flat on the leading wheel at 50 km/h: contact force",
            x_label: "Time, s",
            y_label: "Contact force, kN",
            x_scale: Scale::Linear,
            ..Default::default()
        },
        &[
            Series::line(
                "wheel alone",
                rows.iter()
                    .filter(window)
                    .map(|r| (r[0], r[1] / 1e3))
                    .collect(),
            ),
            Series::line(
                "bogie: leading wheel",
                rows.iter()
                    .filter(window)
                    .map(|r| (r[0], r[2] / 1e3))
                    .collect(),
            ),
            Series::line(
                "bogie: trailing wheel",
                rows.iter()
                    .filter(window)
                    .map(|r| (r[0], r[3] / 1e3))
                    .collect(),
            ),
        ],
    );
    println!("\nwrote CSV and SVG plots to {}", out.display());
    Ok(())
}
