//! Snapshot tests (insta) of what users read: the summary JSON and table of a run, the compare
//! JSON and tables, and the quick reproduction's REPORT.md. Floats in JSON are rounded to 6
//! significant digits (and round-off below 1e-9 shown as 0) so that a snapshot states the behaviour, not the last bits (the bits are
//! checked elsewhere: the committed reproduction and the browser's equality with the CLI).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stdout(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// `v` with every float rounded to 6 significant digits, and numbers below 1e-9 (round-off, such
/// as a final error of 1e-15 m) shown as 0.
fn rounded(v: Value) -> Value {
    match v {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            let r: f64 = if x.abs() < 1e-9 { 0.0 } else { format!("{x:.5e}").parse().unwrap_or(x) };
            serde_json::Number::from_f64(r).map_or(Value::Null, Value::Number)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(rounded).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, rounded(v))).collect()),
        other => other,
    }
}

fn json(args: &[&str]) -> String {
    let v: Value = serde_json::from_str(&stdout(args)).unwrap();
    serde_json::to_string_pretty(&rounded(v)).unwrap()
}

#[test]
fn summary_json() {
    insta::assert_snapshot!(json(&["simulate", "scenarios/paper-circle.toml", "--json"]));
}

#[test]
fn summary_table() {
    insta::assert_snapshot!(stdout(&["simulate", "scenarios/paper-circle.toml"]));
}

#[test]
fn compare_json() {
    insta::assert_snapshot!(json(&["compare", "scenarios/paper-circle.toml", "--json"]));
}

#[test]
fn compare_tables() {
    insta::assert_snapshot!(stdout(&["compare", "scenarios/lemniscate.toml"]));
}

#[test]
fn sweep_summary_json_and_table() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("sweep.toml");
    std::fs::write(
        &f,
        "name = \"small-sweep\"\n[simulation]\nhorizon = 3.0\n[sweep]\ncases = 8\nseed = 2\n\
         start_x = [2.0, 8.0]\nstart_y = [-3.0, 3.0]\nmass_scale = [0.9, 1.1]\n",
    )
    .unwrap();
    insta::assert_snapshot!("sweep_summary_json", json(&["sweep", f.to_str().unwrap(), "--json", "--quiet"]));
    insta::assert_snapshot!("sweep_table", stdout(&["sweep", f.to_str().unwrap(), "--quiet"]));
}

#[test]
fn quick_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r");
    stdout(&["reproduce", "--quick", "--quiet", "--out", out.to_str().unwrap()]);
    let report = std::fs::read_to_string(out.join("REPORT.md")).unwrap();
    insta::assert_snapshot!(report.replace(out.to_str().unwrap(), "OUT"));
}
