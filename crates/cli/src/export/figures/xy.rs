//! Figs. 7-8: the X-Y plane, with equal scales on both axes: the reference as a wide pale band,
//! and over it each robot's path and start and its predicted interception points, so that both
//! show where a robot runs over the reference.

use super::*;
use crate::error::CliResult;
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (900, 800);

/// Ranges `(x0, x1, y0, y1)` covering `xs`, `ys` with one metre as long on both axes of a plotting
/// area of `pixels` (width, height).
pub(crate) fn equal_ranges(
    xs: impl Iterator<Item = f64>,
    ys: impl Iterator<Item = f64>,
    pixels: (u32, u32),
) -> (f64, f64, f64, f64) {
    let ((mut x0, mut x1), (mut y0, mut y1)) = (range(xs), range(ys));
    let aspect = f64::from(pixels.0.max(1)) / f64::from(pixels.1.max(1));
    let (w, h) = (x1 - x0, y1 - y0);
    if w / h > aspect {
        let grow = (w / aspect - h) / 2.0;
        y0 -= grow;
        y1 += grow;
    } else {
        let grow = (h * aspect - w) / 2.0;
        x0 -= grow;
        x1 += grow;
    }
    (x0, x1, y0, y1)
}

fn chart_on<'a>(
    root: &DrawingArea<SVGBackend<'a>, plotters::coord::Shift>,
    title: &str,
    r: (f64, f64, f64, f64),
) -> CliResult<
    ChartContext<
        'a,
        SVGBackend<'a>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
> {
    ChartBuilder::on(root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d(r.0..r.1, r.2..r.3)
        .map_err(draw_err)
}

/// The plotting area's size in pixels for this title (measured on a scratch drawing).
fn plot_pixels(title: &str) -> CliResult<(u32, u32)> {
    let mut scratch = String::new();
    let root = SVGBackend::with_string(&mut scratch, SIZE).into_drawing_area();
    let chart = chart_on(&root, title, (0.0, 1.0, 0.0, 1.0))?;
    let (w, h) = chart.plotting_area().dim_in_pixel();
    Ok((w, h))
}

fn xy(t: &TraceTable, x: &str, y: &str) -> Vec<(f64, f64)> {
    t.col(x)
        .iter()
        .copied()
        .zip(t.col(y).iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// Draws the X-Y plane of `runs` to `path`.
pub fn xy_figure(path: &Path, format: Format, title: &str, runs: &[Run<'_>]) -> CliResult<()> {
    let pixels = plot_pixels(title)?;
    render(path, format, SIZE, |root| {
        let xs = runs.iter().flat_map(|r| r.table.col("x").iter().chain(r.table.col("x_d")).copied());
        let ys = runs.iter().flat_map(|r| r.table.col("y").iter().chain(r.table.col("y_d")).copied());
        let mut chart = chart_on(&root, title, equal_ranges(xs, ys, pixels))?;
        let (x_ticks, y_ticks) = (tick_labels(chart.x_range()), tick_labels(chart.y_range()));
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()
            .map_err(draw_err)?;
        // The reference first, as a wide pale band, so that a robot running over it shows on it.
        if let Some(first) = runs.first() {
            let band = RGBColor(150, 150, 150).mix(0.55);
            chart
                .draw_series(LineSeries::new(xy(first.table, "x_d", "y_d"), band.stroke_width(7)))
                .map_err(draw_err)?
                .label("reference")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], band.stroke_width(7)));
            let start = xy(first.table, "x_d", "y_d").into_iter().take(1);
            chart
                .draw_series(start.map(|p| TriangleMarker::new(p, 7, BLACK.filled())))
                .map_err(draw_err)?
                .label("reference start")
                .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, BLACK.filled()));
        }
        for (i, r) in runs.iter().enumerate() {
            draw_run(&mut chart, r, PALETTE[i % PALETTE.len()])?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperLeft)
    })
}

/// One run: its path, its start and (every tenth sample) its predicted interception points, each
/// with a legend entry.
fn draw_run<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    r: &Run<'_>,
    c: RGBColor,
) -> CliResult<()>
where
    DB::ErrorType: 'static,
{
    let pts = xy(r.table, "x", "y");
    chart
        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
        .map_err(draw_err)?
        .label(r.label.as_str())
        .legend(legend_line(c));
    chart
        .draw_series(pts.first().map(|p| Circle::new(*p, 5, c.filled())))
        .map_err(draw_err)?
        .label(format!("{} start", r.label))
        .legend(move |(x, y)| Circle::new((x + 9, y), 5, c.filled()));
    let hits: Vec<(f64, f64)> = xy(r.table, "intercept_x", "intercept_y").into_iter().step_by(10).collect();
    if !hits.is_empty() {
        chart
            .draw_series(hits.into_iter().map(|p| Cross::new(p, 3, c.mix(0.6).stroke_width(1))))
            .map_err(draw_err)?
            .label(format!("{} predicted interception", r.label))
            .legend(move |(x, y)| Cross::new((x + 9, y), 4, c.stroke_width(1)));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_ranges_give_one_scale_for_both_axes() {
        let (x0, x1, y0, y1) = equal_ranges([-4.0, 6.0].into_iter(), [-4.0, 4.0].into_iter(), (800, 400));
        // 800 px over the x range, 400 over the y range: the same metres per pixel.
        assert!(((x1 - x0) / 800.0 - (y1 - y0) / 400.0).abs() < 1e-12);
        assert!(x0 <= -4.0 && x1 >= 6.0 && y0 <= -4.0 && y1 >= 4.0);
        let (x0, x1, y0, y1) = equal_ranges([0.0, 1.0].into_iter(), [0.0, 10.0].into_iter(), (500, 500));
        assert!(((x1 - x0) - (y1 - y0)).abs() < 1e-12);
    }
}
