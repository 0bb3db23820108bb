//! The dynamic model with wheel torques (eq. 8, with the acceleration term the paper's first line
//! drops; docs/CONVENTIONS.md, errata):
//!
//! ```text
//! (m + 2 I_w / R^2) v' - m_c d w^2   = (T_R + T_L) / R
//! (I + 2 L^2 I_w / R^2) w' + m_c d w v = L (T_R - T_L) / R
//! ```

use super::{Pose, RobotParams, Velocity};
use crate::Real;

/// Torques on the right and left wheels (N m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Torques<T> {
    /// Right wheel torque `T_R` (N m).
    pub right: T,
    /// Left wheel torque `T_L` (N m).
    pub left: T,
}

impl<T: Real> Torques<T> {
    /// Torques from `T_R` and `T_L` (N m).
    ///
    /// ```
    /// let t = waylay_core::Torques::new(0.1_f64, -0.1);
    /// assert_eq!(t.right, 0.1);
    /// ```
    pub const fn new(right: T, left: T) -> Self {
        Self { right, left }
    }

    /// Whether both torques are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.right.is_finite() && self.left.is_finite()
    }
}

impl<T: Real> core::ops::Add for Torques<T> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::new(self.right + o.right, self.left + o.left)
    }
}

impl<T: Real> RobotParams<T> {
    /// Body accelerations `(v', w')` in m/s^2 and rad/s^2 under wheel torques, from eq. 8.
    ///
    /// ```
    /// use waylay_core::{RobotParams, Torques, Velocity};
    /// let p = RobotParams::<f64>::paper();
    /// // Equal torques of 0.0675 N m: v' = (0.135 / 0.03) / 4.5 = 1 m/s^2, no rotation.
    /// let a = p.acceleration(Velocity::new(0.0, 0.0), Torques::new(0.0675, 0.0675));
    /// assert!((a.v - 1.0).abs() < 1e-12 && a.w.abs() < 1e-12);
    /// ```
    #[inline]
    pub fn acceleration(&self, u: Velocity<T>, tau: Torques<T>) -> Velocity<T> {
        let mcd = self.platform_mass * self.com_offset;
        let force = (tau.right + tau.left) / self.wheel_radius;
        let moment = self.half_track * (tau.right - tau.left) / self.wheel_radius;
        Velocity {
            v: (force + mcd * u.w.sq()) / self.effective_mass(),
            w: (moment - mcd * u.w * u.v) / self.effective_inertia(),
        }
    }

    /// The wheel torques (N m) that give body accelerations `accel` (m/s^2, rad/s^2) at body
    /// velocity `u`: eq. 8 solved for `(T_R, T_L)`, the inverse of [`RobotParams::acceleration`].
    ///
    /// ```
    /// use waylay_core::{RobotParams, Velocity};
    /// let p = RobotParams::<f64>::paper();
    /// let t = p.torques_for(Velocity::new(1.0, 0.5), Velocity::new(1.0, 0.0));
    /// assert!((t.right - 0.0675).abs() < 1e-12 && (t.left - 0.0675).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn torques_for(&self, u: Velocity<T>, accel: Velocity<T>) -> Torques<T> {
        let mcd = self.platform_mass * self.com_offset;
        let sum = self.wheel_radius * (self.effective_mass() * accel.v - mcd * u.w.sq());
        let diff =
            self.wheel_radius * (self.effective_inertia() * accel.w + mcd * u.w * u.v) / self.half_track;
        Torques { right: (sum + diff) * T::HALF, left: (sum - diff) * T::HALF }
    }
}

/// State of the dynamic plant: pose (m, m, rad) and body velocity (m/s, rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct DynamicState<T> {
    /// Pose in the world frame.
    pub pose: Pose<T>,
    /// Body velocity.
    pub velocity: Velocity<T>,
}

impl<T: Real> DynamicState<T> {
    /// The time derivative of the state under torques `tau` (N m): eq. 1 for the pose and eq. 8
    /// for the velocity. The result's `pose` holds `(x', y', theta')` and its `velocity` holds
    /// `(v', w')`.
    ///
    /// ```
    /// use waylay_core::{DynamicState, Pose, RobotParams, Torques, Velocity};
    /// let s = DynamicState { pose: Pose::new(0.0_f64, 0.0, 0.0), velocity: Velocity::new(1.0, 0.0) };
    /// let d = s.derivative(&RobotParams::paper(), Torques::default());
    /// assert_eq!((d.pose.x, d.velocity.v), (1.0, 0.0));
    /// ```
    #[inline]
    pub fn derivative(&self, params: &RobotParams<T>, tau: Torques<T>) -> DynamicState<T> {
        self.derivative_with(self.pose.theta.sin_cos(), params, tau)
    }

    /// [`DynamicState::derivative`] with `(sin theta, cos theta)` of its heading already computed
    /// ([`Pose::derivative_with`]).
    #[inline]
    pub fn derivative_with(
        &self,
        sin_cos: (T, T),
        params: &RobotParams<T>,
        tau: Torques<T>,
    ) -> DynamicState<T> {
        DynamicState {
            pose: Pose::derivative_with(sin_cos, self.velocity),
            velocity: params.acceleration(self.velocity, tau),
        }
    }

    /// `self + h * d`, component-wise (an RK4 stage).
    #[inline]
    pub fn add_scaled(&self, d: &DynamicState<T>, h: T) -> DynamicState<T> {
        DynamicState {
            pose: Pose::new(
                self.pose.x + h * d.pose.x,
                self.pose.y + h * d.pose.y,
                self.pose.theta + h * d.pose.theta,
            ),
            velocity: Velocity::new(self.velocity.v + h * d.velocity.v, self.velocity.w + h * d.velocity.w),
        }
    }

    /// One classical fourth-order Runge-Kutta step of `h` seconds with the torques held
    /// (zero-order hold, docs/CONVENTIONS.md, convention 2).
    ///
    /// ```
    /// use waylay_core::{DynamicState, RobotParams, Torques};
    /// let p = RobotParams::<f64>::paper();
    /// let s = DynamicState::default().rk4_step(&p, Torques::new(0.0675, 0.0675), 0.5);
    /// assert!((s.velocity.v - 0.5).abs() < 1e-12 && (s.pose.x - 0.125).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn rk4_step(&self, params: &RobotParams<T>, tau: Torques<T>, h: T) -> DynamicState<T> {
        self.rk4_step_with(self.pose.theta.sin_cos(), params, tau, h)
    }

    /// One classical fourth-order Runge-Kutta step of `h` seconds of the state whose time
    /// derivative is `f` (its `pose` holding `(x', y', theta')`, its `velocity` `(v', w')`).
    #[inline]
    pub fn rk4_with(&self, h: T, f: impl Fn(&DynamicState<T>) -> DynamicState<T>) -> DynamicState<T> {
        self.rk4_from(h, f(self), f)
    }

    /// [`DynamicState::rk4_with`] from its first stage `k1 = f(self)` already computed (with
    /// the sine and cosine of the heading a closed-loop step shares with its posture error).
    #[inline]
    pub fn rk4_from(
        &self,
        h: T,
        k1: DynamicState<T>,
        f: impl Fn(&DynamicState<T>) -> DynamicState<T>,
    ) -> DynamicState<T> {
        let half = h * T::HALF;
        let k2 = f(&self.add_scaled(&k1, half));
        let k3 = f(&self.add_scaled(&k2, half));
        let k4 = f(&self.add_scaled(&k3, h));
        let sixth = h / T::lit(6.0);
        let combine = |a: T, b: T, c: T, d: T| sixth * (a + T::TWO * (b + c) + d);
        DynamicState {
            pose: Pose::new(
                self.pose.x + combine(k1.pose.x, k2.pose.x, k3.pose.x, k4.pose.x),
                self.pose.y + combine(k1.pose.y, k2.pose.y, k3.pose.y, k4.pose.y),
                self.pose.theta + combine(k1.pose.theta, k2.pose.theta, k3.pose.theta, k4.pose.theta),
            ),
            velocity: Velocity::new(
                self.velocity.v + combine(k1.velocity.v, k2.velocity.v, k3.velocity.v, k4.velocity.v),
                self.velocity.w + combine(k1.velocity.w, k2.velocity.w, k3.velocity.w, k4.velocity.w),
            ),
        }
    }

    /// [`DynamicState::rk4_step`] from `(sin theta, cos theta)` of its heading already
    /// computed, the same stages in the same arithmetic (so the same bits), ordered as eq. 8
    /// allows: the velocity's stages depend on the velocity alone, so they come first, and the
    /// headings' sines and cosines, which need nothing else, are taken one after another.
    #[inline]
    pub fn rk4_step_with(&self, sin_cos: (T, T), params: &RobotParams<T>, tau: Torques<T>, h: T) -> Self {
        let half = h * T::HALF;
        let (p, u) = (self.pose, self.velocity);
        let at = |base: T, rate: T, step: T| base + step * rate;
        let a1 = params.acceleration(u, tau);
        let u2 = Velocity::new(at(u.v, a1.v, half), at(u.w, a1.w, half));
        let a2 = params.acceleration(u2, tau);
        let u3 = Velocity::new(at(u.v, a2.v, half), at(u.w, a2.w, half));
        let a3 = params.acceleration(u3, tau);
        let u4 = Velocity::new(at(u.v, a3.v, h), at(u.w, a3.w, h));
        let a4 = params.acceleration(u4, tau);
        let (s2, c2) = at(p.theta, u.w, half).sin_cos();
        let (s3, c3) = at(p.theta, u2.w, half).sin_cos();
        let (s4, c4) = at(p.theta, u3.w, h).sin_cos();
        let (s1, c1) = sin_cos;
        let sixth = h / T::lit(6.0);
        let combine = |a: T, b: T, c: T, d: T| sixth * (a + T::TWO * (b + c) + d);
        DynamicState {
            pose: Pose::new(
                p.x + combine(u.v * c1, u2.v * c2, u3.v * c3, u4.v * c4),
                p.y + combine(u.v * s1, u2.v * s2, u3.v * s3, u4.v * s4),
                p.theta + combine(u.w, u2.w, u3.w, u4.w),
            ),
            velocity: Velocity::new(
                u.v + combine(a1.v, a2.v, a3.v, a4.v),
                u.w + combine(a1.w, a2.w, a3.w, a4.w),
            ),
        }
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.pose.is_finite() && self.velocity.is_finite()
    }
}

impl<T: Real> Pose<T> {
    /// One RK4 step of `h` seconds of the unicycle kinematics (eq. 1) with the body velocity held
    /// (the ideal kinematic plant).
    ///
    /// ```
    /// use waylay_core::{Pose, Velocity};
    /// let p = Pose::new(0.0_f64, 0.0, 0.0).rk4_step(Velocity::new(1.0, 0.0), 0.1);
    /// assert!((p.x - 0.1).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn rk4_step(&self, u: Velocity<T>, h: T) -> Pose<T> {
        self.rk4_step_with(self.theta.sin_cos(), u, h)
    }

    /// [`Pose::rk4_step`] with `(sin theta, cos theta)` of this pose already computed.
    #[inline]
    pub fn rk4_step_with(&self, sin_cos: (T, T), u: Velocity<T>, h: T) -> Pose<T> {
        let half = h * T::HALF;
        let stage =
            |p: &Pose<T>, d: &Pose<T>, s: T| Pose::new(p.x + s * d.x, p.y + s * d.y, p.theta + s * d.theta);
        let k1 = Self::derivative_with(sin_cos, u);
        let k2 = stage(self, &k1, half).derivative(u);
        // The derivative depends on the heading alone, and the second and third stages' headings
        // are the same, `theta + h w / 2`: so are their derivatives.
        let k3 = k2;
        let k4 = stage(self, &k3, h).derivative(u);
        let sixth = h / T::lit(6.0);
        Pose::new(
            self.x + sixth * (k1.x + T::TWO * (k2.x + k3.x) + k4.x),
            self.y + sixth * (k1.y + T::TWO * (k2.y + k3.y) + k4.y),
            self.theta + sixth * (k1.theta + T::TWO * (k2.theta + k3.theta) + k4.theta),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torques_invert_acceleration_with_offset_and_wheel_inertia() {
        let p = RobotParams {
            com_offset: 0.05,
            wheel_inertia: 0.002,
            platform_mass: 4.0,
            ..RobotParams::<f64>::paper()
        };
        let u = Velocity::new(1.2, -0.7);
        let a = Velocity::new(0.4, 2.5);
        let back = p.acceleration(u, p.torques_for(u, a));
        assert!((back.v - a.v).abs() < 1e-12 && (back.w - a.w).abs() < 1e-12);
    }

    #[test]
    fn rotation_by_opposite_torques() {
        // T_R = -T_L = 0.1: w' = L (0.2) / R / I = 0.15 * 0.2 / 0.03 / 3 = 1/3 rad/s^2.
        let p = RobotParams::<f64>::paper();
        let a = p.acceleration(Velocity::default(), Torques::new(0.1, -0.1));
        assert!(a.v.abs() < 1e-15);
        assert!((a.w - 1.0 / 3.0).abs() < 1e-12);
    }
}
