//! What a tuning minimises: a weighted sum of a run's metrics, plus a graded penalty for every
//! constraint the run breaks (a slope the swarm can follow, not a flat wall).

use super::{Metric, RunSoFar};
use crate::sim::Metrics;
use serde::{Deserialize, Serialize};
use std::format;
use std::string::String;
use std::vec::Vec;

/// An upper bound on a metric of a run (`peak_torque <= 2 N m`, `convergence_tracking <= 3 s`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// The bounded metric.
    pub metric: Metric,
    /// Its largest accepted value (in the metric's unit).
    pub max: f64,
}

impl Constraint {
    /// How far a run with metrics `m` is beyond the bound, relative to the bound (0 within it):
    /// `max(0, value - max) / max(|max|, 1e-12)`.
    pub fn violation(&self, m: &Metrics<f64>, horizon: f64) -> f64 {
        self.violation_of(self.metric.value(m, horizon))
    }

    /// The violation of a metric's `value`, which grows with it.
    fn violation_of(&self, v: f64) -> f64 {
        if v.is_nan() {
            return f64::INFINITY;
        }
        (v - self.max).max(0.0) / self.max.abs().max(1e-12)
    }
}

/// The cost of a run: `sum_i w_i metric_i + constraint_weight * sum_j violation_j`.
///
/// ```
/// use waylay_core::sim::{Scenario, Simulation};
/// use waylay_core::tune::{Constraint, Cost, Metric};
/// let mut s = Scenario::<f64>::paper();
/// s.closed_loop.horizon = 1.0;
/// let m = Simulation::new(s).unwrap().run(&mut ()).unwrap().metrics;
/// let cost = Cost {
///     terms: vec![(Metric::ItseTracking, 1.0), (Metric::TorqueEnergy, 1e-5)],
///     constraints: vec![Constraint { metric: Metric::PeakTorque, max: 100.0 }],
///     constraint_weight: 1.0,
/// };
/// let by_hand = m.tracking.itse + 1e-5 * m.torque_energy + (m.peak_torque - 100.0).max(0.0) / 100.0;
/// assert!((cost.value(&m, 1.0) - by_hand).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// The metrics and their weights.
    pub terms: Vec<(Metric, f64)>,
    /// Upper bounds on metrics.
    pub constraints: Vec<Constraint>,
    /// The cost of a relative violation of 1 (100 % beyond a bound).
    pub constraint_weight: f64,
}

impl From<Metric> for Cost {
    fn from(m: Metric) -> Self {
        Self { terms: std::vec![(m, 1.0)], constraints: Vec::new(), constraint_weight: 1.0 }
    }
}

impl Cost {
    /// The cost of a run with metrics `m` over `horizon` (s).
    pub fn value(&self, m: &Metrics<f64>, horizon: f64) -> f64 {
        let base: f64 = self.terms.iter().map(|(metric, w)| w * metric.value(m, horizon)).sum();
        base + self.constraint_weight * self.violation(m, horizon)
    }

    /// The summed relative violation of the constraints (0 when every one holds).
    pub fn violation(&self, m: &Metrics<f64>, horizon: f64) -> f64 {
        self.constraints.iter().map(|c| c.violation(m, horizon)).sum()
    }

    /// Whether [`Cost::lower_bound`] holds: every weight is non-negative (and finite), so that
    /// the cost only grows with each metric.
    pub fn grows_with_its_metrics(&self) -> bool {
        let ok = |w: f64| w.is_finite() && w >= 0.0;
        self.terms.iter().all(|(_, w)| ok(*w)) && ok(self.constraint_weight)
    }

    /// A lower bound on the cost at the end of `run`: [`Cost::value`] with each metric at its
    /// [`Metric::lower_bound`]. The same sums in the same order as `value`, of terms each no
    /// larger than `value`'s, so no larger in floating point either; it holds when
    /// [`Cost::grows_with_its_metrics`].
    ///
    /// ```
    /// use waylay_core::sim::Metrics;
    /// use waylay_core::tune::{Cost, Metric, RunSoFar};
    /// let cost = Cost { terms: vec![(Metric::ConvergenceTracking, 1.0), (Metric::ItseTracking, 0.5)], ..Cost::from(Metric::ItseTracking) };
    /// let mut m = Metrics::<f64>::default();
    /// m.tracking.itse = 2.0;
    /// assert_eq!(cost.lower_bound(&RunSoFar::at(&m, 3.0, 10.0)), 3.0 + 0.5 * 2.0);
    /// ```
    pub fn lower_bound(&self, run: &RunSoFar) -> f64 {
        let base: f64 = self.terms.iter().map(|(metric, w)| w * metric.lower_bound(run)).sum();
        let violation: f64 = self.constraints.iter().map(|c| c.violation_of(c.metric.lower_bound(run))).sum();
        base + self.constraint_weight * violation
    }

    /// In words: `itse_tracking`, or `itse_tracking + 1e-5 torque_energy`, with the constraints.
    pub fn describe(&self) -> String {
        let terms: Vec<String> = self
            .terms
            .iter()
            .map(|(m, w)| if *w == 1.0 { String::from(m.name()) } else { format!("{w:e} {}", m.name()) })
            .collect();
        let mut s = terms.join(" + ");
        if !self.constraints.is_empty() {
            let c: Vec<String> =
                self.constraints.iter().map(|c| format!("{} <= {}", c.metric.name(), c.max)).collect();
            s = format!("{s}, subject to {} (weight {})", c.join(", "), self.constraint_weight);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_penalty_grows_in_proportion_to_the_violation() {
        let mut m = Metrics::<f64> { has_torques: true, ..Default::default() };
        let c = Cost {
            terms: std::vec![(Metric::PeakTorque, 0.0)],
            constraints: std::vec![Constraint { metric: Metric::PeakTorque, max: 2.0 }],
            constraint_weight: 10.0,
        };
        m.peak_torque = 1.5;
        assert_eq!(c.value(&m, 10.0), 0.0);
        m.peak_torque = 3.0;
        assert!((c.value(&m, 10.0) - 10.0 * 0.5).abs() < 1e-15);
        m.peak_torque = 4.0;
        assert!((c.value(&m, 10.0) - 10.0 * 1.0).abs() < 1e-15);
        m.peak_torque = f64::NAN;
        assert!(!c.value(&m, 10.0).is_finite(), "a NaN metric makes the run a failure");
    }

    #[test]
    fn a_single_metric_is_that_metric() {
        let mut m = Metrics::<f64>::default();
        m.tracking.itse = 0.25;
        assert_eq!(Cost::from(Metric::ItseTracking).value(&m, 1.0), 0.25);
        assert_eq!(Cost::from(Metric::ItseTracking).describe(), "itse_tracking");
    }
}
