//! The bound on a command's total work (`--max-work`): each size of a scenario is bounded where
//! its key is read, but their product is not, and an MPC run of 1e8 steps or a campaign of 1e6
//! cases of 1e8 steps each would validate and then run for days. A command estimates its work
//! with the core's [`run_work`] before it starts, and refuses what is above the bound.

use crate::error::{CliError, CliResult};
use std::sync::OnceLock;
use waylay_core::sim::{run_work, QP_SOLVE_STEPS};
use waylay_core::tune::GainObjective;
use waylay_scenario::ScenarioFile;

/// The default bound, in integration-step equivalents: at the 0.2 us a step of the paper's run
/// costs here, under two core-hours. The estimates are upper bounds (a swarm runs to its
/// iteration limit): the largest job the README shows, `compare --tune` over the twenty pairs of
/// the paper's circle, is estimated at 2.1e10 (it takes minutes), and an MPC run of 1e8 steps
/// at a 0.1 ms period at 4e10 (refused).
pub const DEFAULT_MAX_WORK: f64 = 3e10;

static MAX_WORK: OnceLock<f64> = OnceLock::new();

/// Sets the bound for this process (`--max-work`); the first call wins.
pub fn set_max(steps: f64) {
    let _ = MAX_WORK.set(steps);
}

fn max() -> f64 {
    MAX_WORK.get().copied().unwrap_or(DEFAULT_MAX_WORK)
}

/// Refuses (exit 2) `count` of `unit` (runs, cases, evaluations) of `per` steps each when their
/// product is above the bound; `what` names the job in the message.
pub fn check(what: &str, count: f64, unit: &str, per: f64) -> CliResult<()> {
    let total = count * per;
    if total <= max() {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "{what} would simulate about {total:.2e} integration steps ({count:.3e} {unit} of {per:.3e} steps, an MPC \
         solve counted as {QP_SOLVE_STEPS} steps), above --max-work {:.2e}; shorten it, or raise --max-work if you \
         mean it",
        max()
    )))
}

/// The runs one tuning of `objective` may take at most: the optimizer's population times its
/// iterations plus the initial one, and the polish; each run of every scenario it averages.
pub fn tuning(file: &ScenarioFile, objective: &GainObjective) -> (f64, f64) {
    let options = &file.tune.swarm;
    let n = objective.params().len();
    let evaluations = options.swarm_size_for(n) as f64 * (options.max_iterations_for(n) as f64 + 1.0)
        + file.tune.polish.map_or(0.0, |p| p.max_evaluations as f64);
    (evaluations, objective.scenarios().iter().map(run_work).sum())
}
