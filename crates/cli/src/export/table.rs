//! Plain-text tables in Markdown form: aligned in a terminal, rendered in a report.

use waylay_core::sim::RunSummary;

/// A Markdown table with aligned columns.
pub fn markdown(headers: &[&str], rows: &[Vec<String>]) -> String {
    let n = headers.len();
    let mut widths: Vec<usize> = headers.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| {
        let mut s = String::from("|");
        for (i, c) in cells.iter().enumerate().take(n) {
            let pad = widths.get(i).copied().unwrap_or(0).saturating_sub(c.chars().count());
            s.push(' ');
            s.push_str(c);
            s.push_str(&" ".repeat(pad));
            s.push_str(" |");
        }
        s
    };
    let mut out = line(headers.iter().map(|h| h.to_string()).collect());
    out.push('\n');
    out.push('|');
    for w in &widths {
        out.push_str(&"-".repeat(w + 2));
        out.push('|');
    }
    out.push('\n');
    for r in rows {
        out.push_str(&line(r.clone()));
        out.push('\n');
    }
    out
}

/// A number with `digits` decimals; `-` for none (a convergence that did not happen), and a
/// non-finite number as itself (`NaN`, `inf`), never as `-`.
pub fn num(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        Some(v) => format!("{v}"),
        None => "-".into(),
    }
}

/// A number with `digits` decimals, or `n/a` where the metric does not apply (a torque of a
/// plant without torques).
pub fn applicable(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "n/a".into(), |v| num(Some(v), digits))
}

/// A number with no decimals from 100 up, and with three significant digits below (a sub-joule
/// energy is `0.0123`, not `0`); `-` for none, a non-finite number as itself.
pub fn significant(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() && v != 0.0 && v.abs() < 100.0 => {
            let decimals = (2.0 - v.abs().log10().floor()).clamp(0.0, 15.0) as usize;
            format!("{v:.decimals$}")
        }
        Some(v) if v.is_finite() => format!("{v:.0}"),
        other => num(other, 0),
    }
}

/// Whether a run of `s` has a robot whose own limits or loop are worth a table of their own:
/// one with limits, or a servo (the paper's robot has none).
pub fn robot_matters(s: &waylay_core::sim::Scenario<f64>) -> bool {
    let l = &s.closed_loop.limits;
    let m = &l.motion;
    let any = [l.torque, l.wheel_speed, m.v, m.w, m.accel, m.alpha].iter().any(Option::is_some);
    any || s.closed_loop.plant_kind == waylay_core::sim::PlantKind::Servo
}

/// What the robot itself did in each run: its true peaks (not its commands) and the share of
/// the steps in which each of its limits acted.
pub fn robot_table(rows: &[RunSummary]) -> String {
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|s| {
            let active: Vec<String> = s
                .limited
                .named()
                .iter()
                .filter(|(_, share)| *share > 0.0)
                .map(|(name, share)| format!("{name} {}", significant(Some(100.0 * share))) + " %")
                .collect();
            vec![
                s.controller.clone(),
                s.strategy.clone(),
                num(Some(s.peak_wheel_speed_radps), 2),
                num(Some(s.peak_speed_mps), 3),
                num(Some(s.peak_turn_rate_radps), 3),
                num(Some(s.peak_accel_mps2), 2),
                num(Some(s.peak_angular_accel_radps2), 2),
                if active.is_empty() { "none".into() } else { active.join(", ") },
            ]
        })
        .collect();
    let headers = [
        "controller",
        "heading",
        "peak wheel (rad/s)",
        "peak v (m/s)",
        "peak w (rad/s)",
        "peak v' (m/s^2)",
        "peak w' (rad/s^2)",
        "limits active (share of steps)",
    ];
    markdown(&headers, &body)
}

/// The summary table of one or more runs.
pub fn summary_table(rows: &[RunSummary]) -> String {
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|s| {
            vec![
                s.controller.clone(),
                s.strategy.clone(),
                s.plant.clone(),
                num(Some(s.itse_control), 4),
                num(Some(s.itse_tracking), 4),
                num(s.convergence_control_s, 3),
                num(s.convergence_tracking_s, 3),
                applicable(s.torque_energy, 1),
                applicable(s.mechanical_energy_j, 2),
                num(Some(s.tv_v), 2),
                num(Some(s.tv_w), 2),
                applicable(s.peak_torque_nm, 2),
            ]
        })
        .collect();
    markdown(
        &[
            "controller",
            "heading",
            "plant",
            "ITSE control",
            "ITSE tracking",
            "conv. control (s)",
            "conv. tracking (s)",
            "int T^2 dt",
            "energy (J)",
            "TV v_c",
            "TV w_c",
            "peak T (N m)",
        ],
        &body,
    )
}
