//! The ROS 2 side of waylay that needs no DDS: the messages a differential-drive robot's
//! stack speaks (`nav_msgs/Odometry`, `geometry_msgs/Twist` and `TwistStamped`, `PoseStamped`,
//! `nav_msgs/Path`, `tf2_msgs/TFMessage`), their CDR bytes, conversions from waylay's states,
//! and MCAP recordings that Foxglove and `ros2 bag` open. The CLI's `--mcap` and the
//! `waylay-ros` node share it; the node alone carries a DDS stack.
//!
//! ```
//! use waylay_ros_msgs::{cdr, convert, msgs::{Odometry, Time}, RosMessage};
//! use waylay_core::{Pose, Velocity};
//! // A robot at (1, 2) heading 0.5 rad, at 0.2 m/s and 0.1 rad/s, as ROS 2 odometry.
//! let odom = convert::odometry(&Pose::new(1.0, 2.0, 0.5), Velocity::new(0.2, 0.1), Time::from_secs(3.0), "odom", "base_link");
//! let bytes = cdr::to_bytes(&odom).unwrap();
//! assert_eq!(&bytes[..4], &cdr::CDR_LE);
//! let back: Odometry = cdr::from_bytes(&bytes).unwrap();
//! assert!((convert::planar(&back.pose.pose).theta - 0.5).abs() < 1e-12);
//! assert_eq!(Odometry::dds_type_name(), "nav_msgs::msg::dds_::Odometry_");
//! ```

#![forbid(unsafe_code)]

pub mod cdr;
pub mod convert;
pub mod msgs;
pub mod record;
pub mod schema;

pub use record::{is_waylay_recording, reference_path, McapWriter, RunRecorder};
pub use schema::RosMessage;

/// The topics of a run, ROS 2's usual names by default; each can be remapped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topics {
    /// The robot's odometry (`/odom`).
    pub odom: String,
    /// The velocity command (`/cmd_vel`).
    pub cmd_vel: String,
    /// The target's state (`/target/odom`).
    pub target: String,
    /// The reference's path (`/reference`).
    pub reference: String,
    /// The predicted interception point (`/interception`).
    pub interception: String,
}

impl Default for Topics {
    fn default() -> Self {
        Self {
            odom: "/odom".into(),
            cmd_vel: "/cmd_vel".into(),
            target: "/target/odom".into(),
            reference: "/reference".into(),
            interception: "/interception".into(),
        }
    }
}

/// The frames of a run, REP 105's names by default.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frames {
    /// The world-fixed odometry frame (`odom`).
    pub odom: String,
    /// The robot's body (`base_link`; `base_footprint` on a TurtleBot3).
    pub base: String,
    /// The target's body (`target`).
    pub target: String,
}

impl Default for Frames {
    fn default() -> Self {
        Self { odom: "odom".into(), base: "base_link".into(), target: "target".into() }
    }
}
