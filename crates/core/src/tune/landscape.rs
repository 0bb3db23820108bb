//! The cost over a grid of two tuned parameters, to see the landscape the swarm searches
//! (its levels and cliffs), computed in parallel and the same whatever the number of threads.

use super::{Bounds, Objective};
#[cfg(not(target_family = "wasm"))]
use rayon::prelude::*;
use std::vec::Vec;

/// A grid of costs over the first two variables of `bounds` (the others held at `rest`).
#[derive(Clone, Debug, PartialEq)]
pub struct Landscape {
    /// The values of the first variable, `nx` of them from its lower to its upper bound.
    pub xs: Vec<f64>,
    /// The values of the second variable.
    pub ys: Vec<f64>,
    /// The costs, row by row: `costs[j * nx + i]` at `(xs[i], ys[j])`.
    pub costs: Vec<f64>,
}

impl Landscape {
    /// The cost at `(xs[i], ys[j])`.
    pub fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.costs.get(j * self.xs.len() + i).copied()
    }

    /// The grid point of least cost: `(x, y, cost)`.
    pub fn best(&self) -> Option<(f64, f64, f64)> {
        let nx = self.xs.len().max(1);
        self.costs
            .iter()
            .enumerate()
            .filter(|(_, c)| c.is_finite())
            .min_by(|a, b| a.1.total_cmp(b.1))
            .and_then(|(k, c)| Some((*self.xs.get(k % nx)?, *self.ys.get(k / nx)?, *c)))
    }
}

fn axis(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return std::vec![(lo + hi) / 2.0];
    }
    (0..n).map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64).collect()
}

/// Evaluates `objective` on an `nx` x `ny` grid over the first two variables of `bounds`, the
/// others at `rest` (its first two entries are replaced).
///
/// ```
/// use waylay_core::tune::{landscape, Bounds};
/// let f = |x: &[f64]| x[0] * x[0] + x[1];
/// let b = Bounds::new(vec![(-1.0, 1.0), (0.0, 2.0)]).unwrap();
/// let l = landscape(&f, &b, &[0.0, 0.0], 3, 2);
/// assert_eq!(l.xs, vec![-1.0, 0.0, 1.0]);
/// assert_eq!(l.at(2, 1), Some(3.0));
/// assert_eq!(l.best(), Some((0.0, 0.0, 0.0)));
/// ```
pub fn landscape(
    objective: &(impl Objective + ?Sized),
    bounds: &Bounds,
    rest: &[f64],
    nx: usize,
    ny: usize,
) -> Landscape {
    let (lo, hi) = (bounds.lower(), bounds.upper());
    let b = |k: usize| (lo.get(k).copied().unwrap_or(0.0), hi.get(k).copied().unwrap_or(0.0));
    let ((x0, x1), (y0, y1)) = (b(0), b(1));
    let (xs, ys) = (axis(x0, x1, nx), axis(y0, y1, ny));
    let cost_at = |k: usize| {
        let mut p = rest.to_vec();
        if let (Some(x), Some(y), Some(px)) = (xs.get(k % xs.len()), ys.get(k / xs.len()), p.get_mut(0)) {
            *px = *x;
            if let Some(py) = p.get_mut(1) {
                *py = *y;
            }
        }
        objective.cost(&p)
    };
    // In parallel where threads exist (not in the browser's wasm); the order is the grid's.
    #[cfg(not(target_family = "wasm"))]
    let costs = (0..xs.len() * ys.len()).into_par_iter().map(cost_at).collect();
    #[cfg(target_family = "wasm")]
    let costs = (0..xs.len() * ys.len()).map(cost_at).collect();
    Landscape { xs, ys, costs }
}
