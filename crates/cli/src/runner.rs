//! What the commands compute, shared so that no command imports another: a traced run, a tuning
//! (the core's executor from a seed or a checkpoint, with a progress bar, and its report), and
//! the progress bar.

use crate::error::{CliError, CliResult};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use waylay_core::closed_loop::{Observer, StepRecord};
use waylay_core::sim::{RunResult, Scenario, Simulation, Trace};
use waylay_core::tune::{
    Checkpoint, GainObjective, IterationInfo, StartError, StopReason, SwarmResult, Tuning,
};
use waylay_scenario::ScenarioFile;

/// Runs `scenario` with a trace kept every `decimation` steps.
pub fn run_traced(scenario: &Scenario<f64>, decimation: usize) -> CliResult<(RunResult<f64>, Trace<f64>)> {
    let sim = Simulation::new(scenario.clone()).map_err(|e| CliError::Input(e.to_string()))?;
    sim.run_traced(decimation).map_err(|e| CliError::Run(format!("the run failed: {e}")))
}

/// [`run_traced`], showing every sample to `also` too (a recording).
pub fn run_watched(
    scenario: &Scenario<f64>,
    decimation: usize,
    also: &mut impl Observer<f64>,
) -> CliResult<(RunResult<f64>, Trace<f64>)> {
    let sim = Simulation::new(scenario.clone()).map_err(|e| CliError::Input(e.to_string()))?;
    let mut trace = Trace::new(decimation);
    let mut both = |r: &StepRecord<f64>| {
        trace.observe(r);
        also.observe(r);
    };
    let result = sim.run(&mut both).map_err(|e| CliError::Run(format!("the run failed: {e}")))?;
    trace.finish();
    Ok((result, trace))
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
    /// `min` or `max` when the value ended on that bound of its range (widen it).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub on_bound: Option<String>,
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
    /// The optimizer: `particleswarm` or `differential_evolution`.
    pub optimizer: String,
    /// The plant and actuator limits the gains were tuned on.
    pub plant: PlantUsed,
    /// Tuned values.
    pub params: Vec<TunedValue>,
    /// Best cost: after the polish, when there was one.
    pub best_cost: f64,
    /// The swarm's best cost, before the polish.
    pub swarm_best_cost: f64,
    /// What the local polish did, if it ran.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub polish: Option<PolishSummary>,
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
    /// Evaluations stopped once their partial cost proved them no better than the member's best
    /// (the swarm's path and result are those of full evaluations).
    pub evaluations_stopped_early: u64,
    /// Simulations those evaluations stopped (or did not start).
    pub runs_stopped_early: u64,
    /// The share of the simulated time that stopping early skipped (0 to 1).
    pub simulated_time_skipped: f64,
    /// Particles in the swarm, or members of the population.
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
    /// The optimizer's result.
    pub result: SwarmResult,
    /// The report.
    pub report: TuneReport,
    /// The scenario with the tuned gains.
    pub scenario: Scenario<f64>,
    /// An interrupted tuning's checkpoint, of the state kept; `None` when it ended.
    pub checkpoint: Option<Checkpoint>,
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

impl Start {
    /// The swarm's seed.
    pub fn seed(&self) -> u64 {
        match self {
            Self::Seed(s) => *s,
            Self::Resume(c) => c.seed,
        }
    }
}

/// The plant the tuned gains were judged on (`result.json`'s `plant`): tuned gains hold for the
/// actuators they were tuned with.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PlantUsed {
    /// `dynamic` or `kinematic`.
    pub model: String,
    /// The wheel torque limit in the loop (N m), if any.
    pub torque_limit_nm: Option<f64>,
    /// The wheel speed limit in the loop (rad/s), if any.
    pub wheel_speed_limit_radps: Option<f64>,
    /// Whether the controller saw a state filter's estimate.
    pub estimator: bool,
}

/// What the local polish after the swarm did (`result.json`'s `polish`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PolishSummary {
    /// `nelder_mead`.
    pub method: String,
    /// Objective evaluations it spent (each runs every scenario of the set).
    pub evaluations: usize,
    /// The swarm's best cost, where it started.
    pub start_cost: f64,
    /// The cost it ended with (never above `start_cost`).
    pub cost: f64,
}

/// The report's description of what was tuned, on which plant, for which cost (the numbers left
/// empty).
fn describe(file: &ScenarioFile, scenario: &Scenario<f64>, objective: &GainObjective) -> TuneReport {
    TuneReport {
        scenario: file.title(),
        controller: scenario.closed_loop.controller.name().into(),
        strategy: scenario.closed_loop.strategy.name().into(),
        cost_metric: file.tune.cost.describe(),
        aggregate: file.tune.aggregate.name().into(),
        scenarios: objective.scenarios().len(),
        optimizer: file.tune.swarm.optimizer.name().into(),
        plant: PlantUsed {
            model: scenario.closed_loop.plant_kind.name().into(),
            torque_limit_nm: scenario.closed_loop.limits.torque,
            wheel_speed_limit_radps: scenario.closed_loop.limits.wheel_speed,
            estimator: scenario.estimator.is_some(),
        },
        params: Vec::new(),
        best_cost: f64::NAN,
        swarm_best_cost: f64::NAN,
        polish: None,
        iterations: 0,
        evaluations: 0,
        stop_reason: StopReason::Cancelled,
        runs: 0,
        failed_runs: 0,
        evaluations_stopped_early: 0,
        runs_stopped_early: 0,
        simulated_time_skipped: 0.0,
        swarm_size: 0,
        seed: 0,
        seconds: 0.0,
        threads: 0,
        best_history: Vec::new(),
        mean_history: Vec::new(),
    }
}

/// Tunes `scenario` with `objective` from `start` ([`Tuning`]: the optimizer, then the polish);
/// after every whole iteration `save` sees the tuning. A cancellation (the objective's flag)
/// keeps the state from before the iteration it cut, so that the checkpoint resumes exactly.
pub fn tune_scenario(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    start: Start,
    bar: &ProgressBar,
    save: &mut dyn FnMut(&Tuning) -> CliResult<()>,
) -> CliResult<Tuned> {
    let (options, polish) = (file.tune.swarm.clone(), file.tune.polish);
    let mut tuning = match start {
        Start::Resume(c) => {
            Tuning::resume(objective, &options, polish, *c).map_err(|e| CliError::Input(e.to_string()))?
        }
        Start::Seed(seed) => Tuning::start(objective, options, polish, seed).map_err(|e| match e {
            StartError::Options(e) => file.error("tune.swarm", e.to_string()).into(),
            StartError::Cancelled => CliError::Run(StartError::Cancelled.to_string()),
        })?,
    };
    bar.set_length(file.tune.swarm.max_iterations_for(objective.params().len()) as u64);
    let show = |i: &IterationInfo<'_>| {
        bar.set_position(i.iteration as u64);
        bar.set_message(format!("best {:.6}", i.best_cost));
    };
    show(&tuning.swarm().info());
    tuning.run(objective, &mut |t: &Tuning, _: &GainObjective| {
        show(&t.swarm().info());
        save(t)
    })?;
    bar.finish_and_clear();
    Ok(conclude(file, scenario, objective, &tuning))
}

/// The report of a tuning and the tuned scenario.
pub fn conclude(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    tuning: &Tuning,
) -> Tuned {
    let o = tuning.outcome(objective);
    let report = TuneReport {
        params: objective
            .params()
            .iter()
            .zip(&o.position)
            .map(|(p, v)| TunedValue {
                name: p.name.clone(),
                min: p.min,
                max: p.max,
                value: *v,
                on_bound: p.on_bound(*v).map(String::from),
            })
            .collect(),
        best_cost: o.cost,
        swarm_best_cost: o.result.best_cost,
        polish: o.polished.as_ref().map(|p| PolishSummary {
            method: "nelder_mead".into(),
            evaluations: p.evaluations,
            start_cost: p.start_cost,
            cost: p.cost,
        }),
        iterations: o.result.iterations,
        evaluations: o.result.evaluations,
        stop_reason: o.result.stop_reason,
        runs: o.counters.runs,
        failed_runs: o.counters.failures,
        evaluations_stopped_early: o.result.stopped_early,
        runs_stopped_early: o.counters.stopped_runs,
        simulated_time_skipped: o.counters.skipped_share(),
        swarm_size: tuning.swarm().size(),
        seed: o.seed,
        seconds: o.seconds,
        threads: rayon::current_num_threads(),
        best_history: o.result.best_history.clone(),
        mean_history: o.result.mean_history.clone(),
        ..describe(file, scenario, objective)
    };
    let cut = o.result.stop_reason == StopReason::Cancelled;
    let checkpoint = cut.then(|| tuning.checkpoint(objective));
    Tuned { scenario: objective.apply(scenario, &o.position), result: o.result, report, checkpoint }
}

/// Tunes `scenario` once, from the file's seed, with no checkpoint and no interruption: the
/// tuning inside `compare` and `reproduce`, which keep nothing to resume.
pub fn tune_once(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    bar: &ProgressBar,
) -> CliResult<Tuned> {
    tune_scenario(file, scenario, objective, Start::Seed(file.tune.seed), bar, &mut |_| Ok(()))
}
