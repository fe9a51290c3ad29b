//! Edge points: zero, negative arguments, domain boundaries (NaN where the real function is NaN,
//! with NaN derivatives), and the documented derivative conventions at kinks.

use dual::{Dual, Scalar};
use num_traits::{Float, FloatConst, FromPrimitive, Num, NumCast, One, Signed, ToPrimitive, Zero};

type D = Dual<f64, 2>;
type H = Dual<Dual<f64, 1>, 1>;

/// x seeded along direction 0; direction 1 unseeded.
fn x(v: f64) -> D {
    D::variable(v, 0)
}

fn hyper(v: f64) -> H {
    dual::hyper_variables([v])[0]
}

fn all_nan(d: D) -> bool {
    d.re.is_nan() && d.eps.iter().all(|e| e.is_nan())
}

#[test]
fn nan_exactly_where_the_real_function_is_nan() {
    for (name, d) in [
        ("sqrt(-1)", x(-1.0).sqrt()),
        ("ln(-1)", x(-1.0).ln()),
        ("log2(-1)", x(-1.0).log2()),
        ("log10(-1)", x(-1.0).log10()),
        ("ln_1p(-2)", x(-2.0).ln_1p()),
        ("asin(1.5)", x(1.5).asin()),
        ("acos(-1.5)", x(-1.5).acos()),
        ("acosh(0.5)", x(0.5).acosh()),
        ("atanh(2)", x(2.0).atanh()),
        ("powf(-2, 0.5)", x(-2.0).powf(D::constant(0.5))),
        ("log(-1, 2)", x(-1.0).log(D::constant(2.0))),
        ("sin(NaN)", x(f64::NAN).sin()),
        ("sin(inf)", x(f64::INFINITY).sin()),
    ] {
        assert!(all_nan(d), "{name}: {d:?}");
    }
    // inside the domain nothing is NaN, also for negative arguments
    for d in [
        x(-8.0).cbrt(),
        x(-2.0).powi(3),
        x(-2.0).powf(D::constant(3.0)),
        x(-0.5).asin(),
        x(-0.5).atanh(),
        x(-3.0).asinh(),
        x(-0.5).ln_1p(),
        x(-2.0).exp_m1(),
        x(-2.0).abs(),
        x(-2.0).recip(),
    ] {
        assert!(!d.re.is_nan() && d.eps.iter().all(|e| !e.is_nan()), "{d:?}");
    }
    let c = x(-8.0).cbrt();
    assert_eq!(c.re, -2.0);
    assert!((c.eps[0] - 1.0 / 12.0).abs() < 1e-16);
    assert_eq!(x(-2.0).powf(D::constant(3.0)), D::new(-8.0, [12.0, 0.0]));
    assert_eq!(x(-2.0).powi(3), D::new(-8.0, [12.0, 0.0]));
}

#[test]
fn infinite_slopes_at_domain_boundaries() {
    // seeded direction gets ±inf, an unseeded one 0·inf = NaN (documented)
    let s = x(0.0).sqrt();
    assert_eq!(s.re, 0.0);
    assert_eq!(s.eps[0], f64::INFINITY);
    assert!(s.eps[1].is_nan());
    assert_eq!(x(0.0).cbrt().eps[0], f64::INFINITY);
    assert_eq!(x(1.0).asin().eps[0], f64::INFINITY);
    assert_eq!(x(-1.0).acos().eps[0], f64::NEG_INFINITY);
    assert_eq!(x(1.0).acosh().eps[0], f64::INFINITY);
    let a = x(1.0).atanh();
    assert_eq!((a.re, a.eps[0]), (f64::INFINITY, f64::INFINITY));
    let l = x(0.0).ln();
    assert_eq!((l.re, l.eps[0]), (f64::NEG_INFINITY, f64::INFINITY));
    let l1 = x(-1.0).ln_1p();
    assert_eq!((l1.re, l1.eps[0]), (f64::NEG_INFINITY, f64::INFINITY));
    let r = x(0.0).recip();
    assert_eq!((r.re, r.eps[0]), (f64::INFINITY, f64::NEG_INFINITY));
    assert_eq!(x(0.0).powf(D::constant(0.5)).eps[0], f64::INFINITY);
}

#[test]
fn kinks_and_piecewise_constant_functions() {
    // abs: derivative sign(x), 0 at ±0; second derivative 0
    assert_eq!(x(0.0).abs(), D::constant(0.0));
    assert_eq!(x(-0.0).abs(), D::constant(0.0));
    assert_eq!(x(-2.0).abs(), D::new(2.0, [-1.0, 0.0]));
    assert_eq!(x(2.0).abs(), D::new(2.0, [1.0, 0.0]));
    let ha = hyper(0.0).abs();
    assert_eq!((ha.re.eps[0], ha.eps[0].eps[0]), (0.0, 0.0));
    // Signed::abs is the same function
    assert_eq!(Signed::abs(&x(-3.0)), x(-3.0).abs());
    // piecewise constant: zero derivative, also exactly at the jumps
    for v in [-1.0, -0.5, 0.0, 0.5, 2.0, 2.5] {
        for d in [
            x(v).floor(),
            x(v).ceil(),
            x(v).round(),
            x(v).trunc(),
            x(v).signum(),
        ] {
            assert_eq!(d.eps, [0.0, 0.0], "at {v}");
        }
        assert_eq!(x(v).fract().eps, [1.0, 0.0]);
    }
    assert_eq!(x(2.5).round().re, 3.0);
    assert_eq!(x(0.0).signum().re, 1.0);
    assert_eq!(x(-0.0).signum().re, -1.0);
    // min/max: a tie returns self (its derivatives); NaN is ignored
    let (a, b) = (D::new(1.0, [1.0, 0.0]), D::new(1.0, [0.0, 1.0]));
    assert_eq!(a.max(b), a);
    assert_eq!(b.max(a), b);
    assert_eq!(a.min(b), a);
    assert_eq!(D::nan().max(a), a);
    assert_eq!(a.min(D::nan()), a);
    assert_eq!(a.max(D::new(2.0, [0.0, 1.0])).eps, [0.0, 1.0]);
    // clamp (num-traits default through comparisons of values)
    assert_eq!(
        x(5.0).clamp(D::constant(0.0), D::constant(1.0)),
        D::constant(1.0)
    );
    #[allow(deprecated)]
    let sub = Float::abs_sub(a, D::constant(1.0));
    assert_eq!(sub, D::zero());
    assert_eq!(
        Signed::abs_sub(&x(3.0), &D::constant(1.0)),
        D::new(2.0, [1.0, 0.0])
    );
    // powi(0) and powf(x, 0) are the constant 1 even at 0
    assert_eq!(x(0.0).powi(0), D::one());
    assert_eq!(x(0.0).powf(D::zero()), D::one());
    assert_eq!(x(0.0).powi(1), x(0.0));
    assert_eq!(x(0.0).powf(D::constant(2.0)), D::zero());
    // dual exponent at x = 0: ∂/∂n taken as the limit 0
    let p = D::constant(0.0).powf(D::variable(2.0, 1));
    assert_eq!(p, D::zero());
    // hypot and atan2 at the origin: no derivative (NaN), value 0
    let hy = x(0.0).hypot(D::variable(0.0, 1));
    assert_eq!(hy.re, 0.0);
    assert!(hy.eps.iter().all(|e| e.is_nan()));
    let at = x(0.0).atan2(D::variable(0.0, 1));
    assert_eq!(at.re, 0.0);
    assert!(at.eps.iter().all(|e| e.is_nan()));
    // remainder: one-sided derivative a' - trunc(a/b) b'
    let r = D::new(7.0, [1.0, 0.0]) % D::new(2.0, [0.0, 1.0]);
    assert_eq!(r, D::new(1.0, [1.0, -3.0]));
    let r2 = D::new(-7.0, [1.0, 0.0]) % D::new(2.0, [0.0, 1.0]);
    assert_eq!(r2, D::new(-1.0, [1.0, 3.0]));
    assert_eq!(7.0 % D::new(2.0, [0.0, 1.0]), D::new(1.0, [0.0, -3.0]));
    // copysign
    assert_eq!(
        x(2.0).copysign(D::constant(-1.0)),
        D::new(-2.0, [-1.0, 0.0])
    );
}

#[test]
fn predicates_and_constants_use_the_value() {
    let d = D::new(1.0, [f64::NAN, f64::INFINITY]);
    assert!(!d.is_nan() && d.is_finite() && !d.is_infinite() && d.is_normal());
    assert!(D::nan().is_nan() && D::infinity().is_infinite());
    assert!(D::neg_zero().is_sign_negative() && D::zero().is_sign_positive());
    assert_eq!(D::epsilon().re, f64::EPSILON);
    assert_eq!(D::max_value().re, f64::MAX);
    assert_eq!(D::min_positive_value().re, f64::MIN_POSITIVE);
    assert_eq!(d.integer_decode(), 1.0f64.integer_decode());
    assert_eq!(D::PI().re, f64::PI());
    assert_eq!(D::TAU().re, f64::TAU());
    assert_eq!(D::LOG2_10().re, f64::LOG2_10());
    assert!(Signed::is_negative(&x(-1.0)) && Signed::is_positive(&x(1.0)));
    assert!(x(1.0) < x(2.0) && x(1.0) == x(1.0) && D::new(1.0, [0.0, 0.0]) != x(1.0));
    assert_eq!(
        x(1.0).partial_cmp(&D::constant(1.0)),
        Some(core::cmp::Ordering::Equal)
    );
}

#[test]
fn conversions() {
    let d: D = NumCast::from(3i32).unwrap();
    assert_eq!(d, D::constant(3.0));
    assert_eq!(<D as FromPrimitive>::from_u64(7), Some(D::constant(7.0)));
    assert_eq!(<D as FromPrimitive>::from_f32(0.5), Some(D::constant(0.5)));
    assert_eq!(x(2.7).to_i64(), Some(2));
    assert_eq!(ToPrimitive::to_f64(&x(2.5)), Some(2.5));
    assert_eq!(D::from_str_radix("1.5", 10).ok(), Some(D::constant(1.5)));
    assert!(D::from_str_radix("nope", 10).is_err());
    assert_eq!(<D as From<f64>>::from(2.0), D::constant(2.0));
    // Scalar over nesting
    let h = Dual::<Dual<f32, 2>, 3>::from_real(1.25);
    assert_eq!(h.to_f64(), 1.25);
    assert!(h.eps.iter().all(|e| *e == Dual::zero()));
    assert_eq!(<H as Scalar>::from_f64(-2.0).to_f64(), -2.0);
    assert_eq!(hyper(3.0).to_f64(), 3.0);
    assert!(D::constant(1.0).is_constant() && !x(1.0).is_constant());
    // is_zero tests the value (a zero divisor); == compares everything
    assert!(x(0.0).is_zero() && x(0.0) != D::zero() && !x(1e-300).is_zero());
    assert_eq!(x(1.0).detach(), D::constant(1.0));
    assert_eq!(format!("{}", D::new(1.0, [2.0, 3.0])), "1 + 2ε0 + 3ε1");
}

#[test]
fn second_derivatives_at_edges_of_smooth_functions() {
    // sqrt'' at 4 = -1/(4·8) = -1/32; ln'' at -... (NaN) vs at 2: -1/4
    let s = hyper(4.0).sqrt();
    assert_eq!(
        (s.re.re, s.re.eps[0], s.eps[0].eps[0]),
        (2.0, 0.25, -1.0 / 32.0)
    );
    let l = hyper(2.0).ln();
    assert_eq!(l.eps[0].eps[0], -0.25);
    let bad = hyper(-1.0).ln();
    assert!(bad.re.re.is_nan() && bad.eps[0].eps[0].is_nan() && bad.re.eps[0].is_nan());
    // powi(2) at 0: f'' = 2
    let p = hyper(0.0).powi(2);
    assert_eq!((p.re.re, p.re.eps[0], p.eps[0].eps[0]), (0.0, 0.0, 2.0));
    // powf(x, 2.0) at 0: f'' = 2
    let q = hyper(0.0).powf(H::from_real(2.0));
    assert_eq!((q.re.re, q.re.eps[0], q.eps[0].eps[0]), (0.0, 0.0, 2.0));
    // powi(1) at 0 has zero second derivative
    assert_eq!(hyper(0.0).powi(1).eps[0].eps[0], 0.0);
}
