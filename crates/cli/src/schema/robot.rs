//! `[robot]` and `[plant]`.

use serde::{Deserialize, Serialize};

/// `[robot]`: the controller's model of the robot (Table 1) and its start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSection {
    /// Half track width L (m).
    pub half_track: f64,
    /// Wheel radius R (m).
    pub wheel_radius: f64,
    /// Total mass m (kg).
    pub mass: f64,
    /// Platform mass m_c (kg); defaults to the total mass.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub platform_mass: Option<f64>,
    /// Total inertia I (kg m^2).
    pub inertia: f64,
    /// Wheel inertia I_w (kg m^2).
    pub wheel_inertia: f64,
    /// Centre-of-mass offset d (m).
    pub com_offset: f64,
    /// Wheel torque limit (N m); none by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<f64>,
    /// Wheel speed limit (rad/s); none by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_speed_limit: Option<f64>,
    /// Initial pose [x m, y m, theta rad].
    pub initial_pose: [f64; 3],
    /// Initial body velocity [v m/s, w rad/s].
    pub initial_velocity: [f64; 2],
}

impl Default for RobotSection {
    fn default() -> Self {
        Self {
            half_track: 0.15,
            wheel_radius: 0.03,
            mass: 4.5,
            platform_mass: None,
            inertia: 3.0,
            wheel_inertia: 0.0,
            com_offset: 0.0,
            torque_limit: None,
            wheel_speed_limit: None,
            initial_pose: [6.0, 2.0, core::f64::consts::PI],
            initial_velocity: [0.0, 0.0],
        }
    }
}

/// Plant model kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantModel {
    /// Eq. 8 driven by torques.
    #[default]
    Dynamic,
    /// Ideal: v = v_c, w = w_c.
    Kinematic,
}

/// Disturbance kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DisturbanceKind {
    /// None.
    #[default]
    None,
    /// Constant torques.
    Constant,
    /// Gaussian torques held over each control tick.
    Random,
}

/// `[plant]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantSection {
    /// `dynamic` (eq. 8) or `kinematic` (ideal).
    pub model: PlantModel,
    /// Velocity-loop gain K for both loops (1/s).
    pub velocity_gain: f64,
    /// Linear-speed loop gain K_v (1/s), overriding `velocity_gain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_gain_v: Option<f64>,
    /// Angular-speed loop gain K_w (1/s), overriding `velocity_gain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_gain_w: Option<f64>,
    /// Plant mass (and platform mass) = robot mass times this.
    pub mass_scale: f64,
    /// Plant inertia = robot inertia times this.
    pub inertia_scale: f64,
    /// Plant wheel radius = robot wheel radius times this.
    pub wheel_radius_scale: f64,
    /// Standard deviation of the measured x, y (m).
    pub noise_position_std: f64,
    /// Standard deviation of the measured theta (rad).
    pub noise_heading_std: f64,
    /// Seed of the noise.
    pub noise_seed: u64,
    /// `none`, `constant` or `random`.
    pub disturbance: DisturbanceKind,
    /// Constant disturbance on the right wheel (N m).
    pub disturbance_right: f64,
    /// Constant disturbance on the left wheel (N m).
    pub disturbance_left: f64,
    /// Standard deviation of the random disturbance (N m).
    pub disturbance_std: f64,
    /// Seed of the random disturbance.
    pub disturbance_seed: u64,
}

impl Default for PlantSection {
    fn default() -> Self {
        Self {
            model: PlantModel::Dynamic,
            velocity_gain: 50.0,
            velocity_gain_v: None,
            velocity_gain_w: None,
            mass_scale: 1.0,
            inertia_scale: 1.0,
            wheel_radius_scale: 1.0,
            noise_position_std: 0.0,
            noise_heading_std: 0.0,
            noise_seed: 1,
            disturbance: DisturbanceKind::None,
            disturbance_right: 0.0,
            disturbance_left: 0.0,
            disturbance_std: 0.0,
            disturbance_seed: 1,
        }
    }
}
