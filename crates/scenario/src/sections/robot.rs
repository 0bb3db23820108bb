//! `[robot]`: the controller's model of the robot (Table 1), its limits and its start.

use crate::key::{num, opt_num, point, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::closed_loop::Limits;
use waylay_core::spec::Num;
use waylay_core::{paper, Accepted, CommandLimits, Pose, RobotField, RobotParams, Velocity};

/// The key of a parameter of Table 1: its name, unit and range are the core's ([`RobotField`]).
const fn table_1(field: RobotField, default: f64, doc: &'static str) -> Key {
    num(field.name(), field.unit(), default, field.accepted(), doc)
}

const HALF_TRACK: Key =
    table_1(RobotField::HalfTrack, paper::ROBOT.half_track, "half the track width L (Table 1)");
const WHEEL_RADIUS: Key =
    table_1(RobotField::WheelRadius, paper::ROBOT.wheel_radius, "wheel radius R (Table 1)");
const MASS: Key = table_1(RobotField::Mass, paper::ROBOT.mass, "total mass m (Table 1)");
const PLATFORM_MASS: Key = opt_num(
    RobotField::PlatformMass.name(),
    RobotField::PlatformMass.unit(),
    RobotField::PlatformMass.accepted(),
    "mass without wheels and actuators m_c of eq. 8; default: mass",
);
const INERTIA: Key =
    table_1(RobotField::Inertia, paper::ROBOT.inertia, "total moment of inertia I (Table 1)");
const WHEEL_INERTIA: Key =
    table_1(RobotField::WheelInertia, 0.0, "moment of inertia of each wheel I_w of eq. 8 (the paper: 0)");
const COM_OFFSET: Key = table_1(
    RobotField::ComOffset,
    0.0,
    "distance d of the centre of mass ahead of the axle, eq. 8 (the paper: 0)",
);
pub(crate) const TORQUE_LIMIT: Key = opt_num(
    "torque_limit",
    "N m",
    Accepted::Magnitude,
    "saturation of each wheel's torque; none unless given",
);
pub(crate) const WHEEL_SPEED_LIMIT: Key = opt_num(
    "wheel_speed_limit",
    "rad/s",
    Accepted::Magnitude,
    "limit of each wheel's speed; none unless given",
);
pub(crate) const LINEAR_SPEED_LIMIT: Key = opt_num(
    "linear_speed_limit",
    "m/s",
    Accepted::Magnitude,
    "largest |v| the robot drives at, whatever it is commanded; none unless given",
);
pub(crate) const ANGULAR_SPEED_LIMIT: Key = opt_num(
    "angular_speed_limit",
    "rad/s",
    Accepted::Magnitude,
    "largest |w| the robot turns at; none unless given",
);
pub(crate) const LINEAR_ACCEL_LIMIT: Key = opt_num(
    "linear_accel_limit",
    "m/s^2",
    Accepted::Magnitude,
    "largest |v'| the robot accelerates at; none unless given",
);
pub(crate) const ANGULAR_ACCEL_LIMIT: Key =
    opt_num("angular_accel_limit", "rad/s^2", Accepted::Magnitude, "largest |w'|; none unless given");
pub(crate) const INITIAL_POSE: Key = point(
    "initial_pose",
    "m, m, rad",
    &paper::INITIAL_POSE,
    Accepted::SignedMagnitude,
    "start [x, y, theta] (the paper: 6 m, 2 m, pi)",
);
pub(crate) const INITIAL_VELOCITY: Key = point(
    "initial_velocity",
    "m/s, rad/s",
    &[0.0, 0.0],
    Accepted::SignedMagnitude,
    "start body velocity [v, w] (the paper: at rest)",
);

/// The keys of `[robot]`.
pub const KEYS: &[Key] = &[
    HALF_TRACK,
    WHEEL_RADIUS,
    MASS,
    PLATFORM_MASS,
    INERTIA,
    WHEEL_INERTIA,
    COM_OFFSET,
    TORQUE_LIMIT,
    WHEEL_SPEED_LIMIT,
    LINEAR_SPEED_LIMIT,
    ANGULAR_SPEED_LIMIT,
    LINEAR_ACCEL_LIMIT,
    ANGULAR_ACCEL_LIMIT,
    INITIAL_POSE,
    INITIAL_VELOCITY,
];

/// The key of each parameter of Table 1.
pub(crate) fn key_of(r: RobotField) -> &'static Key {
    match r {
        RobotField::HalfTrack => &HALF_TRACK,
        RobotField::WheelRadius => &WHEEL_RADIUS,
        RobotField::Mass => &MASS,
        RobotField::PlatformMass => &PLATFORM_MASS,
        RobotField::Inertia => &INERTIA,
        RobotField::WheelInertia => &WHEEL_INERTIA,
        RobotField::ComOffset => &COM_OFFSET,
    }
}

/// What `[robot]` says.
pub(crate) struct Robot {
    pub(crate) model: RobotParams<f64>,
    pub(crate) limits: Limits<f64>,
    pub(crate) initial_pose: Pose<f64>,
    pub(crate) initial_velocity: Velocity<f64>,
}

pub(crate) fn read(t: &Table<'_>) -> Result<Robot, InputError> {
    let mass = t.num(&MASS)?;
    let model = RobotParams {
        half_track: t.num(&HALF_TRACK)?,
        wheel_radius: t.num(&WHEEL_RADIUS)?,
        mass,
        platform_mass: t.opt_num(&PLATFORM_MASS)?.unwrap_or(mass),
        inertia: t.num(&INERTIA)?,
        wheel_inertia: t.num(&WHEEL_INERTIA)?,
        com_offset: t.num(&COM_OFFSET)?,
    };
    // Each key's own range is read above; what binds two keys is the core's bound, once: the
    // platform no heavier than the whole.
    if let Err(field) = model.check() {
        let why =
            format!("{} is not accepted: expected at most mass ({} kg)", Num(field.of(&model)), Num(mass));
        return Err(t.fail(key_of(field).name, why));
    }
    let motion = CommandLimits {
        v: t.opt_num(&LINEAR_SPEED_LIMIT)?,
        w: t.opt_num(&ANGULAR_SPEED_LIMIT)?,
        accel: t.opt_num(&LINEAR_ACCEL_LIMIT)?,
        alpha: t.opt_num(&ANGULAR_ACCEL_LIMIT)?,
    };
    let limits =
        Limits { torque: t.opt_num(&TORQUE_LIMIT)?, wheel_speed: t.opt_num(&WHEEL_SPEED_LIMIT)?, motion };
    let [x, y, theta] = t.point(&INITIAL_POSE)?;
    let [v, w] = t.point(&INITIAL_VELOCITY)?;
    t.finish(KEYS)?;
    Ok(Robot { model, limits, initial_pose: Pose::new(x, y, theta), initial_velocity: Velocity::new(v, w) })
}
