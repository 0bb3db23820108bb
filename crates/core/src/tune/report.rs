//! What the swarm reports: why it stopped, each iteration, and the result.

use serde::{Deserialize, Serialize};
use std::vec::Vec;

/// Why the swarm stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The best cost changed by at most `function_tolerance` (relative) over the stall window.
    Stall,
    /// `max_iterations` reached.
    MaxIterations,
    /// The best cost reached `objective_limit`.
    ObjectiveLimit,
    /// `max_time` elapsed.
    TimeLimit,
    /// Cancelled from outside.
    Cancelled,
}

impl StopReason {
    /// A short description.
    pub fn describe(&self) -> &'static str {
        match self {
            Self::Stall => {
                "stall: relative change of the best cost within the tolerance over the stall window"
            }
            Self::MaxIterations => "maximum number of iterations reached",
            Self::ObjectiveLimit => "objective limit reached",
            Self::TimeLimit => "time limit reached",
            Self::Cancelled => "cancelled",
        }
    }
}

/// What an observer sees after each iteration (iteration 0 is the initial swarm).
#[derive(Clone, Copy, Debug)]
pub struct IterationInfo<'a> {
    /// Iteration number.
    pub iteration: usize,
    /// Best cost so far.
    pub best_cost: f64,
    /// Best position so far.
    pub best_position: &'a [f64],
    /// Mean cost of the swarm's current positions (failed runs at the worst cost, and
    /// evaluations stopped at their bound, excluded).
    pub mean_cost: f64,
    /// Inertia `W` for the next iteration.
    pub inertia: f64,
    /// Neighbourhood size for the next iteration.
    pub neighborhood: usize,
    /// Objective evaluations so far.
    pub evaluations: u64,
}

/// Sees every iteration. `()` ignores them; closures `FnMut(&IterationInfo)` work too.
pub trait SwarmObserver {
    /// Called after the initial swarm and after each iteration.
    fn iteration(&mut self, info: &IterationInfo<'_>);
}

impl SwarmObserver for () {
    fn iteration(&mut self, _: &IterationInfo<'_>) {}
}

impl<F: FnMut(&IterationInfo<'_>)> SwarmObserver for F {
    fn iteration(&mut self, info: &IterationInfo<'_>) {
        self(info)
    }
}

/// The outcome of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SwarmResult {
    /// Best position found.
    pub best_position: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
    /// Iterations run (not counting the initial swarm).
    pub iterations: usize,
    /// Objective evaluations.
    pub evaluations: u64,
    /// Of these, the evaluations stopped once they were proven no better than their member's
    /// best ([`crate::tune::Objective::cost_below`]).
    #[serde(default)]
    pub stopped_early: u64,
    /// Why it stopped.
    pub stop_reason: StopReason,
    /// Best cost after each iteration, starting with the initial swarm.
    pub best_history: Vec<f64>,
    /// Mean cost of the swarm's evaluations after each iteration (those stopped at their
    /// bound, and failed runs, left out).
    pub mean_history: Vec<f64>,
}
