//! `REPORT.md` of `waylay reproduce`: the paper's tables beside ours, and what differs.

mod findings;

use super::results::{tuned_gains, ConfigResult, Results};
use crate::export::table::{markdown, num};
use findings::findings;
use std::fmt::Write;
use waylay_core::ControllerKind;

fn pct(v: Option<f64>) -> String {
    match v {
        Some(v) => format!("{v:+.0} %"),
        None => "-".into(),
    }
}

/// The two tuned gains of a configuration, in the order the controller tunes them.
fn gains(c: &ConfigResult) -> [f64; 2] {
    let v: Vec<f64> = tuned_gains(c).into_iter().map(|(_, v)| v).collect();
    [v.first().copied().unwrap_or(f64::NAN), v.get(1).copied().unwrap_or(f64::NAN)]
}

/// The paper's name of a controller.
fn controller_label(c: ControllerKind) -> &'static str {
    match c {
        ControllerKind::SlidingMode => "FOSMC",
        ControllerKind::Backstepping => "backstepping",
        ControllerKind::Kanayama => "Kanayama",
        ControllerKind::Mpc => "MPC",
    }
}

fn gains_table(r: &Results, controller: ControllerKind, names: [&str; 2]) -> String {
    let rows: Vec<Vec<String>> = r
        .configs
        .iter()
        .filter(|c| c.key.controller == controller)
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
                controller_label(c.key.controller).into(),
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
                controller_label(x.key.controller).into(),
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
                controller_label(c.key.controller).into(),
                c.heading.clone(),
                c.plant.clone(),
                num(s.torque_energy, 1),
                num(s.mechanical_energy_j, 1),
                num(Some(s.tv_v), 2),
                num(Some(s.tv_w), 1),
                num(s.peak_torque_nm, 1),
                num(p.torque_energy, 1),
                num(p.mechanical_energy_j, 1),
                num(Some(p.tv_v), 2),
                num(Some(p.tv_w), 1),
                num(p.peak_torque_nm, 1),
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
        gains_table(r, ControllerKind::SlidingMode, ["g1", "g2"])
    );
    let _ = writeln!(
        s,
        "## Table 6: backstepping gains and J_ITSE\n\n{}",
        gains_table(r, ControllerKind::Backstepping, ["A", "B = D"])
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
    let _ = writeln!(
        s,
        "## Beyond the paper: theta_TVR against the classical anchors\n\nThe interception heading beside pure pursuit (theta_PP) and proportional navigation (theta_PN), each with each controller, every pair tuned with the same budget (a swarm of 10 for 15 iterations; 4 for 3 when quick) on the same cost, the tracking ITSE, on the dynamic plant. The MPC runs at 50 Hz.\n\n{}",
        super::anchors::section(&r.anchors)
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
