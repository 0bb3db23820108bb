//! The closed loop without allocation (no_std): reference, heading strategy, kinematic
//! controller, dynamic controller and plant, integrated by fixed-step RK4 with the control held
//! between ticks (docs/CONVENTIONS.md, convention 2), with the metrics accumulated at every sample.
//!
//! The simulator (`sim`, behind `std`) wraps it with seeded noise and disturbances; a firmware
//! runs it as it is, and both compute the same bits.
//!
//! ```
//! use waylay_core::closed_loop::{ClosedLoop, LoopConfig};
//! use waylay_core::trajectory::Circle;
//! let mut run = ClosedLoop::new(LoopConfig::<f32>::paper(), Circle::paper());
//! while run.step(None, waylay_core::Torques::default(), &mut ()).unwrap() {}
//! assert!(run.metrics().tracking.itse.is_finite());
//! ```

mod config;
mod error;
mod metrics;
mod plant;
mod record;

pub use config::{CommandBound, Limits, PlantKind, Thresholds};
pub use error::SimError;
pub use metrics::{
    relative_difference, time_reduction, ErrorIntegrals, LimitCounts, Metrics, MetricsAccumulator, RealPeaks,
};
pub use plant::{hold_state, kinematic_velocity, limit_velocity, servo_step, LimitFlags};
pub use record::{Observer, StepRecord};

use crate::trajectory::Trajectory;
use crate::{
    wrap_angle, Controller, DynamicController, DynamicState, HeadingInput, HeadingStrategy, Lookahead, Pose,
    PostureError, RateSource, Real, RobotParams, TargetState, Tick, Torques, Tracker, Velocity, VelocityLoop,
};

/// What the controller sees at a control tick instead of the truth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<T> {
    /// The pose (m, m, rad): a noisy fix, or a filter's estimate.
    pub pose: Pose<T>,
    /// The body velocity (m/s, rad/s): the encoders' or a filter's estimate; `None`: the true
    /// one.
    pub velocity: Option<Velocity<T>>,
    /// The target as the robot's sensors see it; `None`: the true one.
    pub target: Option<TargetState<T>>,
}

/// Everything a closed-loop run needs besides the reference and the noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopConfig<T> {
    /// The controller's model of the robot.
    pub model: RobotParams<T>,
    /// The plant's parameters.
    pub plant: RobotParams<T>,
    /// Which plant.
    pub plant_kind: PlantKind,
    /// Velocity-loop gains of the dynamic controller.
    pub velocity_loop: VelocityLoop<T>,
    /// Actuator limits.
    pub limits: Limits<T>,
    /// Initial state of the robot.
    pub initial: DynamicState<T>,
    /// The desired-heading strategy.
    pub strategy: HeadingStrategy<T>,
    /// The kinematic controller.
    pub controller: Controller<T>,
    /// Which rate the controller is fed as `w_d`.
    pub rate_source: RateSource,
    /// Integration step (s).
    pub dt: T,
    /// Horizon (s): the run takes [`LoopConfig::steps`] integration steps, `round(horizon / dt)`.
    pub horizon: T,
    /// The controller runs every this many steps (0 counts as 1).
    pub control_every: u32,
    /// Control ticks between a command and the robot acting on it, at most
    /// [`MAX_LATENCY_TICKS`]; until the first command arrives the robot holds its initial
    /// velocity.
    pub latency_ticks: u32,
    /// Command bound (a failed run beyond it).
    pub command_bound: Option<CommandBound<T>>,
    /// Metric thresholds.
    pub thresholds: Thresholds<T>,
}

impl<T: Real> LoopConfig<T> {
    /// The paper's run: Table 1 robot from `(6, 2, pi)` at rest, interception heading, FOSMC with
    /// Table 3's gains, dynamic plant with `K = 50`, RK4 at 1 ms for 10 s (the numbers of
    /// [`crate::paper`]).
    pub fn paper() -> Self {
        let [x, y, theta] = crate::paper::INITIAL_POSE;
        Self {
            model: RobotParams::paper(),
            plant: RobotParams::paper(),
            plant_kind: PlantKind::Dynamic,
            velocity_loop: VelocityLoop::default(),
            limits: Limits::default(),
            initial: DynamicState {
                pose: Pose::new(T::lit(x), T::lit(y), T::lit(theta)),
                velocity: Velocity::default(),
            },
            strategy: HeadingStrategy::intercept(),
            controller: Controller::sliding_mode(),
            rate_source: RateSource::Reference,
            dt: T::lit(crate::paper::STEP_S),
            horizon: T::lit(crate::paper::HORIZON_S),
            control_every: 1,
            latency_ticks: 0,
            command_bound: None,
            thresholds: Thresholds::default(),
        }
    }

    /// The number of integration steps, `round(horizon / dt)`; 0 where that is not a number
    /// from 0 to [`MAX_STEPS`].
    pub fn steps(&self) -> usize {
        let n = libm::round((self.horizon / self.dt).to_f64());
        if (0.0..=MAX_STEPS).contains(&n) {
            n as usize
        } else {
            0
        }
    }

    /// The control period, `dt` times `control_every` (s; 0 ticks count as 1).
    #[inline]
    pub fn control_period(&self) -> T {
        self.dt * T::lit(f64::from(self.control_every.max(1)))
    }

    /// The control chain this configuration runs, reset: its heading, its controller told the
    /// robot's limits, and the dynamic controller (eq. 8) on the model with them.
    pub fn tracker(&self) -> Tracker<T> {
        let limits = &self.limits;
        let dynamic = DynamicController {
            model: self.model,
            gains: self.velocity_loop,
            torque_limit: limits.torque,
            wheel_speed_limit: limits.wheel_speed,
            motion: limits.motion,
        };
        let controller =
            self.controller.with_robot_limits(&self.model, limits.torque, limits.wheel_speed, limits.motion);
        let mut tracker = Tracker::new(self.strategy, controller, dynamic);
        tracker.rate_source = self.rate_source;
        tracker.reset();
        tracker
    }

    /// The `cmd_vel` (m/s, rad/s) a robot that takes velocity commands is sent for the
    /// controller's `command`: within its wheel-speed limit (scaled as the dynamic controller
    /// does) and then its linear, angular and wheel speed limits ([`plant::limit_velocity`] on
    /// the model). Idempotent: a sent command sent again is unchanged. The robot's acceleration
    /// limits are its own driver's, as the plants model them, and are not applied here.
    pub fn cmd_vel(&self, command: Velocity<T>, dynamic: &DynamicController<T>) -> (Velocity<T>, LimitFlags) {
        let (scaled, was_scaled) = dynamic.limit_command(command);
        let (sent, flags) = plant::limit_velocity(scaled, &self.limits, &self.model);
        (sent, flags.with(LimitFlags::WHEEL_SPEED, was_scaled))
    }
}

/// The most integration steps one run may take (10^8 steps: a trace of that would be gigabytes).
pub const MAX_STEPS: f64 = 1e8;

/// The longest command latency (control ticks).
pub const MAX_LATENCY_TICKS: u32 = 8;

/// The commands on their way to the robot: a ring of the last [`MAX_LATENCY_TICKS`] + 1.
#[derive(Clone, Copy, Debug)]
struct Latency<T> {
    ring: [Velocity<T>; MAX_LATENCY_TICKS as usize + 1],
    next: usize,
    ticks: usize,
}

impl<T: Real> Latency<T> {
    fn new(ticks: u32, initial: Velocity<T>) -> Self {
        let ticks = ticks.min(MAX_LATENCY_TICKS) as usize;
        Self { ring: [initial; MAX_LATENCY_TICKS as usize + 1], next: 0, ticks }
    }

    /// Sends `command` and returns the one that arrives now, `ticks` ticks old.
    fn pass(&mut self, command: Velocity<T>) -> Velocity<T> {
        // Without latency the command arrives as sent, and the ring is never read.
        if self.ticks == 0 {
            return command;
        }
        let n = self.ring.len();
        if let Some(slot) = self.ring.get_mut(self.next) {
            *slot = command;
        }
        let arrived = self.ring.get((self.next + n - self.ticks) % n).copied().unwrap_or(command);
        self.next = (self.next + 1) % n;
        arrived
    }
}

/// A closed-loop run that is stepped one sample at a time.
#[derive(Clone, Debug)]
pub struct ClosedLoop<T: Real, R> {
    config: LoopConfig<T>,
    reference: R,
    tracker: Tracker<T>,
    state: DynamicState<T>,
    step: usize,
    /// [`LoopConfig::steps`], worked out once.
    steps: usize,
    /// The index of the next control tick's sample (a multiple of `control_every`): one
    /// comparison a step instead of a division.
    next_tick: usize,
    /// [`Limits::bound_motion`], worked out once: an unbounded robot's step skips
    /// [`hold_state`]'s call.
    motion_bounded: bool,
    held: Tick<T>,
    commanded: Torques<T>,
    applied: Torques<T>,
    prev_command: Velocity<T>,
    latency: Latency<T>,
    /// The controller's output the robot's driver holds now (after the latency).
    driver: Velocity<T>,
    /// The velocity the driver's loop sees at this step: the measured one at a tick.
    loop_velocity: Velocity<T>,
    metrics: MetricsAccumulator<T>,
    record: StepRecord<T>,
    has_record: bool,
    finished: bool,
}

impl<T: Real, R: Trajectory<T>> ClosedLoop<T, R> {
    /// Sets up the run at `t = 0` (the configuration is taken as valid; `sim::Scenario::check`
    /// validates one).
    pub fn new(config: LoopConfig<T>, reference: R) -> Self {
        let tracker = config.tracker();
        Self {
            state: config.initial,
            metrics: MetricsAccumulator::new(config.thresholds, config.dt, config.plant_kind.has_torques()),
            latency: Latency::new(config.latency_ticks, config.initial.velocity),
            driver: config.initial.velocity,
            loop_velocity: config.initial.velocity,
            config,
            reference,
            tracker,
            step: 0,
            next_tick: 0,
            motion_bounded: config.limits.bound_motion(),
            steps: config.steps(),
            held: Tick::default(),
            commanded: Torques::default(),
            applied: Torques::default(),
            prev_command: Velocity::default(),
            record: StepRecord::default(),
            has_record: false,
            finished: false,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &LoopConfig<T> {
        &self.config
    }
    /// The reference trajectory.
    pub fn reference(&self) -> &R {
        &self.reference
    }
    /// The true state of the robot now.
    pub fn state(&self) -> &DynamicState<T> {
        &self.state
    }
    /// The latest sample, if any.
    pub fn last_record(&self) -> Option<&StepRecord<T>> {
        self.has_record.then_some(&self.record)
    }
    /// Whether the run reached its horizon.
    pub fn is_finished(&self) -> bool {
        self.finished
    }
    /// The index of the next sample.
    pub fn step_index(&self) -> usize {
        self.step
    }
    /// The time of the next sample (s).
    pub fn time_now(&self) -> T {
        self.time(self.step)
    }
    /// Whether the next sample is a control tick (noise is drawn only for those).
    pub fn next_is_control_tick(&self) -> bool {
        self.step == self.next_tick && self.step < self.steps
    }
    /// The metrics so far.
    pub fn metrics(&self) -> Metrics<T> {
        self.metrics.metrics()
    }
    /// The wheel torques (N m) the controller commanded at the latest control tick, after the
    /// torque limit and without the disturbance: what a state estimator on the robot knows.
    pub fn commanded_torques(&self) -> Torques<T> {
        self.commanded
    }
    /// The dynamic controller in use.
    pub fn dynamic_controller(&self) -> &DynamicController<T> {
        &self.tracker.dynamic
    }

    fn time(&self, k: usize) -> T {
        self.config.dt * T::lit(k as f64)
    }

    /// Integrates the plant from this sample to the next (RK4 over `dt`) and holds its state
    /// within the robot's limits; `driven` are the limits the driver applied at this step, and
    /// `sin_cos` are the sine and cosine of the robot's heading now.
    fn integrate(&mut self, driven: LimitFlags, sin_cos: (T, T)) -> Result<(), SimError> {
        let cfg = &self.config;
        let (next, reached) = match cfg.plant_kind {
            PlantKind::Dynamic => {
                let next = self.state.rk4_step_with(sin_cos, &cfg.plant, self.applied, cfg.dt);
                let (velocity, reached) = if self.motion_bounded {
                    hold_state(self.state.velocity, next.velocity, &cfg.limits, &cfg.plant, cfg.dt)
                } else {
                    (next.velocity, LimitFlags::default())
                };
                (DynamicState { velocity, ..next }, reached)
            }
            PlantKind::Kinematic => {
                let pose = self.state.pose.rk4_step_with(sin_cos, self.state.velocity, cfg.dt);
                (DynamicState { pose, ..self.state }, LimitFlags::default())
            }
            PlantKind::Servo => {
                let (target, _) = self.tracker.dynamic.limit_command(self.driver);
                let s = &self.state;
                plant::servo_step_with(
                    s,
                    sin_cos,
                    target,
                    &cfg.velocity_loop,
                    &cfg.limits,
                    &cfg.plant,
                    cfg.dt,
                )
            }
        };
        self.state = next;
        self.metrics.add_limits(driven.union(reached));
        if !self.state.pose.is_finite() {
            return Err(SimError::NonFinite { time: self.time(self.step + 1).to_f64(), quantity: "pose" });
        }
        if !self.state.velocity.is_finite() {
            return Err(SimError::NonFinite {
                time: self.time(self.step + 1).to_f64(),
                quantity: "velocity",
            });
        }
        Ok(())
    }

    /// What the robot's driver does at this step with the command it holds, and the limits that
    /// acted: the dynamic plant's velocity loop (eq. 8) gives the torques (plus `disturbance`),
    /// at every step rather than only at the ticks; the kinematic plant takes the command as its
    /// velocity, with the torques eq. 8 needs for that over `period`; the servo takes it as its
    /// target and has no torques, but tells a filter the ones eq. 8's model expects of its lag.
    fn drive(&mut self, tick_now: bool, period: T, disturbance: Torques<T>) -> LimitFlags {
        let cfg = &self.config;
        match cfg.plant_kind {
            PlantKind::Dynamic => {
                let fresh = tick_now && self.latency.ticks == 0;
                let tc = if fresh {
                    self.held.torque
                } else {
                    self.tracker.dynamic.torques(self.driver, self.loop_velocity)
                };
                (self.commanded, self.applied) = (tc.torques, tc.torques + disturbance);
                tc.limited
            }
            PlantKind::Kinematic => {
                let (cmd, scaled) = self.tracker.dynamic.limit_command(self.driver);
                if tick_now {
                    let accel = Velocity::new(
                        (cmd.v - self.prev_command.v) / period,
                        (cmd.w - self.prev_command.w) / period,
                    );
                    let t = cfg.model.torques_for(cmd, accel);
                    (self.commanded, self.applied, self.prev_command) = (t, t, cmd);
                }
                let (velocity, flags) =
                    kinematic_velocity(self.state.velocity, cmd, &cfg.limits, &cfg.plant, cfg.dt);
                self.state.velocity = velocity;
                flags.with(LimitFlags::WHEEL_SPEED, scaled)
            }
            PlantKind::Servo => {
                if tick_now {
                    let (target, _) = self.tracker.dynamic.limit_command(self.driver);
                    let u = self.state.velocity;
                    let k = &cfg.velocity_loop;
                    let lag = Velocity::new(k.k_v * (target.v - u.v), k.k_w * (target.w - u.w));
                    self.commanded = cfg.model.torques_for(u, lag);
                }
                self.applied = Torques::default();
                LimitFlags::default()
            }
        }
    }

    /// A tick whose command came from outside: the dynamic controller's torques for it, and no
    /// heading or error of this loop's own.
    fn outside_tick(&self, command: Velocity<T>, velocity: Velocity<T>) -> Tick<T> {
        let mut tick = Tick { torque: self.tracker.dynamic.torques(command, velocity), ..Tick::default() };
        tick.control.command = command;
        tick
    }

    /// Takes one sample: observes the state at `t_k` and, unless it is the horizon, integrates to
    /// `t_k+1`. `measured` is the pose the controller sees at a control tick (`None`: the true
    /// one); `disturbance` is added to the torques the plant receives over the tick. Returns
    /// `Ok(true)` while the run goes on, `Ok(false)` once the horizon is observed.
    pub fn step(
        &mut self,
        measured: Option<Pose<T>>,
        disturbance: Torques<T>,
        observer: &mut impl Observer<T>,
    ) -> Result<bool, SimError> {
        let seen = measured.map(|pose| Measurement { pose, velocity: None, target: None });
        self.step_measured(seen, disturbance, observer)
    }

    /// [`ClosedLoop::step`] with a velocity measurement too: the controller (the velocity loop
    /// of eq. 8, the heading's robot speed) sees `measured.velocity` where it is given.
    pub fn step_measured(
        &mut self,
        measured: Option<Measurement<T>>,
        disturbance: Torques<T>,
        observer: &mut impl Observer<T>,
    ) -> Result<bool, SimError> {
        self.step_driven(measured, None, disturbance, observer)
    }

    /// [`ClosedLoop::step_measured`] with the command from outside the loop at a control tick
    /// (`Some`: a `cmd_vel` that another controller sent, m/s and rad/s) instead of this loop's
    /// tracker: the robot's driver, latency and plant take it as they take their own, and the
    /// errors are measured with this loop's heading. `None` runs the tracker.
    // Always inlined: a caller that passes `None` (the simulator, the browser) keeps no code for
    // an outside command.
    #[inline(always)]
    pub fn step_driven(
        &mut self,
        measured: Option<Measurement<T>>,
        outside: Option<Velocity<T>>,
        disturbance: Torques<T>,
        observer: &mut impl Observer<T>,
    ) -> Result<bool, SimError> {
        if self.finished {
            return Err(SimError::Finished);
        }
        let k = self.step;
        let t = self.time(k);
        let target = self.reference.sample(t);
        let tick_now = self.next_is_control_tick();
        let period = self.config.control_period();
        // The heading's sine and cosine, for the posture error on the true pose and RK4's first
        // stage both: the pose does not move before the integration.
        let sin_cos = self.state.pose.theta.sin_cos();
        let fail = |quantity| SimError::NonFinite { time: t.to_f64(), quantity };
        if !(target.pose.is_finite() && target.v.is_finite() && target.w.is_finite()) {
            return Err(fail("reference"));
        }
        if tick_now {
            self.control_tick(t, &target, measured, outside, period, sin_cos)?;
        } else {
            self.loop_velocity = self.state.velocity;
        }
        // At the horizon nothing is integrated: the record shows the last control held.
        let driven =
            if k < self.steps { self.drive(tick_now, period, disturbance) } else { LimitFlags::default() };
        if !self.applied.is_finite() {
            return Err(fail("torque"));
        }
        // When the controller saw the true pose at this tick, its control error is the record's.
        let own_error = tick_now && measured.is_none() && outside.is_none();
        self.record_sample(k, t, target, (tick_now, own_error), period, sin_cos);
        observer.observe(&self.record);
        if k >= self.steps {
            self.finished = true;
            return Ok(false);
        }
        self.integrate(driven, sin_cos)?;
        if tick_now {
            self.next_tick = k + (self.config.control_every as usize).max(1);
        }
        self.step = k + 1;
        Ok(true)
    }

    /// A control tick at `t`: the tracker's command for what the sensors show (or the command
    /// from outside), checked finite and within the command bound, passed through the latency
    /// and held. `sin_cos` are those of the true heading.
    #[inline(always)]
    fn control_tick(
        &mut self,
        t: T,
        target: &TargetState<T>,
        measured: Option<Measurement<T>>,
        outside: Option<Velocity<T>>,
        period: T,
        sin_cos: (T, T),
    ) -> Result<(), SimError> {
        let seen = measured.map_or(self.state.pose, |m| m.pose);
        let velocity = measured.and_then(|m| m.velocity).unwrap_or(self.state.velocity);
        let target_seen = measured.and_then(|m| m.target).unwrap_or(*target);
        // Held at once, before its checks: a tick that fails them ends the step with an error,
        // and the step's next attempt computes its tick again before anything reads it.
        self.held = match outside {
            None => {
                let ahead = Lookahead { path: &self.reference, now: t, period };
                let seen_sin_cos = measured.map_or(sin_cos, |m| m.pose.theta.sin_cos());
                self.tracker.tick_with_sin_cos(
                    &seen,
                    seen_sin_cos,
                    velocity,
                    &target_seen,
                    Some(ahead),
                    period,
                )
            }
            Some(command) => self.outside_tick(command, velocity),
        };
        let cmd = self.held.torque.command;
        if !cmd.is_finite() {
            return Err(SimError::NonFinite { time: t.to_f64(), quantity: "command" });
        }
        if let Some(b) = &self.config.command_bound {
            for (quantity, value, bound) in [("v_c", cmd.v, b.v), ("w_c", cmd.w, b.w)] {
                if value.abs() > bound {
                    let (time, value, bound) = (t.to_f64(), value.to_f64(), bound.to_f64());
                    return Err(SimError::CommandBound { time, quantity, value, bound });
                }
            }
        }
        let (control, saturated) = (self.held.control, self.held.torque.torque_saturated);
        self.driver = self.latency.pass(control.command);
        self.loop_velocity = velocity;
        self.metrics.add_flags(control.guarded, control.fallback, saturated);
        Ok(())
    }

    /// The sample of step `k` at `t`, into the record and the metrics: the errors on the true
    /// pose (the tick's own control error when `own_error`, else this loop's heading's, with
    /// `sin_cos` of the true heading).
    #[inline(always)]
    fn record_sample(
        &mut self,
        k: usize,
        t: T,
        target: TargetState<T>,
        (tick_now, own_error): (bool, bool),
        period: T,
        sin_cos: (T, T),
    ) {
        let control_error = if own_error {
            self.held.error
        } else {
            let h = self.tracker.strategy.desired_without_rate(&HeadingInput {
                robot: self.state.pose,
                robot_velocity: self.state.velocity,
                target,
                lookahead: Some(Lookahead { path: &self.reference, now: t, period }),
            });
            PostureError::with_sin_cos(&self.state.pose, sin_cos, target.pose.x, target.pose.y, h.theta)
        };
        let tracking_error =
            PostureError { theta: wrap_angle(target.pose.theta - self.state.pose.theta), ..control_error };
        let plant = &self.config.plant;
        self.record = StepRecord {
            step: k,
            time: t,
            pose: self.state.pose,
            velocity: self.state.velocity,
            target,
            tracking_error,
            control_error,
            heading: self.held.heading,
            command: self.held.torque.command,
            torques: self.applied,
            wheels: self.state.velocity.to_wheels(plant.half_track, plant.wheel_radius),
            control_tick: tick_now,
        };
        self.has_record = true;
        self.metrics.add(&self.record);
    }
}
