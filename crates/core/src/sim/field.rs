//! The fields of a [`super::Scenario`] its checks name: what a reader of scenarios maps to its
//! own keys, once, without parsing a path.

use crate::model::RobotField;
use core::fmt;

/// A field of [`super::Scenario`] that [`super::Scenario::check`], or a reference's
/// constructor, refuses. Its `Display` is the struct path (`model.mass`, `dt`,
/// `reference.knots[2].t`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// `dt`, the integration step (s).
    Dt,
    /// `horizon`, the length of a run (s).
    Horizon,
    /// `control_every`, integration steps per control period (>= 1).
    ControlEvery,
    /// A parameter of the controller's model (Table 1).
    Model(RobotField),
    /// A parameter of the plant (eq. 8's robot as simulated).
    Plant(RobotField),
    /// `velocity_loop.k_v`, the plant's linear-speed loop gain (1/s).
    VelocityGainV,
    /// `velocity_loop.k_w`, the plant's angular-speed loop gain (1/s).
    VelocityGainW,
    /// `limits.torque`, each wheel's torque saturation (N m).
    TorqueLimit,
    /// `limits.wheel_speed`, each wheel's speed limit (rad/s).
    WheelSpeedLimit,
    /// `limits.motion.v`, the largest `|v|` (m/s).
    SpeedLimit,
    /// `limits.motion.w`, the largest `|w|` (rad/s).
    TurnRateLimit,
    /// `limits.motion.accel`, the largest `|v'|` (m/s^2).
    AccelLimit,
    /// `limits.motion.alpha`, the largest `|w'|` (rad/s^2).
    AngularAccelLimit,
    /// `command_bound.v`, the `|v_c|` beyond which a run fails (m/s).
    CommandBoundV,
    /// `command_bound.w`, the `|w_c|` beyond which a run fails (rad/s).
    CommandBoundW,
    /// `initial_pose` (m, m, rad).
    InitialPose,
    /// `initial_velocity` (m/s, rad/s).
    InitialVelocity,
    /// A controller's parameter, by its spec's name (`g1`).
    ControllerParam(&'static str),
    /// The controller as a whole.
    Controller,
    /// `strategy.min_speed`, the interception heading's smallest speed (m/s, eq. 16).
    MinSpeed,
    /// `strategy.nominal_speed`, its speed of a stationary target (m/s).
    NominalSpeed,
    /// `thresholds.position` (m, docs/CONVENTIONS.md, convention 6).
    PositionThreshold,
    /// `thresholds.heading` (rad).
    HeadingThreshold,
    /// `thresholds.reach_radius` (m).
    ReachRadius,
    /// `latency_ticks`, control ticks between a command and the robot acting on it.
    LatencyTicks,
    /// `encoder_counts`, counts per wheel revolution.
    EncoderCounts,
    /// `target_sensing.position_std` (m).
    TargetPositionStd,
    /// `target_sensing.heading_std` (rad).
    TargetHeadingStd,
    /// `target_sensing.filter_time_constant` (s).
    TargetFilterTimeConstant,
    /// `noise.position`, the measured x's and y's standard deviation (m).
    NoisePosition,
    /// `noise.heading`, the measured theta's standard deviation (rad).
    NoiseHeading,
    /// `estimator`, the state filter's standard deviations and fix period.
    Estimator,
    /// `disturbance.right` and `.left`, constant wheel torques (N m).
    ConstantDisturbance,
    /// `disturbance.std`, the random wheel torques' standard deviation (N m).
    DisturbanceStd,
    /// `standoff[0]`, the distance behind the target along its path (m).
    StandoffBehind,
    /// `standoff[1]`, the offset to the target's left (m).
    StandoffLateral,
    /// A parameter of the reference trajectory.
    Reference(ReferenceField),
}

/// A parameter of a [`super::Reference`] (eq. 27's circle and the others), or one entry of its
/// list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceField {
    /// A circle's, lemniscate's or figure eight's centre, x (m).
    CenterX,
    /// Its centre, y (m).
    CenterY,
    /// A circle's radius (m).
    Radius,
    /// The speed along a circle, line, sinusoid or spline (m/s).
    Speed,
    /// A circle's polar angle at the start (rad).
    StartAngle,
    /// A line's or sinusoid's start, x (m).
    X0,
    /// Its start, y (m).
    Y0,
    /// A line's or sinusoid's direction (rad).
    Heading,
    /// A lemniscate's or figure eight's half-width (m).
    A,
    /// A figure eight's height scale (m).
    B,
    /// The rate of a curve's parameter (rad/s).
    Rate,
    /// The curve's parameter at t = 0 (rad).
    Phase,
    /// A sinusoid's lateral amplitude (m).
    Amplitude,
    /// A sinusoid's period (s).
    Period,
    /// A stationary target's pose (m, m, rad).
    Pose,
    /// A velocity profile's knots `[t, v_d, w_d]`: the list, or knot `i` (from 0).
    Knots(Option<usize>),
    /// The time of knot `i` (s).
    KnotTime(usize),
    /// A velocity profile's start pose (m, m, rad).
    Start,
    /// A spline's waypoints (m): the list, or waypoint `i` (from 0).
    Waypoints(Option<usize>),
}

impl ReferenceField {
    /// The parameter's name in its trajectory's struct (`radius`, `knots`).
    pub const fn name(self) -> &'static str {
        match self {
            Self::CenterX => "center_x",
            Self::CenterY => "center_y",
            Self::Radius => "radius",
            Self::Speed => "speed",
            Self::StartAngle => "start_angle",
            Self::X0 => "x0",
            Self::Y0 => "y0",
            Self::Heading => "heading",
            Self::A => "a",
            Self::B => "b",
            Self::Rate => "rate",
            Self::Phase => "phase",
            Self::Amplitude => "amplitude",
            Self::Period => "period",
            Self::Pose => "pose",
            Self::Knots(_) | Self::KnotTime(_) => "knots",
            Self::Start => "start",
            Self::Waypoints(_) => "waypoints",
        }
    }

    /// The entry of the list it names, from 0.
    pub const fn entry(self) -> Option<usize> {
        match self {
            Self::Knots(i) | Self::Waypoints(i) => i,
            Self::KnotTime(i) => Some(i),
            _ => None,
        }
    }
}

impl fmt::Display for ReferenceField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())?;
        if let Some(i) = self.entry() {
            write!(f, "[{i}]")?;
        }
        if let Self::KnotTime(_) = self {
            f.write_str(".t")?;
        }
        Ok(())
    }
}

impl Field {
    /// The struct path, where it is one word (every field but the robots', the controller's
    /// parameters and the reference's).
    const fn path(self) -> &'static str {
        match self {
            Self::Dt => "dt",
            Self::Horizon => "horizon",
            Self::ControlEvery => "control_every",
            Self::VelocityGainV => "velocity_loop.k_v",
            Self::VelocityGainW => "velocity_loop.k_w",
            Self::TorqueLimit => "limits.torque",
            Self::WheelSpeedLimit => "limits.wheel_speed",
            Self::SpeedLimit => "limits.motion.v",
            Self::TurnRateLimit => "limits.motion.w",
            Self::AccelLimit => "limits.motion.accel",
            Self::AngularAccelLimit => "limits.motion.alpha",
            Self::CommandBoundV => "command_bound.v",
            Self::CommandBoundW => "command_bound.w",
            Self::InitialPose => "initial_pose",
            Self::InitialVelocity => "initial_velocity",
            Self::Controller | Self::ControllerParam(_) => "controller",
            Self::MinSpeed => "strategy.min_speed",
            Self::NominalSpeed => "strategy.nominal_speed",
            Self::PositionThreshold => "thresholds.position",
            Self::HeadingThreshold => "thresholds.heading",
            Self::ReachRadius => "thresholds.reach_radius",
            Self::LatencyTicks => "latency_ticks",
            Self::EncoderCounts => "encoder_counts",
            Self::TargetPositionStd => "target_sensing.position_std",
            Self::TargetHeadingStd => "target_sensing.heading_std",
            Self::TargetFilterTimeConstant => "target_sensing.filter_time_constant",
            Self::NoisePosition => "noise.position",
            Self::NoiseHeading => "noise.heading",
            Self::Estimator => "estimator",
            Self::ConstantDisturbance => "disturbance.right",
            Self::DisturbanceStd => "disturbance.std",
            Self::StandoffBehind => "standoff.behind",
            Self::StandoffLateral => "standoff.lateral",
            Self::Model(_) => "model",
            Self::Plant(_) => "plant",
            Self::Reference(_) => "reference",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.path())?;
        match self {
            Self::Model(r) | Self::Plant(r) => write!(f, ".{}", r.name()),
            Self::ControllerParam(name) => write!(f, ".{name}"),
            Self::Reference(r) => write!(f, ".{r}"),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::string::ToString;

    #[test]
    fn a_field_shows_as_its_struct_path() {
        assert_eq!(Field::Dt.to_string(), "dt");
        assert_eq!(Field::Model(RobotField::PlatformMass).to_string(), "model.platform_mass");
        assert_eq!(Field::ControllerParam("g1").to_string(), "controller.g1");
        assert_eq!(Field::SpeedLimit.to_string(), "limits.motion.v");
        assert_eq!(Field::Reference(ReferenceField::KnotTime(2)).to_string(), "reference.knots[2].t");
        assert_eq!(
            Field::Reference(ReferenceField::Waypoints(Some(1))).to_string(),
            "reference.waypoints[1]"
        );
        assert_eq!(Field::Reference(ReferenceField::Knots(None)).to_string(), "reference.knots");
    }
}
