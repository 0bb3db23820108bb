//! Small square matrices for the filter (`N x N`, row-major, fixed-size arrays): products that
//! skip zeros, the symmetric `F P F^T + Q`, and the quadratic form `e^T P^-1 e` through a
//! Cholesky factor.
//! Every index runs over `0..N` of an `[_; N]`, so each is in bounds by construction.
#![allow(clippy::indexing_slicing, clippy::needless_range_loop)]

use crate::Real;

/// An `N x N` matrix, row-major.
pub type Mat<T, const N: usize> = [[T; N]; N];

/// The zero matrix.
pub fn zero<T: Real, const N: usize>() -> Mat<T, N> {
    [[T::ZERO; N]; N]
}

/// The identity.
#[cfg(test)]
pub fn identity<T: Real, const N: usize>() -> Mat<T, N> {
    let mut m = zero();
    for i in 0..N {
        m[i][i] = T::ONE;
    }
    m
}

/// `a b`, skipping the zeros of `a` (the filter's Jacobians are mostly zeros).
pub fn mul<T: Real, const N: usize>(a: &Mat<T, N>, b: &Mat<T, N>) -> Mat<T, N> {
    let mut m = zero();
    for i in 0..N {
        for k in 0..N {
            let aik = a[i][k];
            if aik == T::ZERO {
                continue;
            }
            for j in 0..N {
                m[i][j] += aik * b[k][j];
            }
        }
    }
    m
}

/// `a b^T + c` for a result known to be symmetric (`F P F^T + Q`): the upper triangle is
/// computed, skipping the zeros of `b`, and mirrored, so the result is symmetric to the bit.
pub fn mul_transposed_symmetric<T: Real, const N: usize>(
    a: &Mat<T, N>,
    b: &Mat<T, N>,
    c: &Mat<T, N>,
) -> Mat<T, N> {
    let mut m = *c;
    for j in 0..N {
        for k in 0..N {
            let bjk = b[j][k];
            if bjk == T::ZERO {
                continue;
            }
            for i in 0..=j {
                m[i][j] += a[i][k] * bjk;
            }
        }
        for i in 0..j {
            m[j][i] = m[i][j];
        }
    }
    m
}

/// `a x`, skipping the zeros of `x` (a measurement's gradient touches few states).
pub fn apply<T: Real, const N: usize>(a: &Mat<T, N>, x: &[T; N]) -> [T; N] {
    let mut y = [T::ZERO; N];
    for k in 0..N {
        let xk = x[k];
        if xk == T::ZERO {
            continue;
        }
        for i in 0..N {
            y[i] += a[i][k] * xk;
        }
    }
    y
}

/// `a . b`.
pub fn dot<T: Real, const N: usize>(a: &[T; N], b: &[T; N]) -> T {
    a.iter().zip(b.iter()).fold(T::ZERO, |acc, (x, y)| acc + *x * *y)
}

/// `e^T P^-1 e` for a symmetric positive-definite `P`, as `|L^-1 e|^2` with `P = L L^T`
/// (Cholesky); `None` when `P` is not positive definite or not finite.
pub fn inverse_quadratic<T: Real, const N: usize>(p: &Mat<T, N>, e: &[T; N]) -> Option<T> {
    let mut l: Mat<T, N> = zero();
    for i in 0..N {
        for j in 0..=i {
            let mut s = p[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if !(s > T::ZERO) || !s.is_finite() {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // Forward substitution: L z = e.
    let mut z = [T::ZERO; N];
    for i in 0..N {
        let mut s = e[i];
        for k in 0..i {
            s -= l[i][k] * z[k];
        }
        z[i] = s / l[i][i];
    }
    let q = dot(&z, &z);
    q.is_finite().then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_the_quadratic_form_against_hand_values() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0_f64]];
        assert_eq!(mul(&a, &identity()), a);
        assert_eq!(mul_transposed_symmetric(&a, &a, &zero()), mul(&a, &a), "a is symmetric");
        let b = [[1.0, 2.0, 0.0], [0.0, 1.0, 3.0], [0.0, 0.0, 1.0_f64]];
        // b a b^T + I by hand: its (0, 0) entry is a00 + 4 a01 + 4 a11 + 1 = 4 + 4 + 12 + 1.
        let bab = mul_transposed_symmetric(&mul(&b, &a), &b, &identity());
        assert_eq!(bab[0][0], 21.0);
        assert_eq!(bab[1][2], bab[2][1]);
        // diag(4, 9): e = (2, 3) gives 4/4 + 9/9 = 2.
        let d = [[4.0, 0.0], [0.0, 9.0_f64]];
        assert!((inverse_quadratic(&d, &[2.0, 3.0]).unwrap() - 2.0).abs() < 1e-15);
        // [[2, 1], [1, 2]]^-1 = [[2, -1], [-1, 2]] / 3: e = (1, 1) gives 2/3.
        let c = [[2.0, 1.0], [1.0, 2.0_f64]];
        assert!((inverse_quadratic(&c, &[1.0, 1.0]).unwrap() - 2.0 / 3.0).abs() < 1e-15);
        assert!(inverse_quadratic(&[[1.0, 2.0], [2.0, 4.0_f64]], &[1.0, 0.0]).is_none());
        assert!(inverse_quadratic(&[[f64::NAN; 2]; 2], &[1.0, 0.0]).is_none());
    }
}
