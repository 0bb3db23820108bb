//! Checks that a swarm read back from a checkpoint is one the algorithm could have produced for
//! these options and bounds: an edited checkpoint is refused, not resumed.

use super::{Swarm, WORST};
use crate::tune::{Bounds, SwarmOptions, TuneError};
use std::format;

impl Swarm {
    /// Checks the swarm against the `options` and `bounds` of the tuning it should continue:
    /// same options and bounds, particles of the right number and dimension inside the bounds,
    /// finite velocities, the best cost the least personal best, and counters that agree with
    /// the iteration.
    pub fn verify(&self, options: &SwarmOptions, bounds: &Bounds) -> Result<(), TuneError> {
        let bad =
            |what: &str| Err(TuneError::new(format!("the checkpoint's swarm is not consistent: {what}")));
        if &self.options != options {
            return Err(TuneError::new("the checkpoint's swarm options differ from tune.swarm"));
        }
        if &self.bounds != bounds {
            return Err(TuneError::new("the checkpoint's bounds differ from tune.params"));
        }
        let (n, d) = (options.swarm_size_for(bounds.len()), bounds.len());
        let inside = |x: &[f64]| {
            x.len() == d
                && x.iter()
                    .zip(bounds.lower().iter().zip(bounds.upper()))
                    .all(|(v, (l, h))| *v >= *l && *v <= *h)
        };
        if [self.x.len(), self.v.len(), self.p.len(), self.pf.len()] != [n; 4] {
            return bad(&format!("expected {n} particles"));
        }
        if !self.x.iter().chain(&self.p).all(|x| inside(x)) || !inside(&self.best) {
            return bad("a position outside the bounds");
        }
        if !self.v.iter().all(|v| v.len() == d && v.iter().all(|c| c.is_finite())) {
            return bad("a velocity that is not finite");
        }
        let least = self.pf.iter().copied().fold(WORST, f64::min);
        if !self.pf.iter().all(|c| c.is_finite()) || self.best_cost != least {
            return bad("the best cost is not the least personal best");
        }
        let (w_lo, w_hi) = options.inertia_range;
        if !(self.inertia >= w_lo && self.inertia <= w_hi) {
            return bad("an inertia outside tune.swarm.inertia_range");
        }
        if self.iteration > options.max_iterations_for(d)
            || self.best_history.len() != self.iteration + 1
            || self.mean_history.len() != self.iteration + 1
            || self.evaluations != (n as u64).saturating_mul(self.iteration as u64 + 1)
            || self.stall_counter > self.iteration
            || self.stopped_early > self.evaluations
        {
            return bad("the iteration, the histories and the evaluations disagree");
        }
        let widest = n.saturating_sub(1).max(self.min_neighborhood);
        if !(1..=widest).contains(&self.neighborhood) || self.min_neighborhood > n.max(2) {
            return bad("a neighbourhood outside the swarm");
        }
        if !(self.elapsed.is_finite() && self.elapsed >= 0.0) {
            return bad("a negative or non-finite elapsed time");
        }
        Ok(())
    }
}
