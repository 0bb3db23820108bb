//! `waylay simulate FILE`: one run, a summary table, and on request the trace, summary and figures.

use crate::convert::{load, Loaded};
use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, trace_csv, write_atomic, write_json, RunSummary, TraceTable};
use crate::plots::{run_figures, Run};
use crate::table::{markdown, num};
use std::path::{Path, PathBuf};
use waylay_core::sim::{Scenario, Simulation, Trace};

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

/// Writes the trace, summary and figures of one run into `dir`.
pub fn write_run(
    dir: &Path,
    loaded: &Loaded,
    summary: &RunSummary,
    trace: &Trace<f64>,
) -> CliResult<Vec<PathBuf>> {
    ensure_dir(dir)?;
    write_atomic(&dir.join("trace.csv"), trace_csv(trace).as_bytes())?;
    write_json(&dir.join("summary.json"), summary)?;
    let table = TraceTable::from_trace(trace);
    let title = format!("{}: {}, {}", loaded.title(), summary.controller, summary.strategy);
    let run =
        Run { label: summary.strategy.clone(), table: &table, convergence: summary.convergence_control_s };
    let figs = run_figures(dir, "", &title, &[run])?;
    let mut written = vec![dir.join("trace.csv"), dir.join("summary.json")];
    written.extend(figs.iter().map(|f| dir.join(f)));
    Ok(written)
}

/// The command.
pub fn run(file: &Path, out: Option<&Path>, json: bool) -> CliResult<()> {
    let loaded = load(file)?;
    let (result, trace) = run_traced(&loaded.scenario, loaded.file.simulation.trace_decimation)?;
    let summary = RunSummary::new(&loaded.title(), &loaded.scenario, &result.metrics);
    if json {
        println!("{}", serde_json::to_string_pretty(&summary).map_err(CliError::run)?);
    } else {
        println!("{}\n", loaded.title());
        print!("{}", summary_table(std::slice::from_ref(&summary)));
    }
    if let Some(dir) = out {
        let written = write_run(dir, &loaded, &summary, &trace)?;
        if !json {
            println!();
            for w in written {
                println!("wrote {}", w.display());
            }
        }
    }
    Ok(())
}
