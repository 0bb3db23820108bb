//! `waylay reproduce` (issue 6): the committed quick report is what the command produces, and the
//! committed full report agrees with itself.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn without_command(mut v: Value) -> Value {
    v.as_object_mut().unwrap().remove("command");
    v
}

fn report_body(text: &str) -> String {
    // The second line names the output folder of the command.
    text.lines().enumerate().filter(|(i, _)| *i != 2).map(|(_, l)| l).collect::<Vec<_>>().join("\n")
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// Runs the command into a temporary folder and checks it against the committed one.
fn matches_committed(quick: bool, committed: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut args = vec!["reproduce", "--quiet", "--out", out.to_str().unwrap()];
    if quick {
        args.push("--quick");
    }
    let status = Command::new(env!("CARGO_BIN_EXE_waylay")).args(&args).status().unwrap();
    assert!(status.success());
    let committed = root().join(committed);
    let ours: Value = serde_json::from_str(&read(&out.join("results.json"))).unwrap();
    let theirs: Value = serde_json::from_str(&read(&committed.join("results.json"))).unwrap();
    assert_eq!(
        without_command(ours),
        without_command(theirs),
        "rerun `waylay reproduce --out {}`",
        committed.display()
    );
    assert_eq!(report_body(&read(&out.join("REPORT.md"))), report_body(&read(&committed.join("REPORT.md"))));
    for f in ["fig07-sliding_mode-xy.svg", "fig14-backstepping-controls.svg", "pso-kinematic.svg"] {
        assert!(read(&out.join("figures").join(f)).contains("<polyline"), "{f}");
    }
}

#[test]
fn quick_reproduction_matches_the_committed_one() {
    matches_committed(true, "docs/reproduction-quick");
}

/// The full run takes about 15 s here; the committed report must be exactly what it produces.
#[test]
#[ignore = "slow tier: the full reproduction (13 s here)"]
fn full_reproduction_matches_the_committed_one() {
    matches_committed(false, "docs/reproduction");
}

#[test]
fn committed_full_report_is_complete_and_consistent() {
    let dir = root().join("docs/reproduction");
    let results: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["quick"], false);
    let configs = results["configs"].as_array().unwrap();
    assert_eq!(configs.len(), 12, "six tunings on each of two plants");
    let report = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    for c in configs {
        // Every tuned J of results.json is printed in the report.
        let j = c["with_our_gains"]["itse_control"].as_f64().unwrap();
        assert!(report.contains(&format!("{j:.4}")), "J {j:.4} missing from REPORT.md");
        assert!(c["tuned"]["best_cost"].as_f64().unwrap() <= 1e6);
    }
    for link in report.split("](").skip(1).filter_map(|s| s.split(')').next()) {
        assert!(dir.join(link).exists(), "REPORT.md links {link}, which is missing");
    }
    assert_eq!(results["reductions"].as_array().unwrap().len(), 8);
}
