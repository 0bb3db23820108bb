//! One control tick of the whole chain of Fig. 1b: desired heading, posture error, kinematic
//! controller and dynamic controller. This is the function a firmware calls from its timer
//! interrupt, and the one the simulator calls at every control tick.

use crate::{
    ControlInput, ControlOutput, Controller, DesiredHeading, DynamicController, HeadingInput,
    HeadingStrategy, KinematicController, Lookahead, Pose, PostureError, RateSource, Real, TargetState,
    TorqueCommand, Velocity,
};

/// Everything one tick computed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tick<T> {
    /// The desired heading and the interception prediction.
    pub heading: DesiredHeading<T>,
    /// The posture error with the strategy's own heading (the control error).
    pub error: PostureError<T>,
    /// The kinematic controller's output.
    pub control: ControlOutput<T>,
    /// The dynamic controller's torques (also computed for an ideal kinematic plant, which
    /// ignores them).
    pub torque: TorqueCommand<T>,
}

/// The control chain: heading strategy, kinematic controller, dynamic controller.
///
/// ```
/// use waylay_core::{Controller, DynamicController, HeadingStrategy, Pose, RobotParams,
///     TargetState, Tracker, Velocity};
/// let mut tracker = Tracker::new(
///     HeadingStrategy::<f32>::intercept(),
///     Controller::sliding_mode(),
///     DynamicController::new(RobotParams::paper()),
/// );
/// let target = TargetState::new(Pose::new(4.0, 0.0, core::f32::consts::FRAC_PI_2), 4.0, 1.0);
/// let tick = tracker.tick(&Pose::new(6.0, 2.0, core::f32::consts::PI), Velocity::default(), &target, 0.001);
/// assert!(tick.torque.torques.is_finite());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracker<T> {
    /// The desired-heading strategy.
    pub strategy: HeadingStrategy<T>,
    /// The kinematic controller.
    pub controller: Controller<T>,
    /// The dynamic (torque) controller.
    pub dynamic: DynamicController<T>,
    /// Which rate the controller is fed as `w_d`.
    pub rate_source: RateSource,
}

impl<T: Real> Tracker<T> {
    /// A chain fed the reference's `w_d`, as the paper.
    pub fn new(
        strategy: HeadingStrategy<T>,
        controller: Controller<T>,
        dynamic: DynamicController<T>,
    ) -> Self {
        Self { strategy, controller, dynamic, rate_source: RateSource::Reference }
    }

    /// One control tick from the measured pose `robot` and body velocity `velocity` and the
    /// reference `target`; `dt` (s) is the control period over which the result is held.
    #[inline]
    pub fn tick(
        &mut self,
        robot: &Pose<T>,
        velocity: Velocity<T>,
        target: &TargetState<T>,
        dt: T,
    ) -> Tick<T> {
        self.tick_ahead(robot, velocity, target, None, dt)
    }

    /// As [`Tracker::tick`], with the reference's future for the headings that look ahead
    /// along its path (pure pursuit); `None` extrapolates it from `target`.
    #[inline]
    pub fn tick_ahead(
        &mut self,
        robot: &Pose<T>,
        velocity: Velocity<T>,
        target: &TargetState<T>,
        lookahead: Option<Lookahead<'_, T>>,
        dt: T,
    ) -> Tick<T> {
        self.tick_with_sin_cos(robot, robot.theta.sin_cos(), velocity, target, lookahead, dt)
    }

    /// [`Tracker::tick_ahead`] with `(sin theta, cos theta)` of the robot's heading already
    /// computed (the closed loop shares them with its plant's RK4).
    #[inline]
    pub(crate) fn tick_with_sin_cos(
        &mut self,
        robot: &Pose<T>,
        sin_cos: (T, T),
        velocity: Velocity<T>,
        target: &TargetState<T>,
        lookahead: Option<Lookahead<'_, T>>,
        dt: T,
    ) -> Tick<T> {
        let with_rate = self.rate_source == RateSource::Heading;
        let input = HeadingInput { robot: *robot, robot_velocity: velocity, target: *target, lookahead };
        let heading = self.strategy.update(&input, with_rate);
        let error = PostureError::with_sin_cos(robot, sin_cos, target.pose.x, target.pose.y, heading.theta);
        let w_d = match self.rate_source {
            RateSource::Reference => target.w,
            RateSource::Heading => heading.rate.unwrap_or(target.w),
        };
        let control = self.controller.update(&ControlInput { error, v_d: target.v, w_d, dt });
        let torque = self.dynamic.torques(control.command, velocity);
        Tick { heading, error, control, torque }
    }

    /// Resets the controller's and the heading strategy's internal state.
    pub fn reset(&mut self) {
        self.controller.reset();
        self.strategy.reset();
    }
}
