//! The closed-loop simulator (behind `std`): reference trajectories that need allocation, the
//! scenario, the fixed-step RK4 loop with zero-order-held control (NOTES.md, convention 2),
//! observation without allocation, the trace recorder and the metrics (conventions 5-7).
//!
//! ```
//! use waylay_core::sim::{Scenario, Simulation};
//! let mut scenario = Scenario::<f64>::paper();
//! scenario.horizon = 2.0;
//! let result = Simulation::new(scenario).unwrap().run(&mut ()).unwrap();
//! assert!(result.metrics.tracking.itse.is_finite());
//! ```

mod engine;
mod error;
mod metrics;
mod observer;
mod profile;
mod reference;
mod scenario;
mod spline;

pub use engine::{RunResult, Simulation};
pub use error::{ScenarioError, SimError};
pub use metrics::{relative_difference, time_reduction, ErrorIntegrals, Metrics, MetricsAccumulator};
pub use observer::{Observer, StepRecord, Trace};
pub use profile::{ProfileKnot, VelocityProfile};
pub use reference::Reference;
pub use scenario::{CommandBound, Disturbance, Limits, Noise, PlantKind, Scenario, Thresholds};
pub use spline::SplinePath;
