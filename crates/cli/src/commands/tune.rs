//! `waylay tune FILE`: the PSO of the scenario's `[tune]` section, with a progress bar,
//! checkpoints, Ctrl-C that stops within a second and saves the state, and exact resumption.

use crate::error::{CliError, CliResult};
use crate::output::{read_bounded, write_atomic, write_json, OutDir};
use crate::plots::cost_figure;
use crate::say;
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;
use waylay_core::sim::Scenario;
use waylay_core::tune::{GainObjective, IterationInfo, StopReason, Swarm, SwarmResult};
use waylay_scenario::{edit, load, load_str, ScenarioFile};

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

/// The checkpoint format this version writes and reads.
pub const CHECKPOINT_FORMAT: u32 = 2;
/// The largest checkpoint read (bytes).
pub const MAX_CHECKPOINT_BYTES: u64 = 256 << 20;

/// A saved tuning: the swarm and the counters, tied to the tuning problem it was made from.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// Format version ([`CHECKPOINT_FORMAT`]).
    pub format: u32,
    /// Fingerprint of the validated tuning problem (scenarios, parameters, cost, swarm options).
    pub problem_fingerprint: String,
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

/// FNV-1a over text written into it: a fingerprint of `Debug` output without building it.
struct Fnv(u64);

impl std::fmt::Write for Fnv {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        for b in s.bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
        Ok(())
    }
}

/// The fingerprint of what a tuning computes: its scenarios, tuned parameters, cost, aggregate,
/// penalty and swarm options, as validated (a comment or a reordered key does not change it).
pub fn fingerprint(file: &ScenarioFile, objective: &GainObjective) -> String {
    use std::fmt::Write;
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    let t = &file.tune;
    let _ = write!(
        h,
        "{:?}{:?}{:?}{:?}{:?}{:?}",
        objective.scenarios(),
        objective.params(),
        t.cost,
        t.aggregate,
        t.penalty,
        t.swarm
    );
    format!("{:016x}", h.0)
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
    /// The swarm as it ended (for the checkpoint of an interrupted run).
    pub swarm: Swarm,
    /// Simulations and failures counted in the saved swarm (before an interrupted iteration).
    pub counters: (u64, u64),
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

/// Where a tuning starts from: a new swarm of `seed`, or a verified checkpoint.
pub enum Start {
    /// A new swarm.
    Seed(u64),
    /// A checkpoint.
    Resume(Box<Checkpoint>),
}

/// Tunes `scenario` with `objective` from `start`; after every iteration `save` sees the swarm
/// and the counters. When `cancel` is set the interrupted iteration is discarded, so that the
/// swarm returned (stop reason `Cancelled`) resumes exactly.
pub fn tune_scenario(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    start: Start,
    cancel: &AtomicBool,
    bar: &ProgressBar,
    save: &mut dyn FnMut(&Swarm, u64, u64, f64) -> CliResult<()>,
) -> CliResult<Tuned> {
    let clock = Instant::now();
    let (mut swarm, seed, runs0, failures0, seconds0) = match start {
        Start::Resume(c) => {
            let mut s = c.swarm;
            s.resume();
            (s, c.seed, c.runs, c.failures, c.seconds)
        }
        Start::Seed(seed) => {
            let s = Swarm::new(file.tune.swarm.clone(), objective.bounds(), seed, objective)
                .map_err(|e| file.error("tune.swarm", e.to_string()))?;
            if cancel.load(Ordering::Relaxed) {
                return Err(CliError::Run(
                    "interrupted while the initial swarm was evaluated: nothing to resume, start again"
                        .into(),
                ));
            }
            (s, seed, 0, 0, 0.0)
        }
    };
    bar.set_length(file.tune.swarm.max_iterations_for(objective.params().len()) as u64);
    let mut show = |i: &IterationInfo<'_>| {
        bar.set_position(i.iteration as u64);
        bar.set_message(format!("best {:.6}", i.best_cost));
    };
    show(&swarm.info());
    let mut counters = (runs0 + objective.runs(), failures0 + objective.failures());
    while swarm.stopped().is_none() {
        let before = swarm.clone();
        swarm.run_until(objective, &mut show, Some(cancel), 1);
        if cancel.load(Ordering::Relaxed) {
            // The iteration was cut short: its costs are not the objective's. Keep the state
            // from before it.
            swarm = before;
            swarm.cancel();
            break;
        }
        counters = (runs0 + objective.runs(), failures0 + objective.failures());
        save(&swarm, counters.0, counters.1, seconds0 + clock.elapsed().as_secs_f64())?;
    }
    bar.finish_and_clear();
    let result = swarm.result();
    let tuned = objective.apply(scenario, &result.best_position);
    let report = TuneReport {
        scenario: file.title(),
        controller: scenario.controller.name().into(),
        strategy: scenario.strategy.name().into(),
        cost_metric: file.tune.cost.name().into(),
        aggregate: file.tune.aggregate.name().into(),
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
        runs: counters.0,
        failed_runs: counters.1,
        swarm_size: swarm.size(),
        seed,
        seconds: seconds0 + clock.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        best_history: result.best_history.clone(),
        mean_history: result.mean_history.clone(),
    };
    Ok(Tuned { result, report, scenario: tuned, swarm, counters })
}

/// Prints the result of a tuning.
pub fn print_report(r: &TuneReport) -> CliResult<()> {
    say!(
        "{}: {} with {}, cost {} ({} of {} scenarios)",
        r.scenario,
        r.controller,
        r.strategy,
        r.cost_metric,
        r.aggregate,
        r.scenarios
    );
    for p in &r.params {
        say!("  {} = {:.6}   (bounds [{}, {}])", p.name, p.value, p.min, p.max);
    }
    say!("best cost {:.6}", r.best_cost);
    say!(
        "{} iterations, {} evaluations, {} runs ({} failed), {:.2} s on {} threads",
        r.iterations,
        r.evaluations,
        r.runs,
        r.failed_runs,
        r.seconds,
        r.threads
    );
    say!("stopped: {}", r.stop_reason.describe());
    Ok(())
}

/// Reads and verifies a checkpoint for this tuning problem.
fn read_checkpoint(
    path: &Path,
    file: &ScenarioFile,
    objective: &GainObjective,
    seed: Option<u64>,
) -> CliResult<Checkpoint> {
    let bad = |why: String| CliError::Input(format!("{}: {why}", path.display()));
    let text = read_bounded(path, MAX_CHECKPOINT_BYTES, "checkpoint")?;
    let format = serde_json::from_str::<serde_json::Value>(&text)
        .map_err(|e| bad(format!("not a waylay tune checkpoint: {e}")))?
        .get("format")
        .and_then(serde_json::Value::as_u64);
    if format != Some(u64::from(CHECKPOINT_FORMAT)) {
        return Err(bad(format!(
            "checkpoint format {format:?} is not accepted: expected {CHECKPOINT_FORMAT}"
        )));
    }
    let c: Checkpoint =
        serde_json::from_str(&text).map_err(|e| bad(format!("not a waylay tune checkpoint: {e}")))?;
    if c.problem_fingerprint != fingerprint(file, objective) {
        return Err(bad(format!(
            "the checkpoint was made for another tuning problem than {} describes (its scenario, tune.params, \
             cost or tune.swarm differ); resume with the scenario it was made from",
            file.file
        )));
    }
    if let Some(s) = seed.filter(|s| *s != c.seed) {
        return Err(bad(format!(
            "--seed {s} differs from the checkpoint's seed {}; leave --seed out to resume",
            c.seed
        )));
    }
    c.swarm.verify(&file.tune.swarm, &objective.bounds()).map_err(|e| bad(e.to_string()))?;
    if !(c.seconds.is_finite() && c.seconds >= 0.0) || c.failures > c.runs {
        return Err(bad("the checkpoint's counters are not consistent".into()));
    }
    Ok(c)
}

/// Checks before the work that `path` can be written (its folder exists or can be made).
fn probe_writable(path: &Path, what: &str) -> CliResult<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let ok = std::fs::create_dir_all(dir).is_ok()
        && !path.is_dir()
        && tempfile::Builder::new().prefix(crate::output::TEMP_PREFIX).tempfile_in(dir).is_ok();
    if ok {
        Ok(())
    } else {
        Err(CliError::Input(format!("{what} {}: cannot be written there", path.display())))
    }
}

/// The command.
pub fn run(path: &Path, args: &TuneArgs) -> CliResult<()> {
    let file = load(path)?;
    let mut objective = file.objective(&file.scenario)?;
    let start = match &args.resume {
        Some(p) => Start::Resume(Box::new(read_checkpoint(p, &file, &objective, args.seed)?)),
        None => Start::Seed(args.seed.unwrap_or(file.tune.seed)),
    };
    let dir = args.out.as_deref().map(OutDir::prepare).transpose()?;
    // On Ctrl-C without --checkpoint, save where the user will find it.
    let fallback = args.out.as_ref().map_or_else(
        || PathBuf::from("waylay-tune-checkpoint.json"),
        |d| PathBuf::from(format!("{}-checkpoint.json", d.display())),
    );
    let checkpoint = args.checkpoint.clone().unwrap_or(fallback);
    probe_writable(&checkpoint, "--checkpoint")?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = Arc::clone(&cancel);
        // A second handler cannot be installed (tests call this repeatedly in one process).
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::SeqCst));
    }
    objective.set_cancel(Arc::clone(&cancel));
    let fp = fingerprint(&file, &objective);
    let seed = match &start {
        Start::Resume(c) => c.seed,
        Start::Seed(s) => *s,
    };
    let write_checkpoint =
        |swarm: &Swarm, runs: u64, failures: u64, seconds: f64, to: &Path| -> CliResult<()> {
            let c = Checkpoint {
                format: CHECKPOINT_FORMAT,
                problem_fingerprint: fp.clone(),
                seed,
                runs,
                failures,
                seconds,
                swarm: swarm.clone(),
            };
            write_atomic(to, serde_json::to_string(&c).map_err(CliError::run)?.as_bytes())
        };
    let mut save = |swarm: &Swarm, runs: u64, failures: u64, seconds: f64| match &args.checkpoint {
        Some(p) => write_checkpoint(swarm, runs, failures, seconds, p),
        None => Ok(()),
    };
    let bar = progress_bar(0, args.quiet, "tuning");
    let tuned = tune_scenario(&file, &file.scenario, &objective, start, &cancel, &bar, &mut save)?;
    let report = &tuned.report;
    if report.stop_reason == StopReason::Cancelled {
        write_checkpoint(&tuned.swarm, tuned.counters.0, tuned.counters.1, report.seconds, &checkpoint)?;
        let saved = checkpoint.display();
        return Err(CliError::Run(format!(
            "interrupted after {} iterations; state saved to {saved}; continue with --resume {saved}",
            report.iterations
        )));
    }
    if report.best_cost >= file.tune.penalty {
        return Err(CliError::Run(format!(
            "every position the swarm tried failed ({} of {} runs diverged or left the command bound, each costing \
             tune.penalty = {}); no gains were tuned and nothing was written. Narrow tune.params or raise \
             tune.command_bound_v/w",
            report.failed_runs, report.runs, file.tune.penalty
        )));
    }
    if args.json {
        say!("{}", serde_json::to_string_pretty(report).map_err(CliError::run)?);
    } else {
        print_report(report)?;
    }
    if let Some(dir) = dir {
        write_outputs(&dir, &file, report)?;
        let target = dir.target().to_path_buf();
        dir.commit()?;
        if !args.json {
            for f in [
                "result.json".to_string(),
                crate::plots::figure_file("convergence.svg"),
                "tuned.toml".to_string(),
            ] {
                say!("wrote {}", target.join(f).display());
            }
        }
    }
    Ok(())
}

/// The scenario text with the tuned values written into `[controller]` (comments kept) and a
/// header saying where they came from.
pub fn tuned_toml(file: &ScenarioFile, report: &TuneReport) -> CliResult<String> {
    let params: Vec<(String, f64)> = report.params.iter().map(|p| (p.name.clone(), p.value)).collect();
    let text = edit::set_params(&file.source, &params).map_err(CliError::run)?;
    let header = format!(
        "# {} with the gains tuned by `waylay tune` (best cost {:.6}, seed {})\n",
        report.scenario.replace(['\n', '\r'], " "),
        report.best_cost,
        report.seed
    );
    let out = format!("{header}{text}");
    load_str("tuned.toml", &out)
        .map_err(|e| CliError::Run(format!("the tuned scenario does not validate: {e}")))?;
    Ok(out)
}

fn write_outputs(dir: &OutDir, file: &ScenarioFile, report: &TuneReport) -> CliResult<()> {
    write_json(&dir.path("result.json"), report)?;
    let title = format!("{}: PSO, {} with {}", report.scenario, report.controller, report.strategy);
    cost_figure(&dir.path("convergence.svg"), &title, &[("best".into(), report.best_history.clone())])?;
    write_atomic(&dir.path("tuned.toml"), tuned_toml(file, report)?.as_bytes())
}
