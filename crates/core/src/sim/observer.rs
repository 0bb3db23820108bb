//! Observation of each step without allocation, and the trace recorder.

use crate::{DesiredHeading, Pose, PostureError, Real, TargetState, Torques, Velocity, WheelSpeeds};
use std::vec::Vec;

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

/// Records every `decimation`-th step (and always the last one), as time series.
///
/// ```
/// use waylay_core::sim::{Scenario, Simulation, Trace};
/// let mut s = Scenario::<f64>::paper();
/// s.horizon = 1.0;
/// let mut trace = Trace::new(10);
/// Simulation::new(s).unwrap().run(&mut trace).unwrap();
/// assert_eq!(trace.records.len(), 101); // 1000 steps / 10, plus t = 0
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace<T> {
    /// Keep every this many steps (>= 1).
    pub decimation: usize,
    /// The recorded steps.
    pub records: Vec<StepRecord<T>>,
    pending: Option<StepRecord<T>>,
}

impl<T: Real> Trace<T> {
    /// A recorder keeping every `decimation`-th step (0 counts as 1).
    pub fn new(decimation: usize) -> Self {
        Self { decimation: decimation.max(1), records: Vec::new(), pending: None }
    }

    /// Flushes the last step if decimation skipped it (the simulator calls this at the end).
    pub fn finish(&mut self) {
        if let Some(last) = self.pending.take() {
            self.records.push(last);
        }
    }
}

impl<T: Real> Observer<T> for Trace<T> {
    fn observe(&mut self, record: &StepRecord<T>) {
        if record.step % self.decimation == 0 {
            self.records.push(*record);
            self.pending = None;
        } else {
            self.pending = Some(*record);
        }
    }
}
