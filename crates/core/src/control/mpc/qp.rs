//! The MPC's quadratic program, condensed onto the inputs and solved by OSQP (the `mpc` feature).
//!
//! Variables `z = (u_0, ..., u_N-1)`, `u_k = (v_k - v_d, w_k - w_d)`. The predicted errors are
//! `e_k = A^k e_0 + sum_j<k A^(k-1-j) B u_j`, so the cost is `z' H z + 2 f' z` with
//! `H = sum_k G_k' Q G_k + R`, `f = sum_k G_k' Q A^k e_0`; the rows of the constraint matrix are
//! the speeds and their changes per period.

use super::{CommandLimits, ModelPredictive, MAX_HORIZON};
use crate::control::ControlInput;
use crate::{Real, Velocity};
use osqp::{CscMatrix, Problem, Settings, Status};
use std::vec::Vec;

/// OSQP's infinity.
const INF: f64 = 1e30;

type M3 = [[f64; 3]; 3];
/// The response of the error (3 rows) to one input (2 columns).
type G = [[f64; 2]; 3];

fn row_times<const N: usize>(row: &[f64; 3], m: &[[f64; N]; 3]) -> [f64; N] {
    core::array::from_fn(|c| {
        row.iter().zip(m).map(|(r, m_row)| r * m_row.get(c).copied().unwrap_or(0.0)).sum()
    })
}

fn times<const N: usize>(a: &M3, m: &[[f64; N]; 3]) -> [[f64; N]; 3] {
    a.map(|row| row_times(&row, m))
}

fn column(g: &G, c: usize) -> [f64; 3] {
    g.map(|row| row.get(c).copied().unwrap_or(0.0))
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn add(v: &mut [f64], i: usize, x: f64) {
    if let Some(s) = v.get_mut(i) {
        *s += x;
    }
}

/// The linearised model over one period `t`: `A` and `B`.
fn model(t: f64, v_d: f64, w_d: f64) -> (M3, G) {
    let a = [[1.0, t * w_d, 0.0], [-t * w_d, 1.0, t * v_d], [0.0, 0.0, 1.0]];
    // u_v enters x_e' with -1, u_w enters theta_e' with -1.
    (a, [[-t, 0.0], [0.0, 0.0], [0.0, -t]])
}

/// `(H, f)` of the condensed cost for `n` steps (row-major `H`, `2n x 2n`).
fn cost(n: usize, (a, b): (M3, G), e0: [f64; 3], q: [f64; 3], r: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let m = 2 * n;
    let mut h = std::vec![0.0; m * m];
    let mut f = std::vec![0.0; m];
    // g[j] = A^(k-1-j) B for the current k: each step multiplies the old ones by A and adds B.
    let mut g: Vec<G> = Vec::with_capacity(n);
    let mut free = e0;
    for _ in 0..n {
        for gj in g.iter_mut() {
            *gj = times(&a, gj);
        }
        g.push(b);
        free = a.map(|row| dot(&row, &free));
        for (j1, g1) in g.iter().enumerate() {
            for c1 in 0..2 {
                let qg = column(g1, c1);
                let qg = [qg[0] * q[0], qg[1] * q[1], qg[2] * q[2]];
                add(&mut f, 2 * j1 + c1, dot(&qg, &free));
                for (j2, g2) in g.iter().enumerate() {
                    for c2 in 0..2 {
                        add(&mut h, (2 * j1 + c1) * m + 2 * j2 + c2, dot(&qg, &column(g2, c2)));
                    }
                }
            }
        }
    }
    for k in 0..n {
        add(&mut h, (2 * k) * m + 2 * k, r[0]);
        add(&mut h, (2 * k + 1) * m + 2 * k + 1, r[1]);
    }
    (h, f)
}

/// The constraint rows (row-major, `4n x 2n`) and bounds: `v_k`, `w_k` within their bounds, and
/// their changes per period (the first from the last command).
fn constraints(
    n: usize,
    t: f64,
    nominal: [f64; 2],
    l: &CommandLimits<f64>,
    prev: Option<[f64; 2]>,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (m, rows) = (2 * n, 4 * n);
    let mut a = std::vec![0.0; rows * m];
    let (mut lo, mut hi) = (std::vec![-INF; rows], std::vec![INF; rows]);
    let bound = [l.v, l.w];
    let rate = [l.accel, l.alpha];
    let mut set = |row: usize, lower: f64, upper: f64| {
        if let (Some(x), Some(y)) = (lo.get_mut(row), hi.get_mut(row)) {
            (*x, *y) = (lower, upper);
        }
    };
    for k in 0..n {
        for (s, ((&nom, &bound), &rate)) in nominal.iter().zip(&bound).zip(&rate).enumerate() {
            let row = 2 * k + s;
            add(&mut a, row * m + 2 * k + s, 1.0);
            if let Some(b) = bound {
                set(row, -b - nom, b - nom);
            }
            let row = 2 * n + 2 * k + s;
            add(&mut a, row * m + 2 * k + s, 1.0);
            if k > 0 {
                add(&mut a, row * m + 2 * (k - 1) + s, -1.0);
            }
            let centre = match (k, prev) {
                (0, Some(p)) => p.get(s).map(|p| p - nom),
                (0, None) => None,
                _ => Some(0.0),
            };
            if let (Some(r), Some(centre)) = (rate, centre) {
                set(row, centre - r * t, centre + r * t);
            }
        }
    }
    (a, lo, hi)
}

/// OSQP's settings. A fixed rho-adaptation interval: OSQP's default adapts on wall-clock time,
/// which would make the result depend on the machine's load. No scaling and no polish: on this
/// small, well-conditioned QP they cost more than they gain (the setup fell from 117 to 38 us);
/// checking termination every 5 iterations lets a warm start stop after 5.
fn settings() -> Settings {
    Settings::default()
        .verbose(false)
        .warm_start(true)
        .adaptive_rho_interval(Some(25))
        .max_iter(4000)
        .eps_abs(1e-5)
        .eps_rel(1e-5)
        .scaling(None)
        .check_termination(Some(5))
        .polish(false)
}

/// The previous plan shifted by one period, its last input repeated.
fn shifted(plan: &[f64]) -> Vec<f64> {
    let mut x = plan.to_vec();
    x.rotate_left(2);
    let m = x.len();
    if m >= 4 {
        x.copy_within(m - 4..m - 2, m - 2);
    }
    x
}

/// Solves this tick's QP; `None` when the solver fails or the data are not finite.
pub(super) fn solve<T: Real>(c: &mut ModelPredictive<T>, input: &ControlInput<T>) -> Option<Velocity<T>> {
    let n = c.steps();
    let m = 2 * n;
    let (t, v_d, w_d) = (input.dt.to_f64(), input.v_d.to_f64(), input.w_d.to_f64());
    let e = &input.error;
    let e0 = [e.x.to_f64(), e.y.to_f64(), e.theta.to_f64()];
    let (q, r) = (c.q.map(Real::to_f64), c.r.map(Real::to_f64));
    let o = |x: Option<T>| x.map(Real::to_f64);
    let l = &c.limits;
    let limits = CommandLimits { v: o(l.v), w: o(l.w), accel: o(l.accel), alpha: o(l.alpha) };
    let prev = c.last.map(|u| [u.v.to_f64(), u.w.to_f64()]);
    if !(t > 0.0) || ![t, v_d, w_d].iter().chain(&e0).chain(&q).chain(&r).all(|x| x.is_finite()) {
        return None;
    }
    let (h, f) = cost(n, model(t, v_d, w_d), e0, q, r);
    let (a, lo, hi) = constraints(n, t, [v_d, w_d], &limits, prev);
    let p = CscMatrix::from_row_iter_dense(m, m, h.iter().map(|x| 2.0 * x)).into_upper_tri();
    let q_lin: Vec<f64> = f.iter().map(|x| 2.0 * x).collect();
    let a = CscMatrix::from_row_iter(4 * n, m, a.iter().copied());
    let mut problem = Problem::new(p, &q_lin, a, &lo, &hi, &settings()).ok()?;
    if c.planned == n {
        let plan: Vec<f64> = c.plan.iter().take(m).map(|v| v.to_f64()).collect();
        problem.warm_start_x(&shifted(&plan));
    }
    let x: Vec<f64> = match problem.solve() {
        Status::Solved(s) | Status::SolvedInaccurate(s) => s.x().to_vec(),
        _ => return None,
    };
    if x.len() != m || !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    for (slot, v) in c.plan.iter_mut().zip(&x) {
        *slot = T::lit(*v);
    }
    c.planned = n.min(MAX_HORIZON);
    let (u0, u1) = (x.first().copied()?, x.get(1).copied()?);
    Some(Velocity::new(T::lit(v_d + u0), T::lit(w_d + u1)))
}
