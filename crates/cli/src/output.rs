//! Writing results: every file goes through a temporary file in the same folder and a rename,
//! so an interrupted run leaves no half-written file.

use crate::error::{CliError, CliResult};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use waylay_core::sim::{Metrics, StepRecord, Trace};
use waylay_core::KinematicController;

/// Writes `bytes` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> CliResult<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(|e| CliError::io(&dir, e))?;
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(|e| CliError::io(&dir, e))?;
    tmp.write_all(bytes).map_err(|e| CliError::io(path, e))?;
    tmp.as_file().sync_all().map_err(|e| CliError::io(path, e))?;
    tmp.persist(path).map_err(|e| CliError::io(path, e.error))?;
    Ok(())
}

/// Serializes `value` as pretty JSON to `path`, atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> CliResult<()> {
    let mut s = serde_json::to_string_pretty(value).map_err(CliError::run)?;
    s.push('\n');
    write_atomic(path, s.as_bytes())
}

/// Creates the output folder.
pub fn ensure_dir(dir: &Path) -> CliResult<()> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::io(dir, e))
}

/// The summary of one run, with stable keys (units in the names).
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct RunSummary {
    /// Scenario title.
    pub scenario: String,
    /// Controller kind.
    pub controller: String,
    /// Heading strategy.
    pub strategy: String,
    /// `dynamic` or `kinematic`.
    pub plant: String,
    /// Every controller parameter.
    pub gains: BTreeMap<String, f64>,
    /// ITSE on the tracking error.
    pub itse_tracking: f64,
    /// ITSE on the control error (the paper's J).
    pub itse_control: f64,
    /// ISE on the tracking error.
    pub ise_tracking: f64,
    /// IAE on the tracking error.
    pub iae_tracking: f64,
    /// Convergence time of the tracking error (s), null if none.
    pub convergence_tracking_s: Option<f64>,
    /// Convergence time of the control error (s), null if none.
    pub convergence_control_s: Option<f64>,
    /// integral (T_R^2 + T_L^2) dt (N^2 m^2 s).
    pub torque_energy: f64,
    /// Mechanical energy (J).
    pub mechanical_energy_j: f64,
    /// Total variation of v_c (m/s).
    pub tv_v: f64,
    /// Total variation of w_c (rad/s).
    pub tv_w: f64,
    /// Largest wheel torque (N m).
    pub peak_torque_nm: f64,
    /// Largest |v_c| (m/s).
    pub peak_v_mps: f64,
    /// Largest |w_c| (rad/s).
    pub peak_w_radps: f64,
    /// First time within the reach radius (s), null if never.
    pub reached_at_s: Option<f64>,
    /// Distance at the horizon (m).
    pub final_distance_m: f64,
    /// Tracking error at the horizon [x_e m, y_e m, theta_e rad].
    pub final_error_tracking: [f64; 3],
    /// Control ticks where the sliding-mode guard acted.
    pub guard_ticks: u64,
    /// Control ticks without an interception (interception heading).
    pub no_interception_ticks: u64,
    /// Control ticks with a torque limit active.
    pub saturated_ticks: u64,
    /// Integration steps.
    pub steps: u64,
}

impl RunSummary {
    /// The summary of metrics `m` of a run of `scenario`.
    pub fn new(title: &str, scenario: &waylay_core::sim::Scenario<f64>, m: &Metrics<f64>) -> Self {
        let c = &scenario.controller;
        let gains =
            c.param_names().iter().filter_map(|n| c.param(n).map(|v| ((*n).to_string(), v))).collect();
        Self {
            scenario: title.to_string(),
            controller: c.name().into(),
            strategy: scenario.strategy.name().into(),
            plant: match scenario.plant_kind {
                waylay_core::sim::PlantKind::Dynamic => "dynamic".into(),
                waylay_core::sim::PlantKind::Kinematic => "kinematic".into(),
            },
            gains,
            itse_tracking: m.tracking.itse,
            itse_control: m.control.itse,
            ise_tracking: m.tracking.ise,
            iae_tracking: m.tracking.iae,
            convergence_tracking_s: m.tracking.convergence_time,
            convergence_control_s: m.control.convergence_time,
            torque_energy: m.torque_energy,
            mechanical_energy_j: m.mechanical_energy,
            tv_v: m.tv_v,
            tv_w: m.tv_w,
            peak_torque_nm: m.peak_torque,
            peak_v_mps: m.peak_v,
            peak_w_radps: m.peak_w,
            reached_at_s: m.reached_at,
            final_distance_m: m.final_distance,
            final_error_tracking: [
                m.tracking.final_error.x,
                m.tracking.final_error.y,
                m.tracking.final_error.theta,
            ],
            guard_ticks: m.guard_ticks,
            no_interception_ticks: m.no_interception_ticks,
            saturated_ticks: m.saturated_ticks,
            steps: m.steps,
        }
    }
}

/// The columns of a trace CSV, in order.
pub const TRACE_COLUMNS: [&str; 27] = [
    "t",
    "x",
    "y",
    "theta",
    "v",
    "w",
    "x_d",
    "y_d",
    "theta_r",
    "v_d",
    "w_d",
    "xe_tracking",
    "ye_tracking",
    "thetae_tracking",
    "xe_control",
    "ye_control",
    "thetae_control",
    "theta_d",
    "v_c",
    "w_c",
    "torque_r",
    "torque_l",
    "omega_r",
    "omega_l",
    "intercept_dt",
    "intercept_x",
    "intercept_y",
];

fn row(r: &StepRecord<f64>) -> [f64; 27] {
    let i = r.heading.intercept.interception();
    let nan = f64::NAN;
    [
        r.time,
        r.pose.x,
        r.pose.y,
        r.pose.theta,
        r.velocity.v,
        r.velocity.w,
        r.target.pose.x,
        r.target.pose.y,
        r.target.pose.theta,
        r.target.v,
        r.target.w,
        r.tracking_error.x,
        r.tracking_error.y,
        r.tracking_error.theta,
        r.control_error.x,
        r.control_error.y,
        r.control_error.theta,
        r.heading.theta,
        r.command.v,
        r.command.w,
        r.torques.right,
        r.torques.left,
        r.wheels.right,
        r.wheels.left,
        i.map_or(nan, |i| i.time),
        i.map_or(nan, |i| i.x),
        i.map_or(nan, |i| i.y),
    ]
}

/// The trace as CSV text (an absent interception is an empty cell).
pub fn trace_csv(trace: &Trace<f64>) -> String {
    let mut s = TRACE_COLUMNS.join(",");
    s.push('\n');
    for r in &trace.records {
        let cells: Vec<String> =
            row(r).iter().map(|v| if v.is_nan() { String::new() } else { format!("{v}") }).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// A trace read back from CSV: one column per name.
#[derive(Clone, Debug, Default)]
pub struct TraceTable {
    /// Column name to values (NaN for empty cells).
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl TraceTable {
    /// A column, or an empty slice.
    pub fn col(&self, name: &str) -> &[f64] {
        self.columns.get(name).map_or(&[], |v| v.as_slice())
    }

    /// Parses trace CSV; the error names the line.
    pub fn parse(text: &str, file: &Path) -> CliResult<Self> {
        let mut lines = text.lines();
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| CliError::Input(format!("{}: empty trace file", file.display())))?
            .split(',')
            .collect();
        for needed in ["t", "x", "y", "x_d", "y_d", "xe_control", "v_c", "w_c", "torque_r", "torque_l"] {
            if !header.contains(&needed) {
                return Err(CliError::Input(format!(
                    "{}:1: the header has no column `{needed}`; expected the columns {}",
                    file.display(),
                    TRACE_COLUMNS.join(",")
                )));
            }
        }
        let mut columns: BTreeMap<String, Vec<f64>> =
            header.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for (n, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != header.len() {
                return Err(CliError::Input(format!(
                    "{}:{}: {} cells, expected {}",
                    file.display(),
                    n + 2,
                    cells.len(),
                    header.len()
                )));
            }
            for (h, c) in header.iter().zip(cells) {
                let v = if c.is_empty() {
                    f64::NAN
                } else {
                    c.parse::<f64>().map_err(|_| {
                        CliError::Input(format!(
                            "{}:{}: column {h}: `{c}` is not a number",
                            file.display(),
                            n + 2
                        ))
                    })?
                };
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
        }
        Ok(Self { columns })
    }

    /// A table straight from a recorded trace.
    pub fn from_trace(trace: &Trace<f64>) -> Self {
        let mut columns: BTreeMap<String, Vec<f64>> =
            TRACE_COLUMNS.iter().map(|h| (h.to_string(), Vec::new())).collect();
        for r in &trace.records {
            for (h, v) in TRACE_COLUMNS.iter().zip(row(r)) {
                if let Some(col) = columns.get_mut(*h) {
                    col.push(v);
                }
            }
        }
        Self { columns }
    }
}
