//! The order a bounded evaluation runs its cases in: the order in which the point holding its
//! bound (the member's best) found them costliest. A candidate near a member's best tends to
//! do worst where that best did, so its worst cases, the ones that prove it above the bound
//! soonest under a CVaR, a maximum or a mean, run first.
//!
//! The orders are known between iterations only: a full evaluation records its cases' costs
//! under its cost's bits ([`CaseOrders::record`]), and before the next iteration
//! [`CaseOrders::keep`] keeps those of the members' bests (the bounds that iteration's
//! evaluations get) and drops the rest. Evaluations read only what was kept before their
//! iteration began, so the order, and which evaluations stop, do not depend on the threads or
//! on which evaluation finished first. The polish, which evaluates one point after another,
//! keeps its start's (the optimizer's best) and reads the others' as they are recorded. A
//! resumed tuning, which recomputes its members' bests' orders, stops the evaluations an
//! uninterrupted one does. (Save where two members'
//! bests have the very same cost but not the same cases' costs: they share one order, the
//! one kept first, which a resumed tuning may choose otherwise. Which evaluations stop may
//! then differ; a cost never does.)

use std::sync::Mutex;
use std::vec::Vec;

/// The cases' costs of the members' bests, and of the evaluations that ran to their end since
/// (the polish's among them).
#[derive(Debug, Default)]
pub(super) struct CaseOrders(Mutex<Orders>);

/// Each entry is a cost's bits and the cases' costs, in the cases' order.
#[derive(Debug, Default)]
struct Orders {
    /// The members' bests', kept for the current iteration.
    kept: Vec<(u64, Vec<f64>)>,
    /// Those of the evaluations that ran to their end since.
    recorded: Vec<(u64, Vec<f64>)>,
    /// Whether iterations keep orders ([`CaseOrders::keep`] was called): an objective
    /// evaluated without them (ask and tell from outside) records nothing.
    iterated: bool,
}

/// At most this many evaluations are recorded between two [`CaseOrders::keep`]s: more than
/// the largest population (10,000), each of whose members records at most once an iteration.
const MAX_RECORDED: usize = 1 << 14;

impl CaseOrders {
    /// Whether tunings keep case orders: not in the browser's tuning module, whose size is
    /// bounded (400 KB, which this code would pass) and whose tunes neither count their stops
    /// nor resume; its bounded evaluations run the scenarios' own order.
    pub(super) const KEPT: bool = cfg!(not(target_arch = "wasm32"));

    /// Records an evaluation that ran every case: its cost (or the bound it holds), and its
    /// cases' costs in their order.
    pub(super) fn record(&self, cost: f64, cases: &[f64]) {
        if !Self::KEPT {
            return;
        }
        if let Ok(mut o) = self.0.lock() {
            if o.iterated && o.recorded.len() < MAX_RECORDED {
                o.recorded.push((cost.to_bits(), cases.to_vec()));
            }
        }
    }

    /// The order for an evaluation under `bound`, if its holder's was kept; for a point
    /// evaluated `alone` (the polish's, one after the other), also if it was recorded since.
    pub(super) fn for_bound(&self, bound: f64, alone: bool) -> Option<Vec<usize>> {
        if !Self::KEPT {
            return None;
        }
        let o = self.0.lock().ok()?;
        let bits = bound.to_bits();
        let kept = o.kept.iter().find(|(k, _)| *k == bits);
        let entry = kept.or_else(|| lowest_recorded(&o.recorded, bits).filter(|_| alone))?;
        Some(costliest_first(&entry.1))
    }

    /// Keeps the orders of `bounds` (the members' bests' costs) for the next iteration: one
    /// already kept, else one recorded since (of two recorded with the same cost, the one whose
    /// cases' costs compare lower, so the choice does not depend on which was recorded first);
    /// returns the indices of the bounds with neither, whose holders the caller may evaluate
    /// and record before keeping again.
    pub(super) fn keep(&self, bounds: &[f64]) -> Vec<usize> {
        if !Self::KEPT {
            return Vec::new();
        }
        let Ok(mut o) = self.0.lock() else { return Vec::new() };
        o.iterated = true;
        let mut next: Vec<(u64, Vec<f64>)> = Vec::with_capacity(bounds.len());
        let mut unknown = Vec::new();
        for (i, b) in bounds.iter().enumerate() {
            let bits = b.to_bits();
            if next.iter().any(|(k, _)| *k == bits) {
                continue;
            }
            let old = o.kept.iter().find(|(k, _)| *k == bits);
            match old.or_else(|| lowest_recorded(&o.recorded, bits)) {
                Some(entry) => next.push(entry.clone()),
                None => unknown.push(i),
            }
        }
        o.kept = next;
        o.recorded.clear();
        unknown
    }
}

/// Of the evaluations recorded with the cost `bits`, the one whose cases' costs compare lowest.
fn lowest_recorded(recorded: &[(u64, Vec<f64>)], bits: u64) -> Option<&(u64, Vec<f64>)> {
    recorded.iter().filter(|(k, _)| *k == bits).min_by(|a, b| lexicographic(&a.1, &b.1))
}

fn lexicographic(a: &[f64], b: &[f64]) -> core::cmp::Ordering {
    a.iter().zip(b).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne()).unwrap_or(a.len().cmp(&b.len()))
}

/// The cases' indices, the costliest first (ties in their order).
pub(super) fn costliest_first(cases: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..cases.len()).collect();
    order.sort_by(|&a, &b| {
        let cost = |i: usize| cases.get(i).copied().unwrap_or(0.0);
        cost(b).total_cmp(&cost(a))
    });
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_costliest_case_comes_first_and_ties_keep_their_order() {
        assert_eq!(costliest_first(&[1.0, 5.0, 2.0, 5.0, 0.0]), std::vec![1, 3, 2, 0, 4]);
    }

    #[test]
    fn nothing_is_recorded_before_the_first_keep() {
        let o = CaseOrders::default();
        o.record(3.0, &[1.0, 3.0, 2.0]);
        assert_eq!(o.keep(&[3.0]), std::vec![0]);
    }

    #[test]
    fn only_the_bounds_kept_are_known_and_only_after_keep() {
        let o = CaseOrders::default();
        let _ = o.keep(&[]);
        o.record(3.0, &[1.0, 3.0, 2.0]);
        o.record(4.0, &[4.0, 0.0, 1.0]);
        // Recorded in this iteration: not yet read.
        assert_eq!((o.for_bound(3.0, false), o.for_bound(3.0, true)), (None, Some(std::vec![1, 2, 0])));
        assert_eq!(o.keep(&[3.0, 7.0]), std::vec![1]);
        assert_eq!(o.for_bound(3.0, false), Some(std::vec![1, 2, 0]));
        // 4 was no member's best: dropped, and a later keep cannot find it.
        assert_eq!(o.for_bound(4.0, false), None);
        assert_eq!(o.keep(&[4.0, 3.0]), std::vec![0]);
        // A kept order stays while its bound does, whatever is recorded with the same cost.
        o.record(3.0, &[9.0, 0.0, 0.0]);
        assert_eq!(o.keep(&[3.0]), Vec::<usize>::new());
        assert_eq!(o.for_bound(3.0, false), Some(std::vec![1, 2, 0]));
    }

    #[test]
    fn of_two_evaluations_of_one_cost_the_same_is_kept_in_either_order() {
        let kept = |first: &[f64], second: &[f64]| {
            let o = CaseOrders::default();
            let _ = o.keep(&[]);
            o.record(2.0, first);
            o.record(2.0, second);
            let _ = o.keep(&[2.0]);
            o.for_bound(2.0, false)
        };
        let (a, b) = ([1.0, 2.0, 3.0], [1.0, 3.0, 2.0]);
        assert_eq!(kept(&a, &b), Some(std::vec![2, 1, 0]));
        assert_eq!(kept(&b, &a), Some(std::vec![2, 1, 0]));
    }
}
