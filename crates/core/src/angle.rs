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
    // a - 2 pi round(a / 2 pi), then a final correction for rounding at the edges.
    let turns = ((a + T::PI) / T::TAU).floor();
    let w = a - turns * T::TAU;
    if w > T::PI {
        w - T::TAU
    } else if w < -T::PI {
        w + T::TAU
    } else {
        w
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
    }
}
