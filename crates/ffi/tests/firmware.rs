//! The velocity-output firmware in C (`examples/firmware-c/`) on QEMU's Cortex-M7: the
//! scenario's values go into `scenario.h` (written here from the scenario file, through
//! waylay-scenario), the loop runs from the timer interrupt against the static library built for
//! thumbv7em-none-eabihf, and its summary is the host's run of the same C loop, bit for bit.
//! Needs `arm-none-eabi-gcc` with newlib (Debian's `gcc-arm-none-eabi`, `libnewlib-arm-none-eabi`)
//! and `qemu-system-arm`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use waylay_core::closed_loop::PlantKind;
use waylay_core::sim::{Reference, Scenario};
use waylay_core::trajectory::AnalyticTrajectory;
use waylay_core::{ControllerKind, HeadingKind, Parameters};
use waylay_ffi::{WaylayControllerKind, WaylayHeading};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn none_as_zero(v: Option<f64>) -> f64 {
    v.unwrap_or(0.0)
}

/// `scenario.h`: the scenario as C constants, for the firmware's loop.
fn scenario_header(s: &Scenario<f64>) -> String {
    assert_eq!(s.closed_loop.plant_kind, PlantKind::Servo, "the firmware drives velocity servos");
    let Reference::Analytic(AnalyticTrajectory::Circle(c)) = &s.reference else {
        panic!("a circle reference")
    };
    // The ABI's own enums give the values the header writes.
    let heading = match s.closed_loop.strategy.kind() {
        HeadingKind::Reference => WaylayHeading::Reference,
        HeadingKind::LineOfSight => WaylayHeading::LineOfSight,
        HeadingKind::Intercept => WaylayHeading::Intercept,
        other => panic!("{other:?}: not offered by the C ABI"),
    } as u32;
    let controller = match s.closed_loop.controller.kind() {
        ControllerKind::SlidingMode => WaylayControllerKind::SlidingMode,
        ControllerKind::Backstepping => WaylayControllerKind::Backstepping,
        ControllerKind::Kanayama => WaylayControllerKind::Kanayama,
        other => panic!("{other:?}: not offered by the C ABI"),
    } as u32;
    let (m, l) = (&s.closed_loop.model, &s.closed_loop.limits);
    let f = |v: f64| format!("{v:?}f");
    let mut h =
        String::from("/* Written by crates/ffi/tests/firmware.rs from a scenario file. */\n#pragma once\n");
    let robot =
        [m.half_track, m.wheel_radius, m.mass, m.platform_mass, m.inertia, m.wheel_inertia, m.com_offset];
    let list = |v: &[f64]| v.iter().map(|x| f(*x)).collect::<Vec<_>>().join(", ");
    writeln!(h, "#define SCENARIO_ROBOT {{{}}}", list(&robot)).unwrap();
    let limits =
        [l.torque, l.wheel_speed, l.motion.v, l.motion.w, l.motion.accel, l.motion.alpha].map(none_as_zero);
    writeln!(h, "#define SCENARIO_LIMITS {{{}}}", list(&limits)).unwrap();
    let circle = [c.center_x, c.center_y, c.radius, c.speed, c.start_angle];
    writeln!(h, "#define SCENARIO_CIRCLE {{{}, {}}}", list(&circle), c.clockwise).unwrap();
    let p = s.closed_loop.initial.pose;
    writeln!(h, "#define SCENARIO_START {{{}}}", list(&[p.x, p.y, p.theta])).unwrap();
    writeln!(h, "#define SCENARIO_HEADING {heading}u\n#define SCENARIO_CONTROLLER {controller}u").unwrap();
    let gains: Vec<String> = s
        .closed_loop
        .controller
        .param_names()
        .iter()
        .map(|n| format!("{{\"{n}\", {}}}", f(s.closed_loop.controller.param(n).unwrap())))
        .collect();
    writeln!(h, "#define SCENARIO_GAINS {{{}}}", gains.join(", ")).unwrap();
    writeln!(h, "#define SCENARIO_SERVO_TIME_CONSTANT {}", f(1.0 / s.closed_loop.velocity_loop.k_v)).unwrap();
    writeln!(
        h,
        "#define SCENARIO_DT {}\n#define SCENARIO_CONTROL_EVERY {}",
        f(s.closed_loop.dt),
        s.closed_loop.control_every
    )
    .unwrap();
    writeln!(h, "#define SCENARIO_ENCODER_COUNTS {}u", s.encoder_counts.unwrap_or(4096)).unwrap();
    writeln!(h, "#define SCENARIO_STANDOFF_DELAY {}", f(s.standoff_delay())).unwrap();
    writeln!(h, "#define SCENARIO_TICKS {}u", s.steps() / s.closed_loop.control_every as usize).unwrap();
    h
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The C compiler's flags, on the host and the device alike.
const FLAGS: [&str; 6] = ["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off"];

/// The firmware's C sources and the ABI's header folder.
fn sources() -> (PathBuf, PathBuf) {
    (root().join("examples/firmware-c"), root().join("crates/ffi/include"))
}

/// The same C loop against the host's static library, run: its summary.
fn on_the_host(dir: &Path) -> String {
    let (src, include) = sources();
    run(Command::new(env!("CARGO")).args(["build", "-p", "waylay-ffi"]).current_dir(root()));
    let host_lib = root().join("target/debug/libwaylay_ffi.a");
    let host = dir.join("host");
    run(Command::new("cc")
        .args(FLAGS)
        .arg("-I")
        .arg(dir)
        .arg("-I")
        .arg(&include)
        .args([src.join("burger.c"), src.join("host.c"), host_lib])
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&host));
    run(&mut Command::new(&host))
}

/// The firmware against the static library for thumbv7em-none-eabihf, without std.
fn device_elf(dir: &Path) -> PathBuf {
    let (src, include) = sources();
    run(Command::new(env!("CARGO"))
        .args(["build", "-p", "waylay-ffi", "--release", "--target", "thumbv7em-none-eabihf"])
        .arg("--no-default-features")
        .current_dir(root()));
    let lib = root().join("target/thumbv7em-none-eabihf/release/libwaylay_ffi.a");
    let elf = dir.join("firmware.elf");
    run(Command::new("arm-none-eabi-gcc")
        .args(FLAGS)
        .args(["-mcpu=cortex-m7", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv5-sp-d16", "-nostartfiles"])
        .args(["--specs=rdimon.specs", "-Wl,--gc-sections", "-T"])
        .arg(src.join("link.ld"))
        .arg("-I")
        .arg(dir)
        .arg("-I")
        .arg(&include)
        .args([src.join("firmware.c"), src.join("burger.c"), lib])
        .args(["-lm", "-lc", "-lrdimon", "-o"])
        .arg(&elf));
    elf
}

/// The library's share of the flash: its C functions and the Rust code behind them (bytes).
fn library_bytes(elf: &Path) -> u64 {
    let symbols = run(Command::new("arm-none-eabi-nm").args(["--print-size", "--size-sort"]).arg(elf));
    symbols
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let rust_or_abi = f.len() == 4 && (f[3].starts_with("waylay_") || f[3].starts_with("_ZN"));
            (rust_or_abi && matches!(f[2], "T" | "t" | "R" | "r"))
                .then(|| u64::from_str_radix(f[1], 16).unwrap())
        })
        .sum()
}

/// The firmware on QEMU's Cortex-M7, counted in instructions: what it prints.
fn on_qemu(elf: &Path) -> String {
    run(Command::new("timeout")
        .args(["120", "qemu-system-arm", "-machine", "mps2-an500", "-cpu", "cortex-m7", "-nographic"])
        .args(["-monitor", "none", "-serial", "none", "-icount", "shift=0"])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf))
}

#[test]
#[ignore = "slow tier: builds the static library for the Cortex-M and runs the firmware on QEMU (64 s here)"]
fn the_firmware_on_a_cortex_m7_runs_the_hosts_loop_bit_for_bit() {
    let file = root().join("docs/turtlebot3-burger/tuned-30hz.toml");
    let scenario = waylay_scenario::load(&file).unwrap().scenario;
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scenario.h"), scenario_header(&scenario)).unwrap();
    let on_host = on_the_host(dir.path());
    let elf = device_elf(dir.path());
    eprintln!("{}", run(Command::new("arm-none-eabi-size").arg(&elf)));
    eprintln!("the library's code and constants in the firmware: {} bytes", library_bytes(&elf));
    let on_device = on_qemu(&elf);

    let summary = on_device.split_once("summary\n").map(|(_, s)| s).expect(&on_device);
    assert!(summary.starts_with(&on_host), "device:\n{summary}\nhost:\n{on_host}");
    assert!(on_host.contains("errors 0\n") && on_host.contains("ticks 1800\n"), "{on_host}");
    let worst: u64 = summary
        .lines()
        .find_map(|l| l.strip_prefix("step_instructions_worst "))
        .and_then(|v| v.parse().ok())
        .unwrap();
    eprintln!("{summary}");
    assert!(worst > 0, "{summary}");

    // And the robot got there: at the horizon it holds the stand-off point within 5 cm.
    let bits = |name: &str| {
        let hex = summary.lines().find_map(|l| l.strip_prefix(&format!("{name} "))).unwrap();
        f32::from_bits(u32::from_str_radix(hex, 16).unwrap())
    };
    let Reference::Analytic(AnalyticTrajectory::Circle(c)) = scenario.reference else { unreachable!() };
    let end = waylay_core::trajectory::Trajectory::sample(
        &c,
        scenario.closed_loop.horizon - scenario.standoff_delay(),
    );
    let distance = (f64::from(bits("x")) - end.pose.x).hypot(f64::from(bits("y")) - end.pose.y);
    assert!(distance < 0.05, "{distance} m from the stand-off point");
}
