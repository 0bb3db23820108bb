//! `waylay tune FILE`: the PSO of the scenario's `[tune]` section, with a progress bar,
//! checkpoints, Ctrl-C that stops within a second and saves the state, and exact resumption.

use crate::error::{CliError, CliResult};
use crate::export::{figures, json};
use crate::invocation::Invocation;
use crate::output::{
    check_replaceable, read_bounded, write_atomic, write_atomic_checked, write_new, OutDir, PathLock,
};
use crate::runner::{progress_bar, tune_scenario, Start, TuneReport};
use crate::say;
use std::path::{Path, PathBuf};
use waylay_core::spec::Num;
use waylay_core::tune::{Checkpoint, GainObjective, Tuning, MAX_CHECKPOINT_BYTES};
use waylay_scenario::{edit, load_str, ScenarioFile};

/// `waylay tune`'s own arguments.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct TuneArgs {
    /// The scenario file (TOML).
    pub file: PathBuf,
    /// Write result.json, convergence.svg and tuned.toml (the scenario with the tuned gains) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Seed of the swarm (overrides tune.seed).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Save the swarm here after every iteration (and on Ctrl-C).
    #[arg(long)]
    pub checkpoint: Option<PathBuf>,
    /// Resume a tuning from its checkpoint; it ends exactly as the uninterrupted run.
    #[arg(long)]
    pub resume: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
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
    let limit = |v: Option<f64>, unit: &str| v.map_or("none".to_string(), |v| format!("{v} {unit}"));
    say!(
        "on the {} plant, torque limit {}, wheel-speed limit {}{}",
        r.plant.model,
        limit(r.plant.torque_limit_nm, "N m"),
        limit(r.plant.wheel_speed_limit_radps, "rad/s"),
        if r.plant.estimator { ", through the state filter" } else { "" }
    );
    for p in &r.params {
        say!("  {} = {:.6}   (bounds [{}, {}])", p.name, p.value, p.min, p.max);
    }
    print_on_bound(r)?;
    say!("best cost {:.6}", r.best_cost);
    if let Some(p) = &r.polish {
        say!(
            "polish: {}, {} evaluations, from the optimizer's {:.6} to {:.6}",
            p.method,
            p.evaluations,
            p.start_cost,
            p.cost
        );
    }
    say!(
        "{}: {} iterations of {}, {} evaluations, {} runs ({} failed), {:.2} s on {} threads",
        r.optimizer,
        r.iterations,
        r.swarm_size,
        r.evaluations,
        r.runs,
        r.failed_runs,
        r.seconds,
        r.threads
    );
    if r.evaluations_stopped_early > 0 {
        say!(
            "stopped early: {} evaluations ({} runs) proven no better than their member's best, {:.0} % of the simulated time skipped",
            r.evaluations_stopped_early,
            r.runs_stopped_early,
            100.0 * r.simulated_time_skipped
        );
    }
    say!("stopped: {}", r.stop_reason.describe());
    Ok(())
}

/// A note for each tuned value that ended on a bound of its range.
fn print_on_bound(r: &TuneReport) -> CliResult<()> {
    for p in r.params.iter().filter(|p| p.on_bound.is_some()) {
        let (side, bound) =
            if p.on_bound.as_deref() == Some("min") { ("lower", p.min) } else { ("upper", p.max) };
        say!(
            "note: {} ended on its {side} bound, {bound}: the best value may lie beyond it; widen its range in [tune] params and tune again",
            p.name
        );
    }
    Ok(())
}

/// Reads a checkpoint of this tuning problem ([`Checkpoint::read`]), resumed with the seed it
/// was made with.
fn read_checkpoint(
    path: &Path,
    file: &ScenarioFile,
    objective: &GainObjective,
    seed: Option<u64>,
) -> CliResult<Checkpoint> {
    let bad = |why: String| CliError::Input(format!("{}: {why}", path.display()));
    let text = read_bounded(path, MAX_CHECKPOINT_BYTES, "checkpoint")?;
    let c = Checkpoint::read(&text, objective, &file.tune.swarm).map_err(|e| bad(e.to_string()))?;
    if let Some(s) = seed.filter(|s| *s != c.seed) {
        return Err(bad(format!(
            "--seed {s} differs from the checkpoint's seed {}; resume with --seed {} or without --seed",
            c.seed, c.seed
        )));
    }
    if seed.is_none() && file.tune.seed != c.seed {
        return Err(bad(format!(
            "tune.seed = {} in {} differs from the checkpoint's seed {}; resume with --seed {}, as the run that \
             wrote it",
            file.tune.seed, file.file, c.seed, c.seed
        )));
    }
    Ok(c)
}

/// The command.
pub fn run(inv: &Invocation, args: &TuneArgs) -> CliResult<()> {
    let path = args.file.as_path();
    let file = inv.load(path)?;
    let mut objective = file.objective(&file.scenario)?;
    let (evaluations, per_evaluation) = crate::work::tuning(&file, &objective);
    crate::work::check("this tune", evaluations, "evaluations", per_evaluation)?;
    let start = match &args.resume {
        Some(p) => Start::Resume(Box::new(read_checkpoint(p, &file, &objective, args.seed)?)),
        None => Start::Seed(args.seed.unwrap_or(file.tune.seed)),
    };
    let inputs = [
        Some((path, "the scenario")),
        args.checkpoint.as_deref().map(|p| (p, "--checkpoint")),
        args.resume.as_deref().map(|p| (p, "--resume")),
    ];
    let output = inv.output(args.out.as_deref(), inputs.into_iter().flatten())?;
    let _checkpoint_lock = args.checkpoint.as_deref().map(|p| lock_checkpoint(p, path)).transpose()?;
    let dir = output.prepare()?;
    objective.set_cancel(crate::interrupt::cancel_flag());
    let mut each = |tuning: &Tuning| match &args.checkpoint {
        Some(p) => replace_checkpoint(p, path, &sealed(tuning.checkpoint(&objective))?),
        None => Ok(()),
    };
    let bar = progress_bar(0, args.quiet, "tuning");
    let tuned = tune_scenario(&file, &file.scenario, &objective, start, &bar, &mut each)?;
    let report = &tuned.report;
    if let Some(c) = &tuned.checkpoint {
        let text = sealed(c.clone())?;
        let saved = match &args.checkpoint {
            Some(p) if replace_checkpoint(p, path, &text).is_ok() => p.clone(),
            _ => write_new(&fallback_checkpoint(args), text.as_bytes())?,
        };
        let saved = saved.display();
        let seed = args.seed.map(|s| format!(" --seed {s}")).unwrap_or_default();
        return Err(CliError::Run(format!(
            "interrupted after {} iterations; state saved to {saved}; continue with --resume {saved}{seed}",
            report.iterations
        )));
    }
    refuse_all_failed(&file, report, args.checkpoint.as_deref())?;
    if args.json {
        say!("{}", json::to_text(report)?);
    } else {
        print_report(report)?;
    }
    match dir {
        Some(dir) => write_outputs(dir, &file, report, args, inv.format()),
        None => Ok(()),
    }
}

/// Whether `--checkpoint` `path` may be written: nothing is there, or a checkpoint waylay wrote
/// (and not the scenario, a link, a device or a FIFO).
fn check_checkpoint(path: &Path, scenario: &Path) -> CliResult<()> {
    check_replaceable(path, "--checkpoint", scenario, MAX_CHECKPOINT_BYTES, |head| {
        std::str::from_utf8(head).is_ok_and(Checkpoint::is_checkpoint)
    })
}

/// Checks `--checkpoint` `path` and locks it for this tune: a second tune writing the same
/// checkpoint would replace this one's state at each iteration, and this one its, so the one
/// that starts second is refused before any work.
fn lock_checkpoint(path: &Path, scenario: &Path) -> CliResult<PathLock> {
    check_checkpoint(path, scenario)?;
    let bad = |why: String| CliError::Input(format!("--checkpoint {}: {why}", path.display()));
    let name = path.file_name().ok_or_else(|| bad("names no file".into()))?;
    PathLock::take(&crate::output::parent_of(path), name, "--checkpoint").map_err(bad)
}

/// Writes the checkpoint `text` to `path`, checked again at each write: a tune runs for
/// minutes, and a file the user puts there meanwhile is theirs, kept (the tune stops, saying
/// why; Ctrl-C's state goes to the fallback name instead).
fn replace_checkpoint(path: &Path, scenario: &Path, text: &str) -> CliResult<()> {
    write_atomic_checked(path, text.as_bytes(), || check_checkpoint(path, scenario))
}

/// Where Ctrl-C saves the state without `--checkpoint`, or when a file of the user's now stands
/// there: where the user will find it (or, when that name is taken, the first free one after
/// it: nothing is replaced).
fn fallback_checkpoint(args: &TuneArgs) -> PathBuf {
    args.out.as_ref().map_or_else(
        || PathBuf::from("waylay-tune-checkpoint.json"),
        |d| PathBuf::from(format!("{}-checkpoint.json", d.display())),
    )
}

fn sealed(c: Checkpoint) -> CliResult<String> {
    c.to_sealed_json().map_err(CliError::run)
}

/// A tuning whose best position still failed tuned nothing: an error, and no result is written.
fn refuse_all_failed(file: &ScenarioFile, report: &TuneReport, checkpoint: Option<&Path>) -> CliResult<()> {
    if report.best_cost < file.tune.penalty {
        return Ok(());
    }
    let written = match checkpoint {
        Some(p) => format!("nothing was written but the checkpoint {}", p.display()),
        None => "nothing was written".to_string(),
    };
    let why = if report.failed_runs == report.runs {
        format!(
            "every position the swarm tried failed ({} of {} runs diverged or left the command bound, each costing \
             tune.penalty = {}). Narrow tune.params or raise tune.command_bound_v/w",
            report.failed_runs,
            report.runs,
            Num(file.tune.penalty)
        )
    } else {
        format!(
            "no position the swarm tried cost less than tune.penalty = {} ({} of {} runs failed; the others cost at \
             least that much). Lower the cost's weights or the constraints' weight, loosen the constraints, or raise \
             tune.penalty",
            Num(file.tune.penalty),
            report.failed_runs,
            report.runs
        )
    };
    Err(CliError::Run(format!("{why}; no gains were tuned and {written}")))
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

/// Writes the result, the convergence figure and the tuned scenario into `dir`, and names them
/// unless the result went to standard output as JSON.
fn write_outputs(
    dir: OutDir,
    file: &ScenarioFile,
    report: &TuneReport,
    args: &TuneArgs,
    format: figures::Format,
) -> CliResult<()> {
    json::write(&dir.path("result.json"), report)?;
    let title = format!("{}: PSO, {} with {}", report.scenario, report.controller, report.strategy);
    let history = [("best".to_string(), report.best_history.clone())];
    figures::cost_figure(&dir.path("convergence.svg"), format, &title, &history)?;
    write_atomic(&dir.path("tuned.toml"), tuned_toml(file, report)?.as_bytes())?;
    let target = dir.target().to_path_buf();
    dir.commit()?;
    if !args.json {
        for f in ["result.json".to_string(), format.file("convergence.svg"), "tuned.toml".to_string()] {
            say!("wrote {}", target.join(f).display());
        }
    }
    Ok(())
}
