//! The plain settings of a closed-loop run.

use crate::{CommandLimits, Real};

/// Which plant the simulator integrates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PlantKind {
    /// The dynamic model of eq. 8 driven by the dynamic controller's torques.
    #[default]
    Dynamic,
    /// The ideal kinematic plant: `v = v_c`, `w = w_c` (after the wheel-speed limit).
    Kinematic,
    /// A velocity servo on each wheel (a Dynamixel in velocity mode, a motor driver's speed
    /// loop): the wheels follow the commanded `(v_c, w_c)` of a `cmd_vel` through a first-order
    /// lag ([`super::servo_step`]); no torques are known.
    Servo,
}

impl PlantKind {
    /// Every kind.
    pub const ALL: [PlantKind; 3] = [Self::Dynamic, Self::Kinematic, Self::Servo];
    /// Their names, in the order of [`PlantKind::ALL`].
    pub const NAMES: [&'static str; 3] = [Self::Dynamic.name(), Self::Kinematic.name(), Self::Servo.name()];

    /// The name in scenario files (`plant.model`), summaries and reports.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Dynamic => "dynamic",
            Self::Kinematic => "kinematic",
            Self::Servo => "servo",
        }
    }

    /// Whether the plant reports wheel torques: the dynamic plant's, and the ones eq. 8 needs
    /// for the kinematic plant's jumps (the reproduction compares them); a servo has none.
    pub const fn has_torques(self) -> bool {
        !matches!(self, Self::Servo)
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// The robot's limits (`None`: none). The wheel-speed and motion limits act on what the plant
/// does, at every integration step: on the command the robot's driver takes and on the state
/// the robot reaches ([`super::limit_velocity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits<T> {
    /// Largest wheel torque magnitude (N m).
    pub torque: Option<T>,
    /// Largest wheel speed magnitude (rad/s).
    pub wheel_speed: Option<T>,
    /// Largest `|v|` (m/s), `|w|` (rad/s), `|v'|` (m/s^2) and `|w'|` (rad/s^2) of the robot.
    pub motion: CommandLimits<T>,
}

impl<T> Limits<T> {
    /// Whether the robot's speeds or accelerations are bounded at all (the paper's robot's are
    /// not): without such bounds [`super::hold_state`] takes every step as it is.
    pub fn bound_motion(&self) -> bool {
        let m = &self.motion;
        self.wheel_speed.is_some() || [&m.v, &m.w, &m.accel, &m.alpha].iter().any(|l| l.is_some())
    }
}

/// A bound on the commands: a run whose `abs(v_c)` or `abs(w_c)` exceeds it stops with
/// [`super::SimError::CommandBound`] (the tuner counts it as failed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CommandBound<T> {
    /// Largest `abs(v_c)` (m/s), in `[1e-6, 1e6]`; `T::MAX` for none.
    pub v: T,
    /// Largest `abs(w_c)` (rad/s), in `[1e-6, 1e6]`; `T::MAX` for none.
    pub w: T,
}

/// Thresholds of the convergence and reach metrics (docs/CONVENTIONS.md, convention 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds<T> {
    /// `abs(x_e), abs(y_e) <=` this (m). Default 0.05.
    pub position: T,
    /// `abs(theta_e) <=` this (rad). Default 0.05.
    pub heading: T,
    /// The target counts as reached once the distance is at most this (m). Default 0.05.
    pub reach_radius: T,
}

impl<T> Thresholds<T> {
    /// The default thresholds: 0.05 m, 0.05 rad and a reach radius of 0.05 m
    /// (docs/CONVENTIONS.md, convention 6).
    pub const DEFAULT: Thresholds<f64> = Thresholds { position: 0.05, heading: 0.05, reach_radius: 0.05 };
}

impl<T: Real> Default for Thresholds<T> {
    fn default() -> Self {
        let d = Self::DEFAULT;
        Self {
            position: T::lit(d.position),
            heading: T::lit(d.heading),
            reach_radius: T::lit(d.reach_radius),
        }
    }
}
