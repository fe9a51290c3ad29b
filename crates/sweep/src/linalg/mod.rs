//! The tiny dense linear-algebra interface the sweep engine is written against, with three
//! implementations: nalgebra (column-major buffers on the stack for n, m, p ≤ 12, or in a `Vec`,
//! multiplied with nalgebra's allocation-free `gemv` kernels), compile-time-sized nalgebra
//! `SMatrix` storage with unrolled kernels for `(n, m) = (N, M)` ([`Fixed`]), and faer (`Mat<f64>`, faer's `matmul`
//! with `Par::Seq`). Everything is preallocated by the engine: no operation here allocates.

mod faer_backend;
mod fixed_backend;
mod nalgebra_backend;
mod ops;
mod structure;

pub(crate) use faer_backend::Faer;
pub(crate) use fixed_backend::Fixed;
pub(crate) use nalgebra_backend::{NalgebraHeap, NalgebraStack, STACK_CAPACITY};
pub(crate) use ops::*;
pub(crate) use structure::{is_shift_top, is_zero_top};

/// Column-major dense matrices with a product kernel.
pub(crate) trait LinAlg {
    /// Owned matrix.
    type Mat: Clone + std::fmt::Debug;
    /// Zero matrix (setup only; may allocate).
    fn zeros(r: usize, c: usize) -> Self::Mat;
    /// (rows, cols).
    fn shape(a: &Self::Mat) -> (usize, usize);
    /// Column `j` as a contiguous slice.
    fn col(a: &Self::Mat, j: usize) -> &[f64];
    /// Column `j` as a contiguous mutable slice.
    fn col_mut(a: &mut Self::Mat, j: usize) -> &mut [f64];
    /// `c = alpha op(a) b` (`acc = false`) or `c += alpha op(a) b` (`acc = true`), with
    /// `op(a) = aᵀ` when `ta`.
    fn mul(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, ta: bool, b: &Self::Mat);
    /// `dst = src` (same shapes).
    fn copy(dst: &mut Self::Mat, src: &Self::Mat) {
        ops::copy_cols::<Self>(dst, src)
    }
    /// `a = s a` element-wise.
    fn scale(a: &mut Self::Mat, s: f64) {
        ops::scale_cols::<Self>(a, s)
    }
    /// `c = alpha aᵀb` (`acc = false`) or `c += alpha aᵀb` (`acc = true`, `c` exactly symmetric)
    /// for a product known to be symmetric (square `c`, e.g. `ΦᵀSΦ` as `Φᵀ(SΦ)`): the result is
    /// exactly symmetric. The default is [`LinAlg::mul`] then [`LinAlg::symmetrize`]; a backend
    /// may form one triangle and mirror it.
    fn mul_tn_symmetric(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, b: &Self::Mat) {
        ops::mul_tn_symmetric_general::<Self>(c, acc, alpha, a, b)
    }
    /// Whether [`LinAlg::mul_tn_given`] and [`LinAlg::mul_tn_symmetric_given`] use the
    /// transpose their caller formed (then worth forming once for several products).
    const USES_GIVEN_TRANSPOSE: bool = false;
    /// `c = alpha aᵀb` (or `c += ...`), bit for bit [`LinAlg::mul`] with `a` transposed, where
    /// `at` holds `aᵀ` if [`LinAlg::USES_GIVEN_TRANSPOSE`] (otherwise `at` is not read and may be
    /// stale or empty, [`given_transpose_zeros`]).
    fn mul_tn_given(
        c: &mut Self::Mat,
        acc: bool,
        alpha: f64,
        a: &Self::Mat,
        at: &Self::Mat,
        b: &Self::Mat,
    ) {
        let _ = at;
        Self::mul(c, acc, alpha, a, true, b)
    }
    /// [`LinAlg::mul_tn_symmetric`] with `at = aᵀ` at hand (as for [`LinAlg::mul_tn_given`]).
    fn mul_tn_symmetric_given(
        c: &mut Self::Mat,
        acc: bool,
        alpha: f64,
        a: &Self::Mat,
        at: &Self::Mat,
        b: &Self::Mat,
    ) {
        let _ = at;
        Self::mul_tn_symmetric(c, acc, alpha, a, b)
    }
    /// `dst = x + alpha k` (same shapes).
    fn add_scaled(dst: &mut Self::Mat, x: &Self::Mat, alpha: f64, k: &Self::Mat) {
        ops::add_scaled_cols::<Self>(dst, x, alpha, k)
    }
    /// `y += alpha x` (same shapes).
    fn axpy(y: &mut Self::Mat, alpha: f64, x: &Self::Mat) {
        ops::axpy_cols::<Self>(y, alpha, x)
    }
    /// `y += a₁k₁ + a₂k₂ + a₃k₃ + a₄k₄`, each term added in turn (four [`LinAlg::axpy`]s;
    /// a backend may fuse them into one pass with the same per-entry operations).
    fn axpy4(y: &mut Self::Mat, a: [f64; 4], k: [&Self::Mat; 4]) {
        for (ai, ki) in a.into_iter().zip(k) {
            Self::axpy(y, ai, ki);
        }
    }
    /// `dst = srcᵀ` (`dst` of the transposed shape).
    fn transpose_into(dst: &mut Self::Mat, src: &Self::Mat) {
        ops::transpose_into_elems::<Self>(dst, src)
    }
    /// `a = (a + aᵀ)/2` (square `a`).
    fn symmetrize(a: &mut Self::Mat) {
        ops::symmetrize_elems::<Self>(a)
    }
    /// In-place lower Cholesky, see [`ops::cholesky`].
    fn cholesky(a: &mut Self::Mat) -> Option<f64> {
        ops::cholesky_cols::<Self>(a)
    }
    /// Solves `L Lᵀ X = B` in place (`l` from [`ops::cholesky`]).
    fn chol_solve(l: &Self::Mat, b: &mut Self::Mat) {
        ops::chol_solve_cols::<Self>(l, b)
    }
    /// [`LinAlg::chol_solve`] for a diagonal `l`, see [`ops::chol_solve_diag_cols`].
    fn chol_solve_diag(l: &Self::Mat, b: &mut Self::Mat) {
        ops::chol_solve_diag_cols::<Self>(l, b)
    }
    /// `a += alpha (b + bᵀ)` (square `a`, `b`).
    fn add_sym_part(a: &mut Self::Mat, alpha: f64, b: &Self::Mat) {
        ops::add_sym_part_elems::<Self>(a, alpha, b)
    }
    /// `dst = (b + bᵀ) + beta d` entry by entry, exactly symmetric for an exactly symmetric `d`
    /// (square): the transpose, plus `b`, plus `beta d`. A backend may form one triangle and
    /// mirror it (each upper entry is the same sum of the same terms).
    fn sym_part_axpy(dst: &mut Self::Mat, b: &Self::Mat, beta: f64, d: &Self::Mat) {
        ops::sym_part_axpy_general::<Self>(dst, b, beta, d)
    }
    /// `out = a · diag(d)`, see [`ops::mul_diag_right`].
    fn mul_diag_right(out: &mut Self::Mat, a: &Self::Mat, d: &Self::Mat) {
        ops::mul_diag_right_cols::<Self>(out, a, d)
    }
    /// `out = diag(d) · a`, see [`ops::mul_diag_left`].
    fn mul_diag_left(out: &mut Self::Mat, d: &Self::Mat, a: &Self::Mat) {
        ops::mul_diag_left_cols::<Self>(out, d, a)
    }
    /// `c = a b` for `a` whose top rows are `[0 | I]` ([`is_shift_top`]; the caller checks):
    /// see [`structure`].
    fn mul_shift_top(c: &mut Self::Mat, a: &Self::Mat, b: &Self::Mat) {
        structure::mul_shift_top_general::<Self>(c, a, b)
    }
    /// `y = L⁻ᵀL⁻¹ y` (in place, `l` the Cholesky factor of `H_ττ`, diagonal when `l_diag`:
    /// then [`ops::chol_solve_diag_cols`]), then `d = g y` symmetrized (as
    /// [`LinAlg::symmetrize`]), for `g` with its top rows zero ([`is_zero_top`]; the caller
    /// checks) and `y = gᵀ` on entry: see [`structure`].
    fn gram_zero_top(
        d: &mut Self::Mat,
        l: &Self::Mat,
        l_diag: bool,
        g: &Self::Mat,
        y: &mut Self::Mat,
    ) {
        structure::gram_zero_top_general::<Self>(d, l, l_diag, g, y)
    }
    /// `dst = src` from packed column-major data of `dst`'s shape (leading dimension = rows).
    fn load_packed(dst: &mut Self::Mat, src: &[f64]) {
        ops::load_packed_cols::<Self>(dst, src)
    }
    /// `dst = srcᵀ` from packed column-major `src` of the transposed shape of `dst`.
    fn load_packed_transposed(dst: &mut Self::Mat, src: &[f64]) {
        ops::load_packed_transposed_elems::<Self>(dst, src)
    }
    /// `dst = src` into packed column-major data of `src`'s shape (leading dimension = rows).
    fn store_packed(src: &Self::Mat, dst: &mut [f64]) {
        ops::store_packed_cols::<Self>(src, dst)
    }
}
