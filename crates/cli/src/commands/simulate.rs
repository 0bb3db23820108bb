//! `waylay simulate FILE`: one run, a summary table, and on request the trace, summary and figures.

use crate::error::{CliError, CliResult};
use crate::output::{trace_csv, write_atomic, write_json, OutDir, RunSummary, TraceTable};
use crate::plots::{run_figures, Run};
use crate::say;
use crate::table::{markdown, num};
use std::path::{Path, PathBuf};
use waylay_core::sim::{Scenario, Simulation, Trace};
use waylay_scenario::{load, ScenarioFile};

/// Runs `scenario` with a trace.
pub fn run_traced(
    scenario: &Scenario<f64>,
    decimation: usize,
) -> CliResult<(waylay_core::sim::RunResult<f64>, Trace<f64>)> {
    let sim = Simulation::new(scenario.clone()).map_err(|e| CliError::Input(e.to_string()))?;
    sim.run_traced(decimation).map_err(|e| CliError::Run(format!("the run failed: {e}")))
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
                num(Some(s.torque_energy), 1),
                num(Some(s.mechanical_energy_j), 2),
                num(Some(s.tv_v), 2),
                num(Some(s.tv_w), 2),
                num(Some(s.peak_torque_nm), 2),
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

/// Writes the trace, summary and figures of one run into `dir`; returns the final paths.
pub fn write_run(
    dir: &OutDir,
    file: &ScenarioFile,
    summary: &RunSummary,
    trace: &Trace<f64>,
) -> CliResult<Vec<PathBuf>> {
    write_atomic(&dir.path("trace.csv"), trace_csv(trace).as_bytes())?;
    write_json(&dir.path("summary.json"), summary)?;
    let table = TraceTable::from_trace(trace);
    let title = format!("{}: {}, {}", file.title(), summary.controller, summary.strategy);
    let run =
        Run { label: summary.strategy.clone(), table: &table, convergence: summary.convergence_control_s };
    let figs = run_figures(&dir.path(""), "", &title, &[run])?;
    let mut written = vec![dir.target().join("trace.csv"), dir.target().join("summary.json")];
    written.extend(figs.iter().map(|f| dir.target().join(f)));
    Ok(written)
}

/// The command.
pub fn run(file: &Path, out: Option<&Path>, json: bool) -> CliResult<()> {
    let f = load(file)?;
    let dir = out.map(OutDir::prepare).transpose()?;
    let (result, trace) = run_traced(&f.scenario, f.trace_decimation)?;
    let summary = RunSummary::new(&f.title(), &f.scenario, &result.metrics);
    if json {
        say!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::run)?);
    } else {
        say!("{}\n", f.title());
        crate::output::say(&summary_table(std::slice::from_ref(&summary)))?;
    }
    if let Some(dir) = dir {
        let written = write_run(&dir, &f, &summary, &trace)?;
        dir.commit()?;
        if !json {
            say!();
            for w in written {
                say!("wrote {}", w.display());
            }
        }
    }
    Ok(())
}
