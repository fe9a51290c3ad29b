//! nalgebra backend. Matrices are packed column-major (leading dimension = rows) in a buffer `S`:
//! a fixed `[f64; 144]` on the stack ([`NalgebraStack`], any shape up to 12×12, which covers the
//! PUMA-560 case n = 12, m = 6, p ∈ {0, 12}) or a `Vec<f64>` ([`NalgebraHeap`]). Products go through
//! nalgebra `DMatrixView`s and `gemv`/`gemv_tr` per column: nalgebra's `gemm` on dynamic shapes
//! calls `matrixmultiply`, which allocates a packing buffer on every call, so it is avoided.

use super::LinAlg;
use nalgebra::{DMatrixView, DMatrixViewMut};
use std::marker::PhantomData;

/// Largest dimension handled by the stack buffers.
pub(crate) const STACK_CAPACITY: usize = 12;
const CAP2: usize = STACK_CAPACITY * STACK_CAPACITY;

/// Storage buffer of a packed matrix.
pub(crate) trait Buffer: Clone + std::fmt::Debug {
    fn with_len(len: usize) -> Self;
    fn data(&self) -> &[f64];
    fn data_mut(&mut self) -> &mut [f64];
}

impl Buffer for Vec<f64> {
    fn with_len(len: usize) -> Self {
        vec![0.0; len]
    }
    fn data(&self) -> &[f64] {
        self
    }
    fn data_mut(&mut self) -> &mut [f64] {
        self
    }
}

/// Stack buffer of capacity 12×12.
#[derive(Clone, Debug)]
pub(crate) struct StackBuf([f64; CAP2]);

impl Buffer for StackBuf {
    fn with_len(len: usize) -> Self {
        assert!(
            len <= CAP2,
            "stack buffer too small (engine checks dims first)"
        );
        StackBuf([0.0; CAP2])
    }
    fn data(&self) -> &[f64] {
        &self.0
    }
    fn data_mut(&mut self) -> &mut [f64] {
        &mut self.0
    }
}

/// A packed column-major matrix in buffer `S`.
#[derive(Clone, Debug)]
pub(crate) struct Packed<S> {
    r: usize,
    c: usize,
    buf: S,
}

/// nalgebra backend over buffer type `S`.
#[derive(Debug)]
pub(crate) struct Nalgebra<S>(PhantomData<S>);

/// nalgebra on the stack (dims ≤ 12).
pub(crate) type NalgebraStack = Nalgebra<StackBuf>;
/// nalgebra on the heap (any dims).
pub(crate) type NalgebraHeap = Nalgebra<Vec<f64>>;

impl<S: Buffer> LinAlg for Nalgebra<S> {
    type Mat = Packed<S>;

    fn zeros(r: usize, c: usize) -> Self::Mat {
        Packed {
            r,
            c,
            buf: S::with_len(r * c),
        }
    }
    fn shape(a: &Self::Mat) -> (usize, usize) {
        (a.r, a.c)
    }
    fn col(a: &Self::Mat, j: usize) -> &[f64] {
        &a.buf.data()[j * a.r..(j + 1) * a.r]
    }
    fn col_mut(a: &mut Self::Mat, j: usize) -> &mut [f64] {
        let r = a.r;
        &mut a.buf.data_mut()[j * r..(j + 1) * r]
    }
    fn load_packed(dst: &mut Self::Mat, src: &[f64]) {
        // Same packing (leading dimension = rows): one contiguous copy.
        let len = dst.r * dst.c;
        dst.buf.data_mut()[..len].copy_from_slice(&src[..len]);
    }
    fn store_packed(src: &Self::Mat, dst: &mut [f64]) {
        let len = src.r * src.c;
        dst[..len].copy_from_slice(&src.buf.data()[..len]);
    }
    fn mul(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, ta: bool, b: &Self::Mat) {
        let (ar, ac) = if ta { (a.c, a.r) } else { (a.r, a.c) };
        debug_assert_eq!((c.r, c.c, ac), (ar, b.c, b.r));
        let beta = if acc { 1.0 } else { 0.0 };
        let (cr, cc) = (c.r, c.c);
        if cr == 0 || cc == 0 {
            return;
        }
        let av = DMatrixView::from_slice(&a.buf.data()[..a.r * a.c], a.r, a.c);
        let bv = DMatrixView::from_slice(&b.buf.data()[..b.r * b.c], b.r, b.c);
        let mut cv = DMatrixViewMut::from_slice(&mut c.buf.data_mut()[..cr * cc], cr, cc);
        for j in 0..cc {
            let bj = bv.column(j);
            let mut cj = cv.column_mut(j);
            if ac == 0 {
                if !acc {
                    cj.fill(0.0);
                }
            } else if ta {
                cj.gemv_tr(alpha, &av, &bj, beta);
            } else {
                cj.gemv(alpha, &av, &bj, beta);
            }
        }
    }
}
