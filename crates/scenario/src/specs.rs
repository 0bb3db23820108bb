//! The scenario's knowledge exported: the TOML key of each core field (the one mapping from the
//! core's typed errors to the file), and every section's keys as JSON, from which the browser
//! builds its controls.

use crate::key::{Dv, Key, Ty};
use crate::sections::{control, plant, reference, robot, run, tune};
use serde::Serialize;
use waylay_core::{tune::Metric, ControllerKind, HeadingKind};

/// The key in the scenario file of a core `Scenario` field (`model.mass` is `robot.mass`,
/// `dt` is `simulation.dt`); fields the file names alike pass through.
pub fn toml_key(field: &str) -> String {
    let (head, rest) = field.split_once('.').unwrap_or((field, ""));
    let mapped = match (head, rest) {
        ("model", r) => format!("robot.{r}"),
        ("plant", "mass" | "platform_mass") => "plant.mass_scale".into(),
        ("plant", "inertia") => "plant.inertia_scale".into(),
        ("plant", "wheel_radius") => "plant.wheel_radius_scale".into(),
        ("plant", r) => format!("robot.{r}"),
        ("dt" | "horizon" | "control_every", _) => format!("simulation.{head}"),
        ("velocity_loop", "k_v") => "plant.velocity_gain_v".into(),
        ("velocity_loop", _) => "plant.velocity_gain_w".into(),
        ("limits", "torque") => "robot.torque_limit".into(),
        ("limits", "motion.v") => "robot.linear_speed_limit".into(),
        ("limits", "motion.w") => "robot.angular_speed_limit".into(),
        ("limits", "motion.accel") => "robot.linear_accel_limit".into(),
        ("limits", "motion.alpha") => "robot.angular_accel_limit".into(),
        ("limits", _) => "robot.wheel_speed_limit".into(),
        ("latency_ticks" | "encoder_counts", _) => format!("plant.{head}"),
        ("target_sensing", "position_std") => "plant.target_noise_position_std".into(),
        ("target_sensing", "heading_std") => "plant.target_noise_heading_std".into(),
        ("target_sensing", _) => "plant.target_filter_time_constant".into(),
        ("standoff", r) => format!("reference.standoff_{r}"),
        ("initial_pose" | "initial_velocity", _) => format!("robot.{head}"),
        ("strategy", r) => format!("heading.{r}"),
        ("noise", "position") => "plant.noise_position_std".into(),
        ("noise", _) => "plant.noise_heading_std".into(),
        ("disturbance", "std") => "plant.disturbance_std".into(),
        ("disturbance", _) => "plant.disturbance_right".into(),
        ("command_bound", r) => format!("simulation.command_bound_{r}"),
        ("thresholds", "position") => "metrics.position_threshold".into(),
        ("thresholds", "heading") => "metrics.heading_threshold".into(),
        ("thresholds", _) => "metrics.reach_radius".into(),
        _ => field.to_string(),
    };
    mapped
}

/// A key as the browser reads it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct KeyJson {
    /// Name in its section.
    pub name: &'static str,
    /// `number`, `integer`, `boolean`, `choice`, `text`, `numbers`, `list`, `interval`, `section`.
    pub kind: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// One line on what it is.
    pub doc: &'static str,
    /// The default (`null` when off unless given).
    pub default: serde_json::Value,
    /// What it accepts, in words.
    pub accepted: String,
    /// The accepted bounds of a number (`null` where open).
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
    /// The choices of a choice key.
    pub choices: Vec<&'static str>,
    /// A range worth exploring (a slider's), for the parameters of controllers and headings.
    pub typical: Option<[f64; 2]>,
}

fn json(key: &Key, typical: Option<[f64; 2]>) -> KeyJson {
    use waylay_core::Accepted as A;
    let (kind, min, max, choices) = match key.ty {
        Ty::Num(a) => {
            let (lo, hi) = match a {
                A::Finite => (None, None),
                A::NonNegative | A::Positive => (Some(0.0), None),
                A::Between(lo, hi) => (Some(lo), Some(hi)),
            };
            ("number", lo, hi, vec![])
        }
        Ty::Int { min, max } => ("integer", Some(min as f64), Some(max as f64), vec![]),
        Ty::Bool => ("boolean", None, None, vec![]),
        Ty::Choice(of) => ("choice", None, None, of.to_vec()),
        Ty::Text { .. } => ("text", None, None, vec![]),
        Ty::Point(..) | Ty::Points { .. } => ("numbers", None, None, vec![]),
        Ty::Interval(_) => ("interval", None, None, vec![]),
        Ty::Choices { of, .. } => ("list", None, None, of.to_vec()),
        Ty::Tables { .. } => ("list", None, None, vec![]),
        Ty::Section => ("section", None, None, vec![]),
    };
    let default = match key.default {
        Dv::None | Dv::Empty => serde_json::Value::Null,
        Dv::Num(x) => x.into(),
        Dv::Int(i) => i.into(),
        Dv::Bool(b) => b.into(),
        Dv::Str(s) => s.into(),
        Dv::Nums(xs) => xs.to_vec().into(),
    };
    KeyJson {
        name: key.name,
        kind,
        unit: key.unit,
        doc: key.doc,
        default,
        accepted: key.accepted(),
        min,
        max,
        choices,
        typical,
    }
}

/// Every section's keys, the controllers' and the references' by kind, the strategies (name, symbol,
/// two sentences, the names of their numeric `[heading]` parameters and of those only they
/// accept) and the metrics of a run (name, unit, a sentence), as JSON.
pub fn specs_json() -> serde_json::Value {
    let keys = |ks: &[Key]| {
        serde_json::to_value(ks.iter().map(|k| json(k, None)).collect::<Vec<_>>()).unwrap_or_default()
    };
    // The MPC only where its QP solver is built (not in the browser, whose reader refuses it).
    let controllers: serde_json::Map<String, serde_json::Value> = ControllerKind::ALL
        .iter()
        .filter(|k| **k != ControllerKind::Mpc || cfg!(feature = "mpc"))
        .map(|k| {
            let specs: Vec<KeyJson> = control::controller_keys(*k)
                .iter()
                .map(|key| json(key, k.specs().iter().find(|s| s.name == key.name).map(|s| s.typical)))
                .collect();
            (k.name().to_string(), serde_json::to_value(specs).unwrap_or_default())
        })
        .collect();
    let references: serde_json::Map<String, serde_json::Value> =
        reference::KINDS.iter().map(|k| (k.to_string(), keys(reference::keys(k)))).collect();
    let strategies: Vec<serde_json::Value> = HeadingKind::ALL
        .iter()
        .map(|h| {
            let params: Vec<&str> = h.specs().iter().map(|s| s.name).collect();
            let only: Vec<&str> =
                control::EXCLUSIVE.iter().filter(|(_, owner)| owner == h).map(|(name, _)| *name).collect();
            serde_json::json!({ "name": h.name(), "symbol": h.symbol(), "doc": h.describe(), "params": params, "exclusive": only })
        })
        .collect();
    // The metrics of a run, in the order of `Metric::ALL` (a playground's metric values).
    let measures: Vec<serde_json::Value> = Metric::ALL
        .iter()
        .map(|m| serde_json::json!({ "name": m.name(), "unit": m.unit(), "doc": m.describe() }))
        .collect();
    serde_json::json!({
        "robot": keys(robot::KEYS),
        "plant": keys(plant::KEYS),
        "heading": keys(&control::heading_keys()),
        "strategies": strategies,
        "controllers": controllers,
        "references": references,
        "simulation": keys(run::SIMULATION_KEYS),
        "metrics": keys(run::METRICS_KEYS),
        "tune": keys(tune::TUNE_KEYS),
        "swarm": keys(crate::sections::optimizer::SWARM_KEYS),
        "measures": measures,
    })
}
