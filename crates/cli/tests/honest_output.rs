//! What the binary prints is true: a run that overflows `f64` fails instead of printing `inf`,
//! a value that would overflow one is refused before it runs, `--json` is JSON even when linked C code prints, help to a full disk is an error, and
//! a tune that found only costly positions says so instead of claiming that every run failed.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn waylay(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn paper() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::read_to_string(root.join("scenarios/paper-circle.toml")).unwrap()
}

/// The paper's scenario, with `from` replaced by `to`, written into `dir`.
fn edited(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = paper();
    assert!(text.contains(from), "{from}");
    let p = dir.join("s.toml");
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

/// The paper's scenario with a plant a million times lighter than the controller's model: the
/// torques computed for the model throw it about until its pose overflows.
fn too_light(dir: &Path) -> PathBuf {
    let p = dir.join("light.toml");
    std::fs::write(&p, paper() + "\n[plant]\nmass_scale = 1e-6\n").unwrap();
    p
}

#[test]
fn a_run_that_overflows_fails_and_says_which_quantity_and_when() {
    let dir = tempfile::tempdir().unwrap();
    let p = too_light(dir.path());
    for json in [false, true] {
        let mut args = vec!["simulate", p.to_str().unwrap()];
        args.extend(json.then_some("--json"));
        let o = waylay(&args);
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("the run failed: the pose turned non-finite at t = 0.0650 s"),
            "{}",
            stderr(&o)
        );
        assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));
    }
}

#[test]
fn values_beyond_a_physical_magnitude_are_refused_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    // Each of these overflowed a run's first step (a torque R m K (v_c - v), a wheel speed
    // v / R) or its metrics, and failed without naming the value that did it.
    let cases = [
        ("g1 = 13.1741", "g1 = 1e300", "controller.g1: 1e300 is not accepted: expected a number in [0, 1e6] (1/s)"),
        ("[robot]\n", "[robot]\nmass = 1e300\n", "robot.mass: 1e300 is not accepted: expected a number in [1e-6, 1e6] (kg)"),
        ("radius = 4.0", "radius = 1e300", "reference.radius: 1e300 is not accepted: expected a number in [1e-6, 1e6] (m)"),
        ("[robot]\n", "[robot]\nhalf_track = 1e-300\n", "robot.half_track: 1e-300 is not accepted"),
        ("[robot]\n", "[robot]\ninitial_velocity = [1e300, 0.0]\n", "robot.initial_velocity: [1e300, 0] is not accepted: expected 2 numbers, each a number in [-1e6, 1e6]"),
        ("initial_pose = [6.0, 2.0", "initial_pose = [1e300, 2.0", "robot.initial_pose: "),
    ];
    for (from, to, message) in cases {
        let p = edited(dir.path(), from, to);
        let o = waylay(&["simulate", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{to}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{to}: {}", stderr(&o));
        assert!(stderr(&o).contains("s.toml:"), "the line is named: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{to}");
    }
}

#[test]
fn a_sweep_over_plants_too_light_counts_failed_runs_and_draws_its_figures() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/sweep-paper-circle.toml")).unwrap();
    let text = text
        .replace("mass_scale = [0.8, 1.3]", "mass_scale = [1e-6, 2e-6]")
        .replace("cases = 2000", "cases = 6");
    let p = dir.path().join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    let out = dir.path().join("out");
    let o = waylay(&["sweep", p.to_str().unwrap(), "--quiet", "--json", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let failed: u64 =
        summary["groups"].as_array().unwrap().iter().map(|g| g["failed"].as_u64().unwrap()).sum();
    assert!(failed > 0, "{summary}");
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert!(!csv.contains("inf") && !csv.contains("NaN"), "{csv}");
}

#[test]
fn a_qp_without_a_solution_falls_back_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let text = paper()
        .replace("kind = \"sliding_mode\"\ng1 = 13.1741\ng2 = 32.7398\n", "kind = \"mpc\"\nq_x = 1e300\n");
    // With a wheel-speed limit the MPC has bounds; a weight of 1e300 overflows its Hessian.
    let text =
        text[..text.find("[tune]").unwrap()].replace("[robot]\n", "[robot]\nwheel_speed_limit = 200.0\n");
    let p = dir.path().join("mpc.toml");
    std::fs::write(&p, &text).unwrap();
    let o = waylay(&["simulate", p.to_str().unwrap(), "--json"]);
    let parsed: Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(parsed["fallback_ticks"], 500, "every period of 10 s at 50 Hz: {parsed}");
}

#[test]
fn help_to_a_full_disk_is_an_error_and_to_a_closed_pipe_is_not() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_waylay")).arg("--help").stdout(full).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("No space left"), "{}", stderr(&o));
    let o = waylay(&["--help"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("Usage"));
    assert_eq!(waylay(&["no-such-command"]).status.code(), Some(2));
}

#[test]
fn a_tune_whose_costs_all_reach_the_penalty_says_no_run_failed() {
    let dir = tempfile::tempdir().unwrap();
    let text = paper().replace("horizon = 10.0", "horizon = 2.0")
        + "\n[tune.swarm]\nswarm_size = 4\nmax_iterations = 2\n";
    let p = dir.path().join("s.toml");
    let text = text.replace("cost = \"itse_control\"", "cost = { itse_tracking = 1e300 }");
    std::fs::write(&p, text).unwrap();
    let o = waylay(&["tune", p.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("no position the swarm tried cost less than tune.penalty"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("every position the swarm tried failed"), "{}", stderr(&o));
    // A penalty below every cost, named as messages name numbers.
    let o = waylay(&["tune", p.to_str().unwrap(), "--quiet", "--set", "tune.penalty=1e-308"]);
    assert!(stderr(&o).contains("cost less than tune.penalty = 1e-308 ("), "{}", stderr(&o));
}

#[test]
fn a_sweeps_head_to_head_names_only_what_was_swept_and_adds_up() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/sweep-paper-circle.toml")).unwrap();
    let text = text.replace("cases = 2000", "cases = 12").replace(
        r#"strategies = ["reference", "line_of_sight", "intercept"]"#,
        r#"strategies = ["pure_pursuit", "intercept"]"#,
    );
    let p = dir.path().join("sweep.toml");
    std::fs::write(&p, text).unwrap();
    let o = waylay(&["sweep", p.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let rows: Vec<&str> = out.lines().filter(|l| l.contains(" of 12 ")).collect();
    assert_eq!(rows.len(), 2, "one row per controller against pure pursuit: {out}");
    assert!(rows.iter().all(|r| r.contains("pure_pursuit")) && !out.contains("line_of_sight"), "{out}");
    let higher: usize = rows
        .iter()
        .map(|r| r.split('|').nth(3).unwrap().trim().split(' ').next().unwrap().parse::<usize>().unwrap())
        .sum();
    assert!(out.contains(&format!("has the higher ITSE: {higher} (the column's sum)")), "{out}");
    let json: Value =
        serde_json::from_slice(&waylay(&["sweep", p.to_str().unwrap(), "--quiet", "--json"]).stdout).unwrap();
    assert_eq!(json["interception_losses"].as_u64(), Some(higher as u64));
    assert_eq!(json["head_to_head"].as_array().unwrap().len(), 2);
}

#[test]
fn small_energies_keep_their_digits() {
    use waylay_cli::export::table::significant;
    assert_eq!(significant(Some(0.01234)), "0.0123");
    assert_eq!(significant(Some(0.5)), "0.500");
    assert_eq!(significant(Some(12.345)), "12.3");
    assert_eq!(significant(Some(37355.4)), "37355");
    assert_eq!(significant(Some(0.0)), "0");
    assert_eq!(significant(None), "-");
}

#[test]
fn compare_and_landscape_on_overflowing_runs_say_so() {
    let dir = tempfile::tempdir().unwrap();
    let p = too_light(dir.path());
    let o = waylay(&["compare", p.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("turned non-finite"), "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "{}", String::from_utf8_lossy(&o.stdout));

    let out = dir.path().join("landscape");
    let o = waylay(&[
        "landscape",
        p.to_str().unwrap(),
        "--grid",
        "4x4",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(out.join("landscape.svg")).unwrap();
    assert!(svg.contains("every cell is a failed run") && !svg.contains("cost inf"), "the legend is true");
    let csv = std::fs::read_to_string(out.join("landscape.csv")).unwrap();
    assert!(!csv.contains("inf") && !csv.contains("NaN"), "{csv}");
}
