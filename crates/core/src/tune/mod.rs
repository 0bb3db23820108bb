//! The particle swarm tuner (behind `std`): MATLAB's documented `particleswarm` algorithm
//! (docs/CONVENTIONS.md, convention 8) and differential evolution over one population, parallel
//! with rayon and bit-identical for a seed whatever the number of threads; the objective that
//! tunes controller gains on scenarios; and the executor of a gain tuning ([`Tuning`]: the
//! optimizer, then the polish, with cancellation, observers and checkpoints).
//!
//! ```
//! use waylay_core::tune::{Bounds, Swarm, SwarmOptions};
//! let sphere = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
//! let bounds = Bounds::new(vec![(-5.0, 5.0); 2]).unwrap();
//! let result = Swarm::new(SwarmOptions::default(), bounds, 7, &sphere).unwrap().run(&sphere, &mut ());
//! assert!(result.best_cost < 1e-6);
//! ```

mod approach;
mod case_order;
mod checkpoint;
mod clock;
mod cost;
pub mod digest;
mod early_stop;
mod executor;
mod gains;
mod landscape;
mod metric;
mod objective;
mod options;
mod polish;
mod report;
mod swarm;

pub use approach::Approach;
pub use checkpoint::{fingerprint, Checkpoint, Counters, CHECKPOINT_FORMAT, MAX_CHECKPOINT_BYTES};
pub use cost::{Constraint, Cost};
pub use executor::{Outcome, Phase, StartError, TuneObserver, Tuning};
pub use gains::{cvar, default_params, Aggregate, GainObjective, TunedParam};
pub use landscape::{landscape, Landscape};
pub use metric::{Metric, RunSoFar};
pub use objective::{Bounded, Objective};
pub use options::{
    Bounds, Evolution, InertiaRule, InitialDesign, Mutation, Optimizer, SwarmOptions, TuneError,
};
pub use polish::{polish, PolishOptions, PolishResult};
pub use report::{IterationInfo, StopReason, SwarmObserver, SwarmResult};
pub use swarm::{Initial, Swarm};
