//! The floor: the paper's closed loop written out by hand, computing every figure the run
//! summary reports, against which the library's run is measured (`benches/simulate.rs` by wall
//! time; `examples/floor_run.rs` under callgrind by instructions). Its parts are inlined into
//! one loop, with no state but the loop's own.

use libm::{asin, atan2, cos, hypot, sin};
use std::f64::consts::PI;
use std::hint::black_box;

const DT: f64 = 1e-3;
const STEPS: usize = 10_000;

fn wrap(a: f64) -> f64 {
    use std::f64::consts::TAU;
    if (-PI..=PI).contains(&a) {
        a
    } else if a > PI && a < 3.0 * PI {
        a - TAU
    } else if a < -PI && a > -3.0 * PI {
        a + TAU
    } else {
        libm::remainder(a, TAU)
    }
}

/// The robot's state: pose (m, m, rad) and body velocities (m/s, rad/s).
#[derive(Clone, Copy)]
struct State {
    x: f64,
    y: f64,
    th: f64,
    v: f64,
    w: f64,
}

/// Eq. 15's interception heading toward a target at (xd, yd) heading thr at speed vd, with
/// v_min and the blend to the reference's heading within eps of it.
#[inline(always)]
fn interception_heading(s: &State, (xd, yd, thr, vd): (f64, f64, f64, f64)) -> f64 {
    let (v_min, eps) = (0.1, 0.05);
    let (dx, dy) = (xd - s.x, yd - s.y);
    let d2 = hypot(dx, dy);
    let los = atan2(dy, dx);
    let vi = s.v.abs().max(v_min);
    let beta = wrap(thr - los);
    let arg = vd / vi * sin(beta);
    let mut raw = los;
    if arg.abs() <= 1.0 {
        let tp = asin(arg);
        let along = vi * cos(tp) - vd * cos(beta);
        let second = -vi * cos(tp) - vd * cos(beta);
        raw = if along > 0.0 {
            los + tp
        } else if second > 0.0 {
            los + wrap(PI - tp)
        } else {
            los + tp
        };
    }
    if d2 < eps {
        let a = d2 / eps;
        wrap(thr + a * a * (3.0 - 2.0 * a) * wrap(raw - thr))
    } else {
        wrap(raw)
    }
}

/// Eqs. 19-21: the sliding-mode commands (v_c, w_c) for the posture error (xe, ye, the).
#[inline(always)]
fn sliding_mode((xe, ye, the): (f64, f64, f64), vd: f64, wd: f64) -> (f64, f64) {
    let c = waylay_core::paper::SLIDING_MODE_CONSTANTS;
    let [g1, g2] = waylay_core::paper::SLIDING_MODE_GAINS.intercept.gains;
    let (phi, l2, margin) = (c.phi, c.lambda2, 0.05);
    let sig2 = l2 * ye + the;
    let a1 = vd * cos(the);
    let a2 = l2 * vd * sin(the) + wd;
    let det = l2 * xe + 1.0;
    let den = if det.abs() >= margin {
        det
    } else if det < 0.0 {
        -margin
    } else {
        margin
    };
    let ss1 = -xe;
    let ss2 = xe * ye - det * sig2;
    (a1 + ye * a2 / den - g1 * ss1.clamp(-phi, phi), a2 / den - g2 * ss2.clamp(-phi, phi))
}

/// One sample's figures: the errors' squared and absolute norms (tracking with the reference's
/// heading, control with the interception's), the wheels' speeds, the commands and torques.
#[derive(Clone, Copy, Default)]
struct Sample {
    nt: f64,
    nc: f64,
    l1: f64,
    l1c: f64,
    wr: f64,
    wl: f64,
    vc: f64,
    wc: f64,
    tr: f64,
    tl: f64,
}

/// The summary's figures, summed by the trapezoidal rule between samples.
#[derive(Default)]
struct Sums {
    itse_t: f64,
    itse_c: f64,
    ise: f64,
    iae: f64,
    ise_c: f64,
    iae_c: f64,
    e_sq: f64,
    e_mech: f64,
    tv_v: f64,
    tv_w: f64,
    peak: f64,
    last_bad: f64,
    last_bad_c: f64,
}

impl Sums {
    /// Adds the interval from `p` (at t - dt) to `n` (at t).
    #[inline(always)]
    fn add_interval(&mut self, p: &Sample, n: &Sample, t: f64) {
        let (tp, h) = (t - DT, 0.5 * DT);
        self.itse_t += h * (tp * p.nt + t * n.nt);
        self.itse_c += h * (tp * p.nc + t * n.nc);
        self.ise += h * (p.nt + n.nt);
        self.iae += h * (p.l1 + n.l1);
        self.ise_c += h * (p.nc + n.nc);
        self.iae_c += h * (p.l1c + n.l1c);
        self.e_sq += (p.tr * p.tr + p.tl * p.tl) * DT;
        self.e_mech +=
            h * ((p.tr * p.wr).abs() + (p.tr * n.wr).abs() + (p.tl * p.wl).abs() + (p.tl * n.wl).abs());
        self.tv_v += (n.vc - p.vc).abs();
        self.tv_w += (n.wc - p.wc).abs();
    }

    /// The peaks and the last times outside the thresholds, at sample `n` of time `t`.
    #[inline(always)]
    fn add_sample(&mut self, n: &Sample, (xe, ye, tthe, the): (f64, f64, f64, f64), t: f64) {
        if xe.abs() > 0.05 || ye.abs() > 0.05 || tthe.abs() > 0.05 {
            self.last_bad = t;
        }
        if xe.abs() > 0.05 || ye.abs() > 0.05 || the.abs() > 0.05 {
            self.last_bad_c = t;
        }
        self.peak = self.peak.max(n.tr.abs()).max(n.tl.abs()).max(n.vc.abs()).max(n.wc.abs());
    }
}

/// RK4 on eq. 8 (x, y, theta, v, w) with d = 0 and the torques (tr, tl) held over one step.
#[inline(always)]
fn rk4_step(s: &mut State, (tr, tl): (f64, f64)) {
    let p = waylay_core::paper::ROBOT;
    let (l, r, m, inertia) = (p.half_track, p.wheel_radius, p.mass, p.inertia);
    let (av, aw) = ((tr + tl) / r / m, l * (tr - tl) / r / inertia);
    let (th, v, w) = (s.th, s.v, s.w);
    let f = |th: f64, v: f64| (v * cos(th), v * sin(th));
    let (k1x, k1y) = f(th, v);
    let (k1t, k1v) = (w, av);
    let (k2x, k2y) = f(th + 0.5 * DT * k1t, v + 0.5 * DT * k1v);
    let k2t = w + 0.5 * DT * aw;
    let (k3x, k3y) = f(th + 0.5 * DT * k2t, v + 0.5 * DT * av);
    let k3t = w + 0.5 * DT * aw;
    let (k4x, k4y) = f(th + DT * k3t, v + DT * av);
    let k4t = w + DT * aw;
    s.x += DT / 6.0 * (k1x + 2.0 * (k2x + k3x) + k4x);
    s.y += DT / 6.0 * (k1y + 2.0 * (k2y + k3y) + k4y);
    s.th += DT / 6.0 * (k1t + 2.0 * (k2t + k3t) + k4t);
    s.v += DT * av;
    s.w += DT * aw;
}

/// The same equations as the library's paper run: circle, eq. 15 with v_min and the blend,
/// eq. 4, eqs. 19-21, computed torque (d = 0, I_w = 0), RK4 on eq. 8, trapezoidal metrics.
/// Returns the tracking ITSE (m^2 s^2).
pub fn hand_written_run() -> f64 {
    let p = waylay_core::paper::ROBOT;
    let (l, r, m, inertia) = (p.half_track, p.wheel_radius, p.mass, p.inertia);
    let (k_v, k_w) = (50.0, 50.0);
    let mut s = State { x: 6.0, y: 2.0, th: PI, v: 0.0, w: 0.0 };
    let mut sums = Sums::default();
    let mut prev = Sample::default();
    for k in 0..=STEPS {
        let t = DT * k as f64;
        let (xd, yd, thr, vd, wd) =
            (4.0 * cos(t), 4.0 * sin(t), wrap(t + std::f64::consts::FRAC_PI_2), 4.0, 1.0);
        let thd = interception_heading(&s, (xd, yd, thr, vd));
        let (dx, dy) = (xd - s.x, yd - s.y);
        let (sn, cs) = (sin(s.th), cos(s.th));
        let (xe, ye, the) = (cs * dx + sn * dy, -sn * dx + cs * dy, wrap(thd - s.th));
        let (vc, wc) = sliding_mode((xe, ye, the), vd, wd);
        let sum = r * m * k_v * (vc - s.v);
        let diff = r * inertia * k_w * (wc - s.w) / l;
        let (tr, tl) = ((sum + diff) * 0.5, (sum - diff) * 0.5);
        let tthe = wrap(thr - s.th);
        let now = Sample {
            nt: xe * xe + ye * ye + tthe * tthe,
            nc: xe * xe + ye * ye + the * the,
            l1: xe.abs() + ye.abs() + tthe.abs(),
            l1c: xe.abs() + ye.abs() + the.abs(),
            wr: (s.v + l * s.w) / r,
            wl: (s.v - l * s.w) / r,
            vc,
            wc,
            tr,
            tl,
        };
        if k > 0 {
            sums.add_interval(&prev, &now, t);
        }
        sums.add_sample(&now, (xe, ye, tthe, the), t);
        prev = now;
        if k == STEPS {
            break;
        }
        rk4_step(&mut s, (tr, tl));
    }
    let o = &sums;
    black_box((
        o.itse_c,
        o.ise,
        o.iae,
        o.ise_c,
        o.iae_c,
        o.e_sq,
        o.e_mech,
        o.tv_v,
        o.tv_w,
        o.peak,
        o.last_bad,
        o.last_bad_c,
    ));
    o.itse_t
}
