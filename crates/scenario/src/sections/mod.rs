//! The sections of a scenario file, one module each: its keys (name, type, default, unit,
//! one line of documentation) and the code that reads it into core types.

pub mod control;
pub mod estimator;
pub mod optimizer;
pub mod plant;
pub mod reference;
pub mod robot;
pub mod run;
pub mod sweep;
pub mod tune;

use crate::key::{section, Dv, Key, Ty};

/// The top-level keys: `name` and the sections, in the order of the example.
pub const NAME: Key = Key {
    name: "name",
    ty: Ty::Text { max_len: 200 },
    default: Dv::Str(""),
    unit: "",
    doc: crate::key::doc_of("a title for tables and figures (default: the file's stem)"),
};

/// The sections, in the order of the example.
pub const SECTIONS: [Key; 10] = [
    section("robot", "the controller's model of the robot (Table 1), its limits and its start"),
    section("plant", "the plant driven: eq. 8 or the ideal kinematics, mismatch, noise, disturbance"),
    section("reference", "the reference trajectory (eq. 27's circle by default)"),
    section("estimator", "a state filter (pose and velocity) between the sensors and the controller"),
    section("heading", "the desired heading theta_d (eqs. 9-18)"),
    section("controller", "the kinematic controller (eqs. 19-23)"),
    section("simulation", "step, horizon, control period (docs/CONVENTIONS.md, convention 2)"),
    section("metrics", "thresholds of convergence and reach (convention 6)"),
    section("tune", "the tuning: parameters, cost, starts, the optimizer (convention 8)"),
    section("sweep", "a robustness campaign (waylay sweep); none unless given"),
];
