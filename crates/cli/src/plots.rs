//! The paper's figures, drawn with plotters as SVG: the X-Y plane (Figs. 7-8), the posture errors
//! (Figs. 9-12), the control signals and torques (Figs. 13-14) and the PSO's best cost.

use crate::error::{CliError, CliResult};
use crate::output::{write_atomic, TraceTable};
use plotters::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// A labelled, coloured line of (t, value) points.
type Line = (String, RGBColor, Vec<(f64, f64)>);

/// One labelled run to draw.
pub struct Run<'a> {
    /// Legend label.
    pub label: String,
    /// Its trace.
    pub table: &'a TraceTable,
    /// Its convergence time (s), marked on the error plots.
    pub convergence: Option<f64>,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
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

fn draw_err<E: std::fmt::Display>(e: E) -> CliError {
    CliError::Run(format!("drawing a figure failed: {e}"))
}

static PNG: AtomicBool = AtomicBool::new(false);

/// Makes every figure of this process a PNG (rasterized from the SVG) instead of an SVG.
pub fn set_png(on: bool) {
    PNG.store(on, Ordering::Relaxed);
}

/// The file a figure named `name` (`xy.svg`) is written to: `.png` under `--png`.
pub fn figure_file(name: &str) -> String {
    if PNG.load(Ordering::Relaxed) {
        name.strip_suffix(".svg").map_or_else(|| name.to_string(), |stem| format!("{stem}.png"))
    } else {
        name.to_string()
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

/// Renders into an SVG string with `draw`, then writes it (or its PNG, under `--png`) atomically.
fn render(
    path: &Path,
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
    if PNG.load(Ordering::Relaxed) {
        let name = path.file_name().map(|n| figure_file(&n.to_string_lossy())).unwrap_or_default();
        write_atomic(&path.with_file_name(name), &svg_to_png(&svg)?)
    } else {
        write_atomic(path, svg.as_bytes())
    }
}

/// The legend box every figure uses, at `position`.
fn legend<'a, CT: plotters::coord::CoordTranslate>(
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
fn legend_line(color: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
}

/// One panel of lines against time.
fn time_panel(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    y_label: &str,
    lines: &[Line],
    marks: &[(f64, RGBColor)],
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
    chart.configure_mesh().x_desc("t (s)").y_desc(y_label).draw().map_err(draw_err)?;
    for (label, color, pts) in lines {
        let c = *color;
        chart
            .draw_series(LineSeries::new(pts.iter().copied().filter(|p| p.1.is_finite()), c.stroke_width(2)))
            .map_err(draw_err)?
            .label(label.as_str())
            .legend(legend_line(c));
    }
    for &(t, color) in marks {
        chart
            .draw_series(LineSeries::new(vec![(t, y0), (t, y1)], color.mix(0.6).stroke_width(1)))
            .map_err(draw_err)?;
    }
    if lines.len() > 1 {
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

fn series(t: &TraceTable, col: &str) -> Vec<(f64, f64)> {
    t.col("t").iter().copied().zip(t.col(col).iter().copied()).collect()
}

/// Figs. 7-8: the X-Y plane with each robot's path, the reference and the predicted interception
/// points (every tenth sample).
pub fn xy_figure(path: &Path, title: &str, runs: &[Run<'_>]) -> CliResult<()> {
    render(path, (900, 800), |root| {
        let xs = runs.iter().flat_map(|r| r.table.col("x").iter().chain(r.table.col("x_d")).copied());
        let ys = runs.iter().flat_map(|r| r.table.col("y").iter().chain(r.table.col("y_d")).copied());
        let (mut x0, mut x1) = range(xs);
        let (mut y0, mut y1) = range(ys);
        // Equal scales on both axes.
        let (w, h) = (x1 - x0, y1 - y0);
        if w > h {
            y0 -= (w - h) / 2.0;
            y1 += (w - h) / 2.0;
        } else {
            x0 -= (h - w) / 2.0;
            x1 += (h - w) / 2.0;
        }
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").draw().map_err(draw_err)?;
        if let Some(first) = runs.first() {
            let reference: Vec<(f64, f64)> =
                first.table.col("x_d").iter().copied().zip(first.table.col("y_d").iter().copied()).collect();
            chart
                .draw_series(LineSeries::new(reference, BLACK.mix(0.7).stroke_width(2)))
                .map_err(draw_err)?
                .label("reference")
                .legend(legend_line(BLACK));
        }
        for (i, r) in runs.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                r.table.col("x").iter().copied().zip(r.table.col("y").iter().copied()).collect();
            if let Some(&start) = pts.first() {
                chart.draw_series(std::iter::once(Circle::new(start, 5, c.filled()))).map_err(draw_err)?;
            }
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(draw_err)?
                .label(r.label.as_str())
                .legend(legend_line(c));
            let ix = r.table.col("intercept_x");
            let iy = r.table.col("intercept_y");
            let hits: Vec<(f64, f64)> = ix
                .iter()
                .zip(iy)
                .step_by(10)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(a, b)| (*a, *b))
                .collect();
            chart
                .draw_series(hits.into_iter().map(|p| Cross::new(p, 3, c.mix(0.5).stroke_width(1))))
                .map_err(draw_err)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    })
}

/// Figs. 9-12: x_e, y_e and theta_e against time (the control error, the strategy's own, as the
/// paper plots; the tracking error with `tracking`), convergence times marked.
pub fn errors_figure(path: &Path, title: &str, runs: &[Run<'_>], tracking: bool) -> CliResult<()> {
    let which = if tracking { "tracking" } else { "control" };
    render(path, (900, 900), |root| {
        let panels = root.split_evenly((3, 1));
        for (k, (col, label)) in
            [("xe", "x_e (m)"), ("ye", "y_e (m)"), ("thetae", "theta_e (rad)")].iter().enumerate()
        {
            let lines: Vec<_> = runs
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    (r.label.clone(), PALETTE[i % PALETTE.len()], series(r.table, &format!("{col}_{which}")))
                })
                .collect();
            let marks: Vec<_> = runs
                .iter()
                .enumerate()
                .filter_map(|(i, r)| r.convergence.map(|t| (t, PALETTE[i % PALETTE.len()])))
                .collect();
            let caption = if k == 0 { format!("{title}: {which} error") } else { String::new() };
            if let Some(area) = panels.get(k) {
                time_panel(area, &caption, label, &lines, &marks)?;
            }
        }
        Ok(())
    })
}

/// Figs. 13-14: v_c, w_c and the wheel torques against time.
pub fn controls_figure(path: &Path, title: &str, runs: &[Run<'_>]) -> CliResult<()> {
    render(path, (900, 1000), |root| {
        let panels = root.split_evenly((4, 1));
        let rows = [
            ("v_c", "v_c (m/s)"),
            ("w_c", "w_c (rad/s)"),
            ("torque_r", "T_R (N m)"),
            ("torque_l", "T_L (N m)"),
        ];
        for (k, (col, label)) in rows.iter().enumerate() {
            let lines: Vec<_> = runs
                .iter()
                .enumerate()
                .map(|(i, r)| (r.label.clone(), PALETTE[i % PALETTE.len()], series(r.table, col)))
                .collect();
            let caption = if k == 0 { format!("{title}: control signals") } else { String::new() };
            if let Some(area) = panels.get(k) {
                time_panel(area, &caption, label, &lines, &[])?;
            }
        }
        Ok(())
    })
}

/// The PSO's best cost per iteration, on a log scale (costs below 1e-12, and the failed-run
/// penalty of 1e300 and above, are left out).
pub fn cost_figure(path: &Path, title: &str, histories: &[(String, Vec<f64>)]) -> CliResult<()> {
    render(path, (900, 600), |root| {
        let n = histories.iter().map(|h| h.1.len()).max().unwrap_or(1).max(2) as f64;
        let shown = |v: &f64| v.is_finite() && *v > 1e-12 && *v < 1e300;
        let all = || histories.iter().flat_map(|h| h.1.iter().copied()).filter(shown);
        let lo = all().fold(f64::INFINITY, f64::min);
        let hi = all().fold(0.0, f64::max);
        let (lo, hi) = if lo.is_finite() { (lo * 0.9, hi * 1.1) } else { (1e-3, 1.0) };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..n - 1.0, (lo..hi).log_scale())
            .map_err(draw_err)?;
        chart.configure_mesh().x_desc("iteration").y_desc("best cost").draw().map_err(draw_err)?;
        for (i, (label, h)) in histories.iter().enumerate() {
            let col = PALETTE[i % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                h.iter().enumerate().filter(|p| shown(p.1)).map(|(i, v)| (i as f64, *v)).collect();
            chart
                .draw_series(LineSeries::new(pts, col.stroke_width(2)))
                .map_err(draw_err)?
                .label(label.as_str())
                .legend(legend_line(col));
        }
        legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        Ok(())
    })
}

/// The three standard figures of a set of runs, into `dir` with `stem` (`stem-xy.svg`, ...).
pub fn run_figures(dir: &Path, stem: &str, title: &str, runs: &[Run<'_>]) -> CliResult<Vec<String>> {
    let names = [format!("{stem}xy.svg"), format!("{stem}errors.svg"), format!("{stem}controls.svg")];
    xy_figure(&dir.join(&names[0]), title, runs)?;
    errors_figure(&dir.join(&names[1]), title, runs, false)?;
    controls_figure(&dir.join(&names[2]), title, runs)?;
    Ok(names.iter().map(|n| figure_file(n)).collect())
}

/// Box plots of one quantity per configuration: median, quartiles, and whiskers at the Tukey
/// fences (1.5 interquartile ranges, as plotters' `Quartiles` computes them).
pub fn box_figure(path: &Path, title: &str, groups: &[(String, Vec<f64>)]) -> CliResult<()> {
    let groups: Vec<&(String, Vec<f64>)> = groups.iter().filter(|g| !g.1.is_empty()).collect();
    render(path, (1000, 600), |root| {
        let labels: Vec<String> = groups.iter().map(|g| g.0.clone()).collect();
        let (lo, hi) = range(groups.iter().flat_map(|g| g.1.iter().copied()));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(labels.into_segmented(), (lo as f32)..(hi as f32))
            .map_err(draw_err)?;
        chart.configure_mesh().disable_x_mesh().draw().map_err(draw_err)?;
        for (i, (g, label)) in groups.iter().zip(&labels).enumerate() {
            let q = Quartiles::new(&g.1);
            let c = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(std::iter::once(
                    Boxplot::new_vertical(SegmentValue::CenterOf(label), &q)
                        .width(30)
                        .style(c.stroke_width(2)),
                ))
                .map_err(draw_err)?;
        }
        Ok(())
    })
}

/// The start positions of a campaign coloured by convergence time (blue fast, red slow) with
/// crosses where the run did not converge.
pub fn start_map_figure(
    path: &Path,
    title: &str,
    points: &[(f64, f64, Option<f64>)],
    horizon: f64,
) -> CliResult<()> {
    render(path, (800, 760), |root| {
        let (x0, x1) = range(points.iter().map(|p| p.0));
        let (y0, y1) = range(points.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        chart.configure_mesh().x_desc("start x (m)").y_desc("start y (m)").draw().map_err(draw_err)?;
        let slowest = points.iter().filter_map(|p| p.2).fold(0.0, f64::max).max(1e-9);
        let color = |t: f64| {
            let a = (t / slowest).clamp(0.0, 1.0);
            RGBColor((40.0 + 200.0 * a) as u8, 60, (230.0 - 200.0 * a) as u8)
        };
        chart
            .draw_series(
                points.iter().filter_map(|p| p.2.map(|t| Circle::new((p.0, p.1), 4, color(t).filled()))),
            )
            .map_err(draw_err)?
            .label(format!("converged (blue 0 s to red {slowest:.2} s)"))
            .legend(|(x, y)| Circle::new((x + 8, y), 4, RGBColor(40, 60, 230).filled()));
        chart
            .draw_series(
                points
                    .iter()
                    .filter(|p| p.2.is_none())
                    .map(|p| Cross::new((p.0, p.1), 4, BLACK.stroke_width(1))),
            )
            .map_err(draw_err)?
            .label(format!("not converged within {horizon} s"))
            .legend(|(x, y)| Cross::new((x + 8, y), 4, BLACK.stroke_width(1)));
        legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
        Ok(())
    })
}
