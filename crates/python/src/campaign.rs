//! `Campaign`: a `[sweep]` campaign's runs and summary, run here (`Scenario.sweep()`) or joined
//! from parts run anywhere (`Scenario.sweep_part`, `waylay.merge`), with the CSV that `waylay
//! sweep --out` writes, byte for byte.

use crate::errors::{bad_value, cli_error};
use crate::interrupt::interruptible;
use crate::scenario::Scenario;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use waylay_cli::commands::sweep::{part_rows, summary_json, sweep_of};
use waylay_cli::export::runs::{header, runs_bytes};
use waylay_core::sweep::{run_cases, Dimension, RunRow, Shard};
use waylay_scenario::ScenarioFile;

/// One number of a run.
type Metric<'a> = dyn Fn(&RunRow) -> Option<f64> + 'a;

/// A campaign's runs: `rows` (column name to a numpy array for numbers, a list of str for the
/// controller, heading and failure; the columns of runs.csv, NaN where a value is absent),
/// `summary` (the dict `waylay sweep --json` prints, `groups` among it) and `to_csv()`.
#[pyclass(module = "waylay", frozen)]
pub struct Campaign {
    rows: Vec<RunRow>,
    cases: usize,
    summary: Py<PyAny>,
}

/// The rows of `cases` of `file`'s campaign, interruptible.
fn run(py: Python<'_>, file: &ScenarioFile, shard: Option<Shard>) -> PyResult<(Vec<RunRow>, usize)> {
    let sweep = sweep_of(file).map_err(cli_error)?;
    let all = sweep.spec.cases(sweep.references.len());
    let range = shard.map_or(0..all.len(), |s| s.range(all.len()));
    let cases = all.get(range).unwrap_or_default();
    let cancel = Arc::new(AtomicBool::new(false));
    let rows = interruptible(py, &cancel, || {
        run_cases(cases, &file.scenario, &sweep.references, &sweep.configs, &|| {}, Some(&cancel))
    })?;
    Ok((rows, all.len()))
}

impl Campaign {
    fn of(py: Python<'_>, file: &ScenarioFile, rows: Vec<RunRow>, cases: usize) -> PyResult<Self> {
        let text = summary_json(file, cases, &rows).map_err(cli_error)?;
        let summary = py.import("json")?.call_method1("loads", (text,))?.unbind();
        Ok(Self { rows, cases, summary })
    }
}

/// `Scenario.sweep()`: the whole campaign here.
pub fn sweep(py: Python<'_>, file: &ScenarioFile, shard: Option<Shard>) -> PyResult<Campaign> {
    let (rows, cases) = run(py, file, shard)?;
    Campaign::of(py, file, rows, cases)
}

/// `Scenario.sweep_part(index, count)`: the part's runs.csv text.
pub fn part(py: Python<'_>, file: &ScenarioFile, index: usize, count: usize) -> PyResult<String> {
    let shard = Shard::new(index, count).ok_or_else(|| {
        bad_value(format!("part {index} of {count} is not accepted: expected 0 <= index < count"))
    })?;
    let (rows, _) = run(py, file, Some(shard))?;
    let bytes = runs_bytes(&rows).map_err(cli_error)?;
    String::from_utf8(bytes).map_err(|e| bad_value(e.to_string()))
}

/// Joins the runs.csv texts of parts `0` to `len(parts) - 1` of `scenario`'s campaign (each
/// from `Scenario.sweep_part(k, len(parts))` or `waylay sweep --shard k/N`), in that order,
/// into its `Campaign`; a part that is not that campaign's raises `ScenarioError`.
#[pyfunction]
pub fn merge(py: Python<'_>, scenario: &Scenario, parts: Vec<String>) -> PyResult<Campaign> {
    let file = &scenario.file;
    let sweep = sweep_of(file).map_err(cli_error)?;
    let count = parts.len();
    let mut rows = Vec::new();
    for (k, text) in parts.iter().enumerate() {
        let shard = Shard::new(k, count).ok_or_else(|| bad_value("merge: no parts"))?;
        rows.extend(
            part_rows(file, &sweep, shard, &format!("part {k} of {count}"), text).map_err(cli_error)?,
        );
    }
    if count == 0 {
        return Err(bad_value("merge: parts is empty: expected the runs.csv text of each part"));
    }
    Campaign::of(py, file, rows, sweep.spec.case_count(sweep.references.len()))
}

#[pymethods]
impl Campaign {
    /// The runs, one column per runs.csv column.
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let r = &self.rows;
        let column = |f: &Metric<'_>| r.iter().map(|row| f(row).unwrap_or(f64::NAN)).collect::<Vec<f64>>();
        d.set_item("case", PyArray1::from_vec(py, r.iter().map(|x| x.case.index as i64).collect()))?;
        d.set_item("reference", PyArray1::from_vec(py, r.iter().map(|x| x.case.reference as i64).collect()))?;
        d.set_item("controller", r.iter().map(|x| x.controller.name()).collect::<Vec<_>>())?;
        d.set_item("strategy", r.iter().map(|x| x.strategy.name()).collect::<Vec<_>>())?;
        for (k, dim) in Dimension::ALL.iter().enumerate() {
            d.set_item(
                dim.key(),
                PyArray1::from_vec(py, column(&|x| x.case.values.get(k).copied().flatten())),
            )?;
        }
        let named: [(&str, &Metric<'static>); 9] = [
            ("itse_tracking", &|x| x.itse),
            ("convergence_s", &|x| x.convergence),
            ("energy_j", &|x| x.energy),
            ("peak_torque_nm", &|x| x.peak_torque),
            ("peak_wheel_speed_radps", &|x| x.peaks.map(|p| p.wheel_speed)),
            ("peak_speed_mps", &|x| x.peaks.map(|p| p.v)),
            ("peak_turn_rate_radps", &|x| x.peaks.map(|p| p.w)),
            ("peak_accel_mps2", &|x| x.peaks.map(|p| p.accel)),
            ("peak_angular_accel_radps2", &|x| x.peaks.map(|p| p.alpha)),
        ];
        for (name, f) in named {
            d.set_item(name, PyArray1::from_vec(py, column(f)))?;
        }
        d.set_item("failure", r.iter().map(|x| x.failure.clone()).collect::<Vec<_>>())?;
        debug_assert_eq!(d.len(), header().len());
        Ok(d)
    }

    /// The summary (`waylay sweep --json`): groups, head-to-head, interception losses.
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyAny> {
        self.summary.clone_ref(py)
    }

    /// The per-pair summaries (`summary["groups"]`).
    #[getter]
    fn groups(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(self.summary.bind(py).get_item("groups")?.unbind())
    }

    /// The number of cases.
    #[getter]
    fn cases(&self) -> usize {
        self.cases
    }

    /// runs.csv's text, as `waylay sweep --out` writes it.
    fn to_csv(&self) -> PyResult<String> {
        let bytes = runs_bytes(&self.rows).map_err(cli_error)?;
        String::from_utf8(bytes).map_err(|e| bad_value(e.to_string()))
    }

    fn __len__(&self) -> usize {
        self.rows.len()
    }

    fn __repr__(&self) -> String {
        format!("<waylay.Campaign of {} cases, {} runs>", self.cases, self.rows.len())
    }
}
