//! Independent implementations against what waylay-ros sends: Eclipse Cyclone DDS's Python
//! binding as the robot (`tests/interop/test_cyclone.py`), inside a network namespace of its own.
//! The Python comes from `WAYLAY_PYTHON`, or the venv `.ci/run` makes in `target/interop-venv`
//! (`pip install cyclonedds mcap rosbags pytest`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The interpreter with the interop packages.
fn python() -> PathBuf {
    std::env::var_os("WAYLAY_PYTHON")
        .map_or_else(|| root().join("target/interop-venv/bin/python"), PathBuf::from)
}

#[test]
#[ignore = "slow tier: Cyclone DDS in Python as the robot (a venv with cyclonedds and pytest; 6 s)"]
fn a_robot_on_cyclone_dds_hears_the_node_and_is_stopped_by_it() {
    let python = python();
    assert!(python.exists(), "{}: make the venv as .ci/run does, or set WAYLAY_PYTHON", python.display());
    let netns = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/netns.sh");
    let out = Command::new(netns)
        .arg(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "crates/ros/tests/interop/test_cyclone.py"])
        .env("WAYLAY_ROS", env!("CARGO_BIN_EXE_waylay-ros"))
        .current_dir(root())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
}
