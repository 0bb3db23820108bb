//! The first-order sliding-mode controller (FOSMC) of eqs. 19-21, made explicit in docs/CONVENTIONS.md.

use super::params::law_params;
use super::{ControlInput, ControlOutput, KinematicController};
use crate::paper;
use crate::spec::spec;
use crate::spec::Accepted;
use crate::{Real, Velocity};

/// How `lambda_2` is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lambda2<T> {
    /// A fixed `lambda_2` (Table 2: 6), with the singularity guard.
    Fixed(T),
    /// The paper's condition `lambda_2 = lambda_3 k`, `k = kappa / (abs(x_e) + 1)`, with
    /// `kappa` in [0, 1]: `lambda_2 x_e + lambda_3 >= lambda_3 / (abs(x_e) + 1) > 0`, so
    /// `B_0sigma` is never singular. `lambda_2` is frozen over each tick (its dependence on
    /// `x_e` is left out of `d sigma / d q_e`, as in the paper).
    StateDependent {
        /// `kappa` in [0, 1].
        kappa: T,
    },
}

/// Saturation of eq. 21 (with the third case corrected, docs/CONVENTIONS.md): `s` clipped to `[-phi, phi]`.
///
/// ```
/// use waylay_core::saturate;
/// assert_eq!(saturate(0.2_f64, 0.5), 0.2);
/// assert_eq!(saturate(-3.0_f64, 0.5), -0.5);
/// ```
#[inline]
pub fn saturate<T: Real>(s: T, phi: T) -> T {
    s.clamp_to(-phi, phi)
}

/// The intermediate terms of the sliding-mode law at one tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlidingModeTerms<T> {
    /// Sliding variable `sigma = (lambda_1 x_e, lambda_2 y_e + lambda_3 theta_e)`.
    pub sigma: [T; 2],
    /// `sigma* = B_0sigma^T sigma` (eq. 20, corrected).
    pub sigma_star: [T; 2],
    /// `A_0sigma` (eq. 20).
    pub a0_sigma: [T; 2],
    /// `lambda_2 x_e + lambda_3`, so `det B_0sigma = lambda_1 (lambda_2 x_e + lambda_3)`.
    pub det_factor: T,
    /// The `lambda_2` used this tick.
    pub lambda2: T,
    /// Equivalent control `-B_0sigma^{-1} A_0sigma`.
    pub equivalent: Velocity<T>,
    /// Switching term `-G sat(sigma*)`.
    pub switching: Velocity<T>,
    /// Whether the singularity guard replaced `det_factor` by `+-margin`.
    pub guarded: bool,
}

/// First-order sliding-mode controller (eqs. 19-21):
/// `u = -B_0sigma^{-1} A_0sigma - G sat(sigma*)`, `G = diag(g_1, g_2)`, with
/// `A_0sigma = (lambda_1 v_d cos theta_e, lambda_2 v_d sin theta_e + lambda_3 w_d)`,
/// `B_0sigma = [[-lambda_1, lambda_1 y_e], [0, -(lambda_2 x_e + lambda_3)]]` and
/// `sigma* = (-lambda_1^2 x_e, lambda_1^2 x_e y_e - (lambda_2 x_e + lambda_3)(lambda_2 y_e + lambda_3 theta_e))`.
/// Along eq. 7 this gives `V' = -sigma*^T G sat(sigma*) <= 0` for `V = sigma^T sigma / 2`.
///
/// ```
/// use waylay_core::{ControlInput, KinematicController, PostureError, SlidingMode};
/// let mut c = SlidingMode::<f64>::default();
/// let e = PostureError { x: 0.1, y: 0.0, theta: 0.0 };
/// let out = c.update(&ControlInput { error: e, v_d: 4.0, w_d: 1.0, dt: 0.001 });
/// // v_eq = v_d = 4, w_eq = lambda_3 w_d / (6 * 0.1 + 1) = 0.625; sigma*_1 = -0.1 -> +g1 * 0.1.
/// assert!((out.command.v - (4.0 + 13.1741 * 0.1)).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlidingMode<T> {
    /// Boundary-layer thickness `phi` (Table 2: 0.5).
    pub phi: T,
    /// `lambda_1` (Table 2: 1).
    pub lambda1: T,
    /// `lambda_2` (Table 2: 6, fixed).
    pub lambda2: Lambda2<T>,
    /// `lambda_3` (Table 2: 1).
    pub lambda3: T,
    /// Gain `g_1` (1/s, or m/s per unit of `sigma*`; Table 3).
    pub g1: T,
    /// Gain `g_2` (Table 3).
    pub g2: T,
    /// Smallest `abs(lambda_2 x_e + lambda_3)` the inversion uses (the guard of docs/CONVENTIONS.md).
    pub singularity_margin: T,
}

impl<T: Real> Default for SlidingMode<T> {
    /// Table 2 (`phi = 0.5`, `lambda = (1, 6, 1)`), Table 3's gains for `theta_TVR`
    /// (`g = (13.1741, 32.7398)`), guard margin 0.05.
    fn default() -> Self {
        let c = crate::paper::SLIDING_MODE_CONSTANTS;
        let [g1, g2] = crate::paper::SLIDING_MODE_GAINS.intercept.gains;
        Self {
            phi: T::lit(c.phi),
            lambda1: T::lit(c.lambda1),
            lambda2: Lambda2::Fixed(T::lit(c.lambda2)),
            lambda3: T::lit(c.lambda3),
            g1: T::lit(g1),
            g2: T::lit(g2),
            singularity_margin: T::lit(SINGULARITY_MARGIN),
        }
    }
}

/// The guard's default margin (docs/CONVENTIONS.md, the sliding-mode controller made explicit).
const SINGULARITY_MARGIN: f64 = 0.05;

law_params! {
    /// The parameters of eqs. 19-21: name, unit, default (Tables 2 and 3), accepted range.
    SlidingMode, "sliding_mode" {
        spec("g1", "1/s", Some(paper::SLIDING_MODE_GAINS.intercept.gains[0]), Accepted::MagnitudeOrZero, paper::GAIN_BOUNDS,
            "switching gain g_1 of G = diag(g_1, g_2), eq. 21 (Table 3, theta_TVR)") => |c| Some(c.g1), |c, v| c.g1 = v;
        spec("g2", "1/s", Some(paper::SLIDING_MODE_GAINS.intercept.gains[1]), Accepted::MagnitudeOrZero, paper::GAIN_BOUNDS,
            "switching gain g_2 of eq. 21 (Table 3, theta_TVR)") => |c| Some(c.g2), |c, v| c.g2 = v;
        spec("phi", "", Some(paper::SLIDING_MODE_CONSTANTS.phi), Accepted::Magnitude, [0.05, 2.0],
            "boundary layer phi of sat(sigma*), eq. 21 (Table 2)") => |c| Some(c.phi), |c, v| c.phi = v;
        spec("lambda1", "", Some(paper::SLIDING_MODE_CONSTANTS.lambda1), Accepted::Magnitude, [0.1, 10.0],
            "lambda_1 of sigma_1 = lambda_1 x_e, eq. 20 (Table 2)") => |c| Some(c.lambda1), |c, v| c.lambda1 = v;
        spec("lambda2", "1/m", Some(paper::SLIDING_MODE_CONSTANTS.lambda2), Accepted::MagnitudeOrZero, [0.0, 10.0],
            "fixed lambda_2 of sigma_2 = lambda_2 y_e + lambda_3 theta_e, eq. 20 (Table 2)") => |c| match c.lambda2 { Lambda2::Fixed(l) => Some(l), Lambda2::StateDependent { .. } => None },
            |c, v| c.lambda2 = Lambda2::Fixed(v);
        spec("lambda3", "", Some(paper::SLIDING_MODE_CONSTANTS.lambda3), Accepted::Magnitude, [0.1, 10.0],
            "lambda_3 of sigma_2, eq. 20 (Table 2)") => |c| Some(c.lambda3), |c, v| c.lambda3 = v;
        spec("kappa", "", Some(1.0), Accepted::Between(0.0, 1.0), [0.0, 1.0],
            "k of the state-dependent lambda_2 = lambda_3 k / (|x_e| + 1) (the paper's condition)") => |c| match c.lambda2 { Lambda2::StateDependent { kappa } => Some(kappa), Lambda2::Fixed(_) => None },
            |c, v| c.lambda2 = Lambda2::StateDependent { kappa: v };
        spec("singularity_margin", "m", Some(SINGULARITY_MARGIN), Accepted::Magnitude, [0.01, 0.5],
            "smallest |lambda_2 x_e + lambda_3| the inversion of B_0sigma uses (det B_0sigma = lambda_1 times it)") => |c| Some(c.singularity_margin), |c, v| c.singularity_margin = v;
    }
    aliases {}
    invariants |_| Ok(())
}

impl<T: Real> SlidingMode<T> {
    /// Every term of the law for this input (no state; see [`SlidingModeTerms`]).
    #[inline]
    pub fn terms(&self, input: &ControlInput<T>) -> SlidingModeTerms<T> {
        let e = &input.error;
        let (l1, l3) = (self.lambda1, self.lambda3);
        let l2 = match self.lambda2 {
            Lambda2::Fixed(l2) => l2,
            Lambda2::StateDependent { kappa } => l3 * kappa / (e.x.abs() + T::ONE),
        };
        let sigma = [l1 * e.x, l2 * e.y + l3 * e.theta];
        let (sin_e, cos_e) = e.theta.sin_cos();
        let a0 = [l1 * input.v_d * cos_e, l2 * input.v_d * sin_e + l3 * input.w_d];
        let det_factor = l2 * e.x + l3;
        let sigma_star = [-l1.sq() * e.x, l1.sq() * e.x * e.y - det_factor * sigma[1]];
        let margin = self.singularity_margin;
        let guarded = !(det_factor.abs() >= margin);
        let den = if guarded { det_factor.sign_or_one() * margin } else { det_factor };
        // -B^{-1} A with B = [[-l1, l1 y_e], [0, -den]].
        let equivalent = Velocity::new(a0[0] / l1 + e.y * a0[1] / den, a0[1] / den);
        let switching = Velocity::new(
            -self.g1 * saturate(sigma_star[0], self.phi),
            -self.g2 * saturate(sigma_star[1], self.phi),
        );
        SlidingModeTerms {
            sigma,
            sigma_star,
            a0_sigma: a0,
            det_factor,
            lambda2: l2,
            equivalent,
            switching,
            guarded,
        }
    }
}

impl<T: Real> KinematicController<T> for SlidingMode<T> {
    #[inline]
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        let t = self.terms(input);
        ControlOutput { guarded: t.guarded, ..ControlOutput::sum(t.equivalent, t.switching) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PostureError;

    fn input(x: f64, y: f64, th: f64) -> ControlInput<f64> {
        ControlInput { error: PostureError { x, y, theta: th }, v_d: 4.0, w_d: 1.0, dt: 1e-3 }
    }

    #[test]
    fn terms_by_hand() {
        // x_e = 0.5, y_e = 0.2, theta_e = 0.1, lambda = (1, 6, 1):
        // sigma = (0.5, 1.3); det factor = 4; sigma* = (-0.5, 0.1 - 5.2 = -5.1).
        let c = SlidingMode::<f64>::default();
        let t = c.terms(&input(0.5, 0.2, 0.1));
        assert!((t.sigma[0] - 0.5).abs() < 1e-12 && (t.sigma[1] - 1.3).abs() < 1e-12);
        assert!((t.det_factor - 4.0).abs() < 1e-12);
        assert!((t.sigma_star[0] + 0.5).abs() < 1e-12 && (t.sigma_star[1] + 5.1).abs() < 1e-12);
        // A0sigma = (4 cos 0.1, 24 sin 0.1 + 1); w_eq = A2 / 4; v_eq = 4 cos 0.1 + 0.2 A2 / 4.
        let a2 = 24.0 * 0.1f64.sin() + 1.0;
        assert!((t.equivalent.w - a2 / 4.0).abs() < 1e-12);
        assert!((t.equivalent.v - (4.0 * 0.1f64.cos() + 0.2 * a2 / 4.0)).abs() < 1e-12);
        // Both sigma* saturate at phi = 0.5: switching = (+g1 0.5, +g2 0.5).
        let [g1, g2] = paper::SLIDING_MODE_GAINS.intercept.gains;
        assert!((t.switching.v - g1 * 0.5).abs() < 1e-12);
        assert!((t.switching.w - g2 * 0.5).abs() < 1e-12);
    }

    #[test]
    fn guard_at_the_singularity() {
        let c = SlidingMode::<f64>::default();
        let t = c.terms(&input(-1.0 / 6.0, 0.3, 0.2));
        assert!(t.guarded);
        assert!(t.equivalent.v.is_finite() && t.equivalent.w.is_finite());
        let away = c.terms(&input(0.0, 0.3, 0.2));
        assert!(!away.guarded);
    }

    #[test]
    fn state_dependent_lambda2_keeps_det_positive() {
        let c = SlidingMode::<f64> { lambda2: Lambda2::StateDependent { kappa: 1.0 }, ..Default::default() };
        for x in [-100.0, -1.0, -0.1667, 0.0, 3.0] {
            let t = c.terms(&input(x, 0.1, 0.1));
            // lambda_2 x_e + lambda_3 >= lambda_3 / (|x_e| + 1).
            assert!(t.det_factor >= 1.0 / (x.abs() + 1.0) - 1e-15, "x = {x}");
            assert_eq!(t.guarded, t.det_factor < c.singularity_margin, "x = {x}");
        }
    }
}
