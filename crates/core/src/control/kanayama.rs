//! The classical tracking law of Kanayama, Kimura, Miyazaki and Noguchi (1990), a baseline that
//! none of the paper's tables has.

use super::params::law_params;
use super::{ControlInput, ControlOutput, KinematicController};
use crate::paper;
use crate::spec::{spec, Accepted};
use crate::{Real, Velocity};

/// Kanayama's law: `v_c = v_d cos theta_e + K_x x_e`,
/// `w_c = w_d + v_d (K_y y_e + K_theta sin theta_e)`.
///
/// The defaults equal Table 2's backstepping constants, so that it is eq. 22 without the
/// shunting model: the comparison isolates what the shunting filter does.
///
/// ```
/// use waylay_core::{ControlInput, Kanayama, KinematicController, PostureError};
/// let mut c = Kanayama::<f64>::default();
/// let e = PostureError { x: 0.5, y: 0.0, theta: 0.0 };
/// let out = c.update(&ControlInput { error: e, v_d: 4.0, w_d: 1.0, dt: 0.001 });
/// assert_eq!(out.command.v, 5.0); // 4 + 2 * 0.5
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kanayama<T> {
    /// `K_x` (1/s).
    pub kx: T,
    /// `K_y` (1/m^2).
    pub ky: T,
    /// `K_theta` (1/m).
    pub ktheta: T,
}

impl<T: Real> Default for Kanayama<T> {
    /// `K_x = 2, K_y = 6, K_theta = 6` (Table 2's `k`).
    fn default() -> Self {
        let [kx, ky, ktheta] = crate::paper::BACKSTEPPING_K;
        Self { kx: T::lit(kx), ky: T::lit(ky), ktheta: T::lit(ktheta) }
    }
}

law_params! {
    /// The parameters of Kanayama's law; the defaults are Table 2's backstepping `k`.
    Kanayama, "kanayama" {
        spec(
            "kx",
            "1/s",
            Some(paper::BACKSTEPPING_K[0]),
            Accepted::MagnitudeOrZero,
            [0.0, 20.0],
            "K_x of v_c = v_d cos(theta_e) + K_x x_e",
        ) => |c| Some(c.kx), |c, v| c.kx = v;
        spec(
            "ky",
            "1/m^2",
            Some(paper::BACKSTEPPING_K[1]),
            Accepted::MagnitudeOrZero,
            [0.0, 80.0],
            "K_y of w_c = w_d + v_d (K_y y_e + K_theta sin(theta_e))",
        ) => |c| Some(c.ky), |c, v| c.ky = v;
        spec(
            "ktheta",
            "1/m",
            Some(paper::BACKSTEPPING_K[2]),
            Accepted::MagnitudeOrZero,
            [0.0, 40.0],
            "K_theta of w_c",
        ) => |c| Some(c.ktheta), |c, v| c.ktheta = v;
    }
    aliases {}
    invariants |_| Ok(())
}

impl<T: Real> KinematicController<T> for Kanayama<T> {
    #[inline]
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        let e = &input.error;
        let (sin_e, cos_e) = e.theta.sin_cos();
        let feedforward = Velocity::new(input.v_d * cos_e, input.w_d);
        let feedback = Velocity::new(self.kx * e.x, input.v_d * (self.ky * e.y + self.ktheta * sin_e));
        ControlOutput::sum(feedforward, feedback)
    }
}
