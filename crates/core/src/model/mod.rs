//! The robot: pose and unicycle kinematics (eq. 1), physical parameters (Table 1), the dynamic
//! model with wheel torques (eq. 8), wheel speeds, wheel-encoder odometry, and the dynamic
//! (torque) controller.

mod dynamic_controller;
mod dynamics;
mod kinematics;
mod odometry;
mod params;

pub(crate) use dynamic_controller::within;
pub use dynamic_controller::{DynamicController, TorqueCommand, VelocityLoop};
pub use dynamics::{DynamicState, Torques};
pub use kinematics::{Pose, Velocity, WheelSpeeds};
pub use odometry::Odometry;
pub use params::{RobotField, RobotParams};
