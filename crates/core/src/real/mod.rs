//! The scalar type of every computation in core: `f32` or `f64`.
//!
//! Every transcendental function is the same code on every target, with `std` as well as without
//! it, so that the host, the browser (wasm32) and a Cortex-M4F compute the same bits for the same
//! inputs (IEEE basic operations are exact on all three): for `f64` the [`libm`] crate; for `f32`
//! the kernels of `f32_kernels` (sine, cosine, arc tangent, arc sine, square root, hypot), which
//! compute in `f32` so that a single-precision FPU runs them in hardware, and libm for the rest.

mod f32_kernels;

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point scalar (`f32` or `f64`) with the operations the control laws need.
///
/// Constants are written with [`Real::lit`], which rounds an `f64` literal to the type once.
///
/// ```
/// use waylay_core::Real;
/// fn half_turn<T: Real>() -> T { T::PI }
/// assert_eq!(half_turn::<f32>(), core::f32::consts::PI);
/// assert_eq!(f64::lit(0.5).sin(), libm::sin(0.5));
/// ```
pub trait Real:
    Copy
    + Debug
    + Display
    + Default
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// pi (rad).
    const PI: Self;
    /// 2 pi (rad).
    const TAU: Self;
    /// pi/2 (rad).
    const FRAC_PI_2: Self;
    /// Machine epsilon.
    const EPSILON: Self;
    /// The largest finite value.
    const MAX: Self;
    /// Positive infinity.
    const INFINITY: Self;

    /// Rounds an `f64` to this type (the way to write a constant).
    fn lit(x: f64) -> Self;
    /// Widens (or keeps) this value as an `f64`.
    fn to_f64(self) -> f64;
    /// Sine (libm).
    fn sin(self) -> Self;
    /// Cosine (libm).
    fn cos(self) -> Self;
    /// `(sin, cos)` with one argument reduction (libm's `sincos`): the same bits as `sin` and
    /// `cos` apart, for about half the work.
    fn sin_cos(self) -> (Self, Self);
    /// Four-quadrant arc tangent of `self / x` (libm), in [-pi, pi].
    fn atan2(self, x: Self) -> Self;
    /// Arc sine (libm), in [-pi/2, pi/2]; NaN outside [-1, 1].
    fn asin(self) -> Self;
    /// Square root (libm).
    fn sqrt(self) -> Self;
    /// Exponential (libm).
    fn exp(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `sqrt(self^2 + y^2)` without undue overflow (libm).
    fn hypot(self, y: Self) -> Self;
    /// Largest integer not greater than `self` (libm).
    fn floor(self) -> Self;
    /// IEEE remainder `self - n y` with `n` the integer nearest `self / y` (libm); exact.
    fn remainder(self, y: Self) -> Self;
    /// Whether the value is neither infinite nor NaN.
    fn is_finite(self) -> bool;

    /// The smaller of two values; a NaN operand yields the other one.
    #[inline]
    fn min(self, other: Self) -> Self {
        if other < self || self.is_nan() {
            other
        } else {
            self
        }
    }
    /// The larger of two values; a NaN operand yields the other one.
    #[inline]
    fn max(self, other: Self) -> Self {
        if other > self || self.is_nan() {
            other
        } else {
            self
        }
    }
    /// Clamps into `[lo, hi]` (expects `lo <= hi`; never panics). NaN maps to `lo`.
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        if self.is_nan() {
            lo
        } else {
            self.max(lo).min(hi)
        }
    }
    /// Whether the value is NaN.
    #[inline]
    #[allow(clippy::eq_op)]
    fn is_nan(self) -> bool {
        self != self
    }
    /// +1 for values >= 0 (and +0), -1 for negative values.
    #[inline]
    fn sign_or_one(self) -> Self {
        if self < Self::ZERO {
            -Self::ONE
        } else {
            Self::ONE
        }
    }
    /// `self^2`.
    #[inline]
    fn sq(self) -> Self {
        self * self
    }
}

macro_rules! impl_real {
    ($t:ident, $m:ident, $sin:path, $cos:path, $atan2:path, $asin:path, $sqrt:path,
     $exp:path, $fabs:path, $hypot:path, $floor:path, $rem:path, $sincos:path) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const PI: Self = core::$m::consts::PI;
            const TAU: Self = core::$m::consts::TAU;
            const FRAC_PI_2: Self = core::$m::consts::FRAC_PI_2;
            const EPSILON: Self = $t::EPSILON;
            const MAX: Self = $t::MAX;
            const INFINITY: Self = $t::INFINITY;

            #[inline]
            fn lit(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sin(self) -> Self {
                $sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                $cos(self)
            }
            #[inline]
            fn sin_cos(self) -> (Self, Self) {
                $sincos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                $atan2(self, x)
            }
            #[inline]
            fn asin(self) -> Self {
                $asin(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                $sqrt(self)
            }
            #[inline]
            fn exp(self) -> Self {
                $exp(self)
            }
            #[inline]
            fn abs(self) -> Self {
                $fabs(self)
            }
            #[inline]
            fn hypot(self, y: Self) -> Self {
                $hypot(self, y)
            }
            #[inline]
            fn floor(self) -> Self {
                $floor(self)
            }
            #[inline]
            fn remainder(self, y: Self) -> Self {
                $rem(self, y)
            }
            #[inline]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
        }
    };
}

impl_real!(
    f64,
    f64,
    libm::sin,
    libm::cos,
    libm::atan2,
    libm::asin,
    libm::sqrt,
    libm::exp,
    libm::fabs,
    libm::hypot,
    libm::floor,
    libm::remainder,
    libm::sincos
);
// f32: the trigonometric, square-root and hypot kernels computed in f32 (`f32_kernels`), so that a
// single-precision FPU runs them in hardware; the rest from libm.
impl_real!(
    f32,
    f32,
    f32_kernels::sin,
    f32_kernels::cos,
    f32_kernels::atan2,
    f32_kernels::asin,
    f32_kernels::sqrt,
    libm::expf,
    libm::fabsf,
    f32_kernels::hypot,
    libm::floorf,
    libm::remainderf,
    f32_kernels::sin_cos
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_max_ignore_nan() {
        assert_eq!(Real::min(f64::NAN, 1.0), 1.0);
        assert_eq!(Real::max(1.0, f64::NAN), 1.0);
        assert_eq!(f64::NAN.clamp_to(-1.0, 1.0), -1.0);
        assert_eq!(5.0f32.clamp_to(-1.0, 1.0), 1.0);
    }

    #[test]
    fn sin_cos_is_sin_and_cos_bit_for_bit() {
        // Dense over the angles a run meets (headings that wind up to hundreds of rad), the
        // tiny arguments where the special cases differ, and a few huge ones.
        let mut x = -700.0f64;
        while x < 700.0 {
            for v in [x, x * 1e-9, x * 1e-300] {
                let (s, c) = v.sin_cos();
                assert_eq!((s.to_bits(), c.to_bits()), (v.sin().to_bits(), v.cos().to_bits()), "f64 {v:e}");
                let f = v as f32;
                let (s, c) = f.sin_cos();
                assert_eq!((s.to_bits(), c.to_bits()), (f.sin().to_bits(), f.cos().to_bits()), "f32 {f:e}");
            }
            x += 0.000_731;
        }
        for v in [1e10, -3e15, 1e300, f64::MIN_POSITIVE, 2.0f64.powi(-27), 2.0f64.powi(-26), 3e38] {
            assert_eq!(v.sin_cos(), (v.sin(), v.cos()), "{v:e}");
            let f = v as f32;
            if f.is_finite() {
                assert_eq!(f.sin_cos(), (f.sin(), f.cos()), "{f:e}");
            }
        }
        let (s, c) = f32::INFINITY.sin_cos();
        assert!(s.is_nan() && c.is_nan());
    }

    #[test]
    fn functions_are_libm() {
        assert_eq!(Real::atan2(1.0f32, -1.0), libm::atan2f(1.0, -1.0));
        assert_eq!(Real::exp(-0.3f64), libm::exp(-0.3));
    }
}
