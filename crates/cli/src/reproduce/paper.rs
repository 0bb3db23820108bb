//! The paper's side of the reproduction: its published rows (from `waylay_core::paper`) and the
//! conventions we run it with, in words (`docs/CONVENTIONS.md`).

use serde::Serialize;
use waylay_core::paper::{self, TunedRow};
use waylay_core::{ControllerKind, HeadingKind};
use waylay_scenario::ScenarioFile;

/// One row of the paper's Tables 3, 5 and 6.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PaperRow {
    /// Tuned gains (g1, g2) or (A, B = D).
    pub gains: [f64; 2],
    /// J_ITSE.
    pub j_itse: f64,
    /// Convergence time (s), Table 5.
    pub convergence_s: f64,
}

impl From<TunedRow> for PaperRow {
    fn from(r: TunedRow) -> Self {
        Self { gains: r.gains, j_itse: r.j_itse, convergence_s: r.convergence_s }
    }
}

/// The paper's published numbers for a controller and one of its headings
/// (`waylay_core::paper`); `None` for the anchors.
pub fn paper_row(controller: ControllerKind, heading: HeadingKind) -> Option<PaperRow> {
    match controller {
        ControllerKind::SlidingMode => paper::SLIDING_MODE_GAINS.get(heading).map(Into::into),
        _ => paper::BACKSTEPPING_GAINS.get(heading).map(Into::into),
    }
}

/// The paper's Table 4 (time reductions of theta_TVR, %).
pub fn paper_reduction(controller: ControllerKind, versus: HeadingKind) -> f64 {
    let row = match controller {
        ControllerKind::SlidingMode => paper::TIME_REDUCTION_PCT.sliding_mode,
        _ => paper::TIME_REDUCTION_PCT.backstepping,
    };
    if versus == HeadingKind::Reference {
        row[0]
    } else {
        row[1]
    }
}

/// The conventions this reproduction uses, in words (docs/CONVENTIONS.md).
pub fn conventions(f: &ScenarioFile) -> Vec<String> {
    let t = &f.tune;
    vec![
        "Errata of docs/CONVENTIONS.md applied (eq. 1 S(q), eq. 4, eq. 8 with v', eq. 20 B_0sigma and sigma*, sat, eq. 15's second branch, eq. 27 circle of radius 4 m).".into(),
        "Dynamic controller: computed torque on eq. 8 with a first-order velocity loop, K_v = K_w = 50 1/s (convention 1); the kinematic plant is ideal (v = v_c, w = w_c).".into(),
        format!("Integration: RK4, dt = {} s, horizon {} s; commands and torques held over each step (convention 2).", f.scenario.closed_loop.dt, f.scenario.closed_loop.horizon),
        "Eq. 15 uses v_i = max(|v|, 0.1 m/s); asin argument outside [-1, 1] falls back to the line of sight; a target faster along the bearing gives the constant-bearing course (convention 3).".into(),
        "theta_TVR blends to theta_r within 0.05 m of the target; theta_TR has no blend (convention 4).".into(),
        "Controllers are fed the reference's w_d, as the paper.".into(),
        "J = integral of t (x_e^2 + y_e^2 + theta_e^2) dt by the trapezoidal rule; tuned on the control error (each heading's own theta_e), as the paper's J; the tracking error (theta_e = theta_r - theta) is reported beside it (convention 5).".into(),
        "Convergence: the first time after which |x_e|, |y_e| <= 0.05 m and |theta_e| <= 0.05 rad hold to the horizon (convention 6); reported on both errors.".into(),
        "Energy: integral (T_R^2 + T_L^2) dt and integral (|T_R w_R| + |T_L w_L|) dt; oscillation: total variation of v_c and w_c (convention 7). On the ideal plant the torques are those eq. 8 needs for each command step.".into(),
        format!(
            "PSO: MATLAB particleswarm semantics (convention 8), swarm {}, stall window {} at tolerance {:e}, at most {} iterations, bounds [{}, {}], seed {}; the inertia rule runs after every iteration (see the tune module); a run with |v_c| > {} m/s or |w_c| > {} rad/s, or a non-finite state, costs {:e}.",
            t.swarm.swarm_size_for(2),
            t.swarm.max_stall_iterations,
            t.swarm.function_tolerance,
            t.swarm.max_iterations_for(2),
            paper::GAIN_BOUNDS[0],
            paper::GAIN_BOUNDS[1],
            t.seed,
            t.command_bound.v,
            t.command_bound.w,
            t.penalty
        ),
        "FOSMC: Table 2 (phi = 0.5, lambda = (1, 6, 1)) with the singularity guard |lambda_2 x_e + lambda_3| >= 0.05; backstepping: Table 2 (k = (2, 6, 6)), V_x advanced exactly over each step.".into(),
    ]
}
