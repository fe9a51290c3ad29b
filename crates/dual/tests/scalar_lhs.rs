//! A primitive (`f64`, `f32`) on the left of a one-, two- and three-level dual: every operator
//! equals the promoted constant's, and third derivatives through triple duals are exact.

use dual::{Dual, Scalar};

type D1 = Dual<f64, 1>;
type H1 = Dual<Dual<f64, 1>, 1>;
type T1 = Dual<Dual<Dual<f64, 1>, 1>, 1>;
type T32 = Dual<Dual<Dual<f32, 1>, 1>, 1>;

/// A one-direction seed `x0 + ε` at every level of `Dual<..Dual<S, 1>.., 1>`.
fn seed3(x0: f64) -> T1 {
    let d = D1::variable(x0, 0);
    let h = H1::new(d, [D1::constant(1.0)]);
    T1::new(h, [H1::constant(D1::constant(1.0))])
}

/// Largest absolute part of a two-level dual.
fn max_abs2(d: H1) -> f64 {
    let parts = [d.re.re, d.re.eps[0], d.eps[0].re, d.eps[0].eps[0]];
    parts.iter().fold(0.0, |m, p| p.abs().max(m))
}

/// Largest absolute part of a three-level dual.
fn max_abs3(d: T1) -> f64 {
    max_abs2(d.re).max(max_abs2(d.eps[0]))
}

/// The third derivative of the triple dual's seeded function.
fn third(y: T1) -> f64 {
    y.eps[0].eps[0].eps[0]
}

#[test]
fn f64_on_the_left_matches_promoted_constants_at_every_level() {
    let x1 = D1::new(1.25, [0.5]);
    let c1 = D1::constant(3.0);
    assert_eq!(3.0 + x1, c1 + x1);
    assert_eq!(3.0 - x1, c1 - x1);
    assert_eq!(3.0 * x1, c1 * x1);
    assert_eq!(3.0 / x1, c1 / x1);
    assert_eq!(3.0 % x1, c1 % x1);

    let x2 = H1::new(D1::new(1.25, [0.5]), [D1::new(-0.75, [2.0])]);
    let c2 = H1::from_real(3.0);
    assert_eq!(3.0 + x2, c2 + x2);
    assert_eq!(3.0 - x2, c2 - x2);
    assert_eq!(3.0 * x2, c2 * x2);
    // the same formula `s (1/b)` as the dual quotient's `(a - q b) / b` up to rounding
    assert!(max_abs2(3.0 / x2 - c2 / x2) < 1e-14);
    assert_eq!(3.0 % x2, c2 % x2);

    let x3 = seed3(1.25);
    let c3 = T1::from_real(3.0);
    assert_eq!(3.0 + x3, c3 + x3);
    assert_eq!(3.0 - x3, c3 - x3);
    assert_eq!(3.0 * x3, c3 * x3);
    assert!(max_abs3(3.0 / x3 - c3 / x3) < 1e-13);
    assert_eq!(3.0 % x3, c3 % x3);
}

#[test]
fn f64_on_the_left_third_derivatives() {
    let x0 = 1.25f64;
    let x = seed3(x0);
    // (2 / x)''' = -12 / x^4
    let d = third(2.0 / x);
    assert!((d + 12.0 / x0.powi(4)).abs() < 1e-12, "{d}");
    // (2 x^3)''' = 12, (1 - x^3)''' = -6, (0.5 + x^3)''' = 6
    let cube = x * x * x;
    assert!((third(2.0 * cube) - 12.0).abs() < 1e-12);
    assert!((third(1.0 - cube) + 6.0).abs() < 1e-12);
    assert!((third(0.5 + cube) - 6.0).abs() < 1e-12);
    // 7 % x = 7 - 5 x near x0 = 1.25 (q = 5): linear, value 0.75, first derivative -5
    let r = 7.0 % x;
    assert!((r.to_f64() - 0.75).abs() < 1e-12);
    assert_eq!(r.eps[0].re.re, -5.0);
    assert_eq!(third(r), 0.0);
    // the primitive on the right of a triple dual
    assert_eq!(x * 2.0, x * T1::from_real(2.0));
    assert_eq!(x / 2.0, x / T1::from_real(2.0));
    assert_eq!(x + 2.0, x + T1::from_real(2.0));
    assert_eq!(x - 2.0, x - T1::from_real(2.0));
}

#[test]
fn f32_on_the_left_at_every_level() {
    let x1 = Dual::<f32, 1>::variable(2.0, 0);
    assert_eq!(1.0f32 / x1, Dual::new(0.5, [-0.25]));
    assert_eq!(3.0f32 * x1 - 1.0f32, Dual::new(5.0, [3.0]));
    assert_eq!(1.0f32 - x1, Dual::new(-1.0, [-1.0]));
    assert_eq!(1.0f32 + x1, Dual::new(3.0, [1.0]));
    assert_eq!(5.0f32 % x1, Dual::new(1.0, [-2.0]));

    let x2 = Dual::<Dual<f32, 1>, 1>::new(x1, [Dual::constant(1.0)]);
    let y2 = 1.0f32 / x2; // (1/x)'' = 2 / x^3 = 0.25
    assert_eq!(y2.eps[0].eps[0], 0.25);
    assert_eq!((2.0f32 * x2).eps[0].re, 2.0);

    let x3 = T32::new(x2, [Dual::constant(Dual::constant(1.0))]);
    let y3 = 1.0f32 / x3; // (1/x)''' = -6 / x^4 = -0.375
    assert_eq!(y3.eps[0].eps[0].eps[0], -0.375);
    assert_eq!(3.0f32 + x3, T32::from_real(3.0) + x3);
    assert_eq!(3.0f32 - x3, T32::from_real(3.0) - x3);
    assert_eq!(3.0f32 * x3, T32::from_real(3.0) * x3);
    assert_eq!(3.0f32 % x3, T32::from_real(3.0) % x3);
}
