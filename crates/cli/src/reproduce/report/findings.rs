//! "What was found": the report's conclusions, each computed from the results.

use super::super::results::{Config, ConfigResult, Results, CONTROLLERS, PLANTS};
use super::controller_label;
use std::fmt::Write;
use waylay_core::closed_loop::PlantKind;
use waylay_core::sim::RunSummary;

/// The configurations of one plant and controller.
fn of(r: &Results, plant: PlantKind, c: waylay_core::ControllerKind) -> Vec<&ConfigResult> {
    r.configs.iter().filter(|x| x.key.plant == plant && x.key.controller == c).collect()
}

/// For each plant and controller, the heading with the lowest `metric`, as report lines.
fn winners(r: &Results, title: &str, metric: impl Fn(&ConfigResult) -> f64) -> String {
    let mut s = format!("- {title}:\n");
    for plant in PLANTS {
        for c in CONTROLLERS {
            if let Some(b) = of(r, plant, c).into_iter().min_by(|a, b| metric(a).total_cmp(&metric(b))) {
                let _ = writeln!(
                    s,
                    "  - {}, {} plant: {} ({:.4})",
                    controller_label(c),
                    plant.name(),
                    b.heading,
                    metric(b)
                );
            }
        }
    }
    s
}

fn convergence_line(r: &Results) -> String {
    let faster = r.reductions.iter().filter(|x| x.control_pct.is_some_and(|v| v > 0.0)).count();
    let defined = r.reductions.iter().filter(|x| x.control_pct.is_some()).count();
    format!(
        "- theta_TVR converges faster than the classical heading (control error, our gains) in {faster} of the {defined} comparisons where both converge ({} comparisons in all; the rest have a heading that does not converge within the horizon).\n",
        r.reductions.len()
    )
}

fn tuning_line(r: &Results) -> String {
    let worse: Vec<String> = r
        .configs
        .iter()
        .filter(|c| c.with_our_gains.itse_control > c.with_paper_gains.itse_control)
        .map(|c| {
            format!(
                "{} {} on the {} plant ({:.4} against {:.4})",
                controller_label(c.key.controller),
                c.heading,
                c.plant,
                c.with_our_gains.itse_control,
                c.with_paper_gains.itse_control
            )
        })
        .collect();
    if worse.is_empty() {
        "- Our tuning reaches a J at most the one the paper's gains give, in every configuration.\n".into()
    } else {
        format!(
            "- Our tuning ends with a higher J than the paper's own gains give under our conventions in: {}. The swarm stalled in a local minimum there (one seed, MATLAB's default swarm).\n",
            worse.join("; ")
        )
    }
}

/// The heading of `set` with the lowest `f` of the chosen runs.
fn lowest(set: &[&ConfigResult], ours: bool, f: impl Fn(&RunSummary) -> f64) -> String {
    let run = |c: &ConfigResult| if ours { c.with_our_gains.clone() } else { c.with_paper_gains.clone() };
    set.iter().min_by(|a, b| f(&run(a)).total_cmp(&f(&run(b)))).map(|c| c.heading.clone()).unwrap_or_default()
}

fn energy_lines(r: &Results) -> String {
    let mut s = String::new();
    for (what, ours) in [("our gains", true), ("the paper's gains", false)] {
        let mut lines = Vec::new();
        for plant in PLANTS {
            for c in CONTROLLERS {
                let set = of(r, plant, c);
                lines.push(format!(
                    "{} on the {} plant: lowest energy with {}, lowest total variation of w_c with {}",
                    controller_label(c),
                    plant.name(),
                    lowest(&set, ours, |m| m.mechanical_energy_j.unwrap_or(f64::INFINITY)),
                    lowest(&set, ours, |m| m.tv_w)
                ));
            }
        }
        let _ =
            writeln!(s, "- The paper's energy and oscillation claims, with {what}: {}.", lines.join("; "));
    }
    s
}

fn plant_gap_line(r: &Results) -> String {
    let gap = r
        .configs
        .iter()
        .filter(|c| c.key.plant == PlantKind::Dynamic)
        .filter_map(|c| {
            let k = r.get(Config { plant: PlantKind::Kinematic, ..c.key })?;
            let (d, i) = (c.with_paper_gains.itse_control, k.with_paper_gains.itse_control);
            Some(100.0 * (d - i).abs() / i.max(1e-12))
        })
        .fold(0.0, f64::max);
    format!(
        "- With the paper's gains, J on the dynamic plant (K = 50 1/s) differs from J on the ideal kinematic plant by up to {gap:.0} %: the velocity loop, which the paper does not give, moves the numbers by that much on its own.\n"
    )
}

/// The findings, in the report's order.
pub(super) fn findings(r: &Results) -> String {
    let failed: u64 = r.configs.iter().map(|c| c.tuned.failed_runs).sum();
    [
        winners(r, "Lowest J on the control error (the paper's J), with our tuned gains", |c| {
            c.with_our_gains.itse_control
        }),
        winners(
            r,
            "Lowest J on the tracking error (against the reference robot's own pose), with our tuned gains",
            |c| c.with_our_gains.itse_tracking,
        ),
        winners(r, "Lowest J on the control error with the paper's published gains", |c| {
            c.with_paper_gains.itse_control
        }),
        convergence_line(r),
        tuning_line(r),
        energy_lines(r),
        format!(
            "- Runs that the tunings counted as failed (diverged, or commands beyond the bound): {failed}.\n"
        ),
        plant_gap_line(r),
    ]
    .concat()
}
