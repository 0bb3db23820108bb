//! `simulate --mcap`: the recording read back, here by waylay's own reader and in the slow tier
//! by independent ones (`mcap` and `rosbags` in Python, crates/ros/tests/interop/test_mcap.py).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn waylay(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap()
}

#[test]
fn a_recording_holds_the_runs_topics_and_is_replaced_only_when_it_is_waylays() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("run.mcap");
    let file = "scenarios/turtlebot3-burger.toml";
    let o = waylay(&["simulate", file, "--mcap", rec.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("wrote {}", rec.display())));
    let bytes = std::fs::read(&rec).unwrap();
    let mut topics = std::collections::BTreeMap::<String, usize>::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.channel.message_encoding, "cdr");
        *topics.entry(m.channel.topic.clone()).or_default() += 1;
    }
    // 60 s at 30 Hz and the horizon.
    for t in ["/odom", "/cmd_vel", "/target/odom", "/tf"] {
        assert_eq!(topics.get(t), Some(&1801), "{t}: {topics:?}");
    }
    assert_eq!(topics.get("/reference"), Some(&1));

    // Its own recording is replaced; a user's file of that name never is.
    assert!(waylay(&["simulate", file, "--mcap", rec.to_str().unwrap()]).status.success());
    let notes = dir.path().join("notes.mcap");
    std::fs::write(&notes, "mine").unwrap();
    let o = waylay(&["simulate", file, "--mcap", notes.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("was not written by waylay"));
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "mine");
    let o = waylay(&["simulate", file, "--mcap", file]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the scenario itself"));
    // Inside --out it would be lost when the folder is swapped in: refused before any work.
    let out = dir.path().join("out");
    let inside = out.join("run.mcap");
    let o = waylay(&["simulate", file, "--out", out.to_str().unwrap(), "--mcap", inside.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("is inside --out"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!out.exists() && !inside.exists());
}

#[test]
fn a_recording_is_streamed_to_disk_and_a_signal_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("long.mcap");
    // Ten minutes of the Burger: long enough to be stopped midway.
    let mut child = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(["simulate", "scenarios/turtlebot3-burger.toml", "--set", "simulation.horizon=600"])
        .args(["--mcap", rec.to_str().unwrap()])
        .current_dir(root())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The recording grows on disk as the run goes, under a temporary name.
    let partial = || {
        std::fs::read_dir(dir.path()).unwrap().filter_map(Result::ok).map(|e| e.path()).collect::<Vec<_>>()
    };
    let start = std::time::Instant::now();
    while !partial().iter().any(|p| p.metadata().is_ok_and(|m| m.len() > 100_000)) {
        assert!(
            start.elapsed().as_secs() < 60 && child.try_wait().unwrap().is_none(),
            "no recording grew on disk"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(partial(), Vec::<PathBuf>::new());
}

#[test]
#[ignore = "slow tier: the recording read by the mcap and rosbags Python packages (a venv; 3 s)"]
fn independent_readers_decode_every_message_with_the_standard_definitions() {
    let python = std::env::var_os("WAYLAY_PYTHON")
        .map_or_else(|| root().join("target/interop-venv/bin/python"), PathBuf::from);
    assert!(python.exists(), "{}: make the venv as .ci/run does, or set WAYLAY_PYTHON", python.display());
    let out = Command::new(&python)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "crates/ros/tests/interop/test_mcap.py"])
        .env("WAYLAY", env!("CARGO_BIN_EXE_waylay"))
        .current_dir(root())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
}
