//! Evaluations that stop when they cannot win. An evaluation under a bound runs its cases one
//! after the other (the swarm's members run in parallel); the finished cases' costs, the
//! running case's partial cost and 0 for the cases still to run make a lower bound on the
//! evaluation's cost, and once it reaches the bound the evaluation stops. The answer is exact, not a guess: each number is at
//! most the cost its case will end with ([`Cost::lower_bound`](super::Cost::lower_bound), or the
//! failure penalty), and the aggregates only grow with each case's cost, in floating point too
//! (a mean in a fixed order, a maximum, the sum of the sorted worst). The cases run in a fixed
//! order (the hardest first) and each decision reads only them, so which evaluations stop does
//! not depend on the threads either.

use super::gains::{Case, GainObjective};
use super::{Bounded, Objective};
use crate::sim::Simulation;
use crate::Parameters;
use std::vec::Vec;

impl GainObjective {
    /// Whether a lower bound on an evaluation can be proven as its runs go: the cost grows with
    /// its metrics (each at least 0) and the penalty is at least 0, so 0 bounds a case not run.
    fn can_bound(&self) -> bool {
        self.run_cost().grows_with_its_metrics() && self.penalty >= 0.0
    }

    /// The cases in the order a bounded evaluation runs them: the costliest first at the
    /// scenarios' own parameters (ties in their order), so that the cases most likely to prove
    /// an evaluation above its bound come first. A function of the scenarios alone, computed
    /// once: every evaluation, thread and resumed tune has the same (those few runs are not
    /// counted among the evaluations' runs, so that a resumed tune counts what an
    /// uninterrupted one does).
    fn hardest_first(&self) -> &[usize] {
        self.case_order.get_or_init(|| {
            if self.scenarios().len() < 2 {
                return std::vec![0];
            }
            let own: Vec<f64> = self
                .scenarios()
                .iter()
                .map(|s| {
                    let x: Vec<f64> = self
                        .params()
                        .iter()
                        .map(|p| s.closed_loop.controller.param(&p.name).unwrap_or(p.min))
                        .collect();
                    self.scenario_cost(s, &x).unwrap_or(self.penalty)
                })
                .collect();
            let mut order: Vec<usize> = (0..own.len()).collect();
            order.sort_by(|&a, &b| {
                own.get(b).copied().unwrap_or(0.0).total_cmp(&own.get(a).copied().unwrap_or(0.0))
            });
            order
        })
    }

    /// [`Objective::cost_below`] (`width` 1: the swarm's members keep the threads busy) and
    /// [`Objective::cost_below_alone`] (`width` [`ALONE`]): the cost, or `NotBelow` once the
    /// cases' costs so far prove it at least `bound`. The cases run in batches of `width`, in
    /// parallel within a batch; a running case's decision reads the batches before its own and
    /// its own partial cost, never a sibling's, so which evaluations stop is the same whatever
    /// the threads.
    pub(super) fn cost_within(&self, x: &[f64], bound: f64, width: usize) -> Bounded {
        if !(bound.is_finite() && self.can_bound()) {
            return Bounded::Cost(self.cost(x));
        }
        let cases = self.scenarios();
        let mut lower = std::vec![0.0; cases.len()];
        let order = self.hardest_first();
        let batches: Vec<&[usize]> = order.chunks(width.max(1)).collect();
        for (k, batch) in batches.iter().enumerate() {
            let before = lower.clone();
            let outcomes = map_indices(batch, |i| {
                let s = cases.get(i)?;
                let case =
                    self.run_case(s, x, |sim| self.proven_by(&before, i, sim, s.closed_loop.horizon, bound));
                Some((i, case, self.count(case)))
            });
            let mut stopped = false;
            for (i, case, cost) in outcomes.into_iter().flatten() {
                if case == Case::Stopped {
                    stopped = true;
                } else if let Some(slot) = lower.get_mut(i) {
                    let horizon = cases.get(i).map_or(0.0, |s| s.closed_loop.horizon);
                    self.account(horizon, horizon);
                    *slot = cost;
                }
            }
            let rest: Vec<usize> =
                batches.get(k + 1..).unwrap_or_default().iter().flat_map(|b| b.iter().copied()).collect();
            if stopped || (!rest.is_empty() && self.aggregate_of(&mut lower.clone()) >= bound) {
                for r in rest.iter().filter_map(|&r| cases.get(r)) {
                    self.account(r.closed_loop.horizon, 0.0);
                    self.count(Case::Stopped);
                }
                return Bounded::NotBelow;
            }
        }
        // Every case ran to its end: `lower` holds their costs, as `cost` would have them.
        Bounded::Cost(self.aggregate_of(&mut lower))
    }

    /// Whether case `i`'s run is to stop: the cases finished before its batch (`before`) and
    /// its own partial cost (or the penalty, should it fail) prove the evaluation at least
    /// `bound`.
    fn proven_by(&self, before: &[f64], i: usize, sim: &Simulation<f64>, horizon: f64, bound: f64) -> bool {
        let now = sim.time_now();
        let at_least = self.run_cost().lower_bound(&sim.metrics(), now, horizon).min(self.penalty);
        if !at_least.is_finite() {
            return false;
        }
        let mut all = before.to_vec();
        if let Some(slot) = all.get_mut(i) {
            *slot = at_least;
        }
        let stop = self.aggregate_of(&mut all) >= bound;
        if stop {
            self.account(horizon, now);
        }
        stop
    }
}

/// The width of an evaluation's batches when it is evaluated alone (the polish's one point at a
/// time): enough to keep a few threads busy, fixed so that what stops does not depend on them.
pub(super) const ALONE: usize = 4;

/// `f` of each index, in parallel where there are threads, in order.
#[cfg(not(target_arch = "wasm32"))]
fn map_indices<R: Send>(indices: &[usize], f: impl Fn(usize) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    indices.par_iter().map(|&i| f(i)).collect()
}

/// The browser's module has one thread.
#[cfg(target_arch = "wasm32")]
fn map_indices<R>(indices: &[usize], f: impl Fn(usize) -> R) -> Vec<R> {
    indices.iter().map(|&i| f(i)).collect()
}
