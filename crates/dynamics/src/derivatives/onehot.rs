//! [`OneHot`]: a first-order dual number whose derivative part has at most one nonzero entry,
//! `x = re + d e_k`. Seeded inputs are such numbers (`q_i = q_i + 1 e_k`), and so is any
//! elementary function of one of them (`cos q_i = cos q_i - sin q_i e_k`, chain rule). Their
//! product with a dense `Dual<f64, W>` is the ordinary product rule with the known zeros left
//! out: `(c + c' e_k)(x + x') = c x + (c x' + x c' e_k)`, i.e. `W + 2` multiplications instead of
//! the `2 W + 1` of a dense dual product. Derivatives stay exactly those of dual arithmetic.
//!
//! The direction `k` is a run-time value: `d e_k` is added through a lane mask (all bits set on
//! lane `k`, none elsewhere), so the lanes are never indexed and the code does not depend on
//! `k`. The chain pass then runs one build of its body code for every joint; with `k` a
//! compile-time constant it needed one per joint, and the larger code ran slower (measured in
//! BENCHMARKS.md).

use dual::Dual;

/// `re + d e_k`; `k >= W` (e.g. [`OneHot::NONE`]) means the derivative direction is not in the
/// current chunk, so the number acts as the constant `re`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct OneHot {
    pub(crate) re: f64,
    pub(crate) d: f64,
    pub(crate) k: usize,
}

impl OneHot {
    /// Index meaning "no direction in this chunk".
    pub(crate) const NONE: usize = usize::MAX;

    /// The input `x` seeded along direction `k`: `x + 1 e_k`.
    #[inline(always)]
    pub(crate) fn variable(x: f64, k: usize) -> Self {
        OneHot { re: x, d: 1.0, k }
    }

    /// `(sin x, cos x)` of `x + 1 e_k` by the chain rule, from `sin_cos = (sin x, cos x)`:
    /// `sin x + cos(x) e_k`, `cos x - sin(x) e_k`.
    #[inline(always)]
    pub(crate) fn sin_cos_of_variable((s, c): (f64, f64), k: usize) -> (Self, Self) {
        (OneHot { re: s, d: c, k }, OneHot { re: c, d: -s, k })
    }

    /// The product rule `self * x = re x + (re x' + x d e_k)`.
    #[inline(always)]
    pub(crate) fn mul<const W: usize>(self, x: Dual<f64, W>) -> Dual<f64, W> {
        let t = (x.re * self.d).to_bits();
        let mut eps = x.eps;
        for (e, m) in eps.iter_mut().zip(lanes::<W>(self.k)) {
            *e = *e * self.re + f64::from_bits(t & m);
        }
        Dual::new(self.re * x.re, eps)
    }

    /// `x + self` (the sum rule: `e_k` gains `d`).
    #[inline(always)]
    pub(crate) fn add_to<const W: usize>(self, mut x: Dual<f64, W>) -> Dual<f64, W> {
        x.re += self.re;
        let t = self.d.to_bits();
        for (e, m) in x.eps.iter_mut().zip(lanes::<W>(self.k)) {
            *e += f64::from_bits(t & m);
        }
        x
    }

    /// The plane rotation `(c x + s y, c y - s x)` for `c = self` and `s` functions of the same
    /// input (`Rz^T` on the `x, y` components; `Rz` with `-s`): the product rule of each
    /// component's two terms, with their one-hot parts summed before the lane mask, so a lane
    /// costs two products, two sums and one mask instead of two of each and a third sum.
    #[inline(always)]
    pub(crate) fn rotate<const W: usize>(
        self,
        s: OneHot,
        x: &Dual<f64, W>,
        y: &Dual<f64, W>,
    ) -> (Dual<f64, W>, Dual<f64, W>) {
        let c = self;
        debug_assert_eq!(c.k, s.k, "cos and sin of one input");
        let t0 = (x.re * c.d + y.re * s.d).to_bits();
        let t1 = (y.re * c.d - x.re * s.d).to_bits();
        let (mut e0, mut e1) = ([0.0; W], [0.0; W]);
        let lanes = lanes::<W>(c.k);
        for l in 0..W {
            e0[l] = (c.re * x.eps[l] + s.re * y.eps[l]) + f64::from_bits(t0 & lanes[l]);
            e1[l] = (c.re * y.eps[l] - s.re * x.eps[l]) + f64::from_bits(t1 & lanes[l]);
        }
        (
            Dual::new(c.re * x.re + s.re * y.re, e0),
            Dual::new(c.re * y.re - s.re * x.re, e1),
        )
    }

    /// `-self`.
    #[inline(always)]
    pub(crate) fn neg(self) -> Self {
        OneHot {
            re: -self.re,
            d: -self.d,
            k: self.k,
        }
    }

    /// As a dense dual of width `W`.
    #[inline(always)]
    pub(crate) fn to_dual<const W: usize>(self) -> Dual<f64, W> {
        self.add_to(Dual::constant(0.0))
    }
}

/// The widest `W` the lane masks cover.
const MAX_LANES: usize = 16;

/// Row `k < MAX_LANES`: all bits on lane `k`; the last row: no lane.
static LANE_MASK: [[u64; MAX_LANES]; MAX_LANES + 1] = {
    let mut m = [[0; MAX_LANES]; MAX_LANES + 1];
    let mut k = 0;
    while k < MAX_LANES {
        m[k][k] = u64::MAX;
        k += 1;
    }
    m
};

/// The mask of direction `k` at width `W` (no lane if `k >= W`).
#[inline(always)]
fn lanes<const W: usize>(k: usize) -> &'static [u64; W] {
    const { assert!(W <= MAX_LANES) };
    LANE_MASK[k.min(MAX_LANES)]
        .first_chunk::<W>()
        .expect("W <= MAX_LANES")
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Float;

    /// The sparse product equals the dense dual product of the same numbers.
    #[test]
    fn product_matches_dense_dual() {
        let x = Dual::<f64, 4>::new(0.7, [1.0, -2.0, 0.5, 3.0]);
        let (s, c) = OneHot::sin_cos_of_variable(0.3f64.sin_cos(), 2);
        // The chain rule of the dense dual.
        let (ds, dc) = Dual::<f64, 4>::variable(0.3, 2).sin_cos();
        assert_eq!((s.to_dual(), c.to_dual()), (ds, dc));
        for h in [s, c] {
            let dense: Dual<f64, 4> = h.to_dual();
            assert_eq!(h.mul(x), dense * x);
            assert_eq!(h.add_to(x), dense + x);
        }
        for k in [4, 9, OneHot::NONE] {
            let outside = OneHot { k, ..s };
            assert_eq!(outside.mul(x), x * s.re);
            assert_eq!(outside.add_to(x), x + s.re);
        }
        // An infinite derivative stays on its lane.
        let inf = OneHot {
            d: f64::INFINITY,
            ..s
        };
        let y = inf.add_to(x);
        assert_eq!(y.eps, [1.0, -2.0, f64::INFINITY, 3.0]);
        // The rotation equals its dense products to rounding (lane k sums in another order).
        let y = Dual::<f64, 4>::new(-0.4, [0.5, 2.0, -1.5, 0.25]);
        let (r0, r1) = c.rotate(s, &x, &y);
        let (cd, sd): (Dual<f64, 4>, Dual<f64, 4>) = (c.to_dual(), s.to_dual());
        for (got, want) in [(r0, cd * x + sd * y), (r1, cd * y - sd * x)] {
            assert!((got.re - want.re).abs() < 1e-15);
            for (g, w) in got.eps.iter().zip(want.eps) {
                assert!((g - w).abs() < 1e-15);
            }
        }
        let dense_sin = Dual::<f64, 4>::variable(0.3, 2).sin();
        assert_eq!(s.to_dual::<4>(), dense_sin);
    }
}
