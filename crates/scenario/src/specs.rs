//! The scenario's knowledge exported: the TOML key of each core [`Field`] (the one mapping from
//! the core's typed errors to the file), and every section's keys as JSON, from which the browser
//! builds its controls.

use crate::key::{Dv, Key, Ty};
use crate::sections::{control, plant, reference, robot, run, tune};
use serde::Serialize;
use waylay_core::sim::Field;
use waylay_core::{tune::Metric, ControllerKind, HeadingKind};

/// The key in the scenario file of a core [`Field`] (`model.mass` is `robot.mass`, `dt` is
/// `simulation.dt`): the one table from the core's typed errors to the file.
pub fn key(field: Field) -> String {
    use Field as F;
    let (section, key) = match field {
        F::Dt => ("simulation", run::DT.name),
        F::Horizon => ("simulation", run::HORIZON.name),
        F::ControlEvery => ("simulation", run::CONTROL_EVERY.name),
        F::CommandBoundV => ("simulation", run::COMMAND_BOUND_V.name),
        F::CommandBoundW => ("simulation", run::COMMAND_BOUND_W.name),
        F::PositionThreshold => ("metrics", run::POSITION.name),
        F::HeadingThreshold => ("metrics", run::HEADING.name),
        F::ReachRadius => ("metrics", run::REACH.name),
        F::Model(r) => ("robot", robot::key_of(r).name),
        F::Plant(r) => plant::scale_key(r).map_or(("robot", robot::key_of(r).name), |k| ("plant", k.name)),
        F::TorqueLimit => ("robot", robot::TORQUE_LIMIT.name),
        F::WheelSpeedLimit => ("robot", robot::WHEEL_SPEED_LIMIT.name),
        F::SpeedLimit => ("robot", robot::LINEAR_SPEED_LIMIT.name),
        F::TurnRateLimit => ("robot", robot::ANGULAR_SPEED_LIMIT.name),
        F::AccelLimit => ("robot", robot::LINEAR_ACCEL_LIMIT.name),
        F::AngularAccelLimit => ("robot", robot::ANGULAR_ACCEL_LIMIT.name),
        F::InitialPose => ("robot", robot::INITIAL_POSE.name),
        F::InitialVelocity => ("robot", robot::INITIAL_VELOCITY.name),
        F::VelocityGainV => ("plant", plant::VELOCITY_GAIN_V.name),
        F::VelocityGainW => ("plant", plant::VELOCITY_GAIN_W.name),
        F::LatencyTicks => ("plant", plant::LATENCY_TICKS.name),
        F::EncoderCounts => ("plant", plant::ENCODER_COUNTS.name),
        F::TargetPositionStd => ("plant", plant::TARGET_NOISE_POSITION_STD.name),
        F::TargetHeadingStd => ("plant", plant::TARGET_NOISE_HEADING_STD.name),
        F::TargetFilterTimeConstant => ("plant", plant::TARGET_FILTER_TIME_CONSTANT.name),
        F::NoisePosition => ("plant", plant::NOISE_POSITION_STD.name),
        F::NoiseHeading => ("plant", plant::NOISE_HEADING_STD.name),
        F::ConstantDisturbance => ("plant", plant::DISTURBANCE_RIGHT.name),
        F::DisturbanceStd => ("plant", plant::DISTURBANCE_STD.name),
        F::ControllerParam(name) => ("controller", name),
        F::Controller => return "controller".into(),
        F::Estimator => return "estimator".into(),
        // The interception heading's parameters, by their names in its specs.
        F::MinSpeed => ("heading", "min_speed"),
        F::NominalSpeed => ("heading", "nominal_speed"),
        F::StandoffBehind => ("reference", reference::STANDOFF_BEHIND.name),
        F::StandoffLateral => ("reference", reference::STANDOFF_LATERAL.name),
        F::Reference(r) => ("reference", reference::key_of(r).name),
    };
    format!("{section}.{key}")
}

/// A key as the browser reads it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct KeyJson {
    /// Name in its section.
    pub name: &'static str,
    /// `number`, `integer`, `boolean`, `choice`, `text`, `numbers`, `list`, `interval`, `section`.
    pub kind: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// One line on what it is.
    pub doc: &'static str,
    /// The default (`null` when off unless given).
    pub default: serde_json::Value,
    /// What it accepts, in words.
    pub accepted: String,
    /// The accepted bounds of a number (`null` where open).
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
    /// The choices of a choice key.
    pub choices: Vec<&'static str>,
    /// A range worth exploring (a slider's), for the parameters of controllers and headings.
    pub typical: Option<[f64; 2]>,
}

fn json(key: &Key, typical: Option<[f64; 2]>) -> KeyJson {
    use waylay_core::Accepted as A;
    let (kind, min, max, choices) = match key.ty {
        Ty::Num(a) => {
            let (lo, hi) = match (a, a.range()) {
                (_, Some((lo, hi))) => (Some(lo), Some(hi)),
                (A::NonNegative | A::Positive, None) => (Some(0.0), None),
                _ => (None, None),
            };
            ("number", lo, hi, vec![])
        }
        Ty::Int { min, max } => ("integer", Some(min as f64), Some(max as f64), vec![]),
        Ty::Bool => ("boolean", None, None, vec![]),
        Ty::Choice(of) => ("choice", None, None, of.to_vec()),
        Ty::Text { .. } => ("text", None, None, vec![]),
        Ty::Point(..) | Ty::Points { .. } => ("numbers", None, None, vec![]),
        Ty::Interval(_) => ("interval", None, None, vec![]),
        Ty::Choices { of, .. } => ("list", None, None, of.to_vec()),
        Ty::Tables { .. } => ("list", None, None, vec![]),
        Ty::Section => ("section", None, None, vec![]),
    };
    let default = match key.default {
        Dv::None | Dv::Empty => serde_json::Value::Null,
        Dv::Num(x) => x.into(),
        Dv::Int(i) => i.into(),
        Dv::Bool(b) => b.into(),
        Dv::Str(s) => s.into(),
        Dv::Nums(xs) => xs.to_vec().into(),
    };
    KeyJson {
        name: key.name,
        kind,
        unit: key.unit,
        doc: key.doc,
        default,
        accepted: key.accepted(),
        min,
        max,
        choices,
        typical,
    }
}

/// Every section's keys, the controllers' and the references' by kind, the strategies (name, symbol,
/// two sentences, the names of their numeric `[heading]` parameters and of those only they
/// accept) and the metrics of a run (name, unit, a sentence), as JSON.
pub fn specs_json() -> serde_json::Value {
    let keys = |ks: &[Key]| {
        serde_json::to_value(ks.iter().map(|k| json(k, None)).collect::<Vec<_>>()).unwrap_or_default()
    };
    // The MPC only where its QP solver is built (not in the browser, whose reader refuses it).
    let controllers: serde_json::Map<String, serde_json::Value> = ControllerKind::ALL
        .iter()
        .filter(|k| **k != ControllerKind::Mpc || cfg!(feature = "mpc"))
        .map(|k| {
            let specs: Vec<KeyJson> = control::controller_keys(*k)
                .iter()
                .map(|key| json(key, k.specs().iter().find(|s| s.name == key.name).map(|s| s.typical)))
                .collect();
            (k.name().to_string(), serde_json::to_value(specs).unwrap_or_default())
        })
        .collect();
    let references: serde_json::Map<String, serde_json::Value> =
        reference::KINDS.iter().map(|k| (k.to_string(), keys(reference::keys(k)))).collect();
    let strategies: Vec<serde_json::Value> = HeadingKind::ALL
        .iter()
        .map(|h| {
            let params: Vec<&str> = h.specs().iter().map(|s| s.name).collect();
            let only: Vec<&str> =
                control::EXCLUSIVE.iter().filter(|(_, owner)| owner == h).map(|(name, _)| *name).collect();
            serde_json::json!({ "name": h.name(), "symbol": h.symbol(), "doc": h.describe(), "params": params, "exclusive": only })
        })
        .collect();
    // The metrics of a run, in the order of `Metric::ALL` (a playground's metric values).
    let measures: Vec<serde_json::Value> = Metric::ALL
        .iter()
        .map(|m| serde_json::json!({ "name": m.name(), "unit": m.unit(), "doc": m.describe() }))
        .collect();
    serde_json::json!({
        "robot": keys(robot::KEYS),
        "plant": keys(plant::KEYS),
        "heading": keys(&control::heading_keys()),
        "strategies": strategies,
        "controllers": controllers,
        "references": references,
        "simulation": keys(run::SIMULATION_KEYS),
        "metrics": keys(run::METRICS_KEYS),
        "tune": keys(tune::TUNE_KEYS),
        "swarm": keys(crate::sections::optimizer::SWARM_KEYS),
        "measures": measures,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use waylay_core::sim::ReferenceField as R;
    use waylay_core::RobotField;

    /// Whether `section.name` is a key of the file, in any of the section's kinds.
    fn is_a_key(specs: &serde_json::Value, path: &str) -> bool {
        let (section, name) = path.split_once('.').unwrap_or((path, ""));
        let listed =
            |v: &serde_json::Value| v.as_array().is_some_and(|ks| ks.iter().any(|k| k["name"] == name));
        match section {
            "reference" => specs["references"].as_object().is_some_and(|kinds| kinds.values().any(listed)),
            "controller" => specs["controllers"].as_object().is_some_and(|kinds| kinds.values().any(listed)),
            "estimator" => name.is_empty(),
            s => listed(&specs[s]),
        }
    }

    /// Every reference parameter, and an entry of each list.
    fn reference_fields() -> [R; 19] {
        [
            R::CenterX,
            R::CenterY,
            R::Radius,
            R::Speed,
            R::StartAngle,
            R::X0,
            R::Y0,
            R::Heading,
            R::A,
            R::B,
            R::Rate,
            R::Phase,
            R::Amplitude,
            R::Period,
            R::Pose,
            R::Knots(Some(1)),
            R::KnotTime(2),
            R::Start,
            R::Waypoints(None),
        ]
    }

    /// Every field of the core's scenario checks (the controller's by one of its names).
    fn every_field() -> Vec<Field> {
        let robot = [
            RobotField::HalfTrack,
            RobotField::WheelRadius,
            RobotField::Mass,
            RobotField::PlatformMass,
            RobotField::Inertia,
            RobotField::WheelInertia,
            RobotField::ComOffset,
        ];
        use Field as F;
        let mut fields = vec![
            F::Dt,
            F::Horizon,
            F::ControlEvery,
            F::VelocityGainV,
            F::VelocityGainW,
            F::TorqueLimit,
            F::WheelSpeedLimit,
            F::SpeedLimit,
            F::TurnRateLimit,
            F::AccelLimit,
            F::AngularAccelLimit,
            F::CommandBoundV,
            F::CommandBoundW,
            F::InitialPose,
            F::InitialVelocity,
            F::ControllerParam("g1"),
            F::MinSpeed,
            F::NominalSpeed,
            F::PositionThreshold,
            F::HeadingThreshold,
            F::ReachRadius,
            F::LatencyTicks,
            F::EncoderCounts,
            F::TargetPositionStd,
            F::TargetHeadingStd,
            F::TargetFilterTimeConstant,
            F::NoisePosition,
            F::NoiseHeading,
            F::Estimator,
            F::ConstantDisturbance,
            F::DisturbanceStd,
            F::StandoffBehind,
            F::StandoffLateral,
        ];
        fields.extend(robot.iter().flat_map(|r| [F::Model(*r), F::Plant(*r)]));
        fields.extend(reference_fields().map(F::Reference));
        fields
    }

    #[test]
    fn every_core_field_maps_to_a_key_of_the_file() {
        use Field as F;
        let specs = specs_json();
        for f in every_field() {
            assert!(is_a_key(&specs, &key(f)), "{f} maps to {}, which the file does not have", key(f));
        }
        assert_eq!(key(F::Plant(RobotField::PlatformMass)), "plant.mass_scale");
        assert_eq!(key(F::Reference(R::CenterY)), "reference.center");
        assert_eq!(key(F::Dt), "simulation.dt");
    }
}
