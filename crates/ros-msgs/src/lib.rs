//! The ROS 2 side of waylay that needs no DDS: the messages a differential-drive robot's
//! stack speaks (`nav_msgs/Odometry`, `geometry_msgs/Twist` and `TwistStamped`, `PoseStamped`,
//! `nav_msgs/Path`, `tf2_msgs/TFMessage`), their CDR bytes, conversions from waylay's states,
//! and MCAP recordings that Foxglove and `ros2 bag` open. The CLI's `--mcap` and the
//! `waylay-ros` node share it; the node alone carries a DDS stack.

#![forbid(unsafe_code)]

pub mod cdr;
pub mod convert;
pub mod msgs;
pub mod record;
pub mod schema;

pub use record::{McapWriter, RunRecorder};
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
