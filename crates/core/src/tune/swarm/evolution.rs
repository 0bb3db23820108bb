//! Differential evolution's move (Storn and Price 1997, SciPy's `differential_evolution`
//! defaults): the population is the members' best points `p`, and each generation writes one
//! trial point per member into `x`; the swarm's evaluation and selection then keep the better.

use super::Swarm;
use crate::tune::{Evolution, Mutation};
use rand::Rng;
use std::vec::Vec;

impl Swarm {
    /// Writes each member's trial point into `x`: the mutant `b + F (p_r1 - p_r2)` (`F` drawn
    /// once per generation in `differential_weight`; `b` the best member or a random one;
    /// `r1`, `r2` distinct members other than `i` and `b`), crossed with `p_i` (each component
    /// from the mutant with probability `crossover`, one always); a component outside the bounds
    /// is redrawn uniformly inside them, as SciPy does. All random numbers are drawn here, in
    /// member order.
    pub(super) fn evolve(&mut self, e: &Evolution) {
        let n = self.p.len();
        let d = self.bounds.len();
        let (f_lo, f_hi) = e.differential_weight;
        let f = f_lo + (f_hi - f_lo) * self.rng.random::<f64>();
        let best = (0..n).min_by(|a, b| self.cost(*a).total_cmp(&self.cost(*b))).unwrap_or(0);
        for i in 0..n {
            let base = match e.mutation {
                Mutation::Best1Bin => best,
                Mutation::Rand1Bin => self.pick(n, &[i]),
            };
            let r1 = self.pick(n, &[i, base]);
            let r2 = self.pick(n, &[i, base, r1]);
            let forced = self.rng.random_range(0..d.max(1));
            let trial: Vec<f64> = (0..d)
                .map(|j| {
                    let target = self.coord(i, j);
                    let cross = self.rng.random::<f64>() < e.crossover || j == forced;
                    let v = self.coord(base, j) + f * (self.coord(r1, j) - self.coord(r2, j));
                    let (lo, hi) = self.range(j);
                    match (cross, v >= lo && v <= hi) {
                        (false, _) => target,
                        (true, true) => v,
                        (true, false) => lo + (hi - lo) * self.rng.random::<f64>(),
                    }
                })
                .collect();
            if let Some(x) = self.x.get_mut(i) {
                *x = trial;
            }
        }
    }

    /// A member uniformly among those not in `not` (the first not excluded if all are, which
    /// only a population below 4 would give, and the options refuse).
    fn pick(&mut self, n: usize, not: &[usize]) -> usize {
        let free = (0..n).filter(|m| !not.contains(m)).count().max(1);
        let mut k = self.rng.random_range(0..free);
        for m in 0..n {
            if !not.contains(&m) {
                if k == 0 {
                    return m;
                }
                k -= 1;
            }
        }
        0
    }

    fn cost(&self, i: usize) -> f64 {
        self.pf.get(i).copied().unwrap_or(f64::MAX)
    }

    fn coord(&self, i: usize, j: usize) -> f64 {
        self.p.get(i).and_then(|p| p.get(j)).copied().unwrap_or(0.0)
    }

    fn range(&self, j: usize) -> (f64, f64) {
        let lo = self.bounds.lower().get(j).copied().unwrap_or(0.0);
        (lo, self.bounds.upper().get(j).copied().unwrap_or(lo))
    }
}
