//! `sin` and `cos` of one joint angle together, inlined, for the f64 kernels.
//!
//! The libm `sincos` call costs about 114 instructions (six of them were 15% of an f64
//! RNEA); joint angles are small, so a Cody-Waite reduction by `pi/2` and the minimax
//! polynomials of FreeBSD's `__kernel_sin` / `__kernel_cos` (|error| < 1 ulp on
//! `[-pi/4, pi/4]`) give the same values to about an ulp in about 45 instructions.
//! Angles beyond `REDUCE_MAX` (and NaN) go to the standard library.

// The constants are written as published (21 significant digits); the parse rounds them to
// the intended doubles.
#![allow(clippy::excessive_precision)]

use super::pair::Pair;

/// Largest `|x|` reduced here: `k = round(x 2/pi) < 2^17`, so `k * PIO2_1` (33-bit constant)
/// and `k * PIO2_2` are exact and the reduction loses nothing but the last rounding.
const REDUCE_MAX: f64 = 1.0e5;
/// `pi/2` in three parts: the first 33 bits, the next 33 bits, the rest.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e+00;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)`.
// `!(|x| <= max)` on purpose: one comparison that is also true for NaN.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // NaN and large angles: the standard library (one comparison: false for NaN).
    if !(x.abs() <= REDUCE_MAX) {
        return x.sin_cos();
    }
    // Round to nearest by adding and removing 1.5 * 2^52 (`f64::round` is a libm call on
    // the baseline x86-64 target, which lacks `roundsd`). The shifted sum lies in
    // [2^52, 2^53), where the ulp is 1, so its mantissa field is `2^51 + k` and its low bits
    // are `k mod 4` (2^51 is a multiple of 4): the quadrant without a saturating
    // float-to-integer conversion.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let shifted = x * core::f64::consts::FRAC_2_PI + SHIFT;
    let quadrant = shifted.to_bits() & 3;
    let k = shifted - SHIFT;
    let r = (x - k * PIO2_1) - k * PIO2_2 - k * PIO2_2T;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    turn(s, c, quadrant)
}

/// `(sin x, cos x)` from `(s, c) = (sin r, cos r)`, `x = k pi/2 + r`, `quadrant = k mod 4`:
/// `(s, c)`, `(c, -s)`, `(-s, -c)`, `(-c, s)`, by bit masks rather than a jump on the quadrant
/// (joint angles spread over a few quadrants: a jump table was often mispredicted).
#[inline(always)]
fn turn(s: f64, c: f64, quadrant: u64) -> (f64, f64) {
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (s, c) = (s.to_bits(), c.to_bits());
    let (sin, cos) = ((s & !swap) | (c & swap), (c & !swap) | (s & swap));
    let sin_sign = ((quadrant >> 1) & 1) << 63;
    let cos_sign = ((quadrant ^ (quadrant >> 1)) & 1) << 63;
    (
        f64::from_bits(sin ^ sin_sign),
        f64::from_bits(cos ^ cos_sign),
    )
}

/// [`sin_cos`] of two angles at once, the reduction and both polynomials on the two lanes of
/// a [`Pair`] (packed SSE2), lane by lane the same operations in the same order, so the
/// same values. Either angle outside the reduced range (or NaN): both by [`sin_cos`].
#[allow(clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
pub(crate) fn sin_cos2(x: [f64; 2]) -> [(f64, f64); 2] {
    if !(x[0].abs() <= REDUCE_MAX && x[1].abs() <= REDUCE_MAX) {
        return [sin_cos(x[0]), sin_cos(x[1])];
    }
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let sp = Pair::splat;
    let xv = Pair(x);
    let shifted = xv * sp(core::f64::consts::FRAC_2_PI) + sp(SHIFT);
    let k = shifted - sp(SHIFT);
    let r = (xv - k * sp(PIO2_1)) - k * sp(PIO2_2) - k * sp(PIO2_2T);
    let z = r * r;
    let ps = sp(S1) + z * (sp(S2) + z * (sp(S3) + z * (sp(S4) + z * (sp(S5) + z * sp(S6)))));
    let sv = r + r * z * ps;
    let pc = sp(C1) + z * (sp(C2) + z * (sp(C3) + z * (sp(C4) + z * (sp(C5) + z * sp(C6)))));
    let cv = (sp(1.0) - sp(0.5) * z) + z * z * pc;
    let lane = |k: usize| turn(sv.0[k], cv.0[k], shifted.0[k].to_bits() & 3);
    [lane(0), lane(1)]
}

/// `cs[j] = [cos, sin]` of `angle(j)` for every `j`, two angles at a time by [`sin_cos2`]
/// (independent polynomial chains that overlap), the last odd one by [`sin_cos`].
#[inline(always)]
pub(crate) fn cos_sin_all(cs: &mut [[f64; 2]], angle: impl Fn(usize) -> f64) {
    let n = cs.len();
    let mut j = 0;
    while j + 1 < n {
        let [(s0, c0), (s1, c1)] = sin_cos2([angle(j), angle(j + 1)]);
        cs[j] = [c0, s0];
        cs[j + 1] = [c1, s1];
        j += 2;
    }
    if j < n {
        let (s, c) = sin_cos(angle(j));
        cs[j] = [c, s];
    }
}

#[cfg(test)]
mod tests {
    use super::{sin_cos, turn};

    /// The masks give the quarter turns' table bit for bit, signed zeros and NaN included.
    #[test]
    fn turn_is_the_quarter_turn_table() {
        for (s, c) in [(0.3, -0.7), (-0.0, 1.0), (0.0, -0.0), (f64::NAN, 2.0)] {
            let table = [(s, c), (c, -s), (-s, -c), (-c, s)];
            for (quadrant, (ts, tc)) in table.into_iter().enumerate() {
                let (a, b) = turn(s, c, quadrant as u64);
                assert_eq!((a.to_bits(), b.to_bits()), (ts.to_bits(), tc.to_bits()));
            }
        }
    }

    /// Within two ulps of 1 of the standard library on a grid and near multiples of pi/2.
    #[test]
    fn matches_the_standard_library() {
        let mut worst = 0.0f64;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        };
        for i in -200_000..=200_000 {
            check(i as f64 * 2.5e-4);
        }
        for k in -2000..=2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_2;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                check(x + d);
            }
        }
        for i in 0..10_000 {
            check(-1.0e5 + i as f64 * 20.000_13);
        }
        println!("worst |difference| {worst:e}");
        assert!(worst <= 2.0 * f64::EPSILON, "worst {worst:e}");
        for i in -20_000..=20_000 {
            let x = [i as f64 * 2.5e-3, 1.0 - i as f64 * 1.7e-3];
            let [a, b] = super::sin_cos2(x);
            assert_eq!([a, b], [sin_cos(x[0]), sin_cos(x[1])]);
        }
        assert!(super::sin_cos2([0.5, f64::NAN])[1].0.is_nan());
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert_eq!(sin_cos(1e300), 1e300f64.sin_cos());
    }
}
