//! The state EKF (issue 15): consistent on a simulated run (NEES within its chi-square bounds),
//! converging from a wrong initial pose, learning a wrong wheel radius, the same in f32 and f64,
//! and in the simulator the controller and the heading see its estimate.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use waylay_core::estimation::{DynamicEkf, EkfNoise};
use waylay_core::{DynamicController, DynamicState, Pose, RobotParams, Torques, Velocity, WheelSpeeds};

const DT: f64 = 1e-3;
const FIX_EVERY: usize = 50;
const NOISE: EkfNoise<f64> = EkfNoise {
    wheel_speed: 0.2,
    fix_position: 0.02,
    fix_heading: 0.02,
    torque: 0.02,
    torque_fraction: 0.1,
    radius_drift: 0.0,
};

/// The velocity the truth is driven towards at `t`: it speeds up, slows down and turns both ways.
fn wanted(t: f64) -> Velocity<f64> {
    Velocity::new(1.0 + 0.5 * (0.9 * t).sin(), 0.8 * (0.7 * t).cos())
}

/// How a run starts: the estimate's offset from the truth, its variances, the true ratio of the
/// wheel radius to the model's.
struct Start {
    offset: Pose<f64>,
    variance: [f64; 6],
    radius_scale: f64,
}

/// One run of `seconds`: the truth is the model with wheels `radius_scale` times larger, driven
/// by commanded torques plus the torque noise the filter assumes (absolute and in proportion),
/// held over each tick; the
/// encoders and fixes carry the noise it assumes. Returns the NEES at every fix (after the
/// correction), the filter and the truth.
fn run(seed: u64, seconds: f64, start: &Start) -> (Vec<f64>, DynamicEkf<f64>, DynamicState<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut gauss = move |s: f64| {
        let z: f64 = StandardNormal.sample(&mut rng);
        s * z
    };
    let model = RobotParams::<f64>::paper();
    let plant = RobotParams { wheel_radius: model.wheel_radius * start.radius_scale, ..model };
    let mut truth = DynamicState { pose: Pose::new(0.0, 0.0, 0.3), velocity: Velocity::new(1.0, 0.8) };
    let v = start.variance;
    // The estimate starts off by the offset plus a draw from its own initial covariance, as a
    // consistent filter's would.
    let estimate = DynamicState {
        pose: Pose::new(
            truth.pose.x + start.offset.x + gauss(v[0].sqrt()),
            truth.pose.y + start.offset.y + gauss(v[1].sqrt()),
            truth.pose.theta + start.offset.theta + gauss(v[2].sqrt()),
        ),
        velocity: Velocity::new(truth.velocity.v + gauss(v[3].sqrt()), truth.velocity.w + gauss(v[4].sqrt())),
    };
    let mut f = DynamicEkf::new(estimate, v, model, NOISE);
    let controller = DynamicController::new(model);
    let mut nees = Vec::new();
    for k in 0..(seconds / DT) as usize {
        let commanded = controller.torques(wanted(k as f64 * DT), f.state.velocity).torques;
        let std = |t: f64| (NOISE.torque.powi(2) + (NOISE.torque_fraction * t).powi(2)).sqrt();
        let felt = Torques::new(
            commanded.right + gauss(std(commanded.right)),
            commanded.left + gauss(std(commanded.left)),
        );
        truth = truth.rk4_step(&plant, felt, DT);
        f.predict(commanded, DT);
        let w = truth.velocity.to_wheels(plant.half_track, plant.wheel_radius);
        let encoders = WheelSpeeds {
            right: w.right + gauss(NOISE.wheel_speed),
            left: w.left + gauss(NOISE.wheel_speed),
        };
        f.update_wheels(encoders).expect("S is positive");
        if (k + 1) % FIX_EVERY == 0 {
            let fix = Pose::new(
                truth.pose.x + gauss(NOISE.fix_position),
                truth.pose.y + gauss(NOISE.fix_position),
                truth.pose.theta + gauss(NOISE.fix_heading),
            );
            f.update_fix(&fix).expect("S is positive");
            nees.push(f.nees(&truth, start.radius_scale).expect("P is positive definite"));
        }
    }
    (nees, f, truth)
}

#[test]
fn the_filter_is_consistent_its_nees_within_the_chi_square_bounds() {
    // 40 runs of 10 s, 200 fixes each, each with its own true wheel radius drawn from the
    // filter's prior (1 +- 2 %). The NEES averaged over the runs at each fix is chi-square with
    // 6 x 40 = 240 degrees of freedom over 40; its 95 % interval is [4.97, 7.12] (the quantiles
    // 199.0 and 284.8 of 240 degrees, Wilson-Hilferty). Averaged over every fix too, it must lie
    // in the interval, and at most 10 % of the fixes may fall outside it.
    let runs: Vec<Vec<f64>> = (0..40)
        .map(|seed| {
            let z: f64 = StandardNormal.sample(&mut ChaCha8Rng::seed_from_u64(1000 + seed));
            let start = Start {
                offset: Pose::new(0.0, 0.0, 0.0),
                variance: [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 4e-4],
                radius_scale: 1.0 + 0.02 * z,
            };
            run(seed, 10.0, &start).0
        })
        .collect();
    let fixes = runs[0].len();
    let mean_at = |i: usize| runs.iter().map(|r| r[i]).sum::<f64>() / runs.len() as f64;
    let (lo, hi) = (199.0 / 40.0, 284.8 / 40.0);
    let outside = (0..fixes).filter(|i| !(lo..=hi).contains(&mean_at(*i))).count();
    let overall = (0..fixes).map(mean_at).sum::<f64>() / fixes as f64;
    assert!((lo..=hi).contains(&overall), "mean NEES {overall} outside [{lo}, {hi}]");
    assert!(outside * 10 <= fixes, "{outside} of {fixes} fixes outside the 95 % interval");
}

#[test]
fn a_wrong_initial_pose_is_corrected_by_the_fixes() {
    let start = Start {
        offset: Pose::new(1.0, -0.8, 0.5),
        variance: [1.0, 1.0, 0.5, 1e-4, 1e-4, 1e-6],
        radius_scale: 1.0,
    };
    let (_, f, truth) = run(7, 3.0, &start);
    let e = f.state.pose.distance(&truth.pose);
    assert!(e < 0.03, "{e} m off after 3 s");
    assert!(waylay_core::wrap_angle(f.state.pose.theta - truth.pose.theta).abs() < 0.03);
}

#[test]
fn a_wrong_wheel_radius_is_learnt_and_the_velocity_is_not_biased_by_it() {
    // Wheels 3 % larger than the model's: the encoders alone read the speed 3 % low.
    let start = Start {
        offset: Pose::new(0.0, 0.0, 0.0),
        variance: [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 4e-4],
        radius_scale: 1.03,
    };
    let (_, f, truth) = run(11, 20.0, &start);
    assert!((f.radius_scale - 1.03).abs() < 0.003, "ratio {}", f.radius_scale);
    let dv = (f.state.velocity.v - truth.velocity.v).abs();
    assert!(dv < 0.01 * truth.velocity.v.abs().max(1.0), "{dv} m/s off at {:?}", truth.velocity);
}

#[test]
fn f32_and_f64_agree() {
    let model = RobotParams::<f64>::paper();
    let m32 = RobotParams::<f32>::paper();
    let noise32 = EkfNoise {
        wheel_speed: 0.2f32,
        fix_position: 0.02,
        fix_heading: 0.02,
        torque: 0.02,
        torque_fraction: 0.1,
        radius_drift: 0.0,
    };
    let start = DynamicState { pose: Pose::new(0.0, 0.0, 0.3), velocity: Velocity::new(0.5, 0.1) };
    let start32 = DynamicState { pose: Pose::new(0.0_f32, 0.0, 0.3), velocity: Velocity::new(0.5, 0.1) };
    let mut a = DynamicEkf::new(start, [0.01, 0.01, 0.01, 1e-4, 1e-4, 4e-4], model, NOISE);
    let mut b = DynamicEkf::new(start32, [0.01, 0.01, 0.01, 1e-4, 1e-4, 4e-4], m32, noise32);
    let controller = DynamicController::new(model);
    for k in 0..5000 {
        let tau = controller.torques(wanted(k as f64 * DT), a.state.velocity).torques;
        a.predict(tau, DT);
        b.predict(Torques::new(tau.right as f32, tau.left as f32), DT as f32);
        let w = Velocity::new(a.state.velocity.v * 1.01, a.state.velocity.w).to_wheels(0.15, 0.03);
        a.update_wheels(w);
        b.update_wheels(WheelSpeeds { right: w.right as f32, left: w.left as f32 });
        if k % FIX_EVERY == 0 {
            let z = Pose::new(a.state.pose.x + 0.01, a.state.pose.y - 0.01, a.state.pose.theta);
            a.update_fix(&z);
            b.update_fix(&Pose::new(z.x as f32, z.y as f32, z.theta as f32));
        }
    }
    let (p, q) = (a.state.pose, b.state.pose);
    let d = ((p.x - q.x as f64).powi(2) + (p.y - q.y as f64).powi(2)).sqrt();
    assert!(d < 1e-3 && (p.theta - q.theta as f64).abs() < 1e-3, "{d} m apart");
    assert!((a.state.velocity.v - b.state.velocity.v as f64).abs() < 1e-3);
    assert!((a.radius_scale - b.radius_scale as f64).abs() < 1e-3);
}

/// In the simulator: under 1 cm and 0.01 rad of pose noise, the sliding mode with theta_TVR
/// converges when it sees the filter's estimate; run to run the same.
#[test]
fn the_filter_in_the_loop_lets_the_noisy_interception_converge() {
    use waylay_core::sim::{Estimator, Noise, Scenario, Simulation};
    let noisy = Scenario::<f64> {
        noise: Some(Noise { position: 0.01, heading: 0.01, seed: 3 }),
        ..Scenario::paper()
    };
    let filtered = Scenario {
        estimator: Some(Estimator {
            wheel_speed_std: 0.05,
            torque_std: 0.05,
            torque_fraction: 0.3,
            radius_scale_std: 0.02,
            fix_every: 50,
            initial_std: [0.01, 0.01],
        }),
        ..noisy.clone()
    };
    let run = |s: &Scenario<f64>| Simulation::new(s.clone()).unwrap().run(&mut ()).unwrap().metrics;
    let (raw, ekf) = (run(&noisy), run(&filtered));
    let t = ekf.tracking.convergence_time.expect("converges through the filter");
    assert!(t < 2.0, "{t} s");
    assert!(
        raw.tracking.convergence_time.is_none_or(|r| r > t),
        "raw {:?} vs filtered {t}",
        raw.tracking.convergence_time
    );
    assert_eq!(run(&filtered), ekf);
}

/// The controller sees the measured velocity where a run has one: the velocity loop of eq. 8
/// then acts on it, not on the truth.
#[test]
fn the_velocity_loop_acts_on_the_measured_velocity() {
    use waylay_core::closed_loop::{ClosedLoop, LoopConfig, Measurement, Observer, StepRecord};
    use waylay_core::trajectory::Circle;
    struct First(Option<Torques<f64>>);
    impl Observer<f64> for First {
        fn observe(&mut self, r: &StepRecord<f64>) {
            self.0.get_or_insert(r.torques);
        }
    }
    let config = LoopConfig::<f64>::paper();
    let torques = |m: Option<Measurement<f64>>| {
        let mut run = ClosedLoop::new(config, Circle::paper());
        let mut first = First(None);
        run.step_measured(m, Torques::default(), &mut first).unwrap();
        (first.0.unwrap(), run.commanded_torques())
    };
    let truth = config.initial;
    let exact = Measurement { pose: truth.pose, velocity: Some(truth.velocity), target: None };
    assert_eq!(torques(None), torques(Some(exact)));
    assert_eq!(torques(None), torques(Some(Measurement { velocity: None, ..exact })));
    // A robot that believes it already moves at 1 m/s asks its wheels for less.
    let fast = Measurement { velocity: Some(Velocity::new(1.0, 0.0)), ..exact };
    let ((a, commanded), (b, _)) = (torques(None), torques(Some(fast)));
    assert!(b.right + b.left < a.right + a.left, "{a:?} {b:?}");
    assert_eq!(a, commanded, "no disturbance: the plant gets what was commanded");
}
