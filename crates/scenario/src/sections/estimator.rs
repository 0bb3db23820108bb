//! `[estimator]`: a state filter between the sensors and the controller (`kind = "ekf"`): the
//! commanded torques predict, the wheel encoders correct every control tick, pose fixes (the
//! measured pose, with `[plant]`'s noise) every `fix_every` ticks; the controller and the heading
//! see the estimated pose and velocity.

use crate::key::{choice, int, num, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::sim::Estimator;
use waylay_core::Accepted;

const KIND: Key = choice(
    "kind",
    &["none", "ekf"],
    "none",
    "\"none\": the controller sees each measured pose and the true velocity; \"ekf\": the pose and velocity an EKF estimates",
);
const WHEEL_SPEED_STD: Key = num(
    "wheel_speed_std",
    "rad/s",
    0.05,
    Accepted::MagnitudeOrZero,
    "standard deviation of each measured wheel speed (the encoders' noise, as the filter assumes it)",
);
const TORQUE_STD: Key = num(
    "torque_std",
    "N m",
    0.05,
    // Beyond a million N m its variance, over R^2 M^2, leaves f64 behind.
    Accepted::MagnitudeOrZero,
    "standard deviation of each wheel's torque against the commanded one whatever the torque, as the filter assumes it (a disturbance)",
);
const TORQUE_FRACTION: Key = num(
    "torque_fraction",
    "",
    0.3,
    Accepted::Between(0.0, 10.0),
    "standard deviation of each wheel's torque against the commanded one as a fraction of it, as the filter assumes it (a wrong mass or inertia)",
);
const RADIUS_SCALE_STD: Key = num(
    "radius_scale_std",
    "",
    0.02,
    Accepted::Between(0.0, 0.5),
    "standard deviation of the initial estimate of the plant's wheel radius over the model's (1 at the start; the filter learns it from the fixes)",
);
const FIX_EVERY: Key = int("fix_every", 50, 1, 1_000_000, "control ticks between pose fixes");
const INITIAL_POSITION_STD: Key = num(
    "initial_position_std",
    "m",
    0.01,
    Accepted::MagnitudeOrZero,
    "standard deviation of the initial estimate's x and y",
);
const INITIAL_HEADING_STD: Key = num(
    "initial_heading_std",
    "rad",
    0.01,
    Accepted::MagnitudeOrZero,
    "standard deviation of the initial estimate's heading",
);

/// The keys of `[estimator]`.
pub const KEYS: &[Key] = &[
    KIND,
    WHEEL_SPEED_STD,
    TORQUE_STD,
    TORQUE_FRACTION,
    RADIUS_SCALE_STD,
    FIX_EVERY,
    INITIAL_POSITION_STD,
    INITIAL_HEADING_STD,
];

pub(crate) fn read(t: &Table<'_>) -> Result<Option<Estimator<f64>>, InputError> {
    if t.choice(&KIND)? == "none" {
        for k in &KEYS[1..] {
            t.forbid(k, "with kind = \"none\"")?;
        }
        t.finish(KEYS)?;
        return Ok(None);
    }
    let e = Estimator {
        wheel_speed_std: t.num(&WHEEL_SPEED_STD)?,
        torque_std: t.num(&TORQUE_STD)?,
        torque_fraction: t.num(&TORQUE_FRACTION)?,
        radius_scale_std: t.num(&RADIUS_SCALE_STD)?,
        fix_every: u32::try_from(t.int(&FIX_EVERY)?).map_err(|_| t.fail_here("fix_every"))?,
        initial_std: [t.num(&INITIAL_POSITION_STD)?, t.num(&INITIAL_HEADING_STD)?],
    };
    t.finish(KEYS)?;
    Ok(Some(e))
}
