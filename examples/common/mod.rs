//! Small helpers shared by the examples: CSV output and SVG line plots under `target/`.
#![allow(dead_code)]

pub mod paper;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The examples' output folder, `target/wheelrail-examples/<name>` (created).
pub fn out_dir(name: &str) -> PathBuf {
    let base = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target"));
    let dir = base.join("wheelrail-examples").join(name);
    fs::create_dir_all(&dir).expect("cannot create the output folder");
    dir
}

/// Writes a CSV file of text cells (quoted where they hold a comma) with a header row.
pub fn write_table(path: &Path, header: &[&str], rows: &[Vec<String>]) {
    let mut f = fs::File::create(path).expect("cannot create the CSV file");
    writeln!(f, "{}", header.join(",")).unwrap();
    for r in rows {
        let cells: Vec<String> = r
            .iter()
            .map(|c| {
                if c.contains(',') {
                    format!("\"{c}\"")
                } else {
                    c.clone()
                }
            })
            .collect();
        writeln!(f, "{}", cells.join(",")).unwrap();
    }
}

/// Writes a CSV file with a header row.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) {
    let mut f = fs::File::create(path).expect("cannot create CSV");
    writeln!(f, "{}", header.join(",")).unwrap();
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:.6e}")).collect();
        writeln!(f, "{}", line.join(",")).unwrap();
    }
}

#[cfg(feature = "plot")]
#[allow(unused_imports)]
pub use plotting::{plot, Axes, Draw, Scale, Series};

/// The examples' plots (feature `plot`: the figure examples require it).
#[cfg(feature = "plot")]
mod plotting {
    use std::fs;
    use std::path::Path;

    /// How a series is drawn.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Draw {
        /// A line through the points.
        Line,
        /// A marker at each point, no line.
        Markers,
        /// A line through the points and a marker at each.
        LineMarkers,
    }

    /// One named curve, as the examples build them (points may be pushed one by one); drawn by
    /// [`plot`] with `wheelrail::plot` (feature `plot`).
    pub struct Series {
        pub name: String,
        pub points: Vec<(f64, f64)>,
        pub draw: Draw,
    }

    impl Series {
        /// A line.
        pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
            Self::new(name, points, Draw::Line)
        }
        /// Markers only.
        pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
            Self::new(name, points, Draw::Markers)
        }
        /// A line with a marker at each point (for curves of few points).
        pub fn line_markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
            Self::new(name, points, Draw::LineMarkers)
        }
        fn new(name: impl Into<String>, points: Vec<(f64, f64)>, draw: Draw) -> Self {
            Self {
                name: name.into(),
                points,
                draw,
            }
        }
    }

    pub use wheelrail::plot::Scale;

    /// Axis settings of a plot. Labels should carry their unit ("Frequency, Hz").
    #[derive(Default)]
    pub struct Axes<'a> {
        pub title: &'a str,
        pub x_label: &'a str,
        pub y_label: &'a str,
        pub x_scale: Scale,
        /// The x range (from the data when `None`).
        pub x_range: Option<(f64, f64)>,
        /// The y range (from the data when `None`); the y axis is linear.
        pub y_range: Option<(f64, f64)>,
        /// The spacing of the y ticks (chosen from the range when `None`).
        pub y_step: Option<f64>,
    }

    /// Writes an SVG plot of the series ([`wheelrail::plot::Chart::to_svg`]).
    pub fn plot(path: &Path, axes: &Axes, series: &[Series]) {
        use wheelrail::plot as wp;
        let mut a = wp::Axes::new(axes.title, axes.x_label, axes.y_label).x_scale(axes.x_scale);
        if let Some((lo, hi)) = axes.x_range {
            a = a.x_range(lo, hi);
        }
        if let Some((lo, hi)) = axes.y_range {
            a = a.y_range(lo, hi);
        }
        if let Some(step) = axes.y_step {
            a = a.y_step(step);
        }
        let chart = series.iter().fold(wp::Chart::new(a), |c, s| {
            let pts = s.points.iter().copied();
            c.with(match s.draw {
                Draw::Line => wp::Series::line(s.name.clone(), pts),
                Draw::Markers => wp::Series::markers(s.name.clone(), pts),
                Draw::LineMarkers => wp::Series::line_markers(s.name.clone(), pts),
            })
        });
        let svg = chart.to_svg().expect("the plot cannot be drawn");
        fs::write(path, svg).expect("cannot write the plot");
    }
}

/// The amplitude of the line at `f` Hz in a record sampled at `fs` Hz (Hann window, mean
/// removed), in the record's unit.
pub fn hann_line(record: &[f64], fs: f64, f: f64) -> f64 {
    use std::f64::consts::PI;
    use wheelrail::num_complex::Complex64;
    let n = record.len() as f64;
    let mean = record.iter().sum::<f64>() / n;
    let (mut s, mut wsum) = (Complex64::new(0.0, 0.0), 0.0);
    for (i, x) in record.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * PI * i as f64 / n).cos();
        wsum += w;
        s += w * (x - mean) * Complex64::cis(-2.0 * PI * f * i as f64 / fs);
    }
    2.0 * s.norm() / wsum
}
