//! The CSV readers (roughness spectra, measured profiles) and the scenario's file references on
//! hostile text: fields and headers of 1e5 characters, numbers of 1e5 digits, 2²² rows built in
//! memory, stray quotes, byte-order marks. Every error must be short (`long-error` beyond 2 kB)
//! and every call within the CPU budget.

use crate::cx::Cx;
use wheelrail::csv::{profile_from_csv, roughness_spectrum_from_csv};

/// The two readers' headers.
const HEADERS: [&str; 4] = [
    "wavelength_m,level_db",
    "wavelength_mm,level_db",
    "distance_m,displacement_m",
    "distance_m,displacement_um",
];

/// A cell of about `n` characters: digits (a number of 1e5 digits parses to ∞), letters, a
/// decimal with a huge exponent, or a quoted one.
fn long_cell(cx: &mut Cx, n: usize) -> String {
    match cx.pick(&[0, 1, 2, 3, 4]) {
        0 => "1".repeat(n),
        1 => format!("0.{}", "1".repeat(n)),
        2 => "x".repeat(n),
        3 => format!("1e{}", "9".repeat(n)),
        _ => format!("\"{}\"", "2".repeat(n)),
    }
}

/// A table with one hostile part (header, one cell, or the row count).
fn hostile_table(cx: &mut Cx) -> String {
    let header = cx.pick(&HEADERS);
    let n = cx.pick(&[100_000, 70_000, 5_000]);
    let mut rows: Vec<String> = (0..20)
        .map(|i| format!("{:e},{:e}", 0.1 / (i + 1) as f64, i as f64 * 0.5))
        .collect();
    match cx.pick(&[0, 1, 2, 3, 4, 5]) {
        0 => {
            let head = format!("{},{}", long_cell(cx, n), header);
            return format!("{head}\n{}\n", rows.join("\n"));
        }
        1 => {
            let head = format!("{header},{}", "y".repeat(n));
            return format!("{head}\n{}\n", rows.join("\n"));
        }
        2 | 3 => {
            let i = cx.rng_index(rows.len());
            let cell = long_cell(cx, n);
            rows[i] = if cx.coin(0.5) {
                format!("{cell},1.0")
            } else {
                format!("0.01,{cell}")
            };
        }
        4 => {
            let i = cx.rng_index(rows.len());
            rows[i] = format!("0.01,1.0,{}", "z".repeat(n));
        }
        _ => {
            let i = cx.rng_index(rows.len());
            rows[i] = format!("# {}", "c".repeat(n));
        }
    }
    format!("\u{feff}{header}\n{}\n", rows.join("\n"))
}

/// A profile table of `rows` rows (2²² at the largest), built in memory.
fn many_rows(rows: usize, header: &str) -> String {
    use std::fmt::Write as _;
    let mut s = String::with_capacity(rows * 20 + 64);
    s.push_str(header);
    s.push('\n');
    for i in 0..rows {
        let _ = writeln!(
            s,
            "{:e},{:e}",
            i as f64 * 2.5e-4,
            1e-6 * ((i as f64) * 0.37).sin()
        );
    }
    s
}

/// The CSV readers on hostile text (long fields and headers, numbers of 1e5 digits, 2²² rows):
/// every error short, every call within the CPU budget; a profile read whole then analysed.
pub fn csv_readers(cx: &mut Cx) {
    let text = if cx.coin(0.06) {
        let rows = cx.pick(&[1 << 22, (1 << 22) + 1, 1 << 20]);
        let h = cx.pick(&HEADERS);
        many_rows(rows, h)
    } else {
        hostile_table(cx)
    };
    cx.call("csv::roughness_spectrum_from_csv", || {
        roughness_spectrum_from_csv(&text)
    });
    let profile = cx.call("csv::profile_from_csv", || profile_from_csv(&text));
    if let Some((x, r)) = profile {
        use wheelrail::roughness::{ProfileAnalysis, ProfileAnalysisSpec};
        if let Ok(a) = ProfileAnalysis::new(ProfileAnalysisSpec::default()) {
            cx.call("ProfileAnalysis::analyse_record", || {
                a.analyse_record(&x, &r)
            });
        }
    }
    if cx.coin(0.3) {
        scenario_tables(cx, &text);
    }
}

/// The same text as a file a scenario refers to (a roughness table, a measured profile).
fn scenario_tables(cx: &mut Cx, text: &str) {
    let dir = std::env::temp_dir().join(format!(
        "wheelrail-fuzz-csv-{}-{}",
        std::process::id(),
        cx.case
    ));
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    let path = dir.join("table.csv");
    if std::fs::write(&path, text).is_ok() {
        for exc in [
            serde_json::json!({ "roughness_csv": { "path": "table.csv", "seed": 7 } }),
            serde_json::json!({ "measured_profile": { "path": "table.csv", "start_m": 0.0 } }),
            serde_json::json!({ "measured_flat": { "path": "table.csv", "wheel_radius_m": 0.46 } }),
        ] {
            let mut doc: serde_json::Value =
                serde_json::from_str(crate::json::SCENARIO).unwrap_or_default();
            doc["excitation"] = exc;
            doc["settings"]["duration_s"] = serde_json::json!(0.05);
            let text = doc.to_string();
            let d = dir.clone();
            if let Some(s) = cx.call_with(
                "Scenario::from_json(csv)",
                || {
                    wheelrail::scenario::Scenario::from_json(&text)
                        .map(|s| s.with_base_dir(Some(d)))
                },
                |_| vec![],
            ) {
                cx.call("Scenario::excitation(csv)", || s.excitation());
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
