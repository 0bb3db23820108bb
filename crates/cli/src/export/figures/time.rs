//! Figs. 9-14: the posture errors and the control signals against time.
use super::*;
use crate::error::CliResult;
use std::path::Path;

/// Figs. 9-12: x_e, y_e and theta_e against time (the control error, the strategy's own, as the
/// paper plots; the tracking error with `tracking`), convergence times marked.
pub fn errors_figure(
    path: &Path,
    format: Format,
    title: &str,
    runs: &[Run<'_>],
    tracking: bool,
) -> CliResult<()> {
    let which = if tracking { "tracking" } else { "control" };
    render(path, format, (900, 900), |root| {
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
            let marks: Vec<Mark> = runs
                .iter()
                .enumerate()
                .filter_map(|(i, r)| {
                    let color = PALETTE[i % PALETTE.len()];
                    r.convergence.map(|t| Mark {
                        t,
                        color,
                        label: format!("{} converged ({t:.3} s)", r.label),
                    })
                })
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
pub fn controls_figure(path: &Path, format: Format, title: &str, runs: &[Run<'_>]) -> CliResult<()> {
    render(path, format, (900, 1000), |root| {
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
