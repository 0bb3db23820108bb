//! The objective that tunes named controller parameters on one scenario or a set of them.

use super::{Bounds, Cost, Objective, TuneError};
use crate::sim::{Scenario, Simulation};
use crate::Parameters;
use core::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use serde::{Deserialize, Serialize};
use std::string::String;
use std::sync::Arc;
use std::vec::Vec;

/// A tuned controller parameter and its bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TunedParam {
    /// The parameter's name (`g1`, `g2` for sliding mode; `a`, `bd` for backstepping; ...).
    pub name: String,
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
}

impl TunedParam {
    /// The share of the range within which a tuned value counts as on its bound.
    pub const ON_BOUND: f64 = 1e-3;

    /// `"min"` or `"max"` when `value` ended within [`TunedParam::ON_BOUND`] of the range of
    /// that bound: the optimum may lie beyond it, and the range should be widened.
    ///
    /// ```
    /// use waylay_core::tune::TunedParam;
    /// let k = TunedParam { name: "k1".into(), min: 0.1, max: 20.0 };
    /// assert_eq!((k.on_bound(0.1), k.on_bound(19.99), k.on_bound(5.0)), (Some("min"), Some("max"), None));
    /// ```
    pub fn on_bound(&self, value: f64) -> Option<&'static str> {
        let near = Self::ON_BOUND * (self.max - self.min);
        if value - self.min <= near {
            Some("min")
        } else if self.max - value <= near {
            Some("max")
        } else {
            None
        }
    }
}

/// How the costs of several scenarios combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The mean over the scenarios.
    #[default]
    Mean,
    /// The worst scenario.
    Worst,
    /// The mean of the worst fraction of the scenarios (conditional value at risk; the fraction
    /// is [`GainObjective::cvar_fraction`]).
    Cvar,
}

impl Aggregate {
    /// Every aggregate.
    pub const ALL: [Aggregate; 3] = [Self::Mean, Self::Worst, Self::Cvar];
    /// Their names, in the order of [`Aggregate::ALL`].
    // Evaluated at compile time: an index out of range fails the build, it cannot panic.
    #[allow(clippy::indexing_slicing)]
    pub const NAMES: [&'static str; 3] = [Self::ALL[0].name(), Self::ALL[1].name(), Self::ALL[2].name()];

    /// The name used in scenario files.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::Worst => "worst",
            Self::Cvar => "cvar",
        }
    }

    /// The aggregate named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.name() == name)
    }
}

/// The paper's tuned parameters of `controller` ([`crate::Controller::default_tuned`]), each in
/// [`crate::paper::GAIN_BOUNDS`].
pub fn default_params(controller: &crate::Controller<f64>) -> Vec<TunedParam> {
    let [min, max] = crate::paper::GAIN_BOUNDS;
    controller.default_tuned().iter().map(|n| TunedParam { name: (*n).into(), min, max }).collect()
}

/// Tunes controller parameters: the cost of a position is the [`Cost`] of each scenario
/// run with those parameters, combined by `aggregate`. A run that fails (non-finite state, or a
/// command beyond the scenario's bound) costs `penalty`, and is counted.
///
/// ```
/// use waylay_core::sim::Scenario;
/// use waylay_core::tune::{Aggregate, GainObjective, Metric, Objective, TunedParam};
/// let mut s = Scenario::<f64>::paper();
/// s.closed_loop.horizon = 1.0;
/// let p = |n: &str| TunedParam { name: n.into(), min: 0.1, max: 100.0 };
/// let obj = GainObjective::new(vec![s], vec![p("g1"), p("g2")], Metric::ItseControl, Aggregate::Mean).unwrap();
/// assert!(obj.cost(&[13.1741, 32.7398]).is_finite());
/// ```
#[derive(Debug)]
pub struct GainObjective {
    scenarios: Vec<Scenario<f64>>,
    params: Vec<TunedParam>,
    cost: Cost,
    aggregate: Aggregate,
    /// The cost of a failed run.
    pub penalty: f64,
    /// The worst fraction of the scenarios that [`Aggregate::Cvar`] averages (0 to 1; at least one
    /// scenario).
    pub cvar_fraction: f64,
    runs: AtomicU64,
    failures: AtomicU64,
    stopped: StopCounts,
    /// The order bounded evaluations run the cases in when their bound's holder's is not known
    /// (`early_stop.rs`).
    pub(super) case_order: std::sync::OnceLock<Vec<usize>>,
    /// The orders of the members' bests (`case_order.rs`).
    pub(super) case_orders: super::case_order::CaseOrders,
    cancel: Option<Arc<AtomicBool>>,
}

/// The default cost of a failed run.
pub const DEFAULT_PENALTY: f64 = 1e6;

impl GainObjective {
    /// Checks that every parameter exists on every scenario's controller, that its bounds are
    /// ordered, and that the scenarios are valid.
    pub fn new(
        scenarios: Vec<Scenario<f64>>,
        params: Vec<TunedParam>,
        cost: impl Into<Cost>,
        aggregate: Aggregate,
    ) -> Result<Self, TuneError> {
        let cost = cost.into();
        if scenarios.is_empty() {
            return Err(TuneError::new("tune: at least one scenario is needed"));
        }
        if params.is_empty() {
            return Err(TuneError::new("tune.params: at least one parameter is needed"));
        }
        for (i, s) in scenarios.iter().enumerate() {
            s.check().map_err(|e| TuneError::new(format!("scenario {i}: {e}")))?;
            for p in &params {
                if s.closed_loop.controller.param(&p.name).is_none() {
                    return Err(TuneError::new(format!(
                        "tune.params: {} has no parameter `{}`; it has: {}",
                        s.closed_loop.controller.name(),
                        p.name,
                        s.closed_loop.controller.param_names().join(", ")
                    )));
                }
            }
        }
        for p in &params {
            if !(p.min.is_finite() && p.max.is_finite() && p.min <= p.max) {
                return Err(TuneError::new(format!(
                    "tune.params.{}: bounds [{}, {}] must be finite with min <= max",
                    p.name, p.min, p.max
                )));
            }
        }
        Ok(Self {
            scenarios,
            params,
            cost,
            aggregate,
            penalty: DEFAULT_PENALTY,
            cvar_fraction: 0.1,
            runs: AtomicU64::new(0),
            failures: AtomicU64::new(0),
            stopped: StopCounts::default(),
            case_order: std::sync::OnceLock::new(),
            case_orders: Default::default(),
            cancel: None,
        })
    }

    /// The paper's tuning problem: FOSMC's `g1, g2` in [0.1, 100] (`paper::GAIN_BOUNDS`) on its
    /// scenario (interception heading), minimising its J, the ITSE of the control error (eq. 24).
    pub fn paper() -> Self {
        let [min, max] = crate::paper::GAIN_BOUNDS;
        let p = |n: &str| TunedParam { name: n.into(), min, max };
        Self {
            scenarios: std::vec![Scenario::paper()],
            params: std::vec![p("g1"), p("g2")],
            cost: Cost::from(super::Metric::ItseControl),
            aggregate: Aggregate::Mean,
            penalty: DEFAULT_PENALTY,
            cvar_fraction: 0.1,
            runs: AtomicU64::new(0),
            failures: AtomicU64::new(0),
            stopped: StopCounts::default(),
            case_order: std::sync::OnceLock::new(),
            case_orders: Default::default(),
            cancel: None,
        }
    }

    /// The swarm's bounds, one pair per parameter.
    pub fn bounds(&self) -> Bounds {
        match Bounds::new(self.params.iter().map(|p| (p.min, p.max)).collect()) {
            Ok(b) => b,
            Err(_) => unreachable_bounds(),
        }
    }

    /// What each run costs.
    pub fn run_cost(&self) -> &Cost {
        &self.cost
    }

    /// How the scenarios' costs combine.
    pub fn aggregate(&self) -> Aggregate {
        self.aggregate
    }

    /// The tuned parameters.
    pub fn params(&self) -> &[TunedParam] {
        &self.params
    }

    /// The scenarios.
    pub fn scenarios(&self) -> &[Scenario<f64>] {
        &self.scenarios
    }

    /// `scenario` with the parameters set to `x`.
    pub fn apply(&self, scenario: &Scenario<f64>, x: &[f64]) -> Scenario<f64> {
        let mut s = scenario.clone();
        for (p, &v) in self.params.iter().zip(x) {
            // Existence was checked in `new`.
            let _ = s.closed_loop.controller.set_param(&p.name, v);
        }
        s
    }

    /// Makes every run stop within a few thousand steps once `flag` is set (its cost is then
    /// meaningless: a caller that cancels discards the evaluation it interrupted).
    pub fn set_cancel(&mut self, flag: Arc<AtomicBool>) {
        self.cancel = Some(flag);
    }

    /// Whether a flag can cancel its runs ([`GainObjective::set_cancel`]).
    pub fn cancellable(&self) -> bool {
        self.cancel.is_some()
    }

    /// Whether a cancellation was asked for.
    pub fn cancelled(&self) -> bool {
        self.cancel.as_ref().is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// The cost of one scenario, `None` for a failed (or cancelled) run.
    pub fn scenario_cost(&self, scenario: &Scenario<f64>, x: &[f64]) -> Option<f64> {
        match self.run_case(scenario, x, |_| false) {
            Case::Cost(c) => Some(c),
            Case::Failed | Case::Stopped => None,
        }
    }

    /// Runs one case with the parameters `x`; every [`WATCH_EVERY`] steps `stop` sees the
    /// simulation and may end the run ([`Case::Stopped`]). A cancelled evaluation starts no
    /// case, and a running one ends within [`WATCH_EVERY`] steps.
    pub(super) fn run_case(
        &self,
        scenario: &Scenario<f64>,
        x: &[f64],
        mut stop: impl FnMut(&Simulation<f64>) -> bool,
    ) -> Case {
        if self.cancelled() {
            return Case::Failed;
        }
        let s = self.apply(scenario, x);
        let horizon = s.closed_loop.horizon;
        let Ok(mut sim) = Simulation::new(s) else { return Case::Failed };
        let mut steps = 0_u32;
        loop {
            match sim.step(&mut ()) {
                Ok(true) => {}
                Ok(false) => break,
                Err(_) => return Case::Failed,
            }
            steps = steps.wrapping_add(1);
            if steps.is_multiple_of(WATCH_EVERY) {
                if self.cancelled() {
                    return Case::Failed;
                }
                if stop(&sim) {
                    return Case::Stopped;
                }
            }
        }
        let metrics = sim.metrics();
        let c = self.cost.value(&metrics, horizon);
        if c.is_finite() && metrics.first_non_finite().is_none() {
            Case::Cost(c)
        } else {
            Case::Failed
        }
    }

    /// The cost of the cases' costs, combined by the aggregate (`costs` is reordered).
    pub(super) fn aggregate_of(&self, costs: &mut [f64]) -> f64 {
        match self.aggregate {
            Aggregate::Mean => costs.iter().map(|c| c / costs.len() as f64).sum(),
            Aggregate::Worst => costs.iter().copied().fold(f64::MIN, f64::max),
            Aggregate::Cvar => cvar(costs, self.cvar_fraction),
        }
    }

    /// The cost of a case's outcome, counting the run (and the failure).
    pub(super) fn count(&self, case: Case) -> f64 {
        self.runs.fetch_add(1, Ordering::Relaxed);
        match case {
            Case::Cost(c) => c,
            Case::Failed => {
                self.failures.fetch_add(1, Ordering::Relaxed);
                self.penalty
            }
            // Its evaluation is `NotBelow`: this number is never used.
            Case::Stopped => {
                self.stopped.runs.fetch_add(1, Ordering::Relaxed);
                self.penalty
            }
        }
    }

    /// Runs evaluated so far (those stopped early among them).
    pub fn runs(&self) -> u64 {
        self.runs.load(Ordering::Relaxed)
    }

    /// Runs that failed so far (of those run to the end).
    pub fn failures(&self) -> u64 {
        self.failures.load(Ordering::Relaxed)
    }

    /// Runs stopped early so far: their evaluation was proven no better than its bound
    /// ([`Objective::cost_below`]).
    pub fn stopped_runs(&self) -> u64 {
        self.stopped.runs.load(Ordering::Relaxed)
    }

    /// Counts a run of `horizon` seconds simulated to `reached` (s).
    pub(super) fn account(&self, horizon: f64, reached: f64) {
        let ns = |s: f64| (s.max(0.0) * 1e9) as u64;
        let reached = reached.min(horizon);
        self.stopped.simulated_ns.fetch_add(ns(reached), Ordering::Relaxed);
        self.stopped.skipped_ns.fetch_add(ns(horizon - reached), Ordering::Relaxed);
    }

    /// Simulated seconds so far, and the seconds that stopped runs skipped (s).
    pub fn simulated_seconds(&self) -> (f64, f64) {
        let (simulated, skipped) = self.simulated_nanoseconds();
        (simulated as f64 * 1e-9, skipped as f64 * 1e-9)
    }

    /// [`GainObjective::simulated_seconds`] in whole nanoseconds, which add up exactly.
    pub fn simulated_nanoseconds(&self) -> (u64, u64) {
        let ns = |a: &AtomicU64| a.load(Ordering::Relaxed);
        (ns(&self.stopped.simulated_ns), ns(&self.stopped.skipped_ns))
    }
}

/// How often (integration steps) a run is looked at: whether its evaluation is proven above its
/// bound, and whether it was cancelled (a relaxed atomic load: nothing next to the steps).
pub(super) const WATCH_EVERY: u32 = 256;

/// What a case's run came to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Case {
    /// Its cost.
    Cost(f64),
    /// It failed (diverged, left the command bound, or was cancelled).
    Failed,
    /// It was stopped: the evaluation it belongs to was proven no lower than its bound.
    Stopped,
}

/// The counts of early stopping.
#[derive(Debug, Default)]
pub(super) struct StopCounts {
    pub(super) runs: AtomicU64,
    pub(super) simulated_ns: AtomicU64,
    pub(super) skipped_ns: AtomicU64,
}

/// Bounds were checked in `GainObjective::new`; this cannot be reached, but must not panic.
fn unreachable_bounds() -> Bounds {
    match Bounds::new(std::vec![(0.0, 0.0)]) {
        Ok(b) => b,
        Err(_) => unreachable_bounds(),
    }
}

/// The mean of the worst `fraction` of `costs` (at least one), the conditional value at risk.
///
/// ```
/// assert_eq!(waylay_core::tune::cvar(&mut [1.0, 10.0, 2.0, 4.0, 3.0], 0.4), 7.0);
/// assert_eq!(waylay_core::tune::cvar(&mut [1.0, 2.0], 0.0), 2.0);
/// ```
pub fn cvar(costs: &mut [f64], fraction: f64) -> f64 {
    // Ascending then reversed: the same sort as the sweep's quantiles (one copy in the browser's module).
    costs.sort_by(f64::total_cmp);
    costs.reverse();
    let n = ((fraction.clamp(0.0, 1.0) * costs.len() as f64).ceil() as usize).clamp(1, costs.len().max(1));
    let worst = costs.iter().take(n);
    worst.sum::<f64>() / n as f64
}

/// `f` of each case, in order: in parallel where there are threads (the polish evaluates one
/// point at a time, so its cases are all the work there is), so the cost does not depend on the
/// thread count.
#[cfg(not(target_arch = "wasm32"))]
pub(super) fn map_cases<R: Send>(
    cases: &[Scenario<f64>],
    f: impl Fn(usize, &Scenario<f64>) -> R + Sync + Send,
) -> Vec<R> {
    use rayon::prelude::*;
    cases.par_iter().enumerate().map(|(i, s)| f(i, s)).collect()
}

/// The browser's module has one thread, and rayon's ordered collect would add 28 KB to it.
#[cfg(target_arch = "wasm32")]
pub(super) fn map_cases(cases: &[Scenario<f64>], f: impl Fn(usize, &Scenario<f64>) -> f64) -> Vec<f64> {
    cases.iter().enumerate().map(|(i, s)| f(i, s)).collect()
}

impl Objective for GainObjective {
    fn cost(&self, x: &[f64]) -> f64 {
        let costs = map_cases(&self.scenarios, |_, s| {
            self.account(s.closed_loop.horizon, s.closed_loop.horizon);
            self.count(self.run_case(s, x, |_| false))
        });
        self.record_cases(costs)
    }

    fn cost_below(&self, x: &[f64], bound: f64) -> super::Bounded {
        self.cost_within(x, bound, false)
    }

    fn cost_below_alone(&self, x: &[f64], bound: f64) -> super::Bounded {
        self.cost_within(x, bound, true)
    }

    fn before_bounded(&self, holders: &[Vec<f64>], bounds: &[f64]) {
        self.keep_case_orders(holders, bounds);
    }
}
