//! Reference trajectories from `[reference]` (and `[sweep]`'s references).

use super::Check;
use crate::error::InputError;
use crate::schema::ReferenceSection;
use waylay_core::sim::{ProfileKnot, Reference, SplinePath, VelocityProfile};
use waylay_core::trajectory::{
    AnalyticTrajectory, Circle, FigureEight, Lemniscate, Line, Sinusoid, Stationary,
};
use waylay_core::Pose;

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
