"""Interop with an independent DDS: Eclipse Cyclone DDS (one of ROS 2's own middlewares)
publishes a robot's and a target's odometry on `rt/odom` and `rt/target/odom` with ROS 2's type
names, and reads the `cmd_vel` that `waylay-ros drive` sends on `rt/cmd_vel`: the node is heard
and understood by a robot running ROS 2 on Cyclone DDS. Run inside a network namespace of its own
(crates/ros/tests/netns.sh); WAYLAY_ROS is the node's binary."""

import json
import math
import os
import signal
import subprocess
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.qos import Policy, Qos
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

from ros2_types import Header, Odometry, Point, Pose, PoseWithCovariance, Quaternion, Time, TwistStamped

DOMAIN = 23
ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
SCENARIO = "docs/turtlebot3-burger/tuned-30hz.toml"
RELIABLE = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(10))


def odometry(t, x, y, theta, child):
    sec = int(t)
    header = Header(stamp=Time(sec=sec, nanosec=int((t - sec) * 1e9)), frame_id="odom")
    q = Quaternion(z=math.sin(theta / 2), w=math.cos(theta / 2))
    pose = PoseWithCovariance(pose=Pose(position=Point(x=x, y=y), orientation=q))
    return Odometry(header=header, child_frame_id=child, pose=pose)


class Robot:
    """A robot at (2, 0) facing away from a target on the 0.5 m circle, both on Cyclone DDS."""

    def __init__(self):
        dp = DomainParticipant(DOMAIN)
        self.odom = DataWriter(dp, Topic(dp, "rt/odom", Odometry), qos=RELIABLE)
        self.target = DataWriter(dp, Topic(dp, "rt/target/odom", Odometry), qos=RELIABLE)
        self.cmd = DataReader(dp, Topic(dp, "rt/cmd_vel", TwistStamped), qos=RELIABLE)
        self.t = 1000.0

    def publish(self, odom=None):
        self.t += 1 / 30
        self.odom.write(odom or odometry(self.t, 2.0, 0.0, 0.0, "base_link"))
        target = odometry(self.t, 0.5, 0.0, math.pi / 2, "target")
        target.twist.twist.linear.x, target.twist.twist.angular.z = 0.1, 0.2
        self.target.write(target)

    def commands(self, seconds, odom=True):
        """Publishes for `seconds` (or only the target, without odometry) and returns the
        (v, w) of every command heard meanwhile."""
        heard, end = [], time.monotonic() + seconds
        while time.monotonic() < end:
            if odom:
                self.publish()
            else:
                self.t += 1 / 30
                self.target.write(odometry(self.t, 0.5, 0.0, math.pi / 2, "target"))
            time.sleep(1 / 30)
            heard += [(m.twist.linear.x, m.twist.angular.z) for m in self.cmd.take(N=100)]
        return heard


def start_node():
    return subprocess.Popen(
        [os.environ["WAYLAY_ROS"], "drive", SCENARIO, "--domain-id", str(DOMAIN), "--timeout", "0.3", "--json"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def test_a_cyclone_dds_robot_hears_commands_within_its_limits_zero_when_lost_and_zero_at_the_stop():
    robot, node = Robot(), start_node()
    try:
        driving = robot.commands(3.0)
        moving = [c for c in driving if c != (0.0, 0.0)]
        assert len(moving) >= 30, driving
        # The Burger's limits: 0.22 m/s, 2.84 rad/s.
        assert all(abs(v) <= 0.22 + 1e-12 and abs(w) <= 2.84 + 1e-12 for v, w in moving)

        # Messages a driver must drop: a NaN, a stamp from the past, an unknown covariance.
        nan = odometry(robot.t + 0.01, float("nan"), 0.0, 0.0, "base_link")
        past = odometry(robot.t - 10.0, 2.0, 0.0, 0.0, "base_link")
        unknown = odometry(robot.t + 0.02, 2.0, 0.0, 0.0, "base_link")
        unknown.pose.covariance[0] = -1.0
        for bad in (nan, past, unknown):
            robot.odom.write(bad)
            time.sleep(0.01)

        # The odometry stops: after the timeout, zero commands only; it returns: driving again.
        lost = robot.commands(1.0, odom=False)
        assert lost[-10:] == [(0.0, 0.0)] * 10, lost
        back = robot.commands(1.0)
        assert any(c != (0.0, 0.0) for c in back[-10:]), back

        node.send_signal(signal.SIGTERM)
        out, err = node.communicate(timeout=10)
        time.sleep(0.3)
        last = [(m.twist.linear.x, m.twist.angular.z) for m in robot.cmd.take(N=100)]
        assert node.returncode == 0, err
        assert last and last[-1] == (0.0, 0.0), last
        report = json.loads(out)
        counts = report["odometry"]
        assert (counts["not_finite"], counts["backwards"], counts["unknown_covariance"]) == (1, 1, 1), report
        assert report["lost"] >= 1 and "no odometry" in err, err
    finally:
        if node.poll() is None:
            node.kill()
