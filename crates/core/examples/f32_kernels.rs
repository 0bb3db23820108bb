//! Every `f32` of each kernel's range against an `f64` reference: the maximum error in ulps (and,
//! for headings that wind up, in absolute terms) of the single-precision kernels that `f32` uses.
//! `cargo run --release -p waylay-core --example f32_kernels` (a few minutes on two cores);
//! `-- STRIDE` tests every STRIDE-th float instead.

use rayon::prelude::*;
use waylay_core::Real;

fn ulps(got: f32, want: f64) -> f64 {
    let w = want as f32;
    let ulp = (f32::from_bits(w.abs().to_bits() + 1) - w.abs()) as f64;
    ((got as f64) - want).abs() / ulp
}

/// The worst of `f` over every `stride`-th f32 in `[lo, hi]` (both ends finite, same sign or not).
fn worst(lo: f32, hi: f32, stride: u32, f: impl Fn(f32) -> f64 + Sync) -> f64 {
    // Walk the bit patterns: the negatives from -0 down to lo, the positives from +0 up to hi.
    let neg = if lo < 0.0 { Some((0x8000_0000u32, lo.to_bits())) } else { None };
    let pos = if hi >= 0.0 { Some((lo.max(0.0).to_bits(), hi.to_bits())) } else { None };
    [neg, pos]
        .into_iter()
        .flatten()
        .map(|(a, b)| {
            let n = (b - a) / stride;
            (0..=n).into_par_iter().map(|i| f(f32::from_bits(a + i * stride))).reduce(|| 0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

fn main() {
    let stride: u32 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let pi = std::f32::consts::PI;
    let sc = worst(-pi, pi, stride, |x| {
        let (s, c) = Real::sin_cos(x);
        ulps(s, (x as f64).sin()).max(ulps(c, (x as f64).cos()))
    });
    println!("sin_cos, |x| <= pi: {sc:.3} ulp");
    let abs = worst(-6000.0, 6000.0, stride, |x| {
        let (s, c) = Real::sin_cos(x);
        (s as f64 - (x as f64).sin()).abs().max((c as f64 - (x as f64).cos()).abs())
    });
    println!("sin_cos, |x| <= 6000: {abs:.3e} absolute");
    let at = worst(0.0, f32::MAX, stride, |r| {
        ulps(Real::atan2(r, 1.0f32), (r as f64).atan2(1.0))
            .max(ulps(Real::atan2(1.0f32, -r), 1.0f64.atan2(-(r as f64))))
    });
    println!("atan2(r, 1) and atan2(1, -r), every finite r >= 0: {at:.3} ulp");
    let asin = worst(-1.0, 1.0, stride, |x| ulps(Real::asin(x), (x as f64).asin()));
    println!("asin, [-1, 1]: {asin:.3} ulp");
    let sq =
        worst(0.0, f32::MAX, stride, |x| if x == 0.0 { 0.0 } else { ulps(Real::sqrt(x), (x as f64).sqrt()) });
    println!("sqrt, every finite x >= 0: {sq:.3} ulp");
    let hy = worst(0.0, f32::MAX, stride, |x| ulps(Real::hypot(x, 1.0f32), (x as f64).hypot(1.0)));
    println!("hypot(x, 1), every finite x >= 0: {hy:.3} ulp");
}
