//! `REPORT.md` of `waylay reproduce`: the paper's tables beside ours, and what differs.

use crate::commands::reproduce::{ConfigResult, Results};
use crate::table::{markdown, num};
use std::fmt::Write;

fn pct(v: Option<f64>) -> String {
    match v {
        Some(v) => format!("{v:+.0} %"),
        None => "-".into(),
    }
}

fn gains(c: &ConfigResult) -> [f64; 2] {
    let v: Vec<f64> = c.tuned.gains.values().copied().collect();
    // BTreeMap order: (a, bd) and (g1, g2) are both alphabetical already.
    [v.first().copied().unwrap_or(f64::NAN), v.get(1).copied().unwrap_or(f64::NAN)]
}

fn controller_label(c: &str) -> &'static str {
    if c == "sliding_mode" {
        "FOSMC"
    } else {
        "backstepping"
    }
}

fn gains_table(r: &Results, controller: &str, names: [&str; 2]) -> String {
    let rows: Vec<Vec<String>> = r
        .configs
        .iter()
        .filter(|c| c.controller == controller)
        .map(|c| {
            let g = gains(c);
            vec![
                c.heading.clone(),
                c.plant.clone(),
                format!("{:.4}, {:.4}", c.paper.gains[0], c.paper.gains[1]),
                num(Some(c.paper.j_itse), 4),
                format!("{:.4}, {:.4}", g[0], g[1]),
                num(Some(c.with_our_gains.itse_control), 4),
                pct(c.j_difference_pct),
                num(Some(c.with_our_gains.itse_tracking), 4),
                num(Some(c.with_paper_gains.itse_control), 4),
                num(Some(c.with_paper_gains.itse_tracking), 4),
                c.tuned.failed_runs.to_string(),
            ]
        })
        .collect();
    let ours = format!("ours: {}, {}", names[0], names[1]);
    let theirs = format!("paper: {}, {}", names[0], names[1]);
    markdown(
        &[
            "heading",
            "plant",
            &theirs,
            "paper J",
            &ours,
            "our J (control)",
            "J vs paper",
            "our J (tracking)",
            "J (control) at paper gains",
            "J (tracking) at paper gains",
            "failed runs in tuning",
        ],
        &rows,
    )
}

fn convergence_table(r: &Results) -> String {
    let rows: Vec<Vec<String>> = r
        .configs
        .iter()
        .map(|c| {
            vec![
                controller_label(&c.controller).into(),
                c.heading.clone(),
                c.plant.clone(),
                num(Some(c.paper.convergence_s), 1),
                num(c.with_our_gains.convergence_control_s, 3),
                pct(c.convergence_difference_pct),
                num(c.with_our_gains.convergence_tracking_s, 3),
                num(c.with_paper_gains.convergence_control_s, 3),
                num(c.with_paper_gains.convergence_tracking_s, 3),
            ]
        })
        .collect();
    markdown(
        &[
            "controller",
            "heading",
            "plant",
            "paper (s)",
            "ours, control (s)",
            "vs paper",
            "ours, tracking (s)",
            "paper gains, control (s)",
            "paper gains, tracking (s)",
        ],
        &rows,
    )
}

fn reductions_table(r: &Results) -> String {
    let rows: Vec<Vec<String>> = r
        .reductions
        .iter()
        .map(|x| {
            vec![
                controller_label(&x.controller).into(),
                format!("theta_TVR vs {}", x.versus),
                x.plant.clone(),
                format!("{:.2} %", x.paper_pct),
                x.control_pct.map_or("-".into(), |v| format!("{v:.1} %")),
                x.tracking_pct.map_or("-".into(), |v| format!("{v:.1} %")),
                x.control_pct_paper_gains.map_or("-".into(), |v| format!("{v:.1} %")),
            ]
        })
        .collect();
    markdown(
        &[
            "controller",
            "reduction",
            "plant",
            "paper",
            "ours, control",
            "ours, tracking",
            "paper gains, control",
        ],
        &rows,
    )
}

fn energy_table(r: &Results) -> String {
    let rows: Vec<Vec<String>> = r
        .configs
        .iter()
        .map(|c| {
            let s = &c.with_our_gains;
            let p = &c.with_paper_gains;
            vec![
                controller_label(&c.controller).into(),
                c.heading.clone(),
                c.plant.clone(),
                num(Some(s.torque_energy), 1),
                num(Some(s.mechanical_energy_j), 1),
                num(Some(s.tv_v), 2),
                num(Some(s.tv_w), 1),
                num(Some(s.peak_torque_nm), 1),
                num(Some(p.torque_energy), 1),
                num(Some(p.mechanical_energy_j), 1),
                num(Some(p.tv_v), 2),
                num(Some(p.tv_w), 1),
                num(Some(p.peak_torque_nm), 1),
            ]
        })
        .collect();
    markdown(
        &[
            "controller",
            "heading",
            "plant",
            "int T^2 dt",
            "energy (J)",
            "TV v_c (m/s)",
            "TV w_c (rad/s)",
            "peak T (N m)",
            "paper gains: int T^2 dt",
            "energy (J)",
            "TV v_c",
            "TV w_c",
            "peak T",
        ],
        &rows,
    )
}

/// Which heading has the lowest value of `metric` for each plant and controller.
fn winners(r: &Results, metric: impl Fn(&ConfigResult) -> f64) -> Vec<(String, String, String, f64)> {
    let mut out = Vec::new();
    for plant in ["dynamic", "kinematic"] {
        for controller in ["sliding_mode", "backstepping"] {
            let best = r
                .configs
                .iter()
                .filter(|c| c.plant == plant && c.controller == controller)
                .min_by(|a, b| metric(a).total_cmp(&metric(b)));
            if let Some(b) = best {
                out.push((
                    plant.to_string(),
                    controller_label(controller).to_string(),
                    b.heading.clone(),
                    metric(b),
                ));
            }
        }
    }
    out
}

fn findings(r: &Results) -> String {
    let mut s = String::new();
    let say = |s: &mut String, title: &str, w: Vec<(String, String, String, f64)>| {
        let _ = writeln!(s, "- {title}:");
        for (plant, controller, heading, v) in w {
            let _ = writeln!(s, "  - {controller}, {plant} plant: {heading} ({v:.4})");
        }
    };
    say(
        &mut s,
        "Lowest J on the control error (the paper's J), with our tuned gains",
        winners(r, |c| c.with_our_gains.itse_control),
    );
    say(
        &mut s,
        "Lowest J on the tracking error (against the reference robot's own pose), with our tuned gains",
        winners(r, |c| c.with_our_gains.itse_tracking),
    );
    say(
        &mut s,
        "Lowest J on the control error with the paper's published gains",
        winners(r, |c| c.with_paper_gains.itse_control),
    );
    let tvr_faster = r.reductions.iter().filter(|x| x.control_pct.is_some_and(|v| v > 0.0)).count();
    let defined = r.reductions.iter().filter(|x| x.control_pct.is_some()).count();
    let _ = writeln!(
        s,
        "- theta_TVR converges faster than the classical heading (control error, our gains) in {tvr_faster} of the {defined} comparisons where both converge ({} comparisons in all; the rest have a heading that does not converge within the horizon).",
        r.reductions.len()
    );
    let worse: Vec<String> = r
        .configs
        .iter()
        .filter(|c| c.with_our_gains.itse_control > c.with_paper_gains.itse_control)
        .map(|c| {
            format!(
                "{} {} on the {} plant ({:.4} against {:.4})",
                controller_label(&c.controller),
                c.heading,
                c.plant,
                c.with_our_gains.itse_control,
                c.with_paper_gains.itse_control
            )
        })
        .collect();
    if worse.is_empty() {
        let _ = writeln!(
            s,
            "- Our tuning reaches a J at most the one the paper's gains give, in every configuration."
        );
    } else {
        let _ = writeln!(
            s,
            "- Our tuning ends with a higher J than the paper's own gains give under our conventions in: {}. The swarm stalled in a local minimum there (one seed, MATLAB's default swarm).",
            worse.join("; ")
        );
    }
    for (what, pick) in [("our gains", true), ("the paper's gains", false)] {
        let mut lines = Vec::new();
        for plant in ["dynamic", "kinematic"] {
            for controller in ["sliding_mode", "backstepping"] {
                let set: Vec<&ConfigResult> =
                    r.configs.iter().filter(|c| c.plant == plant && c.controller == controller).collect();
                let run = |c: &ConfigResult| {
                    if pick {
                        c.with_our_gains.clone()
                    } else {
                        c.with_paper_gains.clone()
                    }
                };
                let lowest = |f: &dyn Fn(&crate::output::RunSummary) -> f64| {
                    set.iter()
                        .min_by(|a, b| f(&run(a)).total_cmp(&f(&run(b))))
                        .map(|c| c.heading.clone())
                        .unwrap_or_default()
                };
                lines.push(format!(
                    "{} on the {plant} plant: lowest energy with {}, lowest total variation of w_c with {}",
                    controller_label(controller),
                    lowest(&|m| m.mechanical_energy_j),
                    lowest(&|m| m.tv_w)
                ));
            }
        }
        let _ =
            writeln!(s, "- The paper's energy and oscillation claims, with {what}: {}.", lines.join("; "));
    }
    let failed: u64 = r.configs.iter().map(|c| c.tuned.failed_runs).sum();
    let _ = writeln!(
        s,
        "- Runs that the tunings counted as failed (diverged, or commands beyond the bound): {failed}."
    );
    let mut gap = Vec::new();
    for c in r.configs.iter().filter(|c| c.plant == "dynamic") {
        if let Some(k) = r
            .configs
            .iter()
            .find(|k| k.plant == "kinematic" && k.controller == c.controller && k.heading == c.heading)
        {
            gap.push(
                100.0 * (c.with_paper_gains.itse_control - k.with_paper_gains.itse_control).abs()
                    / k.with_paper_gains.itse_control.max(1e-12),
            );
        }
    }
    let max_gap = gap.iter().copied().fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "- With the paper's gains, J on the dynamic plant (K = 50 1/s) differs from J on the ideal kinematic plant by up to {max_gap:.0} %: the velocity loop, which the paper does not give, moves the numbers by that much on its own."
    );
    s
}

/// The whole report.
pub fn render(r: &Results) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Reproduction of Ben Hadj Mohamed et al. (2026)\n");
    let _ = writeln!(
        s,
        "Produced by `{}`{}. Every number below is in `results.json` beside this file. The paper's values are those of its Tables 3-6 (Table 4 and Table 6 titles swapped, as docs/CONVENTIONS.md says).\n",
        r.command,
        if r.quick { " (quick: shorter horizon and smaller swarm; for tests, not for conclusions)" } else { "" }
    );
    let _ = writeln!(s, "## What was found\n\n{}", findings(r));
    let _ = writeln!(s, "## Conventions\n");
    for c in &r.conventions {
        let _ = writeln!(s, "- {c}");
    }
    let _ = writeln!(
        s,
        "\n## Table 3: FOSMC gains and J_ITSE\n\n{}",
        gains_table(r, "sliding_mode", ["g1", "g2"])
    );
    let _ = writeln!(
        s,
        "## Table 6: backstepping gains and J_ITSE\n\n{}",
        gains_table(r, "backstepping", ["A", "B = D"])
    );
    let _ = writeln!(s, "## Table 5: convergence times\n\n{}", convergence_table(r));
    let _ = writeln!(s, "## Table 4: time reduction of theta_TVR\n\n{}", reductions_table(r));
    let _ = writeln!(
        s,
        "## What the paper claims but does not quantify: energy and oscillation\n\nOur gains (left) and the paper's (right).\n\n{}",
        energy_table(r)
    );
    let _ = writeln!(
        s,
        "## Why our numbers differ from the paper's\n\nThe paper does not give its dynamic controller, its integration, the interceptor speed it uses in eq. 15 at rest, what it does near the target, nor whether its J uses each heading's own theta_e. Each of these is a convention above, and each moves the numbers: the dynamic and kinematic plants bracket the velocity loop; the control and tracking errors bracket the definition of J; the published gains are run as they are, so the gap between the paper's J and ours at the paper's gains measures the conventions alone, while the gap at our gains adds the tuning (seed, swarm, stall rule). The conventions were fixed before the runs and not tuned to match the paper.\n"
    );
    let _ = writeln!(s, "## Figures\n");
    for (n, f, what) in [
        (7, "fig07-sliding_mode-xy.svg", "X-Y plane, FOSMC"),
        (8, "fig08-backstepping-xy.svg", "X-Y plane, backstepping"),
        (9, "fig09-sliding_mode-errors.svg", "posture error, FOSMC"),
        (10, "fig10-backstepping-errors.svg", "posture error, backstepping"),
        (11, "fig11-sliding_mode-errors-zoom.svg", "posture error (first 2 s), FOSMC"),
        (12, "fig12-backstepping-errors-zoom.svg", "posture error (first 2 s), backstepping"),
        (13, "fig13-sliding_mode-controls.svg", "controller output, FOSMC"),
        (14, "fig14-backstepping-controls.svg", "controller output, backstepping"),
    ] {
        let _ = writeln!(s, "- Fig. {n}, {what}: [figures/{f}](figures/{f})");
    }
    let _ = writeln!(s, "- PSO convergence of the twelve tunings: [dynamic plant](figures/pso-dynamic.svg), [kinematic plant](figures/pso-kinematic.svg)");
    s
}
