//! The reproduction's figures: the paper's Figs. 7-14 from our tuned runs, and the PSO's progress.

use super::results::{Config, Results, PLANTS};
use crate::error::CliResult;
use crate::export::csv::TraceTable;
use crate::export::figures::{controls_figure, cost_figure, errors_figure, xy_figure, Format, Run};
use std::collections::BTreeMap;
use std::path::Path;
use waylay_core::closed_loop::PlantKind;
use waylay_core::{ControllerKind, HeadingKind};

/// Figs. 7-14 (dynamic plant, tuned gains) and the swarms' best cost per plant, into `out/figures`
/// (always SVG: the report links them).
pub fn write_figures(out: &Path, r: &Results, traces: &Traces) -> CliResult<()> {
    let dir = out.join("figures");
    let svg = Format::Svg;
    let zoomed: Traces = traces.iter().map(|(k, t)| (*k, t.until(2.0))).collect();
    for (controller, label, figs) in [
        (ControllerKind::SlidingMode, "FOSMC", [7, 9, 11, 13]),
        (ControllerKind::Backstepping, "backstepping", [8, 10, 12, 14]),
    ] {
        let runs = |set| runs_of(r, controller, set);
        let title = |what: &str| format!("Paper circle, tuned {label} (dynamic plant): {what}");
        let name = |n: usize, what: &str| dir.join(format!("fig{n:02}-{}-{what}.svg", controller.name()));
        xy_figure(&name(figs[0], "xy"), svg, &title("X-Y plane"), &runs(traces))?;
        errors_figure(&name(figs[1], "errors"), svg, &title("posture error"), &runs(traces), false)?;
        errors_figure(
            &name(figs[2], "errors-zoom"),
            svg,
            &title("posture error, first 2 s"),
            &runs(&zoomed),
            false,
        )?;
        controls_figure(&name(figs[3], "controls"), svg, &title("controller output"), &runs(traces))?;
    }
    for plant in PLANTS {
        let h: Vec<(String, Vec<f64>)> = r
            .configs
            .iter()
            .filter(|c| c.key.plant == plant)
            .map(|c| (format!("{} {}", c.controller, c.heading), c.tuned.best_history.clone()))
            .collect();
        let p = plant.name();
        cost_figure(
            &dir.join(format!("pso-{p}.svg")),
            svg,
            &format!("PSO best J per iteration, {p} plant"),
            &h,
        )?;
    }
    Ok(())
}

/// The traces of the runs with our gains, by configuration.
pub type Traces = BTreeMap<Config, TraceTable>;

/// The three headings of `controller` on the dynamic plant, for overlaid figures.
fn runs_of<'a>(r: &Results, controller: ControllerKind, set: &'a Traces) -> Vec<Run<'a>> {
    HeadingKind::PAPER
        .iter()
        .filter_map(|&heading| {
            let key = Config { plant: PlantKind::Dynamic, controller, heading };
            let conv = r.get(key).and_then(|c| c.with_our_gains.convergence_control_s);
            set.get(&key).map(|t| Run { label: heading.symbol().into(), table: t, convergence: conv })
        })
        .collect()
}
