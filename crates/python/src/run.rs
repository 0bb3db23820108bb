//! `Run`: one simulation, its trace as numpy `float64` columns (filled in Rust, one array per
//! column, no Python object per sample) and its summary, the one `waylay simulate --json` prints.

use crate::errors::{cli_error, RunError};
use crate::interrupt::interruptible;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use waylay_core::closed_loop::{Observer, StepRecord};
use waylay_core::sim::{trace_row, RunSummary, Simulation, TRACE_COLUMNS};
use waylay_scenario::ScenarioFile;

/// Every `decimation`-th sample (and the last), one column per trace column: what
/// `waylay_core::sim::Trace` keeps, in columns rather than records.
struct Columns {
    decimation: usize,
    columns: Vec<Vec<f64>>,
    pending: Option<StepRecord<f64>>,
}

impl Columns {
    fn new(decimation: usize, capacity: usize) -> Self {
        let columns = TRACE_COLUMNS.iter().map(|_| Vec::with_capacity(capacity)).collect();
        Self { decimation: decimation.max(1), columns, pending: None }
    }

    fn push(&mut self, r: &StepRecord<f64>) {
        for (column, v) in self.columns.iter_mut().zip(trace_row(r)) {
            column.push(v);
        }
    }

    fn finish(&mut self) {
        if let Some(last) = self.pending.take() {
            self.push(&last);
        }
    }
}

impl Observer<f64> for Columns {
    fn observe(&mut self, record: &StepRecord<f64>) {
        if record.step.is_multiple_of(self.decimation) {
            self.push(record);
            self.pending = None;
        } else {
            self.pending = Some(*record);
        }
    }
}

/// One run of a scenario (`Scenario.simulate()`): `run["x"]` (or `run.trace["x"]`) is a column
/// of the trace as a numpy `float64` array, one sample per `simulation.trace_every` steps and
/// the last (the columns of `waylay simulate --out`'s trace.csv, SI units: s, m, rad, m/s,
/// rad/s, N m; NaN where there is no predicted interception); `run.summary` is the dict that
/// `waylay simulate --json` prints.
#[pyclass(module = "waylay", frozen)]
pub struct Run {
    trace: Py<PyDict>,
    summary: Py<PyAny>,
}

impl Run {
    /// Runs `file`'s scenario (interruptible by Ctrl-C).
    pub fn of(py: Python<'_>, file: &ScenarioFile) -> PyResult<Self> {
        let s = &file.scenario;
        let sim = Simulation::new(s.clone()).map_err(|e| RunError::new_err(e.to_string()))?;
        let samples = (s.closed_loop.horizon / s.closed_loop.dt) as usize / file.trace_decimation.max(1) + 2;
        let mut columns = Columns::new(file.trace_decimation, samples.min(1 << 20));
        let cancel = Arc::new(AtomicBool::new(false));
        let outcome = interruptible(py, &cancel, || sim.run_cancellable(&mut columns, &cancel))?;
        let result = match outcome {
            Ok(Some(r)) => r,
            // Cancelled: `interruptible` raised KeyboardInterrupt before this.
            Ok(None) => return Err(RunError::new_err("the run was cancelled")),
            Err(e) => return Err(RunError::new_err(format!("the run failed: {e}"))),
        };
        columns.finish();
        let summary = RunSummary::new(&file.title(), s, &result.metrics);
        let text =
            serde_json::to_string(&summary).map_err(|e| cli_error(waylay_cli::error::CliError::run(e)))?;
        let summary = py.import("json")?.call_method1("loads", (text,))?.unbind();
        let trace = PyDict::new(py);
        for (name, column) in TRACE_COLUMNS.iter().zip(columns.columns) {
            let array = PyArray1::from_vec(py, column);
            array.readwrite().make_nonwriteable();
            trace.set_item(name, array)?;
        }
        Ok(Self { trace: trace.unbind(), summary })
    }
}

#[pymethods]
impl Run {
    /// The trace: column name to numpy array.
    #[getter]
    fn trace(&self, py: Python<'_>) -> Py<PyDict> {
        self.trace.clone_ref(py)
    }

    /// The summary (`waylay simulate --json`): metrics, peaks, limits, gains.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }

    /// The trace's column names, in trace.csv's order.
    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        TRACE_COLUMNS.to_vec()
    }

    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        match self.trace.bind(py).get_item(name)? {
            Some(v) => Ok(v.unbind()),
            None => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "{name:?} is not a trace column: expected one of {}",
                TRACE_COLUMNS.join(", ")
            ))),
        }
    }

    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.trace.bind(py).get_item("t")?.map_or(Ok(0), |t| t.len())
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<waylay.Run of {} samples>", self.__len__(py)?))
    }
}
