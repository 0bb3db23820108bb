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

    /// Checks the parameters.
    pub fn check(&self) -> Result<(), ScenarioError> {
        use ReferenceField as F;
        let finite = |f: ReferenceField, x: T| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(ScenarioError::new(Field::Reference(f), x, "a finite number"))
            }
        };
        let positive = |f: ReferenceField, x: T| {
            if x.is_finite() && x > T::ZERO {
                Ok(())
            } else {
                Err(ScenarioError::new(Field::Reference(f), x, "finite and > 0"))
            }
        };
        match self {
            Self::Analytic(AnalyticTrajectory::Circle(c)) => {
                finite(F::CenterX, c.center_x)?;
                finite(F::CenterY, c.center_y)?;
                positive(F::Radius, c.radius)?;
                finite(F::Speed, c.speed)?;
                finite(F::StartAngle, c.start_angle)
            }
            Self::Analytic(AnalyticTrajectory::Line(l)) => {
                finite(F::X0, l.x0)?;
                finite(F::Y0, l.y0)?;
                finite(F::Heading, l.heading)?;
                finite(F::Speed, l.speed)
            }
            Self::Analytic(AnalyticTrajectory::Lemniscate(l)) => {
                finite(F::CenterX, l.center_x)?;
                finite(F::CenterY, l.center_y)?;
                positive(F::A, l.a)?;
                finite(F::Rate, l.rate)?;
                finite(F::Phase, l.phase)
            }
            Self::Analytic(AnalyticTrajectory::FigureEight(f)) => {
                finite(F::CenterX, f.center_x)?;
                finite(F::CenterY, f.center_y)?;
                positive(F::A, f.a)?;
                positive(F::B, f.b)?;
                finite(F::Rate, f.rate)?;
                finite(F::Phase, f.phase)
            }
            Self::Analytic(AnalyticTrajectory::Sinusoid(s)) => {
                finite(F::X0, s.x0)?;
                finite(F::Y0, s.y0)?;
                finite(F::Heading, s.heading)?;
                finite(F::Speed, s.speed)?;
                finite(F::Amplitude, s.amplitude)?;
                positive(F::Period, s.period)
            }
            Self::Analytic(AnalyticTrajectory::Stationary(s)) => {
                if s.pose.is_finite() {
                    Ok(())
                } else {
                    let shown = super::error::listed(&[s.pose.x, s.pose.y, s.pose.theta].map(Real::to_f64));
                    Err(ScenarioError::new(Field::Reference(F::Pose), shown, "finite numbers"))
                }
            }
            Self::Profile(_) | Self::Spline(_) => Ok(()), // checked when built
        }
    }
}
