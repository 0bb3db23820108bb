//! Robots that take velocity commands, on the real binary: the servo plant, the dynamic plant's
//! velocity loop at every step, the limits on the robot's real state, the stand-off, `--set`,
//! the note on a tuned gain at its bound, and the TurtleBot3 Burger's committed gains against
//! their acceptance campaign at 30 Hz and at 10 Hz.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn waylay(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = waylay(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A small robot with a Burger's geometry following a 0.5 m circle at 0.1 m/s, with `extra`.
fn burger_like(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = format!(
        "name = \"{name}\"\n[robot]\nhalf_track = 0.08\nwheel_radius = 0.033\nmass = 1.0\ninertia = 0.0042\n\
         wheel_speed_limit = 6.67\ninitial_pose = [2.0, 0.0, 0.0]\n[reference]\nkind = \"circle\"\n\
         radius = 0.5\nspeed = 0.1\n[controller]\nkind = \"backstepping\"\n{extra}"
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn summary(path: &Path, sets: &[&str]) -> Value {
    let mut args = vec!["simulate", path.to_str().unwrap(), "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    serde_json::from_str(&ok(&args)).unwrap()
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key} in {v}"))
}

#[test]
fn the_dynamic_plant_at_a_10_hz_cmd_vel_keeps_its_loop_stable_and_its_wheels_within_the_limit() {
    // K = 20 1/s under a 10 Hz command: K times the period is 2, which diverged when the loop
    // ran at the ticks only; at every 1 ms step K dt = 0.02.
    let dir = tempfile::tempdir().unwrap();
    let f = burger_like(
        dir.path(),
        "dyn10",
        "[plant]\nvelocity_gain = 20.0\n[simulation]\ncontrol_every = 100\nhorizon = 40.0\n",
    );
    let s = summary(&f, &[]);
    assert!(num(&s, "peak_wheel_speed_radps") <= 6.67 + 1e-9, "{s}");
    assert!(num(&s, "mechanical_energy_j") < 10.0, "a stable loop spends joules, not kJ: {s}");
    assert!(num(&s, "peak_speed_mps") <= 6.67 * 0.033 + 1e-9, "{s}");
}

#[test]
fn a_servo_has_no_torques_and_its_state_stays_within_every_limit() {
    let dir = tempfile::tempdir().unwrap();
    let limits = "[plant]\nmodel = \"servo\"\nservo_time_constant = 0.05\n[simulation]\nhorizon = 20.0\n";
    let f = burger_like(dir.path(), "servo", limits);
    let s = summary(&f, &["robot.linear_speed_limit=0.15", "robot.linear_accel_limit=0.5"]);
    for key in ["torque_energy", "mechanical_energy_j", "peak_torque_nm"] {
        assert!(s[key].is_null(), "{key} of a servo is not a number: {s}");
    }
    assert!(num(&s, "peak_speed_mps") <= 0.15 + 1e-12, "{s}");
    assert!(num(&s, "peak_accel_mps2") <= 0.5 + 1e-9, "{s}");
    assert!(num(&s["limited"], "linear_speed") > 0.0 && num(&s["limited"], "linear_accel") > 0.0, "{s}");
    let table = ok(&["simulate", f.to_str().unwrap()]);
    assert!(table.contains("| n/a ") && table.contains("the robot's own state"), "{table}");
    assert!(
        table.contains("peak wheel (rad/s)") && table.contains("limits active (share of steps)"),
        "{table}"
    );
}

#[test]
fn latency_and_encoders_change_what_the_controller_sees() {
    let dir = tempfile::tempdir().unwrap();
    let f = burger_like(dir.path(), "sensing", "[plant]\nmodel = \"servo\"\n[simulation]\nhorizon = 20.0\n");
    let itse = |sets: &[&str]| num(&summary(&f, sets), "itse_tracking");
    let exact = itse(&[]);
    for set in ["plant.latency_ticks=3", "plant.encoder_counts=64", "plant.target_velocity=\"estimated\""] {
        let other = itse(&[set]);
        assert!(other.is_finite() && other != exact, "{set}: {other} against {exact}");
    }
}

/// The robot's final position from a run's trace.
fn final_position(path: &Path, out: &Path, sets: &[&str]) -> (f64, f64) {
    let mut args = vec!["simulate", path.to_str().unwrap(), "--out", out.to_str().unwrap()];
    for s in sets {
        args.extend(["--set", s]);
    }
    ok(&args);
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let header: Vec<&str> = trace.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> =
        trace.lines().last().unwrap().split(',').map(|c| c.parse().unwrap_or(f64::NAN)).collect();
    let col = |n: &str| last[header.iter().position(|h| *h == n).unwrap()];
    (col("x"), col("y"))
}

#[test]
fn a_stand_off_ends_beside_or_behind_the_target_not_in_it() {
    // The paper's circle (radius 4 m, 4 m/s, 1 rad/s from (4, 0)) for 10 s.
    let dir = tempfile::tempdir().unwrap();
    let paper = root().join("scenarios/paper-circle.toml");
    let (x, y) = final_position(&paper, &dir.path().join("inside"), &["reference.standoff_lateral=1.0"]);
    assert!((x.hypot(y) - 3.0).abs() < 0.05, "1 m to the target's left is a 3 m circle: at {x}, {y}");
    // 2 m behind at 4 m/s is 0.5 s behind: at t = 10 s, where the target was at 9.5 s.
    let (x, y) = final_position(&paper, &dir.path().join("behind"), &["reference.standoff_behind=2.0"]);
    let (tx, ty) = (4.0 * 9.5_f64.cos(), 4.0 * 9.5_f64.sin());
    assert!((x - tx).hypot(y - ty) < 0.05, "at {x}, {y}, not {tx}, {ty}");
}

#[test]
fn set_writes_a_value_over_the_files_and_a_bad_one_is_named() {
    let paper = root().join("scenarios/paper-circle.toml");
    let s = summary(&paper, &["controller.g1=20"]);
    assert_eq!(s["gains"]["g1"].as_f64(), Some(20.0));
    let out = waylay(&["simulate", paper.to_str().unwrap(), "--set", "simulation.control_every=0"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("(with --set simulation.control_every=0)")
            && err.contains("simulation.control_every: 0"),
        "{err}"
    );
    let out = waylay(&["simulate", paper.to_str().unwrap(), "--set", "g1"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--set g1: expected KEY=VALUE"));
}

#[test]
fn a_gain_tuned_onto_its_bound_is_reported_with_the_advice_to_widen_it() {
    // The paper's g1 is about 13: a range that stops at 1 leaves it on its upper bound, and g2
    // then goes to its lower one.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paper-circle.toml"))
        .unwrap()
        .replace("{ name = \"g1\", min = 0.1, max = 100.0 }", "{ name = \"g1\", min = 0.1, max = 1.0 }");
    let f = dir.path().join("narrow.toml");
    std::fs::write(&f, text).unwrap();
    let out = dir.path().join("out");
    let printed = ok(&["tune", f.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert!(
        printed.contains(
            "note: g1 ended on its upper bound, 1: the best value may lie beyond it; widen its range"
        ),
        "{printed}"
    );
    assert!(printed.contains("note: g2 ended on its lower bound, 0.1"), "{printed}");
    let result: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(result["params"][0]["on_bound"], "max");
    assert_eq!(result["params"][1]["on_bound"], "min");
}

/// The committed Burger gains of `tuned` against the scenario's 400-case campaign at
/// `control_every` (steps of 1/300 s): the committed summary `campaign`, at least 99 %
/// converged, no failed run, and the worst real peaks within the robot's limits.
fn accept(tuned: &str, control_every: &str, campaign: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("campaign");
    let set = format!("simulation.control_every={control_every}");
    ok(&["sweep", tuned, "--quiet", "--set", &set, "--out", out.to_str().unwrap()]);
    let s: Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let committed = std::fs::read_to_string(root().join(campaign)).unwrap();
    assert_eq!(s, serde_json::from_str::<Value>(&committed).unwrap(), "rerun the sweep into {campaign}");
    let g = &s["groups"][0];
    assert_eq!(s["cases"], 400, "{s}");
    assert!(num(g, "converged_share") >= 0.99, "{tuned} at {control_every}: {g}");
    assert_eq!(g["failed"], 0, "{g}");
    let w = &g["worst_robot"];
    let within = |key: &str, limit: f64| assert!(num(w, key) <= limit * (1.0 + 1e-9), "{key}: {w}");
    within("wheel_speed_radps", 6.67);
    within("speed_mps", 0.22);
    within("turn_rate_radps", 2.84);
    within("accel_mps2", 1.0);
    within("angular_accel_radps2", 12.0);
    assert!(w["torque_nm"].is_null(), "a servo has no torque: {w}");
}

#[test]
fn the_committed_burger_gains_pass_their_campaign_at_30_hz() {
    accept("docs/turtlebot3-burger/tuned-30hz.toml", "10", "docs/turtlebot3-burger/campaign-30hz.json");
}

#[test]
fn the_committed_burger_gains_pass_their_campaign_at_10_hz() {
    accept("docs/turtlebot3-burger/tuned-10hz.toml", "30", "docs/turtlebot3-burger/campaign-10hz.json");
}

/// The README's Burger commands: each tune gives the committed gains, bit for bit.
#[test]
#[ignore = "slow tier: two robust tunes of the Burger (29 s here)"]
fn the_burger_tunes_give_the_committed_gains() {
    for (every, committed) in [("10", "tuned-30hz.toml"), ("30", "tuned-10hz.toml")] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("tb3");
        let set = format!("simulation.control_every={every}");
        let mut args =
            vec!["tune", "scenarios/turtlebot3-burger.toml", "--quiet", "--out", out.to_str().unwrap()];
        if every != "10" {
            args.extend(["--set", &set]);
        }
        ok(&args);
        let ours = std::fs::read_to_string(out.join("tuned.toml")).unwrap();
        let theirs = std::fs::read_to_string(root().join("docs/turtlebot3-burger").join(committed)).unwrap();
        assert_eq!(
            ours, theirs,
            "rerun the tune at control_every = {every} into docs/turtlebot3-burger/{committed}"
        );
    }
}
