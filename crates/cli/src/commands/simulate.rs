//! `waylay simulate FILE`: one run, a summary table, and on request the trace, summary and figures.

use crate::error::CliResult;
use crate::export::csv::{write_trace, TraceTable};
use crate::export::figures::{run_figures, Format, Run};
use crate::export::{json, mcap, table};
use crate::invocation::Invocation;
use crate::output::OutDir;
use crate::runner::{run_traced, run_watched};
use crate::say;
use std::path::PathBuf;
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

/// `waylay simulate`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// Write trace.csv, summary.json and the figures (SVG) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record the run here as an MCAP file of ROS 2 messages (/odom, /cmd_vel, /target/odom,
    /// /tf, /reference, /interception) for Foxglove or ros2 bag.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// Print the summary as JSON (stable keys) instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The command; `--mcap` records the run there as ROS 2 messages.
pub fn run(inv: &Invocation, args: &SimulateArgs) -> CliResult<()> {
    let (path, mcap_out, json_out, format) =
        (args.file.as_path(), args.mcap.as_deref(), args.json, inv.format());
    let file = inv.load(path)?;
    crate::work::check("this run", 1.0, "run", waylay_core::sim::run_work(&file.scenario))?;
    let inputs = [(path, "the scenario")].into_iter().chain(mcap_out.map(|m| (m, "--mcap")));
    let output = inv.output(args.out.as_deref(), inputs)?;
    if let Some(m) = mcap_out {
        mcap::check(m, path)?;
    }
    let dir = output.prepare()?;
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
