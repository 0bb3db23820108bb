//! The ABI's functions: a tracker (the control tick of Fig. 1b, `waylay_core::Tracker`), the
//! plants a firmware simulates as the stand-in for its motors, wheel-encoder odometry, and the
//! paper's robot and circle.

use crate::abi::*;
use core::ffi::{c_char, CStr};
use waylay_core::closed_loop::{servo_step, LoopConfig};
use waylay_core::trajectory::{Circle, Trajectory};
use waylay_core::{Controller, ControllerKind, HeadingStrategy, Odometry, Parameters, Tracker};

/// 8-byte words a [`WaylayTracker`] holds (2,560 bytes).
pub const WAYLAY_TRACKER_WORDS: usize = 320;
/// 8-byte words a [`WaylayOdometry`] holds.
pub const WAYLAY_ODOMETRY_WORDS: usize = 8;

/// Storage for a tracker, owned by the caller (static, on the stack, in a struct); opaque.
#[repr(C)]
pub struct WaylayTracker {
    /// The tracker: only the functions read or write it.
    pub opaque: [u64; WAYLAY_TRACKER_WORDS],
}

/// Storage for wheel-encoder odometry, owned by the caller; opaque.
#[repr(C)]
pub struct WaylayOdometry {
    /// The odometry: only the functions read or write it.
    pub opaque: [u64; WAYLAY_ODOMETRY_WORDS],
}

/// Marks storage that an `_init` wrote.
const MAGIC: u64 = 0x7761_796c_6179_0001;

/// `repr(C)`: the magic is the storage's first 8 bytes, where `tracker_state` reads it.
#[repr(C)]
struct TrackerState {
    #[allow(dead_code)]
    magic: u64,
    tracker: Tracker<f32>,
    config: LoopConfig<f32>,
}

/// `repr(C)`: the magic first, as in [`TrackerState`].
#[repr(C)]
struct OdometryState {
    #[allow(dead_code)]
    magic: u64,
    odometry: Odometry<f32>,
}

const _: () =
    assert!(size_of::<TrackerState>() <= 8 * WAYLAY_TRACKER_WORDS && align_of::<TrackerState>() <= 8);
const _: () =
    assert!(size_of::<OdometryState>() <= 8 * WAYLAY_ODOMETRY_WORDS && align_of::<OdometryState>() <= 8);

/// `Err` unless every value is finite.
fn finite(values: &[f32]) -> Result<(), WaylayStatus> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(WaylayStatus::NotFinite)
    }
}

fn status(r: Result<(), WaylayStatus>) -> WaylayStatus {
    r.err().unwrap_or(WaylayStatus::Ok)
}

/// A shared reference to the caller's object, or `NullPointer`.
///
/// # Safety
/// `p` is NULL or points to a live, aligned `T` (the C API's contract).
unsafe fn get<'a, T>(p: *const T) -> Result<&'a T, WaylayStatus> {
    // SAFETY: not NULL here; validity and alignment are the caller's contract.
    unsafe { p.as_ref() }.ok_or(WaylayStatus::NullPointer)
}

/// A mutable reference to the caller's object, or `NullPointer`.
///
/// # Safety
/// `p` is NULL or points to a live, aligned `T` that nothing else accesses during the call.
unsafe fn get_mut<'a, T>(p: *mut T) -> Result<&'a mut T, WaylayStatus> {
    // SAFETY: as `get`, and the caller does not alias it during the call.
    unsafe { p.as_mut() }.ok_or(WaylayStatus::NullPointer)
}

fn robot_values(r: &WaylayRobot) -> [f32; 7] {
    [r.half_track, r.wheel_radius, r.mass, r.platform_mass, r.inertia, r.wheel_inertia, r.com_offset]
}

/// A robot of finite values ([`WaylayStatus::NotFinite`] else), each within its range as the
/// core checks it ([`waylay_core::RobotParams::check`]: a physical magnitude, `m_c <= m`).
fn check_robot(r: &WaylayRobot) -> Result<(), WaylayStatus> {
    finite(&robot_values(r))?;
    r.check().map_err(|_| WaylayStatus::OutOfRange)
}

fn heading(kind: u32) -> Result<HeadingStrategy<f32>, WaylayStatus> {
    match kind {
        k if k == WaylayHeading::Reference as u32 => Ok(HeadingStrategy::Reference),
        k if k == WaylayHeading::LineOfSight as u32 => Ok(HeadingStrategy::line_of_sight()),
        k if k == WaylayHeading::Intercept as u32 => Ok(HeadingStrategy::intercept()),
        _ => Err(WaylayStatus::Unsupported),
    }
}

fn controller(kind: u32) -> Result<Controller<f32>, WaylayStatus> {
    let kind = match kind {
        k if k == WaylayControllerKind::SlidingMode as u32 => ControllerKind::SlidingMode,
        k if k == WaylayControllerKind::Backstepping as u32 => ControllerKind::Backstepping,
        k if k == WaylayControllerKind::Kanayama as u32 => ControllerKind::Kanayama,
        _ => return Err(WaylayStatus::Unsupported),
    };
    Ok(Controller::of_kind(kind))
}

fn init_tracker(t: &mut WaylayTracker, c: &WaylayConfig) -> Result<(), WaylayStatus> {
    check_robot(&c.model)?;
    finite(&[c.velocity_loop.k_v, c.velocity_loop.k_w])?;
    if !c.limits.is_finite() {
        return Err(WaylayStatus::NotFinite);
    }
    let config = LoopConfig {
        model: c.model,
        plant: c.model,
        velocity_loop: c.velocity_loop,
        limits: c.limits.core(),
        strategy: heading(c.heading)?,
        controller: controller(c.controller)?,
        ..LoopConfig::paper()
    };
    let state = TrackerState { magic: MAGIC, tracker: config.tracker(), config };
    let slot = t.opaque.as_mut_ptr().cast::<TrackerState>();
    // SAFETY: `opaque` is at least as large as `TrackerState` and 8-aligned (u64 words), which
    // is enough (the assertions above); `write` does not read or drop what was there.
    unsafe { slot.write(state) };
    Ok(())
}

fn tracker_state(t: &mut WaylayTracker) -> Result<&mut TrackerState, WaylayStatus> {
    if t.opaque[0] != MAGIC {
        return Err(WaylayStatus::NotInitialised);
    }
    // SAFETY: the magic says `waylay_tracker_init` wrote a `TrackerState` here (the one type
    // written to this storage), so it is initialised and aligned; `t` is borrowed uniquely.
    Ok(unsafe { &mut *t.opaque.as_mut_ptr().cast::<TrackerState>() })
}

/// Sets up a tracker in `tracker` from `config`: the heading and controller with their
/// defaults, told the robot's limits, and the dynamic controller (eq. 8) on `config.model`.
///
/// # Safety
/// `tracker` and `config` are NULL or point to live objects of their types.
#[no_mangle]
pub unsafe extern "C" fn waylay_tracker_init(
    tracker: *mut WaylayTracker,
    config: *const WaylayConfig,
) -> WaylayStatus {
    // SAFETY: forwarded contract.
    status((|| unsafe { init_tracker(get_mut(tracker)?, get(config)?) })())
}

/// Sets the controller's parameter `name` (a NUL-terminated name of its specs: `g1`, `k2`, ...;
/// docs/SCENARIO.md lists them) to `value`, and resets the tracker. A value outside the
/// parameter's range is refused and the gain kept.
///
/// # Safety
/// `tracker` is NULL or points to a tracker; `name` is NULL or a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn waylay_controller_set(
    tracker: *mut WaylayTracker,
    name: *const c_char,
    value: f32,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let t = tracker_state(unsafe { get_mut(tracker)? })?;
        if name.is_null() {
            return Err(WaylayStatus::NullPointer);
        }
        // SAFETY: not NULL, and NUL-terminated by the contract.
        let name = unsafe { CStr::from_ptr(name) }.to_str().map_err(|_| WaylayStatus::UnknownName)?;
        finite(&[value])?;
        let mut next = t.config.controller;
        next.set_param(name, value).map_err(|_| WaylayStatus::UnknownName)?;
        next.check().map_err(|_| WaylayStatus::OutOfRange)?;
        t.config.controller = next;
        t.tracker = t.config.tracker();
        Ok(())
    };
    status(run())
}

/// Resets the tracker's controller and heading states (integrators, filters).
///
/// # Safety
/// `tracker` is NULL or points to a tracker.
#[no_mangle]
pub unsafe extern "C" fn waylay_tracker_reset(tracker: *mut WaylayTracker) -> WaylayStatus {
    // SAFETY: forwarded contract.
    status((|| unsafe { tracker_state(get_mut(tracker)?) }.map(|t| t.tracker.reset()))())
}

/// One control step of period `dt` (s): from the measured `pose` and body `velocity` and the
/// `target`, the heading, the posture error (eqs. 4-7), the kinematic controller and the
/// dynamic controller (eq. 8), into `out`.
///
/// # Safety
/// Every pointer is NULL or points to a live object of its type; `out` is not read.
#[no_mangle]
pub unsafe extern "C" fn waylay_tracker_step(
    tracker: *mut WaylayTracker,
    pose: *const WaylayPose,
    velocity: *const WaylayVelocity,
    target: *const WaylayTarget,
    dt: f32,
    out: *mut WaylayCommand,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (t, p, u, r, out) = unsafe {
            (tracker_state(get_mut(tracker)?)?, get(pose)?, get(velocity)?, get(target)?, get_mut(out)?)
        };
        finite(&[p.x, p.y, p.theta, u.v, u.w, r.pose.x, r.pose.y, r.pose.theta, r.v, r.w, r.accel])?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(WaylayStatus::BadPeriod);
        }
        let tick = t.tracker.tick(p, *u, r, dt);
        let (cmd_vel, limited) = t.config.cmd_vel(tick.control.command, &t.tracker.dynamic);
        let flag = |on: bool, f: u32| if on { f } else { 0 };
        *out = WaylayCommand {
            cmd_vel,
            torques: tick.torque.torques,
            theta_d: tick.heading.theta,
            flags: flag(limited != Default::default(), WAYLAY_LIMITED)
                | flag(tick.torque.torque_saturated, WAYLAY_TORQUE_SATURATED)
                | flag(tick.control.guarded, WAYLAY_GUARDED)
                | flag(tick.heading.intercept.interception().is_some(), WAYLAY_INTERCEPT_PREDICTED),
        };
        Ok(())
    };
    status(run())
}

/// The dynamic plant (eqs. 1 and 8) driven by `torques` over `h` (s), one RK4 step of `state`.
///
/// # Safety
/// Every pointer is NULL or points to a live object of its type.
#[no_mangle]
pub unsafe extern "C" fn waylay_dynamic_step(
    state: *mut WaylayState,
    plant: *const WaylayRobot,
    torques: *const WaylayTorques,
    h: f32,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (s, p, tau) = unsafe { (get_mut(state)?, get(plant)?, get(torques)?) };
        check_robot(p)?;
        finite(&[s.pose.x, s.pose.y, s.pose.theta, s.velocity.v, s.velocity.w, tau.right, tau.left])?;
        if !(h.is_finite() && h > 0.0) {
            return Err(WaylayStatus::BadPeriod);
        }
        *s = s.rk4_step(p, *tau, h);
        Ok(())
    };
    status(run())
}

/// A velocity servo's wheels (a first-order lag of `time_constant` s) following `command` over
/// `h` (s), held within `limits`: one RK4 step of `state`, as the simulator's servo plant.
///
/// # Safety
/// Every pointer is NULL or points to a live object of its type.
#[no_mangle]
pub unsafe extern "C" fn waylay_servo_step(
    state: *mut WaylayState,
    command: *const WaylayVelocity,
    robot: *const WaylayRobot,
    time_constant: f32,
    limits: *const WaylayLimits,
    h: f32,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (s, u, r, l) = unsafe { (get_mut(state)?, get(command)?, get(robot)?, get(limits)?) };
        check_robot(r)?;
        finite(&[s.pose.x, s.pose.y, s.pose.theta, s.velocity.v, s.velocity.w, u.v, u.w, time_constant])?;
        if !l.is_finite() {
            return Err(WaylayStatus::NotFinite);
        }
        if !(time_constant > 0.0 && h.is_finite() && h > 0.0 && h <= time_constant) {
            return Err(if h > 0.0 { WaylayStatus::OutOfRange } else { WaylayStatus::BadPeriod });
        }
        let k = 1.0 / time_constant;
        let servo = WaylayVelocityLoop { k_v: k, k_w: k };
        *s = servo_step(s, *u, &servo, &l.core(), r, h).0;
        Ok(())
    };
    status(run())
}

/// Starts wheel-encoder odometry at `start`, counters at 0, for wheels of `wheel_radius` (m)
/// `2 half_track` (m) apart with encoders of `counts_per_turn` counts a turn.
///
/// # Safety
/// `odometry` and `start` are NULL or point to live objects of their types.
#[no_mangle]
pub unsafe extern "C" fn waylay_odometry_init(
    odometry: *mut WaylayOdometry,
    start: *const WaylayPose,
    half_track: f32,
    wheel_radius: f32,
    counts_per_turn: u32,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (o, p) = unsafe { (get_mut(odometry)?, get(start)?) };
        finite(&[p.x, p.y, p.theta, half_track, wheel_radius])?;
        if !(half_track > 0.0 && wheel_radius > 0.0 && counts_per_turn > 0) {
            return Err(WaylayStatus::OutOfRange);
        }
        let state = OdometryState {
            magic: MAGIC,
            odometry: Odometry::new(*p, half_track, wheel_radius, counts_per_turn),
        };
        // SAFETY: the storage fits and aligns an `OdometryState` (the assertions above).
        unsafe { o.opaque.as_mut_ptr().cast::<OdometryState>().write(state) };
        Ok(())
    };
    status(run())
}

/// Takes the encoders' counters `(right, left)` (they may wrap) after `dt` (s); writes the pose
/// and the body velocity over the period.
///
/// # Safety
/// Every pointer is NULL or points to a live object of its type.
#[no_mangle]
pub unsafe extern "C" fn waylay_odometry_update(
    odometry: *mut WaylayOdometry,
    right: i32,
    left: i32,
    dt: f32,
    pose: *mut WaylayPose,
    velocity: *mut WaylayVelocity,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (o, p, u) = unsafe { (get_mut(odometry)?, get_mut(pose)?, get_mut(velocity)?) };
        if o.opaque[0] != MAGIC {
            return Err(WaylayStatus::NotInitialised);
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(WaylayStatus::BadPeriod);
        }
        // SAFETY: the magic says `waylay_odometry_init` wrote an `OdometryState` here.
        let state = unsafe { &mut *o.opaque.as_mut_ptr().cast::<OdometryState>() };
        (*p, *u) = state.odometry.update(right, left, dt);
        Ok(())
    };
    status(run())
}

/// The paper's robot (Table 1) into `robot`, and its velocity-loop gain K = 50 1/s into `gains`.
///
/// # Safety
/// Both pointers are NULL or point to live objects of their types.
#[no_mangle]
pub unsafe extern "C" fn waylay_paper_robot(
    robot: *mut WaylayRobot,
    gains: *mut WaylayVelocityLoop,
) -> WaylayStatus {
    // SAFETY: forwarded contract.
    status((|| unsafe {
        *get_mut(robot)? = WaylayRobot::paper();
        *get_mut(gains)? = LoopConfig::<f32>::paper().velocity_loop;
        Ok(())
    })())
}

/// The paper's circle (Table 2) into `circle`.
///
/// # Safety
/// `circle` is NULL or points to a live `WaylayCircle`.
#[no_mangle]
pub unsafe extern "C" fn waylay_paper_circle(circle: *mut WaylayCircle) -> WaylayStatus {
    // SAFETY: forwarded contract.
    status(unsafe { get_mut(circle) }.map(|c| *c = Circle::paper()))
}

/// The circle's state at `t` (s) into `target`.
///
/// # Safety
/// Both pointers are NULL or point to live objects of their types.
#[no_mangle]
pub unsafe extern "C" fn waylay_circle_sample(
    circle: *const WaylayCircle,
    t: f32,
    target: *mut WaylayTarget,
) -> WaylayStatus {
    let run = || -> Result<(), WaylayStatus> {
        // SAFETY: forwarded contract.
        let (c, out) = unsafe { (get(circle)?, get_mut(target)?) };
        finite(&[c.center_x, c.center_y, c.radius, c.speed, c.start_angle, t])?;
        if c.radius <= 0.0 {
            return Err(WaylayStatus::OutOfRange);
        }
        *out = c.sample(t);
        Ok(())
    };
    status(run())
}

/// The paper's start pose (Table 2): `(6, 2, pi)`.
///
/// # Safety
/// `pose` is NULL or points to a live `WaylayPose`.
#[no_mangle]
pub unsafe extern "C" fn waylay_paper_start(pose: *mut WaylayPose) -> WaylayStatus {
    // SAFETY: forwarded contract.
    status(unsafe { get_mut(pose) }.map(|p| *p = LoopConfig::<f32>::paper().initial.pose))
}
