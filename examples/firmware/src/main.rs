//! The paper's circle scenario on a Cortex-M4F, in f32, at 1 kHz for 10 s: the interception
//! heading, the sliding-mode controller and the dynamic controller from `waylay-core`, with the
//! dynamic plant stepped on the device as a stand-in for the motors.
//!
//! Prints, through semihosting, the run's summary with every number as its exact f32 bits, then
//! how many instructions one control step takes and how much stack it uses; then runs the loop as
//! a firmware does (`timer`): from the SysTick exception at 1 kHz, with the pose from wheel-encoder
//! odometry, and reports its cost and the share of an 80 MHz Cortex-M4F it takes; last, the
//! model-predictive law's bounded QP solved on the device (`mpc`). Exits with 0 (a panic exits
//! with 1).

#![no_std]
#![no_main]

mod mpc;
mod timer;

use core::panic::PanicInfo;
use cortex_m::peripheral::{syst::SystClkSource, Peripherals, SYST};
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use waylay_core::closed_loop::{ClosedLoop, LoopConfig, Metrics};
use waylay_core::trajectory::{Circle, Trajectory};
use waylay_core::{
    Controller, DynamicController, DynamicState, HeadingStrategy, Odometry, Pose, RobotParams, TargetState,
    Torques, Tracker, Velocity,
};

/// The control step a firmware calls from its 1 kHz timer interrupt: measured pose and body
/// velocity and the reference in, wheel torques (N m) out. No heap, no panicking path.
#[inline(never)]
pub fn control_step(
    tracker: &mut Tracker<f32>,
    pose: &Pose<f32>,
    velocity: Velocity<f32>,
    reference: &TargetState<f32>,
    dt: f32,
) -> Torques<f32> {
    tracker.tick(pose, velocity, reference, dt).torque.torques
}

/// Ends the program through semihosting with `status` (QEMU exits with its code).
fn exit(status: debug::ExitStatus) -> ! {
    debug::exit(status);
    loop {
        cortex_m::asm::wfi();
    }
}

fn bits(name: &str, v: f32) {
    hprintln!("{} {:#010x} {}", name, v.to_bits(), v);
}

fn summary(m: &Metrics<f32>, s: &DynamicState<f32>) {
    hprintln!("steps {}", m.steps);
    bits("x", s.pose.x);
    bits("y", s.pose.y);
    bits("theta", s.pose.theta);
    bits("v", s.velocity.v);
    bits("w", s.velocity.w);
    bits("itse_tracking", m.tracking.itse);
    bits("itse_control", m.control.itse);
    bits("iae_tracking", m.tracking.iae);
    bits("convergence_tracking", m.tracking.convergence_time.unwrap_or(-1.0));
    bits("torque_energy", m.torque_energy);
    bits("mechanical_energy", m.mechanical_energy);
    bits("tv_v", m.tv_v);
    bits("tv_w", m.tv_w);
    bits("peak_torque", m.peak_torque);
}

/// Instructions between two SysTick readings (a 24-bit down counter; 40 instructions a count
/// under `-icount shift=0` with the 25 MHz processor clock).
fn elapsed(start: u32, end: u32) -> u32 {
    start.wrapping_sub(end) & 0x00FF_FFFF
}

/// Stack bytes `f` uses, by painting `depth` bytes of the free stack below the current frame
/// first.
fn stack_used(depth: usize, f: impl FnOnce()) -> usize {
    const PAINT: u32 = 0xDEAD_BEEF;
    let sp = cortex_m::register::msp::read() as usize;
    let bottom = sp - depth;
    let top = sp - 256; // leave the caller's frame alone
    let mut a = bottom;
    while a < top {
        // SAFETY: [bottom, top) is unused stack below the current frame, inside RAM.
        unsafe { core::ptr::write_volatile(a as *mut u32, PAINT) };
        a += 4;
    }
    f();
    let mut a = bottom;
    // SAFETY: as above; reads of painted words.
    while a < top && unsafe { core::ptr::read_volatile(a as *const u32) } == PAINT {
        a += 4;
    }
    sp - a
}

#[entry]
fn main() -> ! {
    paper_run();
    let Some(mut p) = Peripherals::take() else {
        exit(debug::EXIT_FAILURE);
    };
    p.SYST.set_clock_source(SystClkSource::Core);
    p.SYST.set_reload(0x00FF_FFFF);
    p.SYST.clear_current();
    p.SYST.enable_counter();
    let config = LoopConfig::<f32>::paper();
    let tracker = time_control_step(&config);
    report_stack(tracker);
    from_the_timer(&mut p.SYST, &config);
    mpc::solves(&mut p.SYST);
    exit(debug::EXIT_SUCCESS)
}

/// 1. The paper's run through the same closed loop as the host's simulator.
fn paper_run() {
    let mut run = ClosedLoop::new(LoopConfig::<f32>::paper(), Circle::paper());
    loop {
        match run.step(None, Torques::default(), &mut ()) {
            Ok(true) => {}
            Ok(false) => break,
            Err(_) => {
                hprintln!("the run failed");
                exit(debug::EXIT_FAILURE);
            }
        }
    }
    hprintln!("summary");
    summary(&run.metrics(), run.state());
}

/// 2. The control step alone, timed by SysTick (already counting), on the paper's ticks.
///
/// Returns the tracker as the run left it.
fn time_control_step(config: &LoopConfig<f32>) -> Tracker<f32> {
    let circle = Circle::<f32>::paper();
    let mut tracker = Tracker::new(
        HeadingStrategy::intercept(),
        Controller::sliding_mode(),
        DynamicController::new(RobotParams::paper()),
    );
    let mut state = config.initial;
    let (mut total, mut most) = (0u64, 0u32);
    for k in 0..config.steps() {
        let t = config.dt * k as f32;
        let target = circle.sample(t);
        let start = SYST::get_current();
        let torques = control_step(&mut tracker, &state.pose, state.velocity, &target, config.dt);
        let counts = elapsed(start, SYST::get_current());
        total += u64::from(counts);
        most = most.max(counts);
        state = state.rk4_step(&config.plant, torques, config.dt);
    }
    hprintln!("control_step systick_counts_total {} over {} steps, max {}", total, config.steps(), most);
    hprintln!("control_step instructions_mean {}", total * 40 / config.steps() as u64);
    tracker
}

/// The stack one control step uses, and the tracker's state.
fn report_stack(mut tracker: Tracker<f32>) {
    let target = Circle::<f32>::paper().sample(0.0);
    let used = stack_used(16 * 1024, || {
        let _ = control_step(
            &mut tracker,
            &Pose::new(6.0, 2.0, core::f32::consts::PI),
            Velocity::default(),
            &target,
            1e-3,
        );
    });
    hprintln!("control_step stack_bytes {}", used);
    hprintln!("tracker_state_bytes {}", core::mem::size_of::<Tracker<f32>>());
}

/// 3. The loop as a firmware runs it: 10 s of 1 kHz SysTick exceptions with encoder odometry.
fn from_the_timer(syst: &mut SYST, config: &LoopConfig<f32>) {
    let tracker = Tracker::new(
        HeadingStrategy::intercept(),
        Controller::sliding_mode(),
        DynamicController::new(RobotParams::paper()),
    );
    let params = RobotParams::<f32>::paper();
    let robot = timer::Robot {
        tracker,
        odometry: Odometry::new(
            config.initial.pose,
            params.half_track,
            params.wheel_radius,
            timer::COUNTS_PER_TURN,
        ),
        reference: Circle::paper(),
        plant: config.initial,
        params,
        wheel_angles: (0.0, 0.0),
        ticks: 0,
        steps: config.steps() as u32,
        step_counts: (0, 0),
        work_counts: (0, 0),
    };
    cortex_m::interrupt::free(|cs| timer::ROBOT.borrow(cs).replace(Some(robot)));
    syst.disable_counter();
    syst.set_reload(timer::RELOAD);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    while !timer::DONE.load(core::sync::atomic::Ordering::SeqCst) {
        cortex_m::asm::wfi();
    }
    syst.disable_interrupt();
    cortex_m::interrupt::free(|cs| {
        let cell = timer::ROBOT.borrow(cs).borrow();
        let Some(r) = cell.as_ref() else { return };
        let per = u64::from(timer::INSTRUCTIONS_PER_COUNT);
        let n = u64::from(r.ticks.max(1));
        let (step_mean, work_mean) = (r.step_counts.0 * per / n, r.work_counts.0 * per / n);
        hprintln!("timer ticks {}", r.ticks);
        hprintln!(
            "timer control_step instructions_mean {} max {}",
            step_mean,
            u64::from(r.step_counts.1) * per
        );
        hprintln!(
            "timer control_work instructions_mean {} max {}",
            work_mean,
            u64::from(r.work_counts.1) * per
        );
        // 80,000 cycles a millisecond at 80 MHz; counted here as one instruction a cycle.
        hprintln!("timer share_of_80mhz_per_mille {}", work_mean * 1000 / 80_000);
        let target = r.reference.sample(timer::DT * r.ticks as f32);
        let err = r.plant.pose.distance(&target.pose);
        let drift = r.plant.pose.distance(&r.odometry.pose);
        hprintln!("timer final_distance_to_target_m {}", err);
        hprintln!("timer odometry_drift_m {}", drift);
    });
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    exit(debug::EXIT_FAILURE)
}
