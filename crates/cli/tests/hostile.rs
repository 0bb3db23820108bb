//! The binary against a hostile user, one table per class of bad input: each case states the
//! exit code, what the message must name, and that nothing was written.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use waylay_core::paper;

fn waylay() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waylay"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn paper() -> String {
    std::fs::read_to_string(root().join("scenarios/paper-circle.toml")).unwrap()
}

fn run(args: &[&str]) -> Output {
    waylay().args(args).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Every file under `dir`, hidden ones included.
fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                out.extend(files_in(&p));
            }
            out.push(p);
        }
    }
    out.sort();
    out
}

/// A scenario file's text, the path its message must name and the `file:line:col` it must give.
/// Each runs through `validate`, `simulate --out` and `tune --out`: exit 2, the message, and the
/// output folder left absent.
const BAD_FILES: &[(&str, &str, &str)] = &[
    // Sizes.
    ("[tune.swarm]\nswarm_size = 18446744073709551615\n", "tune.swarm.swarm_size", ":2:14"),
    ("[tune.swarm]\nswarm_size = 1000000000\n", "tune.swarm.swarm_size: 1000000000 is not accepted", ":2:14"),
    ("[tune.swarm]\nmax_iterations = 100000000\n", "tune.swarm.max_iterations", ":2:18"),
    ("[tune.swarm]\nmax_stall_iterations = 0\n", "tune.swarm.max_stall_iterations", ":2:24"),
    ("[simulation]\nhorizon = 1e12\n", "simulation.horizon", ":2:11"),
    ("[simulation]\ndt = 1e-6\nhorizon = 1000.0\ntrace_decimation = 1\n", "simulation.horizon", ":3:11"),
    ("[simulation]\ncontrol_every = 0\n", "simulation.control_every", ":2:17"),
    ("[simulation]\ncontrol_every = 99999999999\n", "simulation.control_every", ":2:17"),
    ("[simulation]\ntrace_decimation = -3\n", "simulation.trace_decimation", ":2:20"),
    ("[tune]\nseed = 99999999999999999999999\n", "tune.seed", ":2:8"),
    ("[sweep]\ncases = 0\n", "sweep.cases", ":2:9"),
    // Each message names the key the file writes, at the value, with what is wrong.
    ("[simulation]\ndt = 1e-300\n", "simulation.dt: 1e-300 is not accepted: expected at most 1e8 steps", ":2:6"),
    ("[simulation]\nhorizon = 1e-300\n", "simulation.horizon: 1e-300 is not accepted: expected at least dt", ":2:11"),
    (
        "[reference]\nkind = \"profile\"\nknots = [[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.5, 1.0, 0.0]]\n",
        "reference.knots[2].t: 0.5 is not accepted",
        ":3:45",
    ),
    (
        "[reference]\nkind = \"spline\"\nwaypoints = [[0.0, 0.0], [1.0, 1.0], [1.0, 1.0]]\n",
        "reference.waypoints[2]: [1, 1] is not accepted: expected a point distinct",
        ":3:38",
    ),
    ("[robot]\nmass = 4.5 junk\n", "robot.mass: \"junk\" after the value 4.5: a value ends its line", ":2:12"),
    ("[robot]\nmass =\n", "robot.mass: no value after `=`", ":2:7"),
    ("[robot]\nmass = heavy\n", "robot.mass: \"heavy\" is not a value: quote text", ":2:8"),
    ("[tune.swarm]\nswarm_size = 4.0\n", "swarm_size: 4.0 (a decimal number) is not accepted: expected an integer", ":2:14"),
    ("[robot]\nmass = 1.0\n\"mass\" = 2.0\n", "robot.mass: \"mass\" is set twice in this table", ":3:1"),
    (
        "[sweep]\nmode = \"grid\"\ngrid_points = 100\nstart_x = [0.0, 1.0]\nstart_y = [0.0, 1.0]\nstart_theta = [0.0, 1.0]\n\
         mass_scale = [0.9, 1.1]\ninertia_scale = [0.9, 1.1]\nwheel_radius_scale = [0.9, 1.1]\n\
         noise_position_std = [0.0, 0.01]\nnoise_heading_std = [0.0, 0.01]\nspeed_ratio = [0.5, 1.0]\n",
        "a campaign of 6.000e16 runs (1.000e16 cases, 100 points over 8 dimensions, x 6 configurations)",
        ":3:15",
    ),
    ("[tune]\nparams = [{ name = \"kappa\" }]\n", "as configured: g1, g2, phi, lambda1, lambda2, lambda3, singularity_margin (", ":2:20"),
    // The paper's tune.params after controller.kind changed: refused by every command, saying why.
    (
        "[controller]\nkind = \"backstepping\"\n[tune]\nparams = [{ name = \"g1\" }]\n",
        "every command checks the whole file, [tune] included: after changing controller.kind",
        ":4:20",
    ),
    ("[tune]\nparams = []\n", "tune.params: [] is not accepted: expected at least one parameter", ":2:10"),
    ("[sweep]\ncases = 5000000\n", "sweep.cases", ":2:9"),
    ("[sweep]\nmode = \"grid\"\ngrid_points = 0\n", "sweep.grid_points", ":3:15"),
    ("[sweep]\nmode = \"grid\"\ngrid_points = 1000\nstart_x = [0, 1]\nstart_y = [0, 1]\n", "sweep.grid_points", ":3:15"),
    ("[simulation]\nhorizon = 5000.0\n[reference]\nkind = \"profile\"\nknots = [[0, 1, 0]]\n", "reference", ":3:1"),
    // Silent wrong results, now refused.
    ("[robot]\ninitial_pose = [1, 2, 3, 4]\n", "robot.initial_pose: [1, 2, 3, 4] is not accepted", ":2:16"),
    ("[robot]\ninitial_pose = [1, 2]\n", "robot.initial_pose", ":2:16"),
    ("[robot]\ninitial_velocity = [0, \"x\"]\n", "robot.initial_velocity", ":2:20"),
    ("[tune]\nparams = [{ name = \"g1\" }, { name = \"g1\" }]\n", "tune.params[1].name: \"g1\" is tuned twice", ":2:"),
    ("[controller]\nkind = \"backstepping\"\n[tune]\nparams = [{ name = \"bd\" }, { name = \"b\" }]\n", "tune.params[1].name", ":4:"),
    ("[tune.swarm]\nobjective_limit = nan\n", "tune.swarm.objective_limit: NaN is not accepted", ":2:19"),
    ("[tune.swarm]\nmax_time = -1.0\n", "tune.swarm.max_time", ":2:12"),
    ("[tune.swarm]\nmax_iterations = 0\n", "tune.swarm.max_iterations: 0 is not accepted", ":2:18"),
    ("[tune]\npenalty = inf\n", "tune.penalty", ":2:11"),
    ("[tune]\nparams = [{ name = \"g1\", min = nan, max = 1.0 }]\n", "tune.params[0].min", ":2:"),
    ("[tune]\nparams = [{ name = \"g1\", min = -5.0, max = 1.0 }]\n", "tune.params[0].min", ":2:"),
    ("[tune]\nparams = [{ name = \"g1\", mn = 1.0 }]\n", "tune.params[0].mn: unknown key", ":2:"),
    ("[plant]\ndisturbance_std = 0.1\n", "plant.disturbance_std: has no effect with disturbance = \"none\"", ":2:19"),
    ("[plant]\ndisturbance = \"random\"\ndisturbance_right = 0.1\n", "plant.disturbance_right: has no effect", ":3:21"),
    ("[plant]\nmodel = \"kinematic\"\nvelocity_gain = 20.0\n", "plant.velocity_gain: has no effect", ":3:17"),
    ("[plant]\nnoise_seed = 4\n", "plant.noise_seed: has no effect", ":2:14"),
    ("[controller]\nkind = \"backstepping\"\ng1 = 3.0\n", "controller.g1: unknown key \"g1\" in [controller]", ":3:1"),
    ("[controller]\nkappa = 0.5\n", "controller.kappa: has no effect with lambda2_mode = \"fixed\"", ":2:9"),
    ("[controller]\nlambda2_mode = \"state_dependent\"\nlambda2 = 3.0\n", "controller.lambda2: has no effect", ":3:11"),
    ("[controller]\nlambda2_mode = \"state_dependent\"\nkappa = 1.5\n", "controller.kappa: 1.5 is not accepted: expected a number in [0, 1]", ":3:9"),
    ("[reference]\nkind = \"line\"\nradius = 3.0\n", "reference.radius: unknown key", ":3:1"),
    ("[sweep]\nmode = \"grid\"\ncases = 10\n", "sweep.cases: has no effect with mode = \"grid\"", ":3:9"),
    ("[sweep]\nstrategies = []\n", "sweep.strategies", ":2:14"),
    ("[sweep]\nstrategies = [\"intercept\", \"intercept\"]\n", "sweep.strategies[1]: \"intercept\" is listed twice", ":2:28"),
    ("[sweep]\ncontrollers = [\"pid\"]\n", "sweep.controllers[0]: \"pid\" is not accepted", ":2:16"),
    ("[sweep]\nmass_scale = [1.2, 0.9]\n", "sweep.mass_scale", ":2:14"),
    ("[sweep]\nnoise_position_std = [-1.0, 0.1]\n", "sweep.noise_position_std", ":2:22"),
    ("[sweep]\nreferences = [{ kind = \"circle\", radius = -1.0 }]\n", "sweep.references[0].radius", ":2:"),
    ("[sweep]\nbogus = 1\n", "sweep.bogus: unknown key", ":2:1"),
    // Locations: at the value, under its own key.
    ("[controller]\ng1 = \"fast\"\n", "controller.g1: \"fast\" is not accepted: expected a number in [0, 1e6] (1/s)", ":2:6"),
    ("[robot]\nmass = nan\ninertia = 3.0\n", "robot.mass: NaN is not accepted", ":2:8"),
    ("[robot]\nmass = 4.5\ninertia = nan\n", "robot.inertia: NaN is not accepted", ":3:11"),
    ("[tune.swarm]\nself_weight = \"a lot\"\n", "tune.swarm.self_weight", ":2:15"),
    ("[tune.swarm]\ninertia_range = [1.1, 0.1]\n", "tune.swarm.inertia_range", ":2:17"),
    ("[robot]\nmass = 99999999999999999999999999\n", "robot.mass", ":2:8"),
    ("[robot\nmass = 1.0\n", "unclosed table", ":1:7"),
    ("robot = 3\n", "robot: 3 is not accepted: expected a table [robot]", ":1:9"),
    ("[[robot]]\nmass = 1.0\n", "robot: a list of tables is not accepted", ":1:"),
    ("[robt]\nmass = 1.0\n", "robt: unknown key \"robt\" in the file", ":1:2"),
    ("name = 5\n", "name: 5 is not accepted", ":1:8"),
    ("name = \"a\\u0007b\"\n", "name: \"a\\u{7}b\" is not accepted", ":1:8"),
    ("[heading]\nstrategy = \"lineofsight\"\n", "heading.strategy: \"lineofsight\" is not accepted: expected one of \"reference\", \"line_of_sight\", \"intercept\", \"pure_pursuit\" or \"proportional_navigation\"", ":2:12"),
    ("[robot]\nplatform_mass = 9.0\n", "robot.platform_mass: 9 is not accepted: expected at most mass (4.5 kg)", ":2:17"),
    ("[reference]\nkind = \"profile\"\nknots = [[1, 1, 0]]\n", "reference.knots[0].t", ":3:"),
    ("[reference]\nkind = \"profile\"\nknots = [[0, 1, 0], [0, 2, 0]]\n", "reference.knots[1].t", ":3:"),
    ("[reference]\nkind = \"spline\"\nwaypoints = [[0, 0]]\n", "reference.waypoints", ":3:"),
    ("[reference]\nkind = \"spline\"\n", "reference.waypoints: missing", ":1:1"),
    // Robots that take velocity commands: every new key at its value, with what is accepted.
    ("[plant]\nvelocity_gain = 2000.0\n", "plant.velocity_gain: 2000 is not accepted: the velocity loop runs at every step of simulation.dt = 0.001 s, and K dt = 2 > 1", ":2:17"),
    ("[plant]\nmodel = \"servo\"\nservo_time_constant = 0.0001\n", "plant.servo_time_constant: 0.0001 is not accepted: expected at least simulation.dt = 0.001 s", ":3:23"),
    ("[plant]\nmodel = \"servo\"\nservo_time_constant = -1.0\n", "plant.servo_time_constant: -1 is not accepted", ":3:23"),
    ("[plant]\nservo_time_constant = 0.1\n", "plant.servo_time_constant: has no effect with model = \"dynamic\"", ":2:23"),
    ("[plant]\nmodel = \"servo\"\nvelocity_gain = 20.0\n", "plant.velocity_gain: has no effect with model = \"servo\"", ":3:17"),
    ("[plant]\ninertia_scale = 1e6\n", "plant.inertia_scale: 1000000 is not accepted: it makes the plant's inertia 3000000 kg m^2, and inertia must be a number in [1e-6, 1e6] (kg m^2)", ":2:17"),
    ("[plant]\nmodel = \"servo\"\nmass_scale = 1.2\n", "plant.mass_scale: has no effect with plant.model = \"servo\" (its wheels follow their speeds whatever the load", ":3:14"),
    ("[plant]\nmodel = \"servo\"\ndisturbance = \"random\"\ndisturbance_std = 0.1\n", "plant.disturbance: has no effect with model = \"servo\"", ":3:15"),
    ("[plant]\nlatency_ticks = 9\n", "plant.latency_ticks: 9 is not accepted: expected an integer in [0, 8]", ":2:17"),
    ("[plant]\nlatency_ticks = 1.5\n", "plant.latency_ticks", ":2:17"),
    ("[plant]\nencoder_counts = 0\n", "plant.encoder_counts: 0 is not accepted", ":2:18"),
    ("[plant]\ntarget_noise_position_std = 0.01\n", "plant.target_noise_position_std: has no effect with target_velocity = \"true\"", ":2:29"),
    ("[plant]\ntarget_velocity = \"estimated\"\ntarget_filter_time_constant = 0.0\n", "plant.target_filter_time_constant: 0 is not accepted", ":3:31"),
    ("[robot]\nlinear_speed_limit = 2.0\n", "robot.linear_speed_limit: 2 is not accepted: expected at least the reference's speed, 4 m/s", ":2:22"),
    ("[robot]\nangular_speed_limit = 0.5\n", "robot.angular_speed_limit: 0.5 is not accepted: expected at least the reference's turn rate, 1 rad/s", ":2:23"),
    ("[robot]\nlinear_accel_limit = 0.0\n", "robot.linear_accel_limit: 0 is not accepted", ":2:22"),
    ("[reference]\nstandoff_lateral = 4.0\n", "reference.standoff_lateral: 4 is not accepted: expected less than the circle's radius (4 m)", ":2:20"),
    ("[reference]\nstandoff_behind = -0.3\n", "reference.standoff_behind: -0.3 is not accepted", ":2:19"),
    ("[reference]\nkind = \"lemniscate\"\nstandoff_behind = 0.3\n", "reference.standoff_behind: 0.3 is not accepted: expected 0 for this reference: a distance behind needs a moving reference of constant speed (circle, line), not lemniscate", ":3:19"),
    ("[plant]\nmodel = \"servo\"\n[tune]\ncost = \"torque_energy\"\n", "tune.cost: torque_energy has no value with plant.model = \"servo\"", ":4:8"),
    ("[plant]\nmodel = \"servo\"\n[tune.constraints]\npeak_torque = 1.0\n", "tune.constraints.peak_torque: peak_torque has no value", ":4:15"),
    ("[plant]\nmodel = \"servo\"\n[sweep]\nmass_scale = [0.8, 1.2]\n", "sweep.mass_scale: has no effect with plant.model = \"servo\"", ":4:14"),
    ("[sweep]\nlatency_ticks = [0.0, 9.0]\n", "sweep.latency_ticks: [0, 9] is not accepted: expected ticks within [0, 8]", ":2:17"),
];

#[test]
fn bad_scenario_files_exit_2_with_a_located_message_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for (i, (text, names, at)) in BAD_FILES.iter().enumerate() {
        let f = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&f, text).unwrap();
        let out_dir = dir.path().join(format!("out{i}"));
        for args in [
            vec!["validate", f.to_str().unwrap()],
            vec!["simulate", f.to_str().unwrap(), "--out", out_dir.to_str().unwrap()],
            vec!["tune", f.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--quiet"],
        ] {
            let o = run(&args);
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{args:?} on {text:?}: {err}");
            assert!(err.contains(names), "{args:?} on {text:?}: expected {names:?} in {err}");
            assert!(
                err.contains(&format!("bad{i}.toml{at}")),
                "{args:?} on {text:?}: expected {at} in {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
            assert!(!out_dir.exists(), "{args:?} on {text:?} wrote {}", out_dir.display());
        }
    }
    // Only the inputs are left: no temporary files, no lock, no checkpoint.
    let left: Vec<PathBuf> =
        files_in(dir.path()).into_iter().filter(|p| !p.to_string_lossy().ends_with(".toml")).collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn bad_arguments_and_files_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper()).unwrap();
    let big = dir.path().join("big.toml");
    std::fs::write(&big, format!("{}\n# {}\n", paper(), "x".repeat(2 << 20))).unwrap();
    let binary = dir.path().join("bin.toml");
    std::fs::write(&binary, [0xff_u8, 0xfe, 0x00, 0x41]).unwrap();
    let long_line = dir.path().join("long-line.csv");
    std::fs::write(&long_line, "t".repeat(2 << 20)).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["validate", "/dev/zero"], "not a regular file"),
        (vec!["validate", big.to_str().unwrap()], "longer than 1048576 bytes"),
        (vec!["validate", binary.to_str().unwrap()], "bin.toml:1:1: not UTF-8"),
        (vec!["validate", dir.path().to_str().unwrap()], "cannot read the scenario"),
        (vec!["validate", "no-such-file.toml"], "cannot read the scenario"),
        (vec!["--threads", "10000", "simulate", p.to_str().unwrap()], "--threads 10000 is not accepted"),
        (vec!["--threads", "0", "tune", p.to_str().unwrap()], "--threads 0 is not accepted"),
        (vec!["sweep", p.to_str().unwrap()], "has no [sweep] section"),
        (vec!["plot", "no-such-trace.csv"], "cannot read the trace"),
        (vec!["plot", "/dev/zero"], "/dev/zero: cannot read the trace: is not a regular file"),
        (vec!["plot", long_line.to_str().unwrap()], "long-line.csv:1: a line longer than"),
    ];
    for (args, message) in cases {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn plot_refuses_a_trace_without_rows() {
    let dir = tempfile::tempdir().unwrap();
    let header = waylay_core::sim::TRACE_COLUMNS.join(",");
    for (name, text, message) in [
        ("empty.csv", String::new(), "empty trace file"),
        ("header.csv", format!("{header}\n"), "a header and no rows"),
        ("short.csv", format!("{header}\n1,2\n"), "short.csv:2: 2 cells"),
        ("word.csv", format!("{header}\n{}\n", vec!["x"; 27].join(",")), "is not a number"),
        (
            "nan.csv",
            format!("{header}\n{}\n", vec!["nan"; 27].join(",")),
            "nan.csv:2: column t: \"nan\" is not a finite number",
        ),
        (
            "inf.csv",
            format!("{header}\n{}\n", vec!["1e999"; 27].join(",")),
            "\"1e999\" is not a finite number",
        ),
        ("nocol.csv", "t,x\n0,1\n".into(), "has no column"),
    ] {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        let o = run(&["plot", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{name}: {}", stderr(&o));
    }
    let svgs = files_in(dir.path()).into_iter().filter(|p| p.extension().is_some_and(|e| e == "svg")).count();
    assert_eq!(svgs, 0, "no figure from a trace that has none");
}

#[test]
fn output_folders_are_checked_before_the_work_and_complete_or_absent() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper()).unwrap();
    let a_file = dir.path().join("a-file");
    std::fs::write(&a_file, "mine").unwrap();
    let foreign = dir.path().join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    for (out, message) in [
        (&a_file, "exists and is not a folder"),
        (&foreign, "is not empty and is not a waylay output folder"),
    ] {
        for cmd in ["simulate", "tune", "compare"] {
            let o = run(&[cmd, p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
            assert_eq!(o.status.code(), Some(2), "{cmd}: {}", stderr(&o));
            assert!(stderr(&o).contains(message), "{cmd}: {}", stderr(&o));
        }
    }
    assert_eq!(std::fs::read_to_string(&a_file).unwrap(), "mine");
    assert_eq!(std::fs::read_to_string(foreign.join("notes.txt")).unwrap(), "mine");
    // A missing parent is created; a rerun replaces the whole folder when it holds only what
    // the first run wrote.
    let out = dir.path().join("deep/er/run");
    let o = run(&["simulate", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_file(out.join("xy.svg")).unwrap();
    // What a killed run leaves beside it (marked as a folder being built) goes with the next run.
    let killed = out.parent().unwrap().join(".waylay-partial-run-killed");
    std::fs::create_dir(&killed).unwrap();
    std::fs::write(killed.join("trace.csv"), "half").unwrap();
    std::fs::write(killed.join(".waylay-staging"), "").unwrap();
    let o = run(&["simulate", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("xy.svg").exists() && out.join("trace.csv").exists());
    let names: Vec<String> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["run".to_string()], "no temporary folder or lock is left beside it");
}

#[cfg(unix)]
#[test]
fn a_locked_output_folder_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper()).unwrap();
    let out = dir.path().join("run");
    // Another run holds the lock.
    let lock = std::fs::File::create(dir.path().join(".run.waylay-lock")).unwrap();
    lock.lock().unwrap();
    let o = run(&["simulate", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("another waylay run is writing it"), "{}", stderr(&o));
    assert!(!out.exists());
    lock.unlock().unwrap();
    assert!(run(&["simulate", p.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.success());
}

#[cfg(unix)]
#[test]
fn files_follow_the_umask() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper().replace("horizon = 10.0", "horizon = 1.0")).unwrap();
    for (umask, file_mode, dir_mode) in [("022", 0o644, 0o755), ("077", 0o600, 0o700), ("002", 0o664, 0o775)]
    {
        let out = dir.path().join(format!("run{umask}"));
        let ck = dir.path().join(format!("ck{umask}.json"));
        let script = format!("umask {umask} && exec \"$0\" simulate \"$1\" --out \"$2\"",);
        let o = Command::new("sh")
            .args(["-c", &script, env!("CARGO_BIN_EXE_waylay"), p.to_str().unwrap(), out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let tune = format!("umask {umask} && exec \"$0\" tune \"$1\" --quiet --checkpoint \"$2\"");
        let small = dir.path().join("small.toml");
        std::fs::write(
            &small,
            paper().replace("horizon = 10.0", "horizon = 0.5")
                + "\n[tune.swarm]\nmax_iterations = 1\nswarm_size = 4\n",
        )
        .unwrap();
        let o = Command::new("sh")
            .args(["-c", &tune, env!("CARGO_BIN_EXE_waylay"), small.to_str().unwrap(), ck.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", stderr(&o));
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&out), dir_mode, "the folder under umask {umask}");
        for f in ["trace.csv", "summary.json", "xy.svg"] {
            assert_eq!(mode(&out.join(f)), file_mode, "{f} under umask {umask}");
        }
        assert_eq!(mode(&ck), file_mode, "the checkpoint under umask {umask}");
    }
}

#[cfg(unix)]
#[test]
fn closed_pipes_end_quietly_and_full_disks_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper().replace("horizon = 10.0", "horizon = 1.0")).unwrap();
    for args in [
        vec!["simulate", p.to_str().unwrap(), "--json"],
        vec!["example"],
        vec!["validate", p.to_str().unwrap()],
    ] {
        let mut child = waylay().args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take()); // the reader goes away at once, like `| head -c 0`
        let o = child.wait_with_output().unwrap();
        assert!(!stderr(&o).contains("panicked"), "{args:?}: {}", stderr(&o));
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let o = waylay().args(&args).stdout(full).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?} > /dev/full: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot write to standard output"), "{}", stderr(&o));
    }
}

#[test]
fn names_with_markup_and_control_characters_give_svg_that_is_xml() {
    let dir = tempfile::tempdir().unwrap();
    let text = paper().replace("horizon = 10.0", "horizon = 1.0");
    let named = dir.path().join("markup.toml");
    std::fs::write(&named, text.replace("name = \"paper-circle\"", "name = \"a <b> & 'c' \\\"d\\\"\""))
        .unwrap();
    let stem = dir.path().join("ctl\u{7}\u{1b}[31m.toml");
    std::fs::write(&stem, text.replace("name = \"paper-circle\"\n", "")).unwrap();
    for (f, must) in [(&named, "a &lt;b&gt; &amp;"), (&stem, "ctl")] {
        let out = dir.path().join(format!("out-{}", f.file_stem().unwrap().len()));
        let o = run(&["simulate", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        for svg in ["xy.svg", "errors.svg", "controls.svg"] {
            let s = std::fs::read_to_string(out.join(svg)).unwrap();
            assert!(s.contains(must), "{svg}");
            assert!(
                !s.chars().any(|c| c.is_control() && !matches!(c, '\n' | '\t' | '\r')),
                "{svg} has a control character"
            );
            assert!(!s.contains("<b>") && s.matches('<').count() == s.matches('>').count(), "{svg}");
        }
    }
}

#[test]
fn a_tune_in_which_every_run_fails_writes_nothing_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("fails.toml");
    // A command bound no run can keep: every evaluation fails.
    let text = paper().replace("horizon = 10.0", "horizon = 0.5")
        + "\n[tune.swarm]\nmax_iterations = 2\nswarm_size = 4\n";
    std::fs::write(&f, text.replace("seed = 1", "seed = 1\ncommand_bound_v = 1e-6")).unwrap();
    let out = dir.path().join("out");
    let o = run(&["tune", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("every position the swarm tried failed"), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing was written"), "{}", stderr(&o));
    assert!(!out.exists());
    // With --checkpoint, the message says the checkpoint was written, which it was.
    let ck = dir.path().join("ck.json");
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--checkpoint", ck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("nothing was written but the checkpoint {}", ck.display())),
        "{}",
        stderr(&o)
    );
    assert!(ck.exists());
}

#[test]
fn non_finite_metrics_print_as_numbers_not_as_never() {
    assert_eq!(waylay_cli::export::table::num(Some(f64::NAN), 3), "NaN");
    assert_eq!(waylay_cli::export::table::num(Some(f64::INFINITY), 3), "inf");
    assert_eq!(waylay_cli::export::table::num(None, 3), "-");
}

/// A small tuning, its checkpoint after `iterations`, and the uninterrupted result.
fn checkpointed(dir: &Path) -> (PathBuf, PathBuf, Value) {
    let f = dir.join("t.toml");
    std::fs::write(
        &f,
        paper().replace("horizon = 10.0", "horizon = 1.0")
            + "\n[tune.swarm]\nmax_iterations = 3\nswarm_size = 6\n",
    )
    .unwrap();
    let ck = dir.join("ck.json");
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--json", "--checkpoint", ck.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let whole: Value = serde_json::from_slice(&o.stdout).unwrap();
    (f, ck, whole)
}

#[test]
fn edited_checkpoints_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (f, ck, _) = checkpointed(dir.path());
    let good: Value = serde_json::from_str(&std::fs::read_to_string(&ck).unwrap()).unwrap();
    type Edit = fn(&mut Value);
    let edits: Vec<(&str, Edit, &str)> = vec![
        ("best cost -1", |v| v["swarm"]["best_cost"] = (-1.0).into(), "not consistent"),
        ("a particle outside the bounds", |v| v["swarm"]["x"][0][0] = 1e6.into(), "outside the bounds"),
        (
            "a wrong dimension",
            |v| v["swarm"]["x"][0].as_array_mut().unwrap().push(1.0.into()),
            "outside the bounds",
        ),
        ("iteration 1e12", |v| v["swarm"]["iteration"] = 1_000_000_000_000_u64.into(), "disagree"),
        ("an unknown format", |v| v["format"] = 99.into(), "checkpoint format Some(99)"),
        (
            "no format",
            |v| {
                v.as_object_mut().unwrap().remove("format");
            },
            "checkpoint format None",
        ),
        ("another problem", |v| v["problem_fingerprint"] = "0".into(), "another tuning problem"),
        ("a field of its own", |v| v["extra"] = 1.into(), "unknown field"),
        ("a NaN velocity", |v| v["swarm"]["v"][0][0] = Value::Null, "not a waylay tune checkpoint"),
        ("more failures than runs", |v| v["failures"] = 1_000_000.into(), "counters"),
        ("other swarm options", |v| v["swarm"]["options"]["self_weight"] = 2.0.into(), "options differ"),
        // Edits that keep every invariant are caught by the seal.
        (
            "the generator one word on",
            |v| v["swarm"]["rng"]["word_pos"] = 259.into(),
            "was edited after waylay wrote it",
        ),
        (
            "another stop reason",
            |v| v["swarm"]["stopped"] = "stall".into(),
            "was edited after waylay wrote it",
        ),
        ("a huge velocity", |v| v["swarm"]["v"][0][0] = 1e300.into(), "was edited after waylay wrote it"),
        ("no seal", |v| v["seal"] = "".into(), "was edited after waylay wrote it"),
    ];
    for (what, edit, message) in edits {
        let mut v = good.clone();
        edit(&mut v);
        let bad = dir.path().join("bad.json");
        std::fs::write(&bad, serde_json::to_string(&v).unwrap()).unwrap();
        let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--resume", bad.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{what}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{what}: {}", stderr(&o));
    }
    for text in ["", "{", "[]", "null"] {
        let bad = dir.path().join("bad.json");
        std::fs::write(&bad, text).unwrap();
        let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--resume", bad.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text:?}: {}", stderr(&o));
    }
}

#[test]
fn a_checkpoint_resumes_only_with_its_seed_and_its_problem() {
    let dir = tempfile::tempdir().unwrap();
    let (f, ck, whole) = checkpointed(dir.path());
    // The file's tune.seed, changed, is refused as --seed is.
    let reseeded = dir.path().join("reseeded.toml");
    std::fs::write(&reseeded, std::fs::read_to_string(&f).unwrap().replace("seed = 1\n", "seed = 2\n"))
        .unwrap();
    let o = run(&["tune", reseeded.to_str().unwrap(), "--quiet", "--resume", ck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("differs from the checkpoint's seed 1"), "{}", stderr(&o));
    // --seed beside --resume must agree with the checkpoint.
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--seed", "7", "--resume", ck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--seed 7 differs from the checkpoint's seed 1"), "{}", stderr(&o));
    // A comment or a reordered key does not change the problem: the resume is accepted and ends
    // where the uninterrupted run did.
    let text = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, format!("# a note\n{text}\n# another\n")).unwrap();
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--json", "--resume", ck.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let resumed: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(resumed["best_cost"], whole["best_cost"]);
    // A changed gain bound is another problem.
    std::fs::write(&f, text.replace("max = 100.0 }]", "max = 50.0 }]")).unwrap();
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--resume", ck.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn compare_tune_tunes_each_controller_over_its_own_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("c.toml");
    std::fs::write(
        &f,
        paper().replace("horizon = 10.0", "horizon = 1.0")
            + "\n[tune.swarm]\nmax_iterations = 1\nswarm_size = 4\n",
    )
    .unwrap();
    let o = run(&["compare", f.to_str().unwrap(), "--tune", "--json", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 20);
    for r in runs {
        let g = &r["gains"];
        match r["controller"].as_str().unwrap() {
            // The file's own tune.params (g1, g2) for its controller; the paper's for the others.
            "sliding_mode" => {
                assert!(g["g1"].as_f64().unwrap() != paper::SLIDING_MODE_GAINS.intercept.gains[0])
            }
            "backstepping" => {
                assert!(g["a"].as_f64().unwrap() != paper::BACKSTEPPING_GAINS.intercept.gains[0])
            }
            "kanayama" => assert!(g["kx"].as_f64().unwrap() != 2.0),
            _ => assert!(g["q_x"].as_f64().unwrap() != 10.0, "the MPC's weights are tuned"),
        }
    }
}

#[cfg(unix)]
#[test]
fn ctrl_c_stops_a_long_evaluation_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("long.toml");
    // One run is 2e7 steps: the initial swarm alone takes far longer than the wait below.
    let text = paper().replace("horizon = 10.0", "horizon = 20000.0\ntrace_decimation = 100")
        + "\n[tune.swarm]\nmax_iterations = 2\nswarm_size = 8\n";
    std::fs::write(&f, text).unwrap();
    let ck = dir.path().join("ck.json");
    let child = waylay()
        .args(["tune", f.to_str().unwrap(), "--quiet", "--checkpoint", ck.to_str().unwrap()])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(500));
    let sent = std::time::Instant::now();
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    let o = child.wait_with_output().unwrap();
    // Generous against a loaded machine; an uninterrupted iteration takes minutes.
    assert!(sent.elapsed().as_secs() < 20, "Ctrl-C took {:?}", sent.elapsed());
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("interrupted while the initial swarm was evaluated"), "{}", stderr(&o));
    assert!(!ck.exists(), "no checkpoint of a swarm that was never evaluated");
}

#[test]
fn a_weighted_cost_with_a_constraint_is_what_the_tuned_run_costs() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("w.toml");
    let text = paper().replace("horizon = 10.0", "horizon = 1.0").replace(
        "cost = \"itse_control\"",
        "cost = { itse_tracking = 1.0, torque_energy = 1e-5 }\nconstraint_weight = 2.0",
    )
        + "\n[tune.constraints]\npeak_torque = 100.0\n\n[tune.swarm]\nmax_iterations = 2\nswarm_size = 4\n";
    std::fs::write(&f, text).unwrap();
    let out = dir.path().join("t");
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: Value = serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert!(
        r["cost_metric"].as_str().unwrap().contains("subject to peak_torque <= 100"),
        "{}",
        r["cost_metric"]
    );
    let o = run(&["simulate", out.join("tuned.toml").to_str().unwrap(), "--json"]);
    let s: Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = |k: &str| s[k].as_f64().unwrap();
    let expected = f("itse_tracking")
        + 1e-5 * f("torque_energy")
        + 2.0 * ((f("peak_torque_nm") - 100.0).max(0.0) / 100.0);
    let best = r["best_cost"].as_f64().unwrap();
    assert!((best - expected).abs() <= 1e-12 * expected.max(1.0), "tuned {best} vs the run's {expected}");
}

#[test]
fn a_file_the_command_reads_or_keeps_inside_out_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper().replace("horizon = 10.0", "horizon = 1.0")).unwrap();
    let run_dir = dir.path().join("run");
    assert!(run(&["simulate", p.to_str().unwrap(), "--out", run_dir.to_str().unwrap()]).status.success());
    let trace = run_dir.join("trace.csv");
    // Plotting a run's trace into its own folder would replace the folder, trace and all.
    let o = run(&["plot", trace.to_str().unwrap(), "--out", run_dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is inside --out"), "{}", stderr(&o));
    assert!(trace.exists());
    let ck = run_dir.join("ck.json");
    let o = run(&[
        "tune",
        p.to_str().unwrap(),
        "--out",
        run_dir.to_str().unwrap(),
        "--checkpoint",
        ck.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--checkpoint") && stderr(&o).contains("is inside --out"), "{}", stderr(&o));
    // Beside it is fine.
    assert!(run(&["plot", trace.to_str().unwrap(), "--out", dir.path().join("figs").to_str().unwrap()])
        .status
        .success());
}

#[test]
fn a_robust_tuning_runs_its_drawn_cases_and_is_the_same_on_any_number_of_threads() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("r.toml");
    let text = paper().replace("horizon = 10.0", "horizon = 1.0").replace("seed = 1", "seed = 1\naggregate = \"cvar\"\ncvar_fraction = 0.5")
        + "\n[tune.robust]\ncases = 3\nseed = 4\nmass_scale = [0.8, 1.3]\nnoise_position_std = [0.0, 0.01]\n\n[tune.swarm]\nmax_iterations = 2\nswarm_size = 4\n";
    std::fs::write(&f, text).unwrap();
    let tune = |threads: &str| -> Value {
        let o = run(&["--threads", threads, "tune", f.to_str().unwrap(), "--quiet", "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (one, two) = (tune("1"), tune("2"));
    assert_eq!(one["scenarios"], 4, "the scenario and its 3 drawn cases");
    assert_eq!(one["aggregate"], "cvar");
    for key in ["best_cost", "params", "best_history", "mean_history", "runs", "failed_runs"] {
        assert_eq!(one[key], two[key], "{key}");
    }
    refused(
        &f,
        &[
            ("[tune.robust]\ncases = 3\n", "tune.robust: varies nothing"),
            ("[tune.robust]\ncases = 0\nmass_scale = [0.9, 1.1]\n", "tune.robust.cases: 0 is not accepted"),
            (
                "[tune]\ncvar_fraction = 0.2\n",
                "tune.cvar_fraction: has no effect unless aggregate = \"cvar\"",
            ),
            (
                "[tune]\naggregate = \"cvar\"\ncvar_fraction = 1.5\n",
                "tune.cvar_fraction: 1.5 is not accepted",
            ),
            ("[tune.robust]\nmass = [0.9, 1.1]\n", "tune.robust.mass: unknown key"),
        ],
    );
}

#[test]
fn differential_evolution_tunes_from_the_file_and_its_sections_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("de.toml");
    let text = paper()
        .replace("horizon = 10.0", "horizon = 1.0")
        .replace("seed = 1", "seed = 1\noptimizer = \"differential_evolution\"\npolish = \"none\"")
        + "\n[tune.evolution]\nmax_iterations = 3\npopulation = 6\nmutation = \"rand1bin\"\n";
    std::fs::write(&f, text).unwrap();
    let o = run(&["tune", f.to_str().unwrap(), "--quiet", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (v["optimizer"].as_str(), v["iterations"].as_u64(), v["evaluations"].as_u64()),
        (Some("differential_evolution"), Some(3), Some(24))
    );
    refused(&f, &[
        (
            "[tune]\noptimizer = \"differential_evolution\"\n[tune.swarm]\nswarm_size = 10\n",
            "tune.swarm: [tune.swarm] has no effect with optimizer = \"differential_evolution\"",
        ),
        (
            "[tune.evolution]\ncrossover = 0.5\n",
            "tune.evolution: [tune.evolution] has no effect with optimizer = \"particleswarm\"",
        ),
        (
            "[tune]\noptimizer = \"differential_evolution\"\n[tune.evolution]\ncrossover = 1.5\n",
            "tune.evolution.crossover: 1.5 is not accepted",
        ),
        (
            "[tune]\noptimizer = \"differential_evolution\"\n[tune.evolution]\npopulation = 3\n",
            "tune.evolution.population: 3 is not accepted",
        ),
        (
            "[tune]\noptimizer = \"differential_evolution\"\n[tune.evolution]\ninertia_range = [0.1, 1.1]\n",
            "tune.evolution.inertia_range: unknown key",
        ),
        ("[tune]\noptimizer = \"genetic\"\n", "tune.optimizer: \"genetic\" is not accepted"),
    ]);
}

#[test]
fn the_classical_anchors_run_from_the_file_and_their_parameters_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("a.toml");
    for (strategy, extra) in [
        ("pure_pursuit", "lookahead = 0.8\nhorizon = 2.0\n"),
        ("proportional_navigation", "navigation_constant = 4.0\n"),
    ] {
        let text =
            paper().replace("strategy = \"intercept\"", &format!("strategy = \"{strategy}\"\n{extra}"));
        std::fs::write(&f, text).unwrap();
        let o = run(&["simulate", f.to_str().unwrap(), "--json"]);
        assert!(o.status.success(), "{strategy}: {}", stderr(&o));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["strategy"], strategy);
        assert!(
            v["convergence_tracking_s"].as_f64().is_some(),
            "{strategy} converges on the paper's circle: {v}"
        );
    }
    // Proportional navigation's rate N lambda' may be fed to the controller.
    std::fs::write(&f, "[heading]\nstrategy = \"proportional_navigation\"\nrate = \"heading\"\n").unwrap();
    assert!(run(&["validate", f.to_str().unwrap()]).status.success());
    refused(
        &f,
        &[
            (
                "[heading]\nstrategy = \"pure_pursuit\"\nlookahead = -1.0\n",
                "heading.lookahead: -1 is not accepted",
            ),
            (
                "[heading]\nstrategy = \"pure_pursuit\"\nhorizon = 100.0\n",
                "heading.horizon: 100 is not accepted",
            ),
            (
                "[heading]\nstrategy = \"intercept\"\nnavigation_constant = 3.0\n",
                "heading.navigation_constant: has no effect unless strategy = \"proportional_navigation\"",
            ),
            (
                "[heading]\nstrategy = \"proportional_navigation\"\nlookahead = 0.6\n",
                "heading.lookahead: has no effect unless strategy = \"pure_pursuit\"",
            ),
            (
                "[heading]\nstrategy = \"proportional_navigation\"\nnavigation_constant = 25.0\n",
                "heading.navigation_constant: 25 is not accepted",
            ),
            ("[heading]\nstrategy = \"pursuit\"\n", "heading.strategy: \"pursuit\" is not accepted"),
        ],
    );
}

#[test]
fn the_mpc_and_the_anchors_run_in_a_sweep_and_bad_mpc_parameters_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("s.toml");
    // simulate runs the MPC from a file: with theta_r it converges, and nothing falls back.
    let mpc: String = paper()
        .lines()
        .filter(|l| !l.starts_with("g1 =") && !l.starts_with("g2 =") && !l.starts_with("params ="))
        .map(|l| match l {
            "kind = \"sliding_mode\"" => "kind = \"mpc\"\nperiod = 0.02\n".to_string(),
            "strategy = \"intercept\"" => "strategy = \"reference\"\n".to_string(),
            other => format!("{other}\n"),
        })
        .collect();
    std::fs::write(&f, mpc).unwrap();
    let o = run(&["simulate", f.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((v["controller"].as_str(), v["gains"]["period"].as_f64()), (Some("mpc"), Some(0.02)));
    assert!(v["convergence_tracking_s"].as_f64().is_some_and(|t| t < 2.0), "{v}");
    assert!(v.get("fallback_ticks").is_none(), "no fallback: {v}");
    let text = paper().replace("horizon = 10.0", "horizon = 2.0")
        + "\n[sweep]\ncases = 3\nstrategies = [\"pure_pursuit\", \"proportional_navigation\"]\ncontrollers = [\"mpc\", \"kanayama\"]\nstart_x = [4.0, 8.0]\n";
    std::fs::write(&f, text).unwrap();
    let o = run(&["sweep", f.to_str().unwrap(), "--quiet", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!((v["cases"].as_u64(), v["runs"].as_u64()), (Some(3), Some(12)));
    let groups: Vec<(String, String)> = v["groups"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| (g["controller"].as_str().unwrap().into(), g["strategy"].as_str().unwrap().into()))
        .collect();
    assert!(groups.contains(&("mpc".into(), "pure_pursuit".into())), "{groups:?}");
    refused(
        &f,
        &[
            ("[controller]\nkind = \"mpc\"\nhorizon = 50.0\n", "controller.horizon: 50 is not accepted"),
            ("[controller]\nkind = \"mpc\"\nq_x = -1.0\n", "controller.q_x: -1 is not accepted"),
            ("[controller]\nkind = \"mpc\"\nperiod = 0.0\n", "controller.period: 0 is not accepted"),
            ("[controller]\nkind = \"kanayama\"\nq_x = 1.0\n", "controller.q_x: unknown key"),
        ],
    );
}

/// Each `(text, message)`: `validate` refuses the file with exit code 2 and the message.
fn refused(f: &std::path::Path, cases: &[(&str, &str)]) {
    for (bad, message) in cases {
        std::fs::write(f, bad).unwrap();
        let o = run(&["validate", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(message), "{bad:?}: {}", stderr(&o));
    }
}

#[test]
fn a_job_whose_total_work_is_unbounded_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    // Each size is accepted alone: an MPC solving every 0.1 ms step for 10,000 s (1e8 solves).
    let mpc = paper().replace(
        "kind = \"sliding_mode\"\ng1 = 13.1741\ng2 = 32.7398\n",
        "kind = \"mpc\"\nperiod = 0.0001\n",
    );
    let mpc =
        mpc.replace("dt = 0.001\nhorizon = 10.0", "dt = 0.0001\nhorizon = 10000.0\ntrace_decimation = 10000");
    let mpc = &mpc[..mpc.find("[tune]").unwrap()];
    let long = dir.path().join("mpc.toml");
    std::fs::write(&long, mpc).unwrap();
    let o = run(&["simulate", long.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("this run would simulate about 4.01e10 integration steps (1.000e0 run of"),
        "{}",
        stderr(&o)
    );
    assert!(stderr(&o).contains("above --max-work 3.00e10"), "{}", stderr(&o));
    // A campaign of 900,000 runs of 100 s, a tune and a landscape are estimated the same way.
    let sweep = std::fs::read_to_string(root().join("scenarios/sweep-paper-circle.toml")).unwrap();
    let big = dir.path().join("sweep.toml");
    std::fs::write(
        &big,
        sweep.replace("cases = 2000", "cases = 150000") + "\n[simulation]\nhorizon = 100.0\n",
    )
    .unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, paper()).unwrap();
    let (p, big) = (p.to_str().unwrap(), big.to_str().unwrap());
    for (args, what) in [
        (
            vec!["sweep", big],
            "this campaign would simulate about 9.00e10 integration steps (1.500e5 cases of 6.000e5",
        ),
        (
            vec!["--max-work", "1e6", "tune", p],
            "this tune would simulate about 8.22e7 integration steps (8.220e3 evaluations of 1.000e4",
        ),
        (vec!["--max-work", "1e6", "landscape", p, "--grid", "10x10"], "this landscape would simulate"),
        (vec!["--max-work", "1e6", "compare", p], "this comparison would simulate about"),
        (vec!["--max-work=-1", "simulate", p], "expected a finite number of steps > 0"),
        (vec!["--max-work", "inf", "simulate", p], "expected a finite number of steps > 0"),
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(what), "{args:?}: {}", stderr(&o));
    }
    assert!(!dir.path().join("landscape").exists());
    // Raised, the bound lets the same job start.
    assert!(run(&["--max-work", "1e6", "simulate", p]).status.success());
}

#[test]
fn a_key_as_long_as_the_file_is_named_by_its_start() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("long-key.toml");
    std::fs::write(&p, format!("[robot]\n{} = 1.0\n", "k".repeat(1_000_000))).unwrap();
    let o = run(&["validate", p.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.len() < 1_000, "{} bytes of message", err.len());
    assert!(err.contains("robot.kkkk") && err.contains("...") && err.contains("unknown key"), "{err}");
}
