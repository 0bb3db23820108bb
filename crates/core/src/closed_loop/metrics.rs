//! Metrics of a run (docs/CONVENTIONS.md, conventions 5-7), accumulated step by step without allocation.

use super::{LimitFlags, StepRecord, Thresholds};
use crate::{InterceptStatus, PostureError, Real, Torques, Velocity, WheelSpeeds};

/// The largest magnitudes the robot's true state reached (not its commands).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RealPeaks<T> {
    /// Largest wheel speed of the plant (rad/s).
    pub wheel_speed: T,
    /// Largest `|v|` (m/s).
    pub v: T,
    /// Largest `|w|` (rad/s).
    pub w: T,
    /// Largest `|v'|` between samples (m/s^2).
    pub accel: T,
    /// Largest `|w'|` between samples (rad/s^2).
    pub alpha: T,
}

/// Integration steps in which each of the robot's limits acted ([`LimitFlags`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LimitCounts {
    /// The torque limit.
    pub torque: u64,
    /// The wheel-speed limit.
    pub wheel_speed: u64,
    /// `|v| <= v_max`.
    pub v: u64,
    /// `|w| <= w_max`.
    pub w: u64,
    /// `|v'| <= accel_max`.
    pub accel: u64,
    /// `|w'| <= alpha_max`.
    pub alpha: u64,
}

impl LimitCounts {
    /// Counts the flags of one step.
    #[inline]
    pub fn add(&mut self, f: LimitFlags) {
        // Most steps of most runs hit no limit (the paper's none).
        if f.is_empty() {
            return;
        }
        self.torque += u64::from(f.contains(LimitFlags::TORQUE));
        self.wheel_speed += u64::from(f.contains(LimitFlags::WHEEL_SPEED));
        self.v += u64::from(f.contains(LimitFlags::SPEED));
        self.w += u64::from(f.contains(LimitFlags::RATE));
        self.accel += u64::from(f.contains(LimitFlags::ACCEL));
        self.alpha += u64::from(f.contains(LimitFlags::ALPHA));
    }
}

/// Integrals of one posture error over the horizon (trapezoidal rule).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorIntegrals<T> {
    /// ITSE, `integral t (x_e^2 + y_e^2 + theta_e^2) dt` (eq. 24).
    pub itse: T,
    /// ISE, `integral (x_e^2 + y_e^2 + theta_e^2) dt`.
    pub ise: T,
    /// IAE, `integral (abs(x_e) + abs(y_e) + abs(theta_e)) dt`.
    pub iae: T,
    /// Convergence time (s): the first time after which `abs(x_e), abs(y_e) <= position` and
    /// `abs(theta_e) <= heading` hold for the rest of the horizon; `None` if they do not hold at
    /// the horizon.
    pub convergence_time: Option<T>,
    /// The error at the horizon.
    pub final_error: PostureError<T>,
}

/// Everything measured on one run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Metrics<T> {
    /// On the tracking error (`theta_e = theta_r - theta`).
    pub tracking: ErrorIntegrals<T>,
    /// On the control error (the strategy's own `theta_e`), what the paper's J is.
    pub control: ErrorIntegrals<T>,
    /// `integral (T_R^2 + T_L^2) dt` (N^2 m^2 s).
    pub torque_energy: T,
    /// Mechanical energy `integral (abs(T_R w_R) + abs(T_L w_L)) dt` (J).
    pub mechanical_energy: T,
    /// Total variation of `v_c` over the control ticks (m/s).
    pub tv_v: T,
    /// Total variation of `w_c` (rad/s).
    pub tv_w: T,
    /// Largest wheel torque magnitude (N m).
    pub peak_torque: T,
    /// Largest `abs(v_c)` (m/s).
    pub peak_v: T,
    /// Largest `abs(w_c)` (rad/s).
    pub peak_w: T,
    /// First time the distance to the target is at most the reach radius (s).
    pub reached_at: Option<T>,
    /// Distance to the target at the horizon (m).
    pub final_distance: T,
    /// Control ticks where the sliding-mode singularity guard acted.
    pub guard_ticks: u64,
    /// Control ticks where the controller fell back (the MPC's solver failed).
    pub fallback_ticks: u64,
    /// Control ticks where the interception heading found no interception.
    pub no_interception_ticks: u64,
    /// Control ticks where the torque limit clipped a wheel.
    pub saturated_ticks: u64,
    /// Integration steps taken.
    pub steps: u64,
    /// The robot's true peaks.
    pub real: RealPeaks<T>,
    /// Steps in which each limit acted.
    pub limited: LimitCounts,
    /// Whether the plant has torques: without them the torque metrics do not apply.
    pub has_torques: bool,
}

impl<T: Real> Metrics<T> {
    /// The name of the first metric that overflowed to infinity or NaN, if one did: every input
    /// is finite, but a huge one (a gain or a mass of 1e300) can carry an integral past `f64`.
    /// Such a run has no metrics to report, and is a failed run rather than a row of `inf`.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        let integrals = |e: &ErrorIntegrals<T>| {
            let converged = e.convergence_time.unwrap_or(T::ZERO);
            [e.itse, e.ise, e.iae, e.final_error.x, e.final_error.y, e.final_error.theta, converged]
        };
        let r = &self.real;
        let named: [(&'static str, &[T]); 10] = [
            ("tracking error's integrals", &integrals(&self.tracking)),
            ("control error's integrals", &integrals(&self.control)),
            ("torque energy", &[self.torque_energy]),
            ("mechanical energy", &[self.mechanical_energy]),
            ("total variation of the commands", &[self.tv_v, self.tv_w]),
            ("peak torque", &[self.peak_torque]),
            ("peak commands", &[self.peak_v, self.peak_w]),
            ("final distance to the target", &[self.final_distance]),
            ("reach time", &[self.reached_at.unwrap_or(T::ZERO)]),
            ("robot's peak speeds and accelerations", &[r.wheel_speed, r.v, r.w, r.accel, r.alpha]),
        ];
        named.iter().find(|(_, values)| values.iter().any(|v| !v.is_finite())).map(|(name, _)| *name)
    }
}

/// What the accumulator keeps of the previous sample.
#[derive(Clone, Copy, Debug, Default)]
struct Previous<T> {
    time: T,
    tracking: [T; 2],
    control: [T; 2],
    torques: Torques<T>,
    wheels: WheelSpeeds<T>,
    velocity: Velocity<T>,
}

/// Accumulates [`Metrics`] from the stream of [`StepRecord`]s.
#[derive(Clone, Copy, Debug)]
pub struct MetricsAccumulator<T> {
    thresholds: Thresholds<T>,
    dt: T,
    metrics: Metrics<T>,
    prev: Option<Previous<T>>,
    prev_command: Option<(T, T)>,
    last_violation: [Option<T>; 2],
}

impl<T: Real> MetricsAccumulator<T> {
    /// An empty accumulator with these thresholds, for samples `dt` (s) apart, of a plant with
    /// torques or without.
    pub fn new(thresholds: Thresholds<T>, dt: T, has_torques: bool) -> Self {
        Self {
            thresholds,
            dt,
            metrics: Metrics { has_torques, ..Metrics::default() },
            prev: None,
            prev_command: None,
            last_violation: [None, None],
        }
    }

    #[inline]
    fn violates(&self, e: &PostureError<T>) -> bool {
        let th = &self.thresholds;
        e.x.abs() > th.position || e.y.abs() > th.position || e.theta.abs() > th.heading
    }

    /// Adds one sample.
    #[inline]
    pub fn add(&mut self, r: &StepRecord<T>) {
        let l1 = |e: &PostureError<T>| e.x.abs() + e.y.abs() + e.theta.abs();
        let now = Previous {
            time: r.time,
            tracking: [r.tracking_error.norm_sq(), l1(&r.tracking_error)],
            control: [r.control_error.norm_sq(), l1(&r.control_error)],
            torques: r.torques,
            wheels: r.wheels,
            velocity: r.velocity,
        };
        if let Some(p) = &self.prev {
            add_interval(&mut self.metrics, p, &now, r);
        }
        let m = &mut self.metrics;
        let real = &mut m.real;
        raise(&mut real.wheel_speed, r.wheels.right.abs());
        raise(&mut real.wheel_speed, r.wheels.left.abs());
        raise(&mut real.v, r.velocity.v.abs());
        raise(&mut real.w, r.velocity.w.abs());
        if r.control_tick {
            self.add_tick(r);
        }
        let m = &mut self.metrics;
        raise(&mut m.peak_torque, r.torques.right.abs());
        raise(&mut m.peak_torque, r.torques.left.abs());
        raise(&mut m.peak_v, r.command.v.abs());
        raise(&mut m.peak_w, r.command.w.abs());
        if m.reached_at.is_none() {
            let d_sq = r.tracking_error.x.sq() + r.tracking_error.y.sq();
            if d_sq <= self.thresholds.reach_radius.sq() {
                m.reached_at = Some(r.time);
            }
        }
        m.tracking.final_error = r.tracking_error;
        m.control.final_error = r.control_error;
        if self.violates(&r.tracking_error) {
            self.last_violation[0] = Some(r.time);
        }
        if self.violates(&r.control_error) {
            self.last_violation[1] = Some(r.time);
        }
        self.prev = Some(now);
    }

    /// A control tick's command: its total variation, and whether the heading found no
    /// interception.
    #[inline(always)]
    fn add_tick(&mut self, r: &StepRecord<T>) {
        let m = &mut self.metrics;
        if let Some((v, w)) = self.prev_command {
            m.tv_v += (r.command.v - v).abs();
            m.tv_w += (r.command.w - w).abs();
        }
        self.prev_command = Some((r.command.v, r.command.w));
        if r.heading.intercept != InterceptStatus::NotPredicted
            && r.heading.intercept.interception().is_none()
        {
            m.no_interception_ticks += 1;
        }
    }

    /// Counts a control tick's guard, fallback and saturation flags.
    #[inline]
    pub fn add_flags(&mut self, guarded: bool, fallback: bool, saturated: bool) {
        self.metrics.guard_ticks += u64::from(guarded);
        self.metrics.fallback_ticks += u64::from(fallback);
        self.metrics.saturated_ticks += u64::from(saturated);
    }

    /// Counts the limits that acted over one integration step.
    #[inline]
    pub fn add_limits(&mut self, flags: LimitFlags) {
        self.metrics.limited.add(flags);
    }

    /// The metrics so far (convergence times as if the run ended at the last sample).
    pub fn metrics(&self) -> Metrics<T> {
        let mut m = self.metrics;
        let conv = |violation: Option<T>| match (violation, self.prev.map(|p| p.time)) {
            (None, Some(_)) => Some(T::ZERO),
            // The first sample after the last violation.
            (Some(v), Some(l)) if v < l => Some(v + self.dt),
            _ => None,
        };
        m.tracking.convergence_time = conv(self.last_violation[0]);
        m.control.convergence_time = conv(self.last_violation[1]);
        m.final_distance = m.tracking.final_error.x.hypot(m.tracking.final_error.y);
        m
    }
}

/// The reduction (percent) of a convergence time `ours` against `classical`, as the paper's
/// Table 4: `100 (classical - ours) / classical`. `None` when either run did not converge or
/// `classical` is 0.
///
/// ```
/// use waylay_core::sim::time_reduction;
/// assert_eq!(time_reduction(Some(0.7), Some(4.0)), Some(82.5));
/// assert_eq!(time_reduction(None, Some(1.0)), None);
/// ```
pub fn time_reduction(ours: Option<f64>, classical: Option<f64>) -> Option<f64> {
    match (ours, classical) {
        (Some(o), Some(c)) if c > 0.0 => Some(100.0 * (c - o) / c),
        _ => None,
    }
}

/// The relative difference (percent) of `ours` from `reference`: `100 (ours - reference) / reference`;
/// `None` when `reference` is 0 or either is not finite.
///
/// ```
/// use waylay_core::sim::relative_difference;
/// assert_eq!(relative_difference(1.5, 1.0), Some(50.0));
/// ```
pub fn relative_difference(ours: f64, reference: f64) -> Option<f64> {
    (reference != 0.0 && ours.is_finite() && reference.is_finite())
        .then(|| 100.0 * (ours - reference) / reference)
}

/// The integrals over the step from the previous sample `p` to `now` (the record `r`): the
/// errors' by the trapezoid rule, the held torques' energy, and the true accelerations.
#[inline(always)]
fn add_interval<T: Real>(m: &mut Metrics<T>, p: &Previous<T>, now: &Previous<T>, r: &StepRecord<T>) {
    let h = r.time - p.time;
    let trap = |a: T, b: T| (a + b) * T::HALF * h;
    let acc = |ei: &mut ErrorIntegrals<T>, a: &[T; 2], b: &[T; 2]| {
        ei.itse += trap(p.time * a[0], r.time * b[0]);
        ei.ise += trap(a[0], b[0]);
        ei.iae += trap(a[1], b[1]);
    };
    acc(&mut m.tracking, &p.tracking, &now.tracking);
    acc(&mut m.control, &p.control, &now.control);
    // Torques are held over the step; the wheel speeds move, so trapezoid on them.
    let tq = &p.torques;
    m.torque_energy += (tq.right.sq() + tq.left.sq()) * h;
    m.mechanical_energy += trap((tq.right * p.wheels.right).abs(), (tq.right * r.wheels.right).abs())
        + trap((tq.left * p.wheels.left).abs(), (tq.left * r.wheels.left).abs());
    m.steps += 1;
    if h > T::ZERO {
        raise(&mut m.real.accel, ((r.velocity.v - p.velocity.v) / h).abs());
        raise(&mut m.real.alpha, ((r.velocity.w - p.velocity.w) / h).abs());
    }
}

/// Raises the peak `peak` (never NaN: it starts at 0 and only takes larger values) to `x` when
/// `x` is larger, as `peak.max(x)` does, a NaN `x` leaving it.
#[inline(always)]
fn raise<T: Real>(peak: &mut T, x: T) {
    if x > *peak {
        *peak = x;
    }
}
