//! What a robot driver does with a message before it trusts it: a field that is not finite, an
//! orientation that is not a rotation, a stamp that does not move forward, or a covariance that
//! says "unknown" (ROS's `-1` in its first element) drops the message, and each reason is counted.

use waylay_ros_msgs::msgs::{Odometry, Pose, PoseStamped, Time};

/// Why a message was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dropped {
    /// A position, orientation, velocity or covariance that is NaN or infinite.
    NotFinite,
    /// An orientation quaternion of zero length: no rotation.
    NotARotation,
    /// A stamp at or before the last accepted one.
    Backwards,
    /// A pose or twist covariance whose first element is `-1` (ROS: unknown).
    UnknownCovariance,
}

/// The count of each reason, and of the accepted messages.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Accepted.
    pub accepted: u64,
    /// Dropped: not finite.
    pub not_finite: u64,
    /// Dropped: not a rotation.
    pub not_a_rotation: u64,
    /// Dropped: time ran backwards.
    pub backwards: u64,
    /// Dropped: covariance unknown.
    pub unknown_covariance: u64,
}

/// The checks of one topic: its last accepted stamp and its counts.
#[derive(Clone, Debug, Default)]
pub struct Guard {
    last: Option<Time>,
    /// What it has seen.
    pub counts: Counts,
}

fn pose_finite(p: &Pose) -> bool {
    let (a, q) = (p.position, p.orientation);
    [a.x, a.y, a.z, q.x, q.y, q.z, q.w].iter().all(|v| v.is_finite())
}

fn rotation(p: &Pose) -> bool {
    let q = p.orientation;
    q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w > 1e-12
}

impl Guard {
    /// Checks an odometry message; `Ok` admits it and moves the clock on.
    pub fn odometry(&mut self, o: &Odometry) -> Result<(), Dropped> {
        let t = o.twist.twist;
        let twist = [t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z];
        let covariances = o.pose.covariance.iter().chain(&o.twist.covariance);
        let finite = pose_finite(&o.pose.pose) && twist.iter().chain(covariances).all(|v| v.is_finite());
        let unknown = o.pose.covariance[0] == -1.0 || o.twist.covariance[0] == -1.0;
        self.admit(o.header.stamp, finite, rotation(&o.pose.pose), unknown)
    }

    /// Checks a stamped pose.
    pub fn pose(&mut self, p: &PoseStamped) -> Result<(), Dropped> {
        self.admit(p.header.stamp, pose_finite(&p.pose), rotation(&p.pose), false)
    }

    fn admit(&mut self, stamp: Time, finite: bool, rotation: bool, unknown: bool) -> Result<(), Dropped> {
        let verdict = if !finite {
            Err(Dropped::NotFinite)
        } else if !rotation {
            Err(Dropped::NotARotation)
        } else if unknown {
            Err(Dropped::UnknownCovariance)
        } else if self.last.is_some_and(|last| stamp <= last) {
            Err(Dropped::Backwards)
        } else {
            Ok(())
        };
        let c = &mut self.counts;
        match verdict {
            Ok(()) => {
                c.accepted += 1;
                self.last = Some(stamp);
            }
            Err(Dropped::NotFinite) => c.not_finite += 1,
            Err(Dropped::NotARotation) => c.not_a_rotation += 1,
            Err(Dropped::Backwards) => c.backwards += 1,
            Err(Dropped::UnknownCovariance) => c.unknown_covariance += 1,
        }
        verdict
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use waylay_ros_msgs::convert::odometry;

    fn at(sec: i32) -> Odometry {
        let p = waylay_core::Pose::new(1.0, 2.0, 0.5);
        odometry(&p, waylay_core::Velocity::new(0.1, 0.2), Time { sec, nanosec: 0 }, "odom", "base_link")
    }

    #[test]
    fn each_bad_message_is_dropped_for_its_reason_and_counted() {
        let mut g = Guard::default();
        assert_eq!(g.odometry(&at(1)), Ok(()));
        assert_eq!(g.odometry(&at(1)), Err(Dropped::Backwards));
        let mut nan = at(2);
        nan.twist.twist.linear.x = f64::NAN;
        assert_eq!(g.odometry(&nan), Err(Dropped::NotFinite));
        let mut inf = at(2);
        inf.pose.covariance[35] = f64::INFINITY;
        assert_eq!(g.odometry(&inf), Err(Dropped::NotFinite));
        let mut unknown = at(2);
        unknown.pose.covariance[0] = -1.0;
        assert_eq!(g.odometry(&unknown), Err(Dropped::UnknownCovariance));
        let mut zero = at(2);
        zero.pose.pose.orientation = waylay_ros_msgs::msgs::Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 0.0 };
        assert_eq!(g.odometry(&zero), Err(Dropped::NotARotation));
        assert_eq!(g.odometry(&at(2)), Ok(()));
        assert_eq!(g.odometry(&at(0)), Err(Dropped::Backwards));
        let c = g.counts;
        assert_eq!(
            (c.accepted, c.backwards, c.not_finite, c.unknown_covariance, c.not_a_rotation),
            (2, 2, 2, 1, 1)
        );
    }
}
