//! Rail joints (paper §4, Figs 12–13) and the modal wheel at a joint (§5, Figs 14–15).
//!
//! * peak force and the energy of the force within 0.125 s around the joint for step-up and
//!   step-down joints (1–3 mm, 7 mm gap), dipped joints (5 and 10 mm over 0.5 m) and their
//!   combinations, 50–200 km/h, 100 kN, rigid wheel;
//! * a 5 mm dipped joint with a 1 mm step-up at 80 km/h: rigid-mass wheel against the 12-mode
//!   wheel (time histories and force spectra), and the mass-wheel spectrum corrected by the hybrid
//!   method (equivalent roughness through the modal wheel's linear model).
//!
//! Run: `cargo run --release --features plot --example paper_joints` (`-- --quick` for fewer speeds).

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use wheelrail::defect::RailJoint;
use wheelrail::hybrid;
use wheelrail::linear::LinearCoupling;
use wheelrail::spectrum::{BandSet, BandSpectrum};
use wheelrail::system::Receptance;
use wheelrail::wheel::{ModalWheel, RigidWheel, WheelModel};
use wheelrail::{presets, Result};

use common::paper::{joints, run_joint as run, W};

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = common::out_dir("paper_joints");
    let bands = BandSet::rolling_noise();
    let speeds: Vec<f64> = if quick {
        vec![50.0, 100.0, 200.0]
    } else {
        (2..=8).map(|i| 25.0 * i as f64).collect()
    };
    let joints = joints()?;
    println!("Rail joints, 100 kN, rigid wheel: peak force / W and overall force level in 0.125 s (dB re 1 N)");
    print!("{:<22}", "joint");
    for v in &speeds {
        print!("{:>14}", format!("{v} km/h"));
    }
    println!();
    let mut rows = Vec::new();
    let mut band_rows: Vec<Vec<f64>> = bands.bands().map(|b| vec![b.nominal_hz()]).collect();
    let mut band_header = vec!["f_hz".to_string()];
    let mut peak_series = Vec::new();
    let mut level_series = Vec::new();
    for (name, j) in &joints {
        print!("{name:<22}");
        let (mut pk, mut lv) = (Vec::new(), Vec::new());
        for &v in &speeds {
            let sim = run(RigidWheel::default(), j, v)?;
            let spec = sim.force_band_spectrum(bands)?;
            let (p, l) = (sim.peak_force_n() / W, spec.overall_db());
            band_header.push(format!("{}_{v}kmh_db", name.replace([' ', '+'], "_")));
            for (row, lv) in band_rows.iter_mut().zip(spec.levels_db()) {
                row.push(lv);
            }
            print!("{:>7.2} {:>5.1}", p, l);
            rows.push(vec![
                j.step_up_m() * 1e3,
                j.dip_depth_m() * 1e3,
                v,
                p,
                l,
                sim.contact_loss_fraction(),
            ]);
            pk.push((v, p));
            lv.push((v, l));
        }
        println!();
        peak_series.push(Series::line_markers(*name, pk));
        level_series.push(Series::line_markers(*name, lv));
    }
    write_csv(
        &out.join("joints_force_bands.csv"),
        &band_header.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &band_rows,
    );
    write_csv(
        &out.join("joints.csv"),
        &[
            "step_up_mm",
            "dip_mm",
            "speed_kmh",
            "peak_over_w",
            "force_level_db_re_1n_0125s",
            "loss_fraction",
        ],
        &rows,
    );
    plot(
        &out.join("joints_peak_force.svg"),
        &Axes {
            title: "Rail joints: peak contact force, 100 kN",
            x_label: "Train speed, km/h",
            y_label: "Peak contact force / static load W (ratio)",
            ..Default::default()
        },
        &peak_series,
    );
    plot(
        &out.join("joints_force_level.svg"),
        &Axes {
            title: "Rail joints: force level in 0.125 s (cf. Figs 12-13)",
            x_label: "Train speed, km/h",
            y_label: "Overall force level 50-5000 Hz, dB re 1 N",
            ..Default::default()
        },
        &level_series,
    );

    // §5: modal wheel against mass wheel at a 5 mm dip + 1 mm step-up joint, 80 km/h
    let joint = RailJoint::builder()
        .gap_m(7e-3)
        .step_up_m(1e-3)
        .dip_depth_m(5e-3)
        .build()?;
    let modal = ModalWheel::synthetic_freight();
    let mass = RigidWheel::new(modal.total_mass_kg())?;
    let sm = run(modal.clone(), &joint, 80.0)?;
    let sr = run(mass, &joint, 80.0)?;
    let (fm, fr) = (
        sm.force_band_spectrum(bands)?,
        sr.force_band_spectrum(bands)?,
    );
    let track = presets::standard_track_fit();
    let simple = LinearCoupling::from_contact(&mass, &track, &presets::hertz(), W)?;
    let detailed = LinearCoupling::from_contact(&modal, &track, &presets::hertz(), W)?;
    let corrected = hybrid::predict(&fr, &simple, &detailed)?.force().clone();
    let mean_abs = |a: &BandSpectrum, b: &BandSpectrum| -> Result<f64> {
        let d = a.difference_db(b)?;
        Ok(d.iter().map(|x| x.abs()).sum::<f64>() / d.len() as f64)
    };
    println!("\n§5: 5 mm dip + 1 mm step-up, 80 km/h, 100 kN");
    println!(
        "  peak force: modal wheel {:.2} W, mass wheel {:.2} W ({:+.1} %)",
        sm.peak_force_n() / W,
        sr.peak_force_n() / W,
        100.0 * (sr.peak_force_n() / sm.peak_force_n() - 1.0)
    );
    println!("  force spectra, mean |ΔL| 50-5000 Hz against the modal wheel: mass wheel {:.2} dB, hybrid-corrected mass wheel {:.2} dB", mean_abs(&fr, &fm)?, mean_abs(&corrected, &fm)?);
    // the sound power of both: each wheel in the time domain, then the same detailed model
    let (nm, nr) = (
        common::paper::joint_noise_for(modal.clone(), &joint, 80.0)?,
        common::paper::joint_noise_for(mass, &joint, 80.0)?,
    );
    println!(
        "  sound power within 0.125 s: modal wheel in the time domain {:.1} dB(A), mass wheel + hybrid {:.1} dB(A) (rail {:.1} / {:.1}, wheel {:.1} / {:.1})",
        nm.sound().lwa_db(),
        nr.sound().lwa_db(),
        nm.sound().rail().a_weighted_db(),
        nr.sound().rail().a_weighted_db(),
        nm.sound().wheel().a_weighted_db(),
        nr.sound().wheel().a_weighted_db()
    );
    let t0 = sm.time_s(0);
    let rows: Vec<Vec<f64>> = (0..sm.len())
        .map(|i| vec![(sm.time_s(i) - t0) * 1e3, sm.force_n()[i], sr.force_n()[i]])
        .collect();
    write_csv(
        &out.join("fig14_modal_vs_mass.csv"),
        &["t_ms", "force_modal_n", "force_mass_n"],
        &rows,
    );
    let win: Vec<usize> = (0..sm.len())
        .filter(|&i| (sm.time_s(i) - t0) < 0.06)
        .collect();
    plot(
        &out.join("fig14_force.svg"),
        &Axes {
            title: "Fig. 14: contact force at a dipped joint, 80 km/h",
            x_label: "Time, ms",
            y_label: "Contact force, kN",
            ..Default::default()
        },
        &[
            Series::line(
                "modal wheel",
                win.iter()
                    .map(|&i| ((sm.time_s(i) - t0) * 1e3, sm.force_n()[i] / 1e3))
                    .collect(),
            ),
            Series::line(
                "mass wheel",
                win.iter()
                    .map(|&i| ((sr.time_s(i) - t0) * 1e3, sr.force_n()[i] / 1e3))
                    .collect(),
            ),
        ],
    );
    let spec_rows: Vec<Vec<f64>> = bands
        .bands()
        .zip(fm.levels_db())
        .zip(fr.levels_db())
        .zip(corrected.levels_db())
        .map(|(((b, a), m), c)| vec![b.nominal_hz(), a, m, c])
        .collect();
    write_csv(
        &out.join("fig15_spectra.csv"),
        &["f_hz", "modal_db", "mass_db", "mass_hybrid_corrected_db"],
        &spec_rows,
    );
    plot(
        &out.join("fig15_spectra.svg"),
        &Axes {
            title: "Fig. 15: force spectra at a dipped joint, 80 km/h",
            x_label: "Frequency, Hz",
            y_label: "Force level, dB re 1 N",
            x_scale: Scale::LogFrequency,
            x_range: Some((40.0, 6000.0)),
            ..Default::default()
        },
        &[
            Series::line(
                "modal wheel",
                spec_rows.iter().map(|r| (r[0], r[1])).collect(),
            ),
            Series::line(
                "mass wheel",
                spec_rows.iter().map(|r| (r[0], r[2])).collect(),
            ),
            Series::line(
                "mass wheel, hybrid-corrected",
                spec_rows.iter().map(|r| (r[0], r[3])).collect(),
            ),
        ],
    );

    // the rail as a pin-jointed beam at a fish-plated joint (the paper's §4): its receptance at
    // the joint fitted for the time domain, and used for the equivalent roughness
    let at_joint = wheelrail::track::PinJointedTrack::standard().at(0.0)?;
    let (pin_fit, pin_report) = common::paper::pin_jointed_fit()?;
    println!(
        "\nPin-jointed rail at the joint (order-6 fit, rms error {:.2} dB): static receptance {:.2e} m/N against {:.2e} m/N continuous",
        pin_report.rms_error_db(),
        at_joint.receptance(0.0).norm(),
        presets::standard_track().receptance(0.0).norm()
    );
    println!(
        "{:<22} {:>10} {:>22} {:>22}",
        "joint", "km/h", "peak/W continuous rail", "peak/W pin-jointed rail"
    );
    let mut pin_rows = Vec::new();
    for (name, j) in &joints {
        for v in [50.0, 100.0, 200.0] {
            let continuous = run(RigidWheel::default(), j, v)?.peak_force_n() / W;
            let (exc, settings) = common::paper::joint_passage(j, v, common::paper::JOINT_FS)?;
            let pinned = wheelrail::solver::InteractionSolver::new(
                RigidWheel::default(),
                &pin_fit,
                presets::hertz(),
                wheelrail::integrate::Rk4::default(),
            )
            .run(&exc, &settings)?
            .peak_force_n()
                / W;
            println!("{name:<22} {v:>10.0} {continuous:>22.2} {pinned:>22.2}");
            pin_rows.push(vec![v, continuous, pinned]);
        }
    }
    // the equivalent roughness of a pin-jointed run must be taken with the pin-jointed
    // receptance (the paper's correction): for a small joint, where the contact is linear, it
    // then gives back the joint's own profile
    println!(
        "\nEquivalent roughness of a dipped joint at 100 km/h from its run on the pin-jointed rail, re the joint's own profile (dB):"
    );
    println!(
        "{:>8} {:>22} {:>22} {:>22}",
        "band Hz", "0.05 mm dip, pin", "0.05 mm dip, continuous", "5 mm dip, pin"
    );
    let dip = |d: f64| {
        wheelrail::defect::RailJoint::builder()
            .gap_m(7e-3)
            .dip_depth_m(d)
            .build()
    };
    let (small_pin, small_cont, bands) =
        common::paper::pin_equivalent_roughness(&dip(5e-5)?, 100.0, &pin_fit)?;
    let (large_pin, _, _) = common::paper::pin_equivalent_roughness(&dip(5e-3)?, 100.0, &pin_fit)?;
    let mut eq_rows = Vec::new();
    for (i, f) in bands.centers_hz().iter().enumerate() {
        if i % 3 == 0 {
            println!(
                "{f:>8.0} {:>+22.2} {:>+22.2} {:>+22.2}",
                small_pin[i], small_cont[i], large_pin[i]
            );
        }
        eq_rows.push(vec![*f, small_pin[i], small_cont[i], large_pin[i]]);
    }
    write_csv(
        &out.join("pin_jointed_equivalent_roughness.csv"),
        &[
            "band_hz",
            "small_dip_pin_receptance_db",
            "small_dip_continuous_receptance_db",
            "large_dip_pin_receptance_db",
        ],
        &eq_rows,
    );
    plot(
        &out.join("pin_jointed_equivalent_roughness.svg"),
        &Axes {
            title: "Equivalent roughness of a pin-jointed run re the joint's profile, 100 km/h",
            x_label: "Frequency, Hz",
            y_label: "Level difference, dB",
            x_scale: Scale::LogFrequency,
            x_range: Some((50.0, 5000.0)),
            ..Default::default()
        },
        &[
            Series::line_markers(
                "0.05 mm dip, pin-jointed receptance",
                eq_rows.iter().map(|r| (r[0], r[1])).collect(),
            ),
            Series::line_markers(
                "0.05 mm dip, continuous receptance",
                eq_rows.iter().map(|r| (r[0], r[2])).collect(),
            ),
            Series::line_markers(
                "5 mm dip, pin-jointed receptance",
                eq_rows.iter().map(|r| (r[0], r[3])).collect(),
            ),
        ],
    );
    write_csv(
        &out.join("pin_jointed_peaks.csv"),
        &[
            "speed_kmh",
            "peak_over_w_continuous",
            "peak_over_w_pin_jointed",
        ],
        &pin_rows,
    );
    println!("wrote CSV and SVG plots to {}", out.display());
    Ok(())
}
