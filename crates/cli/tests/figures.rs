//! Figures a reader can trust: axis labels, one series per run, a legend entry for every series
//! and marker, and the X-Y plane at one scale on both axes (the paper's circle drawn round).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn waylay(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_waylay")).args(args).current_dir(root()).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// The texts of an SVG, in order.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>'))
        .map(|(_, rest)| {
            let raw = rest.split('<').next().unwrap_or("").trim();
            // XML's entities, decoded.
            raw.replace("&apos;", "'")
                .replace("&quot;", "\"")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&")
        })
        .collect()
}

/// The point lists of the polylines drawn with `stroke-width`.
fn polylines(svg: &str, width: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.contains(&format!("stroke-width=\"{width}\"")))
        .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next().map(String::from))
        .map(|pts| {
            pts.split_whitespace()
                .filter_map(|xy| xy.split_once(','))
                .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
                .collect()
        })
        .collect()
}

fn read(dir: &Path, f: &str) -> String {
    std::fs::read_to_string(dir.join(f)).unwrap()
}

#[test]
fn one_run_has_labelled_axes_and_a_legend_entry_for_everything_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    waylay(&["simulate", "scenarios/paper-circle.toml", "--out", out.to_str().unwrap()]);
    let xy = read(&out, "xy.svg");
    let t = texts(&xy);
    for label in [
        "x (m)",
        "y (m)",
        "reference",
        "reference start",
        "intercept",
        "intercept start",
        "intercept predicted interception",
    ] {
        assert!(t.iter().any(|x| x == label), "xy.svg lacks {label:?}: {t:?}");
    }
    // The reference band (7 px) and the robot's path (2 px, plus the legend's sample line).
    assert_eq!(polylines(&xy, "7").len(), 2, "the reference and its legend sample");
    assert_eq!(polylines(&xy, "2").len(), 2, "one path and its legend sample");
    let errors = texts(&read(&out, "errors.svg"));
    for label in ["x_e (m)", "y_e (m)", "theta_e (rad)", "t (s)"] {
        assert!(errors.iter().any(|x| x == label), "errors.svg lacks {label:?}");
    }
    assert_eq!(
        errors.iter().filter(|x| x.starts_with("intercept converged (")).count(),
        3,
        "one mark per panel, in the legend"
    );
    let controls = texts(&read(&out, "controls.svg"));
    for label in ["v_c (m/s)", "w_c (rad/s)", "T_R (N m)", "T_L (N m)"] {
        assert!(controls.iter().any(|x| x == label), "controls.svg lacks {label:?}");
    }
}

/// A trace of huge positions (finite, so readable) is drawn with ticks a reader can read:
/// `1.0e308`, not 309 digits; the paper's own axes keep their plain ticks, and zero is `0.0`.
#[test]
fn ticks_are_short_whatever_the_magnitude() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    waylay(&["simulate", "scenarios/paper-circle.toml", "--out", out.to_str().unwrap()]);
    let plain = texts(&read(&out, "xy.svg"));
    for tick in ["-4.0", "0.0", "1.0", "6.0"] {
        assert!(plain.iter().any(|x| x == tick), "xy.svg lacks the tick {tick:?}: {plain:?}");
    }
    // A tick at zero but for rounding (the heading error's axis) reads as zero.
    let errors = texts(&read(&out, "errors.svg"));
    assert!(!errors.iter().any(|x| x == "-0.0" || x.contains("e-16")), "{errors:?}");
    let trace = read(&out, "trace.csv");
    let mut lines = trace.lines();
    let header = lines.next().unwrap();
    let x = header.split(',').position(|h| h == "x").unwrap();
    let huge: Vec<String> = lines
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells[x] = "1e308";
            cells.join(",")
        })
        .collect();
    let far = dir.path().join("far");
    std::fs::create_dir(&far).unwrap();
    std::fs::write(far.join("trace.csv"), format!("{header}\n{}\n", huge.join("\n"))).unwrap();
    waylay(&["plot", far.join("trace.csv").to_str().unwrap()]);
    let t = texts(&read(&far, "xy.svg"));
    assert!(t.iter().any(|x| x.ends_with("e308") || x.ends_with("e307")), "{t:?}");
    assert!(t.iter().all(|x| x.len() <= 40), "a label too long to read: {t:?}");
}

#[test]
fn the_paper_circle_is_drawn_round() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    waylay(&["simulate", "scenarios/paper-circle.toml", "--out", out.to_str().unwrap()]);
    let bands = polylines(&read(&out, "xy.svg"), "7");
    let circle = bands.iter().max_by_key(|p| p.len()).unwrap();
    let (xs, ys): (Vec<f64>, Vec<f64>) = circle.iter().copied().unzip();
    let span =
        |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max) - v.iter().copied().fold(f64::MAX, f64::min);
    let (w, h) = (span(&xs), span(&ys));
    assert!(w > 300.0 && (w / h - 1.0).abs() < 0.01, "the 4 m circle is {w} x {h} px");
}

#[test]
fn a_comparison_has_one_series_and_one_legend_entry_per_heading() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cmp");
    waylay(&["compare", "scenarios/paper-circle.toml", "--out", out.to_str().unwrap()]);
    for kind in ["sliding_mode", "backstepping", "kanayama"] {
        let xy = read(&out, &format!("{kind}-xy.svg"));
        let t = texts(&xy);
        for h in ["theta_r", "theta_TR", "theta_TVR", "theta_PP", "theta_PN"] {
            assert!(t.iter().any(|x| x == h), "{kind}-xy.svg lacks the series {h}");
            assert!(t.iter().any(|x| *x == format!("{h} start")), "{kind}-xy.svg lacks the marker {h} start");
        }
        // theta_r and theta_TR predict no interception: only theta_TVR has those markers.
        assert!(t.iter().any(|x| x == "theta_TVR predicted interception"));
        assert!(!t.iter().any(|x| x == "theta_r predicted interception"));
        assert_eq!(polylines(&xy, "2").len(), 10, "{kind}: five paths and their legend samples");
    }
}

#[test]
fn the_cost_figure_labels_its_axes_and_series() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("t.toml");
    let text = std::fs::read_to_string(root().join("scenarios/paper-circle.toml")).unwrap();
    std::fs::write(
        &f,
        text.replace("horizon = 10.0", "horizon = 1.0")
            + "\n[tune.swarm]\nmax_iterations = 3\nswarm_size = 4\n",
    )
    .unwrap();
    let out = dir.path().join("tuned");
    waylay(&["tune", f.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()]);
    let t = texts(&read(&out, "convergence.svg"));
    for label in ["iteration", "best cost", "best"] {
        assert!(t.iter().any(|x| x == label), "convergence.svg lacks {label:?}: {t:?}");
    }
}

/// A short paper-circle tune (3 iterations of 4 particles) to map, in `dir`.
fn short_landscape(dir: &std::path::Path) -> std::path::PathBuf {
    let f = dir.join("l.toml");
    let text = std::fs::read_to_string(root().join("scenarios/paper-circle.toml")).unwrap();
    std::fs::write(
        &f,
        text.replace("horizon = 10.0", "horizon = 0.5")
            + "\n[tune.swarm]\nmax_iterations = 3\nswarm_size = 4\n",
    )
    .unwrap();
    f
}

#[test]
fn the_landscape_maps_the_cost_with_the_swarms_path() {
    let dir = tempfile::tempdir().unwrap();
    let f = short_landscape(dir.path());
    let out = dir.path().join("land");
    waylay(&["landscape", f.to_str().unwrap(), "--grid", "6x5", "--quiet", "--out", out.to_str().unwrap()]);
    let csv = read(&out, "landscape.csv");
    assert_eq!(csv.lines().next(), Some("g1,g2,cost"));
    assert_eq!(csv.lines().count(), 1 + 6 * 5);
    let j: serde_json::Value = serde_json::from_str(&read(&out, "landscape.json")).unwrap();
    assert_eq!(j["grid"], serde_json::json!([6, 5]));
    assert_eq!(j["swarm_path"].as_array().unwrap().len(), 4, "the initial swarm and three iterations");
    // The grid's best is the least cost of the CSV.
    let least = csv
        .lines()
        .skip(1)
        .filter_map(|l| l.rsplit(',').next()?.parse::<f64>().ok())
        .fold(f64::MAX, f64::min);
    assert_eq!(j["grid_best"][2].as_f64().unwrap(), least);
    let t = texts(&read(&out, "landscape.svg"));
    for label in [
        "g1",
        "g2",
        "failed run (costs the penalty)",
        "the swarm's best point, iteration by iteration",
        "the grid's least cost",
    ] {
        assert!(t.iter().any(|x| x == label), "landscape.svg lacks {label:?}");
    }
}

#[test]
fn the_landscape_refuses_what_it_cannot_map() {
    let dir = tempfile::tempdir().unwrap();
    let f = short_landscape(dir.path());
    for (args, message) in [
        (vec!["--grid", "1x5"], "--grid \"1x5\" is not accepted"),
        (vec!["--grid", "2000x2000"], "is not accepted"),
        (vec!["--grid", "ten"], "is not accepted"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_waylay"))
            .args(["landscape", f.to_str().unwrap(), "--out", dir.path().join("x").to_str().unwrap()])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2));
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(message),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let three = dir.path().join("k.toml");
    std::fs::write(&three, "[controller]\nkind = \"kanayama\"\n[simulation]\nhorizon = 0.5\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_waylay"))
        .args(["landscape", three.to_str().unwrap(), "--out", dir.path().join("y").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr)
        .contains("a landscape maps two tuned parameters; this scenario tunes 3: kx, ky, ktheta"));
}
