//! 3x3 matrices for the pose filter: products, transposes, the inverse. Fixed-size arrays indexed
//! by `0..3` only, so every index is in bounds by construction.
#![allow(clippy::indexing_slicing, clippy::needless_range_loop)]

use crate::Real;

/// A 3x3 matrix, row-major.
pub type Mat3<T> = [[T; 3]; 3];

/// The identity.
pub fn identity<T: Real>() -> Mat3<T> {
    let mut m = [[T::ZERO; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = T::ONE;
    }
    m
}

/// `a b`.
pub fn mul<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut m = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// `a^T`.
pub fn transpose<T: Real>(a: &Mat3<T>) -> Mat3<T> {
    let mut m = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = a[j][i];
        }
    }
    m
}

/// `a + b`.
pub fn add<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut m = *a;
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] += b[i][j];
        }
    }
    m
}

/// `a - b`.
pub fn sub<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut m = *a;
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] -= b[i][j];
        }
    }
    m
}

/// `a x`.
pub fn apply<T: Real>(a: &Mat3<T>, x: [T; 3]) -> [T; 3] {
    [
        a[0][0] * x[0] + a[0][1] * x[1] + a[0][2] * x[2],
        a[1][0] * x[0] + a[1][1] * x[1] + a[1][2] * x[2],
        a[2][0] * x[0] + a[2][1] * x[1] + a[2][2] * x[2],
    ]
}

/// `(a + a^T) / 2`: keeps a covariance symmetric against round-off.
pub fn symmetrize<T: Real>(a: &Mat3<T>) -> Mat3<T> {
    let t = transpose(a);
    let mut m = add(a, &t);
    for row in m.iter_mut() {
        for v in row.iter_mut() {
            *v *= T::HALF;
        }
    }
    m
}

/// The inverse by cofactors, `None` when the determinant is not finite or not clearly non-zero.
pub fn inverse<T: Real>(a: &Mat3<T>) -> Option<Mat3<T>> {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]
    };
    let det = a[0][0] * c(0, 0) + a[0][1] * c(0, 1) + a[0][2] * c(0, 2);
    let scale = a.iter().flatten().fold(T::ZERO, |m, v| m.max(v.abs()));
    if !det.is_finite() || !(det.abs() > T::EPSILON * scale * scale * scale) {
        return None;
    }
    let mut m = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            // (adjugate)_ij = cofactor_ji.
            m[i][j] = c(j, i) / det;
        }
    }
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_undoes_the_matrix_and_refuses_a_singular_one() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0_f64]];
        let p = mul(&a, &inverse(&a).unwrap());
        for (i, row) in p.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
        assert!(inverse(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0_f64]]).is_none());
        assert!(inverse(&[[f64::NAN; 3]; 3]).is_none());
    }
}
