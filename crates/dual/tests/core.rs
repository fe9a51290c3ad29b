//! Smoke tests of the core type: constructors, operators on every side, nesting, `Scalar`.

use dual::{Dual, Scalar};
use num_traits::{FloatConst, One, Zero};

type D2 = Dual<f64, 2>;
type H2 = Dual<Dual<f64, 2>, 2>;

fn generic_poly<S: Scalar>(x: S, y: S) -> S {
    // x^2 y + 3 x - y / 2 + sin(x y)
    x * x * y + S::from_real(3.0) * x - y / S::from_real(2.0) + (x * y).sin()
}

#[test]
fn constructors() {
    let c = D2::constant(1.5);
    assert_eq!(c, Dual::new(1.5, [0.0, 0.0]));
    let v = D2::variable(2.0, 1);
    assert_eq!(v, Dual::new(2.0, [0.0, 1.0]));
    assert_eq!(D2::variable(2.0, 7), D2::constant(2.0));
    assert_eq!(D2::default(), D2::zero());
    assert!(D2::one().is_one());
}

#[test]
fn operators_all_sides() {
    let x = D2::new(3.0, [1.0, 2.0]);
    let y = D2::new(-2.0, [0.5, -1.0]);
    assert_eq!(x + y, D2::new(1.0, [1.5, 1.0]));
    assert_eq!(x - y, D2::new(5.0, [0.5, 3.0]));
    assert_eq!(x * y, D2::new(-6.0, [1.0 * -2.0 + 3.0 * 0.5, -4.0 - 3.0]));
    let q = x / y;
    assert_eq!(q.re, -1.5);
    assert!((q.eps[0] - (1.0 * -2.0 - 3.0 * 0.5) / 4.0).abs() < 1e-15);
    assert_eq!(2.0 + x, x + 2.0);
    assert_eq!(2.0 * x, x * 2.0);
    assert_eq!(2.0 - x, -(x - 2.0));
    let r = 2.0 / x;
    assert!((r.eps[1] - (-2.0 * 2.0 / 9.0)).abs() < 1e-15);
    let m = D2::new(7.5, [1.0, 0.0]) % D2::new(2.0, [0.0, 1.0]);
    assert_eq!(m, D2::new(1.5, [1.0, -3.0]));
    let mut a = x;
    a += y;
    a -= 1.0;
    a *= 2.0;
    a /= y;
    a %= 10.0;
    assert!(a.re.is_finite());
    let s: D2 = [x, y, x].iter().sum();
    assert_eq!(s, x + y + x);
    let p: D2 = [x, y].into_iter().product();
    assert_eq!(p, x * y);
    assert!(x > y);
}

#[test]
fn nested_operators_and_scalar() {
    let x = H2::new(D2::variable(1.0, 0), [D2::constant(1.0), D2::constant(0.0)]);
    let inner = D2::new(2.0, [0.5, 0.0]);
    let ic = H2::constant(inner);
    // inner dual on the left == promoted to a constant nested dual
    assert_eq!(inner + x, ic + x);
    assert_eq!(inner - x, ic - x);
    assert_eq!(inner * x, ic * x);
    assert_eq!(inner / x, ic / x);
    // primitive on either side of a nested dual == promoted constant
    let two = H2::from_real(2.0);
    assert_eq!(2.0 * x, two * x);
    assert_eq!(x * 2.0, x * two);
    assert_eq!(2.0 + x, two + x);
    assert_eq!(x + 2.0, x + two);
    assert_eq!(2.0 - x, two - x);
    assert_eq!(x - 2.0, x - two);
    assert_eq!(2.0 / x, two / x);
    assert_eq!(x / 2.0, x / two);
    let mut y = x;
    y += 1.0;
    y *= 3.0;
    y -= 0.5;
    y /= 4.0;
    assert_eq!(y, (((x + 1.0) * 3.0) - 0.5) / 4.0);
    // f32 on the left
    let z = Dual::<f32, 1>::variable(2.0, 0);
    assert_eq!(3.0f32 * z - 1.0f32, Dual::new(5.0, [3.0]));
    assert_eq!(1.0f32 / z, Dual::new(0.5, [-0.25]));
    let f = generic_poly(x, H2::from_real(0.5));
    assert_eq!(f.to_f64(), generic_poly(1.0, 0.5));
    assert_eq!(H2::PI().to_f64(), core::f64::consts::PI);
    let g = generic_poly(Dual::<f32, 1>::variable(1.0, 0), Dual::from_real(0.5));
    assert!((g.to_f64() - generic_poly(1.0, 0.5)).abs() < 1e-6);
}
