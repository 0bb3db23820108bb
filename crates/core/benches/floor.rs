//! The floor: the paper's closed loop written out in one function, computing every figure the run
//! summary reports, against which the library's run is measured (`benches/simulate.rs` by wall
//! time; `examples/floor_run.rs` under callgrind by instructions).

use std::hint::black_box;

fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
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

/// The same equations written out in one loop: circle, eq. 15 with v_min and the blend, eq. 4,
/// eqs. 19-21, computed torque, RK4 on eq. 8 with d = 0, trapezoidal metrics.
pub fn hand_written_run() -> f64 {
    use libm::{asin, atan2, cos, hypot, sin};
    let p = waylay_core::paper::ROBOT;
    let (l, r, m, inertia) = (p.half_track, p.wheel_radius, p.mass, p.inertia);
    let c = waylay_core::paper::SLIDING_MODE_CONSTANTS;
    let [g1, g2] = waylay_core::paper::SLIDING_MODE_GAINS.intercept.gains;
    let (phi, l2, margin) = (c.phi, c.lambda2, 0.05);
    let (k_v, k_w, v_min, eps) = (50.0, 50.0, 0.1, 0.05);
    let dt = 1e-3;
    let (mut x, mut y, mut th, mut v, mut w) = (6.0f64, 2.0f64, std::f64::consts::PI, 0.0f64, 0.0f64);
    let (mut itse_t, mut itse_c, mut ise, mut iae, mut e_sq, mut e_mech) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut ise_c, mut iae_c, mut prev_l1c, mut last_bad_c) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut tv_v, mut tv_w, mut peak, mut last_bad) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut prev_nt, mut prev_nc, mut prev_l1, mut prev_pr, mut prev_pl) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let (mut pvc, mut pwc, mut prev_tr, mut prev_tl) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..=10_000usize {
        let t = dt * k as f64;
        let (xd, yd, thr, vd, wd) =
            (4.0 * cos(t), 4.0 * sin(t), wrap(t + std::f64::consts::FRAC_PI_2), 4.0, 1.0);
        // Interception heading.
        let (dx, dy) = (xd - x, yd - y);
        let d2 = hypot(dx, dy);
        let los = atan2(dy, dx);
        let vi = v.abs().max(v_min);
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
                los + wrap(std::f64::consts::PI - tp)
            } else {
                los + tp
            };
        }
        let thd = if d2 < eps {
            let a = d2 / eps;
            wrap(thr + a * a * (3.0 - 2.0 * a) * wrap(raw - thr))
        } else {
            wrap(raw)
        };
        let (s, c) = (sin(th), cos(th));
        let (xe, ye, the) = (c * dx + s * dy, -s * dx + c * dy, wrap(thd - th));
        // Sliding mode.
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
        let vc = a1 + ye * a2 / den - g1 * ss1.clamp(-phi, phi);
        let wc = a2 / den - g2 * ss2.clamp(-phi, phi);
        // Computed torque (d = 0, I_w = 0).
        let sum = r * m * k_v * (vc - v);
        let diff = r * inertia * k_w * (wc - w) / l;
        let (tr, tl) = ((sum + diff) * 0.5, (sum - diff) * 0.5);
        // Metrics at t_k.
        let tthe = wrap(thr - th);
        let nt = xe * xe + ye * ye + tthe * tthe;
        let nc = xe * xe + ye * ye + the * the;
        let l1 = xe.abs() + ye.abs() + tthe.abs();
        let l1c = xe.abs() + ye.abs() + the.abs();
        let (wr, wl) = ((v + l * w) / r, (v - l * w) / r);
        if k > 0 {
            let tp = t - dt;
            itse_t += 0.5 * dt * (tp * prev_nt + t * nt);
            itse_c += 0.5 * dt * (tp * prev_nc + t * nc);
            ise += 0.5 * dt * (prev_nt + nt);
            iae += 0.5 * dt * (prev_l1 + l1);
            ise_c += 0.5 * dt * (prev_nc + nc);
            iae_c += 0.5 * dt * (prev_l1c + l1c);
            e_sq += (prev_tr * prev_tr + prev_tl * prev_tl) * dt;
            e_mech += 0.5
                * dt
                * ((prev_tr * prev_pr).abs()
                    + (prev_tr * wr).abs()
                    + (prev_tl * prev_pl).abs()
                    + (prev_tl * wl).abs());
            tv_v += (vc - pvc).abs();
            tv_w += (wc - pwc).abs();
        }
        if xe.abs() > 0.05 || ye.abs() > 0.05 || tthe.abs() > 0.05 {
            last_bad = t;
        }
        if xe.abs() > 0.05 || ye.abs() > 0.05 || the.abs() > 0.05 {
            last_bad_c = t;
        }
        peak = peak.max(tr.abs()).max(tl.abs()).max(vc.abs()).max(wc.abs());
        prev_l1c = l1c;
        (prev_nt, prev_nc, prev_l1, prev_pr, prev_pl) = (nt, nc, l1, wr, wl);
        (pvc, pwc, prev_tr, prev_tl) = (vc, wc, tr, tl);
        if k == 10_000 {
            break;
        }
        // RK4 on (x, y, theta, v, w) with the torques held.
        let (av, aw) = ((tr + tl) / r / m, l * (tr - tl) / r / inertia);
        let f = |th: f64, v: f64| (v * cos(th), v * sin(th));
        let (k1x, k1y) = f(th, v);
        let (k1t, k1v) = (w, av);
        let (k2x, k2y) = f(th + 0.5 * dt * k1t, v + 0.5 * dt * k1v);
        let k2t = w + 0.5 * dt * aw;
        let (k3x, k3y) = f(th + 0.5 * dt * k2t, v + 0.5 * dt * av);
        let k3t = w + 0.5 * dt * aw;
        let (k4x, k4y) = f(th + dt * k3t, v + dt * av);
        let k4t = w + dt * aw;
        x += dt / 6.0 * (k1x + 2.0 * (k2x + k3x) + k4x);
        y += dt / 6.0 * (k1y + 2.0 * (k2y + k3y) + k4y);
        th += dt / 6.0 * (k1t + 2.0 * (k2t + k3t) + k4t);
        v += dt * av;
        w += dt * aw;
    }
    black_box((itse_c, ise, iae, ise_c, iae_c, e_sq, e_mech, tv_v, tv_w, peak, last_bad, last_bad_c));
    itse_t
}
