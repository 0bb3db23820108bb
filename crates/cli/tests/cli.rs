//! End-to-end tests of the `waylay` binary (issue 5): every subcommand on the shipped scenarios,
//! outputs parsed and checked, bad input rejected with exit code 2 and its line and key,
//! mutated scenario files never panic, and an interrupted tune resumes exactly.

use proptest::prelude::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn waylay() -> Command {
    Command::new(env!("CARGO_BIN_EXE_waylay"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scenario(name: &str) -> PathBuf {
    root().join("scenarios").join(name)
}

fn run(args: &[&str]) -> Output {
    waylay().args(args).output().expect("the binary runs")
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(out.status.success(), "waylay {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn shipped() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with("sweep-"))
        .collect();
    v.sort();
    v
}

#[test]
fn simulate_every_shipped_scenario_as_json() {
    let files = shipped();
    assert!(files.len() >= 7, "the paper's circle and at least six more");
    for f in files {
        let s: Value = serde_json::from_str(&ok(&["simulate", f.to_str().unwrap(), "--json"])).unwrap();
        for key in ["itse_tracking", "itse_control", "tv_v", "peak_wheel_speed_radps", "peak_accel_mps2"] {
            assert!(s[key].as_f64().is_some_and(f64::is_finite), "{}: {key} = {}", f.display(), s[key]);
        }
        // A plant with torques reports them as numbers; a servo as null, never as a 0 it did not measure.
        let servo = s["plant"] == "servo";
        for key in ["torque_energy", "mechanical_energy_j", "peak_torque_nm"] {
            let finite = s[key].as_f64().is_some_and(f64::is_finite);
            assert!(if servo { s[key].is_null() } else { finite }, "{}: {key} = {}", f.display(), s[key]);
        }
        assert!(s["steps"].as_u64().unwrap() >= 10_000, "{}", f.display());
        assert!(["sliding_mode", "backstepping", "kanayama"].contains(&s["controller"].as_str().unwrap()));
    }
}

#[test]
fn simulate_writes_trace_summary_and_figures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let file = scenario("paper-circle.toml");
    ok(&["simulate", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let json: Value = serde_json::from_str(&ok(&["simulate", file.to_str().unwrap(), "--json"])).unwrap();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json, summary, "--json and summary.json agree");
    let csv = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 27);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| if c.is_empty() { f64::NAN } else { c.parse().unwrap() }).collect())
        .collect();
    assert_eq!(rows.len(), 1001, "every 10th of 10,001 samples");
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let last = rows.last().unwrap();
    assert_eq!(last[col("t")], 10.0);
    // The trace's last tracking error is the summary's final error.
    let fe = summary["final_error_tracking"].as_array().unwrap();
    assert_eq!(last[col("xe_tracking")], fe[0].as_f64().unwrap());
    for f in ["xy.svg", "errors.svg", "controls.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("<polyline"), "{f} is a drawn SVG");
    }
    // `plot` redraws the figures from the trace.
    let again = dir.path().join("replot");
    ok(&["plot", out.join("trace.csv").to_str().unwrap(), "--out", again.to_str().unwrap()]);
    assert!(std::fs::read_to_string(again.join("errors.svg")).unwrap().contains("<polyline"));
    // No temporary files are left behind.
    let names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    assert!(names.iter().all(|n| !n.starts_with(".tmp")), "{names:?}");
}

#[test]
fn png_figures_on_request() {
    let dir = tempfile::tempdir().unwrap();
    ok(&[
        "--png",
        "simulate",
        scenario("paper-circle.toml").to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    for f in ["xy.png", "errors.png", "controls.png"] {
        let bytes = std::fs::read(dir.path().join(f)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f} is a PNG");
        assert!(bytes.len() > 10_000, "{f} has content");
    }
    assert!(!dir.path().join("xy.svg").exists());
}

fn small_tune_file(dir: &Path, iterations: usize) -> PathBuf {
    tune_file(dir, iterations, 3.0)
}

fn tune_file(dir: &Path, iterations: usize, horizon: f64) -> PathBuf {
    let text = std::fs::read_to_string(scenario("paper-circle.toml")).unwrap();
    let text = text.replace("horizon = 10.0", &format!("horizon = {horizon:?}"));
    let file = dir.join("small.toml");
    std::fs::write(&file, format!("{text}\n[tune.swarm]\nmax_iterations = {iterations}\nswarm_size = 8\n"))
        .unwrap();
    file
}

#[test]
fn tune_writes_a_result_a_plot_and_a_scenario_ready_for_simulate() {
    let dir = tempfile::tempdir().unwrap();
    let file = small_tune_file(dir.path(), 4);
    let out = dir.path().join("tuned");
    let printed = ok(&["tune", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(printed.contains("g1 = ") && printed.contains("best cost"), "{printed}");
    let r: Value = serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(r["iterations"], 4);
    assert_eq!(r["stop_reason"], "max_iterations");
    assert_eq!(r["best_history"].as_array().unwrap().len(), 5);
    assert_eq!(r["evaluations"], 8 * 5);
    // The four iterations' evaluations ran under their member's best; the initial swarm's did not.
    let stopped = r["evaluations_stopped_early"].as_u64().unwrap();
    assert!(stopped > 0 && stopped <= 8 * 4, "{stopped}");
    let skipped = r["simulated_time_skipped"].as_f64().unwrap();
    assert!(skipped > 0.0 && skipped < 1.0, "{skipped}");
    assert!(printed.contains(&format!("stopped early: {stopped} evaluations")), "{printed}");
    assert!(std::fs::read_to_string(out.join("convergence.svg")).unwrap().contains("<polyline"));
    // The tuned scenario simulates to the tuned cost.
    let s: Value =
        serde_json::from_str(&ok(&["simulate", out.join("tuned.toml").to_str().unwrap(), "--json"])).unwrap();
    let best = r["best_cost"].as_f64().unwrap();
    assert!((s["itse_control"].as_f64().unwrap() - best).abs() <= 1e-12 * best.max(1.0));
    let g1 = r["params"][0]["value"].as_f64().unwrap();
    assert_eq!(s["gains"]["g1"].as_f64().unwrap(), g1);
}

#[test]
fn tune_results_do_not_depend_on_threads_or_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = small_tune_file(dir.path(), 3);
    let get = |threads: &str| {
        let v: Value =
            serde_json::from_str(&ok(&["--threads", threads, "tune", file.to_str().unwrap(), "--json"]))
                .unwrap();
        (v["best_cost"].clone(), v["params"].clone(), v["best_history"].clone())
    };
    let one = get("1");
    assert_eq!(one, get("2"));
    assert_eq!(one, get("2"));
}

#[cfg(unix)]
#[test]
fn interrupted_tune_saves_its_state_and_resumes_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let file = tune_file(dir.path(), 40, 10.0);
    let whole: Value = serde_json::from_str(&ok(&["tune", file.to_str().unwrap(), "--json"])).unwrap();
    let ck = dir.path().join("ck.json");
    let child = waylay()
        .args(["tune", file.to_str().unwrap(), "--json", "--checkpoint", ck.to_str().unwrap()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while !ck.exists() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    let out = child.wait_with_output().unwrap();
    // 40 iterations of 8 ten-second runs take far longer than the signal needs to arrive.
    assert_eq!(
        out.status.code(),
        Some(1),
        "the tune was not interrupted: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&ck).unwrap()).unwrap();
    assert!(saved["swarm"]["iteration"].as_u64().unwrap() < 40);
    let resumed: Value = serde_json::from_str(&ok(&[
        "tune",
        file.to_str().unwrap(),
        "--json",
        "--resume",
        ck.to_str().unwrap(),
    ]))
    .unwrap();
    for key in [
        "best_cost",
        "params",
        "best_history",
        "mean_history",
        "iterations",
        "evaluations",
        "stop_reason",
        "runs",
        "failed_runs",
        "evaluations_stopped_early",
        "runs_stopped_early",
        "simulated_time_skipped",
    ] {
        assert_eq!(whole[key], resumed[key], "{key}");
    }
}

#[test]
fn compare_covers_every_strategy_and_controller() {
    let dir = tempfile::tempdir().unwrap();
    let file = scenario("paper-circle.toml");
    let v: Value = serde_json::from_str(&ok(&["compare", file.to_str().unwrap(), "--json"])).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 20, "the five headings with the four controllers");
    for h in ["reference", "line_of_sight", "intercept", "pure_pursuit", "proportional_navigation"] {
        assert_eq!(runs.iter().filter(|r| r["strategy"] == h).count(), 4, "{h}");
    }
    let reductions = v["reductions"].as_array().unwrap();
    assert_eq!(
        reductions.len(),
        8,
        "theta_TVR against theta_r and theta_TR with each of the four controllers"
    );
    // The reductions are the ones of the convergence times in the rows.
    let conv = |c: &str, s: &str| {
        runs.iter().find(|r| r["controller"] == c && r["strategy"] == s).unwrap()["convergence_tracking_s"]
            .as_f64()
    };
    let r = &reductions[0];
    assert_eq!((r["controller"].as_str(), r["versus"].as_str()), (Some("sliding_mode"), Some("theta_r")));
    let (ours, theirs) =
        (conv("sliding_mode", "intercept").unwrap(), conv("sliding_mode", "reference").unwrap());
    assert!((r["tracking_pct"].as_f64().unwrap() - 100.0 * (theirs - ours) / theirs).abs() < 1e-9);
    let table = ok(&["compare", file.to_str().unwrap(), "--out", dir.path().to_str().unwrap()]);
    assert!(table.contains("time reduction of theta_TVR"));
    assert!(std::fs::read_to_string(dir.path().join("backstepping-xy.svg")).unwrap().contains("theta_TVR"));
}

#[test]
fn validate_fills_in_defaults_and_example_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let filled = ok(&["validate", scenario("lemniscate.toml").to_str().unwrap()]);
    assert!(filled.contains("half_track = 0.15") && filled.contains("lemniscate of Bernoulli"), "{filled}");
    assert!(filled.contains("name = \"a\"") || filled.contains("[[tune.params]]"), "{filled}");
    let f = dir.path().join("filled.toml");
    std::fs::write(&f, &filled).unwrap();
    // Filling is idempotent; the first validation's header is a comment the second keeps.
    assert_eq!(
        ok(&["validate", f.to_str().unwrap()]).lines().skip(2).collect::<Vec<_>>(),
        filled.lines().skip(1).collect::<Vec<_>>()
    );
    let e = dir.path().join("example.toml");
    std::fs::write(&e, ok(&["example"])).unwrap();
    ok(&["validate", e.to_str().unwrap()]);
    ok(&["simulate", e.to_str().unwrap()]);
}

/// Each bad input: the text to append or substitute, the key the message must name, the line.
#[test]
fn bad_input_exits_2_naming_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &str); 10] = [
        ("[robot]\nmass = -4.5\n", "robot.mass", ":2:"),
        ("[simulation]\ndt = 0.0\n", "simulation.dt", ":2:"),
        ("[simulation]\ndt = 20.0\nhorizon = 10.0\n", "simulation.dt", ":2:"),
        ("[simulation]\ndt = 1e-9\nhorizon = 1e4\n", "simulation.horizon", ":3:"),
        ("[tune]\nparams = [{ name = \"g1\", min = 5.0, max = 1.0 }]\n", "tune.params[0]", ":2:"),
        ("[reference]\nkind = \"spiral\"\n", "reference.kind: \"spiral\" is not accepted", ":2:8:"),
        ("[robot]\nmas = 4.5\n", "robot.mas: unknown key \"mas\" in [robot]", ":2:"),
        ("[heading]\nstrategy = \"line_of_sight\"\nrate = \"heading\"\n", "heading.rate", ":3:"),
        ("[tune]\nparams = [{ name = \"k1\", min = 0.1, max = 1.0 }]\n", "tune.params[0]", ":2:"),
        ("[controller]\nkind = \"sliding_mode\"\nphi = -0.5\n", "controller.phi", ":3:"),
    ];
    for (i, (text, key, line)) in cases.iter().enumerate() {
        let f = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&f, text).unwrap();
        for cmd in ["validate", "simulate", "tune"] {
            let out = run(&[cmd, f.to_str().unwrap()]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} on {text:?}: {err}");
            assert!(
                err.contains(key) && err.contains(&format!("bad{i}.toml{line}")),
                "{cmd} on {text:?}: {err}"
            );
        }
    }
    let missing = run(&["simulate", "no-such-file.toml"]);
    assert_eq!(missing.status.code(), Some(2));
    let usage = run(&["simulate"]);
    assert_eq!(usage.status.code(), Some(2));
}

#[test]
fn a_run_that_fails_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("diverge.toml");
    // A plant a million times lighter than the model the torques are computed for.
    std::fs::write(&f, "[plant]\nmass_scale = 1e-6\n").unwrap();
    let out = run(&["simulate", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("non-finite at t ="));
}

#[test]
fn sweep_writes_every_run_and_a_summary_that_aggregates_them() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("sweep.toml");
    std::fs::write(
        &f,
        "[simulation]\nhorizon = 2.0\n[sweep]\ncases = 6\nseed = 3\ncontrollers = [\"backstepping\"]\n\
         start_x = [2.0, 8.0]\nstart_y = [-3.0, 3.0]\nmass_scale = [0.9, 1.1]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let v: Value =
        serde_json::from_str(&ok(&["sweep", f.to_str().unwrap(), "--json", "--out", out.to_str().unwrap()]))
            .unwrap();
    assert_eq!((v["cases"].as_u64(), v["runs"].as_u64()), (Some(6), Some(18)));
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 18);
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    // The worst ITSE of the interception heading, by hand from the CSV.
    let worst = rows
        .iter()
        .filter(|r| r[col("strategy")] == "intercept")
        .map(|r| r[col("itse_tracking")].parse::<f64>().unwrap())
        .fold(f64::MIN, f64::max);
    let group = v["groups"].as_array().unwrap().iter().find(|g| g["strategy"] == "intercept").unwrap();
    assert_eq!(group["itse_tracking"]["worst"].as_f64().unwrap(), worst);
    for fig in ["convergence-box.svg", "itse-box.svg", "map-backstepping-intercept.svg"] {
        assert!(std::fs::read_to_string(out.join(fig)).unwrap().starts_with("<svg"), "{fig}");
    }
    // Same campaign, one thread: the same summary.
    let one: Value =
        serde_json::from_str(&ok(&["--threads", "1", "sweep", f.to_str().unwrap(), "--json"])).unwrap();
    assert_eq!(one, v);
    // A bad range names its line and key.
    std::fs::write(&f, "[sweep]\ncases = 6\nmass_scale = [1.2, 0.9]\n").unwrap();
    let bad = run(&["sweep", f.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("sweep.toml:3:") && err.contains("sweep.mass_scale"), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    #[test]
    fn mutated_scenarios_never_panic(
        line in 0usize..40, op in 0u8..5, value in prop_oneof![
            Just("-1".to_string()), Just("0".to_string()), Just("nan".to_string()), Just("inf".to_string()),
            Just("1e308".to_string()), Just("\"x\"".to_string()), Just("[1, 2]".to_string()), Just("{".to_string()),
            Just("[[tune.params]]".to_string()), (-1e6f64..1e6).prop_map(|v| format!("{v}")),
        ],
    ) {
        let text = std::fs::read_to_string(scenario("paper-circle.toml")).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let i = line % lines.len();
        match op {
            0 => if let Some((k, _)) = lines[i].clone().split_once('=') { lines[i] = format!("{k}= {value}"); },
            1 => { lines.remove(i); }
            2 => { let l = lines[i].clone(); lines.insert(i, l); }
            3 => lines.insert(i, format!("zzz = {value}")),
            _ => lines[i] = value.clone(),
        }
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("m.toml");
        std::fs::write(&f, lines.join("\n")).unwrap();
        let out = run(&["validate", f.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        prop_assert!(!err.contains("panicked"), "{err}");
        prop_assert!(matches!(out.status.code(), Some(0) | Some(2)), "exit {:?}: {err}", out.status.code());
    }
}

#[test]
fn compare_runs_the_pairs_it_is_given_and_tells_each_tuned_one() {
    let paper = scenario("paper-circle.toml");
    let p = paper.to_str().unwrap();
    let args = [
        "compare",
        p,
        "--json",
        "--controllers",
        "kanayama,backstepping",
        "--headings",
        "intercept,reference",
    ];
    let v: Value = serde_json::from_str(&ok(&args)).unwrap();
    let pairs: Vec<(String, String)> = v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| (r["controller"].as_str().unwrap().into(), r["strategy"].as_str().unwrap().into()))
        .collect();
    assert_eq!(pairs.len(), 4, "{pairs:?}");
    assert!(pairs.iter().all(|(c, _)| c == "kanayama" || c == "backstepping"), "{pairs:?}");
    assert_eq!(v["reductions"].as_array().unwrap().len(), 2, "theta_TVR against theta_r, per controller");

    let bad = run(&["compare", p, "--controllers", "pid"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("\"pid\" is not accepted: expected sliding_mode, backstepping, kanayama, mpc"),
        "{err}"
    );

    // Tuning, each pair is told with the time left (the file's swarm, kept small here).
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(&paper).unwrap().replace("horizon = 10.0", "horizon = 2.0")
        + "\n[tune.swarm]\nswarm_size = 4\nmax_iterations = 2\n";
    let small = dir.path().join("small.toml");
    std::fs::write(&small, text).unwrap();
    let o = run(&[
        "compare",
        small.to_str().unwrap(),
        "--tune",
        "--controllers",
        "sliding_mode",
        "--headings",
        "reference,intercept",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("compare: 1/2 sliding_mode with reference tuned;") && err.contains("s left"),
        "{err}"
    );
    assert!(err.contains("compare: 2/2 sliding_mode with intercept tuned;"), "{err}");
}
