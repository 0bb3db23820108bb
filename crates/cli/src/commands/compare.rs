//! `waylay compare FILE`: every heading strategy against every controller, as the paper's
//! Tables 3-6 (gains, ITSE, convergence, time reductions, energy, total variation).

use crate::commands::simulate::{run_traced, summary_table};
use crate::commands::tune::{progress_bar, tune_scenario};
use crate::convert::{controller, load, objective, strategy};
use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, write_json, RunSummary, TraceTable};
use crate::plots::{run_figures, Run};
use crate::schema::{ControllerSection, StrategyName};
use crate::table::{markdown, num};
use serde::Serialize;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use waylay_core::sim::time_reduction;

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

/// The command.
pub fn run(file: &Path, tune: bool, out: Option<&Path>, json: bool, quiet: bool) -> CliResult<()> {
    let loaded = load(file)?;
    let mut runs = Vec::new();
    let mut tables = Vec::new();
    for kind in ["sliding_mode", "backstepping", "kanayama"] {
        let section = if loaded.file.controller.kind() == kind {
            loaded.file.controller.clone()
        } else {
            ControllerSection::defaults_of(kind)
                .ok_or_else(|| CliError::Run(format!("no controller {kind}")))?
        };
        let ctrl = controller(&loaded.path, &loaded.source, &section)?;
        for s in StrategyName::ALL {
            let mut scenario = loaded.scenario.clone();
            scenario.controller = ctrl;
            scenario.strategy = strategy(&loaded.file.heading, s);
            if tune {
                let obj = objective(&loaded, &scenario)?;
                let bar = progress_bar(0, quiet, &format!("{kind} {}", s.symbol()));
                let cancel = AtomicBool::new(false);
                scenario = tune_scenario(
                    &loaded,
                    &scenario,
                    &obj,
                    loaded.file.tune.seed,
                    None,
                    None,
                    None,
                    &cancel,
                    &bar,
                )?
                .scenario;
            }
            let (result, trace) = run_traced(&scenario, loaded.file.simulation.trace_decimation)?;
            runs.push(RunSummary::new(&loaded.title(), &scenario, &result.metrics));
            tables.push((kind, s, TraceTable::from_trace(&trace)));
        }
    }
    let find = |runs: &[RunSummary], c: &str, s: StrategyName| {
        runs.iter().find(|r| r.controller == c && r.strategy == s.name()).cloned()
    };
    let mut reductions = Vec::new();
    for kind in ["sliding_mode", "backstepping", "kanayama"] {
        for versus in [StrategyName::Reference, StrategyName::LineOfSight] {
            if let (Some(ours), Some(theirs)) =
                (find(&runs, kind, StrategyName::Intercept), find(&runs, kind, versus))
            {
                reductions.push(Reduction {
                    controller: kind.into(),
                    versus: versus.symbol().into(),
                    tracking_pct: time_reduction(ours.convergence_tracking_s, theirs.convergence_tracking_s),
                    control_pct: time_reduction(ours.convergence_control_s, theirs.convergence_control_s),
                });
            }
        }
    }
    let comparison = Comparison { scenario: loaded.title(), tuned: tune, runs, reductions };
    if json {
        println!("{}", serde_json::to_string_pretty(&comparison).map_err(CliError::run)?);
    } else {
        println!("{}{}\n", comparison.scenario, if tune { " (each configuration tuned first)" } else { "" });
        print!("{}", summary_table(&comparison.runs));
        println!("\ngains:");
        for r in &comparison.runs {
            let g: Vec<String> = r.gains.iter().map(|(k, v)| format!("{k} = {v:.4}")).collect();
            println!("  {} {}: {}", r.controller, r.strategy, g.join(", "));
        }
        println!("\ntime reduction of theta_TVR (Table 4):");
        let rows: Vec<Vec<String>> = comparison
            .reductions
            .iter()
            .map(|r| {
                vec![r.controller.clone(), r.versus.clone(), num(r.tracking_pct, 1), num(r.control_pct, 1)]
            })
            .collect();
        print!("{}", markdown(&["controller", "versus", "tracking error (%)", "control error (%)"], &rows));
    }
    if let Some(dir) = out {
        ensure_dir(dir)?;
        write_json(&dir.join("compare.json"), &comparison)?;
        for kind in ["sliding_mode", "backstepping", "kanayama"] {
            let set: Vec<Run<'_>> = tables
                .iter()
                .filter(|t| t.0 == kind)
                .map(|t| Run {
                    label: t.1.symbol().into(),
                    table: &t.2,
                    convergence: find(&comparison.runs, kind, t.1).and_then(|r| r.convergence_control_s),
                })
                .collect();
            let title = format!("{}: {kind}", comparison.scenario);
            for f in run_figures(dir, &format!("{kind}-"), &title, &set)? {
                if !json {
                    println!("wrote {}", dir.join(f).display());
                }
            }
        }
    }
    Ok(())
}
