//! `[heading]` (the desired-heading strategy, eqs. 9-18) and `[controller]` (the kinematic
//! controller, eqs. 19-23, tagged by `kind`). The parameters' names, units, defaults and ranges
//! are the core's specs (`waylay_core::spec`).

use crate::key::{choice, Key};
use crate::reader::Table;
use crate::InputError;
use waylay_core::{
    Controller, ControllerKind, Fallback, HeadingKind, HeadingStrategy, InterceptHeading, LineOfSight,
    ParamError, Parameters, ProportionalNavigation, PurePursuit, RateSource,
};

const STRATEGY: Key = choice("strategy", &HeadingKind::NAMES, "intercept", "\"reference\" (theta_r, eq. 9), \"line_of_sight\" (theta_TR, eq. 12), \"intercept\" (theta_TVR, eqs. 14-16), or the classical \"pure_pursuit\" and \"proportional_navigation\"");
const RATE: Key = choice(
    "rate",
    &["reference", "heading"],
    "reference",
    "the w_d fed to the controller: the reference's (the paper) or the desired heading's own rate",
);
const FALLBACK: Key = choice(
    "fallback",
    &Fallback::NAMES,
    "line_of_sight",
    "theta_TVR's course when eq. 15 has no solution: the line of sight, or the asin argument clipped to +-1 (the largest lead, continuous)",
);
const KIND: Key = choice("kind", &ControllerKind::NAMES, "sliding_mode", "the kinematic controller");
const LAMBDA2_MODE: Key = choice(
    "lambda2_mode",
    &["fixed", "state_dependent"],
    "fixed",
    "\"fixed\" lambda2 with the guard, or the paper's lambda2 = lambda3 kappa / (|x_e| + 1)",
);

/// The keys of `[heading]`.
pub fn heading_keys() -> Vec<Key> {
    let mut keys = vec![STRATEGY, RATE, FALLBACK];
    keys.extend(InterceptHeading::<f64>::SPECS.iter().map(Key::of_param));
    keys.extend(PurePursuit::<f64>::SPECS.iter().map(Key::of_param));
    keys.extend(ProportionalNavigation::<f64>::SPECS.iter().map(Key::of_param));
    keys
}

/// The keys of `[controller]` for `kind`.
pub fn controller_keys(kind: ControllerKind) -> Vec<Key> {
    let mut keys = vec![KIND];
    if kind == ControllerKind::SlidingMode {
        keys.push(LAMBDA2_MODE);
    }
    keys.extend(kind.specs().iter().map(Key::of_param));
    keys
}

/// The heading parameters of the file, to build any strategy with them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingParams {
    /// `v_min` of eq. 15 (m/s).
    pub min_speed: f64,
    /// A fixed interceptor speed (m/s).
    pub nominal_speed: Option<f64>,
    /// The blend radius (m) if the file gives one (0 for none); else each strategy's default.
    pub blend_radius: Option<f64>,
    /// The interception heading's course when no interception exists.
    pub fallback: Fallback,
    /// Pure pursuit's lookahead (m) and horizon (s).
    pub pure_pursuit: PurePursuit<f64>,
    /// Proportional navigation's constant `N`.
    pub navigation_constant: f64,
}

impl HeadingParams {
    /// The strategy of `kind` with these parameters.
    pub fn strategy(&self, kind: HeadingKind) -> HeadingStrategy<f64> {
        let blend = |default: Option<f64>| match self.blend_radius {
            Some(r) if r > 0.0 => Some(r),
            Some(_) => None,
            None => default,
        };
        match kind {
            HeadingKind::Reference => HeadingStrategy::Reference,
            HeadingKind::LineOfSight => {
                HeadingStrategy::LineOfSight(LineOfSight { blend_radius: blend(None) })
            }
            HeadingKind::Intercept => {
                let d = InterceptHeading::<f64>::default();
                HeadingStrategy::Intercept(InterceptHeading {
                    min_speed: self.min_speed,
                    nominal_speed: self.nominal_speed,
                    blend_radius: blend(d.blend_radius),
                    fallback: self.fallback,
                })
            }
            HeadingKind::PurePursuit => HeadingStrategy::PurePursuit(PurePursuit {
                blend_radius: blend(PurePursuit::<f64>::default().blend_radius),
                ..self.pure_pursuit
            }),
            HeadingKind::ProportionalNavigation => {
                let d = ProportionalNavigation::<f64>::default();
                HeadingStrategy::ProportionalNavigation(ProportionalNavigation::new(
                    self.navigation_constant,
                    blend(d.blend_radius),
                ))
            }
        }
    }
}

/// The `[heading]` keys only one strategy reads, with it: elsewhere a file that gives one is
/// refused ("has no effect unless strategy = ..."), and the playground drops them when it
/// switches the strategy.
pub const EXCLUSIVE: &[(&str, HeadingKind)] = &[
    ("lookahead", HeadingKind::PurePursuit),
    ("horizon", HeadingKind::PurePursuit),
    ("navigation_constant", HeadingKind::ProportionalNavigation),
];

/// What `[heading]` says.
pub(crate) struct Heading {
    pub(crate) kind: HeadingKind,
    pub(crate) params: HeadingParams,
    pub(crate) rate: RateSource,
}

pub(crate) fn read_heading(t: &Table<'_>) -> Result<Heading, InputError> {
    let kind = HeadingKind::from_name(t.choice(&STRATEGY)?).unwrap_or(HeadingKind::Intercept);
    let rate = match t.choice(&RATE)? {
        "heading" => RateSource::Heading,
        _ => RateSource::Reference,
    };
    let keys = heading_keys();
    let key = |name: &str| keys.iter().find(|k| k.name == name).copied();
    let (Some(min), Some(nominal), Some(blend), Some(lookahead), Some(horizon), Some(n)) = (
        key("min_speed"),
        key("nominal_speed"),
        key("blend_radius"),
        key("lookahead"),
        key("horizon"),
        key("navigation_constant"),
    ) else {
        return Err(t.fail_here("the heading's specs lack a parameter"));
    };
    let fallback = if t.choice(&FALLBACK)? == "clip" { Fallback::Clip } else { Fallback::LineOfSight };
    let pp = PurePursuit::<f64>::default();
    let mut params = HeadingParams {
        min_speed: t.num(&min)?,
        nominal_speed: t.opt_num(&nominal)?,
        blend_radius: t.opt_num(&blend)?,
        fallback,
        pure_pursuit: pp,
        navigation_constant: ProportionalNavigation::<f64>::default().constant,
    };
    if kind == HeadingKind::PurePursuit {
        params.pure_pursuit.lookahead = t.num(&lookahead)?;
        params.pure_pursuit.horizon = t.num(&horizon)?;
    }
    if kind == HeadingKind::ProportionalNavigation {
        params.navigation_constant = t.num(&n)?;
    }
    for (name, owner) in EXCLUSIVE.iter().filter(|(_, owner)| *owner != kind) {
        if let Some(k) = key(name) {
            t.forbid(&k, &format!("unless strategy = \"{}\"", owner.name()))?;
        }
    }
    if rate == RateSource::Heading
        && kind == HeadingKind::LineOfSight
        && params.strategy(kind) == HeadingStrategy::line_of_sight()
    {
        return Err(t.fail(
            RATE.name,
            "\"heading\" is not accepted: expected \"reference\" for line_of_sight without a blend_radius: the rate of \
             theta_TR is unbounded as the robot reaches the target (set heading.blend_radius > 0 to feed the heading's rate)",
        ));
    }
    t.finish(&keys)?;
    Ok(Heading { kind, params, rate })
}

pub(crate) fn read_controller(t: &Table<'_>) -> Result<Controller<f64>, InputError> {
    let kind = ControllerKind::from_name(t.choice(&KIND)?).unwrap_or(ControllerKind::SlidingMode);
    if kind == ControllerKind::Mpc && !cfg!(feature = "mpc") {
        return Err(t.fail(
            KIND.name,
            "\"mpc\" is not available in this build (no QP solver here, as in the browser): run it with the command line",
        ));
    }
    let keys = controller_keys(kind);
    let mut c = Controller::of_kind(kind);
    let state_dependent =
        kind == ControllerKind::SlidingMode && t.choice(&LAMBDA2_MODE)? == "state_dependent";
    for key in keys.iter().filter(|k| k.name != KIND.name && k.name != LAMBDA2_MODE.name) {
        let applies = match key.name {
            "lambda2" => !state_dependent,
            "kappa" => state_dependent,
            _ => true,
        };
        if !applies {
            let mode = if state_dependent { "state_dependent" } else { "fixed" };
            t.forbid(key, &format!("with lambda2_mode = \"{mode}\""))?;
            continue;
        }
        let value = match (key.name, t.opt_num(key)?) {
            (_, Some(v)) => v,
            ("d", None) => match c.param("b") {
                Some(b) => b,
                None => continue,
            },
            (_, None) => match key.default {
                crate::key::Dv::Num(v) => v,
                _ => continue,
            },
        };
        c.set_param(key.name, value).map_err(|e| t.fail(key.name, e.to_string()))?;
    }
    c.check().map_err(|e| match e {
        ParamError::OutOfRange { name, value, accepted } => {
            t.fail(name, format!("{} is not accepted: expected {accepted}", waylay_core::spec::Num(value)))
        }
        other => t.fail_here(other.to_string()),
    })?;
    t.finish(&keys)?;
    Ok(c)
}
