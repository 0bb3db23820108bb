//! What a robot's approach to its target proves of its error to come: the two close no faster
//! than a known speed, so the error's position part stays at least its distance less what they
//! can close.

/// A robot `distance` (m) from its target at the sample of time `at` (s), the two closing at
/// most at `closing_speed` (m/s), its error sampled every `step` (s) and within its position
/// thresholds only within `within` (m) of the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approach {
    /// The time (s) of the sample `distance` is of.
    pub at: f64,
    /// The robot's distance (m) from its target at `at`.
    pub distance: f64,
    /// A bound (m/s) on how fast the robot and its target close.
    pub closing_speed: f64,
    /// The time (s) between two samples of the error.
    pub step: f64,
    /// The distance (m) within which the error can be within its position thresholds:
    /// `sqrt(2) p` for `|x_e|, |y_e| <= p`.
    pub within: f64,
}

/// The relative slack the bounds keep for rounding: the distances the run computes, and the
/// sums its metrics add up in floating point over up to millions of samples.
const ROUNDING: f64 = 1e-6;

impl Approach {
    /// The earliest time (s) the error can be within its position thresholds: `at` plus the
    /// gap to `within` at `closing_speed`.
    ///
    /// ```
    /// use waylay_core::tune::Approach;
    /// let a = Approach { at: 2.0, distance: 3.0, closing_speed: 0.5, step: 1e-3, within: 1.0 };
    /// assert!((a.earliest_within() - 6.0).abs() < 1e-5);
    /// ```
    pub fn earliest_within(&self) -> f64 {
        let gap = self.distance * (1.0 - ROUNDING) - self.within * (1.0 + ROUNDING);
        if gap > 0.0 && self.closing_speed > 0.0 && gap.is_finite() {
            self.at + gap / self.closing_speed
        } else {
            self.at
        }
    }

    /// A lower bound on what the samples after `at` and before `horizon` (s) add to the
    /// trapezoidal integral of `t |e|^2` (an ITSE, `time_weighted`) or `|e|^2` (an ISE), where
    /// `|e|^2 >= x_e^2 + y_e^2 >= b(t)^2`, `b(t) = distance - closing_speed (t - at)` while
    /// positive. Each sample strictly between the next one's predecessor and the horizon weighs
    /// `step`; their sum of `f = t b^2` (or `b^2`), which rises then falls, is at least its
    /// integral from the first to the last of them less `4 step max f`.
    ///
    /// ```
    /// use waylay_core::tune::Approach;
    /// // 3 m away at t = 0, closing at 1 m/s: the integral of t (3 - t)^2 over [0, 3] is 6.75.
    /// let a = Approach { at: 0.0, distance: 3.0, closing_speed: 1.0, step: 1e-4, within: 0.0 };
    /// let itse = a.squared_error_ahead(10.0, true);
    /// assert!(itse < 6.75 && itse > 6.73);
    /// ```
    pub fn squared_error_ahead(&self, horizon: f64, time_weighted: bool) -> f64 {
        let (c, s, h, t0) = (self.distance * (1.0 - ROUNDING), self.closing_speed, self.step, self.at);
        if !(c > 0.0 && s > 0.0 && h > 0.0 && t0 >= 0.0 && (c / s).is_finite() && horizon.is_finite()) {
            return 0.0;
        }
        let (first, last) = (h, (c / s).min(horizon - t0) - h);
        if last <= first {
            return 0.0;
        }
        let terms = |tau: f64| -> [f64; 4] {
            let (tau2, tau3) = (tau * tau, tau * tau * tau);
            if time_weighted {
                // The integral of (t0 + tau) (c - s tau)^2, term by term.
                let q = [t0 * c * c, c * c - 2.0 * t0 * c * s, t0 * s * s - 2.0 * c * s, s * s];
                [q[0] * tau, q[1] * tau2 / 2.0, q[2] * tau3 / 3.0, q[3] * tau3 * tau / 4.0]
            } else {
                [c * c * tau, -c * s * tau2, s * s * tau3 / 3.0, 0.0]
            }
        };
        let (upper, lower) = (terms(last), terms(first));
        let integral: f64 = upper.iter().sum::<f64>() - lower.iter().sum::<f64>();
        let cancellation = ROUNDING * upper.iter().chain(lower.iter()).map(|x| x.abs()).sum::<f64>();
        let peak = if time_weighted { (t0 + last) * c * c } else { c * c };
        let bound = integral - cancellation - 4.0 * h * peak;
        if bound.is_finite() {
            bound.max(0.0)
        } else {
            0.0
        }
    }
}
