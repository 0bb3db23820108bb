//! The MPC's quadratic program, condensed onto the inputs (the `mpc` feature), allocation-free.
//!
//! Variables `z = (u_0, ..., u_N-1)`, `u_k = (v_k - v_d, w_k - w_d)`. The predicted errors are
//! `e_k = A^k e_0 + sum_j<k A^(k-1-j) B u_j`, so the cost is `z' H z + 2 f' z` with
//! `H = sum_k G_k' Q G_k + R`, `f = sum_k G_k' Q A^k e_0 = F e_0`; the constraints bound the
//! speeds and their changes per period. `H` and `F` depend on the period, `v_d`, `w_d`, the
//! horizon and the weights, not on the error: one factorisation serves every period that shares
//! them (a circle's whole run), and the bounded QP is solved from it by the dual active-set
//! method ([`super::dual`]).

use super::dual::{self, Mat, Row, M, ROWS};
use super::{CommandLimits, ModelPredictive, MAX_HORIZON};
use crate::control::ControlInput;
use crate::{Real, Velocity};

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

fn at(m: &Mat, i: usize, j: usize) -> f64 {
    m.get(i).and_then(|r| r.get(j)).copied().unwrap_or(0.0)
}

fn set(m: &mut Mat, i: usize, j: usize, x: f64) {
    if let Some(s) = m.get_mut(i).and_then(|r| r.get_mut(j)) {
        *s = x;
    }
}

/// The linearised model over one period `t`: `A` and `B`.
fn model(t: f64, v_d: f64, w_d: f64) -> (M3, G) {
    let a = [[1.0, t * w_d, 0.0], [-t * w_d, 1.0, t * v_d], [0.0, 0.0, 1.0]];
    // u_v enters x_e' with -1, u_w enters theta_e' with -1.
    (a, [[-t, 0.0], [0.0, 0.0], [0.0, -t]])
}

/// `M_p = A^p B` for `p < n`: the predicted error `e_k+1` responds to `u_j` (`j <= k`) by
/// `M_k-j`.
fn responses(n: usize, (a, b): (M3, G)) -> [G; MAX_HORIZON] {
    let mut responses = [[[0.0; 2]; 3]; MAX_HORIZON];
    let mut mp = b;
    for response in responses.iter_mut().take(n.min(MAX_HORIZON)) {
        *response = mp;
        mp = times(&a, &mp);
    }
    responses
}

/// `H`: its block `(j1, j2)` for `j1 >= j2` is `sum_p=0..n-1-j1 M_p' Q M_p+j1-j2`, plus `R` on
/// the diagonal, a running sum per block diagonal. It does not depend on the error, so one `H`
/// serves every error (the feedback gain's three unit errors, every period of a circle).
fn hessian(n: usize, responses: &[G; MAX_HORIZON], q: [f64; 3], r: [f64; 2]) -> Mat {
    let n = n.min(MAX_HORIZON);
    // (M_p' Q M_s)[c1][c2].
    let block = |p: &G, s: &G, c1: usize, c2: usize| -> f64 {
        (0..3).map(|row| q.get(row).copied().unwrap_or(0.0) * entry(p, row, c1) * entry(s, row, c2)).sum()
    };
    let mut h = [[0.0; M]; M];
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
                    set(&mut h, 2 * j1 + c1, 2 * j2 + c2, *x);
                    set(&mut h, 2 * j2 + c2, 2 * j1 + c1, *x);
                }
            }
        }
    }
    for k in 0..n {
        if let Some(row) = h.get_mut(2 * k) {
            add(row, 2 * k, r[0]);
        }
        if let Some(row) = h.get_mut(2 * k + 1) {
            add(row, 2 * k + 1, r[1]);
        }
    }
    h
}

/// `f`: `f_j = sum_p=0..n-1-j M_p' Q A^p+j+1 e_0`.
fn linear(n: usize, (a, _): (M3, G), responses: &[G; MAX_HORIZON], e0: [f64; 3], q: [f64; 3]) -> [f64; M] {
    let n = n.min(MAX_HORIZON);
    // Q A^i e_0 for i = 1..n.
    let mut weighted = [[0.0; 3]; MAX_HORIZON];
    let mut free = e0;
    for w in weighted.iter_mut().take(n) {
        free = a.map(|row| dot(&row, &free));
        *w = [q[0] * free[0], q[1] * free[1], q[2] * free[2]];
    }
    let mut f = [0.0; M];
    for j in 0..n {
        for p in 0..n - j {
            if let (Some(mp), Some(w)) = (responses.get(p), weighted.get(p + j)) {
                for c in 0..2 {
                    add(&mut f, 2 * j + c, dot(&column(mp, c), w));
                }
            }
        }
    }
    f
}

fn entry(g: &G, row: usize, c: usize) -> f64 {
    g.get(row).and_then(|r| r.get(c)).copied().unwrap_or(0.0)
}

/// The lower Cholesky factor `L` of `H` (`m x m`, `H = L L'`), which `R > 0` makes positive
/// definite; `None` if it is not. A dense factorisation of at most 60 x 60 is a dozen lines; a
/// linear-algebra crate would be a large dependency for it.
fn cholesky(h: &Mat, m: usize) -> Option<Mat> {
    let mut l = [[0.0; M]; M];
    for i in 0..m.min(M) {
        let (done, rest) = l.split_at_mut(i);
        let row = rest.first_mut()?;
        for j in 0..=i {
            let other = if j < i { done.get(j)?.get(..j)? } else { row.get(..j)? };
            let dot: f64 = row.get(..j)?.iter().zip(other).map(|(x, y)| x * y).sum();
            let v = at(h, i, j) - dot;
            let entry = if j == i {
                if !(v > 0.0) {
                    return None;
                }
                libm::sqrt(v)
            } else {
                v / done.get(j)?.get(j)?
            };
            *row.get_mut(j)? = entry;
        }
    }
    Some(l)
}

/// `z` with `H z = -f`, from `H`'s factor `L`: `L y = -f`, then `L' z = y`.
fn substitute(l: &Mat, f: &[f64; M], m: usize) -> Option<[f64; M]> {
    let mut y = [0.0; M];
    for i in 0..m {
        let dot: f64 = (0..i).map(|k| at(l, i, k) * y.get(k).copied().unwrap_or(0.0)).sum();
        *y.get_mut(i)? = (-f.get(i)? - dot) / at(l, i, i);
    }
    let mut z = [0.0; M];
    for i in (0..m).rev() {
        let dot: f64 = (i + 1..m).map(|k| at(l, k, i) * z.get(k).copied().unwrap_or(0.0)).sum();
        *z.get_mut(i)? = (y.get(i)? - dot) / at(l, i, i);
    }
    Some(z)
}

/// Without bounds the QP's minimiser is linear in the error, `z = -H^-1 F e_0` (`f = F e_0`):
/// its first input is the feedback `u_0 = K e_0`, `K` the first two rows of `-H^-1 F`, the same
/// at every tick whose `v_d`, `w_d`, period, horizon and weights are the same (a circle's run
/// computes it once). Its columns are the solutions for `e_0` = each unit error.
fn feedback_gain(n: usize, model: (M3, G), q: [f64; 3], r: [f64; 2]) -> Option<[[f64; 3]; 2]> {
    let responses = responses(n, model);
    let l = cholesky(&hessian(n, &responses, q, r), 2 * n)?;
    let mut k = [[0.0; 3]; 2];
    for i in 0..3 {
        let mut unit = [0.0; 3];
        *unit.get_mut(i)? = 1.0;
        let z = substitute(&l, &linear(n, model, &responses, unit, q), 2 * n)?;
        for (c, row) in k.iter_mut().enumerate() {
            *row.get_mut(i)? = *z.get(c)?;
        }
    }
    Some(k)
}

/// What the bounded QPs of one `H` share: `L^-T` (`H = L L'`), and the unconstrained minimiser's
/// response to each unit error, `-H^-1 F`.
pub(super) struct Factor {
    l_inv_t: Mat,
    response: [[f64; 3]; M],
}

impl Factor {
    fn new(n: usize, model: (M3, G), q: [f64; 3], r: [f64; 2]) -> Option<Self> {
        let m = 2 * n;
        let responses = responses(n, model);
        let l = cholesky(&hessian(n, &responses, q, r), m)?;
        let mut response = [[0.0; 3]; M];
        for i in 0..3 {
            let mut unit = [0.0; 3];
            *unit.get_mut(i)? = 1.0;
            let z = substitute(&l, &linear(n, model, &responses, unit, q), m)?;
            for (row, zi) in response.iter_mut().zip(&z).take(m) {
                *row.get_mut(i)? = *zi;
            }
        }
        // L^-1 by forward substitution, column by column of the identity; stored transposed.
        let mut l_inv_t = [[0.0; M]; M];
        for c in 0..m {
            for i in c..m {
                let dot: f64 = (c..i).map(|k| at(&l, i, k) * at(&l_inv_t, c, k)).sum();
                let unit = if i == c { 1.0 } else { 0.0 };
                set(&mut l_inv_t, c, i, (unit - dot) / at(&l, i, i));
            }
        }
        Some(Self { l_inv_t, response })
    }
}

/// The constraint rows on `z` of [`dual::solve`] and their count: `v_k`, `w_k` within their
/// bounds, and their changes per period (the first from the last command), each side of each.
fn constraints(
    n: usize,
    t: f64,
    nominal: [f64; 2],
    l: &CommandLimits<f64>,
    prev: Option<[f64; 2]>,
) -> ([Row; ROWS], usize) {
    let mut rows = [Row { i: 0, minus: None, sign: 1.0, bound: 0.0 }; ROWS];
    let mut count = 0;
    let mut push = |i: usize, minus: Option<usize>, lo: f64, hi: f64| {
        for (sign, bound) in [(1.0, lo), (-1.0, -hi)] {
            if let Some(slot) = rows.get_mut(count) {
                *slot = Row { i, minus, sign, bound };
                count += 1;
            }
        }
    };
    let bound = [l.v, l.w];
    let rate = [l.accel, l.alpha];
    for k in 0..n.min(MAX_HORIZON) {
        for (s, ((&nom, &bound), &rate)) in nominal.iter().zip(&bound).zip(&rate).enumerate() {
            let i = 2 * k + s;
            if let Some(b) = bound {
                push(i, None, -b - nom, b - nom);
            }
            let centre = match (k, prev) {
                (0, Some(p)) => p.get(s).map(|p| p - nom),
                (0, None) => None,
                _ => Some(0.0),
            };
            if let (Some(r), Some(centre)) = (rate, centre) {
                push(i, k.checked_sub(1).map(|k| 2 * k + s), centre - r * t, centre + r * t);
            }
        }
    }
    (rows, count)
}

/// Solves this tick's QP; `None` when it is infeasible or the data are not finite.
pub(super) fn solve<T: Real>(c: &mut ModelPredictive<T>, input: &ControlInput<T>) -> Option<Velocity<T>> {
    let n = c.steps();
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
    let key = [n as f64, t, v_d, w_d, q[0], q[1], q[2], r[0], r[1]].map(f64::to_bits);
    if [limits.v, limits.w, limits.accel, limits.alpha].iter().all(Option::is_none) {
        let k = match c.feedback {
            Some((at, k)) if at == key => k,
            _ => feedback_gain(n, model(t, v_d, w_d), q, r)?,
        };
        c.feedback = Some((key, k));
        let u = k.map(|row| dot(&row, &e0));
        return Some(Velocity::new(T::lit(v_d + u[0]), T::lit(w_d + u[1])));
    }
    let (rows, count) = constraints(n, t, [v_d, w_d], &limits, prev);
    let z = with_factor(
        key,
        || Factor::new(n, model(t, v_d, w_d), q, r),
        |factor| {
            let mut x0 = [0.0; M];
            for (x, row) in x0.iter_mut().zip(&factor.response) {
                *x = dot(row, &e0);
            }
            dual::solve(2 * n, &factor.l_inv_t, &x0, rows.get(..count)?)
        },
    )?;
    let (u0, u1) = (z.first().copied()?, z.get(1).copied()?);
    Some(Velocity::new(T::lit(v_d + u0), T::lit(w_d + u1)))
}

/// Runs `solve` on the factor of `key` (the bits of the horizon, period, `v_d`, `w_d`, `Q` and
/// `R`): a thread's last one is kept (a circle's run factors once) rather than in the
/// controller, whose every value it would make 29 KB larger. The factor is a pure function of
/// `key`, so which thread computed it does not change a bit.
#[cfg(feature = "std")]
fn with_factor<R>(
    key: [u64; 9],
    build: impl FnOnce() -> Option<Factor>,
    solve: impl FnOnce(&Factor) -> Option<R>,
) -> Option<R> {
    use std::boxed::Box;
    std::thread_local! {
        static LAST: core::cell::RefCell<Option<([u64; 9], Box<Factor>)>> = const { core::cell::RefCell::new(None) };
    }
    LAST.with(|last| {
        let mut last = last.try_borrow_mut().ok()?;
        if last.as_ref().is_none_or(|(at, _)| *at != key) {
            *last = Some((key, Box::new(build()?)));
        }
        solve(&last.as_ref()?.1)
    })
}

/// Without `std` (a firmware), the factor is computed at each solve, on the stack.
#[cfg(not(feature = "std"))]
fn with_factor<R>(
    _: [u64; 9],
    build: impl FnOnce() -> Option<Factor>,
    solve: impl FnOnce(&Factor) -> Option<R>,
) -> Option<R> {
    solve(&build()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use osqp::{CscMatrix, Problem, Settings, Status};
    use proptest::prelude::*;
    use std::vec;
    use std::vec::Vec;

    /// `H` (`2n x 2n`) and `f` of the condensed cost for `n <= MAX_HORIZON` steps, in `O(n^2)`
    /// ([`hessian`] and [`linear`]).
    fn cost(n: usize, model: (M3, G), e0: [f64; 3], q: [f64; 3], r: [f64; 2]) -> (Mat, [f64; M]) {
        let responses = responses(n, model);
        (hessian(n, &responses, q, r), linear(n, model, &responses, e0, q))
    }

    /// The minimiser of `z' H z + 2 f' z` with no constraint, `H z = -f`: the exact solution of a QP
    /// whose bounds are all infinite.
    fn unconstrained(h: &Mat, f: &[f64; M], m: usize) -> Option<[f64; M]> {
        substitute(&cholesky(h, m)?, f, m)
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
            let m = 2 * n;
            for i in 0..m {
                for j in 0..m {
                    let (x, y) = (h[i][j], h0[i * m + j]);
                    assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "n = {n}: {x} against {y}");
                }
                assert!(
                    (f[i] - f0[i]).abs() <= 1e-12 * (1.0 + f0[i].abs()),
                    "n = {n}: {} against {}",
                    f[i],
                    f0[i]
                );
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

    /// OSQP's minimiser of `z' H z + 2 f' z` subject to `rows` (one-sided each), at the 1e-5
    /// tolerance the MPC used it at, and whether its polish (an exact solve on the active set it
    /// found) succeeded when `polish` (never when OSQP stopped short of its tolerance).
    fn osqp(h: &Mat, f: &[f64; M], m: usize, rows: &[Row], polish: bool) -> (Vec<f64>, bool) {
        let p =
            CscMatrix::from_row_iter_dense(m, m, (0..m * m).map(|k| 2.0 * h[k / m][k % m])).into_upper_tri();
        let q: Vec<f64> = f.iter().take(m).map(|x| 2.0 * x).collect();
        // Without a row OSQP still needs a constraint: x0 within +-infinity.
        let mut a = vec![0.0; rows.len().max(1) * m];
        let (mut lo, hi) = (vec![-1e30; rows.len().max(1)], vec![1e30; rows.len().max(1)]);
        for (k, row) in rows.iter().enumerate() {
            a[k * m + row.i] += row.sign;
            if let Some(j) = row.minus {
                a[k * m + j] -= row.sign;
            }
            lo[k] = row.bound;
        }
        let a = CscMatrix::from_row_iter_dense(rows.len().max(1), m, a);
        let settings = Settings::default()
            .verbose(false)
            .eps_abs(1e-5)
            .eps_rel(1e-5)
            .max_iter(20_000)
            .adaptive_rho_interval(Some(25))
            .polish(polish);
        let mut problem = Problem::new(p, &q, a, &lo, &hi, &settings).unwrap();
        match problem.solve() {
            Status::Solved(s) => (s.x().to_vec(), s.polish_status() == osqp::PolishStatus::Successful),
            // An ill-conditioned problem (a long horizon, tight rate bounds) can take ADMM past
            // its iterations: its point is no reference, as an unpolished one is not.
            Status::MaxIterationsReached(s) | Status::SolvedInaccurate(s) => (s.x().to_vec(), false),
            other => panic!("OSQP: {other:?}"),
        }
    }

    #[test]
    fn without_bounds_the_direct_solution_is_the_one_osqp_iterates_to() {
        for (n, e0) in [(20, [0.5, -0.3, 0.2]), (5, [-2.0, 1.0, -1.0]), (30, [0.01, 0.02, -0.03])] {
            let (h, f) = cost(n, model(0.02, 4.0, 1.0), e0, [10.0, 10.0, 1.0], [0.1, 0.1]);
            let m = 2 * n;
            let direct = unconstrained(&h, &f, m).unwrap();
            let (osqp, _) = osqp(&h, &f, m, &[], false);
            let scale = osqp.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
            for (d, o) in direct.iter().zip(&osqp) {
                // OSQP stops at eps_abs = eps_rel = 1e-5.
                assert!((d - o).abs() <= 1e-4 * scale, "n = {n}: {d} against {o}");
            }
            // And it is the minimiser: H z + f = 0.
            for i in 0..m {
                let r: f64 = (0..m).map(|j| h[i][j] * direct[j]).sum::<f64>() + f[i];
                assert!(r.abs() < 1e-9 * (1.0 + f[i].abs()), "row {i}: {r}");
            }
        }
    }

    type Tick = (usize, f64, [f64; 2], [f64; 3], CommandLimits<f64>, Option<[f64; 2]>);

    /// One bounded tick: horizon, period, `(v_d, w_d)`, error, limits and the last command.
    fn tick() -> impl Strategy<Value = Tick> {
        let limit = |lo: f64, hi: f64| proptest::option::weighted(0.8, lo..hi);
        (
            1usize..=MAX_HORIZON,
            0.005f64..0.1,
            (-4.0f64..4.0, -2.0f64..2.0),
            (-2.0f64..2.0, -2.0f64..2.0, -1.5f64..1.5),
            (limit(0.5, 6.0), limit(0.5, 4.0), limit(0.5, 20.0), limit(0.5, 40.0)),
            proptest::option::of((-1.0f64..1.0, -1.0f64..1.0)),
        )
            .prop_map(|(n, t, (v, w), (x, y, th), (lv, lw, la, lb), prev)| {
                let limits = CommandLimits { v: lv, w: lw, accel: la, alpha: lb };
                // The last command was within the speed bounds (the MPC clips it there).
                let clip = |x: f64, b: Option<f64>| b.map_or(x, |b| x.clamp(-b, b));
                let prev = prev.map(|(a, b)| [clip(v + a, lv), clip(w + b, lw)]);
                (n, t, [v, w], [x, y, th], limits, prev)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// The plan is OSQP's, at the 1e-5 tolerance the MPC ran OSQP at and polished (a solve
        /// on the active set OSQP found, regularised): within the bounds, no costlier than
        /// OSQP's, and within 1e-5 of the plan's size of it unless strictly cheaper. OSQP's
        /// polish is not exact where the cost barely moves: at 25 steps it left `w` inputs 7e-4
        /// from ours at a cost 1e-10 higher; the QP is strictly convex, so the cheaper feasible
        /// plan is the nearer to its one minimiser.
        #[test]
        fn bounded_plans_are_the_ones_osqp_finds((n, t, [v_d, w_d], e0, limits, prev) in tick()) {
            let (q, r) = ([10.0, 10.0, 1.0], [0.1, 0.1]);
            let model = model(t, v_d, w_d);
            let (h, f) = cost(n, model, e0, q, r);
            let (rows, count) = constraints(n, t, [v_d, w_d], &limits, prev);
            let rows = &rows[..count];
            let factor = Factor::new(n, model, q, r).unwrap();
            let mut x0 = [0.0; M];
            for (x, row) in x0.iter_mut().zip(&factor.response) {
                *x = dot(row, &e0);
            }
            let m = 2 * n;
            let ours = dual::solve(m, &factor.l_inv_t, &x0, rows).expect("feasible: the last command holds");
            let (theirs, polished) = osqp(&h, &f, m, rows, true);
            // An unpolished ADMM point is only as near as its residuals (a few in a hundred
            // cases, and those where OSQP ran out of iterations); the optimality conditions are
            // the dual module's test.
            prop_assume!(polished);
            for row in rows {
                let value = row.sign * (ours[row.i] - row.minus.map_or(0.0, |j| ours[j]));
                prop_assert!(value >= row.bound - 1e-9 * (1.0 + row.bound.abs()), "{row:?}: {value}");
            }
            let j = |z: &[f64]| -> f64 {
                (0..m).map(|i| z[i] * ((0..m).map(|k| h[i][k] * z[k]).sum::<f64>() + 2.0 * f[i])).sum()
            };
            let (mine, osqps) = (j(&ours), j(&theirs));
            prop_assert!(mine <= osqps + 1e-9 * (1.0 + osqps.abs()), "cost {mine} against OSQP's {osqps}");
            let scale = theirs.iter().fold(1.0_f64, |s, v| s.max(v.abs()));
            for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                prop_assert!((a - b).abs() <= 1e-5 * scale || mine < osqps, "u{i}: {a} against OSQP's {b}");
            }
        }
    }
}
