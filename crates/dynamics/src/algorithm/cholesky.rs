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
