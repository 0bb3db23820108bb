//! The firmware (issue 8): built for thumbv7em-none-eabihf, run on QEMU's mps2-an386, and its
//! summary compared bit for bit with the host's f32 run of the same scenario.
//!
//! Needs the `thumbv7em-none-eabihf` target and `qemu-system-arm` (`.ci/run` installs both).

use std::path::Path;
use std::process::Command;
use waylay_core::closed_loop::{ClosedLoop, LoopConfig};
use waylay_core::sim::{Scenario, Simulation};
use waylay_core::trajectory::Circle;
use waylay_core::Torques;

/// The firmware's output, built and run once for all the tests here.
fn firmware_output() -> String {
    static OUT: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    OUT.get_or_init(build_and_run).clone()
}

fn build_and_run() -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/firmware");
    let build = Command::new(env!("CARGO"))
        .args(["build", "--release", "--quiet"])
        .current_dir(&dir)
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_TARGET_DIR")
        .status()
        .expect("cargo runs");
    assert!(build.success(), "the firmware does not build (rustup target add thumbv7em-none-eabihf)");
    let elf = dir.join("target/thumbv7em-none-eabihf/release/waylay-firmware");
    let out = Command::new("timeout")
        .arg("120")
        .arg("qemu-system-arm")
        .args([
            "-cpu",
            "cortex-m4",
            "-machine",
            "mps2-an386",
            "-nographic",
            "-monitor",
            "none",
            "-serial",
            "none",
        ])
        .args(["-icount", "shift=0", "-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(&elf)
        .output()
        .expect("qemu-system-arm is installed (apt-get install qemu-system-arm)");
    assert!(
        out.status.success(),
        "the firmware exited with {:?}: {}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn value(out: &str, name: &str) -> u32 {
    let line = out
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .unwrap_or_else(|| panic!("no `{name}` in the firmware's output:\n{out}"));
    let hex = line.split_whitespace().nth(1).unwrap();
    u32::from_str_radix(hex.trim_start_matches("0x"), 16).unwrap()
}

#[test]
fn firmware_summary_equals_the_host_f32_run_bit_for_bit() {
    let out = firmware_output();
    let mut host = ClosedLoop::new(LoopConfig::<f32>::paper(), Circle::paper());
    while host.step(None, Torques::default(), &mut ()).unwrap() {}
    let m = host.metrics();
    let s = *host.state();
    // The simulator's f32 run of the paper's scenario is the same computation.
    let sim = Simulation::new(Scenario::<f32>::paper()).unwrap().run(&mut ()).unwrap();
    assert_eq!(sim.metrics, m);
    assert_eq!(sim.final_state, s);
    let expected = [
        ("x", s.pose.x),
        ("y", s.pose.y),
        ("theta", s.pose.theta),
        ("v", s.velocity.v),
        ("w", s.velocity.w),
        ("itse_tracking", m.tracking.itse),
        ("itse_control", m.control.itse),
        ("iae_tracking", m.tracking.iae),
        ("convergence_tracking", m.tracking.convergence_time.unwrap_or(-1.0)),
        ("torque_energy", m.torque_energy),
        ("mechanical_energy", m.mechanical_energy),
        ("tv_v", m.tv_v),
        ("tv_w", m.tv_w),
        ("peak_torque", m.peak_torque),
    ];
    for (name, v) in expected {
        assert_eq!(
            value(&out, name),
            v.to_bits(),
            "{name}: firmware {:e}, host {v:e}",
            f32::from_bits(value(&out, name))
        );
    }
    assert!(out.contains("steps 10000"));
    assert!(out.contains("control_step instructions_mean"));
}

/// The loop as a firmware runs it (SysTick at 1 kHz, encoder odometry) intercepts and tracks.
#[test]
fn the_timer_driven_loop_with_odometry_tracks_the_circle() {
    let out = firmware_output();
    let number = |name: &str| -> f64 {
        out.lines()
            .find_map(|l| {
                l.strip_prefix(name).map(|v| v.split_whitespace().next().unwrap_or("").parse().unwrap())
            })
            .unwrap_or_else(|| panic!("no {name} in {out}"))
    };
    assert_eq!(number("timer ticks "), 10_000.0);
    // Dead reckoning from 4096-count encoders drifts by centimetres in 10 s, and the robot,
    // steered by it, stays within a few centimetres of the target.
    assert!(number("timer odometry_drift_m ") < 0.05);
    assert!(number("timer final_distance_to_target_m ") < 0.05);
    assert!(out.contains("timer control_step instructions_mean"));
}

/// The MPC on the device (no `std`: the factor computed at every solve) commands what the host
/// (`std`: the factor kept) commands, bit for bit, and never falls back.
#[test]
fn the_mpc_on_the_device_commands_what_the_host_commands() {
    use waylay_core::{ControlInput, KinematicController, ModelPredictive, PostureError};
    let out = firmware_output();
    // examples/firmware/src/mpc.rs: the same law and the same 20 periods.
    let mut mpc = ModelPredictive::<f32>::default();
    mpc.limits.v = Some(6.0);
    mpc.limits.accel = Some(15.0);
    let mut command = None;
    for k in 0..20u32 {
        let e = k as f32 * 0.01;
        let input = ControlInput {
            error: PostureError { x: 0.3 - e, y: 0.2, theta: 0.1 },
            v_d: 4.0,
            w_d: 1.0,
            dt: 0.02,
        };
        let o = mpc.update(&input);
        assert!(!o.fallback);
        command = Some(o.command);
    }
    let command = command.unwrap();
    assert_eq!(value(&out, "mpc_v"), command.v.to_bits(), "v: device {out}");
    assert_eq!(value(&out, "mpc_w"), command.w.to_bits(), "w: device {out}");
    assert!(out.contains("mpc fallbacks 0\n"), "{out}");
    assert!(out.contains("mpc solve instructions_mean"), "{out}");
}
