//! The simulator: the no_std closed loop with seeded noise on the measured pose and seeded
//! disturbance torques, over any reference trajectory.

use super::sensors::{Encoders, TargetEstimate};
use super::{Disturbance, Estimator, Reference, Scenario, ScenarioError, Trace};
use crate::closed_loop::{ClosedLoop, Measurement, Metrics, Observer, SimError, StepRecord};
use crate::estimation::{DynamicEkf, EkfNoise};
use crate::trajectory::{Standoff, Trajectory};
use crate::{DynamicController, DynamicState, Pose, Real, TargetState, Torques, WheelSpeeds};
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
    run: ClosedLoop<T, Standoff<Reference<T>, T>>,
    noise_rng: ChaCha8Rng,
    disturbance_rng: ChaCha8Rng,
    disturbance: Torques<T>,
    filter: Option<Filter<T>>,
    encoders: Option<Encoders<T>>,
    target_rng: ChaCha8Rng,
    target_estimate: TargetEstimate<T>,
    seen: Option<Measurement<T>>,
    /// Whether anything stands between the controller and the truth (noise, encoders, a
    /// filter, target sensing), worked out once.
    sensed: bool,
}

/// The estimator's state in a run: the filter, its encoder noise and the ticks taken.
#[derive(Clone, Debug)]
struct Filter<T> {
    ekf: DynamicEkf<T>,
    spec: Estimator<T>,
    rng: ChaCha8Rng,
    ticks: u64,
}

impl<T: Real> Simulation<T> {
    /// Checks the scenario and sets up the run at `t = 0`.
    pub fn new(scenario: Scenario<T>) -> Result<Self, ScenarioError> {
        scenario.check()?;
        let config = scenario.closed_loop;
        let noise_seed = scenario.noise.map_or(0, |n| n.seed);
        let dist_seed = match scenario.disturbance {
            Disturbance::Random { seed, .. } => seed,
            _ => 0,
        };
        let filter = scenario.estimator.map(|spec| Filter {
            ekf: Self::new_filter(&scenario, &spec),
            spec,
            rng: ChaCha8Rng::seed_from_u64(noise_seed ^ 0x5EED_E5F1_17E2_0001),
            ticks: 0,
        });
        let [_, lateral] = scenario.standoff;
        let path = Standoff { path: scenario.reference.clone(), delay: scenario.standoff_delay(), lateral };
        let sensed = scenario.noise.is_some()
            || scenario.target_sensing.is_some()
            || scenario.encoder_counts.is_some()
            || filter.is_some();
        Ok(Self {
            sensed,
            run: ClosedLoop::new(config, path),
            filter,
            encoders: scenario.encoder_counts.map(Encoders::new),
            target_rng: ChaCha8Rng::seed_from_u64(noise_seed ^ 0x7A26_E7F1_C0DE_0002),
            target_estimate: TargetEstimate::default(),
            seen: None,
            scenario,
            noise_rng: ChaCha8Rng::seed_from_u64(noise_seed),
            disturbance_rng: ChaCha8Rng::seed_from_u64(dist_seed),
            disturbance: Torques::default(),
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario<T> {
        &self.scenario
    }
    /// The number of integration steps of the whole run.
    pub fn total_steps(&self) -> usize {
        self.run.config().steps()
    }
    /// The latest sample, if any.
    pub fn last_record(&self) -> Option<&StepRecord<T>> {
        self.run.last_record()
    }
    /// The time of the next sample (s).
    pub fn time_now(&self) -> T {
        self.run.time_now()
    }
    /// Whether the run reached its horizon.
    pub fn is_finished(&self) -> bool {
        self.run.is_finished()
    }
    /// The metrics so far.
    pub fn metrics(&self) -> Metrics<T> {
        self.run.metrics()
    }
    /// What the robot's sensors gave at the latest control tick stepped with a command from
    /// outside ([`Simulation::step_commanded`]): the pose and velocity its controller should
    /// see (the truth where the scenario has no sensor for it) and the target as sensed, where
    /// the scenario senses it; `None` before the first such tick.
    pub fn seen(&self) -> Option<Measurement<T>> {
        self.seen
    }
    /// The dynamic controller in use.
    pub fn dynamic_controller(&self) -> &DynamicController<T> {
        self.run.dynamic_controller()
    }

    /// The filter at the start: the initial state as the estimate, with the fixes' noise
    /// (floored at 1 mm and 1 mrad, so that exact fixes keep the covariance positive definite)
    /// the initial velocity known to 1 mm/s and 1 mrad/s, and the wheel-radius ratio 1.
    fn new_filter(s: &Scenario<T>, spec: &Estimator<T>) -> DynamicEkf<T> {
        let (p, h) = s.noise.map_or((T::ZERO, T::ZERO), |n| (n.position, n.heading));
        let noise = EkfNoise {
            wheel_speed: spec.wheel_speed_std.max(T::lit(1e-4)),
            fix_position: p.max(T::lit(1e-3)),
            fix_heading: h.max(T::lit(1e-3)),
            torque: spec.torque_std.max(T::lit(1e-6)),
            torque_fraction: spec.torque_fraction,
            // The simulated plant's wheels keep their radius.
            radius_drift: T::ZERO,
        };
        let [sp, sh] = spec.initial_std;
        let floor = |std: T| std.sq().max(T::lit(1e-12));
        let (vp, vh, vv, vr) = (floor(sp), floor(sh), T::lit(1e-6), floor(spec.radius_scale_std));
        DynamicEkf::new(s.closed_loop.initial, [vp, vp, vh, vv, vv, vr], s.closed_loop.model, noise)
    }

    /// What the controller sees at this control tick through the filter: the commanded torques
    /// of the last tick predict, the encoders (the plant's wheel speeds with their noise)
    /// correct, and so does a fix (the noisy pose) every `fix_every` ticks.
    fn filtered(
        &mut self,
        noisy: Option<Pose<T>>,
        counted: Option<WheelSpeeds<T>>,
    ) -> Option<Measurement<T>> {
        let truth = *self.run.state();
        let plant = self.scenario.closed_loop.plant;
        let period = self.scenario.closed_loop.control_period();
        let torques = self.run.commanded_torques();
        let f = self.filter.as_mut()?;
        if f.ticks > 0 {
            f.ekf.predict(torques, period);
        }
        let w = counted.unwrap_or(truth.velocity.to_wheels(plant.half_track, plant.wheel_radius));
        let std = f.spec.wheel_speed_std;
        let encoders = WheelSpeeds {
            right: w.right + Self::gauss(&mut f.rng, std),
            left: w.left + Self::gauss(&mut f.rng, std),
        };
        let _ = f.ekf.update_wheels(encoders);
        if f.ticks % u64::from(f.spec.fix_every.max(1)) == 0 {
            let _ = f.ekf.update_fix(&noisy.unwrap_or(truth.pose));
        }
        f.ticks += 1;
        Some(Measurement { pose: f.ekf.state.pose, velocity: Some(f.ekf.state.velocity), target: None })
    }

    fn gauss(rng: &mut ChaCha8Rng, std: T) -> T {
        let z: f64 = StandardNormal.sample(rng);
        std * T::lit(z)
    }

    /// Takes one sample (see [`ClosedLoop::step`]), drawing the noise and the disturbance of a
    /// control tick first, and reading the encoders and the target there.
    pub fn step(&mut self, observer: &mut impl Observer<T>) -> Result<bool, SimError> {
        self.step_commanded(None, observer)
    }

    /// [`Simulation::step`] with the command of a control tick from outside (a `cmd_vel`, m/s
    /// and rad/s; see [`ClosedLoop::step_driven`]): the robot's sensors, noise, latency and plant
    /// are the scenario's, its controller is someone else's. [`Simulation::seen`] is then what
    /// that controller should be told.
    // Always inlined, as `ClosedLoop::step_driven`.
    #[inline(always)]
    pub fn step_commanded(
        &mut self,
        command: Option<crate::Velocity<T>>,
        observer: &mut impl Observer<T>,
    ) -> Result<bool, SimError> {
        let mut measured = None;
        if self.run.next_is_control_tick() {
            measured = self.measure();
            // Only a controller outside asks what the sensors gave.
            if command.is_some() {
                let truth = *self.run.state();
                self.seen = Some(measured.map_or(
                    Measurement { pose: truth.pose, velocity: Some(truth.velocity), target: None },
                    |m| Measurement { velocity: m.velocity.or(Some(truth.velocity)), ..m },
                ));
            }
            self.disturbance = match self.scenario.disturbance {
                Disturbance::None => Torques::default(),
                Disturbance::Constant { right, left } => Torques::new(right, left),
                Disturbance::Random { std, .. } => Torques::new(
                    Self::gauss(&mut self.disturbance_rng, std),
                    Self::gauss(&mut self.disturbance_rng, std),
                ),
            };
        }
        // The wheels' angles only matter to encoders: without them the step reads nothing more.
        let before = self.encoders.is_some().then(|| self.wheels());
        let going = self.run.step_driven(measured, command, self.disturbance, observer)?;
        if let Some(before) = before {
            let after = self.wheels();
            let mean = |a: T, b: T| (a + b) * T::HALF;
            let turned =
                WheelSpeeds { right: mean(before.right, after.right), left: mean(before.left, after.left) };
            if let Some(e) = &mut self.encoders {
                e.advance(turned, self.scenario.closed_loop.dt);
            }
        }
        Ok(going)
    }

    /// The plant's wheel speeds now (rad/s).
    fn wheels(&self) -> WheelSpeeds<T> {
        let p = &self.scenario.closed_loop.plant;
        self.run.state().velocity.to_wheels(p.half_track, p.wheel_radius)
    }

    /// What the controller sees at this tick, or `None` for the truth: the noisy pose, through
    /// the filter when there is one; the encoders' velocity; the sensed target.
    fn measure(&mut self) -> Option<Measurement<T>> {
        // Without sensors (the paper's run) the controller sees the truth, and nothing is drawn.
        if !self.sensed {
            return None;
        }
        let s = &self.scenario;
        let period = s.closed_loop.control_period();
        let pose = self.run.state().pose;
        let noisy = s.noise.map(|n| {
            Pose::new(
                pose.x + Self::gauss(&mut self.noise_rng, n.position),
                pose.y + Self::gauss(&mut self.noise_rng, n.position),
                pose.theta + Self::gauss(&mut self.noise_rng, n.heading),
            )
        });
        let counted = self.encoders.as_mut().map(|e| e.read(period));
        let target = self.sensed_target(period);
        let seen = match self.filter {
            Some(_) => self.filtered(noisy, counted),
            None if noisy.is_none() && counted.is_none() => None,
            None => {
                let m = &self.scenario.closed_loop.model;
                let velocity = counted.map(|w| w.to_body(m.half_track, m.wheel_radius));
                Some(Measurement { pose: noisy.unwrap_or(pose), velocity, target: None })
            }
        };
        match (seen, target) {
            (seen, None) => seen,
            (Some(m), target) => Some(Measurement { target, ..m }),
            (None, target) => Some(Measurement { pose, velocity: None, target }),
        }
    }

    /// The target as the robot senses it at this tick, when it does not know it exactly.
    #[inline]
    fn sensed_target(&mut self, period: T) -> Option<TargetState<T>> {
        let sensing = self.scenario.target_sensing?;
        let truth = self.run.reference().sample(self.run.time_now());
        let rng = &mut self.target_rng;
        let fix = Pose::new(
            truth.pose.x + Self::gauss(rng, sensing.position_std),
            truth.pose.y + Self::gauss(rng, sensing.position_std),
            truth.pose.theta + Self::gauss(rng, sensing.heading_std),
        );
        Some(self.target_estimate.update(fix, period, sensing.filter_time_constant))
    }

    /// Runs to the horizon, showing every sample to `observer`.
    pub fn run(mut self, observer: &mut impl Observer<T>) -> Result<RunResult<T>, SimError> {
        while self.step(observer)? {}
        self.result()
    }

    /// As [`Simulation::run`], ending early with `Ok(None)` once `cancel` is set (read every
    /// 4096 steps), for a caller that can be interrupted (the browser's module has no use for it).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run_cancellable(
        mut self,
        observer: &mut impl Observer<T>,
        cancel: &core::sync::atomic::AtomicBool,
    ) -> Result<Option<RunResult<T>>, SimError> {
        let mut steps = 0_u32;
        while self.step(observer)? {
            steps = steps.wrapping_add(1);
            if steps.is_multiple_of(4096) && cancel.load(core::sync::atomic::Ordering::Relaxed) {
                return Ok(None);
            }
        }
        self.result().map(Some)
    }

    /// The run's result at its end: its metrics, unless one overflowed.
    fn result(&self) -> Result<RunResult<T>, SimError> {
        let metrics = self.run.metrics();
        match self.overflow_in(&metrics) {
            Some(e) => Err(e),
            None => Ok(RunResult { metrics, final_state: *self.run.state() }),
        }
    }

    /// The error a run ends with when one of its integrals overflowed (the command line's "the
    /// run failed"), for a caller that steps the run itself to the horizon; `None` otherwise.
    pub fn overflow(&self) -> Option<SimError> {
        self.overflow_in(&self.run.metrics())
    }

    /// [`Simulation::overflow`] of the run's `metrics`, computed once by the caller (inlined into
    /// both: the page's module has no bytes to spare for a call).
    #[inline(always)]
    fn overflow_in(&self, metrics: &Metrics<T>) -> Option<SimError> {
        let quantity = metrics.first_non_finite()?;
        let config = self.run.config();
        let time = (config.dt.to_f64()) * config.steps() as f64;
        Some(SimError::NonFinite { time, quantity })
    }

    /// Runs to the horizon, recording a trace decimated by `decimation`.
    pub fn run_traced(self, decimation: usize) -> Result<(RunResult<T>, Trace<T>), SimError> {
        let mut trace = Trace::new(decimation);
        let result = self.run(&mut trace)?;
        trace.finish();
        Ok((result, trace))
    }
}
