//! What the commands compute, shared so that no command imports another: a traced run, a tuning
//! (from a seed or a checkpoint, with progress, cancellation that keeps the state from before the
//! cut iteration, and the report), and the progress bar.

use crate::error::{CliError, CliResult};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use waylay_core::closed_loop::{Observer, StepRecord};
use waylay_core::sim::{RunResult, Scenario, Simulation, Trace};
use waylay_core::tune::{polish, GainObjective, IterationInfo, PolishResult, StopReason, Swarm, SwarmResult};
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

/// The checkpoint format this version writes and reads (3: a SHA-256 fingerprint and a seal).
pub const CHECKPOINT_FORMAT: u32 = 4;
/// The largest checkpoint read (bytes).
pub const MAX_CHECKPOINT_BYTES: u64 = 256 << 20;

/// A saved tuning: the swarm and the counters, tied to the tuning problem it was made from.
#[derive(Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// Format version ([`CHECKPOINT_FORMAT`]).
    pub format: u32,
    /// Fingerprint of the validated tuning problem (scenarios, parameters, cost, swarm options).
    pub problem_fingerprint: String,
    /// The swarm's seed.
    pub seed: u64,
    /// What the runs so far came to.
    pub counters: Counters,
    /// Wall-clock seconds so far.
    pub seconds: f64,
    /// The whole swarm.
    pub swarm: Swarm,
    /// SHA-256 of the checkpoint written with this field empty: a hand edit that keeps every
    /// invariant (a generator position, a stop reason, a velocity) still breaks it.
    pub seal: String,
}

impl Checkpoint {
    /// The seal of everything but the seal.
    fn computed_seal(&self) -> Result<String, serde_json::Error> {
        let unsealed = Self { seal: String::new(), ..self.clone() };
        Ok(crate::digest::sha256_hex(serde_json::to_string(&unsealed)?.as_bytes()))
    }

    /// The checkpoint as JSON, sealed.
    pub fn to_sealed_json(mut self) -> Result<String, serde_json::Error> {
        self.seal = self.computed_seal()?;
        serde_json::to_string(&self)
    }

    /// Whether the seal is the one this content has.
    pub fn seal_holds(&self) -> bool {
        self.computed_seal().is_ok_and(|s| s == self.seal)
    }
}

/// The fingerprint of what a tuning computes: its scenarios, tuned parameters, cost, aggregate,
/// penalty and swarm options, as validated (a comment or a reordered key does not change it).
pub fn fingerprint(file: &ScenarioFile, objective: &GainObjective) -> String {
    use std::fmt::Write;
    let mut h = crate::digest::Hasher::default();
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
    h.finish()
}

/// What a tuning's runs came to, carried across a checkpoint.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counters {
    /// Simulations run (those stopped early among them).
    pub runs: u64,
    /// Simulations that failed (of those run to the end).
    pub failures: u64,
    /// Simulations stopped once their evaluation was proven no better than its bound.
    pub stopped_runs: u64,
    /// Simulated time run (ns).
    pub simulated_ns: u64,
    /// Simulated time the stopped runs skipped (ns).
    pub skipped_ns: u64,
}

impl Counters {
    /// These counts plus what `objective` counted.
    pub fn plus(self, objective: &GainObjective) -> Self {
        let (simulated, skipped) = objective.simulated_nanoseconds();
        Self {
            runs: self.runs.saturating_add(objective.runs()),
            failures: self.failures.saturating_add(objective.failures()),
            stopped_runs: self.stopped_runs.saturating_add(objective.stopped_runs()),
            simulated_ns: self.simulated_ns.saturating_add(simulated),
            skipped_ns: self.skipped_ns.saturating_add(skipped),
        }
    }

    /// Whether the counts can be a tuning's (a hand edit may break them).
    pub fn consistent(&self) -> bool {
        self.failures.checked_add(self.stopped_runs).is_some_and(|n| n <= self.runs)
    }

    /// The share of the simulated time that stopping early skipped (0 to 1; 0 before any run).
    pub fn skipped_share(&self) -> f64 {
        let all = self.simulated_ns as f64 + self.skipped_ns as f64;
        if all > 0.0 {
            self.skipped_ns as f64 / all
        } else {
            0.0
        }
    }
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
    /// The result.
    pub result: SwarmResult,
    /// The report.
    pub report: TuneReport,
    /// The scenario with the tuned gains.
    pub scenario: Scenario<f64>,
    /// The swarm as it ended (for the checkpoint of an interrupted run).
    pub swarm: Swarm,
    /// What the runs of the saved swarm came to (before an interrupted iteration).
    pub counters: Counters,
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

/// The polish of a stopped swarm's best point (`[tune] polish`); when it is interrupted, the
/// swarm's result stands and the run is reported as interrupted.
fn polish_stage(
    file: &ScenarioFile,
    objective: &GainObjective,
    swarm: &Swarm,
    result: &mut SwarmResult,
    cancel: &AtomicBool,
) -> Option<PolishResult> {
    let opts = file.tune.polish?;
    if swarm.stopped() == Some(StopReason::Cancelled) {
        return None;
    }
    let p = polish(objective, &objective.bounds(), &result.best_position, result.best_cost, opts);
    if cancel.load(Ordering::Relaxed) {
        result.stop_reason = StopReason::Cancelled;
        return None;
    }
    Some(p)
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

/// A new swarm of the seed, or the checkpoint's, with the counters it carries.
fn start_swarm(
    file: &ScenarioFile,
    objective: &GainObjective,
    start: Start,
    cancel: &AtomicBool,
) -> CliResult<(Swarm, u64, (Counters, f64))> {
    match start {
        Start::Resume(c) => {
            let mut s = c.swarm;
            s.resume();
            Ok((s, c.seed, (c.counters, c.seconds)))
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
            Ok((s, seed, (Counters::default(), 0.0)))
        }
    }
}

/// Tunes `scenario` with `objective` from `start`; after every iteration `save` sees the swarm
/// and the counters. When `cancel` is set the interrupted iteration is discarded, so that the
/// swarm returned (stop reason `Cancelled`) resumes exactly. A stopped swarm's best point is then
/// polished (`[tune] polish`), unless that too is interrupted.
pub fn tune_scenario(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    start: Start,
    cancel: &AtomicBool,
    bar: &ProgressBar,
    save: &mut dyn FnMut(&Swarm, Counters, f64) -> CliResult<()>,
) -> CliResult<Tuned> {
    let clock = Instant::now();
    let (mut swarm, seed, (counted, seconds0)) = start_swarm(file, objective, start, cancel)?;
    bar.set_length(file.tune.swarm.max_iterations_for(objective.params().len()) as u64);
    let mut show = |i: &IterationInfo<'_>| {
        bar.set_position(i.iteration as u64);
        bar.set_message(format!("best {:.6}", i.best_cost));
    };
    show(&swarm.info());
    let mut counters = counted.plus(objective);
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
        counters = counted.plus(objective);
        save(&swarm, counters, seconds0 + clock.elapsed().as_secs_f64())?;
    }
    bar.finish_and_clear();
    let started = Started { seed, counted, seconds: seconds0, clock };
    Ok(conclude(file, scenario, objective, swarm, &started, cancel, counters))
}

/// Where a tuning's counts start: its seed, what a checkpoint counted, and the clock.
pub struct Started {
    /// The swarm's seed.
    pub seed: u64,
    /// What the runs before this process counted (a checkpoint's).
    pub counted: Counters,
    /// Wall-clock seconds before this process.
    pub seconds: f64,
    /// When this process started tuning.
    pub clock: Instant,
}

/// The end of a tuning whose swarm stopped (or was cancelled): the polish of its best point
/// (`[tune] polish`, unless cancelled), the report and the tuned scenario. `counters` are those
/// of the swarm as saved, for the checkpoint of an interrupted run.
pub fn conclude(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    swarm: Swarm,
    started: &Started,
    cancel: &AtomicBool,
    counters: Counters,
) -> Tuned {
    let mut result = swarm.result();
    let polished = polish_stage(file, objective, &swarm, &mut result, cancel);
    let position = polished.as_ref().map_or(&result.best_position, |p| &p.position).clone();
    let total = started.counted.plus(objective);
    let report = TuneReport {
        params: objective
            .params()
            .iter()
            .zip(&position)
            .map(|(p, v)| TunedValue {
                name: p.name.clone(),
                min: p.min,
                max: p.max,
                value: *v,
                on_bound: p.on_bound(*v).map(String::from),
            })
            .collect(),
        best_cost: polished.as_ref().map_or(result.best_cost, |p| p.cost),
        swarm_best_cost: result.best_cost,
        polish: polished.map(|p| PolishSummary {
            method: "nelder_mead".into(),
            evaluations: p.evaluations,
            start_cost: p.start_cost,
            cost: p.cost,
        }),
        iterations: result.iterations,
        evaluations: result.evaluations,
        stop_reason: result.stop_reason,
        runs: total.runs,
        failed_runs: total.failures,
        evaluations_stopped_early: result.stopped_early,
        runs_stopped_early: total.stopped_runs,
        simulated_time_skipped: total.skipped_share(),
        swarm_size: swarm.size(),
        seed: started.seed,
        seconds: started.seconds + started.clock.elapsed().as_secs_f64(),
        threads: rayon::current_num_threads(),
        best_history: result.best_history.clone(),
        mean_history: result.mean_history.clone(),
        ..describe(file, scenario, objective)
    };
    Tuned { scenario: objective.apply(scenario, &position), result, report, swarm, counters }
}

/// Tunes `scenario` once, from the file's seed, with no checkpoint and no interruption: the
/// tuning inside `compare` and `reproduce`, which keep nothing to resume.
pub fn tune_once(
    file: &ScenarioFile,
    scenario: &Scenario<f64>,
    objective: &GainObjective,
    bar: &ProgressBar,
) -> CliResult<Tuned> {
    let never = AtomicBool::new(false);
    tune_scenario(file, scenario, objective, Start::Seed(file.tune.seed), &never, bar, &mut |_, _, _| Ok(()))
}
