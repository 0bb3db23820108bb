//! A scenario: robot, plant, reference, strategy, controller and simulation settings.

use super::{Field, Reference, ScenarioError, TargetSensing};
use crate::closed_loop::{LoopConfig, PlantKind, MAX_STEPS};
use crate::trajectory::{AnalyticTrajectory, Circle};
use crate::{Accepted, HeadingStrategy, Parameters, Real};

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

/// Everything one run of the simulator needs: the closed loop (robot, plant, limits, start,
/// heading, controller, step and horizon) and what the simulator adds to it (the reference, the
/// sensors' noise, a state filter, disturbances).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario<T> {
    /// The closed loop this scenario runs ([`crate::closed_loop::ClosedLoop`]), from its start.
    pub closed_loop: LoopConfig<T>,
    /// The reference trajectory.
    pub reference: Reference<T>,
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
}

impl<T: Real> Scenario<T> {
    /// The paper's scenario: its closed loop ([`LoopConfig::paper`]: Table 1 robot from
    /// `(6, 2, pi)` at rest, interception heading, sliding mode with Table 3's gains, dynamic
    /// plant with `K = 50`, RK4 at 1 ms for 10 s) on the circle of eq. 27, without noise.
    pub fn paper() -> Self {
        Self {
            closed_loop: LoopConfig::paper(),
            reference: Reference::Analytic(AnalyticTrajectory::Circle(Circle::paper())),
            noise: None,
            encoder_counts: None,
            target_sensing: None,
            standoff: [T::ZERO; 2],
            estimator: None,
            disturbance: Disturbance::None,
        }
    }

    /// The number of integration steps, `round(horizon / dt)` ([`LoopConfig::steps`]).
    pub fn steps(&self) -> usize {
        self.closed_loop.steps()
    }

    /// Checks every value; the error names the struct field (`model.mass`, `dt`,
    /// `controller.g1`), the value and what is accepted.
    pub fn check(&self) -> Result<(), ScenarioError> {
        self.check_time()?;
        self.check_robots()?;
        self.check_start_and_laws()?;
        self.check_sensing()?;
        let c = &self.closed_loop;
        if let Some(b) = &c.command_bound {
            for (f, x, unit) in [(Field::CommandBoundV, b.v, "m/s"), (Field::CommandBoundW, b.w, "rad/s")] {
                // `MAX` bounds nothing (as `CommandBound` documents): the other was given alone.
                if x != T::MAX {
                    positive(f, x, unit)?;
                }
            }
        }
        self.check_robot_side()?;
        positive(Field::PositionThreshold, c.thresholds.position, "m")?;
        positive(Field::HeadingThreshold, c.thresholds.heading, "rad")?;
        positive(Field::ReachRadius, c.thresholds.reach_radius, "m")?;
        self.reference.check()?;
        self.check_standoff()?;
        self.check_reachable()
    }

    /// The step, the horizon and the control period.
    fn check_time(&self) -> Result<(), ScenarioError> {
        let dt = self.closed_loop.dt.to_f64();
        let horizon = self.closed_loop.horizon.to_f64();
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(ScenarioError::new(Field::Dt, dt, "a finite time step > 0 s"));
        }
        if !(horizon > 0.0 && horizon.is_finite()) {
            return Err(ScenarioError::new(Field::Horizon, horizon, "a finite horizon > 0 s"));
        }
        if dt > horizon {
            return Err(ScenarioError::new(Field::Dt, dt, format!("at most the horizon ({horizon} s)")));
        }
        if horizon / dt > MAX_STEPS {
            return Err(ScenarioError::new(
                Field::Horizon,
                horizon,
                format!("at most {MAX_STEPS:e} steps of dt = {dt} s (here {:.3e})", horizon / dt),
            ));
        }
        if self.closed_loop.control_every == 0 {
            return Err(ScenarioError::new(Field::ControlEvery, 0, "an integer >= 1"));
        }
        Ok(())
    }

    /// The controller's model and the plant: each parameter of Table 1.
    fn check_robots(&self) -> Result<(), ScenarioError> {
        let robots: [(fn(_) -> Field, _); 2] =
            [(Field::Model, &self.closed_loop.model), (Field::Plant, &self.closed_loop.plant)];
        for (of, p) in robots {
            if let Err(field) = p.check() {
                return Err(ScenarioError::new(of(field), field.of(p), format!("{}", field.describe())));
            }
        }
        Ok(())
    }

    /// The velocity loop, the torque and wheel-speed limits, the start, the controller and the
    /// heading.
    fn check_start_and_laws(&self) -> Result<(), ScenarioError> {
        let c = &self.closed_loop;
        positive(Field::VelocityGainV, c.velocity_loop.k_v, "1/s")?;
        positive(Field::VelocityGainW, c.velocity_loop.k_w, "1/s")?;
        if let Some(t) = c.limits.torque {
            positive(Field::TorqueLimit, t, "N m")?;
        }
        if let Some(w) = c.limits.wheel_speed {
            positive(Field::WheelSpeedLimit, w, "rad/s")?;
        }
        let (p, v) = (&c.initial.pose, &c.initial.velocity);
        let pose = [p.x.to_f64(), p.y.to_f64(), p.theta.to_f64()];
        super::error::signed_magnitudes(Field::InitialPose, &pose)?;
        super::error::signed_magnitudes(Field::InitialVelocity, &[v.v.to_f64(), v.w.to_f64()])?;
        c.controller.check().map_err(|e| match e {
            crate::ParamError::OutOfRange { name, value, accepted } => {
                ScenarioError::new(Field::ControllerParam(name), value, format!("{accepted}"))
            }
            other => ScenarioError::new(Field::Controller, other, "valid parameters"),
        })?;
        if let HeadingStrategy::Intercept(h) = &c.strategy {
            positive(Field::MinSpeed, h.min_speed, "m/s")?;
            if let Some(v) = h.nominal_speed {
                positive(Field::NominalSpeed, v, "m/s")?;
            }
        }
        Ok(())
    }

    /// What the simulator adds: the noise, the state filter and the disturbance.
    fn check_sensing(&self) -> Result<(), ScenarioError> {
        let ok = |x: T| Accepted::MagnitudeOrZero.contains(x.to_f64());
        if let Some(n) = &self.noise {
            within(Field::NoisePosition, n.position, Accepted::MagnitudeOrZero, "m")?;
            within(Field::NoiseHeading, n.heading, Accepted::MagnitudeOrZero, "rad")?;
        }
        if let Some(e) = &self.estimator {
            let stds = [e.wheel_speed_std, e.torque_std, e.torque_fraction, e.radius_scale_std];
            let all_ok = |xs: &[T]| xs.iter().all(|x| ok(*x));
            if !(all_ok(&stds) && all_ok(&e.initial_std) && e.fix_every >= 1) {
                return Err(ScenarioError::new(
                    Field::Estimator,
                    super::error::listed(&stds.map(Real::to_f64)),
                    "standard deviations in [0, 1e6] and fix_every >= 1 (wheel_speed_std, torque_std, torque_fraction, radius_scale_std)",
                ));
            }
        }
        match self.disturbance {
            Disturbance::Constant { right, left } => {
                super::error::signed_magnitudes(Field::ConstantDisturbance, &[right.to_f64(), left.to_f64()])
            }
            Disturbance::Random { std, .. } => {
                within(Field::DisturbanceStd, std, Accepted::MagnitudeOrZero, "N m")
            }
            _ => Ok(()),
        }
    }

    /// A robot whose speed limits are below the reference's own speed or turn rate can never
    /// keep up: refused before any run, with both values (the reference sampled over the
    /// horizon, 200 times).
    fn check_reachable(&self) -> Result<(), ScenarioError> {
        use crate::trajectory::Trajectory;
        let m = &self.closed_loop.limits.motion;
        if m.v.is_none() && m.w.is_none() {
            return Ok(());
        }
        let path = self.standoff_path();
        let (mut v, mut w) = ((T::ZERO, T::ZERO), (T::ZERO, T::ZERO));
        for k in 0..=200u32 {
            let t = self.closed_loop.horizon * T::lit(f64::from(k) / 200.0);
            let s = path.sample(t);
            if s.v.abs() > v.0 {
                v = (s.v.abs(), t);
            }
            if s.w.abs() > w.0 {
                w = (s.w.abs(), t);
            }
        }
        for (field, limit, (peak, at), unit, what) in [
            (Field::SpeedLimit, m.v, v, "m/s", "speed"),
            (Field::TurnRateLimit, m.w, w, "rad/s", "turn rate"),
        ] {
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

    /// The plant's loop ([`crate::VelocityLoop::resolves`]), limits, latency and sensors.
    fn check_robot_side(&self) -> Result<(), ScenarioError> {
        let m = &self.closed_loop.limits.motion;
        let tau = self.target_sensing.map(|s| s.filter_time_constant);
        for (f, x, unit) in [
            (Field::SpeedLimit, m.v, "m/s"),
            (Field::TurnRateLimit, m.w, "rad/s"),
            (Field::AccelLimit, m.accel, "m/s^2"),
            (Field::AngularAccelLimit, m.alpha, "rad/s^2"),
            (Field::TargetFilterTimeConstant, tau, "s"),
        ] {
            if let Some(x) = x {
                positive(f, x, unit)?;
            }
        }
        if self.closed_loop.plant_kind != PlantKind::Kinematic {
            for (f, k) in [
                (Field::VelocityGainV, self.closed_loop.velocity_loop.k_v),
                (Field::VelocityGainW, self.closed_loop.velocity_loop.k_w),
            ] {
                if !crate::VelocityLoop::resolves(k, self.closed_loop.dt) {
                    let accepted = format!(
                        "K dt <= 1 (dt = {} s): the plant's velocity loop runs at every step",
                        self.closed_loop.dt
                    );
                    return Err(ScenarioError::new(f, k, accepted));
                }
            }
        }
        if self.closed_loop.latency_ticks > crate::closed_loop::MAX_LATENCY_TICKS {
            let accepted = format!("0 to {} control ticks", crate::closed_loop::MAX_LATENCY_TICKS);
            return Err(ScenarioError::new(Field::LatencyTicks, self.closed_loop.latency_ticks, accepted));
        }
        if self.encoder_counts == Some(0) {
            return Err(ScenarioError::new(Field::EncoderCounts, 0, "at least 1 count per revolution"));
        }
        if let Some(s) = &self.target_sensing {
            within(Field::TargetPositionStd, s.position_std, Accepted::MagnitudeOrZero, "m")?;
            within(Field::TargetHeadingStd, s.heading_std, Accepted::MagnitudeOrZero, "rad")?;
        }
        Ok(())
    }

    /// A stand-off behind needs a path of constant speed; one to the side of a circle stays
    /// inside its radius (beyond it the point would run backwards).
    fn check_standoff(&self) -> Result<(), ScenarioError> {
        let [behind, lateral] = self.standoff;
        within(Field::StandoffBehind, behind, Accepted::MagnitudeOrZero, "m")?;
        within(Field::StandoffLateral, lateral, Accepted::SignedMagnitude, "m")?;
        if behind > T::ZERO && self.reference.constant_speed().is_none_or(|v| v == T::ZERO) {
            let kind = self.reference.kind();
            let accepted = format!("0 for this reference: a distance behind needs a moving reference of constant speed (circle, line), not {kind}");
            return Err(ScenarioError::new(Field::StandoffBehind, behind, accepted));
        }
        if !self.standoff_delay().is_finite() {
            let v = self.reference.constant_speed().map_or(0.0, Real::to_f64);
            let accepted = format!(
                "0 with a reference this slow ({} m/s): it travels that far in no finite time",
                crate::spec::Num(v)
            );
            return Err(ScenarioError::new(Field::StandoffBehind, behind, accepted));
        }
        if let Reference::Analytic(AnalyticTrajectory::Circle(c)) = &self.reference {
            if lateral.abs() >= c.radius {
                let accepted = format!(
                    "less than the circle's radius ({} m) in magnitude",
                    crate::spec::Num(c.radius.to_f64())
                );
                return Err(ScenarioError::new(Field::StandoffLateral, lateral, accepted));
            }
        }
        Ok(())
    }

    /// The path the robot is to hold: the reference seen from the stand-off.
    pub fn standoff_path(&self) -> crate::trajectory::Standoff<&Reference<T>, T> {
        crate::trajectory::Standoff {
            path: &self.reference,
            delay: self.standoff_delay(),
            lateral: self.standoff[1],
        }
    }

    /// The delay (s) that puts the stand-off's distance behind the target along its path.
    pub fn standoff_delay(&self) -> T {
        match self.reference.constant_speed() {
            Some(v) if v != T::ZERO => self.standoff[0] / v.abs(),
            _ => T::ZERO,
        }
    }
}

/// `x` a positive physical magnitude ([`Accepted::Magnitude`]), or the error for `field`
/// naming its unit.
fn positive<T: Real>(field: Field, x: T, unit: &str) -> Result<(), ScenarioError> {
    within(field, x, Accepted::Magnitude, unit)
}

/// `x` within `accepted`, or the error for `field` naming its unit.
fn within<T: Real>(field: Field, x: T, accepted: Accepted, unit: &str) -> Result<(), ScenarioError> {
    if accepted.contains(x.to_f64()) {
        Ok(())
    } else {
        Err(ScenarioError::new(field, x, format!("{accepted} ({unit})")))
    }
}
