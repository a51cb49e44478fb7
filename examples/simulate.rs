//! Runs a scenario file and writes the time history (CSV), a summary (JSON) and a plot of the
//! contact force against time (`contact_force.svg`).
//!
//! Run: `cargo run --release --features serde --example simulate -- docs/scenario.json target/wheelrail-examples/simulate`

mod common;

use common::{plot, Axes, Series};
use std::fs;
use std::path::PathBuf;
use wheelrail::scenario::Scenario;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: simulate <scenario.json> <output folder>");
        std::process::exit(2);
    }
    let out = match Scenario::from_file(&args[1]).and_then(|s| s.run()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let dir = PathBuf::from(&args[2]);
    fs::create_dir_all(&dir).expect("cannot create the output folder");
    let sim = out.simulation();
    fs::write(
        dir.join("time_history.csv"),
        wheelrail::csv::time_history_to_csv(sim),
    )
    .expect("cannot write CSV");
    fs::write(
        dir.join("summary.json"),
        serde_json::to_string_pretty(out.summary()).unwrap(),
    )
    .expect("cannot write summary");
    let t0 = if sim.is_empty() { 0.0 } else { sim.time_s(0) };
    plot(
        &dir.join("contact_force.svg"),
        &Axes {
            title: &format!("Contact force, {}", args[1]),
            x_label: "Time from the start of the record, ms",
            y_label: "Contact force, kN",
            ..Default::default()
        },
        &[Series::line(
            "contact force",
            (0..sim.len())
                .map(|i| ((sim.time_s(i) - t0) * 1e3, sim.force_n()[i] / 1e3))
                .collect(),
        )],
    );
    println!(
        "peak force            {:>10.1} N ({:.2} W)",
        out.summary().peak_force_n(),
        out.summary().peak_force_n() / sim.preload_n()
    );
    println!(
        "minimum force         {:>10.1} N",
        out.summary().min_force_n()
    );
    println!(
        "contact-loss fraction {:>10.4}",
        out.summary().contact_loss_fraction()
    );
    for d in out.diagnostics() {
        println!("warning: {d}");
    }
    println!(
        "wrote {}/time_history.csv, summary.json and contact_force.svg",
        dir.display()
    );
}
