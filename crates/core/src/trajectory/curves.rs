//! Closed and periodic plane curves traversed at a constant parameter rate.

use super::{from_derivatives, Trajectory};
use crate::{Real, TargetState};

/// `f = N / D` and its first two derivatives from those of `N` and `D`.
#[inline]
fn quotient<T: Real>(n: [T; 3], d: [T; 3]) -> [T; 3] {
    let f = n[0] / d[0];
    let f1 = (n[1] - f * d[1]) / d[0];
    let f2 = (n[2] - T::TWO * f1 * d[1] - f * d[2]) / d[0];
    [f, f1, f2]
}

/// The lemniscate of Bernoulli with half-width `a` (m) about `(center_x, center_y)`:
/// `x = a cos s / (1 + sin^2 s)`, `y = a sin s cos s / (1 + sin^2 s)`, `s = rate t + phase`.
///
/// ```
/// use waylay_core::trajectory::{Lemniscate, Trajectory};
/// let l = Lemniscate { center_x: 0.0_f64, center_y: 0.0, a: 4.0, rate: 0.5, phase: 0.0 };
/// let s = l.sample(0.0);
/// assert!((s.pose.x - 4.0).abs() < 1e-12 && (s.v - 2.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lemniscate<T> {
    /// Centre x (m).
    pub center_x: T,
    /// Centre y (m).
    pub center_y: T,
    /// Half-width (m).
    pub a: T,
    /// Parameter rate (rad/s): one lap takes `2 pi / rate` s.
    pub rate: T,
    /// Parameter at `t = 0` (rad).
    pub phase: T,
}

impl<T: Real> Trajectory<T> for Lemniscate<T> {
    fn sample(&self, t: T) -> TargetState<T> {
        let s = self.rate * t + self.phase;
        let (sn, cs) = s.sin_cos();
        let (s2, c2) = (T::TWO * s).sin_cos();
        let den = [T::ONE + sn * sn, s2, T::TWO * c2];
        let a = self.a;
        let x = quotient([a * cs, -a * sn, -a * cs], den);
        let y = quotient([a * T::HALF * s2, a * c2, -T::TWO * a * s2], den);
        let r = self.rate;
        from_derivatives(
            self.center_x + x[0],
            self.center_y + y[0],
            r * x[1],
            r * y[1],
            r * r * x[2],
            r * r * y[2],
            T::ZERO,
        )
    }
}

/// A figure-eight (the lemniscate of Gerono) of half-width `a` and half-height `b / 2` (m):
/// `x = a sin s`, `y = (b / 2) sin 2s`, `s = rate t + phase`.
///
/// ```
/// use waylay_core::trajectory::{FigureEight, Trajectory};
/// let f = FigureEight { center_x: 0.0_f64, center_y: 0.0, a: 4.0, b: 4.0, rate: 0.5, phase: 0.0 };
/// let s = f.sample(0.0);
/// assert!((s.v - (2.0_f64.powi(2) + 2.0_f64.powi(2)).sqrt()).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureEight<T> {
    /// Centre x (m).
    pub center_x: T,
    /// Centre y (m).
    pub center_y: T,
    /// Half-width (m).
    pub a: T,
    /// Height scale (m): the curve spans `[-b/2, b/2]` in y.
    pub b: T,
    /// Parameter rate (rad/s).
    pub rate: T,
    /// Parameter at `t = 0` (rad).
    pub phase: T,
}

impl<T: Real> Trajectory<T> for FigureEight<T> {
    fn sample(&self, t: T) -> TargetState<T> {
        let s = self.rate * t + self.phase;
        let r = self.rate;
        let (sn, cs) = s.sin_cos();
        let (s2, c2) = (T::TWO * s).sin_cos();
        from_derivatives(
            self.center_x + self.a * sn,
            self.center_y + self.b * T::HALF * s2,
            r * self.a * cs,
            r * self.b * c2,
            -r * r * self.a * sn,
            -T::TWO * r * r * self.b * s2,
            T::ZERO,
        )
    }
}

/// A sinusoid: from `(x0, y0)` along `heading` (rad) at forward speed `speed` (m/s), with a
/// lateral offset `amplitude sin(2 pi t / period)` (m, s).
///
/// ```
/// use waylay_core::trajectory::{Sinusoid, Trajectory};
/// let s = Sinusoid { x0: 0.0_f64, y0: 0.0, heading: 0.0, speed: 1.0, amplitude: 0.0, period: 1.0 };
/// assert!((s.sample(2.0).pose.x - 2.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid<T> {
    /// Start x (m).
    pub x0: T,
    /// Start y (m).
    pub y0: T,
    /// Mean direction of motion (rad).
    pub heading: T,
    /// Forward speed along the mean direction (m/s).
    pub speed: T,
    /// Lateral amplitude (m).
    pub amplitude: T,
    /// Period (s), `> 0`.
    pub period: T,
}

impl<T: Real> Trajectory<T> for Sinusoid<T> {
    fn sample(&self, t: T) -> TargetState<T> {
        let om = T::TAU / self.period;
        let (sn, cs) = (om * t).sin_cos();
        // In the curve's own frame, then rotated by `heading`.
        let (u, du, ddu) = (self.speed * t, self.speed, T::ZERO);
        let (v, dv, ddv) = (self.amplitude * sn, self.amplitude * om * cs, -self.amplitude * om * om * sn);
        let (sh, ch) = self.heading.sin_cos();
        let rot = |a: T, b: T| (ch * a - sh * b, sh * a + ch * b);
        let (x, y) = rot(u, v);
        let (dx, dy) = rot(du, dv);
        let (ddx, ddy) = rot(ddu, ddv);
        from_derivatives(self.x0 + x, self.y0 + y, dx, dy, ddx, ddy, self.heading)
    }
}
