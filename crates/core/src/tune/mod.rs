//! The particle swarm tuner (behind `std`): MATLAB's documented `particleswarm` algorithm
//! (docs/CONVENTIONS.md, convention 8), parallel with rayon and bit-identical for a seed whatever the number
//! of threads; and the objective that tunes controller gains on scenarios.
//!
//! ```
//! use waylay_core::tune::{Bounds, Swarm, SwarmOptions};
//! let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
//! let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
//! let result = Swarm::new(SwarmOptions::default(), bounds, 7, &sphere).unwrap().run(&sphere, &mut ());
//! assert!(result.best_cost < 1e-6);
//! ```

mod cost;
mod early_stop;
mod gains;
mod landscape;
mod metric;
mod objective;
mod options;
mod polish;
mod report;
mod swarm;

pub use cost::{Constraint, Cost};
pub use gains::{cvar, default_params, Aggregate, GainObjective, TunedParam};
pub use landscape::{landscape, Landscape};
pub use metric::Metric;
pub use objective::{Bounded, Objective};
pub use options::{
    Bounds, Evolution, InertiaRule, InitialDesign, Mutation, Optimizer, SwarmOptions, TuneError,
};
pub use polish::{polish, PolishOptions, PolishResult};
pub use report::{IterationInfo, StopReason, SwarmObserver, SwarmResult};
pub use swarm::{Initial, Swarm};
