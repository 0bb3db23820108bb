//! waylay's states as ROS 2 messages and back: poses in the `odom` frame with REP 103's axes
//! (x forward, z up, yaw counter-clockwise), body velocities in the robot's frame.

use crate::msgs::*;
use waylay_core::{Pose as Pose2, TargetState, Velocity};

/// A ROS pose of the planar pose `p` (m, m, rad).
pub fn pose(p: &Pose2<f64>) -> Pose {
    Pose { position: Point { x: p.x, y: p.y, z: 0.0 }, orientation: Quaternion::from_yaw(p.theta) }
}

/// The planar pose of a ROS pose (its yaw; roll and pitch are a planar robot's 0).
pub fn planar(p: &Pose) -> Pose2<f64> {
    Pose2::new(p.position.x, p.position.y, p.orientation.yaw())
}

/// A differential drive's twist: `v` along x, `w` about z.
pub fn twist(u: Velocity<f64>) -> Twist {
    Twist {
        linear: Vector3 { x: u.v, ..Vector3::default() },
        angular: Vector3 { z: u.w, ..Vector3::default() },
    }
}

/// `(v, w)` of a twist.
pub fn velocity(t: &Twist) -> Velocity<f64> {
    Velocity::new(t.linear.x, t.angular.z)
}

/// A header of `stamp` in `frame`.
pub fn header(stamp: Time, frame: &str) -> Header {
    Header { stamp, frame_id: frame.to_owned() }
}

/// Odometry of a robot at `p` moving at `u`, in `frame` with its body `child`.
pub fn odometry(p: &Pose2<f64>, u: Velocity<f64>, stamp: Time, frame: &str, child: &str) -> Odometry {
    Odometry {
        header: header(stamp, frame),
        child_frame_id: child.to_owned(),
        pose: PoseWithCovariance { pose: pose(p), covariance: [0.0; 36] },
        twist: TwistWithCovariance { twist: twist(u), covariance: [0.0; 36] },
    }
}

/// The target state an odometry message gives: its pose, and its speed and turn rate.
pub fn target_of(o: &Odometry) -> TargetState<f64> {
    let u = velocity(&o.twist.twist);
    TargetState::new(planar(&o.pose.pose), u.v, u.w)
}

/// The `/tf` transform that puts `child` at `p` in `frame`.
pub fn transform(p: &Pose2<f64>, stamp: Time, frame: &str, child: &str) -> TransformStamped {
    let q = pose(p);
    TransformStamped {
        header: header(stamp, frame),
        child_frame_id: child.to_owned(),
        transform: Transform { translation: q.position, rotation: q.orientation },
    }
}

/// A path through the poses `poses`, each stamped `stamp`.
pub fn path(poses: &[Pose2<f64>], stamp: Time, frame: &str) -> Path {
    let poses = poses.iter().map(|p| PoseStamped { header: header(stamp, frame), pose: pose(p) }).collect();
    Path { header: header(stamp, frame), poses }
}
