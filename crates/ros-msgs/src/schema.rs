//! Each message's ROS 2 type name and its `.msg` definition with those it uses, in the
//! `ros2msg` form MCAP schemas carry (what `ros2 bag record` writes and Foxglove reads).

use crate::msgs::*;

const SEPARATOR: &str = "================================================================================\n";

const TIME: (&str, &str) = ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n");
const HEADER: (&str, &str) = ("std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n");
const VECTOR3: (&str, &str) = ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n");
const POINT: (&str, &str) = ("geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n");
const QUATERNION: (&str, &str) =
    ("geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n");
const POSE: (&str, &str) = ("geometry_msgs/Pose", "Point position\nQuaternion orientation\n");
const TWIST: (&str, &str) = ("geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n");
const POSE_COV: (&str, &str) = ("geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n");
const TWIST_COV: (&str, &str) =
    ("geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n");
const POSE_STAMPED: (&str, &str) = ("geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n");
const TRANSFORM: (&str, &str) = ("geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n");
const TRANSFORM_STAMPED: (&str, &str) = (
    "geometry_msgs/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
);

/// A message with its ROS 2 identity.
pub trait RosMessage: serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// The package (`nav_msgs`).
    const PACKAGE: &'static str;
    /// The type's name within it (`Odometry`).
    const NAME: &'static str;
    /// The type's own fields, as its `.msg` file has them.
    const FIELDS: &'static str;
    /// The definitions it uses, in the order they first appear.
    const USES: &'static [(&'static str, &'static str)];

    /// The ROS 2 type name, `nav_msgs/msg/Odometry`.
    fn type_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }

    /// The DDS type name ROS 2 uses on the wire, `nav_msgs::msg::dds_::Odometry_`.
    fn dds_type_name() -> String {
        format!("{}::msg::dds_::{}_", Self::PACKAGE, Self::NAME)
    }

    /// The `ros2msg` schema: the fields, then each definition used after a separator line and
    /// its `MSG: package/Type` line.
    fn definition() -> String {
        let mut text = String::from(Self::FIELDS);
        for (name, fields) in Self::USES {
            text.push_str(SEPARATOR);
            text.push_str(&format!("MSG: {name}\n{fields}"));
        }
        text
    }
}

macro_rules! ros_message {
    ($ty:ty, $package:literal, $name:literal, $fields:expr, [$($uses:expr),*]) => {
        impl RosMessage for $ty {
            const PACKAGE: &'static str = $package;
            const NAME: &'static str = $name;
            const FIELDS: &'static str = $fields;
            const USES: &'static [(&'static str, &'static str)] = &[$($uses),*];
        }
    };
}

ros_message!(Twist, "geometry_msgs", "Twist", TWIST.1, [VECTOR3]);
ros_message!(
    TwistStamped,
    "geometry_msgs",
    "TwistStamped",
    "std_msgs/Header header\nTwist twist\n",
    [HEADER, TIME, TWIST, VECTOR3]
);
ros_message!(
    PoseStamped,
    "geometry_msgs",
    "PoseStamped",
    POSE_STAMPED.1,
    [HEADER, TIME, POSE, POINT, QUATERNION]
);
ros_message!(
    PointStamped,
    "geometry_msgs",
    "PointStamped",
    "std_msgs/Header header\nPoint point\n",
    [HEADER, TIME, POINT]
);
ros_message!(
    Odometry,
    "nav_msgs",
    "Odometry",
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist\n",
    [HEADER, TIME, POSE_COV, POSE, POINT, QUATERNION, TWIST_COV, TWIST, VECTOR3]
);
ros_message!(
    Path,
    "nav_msgs",
    "Path",
    "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
    [HEADER, TIME, POSE_STAMPED, POSE, POINT, QUATERNION]
);
ros_message!(
    TfMessage,
    "tf2_msgs",
    "TFMessage",
    "geometry_msgs/TransformStamped[] transforms\n",
    [TRANSFORM_STAMPED, HEADER, TIME, TRANSFORM, VECTOR3, QUATERNION]
);
