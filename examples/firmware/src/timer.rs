//! The control loop as a firmware runs it: the SysTick exception fires at 1 kHz, reads the two
//! wheel encoders, updates the odometry, samples the reference, calls the control step and sets
//! the motor torques. The motors and wheels are the dynamic model of eq. 8, stepped in the same
//! exception after the control work, as a stand-in for the hardware.

use core::cell::RefCell;
use core::sync::atomic::{AtomicBool, Ordering};
use cortex_m::interrupt::{self, Mutex};
use cortex_m::peripheral::SYST;
use cortex_m_rt::exception;
use waylay_core::trajectory::{Circle, Trajectory};
use waylay_core::{DynamicState, Odometry, RobotParams, Tracker};

/// Encoder counts per wheel turn (a 1024-line quadrature encoder).
pub const COUNTS_PER_TURN: u32 = 4096;
/// SysTick reload for 1 ms at the MPS2-AN386's 25 MHz processor clock.
pub const RELOAD: u32 = 25_000 - 1;
/// The control period (s).
pub const DT: f32 = 1e-3;
/// Instructions per SysTick count under `-icount shift=0` (25 MHz counter, 1 ns an instruction).
pub const INSTRUCTIONS_PER_COUNT: u32 = 40;

/// Everything the exception owns.
pub struct Robot {
    /// The control chain.
    pub tracker: Tracker<f32>,
    /// Dead reckoning from the encoders.
    pub odometry: Odometry<f32>,
    /// The reference.
    pub reference: Circle<f32>,
    /// The stand-in hardware: the true state and the plant's parameters.
    pub plant: DynamicState<f32>,
    /// The plant's parameters.
    pub params: RobotParams<f32>,
    /// Wheel angles so far (rad), right and left.
    pub wheel_angles: (f32, f32),
    /// Ticks taken and to take.
    pub ticks: u32,
    /// Ticks to take.
    pub steps: u32,
    /// SysTick counts inside `control_step`, summed and at most.
    pub step_counts: (u64, u32),
    /// SysTick counts of the whole control work (encoders, odometry, reference, step), summed
    /// and at most.
    pub work_counts: (u64, u32),
}

/// The robot, shared with the exception.
pub static ROBOT: Mutex<RefCell<Option<Robot>>> = Mutex::new(RefCell::new(None));
/// Set when the run is over.
pub static DONE: AtomicBool = AtomicBool::new(false);

fn counts(angle: f32) -> i32 {
    let c = angle / core::f32::consts::TAU * COUNTS_PER_TURN as f32;
    (if c < 0.0 { c - 1.0 } else { c }) as i32
}

impl Robot {
    fn tick(&mut self) {
        let begin = SYST::get_current();
        let (right, left) = (counts(self.wheel_angles.0), counts(self.wheel_angles.1));
        let (pose, velocity) = self.odometry.update(right, left, DT);
        let target = self.reference.sample(DT * self.ticks as f32);
        let before = SYST::get_current();
        let torques = crate::control_step(&mut self.tracker, &pose, velocity, &target, DT);
        let after = SYST::get_current();
        let (step, work) = (before.wrapping_sub(after), begin.wrapping_sub(after));
        self.step_counts = (self.step_counts.0 + u64::from(step), self.step_counts.1.max(step));
        self.work_counts = (self.work_counts.0 + u64::from(work), self.work_counts.1.max(work));
        // The hardware: the motors apply the torques for one period; the wheels turn.
        let w0 = self.plant.velocity.to_wheels(self.params.half_track, self.params.wheel_radius);
        self.plant = self.plant.rk4_step(&self.params, torques, DT);
        let w1 = self.plant.velocity.to_wheels(self.params.half_track, self.params.wheel_radius);
        self.wheel_angles.0 += 0.5 * (w0.right + w1.right) * DT;
        self.wheel_angles.1 += 0.5 * (w0.left + w1.left) * DT;
        self.ticks += 1;
    }
}

#[exception]
fn SysTick() {
    interrupt::free(|cs| {
        let mut cell = ROBOT.borrow(cs).borrow_mut();
        if let Some(robot) = cell.as_mut() {
            if robot.ticks < robot.steps {
                robot.tick();
            } else {
                DONE.store(true, Ordering::SeqCst);
            }
        }
    });
}
