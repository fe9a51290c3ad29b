//! [`OneHot`]: a first-order dual number whose derivative part has at most one nonzero entry,
//! `x = re + d e_k`. Seeded inputs are such numbers (`q_i = q_i + 1 e_k`), and so is any
//! elementary function of one of them (`cos q_i = cos q_i - sin q_i e_k`, chain rule). Their
//! product with a dense `Dual<f64, W>` is the ordinary product rule with the known zeros left
//! out: `(c + c' e_k)(x + x') = c x + (c x' + x c' e_k)`, i.e. `W + 2` multiplications instead of
//! the `2 W + 1` of a dense dual product. Derivatives stay exactly those of dual arithmetic.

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

    /// `(sin x, cos x)` by the chain rule: `sin x + cos(x) x' e_k`, `cos x - sin(x) x' e_k`.
    #[inline(always)]
    pub(crate) fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re.sin_cos();
        (
            OneHot {
                re: s,
                d: c * self.d,
                k: self.k,
            },
            OneHot {
                re: c,
                d: -s * self.d,
                k: self.k,
            },
        )
    }

    /// The product rule `self * x = re x + (re x' + x d e_k)`.
    #[inline(always)]
    pub(crate) fn mul<const W: usize>(self, x: Dual<f64, W>) -> Dual<f64, W> {
        let mut eps = x.eps;
        for e in eps.iter_mut() {
            *e *= self.re;
        }
        if let Some(e) = eps.get_mut(self.k) {
            *e += x.re * self.d;
        }
        Dual::new(self.re * x.re, eps)
    }

    /// `x + self` (the sum rule: `e_k` gains `d`).
    #[inline(always)]
    pub(crate) fn add_to<const W: usize>(self, mut x: Dual<f64, W>) -> Dual<f64, W> {
        x.re += self.re;
        if let Some(e) = x.eps.get_mut(self.k) {
            *e += self.d;
        }
        x
    }

    /// As a dense dual of width `W`.
    #[inline(always)]
    pub(crate) fn to_dual<const W: usize>(self) -> Dual<f64, W> {
        self.add_to(Dual::constant(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::Float;

    /// The sparse product equals the dense dual product of the same numbers.
    #[test]
    fn product_matches_dense_dual() {
        let x = Dual::<f64, 4>::new(0.7, [1.0, -2.0, 0.5, 3.0]);
        let (s, c) = OneHot::variable(0.3, 2).sin_cos();
        for h in [s, c] {
            let dense: Dual<f64, 4> = h.to_dual();
            assert_eq!(h.mul(x), dense * x);
            assert_eq!(h.add_to(x), dense + x);
        }
        let outside = OneHot { k: 9, ..s };
        assert_eq!(outside.mul(x), x * s.re);
        let dense_sin = Dual::<f64, 4>::variable(0.3, 2).sin();
        assert_eq!(s.to_dual::<4>(), dense_sin);
    }
}
