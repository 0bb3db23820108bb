"""`waylay simulate FILE --mcap` read back by independent readers: the `mcap` package parses the
file, `rosbags` (its own ROS 2 Jazzy type store and CDR decoder) decodes every message, and each
schema's definitions are the standard ones, so Foxglove and `ros2 bag` decode them too. WAYLAY is
the CLI's binary."""

import json
import math
import os
import subprocess

from mcap.reader import make_reader
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

ROOT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "..")
SCENARIO = "docs/turtlebot3-burger/tuned-30hz.toml"
SEPARATOR = "=" * 80 + "\n"


def simulate(tmp_path):
    out = tmp_path / "run.mcap"
    # 20 s of the run: 600 ticks and the horizon are as many as a reader needs.
    run = subprocess.run([os.environ["WAYLAY"], "simulate", SCENARIO, "--set", "simulation.horizon=20",
                          "--mcap", str(out), "--json"],
                         cwd=ROOT, capture_output=True, text=True, check=True)
    return out, json.loads(run.stdout)


def definitions(schema_name, text):
    """Every type a ros2msg schema defines, parsed by rosbags from its own sections."""
    sections = text.split(SEPARATOR)
    types = get_types_from_msg(sections[0], schema_name)
    for section in sections[1:]:
        head, body = section.split("\n", 1)
        package, name = head.removeprefix("MSG: ").split("/")
        types.update(get_types_from_msg(body, f"{package}/msg/{name}"))
    return types


def test_every_message_decodes_with_the_standard_definitions_and_tells_the_run(tmp_path):
    out, summary = simulate(tmp_path)
    store = get_typestore(Stores.ROS2_JAZZY)
    seen, last = {}, {}
    with open(out, "rb") as f:
        reader = make_reader(f)
        assert reader.get_header().profile == "ros2"
        for schema, channel, message in reader.iter_messages():
            assert (schema.encoding, channel.message_encoding) == ("ros2msg", "cdr")
            for name, fields in definitions(schema.name, schema.data.decode()).items():
                assert fields == store.fielddefs[name], name
            msg = store.deserialize_cdr(message.data, schema.name)
            seen[channel.topic] = seen.get(channel.topic, 0) + 1
            last[channel.topic] = msg
    # 20 s at 30 Hz: 600 ticks and the horizon; the path once; an interception predicted
    # while the robot closes in.
    ticks = 601
    assert {t: seen[t] for t in ("/odom", "/cmd_vel", "/target/odom", "/tf")} == dict.fromkeys(
        ("/odom", "/cmd_vel", "/target/odom", "/tf"), ticks)
    assert seen["/reference"] == 1 and len(last["/reference"].poses) == 401
    assert 0 < seen.get("/interception", 0) <= ticks
    robot, target = last["/odom"].pose.pose.position, last["/target/odom"].pose.pose.position
    assert math.isclose(math.hypot(robot.x - target.x, robot.y - target.y), summary["final_distance_m"], rel_tol=1e-12)
    assert last["/odom"].header.frame_id == "odom" and last["/odom"].child_frame_id == "base_link"
    assert [t.child_frame_id for t in last["/tf"].transforms] == ["base_link", "target"]
