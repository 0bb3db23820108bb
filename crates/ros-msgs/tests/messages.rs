//! The messages' bytes and names against ROS 2's, derived by hand.

use waylay_ros_msgs::cdr::{from_bytes, to_bytes};
use waylay_ros_msgs::msgs::*;
use waylay_ros_msgs::RosMessage;

#[test]
fn a_twist_is_its_header_then_six_little_endian_doubles() {
    let t =
        Twist { linear: Vector3 { x: 0.25, y: 0.0, z: 0.0 }, angular: Vector3 { x: 0.0, y: 0.0, z: -1.5 } };
    let bytes = to_bytes(&t).unwrap();
    let mut expected = vec![0x00, 0x01, 0x00, 0x00];
    for v in [0.25f64, 0.0, 0.0, 0.0, 0.0, -1.5] {
        expected.extend(v.to_le_bytes());
    }
    assert_eq!(bytes, expected);
    assert_eq!(from_bytes::<Twist>(&bytes).unwrap(), t);
}

#[test]
fn a_stamped_twist_aligns_its_doubles_after_the_frame_name() {
    // sec 7, nanosec 5, frame "base_link" (length 10 with its NUL, then 2 bytes of padding to
    // the 8-byte alignment of the doubles, counted from after the encapsulation header).
    let m = TwistStamped {
        header: Header { stamp: Time { sec: 7, nanosec: 5 }, frame_id: "base_link".into() },
        twist: Twist::default(),
    };
    let bytes = to_bytes(&m).unwrap();
    let mut expected = vec![0x00, 0x01, 0x00, 0x00, 7, 0, 0, 0, 5, 0, 0, 0, 10, 0, 0, 0];
    expected.extend(b"base_link\0");
    expected.extend([0, 0]);
    expected.extend([0u8; 48]);
    assert_eq!(bytes, expected);
    assert_eq!(from_bytes::<TwistStamped>(&bytes).unwrap(), m);
}

#[test]
fn odometry_round_trips_with_its_covariances() {
    let mut o = Odometry { child_frame_id: "base_footprint".into(), ..Odometry::default() };
    o.pose.covariance[35] = 0.01;
    o.twist.twist.angular.z = 0.3;
    assert_eq!(from_bytes::<Odometry>(&to_bytes(&o).unwrap()).unwrap(), o);
    assert!(from_bytes::<Odometry>(&[0x00, 0x01]).is_err());
    assert!(from_bytes::<Odometry>(&[0x00, 0x07, 0, 0, 1, 2, 3]).unwrap_err().contains("not plain CDR"));
}

#[test]
fn names_and_times_are_ros_2s() {
    assert_eq!(Odometry::type_name(), "nav_msgs/msg/Odometry");
    assert_eq!(Odometry::dds_type_name(), "nav_msgs::msg::dds_::Odometry_");
    assert_eq!(TfMessage::type_name(), "tf2_msgs/msg/TFMessage");
    let def = TwistStamped::definition();
    assert!(def.starts_with("std_msgs/Header header\nTwist twist\n"));
    assert!(def.contains("\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"));
    assert_eq!(Time::from_secs(12.25), Time { sec: 12, nanosec: 250_000_000 });
    assert_eq!(Time::from_secs(1.9999999999), Time { sec: 2, nanosec: 0 });
    assert_eq!(Time { sec: 3, nanosec: 5 }.as_nanos(), 3_000_000_005);
    for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
        assert!((Quaternion::from_yaw(yaw).yaw() - yaw).abs() < 1e-12);
    }
}
