//! `[plant]`: which plant the controller drives (eq. 8 or the ideal kinematics), its velocity
//! loop, its mismatch with the model, the measurement noise and the disturbance.

use crate::key::{choice, int, num, opt_num, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::closed_loop::PlantKind;
use waylay_core::sim::{Disturbance, Noise};
use waylay_core::{Accepted, RobotParams, VelocityLoop};

const SEED_MAX: i64 = i64::MAX;
const MODEL: Key = choice(
    "model",
    &PlantKind::NAMES,
    PlantKind::Dynamic.name(),
    "\"dynamic\": eq. 8 driven by torques; \"kinematic\": v = v_c, w = w_c",
);
const VELOCITY_GAIN: Key = num(
    "velocity_gain",
    "1/s",
    VelocityLoop::<f64>::DEFAULT_GAIN,
    Accepted::Positive,
    "K of both velocity loops v' = K (v_c - v) (dynamic plant)",
);
const VELOCITY_GAIN_V: Key = opt_num(
    "velocity_gain_v",
    "1/s",
    Accepted::Positive,
    "K_v of the linear-speed loop; default: velocity_gain",
);
const VELOCITY_GAIN_W: Key = opt_num(
    "velocity_gain_w",
    "1/s",
    Accepted::Positive,
    "K_w of the angular-speed loop; default: velocity_gain",
);
const MASS_SCALE: Key =
    num("mass_scale", "", 1.0, Accepted::Positive, "plant mass (and platform mass) over the model's");
const INERTIA_SCALE: Key =
    num("inertia_scale", "", 1.0, Accepted::Positive, "plant inertia over the model's");
const WHEEL_RADIUS_SCALE: Key =
    num("wheel_radius_scale", "", 1.0, Accepted::Positive, "plant wheel radius over the model's");
const NOISE_POSITION_STD: Key =
    num("noise_position_std", "m", 0.0, Accepted::NonNegative, "standard deviation of the measured x and y");
const NOISE_HEADING_STD: Key =
    num("noise_heading_std", "rad", 0.0, Accepted::NonNegative, "standard deviation of the measured theta");
const NOISE_SEED: Key = int("noise_seed", 1, 0, SEED_MAX, "seed of the noise (with noise only)");
const DISTURBANCE: Key =
    choice("disturbance", &["none", "constant", "random"], "none", "disturbance torque on the wheels");
const DISTURBANCE_RIGHT: Key = num(
    "disturbance_right",
    "N m",
    0.0,
    Accepted::Finite,
    "constant torque on the right wheel (disturbance = \"constant\")",
);
const DISTURBANCE_LEFT: Key = num(
    "disturbance_left",
    "N m",
    0.0,
    Accepted::Finite,
    "constant torque on the left wheel (disturbance = \"constant\")",
);
const DISTURBANCE_STD: Key = num(
    "disturbance_std",
    "N m",
    0.0,
    Accepted::NonNegative,
    "standard deviation of the random torques, held over each tick (disturbance = \"random\")",
);
const DISTURBANCE_SEED: Key =
    int("disturbance_seed", 1, 0, SEED_MAX, "seed of the random torques (disturbance = \"random\")");

/// The keys of `[plant]`.
pub const KEYS: &[Key] = &[
    MODEL,
    VELOCITY_GAIN,
    VELOCITY_GAIN_V,
    VELOCITY_GAIN_W,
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
}

pub(crate) fn read(t: &Table<'_>, model: &RobotParams<f64>) -> Result<Plant, InputError> {
    let kind = PlantKind::from_name(t.choice(&MODEL)?).unwrap_or_default();
    let velocity_loop = if kind == PlantKind::Kinematic {
        for k in [&VELOCITY_GAIN, &VELOCITY_GAIN_V, &VELOCITY_GAIN_W] {
            t.forbid(k, "with model = \"kinematic\" (no velocity loop)")?;
        }
        VelocityLoop::default()
    } else {
        let k = t.num(&VELOCITY_GAIN)?;
        VelocityLoop {
            k_v: t.opt_num(&VELOCITY_GAIN_V)?.unwrap_or(k),
            k_w: t.opt_num(&VELOCITY_GAIN_W)?.unwrap_or(k),
        }
    };
    let (ms, is, rs) = (t.num(&MASS_SCALE)?, t.num(&INERTIA_SCALE)?, t.num(&WHEEL_RADIUS_SCALE)?);
    let params = RobotParams {
        mass: model.mass * ms,
        platform_mass: model.platform_mass * ms,
        inertia: model.inertia * is,
        wheel_radius: model.wheel_radius * rs,
        ..*model
    };
    let (position, heading) = (t.num(&NOISE_POSITION_STD)?, t.num(&NOISE_HEADING_STD)?);
    let noise = if position > 0.0 || heading > 0.0 {
        Some(Noise { position, heading, seed: t.uint(&NOISE_SEED)? })
    } else {
        t.forbid(&NOISE_SEED, "without noise (noise_position_std = noise_heading_std = 0)")?;
        None
    };
    let disturbance = read_disturbance(t)?;
    t.finish(KEYS)?;
    Ok(Plant { kind, params, velocity_loop, noise, disturbance })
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
