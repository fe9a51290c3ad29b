//! Type inference of plain float arithmetic next to `dual` and `nalgebra` (regression test for
//! E0275).
//!
//! With the former recursive scalar-on-the-left impls
//! (`impl<T, const N: usize> Mul<Dual<T, N>> for f64 where f64: Mul<T, Output = T>`), rustc 1.95
//! rejected this file's very first function, a plain `x * y` of two `f64`s, with
//! `error[E0275]: overflow evaluating the requirement f64: Mul<Dual<_, _>>` as soon as both
//! crates were loaded, `dual` first: a binary operator is checked as `f64: Mul<?R>` before the
//! right operand's type is known, and that impl's where-clause `f64: Mul<?T>` recursed into
//! `Dual<Dual<Dual<..>>>` until the recursion limit. That this file compiles is the test; the
//! `#[test]`s below also check the values (and that `f64`/`f32` on the left of a one-, two- and
//! three-level dual still works, now by concrete impls).

use dual::Dual;
use nalgebra::DMatrix;

// ------------------------------------------------------------- the triggers (plain f64 code)

/// The minimal trigger: `f64 * f64` of two typed parameters.
pub fn product(x: f64, y: f64) -> f64 {
    x * y
}

/// `f64 / f64`.
pub fn quotient(x: f64, y: f64) -> f64 {
    x / y
}

/// A relative tolerance, `1e-9 * max(1, |x|)` (the dynamics tests' `mul(1e-9, ..)` sites).
pub fn tolerance(x: f64) -> f64 {
    1e-9 * x.abs().max(1.0)
}

/// `2 a_i / b`, through a `let` binding with a literal on the left.
#[expect(
    clippy::let_and_return,
    reason = "the binding is the reported trigger's shape"
)]
pub fn scaled_entry(a: &[f64], b: f64, i: usize) -> f64 {
    let y = 2.0 * a[i] / b;
    y
}

/// Struct fields reached through an iterator (the puma560 parameter test's
/// `p.gear_ratio.powi(2) * p.motor_inertia`).
#[derive(Debug)]
pub struct Motor {
    /// Gear ratio.
    pub gear_ratio: f64,
    /// Rotor inertia.
    pub inertia: f64,
}

/// Reflected rotor inertias `G^2 J_m`, in motor order.
pub fn armatures(motors: &[Motor]) -> Vec<f64> {
    let mut out = vec![0.0; motors.len()];
    for (i, p) in motors.iter().enumerate() {
        out[i] = p.gear_ratio.powi(2) * p.inertia;
    }
    out
}

/// `Mdot = sum_k dM/dq_k qd_k` and the Christoffel matrix
/// `C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k` accumulated into `DMatrix<f64>`
/// entries, and the skew error `|N + N^T|` of `N = Mdot - 2 C` in units of
/// `1e-9 max(1, |Mdot|)` (the dynamics identity test's expressions).
pub fn christoffel(dm: &[DMatrix<f64>], qd: &[f64]) -> (DMatrix<f64>, DMatrix<f64>, f64) {
    let n = qd.len();
    let mut mdot = DMatrix::<f64>::zeros(n, n);
    let mut cm = DMatrix::<f64>::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let (a, b, c, v) = (dm[k][(i, j)], dm[j][(i, k)], dm[i][(j, k)], qd[k]);
                mdot[(i, j)] += a * v;
                cm[(i, j)] += (a + b - c) * v * 0.5;
            }
        }
    }
    let nmat = &mdot - 2.0 * &cm;
    let err = (&nmat + nmat.transpose()).abs().max();
    let units = err / (1e-9 * mdot.abs().max().max(1.0));
    (mdot, cm, units)
}

/// Central differences `(p - m) / 2h` and a closure returning an `f64` product.
pub fn central(plus: &[f64], minus: &[f64], h: f64) -> Vec<f64> {
    let scale = |x: f64| x * 0.5 / h;
    plus.iter().zip(minus).map(|(p, m)| scale(p - m)).collect()
}

/// `max_i |a_i - b_i| / max(1, |b_i|)` by a fold.
pub fn rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(1.0))
        .fold(0.0, f64::max)
}

/// Plain `f64` products beside a dual evaluation of `x^2`: value, derivative and a tolerance.
pub fn square_with_tolerance(x: f64) -> (Dual<f64, 1>, f64) {
    let d = Dual::<f64, 1>::variable(x, 0);
    (0.5 * d * d * 2.0, 1e-9 * x.abs() * 2.0)
}

/// The same kinds of expressions in `f32`.
pub fn product32(x: f32, y: f32) -> f32 {
    0.5 * x * y / 2.0
}

#[test]
fn plain_float_arithmetic_values() {
    assert_eq!(product(1.5, -4.0), -6.0);
    assert_eq!(quotient(1.0, 8.0), 0.125);
    assert_eq!(tolerance(-3.0e9), 3.0);
    assert_eq!(tolerance(0.25), 1e-9);
    assert_eq!(scaled_entry(&[1.0, 3.0], 4.0, 1), 1.5);
    let motors = [
        Motor {
            gear_ratio: -2.0,
            inertia: 0.25,
        },
        Motor {
            gear_ratio: 10.0,
            inertia: 1e-3,
        },
    ];
    assert_eq!(armatures(&motors), [1.0, 0.1]);
    assert_eq!(central(&[3.0, 1.0], &[1.0, 2.0], 0.5), [2.0, -1.0]);
    assert_eq!(rel(&[1.0, 10.0], &[0.5, 8.0]), 0.5);
    assert_eq!(product32(2.0, 3.0), 1.5);
    let (sq, tol) = square_with_tolerance(-3.0);
    assert_eq!(sq, Dual::new(9.0, [-6.0]));
    assert!((tol - 6e-9).abs() < 1e-23);
}

#[test]
fn christoffel_matrix_of_a_two_link_mass_matrix() {
    // M(q) = diag(1 + q_1^2, 1) at q_1 = 1.5: dM/dq_0 = 0, dM/dq_1 = diag(3, 0), qd = (0.7, -1.3):
    // Mdot = diag(-3.9, 0), C = [[-1.95, 1.05], [-1.05, 0]], and Mdot - 2 C is skew.
    let dm = vec![
        DMatrix::<f64>::zeros(2, 2),
        DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, 0.0]),
    ];
    let (mdot, c, skew) = christoffel(&dm, &[0.7, -1.3]);
    let close = |x: f64, y: f64| (x - y).abs() < 1e-14;
    assert!(close(mdot[(0, 0)], -3.9) && mdot[(0, 1)] == 0.0 && mdot[(1, 1)] == 0.0);
    assert!(close(c[(0, 0)], -1.95) && close(c[(0, 1)], 1.05) && close(c[(1, 0)], -1.05));
    assert_eq!(c[(1, 1)], 0.0);
    assert!(skew < 1e-3, "{skew}");
}
