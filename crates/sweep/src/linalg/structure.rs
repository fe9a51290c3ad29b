//! Exact structure of the manipulator's stage matrices, detected per load (bit tests, no
//! tolerance), so that products can skip what is known to be zero or a copy.
//!
//! With the state `x = (q, q̇)` of an arm with `m` joints (`n = 2m`), eq. (12)-(13) give
//! `F = [[0, I], [X, Y]]` and `G = [[0], [A⁻¹]]`. Then
//! * `F B = [[B₂], [X B₁ + Y B₂]]` (`B₁`, `B₂` the top and bottom `m` rows of `B`): the top half
//!   is a copy, only the bottom `m` rows need a product (half the multiply-adds);
//! * `D = G H_ττ⁻¹ Gᵀ = [[0, 0], [0, A⁻¹ H_ττ⁻¹ A⁻ᵀ]]`: with `Y = H_ττ⁻¹ Gᵀ`, whose first `m`
//!   columns are zero, only the lower-right block of `G Y` is nonzero (a quarter of the product,
//!   half of the solve).
//!
//! The other fast paths compute every nonzero entry with the same operations in the same order as the
//! general product, so the results are the same bits (up to the sign of zeros); the defaults
//! here are the general operations, used by every backend without a fast path.

use super::LinAlg;

/// `a` (n×n, `n = 2m`) has top rows `[0 | I]` exactly.
pub(crate) fn is_shift_top<B: LinAlg>(a: &B::Mat) -> bool {
    let (r, c) = B::shape(a);
    if r != c || r % 2 != 0 || r == 0 {
        return false;
    }
    let m = r / 2;
    (0..c).all(|j| {
        B::col(a, j)[..m]
            .iter()
            .enumerate()
            .all(|(i, &v)| v == if j == m + i { 1.0 } else { 0.0 })
    })
}

/// `g` (n×m, `n = 2m`) has its top `m` rows exactly zero.
pub(crate) fn is_zero_top<B: LinAlg>(g: &B::Mat) -> bool {
    let (r, c) = B::shape(g);
    if r != 2 * c || c == 0 {
        return false;
    }
    (0..c).all(|j| B::col(g, j)[..c].iter().all(|&v| v == 0.0))
}

/// Default of [`LinAlg::mul_shift_top`]: the general product.
pub(crate) fn mul_shift_top_general<B: LinAlg + ?Sized>(c: &mut B::Mat, a: &B::Mat, b: &B::Mat) {
    B::mul(c, false, 1.0, a, false, b);
}

/// Default of [`LinAlg::gram_zero_top`]: the general solve and product.
pub(crate) fn gram_zero_top_general<B: LinAlg + ?Sized>(
    d: &mut B::Mat,
    l: &B::Mat,
    l_diag: bool,
    g: &B::Mat,
    y: &mut B::Mat,
) {
    super::ops::solve_factor::<B>(l, l_diag, y);
    B::mul(d, false, 1.0, g, false, y);
    B::symmetrize(d);
}
