//! The cost over two tuned parameters as a heat map (log colour scale), with the swarm's best
//! point at each iteration drawn over it.

use super::*;
use crate::error::CliResult;
use plotters::prelude::*;
use std::path::Path;
use waylay_core::tune::Landscape;

/// What the landscape figure shows besides the grid.
pub struct LandscapeMarks<'a> {
    /// The axes' labels (the parameters' names).
    pub labels: [&'a str; 2],
    /// The swarm's best point after each iteration.
    pub path: &'a [(f64, f64)],
    /// The cost of a failed run: cells at or above it are drawn grey.
    pub penalty: f64,
}

fn colour(c: f64, lo: f64, hi: f64, penalty: f64) -> RGBColor {
    if !c.is_finite() || c >= penalty {
        return RGBColor(90, 90, 90);
    }
    let a = if hi > lo { ((c.max(lo).ln() - lo.ln()) / (hi.ln() - lo.ln())).clamp(0.0, 1.0) } else { 0.0 };
    RGBColor(
        (30.0 + 225.0 * a) as u8,
        (60.0 + 120.0 * (1.0 - (2.0 * a - 1.0).abs())) as u8,
        (235.0 - 215.0 * a) as u8,
    )
}

/// The colour scale's legend: the range of the finished runs' costs, or that none finished.
fn scale_label(lo: f64, hi: f64) -> String {
    if lo <= hi {
        format!("cost {lo:.4e} (blue) to {hi:.4e} (red), log scale")
    } else {
        "no point finished a run below the penalty: every cell is a failed run".to_string()
    }
}

/// Draws `l` with `marks` to `path`.
pub fn landscape_figure(
    path: &Path,
    format: Format,
    title: &str,
    l: &Landscape,
    marks: &LandscapeMarks<'_>,
) -> CliResult<()> {
    let ok = |c: &&f64| c.is_finite() && **c > 0.0 && **c < marks.penalty;
    let lo = l.costs.iter().filter(ok).copied().fold(f64::INFINITY, f64::min);
    let hi = l.costs.iter().filter(ok).copied().fold(0.0, f64::max);
    let (x0, x1) = (l.xs.first().copied().unwrap_or(0.0), l.xs.last().copied().unwrap_or(1.0));
    let (y0, y1) = (l.ys.first().copied().unwrap_or(0.0), l.ys.last().copied().unwrap_or(1.0));
    let (dx, dy) = ((x1 - x0) / (l.xs.len().max(2) - 1) as f64, (y1 - y0) / (l.ys.len().max(2) - 1) as f64);
    render(path, format, (900, 820), |root| {
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d((x0 - dx / 2.0)..(x1 + dx / 2.0), (y0 - dy / 2.0)..(y1 + dy / 2.0))
            .map_err(draw_err)?;
        let (x_ticks, y_ticks) = (tick_labels(chart.x_range()), tick_labels(chart.y_range()));
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .x_desc(marks.labels[0])
            .y_desc(marks.labels[1])
            .draw()
            .map_err(draw_err)?;
        let cells = l.ys.iter().enumerate().flat_map(|(j, y)| {
            l.xs.iter().enumerate().filter_map(move |(i, x)| {
                let c = l.at(i, j)?;
                let fill = colour(c, lo, hi, marks.penalty).filled();
                Some(Rectangle::new([(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)], fill))
            })
        });
        chart.draw_series(cells).map_err(draw_err)?;
        // Legend entries for the colour scale and the failed runs (no data of their own).
        let none = std::iter::empty::<Circle<(f64, f64), i32>>();
        chart.draw_series(none.clone()).map_err(draw_err)?.label(scale_label(lo, hi)).legend(|(x, y)| {
            Rectangle::new([(x, y - 5), (x + 18, y + 5)], colour(1.0, 1.0, 1.0, 2.0).filled())
        });
        chart
            .draw_series(none)
            .map_err(draw_err)?
            .label("failed run (costs the penalty)")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], RGBColor(90, 90, 90).filled()));
        draw_marks(&mut chart, l, marks)?;
        legend(&mut chart, SeriesLabelPosition::UpperRight)
    })
}

/// Over the map: the swarm's best point iteration by iteration (its start and its end marked),
/// and the grid's least cost.
fn draw_marks<'a>(
    chart: &mut ChartContext<
        'a,
        SVGBackend<'a>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    l: &Landscape,
    marks: &LandscapeMarks<'_>,
) -> CliResult<()> {
    let white = WHITE.stroke_width(2);
    chart
        .draw_series(LineSeries::new(marks.path.iter().copied(), white))
        .map_err(draw_err)?
        .label("the swarm's best point, iteration by iteration")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], BLACK.stroke_width(2)));
    chart
        .draw_series(marks.path.first().map(|p| Circle::new(*p, 5, WHITE.filled())))
        .map_err(draw_err)?
        .label("after the initial swarm")
        .legend(|(x, y)| Circle::new((x + 9, y), 5, BLACK.filled()));
    chart
        .draw_series(marks.path.last().map(|p| TriangleMarker::new(*p, 7, BLACK.filled())))
        .map_err(draw_err)?
        .label("where the swarm stopped")
        .legend(|(x, y)| TriangleMarker::new((x + 9, y), 6, BLACK.filled()));
    chart
        .draw_series(l.best().map(|(x, y, _)| Cross::new((x, y), 6, BLACK.stroke_width(2))))
        .map_err(draw_err)?
        .label("the grid's least cost")
        .legend(|(x, y)| Cross::new((x + 9, y), 5, BLACK.stroke_width(2)));
    Ok(())
}
