//! The C ABI from C and C++, built with the system's compilers against the static library:
//! the paper's circle through it is the Rust closed loop's run, bit for bit, and bad arguments
//! come back as their codes.

use std::path::{Path, PathBuf};
use std::process::Command;
use waylay_core::closed_loop::{ClosedLoop, LoopConfig};
use waylay_core::trajectory::Circle;

/// The static library, built for the host once per run of these tests: a test build links the
/// crate's rlib only, so the C side needs `cargo build` (the same profile's folder,
/// `target/<profile>`).
fn static_library() -> PathBuf {
    static BUILT: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BUILT
        .get_or_init(|| {
            let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
            let built = Command::new(env!("CARGO"))
                .args(["build", "-p", "waylay-ffi"])
                .current_dir(&root)
                .output()
                .unwrap();
            assert!(built.status.success(), "{}", String::from_utf8_lossy(&built.stderr));
            root.join("target/debug/libwaylay_ffi.a")
        })
        .clone()
}

fn build_and_run(compiler: &str, std: &str, source: &str) -> String {
    build_and_run_with(compiler, &[std], source)
}

fn build_and_run_with(compiler: &str, flags: &[&str], source: &str) -> String {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let exe = dir.path().join("example");
    let lib = static_library();
    assert!(lib.exists(), "{}: cargo build -p waylay-ffi makes it", lib.display());
    let built = Command::new(compiler)
        .args(flags)
        .args(["-Wall", "-Wextra", "-Werror", "-O2", "-I"])
        .arg(crate_dir.join("include"))
        .arg(crate_dir.join("examples").join(source))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&exe)
        .output()
        .unwrap();
    assert!(built.status.success(), "{compiler}: {}", String::from_utf8_lossy(&built.stderr));
    let ran = Command::new(&exe).output().unwrap();
    assert!(
        ran.status.success(),
        "{source} exited with {:?}: {}",
        ran.status,
        String::from_utf8_lossy(&ran.stderr)
    );
    assert!(ran.stderr.is_empty(), "{source}: {}", String::from_utf8_lossy(&ran.stderr));
    String::from_utf8(ran.stdout).unwrap()
}

/// The Rust closed loop's final state on the paper's circle in f32, as the examples print it.
fn rust_run() -> String {
    let mut run = ClosedLoop::new(LoopConfig::<f32>::paper(), Circle::paper());
    while run.step(None, Default::default(), &mut ()).unwrap() {}
    let s = run.state();
    [("x", s.pose.x), ("y", s.pose.y), ("theta", s.pose.theta), ("v", s.velocity.v), ("w", s.velocity.w)]
        .iter()
        .map(|(name, v)| format!("{name} {:08x}\n", v.to_bits()))
        .collect()
}

#[test]
fn c_and_cpp_run_the_papers_circle_bit_for_bit_as_rust() {
    let expected = rust_run();
    let c = build_and_run("cc", "-std=c11", "paper_circle.c");
    assert!(c.starts_with(&expected), "C:\n{c}\nRust:\n{expected}");
    let cpp = build_and_run("c++", "-std=c++17", "paper_circle.cpp");
    assert_eq!(cpp, expected);
}

#[test]
fn bad_arguments_come_back_as_their_codes() {
    let c = build_and_run("cc", "-std=c11", "paper_circle.c");
    for line in [
        "null 1",
        "period 3",
        "nan 2",
        "name 4",
        "range 5",
        "range_magnitude 5",
        "uninitialised 6",
        "unsupported 7",
        "robot 5",
        "robot_magnitude 5",
        "null_config 1",
        "null_name 1",
        "plant_period 3",
        "servo_null 1",
        "odometry_uninitialised 6",
        "odometry_counts 5",
    ] {
        assert!(c.lines().any(|l| l == line), "{line}: {c}");
    }
}

#[test]
fn the_examples_are_clean_under_the_address_and_undefined_behaviour_sanitizers() {
    let sanitize = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g"];
    let c = build_and_run_with("cc", &[&["-std=c11"][..], &sanitize].concat(), "paper_circle.c");
    assert!(c.starts_with(&rust_run()), "{c}");
    let cpp = build_and_run_with("c++", &[&["-std=c++17"][..], &sanitize].concat(), "paper_circle.cpp");
    assert_eq!(cpp, rust_run());
}
