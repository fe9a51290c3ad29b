//! Compile-time-sized nalgebra backend for the small systems that matter most (a 6-joint arm:
//! n = 12 states, m = 6 inputs, and its smaller siblings n = 2m). Every matrix lives in an
//! `SMatrix<f64, N, N>` (column stride `N`, logical shape `r × c` with `r, c ≤ N`); a product whose
//! dimensions are all in `{N, M}` runs on fixed-size views with a fixed-size column kernel (fully
//! unrolled, vectorized, no allocation). Any other shape (e.g. `0 < p < n`,
//! `p ≠ m`) falls back to per-column `gemv` on dynamic views, so every `p` stays correct.

use super::LinAlg;
use nalgebra::SMatrix;

/// A matrix of logical shape `r × c` in an `N × N` buffer.
#[derive(Clone, Debug)]
pub(crate) struct Fx<const N: usize> {
    r: usize,
    c: usize,
    m: SMatrix<f64, N, N>,
}

/// Fixed-size backend for `n = N`, `m = M` (requires `M ≤ N`).
#[derive(Debug)]
pub(crate) struct Fixed<const N: usize, const M: usize>;

/// `c = alpha op(a) b + beta c` for `op(a): R×K`, `b: K×C` (`beta ∈ {0, 1}`; with `beta = 0`
/// `c` is not read). Column-oriented ([`kern_cols`]); `aᵀ` is formed explicitly first (n² moves
/// against n³ multiply-adds).
fn kern<const N: usize, const R: usize, const K: usize, const C: usize>(
    c: &mut SMatrix<f64, N, N>,
    beta: f64,
    alpha: f64,
    a: &SMatrix<f64, N, N>,
    ta: bool,
    b: &SMatrix<f64, N, N>,
) {
    let at;
    let a = if ta {
        at = a.transpose();
        &at
    } else {
        a
    };
    kern_cols::<N, 0, R, K>(&mut c.data.0[..C], beta, alpha, &a.data.0, &b.data.0[..C]);
}

simd::dispatched! {
    /// Rows `R0 .. R0 + R` of `c_j = alpha Σ_k a_k b_kj + beta c_j` for the columns `cols` of `c`
    /// and `bcols` of `b` (side by side), `a_k` the columns of `a` (`K` of them). Each column of
    /// `c` is accumulated in a register-resident `[f64; R]`, so with compile-time `R0, R, K` the
    /// loops unroll and vectorize; two columns per pass, each loaded `a_k` serving both (the same
    /// sums, entry by entry, as one column at a time; half the loads of `a`).
    fn kern_cols['a][const N: usize, const R0: usize, const R: usize, const K: usize](
        cols: &'a mut [[f64; N]],
        beta: f64,
        alpha: f64,
        acols: &'a [[f64; N]; N],
        bcols: &'a [[f64; N]],
    ) {
        let store = |cj: &mut [f64; N], acc: &[f64; R]| {
            let cj = &mut cj[R0..R0 + R];
            if beta == 0.0 {
                cj.copy_from_slice(acc);
            } else {
                for (x, &v) in cj.iter_mut().zip(acc) {
                    *x = beta * *x + v;
                }
            }
        };
        let mut pairs = cols.chunks_exact_mut(2);
        let mut bpairs = bcols.chunks_exact(2);
        for (cc, bb) in (&mut pairs).zip(&mut bpairs) {
            let (mut acc0, mut acc1) = ([0.0_f64; R], [0.0_f64; R]);
            for ((ak, &b0), &b1) in acols.iter().zip(&bb[0]).zip(&bb[1]).take(K) {
                let (s0, s1) = (alpha * b0, alpha * b1);
                for ((x0, x1), &aik) in acc0.iter_mut().zip(acc1.iter_mut()).zip(&ak[R0..]) {
                    *x0 += aik * s0;
                    *x1 += aik * s1;
                }
            }
            let (c0, c1) = cc.split_at_mut(1);
            store(&mut c0[0], &acc0);
            store(&mut c1[0], &acc1);
        }
        if let (Some(cj), Some(bj)) = (
            pairs.into_remainder().first_mut(),
            bpairs.remainder().first(),
        ) {
            let mut acc = [0.0_f64; R];
            for (ak, &bkj) in acols.iter().zip(bj).take(K) {
                let s = alpha * bkj;
                for (x, &aik) in acc.iter_mut().zip(&ak[R0..]) {
                    *x += aik * s;
                }
            }
            store(cj, &acc);
        }
    }
}

/// `c = alpha aᵀb + beta c` (`N × N`, `aᵀ: N×K`) for a symmetric result (and a symmetric `c`
/// when `beta = 1`): the first `M` columns in full and rows `M..N` of the others, each entry the
/// sum [`kern`] forms, then the strict upper triangle mirrored from the lower. `N = 2M`: 3/4 of
/// the multiply-adds of the full product.
fn kern_tn_symmetric<const N: usize, const M: usize, const K: usize>(
    c: &mut SMatrix<f64, N, N>,
    beta: f64,
    alpha: f64,
    at: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, N>,
) {
    let (acols, bcols) = (&at.data.0, &b.data.0);
    let cols = &mut c.data.0;
    let (left, right) = cols.split_at_mut(M);
    kern_cols::<N, 0, N, K>(left, beta, alpha, acols, &bcols[..M]);
    kern_cols::<N, M, M, K>(right, beta, alpha, acols, &bcols[M..]);
    for j in 1..N {
        for i in 0..j {
            cols[j][i] = cols[i][j];
        }
    }
}

simd::dispatched! {
    /// `c = a b` for `a = [[0, I], [a₂₁, a₂₂]]` (`N = 2M`, `b` with `C` columns): the top `M`
    /// rows of `c` are the bottom rows of `b` (exactly what the general kernel's sums of `0·b` and
    /// `1·b` give), the bottom rows the general kernel's sums restricted to rows `M..N` of `a`.
    fn kern_shift['a][const N: usize, const M: usize, const C: usize](
        c: &'a mut SMatrix<f64, N, N>,
        a: &'a SMatrix<f64, N, N>,
        b: &'a SMatrix<f64, N, N>,
    ) {
        let acols = &a.data.0;
        for (cj, bj) in c.data.0.iter_mut().zip(&b.data.0).take(C) {
            let mut acc = [0.0_f64; M];
            for (ak, &bkj) in acols.iter().zip(bj) {
                for (x, &aik) in acc.iter_mut().zip(&ak[M..]) {
                    *x += aik * bkj;
                }
            }
            cj[..M].copy_from_slice(&bj[M..]);
            cj[M..].copy_from_slice(&acc);
        }
    }
}

simd::dispatched! {
    /// `d = g y` for `g = [[0], [g₂]]` (`N × M`, `N = 2M`) and `y` (`M × N`) with its first `M`
    /// columns zero: only the lower-right `M × M` block is nonzero, each entry the general kernel's
    /// sum `Σ_k g_ik y_kj` in the same order.
    fn kern_gram_zero_top['a][const N: usize, const M: usize](
        d: &'a mut SMatrix<f64, N, N>,
        g: &'a SMatrix<f64, N, N>,
        y: &'a SMatrix<f64, N, N>,
    ) {
        let gcols = &g.data.0;
        for (j, (dj, yj)) in d.data.0.iter_mut().zip(&y.data.0).enumerate() {
            dj.fill(0.0);
            if j < M {
                continue;
            }
            let mut acc = [0.0_f64; M];
            for (gk, &ykj) in gcols.iter().zip(yj).take(M) {
                for (x, &gik) in acc.iter_mut().zip(&gk[M..]) {
                    *x += gik * ykj;
                }
            }
            dj[M..].copy_from_slice(&acc);
        }
    }
}

simd::dispatched! {
    /// Cholesky factorization of compile-time order `D`: the same operations in the same order as
    /// [`super::ops::cholesky_cols`] (identical results), unrolled.
    fn cholesky_fixed['a][const N: usize, const D: usize](
        a: &'a mut SMatrix<f64, N, N>,
    ) -> Option<f64> {
        let cols = &mut a.data.0;
        let mut rc = 1.0_f64;
        for k in 0..D {
            let (left, right) = cols.split_at_mut(k);
            let ck = &mut right[0];
            let akk = ck[k];
            // Left-looking on column k: a[k.., k] -= sum_{j<k} L[k.., j] L[k, j].
            for cj in left.iter() {
                let lkj = cj[k];
                if lkj != 0.0 {
                    for i in k..D {
                        ck[i] -= cj[i] * lkj;
                    }
                }
            }
            let d = ck[k];
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            rc = rc.min(d / akk);
            let l = d.sqrt();
            ck[k] = l;
            for v in &mut ck[k + 1..D] {
                *v /= l;
            }
            for v in &mut ck[..k] {
                *v = 0.0;
            }
        }
        Some(rc)
    }
}

simd::dispatched! {
    /// Cholesky solve with a compile-time order `D` on columns `first..cols` of `b`: the same
    /// operations on every entry in the same order as [`super::ops::chol_solve_cols`] (identical
    /// results; where a forward row is all zeros it is skipped, the same values), unrolled. Columns
    /// are solved `LANES` at a time (`M` at once on the `N x N` factor), transposed into lanes:
    /// one column's substitutions are a chain of dependent steps, so side by side the chains
    /// overlap.
    fn chol_solve_fixed['a][const N: usize, const M: usize, const D: usize](
        l: &'a SMatrix<f64, N, N>,
        b: &'a mut SMatrix<f64, N, N>,
        first: usize,
        cols: usize,
    ) {
        let xs = &mut b.data.0[first..cols];
        // The `N x N` factor (`-Q` of the discrete step) with `M` columns (`K_νᵀ`): one chunk
        // of `M` lanes (six for the PUMA-560: about 540 -> 380 ns a solve, where four and two
        // lanes ran one after the other; for the `M x M` factor four lanes stay faster).
        if D == N && xs.len() == M && M <= 8 {
            chol_solve_lanes::<N, D, M>(l, xs);
            return;
        }
        let mut chunks = xs.chunks_exact_mut(LANES);
        for chunk in &mut chunks {
            chol_solve_lanes::<N, D, LANES>(l, chunk);
        }
        let rest = chunks.into_remainder();
        let mut pairs = rest.chunks_exact_mut(2);
        for pair in &mut pairs {
            chol_solve_lanes::<N, D, 2>(l, pair);
        }
        for x in pairs.into_remainder().chunks_exact_mut(1) {
            chol_solve_lanes::<N, D, 1>(l, x);
        }
    }
}

/// `L Lᵀ X = B` for a diagonal `L` of order `D` on the columns `xs`: each entry times the
/// reciprocal pivot twice, as [`super::ops::chol_solve_diag_cols`].
fn diag_solve_fixed<const N: usize, const D: usize>(l: &SMatrix<f64, N, N>, xs: &mut [[f64; N]]) {
    let inv: [f64; D] = std::array::from_fn(|i| 1.0 / l.data.0[i][i]);
    for col in xs {
        for (v, &s) in col.iter_mut().zip(&inv) {
            *v = *v * s * s;
        }
    }
}

/// In place on one triangle of the diagonal block `lo..hi`: each pair `(i, j)` gets
/// `0.5 (a_ij + a_ji)`, the value of the element-wise default (the sum commutes), without
/// forming the transpose.
fn symmetrize_block<const N: usize>(cols: &mut [[f64; N]; N], lo: usize, hi: usize) {
    for j in lo..hi {
        for i in lo..j {
            let v = 0.5 * (cols[j][i] + cols[i][j]);
            cols[j][i] = v;
            cols[i][j] = v;
        }
    }
}

/// Columns solved side by side in [`chol_solve_fixed`].
const LANES: usize = 4;

/// `L Lᵀ X = B` for the `W` columns of `xs` (each `N` long, first `D` entries used), entry
/// `x[i][w]` of the lane array holding row `i` of column `w`.
#[inline(always)]
fn chol_solve_lanes<const N: usize, const D: usize, const W: usize>(
    l: &SMatrix<f64, N, N>,
    xs: &mut [[f64; N]],
) {
    let lc = &l.data.0;
    // Reciprocal pivots: the substitutions multiply, so no division sits on their chains.
    let mut inv = [0.0_f64; D];
    for (k, v) in inv.iter_mut().enumerate() {
        *v = 1.0 / lc[k][k];
    }
    let mut x = [[0.0_f64; W]; D];
    for (w, col) in xs.iter().enumerate().take(W) {
        for (xi, &v) in x.iter_mut().zip(col) {
            xi[w] = v;
        }
    }
    // Forward: L y = b. Rows of zeros stay zero and change nothing below (`G = [[0], [A⁻¹]]`
    // starts with `M` of them), so they are skipped (the same values; a zero's sign may differ).
    for k in 0..D {
        if x[k].iter().all(|&v| v == 0.0) {
            continue;
        }
        let mut xk = x[k];
        for v in &mut xk {
            *v *= inv[k];
        }
        x[k] = xk;
        // Loops over the constant range `0..D` with the triangle as a condition (here and
        // below): they unroll and `x` stays in registers; ranges starting at `k` kept it in
        // memory (6 x 6 factor, 12 columns: about 380 -> 170 ns a solve).
        for i in 0..D {
            if i > k {
                let lik = lc[k][i];
                for (v, &vk) in x[i].iter_mut().zip(&xk) {
                    *v -= lik * vk;
                }
            }
        }
    }
    // Backward: Lᵀ x = y.
    for ii in 0..D {
        let i = D - 1 - ii;
        let mut s = x[i];
        for k in 0..D {
            if k > i {
                let lki = lc[i][k];
                for (v, &vk) in s.iter_mut().zip(&x[k]) {
                    *v -= lki * vk;
                }
            }
        }
        for v in &mut s {
            *v *= inv[i];
        }
        x[i] = s;
    }
    for (w, col) in xs.iter_mut().enumerate().take(W) {
        for (v, xi) in col.iter_mut().zip(&x) {
            *v = xi[w];
        }
    }
}

/// `aᵀ` of the whole buffer (logical shape transposed).
fn transposed<const N: usize>(a: &Fx<N>) -> Fx<N> {
    Fx {
        r: a.c,
        c: a.r,
        m: a.m.transpose(),
    }
}

impl<const N: usize, const M: usize> LinAlg for Fixed<N, M> {
    type Mat = Fx<N>;

    fn zeros(r: usize, c: usize) -> Self::Mat {
        assert!(
            r <= N && c <= N && M <= N,
            "fixed backend too small (engine checks dims first)"
        );
        Fx {
            r,
            c,
            m: SMatrix::zeros(),
        }
    }
    fn shape(a: &Self::Mat) -> (usize, usize) {
        (a.r, a.c)
    }
    fn col(a: &Self::Mat, j: usize) -> &[f64] {
        &a.m.as_slice()[j * N..j * N + a.r]
    }
    fn col_mut(a: &mut Self::Mat, j: usize) -> &mut [f64] {
        let r = a.r;
        &mut a.m.as_mut_slice()[j * N..j * N + r]
    }
    fn mul_tn_symmetric(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, b: &Self::Mat) {
        Self::mul_tn_symmetric_given(c, acc, alpha, a, &transposed(a), b);
    }
    const USES_GIVEN_TRANSPOSE: bool = true;
    fn mul_tn_given(
        c: &mut Self::Mat,
        acc: bool,
        alpha: f64,
        a: &Self::Mat,
        at: &Self::Mat,
        b: &Self::Mat,
    ) {
        // The fixed kernels transpose a transposed operand first: with `aᵀ` at hand they run on
        // it directly (the same kernel, the same sums). Other shapes keep their own path.
        let fixed = |d: usize| d == N || d == M;
        debug_assert_eq!((at.r, at.c), (a.c, a.r));
        if fixed(at.r) && fixed(at.c) && fixed(b.c) {
            Self::mul(c, acc, alpha, at, false, b);
        } else {
            Self::mul(c, acc, alpha, a, true, b);
        }
    }
    fn mul_tn_symmetric_given(
        c: &mut Self::Mat,
        acc: bool,
        alpha: f64,
        a: &Self::Mat,
        at: &Self::Mat,
        b: &Self::Mat,
    ) {
        let beta = if acc { 1.0 } else { 0.0 };
        let square = (c.r, c.c) == (N, N) && a.c == N && b.c == N && a.r == b.r;
        if N == 2 * M && square && a.r == N {
            kern_tn_symmetric::<N, M, N>(&mut c.m, beta, alpha, &at.m, &b.m);
        } else if N == 2 * M && square && a.r == M {
            kern_tn_symmetric::<N, M, M>(&mut c.m, beta, alpha, &at.m, &b.m);
        } else {
            super::ops::mul_tn_symmetric_general::<Self>(c, acc, alpha, a, b);
        }
    }
    fn copy(dst: &mut Self::Mat, src: &Self::Mat) {
        // Whole fixed-size columns (their rows past the logical ones are never read): inline
        // moves, not one `memcpy` call per column.
        debug_assert_eq!((dst.r, dst.c), (src.r, src.c));
        for (d, s) in dst.m.data.0.iter_mut().zip(&src.m.data.0).take(src.c) {
            *d = *s;
        }
    }
    // Element-wise operations on whole fixed-length columns when the logical rows fill them
    // (`r = N`: the state-sized matrices and `Γ`, `N_d`); same operations, same order, same bits
    // as the column-wise defaults.
    fn scale(a: &mut Self::Mat, s: f64) {
        if a.r == N {
            for col in a.m.data.0.iter_mut().take(a.c) {
                for v in col {
                    *v *= s;
                }
            }
        } else {
            super::ops::scale_cols::<Self>(a, s);
        }
    }
    fn add_scaled(dst: &mut Self::Mat, x: &Self::Mat, alpha: f64, k: &Self::Mat) {
        if x.r == N {
            let cols = dst.m.data.0.iter_mut().zip(&x.m.data.0).zip(&k.m.data.0);
            for ((d, xc), kc) in cols.take(x.c) {
                for ((di, &xi), &ki) in d.iter_mut().zip(xc).zip(kc) {
                    *di = xi + alpha * ki;
                }
            }
        } else {
            super::ops::add_scaled_cols::<Self>(dst, x, alpha, k);
        }
    }
    fn axpy(y: &mut Self::Mat, alpha: f64, x: &Self::Mat) {
        if x.r == N {
            for (yc, xc) in y.m.data.0.iter_mut().zip(&x.m.data.0).take(x.c) {
                for (yi, &xi) in yc.iter_mut().zip(xc) {
                    *yi += alpha * xi;
                }
            }
        } else {
            super::ops::axpy_cols::<Self>(y, alpha, x);
        }
    }
    fn axpy4(y: &mut Self::Mat, a: [f64; 4], k: [&Self::Mat; 4]) {
        if y.r == N {
            // One pass, the four terms per entry in the order of four axpys (same bits).
            let ys = &mut y.m.as_mut_slice()[..N * y.c];
            let ks = k.map(|m| &m.m.as_slice()[..N * y.c]);
            for (i, v) in ys.iter_mut().enumerate() {
                let mut x = *v;
                x += a[0] * ks[0][i];
                x += a[1] * ks[1][i];
                x += a[2] * ks[2][i];
                x += a[3] * ks[3][i];
                *v = x;
            }
        } else {
            for (ai, ki) in a.into_iter().zip(k) {
                Self::axpy(y, ai, ki);
            }
        }
    }
    fn transpose_into(dst: &mut Self::Mat, src: &Self::Mat) {
        // The whole buffer: the logical `c × r` block of `dst` is the transposed logical block
        // of `src`; entries outside the logical shapes are never read.
        // In place, by fixed-size moves (no temporary matrix to build and copy).
        let (d, s) = (&mut dst.m.data.0, &src.m.data.0);
        for (i, di) in d.iter_mut().enumerate() {
            for (j, v) in di.iter_mut().enumerate() {
                *v = s[j][i];
            }
        }
    }
    fn symmetrize(a: &mut Self::Mat) {
        symmetrize_block(&mut a.m.data.0, 0, a.r);
    }
    fn cholesky(a: &mut Self::Mat) -> Option<f64> {
        if a.r == M {
            cholesky_fixed::<N, M>(&mut a.m)
        } else if a.r == N {
            cholesky_fixed::<N, N>(&mut a.m)
        } else {
            super::ops::cholesky_cols::<Self>(a)
        }
    }
    fn chol_solve(l: &Self::Mat, b: &mut Self::Mat) {
        if l.r == M && b.r == M {
            chol_solve_fixed::<N, M, M>(&l.m, &mut b.m, 0, b.c);
        } else if l.r == N && b.r == N {
            chol_solve_fixed::<N, M, N>(&l.m, &mut b.m, 0, b.c);
        } else {
            super::ops::chol_solve_cols::<Self>(l, b);
        }
    }
    fn mul_shift_top(c: &mut Self::Mat, a: &Self::Mat, b: &Self::Mat) {
        let square = (a.r, a.c) == (N, N) && b.r == N && (c.r, c.c) == (N, b.c);
        match b.c {
            _ if N != 2 * M || !square => super::structure::mul_shift_top_general::<Self>(c, a, b),
            cols if cols == N => kern_shift::<N, M, N>(&mut c.m, &a.m, &b.m),
            cols if cols == M => kern_shift::<N, M, M>(&mut c.m, &a.m, &b.m),
            _ => super::structure::mul_shift_top_general::<Self>(c, a, b),
        }
    }
    fn gram_zero_top(
        d: &mut Self::Mat,
        l: &Self::Mat,
        l_diag: bool,
        g: &Self::Mat,
        y: &mut Self::Mat,
    ) {
        let shapes = (g.r, g.c) == (N, M) && (y.r, y.c) == (M, N) && (d.r, d.c) == (N, N);
        if N == 2 * M && shapes && l.r == M {
            // The first M columns of y = gᵀ are zero and stay zero under the solve.
            if l_diag {
                diag_solve_fixed::<N, M>(&l.m, &mut y.m.data.0[M..]);
            } else {
                chol_solve_fixed::<N, M, M>(&l.m, &mut y.m, M, N);
            }
            kern_gram_zero_top::<N, M>(&mut d.m, &g.m, &y.m);
            // Symmetrized as `symmetrize` does, on the only nonzero block.
            symmetrize_block(&mut d.m.data.0, M, N);
        } else {
            super::structure::gram_zero_top_general::<Self>(d, l, l_diag, g, y);
        }
    }
    fn chol_solve_diag(l: &Self::Mat, b: &mut Self::Mat) {
        if l.r == M && b.r == M {
            diag_solve_fixed::<N, M>(&l.m, &mut b.m.data.0[..b.c]);
        } else {
            super::ops::chol_solve_diag_cols::<Self>(l, b);
        }
    }
    fn add_sym_part(a: &mut Self::Mat, alpha: f64, b: &Self::Mat) {
        if a.r == N {
            let t = b.m.transpose();
            a.m.zip_zip_apply(&b.m, &t, |v, bij, bji| *v += alpha * (bij + bji));
        } else {
            super::ops::add_sym_part_elems::<Self>(a, alpha, b);
        }
    }
    fn sym_part_axpy(dst: &mut Self::Mat, b: &Self::Mat, beta: f64, d: &Self::Mat) {
        if (dst.r, dst.c, b.r, b.c, d.r, d.c) == (N, N, N, N, N, N) {
            let (ac, bc, dc) = (&mut dst.m.data.0, &b.m.data.0, &d.m.data.0);
            for j in 0..N {
                for i in j..N {
                    let v = (bc[i][j] + bc[j][i]) + beta * dc[j][i];
                    ac[j][i] = v;
                    ac[i][j] = v;
                }
            }
        } else {
            super::ops::sym_part_axpy_general::<Self>(dst, b, beta, d);
        }
    }
    // Diagonal scalings of `N × N` matrices on whole fixed-size columns (the same products as
    // the column-wise defaults, without the per-element slicing).
    fn mul_diag_right(out: &mut Self::Mat, a: &Self::Mat, d: &Self::Mat) {
        if (a.r, a.c) == (N, N) {
            for (j, (o, x)) in out.m.data.0.iter_mut().zip(&a.m.data.0).enumerate() {
                let djj = d.m.data.0[j][j];
                for (oi, &xi) in o.iter_mut().zip(x) {
                    *oi = xi * djj;
                }
            }
        } else {
            super::ops::mul_diag_right_cols::<Self>(out, a, d);
        }
    }
    fn mul_diag_left(out: &mut Self::Mat, d: &Self::Mat, a: &Self::Mat) {
        if a.r == N {
            let dd: [f64; N] = std::array::from_fn(|i| d.m.data.0[i][i]);
            for (o, x) in out.m.data.0.iter_mut().zip(&a.m.data.0).take(a.c) {
                for ((oi, &xi), &di) in o.iter_mut().zip(x).zip(&dd) {
                    *oi = di * xi;
                }
            }
        } else {
            super::ops::mul_diag_left_cols::<Self>(out, d, a);
        }
    }
    // Stage loads: one contiguous copy when the logical rows fill the column stride (`r = N`),
    // compile-time-length column copies when `r = M` (no per-column `memcpy` call).
    fn load_packed(dst: &mut Self::Mat, src: &[f64]) {
        let (r, c) = (dst.r, dst.c);
        if r == N {
            dst.m.as_mut_slice()[..N * c].copy_from_slice(&src[..N * c]);
        } else if r == M {
            for (d, s) in dst.m.data.0.iter_mut().zip(src.chunks_exact(M)).take(c) {
                d[..M].copy_from_slice(&s[..M]);
            }
        } else {
            super::ops::load_packed_cols::<Self>(dst, src);
        }
    }
    fn store_packed(src: &Self::Mat, dst: &mut [f64]) {
        // Fixed-length column moves (the gains, `M × N`, at every discrete step), not one
        // `memcpy` call per column.
        let (r, c) = (src.r, src.c);
        if r == N {
            dst[..N * c].copy_from_slice(&src.m.as_slice()[..N * c]);
        } else if r == M {
            for (d, s) in dst.chunks_exact_mut(M).zip(&src.m.data.0).take(c) {
                let s: &[f64; M] = s[..M].try_into().expect("M <= N");
                d.copy_from_slice(s);
            }
        } else {
            super::ops::store_packed_cols::<Self>(src, dst);
        }
    }
    fn load_packed_transposed(dst: &mut Self::Mat, src: &[f64]) {
        // dst (r × c) = srcᵀ, src packed c × r: dst(i, j) = src[i·c + j].
        let (r, c) = (dst.r, dst.c);
        let cols = &mut dst.m.data.0;
        if (r, c) == (M, N) {
            for (j, d) in cols.iter_mut().enumerate().take(N) {
                for (i, v) in d.iter_mut().enumerate().take(M) {
                    *v = src[i * N + j];
                }
            }
        } else if (r, c) == (N, M) {
            for (j, d) in cols.iter_mut().enumerate().take(M) {
                for (i, v) in d.iter_mut().enumerate().take(N) {
                    *v = src[i * M + j];
                }
            }
        } else {
            super::ops::load_packed_transposed_elems::<Self>(dst, src);
        }
    }
    fn mul(c: &mut Self::Mat, acc: bool, alpha: f64, a: &Self::Mat, ta: bool, b: &Self::Mat) {
        let (ar, ac) = if ta { (a.c, a.r) } else { (a.r, a.c) };
        debug_assert_eq!((c.r, c.c, ac), (ar, b.c, b.r));
        let (cr, cc) = (c.r, c.c);
        if cr == 0 || cc == 0 {
            return;
        }
        if ac == 0 {
            if !acc {
                c.m.fill(0.0);
            }
            return;
        }
        let beta = if acc { 1.0 } else { 0.0 };
        let (cm, am, bm) = (&mut c.m, &a.m, &b.m);
        // Dimension classes: N (states) or M (inputs); anything else goes to the fallback.
        let cls = |d: usize| {
            if d == N {
                Some(true)
            } else if d == M {
                Some(false)
            } else {
                None
            }
        };
        match (cls(cr), cls(ac), cls(cc)) {
            (Some(true), Some(true), Some(true)) => kern::<N, N, N, N>(cm, beta, alpha, am, ta, bm),
            (Some(true), Some(true), Some(false)) => {
                kern::<N, N, N, M>(cm, beta, alpha, am, ta, bm)
            }
            (Some(true), Some(false), Some(true)) => {
                kern::<N, N, M, N>(cm, beta, alpha, am, ta, bm)
            }
            (Some(true), Some(false), Some(false)) => {
                kern::<N, N, M, M>(cm, beta, alpha, am, ta, bm)
            }
            (Some(false), Some(true), Some(true)) => {
                kern::<N, M, N, N>(cm, beta, alpha, am, ta, bm)
            }
            (Some(false), Some(true), Some(false)) => {
                kern::<N, M, N, M>(cm, beta, alpha, am, ta, bm)
            }
            (Some(false), Some(false), Some(true)) => {
                kern::<N, M, M, N>(cm, beta, alpha, am, ta, bm)
            }
            (Some(false), Some(false), Some(false)) => {
                kern::<N, M, M, M>(cm, beta, alpha, am, ta, bm)
            }
            _ => {
                let av = am.view((0, 0), (a.r, a.c));
                let bv = bm.view((0, 0), (b.r, b.c));
                let mut cv = cm.view_mut((0, 0), (cr, cc));
                for j in 0..cc {
                    let bj = bv.column(j);
                    let mut cj = cv.column_mut(j);
                    if ta {
                        cj.gemv_tr(alpha, &av, &bj, beta);
                    } else {
                        cj.gemv(alpha, &av, &bj, beta);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::NalgebraStack;

    /// A well-conditioned lower factor and a right-hand side, from a fixed pseudo-random stream.
    fn factor_and_rhs<const N: usize>(
        d: usize,
        seed: u64,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let mut state = seed;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let (mut l, mut b) = (SMatrix::<f64, N, N>::zeros(), SMatrix::<f64, N, N>::zeros());
        for j in 0..d {
            l[(j, j)] = 1.0 + next().abs();
            for i in j + 1..d {
                l[(i, j)] = next();
            }
        }
        for v in b.iter_mut() {
            *v = next();
        }
        (l, b)
    }

    /// The lane-interleaved solve gives bit for bit the column-wise reference, for every column
    /// range (full chunks of four, a pair, a single column, and an offset start), and its values
    /// where it skips zero rows.
    #[test]
    fn lane_solve_is_bit_identical_to_the_column_solve() {
        fn check<const N: usize, const M: usize, const D: usize>(seed: u64) {
            for first in 0..3 {
                for cols in first..=N {
                    let (l, b) = factor_and_rhs::<N>(D, seed + cols as u64);
                    let mut fast = b;
                    chol_solve_fixed::<N, M, D>(&l, &mut fast, first, cols);
                    let lv = l.view((0, 0), (D, D)).into_owned();
                    let mut reference = b;
                    for j in first..cols {
                        let mut col = nalgebra::DMatrix::from_column_slice(
                            D,
                            1,
                            &b.column(j).as_slice()[..D],
                        );
                        let mut lm = <NalgebraStack as LinAlg>::zeros(D, D);
                        let mut cm = <NalgebraStack as LinAlg>::zeros(D, 1);
                        crate::linalg::load::<NalgebraStack>(
                            &mut lm,
                            &nalgebra::DMatrix::from_iterator(D, D, lv.iter().copied()),
                        );
                        crate::linalg::load::<NalgebraStack>(&mut cm, &col);
                        crate::linalg::chol_solve_cols::<NalgebraStack>(&lm, &mut cm);
                        crate::linalg::store::<NalgebraStack>(&cm, &mut col);
                        reference.column_mut(j).as_mut_slice()[..D].copy_from_slice(col.as_slice());
                    }
                    assert_eq!(fast, reference, "N = {N}, D = {D}, columns {first}..{cols}");
                }
            }
        }
        // `M` columns on the `N x N` factor take one chunk of `M` lanes.
        check::<12, 6, 12>(1);
        check::<12, 6, 6>(2);
        check::<4, 2, 2>(3);
        check::<4, 2, 4>(5);
        check::<8, 4, 8>(6);
        // Leading zero rows (as in `P⁻¹ G` for `G = [[0], [A⁻¹]]`) are skipped: the same values.
        let (l, mut b) = factor_and_rhs::<12>(12, 4);
        for j in 0..12 {
            for i in 0..6 {
                b[(i, j)] = 0.0;
            }
        }
        let mut fast = b;
        chol_solve_fixed::<12, 6, 12>(&l, &mut fast, 0, 6);
        let mut reference = b;
        let lv = nalgebra::DMatrix::from_iterator(12, 12, l.iter().copied());
        for j in 0..6 {
            let mut col = nalgebra::DMatrix::from_column_slice(12, 1, b.column(j).as_slice());
            let (mut lm, mut cm) = (
                <NalgebraStack as LinAlg>::zeros(12, 12),
                <NalgebraStack as LinAlg>::zeros(12, 1),
            );
            crate::linalg::load::<NalgebraStack>(&mut lm, &lv);
            crate::linalg::load::<NalgebraStack>(&mut cm, &col);
            crate::linalg::chol_solve_cols::<NalgebraStack>(&lm, &mut cm);
            crate::linalg::store::<NalgebraStack>(&cm, &mut col);
            reference.column_mut(j).copy_from(&col);
        }
        assert!(fast == reference && fast.column(0).iter().all(|&v| v != 0.0));
    }

    /// The one-triangle `(b + bᵀ) + β d` gives the default's bits.
    #[test]
    fn fused_symmetric_sum_is_bit_identical() {
        type B = Fixed<12, 6>;
        let (x, y) = factor_and_rhs::<12>(12, 21);
        let (mut a, mut b, mut d) = (B::zeros(12, 12), B::zeros(12, 12), B::zeros(12, 12));
        d.m = y * y.transpose();
        b.m = x * y;
        let mut default = a.clone();
        B::transpose_into(&mut default, &b);
        B::axpy(&mut default, 1.0, &b);
        B::axpy(&mut default, -1.0, &d);
        B::sym_part_axpy(&mut a, &b, -1.0, &d);
        assert_eq!(a.m.map(f64::to_bits), default.m.map(f64::to_bits));
    }

    /// The symmetric product's lower triangle is the general product's, bit for bit, mirrored
    /// (inner dimension 12 and 6, assigned and accumulated onto a symmetric matrix).
    #[test]
    fn symmetric_product_is_the_mirrored_lower_triangle_of_the_product() {
        type B = Fixed<12, 6>;
        let (x, y) = factor_and_rhs::<12>(12, 41);
        for k in [12, 6] {
            let (mut a, mut b) = (B::zeros(k, 12), B::zeros(k, 12));
            for j in 0..12 {
                for i in 0..k {
                    a.m[(i, j)] = x[(i, j)] - 0.3;
                    b.m[(i, j)] = y[(i, j)] + 0.1 * x[(j, i)];
                }
            }
            let mut start = B::zeros(12, 12);
            for j in 0..12 {
                for i in 0..12 {
                    start.m[(i, j)] = x[(i, j)] + x[(j, i)];
                }
            }
            for acc in [false, true] {
                let (mut general, mut sym) = (start.clone(), start.clone());
                B::mul(&mut general, acc, -0.7, &a, true, &b);
                B::mul_tn_symmetric(&mut sym, acc, -0.7, &a, &b);
                for j in 0..12 {
                    for i in j..12 {
                        assert_eq!(sym.m[(i, j)].to_bits(), general.m[(i, j)].to_bits());
                        assert_eq!(sym.m[(j, i)].to_bits(), general.m[(i, j)].to_bits());
                    }
                }
            }
        }
    }

    /// The in-place symmetrization gives the element-wise default's bits (12×12 and 6×6).
    #[test]
    fn symmetrize_is_the_default_bit_for_bit() {
        type B = Fixed<12, 6>;
        let (x, _) = factor_and_rhs::<12>(12, 33);
        for r in [12, 6] {
            let mut a = B::zeros(r, r);
            for j in 0..r {
                for i in 0..r {
                    a.m[(i, j)] = x[(i, j)] + 0.37 * x[(j, i)];
                }
            }
            let mut default = a.clone();
            crate::linalg::symmetrize_elems::<B>(&mut default);
            B::symmetrize(&mut a);
            assert_eq!(
                a.m.map(f64::to_bits),
                default.m.map(f64::to_bits),
                "{r}x{r}"
            );
        }
    }

    /// With a diagonal factor, the row scalings (the fixed-size one, the generic one and the one
    /// inside `gram_zero_top`) give the substitutions' values (`==`: a zero's sign may differ).
    #[test]
    fn diagonal_solves_equal_the_substitutions() {
        type B = Fixed<12, 6>;
        let (full, rhs) = factor_and_rhs::<12>(6, 9);
        let mut l = <B as LinAlg>::zeros(6, 6);
        for i in 0..6 {
            l.m[(i, i)] = full[(i, i)];
        }
        let mut b = <B as LinAlg>::zeros(6, 12);
        b.m = rhs;
        let mut reference = b.clone();
        chol_solve_fixed::<12, 6, 6>(&l.m, &mut reference.m, 0, 12);
        let mut fixed = b.clone();
        B::chol_solve_diag(&l, &mut fixed);
        let mut generic = b.clone();
        crate::linalg::chol_solve_diag_cols::<B>(&l, &mut generic);
        for j in 0..12 {
            for i in 0..6 {
                let r = reference.m[(i, j)];
                assert!(
                    r != 0.0 && fixed.m[(i, j)] == r && generic.m[(i, j)] == r,
                    "({i}, {j})"
                );
            }
        }
        // D = G H⁻¹ Gᵀ for G = [[0], [g₂]]: both solve routes.
        let mut g = <B as LinAlg>::zeros(12, 6);
        for j in 0..6 {
            for i in 6..12 {
                g.m[(i, j)] = rhs[(i, j)];
            }
        }
        let mut y = <B as LinAlg>::zeros(6, 12);
        crate::linalg::transpose_into::<B>(&mut y, &g);
        let (mut d_diag, mut d_full) = (<B as LinAlg>::zeros(12, 12), <B as LinAlg>::zeros(12, 12));
        let mut y2 = y.clone();
        B::gram_zero_top(&mut d_diag, &l, true, &g, &mut y);
        B::gram_zero_top(&mut d_full, &l, false, &g, &mut y2);
        assert!(d_full.m.iter().any(|&v| v != 0.0));
        assert!(d_diag.m == d_full.m);
        // The zero-top kernel with its block symmetrization: the general route's bits.
        let mut general = <B as LinAlg>::zeros(12, 12);
        let mut y3 = <B as LinAlg>::zeros(6, 12);
        crate::linalg::transpose_into::<B>(&mut y3, &g);
        super::super::structure::gram_zero_top_general::<B>(&mut general, &l, false, &g, &mut y3);
        assert_eq!(d_full.m.map(f64::to_bits), general.m.map(f64::to_bits));
    }
}
