//! The cost function the swarm minimizes.

use std::vec::Vec;

/// What an evaluation under a bound found: the cost, or the proof that it is no lower than the
/// bound (the run stopped as soon as its partial cost showed it, and its cost was not computed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bounded {
    /// The cost, evaluated to the end.
    Cost(f64),
    /// The cost is at least the bound.
    NotBelow,
}

/// A cost function of a position (one value per tuned variable). Evaluated from several threads
/// at once. A non-finite cost counts as the worst cost.
pub trait Objective: Sync {
    /// The cost at `x` (lower is better).
    fn cost(&self, x: &[f64]) -> f64;

    /// The cost at `x`, or [`Bounded::NotBelow`] once it is proven to be at least `bound` (s,
    /// or whatever unit the cost has): a swarm only compares a new cost with a bound it already
    /// holds, and needs no more than that comparison. An answer of `NotBelow` must be exact:
    /// the cost [`Objective::cost`] gives at `x` is `>= bound`. The default evaluates the cost.
    fn cost_below(&self, x: &[f64], bound: f64) -> Bounded {
        let _ = bound;
        Bounded::Cost(self.cost(x))
    }

    /// [`Objective::cost_below`] for a point evaluated alone, as a local search does one at a
    /// time (nothing else keeps the threads busy meanwhile). The default is `cost_below`.
    fn cost_below_alone(&self, x: &[f64], bound: f64) -> Bounded {
        self.cost_below(x, bound)
    }

    /// Called before each iteration's evaluations, from one thread: the bounds they will get
    /// (`bounds[i]`, the cost of the point `holders[i]`, a member's best; none before the
    /// initial population's). An objective may prepare from them how it evaluates under each;
    /// nothing it does here may change a cost. The default does nothing.
    fn before_bounded(&self, holders: &[Vec<f64>], bounds: &[f64]) {
        let _ = (holders, bounds);
    }
}

impl<F: Fn(&[f64]) -> f64 + Sync + ?Sized> Objective for F {
    fn cost(&self, x: &[f64]) -> f64 {
        self(x)
    }
}
