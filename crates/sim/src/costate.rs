//! The costate of the first-order necessary conditions, paper eq. (19):
//! `lambda_dot = -F(t)^T lambda - L_x(t)`, `lambda(tf) = phi_x + psi_x^T nu`,
//! integrated backward with classical RK4 over the knots (F and L_x linear between knots).
//!
//! Along the nominal of a tracking cost (`L = 1/2 dx^T Q dx + 1/2 dtau^T R dtau`,
//! `phi = 1/2 dx^T H dx` around the desired trajectory, which *is* the nominal) `L_x = 0`,
//! `phi_x = 0` and the nominal satisfies psi, so nu = 0 and lambda = 0 exactly: `sim::gains`
//! then skips the integration (it would return those zeros); data that are not all zero are
//! integrated here.

use nalgebra::{DMatrix, DVector};

/// lambda at every knot, backward from `lambda_f` at the last knot.
/// `f[k]` is F(t_k) (n x n), `lx[k]` is L_x(t_k) (n).
pub fn costate_backward(
    t: &[f64],
    f: &[DMatrix<f64>],
    lx: &[DVector<f64>],
    lambda_f: &DVector<f64>,
) -> Vec<DVector<f64>> {
    let n = lambda_f.len();
    let knots = t.len();
    let mut out = vec![DVector::zeros(n); knots];
    out[knots - 1] = lambda_f.clone();
    let rhs = |fm: &DMatrix<f64>, l: &DVector<f64>, lxv: &DVector<f64>| -(fm.transpose() * l) - lxv;
    for k in (0..knots - 1).rev() {
        // Integrate from t_{k+1} down to t_k: step -h.
        let h = t[k] - t[k + 1];
        let (fa, fb) = (&f[k + 1], &f[k]);
        let fm = (fa + fb) * 0.5;
        let (la, lb) = (&lx[k + 1], &lx[k]);
        let lm = (la + lb) * 0.5;
        let y = &out[k + 1];
        let k1 = rhs(fa, y, la);
        let k2 = rhs(&fm, &(y + &k1 * (0.5 * h)), &lm);
        let k3 = rhs(&fm, &(y + &k2 * (0.5 * h)), &lm);
        let k4 = rhs(fb, &(y + &k3 * h), lb);
        out[k] = y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_costate_matches_closed_form() {
        // lambda' = -a lambda - c, lambda(T) = l_f: lambda(t) = (l_f + c/a) e^{a (T - t)} - c/a.
        let (a, c, lf, big_t) = (0.7, 0.3, 1.5, 2.0);
        let knots = 201;
        let t: Vec<f64> = (0..knots)
            .map(|k| big_t * k as f64 / (knots - 1) as f64)
            .collect();
        let f = vec![DMatrix::from_element(1, 1, a); knots];
        let lx = vec![DVector::from_element(1, c); knots];
        let l = costate_backward(&t, &f, &lx, &DVector::from_element(1, lf));
        let exact = (lf + c / a) * (a * big_t).exp() - c / a;
        assert!(
            (l[0][0] - exact).abs() < 1e-9 * exact.abs(),
            "{} vs {exact}",
            l[0][0]
        );
    }

    #[test]
    fn zero_data_gives_zero_costate() {
        let t = vec![0.0, 0.5, 1.0];
        let f = vec![DMatrix::from_element(2, 2, 3.0); 3];
        let lx = vec![DVector::zeros(2); 3];
        let l = costate_backward(&t, &f, &lx, &DVector::zeros(2));
        assert!(l.iter().all(|v| v.iter().all(|x| *x == 0.0)));
    }
}
