//! State estimation (`no_std`, `f32` or `f64`, no allocation): an extended Kalman filter of the
//! robot's whole state, pose and body velocity, on the model of eq. 1 and eq. 8. It is driven by
//! the torques the controller commands, corrected by the wheel encoders every control tick and
//! by pose fixes that come at a lower rate (a camera, a beacon system), so that the heading and
//! the controller see an estimate of the pose and the velocity instead of each raw, noisy
//! measurement.

mod matrix;

use crate::{wrap_angle, DynamicState, Pose, Real, RobotParams, Torques, Velocity, WheelSpeeds};
use matrix::{apply, dot, inverse_quadratic, mul, mul_transposed_symmetric, zero, Mat};

/// The state's dimension: `(x, y, theta, v, w, rho)`, `rho` the plant's wheel radius over the
/// model's.
pub const STATE: usize = 6;

/// The filter's covariance, in the order `(x, y, theta, v, w, rho)` (m, rad, m/s, rad/s, 1 and
/// their products).
pub type Covariance<T> = Mat<T, STATE>;

/// The noise the filter assumes (standard deviations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfNoise<T> {
    /// Of each wheel's measured speed (rad/s).
    pub wheel_speed: T,
    /// Of a fix's x and y (m).
    pub fix_position: T,
    /// Of a fix's heading (rad).
    pub fix_heading: T,
    /// Of each wheel's torque (N m) against the commanded one, whatever the torque: what the model
    /// of eq. 8 does not know, such as a disturbance (the process noise of the velocity, with
    /// `torque_fraction`).
    pub torque: T,
    /// Of each wheel's torque against the commanded one as a fraction of it (1): a wrong mass or
    /// inertia is off in proportion to the torque, a disturbance is not; the two add in variance.
    pub torque_fraction: T,
    /// Of the wheel-radius ratio's random walk (1/sqrt(s)). Zero for wheels that do not change
    /// (the filter's certainty of the ratio then grows for ever); a long-running robot whose
    /// wheels wear or whose load changes wants a little, so that it keeps learning.
    pub radius_drift: T,
}

/// The filter: the estimated [`DynamicState`], the ratio `rho` of the plant's wheel radius to
/// the model's (worn or inflated wheels bias the odometry; the fixes reveal it), and their
/// covariance `P`.
///
/// - `predict` steps the state over `dt` under the commanded torques held (eq. 1 and eq. 8 on
///   the model with wheels of radius `rho R`, to second order in `dt`) and grows `P` by
///   `F P F^T + Q`, with `F` the Jacobian to second order in `dt` and `Q` the torque noise carried
///   to the state by a held acceleration, plus the ratio's drift;
/// - `update_wheels` corrects it with the encoders, `w_R,L = (v +- L w) / (rho R)`;
/// - `update_fix` corrects it with a measured pose (`H = [I 0]`, the heading's innovation
///   wrapped).
///
/// Each update takes its components one at a time (the noises are independent), with the
/// Joseph form `P = (I - k h) P (I - k h)^T + k r k^T`; no matrix is inverted.
///
/// ```
/// use waylay_core::estimation::{DynamicEkf, EkfNoise};
/// use waylay_core::{DynamicState, Pose, RobotParams, Torques, Velocity};
/// let noise =
///     EkfNoise { wheel_speed: 0.1, fix_position: 0.01, fix_heading: 0.01, torque: 0.01, torque_fraction: 0.0, radius_drift: 0.0 };
/// let model = RobotParams::<f64>::paper();
/// let mut f = DynamicEkf::new(DynamicState::default(), [1e-6; 6], model, noise);
/// // 0.0675 N m on each wheel for 1 s: 1 m/s^2, so 1 m/s and 0.5 m straight ahead.
/// for _ in 0..1000 {
///     f.predict(Torques::new(0.0675, 0.0675), 1e-3);
/// }
/// assert!((f.state.velocity.v - 1.0).abs() < 1e-9 && (f.state.pose.x - 0.5).abs() < 1e-9);
/// // Encoders that read 0.9 m/s pull the speed down, a fix pulls the pose.
/// let nis = f.update_wheels(Velocity::new(0.9, 0.0).to_wheels(0.15, 0.03)).unwrap();
/// assert!(nis > 0.0 && f.state.velocity.v < 1.0);
/// let x = f.state.pose.x;
/// f.update_fix(&Pose::new(0.52, 0.0, 0.0)).unwrap();
/// assert!(f.state.pose.x > x);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicEkf<T> {
    /// The estimated pose (m, m, rad) and body velocity (m/s, rad/s).
    pub state: DynamicState<T>,
    /// The estimated ratio of the plant's wheel radius to the model's (1 at the start).
    pub radius_scale: T,
    /// Their covariance.
    pub covariance: Covariance<T>,
    /// The model the filter predicts with (eq. 8's parameters, the encoders' geometry).
    pub model: RobotParams<T>,
    /// The noise assumed.
    pub noise: EkfNoise<T>,
}

impl<T: Real> DynamicEkf<T> {
    /// A filter at `state`, with the wheel-radius ratio 1, and the variances `variance` of
    /// `(x, y, theta, v, w, rho)`.
    pub fn new(
        state: DynamicState<T>,
        variance: [T; STATE],
        model: RobotParams<T>,
        noise: EkfNoise<T>,
    ) -> Self {
        let mut covariance = zero();
        for (slot, (row, v)) in covariance.iter_mut().zip(variance.iter()).enumerate() {
            if let Some(c) = row.get_mut(slot) {
                *c = *v;
            }
        }
        Self { state, radius_scale: T::ONE, covariance, model, noise }
    }

    /// The model with the estimated wheel radius `rho R`.
    fn scaled_model(&self) -> RobotParams<T> {
        RobotParams { wheel_radius: self.model.wheel_radius * self.radius_scale, ..self.model }
    }

    /// Advances the estimate by `dt` seconds under the commanded wheel torques `torques` (N m),
    /// held over the interval: the velocity by eq. 8's acceleration, the pose by eq. 1 with the
    /// interval's mean velocity at the mid-heading (second order in `dt`, one sine and cosine),
    /// and `P` by `F P F^T + Q` with `F` this step's own Jacobian.
    pub fn predict(&mut self, torques: Torques<T>, dt: T) {
        let model = self.scaled_model();
        let (pose, u) = (self.state.pose, self.state.velocity);
        let accel = model.acceleration(u, torques);
        let (v, w) = (u.v + accel.v * dt * T::HALF, u.w + accel.w * dt * T::HALF);
        let (s, c) = (pose.theta + w * dt * T::HALF).sin_cos();
        let f = self.transition(&model, torques, accel, (v, s, c), dt);
        let q = self.process_noise(&model, torques, (s, c), dt);
        let step = v * dt;
        self.state = DynamicState {
            pose: Pose::new(pose.x + step * c, pose.y + step * s, pose.theta + w * dt),
            velocity: Velocity::new(u.v + accel.v * dt, u.w + accel.w * dt),
        };
        self.covariance = mul_transposed_symmetric(&mul(&f, &self.covariance), &f, &q);
    }

    /// The Jacobian `F` of [`DynamicEkf::predict`]'s step, given the interval's mean speed `v`
    /// and the mid-heading's sine and cosine `(s, c)`, `accel` eq. 8's acceleration. The
    /// acceleration's gradient over `(v, w, rho)` is eq. 8's; the mean velocity takes half of
    /// it, the mid-heading half of the mean turn rate's.
    fn transition(
        &self,
        m: &RobotParams<T>,
        tau: Torques<T>,
        accel: Velocity<T>,
        (v, s, c): (T, T, T),
        dt: T,
    ) -> Mat<T, STATE> {
        let (u, rho, z, one) = (self.state.velocity, self.radius_scale, T::ZERO, T::ONE);
        let mcd = m.platform_mass * m.com_offset;
        let (me, ie) = (m.effective_mass(), m.effective_inertia());
        // The ratio scales the radius R' = rho R: the forces T / R' and the wheels' share of the
        // effective mass and inertia, 2 I_w / R'^2 and 2 L^2 I_w / R'^2.
        let r = m.wheel_radius;
        // d(2 I_w / R'^2) / d rho = -4 I_w / (R'^2 rho), so d(v') / d rho = (v' 4 I_w / (R'^2 rho)
        // - (T_R + T_L) / (R' rho)) / M, and likewise for w' with L^2 and L.
        let wheels = T::lit(4.0) * m.wheel_inertia / (r * r * rho);
        let dv_drho = (accel.v * wheels - (tau.right + tau.left) / (r * rho)) / me;
        let dw_drho =
            (accel.w * (wheels * m.half_track.sq()) - m.half_track * (tau.right - tau.left) / (r * rho)) / ie;
        // d(v', w') / d(v, w, rho), each times dt.
        let dv = [z, T::TWO * mcd * u.w / me, dv_drho].map(|x| x * dt);
        let dw = [-mcd * u.w / ie, -mcd * u.v / ie, dw_drho].map(|x| x * dt);
        let h = T::HALF;
        let [dv_v, dv_w, dv_r] = dv;
        let [dw_v, dw_w, dw_r] = dw;
        // The mean velocity's gradient, and the mid-heading's (times dt / 2).
        let mean_v = [one + h * dv_v, h * dv_w, h * dv_r];
        let mean_w = [h * dw_v, one + h * dw_w, h * dw_r];
        let turn = mean_w.map(|x| x * dt * h);
        let (vs, vc) = (v * dt * s, v * dt * c);
        let along = |k: usize| {
            let (a, b) = (mean_v.get(k).copied().unwrap_or(z), turn.get(k).copied().unwrap_or(z));
            (a * dt * c - vs * b, a * dt * s + vc * b)
        };
        let ((xv, yv), (xw, yw), (xr, yr)) = (along(0), along(1), along(2));
        [
            [one, z, -vs, xv, xw, xr],
            [z, one, vc, yv, yw, yr],
            [z, z, one, mean_w[0] * dt, mean_w[1] * dt, mean_w[2] * dt],
            [z, z, z, one + dv_v, dv_w, dv_r],
            [z, z, z, dw_v, one + dw_w, dw_r],
            [z, z, z, z, z, one],
        ]
    }

    /// `Q = G S G^T` plus the ratio's drift. Each wheel's torque is off by a variance
    /// `s_i^2 = torque^2 + (torque_fraction T_i)^2`; through eq. 8's effective mass `M` and
    /// inertia `I` the accelerations' covariance is
    /// `S = [[(s_R^2 + s_L^2) / (R M)^2, L (s_R^2 - s_L^2) / (R^2 M I)], [.., L^2 (s_R^2 + s_L^2) / (R I)^2]]`,
    /// held over `dt` (`G` carries it to the pose by `dt^2 / 2` along the mid-heading `(s, c)`
    /// and to the velocity by `dt`).
    fn process_noise(&self, m: &RobotParams<T>, tau: Torques<T>, (s, c): (T, T), dt: T) -> Mat<T, STATE> {
        let n = &self.noise;
        let var = |t: T| n.torque.sq() + (n.torque_fraction * t).sq();
        let (var_r, var_l) = (var(tau.right), var(tau.left));
        let (rm, ri) =
            (m.wheel_radius * m.effective_mass(), m.wheel_radius * m.effective_inertia() / m.half_track);
        let (var_v, var_w, cov) =
            ((var_r + var_l) / rm.sq(), (var_r + var_l) / ri.sq(), (var_r - var_l) / (rm * ri));
        let h = dt * dt * T::HALF;
        let z = T::ZERO;
        let gv = [h * c, h * s, z, dt, z, z];
        let gw = [z, z, h, z, dt, z];
        let mut q = zero();
        for ((row, gvi), gwi) in q.iter_mut().zip(gv.iter()).zip(gw.iter()) {
            for ((qij, gvj), gwj) in row.iter_mut().zip(gv.iter()).zip(gw.iter()) {
                *qij = *gvi * var_v * *gvj + *gwi * var_w * *gwj + cov * (*gvi * *gwj + *gwi * *gvj);
            }
        }
        if let Some(rho) = q.get_mut(5).and_then(|row| row.get_mut(5)) {
            *rho = n.radius_drift.sq() * dt;
        }
        q
    }

    /// Corrects the estimate with the encoders' wheel speeds (rad/s); returns the normalised
    /// innovation squared (chi-square with 2 degrees of freedom for a consistent filter), or
    /// `None` (and no correction from that wheel on) when an innovation's variance is not
    /// positive.
    pub fn update_wheels(&mut self, wheels: WheelSpeeds<T>) -> Option<T> {
        let a = self.wheel_update(wheels.right, T::ONE)?;
        let b = self.wheel_update(wheels.left, -T::ONE)?;
        Some(a + b)
    }

    /// One encoder, `side` +1 for the right wheel and -1 for the left: `(v + side L w) / (rho R)`
    /// and its gradient.
    fn wheel_update(&mut self, measured: T, side: T) -> Option<T> {
        let (r, l, rho) = (self.model.wheel_radius, self.model.half_track * side, self.radius_scale);
        let u = self.state.velocity;
        let predicted = (u.v + l * u.w) / (rho * r);
        let z = T::ZERO;
        let h = [z, z, z, T::ONE / (rho * r), l / (rho * r), -predicted / rho];
        self.scalar_update(&h, measured - predicted, self.noise.wheel_speed.sq())
    }

    /// Corrects the estimate with the pose fix `fix`; returns the normalised innovation squared
    /// (chi-square with 3 degrees of freedom for a consistent filter), or `None` as for
    /// [`DynamicEkf::update_wheels`].
    pub fn update_fix(&mut self, fix: &Pose<T>) -> Option<T> {
        let (p, h) = (self.noise.fix_position.sq(), self.noise.fix_heading.sq());
        let (o, z) = (T::ONE, T::ZERO);
        let a = self.scalar_update(&[o, z, z, z, z, z], fix.x - self.state.pose.x, p)?;
        let b = self.scalar_update(&[z, o, z, z, z, z], fix.y - self.state.pose.y, p)?;
        let c = self.scalar_update(&[z, z, o, z, z, z], wrap_angle(fix.theta - self.state.pose.theta), h)?;
        Some(a + b + c)
    }

    /// One scalar measurement with gradient `h`, innovation `y` and noise variance `var`.
    /// Returns `y^2 / s`.
    fn scalar_update(&mut self, h: &[T; STATE], y: T, var: T) -> Option<T> {
        let u = apply(&self.covariance, h);
        let s = dot(h, &u) + var;
        if !(s > T::ZERO) || !s.is_finite() || !y.is_finite() {
            return None;
        }
        let k = u.map(|ui| ui / s);
        let mut next = self.as_array();
        for (xi, ki) in next.iter_mut().zip(k.iter()) {
            *xi += *ki * y;
        }
        self.set_array(&next);
        // Joseph form in O(N^2): (I - k h) P (I - k h)^T + k r k^T = P - (k u^T + u k^T) + s k k^T,
        // symmetric to the last bit when P is (each term's products and sum commute).
        for ((row, ki), ui) in self.covariance.iter_mut().zip(k.iter()).zip(u.iter()) {
            for ((pij, kj), uj) in row.iter_mut().zip(k.iter()).zip(u.iter()) {
                *pij = *pij - (*ki * *uj + *ui * *kj) + s * *ki * *kj;
            }
        }
        Some(y * y / s)
    }

    /// The normalised estimation error squared against the true state and wheel-radius ratio,
    /// `e^T P^-1 e` (chi-square with 6 degrees of freedom for a consistent filter); `None` when
    /// `P` is not positive definite.
    pub fn nees(&self, truth: &DynamicState<T>, radius_scale: T) -> Option<T> {
        let mut e = state_array(truth, radius_scale);
        for (ei, xi) in e.iter_mut().zip(self.as_array().iter()) {
            *ei -= *xi;
        }
        if let Some(theta) = e.get_mut(2) {
            *theta = wrap_angle(*theta);
        }
        inverse_quadratic(&self.covariance, &e)
    }

    fn as_array(&self) -> [T; STATE] {
        state_array(&self.state, self.radius_scale)
    }

    fn set_array(&mut self, a: &[T; STATE]) {
        let [x, y, theta, v, w, rho] = *a;
        self.state = DynamicState { pose: Pose::new(x, y, theta), velocity: Velocity::new(v, w) };
        self.radius_scale = rho;
    }
}

/// The filter's state vector `(x, y, theta, v, w, rho)`.
fn state_array<T: Real>(s: &DynamicState<T>, rho: T) -> [T; STATE] {
    [s.pose.x, s.pose.y, s.pose.theta, s.velocity.v, s.velocity.w, rho]
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOISE: EkfNoise<f64> = EkfNoise {
        wheel_speed: 0.1,
        fix_position: 0.01,
        fix_heading: 0.01,
        torque: 0.01,
        torque_fraction: 0.0,
        radius_drift: 0.0,
    };

    #[test]
    fn the_prediction_follows_the_plant_and_the_drift_grows_only_the_ratio() {
        let model = RobotParams::<f64>::paper();
        let start = DynamicState { pose: Pose::new(1.0, 2.0, 0.3), velocity: Velocity::new(0.5, 0.2) };
        let tau = Torques::new(0.02, 0.01);
        let mut f = DynamicEkf::new(start, [0.0; STATE], model, NOISE);
        f.predict(tau, 1e-3);
        // Second order: within dt^3 of the plant's RK4.
        let rk4 = start.rk4_step(&model, tau, 1e-3);
        let (p, q) = (f.state.pose, rk4.pose);
        assert!((p.x - q.x).abs() < 1e-9 && (p.y - q.y).abs() < 1e-9 && (p.theta - q.theta).abs() < 1e-9);
        assert!((f.state.velocity.v - rk4.velocity.v).abs() < 1e-9);
        assert!((f.state.velocity.w - rk4.velocity.w).abs() < 1e-9);
        let mut g = DynamicEkf::new(start, [0.0; STATE], model, EkfNoise { radius_drift: 0.1, ..NOISE });
        g.predict(tau, 1e-3);
        // The drift adds 0.1^2 x 1e-3 to the ratio's variance and nothing elsewhere.
        let (pf, pg) = (f.covariance, g.covariance);
        for i in 0..STATE {
            for j in 0..STATE {
                let d = pg[i][j] - pf[i][j];
                let want = if (i, j) == (5, 5) { 1e-5 } else { 0.0 };
                assert!((d - want).abs() < 1e-18, "({i}, {j}): {d}");
            }
        }
    }

    #[test]
    fn the_transition_is_the_steps_own_jacobian() {
        // Against central differences of the mean update, on a turning, accelerating robot
        // with a centre of mass off the axle and a wrong wheel radius.
        let model = RobotParams { com_offset: 0.05, ..RobotParams::<f64>::paper() };
        let start = DynamicState { pose: Pose::new(1.0, 2.0, 0.7), velocity: Velocity::new(1.5, -0.8) };
        let (tau, dt) = (Torques::new(0.3, -0.1), 0.01);
        let mut f = DynamicEkf::new(start, [0.0; STATE], model, NOISE);
        f.radius_scale = 1.03;
        let stepped = |x: [f64; STATE]| {
            let mut g = f;
            g.set_array(&x);
            g.predict(tau, dt);
            g.as_array()
        };
        let m = f.scaled_model();
        let u = f.state.velocity;
        let accel = m.acceleration(u, tau);
        let (v, w) = (u.v + accel.v * dt / 2.0, u.w + accel.w * dt / 2.0);
        let (s, c) = (start.pose.theta + w * dt / 2.0).sin_cos();
        let jac = f.transition(&m, tau, accel, (v, s, c), dt);
        let x0 = f.as_array();
        for k in 0..STATE {
            let e = 1e-6;
            let (mut up, mut down) = (x0, x0);
            up[k] += e;
            down[k] -= e;
            let (a, b) = (stepped(up), stepped(down));
            for i in 0..STATE {
                let numeric = (a[i] - b[i]) / (2.0 * e);
                assert!((numeric - jac[i][k]).abs() < 1e-8, "d{i}/d{k}: {numeric} vs {}", jac[i][k]);
            }
        }
    }

    #[test]
    fn the_encoders_see_the_speed_through_the_estimated_radius() {
        // Wheels believed 2 % larger: at v = 1.02 m/s they turn (1.02 / 1.02) / 0.03 rad/s.
        let model = RobotParams::<f64>::paper();
        let start = DynamicState { pose: Pose::default(), velocity: Velocity::new(1.02, 0.0) };
        let mut f = DynamicEkf::new(start, [1e-6; STATE], model, NOISE);
        f.radius_scale = 1.02;
        let before = f;
        let nis = f.update_wheels(WheelSpeeds { right: 1.0 / 0.03, left: 1.0 / 0.03 }).unwrap();
        assert!(nis.abs() < 1e-20, "no innovation: {nis}");
        assert_eq!(f.state, before.state);
    }
}
