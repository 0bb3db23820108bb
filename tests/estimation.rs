//! The pose EKF (issue 15): consistent on a simulated run (NEES within its chi-square bounds),
//! converging from a wrong initial pose, and the same in f32 and f64.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use waylay_core::estimation::{EkfNoise, PoseEkf};
use waylay_core::{Pose, Velocity, WheelSpeeds};

const L: f64 = 0.15;
const R: f64 = 0.03;
const DT: f64 = 1e-3;
const FIX_EVERY: usize = 50;
const NOISE: EkfNoise<f64> = EkfNoise { wheel_speed: 0.2, fix_position: 0.02, fix_heading: 0.02 };

/// The true body velocity at `t`: a path that speeds up, slows down and turns both ways.
fn truth_velocity(t: f64) -> Velocity<f64> {
    Velocity::new(1.0 + 0.5 * (0.9 * t).sin(), 0.8 * (0.7 * t).cos())
}

/// One run: returns the NEES at every fix (after the correction).
fn run(
    seed: u64,
    seconds: f64,
    start_error: Pose<f64>,
    variance: [f64; 3],
) -> (Vec<f64>, PoseEkf<f64>, Pose<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut gauss = move |s: f64| {
        let z: f64 = StandardNormal.sample(&mut rng);
        s * z
    };
    let mut truth = Pose::new(0.0, 0.0, 0.3);
    // The estimate starts off by `start_error` plus a draw from its own initial covariance, as a
    // consistent filter's would.
    let start = Pose::new(
        truth.x + start_error.x + gauss(variance[0].sqrt()),
        truth.y + start_error.y + gauss(variance[1].sqrt()),
        truth.theta + start_error.theta + gauss(variance[2].sqrt()),
    );
    let mut f = PoseEkf::new(start, variance, L, R, NOISE);
    let mut nees = Vec::new();
    let steps = (seconds / DT) as usize;
    for k in 0..steps {
        let u = truth_velocity(k as f64 * DT);
        // The truth moves exactly along the arc of (v, w) held over the step.
        let w = u.w * DT;
        truth = if u.w.abs() < 1e-9 {
            Pose::new(
                truth.x + u.v * DT * truth.theta.cos(),
                truth.y + u.v * DT * truth.theta.sin(),
                truth.theta,
            )
        } else {
            let (s0, c0) = truth.theta.sin_cos();
            let (s1, c1) = (truth.theta + w).sin_cos();
            Pose::new(truth.x + u.v / u.w * (s1 - s0), truth.y - u.v / u.w * (c1 - c0), truth.theta + w)
        };
        let wheels = u.to_wheels(L, R);
        let measured = WheelSpeeds {
            right: wheels.right + gauss(NOISE.wheel_speed),
            left: wheels.left + gauss(NOISE.wheel_speed),
        };
        f.predict(measured, DT);
        if (k + 1) % FIX_EVERY == 0 {
            let fix = Pose::new(
                truth.x + gauss(NOISE.fix_position),
                truth.y + gauss(NOISE.fix_position),
                truth.theta + gauss(NOISE.fix_heading),
            );
            f.update(&fix).expect("S is invertible");
            nees.push(f.nees(&truth).expect("P is invertible"));
        }
    }
    (nees, f, truth)
}

#[test]
fn the_filter_is_consistent_its_nees_within_the_chi_square_bounds() {
    // 40 runs of 10 s, 200 fixes each: the NEES averaged over the runs at each fix is chi-square
    // with 3 x 40 = 120 degrees of freedom over 40; its 95 % interval is [2.30, 3.78]
    // (chi-square quantiles 91.6 and 151.0 of 120 degrees). Averaged over every fix too, it must
    // lie in the interval, and at most 10 % of the fixes may fall outside it.
    let runs: Vec<Vec<f64>> =
        (0..40).map(|seed| run(seed, 10.0, Pose::new(0.0, 0.0, 0.0), [1e-6, 1e-6, 1e-6]).0).collect();
    let fixes = runs[0].len();
    let mean_at = |i: usize| runs.iter().map(|r| r[i]).sum::<f64>() / runs.len() as f64;
    let (lo, hi) = (91.6 / 40.0, 151.0 / 40.0);
    let outside = (0..fixes).filter(|i| !(lo..=hi).contains(&mean_at(*i))).count();
    let overall = (0..fixes).map(mean_at).sum::<f64>() / fixes as f64;
    assert!((lo..=hi).contains(&overall), "mean NEES {overall} outside [{lo}, {hi}]");
    assert!(outside * 10 <= fixes, "{outside} of {fixes} fixes outside the 95 % interval");
}

#[test]
fn a_wrong_initial_pose_is_corrected_by_the_fixes() {
    let (_, f, truth) = run(7, 3.0, Pose::new(1.0, -0.8, 0.5), [1.0, 1.0, 0.5]);
    let e = f.pose.distance(&truth);
    assert!(e < 0.03, "{e} m off after 3 s");
    assert!(waylay_core::wrap_angle(f.pose.theta - truth.theta).abs() < 0.03);
}

#[test]
fn f32_and_f64_agree() {
    let noise32 = EkfNoise { wheel_speed: 0.2f32, fix_position: 0.02, fix_heading: 0.02 };
    let mut a = PoseEkf::new(Pose::new(0.0_f64, 0.0, 0.3), [0.01, 0.01, 0.01], L, R, NOISE);
    let mut b = PoseEkf::new(Pose::new(0.0_f32, 0.0, 0.3), [0.01, 0.01, 0.01], L as f32, R as f32, noise32);
    for k in 0..5000 {
        let u = truth_velocity(k as f64 * DT).to_wheels(L, R);
        a.predict(u, DT);
        b.predict(WheelSpeeds { right: u.right as f32, left: u.left as f32 }, DT as f32);
        if k % FIX_EVERY == 0 {
            let z = Pose::new(a.pose.x + 0.01, a.pose.y - 0.01, a.pose.theta);
            a.update(&z);
            b.update(&Pose::new(z.x as f32, z.y as f32, z.theta as f32));
        }
    }
    let d = ((a.pose.x - b.pose.x as f64).powi(2) + (a.pose.y - b.pose.y as f64).powi(2)).sqrt();
    assert!(d < 1e-3 && (a.pose.theta - b.pose.theta as f64).abs() < 1e-3, "{d} m apart");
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
        estimator: Some(Estimator { wheel_speed_std: 0.05, fix_every: 50, initial_std: [0.01, 0.01] }),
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
