//! The summary of one run (stable keys, units in the names) and the columns of a trace: what the
//! command line prints and writes and what the browser shows, computed once here.

use super::{LimitCounts, Metrics, Scenario, StepRecord};
use crate::Parameters;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::string::{String, ToString};
use std::vec::Vec;

/// A controller's parameters by name, kept sorted by name: in JSON an object with sorted keys.
///
/// A sorted list rather than a `BTreeMap`: a run has a handful of gains, and the map's code was
/// 5 KB of the browser's module.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Gains(Vec<(String, f64)>);

impl Gains {
    /// Sets `name` to `value` (its unit is the parameter's), keeping the names sorted.
    pub fn insert(&mut self, name: &str, value: f64) {
        match self.find(name) {
            Ok(i) => {
                if let Some(e) = self.0.get_mut(i) {
                    e.1 = value;
                }
            }
            Err(i) => self.0.insert(i, (name.to_string(), value)),
        }
    }

    /// The value of `name`, if the controller has it.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.find(name).ok().and_then(|i| self.0.get(i)).map(|(_, v)| *v)
    }

    /// Where `name` is, or where it would go.
    fn find(&self, name: &str) -> Result<usize, usize> {
        self.0.binary_search_by(|(k, _)| k.as_str().cmp(name))
    }

    /// `(name, value)` in the order of the names.
    pub fn iter(&self) -> impl Iterator<Item = (&str, f64)> {
        self.0.iter().map(|(k, v)| (k.as_str(), *v))
    }

    /// Number of gains.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Gains {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.iter())
    }
}

impl<'de> Deserialize<'de> for Gains {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let map = BTreeMap::<String, f64>::deserialize(d)?;
        Ok(Gains(map.into_iter().collect()))
    }
}

/// The summary of one run, with stable keys (units in the names).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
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
    pub gains: Gains,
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
    /// integral (T_R^2 + T_L^2) dt (N^2 m^2 s); null for a plant without torques.
    pub torque_energy: Option<f64>,
    /// Mechanical energy (J); null for a plant without torques.
    pub mechanical_energy_j: Option<f64>,
    /// Total variation of v_c (m/s).
    pub tv_v: f64,
    /// Total variation of w_c (rad/s).
    pub tv_w: f64,
    /// Largest wheel torque (N m); null for a plant without torques.
    pub peak_torque_nm: Option<f64>,
    /// Largest |v_c| commanded (m/s).
    pub peak_v_mps: f64,
    /// Largest |w_c| commanded (rad/s).
    pub peak_w_radps: f64,
    /// Largest wheel speed the robot reached (rad/s): its true state, not its commands.
    pub peak_wheel_speed_radps: f64,
    /// Largest |v| the robot reached (m/s).
    pub peak_speed_mps: f64,
    /// Largest |w| the robot reached (rad/s).
    pub peak_turn_rate_radps: f64,
    /// Largest |v'| of the robot (m/s^2).
    pub peak_accel_mps2: f64,
    /// Largest |w'| of the robot (rad/s^2).
    pub peak_angular_accel_radps2: f64,
    /// The share of the integration steps (0 to 1) in which each of the robot's limits acted.
    pub limited: LimitShares,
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

/// The share of a run's integration steps (0 to 1) in which each of the robot's limits acted.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct LimitShares {
    /// The torque limit.
    pub torque: f64,
    /// The wheel-speed limit.
    pub wheel_speed: f64,
    /// The linear-speed limit.
    pub linear_speed: f64,
    /// The angular-speed limit.
    pub angular_speed: f64,
    /// The linear-acceleration limit.
    pub linear_accel: f64,
    /// The angular-acceleration limit.
    pub angular_accel: f64,
}

impl LimitShares {
    /// The shares of `counts` over `steps` steps.
    pub fn of(counts: &LimitCounts, steps: u64) -> Self {
        let share = |n: u64| if steps == 0 { 0.0 } else { n as f64 / steps as f64 };
        Self {
            torque: share(counts.torque),
            wheel_speed: share(counts.wheel_speed),
            linear_speed: share(counts.v),
            angular_speed: share(counts.w),
            linear_accel: share(counts.accel),
            angular_accel: share(counts.alpha),
        }
    }

    /// `(name, share)` of each limit, in a stable order.
    pub fn named(&self) -> [(&'static str, f64); 6] {
        [
            ("torque", self.torque),
            ("wheel_speed", self.wheel_speed),
            ("linear_speed", self.linear_speed),
            ("angular_speed", self.angular_speed),
            ("linear_accel", self.linear_accel),
            ("angular_accel", self.angular_accel),
        ]
    }
}

impl RunSummary {
    /// The summary of metrics `m` of a run of `scenario`.
    pub fn new(title: &str, scenario: &Scenario<f64>, m: &Metrics<f64>) -> Self {
        let c = &scenario.closed_loop.controller;
        let mut gains = Gains::default();
        for n in c.param_names() {
            if let Some(v) = c.param(n) {
                gains.insert(n, v);
            }
        }
        Self {
            scenario: title.to_string(),
            controller: c.name().into(),
            strategy: scenario.closed_loop.strategy.name().into(),
            plant: scenario.closed_loop.plant_kind.name().into(),
            gains,
            itse_tracking: m.tracking.itse,
            itse_control: m.control.itse,
            ise_tracking: m.tracking.ise,
            iae_tracking: m.tracking.iae,
            convergence_tracking_s: m.tracking.convergence_time,
            convergence_control_s: m.control.convergence_time,
            torque_energy: m.has_torques.then_some(m.torque_energy),
            mechanical_energy_j: m.has_torques.then_some(m.mechanical_energy),
            tv_v: m.tv_v,
            tv_w: m.tv_w,
            peak_torque_nm: m.has_torques.then_some(m.peak_torque),
            peak_v_mps: m.peak_v,
            peak_w_radps: m.peak_w,
            peak_wheel_speed_radps: m.real.wheel_speed,
            peak_speed_mps: m.real.v,
            peak_turn_rate_radps: m.real.w,
            peak_accel_mps2: m.real.accel,
            peak_angular_accel_radps2: m.real.alpha,
            limited: LimitShares::of(&m.limited, m.steps),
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

#[cfg(test)]
mod tests {
    use super::Gains;

    #[test]
    fn gains_stay_sorted_whatever_the_order_they_come_in_and_serialise_as_a_sorted_object() {
        let mut a = Gains::default();
        for (n, v) in [("k2", 2.0), ("g1", 10.0), ("k1", 1.0), ("bd", 0.5), ("g1", 11.0)] {
            a.insert(n, v);
        }
        let names: std::vec::Vec<&str> = a.iter().map(|(n, _)| n).collect();
        assert_eq!(names, ["bd", "g1", "k1", "k2"]);
        assert_eq!((a.get("g1"), a.get("phi"), a.len()), (Some(11.0), None, 4));
        let json = serde_json::to_string(&a).unwrap_or_default();
        assert_eq!(json, r#"{"bd":0.5,"g1":11.0,"k1":1.0,"k2":2.0}"#);
        let back: Gains =
            serde_json::from_str(r#"{"k2":2.0,"bd":0.5,"k1":1.0,"g1":11.0}"#).unwrap_or_default();
        assert_eq!(back, a);
    }
}
