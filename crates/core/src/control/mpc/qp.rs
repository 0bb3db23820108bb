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

/// `(H, f)` of the condensed cost for `n` steps (row-major `H`, `2n x 2n`), in `O(n^2)`. With
/// `M_p = A^p B` the predicted error `e_k+1` responds to `u_j` (`j <= k`) by `M_k-j`, so the
/// block `(j1, j2)` of `H` for `j1 >= j2` is `sum_p=0..n-1-j1 M_p' Q M_p+j1-j2` (plus `R` on the
/// diagonal) and `f_j = sum_p=0..n-1-j M_p' Q A^p+j+1 e_0`: a running sum per block diagonal.
fn cost(n: usize, (a, b): (M3, G), e0: [f64; 3], q: [f64; 3], r: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let m = 2 * n;
    // M_p for p < n, and Q A^i e_0 for i = 1..n.
    let mut responses: Vec<G> = Vec::with_capacity(n);
    let mut weighted: Vec<[f64; 3]> = Vec::with_capacity(n);
    let (mut mp, mut free) = (b, e0);
    for _ in 0..n {
        responses.push(mp);
        mp = times(&a, &mp);
        free = a.map(|row| dot(&row, &free));
        weighted.push([q[0] * free[0], q[1] * free[1], q[2] * free[2]]);
    }
    // (M_p' Q M_s)[c1][c2] and (M_p' w)[c].
    let block = |p: &G, s: &G, c1: usize, c2: usize| -> f64 {
        (0..3).map(|row| q.get(row).copied().unwrap_or(0.0) * entry(p, row, c1) * entry(s, row, c2)).sum()
    };
    let mut h = std::vec![0.0; m * m];
    let mut f = std::vec![0.0; m];
    for d in 0..n {
        // Block diagonal d: j1 = j2 + d, summed from the last j1 (the shortest sum) back.
        let mut acc = [[0.0; 2]; 2];
        for j1 in (d..n).rev() {
            let p = n - 1 - j1;
            if let (Some(mp), Some(ms)) = (responses.get(p), responses.get(p + d)) {
                for (c1, row) in acc.iter_mut().enumerate() {
                    for (c2, x) in row.iter_mut().enumerate() {
                        *x += block(mp, ms, c1, c2);
                    }
                }
            }
            let j2 = j1 - d;
            for (c1, row) in acc.iter().enumerate() {
                for (c2, x) in row.iter().enumerate() {
                    set(&mut h, (2 * j1 + c1) * m + 2 * j2 + c2, *x);
                    set(&mut h, (2 * j2 + c2) * m + 2 * j1 + c1, *x);
                }
            }
        }
    }
    for j in 0..n {
        for p in 0..n - j {
            if let (Some(mp), Some(w)) = (responses.get(p), weighted.get(p + j)) {
                for c in 0..2 {
                    add(&mut f, 2 * j + c, dot(&column(mp, c), w));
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

fn entry(g: &G, row: usize, c: usize) -> f64 {
    g.get(row).and_then(|r| r.get(c)).copied().unwrap_or(0.0)
}

fn set(v: &mut [f64], i: usize, x: f64) {
    if let Some(s) = v.get_mut(i) {
        *s = x;
    }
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

/// The minimiser of `z' H z + 2 f' z` with no constraint, `H z = -f`, by the Cholesky
/// factorisation of `H` (row-major, `m x m`), which `R > 0` makes positive definite: the exact
/// solution of a QP whose bounds are all infinite, in one factorisation where the ADMM of OSQP
/// iterates to its tolerance. `None` if `H` is not positive definite. A dense factorisation of at
/// most 60 x 60 is a dozen lines; a linear-algebra crate would be a large dependency for it.
fn unconstrained(h: &[f64], f: &[f64], m: usize) -> Option<Vec<f64>> {
    if h.len() != m * m || f.len() != m {
        return None;
    }
    // Row-major lower factor: row i holds L[i][0..=i].
    let mut l = std::vec![0.0; m * m];
    for i in 0..m {
        let (done, rest) = l.split_at_mut(i * m);
        let row = rest.get_mut(..m)?;
        for j in 0..=i {
            let other = if j < i { done.get(j * m..j * m + j)? } else { row.get(..j)? };
            let dot: f64 = row.get(..j)?.iter().zip(other).map(|(x, y)| x * y).sum();
            let v = h.get(i * m + j)? - dot;
            let entry = if j == i {
                if !(v > 0.0) {
                    return None;
                }
                v.sqrt()
            } else {
                v / done.get(j * m + j)?
            };
            *row.get_mut(j)? = entry;
        }
    }
    let at = |i: usize, j: usize| l.get(i * m + j).copied().unwrap_or(0.0);
    // L y = -f, then L' z = y.
    let mut y = std::vec![0.0; m];
    for i in 0..m {
        let dot: f64 = (0..i).map(|k| at(i, k) * y.get(k).copied().unwrap_or(0.0)).sum();
        *y.get_mut(i)? = (-f.get(i)? - dot) / at(i, i);
    }
    let mut z = std::vec![0.0; m];
    for i in (0..m).rev() {
        let dot: f64 = (i + 1..m).map(|k| at(k, i) * z.get(k).copied().unwrap_or(0.0)).sum();
        *z.get_mut(i)? = (y.get(i)? - dot) / at(i, i);
    }
    Some(z)
}

/// Without bounds the QP's minimiser is linear in the error, `z = -H^-1 F e_0` (`f = F e_0`):
/// its first input is the feedback `u_0 = K e_0`, `K` the first two rows of `-H^-1 F`, the same
/// at every tick whose `v_d`, `w_d`, period, horizon and weights are the same (a circle's run
/// computes it once). Its columns are the solutions for `e_0` = each unit error.
fn feedback_gain(n: usize, model: (M3, G), q: [f64; 3], r: [f64; 2]) -> Option<[[f64; 3]; 2]> {
    let (h, _) = cost(n, model, [0.0; 3], q, r);
    let mut k = [[0.0; 3]; 2];
    for i in 0..3 {
        let mut unit = [0.0; 3];
        *unit.get_mut(i)? = 1.0;
        let (_, f) = cost(n, model, unit, q, r);
        let z = unconstrained(&h, &f, 2 * n)?;
        for (c, row) in k.iter_mut().enumerate() {
            *row.get_mut(i)? = *z.get(c)?;
        }
    }
    Some(k)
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
    if [limits.v, limits.w, limits.accel, limits.alpha].iter().all(Option::is_none) {
        let key = [n as f64, t, v_d, w_d, q[0], q[1], q[2], r[0], r[1]].map(f64::to_bits);
        let k = match c.feedback {
            Some((at, k)) if at == key => k,
            _ => feedback_gain(n, model(t, v_d, w_d), q, r)?,
        };
        c.feedback = Some((key, k));
        c.planned = 0;
        let u = k.map(|row| dot(&row, &e0));
        return Some(Velocity::new(T::lit(v_d + u[0]), T::lit(w_d + u[1])));
    }
    let (h, f) = cost(n, model(t, v_d, w_d), e0, q, r);
    let (a, lo, hi) = constraints(n, t, [v_d, w_d], &limits, prev);
    let p = CscMatrix::from_row_iter_dense(m, m, h.iter().map(|x| 2.0 * x)).into_upper_tri();
    let q_lin: Vec<f64> = f.iter().map(|x| 2.0 * x).collect();
    let a = CscMatrix::from_row_iter(4 * n, m, a.iter().copied());
    let mut problem = Problem::new(p, &q_lin, a, &lo, &hi, &settings()).ok()?;
    if c.planned == n {
        let plan: Vec<f64> = c.plan.iter().take(m).map(|v| v.to_f64()).collect();
        // Each half of the rows (the speeds, then their changes) shifts like the plan.
        let duals: Vec<f64> = c.duals.iter().take(2 * m).map(|v| v.to_f64()).collect();
        let (speeds, changes) = duals.split_at(m);
        let y: Vec<f64> = shifted(speeds).into_iter().chain(shifted(changes)).collect();
        problem.warm_start(&shifted(&plan), &y);
    }
    let (x, y): (Vec<f64>, Vec<f64>) = match problem.solve() {
        Status::Solved(s) | Status::SolvedInaccurate(s) => (s.x().to_vec(), s.y().to_vec()),
        _ => return None,
    };
    finish(c, n, x, y, [v_d, w_d])
}

/// Keeps the plan `x` and the multipliers `y` of a solve for the next one's warm start, and
/// returns the command: the first input over the reference's `(v_d, w_d)`.
fn finish<T: Real>(
    c: &mut ModelPredictive<T>,
    n: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    [v_d, w_d]: [f64; 2],
) -> Option<Velocity<T>> {
    if x.len() != 2 * n || y.len() != 4 * n || !x.iter().chain(&y).all(|v| v.is_finite()) {
        return None;
    }
    for (slot, v) in c.plan.iter_mut().zip(&x) {
        *slot = T::lit(*v);
    }
    for (slot, v) in c.duals.iter_mut().zip(&y) {
        *slot = T::lit(*v);
    }
    c.planned = n.min(MAX_HORIZON);
    let (u0, u1) = (x.first().copied()?, x.get(1).copied()?);
    Some(Velocity::new(T::lit(v_d + u0), T::lit(w_d + u1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `H`, `f`, the constraint rows and their lower and upper bounds.
    type Qp = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

    /// The QP of a tick with no bounds, from an error of `e0` on the paper's circle.
    fn tick_qp(n: usize, e0: [f64; 3]) -> Qp {
        let (h, f) = cost(n, model(0.02, 4.0, 1.0), e0, [10.0, 10.0, 1.0], [0.1, 0.1]);
        let (a, lo, hi) = constraints(n, 0.02, [4.0, 1.0], &CommandLimits::default(), None);
        (h, f, a, lo, hi)
    }

    /// `H` and `f` summed as their definition reads: every step `k`, every pair of inputs.
    fn naive(n: usize, (a, b): (M3, G), e0: [f64; 3], q: [f64; 3], r: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
        let m = 2 * n;
        let (mut h, mut f) = (vec![0.0; m * m], vec![0.0; m]);
        let power = |p: usize| (0..p).fold(b, |g, _| times(&a, &g));
        let mut free = e0;
        for k in 0..n {
            free = a.map(|row| dot(&row, &free));
            for j1 in 0..=k {
                for j2 in 0..=k {
                    for c1 in 0..2 {
                        for c2 in 0..2 {
                            let (g1, g2) = (column(&power(k - j1), c1), column(&power(k - j2), c2));
                            h[(2 * j1 + c1) * m + 2 * j2 + c2] +=
                                (0..3).map(|i| q[i] * g1[i] * g2[i]).sum::<f64>();
                        }
                    }
                }
                for c in 0..2 {
                    let g = column(&power(k - j1), c);
                    f[2 * j1 + c] += (0..3).map(|i| q[i] * g[i] * free[i]).sum::<f64>();
                }
            }
        }
        for k in 0..n {
            h[2 * k * m + 2 * k] += r[0];
            h[(2 * k + 1) * m + 2 * k + 1] += r[1];
        }
        (h, f)
    }

    #[test]
    fn the_condensed_cost_is_its_definition_summed_in_another_order() {
        for (n, e0) in [(1, [0.3, 0.1, -0.2]), (7, [0.5, -0.3, 0.2]), (30, [-2.0, 1.0, 0.7])] {
            let args = (n, model(0.02, 4.0, 1.0), e0, [10.0, 3.0, 1.0], [0.1, 0.2]);
            let ((h, f), (h0, f0)) =
                (cost(args.0, args.1, args.2, args.3, args.4), naive(args.0, args.1, args.2, args.3, args.4));
            for (x, y) in h.iter().zip(&h0).chain(f.iter().zip(&f0)) {
                assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "n = {n}: {x} against {y}");
            }
        }
    }

    #[test]
    fn the_feedback_gain_gives_the_first_input_of_the_direct_solution() {
        let m = model(0.02, 4.0, 1.0);
        let (q, r) = ([10.0, 10.0, 1.0], [0.1, 0.1]);
        let k = feedback_gain(20, m, q, r).unwrap();
        for e0 in [[0.5, -0.3, 0.2], [-2.0, 1.0, -1.0], [0.0, 0.0, 0.01]] {
            let (h, f) = cost(20, m, e0, q, r);
            let z = unconstrained(&h, &f, 40).unwrap();
            for c in 0..2 {
                let u = dot(&k[c], &e0);
                assert!((u - z[c]).abs() <= 1e-9 * (1.0 + z[c].abs()), "{u} against {}", z[c]);
            }
        }
    }

    #[test]
    fn without_bounds_the_direct_solution_is_the_one_osqp_iterates_to() {
        for (n, e0) in [(20, [0.5, -0.3, 0.2]), (5, [-2.0, 1.0, -1.0]), (30, [0.01, 0.02, -0.03])] {
            let (h, f, a, lo, hi) = tick_qp(n, e0);
            let m = 2 * n;
            let direct = unconstrained(&h, &f, m).unwrap();
            let p = CscMatrix::from_row_iter_dense(m, m, h.iter().map(|x| 2.0 * x)).into_upper_tri();
            let q: Vec<f64> = f.iter().map(|x| 2.0 * x).collect();
            let a = CscMatrix::from_row_iter(4 * n, m, a.iter().copied());
            let mut problem = Problem::new(p, &q, a, &lo, &hi, &settings()).unwrap();
            let osqp = match problem.solve() {
                Status::Solved(s) | Status::SolvedInaccurate(s) => s.x().to_vec(),
                _ => panic!("OSQP failed"),
            };
            let scale = osqp.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
            for (d, o) in direct.iter().zip(&osqp) {
                // OSQP stops at eps_abs = eps_rel = 1e-5.
                assert!((d - o).abs() <= 1e-4 * scale, "n = {n}: {d} against {o}");
            }
            // And it is the minimiser: H z + f = 0.
            for i in 0..m {
                let r: f64 = (0..m).map(|j| h[i * m + j] * direct[j]).sum::<f64>() + f[i];
                assert!(r.abs() < 1e-9 * (1.0 + f[i].abs()), "row {i}: {r}");
            }
        }
    }
}
