//! `[simulation]` (step, horizon, control period, command bounds, trace) and `[metrics]`
//! (the thresholds of convergence and reach; docs/CONVENTIONS.md, convention 6).

use crate::key::{int, num, opt_num, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::closed_loop::{CommandBound, Thresholds};
use waylay_core::sim::MAX_STEPS;
use waylay_core::spec::Num;
use waylay_core::{paper, Accepted};

/// The largest trace a run may record (rows of about 500 bytes: half a gigabyte).
pub const MAX_TRACE_ROWS: f64 = 1e6;

pub(crate) const DT: Key =
    num("dt", "s", paper::STEP_S, Accepted::Positive, "RK4 step (docs/CONVENTIONS.md, convention 2)");
pub(crate) const HORIZON: Key = num("horizon", "s", paper::HORIZON_S, Accepted::Positive, "length of a run");
pub(crate) const CONTROL_EVERY: Key =
    int("control_every", 1, 1, 1_000_000, "the controller runs every this many steps and its output is held");
pub(crate) const COMMAND_BOUND_V: Key =
    opt_num("command_bound_v", "m/s", Accepted::Magnitude, "a run whose |v_c| exceeds this fails");
pub(crate) const COMMAND_BOUND_W: Key =
    opt_num("command_bound_w", "rad/s", Accepted::Magnitude, "a run whose |w_c| exceeds this fails");
const TRACE_DECIMATION: Key =
    int("trace_decimation", 10, 1, 1_000_000_000, "keep every this many steps in trace.csv");

/// The keys of `[simulation]`.
pub const SIMULATION_KEYS: &[Key] =
    &[DT, HORIZON, CONTROL_EVERY, COMMAND_BOUND_V, COMMAND_BOUND_W, TRACE_DECIMATION];

pub(crate) const POSITION: Key = num(
    "position_threshold",
    "m",
    Thresholds::<f64>::DEFAULT.position,
    Accepted::Magnitude,
    "|x_e|, |y_e| at most this count as converged",
);
pub(crate) const HEADING: Key = num(
    "heading_threshold",
    "rad",
    Thresholds::<f64>::DEFAULT.heading,
    Accepted::Magnitude,
    "|theta_e| at most this counts as converged",
);
pub(crate) const REACH: Key = num(
    "reach_radius",
    "m",
    Thresholds::<f64>::DEFAULT.reach_radius,
    Accepted::Magnitude,
    "distance at which the target counts as reached",
);

/// The keys of `[metrics]`.
pub const METRICS_KEYS: &[Key] = &[POSITION, HEADING, REACH];

/// What `[simulation]` says.
pub(crate) struct Run {
    pub(crate) dt: f64,
    pub(crate) horizon: f64,
    pub(crate) control_every: u32,
    pub(crate) command_bound: Option<CommandBound<f64>>,
    pub(crate) trace_decimation: usize,
}

pub(crate) fn read_simulation(t: &Table<'_>) -> Result<Run, InputError> {
    let (dt, horizon) = (t.num(&DT)?, t.num(&HORIZON)?);
    let trace_decimation = t.size(&TRACE_DECIMATION)?;
    if let Some(e) = span_error(t, dt, horizon, trace_decimation) {
        return Err(e);
    }
    let control_every = u32::try_from(t.int(&CONTROL_EVERY)?).map_err(|_| t.fail_here("control_every"))?;
    let command_bound = match (t.opt_num(&COMMAND_BOUND_V)?, t.opt_num(&COMMAND_BOUND_W)?) {
        (None, None) => None,
        (v, w) => Some(CommandBound { v: v.unwrap_or(f64::MAX), w: w.unwrap_or(f64::MAX) }),
    };
    t.finish(SIMULATION_KEYS)?;
    Ok(Run { dt, horizon, control_every, command_bound, trace_decimation })
}

pub(crate) fn read_metrics(t: &Table<'_>) -> Result<Thresholds<f64>, InputError> {
    let th =
        Thresholds { position: t.num(&POSITION)?, heading: t.num(&HEADING)?, reach_radius: t.num(&REACH)? };
    t.finish(METRICS_KEYS)?;
    Ok(th)
}

/// dt and the horizon checked together: a step longer than the run, too many steps, a trace too
/// long. The message names the one the file writes, at its value, not the one left at its
/// default (dt for a step longer than the run, the horizon otherwise, when the file writes both).
#[cfg(feature = "hints")]
fn span_error(t: &Table<'_>, dt: f64, horizon: f64, trace_decimation: usize) -> Option<InputError> {
    let (h, d) = (Num(horizon), Num(dt));
    if dt > horizon {
        return Some(if t.has(DT.name) || !t.has(HORIZON.name) {
            t.fail(DT.name, format!("{d} is not accepted: expected at most the horizon ({h} s)"))
        } else {
            t.fail(HORIZON.name, format!("{h} is not accepted: expected at least dt ({d} s)"))
        });
    }
    let written = if t.has(HORIZON.name) || !t.has(DT.name) { &HORIZON } else { &DT };
    let shown = if written.name == DT.name { d } else { h };
    let steps = horizon / dt;
    if steps > MAX_STEPS {
        let why =
            format!("expected at most {MAX_STEPS:e} steps (here {steps:.3e} steps of {d} s over {h} s)");
        return Some(t.fail(written.name, format!("{shown} is not accepted: {why}")));
    }
    let rows = steps / trace_decimation as f64;
    (rows > MAX_TRACE_ROWS).then(|| {
        t.fail(
            written.name,
            format!(
                "{shown} is not accepted: expected a run whose trace fits in {MAX_TRACE_ROWS:e} rows (here \
                 {rows:.3e} rows of dt = {d} s every {trace_decimation} steps over {h} s; raise \
                 simulation.trace_decimation or shorten the horizon)"
            ),
        )
    })
}

/// dt and the horizon checked together, each limit at its own key.
#[cfg(not(feature = "hints"))]
fn span_error(t: &Table<'_>, dt: f64, horizon: f64, trace_decimation: usize) -> Option<InputError> {
    let (h, d) = (Num(horizon), Num(dt));
    if dt > horizon {
        return Some(t.fail(DT.name, format!("{d} is not accepted: expected at most the horizon ({h} s)")));
    }
    let steps = horizon / dt;
    if steps > MAX_STEPS {
        let why = format!("expected at most {MAX_STEPS:e} steps of dt = {d} s (here {steps:.3e})");
        return Some(t.fail(HORIZON.name, format!("{h} is not accepted: {why}")));
    }
    let rows = steps / trace_decimation as f64;
    (rows > MAX_TRACE_ROWS).then(|| {
        t.fail(
            HORIZON.name,
            format!(
                "{h} is not accepted: expected a horizon whose trace fits in {MAX_TRACE_ROWS:e} rows (here \
                 {rows:.3e} rows of dt = {d} s every {trace_decimation} steps; raise simulation.trace_decimation \
                 or shorten the horizon)"
            ),
        )
    })
}
