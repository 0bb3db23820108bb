//! Every reference trajectory the simulator knows.

use super::{Field, ReferenceField, ScenarioError, SplinePath, VelocityProfile};
use crate::trajectory::{AnalyticTrajectory, Trajectory};
use crate::{Real, TargetState};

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
    #[inline]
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

    /// Checks the parameters: each finite, and a length, a radius or a period > 0. A profile
    /// and a spline are checked when built.
    pub fn check(&self) -> Result<(), ScenarioError> {
        use AnalyticTrajectory as A;
        use ReferenceField as F;
        let Self::Analytic(path) = self else { return Ok(()) };
        let (finite, positive): (Values<'_, T>, Values<'_, T>) = match path {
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
            A::Stationary(s) if !s.pose.is_finite() => {
                let shown = super::error::listed(&[s.pose.x, s.pose.y, s.pose.theta].map(Real::to_f64));
                return Err(ScenarioError::new(Field::Reference(F::Pose), shown, "finite numbers"));
            }
            A::Stationary(_) => (&[], &[]),
        };
        if let Some((f, x)) = finite.iter().find(|(_, x)| !x.is_finite()) {
            return Err(ScenarioError::new(Field::Reference(*f), x, "a finite number"));
        }
        match positive.iter().find(|(_, x)| !(x.is_finite() && *x > T::ZERO)) {
            Some((f, x)) => Err(ScenarioError::new(Field::Reference(*f), x, "finite and > 0")),
            None => Ok(()),
        }
    }
}
