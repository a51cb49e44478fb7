//! The SVG line chart: axes, ticks, grid, series in distinct styles, a legend.

use crate::error::{Error, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Draw {
    /// A line through the points.
    Line,
    /// A marker at each point, no line.
    Markers,
    /// A line through the points and a marker at each.
    LineMarkers,
    /// A vertical bar with end caps from each point's low to its high value (an interval),
    /// with a marker at its level.
    Intervals,
}

/// One named curve of a [`Chart`]. Its colour, dash pattern and marker shape follow from its
/// place in the chart, so that no two series look alike (up to 20 lines, 90 marker series); the
/// legend shows the same style. Points need not be finite: a non-finite point (or a
/// non-positive one on a logarithmic axis) breaks a line and is not drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    name: String,
    /// `(x, y, low, high)`; `low = high = y` except for intervals.
    points: Vec<(f64, f64, f64, f64)>,
    draw: Draw,
}

impl Series {
    /// A line.
    pub fn line(name: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(name, points, Draw::Line)
    }
    /// Markers only.
    pub fn markers(name: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(name, points, Draw::Markers)
    }
    /// A line with a marker at each point (for curves of few points).
    pub fn line_markers(
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
    ) -> Self {
        Self::new(name, points, Draw::LineMarkers)
    }
    /// Intervals: `(x, level, low, high)`, a bar from `low` to `high` at `x` with a marker at
    /// `level`.
    pub fn intervals(
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64, f64, f64)>,
    ) -> Self {
        Self {
            name: name.into(),
            points: points.into_iter().collect(),
            draw: Draw::Intervals,
        }
    }
    fn new(
        name: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
        draw: Draw,
    ) -> Self {
        Self {
            name: name.into(),
            points: points.into_iter().map(|(x, y)| (x, y, y, y)).collect(),
            draw,
        }
    }
    /// The series' name (its legend entry).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// How it is drawn.
    pub fn draw(&self) -> Draw {
        self.draw
    }
    /// Its points `(x, y)` (for intervals, `y` is the level).
    pub fn points(&self) -> impl ExactSizeIterator<Item = (f64, f64)> + '_ {
        self.points.iter().map(|p| (p.0, p.1))
    }
    /// For [`Draw::Intervals`], each point's `(low, high)`; otherwise `(y, y)`.
    pub fn ranges(&self) -> impl ExactSizeIterator<Item = (f64, f64)> + '_ {
        self.points.iter().map(|p| (p.2, p.3))
    }
}

/// The scale of the x axis and the ticks it gets (the y axis is linear: levels in dB, forces).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Scale {
    /// Linear, ticks at 1, 2, 2.5 or 5 × 10ⁿ steps.
    #[default]
    Linear,
    /// Logarithmic frequency (Hz): labels at the octave-band centres (… 31.5, 63, 125, 250, 500,
    /// 1k, 2k, 4k, 8k …), grid lines at every one-third-octave centre.
    LogFrequency,
    /// Logarithmic wavelength, long wavelengths on the left (as ISO 3095 / EN 15610 roughness
    /// plots): labels in a 1-2-5 sequence in the unit of the data.
    LogWavelength,
    /// Logarithmic, labels in a 1-2-5 sequence (denser when the range is short).
    Log,
}

/// The axes of a [`Chart`]: title, labels (with their unit: "Frequency, Hz"), the x scale and
/// optional ranges.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Axes {
    title: String,
    x_label: String,
    y_label: String,
    x_scale: Scale,
    x_range: Option<(f64, f64)>,
    y_range: Option<(f64, f64)>,
    y_step: Option<f64>,
}

impl Axes {
    /// Axes with a title and axis labels, a linear x axis, ranges from the data.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            ..Self::default()
        }
    }
    /// The x scale.
    pub fn x_scale(mut self, scale: Scale) -> Self {
        self.x_scale = scale;
        self
    }
    /// The x range (from the data when not set); checked when the chart is drawn.
    pub fn x_range(mut self, low: f64, high: f64) -> Self {
        self.x_range = Some((low, high));
        self
    }
    /// The y range (from the data when not set); checked when the chart is drawn.
    pub fn y_range(mut self, low: f64, high: f64) -> Self {
        self.y_range = Some((low, high));
        self
    }
    /// The spacing of the y ticks (chosen from the range when not set); at most 200 ticks.
    pub fn y_step(mut self, step: f64) -> Self {
        self.y_step = Some(step);
        self
    }
    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }
    /// The x axis label.
    pub fn x_label(&self) -> &str {
        &self.x_label
    }
    /// The y axis label.
    pub fn y_label(&self) -> &str {
        &self.y_label
    }
}

/// A line chart: [`Axes`] and [`Series`], drawn as SVG by [`Chart::to_svg`] (plotters' SVG
/// backend; text as SVG `<text>` in the viewer's sans-serif font, so no font library is needed).
///
/// ```
/// use wheelrail::plot::{Axes, Chart, Scale, Series};
/// let chart = Chart::new(
///     Axes::new("A-weighting", "Frequency, Hz", "Weighting, dB").x_scale(Scale::LogFrequency),
/// )
/// .with(Series::line(
///     "A",
///     [(100.0, -19.1), (1000.0, 0.0), (10000.0, -2.5)],
/// ));
/// let svg = chart.to_svg()?;
/// assert!(svg.starts_with("<svg") && svg.contains("Frequency, Hz") && svg.contains("1k"));
/// # Ok::<(), wheelrail::Error>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Chart {
    axes: Axes,
    series: Vec<Series>,
}

impl Chart {
    /// A chart without series.
    pub fn new(axes: Axes) -> Self {
        Self {
            axes,
            series: Vec::new(),
        }
    }
    /// With one more series (drawn over the earlier ones).
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }
    /// The same chart with another title.
    pub fn retitled(mut self, title: impl Into<String>) -> Self {
        self.axes.title = title.into();
        self
    }
    /// Adds a series.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }
    /// The axes.
    pub fn axes(&self) -> &Axes {
        &self.axes
    }
    /// The series, in drawing order.
    pub fn series(&self) -> &[Series] {
        &self.series
    }

    /// The chart as an SVG document: grid, ticks and labels as the axes say, the series in
    /// distinct styles (dashed lines as SVG dash arrays: the document grows with the points,
    /// not with the drawn length) and, for more than one series or one that is not a plain
    /// line, a legend to the right of the plot area (the canvas widens to hold it; at most
    /// [`LEGEND_ROWS`] rows, the rest counted in the last). Points outside the ranges are
    /// clipped; a line of more points than the plot has pixel columns is drawn through the
    /// least and largest value of each column (the same picture, in a bounded document). An
    /// interval without a finite end (an empty band's −∞ dB) is drawn to the frame, with an
    /// open arrow; one wholly outside the y range is not drawn. Text is cut to the space it has
    /// (ending in "…"); characters that XML does not allow are left out.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an `x_range` or `y_range` that is not two finite,
    /// increasing numbers (positive on a logarithmic axis), a `y_step` that is not positive
    /// and finite or gives more than 200 ticks; [`Error::InvalidInput`] (`series`) for data
    /// whose finite values span more than a float can hold.
    pub fn to_svg(&self) -> Result<String> {
        let frame = Frame::of(self)?;
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (frame.width, frame.height)).into_drawing_area();
            draw(&root, self, &frame).map_err(|e| Error::InvalidInput {
                name: "chart".into(),
                reason: format!("cannot be drawn: {e}"),
            })?;
        }
        Ok(with_dashes(svg))
    }
}

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
/// Dash patterns in pixels (on, off, on, off …): solid, dashed, dotted, dash-dot.
const DASHES: [&str; 4] = ["", "9 5", "2 3.5", "10 4 2 4"];
const MARKERS: usize = 9;
const FONT: &str = "sans-serif";
/// The most ticks an axis gets.
const MAX_TICKS: f64 = 200.0;
/// The most labels a logarithmic axis gets before it labels every few decades only.
const MAX_LOG_LABELS: usize = 12;
/// The legend's rows at most: beyond, the last row counts the series left out.
pub const LEGEND_ROWS: usize = 30;
/// The width of the legend's names at most, px.
const LEGEND_TEXT_PX: f64 = 420.0;
const PLOT_WIDTH: u32 = 860;
/// Legend line length and row height, px.
const SAMPLE: f64 = 44.0;
const ROW: f64 = 22.0;

/// The colour a dashed line is drawn in first, standing for its palette colour and dash
/// pattern: [`with_dashes`] writes the two into the document. Its red channel 1 is in no
/// palette or grid colour.
fn dash_colour(palette: usize, dash: usize) -> RGBColor {
    RGBColor(1, palette as u8, dash as u8)
}

/// The document with each dashed line's stand-in colour ([`dash_colour`]) replaced by its
/// palette colour and an SVG `stroke-dasharray`, in one pass.
fn with_dashes(svg: String) -> String {
    use std::fmt::Write as _;
    const TAG: &str = "stroke=\"#01";
    if !svg.contains(TAG) {
        return svg;
    }
    let mut out = String::with_capacity(svg.len() + svg.len() / 8);
    let mut rest = svg.as_str();
    while let Some(k) = rest.find(TAG) {
        out.push_str(&rest[..k]);
        let after = &rest[k + TAG.len()..];
        // two hex digits of the palette index, two of the dash pattern, the closing quote
        let code = after.get(..5).and_then(|h| {
            let p = usize::from_str_radix(&h[..2], 16).ok()?;
            let d = usize::from_str_radix(&h[2..4], 16).ok()?;
            (h.ends_with('"') && p < PALETTE.len() && (1..DASHES.len()).contains(&d))
                .then_some((p, d))
        });
        match code {
            Some((p, d)) => {
                let c = PALETTE[p];
                let _ = write!(
                    out,
                    "stroke=\"#{:02X}{:02X}{:02X}\" stroke-dasharray=\"{}\"",
                    c.0, c.1, c.2, DASHES[d]
                );
                rest = &after[5..];
            }
            None => {
                out.push_str(TAG);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The finite range of the x or y values (with their intervals' finite ends), positive only
/// on a log axis.
fn finite_range(series: &[Series], x: bool, log: bool) -> (f64, f64) {
    let vals = series.iter().flat_map(|s| {
        s.points
            .iter()
            .flat_map(move |p| if x { [p.0, p.0, p.0] } else { [p.1, p.2, p.3] })
    });
    vals.filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// `v` to `digits` significant digits, trailing zeros dropped; very small or large values in
/// exponent form (`2.5e-7`).
fn fmt_sig(v: f64, digits: usize) -> String {
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if v == 0.0 {
        return "0".into();
    }
    if v.abs() < 1e-4 || v.abs() >= 1e7 {
        let s = format!("{v:.*e}", digits.saturating_sub(1));
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{e}", trim(m));
    }
    let exp = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - exp).max(0) as usize;
    trim(&format!("{v:.decimals$}"))
}

/// A value of a 1-2-5 (or octave) sequence as short as it is exact.
fn fmt_num(v: f64) -> String {
    (1..=17)
        .map(|d| fmt_sig(v, d))
        .find(|l| {
            l.parse::<f64>()
                .is_ok_and(|x| (x - v).abs() <= 1e-9 * v.abs())
        })
        .unwrap_or_else(|| format!("{v:e}"))
}

/// Labels of linear ticks spaced `step`: the fewest significant digits that put each label
/// within a thousandth of the step of its tick (so that no two read alike and none is
/// wrong); ticks closer than the float can tell apart get its shortest exact form.
fn linear_labels(values: &[f64], step: f64) -> Vec<String> {
    (1..=17)
        .map(|d| values.iter().map(|v| fmt_sig(*v, d)).collect::<Vec<_>>())
        .find(|labels| {
            labels
                .iter()
                .zip(values)
                .all(|(l, v)| l.parse::<f64>().is_ok_and(|x| (x - v).abs() <= 1e-3 * step))
        })
        .unwrap_or_else(|| values.iter().map(|v| format!("{v:e}")).collect())
}

/// A frequency label: 1000 Hz and above as "1k", "31.5k" when that is short, else as `fmt_num`.
fn fmt_hz(v: f64) -> String {
    if (1000.0..1e7).contains(&v) && ((v / 100.0).round() - v / 100.0).abs() < 1e-9 * v {
        format!("{}k", fmt_num(v / 1000.0))
    } else {
        fmt_num(v)
    }
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 9.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag)
}

/// Whether `v` lies in `lo..=hi` of a (positive) log axis, to a relative 1e-9.
fn inside(v: f64, lo: f64, hi: f64) -> bool {
    v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9)
}

type Ticks = (Vec<(f64, String)>, Vec<f64>);

/// Labelled ticks and unlabelled (minor) grid positions of an axis over `lo..hi`; a log axis
/// too short for three of its labels gets linear ones.
fn ticks(scale: Scale, lo: f64, hi: f64, step: Option<f64>) -> Ticks {
    let (major, minor) = scale_ticks(scale, lo, hi, step);
    if scale == Scale::Linear || major.len() >= 3 {
        return (major, minor);
    }
    scale_ticks(Scale::Linear, lo, hi, None)
}

/// Linear ticks: at multiples of `step`, or at the two ends when the range is too narrow for
/// its magnitude (a tick count that a float cannot count).
fn linear_ticks(lo: f64, hi: f64, step: Option<f64>) -> Vec<(f64, String)> {
    // in halves, so that a span near the float's range does not overflow
    let half = 0.5 * hi - 0.5 * lo;
    let step = step.unwrap_or_else(|| {
        if (2.0 * half).is_finite() {
            nice_step(2.0 * half)
        } else {
            2.0 * nice_step(half)
        }
    });
    let (a, b) = ((lo / step - 1e-9).ceil(), (hi / step + 1e-9).floor());
    let values: Vec<f64> =
        if a.is_finite() && b.is_finite() && a.abs() < 1e15 && b.abs() < 1e15 && b - a <= MAX_TICKS
        {
            (a as i64..=b as i64).map(|k| k as f64 * step).collect()
        } else {
            vec![lo, hi]
        };
    let spacing = if values.len() > 1 {
        values[1] - values[0]
    } else {
        step
    };
    values
        .iter()
        .copied()
        .zip(linear_labels(&values, spacing))
        .collect()
}

/// Every `k`-th of `values` (the first kept), with `k` so that at most `max` are left.
fn thinned(values: Vec<f64>, max: usize) -> Vec<f64> {
    let k = values.len().div_ceil(max.max(1)).max(1);
    values.into_iter().step_by(k).collect()
}

fn scale_ticks(scale: Scale, lo: f64, hi: f64, step: Option<f64>) -> Ticks {
    // (a log axis is positive; the decades are bounded by the float's range)
    let decade = |v: f64| v.log10().clamp(-330.0, 310.0) as i32;
    let decades = (decade(lo) - 1)..=(decade(hi) + 1);
    let per_decade = |mantissas: &[f64]| -> Vec<f64> {
        decades
            .clone()
            .flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)))
            .filter(|v| inside(*v, lo, hi))
            .collect()
    };
    let minor_of = |major: &[(f64, String)], all: Vec<f64>| -> Vec<f64> {
        if major.len() > 2 * MAX_LOG_LABELS {
            return Vec::new();
        }
        all.into_iter()
            .filter(|v| major.iter().all(|(m, _)| (v / m - 1.0).abs() > 1e-6))
            .collect()
    };
    let third = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
    match scale {
        Scale::Linear => (linear_ticks(lo, hi, step), Vec::new()),
        // the octave centres from 1 Hz to 63 kHz; a wider axis is labelled by decades
        Scale::LogFrequency if lo >= 0.5 && hi <= 1e5 => {
            let octaves = [
                1.0, 2.0, 4.0, 8.0, 16.0, 31.5, 63.0, 125.0, 250.0, 500.0, 1e3, 2e3, 4e3, 8e3,
                16e3, 31.5e3, 63e3,
            ];
            let mut major: Vec<(f64, String)> = octaves
                .iter()
                .filter(|v| inside(**v, lo, hi))
                .map(|v| (*v, fmt_hz(*v)))
                .collect();
            if major.len() < 3 {
                major = per_decade(&third)
                    .into_iter()
                    .map(|v| (v, fmt_hz(v)))
                    .collect();
            }
            let minor = minor_of(&major, per_decade(&third));
            (major, minor)
        }
        Scale::LogFrequency | Scale::Log | Scale::LogWavelength => {
            let sets: [&[f64]; 3] = [
                &[1.0, 2.0, 5.0],
                &[1.0, 2.0, 3.0, 5.0, 7.0],
                &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
            ];
            let mut vals = per_decade(sets[0]);
            if vals.len() > MAX_LOG_LABELS {
                vals = thinned(per_decade(&[1.0]), MAX_LOG_LABELS);
            }
            for s in &sets[1..] {
                if vals.len() >= 5 {
                    break;
                }
                vals = per_decade(s);
            }
            let fmt = if scale == Scale::LogFrequency {
                fmt_hz
            } else {
                fmt_num
            };
            let major: Vec<(f64, String)> = vals.into_iter().map(|v| (v, fmt(v))).collect();
            let minor = minor_of(
                &major,
                per_decade(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]),
            );
            (major, minor)
        }
    }
}

/// Maps data values of one axis to pixels: `lo` to `start`, `hi` to `end`.
struct AxisMap {
    log: bool,
    lo: f64,
    hi: f64,
    start: f64,
    end: f64,
}

impl AxisMap {
    fn f(&self, v: f64) -> f64 {
        if self.log {
            v.ln()
        } else {
            v
        }
    }
    fn px(&self, v: f64) -> Option<f64> {
        if !v.is_finite() || (self.log && v <= 0.0) {
            return None;
        }
        // in halves, so that a span near the float's range does not overflow
        let t = (0.5 * self.f(v) - 0.5 * self.f(self.lo))
            / (0.5 * self.f(self.hi) - 0.5 * self.f(self.lo));
        // far outside the plot: clamped to a few plot widths, so that clipping stays exact
        let t = t.clamp(-1e6, 1e6);
        t.is_finite()
            .then_some(self.start + t * (self.end - self.start))
    }
}

type Pt = (f64, f64);

/// The part of the segment `p`–`q` inside the rectangle `(x0, y0, x1, y1)` (Liang–Barsky).
fn clip_segment(p: Pt, q: Pt, r: (f64, f64, f64, f64)) -> Option<(Pt, Pt)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (den, num) in [
        (-dx, p.0 - r.0),
        (dx, r.2 - p.0),
        (-dy, p.1 - r.1),
        (dy, r.3 - p.1),
    ] {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some((
        (p.0 + t0 * dx, p.1 + t0 * dy),
        (p.0 + t1 * dx, p.1 + t1 * dy),
    ))
}

/// The pieces of a polyline (gaps at `None`) inside the rectangle.
fn clip_polyline(pts: &[Option<Pt>], r: (f64, f64, f64, f64)) -> Vec<Vec<Pt>> {
    let mut pieces: Vec<Vec<Pt>> = Vec::new();
    let mut open = false;
    for w in pts.windows(2) {
        let (Some(p), Some(q)) = (w[0], w[1]) else {
            open = false;
            continue;
        };
        match clip_segment(p, q, r) {
            Some((a, b)) => {
                match pieces.last_mut() {
                    Some(last) if open && a == p => last.push(b),
                    _ => pieces.push(vec![a, b]),
                }
                open = b == q;
            }
            None => open = false,
        }
    }
    pieces
}

fn ipt(p: Pt) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// A polyline in whole pixels with each run of points in one pixel column reduced to its
/// first, least, largest and last point (in their order): the same picture.
fn thin(pts: &[Pt]) -> Vec<(i32, i32)> {
    let px: Vec<(i32, i32)> = pts.iter().map(|p| ipt(*p)).collect();
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(px.len().min(4096));
    let mut k = 0;
    while k < px.len() {
        let x = px[k].0;
        let mut end = k;
        while end < px.len() && px[end].0 == x {
            end += 1;
        }
        let run = &px[k..end];
        let (lo, hi) = (0..run.len()).fold((0, 0), |(lo, hi), i| {
            (
                if run[i].1 < run[lo].1 { i } else { lo },
                if run[i].1 > run[hi].1 { i } else { hi },
            )
        });
        let mut keep = [0, lo.min(hi), lo.max(hi), run.len() - 1];
        keep.sort_unstable();
        for (j, i) in keep.iter().enumerate() {
            if j == 0 || *i != keep[j - 1] {
                let p = run[*i];
                if out.last() != Some(&p) {
                    out.push(p);
                }
            }
        }
        k = end;
    }
    out
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type DrawResult = std::result::Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn polyline(root: &Area<'_>, pts: &[Pt], style: ShapeStyle) -> DrawResult {
    let v = thin(pts);
    if v.len() > 1 {
        root.draw(&PathElement::new(v, style))?;
    }
    Ok(())
}

fn marker(root: &Area<'_>, shape: usize, p: Pt, c: RGBColor) -> DrawResult {
    let (x, y) = ipt(p);
    let (fill, line) = (c.filled(), c.stroke_width(2));
    let poly = |pts: Vec<(i32, i32)>| Polygon::new(pts, fill);
    match shape % MARKERS {
        0 => root.draw(&Circle::new((x, y), 4, fill)),
        1 => root.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], fill)),
        2 => root.draw(&poly(vec![(x, y - 5), (x + 5, y + 4), (x - 5, y + 4)])),
        3 => root.draw(&poly(vec![(x, y - 5), (x + 5, y), (x, y + 5), (x - 5, y)])),
        4 => root.draw(&Cross::new((x, y), 4, line)),
        5 => root
            .draw(&PathElement::new(vec![(x - 5, y), (x + 5, y)], line))
            .and_then(|_| root.draw(&PathElement::new(vec![(x, y - 5), (x, y + 5)], line))),
        6 => root.draw(&Circle::new((x, y), 4, line)),
        7 => root.draw(&Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], line)),
        _ => root.draw(&poly(vec![(x, y + 5), (x + 5, y - 4), (x - 5, y - 4)])),
    }
}

/// One end of an interval bar at `y` px: a cap for a finite end, an open arrow towards the
/// frame for an infinite one.
#[derive(Clone, Copy, PartialEq)]
enum End {
    Cap,
    Open,
}

/// An interval bar from `lo` to `hi` (pixels, `lo` below `hi`) at `x`.
fn bar(
    root: &Area<'_>,
    x: f64,
    (lo, lo_end): (f64, End),
    (hi, hi_end): (f64, End),
    c: RGBColor,
) -> DrawResult {
    let style = c.stroke_width(2);
    polyline(root, &[(x, lo), (x, hi)], style)?;
    for (y, end, dir) in [(lo, lo_end, 1.0), (hi, hi_end, -1.0)] {
        match end {
            End::Cap => polyline(root, &[(x - 4.0, y), (x + 4.0, y)], style)?,
            // a chevron pointing out of the plot
            End::Open => polyline(
                root,
                &[(x - 4.0, y - 5.0 * dir), (x, y), (x + 4.0, y - 5.0 * dir)],
                style,
            )?,
        }
    }
    Ok(())
}

/// Font size and anchor of a kind of text; `true`: rotated to read upwards.
type TextKind = (f64, HPos, VPos, bool);
const TITLE: TextKind = (20.0, HPos::Center, VPos::Top, false);
const X_LABEL: TextKind = (17.0, HPos::Center, VPos::Top, false);
const Y_LABEL: TextKind = (17.0, HPos::Center, VPos::Top, true);
const X_TICK: TextKind = (15.0, HPos::Center, VPos::Top, false);
const Y_TICK: TextKind = (15.0, HPos::Right, VPos::Center, false);
const LEGEND: TextKind = (16.0, HPos::Left, VPos::Center, false);

/// The width of a character in a sans-serif font, in ems (generous for wide letters).
fn em(c: char) -> f64 {
    match c {
        'W' | 'M' | 'm' | 'w' | '@' | '%' | '—' => 0.95,
        c if c.is_uppercase() => 0.72,
        c if c.is_ascii() => 0.56,
        _ => 0.8,
    }
}

/// The estimated width of `s` at `size` px.
fn text_width(s: &str, size: f64) -> f64 {
    s.chars().map(em).sum::<f64>() * size
}

/// Text as SVG may hold it (no control characters, no U+FFFE/U+FFFF, which XML does not
/// allow), cut to `width_px` at `size` px ending in "…".
fn fitted(s: &str, size: f64, width_px: f64) -> String {
    let ok = |c: &char| !c.is_control() && *c != '\u{FFFE}' && *c != '\u{FFFF}';
    let clean: String = s.chars().filter(ok).collect();
    if text_width(&clean, size) <= width_px {
        return clean;
    }
    let mut out = String::new();
    let mut w = em('…') * size;
    for c in clean.chars() {
        w += em(c) * size;
        if w > width_px {
            break;
        }
        out.push(c);
    }
    out.push('…');
    out
}

fn text(root: &Area<'_>, s: &str, at: Pt, kind: TextKind, width_px: f64) -> DrawResult {
    let (size, h, v, rotate) = kind;
    let s = fitted(s, size, width_px);
    if s.is_empty() {
        return Ok(());
    }
    let mut font = FontDesc::new(FontFamily::Name(FONT), size, FontStyle::Normal);
    if rotate {
        font = font.transform(FontTransform::Rotate270);
    }
    let style = TextStyle::from(font).color(&BLACK).pos(Pos::new(h, v));
    root.draw(&Text::new(s, ipt(at), style))
}

/// The layout and the axis maps of a chart.
struct Frame {
    width: u32,
    height: u32,
    /// The plot area, px.
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    xm: AxisMap,
    ym: AxisMap,
    x_ticks: Ticks,
    y_ticks: Ticks,
    /// The legend's rows (0: no legend) and the width of its names, px.
    legend_rows: usize,
    legend_text_px: f64,
}

/// A range the caller gave: two finite increasing numbers, positive on a log axis.
fn checked_range(name: &str, r: (f64, f64), log: bool) -> Result<(f64, f64)> {
    let bad = |value: f64, reason: &str| Error::InvalidParameter {
        name: name.into(),
        value,
        reason: reason.into(),
    };
    if !r.0.is_finite() {
        return Err(bad(r.0, "its low end must be finite"));
    }
    if !(r.1.is_finite() && r.1 > r.0) {
        return Err(bad(
            r.1,
            "its high end must be finite and above its low end",
        ));
    }
    if log && r.0 <= 0.0 {
        return Err(bad(
            r.0,
            "its low end must be positive on a logarithmic axis",
        ));
    }
    Ok(r)
}

/// A range around the data `a..b` (infinite when there is none): a little wider than the
/// data, never empty, finite.
fn data_range(a: f64, b: f64, log: bool, pad: bool) -> (f64, f64) {
    if !(a.is_finite() && b.is_finite()) {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        if a >= b {
            return ((a / 2.0).max(f64::MIN_POSITIVE), (a * 2.0).min(f64::MAX));
        }
        let k = 2f64.powf(1.0 / 6.0);
        return ((a / k).max(f64::MIN_POSITIVE), (b * k).min(f64::MAX));
    }
    let d = if a < b {
        if pad {
            0.05 * (0.5 * b - 0.5 * a) * 2.0
        } else {
            0.0
        }
    } else {
        a.abs().max(1.0) * 1e-3
    };
    let (lo, hi) = ((a - d).max(f64::MIN), (b + d).min(f64::MAX));
    if lo < hi {
        (lo, hi)
    } else {
        (lo, lo + lo.abs().max(1.0) * 1e-3)
    }
}

/// The x and y ranges of a chart, checked.
fn ranges(chart: &Chart) -> Result<((f64, f64), (f64, f64))> {
    let (axes, series) = (&chart.axes, &chart.series);
    let log_x = axes.x_scale != Scale::Linear;
    let has_markers = series.iter().any(|s| s.draw != Draw::Line);
    let x = match axes.x_range {
        Some(r) => checked_range("x_range", r, log_x)?,
        None => {
            let (a, b) = finite_range(series, true, log_x);
            data_range(a, b, log_x, has_markers)
        }
    };
    let y = match axes.y_range {
        Some(r) => checked_range("y_range", r, false)?,
        None => {
            let (a, b) = finite_range(series, false, false);
            data_range(a, b, false, true)
        }
    };
    if let Some(step) = axes.y_step {
        let count = (0.5 * y.1 - 0.5 * y.0) / step * 2.0;
        if !(step.is_finite() && step > 0.0 && count <= MAX_TICKS) {
            return Err(Error::InvalidParameter {
                name: "y_step".into(),
                value: step,
                reason: format!(
                    "must be positive and give at most {MAX_TICKS} ticks over the y range"
                ),
            });
        }
    }
    Ok((x, y))
}

impl Frame {
    fn of(chart: &Chart) -> Result<Self> {
        let (axes, series) = (&chart.axes, &chart.series);
        let ((x0, x1), (y0, y1)) = ranges(chart)?;
        let legend = series.len() > 1 || series.first().is_some_and(|s| s.draw != Draw::Line);
        let legend_rows = if legend {
            series.len().min(LEGEND_ROWS)
        } else {
            0
        };
        let height = 600.max((50.0 + ROW * legend_rows as f64 + 20.0).ceil() as u32);
        let legend_text_px = series
            .iter()
            .take(legend_rows)
            .map(|s| text_width(&s.name, LEGEND.0))
            .chain(
                (series.len() > legend_rows && legend)
                    .then(|| text_width(&format!("… and {} more series", series.len()), LEGEND.0)),
            )
            .fold(0.0, f64::max)
            .min(LEGEND_TEXT_PX);
        let legend_width = if legend {
            (SAMPLE + 36.0 + legend_text_px).ceil() as u32
        } else {
            0
        };
        let x_ticks = ticks(axes.x_scale, x0, x1, None);
        let y_ticks = ticks(Scale::Linear, y0, y1, axes.y_step);
        // room for the longest y label left of the plot
        let widest = y_ticks
            .0
            .iter()
            .map(|t| text_width(&t.1, Y_TICK.0))
            .fold(0.0, f64::max);
        let left = (widest + 44.0).clamp(95.0, 300.0);
        let (right, top, bottom) = (f64::from(PLOT_WIDTH) - 25.0, 50.0, f64::from(height) - 70.0);
        let reversed = axes.x_scale == Scale::LogWavelength;
        Ok(Self {
            width: PLOT_WIDTH + legend_width,
            height,
            left,
            right,
            top,
            bottom,
            xm: AxisMap {
                log: axes.x_scale != Scale::Linear,
                lo: x0,
                hi: x1,
                start: if reversed { right } else { left },
                end: if reversed { left } else { right },
            },
            ym: AxisMap {
                log: false,
                lo: y0,
                hi: y1,
                start: bottom,
                end: top,
            },
            x_ticks,
            y_ticks,
            legend_rows,
            legend_text_px,
        })
    }
}

fn draw(root: &Area<'_>, chart: &Chart, fr: &Frame) -> DrawResult {
    root.fill(&WHITE)?;
    let (left, right, top, bottom) = (fr.left, fr.right, fr.top, fr.bottom);
    let grid_minor = RGBColor(236, 236, 236).stroke_width(1);
    let grid_major = RGBColor(200, 200, 200).stroke_width(1);
    let in_x = |x: &f64| (left - 0.5..=right + 0.5).contains(x);
    for x in fr
        .x_ticks
        .1
        .iter()
        .filter_map(|v| fr.xm.px(*v))
        .filter(in_x)
    {
        polyline(root, &[(x, top), (x, bottom)], grid_minor)?;
    }
    for x in fr
        .x_ticks
        .0
        .iter()
        .filter_map(|t| fr.xm.px(t.0))
        .filter(in_x)
    {
        polyline(root, &[(x, top), (x, bottom)], grid_major)?;
    }
    for y in fr.y_ticks.0.iter().filter_map(|t| fr.ym.px(t.0)) {
        polyline(root, &[(left, y), (right, y)], grid_major)?;
    }
    for (i, s) in chart.series.iter().enumerate() {
        draw_series(root, fr, i, s)?;
    }
    draw_axes(root, chart, fr)?;
    if fr.legend_rows > 0 {
        draw_legend(root, chart, fr)?;
    }
    root.present()
}

/// The frame, the ticks with their labels, the title and the axis labels.
fn draw_axes(root: &Area<'_>, chart: &Chart, fr: &Frame) -> DrawResult {
    let (left, right, top, bottom) = (fr.left, fr.right, fr.top, fr.bottom);
    let in_x = |x: &f64| (left - 0.5..=right + 0.5).contains(x);
    let frame = BLACK.stroke_width(1);
    let corners = [
        (left, top),
        (right, top),
        (right, bottom),
        (left, bottom),
        (left, top),
    ];
    polyline(root, &corners, frame)?;
    let n = fr.x_ticks.0.len().max(1) as f64;
    for (v, label) in &fr.x_ticks.0 {
        if let Some(x) = fr.xm.px(*v).filter(in_x) {
            polyline(root, &[(x, bottom), (x, bottom + 5.0)], frame)?;
            let room = ((right - left) / n).max(40.0);
            text(root, label, (x, bottom + 8.0), X_TICK, room)?;
        }
    }
    for (v, label) in &fr.y_ticks.0 {
        if let Some(y) = fr.ym.px(*v) {
            polyline(root, &[(left - 5.0, y), (left, y)], frame)?;
            text(root, label, (left - 8.0, y), Y_TICK, left - 36.0)?;
        }
    }
    let (mid_x, mid_y) = (0.5 * (left + right), 0.5 * (top + bottom));
    let width = f64::from(fr.width);
    text(
        root,
        &chart.axes.title,
        (0.5 * width, 14.0),
        TITLE,
        width - 20.0,
    )?;
    text(
        root,
        &chart.axes.x_label,
        (mid_x, bottom + 32.0),
        X_LABEL,
        right - left,
    )?;
    text(
        root,
        &chart.axes.y_label,
        (16.0, mid_y),
        Y_LABEL,
        bottom - top,
    )
}

/// The style of series `i`'s lines: its colour, dashed through a stand-in colour.
fn line_style(i: usize) -> ShapeStyle {
    let (pi, di) = (i % PALETTE.len(), i % DASHES.len());
    let c = if di == 0 {
        PALETTE[pi]
    } else {
        dash_colour(pi, di)
    };
    c.stroke_width(2)
}

fn draw_series(root: &Area<'_>, fr: &Frame, i: usize, s: &Series) -> DrawResult {
    let c = PALETTE[i % PALETTE.len()];
    let rect = (fr.left, fr.top, fr.right, fr.bottom);
    let inside = |p: &Pt| p.0 >= fr.left && p.0 <= fr.right && p.1 >= fr.top && p.1 <= fr.bottom;
    let px: Vec<Option<Pt>> = s
        .points
        .iter()
        .map(|p| Some((fr.xm.px(p.0)?, fr.ym.px(p.1)?)))
        .collect();
    if matches!(s.draw, Draw::Line | Draw::LineMarkers) {
        for piece in clip_polyline(&px, rect) {
            polyline(root, &piece, line_style(i))?;
        }
    }
    // a marker or bar drawn again on the same pixels changes nothing: each is drawn once
    if s.draw == Draw::Intervals {
        let mut drawn = std::collections::HashSet::new();
        for p in &s.points {
            interval(root, fr, p, c, &mut drawn)?;
        }
    }
    if s.draw != Draw::Line {
        let mut drawn = std::collections::HashSet::new();
        for p in px.iter().flatten().filter(|p| inside(p)) {
            if drawn.insert(ipt(*p)) {
                marker(root, i, *p, c)?;
            }
        }
    }
    Ok(())
}

/// The pixels of an interval bar: its column and its two ends, with their kinds.
type BarKey = (i32, i32, i32, bool, bool);

/// The bar of one interval `(x, level, low, high)`: infinite ends open to the frame, nothing
/// for a NaN end or an interval wholly outside the y range.
fn interval(
    root: &Area<'_>,
    fr: &Frame,
    p: &(f64, f64, f64, f64),
    c: RGBColor,
    drawn: &mut std::collections::HashSet<BarKey>,
) -> DrawResult {
    let (lo, hi) = (p.2.min(p.3), p.2.max(p.3));
    let Some(x) = fr.xm.px(p.0).filter(|x| (fr.left..=fr.right).contains(x)) else {
        return Ok(());
    };
    if p.2.is_nan() || p.3.is_nan() || lo > fr.ym.hi || hi < fr.ym.lo {
        return Ok(());
    }
    // an end inside the y range gets a cap; one beyond it, or infinite, runs open to the frame
    let end = |v: f64, frame_px: f64| -> (f64, End) {
        match fr.ym.px(v) {
            Some(y) if (fr.ym.lo..=fr.ym.hi).contains(&v) => (y, End::Cap),
            _ => (frame_px, End::Open),
        }
    };
    let (low, high) = (end(lo, fr.bottom), end(hi, fr.top));
    let key = (
        x.round() as i32,
        low.0.round() as i32,
        high.0.round() as i32,
        low.1 == End::Cap,
        high.1 == End::Cap,
    );
    if !drawn.insert(key) {
        return Ok(());
    }
    bar(root, x, low, high, c)
}

fn draw_legend(root: &Area<'_>, chart: &Chart, fr: &Frame) -> DrawResult {
    let (lx, ly) = (f64::from(PLOT_WIDTH), fr.top);
    let rows = fr.legend_rows;
    let box_bottom = ly + ROW * rows as f64 + 6.0;
    let box_right = f64::from(fr.width) - 8.0;
    polyline(
        root,
        &[
            (lx - 10.0, ly - 6.0),
            (box_right, ly - 6.0),
            (box_right, box_bottom),
            (lx - 10.0, box_bottom),
            (lx - 10.0, ly - 6.0),
        ],
        RGBColor(160, 160, 160).stroke_width(1),
    )?;
    let room = fr.legend_text_px + 4.0;
    for (i, s) in chart.series.iter().enumerate().take(rows) {
        let y = ly + ROW * (i as f64 + 0.5);
        let at = (lx + SAMPLE + 8.0, y);
        if i + 1 == rows && chart.series.len() > rows {
            let more = format!("… and {} more series", chart.series.len() - i);
            text(root, &more, at, LEGEND, room)?;
            break;
        }
        let c = PALETTE[i % PALETTE.len()];
        let mid = lx + 0.5 * SAMPLE;
        match s.draw {
            Draw::Line | Draw::LineMarkers => {
                polyline(root, &[(lx, y), (lx + SAMPLE, y)], line_style(i))?;
            }
            Draw::Intervals => bar(root, mid, (y + 8.0, End::Cap), (y - 8.0, End::Cap), c)?,
            Draw::Markers => {}
        }
        if s.draw != Draw::Line {
            marker(root, i, (mid, y), c)?;
        }
        text(root, &s.name, at, LEGEND, room)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hostile_ranges_are_errors_and_hostile_data_draws() {
        let s = Series::line("a", [(1.0, 2.0), (3.0, 4.0)]);
        for (lo, hi) in [
            (f64::NAN, 1.0),
            (1.0, 1.0),
            (2.0, 1.0),
            (0.0, f64::INFINITY),
        ] {
            let c = Chart::new(Axes::new("t", "x", "y").x_range(lo, hi)).with(s.clone());
            assert!(
                matches!(c.to_svg(), Err(Error::InvalidParameter { ref name, .. }) if name == "x_range")
            );
        }
        let log = Chart::new(
            Axes::new("t", "x", "y")
                .x_scale(Scale::Log)
                .x_range(0.0, 1.0),
        );
        assert!(log.to_svg().is_err());
        for step in [0.0, -1.0, f64::NAN, 1e-9] {
            let c = Chart::new(Axes::new("t", "x", "y").y_step(step)).with(s.clone());
            assert!(c.to_svg().is_err(), "{step}");
        }
        // extreme, empty, single and non-finite data, names with markup and control characters
        let data: [Vec<(f64, f64)>; 5] = [
            vec![(-f64::MAX, f64::MAX), (f64::MAX, -f64::MAX)],
            vec![],
            vec![(f64::MAX, f64::MAX)],
            vec![(f64::NAN, f64::INFINITY), (1.0, f64::NEG_INFINITY)],
            vec![
                (1.0, 1e300),
                (1.0 + 1e-15, 1e300 * (1.0 + 1e-15)),
                (5e-324, -5e-324),
            ],
        ];
        for scale in [
            Scale::Linear,
            Scale::LogFrequency,
            Scale::LogWavelength,
            Scale::Log,
        ] {
            for d in &data {
                let c = Chart::new(Axes::new("<&\u{0}>", "x", "y").x_scale(scale))
                    .with(Series::line_markers("a\u{7}<b>", d.clone()))
                    .with(Series::intervals(
                        "i",
                        d.iter().map(|p| (p.0, p.1, -p.1, p.1)),
                    ));
                let svg = c.to_svg().unwrap();
                assert!(
                    svg.contains("&lt;b&gt;") && !svg.contains('\u{7}') && !svg.contains('\u{0}')
                );
            }
        }
    }

    #[test]
    fn frequency_ticks_are_octave_centres_and_labels_short() {
        let (major, minor) = ticks(Scale::LogFrequency, 20.0, 10_000.0, None);
        let labels: Vec<&str> = major.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(
            labels,
            ["31.5", "63", "125", "250", "500", "1k", "2k", "4k", "8k"]
        );
        assert!(minor.iter().any(|v| (*v - 1250.0).abs() < 1e-6));
        assert_eq!(fmt_num(2.5e-7), "2.5e-7");
        assert_eq!(fmt_num(0.125), "0.125");
        assert_eq!(fmt_hz(31_500.0), "31.5k");
    }

    /// The outside review's findings, each a regression test.
    #[test]
    fn documents_stay_small_and_valid_and_labels_exact() {
        // a dashed zig-zag of 10⁵ points: one element, a dash array, a bounded document
        let zig = |i: usize| (i as f64, if i.is_multiple_of(2) { 1.0 } else { -1.0 });
        let c = Chart::new(Axes::new("t", "x", "y"))
            .with(Series::line("a", [(0.0, 0.0), (1.0, 0.0)]))
            .with(Series::line("dashed", (0..100_000).map(zig)));
        let svg = c.to_svg().unwrap();
        assert!(svg.contains("stroke-dasharray=\"9 5\""));
        assert!(!svg.contains("stroke=\"#01"), "a stand-in colour is left");
        assert!(svg.len() < 200_000, "{} bytes", svg.len());
        // characters XML refuses are left out
        let svg = Chart::new(Axes::new("a\u{FFFE}b\u{FFFF}", "x", "y"))
            .with(Series::line("s", [(1.0, 1.0), (10.0, 2.0)]))
            .to_svg()
            .unwrap();
        assert!(!svg.contains('\u{FFFE}') && !svg.contains('\u{FFFF}') && svg.contains("ab"));
        // tick labels that read apart and true, however narrow the range
        for (lo, hi, step) in [
            (1e7, 1e7 + 10.0, None),
            (1e6 + 1e-4, 1e6 + 2e-4, None),
            (1e15, 1e15 + 100.0, Some(10.0)),
            (-1.234567e-100, -1.234566e-100, None),
            (0.0, 1.0, None),
        ] {
            let t = linear_ticks(lo, hi, step);
            let spacing = t[1].0 - t[0].0;
            for w in t.windows(2) {
                assert_ne!(w[0].1, w[1].1, "{lo} .. {hi}");
            }
            for (v, l) in &t {
                let x: f64 = l.parse().unwrap();
                assert!((x - v).abs() <= 1e-3 * spacing, "{l} for {v}");
            }
        }
        assert_eq!(
            linear_ticks(0.0, 1.0, None)
                .iter()
                .map(|t| t.1.as_str())
                .collect::<Vec<_>>(),
            ["0", "0.2", "0.4", "0.6", "0.8", "1"]
        );
        // log ticks inside the plot over 10 decades; wide frequency axes labelled to their end
        let axes = Axes::new("t", "x", "y")
            .x_scale(Scale::Log)
            .x_range(1e-3, 1e7);
        let f = Frame::of(&Chart::new(axes)).unwrap();
        for (v, _) in &f.x_ticks.0 {
            let x = f.xm.px(*v).unwrap();
            assert!(x >= f.left - 0.5 && x <= f.right + 0.5, "{v} at {x}");
        }
        let (major, _) = ticks(Scale::LogFrequency, 10.0, 1e6, None);
        assert!(major.last().unwrap().0 >= 1e5, "{major:?}");
        for (lo, hi) in [(1e-300, 1e300), (1.0, 1e30)] {
            for scale in [Scale::Log, Scale::LogFrequency] {
                assert!(ticks(scale, lo, hi, None).0.len() <= MAX_LOG_LABELS);
            }
        }
        // the legend and the canvas stay bounded; text fits its room
        let many = (0..1000).fold(Chart::new(Axes::new("t", "x", "y")), |c, k| {
            c.with(Series::line(
                format!("s{k}"),
                [(0.0, k as f64), (1.0, k as f64)],
            ))
        });
        let f = Frame::of(&many).unwrap();
        assert_eq!(f.legend_rows, LEGEND_ROWS);
        assert!(f.height <= 800);
        assert!(many.to_svg().unwrap().contains("… and 971 more series"));
        let wide = "W".repeat(200);
        assert!(text_width(&fitted(&wide, 20.0, 800.0), 20.0) <= 800.0);
        // a one-series interval chart has its legend
        let iv = Chart::new(Axes::new("t", "x", "y"))
            .with(Series::intervals("90 % interval", [(1.0, 0.5, 0.0, 1.0)]));
        assert!(iv.to_svg().unwrap().contains("90 % interval"));
    }

    #[test]
    fn intervals_without_a_finite_end_are_drawn_open_and_outside_ones_not() {
        let polylines = |p: (f64, f64, f64, f64)| {
            Chart::new(Axes::new("t", "x", "y").y_range(0.0, 1.0))
                .with(Series::intervals("i", [p]))
                .to_svg()
                .unwrap()
                .matches("<polyline")
                .count()
        };
        let none = polylines((0.5, f64::NAN, f64::NAN, f64::NAN));
        // bar and two caps / a chevron: three elements more than nothing
        assert_eq!(polylines((0.5, 0.5, 0.2, 0.8)), none + 3);
        assert_eq!(polylines((0.5, 0.5, f64::NEG_INFINITY, 0.8)), none + 3);
        assert_eq!(
            polylines((0.5, 0.5, 4.0, 6.0)),
            none,
            "wholly above the range"
        );
        assert_eq!(
            polylines((0.5, 0.5, -6.0, -4.0)),
            none,
            "wholly below the range"
        );
    }
}
