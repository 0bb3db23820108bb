//! A control law of one's own, as a firmware author writes it: the law and nothing else. It
//! implements only [`KinematicController::update`] (`reset` has a default for a law without
//! states); the parameters-by-name side that scenario files and tuners use ([`Parameters`],
//! derived for waylay's own laws from one table each) is not needed to run it. The code is
//! `no_std` (only `core`), in `f32` as on a Cortex-M4F; `main` prints one step on the host:
//!
//! ```sh
//! cargo run -p waylay-core --example custom_law
//! ```
//!
//! [`Parameters`]: waylay_core::Parameters
#![no_std]
// The host's `println!` for `main` only; the law uses `core` alone.
extern crate std;

use waylay_core::{ControlInput, ControlOutput, KinematicController, PostureError, Real, Velocity};

/// Kanayama's law (`v_c = v_d cos theta_e + k_x x_e`, `w_c = w_d + v_d (k_y y_e + k_theta sin
/// theta_e)`) with gains of one's own robot: `k_x` (1/s), `k_y` (1/m^2), `k_theta` (1/m).
struct MyLaw {
    k_x: f32,
    k_y: f32,
    k_theta: f32,
}

impl KinematicController<f32> for MyLaw {
    fn update(&mut self, input: &ControlInput<f32>) -> ControlOutput<f32> {
        let e = &input.error;
        // The core's `Real::sin_cos` (libm), not std's, which firmware does not have.
        let (sin_e, cos_e) = Real::sin_cos(e.theta);
        let feedforward = Velocity::new(input.v_d * cos_e, input.w_d);
        let feedback = Velocity::new(self.k_x * e.x, input.v_d * (self.k_y * e.y + self.k_theta * sin_e));
        ControlOutput::sum(feedforward, feedback)
    }
}

#[cfg_attr(test, allow(dead_code))]
fn main() {
    let mut law = MyLaw { k_x: 2.0, k_y: 6.0, k_theta: 6.0 };
    // 0.1 m behind the reference, on its path, heading right: a TurtleBot3's 0.2 m/s at 50 Hz.
    let error = PostureError { x: 0.1, y: 0.0, theta: 0.0 };
    let out = law.update(&ControlInput { error, v_d: 0.2, w_d: 0.0, dt: 0.02 });
    std::println!("v_c = {:.3} m/s, w_c = {:.3} rad/s", out.command.v, out.command.w);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(x: f32, y: f32, theta: f32) -> Velocity<f32> {
        let mut law = MyLaw { k_x: 2.0, k_y: 6.0, k_theta: 6.0 };
        let error = PostureError { x, y, theta };
        law.update(&ControlInput { error, v_d: 0.2, w_d: 0.1, dt: 0.02 }).command
    }

    #[test]
    fn by_hand() {
        // Behind on the path: v_c = 0.2 + 2 * 0.1, w_c = w_d.
        assert_eq!(step(0.1, 0.0, 0.0), Velocity::new(0.4, 0.1));
        // Beside it, heading away: w_c = 0.1 + 0.2 (6 * 0.05 + 6 sin 0.1) = 0.279 800 1...
        let c = step(0.0, 0.05, 0.1);
        assert!((c.v - 0.2 * 0.1f32.cos()).abs() < 1e-7, "{c:?}");
        assert!((c.w - 0.279_800_1).abs() < 1e-6, "{c:?}");
    }
}
