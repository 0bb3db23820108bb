//! The summary of one run (stable keys, units in the names) and the columns of a trace: what the
//! command line prints and writes and what the browser shows, computed once here.

use super::{Metrics, PlantKind, Scenario, StepRecord};
use crate::KinematicController;
use serde::Serialize;
use std::collections::BTreeMap;
use std::string::{String, ToString};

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
    /// Control ticks where the controller fell back (the MPC's solver failed); left out when 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub fallback_ticks: u64,
    /// Control ticks without an interception (interception heading).
    pub no_interception_ticks: u64,
    /// Control ticks with a torque limit active.
    pub saturated_ticks: u64,
    /// Integration steps.
    pub steps: u64,
}

impl RunSummary {
    /// The summary of metrics `m` of a run of `scenario`.
    pub fn new(title: &str, scenario: &Scenario<f64>, m: &Metrics<f64>) -> Self {
        let c = &scenario.controller;
        // Inserted one by one: collecting sorts first, a second sort in the browser's module.
        let mut gains = BTreeMap::new();
        for n in c.param_names() {
            if let Some(v) = c.param(n) {
                gains.insert((*n).to_string(), v);
            }
        }
        Self {
            scenario: title.to_string(),
            controller: c.name().into(),
            strategy: scenario.strategy.name().into(),
            plant: match scenario.plant_kind {
                PlantKind::Dynamic => "dynamic".into(),
                PlantKind::Kinematic => "kinematic".into(),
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
            fallback_ticks: m.fallback_ticks,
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

/// One sample as the values of [`TRACE_COLUMNS`] (NaN where there is no interception).
pub fn trace_row(r: &StepRecord<f64>) -> [f64; 27] {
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

fn is_zero(n: &u64) -> bool {
    *n == 0
}
