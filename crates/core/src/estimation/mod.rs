//! State estimation (`no_std`, `f32` or `f64`, no allocation): an extended Kalman filter of the
//! pose that fuses wheel odometry (encoder speeds, with their own noise) with pose fixes that come
//! at a lower rate (a camera, a beacon system), so that the heading and the controller see an
//! estimate instead of each raw, noisy measurement.

mod mat3;

use crate::{wrap_angle, Pose, Real, Velocity, WheelSpeeds};
use mat3::{add, apply, identity, inverse, mul, symmetrize, transpose, Mat3};

/// The noise the filter assumes (standard deviations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfNoise<T> {
    /// Of each wheel's measured speed (rad/s).
    pub wheel_speed: T,
    /// Of a fix's x and y (m).
    pub fix_position: T,
    /// Of a fix's heading (rad).
    pub fix_heading: T,
}

/// The pose filter: the estimate `(x, y, theta)` and its covariance `P` (m^2, m rad, rad^2).
///
/// The prediction integrates eq. 1 over `dt` at the mid-heading with the body velocity of the
/// measured wheel speeds, `v = R (w_R + w_L) / 2`, `w = R (w_R - w_L) / (2 L)`, and grows `P` by
/// `F P F^T + G U G^T` (`U` the body velocity's covariance from the wheel-speed noise); a fix `z`
/// (measured pose, `H = I`) corrects it with the gain `K = P (P + R)^-1` and the Joseph form
/// `P = (I - K) P (I - K)^T + K R K^T`.
///
/// ```
/// use waylay_core::estimation::{EkfNoise, PoseEkf};
/// use waylay_core::{Pose, WheelSpeeds};
/// let noise = EkfNoise { wheel_speed: 0.1, fix_position: 0.01, fix_heading: 0.01 };
/// let mut f = PoseEkf::new(Pose::new(0.0_f64, 0.0, 0.0), [1.0, 1.0, 0.5], 0.15, 0.03, noise);
/// // Both wheels at 10 rad/s for 1 s: 0.3 m straight ahead.
/// for _ in 0..1000 {
///     f.predict(WheelSpeeds { right: 10.0, left: 10.0 }, 1e-3);
/// }
/// assert!((f.pose.x - 0.3).abs() < 1e-9);
/// let nis = f.update(&Pose::new(0.31, 0.0, 0.0)).unwrap();
/// assert!(nis >= 0.0 && (f.pose.x - 0.31).abs() < 0.005);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseEkf<T> {
    /// The estimated pose.
    pub pose: Pose<T>,
    /// Its covariance, in the order `(x, y, theta)`.
    pub covariance: Mat3<T>,
    /// Half the track width `L` (m).
    pub half_track: T,
    /// Wheel radius `R` (m).
    pub wheel_radius: T,
    /// The noise assumed.
    pub noise: EkfNoise<T>,
}

impl<T: Real> PoseEkf<T> {
    /// A filter at `pose` with the variances `variance` of x, y (m^2) and theta (rad^2).
    pub fn new(pose: Pose<T>, variance: [T; 3], half_track: T, wheel_radius: T, noise: EkfNoise<T>) -> Self {
        let mut covariance = [[T::ZERO; 3]; 3];
        for (row, (slot, v)) in covariance.iter_mut().zip(variance.iter().enumerate()) {
            if let Some(c) = row.get_mut(slot) {
                *c = *v;
            }
        }
        Self { pose, covariance, half_track, wheel_radius, noise }
    }

    /// Advances the estimate by `dt` seconds with the measured wheel speeds; returns the body
    /// velocity they give (m/s, rad/s).
    pub fn predict(&mut self, wheels: WheelSpeeds<T>, dt: T) -> Velocity<T> {
        let (r, l) = (self.wheel_radius, self.half_track);
        let v = r * (wheels.right + wheels.left) * T::HALF;
        let w = r * (wheels.right - wheels.left) / (T::TWO * l);
        let mid = self.pose.theta + w * dt * T::HALF;
        let (s, c) = mid.sin_cos();
        self.pose = Pose::new(self.pose.x + v * dt * c, self.pose.y + v * dt * s, self.pose.theta + w * dt);
        let f: Mat3<T> =
            [[T::ONE, T::ZERO, -v * dt * s], [T::ZERO, T::ONE, v * dt * c], [T::ZERO, T::ZERO, T::ONE]];
        // G = d(pose)/d(v, w), U = diag(var v, var w) with var v = R^2 s^2 / 2, var w = R^2 s^2 / (2 L^2).
        let var_wheel = self.noise.wheel_speed.sq();
        let (var_v, var_w) = (r.sq() * var_wheel * T::HALF, r.sq() * var_wheel * T::HALF / l.sq());
        let half_dt2 = dt * dt * T::HALF;
        let g = [[dt * c, -v * half_dt2 * s], [dt * s, v * half_dt2 * c], [T::ZERO, dt]];
        let mut q = [[T::ZERO; 3]; 3];
        for (qi, gi) in q.iter_mut().zip(g.iter()) {
            for (qij, gj) in qi.iter_mut().zip(g.iter()) {
                let (Some(a0), Some(a1), Some(b0), Some(b1)) = (gi.first(), gi.get(1), gj.first(), gj.get(1))
                else {
                    continue;
                };
                *qij = *a0 * var_v * *b0 + *a1 * var_w * *b1;
            }
        }
        self.covariance = symmetrize(&add(&mul(&mul(&f, &self.covariance), &transpose(&f)), &q));
        Velocity::new(v, w)
    }

    /// Corrects the estimate with the pose fix `fix`; returns the normalised innovation squared
    /// `y^T S^-1 y` (chi-square with 3 degrees of freedom for a consistent filter), or `None`
    /// (and no correction) when the innovation's covariance cannot be inverted.
    pub fn update(&mut self, fix: &Pose<T>) -> Option<T> {
        let (px, pf, ph) =
            (self.noise.fix_position.sq(), self.noise.fix_position.sq(), self.noise.fix_heading.sq());
        let r: Mat3<T> = [[px, T::ZERO, T::ZERO], [T::ZERO, pf, T::ZERO], [T::ZERO, T::ZERO, ph]];
        let s = add(&self.covariance, &r);
        let s_inv = inverse(&s)?;
        let y = [fix.x - self.pose.x, fix.y - self.pose.y, wrap_angle(fix.theta - self.pose.theta)];
        let k = mul(&self.covariance, &s_inv);
        let dx = apply(&k, y);
        let [dx0, dx1, dx2] = dx;
        self.pose = Pose::new(self.pose.x + dx0, self.pose.y + dx1, self.pose.theta + dx2);
        let i_k = mat3::sub(&identity(), &k);
        self.covariance = symmetrize(&add(
            &mul(&mul(&i_k, &self.covariance), &transpose(&i_k)),
            &mul(&mul(&k, &r), &transpose(&k)),
        ));
        let si_y = apply(&s_inv, y);
        Some(y.iter().zip(si_y.iter()).fold(T::ZERO, |acc, (a, b)| acc + *a * *b))
    }

    /// The normalised estimation error squared against the true pose, `e^T P^-1 e` (chi-square
    /// with 3 degrees of freedom for a consistent filter); `None` for a singular `P`.
    pub fn nees(&self, truth: &Pose<T>) -> Option<T> {
        let e = [truth.x - self.pose.x, truth.y - self.pose.y, wrap_angle(truth.theta - self.pose.theta)];
        let p_inv = inverse(&self.covariance)?;
        let pe = apply(&p_inv, e);
        Some(e.iter().zip(pe.iter()).fold(T::ZERO, |acc, (a, b)| acc + *a * *b))
    }
}
