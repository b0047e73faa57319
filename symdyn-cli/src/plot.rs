//! Plots of signals over time, as PNG or SVG (chosen by the file's extension), drawn with plotters.
//!
//! [`draw`] is `symdyn ident --plot`: one column per data set (estimation, then validation); in each the upper panel
//! holds the measured and the simulated output, the lower one the input. [`draw_charts`] is the general form: a grid
//! of charts, each with any number of labelled lines (`symdyn converge --plot`). Long records are reduced to a min/max envelope per horizontal pixel
//! pair, so an SVG of 25,000 samples stays small while peaks stay visible.

use std::path::Path;

use anyhow::{Result, anyhow, bail};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Width of one data-set column and height of the whole figure, in pixels.
const COLUMN_WIDTH: u32 = 1000;
/// Figure height in pixels.
const HEIGHT: u32 = 800;
/// At most this many points per drawn line (an envelope of min/max pairs).
const MAX_POINTS: usize = 2000;

/// One data set to draw.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// What the data set is, e.g. `estimation data: run1.csv (fit 93.1 %)`.
    pub title: String,
    /// Time of each sample (s).
    pub time: &'a [f64],
    /// The measured output.
    pub measured: &'a [f64],
    /// The model's simulated output.
    pub simulated: &'a [f64],
    /// The input.
    pub input: &'a [f64],
    /// Axis label of the output, e.g. `output y`.
    pub output_label: String,
    /// Axis label of the input.
    pub input_label: String,
}

/// The image formats, by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    /// Portable Network Graphics.
    Png,
    /// Scalable Vector Graphics.
    Svg,
}

/// Checks that `path` ends in `.png` or `.svg` (before any work is done, so a typing error costs nothing).
pub fn check_path(path: &Path) -> Result<()> {
    format_of(path).map(|_| ())
}

fn format_of(path: &Path) -> Result<Format> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => bail!("--plot {}: the file name must end in .png or .svg (that chooses the format)", path.display()),
    }
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Line<'a> {
    /// Legend entry.
    pub label: String,
    /// Time of each value (s).
    pub time: &'a [f64],
    /// The values.
    pub values: Vec<f64>,
}

/// One chart of a grid: lines over time.
#[derive(Debug, Clone)]
pub struct Chart<'a> {
    /// Caption.
    pub title: String,
    /// Axis label of the values.
    pub y_label: String,
    /// The lines, drawn in a fixed sequence of colours.
    pub lines: Vec<Line<'a>>,
    /// The value axis; `None`: the range of the values. Values outside a given range are drawn clipped.
    pub y_range: Option<std::ops::Range<f64>>,
}

/// Colours of the lines of a chart, in order.
const PALETTE: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

/// Draws `charts` in a grid of `columns` columns under `title` into `path` (PNG or SVG by the extension).
pub fn draw_charts(path: &Path, title: &str, charts: &[Chart<'_>], columns: usize) -> Result<()> {
    let columns = columns.clamp(1, charts.len().max(1));
    let rows = charts.len().div_ceil(columns).max(1);
    let size = (640 * columns as u32, 60 + 340 * rows as u32);
    let failed = |e: String| anyhow!("--plot {}: cannot draw: {e}", path.display());
    let format = format_of(path)?;
    // Drawn into a temporary file beside `path`, renamed over it when complete.
    crate::output::write_atomic_with(path, |temporary| {
        match format {
            Format::Png => {
                let root = BitMapBackend::new(temporary, size).into_drawing_area();
                draw_charts_on(&root, title, charts, (rows, columns)).map_err(failed)?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
            Format::Svg => {
                let root = SVGBackend::new(temporary, size).into_drawing_area();
                draw_charts_on(&root, title, charts, (rows, columns)).map_err(failed)?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
        }
        Ok(())
    })
}

/// [`draw_charts`] on any backend.
fn draw_charts_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    charts: &[Chart<'_>],
    grid: (usize, usize),
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let text = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(text)?;
    let body = root.titled(title, ("sans-serif", 24)).map_err(text)?;
    let cells = body.split_evenly(grid);
    for (chart, cell) in charts.iter().zip(&cells) {
        let time: Vec<&[f64]> = chart.lines.iter().map(|l| l.time).collect();
        let values: Vec<&[f64]> = chart.lines.iter().map(|l| l.values.as_slice()).collect();
        let (x_range, y_range) = (range(&time), chart.y_range.clone().unwrap_or_else(|| range(&values)));
        let mut plot = ChartBuilder::on(cell)
            .caption(&chart.title, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(x_range, y_range.clone())
            .map_err(text)?;
        plot.configure_mesh()
            .x_desc("time (s)")
            .y_desc(chart.y_label.as_str())
            .y_label_formatter(&|v| tick(*v, y_range.end - y_range.start))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(text)?;
        for (k, line) in chart.lines.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let points = envelope(line.time, &line.values, y_range.clone());
            plot.draw_series(LineSeries::new(points, color.stroke_width(1)))
                .map_err(text)?
                .label(line.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        plot.configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(text)?;
    }
    Ok(())
}

/// Draws `panels` side by side under `title` into `path` (PNG or SVG by the extension).
pub fn draw(path: &Path, title: &str, panels: &[Panel<'_>]) -> Result<()> {
    let size = (COLUMN_WIDTH * panels.len().max(1) as u32, HEIGHT);
    let failed = |e: String| anyhow!("--plot {}: cannot draw: {e}", path.display());
    let format = format_of(path)?;
    // Drawn into a temporary file beside `path`, renamed over it when complete.
    crate::output::write_atomic_with(path, |temporary| {
        match format {
            Format::Png => {
                let root = BitMapBackend::new(temporary, size).into_drawing_area();
                draw_on(&root, title, panels).map_err(failed)?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
            Format::Svg => {
                let root = SVGBackend::new(temporary, size).into_drawing_area();
                draw_on(&root, title, panels).map_err(failed)?;
                root.present().map_err(|e| failed(e.to_string()))?;
            }
        }
        Ok(())
    })
}

/// Draws the figure on any backend; errors as text (the backends' error types differ).
fn draw_on<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, panels: &[Panel<'_>]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let text = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(text)?;
    let body = root.titled(title, ("sans-serif", 26)).map_err(text)?;
    let columns = body.split_evenly((1, panels.len().max(1)));
    for (panel, column) in panels.iter().zip(&columns) {
        let (upper, lower) = column.split_vertically((HEIGHT as f64 * 0.58) as u32);
        let x_range = range(&[panel.time]);
        let y_range = output_range(panel.measured, panel.simulated);
        let mut chart = ChartBuilder::on(&upper)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x_range.clone(), y_range.clone())
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(panel.output_label.as_str())
            .y_label_formatter(&|v| tick(*v, y_range.end - y_range.start))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(text)?;
        let measured = envelope(panel.time, panel.measured, y_range.clone());
        chart
            .draw_series(LineSeries::new(measured, BLUE.stroke_width(2)))
            .map_err(text)?
            .label("measured")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        let simulated = envelope(panel.time, panel.simulated, y_range.clone());
        chart
            .draw_series(LineSeries::new(simulated, RED.stroke_width(1)))
            .map_err(text)?
            .label("model (simulated)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(1)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(text)?;

        let u_range = range(&[panel.input]);
        let mut chart = ChartBuilder::on(&lower)
            .caption("input", ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x_range, u_range.clone())
            .map_err(text)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(panel.input_label.as_str())
            .y_label_formatter(&|v| tick(*v, u_range.end - u_range.start))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(text)?;
        let input = envelope(panel.time, panel.input, u_range);
        chart
            .draw_series(LineSeries::new(input, GREEN.mix(0.9).stroke_width(1)))
            .map_err(text)?
            .label("input")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN.stroke_width(1)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(text)?;
    }
    Ok(())
}

/// A tick label: enough decimals for an axis of `span`, scientific for very large or small values, no `-0`.
fn tick(v: f64, span: f64) -> String {
    let scale = span.abs().max(v.abs());
    if v.abs() < 1e-9 * scale.max(f64::MIN_POSITIVE) {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&scale) {
        return format!("{v:.2e}");
    }
    let decimals = (2.0 - span.abs().log10().floor()).clamp(0.0, 8.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { "0".into() } else { s }
}

/// The range of the finite values of `signals`, widened by 5 % (and made non-empty).
fn range(signals: &[&[f64]]) -> std::ops::Range<f64> {
    let (lo, hi) = signals
        .iter()
        .flat_map(|s| s.iter())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let span = hi - lo;
    let pad = if span > 0.0 { 0.05 * span } else { lo.abs().max(1.0) * 0.05 };
    (lo - pad)..(hi + pad)
}

/// The output axis: the measured range, extended to the simulated output only up to three times the measured span
/// (a diverging simulation is drawn clipped instead of squashing the measurement to a flat line).
fn output_range(measured: &[f64], simulated: &[f64]) -> std::ops::Range<f64> {
    let m = range(&[measured]);
    let s = range(&[simulated]);
    let span = m.end - m.start;
    (s.start.max(m.start - span)).min(m.start)..(s.end.min(m.end + span)).max(m.end)
}

/// The points `(t, y)` reduced to at most [`MAX_POINTS`]: per bucket of samples its minimum and maximum in time
/// order, values clamped into `clip` (non-finite ones to its nearer bound).
fn envelope(t: &[f64], y: &[f64], clip: std::ops::Range<f64>) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    let clamp = |v: f64| {
        if v.is_nan() { clip.start } else { v.clamp(clip.start, clip.end) }
    };
    if n <= MAX_POINTS {
        return (0..n).map(|k| (t[k], clamp(y[k]))).collect();
    }
    let bucket = n.div_ceil(MAX_POINTS / 2);
    let mut points = Vec::with_capacity(MAX_POINTS + 2);
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            if clamp(y[k]) < clamp(y[lo]) {
                lo = k;
            }
            if clamp(y[k]) > clamp(y[hi]) {
                hi = k;
            }
        }
        let (first, second) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        points.push((t[first], clamp(y[first])));
        if second != first {
            points.push((t[second], clamp(y[second])));
        }
    }
    points
}
