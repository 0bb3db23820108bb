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
use crate::KinematicController;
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
                    let x: Vec<f64> =
                        self.params().iter().map(|p| s.controller.param(&p.name).unwrap_or(p.min)).collect();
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

    /// [`Objective::cost_below`]: the cost, or `NotBelow` once the cases' costs so far prove it
    /// at least `bound`.
    pub(super) fn cost_within(&self, x: &[f64], bound: f64) -> Bounded {
        if !(bound.is_finite() && self.can_bound()) {
            return Bounded::Cost(self.cost(x));
        }
        let cases = self.scenarios();
        let mut lower = std::vec![0.0; cases.len()];
        let mut scratch = Vec::with_capacity(cases.len());
        let mut proven = |lower: &[f64]| {
            scratch.clear();
            scratch.extend_from_slice(lower);
            self.aggregate_of(&mut scratch) >= bound
        };
        let order = self.hardest_first();
        for (k, &i) in order.iter().enumerate() {
            let Some(s) = cases.get(i) else { continue };
            let case = self.run_case(s, x, |sim| {
                let now = sim.time_now();
                let at_least = self.run_cost().lower_bound(&sim.metrics(), now, s.horizon).min(self.penalty);
                if let (true, Some(slot)) = (at_least.is_finite(), lower.get_mut(i)) {
                    *slot = at_least;
                }
                let stop = proven(&lower);
                if stop {
                    self.account(s.horizon, now);
                }
                stop
            });
            let cost = self.count(case);
            if case != Case::Stopped {
                self.account(s.horizon, s.horizon);
                if let Some(slot) = lower.get_mut(i) {
                    *slot = cost;
                }
            }
            let rest = order.get(k + 1..).unwrap_or_default();
            if case == Case::Stopped || (!rest.is_empty() && proven(&lower)) {
                for r in rest.iter().filter_map(|&r| cases.get(r)) {
                    self.account(r.horizon, 0.0);
                    self.count(Case::Stopped);
                }
                return Bounded::NotBelow;
            }
        }
        // Every case ran to its end: `lower` holds their costs, as `cost` would have them.
        Bounded::Cost(self.aggregate_of(&mut lower))
    }
}
