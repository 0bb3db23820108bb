//! Figures, drawn with plotters as SVG (or rasterized to PNG): the X-Y plane (Figs. 7-8, `xy`),
//! the posture errors and the control signals (Figs. 9-14, `time`), the PSO's best cost (`cost`)
//! and a campaign's box plots and start maps (`campaign`). This module holds what they share: the
//! format, the palette, the legend, rendering and writing.

mod campaign;
mod cost;
mod landscape;
mod time;
mod xy;

pub use campaign::{box_figure, start_map_figure};
pub use cost::cost_figure;
pub use landscape::{landscape_figure, LandscapeMarks};
pub use time::{controls_figure, errors_figure};
pub use xy::xy_figure;

use crate::error::{CliError, CliResult};
use crate::export::csv::TraceTable;
use crate::output::write_atomic;
use plotters::prelude::*;
use std::path::Path;

pub(crate) const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// A labelled, coloured line of (t, value) points.
pub(crate) type Line = (String, RGBColor, Vec<(f64, f64)>);

/// One labelled run to draw.
pub struct Run<'a> {
    /// Legend label.
    pub label: String,
    /// Its trace.
    pub table: &'a TraceTable,
    /// Its convergence time (s), marked on the error plots.
    pub convergence: Option<f64>,
}

pub(crate) fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// The tick labels of an axis over `range`: plotters' own (`0.0`, `0.5`, `12.0`) on the axes a
/// run draws, scientific notation on a huge or a tiny one (`1.0e308`, not 309 digits; `2.5e-6`,
/// not `0.0`), and `0.0` for a tick that is zero but for rounding (`-2.2e-16` m).
pub(crate) fn tick_labels(range: std::ops::Range<f64>) -> impl Fn(&f64) -> String {
    let scale = range.start.abs().max(range.end.abs());
    let scientific = !(1e-3..1e6).contains(&scale);
    move |v: &f64| {
        let v = if v.abs() <= scale * 1e-9 { 0.0 } else { *v };
        // The scientific printer writes zero as `0`, beside `1.0`: zero keeps the plain form.
        let allow_scientific = scientific && v != 0.0;
        plotters::data::float::FloatPrettyPrinter { allow_scientific, min_decimal: 1, max_decimal: 5 }
            .print(v)
    }
}

pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Run(format!("drawing a figure failed: {e}"))
}

/// How figures are written: SVG, or PNG rasterized from the SVG (`--png`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// SVG text.
    #[default]
    Svg,
    /// PNG, rasterized from the SVG by resvg with the system's fonts.
    Png,
}

impl Format {
    /// The file a figure named `name` (`xy.svg`) is written to: `xy.png` for PNG.
    pub fn file(self, name: &str) -> String {
        match self {
            Self::Png => {
                name.strip_suffix(".svg").map_or_else(|| name.to_string(), |stem| format!("{stem}.png"))
            }
            Self::Svg => name.to_string(),
        }
    }
}

/// Rasterizes SVG text to PNG bytes (resvg, with the system's fonts for the text).
fn svg_to_png(svg: &str) -> CliResult<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options::default();
    let db = options.fontdb_mut();
    db.load_system_fonts();
    // The figures ask for "sans-serif"; point it at a family this system has.
    let families: Vec<String> = db.faces().flat_map(|f| f.families.iter().map(|(n, _)| n.clone())).collect();
    let preferred = ["DejaVu Sans", "Liberation Sans", "Noto Sans", "FreeSans"];
    if let Some(family) = preferred
        .iter()
        .map(|p| p.to_string())
        .find(|p| families.contains(p))
        .or_else(|| families.first().cloned())
    {
        db.set_sans_serif_family(family);
    }
    let tree = usvg::Tree::from_str(svg, &options).map_err(draw_err)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| CliError::Run("drawing a figure failed: no pixmap of that size".into()))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(draw_err)
}

/// Renders into an SVG string with `draw`, then writes it (or its PNG) atomically.
pub(crate) fn render(
    path: &Path,
    format: Format,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend, plotters::coord::Shift>) -> CliResult<()>,
) -> CliResult<()> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(root.clone())?;
        root.present().map_err(draw_err)?;
    }
    // XML 1.0 has no control characters but tab and newlines; a title made of a file's name may.
    svg.retain(|c| !c.is_control() || matches!(c, '\n' | '\t' | '\r'));
    match format {
        Format::Png => {
            let name = path.file_name().map(|n| format.file(&n.to_string_lossy())).unwrap_or_default();
            write_atomic(&path.with_file_name(name), &svg_to_png(&svg)?)
        }
        Format::Svg => write_atomic(path, svg.as_bytes()),
    }
}

/// The legend box every figure uses, at `position`.
pub(crate) fn legend<'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    position: SeriesLabelPosition,
) -> CliResult<()> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .position(position)
        .draw()
        .map_err(draw_err)
}

/// A legend entry: a short line in `color`.
pub(crate) fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
}

/// A vertical mark on a time panel: a convergence time.
pub(crate) struct Mark {
    /// Where (s).
    pub(crate) t: f64,
    /// Its run's colour.
    pub(crate) color: RGBColor,
    /// Its legend entry.
    pub(crate) label: String,
}

/// One panel of lines against time, with a legend entry for every line and mark.
pub(crate) fn time_panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    y_label: &str,
    lines: &[Line],
    marks: &[Mark],
) -> CliResult<()> {
    let (x0, x1) = range(lines.iter().flat_map(|l| l.2.iter().map(|p| p.0)));
    let (y0, y1) = range(lines.iter().flat_map(|l| l.2.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(draw_err)?;
    let (x_ticks, y_ticks) = (tick_labels(chart.x_range()), tick_labels(chart.y_range()));
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_label)
        .x_label_formatter(&x_ticks)
        .y_label_formatter(&y_ticks)
        .draw()
        .map_err(draw_err)?;
    for (label, color, pts) in lines {
        let c = *color;
        chart
            .draw_series(LineSeries::new(pts.iter().copied().filter(|p| p.1.is_finite()), c.stroke_width(2)))
            .map_err(draw_err)?
            .label(label.as_str())
            .legend(legend_line(c));
    }
    for m in marks {
        let c = m.color.mix(0.6);
        chart
            .draw_series(DashedLineSeries::new(vec![(m.t, y0), (m.t, y1)], 4, 3, c.stroke_width(1)))
            .map_err(draw_err)?
            .label(m.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x + 9, y - 6), (x + 9, y + 6)], c.stroke_width(1)));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

pub(crate) fn series(t: &TraceTable, col: &str) -> Vec<(f64, f64)> {
    t.col("t").iter().copied().zip(t.col(col).iter().copied()).collect()
}

/// The three standard figures of a set of runs, into `dir` with `stem` (`stem-xy.svg`, ...).
pub fn run_figures(
    dir: &Path,
    format: Format,
    stem: &str,
    title: &str,
    runs: &[Run<'_>],
) -> CliResult<Vec<String>> {
    let [xy, errors, controls] = run_figure_names(stem);
    xy_figure(&dir.join(&xy), format, title, runs)?;
    errors_figure(&dir.join(&errors), format, title, runs, false)?;
    controls_figure(&dir.join(&controls), format, title, runs)?;
    Ok([xy, errors, controls].iter().map(|n| format.file(n)).collect())
}

/// The names [`run_figures`] gives its three figures (as SVG; [`Format::file`] gives the PNG's).
pub fn run_figure_names(stem: &str) -> [String; 3] {
    [format!("{stem}xy.svg"), format!("{stem}errors.svg"), format!("{stem}controls.svg")]
}

#[cfg(test)]
mod tests {
    use super::tick_labels;

    #[test]
    fn ticks_are_plain_on_a_runs_axes_and_scientific_on_huge_or_tiny_ones() {
        let metres = tick_labels(-4.0..6.0);
        assert_eq!([metres(&0.5), metres(&-4.0), metres(&0.0)], ["0.5", "-4.0", "0.0"]);
        assert_eq!(metres(&-2.220446049250313e-16), "0.0", "zero but for rounding");
        let huge = tick_labels(0.0..1e308);
        assert_eq!([huge(&1e308), huge(&2e307), huge(&0.0)], ["1.0e308", "2.0e307", "0.0"]);
        let tiny = tick_labels(0.0..2e-6);
        assert_eq!([tiny(&5e-7), tiny(&1.5e-6)], ["5.0e-7", "1.5e-6"]);
    }
}
