//! A target driven by arbitrary `(v_d(t), w_d(t))` profiles.

use super::{Field, ReferenceField, ScenarioError};
use crate::trajectory::Trajectory;
use crate::{wrap_angle, Pose, Real, TargetState, Velocity};
use std::vec::Vec;

/// A knot of a velocity profile: from time `t` (s) the speed and turn rate move linearly to the
/// next knot's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileKnot<T> {
    /// Time (s).
    pub t: T,
    /// Speed `v_d` (m/s).
    pub v: T,
    /// Turn rate `w_d` (rad/s).
    pub w: T,
}

/// A reference robot whose `v_d(t)` and `w_d(t)` are piecewise linear through knots (held
/// constant after the last one), started at `start`. The pose is integrated once on a grid of
/// step `grid_dt` with RK4 and read back by cubic Hermite interpolation with the exact
/// derivatives `(v cos theta, v sin theta)`; `theta` is integrated exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityProfile<T> {
    knots: Vec<ProfileKnot<T>>,
    grid_dt: T,
    grid: Vec<Pose<T>>,
}

/// Knots of increasing times, the first at `t = 0`, and a start, each number in `[-1e6, 1e6]`.
fn check_knots<T: Real>(knots: &[ProfileKnot<T>], start: &Pose<T>) -> Result<(), ScenarioError> {
    let Some(first) = knots.first() else {
        return Err(ScenarioError::new(
            Field::Reference(ReferenceField::Knots(None)),
            "[]",
            "at least one knot",
        ));
    };
    if first.t != T::ZERO {
        return Err(ScenarioError::new(
            Field::Reference(ReferenceField::KnotTime(0)),
            first.t,
            "0 (the first knot starts the profile)",
        ));
    }
    for (i, w) in knots.windows(2).enumerate() {
        if let [a, b] = w {
            if !(b.t > a.t) {
                return Err(ScenarioError::new(
                    Field::Reference(ReferenceField::KnotTime(i + 1)),
                    b.t,
                    format!("> {}", a.t),
                ));
            }
        }
    }
    for (i, k) in knots.iter().enumerate() {
        let knot = [k.t.to_f64(), k.v.to_f64(), k.w.to_f64()];
        super::error::signed_magnitudes(Field::Reference(ReferenceField::Knots(Some(i))), &knot)?;
    }
    let pose = [start.x.to_f64(), start.y.to_f64(), start.theta.to_f64()];
    super::error::signed_magnitudes(Field::Reference(ReferenceField::Start), &pose)?;
    Ok(())
}

impl<T: Real> VelocityProfile<T> {
    /// Builds the profile over `[0, horizon]` s. Knots must have increasing finite times, the
    /// first at `t = 0`.
    ///
    /// ```
    /// use waylay_core::{Pose, sim::{ProfileKnot, VelocityProfile}, trajectory::Trajectory};
    /// let k = |t, v, w| ProfileKnot { t, v, w };
    /// let p = VelocityProfile::new(Pose::new(0.0_f64, 0.0, 0.0), vec![k(0.0, 1.0, 0.0)], 0.01, 5.0).unwrap();
    /// assert!((p.sample(2.0).pose.x - 2.0).abs() < 1e-9);
    /// ```
    pub fn new(
        start: Pose<T>,
        knots: Vec<ProfileKnot<T>>,
        grid_dt: T,
        horizon: T,
    ) -> Result<Self, ScenarioError> {
        check_knots(&knots, &start)?;
        let mut p = Self { knots, grid_dt, grid: Vec::new() };
        let n = (horizon / grid_dt).to_f64().ceil().max(1.0) as usize + 1;
        p.grid.reserve(n + 1);
        // Integrate x, y with RK4 using the exact theta(t); one grid point per grid_dt.
        let mut pose = start;
        p.grid.push(pose);
        let mut t = T::ZERO;
        let velocity_at = |prof: &Self, t: T| {
            let (v, _) = prof.rates(t);
            let th = start.theta + prof.heading_change(t);
            let (s, c) = th.sin_cos();
            (v * c, v * s)
        };
        for i in 0..n {
            let h = grid_dt;
            let (k1x, k1y) = velocity_at(&p, t);
            let (k2x, k2y) = velocity_at(&p, t + h * T::HALF);
            let (k4x, k4y) = velocity_at(&p, t + h);
            let sixth = h / T::lit(6.0);
            // k2 = k3 here: the integrand depends on t only.
            pose.x += sixth * (k1x + T::lit(4.0) * k2x + k4x);
            pose.y += sixth * (k1y + T::lit(4.0) * k2y + k4y);
            t = grid_dt * T::lit((i + 1) as f64);
            pose.theta = start.theta + p.heading_change(t);
            p.grid.push(pose);
        }
        Ok(p)
    }

    /// `(v_d, w_d)` at `t` (s).
    fn rates(&self, t: T) -> (T, T) {
        let mut prev: Option<&ProfileKnot<T>> = None;
        for k in &self.knots {
            if k.t > t {
                return match prev {
                    Some(a) => {
                        let s = (t - a.t) / (k.t - a.t);
                        (a.v + s * (k.v - a.v), a.w + s * (k.w - a.w))
                    }
                    None => (k.v, k.w),
                };
            }
            prev = Some(k);
        }
        prev.map_or((T::ZERO, T::ZERO), |k| (k.v, k.w))
    }

    /// `v_d'` at `t` (m/s^2): the slope of the current segment.
    fn accel(&self, t: T) -> T {
        for w in self.knots.windows(2) {
            if let [a, b] = w {
                if t >= a.t && t < b.t {
                    return (b.v - a.v) / (b.t - a.t);
                }
            }
        }
        T::ZERO
    }

    /// `integral_0^t w_d` (rad), exact for the piecewise-linear `w_d`.
    fn heading_change(&self, t: T) -> T {
        let mut acc = T::ZERO;
        for (i, a) in self.knots.iter().enumerate() {
            if a.t >= t {
                break;
            }
            let end = match self.knots.get(i + 1) {
                Some(b) if b.t < t => b.t,
                _ => t,
            };
            let (_, w_end) = self.rates(end);
            acc += (a.w + w_end) * T::HALF * (end - a.t);
        }
        acc
    }
}

impl<T: Real> Trajectory<T> for VelocityProfile<T> {
    fn sample(&self, t: T) -> TargetState<T> {
        let t = t.max(T::ZERO);
        let (v, w) = self.rates(t);
        let theta0 = self.grid.first().map_or(T::ZERO, |p| p.theta);
        let theta = theta0 + self.heading_change(t);
        let pos = (t / self.grid_dt).floor().to_f64();
        let last = self.grid.len().saturating_sub(1);
        let i = if pos.is_finite() && pos >= 0.0 { (pos as usize).min(last.saturating_sub(1)) } else { 0 };
        let (Some(a), Some(b)) = (self.grid.get(i), self.grid.get(i + 1)) else {
            return TargetState { pose: Pose::new(T::ZERO, T::ZERO, theta), v, w, accel: T::ZERO };
        };
        let h = self.grid_dt;
        let t0 = h * T::lit(i as f64);
        // Cubic Hermite between grid points with the exact velocities; beyond the grid,
        // extrapolate from the last point with the last velocity.
        let s = ((t - t0) / h).min(T::lit(1.0e9));
        let (va, _) = self.rates(t0);
        let (vb, _) = self.rates(t0 + h);
        let ((sa, ca), (sb, cb)) = (a.theta.sin_cos(), b.theta.sin_cos());
        let (ma, mb) = ((va * ca, va * sa), (vb * cb, vb * sb));
        let (x, y) = if s <= T::ONE {
            let s2 = s * s;
            let s3 = s2 * s;
            let h00 = T::TWO * s3 - T::lit(3.0) * s2 + T::ONE;
            let h10 = s3 - T::TWO * s2 + s;
            let h01 = -T::TWO * s3 + T::lit(3.0) * s2;
            let h11 = s3 - s2;
            (
                h00 * a.x + h10 * h * ma.0 + h01 * b.x + h11 * h * mb.0,
                h00 * a.y + h10 * h * ma.1 + h01 * b.y + h11 * h * mb.1,
            )
        } else {
            // Past the grid: an RK4 extrapolation with the rates held, as a unicycle.
            let extra = Pose::new(b.x, b.y, b.theta).rk4_step(Velocity::new(v, w), t - (t0 + h));
            (extra.x, extra.y)
        };
        TargetState { pose: Pose::new(x, y, wrap_angle(theta)), v, w, accel: self.accel(t) }
    }
}
