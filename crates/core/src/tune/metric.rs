//! Which number of a run is the cost.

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
}

impl Metric {
    /// Every metric, in a stable order.
    pub const ALL: [Metric; 10] = [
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
    ];

    /// The metric's value; `horizon` (s) stands in for a convergence that did not happen.
    pub fn value(&self, m: &Metrics<f64>, horizon: f64) -> f64 {
        match self {
            Self::ItseTracking => m.tracking.itse,
            Self::ItseControl => m.control.itse,
            Self::IseTracking => m.tracking.ise,
            Self::IaeTracking => m.tracking.iae,
            Self::ConvergenceTracking => m.tracking.convergence_time.unwrap_or(horizon),
            Self::ConvergenceControl => m.control.convergence_time.unwrap_or(horizon),
            Self::TorqueEnergy => m.torque_energy,
            Self::MechanicalEnergy => m.mechanical_energy,
            Self::TotalVariation => m.tv_v + m.tv_w,
            Self::PeakTorque => m.peak_torque,
        }
    }

    /// Their names, in the order of [`Metric::ALL`].
    // Evaluated at compile time: an index out of range fails the build, it cannot panic.
    #[allow(clippy::indexing_slicing)]
    pub const NAMES: [&'static str; 10] = {
        let mut names = [""; 10];
        let mut i = 0;
        while i < 10 {
            names[i] = Self::ALL[i].name();
            i += 1;
        }
        names
    };

    /// The metric named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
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
        }
    }
}
