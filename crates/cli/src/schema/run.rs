//! `[simulation]`, `[metrics]` and `[tune]`.

use serde::{Deserialize, Serialize};
use waylay_core::tune::{Aggregate, Metric, SwarmOptions};

/// `[simulation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSection {
    /// Integration step (s).
    pub dt: f64,
    /// Horizon (s).
    pub horizon: f64,
    /// The controller runs every this many steps.
    pub control_every: u32,
    /// A run with |v_c| above this (m/s) fails.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_bound_v: Option<f64>,
    /// A run with |w_c| above this (rad/s) fails.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_bound_w: Option<f64>,
    /// Keep every this many steps in the trace.
    pub trace_decimation: usize,
}

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            horizon: 10.0,
            control_every: 1,
            command_bound_v: None,
            command_bound_w: None,
            trace_decimation: 10,
        }
    }
}

/// `[metrics]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsSection {
    /// |x_e|, |y_e| threshold of convergence (m).
    pub position_threshold: f64,
    /// |theta_e| threshold of convergence (rad).
    pub heading_threshold: f64,
    /// Distance at which the target counts as reached (m).
    pub reach_radius: f64,
}

impl Default for MetricsSection {
    fn default() -> Self {
        Self { position_threshold: 0.05, heading_threshold: 0.05, reach_radius: 0.05 }
    }
}

/// A tuned parameter in `[tune]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamSpec {
    /// The controller parameter's name.
    pub name: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

/// `[tune]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuneSection {
    /// Parameters and bounds; default: the paper's (g1, g2 / a, bd / kx, ky, ktheta) in [0.1, 100].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub params: Vec<ParamSpec>,
    /// The cost metric.
    pub cost: Metric,
    /// `mean` or `worst` over the scenario set.
    pub aggregate: Aggregate,
    /// Seed of the swarm.
    pub seed: u64,
    /// Cost of a failed run.
    pub penalty: f64,
    /// During tuning, a run with |v_c| above this (m/s) fails (unless the simulation sets a bound).
    pub command_bound_v: f64,
    /// During tuning, a run with |w_c| above this (rad/s) fails.
    pub command_bound_w: f64,
    /// Further initial poses [x, y, theta]: the scenario set is the scenario's start plus these.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub starts: Vec<[f64; 3]>,
    /// Swarm options (MATLAB's defaults).
    pub swarm: SwarmOptions,
}

impl Default for TuneSection {
    fn default() -> Self {
        Self {
            params: Vec::new(),
            cost: Metric::ItseTracking,
            aggregate: Aggregate::Mean,
            seed: 1,
            penalty: 1e6,
            command_bound_v: 100.0,
            command_bound_w: 1000.0,
            starts: Vec::new(),
            swarm: SwarmOptions::default(),
        }
    }
}
