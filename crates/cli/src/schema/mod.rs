//! The TOML scenario file: raw serde structs with the paper's defaults. Every field has a default,
//! unknown fields are errors. [`crate::convert`] turns a file into validated core types.
//!
//! One file per group of sections: `robot` (`[robot]`, `[plant]`), `reference`, `control`
//! (`[heading]`, `[controller]`), `run` (`[simulation]`, `[metrics]`, `[tune]`) and `sweep`.

mod control;
mod reference;
mod robot;
mod run;
mod sweep;

pub use control::{ControllerSection, HeadingSection, Lambda2Mode, RateName, StrategyName};
pub use reference::ReferenceSection;
pub use robot::{DisturbanceKind, PlantModel, PlantSection, RobotSection};
pub use run::{MetricsSection, ParamSpec, SimulationSection, TuneSection};
pub use sweep::{SweepModeName, SweepSection};

use serde::{Deserialize, Serialize};

/// A whole scenario file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioFile {
    /// A title for tables and figures.
    pub name: String,
    /// The robot (Table 1), its limits and its start.
    pub robot: RobotSection,
    /// The plant: model, velocity loop, mismatch, noise, disturbance.
    pub plant: PlantSection,
    /// The reference trajectory.
    pub reference: ReferenceSection,
    /// The desired-heading strategy.
    pub heading: HeadingSection,
    /// The kinematic controller and its parameters.
    pub controller: ControllerSection,
    /// Step, horizon, control period.
    pub simulation: SimulationSection,
    /// Thresholds of the metrics.
    pub metrics: MetricsSection,
    /// The PSO tuning.
    pub tune: TuneSection,
    /// A robustness campaign (`waylay sweep`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSection>,
}

/// Serde defaults shared by the sections.
pub(crate) mod defaults {
    pub(crate) fn four() -> f64 {
        4.0
    }
    pub(crate) fn one() -> f64 {
        1.0
    }
    pub(crate) fn half() -> f64 {
        0.5
    }
}
