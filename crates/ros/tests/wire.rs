//! waylay-ros on a real DDS wire, every participant inside a network namespace of its own that
//! holds only `lo` (tests/netns.sh), each test on its own domain id.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use waylay_core::sim::Simulation;
use waylay_ros_msgs::cdr;
use waylay_ros_msgs::convert::planar;
use waylay_ros_msgs::msgs::Odometry;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs the shell script `script` in a namespace of its own, with `$B` the node's binary.
fn in_netns(script: &str) -> Output {
    let netns = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/netns.sh");
    Command::new(netns)
        .args(["sh", "-c", script])
        .env("B", env!("CARGO_BIN_EXE_waylay-ros"))
        .current_dir(root())
        .output()
        .expect("tests/netns.sh runs (unshare and ip, as root)")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The robot's path in a recording: `(t, x, y)` of each `/odom` message.
fn odom_path(file: &Path) -> Vec<(f64, f64, f64)> {
    let bytes = std::fs::read(file).unwrap();
    let mut path = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/odom" {
            assert_eq!(m.channel.schema.as_ref().unwrap().name, "nav_msgs/msg/Odometry");
            let o: Odometry = cdr::from_bytes(&m.data).unwrap();
            let p = planar(&o.pose.pose);
            path.push((o.header.stamp.as_secs(), p.x, p.y));
        }
    }
    path
}

#[test]
fn a_node_with_nothing_to_hear_sends_only_zero_commands() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("drive.mcap");
    let o = in_netns(&format!(
        "$B drive docs/turtlebot3-burger/tuned-30hz.toml --domain-id 11 --timeout 0.2 --duration 1 --json --record {}",
        rec.display()
    ));
    assert!(o.status.success(), "{}", text(&o.stderr));
    let report: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // Ticks start once the timeout passes without odometry, all of them zero.
    let ticks = report["ticks"].as_u64().unwrap();
    assert!(ticks >= 20, "{report}");
    assert_eq!((report["commands"].as_u64(), report["zero_commands"].as_u64()), (Some(0), Some(ticks)));
    // The recording holds each command sent, and the zero sent at the stop is not in it.
    let bytes = std::fs::read(&rec).unwrap();
    let sent =
        mcap::MessageStream::new(&bytes).unwrap().filter(|m| m.as_ref().unwrap().channel.topic == "/cmd_vel");
    assert_eq!(sent.count() as u64, ticks);
}

/// The node with `args`, in a namespace of its own all the same: a refusal that failed to come
/// would otherwise join the host's network.
fn node(args: &str) -> Output {
    in_netns(&format!("$B {args}"))
}

#[test]
fn a_scenario_the_node_cannot_run_is_refused_before_it_joins() {
    for (file, why) in [
        ("scenarios/paper-circle.toml", "this node keeps at most 100 Hz"),
        ("scenarios/real-robot.toml", "[estimator] filters encoder and torque readings"),
    ] {
        let o = node(&format!("drive {file} --domain-id 13"));
        assert_eq!(o.status.code(), Some(2), "{file}");
        assert!(text(&o.stderr).contains(why), "{file}: {}", text(&o.stderr));
    }
    for (args, why) in [
        ("--timeout=-1", "--timeout -1: expected a finite number of seconds > 0"),
        ("--duration 1e300", "--duration 1e300: expected a finite number of seconds > 0"),
        ("--timeout inf", "--timeout inf: expected a finite number of seconds > 0"),
        ("--odom-topic /odom/", "--odom-topic: topic \"/odom/\": not a ROS 2 topic name"),
        ("--cmd-vel-topic 'cmd vel'", "--cmd-vel-topic: topic \"cmd vel\": not a ROS 2 topic name"),
        ("--node-name 9lives", "--node-name \"9lives\""),
    ] {
        let o = node(&format!("drive docs/turtlebot3-burger/tuned-30hz.toml --domain-id 13 {args}"));
        assert_eq!(o.status.code(), Some(2), "{args}");
        assert!(text(&o.stderr).contains(why), "{args}: {}", text(&o.stderr));
    }
    // A domain whose ports would overflow is refused by its flag, not a panic in DDS.
    for (args, why) in
        [("--domain-id 233", "233 is not in 0..=232"), ("--domain-id 65535", "65535 is not in 0..=232")]
    {
        let o = node(&format!("drive docs/turtlebot3-burger/tuned-30hz.toml {args}"));
        assert_eq!(o.status.code(), Some(2), "{args}");
        assert!(text(&o.stderr).contains(why), "{args}: {}", text(&o.stderr));
    }
}

#[test]
fn a_recording_never_replaces_a_file_that_is_not_one() {
    let dir = tempfile::tempdir().unwrap();
    let notes = dir.path().join("notes.mcap");
    std::fs::write(&notes, "my notes").unwrap();
    let o = node(&format!(
        "sim docs/turtlebot3-burger/tuned-30hz.toml --domain-id 14 --record {}",
        notes.display()
    ));
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("is not a recording waylay wrote"), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "my notes");
}

/// The Burger's tuned 30 Hz scenario with the target's own odometry taken as exact (the
/// simulated robot publishes the target's true state), no stand-off (a live follower has no
/// past of the target before it first hears it, where the simulator samples the path before
/// t = 0; `follower.rs` tests the stand-off) and a 20 s horizon.
fn burger_with_exact_target(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("docs/turtlebot3-burger/tuned-30hz.toml")).unwrap();
    let text = text
        .replace("target_velocity = \"estimated\"", "target_velocity = \"true\"")
        .replace("horizon = 60.0", "horizon = 20.0");
    let kept = |l: &&str| !l.starts_with("target_") && !l.starts_with("standoff_");
    let text: String = text.lines().filter(kept).map(|l| format!("{l}\n")).collect();
    let file = dir.join("burger.toml");
    std::fs::write(&file, text).unwrap();
    file
}

#[test]
#[ignore = "slow tier: 20 s of a robot driven in real time over DDS"]
fn over_dds_the_robot_converges_on_the_path_simulate_gives_with_one_more_tick_of_latency() {
    let dir = tempfile::tempdir().unwrap();
    let file = burger_with_exact_target(dir.path());
    let (sim_rec, f) = (dir.path().join("sim.mcap"), file.display());
    let o = in_netns(&format!(
        "$B sim {f} --domain-id 12 --record {} > {}/sim.json & S=$!; \
         $B drive {f} --domain-id 12 --duration 21 --json > {}/drive.json; wait $S",
        sim_rec.display(),
        dir.path().display(),
        dir.path().display()
    ));
    assert!(o.status.success(), "{}", text(&o.stderr));
    let sim: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("sim.json")).unwrap()).unwrap();
    let converged = sim["summary"]["convergence_tracking_s"].as_f64();
    assert!(converged.is_some_and(|t| t < 20.0), "{sim}");

    // simulate on the same file, with the wire's tick of latency.
    let scenario = waylay_scenario::load_with(&file, &["plant.latency_ticks=2".into()]).unwrap().scenario;
    let mut expected = Vec::new();
    // The recording holds each control tick and the horizon.
    let horizon = scenario.steps();
    let mut watch = |r: &waylay_core::closed_loop::StepRecord<f64>| {
        if r.control_tick || r.step == horizon {
            expected.push((r.time, r.pose.x, r.pose.y));
        }
    };
    Simulation::new(scenario).unwrap().run(&mut watch).unwrap();
    let got = odom_path(&sim_rec);
    assert_eq!(got.len(), expected.len());
    let t0 = got[0].0;
    let worst = got
        .iter()
        .zip(&expected)
        .map(|(g, e)| {
            assert!((g.0 - t0 - e.0).abs() < 1e-6);
            (g.1 - e.1).hypot(g.2 - e.2)
        })
        .fold(0.0, f64::max);
    eprintln!("worst distance from simulate's path: {worst:.3e} m; wire: {}", sim["wire"]);
    assert!(worst < 0.02, "{worst} m");
}

#[test]
#[ignore = "slow tier: the README's loopback demo, 62 s of the tuned Burger in real time over DDS"]
fn the_readmes_loopback_demo_converges() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let line =
        readme.lines().find(|l| l.starts_with("crates/ros/tests/netns.sh sh -c")).expect("the README's demo");
    let script = line
        .strip_prefix("crates/ros/tests/netns.sh sh -c '")
        .and_then(|l| l.strip_suffix('\''))
        .unwrap()
        .replace("target/release/waylay-ros", "$B");
    let o = in_netns(&script);
    assert!(o.status.success(), "{}", text(&o.stderr));
    // The simulated robot's summary (its stdout) says it converged; the node said it drove.
    let sim: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(sim["summary"]["convergence_tracking_s"].as_f64().is_some_and(|t| t < 60.0), "{sim}");
    assert!(text(&o.stderr).contains("odometry and target heard: driving"), "{}", text(&o.stderr));
}
