//! Dual widths and seeding of chunks of input variables.

use dual::Dual;

/// Width of the first-order dual: `2 n = 12` for a 6-joint arm, one pass over `(q, qd)`.
pub const FIRST_WIDTH: usize = 12;
/// Width of each level of the second-order (hyper-dual) number.
pub const HYPER_WIDTH: usize = 6;

/// First-order dual scalar.
pub type Tangent = Dual<f64, FIRST_WIDTH>;
/// Second-order (nested) dual scalar: `x.eps[b].eps[a] = d2 f / dz_a dz_b`.
pub type Hyper = Dual<Dual<f64, HYPER_WIDTH>, HYPER_WIDTH>;

/// `x` as variable `idx` of the chunk starting at `start` (a constant outside the chunk).
#[inline]
pub(crate) fn seed1<const W: usize>(x: f64, idx: usize, start: usize) -> Dual<f64, W> {
    if idx >= start && idx < start + W {
        Dual::variable(x, idx - start)
    } else {
        Dual::constant(x)
    }
}

/// `x` as variable `idx` in the inner chunk starting at `a` and the outer chunk starting at `b`.
#[inline]
pub(crate) fn seed2<const W: usize>(
    x: f64,
    idx: usize,
    a: usize,
    b: usize,
) -> Dual<Dual<f64, W>, W> {
    let mut d = Dual::constant(seed1::<W>(x, idx, a));
    if idx >= b && idx < b + W {
        d.eps[idx - b] = Dual::constant(1.0);
    }
    d
}

/// Chunk starts `0, w, 2w, ...` covering `0..len`.
#[inline]
pub(crate) fn chunks(len: usize, w: usize) -> impl Iterator<Item = usize> {
    (0..len).step_by(w)
}
