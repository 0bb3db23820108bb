//! The tuning objective of a scenario and the tuned scenario's controller section.

use super::{error_at, Check, Loaded};
use crate::error::{CliResult, InputError};
use crate::schema::{ControllerSection, ScenarioFile, TuneSection};
use waylay_core::sim::{CommandBound, Scenario};
use waylay_core::tune::{Aggregate, GainObjective, TunedParam};
use waylay_core::{Controller, KinematicController, Pose};

/// The tuned parameters of a `[tune]` section for `controller` (its defaults when none given).
pub fn tuned_params(t: &TuneSection, controller: &Controller<f64>) -> Vec<TunedParam> {
    if !t.params.is_empty() {
        return t
            .params
            .iter()
            .map(|p| TunedParam { name: p.name.clone(), min: p.min, max: p.max })
            .collect();
    }
    let names: &[&str] = match controller {
        Controller::SlidingMode(_) => &["g1", "g2"],
        Controller::Backstepping(_) => &["a", "bd"],
        Controller::Kanayama(_) => &["kx", "ky", "ktheta"],
    };
    names.iter().map(|n| TunedParam { name: (*n).into(), min: 0.1, max: 100.0 }).collect()
}

pub(super) fn check_tune(
    c: &Check<'_>,
    f: &ScenarioFile,
    controller: &Controller<f64>,
) -> Result<(), InputError> {
    let t = &f.tune;
    for (i, p) in t.params.iter().enumerate() {
        let key = format!("tune.params[{i}]");
        if controller.param(&p.name).is_none() {
            return Err(c.fail(
                &key,
                format!("name = \"{}\"", p.name),
                &format!("a parameter of {}: {}", controller.name(), controller.param_names().join(", ")),
            ));
        }
        if !(p.min.is_finite() && p.max.is_finite()) {
            return Err(c.fail(&key, format!("[{}, {}]", p.min, p.max), "finite bounds"));
        }
        if p.min > p.max {
            return Err(c.fail(&key, format!("min = {} > max = {}", p.min, p.max), "min <= max"));
        }
    }
    c.positive("tune.penalty", t.penalty)?;
    c.positive("tune.command_bound_v", t.command_bound_v)?;
    c.positive("tune.command_bound_w", t.command_bound_w)?;
    for (i, s) in t.starts.iter().enumerate() {
        c.finite(&format!("tune.starts[{i}]"), s)?;
    }
    t.swarm.check().map_err(|e| error_at(c.path, c.src, "tune.swarm", e.to_string()))
}

/// The tuning objective of a loaded scenario: its `[tune]` section over the scenario and its
/// extra starts, with the tuning command bound unless the simulation has its own.
pub fn objective(l: &Loaded, scenario: &Scenario<f64>) -> CliResult<GainObjective> {
    let t = &l.file.tune;
    let mut base = scenario.clone();
    if base.command_bound.is_none() {
        base.command_bound = Some(CommandBound { v: t.command_bound_v, w: t.command_bound_w });
    }
    let mut set = vec![base.clone()];
    for s in &t.starts {
        set.push(Scenario { initial_pose: Pose::new(s[0], s[1], s[2]), ..base.clone() });
    }
    let mut o = GainObjective::new(set, tuned_params(t, &scenario.controller), t.cost, t.aggregate)
        .map_err(|e| l.error("tune", e.to_string()))?;
    o.penalty = t.penalty;
    Ok(o)
}

/// The name of an aggregate.
pub fn aggregate_name(a: Aggregate) -> &'static str {
    match a {
        Aggregate::Mean => "mean",
        Aggregate::Worst => "worst",
    }
}

/// Sets a named parameter in a `[controller]` section (for the tuned scenario file).
pub fn set_section_param(section: &mut ControllerSection, name: &str, value: f64) {
    match section {
        ControllerSection::SlidingMode {
            g1, g2, phi, lambda1, lambda2, lambda3, singularity_margin, ..
        } => match name {
            "g1" => *g1 = value,
            "g2" => *g2 = value,
            "phi" => *phi = value,
            "lambda1" => *lambda1 = value,
            "lambda2" => *lambda2 = value,
            "lambda3" => *lambda3 = value,
            "singularity_margin" => *singularity_margin = value,
            _ => {}
        },
        ControllerSection::Backstepping { k1, k2, k3, a, b, d } => match name {
            "k1" => *k1 = value,
            "k2" => *k2 = value,
            "k3" => *k3 = value,
            "a" => *a = value,
            "b" => *b = value,
            "d" => *d = Some(value),
            "bd" => {
                *b = value;
                *d = None;
            }
            _ => {}
        },
        ControllerSection::Kanayama { kx, ky, ktheta } => match name {
            "kx" => *kx = value,
            "ky" => *ky = value,
            "ktheta" => *ktheta = value,
            _ => {}
        },
    }
}
