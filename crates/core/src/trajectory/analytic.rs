//! Any analytic trajectory, chosen at run time.

use super::{Circle, FigureEight, Lemniscate, Line, Sinusoid, Stationary, Trajectory};
use crate::{Real, TargetState};

/// Any of the analytic trajectories.
///
/// ```
/// use waylay_core::trajectory::{AnalyticTrajectory, Circle, Trajectory};
/// let t = AnalyticTrajectory::Circle(Circle::<f32>::paper());
/// assert_eq!(t.sample(0.0).v, 4.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnalyticTrajectory<T> {
    /// A circle (the paper's eq. 27).
    Circle(Circle<T>),
    /// A straight line.
    Line(Line<T>),
    /// A lemniscate of Bernoulli.
    Lemniscate(Lemniscate<T>),
    /// A figure-eight (lemniscate of Gerono).
    FigureEight(FigureEight<T>),
    /// A sinusoid.
    Sinusoid(Sinusoid<T>),
    /// A point standing still.
    Stationary(Stationary<T>),
}

impl<T: Real> Trajectory<T> for AnalyticTrajectory<T> {
    #[inline]
    fn sample(&self, t: T) -> TargetState<T> {
        match self {
            Self::Circle(c) => c.sample(t),
            Self::Line(c) => c.sample(t),
            Self::Lemniscate(c) => c.sample(t),
            Self::FigureEight(c) => c.sample(t),
            Self::Sinusoid(c) => c.sample(t),
            Self::Stationary(c) => c.sample(t),
        }
    }
}
