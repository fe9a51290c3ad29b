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
    // Branch-free, as an OR of bit patterns (this runs on every stage load, and the answer is
    // nearly always yes): `v - e` is `±0` exactly when `v == e` (also for NaN and infinities),
    // and shifting out the sign bit leaves 0 for both zeros.
    let miss = (0..c).fold(0_u64, |acc, j| {
        B::col(a, j)[..m]
            .iter()
            .enumerate()
            .fold(acc, |acc, (i, &v)| {
                let e = if i + m == j { 1.0 } else { 0.0 };
                acc | ((v - e).to_bits() << 1)
            })
    });
    miss == 0
}

/// `g` (n×m, `n = 2m`) has its top `m` rows exactly zero.
pub(crate) fn is_zero_top<B: LinAlg>(g: &B::Mat) -> bool {
    let (r, c) = B::shape(g);
    if r != 2 * c || c == 0 {
        return false;
    }
    (0..c).fold(true, |ok, j| {
        B::col(g, j)[..c].iter().fold(ok, |ok, &v| ok & (v == 0.0))
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{Fixed, NalgebraStack, ops};
    use nalgebra::DMatrix;

    /// `[[0, I], [X, Y]]` (n = 4) with `X`, `Y` arbitrary.
    fn shift(n: usize) -> DMatrix<f64> {
        let m = n / 2;
        DMatrix::from_fn(n, n, |i, j| match i < m {
            true if j == i + m => 1.0,
            true => 0.0,
            false => 0.5 + (i * n + j) as f64,
        })
    }

    fn detected<B: LinAlg>(a: &DMatrix<f64>) -> bool {
        let mut x = B::zeros(a.nrows(), a.ncols());
        ops::load::<B>(&mut x, a);
        is_shift_top::<B>(&x)
    }

    /// Exactly `[0 | I]` on top, `-0.0` counting as zero; anything else (a one's neighbour,
    /// `-1`, NaN, an infinity, a tiny entry) is not.
    #[test]
    fn shift_top_is_an_exact_test() {
        for n in [2, 4] {
            let a = shift(n);
            assert!(detected::<NalgebraStack>(&a) && detected::<Fixed<4, 2>>(&a));
            let mut z = a.clone();
            z[(0, 0)] = -0.0;
            assert!(detected::<NalgebraStack>(&z) && detected::<Fixed<4, 2>>(&z));
            let m = n / 2;
            for (i, j, v) in [
                (0, m, 1.0 + f64::EPSILON),
                (0, m, -1.0),
                (0, m, f64::NAN),
                (0, 0, f64::INFINITY),
                (m - 1, 0, f64::from_bits(1)),
                (0, m, 0.0),
            ] {
                let mut b = a.clone();
                b[(i, j)] = v;
                assert!(!detected::<NalgebraStack>(&b), "n = {n}, ({i}, {j}) = {v}");
                assert!(!detected::<Fixed<4, 2>>(&b), "n = {n}, ({i}, {j}) = {v}");
            }
        }
        assert!(!detected::<NalgebraStack>(&DMatrix::zeros(3, 3)));
    }

    /// The fixed backend's packed store, `add_transposed` and `scale` equal the column-wise
    /// defaults.
    #[test]
    fn packed_store_transposed_add_and_scale_match_the_defaults() {
        type F = Fixed<4, 2>;
        for (r, c) in [(4, 2), (2, 4), (3, 3), (2, 2)] {
            let a = DMatrix::from_fn(r, c, |i, j| 1.0 + (i * 7 + j) as f64 / 3.0);
            let mut x = F::zeros(r, c);
            ops::load::<F>(&mut x, &a);
            let mut fixed = vec![0.0; r * c];
            F::store_packed(&x, &mut fixed);
            let mut default = vec![0.0; r * c];
            ops::store_packed_cols::<F>(&x, &mut default);
            assert_eq!(fixed, a.as_slice());
            assert_eq!(default, a.as_slice());
            let b = DMatrix::from_fn(c, r, |i, j| -2.0 + (i + 3 * j) as f64);
            let mut y = F::zeros(c, r);
            ops::load::<F>(&mut y, &b);
            ops::add_transposed::<F>(&mut y, &x);
            let mut got = DMatrix::zeros(c, r);
            ops::store::<F>(&y, &mut got);
            assert_eq!(got, &b + a.transpose());
            for s in [-1.0, 0.0, 0.37] {
                let (mut fixed, mut default) = (x.clone(), x.clone());
                F::scale(&mut fixed, s);
                ops::scale_cols::<F>(&mut default, s);
                let (mut fv, mut dv) = (DMatrix::zeros(r, c), DMatrix::zeros(r, c));
                ops::store::<F>(&fixed, &mut fv);
                ops::store::<F>(&default, &mut dv);
                assert_eq!(fv.map(f64::to_bits), dv.map(f64::to_bits));
                assert_eq!(fv, &a * s);
            }
        }
    }
}
