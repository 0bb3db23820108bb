//! Distributions of a campaign's results.

use super::RunRow;
use crate::sim::RealPeaks;
use crate::{ControllerKind, HeadingKind};
use std::vec::Vec;

/// The `q`-quantile (0 to 1) of `values` by linear interpolation between order statistics
/// (`NaN` values are left out); `None` when nothing is left.
///
/// ```
/// use waylay_core::sweep::quantile;
/// assert_eq!(quantile(&[3.0, 1.0, 2.0, 4.0], 0.5), Some(2.5));
/// assert_eq!(quantile(&[5.0], 0.9), Some(5.0));
/// ```
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    let (a, b) = (v.get(lo).copied()?, v.get(hi).copied()?);
    Some(a + (b - a) * (pos - lo as f64))
}

/// Median, 90th percentile and worst of one quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Distribution {
    /// Median.
    pub median: Option<f64>,
    /// 90th percentile.
    pub p90: Option<f64>,
    /// The largest value.
    pub worst: Option<f64>,
    /// How many values entered.
    pub count: usize,
}

impl Distribution {
    /// Of `values` (NaN left out).
    pub fn of(values: &[f64]) -> Self {
        Self {
            median: quantile(values, 0.5),
            p90: quantile(values, 0.9),
            worst: quantile(values, 1.0),
            count: values.iter().filter(|x| !x.is_nan()).count(),
        }
    }
}

/// A case where the interception heading did worse than a classical one with the same controller.
#[derive(Clone, Debug, PartialEq)]
pub struct Loss {
    /// The case index.
    pub case: usize,
    /// Controller.
    pub controller: ControllerKind,
    /// The classical heading that did better.
    pub versus: HeadingKind,
    /// ITSE (tracking) of the interception heading (`None`: its run failed).
    pub itse_intercept: Option<f64>,
    /// ITSE (tracking) of the classical heading.
    pub itse_versus: f64,
}

/// The distributions of one (controller, strategy) pair.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSummary {
    /// Controller.
    pub controller: ControllerKind,
    /// Strategy.
    pub strategy: HeadingKind,
    /// Runs.
    pub runs: usize,
    /// Runs that failed (non-finite state or command bound).
    pub failed: usize,
    /// Share of runs whose tracking error converged (0 to 1).
    pub converged_share: f64,
    /// Convergence time (s) of the runs that converged.
    pub convergence: Distribution,
    /// ITSE on the tracking error.
    pub itse: Distribution,
    /// Mechanical energy (J).
    pub energy: Distribution,
    /// The largest of each of the robot's true peaks over the finished runs.
    pub worst_peaks: RealPeaks<f64>,
    /// The largest wheel torque over the finished runs (N m), `None` without torques.
    pub worst_torque: Option<f64>,
}

/// The largest of each peak over `rows`.
fn worst_peaks(rows: &[&RunRow]) -> RealPeaks<f64> {
    rows.iter().filter_map(|r| r.peaks).fold(RealPeaks::default(), |a, p| RealPeaks {
        wheel_speed: a.wheel_speed.max(p.wheel_speed),
        v: a.v.max(p.v),
        w: a.w.max(p.w),
        accel: a.accel.max(p.accel),
        alpha: a.alpha.max(p.alpha),
    })
}

/// The summary of a campaign: one group per (controller, strategy) in first-seen order, and the
/// cases where the interception heading's ITSE is higher than a classical heading's.
pub fn summarize(rows: &[RunRow]) -> (Vec<GroupSummary>, Vec<Loss>) {
    let mut keys: Vec<(ControllerKind, HeadingKind)> = Vec::new();
    for r in rows {
        if !keys.contains(&(r.controller, r.strategy)) {
            keys.push((r.controller, r.strategy));
        }
    }
    let groups = keys
        .iter()
        .map(|(c, s)| {
            let g: Vec<&RunRow> = rows.iter().filter(|r| r.controller == *c && r.strategy == *s).collect();
            let conv: Vec<f64> = g.iter().filter_map(|r| r.convergence).collect();
            let itse: Vec<f64> = g.iter().filter_map(|r| r.itse).collect();
            let energy: Vec<f64> = g.iter().filter_map(|r| r.energy).collect();
            GroupSummary {
                controller: *c,
                strategy: *s,
                runs: g.len(),
                failed: g.iter().filter(|r| r.failure.is_some()).count(),
                converged_share: if g.is_empty() { 0.0 } else { conv.len() as f64 / g.len() as f64 },
                convergence: Distribution::of(&conv),
                itse: Distribution::of(&itse),
                energy: Distribution::of(&energy),
                worst_peaks: worst_peaks(&g),
                worst_torque: g.iter().filter_map(|r| r.peak_torque).reduce(f64::max),
            }
        })
        .collect();
    let mut losses = Vec::new();
    for r in rows.iter().filter(|r| r.strategy == HeadingKind::Intercept) {
        for o in rows.iter().filter(|o| {
            o.case.index == r.case.index
                && o.controller == r.controller
                && o.strategy != HeadingKind::Intercept
        }) {
            // A failed interception run loses to any finished classical one.
            let ours = r.itse.unwrap_or(f64::INFINITY);
            if let Some(theirs) = o.itse.filter(|t| *t < ours) {
                losses.push(Loss {
                    case: r.case.index,
                    controller: r.controller,
                    versus: o.strategy,
                    itse_intercept: r.itse,
                    itse_versus: theirs,
                });
            }
        }
    }
    (groups, losses)
}

/// The interception heading against one classical heading with the same controller, case by
/// case: the ITSE and the convergence counted apart, so that a case where it converged sooner
/// but with a higher ITSE shows in one count and not in the other.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadToHead {
    /// Controller.
    pub controller: ControllerKind,
    /// The classical heading.
    pub versus: HeadingKind,
    /// Cases run with both headings.
    pub cases: usize,
    /// Cases where the interception heading's tracking ITSE is higher (a failed run is higher
    /// than any finished one): the [`Loss`]es of this pair.
    pub higher_itse: usize,
    /// Cases where the interception heading's tracking error converged later, or not at all
    /// while the classical heading's did.
    pub later_convergence: usize,
}

/// Whether `ours` converged later than `theirs` (never converging is latest).
fn later(ours: Option<f64>, theirs: Option<f64>) -> bool {
    match (ours, theirs) {
        (Some(a), Some(b)) => a > b,
        (None, Some(_)) => true,
        _ => false,
    }
}

/// Every (controller, classical heading) pair swept beside the interception heading, in the
/// order the rows first name them.
pub fn head_to_head(rows: &[RunRow]) -> Vec<HeadToHead> {
    let mut out: Vec<HeadToHead> = Vec::new();
    for r in rows.iter().filter(|r| r.strategy == HeadingKind::Intercept) {
        let same_case = |o: &&RunRow| {
            o.case.index == r.case.index
                && o.controller == r.controller
                && o.strategy != HeadingKind::Intercept
        };
        for o in rows.iter().filter(same_case) {
            let at = match out.iter().position(|h| h.controller == r.controller && h.versus == o.strategy) {
                Some(i) => i,
                None => {
                    let fresh = HeadToHead {
                        controller: r.controller,
                        versus: o.strategy,
                        cases: 0,
                        higher_itse: 0,
                        later_convergence: 0,
                    };
                    out.push(fresh);
                    out.len() - 1
                }
            };
            let ours = r.itse.unwrap_or(f64::INFINITY);
            if let Some(h) = out.get_mut(at) {
                h.cases += 1;
                h.higher_itse += usize::from(o.itse.is_some_and(|t| t < ours));
                h.later_convergence += usize::from(later(r.convergence, o.convergence));
            }
        }
    }
    out
}
