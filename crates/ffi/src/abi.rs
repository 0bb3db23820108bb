//! The ABI's plain data: the core's own `repr(C)` types in `float`, the status codes, the
//! limits with "none" as 0, and what a step returns.

use waylay_core::closed_loop::Limits;
use waylay_core::trajectory::Circle;
use waylay_core::CommandLimits;
use waylay_core::{DynamicState, Pose, RobotParams, TargetState, Torques, Velocity, VelocityLoop};

/// A planar pose: x, y (m), heading theta (rad).
pub type WaylayPose = Pose<f32>;
/// A body velocity: v (m/s), w (rad/s).
pub type WaylayVelocity = Velocity<f32>;
/// The reference (target) state: pose, v (m/s), w (rad/s), tangential acceleration (m/s^2).
pub type WaylayTarget = TargetState<f32>;
/// Wheel torques, right and left (N m).
pub type WaylayTorques = Torques<f32>;
/// The robot's physical parameters (Table 1): half-track L and wheel radius R (m), mass (kg),
/// platform mass (kg), inertia (kg m^2), wheel inertia (kg m^2), centre-of-mass offset d (m).
pub type WaylayRobot = RobotParams<f32>;
/// The velocity loop's gains K_v, K_w (1/s, eq. 8).
pub type WaylayVelocityLoop = VelocityLoop<f32>;
/// A plant's state: pose and body velocity.
pub type WaylayState = DynamicState<f32>;
/// A circle: centre (m), radius (m), speed (m/s), start angle (rad), direction.
pub type WaylayCircle = Circle<f32>;

/// What a call did.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaylayStatus {
    /// Done.
    Ok = 0,
    /// A pointer argument was NULL.
    NullPointer = 1,
    /// An input was NaN or infinite.
    NotFinite = 2,
    /// The period was not > 0.
    BadPeriod = 3,
    /// No parameter of that name (or a name that is not UTF-8).
    UnknownName = 4,
    /// A value outside its accepted range (the parameter's spec; a physical parameter outside its
    /// magnitude, `[1e-6, 1e6]` in its unit, or `[0, 1e6]`, `[-1e6, 1e6]`).
    OutOfRange = 5,
    /// The object was not initialised by its `_init`.
    NotInitialised = 6,
    /// A kind this ABI does not offer.
    Unsupported = 7,
}

/// The desired-heading strategies the ABI offers, with their defaults.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaylayHeading {
    /// theta_r (eq. 9).
    Reference = 0,
    /// theta_TR, the line of sight (eq. 12).
    LineOfSight = 1,
    /// theta_TVR, the interception heading (eqs. 14-16).
    Intercept = 2,
}

/// The kinematic controllers the ABI offers, with their default gains (set others by name).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaylayControllerKind {
    /// First-order sliding mode (eqs. 19-21).
    SlidingMode = 0,
    /// Backstepping with the shunting model (eqs. 22-23).
    Backstepping = 1,
    /// Kanayama's law.
    Kanayama = 2,
}

/// The robot's limits; a value `<= 0` means none.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaylayLimits {
    /// Wheel torque (N m).
    pub torque: f32,
    /// Wheel speed (rad/s).
    pub wheel_speed: f32,
    /// Linear speed (m/s).
    pub linear_speed: f32,
    /// Angular speed (rad/s).
    pub angular_speed: f32,
    /// Linear acceleration (m/s^2).
    pub linear_accel: f32,
    /// Angular acceleration (rad/s^2).
    pub angular_accel: f32,
}

impl WaylayLimits {
    pub(crate) fn is_finite(&self) -> bool {
        [
            self.torque,
            self.wheel_speed,
            self.linear_speed,
            self.angular_speed,
            self.linear_accel,
            self.angular_accel,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    /// The core's limits.
    pub(crate) fn core(&self) -> Limits<f32> {
        let some = |v: f32| (v > 0.0).then_some(v);
        Limits {
            torque: some(self.torque),
            wheel_speed: some(self.wheel_speed),
            motion: CommandLimits {
                v: some(self.linear_speed),
                w: some(self.angular_speed),
                accel: some(self.linear_accel),
                alpha: some(self.angular_accel),
            },
        }
    }
}

/// A tracker's configuration.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WaylayConfig {
    /// The controller's model of the robot.
    pub model: WaylayRobot,
    /// The dynamic controller's velocity-loop gains (eq. 8).
    pub velocity_loop: WaylayVelocityLoop,
    /// The robot's limits.
    pub limits: WaylayLimits,
    /// A [`WaylayHeading`].
    pub heading: u32,
    /// A [`WaylayControllerKind`].
    pub controller: u32,
}

/// The step's command is held by a limit (wheel, linear or angular speed).
pub const WAYLAY_LIMITED: u32 = 1;
/// A wheel torque was clipped at the torque limit.
pub const WAYLAY_TORQUE_SATURATED: u32 = 2;
/// The sliding mode's singularity guard acted.
pub const WAYLAY_GUARDED: u32 = 4;
/// The interception heading predicted an interception point.
pub const WAYLAY_INTERCEPT_PREDICTED: u32 = 8;

/// What one control step gives.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WaylayCommand {
    /// The `cmd_vel` for a robot that takes velocities: within its wheel and speed limits.
    pub cmd_vel: WaylayVelocity,
    /// The wheel torques of the dynamic controller (eq. 8), for a robot that takes torques.
    pub torques: WaylayTorques,
    /// The desired heading theta_d (rad).
    pub theta_d: f32,
    /// `WAYLAY_LIMITED | WAYLAY_TORQUE_SATURATED | ...`.
    pub flags: u32,
}
