//! The PSO's best cost per iteration.
use super::*;
use crate::error::CliResult;
use plotters::prelude::*;
use std::path::Path;

/// The PSO's best cost per iteration, on a log scale (costs below 1e-12, and the failed-run
/// penalty of 1e300 and above, are left out).
pub fn cost_figure(
    path: &Path,
    format: Format,
    title: &str,
    histories: &[(String, Vec<f64>)],
) -> CliResult<()> {
    render(path, format, (900, 600), |root| {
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
        let (x_ticks, y_ticks) = (tick_labels(chart.x_range()), tick_labels(chart.y_range()));
        chart
            .configure_mesh()
            .x_desc("iteration")
            .y_desc("best cost")
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()
            .map_err(draw_err)?;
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
