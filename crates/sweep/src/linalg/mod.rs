//! The tiny dense linear-algebra interface the sweep engine is written against, with two
//! implementations: nalgebra (column-major buffers on the stack for n, m, p ≤ 12, or in a `Vec`,
//! multiplied with nalgebra's allocation-free `gemv` kernels) and faer (`Mat<f64>`, faer's `matmul`
//! with `Par::Seq`). Everything is preallocated by the engine: no operation here allocates.

mod faer_backend;
mod nalgebra_backend;
mod ops;

pub(crate) use faer_backend::Faer;
pub(crate) use nalgebra_backend::{NalgebraHeap, NalgebraStack, STACK_CAPACITY};
pub(crate) use ops::*;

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
}
