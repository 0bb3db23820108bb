//! The target as the robot holds it from a live topic: its speed and turn rate from the message
//! (odometry) or estimated from successive fixes (a pose), then the scenario's stand-off, as the
//! simulator applies it to a known path: `standoff_behind` as the target's state that long ago,
//! `standoff_lateral` beside it (`waylay_core::trajectory::beside`).

use std::collections::VecDeque;
use waylay_core::sim::TargetEstimate;
use waylay_core::trajectory::beside;
use waylay_core::{Pose, TargetState, Velocity};

/// The follower's view of the target.
#[derive(Clone, Debug)]
pub struct Follower {
    /// Past states with their stamps (s), oldest first, as long as the delay needs.
    history: VecDeque<(f64, TargetState<f64>)>,
    delay: f64,
    lateral: f64,
    /// The velocity estimate from fixes and its filter's time constant (s), when the target's
    /// velocity is not given.
    estimate: Option<(TargetEstimate<f64>, f64)>,
}

impl Follower {
    /// A follower `delay` (s) behind and `lateral` (m) to the left; `estimate_tau` (s) estimates
    /// the target's velocity from its fixes through that low-pass, `None` takes it as given.
    pub fn new(delay: f64, lateral: f64, estimate_tau: Option<f64>) -> Self {
        let estimate = estimate_tau.map(|tau| (TargetEstimate::default(), tau));
        Self { history: VecDeque::new(), delay, lateral, estimate }
    }

    /// Takes a fix `pose` stamped `stamp` (s, later than the last), with the target's own
    /// velocity where the message gives it.
    pub fn sense(&mut self, stamp: f64, pose: Pose<f64>, velocity: Option<Velocity<f64>>) {
        let last = self.history.back().map(|(t, _)| *t);
        let state = match (&mut self.estimate, velocity) {
            (Some((e, tau)), _) => match last {
                Some(t0) => e.update(pose, stamp - t0, *tau),
                None => e.update(pose, 1.0, *tau),
            },
            (None, Some(u)) => TargetState::new(pose, u.v, u.w),
            (None, None) => TargetState::new(pose, 0.0, 0.0),
        };
        self.history.push_back((stamp, state));
        // Keep the newest state at or before `stamp - delay`, and everything after it.
        while self.history.len() > 1 && self.history[1].0 <= stamp - self.delay {
            self.history.pop_front();
        }
    }

    /// The point to track now: the state `delay` before the newest (the oldest kept until the
    /// history is that long), moved `lateral` beside it. `None` before any fix.
    pub fn target(&self) -> Option<TargetState<f64>> {
        let (_, s) = self.history.front()?;
        Some(beside(*s, self.lateral))
    }

    /// Forgets the target (after it was lost): the next fix starts afresh.
    pub fn clear(&mut self) {
        self.history.clear();
        if let Some((e, _)) = &mut self.estimate {
            *e = TargetEstimate::default();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standoff_is_the_target_delay_ago_and_beside_it() {
        // A target at 1 m/s along x, a fix every 0.1 s: 0.5 s behind is 0.5 m back; 0.2 m to
        // its left is +0.2 in y.
        let mut f = Follower::new(0.5, 0.2, None);
        assert_eq!(f.target(), None);
        for k in 0..=20 {
            let t = 0.1 * f64::from(k);
            f.sense(t, Pose::new(t, 0.0, 0.0), Some(Velocity::new(1.0, 0.0)));
        }
        let s = f.target().unwrap();
        assert!((s.pose.x - 1.5).abs() < 1e-9 && (s.pose.y - 0.2).abs() < 1e-12 && s.v == 1.0, "{s:?}");
    }

    #[test]
    fn a_target_seen_by_its_pose_alone_gets_its_speed_estimated() {
        let mut f = Follower::new(0.0, 0.0, Some(0.2));
        for k in 0..200 {
            let t = 0.1 * f64::from(k);
            f.sense(t, Pose::new(0.0, 0.5 * t, core::f64::consts::FRAC_PI_2), None);
        }
        let s = f.target().unwrap();
        assert!((s.v - 0.5).abs() < 1e-9 && s.w.abs() < 1e-12, "{s:?}");
    }
}
