//! The paper's Table 4: how much sooner the interception heading `theta_TVR` (eq. 16)
//! converges than the classical headings `theta_r` (eq. 9) and `theta_TR` (eq. 10), from the
//! summaries of the three runs.

use super::{time_reduction, RunSummary};
use crate::HeadingKind;
use std::vec::Vec;

/// The classical headings Table 4 measures `theta_TVR` against, in its order.
pub const CLASSICAL: [HeadingKind; 2] = [HeadingKind::Reference, HeadingKind::LineOfSight];

/// One cell pair of Table 4: `theta_TVR`'s convergence-time reductions against `versus`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reduction {
    /// The classical heading.
    pub versus: HeadingKind,
    /// On the tracking error's convergence time (%; `None` when either run did not converge).
    pub tracking_pct: Option<f64>,
    /// On the control error's convergence time (%; `None` likewise).
    pub control_pct: Option<f64>,
}

/// Table 4 for one plant and controller: `theta_TVR`'s reductions against each classical
/// heading ([`time_reduction`]), from `summary_of` each heading's run; a classical heading
/// without a run, or all of them without `theta_TVR`'s, is left out.
///
/// ```
/// use waylay_core::sim::{table4, time_reduction, RunSummary, Scenario, Simulation};
/// use waylay_core::{HeadingKind, HeadingStrategy};
/// let summary = |strategy: HeadingStrategy<f64>| {
///     let mut s = Scenario::paper();
///     s.closed_loop.strategy = strategy;
///     let r = Simulation::new(s.clone()).unwrap().run(&mut ()).unwrap();
///     RunSummary::new("paper", &s, &r.metrics)
/// };
/// let ours = summary(HeadingStrategy::intercept());
/// let line_of_sight = summary(HeadingStrategy::line_of_sight());
/// let rows = table4(|h| match h {
///     HeadingKind::Intercept => Some(&ours),
///     HeadingKind::LineOfSight => Some(&line_of_sight),
///     _ => None,
/// });
/// assert_eq!(rows.len(), 1);
/// assert_eq!(rows[0].versus, HeadingKind::LineOfSight);
/// let (o, t) = (ours.convergence_tracking_s, line_of_sight.convergence_tracking_s);
/// assert_eq!(rows[0].tracking_pct, time_reduction(o, t));
/// ```
pub fn table4<'a>(summary_of: impl Fn(HeadingKind) -> Option<&'a RunSummary>) -> Vec<Reduction> {
    let Some(ours) = summary_of(HeadingKind::Intercept) else { return Vec::new() };
    CLASSICAL
        .into_iter()
        .filter_map(|versus| {
            let theirs = summary_of(versus)?;
            Some(Reduction {
                versus,
                tracking_pct: time_reduction(ours.convergence_tracking_s, theirs.convergence_tracking_s),
                control_pct: time_reduction(ours.convergence_control_s, theirs.convergence_control_s),
            })
        })
        .collect()
}
