//! `Taylor2` (value, gradient, packed symmetric Hessian) against the nested hyper-dual
//! `Dual<Dual<f64, 3>, 3>` on the same expressions (equal to rounding) and against central
//! finite differences of the exact gradient.

use dual::{Dual, Taylor2};
use num_traits::Float;
use proptest::prelude::*;

type T3 = Taylor2<3, 6>;
type H3 = Dual<Dual<f64, 3>, 3>;

/// The test function, once per scalar: every operation `Taylor2` implements.
macro_rules! test_fn {
    ($name:ident, $S:ty) => {
        fn $name([x, y, z]: [$S; 3]) -> $S {
            let a = x * y - z * 0.5 + 2.0;
            let b = (x * z).sin() * y.cos() + (y * 0.3).exp();
            let c = (a * a + 1.0).sqrt() / (z * z + 2.0) - (x + 3.0).ln();
            let d = (y - x).tanh() * 1.5 - 0.7 / (b * b + 1.0) + (4.0 - c) * (-x);
            let mut e = d;
            e *= a;
            e += b;
            e -= c * 2.0;
            e /= y * y + 1.0;
            e
        }
    };
}
test_fn!(f_taylor, T3);
test_fn!(f_hyper, H3);

fn taylor(p: [f64; 3]) -> T3 {
    f_taylor([0, 1, 2].map(|i| T3::variable(p[i], i)))
}

fn hyper(p: [f64; 3]) -> H3 {
    f_hyper(dual::hyper_variables(p))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn matches_nested_duals(p in prop::array::uniform3(-1.0f64..1.0)) {
        let t = taylor(p);
        let h = hyper(p);
        let scale = |x: f64| x.abs().max(1.0);
        prop_assert!((t.re - h.re.re).abs() <= 1e-14 * scale(h.re.re));
        for j in 0..3 {
            prop_assert!((t.grad[j] - h.re.eps[j]).abs() <= 1e-13 * scale(h.re.eps[j]));
            for k in 0..3 {
                let r = h.eps[k].eps[j];
                prop_assert!((t.hessian(j, k) - r).abs() <= 1e-12 * scale(r), "({j}, {k}): {} vs {r}", t.hessian(j, k));
            }
        }
    }

    #[test]
    fn hessian_matches_differences_of_gradient(p in prop::array::uniform3(-1.0f64..1.0)) {
        let t = taylor(p);
        let h = 1e-6;
        for k in 0..3 {
            let (mut pp, mut pm) = (p, p);
            pp[k] += h;
            pm[k] -= h;
            let (gp, gm) = (taylor(pp).grad, taylor(pm).grad);
            for j in 0..3 {
                let fd = (gp[j] - gm[j]) / (2.0 * h);
                prop_assert!((t.hessian(j, k) - fd).abs() <= 1e-6 * fd.abs().max(1.0), "({j}, {k}): {} vs {fd}", t.hessian(j, k));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// `self += x^T S x` (the gyroscopic moment's form) against the sum of its products, on
    /// inputs that are nonlinear functions of the three directions and a random symmetric `S`
    /// with zero entries (the form skips them).
    #[test]
    fn quadratic_form_matches_its_products(
        p in prop::array::uniform3(-1.0f64..1.0),
        s in prop::array::uniform6(prop_oneof![Just(0.0), -2.0f64..2.0]),
    ) {
        let v = [0, 1, 2].map(|i| T3::variable(p[i], i));
        let x = [f_taylor(v), v[0].sin() * v[1], (v[2] * v[0]).exp() - v[1]];
        let s = [[s[0], s[1], s[2]], [s[1], s[3], s[4]], [s[2], s[4], s[5]]];
        let mut f = v[2];
        f.add_quadratic_form(&s, [&x[0], &x[1], &x[2]]);
        let mut g = v[2];
        for a in 0..3 {
            for b in 0..3 {
                g += x[a] * x[b] * s[a][b];
            }
        }
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        prop_assert!(close(f.re, g.re));
        for (a, b) in f.grad.iter().zip(&g.grad).chain(f.hess.iter().zip(&g.hess)) {
            prop_assert!(close(*a, *b), "{a} vs {b}");
        }
    }
}

/// NaN outside the domain propagates into every part, as for `Dual`.
#[test]
fn nan_outside_the_domain() {
    let x = T3::variable(-1.0, 0);
    let s = x.sqrt();
    assert!(s.re.is_nan() && s.grad[0].is_nan() && s.hess[0].is_nan());
}
