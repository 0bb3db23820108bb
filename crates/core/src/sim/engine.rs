//! The closed loop: reference, heading strategy, kinematic controller, dynamic controller and
//! plant, integrated by fixed-step RK4 with the control held between ticks (NOTES.md, conv. 2).

use super::{
    Disturbance, Metrics, MetricsAccumulator, Observer, PlantKind, Scenario, ScenarioError, SimError,
    StepRecord, Trace,
};
use crate::trajectory::Trajectory;
use crate::{
    wrap_angle, DynamicController, DynamicState, HeadingInput, Pose, PostureError, Real, Tick, Torques,
    Tracker, Velocity,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The result of a completed run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunResult<T> {
    /// The metrics.
    pub metrics: Metrics<T>,
    /// The final true state of the robot.
    pub final_state: DynamicState<T>,
}

/// A closed-loop run that can be stepped (the browser) or run to the end (everything else).
/// The same scenario gives bit-identical results: the noise is seeded and nothing depends on
/// time or threads.
#[derive(Clone, Debug)]
pub struct Simulation<T: Real> {
    scenario: Scenario<T>,
    tracker: Tracker<T>,
    state: DynamicState<T>,
    step: usize,
    steps: usize,
    held: Tick<T>,
    applied: Torques<T>,
    prev_command: Velocity<T>,
    metrics: MetricsAccumulator<T>,
    noise_rng: ChaCha8Rng,
    disturbance_rng: ChaCha8Rng,
    record: StepRecord<T>,
    has_record: bool,
    finished: bool,
}

impl<T: Real> Simulation<T> {
    /// Checks the scenario and sets up the run at `t = 0`.
    pub fn new(scenario: Scenario<T>) -> Result<Self, ScenarioError> {
        scenario.check()?;
        let dynamic = DynamicController {
            model: scenario.model,
            gains: scenario.velocity_loop,
            torque_limit: scenario.limits.torque,
            wheel_speed_limit: scenario.limits.wheel_speed,
        };
        let mut tracker = Tracker::new(scenario.strategy, scenario.controller, dynamic);
        tracker.rate_source = scenario.rate_source;
        tracker.reset();
        let noise_seed = scenario.noise.map_or(0, |n| n.seed);
        let dist_seed = match scenario.disturbance {
            Disturbance::Random { seed, .. } => seed,
            _ => 0,
        };
        Ok(Self {
            state: DynamicState { pose: scenario.initial_pose, velocity: scenario.initial_velocity },
            steps: scenario.steps(),
            metrics: MetricsAccumulator::new(scenario.thresholds, scenario.dt),
            tracker,
            scenario,
            step: 0,
            held: Tick::default(),
            applied: Torques::default(),
            prev_command: Velocity::default(),
            noise_rng: ChaCha8Rng::seed_from_u64(noise_seed),
            disturbance_rng: ChaCha8Rng::seed_from_u64(dist_seed),
            record: StepRecord::default(),
            has_record: false,
            finished: false,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario<T> {
        &self.scenario
    }

    /// The number of integration steps of the whole run.
    pub fn total_steps(&self) -> usize {
        self.steps
    }

    /// The latest sample, if any.
    pub fn last_record(&self) -> Option<&StepRecord<T>> {
        self.has_record.then_some(&self.record)
    }

    /// Whether the run reached its horizon.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics<T> {
        self.metrics.metrics()
    }

    fn gauss(rng: &mut ChaCha8Rng, std: T) -> T {
        let z: f64 = StandardNormal.sample(rng);
        std * T::lit(z)
    }

    fn time(&self, k: usize) -> T {
        self.scenario.dt * T::lit(k as f64)
    }

    /// Takes one sample: observes the state at `t_k` and, unless it is the horizon, integrates to
    /// `t_k+1`. Returns `Ok(true)` while the run goes on, `Ok(false)` once the horizon is observed.
    pub fn step(&mut self, observer: &mut impl Observer<T>) -> Result<bool, SimError> {
        if self.finished {
            return Err(SimError::Finished);
        }
        let k = self.step;
        let sc = &self.scenario;
        let t = self.time(k);
        let target = sc.reference.sample(t);
        let every = sc.control_every as usize;
        let tick_now = k % every == 0 && k < self.steps;
        let fail = |quantity| SimError::NonFinite { time: t.to_f64(), quantity };
        if !(target.pose.is_finite() && target.v.is_finite() && target.w.is_finite()) {
            return Err(fail("reference"));
        }
        if tick_now {
            let measured = match &sc.noise {
                Some(n) => Pose::new(
                    self.state.pose.x + Self::gauss(&mut self.noise_rng, n.position),
                    self.state.pose.y + Self::gauss(&mut self.noise_rng, n.position),
                    self.state.pose.theta + Self::gauss(&mut self.noise_rng, n.heading),
                ),
                None => self.state.pose,
            };
            let period = sc.dt * T::lit(every as f64);
            let tick = self.tracker.tick(&measured, self.state.velocity, &target, period);
            let cmd = tick.torque.command;
            if !cmd.is_finite() {
                return Err(fail("command"));
            }
            if let Some(b) = &sc.command_bound {
                for (quantity, value, bound) in [("v_c", cmd.v, b.v), ("w_c", cmd.w, b.w)] {
                    if value.abs() > bound {
                        return Err(SimError::CommandBound {
                            time: t.to_f64(),
                            quantity,
                            value: value.to_f64(),
                            bound: bound.to_f64(),
                        });
                    }
                }
            }
            let disturbance = match sc.disturbance {
                Disturbance::None => Torques::default(),
                Disturbance::Constant { right, left } => Torques::new(right, left),
                Disturbance::Random { std, .. } => Torques::new(
                    Self::gauss(&mut self.disturbance_rng, std),
                    Self::gauss(&mut self.disturbance_rng, std),
                ),
            };
            self.applied = match sc.plant_kind {
                PlantKind::Dynamic => tick.torque.torques + disturbance,
                PlantKind::Kinematic => {
                    // The ideal plant jumps to the command; report the torques eq. 8 needs for
                    // that jump over one control period.
                    let accel = Velocity::new(
                        (cmd.v - self.prev_command.v) / period,
                        (cmd.w - self.prev_command.w) / period,
                    );
                    self.state.velocity = cmd;
                    sc.model.torques_for(cmd, accel)
                }
            };
            if !self.applied.is_finite() {
                return Err(fail("torque"));
            }
            self.prev_command = cmd;
            self.metrics.add_flags(tick.control.guarded, tick.torque.torque_saturated);
            self.held = tick;
        }
        // The errors on the true pose. Without noise, at a control tick, the control error is the
        // one the controller used.
        let control_error = if tick_now && sc.noise.is_none() {
            self.held.error
        } else {
            let h = self.tracker.strategy.desired_without_rate(&HeadingInput {
                robot: self.state.pose,
                robot_velocity: self.state.velocity,
                target,
            });
            PostureError::new(&self.state.pose, target.pose.x, target.pose.y, h.theta)
        };
        let tracking_error =
            PostureError { theta: wrap_angle(target.pose.theta - self.state.pose.theta), ..control_error };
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
            wheels: self.state.velocity.to_wheels(sc.plant.half_track, sc.plant.wheel_radius),
            control_tick: tick_now,
        };
        self.has_record = true;
        self.metrics.add(&self.record);
        observer.observe(&self.record);
        if k >= self.steps {
            self.finished = true;
            return Ok(false);
        }
        let dt = sc.dt;
        match sc.plant_kind {
            PlantKind::Dynamic => self.state = self.state.rk4_step(&sc.plant, self.applied, dt),
            PlantKind::Kinematic => self.state.pose = self.state.pose.rk4_step(self.state.velocity, dt),
        }
        if !self.state.pose.is_finite() {
            return Err(SimError::NonFinite { time: self.time(k + 1).to_f64(), quantity: "pose" });
        }
        if !self.state.velocity.is_finite() {
            return Err(SimError::NonFinite { time: self.time(k + 1).to_f64(), quantity: "velocity" });
        }
        self.step = k + 1;
        Ok(true)
    }

    /// Runs to the horizon, showing every sample to `observer`.
    pub fn run(mut self, observer: &mut impl Observer<T>) -> Result<RunResult<T>, SimError> {
        while self.step(observer)? {}
        Ok(RunResult { metrics: self.metrics.metrics(), final_state: self.state })
    }

    /// Runs to the horizon, recording a trace decimated by `decimation`.
    pub fn run_traced(self, decimation: usize) -> Result<(RunResult<T>, Trace<T>), SimError> {
        let mut trace = Trace::new(decimation);
        let result = self.run(&mut trace)?;
        trace.finish();
        Ok((result, trace))
    }

    /// The dynamic controller in use.
    pub fn dynamic_controller(&self) -> &DynamicController<T> {
        &self.tracker.dynamic
    }
}
