//! Pose, body velocity and the unicycle kinematics of eq. 1.

use crate::Real;

/// A planar pose in the world frame: position `(x, y)` in m and heading `theta` in rad,
/// counter-clockwise from the X axis.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Pose<T> {
    /// x position (m).
    pub x: T,
    /// y position (m).
    pub y: T,
    /// Heading (rad).
    pub theta: T,
}

impl<T: Real> Pose<T> {
    /// A pose from `x` (m), `y` (m) and `theta` (rad).
    ///
    /// ```
    /// let p = waylay_core::Pose::new(6.0_f64, 2.0, core::f64::consts::PI);
    /// assert_eq!(p.x, 6.0);
    /// ```
    pub const fn new(x: T, y: T, theta: T) -> Self {
        Self { x, y, theta }
    }

    /// The time derivative of the pose under the unicycle kinematics of eq. 1,
    /// `q' = S(q) u` with `S(q) = [[cos theta, 0], [sin theta, 0], [0, 1]]` (the paper prints the
    /// last row as `1 1`; docs/CONVENTIONS.md, errata): returns `(x', y', theta')` in m/s, m/s, rad/s.
    ///
    /// ```
    /// use waylay_core::{Pose, Velocity};
    /// let d = Pose::new(0.0_f64, 0.0, 0.0).derivative(Velocity::new(2.0, 0.5));
    /// assert_eq!((d.x, d.y, d.theta), (2.0, 0.0, 0.5));
    /// ```
    #[inline]
    pub fn derivative(&self, u: Velocity<T>) -> Pose<T> {
        Self::derivative_with(self.theta.sin_cos(), u)
    }

    /// [`Pose::derivative`] from `(sin theta, cos theta)` already computed: a closed-loop step
    /// needs them for its posture error (eq. 4) and its RK4's first stage both, and computes
    /// them once.
    ///
    /// ```
    /// use waylay_core::{Pose, Real, Velocity};
    /// let p = Pose::new(1.0_f64, 2.0, 0.7);
    /// let u = Velocity::new(2.0, 0.5);
    /// assert_eq!(Pose::derivative_with(Real::sin_cos(p.theta), u), p.derivative(u));
    /// ```
    #[inline]
    pub fn derivative_with((s, c): (T, T), u: Velocity<T>) -> Pose<T> {
        Pose { x: u.v * c, y: u.v * s, theta: u.w }
    }

    /// Distance (m) between the positions of two poses.
    #[inline]
    pub fn distance(&self, other: &Pose<T>) -> T {
        (other.x - self.x).hypot(other.y - self.y)
    }

    /// Whether every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

/// Body velocity of a differential-drive robot: linear speed `v` (m/s) along the heading and
/// angular speed `w` (rad/s), the vector `u` of eq. 1.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Velocity<T> {
    /// Linear speed (m/s).
    pub v: T,
    /// Angular speed (rad/s).
    pub w: T,
}

impl<T: Real> Velocity<T> {
    /// A body velocity from `v` (m/s) and `w` (rad/s).
    ///
    /// ```
    /// let u = waylay_core::Velocity::new(4.0_f32, 1.0);
    /// assert_eq!(u.w, 1.0);
    /// ```
    pub const fn new(v: T, w: T) -> Self {
        Self { v, w }
    }

    /// Wheel angular speeds (rad/s) for half track `half_track` (m, the paper's `L`) and wheel
    /// radius `wheel_radius` (m, `R`): `w_R = (v + L w) / R`, `w_L = (v - L w) / R`.
    ///
    /// ```
    /// use waylay_core::Velocity;
    /// let s = Velocity::new(0.3_f64, 1.0).to_wheels(0.15, 0.03);
    /// assert!((s.right - 15.0).abs() < 1e-12 && (s.left - 5.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn to_wheels(&self, half_track: T, wheel_radius: T) -> WheelSpeeds<T> {
        WheelSpeeds {
            right: (self.v + half_track * self.w) / wheel_radius,
            left: (self.v - half_track * self.w) / wheel_radius,
        }
    }

    /// Whether both components are finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.v.is_finite() && self.w.is_finite()
    }
}

/// Angular speeds of the right and left wheels (rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct WheelSpeeds<T> {
    /// Right wheel (rad/s).
    pub right: T,
    /// Left wheel (rad/s).
    pub left: T,
}

impl<T: Real> WheelSpeeds<T> {
    /// The body velocity of these wheel speeds: `v = R (w_R + w_L) / 2`,
    /// `w = R (w_R - w_L) / (2 L)`, for half track `L` (m) and wheel radius `R` (m).
    ///
    /// ```
    /// use waylay_core::WheelSpeeds;
    /// let u = WheelSpeeds { right: 15.0_f64, left: 5.0 }.to_body(0.15, 0.03);
    /// assert!((u.v - 0.3).abs() < 1e-12 && (u.w - 1.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn to_body(&self, half_track: T, wheel_radius: T) -> Velocity<T> {
        Velocity {
            v: wheel_radius * (self.right + self.left) * T::HALF,
            w: wheel_radius * (self.right - self.left) / (T::TWO * half_track),
        }
    }
}
