//! Wheel-encoder odometry: the pose and body velocity a firmware knows, from the counts of two
//! incremental encoders (dead reckoning of eq. 1 with the wheel increments of one period).

use crate::{Pose, Real, Velocity};

/// Dead reckoning from two wheel encoders.
///
/// Each period the count increments `dn_R`, `dn_L` give the wheel angles `dphi = 2 pi dn / N`
/// (N counts a turn), the distance `ds = R (dphi_R + dphi_L) / 2` and the turn
/// `dtheta = R (dphi_R - dphi_L) / (2 L)`; the pose advances along the chord at the mid-heading,
/// `x += ds cos(theta + dtheta/2)`, `y += ds sin(theta + dtheta/2)`, exact for an arc up to
/// `O(dtheta^3)`. The velocity is the increments over the period.
///
/// ```
/// use waylay_core::{Odometry, Pose};
/// let mut o = Odometry::new(Pose::new(0.0_f64, 0.0, 0.0), 0.15, 0.03, 4096);
/// // One wheel turn of both wheels: 2 pi R = 0.1885 m straight ahead.
/// let (pose, vel) = o.update(4096, 4096, 1.0);
/// assert!((pose.x - 2.0 * core::f64::consts::PI * 0.03).abs() < 1e-12 && pose.y == 0.0);
/// assert!((vel.v - pose.x).abs() < 1e-12 && vel.w == 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Odometry<T> {
    /// The pose so far.
    pub pose: Pose<T>,
    /// Half the track width `L` (m).
    pub half_track: T,
    /// Wheel radius `R` (m).
    pub wheel_radius: T,
    /// Encoder counts per wheel turn.
    pub counts_per_turn: u32,
    last: (i32, i32),
}

impl<T: Real> Odometry<T> {
    /// Odometry from `start`, with the counters at 0.
    pub fn new(start: Pose<T>, half_track: T, wheel_radius: T, counts_per_turn: u32) -> Self {
        Self { pose: start, half_track, wheel_radius, counts_per_turn: counts_per_turn.max(1), last: (0, 0) }
    }

    /// Takes the counters' readings `(right, left)` (they may wrap around) after a period of
    /// `dt` seconds; returns the pose and the body velocity over the period (m/s, rad/s).
    pub fn update(&mut self, right: i32, left: i32, dt: T) -> (Pose<T>, Velocity<T>) {
        let (dr, dl) = (right.wrapping_sub(self.last.0), left.wrapping_sub(self.last.1));
        self.last = (right, left);
        let per_count = T::TAU / T::lit(f64::from(self.counts_per_turn));
        let (phi_r, phi_l) = (T::lit(f64::from(dr)) * per_count, T::lit(f64::from(dl)) * per_count);
        let ds = self.wheel_radius * (phi_r + phi_l) * T::HALF;
        let dtheta = self.wheel_radius * (phi_r - phi_l) / (T::TWO * self.half_track);
        let (s, c) = (self.pose.theta + dtheta * T::HALF).sin_cos();
        self.pose = Pose::new(self.pose.x + ds * c, self.pose.y + ds * s, self.pose.theta + dtheta);
        let velocity = if dt > T::ZERO { Velocity::new(ds / dt, dtheta / dt) } else { Velocity::default() };
        (self.pose, velocity)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_in_place_and_an_arc() {
        // Opposite increments of a quarter turn of the wheel: dtheta = R (pi/2 + pi/2) / (2 L).
        let mut o = Odometry::new(Pose::new(1.0_f64, 2.0, 0.0), 0.15, 0.03, 400);
        let (p, v) = o.update(100, -100, 0.5);
        assert!((p.theta - 0.03 * core::f64::consts::PI / 0.3).abs() < 1e-12);
        assert!((p.x - 1.0).abs() < 1e-15 && (p.y - 2.0).abs() < 1e-15 && v.v.abs() < 1e-15);
        assert!((v.w - p.theta / 0.5).abs() < 1e-12);
        // A circle of radius 1 m driven in 1000 small steps closes on itself.
        let (l, r) = (0.15_f64, 0.03);
        let mut o = Odometry::new(Pose::new(0.0, 0.0, 0.0), l, r, 1 << 20);
        let turn = |side: f64| {
            side * core::f64::consts::TAU / r / 1000.0 / core::f64::consts::TAU * f64::from(1u32 << 20)
        };
        let (mut nr, mut nl) = (0.0f64, 0.0f64);
        for _ in 0..1000 {
            nr += turn(1.0 + l);
            nl += turn(1.0 - l);
            o.update(nr.round() as i32, nl.round() as i32, 1e-3);
        }
        assert!(o.pose.x.abs() < 1e-4 && o.pose.y.abs() < 1e-4, "{:?}", o.pose);
    }

    #[test]
    fn counters_that_wrap_around_count_on() {
        let mut o = Odometry::new(Pose::new(0.0_f64, 0.0, 0.0), 0.15, 0.03, 4096);
        o.update(i32::MAX - 10, i32::MAX - 10, 1.0);
        let before = o.pose.x;
        let (p, _) = o.update(i32::MIN + 9, i32::MIN + 9, 1.0);
        // 20 counts forward, not 2^32 back.
        assert!((p.x - before - 20.0 * core::f64::consts::TAU * 0.03 / 4096.0).abs() < 1e-9);
    }
}
