//! Noise from rail joints (paper §4): the A-weighted sound power of one wheel and its track within
//! 1/8 s around the joint, against speed, for un-dipped joints (1, 2, 3 mm step-up, 1 and 2 mm
//! step-down; Fig. 12a), dipped joints without a step (5 and 10 mm dip over 0.5 m each side;
//! Fig. 12b) and dipped joints with steps of ±1 and ±2 mm (Fig. 13), all with a 7 mm gap,
//! 100 kN; and the long-term average over a joint spacing of 20 m against the rolling noise of
//! the moderate roughness.
//!
//! The hybrid method as for the flats (mass–spring wheel in the time domain, detailed 12-mode
//! wheel on the Timoshenko track for the sound), on a continuous rail (the paper's pin-jointed
//! rail is not specified), no contact filter.
//!
//! Run: `cargo run --release --features plot --example paper_fig12_fig13` (`-- --quick`: three speeds).
//! Writes `target/wheelrail-examples/paper_fig12_fig13/{joints_lwa.csv, joints_average_lwa.csv,
//! fig12a.svg, fig12b.svg, fig13a.svg, fig13b.svg}`.

mod common;

use common::paper::{
    joint_noise, rolling_noise, slope_per_decade, JOINT_SPACING_M, JOINT_WINDOW_S,
};
use common::{plot, write_table, Axes, Scale, Series};
use wheelrail::defect::RailJoint;
use wheelrail::roughness::PaperRoughness;
use wheelrail::Result;

struct Joint {
    name: String,
    dip_mm: f64,
    step_mm: f64,
    joint: RailJoint,
}

fn joint(dip_mm: f64, step_mm: f64) -> Result<Joint> {
    let name = if dip_mm == 0.0 {
        if step_mm > 0.0 {
            format!("{step_mm:.0} mm step-up")
        } else {
            format!("{:.0} mm step-down", -step_mm)
        }
    } else if step_mm == 0.0 {
        format!("{dip_mm:.0} mm dip")
    } else if step_mm > 0.0 {
        format!("{dip_mm:.0} mm dip, {step_mm:.0} mm step-up")
    } else {
        format!("{dip_mm:.0} mm dip, {:.0} mm step-down", -step_mm)
    };
    Ok(Joint {
        name,
        dip_mm,
        step_mm,
        joint: RailJoint::builder()
            .gap_m(7e-3)
            .step_up_m(step_mm * 1e-3)
            .dip_depth_m(dip_mm * 1e-3)
            .build()?,
    })
}

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let out = common::out_dir("paper_fig12_fig13");
    let speeds: &[f64] = if quick {
        &[30.0, 80.0, 160.0]
    } else {
        &[30.0, 40.0, 50.0, 60.0, 80.0, 100.0, 120.0, 140.0, 160.0]
    };
    let mut joints = vec![
        joint(0.0, 1.0)?,
        joint(0.0, 2.0)?,
        joint(0.0, 3.0)?,
        joint(0.0, -1.0)?,
        joint(0.0, -2.0)?,
    ];
    for dip in [5.0, 10.0] {
        for step in [0.0, 1.0, 2.0, -1.0, -2.0] {
            joints.push(joint(dip, step)?);
        }
    }
    let mut rows = Vec::new();
    let mut avg_rows = Vec::new();
    let mut curves = Vec::new();
    for j in &joints {
        let mut pts = Vec::new();
        let mut avg = Vec::new();
        let mut peaks = Vec::new();
        for &kmh in speeds {
            let n = joint_noise(&j.joint, kmh)?;
            let l = n.sound().lwa_db();
            let la =
                n.sound()
                    .spacing_average_lwa_db(JOINT_WINDOW_S, kmh / 3.6, JOINT_SPACING_M)?;
            rows.push(vec![
                j.name.clone(),
                format!("{}", j.dip_mm),
                format!("{}", j.step_mm),
                format!("{kmh}"),
                format!("{l:.3}"),
            ]);
            avg_rows.push(vec![
                j.name.clone(),
                format!("{}", j.dip_mm),
                format!("{}", j.step_mm),
                format!("{kmh}"),
                format!("{la:.3}"),
            ]);
            pts.push((kmh, l));
            avg.push((kmh, la));
            peaks.push(n.summary().peak_force_n());
        }
        curves.push((j, pts, avg, peaks));
    }
    let mut rolling = Vec::new();
    for &kmh in speeds {
        let l = rolling_noise(PaperRoughness::Moderate, kmh, 100e3)?.lwa_db();
        rolling.push((kmh, l));
        avg_rows.push(vec![
            "moderate roughness".into(),
            String::new(),
            String::new(),
            format!("{kmh}"),
            format!("{l:.3}"),
        ]);
    }
    write_table(
        &out.join("joints_lwa.csv"),
        &["joint", "dip_mm", "step_mm", "speed_kmh", "lwa_db"],
        &rows,
    );
    write_table(
        &out.join("joints_average_lwa.csv"),
        &["joint", "dip_mm", "step_mm", "speed_kmh", "lavg_db"],
        &avg_rows,
    );
    let figure = |file: &str, title: &str, keep: &dyn Fn(&Joint) -> bool| {
        let series: Vec<Series> = curves
            .iter()
            .filter(|c| keep(c.0))
            .map(|c| Series::line_markers(c.0.name.clone(), c.1.clone()))
            .collect();
        plot(
            &out.join(file),
            &Axes {
                title,
                x_label: "Train speed, km/h",
                y_label: "L_WA within 0.125 s, dB(A) re 1 pW",
                x_scale: Scale::Log,
                ..Default::default()
            },
            &series,
        );
    };
    figure(
        "fig12a.svg",
        "Fig. 12a: un-dipped joints, 7 mm gap, 100 kN",
        &|j| j.dip_mm == 0.0,
    );
    figure(
        "fig12b.svg",
        "Fig. 12b: dipped joints without a step",
        &|j| j.dip_mm > 0.0 && j.step_mm == 0.0,
    );
    figure("fig13a.svg", "Fig. 13a: 5 mm dip with steps", &|j| {
        j.dip_mm == 5.0
    });
    figure("fig13b.svg", "Fig. 13b: 10 mm dip with steps", &|j| {
        j.dip_mm == 10.0
    });

    println!(
        "L_WA within 0.125 s (dB(A) re 1 pW), slope from 30 km/h (dB/decade), peak force range (W)"
    );
    let head: Vec<String> = speeds.iter().map(|v| format!("{v:>6.0}")).collect();
    println!("{:<28} {}  slope  peak/W", "joint", head.join(""));
    for (j, pts, _, peaks) in &curves {
        let row: Vec<String> = pts.iter().map(|p| format!("{:>6.1}", p.1)).collect();
        let (lo, hi) = peaks
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(*p), b.max(*p)));
        println!(
            "{:<28} {}  {:>5.1}  {:.2}–{:.2}",
            j.name,
            row.join(""),
            slope_per_decade(pts),
            lo / 1e5,
            hi / 1e5
        );
    }
    let row: Vec<String> = rolling.iter().map(|p| format!("{:>6.1}", p.1)).collect();
    println!(
        "{:<28} {}  {:>5.1}",
        "moderate rolling noise",
        row.join(""),
        slope_per_decade(&rolling)
    );
    println!("Average over a {JOINT_SPACING_M} m joint spacing (dB(A)):");
    for (j, _, avg, _) in curves
        .iter()
        .filter(|c| c.0.dip_mm == 5.0 && (c.0.step_mm == 0.0 || c.0.step_mm == 2.0))
    {
        let row: Vec<String> = avg.iter().map(|p| format!("{:>6.1}", p.1)).collect();
        println!(
            "{:<28} {}  {:>5.1}",
            j.name,
            row.join(""),
            slope_per_decade(avg)
        );
    }
    println!("wrote {}", out.display());
    Ok(())
}
