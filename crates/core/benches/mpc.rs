//! The MPC's solve time per tick (N = 20, bounded, the factor kept from the last tick), and a
//! whole ten-second run of the paper's circle with it at 50 Hz: unbounded (the feedback law),
//! and at 1 m/s on 1 N m and 70 rad/s per wheel, where the bounds bind and every period solves
//! the QP: `cargo bench -p waylay-core --bench mpc`.
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use waylay_core::closed_loop::LoopConfig;
use waylay_core::sim::{Reference, Scenario, Simulation};
use waylay_core::trajectory::AnalyticTrajectory;
use waylay_core::{
    ControlInput, Controller, HeadingStrategy, KinematicController, ModelPredictive, PostureError,
};

fn solve(c: &mut Criterion) {
    let mut mpc = ModelPredictive::<f64>::default();
    mpc.limits.v = Some(6.0);
    mpc.limits.accel = Some(15.0);
    let mut k = 0u32;
    c.bench_function("mpc solve (N = 20, warm)", |b| {
        b.iter(|| {
            // Every call a solve: a whole period per call, a slowly moving error.
            k = k.wrapping_add(1);
            let e = f64::from(k % 100) * 1e-3;
            let input = ControlInput {
                error: PostureError { x: 0.3 - e, y: 0.2, theta: 0.1 },
                v_d: 4.0,
                w_d: 1.0,
                dt: 0.02,
            };
            black_box(mpc.update(black_box(&input)))
        })
    });
}

fn run(c: &mut Criterion) {
    let s: Scenario<f64> = Scenario {
        closed_loop: LoopConfig {
            strategy: HeadingStrategy::Reference,
            controller: Controller::mpc(),
            ..LoopConfig::paper()
        },
        ..Scenario::paper()
    };
    c.bench_function("paper circle, 10 s, MPC at 50 Hz", |b| {
        b.iter(|| black_box(Simulation::new(s.clone()).unwrap().run(&mut ()).unwrap().metrics))
    });
    let mut bounded = s.clone();
    bounded.closed_loop.limits.torque = Some(1.0);
    bounded.closed_loop.limits.wheel_speed = Some(70.0);
    if let Reference::Analytic(AnalyticTrajectory::Circle(circle)) = &mut bounded.reference {
        circle.speed = 1.0;
    }
    let run = Simulation::new(bounded.clone()).unwrap().run(&mut ()).unwrap();
    assert_eq!(run.metrics.fallback_ticks, 0, "every period solves");
    c.bench_function("paper circle at 1 m/s, 1 N m, 70 rad/s, 10 s, MPC at 50 Hz", |b| {
        b.iter(|| black_box(Simulation::new(bounded.clone()).unwrap().run(&mut ()).unwrap().metrics))
    });
}

criterion_group! { name = benches; config = Criterion::default().sample_size(20); targets = solve, run }
criterion_main!(benches);
