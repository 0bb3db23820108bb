//! `[plant]`: which plant the controller drives (eq. 8 or the ideal kinematics), its velocity
//! loop, its mismatch with the model, the measurement noise and the disturbance.

use crate::key::{choice, int, num, opt_int, opt_num, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::closed_loop::{PlantKind, MAX_LATENCY_TICKS};
use waylay_core::sim::{Disturbance, Noise, TargetSensing};
use waylay_core::spec::Num;
use waylay_core::{Accepted, RobotField, RobotParams, VelocityLoop};

const SEED_MAX: i64 = i64::MAX;
const MODEL: Key = choice(
    "model",
    &PlantKind::NAMES,
    PlantKind::Dynamic.name(),
    "\"dynamic\": eq. 8 driven by torques; \"kinematic\": v = v_c, w = w_c; \"servo\": wheels that follow a cmd_vel through a lag",
);
const SERVO_TIME_CONSTANT: Key = num(
    "servo_time_constant",
    "s",
    0.05,
    Accepted::Magnitude,
    "time constant of each wheel's velocity servo, a first-order lag (model = \"servo\"; measure it from a step response)",
);
pub(crate) const LATENCY_TICKS: Key = int(
    "latency_ticks",
    0,
    0,
    MAX_LATENCY_TICKS as i64,
    "control ticks between a command and the robot acting on it",
);
pub(crate) const ENCODER_COUNTS: Key = opt_int(
    "encoder_counts",
    1,
    1_000_000_000,
    "counts per wheel revolution of the encoders the measured velocity comes from; exact unless given",
);
const TARGET_VELOCITY: Key = choice(
    "target_velocity",
    &["true", "estimated"],
    "true",
    "the target's speed and turn rate: known, or estimated from fixes of its pose",
);
pub(crate) const TARGET_NOISE_POSITION_STD: Key = num(
    "target_noise_position_std",
    "m",
    0.0,
    Accepted::MagnitudeOrZero,
    "standard deviation of the target's measured x and y (target_velocity = \"estimated\")",
);
pub(crate) const TARGET_NOISE_HEADING_STD: Key = num(
    "target_noise_heading_std",
    "rad",
    0.0,
    Accepted::MagnitudeOrZero,
    "standard deviation of the target's measured heading (target_velocity = \"estimated\")",
);
pub(crate) const TARGET_FILTER_TIME_CONSTANT: Key = num(
    "target_filter_time_constant",
    "s",
    0.5,
    Accepted::Magnitude,
    "low-pass time constant of the target's estimated velocity (target_velocity = \"estimated\")",
);
const VELOCITY_GAIN: Key = num(
    "velocity_gain",
    "1/s",
    VelocityLoop::<f64>::DEFAULT_GAIN,
    Accepted::Magnitude,
    "K of both velocity loops v' = K (v_c - v) (dynamic plant)",
);
pub(crate) const VELOCITY_GAIN_V: Key = opt_num(
    "velocity_gain_v",
    "1/s",
    Accepted::Magnitude,
    "K_v of the linear-speed loop; default: velocity_gain",
);
pub(crate) const VELOCITY_GAIN_W: Key = opt_num(
    "velocity_gain_w",
    "1/s",
    Accepted::Magnitude,
    "K_w of the angular-speed loop; default: velocity_gain",
);
const MASS_SCALE: Key =
    num("mass_scale", "", 1.0, Accepted::Magnitude, "plant mass (and platform mass) over the model's");
const INERTIA_SCALE: Key =
    num("inertia_scale", "", 1.0, Accepted::Magnitude, "plant inertia over the model's");
const WHEEL_RADIUS_SCALE: Key =
    num("wheel_radius_scale", "", 1.0, Accepted::Magnitude, "plant wheel radius over the model's");
pub(crate) const NOISE_POSITION_STD: Key = num(
    "noise_position_std",
    "m",
    0.0,
    Accepted::MagnitudeOrZero,
    "standard deviation of the measured x and y",
);
pub(crate) const NOISE_HEADING_STD: Key = num(
    "noise_heading_std",
    "rad",
    0.0,
    Accepted::MagnitudeOrZero,
    "standard deviation of the measured theta",
);
const NOISE_SEED: Key = int("noise_seed", 1, 0, SEED_MAX, "seed of the noise (with noise only)");
const DISTURBANCE: Key =
    choice("disturbance", &["none", "constant", "random"], "none", "disturbance torque on the wheels");
pub(crate) const DISTURBANCE_RIGHT: Key = num(
    "disturbance_right",
    "N m",
    0.0,
    Accepted::SignedMagnitude,
    "constant torque on the right wheel (disturbance = \"constant\")",
);
const DISTURBANCE_LEFT: Key = num(
    "disturbance_left",
    "N m",
    0.0,
    Accepted::SignedMagnitude,
    "constant torque on the left wheel (disturbance = \"constant\")",
);
pub(crate) const DISTURBANCE_STD: Key = num(
    "disturbance_std",
    "N m",
    0.0,
    Accepted::MagnitudeOrZero,
    "standard deviation of the random torques, held over each tick (disturbance = \"random\")",
);
const DISTURBANCE_SEED: Key =
    int("disturbance_seed", 1, 0, SEED_MAX, "seed of the random torques (disturbance = \"random\")");

/// The key scaling the plant's `r` against the model's, for the parameters a plant scales.
pub(crate) fn scale_key(r: RobotField) -> Option<&'static Key> {
    match r {
        RobotField::Mass | RobotField::PlatformMass => Some(&MASS_SCALE),
        RobotField::Inertia => Some(&INERTIA_SCALE),
        RobotField::WheelRadius => Some(&WHEEL_RADIUS_SCALE),
        RobotField::HalfTrack | RobotField::WheelInertia | RobotField::ComOffset => None,
    }
}

/// Why a servo's mass and inertia have no effect: its own loop holds the wheels' speeds
/// whatever the load, so a heavier robot shows as a slower servo, not through its mass.
pub(crate) const SERVO_LOAD: &str =
    "with plant.model = \"servo\" (its wheels follow their speeds whatever the load: vary its time constant)";

/// The keys of `[plant]`.
pub const KEYS: &[Key] = &[
    MODEL,
    VELOCITY_GAIN,
    VELOCITY_GAIN_V,
    VELOCITY_GAIN_W,
    SERVO_TIME_CONSTANT,
    LATENCY_TICKS,
    ENCODER_COUNTS,
    TARGET_VELOCITY,
    TARGET_NOISE_POSITION_STD,
    TARGET_NOISE_HEADING_STD,
    TARGET_FILTER_TIME_CONSTANT,
    MASS_SCALE,
    INERTIA_SCALE,
    WHEEL_RADIUS_SCALE,
    NOISE_POSITION_STD,
    NOISE_HEADING_STD,
    NOISE_SEED,
    DISTURBANCE,
    DISTURBANCE_RIGHT,
    DISTURBANCE_LEFT,
    DISTURBANCE_STD,
    DISTURBANCE_SEED,
];

/// What `[plant]` says.
pub(crate) struct Plant {
    pub(crate) kind: PlantKind,
    pub(crate) params: RobotParams<f64>,
    pub(crate) velocity_loop: VelocityLoop<f64>,
    pub(crate) noise: Option<Noise<f64>>,
    pub(crate) disturbance: Disturbance<f64>,
    pub(crate) latency_ticks: u32,
    pub(crate) encoder_counts: Option<u32>,
    pub(crate) target_sensing: Option<TargetSensing<f64>>,
}

pub(crate) fn read(t: &Table<'_>, model: &RobotParams<f64>, dt: f64) -> Result<Plant, InputError> {
    let kind = PlantKind::from_name(t.choice(&MODEL)?).unwrap_or_default();
    let velocity_loop = read_velocity_loop(t, kind, dt)?;
    if kind == PlantKind::Servo {
        for k in [&MASS_SCALE, &INERTIA_SCALE] {
            t.forbid(k, SERVO_LOAD)?;
        }
    }
    let (ms, is, rs) = (t.num(&MASS_SCALE)?, t.num(&INERTIA_SCALE)?, t.num(&WHEEL_RADIUS_SCALE)?);
    let params = RobotParams {
        mass: model.mass * ms,
        platform_mass: model.platform_mass * ms,
        inertia: model.inertia * is,
        wheel_radius: model.wheel_radius * rs,
        ..*model
    };
    // A scale within its own range can still take the plant's parameter beyond its magnitude.
    if let Some((field, key)) = params.check().err().and_then(|f| Some((f, scale_key(f)?))) {
        let why = format!(
            "{} is not accepted: it makes the plant's {name} {} {}, and {name} must be {}",
            Num(t.num(key)?),
            Num(field.of(&params)),
            field.unit(),
            field.describe(),
            name = field.name(),
        );
        return Err(t.fail(key.name, why));
    }
    let (position, heading) = (t.num(&NOISE_POSITION_STD)?, t.num(&NOISE_HEADING_STD)?);
    let noise = if position > 0.0 || heading > 0.0 {
        Some(Noise { position, heading, seed: t.uint(&NOISE_SEED)? })
    } else {
        t.forbid(&NOISE_SEED, "without noise (noise_position_std = noise_heading_std = 0)")?;
        None
    };
    let disturbance = read_disturbance(t)?;
    if !kind.has_torques() && disturbance != Disturbance::None {
        t.forbid(&DISTURBANCE, &format!("with model = \"{}\" (no torques to disturb)", kind.name()))?;
    }
    let latency_ticks = u32::try_from(t.int(&LATENCY_TICKS)?).map_err(|_| t.fail_here("latency_ticks"))?;
    let encoder_counts = t.opt_int(&ENCODER_COUNTS)?.map(|n| u32::try_from(n).unwrap_or(u32::MAX));
    let target_sensing = read_target_sensing(t)?;
    t.finish(KEYS)?;
    Ok(Plant {
        kind,
        params,
        velocity_loop,
        noise,
        disturbance,
        latency_ticks,
        encoder_counts,
        target_sensing,
    })
}

/// The dynamic plant's velocity loop, or a servo's lag (`K = 1 / tau`), each resolved by the
/// step `dt` (s) as the core bounds it ([`VelocityLoop::resolves`]).
fn read_velocity_loop(t: &Table<'_>, kind: PlantKind, dt: f64) -> Result<VelocityLoop<f64>, InputError> {
    let gains = [&VELOCITY_GAIN, &VELOCITY_GAIN_V, &VELOCITY_GAIN_W];
    if kind != PlantKind::Servo {
        t.forbid(&SERVO_TIME_CONSTANT, &format!("with model = \"{}\" (for model = \"servo\")", kind.name()))?;
    }
    match kind {
        PlantKind::Kinematic => {
            for k in gains {
                t.forbid(k, "with model = \"kinematic\" (no velocity loop)")?;
            }
            Ok(VelocityLoop::default())
        }
        PlantKind::Servo => {
            for k in gains {
                t.forbid(k, "with model = \"servo\" (its loop is servo_time_constant)")?;
            }
            let tau = t.num(&SERVO_TIME_CONSTANT)?;
            if !VelocityLoop::resolves(1.0 / tau, dt) {
                let why = format!("{} is not accepted: expected at least simulation.dt = {} s, so that the step resolves the servo's lag", Num(tau), Num(dt));
                return Err(t.fail(SERVO_TIME_CONSTANT.name, why));
            }
            Ok(VelocityLoop { k_v: 1.0 / tau, k_w: 1.0 / tau })
        }
        PlantKind::Dynamic => {
            let k = t.num(&VELOCITY_GAIN)?;
            let pair = [
                (&VELOCITY_GAIN_V, t.opt_num(&VELOCITY_GAIN_V)?.unwrap_or(k)),
                (&VELOCITY_GAIN_W, t.opt_num(&VELOCITY_GAIN_W)?.unwrap_or(k)),
            ];
            for (key, gain) in pair {
                if !VelocityLoop::resolves(gain, dt) {
                    let named = if t.has(key.name) { key.name } else { VELOCITY_GAIN.name };
                    let why = format!(
                        "{} is not accepted: the velocity loop runs at every step of simulation.dt = {} s, and K dt = {} > 1 overshoots at every step (expected K <= {} 1/s, or a smaller dt)",
                        Num(gain), Num(dt), Num(gain * dt), Num(1.0 / dt)
                    );
                    return Err(t.fail(named, why));
                }
            }
            let [(_, k_v), (_, k_w)] = pair;
            Ok(VelocityLoop { k_v, k_w })
        }
    }
}

/// How the robot sees the target: exactly, or noisy fixes with an estimated velocity.
fn read_target_sensing(t: &Table<'_>) -> Result<Option<TargetSensing<f64>>, InputError> {
    if t.choice(&TARGET_VELOCITY)? == "true" {
        for k in [&TARGET_NOISE_POSITION_STD, &TARGET_NOISE_HEADING_STD, &TARGET_FILTER_TIME_CONSTANT] {
            t.forbid(k, "with target_velocity = \"true\" (a target seen exactly)")?;
        }
        return Ok(None);
    }
    Ok(Some(TargetSensing {
        position_std: t.num(&TARGET_NOISE_POSITION_STD)?,
        heading_std: t.num(&TARGET_NOISE_HEADING_STD)?,
        filter_time_constant: t.num(&TARGET_FILTER_TIME_CONSTANT)?,
    }))
}

fn read_disturbance(t: &Table<'_>) -> Result<Disturbance<f64>, InputError> {
    let kind = t.choice(&DISTURBANCE)?;
    if kind != "constant" {
        for k in [&DISTURBANCE_RIGHT, &DISTURBANCE_LEFT] {
            t.forbid(k, &format!("with disturbance = \"{kind}\""))?;
        }
    }
    if kind != "random" {
        for k in [&DISTURBANCE_STD, &DISTURBANCE_SEED] {
            t.forbid(k, &format!("with disturbance = \"{kind}\""))?;
        }
    }
    Ok(match kind {
        "constant" => {
            Disturbance::Constant { right: t.num(&DISTURBANCE_RIGHT)?, left: t.num(&DISTURBANCE_LEFT)? }
        }
        "random" => Disturbance::Random { std: t.num(&DISTURBANCE_STD)?, seed: t.uint(&DISTURBANCE_SEED)? },
        _ => Disturbance::None,
    })
}
