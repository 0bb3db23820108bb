//! A campaign's figures: box plots per configuration and maps over the start.
use super::*;
use crate::error::CliResult;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Box plots of one quantity per configuration: median, quartiles, and whiskers at the Tukey
/// fences (1.5 interquartile ranges, as plotters' `Quartiles` computes them).
pub fn box_figure(path: &Path, format: Format, title: &str, groups: &[(String, Vec<f64>)]) -> CliResult<()> {
    let groups: Vec<&(String, Vec<f64>)> = groups.iter().filter(|g| !g.1.is_empty()).collect();
    if groups.is_empty() {
        return empty_figure(path, format, title, "no configuration has a finished run with this quantity");
    }
    render(path, format, (1000, 600), |root| {
        let labels: Vec<String> = groups.iter().map(|g| g.0.clone()).collect();
        let (lo, hi) = range(groups.iter().flat_map(|g| g.1.iter().copied()));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(labels.into_segmented(), (lo as f32)..(hi as f32))
            .map_err(draw_err)?;
        let y = chart.y_range();
        let ticks = tick_labels(f64::from(y.start)..f64::from(y.end));
        let tick_f32 = |v: &f32| ticks(&f64::from(*v));
        chart.configure_mesh().disable_x_mesh().y_label_formatter(&tick_f32).draw().map_err(draw_err)?;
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

/// A figure that says, under its title, why it has nothing to draw.
fn empty_figure(path: &Path, format: Format, title: &str, why: &str) -> CliResult<()> {
    render(path, format, (1000, 600), |root| {
        let area = root.titled(title, ("sans-serif", 20)).map_err(draw_err)?;
        let (w, h) = area.dim_in_pixel();
        let style = TextStyle::from(("sans-serif", 18).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        area.draw(&Text::new(why, (w as i32 / 2, h as i32 / 2), style)).map_err(draw_err)?;
        Ok(())
    })
}

/// The start positions of a campaign coloured by convergence time (blue fast, red slow) with
/// crosses where the run did not converge.
pub fn start_map_figure(
    path: &Path,
    format: Format,
    title: &str,
    points: &[(f64, f64, Option<f64>)],
    horizon: f64,
) -> CliResult<()> {
    render(path, format, (800, 760), |root| {
        let (x0, x1) = range(points.iter().map(|p| p.0));
        let (y0, y1) = range(points.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(draw_err)?;
        let (x_ticks, y_ticks) = (tick_labels(chart.x_range()), tick_labels(chart.y_range()));
        chart
            .configure_mesh()
            .x_desc("start x (m)")
            .y_desc("start y (m)")
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()
            .map_err(draw_err)?;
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
