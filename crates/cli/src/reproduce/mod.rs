//! `waylay reproduce`: the paper's six PSO tunings on its circle, on the dynamic plant (K = 50)
//! and on the ideal kinematic plant, simulated with our gains and with the published ones, and
//! written as a report side by side with the paper's Tables 3-6, with the figures of Figs. 7-14.
//!
//! `paper` is the paper's side, `results` what we found, `report` the REPORT.md, `figures` the
//! figures; this module runs the configurations.

pub mod anchors;
pub mod figures;
pub mod paper;
pub mod report;
pub mod results;

use crate::error::{CliError, CliResult};
use crate::export::csv::TraceTable;
use crate::export::json;
use crate::invocation::Invocation;
use crate::output::write_atomic;
use crate::runner::{progress_bar, run_traced, tune_once};
use crate::say;
use figures::{write_figures, Traces};
use paper::{conventions, paper_row};
use results::{reductions, Config, ConfigResult, Results, TuneOutcome, CONTROLLERS, PLANTS};
use std::collections::BTreeMap;
use std::path::PathBuf;
use waylay_core::sim::{relative_difference, RunSummary, Scenario};
use waylay_core::{Controller, HeadingKind};
use waylay_scenario::{load_str, ScenarioFile};

/// The paper's scenario file, shipped in `scenarios/`.
const PAPER: &str = include_str!("../../../../scenarios/paper-circle.toml");

fn base_file(quick: bool) -> CliResult<ScenarioFile> {
    let mut f = load_str("scenarios/paper-circle.toml", PAPER)
        .map_err(|e| CliError::Run(format!("the shipped paper scenario: {e}")))?;
    // Each controller's own defaults: (g1, g2) or (A, B = D), both in [0.1, 100].
    f.tune.params.clear();
    // The paper ran MATLAB's particleswarm, whose default has no local polish (HybridFcn).
    f.tune.polish = None;
    if quick {
        f.scenario.closed_loop.horizon = 4.0;
        f.tune.swarm.swarm_size = Some(8);
        f.tune.swarm.max_iterations = Some(10);
    }
    Ok(f)
}

/// One configuration: tuned, then run with our gains and with the paper's.
fn reproduce_one(file: &ScenarioFile, key: Config) -> CliResult<(ConfigResult, TraceTable)> {
    let Config { plant, controller: kind, heading } = key;
    let paper = paper_row(kind, heading)
        .ok_or_else(|| CliError::run(format!("the paper has no {} with {}", kind.name(), heading.name())))?;
    let mut at_paper: Scenario<f64> = file.scenario.clone();
    at_paper.closed_loop.plant_kind = plant;
    at_paper.closed_loop.controller = Controller::paper_tuned(kind, heading);
    at_paper.closed_loop.strategy = file.strategy(heading);
    let obj = file.objective(&at_paper)?;
    let hidden = indicatif::ProgressBar::hidden();
    let tuned = tune_once(file, &at_paper, &obj, &hidden)?;
    let (ours, trace) = run_traced(&tuned.scenario, file.trace_decimation)?;
    let (theirs, _) = run_traced(&at_paper, file.trace_decimation)?;
    let with_our_gains = RunSummary::new(&file.title(), &tuned.scenario, &ours.metrics);
    let with_paper_gains = RunSummary::new(&file.title(), &at_paper, &theirs.metrics);
    let result = ConfigResult {
        key,
        plant: plant.name().into(),
        controller: kind.name().into(),
        heading: heading.symbol().into(),
        paper,
        tuned: TuneOutcome {
            gains: results::gains_of(&tuned.scenario.closed_loop.controller).into_iter().collect(),
            best_cost: tuned.report.best_cost,
            iterations: tuned.report.iterations,
            evaluations: tuned.report.evaluations,
            stop_reason: tuned.report.stop_reason.describe().into(),
            failed_runs: tuned.report.failed_runs,
            best_history: tuned.report.best_history.clone(),
        },
        j_difference_pct: relative_difference(with_our_gains.itse_control, paper.j_itse),
        convergence_difference_pct: with_our_gains
            .convergence_control_s
            .and_then(|t| relative_difference(t, paper.convergence_s)),
        with_our_gains,
        with_paper_gains,
    };
    Ok((result, TraceTable::from_trace(&trace)))
}

/// `waylay reproduce`'s own arguments.
#[derive(clap::Args, Debug)]
pub struct ReproduceArgs {
    /// Where to write REPORT.md, results.json and figures/ (a new folder, or an earlier output).
    #[arg(long, default_value = "reproduction")]
    pub out: PathBuf,
    /// A smaller swarm and a 4 s horizon (for tests).
    #[arg(long)]
    pub quick: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The command. It reads no scenario file, and its report links SVG figures: `--set` and
/// `--png` do not apply.
pub fn run(inv: &Invocation, args: &ReproduceArgs) -> CliResult<()> {
    let (out, quick, quiet) = (args.out.as_path(), args.quick, args.quiet);
    let file = base_file(quick)?;
    let dir = inv.folder(out, [])?.prepare()?;
    std::fs::create_dir_all(dir.path("figures")).map_err(|e| CliError::io(out, e))?;
    let mut configs = Vec::new();
    let mut traces: Traces = BTreeMap::new();
    let bar = progress_bar(12, quiet, "reproducing");
    for plant in PLANTS {
        for controller in CONTROLLERS {
            for heading in HeadingKind::PAPER {
                let key = Config { plant, controller, heading };
                let (config, table) = reproduce_one(&file, key)?;
                traces.insert(key, table);
                configs.push(config);
                bar.inc(1);
            }
        }
    }
    bar.finish_and_clear();
    let bar = progress_bar(12, quiet, "the classical anchors");
    let anchors = anchors::run(&file, quick, || bar.inc(1))?;
    bar.finish_and_clear();
    let reductions = reductions(&configs);
    let results = Results {
        command: format!("waylay reproduce{} --out {}", if quick { " --quick" } else { "" }, out.display()),
        quick,
        horizon_s: file.scenario.closed_loop.horizon,
        swarm_size: file.tune.swarm.swarm_size_for(2),
        seed: file.tune.seed,
        conventions: conventions(&file),
        configs,
        reductions,
        anchors,
    };
    write_figures(&dir.root(), &results, &traces)?;
    json::write(&dir.path("results.json"), &results)?;
    write_atomic(&dir.path("REPORT.md"), report::render(&results).as_bytes())?;
    dir.commit()?;
    if !quiet {
        say!("wrote {}", out.join("REPORT.md").display());
        say!("wrote {}", out.join("results.json").display());
        say!("wrote {} figures in {}", 10, out.join("figures").display());
    }
    Ok(())
}
