//! A local polish after the optimizer, as MATLAB's `particleswarm` offers with `HybridFcn`: a
//! bounded Nelder-Mead simplex search from the best point, restarted from its result with a
//! simplex five times smaller each time a run finds nothing better (the paper's costs are rugged
//! at small scales, where one simplex collapses on the first step). Deterministic, and never
//! worse than where it starts. A reflected, expanded or contracted point is only compared with
//! one cost the simplex holds, so it is evaluated under that bound
//! ([`Objective::cost_below_alone`]); the simplex's own points are evaluated to the end.

use super::{Bounded, Bounds, Objective};
use serde::{Deserialize, Serialize};
use std::vec::Vec;

/// Options of the polish.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolishOptions {
    /// Most objective evaluations.
    pub max_evaluations: usize,
    /// Stop once the simplex's costs differ by at most this, relative to the best.
    pub tolerance: f64,
    /// The first simplex's edge, as a fraction of each variable's range.
    pub initial_step: f64,
    /// The smallest edge a restart may use: a run that finds nothing better than the best so far
    /// restarts from it with an edge five times smaller, down to this.
    pub smallest_step: f64,
}

impl Default for PolishOptions {
    /// 200 evaluations, a relative tolerance of 1e-9, an edge of 5 % of each range, restarts
    /// down to 0.01 % of it.
    fn default() -> Self {
        Self { max_evaluations: 200, tolerance: 1e-9, initial_step: 0.05, smallest_step: 1e-4 }
    }
}

/// What the polish did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PolishResult {
    /// The best point found (the start if nothing better was).
    pub position: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// The cost it started from.
    pub start_cost: f64,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

fn clamp(x: &mut [f64], b: &Bounds) {
    for ((v, lo), hi) in x.iter_mut().zip(b.lower()).zip(b.upper()) {
        *v = v.clamp(*lo, *hi);
    }
}

fn toward(a: &[f64], b: &[f64], t: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect()
}

/// Orders simplex points by cost (one function, so one sort in the code, used twice).
fn by_cost(a: &(Vec<f64>, f64), b: &(Vec<f64>, f64)) -> core::cmp::Ordering {
    a.1.total_cmp(&b.1)
}

fn finite_or_worst(c: f64) -> f64 {
    if c.is_finite() {
        c
    } else {
        f64::MAX
    }
}

fn cost_of(objective: &(impl Objective + ?Sized), x: &[f64]) -> f64 {
    finite_or_worst(objective.cost(x))
}

/// The cost at `x` if it is below `bound`, `None` when it is proven not to be: the simplex only
/// compares a reflected, expanded or contracted point with one cost it holds, so that is all
/// such a point needs to be evaluated to.
fn cost_below(objective: &(impl Objective + ?Sized), x: &[f64], bound: f64) -> Option<f64> {
    match objective.cost_below_alone(x, bound) {
        Bounded::Cost(c) => Some(finite_or_worst(c)),
        Bounded::NotBelow => None,
    }
}

/// Nelder-Mead (reflection 1, expansion 2, contraction 1/2, shrink 1/2) from `start` (cost
/// `start_cost`), every point clamped into `bounds`.
///
/// ```
/// use waylay_core::tune::{polish, Bounds, PolishOptions};
/// let f = |x: &[f64]| (x[0] - 1.0).powi(2) + 10.0 * (x[1] + 2.0).powi(2);
/// let b = Bounds::new(vec![(-5.0, 5.0), (-5.0, 5.0)]).unwrap();
/// let r = polish(&f, &b, &[3.0, 3.0], f(&[3.0, 3.0]), PolishOptions::default());
/// assert!(r.cost < 1e-8 && r.cost <= r.start_cost && r.evaluations <= 200);
/// ```
pub fn polish(
    objective: &(impl Objective + ?Sized),
    bounds: &Bounds,
    start: &[f64],
    start_cost: f64,
    opts: PolishOptions,
) -> PolishResult {
    let mut best = PolishResult { position: start.to_vec(), cost: start_cost, start_cost, evaluations: 0 };
    let mut step = opts.initial_step;
    while best.evaluations + start.len() + 3 <= opts.max_evaluations && step >= opts.smallest_step {
        let budget = PolishOptions { max_evaluations: opts.max_evaluations - best.evaluations, ..opts };
        let r = nelder_mead(objective, bounds, &best.position, best.cost, budget, step);
        best.evaluations += r.evaluations;
        if r.cost < best.cost {
            (best.position, best.cost) = (r.position, r.cost);
        } else {
            step /= 5.0;
        }
    }
    best
}

/// The objective with its evaluations counted.
struct Counted<'a, O: ?Sized> {
    objective: &'a O,
    evaluations: core::cell::Cell<usize>,
}

impl<O: Objective + ?Sized> Counted<'_, O> {
    fn full(&self, x: &[f64]) -> f64 {
        self.evaluations.set(self.evaluations.get() + 1);
        cost_of(self.objective, x)
    }

    fn below(&self, x: &[f64], bound: f64) -> Option<f64> {
        self.evaluations.set(self.evaluations.get() + 1);
        cost_below(self.objective, x, bound)
    }

    fn spent(&self) -> usize {
        self.evaluations.get()
    }
}

/// A point of the simplex and its cost.
type Vertex = (Vec<f64>, f64);

/// One Nelder-Mead run from `start` with an initial simplex of edge `step` (a fraction of each
/// range), until the simplex collapses or the evaluations run out.
fn nelder_mead(
    objective: &(impl Objective + ?Sized),
    bounds: &Bounds,
    start: &[f64],
    start_cost: f64,
    opts: PolishOptions,
    step: f64,
) -> PolishResult {
    let f = Counted { objective, evaluations: core::cell::Cell::new(0) };
    let mut simplex = initial_simplex(&f, bounds, start, start_cost, step);
    while f.spent() + 2 <= opts.max_evaluations {
        simplex.sort_by(by_cost);
        let (Some(best), Some(worst), Some(second)) = (
            simplex.first().cloned(),
            simplex.last().cloned(),
            simplex.len().checked_sub(2).and_then(|k| simplex.get(k).map(|p| p.1)),
        ) else {
            break;
        };
        if (worst.1 - best.1).abs() <= opts.tolerance * best.1.abs().max(1e-300) {
            break;
        }
        match replacement(&f, &simplex, bounds, &best, &worst, second) {
            Some(p) => {
                if let Some(last) = simplex.last_mut() {
                    *last = p;
                }
            }
            None => {
                // Shrink towards the best point.
                for p in simplex.iter_mut().skip(1) {
                    if f.spent() >= opts.max_evaluations {
                        break;
                    }
                    p.0 = toward(&best.0, &p.0, 0.5);
                    p.1 = f.full(&p.0);
                }
            }
        }
    }
    simplex.sort_by(by_cost);
    let (position, cost) = match simplex.first() {
        Some((x, c)) if *c < start_cost => (x.clone(), *c),
        _ => (start.to_vec(), start_cost),
    };
    PolishResult { position, cost, start_cost, evaluations: f.spent() }
}

/// The start and one point `step` of each range along each axis from it (inwards on an upper
/// bound).
fn initial_simplex<O: Objective + ?Sized>(
    f: &Counted<'_, O>,
    bounds: &Bounds,
    start: &[f64],
    start_cost: f64,
    step: f64,
) -> Vec<Vertex> {
    let mut simplex: Vec<Vertex> = std::vec![(start.to_vec(), start_cost)];
    for (i, (lo, hi)) in bounds.lower().iter().zip(bounds.upper()).enumerate().take(start.len()) {
        let mut x = start.to_vec();
        let step = (hi - lo) * step;
        if let Some(v) = x.get_mut(i) {
            *v = if *v + step <= *hi { *v + step } else { *v - step };
        }
        clamp(&mut x, bounds);
        let c = f.full(&x);
        simplex.push((x, c));
    }
    simplex
}

/// The point that replaces the worst: its reflection through the others' centroid, expanded
/// when it beats the best, or else the contraction; `None` when none improves (then the simplex
/// shrinks). Each trial is evaluated under the one cost it must beat.
fn replacement<O: Objective + ?Sized>(
    f: &Counted<'_, O>,
    simplex: &[Vertex],
    bounds: &Bounds,
    best: &Vertex,
    worst: &Vertex,
    second: f64,
) -> Option<Vertex> {
    let n = simplex.len().saturating_sub(1);
    let centroid: Vec<f64> =
        (0..n).map(|d| simplex.iter().take(n).filter_map(|p| p.0.get(d)).sum::<f64>() / n as f64).collect();
    let mut reflected = toward(&centroid, &worst.0, -1.0);
    clamp(&mut reflected, bounds);
    match f.below(&reflected, second) {
        Some(fr) if fr < best.1 => {
            let mut expanded = toward(&centroid, &worst.0, -2.0);
            clamp(&mut expanded, bounds);
            Some(match f.below(&expanded, fr) {
                Some(fe) if fe < fr => (expanded, fe),
                _ => (reflected, fr),
            })
        }
        Some(fr) if fr < second => Some((reflected, fr)),
        _ => {
            let contracted = toward(&centroid, &worst.0, 0.5);
            f.below(&contracted, worst.1).filter(|fc| *fc < worst.1).map(|fc| (contracted, fc))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn never_worse_than_the_start_and_always_within_the_bounds() {
        let b = Bounds::new(std::vec![(0.1, 100.0), (0.1, 100.0)]).unwrap();
        let seen = std::sync::Mutex::new(Vec::new());
        // A cliff: the cost jumps up just right of the start, and is lowest at the bounds' corner.
        let f = |x: &[f64]| {
            seen.lock().unwrap().push(x.to_vec());
            if x[0] > 50.0001 {
                10.0
            } else {
                (x[0] - 0.1).abs() + (x[1] - 100.0).abs()
            }
        };
        let start = [50.0, 50.0];
        let r = polish(&f, &b, &start, f(&start), PolishOptions::default());
        assert!(r.cost <= r.start_cost);
        assert!(seen
            .lock()
            .unwrap()
            .iter()
            .all(|x| x.iter().zip([0.1, 0.1]).all(|(v, lo)| *v >= lo) && x.iter().all(|v| *v <= 100.0)));
        // A start that is already the best stays.
        let flat = |_: &[f64]| 1.0;
        let r = polish(&flat, &b, &start, 1.0, PolishOptions::default());
        assert_eq!((r.position.as_slice(), r.cost), (&start[..], 1.0));
    }

    #[test]
    fn finds_the_minimum_of_a_bowl_on_a_bound() {
        let b = Bounds::new(std::vec![(0.0, 1.0), (0.0, 1.0), (0.0, 1.0)]).unwrap();
        let f = |x: &[f64]| (x[0] - 2.0).powi(2) + (x[1] - 0.5).powi(2) + (x[2] - 0.25).powi(2);
        let r = polish(
            &f,
            &b,
            &[0.2, 0.2, 0.2],
            f(&[0.2, 0.2, 0.2]),
            PolishOptions { max_evaluations: 400, ..Default::default() },
        );
        assert!((r.position[0] - 1.0).abs() < 1e-4 && (r.position[1] - 0.5).abs() < 1e-4, "{:?}", r.position);
    }
}
