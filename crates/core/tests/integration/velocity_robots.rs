//! The robot's side of the loop: command latency, the servo's lag at every step whatever the
//! control rate, and the limits its true state keeps.

use proptest::prelude::*;
use waylay_core::closed_loop::{ClosedLoop, LoopConfig, PlantKind, StepRecord};
use waylay_core::trajectory::Circle;
use waylay_core::{CommandLimits, Velocity};

fn records(config: LoopConfig<f64>) -> Vec<StepRecord<f64>> {
    let mut seen = Vec::new();
    let mut run = ClosedLoop::new(config, Circle::paper());
    while run.step(None, Default::default(), &mut |r: &StepRecord<f64>| seen.push(*r)).unwrap() {}
    seen
}

#[test]
fn a_command_arrives_latency_ticks_late_and_the_robot_holds_its_start_until_then() {
    // The kinematic plant takes the command it holds as its velocity: at tick k, tick k-2's.
    let config = LoopConfig {
        plant_kind: PlantKind::Kinematic,
        latency_ticks: 2,
        horizon: 0.2,
        ..LoopConfig::paper()
    };
    let seen = records(config);
    assert_eq!((seen[0].velocity, seen[1].velocity), (Velocity::default(), Velocity::default()));
    for k in 2..seen.len() - 1 {
        assert_eq!(seen[k].velocity, seen[k - 2].command, "step {k}");
    }
}

#[test]
fn the_servo_lags_at_every_step_between_ticks_of_a_slow_command() {
    // 10 Hz commands (100 steps of 1 ms) into a servo of 50 ms: the velocity moves within a tick,
    // by the lag's share 1 - exp(-dt / tau) of what is left at each step.
    let config = LoopConfig {
        plant_kind: PlantKind::Servo,
        velocity_loop: waylay_core::VelocityLoop { k_v: 20.0, k_w: 20.0 },
        control_every: 100,
        horizon: 0.3,
        ..LoopConfig::paper()
    };
    let seen = records(config);
    let target = seen[0].command.v;
    let (v1, v2) = (seen[1].velocity.v, seen[2].velocity.v);
    let share = 1.0 - (-0.02_f64).exp();
    assert!((v1 - target * share).abs() < 1e-9 * target.abs(), "{v1} against {}", target * share);
    assert!((v2 - v1 - (target - v1) * share).abs() < 1e-9 * target.abs());
    assert!(seen[0].torques.right == 0.0 && seen[0].torques.left == 0.0, "a servo has no torques");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Whatever the plant, the control rate, the latency and the limits, the robot's true state
    /// never passes them: its wheels, its speeds, and its accelerations from one step to the next.
    #[test]
    fn the_true_state_keeps_every_limit(
        plant in prop::sample::select(vec![PlantKind::Dynamic, PlantKind::Kinematic, PlantKind::Servo]),
        wheel in 5.0f64..80.0, v in 0.3f64..3.0, w in 0.3f64..3.0, accel in 0.5f64..20.0, alpha in 0.5f64..50.0,
        every in 1u32..60, latency in 0u32..4,
    ) {
        let mut config = LoopConfig { plant_kind: plant, control_every: every, latency_ticks: latency, horizon: 3.0, ..LoopConfig::paper() };
        config.limits.wheel_speed = Some(wheel);
        config.limits.motion = CommandLimits { v: Some(v), w: Some(w), accel: Some(accel), alpha: Some(alpha) };
        if plant == PlantKind::Servo {
            config.velocity_loop = waylay_core::VelocityLoop { k_v: 20.0, k_w: 20.0 };
        }
        let seen = records(config);
        let (r, l) = (config.plant.wheel_radius, config.plant.half_track);
        let slack = 1.0 + 1e-9;
        for pair in seen.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            let wheels = b.velocity.to_wheels(l, r);
            prop_assert!(wheels.right.abs() <= wheel * slack && wheels.left.abs() <= wheel * slack);
            prop_assert!(b.velocity.v.abs() <= v * slack && b.velocity.w.abs() <= w * slack);
            let dt = b.time - a.time;
            prop_assert!((b.velocity.v - a.velocity.v).abs() <= accel * dt * slack + 1e-12);
            prop_assert!((b.velocity.w - a.velocity.w).abs() <= alpha * dt * slack + 1e-12);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    /// A loop whose commands come from outside (a controller across a wire) is the loop that
    /// runs its own tracker, when the outside sends what that tracker would: every sample, every
    /// plant, any latency, bit for bit.
    #[test]
    fn a_loop_driven_from_outside_with_its_own_commands_is_the_same_loop(
        plant in prop::sample::select(vec![PlantKind::Dynamic, PlantKind::Kinematic, PlantKind::Servo]),
        every in 1u32..20,
        latency in 0u32..3,
    ) {
        let config = LoopConfig { plant_kind: plant, control_every: every, latency_ticks: latency, horizon: 0.6, ..LoopConfig::paper() };
        let own = records(config);
        let mut tracker = config.tracker();
        let mut run = ClosedLoop::new(config, Circle::paper());
        let mut driven = Vec::new();
        let period = config.dt * f64::from(every);
        loop {
            let command = run.next_is_control_tick().then(|| {
                let ahead = waylay_core::Lookahead { path: run.reference(), now: run.time_now(), period };
                let seen = run.state();
                let target = waylay_core::trajectory::Trajectory::sample(run.reference(), run.time_now());
                tracker.tick_ahead(&seen.pose, seen.velocity, &target, Some(ahead), period).control.command
            });
            let going = run.step_driven(None, command, Default::default(), &mut |r: &StepRecord<f64>| driven.push(*r)).unwrap();
            if !going {
                break;
            }
        }
        prop_assert_eq!(own.len(), driven.len());
        for (a, b) in own.iter().zip(&driven) {
            prop_assert_eq!((a.pose, a.velocity, a.command, a.torques), (b.pose, b.velocity, b.command, b.torques));
        }
    }
}
