//! `Scenario`: a scenario file read and validated by `waylay-scenario`, with what can be done
//! with it (run, cost, tune, sweep) and its text (edited with the user's comments kept).

use crate::errors::{bad_value, cli_error, scenario_error, whole};
use crate::interrupt::{briefly, interruptible};
use crate::run::Run;
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use waylay_core::tune::{Bounded, GainObjective, Objective};
use waylay_scenario::{edit, quoted, ScenarioFile};

/// A scenario file, read and validated (`waylay.load`, `waylay.loads`). Immutable: an edit
/// (`with_values`) makes a new one. Pickles as its text, so that an executor's workers get it.
#[pyclass(module = "waylay", frozen)]
pub struct Scenario {
    pub(crate) file: ScenarioFile,
}

/// Reads and validates the scenario file at `path` (a `str` or `os.PathLike`). Raises
/// `FileNotFoundError` when there is no such file and `waylay.ScenarioError` (with `file`,
/// `line`, `column`, `key`) when it is not accepted, with the command line's message.
#[pyfunction]
#[pyo3(signature = (path, /))]
pub fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scenario> {
    match waylay_scenario::load(&path) {
        Ok(file) => Ok(Scenario { file }),
        Err(e) if std::fs::symlink_metadata(&path).is_err() => {
            Err(PyFileNotFoundError::new_err(e.to_string()))
        }
        Err(e) => Err(scenario_error(py, &e)),
    }
}

/// Validates scenario `text` (TOML); `name` names it in messages (and gives the scenario its
/// title when the text has no `name`).
#[pyfunction]
#[pyo3(signature = (text, /, name = "<string>"))]
pub fn loads(py: Python<'_>, text: &str, name: &str) -> PyResult<Scenario> {
    waylay_scenario::load_str(name, text).map(|file| Scenario { file }).map_err(|e| scenario_error(py, &e))
}

impl Scenario {
    /// The tuning objective of the file's `[tune]` section.
    pub(crate) fn objective(&self, py: Python<'_>) -> PyResult<GainObjective> {
        self.file.objective(&self.file.scenario).map_err(|e| scenario_error(py, &e))
    }

    /// The objective `cost` evaluates with, shared by every `Scenario` of the same text in this
    /// process (an executor's worker receives a new `Scenario` with each task): it orders its
    /// cases once ([`GainObjective`]'s bounded evaluations outside a tuning's iterations run the
    /// hardest first).
    fn shared_objective(&self, py: Python<'_>) -> PyResult<Shared> {
        let mut cache = OBJECTIVES.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, shared)) = cache.iter().find(|(text, _)| *text == self.file.source) {
            return Ok(shared.clone());
        }
        let mut objective = self.objective(py)?;
        let cancel = Arc::new(AtomicBool::new(false));
        objective.set_cancel(Arc::clone(&cancel));
        let shared = Shared { objective: Arc::new(objective), cancel };
        if cache.len() == CACHED_OBJECTIVES {
            cache.remove(0);
        }
        cache.push((self.file.source.clone(), shared.clone()));
        Ok(shared)
    }
}

/// The most integration steps a `cost` call runs on the caller's thread ([`briefly`]), where
/// Ctrl-C is seen only when it returns: a fifth of a second on one core at the paper's 0.2 us a
/// step (a generation of the paper's tune is 200,000); more run off it, watched for Ctrl-C.
const BRIEF_STEPS: f64 = 1e6;

/// An objective and its cancel flag.
#[derive(Clone)]
struct Shared {
    objective: Arc<GainObjective>,
    cancel: Arc<AtomicBool>,
}

/// The objectives of the scenario texts `cost` evaluated most recently.
static OBJECTIVES: std::sync::Mutex<Vec<(String, Shared)>> = std::sync::Mutex::new(Vec::new());
/// How many of them are kept.
const CACHED_OBJECTIVES: usize = 8;

/// `below` as one bound per candidate: none, one for all, or a sequence of `n` (each a number
/// or None; NaN refused).
fn bounds_of(below: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<Vec<Option<f64>>> {
    let bounds = match below {
        None => vec![None; n],
        Some(b) if b.is_none() => vec![None; n],
        Some(b) => match float_values(b).map_or_else(|| b.extract::<f64>().map(|v| vec![Some(v); n]), Ok) {
            Ok(v) => v,
            Err(_) => b.extract::<Vec<Option<f64>>>().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "below: expected a number, or a sequence of {n} (or None)"
                ))
            })?,
        },
    };
    if bounds.len() != n {
        return Err(bad_value(format!("below: {} bounds for {n} candidates", bounds.len())));
    }
    if bounds.iter().flatten().any(|b| b.is_nan()) {
        return Err(bad_value("below: NaN is not a bound: expected a number (or None)"));
    }
    Ok(bounds)
}

/// The values of a float64 numpy array of one dimension (`bounds()`'s), read in place; `None`
/// for anything else.
fn float_values(b: &Bound<'_, PyAny>) -> Option<Vec<Option<f64>>> {
    use numpy::{PyArray1, PyArrayMethods};
    let array = b.cast::<PyArray1<f64>>().ok()?.try_readonly().ok()?;
    Some(array.as_array().iter().map(|&v| Some(v)).collect())
}

/// A Python value as the TOML text of a value, or why it is not one.
fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<String> {
    if value.is_instance_of::<PyBool>() {
        return Ok(if value.extract::<bool>()? { "true" } else { "false" }.into());
    }
    if value.is_instance_of::<PyInt>() {
        if let Ok(i) = value.extract::<i64>() {
            return Ok(i.to_string());
        }
        // Beyond TOML's integers (`10**30`): the number it stands for, which the key's own
        // range then names.
        return toml_value(key, &PyFloat::new(value.py(), value.extract::<f64>()?).into_any());
    }
    if value.is_instance_of::<PyFloat>() {
        let v: f64 = value.extract()?;
        if !v.is_finite() {
            return Err(bad_value(format!("{key}: {v} is not accepted: expected a finite number")));
        }
        return Ok(format!("{v:?}"));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(quoted(&value.extract::<String>()?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: PyResult<Vec<String>> = value.try_iter()?.map(|v| toml_value(key, &v?)).collect();
        return Ok(format!("[{}]", items?.join(", ")));
    }
    if let Ok(v) = value.extract::<f64>() {
        // numpy's scalars.
        return toml_value(key, &PyFloat::new(value.py(), v).into_any());
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "{key}: a {} is not a scenario value: expected a bool, int, float, str or a list of them",
        value.get_type().name()?
    )))
}

#[pymethods]
impl Scenario {
    /// The scenario's title: its `name`, or the file's name without its extension.
    #[getter]
    fn name(&self) -> String {
        self.file.title()
    }

    /// The file the scenario was read from, as given (or `loads`'s `name`).
    #[getter]
    fn file(&self) -> &str {
        &self.file.file
    }

    /// The scenario's TOML text, as read or as edited (comments kept).
    fn to_toml(&self) -> &str {
        &self.file.source
    }

    /// The horizon (s).
    #[getter]
    fn horizon(&self) -> f64 {
        self.file.scenario.closed_loop.horizon
    }

    /// The tuned parameters of `[tune]`: `(name, min, max)` for each, in the order of a
    /// candidate's coordinates (`cost`, `Optimizer.ask`).
    #[getter]
    fn parameters(&self) -> Vec<(String, f64, f64)> {
        self.file
            .tuned_params(&self.file.scenario.closed_loop.controller)
            .into_iter()
            .map(|p| (p.name, p.min, p.max))
            .collect()
    }

    /// A new scenario with `values` set over this one's, each key a path as in the file
    /// (`"controller.g1"`, `"reference.radius"`, `"simulation.horizon"`) and each value a bool,
    /// int, float, str or list: the text is edited (comments kept) and validated again, so an
    /// unknown key or a refused value raises `ScenarioError` naming it.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Scenario> {
        let mut text = self.file.source.clone();
        let mut set = Vec::new();
        for (key, value) in values.iter() {
            let key: String = key
                .extract()
                .map_err(|_| bad_value("with_values: every key is a str, as \"controller.g1\""))?;
            let v = toml_value(&key, &value)?;
            text = edit::set_value(&text, &key, &v).map_err(|e| bad_value(e.to_string()))?;
            set.push(format!("{key}={v}"));
        }
        let name = format!("{} (with {})", self.file.file, set.join(", "));
        let mut file = waylay_scenario::load_str(&name, &text).map_err(|e| scenario_error(py, &e))?;
        // The edited scenario keeps its file's name, and its title.
        file.file.clone_from(&self.file.file);
        Ok(Scenario { file })
    }

    /// Runs the scenario once: a `Run` with its trace as numpy arrays and its summary.
    fn simulate(&self, py: Python<'_>) -> PyResult<Run> {
        Run::of(py, &self.file)
    }

    /// The tuning cost of the candidate `x` (a sequence of the `parameters`' values), as the
    /// tuner computes it over every case of `[tune]`; an `(n, d)` array gives a list of `n`.
    /// With `below` (one bound, or one per row), `None` where the cost is proven at least its
    /// bound (the runs stop as soon as their partial cost shows it), else the cost; an
    /// `Optimizer`'s `bounds()` are such bounds. A call of at most a million integration steps
    /// runs on the calling thread (Ctrl-C is seen when it returns); a bigger one stops within a
    /// fraction of a second of Ctrl-C.
    #[pyo3(signature = (x, below = None))]
    fn cost(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        below: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let Shared { objective, cancel } = self.shared_objective(py)?;
        let (many, rows) = crate::optimizer::candidates(x, objective.params())?;
        let bounds = bounds_of(below, rows.len())?;
        cancel.store(false, std::sync::atomic::Ordering::Relaxed);
        let evaluate = || -> Vec<Option<f64>> {
            use rayon::prelude::*;
            rows.par_iter()
                .zip(&bounds)
                .map(|(x, b)| match b {
                    None => Some(objective.cost(x)),
                    Some(b) => match objective.cost_below(x, *b) {
                        Bounded::Cost(c) => Some(c),
                        Bounded::NotBelow => None,
                    },
                })
                .collect()
        };
        let steps =
            rows.len() as f64 * objective.scenarios().iter().map(waylay_core::sim::run_work).sum::<f64>();
        let costs =
            if steps <= BRIEF_STEPS { briefly(py, evaluate)? } else { interruptible(py, &cancel, evaluate)? };
        if many {
            Ok(costs.into_pyobject(py)?.into_any().unbind())
        } else {
            Ok(costs.first().copied().flatten().into_pyobject(py)?.into_any().unbind())
        }
    }

    /// Tunes the `[tune]` parameters as `waylay tune` does, bit for bit with the same seed
    /// (default the file's `tune.seed`), on `threads` threads (default all); `progress` is
    /// called after each iteration with a dict (`iteration`, `best_cost`, `evaluations`).
    /// With `executor` (a `concurrent.futures` executor, a Dask `Client`, a Ray pool), each
    /// generation is evaluated there through ask/tell, with the same result.
    #[pyo3(signature = (seed = None, threads = None, progress = None, executor = None))]
    fn tune(
        slf: &Bound<'_, Self>,
        seed: Option<Bound<'_, PyAny>>,
        threads: Option<Bound<'_, PyAny>>,
        progress: Option<Py<PyAny>>,
        executor: Option<Py<PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let seed = seed.map(|s| seed_of(&s)).transpose()?;
        let most = waylay_cli::invocation::MAX_THREADS as u64;
        let threads = threads
            .map(|t| whole("threads", &t, 1, most, " (or None for all)").map(|n| n as usize))
            .transpose()?;
        if let Some(executor) = executor {
            let glue = py.import("waylay")?.getattr("_tune_on")?;
            return Ok(glue.call1((slf, executor, seed, progress))?.unbind());
        }
        let tuned = crate::optimizer::tune(py, &slf.get().file, seed, threads, progress)?;
        Ok(Py::new(py, tuned)?.into_any())
    }

    /// An ask/tell optimizer of `[tune]` from `seed` (default the file's `tune.seed`): evaluate
    /// each `ask()` anywhere and `tell()` the costs; driven to the end its `result()` is `tune`'s.
    #[pyo3(signature = (seed = None))]
    fn optimizer(
        &self,
        py: Python<'_>,
        seed: Option<Bound<'_, PyAny>>,
    ) -> PyResult<crate::optimizer::Optimizer> {
        let seed = seed.map(|s| seed_of(&s)).transpose()?;
        crate::optimizer::Optimizer::new(py, &self.file, seed)
    }

    /// The number of cases of the `[sweep]` campaign.
    #[getter]
    fn cases(&self) -> PyResult<usize> {
        let sweep = waylay_cli::commands::sweep::sweep_of(&self.file).map_err(cli_error)?;
        Ok(sweep.spec.case_count(sweep.references.len()))
    }

    /// The `[sweep]` campaign, as `waylay sweep` runs it: a `Campaign`. With `executor`, split
    /// into `parts` (default 4 per worker the executor reports, else 8) run there and merged,
    /// with the same result byte for byte.
    #[pyo3(signature = (executor = None, parts = None))]
    fn sweep(
        slf: &Bound<'_, Self>,
        executor: Option<Py<PyAny>>,
        parts: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let py = slf.py();
        let parts = parts.map(|p| whole("parts", &p, 1, u32::MAX.into(), " (or None)")).transpose()?;
        if let Some(executor) = executor {
            let glue = py.import("waylay")?.getattr("_sweep_on")?;
            return Ok(glue.call1((slf, executor, parts))?.unbind());
        }
        let campaign = crate::campaign::sweep(py, &slf.get().file, None)?;
        Ok(Py::new(py, campaign)?.into_any())
    }

    /// Part `index` of `count` of the `[sweep]` campaign (`waylay sweep --shard index/count`):
    /// its runs as the CSV text `waylay merge` and `waylay.merge` join.
    fn sweep_part(
        &self,
        py: Python<'_>,
        index: &Bound<'_, PyAny>,
        count: &Bound<'_, PyAny>,
    ) -> PyResult<String> {
        let count = whole("count", count, 1, u32::MAX.into(), "")? as usize;
        let index = whole("index", index, 0, u32::MAX.into(), "")? as usize;
        crate::campaign::part(py, &self.file, index, count)
    }

    fn __reduce__(&self, py: Python<'_>) -> PyResult<(Py<PyAny>, (String, String))> {
        let from_text = py.import("waylay")?.getattr("_from_text")?.unbind();
        Ok((from_text, (self.file.source.clone(), self.file.file.clone())))
    }

    fn __repr__(&self) -> String {
        format!(
            "<waylay.Scenario {} ({}, {} with {}, {} s)>",
            quoted(&self.file.title()),
            self.file.file,
            self.file.scenario.closed_loop.controller.name(),
            self.file.scenario.closed_loop.strategy.name(),
            self.file.scenario.closed_loop.horizon
        )
    }
}

/// A seed passed from Python: any whole number a `u64` holds (the file's `tune.seed` is one).
fn seed_of(seed: &Bound<'_, PyAny>) -> PyResult<u64> {
    whole("seed", seed, 0, u64::MAX, " (or None for the file's tune.seed)")
}
