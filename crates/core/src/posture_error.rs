//! The posture error in the robot frame (eqs. 3-5) and its dynamics (eq. 7).

use crate::{wrap_angle, Pose, Real, Velocity};

/// Posture error `q_e = (x_e, y_e, theta_e)` in the robot's local frame (eqs. 3-5):
///
/// ```text
/// x_e =  cos(theta) (x_d - x) + sin(theta) (y_d - y)      (eq. 4, corrected: docs/CONVENTIONS.md)
/// y_e = -sin(theta) (x_d - x) + cos(theta) (y_d - y)
/// theta_e = wrap(theta_d - theta)                         (eqs. 17-18)
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PostureError<T> {
    /// Along-heading error `x_e` (m).
    pub x: T,
    /// Lateral error `y_e` (m).
    pub y: T,
    /// Heading error `theta_e` (rad), in [-pi, pi].
    pub theta: T,
}

impl<T: Real> PostureError<T> {
    /// The error of `robot` with respect to the desired position `(x_d, y_d)` (m) and desired
    /// heading `theta_d` (rad), eqs. 4-5 with the angle wrapped (eqs. 17-18).
    ///
    /// ```
    /// use waylay_core::{Pose, PostureError};
    /// // Robot at the origin facing +y; target 1 m ahead and 2 m to its left (-x in the world).
    /// let e = PostureError::new(&Pose::new(0.0_f64, 0.0, core::f64::consts::FRAC_PI_2), -2.0, 1.0, 0.0);
    /// assert!((e.x - 1.0).abs() < 1e-12 && (e.y - 2.0).abs() < 1e-12);
    /// assert!((e.theta + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn new(robot: &Pose<T>, x_d: T, y_d: T, theta_d: T) -> Self {
        Self::with_sin_cos(robot, robot.theta.sin_cos(), x_d, y_d, theta_d)
    }

    /// [`PostureError::new`] with `(sin theta, cos theta)` of the robot's heading already
    /// computed (eq. 4's rotation; the closed loop shares them with its RK4's first stage).
    ///
    /// ```
    /// use waylay_core::{Pose, PostureError, Real};
    /// let robot = Pose::new(0.5_f64, -1.0, 2.0);
    /// let e = PostureError::with_sin_cos(&robot, Real::sin_cos(robot.theta), 1.0, 2.0, 0.3);
    /// assert_eq!(e, PostureError::new(&robot, 1.0, 2.0, 0.3));
    /// ```
    #[inline]
    pub fn with_sin_cos(robot: &Pose<T>, (s, c): (T, T), x_d: T, y_d: T, theta_d: T) -> Self {
        let dx = x_d - robot.x;
        let dy = y_d - robot.y;
        Self { x: c * dx + s * dy, y: -s * dx + c * dy, theta: wrap_angle(theta_d - robot.theta) }
    }

    /// The error dynamics of eq. 7 for robot velocity `u` and the desired velocities `v_d`
    /// (m/s) and `w_d` (rad/s): `(y_e w - v + v_d cos theta_e, -x_e w + v_d sin theta_e,
    /// w_d - w)`, in m/s, m/s and rad/s.
    ///
    /// ```
    /// use waylay_core::{PostureError, Velocity};
    /// let e = PostureError { x: 1.0_f64, y: 0.5, theta: 0.0 };
    /// let d = e.derivative(Velocity::new(2.0, 1.0), 3.0, 0.5);
    /// assert_eq!((d.x, d.y, d.theta), (1.5, -1.0, -0.5));
    /// ```
    #[inline]
    pub fn derivative(&self, u: Velocity<T>, v_d: T, w_d: T) -> PostureError<T> {
        let (s, c) = self.theta.sin_cos();
        PostureError { x: self.y * u.w - u.v + v_d * c, y: -self.x * u.w + v_d * s, theta: w_d - u.w }
    }

    /// `x_e^2 + y_e^2 + theta_e^2`, the integrand of the ITSE (eq. 24) without the time weight.
    #[inline]
    pub fn norm_sq(&self) -> T {
        self.x.sq() + self.y.sq() + self.theta.sq()
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}
