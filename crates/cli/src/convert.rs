//! Reading a scenario file and turning it into validated core types. Every bad value is rejected
//! here, before anything runs, with the file, line, column, key path, value and what is accepted.

use crate::error::{CliError, CliResult, InputError};
use crate::locate::{line_col, locate};
use crate::schema::*;
use std::path::{Path, PathBuf};
use waylay_core::sim::{
    CommandBound, Disturbance, Limits, Noise, PlantKind, ProfileKnot, Reference, Scenario, SplinePath,
    Thresholds, VelocityProfile,
};
use waylay_core::trajectory::{
    AnalyticTrajectory, Circle, FigureEight, Lemniscate, Line, Sinusoid, Stationary,
};
use waylay_core::tune::{Aggregate, GainObjective, TunedParam};
use waylay_core::{
    Backstepping, Controller, HeadingStrategy, InterceptHeading, Kanayama, KinematicController, Lambda2,
    LineOfSight, Pose, RateSource, RobotParams, ShuntingModel, SlidingMode, Velocity, VelocityLoop,
};

/// The largest trace a run may record (rows): at about 500 bytes a row, 1 GB.
pub const MAX_TRACE_ROWS: f64 = 2e6;

/// A scenario file, read and validated.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// Where it came from.
    pub path: PathBuf,
    /// Its text.
    pub source: String,
    /// The raw file with every default filled in.
    pub file: ScenarioFile,
    /// The core scenario.
    pub scenario: Scenario<f64>,
}

impl Loaded {
    /// The scenario's display name: its `name`, or the file stem.
    pub fn title(&self) -> String {
        if self.file.name.is_empty() {
            self.path.file_stem().map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned())
        } else {
            self.file.name.clone()
        }
    }

    /// An input error at `path` in this file.
    pub fn error(&self, path: &str, message: impl Into<String>) -> CliError {
        error_at(&self.path, &self.source, path, message).into()
    }
}

fn error_at(file: &Path, src: &str, path: &str, message: impl Into<String>) -> InputError {
    InputError {
        file: file.display().to_string(),
        position: locate(src, path).map(|o| line_col(src, o)),
        path: path.to_string(),
        message: message.into(),
    }
}

/// Reads, parses and validates a scenario file.
pub fn load(path: &Path) -> CliResult<Loaded> {
    let source = std::fs::read_to_string(path)
        .map_err(|e| CliError::Input(format!("{}: cannot read the scenario: {e}", path.display())))?;
    load_str(path, source)
}

/// Parses and validates scenario text (`path` names it in errors).
pub fn load_str(path: &Path, source: String) -> CliResult<Loaded> {
    let file: ScenarioFile = toml::from_str(&source).map_err(|e| {
        let position = e.span().map(|s| line_col(&source, s.start));
        InputError {
            file: path.display().to_string(),
            position,
            path: e.span().and_then(|s| crate::locate::path_at(&source, s.start)).unwrap_or_default(),
            message: e.message().trim().replace('\n', " "),
        }
    })?;
    let scenario = build(path, &source, &file)?;
    Ok(Loaded { path: path.to_path_buf(), source, file, scenario })
}

pub(crate) struct Check<'a> {
    pub(crate) path: &'a Path,
    pub(crate) src: &'a str,
}

impl Check<'_> {
    pub(crate) fn fail(&self, key: &str, value: impl std::fmt::Display, accepted: &str) -> InputError {
        error_at(self.path, self.src, key, format!("{value} is not accepted: expected {accepted}"))
    }
    fn positive(&self, key: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "a finite number > 0"))
        }
    }
    fn non_negative(&self, key: &str, v: f64) -> Result<(), InputError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, v, "a finite number >= 0"))
        }
    }
    fn finite(&self, key: &str, v: &[f64]) -> Result<(), InputError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.fail(key, format!("{v:?}"), "finite numbers"))
        }
    }
}

fn controller_of(c: &Check<'_>, section: &ControllerSection) -> Result<Controller<f64>, InputError> {
    Ok(match *section {
        ControllerSection::SlidingMode {
            g1,
            g2,
            phi,
            lambda1,
            lambda2,
            lambda3,
            lambda2_mode,
            kappa,
            singularity_margin,
        } => {
            let lambda2 = match lambda2_mode {
                Lambda2Mode::Fixed => Lambda2::Fixed(lambda2),
                Lambda2Mode::StateDependent => {
                    if !(0.0..=1.0).contains(&kappa) {
                        return Err(c.fail("controller.kappa", kappa, "a number in [0, 1]"));
                    }
                    Lambda2::StateDependent { kappa }
                }
            };
            for (k, v) in [("g1", g1), ("g2", g2), ("lambda2", lambda2_value(lambda2))] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            for (k, v) in [
                ("phi", phi),
                ("lambda1", lambda1),
                ("lambda3", lambda3),
                ("singularity_margin", singularity_margin),
            ] {
                c.positive(&format!("controller.{k}"), v)?;
            }
            Controller::SlidingMode(SlidingMode {
                phi,
                lambda1,
                lambda2,
                lambda3,
                g1,
                g2,
                singularity_margin,
            })
        }
        ControllerSection::Backstepping { k1, k2, k3, a, b, d } => {
            let d = d.unwrap_or(b);
            for (k, v) in [("k1", k1), ("k2", k2), ("k3", k3), ("a", a)] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            c.positive("controller.b", b)?;
            c.positive("controller.d", d)?;
            Controller::Backstepping(Backstepping {
                k1,
                k2,
                k3,
                shunting: ShuntingModel { a, b, d },
                v_x: 0.0,
            })
        }
        ControllerSection::Kanayama { kx, ky, ktheta } => {
            for (k, v) in [("kx", kx), ("ky", ky), ("ktheta", ktheta)] {
                c.non_negative(&format!("controller.{k}"), v)?;
            }
            Controller::Kanayama(Kanayama { kx, ky, ktheta })
        }
    })
}

fn lambda2_value(l: Lambda2<f64>) -> f64 {
    match l {
        Lambda2::Fixed(v) => v,
        Lambda2::StateDependent { .. } => 0.0,
    }
}

/// The controller of a `[controller]` section (validated).
pub fn controller(path: &Path, src: &str, section: &ControllerSection) -> CliResult<Controller<f64>> {
    Ok(controller_of(&Check { path, src }, section)?)
}

/// The core strategy of a `[heading]` section with `strategy` in place of its own.
pub fn strategy(h: &HeadingSection, name: StrategyName) -> HeadingStrategy<f64> {
    let blend = |default: Option<f64>| match h.blend_radius {
        Some(r) if r > 0.0 => Some(r),
        Some(_) => None,
        None => default,
    };
    match name {
        StrategyName::Reference => HeadingStrategy::Reference,
        StrategyName::LineOfSight => HeadingStrategy::LineOfSight(LineOfSight { blend_radius: blend(None) }),
        StrategyName::Intercept => HeadingStrategy::Intercept(InterceptHeading {
            min_speed: h.min_speed,
            nominal_speed: h.nominal_speed,
            blend_radius: blend(Some(0.05)),
        }),
    }
}

pub(crate) fn reference(
    c: &Check<'_>,
    r: &ReferenceSection,
    horizon: f64,
    dt: f64,
) -> Result<Reference<f64>, InputError> {
    let a = |t| Reference::Analytic(t);
    Ok(match r {
        ReferenceSection::Circle { center, radius, speed, start_angle, clockwise } => {
            c.finite("reference.center", center)?;
            c.positive("reference.radius", *radius)?;
            c.finite("reference.speed", &[*speed, *start_angle])?;
            a(AnalyticTrajectory::Circle(Circle {
                center_x: center[0],
                center_y: center[1],
                radius: *radius,
                speed: *speed,
                start_angle: *start_angle,
                clockwise: *clockwise,
            }))
        }
        ReferenceSection::Line { start, heading, speed } => {
            c.finite("reference.start", start)?;
            c.finite("reference.speed", &[*heading, *speed])?;
            a(AnalyticTrajectory::Line(Line { x0: start[0], y0: start[1], heading: *heading, speed: *speed }))
        }
        ReferenceSection::Lemniscate { center, a: half, rate, phase } => {
            c.finite("reference.center", center)?;
            c.positive("reference.a", *half)?;
            c.finite("reference.rate", &[*rate, *phase])?;
            a(AnalyticTrajectory::Lemniscate(Lemniscate {
                center_x: center[0],
                center_y: center[1],
                a: *half,
                rate: *rate,
                phase: *phase,
            }))
        }
        ReferenceSection::FigureEight { center, a: half, b, rate, phase } => {
            c.finite("reference.center", center)?;
            c.positive("reference.a", *half)?;
            c.positive("reference.b", *b)?;
            c.finite("reference.rate", &[*rate, *phase])?;
            a(AnalyticTrajectory::FigureEight(FigureEight {
                center_x: center[0],
                center_y: center[1],
                a: *half,
                b: *b,
                rate: *rate,
                phase: *phase,
            }))
        }
        ReferenceSection::Sinusoid { start, heading, speed, amplitude, period } => {
            c.finite("reference.start", start)?;
            c.finite("reference.speed", &[*heading, *speed, *amplitude])?;
            c.positive("reference.period", *period)?;
            a(AnalyticTrajectory::Sinusoid(Sinusoid {
                x0: start[0],
                y0: start[1],
                heading: *heading,
                speed: *speed,
                amplitude: *amplitude,
                period: *period,
            }))
        }
        ReferenceSection::Stationary { pose } => {
            c.finite("reference.pose", pose)?;
            a(AnalyticTrajectory::Stationary(Stationary { pose: Pose::new(pose[0], pose[1], pose[2]) }))
        }
        ReferenceSection::Profile { start, knots } => {
            c.finite("reference.start", start)?;
            let knots = knots.iter().map(|k| ProfileKnot { t: k[0], v: k[1], w: k[2] }).collect();
            let p =
                VelocityProfile::new(Pose::new(start[0], start[1], start[2]), knots, dt.min(1e-3), horizon)
                    .map_err(|e| c.fail(&e.field, e.value, &e.accepted))?;
            Reference::Profile(p)
        }
        ReferenceSection::Spline { waypoints, speed } => {
            let pts = waypoints.iter().map(|w| (w[0], w[1])).collect();
            Reference::Spline(
                SplinePath::new(pts, *speed).map_err(|e| c.fail(&e.field, e.value, &e.accepted))?,
            )
        }
    })
}

fn build(path: &Path, src: &str, f: &ScenarioFile) -> Result<Scenario<f64>, InputError> {
    let c = Check { path, src };
    let r = &f.robot;
    let sim = &f.simulation;
    c.positive("simulation.dt", sim.dt)?;
    c.positive("simulation.horizon", sim.horizon)?;
    if sim.dt > sim.horizon {
        return Err(c.fail("simulation.dt", sim.dt, &format!("at most the horizon ({} s)", sim.horizon)));
    }
    if sim.control_every == 0 {
        return Err(c.fail("simulation.control_every", 0, "an integer >= 1"));
    }
    if sim.trace_decimation == 0 {
        return Err(c.fail("simulation.trace_decimation", 0, "an integer >= 1"));
    }
    let rows = sim.horizon / sim.dt / sim.trace_decimation as f64;
    if rows > MAX_TRACE_ROWS {
        return Err(c.fail(
            "simulation.horizon",
            sim.horizon,
            &format!(
                "a horizon whose trace fits in {MAX_TRACE_ROWS:e} rows (here {rows:.3e} rows of dt = {} s every {} steps; \
                 raise simulation.trace_decimation or shorten the horizon)",
                sim.dt, sim.trace_decimation
            ),
        ));
    }
    for (k, v) in [
        ("robot.half_track", r.half_track),
        ("robot.wheel_radius", r.wheel_radius),
        ("robot.mass", r.mass),
        ("robot.inertia", r.inertia),
    ] {
        c.positive(k, v)?;
    }
    let platform_mass = r.platform_mass.unwrap_or(r.mass);
    if !(platform_mass > 0.0 && platform_mass <= r.mass) {
        return Err(c.fail(
            "robot.platform_mass",
            platform_mass,
            &format!("0 < platform_mass <= mass ({} kg)", r.mass),
        ));
    }
    c.non_negative("robot.wheel_inertia", r.wheel_inertia)?;
    c.finite("robot.com_offset", &[r.com_offset])?;
    if let Some(t) = r.torque_limit {
        c.positive("robot.torque_limit", t)?;
    }
    if let Some(w) = r.wheel_speed_limit {
        c.positive("robot.wheel_speed_limit", w)?;
    }
    c.finite("robot.initial_pose", &r.initial_pose)?;
    c.finite("robot.initial_velocity", &r.initial_velocity)?;
    let p = &f.plant;
    for (k, v) in [
        ("plant.velocity_gain", p.velocity_gain),
        ("plant.mass_scale", p.mass_scale),
        ("plant.inertia_scale", p.inertia_scale),
        ("plant.wheel_radius_scale", p.wheel_radius_scale),
    ] {
        c.positive(k, v)?;
    }
    for (k, v) in [("plant.velocity_gain_v", p.velocity_gain_v), ("plant.velocity_gain_w", p.velocity_gain_w)]
    {
        if let Some(v) = v {
            c.positive(k, v)?;
        }
    }
    for (k, v) in [
        ("plant.noise_position_std", p.noise_position_std),
        ("plant.noise_heading_std", p.noise_heading_std),
        ("plant.disturbance_std", p.disturbance_std),
    ] {
        c.non_negative(k, v)?;
    }
    c.finite("plant.disturbance_right", &[p.disturbance_right, p.disturbance_left])?;
    let h = &f.heading;
    c.positive("heading.min_speed", h.min_speed)?;
    if let Some(v) = h.nominal_speed {
        c.positive("heading.nominal_speed", v)?;
    }
    if let Some(b) = h.blend_radius {
        c.non_negative("heading.blend_radius", b)?;
    }
    let strat = strategy(h, h.strategy);
    if h.rate == RateName::Heading {
        if let HeadingStrategy::LineOfSight(LineOfSight { blend_radius: None }) = strat {
            return Err(c.fail(
                "heading.rate",
                "\"heading\"",
                "\"reference\" for line_of_sight without a blend_radius: the rate of theta_TR is unbounded as the \
                 robot reaches the target (set heading.blend_radius > 0 to feed the heading's rate)",
            ));
        }
    }
    let controller = controller_of(&c, &f.controller)?;
    for (k, v) in [
        ("metrics.position_threshold", f.metrics.position_threshold),
        ("metrics.heading_threshold", f.metrics.heading_threshold),
        ("metrics.reach_radius", f.metrics.reach_radius),
    ] {
        c.positive(k, v)?;
    }
    check_tune(&c, f, &controller)?;
    let model = RobotParams {
        half_track: r.half_track,
        wheel_radius: r.wheel_radius,
        mass: r.mass,
        platform_mass,
        inertia: r.inertia,
        wheel_inertia: r.wheel_inertia,
        com_offset: r.com_offset,
    };
    let plant = RobotParams {
        mass: model.mass * p.mass_scale,
        platform_mass: model.platform_mass * p.mass_scale,
        inertia: model.inertia * p.inertia_scale,
        wheel_radius: model.wheel_radius * p.wheel_radius_scale,
        ..model
    };
    let command_bound = match (sim.command_bound_v, sim.command_bound_w) {
        (None, None) => None,
        (v, w) => {
            let v = v.unwrap_or(f64::MAX);
            let w = w.unwrap_or(f64::MAX);
            c.positive("simulation.command_bound_v", v)?;
            c.positive("simulation.command_bound_w", w)?;
            Some(CommandBound { v, w })
        }
    };
    let scenario = Scenario {
        model,
        plant,
        plant_kind: match p.model {
            PlantModel::Dynamic => PlantKind::Dynamic,
            PlantModel::Kinematic => PlantKind::Kinematic,
        },
        velocity_loop: VelocityLoop {
            k_v: p.velocity_gain_v.unwrap_or(p.velocity_gain),
            k_w: p.velocity_gain_w.unwrap_or(p.velocity_gain),
        },
        limits: Limits { torque: r.torque_limit, wheel_speed: r.wheel_speed_limit },
        initial_pose: Pose::new(r.initial_pose[0], r.initial_pose[1], r.initial_pose[2]),
        initial_velocity: Velocity::new(r.initial_velocity[0], r.initial_velocity[1]),
        reference: reference(&c, &f.reference, sim.horizon, sim.dt)?,
        strategy: strat,
        controller,
        rate_source: match h.rate {
            RateName::Reference => RateSource::Reference,
            RateName::Heading => RateSource::Heading,
        },
        dt: sim.dt,
        horizon: sim.horizon,
        control_every: sim.control_every,
        noise: (p.noise_position_std > 0.0 || p.noise_heading_std > 0.0).then_some(Noise {
            position: p.noise_position_std,
            heading: p.noise_heading_std,
            seed: p.noise_seed,
        }),
        disturbance: match p.disturbance {
            DisturbanceKind::None => Disturbance::None,
            DisturbanceKind::Constant => {
                Disturbance::Constant { right: p.disturbance_right, left: p.disturbance_left }
            }
            DisturbanceKind::Random => {
                Disturbance::Random { std: p.disturbance_std, seed: p.disturbance_seed }
            }
        },
        command_bound,
        thresholds: Thresholds {
            position: f.metrics.position_threshold,
            heading: f.metrics.heading_threshold,
            reach_radius: f.metrics.reach_radius,
        },
    };
    // The core's own check is the last net; its field names follow the file's.
    scenario.check().map_err(|e| c.fail(&e.field, e.value, &e.accepted))?;
    Ok(scenario)
}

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

fn check_tune(c: &Check<'_>, f: &ScenarioFile, controller: &Controller<f64>) -> Result<(), InputError> {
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
