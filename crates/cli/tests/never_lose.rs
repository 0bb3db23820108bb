//! Nothing of the user's is lost: `--out` replaces only a folder that holds exactly what waylay
//! wrote there, `--checkpoint` only a checkpoint waylay wrote, and neither follows a link nor
//! writes into a device, a FIFO or the scenario. Each case is refused before any work (or, for
//! a file put at the checkpoint while a tune runs, at its next checkpoint), with exit code 2,
//! and leaves what was there as it was.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn waylay(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A scratch folder with the paper's scenario, shortened to 2 s so that each run is quick.
fn scratch() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/paper-circle.toml")).unwrap();
    let text = text.replace("horizon = 10.0", "horizon = 2.0")
        + "\n[tune.swarm]\nswarm_size = 4\nmax_iterations = 2\n";
    let p = dir.path().join("s.toml");
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

fn refused(o: &Output, names: &str) {
    assert_eq!(o.status.code(), Some(2), "{}", stderr(o));
    assert!(stderr(o).contains(names), "expected {names:?} in: {}", stderr(o));
}

/// Every name in `dir`, sorted (what a command left beside its output).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_users_file_added_to_an_earlier_output_keeps_the_folder() {
    let (dir, s) = scratch();
    let out = dir.path().join("ver");
    let args = ["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()];
    assert!(waylay(&args).status.success());
    assert!(waylay(&args).status.success(), "an untouched earlier output is replaced");
    std::fs::write(out.join("notes.txt"), "n\n").unwrap();
    refused(&waylay(&args), "holds notes.txt, which waylay did not write");
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "n\n");
    // A file waylay wrote and the user changed is the user's too.
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    std::fs::write(out.join("trace.csv"), "my edits\n").unwrap();
    refused(&waylay(&args), "trace.csv was changed after waylay wrote it");
    assert_eq!(std::fs::read_to_string(out.join("trace.csv")).unwrap(), "my edits\n");
    assert_eq!(names(dir.path()), ["s.toml", "ver"], "no temporary folder or lock is left");
}

#[test]
fn a_hand_written_marker_is_not_trusted() {
    let (dir, s) = scratch();
    let out = dir.path().join("mine");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("important.txt"), "keep").unwrap();
    std::fs::write(out.join(".waylay-output"), "written by waylay\n").unwrap();
    for cmd in ["simulate", "tune", "compare", "landscape"] {
        let o = waylay(&[cmd, s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        refused(&o, "its .waylay-output was not written by waylay");
    }
    assert_eq!(std::fs::read_to_string(out.join("important.txt")).unwrap(), "keep");
}

#[test]
fn out_is_never_followed_through_a_link() {
    let (dir, s) = scratch();
    let real = dir.path().join("real");
    std::fs::create_dir(&real).unwrap();
    std::fs::write(real.join("keep.txt"), "k").unwrap();
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    for out in [&link, &dangling] {
        let o = waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        refused(&o, "is a symbolic link");
        assert!(o.stdout.is_empty(), "refused before the run: {}", String::from_utf8_lossy(&o.stdout));
        assert!(std::fs::symlink_metadata(out).unwrap().file_type().is_symlink());
    }
    assert_eq!(names(&real), ["keep.txt"]);
    assert_eq!(names(dir.path()), ["dangling", "link", "real", "s.toml"]);
}

#[test]
fn a_link_planted_as_the_lock_is_not_followed() {
    let (dir, s) = scratch();
    let victim = dir.path().join("victim.txt");
    std::fs::write(&victim, "precious").unwrap();
    std::os::unix::fs::symlink(&victim, dir.path().join(".run.waylay-lock")).unwrap();
    let out = dir.path().join("run");
    let o = waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    refused(&o, "cannot write the lock");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
}

#[test]
fn checkpoints_replace_only_checkpoints() {
    let (dir, s) = scratch();
    let s_arg = s.to_str().unwrap();
    let notes = dir.path().join("notes.json");
    std::fs::write(&notes, "{\"mine\": true}").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&notes, &link).unwrap();
    let cases: [(&Path, &str); 5] = [
        (&s, "is the scenario itself"),
        (&notes, "was not written by waylay"),
        (&link, "is a symbolic link"),
        (Path::new("/dev/null"), "is not a regular file"),
        (dir.path(), "is a folder"),
    ];
    for (p, message) in cases {
        let o = waylay(&["tune", s_arg, "--quiet", "--checkpoint", p.to_str().unwrap()]);
        refused(&o, message);
    }
    assert_eq!(std::fs::read_to_string(&notes).unwrap(), "{\"mine\": true}");
    assert!(std::fs::read_to_string(&s).unwrap().contains("[robot]"), "the scenario is intact");
    // A checkpoint waylay wrote is replaced by the next run's.
    let ck = dir.path().join("ck.json");
    for _ in 0..2 {
        let o = waylay(&["tune", s_arg, "--quiet", "--checkpoint", ck.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
}

/// A file the user puts where `--checkpoint` points while the tune runs is theirs: the next
/// checkpoint does not replace it, and the tune stops saying why.
#[test]
fn a_file_put_at_the_checkpoint_during_a_tune_is_kept() {
    let (dir, s) = scratch();
    // Iterations of 4 twenty-second runs, long beside the instant of a checkpoint's rename.
    let long = std::fs::read_to_string(&s).unwrap().replace("max_iterations = 2", "max_iterations = 100000")
        + "max_stall_iterations = 100000\n";
    let long = long.replace("horizon = 2.0", "horizon = 20.0");
    std::fs::write(&s, long).unwrap();
    let ck = dir.path().join("ck.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(["tune", s.to_str().unwrap(), "--quiet", "--checkpoint", ck.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while !ck.exists() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // In one rename, as an editor saves: the path never names nothing.
    let mine = dir.path().join("mine.json");
    std::fs::write(&mine, "{\"mine\": true}").unwrap();
    std::fs::rename(&mine, &ck).unwrap();
    // Its next iteration ends it; one that ran on would replace the file at each.
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill();
    let o = child.wait_with_output().unwrap();
    refused(&o, "--checkpoint");
    assert!(stderr(&o).contains("was not written by waylay"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&ck).unwrap(), "{\"mine\": true}");
}

/// Two tunes with one `--checkpoint` would each replace the other's state at every iteration:
/// the one that starts second is refused before any work, the first runs on, and the lock goes
/// with it.
#[test]
fn a_second_tune_writing_the_same_checkpoint_is_refused() {
    let (dir, s) = scratch();
    let long = std::fs::read_to_string(&s).unwrap().replace("max_iterations = 2", "max_iterations = 100000")
        + "max_stall_iterations = 100000\n";
    std::fs::write(&s, long.replace("horizon = 2.0", "horizon = 20.0")).unwrap();
    let ck = dir.path().join("ck.json");
    let tune = |ck: &Path| {
        Command::new(env!("CARGO_BIN_EXE_waylay"))
            .args(["tune", s.to_str().unwrap(), "--quiet", "--checkpoint", ck.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let mut first = tune(&ck);
    let start = std::time::Instant::now();
    while !ck.exists() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // Refused at once; one that ran would run as long as the first, and is stopped here.
    let mut second = tune(&ck);
    let start = std::time::Instant::now();
    while second.try_wait().unwrap().is_none() && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = second.kill();
    let second = second.wait_with_output().unwrap();
    refused(&second, &format!("--checkpoint {}: another waylay run is writing it", ck.display()));
    assert!(stderr(&second).contains("choose another --checkpoint"), "{}", stderr(&second));
    assert!(first.try_wait().unwrap().is_none(), "the first tune runs on");
    let _ = Command::new("kill").args(["-INT", &first.id().to_string()]).status();
    let o = first.wait_with_output().unwrap();
    assert!(stderr(&o).contains(&format!("state saved to {}", ck.display())), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["ck.json", "s.toml"], "the lock went with the first tune");
}

/// The empty lock a killed tune leaves is not held (the system released it with the process):
/// the next tune takes it, and it goes when that tune ends.
#[test]
fn the_lock_a_killed_tune_left_is_taken_by_the_next() {
    let (dir, s) = scratch();
    std::fs::File::create(dir.path().join(".ck.json.waylay-lock")).unwrap();
    let ck = dir.path().join("ck.json");
    let o = waylay(&["tune", s.to_str().unwrap(), "--quiet", "--checkpoint", ck.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["ck.json", "s.toml"]);
}

#[test]
fn a_fifo_is_neither_read_as_a_scenario_nor_written_as_a_checkpoint() {
    let (dir, s) = scratch();
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let child = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(["validate", fifo.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = child.wait_with_output().unwrap();
    refused(&o, "not a regular file");
    let o = waylay(&["tune", s.to_str().unwrap(), "--checkpoint", fifo.to_str().unwrap()]);
    refused(&o, "is not a regular file");
    let o = waylay(&["tune", s.to_str().unwrap(), "--resume", fifo.to_str().unwrap()]);
    refused(&o, "not a regular file");
}

#[test]
fn ctrl_c_without_a_checkpoint_saves_beside_any_file_of_that_name() {
    let (dir, s) = scratch();
    // 200 s runs and 2,000 iterations: minutes of work, interrupted after the initial swarm.
    let text = std::fs::read_to_string(&s)
        .unwrap()
        .replace("horizon = 2.0", "horizon = 200.0\ntrace_decimation = 100");
    let text = text.replace("max_iterations = 2", "max_iterations = 2000\nmax_stall_iterations = 2000");
    let long = dir.path().join("long.toml");
    std::fs::write(&long, text).unwrap();
    let victim = dir.path().join("victim-checkpoint.json");
    std::fs::write(&victim, "mine").unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(["tune", long.to_str().unwrap(), "--quiet", "--out"])
        .arg(dir.path().join("victim"))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_secs(3));
    let _ = Command::new("kill").args(["-INT", &child.id().to_string()]).status();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "mine");
    assert!(
        stderr(&o).contains("state saved to") && stderr(&o).contains("victim-checkpoint-2.json"),
        "{}",
        stderr(&o)
    );
    let saved = std::fs::read_to_string(dir.path().join("victim-checkpoint-2.json")).unwrap();
    assert!(saved.starts_with("{\"format\""), "{saved}");
}

#[test]
fn plot_beside_its_trace_replaces_only_waylays_figures() {
    let (dir, s) = scratch();
    let out = dir.path().join("run");
    assert!(waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.success());
    let trace = out.join("trace.csv");
    let o = waylay(&["plot", trace.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The folder is still waylay's whole: a rerun may replace it.
    assert!(waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.success());
    // Beside a trace the user copied among files of their own, an xy.svg of theirs stays.
    let mine = dir.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::copy(&trace, mine.join("trace.csv")).unwrap();
    std::fs::write(mine.join("xy.svg"), "my figure").unwrap();
    refused(&waylay(&["plot", mine.join("trace.csv").to_str().unwrap()]), "xy.svg exists");
    assert_eq!(std::fs::read_to_string(mine.join("xy.svg")).unwrap(), "my figure");
    std::fs::remove_file(mine.join("xy.svg")).unwrap();
    assert!(waylay(&["plot", mine.join("trace.csv").to_str().unwrap()]).status.success());
    assert!(mine.join("xy.svg").exists());
}

#[test]
fn a_signal_during_a_sweep_or_a_landscape_leaves_nothing_behind() {
    let (dir, s) = scratch();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = std::fs::read_to_string(root.join("scenarios/sweep-paper-circle.toml")).unwrap();
    let sweep = dir.path().join("sweep.toml");
    std::fs::write(&sweep, text.replace("horizon = 10.0", "horizon = 100.0")).unwrap();
    let runs: [(&str, Vec<String>); 2] = [
        ("-INT", vec!["sweep".into(), sweep.display().to_string(), "--quiet".into(), "--out".into()]),
        (
            "-TERM",
            vec![
                "landscape".into(),
                s.display().to_string(),
                "--grid".into(),
                "400x400".into(),
                "--quiet".into(),
                "--out".into(),
            ],
        ),
    ];
    for (signal, args) in runs {
        let out = dir.path().join("out");
        let child = Command::new(env!("CARGO_BIN_EXE_waylay"))
            .args(&args)
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(1500));
        let _ = Command::new("kill").args([signal, &child.id().to_string()]).status();
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{signal} {args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("interrupted; nothing was written"), "{}", stderr(&o));
        assert_eq!(names(dir.path()), ["s.toml", "sweep.toml"], "{signal}: nothing is left beside");
    }
}

/// A folder `name` in `dir` holding half a trace, and the mark of a folder waylay is building
/// or removing if `marked`: what a killed run leaves beside its output.
fn leftover(dir: &Path, name: &str, marked: bool) -> PathBuf {
    let d = dir.join(name);
    std::fs::create_dir(&d).unwrap();
    std::fs::write(d.join("trace.csv"), "half\n").unwrap();
    if marked {
        std::fs::write(d.join(".waylay-staging"), "").unwrap();
    }
    d
}

#[test]
fn a_run_clears_only_its_own_outputs_leftovers() {
    let (dir, s) = scratch();
    // `run-2` is being built by another run, which holds its lock; its folder's name starts
    // with `run`'s prefix.
    let lock = std::fs::File::create(dir.path().join(".run-2.waylay-lock")).unwrap();
    lock.lock().unwrap();
    leftover(dir.path(), ".waylay-partial-run-2-abcdef", true);
    // What a killed run for `run` left, and the results a failed swap kept (unmarked).
    leftover(dir.path(), ".waylay-partial-run-Zz09ab", true);
    leftover(dir.path(), ".waylay-partial-run-keptit", false);
    let out = dir.path().join("run");
    let o = waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let expected =
        [".run-2.waylay-lock", ".waylay-partial-run-2-abcdef", ".waylay-partial-run-keptit", "run", "s.toml"];
    assert_eq!(names(dir.path()), expected);
    assert!(!out.join(".waylay-staging").exists(), "the output is unmarked once in place");
}

#[test]
fn an_output_killed_before_it_was_unmarked_is_still_waylays() {
    let (dir, s) = scratch();
    let out = dir.path().join("run");
    let args = ["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()];
    assert!(waylay(&args).status.success());
    // Killed after the swap, before the mark went: the manifest lists the mark.
    std::fs::write(out.join(".waylay-staging"), "").unwrap();
    // Killed while removing the output it replaced: that one sits in a marked folder.
    leftover(dir.path(), ".waylay-partial-run-old123", true);
    let o = waylay(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(names(dir.path()), ["run", "s.toml"]);
    assert!(!out.join(".waylay-staging").exists());
}

/// Whether a folder beside `out` that a run for it builds, and that was not there `before`,
/// holds every file of `all`.
fn built_beside(out: &Path, before: &[String], all: &[String]) -> bool {
    let prefix = format!(".waylay-partial-{}-", out.file_name().unwrap().to_string_lossy());
    let parent = out.parent().unwrap();
    names(parent).iter().filter(|n| n.starts_with(&prefix) && !before.contains(n)).any(|n| {
        let inside = names(&parent.join(n));
        all.iter().all(|f| inside.contains(f))
    })
}

/// `simulate` of the scenario `s` over `horizon` seconds into `out`, a row every 10 steps.
fn simulate_long(s: &Path, horizon: u32, out: &Path) -> Vec<String> {
    let set = [
        "--set".into(),
        format!("simulation.horizon={horizon}"),
        "--set".into(),
        "simulation.trace_decimation=10".into(),
    ];
    let (s, out) = (s.display().to_string(), out.display().to_string());
    ["simulate".into(), s].into_iter().chain(set).chain(["--out".into(), out]).collect()
}

/// Runs waylay with `args` and kills it `wait` after it starts or, if `ready` is given, after
/// `ready()` first holds (or it has ended).
fn killed(args: &[&str], ready: Option<&dyn Fn() -> bool>, wait: std::time::Duration) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    while ready.is_some_and(|r| !r()) && child.try_wait().unwrap().is_none() {
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    std::thread::sleep(wait);
    let _ = child.kill();
    let _ = child.wait();
}

#[test]
#[ignore = "slow tier: twenty runs of a 19 MB output, each killed at another moment (35 s here)"]
fn a_run_killed_at_any_moment_leaves_its_output_whole() {
    let (dir, s) = scratch();
    let out = dir.path().join("run");
    let owned = simulate_long(&s, 300, &out);
    let args: Vec<&str> = owned.iter().map(String::as_str).collect();
    let started = std::time::Instant::now();
    assert!(waylay(&args).status.success());
    let whole = started.elapsed();
    let contents = |d: &Path| -> Vec<(String, Vec<u8>)> {
        let kept = names(d).into_iter().filter(|n| n != ".waylay-staging");
        kept.map(|n| (n.clone(), std::fs::read(d.join(&n)).unwrap())).collect()
    };
    let first = contents(&out);
    let files: Vec<String> = first.iter().map(|(n, _)| n.clone()).filter(|n| n != ".waylay-output").collect();
    // Killed at moments spread over a run, and just after its files are all written, while
    // the manifest hashes them and the folders are swapped and removed.
    let spread = (1..=10u32).map(|k| (false, whole.mul_f64(f64::from(k) / 10.0)));
    let at_the_end = (0..10u64).map(|k| (true, std::time::Duration::from_millis(10 * k)));
    for (after_files, wait) in spread.chain(at_the_end) {
        let before = names(dir.path());
        let ready = || built_beside(&out, &before, &files);
        killed(&args, after_files.then_some(&ready as &dyn Fn() -> bool), wait);
        assert!(contents(&out) == first, "killed {wait:?} after start or its files: the output is not whole");
    }
    assert!(waylay(&args).status.success());
    assert_eq!(names(dir.path()), ["run", "s.toml"], "what the killed runs left went with the next");
}

#[test]
#[ignore = "slow tier: twenty plots into a 6 MB output, each killed at another moment (55 s here)"]
fn a_plot_killed_at_any_moment_leaves_its_folder_waylays() {
    let (dir, s) = scratch();
    let out = dir.path().join("run");
    let owned = simulate_long(&s, 100, &out);
    let args: Vec<&str> = owned.iter().map(String::as_str).collect();
    assert!(waylay(&args).status.success());
    let trace = out.join("trace.csv");
    let plot = ["plot", trace.to_str().unwrap()];
    let started = std::time::Instant::now();
    assert!(waylay(&plot).status.success());
    let whole = started.elapsed();
    assert!(waylay(&args).status.success(), "simulate replaces a folder plot added to");
    let figures: Vec<String> = ["xy.svg", "errors.svg", "controls.svg"].map(String::from).to_vec();
    // Killed at moments spread over a plot, and just after its figures are all drawn beside,
    // while the manifest widens, the figures move in and the manifest is written again.
    let spread = (1..=10u32).map(|k| (false, whole.mul_f64(f64::from(k) / 10.0)));
    let at_the_end = (0..10u64).map(|k| (true, std::time::Duration::from_millis(5 * k)));
    let xy = || std::os::unix::fs::MetadataExt::ino(&std::fs::metadata(out.join("xy.svg")).unwrap());
    for (after_figures, wait) in spread.chain(at_the_end) {
        // simulate's figures, which the plot's differ from (they mark the convergence).
        assert!(waylay(&args).status.success());
        let (before, first) = (names(dir.path()), xy());
        // Drawn beside, or (were they written in place) the first one in.
        let drawn = || built_beside(&out, &before, &figures) || xy() != first;
        killed(&plot, after_figures.then_some(&drawn as &dyn Fn() -> bool), wait);
        let o = waylay(&plot);
        assert!(o.status.success(), "killed {wait:?} after start or its figures: {}", stderr(&o));
    }
    assert_eq!(names(dir.path()), ["run", "s.toml"], "what the killed plots left went with the next");
}

#[test]
fn plot_beside_its_trace_waits_for_a_run_writing_that_folder() {
    let (dir, s) = scratch();
    let out = dir.path().join("run");
    assert!(waylay(&["simulate", s.to_str().unwrap(), "--out", out.to_str().unwrap()]).status.success());
    let lock = std::fs::File::create(dir.path().join(".run.waylay-lock")).unwrap();
    lock.lock().unwrap();
    let figure = std::fs::read(out.join("xy.svg")).unwrap();
    let o = waylay(&["plot", out.join("trace.csv").to_str().unwrap(), "--png"]);
    refused(&o, "the trace's folder");
    assert!(stderr(&o).contains("another waylay run is writing it"), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("xy.svg")).unwrap(), figure);
    assert!(!out.join("xy.png").exists());
}
