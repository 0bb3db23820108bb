//! Which number of a run is the cost.

use super::Approach;
use crate::sim::Metrics;
use serde::{Deserialize, Serialize};

/// A scalar metric of a run, to be minimized.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// ITSE on the tracking error (docs/CONVENTIONS.md, convention 5; the default outside the paper's scenario).
    #[default]
    ItseTracking,
    /// ITSE on the strategy's own (control) error: the paper's J.
    ItseControl,
    /// ISE on the tracking error.
    IseTracking,
    /// IAE on the tracking error.
    IaeTracking,
    /// Convergence time of the tracking error (s); the horizon when it does not converge.
    ConvergenceTracking,
    /// Convergence time of the control error (s); the horizon when it does not converge.
    ConvergenceControl,
    /// `integral (T_R^2 + T_L^2) dt`.
    TorqueEnergy,
    /// Mechanical energy (J).
    MechanicalEnergy,
    /// Total variation of `v_c` plus that of `w_c`.
    TotalVariation,
    /// Largest wheel torque (N m).
    PeakTorque,
    /// Largest wheel speed the robot reached (rad/s).
    PeakWheelSpeed,
    /// Largest `|v|` the robot reached (m/s).
    PeakSpeed,
    /// Largest `|w|` the robot reached (rad/s).
    PeakTurnRate,
    /// Largest `|v'|` of the robot (m/s^2).
    PeakAccel,
    /// Largest `|w'|` of the robot (rad/s^2).
    PeakAngularAccel,
}

/// A run so far, as far as it bounds its metrics' final values ([`Metric::lower_bound`]).
#[derive(Clone, Copy, Debug)]
pub struct RunSoFar<'a> {
    /// The metrics up to the latest sample.
    pub metrics: &'a Metrics<f64>,
    /// The time (s) of the next sample.
    pub now: f64,
    /// The run's horizon (s), which stands in for a convergence that does not happen.
    pub horizon: f64,
    /// What the robot's approach to its target proves, when its speed and the target's are
    /// bounded.
    pub approach: Option<Approach>,
}

impl<'a> RunSoFar<'a> {
    /// The run with metrics `metrics`, its next sample at `now` (s) and its horizon `horizon`
    /// (s), with nothing known of its approach.
    pub fn at(metrics: &'a Metrics<f64>, now: f64, horizon: f64) -> Self {
        Self { metrics, now, horizon, approach: None }
    }

    /// The integral metric so far, `so_far`, plus what the approach proves of the samples to
    /// come ([`Approach::squared_error_ahead`]), less the rounding of the sums to come.
    fn squared_error(&self, so_far: f64, time_weighted: bool) -> f64 {
        let Some(a) = self.approach else { return so_far };
        let ahead = a.squared_error_ahead(self.horizon, time_weighted);
        so_far.max((so_far + ahead) * (1.0 - 1e-6))
    }
}

impl Metric {
    /// Every metric, in a stable order.
    pub const ALL: [Metric; 15] = [
        Self::ItseTracking,
        Self::ItseControl,
        Self::IseTracking,
        Self::IaeTracking,
        Self::ConvergenceTracking,
        Self::ConvergenceControl,
        Self::TorqueEnergy,
        Self::MechanicalEnergy,
        Self::TotalVariation,
        Self::PeakTorque,
        Self::PeakWheelSpeed,
        Self::PeakSpeed,
        Self::PeakTurnRate,
        Self::PeakAccel,
        Self::PeakAngularAccel,
    ];

    /// The metric's value; `horizon` (s) stands in for a convergence that did not happen.
    pub fn value(&self, m: &Metrics<f64>, horizon: f64) -> f64 {
        self.measured(m).unwrap_or(horizon)
    }

    /// A lower bound on the metric's value at the end of `run`: every metric but the
    /// convergence times only grows as a run goes on (integrals of non-negative terms, total
    /// variations, peaks; each step adds a non-negative number or takes a maximum, which
    /// rounding cannot make smaller), so its value so far, and an ITSE or ISE also what the
    /// approach proves of the samples to come; a convergence time is at least the time the
    /// error last left its thresholds, or while it is outside them the next sample's time and
    /// the earliest the approach allows ([`Approach::earliest_within`]), and at most the
    /// horizon.
    ///
    /// ```
    /// use waylay_core::sim::Metrics;
    /// use waylay_core::tune::{Approach, Metric, RunSoFar};
    /// let mut m = Metrics::<f64>::default();
    /// m.tracking.itse = 0.5;
    /// let run = RunSoFar::at(&m, 2.0, 10.0);
    /// assert_eq!(Metric::ItseTracking.lower_bound(&run), 0.5);
    /// assert_eq!(Metric::ConvergenceTracking.lower_bound(&run), 2.0);
    /// // 3 m away at 1.999 s, closing at 1 m/s at most: within 1 m no sooner than 3.999 s.
    /// let approach = Approach { at: 1.999, distance: 3.0, closing_speed: 1.0, step: 1e-3, within: 1.0 };
    /// let closing = RunSoFar { approach: Some(approach), ..run };
    /// assert!((Metric::ConvergenceTracking.lower_bound(&closing) - 3.999).abs() < 1e-5);
    /// assert!(Metric::ItseTracking.lower_bound(&closing) > 0.5 + 9.0);
    /// m.tracking.convergence_time = Some(1.5);
    /// assert_eq!(Metric::ConvergenceTracking.lower_bound(&RunSoFar::at(&m, 2.0, 10.0)), 1.5);
    /// ```
    pub fn lower_bound(&self, run: &RunSoFar) -> f64 {
        let so_far = self.value(run.metrics, run.horizon);
        match self {
            Self::ConvergenceTracking | Self::ConvergenceControl => {
                let outside = run.approach.map_or(run.now, |a| a.earliest_within().max(run.now));
                self.measured(run.metrics).unwrap_or(outside).min(run.horizon)
            }
            Self::ItseTracking | Self::ItseControl => run.squared_error(so_far, true),
            Self::IseTracking => run.squared_error(so_far, false),
            _ => so_far,
        }
    }

    /// The metric's value as measured: `None` for a convergence that did not happen (yet), and
    /// for a torque metric of a plant without torques.
    pub fn measured(&self, m: &Metrics<f64>) -> Option<f64> {
        if self.needs_torques() && !m.has_torques {
            return None;
        }
        match self {
            Self::ItseTracking => Some(m.tracking.itse),
            Self::ItseControl => Some(m.control.itse),
            Self::IseTracking => Some(m.tracking.ise),
            Self::IaeTracking => Some(m.tracking.iae),
            Self::ConvergenceTracking => m.tracking.convergence_time,
            Self::ConvergenceControl => m.control.convergence_time,
            Self::TorqueEnergy => Some(m.torque_energy),
            Self::MechanicalEnergy => Some(m.mechanical_energy),
            Self::TotalVariation => Some(m.tv_v + m.tv_w),
            Self::PeakTorque => Some(m.peak_torque),
            Self::PeakWheelSpeed => Some(m.real.wheel_speed),
            Self::PeakSpeed => Some(m.real.v),
            Self::PeakTurnRate => Some(m.real.w),
            Self::PeakAccel => Some(m.real.accel),
            Self::PeakAngularAccel => Some(m.real.alpha),
        }
    }

    /// Whether the metric is one of the plant's torques, which a plant without them does not
    /// have.
    pub const fn needs_torques(&self) -> bool {
        matches!(self, Self::TorqueEnergy | Self::MechanicalEnergy | Self::PeakTorque)
    }

    /// Their names, in the order of [`Metric::ALL`].
    // Evaluated at compile time: an index out of range fails the build, it cannot panic.
    #[allow(clippy::indexing_slicing)]
    pub const NAMES: [&'static str; 15] = {
        let mut names = [""; 15];
        let mut i = 0;
        while i < 15 {
            names[i] = Self::ALL[i].name();
            i += 1;
        }
        names
    };

    /// The metric named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The unit of the metric's value (`""` for none).
    pub const fn unit(&self) -> &'static str {
        match self {
            Self::ItseTracking | Self::ItseControl => "(m^2 + rad^2) s^2",
            Self::IseTracking => "(m^2 + rad^2) s",
            Self::IaeTracking => "(m + rad) s",
            Self::ConvergenceTracking | Self::ConvergenceControl => "s",
            Self::TorqueEnergy => "N^2 m^2 s",
            Self::MechanicalEnergy => "J",
            Self::TotalVariation => "m/s + rad/s",
            Self::PeakTorque => "N m",
            Self::PeakWheelSpeed | Self::PeakTurnRate => "rad/s",
            Self::PeakSpeed => "m/s",
            Self::PeakAccel => "m/s^2",
            Self::PeakAngularAccel => "rad/s^2",
        }
    }

    /// What the metric measures, in a sentence (the playground shows it).
    pub const fn describe(&self) -> &'static str {
        match self {
            Self::ItseTracking => {
                "ITSE (tracking): integral of t (x_e^2 + y_e^2 + theta_e^2) dt on the error to \
                 the target itself; late errors weigh most, so it rewards a fast, lasting catch."
            }
            Self::ItseControl => {
                "ITSE (control): the same integral on the error to the strategy's own virtual \
                 reference, the paper's J; strategies that aim elsewhere score differently here."
            }
            Self::IseTracking => "ISE (tracking): integral of (x_e^2 + y_e^2 + theta_e^2) dt.",
            Self::IaeTracking => "IAE (tracking): integral of (|x_e| + |y_e| + |theta_e|) dt.",
            Self::ConvergenceTracking => {
                "convergence (tracking): first time after which the tracking error stays within \
                 the thresholds; the horizon when it never does."
            }
            Self::ConvergenceControl => "convergence (control): the same on the strategy's own error.",
            Self::TorqueEnergy => {
                "torque energy: integral of (T_R^2 + T_L^2) dt, the actuators' effort (eq. 8's \
                 torques)."
            }
            Self::MechanicalEnergy => {
                "mechanical energy: integral of |T_R w_R| + |T_L w_L| dt, the work the wheels do."
            }
            Self::TotalVariation => {
                "total variation: sum of |v_c(k+1) - v_c(k)| plus that of w_c, how much the \
                 commands chatter."
            }
            Self::PeakTorque => "peak torque: the largest wheel torque of the run.",
            Self::PeakWheelSpeed => "peak wheel speed: the largest the robot's wheels turned at.",
            Self::PeakSpeed => "peak speed: the largest |v| the robot drove at.",
            Self::PeakTurnRate => "peak turn rate: the largest |w| the robot turned at.",
            Self::PeakAccel => "peak acceleration: the largest |v'| of the robot.",
            Self::PeakAngularAccel => "peak angular acceleration: the largest |w'| of the robot.",
        }
    }

    /// The snake_case name used in scenario files.
    pub const fn name(&self) -> &'static str {
        match self {
            Self::ItseTracking => "itse_tracking",
            Self::ItseControl => "itse_control",
            Self::IseTracking => "ise_tracking",
            Self::IaeTracking => "iae_tracking",
            Self::ConvergenceTracking => "convergence_tracking",
            Self::ConvergenceControl => "convergence_control",
            Self::TorqueEnergy => "torque_energy",
            Self::MechanicalEnergy => "mechanical_energy",
            Self::TotalVariation => "total_variation",
            Self::PeakTorque => "peak_torque",
            Self::PeakWheelSpeed => "peak_wheel_speed",
            Self::PeakSpeed => "peak_speed",
            Self::PeakTurnRate => "peak_turn_rate",
            Self::PeakAccel => "peak_accel",
            Self::PeakAngularAccel => "peak_angular_accel",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torque_metric_of_a_plant_without_torques_is_not_measured() {
        let m = Metrics::<f64> { torque_energy: 0.0, has_torques: false, ..Default::default() };
        assert_eq!(Metric::TorqueEnergy.measured(&m), None);
        assert_eq!(Metric::PeakSpeed.measured(&m), Some(0.0));
        assert_eq!(Metric::TorqueEnergy.measured(&Metrics { has_torques: true, ..m }), Some(0.0));
    }

    #[test]
    fn a_convergence_that_did_not_happen_is_none_measured_and_the_horizon_as_a_cost() {
        let mut m = Metrics::<f64> { has_torques: true, ..Default::default() };
        m.tracking.itse = 0.25;
        assert_eq!(Metric::ConvergenceTracking.measured(&m), None);
        assert_eq!(Metric::ConvergenceTracking.value(&m, 10.0), 10.0);
        m.tracking.convergence_time = Some(0.5);
        assert_eq!(Metric::ConvergenceTracking.value(&m, 10.0), 0.5);
        assert_eq!(Metric::ItseTracking.measured(&m), Some(0.25));
    }

    #[test]
    fn every_metric_has_a_unit_and_a_sentence_that_starts_with_its_label() {
        for m in Metric::ALL {
            assert!(!m.unit().is_empty(), "{}", m.name());
            let label = m.describe().split(':').next().unwrap_or("");
            assert!(!label.is_empty() && label.len() < m.describe().len(), "{}", m.name());
        }
    }
}
