//! nalgebra decompositions on (nested) dual numbers: the Cholesky and LU solves of a
//! parameter-dependent SPD system, differentiated to second order by `Dual<Dual<f64, 2>, 2>`,
//! against central finite differences.
#![cfg(feature = "nalgebra")]

use dual::{Dual, Scalar, hyper_variables, variables};
use nalgebra::{Matrix3, RealField, Vector3};
use proptest::prelude::*;

/// A(p) symmetric and strictly diagonally dominant (hence SPD) for |p_i| <= 1, and b(p).
fn system<S: Scalar>([p0, p1]: [S; 2]) -> (Matrix3<S>, Vector3<S>) {
    let c = S::from_real;
    let a01 = p0 * p1;
    let a02 = p0.sin();
    let a12 = c(0.5) * (p1 - p0).tanh();
    let a = Matrix3::new(
        c(4.0) + p0 * p0,
        a01,
        a02,
        a01,
        c(3.0) + p1.cosh(),
        a12,
        a02,
        a12,
        c(5.0) + (p0 * p1 / c(4.0)).exp(),
    );
    let b = Vector3::new(c(1.0) + p0, p1 * p1 - c(0.3), (p0 - c(2.0) * p1).cos());
    (a, b)
}

#[derive(Clone, Copy, Debug)]
enum Method {
    Cholesky,
    Lu,
}

/// x(p) = A(p)⁻¹ b(p) by the chosen decomposition, and φ(p) = b·x.
fn solve<S: Scalar + RealField>(p: [S; 2], m: Method) -> (Vector3<S>, S) {
    let (a, b) = system(p);
    let x = match m {
        Method::Cholesky => a.cholesky().expect("SPD by construction").solve(&b),
        Method::Lu => a.lu().solve(&b).expect("nonsingular by construction"),
    };
    let phi = b.dot(&x);
    (x, phi)
}

/// Checks value, gradient and Hessian of every x_k and of φ against finite differences.
fn check(p: [f64; 2], m: Method) -> Result<(f64, f64), TestCaseError> {
    let (xh, phih) = solve(hyper_variables(p), m);
    let h = 1e-5;
    let mut max_g = 0.0f64;
    let mut max_h = 0.0f64;
    // outputs: x_0, x_1, x_2, φ
    let outs: [Dual<Dual<f64, 2>, 2>; 4] = [xh[0], xh[1], xh[2], phih];
    let (x0, phi0) = solve(p, m);
    for (k, y) in outs.iter().enumerate() {
        let value = if k < 3 { x0[k] } else { phi0 };
        prop_assert!((y.re.re - value).abs() <= 1e-13 * (1.0 + value.abs()));
        for i in 0..2 {
            let (mut pp, mut pm) = (p, p);
            pp[i] += h;
            pm[i] -= h;
            let f = |q: [f64; 2]| {
                let (x, phi) = solve(q, m);
                if k < 3 { x[k] } else { phi }
            };
            let fd = (f(pp) - f(pm)) / (2.0 * h);
            // truncation h² f'''/6 ~ 1e-10, rounding eps/h ~ 1e-11
            let err_g = (y.re.eps[i] - fd).abs();
            prop_assert!(
                err_g <= 1e-8,
                "grad out {k} dir {i}: {} vs fd {fd}",
                y.re.eps[i]
            );
            // the outer dual part carries the same gradient
            prop_assert!((y.eps[i].re - y.re.eps[i]).abs() <= 1e-14 * (1.0 + fd.abs()));
            // Hessian row i by central differences of the dual gradient
            let g = |q: [f64; 2]| {
                let (x, phi) = solve(variables(q), m);
                if k < 3 { x[k].eps } else { phi.eps }
            };
            let (gp, gm) = (g(pp), g(pm));
            for j in 0..2 {
                let fd2 = (gp[j] - gm[j]) / (2.0 * h);
                let err_h = (y.eps[i].eps[j] - fd2).abs();
                prop_assert!(
                    err_h <= 1e-7,
                    "hess out {k} ({i},{j}): {} vs fd {fd2}",
                    y.eps[i].eps[j]
                );
                max_h = max_h.max(err_h);
            }
            max_g = max_g.max(err_g);
        }
        prop_assert!(
            (y.eps[0].eps[1] - y.eps[1].eps[0]).abs() <= 1e-13 * (1.0 + y.eps[0].eps[1].abs())
        );
    }
    Ok((max_g, max_h))
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]
    #[test]
    fn cholesky_solve_second_order(p0 in -1.0f64..1.0, p1 in -1.0f64..1.0) {
        check([p0, p1], Method::Cholesky)?;
    }

    #[test]
    fn lu_solve_second_order(p0 in -1.0f64..1.0, p1 in -1.0f64..1.0) {
        check([p0, p1], Method::Lu)?;
    }
}

#[test]
fn cholesky_and_lu_agree_and_report_fd_error() {
    let mut worst = (0.0f64, 0.0f64);
    for p in [[0.3, -0.7], [-0.9, 0.2], [0.0, 0.0], [1.0, 1.0]] {
        let (ga, ha) = check(p, Method::Cholesky).unwrap();
        let (gb, hb) = check(p, Method::Lu).unwrap();
        worst = (worst.0.max(ga).max(gb), worst.1.max(ha).max(hb));
        let (xc, _) = solve(hyper_variables(p), Method::Cholesky);
        let (xl, _) = solve(hyper_variables(p), Method::Lu);
        for k in 0..3 {
            for i in 0..2 {
                for j in 0..2 {
                    assert!((xc[k].eps[i].eps[j] - xl[k].eps[i].eps[j]).abs() < 1e-12);
                }
            }
        }
    }
    println!(
        "nalgebra solve: max |dual - FD| gradient {:.2e}, Hessian {:.2e}",
        worst.0, worst.1
    );
}

#[test]
fn cholesky_rejects_indefinite_dual_matrix() {
    let m = Matrix3::<Dual<f64, 1>>::from_diagonal(&Vector3::new(
        Dual::variable(1.0, 0),
        Dual::constant(-2.0),
        Dual::constant(3.0),
    ));
    assert!(m.cholesky().is_none());
}

#[test]
fn lu_reports_value_singular_dual_matrix() {
    // value part singular (rank 1), derivative parts arbitrary: no inverse exists
    type D = Dual<Dual<f64, 1>, 1>;
    let v = |a: f64, d: f64| D::new(Dual::new(a, [d]), [Dual::new(d, [0.5])]);
    let m = nalgebra::Matrix2::new(v(1.0, 0.3), v(2.0, -1.0), v(2.0, 0.7), v(4.0, 2.0));
    let lu = m.lu();
    assert!(!lu.is_invertible());
    assert!(
        lu.solve(&nalgebra::Vector2::new(v(1.0, 0.0), v(1.0, 0.0)))
            .is_none()
    );
    // a regular one is fine and its inverse times itself is the identity, derivatives included
    let r = nalgebra::Matrix2::new(v(3.0, 0.3), v(2.0, -1.0), v(2.0, 0.7), v(4.0, 2.0));
    let inv = r.try_inverse().expect("regular");
    let id = r * inv;
    for i in 0..2 {
        for j in 0..2 {
            let e = id[(i, j)];
            let target = if i == j { 1.0 } else { 0.0 };
            assert!((e.re.re - target).abs() < 1e-15);
            assert!(e.re.eps[0].abs() < 1e-15 && e.eps[0].re.abs() < 1e-15);
            assert!(e.eps[0].eps[0].abs() < 1e-14);
        }
    }
}

/// Matrix arithmetic needs only `dual::Scalar` (nalgebra's `Scalar` is a blanket impl and the
/// closed operators come from `NumAssign`); decompositions additionally need `RealField`.
fn quadratic_form<S: Scalar>(q: [S; 2]) -> S {
    let m = nalgebra::Matrix2::new(
        S::from_real(2.0),
        S::from_real(0.5),
        S::from_real(0.5),
        S::from_real(1.0),
    );
    let v = nalgebra::Vector2::new(q[0].sin(), q[1] * q[0]);
    (v.transpose() * m * v)[(0, 0)]
}

#[test]
fn generic_matrix_arithmetic_with_scalar_bound_only() {
    let p = [0.4, -1.1];
    let (v, g, hs) = dual::hessian(quadratic_form, p);
    assert!((v - quadratic_form(p)).abs() < 1e-15);
    let h = 1e-5;
    for i in 0..2 {
        let (mut pp, mut pm) = (p, p);
        pp[i] += h;
        pm[i] -= h;
        let fd = (quadratic_form(pp) - quadratic_form(pm)) / (2.0 * h);
        assert!((g[i] - fd).abs() < 1e-8);
        let (_, gp) = dual::gradient(quadratic_form, pp);
        let (_, gm) = dual::gradient(quadratic_form, pm);
        for j in 0..2 {
            assert!((hs[i][j] - (gp[j] - gm[j]) / (2.0 * h)).abs() < 1e-7);
        }
    }
}

/// Geometry types (rotations, isometries, quaternions) work on nested duals: rotating e_x about
/// z by θ gives (cos θ, sin θ, 0), first derivative (-sin θ, cos θ, 0), second (-cos θ, -sin θ, 0).
#[test]
fn rotations_and_isometries_on_nested_duals() {
    type H1 = Dual<Dual<f64, 1>, 1>;
    let t0 = 0.7f64;
    let [theta] = hyper_variables([t0]);
    let z = nalgebra::Vector3::<H1>::z_axis();
    let ex = nalgebra::Vector3::<H1>::x();
    let r = nalgebra::Rotation3::from_axis_angle(&z, theta);
    let q = nalgebra::UnitQuaternion::from_axis_angle(&z, theta);
    let iso = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(H1::from_real(1.0), H1::from_real(2.0), H1::from_real(3.0)),
        q,
    );
    let expect = [
        [t0.cos(), t0.sin(), 0.0],
        [-t0.sin(), t0.cos(), 0.0],
        [-t0.cos(), -t0.sin(), 0.0],
    ];
    let offsets = [1.0, 2.0, 3.0];
    for (k, v) in [r * ex, q * ex, iso.transform_vector(&ex)]
        .iter()
        .enumerate()
    {
        for i in 0..3 {
            let c = v[i];
            assert!((c.re.re - expect[0][i]).abs() < 1e-15, "{k} {i}");
            assert!((c.re.eps[0] - expect[1][i]).abs() < 1e-15, "{k} {i}");
            assert!((c.eps[0].re - expect[1][i]).abs() < 1e-15, "{k} {i}");
            assert!((c.eps[0].eps[0] - expect[2][i]).abs() < 1e-15, "{k} {i}");
        }
    }
    let p = iso * nalgebra::Point3::from(ex);
    for i in 0..3 {
        assert!((p[i].re.re - (expect[0][i] + offsets[i])).abs() < 1e-15);
        assert!((p[i].eps[0].eps[0] - expect[2][i]).abs() < 1e-15);
    }
    // the angle is recovered with its derivatives
    let back = q.angle();
    assert!((back.re.re - t0).abs() < 1e-14 && (back.re.eps[0] - 1.0).abs() < 1e-12);
}

/// sinc / sinhc with exact derivatives through 0: compared with their analytic first and second
/// derivatives away from 0 (both branches, `|x| < 1/2` series and quotient) and with the Taylor
/// values at 0 (`sinc'' (0) = -1/3`, `sinhc''(0) = 1/3`).
#[test]
fn sinc_and_sinhc_derivatives() {
    use nalgebra::ComplexField;
    for x0 in [-1.3, -0.6, -0.49, -0.2, -1e-3, 0.0, 1e-3, 0.3, 0.51, 2.0] {
        let [x] = hyper_variables([x0]);
        let (s, c) = (f64::sin(x0), f64::cos(x0));
        let (sh, ch) = (f64::sinh(x0), f64::cosh(x0));
        let (f, d1, d2, g, e1, e2) = if x0 == 0.0 {
            (1.0, 0.0, -1.0 / 3.0, 1.0, 0.0, 1.0 / 3.0)
        } else {
            (
                s / x0,
                (x0 * c - s) / (x0 * x0),
                (-x0 * x0 * s - 2.0 * x0 * c + 2.0 * s) / (x0 * x0 * x0),
                sh / x0,
                (x0 * ch - sh) / (x0 * x0),
                (x0 * x0 * sh - 2.0 * x0 * ch + 2.0 * sh) / (x0 * x0 * x0),
            )
        };
        // the closed forms cancel near 0: compare with a tolerance that covers them
        let tol = if x0.abs() < 0.01 { 1e-9 } else { 1e-14 };
        let a = ComplexField::sinc(x);
        let b = ComplexField::sinhc(x);
        assert!((a.re.re - f).abs() < 1e-15, "sinc({x0})");
        assert!(
            (a.re.eps[0] - d1).abs() < tol && (a.eps[0].re - d1).abs() < tol,
            "sinc'({x0})"
        );
        assert!(
            (a.eps[0].eps[0] - d2).abs() < tol,
            "sinc''({x0}) {} vs {d2}",
            a.eps[0].eps[0]
        );
        assert!((b.re.re - g).abs() < 1e-15, "sinhc({x0})");
        assert!((b.re.eps[0] - e1).abs() < tol, "sinhc'({x0})");
        assert!((b.eps[0].eps[0] - e2).abs() < tol, "sinhc''({x0})");
    }
}
