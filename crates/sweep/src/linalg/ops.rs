//! Backend-generic element-wise helpers and a Cholesky factorization/solve, all in place on
//! contiguous columns (no allocation).

use super::LinAlg;
use nalgebra::DMatrix;

pub(crate) fn get<B: LinAlg + ?Sized>(a: &B::Mat, i: usize, j: usize) -> f64 {
    B::col(a, j)[i]
}

pub(crate) fn set<B: LinAlg + ?Sized>(a: &mut B::Mat, i: usize, j: usize, v: f64) {
    B::col_mut(a, j)[i] = v;
}

/// `dst = src`.
pub(crate) fn copy<B: LinAlg>(dst: &mut B::Mat, src: &B::Mat) {
    B::copy(dst, src)
}

/// [`copy`] column by column (the default of [`LinAlg::copy`]).
pub(crate) fn copy_cols<B: LinAlg + ?Sized>(dst: &mut B::Mat, src: &B::Mat) {
    let (_, c) = B::shape(src);
    for j in 0..c {
        B::col_mut(dst, j).copy_from_slice(B::col(src, j));
    }
}

/// `dst = x + alpha k`.
pub(crate) fn add_scaled<B: LinAlg>(dst: &mut B::Mat, x: &B::Mat, alpha: f64, k: &B::Mat) {
    B::add_scaled(dst, x, alpha, k)
}

/// [`add_scaled`] column by column (the default of [`LinAlg::add_scaled`]).
pub(crate) fn add_scaled_cols<B: LinAlg + ?Sized>(
    dst: &mut B::Mat,
    x: &B::Mat,
    alpha: f64,
    k: &B::Mat,
) {
    let (_, c) = B::shape(x);
    for j in 0..c {
        let d = B::col_mut(dst, j);
        for ((di, &xi), &ki) in d.iter_mut().zip(B::col(x, j)).zip(B::col(k, j)) {
            *di = xi + alpha * ki;
        }
    }
}

/// `y += alpha x`.
pub(crate) fn axpy<B: LinAlg>(y: &mut B::Mat, alpha: f64, x: &B::Mat) {
    B::axpy(y, alpha, x)
}

/// [`axpy`] column by column (the default of [`LinAlg::axpy`]).
pub(crate) fn axpy_cols<B: LinAlg + ?Sized>(y: &mut B::Mat, alpha: f64, x: &B::Mat) {
    let (_, c) = B::shape(x);
    for j in 0..c {
        for (yi, &xi) in B::col_mut(y, j).iter_mut().zip(B::col(x, j)) {
            *yi += alpha * xi;
        }
    }
}

/// `a = (a + aᵀ)/2` (square `a`): exact symmetry.
pub(crate) fn symmetrize<B: LinAlg>(a: &mut B::Mat) {
    B::symmetrize(a)
}

/// `a` equals its transpose bit for bit (square `a`; a debug check of the sweep's symmetry).
pub(crate) fn is_symmetric<B: LinAlg>(a: &B::Mat) -> bool {
    let (n, c) = B::shape(a);
    n == c
        && (0..n)
            .all(|j| (0..j).all(|i| get::<B>(a, i, j).to_bits() == get::<B>(a, j, i).to_bits()))
}

/// [`symmetrize`] element by element (the default of [`LinAlg::symmetrize`]).
pub(crate) fn symmetrize_elems<B: LinAlg + ?Sized>(a: &mut B::Mat) {
    let (n, _) = B::shape(a);
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (get::<B>(a, i, j) + get::<B>(a, j, i));
            set::<B>(a, i, j, v);
            set::<B>(a, j, i, v);
        }
    }
}

/// `a += bᵀ + b` where `a` and `b` are square (used for `-(MᵀS) - (MᵀS)ᵀ`).
pub(crate) fn add_sym_part<B: LinAlg>(a: &mut B::Mat, alpha: f64, b: &B::Mat) {
    B::add_sym_part(a, alpha, b)
}

/// [`add_sym_part`] element by element (the default of [`LinAlg::add_sym_part`]).
pub(crate) fn add_sym_part_elems<B: LinAlg + ?Sized>(a: &mut B::Mat, alpha: f64, b: &B::Mat) {
    let (n, _) = B::shape(a);
    for j in 0..n {
        for i in 0..n {
            let v = get::<B>(a, i, j) + alpha * (get::<B>(b, i, j) + get::<B>(b, j, i));
            set::<B>(a, i, j, v);
        }
    }
}

/// `dst = srcᵀ`.
pub(crate) fn transpose_into<B: LinAlg>(dst: &mut B::Mat, src: &B::Mat) {
    B::transpose_into(dst, src)
}

/// [`transpose_into`] element by element (the default of [`LinAlg::transpose_into`]).
pub(crate) fn transpose_into_elems<B: LinAlg + ?Sized>(dst: &mut B::Mat, src: &B::Mat) {
    let (r, c) = B::shape(src);
    for j in 0..c {
        let s = B::col(src, j);
        for i in 0..r {
            set::<B>(dst, j, i, s[i]);
        }
    }
}

/// `dst += srcᵀ` (`dst` of the transposed shape).
pub(crate) fn add_transposed<B: LinAlg>(dst: &mut B::Mat, src: &B::Mat) {
    let (r, c) = B::shape(src);
    for j in 0..c {
        let s = B::col(src, j);
        for i in 0..r {
            let v = get::<B>(dst, j, i) + s[i];
            set::<B>(dst, j, i, v);
        }
    }
}

/// `y += a₁k₁ + a₂k₂ + a₃k₃ + a₄k₄`, the four terms added in that order (the RK4 update).
pub(crate) fn axpy4<B: LinAlg>(y: &mut B::Mat, a: [f64; 4], k: [&B::Mat; 4]) {
    B::axpy4(y, a, k)
}

/// Max |entry|, or NaN if any entry is non-finite.
pub(crate) fn max_abs<B: LinAlg>(a: &B::Mat) -> f64 {
    // For f64 without its sign bit the bit patterns order as the magnitudes, and every
    // non-finite value (inf, NaN) lies at or above the exponent mask: one branch-free integer
    // max over the entries (this runs after every RK4 step and every discrete step), in four
    // independent lanes so that the compare-and-select chains overlap; the patterns stay below
    // 2^63, so signed and unsigned order agree.
    const SIGN: u64 = 1 << 63;
    const EXP: u64 = 0x7ff0_0000_0000_0000;
    let magnitude = |v: &f64| (v.to_bits() & !SIGN) as i64;
    let (_, c) = B::shape(a);
    let mut lanes = [0_i64; 4];
    for j in 0..c {
        let col = B::col(a, j);
        let mut quads = col.chunks_exact(4);
        for q in &mut quads {
            for (top, v) in lanes.iter_mut().zip(q) {
                *top = (*top).max(magnitude(v));
            }
        }
        for (top, v) in lanes.iter_mut().zip(quads.remainder()) {
            *top = (*top).max(magnitude(v));
        }
    }
    let top = lanes.into_iter().fold(0, i64::max) as u64;
    if top >= EXP {
        f64::NAN
    } else {
        f64::from_bits(top)
    }
}

/// `‖T a T⁻¹‖₁` for the diagonal `T = diag(d)` of `scale = [d, 1 / d]` (`2 n` numbers): a bound
/// on the spectral radius of the square `a` for any such `T`, tightest where `T` balances `a`
/// ([`balance`]).
pub(crate) fn scaled_norm1<B: LinAlg>(a: &B::Mat, scale: &[f64]) -> f64 {
    let (n, _) = B::shape(a);
    let (d, e) = scale[..2 * n].split_at(n);
    (0..n)
        .map(|j| {
            e[j] * B::col(a, j)
                .iter()
                .zip(d)
                .map(|(v, di)| v.abs() * di)
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// `sweeps` passes of Osborne's balancing of the square `a` on the scale vector
/// `scale = [d, 1 / d]` of [`scaled_norm1`], from the `T` it holds: each index in turn gets equal
/// off-diagonal row and column sums of `|T a T⁻¹|`. Done on `T` (a pass costs `2 n²`
/// multiply-adds and `n` square roots) rather than on the entries; the balanced bound does not
/// grow when a state is measured in other units.
pub(crate) fn balance<B: LinAlg>(a: &B::Mat, scale: &mut [f64], sweeps: usize) {
    let (n, _) = B::shape(a);
    let (d, e) = scale[..2 * n].split_at_mut(n);
    for _ in 0..sweeps {
        for i in 0..n {
            let col = B::col(a, i);
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += col[j].abs() * d[j];
                r += B::col(a, j)[i].abs() * e[j];
            }
            let (c, r) = (c * e[i], r * d[i]);
            if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
                continue;
            }
            // Column `i` times `f`, row `i` over `f`.
            e[i] *= (r / c).sqrt();
            d[i] = 1.0 / e[i];
        }
    }
}

/// `dst = src` from an nalgebra matrix of the same shape.
pub(crate) fn load<B: LinAlg>(dst: &mut B::Mat, src: &DMatrix<f64>) {
    debug_assert_eq!(B::shape(dst), src.shape());
    B::load_packed(dst, src.as_slice())
}

/// [`LinAlg::load_packed`] column by column (the default).
pub(crate) fn load_packed_cols<B: LinAlg + ?Sized>(dst: &mut B::Mat, src: &[f64]) {
    let (r, c) = B::shape(dst);
    for (j, s) in src.chunks_exact(r.max(1)).take(c).enumerate() {
        B::col_mut(dst, j).copy_from_slice(s);
    }
}

/// `dst = srcᵀ` from an nalgebra matrix.
pub(crate) fn load_transposed<B: LinAlg>(dst: &mut B::Mat, src: &DMatrix<f64>) {
    debug_assert_eq!(B::shape(dst), (src.ncols(), src.nrows()));
    B::load_packed_transposed(dst, src.as_slice())
}

/// [`LinAlg::load_packed_transposed`] element by element (the default): `dst(i, j) =
/// src[i·c + j]` for `dst` of shape `r × c` (column `i` of the `c × r` source is row `i`).
pub(crate) fn load_packed_transposed_elems<B: LinAlg + ?Sized>(dst: &mut B::Mat, src: &[f64]) {
    let (r, c) = B::shape(dst);
    for j in 0..c {
        for (i, d) in B::col_mut(dst, j).iter_mut().enumerate().take(r) {
            *d = src[i * c + j];
        }
    }
}

/// Copies `src` into an nalgebra matrix of the same shape.
pub(crate) fn store<B: LinAlg>(src: &B::Mat, dst: &mut DMatrix<f64>) {
    debug_assert_eq!(B::shape(src), dst.shape());
    B::store_packed(src, dst.as_mut_slice())
}

/// [`LinAlg::store_packed`] column by column (the default).
pub(crate) fn store_packed_cols<B: LinAlg + ?Sized>(src: &B::Mat, dst: &mut [f64]) {
    let (r, c) = B::shape(src);
    for (j, d) in dst.chunks_exact_mut(r.max(1)).take(c).enumerate() {
        d.copy_from_slice(B::col(src, j));
    }
}

/// Storage for a transpose handed to [`LinAlg::mul_tn_given`]: `r x c` where the backend reads
/// it ([`LinAlg::USES_GIVEN_TRANSPOSE`]), else empty (it is never formed nor read).
pub(crate) fn given_transpose_zeros<B: LinAlg>(r: usize, c: usize) -> B::Mat {
    if B::USES_GIVEN_TRANSPOSE {
        B::zeros(r, c)
    } else {
        B::zeros(0, 0)
    }
}

/// `a = s a` element-wise.
pub(crate) fn scale<B: LinAlg>(a: &mut B::Mat, s: f64) {
    B::scale(a, s)
}

/// [`LinAlg::scale`] column by column (the default).
pub(crate) fn scale_cols<B: LinAlg + ?Sized>(a: &mut B::Mat, s: f64) {
    let (_, c) = B::shape(a);
    for j in 0..c {
        for v in B::col_mut(a, j) {
            *v *= s;
        }
    }
}

/// In-place lower Cholesky `a = L Lᵀ` (reads the lower triangle, zeroes the strict upper one).
/// Returns the reciprocal-condition estimate `min_k L_kk² / a_kk`, or `None` if a pivot is not
/// positive and finite.
///
/// `L_kk² / a_kk` is the share of `a_kk` not explained by the variables before `k` (the pivot
/// of the Jacobi-scaled matrix `D^-1/2 a D^-1/2`, `D = diag(a)`), in (0, 1], 0 exactly when
/// column `k` depends on the earlier ones. Unlike `(min Lᵢᵢ / max Lᵢᵢ)²` it does not change when
/// a state is measured in other units: a sweep's `P` near `t_f` has blocks of order
/// `(t_f - t)³ A⁻²` and `(t_f - t) A⁻²` (positions, velocities; `A` the mass matrix), a diagonal
/// spread of 1e-6 per millisecond and the square of the inertia spread, which says nothing
/// about singularity, and Cholesky's accuracy depends on the scaled matrix only.
pub(crate) fn cholesky<B: LinAlg>(a: &mut B::Mat) -> Option<f64> {
    B::cholesky(a)
}

/// [`cholesky`] on columns (the default of [`LinAlg::cholesky`]).
pub(crate) fn cholesky_cols<B: LinAlg + ?Sized>(a: &mut B::Mat) -> Option<f64> {
    let (n, _) = B::shape(a);
    let mut rc = 1.0_f64;
    for k in 0..n {
        // Column k is untouched before step k: its diagonal is still a_kk.
        let akk = get::<B>(a, k, k);
        // Left-looking on column k: a[k.., k] -= sum_{j<k} L[k.., j] L[k, j].
        for j in 0..k {
            let lkj = get::<B>(a, k, j);
            if lkj != 0.0 {
                for i in k..n {
                    let v = get::<B>(a, i, k) - get::<B>(a, i, j) * lkj;
                    set::<B>(a, i, k, v);
                }
            }
        }
        let d = get::<B>(a, k, k);
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        rc = rc.min(d / akk);
        let l = d.sqrt();
        let col = B::col_mut(a, k);
        col[k] = l;
        for v in &mut col[k + 1..] {
            *v /= l;
        }
        for v in &mut col[..k] {
            *v = 0.0;
        }
    }
    Some(rc)
}

/// Solves `L Lᵀ X = B` in place (`b` becomes `X`), `l` from [`cholesky`].
pub(crate) fn chol_solve<B: LinAlg>(l: &B::Mat, b: &mut B::Mat) {
    B::chol_solve(l, b)
}

/// [`chol_solve`] column by column on slices (the default of [`LinAlg::chol_solve`]).
pub(crate) fn chol_solve_cols<B: LinAlg + ?Sized>(l: &B::Mat, b: &mut B::Mat) {
    let (n, _) = B::shape(l);
    let (_, c) = B::shape(b);
    for j in 0..c {
        let x = B::col_mut(b, j);
        // Forward: L y = b.
        for k in 0..n {
            let lk = B::col(l, k);
            // Times the reciprocal: off the chain of dependent substitutions, a division
            // would sit on it.
            let xk = x[k] * (1.0 / lk[k]);
            x[k] = xk;
            for i in k + 1..n {
                x[i] -= lk[i] * xk;
            }
        }
        // Backward: Lᵀ x = y.
        for i in (0..n).rev() {
            let li = B::col(l, i);
            let mut s = x[i];
            for k in i + 1..n {
                s -= li[k] * x[k];
            }
            x[i] = s * (1.0 / li[i]);
        }
    }
}

/// [`chol_solve`] for a diagonal factor `l` (a diagonal `H_ττ`, e.g. a tracking cost's input
/// weights): each entry times the reciprocal pivot twice, what the substitutions compute on a
/// diagonal factor less their subtractions of zero products (the same values; only a zero's
/// sign may differ), with no chain from one row to the next.
pub(crate) fn chol_solve_diag_cols<B: LinAlg + ?Sized>(l: &B::Mat, b: &mut B::Mat) {
    let (n, _) = B::shape(l);
    let (_, c) = B::shape(b);
    for j in 0..c {
        let x = B::col_mut(b, j);
        for (i, v) in x.iter_mut().enumerate().take(n) {
            let inv = 1.0 / B::col(l, i)[i];
            *v = *v * inv * inv;
        }
    }
}

/// `b = L⁻ᵀL⁻¹ b` for the Cholesky factor `l`, diagonal when `diag` (then by row scaling,
/// [`LinAlg::chol_solve_diag`]).
pub(crate) fn solve_factor<B: LinAlg + ?Sized>(l: &B::Mat, diag: bool, b: &mut B::Mat) {
    if diag {
        B::chol_solve_diag(l, b);
    } else {
        B::chol_solve(l, b);
    }
}

/// The default of [`LinAlg::mul_tn_symmetric`]: the general product, then symmetrized.
pub(crate) fn mul_tn_symmetric_general<B: LinAlg + ?Sized>(
    c: &mut B::Mat,
    acc: bool,
    alpha: f64,
    a: &B::Mat,
    b: &B::Mat,
) {
    B::mul(c, acc, alpha, a, true, b);
    B::symmetrize(c);
}

/// The default of [`LinAlg::sym_part_axpy`]: the transpose, plus `b`, plus `beta d`.
pub(crate) fn sym_part_axpy_general<B: LinAlg + ?Sized>(
    dst: &mut B::Mat,
    b: &B::Mat,
    beta: f64,
    d: &B::Mat,
) {
    B::transpose_into(dst, b);
    B::axpy(dst, 1.0, b);
    B::axpy(dst, beta, d);
}

/// `true` when the square `a` has no nonzero entry off its diagonal (checked once per stage, so
/// a diagonal weight, e.g. a tracking cost `Q = diag(q)`, is applied by scaling instead of a
/// dense product).
pub(crate) fn is_diagonal<B: LinAlg>(a: &B::Mat) -> bool {
    let (_, c) = B::shape(a);
    (0..c).all(|j| {
        B::col(a, j)
            .iter()
            .enumerate()
            .all(|(i, &v)| i == j || v == 0.0)
    })
}

/// `out = a · diag(d)` (column `j` of `a` times `d_jj`), for a diagonal `d`: the same products as
/// the dense `a d` with the zero terms left out, so the same values up to the sign of zeros.
pub(crate) fn mul_diag_right<B: LinAlg>(out: &mut B::Mat, a: &B::Mat, d: &B::Mat) {
    B::mul_diag_right(out, a, d)
}

/// [`mul_diag_right`] column by column (the default of [`LinAlg::mul_diag_right`]).
pub(crate) fn mul_diag_right_cols<B: LinAlg + ?Sized>(out: &mut B::Mat, a: &B::Mat, d: &B::Mat) {
    let (_, c) = B::shape(a);
    for j in 0..c {
        let djj = B::col(d, j)[j];
        for (o, &v) in B::col_mut(out, j).iter_mut().zip(B::col(a, j)) {
            *o = v * djj;
        }
    }
}

/// `out = diag(d) · a` (row `i` of `a` times `d_ii`), for a diagonal `d` (see
/// [`mul_diag_right`]).
pub(crate) fn mul_diag_left<B: LinAlg>(out: &mut B::Mat, d: &B::Mat, a: &B::Mat) {
    B::mul_diag_left(out, d, a)
}

/// [`mul_diag_left`] column by column (the default of [`LinAlg::mul_diag_left`]).
pub(crate) fn mul_diag_left_cols<B: LinAlg + ?Sized>(out: &mut B::Mat, d: &B::Mat, a: &B::Mat) {
    let (_, c) = B::shape(a);
    for j in 0..c {
        let col = B::col_mut(out, j);
        for (i, (o, &v)) in col.iter_mut().zip(B::col(a, j)).enumerate() {
            *o = B::col(d, i)[i] * v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::Faer;

    #[test]
    fn max_abs_is_the_largest_magnitude_or_nan_for_any_non_finite_entry() {
        let tiny = f64::from_bits(1); // the smallest subnormal
        let cases: [(&[f64], f64); 6] = [
            (&[0.0, -0.0, 0.0, -0.0], 0.0),
            (&[1.5, -2.5, 0.25, -0.0], 2.5),
            (&[tiny, -tiny, 0.0, 0.0], tiny),
            (&[-f64::MAX, 1.0, 2.0, 3.0], f64::MAX),
            (&[1.0, f64::INFINITY, 2.0, 3.0], f64::NAN),
            (&[1.0, 2.0, f64::NAN, -f64::INFINITY], f64::NAN),
        ];
        for (vals, expected) in cases {
            let mut a = Faer::zeros(2, 2);
            load::<Faer>(&mut a, &DMatrix::from_column_slice(2, 2, vals));
            let got = max_abs::<Faer>(&a);
            if expected.is_nan() {
                assert!(got.is_nan(), "{vals:?}: {got}");
            } else {
                assert_eq!(got.to_bits(), expected.to_bits(), "{vals:?}");
            }
        }
    }
}
