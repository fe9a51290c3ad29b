//! [`Quad`]: four `f64` lanes operated on together, for kernels that run the same arithmetic on
//! four independent states (the batch inverse dynamics of [`rnea_points`](super::rnea_points)).
//! A plain `[f64; 4]`, as [`Pair`](super::pair::Pair) is for two: the optimizer turns every
//! lane-wise operation into one packed AVX instruction in the dispatched build (two SSE2 ones in
//! the baseline build), each lane the same operation, so the same value, as the scalar code.

use core::ops::{Add, Mul, Sub};

/// Four lanes (32-byte aligned: one aligned AVX load or store).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(32))]
pub(crate) struct Quad(pub(crate) [f64; 4]);

impl Quad {
    /// Every lane `x`.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        Quad([x; 4])
    }
}

/// A lane-wise binary operator.
macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Quad {
            type Output = Quad;
            #[inline(always)]
            fn $f(self, b: Quad) -> Quad {
                let (a, b) = (self.0, b.0);
                Quad([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}

lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);

#[cfg(test)]
mod tests {
    use super::Quad;

    #[test]
    fn operations_are_lane_by_lane() {
        let a = Quad([1.0, -2.0, 0.5, 3.0]);
        let b = Quad([4.0, 0.25, -1.0, 2.0]);
        assert_eq!(a + b, Quad([5.0, -1.75, -0.5, 5.0]));
        assert_eq!(a - b, Quad([-3.0, -2.25, 1.5, 1.0]));
        assert_eq!(a * b, Quad([4.0, -0.5, -0.5, 6.0]));
        assert_eq!(Quad::splat(2.0), Quad([2.0; 4]));
    }
}
