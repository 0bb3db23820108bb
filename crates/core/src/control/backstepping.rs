//! Backstepping with the biologically-inspired shunting model (eqs. 22-23).

use super::params::law_params;
use super::{ControlInput, ControlOutput, KinematicController, ParamError};
use crate::paper;
use crate::spec::{spec, Accepted};
use crate::{Real, Velocity};

/// Grossberg's shunting model of eq. 23:
/// `V_x' = -A V_x + (B - V_x) f(x_e) - (D + V_x) g(x_e)`, `f(x) = max(x, 0)`,
/// `g(x) = max(-x, 0)`. Its output stays in `[-D, B]`.
///
/// ```
/// use waylay_core::ShuntingModel;
/// let m = ShuntingModel { a: 37.2667_f64, b: 100.0, d: 100.0 };
/// // Steady state for x_e = 0.5: B x_e / (A + x_e) = 50 / 37.7667.
/// assert!((m.steady_state(0.5) - 50.0 / 37.7667).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShuntingModel<T> {
    /// Passive decay rate `A` (1/s).
    pub a: T,
    /// Upper bound `B` of the output (m).
    pub b: T,
    /// Lower bound `-D` of the output (m).
    pub d: T,
}

impl<T: Real> ShuntingModel<T> {
    /// The decay rate `A + f(x_e) + g(x_e) = A + abs(x_e)` and the equilibrium
    /// `(B f(x_e) - D g(x_e)) / (A + abs(x_e))` for input `x_e` held fixed.
    #[inline]
    fn rate_and_equilibrium(&self, x_e: T) -> (T, T) {
        let f = x_e.max(T::ZERO);
        let g = (-x_e).max(T::ZERO);
        let rate = self.a + f + g;
        let eq = if rate > T::ZERO { (self.b * f - self.d * g) / rate } else { T::ZERO };
        (rate, eq)
    }

    /// `V_x'` of eq. 23 (m/s).
    #[inline]
    pub fn derivative(&self, v_x: T, x_e: T) -> T {
        let f = x_e.max(T::ZERO);
        let g = (-x_e).max(T::ZERO);
        -self.a * v_x + (self.b - v_x) * f - (self.d + v_x) * g
    }

    /// The steady state for a constant input `x_e` (m); 0 when `A = x_e = 0`.
    #[inline]
    pub fn steady_state(&self, x_e: T) -> T {
        self.rate_and_equilibrium(x_e).1
    }

    /// Advances `v_x` exactly over `h` seconds with `x_e` held (the ODE is then linear):
    /// `V(h) = V_inf + (V - V_inf) exp(-(A + abs(x_e)) h)`, kept in `[-D, B]`.
    #[inline]
    pub fn step(&self, v_x: T, x_e: T, h: T) -> T {
        let (rate, eq) = self.rate_and_equilibrium(x_e);
        let next = if rate > T::ZERO { eq + (v_x - eq) * (-rate * h).exp() } else { v_x };
        next.clamp_to(-self.d, self.b)
    }
}

/// The backstepping law of eq. 22 with `x_e` replaced by the shunting model's `V_x`:
/// `v_c = k_1 V_x + v_d cos theta_e`, `w_c = w_d + k_2 v_d y_e + k_3 v_d sin theta_e`.
///
/// `V_x` starts at 0 and is advanced exactly over each control period with `x_e` held.
///
/// ```
/// use waylay_core::{Backstepping, ControlInput, KinematicController, PostureError};
/// let mut c = Backstepping::<f64>::default();
/// let e = PostureError { x: 0.0, y: 0.1, theta: 0.0 };
/// let out = c.update(&ControlInput { error: e, v_d: 4.0, w_d: 1.0, dt: 0.001 });
/// assert!((out.command.w - (1.0 + 6.0 * 4.0 * 0.1)).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Backstepping<T> {
    /// `k_1` (1/s; Table 2: 2).
    pub k1: T,
    /// `k_2` (1/m^2; Table 2: 6).
    pub k2: T,
    /// `k_3` (1/m; Table 2: 6).
    pub k3: T,
    /// The shunting model (Table 6).
    pub shunting: ShuntingModel<T>,
    /// The shunting model's state `V_x` (m).
    pub v_x: T,
}

impl<T: Real> Default for Backstepping<T> {
    /// Table 2 (`k = (2, 6, 6)`), Table 6's gains for `theta_TVR` (`A = 55.1726`,
    /// `B = D = 100`), `V_x = 0`.
    fn default() -> Self {
        let [k1, k2, k3] = crate::paper::BACKSTEPPING_K;
        let [a, bd] = crate::paper::BACKSTEPPING_GAINS.intercept.gains;
        Self {
            k1: T::lit(k1),
            k2: T::lit(k2),
            k3: T::lit(k3),
            shunting: ShuntingModel { a: T::lit(a), b: T::lit(bd), d: T::lit(bd) },
            v_x: T::ZERO,
        }
    }
}

law_params! {
    /// The parameters of eqs. 22-23: name, unit, default (Tables 2 and 6), accepted range. `bd`
    /// (tuning only) sets `b` and `d` together, as the paper's `B = D`.
    Backstepping, "backstepping" {
        spec(
            "k1",
            "1/s",
            Some(paper::BACKSTEPPING_K[0]),
            Accepted::MagnitudeOrZero,
            [0.0, 20.0],
            "k_1 of v_c = k_1 V_x + v_d cos(theta_e), eq. 22 (Table 2)",
        ) => |c| Some(c.k1), |c, v| c.k1 = v;
        spec(
            "k2",
            "1/m^2",
            Some(paper::BACKSTEPPING_K[1]),
            Accepted::MagnitudeOrZero,
            [0.0, 20.0],
            "k_2 of w_c = w_d + k_2 v_d y_e + k_3 v_d sin(theta_e), eq. 22 (Table 2)",
        ) => |c| Some(c.k2), |c, v| c.k2 = v;
        spec(
            "k3",
            "1/m",
            Some(paper::BACKSTEPPING_K[2]),
            Accepted::MagnitudeOrZero,
            [0.0, 20.0],
            "k_3 of eq. 22 (Table 2)",
        ) => |c| Some(c.k3), |c, v| c.k3 = v;
        spec(
            "a",
            "1/s",
            Some(paper::BACKSTEPPING_GAINS.intercept.gains[0]),
            Accepted::MagnitudeOrZero,
            paper::GAIN_BOUNDS,
            "decay A of the shunting model, eq. 23 (Table 6, theta_TVR)",
        ) => |c| Some(c.shunting.a), |c, v| c.shunting.a = v;
        spec(
            "b",
            "m",
            Some(paper::BACKSTEPPING_GAINS.intercept.gains[1]),
            Accepted::Magnitude,
            paper::GAIN_BOUNDS,
            "upper bound B of V_x in the shunting model, eq. 23 (Table 6, B = D)",
        ) => |c| Some(c.shunting.b), |c, v| c.shunting.b = v;
        spec(
            "d",
            "m",
            None,
            Accepted::Magnitude,
            paper::GAIN_BOUNDS,
            "lower bound D of V_x, eq. 23; equal to B unless given",
        ) => |c| Some(c.shunting.d), |c, v| c.shunting.d = v;
    }
    aliases {
        // `B = D`, as the paper tunes them.
        "bd" => |c| Some(c.shunting.b), |c, v| {
            c.shunting.b = v;
            c.shunting.d = v;
        };
    }
    invariants Self::state_within_bounds
}

impl<T: Real> Backstepping<T> {
    /// The shunting state within `[-D, B]`, where eq. 23 keeps it from a start inside.
    fn state_within_bounds(&self) -> Result<(), ParamError> {
        let (b, d) = (self.shunting.b.to_f64(), self.shunting.d.to_f64());
        let v_x = self.v_x.to_f64();
        if !(v_x >= -d && v_x <= b) {
            return Err(ParamError::OutOfRange {
                name: "v_x",
                value: v_x,
                accepted: Accepted::Between(-d, b),
            });
        }
        Ok(())
    }
}

impl<T: Real> KinematicController<T> for Backstepping<T> {
    #[inline]
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        let e = &input.error;
        let (sin_e, cos_e) = e.theta.sin_cos();
        let feedforward = Velocity::new(input.v_d * cos_e, input.w_d);
        let feedback =
            Velocity::new(self.k1 * self.v_x, self.k2 * input.v_d * e.y + self.k3 * input.v_d * sin_e);
        self.v_x = self.shunting.step(self.v_x, e.x, input.dt);
        ControlOutput::sum(feedforward, feedback)
    }
    fn reset(&mut self) {
        self.v_x = T::ZERO;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_step_reaches_steady_state() {
        let m = ShuntingModel { a: 2.0_f64, b: 3.0, d: 3.0 };
        // x_e = 1: rate 3, equilibrium 1; after 10 s from 0 it is 1 to machine precision.
        let v = m.step(0.0, 1.0, 10.0);
        assert!((v - 1.0).abs() < 1e-12);
        assert!(m.derivative(1.0, 1.0).abs() < 1e-12);
        // One step of h from V: V_inf + (V - V_inf) e^{-3h}.
        let h = 0.1;
        assert!((m.step(0.0, 1.0, h) - (1.0 - (-3.0 * h).exp())).abs() < 1e-15);
    }

    #[test]
    fn negative_input_uses_d() {
        let m = ShuntingModel { a: 1.0_f64, b: 5.0, d: 2.0 };
        // x_e = -1: rate 2, equilibrium -D * 1 / 2 = -1.
        assert!((m.steady_state(-1.0) + 1.0).abs() < 1e-15);
    }
}
