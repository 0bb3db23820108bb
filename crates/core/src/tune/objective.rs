//! The cost function the swarm minimizes.

/// A cost function of a position (one value per tuned variable). Evaluated from several threads
/// at once. A non-finite cost counts as the worst cost.
pub trait Objective: Sync {
    /// The cost at `x` (lower is better).
    fn cost(&self, x: &[f64]) -> f64;
}

impl<F: Fn(&[f64]) -> f64 + Sync + ?Sized> Objective for F {
    fn cost(&self, x: &[f64]) -> f64 {
        self(x)
    }
}
