//! The model-predictive law on the device, after the timer's loop: its bounded QP solved at
//! each of 20 periods, the commands as exact f32 bits (the host computes the same ones), and the
//! instructions and stack one solve takes. Without `std` the Hessian's factor is computed at
//! every solve.

use cortex_m::peripheral::SYST;
use cortex_m_semihosting::hprintln;
use waylay_core::{ControlInput, KinematicController, ModelPredictive, PostureError};

/// The MPC the host's test runs too: bounds that bind on the paper's circle.
pub fn law() -> ModelPredictive<f32> {
    let mut mpc = ModelPredictive::<f32>::default();
    mpc.limits.v = Some(6.0);
    mpc.limits.accel = Some(15.0);
    mpc
}

/// The `k`-th period's input: a slowly shrinking error on the paper's circle, one whole MPC period
/// (20 ms) per call, so that every call solves.
pub fn input(k: u32) -> ControlInput<f32> {
    let e = k as f32 * 0.01;
    ControlInput { error: PostureError { x: 0.3 - e, y: 0.2, theta: 0.1 }, v_d: 4.0, w_d: 1.0, dt: 0.02 }
}

/// The periods run.
pub const PERIODS: u32 = 20;

/// Runs the periods on SysTick as a free-running counter, printing the last command's bits,
/// the solves' instructions and the stack of one solve.
pub fn solves(syst: &mut SYST) {
    // The timer's 1 kHz reload would wrap within a solve: the full 24 bits again.
    syst.set_reload(0x00FF_FFFF);
    syst.clear_current();
    let mut mpc = law();
    let (mut total, mut most, mut fallbacks) = (0u64, 0u32, 0u32);
    let mut last = None;
    for k in 0..PERIODS {
        let start = SYST::get_current();
        let out = mpc.update(&input(k));
        let counts = super::elapsed(start, SYST::get_current());
        total += u64::from(counts);
        most = most.max(counts);
        fallbacks += u32::from(out.fallback);
        last = Some(out.command);
    }
    let Some(command) = last else { return };
    super::bits("mpc_v", command.v);
    super::bits("mpc_w", command.w);
    hprintln!("mpc fallbacks {}", fallbacks);
    hprintln!("mpc solve instructions_mean {} max {}", total * 40 / u64::from(PERIODS), u64::from(most) * 40);
    let mut fresh = law();
    // 300 KB: above the 278 KB a solve takes here (a paint used up would read as all of it).
    let used = super::stack_used(300 * 1024, || {
        let _ = fresh.update(&input(0));
    });
    hprintln!("mpc solve stack_bytes {}", used);
}
