//! The roughness study of the paper's §2.3 (Figs 4 and 5): the four roughness cases at 120 km/h
//! and the seven loads 10–100 kN, non-linear against linear contact, plus the linear-validity
//! advisor's verdict for each of the 28 cases.
//!
//! Run: `cargo run --release --features parallel,plot --example paper_fig4_fig5`
//! (`-- --quick` for a short check: 1 seed, 0.25 s records).

mod common;

use common::{plot, write_csv, Axes, Scale, Series};
use wheelrail::linear::Advisor;
use wheelrail::roughness::PaperRoughness;
use wheelrail::{presets, wheel::RigidWheel, Result};

fn main() -> Result<()> {
    let quick = std::env::args().any(|a| a == "--quick");
    let speed = common::paper::STUDY_SPEED;
    let t0 = std::time::Instant::now();
    let (cases, results, config) = common::paper::roughness_study(quick)?;
    let elapsed = t0.elapsed();
    let (wheel, track) = (RigidWheel::default(), presets::standard_track_fit());
    let advisor = Advisor::new(&wheel, &track, presets::hertz());
    let out = common::out_dir("paper_fig4_fig5");
    let bands = config.bands();

    println!(
        "Roughness study at {:.0} km/h, {} seed(s) x {} samples per point ({:.1?})",
        speed * 3.6,
        config.seeds(),
        config.samples(),
        elapsed
    );
    println!(
        "{:<13} {:>6} {:>8} {:>7} {:>10} {:>9} {:>8} {:>9} {:>10} {:>9}",
        "case",
        "W (kN)",
        "r (µm)",
        "r/d0",
        "mean|ΔL|",
        "spread",
        "loss %",
        "Fmax/W",
        "P_loss",
        "advisor"
    );
    let mut rows = Vec::new();
    let mut agree = 0;
    for ((case, c), r) in cases.iter().zip(&results) {
        let advice = advisor.advise(c.spectrum(), speed, c.preload_n())?;
        let td_linear_ok = r.mean_abs_difference_db() < 1.0;
        if advice.linear_within_1_db() == td_linear_ok {
            agree += 1;
        }
        println!(
            "{:<13} {:>6.0} {:>8.1} {:>7.3} {:>8.2} dB {:>6.2} dB {:>8.2} {:>9.2} {:>10.2e} {:>9}",
            case.name(),
            c.preload_n() / 1e3,
            r.r_rms_m() * 1e6,
            r.ratio(),
            r.mean_abs_difference_db(),
            r.mean_abs_difference_spread_db(),
            100.0 * r.contact_loss_fraction(),
            r.peak_force_ratio(),
            advice.contact_loss_probability(),
            format!("{:?}", advice.verdict())
                .chars()
                .filter(|c| c.is_uppercase())
                .collect::<String>()
        );
        let mut row = vec![
            case.rms_m() * 1e6,
            c.preload_n(),
            r.r_rms_m(),
            r.ratio(),
            r.mean_abs_difference_db(),
            r.mean_abs_difference_spread_db(),
            r.contact_loss_fraction(),
            r.peak_force_ratio(),
            advice.contact_loss_probability(),
            f64::from(u8::from(advice.linear_within_1_db())),
        ];
        row.extend(r.difference_db().iter().copied());
        rows.push(row);
    }
    println!(
        "advisor: LA = linear adequate (r/d0 < 1/3, contact loss improbable), M = marginal \
         (1/3 ≤ r/d0 ≤ 1/2 or loss not improbable), NLR = non-linear required (r/d0 > 1/2); \
         P_loss = its probability of contact loss; mean|ΔL| = mean |non-linear − linear| over \
         the bands, spread = its scatter over the seeds"
    );
    println!("advisor verdict (linear within 1 dB or not) agrees with the time-domain result in {agree} of {} cases", results.len());
    let mut header: Vec<String> = [
        "case_rms_um",
        "load_n",
        "r_rms_m",
        "r_over_d0",
        "mean_abs_diff_db",
        "spread_db",
        "loss_fraction",
        "peak_over_w",
        "advisor_p_loss",
        "advisor_linear_ok",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(
        bands
            .bands()
            .map(|b| format!("diff_{}hz_db", b.nominal_hz())),
    );
    write_csv(
        &out.join("study.csv"),
        &header.iter().map(|s| s.as_str()).collect::<Vec<_>>(),
        &rows,
    );

    for (k, case) in PaperRoughness::ALL.iter().enumerate() {
        let series: Vec<Series> = (0..7)
            .map(|j| {
                let r = &results[7 * k + j];
                Series::line(
                    format!("W = {:.0} kN", r.preload_n() / 1e3),
                    bands
                        .bands()
                        .zip(r.difference_db())
                        .map(|(b, d)| (b.center_hz(), *d))
                        .collect(),
                )
            })
            .collect();
        let title = format!(
            "Fig. 4({}): {} roughness, r_rms = {:.1} µm",
            ['a', 'b', 'c', 'd'][k],
            case.name(),
            case.rms_m() * 1e6
        );
        plot(
            &out.join(format!(
                "fig4{}_{}.svg",
                ['a', 'b', 'c', 'd'][k],
                case.name()
            )),
            &Axes {
                title: &title,
                x_label: "Frequency, Hz",
                y_label: "Force level difference, non-linear - linear, dB",
                x_scale: Scale::LogFrequency,
                x_range: Some((40.0, 6000.0)),
                ..Default::default()
            },
            &series,
        );
    }
    let by_case = |f: &dyn Fn(&wheelrail::study::StudyResult) -> f64| -> Vec<Series> {
        PaperRoughness::ALL
            .iter()
            .enumerate()
            .map(|(k, c)| {
                Series::markers(
                    c.name(),
                    results[7 * k..7 * k + 7]
                        .iter()
                        .map(|r| (r.ratio(), f(r)))
                        .collect(),
                )
            })
            .collect()
    };
    plot(
        &out.join("fig5a_mean_difference.svg"),
        &Axes {
            title: "Fig. 5(a): mean |difference| over 50-5000 Hz",
            x_label: "Roughness over static contact deflection, r_rms / d0 (ratio)",
            y_label: "Mean |L(non-linear) - L(linear)|, dB",
            ..Default::default()
        },
        &by_case(&|r| r.mean_abs_difference_db()),
    );
    plot(
        &out.join("fig5b_contact_loss.svg"),
        &Axes {
            title: "Fig. 5(b): time in loss of contact",
            x_label: "Roughness over static contact deflection, r_rms / d0 (ratio)",
            y_label: "Loss of contact, % of time",
            ..Default::default()
        },
        &by_case(&|r| 100.0 * r.contact_loss_fraction()),
    );
    println!("wrote CSV and SVG plots to {}", out.display());
    Ok(())
}
