//! How much a run costs before it is run, in integration-step equivalents, so that a command can
//! refuse a job that would run for days (each size alone bounded, their product not).

use super::Scenario;
use crate::control::Parameters;
use crate::ControllerKind;

/// What one MPC solve costs, in integration steps: a 10 s paper run at 50 Hz takes 41 ms with
/// the MPC against about 2 ms with the other laws (`cargo bench -p waylay-core --bench mpc`),
/// so a solve ((41 - 2) ms / 500 solves) costs what about 390 steps of 0.2 us do.
pub const QP_SOLVE_STEPS: f64 = 400.0;

/// The work of one run of `s`: its integration steps, plus [`QP_SOLVE_STEPS`] for each solve of
/// the MPC (once per MPC period, or per control tick when that is longer).
///
/// ```
/// use waylay_core::sim::{run_work, Scenario};
/// let s = Scenario::<f64>::paper();
/// assert_eq!(run_work(&s), 10_000.0); // 10 s at 1 ms
/// ```
pub fn run_work(s: &Scenario<f64>) -> f64 {
    let c = &s.closed_loop;
    let steps = (c.horizon / c.dt).ceil();
    if c.controller.kind() != ControllerKind::Mpc {
        return steps;
    }
    let tick = c.dt * f64::from(c.control_every);
    let period = c.controller.param("period").unwrap_or(tick).max(tick);
    steps + QP_SOLVE_STEPS * (c.horizon / period).ceil()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{Controller, ModelPredictive, Parameters};

    #[test]
    fn an_mpc_run_counts_its_solves() {
        let mut s = Scenario::<f64>::paper();
        s.closed_loop.controller = Controller::Mpc(ModelPredictive::default());
        // 10,000 steps and 500 solves at the default 20 ms period.
        assert_eq!(run_work(&s), 10_000.0 + 500.0 * QP_SOLVE_STEPS);
        let _ = s.closed_loop.controller.set_param("period", 1e-4);
        // A period below the control tick solves once a tick.
        assert_eq!(run_work(&s), 10_000.0 + 10_000.0 * QP_SOLVE_STEPS);
    }
}
