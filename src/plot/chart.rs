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
    /// distinct styles and, for more than one series, a legend to the right of the plot area
    /// (the canvas widens to hold it). Points outside the ranges are clipped.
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
        Ok(svg)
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
const DASHES: [&[f64]; 4] = [&[], &[9.0, 5.0], &[2.0, 3.5], &[10.0, 4.0, 2.0, 4.0]];
const MARKERS: usize = 9;
const FONT: &str = "sans-serif";
/// The longest text drawn, characters (longer names and labels end in "…").
const MAX_TEXT: usize = 120;
/// The most ticks an axis gets.
const MAX_TICKS: f64 = 200.0;
const PLOT_WIDTH: u32 = 860;
/// Legend line length and row height, px.
const SAMPLE: f64 = 44.0;
const ROW: f64 = 22.0;

/// The finite range of the x (`pick` 0) or y values (with their intervals), positive only on a
/// log axis.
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

/// `v` with as few decimals as it needs, integers without a decimal point; very small or large
/// values as `2e-7`.
pub(super) fn fmt_num(v: f64) -> String {
    if v.abs() < 1e-300 {
        return "0".into();
    }
    if v.abs() < 1e-4 || v.abs() >= 1e7 {
        let s = format!("{v:.6e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        return format!("{m}e{e}");
    }
    for d in 0..=8 {
        let p = 10f64.powi(d);
        if ((v * p).round() / p - v).abs() <= 1e-9 * v.abs() {
            return format!("{v:.*}", d as usize);
        }
    }
    format!("{v}")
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

fn inside(v: f64, lo: f64, hi: f64) -> bool {
    let tol = 1e-9 * (hi - lo).abs().max(hi.abs());
    v >= lo - tol && v <= hi + tol
}

type Ticks = (Vec<(f64, String)>, Vec<f64>);

/// Labelled ticks and unlabelled (minor) grid positions of an axis over `lo..hi`; a log axis
/// too short for three of its labels gets linear ones.
fn ticks(scale: Scale, lo: f64, hi: f64, step: Option<f64>) -> Ticks {
    let (major, minor) = scale_ticks(scale, lo, hi, step);
    if scale == Scale::Linear || major.len() >= 3 {
        return (major, minor);
    }
    let fmt = if scale == Scale::LogFrequency {
        fmt_hz
    } else {
        fmt_num
    };
    let (linear, _) = scale_ticks(Scale::Linear, lo, hi, None);
    (
        linear.into_iter().map(|(v, _)| (v, fmt(v))).collect(),
        Vec::new(),
    )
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
    if !(a.is_finite() && b.is_finite() && a.abs() < 1e15 && b.abs() < 1e15 && b - a <= MAX_TICKS) {
        return vec![(lo, fmt_num(lo)), (hi, fmt_num(hi))];
    }
    (a as i64..=b as i64)
        .map(|k| {
            let v = k as f64 * step;
            (v, if k == 0 { "0".into() } else { fmt_num(v) })
        })
        .collect()
}

fn scale_ticks(scale: Scale, lo: f64, hi: f64, step: Option<f64>) -> Ticks {
    // (a log axis is positive; `as` saturates, and the decades are bounded by the float's range)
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
        all.into_iter()
            .filter(|v| major.iter().all(|(m, _)| (v / m - 1.0).abs() > 1e-6))
            .collect()
    };
    match scale {
        Scale::Linear => (linear_ticks(lo, hi, step), Vec::new()),
        Scale::LogFrequency => {
            let third = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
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
            if major.len() > 24 {
                major = per_decade(&[1.0])
                    .into_iter()
                    .map(|v| (v, fmt_hz(v)))
                    .collect();
            }
            let minor = if major.len() > 24 {
                Vec::new()
            } else {
                minor_of(&major, per_decade(&third))
            };
            (major, minor)
        }
        Scale::Log | Scale::LogWavelength => {
            let sets: [&[f64]; 3] = [
                &[1.0, 2.0, 5.0],
                &[1.0, 2.0, 3.0, 5.0, 7.0],
                &[1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
            ];
            let mut vals = per_decade(sets[0]);
            if vals.len() > 12 {
                vals = per_decade(&[1.0]);
            }
            for s in &sets[1..] {
                if vals.len() >= 5 {
                    break;
                }
                vals = per_decade(s);
            }
            let major: Vec<(f64, String)> = vals.into_iter().map(|v| (v, fmt_num(v))).collect();
            let minor = if major.len() > 24 {
                Vec::new()
            } else {
                minor_of(
                    &major,
                    per_decade(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]),
                )
            };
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

/// Cuts a polyline into the "on" parts of a dash pattern (pixels; empty: solid).
fn dash(line: &[Pt], pattern: &[f64]) -> Vec<Vec<Pt>> {
    if pattern.is_empty() || line.len() < 2 {
        return vec![line.to_vec()];
    }
    let mut out = Vec::new();
    let (mut k, mut left) = (0usize, pattern[0]);
    let mut cur = vec![line[0]];
    for w in line.windows(2) {
        let (p, q) = (w[0], w[1]);
        let len = ((q.0 - p.0).powi(2) + (q.1 - p.1).powi(2)).sqrt();
        let mut pos = 0.0;
        while len - pos > 1e-9 {
            let take = left.min(len - pos);
            pos += take;
            left -= take;
            let t = pos / len;
            let at = (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
            let on = k % 2 == 0;
            if on {
                cur.push(at);
            }
            if left <= 1e-9 {
                if on {
                    out.push(std::mem::take(&mut cur));
                } else {
                    cur = vec![at];
                }
                k = (k + 1) % pattern.len();
                left = pattern[k];
            }
        }
    }
    if k % 2 == 0 && cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn ipt(p: Pt) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type DrawResult = std::result::Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn polyline(root: &Area<'_>, pts: &[Pt], style: ShapeStyle) -> DrawResult {
    if pts.len() > 1 {
        let v: Vec<(i32, i32)> = pts.iter().map(|p| ipt(*p)).collect();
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

/// An interval bar from `lo` to `hi` (pixels) at `x`, with caps.
fn bar(root: &Area<'_>, x: f64, lo: f64, hi: f64, c: RGBColor) -> DrawResult {
    let style = c.stroke_width(2);
    polyline(root, &[(x, lo), (x, hi)], style)?;
    for y in [lo, hi] {
        polyline(root, &[(x - 4.0, y), (x + 4.0, y)], style)?;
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

/// Text without control characters (not allowed in SVG) and at most [`MAX_TEXT`] characters.
fn clean(s: &str) -> String {
    let mut out: String = s
        .chars()
        .filter(|c| !c.is_control())
        .take(MAX_TEXT + 1)
        .collect();
    if out.chars().count() > MAX_TEXT {
        out = out.chars().take(MAX_TEXT - 1).collect();
        out.push('…');
    }
    out
}

fn text(root: &Area<'_>, s: &str, at: Pt, (size, h, v, rotate): TextKind) -> DrawResult {
    let s = clean(s);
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

impl Frame {
    fn of(chart: &Chart) -> Result<Self> {
        let (axes, series) = (&chart.axes, &chart.series);
        let legend = series.len() > 1;
        let rows = series.len().min(100_000) as f64;
        let height = 600.max((50.0 + ROW * rows + 20.0).ceil() as u32);
        let chars = series
            .iter()
            .map(|s| clean(&s.name).chars().count())
            .max()
            .unwrap_or(0);
        let legend_width = if legend {
            (SAMPLE + 36.0 + 7.4 * chars as f64).ceil() as u32
        } else {
            0
        };
        let (left, right, top, bottom) = (
            95.0,
            f64::from(PLOT_WIDTH) - 25.0,
            50.0,
            f64::from(height) - 70.0,
        );
        let log_x = axes.x_scale != Scale::Linear;
        let has_markers = series.iter().any(|s| s.draw != Draw::Line);
        let (x0, x1) = match axes.x_range {
            Some(r) => checked_range("x_range", r, log_x)?,
            None => {
                let (a, b) = finite_range(series, true, log_x);
                data_range(a, b, log_x, has_markers)
            }
        };
        let (y0, y1) = match axes.y_range {
            Some(r) => checked_range("y_range", r, false)?,
            None => {
                let (a, b) = finite_range(series, false, false);
                data_range(a, b, false, true)
            }
        };
        if let Some(step) = axes.y_step {
            let count = (0.5 * y1 - 0.5 * y0) / step * 2.0;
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
        let reversed = axes.x_scale == Scale::LogWavelength;
        Ok(Self {
            width: PLOT_WIDTH + legend_width,
            height,
            left,
            right,
            top,
            bottom,
            xm: AxisMap {
                log: log_x,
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
            x_ticks: ticks(axes.x_scale, x0, x1, None),
            y_ticks: ticks(Scale::Linear, y0, y1, axes.y_step),
        })
    }
}

fn draw(root: &Area<'_>, chart: &Chart, fr: &Frame) -> DrawResult {
    root.fill(&WHITE)?;
    let (left, right, top, bottom) = (fr.left, fr.right, fr.top, fr.bottom);
    let grid_minor = RGBColor(236, 236, 236).stroke_width(1);
    let grid_major = RGBColor(200, 200, 200).stroke_width(1);
    for x in fr.x_ticks.1.iter().filter_map(|v| fr.xm.px(*v)) {
        polyline(root, &[(x, top), (x, bottom)], grid_minor)?;
    }
    for x in fr.x_ticks.0.iter().filter_map(|t| fr.xm.px(t.0)) {
        polyline(root, &[(x, top), (x, bottom)], grid_major)?;
    }
    for y in fr.y_ticks.0.iter().filter_map(|t| fr.ym.px(t.0)) {
        polyline(root, &[(left, y), (right, y)], grid_major)?;
    }
    for (i, s) in chart.series.iter().enumerate() {
        draw_series(root, fr, i, s)?;
    }
    let frame = BLACK.stroke_width(1);
    let corners = [
        (left, top),
        (right, top),
        (right, bottom),
        (left, bottom),
        (left, top),
    ];
    polyline(root, &corners, frame)?;
    for (v, label) in &fr.x_ticks.0 {
        if let Some(x) = fr.xm.px(*v) {
            polyline(root, &[(x, bottom), (x, bottom + 5.0)], frame)?;
            text(root, label, (x, bottom + 8.0), X_TICK)?;
        }
    }
    for (v, label) in &fr.y_ticks.0 {
        if let Some(y) = fr.ym.px(*v) {
            polyline(root, &[(left - 5.0, y), (left, y)], frame)?;
            text(root, label, (left - 8.0, y), Y_TICK)?;
        }
    }
    let (mid_x, mid_y) = (0.5 * (left + right), 0.5 * (top + bottom));
    text(root, &chart.axes.title, (mid_x, 14.0), TITLE)?;
    text(root, &chart.axes.x_label, (mid_x, bottom + 32.0), X_LABEL)?;
    text(root, &chart.axes.y_label, (16.0, mid_y), Y_LABEL)?;
    if chart.series.len() > 1 {
        draw_legend(root, chart, fr)?;
    }
    root.present()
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
            for d in dash(&piece, DASHES[i % DASHES.len()]) {
                polyline(root, &d, c.stroke_width(2))?;
            }
        }
    }
    if s.draw == Draw::Intervals {
        for p in &s.points {
            let (Some(x), Some(lo), Some(hi)) = (fr.xm.px(p.0), fr.ym.px(p.2), fr.ym.px(p.3))
            else {
                continue;
            };
            if x >= fr.left && x <= fr.right {
                let (lo, hi) = (lo.clamp(fr.top, fr.bottom), hi.clamp(fr.top, fr.bottom));
                bar(root, x, lo, hi, c)?;
            }
        }
    }
    if s.draw != Draw::Line {
        for p in px.iter().flatten().filter(|p| inside(p)) {
            marker(root, i, *p, c)?;
        }
    }
    Ok(())
}

fn draw_legend(root: &Area<'_>, chart: &Chart, fr: &Frame) -> DrawResult {
    let (lx, ly) = (f64::from(PLOT_WIDTH), fr.top);
    let box_bottom = ly + ROW * chart.series.len() as f64 + 6.0;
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
    for (i, s) in chart.series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        let y = ly + ROW * (i as f64 + 0.5);
        if y > f64::from(fr.height) {
            break;
        }
        let mid = lx + 0.5 * SAMPLE;
        match s.draw {
            Draw::Line | Draw::LineMarkers => {
                for d in dash(&[(lx, y), (lx + SAMPLE, y)], DASHES[i % DASHES.len()]) {
                    polyline(root, &d, c.stroke_width(2))?;
                }
            }
            Draw::Intervals => bar(root, mid, y - 8.0, y + 8.0, c)?,
            Draw::Markers => {}
        }
        if s.draw != Draw::Line {
            marker(root, i, (mid, y), c)?;
        }
        text(root, &s.name, (lx + SAMPLE + 8.0, y), LEGEND)?;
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
}
