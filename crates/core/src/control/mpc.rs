//! Linear model-predictive tracking (Kühne, Lages and da Silva 2004): the posture error of eq. 7
//! linearised about the reference, a quadratic cost over a horizon, and bounds on the command and
//! its rate, solved as a QP at every MPC period by a dual active-set method (with the `mpc`
//! feature).

use super::params::law_params;
use super::{ControlInput, ControlOutput, KinematicController};
use crate::spec::{spec, Accepted};
use crate::{Real, Velocity};

/// Longest horizon (control periods).
pub const MAX_HORIZON: usize = 30;

/// Bounds on the command (`None`: unbounded): speeds and their rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CommandLimits<T> {
    /// Largest `|v_c|` (m/s).
    pub v: Option<T>,
    /// Largest `|w_c|` (rad/s).
    pub w: Option<T>,
    /// Largest `|v_c'|` (m/s^2).
    pub accel: Option<T>,
    /// Largest `|w_c'|` (rad/s^2).
    pub alpha: Option<T>,
}

impl<T: Real> CommandLimits<T> {
    /// These bounds, each taken from `other` where this one has none.
    pub fn or(self, other: Self) -> Self {
        Self {
            v: self.v.or(other.v),
            w: self.w.or(other.w),
            accel: self.accel.or(other.accel),
            alpha: self.alpha.or(other.alpha),
        }
    }

    /// The bounds a robot's actuators set, each where this one has none: `|v| <= w_max R`,
    /// `|w| <= w_max R / L` from the wheel-speed limit `w_max` (rad/s), and
    /// `|v'| <= 2 T_max / (m R)`, `|w'| <= 2 L T_max / (R I)` from the torque limit `T_max`
    /// (N m), with the model's `R`, `L`, `m`, `I`.
    ///
    /// ```
    /// use waylay_core::{CommandLimits, RobotParams};
    /// let l = CommandLimits::<f64>::default().or_robot(&RobotParams::paper(), Some(1.0), Some(70.0));
    /// // 70 rad/s on 3 cm wheels: 2.1 m/s; 1 N m on 4.5 kg: 14.8 m/s^2; on 3 kg m^2: 3.33 rad/s^2.
    /// assert!((l.v.unwrap() - 2.1).abs() < 1e-12 && (l.alpha.unwrap() - 1.0 / 0.3).abs() < 1e-12);
    /// ```
    pub fn or_robot(self, robot: &crate::RobotParams<T>, torque: Option<T>, wheel_speed: Option<T>) -> Self {
        let (r, l) = (robot.wheel_radius, robot.half_track);
        Self {
            v: self.v.or(wheel_speed.map(|s| s * r)),
            w: self.w.or(wheel_speed.map(|s| s * r / l)),
            accel: self.accel.or(torque.map(|t| T::TWO * t / (robot.mass * r))),
            alpha: self.alpha.or(torque.map(|t| T::TWO * l * t / (r * robot.inertia))),
        }
    }
}

/// The MPC law. With the error `e = (x_e, y_e, theta_e)` and the input `u = (v_c - v_d, w_c - w_d)`,
/// eq. 7 linearised about `e = 0, u = 0` and discretised over the control period `T` is
/// `e+ = A e + B u`, `A = I + T [[0, w_d, 0], [-w_d, 0, v_d], [0, 0, 0]]`, `B = T [[-1, 0], [0, 0],
/// [0, -1]]`, with `v_d` and `w_d` held over the horizon (the model is re-linearised at each
/// solve). The MPC runs at its own period `T` (`period`, 50 Hz by default, as MPC commonly runs
/// at 20-100 Hz), whatever the control loop's rate: between solves it holds its command. Each
/// solve minimises `sum_k=1..N e_k' Q e_k + sum_k=0..N-1 u_k' R u_k` subject to the bounds on
/// `v_c`, `w_c` and on their change per period (from the previous command), and applies `u_0`.
/// Without bounds the minimiser is the linear feedback `u_0 = K e`; with them the QP is solved
/// by Goldfarb and Idnani's dual active-set method from a factorisation of the cost's Hessian,
/// which depends on `v_d`, `w_d`, `T`, `N`, `Q` and `R` only and is kept while they stay (a
/// thread's last one, with `std`). When the QP has no solution
/// (or without the `mpc` feature) the command is the feed-forward `(v_d cos theta_e, w_d)`
/// clipped to the bounds, and [`ControlOutput::fallback`] is set.
///
/// ```
/// use waylay_core::{ControlInput, KinematicController, ModelPredictive, PostureError};
/// let mut c = ModelPredictive::<f64>::default();
/// // On the reference: nothing to correct, the command is the reference's.
/// let out = c.update(&ControlInput { error: PostureError::default(), v_d: 4.0, w_d: 1.0, dt: 0.001 });
/// assert!((out.command.v - 4.0).abs() < 1e-3 && (out.command.w - 1.0).abs() < 1e-3 && !out.fallback);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelPredictive<T> {
    /// Horizon `N` (MPC periods), 1 to [`MAX_HORIZON`].
    pub horizon: T,
    /// The MPC's own period `T` (s): it solves every `T` and holds its command in between.
    pub period: T,
    /// Weights of `x_e` (1/m^2), `y_e` (1/m^2) and `theta_e` (1/rad^2): `Q = diag(q)`.
    pub q: [T; 3],
    /// Weights of the speed deviations `(v_c - v_d, w_c - w_d)`: `R = diag(r)` (s^2/m^2, s^2/rad^2).
    pub r: [T; 2],
    /// Bounds on the command.
    pub limits: CommandLimits<T>,
    /// Without bounds the law is the linear feedback `u_0 = K e`: `K` (2 x 3), with the bits of
    /// the horizon, period, `v_d`, `w_d`, `Q` and `R` it was computed for.
    feedback: Option<([u64; 9], [[f64; 3]; 2])>,
    last: Option<Velocity<T>>,
    since: T,
}

/// The defaults: horizon (periods), period (s), `Q`'s diagonal, `R`'s diagonal.
const HORIZON: f64 = 20.0;
const PERIOD: f64 = 0.02;
const Q: [f64; 3] = [10.0, 10.0, 1.0];
const R: [f64; 2] = [0.1, 0.1];

impl<T: Real> Default for ModelPredictive<T> {
    /// `N = 20` periods of `T = 0.02` s (50 Hz, a 0.4 s horizon), `Q = diag(10, 10, 1)`,
    /// `R = diag(0.1, 0.1)`, unbounded.
    fn default() -> Self {
        Self {
            horizon: T::lit(HORIZON),
            period: T::lit(PERIOD),
            q: Q.map(T::lit),
            r: R.map(T::lit),
            limits: CommandLimits::default(),
            feedback: None,
            last: None,
            since: T::ZERO,
        }
    }
}

law_params! {
    /// The MPC's parameters.
    ModelPredictive, "mpc" {
        spec(
            "horizon",
            "",
            Some(HORIZON),
            Accepted::Between(1.0, MAX_HORIZON as f64),
            [1.0, 30.0],
            "horizon N in MPC periods (rounded)",
        ) => |c| Some(c.horizon), |c, v| c.horizon = v;
        spec(
            "period",
            "s",
            Some(PERIOD),
            Accepted::Between(1e-4, 1.0),
            [0.005, 0.1],
            "the MPC's own period T: it solves every T (50 Hz by default) and holds its command between",
        ) => |c| Some(c.period), |c, v| c.period = v;
        spec(
            "q_x",
            "1/m^2",
            Some(Q[0]),
            Accepted::NonNegative,
            [0.0, 100.0],
            "weight of x_e^2 in the cost (Q)",
        ) => |c| Some(c.q[0]), |c, v| c.q[0] = v;
        spec("q_y", "1/m^2", Some(Q[1]), Accepted::NonNegative, [0.0, 100.0], "weight of y_e^2 (Q)") => |c| Some(c.q[1]), |c, v| c.q[1] = v;
        spec(
            "q_theta",
            "1/rad^2",
            Some(Q[2]),
            Accepted::NonNegative,
            [0.0, 100.0],
            "weight of theta_e^2 (Q)",
        ) => |c| Some(c.q[2]), |c, v| c.q[2] = v;
        spec("r_v", "s^2/m^2", Some(R[0]), Accepted::Positive, [0.001, 10.0], "weight of (v_c - v_d)^2 (R)") => |c| Some(c.r[0]), |c, v| c.r[0] = v;
        spec(
            "r_w",
            "s^2/rad^2",
            Some(R[1]),
            Accepted::Positive,
            [0.001, 10.0],
            "weight of (w_c - w_d)^2 (R)",
        ) => |c| Some(c.r[1]), |c, v| c.r[1] = v;
        spec(
            "v_max",
            "m/s",
            None,
            Accepted::Magnitude,
            [0.1, 20.0],
            "largest |v_c|; default: the wheel-speed limit times R, none without",
        ) => |c| c.limits.v, |c, v| c.limits.v = Some(v);
        spec(
            "w_max",
            "rad/s",
            None,
            Accepted::Magnitude,
            [0.1, 100.0],
            "largest |w_c|; default: the wheel-speed limit times R / L",
        ) => |c| c.limits.w, |c, v| c.limits.w = Some(v);
        spec(
            "accel_max",
            "m/s^2",
            None,
            Accepted::Magnitude,
            [0.1, 100.0],
            "largest |v_c'|; default: 2 T_max / (m R) from the torque limit",
        ) => |c| c.limits.accel, |c, v| c.limits.accel = Some(v);
        spec(
            "alpha_max",
            "rad/s^2",
            None,
            Accepted::Magnitude,
            [0.1, 500.0],
            "largest |w_c'|; default: 2 L T_max / (R I) from the torque limit",
        ) => |c| c.limits.alpha, |c, v| c.limits.alpha = Some(v);
    }
    aliases {}
    invariants |_| Ok(())
}

impl<T: Real> ModelPredictive<T> {
    /// The horizon as a count of periods, 1 to [`MAX_HORIZON`].
    pub fn steps(&self) -> usize {
        let n = libm::round(self.horizon.to_f64());
        if n.is_finite() {
            (n.max(1.0) as usize).min(MAX_HORIZON)
        } else {
            1
        }
    }

    /// The fallback: the feed-forward, clipped to the bounds.
    fn fallback(&self, input: &ControlInput<T>) -> Velocity<T> {
        let ff = Velocity::new(input.v_d * input.error.theta.cos(), input.w_d);
        self.clip(ff, input.dt)
    }

    /// `u` within the speed bounds and within one period's change from the last command.
    fn clip(&self, u: Velocity<T>, dt: T) -> Velocity<T> {
        let l = &self.limits;
        let within = |x: T, b: Option<T>| b.map_or(x, |b| x.max(-b).min(b));
        let near = |x: T, prev: Option<T>, rate: Option<T>| match (prev, rate) {
            (Some(p), Some(r)) => x.max(p - r * dt).min(p + r * dt),
            _ => x,
        };
        let v = within(near(u.v, self.last.map(|p| p.v), l.accel), l.v);
        let w = within(near(u.w, self.last.map(|p| p.w), l.alpha), l.w);
        Velocity::new(v, w)
    }
}

impl<T: Real> KinematicController<T> for ModelPredictive<T> {
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        let feedforward = Velocity::new(input.v_d, input.w_d);
        let output = |command: Velocity<T>, fallback| ControlOutput {
            command,
            feedforward,
            feedback: Velocity::new(command.v - feedforward.v, command.w - feedforward.w),
            guarded: false,
            fallback,
        };
        // Between solves, hold (half a loop period of slack, so that a period that is a whole
        // number of loop periods solves on time).
        if let Some(held) = self.last {
            if self.since + input.dt * T::HALF < self.period {
                self.since += input.dt;
                return output(held, false);
            }
        }
        let at_period = ControlInput { dt: self.period, ..*input };
        let (command, fallback) = match solve(self, &at_period) {
            Some(u) => (self.clip(u, self.period), false),
            None => (self.fallback(&at_period), true),
        };
        self.last = Some(command);
        self.since = input.dt;
        output(command, fallback)
    }
    fn reset(&mut self) {
        self.feedback = None;
        self.last = None;
        self.since = T::ZERO;
    }
}

#[cfg(not(feature = "mpc"))]
fn solve<T: Real>(_: &mut ModelPredictive<T>, _: &ControlInput<T>) -> Option<Velocity<T>> {
    None
}

#[cfg(feature = "mpc")]
fn solve<T: Real>(c: &mut ModelPredictive<T>, input: &ControlInput<T>) -> Option<Velocity<T>> {
    qp::solve(c, input)
}

#[cfg(feature = "mpc")]
mod dual;
#[cfg(feature = "mpc")]
mod qp;
