//! In-place Cholesky `H = L Lᵀ` of the leading `n x n` block of a row-major buffer, solved with
//! `dynamics::algorithm::cholesky_solve_in_place` (the same layout): the box QP factors a
//! different principal submatrix (the free controls) each time its active set changes, so a
//! fixed-size nalgebra factor does not fit, and this one allocates nothing. Not
//! `dynamics::algorithm::cholesky_in_place`, which refuses pivots below 1e-13 of the largest
//! diagonal entry (a mass-matrix test); here any positive pivot is a descent direction.

/// Factors the row-major `n x n` matrix in `a` (stride `n`) in place, lower triangle = `L`.
/// Returns `false` if a pivot is not positive (the matrix is not positive definite).
pub(crate) fn factor(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        // L_jj = sqrt(a_jj - sum_k L_jk^2)
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        // NaN fails `d > 0.0` too.
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        // L_ij = (a_ij - sum_k L_ik L_jk) / L_jj
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynamics::algorithm::cholesky_solve_in_place;

    #[test]
    fn solves_a_known_system() {
        // H = [[4, 2], [2, 3]], H y = [2, 1] -> y = [0.5, 0]
        let mut h = [4.0, 2.0, 2.0, 3.0];
        assert!(factor(&mut h, 2));
        let mut b = [2.0, 1.0];
        cholesky_solve_in_place(&h, 2, &mut b);
        assert!((b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15);
    }

    #[test]
    fn refuses_an_indefinite_matrix() {
        let mut h = [1.0, 2.0, 2.0, 1.0];
        assert!(!factor(&mut h, 2));
    }
}
