//! What a robot's own sensors make of the truth: quantised wheel encoders, and a noisy fix of
//! the target with its velocity estimated from the fixes.

use crate::{wrap_angle, Pose, Real, TargetState, Velocity, WheelSpeeds};

/// How the robot sees the target it follows: a fix of its pose with Gaussian noise at every
/// control tick, and its speed and turn rate estimated from the fixes (finite differences over
/// the control period through a first-order low-pass filter), since a robot is not told them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetSensing<T> {
    /// Standard deviation of the target's measured x and y (m).
    pub position_std: T,
    /// Standard deviation of its measured heading (rad).
    pub heading_std: T,
    /// Time constant of the low-pass filter on the estimated velocity (s, > 0).
    pub filter_time_constant: T,
}

/// Wheel encoders of `counts` per revolution: each wheel's angle, integrated from the plant's
/// wheel speeds, read as whole counts at every control tick; the speed is the counts since the
/// last tick over the period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Encoders<T> {
    counts: T,
    angle: [T; 2],
    read: [T; 2],
}

impl<T: Real> Encoders<T> {
    pub(super) fn new(counts: u32) -> Self {
        Self { counts: T::lit(f64::from(counts.max(1))), angle: [T::ZERO; 2], read: [T::ZERO; 2] }
    }

    /// The wheels turned at `wheels` (rad/s) for `dt` (s).
    pub(super) fn advance(&mut self, wheels: WheelSpeeds<T>, dt: T) {
        let [r, l] = &mut self.angle;
        *r += wheels.right * dt;
        *l += wheels.left * dt;
    }

    /// The wheel speeds (rad/s) the counts since the last reading give over `period` (s).
    pub(super) fn read(&mut self, period: T) -> WheelSpeeds<T> {
        let per_count = T::TWO * T::PI / self.counts;
        let count = |angle: T| libm::floor((angle / per_count).to_f64());
        let now = self.angle.map(|a| T::lit(count(a)) * per_count);
        let [r0, l0] = self.read;
        self.read = now;
        let [r1, l1] = now;
        WheelSpeeds { right: (r1 - r0) / period, left: (l1 - l0) / period }
    }
}

/// The follower's estimate of the target's velocity from successive fixes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TargetEstimate<T> {
    last: Option<Pose<T>>,
    velocity: [T; 2],
    rate: T,
}

impl<T: Real> TargetEstimate<T> {
    /// The target as seen from the fix `fix` one control period `period` (s) after the last,
    /// through a low-pass of time constant `tau` (s); before the second fix its speed is 0.
    pub fn update(&mut self, fix: Pose<T>, period: T, tau: T) -> TargetState<T> {
        if let Some(last) = self.last {
            let gain = period / (tau + period);
            let raw = [(fix.x - last.x) / period, (fix.y - last.y) / period];
            for (f, r) in self.velocity.iter_mut().zip(raw) {
                *f += gain * (r - *f);
            }
            self.rate += gain * (wrap_angle(fix.theta - last.theta) / period - self.rate);
        }
        self.last = Some(fix);
        let (sin, cos) = fix.theta.sin_cos();
        let [vx, vy] = self.velocity;
        let v = Velocity::new(vx * cos + vy * sin, self.rate);
        TargetState { pose: fix, v: v.v, w: v.w, accel: T::ZERO }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_encoder_reads_whole_counts() {
        // 4 counts per revolution (pi/2 each): 1 rad/s for 1 s is 0.64 of a count, read as 0;
        // 2 s later 3 rad is one count (pi/2 rad) since the last reading: pi/4 rad/s over 2 s.
        let mut e = Encoders::<f64>::new(4);
        e.advance(WheelSpeeds { right: 1.0, left: -1.0 }, 1.0);
        let first = e.read(1.0);
        assert_eq!((first.right, first.left), (0.0, -core::f64::consts::FRAC_PI_2));
        e.advance(WheelSpeeds { right: 1.0, left: 0.0 }, 2.0);
        let second = e.read(2.0);
        assert!((second.right - core::f64::consts::FRAC_PI_4).abs() < 1e-15 && second.left == 0.0);
    }

    #[test]
    fn exact_fixes_of_a_straight_run_give_its_speed() {
        // 1 m/s along y; after the filter settles the estimate is 1 m/s and 0 rad/s.
        let mut e = TargetEstimate::<f64>::default();
        let mut seen = TargetState::default();
        for k in 0..200 {
            let fix = Pose::new(0.0, 0.1 * f64::from(k), core::f64::consts::FRAC_PI_2);
            seen = e.update(fix, 0.1, 0.2);
        }
        assert!((seen.v - 1.0).abs() < 1e-9 && seen.w.abs() < 1e-12, "{seen:?}");
    }
}
