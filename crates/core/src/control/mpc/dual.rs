//! A small dense strictly convex QP, `min 1/2 x' H x + f' x` subject to constraints
//! `n_i' x >= b_i`, solved by the dual active-set method of Goldfarb and Idnani (1983, "A
//! numerically stable dual method for solving strictly convex quadratic programs", Math.
//! Programming 27), allocation-free.
//!
//! The method starts at the unconstrained minimiser `x0 = -H^-1 f` (optimal for the dual, no
//! constraint active) and adds one violated constraint at a time, dropping an active one whenever
//! its multiplier would turn negative. `J = L^-T Q` and the upper triangular `R` of
//! `L^-1 N_active = Q [R; 0]` (with `H = L L'`) are updated by Givens rotations, so that a step
//! costs `O(m^2)` and `H` is factored once for every QP that shares it (the caller passes
//! `L^-T`).
//!
//! Termination (the paper's Theorem 2): every full step adds a constraint and strictly
//! increases the dual objective, so no active set recurs; between two full steps at most `q`
//! partial steps drop a constraint each; there are finitely many active sets. Rounding can break
//! the strict increase on a degenerate problem, so the iterations are also capped at a bound no
//! regular problem reaches (`ITERATIONS`), and a capped solve reports `None`.

use super::MAX_HORIZON;

/// The largest number of variables.
pub(super) const M: usize = 2 * MAX_HORIZON;

/// A dense `M x M` matrix, row-major, of which the leading `m x m` block is used.
pub(super) type Mat = [[f64; M]; M];

/// A constraint `sign (x_i - x_j) >= bound` (`minus = Some(j)`) or `sign x_i >= bound`: the
/// MPC's bounds on its inputs and on their change per period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Row {
    /// The variable the constraint bounds.
    pub i: usize,
    /// The variable subtracted, for a change.
    pub minus: Option<usize>,
    /// +1 for a lower bound, -1 for an upper one.
    pub sign: f64,
    /// The bound (of `sign` times the row's value).
    pub bound: f64,
}

impl Row {
    /// `n' v` for the constraint's normal `n` and any vector `v` given by its entries.
    fn apply(&self, v: impl Fn(usize) -> f64) -> f64 {
        let minus = self.minus.map_or(0.0, &v);
        self.sign * (v(self.i) - minus)
    }

    /// How far `x` satisfies the constraint (negative: violated).
    fn slack(&self, x: &[f64; M]) -> f64 {
        self.apply(|i| x.get(i).copied().unwrap_or(0.0)) - self.bound
    }
}

/// The most constraints: each side of a bound and of a change, for each variable.
pub(super) const ROWS: usize = 4 * M;

/// Beyond this many steps a solve gives up (at most `2 * rows` drops and adds on any regular
/// problem, far fewer in practice).
const ITERATIONS: usize = 8 * (ROWS + M);

/// A violation below this (relative to the bound) counts as satisfied: it keeps rounding from
/// re-adding a constraint that was just satisfied to its last bits.
const TOLERANCE: f64 = 1e-12;

/// A normal whose part outside the active normals' span is below this share of it (squared)
/// lies in that span: `z` is rounding.
const PARALLEL: f64 = 1e-20;

/// The active set and its factors.
struct Active {
    /// `J = L^-T Q`; its first `q` columns span the active normals.
    j: Mat,
    /// `R`, upper triangular, `q x q`.
    r: Mat,
    /// The active constraints' indices in `rows`, and their multipliers.
    index: [usize; M],
    /// Whether each of `rows` is active.
    is_active: [bool; ROWS],
    u: [f64; M],
    q: usize,
    m: usize,
}

/// The minimiser of `1/2 x' H x + f' x` subject to `rows`, from `x0 = -H^-1 f` and
/// `l_inv_t = L^-T` (`H = L L'`, both `m x m`); `None` if the constraints are infeasible or the
/// iterations run out.
pub(super) fn solve(m: usize, l_inv_t: &Mat, x0: &[f64; M], rows: &[Row]) -> Option<[f64; M]> {
    let mut a = Active {
        j: *l_inv_t,
        r: [[0.0; M]; M],
        index: [0; M],
        is_active: [false; ROWS],
        u: [0.0; M],
        q: 0,
        m,
    };
    minimise(&mut a, x0, rows)
}

/// The iterations of [`solve`] on the active set `a` (empty, with `J = L^-T`); they leave the
/// active constraints and their multipliers in `a`.
fn minimise(a: &mut Active, x0: &[f64; M], rows: &[Row]) -> Option<[f64; M]> {
    let m = a.m;
    if m > M {
        return None;
    }
    let mut x = *x0;
    let mut steps = 0;
    while let Some(p) = most_violated(rows, &x, a) {
        let row = rows.get(p)?;
        let mut u_p = 0.0;
        loop {
            steps += 1;
            if steps > ITERATIONS {
                return None;
            }
            let d = a.project(row);
            let z = a.primal_direction(&d);
            let r = a.dual_direction(&d);
            // The partial step: as far as the first active multiplier reaching zero.
            let mut partial: Option<(f64, usize)> = None;
            for l in 0..a.q {
                let (rl, ul) = (r.get(l).copied().unwrap_or(0.0), a.u.get(l).copied().unwrap_or(0.0));
                if rl > 0.0 && partial.is_none_or(|(t, _)| ul / rl < t) {
                    partial = Some((ul / rl, l));
                }
            }
            // The full step: to where the constraint holds with equality; none when the normal
            // lies in the active normals' span (to rounding: then `z` is a residue of it).
            let along = row.apply(|i| z.get(i).copied().unwrap_or(0.0));
            let size: f64 = d.iter().take(m).map(|x| x * x).sum();
            let full = (along > PARALLEL * size && along.is_finite()).then(|| -row.slack(&x) / along);
            let t = match (full, partial) {
                (None, None) => return None,
                (Some(t2), Some((t1, _))) => t2.min(t1),
                (Some(t2), None) => t2,
                (None, Some((t1, _))) => t1,
            };
            if full.is_some() {
                for (xi, zi) in x.iter_mut().zip(&z).take(m) {
                    *xi += t * zi;
                }
            }
            for (ul, rl) in a.u.iter_mut().zip(&r).take(a.q) {
                *ul -= t * rl;
            }
            u_p += t;
            match (full, partial) {
                (Some(t2), p_step) if p_step.is_none_or(|(t1, _)| t2 <= t1) => {
                    a.add(p, d, u_p)?;
                    break;
                }
                (_, Some((_, k))) => a.drop(k),
                (_, None) => return None,
            }
        }
    }
    x.iter().take(m).all(|v| v.is_finite()).then_some(x)
}

/// The most violated constraint not in the active set, if any.
fn most_violated(rows: &[Row], x: &[f64; M], a: &Active) -> Option<usize> {
    let mut worst: Option<(f64, usize)> = None;
    for (k, row) in rows.iter().enumerate() {
        let s = row.slack(x);
        if s < -TOLERANCE * (1.0 + row.bound.abs())
            && worst.is_none_or(|(w, _)| s < w)
            && !a.is_active.get(k).copied().unwrap_or(false)
        {
            worst = Some((s, k));
        }
    }
    worst.map(|(_, k)| k)
}

impl Active {
    /// `d = J' n` for the constraint's normal `n`.
    fn project(&self, row: &Row) -> [f64; M] {
        let mut d = [0.0; M];
        for (c, dc) in d.iter_mut().enumerate().take(self.m) {
            *dc = row.apply(|i| self.j.get(i).and_then(|r| r.get(c)).copied().unwrap_or(0.0));
        }
        d
    }

    /// The step in `x`, `z = J_2 d_2`: the normal's part outside the active normals' span, in
    /// `H`'s metric.
    fn primal_direction(&self, d: &[f64; M]) -> [f64; M] {
        let mut z = [0.0; M];
        for (zi, row) in z.iter_mut().zip(&self.j).take(self.m) {
            *zi = row.iter().zip(d).take(self.m).skip(self.q).map(|(j, d)| j * d).sum();
        }
        z
    }

    /// The change of the active multipliers per unit step, `r = R^-1 d_1`.
    fn dual_direction(&self, d: &[f64; M]) -> [f64; M] {
        let mut r = [0.0; M];
        for l in (0..self.q).rev() {
            let row = self.r.get(l).copied().unwrap_or([0.0; M]);
            let later: f64 = (l + 1..self.q)
                .map(|c| row.get(c).copied().unwrap_or(0.0) * r.get(c).copied().unwrap_or(0.0))
                .sum();
            let diag = row.get(l).copied().unwrap_or(1.0);
            if let Some(rl) = r.get_mut(l) {
                *rl = (d.get(l).copied().unwrap_or(0.0) - later) / diag;
            }
        }
        r
    }

    /// Makes constraint `p` active with multiplier `u_p`: rotates `d`'s entries beyond `q` into
    /// entry `q` (and `J`'s columns alike); `d`'s first `q + 1` entries are `R`'s new column.
    fn add(&mut self, p: usize, mut d: [f64; M], u_p: f64) -> Option<()> {
        let q = self.q;
        for c in (q + 1..self.m).rev() {
            let (a, b) = (d.get(c - 1).copied()?, d.get(c).copied()?);
            if b == 0.0 {
                continue;
            }
            let h = libm::hypot(a, b);
            let (cs, sn) = (a / h, b / h);
            *d.get_mut(c - 1)? = h;
            *d.get_mut(c)? = 0.0;
            self.rotate_columns(c - 1, cs, sn);
        }
        for (l, dl) in d.iter().enumerate().take(q + 1) {
            *self.r.get_mut(l)?.get_mut(q)? = *dl;
        }
        *self.index.get_mut(q)? = p;
        *self.is_active.get_mut(p)? = true;
        *self.u.get_mut(q)? = u_p;
        self.q = q + 1;
        Some(())
    }

    /// Drops the `k`-th active constraint: removes `R`'s column `k` and rotates the rows below
    /// back to triangular form (and `J`'s columns alike).
    fn drop(&mut self, k: usize) {
        let q = self.q;
        if let Some(flag) = self.index.get(k).and_then(|&p| self.is_active.get_mut(p)) {
            *flag = false;
        }
        for row in self.r.iter_mut().take(q) {
            if let Some(tail) = row.get_mut(k..q) {
                tail.rotate_left(1);
            }
        }
        if let (Some(index), Some(u)) = (self.index.get_mut(k..q), self.u.get_mut(k..q)) {
            index.rotate_left(1);
            u.rotate_left(1);
        }
        for l in k..q.saturating_sub(1) {
            let at = |r: &Mat, i: usize| r.get(i).and_then(|row| row.get(l)).copied().unwrap_or(0.0);
            let (a, b) = (at(&self.r, l), at(&self.r, l + 1));
            let h = libm::hypot(a, b);
            if h == 0.0 {
                continue;
            }
            let (cs, sn) = (a / h, b / h);
            for c in l..q - 1 {
                let (x, y) = (at_col(&self.r, l, c), at_col(&self.r, l + 1, c));
                set(&mut self.r, l, c, cs * x + sn * y);
                set(&mut self.r, l + 1, c, -sn * x + cs * y);
            }
            set(&mut self.r, l + 1, l, 0.0);
            self.rotate_columns(l, cs, sn);
        }
        self.q = q - 1;
        for row in self.r.iter_mut() {
            if let Some(x) = row.get_mut(self.q) {
                *x = 0.0;
            }
        }
    }

    /// `J`'s columns `c` and `c + 1` rotated: `(cs J_c + sn J_c+1, -sn J_c + cs J_c+1)`.
    fn rotate_columns(&mut self, c: usize, cs: f64, sn: f64) {
        for row in self.j.iter_mut().take(self.m) {
            if let Some([a, b]) = row.get_mut(c..c + 2) {
                (*a, *b) = (cs * *a + sn * *b, -sn * *a + cs * *b);
            }
        }
    }
}

fn at_col(m: &Mat, i: usize, c: usize) -> f64 {
    m.get(i).and_then(|r| r.get(c)).copied().unwrap_or(0.0)
}

fn set(m: &mut Mat, i: usize, c: usize, v: f64) {
    if let Some(x) = m.get_mut(i).and_then(|r| r.get_mut(c)) {
        *x = v;
    }
}

#[cfg(test)]
// The tests write the textbook's indexed sums, to be checked against.
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;
    use std::vec;
    use std::vec::Vec;

    /// A random strictly convex QP of `m` variables: `H = B B' + I`, its `L^-T`, `f` and
    /// `x0 = -H^-1 f`, from a small deterministic generator.
    struct Qp {
        h: Vec<Vec<f64>>,
        f: Vec<f64>,
        l_inv_t: Mat,
        x0: [f64; M],
    }

    struct Lcg(u64);
    impl Lcg {
        /// Uniform in [-1, 1).
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    fn qp(m: usize, g: &mut Lcg) -> Qp {
        let b: Vec<Vec<f64>> = (0..m).map(|_| (0..m).map(|_| g.next()).collect()).collect();
        let h: Vec<Vec<f64>> = (0..m)
            .map(|i| {
                (0..m).map(|j| (0..m).map(|k| b[i][k] * b[j][k]).sum::<f64>() + f64::from(i == j)).collect()
            })
            .collect();
        let f: Vec<f64> = (0..m).map(|_| 3.0 * g.next()).collect();
        // Cholesky, L^-1 and x0 the plain way.
        let mut l = vec![vec![0.0; m]; m];
        for i in 0..m {
            for j in 0..=i {
                let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
                l[i][j] = if i == j { (h[i][i] - s).sqrt() } else { (h[i][j] - s) / l[j][j] };
            }
        }
        let mut l_inv_t = [[0.0; M]; M];
        for c in 0..m {
            for i in c..m {
                let s: f64 = (c..i).map(|k| l[i][k] * l_inv_t[k][c]).sum();
                l_inv_t[i][c] = (f64::from(i == c) - s) / l[i][i];
            }
        }
        // L^-1 is in l_inv_t untransposed so far; H^-1 = L^-T L^-1.
        let l_inv = l_inv_t;
        for i in 0..m {
            for j in 0..m {
                l_inv_t[i][j] = l_inv[j][i];
            }
        }
        let mut x0 = [0.0; M];
        for i in 0..m {
            x0[i] =
                -(0..m).map(|k| l_inv_t[i][k] * (0..m).map(|j| l_inv[k][j] * f[j]).sum::<f64>()).sum::<f64>();
        }
        Qp { h, f, l_inv_t, x0 }
    }

    /// Boxes on every variable and on its change from the one two places before (the MPC's
    /// shape), tight enough that many bind.
    fn rows(m: usize, g: &mut Lcg) -> Vec<Row> {
        let mut rows = Vec::new();
        for i in 0..m {
            let (lo, hi) = (-0.3 - 0.2 * g.next().abs(), 0.3 + 0.2 * g.next().abs());
            rows.push(Row { i, minus: None, sign: 1.0, bound: lo });
            rows.push(Row { i, minus: None, sign: -1.0, bound: -hi });
            if i >= 2 {
                let r = 0.1 + 0.1 * g.next().abs();
                rows.push(Row { i, minus: Some(i - 2), sign: 1.0, bound: -r });
                rows.push(Row { i, minus: Some(i - 2), sign: -1.0, bound: -r });
            }
        }
        rows
    }

    #[test]
    fn the_solution_meets_the_optimality_conditions() {
        let mut g = Lcg(7);
        let mut bound = 0;
        for case in 0..200 {
            let m = 2 + 2 * (case % 30);
            let p = qp(m, &mut g);
            let rows = rows(m, &mut g);
            let mut a = Active {
                j: p.l_inv_t,
                r: [[0.0; M]; M],
                index: [0; M],
                is_active: [false; ROWS],
                u: [0.0; M],
                q: 0,
                m,
            };
            let x = minimise(&mut a, &p.x0, &rows).expect("a feasible QP is solved");
            bound += a.q;
            // Primal feasibility, dual feasibility and complementary slackness.
            for (k, row) in rows.iter().enumerate() {
                assert!(row.slack(&x) >= -1e-9, "case {case}: row {k} violated by {}", row.slack(&x));
            }
            for l in 0..a.q {
                assert!(a.u[l] >= 0.0, "case {case}: multiplier {} < 0", a.u[l]);
                assert!(rows[a.index[l]].slack(&x).abs() <= 1e-9, "case {case}: an active row is slack");
            }
            // Stationarity: H x + f = sum of the active normals times their multipliers.
            for i in 0..m {
                let hx: f64 = (0..m).map(|j| p.h[i][j] * x[j]).sum::<f64>() + p.f[i];
                let pulled: f64 = (0..a.q)
                    .map(|l| {
                        let row = rows[a.index[l]];
                        a.u[l] * row.apply(|v| f64::from(v == i))
                    })
                    .sum();
                assert!(
                    (hx - pulled).abs() <= 1e-8 * (1.0 + hx.abs()),
                    "case {case}, x{i}: {hx} against {pulled}"
                );
            }
        }
        assert!(bound > 400, "the cases exercise the active set: {bound} active in all");
    }

    #[test]
    fn infeasible_constraints_are_reported() {
        let mut g = Lcg(3);
        let p = qp(4, &mut g);
        let rows = [
            Row { i: 1, minus: None, sign: 1.0, bound: 1.0 },
            Row { i: 1, minus: None, sign: -1.0, bound: 0.0 },
        ];
        assert_eq!(solve(4, &p.l_inv_t, &p.x0, &rows), None, "x1 >= 1 and x1 <= 0");
    }

    #[test]
    fn without_a_violated_constraint_the_unconstrained_minimiser_is_returned() {
        let mut g = Lcg(5);
        let p = qp(6, &mut g);
        let loose = [Row { i: 0, minus: None, sign: 1.0, bound: p.x0[0] - 1.0 }];
        assert_eq!(solve(6, &p.l_inv_t, &p.x0, &loose), Some(p.x0));
    }
}
