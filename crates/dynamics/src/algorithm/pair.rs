//! [`Pair`]: two `f64` lanes operated on together, for kernels that run the same arithmetic on
//! two independent columns (the CRBA walk of [`crba_chain`](super::crba_chain)). Written on a
//! plain `[f64; 2]` so the code stays portable; on x86-64 (SSE2 is baseline) the optimizer
//! turns every lane-wise operation into one packed instruction.

use core::ops::{Add, Mul, Sub};

/// Two lanes (16-byte aligned, so a stored pair is reloaded by one aligned load).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(16))]
pub(crate) struct Pair(pub(crate) [f64; 2]);

impl Pair {
    /// Both lanes `x`.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        Pair([x, x])
    }
}

impl Add for Pair {
    type Output = Pair;
    #[inline(always)]
    fn add(self, b: Pair) -> Pair {
        Pair([self.0[0] + b.0[0], self.0[1] + b.0[1]])
    }
}

impl Sub for Pair {
    type Output = Pair;
    #[inline(always)]
    fn sub(self, b: Pair) -> Pair {
        Pair([self.0[0] - b.0[0], self.0[1] - b.0[1]])
    }
}

impl Mul for Pair {
    type Output = Pair;
    #[inline(always)]
    fn mul(self, b: Pair) -> Pair {
        Pair([self.0[0] * b.0[0], self.0[1] * b.0[1]])
    }
}
