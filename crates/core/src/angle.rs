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
    // Most angles a step wraps are already in range: one comparison answers them (a NaN fails it).
    if a.abs() <= T::PI {
        return a;
    }
    if !a.is_finite() {
        return T::lit(f64::NAN);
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
        within_two_turns(a).unwrap_or_else(|| remainder_of_turns(a))
    }
}

/// The remainder of an angle about two turns from the range (a robot's heading after its first
/// turn, less a desired one), bit for bit: `a -+ 2 TAU` is exact (`2 TAU` is, and Sterbenz holds
/// for `TAU <= |a| <= 4 TAU`), and where it lies strictly within (-pi, pi) the nearest whole
/// number of turns is 2, so it is the IEEE remainder. `None` elsewhere, and for a zero, whose
/// sign the remainder takes from `a`.
#[inline]
fn within_two_turns<T: Real>(a: T) -> Option<T> {
    let two_turns = T::TWO * T::TAU;
    let r = if a > T::ZERO { a - two_turns } else { a + two_turns };
    (r > -T::PI && r < T::PI && r != T::ZERO).then_some(r)
}

/// The IEEE remainder of `a` by `TAU`, bit for bit, without libm's general `remainder` for the
/// few turns a run's angles make (a circle's phase after minutes): `a - n TAU` for the integer
/// `n` nearest `a / TAU`, with `TAU = HI + LO`, `HI = 6.28125` (8 bits) so that for `|n| <= 1024`
/// both `n HI` and `n LO` are exact (`LO` has at most 41 significant bits in f64 and 12 in f32),
/// `a - n HI` is exact (Sterbenz: the two are within a factor 1.5), and so is the last
/// difference, whose exact value, the remainder, is a float. A misrounded `n` gives a value of
/// magnitude at least `PI`, which is not taken: libm's `remainder` answers then, and beyond
/// 1,024 turns.
#[inline]
fn remainder_of_turns<T: Real>(a: T) -> T {
    let q = a / T::TAU;
    if q.abs() <= T::lit(1024.0) {
        let n = (q + T::HALF).floor();
        let hi = T::lit(6.28125);
        let r = (a - n * hi) - n * (T::TAU - hi);
        if r == T::ZERO {
            // The remainder's zero has the sign of `a`; the difference above is +0.
            return a * T::ZERO;
        }
        if r > -T::PI && r < T::PI {
            return r;
        }
    }
    a.remainder(T::TAU)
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

    #[test]
    fn half_turns_and_the_last_fast_turn_are_the_remainders() {
        let tau = 2.0 * PI;
        for n in [3.0f64, 5.0, -3.0, 2047.0, 2049.0, 6433.0] {
            let a = n * PI;
            assert_eq!(wrap_angle(a).to_bits(), libm::remainder(a, tau).to_bits(), "{a}");
            let b = n as f32 * core::f32::consts::PI;
            assert_eq!(
                wrap_angle(b).to_bits(),
                libm::remainderf(b, 2.0 * core::f32::consts::PI).to_bits(),
                "{b}"
            );
        }
        for a in [1024.0 * tau, 1024.5 * tau, -1024.0 * tau, 1025.0 * tau] {
            assert_eq!(wrap_angle(a).to_bits(), libm::remainder(a, tau).to_bits(), "{a}");
        }
    }

    #[test]
    fn two_turns_and_their_edges_are_the_remainders() {
        let tau = 2.0 * PI;
        for a in [3.0 * PI, 5.0 * PI, 2.0 * tau, -2.0 * tau, -3.0 * PI, -5.0 * PI, 12.5, -12.5] {
            for a in [a, f64::from_bits(a.to_bits() + 1), f64::from_bits(a.to_bits() - 1)] {
                assert_eq!(wrap_angle(a).to_bits(), libm::remainder(a, tau).to_bits(), "{a}");
                let b = a as f32;
                let rb = libm::remainderf(b, 2.0 * core::f32::consts::PI);
                assert_eq!(wrap_angle(b).to_bits(), rb.to_bits(), "{b}");
            }
        }
    }

    proptest::proptest! {
        /// Within two and a half turns (a robot's heading after its first turns), the remainder
        /// bit for bit, in f64 and f32.
        #[test]
        fn two_turns_wrap_to_the_ieee_remainder(a in -5.0 * PI..5.0 * PI, b in -16.0f32..16.0) {
            proptest::prop_assert_eq!(wrap_angle(a).to_bits(), libm::remainder(a, 2.0 * PI).to_bits());
            let tau = 2.0 * core::f32::consts::PI;
            proptest::prop_assert_eq!(wrap_angle(b).to_bits(), libm::remainderf(b, tau).to_bits());
        }

        /// The turns a run makes wrap to libm's remainder, bit for bit, in f64 and f32.
        #[test]
        fn wrapping_is_the_ieee_remainder(a in -1e4f64..1e4, b in -1e4f32..1e4) {
            proptest::prop_assert_eq!(wrap_angle(a).to_bits(), libm::remainder(a, 2.0 * PI).to_bits());
            let tau = 2.0 * core::f32::consts::PI;
            proptest::prop_assert_eq!(wrap_angle(b).to_bits(), libm::remainderf(b, tau).to_bits());
        }
    }
}
