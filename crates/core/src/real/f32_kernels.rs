//! Single-precision kernels computed in single precision, for `f32` on every target: on a
//! Cortex-M4F, whose FPU is single-precision only, libm's `f32` functions compute in `f64` and so
//! in software; these use only `f32` additions, multiplications and divisions, which are IEEE
//! exact-rounded on every target, so the host's `f32` run and the firmware's stay bit-identical.
//!
//! Polynomials after Cephes (S. L. Moshier, *Methods and Programs for Mathematical Functions*,
//! 1989): `sinf`/`cosf` on [-pi/4, pi/4], `atanf` on [-tan(pi/8), tan(pi/8)], `asinf` on
//! [0, 0.5]. Maximum errors against `f64` references over **every** `f32` of each range, measured
//! by `cargo run --release -p waylay-core --example f32_kernels` (5 min 42 s on two cores here);
//! the tests below check dense samples against the same bounds:
//!
//! | kernel | range | max error |
//! | --- | --- | --- |
//! | `sin_cos` | abs(x) <= pi | 1.48 ulp |
//! | `sin_cos` | abs(x) <= 6000 rad (headings that wind) | 7.8e-8 absolute |
//! | `atan2` | `atan2(r, 1)` and `atan2(1, -r)`, every finite r >= 0 | 3.35 ulp |
//! | `asin` | [-1, 1] | 2.67 ulp |
//! | `sqrt` | every finite x >= 0 | 0.76 ulp |
//! | `hypot` | `hypot(x, 1)`, every finite x >= 0 (2 ulp on the tests' 2-D samples) | 1.28 ulp |
//!
//! Beyond 6000 rad `sin_cos` falls back to libm (an exact reduction); the control step never
//! meets such angles within a run of hours.

use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Above this, `sin_cos` uses libm's exact argument reduction.
const REDUCTION_LIMIT: f32 = 6000.0;

/// `x` rounded to the nearest integer (ties away from zero), as `f32`; `abs(x) < 2^23`.
#[inline]
fn round(x: f32) -> f32 {
    (if x >= 0.0 { x + 0.5 } else { x - 0.5 }) as i32 as f32
}

/// `(sin x, cos x)`.
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    if !x.is_finite() {
        return (f32::NAN, f32::NAN);
    }
    let ax = if x < 0.0 { -x } else { x };
    if ax <= FRAC_PI_4 {
        return (sin_kernel(x), cos_kernel(x));
    }
    if ax > REDUCTION_LIMIT {
        return libm::sincosf(x);
    }
    // x = k pi/2 + r, Cody-Waite with pi/2 in three parts: k < 2^12, so k * P1 and k * P2 are
    // exact, and x - k * P1 is exact (Sterbenz).
    const P1: f32 = 1.570_312_5;
    const P2: f32 = 4.837_513e-4;
    const P3: f32 = 7.549_79e-8;
    let k = round(x * core::f32::consts::FRAC_2_PI);
    let r = ((x - k * P1) - k * P2) - k * P3;
    let (s, c) = (sin_kernel(r), cos_kernel(r));
    match (k as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `sin x`.
#[inline]
pub fn sin(x: f32) -> f32 {
    sin_cos(x).0
}

/// `cos x`.
#[inline]
pub fn cos(x: f32) -> f32 {
    sin_cos(x).1
}

#[inline]
fn sin_kernel(r: f32) -> f32 {
    let z = r * r;
    ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 1.666_665_5e-1) * z * r + r
}

#[inline]
fn cos_kernel(r: f32) -> f32 {
    let z = r * r;
    ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0
}

/// `atan x` for finite or infinite `x`.
#[inline]
fn atan(x: f32) -> f32 {
    let (sign, a) = if x < 0.0 { (-1.0, -x) } else { (1.0, x) };
    let (base, t) = if a > 2.414_213_6 {
        (FRAC_PI_2, -1.0 / a)
    } else if a > 0.414_213_57 {
        (FRAC_PI_4, (a - 1.0) / (a + 1.0))
    } else {
        (0.0, a)
    };
    let z = t * t;
    let y =
        base + (((8.053_744_5e-2 * z - 1.387_768_6e-1) * z + 1.997_771_1e-1) * z - 3.333_295e-1) * z * t + t;
    sign * y
}

/// `atan2(y, x)` in [-pi, pi], with libm's signs at zeros and infinities.
#[inline]
pub fn atan2(y: f32, x: f32) -> f32 {
    if x.is_nan() || y.is_nan() {
        return f32::NAN;
    }
    let y_neg = y.is_sign_negative();
    if y == 0.0 {
        // atan2(+-0, x >= +0) = +-0; atan2(+-0, x <= -0) = +-pi.
        let v = if x.is_sign_negative() { PI } else { 0.0 };
        return if y_neg { -v } else { v };
    }
    if x == 0.0 {
        return if y_neg { -FRAC_PI_2 } else { FRAC_PI_2 };
    }
    if x.is_infinite() || y.is_infinite() {
        return libm::atan2f(y, x);
    }
    let t = atan(y / x);
    if x > 0.0 {
        t
    } else if y_neg {
        t - PI
    } else {
        t + PI
    }
}

/// `asin x` in [-pi/2, pi/2]; NaN outside [-1, 1].
#[inline]
pub fn asin(x: f32) -> f32 {
    let (sign, a) = if x < 0.0 { (-1.0, -x) } else { (1.0, x) };
    if !(a <= 1.0) {
        return f32::NAN;
    }
    let (t, z, far) = if a > 0.5 {
        let z = 0.5 * (1.0 - a);
        (sqrt(z), z, true)
    } else {
        (a, a * a, false)
    };
    let p = ((((4.216_32e-2 * z + 2.418_131e-2) * z + 4.547_002_6e-2) * z + 7.495_300_3e-2) * z
        + 1.666_675_2e-1)
        * z
        * t
        + t;
    sign * if far { FRAC_PI_2 - (p + p) } else { p }
}

/// `sqrt x` (NaN for x < 0, -0 for -0).
#[inline]
pub fn sqrt(x: f32) -> f32 {
    if !(x > 0.0) || x.is_infinite() {
        // 0, -0, +inf stay; negatives and NaN give NaN.
        return if x == 0.0 || x == f32::INFINITY { x } else { f32::NAN };
    }
    if x < f32::MIN_POSITIVE {
        // Subnormal: scale by 2^24 so that the guess below is good, and back by 2^12.
        return sqrt(x * 16_777_216.0) * (1.0 / 4096.0);
    }
    // 1/sqrt(x) from the exponent trick, three Newton steps, then one on sqrt itself.
    let mut r = f32::from_bits(0x5f37_5a86_u32.wrapping_sub(x.to_bits() >> 1));
    let half = 0.5 * x;
    for _ in 0..3 {
        r *= 1.5 - half * r * r;
    }
    let y = x * r;
    y + 0.5 * r * (x - y * y)
}

/// `sqrt(x^2 + y^2)` without undue overflow or underflow.
#[inline]
pub fn hypot(x: f32, y: f32) -> f32 {
    let (a, b) = (if x < 0.0 { -x } else { x }, if y < 0.0 { -y } else { y });
    if a.is_infinite() || b.is_infinite() {
        return f32::INFINITY;
    }
    if a.is_nan() || b.is_nan() {
        return f32::NAN;
    }
    let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
    if lo == 0.0 {
        return hi;
    }
    // Scale by a power of two (exact) where the squares would overflow or underflow.
    let scale = if hi > 1e18 {
        8.470_329_5e-22 // 2^-70
    } else if hi < 1e-18 {
        1.180_591_6e21 // 2^70
    } else {
        1.0
    };
    let (h, l) = (hi * scale, lo * scale);
    sqrt(h * h + l * l) / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error of `got` against the `f64` reference `want`, in units in the last place of
    /// `want` rounded to `f32`.
    pub(crate) fn ulps(got: f32, want: f64) -> f64 {
        let w = want as f32;
        let ulp = (f32::from_bits(w.abs().to_bits() + 1) - w.abs()) as f64;
        ((got as f64) - want).abs() / ulp
    }

    fn sweep(lo: f32, hi: f32, n: usize, mut check: impl FnMut(f32)) {
        for i in 0..=n {
            check(lo + (hi - lo) * (i as f32 / n as f32));
        }
    }

    #[test]
    fn sin_cos_within_1_5_ulp_on_a_turn_and_8e8_absolute_to_6000_rad() {
        let mut worst = 0.0f64;
        sweep(-PI, PI, 400_000, |x| {
            let (s, c) = sin_cos(x);
            worst = worst.max(ulps(s, (x as f64).sin())).max(ulps(c, (x as f64).cos()));
        });
        assert!(worst <= 1.5, "{worst} ulp");
        let mut abs = 0.0f64;
        sweep(-REDUCTION_LIMIT, REDUCTION_LIMIT, 400_000, |x| {
            let (s, c) = sin_cos(x);
            abs = abs.max((s as f64 - (x as f64).sin()).abs()).max((c as f64 - (x as f64).cos()).abs());
        });
        assert!(abs <= 7.9e-8, "{abs}");
        assert_eq!(sin_cos(1e6), libm::sincosf(1e6));
        assert!(sin_cos(f32::NAN).0.is_nan() && sin_cos(f32::INFINITY).1.is_nan());
    }

    #[test]
    fn atan2_within_3_4_ulp_with_libm_signs() {
        let mut worst = 0.0f64;
        for i in 0..720 {
            let a = i as f64 * core::f64::consts::PI / 360.0;
            for r in [1e-20, 1e-3, 0.7, 1.0, 3.0, 1e4, 1e25] {
                let (y, x) = ((r * a.sin()) as f32, (r * a.cos()) as f32);
                if x != 0.0 || y != 0.0 {
                    worst = worst.max(ulps(atan2(y, x), (y as f64).atan2(x as f64)));
                }
            }
        }
        assert!(worst <= 3.4, "{worst} ulp");
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (0.0, 0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, -0.0),
        ] {
            assert_eq!(atan2(y, x).to_bits(), libm::atan2f(y, x).to_bits(), "atan2({y}, {x})");
        }
        assert!(atan2(f32::NAN, 1.0).is_nan());
    }

    #[test]
    fn asin_within_2_7_ulp() {
        let mut worst = 0.0f64;
        sweep(-1.0, 1.0, 400_000, |x| worst = worst.max(ulps(asin(x), (x as f64).asin())));
        assert!(worst <= 2.7, "{worst} ulp");
        assert!(asin(1.000_001).is_nan() && asin(f32::NAN).is_nan());
    }

    #[test]
    fn sqrt_and_hypot_within_0_8_and_2_ulp() {
        let (mut s, mut h) = (0.0f64, 0.0f64);
        let mut x = 1e-40f32;
        while x < 1e38 {
            s = s.max(ulps(sqrt(x), (x as f64).sqrt()));
            for y in [0.0f32, 1e-30, 0.3, 1.0, 7e5, 3e30] {
                h = h.max(ulps(hypot(x, y), (x as f64).hypot(y as f64)));
            }
            x *= 1.000_37;
        }
        assert!(s <= 0.8, "sqrt {s} ulp");
        assert!(h <= 2.0, "hypot {h} ulp");
        assert_eq!(
            (sqrt(0.0), sqrt(-0.0).to_bits(), sqrt(f32::INFINITY)),
            (0.0, (-0.0f32).to_bits(), f32::INFINITY)
        );
        assert!(
            sqrt(-1.0).is_nan()
                && hypot(f32::NAN, 1.0).is_nan()
                && hypot(f32::INFINITY, f32::NAN).is_infinite()
        );
    }
}
