//! Every command README.md shows in a `sh` block runs: the `waylay` ones here, in order, in a
//! scratch folder that has the repository's `scenarios/`; each of the others is named with the
//! test or CI step that runs it. A README command that is neither fails this test.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// README commands that are not `waylay` invocations, and what runs each.
const ELSEWHERE: &[(&str, &str)] = &[
    ("rustup target add thumbv7em-none-eabihf", "the README's test command; .ci/run runs it"),
    ("cargo test", "the README's test command; .ci/run runs it"),
    ("./web/build.sh", ".ci/run builds the playground with it before the browser tests"),
    ("./web/serve.sh", "tests/browser/harness.mjs serves the page with it for every browser test"),
    ("cd examples/firmware && cargo run --release", "tests/firmware.rs builds and runs the firmware on QEMU"),
    (
        "tune scenarios/real-robot.toml",
        "crates/cli/tests/real_robot.rs runs it (128 s) and checks docs/real-robot",
    ),
    ("sweep runs/real-robot/tuned.toml", "crates/cli/tests/real_robot.rs runs it on the tune it made"),
    (
        "reproduce --out reproduction/",
        "crates/cli/tests/reproduce.rs runs it and checks it against docs/reproduction",
    ),
    ("cargo test -- --ignored", "the slow tier; .ci/run runs it after the README's test command"),
    (
        "tune scenarios/turtlebot3-burger.toml",
        "crates/cli/tests/velocity_robots.rs runs both tunes and checks docs/turtlebot3-burger",
    ),
    ("sweep runs/tb3", "crates/cli/tests/velocity_robots.rs runs both campaigns on the committed gains"),
    ("python3 -m venv target/interop-venv", ".ci/run makes the interop venv with it before the slow tier"),
    (
        "pip install ./crates/python",
        ".ci/run installs the package so into a fresh venv, then runs crates/python/tests with pytest",
    ),
    (
        "crates/ros/tests/netns.sh env RAY_USAGE_STATS_ENABLED=0 target/python-venv/bin/python -m pytest",
        ".ci/run runs the Python package's tests so, in a network namespace of their own",
    ),
    (
        "python examples/python/paper.py",
        "crates/python/tests/test_example.py runs it headless and checks its figures' labels",
    ),
    (
        "cargo build -p waylay-ffi --release --target thumbv7em-none-eabihf --no-default-features",
        "crates/ffi/tests/firmware.rs builds the library so for the C firmware",
    ),
    ("cargo build --release -p waylay-ros", "crates/ros/tests/ build the node and run it on a DDS wire"),
    (
        "waylay-ros drive docs/turtlebot3-burger/tuned-30hz.toml --base-frame",
        "a robot is not here: crates/ros/tests/wire.rs and interop/test_cyclone.py run drive on a DDS wire",
    ),
    (
        "crates/ros/tests/netns.sh sh -c",
        "crates/ros/tests/wire.rs runs this line of the README as it is (62 s, slow tier)",
    ),
];

/// The commands of the README's `sh` blocks, comments removed, in order.
fn readme_commands() -> Vec<String> {
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let mut out = Vec::new();
    let mut in_sh = false;
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            in_sh = !in_sh && t == "```sh";
            continue;
        }
        if in_sh && !t.is_empty() {
            let command = t.split("  #").next().unwrap_or(t).trim();
            out.push(command.to_string());
        }
    }
    out
}

#[test]
#[ignore = "slow tier: every README command, `compare --tune` among them (112 s here)"]
fn every_readme_command_runs() {
    let commands = readme_commands();
    assert!(commands.len() >= 10, "the README shows its commands in sh blocks: {commands:?}");
    let scratch = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(root().join("scenarios"), scratch.path().join("scenarios")).unwrap();
    std::os::unix::fs::symlink(root().join("docs"), scratch.path().join("docs")).unwrap();
    let mut ran = 0;
    for command in &commands {
        if ELSEWHERE.iter().any(|(prefix, _)| command.contains(prefix)) {
            continue;
        }
        if let Some(args) = command.strip_prefix("cargo run --release -- ") {
            let (args, into) = match args.split_once(" > ") {
                Some((a, f)) => (a, Some(f.trim())),
                None => (args, None),
            };
            let out = Command::new(env!("CARGO_BIN_EXE_waylay"))
                .args(args.split_whitespace())
                .current_dir(scratch.path())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "README: `{command}` failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            if let Some(f) = into {
                std::fs::write(scratch.path().join(f), &out.stdout).unwrap();
            }
            ran += 1;
        } else {
            panic!("README shows `{command}`, which no test runs: add it here or to ELSEWHERE");
        }
    }
    assert!(ran >= 8, "{ran} waylay commands ran");
    // What they wrote is there, from a scratch folder as a user would have it.
    for f in ["my.toml", "runs/circle/trace.csv", "runs/tuned/tuned.toml", "runs/compare/compare.json"] {
        assert!(scratch.path().join(f).exists(), "{f}");
    }
}
