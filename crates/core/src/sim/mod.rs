//! The closed-loop simulator (behind `std`): reference trajectories that need allocation, the
//! scenario, the fixed-step RK4 loop with zero-order-held control (docs/CONVENTIONS.md, convention 2),
//! observation without allocation, the trace recorder and the metrics (conventions 5-7).
//!
//! ```
//! use waylay_core::sim::{Scenario, Simulation};
//! let mut scenario = Scenario::<f64>::paper();
//! scenario.closed_loop.horizon = 2.0;
//! let result = Simulation::new(scenario).unwrap().run(&mut ()).unwrap();
//! assert!(result.metrics.tracking.itse.is_finite());
//! ```

mod engine;
mod error;
mod field;
mod profile;
mod reference;
mod scenario;
mod sensors;
mod spline;
mod summary;
mod table4;
mod trace;
mod work;

pub use crate::closed_loop::MAX_STEPS;
pub use crate::closed_loop::{
    relative_difference, time_reduction, CommandBound, ErrorIntegrals, LimitCounts, Limits, Metrics,
    MetricsAccumulator, Observer, PlantKind, RealPeaks, SimError, StepRecord, Thresholds,
};
pub use engine::{RunResult, Simulation};
pub use error::ScenarioError;
pub use field::{Field, ReferenceField};
pub use profile::{ProfileKnot, VelocityProfile};
pub use reference::Reference;
pub use scenario::{Disturbance, Estimator, Noise, Scenario};
pub use sensors::{TargetEstimate, TargetSensing};
pub use spline::SplinePath;
pub use summary::{trace_row, Gains, LimitShares, RunSummary, TRACE_COLUMNS};
pub use table4::{table4, Reduction, CLASSICAL};
pub use trace::Trace;
pub use work::{run_work, QP_SOLVE_STEPS};
