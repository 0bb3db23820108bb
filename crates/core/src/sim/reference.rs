//! Every reference trajectory the simulator knows.

use super::{Field, ReferenceField, ScenarioError, SplinePath, VelocityProfile};
use crate::trajectory::{AnalyticTrajectory, Trajectory};
use crate::{Accepted, Real, TargetState};

/// A reference trajectory: analytic (no_std) or one that needs allocation.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference<T> {
    /// Circle, line, lemniscate, figure-eight, sinusoid or a stationary point.
    Analytic(AnalyticTrajectory<T>),
    /// A target driven by `(v_d(t), w_d(t))` profiles.
    Profile(VelocityProfile<T>),
    /// A cubic spline through waypoints at a constant speed.
    Spline(SplinePath<T>),
}

impl<T: Real> Trajectory<T> for Reference<T> {
    // Always inlined into the step (but for the playground's size-built modules): its call
    // cost a paper run 0.10 M instructions (callgrind on `one_run`).
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    fn sample(&self, t: T) -> TargetState<T> {
        match self {
            Self::Analytic(a) => a.sample(t),
            Self::Profile(p) => p.sample(t),
            Self::Spline(s) => s.sample(t),
        }
    }
}

/// Parameters of a trajectory with their values, as a check names them.
type Values<'a, T> = &'a [(ReferenceField, T)];

impl<T: Real> Reference<T> {
    /// A short name of the kind (`circle`, `line`, ..., `profile`, `spline`).
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Analytic(a) => match a {
                AnalyticTrajectory::Circle(_) => "circle",
                AnalyticTrajectory::Line(_) => "line",
                AnalyticTrajectory::Lemniscate(_) => "lemniscate",
                AnalyticTrajectory::FigureEight(_) => "figure_eight",
                AnalyticTrajectory::Sinusoid(_) => "sinusoid",
                AnalyticTrajectory::Stationary(_) => "stationary",
            },
            Self::Profile(_) => "profile",
            Self::Spline(_) => "spline",
        }
    }

    /// The speed (m/s) when it is the same all along the path: circles and lines.
    pub fn constant_speed(&self) -> Option<T> {
        match self {
            Self::Analytic(AnalyticTrajectory::Circle(c)) => Some(c.speed),
            Self::Analytic(AnalyticTrajectory::Line(l)) => Some(l.speed),
            _ => None,
        }
    }

    /// Checks the parameters: each in `[-1e6, 1e6]`, and a length, a radius or a period in
    /// `[1e-6, 1e6]` ([`Accepted`]'s physical magnitudes). A profile
    /// and a spline are checked when built.
    pub fn check(&self) -> Result<(), ScenarioError> {
        use AnalyticTrajectory as A;
        use ReferenceField as F;
        let Self::Analytic(path) = self else { return Ok(()) };
        let (signed, magnitudes): (Values<'_, T>, Values<'_, T>) = match path {
            A::Circle(c) => (
                &[
                    (F::CenterX, c.center_x),
                    (F::CenterY, c.center_y),
                    (F::Speed, c.speed),
                    (F::StartAngle, c.start_angle),
                ],
                &[(F::Radius, c.radius)],
            ),
            A::Line(l) => {
                (&[(F::X0, l.x0), (F::Y0, l.y0), (F::Heading, l.heading), (F::Speed, l.speed)], &[])
            }
            A::Lemniscate(l) => (
                &[(F::CenterX, l.center_x), (F::CenterY, l.center_y), (F::Rate, l.rate), (F::Phase, l.phase)],
                &[(F::A, l.a)],
            ),
            A::FigureEight(f) => (
                &[(F::CenterX, f.center_x), (F::CenterY, f.center_y), (F::Rate, f.rate), (F::Phase, f.phase)],
                &[(F::A, f.a), (F::B, f.b)],
            ),
            A::Sinusoid(s) => (
                &[
                    (F::X0, s.x0),
                    (F::Y0, s.y0),
                    (F::Heading, s.heading),
                    (F::Speed, s.speed),
                    (F::Amplitude, s.amplitude),
                ],
                &[(F::Period, s.period)],
            ),
            A::Stationary(s) => {
                let pose = [s.pose.x, s.pose.y, s.pose.theta].map(Real::to_f64);
                return super::error::signed_magnitudes(Field::Reference(F::Pose), &pose);
            }
        };
        let first_not = |values: Values<'_, T>, accepted: Accepted| {
            let (f, x) = values.iter().find(|(_, x)| !accepted.contains(x.to_f64()))?;
            Some(ScenarioError::new(Field::Reference(*f), x, format!("{accepted}")))
        };
        match first_not(signed, Accepted::SignedMagnitude)
            .or_else(|| first_not(magnitudes, Accepted::Magnitude))
        {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}
