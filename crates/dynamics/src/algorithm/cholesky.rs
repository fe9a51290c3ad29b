//! Cholesky factorisation `M = L L^T` and solves, generic over the scalar, in place.

use crate::error::DynamicsError;
use crate::scalar::Real;
use crate::scalar::re;

/// Relative pivot threshold: a pivot `<= PIVOT_TOL * max_i M_ii` means not positive definite.
pub(crate) const PIVOT_TOL: f64 = 1e-13;

/// Factors the row-major symmetric `a` (`n x n`) in place into its lower Cholesky factor `L`
/// (upper part left unspecified). Errors if a pivot (real part) is not clearly positive.
pub fn cholesky_in_place<S: Real>(a: &mut [S], n: usize) -> Result<(), DynamicsError> {
    if a.len() != n * n {
        return Err(DynamicsError::Dimension {
            what: "matrix",
            expected: n * n,
            got: a.len(),
        });
    }
    let scale = (0..n)
        .map(|i| re(a[i * n + i]).abs())
        .fold(0.0f64, f64::max);
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        let dr = re(d);
        if !(dr.is_finite() && dr > PIVOT_TOL * scale && dr > 0.0) {
            return Err(DynamicsError::SingularMassMatrix {
                pivot: j,
                value: dr,
            });
        }
        let l = d.sqrt();
        a[j * n + j] = l;
        let inv = S::one() / l;
        for i in (j + 1)..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place (`b` becomes `x`) with the factor from [`cholesky_in_place`].
pub fn cholesky_solve_in_place<S: Real>(l: &[S], n: usize, b: &mut [S]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// Solves `L Lᵀ X = B` in place for the row-major `n x w` block `x` (`w = x.len() / n`, many
/// right-hand sides at once), with the row-major lower factor `l` from [`cholesky_in_place`]:
/// forward `x_i = (b_i - Σ_{k<i} l_ik x_k) / l_ii`, then backward
/// `x_i = (y_i - Σ_{k>i} l_ki x_k) / l_ii`, each a whole row at a time (the inner loop runs
/// along the `w` right-hand sides and vectorizes). Per entry the same operations in the same
/// order as [`cholesky_solve_in_place`] on each column, so the same bits.
pub fn cholesky_solve_rows_in_place(l: &[f64], n: usize, x: &mut [f64]) {
    let w = x.len() / n.max(1);
    // The state space of common arms (`[-C | -B | I]`, `w = 3n`, at every knot of a gain
    // schedule): with constant trip counts the loops unroll.
    match (n, w) {
        (6, 18) => solve_block::<6, 18>(l, x),
        (7, 21) => solve_block::<7, 21>(l, x),
        _ => solve_block_dyn(l, n, w, x),
    }
}

#[inline(always)]
fn solve_block<const N: usize, const W: usize>(l: &[f64], x: &mut [f64]) {
    solve_block_dyn(l, N, W, x)
}

#[inline(always)]
fn solve_block_dyn(l: &[f64], n: usize, w: usize, x: &mut [f64]) {
    let (l, x) = (&l[..n * n], &mut x[..n * w]);
    for i in 0..n {
        let (done, rest) = x.split_at_mut(i * w);
        let xi = &mut rest[..w];
        for k in 0..i {
            let lik = l[i * n + k];
            for (a, &b) in xi.iter_mut().zip(&done[k * w..(k + 1) * w]) {
                *a -= lik * b;
            }
        }
        let d = l[i * n + i];
        xi.iter_mut().for_each(|a| *a /= d);
    }
    for i in (0..n).rev() {
        let (head, tail) = x.split_at_mut((i + 1) * w);
        let xi = &mut head[i * w..];
        for k in i + 1..n {
            let lki = l[k * n + i];
            for (a, &b) in xi.iter_mut().zip(&tail[(k - i - 1) * w..(k - i) * w]) {
                *a -= lki * b;
            }
        }
        let d = l[i * n + i];
        xi.iter_mut().for_each(|a| *a /= d);
    }
}

/// [`cholesky_in_place`] for `f64` on row slices (the same operations in the same order, so
/// the same factor; no per-entry bounds checks). `a.len()` must be `n * n` (checked by the
/// callers, which own the buffers).
pub(crate) fn cholesky_f64_in_place(a: &mut [f64], n: usize) -> Result<(), DynamicsError> {
    // Fixed sizes of common arms: with constant trip counts the short inner loops unroll
    // (for n = 6 the loop overhead was most of the ~900 instructions).
    match n {
        6 => factor_rows::<6>(a),
        7 => factor_rows::<7>(a),
        _ => factor_rows_dyn(a, n),
    }
}

/// [`cholesky_f64_solve_in_place`] for a fixed size, see [`cholesky_f64_in_place`].
pub(crate) fn cholesky_f64_solve_in_place(l: &[f64], n: usize, b: &mut [f64]) {
    match n {
        6 => solve_rows::<6>(l, b),
        7 => solve_rows::<7>(l, b),
        _ => solve_rows_dyn(l, n, b),
    }
}

#[inline(always)]
fn factor_rows<const N: usize>(a: &mut [f64]) -> Result<(), DynamicsError> {
    factor_rows_dyn(a, N)
}

#[inline(always)]
fn solve_rows<const N: usize>(l: &[f64], b: &mut [f64]) {
    solve_rows_dyn(l, N, b)
}

#[inline(always)]
fn factor_rows_dyn(a: &mut [f64], n: usize) -> Result<(), DynamicsError> {
    let a = &mut a[..n * n];
    let scale = (0..n).map(|i| a[i * n + i].abs()).fold(0.0f64, f64::max);
    for j in 0..n {
        let (top, rest) = a.split_at_mut((j + 1) * n);
        let rj = &mut top[j * n..];
        let mut d = rj[j];
        for &x in &rj[..j] {
            d -= x * x;
        }
        if !(d.is_finite() && d > PIVOT_TOL * scale && d > 0.0) {
            return Err(DynamicsError::SingularMassMatrix { pivot: j, value: d });
        }
        let l = d.sqrt();
        rj[j] = l;
        let inv = 1.0 / l;
        let rj = &rj[..j];
        for ri in rest.chunks_exact_mut(n) {
            let mut s = ri[j];
            for (x, y) in ri[..j].iter().zip(rj) {
                s -= x * y;
            }
            ri[j] = s * inv;
        }
    }
    Ok(())
}

/// [`cholesky_solve_in_place`] for `f64` on row slices (same operations, same order).
#[inline(always)]
fn solve_rows_dyn(l: &[f64], n: usize, b: &mut [f64]) {
    let l = &l[..n * n];
    let b = &mut b[..n];
    for i in 0..n {
        let row = &l[i * n..i * n + i + 1];
        let mut s = b[i];
        for (x, y) in row[..i].iter().zip(&b[..i]) {
            s -= x * y;
        }
        b[i] = s / row[i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod row_solve_tests {
    use super::*;

    /// The blocked row solve is the column solve, bit for bit: the run-time sizes and the
    /// fixed-size blocks of 6- and 7-joint arms (`3n` right-hand sides).
    #[test]
    fn row_solve_matches_the_column_solve() {
        for (n, w) in [(4, 3), (5, 15), (6, 18), (7, 21), (6, 4)] {
            let a: Vec<f64> = (0..n * n)
                .map(|k| {
                    let (i, j) = (k / n, k % n);
                    if i == j {
                        5.0 + i as f64
                    } else {
                        1.0 / (1.0 + (i + j) as f64)
                    }
                })
                .collect();
            let mut l = a.clone();
            cholesky_in_place(&mut l, n).unwrap();
            let b: Vec<f64> = (0..n * w).map(|k| (k as f64 * 0.37).sin()).collect();
            let mut x = b.clone();
            cholesky_solve_rows_in_place(&l, n, &mut x);
            for j in 0..w {
                let mut col: Vec<f64> = (0..n).map(|i| b[i * w + j]).collect();
                cholesky_solve_in_place(&l, n, &mut col);
                for i in 0..n {
                    assert_eq!(x[i * w + j].to_bits(), col[i].to_bits(), "n {n} ({i}, {j})");
                }
            }
        }
    }
}
