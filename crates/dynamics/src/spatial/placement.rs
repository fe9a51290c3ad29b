//! A constant placement prepared for products with long numbers (the second-order chain
//! pass): snapped entries, and the products of the motion and force transforms.

use super::Transform;
use super::sparse::SNAP;

/// A constant placement `(R, p)` with the entries within `4 eps` of `0` and `+-1`
/// snapped, as `ConstXf` does (DH twists give `cos(pi/2) = 6e-17`), so products by them are
/// skipped or become copies; with the products `R^T [p]x` and `[p]x R` of the motion and force
/// transforms (`v' = R^T v - R^T [p]x w`, `n' = R n + [p]x R f`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Placement {
    /// `R`.
    pub(crate) r: [[f64; 3]; 3],
    /// `R^T`.
    pub(crate) rt: [[f64; 3]; 3],
    /// `-R^T [p]x`.
    pub(crate) neg_rt_px: [[f64; 3]; 3],
    /// `[p]x R`.
    pub(crate) px_r: [[f64; 3]; 3],
}

impl Placement {
    pub(crate) fn new(t: &Transform<f64>) -> Self {
        let snap = |x: f64| {
            if x.abs() <= SNAP {
                0.0
            } else if (x.abs() - 1.0).abs() <= SNAP {
                x.signum()
            } else {
                x
            }
        };
        let mut r = [[0.0; 3]; 3];
        for (row, src) in r.iter_mut().zip(&t.rotation.0) {
            for (x, &y) in row.iter_mut().zip(src) {
                *x = snap(y);
            }
        }
        let mut p = t.translation.0;
        for x in &mut p {
            if x.abs() <= f64::MIN_POSITIVE {
                *x = 0.0;
            }
        }
        let px = [[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]];
        let mut rt = [[0.0; 3]; 3];
        let (mut neg_rt_px, mut px_r) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        for i in 0..3 {
            for j in 0..3 {
                rt[i][j] = r[j][i];
                for k in 0..3 {
                    neg_rt_px[i][j] -= r[k][i] * px[k][j];
                    px_r[i][j] += px[i][k] * r[k][j];
                }
            }
        }
        Placement {
            r,
            rt,
            neg_rt_px,
            px_r,
        }
    }
}
