//! Every shipped scenario loads; the example validates and equals the defaults.

use std::path::Path;

#[test]
fn shipped_scenarios_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            waylay_scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 7);
}

#[test]
fn the_example_validates_and_is_the_defaults() {
    let text = waylay_scenario::example::text();
    let f = waylay_scenario::load_str("example.toml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let empty = waylay_scenario::load_str("empty.toml", "").unwrap();
    assert_eq!(f.scenario, empty.scenario);
    assert_eq!(f.tune, empty.tune);
}

#[test]
fn a_weighted_cost_and_constraints_are_read_and_refused_when_meaningless() {
    let text = "[tune]\ncost = { itse_tracking = 1.0, torque_energy = 1e-5 }\nconstraint_weight = 4.0\n\
                [tune.constraints]\npeak_torque = 2.0\nconvergence_tracking = 3.0\n";
    let f = waylay_scenario::load_str("c.toml", text).unwrap_or_else(|e| panic!("{e}"));
    use waylay_core::tune::{Constraint, Metric};
    assert_eq!(f.tune.cost.terms, vec![(Metric::ItseTracking, 1.0), (Metric::TorqueEnergy, 1e-5)]);
    assert_eq!(
        f.tune.cost.constraints,
        vec![
            Constraint { metric: Metric::ConvergenceTracking, max: 3.0 },
            Constraint { metric: Metric::PeakTorque, max: 2.0 }
        ]
    );
    assert_eq!(f.tune.cost.constraint_weight, 4.0);
    // The filled-in file keeps the weights as they are.
    let filled = waylay_scenario::fill::filled("c.toml", text).unwrap();
    assert!(filled.contains("cost = { itse_tracking = 1.0, torque_energy = 1e-5 }"), "{filled}");
    for (bad, names) in [
        ("[tune]\ncost = {}\n", "tune.cost"),
        ("[tune]\ncost = { bogus = 1.0 }\n", "tune.cost.bogus: unknown key"),
        ("[tune]\ncost = { itse_tracking = -1.0 }\n", "tune.cost.itse_tracking: -1 is not accepted"),
        ("[tune]\ncost = \"fast\"\n", "tune.cost: \"fast\" is not accepted"),
        ("[tune.constraints]\npeak_torque = nan\n", "tune.constraints.peak_torque: NaN is not accepted"),
        ("[tune.constraints]\npeak_torquee = 1.0\n", "tune.constraints.peak_torquee: unknown key"),
        ("[tune]\nconstraint_weight = 0\n", "tune.constraint_weight: 0 is not accepted"),
    ] {
        let e = waylay_scenario::load_str("c.toml", bad).unwrap_err().to_string();
        assert!(e.contains(names), "{bad:?}: {e}");
    }
}

#[test]
fn the_estimator_section_is_read_and_its_keys_refused_without_it() {
    let f = waylay_scenario::load_str(
        "e.toml",
        "[estimator]\nkind = \"ekf\"\nwheel_speed_std = 3.0\nfix_every = 10\n[plant]\nnoise_position_std = 0.01\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let e = f.scenario.estimator.expect("an estimator");
    assert_eq!((e.wheel_speed_std, e.fix_every, e.initial_std), (3.0, 10, [0.01, 0.01]));
    assert_eq!((e.torque_std, e.torque_fraction, e.radius_scale_std), (0.05, 0.3, 0.02));
    assert!(waylay_scenario::load_str("n.toml", "").unwrap().scenario.estimator.is_none());
    for (bad, names) in [
        (
            "[estimator]\nwheel_speed_std = 1.0\n",
            "estimator.wheel_speed_std: has no effect with kind = \"none\"",
        ),
        ("[estimator]\nkind = \"ekf\"\nfix_every = 0\n", "estimator.fix_every: 0 is not accepted"),
        ("[estimator]\nkind = \"kalman\"\n", "estimator.kind: \"kalman\" is not accepted"),
        (
            "[estimator]\nkind = \"ekf\"\ntorque_fraction = 1e300\n",
            "estimator.torque_fraction: 1e300 is not accepted: expected a number in [0, 10]",
        ),
        (
            "[estimator]\nkind = \"ekf\"\ntorque_std = -1\n",
            "estimator.torque_std: -1 is not accepted: expected a number in [0, 1e6]",
        ),
        (
            "[estimator]\nkind = \"ekf\"\nradius_scale_std = 2\n",
            "estimator.radius_scale_std: 2 is not accepted: expected a number in [0, 0.5]",
        ),
        (
            "[estimator]\ntorque_fraction = 0.1\n",
            "estimator.torque_fraction: has no effect with kind = \"none\"",
        ),
    ] {
        let err = waylay_scenario::load_str("e.toml", bad).unwrap_err().to_string();
        assert!(err.contains(names), "{bad:?}: {err}");
    }
}

#[test]
fn docs_scenario_md_is_every_key_as_the_reader_has_them() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/SCENARIO.md");
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    let now = waylay_scenario::example::reference_text();
    assert!(
        committed == now,
        "docs/SCENARIO.md is stale: regenerate it with `waylay example --all > docs/SCENARIO.md`"
    );
    // Every kind's keys are there, not only the example's.
    for needle in [
        "kind = \"backstepping\"",
        "kind = \"mpc\"",
        "`k3`",
        "`q_x`",
        "[tune.constraints]",
        "`peak_torque`",
        "[tune.robust]",
        "[sweep]",
        "`start_x`",
        "kind = \"spline\"",
    ] {
        assert!(now.contains(needle), "{needle}");
    }
}
