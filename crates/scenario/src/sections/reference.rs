//! `[reference]`: the reference trajectory the robot intercepts and tracks (eq. 27's circle by
//! default), tagged by `kind`; also each entry of `[sweep] references`.

use crate::key::{choice, num, point, Dv, Key, Ty};
use crate::reader::Table;
use crate::InputError;
use waylay_core::sim::{
    Field, ProfileKnot, Reference, ReferenceField, ScenarioError, SplinePath, VelocityProfile,
};
use waylay_core::trajectory::{
    AnalyticTrajectory, Circle, FigureEight, Lemniscate, Line, Sinusoid, Stationary,
};
use waylay_core::{paper, Accepted, Pose};

/// The reference kinds.
pub const KINDS: &[&str] =
    &["circle", "line", "lemniscate", "figure_eight", "sinusoid", "stationary", "profile", "spline"];

/// Most knots or waypoints a reference may list.
pub const MAX_POINTS: usize = 10_000;
/// Most grid points a velocity profile may integrate (`horizon / min(dt, 1 ms)`), 48 MB.
pub const MAX_PROFILE_GRID: f64 = 2e6;

const KIND: Key = choice("kind", KINDS, "circle", "the trajectory's shape");
const CENTER: Key = point("center", "m", &[0.0, 0.0], Accepted::SignedMagnitude, "centre [x, y]");
const RADIUS: Key =
    num("radius", "m", paper::CIRCLE.radius(), Accepted::Magnitude, "radius (eq. 27: v_d / w_d = 4 m)");
const CIRCLE_SPEED: Key = num(
    "speed",
    "m/s",
    paper::CIRCLE.speed,
    Accepted::SignedMagnitude,
    "speed v_d along it (eq. 27: 4 m/s); w_d = speed / radius",
);
const START_ANGLE: Key =
    num("start_angle", "rad", 0.0, Accepted::SignedMagnitude, "polar angle of the start about the centre");
const CLOCKWISE: Key = Key {
    name: "clockwise",
    ty: Ty::Bool,
    default: Dv::Bool(false),
    unit: "",
    doc: crate::key::doc_of("clockwise instead of counter-clockwise"),
};
const START: Key = point("start", "m", &[0.0, 0.0], Accepted::SignedMagnitude, "start [x, y]");
const HEADING: Key = num("heading", "rad", 0.0, Accepted::SignedMagnitude, "direction");
const SPEED: Key = num("speed", "m/s", 1.0, Accepted::SignedMagnitude, "speed v_d");
const A: Key = num("a", "m", 4.0, Accepted::Magnitude, "half-width");
const B: Key = num("b", "m", 4.0, Accepted::Magnitude, "height scale");
const RATE: Key = num("rate", "rad/s", 0.5, Accepted::SignedMagnitude, "rate of the curve's parameter");
const PHASE: Key = num("phase", "rad", 0.0, Accepted::SignedMagnitude, "the parameter at t = 0");
const AMPLITUDE: Key = num("amplitude", "m", 1.0, Accepted::SignedMagnitude, "lateral amplitude");
const PERIOD: Key = num("period", "s", 4.0, Accepted::Magnitude, "period");
const POSE: Key = point(
    "pose",
    "m, m, rad",
    &[0.0, 0.0, 0.0],
    Accepted::SignedMagnitude,
    "the pose [x, y, theta] it stands at",
);
const START_POSE: Key =
    point("start", "m, m, rad", &[0.0, 0.0, 0.0], Accepted::SignedMagnitude, "start pose [x, y, theta]");
const KNOTS: Key = Key {
    name: "knots",
    ty: Ty::Points { len: 3, max: MAX_POINTS },
    default: Dv::None,
    unit: "s, m/s, rad/s",
    doc: crate::key::doc_of("knots [t, v_d, w_d], the first at t = 0, times increasing; linear in between"),
};
const WAYPOINTS: Key = Key {
    name: "waypoints",
    ty: Ty::Points { len: 2, max: MAX_POINTS },
    default: Dv::None,
    unit: "m",
    doc: crate::key::doc_of("at least 2 waypoints [x, y] for a cubic spline"),
};
const SPLINE_SPEED: Key = num("speed", "m/s", 1.0, Accepted::Magnitude, "constant speed along the spline");
pub(crate) const STANDOFF_BEHIND: Key = num(
    "standoff_behind",
    "m",
    0.0,
    Accepted::MagnitudeOrZero,
    "the robot follows this far behind the target along its path (a path of constant speed)",
);
pub(crate) const STANDOFF_LATERAL: Key = num(
    "standoff_lateral",
    "m",
    0.0,
    Accepted::SignedMagnitude,
    "the robot follows this far to the target's left (negative: right), so that it ends beside it",
);

/// The key of a reference's parameter: a centre's and a start's x and y are one point key.
pub(crate) fn key_of(r: ReferenceField) -> &'static Key {
    use ReferenceField as F;
    match r {
        F::CenterX | F::CenterY => &CENTER,
        F::Radius => &RADIUS,
        F::Speed => &SPEED,
        F::StartAngle => &START_ANGLE,
        F::X0 | F::Y0 => &START,
        F::Heading => &HEADING,
        F::A => &A,
        F::B => &B,
        F::Rate => &RATE,
        F::Phase => &PHASE,
        F::Amplitude => &AMPLITUDE,
        F::Period => &PERIOD,
        F::Pose => &POSE,
        F::Knots(_) | F::KnotTime(_) => &KNOTS,
        F::Start => &START_POSE,
        F::Waypoints(_) => &WAYPOINTS,
    }
}

/// The keys of each kind (`kind` first).
pub fn keys(kind: &str) -> &'static [Key] {
    match kind {
        "line" => &[KIND, START, HEADING, SPEED, STANDOFF_BEHIND, STANDOFF_LATERAL],
        "lemniscate" => &[KIND, CENTER, A, RATE, PHASE, STANDOFF_LATERAL],
        "figure_eight" => &[KIND, CENTER, A, B, RATE, PHASE, STANDOFF_LATERAL],
        "sinusoid" => &[KIND, START, HEADING, SPEED, AMPLITUDE, PERIOD, STANDOFF_LATERAL],
        "stationary" => &[KIND, POSE],
        "profile" => &[KIND, START_POSE, KNOTS, STANDOFF_LATERAL],
        "spline" => &[KIND, WAYPOINTS, SPLINE_SPEED, STANDOFF_LATERAL],
        _ => &[KIND, CENTER, RADIUS, CIRCLE_SPEED, START_ANGLE, CLOCKWISE, STANDOFF_BEHIND, STANDOFF_LATERAL],
    }
}

/// The point key whose first two values place the path of `kind` in the plane (its centre, its
/// start, its pose, or every waypoint of a spline): moving them by `(dx, dy)` moves the whole
/// path, which is what dragging the target on the page does.
pub fn anchor(kind: &str) -> &'static Key {
    match kind {
        "line" | "sinusoid" => &START,
        "stationary" => &POSE,
        "profile" => &START_POSE,
        "spline" => &WAYPOINTS,
        _ => &CENTER,
    }
}

/// Reads a reference table; `horizon` and `dt` (s) size a velocity profile's grid. With it, the
/// stand-off `[behind, lateral]` (m).
pub(crate) fn read(t: &Table<'_>, horizon: f64, dt: f64) -> Result<(Reference<f64>, [f64; 2]), InputError> {
    let kind = t.choice(&KIND)?;
    let r = read_kind(t, kind, horizon, dt)?;
    let standoff = [t.num(&STANDOFF_BEHIND)?, t.num(&STANDOFF_LATERAL)?];
    t.finish(keys(kind))?;
    Ok((r, standoff))
}

fn read_kind(t: &Table<'_>, kind: &str, horizon: f64, dt: f64) -> Result<Reference<f64>, InputError> {
    let a = |x| Ok(Reference::Analytic(x));
    match kind {
        "line" => {
            let [x0, y0] = t.point(&START)?;
            a(AnalyticTrajectory::Line(Line { x0, y0, heading: t.num(&HEADING)?, speed: t.num(&SPEED)? }))
        }
        "lemniscate" => {
            let [center_x, center_y] = t.point(&CENTER)?;
            a(AnalyticTrajectory::Lemniscate(Lemniscate {
                center_x,
                center_y,
                a: t.num(&A)?,
                rate: t.num(&RATE)?,
                phase: t.num(&PHASE)?,
            }))
        }
        "figure_eight" => {
            let [center_x, center_y] = t.point(&CENTER)?;
            a(AnalyticTrajectory::FigureEight(FigureEight {
                center_x,
                center_y,
                a: t.num(&A)?,
                b: t.num(&B)?,
                rate: t.num(&RATE)?,
                phase: t.num(&PHASE)?,
            }))
        }
        "sinusoid" => {
            let [x0, y0] = t.point(&START)?;
            a(AnalyticTrajectory::Sinusoid(Sinusoid {
                x0,
                y0,
                heading: t.num(&HEADING)?,
                speed: t.num(&SPEED)?,
                amplitude: t.num(&AMPLITUDE)?,
                period: t.num(&PERIOD)?,
            }))
        }
        "stationary" => {
            let [x, y, theta] = t.point(&POSE)?;
            a(AnalyticTrajectory::Stationary(Stationary { pose: Pose::new(x, y, theta) }))
        }
        "profile" => profile(t, horizon, dt),
        "spline" => spline(t),
        _ => {
            let [center_x, center_y] = t.point(&CENTER)?;
            a(AnalyticTrajectory::Circle(Circle {
                center_x,
                center_y,
                radius: t.num(&RADIUS)?,
                speed: t.num(&CIRCLE_SPEED)?,
                start_angle: t.num(&START_ANGLE)?,
                clockwise: t.boolean(&CLOCKWISE)?,
            }))
        }
    }
}

fn profile(t: &Table<'_>, horizon: f64, dt: f64) -> Result<Reference<f64>, InputError> {
    let [x, y, theta] = t.point(&START_POSE)?;
    if !t.has(KNOTS.name) {
        return Err(t.fail(KNOTS.name, format!("missing: expected {}", KNOTS.accepted())));
    }
    let knots: Vec<ProfileKnot<f64>> =
        t.points::<3>(&KNOTS)?.into_iter().map(|[t, v, w]| ProfileKnot { t, v, w }).collect();
    let grid_dt = dt.min(1e-3);
    if horizon / grid_dt > MAX_PROFILE_GRID {
        return Err(t.fail_here(format!(
            "a velocity profile over a {horizon} s horizon needs {:.3e} grid points of {grid_dt} s; at most \
             {MAX_PROFILE_GRID:e} are accepted (shorten simulation.horizon)",
            horizon / grid_dt
        )));
    }
    VelocityProfile::new(Pose::new(x, y, theta), knots, grid_dt, horizon)
        .map(Reference::Profile)
        .map_err(|e| core_error(t, &e))
}

fn spline(t: &Table<'_>) -> Result<Reference<f64>, InputError> {
    if !t.has(WAYPOINTS.name) {
        return Err(t.fail(WAYPOINTS.name, format!("missing: expected {}", WAYPOINTS.accepted())));
    }
    let pts = t.points::<2>(&WAYPOINTS)?.into_iter().map(|[x, y]| (x, y)).collect();
    SplinePath::new(pts, t.num(&SPLINE_SPEED)?).map(Reference::Spline).map_err(|e| core_error(t, &e))
}

/// A core error about the reference (`reference.knots[2].t`), at its key and entry.
fn core_error(t: &Table<'_>, e: &ScenarioError) -> InputError {
    let why = format!("{} is not accepted: expected {}", e.value, e.accepted);
    let Field::Reference(r) = e.field else { return t.fail_here(format!("{}: {why}", e.field)) };
    let key = key_of(r).name;
    let mut err = t.fail(key, why);
    err.path = t.key_path(&r.to_string());
    point_at_entry(t, key, r, &mut err);
    err
}

/// Moves `err` to the entry `r` names: `knots[2].t` is the first number of the third knot
/// (`[t, v_d, w_d]`), `waypoints[2]` a point.
#[cfg(feature = "hints")]
fn point_at_entry(t: &Table<'_>, key: &str, r: ReferenceField, err: &mut InputError) {
    let component = matches!(r, ReferenceField::KnotTime(_)).then_some(0);
    if let Some(at) = r.entry().and_then(|i| t.entry_offset(key, i, component)) {
        err.position = Some(crate::error::line_col(t.src.text, at));
    }
}

/// Without hints the error stays at the list.
#[cfg(not(feature = "hints"))]
fn point_at_entry(_: &Table<'_>, _: &str, _: ReferenceField, _: &mut InputError) {}
