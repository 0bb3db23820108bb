//! `waylay tune FILE`: the PSO of the scenario's `[tune]` section, with a progress bar,
//! checkpoints, Ctrl-C that saves the state, and exact resumption.

pub use crate::convert::set_section_param;
use crate::convert::{load, objective, Loaded};
use crate::error::{CliError, CliResult};
use crate::output::{ensure_dir, write_atomic, write_json};
use crate::plots::cost_figure;
use crate::schema::ScenarioFile;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use waylay_core::sim::Scenario;
use waylay_core::tune::{GainObjective, IterationInfo, StopReason, Swarm, SwarmResult};

/// Options of the command.
#[derive(Clone, Debug, Default)]
pub struct TuneArgs {
    /// Output folder.
    pub out: Option<PathBuf>,
    /// Seed overriding `tune.seed`.
    pub seed: Option<u64>,
    /// Save the state here after every iteration and on Ctrl-C.
    pub checkpoint: Option<PathBuf>,
    /// Resume from this checkpoint.
    pub resume: Option<PathBuf>,
    /// No progress bar.
    pub quiet: bool,
    /// Print the result as JSON.
    pub json: bool,
}

/// A saved tuning: the swarm and the counters, tied to the scenario text it was made from.
#[derive(Serialize, Deserialize)]
pub struct Checkpoint {
    /// Format version (1).
    pub format: u32,
    /// Fingerprint of the scenario text.
    pub scenario_fingerprint: String,
    /// The swarm's seed.
    pub seed: u64,
    /// Simulations run so far.
    pub runs: u64,
    /// Failed simulations so far.
    pub failures: u64,
    /// Wall-clock seconds so far.
    pub seconds: f64,
    /// The whole swarm.
    pub swarm: Swarm,
}

/// FNV-1a of the scenario text: a checkpoint resumes only the scenario it was made from.
fn fingerprint(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// A tuned parameter in the result.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TunedValue {
    /// Name.
    pub name: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Tuned value.
    pub value: f64,
}

/// The result file (`result.json`), with stable keys.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct TuneReport {
    /// Scenario title.
    pub scenario: String,
    /// Controller kind.
    pub controller: String,
    /// Heading strategy.
    pub strategy: String,
    /// The cost metric.
    pub cost_metric: String,
    /// Mean or worst over the scenario set.
    pub aggregate: String,
    /// Scenarios in the set.
    pub scenarios: usize,
    /// Tuned values.
    pub params: Vec<TunedValue>,
    /// Best cost.
    pub best_cost: f64,
    /// Iterations.
    pub iterations: usize,
    /// Objective evaluations (each runs every scenario of the set).
    pub evaluations: u64,
    /// Why the swarm stopped.
    pub stop_reason: StopReason,
    /// Simulations run.
    pub runs: u64,
    /// Simulations that failed (diverged or left the command bound) and cost the penalty.
    pub failed_runs: u64,
    /// Swarm size.
    pub swarm_size: usize,
    /// Seed.
    pub seed: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Threads.
    pub threads: usize,
    /// Best cost after each iteration (the initial swarm first).
    pub best_history: Vec<f64>,
    /// Mean cost of the swarm after each iteration.
    pub mean_history: Vec<f64>,
}

/// The outcome of one tuning, for `tune`, `compare --tune` and `reproduce`.
pub struct Tuned {
    /// The result.
    pub result: SwarmResult,
    /// The report.
    pub report: TuneReport,
    /// The scenario with the tuned gains.
    pub scenario: Scenario<f64>,
}

/// Progress on stderr, hidden when it is not a terminal or when quiet.
pub fn progress_bar(len: u64, quiet: bool, label: &str) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} iterations, {msg} ({elapsed})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(label.to_string());
    bar
}

/// Tunes `scenario` with `objective` from a new swarm (or `resume`), saving checkpoints.
#[allow(clippy::too_many_arguments)]
pub fn tune_scenario(
    loaded: &Loaded,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    seed: u64,
    resume: Option<Checkpoint>,
    checkpoint: Option<&Path>,
    on_cancel: Option<&Path>,
    cancel: &AtomicBool,
    bar: &ProgressBar,
) -> CliResult<Tuned> {
    let start = Instant::now();
    let options = loaded.file.tune.swarm.clone();
    let (mut swarm, runs0, failures0, seconds0) = match resume {
        Some(mut c) => {
            c.swarm.resume();
            (c.swarm, c.runs, c.failures, c.seconds)
        }
        None => {
            let s = Swarm::new(options.clone(), objective.bounds(), seed, objective)
                .map_err(|e| loaded.error("tune.swarm", e.to_string()))?;
            (s, 0, 0, 0.0)
        }
    };
    let max_iter = options.max_iterations_for(objective.params().len());
    bar.set_length(max_iter as u64);
    let save = |swarm: &Swarm, path: Option<&Path>| -> CliResult<()> {
        if let Some(path) = path {
            let c = Checkpoint {
                format: 1,
                scenario_fingerprint: fingerprint(&loaded.source),
                seed,
                runs: runs0 + objective.runs(),
                failures: failures0 + objective.failures(),
                seconds: seconds0 + start.elapsed().as_secs_f64(),
                swarm: swarm.clone(),
            };
            write_atomic(path, serde_json::to_string(&c).map_err(CliError::run)?.as_bytes())?;
        }
        Ok(())
    };
    let mut show = |i: &IterationInfo<'_>| {
        bar.set_position(i.iteration as u64);
        bar.set_message(format!("best {:.6}", i.best_cost));
    };
    show(&swarm.info());
    while swarm.stopped().is_none() {
        swarm.run_until(objective, &mut show, Some(cancel), 1);
        save(&swarm, checkpoint)?;
    }
    if swarm.stopped() == Some(StopReason::Cancelled) && checkpoint.is_none() {
        save(&swarm, on_cancel)?;
    }
    bar.finish_and_clear();
    let result = swarm.result();
    let tuned = objective.apply(scenario, &result.best_position);
    let report = TuneReport {
        scenario: loaded.title(),
        controller: scenario.controller.name().into(),
        strategy: scenario.strategy.name().into(),
        cost_metric: loaded.file.tune.cost.name().into(),
        aggregate: crate::convert::aggregate_name(loaded.file.tune.aggregate).into(),
        scenarios: objective.scenarios().len(),
        params: objective
            .params()
            .iter()
            .zip(&result.best_position)
            .map(|(p, v)| TunedValue { name: p.name.clone(), min: p.min, max: p.max, value: *v })
            .collect(),
        best_cost: result.best_cost,
        iterations: result.iterations,
        evaluations: result.evaluations,
        stop_reason: result.stop_reason,
        runs: runs0 + objective.runs(),
        failed_runs: failures0 + objective.failures(),
        swarm_size: swarm.size(),
        seed,
        seconds: seconds0 + start.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        best_history: result.best_history.clone(),
        mean_history: result.mean_history.clone(),
    };
    Ok(Tuned { result, report, scenario: tuned })
}

/// The scenario file with the tuned values filled in.
pub fn tuned_file(file: &ScenarioFile, report: &TuneReport) -> ScenarioFile {
    let mut f = file.clone();
    for p in &report.params {
        set_section_param(&mut f.controller, &p.name, p.value);
    }
    f
}

/// Prints the result of a tuning.
pub fn print_report(r: &TuneReport) {
    println!(
        "{}: {} with {}, cost {} ({} of {} scenarios)",
        r.scenario, r.controller, r.strategy, r.cost_metric, r.aggregate, r.scenarios
    );
    for p in &r.params {
        println!("  {} = {:.6}   (bounds [{}, {}])", p.name, p.value, p.min, p.max);
    }
    println!("best cost {:.6}", r.best_cost);
    println!(
        "{} iterations, {} evaluations, {} runs ({} failed), {:.2} s on {} threads",
        r.iterations, r.evaluations, r.runs, r.failed_runs, r.seconds, r.threads
    );
    println!("stopped: {}", r.stop_reason.describe());
}

/// The command.
pub fn run(file: &Path, args: &TuneArgs) -> CliResult<()> {
    let loaded = load(file)?;
    let seed = args.seed.unwrap_or(loaded.file.tune.seed);
    let objective = objective(&loaded, &loaded.scenario)?;
    let resume = match &args.resume {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| CliError::Input(format!("{}: cannot read the checkpoint: {e}", p.display())))?;
            let c: Checkpoint = serde_json::from_str(&text).map_err(|e| {
                CliError::Input(format!("{}: not a waylay tune checkpoint: {e}", p.display()))
            })?;
            if c.scenario_fingerprint != fingerprint(&loaded.source) {
                return Err(CliError::Input(format!(
                    "{}: the checkpoint was made from another version of {}; resume with the same scenario file",
                    p.display(),
                    file.display()
                )));
            }
            if c.swarm.bounds() != &objective.bounds() {
                return Err(CliError::Input(format!(
                    "{}: the checkpoint's bounds differ from tune.params",
                    p.display()
                )));
            }
            Some(c)
        }
        None => None,
    };
    let seed = resume.as_ref().map_or(seed, |c| c.seed);
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = Arc::clone(&cancel);
        // A second handler cannot be installed (tests call this repeatedly in one process).
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::SeqCst));
    }
    // On Ctrl-C without --checkpoint, save where the user will find it.
    let fallback = args
        .out
        .as_ref()
        .map_or_else(|| PathBuf::from("waylay-tune-checkpoint.json"), |d| d.join("checkpoint.json"));
    let checkpoint = args.checkpoint.clone().unwrap_or_else(|| fallback.clone());
    let bar = progress_bar(0, args.quiet, "tuning");
    let tuned = tune_scenario(
        &loaded,
        &loaded.scenario,
        &objective,
        seed,
        resume,
        args.checkpoint.as_deref(),
        Some(&fallback),
        &cancel,
        &bar,
    )?;
    let report = &tuned.report;
    if report.stop_reason == StopReason::Cancelled {
        let saved = checkpoint.display();
        return Err(CliError::Run(format!(
            "interrupted after {} iterations; state saved to {saved}; continue with --resume {saved}",
            report.iterations
        )));
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(report).map_err(CliError::run)?);
    } else {
        print_report(report);
    }
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
        write_json(&dir.join("result.json"), report)?;
        let title = format!("{}: PSO, {} with {}", report.scenario, report.controller, report.strategy);
        cost_figure(&dir.join("convergence.svg"), &title, &[("best".into(), report.best_history.clone())])?;
        let toml_text = toml::to_string(&tuned_file(&loaded.file, report)).map_err(CliError::run)?;
        let header = format!(
            "# {} with the gains tuned by `waylay tune` (best cost {:.6})\n",
            report.scenario, report.best_cost
        );
        write_atomic(&dir.join("tuned.toml"), format!("{header}{toml_text}").as_bytes())?;
        if !args.json {
            for f in [
                "result.json".to_string(),
                crate::plots::figure_file("convergence.svg"),
                "tuned.toml".to_string(),
            ] {
                println!("wrote {}", dir.join(f).display());
            }
        }
    }
    Ok(())
}
