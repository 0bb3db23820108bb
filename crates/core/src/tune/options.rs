//! Options and bounds of the swarm, with MATLAB's defaults.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::string::String;
use std::vec::Vec;

/// Lower and upper bounds of each variable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Bounds {
    /// Bounds from `(lower, upper)` pairs; each must be finite with `lower <= upper`.
    pub fn new(pairs: Vec<(f64, f64)>) -> Result<Self, TuneError> {
        if pairs.is_empty() {
            return Err(TuneError::new("bounds: at least one variable is needed"));
        }
        for (i, (lo, hi)) in pairs.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(TuneError::new(format!(
                    "bounds[{i}] = [{lo}, {hi}]: expected finite bounds with lower <= upper"
                )));
            }
        }
        Ok(Self { lo: pairs.iter().map(|p| p.0).collect(), hi: pairs.iter().map(|p| p.1).collect() })
    }
    /// Number of variables.
    pub fn len(&self) -> usize {
        self.lo.len()
    }
    /// Always false (bounds have at least one variable).
    pub fn is_empty(&self) -> bool {
        self.lo.is_empty()
    }
    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lo
    }
    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.hi
    }
}

/// Options of the swarm; the defaults are MATLAB's `particleswarm` defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SwarmOptions {
    /// Number of particles; `None` for MATLAB's `min(100, 10 nvars)`.
    pub swarm_size: Option<usize>,
    /// Range of the adaptive inertia `W` (MATLAB: [0.1, 1.1]).
    pub inertia_range: (f64, f64),
    /// Self adjustment weight `y_1` (MATLAB: 1.49).
    pub self_weight: f64,
    /// Social adjustment weight `y_2` (MATLAB: 1.49).
    pub social_weight: f64,
    /// Minimum neighbourhood fraction (MATLAB: 0.25).
    pub min_neighbors_fraction: f64,
    /// Iterations of the stall window (MATLAB: 20).
    pub max_stall_iterations: usize,
    /// Relative change in the best cost over the stall window that counts as a stall (1e-6).
    pub function_tolerance: f64,
    /// Most iterations; `None` for MATLAB's `200 nvars`.
    pub max_iterations: Option<usize>,
    /// Stop once the best cost is at most this.
    pub objective_limit: Option<f64>,
    /// Stop after this many seconds of wall-clock time (breaks run-to-run determinism).
    pub max_time: Option<f64>,
    /// When the adaptive inertia rule applies.
    pub inertia_rule: InertiaRule,
    /// The algorithm that moves the population: the particle swarm (the paper's) or
    /// differential evolution. The stops above apply to both; the inertia, the weights and the
    /// neighbourhood only to the swarm.
    pub optimizer: Optimizer,
}

/// The algorithm that moves the population between evaluations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Optimizer {
    /// MATLAB's `particleswarm` (the default, and the paper's).
    #[default]
    ParticleSwarm,
    /// Storn and Price's differential evolution, with SciPy's defaults.
    DifferentialEvolution(Evolution),
}

impl Optimizer {
    /// Its name in a scenario file.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ParticleSwarm => "particleswarm",
            Self::DifferentialEvolution(_) => "differential_evolution",
        }
    }
}

/// Options of differential evolution (Storn and Price 1997): each member `i` of the population
/// gets a trial point, the mutant `b + F (p_r1 - p_r2)` (`b` the best member for
/// [`Mutation::Best1Bin`], a random one for [`Mutation::Rand1Bin`]) crossed with `p_i`
/// component by component with probability `crossover`; the trial replaces `p_i` if it costs
/// less. The defaults are SciPy's `differential_evolution`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Evolution {
    /// Which member the mutant starts from.
    pub mutation: Mutation,
    /// The range of the differential weight `F`, drawn anew each generation (SciPy's dither:
    /// [0.5, 1]).
    pub differential_weight: (f64, f64),
    /// The crossover probability `CR` (SciPy: 0.7).
    pub crossover: f64,
    /// How the initial population is drawn (SciPy: a Latin hypercube).
    pub initial: InitialDesign,
}

impl Default for Evolution {
    fn default() -> Self {
        Self {
            mutation: Mutation::Best1Bin,
            differential_weight: (0.5, 1.0),
            crossover: 0.7,
            initial: InitialDesign::LatinHypercube,
        }
    }
}

/// How the initial population is drawn in the bounds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialDesign {
    /// Each coordinate uniform in its range, independently (MATLAB's swarm).
    #[default]
    Uniform,
    /// A Latin hypercube (McKay, Beckman and Conover 1979; SciPy's default): each coordinate's
    /// range cut into one stratum per member, each stratum holding one member, the strata of
    /// the coordinates paired at random. It covers each range evenly where uniform draws leave
    /// gaps.
    LatinHypercube,
}

/// Where a differential-evolution mutant starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mutation {
    /// From the best member (SciPy's default, `best1bin`).
    #[default]
    Best1Bin,
    /// From a random member (`rand1bin`: slower, less greedy on many minima).
    Rand1Bin,
}

/// When the adaptive inertia rule (`c < 2` doubles `W`, `c > 5` halves it) is applied.
///
/// MATLAB's documentation of `particleswarm` applies it only after an iteration that improved
/// the best cost; then `W` can never fall while the swarm stalls, and from its start at the top
/// of the range (1.1, with self and social weights of 1.49) the swarm keeps diverging: on a
/// 5-D sphere it stalls at a cost of 1.9 (seed 2). Applying it after every iteration, with the
/// stall counter as the documentation keeps it, lets `W` fall once the swarm stalls for more
/// than five iterations, and the swarm converges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertiaRule {
    /// After every iteration (the default).
    #[default]
    EveryIteration,
    /// Only after an iteration that improved the best cost, as the documentation reads.
    OnImprovement,
}

impl Default for SwarmOptions {
    fn default() -> Self {
        Self::MATLAB
    }
}

impl SwarmOptions {
    /// MATLAB's `particleswarm` defaults (docs/CONVENTIONS.md, convention 8).
    pub const MATLAB: SwarmOptions = SwarmOptions {
        swarm_size: None,
        inertia_range: (0.1, 1.1),
        self_weight: 1.49,
        social_weight: 1.49,
        min_neighbors_fraction: 0.25,
        max_stall_iterations: 20,
        function_tolerance: 1e-6,
        max_iterations: None,
        objective_limit: None,
        max_time: None,
        inertia_rule: InertiaRule::EveryIteration,
        optimizer: Optimizer::ParticleSwarm,
    };

    /// The population for `nvars` variables: MATLAB's `min(100, 10 nvars)` particles, or
    /// SciPy's `15 nvars` members for differential evolution, unless `swarm_size` is given.
    pub fn swarm_size_for(&self, nvars: usize) -> usize {
        let default = match self.optimizer {
            Optimizer::ParticleSwarm => (10 * nvars).min(100),
            Optimizer::DifferentialEvolution(_) => (15 * nvars).max(4),
        };
        self.swarm_size.unwrap_or(default)
    }
    /// The iteration limit for `nvars` variables.
    pub fn max_iterations_for(&self, nvars: usize) -> usize {
        self.max_iterations.unwrap_or(200 * nvars)
    }
    /// Checks the options; the error names the option, its value and the accepted range.
    pub fn check(&self) -> Result<(), TuneError> {
        let (lo, hi) = self.inertia_range;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && lo >= 0.0) {
            return Err(TuneError::new(format!(
                "inertia_range = [{lo}, {hi}]: expected 0 <= lower <= upper, finite"
            )));
        }
        if let Some(n) = self.swarm_size {
            if n < 2 {
                return Err(TuneError::new(format!("swarm_size = {n}: expected at least 2")));
            }
        }
        for (name, v) in [("self_weight", self.self_weight), ("social_weight", self.social_weight)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TuneError::new(format!("{name} = {v}: expected finite and >= 0")));
            }
        }
        let f = self.min_neighbors_fraction;
        if !(0.0..=1.0).contains(&f) {
            return Err(TuneError::new(format!(
                "min_neighbors_fraction = {f}: expected a fraction in [0, 1]"
            )));
        }
        if self.max_stall_iterations == 0 {
            return Err(TuneError::new("max_stall_iterations = 0: expected at least 1"));
        }
        if !(self.function_tolerance >= 0.0) {
            return Err(TuneError::new(format!(
                "function_tolerance = {}: expected >= 0",
                self.function_tolerance
            )));
        }
        if let Some(t) = self.max_time {
            if !(t > 0.0) {
                return Err(TuneError::new(format!("max_time = {t}: expected > 0 s")));
            }
        }
        if let Optimizer::DifferentialEvolution(e) = self.optimizer {
            e.check(self.swarm_size)?;
        }
        Ok(())
    }
}

/// A bad option, bound or checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct TuneError(pub String);

impl TuneError {
    /// An error with this message.
    pub fn new(msg: impl Into<String>) -> Self {
        Self(msg.into())
    }
}

impl fmt::Display for TuneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl core::error::Error for TuneError {}

impl Evolution {
    /// Checks the options against the population (`None`: the default, always enough).
    pub fn check(&self, population: Option<usize>) -> Result<(), TuneError> {
        let (lo, hi) = self.differential_weight;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && hi <= 2.0) {
            return Err(TuneError::new(format!(
                "differential_weight = [{lo}, {hi}]: expected 0 < lower <= upper <= 2"
            )));
        }
        if !(0.0..=1.0).contains(&self.crossover) {
            return Err(TuneError::new(format!(
                "crossover = {}: expected a probability in [0, 1]",
                self.crossover
            )));
        }
        if let Some(n) = population.filter(|n| *n < 4) {
            return Err(TuneError::new(format!(
                "a population of {n}: differential evolution needs at least 4 members"
            )));
        }
        Ok(())
    }
}
