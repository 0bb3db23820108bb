//! What an observer sees at each sample of a closed-loop run, without allocation.

use crate::{DesiredHeading, Pose, PostureError, TargetState, Torques, Velocity, WheelSpeeds};

/// What the simulator shows an observer at each sample time `t_k = k dt`: the true state at
/// `t_k` and the control held over `[t_k, t_k+1)` (at the horizon, the last one held).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepRecord<T> {
    /// Step index `k`.
    pub step: usize,
    /// Time `t_k` (s).
    pub time: T,
    /// True pose of the robot.
    pub pose: Pose<T>,
    /// True body velocity.
    pub velocity: Velocity<T>,
    /// The reference robot.
    pub target: TargetState<T>,
    /// Tracking error: against the reference robot's pose (`theta_e = theta_r - theta`).
    pub tracking_error: PostureError<T>,
    /// Control error: with the strategy's own `theta_d` (on the true pose).
    pub control_error: PostureError<T>,
    /// The desired heading of the latest control tick (on the measured pose).
    pub heading: DesiredHeading<T>,
    /// The held command `(v_c, w_c)` after the wheel-speed limit.
    pub command: Velocity<T>,
    /// The torques the plant receives (dynamic controller plus disturbance) (N m).
    pub torques: Torques<T>,
    /// Wheel speeds (rad/s).
    pub wheels: WheelSpeeds<T>,
    /// Whether a control tick happened at this step.
    pub control_tick: bool,
}

/// Sees every step of a run. `()` ignores them; closures `FnMut(&StepRecord<T>)` work too.
pub trait Observer<T> {
    /// Called once per sample time, in order.
    fn observe(&mut self, record: &StepRecord<T>);
}

impl<T> Observer<T> for () {
    #[inline]
    fn observe(&mut self, _: &StepRecord<T>) {}
}

impl<T, F: FnMut(&StepRecord<T>)> Observer<T> for F {
    #[inline]
    fn observe(&mut self, record: &StepRecord<T>) {
        self(record)
    }
}
