//! `waylay compare FILE`: every heading strategy against every controller, as the paper's
//! Tables 3-6 (gains, ITSE, convergence, time reductions, energy, total variation).

use crate::error::CliResult;
use crate::export::csv::TraceTable;
use crate::export::figures::{run_figures, Run};
use crate::export::json;
use crate::export::table::{markdown, num, robot_matters, robot_table, summary_table};
use crate::invocation::Invocation;
use crate::runner::{progress_bar, run_traced, tune_once};
use crate::say;
use serde::Serialize;
use std::path::PathBuf;
use waylay_core::sim::{run_work, table4, RunSummary, Scenario};
use waylay_core::{ControllerKind, HeadingKind};
use waylay_scenario::ScenarioFile;

/// The time reduction of the interception heading against a classical one (Table 4).
#[derive(Clone, Debug, Serialize)]
pub struct Reduction {
    /// Controller.
    pub controller: String,
    /// The classical heading.
    pub versus: String,
    /// On the tracking error's convergence time (%), null when either did not converge.
    pub tracking_pct: Option<f64>,
    /// On the control error's convergence time (%).
    pub control_pct: Option<f64>,
}

/// The compare output (`compare.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// Scenario title.
    pub scenario: String,
    /// Whether each configuration was tuned first.
    pub tuned: bool,
    /// One row per controller and strategy.
    pub runs: Vec<RunSummary>,
    /// Time reductions of theta_TVR.
    pub reductions: Vec<Reduction>,
}

/// One controller and heading's run and trace.
struct PairRun {
    controller: ControllerKind,
    heading: HeadingKind,
    summary: RunSummary,
    table: TraceTable,
}

/// The file's scenario with controller `c` and heading `h`.
fn pair_scenario(file: &ScenarioFile, c: ControllerKind, h: HeadingKind) -> Scenario<f64> {
    let mut scenario = file.scenario.clone();
    scenario.closed_loop.controller = file.controller(c);
    scenario.closed_loop.strategy = file.strategy(h);
    scenario
}

/// The most work the pairs take: each run, and with `tune` each pair's tuning.
fn work_of(
    file: &ScenarioFile,
    pairs: &[(ControllerKind, HeadingKind)],
    tune: bool,
) -> CliResult<(f64, f64)> {
    let mut runs = 0.0;
    let mut steps = 0.0;
    for &(c, h) in pairs {
        let scenario = pair_scenario(file, c, h);
        let (evaluations, per) =
            if tune { crate::work::tuning(file, &file.objective(&scenario)?) } else { (0.0, 0.0) };
        runs += 1.0 + evaluations;
        steps += run_work(&scenario) + evaluations * per;
    }
    Ok((runs, if runs > 0.0 { steps / runs } else { 0.0 }))
}

fn run_one(
    file: &ScenarioFile,
    c: ControllerKind,
    h: HeadingKind,
    tune: bool,
    quiet: bool,
) -> CliResult<PairRun> {
    let mut scenario = pair_scenario(file, c, h);
    if tune {
        // Each controller over its own parameters: the file's tune.params for its own kind.
        let obj = file.objective(&scenario)?;
        let bar = progress_bar(0, quiet, &format!("{} {}", c.name(), h.symbol()));
        scenario = tune_once(file, &scenario, &obj, &bar)?.scenario;
    }
    let (result, trace) = run_traced(&scenario, file.trace_decimation)?;
    Ok(PairRun {
        controller: c,
        heading: h,
        summary: RunSummary::new(&file.title(), &scenario, &result.metrics),
        table: TraceTable::from_trace(&trace),
    })
}

/// Table 4 for each controller that ran theta_TVR and a classical heading.
fn reductions(runs: &[PairRun]) -> Vec<Reduction> {
    let summary_of = |c: ControllerKind, h: HeadingKind| {
        runs.iter().find(|r| r.controller == c && r.heading == h).map(|r| &r.summary)
    };
    ControllerKind::ALL
        .into_iter()
        .flat_map(|c| {
            table4(|h| summary_of(c, h)).into_iter().map(move |r| Reduction {
                controller: c.name().into(),
                versus: r.versus.symbol().into(),
                tracking_pct: r.tracking_pct,
                control_pct: r.control_pct,
            })
        })
        .collect()
}

fn print_comparison(c: &Comparison, robot: bool) -> CliResult<()> {
    say!("{}{}\n", c.scenario, if c.tuned { " (each configuration tuned first)" } else { "" });
    crate::output::say(&summary_table(&c.runs))?;
    if robot {
        say!("\nthe robot's own state:\n");
        crate::output::say(&robot_table(&c.runs))?;
    }
    say!("\ngains:");
    for r in &c.runs {
        let g: Vec<String> = r.gains.iter().map(|(k, v)| format!("{k} = {v:.4}")).collect();
        say!("  {} {}: {}", r.controller, r.strategy, g.join(", "));
    }
    say!("\ntime reduction of theta_TVR (Table 4):");
    let rows: Vec<Vec<String>> = c
        .reductions
        .iter()
        .map(|r| vec![r.controller.clone(), r.versus.clone(), num(r.tracking_pct, 1), num(r.control_pct, 1)])
        .collect();
    crate::output::say(&markdown(&["controller", "versus", "tracking error (%)", "control error (%)"], &rows))
}

/// `waylay compare`'s own arguments.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct CompareArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// Tune each configuration first (with the `[tune]` section).
    #[arg(long)]
    pub tune: bool,
    /// Write compare.json and overlaid figures here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the comparison as JSON.
    #[arg(long)]
    pub json: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
    /// Only these controllers, comma-separated (default: all).
    #[arg(long, value_delimiter = ',', value_parser = controller_kind)]
    pub controllers: Vec<ControllerKind>,
    /// Only these headings, comma-separated (default: all).
    #[arg(long, value_delimiter = ',', value_parser = heading_kind)]
    pub headings: Vec<HeadingKind>,
}

/// A controller's name as in scenario files (`--controllers`).
fn controller_kind(name: &str) -> Result<ControllerKind, String> {
    ControllerKind::from_name(name)
        .ok_or_else(|| format!("{name:?} is not accepted: expected {}", ControllerKind::NAMES.join(", ")))
}

/// A heading's name as in scenario files (`--headings`).
fn heading_kind(name: &str) -> Result<HeadingKind, String> {
    HeadingKind::from_name(name)
        .ok_or_else(|| format!("{name:?} is not accepted: expected {}", HeadingKind::NAMES.join(", ")))
}

/// `chosen`, or every kind when it is empty, in the order of `all`.
fn selected<K: Copy + PartialEq>(all: &[K], chosen: &[K]) -> Vec<K> {
    all.iter().copied().filter(|k| chosen.is_empty() || chosen.contains(k)).collect()
}

/// Runs (and tunes) every selected pair; while tuning, a line per pair on standard error with
/// the time left, unless `--quiet` asks for silence away from a terminal.
fn run_all(file: &ScenarioFile, args: &CompareArgs) -> CliResult<Vec<PairRun>> {
    use std::io::IsTerminal;
    let pairs: Vec<(ControllerKind, HeadingKind)> = selected(&ControllerKind::ALL, &args.controllers)
        .into_iter()
        .flat_map(|c| selected(&HeadingKind::ALL, &args.headings).into_iter().map(move |h| (c, h)))
        .collect();
    let (runs, per_run) = work_of(file, &pairs, args.tune)?;
    crate::work::check("this comparison", runs, "runs", per_run)?;
    let tell = args.tune && (!args.quiet || std::io::stderr().is_terminal());
    let started = std::time::Instant::now();
    let mut configs = Vec::with_capacity(pairs.len());
    for (i, &(c, h)) in pairs.iter().enumerate() {
        configs.push(run_one(file, c, h, args.tune, args.quiet)?);
        if tell {
            let spent = started.elapsed().as_secs_f64();
            let left = spent / (i + 1) as f64 * (pairs.len() - i - 1) as f64;
            eprintln!(
                "compare: {}/{} {} with {} tuned; {spent:.0} s so far, about {left:.0} s left",
                i + 1,
                pairs.len(),
                c.name(),
                h.name()
            );
        }
    }
    Ok(configs)
}

/// The command.
pub fn run(inv: &Invocation, args: &CompareArgs) -> CliResult<()> {
    let file = inv.load(&args.file)?;
    let dir = inv.output(args.out.as_deref(), [(args.file.as_path(), "the scenario")])?.prepare()?;
    let configs = run_all(&file, args)?;
    let (tune, json_out, format) = (args.tune, args.json, inv.format());
    let comparison = Comparison {
        scenario: file.title(),
        tuned: tune,
        runs: configs.iter().map(|c| c.summary.clone()).collect(),
        reductions: reductions(&configs),
    };
    if json_out {
        say!("{}", json::to_text(&comparison)?);
    } else {
        print_comparison(&comparison, robot_matters(&file.scenario))?;
    }
    let Some(dir) = dir else { return Ok(()) };
    json::write(&dir.path("compare.json"), &comparison)?;
    let mut written = vec!["compare.json".to_string()];
    for c in selected(&ControllerKind::ALL, &args.controllers) {
        let set: Vec<Run<'_>> = configs
            .iter()
            .filter(|r| r.controller == c)
            .map(|r| Run {
                label: r.heading.symbol().into(),
                table: &r.table,
                convergence: r.summary.convergence_control_s,
            })
            .collect();
        let title = format!("{}: {}", comparison.scenario, c.name());
        written.extend(run_figures(&dir.root(), format, &format!("{}-", c.name()), &title, &set)?);
    }
    let target = dir.target().to_path_buf();
    dir.commit()?;
    if !json_out {
        for f in written {
            say!("wrote {}", target.join(f).display());
        }
    }
    Ok(())
}
