//! A scenario: robot, plant, reference, strategy, controller and simulation settings.

use super::{Reference, ScenarioError, TargetSensing};
use crate::closed_loop::{CommandBound, Limits, PlantKind, Thresholds};
use crate::trajectory::{AnalyticTrajectory, Circle};
use crate::{
    Controller, HeadingStrategy, Parameters, Pose, RateSource, Real, RobotParams, Velocity, VelocityLoop,
};

/// Seeded Gaussian measurement noise on the pose the controller sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise<T> {
    /// Standard deviation of x and y (m).
    pub position: T,
    /// Standard deviation of theta (rad).
    pub heading: T,
    /// Seed of the noise generator.
    pub seed: u64,
}

/// A state filter between the sensors and the controller: the controller and the heading see the
/// pose and the velocity that a [`crate::estimation::DynamicEkf`] estimates from the commanded
/// torques, noisy wheel-encoder speeds every control tick and pose fixes (the measured pose, with
/// the scenario's [`Noise`]) every `fix_every` ticks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimator<T> {
    /// Standard deviation of each measured wheel speed (rad/s), in the simulation and as the
    /// filter assumes it.
    pub wheel_speed_std: T,
    /// Control ticks between pose fixes (>= 1).
    pub fix_every: u32,
    /// Standard deviation of each wheel's torque against the commanded one, as the filter
    /// assumes it (N m): its process noise, for what eq. 8's model does not know.
    pub torque_std: T,
    /// Of each wheel's torque against the commanded one as a fraction of it, as the filter
    /// assumes it (1): a wrong mass or inertia.
    pub torque_fraction: T,
    /// Standard deviation of the initial estimate of the plant's wheel radius over the model's
    /// (1 at the start), which the filter learns from the fixes.
    pub radius_scale_std: T,
    /// Standard deviations of the initial estimate's position (m) and heading (rad).
    pub initial_std: [T; 2],
}

/// A disturbance torque added to each wheel by the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Disturbance<T> {
    /// None.
    #[default]
    None,
    /// Constant torques (N m) on the right and left wheels.
    Constant {
        /// Right wheel (N m).
        right: T,
        /// Left wheel (N m).
        left: T,
    },
    /// Zero-mean Gaussian torques of standard deviation `std` (N m), drawn afresh for each wheel
    /// at every control tick and held over it.
    Random {
        /// Standard deviation (N m).
        std: T,
        /// Seed.
        seed: u64,
    },
}

/// Everything one closed-loop run needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario<T> {
    /// The controller's model of the robot (Table 1 by default).
    pub model: RobotParams<T>,
    /// The plant's parameters (equal to `model` unless there is a mismatch).
    pub plant: RobotParams<T>,
    /// Which plant.
    pub plant_kind: PlantKind,
    /// Velocity-loop gains of the dynamic controller.
    pub velocity_loop: VelocityLoop<T>,
    /// Actuator limits.
    pub limits: Limits<T>,
    /// Initial pose of the robot (the paper: `(6, 2, pi)`).
    pub initial_pose: Pose<T>,
    /// Initial body velocity (the paper: rest).
    pub initial_velocity: Velocity<T>,
    /// The reference trajectory.
    pub reference: Reference<T>,
    /// The desired-heading strategy.
    pub strategy: HeadingStrategy<T>,
    /// The kinematic controller.
    pub controller: Controller<T>,
    /// Which rate the controller is fed as `w_d`.
    pub rate_source: RateSource,
    /// Integration step (s). Default 1 ms.
    pub dt: T,
    /// Horizon (s). Default 10 s.
    pub horizon: T,
    /// The controller runs every this many integration steps (>= 1).
    pub control_every: u32,
    /// Control ticks between a command and the robot acting on it (0 to
    /// [`crate::closed_loop::MAX_LATENCY_TICKS`]).
    pub latency_ticks: u32,
    /// Measurement noise (of the pose fixes, when there is an estimator).
    pub noise: Option<Noise<T>>,
    /// Wheel encoders of this many counts per revolution: the velocity the controller sees
    /// (and the filter's wheel speeds) come from their whole counts; `None`: exact.
    pub encoder_counts: Option<u32>,
    /// How the robot sees the target: noisy fixes and an estimated velocity; `None`: exactly.
    pub target_sensing: Option<TargetSensing<T>>,
    /// The stand-off the robot holds from the target: a distance behind it along its path (m,
    /// for a reference of constant speed) and an offset to its left (m; negative: right).
    pub standoff: [T; 2],
    /// A state filter between the sensors and the controller, if any.
    pub estimator: Option<Estimator<T>>,
    /// Disturbance torque.
    pub disturbance: Disturbance<T>,
    /// Command bound (a failed run beyond it).
    pub command_bound: Option<CommandBound<T>>,
    /// Metric thresholds.
    pub thresholds: Thresholds<T>,
}

/// The most integration steps one run may take (10^8 steps: a trace of that would be gigabytes).
pub const MAX_STEPS: f64 = 1e8;

impl<T: Real> Scenario<T> {
    /// The paper's scenario: Table 1 robot from `(6, 2, pi)` at rest, the circle of eq. 27,
    /// interception heading, sliding mode with Table 3's gains, dynamic plant with `K = 50`,
    /// RK4 at 1 ms for 10 s.
    pub fn paper() -> Self {
        Self {
            model: RobotParams::paper(),
            plant: RobotParams::paper(),
            plant_kind: PlantKind::Dynamic,
            velocity_loop: VelocityLoop::default(),
            limits: Limits::default(),
            initial_pose: Pose::new(
                T::lit(crate::paper::INITIAL_POSE[0]),
                T::lit(crate::paper::INITIAL_POSE[1]),
                T::PI,
            ),
            initial_velocity: Velocity::default(),
            reference: Reference::Analytic(AnalyticTrajectory::Circle(Circle::paper())),
            strategy: HeadingStrategy::intercept(),
            controller: Controller::sliding_mode(),
            rate_source: RateSource::Reference,
            dt: T::lit(crate::paper::STEP_S),
            horizon: T::lit(crate::paper::HORIZON_S),
            control_every: 1,
            latency_ticks: 0,
            noise: None,
            encoder_counts: None,
            target_sensing: None,
            standoff: [T::ZERO; 2],
            estimator: None,
            disturbance: Disturbance::None,
            command_bound: None,
            thresholds: Thresholds::default(),
        }
    }

    /// The closed loop this scenario runs ([`crate::closed_loop::ClosedLoop`]), from its start.
    pub fn loop_config(&self) -> crate::closed_loop::LoopConfig<T> {
        crate::closed_loop::LoopConfig {
            model: self.model,
            plant: self.plant,
            plant_kind: self.plant_kind,
            velocity_loop: self.velocity_loop,
            limits: self.limits,
            initial: crate::DynamicState { pose: self.initial_pose, velocity: self.initial_velocity },
            strategy: self.strategy,
            controller: self.controller,
            rate_source: self.rate_source,
            dt: self.dt,
            steps: self.steps(),
            control_every: self.control_every,
            latency_ticks: self.latency_ticks,
            command_bound: self.command_bound,
            thresholds: self.thresholds,
        }
    }

    /// The number of integration steps, `round(horizon / dt)`.
    pub fn steps(&self) -> usize {
        let n = (self.horizon / self.dt).to_f64().round();
        if (0.0..=MAX_STEPS).contains(&n) {
            n as usize
        } else {
            0
        }
    }

    /// Checks every value; the error names the struct field (`model.mass`, `dt`,
    /// `controller.g1`), the value and what is accepted.
    pub fn check(&self) -> Result<(), ScenarioError> {
        let dt = self.dt.to_f64();
        let horizon = self.horizon.to_f64();
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ScenarioError::new("dt", dt, "a finite time step > 0 s"));
        }
        if !(horizon > 0.0 && horizon.is_finite()) {
            return Err(ScenarioError::new("horizon", horizon, "a finite horizon > 0 s"));
        }
        if dt > horizon {
            return Err(ScenarioError::new("dt", dt, format!("at most the horizon ({horizon} s)")));
        }
        if horizon / dt > MAX_STEPS {
            return Err(ScenarioError::new(
                "horizon",
                horizon,
                format!("at most {MAX_STEPS:e} steps of dt = {dt} s (here {:.3e})", horizon / dt),
            ));
        }
        if self.control_every == 0 {
            return Err(ScenarioError::new("control_every", 0, "an integer >= 1"));
        }
        for (prefix, p) in [("model", &self.model), ("plant", &self.plant)] {
            if let Err(field) = p.check() {
                let value = match field {
                    "half_track" => p.half_track,
                    "wheel_radius" => p.wheel_radius,
                    "mass" => p.mass,
                    "platform_mass" => p.platform_mass,
                    "inertia" => p.inertia,
                    "wheel_inertia" => p.wheel_inertia,
                    _ => p.com_offset,
                };
                let accepted = match field {
                    "platform_mass" => "0 < platform_mass <= mass (kg)",
                    "wheel_inertia" => "finite and >= 0 (kg m^2)",
                    "com_offset" => "finite (m)",
                    _ => "finite and > 0",
                };
                return Err(ScenarioError::new(format!("{prefix}.{field}"), value, accepted));
            }
        }
        let pos = |field: &str, x: T, unit: &str| -> Result<(), ScenarioError> {
            if x.is_finite() && x > T::ZERO {
                Ok(())
            } else {
                Err(ScenarioError::new(field, x, format!("finite and > 0 ({unit})")))
            }
        };
        pos("velocity_loop.k_v", self.velocity_loop.k_v, "1/s")?;
        pos("velocity_loop.k_w", self.velocity_loop.k_w, "1/s")?;
        if let Some(t) = self.limits.torque {
            pos("limits.torque", t, "N m")?;
        }
        if let Some(w) = self.limits.wheel_speed {
            pos("limits.wheel_speed", w, "rad/s")?;
        }
        let p = &self.initial_pose;
        if !p.is_finite() {
            return Err(ScenarioError::new(
                "initial_pose",
                super::error::listed(&[p.x.to_f64(), p.y.to_f64(), p.theta.to_f64()]),
                "finite numbers",
            ));
        }
        if !self.initial_velocity.is_finite() {
            return Err(ScenarioError::new(
                "initial_velocity",
                super::error::listed(&[self.initial_velocity.v.to_f64(), self.initial_velocity.w.to_f64()]),
                "finite",
            ));
        }
        self.controller.check().map_err(|e| match e {
            crate::ParamError::OutOfRange { name, value, accepted } => {
                ScenarioError::new(format!("controller.{name}"), value, format!("{accepted}"))
            }
            other => ScenarioError::new("controller", other, "valid parameters"),
        })?;
        if let HeadingStrategy::Intercept(h) = &self.strategy {
            pos("strategy.min_speed", h.min_speed, "m/s")?;
            if let Some(v) = h.nominal_speed {
                pos("strategy.nominal_speed", v, "m/s")?;
            }
        }
        if let Some(n) = &self.noise {
            for (f, x) in [("noise.position", n.position), ("noise.heading", n.heading)] {
                if !(x.is_finite() && x >= T::ZERO) {
                    return Err(ScenarioError::new(f, x, "finite and >= 0"));
                }
            }
        }
        if let Some(e) = &self.estimator {
            let ok = |x: T| x.is_finite() && x >= T::ZERO;
            if !(ok(e.wheel_speed_std)
                && ok(e.torque_std)
                && ok(e.torque_fraction)
                && ok(e.radius_scale_std)
                && e.initial_std.iter().all(|s| ok(*s))
                && e.fix_every >= 1)
            {
                return Err(ScenarioError::new(
                    "estimator",
                    super::error::listed(&[e.wheel_speed_std, e.torque_std, e.torque_fraction, e.radius_scale_std].map(Real::to_f64)),
                    "finite standard deviations >= 0 and fix_every >= 1 (wheel_speed_std, torque_std, torque_fraction, radius_scale_std)",
                ));
            }
        }
        match self.disturbance {
            Disturbance::Constant { right, left } if !(right.is_finite() && left.is_finite()) => {
                return Err(ScenarioError::new(
                    "disturbance.right",
                    format!("({right}, {left})"),
                    "finite (N m)",
                ));
            }
            Disturbance::Random { std, .. } if !(std.is_finite() && std >= T::ZERO) => {
                return Err(ScenarioError::new("disturbance.std", std, "finite and >= 0 (N m)"));
            }
            _ => {}
        }
        if let Some(b) = &self.command_bound {
            pos("command_bound.v", b.v, "m/s")?;
            pos("command_bound.w", b.w, "rad/s")?;
        }
        self.check_robot_side(&pos)?;
        pos("thresholds.position", self.thresholds.position, "m")?;
        pos("thresholds.heading", self.thresholds.heading, "rad")?;
        pos("thresholds.reach_radius", self.thresholds.reach_radius, "m")?;
        self.reference.check()?;
        self.check_standoff()?;
        self.check_reachable()
    }

    /// A robot whose speed limits are below the reference's own speed or turn rate can never
    /// keep up: refused before any run, with both values (the reference sampled over the
    /// horizon, 200 times).
    fn check_reachable(&self) -> Result<(), ScenarioError> {
        use crate::trajectory::Trajectory;
        let m = &self.limits.motion;
        if m.v.is_none() && m.w.is_none() {
            return Ok(());
        }
        let path = crate::trajectory::Standoff {
            path: &self.reference,
            delay: self.standoff_delay(),
            lateral: self.standoff[1],
        };
        let (mut v, mut w) = ((T::ZERO, T::ZERO), (T::ZERO, T::ZERO));
        for k in 0..=200u32 {
            let t = self.horizon * T::lit(f64::from(k) / 200.0);
            let s = path.sample(t);
            if s.v.abs() > v.0 {
                v = (s.v.abs(), t);
            }
            if s.w.abs() > w.0 {
                w = (s.w.abs(), t);
            }
        }
        for (field, limit, (peak, at), unit, what) in
            [("limits.motion.v", m.v, v, "m/s", "speed"), ("limits.motion.w", m.w, w, "rad/s", "turn rate")]
        {
            if let Some(limit) = limit.filter(|l| *l < peak) {
                let accepted = format!(
                    "at least the reference's {what}, {} {unit} at t = {} s: below it the robot cannot keep up",
                    crate::spec::Num(peak.to_f64()),
                    crate::spec::Num(at.to_f64())
                );
                return Err(ScenarioError::new(field, limit, accepted));
            }
        }
        Ok(())
    }

    /// The plant's loop, limits, latency and sensors. A dynamic plant's velocity loop runs at
    /// every integration step: `v_k+1 = v_k + K dt (v_c - v_k)` is deadbeat at `K dt = 1`,
    /// overshoots beyond and diverges from `K dt = 2`.
    fn check_robot_side(
        &self,
        pos: &impl Fn(&str, T, &str) -> Result<(), ScenarioError>,
    ) -> Result<(), ScenarioError> {
        let m = &self.limits.motion;
        let tau = self.target_sensing.map(|s| s.filter_time_constant);
        for (f, x, unit) in [
            ("limits.motion.v", m.v, "m/s"),
            ("limits.motion.w", m.w, "rad/s"),
            ("limits.motion.accel", m.accel, "m/s^2"),
            ("limits.motion.alpha", m.alpha, "rad/s^2"),
            ("target_sensing.filter_time_constant", tau, "s"),
        ] {
            if let Some(x) = x {
                pos(f, x, unit)?;
            }
        }
        // A servo's K is 1 / its time constant, which the step must resolve: the same bound.
        if self.plant_kind != PlantKind::Kinematic {
            for (f, k) in
                [("velocity_loop.k_v", self.velocity_loop.k_v), ("velocity_loop.k_w", self.velocity_loop.k_w)]
            {
                if k * self.dt > T::ONE {
                    let accepted = format!(
                        "K dt <= 1 (dt = {} s): the plant's velocity loop runs at every step",
                        self.dt
                    );
                    return Err(ScenarioError::new(f, k, accepted));
                }
            }
        }
        if self.latency_ticks > crate::closed_loop::MAX_LATENCY_TICKS {
            let accepted = format!("0 to {} control ticks", crate::closed_loop::MAX_LATENCY_TICKS);
            return Err(ScenarioError::new("latency_ticks", self.latency_ticks, accepted));
        }
        if self.encoder_counts == Some(0) {
            return Err(ScenarioError::new("encoder_counts", 0, "at least 1 count per revolution"));
        }
        if let Some(s) = &self.target_sensing {
            for (f, x) in [
                ("target_sensing.position_std", s.position_std),
                ("target_sensing.heading_std", s.heading_std),
            ] {
                if !(x.is_finite() && x >= T::ZERO) {
                    return Err(ScenarioError::new(f, x, "finite and >= 0"));
                }
            }
        }
        Ok(())
    }

    /// A stand-off behind needs a path of constant speed; one to the side of a circle stays
    /// inside its radius (beyond it the point would run backwards).
    fn check_standoff(&self) -> Result<(), ScenarioError> {
        let [behind, lateral] = self.standoff;
        if !(behind.is_finite() && behind >= T::ZERO) {
            return Err(ScenarioError::new("standoff.behind", behind, "finite and >= 0 (m)"));
        }
        if !lateral.is_finite() {
            return Err(ScenarioError::new("standoff.lateral", lateral, "finite (m)"));
        }
        if behind > T::ZERO && self.reference.constant_speed().is_none_or(|v| v == T::ZERO) {
            let kind = self.reference.kind();
            let accepted = format!("0 for this reference: a distance behind needs a moving reference of constant speed (circle, line), not {kind}");
            return Err(ScenarioError::new("standoff.behind", behind, accepted));
        }
        if let Reference::Analytic(AnalyticTrajectory::Circle(c)) = &self.reference {
            if lateral.abs() >= c.radius {
                let accepted = format!(
                    "less than the circle's radius ({} m) in magnitude",
                    crate::spec::Num(c.radius.to_f64())
                );
                return Err(ScenarioError::new("standoff.lateral", lateral, accepted));
            }
        }
        Ok(())
    }

    /// The delay (s) that puts the stand-off's distance behind the target along its path.
    pub fn standoff_delay(&self) -> T {
        match self.reference.constant_speed() {
            Some(v) if v != T::ZERO => self.standoff[0] / v.abs(),
            _ => T::ZERO,
        }
    }
}
