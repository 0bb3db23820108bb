//! The classical tracking law of Kanayama, Kimura, Miyazaki and Noguchi (1990), a baseline that
//! none of the paper's tables has.

use super::params::non_negative;
use super::{ControlInput, ControlOutput, KinematicController, ParamError};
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
        Self { kx: T::TWO, ky: T::lit(6.0), ktheta: T::lit(6.0) }
    }
}

const NAMES: &[&str] = &["kx", "ky", "ktheta"];

impl<T: Real> KinematicController<T> for Kanayama<T> {
    #[inline]
    fn update(&mut self, input: &ControlInput<T>) -> ControlOutput<T> {
        let e = &input.error;
        let feedforward = Velocity::new(input.v_d * e.theta.cos(), input.w_d);
        let feedback =
            Velocity::new(self.kx * e.x, input.v_d * (self.ky * e.y + self.ktheta * e.theta.sin()));
        ControlOutput {
            command: Velocity::new(feedforward.v + feedback.v, feedforward.w + feedback.w),
            feedforward,
            feedback,
            guarded: false,
        }
    }
    fn reset(&mut self) {}
    fn param_names(&self) -> &'static [&'static str] {
        NAMES
    }
    fn param(&self, name: &str) -> Option<T> {
        Some(match name {
            "kx" => self.kx,
            "ky" => self.ky,
            "ktheta" => self.ktheta,
            _ => return None,
        })
    }
    fn set_param(&mut self, name: &str, value: T) -> Result<(), ParamError> {
        match name {
            "kx" => self.kx = value,
            "ky" => self.ky = value,
            "ktheta" => self.ktheta = value,
            _ => return Err(ParamError::Unknown { controller: "kanayama", accepted: NAMES }),
        }
        Ok(())
    }
    fn check(&self) -> Result<(), ParamError> {
        non_negative("kx", self.kx)?;
        non_negative("ky", self.ky)?;
        non_negative("ktheta", self.ktheta)
    }
}
