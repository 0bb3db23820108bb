//! The whole core `Scenario` from a scenario file.

use super::control::controller_of;
use super::trajectory::reference;
use super::tune::check_tune;
use super::{Check, MAX_TRACE_ROWS};
use crate::error::InputError;
use crate::schema::*;
use std::path::Path;
use waylay_core::sim::{CommandBound, Disturbance, Limits, Noise, PlantKind, Scenario, Thresholds};
use waylay_core::{HeadingStrategy, LineOfSight, Pose, RateSource, RobotParams, Velocity, VelocityLoop};

pub(super) fn build(path: &Path, src: &str, f: &ScenarioFile) -> Result<Scenario<f64>, InputError> {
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
    let strat = super::strategy(h, h.strategy);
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
