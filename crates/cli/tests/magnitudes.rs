//! Every physical quantity of a scenario is accepted within its magnitude (docs/CONVENTIONS.md,
//! convention 9): just beyond, `simulate` refuses it before any run, naming its line, key,
//! value and range; at either end, and at the smallest number above 0, the run's first step is
//! finite (the run ends, or the dynamics fail later and say when). The keys are every
//! section's own lists, each tried in the first configuration in which it takes effect.

use std::path::Path;
use std::process::{Command, Output};
use waylay_core::{Accepted, ControllerKind, HeadingKind};
use waylay_scenario::key::{Dv, Key, Ty};
use waylay_scenario::sections::{control, estimator, plant, reference, robot, run};

/// The magnitudes a key may be bounded by.
const MAGNITUDES: [Accepted; 3] = [Accepted::Magnitude, Accepted::MagnitudeOrZero, Accepted::SignedMagnitude];

fn simulate(file: &Path, set: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_waylay"));
    c.arg("simulate").arg(file);
    if let Some(s) = set {
        c.args(["--set", s]);
    }
    c.output().expect("the binary runs")
}

/// The configurations a key may need to take effect, each a scenario of defaults but these
/// lines, over a 1 s horizon.
fn bases() -> Vec<String> {
    let mut b = vec![String::new()];
    b.extend(ControllerKind::ALL.iter().map(|k| format!("[controller]\nkind = \"{}\"\n", k.name())));
    b.extend(HeadingKind::ALL.iter().map(|h| format!("[heading]\nstrategy = \"{}\"\n", h.name())));
    for kind in reference::KINDS {
        let required = match *kind {
            "profile" => "knots = [[0.0, 1.0, 0.2], [5.0, 1.0, -0.2]]\n",
            "spline" => "waypoints = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]]\n",
            _ => "",
        };
        b.push(format!("[reference]\nkind = \"{kind}\"\n{required}"));
    }
    for plant in [
        "model = \"kinematic\"",
        "model = \"servo\"",
        "disturbance = \"constant\"",
        "disturbance = \"random\"",
        "target_velocity = \"estimated\"",
    ] {
        b.push(format!("[plant]\n{plant}\n"));
    }
    b.push("[estimator]\nkind = \"ekf\"\n".into());
    b.into_iter().map(|s| format!("{s}[simulation]\nhorizon = 1.0\n")).collect()
}

/// A key bounded by a magnitude: its section, itself, its range and the reference kind it
/// belongs to (a reference's keys of one name differ by kind: a spline's speed is positive).
struct Bounded {
    section: &'static str,
    key: Key,
    accepted: Accepted,
    kind: Option<&'static str>,
}

/// Every key of the sections a run is made of, with the reference kind of a reference's key.
fn keys_and_kinds() -> Vec<(&'static str, Key, Option<&'static str>)> {
    let mut keys: Vec<(&'static str, Key, Option<&'static str>)> = Vec::new();
    keys.extend(run::SIMULATION_KEYS.iter().map(|k| ("simulation", *k, None)));
    keys.extend(run::METRICS_KEYS.iter().map(|k| ("metrics", *k, None)));
    keys.extend(robot::KEYS.iter().map(|k| ("robot", *k, None)));
    keys.extend(plant::KEYS.iter().map(|k| ("plant", *k, None)));
    keys.extend(estimator::KEYS.iter().map(|k| ("estimator", *k, None)));
    keys.extend(control::heading_keys().into_iter().map(|k| ("heading", k, None)));
    for kind in ControllerKind::ALL {
        keys.extend(control::controller_keys(kind).into_iter().map(|k| ("controller", k, None)));
    }
    for kind in reference::KINDS {
        keys.extend(reference::keys(kind).iter().map(|k| ("reference", *k, Some(*kind))));
    }
    keys
}

/// Every key bounded by a magnitude.
fn bounded_keys() -> Vec<Bounded> {
    let mut out: Vec<Bounded> = Vec::new();
    for (section, key, kind) in keys_and_kinds() {
        let accepted = match key.ty {
            Ty::Num(a) | Ty::Point(_, a) => a,
            _ => continue,
        };
        let seen = out.iter().any(|b| b.section == section && b.key.name == key.name && b.kind == kind);
        if MAGNITUDES.contains(&accepted) && !seen {
            out.push(Bounded { section, key, accepted, kind });
        }
    }
    out
}

/// `--set section.key=x`, as a point of `x`s for a point key.
fn setting(section: &str, key: &Key, x: f64) -> String {
    let value = match key.ty {
        Ty::Point(n, _) => format!("[{}]", vec![format!("{x:e}"); n].join(", ")),
        _ => format!("{x:e}"),
    };
    format!("{section}.{}={value}", key.name)
}

/// The key's default, or 1, or its range's top: a value to find where the key takes effect.
fn probes(accepted: Accepted, key: &Key) -> Vec<f64> {
    let Some((_, hi)) = accepted.range() else { return vec![] };
    let default = match key.default {
        Dv::Num(x) => Some(x),
        Dv::Nums(xs) => xs.first().copied(),
        _ => None,
    };
    default.into_iter().chain([1.0, hi]).collect()
}

/// The first base in which `b` takes effect (the file with it set is accepted).
fn base_for(dir: &Path, bases: &[String], b: &Bounded) -> Option<std::path::PathBuf> {
    for (i, text) in bases.iter().enumerate() {
        if b.kind.is_some_and(|k| !text.contains(&format!("kind = \"{k}\""))) {
            continue;
        }
        let file = dir.join(format!("base{i}.toml"));
        if !file.exists() {
            std::fs::write(&file, text).unwrap();
        }
        for x in probes(b.accepted, &b.key) {
            let mut c = Command::new(env!("CARGO_BIN_EXE_waylay"));
            let set = setting(b.section, &b.key, x);
            if c.arg("validate").arg(&file).args(["--set", &set]).output().unwrap().status.success() {
                return Some(file);
            }
        }
    }
    None
}

#[test]
fn every_magnitude_is_refused_just_beyond_and_runs_a_finite_first_step_at_its_ends() {
    let dir = tempfile::tempdir().unwrap();
    let bases = bases();
    let keys = bounded_keys();
    assert!(keys.len() > 60, "{} keys", keys.len());
    let mut wrong = Vec::new();
    for b in &keys {
        let Some((lo, hi)) = b.accepted.range() else { unreachable!() };
        let name = format!("{}.{}", b.section, b.key.name);
        let Some(file) = base_for(dir.path(), &bases, b) else {
            wrong.push(format!("{name}: takes effect in no configuration tried"));
            continue;
        };
        // The refusal of a value for its own range, as the reader words it.
        let own_range = match b.key.ty {
            Ty::Point(n, a) => format!("is not accepted: expected {n} numbers, each {a}"),
            _ => format!("is not accepted: expected {}", b.accepted),
        };
        let below = if lo > 0.0 {
            lo / 10.0
        } else if lo < 0.0 {
            lo * 10.0
        } else {
            -1.0
        };
        for x in [hi * 10.0, below] {
            let o = simulate(&file, Some(&setting(b.section, &b.key, x)));
            let err = String::from_utf8_lossy(&o.stderr);
            let located = err.contains(".toml (with --set") && err.contains(&format!("{name}: "));
            if o.status.code() != Some(2) || !located || !err.contains(&own_range) || !o.stdout.is_empty() {
                wrong.push(format!("{name} = {x:e}: exit {:?}: {err}", o.status.code()));
            }
        }
        let smallest = if lo > 0.0 { None } else { Some(f64::from_bits(1)) };
        for x in [Some(lo), Some(hi), smallest].into_iter().flatten() {
            let o = simulate(&file, Some(&setting(b.section, &b.key, x)));
            let err = String::from_utf8_lossy(&o.stderr);
            let out = String::from_utf8_lossy(&o.stdout);
            let fine = match o.status.code() {
                Some(0) => !out.contains("inf") && !out.contains("NaN"),
                // A command bound of 1e-6 m/s is left at once: the run fails as asked.
                Some(1) => {
                    err.contains("the run failed")
                        && (!err.contains("at t = 0.0000 s") || err.contains("left its bound"))
                }
                // Refused for what it is against another key (a speed limit below the path's).
                Some(2) => err.contains(&format!("{name}: ")) && !err.contains(&own_range),
                _ => false,
            };
            if !fine {
                wrong.push(format!("{name} = {x:e}: exit {:?}: {err}{out}", o.status.code()));
            }
        }
    }
    assert!(wrong.is_empty(), "{} wrong:\n{}", wrong.len(), wrong.join("\n"));
}

#[test]
fn every_number_of_a_run_is_bounded_within_the_magnitudes_but_the_mpcs_weights_and_the_steps() {
    let mpc = control::controller_keys(ControllerKind::Mpc);
    let mut unbounded = Vec::new();
    let every = bounded_keys().len();
    for (section, key, _) in keys_and_kinds() {
        let accepted = match key.ty {
            Ty::Num(a) | Ty::Point(_, a) => a,
            _ => continue,
        };
        let within = accepted.range().is_some_and(|(lo, hi)| lo >= -1e6 && hi <= 1e6);
        if !within {
            unbounded.push(format!("{section}.{}", key.name));
            // The MPC's weights are relative: its solver takes them at any size. The step and
            // the horizon are bounded by their quotient, the steps a run takes.
            let steps = section == "simulation" && ["dt", "horizon"].contains(&key.name);
            let weight = section == "controller" && mpc.contains(&key);
            assert!(steps || weight, "{section}.{} is {accepted:?}", key.name);
        }
    }
    unbounded.dedup();
    assert_eq!(unbounded.len(), 7, "{unbounded:?}");
    assert!(every > 80, "{every} keys bounded by a magnitude");
}
