//! `scenarios/real-robot.toml` (gains you can flash): the README's two commands, run as a user
//! would. The tune keeps the torque limit and converges, its 400-case campaign converges in at
//! least 99 % with no failed run, and both are exactly what `docs/real-robot/` holds (the tune is
//! deterministic, whatever the number of threads). The tune takes about 415 s on two cores.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn waylay(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap();
    assert!(out.status.success(), "waylay {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

fn committed(name: &str) -> String {
    std::fs::read_to_string(root().join("docs/real-robot").join(name)).unwrap()
}

#[test]
#[ignore = "slow tier: the real-robot tune and campaign (128 s here)"]
fn the_real_robot_gains_keep_the_limits_converge_and_pass_the_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let (tuned_dir, campaign) = (dir.path().join("real-robot"), dir.path().join("campaign"));
    waylay(&["tune", "scenarios/real-robot.toml", "--quiet", "--out", tuned_dir.to_str().unwrap()]);
    let tuned = tuned_dir.join("tuned.toml");
    let result: Value =
        serde_json::from_str(&std::fs::read_to_string(tuned_dir.join("result.json")).unwrap()).unwrap();
    assert_eq!(
        (result["failed_runs"].as_u64(), result["plant"]["torque_limit_nm"].as_f64()),
        (Some(0), Some(1.0))
    );

    // The tuned run: within the torque limit, and converged.
    let o = waylay(&["simulate", tuned.to_str().unwrap(), "--json"]);
    let run: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(run["peak_torque_nm"].as_f64().unwrap() <= 1.0 + 1e-12, "{run}");
    assert!(run["convergence_tracking_s"].as_f64().is_some_and(|t| t < 10.0), "{run}");

    // The campaign around it.
    let o =
        waylay(&["sweep", tuned.to_str().unwrap(), "--quiet", "--json", "--out", campaign.to_str().unwrap()]);
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let group = &summary["groups"][0];
    assert_eq!((summary["cases"].as_u64(), group["failed"].as_u64()), (Some(400), Some(0)));
    assert!(group["converged_share"].as_f64().unwrap() >= 0.99, "{group}");

    // What the README shows and docs/real-robot holds is what these commands give.
    let regenerate =
        "rerun the README's commands and copy tuned.toml, summary.json and the map into docs/real-robot";
    assert_eq!(std::fs::read_to_string(&tuned).unwrap(), committed("tuned.toml"), "{regenerate}");
    let theirs: Value = serde_json::from_str(&committed("summary.json")).unwrap();
    assert_eq!(summary, theirs, "{regenerate}");
    let map = std::fs::read_to_string(campaign.join("map-backstepping-intercept.svg")).unwrap();
    assert_eq!(map, committed("map-backstepping-intercept.svg"), "{regenerate}");
}
