//! faer backend: `faer::Mat<f64>` and `faer::linalg::matmul::matmul` (sequential). faer's matmul
//! keeps its packing scratch in thread-local memory, so steady-state products do not allocate.

use super::LinAlg;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, Par};

/// faer backend marker.
#[derive(Debug)]
pub(crate) struct Faer;

impl LinAlg for Faer {
    type Mat = Mat<f64>;

    fn zeros(r: usize, c: usize) -> Self::Mat {
        Mat::zeros(r, c)
    }
    fn shape(a: &Self::Mat) -> (usize, usize) {
        (a.nrows(), a.ncols())
    }
    fn col(a: &Self::Mat, j: usize) -> &[f64] {
        a.col_as_slice(j)
    }
    fn col_mut(a: &mut Self::Mat, j: usize) -> &mut [f64] {
        a.col_as_slice_mut(j)
    }
    fn mul(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, ta: bool, b: &Self::Mat) {
        let beta = if acc { Accum::Add } else { Accum::Replace };
        if ta {
            matmul(c.as_mut(), beta, a.transpose(), b.as_ref(), alpha, Par::Seq);
        } else {
            matmul(c.as_mut(), beta, a.as_ref(), b.as_ref(), alpha, Par::Seq);
        }
    }
}
