//! Wheel flats (paper §3.1): the time histories of Fig. 8 (2 mm new flat at 30 and 80 km/h,
//! 100 kN) and the peak force against speed of Fig. 9 (new and rounded 1 and 2 mm flats,
//! 10–160 km/h), with the speed at which contact is first lost.
//!
//! Run: `cargo run --release --features plot --example paper_fig8_fig9` (`-- --quick` for a coarse speed grid).

mod common;

use common::{plot, write_csv, Axes, Series};
use wheelrail::defect::WheelFlat;
use wheelrail::solver::Simulation;
use wheelrail::Result;

use common::paper::{episodes, flats, run_flat, FLAT_ENTRY_S, W};

const FS: f64 = 200_000.0;

fn run(flat: &WheelFlat, kmh: f64) -> Result<Simulation> {
    run_flat(flat, kmh, FS)
}

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let flats = flats()?;
    let out = common::out_dir("paper_fig8_fig9");

    // Fig. 8
    println!(
        "Fig. 8: 2 mm new flat (length {:.1} mm), 100 kN, mass-spring wheel, {FS} Hz",
        flats[0].1.length_m() * 1e3
    );
    for kmh in [30.0, 80.0] {
        let sim = run(&flats[0].1, kmh)?;
        let entry = FLAT_ENTRY_S;
        let eps = episodes(&sim);
        let peak_t = sim.summary().peak_time_s() - entry;
        println!("  {kmh:>4} km/h: peak {:.2} W at {:.2} ms after entry; loss-of-contact episodes (ms after entry): {}", sim.peak_force_n() / W, peak_t * 1e3,
            eps.iter().map(|(a, b)| format!("{:.2}–{:.2}", (a - entry) * 1e3, (b - entry) * 1e3)).collect::<Vec<_>>().join(", "));
        let rows: Vec<Vec<f64>> = (0..sim.len())
            .map(|i| {
                vec![
                    (sim.time_s(i) - entry) * 1e3,
                    sim.force_n()[i],
                    sim.wheel_displacement_m()[i],
                    sim.rail_displacement_m()[i],
                    sim.excitation_m()[i],
                ]
            })
            .collect();
        write_csv(
            &out.join(format!("fig8_{kmh:.0}kmh.csv")),
            &[
                "t_ms_after_entry",
                "force_n",
                "wheel_m",
                "rail_m",
                "excitation_m",
            ],
            &rows,
        );
        let x0 = sim.wheel_displacement_m()[0];
        let xr0 = sim.rail_displacement_m()[0];
        let window =
            |i: &usize| (sim.time_s(*i) - entry) >= -2e-3 && (sim.time_s(*i) - entry) <= 12e-3;
        let idx: Vec<usize> = (0..sim.len()).filter(window).collect();
        plot(
            &out.join(format!("fig8_{kmh:.0}kmh_force.svg")),
            &Axes {
                title: &format!("Fig. 8: contact force, 2 mm new flat, {kmh} km/h"),
                x_label: "Time after flat entry, ms",
                y_label: "Contact force, kN",
                ..Default::default()
            },
            &[Series::line(
                "contact force",
                idx.iter()
                    .map(|&i| ((sim.time_s(i) - entry) * 1e3, sim.force_n()[i] / 1e3))
                    .collect(),
            )],
        );
        plot(
            &out.join(format!("fig8_{kmh:.0}kmh_displacements.svg")),
            &Axes {
                title: &format!("Fig. 8: displacements (from static), {kmh} km/h"),
                x_label: "Time after flat entry, ms",
                y_label: "Displacement from static, downwards, mm",
                ..Default::default()
            },
            &[
                Series::line(
                    "wheel",
                    idx.iter()
                        .map(|&i| {
                            (
                                (sim.time_s(i) - entry) * 1e3,
                                (sim.wheel_displacement_m()[i] - x0) * 1e3,
                            )
                        })
                        .collect(),
                ),
                Series::line(
                    "rail",
                    idx.iter()
                        .map(|&i| {
                            (
                                (sim.time_s(i) - entry) * 1e3,
                                (sim.rail_displacement_m()[i] - xr0) * 1e3,
                            )
                        })
                        .collect(),
                ),
                Series::line(
                    "excitation",
                    idx.iter()
                        .map(|&i| ((sim.time_s(i) - entry) * 1e3, sim.excitation_m()[i] * 1e3))
                        .collect(),
                ),
            ],
        );
    }

    // Fig. 9
    let speeds: Vec<f64> = if quick {
        vec![10.0, 30.0, 60.0, 100.0, 160.0]
    } else {
        (1..=32).map(|i| 5.0 * i as f64).collect()
    };
    println!("\nFig. 9: peak force / W against speed");
    print!("{:>8}", "km/h");
    for (n, _) in &flats {
        print!("{n:>14}");
    }
    println!();
    let mut rows = Vec::new();
    let mut series: Vec<Series> = flats
        .iter()
        .map(|(n, _)| Series::line_markers(*n, vec![]))
        .collect();
    let mut onset: Vec<Option<f64>> = vec![None; flats.len()];
    for &kmh in &speeds {
        let mut row = vec![kmh];
        print!("{kmh:>8.0}");
        for (k, (_, f)) in flats.iter().enumerate() {
            let sim = run(f, kmh)?;
            let p = sim.peak_force_n() / W;
            if sim.min_force_n() <= 0.0 && onset[k].is_none() {
                onset[k] = Some(kmh);
            }
            print!("{:>14.2}", p);
            row.push(p);
            row.push(sim.min_force_n() / W);
            series[k].points.push((kmh, p));
        }
        println!();
        rows.push(row);
    }
    for ((n, _), o) in flats.iter().zip(&onset) {
        println!(
            "  {n}: contact first lost at {}",
            o.map_or("no speed in the grid".into(), |v| format!(
                "{v} km/h (grid step {} km/h)",
                if quick { "coarse" } else { "5" }
            ))
        );
    }
    let mut header = vec!["speed_kmh".to_string()];
    for (n, _) in &flats {
        let n = n.replace(' ', "_");
        header.push(format!("{n}_peak_over_w"));
        header.push(format!("{n}_min_over_w"));
    }
    write_csv(
        &out.join("fig9_peak_force.csv"),
        &header.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &rows,
    );
    plot(
        &out.join("fig9_peak_force.svg"),
        &Axes {
            title: "Fig. 9: peak contact force, 100 kN",
            x_label: "Train speed, km/h",
            y_label: "Peak contact force / static load W (ratio)",
            ..Default::default()
        },
        &series,
    );
    println!("wrote CSV and SVG plots to {}", out.display());
    Ok(())
}
