//! Tuning: `Scenario.tune` (the command line's tune, bit for bit), and `Optimizer`, the same
//! swarm driven by ask/tell so that any executor evaluates its generations.

use crate::errors::{bad_value, cli_error, scenario_error, RunError};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::Instant;
use waylay_cli::commands::tune::tuned_toml;
use waylay_cli::error::CliError;
use waylay_cli::runner::{conclude, progress_bar, tune_scenario, Start, TuneReport, Tuned};
use waylay_core::spec::Num;
use waylay_core::tune::{GainObjective, Initial, Swarm, TunedParam, Tuning};
use waylay_scenario::ScenarioFile;

/// The candidates `x`: one (`(d,)`, returned as one row and `false`) or several (`(n, d)`,
/// `true`), each of the `params`' values, finite and within their bounds.
pub fn candidates(x: &Bound<'_, PyAny>, params: &[TunedParam]) -> PyResult<(bool, Vec<Vec<f64>>)> {
    let (many, rows) = match float_rows(x).map_or_else(|| x.extract::<Vec<Vec<f64>>>(), Ok) {
        Ok(rows) => (true, rows),
        Err(_) => match x.extract::<Vec<f64>>() {
            Ok(row) => (false, vec![row]),
            Err(_) => {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "x: expected a sequence of {} numbers ({}) or an (n, {}) array of them",
                    params.len(),
                    params.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(", "),
                    params.len()
                )))
            }
        },
    };
    for (i, row) in rows.iter().enumerate() {
        if row.len() != params.len() {
            return Err(bad_value(format!(
                "x{}: {} values, expected {} ({})",
                if many { format!("[{i}]") } else { String::new() },
                row.len(),
                params.len(),
                params.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(", ")
            )));
        }
        for (v, p) in row.iter().zip(params) {
            if !(v.is_finite() && *v >= p.min && *v <= p.max) {
                return Err(bad_value(format!(
                    "{}: {} is not accepted: expected a finite number in [{}, {}] (tune.params)",
                    p.name,
                    Num(*v),
                    Num(p.min),
                    Num(p.max)
                )));
            }
        }
    }
    Ok((many, rows))
}

/// The rows of a float64 numpy array of two dimensions (`ask()`'s), read in place rather than
/// element by element through Python objects; `None` for anything else.
fn float_rows(x: &Bound<'_, PyAny>) -> Option<Vec<Vec<f64>>> {
    let array = x.cast::<PyArray2<f64>>().ok()?.try_readonly().ok()?;
    Some(array.as_array().rows().into_iter().map(|r| r.to_vec()).collect())
}

/// The outcome of a tune: `best_cost`, `gains` (name to value), `history` (the best cost after
/// each iteration, the initial swarm first), `mean_history`, `report` (the dict of `waylay
/// tune`'s result.json) and `scenario`, the tuned scenario (`tuned.toml`'s text).
#[pyclass(module = "waylay", frozen)]
pub struct TuneResult {
    report: TuneReport,
    report_dict: Py<PyAny>,
    scenario: Py<Scenario>,
}

impl TuneResult {
    fn of(py: Python<'_>, file: &ScenarioFile, tuned: Tuned) -> PyResult<Self> {
        let report = tuned.report;
        if report.best_cost >= file.tune.penalty {
            return Err(RunError::new_err(format!(
                "every evaluation failed (best cost {} is tune.penalty {}): no gains were tuned",
                report.best_cost, file.tune.penalty
            )));
        }
        let text = tuned_toml(file, &report).map_err(cli_error)?;
        let tuned_file = waylay_scenario::load_str(&file.file, &text).map_err(|e| scenario_error(py, &e))?;
        let json = serde_json::to_string(&report).map_err(|e| cli_error(CliError::run(e)))?;
        let report_dict = py.import("json")?.call_method1("loads", (json,))?.unbind();
        Ok(Self { report, report_dict, scenario: Py::new(py, Scenario { file: tuned_file })? })
    }
}

#[pymethods]
impl TuneResult {
    /// The best cost (after the polish, when `[tune] polish` ran).
    #[getter]
    fn best_cost(&self) -> f64 {
        self.report.best_cost
    }

    /// The tuned values, name to value.
    #[getter]
    fn gains<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in &self.report.params {
            d.set_item(&p.name, p.value)?;
        }
        Ok(d)
    }

    /// The best cost after each iteration, the initial swarm first.
    #[getter]
    fn history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.report.best_history)
    }

    /// The mean cost of each iteration's evaluations (those stopped early left out).
    #[getter]
    fn mean_history<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.report.mean_history)
    }

    /// `waylay tune`'s result.json as a dict.
    #[getter]
    fn report(&self, py: Python<'_>) -> Py<PyAny> {
        self.report_dict.clone_ref(py)
    }

    /// The tuned scenario.
    #[getter]
    fn scenario(&self, py: Python<'_>) -> Py<Scenario> {
        self.scenario.clone_ref(py)
    }

    fn __repr__(&self) -> String {
        let gains: Vec<String> =
            self.report.params.iter().map(|p| format!("{}={:.6}", p.name, p.value)).collect();
        format!("<waylay.TuneResult best cost {:.6}, {}>", self.report.best_cost, gains.join(", "))
    }
}

/// The progress callback's dict.
fn progress_of<'py>(py: Python<'py>, swarm: &Swarm) -> PyResult<Bound<'py, PyDict>> {
    let info = swarm.info();
    let d = PyDict::new(py);
    d.set_item("iteration", info.iteration)?;
    d.set_item("best_cost", info.best_cost)?;
    d.set_item("evaluations", info.evaluations)?;
    Ok(d)
}

/// `Scenario.tune`: `waylay tune`'s tuning, from `seed`, on `threads`.
pub fn tune(
    py: Python<'_>,
    file: &ScenarioFile,
    seed: Option<u64>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<TuneResult> {
    let mut objective = file.objective(&file.scenario).map_err(|e| scenario_error(py, &e))?;
    let (evaluations, per) = waylay_cli::work::tuning(file, &objective);
    waylay_cli::work::check("this tune", evaluations, "evaluations", per).map_err(cli_error)?;
    let cancel = Arc::new(AtomicBool::new(false));
    objective.set_cancel(Arc::clone(&cancel));
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let work = || {
        let bar = progress_bar(0, true, "");
        let mut save = |tuning: &Tuning| -> Result<(), CliError> {
            let Some(callback) = &progress else { return Ok(()) };
            Python::attach(|py| {
                progress_of(py, tuning.swarm()).and_then(|d| callback.call1(py, (d,)).map(drop))
            })
            .map_err(|e| {
                if let Ok(mut slot) = raised.lock() {
                    *slot = Some(e);
                }
                CliError::Run("the progress callback raised".into())
            })
        };
        let start = Start::Seed(seed.unwrap_or(file.tune.seed));
        tune_scenario(file, &file.scenario, &objective, start, &bar, &mut save)
    };
    let outcome = match threads {
        None => interruptible(py, &cancel, work)?,
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| RunError::new_err(format!("cannot start {n} threads: {e}")))?;
            interruptible(py, &cancel, || pool.install(work))?
        }
    };
    if let Some(e) = raised.lock().ok().and_then(|mut slot| slot.take()) {
        return Err(e);
    }
    TuneResult::of(py, file, outcome.map_err(cli_error)?)
}

/// Where an `Optimizer` is: its initial swarm to evaluate, or the swarm.
enum State {
    Initial(Box<Initial>),
    Swarm(Box<Swarm>),
}

/// The swarm of `[tune]` driven from outside (`Scenario.optimizer(seed)`): `ask()` gives the
/// positions to evaluate (an `(n, d)` array, one row per member, the columns the `parameters`),
/// `tell(costs)` takes their costs in the same order (a sequence of `n` floats; `math.inf` for a
/// failed evaluation; `None` for one that `Scenario.cost(x, below=bound)` proved no lower than
/// its member's `bounds()`), until `done`; then `result()` polishes as `tune` does and gives its
/// `TuneResult`, the same bit for bit when the costs are `Scenario.cost`'s.
#[pyclass(module = "waylay")]
pub struct Optimizer {
    file: ScenarioFile,
    objective: GainObjective,
    state: State,
    seed: u64,
    clock: Instant,
    cancel: Arc<AtomicBool>,
}

impl Optimizer {
    pub fn new(py: Python<'_>, file: &ScenarioFile, seed: Option<u64>) -> PyResult<Self> {
        let mut objective = file.objective(&file.scenario).map_err(|e| scenario_error(py, &e))?;
        let cancel = Arc::new(AtomicBool::new(false));
        objective.set_cancel(Arc::clone(&cancel));
        let seed = seed.unwrap_or(file.tune.seed);
        let initial = Swarm::initial(file.tune.swarm.clone(), objective.bounds(), seed)
            .map_err(|e| scenario_error(py, &file.error("tune.swarm", e.to_string())))?;
        Ok(Self {
            file: file.clone(),
            objective,
            state: State::Initial(Box::new(initial)),
            seed,
            clock: Instant::now(),
            cancel,
        })
    }

    fn positions(&mut self) -> &[Vec<f64>] {
        match &mut self.state {
            State::Initial(i) => i.positions(),
            State::Swarm(s) => s.ask(),
        }
    }
}

/// `costs` as told: one per member, none NaN.
fn told(costs: &Bound<'_, PyAny>, n: usize, initial: bool) -> PyResult<Vec<Option<f64>>> {
    let costs: Vec<Option<f64>> = costs.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!("costs: expected a sequence of {n} floats (or None)"))
    })?;
    if costs.len() != n {
        return Err(bad_value(format!("costs: {} told for the {n} positions asked", costs.len())));
    }
    for (i, c) in costs.iter().enumerate() {
        match c {
            Some(c) if c.is_nan() => {
                return Err(bad_value(format!("costs[{i}] is NaN: tell a failed evaluation as math.inf")))
            }
            None if initial => {
                return Err(bad_value(format!(
                    "costs[{i}] is None: the initial swarm has no bound to be above, every cost is needed"
                )))
            }
            _ => {}
        }
    }
    Ok(costs)
}

#[pymethods]
impl Optimizer {
    /// The positions to evaluate next, an `(n, d)` array (`(0, d)` once `done`); asking again
    /// before `tell` gives the same positions.
    fn ask<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = self.objective.params().len();
        let rows = self.positions().to_vec();
        if rows.is_empty() {
            return Ok(PyArray2::zeros(py, [0, d], false));
        }
        PyArray2::from_vec2(py, &rows).map_err(|e| RunError::new_err(e.to_string()))
    }

    /// Each asked position's bound, its member's best cost (`inf` for the initial swarm): a cost
    /// at least this changes nothing, so its evaluation may stop there (`Scenario.cost(x, below=)`).
    fn bounds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        match &self.state {
            State::Initial(i) => PyArray1::from_vec(py, vec![f64::INFINITY; i.positions().len()]),
            State::Swarm(s) => PyArray1::from_slice(py, s.asked_bounds()),
        }
    }

    /// Tells the costs of the positions asked; returns whether the swarm has now stopped.
    fn tell(&mut self, costs: &Bound<'_, PyAny>) -> PyResult<bool> {
        let initial = matches!(self.state, State::Initial(_));
        if let State::Swarm(s) = &self.state {
            if s.stopped().is_some() {
                return Err(bad_value("the optimizer is done: take its result()"));
            }
        }
        let n = self.positions().len();
        let costs = told(costs, n, initial)?;
        match &mut self.state {
            State::Initial(i) => {
                let full: Vec<f64> = costs.iter().map(|c| c.unwrap_or(f64::INFINITY)).collect();
                self.state =
                    State::Swarm(Box::new((**i).clone().tell(&full).map_err(|e| bad_value(e.to_string()))?));
            }
            State::Swarm(s) => {
                s.tell(&costs).map_err(|e| bad_value(e.to_string()))?;
            }
        }
        Ok(self.done())
    }

    /// Whether the swarm has stopped.
    #[getter]
    fn done(&self) -> bool {
        matches!(&self.state, State::Swarm(s) if s.stopped().is_some())
    }

    /// Iterations so far (0 after the initial swarm).
    #[getter]
    fn iteration(&self) -> usize {
        match &self.state {
            State::Initial(_) => 0,
            State::Swarm(s) => s.iteration(),
        }
    }

    /// The best cost so far (`inf` before the initial swarm is told).
    #[getter]
    fn best_cost(&self) -> f64 {
        match &self.state {
            State::Initial(_) => f64::INFINITY,
            State::Swarm(s) => s.best_cost(),
        }
    }

    /// The parameters' names, the columns of `ask()`.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.objective.params().iter().map(|p| p.name.clone()).collect()
    }

    /// The tune's result once `done`: the polish of the best point (`[tune] polish`, evaluated
    /// here) and `TuneResult`; its report counts the runs waylay ran itself (the polish's).
    fn result(&self, py: Python<'_>) -> PyResult<TuneResult> {
        let State::Swarm(swarm) = &self.state else {
            return Err(bad_value("the optimizer has not stopped: ask and tell until done"));
        };
        if swarm.stopped().is_none() {
            return Err(bad_value("the optimizer has not stopped: ask and tell until done"));
        }
        let cancel = &self.cancel;
        cancel.store(false, std::sync::atomic::Ordering::Relaxed);
        let file = &self.file;
        let (objective, seconds) = (&self.objective, self.clock.elapsed().as_secs_f64());
        let tuned = interruptible(py, cancel, || {
            let mut tuning =
                Tuning::of_swarm(objective, (**swarm).clone(), file.tune.polish, self.seed, seconds);
            let Ok(()) = tuning.run(objective, &mut ());
            conclude(file, &file.scenario, objective, &tuning)
        })?;
        TuneResult::of(py, file, tuned)
    }
}
