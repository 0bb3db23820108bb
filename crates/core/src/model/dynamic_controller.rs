//! The dynamic controller of Fig. 1b, which the paper draws but does not give (docs/CONVENTIONS.md,
//! convention 1): computed torque on the model of eq. 8 with a first-order velocity loop
//! `v' = K_v (v_c - v)`, `w' = K_w (w_c - w)`.

use super::{RobotParams, Torques, Velocity};
use crate::closed_loop::LimitFlags;
use crate::{CommandLimits, Real};

/// Gains of the first-order velocity loop (1/s).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct VelocityLoop<T> {
    /// Linear-speed loop gain `K_v` (1/s).
    pub k_v: T,
    /// Angular-speed loop gain `K_w` (1/s).
    pub k_w: T,
}

impl<T> VelocityLoop<T> {
    /// The default gain of both loops, 50 1/s (docs/CONVENTIONS.md, convention 1).
    pub const DEFAULT_GAIN: f64 = 50.0;
}

impl<T: Real> VelocityLoop<T> {
    /// Whether a loop gain `k` (1/s) is resolved by the integration step `dt` (s): the plant's
    /// velocity loop runs at every step, `v_k+1 = v_k + K dt (v_c - v_k)`, deadbeat at
    /// `K dt = 1`, overshooting beyond and diverging from `K dt = 2`. A servo's `K` is 1 / its
    /// time constant: the same bound.
    pub fn resolves(k: T, dt: T) -> bool {
        k * dt <= T::ONE
    }
}

impl<T: Real> Default for VelocityLoop<T> {
    /// `K_v = K_w = 50 1/s` (docs/CONVENTIONS.md, convention 1).
    fn default() -> Self {
        Self { k_v: T::lit(Self::DEFAULT_GAIN), k_w: T::lit(Self::DEFAULT_GAIN) }
    }
}

/// What the dynamic controller applies.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TorqueCommand<T> {
    /// Wheel torques after the torque limit (N m).
    pub torques: Torques<T>,
    /// The velocity command actually tracked, after the wheel-speed limit (m/s, rad/s).
    pub command: Velocity<T>,
    /// Whether the torque limit clipped a wheel.
    pub torque_saturated: bool,
    /// Whether the wheel-speed limit scaled the command down.
    pub speed_limited: bool,
    /// Every limit that acted: torque, wheel speed, and the motion limits on the command's
    /// speeds and the loop's accelerations.
    pub limited: LimitFlags,
}

/// Computed-torque dynamic controller: turns commanded `(v_c, w_c)` into wheel torques
/// `(T_R, T_L)` through the model of eq. 8 (docs/CONVENTIONS.md, convention 1).
///
/// ```
/// use waylay_core::{DynamicController, RobotParams, Velocity};
/// let c = DynamicController::<f64>::new(RobotParams::paper());
/// // From rest towards v_c = 1 m/s: a = 50 m/s^2, T_R = T_L = R m a / 2 = 3.375 N m.
/// let out = c.torques(Velocity::new(1.0, 0.0), Velocity::new(0.0, 0.0));
/// assert!((out.torques.right - 3.375).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicController<T> {
    /// The controller's model of the robot (may differ from the plant's).
    pub model: RobotParams<T>,
    /// Velocity-loop gains.
    pub gains: VelocityLoop<T>,
    /// Largest magnitude of either wheel torque (N m); each wheel is clipped to it.
    pub torque_limit: Option<T>,
    /// Largest magnitude of either wheel speed (rad/s); the command is scaled down, keeping its
    /// curvature, so that both wheels stay within it.
    pub wheel_speed_limit: Option<T>,
    /// The robot's motion limits, as a motor driver applies them: the command's `|v|` and `|w|`,
    /// and the loop's desired `|v'|` and `|w'|`.
    pub motion: CommandLimits<T>,
}

impl<T: Real> DynamicController<T> {
    /// A controller on `model` with the default loop gains and no limits.
    pub fn new(model: RobotParams<T>) -> Self {
        Self {
            model,
            gains: VelocityLoop::default(),
            torque_limit: None,
            wheel_speed_limit: None,
            motion: CommandLimits::default(),
        }
    }

    /// Scales `command` down so that neither wheel exceeds the wheel-speed limit; returns the
    /// command and whether it was scaled.
    #[inline]
    pub fn limit_command(&self, command: Velocity<T>) -> (Velocity<T>, bool) {
        let Some(limit) = self.wheel_speed_limit else {
            return (command, false);
        };
        let wheels = command.to_wheels(self.model.half_track, self.model.wheel_radius);
        let peak = wheels.right.abs().max(wheels.left.abs());
        if peak > limit && peak.is_finite() {
            let s = limit / peak;
            (Velocity::new(command.v * s, command.w * s), true)
        } else {
            (command, false)
        }
    }

    /// The wheel torques that drive the measured velocity `measured` towards `command`: the
    /// command within the motion and wheel-speed limits, desired accelerations
    /// `K (command - measured)` within the motion limits, mapped to torques by eq. 8, then
    /// limited.
    // Always inlined into the step under LTO: 0.48 M instructions of a paper run (callgrind on
    // `one_run`); not in the playground's size-built modules.
    #[cfg_attr(not(target_arch = "wasm32"), inline(always))]
    #[cfg_attr(target_arch = "wasm32", inline)]
    pub fn torques(&self, command: Velocity<T>, measured: Velocity<T>) -> TorqueCommand<T> {
        let m = &self.motion;
        let ((v, v_held), (w, w_held)) = (within(command.v, m.v), within(command.w, m.w));
        let (command, speed_limited) = self.limit_command(Velocity::new(v, w));
        let wanted = Velocity::new(
            self.gains.k_v * (command.v - measured.v),
            self.gains.k_w * (command.w - measured.w),
        );
        let ((av, a_held), (aw, alpha_held)) = (within(wanted.v, m.accel), within(wanted.w, m.alpha));
        let raw = self.model.torques_for(measured, Velocity::new(av, aw));
        let (torques, torque_saturated) = match self.torque_limit {
            Some(limit) => {
                let clip = |t: T| t.clamp_to(-limit, limit);
                let t = Torques::new(clip(raw.right), clip(raw.left));
                (t, t != raw)
            }
            None => (raw, false),
        };
        let limited = LimitFlags::default()
            .with(LimitFlags::TORQUE, torque_saturated)
            .with(LimitFlags::WHEEL_SPEED, speed_limited)
            .with(LimitFlags::SPEED, v_held)
            .with(LimitFlags::RATE, w_held)
            .with(LimitFlags::ACCEL, a_held)
            .with(LimitFlags::ALPHA, alpha_held);
        TorqueCommand { torques, command, torque_saturated, speed_limited, limited }
    }
}

/// `x` within `±bound` (no bound: `x`), and whether the bound acted.
#[inline]
pub(crate) fn within<T: Real>(x: T, bound: Option<T>) -> (T, bool) {
    match bound {
        Some(b) if x.abs() > b => (x.clamp_to(-b, b), true),
        _ => (x, false),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_limit_clips_each_wheel() {
        let mut c = DynamicController::<f64>::new(RobotParams::paper());
        c.torque_limit = Some(1.0);
        let out = c.torques(Velocity::new(1.0, 0.0), Velocity::default());
        assert_eq!(out.torques, Torques::new(1.0, 1.0));
        assert!(out.torque_saturated);
    }

    #[test]
    fn wheel_speed_limit_keeps_curvature() {
        let mut c = DynamicController::<f64>::new(RobotParams::paper());
        c.wheel_speed_limit = Some(10.0);
        // v = 0.6, w = 2: wheels (0.6 +- 0.3) / 0.03 = 30 and 10 rad/s; scale 1/3.
        let (u, limited) = c.limit_command(Velocity::new(0.6, 2.0));
        assert!(limited);
        assert!((u.v - 0.2).abs() < 1e-12 && (u.w - 2.0 / 3.0).abs() < 1e-12);
    }
}
