//! A campaign's runs as CSV (`runs.csv`): written by `sweep`, and read back by `merge`, which
//! joins the parts that `sweep --shard` ran on several machines.

use super::csv::{cell, Lines};
use crate::error::{CliError, CliResult};
use crate::output::write_atomic;
use std::path::Path;
use waylay_core::sim::RealPeaks;
use waylay_core::sweep::{apply, Case, Dimension, RunRow, DIMENSION_COUNT};
use waylay_core::{ControllerKind, HeadingKind};
use waylay_scenario::{ScenarioFile, SweepSettings};

/// The columns of a run's peaks in `runs.csv`: its torque (empty without torques), then the
/// robot's true state.
pub const PEAK_COLUMNS: [&str; 6] = [
    "peak_torque_nm",
    "peak_wheel_speed_radps",
    "peak_speed_mps",
    "peak_turn_rate_radps",
    "peak_accel_mps2",
    "peak_angular_accel_radps2",
];

/// The most rows of a `runs.csv` read back: a campaign's most runs.
const MAX_ROWS: usize = 1 << 24;

/// The header of `runs.csv`.
pub fn header() -> Vec<&'static str> {
    let mut header = vec!["case", "reference", "controller", "strategy"];
    header.extend(Dimension::ALL.map(Dimension::key));
    header.extend(["itse_tracking", "convergence_s", "energy_j"]);
    header.extend(PEAK_COLUMNS);
    header.push("failure");
    header
}

/// A campaign's runs as CSV bytes: one row per run, a column per dimension.
pub fn runs_bytes(rows: &[RunRow]) -> CliResult<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header()).map_err(CliError::run)?;
    for r in rows {
        let mut rec = vec![
            r.case.index.to_string(),
            r.case.reference.to_string(),
            r.controller.name().into(),
            r.strategy.name().into(),
        ];
        rec.extend(r.case.values.iter().map(|v| cell(*v)));
        rec.extend([cell(r.itse), cell(r.convergence), cell(r.energy), cell(r.peak_torque)]);
        let p = r.peaks;
        rec.extend([
            cell(p.map(|p| p.wheel_speed)),
            cell(p.map(|p| p.v)),
            cell(p.map(|p| p.w)),
            cell(p.map(|p| p.accel)),
            cell(p.map(|p| p.alpha)),
        ]);
        rec.push(r.failure.clone().unwrap_or_default());
        w.write_record(&rec).map_err(CliError::run)?;
    }
    w.into_inner().map_err(CliError::run)
}

/// Writes the runs to `path`, atomically.
pub fn write_runs(path: &Path, rows: &[RunRow]) -> CliResult<()> {
    write_atomic(path, &runs_bytes(rows)?)
}

/// Reads back a `runs.csv` that `sweep` wrote for `file`'s campaign (`name` in messages): every
/// row's case must be one of the campaign's, with the same drawn values to the bit, and its
/// pair one the campaign sweeps; the start of each run is the case's, as `sweep` had it.
pub fn read_runs(
    name: &str,
    text: &str,
    file: &ScenarioFile,
    sweep: &SweepSettings,
) -> CliResult<Vec<RunRow>> {
    let bad = |line: usize, m: String| CliError::Input(format!("{name}:{line}: {m}"));
    let mut r = csv::ReaderBuilder::new().from_reader(Lines { inner: text.as_bytes(), line: 0 });
    let found: Vec<String> =
        r.headers().map_err(|e| bad(1, e.to_string()))?.iter().map(String::from).collect();
    if found != header() {
        return Err(bad(
            1,
            format!("not the header of a campaign's runs.csv; expected {}", header().join(",")),
        ));
    }
    let cases = sweep.spec.cases(sweep.references.len());
    let mut rows = Vec::new();
    for (n, record) in r.records().enumerate() {
        let line = n + 2;
        let record = record.map_err(|e| bad(line, e.to_string()))?;
        if rows.len() == MAX_ROWS {
            return Err(bad(line, format!("more than {MAX_ROWS} rows: not a campaign's runs")));
        }
        rows.push(read_row(&record, &cases, file, sweep).map_err(|m| bad(line, m))?);
    }
    Ok(rows)
}

/// A row's cells, by column.
struct Cells<'a>(Vec<&'a str>);

impl Cells<'_> {
    fn text(&self, i: usize) -> &str {
        self.0.get(i).copied().unwrap_or("")
    }

    /// The number in column `i`, `None` where empty.
    fn number(&self, i: usize) -> Result<Option<f64>, String> {
        let c = self.text(i);
        if c.is_empty() {
            return Ok(None);
        }
        c.parse::<f64>()
            .map(Some)
            .map_err(|_| format!("column {}: {} is not a number", header()[i], waylay_scenario::quoted(c)))
    }
}

/// The row's case: one of the campaign's `cases`, with its reference and drawn values to the bit.
fn read_case<'c>(cells: &Cells<'_>, cases: &'c [Case], file: &ScenarioFile) -> Result<&'c Case, String> {
    let index: usize = cells
        .text(0)
        .parse()
        .map_err(|_| format!("case {} is not a case index", waylay_scenario::quoted(cells.text(0))))?;
    let Some(case) = cases.get(index) else {
        return Err(format!(
            "case {index} is not one of the {} cases of {}'s campaign",
            cases.len(),
            file.file
        ));
    };
    let mut values = [None; DIMENSION_COUNT];
    for (k, v) in values.iter_mut().enumerate() {
        *v = cells.number(4 + k)?;
    }
    let same = |a: &Option<f64>, b: &Option<f64>| a.map(f64::to_bits) == b.map(f64::to_bits);
    if cells.text(1) != case.reference.to_string()
        || !values.iter().zip(&case.values).all(|(a, b)| same(a, b))
    {
        return Err(format!(
            "case {index} is not the one {}'s campaign draws: the runs are of another scenario",
            file.file
        ));
    }
    Ok(case)
}

/// One row of `runs.csv`, checked against the campaign's `cases`.
fn read_row(
    record: &csv::StringRecord,
    cases: &[Case],
    file: &ScenarioFile,
    sweep: &SweepSettings,
) -> Result<RunRow, String> {
    let cells = Cells(record.iter().collect());
    let (text, number) = (|i| cells.text(i), |i| cells.number(i));
    let case = read_case(&cells, cases, file)?;
    let (controller, strategy) = (ControllerKind::from_name(text(2)), HeadingKind::from_name(text(3)));
    let pair = sweep.configs.iter().any(|(s, c)| Some(c.kind()) == controller && Some(s.kind()) == strategy);
    let (Some(controller), Some(strategy), true) = (controller, strategy, pair) else {
        return Err(format!("{} with {} is not a pair {}'s campaign sweeps", text(2), text(3), file.file));
    };
    let at = 4 + DIMENSION_COUNT;
    let peaks: Vec<Option<f64>> = (at + 4..at + 9).map(number).collect::<Result<_, _>>()?;
    let peak = |k: usize| peaks.get(k).copied().flatten().unwrap_or(f64::NAN);
    let failure = text(at + 9);
    Ok(RunRow {
        case: *case,
        controller,
        strategy,
        start: apply(&file.scenario, &sweep.references, case).closed_loop.initial.pose,
        itse: number(at)?,
        convergence: number(at + 1)?,
        energy: number(at + 2)?,
        peak_torque: number(at + 3)?,
        peaks: peaks.iter().any(Option::is_some).then(|| RealPeaks {
            wheel_speed: peak(0),
            v: peak(1),
            w: peak(2),
            accel: peak(3),
            alpha: peak(4),
        }),
        failure: (!failure.is_empty()).then(|| failure.to_string()),
    })
}
