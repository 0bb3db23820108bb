//! `scenarios/paper-circle-thorough.toml` (issue 15, the polish's criterion): the paper's tuning
//! problem, unchanged, searched by a swarm ten times MATLAB's and polished, ends within 0.1 % of
//! the best cost an independent dense search of the objective finds. One seed here (about 25 s);
//! the README gives all five and their median.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The best cost of `cargo run --release -p waylay-core --example dense_search 7`: a 300 x 300
/// grid over [0.1, 100]^2 then seven rounds of 41 x 41 grids around the 12 best points, 231,204
/// runs, ending at g1 = 19.154399, g2 = 96.608553.
const DENSE_SEARCH_BEST: f64 = 0.038_107_81;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn waylay(args: &[&str]) -> Vec<u8> {
    let out = Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap();
    assert!(out.status.success(), "waylay {args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

#[test]
fn the_thorough_tune_is_the_papers_problem() {
    let summary = |file: &str| {
        let mut v: Value = serde_json::from_slice(&waylay(&["simulate", file, "--json"])).unwrap();
        v["scenario"] = Value::Null;
        v
    };
    assert_eq!(summary("scenarios/paper-circle.toml"), summary("scenarios/paper-circle-thorough.toml"));
}

#[test]
#[ignore = "slow tier: a swarm of 200 (5 s here)"]
fn the_thorough_tune_ends_within_a_tenth_of_a_percent_of_the_dense_search() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("thorough");
    let args = ["tune", "scenarios/paper-circle-thorough.toml", "--seed", "3", "--quiet", "--out"];
    waylay(&[&args[..], &[out.to_str().unwrap()]].concat());
    let result: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let best = result["best_cost"].as_f64().unwrap();
    assert!(best <= DENSE_SEARCH_BEST * 1.001, "{best} against {DENSE_SEARCH_BEST}");
    // The evaluations are reported, the polish's apart, and the polish is never worse.
    assert_eq!(result["swarm_size"].as_u64(), Some(200));
    assert!(result["evaluations"].as_u64().unwrap() > 10_000, "{result}");
    let polish = &result["polish"];
    assert!(polish["evaluations"].as_u64().unwrap() > 0);
    assert!(polish["cost"].as_f64().unwrap() <= polish["start_cost"].as_f64().unwrap());
    assert_eq!(polish["cost"].as_f64(), Some(best));
}
