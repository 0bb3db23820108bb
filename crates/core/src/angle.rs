//! Angle wrapping (the paper's eqs. 17-18).

use crate::Real;

/// Wraps an angle (rad) into [-pi, pi] (eqs. 17-18: take the short way round).
///
/// Any finite input maps into [-pi, pi]; a non-finite input is returned as NaN.
///
/// ```
/// use waylay_core::wrap_angle;
/// let a: f64 = wrap_angle(3.0 * core::f64::consts::PI / 2.0);
/// assert!((a + core::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// ```
#[inline]
pub fn wrap_angle<T: Real>(a: T) -> T {
    if !a.is_finite() {
        return T::lit(f64::NAN);
    }
    if a >= -T::PI && a <= T::PI {
        return a;
    }
    // Within one turn of the range, a -+ TAU is exact (Sterbenz: TAU/2 <= |a| <= 2 TAU) and
    // equals the IEEE remainder below; beyond, the remainder is exact and lies in
    // [-TAU/2, TAU/2] = [-PI, PI] (TAU = 2 PI exactly).
    let three_pi = T::lit(3.0) * T::PI;
    if a > T::PI && a < three_pi {
        a - T::TAU
    } else if a < -T::PI && a > -three_pi {
        a + T::TAU
    } else {
        a.remainder(T::TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn hand_values() {
        assert_eq!(wrap_angle(0.5f64), 0.5);
        assert!((wrap_angle(2.0 * PI + 0.25) - 0.25).abs() < 1e-12);
        assert!((wrap_angle(-2.0 * PI - 0.25) + 0.25).abs() < 1e-12);
        assert!((wrap_angle(7.0 * PI) - PI).abs() < 1e-12 || (wrap_angle(7.0 * PI) + PI).abs() < 1e-12);
        assert!(wrap_angle(f64::INFINITY).is_nan());
        // The shortcut within one turn gives the remainder's bits.
        for a in [3.2f64, 5.0, 9.42, -3.2, -7.7, 9.4247] {
            assert_eq!(wrap_angle(a), libm::remainder(a, 2.0 * PI), "{a}");
        }
    }
}
