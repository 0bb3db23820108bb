//! `waylay simulate FILE`: one run, a summary table, and on request the trace, summary and figures.

use crate::error::CliResult;
use crate::export::csv::{write_trace, TraceTable};
use crate::export::figures::{run_figures, Format, Run};
use crate::export::{json, mcap, table};
use crate::output::OutDir;
use crate::runner::{run_traced, run_watched};
use crate::say;
use crate::settings::load;
use std::path::{Path, PathBuf};
use waylay_core::sim::{RunSummary, Trace};
use waylay_scenario::ScenarioFile;

/// Writes the trace, summary and figures of one run into `dir`; returns the final paths.
fn write_run(
    dir: &OutDir,
    format: Format,
    file: &ScenarioFile,
    summary: &RunSummary,
    trace: &Trace<f64>,
) -> CliResult<Vec<PathBuf>> {
    write_trace(&dir.path("trace.csv"), trace)?;
    json::write(&dir.path("summary.json"), summary)?;
    let t = TraceTable::from_trace(trace);
    let title = format!("{}: {}, {}", file.title(), summary.controller, summary.strategy);
    let run = Run { label: summary.strategy.clone(), table: &t, convergence: summary.convergence_control_s };
    let figs = run_figures(&dir.root(), format, "", &title, &[run])?;
    let mut written = vec![dir.target().join("trace.csv"), dir.target().join("summary.json")];
    written.extend(figs.iter().map(|f| dir.target().join(f)));
    Ok(written)
}

/// The command; `mcap_out` records the run there as ROS 2 messages.
pub fn run(
    path: &Path,
    out: Option<&Path>,
    mcap_out: Option<&Path>,
    json_out: bool,
    format: Format,
) -> CliResult<()> {
    let file = load(path)?;
    crate::work::check("this run", 1.0, "run", waylay_core::sim::run_work(&file.scenario))?;
    if let Some(out) = out {
        OutDir::refuse_inside(out, path, "the scenario")?;
        if let Some(m) = mcap_out {
            OutDir::refuse_inside(out, m, "--mcap")?;
        }
    }
    if let Some(m) = mcap_out {
        mcap::check(m, path)?;
    }
    let dir = out.map(OutDir::prepare).transpose()?;
    let mut recording = mcap_out.map(|m| mcap::recorder(&file.scenario, m)).transpose()?;
    let (result, trace) = match &mut recording {
        Some(r) => run_watched(&file.scenario, file.trace_decimation, r)?,
        None => run_traced(&file.scenario, file.trace_decimation)?,
    };
    if let (Some(m), Some(r)) = (mcap_out, recording) {
        mcap::write(m, r)?;
    }
    let summary = RunSummary::new(&file.title(), &file.scenario, &result.metrics);
    if json_out {
        say!("{}", json::to_text(&summary)?);
    } else {
        say!("{}\n", file.title());
        crate::output::say(&table::summary_table(std::slice::from_ref(&summary)))?;
        if table::robot_matters(&file.scenario) {
            say!("\nthe robot's own state:\n");
            crate::output::say(&table::robot_table(std::slice::from_ref(&summary)))?;
        }
    }
    if let (Some(m), false) = (mcap_out, json_out) {
        say!("\nwrote {}", m.display());
    }
    let Some(dir) = dir else { return Ok(()) };
    let written = write_run(&dir, format, &file, &summary, &trace)?;
    dir.commit()?;
    if !json_out {
        say!();
        for w in written {
            say!("wrote {}", w.display());
        }
    }
    Ok(())
}
